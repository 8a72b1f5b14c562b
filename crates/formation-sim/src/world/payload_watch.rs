//! P2: the slung load watched at every control step, for `summary.json`, P2's claims and the
//! `/payload` channel of the log: cable tensions (and slack events, when a tension turns
//! negative), the closest drone to the load, the load against its reference `zeta_l^d`, the
//! errors against their prescribed envelopes (P2 eqs. (16)-(18)) and P2 Table 4's position
//! and attitude MSE (errors to the formation slot `zeta_l^d + delta_i`, as `formation compare` tabulates them).

use std::any::Any;

use formation_core::Vec3;
use formation_core::formation::load_trajectory::LoadTrajectoryParams;

use crate::agent::TickRecord;
pub use crate::metrics::payload_summary::{MAX_SLACK_EVENTS, PayloadSummary, SlackEvent};
use crate::plant::slung_load_reading::SlungLoadReading;
use crate::plant::{AnyPlant, Environment};
use crate::record::{PayloadFrame, RecordError, Recorder, SceneObject};
use crate::scenario::Scenario;
use crate::summary::Summary;
use crate::world::load_scene::load_objects;
use crate::world::{StepState, WorldExtension};

/// The watch of one run.
#[derive(Clone, Debug)]
pub struct PayloadWatch {
    reference: Option<LoadTrajectoryParams<f64>>,
    offsets: Vec<Vec3<f64>>,
    cable_length: f64,
    last: Option<(f64, SlungLoadReading)>,
    samples: usize,
    min_tension: f64,
    slack_samples: usize,
    open: Vec<Option<SlackEvent>>,
    events: Vec<SlackEvent>,
    closed_events: usize,
    drift: f64,
    min_load_distance: f64,
    load_error_max: f64,
    load_error_sq: f64,
    envelope_samples: usize,
    position_outside: usize,
    attitude_outside: usize,
    position_sq: f64,
    attitude_sq: f64,
    /// the drones at the last sample, the cables' upper ends in the log's scene
    drones: Vec<Vec3<f64>>,
    /// the largest cable tension so far [N], the red end of the scene's colour scale
    max_tension: f64,
}

fn term(tick: &TickRecord, name: &str) -> Option<Vec3<f64>> {
    tick.names.iter().position(|n| *n == name).and_then(|k| tick.terms.get(k)).map(|t| Vec3::from(*t))
}

/// Some component of `e` lies on or outside `(lower, upper)`.
fn outside(e: Vec3<f64>, upper: Vec3<f64>, lower: Vec3<f64>) -> bool {
    (0..3).any(|k| e[k] >= upper[k] || e[k] <= lower[k])
}

impl PayloadWatch {
    /// The watch of a load hanging from cables of `cable_length` under drones whose formation
    /// slots are `offsets` from the load's reference (`None`: the controller has none).
    pub fn new(reference: Option<LoadTrajectoryParams<f64>>, offsets: Vec<Vec3<f64>>, cable_length: f64) -> Self {
        let n = offsets.len();
        Self {
            reference,
            offsets,
            cable_length,
            last: None,
            samples: 0,
            min_tension: f64::INFINITY,
            slack_samples: 0,
            open: vec![None; n],
            events: Vec::new(),
            closed_events: 0,
            drift: 0.0,
            min_load_distance: f64::INFINITY,
            load_error_max: 0.0,
            load_error_sq: 0.0,
            envelope_samples: 0,
            position_outside: 0,
            attitude_outside: 0,
            position_sq: 0.0,
            attitude_sq: 0.0,
            drones: Vec::with_capacity(n),
            max_tension: 0.0,
        }
    }

    /// The load reference at `t`, where the controller has one.
    pub fn reference(&self, t: f64) -> Option<Vec3<f64>> {
        self.reference.as_ref().map(|r| r.at(t).position)
    }

    /// Samples the step that starts at `t`: the plant at `x` with `inputs` held, the drones
    /// at `positions`, their controllers' `ticks`.
    #[allow(clippy::too_many_arguments)] // the simulator's own state, handed over as it is
    pub fn sample<E: Environment>(
        &mut self,
        t: f64,
        plant: &AnyPlant,
        x: &[f64],
        inputs: &[formation_core::Actuation<f64>],
        env: &E,
        positions: &[Vec3<f64>],
        ticks: &[TickRecord],
    ) {
        let AnyPlant::SlungLoad(p) = plant else { return };
        let r = p.reading(t, x, inputs, env);
        self.drones.clear();
        self.drones.extend_from_slice(positions);
        self.max_tension = r.tensions.iter().copied().filter(|f| f.is_finite()).fold(self.max_tension, f64::max);
        self.watch_drones(t, &r, positions, ticks);
        self.watch_reading(t, r);
    }

    /// The cables of reading `r` at `t`: tensions, slack stretches, drift.
    fn watch_reading(&mut self, t: f64, r: SlungLoadReading) {
        self.samples += 1;
        let mut any_slack = false;
        for (i, &f) in r.tensions.iter().enumerate() {
            self.min_tension = self.min_tension.min(f);
            let slack = f < 0.0;
            any_slack |= slack;
            let Some(open) = self.open.get_mut(i) else { continue };
            match (open.as_mut(), slack) {
                (Some(e), true) => {
                    e.end = t;
                    e.min_tension = e.min_tension.min(f);
                }
                (None, true) => *open = Some(SlackEvent { cable: i, start: t, end: t, min_tension: f }),
                (Some(_), false) => {
                    if let Some(mut e) = open.take() {
                        e.end = t;
                        self.closed_events += 1;
                        if self.events.len() < MAX_SLACK_EVENTS {
                            self.events.push(e);
                        }
                    }
                }
                (None, false) => {}
            }
        }
        self.slack_samples += usize::from(any_slack);
        for l in &r.cable_lengths {
            self.drift = self.drift.max((l - self.cable_length).abs());
        }
        self.last = Some((t, r));
    }

    /// The drones at `positions` against the load of `r`, its reference and their envelopes.
    fn watch_drones(&mut self, t: f64, r: &SlungLoadReading, positions: &[Vec3<f64>], ticks: &[TickRecord]) {
        for p in positions {
            self.min_load_distance = self.min_load_distance.min((p - r.load_position).norm());
        }
        if let Some(rl) = self.reference(t) {
            let e = (r.load_position - rl).norm();
            self.load_error_max = self.load_error_max.max(e);
            self.load_error_sq += e * e;
            let n = positions.len().max(1) as f64;
            for (p, offset) in positions.iter().zip(&self.offsets) {
                self.position_sq += (rl + offset - p).norm_squared() / n;
            }
        }
        let envelopes: Option<Vec<_>> = ticks
            .iter()
            .map(|tick| {
                Some((
                    (term(tick, "position_error")?, term(tick, "position_upper")?, term(tick, "position_lower")?),
                    (term(tick, "attitude_error")?, term(tick, "attitude_upper")?, term(tick, "attitude_lower")?),
                ))
            })
            .collect();
        if let Some(envelopes) = envelopes.filter(|e| !e.is_empty()) {
            self.envelope_samples += 1;
            let n = envelopes.len() as f64;
            for ((e, u, l), (a, au, al)) in envelopes {
                self.position_outside += usize::from(outside(e, u, l));
                self.attitude_outside += usize::from(outside(a, au, al));
                self.attitude_sq += a.norm_squared() / n;
            }
        }
    }

    /// The `/payload` message of the step last sampled, if it was at `t`.
    pub fn frame(&self, t: f64) -> Option<PayloadFrame> {
        let (time, r) = self.last.as_ref().filter(|(time, _)| *time == t)?;
        let v = |v: &Vec3<f64>| -> [f64; 3] { (*v).into() };
        let slack: Vec<bool> = r.tensions.iter().map(|f| *f < 0.0).collect();
        Some(PayloadFrame {
            time: *time,
            slack_count: slack.iter().filter(|s| **s).count(),
            slack,
            load_position: v(&r.load_position),
            load_velocity: v(&r.load_velocity),
            load_reference: self.reference(t).as_ref().map(v),
            tensions: r.tensions.clone(),
            cable_lengths: r.cable_lengths.clone(),
            cable_forces: r.cable_forces.iter().map(v).collect(),
            wind: v(&r.wind),
            fault_forces: r.fault_forces.iter().map(v).collect(),
            downwash: v(&r.downwash),
        })
    }

    /// The summary so far (a slack stretch still open ends at the last step).
    pub fn summary(&self) -> PayloadSummary {
        let mut events = self.events.clone();
        events.extend(self.open.iter().flatten().copied());
        events.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.cable.cmp(&b.cable)));
        events.truncate(MAX_SLACK_EVENTS);
        let still_open = self.open.iter().flatten().count();
        let steps = self.samples.max(1) as f64;
        let with_reference = |x: f64| if self.reference.is_some() && self.samples > 0 { x } else { f64::NAN };
        let with_envelopes = |x: f64| if self.envelope_samples > 0 { x } else { f64::NAN };
        PayloadSummary {
            samples: self.samples,
            min_cable_tension: self.min_tension,
            slack_samples: self.slack_samples,
            slack_event_count: self.closed_events + still_open,
            slack_events: events,
            max_cable_drift: self.drift,
            min_load_distance: self.min_load_distance,
            max_load_error: with_reference(self.load_error_max),
            rms_load_error: with_reference((self.load_error_sq / steps).sqrt()),
            position_envelope_violations: with_envelopes(self.position_outside as f64),
            attitude_envelope_violations: with_envelopes(self.attitude_outside as f64),
            position_mse: with_reference(self.position_sq / steps),
            attitude_mse: with_envelopes(self.attitude_sq / self.envelope_samples.max(1) as f64),
        }
    }
}

/// P2's load in the simulation: watched after every step, its `/payload` frame logged with
/// the step's frame, its figures summarised.
impl WorldExtension for PayloadWatch {
    fn sample(&mut self, step: &StepState<'_>) {
        let StepState { time, plant, x, inputs, world, positions, ticks, .. } = *step;
        PayloadWatch::sample(self, time, plant, x, inputs, world, positions, ticks);
    }

    fn record(&self, t: f64, recorder: &mut Recorder) -> Result<(), RecordError> {
        match self.frame(t) {
            Some(p) => recorder.write_payload(&p),
            None => Ok(()),
        }
    }

    /// Draws the load and its cables at every frame.
    fn scene_objects(&self, t: f64, objects: &mut Vec<SceneObject>) {
        if let Some(p) = self.frame(t) {
            objects.extend(load_objects(&p, &self.drones, self.max_tension));
        }
    }

    fn summarise(&self, scenario: &Scenario, summary: Summary) -> Summary {
        summary.with_payload(scenario, self.summary())
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p2() -> Scenario {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/p2_slung_load_transport.toml");
        Scenario::from_file(path).expect("the shipped P2 scenario loads")
    }

    #[test]
    fn slack_stretches_open_and_close_with_the_sign_of_the_tension() {
        let s = p2();
        let mut w = PayloadWatch::new(None, s.agents.iter().map(|a| a.offset()).collect(), 3.0);
        // drive the bookkeeping directly: cable 1 slack at steps 2..4, cable 3 from step 5 to the end
        let tensions = [[1.0, 1.0, 1.0, 1.0], [1.0, -0.1, 1.0, 1.0], [1.0, -0.3, 1.0, 1.0], [1.0, 0.2, 1.0, -0.05]];
        for (t, row) in [0.1, 0.2, 0.3, 0.4].into_iter().zip(&tensions) {
            let r = SlungLoadReading {
                load_position: Vec3::zeros(),
                load_velocity: Vec3::zeros(),
                tensions: row.to_vec(),
                cable_lengths: vec![3.0; 4],
                cable_forces: vec![Vec3::zeros(); 4],
                wind: Vec3::zeros(),
                fault_forces: vec![Vec3::zeros(); 4],
                downwash: Vec3::zeros(),
            };
            w.watch_reading(t, r);
        }
        let s = w.summary();
        assert_eq!(s.slack_samples, 3);
        assert_eq!(s.slack_event_count, 2);
        assert_eq!(s.min_cable_tension, -0.3);
        assert_eq!(
            s.slack_events,
            vec![
                SlackEvent { cable: 1, start: 0.2, end: 0.4, min_tension: -0.3 },
                SlackEvent { cable: 3, start: 0.4, end: 0.4, min_tension: -0.05 },
            ]
        );
        assert_eq!(w.frame(0.4).map(|f| f.slack), Some(vec![false, false, false, true]));
        assert_eq!(w.frame(0.3), None, "only the step last sampled has a frame");
    }
}
