//! The FMI 2.0 Co-Simulation layer, generic over a small model trait ([`FmuModel`]).
//!
//! * [`ffi`]: the C types of the standard's headers, written by hand, and the logger call.
//! * [`exports`]: the 34 `extern "C"` functions, written once in [`export_fmi2!`](crate::export_fmi2).
//! * [`instance`]: one instance: variable access, the step, the status functions, the checks every
//!   call makes; [`lifecycle`]: the state machine and which call is legal where; [`clock`]: the
//!   time; [`logging`]: categories and the importer's logger; [`fmu_state`]: FMU-state snapshots
//!   and their byte format.
//! * [`variables`]: the variable table type and the model's capabilities; [`xml`]:
//!   modelDescription.xml and the GUID from them; [`docs`]: the table as a Markdown page;
//!   [`package`] (feature `package`): the `.fmu` archive.
//!
//! * [`model`]: [`FmuModel`], what the layer needs from a model; [`bytes`]: the reader and writer
//!   of a serialized state.
//! * [`standard`]: what the instance's core takes from the standard it serves: FMI 2.0's here
//!   ([`standard::FMI2`]); the crate `fmi3` serves FMI 3.0 from the same core.
//!
//! Nothing here knows what the model is: a model provides its table and implements [`FmuModel`].

#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

pub mod bytes;
pub mod clock;
pub mod docs;
pub mod exports;
pub mod ffi;
pub mod fmu_state;
pub mod instance;
pub mod lifecycle;
pub mod logging;
pub mod model;
#[cfg(feature = "package")]
pub mod package;
pub mod standard;
pub mod variables;
pub mod xml;

pub use bytes::{StateReader, StateWriter};
pub use instance::Instance;
pub use lifecycle::LifeState;
pub use model::{FmuModel, Reached, Taken};
pub use variables::{ModelInfo, Variable};
