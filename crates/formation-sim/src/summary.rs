//! The run summary (`summary.json`): every metric and each claim with its measured value.
//! It holds no wall-clock time, so two runs with the same scenario and seed give the same bytes.

use serde::Serialize;

use crate::claims::{ClaimResult, Verdict};
use crate::integrate::IntegrationStats;
use crate::metrics::{RunMetrics, RunMetricsSummary};
use crate::network::NetworkStats;
use crate::run_event::RunEvent;
pub use crate::run_status::{RunState, RunStatus};
use crate::scenario::Scenario;

/// What a run did and how it measured up.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// scenario name
    pub scenario: String,
    /// scenario file
    pub source: String,
    /// the run's id, the same as its log's (see [`crate::run_id`]); empty, and left out, when unknown
    #[serde(skip_serializing_if = "String::is_empty")]
    pub run_id: String,
    /// paper reproduced, if any
    pub paper: Option<String>,
    /// seed of the random streams
    pub seed: u64,
    /// simulated time [s]
    pub simulated_time: f64,
    /// how the run ended
    pub status: RunStatus,
    /// control period [s]
    pub control_period: f64,
    /// number of drones
    pub agents: usize,
    /// controller name
    pub controller: String,
    /// plant name
    pub plant: String,
    /// every metric
    pub metrics: RunMetricsSummary,
    /// the scenario's claims, checked
    pub claims: Vec<ClaimResult>,
    /// claims that hold
    pub claims_passed: usize,
    /// claims that do not
    pub claims_failed: usize,
    /// claims the run cannot tell (it did not complete, an empty window, no value)
    pub claims_not_evaluated: usize,
    /// communication counters
    pub network: NetworkStats,
    /// integrator counters
    pub integration: IntegrationStats,
    /// P3: fencing error, distances, links, bounds
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fencing: Option<crate::metrics::FencingSummary>,
    /// what the safety filters did (runs with `[safety] filter = "cbf"`)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub safety: Option<crate::safety::SafetySummary>,
    /// P2: the load, its cables (tensions, slack events) and the envelopes
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload: Option<crate::metrics::PayloadSummary>,
    /// what happened during the run, in time order: fault windows, non-finite readings,
    /// drones entering obstacles (left out when nothing did)
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<RunEvent>,
}

impl Summary {
    /// The summary of a run of `scenario` that completed at `simulated_time` (see
    /// [`Summary::with_status`] for one that did not).
    pub fn new(
        scenario: &Scenario,
        source: &str,
        metrics: &RunMetrics,
        network: NetworkStats,
        integration: IntegrationStats,
        simulated_time: f64,
    ) -> Self {
        let claims: Vec<ClaimResult> = scenario.claims.iter().map(|c| c.check(metrics)).collect();
        let mut summary = Self {
            scenario: scenario.name.clone(),
            source: source.to_string(),
            run_id: String::new(),
            paper: scenario.paper.clone(),
            seed: scenario.simulation.seed,
            simulated_time,
            status: RunStatus::completed(simulated_time),
            control_period: scenario.simulation.control_period,
            agents: scenario.agents.len(),
            controller: scenario.controller.name().to_string(),
            plant: scenario.plant.name().to_string(),
            metrics: metrics.summary(),
            claims_passed: 0,
            claims_failed: 0,
            claims_not_evaluated: 0,
            claims,
            network,
            integration,
            fencing: None,
            safety: None,
            payload: None,
            events: Vec::new(),
        };
        summary.judge();
        summary
    }

    /// The summary with the run's status, every claim judged again under it (a run that did
    /// not complete passes no claim).
    pub fn with_status(mut self, status: RunStatus) -> Self {
        self.status = status;
        self.judge();
        self
    }

    /// The summary of a run its caller stopped early, for `reason`.
    pub fn interrupted(self, reason: impl Into<String>) -> Self {
        let time = self.simulated_time;
        self.with_status(RunStatus::interrupted(time, reason))
    }

    /// True when no claim's verdict differs from what its scenario expects (`regression`).
    pub fn all_claims_hold(&self) -> bool {
        !self.claims.iter().any(|c| c.regression)
    }

    /// Judges every claim under the run's status, and counts the verdicts.
    fn judge(&mut self) {
        for c in &mut self.claims {
            c.judge(&self.status);
        }
        let count = |v: Verdict| self.claims.iter().filter(|c| c.verdict == v).count();
        self.claims_passed = count(Verdict::Holds);
        self.claims_failed = count(Verdict::Fails);
        self.claims_not_evaluated = count(Verdict::NotEvaluated);
    }

    /// Adds P3's figures and checks the scenario's P3 claims against them.
    pub fn with_fencing(mut self, scenario: &Scenario, fencing: &crate::metrics::FencingMetrics) -> Self {
        let f = fencing.summary();
        self.recheck(scenario, |c| c.check_fencing(&f));
        self.fencing = Some(f);
        self
    }

    /// Adds P2's load figures and checks the scenario's P2 claims against them.
    pub fn with_payload(mut self, scenario: &Scenario, payload: crate::metrics::PayloadSummary) -> Self {
        self.recheck(scenario, |c| c.check_payload(&payload));
        self.payload = Some(payload);
        self
    }

    /// Replaces each claim result that `check` measures, and recounts.
    fn recheck(&mut self, scenario: &Scenario, check: impl Fn(&crate::claims::ClaimConfig) -> Option<ClaimResult>) {
        for (c, result) in scenario.claims.iter().zip(self.claims.iter_mut()) {
            if let Some(r) = check(c) {
                *result = r;
            }
        }
        self.judge();
    }

    /// Adds the entries of drones into obstacles (`obstacle_entry` events, one per entry,
    /// with the stay's deepest penetration) and names them in the obstacle claims' `note`.
    pub fn with_obstacle_entries(mut self, entries: &[RunEvent]) -> Self {
        if entries.is_empty() {
            return self;
        }
        let deepest = entries.iter().filter_map(|e| e.depth).fold(0.0, f64::max);
        let first = &entries[0];
        let note = format!(
            "{} entr{} into obstacles, the first at t = {:.3} s (agent {}, obstacle {}), deepest {deepest:.3} m",
            entries.len(),
            if entries.len() == 1 { "y" } else { "ies" },
            first.time,
            first.agent.unwrap_or(0),
            first.obstacle.unwrap_or(0),
        );
        for c in self.claims.iter_mut().filter(|c| c.metric == crate::claims::ClaimMetric::MinObstacleClearance) {
            c.note = Some(note.clone());
        }
        self.events.extend_from_slice(entries);
        self
    }

    /// The events sorted by time (stably: those of one instant keep their order).
    pub fn with_events_in_order(mut self) -> Self {
        self.events.sort_by(|a, b| a.time.total_cmp(&b.time));
        self
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
