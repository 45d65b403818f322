//! An instance driven to a state of the FMI 2.0 Co-Simulation state machine (FMI 2.0.4
//! s.4.2.4, `fmi2_table`), and the check, by calls legal in exactly one state, that it is there.

use crate::c_api::{ERROR, FATAL, OK, Status, TERMINATED};
use crate::fmi2_table::St::{self, *};
use crate::fmu::Fmu;
use crate::inst::{DT, Inst};
use std::ffi::{CStr, c_int, c_void};
use std::ptr::null_mut;

/// An instance in a state, the communication time it is at, and an FMU state taken from it at its
/// last legal state (for the calls that need one).
pub struct Case {
    pub inst: Inst,
    pub t: f64,
    pub snapshot: *mut c_void,
}

pub fn snapshot(i: &Inst) -> *mut c_void {
    let mut s = null_mut();
    // SAFETY: a live instance and a valid out pointer.
    let rc = i.call("fmi2GetFMUstate", |f, c| unsafe { (f.get_fmu_state)(c, &mut s) });
    assert_eq!(rc, OK, "fmi2GetFMUstate: {:?}", i.log());
    assert!(!s.is_null());
    s
}

/// The debug-build-only panic trigger of the layer: SetDebugLogging with this category panics
/// inside the export (`TEST_PANIC_CATEGORY` of the layer's logging). Release builds do not have it.
pub const PANIC_CATEGORY: &CStr = c"fmi2-test-panic";

pub fn trigger_panic(i: &Inst) -> Status {
    let cats = [PANIC_CATEGORY.as_ptr()];
    // SAFETY: one valid category string.
    i.call("fmi2SetDebugLogging", |f, c| unsafe {
        (f.set_debug_logging)(c, 1, 1, cats.as_ptr())
    })
}

impl Fmu {
    /// An instance (debug logging off) driven to `state` by the host's ordinary calls, its log
    /// emptied; `None` for the states a synchronous FMU has no path to. stepInProgress and
    /// stepCanceled follow only an fmi2Pending of fmi2DoStep, which a synchronous slave never
    /// returns; stepFailed only an fmi2Discard, which these FMUs never return (every failure of a
    /// step is fmi2Error, checked by the categories of bad calls).
    pub fn reach(&'static self, state: St, name: &str) -> Option<Case> {
        if matches!(state, StepInProgress | StepCanceled | StepFailed) {
            return None;
        }
        let inst = self.inst(name);
        let mut t = 0.0;
        if state != Instantiated {
            assert_eq!(inst.setup(0.0, None), OK);
            assert_eq!(inst.enter_init(), OK);
        }
        if !matches!(state, Instantiated | InitializationMode) {
            assert_eq!(inst.exit_init(), OK, "{name}: {:?}", inst.log());
            assert_eq!(inst.step_from(0.0), OK, "{name}: {:?}", inst.log());
            t = DT;
        }
        let snap = snapshot(&inst);
        match state {
            Terminated => assert_eq!(inst.terminate(), OK),
            // An illegal call (EnterInitializationMode in stepComplete) is answered with
            // fmi2Error, which puts the instance into the error state (FMI 2.0 s.2.1.3).
            Error => assert_eq!(inst.enter_init(), ERROR),
            Fatal => assert_eq!(trigger_panic(&inst), FATAL, "the debug panic trigger: {:?}", inst.log()),
            _ => {}
        }
        inst.take_log();
        Some(Case {
            inst,
            t,
            snapshot: snap,
        })
    }

    /// [`Fmu::reach`], for a state the FMU can reach.
    pub fn at(&'static self, state: St, name: &str) -> Case {
        self.reach(state, name)
            .unwrap_or_else(|| panic!("{name}: cannot reach {state:?}"))
    }
}

/// Checks, by calls legal in exactly the expected state, that the instance is there.
/// Destructive: the last thing done with a case.
pub fn assert_in_state(case: &Case, expected: St, ctx: &str) {
    let f = &case.inst.fmu.f;
    let (c, t) = (case.inst.c, case.t);
    let mut b: c_int = 0;
    let log = || format!("{ctx}: log {:?}", case.inst.log());
    // SAFETY: a live instance (or a fatal one, which must refuse everything) and valid pointers.
    unsafe {
        match expected {
            Instantiated => assert_eq!((f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK, "{}", log()),
            InitializationMode => assert_eq!((f.exit_initialization_mode)(c), OK, "{}", log()),
            // fmi2DoStep is legal only in stepComplete.
            StepComplete => assert_eq!((f.do_step)(c, t, DT, 1), OK, "expected stepComplete at {t}: {}", log()),
            Terminated => {
                assert_eq!((f.get_boolean_status)(c, TERMINATED, &mut b), OK, "{}", log());
                assert_eq!((f.do_step)(c, t, DT, 1), ERROR, "{}", log());
            }
            Error => {
                // error: the status functions and fmi2DoStep are forbidden, fmi2Reset recovers.
                assert_eq!((f.get_boolean_status)(c, TERMINATED, &mut b), ERROR, "{}", log());
                assert_eq!((f.do_step)(c, t, DT, 1), ERROR, "{}", log());
                assert_eq!((f.reset)(c), OK, "{}", log());
                assert_eq!((f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK, "{}", log());
            }
            Fatal => {
                // fatal: nothing is allowed any more; nothing may succeed.
                assert_ne!((f.do_step)(c, t, DT, 1), OK, "{}", log());
                assert_ne!((f.reset)(c), OK, "{}", log());
                assert_ne!((f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK, "{}", log());
            }
            StepInProgress | StepFailed | StepCanceled => unreachable!("{ctx}: {expected:?} is not reached"),
        }
    }
}
