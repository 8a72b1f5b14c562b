//! Properties of the safety filter's QP over random problems (proptest): where the theory
//! says the set `{a : lower <= a <= upper, a_j^T a <= b_j}` is not empty (here: it holds the
//! origin, every `b_j >= 0`), the projection `min 1/2 |a - a_nom|^2` is solved, inside the
//! box and every half-space, and is clarabel's minimiser; and the whole filter keeps its
//! command inside the input box whatever it senses (docs/safety.md).

use formation_core::safety::{CbfFilter, CbfFilterParams, HalfSpaces, MAX_VARS, QpStatus};
use formation_core::{Observation, OwnState, SensedNeighbour, Vec3};
use formation_sim::safety::clarabel_projection::{ProjectionStatus, project_with_clarabel};
use proptest::prelude::*;

/// Half-spaces of a random problem beyond the box's six.
const MAX_EXTRA: usize = 10;

/// The solvers' agreement and the constraints' slack [m/s^2]: clarabel's interior point
/// stops at about 1e-8 of the constraints.
const TOLERANCE: f64 = 1e-6;

/// Iterations the filter gives the core solver (`CbfFilterParams::default`).
const BUDGET: u16 = 64;

/// Barrier capacity of the tested filter.
const CAPACITY: usize = 16;

fn vec3() -> impl Strategy<Value = [f64; 3]> {
    [-20.0..20.0f64, -20.0..20.0f64, -20.0..20.0f64]
}

/// A half-space `a^T x <= b` with the origin inside (`b >= 0`) and a normal of length >= 0.1.
fn half_space() -> impl Strategy<Value = ([f64; 3], f64)> {
    (vec3().prop_filter("a normal", |a| a.iter().map(|x| x * x).sum::<f64>() > 0.01), 0.0..10.0f64)
}

/// The box `|a_k| <= half_width_k` as six rows, then the extra rows.
fn rows(half_width: [f64; 3], extra: &[([f64; 3], f64)]) -> Vec<(Vec<f64>, f64)> {
    let mut rows = Vec::new();
    for k in 0..3 {
        let mut e = vec![0.0; 3];
        e[k] = 1.0;
        rows.push((e.clone(), half_width[k]));
        e[k] = -1.0;
        rows.push((e, half_width[k]));
    }
    rows.extend(extra.iter().map(|(a, b)| (a.to_vec(), *b)));
    rows
}

/// The smallest problem proptest found on which the reference solver fails: a box and one
/// half-space holding the origin, feasible and bounded, that clarabel (as called by
/// `project_with_clarabel`) reports as `Failed` while the core solver solves it. Open.
#[test]
#[ignore = "clarabel reports Failed on this feasible problem (docs/fuzzing.md, Properties)"]
fn clarabel_solves_a_box_and_one_half_space() {
    let rows = rows(
        [9.100418064088897, 5.08925109598294, 7.403665264740753],
        &[([-16.30091127249272, -13.604544736813642, -4.174537207118411], 6.700882898357289)],
    );
    let (_, status) = project_with_clarabel(&[0.0, 18.219962919843592, 0.9764948399136275], &rows);
    assert_eq!(status, ProjectionStatus::Solved);
}

proptest! {
    /// A non-empty polytope: the core solver finds the projection, inside every row and the
    /// box, equal to clarabel's.
    #[test]
    fn a_polytope_holding_the_origin_is_solved_inside_the_box(
        nominal in vec3(),
        half_width in [0.1..10.0f64, 0.1..10.0f64, 0.1..10.0f64],
        extra in prop::collection::vec(half_space(), 0..MAX_EXTRA),
    ) {
        let rows = rows(half_width, &extra);
        let mut set = HalfSpaces::<f64, 16>::new(3);
        for (a, b) in &rows {
            prop_assert!(set.push(a, *b));
        }
        let x0 = [nominal[0], nominal[1], nominal[2], 0.0];
        let s = set.project(&x0, BUDGET);
        prop_assert_eq!(s.status, QpStatus::Solved);
        for k in 0..3 {
            prop_assert!(s.x[k].abs() <= half_width[k] + TOLERANCE, "{:?} outside the box {half_width:?}", s.x);
        }
        prop_assert!(set.max_violation(&s.x) <= TOLERANCE);
        prop_assert_eq!(s.x[MAX_VARS - 1], 0.0);
        // where clarabel solves it too, both give the one minimiser
        let (reference, status) = project_with_clarabel(&nominal, &rows);
        if status == ProjectionStatus::Solved {
            let gap: f64 = (0..3).map(|k| (s.x[k] - reference[k]).powi(2)).sum::<f64>().sqrt();
            prop_assert!(gap <= 1e3 * TOLERANCE, "core {:?} against clarabel {reference:?}", &s.x[..3]);
        }
    }

    /// The filter's command stays in the input box for any finite readings of neighbours at
    /// any distance and closing speed (feasible or not: the fallback keeps the box).
    #[test]
    fn the_filter_command_stays_in_the_box(
        velocity in vec3(),
        nominal in vec3(),
        half_width in 0.1..10.0f64,
        neighbours in prop::collection::vec((vec3(), vec3()), 0..8),
    ) {
        let mut filter = CbfFilter::<f64, CAPACITY>::new(CbfFilterParams {
            safety_distance: 2.0,
            ..CbfFilterParams::default()
        })
        .expect("valid parameters");
        let sensed: Vec<SensedNeighbour<f64>> = neighbours
            .iter()
            .enumerate()
            .map(|(k, (p, v))| SensedNeighbour {
                id: k as u16 + 1,
                relative_position: Vec3::from(*p),
                relative_velocity: Vec3::from(*v),
            })
            .collect();
        let own = OwnState::new(Vec3::zeros(), Vec3::from(velocity));
        let obs = Observation { sensed: &sensed, ..Observation::alone(0.0, own) };
        let (lo, hi) = (Vec3::repeat(-half_width), Vec3::repeat(half_width));
        let c = filter.filter(&obs, Vec3::from(nominal), lo, hi);
        prop_assert!(
            c.acceleration.iter().all(|a| a.is_finite() && a.abs() <= half_width + TOLERANCE),
            "{:?} outside +-{half_width} ({:?})", c.acceleration, c.status
        );
    }
}
