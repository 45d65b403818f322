//! The FMI 3.0 Co-Simulation layer, on the FMI 2.0 layer's core: the same variable tables, the
//! same models ([`fmi2::FmuModel`]), the same checks; what FMI 3.0 adds or names otherwise is here.
//!
//! * [`ffi`]: the C types of fmi3PlatformTypes.h and fmi3FunctionTypes.h, written by hand, and
//!   the importer's logger (fmi3LogMessageCallback).
//! * [`exports`]: every function of fmi3Functions.h, written once in
//!   [`export_fmi3!`](crate::export_fmi3); those of Model Exchange, Scheduled Execution, clocks
//!   and configuration refuse with fmi3Error and one log line.
//! * [`instance`]: one FMI 3.0 instance on the core ([`fmi2::Instance`]): the state machine of
//!   Co-Simulation with event mode, early return at the model's events, the independent variable,
//!   the typed getters and setters; [`lifecycle`]: FMI 3.0's [`fmi2::standard::Standard`], where
//!   each call is legal.
//! * [`xml`]: modelDescription.xml for FMI 3.0 and the instantiation token from a model's table.
//!
//! Nothing here knows what the model is.

#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

pub mod exports;
pub mod ffi;
pub mod instance;
pub mod lifecycle;
pub mod xml;

/// The FMI 2.0 layer, for the exports macro.
pub use fmi2;
pub use instance::Instance;

/// The value reference of the independent variable `time`, which FMI 3.0 requires (section
/// 2.4.7.4) and the tables do not hold: above every table's references.
pub const TIME_VR: u32 = 999_999;
