//! One FMU instance: the FMI 2.0 Co-Simulation state machine, the time bookkeeping, logging
//! through the importer's logger, and FMU-state snapshots with their byte layout.
//!
//! Everything here is safe Rust: `exports` turns the C arguments into references and slices
//! first. Each method that an fmi2 function maps to checks the lifecycle state, its arguments
//! and the variables, and on failure logs one line that names the function (and the variable
//! and value where there is one), moves the instance to the state the standard prescribes and
//! returns the status to hand back.

use super::FmuModel;
use super::ffi::{Logger, fmi2CallbackFunctions, fmi2Status};
use super::variables::{Causality, Initial, LOG_CATEGORIES, VarType, Variability, Variable, find};
use super::xml::fnv1a64;
use std::collections::HashMap;
use std::ffi::{CStr, CString};
use std::fmt::Display;

/// The states of the FMI 2.0 Co-Simulation state machine (section 4.2.4 of the standard).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum LifeState {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    /// Only with asynchronous steps, which this layer never runs.
    StepInProgress = 3,
    /// Only after fmi2Discard from fmi2DoStep, which this layer never returns.
    StepFailed = 4,
    /// Only after fmi2CancelStep, which is never legal here (no step is ever in progress).
    StepCanceled = 5,
    Terminated = 6,
    Error = 7,
    Fatal = 8,
}

impl LifeState {
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }

    pub const fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "instantiated",
            Self::InitializationMode => "initializationMode",
            Self::StepComplete => "stepComplete",
            Self::StepInProgress => "stepInProgress",
            Self::StepFailed => "stepFailed",
            Self::StepCanceled => "stepCanceled",
            Self::Terminated => "terminated",
            Self::Error => "error",
            Self::Fatal => "fatal",
        }
    }

    fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            0 => Self::Instantiated,
            1 => Self::InitializationMode,
            2 => Self::StepComplete,
            3 => Self::StepInProgress,
            4 => Self::StepFailed,
            5 => Self::StepCanceled,
            6 => Self::Terminated,
            7 => Self::Error,
            8 => Self::Fatal,
            _ => return None,
        })
    }
}

/// The states in which each function may be called, from the state table of the FMI 2.0
/// standard (Co-Simulation, section 4.2.4). fmi2GetTypesPlatform, fmi2GetVersion and
/// fmi2Instantiate take no instance.
pub mod allowed {
    use super::LifeState::*;

    const I: u16 = Instantiated.bit();
    const IM: u16 = InitializationMode.bit();
    const SC: u16 = StepComplete.bit();
    const SIP: u16 = StepInProgress.bit();
    const SF: u16 = StepFailed.bit();
    const SCA: u16 = StepCanceled.bit();
    const T: u16 = Terminated.bit();
    const E: u16 = Error.bit();

    pub const SET_DEBUG_LOGGING: u16 = I | IM | SC | SIP | SF | SCA | T | E;
    pub const FREE_INSTANCE: u16 = I | IM | SC | SF | SCA | T | E;
    pub const SETUP_EXPERIMENT: u16 = I;
    pub const ENTER_INITIALIZATION_MODE: u16 = I;
    pub const EXIT_INITIALIZATION_MODE: u16 = IM;
    pub const TERMINATE: u16 = SC | SF;
    pub const RESET: u16 = I | IM | SC | SF | SCA | T | E;
    pub const GET: u16 = IM | SC | SF | SCA | T | E;
    pub const SET: u16 = I | IM | SC;
    pub const FMU_STATE: u16 = I | IM | SC | SF | SCA | T | E;
    pub const GET_DIRECTIONAL_DERIVATIVE: u16 = IM | SC | SF | SCA | T | E;
    pub const SET_REAL_INPUT_DERIVATIVES: u16 = I | IM | SC;
    pub const GET_REAL_OUTPUT_DERIVATIVES: u16 = SC | SF | SCA | T | E;
    pub const DO_STEP: u16 = SC;
    pub const CANCEL_STEP: u16 = SIP;
    pub const GET_STATUS: u16 = SC | SIP | SF | T;
}

/// Log categories, in the order of [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    All = 5,
}

const CATEGORY_NAMES: [&CStr; 6] = [
    c"logEvents",
    c"logStatusWarning",
    c"logStatusDiscard",
    c"logStatusError",
    c"logStatusFatal",
    c"logAll",
];
const ALL_CATEGORIES: u8 = 0b11_1111;
/// Debug builds only: fmi2SetDebugLogging with this category panics inside the instance, so that
/// tests/fmi_hostile.rs can check that a panic becomes fmi2Fatal with a log line and never
/// reaches the host (issue 4). In release builds the category is unknown (fmi2Error).
#[cfg(debug_assertions)]
pub const TEST_PANIC_CATEGORY: &str = "asst-test-panic";
/// Messages about failed calls are delivered even when debug logging is off.
const STATUS_CATEGORIES: u8 = 0b01_1110;

/// The status a failed call returns; the failure has been logged and the state updated.
pub type Fail = fmi2Status;

/// Time bookkeeping. With a constant step the time is anchor + n h (no accumulated rounding);
/// a master's `currentCommunicationPoint` is accepted within a tolerance of it (pitfall 6).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clock {
    start: f64,
    stop: Option<f64>,
    now: f64,
    anchor: f64,
    h: f64,
    n: u64,
}

impl Clock {
    fn new(start: f64) -> Self {
        Self {
            start,
            stop: None,
            now: start,
            anchor: start,
            h: 0.0,
            n: 0,
        }
    }

    /// Tolerance on communication times near t: rounding noise of a master that sums its steps
    /// or multiplies them (far below any step a master would take).
    fn tol(t: f64) -> f64 {
        1e-9 * t.abs().max(1.0)
    }

    /// The end of a step (tc, h), or why it is refused. Nothing changes until [`Clock::commit`].
    fn plan(&self, tc: f64, h: f64) -> Result<(f64, f64, u64), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communicationStepSize = {h} is not a finite positive number"));
        }
        if !tc.is_finite() || (tc - self.now).abs() > Self::tol(self.now) {
            return Err(format!(
                "currentCommunicationPoint = {tc:?} does not match the time of the FMU, {:?}",
                self.now
            ));
        }
        let (anchor, hh, n) = if self.n > 0 && (h - self.h).abs() <= 1e-12 * self.h {
            (self.anchor, self.h, self.n + 1)
        } else {
            (self.now, h, 1)
        };
        let mut end = anchor + n as f64 * hh;
        if let Some(stop) = self.stop {
            if end > stop + Self::tol(stop) {
                return Err(format!(
                    "the step from {tc:?} by {h:?} ends at {end:?}, past the stop time {stop:?}"
                ));
            }
            if (end - stop).abs() <= Self::tol(stop) {
                end = stop;
            }
        }
        if end <= self.now {
            return Err(format!(
                "communicationStepSize = {h:?} is too small to advance the time {tc:?}"
            ));
        }
        Ok((end, hh, n))
    }

    /// Why a clock read from a serialized FMU state could not have been written by this layer,
    /// if it could not: the time must lie between start and stop, and with a repeated step it
    /// must be its anchor plus n steps (so that the next step of h ends at now + h, not at some
    /// far-off time an absurd anchor would give: issue 13).
    fn check(&self) -> Result<(), String> {
        let Self {
            start,
            stop,
            now,
            anchor,
            h,
            n,
        } = *self;
        if now < start {
            return Err(format!("FMU state: time {now:?} before the start time {start:?}"));
        }
        if let Some(stop) = stop
            && (stop < start || now > stop + Self::tol(stop))
        {
            return Err(format!(
                "FMU state: time {now:?} outside [start, stop] = [{start:?}, {stop:?}]"
            ));
        }
        if n == 0 {
            if now != start || anchor != start || h != 0.0 {
                return Err(format!(
                    "FMU state: no step taken, yet time {now:?}, anchor {anchor:?} and step {h:?} \
                     are not the start {start:?}, {start:?} and 0"
                ));
            }
            return Ok(());
        }
        if h <= 0.0 || anchor < start || (anchor + n as f64 * h - now).abs() > Self::tol(now) {
            return Err(format!(
                "FMU state: time {now:?} is not anchor {anchor:?} + {n} steps of {h:?} s"
            ));
        }
        Ok(())
    }

    fn commit(&mut self, plan: (f64, f64, u64)) {
        let (end, h, n) = plan;
        if n == 1 {
            self.anchor = self.now;
        }
        self.h = h;
        self.n = n;
        self.now = end;
    }
}

/// An FMU state (fmi2GetFMUstate): everything needed to continue identically.
#[derive(Clone)]
struct Snapshot<M> {
    life: LifeState,
    clock: Clock,
    model: M,
}

/// One instance of an FMU of model `M`. No globals: instances are independent.
pub struct Instance<M: FmuModel> {
    name: CString,
    logger: Logger,
    categories: u8,
    life: LifeState,
    clock: Clock,
    model: M,
    /// FMU states handed out, by the handle the importer holds (the address of the box, stable
    /// while it lives here). A handle not in this map is not ours, or freed.
    states: HashMap<usize, Box<Snapshot<M>>>,
    /// Table index + 1 by value reference (0: none), for references below its length.
    by_vr: Vec<u16>,
}

/// A direct lookup of value references below 4096 (the table's binary search above).
fn vr_index(vars: &[Variable]) -> Vec<u16> {
    let top = vars.iter().map(|v| v.vr).max().map_or(0, |m| m as usize + 1);
    if top > 4096 || vars.len() >= u16::MAX as usize {
        return Vec::new();
    }
    let mut idx = vec![0u16; top];
    for (i, v) in vars.iter().enumerate() {
        idx[v.vr as usize] = i as u16 + 1;
    }
    idx
}

fn var_kind(v: &Variable) -> &'static str {
    v.ty.xml()
}

impl<M: FmuModel> Instance<M> {
    /// fmi2Instantiate. `None` (and a log line where there is a logger) when an argument is bad.
    pub fn instantiate(
        name: Option<&str>,
        fmu_type: i32,
        guid: Option<&str>,
        functions: Option<&fmi2CallbackFunctions>,
        logging_on: bool,
    ) -> Option<Box<Self>> {
        const F: &str = "fmi2Instantiate";
        let logger = functions.and_then(Logger::new)?;
        let shown = CString::new(name.unwrap_or("").replace('\0', "?")).unwrap_or_default();
        let refuse = |msg: String| {
            logger.log(
                &shown,
                fmi2Status::fmi2Error,
                CATEGORY_NAMES[Category::Error as usize],
                &format!("{F}: {msg}"),
            );
            None
        };
        let name = match name {
            None => return refuse("instanceName is NULL or not UTF-8".into()),
            Some("") => return refuse("instanceName is empty".into()),
            Some(n) => n,
        };
        if fmu_type != super::ffi::fmi2CoSimulation {
            return refuse(format!(
                "fmuType = {fmu_type}: this FMU supports only Co-Simulation (fmi2CoSimulation = 1)"
            ));
        }
        match guid {
            Some(g) if g == M::GUID => {}
            Some(g) => return refuse(format!("GUID {g:?} does not match this binary's GUID {:?}", M::GUID)),
            None => return refuse("fmuGUID is NULL".into()),
        }
        let mut model = M::new();
        model.setup(M::INFO.default_start);
        let inst = Box::new(Self {
            name: CString::new(name).unwrap_or_default(),
            logger,
            categories: if logging_on { ALL_CATEGORIES } else { STATUS_CATEGORIES },
            life: LifeState::Instantiated,
            clock: Clock::new(M::INFO.default_start),
            model,
            states: HashMap::new(),
            by_vr: vr_index(M::INFO.variables),
        });
        inst.trace(|| format!("{F}: instance {name:?} of {} created", M::INFO.model_name));
        Some(inst)
    }

    pub fn life(&self) -> LifeState {
        self.life
    }

    pub fn time(&self) -> f64 {
        self.clock.now
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    fn enabled(&self, c: Category) -> bool {
        self.categories & (1 << c as u8) != 0
    }

    fn log(&self, status: fmi2Status, c: Category, msg: &str) {
        if self.enabled(c) {
            self.logger.log(&self.name, status, CATEGORY_NAMES[c as usize], msg);
        }
    }

    /// A line of the call trace (logAll); the text is only built when it is logged.
    fn trace(&self, msg: impl FnOnce() -> String) {
        if self.enabled(Category::All) {
            self.logger.log(
                &self.name,
                fmi2Status::fmi2OK,
                CATEGORY_NAMES[Category::All as usize],
                &msg(),
            );
        }
    }

    /// Logs an error of function `f` and moves to the error state (fatal stays fatal).
    fn fail(&mut self, f: &str, msg: impl Display) -> Fail {
        self.log(fmi2Status::fmi2Error, Category::Error, &format!("{f}: {msg}"));
        if self.life != LifeState::Fatal {
            self.life = LifeState::Error;
        }
        fmi2Status::fmi2Error
    }

    /// A bad argument of `f` found by the C shim: logged, error state.
    pub fn reject(&mut self, f: &str, msg: &str) -> Fail {
        self.fail(f, msg)
    }

    fn discard(&self, f: &str, msg: impl Display) -> Fail {
        self.log(fmi2Status::fmi2Discard, Category::Discard, &format!("{f}: {msg}"));
        fmi2Status::fmi2Discard
    }

    /// An internal panic was caught at the C boundary: the instance is lost.
    pub fn on_panic(&mut self, f: &str, what: &str) -> fmi2Status {
        self.life = LifeState::Fatal;
        self.log(
            fmi2Status::fmi2Fatal,
            Category::Fatal,
            &format!("{f}: internal error (panic: {what}); the instance can only be freed"),
        );
        fmi2Status::fmi2Fatal
    }

    /// Checks that `f` may be called in the current state.
    pub fn allow(&mut self, f: &str, mask: u16) -> Result<(), Fail> {
        if self.life.bit() & mask != 0 {
            return Ok(());
        }
        if self.life == LifeState::Fatal {
            self.log(
                fmi2Status::fmi2Error,
                Category::Error,
                &format!("{f}: illegal call, the instance is in state fatal"),
            );
            return Err(fmi2Status::fmi2Error);
        }
        let life = self.life.name();
        Err(self.fail(f, format_args!("illegal call in state {life}")))
    }

    fn var(&mut self, f: &str, vr: u32, ty: VarType) -> Result<&'static Variable, Fail> {
        let vars = M::INFO.variables;
        let found = match self.by_vr.get(vr as usize) {
            Some(&i) => i.checked_sub(1).map(usize::from),
            None if self.by_vr.is_empty() => find(vars, vr),
            None => None,
        };
        match found {
            None => Err(self.fail(f, format_args!("unknown value reference {vr}"))),
            Some(i) if vars[i].ty != ty => {
                let v = &vars[i];
                Err(self.fail(
                    f,
                    format_args!(
                        "value reference {vr} is {} of type {}, not {}",
                        v.name,
                        var_kind(v),
                        ty.xml()
                    ),
                ))
            }
            Some(i) => Ok(&vars[i]),
        }
    }

    fn both<A, B>(&mut self, f: &str, a: Option<A>, b: Option<B>) -> Result<(A, B), Fail> {
        match (a, b) {
            (Some(a), Some(b)) => Ok((a, b)),
            _ => Err(self.fail(f, "vr[] or value[] is NULL with nvr > 0")),
        }
    }

    /// fmi2SetDebugLogging. `categories` is `None` for a NULL array with n > 0; an entry is
    /// `None` for a NULL or non-UTF-8 name.
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&str>]>) -> Result<(), Fail> {
        const F: &str = "fmi2SetDebugLogging";
        self.allow(F, allowed::SET_DEBUG_LOGGING)?;
        let Some(categories) = categories else {
            return Err(self.fail(F, "categories[] is NULL with nCategories > 0"));
        };
        if categories.is_empty() {
            self.categories = if on { ALL_CATEGORIES } else { STATUS_CATEGORIES };
            return Ok(());
        }
        #[cfg(debug_assertions)]
        if categories.contains(&Some(TEST_PANIC_CATEGORY)) {
            panic!("test-only panic path (debug builds): log category {TEST_PANIC_CATEGORY}");
        }
        let mut bits = 0u8;
        for c in categories {
            match c.and_then(|c| LOG_CATEGORIES.iter().position(|(n, _)| *n == c)) {
                Some(i) if i == Category::All as usize => bits |= ALL_CATEGORIES,
                Some(i) => bits |= 1 << i,
                None => {
                    let known: Vec<_> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(self.fail(
                        F,
                        format_args!(
                            "unknown log category {:?} (known: {})",
                            c.unwrap_or("NULL"),
                            known.join(", ")
                        ),
                    ));
                }
            }
        }
        if on {
            self.categories |= bits;
        } else {
            self.categories &= !bits;
        }
        Ok(())
    }

    pub fn setup_experiment(&mut self, start: f64, stop_defined: bool, stop: f64) -> Result<(), Fail> {
        const F: &str = "fmi2SetupExperiment";
        self.allow(F, allowed::SETUP_EXPERIMENT)?;
        if !start.is_finite() {
            return Err(self.fail(F, format_args!("startTime = {start} is not finite")));
        }
        if stop_defined && !(stop.is_finite() && stop >= start) {
            return Err(self.fail(
                F,
                format_args!("stopTime = {stop} is not a finite time >= startTime = {start}"),
            ));
        }
        self.clock = Clock::new(start);
        self.clock.stop = stop_defined.then_some(stop);
        self.model.setup(start);
        self.trace(|| format!("{F}: startTime = {start}, stopTime = {:?}", self.clock.stop));
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Fail> {
        self.allow("fmi2EnterInitializationMode", allowed::ENTER_INITIALIZATION_MODE)?;
        self.life = LifeState::InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Fail> {
        const F: &str = "fmi2ExitInitializationMode";
        self.allow(F, allowed::EXIT_INITIALIZATION_MODE)?;
        if let Err(m) = self.model.exit_initialization() {
            return Err(self.fail(F, m));
        }
        self.life = LifeState::StepComplete;
        self.trace(|| format!("{F}: initialized at t = {:?}", self.clock.now));
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), Fail> {
        self.allow("fmi2Terminate", allowed::TERMINATE)?;
        self.life = LifeState::Terminated;
        Ok(())
    }

    /// fmi2Reset: back to the state just after fmi2Instantiate (FMU states stay valid).
    pub fn reset(&mut self) -> Result<(), Fail> {
        self.allow("fmi2Reset", allowed::RESET)?;
        self.model = M::new();
        self.model.setup(M::INFO.default_start);
        self.clock = Clock::new(M::INFO.default_start);
        self.life = LifeState::Instantiated;
        Ok(())
    }

    pub fn get_real(&mut self, vrs: Option<&[u32]>, out: Option<&mut [f64]>) -> Result<(), Fail> {
        const F: &str = "fmi2GetReal";
        self.allow(F, allowed::GET)?;
        let (vrs, out) = self.both(F, vrs, out)?;
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let var = self.var(F, vr, VarType::Real)?;
            match self.model.get_real(var) {
                Ok(v) if v.is_finite() => *slot = v,
                Ok(v) => return Err(self.fail(F, format_args!("{} = {v} is not finite", var.name))),
                Err(m) => return Err(self.fail(F, format_args!("{}: {m}", var.name))),
            }
        }
        Ok(())
    }

    pub fn get_integer(&mut self, vrs: Option<&[u32]>, out: Option<&mut [i32]>) -> Result<(), Fail> {
        const F: &str = "fmi2GetInteger";
        self.allow(F, allowed::GET)?;
        let (vrs, out) = self.both(F, vrs, out)?;
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let var = self.var(F, vr, VarType::Integer)?;
            match self.model.get_integer(var) {
                Ok(v) => *slot = v,
                Err(m) => return Err(self.fail(F, format_args!("{}: {m}", var.name))),
            }
        }
        Ok(())
    }

    /// fmi2GetBoolean / fmi2GetString / fmi2SetBoolean / fmi2SetString: the layer's models have
    /// no such variables, so any value reference is unknown (or of another type).
    pub fn no_variables_of_type(
        &mut self,
        f: &str,
        mask: u16,
        vrs: Option<&[u32]>,
        values_ok: bool,
    ) -> Result<(), Fail> {
        self.allow(f, mask)?;
        let Some(vrs) = vrs.filter(|_| values_ok) else {
            return Err(self.fail(f, "vr[] or value[] is NULL with nvr > 0"));
        };
        if let Some(&vr) = vrs.first() {
            let vars = M::INFO.variables;
            return Err(match find(vars, vr) {
                Some(i) => {
                    let v = &vars[i];
                    self.fail(
                        f,
                        format_args!("value reference {vr} is {} of type {}", v.name, var_kind(v)),
                    )
                }
                None => self.fail(f, format_args!("unknown value reference {vr}")),
            });
        }
        Ok(())
    }

    /// Whether a variable may be set now: conditions 1, 3 and 6 of the Co-Simulation state
    /// table of FMI 2.0 (section 4.2.4). Instantiated: variability != constant with initial =
    /// exact or approx; initialization mode: those with initial = exact, and inputs;
    /// stepComplete: inputs and tunable parameters (fixed parameters are fixed from then on).
    /// One leniency: inputs are accepted in the instantiated state too (the standard leaves
    /// them out because they have no initial attribute; FMPy sets input start values there).
    fn settable(&mut self, f: &str, var: &Variable) -> Result<(), Fail> {
        let exact_or_approx = matches!(var.initial, Some(Initial::Exact | Initial::Approx));
        let ok = var.variability != Variability::Constant
            && match self.life {
                LifeState::Instantiated => exact_or_approx || var.causality == Causality::Input,
                LifeState::InitializationMode => {
                    var.initial == Some(Initial::Exact) || var.causality == Causality::Input
                }
                LifeState::StepComplete => {
                    var.causality == Causality::Input
                        || (var.causality == Causality::Parameter && var.variability == Variability::Tunable)
                }
                _ => false,
            };
        if ok {
            return Ok(());
        }
        let life = self.life.name();
        Err(self.fail(
            f,
            format_args!(
                "{} ({} {}) cannot be set in state {life}",
                var.name,
                var.variability.xml(),
                var.causality.xml()
            ),
        ))
    }

    pub fn set_real(&mut self, vrs: Option<&[u32]>, values: Option<&[f64]>) -> Result<(), Fail> {
        const F: &str = "fmi2SetReal";
        self.allow(F, allowed::SET)?;
        let (vrs, values) = self.both(F, vrs, values)?;
        for (&vr, &v) in vrs.iter().zip(values) {
            let var = self.var(F, vr, VarType::Real)?;
            self.settable(F, var)?;
            if !v.is_finite() {
                return Err(self.fail(F, format_args!("{} = {v} is not a finite number", var.name)));
            }
            if var.min.is_some_and(|lo| v < lo) || var.max.is_some_and(|hi| v > hi) {
                let (lo, hi) = (var.min.unwrap_or(f64::NEG_INFINITY), var.max.unwrap_or(f64::INFINITY));
                return Err(self.fail(F, format_args!("{} = {v:?} is outside [{lo:?}, {hi:?}]", var.name)));
            }
            if let Err(m) = self.model.set_real(var, v) {
                return Err(self.fail(F, format_args!("{} = {v:?}: {m}", var.name)));
            }
        }
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: Option<&[u32]>, values: Option<&[i32]>) -> Result<(), Fail> {
        const F: &str = "fmi2SetInteger";
        self.allow(F, allowed::SET)?;
        let (vrs, values) = self.both(F, vrs, values)?;
        for (&vr, &v) in vrs.iter().zip(values) {
            let var = self.var(F, vr, VarType::Integer)?;
            self.settable(F, var)?;
            if let Err(m) = self.model.set_integer(var, v) {
                return Err(self.fail(F, format_args!("{} = {v}: {m}", var.name)));
            }
        }
        Ok(())
    }

    pub fn set_real_input_derivatives(
        &mut self,
        vrs: Option<&[u32]>,
        orders: Option<&[i32]>,
        values: Option<&[f64]>,
    ) -> Result<(), Fail> {
        const F: &str = "fmi2SetRealInputDerivatives";
        self.allow(F, allowed::SET_REAL_INPUT_DERIVATIVES)?;
        let (vrs, orders) = self.both(F, vrs, orders)?;
        let (vrs, values) = self.both(F, Some(vrs), values)?;
        for ((&vr, &order), &v) in vrs.iter().zip(orders).zip(values) {
            let var = self.var(F, vr, VarType::Real)?;
            if var.causality != Causality::Input {
                return Err(self.fail(F, format_args!("{} is not an input", var.name)));
            }
            if !v.is_finite() {
                return Err(self.fail(
                    F,
                    format_args!("derivative of order {order} of {} = {v} is not finite", var.name),
                ));
            }
            if let Err(m) = self.model.set_input_derivative(var, order, v) {
                return Err(self.fail(F, format_args!("{}, order {order}, value {v:?}: {m}", var.name)));
            }
        }
        Ok(())
    }

    pub fn get_real_output_derivatives(
        &mut self,
        vrs: Option<&[u32]>,
        orders: Option<&[i32]>,
        out: Option<&mut [f64]>,
    ) -> Result<(), Fail> {
        const F: &str = "fmi2GetRealOutputDerivatives";
        self.allow(F, allowed::GET_REAL_OUTPUT_DERIVATIVES)?;
        let (vrs, orders) = self.both(F, vrs, orders)?;
        let (vrs, out) = self.both(F, Some(vrs), out)?;
        for ((&vr, &order), slot) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let var = self.var(F, vr, VarType::Real)?;
            if var.causality != Causality::Output {
                return Err(self.fail(F, format_args!("{} is not an output", var.name)));
            }
            match self.model.output_derivative(var, order) {
                Ok(v) if v.is_finite() => *slot = v,
                Ok(v) => return Err(self.fail(F, format_args!("derivative of {} = {v} is not finite", var.name))),
                Err(m) => return Err(self.fail(F, format_args!("{}, order {order}: {m}", var.name))),
            }
        }
        Ok(())
    }

    pub fn get_directional_derivative(&mut self) -> Result<(), Fail> {
        const F: &str = "fmi2GetDirectionalDerivative";
        self.allow(F, allowed::GET_DIRECTIONAL_DERIVATIVE)?;
        Err(self.fail(F, "not provided (providesDirectionalDerivative = false)"))
    }

    pub fn do_step(&mut self, tc: f64, h: f64) -> Result<(), Fail> {
        const F: &str = "fmi2DoStep";
        self.allow(F, allowed::DO_STEP)?;
        let plan = match self.clock.plan(tc, h) {
            Ok(p) => p,
            Err(m) => return Err(self.fail(F, m)),
        };
        let result = self.model.do_step(self.clock.now, plan.0);
        self.log_events();
        match result {
            Ok(()) => {
                self.clock.commit(plan);
                Ok(())
            }
            Err(m) => {
                let now = self.clock.now;
                Err(self.fail(F, format_args!("step from t = {now:?} to {:?} failed: {m}", plan.0)))
            }
        }
    }

    fn log_events(&mut self) {
        let on = self.enabled(Category::Events);
        let Self {
            model, logger, name, ..
        } = self;
        model.drain_events(&mut |e| {
            if on {
                logger.log(
                    name,
                    fmi2Status::fmi2OK,
                    CATEGORY_NAMES[Category::Events as usize],
                    &e.to_string(),
                );
            }
        });
    }

    pub fn cancel_step(&mut self) -> Result<(), Fail> {
        self.allow("fmi2CancelStep", allowed::CANCEL_STEP)
    }

    /// fmi2GetStatus: no step is ever pending, so there is no status to report.
    pub fn get_status(&mut self, f: &str, kind: i32, has_value: bool) -> Result<(), Fail> {
        self.allow(f, allowed::GET_STATUS)?;
        if !has_value {
            return Err(self.fail(f, "value is NULL"));
        }
        if !(0..=3).contains(&kind) {
            return Err(self.fail(f, format_args!("unknown fmi2StatusKind {kind}")));
        }
        Err(self.discard(
            f,
            format_args!("no status of kind {kind} (steps are never asynchronous)"),
        ))
    }

    /// fmi2GetRealStatus: fmi2LastSuccessfulTime is the current time.
    pub fn get_real_status(&mut self, kind: i32, has_value: bool) -> Result<f64, Fail> {
        const F: &str = "fmi2GetRealStatus";
        if kind == super::ffi::fmi2LastSuccessfulTime && has_value {
            self.allow(F, allowed::GET_STATUS)?;
            return Ok(self.clock.now);
        }
        self.get_status(F, kind, has_value).map(|_| 0.0)
    }

    /// fmi2GetBooleanStatus: fmi2Terminated is false (the FMU never ends a simulation itself).
    pub fn get_boolean_status(&mut self, kind: i32, has_value: bool) -> Result<bool, Fail> {
        const F: &str = "fmi2GetBooleanStatus";
        if kind == super::ffi::fmi2Terminated && has_value {
            self.allow(F, allowed::GET_STATUS)?;
            return Ok(false);
        }
        self.get_status(F, kind, has_value).map(|_| false)
    }

    // ---- FMU state ------------------------------------------------------------------------

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            life: self.life,
            clock: self.clock,
            model: self.model.clone(),
        }
    }

    fn store(&mut self, handle: Option<usize>, snap: Snapshot<M>) -> usize {
        if let Some(h) = handle
            && let Some(slot) = self.states.get_mut(&h)
        {
            **slot = snap;
            return h;
        }
        let b = Box::new(snap);
        let h = &*b as *const Snapshot<M> as usize;
        self.states.insert(h, b);
        h
    }

    fn known_state(&mut self, f: &str, handle: usize) -> Result<(), Fail> {
        if self.states.contains_key(&handle) {
            Ok(())
        } else {
            Err(self.fail(
                f,
                format_args!("FMU state {handle:#x} was not created by this instance, or has been freed"),
            ))
        }
    }

    /// fmi2GetFMUstate: a new state for `None` (NULL on input), else the given one updated.
    pub fn get_fmu_state(&mut self, existing: Option<usize>) -> Result<usize, Fail> {
        const F: &str = "fmi2GetFMUstate";
        self.allow(F, allowed::FMU_STATE)?;
        if let Some(h) = existing {
            self.known_state(F, h)?;
        }
        let snap = self.snapshot();
        Ok(self.store(existing, snap))
    }

    pub fn set_fmu_state(&mut self, handle: usize) -> Result<(), Fail> {
        const F: &str = "fmi2SetFMUstate";
        self.allow(F, allowed::FMU_STATE)?;
        self.known_state(F, handle)?;
        let snap = self.states[&handle].as_ref().clone();
        self.life = snap.life;
        self.clock = snap.clock;
        self.model = snap.model;
        Ok(())
    }

    pub fn free_fmu_state(&mut self, handle: Option<usize>) -> Result<(), Fail> {
        const F: &str = "fmi2FreeFMUstate";
        self.allow(F, allowed::FMU_STATE)?;
        let Some(h) = handle else { return Ok(()) };
        self.known_state(F, h)?;
        self.states.remove(&h);
        Ok(())
    }

    fn serialize(&self, snap: &Snapshot<M>) -> Vec<u8> {
        let mut w = StateWriter::default();
        w.bytes(MAGIC);
        w.u32(FORMAT_VERSION);
        w.u64(fnv1a64(M::GUID.as_bytes(), 0));
        w.u64(0); // total length, patched below
        w.u8(snap.life as u8);
        let c = &snap.clock;
        w.bool(c.stop.is_some());
        w.f64(c.start);
        w.f64(c.stop.unwrap_or(0.0));
        w.f64(c.now);
        w.f64(c.anchor);
        w.f64(c.h);
        w.u64(c.n);
        let at = w.buf.len();
        w.u64(0); // model length, patched below
        snap.model.write_state(&mut w);
        let model_len = (w.buf.len() - at - 8) as u64;
        w.buf[at..at + 8].copy_from_slice(&model_len.to_le_bytes());
        let total = (w.buf.len() + 8) as u64;
        w.buf[20..28].copy_from_slice(&total.to_le_bytes());
        let sum = fnv1a64(&w.buf, 0);
        w.u64(sum);
        w.buf
    }

    fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        if bytes.len() < 36 {
            return Err(format!("{} bytes are too few for an FMU state", bytes.len()));
        }
        let mut r = StateReader::new(bytes);
        if r.take(8)? != MAGIC {
            return Err("not an FMU state of this layer (wrong magic bytes)".into());
        }
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(format!(
                "FMU state format version {version}, this binary reads {FORMAT_VERSION}"
            ));
        }
        if r.u64()? != fnv1a64(M::GUID.as_bytes(), 0) {
            return Err("FMU state of another FMU or version (GUID hash differs)".into());
        }
        let total = r.u64()?;
        if total != bytes.len() as u64 {
            return Err(format!("FMU state says {total} bytes, {} given", bytes.len()));
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        if fnv1a64(body, 0).to_le_bytes() != sum {
            return Err("FMU state checksum mismatch (corrupted bytes)".into());
        }
        let life = LifeState::from_u8(r.u8()?).ok_or("invalid lifecycle state")?;
        if matches!(life, LifeState::Fatal | LifeState::StepInProgress) {
            return Err(format!("an FMU state cannot hold lifecycle state {}", life.name()));
        }
        let stop_defined = r.bool()?;
        let start = r.f64()?;
        let stop = r.f64()?;
        let clock = Clock {
            start,
            stop: stop_defined.then_some(stop),
            now: r.f64()?,
            anchor: r.f64()?,
            h: r.f64()?,
            n: r.u64()?,
        };
        if ![clock.start, stop, clock.now, clock.anchor, clock.h]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err("FMU state holds a non-finite time".into());
        }
        let model_len = r.u64()?;
        let model_end = bytes.len() - 8;
        if r.pos > model_end || model_len != (model_end - r.pos) as u64 {
            return Err("FMU state model section has the wrong length".into());
        }
        clock.check()?;
        if matches!(life, LifeState::Instantiated | LifeState::InitializationMode) && clock.n != 0 {
            return Err(format!("FMU state: {} steps taken in state {}", clock.n, life.name()));
        }
        let mut mr = StateReader::new(&bytes[r.pos..model_end]);
        let model = M::read_state(&mut mr)?;
        mr.finish()?;
        if let Some(t) = model.time()
            && t != clock.now
        {
            return Err(format!(
                "FMU state: the model is at t = {t:?}, its clock at t = {:?}",
                clock.now
            ));
        }
        Ok(Snapshot { life, clock, model })
    }

    pub fn serialized_size(&mut self, handle: usize) -> Result<usize, Fail> {
        const F: &str = "fmi2SerializedFMUstateSize";
        self.allow(F, allowed::FMU_STATE)?;
        self.known_state(F, handle)?;
        Ok(self.serialize(&self.states[&handle]).len())
    }

    pub fn serialize_fmu_state(&mut self, handle: usize, out: Option<&mut [u8]>) -> Result<(), Fail> {
        const F: &str = "fmi2SerializeFMUstate";
        self.allow(F, allowed::FMU_STATE)?;
        self.known_state(F, handle)?;
        let bytes = self.serialize(&self.states[&handle]);
        match out {
            Some(out) if out.len() == bytes.len() => {
                out.copy_from_slice(&bytes);
                Ok(())
            }
            Some(out) => {
                let n = out.len();
                Err(self.fail(F, format_args!("size = {n}, the state needs {} bytes", bytes.len())))
            }
            None => Err(self.fail(F, "serializedState is NULL")),
        }
    }

    /// fmi2DeSerializeFMUstate into a new state (`None`) or over an existing one.
    pub fn deserialize_fmu_state(&mut self, bytes: Option<&[u8]>, existing: Option<usize>) -> Result<usize, Fail> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.allow(F, allowed::FMU_STATE)?;
        let Some(bytes) = bytes else {
            return Err(self.fail(F, "serializedState is NULL"));
        };
        if let Some(h) = existing {
            self.known_state(F, h)?;
        }
        match self.deserialize(bytes) {
            Ok(snap) => Ok(self.store(existing, snap)),
            Err(m) => Err(self.fail(F, m)),
        }
    }
}

const MAGIC: &[u8; 8] = b"FMI2STAT";
/// Version of the byte layout of a serialized FMU state.
pub const FORMAT_VERSION: u32 = 1;

/// Little-endian writer of a serialized FMU state.
#[derive(Default)]
pub struct StateWriter {
    buf: Vec<u8>,
}

impl StateWriter {
    pub fn bytes(&mut self, b: &[u8]) {
        self.buf.extend_from_slice(b);
    }
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    pub fn bool(&mut self, v: bool) {
        self.buf.push(v as u8);
    }
    pub fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.bytes(&v.to_le_bytes());
    }
}

/// Reader of bytes written by [`StateWriter`]: every read checks the length.
pub struct StateReader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, pos: 0 }
    }
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.bytes.len() - self.pos < n {
            return Err("FMU state is truncated".into());
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    pub fn bool(&mut self) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("FMU state holds {b} where a boolean belongs")),
        }
    }
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap_or_default()))
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap_or_default()))
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap_or_default()))
    }
    /// A finite f64.
    pub fn finite(&mut self) -> Result<f64, String> {
        let v = self.f64()?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("FMU state holds the non-finite value {v}"))
        }
    }
    /// Error unless every byte has been read.
    pub fn finish(&self) -> Result<(), String> {
        if self.pos == self.bytes.len() {
            Ok(())
        } else {
            Err(format!("FMU state has {} bytes too many", self.bytes.len() - self.pos))
        }
    }
}
