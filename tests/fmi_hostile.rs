//! A matrix of bad calls from a hostile C host (issue 4, items 1 and 2).
//!
//! Each case is answered with fmi2Error (fmi2Fatal where the standard requires it: an internal
//! panic), writes exactly one log line that names the function, the variable and the value, and
//! leaves the instance in the error state of FMI 2.0 s.2.1.3, which a following legal and illegal
//! call check (`assert_in_state`). Instances are created with debug logging off: error messages
//! must be logged all the same, and nothing else may be.
//!
//! Run with `--nocapture` to see the number of cases per category.

mod robust_support;
use robust_support::*;
use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};

// ---------------------------------------------------------------------------------------------
// Bookkeeping

struct Category {
    name: &'static str,
    tried: usize,
    failures: Vec<String>,
}

impl Category {
    fn new(name: &'static str) -> Category {
        Category {
            name,
            tried: 0,
            failures: Vec::new(),
        }
    }

    /// One bad call: `rc` must be one of `allowed`; when it is fmi2Error or fmi2Fatal the log must
    /// hold exactly one line, at that status, naming `func` and, for each group of `words`, at
    /// least one of its alternatives (case-insensitive).
    fn check(
        &mut self,
        id: &str,
        rc: Status,
        allowed: &[Status],
        log: &[LogLine],
        func: &str,
        words: &[Vec<String>],
    ) -> bool {
        self.tried += 1;
        let fail = |me: &mut Category, why: String| {
            me.failures.push(format!("[{}] {id}: {why}; log: {log:?}", me.name));
            false
        };
        if !allowed.contains(&rc) {
            let want: Vec<String> = allowed.iter().map(|s| status_name(*s)).collect();
            return fail(self, format!("returned {}, expected one of {want:?}", status_name(rc)));
        }
        if rc < ERROR {
            return true;
        }
        if log.len() != 1 {
            return fail(
                self,
                format!("{} with {} log lines, expected exactly one", status_name(rc), log.len()),
            );
        }
        let line = &log[0];
        if line.status != rc {
            return fail(
                self,
                format!(
                    "log line at status {}, returned {}",
                    status_name(line.status),
                    status_name(rc)
                ),
            );
        }
        let text = line.text.to_lowercase();
        if !text.contains(&func.to_lowercase()) {
            return fail(self, format!("log line does not name the function {func}"));
        }
        for group in words {
            if !group.iter().any(|w| text.contains(&w.to_lowercase())) {
                return fail(self, format!("log line names none of {group:?}"));
            }
        }
        true
    }

    /// After a bad call on a live instance: it is in the error state (or still usable where the
    /// standard demands nothing of it).
    fn check_state(&mut self, id: &str, case: &Case, expected: St) {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| assert_in_state(case, expected, id)));
        if let Err(e) = r {
            let msg = e.downcast_ref::<String>().cloned().unwrap_or_default();
            self.failures
                .push(format!("[{}] {id}: state after the call: {msg}", self.name));
        }
    }

    fn finish(self) {
        assert_no_violations();
        eprintln!(
            "hostile category {:<28} {:>5} bad inputs tried, {} failures",
            self.name,
            self.tried,
            self.failures.len()
        );
        assert!(
            self.failures.is_empty(),
            "{} failures:\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
    }
}

fn w(alts: &[&str]) -> Vec<String> {
    alts.iter().map(|s| s.to_string()).collect()
}

/// The ways a log line may spell a number.
fn value_words(v: f64) -> Vec<String> {
    if v.is_nan() {
        return w(&["nan"]);
    }
    if v.is_infinite() {
        return if v > 0.0 { w(&["inf"]) } else { w(&["-inf"]) };
    }
    let mut out = vec![format!("{v}"), format!("{v:?}"), format!("{v:e}"), format!("{v:E}")];
    // C's %g: 1e+300
    let e = format!("{v:e}");
    if let Some((m, x)) = e.split_once('e')
        && !x.starts_with('-')
    {
        out.push(format!("{m}e+{x}"));
    }
    out
}

fn var_words(v: &Var) -> Vec<String> {
    vec![v.name.clone()]
}

fn vr_words(vr: u32) -> Vec<String> {
    vec![format!("{vr}")]
}

/// Instance driven to `state`, logging off.
fn at(state: St, id: &str) -> Case {
    reach(state, id).unwrap_or_else(|| panic!("{id}: cannot reach {state:?}"))
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

// ---------------------------------------------------------------------------------------------
// 1a. NULL component

#[test]
fn null_component() {
    let mut cat = Category::new("NULL component");
    let f = &fmu().f;
    let c: Component = null_mut();
    let vr = 0u32;
    let mut r = 0.0;
    let mut i: c_int = 0;
    let mut s: *const c_char = null();
    let mut st: *mut c_void = null_mut();
    let mut n = 0usize;
    let mut buf = [0u8; 8];
    let ord: c_int = 1;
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
            ("fmi2DoStep", (f.do_step)(c, 0.0, 1e-3, 1)),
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
        // No instance, hence no logger to call: only the status is checked.
        cat.tried += 1;
        if rc != ERROR && rc != FATAL {
            cat.failures
                .push(format!("[{}] {name}(NULL): returned {}", cat.name, status_name(rc)));
        }
    }
    // void: must simply return.
    unsafe { (f.free_instance)(null_mut()) };
    cat.tried += 1;
    assert!(st.is_null(), "no state may be made up for a NULL component");
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 1b. NULL arrays with nvr > 0, and other NULL pointer arguments

#[test]
fn null_arrays() {
    let mut cat = Category::new("NULL arrays / pointers");
    let f = &fmu().f;
    let md = &fmu().md;
    let out = md.var("Phi_b").clone();
    let input = md.var("Phi_t").clone();
    let int_out = md.by("Integer", "output")[0].clone();
    let one_vr = [out.vr];
    let mut r = [0.0f64];
    let mut iv = [0 as c_int];
    let mut sv = [null::<c_char>()];
    let ord = [1 as c_int];
    type Call = Box<dyn Fn(Component) -> Status>;
    let ivr = [int_out.vr];
    let invr = [input.vr];
    let rp = r.as_mut_ptr() as usize;
    let ip = iv.as_mut_ptr() as usize;
    let sp = sv.as_mut_ptr() as usize;
    let vr_p = one_vr.as_ptr() as usize;
    let ivr_p = ivr.as_ptr() as usize;
    let in_p = invr.as_ptr() as usize;
    let ord_p = ord.as_ptr() as usize;
    let nul = || w(&["null", "0x0"]);
    // (id, state, function, call)
    let mut cases: Vec<(&str, St, &str, Call)> = vec![];
    macro_rules! case {
        ($id:expr, $st:expr, $fname:expr, $body:expr) => {
            cases.push(($id, $st, $fname, Box::new($body)));
        };
    }
    unsafe {
        case!("GetReal vr=NULL", StepComplete, "fmi2GetReal", move |c| (f.get_real)(
            c,
            null(),
            1,
            rp as *mut f64
        ));
        case!(
            "GetReal value=NULL",
            StepComplete,
            "fmi2GetReal",
            move |c| (f.get_real)(c, vr_p as *const u32, 1, null_mut())
        );
        case!("GetReal both NULL", StepComplete, "fmi2GetReal", move |c| (f.get_real)(
            c,
            null(),
            3,
            null_mut()
        ));
        case!("GetInteger vr=NULL", StepComplete, "fmi2GetInteger", move |c| (f
            .get_integer)(
            c,
            null(),
            1,
            ip as *mut c_int
        ));
        case!("GetInteger value=NULL", StepComplete, "fmi2GetInteger", move |c| (f
            .get_integer)(
            c,
            ivr_p as *const u32,
            1,
            null_mut()
        ));
        case!("GetInteger both NULL", StepComplete, "fmi2GetInteger", move |c| (f
            .get_integer)(
            c,
            null(),
            2,
            null_mut()
        ));
        case!("GetBoolean vr=NULL", StepComplete, "fmi2GetBoolean", move |c| (f
            .get_boolean)(
            c,
            null(),
            1,
            ip as *mut c_int
        ));
        case!("GetBoolean value=NULL", StepComplete, "fmi2GetBoolean", move |c| (f
            .get_boolean)(
            c,
            vr_p as *const u32,
            1,
            null_mut()
        ));
        case!("GetString vr=NULL", StepComplete, "fmi2GetString", move |c| (f
            .get_string)(
            c,
            null(),
            1,
            sp as *mut *const c_char
        ));
        case!("GetString value=NULL", StepComplete, "fmi2GetString", move |c| (f
            .get_string)(
            c,
            vr_p as *const u32,
            1,
            null_mut()
        ));
        case!("SetReal vr=NULL", StepComplete, "fmi2SetReal", move |c| (f.set_real)(
            c,
            null(),
            1,
            rp as *const f64
        ));
        case!(
            "SetReal value=NULL",
            StepComplete,
            "fmi2SetReal",
            move |c| (f.set_real)(c, in_p as *const u32, 1, null())
        );
        case!("SetReal both NULL", InitializationMode, "fmi2SetReal", move |c| (f
            .set_real)(
            c,
            null(),
            4,
            null()
        ));
        case!(
            "SetReal value=NULL instantiated",
            Instantiated,
            "fmi2SetReal",
            move |c| (f.set_real)(c, in_p as *const u32, 1, null())
        );
        case!("SetInteger vr=NULL", StepComplete, "fmi2SetInteger", move |c| (f
            .set_integer)(
            c,
            null(),
            1,
            ip as *const c_int
        ));
        case!("SetInteger value=NULL", StepComplete, "fmi2SetInteger", move |c| (f
            .set_integer)(
            c,
            ivr_p as *const u32,
            1,
            null()
        ));
        case!("SetBoolean vr=NULL", StepComplete, "fmi2SetBoolean", move |c| (f
            .set_boolean)(
            c,
            null(),
            1,
            ip as *const c_int
        ));
        case!("SetBoolean value=NULL", StepComplete, "fmi2SetBoolean", move |c| (f
            .set_boolean)(
            c,
            vr_p as *const u32,
            1,
            null()
        ));
        case!("SetString vr=NULL", StepComplete, "fmi2SetString", move |c| (f
            .set_string)(
            c,
            null(),
            1,
            sp as *const *const c_char
        ));
        case!("SetString value=NULL", StepComplete, "fmi2SetString", move |c| (f
            .set_string)(
            c,
            vr_p as *const u32,
            1,
            null()
        ));
        case!(
            "SetRealInputDerivatives vr=NULL",
            StepComplete,
            "fmi2SetRealInputDerivatives",
            move |c| (f.set_real_input_derivatives)(c, null(), 1, ord_p as *const c_int, rp as *const f64)
        );
        case!(
            "SetRealInputDerivatives order=NULL",
            StepComplete,
            "fmi2SetRealInputDerivatives",
            move |c| (f.set_real_input_derivatives)(c, in_p as *const u32, 1, null(), rp as *const f64)
        );
        case!(
            "SetRealInputDerivatives value=NULL",
            StepComplete,
            "fmi2SetRealInputDerivatives",
            move |c| (f.set_real_input_derivatives)(c, in_p as *const u32, 1, ord_p as *const c_int, null())
        );
        case!(
            "GetRealOutputDerivatives vr=NULL",
            StepComplete,
            "fmi2GetRealOutputDerivatives",
            move |c| (f.get_real_output_derivatives)(c, null(), 1, ord_p as *const c_int, rp as *mut f64)
        );
        case!(
            "GetRealOutputDerivatives order=NULL",
            StepComplete,
            "fmi2GetRealOutputDerivatives",
            move |c| (f.get_real_output_derivatives)(c, vr_p as *const u32, 1, null(), rp as *mut f64)
        );
        case!(
            "GetRealOutputDerivatives value=NULL",
            StepComplete,
            "fmi2GetRealOutputDerivatives",
            move |c| (f.get_real_output_derivatives)(c, vr_p as *const u32, 1, ord_p as *const c_int, null_mut())
        );
        case!(
            "GetDirectionalDerivative all NULL",
            StepComplete,
            "fmi2GetDirectionalDerivative",
            move |c| (f.get_directional_derivative)(c, null(), 1, null(), 1, null(), null_mut())
        );
        case!(
            "SetDebugLogging categories=NULL, n=2",
            StepComplete,
            "fmi2SetDebugLogging",
            move |c| (f.set_debug_logging)(c, 1, 2, null())
        );
        case!(
            "SetDebugLogging a NULL category",
            StepComplete,
            "fmi2SetDebugLogging",
            move |c| {
                let a = [null::<c_char>()];
                (f.set_debug_logging)(c, 1, 1, a.as_ptr())
            }
        );
        case!("GetFMUstate out=NULL", StepComplete, "fmi2GetFMUstate", move |c| (f
            .get_fmu_state)(
            c,
            null_mut()
        ));
        case!("SetFMUstate NULL", StepComplete, "fmi2SetFMUstate", move |c| (f
            .set_fmu_state)(
            c,
            null_mut()
        ));
        case!("FreeFMUstate out=NULL", StepComplete, "fmi2FreeFMUstate", move |c| (f
            .free_fmu_state)(
            c,
            null_mut()
        ));
        case!(
            "SerializedFMUstateSize state=NULL",
            StepComplete,
            "fmi2SerializedFMUstateSize",
            move |c| {
                let mut n = 0;
                (f.serialized_fmu_state_size)(c, null_mut(), &mut n)
            }
        );
        case!(
            "SerializeFMUstate state=NULL",
            StepComplete,
            "fmi2SerializeFMUstate",
            move |c| {
                let mut b = [0u8; 4096];
                (f.serialize_fmu_state)(c, null_mut(), b.as_mut_ptr(), b.len())
            }
        );
        case!(
            "DeSerializeFMUstate bytes=NULL",
            StepComplete,
            "fmi2DeSerializeFMUstate",
            move |c| {
                let mut s = null_mut();
                (f.de_serialize_fmu_state)(c, null(), 64, &mut s)
            }
        );
        case!(
            "DeSerializeFMUstate out=NULL",
            StepComplete,
            "fmi2DeSerializeFMUstate",
            move |c| {
                let b = serialized_snapshot();
                (f.de_serialize_fmu_state)(c, b.as_ptr(), b.len(), null_mut())
            }
        );
        case!("GetStatus value=NULL", StepComplete, "fmi2GetStatus", move |c| (f
            .get_status)(
            c,
            DO_STEP_STATUS,
            null_mut()
        ));
        case!(
            "GetRealStatus value=NULL",
            StepComplete,
            "fmi2GetRealStatus",
            move |c| (f.get_real_status)(c, LAST_SUCCESSFUL_TIME, null_mut())
        );
        case!(
            "GetIntegerStatus value=NULL",
            StepComplete,
            "fmi2GetIntegerStatus",
            move |c| (f.get_integer_status)(c, DO_STEP_STATUS, null_mut())
        );
        case!(
            "GetBooleanStatus value=NULL",
            StepComplete,
            "fmi2GetBooleanStatus",
            move |c| (f.get_boolean_status)(c, TERMINATED, null_mut())
        );
        case!(
            "GetStringStatus value=NULL",
            StepComplete,
            "fmi2GetStringStatus",
            move |c| (f.get_string_status)(c, PENDING_STATUS, null_mut())
        );
    }
    // Pointer arguments of the FMU-state calls that use the instance's own snapshot.
    for (id, fname) in [
        ("SerializedFMUstateSize size=NULL", "fmi2SerializedFMUstateSize"),
        ("SerializeFMUstate buffer=NULL", "fmi2SerializeFMUstate"),
    ] {
        let case = at(StepComplete, id);
        let rc = unsafe {
            if fname == "fmi2SerializedFMUstateSize" {
                (f.serialized_fmu_state_size)(case.inst.c, case.snapshot, null_mut())
            } else {
                (f.serialize_fmu_state)(case.inst.c, case.snapshot, null_mut(), 4096)
            }
        };
        let log = case.inst.take_log();
        if cat.check(id, rc, &[ERROR], &log, fname, &[nul()]) {
            cat.check_state(id, &case, Error);
        }
    }
    for (id, state, fname, call) in cases {
        let case = at(state, id);
        let rc = call(case.inst.c);
        let log = case.inst.take_log();
        // The log names the function and says which argument was NULL (an unsupported function
        // just says so).
        let words = if fname == "fmi2GetDirectionalDerivative" {
            vec![]
        } else {
            vec![nul()]
        };
        if cat.check(id, rc, &[ERROR], &log, fname, &words) {
            cat.check_state(id, &case, Error);
        }
    }
    // nvr = 0 with NULL arrays is legal: nothing to read or write.
    unsafe {
        let case = at(StepComplete, "nvr=0");
        let c = case.inst.c;
        for (name, rc) in [
            ("GetReal", (f.get_real)(c, null(), 0, null_mut())),
            ("GetInteger", (f.get_integer)(c, null(), 0, null_mut())),
            ("SetReal", (f.set_real)(c, null(), 0, null())),
            (
                "SetRealInputDerivatives",
                (f.set_real_input_derivatives)(c, null(), 0, null(), null()),
            ),
            (
                "GetRealOutputDerivatives",
                (f.get_real_output_derivatives)(c, null(), 0, null(), null_mut()),
            ),
            ("SetDebugLogging", (f.set_debug_logging)(c, 0, 0, null())),
        ] {
            assert_eq!(rc, OK, "{name} with nvr = 0 and NULL arrays: {:?}", case.inst.log());
        }
        assert_in_state(&case, StepComplete, "nvr=0");
    }
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 1c. Unknown value references and value references of the wrong type

#[test]
fn unknown_and_wrong_type_value_references() {
    let mut cat = Category::new("unknown / wrong-type vr");
    let f = &fmu().f;
    let md = &fmu().md;
    let unknown = [md.unused_vr(), u32::MAX, u32::MAX - 1, 1 << 31];
    // For each base type, value references that exist only for other types.
    let foreign = |ty: &str| -> Vec<u32> {
        let mut v: Vec<u32> = md
            .vars
            .iter()
            .filter(|x| x.ty != ty && !md.vars.iter().any(|y| y.ty == ty && y.vr == x.vr))
            .map(|x| x.vr)
            .collect();
        v.sort();
        v.dedup();
        v
    };
    for ty in ["Real", "Integer", "Boolean", "String"] {
        let mut vrs: Vec<(u32, &str)> = unknown.iter().map(|v| (*v, "unknown")).collect();
        vrs.extend(foreign(ty).into_iter().map(|v| (v, "wrong type")));
        for (vr, kind) in vrs {
            for (dir, state) in [
                ("Get", StepComplete),
                ("Set", StepComplete),
                ("Set", InitializationMode),
            ] {
                let fname = format!("fmi2{dir}{ty}");
                let id = format!("{fname} vr={vr} ({kind}) in {state:?}");
                let case = at(state, &id);
                let c = case.inst.c;
                let mut r = [0.0f64; 2];
                let mut iv = [0 as c_int; 2];
                let mut sv = [null::<c_char>(); 2];
                let text = CString::new("x").unwrap();
                let svals = [text.as_ptr(); 2];
                // a valid vr of the right type first, then the bad one: the bad one must be named
                let good = md
                    .vars
                    .iter()
                    .find(|v| v.ty == ty && (dir == "Get" || v.causality == "input"))
                    .map(|v| v.vr);
                let list: Vec<u32> = good.into_iter().chain([vr]).collect();
                let n = list.len();
                let rc = unsafe {
                    match (dir, ty) {
                        ("Get", "Real") => (f.get_real)(c, list.as_ptr(), n, r.as_mut_ptr()),
                        ("Get", "Integer") => (f.get_integer)(c, list.as_ptr(), n, iv.as_mut_ptr()),
                        ("Get", "Boolean") => (f.get_boolean)(c, list.as_ptr(), n, iv.as_mut_ptr()),
                        ("Get", "String") => (f.get_string)(c, list.as_ptr(), n, sv.as_mut_ptr()),
                        ("Set", "Real") => {
                            r = [0.0, 0.0];
                            (f.set_real)(c, list.as_ptr(), n, r.as_ptr())
                        }
                        ("Set", "Integer") => (f.set_integer)(c, list.as_ptr(), n, iv.as_ptr()),
                        ("Set", "Boolean") => (f.set_boolean)(c, list.as_ptr(), n, iv.as_ptr()),
                        ("Set", "String") => (f.set_string)(c, list.as_ptr(), n, svals.as_ptr()),
                        _ => unreachable!(),
                    }
                };
                let log = case.inst.take_log();
                if cat.check(&id, rc, &[ERROR], &log, &fname, &[vr_words(vr)]) {
                    cat.check_state(&id, &case, Error);
                }
            }
        }
    }
    // Input derivatives only of Real inputs; output derivatives only of Real outputs; orders.
    let out = md.var("Phi_b").clone();
    let input = md.var("Phi_t").clone();
    let param = md.var("M_b").clone();
    let mut deriv_cases: Vec<(String, &str, u32, c_int, Vec<String>)> = Vec::new();
    for v in md.vars.iter().filter(|v| !(v.ty == "Real" && v.causality == "input")) {
        deriv_cases.push((
            format!("SetRealInputDerivatives on {} ({})", v.name, v.causality),
            "fmi2SetRealInputDerivatives",
            v.vr,
            1,
            var_words(v),
        ));
    }
    for vr in unknown {
        deriv_cases.push((
            format!("SetRealInputDerivatives vr={vr}"),
            "fmi2SetRealInputDerivatives",
            vr,
            1,
            vr_words(vr),
        ));
        deriv_cases.push((
            format!("GetRealOutputDerivatives vr={vr}"),
            "fmi2GetRealOutputDerivatives",
            vr,
            1,
            vr_words(vr),
        ));
    }
    for order in [0, 3, -1, i32::MAX, i32::MIN] {
        deriv_cases.push((
            format!("SetRealInputDerivatives order={order}"),
            "fmi2SetRealInputDerivatives",
            input.vr,
            order,
            w(&[&format!("{order}")]),
        ));
    }
    for order in [0, 2, -1, i32::MAX] {
        deriv_cases.push((
            format!("GetRealOutputDerivatives order={order}"),
            "fmi2GetRealOutputDerivatives",
            out.vr,
            order,
            w(&[&format!("{order}")]),
        ));
    }
    deriv_cases.push((
        format!("GetRealOutputDerivatives on parameter {}", param.name),
        "fmi2GetRealOutputDerivatives",
        param.vr,
        1,
        var_words(&param),
    ));
    deriv_cases.push((
        format!("GetRealOutputDerivatives on input {}", input.name),
        "fmi2GetRealOutputDerivatives",
        input.vr,
        1,
        var_words(&input),
    ));
    for (id, fname, vr, order, words) in deriv_cases {
        let case = at(StepComplete, &id);
        let v = [1.0f64];
        let mut o = [0.0f64];
        let rc = unsafe {
            if fname == "fmi2SetRealInputDerivatives" {
                (f.set_real_input_derivatives)(case.inst.c, &vr, 1, &order, v.as_ptr())
            } else {
                (f.get_real_output_derivatives)(case.inst.c, &vr, 1, &order, o.as_mut_ptr())
            }
        };
        let log = case.inst.take_log();
        if cat.check(&id, rc, &[ERROR], &log, fname, &[words]) {
            cat.check_state(&id, &case, Error);
        }
    }
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 1d. Setting outputs, calculated parameters, fixed parameters after initialization

#[test]
fn setting_what_may_not_be_set() {
    let mut cat = Category::new("set output/calc/fixed");
    let f = &fmu().f;
    let md = &fmu().md;
    for v in md.vars.iter().filter(|v| v.ty == "Real" || v.ty == "Integer") {
        let states: &[St] = match v.causality.as_str() {
            // (in states where no fmi2Set* is legal at all, the state machine test covers them)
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
            let case = at(state, &id);
            let rc = unsafe {
                if v.ty == "Real" {
                    (f.set_real)(case.inst.c, &v.vr, 1, &value)
                } else {
                    let iv = value as c_int;
                    (f.set_integer)(case.inst.c, &v.vr, 1, &iv)
                }
            };
            let log = case.inst.take_log();
            let fname = if v.ty == "Real" {
                "fmi2SetReal"
            } else {
                "fmi2SetInteger"
            };
            if cat.check(&id, rc, &[ERROR], &log, fname, &[var_words(v)]) {
                cat.check_state(&id, &case, Error);
            }
        }
    }
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 1e. NaN, +-Inf and absurd magnitudes; 1f. parameter sets with r_i <= 0 or a mass <= 0

#[test]
fn non_finite_inputs_and_parameters() {
    let mut cat = Category::new("NaN/Inf/absurd values");
    let md = &fmu().md;
    let bad = [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let mut targets: Vec<(Var, St)> = Vec::new();
    for v in md.vars.iter().filter(|v| v.ty == "Real") {
        match v.causality.as_str() {
            "input" => {
                targets.push((v.clone(), InitializationMode));
                targets.push((v.clone(), StepComplete));
            }
            "parameter" => {
                targets.push((v.clone(), Instantiated));
                targets.push((v.clone(), InitializationMode));
            }
            _ => {}
        }
    }
    for (v, state) in &targets {
        for x in bad {
            let id = format!("{} = {x} in {state:?}", v.name);
            let case = at(*state, &id);
            let rc = case.inst.set_reals(&[v.vr], &[x]);
            let log = case.inst.take_log();
            if cat.check(&id, rc, &[ERROR], &log, "fmi2SetReal", &[var_words(v), value_words(x)]) {
                cat.check_state(&id, &case, Error);
            }
        }
        // Input derivatives that are not finite.
        if v.causality == "input" && *state == StepComplete {
            for x in bad {
                for order in [1, 2] {
                    let id = format!("d^{order}/dt {} = {x}", v.name);
                    let case = at(*state, &id);
                    let rc = unsafe { (fmu().f.set_real_input_derivatives)(case.inst.c, &v.vr, 1, &order, &x) };
                    let log = case.inst.take_log();
                    if cat.check(
                        &id,
                        rc,
                        &[ERROR],
                        &log,
                        "fmi2SetRealInputDerivatives",
                        &[var_words(v), value_words(x)],
                    ) {
                        cat.check_state(&id, &case, Error);
                    }
                }
            }
        }
    }
    cat.finish();
}

/// Parameter values outside their physical range: each is refused, either at once by fmi2SetReal
/// or, since parameters may pass through meaningless combinations while they are set one by one,
/// at fmi2ExitInitializationMode (or fmi2EnterInitializationMode); either way with one error line
/// naming the parameter and its value.
#[test]
fn parameter_sets_without_physical_meaning() {
    let mut cat = Category::new("r_i<=0 / mass<=0 / absurd params");
    let md = &fmu().md;
    let atan_mu = 0.19f64.atan();
    // (name, value, why): Table 2 with one parameter changed.
    let cases: Vec<(&str, f64, &str)> = vec![
        ("M_b", 0.0, "mass = 0"),
        ("M_b", -1.11e4, "mass < 0"),
        ("M_b", -f64::MIN_POSITIVE, "mass < 0"),
        ("I_b", 0.0, "inertia = 0"),
        ("I_b", -60.8, "inertia < 0"),
        ("K_b", 0.0, "stiffness = 0"),
        ("K_b", -9.5e5, "stiffness < 0"),
        ("r_s", 0.0, "r_s = 0 (r_i = 0)"),
        ("r_s", -0.081, "r_s < 0 (r_i < 0)"),
        ("theta", atan_mu, "theta = phi_mu: r_i = 0"),
        ("theta", 0.1, "theta < phi_mu: r_i < 0"),
        ("theta", 0.0, "theta = 0"),
        ("theta", -std::f64::consts::FRAC_PI_4, "theta < 0"),
        ("theta", std::f64::consts::FRAC_PI_2, "theta = pi/2: alpha infinite"),
        ("theta", 2.0, "theta > pi/2"),
        ("mu", 1.5, "mu > tan(theta): r_i < 0"),
        ("mu", 1.0, "mu = tan(theta): r_i = 0"),
        ("mu", -0.19, "mu < 0"),
        ("D_b", -1.0, "damping < 0"),
        ("P", -1e5, "pre-load < 0"),
        ("g", -9.81, "gravity < 0"),
    ];
    for (name, value, why) in cases {
        if !md.vars.iter().any(|v| v.name == name) {
            panic!("parameter {name} missing from the XML");
        }
        let v = md.var(name).clone();
        for state in [Instantiated, InitializationMode] {
            let id = format!("{name} = {value:e} ({why}) set in {state:?}");
            let case = at(state, &id);
            let rc = case.inst.set_reals(&[v.vr], &[value]);
            let mut log = case.inst.take_log();
            let (rc, fname) = if rc == OK {
                // accepted for now: the set as a whole must be refused when initialization ends
                let rc2 = if state == Instantiated {
                    let r = case.inst.enter_init();
                    if r == OK { case.inst.exit_init() } else { r }
                } else {
                    case.inst.exit_init()
                };
                log = case.inst.take_log();
                let fname = log.first().map(|l| {
                    if l.text.contains("fmi2EnterInitializationMode") {
                        "fmi2EnterInitializationMode"
                    } else {
                        "fmi2ExitInitializationMode"
                    }
                });
                (rc2, fname.unwrap_or("fmi2ExitInitializationMode"))
            } else {
                (rc, "fmi2SetReal")
            };
            if cat.check(&id, rc, &[ERROR], &log, fname, &[var_words(&v), value_words(value)]) {
                cat.check_state(&id, &case, Error);
            }
        }
    }
    // Absurd magnitudes that the parameter check lets through must still fail cleanly: refused
    // at initialization, or the first step refused with one line (the solver's cap on events
    // per step), never a NaN, never a hang.
    for (name, value) in [
        ("K_b", 1e308),
        ("K_b", 1e30),
        ("K_b", 1e12),
        ("D_b", 1e308),
        ("D_b", 1e12),
        ("P", 1e300),
        ("P", 1e12),
        ("I_b", 1e-300),
        ("I_b", 1e308),
        ("I_b", 1e12),
        ("M_b", 1e12),
        ("M_b", 1e308),
        ("M_b", f64::MAX),
        ("g", 1e308),
        ("r_s", 1e200),
        ("r_s", 1e12),
    ] {
        let id = format!("{name} = {value:e} (absurd), then a step");
        let case = at(InitializationMode, &id);
        let rc = case.inst.set_real(name, value);
        if rc != OK {
            // refused at once as an absurd magnitude
            let log = case.inst.take_log();
            if cat.check(
                &id,
                rc,
                &[ERROR],
                &log,
                "fmi2SetReal",
                &[w(&[name]), value_words(value)],
            ) {
                cat.check_state(&id, &case, Error);
            }
            continue;
        }
        cat.tried += 1;
        let rc = case.inst.exit_init();
        let log = case.inst.take_log();
        if rc != OK {
            if cat.check(&id, rc, &[ERROR], &log, "fmi2ExitInitializationMode", &[w(&[name])]) {
                cat.check_state(&id, &case, Error);
            }
            continue;
        }
        let rc = step_paper(&case.inst, 0.0);
        check_absurd_step(&case, rc, &mut cat, &id);
    }
    // A set that passes through a meaningless combination but ends valid is accepted:
    // theta first below atan(mu), then mu lowered below tan(theta).
    let i = Inst::new("transient-combination");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_init(), OK);
    let rc1 = i.set_real("theta", 0.15);
    let rc2 = i.set_real("mu", 0.1);
    assert_eq!((rc1, rc2), (OK, OK), "{:?}", i.log());
    assert_eq!(i.exit_init(), OK, "theta 0.15 > atan(0.1) is valid: {:?}", i.log());
    cat.tried += 1;
    cat.finish();
}

/// After a step from an absurd but accepted parameter set: fmi2OK with no NaN output, or
/// fmi2Error with one line.
fn check_absurd_step(case: &Case, rc: Status, cat: &mut Category, id: &str) {
    let log = case.inst.take_log();
    match rc {
        OK | WARNING => {
            let (reals, _) = output_vrs();
            let (rc, y) = case.inst.get_reals(&reals);
            if rc != OK || y.iter().any(|v| v.is_nan()) {
                cat.failures.push(format!(
                    "[{}] {id}: outputs {} {y:?}: {:?}",
                    cat.name,
                    status_name(rc),
                    case.inst.log()
                ));
            }
        }
        ERROR if log.len() == 1 && log[0].text.contains("fmi2DoStep") => {}
        _ => cat.failures.push(format!(
            "[{}] {id}: step gave {} with log {log:?}",
            cat.name,
            status_name(rc)
        )),
    }
}

// ---------------------------------------------------------------------------------------------
// 1g. fmi2DoStep with bad arguments

#[test]
fn bad_do_step_arguments() {
    let mut cat = Category::new("bad DoStep arguments");
    let stop = 1.0;
    // (id, t offset from the current time, h)
    let t0 = DT; // the case is at t = DT after one step
    let cases: Vec<(String, f64, f64, Vec<String>)> = vec![
        ("h = 0".into(), t0, 0.0, value_words(0.0)),
        ("h < 0".into(), t0, -1e-3, value_words(-1e-3)),
        ("h = -inf".into(), t0, f64::NEG_INFINITY, value_words(f64::NEG_INFINITY)),
        ("h = NaN".into(), t0, f64::NAN, value_words(f64::NAN)),
        ("h = +inf".into(), t0, f64::INFINITY, value_words(f64::INFINITY)),
        (
            "h = -tiny".into(),
            t0,
            -f64::MIN_POSITIVE,
            value_words(-f64::MIN_POSITIVE),
        ),
        ("t = NaN".into(), f64::NAN, DT, value_words(f64::NAN)),
        ("t = +inf".into(), f64::INFINITY, DT, value_words(f64::INFINITY)),
        ("t = -inf".into(), f64::NEG_INFINITY, DT, value_words(f64::NEG_INFINITY)),
        ("t ahead by 1 step".into(), t0 + DT, DT, value_words(t0 + DT)),
        ("t behind by 1 step".into(), t0 - DT, DT, value_words(t0 - DT)),
        ("t = 0 (start again)".into(), 0.0, DT, value_words(0.0)),
        ("t ahead by 0.5 s".into(), t0 + 0.5, DT, value_words(t0 + 0.5)),
        ("t = -1".into(), -1.0, DT, value_words(-1.0)),
        ("t = 1e300".into(), 1e300, DT, value_words(1e300)),
        ("step past the stop time".into(), t0, stop, value_words(stop)),
        (
            "step ending just past the stop time".into(),
            t0,
            stop - t0 + 1e-6,
            w(&["stop"]),
        ),
    ];
    for (id, t, h, words) in cases {
        let case = reach_stop(&id, stop);
        let rc = case.inst.do_step(t, h);
        let log = case.inst.take_log();
        if cat.check(&id, rc, &[ERROR], &log, "fmi2DoStep", &[words]) {
            cat.check_state(&id, &case, Error);
        }
    }
    // Communication-time rounding noise is not an error (DESIGN s.4 pitfall 6): t off by 1 ulp
    // or by 1e-13 s is the current time.
    for (k, eps) in [0.0, 1e-13, -1e-13, f64::EPSILON * t0, -f64::EPSILON * t0]
        .into_iter()
        .enumerate()
    {
        let case = reach_stop(&format!("rounding {k}"), stop);
        assert_eq!(
            case.inst.do_step(t0 + eps, DT),
            OK,
            "t = t0 + {eps:e}: {:?}",
            case.inst.log()
        );
    }
    // A step ending at the stop time up to rounding is legal: 0.001 + 999 * 0.001 in floating point.
    let case = reach_stop("up to the stop time", stop);
    let mut t = t0;
    for _ in 0..999 {
        assert_eq!(case.inst.do_step(t, DT), OK, "t = {t}: {:?}", case.inst.log());
        t += DT;
    }
    assert!(case.inst.take_problems().is_empty());
    cat.finish();
}

fn reach_stop(id: &str, stop: f64) -> Case {
    let inst = Inst::new(id);
    assert_eq!(inst.setup(0.0, Some(stop)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(step_paper(&inst, 0.0), OK);
    let snap = snapshot(&inst);
    inst.take_log();
    Case {
        inst,
        t: DT,
        snapshot: snap,
    }
}

// ---------------------------------------------------------------------------------------------
// 1h. fmi2SetDebugLogging with unknown categories

#[test]
fn unknown_log_categories() {
    let mut cat = Category::new("unknown log categories");
    let known = fmu().md.log_categories.clone();
    assert!(!known.is_empty(), "the XML declares LogCategories");
    let long = "c".repeat(10_000);
    let bad: Vec<(&str, Vec<&str>)> = vec![
        ("unknown", vec!["logNothingSuchExists"]),
        ("empty name", vec![""]),
        ("format characters", vec!["%s%s%n%x"]),
        ("case differs", vec![&known[0]]), // replaced below with an upper-cased copy
        ("known then unknown", vec![&known[0], "bogus"]),
        ("very long", vec![&long]),
        ("space padded", vec![" logEvents "]),
    ];
    for (id, cats) in bad {
        let owned: Vec<String> = if id == "case differs" {
            vec![known[0].to_uppercase()]
        } else {
            cats.iter().map(|s| s.to_string()).collect()
        };
        let cs: Vec<CString> = owned.iter().map(|s| CString::new(s.as_str()).unwrap()).collect();
        let ptrs: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        for on in [1, 0] {
            let id = format!("{id} (loggingOn={on})");
            let case = at(StepComplete, &id);
            let rc = unsafe { (fmu().f.set_debug_logging)(case.inst.c, on, ptrs.len(), ptrs.as_ptr()) };
            let log = case.inst.take_log();
            let bad_name = owned.iter().find(|s| !known.contains(s)).unwrap().clone();
            let words = if bad_name.len() > 100 || bad_name.is_empty() || bad_name.contains('%') {
                vec![]
            } else {
                vec![vec![bad_name]]
            };
            if cat.check(&id, rc, &[ERROR], &log, "fmi2SetDebugLogging", &words) {
                cat.check_state(&id, &case, Error);
            }
        }
    }
    // Every declared category is accepted, alone and all together.
    let case = at(StepComplete, "known categories");
    for k in &known {
        let c = CString::new(k.as_str()).unwrap();
        let p = [c.as_ptr()];
        assert_eq!(
            unsafe { (fmu().f.set_debug_logging)(case.inst.c, 1, 1, p.as_ptr()) },
            OK,
            "{k}: {:?}",
            case.inst.log()
        );
    }
    assert_in_state(&case, StepComplete, "known categories");
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 1i. fmi2Instantiate with bad arguments

#[test]
fn bad_instantiate_arguments() {
    let mut cat = Category::new("bad fmi2Instantiate");
    let f = &fmu().f;
    let guid = fmu().guid.clone();
    let wrong_guid = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let empty = CString::new("").unwrap();
    let name = CString::new("hostile").unwrap();
    let fmt_name = CString::new("%s%n%s").unwrap();
    let res = CString::new("file:///nonexistent/resources").unwrap();
    let rec = Box::<Recorder>::default();
    // The recorder must be reachable by the sink: register it like Inst does.
    let probe = Inst::new("registry-probe");
    let env = &*probe.rec as *const Recorder as *mut c_void;
    let _ = rec;
    let cb = Inst::callbacks(&probe.rec);
    let mut guid_upper = guid.to_str().unwrap().to_uppercase();
    if guid_upper == guid.to_str().unwrap() {
        guid_upper = guid_upper.to_lowercase();
    }
    let guid_case = CString::new(guid_upper).unwrap();
    let guid_trunc = CString::new(&guid.to_str().unwrap()[..guid.to_bytes().len() - 1]).unwrap();
    // (id, name, fmuType, guid, callbacks, words the log must name)
    type Row<'a> = (
        &'a str,
        *const c_char,
        c_int,
        *const c_char,
        *const CallbackFunctions,
        Vec<String>,
    );
    let rows: Vec<Row> = vec![
        (
            "wrong GUID",
            name.as_ptr(),
            CO_SIMULATION,
            wrong_guid.as_ptr(),
            &*cb,
            w(&["guid"]),
        ),
        (
            "empty GUID",
            name.as_ptr(),
            CO_SIMULATION,
            empty.as_ptr(),
            &*cb,
            w(&["guid"]),
        ),
        ("NULL GUID", name.as_ptr(), CO_SIMULATION, null(), &*cb, w(&["guid"])),
        (
            "GUID of other case",
            name.as_ptr(),
            CO_SIMULATION,
            guid_case.as_ptr(),
            &*cb,
            w(&["guid"]),
        ),
        (
            "GUID truncated",
            name.as_ptr(),
            CO_SIMULATION,
            guid_trunc.as_ptr(),
            &*cb,
            w(&["guid"]),
        ),
        (
            "fmuType ModelExchange",
            name.as_ptr(),
            MODEL_EXCHANGE,
            guid.as_ptr(),
            &*cb,
            w(&["fmuType", "model exchange", "ModelExchange", "0"]),
        ),
        ("fmuType 2", name.as_ptr(), 2, guid.as_ptr(), &*cb, w(&["2"])),
        ("fmuType -1", name.as_ptr(), -1, guid.as_ptr(), &*cb, w(&["-1"])),
        (
            "fmuType 12345",
            name.as_ptr(),
            12345,
            guid.as_ptr(),
            &*cb,
            w(&["12345"]),
        ),
        (
            "NULL instanceName",
            null(),
            CO_SIMULATION,
            guid.as_ptr(),
            &*cb,
            w(&["instanceName", "instance name", "name"]),
        ),
        (
            "empty instanceName",
            empty.as_ptr(),
            CO_SIMULATION,
            guid.as_ptr(),
            &*cb,
            w(&["instanceName", "instance name", "name"]),
        ),
    ];
    for (id, nm, ty, g, cbp, words) in rows {
        probe.take_log();
        let c = unsafe { (f.instantiate)(nm, ty, g, res.as_ptr(), cbp, 0, 0) };
        cat.tried += 1;
        if !c.is_null() {
            unsafe { (f.free_instance)(c) };
            cat.failures.push(format!("[{}] {id}: returned an instance", cat.name));
            continue;
        }
        let log = probe.take_log();
        // fmi2Instantiate returns no status: the log line is at fmi2Error.
        cat.tried -= 1;
        cat.check(id, ERROR, &[ERROR], &log, "fmi2Instantiate", &[words]);
    }
    // No logger to report to: just NULL.
    let no_logger = CallbackFunctions {
        logger: None,
        ..*Inst::callbacks(&probe.rec)
    };
    for (id, cbp) in [
        ("NULL callbacks", null()),
        ("NULL logger", &no_logger as *const CallbackFunctions),
    ] {
        let c = unsafe { (f.instantiate)(name.as_ptr(), CO_SIMULATION, guid.as_ptr(), res.as_ptr(), cbp, 0, 1) };
        cat.tried += 1;
        if !c.is_null() {
            unsafe { (f.free_instance)(c) };
            cat.failures.push(format!("[{}] {id}: returned an instance", cat.name));
        }
    }
    // Legal: NULL resource location (importers pass it when the FMU has no resources), an empty
    // one, NULL allocateMemory/freeMemory (canNotUseMemoryManagementFunctions = true: they are
    // ignored), an instance name with printf directives (the logger gets it through "%s").
    let no_alloc = CallbackFunctions {
        allocate_memory: None,
        free_memory: None,
        ..*Inst::callbacks(&probe.rec)
    };
    let legal: Vec<(&str, *const c_char, *const c_char, *const CallbackFunctions)> = vec![
        ("NULL fmuResourceLocation", name.as_ptr(), null(), &*cb),
        ("empty fmuResourceLocation", name.as_ptr(), empty.as_ptr(), &*cb),
        ("NULL allocateMemory/freeMemory", name.as_ptr(), res.as_ptr(), &no_alloc),
        (
            "printf directives in instanceName",
            fmt_name.as_ptr(),
            res.as_ptr(),
            &*cb,
        ),
    ];
    for (id, nm, loc, cbp) in legal {
        let c = unsafe { (f.instantiate)(nm, CO_SIMULATION, guid.as_ptr(), loc, cbp, 0, 1) };
        assert!(
            !c.is_null(),
            "{id}: fmi2Instantiate must succeed: {:?}",
            probe.take_log()
        );
        unsafe {
            assert_eq!((f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((f.enter_initialization_mode)(c), OK);
            assert_eq!((f.exit_initialization_mode)(c), OK);
            assert_eq!((f.do_step)(c, 0.0, DT, 1), OK);
            // an error, so that the instance name is logged
            assert_eq!((f.do_step)(c, 5.0, DT, 1), ERROR);
            (f.free_instance)(c);
        }
        let log = probe.take_log();
        if id.starts_with("printf") {
            assert!(
                log.iter().any(|l| l.instance == "%s%n%s"),
                "instance name passed to the logger verbatim: {log:?}"
            );
        }
    }
    assert_eq!(
        unsafe { (shim().alloc_calls)() },
        0,
        "allocateMemory must never be called"
    );
    let _ = env;
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 1j. fmi2DeSerializeFMUstate with bad bytes; 1k. FMU states freed twice or foreign

/// After a successful deserialization of arbitrary bytes, the state must be harmless: restoring
/// it and stepping gives finite outputs or an error with a log line, never a crash or a NaN.
fn exercise_state(case: &Case, st: *mut c_void) -> Result<(), String> {
    let f = &fmu().f;
    let c = case.inst.c;
    let rc = unsafe { (f.set_fmu_state)(c, st) };
    if rc >= ERROR {
        return Ok(());
    }
    let (reals, _) = output_vrs();
    let (rc, y) = case.inst.get_reals(&reals);
    if rc == OK && y.iter().any(|v| v.is_nan()) {
        return Err(format!("restored state has NaN outputs {y:?}"));
    }
    let mut t = 0.0;
    unsafe { (f.get_real_status)(c, LAST_SUCCESSFUL_TIME, &mut t) };
    let rc = case.inst.do_step(t, DT);
    if rc == OK {
        let (_, y) = case.inst.get_reals(&reals);
        if y.iter().any(|v| v.is_nan()) {
            return Err(format!("step from a restored state gives NaN outputs {y:?}"));
        }
    }
    Ok(())
}

#[test]
fn bad_serialized_states() {
    let mut cat = Category::new("bad deserialization bytes");
    let f = &fmu().f;
    let good = serialized_snapshot();
    let n = good.len();
    let mut inputs: Vec<(String, Vec<u8>)> = Vec::new();
    for k in 0..n {
        inputs.push((format!("truncated to {k} of {n} bytes"), good[..k].to_vec()));
    }
    for extra in [1usize, 7, 8, 1000] {
        let mut b = good.clone();
        b.extend(std::iter::repeat_n(0xA5u8, extra));
        inputs.push((format!("oversized by {extra} bytes"), b));
    }
    // The header (magic and version): every byte of the first 16 changed.
    for k in 0..n.min(16) {
        for x in [0x00u8, 0xFF, good[k] ^ 0x01, good[k].wrapping_add(1)] {
            if x == good[k] {
                continue;
            }
            let mut b = good.clone();
            b[k] = x;
            inputs.push((format!("header byte {k} = {x:#04x}"), b));
        }
    }
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for k in 0..300 {
        let len = rng.below(2 * n as u64 + 16) as usize;
        let b: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        inputs.push((format!("random #{k} ({len} bytes)"), b));
    }
    // Wrong-version / truncated / random must be refused; single bit flips in the body may
    // still be a valid state and are only required to be harmless.
    let must_refuse = inputs.len();
    for k in 0..400 {
        let mut b = good.clone();
        let bit = rng.below(8 * n as u64) as usize;
        b[bit / 8] ^= 1 << (bit % 8);
        inputs.push((format!("bit flip #{k} at bit {bit}"), b));
    }
    let mut accepted_flips = 0;
    for (idx, (id, bytes)) in inputs.iter().enumerate() {
        let case = at(StepComplete, id);
        let mut st = null_mut();
        let rc = unsafe { (f.de_serialize_fmu_state)(case.inst.c, bytes.as_ptr(), bytes.len(), &mut st) };
        let log = case.inst.take_log();
        if idx < must_refuse {
            // header bytes that happen to be no header field may be accepted: judged by exercise
            let header = id.starts_with("header");
            if header && rc == OK {
                if let Err(e) = exercise_state(&case, st) {
                    cat.failures.push(format!("[{}] {id}: {e}", cat.name));
                }
                cat.tried += 1;
                unsafe { (f.free_fmu_state)(case.inst.c, &mut st) };
                continue;
            }
            if cat.check(id, rc, &[ERROR], &log, "fmi2DeSerializeFMUstate", &[]) {
                if !st.is_null() {
                    cat.failures
                        .push(format!("[{}] {id}: refused but the out pointer was set", cat.name));
                }
                cat.check_state(id, &case, Error);
            }
        } else {
            cat.tried += 1;
            if rc == OK {
                accepted_flips += 1;
                if let Err(e) = exercise_state(&case, st) {
                    cat.failures.push(format!("[{}] {id}: {e}", cat.name));
                }
                unsafe { (f.free_fmu_state)(case.inst.c, &mut st) };
            } else if rc != ERROR || log.len() != 1 {
                cat.failures
                    .push(format!("[{}] {id}: {} with log {log:?}", cat.name, status_name(rc)));
            }
        }
    }
    eprintln!("bit flips accepted as valid states (and harmless): {accepted_flips} of 400");
    // A serialized state restored into a fresh instance is accepted.
    let case = at(StepComplete, "good bytes");
    let mut st = null_mut();
    assert_eq!(
        unsafe { (f.de_serialize_fmu_state)(case.inst.c, good.as_ptr(), good.len(), &mut st) },
        OK
    );
    assert_eq!(unsafe { (f.set_fmu_state)(case.inst.c, st) }, OK);
    assert_eq!(unsafe { (f.free_fmu_state)(case.inst.c, &mut st) }, OK);
    // Serialize into a buffer that is too small.
    for short in [0, 1, n / 2, n - 1] {
        let id = format!("SerializeFMUstate into {short} bytes of {n}");
        let case = at(StepComplete, &id);
        let mut buf = vec![0u8; short.max(1)];
        let rc = unsafe { (f.serialize_fmu_state)(case.inst.c, case.snapshot, buf.as_mut_ptr(), short) };
        let log = case.inst.take_log();
        if cat.check(
            &id,
            rc,
            &[ERROR],
            &log,
            "fmi2SerializeFMUstate",
            &[w(&[&format!("{short}")])],
        ) {
            cat.check_state(&id, &case, Error);
        }
    }
    cat.finish();
}

#[test]
fn fmu_states_freed_twice_or_foreign() {
    let mut cat = Category::new("double free / foreign state");
    let f = &fmu().f;
    // Freed twice through the same variable: the first free sets it to NULL, the second frees
    // NULL, which the standard says is ignored.
    {
        let case = at(StepComplete, "free twice via the same pointer");
        let mut st = snapshot(&case.inst);
        assert_eq!(unsafe { (f.free_fmu_state)(case.inst.c, &mut st) }, OK);
        assert!(st.is_null(), "fmi2FreeFMUstate sets *FMUstate = NULL");
        assert_eq!(
            unsafe { (f.free_fmu_state)(case.inst.c, &mut st) },
            OK,
            "freeing NULL is ignored"
        );
        cat.tried += 1;
        assert_in_state(&case, StepComplete, "free twice via the same pointer");
    }
    // A stale copy of a freed pointer: freed again, set, serialized.
    for what in ["free", "set", "size", "serialize"] {
        let id = format!("{what} a state already freed");
        let case = at(StepComplete, &id);
        // a second live state first, so that its address cannot be the freed one's
        let keep = snapshot(&case.inst);
        let mut st = snapshot(&case.inst);
        let stale = st;
        assert_eq!(unsafe { (f.free_fmu_state)(case.inst.c, &mut st) }, OK);
        let mut stale_mut = stale;
        let mut size = 0;
        let mut buf = vec![0u8; 1 << 16];
        let (fname, rc) = unsafe {
            match what {
                "free" => ("fmi2FreeFMUstate", (f.free_fmu_state)(case.inst.c, &mut stale_mut)),
                "set" => ("fmi2SetFMUstate", (f.set_fmu_state)(case.inst.c, stale)),
                "size" => (
                    "fmi2SerializedFMUstateSize",
                    (f.serialized_fmu_state_size)(case.inst.c, stale, &mut size),
                ),
                _ => (
                    "fmi2SerializeFMUstate",
                    (f.serialize_fmu_state)(case.inst.c, stale, buf.as_mut_ptr(), buf.len()),
                ),
            }
        };
        let log = case.inst.take_log();
        assert_ne!(stale, keep);
        if cat.check(&id, rc, &[ERROR], &log, fname, &[]) {
            cat.check_state(&id, &case, Error);
        }
    }
    // A state of instance A handed to instance B.
    for what in ["set", "free", "size", "serialize"] {
        let id = format!("{what} a state of another instance");
        let a = at(StepComplete, &format!("{id} (owner)"));
        let b = at(StepComplete, &id);
        let st = snapshot(&a.inst);
        let mut st2 = st;
        let mut size = 0;
        let mut buf = vec![0u8; 1 << 16];
        let (fname, rc) = unsafe {
            match what {
                "set" => ("fmi2SetFMUstate", (f.set_fmu_state)(b.inst.c, st)),
                "free" => ("fmi2FreeFMUstate", (f.free_fmu_state)(b.inst.c, &mut st2)),
                "size" => (
                    "fmi2SerializedFMUstateSize",
                    (f.serialized_fmu_state_size)(b.inst.c, st, &mut size),
                ),
                _ => (
                    "fmi2SerializeFMUstate",
                    (f.serialize_fmu_state)(b.inst.c, st, buf.as_mut_ptr(), buf.len()),
                ),
            }
        };
        let log = b.inst.take_log();
        if cat.check(&id, rc, &[ERROR], &log, fname, &[]) {
            cat.check_state(&id, &b, Error);
        }
        // the owner still has its state intact
        let mut st3 = st;
        assert_eq!(
            unsafe { (f.set_fmu_state)(a.inst.c, st) },
            OK,
            "{id}: owner can still use it: {:?}",
            a.inst.log()
        );
        assert_eq!(unsafe { (f.free_fmu_state)(a.inst.c, &mut st3) }, OK);
    }
    // Garbage pointers: a pointer to Rust memory, a misaligned pointer, an instance as a state.
    for what in ["heap garbage", "misaligned", "the instance itself"] {
        let id = format!("SetFMUstate with {what}");
        let case = at(StepComplete, &id);
        let mut junk = vec![0x5Au8; 4096];
        let p: *mut c_void = match what {
            "heap garbage" => junk.as_mut_ptr() as *mut c_void,
            "misaligned" => unsafe { junk.as_mut_ptr().add(1) as *mut c_void },
            _ => case.inst.c,
        };
        let rc = unsafe { (f.set_fmu_state)(case.inst.c, p) };
        let log = case.inst.take_log();
        if cat.check(&id, rc, &[ERROR], &log, "fmi2SetFMUstate", &[]) {
            cat.check_state(&id, &case, Error);
        }
    }
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 2. No panic reaches the host

#[test]
fn an_internal_panic_is_fatal_not_a_crash() {
    let bystander = Inst::initialized("bystander", None);
    assert_eq!(step_paper(&bystander, 0.0), OK);
    let victim = Inst::initialized("victim", None);
    assert_eq!(step_paper(&victim, 0.0), OK);
    assert_eq!(trigger_panic(&victim), FATAL, "{:?}", victim.log());
    let log = victim.take_log();
    assert_eq!(log.len(), 1, "exactly one log line: {log:?}");
    assert_eq!(log[0].status, FATAL);
    assert!(log[0].text.contains("fmi2SetDebugLogging"), "{log:?}");
    assert!(log[0].text.to_lowercase().contains("panic"), "{log:?}");
    // Fatal: the instance does nothing any more, and says so.
    let case = Case {
        inst: victim,
        t: DT,
        snapshot: null_mut(),
    };
    assert_in_state(&case, Fatal, "after a panic");
    // The host and the other instance are unharmed.
    assert_eq!(step_paper(&bystander, DT), OK, "{:?}", bystander.log());
    assert!(bystander.get_real("Phi_b").is_finite());
    drop(case); // fmi2FreeInstance of a fatal instance must not crash either
    assert_no_violations();
}

/// With debug logging on (every category, including the call trace of logAll), a bad call still
/// gives exactly one line at fmi2Error among the trace lines at fmi2OK.
#[test]
fn one_error_line_also_with_debug_logging_on() {
    let mut cat = Category::new("bad calls, logging on");
    let md = &fmu().md;
    let phi_t = md.vr("Phi_t");
    type Call = Box<dyn Fn(&Inst) -> Status>;
    let bad: Vec<(&str, &str, Call)> = vec![
        (
            "NaN input",
            "fmi2SetReal",
            Box::new(move |i| i.set_reals(&[phi_t], &[f64::NAN])),
        ),
        (
            "unknown vr",
            "fmi2GetReal",
            Box::new(|i| i.get_reals(&[fmu().md.unused_vr()]).0),
        ),
        ("h < 0", "fmi2DoStep", Box::new(|i| i.do_step(DT, -1.0))),
        (
            "illegal state",
            "fmi2EnterInitializationMode",
            Box::new(|i| i.enter_init()),
        ),
    ];
    for (id, fname, call) in bad {
        let i = Inst::try_new(id, true).unwrap();
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), OK);
        assert_eq!(step_paper(&i, 0.0), OK);
        i.take_log();
        let rc = call(&i);
        let problems: Vec<LogLine> = i.take_log().into_iter().filter(|l| l.status != OK).collect();
        cat.check(id, rc, &[ERROR], &problems, fname, &[]);
    }
    cat.finish();
}

// ---------------------------------------------------------------------------------------------
// 1k. Calls made slow on purpose (issue 13, item 4): parameters, inputs and input derivatives a
// host sets directly, then one long or busy step. Each call is either done within the timing
// guard of `Inst` (CALL_TIME_LIMIT, checked by `finish`) or refused with one line that names
// fmi2DoStep and says what to do; never a silent multi-second computation.

#[test]
fn calls_made_slow_on_purpose() {
    let mut cat = Category::new("slow calls");
    // A light tool with a natural frequency just below MAX_OMEGA_N = 1e5 rad/s: with M_b = 1 kg
    // and I_b = 0.1 kg m^2, M_eq = 0.1045 kg m^2 and alpha r_i = 0.004466 m^2/rad, so
    // omega_n = sqrt(K_b alpha r_i / M_eq) = 0.95e5 rad/s at K_b = 2.11e11 N/m.
    let fast: &'static [(&'static str, f64)] = &[("M_b", 1.0), ("I_b", 0.1), ("K_b", 2.11e11)];
    let fast_damped: &'static [(&'static str, f64)] = &[("M_b", 1.0), ("I_b", 0.1), ("K_b", 2.11e11), ("D_b", 1e12)];
    type Params = &'static [(&'static str, f64)];
    let cases: [(&str, Params, f64, bool); 7] = [
        ("fastest tool, one step of 100 s", fast, 100.0, false),
        ("fastest tool, one step of 0.1 s", fast, 0.1, true),
        ("Table 2, held loads, one step of 1e4 s", &[], 1e4, false),
        ("Table 2, one step of 1e5 s", &[], 1e5, false),
        ("K_b = 1e-300, one step of 1e6 s", &[("K_b", 1e-300)], 1e6, true),
        ("D_b = 1e12, one step of 100 s", &[("D_b", 1e12)], 100.0, true),
        ("fastest tool, D_b = 1e12, step 1 s", fast_damped, 1.0, true),
    ];
    for (id, params, h, must_run) in cases {
        let i = Inst::new(id);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        for (name, v) in params {
            assert_eq!(i.set_real(name, *v), OK, "{id}: {name}");
        }
        // Loads above the activation torque: the tool keeps switching.
        assert_eq!(i.set_real("T_b", 9e3), OK);
        assert_eq!(i.exit_init(), OK, "{id}: {:?}", i.log());
        let rc = i.do_step(0.0, h);
        let log = i.take_log();
        let words = [w(&["shorter steps", "steps of at most"])];
        if must_run {
            cat.check(id, rc, &[OK], &log, "fmi2DoStep", &[]);
        } else {
            cat.check(id, rc, &[ERROR], &log, "fmi2DoStep", &words);
        }
        // Input derivatives of absurd size on the fastest tool: 1 s steps stay bounded.
        let j = Inst::new(id);
        assert_eq!(j.setup(0.0, None), OK);
        assert_eq!(j.enter_init(), OK);
        for (name, v) in fast {
            assert_eq!(j.set_real(name, *v), OK);
        }
        assert_eq!(j.exit_init(), OK);
        let vrs = [fmu().md.vr("Phi_t"), fmu().md.vr("T_b")];
        for (k, d) in [1e12, -1e12, 1e9].into_iter().enumerate() {
            let (orders, values) = ([1, 2], [d, d]);
            let rc = timed("fmi2SetRealInputDerivatives", || unsafe {
                (fmu().f.set_real_input_derivatives)(j.c, vrs.as_ptr(), 2, orders.as_ptr(), values.as_ptr())
            });
            assert_eq!(rc, OK);
            let rc = j.do_step(k as f64 * 1e-3, 1e-3);
            let log = j.take_log();
            cat.check(
                &format!("{id}: derivatives {d:e}"),
                rc,
                &[OK, ERROR],
                &log,
                "fmi2DoStep",
                &[],
            );
            if rc != OK {
                break;
            }
        }
    }
    cat.finish();
}
