//! P2's load and cables as `/scene` objects: the load as a ball, each cable a segment from
//! its drone to the load, coloured by its tension (blue slack-free and light, red at the
//! largest tension of the run so far, grey when the rigid model makes it push: slack).

use formation_core::Vec3;

use crate::record::{PayloadFrame, SceneObject, SceneShape};

/// Drawn radius of the load (the plant's load is a point mass) [m].
const LOAD_RADIUS: f64 = 0.25;

const LOAD: [f64; 4] = [0.9, 0.6, 0.1, 1.0];
const LIGHT: [f64; 4] = [0.2, 0.4, 1.0, 1.0];
const HEAVY: [f64; 4] = [1.0, 0.1, 0.1, 1.0];
const SLACK: [f64; 4] = [0.6, 0.6, 0.6, 1.0];
const IDENTITY: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

/// The colour of a cable of `tension` when the largest tension so far is `max_tension` [N].
fn tension_color(tension: f64, max_tension: f64) -> [f64; 4] {
    if tension < 0.0 || !tension.is_finite() {
        return SLACK;
    }
    let s = if max_tension > 0.0 { (tension / max_tension).clamp(0.0, 1.0) } else { 0.0 };
    core::array::from_fn(|k| LIGHT[k] + s * (HEAVY[k] - LIGHT[k]))
}

/// The entities `load` and `cables` of `payload`, the drones at `drones`.
pub(crate) fn load_objects(payload: &PayloadFrame, drones: &[Vec3<f64>], max_tension: f64) -> [SceneObject; 2] {
    let load = payload.load_position;
    let mut points = Vec::with_capacity(2 * drones.len());
    let mut colors = Vec::with_capacity(2 * drones.len());
    for (p, tension) in drones.iter().zip(&payload.tensions) {
        let c = tension_color(*tension, max_tension);
        points.extend([(*p).into(), load]);
        colors.extend([c, c]);
    }
    [
        SceneObject {
            id: "load".into(),
            shape: SceneShape::Ball { radius: LOAD_RADIUS },
            position: load,
            orientation: IDENTITY,
            color: LOAD,
        },
        SceneObject {
            id: "cables".into(),
            shape: SceneShape::Segments { points, colors },
            position: [0.0; 3],
            orientation: IDENTITY,
            color: LIGHT,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cable_colours_run_from_light_to_heavy_and_grey_when_slack() {
        assert_eq!(tension_color(0.0, 10.0), LIGHT);
        let full = tension_color(10.0, 10.0);
        assert!(full.iter().zip(HEAVY).all(|(a, b)| (a - b).abs() < 1e-12), "{full:?}");
        assert_eq!(tension_color(-1.0, 10.0), SLACK);
        assert_eq!(tension_color(f64::NAN, 10.0), SLACK);
        let half = tension_color(5.0, 10.0);
        assert!((half[0] - 0.6).abs() < 1e-12 && (half[2] - 0.55).abs() < 1e-12);
    }
}
