//! The importer's side of the FMI 2.0 C API, and the only `unsafe` of the crate: an FMU's shared
//! library loaded with its functions resolved, one instance of it with safe calls, and the logger
//! every instance is given (`logger.c` formats, `cosim_log_sink` keeps the text).
//!
//! A call that returns fmi2Discard, fmi2Error or fmi2Fatal is an [`FmiError`] that carries the
//! lines the instance logged with it, so that a master can say what the FMU said.

use std::ffi::{CString, c_char, c_int, c_void};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use fmi2::ffi::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2ComponentEnvironment, fmi2False,
    fmi2Integer, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Terminated, fmi2True, fmi2Type,
    fmi2ValueReference,
};

type Vr = fmi2ValueReference;

unsafe extern "C" {
    /// src/logger.c.
    fn cosim_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: c_int,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

/// The functions of the FMI 2.0 common and Co-Simulation API that a master calls.
struct Api {
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    free_instance: unsafe extern "C" fn(fmi2Component),
    setup_experiment:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    get_real: unsafe extern "C" fn(fmi2Component, *const Vr, usize, *mut fmi2Real) -> fmi2Status,
    get_integer: unsafe extern "C" fn(fmi2Component, *const Vr, usize, *mut fmi2Integer) -> fmi2Status,
    get_boolean: unsafe extern "C" fn(fmi2Component, *const Vr, usize, *mut fmi2Boolean) -> fmi2Status,
    set_real: unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2Real) -> fmi2Status,
    set_integer: unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2Integer) -> fmi2Status,
    set_boolean: unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2Boolean) -> fmi2Status,
    set_real_input_derivatives:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    get_boolean_status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status,
}

/// A loaded FMU binary.
pub struct Library {
    api: Api,
    /// Keeps the functions above mapped.
    _lib: libloading::Library,
}

impl Library {
    /// Loads the shared library at `path` and resolves the functions a master calls.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading runs the library's initialisers. An FMU binary is code the user chose
        // to run, as with any importer; ours run none beyond the Rust runtime's.
        let lib =
            unsafe { libloading::Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        macro_rules! resolve {
            ($name:literal) => {
                // SAFETY: the symbol is an FMI 2.0 function, whose C signature the standard's
                // fmi2FunctionTypes.h fixes; the field it goes to has that signature.
                *unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|_| format!("{} does not export {}", path.display(), $name))?
            };
        }
        let api = Api {
            instantiate: resolve!("fmi2Instantiate"),
            free_instance: resolve!("fmi2FreeInstance"),
            setup_experiment: resolve!("fmi2SetupExperiment"),
            enter_initialization_mode: resolve!("fmi2EnterInitializationMode"),
            exit_initialization_mode: resolve!("fmi2ExitInitializationMode"),
            terminate: resolve!("fmi2Terminate"),
            get_real: resolve!("fmi2GetReal"),
            get_integer: resolve!("fmi2GetInteger"),
            get_boolean: resolve!("fmi2GetBoolean"),
            set_real: resolve!("fmi2SetReal"),
            set_integer: resolve!("fmi2SetInteger"),
            set_boolean: resolve!("fmi2SetBoolean"),
            set_real_input_derivatives: resolve!("fmi2SetRealInputDerivatives"),
            do_step: resolve!("fmi2DoStep"),
            get_boolean_status: resolve!("fmi2GetBooleanStatus"),
        };
        Ok(Self { api, _lib: lib })
    }
}

/// What an instance logged: (status, category, text), kept until a failed call takes them.
#[derive(Default)]
struct Log {
    lines: Mutex<Vec<(i32, String)>>,
    /// Whether `lines` holds any: a successful call looks here, not at the lock.
    any: AtomicBool,
}

/// The sink of src/logger.c: keeps the line in the instance's log (`env`).
///
/// # Safety
/// Called by `cosim_logger` only, with the componentEnvironment that [`Instance::new`] passed (a
/// live `Log`) and NUL-terminated strings or NULL.
#[unsafe(no_mangle)]
unsafe extern "C" fn cosim_log_sink(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the Log that the instance owns for its whole life (see `Instance`), and
    // the strings are NULL or valid for this call, by the contract above.
    let (log, category, text) = unsafe {
        (
            &*(env as *const Log),
            fmi2::ffi::c_str(category),
            fmi2::ffi::c_str(text),
        )
    };
    let line = match category {
        Some(c) if !c.is_empty() => format!("[{c}] {}", text.unwrap_or("")),
        _ => text.unwrap_or("").to_string(),
    };
    if let Ok(mut lines) = log.lines.lock() {
        // A runaway logger must not eat the memory: the first lines say what went wrong.
        if lines.len() < 64 {
            lines.push((status, line));
        }
        log.any.store(true, Ordering::Release);
    }
}

/// A call that did not return fmi2OK or fmi2Warning.
#[derive(Clone, Debug, PartialEq)]
pub struct FmiError {
    pub function: &'static str,
    pub status: fmi2Status,
    /// What the instance logged since its last successful call.
    pub messages: Vec<String>,
}

impl std::fmt::Display for FmiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let status = match self.status {
            fmi2Status::fmi2Discard => "fmi2Discard",
            fmi2Status::fmi2Error => "fmi2Error",
            fmi2Status::fmi2Fatal => "fmi2Fatal",
            _ => "failed",
        };
        write!(f, "{} returned {status}", self.function)?;
        if !self.messages.is_empty() {
            write!(f, ": {}", self.messages.join(" | "))?;
        }
        Ok(())
    }
}

/// One instance of an FMU, freed when dropped.
pub struct Instance<'l> {
    api: &'l Api,
    c: fmi2Component,
    /// Boxed: its address is the instance's componentEnvironment.
    log: Box<Log>,
    /// The callbacks handed to fmi2Instantiate; an FMU may keep the pointer.
    _functions: Box<fmi2CallbackFunctions>,
    /// Initialized and not failed: fmi2Terminate is legal before fmi2FreeInstance.
    running: bool,
}

// SAFETY: an FMI 2.0 instance may be called from any thread, one call at a time (the standard's
// calling contract), which `&mut self` on every call guarantees; the log is behind a Mutex.
unsafe impl Send for Instance<'_> {}

pub type FmiResult<T> = std::result::Result<T, FmiError>;

impl<'l> Instance<'l> {
    /// fmi2Instantiate for Co-Simulation, invisible, without debug logging (errors are logged
    /// whatever the setting).
    pub fn new(lib: &'l Library, name: &str, guid: &str, resources: &str) -> FmiResult<Self> {
        let log = Box::<Log>::default();
        let functions = Box::new(fmi2CallbackFunctions {
            // SAFETY (of the transmute): `cosim_logger` has the C signature of fmi2CallbackLogger
            // but for the status, an int in C where the Rust type is the repr(C) fmi2Status enum,
            // which is an int of the same size and passing convention.
            logger: Some(unsafe {
                std::mem::transmute::<
                    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, c_int, fmi2String, fmi2String, ...),
                    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
                >(cosim_logger)
            }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let cstr = |s: &str| CString::new(s.replace('\0', "?")).unwrap_or_default();
        let (n, g, r) = (cstr(name), cstr(guid), cstr(resources));
        // SAFETY: valid NUL-terminated strings and a callback struct that live as long as the
        // instance (the struct and the log are boxed and owned by it).
        let c = unsafe {
            (lib.api.instantiate)(
                n.as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                r.as_ptr(),
                &*functions,
                fmi2False,
                fmi2False,
            )
        };
        if c.is_null() {
            let messages = log
                .lines
                .lock()
                .map(|l| l.iter().map(|(_, t)| t.clone()).collect())
                .unwrap_or_default();
            return Err(FmiError {
                function: "fmi2Instantiate",
                status: fmi2Status::fmi2Error,
                messages,
            });
        }
        Ok(Self {
            api: &lib.api,
            c,
            log,
            _functions: functions,
            running: false,
        })
    }

    /// The lines logged since the last call that took them.
    fn take_log(&self) -> Vec<String> {
        let Ok(mut lines) = self.log.lines.lock() else {
            return Vec::new();
        };
        self.log.any.store(false, Ordering::Release);
        lines.drain(..).map(|(_, t)| t).collect()
    }

    /// Turns a status into a result, taking the log lines of a failure.
    fn check(&self, function: &'static str, status: fmi2Status) -> FmiResult<()> {
        match status {
            fmi2Status::fmi2OK | fmi2Status::fmi2Warning => {
                if self.log.any.load(Ordering::Acquire) {
                    self.take_log();
                }
                Ok(())
            }
            s => Err(FmiError {
                function,
                status: s,
                messages: self.take_log(),
            }),
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> FmiResult<()> {
        let defined = if stop.is_some() { fmi2True } else { fmi2False };
        // SAFETY: a live instance of this library; plain values.
        let s = unsafe { (self.api.setup_experiment)(self.c, fmi2False, 0.0, start, defined, stop.unwrap_or(0.0)) };
        self.check("fmi2SetupExperiment", s)
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult<()> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.api.enter_initialization_mode)(self.c) };
        self.check("fmi2EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> FmiResult<()> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.api.exit_initialization_mode)(self.c) };
        self.check("fmi2ExitInitializationMode", s)?;
        self.running = true;
        Ok(())
    }

    pub fn get_real(&mut self, vrs: &[Vr], out: &mut [f64]) -> FmiResult<()> {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: `vrs` and `out` hold `vrs.len()` elements each, valid for the call.
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }

    pub fn get_integer(&mut self, vrs: &[Vr], out: &mut [i32]) -> FmiResult<()> {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: as get_real.
        let s = unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetInteger", s)
    }

    pub fn get_boolean(&mut self, vrs: &[Vr], out: &mut [i32]) -> FmiResult<()> {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: as get_real (fmi2Boolean is an int).
        let s = unsafe { (self.api.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetBoolean", s)
    }

    pub fn set_real(&mut self, vrs: &[Vr], values: &[f64]) -> FmiResult<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both slices hold `vrs.len()` elements, valid for the call.
        let s = unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }

    pub fn set_integer(&mut self, vrs: &[Vr], values: &[i32]) -> FmiResult<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: as set_real.
        let s = unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", s)
    }

    pub fn set_boolean(&mut self, vrs: &[Vr], values: &[i32]) -> FmiResult<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: as set_real (fmi2Boolean is an int).
        let s = unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetBoolean", s)
    }

    pub fn set_real_input_derivatives(&mut self, vrs: &[Vr], orders: &[i32], values: &[f64]) -> FmiResult<()> {
        assert!(vrs.len() == orders.len() && vrs.len() == values.len());
        // SAFETY: the three slices hold `vrs.len()` elements, valid for the call.
        let s = unsafe {
            (self.api.set_real_input_derivatives)(self.c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr())
        };
        self.check("fmi2SetRealInputDerivatives", s)
    }

    /// fmi2DoStep; a discard is an error too, and says whether the FMU asked to terminate.
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult<()> {
        // SAFETY: a live instance of this library; plain values.
        let s = unsafe { (self.api.do_step)(self.c, t, h, fmi2True) };
        let r = self.check("fmi2DoStep", s);
        if let Err(mut e) = r {
            self.running = false;
            if e.status == fmi2Status::fmi2Discard {
                let mut terminated = fmi2False;
                // SAFETY: a live instance; `terminated` is a valid fmi2Boolean to write.
                let s = unsafe { (self.api.get_boolean_status)(self.c, fmi2Terminated, &mut terminated) };
                if s == fmi2Status::fmi2OK && terminated == fmi2True {
                    e.messages.push("the FMU asks to terminate the simulation".into());
                }
            }
            return Err(e);
        }
        Ok(())
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance of this library, freed once; fmi2Terminate first where the
        // state allows it (its status does not matter here).
        unsafe {
            if self.running {
                (self.api.terminate)(self.c);
            }
            (self.api.free_instance)(self.c);
        }
    }
}

/// The file URI of a directory (fmuResourceLocation).
pub fn file_uri(dir: &Path) -> String {
    let mut uri = String::from("file://");
    for b in dir.to_string_lossy().bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => uri.push(b as char),
            _ => uri.push_str(&format!("%{b:02X}")),
        }
    }
    uri
}
