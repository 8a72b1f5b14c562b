//! What the world does to each drone: external forces and the wind at its position.

use formation_core::Vec3;

/// The disturbances acting on drone `agent` at time `t`.
pub trait Environment: Sync {
    /// explicit external force [N] (inertial frame)
    fn force(&self, agent: usize, t: f64) -> Vec3<f64>;
    /// wind velocity at the drone [m/s]
    fn wind(&self, agent: usize, t: f64) -> Vec3<f64>;
    /// explicit external force [N] in the drone's wind axes `[d_V, d_chi, d_gamma]`, if any
    /// (P0's `d_i0`; [`total_force`] turns it with the drone's velocity)
    fn wind_axis_force(&self, _agent: usize, _t: f64) -> Option<Vec3<f64>> {
        None
    }
    /// `force(agent, t)`, bit for bit, where it is the same for every agent at `t`: a
    /// swarm then evaluates it (its sines) once per instant instead of once per agent.
    fn uniform_force(&self, _t: f64) -> Option<Vec3<f64>> {
        None
    }
    /// `wind(agent, t)`, bit for bit, where it is the same for every agent at `t`.
    fn uniform_wind(&self, _t: f64) -> Option<Vec3<f64>> {
        None
    }
}

/// P0's `R_i d_i0`: `b = [d_V, d_chi, d_gamma]` in the inertial frame, the wind axes of a drone
/// flying at `velocity` (heading `chi = atan2(v_y, v_x)`, path angle `gamma = asin(v_z/|v|)`;
/// columns `e_V = v/|v|`, `e_chi = [-sin chi, cos chi, 0]`,
/// `e_gamma = [-sin gamma cos chi, -sin gamma sin chi, cos gamma]`). At rest the axes are inertial.
pub fn wind_axes_to_inertial(velocity: &Vec3<f64>, b: &Vec3<f64>) -> Vec3<f64> {
    let speed = velocity.norm();
    if speed <= 0.0 {
        return *b;
    }
    let horizontal = velocity.x.hypot(velocity.y);
    let (cos_chi, sin_chi) =
        if horizontal > 0.0 { (velocity.x / horizontal, velocity.y / horizontal) } else { (1.0, 0.0) };
    let (sin_gamma, cos_gamma) = (velocity.z / speed, horizontal / speed);
    let e_v = Vec3::new(cos_chi * cos_gamma, sin_chi * cos_gamma, sin_gamma);
    let e_chi = Vec3::new(-sin_chi, cos_chi, 0.0);
    let e_gamma = Vec3::new(-sin_gamma * cos_chi, -sin_gamma * sin_chi, cos_gamma);
    e_v * b.x + e_chi * b.y + e_gamma * b.z
}

/// The inertial force on `agent` at `t` [N]: `force` plus the wind-axis force turned with the
/// drone's `velocity` (evaluated only when there is one).
pub fn total_force<E: Environment + ?Sized>(
    env: &E,
    agent: usize,
    t: f64,
    velocity: impl FnOnce() -> Vec3<f64>,
) -> Vec3<f64> {
    let f = env.force(agent, t);
    match env.wind_axis_force(agent, t) {
        None => f,
        Some(b) => f + wind_axes_to_inertial(&velocity(), &b),
    }
}

/// No force, no wind.
#[derive(Clone, Copy, Debug, Default)]
pub struct CalmAir;

impl Environment for CalmAir {
    fn force(&self, _agent: usize, _t: f64) -> Vec3<f64> {
        Vec3::zeros()
    }

    fn wind(&self, _agent: usize, _t: f64) -> Vec3<f64> {
        Vec3::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3<f64>, b: Vec3<f64>) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn wind_axes_follow_the_velocity() {
        // heading north, level: along-track is +y, the heading normal points west
        let north = Vec3::new(0.0, 60.0, 0.0);
        assert!(close(wind_axes_to_inertial(&north, &Vec3::new(1.0, 0.0, 0.0)), Vec3::new(0.0, 1.0, 0.0)));
        assert!(close(wind_axes_to_inertial(&north, &Vec3::new(0.0, 1.0, 0.0)), Vec3::new(-1.0, 0.0, 0.0)));
        assert!(close(wind_axes_to_inertial(&north, &Vec3::new(0.0, 0.0, 1.0)), Vec3::z()));
        // climbing at 45 degrees towards east: the path-angle normal leans back
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let climb = Vec3::new(50.0, 0.0, 50.0);
        assert!(close(wind_axes_to_inertial(&climb, &Vec3::new(0.0, 0.0, 1.0)), Vec3::new(-h, 0.0, h)));
        // the columns are orthonormal: the norm is kept
        let b = Vec3::new(15.0, -10.0, 5.0);
        let v = Vec3::new(40.0, -25.0, 8.0);
        assert!((wind_axes_to_inertial(&v, &b).norm() - b.norm()).abs() < 1e-12);
        // at rest the axes are inertial
        assert_eq!(wind_axes_to_inertial(&Vec3::zeros(), &b), b);
    }
}
