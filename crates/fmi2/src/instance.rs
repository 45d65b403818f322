//! One FMU instance: its core, which both standards' calls run on, on top of its rooms: the state
//! machine (`lifecycle`), the time (`clock`), the log (`logging`) and the FMU states
//! (`fmu_state`). What sets the standards apart (where each call is legal, where a failed call
//! leaves the instance, the names of its states, the frame of its FMU states) is the
//! [`Standard`] it was made with; the calls of FMI 2.0 are in `instance/fmi2.rs`, those on FMU
//! states in `instance/states.rs`, FMI 3.0's in the crate `fmi3`.
//!
//! Everything here is safe Rust: the exports turn the C arguments into references and slices
//! first. Each call checks the lifecycle state, its arguments and the variables, and on failure
//! logs one line that names the function `f` (and the variable and value where there is one),
//! moves the instance to the state the standard prescribes and returns the status to hand back.

use crate::clock::Clock;
use crate::ffi::fmi2Status;
use crate::fmu_state::States;
use crate::lifecycle::{LifeState, not_settable, settable};
use crate::logging::{Category, Log, Sink};
use crate::model::{FmuModel, Reached};
use crate::standard::Standard;
use crate::variables::{Causality, Lookup, VarType, Variable, find};
use std::ffi::CString;
use std::fmt::Display;

mod fmi2;
mod states;

/// The status a failed call returns; the failure has been logged and the state updated. FMI 3.0
/// numbers its statuses as FMI 2.0 does, OK to Fatal.
pub type Fail = fmi2Status;

/// One instance of an FMU of model `M`. No globals: instances are independent.
pub struct Instance<M: FmuModel> {
    std: &'static Standard,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) its FMU states are bound to.
    id: &'static str,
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
    /// A new instance of `std` in state instantiated, its model at its start values and the
    /// default experiment's start time, logging to `sink` under `name`; `id` as for the field.
    /// The standard's instantiate has checked its arguments.
    pub fn new(std: &'static Standard, id: &'static str, name: &str, sink: Box<dyn Sink>, logging_on: bool) -> Self {
        let mut model = M::new();
        model.setup(M::INFO.default_start);
        Self {
            std,
            id,
            log: {
                let log = Log::new(CString::new(name).unwrap_or_default(), sink, logging_on);
                if std.errors_always_logged {
                    log.with_errors_always()
                } else {
                    log
                }
            },
            life: LifeState::Instantiated,
            clock: Clock::new(M::INFO.default_start),
            model,
            states: States::new(),
            lookup: Lookup::new(M::INFO.variables),
        }
    }

    pub fn life(&self) -> LifeState {
        self.life
    }

    /// Moves the instance to `life`: the standard's transition of a call that succeeded.
    pub fn enter(&mut self, life: LifeState) {
        self.life = life;
    }

    pub fn time(&self) -> f64 {
        self.clock.now
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    /// A line of the call trace (category logAll), built only when it is logged.
    pub fn trace(&self, msg: impl FnOnce() -> String) {
        self.log.trace(msg);
    }

    /// Logs an error of function `f` and moves to the standard's error state (fatal stays fatal).
    pub fn fail(&mut self, f: &str, msg: impl Display) -> Fail {
        self.log
            .line(fmi2Status::fmi2Error, Category::Error, &format!("{f}: {msg}"));
        if self.life != LifeState::Fatal {
            self.life = self.std.error_state;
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
        let life = (self.std.state_name)(self.life);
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
        let std = self.std;
        let m = self.lookup.why_not(M::INFO.variables, vr, ty, |t| std.type_name(t));
        self.fail(f, m)
    }

    fn both<A, B>(&mut self, f: &str, a: Option<A>, b: Option<B>) -> Result<(A, B), Fail> {
        match (a, b) {
            (Some(a), Some(b)) => Ok((a, b)),
            _ => Err(self.fail(f, "vr[] or value[] is NULL with nvr > 0")),
        }
    }

    /// The debug logging of `f` (fmi2SetDebugLogging, fmi3SetDebugLogging). `categories` is
    /// `None` for a NULL array with n > 0; an entry is `None` for a NULL or non-UTF-8 name.
    pub fn debug_logging(&mut self, f: &str, on: bool, categories: Option<&[Option<&str>]>) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.set_debug_logging)?;
        let Some(categories) = categories else {
            return Err(self.fail(f, "categories[] is NULL with nCategories > 0"));
        };
        self.log.set(on, categories).map_err(|m| self.fail(f, m))
    }

    /// The experiment's start and stop time, checked (fmi2SetupExperiment; FMI 3.0's
    /// fmi3EnterInitializationMode passes them). The caller has checked the state.
    pub fn experiment(&mut self, f: &str, start: f64, stop_defined: bool, stop: f64) -> Result<(), Fail> {
        if !start.is_finite() {
            return Err(self.fail(f, format_args!("startTime = {start} is not finite")));
        }
        if stop_defined && !(stop.is_finite() && stop >= start) {
            return Err(self.fail(
                f,
                format_args!("stopTime = {stop} is not a finite time >= startTime = {start}"),
            ));
        }
        self.clock = Clock::new(start);
        self.clock.stop = stop_defined.then_some(stop);
        self.model.setup(start);
        self.log.trace(|| match self.clock.stop {
            Some(stop) => format!("{f}: startTime = {start}, stopTime = {stop}"),
            None => format!("{f}: startTime = {start}, no stopTime"),
        });
        Ok(())
    }

    /// The end of initialization: the model checks its parameters, the instance moves to `next`
    /// (FMI 2.0's stepComplete; FMI 3.0's event or step mode).
    pub fn exit_initialization(&mut self, f: &str, next: LifeState) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.exit_initialization)?;
        if let Err(m) = self.model.exit_initialization() {
            return Err(self.fail(f, m));
        }
        self.life = next;
        self.log
            .trace(|| format!("{f}: initialized at t = {:?}", self.clock.now));
        Ok(())
    }

    /// Back to the state just after instantiation (FMU states stay valid).
    pub fn restart(&mut self, f: &str) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.reset)?;
        self.model = M::new();
        self.model.setup(M::INFO.default_start);
        self.clock = Clock::new(M::INFO.default_start);
        self.life = LifeState::Instantiated;
        Ok(())
    }

    /// Reads Real variables (fmi2GetReal, fmi3GetFloat64).
    pub fn read_reals(&mut self, f: &str, vrs: Option<&[u32]>, out: Option<&mut [f64]>) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.get)?;
        let (vrs, out) = self.both(f, vrs, out)?;
        if self.model.get_reals(vrs, out) {
            return Ok(());
        }
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let var = self.var(f, vr, VarType::Real)?;
            match self.model.get_real(var) {
                Ok(v) if v.is_finite() => *slot = v,
                Ok(v) => return Err(self.fail(f, format_args!("{} = {v} is not finite", var.name))),
                Err(m) => return Err(self.fail(f, format_args!("{}: {m}", var.name))),
            }
        }
        Ok(())
    }

    /// Reads Integer variables (fmi2GetInteger, fmi3GetInt32).
    pub fn read_integers(&mut self, f: &str, vrs: Option<&[u32]>, out: Option<&mut [i32]>) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.get)?;
        let (vrs, out) = self.both(f, vrs, out)?;
        if self.model.get_integers(vrs, out) {
            return Ok(());
        }
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let var = self.var(f, vr, VarType::Integer)?;
            match self.model.get_integer(var) {
                Ok(v) => *slot = v,
                Err(m) => return Err(self.fail(f, format_args!("{}: {m}", var.name))),
            }
        }
        Ok(())
    }

    /// The calls of a type the layer's models have none of (fmi2GetBoolean, fmi3GetUInt8, ...):
    /// any value reference is unknown (or of another type). `mask`: the states `f` is legal in.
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
            return Err(self.not_of_type(f, vr));
        }
        Ok(())
    }

    /// The refusal of `vr` by a call of a type the model has no variables of.
    #[cold]
    pub fn not_of_type(&mut self, f: &str, vr: u32) -> Fail {
        let vars = M::INFO.variables;
        match find(vars, vr) {
            Some(i) => {
                let v = &vars[i];
                self.fail(
                    f,
                    format_args!(
                        "value reference {vr} is {} of type {}",
                        v.name,
                        self.std.type_name(v.ty)
                    ),
                )
            }
            None => self.fail(f, format_args!("unknown value reference {vr}")),
        }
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
        let m = not_settable((self.std.state_name)(self.life), var);
        self.fail(f, m)
    }

    /// Sets Real variables (fmi2SetReal, fmi3SetFloat64): each finite, in its range, settable now.
    pub fn write_reals(&mut self, f: &str, vrs: Option<&[u32]>, values: Option<&[f64]>) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.set)?;
        let (vrs, values) = self.both(f, vrs, values)?;
        for (&vr, &v) in vrs.iter().zip(values) {
            let var = self.var(f, vr, VarType::Real)?;
            self.settable(f, var)?;
            let below = var.min.is_some_and(|lo| v < lo);
            let above = var.max.is_some_and(|hi| v > hi);
            if !v.is_finite() || below || above {
                return Err(self.bad_real(f, var, v));
            }
            if let Err(m) = self.model.set_real(var, v) {
                return Err(self.refused(f, var, v, m));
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

    /// Sets Integer variables (fmi2SetInteger, fmi3SetInt32).
    pub fn write_integers(&mut self, f: &str, vrs: Option<&[u32]>, values: Option<&[i32]>) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.set)?;
        let (vrs, values) = self.both(f, vrs, values)?;
        for (&vr, &v) in vrs.iter().zip(values) {
            let var = self.var(f, vr, VarType::Integer)?;
            self.settable(f, var)?;
            if let Err(m) = self.model.set_integer(var, v) {
                return Err(self.fail(f, format_args!("{} = {v}: {m}", var.name)));
            }
        }
        Ok(())
    }

    /// The time derivatives of Real outputs (fmi2GetRealOutputDerivatives,
    /// fmi3GetOutputDerivatives).
    pub fn read_output_derivatives(
        &mut self,
        f: &str,
        vrs: Option<&[u32]>,
        orders: Option<&[i32]>,
        out: Option<&mut [f64]>,
    ) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.output_derivatives)?;
        let (vrs, orders) = self.both(f, vrs, orders)?;
        let (vrs, out) = self.both(f, Some(vrs), out)?;
        for ((&vr, &order), slot) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let var = self.var(f, vr, VarType::Real)?;
            if var.causality != Causality::Output {
                return Err(self.fail(f, format_args!("{} is not an output", var.name)));
            }
            let max = M::INFO.capabilities.max_output_derivative_order as i32;
            if !(1..=max).contains(&order) {
                return Err(self.fail(
                    f,
                    format_args!(
                        "{}, order {order}: derivative order {order} is not provided (maxOutputDerivativeOrder = {max})",
                        var.name
                    ),
                ));
            }
            match self.model.output_derivative(var, order) {
                Ok(v) if v.is_finite() => *slot = v,
                Ok(v) => return Err(self.fail(f, format_args!("derivative of {} = {v} is not finite", var.name))),
                Err(m) => return Err(self.fail(f, format_args!("{}, order {order}: {m}", var.name))),
            }
        }
        Ok(())
    }

    /// A communication step from `tc` by `h` (fmi2DoStep, fmi3DoStep); with `early`, it ends at
    /// the model's first event inside it ([`FmuModel::step_to_event`]). Returns the time of that
    /// event, `None` when the step reached its end.
    pub fn advance(&mut self, f: &str, tc: f64, h: f64, early: bool) -> Result<Option<f64>, Fail> {
        self.allow(f, self.std.allowed.do_step)?;
        let plan = match self.clock.plan(tc, h) {
            Ok(p) => p,
            Err(m) => return Err(self.fail(f, m)),
        };
        let now = self.clock.now;
        let result = if early {
            self.model.step_to_event(now, plan.0)
        } else {
            self.model.do_step(now, plan.0).map(|()| Reached::End)
        };
        self.log_events();
        match result {
            Ok(Reached::End) => {
                self.clock.commit(plan);
                Ok(None)
            }
            Ok(Reached::Event(te)) if now < te && te < plan.0 => {
                // A step of its own from now to the event: the next one starts a new anchor.
                self.clock.commit((te, te - now, 1));
                Ok(Some(te))
            }
            Ok(Reached::Event(te)) => Err(self.fail(
                f,
                format_args!(
                    "the model stopped at t = {te:?}, outside the step from {now:?} to {:?}",
                    plan.0
                ),
            )),
            Err(m) => Err(self.fail(f, format_args!("step from t = {now:?} to {:?} failed: {m}", plan.0))),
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

    /// The end of the run (fmi2Terminate, fmi3Terminate).
    pub fn end(&mut self, f: &str) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.terminate)?;
        self.life = LifeState::Terminated;
        Ok(())
    }
}
