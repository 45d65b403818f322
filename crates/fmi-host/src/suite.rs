//! The categories of bad calls on pointers, value references and the log (the bad values are in
//! `values`, the FMU states in `fmu_states`): each bad call is answered with fmi2Error (fmi2Fatal
//! only for an internal panic) and exactly one log line at that status naming the function and,
//! where there is one, the variable and the value, with debug logging off; after it the instance
//! is in the error state (`assert_in_state`). The variables come from the XML, so the same calls
//! hold for every FMU on the layer.

use crate::c_api::*;
use crate::case::{Case, assert_in_state, trigger_panic};
use crate::category::{Category, name_words, w};
use crate::description::Var;
use crate::fmi2_table::St::{self, *};
use crate::fmu::Fmu;
use crate::fmu_states::serialized_snapshot;
use crate::inst::{DT, Inst};
use crate::log::{LogLine, assert_no_violations};
use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};

fn vr_words(vr: u32) -> Vec<String> {
    vec![vr.to_string()]
}

fn nul() -> Vec<String> {
    w(&["null", "0x0"])
}

/// Every function that takes a component, with NULL: fmi2Error (there is no logger to tell).
pub fn null_component(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "NULL component");
    let f = &fmu.f;
    let c: Component = null_mut();
    let (vr, ord) = (0u32, 1 as c_int);
    let (mut r, mut i, mut n) = (0.0f64, 0 as c_int, 0usize);
    let mut s: *const c_char = null();
    let mut st: *mut c_void = null_mut();
    let mut buf = [0u8; 8];
    // SAFETY: the FMU must check the NULL component before touching anything else; the other
    // pointers are valid.
    let calls: Vec<(&str, Status)> = unsafe {
        vec![
            ("fmi2SetDebugLogging", (f.set_debug_logging)(c, 1, 0, null())),
            ("fmi2SetupExperiment", (f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0)),
            ("fmi2EnterInitializationMode", (f.enter_initialization_mode)(c)),
            ("fmi2ExitInitializationMode", (f.exit_initialization_mode)(c)),
            ("fmi2Terminate", (f.terminate)(c)),
            ("fmi2Reset", (f.reset)(c)),
            ("fmi2GetReal", (f.get_real)(c, &vr, 1, &mut r)),
            ("fmi2GetInteger", (f.get_integer)(c, &vr, 1, &mut i)),
            ("fmi2GetBoolean", (f.get_boolean)(c, &vr, 1, &mut i)),
            ("fmi2GetString", (f.get_string)(c, &vr, 1, &mut s)),
            ("fmi2SetReal", (f.set_real)(c, &vr, 1, &r)),
            ("fmi2SetInteger", (f.set_integer)(c, &vr, 1, &i)),
            ("fmi2SetBoolean", (f.set_boolean)(c, &vr, 1, &i)),
            ("fmi2SetString", (f.set_string)(c, &vr, 1, &s)),
            ("fmi2GetFMUstate", (f.get_fmu_state)(c, &mut st)),
            ("fmi2SetFMUstate", (f.set_fmu_state)(c, st)),
            ("fmi2FreeFMUstate", (f.free_fmu_state)(c, &mut st)),
            (
                "fmi2SerializedFMUstateSize",
                (f.serialized_fmu_state_size)(c, st, &mut n),
            ),
            (
                "fmi2SerializeFMUstate",
                (f.serialize_fmu_state)(c, st, buf.as_mut_ptr(), buf.len()),
            ),
            (
                "fmi2DeSerializeFMUstate",
                (f.de_serialize_fmu_state)(c, buf.as_ptr(), buf.len(), &mut st),
            ),
            (
                "fmi2GetDirectionalDerivative",
                (f.get_directional_derivative)(c, &vr, 1, &vr, 1, &r, &mut r),
            ),
            (
                "fmi2SetRealInputDerivatives",
                (f.set_real_input_derivatives)(c, &vr, 1, &ord, &r),
            ),
            (
                "fmi2GetRealOutputDerivatives",
                (f.get_real_output_derivatives)(c, &vr, 1, &ord, &mut r),
            ),
            ("fmi2DoStep", (f.do_step)(c, 0.0, DT, 1)),
            ("fmi2CancelStep", (f.cancel_step)(c)),
            ("fmi2GetStatus", (f.get_status)(c, DO_STEP_STATUS, &mut i)),
            (
                "fmi2GetRealStatus",
                (f.get_real_status)(c, LAST_SUCCESSFUL_TIME, &mut r),
            ),
            (
                "fmi2GetIntegerStatus",
                (f.get_integer_status)(c, DO_STEP_STATUS, &mut i),
            ),
            ("fmi2GetBooleanStatus", (f.get_boolean_status)(c, TERMINATED, &mut i)),
            ("fmi2GetStringStatus", (f.get_string_status)(c, PENDING_STATUS, &mut s)),
        ]
    };
    for (name, rc) in calls {
        cat.tried += 1;
        if rc != ERROR {
            cat.fail(name, format!("(NULL) returned {}", status_name(rc)));
        }
    }
    // SAFETY: fmi2FreeInstance(NULL) must simply return.
    unsafe { (f.free_instance)(null_mut()) };
    cat.tried += 1;
    assert!(st.is_null(), "no FMU state may be made up for a NULL component");
    cat.finish();
}

/// The NULL-pointer cases: the function, the argument that is NULL, the state it is called in.
/// The array arguments are NULL with nvr = 1 and with nvr = 2.
#[rustfmt::skip]
const NULL_CASES: &[(&str, &str, St)] = &[
    ("fmi2GetReal", "vr", StepComplete), ("fmi2GetReal", "value", StepComplete),
    ("fmi2GetReal", "both", StepComplete), ("fmi2GetReal", "both", InitializationMode),
    ("fmi2GetInteger", "vr", StepComplete), ("fmi2GetInteger", "value", StepComplete),
    ("fmi2GetInteger", "value", InitializationMode), ("fmi2GetInteger", "both", StepComplete),
    ("fmi2GetBoolean", "vr", StepComplete), ("fmi2GetBoolean", "value", StepComplete),
    ("fmi2GetString", "vr", StepComplete), ("fmi2GetString", "value", StepComplete),
    ("fmi2SetReal", "vr", StepComplete), ("fmi2SetReal", "value", StepComplete),
    ("fmi2SetReal", "both", InitializationMode), ("fmi2SetReal", "value", Instantiated),
    ("fmi2SetInteger", "vr", StepComplete), ("fmi2SetInteger", "vr", Instantiated),
    ("fmi2SetInteger", "value", StepComplete), ("fmi2SetInteger", "value", InitializationMode),
    ("fmi2SetInteger", "both", StepComplete),
    ("fmi2SetBoolean", "vr", StepComplete), ("fmi2SetBoolean", "value", StepComplete),
    ("fmi2SetString", "vr", StepComplete), ("fmi2SetString", "value", StepComplete),
    ("fmi2SetRealInputDerivatives", "vr", StepComplete), ("fmi2SetRealInputDerivatives", "order", StepComplete),
    ("fmi2SetRealInputDerivatives", "value", StepComplete),
    ("fmi2SetRealInputDerivatives", "value", InitializationMode),
    ("fmi2GetRealOutputDerivatives", "vr", StepComplete), ("fmi2GetRealOutputDerivatives", "order", StepComplete),
    ("fmi2GetRealOutputDerivatives", "value", StepComplete), ("fmi2GetDirectionalDerivative", "all", StepComplete),
    ("fmi2SetDebugLogging", "categories", StepComplete), ("fmi2SetDebugLogging", "a category", StepComplete),
    ("fmi2SetDebugLogging", "a category", Instantiated),
    ("fmi2GetFMUstate", "FMUstate", StepComplete), ("fmi2SetFMUstate", "FMUstate", StepComplete),
    ("fmi2FreeFMUstate", "FMUstate", StepComplete), ("fmi2SerializedFMUstateSize", "FMUstate", StepComplete),
    ("fmi2SerializedFMUstateSize", "size", StepComplete), ("fmi2SerializeFMUstate", "FMUstate", StepComplete),
    ("fmi2SerializeFMUstate", "serializedState", StepComplete),
    ("fmi2DeSerializeFMUstate", "serializedState", StepComplete), ("fmi2DeSerializeFMUstate", "FMUstate", StepComplete),
    ("fmi2GetStatus", "value", StepComplete), ("fmi2GetRealStatus", "value", StepComplete),
    ("fmi2GetIntegerStatus", "value", StepComplete), ("fmi2GetBooleanStatus", "value", StepComplete),
    ("fmi2GetStringStatus", "value", StepComplete),
];

/// The functions whose NULL argument is an array of nvr elements.
const ARRAY_FUNCTIONS: &[&str] = &[
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
];

/// The value reference a host would pass to `fname`: a variable of its type that it reads (an
/// output) or sets (an input), else the first Real output.
fn vr_for(fmu: &Fmu, fname: &str) -> u32 {
    let md = &fmu.md;
    let ty = ["Real", "Integer", "Boolean", "String"]
        .into_iter()
        .find(|t| fname.ends_with(t))
        .unwrap_or("Real");
    let causality = if fname.starts_with("fmi2Set") {
        "input"
    } else {
        "output"
    };
    let same = md.by(ty, causality).first().map(|v| v.vr);
    same.unwrap_or_else(|| md.first("Real", "output").vr)
}

/// `fname` called on `case` with its argument `which` NULL, the arrays of `nvr` elements.
fn null_call(fname: &str, which: &str, nvr: usize, case: &Case, good: &[u8]) -> Status {
    let f = &case.inst.fmu.f;
    let (c, s) = (case.inst.c, case.snapshot);
    let vrs = [vr_for(case.inst.fmu, fname); 2];
    let v = if matches!(which, "vr" | "both") {
        null()
    } else {
        vrs.as_ptr()
    };
    let (mut rb, mut ib, mut sb, mut bytes) = ([0.0f64; 2], [0 as c_int; 2], [null::<c_char>(); 2], [0u8; 64]);
    let no_value = matches!(which, "value" | "both");
    let r = if no_value { null_mut() } else { rb.as_mut_ptr() };
    let i = if no_value { null_mut() } else { ib.as_mut_ptr() };
    let t = if no_value { null_mut() } else { sb.as_mut_ptr() };
    let orders = [1 as c_int; 2];
    let o = if which == "order" { null() } else { orders.as_ptr() };
    let no_state = which == "FMUstate";
    let mut out = null_mut();
    // SAFETY: NULL where the case says, else valid pointers to arrays of two elements (or of the
    // size passed), and the instance's own FMU state.
    unsafe {
        match fname {
            "fmi2GetReal" => (f.get_real)(c, v, nvr, r),
            "fmi2GetInteger" => (f.get_integer)(c, v, nvr, i),
            "fmi2GetBoolean" => (f.get_boolean)(c, v, nvr, i),
            "fmi2GetString" => (f.get_string)(c, v, nvr, t),
            "fmi2SetReal" => (f.set_real)(c, v, nvr, r),
            "fmi2SetInteger" => (f.set_integer)(c, v, nvr, i),
            "fmi2SetBoolean" => (f.set_boolean)(c, v, nvr, i),
            "fmi2SetString" => (f.set_string)(c, v, nvr, t),
            "fmi2SetRealInputDerivatives" => (f.set_real_input_derivatives)(c, v, nvr, o, r),
            "fmi2GetRealOutputDerivatives" => (f.get_real_output_derivatives)(c, v, nvr, o, r),
            "fmi2GetDirectionalDerivative" => (f.get_directional_derivative)(c, null(), 1, null(), 1, null(), r),
            "fmi2SetDebugLogging" if which == "categories" => (f.set_debug_logging)(c, 1, 2, null()),
            "fmi2SetDebugLogging" => (f.set_debug_logging)(c, 1, 1, [null::<c_char>()].as_ptr()),
            "fmi2GetFMUstate" => (f.get_fmu_state)(c, null_mut()),
            "fmi2SetFMUstate" => (f.set_fmu_state)(c, null_mut()),
            "fmi2FreeFMUstate" => (f.free_fmu_state)(c, null_mut()),
            "fmi2SerializedFMUstateSize" if no_state => (f.serialized_fmu_state_size)(c, null_mut(), &mut 0),
            "fmi2SerializedFMUstateSize" => (f.serialized_fmu_state_size)(c, s, null_mut()),
            "fmi2SerializeFMUstate" if no_state => (f.serialize_fmu_state)(c, null_mut(), bytes.as_mut_ptr(), 64),
            "fmi2SerializeFMUstate" => (f.serialize_fmu_state)(c, s, null_mut(), 4096),
            "fmi2DeSerializeFMUstate" if no_state => {
                (f.de_serialize_fmu_state)(c, good.as_ptr(), good.len(), null_mut())
            }
            "fmi2DeSerializeFMUstate" => (f.de_serialize_fmu_state)(c, null(), 64, &mut out),
            "fmi2GetStatus" => (f.get_status)(c, DO_STEP_STATUS, null_mut()),
            "fmi2GetRealStatus" => (f.get_real_status)(c, LAST_SUCCESSFUL_TIME, null_mut()),
            "fmi2GetIntegerStatus" => (f.get_integer_status)(c, DO_STEP_STATUS, null_mut()),
            "fmi2GetBooleanStatus" => (f.get_boolean_status)(c, TERMINATED, null_mut()),
            _ => (f.get_string_status)(c, PENDING_STATUS, null_mut()),
        }
    }
}

/// NULL vr[] / value[] arrays with nvr > 0, and the other NULL pointer arguments.
pub fn null_arrays(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "NULL arrays / pointers");
    let f = &fmu.f;
    let good = serialized_snapshot(fmu, None);
    for &(fname, which, state) in NULL_CASES {
        // an unsupported function just says so; the others say which argument is NULL
        let words = if fname == "fmi2GetDirectionalDerivative" {
            vec![]
        } else {
            vec![nul()]
        };
        let lengths: &[usize] = if ARRAY_FUNCTIONS.contains(&fname) {
            &[1, 2]
        } else {
            &[1]
        };
        for &nvr in lengths {
            let id = format!("{fname} with {which} NULL (nvr = {nvr}) in {state:?}");
            cat.on(&id, state, fname, &words, |case| {
                null_call(fname, which, nvr, case, &good)
            });
        }
    }
    // nvr = 0 with NULL arrays is legal: nothing to read or write.
    let case = fmu.at(StepComplete, "nvr=0");
    let c = case.inst.c;
    // SAFETY: no element is read or written for nvr = 0.
    let calls = unsafe {
        [
            ("GetReal", (f.get_real)(c, null(), 0, null_mut())),
            ("GetInteger", (f.get_integer)(c, null(), 0, null_mut())),
            ("SetReal", (f.set_real)(c, null(), 0, null())),
            ("SetInteger", (f.set_integer)(c, null(), 0, null())),
            (
                "SetRealInputDerivatives",
                (f.set_real_input_derivatives)(c, null(), 0, null(), null()),
            ),
            (
                "GetRealOutputDerivatives",
                (f.get_real_output_derivatives)(c, null(), 0, null(), null_mut()),
            ),
            ("SetDebugLogging", (f.set_debug_logging)(c, 0, 0, null())),
        ]
    };
    for (name, rc) in calls {
        assert_eq!(rc, OK, "{name} with nvr = 0 and NULL arrays: {:?}", case.inst.log());
    }
    assert_in_state(&case, StepComplete, "nvr=0");
    cat.finish();
}

/// Unknown value references, value references of another type, derivatives of what has none and
/// derivative orders out of range.
pub fn unknown_and_wrong_type_value_references(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "unknown / wrong-type vr");
    let f = &fmu.f;
    let md = &fmu.md;
    let unknown = [md.unused_vr(), u32::MAX, u32::MAX - 1, 1 << 31];
    for ty in ["Real", "Integer", "Boolean", "String"] {
        let mut vrs: Vec<(u32, &str)> = unknown.iter().map(|v| (*v, "unknown")).collect();
        let foreign = md
            .vars
            .iter()
            .filter(|x| x.ty != ty && !md.vars.iter().any(|y| y.ty == ty && y.vr == x.vr));
        vrs.extend(foreign.map(|x| (x.vr, "wrong type")));
        for (vr, kind) in vrs {
            for (dir, state) in [
                ("Get", StepComplete),
                ("Set", StepComplete),
                ("Set", InitializationMode),
            ] {
                let fname = format!("fmi2{dir}{ty}");
                let id = format!("{fname} vr={vr} ({kind}) in {state:?}");
                // a valid vr that may be set or read now first, then the bad one: it is named
                let ok = |v: &&Var| {
                    v.ty == ty
                        && (dir == "Get"
                            || v.causality == "input"
                            || (state != StepComplete && v.causality == "parameter"))
                };
                let list: Vec<u32> = md.vars.iter().find(ok).map(|v| v.vr).into_iter().chain([vr]).collect();
                let (p, n) = (list.as_ptr(), list.len());
                let text = CString::new("x").unwrap();
                let (mut r, mut iv, mut sv, svals) =
                    ([0.0f64; 2], [0 as c_int; 2], [null::<c_char>(); 2], [text.as_ptr(); 2]);
                cat.on(&id, state, &fname, &[vr_words(vr)], |case| {
                    let c = case.inst.c;
                    // SAFETY: arrays of n elements.
                    unsafe {
                        match (dir, ty) {
                            ("Get", "Real") => (f.get_real)(c, p, n, r.as_mut_ptr()),
                            ("Get", "Integer") => (f.get_integer)(c, p, n, iv.as_mut_ptr()),
                            ("Get", "Boolean") => (f.get_boolean)(c, p, n, iv.as_mut_ptr()),
                            ("Get", "String") => (f.get_string)(c, p, n, sv.as_mut_ptr()),
                            ("Set", "Real") => (f.set_real)(c, p, n, [0.0; 2].as_ptr()),
                            ("Set", "Integer") => (f.set_integer)(c, p, n, [0; 2].as_ptr()),
                            ("Set", "Boolean") => (f.set_boolean)(c, p, n, [0; 2].as_ptr()),
                            _ => (f.set_string)(c, p, n, svals.as_ptr()),
                        }
                    }
                });
            }
        }
    }
    // Input derivatives only of Real inputs, output derivatives only of Real outputs; orders.
    let (out, input) = (md.first("Real", "output"), md.first("Real", "input"));
    let (sid, gid) = ("fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives");
    let mut cases: Vec<(String, &str, u32, c_int, Vec<String>)> = Vec::new();
    for v in md.vars.iter().filter(|v| !(v.ty == "Real" && v.causality == "input")) {
        cases.push((
            format!("input derivative of {} ({})", v.name, v.causality),
            sid,
            v.vr,
            1,
            name_words(v),
        ));
    }
    for v in md.vars.iter().filter(|v| !(v.ty == "Real" && v.causality == "output")) {
        cases.push((
            format!("output derivative of {} ({})", v.name, v.causality),
            gid,
            v.vr,
            1,
            name_words(v),
        ));
    }
    for vr in unknown {
        cases.push((format!("input derivative of vr={vr}"), sid, vr, 1, vr_words(vr)));
        cases.push((format!("output derivative of vr={vr}"), gid, vr, 1, vr_words(vr)));
    }
    let mut in_orders = vec![0, -1, 3, i32::MAX, i32::MIN];
    if !md.can_interpolate_inputs {
        in_orders.push(1);
    }
    for order in in_orders {
        cases.push((
            format!("input derivative order {order}"),
            sid,
            input.vr,
            order,
            w(&[&order.to_string()]),
        ));
    }
    let max = md.max_output_derivative_order;
    for order in [0, max + 1, -1, i32::MAX] {
        cases.push((
            format!("output derivative order {order}"),
            gid,
            out.vr,
            order,
            w(&[&order.to_string()]),
        ));
    }
    for (id, fname, vr, order, words) in cases {
        cat.on(&id, StepComplete, fname, &[words], |case| {
            let (v, mut o) = (1.0f64, 0.0f64);
            // SAFETY: one-element arrays.
            unsafe {
                if fname == sid {
                    (f.set_real_input_derivatives)(case.inst.c, &vr, 1, &order, &v)
                } else {
                    (f.get_real_output_derivatives)(case.inst.c, &vr, 1, &order, &mut o)
                }
            }
        });
    }
    cat.finish();
}

/// Outputs, calculated parameters and locals set in any state, fixed parameters set after
/// initialization.
pub fn setting_what_may_not_be_set(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "set output / fixed parameter");
    for v in fmu.md.vars.iter().filter(|v| v.ty == "Real" || v.ty == "Integer") {
        let states: &[St] = match v.causality.as_str() {
            // (in states where no fmi2Set* is legal at all, the state machine covers them)
            "output" | "calculatedParameter" | "local" => &[Instantiated, InitializationMode, StepComplete],
            "parameter" if v.variability == "fixed" => &[StepComplete],
            _ => &[],
        };
        for &state in states {
            let value = v.start.unwrap_or(1.0);
            let id = format!(
                "set {} ({}/{}) = {value} in {state:?}",
                v.name, v.causality, v.variability
            );
            let func = if v.ty == "Integer" {
                "fmi2SetInteger"
            } else {
                "fmi2SetReal"
            };
            cat.on(&id, state, func, &[name_words(v)], |case| case.inst.set(&v.name, value));
        }
    }
    cat.finish();
}

/// fmi2SetDebugLogging with categories the XML does not declare.
pub fn unknown_log_categories(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "unknown log categories");
    let known = fmu.md.log_categories.clone();
    assert!(!known.is_empty(), "the XML declares LogCategories");
    let bad: Vec<(&str, Vec<String>)> = vec![
        ("unknown", w(&["logNothingSuchExists"])),
        ("empty name", w(&[""])),
        ("format characters", w(&["%s%s%n%x"])),
        ("case differs", vec![known[0].to_uppercase()]),
        ("known then unknown", vec![known[0].clone(), "bogus".into()]),
        ("very long", vec!["c".repeat(10_000)]),
        ("space padded", vec![format!(" {} ", known[0])]),
    ];
    for (id, names) in &bad {
        let cs: Vec<CString> = names.iter().map(|s| CString::new(s.as_str()).unwrap()).collect();
        let ptrs: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        let bad_name = names.iter().find(|s| !known.contains(s)).unwrap();
        let words = if bad_name.len() > 100 || bad_name.is_empty() || bad_name.contains('%') {
            vec![]
        } else {
            vec![vec![bad_name.clone()]]
        };
        for on in [1, 0] {
            let id = format!("{id} (loggingOn={on})");
            cat.on(&id, StepComplete, "fmi2SetDebugLogging", &words, |case| {
                // SAFETY: ptrs.len() valid strings.
                case.inst.call("fmi2SetDebugLogging", |f, c| unsafe {
                    (f.set_debug_logging)(c, on, ptrs.len(), ptrs.as_ptr())
                })
            });
        }
    }
    // Every declared category is accepted, one after the other.
    let case = fmu.at(StepComplete, "known categories");
    for k in &known {
        let c = CString::new(k.as_str()).unwrap();
        let p = [c.as_ptr()];
        // SAFETY: one valid string.
        let rc = case.inst.call("fmi2SetDebugLogging", |f, i| unsafe {
            (f.set_debug_logging)(i, 1, 1, p.as_ptr())
        });
        assert_eq!(rc, OK, "{k}: {:?}", case.inst.log());
    }
    assert_in_state(&case, StepComplete, "known categories");
    cat.finish();
}

/// An internal panic (the layer's debug-build trigger) is fmi2Fatal with one line, and harms
/// neither the host nor another instance.
pub fn an_internal_panic_is_fatal_not_a_crash(fmu: &'static Fmu) {
    let bystander = fmu.initialized("bystander", None, &[]);
    assert_eq!(bystander.step_from(0.0), OK);
    let victim = fmu.initialized("victim", None, &[]);
    assert_eq!(victim.step_from(0.0), OK);
    assert_eq!(trigger_panic(&victim), FATAL, "{:?}", victim.log());
    let log = victim.take_log();
    assert_eq!(log.len(), 1, "exactly one log line: {log:?}");
    assert_eq!(log[0].status, FATAL);
    assert!(
        log[0].text.contains("fmi2SetDebugLogging") && log[0].text.to_lowercase().contains("panic"),
        "{log:?}"
    );
    // Fatal: the instance does nothing any more, and says so.
    let case = Case {
        inst: victim,
        t: DT,
        snapshot: null_mut(),
    };
    assert_in_state(&case, Fatal, "after a panic");
    // The host and the other instance are unharmed.
    assert_eq!(bystander.step_from(DT), OK, "{:?}", bystander.log());
    let (rc, y) = bystander.outputs();
    assert!(rc == OK && y.iter().all(|v| v.is_finite()), "{y:?}");
    drop(case); // fmi2FreeInstance of a fatal instance must not crash either
    assert_no_violations();
}

/// With debug logging on (the call trace of logAll too), a bad call still gives exactly one line
/// at fmi2Error among the trace lines at fmi2OK.
pub fn one_error_line_also_with_debug_logging_on(fmu: &'static Fmu) {
    let mut cat = Category::new(fmu, "bad calls, logging on");
    let input = fmu.md.first("Real", "input").vr;
    let unused = fmu.md.unused_vr();
    type Call = Box<dyn Fn(&Inst) -> Status>;
    let bad: Vec<(&str, &str, Call)> = vec![
        (
            "NaN input",
            "fmi2SetReal",
            Box::new(move |i| i.set_reals(&[input], &[f64::NAN])),
        ),
        ("unknown vr", "fmi2GetReal", Box::new(move |i| i.get_reals(&[unused]).0)),
        ("h < 0", "fmi2DoStep", Box::new(|i| i.do_step(DT, -1.0))),
        (
            "illegal state",
            "fmi2EnterInitializationMode",
            Box::new(|i| i.enter_init()),
        ),
    ];
    for (id, fname, call) in bad {
        let i = fmu.try_inst(id, true).unwrap();
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), OK);
        assert_eq!(i.step_from(0.0), OK);
        i.take_log();
        let rc = call(&i);
        let problems: Vec<LogLine> = i.take_log().into_iter().filter(|l| l.status != OK).collect();
        cat.check(id, rc, &[ERROR], &problems, fname, &[]);
    }
    cat.finish();
}

/// The call trace of fmi2SetupExperiment says the times as a user gave them: a number, or that
/// there is no stop time (not Rust's `Some(5.0)`).
pub fn the_trace_says_the_experiment_as_numbers(fmu: &'static Fmu) {
    for (stop, says) in [
        (Some(5.0), "startTime = 0, stopTime = 5"),
        (None, "startTime = 0, no stopTime"),
    ] {
        let i = fmu.try_inst("trace", true).unwrap();
        i.take_log();
        assert_eq!(i.setup(0.0, stop), OK);
        let lines: Vec<String> = i.take_log().into_iter().map(|l| l.text).collect();
        let line = lines
            .iter()
            .find(|l| l.contains("fmi2SetupExperiment"))
            .expect("a trace line");
        assert!(line.ends_with(says) && !line.contains("Some"), "{line}");
    }
}
