//! Shared support of the hostile-host tests (issue 4): the FMU is loaded with `libloading` exactly
//! as a C importer loads it, with hand-written C types taken from the FMI 2.0 headers (not from
//! the crate), a logger written in C (`tests/host/logger_shim.c`, compiled by gcc at test time)
//! that records every message, and the variable table read from modelDescription.xml (the one
//! build.rs writes next to the binary, as an importer reads it), so that nothing here trusts the
//! implementation's Rust API.
#![allow(dead_code)]

use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::ptr::null_mut;
use std::sync::{Mutex, OnceLock};

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;
pub const MODEL_EXCHANGE: c_int = 0;
pub const CO_SIMULATION: c_int = 1;
// fmi2StatusKind
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

pub fn status_name(s: Status) -> String {
    match s {
        OK => "fmi2OK".into(),
        WARNING => "fmi2Warning".into(),
        DISCARD => "fmi2Discard".into(),
        ERROR => "fmi2Error".into(),
        FATAL => "fmi2Fatal".into(),
        PENDING => "fmi2Pending".into(),
        other => format!("<invalid status {other}>"),
    }
}

/// `fmi2CallbackLogger`: a C variadic. Stable Rust may call and store such pointers, not define
/// the function, hence the C shim.
pub type LoggerFn = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

#[repr(C)]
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
        /// The 34 functions of the FMI 2.0 common and Co-Simulation API, resolved by name.
        pub struct Fns { $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)* }
        /// Every exported name, in the order of the FMI 2.0 state table.
        pub const ALL_FUNCTIONS: &[&str] = &[$($sym),*];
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
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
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
// modelDescription.xml, read with a tiny attribute scanner (no dependency on the crate's table)

#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: String,
    pub causality: String,
    pub variability: String,
    pub initial: String,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub guid: String,
    pub vars: Vec<Var>,
    pub log_categories: Vec<String>,
    pub raw: String,
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')? + i;
    Some(tag[i..j].to_string())
}

impl ModelDescription {
    pub fn parse(xml: &str) -> ModelDescription {
        let head = &xml[xml.find("<fmiModelDescription").expect("fmiModelDescription")..];
        let head = &head[..head.find('>').unwrap()];
        let guid = attr(head, "guid").expect("guid attribute");
        let mut vars = Vec::new();
        let mut rest = xml;
        while let Some(i) = rest.find("<ScalarVariable") {
            rest = &rest[i..];
            let open_end = rest.find('>').unwrap();
            let open = &rest[..open_end];
            let body = &rest[open_end + 1..];
            let child = &body[body.find('<').unwrap() + 1..];
            let child_tag = &child[..child.find(['>', '/']).unwrap()];
            let ty = child_tag.split_whitespace().next().unwrap().to_string();
            let causality = attr(open, "causality").unwrap_or_else(|| "local".into());
            let variability = attr(open, "variability").unwrap_or_else(|| "continuous".into());
            let initial = attr(open, "initial").unwrap_or_else(|| match (causality.as_str(), variability.as_str()) {
                // FMI 2.0 Table: default of `initial` per causality/variability.
                ("parameter", _) => "exact".into(),
                ("calculatedParameter", _) => "calculated".into(),
                ("output", "constant") | ("local", "constant") => "exact".into(),
                ("input", _) | ("independent", _) => "".into(),
                _ => "calculated".into(),
            });
            let num = |k: &str| attr(child_tag, k).and_then(|s| s.parse::<f64>().ok());
            vars.push(Var {
                name: attr(open, "name").expect("name"),
                vr: attr(open, "valueReference").expect("valueReference").parse().unwrap(),
                ty,
                causality,
                variability,
                initial,
                start: num("start"),
                min: num("min"),
                max: num("max"),
            });
            rest = &rest[open_end..];
        }
        let mut log_categories = Vec::new();
        if let Some(i) = xml.find("<LogCategories") {
            let end = xml[i..].find("</LogCategories>").map(|j| i + j).unwrap_or(xml.len());
            let mut s = &xml[i..end];
            while let Some(k) = s.find("<Category") {
                s = &s[k..];
                let e = s.find('>').unwrap();
                log_categories.push(attr(&s[..e], "name").expect("category name"));
                s = &s[e..];
            }
        }
        ModelDescription {
            guid,
            vars,
            log_categories,
            raw: xml.to_string(),
        }
    }

    pub fn var(&self, name: &str) -> &Var {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name} in the XML"))
    }
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }
    pub fn by(&self, ty: &str, causality: &str) -> Vec<&Var> {
        self.vars
            .iter()
            .filter(|v| v.ty == ty && v.causality == causality)
            .collect()
    }
    /// A value reference that no variable of type `ty` has.
    pub fn unknown_vr(&self, ty: &str) -> u32 {
        (0..u32::MAX)
            .find(|vr| !self.vars.iter().any(|v| v.ty == ty && v.vr == *vr))
            .unwrap()
    }
    /// A value reference that no variable of any type has.
    pub fn unused_vr(&self) -> u32 {
        self.vars.iter().map(|v| v.vr).max().unwrap() + 1000
    }
}

// ---------------------------------------------------------------------------------------------
// The loaded FMU

/// modelDescription.xml as build.rs generated it for this build of the binary.
pub const MODEL_DESCRIPTION: &str = include_str!(concat!(env!("OUT_DIR"), "/modelDescription.xml"));

/// The XML written to a file, for the C host.
pub fn model_description_file() -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("modelDescription-{}.xml", std::process::id()));
    std::fs::write(&p, MODEL_DESCRIPTION).unwrap();
    p
}

pub fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The cdylib cargo built next to this test binary (target/<profile>/deps/libasst.so), or
/// `ASST_FMU_SO` to test another binary (for example the packaged release build).
pub fn so_path() -> PathBuf {
    if let Ok(p) = std::env::var("ASST_FMU_SO") {
        return PathBuf::from(p);
    }
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    for dir in [deps, deps.parent().unwrap()] {
        let p = dir.join("libasst.so");
        if p.exists() {
            return p;
        }
    }
    panic!(
        "libasst.so not found next to {}; run `cargo build` first",
        exe.display()
    );
}

pub struct Shim {
    _lib: libloading::Library,
    pub logger: LoggerFn,
    pub calloc: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    pub free: unsafe extern "C" fn(*mut c_void),
    pub alloc_calls: unsafe extern "C" fn() -> std::ffi::c_long,
    pub free_calls: unsafe extern "C" fn() -> std::ffi::c_long,
}

fn compile_c(src: &Path, out: &Path, extra: &[&str]) {
    let st = Command::new("gcc")
        .args(["-shared", "-fPIC", "-O1", "-Wall", "-Werror"])
        .args(extra)
        .arg(src)
        .arg("-o")
        .arg(out)
        .status()
        .expect("gcc must be installed for the hostile-host tests");
    assert!(st.success(), "gcc failed on {}", src.display());
}

pub fn shim() -> &'static Shim {
    static SHIM: OnceLock<Shim> = OnceLock::new();
    SHIM.get_or_init(|| {
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("logger_shim-{}.so", std::process::id()));
        compile_c(&manifest_dir().join("tests/host/logger_shim.c"), &out, &[]);
        // SAFETY: our own C file, symbols declared with their C signatures.
        unsafe {
            let lib = libloading::Library::new(&out).unwrap();
            let set_sink: libloading::Symbol<unsafe extern "C" fn(SinkFn)> = lib.get(b"shim_set_sink\0").unwrap();
            set_sink(sink);
            let shim = Shim {
                logger: *lib.get::<LoggerFn>(b"shim_logger\0").unwrap(),
                calloc: *lib.get(b"shim_calloc\0").unwrap(),
                free: *lib.get(b"shim_free\0").unwrap(),
                alloc_calls: *lib.get(b"shim_alloc_calls\0").unwrap(),
                free_calls: *lib.get(b"shim_free_calls\0").unwrap(),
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

// ---------------------------------------------------------------------------------------------
// Logging: one recorder per instance, reached through componentEnvironment

#[derive(Clone, Debug)]
pub struct LogLine {
    pub instance: String,
    pub status: Status,
    pub category: String,
    pub format: String,
    pub text: String,
}

#[derive(Default)]
pub struct Recorder {
    pub lines: Mutex<Vec<LogLine>>,
}

type SinkFn = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, *const c_char);

fn live_envs() -> &'static Mutex<HashSet<usize>> {
    static S: OnceLock<Mutex<HashSet<usize>>> = OnceLock::new();
    S.get_or_init(Default::default)
}

/// Contract violations seen by the logger (bad env, NULL category, format other than "%s").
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
        bad.push(format!("NULL category for message {text:?}"));
        String::new()
    });
    let format = cstr(format).unwrap_or_default();
    if format != "%s" {
        bad.push(format!("logger format is {format:?}, not \"%s\" (message {text:?})"));
    }
    let instance = cstr(instance).unwrap_or_else(|| "<NULL>".into());
    if !(0..=4).contains(&status) {
        bad.push(format!("logger status {status} for {text:?}"));
    }
    if !bad.is_empty() {
        violations().lock().unwrap().extend(bad);
    }
    let line = LogLine {
        instance,
        status,
        category,
        format,
        text,
    };
    if std::env::var_os("ASST_TEST_ECHO_LOG").is_some() {
        eprintln!("[fmu log] {line:?}");
    }
    if live_envs().lock().unwrap().contains(&(env as usize)) {
        // SAFETY: env is a live Recorder registered by Inst::new and removed before it is dropped.
        let rec = unsafe { &*(env as *const Recorder) };
        rec.lines.lock().unwrap().push(line);
    } else {
        violations().lock().unwrap().push(format!(
            "logger called with unknown componentEnvironment {env:?}: {line:?}"
        ));
    }
}

/// The longest any one FMI call may take (issue 13: the work of every call is bounded, and a
/// call past the bound is refused, never a silent multi-second computation). A call that takes
/// longer is recorded as a violation.
pub const CALL_TIME_LIMIT: std::time::Duration = std::time::Duration::from_secs(1);

/// Runs one FMI call and records a violation if it takes longer than [`CALL_TIME_LIMIT`].
pub fn timed<R>(what: &str, call: impl FnOnce() -> R) -> R {
    let start = std::time::Instant::now();
    let r = call();
    let took = start.elapsed();
    if took > CALL_TIME_LIMIT {
        violations().lock().unwrap().push(format!("{what} took {took:?}"));
    }
    r
}

pub fn assert_no_violations() {
    let v = violations().lock().unwrap();
    assert!(v.is_empty(), "logger contract violations: {v:#?}");
}

// ---------------------------------------------------------------------------------------------
// An instance with its callbacks and recorder

pub struct Inst {
    pub c: Component,
    pub rec: Box<Recorder>,
    pub cb: Box<CallbackFunctions>,
    pub name: CString,
    pub freed: bool,
}

// SAFETY: an FMI instance may be used from another thread as long as calls on it are serialized
// (DESIGN s.4 pitfall 8); Inst is used by one thread at a time.
unsafe impl Send for Inst {}

impl Inst {
    pub fn callbacks(rec: &Recorder) -> Box<CallbackFunctions> {
        let s = shim();
        Box::new(CallbackFunctions {
            logger: Some(s.logger),
            allocate_memory: Some(s.calloc),
            free_memory: Some(s.free),
            step_finished: None,
            component_environment: rec as *const Recorder as *mut c_void,
        })
    }

    pub fn try_new(name: &str, logging_on: bool) -> Option<Inst> {
        let f = &fmu().f;
        let rec = Box::<Recorder>::default();
        live_envs().lock().unwrap().insert(&*rec as *const Recorder as usize);
        let cb = Inst::callbacks(&rec);
        let name = CString::new(name).unwrap();
        let resources = CString::new(format!("file://{}/fmu/resources", manifest_dir().display())).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            (f.instantiate)(
                name.as_ptr(),
                CO_SIMULATION,
                fmu().guid.as_ptr(),
                resources.as_ptr(),
                &*cb,
                0,
                logging_on as c_int,
            )
        };
        let inst = Inst {
            c,
            rec,
            cb,
            name,
            freed: c.is_null(),
        };
        (!c.is_null()).then_some(inst)
    }

    /// An instance with debug logging off: errors must be logged all the same (FMI 2.0 s.2.1.3),
    /// and nothing else may be.
    pub fn new(name: &str) -> Inst {
        Inst::try_new(name, false).expect("fmi2Instantiate returned NULL")
    }

    pub fn log(&self) -> Vec<LogLine> {
        self.rec.lines.lock().unwrap().clone()
    }
    pub fn take_log(&self) -> Vec<LogLine> {
        std::mem::take(&mut *self.rec.lines.lock().unwrap())
    }
    /// Log lines with status fmi2Warning or worse.
    pub fn take_problems(&self) -> Vec<LogLine> {
        self.take_log().into_iter().filter(|l| l.status != OK).collect()
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        unsafe { (fmu().f.setup_experiment)(self.c, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0)) }
    }
    pub fn enter_init(&self) -> Status {
        unsafe { (fmu().f.enter_initialization_mode)(self.c) }
    }
    pub fn exit_init(&self) -> Status {
        unsafe { (fmu().f.exit_initialization_mode)(self.c) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        timed(&format!("fmi2DoStep({t:?}, {h:?})"), || unsafe {
            (fmu().f.do_step)(self.c, t, h, 1)
        })
    }
    pub fn terminate(&self) -> Status {
        unsafe { (fmu().f.terminate)(self.c) }
    }
    pub fn reset(&self) -> Status {
        unsafe { (fmu().f.reset)(self.c) }
    }
    pub fn set_reals(&self, vrs: &[u32], vals: &[f64]) -> Status {
        assert_eq!(vrs.len(), vals.len());
        timed("fmi2SetReal", || unsafe {
            (fmu().f.set_real)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
        })
    }
    pub fn set_real(&self, name: &str, v: f64) -> Status {
        self.set_reals(&[fmu().md.vr(name)], &[v])
    }
    pub fn get_reals(&self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let s = timed("fmi2GetReal", || unsafe {
            (fmu().f.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        });
        (s, out)
    }
    pub fn get_real(&self, name: &str) -> f64 {
        let (s, v) = self.get_reals(&[fmu().md.vr(name)]);
        assert_eq!(s, OK, "fmi2GetReal({name})");
        v[0]
    }
    pub fn get_integers(&self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        let s = unsafe { (fmu().f.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// Instantiated -> SetupExperiment(start, stop) -> Initialization Mode -> Exit: stepComplete.
    pub fn initialized(name: &str, stop: Option<f64>) -> Inst {
        let i = Inst::new(name);
        assert_eq!(i.setup(0.0, stop), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), OK);
        i
    }
    pub fn free(&mut self) {
        if !self.freed {
            unsafe { (fmu().f.free_instance)(self.c) };
            self.freed = true;
        }
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        self.free();
        live_envs()
            .lock()
            .unwrap()
            .remove(&(&*self.rec as *const Recorder as usize));
    }
}

/// The paper's loading of Section 4 (DESIGN s.2), written here independently of the model crate:
/// Phi_t = pi t, U_t = 0, W_b = 1e4 (8 + sin 2 pi t) N, T_b = 1e3 (8 + sin 2 pi t) N m.
pub fn paper_inputs(t: f64) -> [f64; 4] {
    let s = (2.0 * std::f64::consts::PI * t).sin();
    [std::f64::consts::PI * t, 0.0, 1e4 * (8.0 + s), 1e3 * (8.0 + s)]
}

pub const INPUTS: [&str; 4] = ["Phi_t", "U_t", "W_b", "T_b"];

/// Every Real output and Integer output value reference, from the XML.
pub fn output_vrs() -> (Vec<u32>, Vec<u32>) {
    let md = &fmu().md;
    (
        md.by("Real", "output").iter().map(|v| v.vr).collect(),
        md.by("Integer", "output").iter().map(|v| v.vr).collect(),
    )
}

// ---------------------------------------------------------------------------------------------
// The FMI 2.0 Co-Simulation states (FMI 2.0.4 s.4.2.4)

pub mod fmi2_table;
pub use fmi2_table::*;

pub const DT: f64 = 1e-3;

/// An instance in `state`, the communication time it is at, and an FMU state snapshot taken
/// from it at its last legal state (for the calls that need one).
pub struct Case {
    pub inst: Inst,
    pub t: f64,
    pub snapshot: *mut c_void,
}

pub fn step_paper(i: &Inst, t: f64) -> Status {
    let md = &fmu().md;
    let vrs: Vec<u32> = INPUTS.iter().map(|n| md.vr(n)).collect();
    assert_eq!(i.set_reals(&vrs, &paper_inputs(t)), OK);
    i.do_step(t, DT)
}

pub fn snapshot(i: &Inst) -> *mut c_void {
    let mut s = null_mut();
    assert_eq!(
        unsafe { (fmu().f.get_fmu_state)(i.c, &mut s) },
        OK,
        "fmi2GetFMUstate: {:?}",
        i.log()
    );
    assert!(!s.is_null());
    s
}

/// The debug-build-only panic trigger of the FMI layer: SetDebugLogging with this category panics
/// inside the export (see crates/fmi2/src/logging.rs, `TEST_PANIC_CATEGORY`). Only compiled into debug builds.
pub const PANIC_CATEGORY: &str = "fmi2-test-panic";

pub fn trigger_panic(i: &Inst) -> Status {
    let cat = std::ffi::CString::new(PANIC_CATEGORY).unwrap();
    let cats = [cat.as_ptr()];
    unsafe { (fmu().f.set_debug_logging)(i.c, 1, 1, cats.as_ptr()) }
}

/// Reaches `state`, or None where a synchronous FMU has no path to it.
pub fn reach(state: St, name: &str) -> Option<Case> {
    let inst = Inst::new(name);
    let mut t = 0.0;
    let snap;
    match state {
        Instantiated => snap = snapshot(&inst),
        InitializationMode => {
            assert_eq!(inst.setup(0.0, None), OK);
            assert_eq!(inst.enter_init(), OK);
            snap = snapshot(&inst);
        }
        StepComplete | Terminated | Error | Fatal => {
            assert_eq!(inst.setup(0.0, None), OK);
            assert_eq!(inst.enter_init(), OK);
            assert_eq!(inst.exit_init(), OK);
            assert_eq!(step_paper(&inst, 0.0), OK);
            t = DT;
            snap = snapshot(&inst);
            match state {
                Terminated => assert_eq!(inst.terminate(), OK),
                // An illegal call (EnterInitializationMode in stepComplete) is answered with
                // fmi2Error, which puts the instance into the error state (FMI 2.0 s.2.1.3).
                Error => assert_eq!(inst.enter_init(), ERROR),
                Fatal => assert_eq!(trigger_panic(&inst), FATAL, "the debug panic trigger: {:?}", inst.log()),
                _ => {}
            }
        }
        StepInProgress | StepCanceled => return None,
        StepFailed => return reach_step_failed(inst),
    }
    inst.take_log();
    Some(Case {
        inst,
        t,
        snapshot: snap,
    })
}

/// The only way into stepFailed is an fmi2Discard from fmi2DoStep. Our FMU has none: every failure
/// of a step is fmi2Error (checked in fmi_hostile.rs), so this state is unreachable.
pub fn reach_step_failed(_inst: Inst) -> Option<Case> {
    None
}

/// Checks, by calls that are legal in exactly the expected state, that the instance is there.
/// Destructive: the last thing done with a case.
pub fn assert_in_state(case: &Case, expected: St, ctx: &str) {
    let fns = &fmu().f;
    let c = case.inst.c;
    let mut b = 0 as c_int;
    let log = || format!("{ctx}: log {:?}", case.inst.log());
    unsafe {
        match expected {
            Instantiated => assert_eq!((fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK, "{}", log()),
            InitializationMode => assert_eq!((fns.exit_initialization_mode)(c), OK, "{}", log()),
            StepComplete => {
                // fmi2DoStep is legal only in stepComplete.
                let rc = (fns.do_step)(c, case.t, DT, 1);
                assert_eq!(rc, OK, "expected stepComplete at t = {}: {}", case.t, log());
            }
            Terminated => {
                assert_eq!((fns.get_boolean_status)(c, TERMINATED, &mut b), OK, "{}", log());
                assert_eq!((fns.do_step)(c, case.t, DT, 1), ERROR, "{}", log());
            }
            Error => {
                // error: fmi2GetXXXStatus and fmi2DoStep forbidden, fmi2Reset recovers.
                assert_eq!((fns.get_boolean_status)(c, TERMINATED, &mut b), ERROR, "{}", log());
                assert_eq!((fns.do_step)(c, case.t, DT, 1), ERROR, "{}", log());
                assert_eq!((fns.reset)(c), OK, "{}", log());
                assert_eq!((fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK, "{}", log());
            }
            Fatal => {
                // fatal: nothing is allowed any more; nothing may succeed.
                assert_ne!((fns.do_step)(c, case.t, DT, 1), OK, "{}", log());
                assert_ne!((fns.reset)(c), OK, "{}", log());
                assert_ne!((fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK, "{}", log());
            }
            StepInProgress | StepFailed | StepCanceled => unreachable!(),
        }
    }
}

/// The bytes of a valid serialized FMU state (of a fresh stepComplete instance).
pub fn serialized_snapshot() -> Vec<u8> {
    let i = Inst::initialized("snapshot-source", None);
    assert_eq!(step_paper(&i, 0.0), OK);
    let f = &fmu().f;
    let mut s = snapshot(&i);
    let mut n = 0;
    unsafe {
        assert_eq!((f.serialized_fmu_state_size)(i.c, s, &mut n), OK);
        let mut buf = vec![0u8; n];
        assert_eq!((f.serialize_fmu_state)(i.c, s, buf.as_mut_ptr(), n), OK);
        assert_eq!((f.free_fmu_state)(i.c, &mut s), OK);
        buf
    }
}
