//! DrillString.fmu's tests, one test binary: through the C API on the workspace's hostile host
//! (`hostile`, `derivatives`; the categories every FMU runs, `fmi_host::generic_tests!`) and
//! through its Rust API (`stops`, the released value references). The largest string's bounded
//! work is a binary of its own (tests/bounded_work.rs), timed alone.

mod derivatives;
mod hostile;
mod stops;
mod value_references;

fmi_host::fmu_under_test!();

// The categories that need nothing of this FMU but its XML, and the state machine.
fmi_host::generic_tests!(fmu);
