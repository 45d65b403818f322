//! The anti stick-slip tool of "Internal Mechanics of Anti Stick-Slip Tool", Sections 2-3.
//! Pure physics: no FFI and no FMI words.

pub mod drive;
pub mod dynamics;
pub mod inputs;
pub mod oscillator;
pub mod outputs;
pub mod params;
pub mod roots;
pub mod scenario;
pub mod segment;
pub mod state;
pub mod tool;

pub use drive::drive;
pub use inputs::{Harmonic, HarmonicLoading, Inputs, Loading, Signal};
pub use outputs::{Outputs, interface_inertia};
pub use params::{Derived, MAX_OMEGA_N, PARAMETERS, ParamError, Parameter, Params};
pub use scenario::{SCENARIOS, Scenario, scenario};
pub use state::{Event, EventCounts, EventKind, ToolState};
pub use tool::{IMPULSE_THRESHOLD, Memory, SolveError, Tool};
