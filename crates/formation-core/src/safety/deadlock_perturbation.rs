//! Deterministic deadlock resolution for the safety filter: the right-hand rule. In a
//! symmetric swap the barriers of several neighbours cancel the nominal command and the
//! drones stop, each waiting for the others (Wang, Ames and Egerstedt, IEEE T-RO 2017,
//! section on deadlocks; Zhou, Wang, Bandyopadhyay and Schwager, RA-L 2017, the right-hand
//! rule). When the filter changed the previous command and the drone makes less progress
//! than `stall_speed` along its nominal direction, a tangential bias of size `bias` to the
//! right of that direction (horizontal, `d x e_z`) is added to the nominal command. Every
//! drone turns the same way, so the meeting becomes a roundabout. The bias goes through the
//! filter like the rest of the nominal command: the barriers and the bound still hold.

use crate::error::{ParamError, non_negative};
use crate::math::{Vec3, is_finite3};
use crate::real::Real;

/// Parameters of the right-hand-rule perturbation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RightHandRule<T: Real> {
    /// size of the tangential bias [m/s^2] (0: off)
    pub bias: T,
    /// progress along the nominal direction below which the drone counts as stalled [m/s]
    pub stall_speed: T,
}

impl<T: Real> RightHandRule<T> {
    /// Checks that both are finite and non-negative.
    pub fn new(bias: T, stall_speed: T) -> Result<Self, ParamError> {
        non_negative("deadlock_bias", bias)?;
        non_negative("deadlock_stall_speed", stall_speed)?;
        Ok(Self { bias, stall_speed })
    }

    /// `nominal` with the bias added when the drone is stalled behind the filter
    /// (`was_filtered`: the filter changed the previous command); unchanged otherwise.
    pub fn perturb(&self, nominal: Vec3<T>, velocity: &Vec3<T>, was_filtered: bool) -> Vec3<T> {
        if !was_filtered || self.bias <= T::zero() || !is_finite3(&nominal) || !is_finite3(velocity) {
            return nominal;
        }
        let horizontal = Vec3::new(nominal.x, nominal.y, T::zero());
        let size = horizontal.norm();
        if size <= T::default_epsilon() {
            return nominal;
        }
        let d = horizontal / size;
        if velocity.dot(&d) >= self.stall_speed {
            return nominal;
        }
        // to the right of d, seen from above (z up): d x e_z = (d_y, -d_x, 0)
        nominal + Vec3::new(d.y, -d.x, T::zero()) * self.bias
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stalled_filtered_drone_is_pushed_to_the_right() {
        let r = RightHandRule::new(1.0_f64, 0.5).unwrap();
        // wants to go +x, stopped: the bias points -y (right of +x with z up)
        let a = r.perturb(Vec3::new(4.0, 0.0, 0.3), &Vec3::zeros(), true);
        assert_eq!(a, Vec3::new(4.0, -1.0, 0.3));
    }

    #[test]
    fn progress_or_an_unchanged_command_leave_the_nominal_alone() {
        let r = RightHandRule::new(1.0_f32, 0.5).unwrap();
        let nominal = Vec3::new(0.0, 3.0, 0.0);
        assert_eq!(r.perturb(nominal, &Vec3::zeros(), false), nominal);
        assert_eq!(r.perturb(nominal, &Vec3::new(0.0, 0.6, 0.0), true), nominal);
        // moving sideways is not progress: still stalled
        assert_ne!(r.perturb(nominal, &Vec3::new(2.0, 0.0, 0.0), true), nominal);
        // a vertical command has no horizontal direction to turn from
        let up = Vec3::new(0.0, 0.0, 2.0);
        assert_eq!(r.perturb(up, &Vec3::zeros(), true), up);
        assert_eq!(RightHandRule::new(0.0_f32, 0.5).unwrap().perturb(nominal, &Vec3::zeros(), true), nominal);
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(RightHandRule::new(-1.0_f64, 0.5).is_err());
        assert!(RightHandRule::new(1.0_f64, f64::NAN).is_err());
    }
}
