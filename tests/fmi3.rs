//! The ASST through its FMI 3.0 C symbols, called in-process beside the FMI 2.0 ones of the same
//! binary: without early return it is the FMI 2.0 FMU with the same inputs, bit for bit; with
//! early return each fmi3DoStep ends at an event of the exact solution (the model library driven
//! directly); in event mode the master sees the switch; FMU states of their own layout; and every
//! bad call refused with fmi3Error and one log line naming the function, the variable, the value.

use asst::fmi2_exports::*;
use asst::fmi3_exports::*;
use asst::{GUID, TOKEN, VARIABLES};
use asst_model::{HarmonicLoading, Loading, Params, Tool};
use fmi2::ffi::{fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2Status};
use fmi3::TIME_VR;
use fmi3::ffi::*;
use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

#[derive(Default)]
struct Log(Mutex<Vec<(fmi3Status, String, String)>>);

unsafe extern "C" fn log3(env: *mut c_void, status: fmi3Status, category: *const c_char, message: *const c_char) {
    unsafe {
        let log = &*(env as *const Log);
        log.0.lock().unwrap().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        ));
    }
}

fn vr(name: &str) -> u32 {
    VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name}"))
        .vr
}

const OK: fmi3Status = fmi3Status::fmi3OK;
const ERR: fmi3Status = fmi3Status::fmi3Error;

/// An FMI 3.0 instance with a recording logger.
struct Inst3 {
    c: fmi3Instance,
    log: Box<Log>,
}

/// What one fmi3DoStep handed back.
#[derive(Clone, Copy, Debug)]
struct Step {
    status: fmi3Status,
    event: bool,
    early: bool,
    last: f64,
}

impl Inst3 {
    fn try_new(token: &str, event_mode: bool, early_return: bool, logging: bool) -> (fmi3Instance, Box<Log>) {
        let log = Box::<Log>::default();
        let t = CString::new(token).unwrap();
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                c"asst3".as_ptr(),
                t.as_ptr(),
                null(),
                fmi3False,
                logging as fmi3Boolean,
                event_mode as fmi3Boolean,
                early_return as fmi3Boolean,
                null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(log3),
                None,
            )
        };
        (c, log)
    }

    fn new(event_mode: bool, early_return: bool) -> Self {
        let (c, log) = Self::try_new(TOKEN, event_mode, early_return, false);
        assert!(!c.is_null());
        Self { c, log }
    }

    fn lines(&self) -> Vec<(fmi3Status, String, String)> {
        std::mem::take(&mut *self.log.0.lock().unwrap())
    }

    fn set(&self, names: &[&str], values: &[f64]) -> fmi3Status {
        let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
        unsafe { fmi3SetFloat64(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![0.0; vrs.len()];
        let s = unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        assert_eq!(s, OK, "{:?}", self.lines());
        out
    }

    fn ints(&self, vrs: &[u32]) -> Vec<i32> {
        let mut out = vec![0; vrs.len()];
        let s = unsafe { fmi3GetInt32(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        assert_eq!(s, OK, "{:?}", self.lines());
        out
    }

    /// Initialization at t = 0 to the stop time with the top at omega_t_start = pi.
    fn start(&self, stop: f64) {
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, fmi3False, 0.0, 0.0, fmi3True, stop),
                OK
            );
        }
        assert_eq!(self.set(&["omega_t_start"], &[std::f64::consts::PI]), OK);
        assert_eq!(unsafe { fmi3ExitInitializationMode(self.c) }, OK);
    }

    fn step(&self, t: f64, h: f64) -> Step {
        let (mut event, mut term, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        let status = unsafe { fmi3DoStep(self.c, t, h, fmi3True, &mut event, &mut term, &mut early, &mut last) };
        assert!(status != OK || term == 0, "the FMU never terminates a simulation");
        Step {
            status,
            event: event != 0,
            early: early != 0,
            last,
        }
    }
}

impl Drop for Inst3 {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.c) };
    }
}

/// The FMI 2.0 instance of the same binary, driven the same way (values only).
struct Inst2 {
    c: fmi2Component,
    _cb: Box<fmi2CallbackFunctions>,
}

/// FMI 2.0's logger, which drops its lines: declared with the one variadic argument the FMU
/// passes ("%s" and the text), as tests/fmi_layer.rs does.
unsafe extern "C" fn log2(
    _: *mut c_void,
    _: *const c_char,
    _: fmi2Status,
    _: *const c_char,
    _: *const c_char,
    _: *const c_char,
) {
}
type Log2 = unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, *const c_char);
type Log2V = unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, ...);

impl Inst2 {
    fn new(stop: f64) -> Self {
        let cb = Box::new(fmi2CallbackFunctions {
            // SAFETY: the FMU calls the logger with exactly one variadic argument.
            logger: Some(unsafe { std::mem::transmute::<Log2, Log2V>(log2 as Log2) }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: null_mut(),
        });
        let g = CString::new(GUID).unwrap();
        let c = unsafe { fmi2Instantiate(c"asst2".as_ptr(), fmi2CoSimulation, g.as_ptr(), null(), &*cb, 0, 0) };
        assert!(!c.is_null());
        let pi = std::f64::consts::PI;
        unsafe {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, stop), fmi2Status::fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::fmi2OK);
            assert_eq!(fmi2SetReal(c, &vr("omega_t_start"), 1, &pi), fmi2Status::fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::fmi2OK);
        }
        Self { c, _cb: cb }
    }

    fn set(&self, names: &[&str], values: &[f64]) {
        let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
        assert_eq!(
            unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) },
            fmi2Status::fmi2OK
        );
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![0.0; vrs.len()];
        assert_eq!(
            unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
            fmi2Status::fmi2OK
        );
        out
    }

    fn ints(&self, vrs: &[u32]) -> Vec<i32> {
        let mut out = vec![0; vrs.len()];
        assert_eq!(
            unsafe { fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
            fmi2Status::fmi2OK
        );
        out
    }
}

impl Drop for Inst2 {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

const INPUTS: [&str; 4] = ["Phi_t", "U_t", "W_b", "T_b"];

/// The values of a loading's inputs at t.
fn sample(loading: &HarmonicLoading, t: f64) -> [f64; 4] {
    let u = loading.inputs_at(t);
    [
        u.Phi_t.eval(0.0)[0],
        u.U_t.eval(0.0)[0],
        u.W_b.eval(0.0)[0],
        u.T_b.eval(0.0)[0],
    ]
}

fn outputs(ty: fmi2::variables::VarType) -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == fmi2::variables::Causality::Output && v.ty == ty)
        .map(|v| v.vr)
        .collect()
}

#[test]
fn without_early_return_figure7_is_the_fmi2_fmu_bit_for_bit() {
    let (reals, ints) = (
        outputs(fmi2::variables::VarType::Real),
        outputs(fmi2::variables::VarType::Integer),
    );
    let loading = HarmonicLoading::paper();
    let (h, n) = (1e-3, 5000);
    let a = Inst2::new(5.0);
    let b = Inst3::new(false, false);
    b.start(5.0);
    let mut steps_with_events = 0;
    for k in 0..n {
        let t = k as f64 * h;
        let u = sample(&loading, t);
        a.set(&INPUTS, &u);
        assert_eq!(b.set(&INPUTS, &u), OK);
        assert_eq!(unsafe { fmi2DoStep(a.c, t, h, 1) }, fmi2Status::fmi2OK);
        let s = b.step(t, h);
        assert_eq!((s.status, s.early, s.event), (OK, false, false));
        assert_eq!(s.last, (k + 1) as f64 * h);
        let (ra, rb) = (a.reals(&reals), b.reals(&reals));
        for (i, (x, y)) in ra.iter().zip(&rb).enumerate() {
            assert!(
                x.to_bits() == y.to_bits(),
                "t = {t}: vr {} is {x} through FMI 2.0, {y} through FMI 3.0",
                reals[i]
            );
        }
        let before = b.ints(&ints);
        assert_eq!(a.ints(&ints), before, "t = {t}");
        steps_with_events += (before[1] + before[2] + before[3]) as usize;
        let orders = vec![1; reals.len()];
        let mut da = vec![0.0; reals.len()];
        let mut db = vec![0.0; reals.len()];
        unsafe {
            assert_eq!(
                fmi2GetRealOutputDerivatives(a.c, reals.as_ptr(), reals.len(), orders.as_ptr(), da.as_mut_ptr()),
                fmi2Status::fmi2OK
            );
            assert_eq!(
                fmi3GetOutputDerivatives(
                    b.c,
                    reals.as_ptr(),
                    reals.len(),
                    orders.as_ptr(),
                    db.as_mut_ptr(),
                    db.len()
                ),
                OK
            );
        }
        assert!(
            da.iter().zip(&db).all(|(x, y)| x.to_bits() == y.to_bits()),
            "t = {t}: output derivatives"
        );
    }
    let time = b.reals(&[TIME_VR])[0];
    assert_eq!(time, 5.0);
    // Figure 7 switches many times in 5 s: activations, turns and returns.
    let counts = b.ints(&ints[1..4]);
    assert!(counts.iter().all(|&c| c >= 5), "{counts:?}");
    assert!(steps_with_events > 0);
}

/// The exact solution of `loading` over 5 s with Table 2, as `asst run` computes it
/// (asst_model::drive at 1 ms): its events' times.
fn exact_events(loading: &HarmonicLoading) -> Vec<(f64, asst_model::ToolState)> {
    let mut tool = Tool::new(Params::table2(), 0.0, loading.inputs_at(0.0)).unwrap();
    let mut events: Vec<_> = tool.drain_events().map(|e| (e.t, e.to)).collect();
    asst_model::drive(&mut tool, loading, 1e-3, 5000, |tool| {
        events.extend(tool.drain_events().map(|e| (e.t, e.to)))
    })
    .unwrap();
    events
}

/// The loading of Section 4 with its mean loads held (the harmonics off): what an FMU whose loads
/// are held over a step and whose top moves at constant speed sees exactly, at any step.
fn held_loads() -> HarmonicLoading {
    HarmonicLoading {
        W_1: 0.0,
        T_1: 0.0,
        ..HarmonicLoading::paper()
    }
}

/// A master at h = 0.1 s on the grid k h that allows early return: it sets the inputs at each
/// communication point, steps towards the next grid point and continues from lastSuccessfulTime.
/// With `event_mode`, it enters event mode after each step that needs it. Returns, for each early
/// return, its time, the state and the counts before the step and after.
fn early_return_run(loading: &HarmonicLoading, event_mode: bool) -> Vec<(f64, [i32; 4], [i32; 4])> {
    let i = Inst3::new(event_mode, true);
    i.start(5.0);
    if event_mode {
        let mut flags = [7u8; 5];
        let mut next = f64::NAN;
        let [a, b, c, d, e] = &mut flags;
        assert_eq!(unsafe { fmi3UpdateDiscreteStates(i.c, a, b, c, d, e, &mut next) }, OK);
        assert_eq!(flags, [0; 5]);
        assert_eq!(unsafe { fmi3EnterStepMode(i.c) }, OK);
    }
    let counts = [vr("state"), vr("n_activations"), vr("n_turns"), vr("n_returns")];
    let read = |i: &Inst3| -> [i32; 4] { i.ints(&counts).try_into().unwrap() };
    let h = 0.1;
    let (mut t, mut k) = (0.0, 0u32);
    let mut returns = Vec::new();
    while k < 50 {
        let next = (k + 1) as f64 * h;
        assert_eq!(i.set(&INPUTS, &sample(loading, t)), OK);
        let before = read(&i);
        let s = i.step(t, next - t);
        assert_eq!(s.status, OK, "{:?}", i.lines());
        assert_eq!(s.event, s.early && event_mode, "eventHandlingNeeded at t = {}", s.last);
        if s.early {
            assert!(t < s.last && s.last < next, "{t} < {} < {next}", s.last);
            if event_mode {
                assert_eq!(unsafe { fmi3EnterEventMode(i.c) }, OK);
            }
            returns.push((s.last, before, read(&i)));
            if event_mode {
                let mut flags = [7u8; 5];
                let mut next_time = f64::NAN;
                let [a, b, c, d, e] = &mut flags;
                assert_eq!(
                    unsafe { fmi3UpdateDiscreteStates(i.c, a, b, c, d, e, &mut next_time) },
                    OK
                );
                assert_eq!(flags, [0; 5], "no discrete state left to update, no time event");
                assert_eq!(unsafe { fmi3EnterStepMode(i.c) }, OK);
            }
            t = s.last;
        } else {
            // The step's end, the master's grid point up to the rounding of the layer's time
            // (anchor + n h, which FMI 3.0 allows to differ from currentCommunicationPoint +
            // communicationStepSize, section 4.2.1).
            assert!(
                (s.last - next).abs() <= 4.0 * f64::EPSILON * next,
                "{} against {next}",
                s.last
            );
            t = next;
            k += 1;
        }
    }
    assert_eq!(i.reals(&[TIME_VR])[0], 5.0);
    returns
}

#[test]
fn with_early_return_each_step_ends_at_an_event_of_the_exact_solution() {
    let loading = held_loads();
    let exact = exact_events(&loading);
    let mut instants: Vec<f64> = exact.iter().map(|e| e.0).filter(|&t| t > 0.0 && t < 5.0).collect();
    instants.dedup();
    assert!(
        instants.len() >= 8,
        "the held loads activate the tool and it oscillates: {exact:?}"
    );
    for event_mode in [false, true] {
        let returns = early_return_run(&loading, event_mode);
        let times: Vec<f64> = returns.iter().map(|r| r.0).collect();
        assert_eq!(
            times.len(),
            instants.len(),
            "one early return per event instant: {times:?} against {instants:?}"
        );
        for (got, want) in times.iter().zip(&instants) {
            assert!(
                (got - want).abs() <= 1e-12,
                "early return at {got}, the exact event at {want}"
            );
        }
        // The master sees the switch at the return: the state after is the exact event's, and an
        // activation, turn or return count moved.
        for (t, before, after) in &returns {
            let to = exact.iter().rev().find(|e| (e.0 - t).abs() <= 1e-12).unwrap().1;
            assert_eq!(after[0], to.code(), "state at {t}");
            assert_ne!(before[1..], after[1..], "counts at {t}");
        }
    }
}

#[test]
fn with_early_return_on_figure7_the_returns_are_the_tools_own_events() {
    let loading = HarmonicLoading::paper();
    let i = Inst3::new(false, true);
    unsafe {
        let cats = [c"logEvents".as_ptr()];
        assert_eq!(fmi3SetDebugLogging(i.c, fmi3True, 1, cats.as_ptr()), OK);
    }
    i.start(5.0);
    let (h, mut t, mut k) = (0.1, 0.0, 0u32);
    let mut returns = Vec::new();
    // (the FMU's time at the step's start, an event's time)
    let mut events = Vec::new();
    while k < 50 {
        let next = (k + 1) as f64 * h;
        assert_eq!(i.set(&INPUTS, &sample(&loading, t)), OK);
        let start = i.reals(&[TIME_VR])[0];
        let s = i.step(t, next - t);
        assert_eq!(s.status, OK);
        for (status, category, text) in i.lines() {
            assert_eq!((status, category.as_str()), (OK, "logEvents"));
            let at: f64 = text
                .strip_prefix("t = ")
                .unwrap()
                .split(' ')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            events.push((start, at));
        }
        if s.early {
            returns.push(s.last);
            t = s.last;
        } else {
            t = next;
            k += 1;
        }
    }
    // Every step that carried out an event after its start ended at the first of them; the others
    // are activations at a step's start, where the new sample of the loads puts T_e above T_a
    // (the master read the switch there already: it is level-triggered).
    let mut firsts: Vec<f64> = Vec::new();
    for &(start, at) in &events {
        if at > start && firsts.last().is_none_or(|&l| l <= start) {
            firsts.push(at);
        }
    }
    assert_eq!(returns, firsts);
    let at_starts = events.iter().filter(|(start, at)| at == start).count();
    assert_eq!(events.len(), returns.len() + at_starts, "{events:?}");
    assert!(returns.len() >= 10, "Figure 7's turns and returns in 5 s: {returns:?}");
}

#[test]
fn fmu_states_have_their_own_layout_and_continue_identically() {
    let loading = HarmonicLoading::paper();
    let i = Inst3::new(true, true);
    i.start(5.0);
    assert_eq!(unsafe { fmi3EnterStepMode(i.c) }, OK);
    let reals = outputs(fmi2::variables::VarType::Real);
    let mut t = 0.0;
    let run = |from: f64, n: usize| -> (f64, Vec<f64>) {
        let mut t = from;
        for _ in 0..n {
            assert_eq!(i.set(&INPUTS, &sample(&loading, t)), OK);
            let s = i.step(t, 0.05);
            if s.event {
                unsafe {
                    assert_eq!(fmi3EnterEventMode(i.c), OK);
                    assert_eq!(fmi3EnterStepMode(i.c), OK);
                }
            }
            t = s.last;
        }
        (t, i.reals(&reals))
    };
    (t, _) = run(t, 20);
    let mut state: fmi3FMUState = null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(i.c, &mut state) }, OK);
    let mut size = 0;
    assert_eq!(unsafe { fmi3SerializedFMUStateSize(i.c, state, &mut size) }, OK);
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { fmi3SerializeFMUState(i.c, state, bytes.as_mut_ptr(), size) },
        OK
    );
    assert_eq!(&bytes[..8], b"FMI3STAT");
    let first = run(t, 30);
    assert_eq!(unsafe { fmi3SetFMUState(i.c, state) }, OK);
    assert_eq!(run(t, 30), first, "from the restored state");
    let mut again: fmi3FMUState = null_mut();
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(i.c, bytes.as_ptr(), size, &mut again) },
        OK
    );
    assert_eq!(unsafe { fmi3SetFMUState(i.c, again) }, OK);
    assert_eq!(run(t, 30), first, "from the deserialized state");
    unsafe {
        assert_eq!(fmi3FreeFMUState(i.c, &mut state), OK);
        assert_eq!(fmi3FreeFMUState(i.c, &mut again), OK);
        assert!(state.is_null() && again.is_null());
    }
    // The FMI 2.0 instance of the same binary refuses the FMI 3.0 bytes, and the other way round.
    let two = Inst2::new(5.0);
    let mut s2: fmi2::ffi::fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(two.c, bytes.as_ptr() as *const c_char, size, &mut s2),
            fmi2Status::fmi2Error
        );
        let fresh = Inst2::new(5.0);
        assert_eq!(fmi2GetFMUstate(fresh.c, &mut s2), fmi2Status::fmi2OK);
        let mut n2 = 0;
        assert_eq!(fmi2SerializedFMUstateSize(fresh.c, s2, &mut n2), fmi2Status::fmi2OK);
        let mut b2 = vec![0u8; n2];
        assert_eq!(
            fmi2SerializeFMUstate(fresh.c, s2, b2.as_mut_ptr() as *mut c_char, n2),
            fmi2Status::fmi2OK
        );
        let j = Inst3::new(false, false);
        let mut s3: fmi3FMUState = null_mut();
        assert_eq!(fmi3DeserializeFMUState(j.c, b2.as_ptr(), n2, &mut s3), ERR);
        let lines = j.lines();
        assert_eq!(lines.len(), 1);
        assert!(
            lines[0]
                .2
                .starts_with("fmi3DeserializeFMUState: not an FMU state of this layer"),
            "{lines:?}"
        );
    }
    // A state in event mode is refused by an instance made without event mode.
    let e = Inst3::new(true, false);
    e.start(5.0);
    let mut in_event: fmi3FMUState = null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(e.c, &mut in_event) }, OK);
    let mut n = 0;
    assert_eq!(unsafe { fmi3SerializedFMUStateSize(e.c, in_event, &mut n) }, OK);
    let mut b = vec![0u8; n];
    assert_eq!(unsafe { fmi3SerializeFMUState(e.c, in_event, b.as_mut_ptr(), n) }, OK);
    let f = Inst3::new(false, false);
    let mut into: fmi3FMUState = null_mut();
    assert_eq!(unsafe { fmi3DeserializeFMUState(f.c, b.as_ptr(), n, &mut into) }, OK);
    assert_eq!(unsafe { fmi3SetFMUState(f.c, into) }, ERR);
    assert!(f.lines()[0].2.contains("EventMode"));
}

/// Runs `call` on a fresh instance (after `setup`) and checks the refusal: fmi3Error, one
/// log line at fmi3Error in logStatusError, naming the function first and holding `says`.
fn refused(setup: impl Fn(&Inst3), call: impl Fn(&Inst3) -> fmi3Status, function: &str, says: &[&str]) {
    let i = Inst3::new(false, false);
    setup(&i);
    i.lines();
    assert_eq!(call(&i), ERR, "{function}");
    let lines = i.lines();
    assert_eq!(lines.len(), 1, "{function}: {lines:?}");
    let (status, category, text) = &lines[0];
    assert_eq!((*status, category.as_str()), (ERR, "logStatusError"), "{text}");
    assert!(text.starts_with(&format!("{function}: ")), "{text}");
    for s in says {
        assert!(text.contains(s), "{text} does not say {s:?}");
    }
}

#[test]
fn every_bad_call_is_refused_in_one_line_and_leaves_the_instance_terminated() {
    let none = |_: &Inst3| {};
    let stepping = |i: &Inst3| i.start(5.0);
    let t_b = vr("T_b");
    refused(
        none,
        |i| i.step(0.0, 0.1).status,
        "fmi3DoStep",
        &["illegal call in state Instantiated"],
    );
    // Error lines reach the logger with every category switched off (section 2.3.1).
    let silenced = |i: &Inst3| assert_eq!(unsafe { fmi3SetDebugLogging(i.c, fmi3False, 0, null()) }, OK);
    refused(silenced, |i| i.step(0.0, 0.1).status, "fmi3DoStep", &["Instantiated"]);
    let no_errors = |i: &Inst3| unsafe {
        let cats = [c"logStatusError".as_ptr(), c"logStatusFatal".as_ptr()];
        assert_eq!(fmi3SetDebugLogging(i.c, fmi3False, 2, cats.as_ptr()), OK);
    };
    refused(
        no_errors,
        |i| i.set(&["T_b"], &[f64::NAN]),
        "fmi3SetFloat64",
        &["T_b = NaN"],
    );
    refused(
        stepping,
        |i| i.step(0.5, 0.1).status,
        "fmi3DoStep",
        &["currentCommunicationPoint = 0.5"],
    );
    refused(
        stepping,
        |i| i.step(0.0, f64::NAN).status,
        "fmi3DoStep",
        &["communicationStepSize = NaN"],
    );
    refused(
        stepping,
        |i| i.step(0.0, 6.0).status,
        "fmi3DoStep",
        &["past the stop time"],
    );
    refused(
        stepping,
        |i| unsafe { fmi3DoStep(i.c, 0.0, 0.1, 1, null_mut(), null_mut(), null_mut(), null_mut()) },
        "fmi3DoStep",
        &["NULL"],
    );
    refused(
        stepping,
        |i| i.set(&["T_b"], &[f64::NAN]),
        "fmi3SetFloat64",
        &["T_b = NaN"],
    );
    refused(
        stepping,
        |i| i.set(&["M_b"], &[2e4]),
        "fmi3SetFloat64",
        &["M_b", "cannot be set in state StepMode"],
    );
    refused(
        none,
        |i| unsafe { fmi3SetFloat64(i.c, &TIME_VR, 1, &1.0, 1) },
        "fmi3SetFloat64",
        &["time = 1.0", "999999"],
    );
    refused(
        none,
        |i| {
            let mut v = [0.0; 2];
            unsafe { fmi3GetFloat64(i.c, &t_b, 1, v.as_mut_ptr(), 2) }
        },
        "fmi3GetFloat64",
        &["nValues = 2"],
    );
    refused(
        none,
        |i| {
            let mut v = 0.0;
            unsafe { fmi3GetFloat64(i.c, &12345, 1, &mut v, 1) }
        },
        "fmi3GetFloat64",
        &["unknown value reference 12345"],
    );
    refused(
        none,
        |i| {
            let mut v = 0;
            unsafe { fmi3GetInt32(i.c, &t_b, 1, &mut v, 1) }
        },
        "fmi3GetInt32",
        &["value reference 3 is T_b of type Float64, not Int32"],
    );
    refused(
        none,
        |i| {
            let mut v = 0u8;
            unsafe { fmi3GetBoolean(i.c, &t_b, 1, &mut v, 1) }
        },
        "fmi3GetBoolean",
        &["T_b of type Float64"],
    );
    refused(
        none,
        |i| unsafe { fmi3SetFloat64(i.c, null(), 1, null(), 1) },
        "fmi3SetFloat64",
        &["NULL"],
    );
    refused(
        stepping,
        |i| {
            let (o, mut v) = (2, 0.0);
            unsafe { fmi3GetOutputDerivatives(i.c, &vr("T_top"), 1, &o, &mut v, 1) }
        },
        "fmi3GetOutputDerivatives",
        &["T_top, order 2"],
    );
    refused(
        none,
        |i| unsafe { fmi3EnterEventMode(i.c) },
        "fmi3EnterEventMode",
        &["Instantiated"],
    );
    refused(
        stepping,
        |i| unsafe { fmi3EnterEventMode(i.c) },
        "fmi3EnterEventMode",
        &["eventModeUsed = false"],
    );
    refused(
        stepping,
        |i| unsafe { fmi3EnterStepMode(i.c) },
        "fmi3EnterStepMode",
        &["StepMode"],
    );
    refused(
        none,
        |i| unsafe { fmi3SetTime(i.c, 1.0) },
        "fmi3SetTime",
        &["Model Exchange only"],
    );
    refused(
        none,
        |i| unsafe { fmi3EnterConfigurationMode(i.c) },
        "fmi3EnterConfigurationMode",
        &["structural"],
    );
    refused(
        stepping,
        |i| unsafe { fmi3GetDirectionalDerivative(i.c, null(), 0, null(), 0, null(), 0, null_mut(), 0) },
        "fmi3GetDirectionalDerivative",
        &["providesDirectionalDerivatives = false"],
    );
    refused(
        none,
        |i| unsafe { fmi3SetFMUState(i.c, 0x1234 as fmi3FMUState) },
        "fmi3SetFMUState",
        &["0x1234"],
    );
    refused(
        none,
        |i| {
            let junk = [0u8; 64];
            let mut s: fmi3FMUState = null_mut();
            unsafe { fmi3DeserializeFMUState(i.c, junk.as_ptr(), junk.len(), &mut s) }
        },
        "fmi3DeserializeFMUState",
        &["wrong magic"],
    );
    refused(
        none,
        |i| unsafe {
            let cats = [c"logNothing".as_ptr()];
            fmi3SetDebugLogging(i.c, fmi3True, 1, cats.as_ptr())
        },
        "fmi3SetDebugLogging",
        &["logNothing"],
    );
    // After an error the instance is terminated (section 2.3.1): reads and fmi3Reset remain.
    let i = Inst3::new(false, false);
    i.start(5.0);
    assert_eq!(i.set(&["T_b"], &[f64::INFINITY]), ERR);
    assert_eq!(i.step(0.0, 0.1).status, ERR);
    assert!(
        i.lines()
            .iter()
            .any(|l| l.2.contains("illegal call in state Terminated"))
    );
    assert_eq!(i.reals(&[vr("T_b"), TIME_VR]), vec![8e3, 0.0]);
    assert_eq!(unsafe { fmi3Reset(i.c) }, OK);
    i.start(5.0);
    assert_eq!(i.step(0.0, 0.1).status, OK);
}

#[test]
fn bad_instantiations_are_null_with_one_line_and_a_null_instance_is_an_error() {
    for (token, event, early) in [("{not-the-token}", false, false), ("", true, true)] {
        let (c, log) = Inst3::try_new(token, event, early, false);
        assert!(c.is_null());
        let lines = log.0.lock().unwrap();
        assert_eq!(lines.len(), 1);
        assert!(
            lines[0]
                .2
                .starts_with("fmi3InstantiateCoSimulation: instantiationToken"),
            "{lines:?}"
        );
    }
    let log = Box::<Log>::default();
    let env = &*log as *const Log as *mut c_void;
    let t = CString::new(TOKEN).unwrap();
    unsafe {
        let required = [3u32];
        let blank = fmi3InstantiateCoSimulation(
            c"  ".as_ptr(),
            t.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            null(),
            0,
            env,
            Some(log3),
            None,
        );
        let inter = fmi3InstantiateCoSimulation(
            c"i".as_ptr(),
            t.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            required.as_ptr(),
            1,
            env,
            Some(log3),
            None,
        );
        let null_name =
            fmi3InstantiateCoSimulation(null(), t.as_ptr(), null(), 0, 0, 0, 0, null(), 0, env, Some(log3), None);
        let me = fmi3InstantiateModelExchange(c"me".as_ptr(), t.as_ptr(), null(), 0, 0, env, Some(log3));
        let se = fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            t.as_ptr(),
            null(),
            0,
            0,
            env,
            Some(log3),
            None,
            None,
            None,
        );
        assert!([blank, inter, null_name, me, se].iter().all(|c| c.is_null()));
        // No logger at all (FMI 3.0 allows it): still an instance, and still a refusal.
        let quiet = fmi3InstantiateCoSimulation(
            c"q".as_ptr(),
            t.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            null(),
            0,
            null_mut(),
            None,
            None,
        );
        assert!(!quiet.is_null());
        assert_eq!(
            fmi3DoStep(quiet, 0.0, 1.0, 0, null_mut(), null_mut(), null_mut(), null_mut()),
            ERR
        );
        fmi3FreeInstance(quiet);
    }
    let lines = log.0.lock().unwrap();
    let says = [
        "blank",
        "requiredIntermediateVariables",
        "NULL",
        "only Co-Simulation",
        "only Co-Simulation",
    ];
    assert_eq!(lines.len(), says.len(), "{lines:?}");
    for (line, s) in lines.iter().zip(says) {
        assert!(line.2.contains(s), "{line:?}");
    }
    // Every function on a NULL instance: fmi3Error, nothing else.
    unsafe {
        let c = null_mut();
        let mut v = 0.0;
        let mut b = 0u8;
        let mut n = 0usize;
        let mut s: fmi3FMUState = null_mut();
        for status in [
            fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
            fmi3ExitInitializationMode(c),
            fmi3EnterEventMode(c),
            fmi3Terminate(c),
            fmi3Reset(c),
            fmi3GetFloat64(c, &0, 1, &mut v, 1),
            fmi3SetFloat64(c, &0, 1, &v, 1),
            fmi3GetBoolean(c, &0, 1, &mut b, 1),
            fmi3DoStep(c, 0.0, 0.1, 0, &mut b, &mut b, &mut b, &mut v),
            fmi3GetFMUState(c, &mut s),
            fmi3SerializedFMUStateSize(c, s, &mut n),
            fmi3UpdateDiscreteStates(c, &mut b, &mut b, &mut b, &mut b, &mut b, &mut v),
            fmi3EnterStepMode(c),
            fmi3GetNumberOfContinuousStates(c, &mut n),
            fmi3ActivateModelPartition(c, 0, 0.0),
            fmi3SetDebugLogging(c, 1, 0, null()),
        ] {
            assert_eq!(status, ERR);
        }
        fmi3FreeInstance(c);
        assert_eq!(CStr::from_ptr(fmi3GetVersion()).to_str(), Ok("3.0"));
    }
}

#[path = "../fuzz/src/interp3.rs"]
mod interp3;

/// The FMI 3.0 fuzz interpreter (fuzz/src/interp3.rs, the target api_sequence3) on stable Rust:
/// its committed seeds and 300 pseudo-random inputs from a fixed seed, every oracle holding.
#[test]
fn the_fmi3_fuzz_seeds_and_random_sequences_keep_every_oracle() {
    let n_vr = VARIABLES.iter().map(|v| v.vr).max().unwrap() + 1;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/api_sequence3");
    let mut seeds: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    seeds.sort();
    assert!(!seeds.is_empty());
    let mut calls = 0;
    for p in &seeds {
        let mut it = interp3::Interp::new(TOKEN, n_vr);
        it.run(&std::fs::read(p).unwrap());
        calls += it.calls;
    }
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    for _ in 0..300 {
        let bytes: Vec<u8> = (0..512)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 24) as u8
            })
            .collect();
        let mut it = interp3::Interp::new(TOKEN, n_vr);
        it.run(&bytes);
        calls += it.calls;
    }
    assert!(calls > 10_000, "{calls}");
}

/// The FMI 3.0 deserializer target (fuzz/src/state3.rs, deserialize_state3) on stable Rust: its
/// committed seeds (FMU states the FMU serialized, which it must accept) and 300 mutations of
/// them with the framing written over (so that the body's parser is reached), every oracle holding.
#[test]
fn the_fmi3_deserializer_seeds_and_their_mutations_keep_every_oracle() {
    let n_vr = VARIABLES.iter().map(|v| v.vr).max().unwrap() + 1;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/deserialize_state3");
    let mut seeds: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    seeds.sort();
    let seeds: Vec<Vec<u8>> = seeds.iter().map(|p| std::fs::read(p).unwrap()).collect();
    let serialized: Vec<&Vec<u8>> = seeds
        .iter()
        .filter(|b| b.len() > 9 && &b[1..9] == b"FMI3STAT")
        .collect();
    assert!(serialized.len() >= 3, "{} serialized states", serialized.len());
    for b in &seeds {
        let accepted = interp3::state3::deserialize_target(TOKEN, n_vr, b);
        assert_eq!(
            accepted,
            b.len() > 9 && &b[1..9] == b"FMI3STAT",
            "seed of {} bytes",
            b.len()
        );
    }
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..300 {
        let mut b = serialized[next() as usize % serialized.len()].clone();
        b[0] = 1 | (next() as u8 & 6);
        for _ in 0..1 + next() % 4 {
            // A byte of the body: past the flag byte and the 28 bytes of the header.
            let i = 29 + next() as usize % (b.len() - 29 - 8);
            b[i] ^= (next() as u8) | 1;
        }
        if interp3::state3::deserialize_target(TOKEN, n_vr, &b) {
            accepted += 1;
        } else {
            refused += 1;
        }
    }
    assert!(accepted > 0 && refused > 0, "{accepted} accepted, {refused} refused");
}

/// Writes fuzz/seeds/deserialize_state3/: FMU states this FMU serialized in step mode along
/// Figure 7 at 0.1 s, each behind the target's flag byte (bit 0 framing, bit 1 event mode, bit 2
/// early return), and a framed block of zeros. `cargo test -p asst --test fmi3 -- --ignored
/// write_deserialize_state3_seeds`.
#[test]
#[ignore = "writes the committed seeds"]
fn write_deserialize_state3_seeds() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/deserialize_state3");
    std::fs::create_dir_all(&dir).unwrap();
    let loading = HarmonicLoading::paper();
    for (name, flags, t_end) in [
        ("step-mode-0.3s", 0u8, 0.3),
        ("step-mode-2s", 0, 2.0),
        ("framed-step-mode-0.6s", 1, 0.6),
        ("event-mode-early-return-1s", 6, 1.0),
    ] {
        let (event_mode, early_return) = (flags & 2 != 0, flags & 4 != 0);
        let i = Inst3::new(event_mode, early_return);
        i.start(5.0);
        if event_mode {
            assert_eq!(unsafe { fmi3EnterStepMode(i.c) }, OK);
        }
        let mut t: f64 = 0.0;
        while t < t_end - 1e-9 {
            assert_eq!(i.set(&INPUTS, &sample(&loading, t)), OK);
            let s = i.step(t, 0.1);
            assert_eq!(s.status, OK);
            if s.event {
                unsafe {
                    assert_eq!(fmi3EnterEventMode(i.c), OK);
                    assert_eq!(fmi3EnterStepMode(i.c), OK);
                }
            }
            t = s.last;
        }
        let mut state: fmi3FMUState = null_mut();
        let mut size = 0;
        unsafe {
            assert_eq!(fmi3GetFMUState(i.c, &mut state), OK);
            assert_eq!(fmi3SerializedFMUStateSize(i.c, state, &mut size), OK);
        }
        let mut bytes = vec![flags; size + 1];
        assert_eq!(
            unsafe { fmi3SerializeFMUState(i.c, state, bytes[1..].as_mut_ptr(), size) },
            OK
        );
        std::fs::write(dir.join(name), &bytes).unwrap();
        unsafe { fmi3FreeFMUState(i.c, &mut state) };
    }
    let mut zeros = vec![0u8; 41];
    zeros[0] = 1;
    std::fs::write(dir.join("framed-zeros"), &zeros).unwrap();
}

/// An internal panic (the debug builds' test category of crates/fmi2/src/logging.rs) is
/// fmi3Fatal with one line at fmi3Fatal, never an unwind into the host; the instance is lost.
#[test]
fn a_panic_inside_is_fmi3_fatal_and_the_instance_refuses_everything_after() {
    let i = Inst3::new(false, false);
    let cats = [CString::new(fmi2::logging::TEST_PANIC_CATEGORY).unwrap()];
    let ptrs = [cats[0].as_ptr()];
    assert_eq!(
        unsafe { fmi3SetDebugLogging(i.c, fmi3True, 1, ptrs.as_ptr()) },
        fmi3Status::fmi3Fatal
    );
    let lines = i.lines();
    assert_eq!(lines.len(), 1);
    assert_eq!(
        (lines[0].0, lines[0].1.as_str()),
        (fmi3Status::fmi3Fatal, "logStatusFatal")
    );
    assert!(
        lines[0].2.starts_with("fmi3SetDebugLogging: internal error (panic"),
        "{lines:?}"
    );
    assert_eq!(unsafe { fmi3Reset(i.c) }, ERR);
    assert!(i.lines()[0].2.contains("fatal"));
}
