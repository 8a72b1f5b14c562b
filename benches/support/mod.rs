//! What every bench shares: the controllers under test, built as a firmware would build
//! them, and a reproducible observation with `n` neighbours.
//!
//! Adding a controller to every bench is one line in [`for_each_controller!`].

#![allow(dead_code)]

use formation_core::control::{
    CollisionFreeFormation, ConsensusFormation, ImprovedSmc, Pbsmc, SlungLoadTransport, TargetFencing,
};
use formation_core::observation::TargetReading;
use formation_core::{Message, Observation, ObstacleReading, OwnState, Real, Received, SensedNeighbour, Vec3};

/// Neighbour counts every controller tick is measured at.
pub const NEIGHBOURS: [usize; 5] = [1, 4, 9, 16, 32];

/// The control period of every bench [s] (P0: 100 Hz).
pub const DT: f64 = 0.01;

/// Calls `$m!(name, [obstacle counts])` once per controller: `support::name::<T>()`
/// builds the controller in scalar `T`; the obstacle counts are the ones its tick is
/// measured at (`[0]` for controllers that read no obstacles).
///
/// Add a controller here, one line, and every bench (time, instructions, stack,
/// allocation) measures it.
#[macro_export]
macro_rules! for_each_controller {
    ($m:ident) => {
        $m!(p0_collision_free_formation, [0]);
        $m!(p1_pbsmc, [0]);
        $m!(p1_consensus_formation, [0]);
        $m!(p1_improved_smc, [0]);
        $m!(p4_cascade_pid, [0]);
        $m!(p4_delay_synchronization, [0]);
        $m!(p2_slung_load_transport, [0]);
        $m!(p3_target_fencing, [0, 4, 16]);
    };
}

/// The scalar constant `x`.
pub fn c<T: Real>(x: f64) -> T {
    formation_core::math::cst(x)
}

pub use formation_firmware_example::cases::{P4CascadePid, P4DelaySynchronization, own_state, target};

/// `$name::<T>()`: the firmware image's case of the same name (its gains, states and warm
/// starts, so the host and the M4F counts are of one tick), its parameters refused loudly.
macro_rules! controllers_of_the_image {
    ($($name:ident: $ty:ty, $what:literal;)*) => {$(
        #[doc = concat!("The ", $what, " controller of the firmware image's cases (`cases::", stringify!($name), "`).")]
        pub fn $name<T: Real>() -> $ty {
            formation_firmware_example::cases::$name::<T>()
                .unwrap_or_else(|| panic!("{} parameters are refused", $what))
        }
    )*};
}

controllers_of_the_image! {
    p0_collision_free_formation: CollisionFreeFormation<T>, "P0";
    p1_pbsmc: Pbsmc<T>, "P1 PBSMC";
    p1_consensus_formation: ConsensusFormation<T>, "P1 CC";
    p1_improved_smc: ImprovedSmc<T>, "P1 ISMC";
    p4_cascade_pid: P4CascadePid<T>, "P4 PID";
    p4_delay_synchronization: P4DelaySynchronization<T>, "P4 synchronisation";
    p2_slung_load_transport: SlungLoadTransport<T>, "P2";
    p3_target_fencing: TargetFencing<T>, "P3";
}

/// Most neighbours or obstacles a [`Case`] holds.
pub const MAX_INPUTS: usize = 32;

/// The inputs of one tick with `neighbours` neighbours (each both heard over the network
/// and sensed on board) and `obstacles` obstacles, all outside P0's 10 m safety distance,
/// so every tick runs the common path; owns the buffers an `Observation` borrows, in
/// fixed arrays (no heap: dropping a case costs nothing inside a measurement).
#[derive(Clone, Copy, Debug)]
pub struct Case<T: Real> {
    /// own state
    pub own: OwnState<T>,
    /// messages received (the first `neighbours`)
    pub received: [Received<T>; MAX_INPUTS],
    /// neighbours sensed (the first `neighbours`)
    pub sensed: [SensedNeighbour<T>; MAX_INPUTS],
    /// obstacles sensed (the first `obstacles`)
    pub obstacles: [ObstacleReading<T>; MAX_INPUTS],
    /// the target measurement ([`target`])
    pub target: TargetReading<T>,
    /// neighbours in use
    pub neighbours: usize,
    /// obstacles in use
    pub obstacle_count: usize,
}

impl<T: Real> Case<T> {
    /// Neighbours on a slightly irregular shell of 20 to 45 m around the drone, a little
    /// faster or slower than it; obstacles 30 to 60 m away.
    pub fn new(neighbours: usize, obstacles: usize) -> Self {
        assert!(neighbours <= MAX_INPUTS && obstacles <= MAX_INPUTS, "at most {MAX_INPUTS} inputs");
        let own = own_state::<T>();
        let zero = Vec3::zeros();
        let mut received = [Received { weight: c(0.0), message: Message::new(0, c(0.0), zero, zero) }; MAX_INPUTS];
        let mut sensed = [SensedNeighbour { id: 0, relative_position: zero, relative_velocity: zero }; MAX_INPUTS];
        let mut obstacle_readings = [ObstacleReading { distance: c(0.0), normal: zero }; MAX_INPUTS];
        for k in 0..neighbours {
            let a = k as f64 * 2.399_963; // golden angle: no two neighbours aligned
            let r = 20.0 + (k % 6) as f64 * 5.0;
            let rel = Vec3::new(c::<T>(r * a.cos()), c(r * a.sin()), c(((k % 3) as f64 - 1.0) * 3.0));
            let dv = Vec3::new(c::<T>(0.3 * a.sin()), c(-0.2 * a.cos()), c(0.05));
            let p_j = own.position - rel;
            let v_j = own.velocity - dv;
            received[k] = Received { weight: c(1.0), message: Message::new(k as u16 + 1, c(0.0), p_j, v_j) };
            sensed[k] = SensedNeighbour { id: k as u16 + 1, relative_position: rel, relative_velocity: dv };
        }
        for (k, o) in obstacle_readings.iter_mut().enumerate().take(obstacles) {
            let a = k as f64 * 1.7;
            *o = ObstacleReading {
                distance: c(30.0 + (k % 4) as f64 * 10.0),
                normal: Vec3::new(c::<T>(a.cos()), c(a.sin()), c(0.0)),
            };
        }
        Self {
            own,
            received,
            sensed,
            obstacles: obstacle_readings,
            target: target(),
            neighbours,
            obstacle_count: obstacles,
        }
    }

    /// The observation a tick reads.
    pub fn observation(&self) -> Observation<'_, T> {
        Observation {
            time: c(1.0),
            own: self.own,
            received: &self.received[..self.neighbours],
            sensed: &self.sensed[..self.neighbours],
            obstacles: &self.obstacles[..self.obstacle_count],
            target: Some(self.target),
            leader: None,
        }
    }
}
