//! P0, section 3.3: the delayed velocity consensus `-sum_j c_ij (v_i(t) - v_j(t - T_ij(t)))`.
//!
//! The weights `c_ij` come with each received message (the receiver's own link table);
//! the delayed `v_j(t - T_ij(t))` is what the message carries.

use crate::math::{Vec3, cst, is_finite3};
use crate::message::Received;
use crate::real::Real;

/// The consensus force and how many messages entered it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConsensusTerm<T: Real> {
    /// `-sum_j c_ij (v_i - v_j(t - T_ij))` [N]
    pub force: Vec3<T>,
    /// messages skipped because their content or weight was not finite
    pub skipped: u16,
}

/// The consensus term of drone `i` moving at `own_velocity` from the messages it received.
pub fn velocity_consensus<T: Real>(own_velocity: &Vec3<T>, received: &[Received<T>]) -> ConsensusTerm<T> {
    let mut force = Vec3::zeros();
    let mut skipped = 0u16;
    for r in received {
        let v_j = r.message.velocity;
        let term = (own_velocity - v_j) * r.weight;
        // a finite sum of the term's components proves `v_j` and the weight finite (a
        // non-finite input makes a component infinite or NaN), so the exact test runs only
        // when that sum is not finite: the same sum and skips as testing every input first
        if (term.x + term.y + term.z).abs() < cst(f64::INFINITY) || (is_finite3(&v_j) && r.weight.is_finite()) {
            force -= term;
        } else {
            skipped = skipped.saturating_add(1);
        }
    }
    ConsensusTerm { force, skipped }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::Message;

    fn msg(sender: u16, weight: f64, v: Vec3<f64>) -> Received<f64> {
        Received { weight, message: Message::new(sender, 0.0, Vec3::zeros(), v) }
    }

    #[test]
    fn consensus_pulls_towards_the_weighted_neighbour_velocities() {
        let v_i = Vec3::new(10.0, 0.0, 0.0);
        let rx = [msg(1, 2.0, Vec3::new(12.0, 0.0, 0.0)), msg(2, 1.0, Vec3::new(10.0, 3.0, 0.0))];
        let t = velocity_consensus(&v_i, &rx);
        assert_eq!(t.force, Vec3::new(4.0, 3.0, 0.0));
        assert_eq!(t.skipped, 0);
    }

    #[test]
    fn agreement_gives_no_force() {
        let v = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(velocity_consensus(&v, &[msg(1, 5.0, v), msg(3, 0.5, v)]).force, Vec3::zeros());
        assert_eq!(velocity_consensus::<f64>(&v, &[]).force, Vec3::zeros());
    }

    #[test]
    fn non_finite_messages_are_skipped_and_counted() {
        let v_i = Vec3::new(1.0, 0.0, 0.0);
        let t = velocity_consensus(&v_i, &[msg(1, 1.0, Vec3::new(f64::NAN, 0.0, 0.0)), msg(2, f64::INFINITY, v_i)]);
        assert_eq!(t.force, Vec3::zeros());
        assert_eq!(t.skipped, 2);
    }

    #[test]
    fn finite_messages_whose_term_overflows_still_count() {
        // the fast test (a finite sum of the term) fails here, the exact one must not skip
        let v_i = Vec3::new(1.0_f32, 0.0, 0.0);
        let t = velocity_consensus(&v_i, &[msg32(1, 3.0e38, Vec3::new(-2.0, 0.0, 0.0))]);
        assert_eq!(t.skipped, 0);
        assert_eq!(t.force.x, f32::NEG_INFINITY, "the same overflow as the term itself");
        // a NaN weight on an agreeing neighbour: term NaN, skipped
        assert_eq!(velocity_consensus(&v_i, &[msg32(2, f32::NAN, v_i)]).skipped, 1);
    }

    fn msg32(sender: u16, weight: f32, v: Vec3<f32>) -> Received<f32> {
        Received { weight, message: Message::new(sender, 0.0, Vec3::zeros(), v) }
    }
}
