//! Controller kinds: one file per kind owns its section's build, its safety bound and what
//! the simulator reports of it; `registry` is the one place that lists them, and users
//! register their own kinds there from outside the simulator.

pub mod build;
pub mod cascade_pid;
pub mod collision_free_formation;
pub mod command_box;
pub mod consensus_formation;
pub mod controller_kind;
pub mod delay_synchronization;
pub mod dmpc;
pub mod figure_set;
pub mod improved_smc;
pub mod kinematic_law;
pub mod law_kind;
pub mod pbsmc;
pub mod plant_checks;
pub mod plant_kind;
pub mod plants;
pub mod quadrotor_law;
pub mod registry;
pub mod safety_bound;
pub mod slung_load_transport;
pub mod target_fencing;
pub mod world_extensions;

pub use build::{agent_context, build_agent_controllers, build_controller, safety_settings};
pub use controller_kind::{AgentContext, ControllerKind, FilterPoint};
pub use figure_set::FigureSet;
pub use plant_kind::{CompareTable, PlantKind};
pub use plants::{build_plant, plant_kind};
pub use quadrotor_law::DELAY_CAPACITY;
pub use registry::{KindRef, controller_kind, register_controller, registered_controllers, section};
pub use safety_bound::resolve_safety;
pub use world_extensions::extensions_of;
