//! The FMI 3.0 fuzz interpreter: bytes -> a sequence of FMI 3.0 calls with arbitrary arguments
//! against the real exported `fmi3*` symbols (linked from the `asst` rlib), checked by oracles.
//! Shared by the libFuzzer target `fuzz/fuzz_targets/api_sequence3.rs` and the stable replay in
//! `tests/fmi3.rs`; both include this file with `#[path]` and link the crate with
//! `extern crate asst`. The C types are written from fmi3FunctionTypes.h here, not taken from the
//! layer; FMI 3.0's logger is not variadic, so it is Rust.
//!
//! Oracles, beyond "no crash, no sanitizer report, no panic":
//! * every status is fmi3OK, fmi3Warning, fmi3Discard or fmi3Error, never fmi3Fatal (which only
//!   an internal panic produces);
//! * fmi3Error comes with exactly one log line at fmi3Error, naming the function first; fmi3OK
//!   with none;
//! * a call that FMI 3.0's state machine (sections 2.3, 4.2, as this interpreter types it in)
//!   does not allow in the shadow state is fmi3Error, and fmi3Error leaves the instance
//!   terminated; successful calls make the standard's transitions;
//! * no fmi3GetFloat64 or fmi3GetOutputDerivatives ever returns a NaN or an infinity;
//! * fmi3DoStep returns early only when allowed and before the step's end, with
//!   eventHandlingNeeded only with event mode, and lastSuccessfulTime inside the step;
//! * fmi3InstantiateCoSimulation with valid arguments returns an instance; with bad ones NULL.
#![allow(dead_code, clippy::missing_safety_doc)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};

mod input;
use input::CATEGORIES;
pub use input::Input;

mod c3;
use c3::*;

pub mod state3;

const OK: c_int = 0;
const ERROR: c_int = 3;
const FATAL: c_int = 4;
/// The value reference of `time` (docs/fmi3.md).
const TIME_VR: Vr = 999_999;

/// The states of FMI 3.0 Co-Simulation this FMU can be in (sections 2.3, 4.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    Instantiated,
    InitializationMode,
    EventMode,
    StepMode,
    Terminated,
}
use St::*;

/// Whether FMI 3.0 allows `f` in state `s` (typed in from sections 2.3 and 4.2).
fn allowed(f: &str, s: St) -> bool {
    match f {
        "fmi3EnterInitializationMode" => s == Instantiated,
        "fmi3ExitInitializationMode" => s == InitializationMode,
        "fmi3EnterEventMode" | "fmi3DoStep" => s == StepMode,
        "fmi3EnterStepMode" | "fmi3UpdateDiscreteStates" => s == EventMode,
        "fmi3Terminate" => matches!(s, EventMode | StepMode),
        "fmi3SetFloat64" | "fmi3SetInt32" | "fmi3SetString" => s != Terminated,
        "fmi3GetOutputDerivatives" => matches!(s, StepMode | Terminated),
        "fmi3GetDirectionalDerivative" => s != Instantiated,
        _ => true,
    }
}

/// The lines the logger got, by status (fmi3OK .. fmi3Fatal), and the first function named by
/// the last error line.
#[derive(Default, Debug, Clone)]
pub struct Counts {
    pub by_status: [u64; 5],
    pub last_error: String,
}

unsafe extern "C" fn logger(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    // SAFETY: env is the Counts box of the instance; the FMU passes valid strings.
    unsafe {
        let counts = &mut *(env as *mut Counts);
        assert!(!category.is_null() && !message.is_null(), "logger got a NULL string");
        assert!((0..=4).contains(&status), "logger got status {status}");
        counts.by_status[status as usize] += 1;
        if status == ERROR {
            counts.last_error = CStr::from_ptr(message).to_string_lossy().into_owned();
        }
    }
}

struct Slot {
    c: I,
    counts: Box<Counts>,
    event_mode: bool,
    early_return: bool,
    /// Shadow state; None once it cannot be known (a state restored from mutated bytes).
    life: Option<St>,
    t: f64,
    states: Vec<usize>,
}

pub struct Interp {
    token: CString,
    n_vr: u32,
    slots: Vec<Slot>,
    blobs: Vec<Vec<u8>>,
    pub calls: u64,
}

impl Drop for Interp {
    fn drop(&mut self) {
        for s in self.slots.drain(..) {
            // SAFETY: a live instance of ours.
            unsafe { fmi3FreeInstance(s.c) };
        }
    }
}

impl Interp {
    /// `token`: the FMU's instantiationToken; `n_vr`: value references below it are the table's.
    pub fn new(token: &str, n_vr: u32) -> Self {
        Self {
            token: CString::new(token).unwrap(),
            n_vr,
            slots: Vec::new(),
            blobs: Vec::new(),
            calls: 0,
        }
    }

    /// Runs one status-returning call on slot `k` and applies every oracle.
    fn checked(&mut self, k: usize, f: &'static str, call: impl FnOnce(I) -> c_int) -> c_int {
        self.calls += 1;
        let slot = &mut self.slots[k];
        let before = slot.counts.by_status;
        let rc = call(slot.c);
        let after = slot.counts.by_status;
        let d = |i: usize| after[i] - before[i];
        assert!((0..=4).contains(&rc), "{f} returned {rc}, not an fmi3Status");
        assert_ne!(rc, FATAL, "{f} returned fmi3Fatal: an internal panic");
        match rc {
            ERROR => {
                assert!(
                    d(3) == 1 && d(4) == 0,
                    "{f}: fmi3Error must come with exactly one error line: {after:?}"
                );
                assert!(
                    slot.counts.last_error.starts_with(f),
                    "{f}: the line names another: {}",
                    slot.counts.last_error
                );
            }
            _ => assert!(d(3) == 0 && d(4) == 0, "{f}: status {rc} with an error line: {after:?}"),
        }
        if let Some(life) = slot.life
            && !allowed(f, life)
        {
            assert_eq!(rc, ERROR, "{f} is illegal in state {life:?} and must give fmi3Error");
        }
        slot.life = match rc {
            ERROR => Some(Terminated),
            OK => slot.life.map(|life| match f {
                "fmi3EnterInitializationMode" => InitializationMode,
                "fmi3ExitInitializationMode" if slot.event_mode => EventMode,
                "fmi3ExitInitializationMode" | "fmi3EnterStepMode" | "fmi3DoStep" => StepMode,
                "fmi3EnterEventMode" => EventMode,
                "fmi3Terminate" => Terminated,
                "fmi3Reset" => Instantiated,
                _ => life,
            }),
            _ => slot.life,
        };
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
        for k in 0..self.slots.len() {
            for h in std::mem::take(&mut self.slots[k].states) {
                let mut p = h as *mut c_void;
                // SAFETY: a state handle this instance gave out.
                if self.checked(k, "fmi3FreeFMUState", |c| unsafe { fmi3FreeFMUState(c, &mut p) }) == OK {
                    assert!(p.is_null());
                }
            }
        }
    }

    /// A value reference: the table's, time, or anything.
    fn vr(&self, inp: &mut Input) -> Vr {
        match inp.u8() {
            b @ 0..=199 => b as u32 % self.n_vr.max(1),
            200..=219 => TIME_VR,
            _ => inp.vr(),
        }
    }

    fn instantiate(&mut self, inp: &mut Input) {
        let mut counts = Box::<Counts>::default();
        let env = &mut *counts as *mut Counts as *mut c_void;
        let (event_mode, early_return) = (inp.u8() & 1 == 1, inp.u8() & 1 == 1);
        let kind = inp.u8() % 8;
        let bad = CString::new("{not the token}").unwrap();
        let token = if kind == 1 {
            bad.as_ptr()
        } else if kind == 2 {
            null()
        } else {
            self.token.as_ptr()
        };
        let name: *const c_char = match kind {
            3 => null(),
            4 => c" ".as_ptr(),
            _ => c"fuzz".as_ptr(),
        };
        let required = [inp.vr()];
        let n_required = usize::from(kind == 5);
        self.calls += 1;
        // SAFETY: valid or NULL strings, an array of n_required value references, our logger.
        let c = unsafe {
            if kind == 6 {
                fmi3InstantiateModelExchange(name, token, null(), 0, 0, env, Some(logger))
            } else {
                let log: Log = if kind == 7 { None } else { Some(logger) };
                let env = if kind == 7 { null_mut() } else { env };
                fmi3InstantiateCoSimulation(
                    name,
                    token,
                    null(),
                    0,
                    inp.u8() & 1,
                    event_mode as B,
                    early_return as B,
                    required.as_ptr(),
                    n_required,
                    env,
                    log,
                    null(),
                )
            }
        };
        let valid = matches!(kind, 0 | 7);
        assert_eq!(c.is_null(), !valid, "instantiate kind {kind}: {:?}", counts.last_error);
        if valid {
            // Without a logger (kind 7) there is no line to check: record nothing of it.
            if kind == 7 {
                // SAFETY: ours, not yet used.
                unsafe { fmi3FreeInstance(c) };
                return;
            }
            let t = 0.0;
            self.slots.push(Slot {
                c,
                counts,
                event_mode,
                early_return,
                life: Some(Instantiated),
                t,
                states: Vec::new(),
            });
        } else {
            assert!(
                counts.by_status[3] == 1,
                "a refused instantiation logs one line: {counts:?}"
            );
        }
    }

    fn op(&mut self, inp: &mut Input) {
        let code = inp.u8() % 24;
        if code == 0 || self.slots.is_empty() {
            return self.instantiate(inp);
        }
        let k = inp.u8() as usize % self.slots.len();
        // SAFETY of every call below: the instance is a live one of ours, every array pointer is
        // NULL or points to at least its count of elements, strings are NUL-terminated.
        unsafe {
            match code {
                1 => {
                    let s = self.slots.swap_remove(k);
                    self.calls += 1;
                    fmi3FreeInstance(s.c);
                }
                2 => {
                    let start = if inp.u8() < 200 { 0.0 } else { inp.f64() };
                    let (stop_def, stop) = (inp.u8() & 1, inp.f64());
                    if self.checked(k, "fmi3EnterInitializationMode", |c| {
                        fmi3EnterInitializationMode(c, 0, 0.0, start, stop_def, stop)
                    }) == OK
                    {
                        self.slots[k].t = start;
                    }
                }
                3 => {
                    self.checked(k, "fmi3ExitInitializationMode", |c| fmi3ExitInitializationMode(c));
                }
                4 => {
                    self.checked(k, "fmi3EnterEventMode", |c| fmi3EnterEventMode(c));
                }
                5 => {
                    self.checked(k, "fmi3EnterStepMode", |c| fmi3EnterStepMode(c));
                }
                6 => {
                    let mut f = [7u8; 5];
                    let mut next = f64::NAN;
                    let null_one = inp.u8() == 0;
                    let rc = self.checked(k, "fmi3UpdateDiscreteStates", |c| {
                        let [a, b, d, e, g] = &mut f;
                        fmi3UpdateDiscreteStates(c, if null_one { null_mut() } else { a }, b, d, e, g, &mut next)
                    });
                    if rc == OK {
                        assert_eq!(f, [0; 5]);
                    }
                }
                7 | 8 => self.step(k, inp, code == 8),
                9 | 10 => {
                    let n = inp.n();
                    let vrs: Vec<Vr> = (0..n).map(|_| self.vr(inp)).collect();
                    let nv = if inp.u8() == 0 { n + 1 } else { n };
                    let mut v: Vec<f64> = (0..nv).map(|_| inp.f64()).collect();
                    if code == 9 {
                        let rc = self.checked(k, "fmi3GetFloat64", |c| {
                            fmi3GetFloat64(c, vrs.as_ptr(), n, v.as_mut_ptr(), nv)
                        });
                        if rc == OK {
                            assert!(v[..n].iter().all(|x| x.is_finite()), "fmi3GetFloat64 gave {v:?}");
                        }
                    } else {
                        self.checked(k, "fmi3SetFloat64", |c| {
                            fmi3SetFloat64(c, vrs.as_ptr(), n, v.as_ptr(), nv)
                        });
                    }
                }
                11 | 12 => {
                    let n = inp.n();
                    let vrs: Vec<Vr> = (0..n).map(|_| self.vr(inp)).collect();
                    let mut v: Vec<i32> = (0..n).map(|_| inp.u32() as i32 % 4).collect();
                    if code == 11 {
                        self.checked(k, "fmi3GetInt32", |c| {
                            fmi3GetInt32(c, vrs.as_ptr(), n, v.as_mut_ptr(), n)
                        });
                    } else {
                        self.checked(k, "fmi3SetInt32", |c| fmi3SetInt32(c, vrs.as_ptr(), n, v.as_ptr(), n));
                    }
                }
                13 => {
                    let n = inp.n();
                    let vrs: Vec<Vr> = (0..n).map(|_| self.vr(inp)).collect();
                    let mut b = vec![0u8; n];
                    let strings = vec![c"x".as_ptr(); n];
                    let mut sizes = vec![0usize; n];
                    let mut bins = vec![null::<u8>(); n];
                    match inp.u8() % 4 {
                        0 => self.checked(k, "fmi3GetBoolean", |c| {
                            fmi3GetBoolean(c, vrs.as_ptr(), n, b.as_mut_ptr(), n)
                        }),
                        1 => self.checked(k, "fmi3SetString", |c| {
                            fmi3SetString(c, vrs.as_ptr(), n, strings.as_ptr(), n)
                        }),
                        2 => self.checked(k, "fmi3GetBinary", |c| {
                            fmi3GetBinary(c, vrs.as_ptr(), n, sizes.as_mut_ptr(), bins.as_mut_ptr(), n)
                        }),
                        _ => self.checked(k, "fmi3GetClock", |c| fmi3GetClock(c, vrs.as_ptr(), n, b.as_mut_ptr())),
                    };
                }
                14 => {
                    let n = inp.n();
                    let vrs: Vec<Vr> = (0..n).map(|_| self.vr(inp)).collect();
                    let orders: Vec<i32> = (0..n).map(|_| inp.u8() as i32 % 4 - 1).collect();
                    let mut v = vec![f64::NAN; n];
                    if self.checked(k, "fmi3GetOutputDerivatives", |c| {
                        fmi3GetOutputDerivatives(c, vrs.as_ptr(), n, orders.as_ptr(), v.as_mut_ptr(), n)
                    }) == OK
                    {
                        assert!(v.iter().all(|x| x.is_finite()), "fmi3GetOutputDerivatives gave {v:?}");
                    }
                }
                15 => self.fmu_state(k, inp),
                16 => {
                    self.checked(k, "fmi3Terminate", |c| fmi3Terminate(c));
                }
                17 => {
                    if self.checked(k, "fmi3Reset", |c| fmi3Reset(c)) == OK {
                        self.slots[k].t = 0.0;
                    }
                }
                18 => {
                    let n = inp.n();
                    let names: Vec<CString> = (0..n)
                        .map(|_| CString::new(CATEGORIES[inp.u8() as usize % CATEGORIES.len()]).unwrap())
                        .collect();
                    let ptrs: Vec<*const c_char> = names.iter().map(|s| s.as_ptr()).collect();
                    let on = inp.u8() & 1;
                    self.checked(k, "fmi3SetDebugLogging", |c| {
                        fmi3SetDebugLogging(c, on, n, ptrs.as_ptr())
                    });
                }
                19 => {
                    let t = inp.f64();
                    assert_eq!(self.checked(k, "fmi3SetTime", |c| fmi3SetTime(c, t)), ERROR);
                }
                20 => {
                    assert_eq!(
                        self.checked(k, "fmi3EnterConfigurationMode", |c| fmi3EnterConfigurationMode(c)),
                        ERROR
                    );
                }
                21 => {
                    let mut d = [0.0];
                    let rc = self.checked(k, "fmi3GetDirectionalDerivative", |c| {
                        fmi3GetDirectionalDerivative(c, &0, 1, &0, 1, &1.0, 1, d.as_mut_ptr(), 1)
                    });
                    assert_eq!(rc, ERROR);
                    let mut n = 0;
                    assert_eq!(
                        self.checked(k, "fmi3GetNumberOfVariableDependencies", |c| {
                            fmi3GetNumberOfVariableDependencies(c, 0, &mut n)
                        }),
                        ERROR
                    );
                    assert_eq!(
                        self.checked(k, "fmi3ActivateModelPartition", |c| fmi3ActivateModelPartition(
                            c, 0, 0.0
                        )),
                        ERROR
                    );
                }
                _ => {
                    // A NULL instance: fmi3Error, and no logger to tell.
                    self.calls += 1;
                    let mut v = 0.0;
                    assert_eq!(fmi3GetFloat64(null_mut(), &0, 1, &mut v, 1), ERROR);
                    assert_eq!(
                        fmi3DoStep(null_mut(), 0.0, 0.1, 0, null_mut(), null_mut(), null_mut(), null_mut()),
                        ERROR
                    );
                }
            }
        }
    }

    /// fmi3DoStep from the shadow time (or a wrong one), by a step from the interesting values.
    fn step(&mut self, k: usize, inp: &mut Input, wild: bool) {
        let t = if wild { inp.f64() } else { self.slots[k].t };
        let h = match inp.u8() % 4 {
            0 => 1e-3,
            1 => 0.1,
            2 => 0.05,
            _ => inp.f64(),
        };
        let null_out = inp.u8() == 0;
        let (mut event, mut term, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        // SAFETY: valid out pointers, or NULL on purpose.
        let rc = self.checked(k, "fmi3DoStep", |c| unsafe {
            fmi3DoStep(
                c,
                t,
                h,
                0,
                if null_out { null_mut() } else { &mut event },
                &mut term,
                &mut early,
                &mut last,
            )
        });
        if rc == OK {
            let s = &mut self.slots[k];
            assert_eq!(term, 0);
            assert!(
                early == 0 || (s.early_return && last < t + h),
                "early return at {last} from {t} by {h}"
            );
            assert!(
                event == 0 || (s.event_mode && early == 1),
                "eventHandlingNeeded {event} with early return {early}"
            );
            let tol = 1e-9 * (t + h).abs().max(1.0);
            assert!(
                last >= t - tol && last <= t + h + tol,
                "lastSuccessfulTime {last} outside [{t}, {}]",
                t + h
            );
            s.t = last;
            if event == 1 {
                // The master enters event mode where the FMU says so, and leaves it.
                let rc = self.checked(k, "fmi3EnterEventMode", |c| unsafe { fmi3EnterEventMode(c) });
                assert_eq!(rc, OK);
                let mut f = [7u8; 5];
                let mut next = f64::NAN;
                let rc = self.checked(k, "fmi3UpdateDiscreteStates", |c| unsafe {
                    let [a, b, d, e, g] = &mut f;
                    fmi3UpdateDiscreteStates(c, a, b, d, e, g, &mut next)
                });
                assert_eq!((rc, f), (OK, [0; 5]));
                assert_eq!(
                    self.checked(k, "fmi3EnterStepMode", |c| unsafe { fmi3EnterStepMode(c) }),
                    OK
                );
            }
        }
    }

    fn fmu_state(&mut self, k: usize, inp: &mut Input) {
        // SAFETY: handles are passed by value and looked up by the FMU; buffers hold their size.
        unsafe {
            match inp.u8() % 5 {
                0 => {
                    let mut s = null_mut();
                    if self.checked(k, "fmi3GetFMUState", |c| fmi3GetFMUState(c, &mut s)) == OK {
                        self.slots[k].states.push(s as usize);
                    }
                }
                1 => {
                    let h = self.handle(k, inp);
                    let known = self.slots[k].states.contains(&h);
                    let rc = self.checked(k, "fmi3SetFMUState", |c| fmi3SetFMUState(c, h as *mut c_void));
                    if rc == OK {
                        // The restored state's lifecycle and time are those it was taken in.
                        assert!(known);
                        self.slots[k].life = None;
                        let mut t = 0.0;
                        if self.checked(k, "fmi3GetFloat64", |c| fmi3GetFloat64(c, &TIME_VR, 1, &mut t, 1)) == OK {
                            self.slots[k].t = t;
                        }
                    }
                }
                2 => {
                    let h = self.handle(k, inp);
                    let mut p = h as *mut c_void;
                    if self.checked(k, "fmi3FreeFMUState", |c| fmi3FreeFMUState(c, &mut p)) == OK {
                        assert!(p.is_null());
                        self.slots[k].states.retain(|&x| x != h);
                    }
                }
                3 => {
                    let h = self.handle(k, inp);
                    let mut n = 0usize;
                    if self.checked(k, "fmi3SerializedFMUStateSize", |c| {
                        fmi3SerializedFMUStateSize(c, h as *mut c_void, &mut n)
                    }) == OK
                    {
                        let mut b = vec![0u8; n];
                        if self.checked(k, "fmi3SerializeFMUState", |c| {
                            fmi3SerializeFMUState(c, h as *mut c_void, b.as_mut_ptr(), n)
                        }) == OK
                        {
                            assert_eq!(&b[..8], b"FMI3STAT");
                            self.blobs.push(b);
                        }
                    }
                }
                _ => {
                    let mut b = match self.blobs.len() {
                        0 => (0..inp.n() * 16).map(|_| inp.u8()).collect(),
                        n => self.blobs[inp.u8() as usize % n].clone(),
                    };
                    // Mutate a byte or cut the tail now and then.
                    if !b.is_empty() && inp.u8() < 64 {
                        let i = inp.u32() as usize % b.len();
                        b[i] ^= inp.u8() | 1;
                    }
                    if inp.u8() < 16 {
                        b.truncate(inp.u32() as usize % (b.len() + 1));
                    }
                    let mut s = null_mut();
                    if self.checked(k, "fmi3DeserializeFMUState", |c| {
                        fmi3DeserializeFMUState(c, b.as_ptr(), b.len(), &mut s)
                    }) == OK
                    {
                        self.slots[k].states.push(s as usize);
                    }
                }
            }
        }
    }

    /// One of the instance's states, or a stale or made-up handle.
    fn handle(&self, k: usize, inp: &mut Input) -> usize {
        let states = &self.slots[k].states;
        match inp.u8() {
            b if b < 200 && !states.is_empty() => states[b as usize % states.len()],
            200..=220 => 0,
            _ => inp.u32() as usize | 1,
        }
    }
}
