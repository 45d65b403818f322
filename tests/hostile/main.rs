//! ASST.fmu through the C API, as a C importer loads it, on the workspace's hostile host
//! (`crates/fmi-host`, which the companions' suites use too): the categories of bad calls and the
//! FMI 2.0 state machine, which need nothing of the FMU but its XML (`fmi_host::generic_tests!`);
//! the ASST's own (`calls`: parameters without physical meaning, calls made slow on purpose, bad
//! serialized states); memory, threads and divergent inputs (`robust`, `memory`); the derivatives
//! the FMU promises (`derivatives`).
//!
//! Each bad call is answered with fmi2Error (fmi2Fatal where the standard requires it: an internal
//! panic), writes exactly one log line that names the function, the variable and the value, and
//! leaves the instance in the error state of FMI 2.0 s.2.1.3. Instances are created with debug
//! logging off: error messages must be logged all the same, and nothing else may be. No call may
//! take a second (the bound on the work of every call, docs/fmu.md).
//!
//! Run with `--nocapture` to see the number of cases per category.

mod calls;
mod derivatives;
mod memory;
mod robust;

use std::f64::consts::PI;
use std::time::Duration;

/// The paper's loading of Section 4, written here independently of the model crate:
/// Phi_t = pi t, U_t = 0, W_b = 1e4 (8 + sin 2 pi t) N, T_b = 1e3 (8 + sin 2 pi t) N m.
pub fn paper_inputs(t: f64) -> [f64; 4] {
    let s = (2.0 * PI * t).sin();
    [PI * t, 0.0, 1e4 * (8.0 + s), 1e3 * (8.0 + s)]
}

/// The inputs [`paper_inputs`] gives, in its order.
pub const INPUTS: [&str; 4] = ["Phi_t", "U_t", "W_b", "T_b"];

/// The value references of [`INPUTS`].
pub fn input_vrs() -> Vec<u32> {
    INPUTS.iter().map(|n| fmu().md.vr(n)).collect()
}

/// The host's ordinary step: under the paper's loading, so that the tool activates at t = 0 and
/// every state the host reaches holds a moving tool.
fn paper(t: f64) -> Vec<(&'static str, f64)> {
    INPUTS.into_iter().zip(paper_inputs(t)).collect()
}

fmi_host::fmu_under_test!(inputs: Some(paper), call_time_limit: Duration::from_secs(1));

fmi_host::generic_tests!(fmu);
