//! Properties of the saturation blocks over random inputs (proptest): P0 section 3.1's
//! `sat(u) = min(F_max, |u|) u/|u|` and its deficiency, the boundary layers' bound, and the
//! anti-windup compensator's state staying finite and off the singular point.

use formation_core::Vec3;
use formation_core::saturation::{AntiWindup, AntiWindupParams, BoundaryLayer, saturate_norm};
use proptest::prelude::*;

/// Relative rounding allowed on a norm or a sum of three products.
const ROUNDING: f64 = 1e-12;

/// Components of a finite test vector: wide enough to overflow nothing in `f64`.
fn component() -> impl Strategy<Value = f64> {
    prop_oneof![-1.0e6..1.0e6, -1.0..1.0, Just(0.0)]
}

fn vector() -> impl Strategy<Value = Vec3<f64>> {
    (component(), component(), component()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

proptest! {
    /// P0 section 3.1: `|F| <= F_max`, `F + dF = u`, `F` along `u`, saturated iff `|u| > F_max`.
    #[test]
    fn norm_saturation_is_bounded_and_closes_the_gap(u in vector(), max in 1.0e-3..1.0e4f64) {
        let s = saturate_norm(u, max);
        let n = u.norm();
        prop_assert!(s.output.norm() <= max * (1.0 + ROUNDING));
        prop_assert!((s.output + s.deficiency - u).norm() <= ROUNDING * (1.0 + n));
        prop_assert!(s.output.dot(&u) >= 0.0);
        prop_assert_eq!(s.saturated, n > max);
        if !s.saturated {
            prop_assert_eq!(s.output, u);
        }
    }

    /// A non-finite component gives a zero output (bounded), flagged as saturated.
    #[test]
    fn norm_saturation_of_a_non_finite_input_is_zero(
        u in vector(),
        k in 0usize..3,
        bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
        max in 1.0e-3..1.0e4f64,
    ) {
        let mut u = u;
        u[k] = bad;
        let s = saturate_norm(u, max);
        prop_assert_eq!(s.output, Vec3::zeros());
        prop_assert!(s.saturated);
    }

    /// The switching functions stay in `[-1, 1]`, are odd, and reach the sign outside the layer.
    #[test]
    fn boundary_layers_are_bounded_and_odd(x in -1.0e6..1.0e6f64, width in 1.0e-3..1.0e2f64) {
        for layer in [BoundaryLayer::Saturation { width }, BoundaryLayer::Tanh { width }] {
            let y = layer.apply(x);
            prop_assert!(y.is_finite() && y.abs() <= 1.0, "{layer:?}({x}) = {y}");
            prop_assert!((layer.apply(-x) + y).abs() <= ROUNDING);
        }
        if x.abs() >= width {
            prop_assert_eq!(BoundaryLayer::Saturation { width }.apply(x), x.signum());
        }
    }

    /// P0's compensator `xi' = xi/|xi|^2 v^T(-k1 xi + R dF)`: any finite sequence of inputs
    /// keeps `xi` finite and, started off the origin, off it (`|xi|^2 >= floor 1e-12`).
    #[test]
    fn anti_windup_state_stays_finite_and_off_the_origin(
        initial in vector().prop_filter("off the origin", |v| v.norm() > 1e-3),
        steps in prop::collection::vec((vector(), vector()), 1..200),
        gain in 1.0e-3..10.0f64,
    ) {
        let params = AntiWindupParams { gain, initial: [initial.x, initial.y, initial.z], ..AntiWindupParams::default() };
        let floor = params.floor;
        let mut aw = AntiWindup::new(params).expect("valid parameters");
        for (v, df) in steps {
            prop_assert!(aw.update(&v, &df, 0.01));
            let xi = aw.state();
            prop_assert!(xi.iter().all(|x| x.is_finite()), "{xi:?}");
            prop_assert!(xi.norm_squared() >= floor * 1e-12 * (1.0 - ROUNDING), "{xi:?}");
        }
    }
}

proptest! {
    /// P1 section 2.1: any finite heading wraps into `[-pi, pi]` (the `controller_tick` fuzz
    /// target found a 5.6e141 rad heading giving a 6.8e125 rad command), to the same
    /// direction where the rounding of the reduction is small (`|a| < 1e6`).
    #[test]
    fn any_finite_angle_wraps_into_minus_pi_pi(a in prop::num::f64::NORMAL | prop::num::f64::ZERO) {
        use formation_core::model::wrap_angle;
        let w = wrap_angle(a);
        prop_assert!(w.abs() <= std::f64::consts::PI, "wrap_angle({a}) = {w}");
        if a.abs() < 1e6 {
            prop_assert!((w.sin() - a.sin()).abs() < 1e-6 && (w.cos() - a.cos()).abs() < 1e-6, "wrap_angle({a}) = {w}");
        }
    }
}
