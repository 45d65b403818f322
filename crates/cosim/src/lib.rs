//! A co-simulation master for FMI 2.0 Co-Simulation FMUs, with no word of what the FMUs model.
//!
//! * [`ssp`]: the system as an SSP 1.0 archive declares it: components, connections, parameter
//!   values, the default experiment, and the derivatives an output carries (a vendor annotation);
//! * [`description`]: what a master reads of an FMU's modelDescription.xml;
//! * [`ffi`]: the FMU's C API from the importer's side (every `unsafe` of the crate), the logger;
//! * [`fmu`]: an FMU archive unpacked, its binary loaded, instances made from it;
//! * [`system`]: the SSP's names resolved against the FMUs and checked, settings;
//! * [`master`]: the Gauss-Seidel and Jacobi algorithms and the consistent start.
//!
//! A [`System`] is loaded once and run any number of times, from any number of threads: each run
//! makes its own instances.

pub mod description;
pub mod ffi;
pub mod fmu;
pub mod master;
pub mod ssp;
pub mod system;

pub use master::{Algorithm, Experiment, Failure, Probe, run, steps};
pub use system::{Setting, System};
