//! A generic hostile C host for the FMUs of this workspace, for any crate that builds one with
//! `fmi2::export_fmi2!`: `#[path = "../../fmi2/tests/host/mod.rs"] mod host;` in the crate's
//! integration test. It loads `lib<CARGO_PKG_NAME>.so` next to the test binary with `libloading`
//! exactly as a C importer does, with C types written from the FMI 2.0 headers (not taken from
//! the layer), logs through the C logger of `tests/host/logger_shim.c` (compiled by gcc at test
//! time), recording each instance's lines, and reads the variables from the crate's own
//! modelDescription.xml (`OUT_DIR`, written by its build.rs). Nothing here trusts the layer's
//! Rust API. The categories of bad calls are in [`suite`] and [`states`].
#![allow(dead_code)]

pub mod derivatives;
mod inst;
pub mod states;
pub mod suite;
pub mod values;

pub use inst::*;

use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::PathBuf;
use std::process::Command;
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const MODEL_EXCHANGE: c_int = 0;
pub const CO_SIMULATION: c_int = 1;
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;
/// The communication step of the cases.
pub const DT: f64 = 1e-3;

pub fn status_name(s: Status) -> String {
    match s {
        OK => "fmi2OK".into(),
        WARNING => "fmi2Warning".into(),
        DISCARD => "fmi2Discard".into(),
        ERROR => "fmi2Error".into(),
        FATAL => "fmi2Fatal".into(),
        other => format!("<status {other}>"),
    }
}

/// `fmi2CallbackLogger`, a C variadic (defined by the C shim).
pub type LoggerFn = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: Option<LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub component_environment: *mut c_void,
}

type Vr = u32;
macro_rules! fmi_fns {
    ($($field:ident = $sym:literal : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The functions of the FMI 2.0 common and Co-Simulation API, resolved by name.
        pub struct Fns { $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)* }
        impl Fns {
            fn load(lib: &libloading::Library) -> Fns {
                // SAFETY: each symbol is declared with the exact C signature of fmi2Functions.h.
                unsafe {
                    Fns { $($field: *lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(concat!($sym, "\0").as_bytes())
                        .unwrap_or_else(|e| panic!("the FMU does not export {}: {e}", $sym)),)* }
                }
            }
        }
    };
}

fmi_fns! {
    set_debug_logging = "fmi2SetDebugLogging": fn(Component, c_int, usize, *const *const c_char) -> Status;
    instantiate = "fmi2Instantiate": fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component;
    free_instance = "fmi2FreeInstance": fn(Component);
    setup_experiment = "fmi2SetupExperiment": fn(Component, c_int, f64, f64, c_int, f64) -> Status;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Component) -> Status;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Component) -> Status;
    terminate = "fmi2Terminate": fn(Component) -> Status;
    reset = "fmi2Reset": fn(Component) -> Status;
    get_real = "fmi2GetReal": fn(Component, *const Vr, usize, *mut f64) -> Status;
    get_integer = "fmi2GetInteger": fn(Component, *const Vr, usize, *mut c_int) -> Status;
    get_boolean = "fmi2GetBoolean": fn(Component, *const Vr, usize, *mut c_int) -> Status;
    get_string = "fmi2GetString": fn(Component, *const Vr, usize, *mut *const c_char) -> Status;
    set_real = "fmi2SetReal": fn(Component, *const Vr, usize, *const f64) -> Status;
    set_integer = "fmi2SetInteger": fn(Component, *const Vr, usize, *const c_int) -> Status;
    set_boolean = "fmi2SetBoolean": fn(Component, *const Vr, usize, *const c_int) -> Status;
    set_string = "fmi2SetString": fn(Component, *const Vr, usize, *const *const c_char) -> Status;
    get_fmu_state = "fmi2GetFMUstate": fn(Component, *mut *mut c_void) -> Status;
    set_fmu_state = "fmi2SetFMUstate": fn(Component, *mut c_void) -> Status;
    free_fmu_state = "fmi2FreeFMUstate": fn(Component, *mut *mut c_void) -> Status;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Component, *mut c_void, *mut usize) -> Status;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Component, *mut c_void, *mut u8, usize) -> Status;
    de_serialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Component, *const u8, usize, *mut *mut c_void) -> Status;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Status;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Component, *const Vr, usize, *const c_int, *const f64) -> Status;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Component, *const Vr, usize, *const c_int, *mut f64) -> Status;
    do_step = "fmi2DoStep": fn(Component, f64, f64, c_int) -> Status;
    cancel_step = "fmi2CancelStep": fn(Component) -> Status;
    get_status = "fmi2GetStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_real_status = "fmi2GetRealStatus": fn(Component, c_int, *mut f64) -> Status;
    get_integer_status = "fmi2GetIntegerStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_string_status = "fmi2GetStringStatus": fn(Component, c_int, *mut *const c_char) -> Status;
}

// ---------------------------------------------------------------------------------------------
// modelDescription.xml, read with a small attribute scanner

#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: String,
    pub causality: String,
    pub variability: String,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub guid: String,
    pub vars: Vec<Var>,
    pub log_categories: Vec<String>,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: i32,
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')? + i;
    Some(tag[i..j].to_string())
}

/// The opening tag that starts at `xml[i..]`.
fn tag_at(xml: &str, i: usize) -> &str {
    &xml[i..i + xml[i..].find('>').expect("tag end")]
}

impl ModelDescription {
    pub fn parse(xml: &str) -> ModelDescription {
        let head = tag_at(xml, xml.find("<fmiModelDescription").expect("fmiModelDescription"));
        let cs = tag_at(xml, xml.find("<CoSimulation").expect("CoSimulation"));
        let mut vars = Vec::new();
        let mut at = 0;
        while let Some(k) = xml[at..].find("<ScalarVariable") {
            let open = tag_at(xml, at + k);
            let body = at + k + open.len() + 1;
            let child = &xml[body + xml[body..].find('<').unwrap() + 1..];
            let child = &child[..child.find(['>', '/']).unwrap()];
            let num = |key: &str| attr(child, key).and_then(|s| s.parse::<f64>().ok());
            vars.push(Var {
                name: attr(open, "name").expect("name"),
                vr: attr(open, "valueReference").expect("valueReference").parse().unwrap(),
                ty: child.split_whitespace().next().unwrap().to_string(),
                causality: attr(open, "causality").unwrap_or_else(|| "local".into()),
                variability: attr(open, "variability").unwrap_or_else(|| "continuous".into()),
                start: num("start"),
                min: num("min"),
                max: num("max"),
                description: attr(open, "description").unwrap_or_default(),
            });
            at = body;
        }
        let mut log_categories = Vec::new();
        if let Some(i) = xml.find("<LogCategories") {
            let end = i + xml[i..].find("</LogCategories>").unwrap();
            let mut at = i;
            while let Some(k) = xml[at..end].find("<Category ") {
                log_categories.push(attr(tag_at(xml, at + k), "name").expect("category name"));
                at += k + 1;
            }
        }
        ModelDescription {
            guid: attr(head, "guid").expect("guid"),
            vars,
            log_categories,
            can_interpolate_inputs: attr(cs, "canInterpolateInputs").as_deref() == Some("true"),
            max_output_derivative_order: attr(cs, "maxOutputDerivativeOrder").map_or(0, |s| s.parse().unwrap()),
        }
    }

    pub fn var(&self, name: &str) -> &Var {
        let found = self.vars.iter().find(|v| v.name == name);
        found.unwrap_or_else(|| panic!("no variable {name} in the XML"))
    }
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }
    pub fn by(&self, ty: &str, causality: &str) -> Vec<&Var> {
        let f = |v: &&Var| v.ty == ty && v.causality == causality;
        self.vars.iter().filter(f).collect()
    }
    /// The first variable of type `ty` and causality `causality`.
    pub fn first(&self, ty: &str, causality: &str) -> Var {
        let v = self.by(ty, causality).first().map(|v| (*v).clone());
        v.unwrap_or_else(|| panic!("no {ty} {causality} in the XML"))
    }
    /// A value reference that no variable of any type has.
    pub fn unused_vr(&self) -> u32 {
        self.vars.iter().map(|v| v.vr).max().unwrap() + 1000
    }
}

// ---------------------------------------------------------------------------------------------
// The loaded FMU and the C logger

/// modelDescription.xml as the crate's build.rs generated it for this build of the binary.
pub const MODEL_DESCRIPTION: &str = include_str!(concat!(env!("OUT_DIR"), "/modelDescription.xml"));

/// The cdylib cargo built next to this test binary (target/<profile>/deps/ or target/<profile>/),
/// or `HOSTILE_FMU_SO` to test another binary.
pub fn so_path() -> PathBuf {
    if let Ok(p) = std::env::var("HOSTILE_FMU_SO") {
        return PathBuf::from(p);
    }
    let file = format!("lib{}.so", env!("CARGO_PKG_NAME").replace('-', "_"));
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let found = [deps, deps.parent().unwrap()]
        .into_iter()
        .map(|d| d.join(&file))
        .find(|p| p.exists());
    found.unwrap_or_else(|| panic!("{file} not found next to {}; run `cargo build` first", exe.display()))
}

pub struct Shim {
    _lib: libloading::Library,
    pub logger: LoggerFn,
    pub calloc: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    pub free: unsafe extern "C" fn(*mut c_void),
    pub alloc_calls: unsafe extern "C" fn() -> std::ffi::c_long,
}

/// The workspace's `tests/host/logger_shim.c`, found from this crate's directory upwards.
fn shim_source() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let found = dir
        .ancestors()
        .map(|d| d.join("tests/host/logger_shim.c"))
        .find(|p| p.is_file());
    found.expect("tests/host/logger_shim.c in an ancestor of CARGO_MANIFEST_DIR")
}

pub fn shim() -> &'static Shim {
    static SHIM: OnceLock<Shim> = OnceLock::new();
    SHIM.get_or_init(|| {
        let name = format!("logger_shim-{}-{}.so", env!("CARGO_PKG_NAME"), std::process::id());
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
        let st = Command::new("gcc")
            .args(["-shared", "-fPIC", "-O1", "-Wall", "-Werror"])
            .arg(shim_source())
            .arg("-o")
            .arg(&out)
            .status()
            .expect("gcc must be installed for the hostile-host tests");
        assert!(st.success(), "gcc failed on the logger shim");
        // SAFETY: our own C file, its symbols declared with their C signatures.
        unsafe {
            let lib = libloading::Library::new(&out).unwrap();
            let set_sink: libloading::Symbol<unsafe extern "C" fn(SinkFn)> = lib.get(b"shim_set_sink\0").unwrap();
            set_sink(sink);
            let shim = Shim {
                logger: *lib.get::<LoggerFn>(b"shim_logger\0").unwrap(),
                calloc: *lib.get(b"shim_calloc\0").unwrap(),
                free: *lib.get(b"shim_free\0").unwrap(),
                alloc_calls: *lib.get(b"shim_alloc_calls\0").unwrap(),
                _lib: lib,
            };
            let _ = std::fs::remove_file(&out);
            shim
        }
    })
}

pub struct Fmu {
    _lib: libloading::Library,
    pub f: Fns,
    pub md: ModelDescription,
    pub guid: CString,
}

pub fn fmu() -> &'static Fmu {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    FMU.get_or_init(|| {
        let md = ModelDescription::parse(MODEL_DESCRIPTION);
        // SAFETY: loading the FMU binary runs no constructor beyond the Rust runtime's.
        let lib = unsafe { libloading::Library::new(so_path()) }.expect("load the FMU binary");
        let f = Fns::load(&lib);
        let guid = CString::new(md.guid.clone()).unwrap();
        Fmu { _lib: lib, f, md, guid }
    })
}

#[derive(Clone, Debug)]
pub struct LogLine {
    pub instance: String,
    pub status: Status,
    pub category: String,
    pub text: String,
}

/// One instance's log lines, reached by the logger through componentEnvironment.
#[derive(Default)]
pub struct Recorder {
    pub lines: Mutex<Vec<LogLine>>,
}

type SinkFn = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, *const c_char);

fn live_envs() -> &'static Mutex<HashSet<usize>> {
    static S: OnceLock<Mutex<HashSet<usize>>> = OnceLock::new();
    S.get_or_init(Default::default)
}

/// Contract violations: of the logger (unknown environment, NULL category, a format other than
/// "%s", a status out of range) and calls slower than [`CALL_TIME_LIMIT`].
pub fn violations() -> &'static Mutex<Vec<String>> {
    static V: OnceLock<Mutex<Vec<String>>> = OnceLock::new();
    V.get_or_init(Default::default)
}

fn cstr(p: *const c_char) -> Option<String> {
    // SAFETY: the FMU hands NUL-terminated strings (or NULL) to the logger.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

unsafe extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: Status,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    let text = cstr(text).unwrap_or_default();
    let mut bad = Vec::new();
    let category = cstr(category).unwrap_or_else(|| {
        bad.push(format!("NULL category for {text:?}"));
        String::new()
    });
    let format = cstr(format).unwrap_or_default();
    if format != "%s" {
        bad.push(format!("logger format {format:?}, not \"%s\" ({text:?})"));
    }
    if !(0..=4).contains(&status) {
        bad.push(format!("logger status {status} for {text:?}"));
    }
    let instance = cstr(instance).unwrap_or_else(|| "<NULL>".into());
    let line = LogLine {
        instance,
        status,
        category,
        text,
    };
    if std::env::var_os("HOSTILE_ECHO_LOG").is_some() {
        eprintln!("[fmu log] {line:?}");
    }
    if live_envs().lock().unwrap().contains(&(env as usize)) {
        // SAFETY: env is a live Recorder registered by Inst and removed before it is dropped.
        let rec = unsafe { &*(env as *const Recorder) };
        rec.lines.lock().unwrap().push(line);
    } else {
        bad.push(format!(
            "logger called with an unknown componentEnvironment {env:?}: {line:?}"
        ));
    }
    if !bad.is_empty() {
        violations().lock().unwrap().extend(bad);
    }
}

/// A guard against a call that hangs: any call past it is a violation. Not a speed target (those
/// are figures, printed by the tests with `--nocapture` and by the benchmarks): the bound on the
/// work of a call is checked by what is refused, and a loaded 2-core machine must not fail it.
pub const CALL_TIME_LIMIT: Duration = Duration::from_secs(10);

fn slowest() -> &'static Mutex<(Duration, String)> {
    static S: OnceLock<Mutex<(Duration, String)>> = OnceLock::new();
    S.get_or_init(|| Mutex::new((Duration::ZERO, String::new())))
}

/// The slowest call timed so far and what it was.
pub fn slowest_call() -> (Duration, String) {
    slowest().lock().unwrap().clone()
}

/// Runs one FMI call, keeps the slowest, and records a violation past [`CALL_TIME_LIMIT`].
pub fn timed<R>(what: impl FnOnce() -> String, call: impl FnOnce() -> R) -> R {
    let start = Instant::now();
    let r = call();
    let took = start.elapsed();
    let mut s = slowest().lock().unwrap();
    if took > s.0 {
        *s = (took, what());
        if took > CALL_TIME_LIMIT {
            violations().lock().unwrap().push(format!("{} took {took:?}", s.1));
        }
    } else if took > CALL_TIME_LIMIT {
        violations().lock().unwrap().push(format!("{} took {took:?}", what()));
    }
    r
}

pub fn assert_no_violations() {
    let v = violations().lock().unwrap();
    assert!(v.is_empty(), "host contract violations: {v:#?}");
}

/// The categories that need nothing of the FMU under test, as `#[test]` functions: an FMU's
/// `tests/hostile.rs` declares `mod host;` and calls `crate::generic_hostile_tests!();`.
#[macro_export]
macro_rules! generic_hostile_tests {
    () => {
        #[test]
        fn null_component() {
            host::suite::null_component();
        }
        #[test]
        fn null_arrays() {
            host::suite::null_arrays();
        }
        #[test]
        fn unknown_and_wrong_type_value_references() {
            host::suite::unknown_and_wrong_type_value_references();
        }
        #[test]
        fn setting_outputs_and_fixed_parameters() {
            host::suite::setting_what_may_not_be_set();
        }
        #[test]
        fn non_finite_inputs_and_parameters() {
            host::values::non_finite_inputs_and_parameters();
        }
        #[test]
        fn bad_do_step_arguments() {
            host::values::bad_do_step_arguments();
        }
        #[test]
        fn unknown_log_categories() {
            host::suite::unknown_log_categories();
        }
        #[test]
        fn bad_instantiate_arguments() {
            host::values::bad_instantiate_arguments();
        }
        #[test]
        fn fmu_states_freed_twice_or_foreign() {
            host::states::fmu_states_freed_twice_or_foreign();
        }
        #[test]
        fn an_internal_panic_is_fatal_not_a_crash() {
            host::suite::an_internal_panic_is_fatal_not_a_crash();
        }
        #[test]
        fn one_error_line_also_with_debug_logging_on() {
            host::suite::one_error_line_also_with_debug_logging_on();
        }
        #[test]
        fn the_trace_says_the_experiment_as_numbers() {
            host::suite::the_trace_says_the_experiment_as_numbers();
        }
    };
}
