//! What the host sees of an FMU's calls besides their statuses: the logger's lines, one recorder
//! per instance reached through componentEnvironment, the breaches of the logger's contract, and
//! the time of every call against the FMU's limit.

use crate::c_api::{CallbackFunctions, LoggerFn, Status};
use std::collections::HashSet;
use std::ffi::{CStr, c_char, c_long, c_void};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

type SinkFn = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, *const c_char);

// src/logger.c, linked by build.rs.
unsafe extern "C" {
    fn fmi_host_set_sink(sink: SinkFn);
    fn fmi_host_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: Status,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn fmi_host_calloc(n: usize, size: usize) -> *mut c_void;
    fn fmi_host_free(p: *mut c_void);
    fn fmi_host_alloc_calls() -> c_long;
    fn fmi_host_free_calls() -> c_long;
}

#[derive(Clone, Debug)]
pub struct LogLine {
    pub instance: String,
    pub status: Status,
    pub category: String,
    pub format: String,
    pub text: String,
}

/// One instance's log lines, reached by the logger through componentEnvironment: the logger
/// takes it for one while it lives.
pub struct Recorder {
    pub lines: Mutex<Vec<LogLine>>,
}

fn live_envs() -> &'static Mutex<HashSet<usize>> {
    static S: OnceLock<Mutex<HashSet<usize>>> = OnceLock::new();
    S.get_or_init(Default::default)
}

impl Recorder {
    pub fn new() -> Box<Recorder> {
        let rec = Box::new(Recorder {
            lines: Mutex::default(),
        });
        live_envs().lock().unwrap().insert(&*rec as *const Recorder as usize);
        rec
    }

    pub fn take(&self) -> Vec<LogLine> {
        std::mem::take(&mut *self.lines.lock().unwrap())
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        live_envs().lock().unwrap().remove(&(self as *const Recorder as usize));
    }
}

/// The callbacks of an instance: the C logger with `rec` as componentEnvironment, the counting
/// memory functions.
pub fn callbacks(rec: &Recorder) -> Box<CallbackFunctions> {
    static SINK: OnceLock<()> = OnceLock::new();
    // SAFETY: installs a function with the signature logger.c calls, once.
    SINK.get_or_init(|| unsafe { fmi_host_set_sink(sink) });
    Box::new(CallbackFunctions {
        logger: Some(fmi_host_logger as LoggerFn),
        allocate_memory: Some(fmi_host_calloc),
        free_memory: Some(fmi_host_free),
        step_finished: None,
        component_environment: rec as *const Recorder as *mut c_void,
    })
}

/// How often the FMU called the memory callbacks (allocate, free): never, since it declares
/// canNotUseMemoryManagementFunctions.
pub fn memory_calls() -> (c_long, c_long) {
    // SAFETY: counters of logger.c.
    unsafe { (fmi_host_alloc_calls(), fmi_host_free_calls()) }
}

/// Contract violations: of the logger (unknown environment, NULL category, a format other than
/// "%s", a status out of range) and calls slower than the FMU's limit.
pub fn violations() -> &'static Mutex<Vec<String>> {
    static V: OnceLock<Mutex<Vec<String>>> = OnceLock::new();
    V.get_or_init(Default::default)
}

pub fn assert_no_violations() {
    let v = violations().lock().unwrap();
    assert!(v.is_empty(), "host contract violations: {v:#?}");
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
        format,
        text,
    };
    if std::env::var_os("HOSTILE_ECHO_LOG").is_some() {
        eprintln!("[fmu log] {line:?}");
    }
    if live_envs().lock().unwrap().contains(&(env as usize)) {
        // SAFETY: env is a live Recorder, registered by its instance and forgotten before it is
        // dropped.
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

fn slowest() -> &'static Mutex<(Duration, String)> {
    static S: OnceLock<Mutex<(Duration, String)>> = OnceLock::new();
    S.get_or_init(|| Mutex::new((Duration::ZERO, String::new())))
}

/// The slowest call timed so far and what it was.
pub fn slowest_call() -> (Duration, String) {
    slowest().lock().unwrap().clone()
}

/// Runs one FMI call, keeps the slowest, and records a violation past `limit`.
pub fn timed<R>(limit: Duration, what: impl FnOnce() -> String, call: impl FnOnce() -> R) -> R {
    let start = Instant::now();
    let r = call();
    let took = start.elapsed();
    let mut s = slowest().lock().unwrap();
    if took > s.0 {
        *s = (took, what());
        if took > limit {
            violations().lock().unwrap().push(format!("{} took {took:?}", s.1));
        }
    } else if took > limit {
        violations().lock().unwrap().push(format!("{} took {took:?}", what()));
    }
    r
}
