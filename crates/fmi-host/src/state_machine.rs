//! The FMI 2.0 Co-Simulation state machine, written down from the standard (`fmi2_table`) and
//! checked against the binary: every one of the 34 functions called in every state, the
//! conditions of the table on fmi2Set*, and the recovery from fmi2Error by a stored FMU state
//! (FMI 2.0 s.2.1.3).
//!
//! States a synchronous FMU cannot enter: `stepInProgress` and `stepCanceled` exist only after
//! fmi2DoStep returned fmi2Pending, which a synchronous slave never does (asserted: no fmi2DoStep
//! of the suite returns fmi2Pending). `stepFailed` follows an fmi2Discard from fmi2DoStep, which
//! these FMUs never return ([`Fmu::reach`]).

use crate::c_api::*;
use crate::case::{Case, assert_in_state, snapshot};
use crate::category::panic_text;
use crate::description::Var;
use crate::fmi2_table::*;
use crate::fmu::Fmu;
use crate::fmu_states::serialized_snapshot;
use crate::inst::DT;
use crate::log::{LogLine, assert_no_violations};
use std::ffi::{CStr, c_char, c_int};
use std::ptr::{null, null_mut};

/// The table names exactly the 34 functions the host loads, which the FMU exports (loading
/// resolves every symbol, or panics naming the missing one).
pub fn the_table_lists_exactly_the_34_exported_functions(fmu: &'static Fmu) {
    let names: Vec<&str> = TABLE.iter().map(|r| r.0).collect();
    assert_eq!(names, ALL_FUNCTIONS, "table and loader disagree");
    assert_eq!(names.len(), 34);
    assert!(!fmu.guid.is_empty());
}

/// The variable a legal fmi2SetReal sets in `state`: a parameter that may be set before the end
/// of initialization (conditions 1 and 3 of the table), an input after it (condition 6).
fn settable(fmu: &Fmu, state: St) -> Var {
    let md = &fmu.md;
    if matches!(state, Instantiated | InitializationMode) {
        let p = |v: &&Var| {
            v.ty == "Real" && v.causality == "parameter" && v.variability != "constant" && v.initial == "exact"
        };
        md.vars
            .iter()
            .find(p)
            .cloned()
            .expect("a Real parameter with initial = exact")
    } else {
        md.first("Real", "input")
    }
}

/// Calls `f` with arguments that are valid apart from the state: for the Set functions a
/// variable that meets the table's condition in `state` (so that only the state decides).
/// Returns None for fmi2FreeInstance (void).
fn call(f: &str, case: &mut Case, state: St) -> Option<Status> {
    let fmu = case.inst.fmu;
    let fns = &fmu.f;
    let md = &fmu.md;
    let c = case.inst.c;
    let out_real = md.first("Real", "output").vr;
    // An Integer to read: an output, else any Integer variable (none: nothing to read).
    let ints = md.by("Integer", "output");
    let int = ints
        .first()
        .copied()
        .or_else(|| md.vars.iter().find(|v| v.ty == "Integer"));
    let (out_int, n_int) = int.map_or((0, 0), |v| (v.vr, 1));
    let input = md.first("Real", "input");
    let var = settable(fmu, state);
    let set_value = if var.causality == "input" {
        let (vrs, values) = fmu.inputs_at(case.t);
        values[vrs.iter().position(|vr| *vr == var.vr).unwrap()]
    } else {
        var.start.unwrap()
    };
    let mut r = [0.0f64];
    let mut i = [0 as c_int];
    let mut s: *const c_char = null();
    let mut size = 0usize;
    // SAFETY: a live instance (or one the test frees here) and valid pointers throughout.
    unsafe {
        Some(match f {
            "fmi2GetTypesPlatform" => {
                let p = (fns.get_types_platform)();
                assert_eq!(CStr::from_ptr(p).to_str().unwrap(), "default");
                OK
            }
            "fmi2GetVersion" => {
                let p = (fns.get_version)();
                assert_eq!(CStr::from_ptr(p).to_str().unwrap(), "2.0");
                OK
            }
            "fmi2SetDebugLogging" => (fns.set_debug_logging)(c, 1, 0, null()),
            "fmi2Instantiate" => unreachable!(),
            "fmi2FreeInstance" => {
                (fns.free_instance)(c);
                case.inst.forget();
                return None;
            }
            "fmi2SetupExperiment" => (fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2EnterInitializationMode" => (fns.enter_initialization_mode)(c),
            "fmi2ExitInitializationMode" => (fns.exit_initialization_mode)(c),
            "fmi2Terminate" => (fns.terminate)(c),
            "fmi2Reset" => (fns.reset)(c),
            "fmi2GetReal" => (fns.get_real)(c, &out_real, 1, r.as_mut_ptr()),
            "fmi2GetInteger" => (fns.get_integer)(c, &out_int, n_int, i.as_mut_ptr()),
            "fmi2GetBoolean" => (fns.get_boolean)(c, null(), 0, null_mut()),
            "fmi2GetString" => (fns.get_string)(c, null(), 0, null_mut()),
            "fmi2SetReal" => (fns.set_real)(c, &var.vr, 1, &set_value),
            "fmi2SetInteger" => (fns.set_integer)(c, null(), 0, null()),
            "fmi2SetBoolean" => (fns.set_boolean)(c, null(), 0, null()),
            "fmi2SetString" => (fns.set_string)(c, null(), 0, null()),
            "fmi2GetFMUstate" => {
                let mut st = null_mut();
                let rc = (fns.get_fmu_state)(c, &mut st);
                if rc <= WARNING {
                    assert!(!st.is_null());
                    assert_eq!((fns.free_fmu_state)(c, &mut st), OK);
                }
                rc
            }
            "fmi2SetFMUstate" => (fns.set_fmu_state)(c, case.snapshot),
            "fmi2FreeFMUstate" => {
                let rc = (fns.free_fmu_state)(c, &mut case.snapshot);
                if rc <= WARNING {
                    assert!(case.snapshot.is_null(), "fmi2FreeFMUstate must set the pointer to NULL");
                }
                rc
            }
            "fmi2SerializedFMUstateSize" => (fns.serialized_fmu_state_size)(c, case.snapshot, &mut size),
            "fmi2SerializeFMUstate" => {
                // The exact size, asked first where that is legal (the layer wants the exact size).
                let mut n = 1 << 16;
                if cell("fmi2SerializedFMUstateSize", state) != N {
                    assert_eq!((fns.serialized_fmu_state_size)(c, case.snapshot, &mut n), OK);
                    case.inst.take_log();
                }
                let mut buf = vec![0u8; n];
                (fns.serialize_fmu_state)(c, case.snapshot, buf.as_mut_ptr(), n)
            }
            "fmi2DeSerializeFMUstate" => {
                let bytes = serialized_snapshot(fmu, None);
                let mut st = null_mut();
                let rc = (fns.de_serialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut st);
                if rc <= WARNING {
                    assert!(!st.is_null());
                    assert_eq!((fns.free_fmu_state)(c, &mut st), OK);
                }
                rc
            }
            "fmi2GetDirectionalDerivative" => {
                let (unknown, known, dv) = (out_real, input.vr, 1.0);
                (fns.get_directional_derivative)(c, &unknown, 1, &known, 1, &dv, r.as_mut_ptr())
            }
            "fmi2SetRealInputDerivatives" => {
                let (order, v) = (1 as c_int, std::f64::consts::PI);
                (fns.set_real_input_derivatives)(c, &input.vr, 1, &order, &v)
            }
            "fmi2GetRealOutputDerivatives" => {
                let order = 1 as c_int;
                (fns.get_real_output_derivatives)(c, &out_real, 1, &order, r.as_mut_ptr())
            }
            "fmi2DoStep" => {
                let rc = (fns.do_step)(c, case.t, DT, 1);
                assert_ne!(rc, PENDING, "a synchronous slave never returns fmi2Pending");
                rc
            }
            "fmi2CancelStep" => (fns.cancel_step)(c),
            "fmi2GetStatus" => (fns.get_status)(c, DO_STEP_STATUS, i.as_mut_ptr()),
            "fmi2GetRealStatus" => (fns.get_real_status)(c, LAST_SUCCESSFUL_TIME, r.as_mut_ptr()),
            "fmi2GetIntegerStatus" => (fns.get_integer_status)(c, DO_STEP_STATUS, i.as_mut_ptr()),
            "fmi2GetBooleanStatus" => (fns.get_boolean_status)(c, TERMINATED, i.as_mut_ptr()),
            "fmi2GetStringStatus" => (fns.get_string_status)(c, PENDING_STATUS, &mut s),
            other => panic!("unknown function {other}"),
        })
    }
}

/// What a legal call does, when the FMU supports the function at all.
/// `Some(st)`: returns fmi2OK and the instance is then in `st`.
/// `None`: the standard leaves the status open (a status that the slave cannot give) or the
/// capability is absent (fmi2GetDirectionalDerivative without providesDirectionalDerivative):
/// any non-fatal answer, and fmi2Error only with a log line.
fn legal_outcome(fmu: &Fmu, f: &str, s: St) -> Option<St> {
    match f {
        "fmi2SetupExperiment" => Some(Instantiated),
        "fmi2EnterInitializationMode" => Some(InitializationMode),
        "fmi2ExitInitializationMode" => Some(StepComplete),
        "fmi2Terminate" => Some(Terminated),
        "fmi2Reset" => Some(Instantiated),
        "fmi2DoStep" => Some(StepComplete),
        // The snapshot of each case comes from the last legal state before it: restoring it
        // brings the instance back there (FMI 2.0 s.2.1.3: restart from a stored FMU state).
        "fmi2SetFMUstate" => Some(match s {
            Terminated | Error | Fatal => StepComplete,
            other => other,
        }),
        "fmi2GetDirectionalDerivative" => fmu.md.provides_directional_derivative.then_some(s),
        // DoStepStatus / PendingStatus are defined only after fmi2Pending; no Integer status
        // kind exists: the slave may answer fmi2Discard (FMI 2.0 s.4.2.3).
        "fmi2GetStatus" | "fmi2GetIntegerStatus" | "fmi2GetStringStatus" => None,
        _ => Some(s),
    }
}

fn errors_of(lines: &[LogLine]) -> Vec<&LogLine> {
    lines.iter().filter(|l| l.status >= ERROR).collect()
}

/// Runs `check` on a case, a failure (a panic) recorded with `ctx`.
fn checked(failures: &mut Vec<String>, ctx: &str, what: &str, check: impl FnOnce()) {
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(check));
    if let Err(e) = r {
        failures.push(format!("{ctx}: {what}: {}", panic_text(&e)));
    }
}

/// Every function (but fmi2Instantiate, which has no instance) in every reachable state: a legal
/// call succeeds and moves to the standard's next state; an illegal one returns fmi2Error, logs
/// exactly one error line naming the function, and leaves the instance in error (or fatal, once
/// fatal).
pub fn every_function_in_every_state(fmu: &'static Fmu) {
    let (mut tried, mut illegal) = (0, 0);
    let mut unreachable = Vec::new();
    let mut failures = Vec::new();
    for state in STATES {
        for (f, _) in TABLE.iter() {
            if *f == "fmi2Instantiate" {
                continue;
            }
            let Some(mut case) = fmu.reach(state, &format!("sm-{f}-{state:?}")) else {
                if !unreachable.contains(&state) {
                    unreachable.push(state);
                }
                continue;
            };
            tried += 1;
            let a = cell(f, state);
            let ctx = format!("{f} in {state:?} (table: {a:?})");
            let rc = call(f, &mut case, state);
            let log = case.inst.take_log();
            if *f == "fmi2GetTypesPlatform" || *f == "fmi2GetVersion" {
                continue; // no instance argument: allowed everywhere, checked in `call`
            }
            let Some(rc) = rc else {
                // fmi2FreeInstance: void. Forbidden only in stepInProgress and fatal; freeing a
                // fatal instance must at least not crash the host (it just did not).
                continue;
            };
            if a == N {
                illegal += 1;
                let expect = if state == Fatal { [ERROR, FATAL] } else { [ERROR, ERROR] };
                if !expect.contains(&rc) {
                    failures.push(format!("{ctx}: illegal call gave {}: {log:?}", status_name(rc)));
                    continue;
                }
                let errs = errors_of(&log);
                if errs.len() != 1 || log.len() != 1 {
                    failures.push(format!("{ctx}: illegal call must log exactly one line, got {log:?}"));
                } else if !errs[0].text.contains(f) {
                    failures.push(format!("{ctx}: the log line does not name {f}: {:?}", errs[0].text));
                }
                let next = if state == Fatal { Fatal } else { Error };
                checked(&mut failures, &ctx, "after the illegal call", || {
                    assert_in_state(&case, next, &ctx)
                });
                continue;
            }
            match legal_outcome(fmu, f, state) {
                Some(next) if state != Fatal => {
                    if rc != OK {
                        failures.push(format!("{ctx}: legal call gave {}: {log:?}", status_name(rc)));
                        continue;
                    }
                    if !errors_of(&log).is_empty() {
                        failures.push(format!("{ctx}: legal call logged errors: {log:?}"));
                    }
                    if *f == "fmi2DoStep" {
                        case.t += DT;
                    }
                    checked(&mut failures, &ctx, "after the legal call", || {
                        assert_in_state(&case, next, &ctx)
                    });
                }
                _ => {
                    if rc == FATAL || rc == PENDING || !(0..=5).contains(&rc) {
                        failures.push(format!("{ctx}: gave {}: {log:?}", status_name(rc)));
                    } else if rc >= ERROR && errors_of(&log).len() != 1 {
                        failures.push(format!(
                            "{ctx}: {} without exactly one error line: {log:?}",
                            status_name(rc)
                        ));
                    } else if rc == DISCARD && log.iter().filter(|l| l.status == DISCARD).count() > 1 {
                        failures.push(format!("{ctx}: discard logged more than once: {log:?}"));
                    }
                }
            }
        }
    }
    assert_no_violations();
    eprintln!(
        "state machine: {tried} (function, state) cases, {illegal} illegal; unreachable states: {unreachable:?}; {} failures",
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Setting variables that the table's footnotes exclude in a state: (1) before initialization
/// only initial = exact or approx; (3) in Initialization Mode initial = exact, or inputs; (6)
/// after it only inputs and tunable parameters. Calculated parameters and outputs never.
pub fn set_conditions_of_the_table(fmu: &'static Fmu) {
    let mut tried = 0;
    let mut failures = Vec::new();
    for state in [Instantiated, InitializationMode, StepComplete] {
        for v in fmu.md.vars.iter().filter(|v| v.ty == "Real" || v.ty == "Integer") {
            let ok = match cell("fmi2SetReal", state) {
                C1 => v.variability != "constant" && (v.initial == "exact" || v.initial == "approx"),
                C3 => v.variability != "constant" && v.initial == "exact" || v.causality == "input",
                C6 => v.causality == "input" || (v.causality == "parameter" && v.variability == "tunable"),
                _ => unreachable!(),
            };
            // Inputs before initialization: outside condition 1 (inputs have no `initial`), but
            // importers such as FMPy set input start values there; tolerated, not tested.
            if state == Instantiated && v.causality == "input" {
                continue;
            }
            let case = fmu.at(state, &format!("cond-{}-{state:?}", v.name));
            let value = v.start.unwrap_or(if v.causality == "input" { 0.0 } else { 1.0 });
            let rc = case.inst.set(&v.name, value);
            tried += 1;
            let log = case.inst.take_log();
            let ctx = format!(
                "set {} ({}, {}, initial={}) in {state:?}",
                v.name, v.causality, v.variability, v.initial
            );
            if ok {
                if rc != OK {
                    failures.push(format!("{ctx}: allowed, got {}: {log:?}", status_name(rc)));
                }
            } else if rc != ERROR {
                failures.push(format!("{ctx}: forbidden, got {}: {log:?}", status_name(rc)));
            } else if log.len() != 1 || !log[0].text.contains(&v.name) || !log[0].text.contains("fmi2Set") {
                failures.push(format!(
                    "{ctx}: expected one line naming fmi2Set* and {}: {log:?}",
                    v.name
                ));
            } else {
                checked(&mut failures, &ctx, "after the call", || {
                    assert_in_state(&case, Error, &ctx)
                });
            }
        }
    }
    eprintln!("set conditions: {tried} cases, {} failures", failures.len());
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// FMI 2.0 s.2.1.3: after fmi2Error the simulation can restart from an FMU state stored before,
/// and continues as if the error had not happened: bit for bit the outputs of an instance that
/// never erred.
pub fn set_fmu_state_recovers_from_error_bit_for_bit(fmu: &'static Fmu) {
    let a = fmu.initialized("recover-a", None, &[]);
    let b = fmu.initialized("recover-b", None, &[]);
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(a.step_from(t), OK);
        assert_eq!(b.step_from(t), OK);
        t += DT;
    }
    let mut snap = snapshot(&a);
    assert_eq!(
        a.do_step(t + 0.5, DT),
        ERROR,
        "a currentCommunicationPoint that does not match"
    );
    assert_eq!(a.take_problems().len(), 1);
    assert_eq!(a.do_step(t, DT), ERROR, "the instance is in the error state");
    // SAFETY: a's own state.
    let rc = a.call("fmi2SetFMUstate", |f, c| unsafe { (f.set_fmu_state)(c, snap) });
    assert_eq!(rc, OK, "{:?}", a.log());
    let bits = |y: Vec<f64>| y.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    for _ in 0..100 {
        assert_eq!(a.step_from(t), OK, "{:?}", a.log());
        assert_eq!(b.step_from(t), OK);
        t += DT;
        let ((ra, ya), (rb, yb)) = (a.outputs(), b.outputs());
        assert_eq!((ra, rb), (OK, OK));
        assert_eq!(bits(ya), bits(yb));
    }
    // SAFETY: a's own state, freed once.
    let rc = a.call("fmi2FreeFMUstate", |f, c| unsafe { (f.free_fmu_state)(c, &mut snap) });
    assert_eq!(rc, OK);
}
