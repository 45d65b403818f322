//! The FMI 2.0 Co-Simulation state table, typed in by hand from the standard: FMI 2.0.4,
//! section 4.2.4 "State Machine of Calling Sequence from Master to Slave"
//! (modelica/fmi-standard, branch v2.0.x, docs/4_2_co-simulation_api.adoc). Shared by the state
//! machine test and the fuzz interpreter (fuzz/src/interp.rs includes this file), independent of
//! the implementation's own table in crates/fmi2/src/lifecycle.rs.
#![allow(dead_code)]

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}
pub use St::*;
pub const STATES: [St; 9] = [
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
];

/// One cell of the standard's table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum A {
    /// `x`: allowed.
    X,
    /// empty: forbidden.
    N,
    /// 1: for a variable with variability != constant that has initial = exact or approx.
    C1,
    /// 2: for a variable with causality = output or listed under InitialUnknowns.
    C2,
    /// 3: for a variable with variability != constant that has initial = exact, or causality = input.
    C3,
    /// 6: for a variable with causality = input, or causality = parameter and variability = tunable.
    C6,
    /// 7: always, but retrieved values are usable for debugging only.
    C7,
    /// 8: always, but if status is other than fmi2Terminated, values usable for debugging only.
    C8,
}
pub use A::*;

/// FMI 2.0 CS table, columns: instantiated, Initialization Mode, stepComplete, stepInProgress,
/// stepFailed, stepCanceled, terminated, error, fatal. (The "start, end" column allows only
/// fmi2GetTypesPlatform, fmi2GetVersion and fmi2Instantiate.)
#[rustfmt::skip]
pub const TABLE: [(&str, [A; 9]); 34] = [
    ("fmi2GetTypesPlatform",         [X,  X,  X,  X,  X,  X,  X,  X,  N]),
    ("fmi2GetVersion",               [X,  X,  X,  X,  X,  X,  X,  X,  N]),
    ("fmi2SetDebugLogging",          [X,  X,  X,  X,  X,  X,  X,  X,  N]),
    ("fmi2Instantiate",              [N,  N,  N,  N,  N,  N,  N,  N,  N]),
    ("fmi2FreeInstance",             [X,  X,  X,  N,  X,  X,  X,  X,  N]),
    ("fmi2SetupExperiment",          [X,  N,  N,  N,  N,  N,  N,  N,  N]),
    ("fmi2EnterInitializationMode",  [X,  N,  N,  N,  N,  N,  N,  N,  N]),
    ("fmi2ExitInitializationMode",   [N,  X,  N,  N,  N,  N,  N,  N,  N]),
    ("fmi2Terminate",                [N,  N,  X,  N,  X,  N,  N,  N,  N]),
    ("fmi2Reset",                    [X,  X,  X,  N,  X,  X,  X,  X,  N]),
    ("fmi2GetReal",                  [N,  C2, X,  N,  C8, C7, X,  C7, N]),
    ("fmi2GetInteger",               [N,  C2, X,  N,  C8, C7, X,  C7, N]),
    ("fmi2GetBoolean",               [N,  C2, X,  N,  C8, C7, X,  C7, N]),
    ("fmi2GetString",                [N,  C2, X,  N,  C8, C7, X,  C7, N]),
    ("fmi2SetReal",                  [C1, C3, C6, N,  N,  N,  N,  N,  N]),
    ("fmi2SetInteger",               [C1, C3, C6, N,  N,  N,  N,  N,  N]),
    ("fmi2SetBoolean",               [C1, C3, C6, N,  N,  N,  N,  N,  N]),
    ("fmi2SetString",                [C1, C3, C6, N,  N,  N,  N,  N,  N]),
    ("fmi2GetFMUstate",              [X,  X,  X,  N,  C8, C7, X,  C7, N]),
    ("fmi2SetFMUstate",              [X,  X,  X,  N,  X,  X,  X,  X,  N]),
    ("fmi2FreeFMUstate",             [X,  X,  X,  N,  X,  X,  X,  X,  N]),
    ("fmi2SerializedFMUstateSize",   [X,  X,  X,  N,  X,  X,  X,  X,  N]),
    ("fmi2SerializeFMUstate",        [X,  X,  X,  N,  X,  X,  X,  X,  N]),
    ("fmi2DeSerializeFMUstate",      [X,  X,  X,  N,  X,  X,  X,  X,  N]),
    ("fmi2GetDirectionalDerivative", [N,  X,  X,  N,  C8, C7, X,  C7, N]),
    ("fmi2SetRealInputDerivatives",  [X,  X,  X,  N,  N,  N,  N,  N,  N]),
    ("fmi2GetRealOutputDerivatives", [N,  N,  X,  N,  C8, X,  X,  C7, N]),
    ("fmi2DoStep",                   [N,  N,  X,  N,  N,  N,  N,  N,  N]),
    ("fmi2CancelStep",               [N,  N,  N,  X,  N,  N,  N,  N,  N]),
    ("fmi2GetStatus",                [N,  N,  X,  X,  X,  N,  X,  N,  N]),
    ("fmi2GetRealStatus",            [N,  N,  X,  X,  X,  N,  X,  N,  N]),
    ("fmi2GetIntegerStatus",         [N,  N,  X,  X,  X,  N,  X,  N,  N]),
    ("fmi2GetBooleanStatus",         [N,  N,  X,  X,  X,  N,  X,  N,  N]),
    ("fmi2GetStringStatus",          [N,  N,  X,  X,  X,  N,  X,  N,  N]),
];

pub fn cell(f: &str, s: St) -> A {
    let row = TABLE
        .iter()
        .find(|(n, _)| *n == f)
        .unwrap_or_else(|| panic!("{f} not in the table"));
    row.1[STATES.iter().position(|x| *x == s).unwrap()]
}
