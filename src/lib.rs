//! Anti Stick-Slip Tool (ASST) after "Internal Mechanics of Anti Stick-Slip Tool".
//!
//! * [`model`]: the physics, pure Rust, no FFI and no FMI words.
//! * [`fmi2`]: the FMI 2.0 Co-Simulation layer, generic over a small model trait.

pub mod model;
pub mod run;
