//! The minimally invasive safety filter of one drone: the acceleration closest to the
//! nominal one, `min |a - a_nom|^2`, subject to one exponential-CBF half-space per
//! neighbour and per obstacle (`barrier_constraint`) and to the input box
//! `lower <= a <= upper`, solved by `half_space_qp` with a fixed budget.
//!
//! Neighbours come from the drone's own sensing (current) and, for those it does not
//! sense, from the last message received, propagated over its age `tau` at constant
//! velocity; what the neighbour may have done meanwhile (`|a_j| <= A`) widens the reading
//! by `A tau^2 / 2` in distance and `A tau` in closing speed (the delay margin).
//!
//! When no acceleration in the box satisfies every barrier, the filter says so
//! (`infeasible`) and applies its fallback: the barriers relaxed by one common slack
//! `delta >= 0` priced at `slack_weight delta^2`, or maximum braking.

use crate::error::{ParamError, non_negative, positive};
use crate::math::{Vec3, clamp, cst, is_finite3};
use crate::observation::Observation;
use crate::real::Real;
use crate::safety::attitude_lag_margin::OwnMotionMargin;
use crate::safety::barrier_constraint::{BarrierConstraint, EcbfGains, RelativeReading, barrier_constraint};
use crate::safety::braking_barrier::braking_barrier_constraint;
use crate::safety::half_space_qp::{HalfSpaces, MAX_VARS, QpStatus};
use crate::safety::input_polytope::{InputPolytope, MAX_BOUND_ROWS};

/// What the filter does when the barriers and the input box cannot all hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum InfeasibleFallback {
    /// relax every barrier by one slack with a large weight, keep the input box
    #[default]
    Slack,
    /// brake at the input bound against the own velocity
    Brake,
}

/// Which barrier the filter imposes for each neighbour and obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum BarrierKind {
    /// second-order exponential CBF on `|p| - D` (Nguyen and Sreenath 2016; ignores the bound)
    #[default]
    Exponential,
    /// `sqrt(2 alpha (|p| - D)) + n^T v` with `alpha` the braking the bound gives
    /// (Wang, Ames and Egerstedt 2017; `braking_barrier`)
    Braking,
}

/// Parameters of the filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CbfFilterParams<T: Real> {
    /// distance kept between drone centres `D` [m]
    pub safety_distance: T,
    /// distance kept between a drone centre and an obstacle surface [m]
    pub obstacle_clearance: T,
    /// both ECBF poles at `-rate`: `k0 = rate^2`, `k1 = 2 rate` [1/s]
    pub rate: T,
    /// this drone's share of each pair's constraint (1/2: equal responsibility) [-]
    pub share: T,
    /// bound on a neighbour's acceleration, for the delay margin `A` [m/s^2]
    pub neighbour_max_acceleration: T,
    /// fallback when infeasible
    pub fallback: InfeasibleFallback,
    /// weight of the squared slack relative to `|a - a_nom|^2` [-]
    pub slack_weight: T,
    /// iteration budget of the QP solver [-]
    pub max_iterations: u16,
    /// the barrier imposed
    pub barrier: BarrierKind,
    /// braking acceleration the input bound guarantees each drone, `a_i` of the braking
    /// barrier (a pair brakes at `2 a_i`, an obstacle at `a_i`) [m/s^2]
    pub braking_acceleration: T,
}

impl<T: Real> Default for CbfFilterParams<T> {
    fn default() -> Self {
        Self {
            safety_distance: T::one(),
            obstacle_clearance: T::one(),
            rate: T::one(),
            share: cst(0.5),
            neighbour_max_acceleration: T::one(),
            fallback: InfeasibleFallback::Slack,
            slack_weight: cst(1.0e4),
            max_iterations: 64,
            barrier: BarrierKind::Exponential,
            braking_acceleration: T::one(),
        }
    }
}

/// How the filter ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SafetyStatus {
    /// the nominal command satisfies every constraint and is applied unchanged
    Nominal,
    /// the nominal command was changed to the closest safe one
    Filtered,
    /// infeasible: the slack fallback was applied
    Slack,
    /// infeasible (or the solver failed): maximum braking was applied
    Brake,
}

/// One filtered command with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafetyCommand<T: Real> {
    /// the acceleration to apply [m/s^2]
    pub acceleration: Vec3<T>,
    /// the nominal acceleration asked [m/s^2]
    pub nominal: Vec3<T>,
    /// how it was obtained
    pub status: SafetyStatus,
    /// true when the barriers and the input box could not all hold
    pub infeasible: bool,
    /// true when some input was not finite (and was left out or replaced)
    pub non_finite_input: bool,
    /// barrier constraints built (neighbours and obstacles) [-]
    pub barriers: u16,
    /// barrier constraints left out for lack of room (the least binding) [-]
    pub dropped: u16,
    /// constraints active at the solution, input bounds included [-]
    pub active: u16,
    /// bit mask of the active barrier constraints, in the order neighbours then obstacles (first 58)
    pub active_mask: u64,
    /// slack applied to the barriers [m/s^2] (zero unless `status == Slack`)
    pub slack: T,
    /// smallest barrier value with its margins [m] (infinite when there is none)
    pub min_barrier: T,
    /// QP iterations (both solves) [-]
    pub iterations: u16,
}

/// The safety filter, holding at most `M` constraints: 6 input bounds, one slack bound,
/// and `M - 7` barriers (the most binding at the nominal command are kept).
#[derive(Clone, Copy, Debug)]
pub struct CbfFilter<T: Real, const M: usize> {
    params: CbfFilterParams<T>,
    gains: EcbfGains<T>,
    barriers: [BarrierConstraint<T>; M],
    len: usize,
}

impl<T: Real, const M: usize> CbfFilter<T, M> {
    /// Checks the parameters; `M` must leave room for at least one barrier (`M >= 8`).
    pub fn new(params: CbfFilterParams<T>) -> Result<Self, ParamError> {
        if M < 8 || M > 64 {
            return Err(ParamError::OutOfRange { name: "capacity", min: 8.0, max: 64.0 });
        }
        positive("safety_distance", params.safety_distance)?;
        non_negative("obstacle_clearance", params.obstacle_clearance)?;
        positive("rate", params.rate)?;
        positive("share", params.share)?;
        if params.share > T::one() {
            return Err(ParamError::OutOfRange { name: "share", min: 0.0, max: 1.0 });
        }
        non_negative("neighbour_max_acceleration", params.neighbour_max_acceleration)?;
        positive("slack_weight", params.slack_weight)?;
        if params.max_iterations == 0 {
            return Err(ParamError::NotPositive { name: "max_iterations" });
        }
        positive("braking_acceleration", params.braking_acceleration)?;
        let empty = BarrierConstraint { normal: Vec3::zeros(), bound: T::zero(), barrier: T::zero() };
        Ok(Self { params, gains: EcbfGains::double_pole(params.rate), barriers: [empty; M], len: 0 })
    }

    /// The parameters.
    pub fn params(&self) -> &CbfFilterParams<T> {
        &self.params
    }

    /// Most barriers one tick can hold.
    pub const fn barrier_capacity() -> usize {
        M.saturating_sub(7)
    }

    /// The barriers of the last [`Self::filter`] call.
    pub fn barriers(&self) -> &[BarrierConstraint<T>] {
        &self.barriers[..self.len]
    }

    /// Keeps `c` if there is room, else replaces the least binding barrier at `nominal`.
    fn keep(&mut self, c: BarrierConstraint<T>, nominal: &Vec3<T>, dropped: &mut u16) {
        let cap = Self::barrier_capacity();
        if self.len < cap {
            self.barriers[self.len] = c;
            self.len += 1;
            return;
        }
        *dropped = dropped.saturating_add(1);
        let margin = |b: &BarrierConstraint<T>| b.bound - b.normal.dot(nominal);
        let mut loosest = 0;
        for k in 1..self.len {
            if margin(&self.barriers[k]) > margin(&self.barriers[loosest]) {
                loosest = k;
            }
        }
        if self.len > 0 && margin(&c) < margin(&self.barriers[loosest]) {
            self.barriers[loosest] = c;
        }
    }

    /// Builds the barrier of `reading` and keeps it; false when the reading is unusable.
    fn add(
        &mut self,
        reading: &RelativeReading<T>,
        distance: T,
        pair: bool,
        nominal: &Vec3<T>,
        built: &mut u16,
        dropped: &mut u16,
    ) -> bool {
        let p = &self.params;
        // a pair's constraint is shared; a static obstacle's is this drone's alone
        let share = if pair { p.share } else { T::one() };
        let c = match p.barrier {
            BarrierKind::Exponential => barrier_constraint(reading, distance, &self.gains, share),
            BarrierKind::Braking => {
                // a pair brakes with both drones, an obstacle with this one alone
                let a = p.braking_acceleration;
                let alpha = if pair { a + a } else { a };
                braking_barrier_constraint(reading, distance, alpha, p.rate, share)
            }
        };
        match c {
            Some(c) => {
                *built = built.saturating_add(1);
                self.keep(c, nominal, dropped);
                true
            }
            None => false,
        }
    }

    /// The safe acceleration closest to `nominal` inside `lower <= a <= upper` [m/s^2].
    pub fn filter(
        &mut self,
        obs: &Observation<'_, T>,
        nominal: Vec3<T>,
        lower: Vec3<T>,
        upper: Vec3<T>,
    ) -> SafetyCommand<T> {
        let mut non_finite = false;
        let (mut lo, mut hi) = (lower, upper);
        for k in 0..3 {
            if !(lo[k].is_finite() && hi[k].is_finite()) || lo[k] > hi[k] {
                non_finite = true;
                lo[k] = T::zero();
                hi[k] = T::zero();
            }
        }
        let mut out = self.filter_in(obs, nominal, &InputPolytope::from_box(&lo, &hi));
        out.non_finite_input |= non_finite;
        out
    }

    /// The safe acceleration closest to `nominal` inside a general input polytope
    /// (for example a fixed-wing's wind-axis bound rotated to inertial) [m/s^2].
    pub fn filter_in(
        &mut self,
        obs: &Observation<'_, T>,
        nominal: Vec3<T>,
        bound: &InputPolytope<T>,
    ) -> SafetyCommand<T> {
        self.filter_in_with_margin(obs, nominal, bound, OwnMotionMargin::zero())
    }

    /// [`Self::filter_in`] with a margin for the drone's own motion (e.g. the attitude lag,
    /// `attitude_lag_margin`): every reading is taken closer by `own.position` and closing
    /// faster by `own.velocity`, divided by the share for a pair (the drone covers its own
    /// uncertainty alone; the neighbour covers its own likewise).
    pub fn filter_in_with_margin(
        &mut self,
        obs: &Observation<'_, T>,
        nominal: Vec3<T>,
        bound: &InputPolytope<T>,
        own_margin: OwnMotionMargin<T>,
    ) -> SafetyCommand<T> {
        let mut tally = BarrierTally { built: 0, dropped: 0, non_finite: false };
        let nominal = if is_finite3(&nominal) {
            nominal
        } else {
            tally.non_finite = true;
            Vec3::zeros()
        };
        let own = &obs.own;
        if !(is_finite3(&own.position) && is_finite3(&own.velocity)) {
            return self.brake(nominal, &Vec3::zeros(), bound, true, 0);
        }
        self.len = 0;
        let p = self.params;
        let finite_or_zero = |x: T| if x.is_finite() && x > T::zero() { x } else { T::zero() };
        // the own margin, all of it in this drone's share of a pair and all of an obstacle's
        let solo = OwnMotionMargin {
            position: finite_or_zero(own_margin.position),
            velocity: finite_or_zero(own_margin.velocity),
        };
        let pair = OwnMotionMargin { position: solo.position / p.share, velocity: solo.velocity / p.share };
        self.add_neighbours(obs, &nominal, pair, &mut tally);
        self.add_obstacles(obs, &nominal, solo, &mut tally);
        self.solve(nominal, bound, &tally, &own.velocity)
    }

    /// The barriers of the sensed neighbours and, for those not sensed, of the last message
    /// received, propagated over its age with the delay margin; `pair` is the own margin.
    #[inline]
    fn add_neighbours(
        &mut self,
        obs: &Observation<'_, T>,
        nominal: &Vec3<T>,
        pair: OwnMotionMargin<T>,
        tally: &mut BarrierTally,
    ) {
        let p = self.params;
        let own = &obs.own;
        for s in obs.sensed {
            let reading = RelativeReading {
                position: s.relative_position,
                velocity: s.relative_velocity,
                position_error: pair.position,
                velocity_error: pair.velocity,
            };
            tally.non_finite |=
                !self.add(&reading, p.safety_distance, true, nominal, &mut tally.built, &mut tally.dropped);
        }
        for r in obs.received {
            let m = &r.message;
            if obs.sensed.iter().any(|s| s.id == m.sender) {
                continue;
            }
            let age = obs.time - m.stamp;
            let age = if age > T::zero() { age } else { T::zero() };
            let a_max = p.neighbour_max_acceleration;
            let reading = RelativeReading {
                position: own.position - (m.position + m.velocity * age),
                velocity: own.velocity - m.velocity,
                position_error: a_max * age * age * cst(0.5) + pair.position,
                velocity_error: a_max * age + pair.velocity,
            };
            tally.non_finite |=
                !self.add(&reading, p.safety_distance, true, nominal, &mut tally.built, &mut tally.dropped);
        }
    }

    /// The barriers of the obstacles' closest surface points (static: relative position
    /// `distance n`, velocity `v_i`); `solo` is the own margin.
    #[inline]
    fn add_obstacles(
        &mut self,
        obs: &Observation<'_, T>,
        nominal: &Vec3<T>,
        solo: OwnMotionMargin<T>,
        tally: &mut BarrierTally,
    ) {
        let p = self.params;
        for o in obs.obstacles {
            if !(o.distance.is_finite() && is_finite3(&o.normal)) {
                tally.non_finite = true;
                continue;
            }
            let nn = o.normal.norm();
            if !nn.is_finite() || nn <= T::default_epsilon() {
                tally.non_finite = true;
                continue;
            }
            // at or inside the surface: the barrier is evaluated at a tiny distance along the normal
            let tiny = p.obstacle_clearance * cst(SURFACE_DISTANCE_FLOOR) + T::default_epsilon();
            let r = o.distance.max(tiny);
            let reading = RelativeReading {
                position: o.normal * (r / nn),
                velocity: obs.own.velocity,
                position_error: r - o.distance + solo.position,
                velocity_error: solo.velocity,
            };
            tally.non_finite |=
                !self.add(&reading, p.obstacle_clearance, false, nominal, &mut tally.built, &mut tally.dropped);
        }
    }

    /// The barriers' bit mask of `active_mask` (the first 63 barriers).
    #[inline]
    fn barrier_mask(&self, active_mask: u64) -> u64 {
        active_mask & ((1u64 << self.len.min(63)) - 1)
    }

    /// The hard QP over the kept barriers and `bound`, then the fallback when it fails.
    #[inline]
    fn solve(&self, nominal: Vec3<T>, bound: &InputPolytope<T>, tally: &BarrierTally, v: &Vec3<T>) -> SafetyCommand<T> {
        let p = self.params;
        let min_barrier = self.barriers().iter().fold(T::max_value().unwrap_or(T::one()), |m, b| m.min(b.barrier));
        // hard QP: barriers, then the box
        let mut set = HalfSpaces::<T, M>::new(3);
        for b in &self.barriers[..self.len] {
            set.push(b.normal.as_slice(), b.bound);
        }
        push_bound(&mut set, bound, 3);
        let x0 = [nominal.x, nominal.y, nominal.z, T::zero()];
        let hard = set.project(&x0, p.max_iterations);
        let mut out = SafetyCommand {
            acceleration: nominal,
            nominal,
            status: SafetyStatus::Nominal,
            infeasible: false,
            non_finite_input: tally.non_finite,
            barriers: tally.built,
            dropped: tally.dropped,
            active: hard.active as u16,
            active_mask: self.barrier_mask(hard.active_mask),
            slack: T::zero(),
            min_barrier,
            iterations: hard.iterations,
        };
        match hard.status {
            QpStatus::Solved => {
                let a = Vec3::new(hard.x[0], hard.x[1], hard.x[2]);
                out.status = if hard.iterations == 0 { SafetyStatus::Nominal } else { SafetyStatus::Filtered };
                out.acceleration = bound.clamp_aligned(a);
                return out;
            }
            QpStatus::Infeasible | QpStatus::IterationLimit => {}
        }
        out.infeasible = hard.status == QpStatus::Infeasible;
        if p.fallback == InfeasibleFallback::Brake {
            return SafetyCommand { iterations: hard.iterations, ..self.brake_with(out, v, bound) };
        }
        self.slack_fallback(out, &x0, bound, v)
    }

    /// The slack fallback after a failed hard QP (`out` its result): the barriers relaxed by one
    /// common slack, else maximum braking.
    #[inline]
    fn slack_fallback(
        &self,
        mut out: SafetyCommand<T>,
        x0: &[T; MAX_VARS],
        bound: &InputPolytope<T>,
        v: &Vec3<T>,
    ) -> SafetyCommand<T> {
        let p = self.params;
        // slack QP in (a, sigma), sigma = sqrt(w) delta: barrier rows a^T x - sigma / sqrt(w) <= b
        let inv_sqrt_w = T::one() / p.slack_weight.sqrt();
        let mut relaxed = HalfSpaces::<T, M>::new(4);
        for b in &self.barriers[..self.len] {
            relaxed.push(&[b.normal.x, b.normal.y, b.normal.z, -inv_sqrt_w], b.bound);
        }
        push_bound(&mut relaxed, bound, 4);
        relaxed.push(&[T::zero(), T::zero(), T::zero(), -T::one()], T::zero());
        let soft = relaxed.project(x0, p.max_iterations);
        out.iterations = out.iterations.saturating_add(soft.iterations);
        if soft.status == QpStatus::Solved {
            out.status = SafetyStatus::Slack;
            out.acceleration = bound.clamp_aligned(Vec3::new(soft.x[0], soft.x[1], soft.x[2]));
            out.slack = soft.x[3].max(T::zero()) * inv_sqrt_w;
            out.active = soft.active as u16;
            out.active_mask = self.barrier_mask(soft.active_mask);
            return out;
        }
        self.brake_with(out, v, bound)
    }

    fn brake(&self, nominal: Vec3<T>, v: &Vec3<T>, bound: &InputPolytope<T>, nf: bool, built: u16) -> SafetyCommand<T> {
        let out = SafetyCommand {
            acceleration: nominal,
            nominal,
            status: SafetyStatus::Brake,
            infeasible: false,
            non_finite_input: nf,
            barriers: built,
            dropped: 0,
            active: 0,
            active_mask: 0,
            slack: T::zero(),
            min_barrier: T::max_value().unwrap_or(T::one()),
            iterations: 0,
        };
        self.brake_with(out, v, bound)
    }

    fn brake_with(&self, mut out: SafetyCommand<T>, v: &Vec3<T>, bound: &InputPolytope<T>) -> SafetyCommand<T> {
        let mut a = Vec3::zeros();
        if let Some((lo, hi)) = bound.aligned_box() {
            for k in 0..3 {
                a[k] = if v[k] > T::zero() {
                    lo[k]
                } else if v[k] < T::zero() {
                    hi[k]
                } else {
                    clamp(T::zero(), lo[k], hi[k])
                };
            }
        } else {
            // a general polytope: the point of it closest to a far point against the velocity
            let speed = v.norm();
            let reach = bound.rows().fold(T::one(), |r, (_, c)| r + c.abs());
            let far = if speed.is_finite() && speed > T::default_epsilon() {
                -*v * (reach * cst(BRAKING_TARGET_REACH) / speed)
            } else {
                Vec3::zeros()
            };
            let mut set = HalfSpaces::<T, MAX_BOUND_ROWS>::new(3);
            push_bound(&mut set, bound, 3);
            let s = set.project(&[far.x, far.y, far.z, T::zero()], self.params.max_iterations);
            if s.status == QpStatus::Solved {
                a = Vec3::new(s.x[0], s.x[1], s.x[2]);
            }
        }
        out.acceleration = a;
        out.status = SafetyStatus::Brake;
        out.active = 0;
        out.active_mask = 0;
        out
    }
}

/// The distance at which an obstacle's barrier is evaluated when the drone is at or inside its
/// surface, as a share of the clearance.
const SURFACE_DISTANCE_FLOOR: f64 = 1e-3;

/// How far beyond the input polytope's reach the braking target lies, against the velocity.
const BRAKING_TARGET_REACH: f64 = 10.0;

/// What building one tick's barriers counted.
#[derive(Clone, Copy, Debug)]
struct BarrierTally {
    /// barriers built
    built: u16,
    /// barriers left out for lack of room
    dropped: u16,
    /// some input was not finite and was left out
    non_finite: bool,
}

/// Appends the input bound's rows to `set` (variables beyond the first three are zero in them).
fn push_bound<T: Real, const M: usize>(set: &mut HalfSpaces<T, M>, bound: &InputPolytope<T>, n: usize) {
    for (g, c) in bound.rows() {
        let mut row = [T::zero(); MAX_VARS];
        row[..3].copy_from_slice(g.as_slice());
        set.push(&row[..n], *c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::{Message, Received};
    use crate::observation::{ObstacleReading, SensedNeighbour};
    use crate::state::OwnState;

    fn filter<T: Real>() -> CbfFilter<T, 16> {
        CbfFilter::new(CbfFilterParams {
            safety_distance: cst(2.0),
            rate: cst(1.0),
            neighbour_max_acceleration: cst(1.0),
            ..Default::default()
        })
        .unwrap()
    }

    fn bounds<T: Real>(a: f64) -> (Vec3<T>, Vec3<T>) {
        (Vec3::repeat(cst(-a)), Vec3::repeat(cst(a)))
    }

    #[test]
    fn alone_the_nominal_command_passes_unchanged() {
        let mut f = filter::<f64>();
        let (lo, hi) = bounds(5.0);
        let obs = Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::x()));
        let c = f.filter(&obs, Vec3::new(1.0, -2.0, 0.5), lo, hi);
        assert_eq!(c.acceleration, Vec3::new(1.0, -2.0, 0.5));
        assert_eq!(c.status, SafetyStatus::Nominal);
        assert!(!c.infeasible);
    }

    #[test]
    fn the_input_box_is_enforced() {
        let mut f = filter::<f32>();
        let (lo, hi) = bounds(1.0);
        let obs = Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::x()));
        let c = f.filter(&obs, Vec3::new(3.0, -0.5, -7.0), lo, hi);
        assert_eq!(c.acceleration, Vec3::new(1.0, -0.5, -1.0));
        assert_eq!(c.status, SafetyStatus::Filtered);
    }

    #[test]
    fn an_approaching_neighbour_makes_the_drone_push_away() {
        let mut f = filter::<f64>();
        let (lo, hi) = bounds(5.0);
        let own = OwnState::new(Vec3::zeros(), Vec3::new(2.0, 0.0, 0.0));
        // neighbour 4 m ahead closing at 4 m/s: rhs = 2 (-4) + 1 (4 - 2) = -6, share 1/2 -> a_x <= -3
        let sensed = [SensedNeighbour {
            id: 1,
            relative_position: Vec3::new(-4.0, 0.0, 0.0),
            relative_velocity: Vec3::new(4.0, 0.0, 0.0),
        }];
        let obs = Observation { sensed: &sensed, ..Observation::alone(0.0, own) };
        let c = f.filter(&obs, Vec3::new(1.0, 1.0, 0.0), lo, hi);
        assert!((c.acceleration.x + 3.0).abs() < 1e-9, "{:?}", c.acceleration);
        assert!((c.acceleration.y - 1.0).abs() < 1e-9);
        assert_eq!(c.status, SafetyStatus::Filtered);
        assert_eq!(c.active_mask, 1);
    }

    #[test]
    fn a_delayed_message_is_propagated_and_given_a_margin() {
        let mut f = filter::<f64>();
        let (lo, hi) = bounds(50.0);
        let own = OwnState::new(Vec3::zeros(), Vec3::zeros());
        // stamped 1 s ago 10 m away, coming at 4 m/s: now at 6 m, +-0.5 m, +-1 m/s
        let rx = [Received {
            weight: 1.0,
            message: Message::new(3, 0.0, Vec3::new(10.0, 0.0, 0.0), Vec3::new(-4.0, 0.0, 0.0)),
        }];
        let obs = Observation { received: &rx, ..Observation::alone(1.0, own) };
        let c = f.filter(&obs, Vec3::zeros(), lo, hi);
        let b = f.barriers()[0];
        assert!((b.barrier - (6.0 - 2.0 - 0.5)).abs() < 1e-12);
        // rhs = 2 (-4 - 1) + 3.5 = -6.5, half: a_x <= -3.25
        assert!((c.acceleration.x + 3.25).abs() < 1e-9, "{:?}", c.acceleration);
        // a sensed reading of the same drone replaces the message
        let sensed = [SensedNeighbour {
            id: 3,
            relative_position: Vec3::new(-6.0, 0.0, 0.0),
            relative_velocity: Vec3::new(4.0, 0.0, 0.0),
        }];
        let obs = Observation { received: &rx, sensed: &sensed, ..Observation::alone(1.0, own) };
        let c = f.filter(&obs, Vec3::zeros(), lo, hi);
        assert_eq!(c.barriers, 1);
        assert!((c.acceleration.x + 2.0).abs() < 1e-9);
    }

    #[test]
    fn infeasible_bounds_are_flagged_and_the_fallback_applied() {
        let (lo, hi) = bounds(0.1);
        let own = OwnState::new(Vec3::zeros(), Vec3::new(5.0, 0.0, 0.0));
        let sensed = [SensedNeighbour {
            id: 1,
            relative_position: Vec3::new(-3.0, 0.0, 0.0),
            relative_velocity: Vec3::new(10.0, 0.0, 0.0),
        }];
        let obs = Observation { sensed: &sensed, ..Observation::alone(0.0, own) };
        let mut slack = filter::<f64>();
        let c = slack.filter(&obs, Vec3::new(0.1, 0.0, 0.0), lo, hi);
        assert!(c.infeasible);
        assert_eq!(c.status, SafetyStatus::Slack);
        assert!((c.acceleration.x + 0.1).abs() < 1e-6, "{:?}", c.acceleration);
        assert!(c.slack > 0.0);
        let mut brake = CbfFilter::<f32, 16>::new(CbfFilterParams {
            safety_distance: 2.0,
            fallback: InfeasibleFallback::Brake,
            ..Default::default()
        })
        .unwrap();
        let obs32 = Observation {
            sensed: &[SensedNeighbour {
                id: 1,
                relative_position: Vec3::new(-3.0_f32, 0.0, 0.0),
                relative_velocity: Vec3::new(10.0, 0.0, 0.0),
            }],
            ..Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::new(5.0_f32, 0.0, 0.0)))
        };
        let (lo, hi) = bounds::<f32>(0.1);
        let c = brake.filter(&obs32, Vec3::zeros(), lo, hi);
        assert!(c.infeasible && c.status == SafetyStatus::Brake);
        assert_eq!(c.acceleration, Vec3::new(-0.1, 0.0, 0.0));
    }

    #[test]
    fn an_obstacle_ahead_is_avoided_alone() {
        let mut f = filter::<f64>();
        let (lo, hi) = bounds(10.0);
        let own = OwnState::new(Vec3::zeros(), Vec3::new(0.0, 0.0, -3.0));
        let obstacles = [ObstacleReading { distance: 4.0, normal: Vec3::z() }];
        let obs = Observation { obstacles: &obstacles, ..Observation::alone(0.0, own) };
        let c = f.filter(&obs, Vec3::zeros(), lo, hi);
        // full responsibility, clearance 1: -a_z <= 2 (-3) + 3 = -3
        assert!((c.acceleration.z - 3.0).abs() < 1e-9, "{:?}", c.acceleration);
    }

    #[test]
    fn non_finite_inputs_give_a_bounded_command_and_a_flag() {
        let mut f = filter::<f64>();
        let (lo, hi) = bounds(1.0);
        let sensed = [SensedNeighbour {
            id: 1,
            relative_position: Vec3::new(f64::NAN, 0.0, 0.0),
            relative_velocity: Vec3::zeros(),
        }];
        let obs = Observation { sensed: &sensed, ..Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::x())) };
        let c = f.filter(&obs, Vec3::new(f64::INFINITY, 0.0, 0.0), lo, hi);
        assert!(c.non_finite_input);
        assert!(c.acceleration.iter().all(|x| x.is_finite() && x.abs() <= 1.0));
        let mut bad = OwnState::new(Vec3::zeros(), Vec3::x());
        bad.position.y = f64::NAN;
        let c = f.filter(&Observation::alone(0.0, bad), Vec3::x(), lo, hi);
        assert!(c.non_finite_input && c.acceleration.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn beyond_capacity_the_most_binding_barriers_are_kept() {
        let mut f = CbfFilter::<f64, 8>::new(CbfFilterParams { safety_distance: 1.0, ..Default::default() }).unwrap();
        assert_eq!(CbfFilter::<f64, 8>::barrier_capacity(), 1);
        let (lo, hi) = bounds(100.0);
        let sensed = [
            SensedNeighbour { id: 1, relative_position: Vec3::new(30.0, 0.0, 0.0), relative_velocity: Vec3::zeros() },
            SensedNeighbour { id: 2, relative_position: Vec3::new(0.0, 1.5, 0.0), relative_velocity: Vec3::zeros() },
        ];
        let obs =
            Observation { sensed: &sensed, ..Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::zeros())) };
        let c = f.filter(&obs, Vec3::new(0.0, -10.0, 0.0), lo, hi);
        assert_eq!((c.barriers, c.dropped), (2, 1));
        assert!((f.barriers()[0].barrier - 0.5).abs() < 1e-12);
        assert!(c.acceleration.y > -10.0);
    }

    #[test]
    fn a_recoverable_approach_is_feasible_with_the_braking_barrier_only() {
        // 10 m apart, closing at 5 m/s, D = 2 m, |a_k| <= 1 each: braking at 2 m/s^2 together
        // stops the pair in 6.25 m < 8 m, so a safe command exists; the ECBF at rate 0.5 asks
        // each drone for 1.5 m/s^2 (rhs = 1 (-5) + 0.25 (8) = -3, half) and is infeasible
        let sensed = [SensedNeighbour {
            id: 1,
            relative_position: Vec3::new(-10.0, 0.0, 0.0),
            relative_velocity: Vec3::new(5.0, 0.0, 0.0),
        }];
        let obs = Observation {
            sensed: &sensed,
            ..Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::new(2.5, 0.0, 0.0)))
        };
        let (lo, hi) = bounds(1.0);
        let params =
            CbfFilterParams { safety_distance: 2.0, rate: 0.5, braking_acceleration: 1.0, ..Default::default() };
        let mut ecbf = CbfFilter::<f64, 16>::new(params).unwrap();
        assert!(ecbf.filter(&obs, Vec3::zeros(), lo, hi).infeasible);
        let mut braking =
            CbfFilter::<f64, 16>::new(CbfFilterParams { barrier: BarrierKind::Braking, ..params }).unwrap();
        let c = braking.filter(&obs, Vec3::zeros(), lo, hi);
        assert!(!c.infeasible && c.status == SafetyStatus::Filtered, "{c:?}");
        // the half-space: -n^T a <= 1/2 (0.5 h + 2 (-5) / sqrt(32)), h = sqrt(32) - 5
        let root = 32f64.sqrt();
        let bound = 0.5 * (0.5 * (root - 5.0) - 10.0 / root);
        assert!((c.acceleration.x - bound).abs() < 1e-9, "{:?} vs {bound}", c.acceleration);
        assert!(c.acceleration.x >= -1.0);
    }

    #[test]
    fn a_general_polytope_bounds_the_command_and_the_brake() {
        // the box |a_k| <= 1 rotated by 45 degrees about z, as six general rows
        let h = core::f64::consts::FRAC_1_SQRT_2;
        let axes = [Vec3::new(h, h, 0.0), Vec3::new(-h, h, 0.0), Vec3::z()];
        let mut bound = InputPolytope::empty();
        for e in axes {
            bound.push(e, 1.0);
            bound.push(-e, 1.0);
        }
        let own = OwnState::new(Vec3::zeros(), Vec3::new(3.0, 0.0, 0.0));
        let mut f = filter::<f64>();
        let c = f.filter_in(&Observation::alone(0.0, own), Vec3::new(5.0, 0.0, 0.0), &bound);
        // the closest point of the rotated box to (5, 0, 0) is its corner (sqrt 2, 0, 0)
        assert!((c.acceleration - Vec3::new(2f64.sqrt(), 0.0, 0.0)).norm() < 1e-9, "{:?}", c.acceleration);
        assert!(bound.violation(&c.acceleration) <= 1e-9);
        // infeasible with the brake fallback: the point of the polytope farthest against v
        let sensed = [SensedNeighbour {
            id: 1,
            relative_position: Vec3::new(-3.0, 0.0, 0.0),
            relative_velocity: Vec3::new(10.0, 0.0, 0.0),
        }];
        let obs = Observation { sensed: &sensed, ..Observation::alone(0.0, own) };
        let mut brake = CbfFilter::<f64, 16>::new(CbfFilterParams {
            safety_distance: 2.0,
            fallback: InfeasibleFallback::Brake,
            ..Default::default()
        })
        .unwrap();
        let c = brake.filter_in(&obs, Vec3::zeros(), &bound);
        assert!(c.infeasible && c.status == SafetyStatus::Brake);
        assert!((c.acceleration - Vec3::new(-(2f64.sqrt()), 0.0, 0.0)).norm() < 1e-6, "{:?}", c.acceleration);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let bad = |p: CbfFilterParams<f64>| CbfFilter::<f64, 16>::new(p).is_err();
        assert!(bad(CbfFilterParams { safety_distance: 0.0, ..Default::default() }));
        assert!(bad(CbfFilterParams { share: 1.5, ..Default::default() }));
        assert!(bad(CbfFilterParams { rate: f64::NAN, ..Default::default() }));
        assert!(bad(CbfFilterParams { max_iterations: 0, ..Default::default() }));
        assert!(bad(CbfFilterParams { braking_acceleration: 0.0, ..Default::default() }));
        assert!(CbfFilter::<f64, 4>::new(CbfFilterParams::default()).is_err());
    }
}
