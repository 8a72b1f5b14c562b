//! P1, section 2.2: consensus estimation of the virtual leader's state
//! `xi_L = [x, y, h, V, chi, gamma]`:
//! `dxi_i^L/dt = (sum_j a_ij (xi_j^L - xi_i^L) + kappa (xi_d^L - xi_i^L)) / (sum_j a_ij + kappa)`
//! for pinned drones (`i in L`), without the `kappa` terms for the others.
//!
//! Reading (docs/papers.md (P1), R3): the printed update has no model of the leader's motion,
//! so a leader flying at 27 m/s leaves a steady lag of tens of metres; by default the estimate
//! is also propagated with the leader's kinematics (`x' = V cos(gamma) cos(chi)`, ...), which
//! removes that lag for a leader at constant speed, heading and path angle
//! (`propagate = false` gives the update as printed). Received estimates are aged by their
//! delay the same way. Angle differences are wrapped to `(-pi, pi]`.

use crate::error::{ParamError, positive};
use crate::math::{Vec3, cst};
use crate::message::{Received, SHARED_LEN};
use crate::model::{velocity_of, wrap_angle};
use crate::observation::LeaderReading;
use crate::real::Real;

/// Where the 6-state leader estimate sits in `Message::shared` (slots 0..6).
pub const LEADER_ESTIMATE_SLOTS: core::ops::Range<usize> = 0..6;
/// Where the sender's formation offset sits in `Message::shared` (slots 6..9).
pub const FORMATION_OFFSET_SLOTS: core::ops::Range<usize> = 6..9;

/// Parameters of the leader estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct LeaderEstimatorParams<T: Real> {
    /// pinning weight `kappa` of the direct leader link [-]
    pub kappa: T,
    /// rate of the normalised consensus update (P1 prints 1) [1/s]
    #[cfg_attr(feature = "serde", serde(default = "one"))]
    pub gain: T,
    /// propagate the estimate with the leader's kinematics (reading R3; false: as printed)
    #[cfg_attr(feature = "serde", serde(default = "yes"))]
    pub propagate: bool,
}

#[cfg(feature = "serde")]
fn one<T: Real>() -> T {
    T::one()
}
#[cfg(feature = "serde")]
fn yes() -> bool {
    true
}

impl<T: Real> Default for LeaderEstimatorParams<T> {
    fn default() -> Self {
        Self { kappa: T::one(), gain: T::one(), propagate: true }
    }
}

/// A 6-state leader estimate `[x, y, h, V, chi, gamma]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeaderState<T: Real> {
    /// position [m]
    pub position: Vec3<T>,
    /// speed [m/s]
    pub speed: T,
    /// heading [rad]
    pub heading: T,
    /// flight-path angle [rad]
    pub path_angle: T,
}

impl<T: Real> LeaderState<T> {
    /// Inertial velocity [m/s].
    pub fn velocity(&self) -> Vec3<T> {
        velocity_of(self.speed, self.heading, self.path_angle)
    }

    /// The six states in P1's order.
    pub fn to_array(&self) -> [T; 6] {
        [self.position.x, self.position.y, self.position.z, self.speed, self.heading, self.path_angle]
    }

    /// From P1's order; `None` when some value is not finite.
    pub fn from_slice(x: &[T]) -> Option<Self> {
        if x.len() < 6 || !x[..6].iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(Self { position: Vec3::new(x[0], x[1], x[2]), speed: x[3], heading: x[4], path_angle: x[5] })
    }

    /// `other - self`, angles wrapped.
    fn difference(&self, other: &Self) -> [T; 6] {
        let d = other.position - self.position;
        [
            d.x,
            d.y,
            d.z,
            other.speed - self.speed,
            wrap_angle(other.heading - self.heading),
            wrap_angle(other.path_angle - self.path_angle),
        ]
    }

    fn add_scaled(&mut self, d: &[T; 6], s: T) {
        self.position += Vec3::new(d[0], d[1], d[2]) * s;
        self.speed += d[3] * s;
        self.heading = wrap_angle(self.heading + d[4] * s);
        self.path_angle += d[5] * s;
    }

    /// Moved along its own kinematics for `age` seconds.
    fn aged(mut self, age: T) -> Self {
        self.position += self.velocity() * age;
        self
    }
}

impl<T: Real> From<LeaderReading<T>> for LeaderState<T> {
    fn from(r: LeaderReading<T>) -> Self {
        Self { position: r.position, speed: r.speed, heading: r.heading, path_angle: r.path_angle }
    }
}

/// One drone's consensus estimate of the leader.
#[derive(Clone, Copy, Debug)]
pub struct LeaderEstimator<T: Real> {
    params: LeaderEstimatorParams<T>,
    /// the estimate at the time of the last update
    estimate: Option<LeaderState<T>>,
    /// the estimate predicted for the next update (what is broadcast)
    predicted: Option<LeaderState<T>>,
}

/// What one update used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct EstimatorUpdate {
    /// neighbour estimates that entered the consensus
    pub used: u16,
    /// neighbour estimates skipped (not yet initialised, or not finite)
    pub skipped: u16,
}

impl<T: Real> LeaderEstimator<T> {
    /// Checks `kappa > 0` and `gain > 0`.
    pub fn new(params: LeaderEstimatorParams<T>) -> Result<Self, ParamError> {
        positive("kappa", params.kappa)?;
        positive("gain", params.gain)?;
        Ok(Self { params, estimate: None, predicted: None })
    }

    /// The estimate at the last update's time (`None` before the first update).
    pub fn estimate(&self) -> Option<LeaderState<T>> {
        self.estimate
    }

    /// Starts the estimate at `guess` (a drone's own state minus its offset, for example).
    pub fn reset(&mut self, guess: LeaderState<T>) {
        self.estimate = Some(guess);
        self.predicted = Some(guess);
    }

    /// The estimate as broadcast in `Message::shared[0..6]`: the prediction for the next
    /// control instant, when the message is sent (NaN while not initialised).
    pub fn write_shared(&self, shared: &mut [T; SHARED_LEN]) {
        let values = self.predicted.map_or([cst(f64::NAN); 6], |e| e.to_array());
        shared[LEADER_ESTIMATE_SLOTS].copy_from_slice(&values);
    }

    /// One step of `dt` at `time`: consensus over the received estimates, pinning to `leader`
    /// when this drone has the direct link. `fallback` starts an uninitialised estimate.
    pub fn update(
        &mut self,
        time: T,
        leader: Option<&LeaderReading<T>>,
        received: &[Received<T>],
        fallback: LeaderState<T>,
        dt: T,
    ) -> EstimatorUpdate {
        let mut out = EstimatorUpdate::default();
        let mut current = match (self.predicted, leader) {
            (Some(e), _) => e,
            (None, Some(l)) => LeaderState::from(*l),
            (None, None) => fallback,
        };
        let mut sum = [T::zero(); 6];
        let mut weight = T::zero();
        for r in received {
            let Some(e_j) = LeaderState::from_slice(&r.message.shared[LEADER_ESTIMATE_SLOTS]) else {
                out.skipped = out.skipped.saturating_add(1);
                continue;
            };
            if !(r.weight.is_finite() && r.weight > T::zero()) {
                out.skipped = out.skipped.saturating_add(1);
                continue;
            }
            let age = time - r.message.stamp;
            let e_j = if self.params.propagate && age.is_finite() && age > T::zero() { e_j.aged(age) } else { e_j };
            let d = current.difference(&e_j);
            for k in 0..6 {
                sum[k] += d[k] * r.weight;
            }
            weight += r.weight;
            out.used = out.used.saturating_add(1);
        }
        if let Some(l) = leader.map(|l| LeaderState::from(*l)).filter(|l| l.to_array().iter().all(|v| v.is_finite())) {
            let d = current.difference(&l);
            for k in 0..6 {
                sum[k] += d[k] * self.params.kappa;
            }
            weight += self.params.kappa;
        }
        if weight > T::zero() {
            // forward Euler of the normalised update; the step never overshoots the average
            let step = (self.params.gain * dt).min(T::one()) / weight;
            current.add_scaled(&sum, step);
        }
        current.speed = current.speed.max(cst(0.0));
        self.estimate = Some(current);
        self.predicted = Some(if self.params.propagate { current.aged(dt) } else { current });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::Message;

    fn leader(t: f64) -> LeaderReading<f64> {
        LeaderReading {
            position: Vec3::new(800.0, 800.0 + 27.0 * t, 800.0),
            speed: 27.0,
            heading: core::f64::consts::FRAC_PI_2,
            path_angle: 0.0,
        }
    }

    fn rx(e: &LeaderEstimator<f64>, stamp: f64) -> Received<f64> {
        let mut m = Message::new(0, stamp, Vec3::zeros(), Vec3::zeros());
        e.write_shared(&mut m.shared);
        Received { weight: 1.0, message: m }
    }

    #[test]
    fn a_chain_of_unpinned_drones_converges_to_the_moving_leader() {
        let p = LeaderEstimatorParams::default();
        let mut pinned = LeaderEstimator::new(p).unwrap();
        let mut follower = LeaderEstimator::new(p).unwrap();
        let guess = LeaderState { position: Vec3::new(0.0, 0.0, 0.0), speed: 20.0, heading: 0.0, path_angle: 0.1 };
        pinned.reset(guess);
        follower.reset(guess);
        let dt = 0.1;
        for k in 0..600 {
            let t = k as f64 * dt;
            let from_pinned = [rx(&pinned, t)];
            let from_follower = [rx(&follower, t)];
            pinned.update(t, Some(&leader(t)), &from_follower, guess, dt);
            follower.update(t, None, &from_pinned, guess, dt);
        }
        let e = follower.estimate().unwrap();
        let truth = LeaderState::from(leader(59.9));
        assert!((e.position - truth.position).norm() < 1.0, "{:?}", e.position - truth.position);
        assert!((e.speed - 27.0).abs() < 0.01 && (e.heading - truth.heading).abs() < 1e-3);
    }

    #[test]
    fn uninitialised_estimates_are_broadcast_as_nan_and_skipped() {
        let silent = LeaderEstimator::<f64>::new(LeaderEstimatorParams::default()).unwrap();
        let mut e = LeaderEstimator::new(LeaderEstimatorParams::default()).unwrap();
        let guess = LeaderState { position: Vec3::zeros(), speed: 25.0, heading: 0.0, path_angle: 0.0 };
        let u = e.update(0.0, None, &[rx(&silent, 0.0)], guess, 0.1);
        assert_eq!(u, EstimatorUpdate { used: 0, skipped: 1 });
        assert_eq!(e.estimate().unwrap().speed, 25.0);
    }

    #[test]
    fn non_positive_kappa_is_refused() {
        let p = LeaderEstimatorParams { kappa: 0.0_f32, ..Default::default() };
        assert_eq!(LeaderEstimator::new(p).unwrap_err(), ParamError::NotPositive { name: "kappa" });
    }
}
