//! The categories of bad values: NaN and +-Inf for every Real input, parameter and input
//! derivative; parameter values without physical meaning; absurd magnitudes that are accepted,
//! after which a step is finite or refused; fmi2DoStep's arguments; fmi2Instantiate's.

use crate::c_api::*;
use crate::case::{Case, snapshot};
use crate::category::{Category, name_words, value_words, w};
use crate::fmi2_table::St::*;
use crate::fmu::Fmu;
use crate::inst::DT;
use crate::log;
use std::ffi::{CString, c_char, c_int};
use std::ptr::null;

/// NaN and +-Inf for every Real input (initialization mode, stepComplete), parameter
/// (instantiated, initialization mode) and input derivative of order 1 and 2.
pub fn non_finite_inputs_and_parameters(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "NaN/Inf values");
    let bad = [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for v in fmu.md.vars.iter().filter(|v| v.ty == "Real") {
        let states: &[_] = match v.causality.as_str() {
            "input" => &[InitializationMode, StepComplete],
            "parameter" => &[Instantiated, InitializationMode],
            _ => &[],
        };
        for (&state, x) in states.iter().flat_map(|s| bad.iter().map(move |x| (s, *x))) {
            let id = format!("{} = {x} in {state:?}", v.name);
            cat.on(&id, state, "fmi2SetReal", &[name_words(v), value_words(x)], |case| {
                case.inst.set_reals(&[v.vr], &[x])
            });
        }
        if v.causality != "input" {
            continue;
        }
        for (x, order) in bad.iter().flat_map(|x| [(*x, 1), (*x, 2)]) {
            let id = format!("d^{order}/dt {} = {x}", v.name);
            cat.on(
                &id,
                StepComplete,
                "fmi2SetRealInputDerivatives",
                &[name_words(v), value_words(x)],
                |case| {
                    let o: c_int = order;
                    // SAFETY: one-element arrays.
                    case.inst.call("fmi2SetRealInputDerivatives", |f, c| unsafe {
                        (f.set_real_input_derivatives)(c, &v.vr, 1, &o, &x)
                    })
                },
            );
        }
    }
    cat.finish();
}

/// Parameter values without physical meaning (name, value, why), each set in the instantiated
/// state and in initialization mode: refused at once by the set, or (parameters may pass through
/// meaningless combinations while set one by one) by fmi2ExitInitializationMode; either way with
/// one line naming the parameter and its value. `absurd`: huge or tiny magnitudes that
/// initialization may accept, after which the first step is finite or refused with one line.
pub fn parameters_without_physical_meaning(fmu: &'static Fmu, cases: &[(&str, f64, &str)], absurd: &[(&str, f64)]) {
    let mut cat = Category::new(fmu, "parameters without meaning");
    for &(name, value, why) in cases {
        for state in [Instantiated, InitializationMode] {
            let id = format!("{name} = {value:e} ({why}) set in {state:?}");
            let case = fmu.at(state, &id);
            let (mut rc, mut fname) = (case.inst.set(name, value), case.inst.setter(name));
            if rc == OK {
                // accepted for now: initialization must refuse the set as a whole
                if state == Instantiated {
                    assert_eq!(case.inst.enter_init(), OK, "{id}: {:?}", case.inst.log());
                }
                (rc, fname) = (case.inst.exit_init(), "fmi2ExitInitializationMode");
            }
            let log = case.inst.take_log();
            if cat.check(&id, rc, &[ERROR], &log, fname, &[w(&[name]), value_words(value)]) {
                cat.check_state(&id, &case, Error);
            }
        }
    }
    for &(name, value) in absurd {
        accepted_or_refused(
            &mut cat,
            &format!("{name} = {value:e} (absurd), then a step"),
            &[(name, value)],
            &[name],
        );
    }
    cat.finish();
}

/// A parameter set (`set`, in initialization mode) that initialization may accept: refused by a
/// set or by fmi2ExitInitializationMode with one line naming its parameter (one of `names`),
/// or accepted, after which the first step is finite or refused with one line; never a NaN.
pub fn accepted_or_refused(cat: &mut Category, id: &str, set: &[(&str, f64)], names: &[&str]) {
    let case = cat.fmu.at(InitializationMode, id);
    let (name, value) = *set.last().unwrap();
    let mut rc = OK;
    let mut fname = "";
    for &(p, v) in set {
        if rc == OK {
            (rc, fname) = (case.inst.set(p, v), case.inst.setter(p));
        }
    }
    if rc == OK {
        (rc, fname) = (case.inst.exit_init(), "fmi2ExitInitializationMode");
    }
    if rc != OK {
        let log = case.inst.take_log();
        let words = if fname == "fmi2ExitInitializationMode" {
            vec![w(names)]
        } else {
            vec![w(&[name]), value_words(value)]
        };
        if cat.check(id, rc, &[ERROR], &log, fname, &words) {
            cat.check_state(id, &case, Error);
        }
        return;
    }
    let rc = case.inst.step_from(0.0);
    let log = case.inst.take_log();
    cat.tried += 1;
    if rc == OK {
        let (rc, y) = case.inst.outputs();
        if rc != OK || y.iter().any(|v| !v.is_finite()) {
            cat.fail(id, format!("outputs {} {y:?}: {:?}", status_name(rc), case.inst.log()));
        }
    } else if !(rc == ERROR && log.len() == 1 && log[0].text.contains("fmi2DoStep")) {
        cat.fail(id, format!("step gave {} with log {log:?}", status_name(rc)));
    }
}

/// An instance at t = DT after one step, with a stop time.
fn reach_stop(fmu: &'static Fmu, id: &str, stop: f64) -> Case {
    let inst = fmu.initialized(id, Some(stop), &[]);
    assert_eq!(inst.step_from(0.0), OK);
    let snapshot = snapshot(&inst);
    inst.take_log();
    Case { inst, t: DT, snapshot }
}

/// fmi2DoStep with h <= 0 or not finite, a communication point that is not the current time, a
/// step past the stop time; and what is not an error: rounding noise on the communication point,
/// steps that end at the stop time up to rounding.
pub fn bad_do_step_arguments(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "bad DoStep arguments");
    let (stop, t0) = (1.0, DT);
    let cases: Vec<(&str, f64, f64, Vec<String>)> = vec![
        ("h = 0", t0, 0.0, value_words(0.0)),
        ("h < 0", t0, -1e-3, value_words(-1e-3)),
        ("h = -inf", t0, f64::NEG_INFINITY, value_words(f64::NEG_INFINITY)),
        ("h = NaN", t0, f64::NAN, value_words(f64::NAN)),
        ("h = +inf", t0, f64::INFINITY, value_words(f64::INFINITY)),
        ("h = -tiny", t0, -f64::MIN_POSITIVE, value_words(-f64::MIN_POSITIVE)),
        ("t = NaN", f64::NAN, DT, value_words(f64::NAN)),
        ("t = +inf", f64::INFINITY, DT, value_words(f64::INFINITY)),
        ("t = -inf", f64::NEG_INFINITY, DT, value_words(f64::NEG_INFINITY)),
        ("t ahead by one step", t0 + DT, DT, value_words(t0 + DT)),
        ("t behind by one step", t0 - DT, DT, value_words(t0 - DT)),
        ("t = 0 (start again)", 0.0, DT, value_words(0.0)),
        ("t ahead by 0.5 s", t0 + 0.5, DT, value_words(t0 + 0.5)),
        ("t = -1", -1.0, DT, value_words(-1.0)),
        ("t = 1e300", 1e300, DT, value_words(1e300)),
        ("a step past the stop time", t0, stop, value_words(stop)),
        (
            "a step ending just past the stop time",
            t0,
            stop - t0 + 1e-6,
            w(&["stop"]),
        ),
    ];
    for (id, t, h, words) in cases {
        let case = reach_stop(fmu, id, stop);
        let rc = case.inst.do_step(t, h);
        let log = case.inst.take_log();
        if cat.check(id, rc, &[ERROR], &log, "fmi2DoStep", &[words]) {
            cat.check_state(id, &case, Error);
        }
    }
    // Rounding noise on the communication point is the current time: t off by 1 ulp or by
    // 1e-13 s.
    for eps in [0.0, 1e-13, -1e-13, f64::EPSILON * t0, -f64::EPSILON * t0] {
        let case = reach_stop(fmu, &format!("t0 + {eps:e}"), stop);
        assert_eq!(
            case.inst.do_step(t0 + eps, DT),
            OK,
            "t = t0 + {eps:e}: {:?}",
            case.inst.log()
        );
    }
    // A step ending at the stop time up to rounding is legal: 0.001 + 999 * 0.001 in floating
    // point.
    let case = reach_stop(fmu, "up to the stop time", stop);
    let mut t = t0;
    for _ in 0..999 {
        assert_eq!(case.inst.do_step(t, DT), OK, "t = {t}: {:?}", case.inst.log());
        t += DT;
    }
    assert!(case.inst.take_problems().is_empty());
    cat.finish();
}

/// fmi2Instantiate with a wrong GUID, a NULL or empty name, another FMU type, NULL callbacks:
/// NULL, and one line at fmi2Error where there is a logger. And what is legal: no resource
/// location or an empty one, no memory callbacks, printf directives in the instance name.
pub fn bad_instantiate_arguments(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "bad fmi2Instantiate");
    let f = &fmu.f;
    let guid = fmu.guid.to_str().unwrap().to_string();
    let cs = |s: &str| CString::new(s).unwrap();
    let (wrong, empty, name) = (cs("{00000000-0000-0000-0000-000000000000}"), cs(""), cs("hostile"));
    let other_case = cs(&if guid.to_uppercase() != guid {
        guid.to_uppercase()
    } else {
        guid.to_lowercase()
    });
    let truncated = cs(&guid[..guid.len() - 1]);
    let res = cs("file:///nonexistent/resources");
    let good = fmu.guid.as_ptr();
    // The logger of a live recorder.
    let probe = fmu.inst("registry-probe");
    let cb = log::callbacks(&probe.rec);
    let rows: Vec<(&str, *const c_char, c_int, *const c_char, Vec<String>)> = vec![
        ("wrong GUID", name.as_ptr(), CO_SIMULATION, wrong.as_ptr(), w(&["guid"])),
        ("empty GUID", name.as_ptr(), CO_SIMULATION, empty.as_ptr(), w(&["guid"])),
        ("NULL GUID", name.as_ptr(), CO_SIMULATION, null(), w(&["guid"])),
        (
            "GUID of another case",
            name.as_ptr(),
            CO_SIMULATION,
            other_case.as_ptr(),
            w(&["guid"]),
        ),
        (
            "GUID truncated",
            name.as_ptr(),
            CO_SIMULATION,
            truncated.as_ptr(),
            w(&["guid"]),
        ),
        (
            "fmi2ModelExchange",
            name.as_ptr(),
            MODEL_EXCHANGE,
            good,
            w(&["fmuType", "Model Exchange", "ModelExchange", "0"]),
        ),
        ("fmuType 2", name.as_ptr(), 2, good, w(&["2"])),
        ("fmuType -1", name.as_ptr(), -1, good, w(&["-1"])),
        ("fmuType 12345", name.as_ptr(), 12345, good, w(&["12345"])),
        (
            "NULL instanceName",
            null(),
            CO_SIMULATION,
            good,
            w(&["instanceName", "instance name", "name"]),
        ),
        (
            "empty instanceName",
            empty.as_ptr(),
            CO_SIMULATION,
            good,
            w(&["instanceName", "instance name", "name"]),
        ),
    ];
    for (id, nm, ty, g, words) in rows {
        probe.take_log();
        // SAFETY: NULL or valid strings, valid callbacks.
        let c = unsafe { (f.instantiate)(nm, ty, g, res.as_ptr(), &*cb, 0, 0) };
        if !c.is_null() {
            // SAFETY: the instance just made.
            unsafe { (f.free_instance)(c) };
            cat.tried += 1;
            cat.fail(id, "returned an instance".into());
            continue;
        }
        // fmi2Instantiate returns no status: the one line is at fmi2Error.
        cat.check(id, ERROR, &[ERROR], &probe.take_log(), "fmi2Instantiate", &[words]);
    }
    let no_logger = CallbackFunctions { logger: None, ..*cb };
    for (id, cbp) in [
        ("NULL callbacks", null()),
        ("NULL logger", &no_logger as *const CallbackFunctions),
    ] {
        // SAFETY: valid strings; NULL or valid callbacks.
        let c = unsafe { (f.instantiate)(name.as_ptr(), CO_SIMULATION, good, res.as_ptr(), cbp, 0, 1) };
        cat.tried += 1;
        if !c.is_null() {
            // SAFETY: the instance just made.
            unsafe { (f.free_instance)(c) };
            cat.fail(id, "returned an instance".into());
        }
    }
    // Legal: NULL resource location (importers pass it when the FMU has no resources) and an
    // empty one, NULL memory callbacks (canNotUseMemoryManagementFunctions: they are ignored),
    // an instance name with printf directives (passed to the logger through "%s").
    let no_alloc = CallbackFunctions {
        allocate_memory: None,
        free_memory: None,
        ..*cb
    };
    let fmt_name = cs("%s%n%s");
    let with_logger: *const CallbackFunctions = &*cb;
    for (id, nm, loc, cbp) in [
        ("NULL fmuResourceLocation", name.as_ptr(), null(), with_logger),
        ("empty fmuResourceLocation", name.as_ptr(), empty.as_ptr(), with_logger),
        ("NULL allocateMemory/freeMemory", name.as_ptr(), res.as_ptr(), &no_alloc),
        (
            "printf directives in instanceName",
            fmt_name.as_ptr(),
            res.as_ptr(),
            with_logger,
        ),
    ] {
        // SAFETY: valid arguments; the instance is freed at the end of the block.
        unsafe {
            let c = (f.instantiate)(nm, CO_SIMULATION, good, loc, cbp, 0, 1);
            assert!(
                !c.is_null(),
                "{id}: fmi2Instantiate must succeed: {:?}",
                probe.take_log()
            );
            assert_eq!((f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((f.enter_initialization_mode)(c), OK);
            assert_eq!((f.exit_initialization_mode)(c), OK);
            assert_eq!((f.do_step)(c, 0.0, DT, 1), OK);
            assert_eq!(
                (f.do_step)(c, 5.0, DT, 1),
                ERROR,
                "an error, so that the name is logged"
            );
            (f.free_instance)(c);
        }
        let log = probe.take_log();
        assert!(
            !id.starts_with("printf") || log.iter().any(|l| l.instance == "%s%n%s"),
            "{id}: {log:?}"
        );
    }
    assert_eq!(log::memory_calls().0, 0, "allocateMemory is never called");
    cat.finish();
}
