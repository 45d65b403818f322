//! One FMI 3.0 Co-Simulation instance, on the core of the FMI 2.0 layer ([`fmi2::Instance`]),
//! which checks, dispatches, steps and keeps the FMU states as for FMI 2.0, under FMI 3.0's
//! names and state table ([`FMI3`]). Here is what FMI 3.0 adds: fmi3InstantiateCoSimulation's
//! arguments, initialization with the experiment's times, event mode (sections 2.3.5, 4.2.1),
//! early return at the model's first event inside a step (section 4.1.3), the independent
//! variable `time` ([`TIME_VR`]), and the typed calls' `nValues`.
//!
//! Everything here is safe Rust: `exports` turns the C arguments into references and slices
//! first. A refusal is one log line naming the function (and the variable and value where there
//! is one); fmi3Error leaves the instance terminated (section 2.3.1).

use crate::TIME_VR;
use crate::ffi::Logger;
use crate::lifecycle::{FMI3, GET, SET};
use fmi2::FmuModel;
use fmi2::exports::Guarded;
use fmi2::ffi::fmi2Status;
use fmi2::instance::Fail;
use fmi2::lifecycle::LifeState;
use fmi2::logging::{Category, Sink};
use fmi2::variables::LOG_CATEGORIES;
use std::ffi::CString;

/// What fmi3InstantiateCoSimulation passes, as safe values.
pub struct Instantiation<'a> {
    /// `None` for NULL or not UTF-8.
    pub name: Option<&'a str>,
    pub token: Option<&'a str>,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    /// The value references of requiredIntermediateVariables; `None` for NULL with n > 0.
    pub required: Option<&'a [u32]>,
    pub logger: Logger,
}

/// What fmi3DoStep hands back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One FMI 3.0 instance of an FMU of model `M`.
pub struct Instance<M: FmuModel> {
    core: fmi2::Instance<M>,
    event_mode_used: bool,
    early_return_allowed: bool,
}

impl<M: FmuModel> Guarded for Instance<M> {
    fn on_panic(&mut self, f: &str, what: &str) -> fmi2Status {
        self.core.on_panic(f, what)
    }
}

/// A refusal of an instantiation, through the importer's logger (there is no instance).
fn refuse_instantiation(logger: &Logger, name: Option<&str>, f: &str, msg: &str) {
    let shown = CString::new(name.unwrap_or("").replace('\0', "?")).unwrap_or_default();
    let category = CString::new(LOG_CATEGORIES[Category::Error as usize].0).unwrap_or_default();
    logger.log(&shown, fmi2Status::fmi2Error, &category, &format!("{f}: {msg}"));
}

impl<M: FmuModel> Instance<M> {
    /// fmi3InstantiateCoSimulation. `None` (and a log line where there is a logger) when an
    /// argument is bad.
    pub fn instantiate(a: Instantiation<'_>) -> Option<Box<Self>> {
        const F: &str = "fmi3InstantiateCoSimulation";
        let refuse = |msg: String| {
            refuse_instantiation(&a.logger, a.name, F, &msg);
            None
        };
        let name = match a.name {
            None => return refuse("instanceName is NULL or not UTF-8".into()),
            Some(n) if n.trim().is_empty() => return refuse(format!("instanceName {n:?} is empty or blank")),
            Some(n) => n,
        };
        match a.token {
            Some(t) if t == M::TOKEN => {}
            Some(t) => {
                return refuse(format!(
                    "instantiationToken {t:?} does not match this binary's {:?}",
                    M::TOKEN
                ));
            }
            None => return refuse("instantiationToken is NULL".into()),
        }
        match a.required {
            Some([]) => {}
            Some(vrs) => {
                return refuse(format!(
                    "requiredIntermediateVariables holds {} value references (the first {}), but no \
                     variable has intermediateUpdate = true (providesIntermediateUpdate = false)",
                    vrs.len(),
                    vrs[0]
                ));
            }
            None => {
                return refuse("requiredIntermediateVariables is NULL with nRequiredIntermediateVariables > 0".into());
            }
        }
        let core = fmi2::Instance::new(&FMI3, M::TOKEN, name, Box::new(a.logger), a.logging_on);
        let inst = Box::new(Self {
            core,
            event_mode_used: a.event_mode_used,
            early_return_allowed: a.early_return_allowed,
        });
        inst.core.trace(|| {
            format!(
                "{F}: instance {name:?} of {} created (eventModeUsed = {}, earlyReturnAllowed = {})",
                M::INFO.model_name,
                a.event_mode_used,
                a.early_return_allowed
            )
        });
        Some(inst)
    }

    /// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution: always NULL, with the
    /// reason logged.
    pub fn other_interface(f: &str, name: Option<&str>, logger: &Logger) {
        let msg = "this FMU provides only Co-Simulation (fmi3InstantiateCoSimulation)";
        refuse_instantiation(logger, name, f, msg);
    }

    pub fn core(&self) -> &fmi2::Instance<M> {
        &self.core
    }

    /// A bad argument of `f` found by the C shim: logged, terminated.
    pub fn reject(&mut self, f: &str, msg: &str) -> Fail {
        self.core.fail(f, msg)
    }

    /// A function this FMU does not provide (another interface type, or a capability it does not
    /// declare): fmi3Error with the reason, where `mask` says it would be legal at all.
    pub fn not_provided(&mut self, f: &str, mask: u16, why: &str) -> Result<(), Fail> {
        self.core.allow(f, mask)?;
        Err(self.core.fail(f, format_args!("not provided: {why}")))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&str>]>) -> Result<(), Fail> {
        self.core.debug_logging("fmi3SetDebugLogging", on, categories)
    }

    /// fmi3EnterInitializationMode: the experiment's times, then initialization mode. The
    /// tolerance is not used (the model's solution is exact to rounding).
    pub fn enter_initialization_mode(&mut self, start: f64, stop_defined: bool, stop: f64) -> Result<(), Fail> {
        const F: &str = "fmi3EnterInitializationMode";
        self.core.allow(F, FMI3.allowed.enter_initialization)?;
        self.core.experiment(F, start, stop_defined, stop)?;
        self.core.enter(LifeState::InitializationMode);
        Ok(())
    }

    /// fmi3ExitInitializationMode: to event mode if the importer uses it, else to step mode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), Fail> {
        let next = if self.event_mode_used {
            LifeState::EventMode
        } else {
            LifeState::StepComplete
        };
        self.core.exit_initialization("fmi3ExitInitializationMode", next)
    }

    /// fmi3EnterEventMode: only for an importer that said it uses event mode.
    pub fn enter_event_mode(&mut self) -> Result<(), Fail> {
        const F: &str = "fmi3EnterEventMode";
        self.core.allow(F, crate::lifecycle::STEP_MODE)?;
        if !self.event_mode_used {
            return Err(self
                .core
                .fail(F, "the importer instantiated with eventModeUsed = false"));
        }
        self.core.enter(LifeState::EventMode);
        Ok(())
    }

    /// fmi3UpdateDiscreteStates: the model has no discrete states beyond what a step carried out
    /// at its event, so nothing more to update and no time event ahead.
    pub fn update_discrete_states(&mut self, outputs_ok: bool) -> Result<(), Fail> {
        const F: &str = "fmi3UpdateDiscreteStates";
        self.core.allow(F, crate::lifecycle::EVENT_MODE)?;
        if !outputs_ok {
            return Err(self.core.fail(F, "an output argument is NULL"));
        }
        Ok(())
    }

    /// fmi3EnterStepMode.
    pub fn enter_step_mode(&mut self) -> Result<(), Fail> {
        self.core.allow("fmi3EnterStepMode", crate::lifecycle::EVENT_MODE)?;
        self.core.enter(LifeState::StepComplete);
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), Fail> {
        self.core.end("fmi3Terminate")
    }

    /// fmi3Reset: as just after instantiation (FMU states stay valid; the arguments of
    /// instantiation hold).
    pub fn reset(&mut self) -> Result<(), Fail> {
        self.core.restart("fmi3Reset")
    }

    /// The check of `nValues` against `nValueReferences`: every variable is a scalar.
    fn counts(&mut self, f: &str, mask: u16, n_vrs: usize, n_values: usize) -> Result<(), Fail> {
        self.core.allow(f, mask)?;
        if n_vrs == n_values {
            return Ok(());
        }
        Err(self.core.fail(
            f,
            format_args!(
                "nValues = {n_values}, but the nValueReferences = {n_vrs} variables are scalars: {n_vrs} values"
            ),
        ))
    }

    /// fmi3GetFloat64: the table's Real variables and `time`.
    pub fn get_float64(
        &mut self,
        vrs: Option<&[u32]>,
        out: Option<&mut [f64]>,
        n_vrs: usize,
        n_values: usize,
    ) -> Result<(), Fail> {
        const F: &str = "fmi3GetFloat64";
        self.counts(F, GET, n_vrs, n_values)?;
        match (vrs, out) {
            (Some(vrs), Some(out)) if vrs.contains(&TIME_VR) => {
                for (&vr, slot) in vrs.iter().zip(out) {
                    if vr == TIME_VR {
                        *slot = self.core.time();
                    } else {
                        self.core.read_reals(F, Some(&[vr]), Some(std::slice::from_mut(slot)))?;
                    }
                }
                Ok(())
            }
            (vrs, out) => self.core.read_reals(F, vrs, out),
        }
    }

    pub fn get_int32(
        &mut self,
        vrs: Option<&[u32]>,
        out: Option<&mut [i32]>,
        n_vrs: usize,
        n_values: usize,
    ) -> Result<(), Fail> {
        const F: &str = "fmi3GetInt32";
        self.counts(F, GET, n_vrs, n_values)?;
        self.core.read_integers(F, vrs, out)
    }

    /// fmi3SetFloat64: the table's Real parameters and inputs; never `time` (section 2.4.7.4).
    pub fn set_float64(
        &mut self,
        vrs: Option<&[u32]>,
        values: Option<&[f64]>,
        n_vrs: usize,
        n_values: usize,
    ) -> Result<(), Fail> {
        const F: &str = "fmi3SetFloat64";
        self.counts(F, SET, n_vrs, n_values)?;
        if let (Some(vrs), Some(values)) = (vrs, values)
            && let Some(k) = vrs.iter().position(|&vr| vr == TIME_VR)
        {
            let v = values[k];
            return Err(self.core.fail(
                F,
                format_args!("time = {v:?}: the independent variable (value reference {TIME_VR}) cannot be set"),
            ));
        }
        self.core.write_reals(F, vrs, values)
    }

    pub fn set_int32(
        &mut self,
        vrs: Option<&[u32]>,
        values: Option<&[i32]>,
        n_vrs: usize,
        n_values: usize,
    ) -> Result<(), Fail> {
        const F: &str = "fmi3SetInt32";
        self.counts(F, SET, n_vrs, n_values)?;
        self.core.write_integers(F, vrs, values)
    }

    /// The typed calls of the types the tables have no variables of (fmi3GetFloat32,
    /// fmi3SetBoolean, ...): `time` and every other value reference are of another type, or
    /// unknown. `values_ok`: the value array is not NULL (or not needed).
    pub fn no_variables(&mut self, f: &str, mask: u16, vrs: Option<&[u32]>, values_ok: bool) -> Result<(), Fail> {
        if let Some(&TIME_VR) = vrs.and_then(|v| v.first()).filter(|_| values_ok) {
            self.core.allow(f, mask)?;
            return Err(self
                .core
                .fail(f, format_args!("value reference {TIME_VR} is time of type Float64")));
        }
        self.core.no_variables_of_type(f, mask, vrs, values_ok)
    }

    /// fmi3GetOutputDerivatives.
    pub fn get_output_derivatives(
        &mut self,
        vrs: Option<&[u32]>,
        orders: Option<&[i32]>,
        out: Option<&mut [f64]>,
        n_vrs: usize,
        n_values: usize,
    ) -> Result<(), Fail> {
        const F: &str = "fmi3GetOutputDerivatives";
        self.counts(F, FMI3.allowed.output_derivatives, n_vrs, n_values)?;
        self.core.read_output_derivatives(F, vrs, orders, out)
    }

    /// fmi3DoStep from `tc` by `h`. With early return allowed, the step ends at the model's first
    /// event inside it: `early_return`, `last_successful_time` the event's time, and with event
    /// mode used `event_handling_needed`. Without, it is FMI 2.0's step. `outputs_ok`: the output
    /// arguments are not NULL.
    pub fn do_step(&mut self, tc: f64, h: f64, outputs_ok: bool) -> Result<Step, Fail> {
        const F: &str = "fmi3DoStep";
        self.core.allow(F, FMI3.allowed.do_step)?;
        if !outputs_ok {
            return Err(self.core.fail(
                F,
                "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL",
            ));
        }
        let event = self.core.advance(F, tc, h, self.early_return_allowed)?;
        let last_successful_time = self.core.time();
        if let Some(te) = event {
            self.core
                .trace(|| format!("{F}: early return at the model's event at t = {te:?}"));
        }
        Ok(Step {
            event_handling_needed: event.is_some() && self.event_mode_used,
            terminate_simulation: false,
            early_return: event.is_some(),
            last_successful_time,
        })
    }

    /// fmi3GetFMUState: a new state for `None` (NULL on input), else the given one updated.
    pub fn get_fmu_state(&mut self, existing: Option<usize>) -> Result<usize, Fail> {
        self.core.take_state("fmi3GetFMUState", existing)
    }

    /// fmi3SetFMUState. A state in event mode is refused by an instance whose importer does not
    /// use event mode (it could never leave it by the calls it makes).
    pub fn set_fmu_state(&mut self, handle: usize) -> Result<(), Fail> {
        const F: &str = "fmi3SetFMUState";
        if !self.event_mode_used && self.core.state_life(handle) == Some(LifeState::EventMode) {
            self.core.allow(F, FMI3.allowed.fmu_state)?;
            return Err(self.core.fail(
                F,
                "the FMU state is in EventMode, and this instance was made with eventModeUsed = false",
            ));
        }
        self.core.restore_state(F, handle)
    }

    pub fn free_fmu_state(&mut self, handle: Option<usize>) -> Result<(), Fail> {
        self.core.drop_state("fmi3FreeFMUState", handle)
    }

    pub fn serialized_size(&mut self, handle: usize) -> Result<usize, Fail> {
        self.core.state_size("fmi3SerializedFMUStateSize", handle)
    }

    pub fn serialize_fmu_state(&mut self, handle: usize, out: Option<&mut [u8]>) -> Result<(), Fail> {
        self.core.state_bytes("fmi3SerializeFMUState", handle, out)
    }

    /// fmi3DeserializeFMUState into a new state (`None`) or over an existing one.
    pub fn deserialize_fmu_state(&mut self, bytes: Option<&[u8]>, existing: Option<usize>) -> Result<usize, Fail> {
        self.core.state_from_bytes("fmi3DeserializeFMUState", bytes, existing)
    }
}
