//! The anti stick-slip tool of "Internal Mechanics of Anti Stick-Slip Tool", Sections 2-3.
//! Pure physics: no FFI and no FMI words.

pub mod dynamics;
pub mod inputs;
pub mod params;
pub mod scenario;
pub mod solver;
pub mod state;

pub use inputs::{Harmonic, HarmonicLoading, Inputs, Loading, Signal};
pub use params::{Derived, MAX_OMEGA_N, ParamError, Params};
pub use scenario::{SCENARIOS, Scenario, scenario};
pub use solver::{IMPULSE_THRESHOLD, Memory, Outputs, SolveError, Tool, interface_inertia};
pub use state::{Event, EventCounts, EventKind, ToolState};
