//! The hook by which a safety filter changes a quadrotor controller's desired acceleration
//! before the attitude loop realises it (P2, P4: `a` goes through `thrust_vector` to a tilt
//! and a thrust; docs/safety.md, "Quadrotors").

use crate::controller::Controller;
use crate::math::Vec3;
use crate::observation::Observation;
use crate::real::Real;

/// Replaces a desired inertial acceleration [m/s^2] by the one to realise.
pub trait AccelerationFilter<T: Real> {
    /// The acceleration to realise for `desired`, given this tick's observation.
    fn filter(&mut self, obs: &Observation<'_, T>, desired: Vec3<T>) -> Vec3<T>;

    /// The command to give when the plant adds an estimated `disturbance` [m/s^2] to
    /// `commanded` (P2: the EDO's `d_hat`, cable tension included): the barriers concern the
    /// realised `commanded + disturbance`. `None`: keep `commanded` as it is. Default: `filter`
    /// on the realised acceleration, the disturbance taken off again (a filter whose bound
    /// concerns the command overrides this and shifts its bound by `disturbance`).
    fn filter_disturbed(
        &mut self,
        obs: &Observation<'_, T>,
        commanded: Vec3<T>,
        disturbance: Vec3<T>,
    ) -> Option<Vec3<T>> {
        Some(self.filter(obs, commanded + disturbance) - disturbance)
    }
}

/// No filter: the desired acceleration as it is (what `Controller::tick` uses).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Unfiltered;

impl<T: Real> AccelerationFilter<T> for Unfiltered {
    #[inline(always)]
    fn filter(&mut self, _obs: &Observation<'_, T>, desired: Vec3<T>) -> Vec3<T> {
        desired
    }

    #[inline(always)]
    fn filter_disturbed(&mut self, _obs: &Observation<'_, T>, _commanded: Vec3<T>, _d: Vec3<T>) -> Option<Vec3<T>> {
        None
    }
}

/// A controller whose position loop computes a desired acceleration that a filter may
/// change before the attitude loop; `tick` is `tick_filtered` with [`Unfiltered`].
pub trait FilteredTick<T: Real>: Controller<T> {
    /// One control period with `filter` applied to the position loop's acceleration.
    fn tick_filtered<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        dt: T,
        filter: &mut F,
    ) -> Self::Output;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::OwnState;

    #[test]
    fn the_unfiltered_hook_returns_the_desired_acceleration() {
        let obs = Observation::alone(0.0_f32, OwnState::new(Vec3::zeros(), Vec3::zeros()));
        let a = Vec3::new(1.0, -2.0, 3.0);
        assert_eq!(Unfiltered.filter(&obs, a), a);
        assert_eq!(Unfiltered.filter_disturbed(&obs, a, a), None);
    }
}
