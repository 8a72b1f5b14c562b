//! The run summary (`summary.json`): every metric and each claim with its measured value.
//! It holds no wall-clock time, so two runs with the same scenario and seed give the same bytes.

use serde::Serialize;

use crate::claims::ClaimResult;
use crate::integrate::IntegrationStats;
use crate::metrics::{RunMetrics, RunMetricsSummary};
use crate::network::NetworkStats;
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
}

impl Summary {
    /// The summary of a run of `scenario` that reached `simulated_time`.
    pub fn new(
        scenario: &Scenario,
        source: &str,
        metrics: &RunMetrics,
        network: NetworkStats,
        integration: IntegrationStats,
        simulated_time: f64,
    ) -> Self {
        let claims: Vec<ClaimResult> = scenario.claims.iter().map(|c| c.check(metrics)).collect();
        let claims_passed = claims.iter().filter(|c| c.pass).count();
        Self {
            scenario: scenario.name.clone(),
            source: source.to_string(),
            run_id: String::new(),
            paper: scenario.paper.clone(),
            seed: scenario.simulation.seed,
            simulated_time,
            control_period: scenario.simulation.control_period,
            agents: scenario.agents.len(),
            controller: scenario.controller.name().to_string(),
            plant: scenario.plant.name().to_string(),
            metrics: metrics.summary(),
            claims_failed: claims.len() - claims_passed,
            claims_passed,
            claims,
            network,
            integration,
            fencing: None,
            safety: None,
            payload: None,
        }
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
        self.claims_passed = self.claims.iter().filter(|c| c.pass).count();
        self.claims_failed = self.claims.len() - self.claims_passed;
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
