//! The FMI layer through its C symbols, called in-process: lifecycle rules of the FMI 2.0 state
//! table, bad arguments, logging, output derivatives and the FMU-state byte layout.

use asst::fmi2_exports::*;
use asst::{GUID, VARIABLES};
use fmi2::ffi::*;
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

#[derive(Default)]
struct Log(Mutex<Vec<(fmi2Status, String, String)>>);

/// Declared with the one variadic argument the FMU passes ("%s" and the text); on x86-64
/// System V the variadic call passes it in the same register as this non-variadic signature.
unsafe extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    unsafe {
        assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
        let log = &*(env as *const Log);
        log.0.lock().unwrap().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(text).to_string_lossy().into_owned(),
        ));
    }
}

type Logger6 =
    unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, *const c_char);
type LoggerV = unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, ...);

/// The callbacks of these tests: the recording logger, with `log` as componentEnvironment.
fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        // SAFETY: the FMU calls the logger with exactly one variadic argument (the message for
        // its "%s" format), which is what the six-argument signature reads.
        logger: Some(unsafe { std::mem::transmute::<Logger6, LoggerV>(logger as Logger6) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

struct Inst {
    c: fmi2Component,
    log: Box<Log>,
    _cb: Box<fmi2CallbackFunctions>,
}

impl Inst {
    fn new(guid: &str) -> Option<Self> {
        let log = Box::<Log>::default();
        let cb = Box::new(callbacks(&log));
        let g = CString::new(guid).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"i".as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                0,
            )
        };
        (!c.is_null()).then_some(Self { c, log, _cb: cb })
    }

    fn lines(&self) -> Vec<(fmi2Status, String, String)> {
        std::mem::take(&mut *self.log.0.lock().unwrap())
    }

    fn set(&self, name: &str, v: f64) -> fmi2Status {
        let vr = [vr(name)];
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), 1, &v) }
    }

    fn get(&self, name: &str) -> (fmi2Status, f64) {
        let vr = [vr(name)];
        let mut v = f64::NAN;
        let s = unsafe { fmi2GetReal(self.c, vr.as_ptr(), 1, &mut v) };
        (s, v)
    }

    fn init(&self) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 1, 1.0), fmi2Status::fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2Status::fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), fmi2Status::fmi2OK);
        }
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn vr(name: &str) -> u32 {
    VARIABLES.iter().find(|v| v.name == name).unwrap().vr
}

fn fresh() -> Inst {
    Inst::new(GUID).expect("instantiate")
}

#[test]
fn instantiate_checks_its_arguments() {
    assert!(Inst::new("{wrong}").is_none());
    let log = Log::default();
    let cb = callbacks(&log);
    let g = CString::new(GUID).unwrap();
    unsafe {
        assert!(
            fmi2Instantiate(
                std::ptr::null(),
                fmi2CoSimulation,
                g.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0
            )
            .is_null()
        );
        assert!(fmi2Instantiate(c"".as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        assert!(
            fmi2Instantiate(
                c"x".as_ptr(),
                fmi2ModelExchange,
                g.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0
            )
            .is_null()
        );
        assert!(fmi2Instantiate(c"x".as_ptr(), 7, g.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        assert!(
            fmi2Instantiate(
                c"x".as_ptr(),
                fmi2CoSimulation,
                std::ptr::null(),
                std::ptr::null(),
                &cb,
                0,
                0
            )
            .is_null()
        );
        assert!(
            fmi2Instantiate(
                c"x".as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null()
        );
    }
    let lines = log.0.lock().unwrap();
    assert_eq!(lines.len(), 5, "{lines:?}");
    assert!(
        lines.iter().all(|(s, c, m)| *s == fmi2Status::fmi2Error
            && c == "logStatusError"
            && m.starts_with("fmi2Instantiate: "))
    );
    assert_eq!(
        unsafe { fmi2DoStep(std::ptr::null_mut(), 0.0, 1e-3, 1) },
        fmi2Status::fmi2Error
    );
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetVersion()) }, c"2.0");
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) }, c"default");
}

#[test]
fn an_illegal_call_sequence_is_an_error_naming_the_function_and_moves_to_error() {
    let i = fresh();
    assert_eq!(unsafe { fmi2DoStep(i.c, 0.0, 1e-3, 1) }, fmi2Status::fmi2Error);
    let l = i.lines();
    assert_eq!(l.len(), 1);
    assert!(
        l[0].2.starts_with("fmi2DoStep: illegal call in state instantiated"),
        "{l:?}"
    );
    // In the error state only the getters (for debugging), the FMU state functions, reset and
    // free are legal.
    assert_eq!(unsafe { fmi2EnterInitializationMode(i.c) }, fmi2Status::fmi2Error);
    assert_eq!(unsafe { fmi2Reset(i.c) }, fmi2Status::fmi2OK);
    i.init();
    assert_eq!(unsafe { fmi2DoStep(i.c, 0.0, 1e-3, 1) }, fmi2Status::fmi2OK);
}

#[test]
fn parameters_are_fixed_after_initialization_and_checked_at_its_end() {
    let i = fresh();
    // Inputs are accepted in the instantiated state (a leniency: FMPy sets them there).
    assert_eq!(i.set("W_b", 1.0), fmi2Status::fmi2OK);
    assert_eq!(i.set("P", 2e5), fmi2Status::fmi2OK);
    assert_eq!(i.set("P", f64::NAN), fmi2Status::fmi2Error);
    assert!(i.lines().last().unwrap().2.contains("P = NaN"));
    unsafe { fmi2Reset(i.c) };
    assert_eq!(i.set("T_b", -1e300), fmi2Status::fmi2Error);
    assert!(i.lines().last().unwrap().2.contains("T_b = -1e300: absurd magnitude"));
    unsafe { fmi2Reset(i.c) };
    // theta below atan(mu): r_i < 0, reported at the end of initialization naming theta.
    unsafe { fmi2EnterInitializationMode(i.c) };
    assert_eq!(i.set("theta", 0.1), fmi2Status::fmi2OK);
    assert_eq!(unsafe { fmi2ExitInitializationMode(i.c) }, fmi2Status::fmi2Error);
    assert!(i.lines().last().unwrap().2.contains("theta = 0.1"));
    unsafe { fmi2Reset(i.c) };
    i.init();
    assert_eq!(i.set("M_b", 1e4), fmi2Status::fmi2Error);
    let l = i.lines();
    assert!(
        l.last()
            .unwrap()
            .2
            .contains("M_b (fixed parameter) cannot be set in state stepComplete"),
        "{l:?}"
    );
    unsafe { fmi2Reset(i.c) };
    i.init();
    assert_eq!(i.set("T_e", 1.0), fmi2Status::fmi2Error);
    unsafe { fmi2Reset(i.c) };
    i.init();
    assert_eq!(i.set("alpha", 1.0), fmi2Status::fmi2Error);
}

#[test]
fn wrong_types_unknown_references_and_null_arrays_are_errors() {
    let i = fresh();
    i.init();
    let vr_state = [vr("state")];
    let mut x = 0.0;
    assert_eq!(
        unsafe { fmi2GetReal(i.c, vr_state.as_ptr(), 1, &mut x) },
        fmi2Status::fmi2Error
    );
    assert!(i.lines()[0].2.contains("state of type Integer, not Real"));
    unsafe { fmi2Reset(i.c) };
    i.init();
    let bad = [9999u32];
    let mut n = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(i.c, bad.as_ptr(), 1, &mut n) },
        fmi2Status::fmi2Error
    );
    unsafe { fmi2Reset(i.c) };
    i.init();
    assert_eq!(
        unsafe { fmi2GetReal(i.c, std::ptr::null(), 1, &mut x) },
        fmi2Status::fmi2Error
    );
    unsafe { fmi2Reset(i.c) };
    i.init();
    // nvr = 0 with NULL arrays is fine.
    assert_eq!(
        unsafe { fmi2GetReal(i.c, std::ptr::null(), 0, std::ptr::null_mut()) },
        fmi2Status::fmi2OK
    );
    assert_eq!(
        unsafe { fmi2GetBoolean(i.c, std::ptr::null(), 0, std::ptr::null_mut()) },
        fmi2Status::fmi2OK
    );
}

#[test]
fn time_bookkeeping_tolerates_rounding_noise_and_refuses_steps_past_the_stop_time() {
    let i = fresh();
    i.init();
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(unsafe { fmi2DoStep(i.c, t, 1e-3, 1) }, fmi2Status::fmi2OK);
        t += 1e-3; // accumulates rounding noise; the FMU keeps 0 + n h
    }
    let mut now = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(i.c, fmi2LastSuccessfulTime, &mut now) },
        fmi2Status::fmi2OK
    );
    assert_eq!(now, 1.0, "ends exactly at the stop time");
    assert_eq!(unsafe { fmi2DoStep(i.c, 1.0, 1e-3, 1) }, fmi2Status::fmi2Error);
    assert!(i.lines().last().unwrap().2.contains("past the stop time"));
    let j = fresh();
    j.init();
    assert_eq!(unsafe { fmi2DoStep(j.c, 0.5, 1e-3, 1) }, fmi2Status::fmi2Error);
    assert!(j.lines().last().unwrap().2.contains("currentCommunicationPoint"));
    let k = fresh();
    k.init();
    assert_eq!(unsafe { fmi2DoStep(k.c, 0.0, f64::NAN, 1) }, fmi2Status::fmi2Error);
}

#[test]
fn setting_loads_updates_the_outputs_that_depend_on_them_directly() {
    let i = fresh();
    i.init();
    unsafe { fmi2DoStep(i.c, 0.0, 1e-3, 1) };
    let (_, te0) = i.get("T_e");
    let (_, phi0) = i.get("dPhi");
    let (_, r_i) = i.get("r_i");
    let (_, w) = i.get("W_b");
    assert_eq!(i.set("W_b", w + 1000.0), fmi2Status::fmi2OK);
    let (_, te1) = i.get("T_e");
    // Eq (11): dT_e = r_i dW_b.
    assert!(
        ((te1 - te0) - r_i * 1000.0).abs() < 1e-9 * te0.abs(),
        "{te0} {te1} {r_i}"
    );
    assert_eq!(i.get("dPhi").1, phi0, "dPhi has no direct feedthrough");
}

/// The order-1 derivatives of T_top and F_top against a central difference across the
/// communication point. Under held loads with D_b = 0 the activated tool is the undamped
/// oscillator of Eq (9) with constant forcing, so T_top and F_top are c + A cos(omega_n t + phi)
/// (Eqs 6, 7, 14) and f''' = -omega_n^2 f': the central difference over +-eps errs by
/// eps^2 omega_n^2 |f'| / 6, plus the rounding of the values, 4 ulp(|f|) / eps.
#[test]
fn output_derivatives_of_the_loads_passed_up_are_their_rates() {
    let i = fresh();
    i.init();
    let (h, eps) = (1e-3, 1e-4);
    let mut t = 0.0;
    for _ in 0..299 {
        assert_eq!(unsafe { fmi2DoStep(i.c, t, h, 1) }, fmi2Status::fmi2OK);
        t += h;
    }
    // To t_c - eps, then t_c (variable steps: the trajectory does not depend on how time is cut).
    assert_eq!(unsafe { fmi2DoStep(i.c, t, h - eps, 1) }, fmi2Status::fmi2OK);
    let names = ["T_top", "F_top"];
    let before: Vec<f64> = names.iter().map(|n| i.get(n).1).collect();
    assert_eq!(unsafe { fmi2DoStep(i.c, t + h - eps, eps, 1) }, fmi2Status::fmi2OK);
    let vrs = names.map(vr);
    let mut d = [0.0; 2];
    assert_eq!(
        unsafe { fmi2GetRealOutputDerivatives(i.c, vrs.as_ptr(), 2, [1, 1].as_ptr(), d.as_mut_ptr()) },
        fmi2Status::fmi2OK
    );
    let center: Vec<f64> = names.iter().map(|n| i.get(n).1).collect();
    assert_eq!(unsafe { fmi2DoStep(i.c, t + h, eps, 1) }, fmi2Status::fmi2OK);
    let after: Vec<f64> = names.iter().map(|n| i.get(n).1).collect();
    let p = asst_model::Params::table2();
    let omega_n = p.validate().unwrap().omega_n;
    for k in 0..2 {
        let fd = (after[k] - before[k]) / (2.0 * eps);
        let tol = eps * eps * omega_n * omega_n * d[k].abs() / 6.0 * 1.01 + 4.0 * f64::EPSILON * center[k].abs() / eps;
        assert!(d[k].abs() > 1.0, "{}: a rate worth checking ({})", names[k], d[k]);
        assert!(
            (fd - d[k]).abs() <= tol,
            "{}: {fd} vs {} (tolerance {tol:e})",
            names[k],
            d[k]
        );
    }
}

/// The order-1 derivatives of the motion of the lower part and of the relative motion against a
/// central difference across the communication point, as for T_top and F_top above: under the
/// start values (top at rest, loads held, D_b = 0) the activated tool is the undamped oscillator
/// of Eq (9) with constant forcing, so Phi_b = Phi_t - dPhi, U_b = U_t - alpha dPhi, dPhi and
/// dU = alpha dPhi are each c + A cos(omega_n t + phi), f''' = -omega_n^2 f', and the central
/// difference over +-eps errs by eps^2 omega_n^2 |f'| / 6 (1 % for the change of f' over the
/// interval), plus the rounding of the values, 4 ulp(|f|) / eps. The point after is reached by a
/// second instance, so that the derivatives are asked at the communication point itself.
#[test]
fn output_derivatives_are_the_rates_of_the_outputs() {
    let (h, eps) = (1e-3, 1e-4);
    let names = ["Phi_b", "dPhi", "U_b", "dU"];
    // 0.299 s in steps of h, then to t_c - eps.
    let near_t_c = || {
        let i = fresh();
        i.init();
        let mut t = 0.0;
        for _ in 0..299 {
            assert_eq!(unsafe { fmi2DoStep(i.c, t, h, 1) }, fmi2Status::fmi2OK);
            t += h;
        }
        assert_eq!(unsafe { fmi2DoStep(i.c, t, h - eps, 1) }, fmi2Status::fmi2OK);
        (i, t + h - eps)
    };
    let (i, t) = near_t_c();
    let before = names.map(|n| i.get(n).1);
    assert_eq!(unsafe { fmi2DoStep(i.c, t, eps, 1) }, fmi2Status::fmi2OK);
    let vrs = names.map(vr);
    let mut d = [0.0; 4];
    assert_eq!(
        unsafe { fmi2GetRealOutputDerivatives(i.c, vrs.as_ptr(), 4, [1; 4].as_ptr(), d.as_mut_ptr()) },
        fmi2Status::fmi2OK
    );
    let center = names.map(|n| i.get(n).1);
    // The second derivative is not provided (maxOutputDerivativeOrder = 1).
    let mut x = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealOutputDerivatives(i.c, vrs.as_ptr(), 1, [2].as_ptr(), &mut x) },
        fmi2Status::fmi2Error
    );
    let (j, t) = near_t_c();
    assert_eq!(unsafe { fmi2DoStep(j.c, t, 2.0 * eps, 1) }, fmi2Status::fmi2OK);
    let after = names.map(|n| j.get(n).1);
    let omega_n = asst_model::Params::table2().validate().unwrap().omega_n;
    for k in 0..4 {
        let fd = (after[k] - before[k]) / (2.0 * eps);
        let tol = eps * eps * omega_n * omega_n * d[k].abs() / 6.0 * 1.01 + 4.0 * f64::EPSILON * center[k].abs() / eps;
        assert!(d[k].abs() > 1e-3, "{}: a rate worth checking ({})", names[k], d[k]);
        assert!(
            (fd - d[k]).abs() <= tol,
            "{}: {fd} vs {} (tolerance {tol:e})",
            names[k],
            d[k]
        );
    }
}

#[test]
fn fmu_state_bytes_are_checked() {
    let i = fresh();
    i.init();
    unsafe { fmi2DoStep(i.c, 0.0, 1e-3, 1) };
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(i.c, &mut s) }, fmi2Status::fmi2OK);
    let mut n = 0usize;
    unsafe { fmi2SerializedFMUstateSize(i.c, s, &mut n) };
    let mut bytes = vec![0u8; n];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(i.c, s, bytes.as_mut_ptr() as *mut c_char, n) },
        fmi2Status::fmi2OK
    );
    assert_eq!(&bytes[..8], b"FMI2STAT");
    let try_bytes = |b: &[u8]| {
        let j = fresh();
        let mut t: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { fmi2DeSerializeFMUstate(j.c, b.as_ptr() as *const c_char, b.len(), &mut t) };
        (st, j.lines())
    };
    assert_eq!(try_bytes(&bytes).0, fmi2Status::fmi2OK);
    assert_eq!(try_bytes(&bytes[..n - 1]).0, fmi2Status::fmi2Error);
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(try_bytes(&longer).0, fmi2Status::fmi2Error);
    for k in [8, 12, 40, n / 2, n - 9] {
        let mut flipped = bytes.clone();
        flipped[k] ^= 0x10;
        let (st, lines) = try_bytes(&flipped);
        assert_eq!(st, fmi2Status::fmi2Error, "byte {k}");
        assert!(lines[0].2.starts_with("fmi2DeSerializeFMUstate: "));
    }
    // A state freed twice, or given to another instance, is refused.
    let j = fresh();
    assert_eq!(unsafe { fmi2SetFMUstate(j.c, s) }, fmi2Status::fmi2Error);
    let mut s2 = s;
    assert_eq!(unsafe { fmi2FreeFMUstate(i.c, &mut s2) }, fmi2Status::fmi2OK);
    assert!(s2.is_null());
    let mut s3 = s;
    assert_eq!(unsafe { fmi2FreeFMUstate(i.c, &mut s3) }, fmi2Status::fmi2Error);
}

/// Issue 13: a well-framed state whose clock or model time could not have been written by the
/// FMU (an anchor far from the time, so that the next step of 1 ms would end at 7e165 s; a
/// model time other than the clock's) is refused on deserialization with the field named.
#[test]
fn restored_states_with_an_inconsistent_clock_are_refused() {
    let i = fresh();
    i.init();
    for k in 0..3 {
        unsafe { fmi2DoStep(i.c, k as f64 * 1e-3, 1e-3, 1) };
    }
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(i.c, &mut s) }, fmi2Status::fmi2OK);
    let mut n = 0usize;
    unsafe { fmi2SerializedFMUstateSize(i.c, s, &mut n) };
    let mut bytes = vec![0u8; n];
    unsafe { fmi2SerializeFMUstate(i.c, s, bytes.as_mut_ptr() as *mut c_char, n) };
    // Layout (docs/fmu.md): the clock's now, anchor and h are the f64 at 46, 54 and 62; the
    // model section starts at 86 (version, 9 parameters, omega_t_start, v_t_start, t0 ...).
    let with = |at: usize, v: f64| {
        let mut b = bytes.clone();
        b[at..at + 8].copy_from_slice(&v.to_le_bytes());
        let end = b.len() - 8;
        let sum = fmi2::xml::fnv1a64(&b[..end], 0);
        b[end..].copy_from_slice(&sum.to_le_bytes());
        b
    };
    let try_bytes = |b: &[u8]| {
        let j = fresh();
        let mut t: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { fmi2DeSerializeFMUstate(j.c, b.as_ptr() as *const c_char, b.len(), &mut t) };
        (st, j.lines().into_iter().map(|l| l.2).collect::<Vec<_>>())
    };
    assert_eq!(try_bytes(&with(54, 0.0)).0, fmi2Status::fmi2OK, "the unchanged anchor");
    for (what, at, v, words) in [
        ("anchor", 54, 7.2e165, "is not anchor"),
        ("step", 62, 1.0, "is not anchor"),
        ("time", 46, 4e-3, "is not anchor"),
        ("start after the time", 30, 1.0, "before the start time"),
    ] {
        let (st, lines) = try_bytes(&with(at, v));
        assert_eq!(st, fmi2Status::fmi2Error, "{what}");
        assert_eq!(lines.len(), 1, "{what}: {lines:?}");
        assert!(
            lines[0].starts_with("fmi2DeSerializeFMUstate: FMU state: ") && lines[0].contains(words),
            "{what}: {lines:?}"
        );
    }
    // Clock and anchor moved together (consistent clock) but the tool left behind.
    let mut b = with(46, 4e-3);
    b[54..62].copy_from_slice(&1e-3f64.to_le_bytes());
    let end = b.len() - 8;
    let sum = fmi2::xml::fnv1a64(&b[..end], 0);
    b[end..].copy_from_slice(&sum.to_le_bytes());
    let (st, lines) = try_bytes(&b);
    assert_eq!(st, fmi2Status::fmi2Error);
    assert!(lines[0].contains("the model is at t = 0.003"), "{lines:?}");
    unsafe { fmi2FreeFMUstate(i.c, &mut s) };
}

#[test]
fn unknown_log_categories_are_refused() {
    let i = fresh();
    let cats = [c"logEvents".as_ptr(), c"logNoSuchThing".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(i.c, 1, 2, cats.as_ptr()) },
        fmi2Status::fmi2Error
    );
    assert!(i.lines()[0].2.contains("logNoSuchThing"));
    unsafe { fmi2Reset(i.c) };
    assert_eq!(
        unsafe { fmi2SetDebugLogging(i.c, 1, 1, cats.as_ptr()) },
        fmi2Status::fmi2OK
    );
}

fn reals(i: &Inst, names: &[&str]) -> Vec<f64> {
    names.iter().map(|n| i.get(n).1).collect()
}

fn ints(i: &Inst, names: &[&str]) -> Vec<f64> {
    names
        .iter()
        .map(|n| {
            let vr = [vr(n)];
            let mut v = 0;
            assert_eq!(
                unsafe { fmi2GetInteger(i.c, vr.as_ptr(), 1, &mut v) },
                fmi2Status::fmi2OK
            );
            v as f64
        })
        .collect()
}

/// Values of all outputs (Real and Integer) by name.
fn outputs_now(i: &Inst, outs: &[(&'static str, bool)]) -> Vec<f64> {
    outs.iter()
        .map(|&(n, is_int)| if is_int { ints(i, &[n])[0] } else { reals(i, &[n])[0] })
        .collect()
}

/// The ModelStructure is exact at communication points: perturbing an input changes exactly
/// the outputs that list it (an unlisted input never changes an output; a listed one changes it
/// somewhere along Figure 7). The rock's slopes are set (a stiff, damped rock under the bit's
/// friction) and perturbed too: the interface damping and stiffness follow each its slope while
/// the tool rests, and the state (activation) through the others.
#[test]
fn output_dependencies_are_the_true_direct_feedthrough() {
    let outs: Vec<(&'static str, bool)> = VARIABLES
        .iter()
        .filter(|v| v.causality == fmi2::variables::Causality::Output)
        .map(|v| (v.name, v.ty == fmi2::variables::VarType::Integer))
        .collect();
    let inputs = [
        "Phi_t",
        "U_t",
        "W_b",
        "T_b",
        "dW_b_dPhi",
        "dW_b_domega",
        "dW_b_dU",
        "dW_b_dv",
        "dT_b_dPhi",
        "dT_b_domega",
        "dT_b_dU",
        "dT_b_dv",
    ];
    let delta = [1e-3, 1e-4, 2e4, 2e3, 1e3, 50.0, 1e6, 1e4, 30.0, 1e3, 1e5, 1e3];
    let slopes = [-2e4, 500.0, 5e7, 1e5, 300.0, 2.5e3, 6.2e6, 1.2e4];
    let i = fresh();
    unsafe {
        fmi2SetupExperiment(i.c, 0, 0.0, 0.0, 1, 5.0);
        fmi2EnterInitializationMode(i.c);
    }
    i.set("omega_t_start", std::f64::consts::PI);
    unsafe { fmi2ExitInitializationMode(i.c) };
    let loading = asst_model::HarmonicLoading::paper();
    let mut seen = vec![[false; 12]; outs.len()];
    let dt = 1e-3;
    for k in 0..5000 {
        let t = k as f64 * dt;
        use asst_model::Loading;
        let inp = loading.inputs_at(t);
        let mut v = [0.0; 12];
        v[..4].copy_from_slice(&[
            inp.Phi_t.eval(0.0)[0],
            inp.U_t.eval(0.0)[0],
            inp.W_b.eval(0.0)[0],
            inp.T_b.eval(0.0)[0],
        ]);
        v[4..].copy_from_slice(&slopes);
        for (n, x) in inputs.iter().zip(v) {
            assert_eq!(i.set(n, x), fmi2Status::fmi2OK);
        }
        if k % 25 == 0 {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            unsafe { fmi2GetFMUstate(i.c, &mut s) };
            let base = outputs_now(&i, &outs);
            for (j, n) in inputs.iter().enumerate() {
                assert_eq!(i.set(n, v[j] + delta[j]), fmi2Status::fmi2OK);
                let now = outputs_now(&i, &outs);
                for (o, (&(name, _), (a, b))) in outs.iter().zip(base.iter().zip(&now)).enumerate() {
                    let listed = VARIABLES
                        .iter()
                        .find(|x| x.name == name)
                        .unwrap()
                        .output_deps
                        .contains(n);
                    if a != b {
                        assert!(listed, "{name} changed with {n} at t = {t} but does not list it");
                        seen[o][j] = true;
                    }
                }
                unsafe { fmi2SetFMUstate(i.c, s) };
            }
            unsafe { fmi2FreeFMUstate(i.c, &mut s) };
        }
        assert_eq!(unsafe { fmi2DoStep(i.c, t, dt, 1) }, fmi2Status::fmi2OK);
    }
    for (o, &(name, _)) in outs.iter().enumerate() {
        let v = VARIABLES.iter().find(|x| x.name == name).unwrap();
        for (j, n) in inputs.iter().enumerate() {
            // omega_top and v_top list Phi_t and U_t without depending on their values (the
            // top's own velocity; over the first step the stated derivative): declared so that a
            // master ordering by ModelStructure passes them with the split loads they are of,
            // after it read DrillString's end, whose outputs follow them (docs/coupling.md, "The
            // order of a Gauss-Seidel pass"). Every other listed dependency is real.
            let ordering_only = matches!((name, *n), ("omega_top", "Phi_t") | ("v_top", "U_t"));
            if v.output_deps.contains(n) && !ordering_only {
                assert!(seen[o][j], "{name} lists {n} but never changed with it");
            }
        }
    }
}

/// InitialUnknowns are exact: in initialization mode, perturbing a known (input or exact
/// parameter) by 1 % changes exactly the Real initial unknowns that list it; the Integer ones
/// (a threshold T_e > T_a, not crossed by 1 %) change only with a known they list.
#[test]
fn initial_dependencies_are_exact() {
    use fmi2::variables::VarType;
    let unknowns: Vec<&fmi2::Variable> = VARIABLES.iter().filter(|v| v.is_initial_unknown()).collect();
    let knowns: Vec<&fmi2::Variable> = VARIABLES.iter().filter(|v| v.is_initial_known()).collect();
    let i = fresh();
    unsafe {
        fmi2SetupExperiment(i.c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(i.c);
        // Top accelerations, so that T_e shows its dependence on M_b and I_b (Eq 11).
        let vrs = [vr("Phi_t"), vr("U_t")];
        let orders = [2, 2];
        let values = [1.0, 0.1];
        assert_eq!(
            fmi2SetRealInputDerivatives(i.c, vrs.as_ptr(), 2, orders.as_ptr(), values.as_ptr()),
            fmi2Status::fmi2OK
        );
    }
    let read = |i: &Inst| -> Vec<f64> {
        unknowns
            .iter()
            .map(|u| {
                if u.ty == VarType::Integer {
                    ints(i, &[u.name])[0]
                } else {
                    i.get(u.name).1
                }
            })
            .collect()
    };
    let base = read(&i);
    for k in &knowns {
        let v0 = if k.ty == VarType::Integer { 0.0 } else { i.get(k.name).1 };
        if k.ty == VarType::Integer {
            // An Integer parameter (a choice: friction_model, energy) goes from 0 to 1.
            assert_eq!(ints(&i, &[k.name])[0], 0.0, "{}", k.name);
            let (r, one) = ([k.vr], [1]);
            assert_eq!(
                unsafe { fmi2SetInteger(i.c, r.as_ptr(), 1, one.as_ptr()) },
                fmi2Status::fmi2OK,
                "{}",
                k.name
            );
        } else {
            let v1 = if v0 == 0.0 { 1.0 } else { v0 * 1.01 };
            assert_eq!(i.set(k.name, v1), fmi2Status::fmi2OK, "{}", k.name);
        }
        let now = read(&i);
        for (u, (a, b)) in unknowns.iter().zip(base.iter().zip(&now)) {
            let listed = u.initial_deps.contains(&k.name);
            // The interface inertia J is constant in each state: like the Integer unknowns, it
            // changes only where T_e crosses T_a, which 1 % does not; so are the interface
            // damping and stiffness, 0 in this activated start whatever the slopes (they follow
            // their slopes at rest: output_dependencies_are_the_true_direct_feedthrough).
            if u.ty == VarType::Real && !["J_", "C_", "K_"].iter().any(|p| u.name.starts_with(p)) {
                assert_eq!(
                    a != b,
                    listed,
                    "initial {} vs {}: changed = {}, listed = {listed}",
                    u.name,
                    k.name,
                    a != b
                );
            } else {
                assert!(
                    a == b || listed,
                    "initial {} changed with {} but does not list it",
                    u.name,
                    k.name
                );
            }
        }
        if k.ty == VarType::Integer {
            let (r, zero) = ([k.vr], [0]);
            assert_eq!(
                unsafe { fmi2SetInteger(i.c, r.as_ptr(), 1, zero.as_ptr()) },
                fmi2Status::fmi2OK
            );
        } else {
            assert_eq!(i.set(k.name, v0), fmi2Status::fmi2OK);
        }
    }
    assert_eq!(read(&i), base);
    // Across the threshold the Integer unknowns follow T_b: with T_b = 0, T_e = r_i W_b < T_a.
    assert_eq!(ints(&i, &["state", "n_activations"]), [1.0, 1.0]);
    assert_eq!(i.set("T_b", 0.0), fmi2Status::fmi2OK);
    assert_eq!(ints(&i, &["state", "n_activations"]), [0.0, 0.0]);
}

#[test]
fn parameters_of_an_absurdly_stiff_tool_are_refused_at_the_end_of_initialization() {
    let i = fresh();
    unsafe { fmi2EnterInitializationMode(i.c) };
    for (n, v) in [("M_b", 1e-6), ("I_b", 1e-6), ("K_b", 1e12)] {
        assert_eq!(i.set(n, v), fmi2Status::fmi2OK);
    }
    assert_eq!(unsafe { fmi2ExitInitializationMode(i.c) }, fmi2Status::fmi2Error);
    let l = i.lines();
    assert!(l.last().unwrap().2.contains("natural frequency"), "{l:?}");
}

/// The ASST declares the capabilities it has (the layer's own check that it writes what a model
/// declares, and refuses what it does not, is crates/fmi2/tests/layer.rs).
#[test]
fn the_asst_declares_its_capabilities() {
    let ours = asst::MODEL_DESCRIPTION;
    for attr in [
        r#"canInterpolateInputs="true""#,
        r#"maxOutputDerivativeOrder="1""#,
        r#"canGetAndSetFMUstate="true""#,
        r#"canSerializeFMUstate="true""#,
    ] {
        assert!(ours.contains(attr), "{attr} missing from the ASST's XML");
    }
}
