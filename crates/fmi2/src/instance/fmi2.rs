//! The calls of the FMI 2.0 Co-Simulation API on an instance (those `export_fmi2!` maps its
//! functions to): fmi2Instantiate's checks, the calls of the core under their FMI 2.0 names and
//! state table ([`FMI2`]), and what FMI 2.0 alone has: input derivatives, cancelled steps and the
//! status functions.

use super::{Fail, Instance};
use crate::ffi::{Logger, fmi2CallbackFunctions, fmi2Status};
use crate::lifecycle::{LifeState, allowed};
use crate::logging::{CATEGORY_NAMES, Category};
use crate::model::{FmuModel, Taken};
use crate::standard::FMI2;
use crate::variables::{Causality, VarType};
use std::ffi::CString;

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
        let inst = Box::new(Self::new(&FMI2, M::GUID, name, Box::new(logger), logging_on));
        inst.log
            .trace(|| format!("{F}: instance {name:?} of {} created", M::INFO.model_name));
        Some(inst)
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&str>]>) -> Result<(), Fail> {
        self.debug_logging("fmi2SetDebugLogging", on, categories)
    }

    pub fn setup_experiment(&mut self, start: f64, stop_defined: bool, stop: f64) -> Result<(), Fail> {
        const F: &str = "fmi2SetupExperiment";
        self.allow(F, allowed::SETUP_EXPERIMENT)?;
        self.experiment(F, start, stop_defined, stop)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Fail> {
        self.allow("fmi2EnterInitializationMode", allowed::ENTER_INITIALIZATION_MODE)?;
        self.life = LifeState::InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Fail> {
        self.exit_initialization("fmi2ExitInitializationMode", LifeState::StepComplete)
    }

    pub fn terminate(&mut self) -> Result<(), Fail> {
        self.end("fmi2Terminate")
    }

    /// fmi2Reset: back to the state just after fmi2Instantiate (FMU states stay valid).
    pub fn reset(&mut self) -> Result<(), Fail> {
        self.restart("fmi2Reset")
    }

    pub fn get_real(&mut self, vrs: Option<&[u32]>, out: Option<&mut [f64]>) -> Result<(), Fail> {
        self.read_reals("fmi2GetReal", vrs, out)
    }

    pub fn get_integer(&mut self, vrs: Option<&[u32]>, out: Option<&mut [i32]>) -> Result<(), Fail> {
        self.read_integers("fmi2GetInteger", vrs, out)
    }

    pub fn set_real(&mut self, vrs: Option<&[u32]>, values: Option<&[f64]>) -> Result<(), Fail> {
        self.write_reals("fmi2SetReal", vrs, values)
    }

    pub fn set_integer(&mut self, vrs: Option<&[u32]>, values: Option<&[i32]>) -> Result<(), Fail> {
        self.write_integers("fmi2SetInteger", vrs, values)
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
        self.read_output_derivatives("fmi2GetRealOutputDerivatives", vrs, orders, out)
    }

    pub fn get_directional_derivative(&mut self) -> Result<(), Fail> {
        const F: &str = "fmi2GetDirectionalDerivative";
        self.allow(F, allowed::GET_DIRECTIONAL_DERIVATIVE)?;
        Err(self.fail(F, "not provided (providesDirectionalDerivative = false)"))
    }

    pub fn do_step(&mut self, tc: f64, h: f64) -> Result<(), Fail> {
        self.advance("fmi2DoStep", tc, h, false).map(|_| ())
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

    /// fmi2GetFMUstate: a new state for `None` (NULL on input), else the given one updated.
    pub fn get_fmu_state(&mut self, existing: Option<usize>) -> Result<usize, Fail> {
        self.take_state("fmi2GetFMUstate", existing)
    }

    pub fn set_fmu_state(&mut self, handle: usize) -> Result<(), Fail> {
        self.restore_state("fmi2SetFMUstate", handle)
    }

    pub fn free_fmu_state(&mut self, handle: Option<usize>) -> Result<(), Fail> {
        self.drop_state("fmi2FreeFMUstate", handle)
    }

    pub fn serialized_size(&mut self, handle: usize) -> Result<usize, Fail> {
        self.state_size("fmi2SerializedFMUstateSize", handle)
    }

    pub fn serialize_fmu_state(&mut self, handle: usize, out: Option<&mut [u8]>) -> Result<(), Fail> {
        self.state_bytes("fmi2SerializeFMUstate", handle, out)
    }

    /// fmi2DeSerializeFMUstate into a new state (`None`) or over an existing one.
    pub fn deserialize_fmu_state(&mut self, bytes: Option<&[u8]>, existing: Option<usize>) -> Result<usize, Fail> {
        self.state_from_bytes("fmi2DeSerializeFMUstate", bytes, existing)
    }
}
