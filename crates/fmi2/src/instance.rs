//! One FMU instance: the calls of the FMI 2.0 Co-Simulation API on it, on top of its rooms: the
//! state machine (`lifecycle`), the time (`clock`), the log (`logging`) and the FMU states
//! (`fmu_state`).
//!
//! Everything here is safe Rust: `exports` turns the C arguments into references and slices
//! first. Each method that an fmi2 function maps to checks the lifecycle state, its arguments
//! and the variables, and on failure logs one line that names the function (and the variable
//! and value where there is one), moves the instance to the state the standard prescribes and
//! returns the status to hand back.

use crate::clock::Clock;
use crate::ffi::{Logger, fmi2CallbackFunctions, fmi2Status};
use crate::fmu_state::States;
use crate::lifecycle::{LifeState, allowed, not_settable, settable};
use crate::logging::{CATEGORY_NAMES, Category, Log};
use crate::model::{FmuModel, Taken};
use crate::variables::{Causality, Lookup, VarType, Variable, find};
use std::ffi::CString;
use std::fmt::Display;

mod states;

/// The status a failed call returns; the failure has been logged and the state updated.
pub type Fail = fmi2Status;

/// One instance of an FMU of model `M`. No globals: instances are independent.
pub struct Instance<M: FmuModel> {
    log: Log,
    life: LifeState,
    clock: Clock,
    model: M,
    /// The FMU states handed out.
    states: States<M>,
    /// The variables by value reference.
    lookup: Lookup,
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
        if fmu_type != crate::ffi::fmi2CoSimulation {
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
            log: Log::new(CString::new(name).unwrap_or_default(), logger, logging_on),
            life: LifeState::Instantiated,
            clock: Clock::new(M::INFO.default_start),
            model,
            states: States::new(),
            lookup: Lookup::new(M::INFO.variables),
        });
        inst.log
            .trace(|| format!("{F}: instance {name:?} of {} created", M::INFO.model_name));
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

    /// Logs an error of function `f` and moves to the error state (fatal stays fatal).
    fn fail(&mut self, f: &str, msg: impl Display) -> Fail {
        self.log
            .line(fmi2Status::fmi2Error, Category::Error, &format!("{f}: {msg}"));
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
        self.log
            .line(fmi2Status::fmi2Discard, Category::Discard, &format!("{f}: {msg}"));
        fmi2Status::fmi2Discard
    }

    /// An internal panic was caught at the C boundary: the instance is lost.
    pub fn on_panic(&mut self, f: &str, what: &str) -> fmi2Status {
        self.life = LifeState::Fatal;
        self.log.line(
            fmi2Status::fmi2Fatal,
            Category::Fatal,
            &format!("{f}: internal error (panic: {what}); the instance can only be freed"),
        );
        fmi2Status::fmi2Fatal
    }

    /// Checks that `f` may be called in the current state.
    #[inline]
    pub fn allow(&mut self, f: &str, mask: u16) -> Result<(), Fail> {
        if self.life.bit() & mask != 0 {
            return Ok(());
        }
        Err(self.illegal(f))
    }

    /// The refusal of a call that `allow` found illegal.
    #[cold]
    #[inline(never)]
    fn illegal(&mut self, f: &str) -> Fail {
        if self.life == LifeState::Fatal {
            self.log.line(
                fmi2Status::fmi2Error,
                Category::Error,
                &format!("{f}: illegal call, the instance is in state fatal"),
            );
            return fmi2Status::fmi2Error;
        }
        let life = self.life.name();
        self.fail(f, format_args!("illegal call in state {life}"))
    }

    #[inline]
    fn var(&mut self, f: &str, vr: u32, ty: VarType) -> Result<&'static Variable, Fail> {
        match self.lookup.find(M::INFO.variables, vr, ty) {
            Some(var) => Ok(var),
            None => Err(self.bad_vr(f, vr, ty)),
        }
    }

    /// The refusal of a value reference that `var` did not find.
    #[cold]
    #[inline(never)]
    fn bad_vr(&mut self, f: &str, vr: u32, ty: VarType) -> Fail {
        let m = self.lookup.why_not(M::INFO.variables, vr, ty);
        self.fail(f, m)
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
        self.log.set(on, categories).map_err(|m| self.fail(F, m))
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
        self.log.trace(|| match self.clock.stop {
            Some(stop) => format!("{F}: startTime = {start}, stopTime = {stop}"),
            None => format!("{F}: startTime = {start}, no stopTime"),
        });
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
        self.log
            .trace(|| format!("{F}: initialized at t = {:?}", self.clock.now));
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
        if self.model.get_reals(vrs, out) {
            return Ok(());
        }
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
        if self.model.get_integers(vrs, out) {
            return Ok(());
        }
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
                        format_args!("value reference {vr} is {} of type {}", v.name, v.ty.xml()),
                    )
                }
                None => self.fail(f, format_args!("unknown value reference {vr}")),
            });
        }
        Ok(())
    }

    /// Whether a variable may be set now (`lifecycle::settable`).
    #[inline]
    fn settable(&mut self, f: &str, var: &Variable) -> Result<(), Fail> {
        if settable(self.life, var) {
            return Ok(());
        }
        Err(self.not_settable(f, var))
    }

    #[cold]
    #[inline(never)]
    fn not_settable(&mut self, f: &str, var: &Variable) -> Fail {
        let m = not_settable(self.life, var);
        self.fail(f, m)
    }

    pub fn set_real(&mut self, vrs: Option<&[u32]>, values: Option<&[f64]>) -> Result<(), Fail> {
        const F: &str = "fmi2SetReal";
        self.allow(F, allowed::SET)?;
        let (vrs, values) = self.both(F, vrs, values)?;
        for (&vr, &v) in vrs.iter().zip(values) {
            let var = self.var(F, vr, VarType::Real)?;
            self.settable(F, var)?;
            let below = var.min.is_some_and(|lo| v < lo);
            let above = var.max.is_some_and(|hi| v > hi);
            if !v.is_finite() || below || above {
                return Err(self.bad_real(F, var, v));
            }
            if let Err(m) = self.model.set_real(var, v) {
                return Err(self.refused(F, var, v, m));
            }
        }
        Ok(())
    }

    /// The refusal of a Real value that is not finite or outside the variable's range.
    #[cold]
    #[inline(never)]
    fn bad_real(&mut self, f: &str, var: &Variable, v: f64) -> Fail {
        if !v.is_finite() {
            return self.fail(f, format_args!("{} = {v} is not a finite number", var.name));
        }
        let (lo, hi) = (var.min.unwrap_or(f64::NEG_INFINITY), var.max.unwrap_or(f64::INFINITY));
        self.fail(f, format_args!("{} = {v:?} is outside [{lo:?}, {hi:?}]", var.name))
    }

    /// The refusal by the model of a value `v` of `var`, with its reason.
    #[cold]
    #[inline(never)]
    fn refused(&mut self, f: &str, var: &Variable, v: impl std::fmt::Debug, m: String) -> Fail {
        self.fail(f, format_args!("{} = {v:?}: {m}", var.name))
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
            let max = M::INFO.capabilities.max_input_derivative_order as i32;
            if !(1..=max).contains(&order) {
                let accepted = match max {
                    0 => "none: canInterpolateInputs = false".to_string(),
                    1 => "order 1".to_string(),
                    2 => "orders 1 and 2".to_string(),
                    _ => format!("orders 1 to {max}"),
                };
                return Err(self.fail(
                    F,
                    format_args!(
                        "{}, order {order}, value {v:?}: derivative order {order} is not accepted ({accepted})",
                        var.name
                    ),
                ));
            }
            match self.model.set_input_derivative(var, order, v) {
                Ok(Taken::Used) => {}
                Ok(Taken::Ignored(why)) => self
                    .log
                    .trace(|| format!("{F}: {}, order {order}, value {v:?}: ignored ({why})", var.name)),
                Err(m) => return Err(self.fail(F, format_args!("{}, order {order}, value {v:?}: {m}", var.name))),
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
            let max = M::INFO.capabilities.max_output_derivative_order as i32;
            if !(1..=max).contains(&order) {
                return Err(self.fail(
                    F,
                    format_args!(
                        "{}, order {order}: derivative order {order} is not provided (maxOutputDerivativeOrder = {max})",
                        var.name
                    ),
                ));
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

    /// The model's events since the last step, one line each (category logEvents).
    fn log_events(&mut self) {
        let Self { model, log, .. } = self;
        model.drain_events(&mut |e| {
            if log.enabled(Category::Events) {
                log.line(fmi2Status::fmi2OK, Category::Events, &e.to_string());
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
        if kind == crate::ffi::fmi2LastSuccessfulTime && has_value {
            self.allow(F, allowed::GET_STATUS)?;
            return Ok(self.clock.now);
        }
        self.get_status(F, kind, has_value).map(|_| 0.0)
    }

    /// fmi2GetBooleanStatus: fmi2Terminated is false (the FMU never ends a simulation itself).
    pub fn get_boolean_status(&mut self, kind: i32, has_value: bool) -> Result<bool, Fail> {
        const F: &str = "fmi2GetBooleanStatus";
        if kind == crate::ffi::fmi2Terminated && has_value {
            self.allow(F, allowed::GET_STATUS)?;
            return Ok(false);
        }
        self.get_status(F, kind, has_value).map(|_| false)
    }
}
