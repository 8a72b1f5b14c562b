//! What the simulator hands the recorder at every recorded step.

/// The state and command of one agent at one recorded step.
#[derive(Clone, Debug, PartialEq)]
pub struct AgentFrame {
    /// position in the world frame [m]
    pub position: [f64; 3],
    /// velocity in the world frame [m/s]
    pub velocity: [f64; 3],
    /// attitude (roll, pitch, yaw for a quadrotor; the plant's angles otherwise) [rad]
    pub attitude: [f64; 3],
    /// the body frame's orientation in the world frame, a unit quaternion `[x, y, z, w]`
    /// (from `attitude` by the plant's convention; the `/tf` transform `world` -> `agent/<i>`)
    pub orientation: [f64; 4],
    /// the applied command, in the plant's own units
    pub command: [f64; 3],
    /// control effort of the tick, in the controller's measure (P0: manoeuvring force beyond trim [N])
    pub effort: f64,
    /// the command's breakdown, in the order of [`RecordMeta::term_names`](super::RecordMeta::term_names)
    pub terms: Vec<[f64; 3]>,
    /// the true disturbance force [N]
    pub disturbance: [f64; 3],
    /// the observer's disturbance estimate [N], where the controller has an observer
    pub disturbance_estimate: Option<[f64; 3]>,
    /// the command hit its saturation limit
    pub saturated: bool,
    /// the controller received a non-finite input and fell back to its safe command
    pub non_finite_input: bool,
    /// the agent is inside another agent's (or an obstacle's) barrier
    pub barrier_breached: bool,
}

/// The swarm-wide metrics at one recorded step.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricsFrame {
    /// minimum pairwise distance between agents [m]
    pub min_distance: f64,
    /// the agents `[i, j]` at the minimum distance
    pub min_pair: [usize; 2],
    /// synchronisation error mu(t)
    pub sync_error: f64,
    /// formation error, where the scenario defines a formation [m]
    pub formation_error: Option<f64>,
    /// `|d_i - d_hat_i|` per agent [N]; empty when the controller has no observer
    pub disturbance_error: Vec<f64>,
    /// number of communication links up at this step
    pub link_count: usize,
}

/// One recorded step: the time, every agent, and the metrics.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// simulation time [s], finite, non-negative and increasing from frame to frame
    pub time: f64,
    /// one entry per agent, in agent order
    pub agents: Vec<AgentFrame>,
    /// the swarm-wide metrics
    pub metrics: MetricsFrame,
}
