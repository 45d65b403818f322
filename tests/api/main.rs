//! The FMU in process, one test binary: its exported `fmi2*` symbols called directly (`fmi_layer`,
//! and the fuzz interpreter replaying the committed seeds, `fuzz_replay`), its Rust API
//! (`fmu_stops`), and what the table must keep: the committed modelDescription.xml and the
//! released value references (`model_description`, `value_references`).

mod fmi_layer;
mod fmu_stops;
mod fuzz_replay;
mod model_description;
mod value_references;
