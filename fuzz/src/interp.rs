//! The fuzz interpreter: bytes -> a sequence of FMI 2.0 calls with arbitrary arguments against
//! the real exported `fmi2*` symbols (linked from the `asst` rlib), checked by oracles.
//!
//! Shared by the libFuzzer target `fuzz/fuzz_targets/api_sequence.rs` (nightly, cargo-fuzz) and
//! the deterministic corpus replay `tests/api/fuzz_replay.rs` (stable, part of `cargo test`); both
//! include this file with `#[path]`, and both link the crate with `extern crate asst`.
//!
//! Oracles, beyond "no crash, no sanitizer report, no panic":
//! * every status is one of fmi2OK..fmi2Fatal, never fmi2Pending, and never fmi2Fatal (which
//!   only an internal panic produces);
//! * fmi2Error comes with exactly one log line at fmi2Error, and fmi2OK with none; the logger
//!   gets "%s" as its format, a category and the importer's componentEnvironment;
//! * the lifecycle follows the FMI 2.0 state table (crates/fmi-host/src/fmi2_table.rs, typed in
//!   from the standard): a call the table forbids is fmi2Error, and fmi2Error puts the instance
//!   into the error state; successful calls make the standard's transitions;
//! * no fmi2GetReal, fmi2GetRealOutputDerivatives or fmi2GetRealStatus ever returns a NaN;
//! * fmi2Instantiate with valid arguments returns an instance; with bad ones NULL;
//! * fmi2DoStep never returns fmi2Discard (DESIGN s.4, pitfall 7).
#![allow(dead_code, clippy::missing_safety_doc)]

use std::ffi::{CString, c_char, c_int, c_long, c_void};
use std::ptr::{null, null_mut};

#[path = "../../crates/fmi-host/src/fmi2_table.rs"]
mod fmi2_table;
use fmi2_table::{A, St, cell};

pub type LoggerFn = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

#[repr(C)]
pub struct Callbacks {
    pub logger: Option<LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

/// Mirrors `fuzz_counts` of fuzz/src/logger.c.
#[repr(C)]
#[derive(Clone, Copy, Default, Debug, PartialEq)]
pub struct Counts {
    pub total: c_long,
    pub by_status: [c_long; 5],
    pub violations: c_long,
    pub bytes: c_long,
}

type C = *mut c_void;
type Vr = u32;
unsafe extern "C" {
    fn fmi2GetTypesPlatform() -> *const c_char;
    fn fmi2GetVersion() -> *const c_char;
    fn fmi2SetDebugLogging(c: C, on: c_int, n: usize, cats: *const *const c_char) -> c_int;
    fn fmi2Instantiate(
        name: *const c_char,
        ty: c_int,
        guid: *const c_char,
        res: *const c_char,
        cb: *const Callbacks,
        visible: c_int,
        logging: c_int,
    ) -> C;
    fn fmi2FreeInstance(c: C);
    fn fmi2SetupExperiment(c: C, tol_def: c_int, tol: f64, start: f64, stop_def: c_int, stop: f64) -> c_int;
    fn fmi2EnterInitializationMode(c: C) -> c_int;
    fn fmi2ExitInitializationMode(c: C) -> c_int;
    fn fmi2Terminate(c: C) -> c_int;
    fn fmi2Reset(c: C) -> c_int;
    fn fmi2GetReal(c: C, vr: *const Vr, n: usize, v: *mut f64) -> c_int;
    fn fmi2GetInteger(c: C, vr: *const Vr, n: usize, v: *mut c_int) -> c_int;
    fn fmi2GetBoolean(c: C, vr: *const Vr, n: usize, v: *mut c_int) -> c_int;
    fn fmi2GetString(c: C, vr: *const Vr, n: usize, v: *mut *const c_char) -> c_int;
    fn fmi2SetReal(c: C, vr: *const Vr, n: usize, v: *const f64) -> c_int;
    fn fmi2SetInteger(c: C, vr: *const Vr, n: usize, v: *const c_int) -> c_int;
    fn fmi2SetBoolean(c: C, vr: *const Vr, n: usize, v: *const c_int) -> c_int;
    fn fmi2SetString(c: C, vr: *const Vr, n: usize, v: *const *const c_char) -> c_int;
    fn fmi2GetFMUstate(c: C, s: *mut *mut c_void) -> c_int;
    fn fmi2SetFMUstate(c: C, s: *mut c_void) -> c_int;
    fn fmi2FreeFMUstate(c: C, s: *mut *mut c_void) -> c_int;
    fn fmi2SerializedFMUstateSize(c: C, s: *mut c_void, n: *mut usize) -> c_int;
    fn fmi2SerializeFMUstate(c: C, s: *mut c_void, b: *mut c_char, n: usize) -> c_int;
    fn fmi2DeSerializeFMUstate(c: C, b: *const c_char, n: usize, s: *mut *mut c_void) -> c_int;
    fn fmi2GetDirectionalDerivative(
        c: C,
        u: *const Vr,
        nu: usize,
        k: *const Vr,
        nk: usize,
        dk: *const f64,
        du: *mut f64,
    ) -> c_int;
    fn fmi2SetRealInputDerivatives(c: C, vr: *const Vr, n: usize, o: *const c_int, v: *const f64) -> c_int;
    fn fmi2GetRealOutputDerivatives(c: C, vr: *const Vr, n: usize, o: *const c_int, v: *mut f64) -> c_int;
    fn fmi2DoStep(c: C, t: f64, h: f64, no_prior: c_int) -> c_int;
    fn fmi2CancelStep(c: C) -> c_int;
    fn fmi2GetStatus(c: C, k: c_int, v: *mut c_int) -> c_int;
    fn fmi2GetRealStatus(c: C, k: c_int, v: *mut f64) -> c_int;
    fn fmi2GetIntegerStatus(c: C, k: c_int, v: *mut c_int) -> c_int;
    fn fmi2GetBooleanStatus(c: C, k: c_int, v: *mut c_int) -> c_int;
    fn fmi2GetStringStatus(c: C, k: c_int, v: *mut *const c_char) -> c_int;
}

const OK: c_int = 0;
const WARNING: c_int = 1;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

mod input;
mod steps;
use input::CATEGORIES;
pub use input::Input;
// The deserializer target uses them all; other includers of this file (tests/api/fuzz_replay.rs) some.
#[allow(unused_imports)]
pub use steps::{deserialize_target, fix_up, fnv1a64, model_description};

/// What is known of an FMU state: the lifecycle state and time it holds, when known.
type Meta = Option<(St, f64)>;

struct Slot {
    c: C,
    env: Box<Counts>,
    _cb: Box<Callbacks>,
    _name: CString,
    /// Shadow lifecycle state; None once it cannot be known (a state restored from mutated bytes).
    life: Option<St>,
    t: f64,
    states: Vec<(usize, Meta)>,
    /// Whether messages of category logStatusError reach the logger: the host may switch the
    /// category off (fmi2SetDebugLogging); None where the standard leaves it open (loggingOn =
    /// fmi2False with no categories: "debug logging" off; whether errors still show is the FMU's
    /// choice).
    errors_logged: Option<bool>,
}

pub struct Interp {
    logger: LoggerFn,
    guid: CString,
    real_outputs: Vec<u32>,
    slots: Vec<Slot>,
    blobs: Vec<(Vec<u8>, Meta)>,
    freed: Vec<usize>,
    orphan_env: Box<Counts>,
    pub calls: u64,
    /// Set by the deserializer target: bytes to hand to fmi2DeSerializeFMUstate.
    pub default_start: f64,
}

fn transition(f: &str, from: St) -> St {
    match f {
        "fmi2EnterInitializationMode" => St::InitializationMode,
        "fmi2ExitInitializationMode" | "fmi2DoStep" => St::StepComplete,
        "fmi2Terminate" => St::Terminated,
        "fmi2Reset" => St::Instantiated,
        _ => from,
    }
}

impl Drop for Interp {
    fn drop(&mut self) {
        for s in self.slots.drain(..) {
            // SAFETY: a live instance of ours.
            unsafe { fmi2FreeInstance(s.c) };
        }
    }
}

impl Interp {
    /// `md`: the text of modelDescription.xml (GUID and the Real outputs are read from it).
    pub fn new(logger: LoggerFn, md: &str) -> Self {
        let (guid, real_outputs) = model_description(md);
        Self {
            logger,
            guid: CString::new(guid).unwrap(),
            real_outputs,
            slots: Vec::new(),
            blobs: Vec::new(),
            freed: Vec::new(),
            orphan_env: Box::default(),
            calls: 0,
            default_start: 0.0,
        }
    }

    fn callbacks(&self, env: *mut Counts) -> Box<Callbacks> {
        Box::new(Callbacks {
            logger: Some(self.logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: env as *mut c_void,
        })
    }

    /// Runs one status-returning call on slot `k` and applies every oracle.
    fn checked(&mut self, k: usize, f: &'static str, call: impl FnOnce(C) -> c_int) -> c_int {
        self.calls += 1;
        let slot = &mut self.slots[k];
        let before = *slot.env;
        let rc = call(slot.c);
        let after = *slot.env;
        let d = |i: usize| after.by_status[i] - before.by_status[i];
        assert!(
            (0..=4).contains(&rc),
            "{f} returned {rc}, not an fmi2Status (or fmi2Pending)"
        );
        assert_ne!(rc, FATAL, "{f} returned fmi2Fatal: an internal panic");
        assert_eq!(
            after.violations, 0,
            "{f}: logger contract violated (NULL category or format != \"%s\")"
        );
        match rc {
            ERROR => match slot.errors_logged {
                Some(true) => assert!(
                    d(3) == 1 && d(4) == 0 && d(2) == 0,
                    "{f}: fmi2Error must come with exactly one error line: {before:?} -> {after:?}"
                ),
                Some(false) => assert!(d(3) == 0, "{f}: error logged with logStatusError switched off"),
                None => assert!(d(3) <= 1 && d(4) == 0),
            },
            OK => assert!(
                d(3) == 0 && d(4) == 0 && d(2) == 0,
                "{f}: fmi2OK but an error line: {after:?}"
            ),
            _ => assert!(d(3) == 0 && d(4) == 0, "{f}: {rc} with an error line: {after:?}"),
        }
        if let Some(life) = slot.life {
            if cell(f, life) == A::N {
                assert_eq!(rc, ERROR, "{f} is illegal in state {life:?} and must give fmi2Error");
            }
            slot.life = Some(match rc {
                ERROR => St::Error,
                OK | WARNING => transition(f, life),
                _ => life,
            });
        } else if rc == ERROR {
            slot.life = Some(St::Error);
        }
        rc
    }

    /// Executes the whole input.
    pub fn run(&mut self, data: &[u8]) {
        let mut inp = Input::new(data);
        let mut ops = 0;
        while !inp.done() && ops < 256 {
            ops += 1;
            self.op(&mut inp);
        }
        // Every instance ends with a full, legal shutdown attempt where its state allows.
        for k in 0..self.slots.len() {
            self.drain_states(k);
        }
    }

    fn drain_states(&mut self, k: usize) {
        let handles: Vec<usize> = self.slots[k].states.iter().map(|s| s.0).collect();
        for h in handles {
            if self.slots[k].life.is_some_and(|l| cell("fmi2FreeFMUstate", l) != A::N) {
                let mut p = h as *mut c_void;
                // SAFETY: a state handle this instance gave out.
                let rc = self.checked(k, "fmi2FreeFMUstate", |c| unsafe { fmi2FreeFMUstate(c, &mut p) });
                if rc == OK {
                    assert!(p.is_null());
                }
            }
        }
        self.slots[k].states.clear();
    }

    fn pick(&self, inp: &mut Input) -> Option<usize> {
        if self.slots.is_empty() {
            None
        } else {
            Some(inp.u8() as usize % self.slots.len())
        }
    }

    fn op(&mut self, inp: &mut Input) {
        let code = inp.u8() % 28;
        if code == 0 || self.slots.is_empty() {
            return self.instantiate(inp);
        }
        let k = self.pick(inp).unwrap();
        // SAFETY of every call below: the component is a live instance of ours, every array
        // pointer is NULL or points to at least n elements, strings are NUL-terminated.
        unsafe {
            match code {
                1 => {
                    self.drain_states(k);
                    let s = self.slots.swap_remove(k);
                    self.calls += 1;
                    fmi2FreeInstance(s.c);
                    // a freed instance's states are gone; remember their handles as stale
                    self.freed.extend(s.states.iter().map(|x| x.0));
                }
                2 => {
                    let start = if inp.u8() < 200 { 0.0 } else { inp.f64() };
                    let stop_def = inp.u8() & 1;
                    let stop = inp.f64();
                    let rc = self.checked(k, "fmi2SetupExperiment", |c| {
                        fmi2SetupExperiment(c, inp.u8() as c_int & 1, 1e-6, start, stop_def as c_int, stop)
                    });
                    if rc == OK {
                        self.slots[k].t = start;
                    }
                }
                3 => {
                    self.checked(k, "fmi2EnterInitializationMode", |c| fmi2EnterInitializationMode(c));
                }
                4 => {
                    self.checked(k, "fmi2ExitInitializationMode", |c| fmi2ExitInitializationMode(c));
                }
                5 => {
                    self.checked(k, "fmi2Terminate", |c| fmi2Terminate(c));
                }
                6 => {
                    if self.checked(k, "fmi2Reset", |c| fmi2Reset(c)) == OK {
                        self.slots[k].t = self.default_start;
                    }
                }
                7 | 8 => {
                    let n = inp.n();
                    let vrs: Vec<u32> = (0..n).map(|_| inp.vr()).collect();
                    let nulls = inp.u8();
                    let vp = if nulls == 1 { null() } else { vrs.as_ptr() };
                    if code == 7 {
                        let mut out = vec![f64::NAN; n];
                        let op = if nulls == 2 { null_mut() } else { out.as_mut_ptr() };
                        let rc = self.checked(k, "fmi2GetReal", |c| fmi2GetReal(c, vp, n, op));
                        if rc == OK && nulls != 2 {
                            assert!(
                                out.iter().all(|v| !v.is_nan()),
                                "fmi2GetReal returned NaN: {vrs:?} -> {out:?}"
                            );
                        }
                    } else {
                        let mut out = vec![0 as c_int; n];
                        let op = if nulls == 2 { null_mut() } else { out.as_mut_ptr() };
                        self.checked(k, "fmi2GetInteger", |c| fmi2GetInteger(c, vp, n, op));
                    }
                }
                9 => {
                    let n = inp.n();
                    let vrs: Vec<u32> = (0..n).map(|_| inp.vr()).collect();
                    let mut b = vec![0 as c_int; n];
                    let mut s = vec![null::<c_char>(); n];
                    if inp.u8() & 1 == 0 {
                        self.checked(k, "fmi2GetBoolean", |c| {
                            fmi2GetBoolean(c, vrs.as_ptr(), n, b.as_mut_ptr())
                        });
                    } else {
                        self.checked(k, "fmi2GetString", |c| {
                            fmi2GetString(c, vrs.as_ptr(), n, s.as_mut_ptr())
                        });
                    }
                }
                10 | 11 => {
                    let n = inp.n();
                    let vrs: Vec<u32> = (0..n).map(|_| inp.vr()).collect();
                    let nulls = inp.u8();
                    let vp = if nulls == 1 { null() } else { vrs.as_ptr() };
                    if code == 10 {
                        let vals: Vec<f64> = (0..n).map(|_| inp.f64()).collect();
                        let p = if nulls == 2 { null() } else { vals.as_ptr() };
                        self.checked(k, "fmi2SetReal", |c| fmi2SetReal(c, vp, n, p));
                    } else {
                        let vals: Vec<c_int> = (0..n).map(|_| inp.u32() as c_int).collect();
                        let p = if nulls == 2 { null() } else { vals.as_ptr() };
                        self.checked(k, "fmi2SetInteger", |c| fmi2SetInteger(c, vp, n, p));
                    }
                }
                12 => {
                    let n = inp.n();
                    let vrs: Vec<u32> = (0..n).map(|_| inp.vr()).collect();
                    let b = vec![1 as c_int; n];
                    let text = CString::new("x").unwrap();
                    let s = vec![text.as_ptr(); n];
                    if inp.u8() & 1 == 0 {
                        self.checked(k, "fmi2SetBoolean", |c| fmi2SetBoolean(c, vrs.as_ptr(), n, b.as_ptr()));
                    } else {
                        self.checked(k, "fmi2SetString", |c| fmi2SetString(c, vrs.as_ptr(), n, s.as_ptr()));
                    }
                }
                13 => {
                    // new state, or update one of ours
                    let reuse = inp.u8();
                    let mut p: *mut c_void = if reuse & 1 == 1 && !self.slots[k].states.is_empty() {
                        self.slots[k].states[reuse as usize % self.slots[k].states.len()].0 as *mut c_void
                    } else {
                        null_mut()
                    };
                    let had = p as usize;
                    let meta = self.slots[k].life.map(|l| (l, self.slots[k].t));
                    let rc = self.checked(k, "fmi2GetFMUstate", |c| fmi2GetFMUstate(c, &mut p));
                    if rc == OK {
                        assert!(!p.is_null());
                        let s = &mut self.slots[k];
                        s.states.retain(|x| x.0 != had && x.0 != p as usize);
                        s.states.push((p as usize, meta));
                    }
                }
                14 => {
                    let (h, meta) = self.some_state(k, inp);
                    let rc = self.checked(k, "fmi2SetFMUstate", |c| fmi2SetFMUstate(c, h as *mut c_void));
                    if rc == OK {
                        match meta {
                            Some((l, t)) => {
                                self.slots[k].life = Some(l);
                                self.slots[k].t = t;
                            }
                            None => {
                                // Restored from mutated bytes: the shadow knows neither the state
                                // nor the time. Ask the FMU for the time, as the deserializer
                                // target does; where it cannot tell (before initialization), the
                                // time stays unknown (NaN) until a setup, a reset or a step.
                                self.slots[k].life = None;
                                let mut now = f64::NAN;
                                let rc = self.checked(k, "fmi2GetRealStatus", |c| fmi2GetRealStatus(c, 2, &mut now));
                                self.slots[k].t = if rc == OK { now } else { f64::NAN };
                            }
                        }
                    }
                }
                15 => {
                    let (h, _) = self.some_state(k, inp);
                    let mut p = h as *mut c_void;
                    let rc = self.checked(k, "fmi2FreeFMUstate", |c| fmi2FreeFMUstate(c, &mut p));
                    if rc == OK {
                        assert!(p.is_null(), "fmi2FreeFMUstate leaves the pointer set");
                        self.slots[k].states.retain(|x| x.0 != h);
                        if h != 0 {
                            self.freed.push(h);
                        }
                    }
                }
                16 => {
                    let (h, meta) = self.some_state(k, inp);
                    let mut n = 0usize;
                    let rc = self.checked(k, "fmi2SerializedFMUstateSize", |c| {
                        fmi2SerializedFMUstateSize(c, h as *mut c_void, &mut n)
                    });
                    let size = match inp.u8() {
                        0..=200 if rc == OK => n,
                        201..=230 => n.saturating_sub(1),
                        _ => n + 1,
                    }
                    .min(1 << 20);
                    let mut buf = vec![0u8; size];
                    let rc = self.checked(k, "fmi2SerializeFMUstate", |c| {
                        fmi2SerializeFMUstate(c, h as *mut c_void, buf.as_mut_ptr() as *mut c_char, size)
                    });
                    if rc == OK && self.blobs.len() < 8 {
                        self.blobs.push((buf, meta));
                    }
                }
                17 => {
                    let (bytes, meta) = self.blob(inp);
                    let mut p: *mut c_void = null_mut();
                    let rc = self.checked(k, "fmi2DeSerializeFMUstate", |c| {
                        fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut p)
                    });
                    if rc == OK {
                        assert!(!p.is_null());
                        self.slots[k].states.push((p as usize, meta));
                    }
                }
                18 => {
                    let n = inp.n();
                    let vrs: Vec<u32> = (0..n).map(|_| inp.vr()).collect();
                    let orders: Vec<c_int> = (0..n).map(|_| (inp.u8() % 5) as c_int - 1).collect();
                    let vals: Vec<f64> = (0..n).map(|_| inp.f64()).collect();
                    self.checked(k, "fmi2SetRealInputDerivatives", |c| {
                        fmi2SetRealInputDerivatives(c, vrs.as_ptr(), n, orders.as_ptr(), vals.as_ptr())
                    });
                }
                19 => {
                    let n = inp.n();
                    let vrs: Vec<u32> = (0..n).map(|_| inp.vr()).collect();
                    let orders: Vec<c_int> = (0..n).map(|_| (inp.u8() % 4) as c_int - 1).collect();
                    let mut out = vec![f64::NAN; n];
                    let rc = self.checked(k, "fmi2GetRealOutputDerivatives", |c| {
                        fmi2GetRealOutputDerivatives(c, vrs.as_ptr(), n, orders.as_ptr(), out.as_mut_ptr())
                    });
                    if rc == OK {
                        assert!(
                            out.iter().all(|v| !v.is_nan()),
                            "output derivative NaN: {vrs:?} -> {out:?}"
                        );
                    }
                }
                20..=23 => self.do_step(k, inp),
                24 => {
                    self.checked(k, "fmi2CancelStep", |c| fmi2CancelStep(c));
                }
                25 => {
                    let kind = (inp.u8() % 6) as c_int - 1;
                    let null_out = inp.u8() == 0xFF;
                    let mut i: c_int = 0;
                    let mut r = 0.0f64;
                    let mut s: *const c_char = null();
                    match inp.u8() % 5 {
                        0 => {
                            let p = if null_out { null_mut() } else { &mut i as *mut c_int };
                            self.checked(k, "fmi2GetStatus", |c| fmi2GetStatus(c, kind, p));
                        }
                        1 => {
                            let p = if null_out { null_mut() } else { &mut r as *mut f64 };
                            let rc = self.checked(k, "fmi2GetRealStatus", |c| fmi2GetRealStatus(c, kind, p));
                            if rc == OK {
                                assert!(r.is_finite(), "fmi2GetRealStatus gave {r}");
                            }
                        }
                        2 => {
                            let p = if null_out { null_mut() } else { &mut i as *mut c_int };
                            self.checked(k, "fmi2GetIntegerStatus", |c| fmi2GetIntegerStatus(c, kind, p));
                        }
                        3 => {
                            let p = if null_out { null_mut() } else { &mut i as *mut c_int };
                            self.checked(k, "fmi2GetBooleanStatus", |c| fmi2GetBooleanStatus(c, kind, p));
                        }
                        _ => {
                            let p = if null_out {
                                null_mut()
                            } else {
                                &mut s as *mut *const c_char
                            };
                            self.checked(k, "fmi2GetStringStatus", |c| fmi2GetStringStatus(c, kind, p));
                        }
                    }
                }
                26 => {
                    let n = inp.u8() as usize % 4;
                    let cats: Vec<CString> = (0..n)
                        .map(|_| CString::new(CATEGORIES[inp.u8() as usize % CATEGORIES.len()]).unwrap())
                        .collect();
                    let mut ptrs: Vec<*const c_char> = cats.iter().map(|s| s.as_ptr()).collect();
                    if n > 0 && inp.u8() == 0xFF {
                        ptrs[0] = null();
                    }
                    let on = inp.u8() as c_int % 3;
                    let rc = self.checked(k, "fmi2SetDebugLogging", |c| {
                        fmi2SetDebugLogging(c, on, n, ptrs.as_ptr())
                    });
                    if rc == OK {
                        let slot = &mut self.slots[k];
                        if n == 0 {
                            slot.errors_logged = if on != 0 { Some(true) } else { None };
                        }
                        for c in &cats {
                            if matches!(c.to_str(), Ok("logStatusError" | "logAll")) {
                                slot.errors_logged = Some(on != 0);
                            }
                        }
                    }
                }
                _ => {
                    // unsupported and component-less functions, and calls with a NULL component
                    let mut r = [0.0f64; 2];
                    let vr = [inp.vr(), inp.vr()];
                    let dv = [1.0f64, 1.0];
                    self.checked(k, "fmi2GetDirectionalDerivative", |c| {
                        fmi2GetDirectionalDerivative(c, vr.as_ptr(), 1, vr.as_ptr(), 1, dv.as_ptr(), r.as_mut_ptr())
                    });
                    assert!(!fmi2GetTypesPlatform().is_null() && !fmi2GetVersion().is_null());
                    let rc = fmi2DoStep(null_mut(), 0.0, 1e-3, 1);
                    assert!(rc == ERROR || rc == FATAL);
                    let rc = fmi2SetReal(null_mut(), vr.as_ptr(), 1, dv.as_ptr());
                    assert!(rc == ERROR || rc == FATAL);
                    fmi2FreeInstance(null_mut());
                }
            }
        }
    }
}
