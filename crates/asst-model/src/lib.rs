//! The anti stick-slip tool of "Internal Mechanics of Anti Stick-Slip Tool", Sections 2-4.
//! Pure physics: no dependencies, no FFI and no FMI words.
//!
//! * [`params`]: Table 2, each parameter declared once, and the derived constants;
//!   [`state`]: the states of Table 1 and the events; [`inputs`]: inputs over an interval and the
//!   paper's loading; [`dynamics`]: Eqs (9)-(14).
//! * [`rock`]: the rock's loads as a linear law of the bit's motion (their slopes), integrated
//!   with the relative motion.
//! * The solver: [`oscillator`] (the closed form of Eq 9), [`roots`] (the root search),
//!   [`segment`] (one activated stretch), [`tool`] (the event driver, [`Tool`]) and [`outputs`].
//! * [`drive`](mod@drive): the one driving loop; [`scenario`](mod@scenario): the scenarios of Section 4.

#![forbid(unsafe_code)]

pub mod advance;
pub mod drive;
pub mod dynamics;
pub mod energy;
pub mod inputs;
pub mod law;
pub mod oscillator;
pub mod outputs;
pub mod params;
pub mod rock;
pub mod roots;
pub mod scenario;
pub mod segment;
pub mod state;
pub mod stops;
pub mod tool;

pub use drive::drive;
pub use dynamics::interface_inertia;
pub use energy::Energy;
pub use inputs::{Harmonic, HarmonicLoading, Inputs, Loading, Signal};
pub use outputs::{Outputs, Rates};
pub use params::{Derived, MAX_OMEGA_N, PARAMETERS, ParamError, Parameter, Params};
pub use rock::{Relative, Slopes};
pub use scenario::{SCENARIOS, Scenario, scenario};
pub use state::{Event, EventCounts, EventKind, ToolState};
pub use tool::{IMPULSE_THRESHOLD, Memory, SolveError, Stops, Tool};
