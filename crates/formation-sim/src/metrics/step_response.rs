//! P4 Table 4 and the step tests: rise time, settling time and overshoot of one axis's
//! response, defined in docs/papers.md (P4) (M3 to M5).

use serde::Serialize;

/// The step-response figures of one signal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepResponse {
    /// 10 % to 90 % of the step [s]; `None` when 90 % is never reached
    pub rise_time: Option<f64>,
    /// first time after which the signal stays within `band` of the step around the
    /// target [s, from the start]; `None` when it is outside the band at the end
    pub settling_time: Option<f64>,
    /// largest excursion beyond the target, in % of the step
    pub overshoot_percent: f64,
    /// largest value in the direction of the step
    pub peak: f64,
}

/// The response `values(times)` to a step from `initial` to `target`; `band` is the
/// settling band as a fraction of `|target - initial|` (0.02 for 2 %).
pub fn step_response(times: &[f64], values: &[f64], initial: f64, target: f64, band: f64) -> StepResponse {
    let step = target - initial;
    let dir = step.signum();
    let frac = |y: f64| if step == 0.0 { 1.0 } else { (y - initial) / step };
    let t10 = times.iter().zip(values).find(|(_, y)| frac(**y) >= 0.1).map(|(t, _)| *t);
    let t90 = times.iter().zip(values).find(|(_, y)| frac(**y) >= 0.9).map(|(t, _)| *t);
    let rise_time = match (t10, t90) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let tol = band * step.abs();
    let outside = values.iter().rposition(|y| (y - target).abs() > tol || !y.is_finite());
    let settling_time = match outside {
        None => times.first().copied(),
        Some(k) if k + 1 < times.len() => Some(times[k + 1]),
        Some(_) => None,
    };
    let peak = values.iter().fold(initial, |m, y| if (y - m) * dir > 0.0 { *y } else { m });
    let overshoot_percent = if step == 0.0 { 0.0 } else { ((peak - target) / step * 100.0).max(0.0) };
    StepResponse { rise_time, settling_time, overshoot_percent, peak }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_response_has_the_textbook_figures() {
        let times: Vec<f64> = (0..10_000).map(|k| k as f64 * 0.001).collect();
        let values: Vec<f64> = times.iter().map(|t| 2.0 * (1.0 - (-t).exp())).collect();
        let r = step_response(&times, &values, 0.0, 2.0, 0.02);
        assert!((r.rise_time.unwrap() - 9f64.ln()).abs() < 2e-3);
        assert!((r.settling_time.unwrap() - 50f64.ln()).abs() < 2e-3);
        assert_eq!(r.overshoot_percent, 0.0);
    }

    #[test]
    fn an_oscillation_that_never_settles_has_no_settling_time() {
        let times: Vec<f64> = (0..1000).map(|k| k as f64 * 0.01).collect();
        let values: Vec<f64> = times.iter().map(|t| -1.0 - (3.0 * t).sin()).collect();
        let r = step_response(&times, &values, 0.0, -1.0, 0.02);
        assert_eq!(r.settling_time, None);
        assert!((r.overshoot_percent - 100.0).abs() < 0.1);
    }
}
