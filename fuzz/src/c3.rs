//! The FMI 3.0 functions the fuzz interpreter (`interp3.rs`) calls, with their C types written
//! from fmi3FunctionTypes.h: booleans are C's one-byte `bool`, statuses `int`.

use std::ffi::{c_char, c_int, c_void};

pub type I = *mut c_void;
pub type Vr = u32;
pub type B = u8;
pub type Log = Option<unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>;

unsafe extern "C" {
    pub fn fmi3InstantiateCoSimulation(
        name: *const c_char,
        token: *const c_char,
        resources: *const c_char,
        visible: B,
        logging: B,
        event_mode: B,
        early_return: B,
        required: *const Vr,
        n_required: usize,
        env: *mut c_void,
        log: Log,
        intermediate: *const c_void,
    ) -> I;
    pub fn fmi3InstantiateModelExchange(
        name: *const c_char,
        token: *const c_char,
        r: *const c_char,
        v: B,
        l: B,
        env: *mut c_void,
        log: Log,
    ) -> I;
    pub fn fmi3FreeInstance(c: I);
    pub fn fmi3SetDebugLogging(c: I, on: B, n: usize, cats: *const *const c_char) -> c_int;
    pub fn fmi3EnterInitializationMode(c: I, tol_def: B, tol: f64, start: f64, stop_def: B, stop: f64) -> c_int;
    pub fn fmi3ExitInitializationMode(c: I) -> c_int;
    pub fn fmi3EnterEventMode(c: I) -> c_int;
    pub fn fmi3EnterStepMode(c: I) -> c_int;
    pub fn fmi3UpdateDiscreteStates(c: I, a: *mut B, b: *mut B, d: *mut B, e: *mut B, f: *mut B, t: *mut f64) -> c_int;
    pub fn fmi3Terminate(c: I) -> c_int;
    pub fn fmi3Reset(c: I) -> c_int;
    pub fn fmi3GetFloat64(c: I, vr: *const Vr, n: usize, v: *mut f64, nv: usize) -> c_int;
    pub fn fmi3SetFloat64(c: I, vr: *const Vr, n: usize, v: *const f64, nv: usize) -> c_int;
    pub fn fmi3GetInt32(c: I, vr: *const Vr, n: usize, v: *mut i32, nv: usize) -> c_int;
    pub fn fmi3SetInt32(c: I, vr: *const Vr, n: usize, v: *const i32, nv: usize) -> c_int;
    pub fn fmi3GetBoolean(c: I, vr: *const Vr, n: usize, v: *mut B, nv: usize) -> c_int;
    pub fn fmi3SetString(c: I, vr: *const Vr, n: usize, v: *const *const c_char, nv: usize) -> c_int;
    pub fn fmi3GetBinary(c: I, vr: *const Vr, n: usize, sizes: *mut usize, v: *mut *const u8, nv: usize) -> c_int;
    pub fn fmi3GetClock(c: I, vr: *const Vr, n: usize, v: *mut B) -> c_int;
    pub fn fmi3GetOutputDerivatives(c: I, vr: *const Vr, n: usize, o: *const i32, v: *mut f64, nv: usize) -> c_int;
    pub fn fmi3DoStep(
        c: I,
        t: f64,
        h: f64,
        no_prior: B,
        event: *mut B,
        term: *mut B,
        early: *mut B,
        last: *mut f64,
    ) -> c_int;
    pub fn fmi3GetFMUState(c: I, s: *mut *mut c_void) -> c_int;
    pub fn fmi3SetFMUState(c: I, s: *mut c_void) -> c_int;
    pub fn fmi3FreeFMUState(c: I, s: *mut *mut c_void) -> c_int;
    pub fn fmi3SerializedFMUStateSize(c: I, s: *mut c_void, n: *mut usize) -> c_int;
    pub fn fmi3SerializeFMUState(c: I, s: *mut c_void, b: *mut u8, n: usize) -> c_int;
    pub fn fmi3DeserializeFMUState(c: I, b: *const u8, n: usize, s: *mut *mut c_void) -> c_int;
    pub fn fmi3SetTime(c: I, t: f64) -> c_int;
    pub fn fmi3EnterConfigurationMode(c: I) -> c_int;
    pub fn fmi3GetDirectionalDerivative(
        c: I,
        u: *const Vr,
        nu: usize,
        k: *const Vr,
        nk: usize,
        s: *const f64,
        ns: usize,
        d: *mut f64,
        nd: usize,
    ) -> c_int;
    pub fn fmi3GetNumberOfVariableDependencies(c: I, vr: Vr, n: *mut usize) -> c_int;
    pub fn fmi3ActivateModelPartition(c: I, vr: Vr, t: f64) -> c_int;
}
