//! Every function of fmi3Functions.h, written once, in [`export_fmi3!`](crate::export_fmi3):
//! invoked with a model type, it defines the `#[no_mangle] extern "C"` symbols of the cdylib for
//! that model, beside FMI 2.0's (the names do not collide). The standard asks for all of them
//! (section 2.5: "The FMU must implement all API functions declared in fmi3Functions.h"); those of
//! Model Exchange, Scheduled Execution, clocks, configuration and the capabilities this layer does
//! not declare refuse with fmi3Error and one log line, as the standard recommends. Each function
//! turns the C arguments into references and slices (checking NULL) and runs the instance method
//! inside [`with`], under `catch_unwind`: a panic becomes fmi3Fatal and a log line, and never
//! crosses the C boundary. This file and `ffi.rs` hold every `unsafe` of the layer.

use crate::ffi::{fmi3Instance, fmi3Status};
use crate::instance::Instance;
use fmi2::FmuModel;
use fmi2::instance::Fail;

/// Runs `body` on the instance behind `c`; NULL gives fmi3Error (there is no logger to tell),
/// a panic gives fmi3Fatal.
///
/// # Safety
/// `c` is NULL or an instance returned by this library's fmi3InstantiateCoSimulation for model
/// `M` and not yet freed, and no other call on it runs at the same time.
pub unsafe fn with<M: FmuModel>(
    c: fmi3Instance,
    f: &str,
    body: impl FnOnce(&mut Instance<M>) -> Result<(), Fail>,
) -> fmi3Status {
    // SAFETY: this function's contract is guarded's, for T = Instance<M>.
    unsafe { fmi2::exports::guarded::<Instance<M>>(c, f, body) }.into()
}

/// Defines the `fmi3*` C symbols of fmi3Functions.h for model `$m` (a type implementing
/// [`FmuModel`]), in a module `fmi3_exports`. Invoke once per cdylib.
#[macro_export]
macro_rules! export_fmi3 {
    ($m:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        pub mod fmi3_exports {
            use super::*;
            use $crate::exports::with;
            use $crate::ffi::*;
            use $crate::fmi2::ffi::{c_str, slice, slice_mut};
            use $crate::instance::{Instance, Instantiation};
            use $crate::lifecycle::{ANY, DERIVATIVES, GET, SET};
            use ::std::panic::{AssertUnwindSafe, catch_unwind};
            type M = $m;

            $crate::fmi2::__fmi2_functions! { safe:
                fn fmi3GetVersion() -> *const ::std::ffi::c_char {
                    VERSION.as_ptr()
                }
            }
            $crate::fmi2::__fmi2_functions! { unsafe:
                /// # Safety
                /// As for [`with`]; `categories` NULL or n valid string pointers.
                fn fmi3SetDebugLogging(c: fmi3Instance, on: fmi3Boolean, n: size_t, categories: *const fmi3String) -> fmi3Status {
                    // SAFETY: n pointers, each NULL or a valid C string, by the caller's contract.
                    let cats: Option<Vec<Option<&str>>> =
                        unsafe { slice(categories, n) }.map(|s| s.iter().map(|&p| unsafe { c_str(p) }).collect());
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3SetDebugLogging", |i| i.set_debug_logging(on != fmi3False, cats.as_deref())) }
                }
                /// # Safety
                /// The arguments of fmi3InstantiateCoSimulation as the standard defines them: each pointer NULL or valid.
                fn fmi3InstantiateCoSimulation(name: fmi3String, token: fmi3String, _resource_path: fmi3String, _visible: fmi3Boolean, logging_on: fmi3Boolean, event_mode_used: fmi3Boolean, early_return_allowed: fmi3Boolean, required: *const fmi3ValueReference, n_required: size_t, env: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback, _intermediate_update: fmi3IntermediateUpdateCallback) -> fmi3Instance {
                    let r = catch_unwind(|| {
                        // SAFETY: NULL or valid NUL-terminated strings and an array of n_required value
                        // references, by the caller's contract; all only read during this call.
                        let (name, token, required) = unsafe { (c_str(name), c_str(token), slice(required, n_required)) };
                        let a = Instantiation {
                            name,
                            token,
                            logging_on: logging_on != fmi3False,
                            event_mode_used: event_mode_used != fmi3False,
                            early_return_allowed: early_return_allowed != fmi3False,
                            required,
                            logger: Logger::new(log_message, env),
                        };
                        match Instance::<M>::instantiate(a) {
                            Some(b) => Box::into_raw(b) as fmi3Instance,
                            None => std::ptr::null_mut(),
                        }
                    });
                    r.unwrap_or(std::ptr::null_mut())
                }
                /// # Safety
                /// As for fmi3InstantiateCoSimulation.
                fn fmi3InstantiateModelExchange(name: fmi3String, _token: fmi3String, _resource_path: fmi3String, _visible: fmi3Boolean, _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback) -> fmi3Instance {
                    // SAFETY: NULL or a valid NUL-terminated string, by the caller's contract.
                    let name = unsafe { c_str(name) };
                    let _ = catch_unwind(|| Instance::<M>::other_interface("fmi3InstantiateModelExchange", name, &Logger::new(log_message, env)));
                    std::ptr::null_mut()
                }
                /// # Safety
                /// As for fmi3InstantiateCoSimulation.
                fn fmi3InstantiateScheduledExecution(name: fmi3String, _token: fmi3String, _resource_path: fmi3String, _visible: fmi3Boolean, _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback, _clock_update: fmi3ClockUpdateCallback, _lock: fmi3LockPreemptionCallback, _unlock: fmi3UnlockPreemptionCallback) -> fmi3Instance {
                    // SAFETY: NULL or a valid NUL-terminated string, by the caller's contract.
                    let name = unsafe { c_str(name) };
                    let _ = catch_unwind(|| Instance::<M>::other_interface("fmi3InstantiateScheduledExecution", name, &Logger::new(log_message, env)));
                    std::ptr::null_mut()
                }
                /// # Safety
                /// `c` as for [`with`]; it is invalid afterwards.
                fn fmi3FreeInstance(c: fmi3Instance) {
                    if c.is_null() {
                        return;
                    }
                    // SAFETY: `c` came from Box::into_raw in fmi3InstantiateCoSimulation and is freed
                    // exactly once, here. Dropping frees its FMU states too.
                    let b = unsafe { Box::from_raw(c as *mut Instance<M>) };
                    let _ = catch_unwind(AssertUnwindSafe(move || drop(b)));
                }
                /// # Safety
                /// As for [`with`].
                fn fmi3EnterInitializationMode(c: fmi3Instance, _tolerance_defined: fmi3Boolean, _tolerance: fmi3Float64, start: fmi3Float64, stop_defined: fmi3Boolean, stop: fmi3Float64) -> fmi3Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3EnterInitializationMode", |i| i.enter_initialization_mode(start, stop_defined != fmi3False, stop)) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3ExitInitializationMode", |i| i.exit_initialization_mode()) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3EnterEventMode", |i| i.enter_event_mode()) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3Terminate", |i| i.terminate()) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3Reset", |i| i.reset()) }
                }
                /// # Safety
                /// As for [`with`]; `vr` NULL or an array of `nvr`, `value` NULL or one of `n_values` elements.
                fn fmi3GetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *mut fmi3Float64, n_values: size_t) -> fmi3Status {
                    // SAFETY: as documented; the arrays do not overlap the instance.
                    unsafe { with::<M>(c, "fmi3GetFloat64", |i| i.get_float64(slice(vr, nvr), slice_mut(value, nvr.min(n_values)), nvr, n_values)) }
                }
                /// # Safety
                /// As for [`fmi3GetFloat64`].
                fn fmi3GetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *mut fmi3Int32, n_values: size_t) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi3GetInt32", |i| i.get_int32(slice(vr, nvr), slice_mut(value, nvr.min(n_values)), nvr, n_values)) }
                }
                /// # Safety
                /// As for [`fmi3GetFloat64`].
                fn fmi3SetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *const fmi3Float64, n_values: size_t) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi3SetFloat64", |i| i.set_float64(slice(vr, nvr), slice(value, nvr.min(n_values)), nvr, n_values)) }
                }
                /// # Safety
                /// As for [`fmi3GetFloat64`].
                fn fmi3SetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *const fmi3Int32, n_values: size_t) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi3SetInt32", |i| i.set_int32(slice(vr, nvr), slice(value, nvr.min(n_values)), nvr, n_values)) }
                }
                /// # Safety
                /// As for [`fmi3GetFloat64`]; `value_sizes` too; no value is read or written.
                fn fmi3GetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value_sizes: *mut size_t, value: *mut fmi3Binary, _n_values: size_t) -> fmi3Status {
                    let ok = nvr == 0 || !(value.is_null() || value_sizes.is_null());
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi3GetBinary", |i| i.no_variables("fmi3GetBinary", GET, slice(vr, nvr), ok)) }
                }
                /// # Safety
                /// As for [`fmi3GetBinary`].
                fn fmi3SetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value_sizes: *const size_t, value: *const fmi3Binary, _n_values: size_t) -> fmi3Status {
                    let ok = nvr == 0 || !(value.is_null() || value_sizes.is_null());
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi3SetBinary", |i| i.no_variables("fmi3SetBinary", SET, slice(vr, nvr), ok)) }
                }
                /// # Safety
                /// As for [`fmi3GetFloat64`]; no value is written.
                fn fmi3GetClock(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *mut fmi3Clock) -> fmi3Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi3GetClock", |i| i.no_variables("fmi3GetClock", GET, slice(vr, nvr), ok)) }
                }
                /// # Safety
                /// As for [`fmi3GetFloat64`]; no value is read.
                fn fmi3SetClock(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *const fmi3Clock) -> fmi3Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi3SetClock", |i| i.no_variables("fmi3SetClock", SET, slice(vr, nvr), ok)) }
                }
                /// # Safety
                /// As for [`with`]; `state` NULL or a valid pointer to an fmi3FMUState.
                fn fmi3GetFMUState(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3GetFMUState", |i| {
                            let Some(slot) = state.as_mut() else {
                                return Err(i.reject("fmi3GetFMUState", "FMUState is NULL"));
                            };
                            let existing = (!slot.is_null()).then_some(*slot as usize);
                            *slot = i.get_fmu_state(existing)? as fmi3FMUState;
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]. The state is only looked up by its address, never dereferenced.
                fn fmi3SetFMUState(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3SetFMUState", |i| i.set_fmu_state(state as usize)) }
                }
                /// # Safety
                /// As for [`fmi3GetFMUState`].
                fn fmi3FreeFMUState(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3FreeFMUState", |i| {
                            let Some(slot) = state.as_mut() else {
                                return Err(i.reject("fmi3FreeFMUState", "FMUState is NULL"));
                            };
                            i.free_fmu_state((!slot.is_null()).then_some(*slot as usize))?;
                            *slot = std::ptr::null_mut();
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `size` NULL or valid for a write.
                fn fmi3SerializedFMUStateSize(c: fmi3Instance, state: fmi3FMUState, size: *mut size_t) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3SerializedFMUStateSize", |i| {
                            let n = i.serialized_size(state as usize)?;
                            if put(size, n) {
                                Ok(())
                            } else {
                                Err(i.reject("fmi3SerializedFMUStateSize", "size is NULL"))
                            }
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `bytes` NULL or `size` writable bytes.
                fn fmi3SerializeFMUState(c: fmi3Instance, state: fmi3FMUState, bytes: *mut fmi3Byte, size: size_t) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3SerializeFMUState", |i| {
                            let out = if bytes.is_null() { None } else { slice_mut(bytes, size) };
                            i.serialize_fmu_state(state as usize, out)
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `bytes` NULL or `size` readable bytes; `state` NULL or valid for a write.
                fn fmi3DeserializeFMUState(c: fmi3Instance, bytes: *const fmi3Byte, size: size_t, state: *mut fmi3FMUState) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3DeserializeFMUState", |i| {
                            let Some(slot) = state.as_mut() else {
                                return Err(i.reject("fmi3DeserializeFMUState", "FMUState is NULL"));
                            };
                            let input = if bytes.is_null() { None } else { slice(bytes, size) };
                            let existing = (!slot.is_null()).then_some(*slot as usize);
                            *slot = i.deserialize_fmu_state(input, existing)? as fmi3FMUState;
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; the six pointers NULL or valid for a write.
                fn fmi3UpdateDiscreteStates(c: fmi3Instance, need_update: *mut fmi3Boolean, terminate: *mut fmi3Boolean, nominals_changed: *mut fmi3Boolean, values_changed: *mut fmi3Boolean, next_defined: *mut fmi3Boolean, next_time: *mut fmi3Float64) -> fmi3Status {
                    let flags = [need_update, terminate, nominals_changed, values_changed, next_defined];
                    let ok = flags.iter().all(|p| !p.is_null()) && !next_time.is_null();
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3UpdateDiscreteStates", |i| {
                            i.update_discrete_states(ok)?;
                            for p in flags {
                                put(p, fmi3False);
                            }
                            put(next_time, 0.0);
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi3EnterStepMode", |i| i.enter_step_mode()) }
                }
                /// # Safety
                /// As for [`fmi3GetFloat64`], with `order` an array of `nvr` too.
                fn fmi3GetOutputDerivatives(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, order: *const fmi3Int32, value: *mut fmi3Float64, n_values: size_t) -> fmi3Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3GetOutputDerivatives", |i| {
                            i.get_output_derivatives(slice(vr, nvr), slice(order, nvr), slice_mut(value, nvr.min(n_values)), nvr, n_values)
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; the four output pointers NULL or valid for a write.
                fn fmi3DoStep(c: fmi3Instance, tc: fmi3Float64, h: fmi3Float64, _no_prior: fmi3Boolean, event_handling_needed: *mut fmi3Boolean, terminate: *mut fmi3Boolean, early_return: *mut fmi3Boolean, last_successful_time: *mut fmi3Float64) -> fmi3Status {
                    let ok = ![event_handling_needed, terminate, early_return].iter().any(|p| p.is_null()) && !last_successful_time.is_null();
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi3DoStep", |i| {
                            let s = i.do_step(tc, h, ok)?;
                            put(event_handling_needed, s.event_handling_needed as fmi3Boolean);
                            put(terminate, s.terminate_simulation as fmi3Boolean);
                            put(early_return, s.early_return as fmi3Boolean);
                            put(last_successful_time, s.last_successful_time);
                            Ok(())
                        })
                    }
                }
            }
            $crate::__fmi3_no_variables! {
                get: fmi3GetFloat32 fmi3Float32, fmi3GetInt8 fmi3Int8, fmi3GetUInt8 fmi3UInt8, fmi3GetInt16 fmi3Int16,
                    fmi3GetUInt16 fmi3UInt16, fmi3GetUInt32 fmi3UInt32, fmi3GetInt64 fmi3Int64,
                    fmi3GetUInt64 fmi3UInt64, fmi3GetBoolean fmi3Boolean, fmi3GetString fmi3String;
                set: fmi3SetFloat32 fmi3Float32, fmi3SetInt8 fmi3Int8, fmi3SetUInt8 fmi3UInt8, fmi3SetInt16 fmi3Int16,
                    fmi3SetUInt16 fmi3UInt16, fmi3SetUInt32 fmi3UInt32, fmi3SetInt64 fmi3Int64,
                    fmi3SetUInt64 fmi3UInt64, fmi3SetBoolean fmi3Boolean, fmi3SetString fmi3String;
            }
            $crate::__fmi3_refused! {
                fmi3GetNumberOfVariableDependencies(fmi3ValueReference, *mut size_t)
                    => ANY, "providesPerElementDependencies = false: the dependencies are those of modelDescription.xml's ModelStructure";
                fmi3GetVariableDependencies(fmi3ValueReference, *mut size_t, *mut fmi3ValueReference, *mut size_t, *mut fmi3DependencyKind, size_t)
                    => ANY, "providesPerElementDependencies = false: the dependencies are those of modelDescription.xml's ModelStructure";
                fmi3GetDirectionalDerivative(*const fmi3ValueReference, size_t, *const fmi3ValueReference, size_t, *const fmi3Float64, size_t, *mut fmi3Float64, size_t)
                    => DERIVATIVES, "providesDirectionalDerivatives = false";
                fmi3GetAdjointDerivative(*const fmi3ValueReference, size_t, *const fmi3ValueReference, size_t, *const fmi3Float64, size_t, *mut fmi3Float64, size_t)
                    => DERIVATIVES, "providesAdjointDerivatives = false";
                fmi3EnterConfigurationMode() => ANY, "the FMU has no structural parameters";
                fmi3ExitConfigurationMode() => ANY, "the FMU has no structural parameters";
                fmi3GetIntervalDecimal(*const fmi3ValueReference, size_t, *mut fmi3Float64, *mut fmi3IntervalQualifier) => ANY, "the FMU has no clocks";
                fmi3GetIntervalFraction(*const fmi3ValueReference, size_t, *mut fmi3UInt64, *mut fmi3UInt64, *mut fmi3IntervalQualifier) => ANY, "the FMU has no clocks";
                fmi3GetShiftDecimal(*const fmi3ValueReference, size_t, *mut fmi3Float64) => ANY, "the FMU has no clocks";
                fmi3GetShiftFraction(*const fmi3ValueReference, size_t, *mut fmi3UInt64, *mut fmi3UInt64) => ANY, "the FMU has no clocks";
                fmi3SetIntervalDecimal(*const fmi3ValueReference, size_t, *const fmi3Float64) => ANY, "the FMU has no clocks";
                fmi3SetIntervalFraction(*const fmi3ValueReference, size_t, *const fmi3UInt64, *const fmi3UInt64) => ANY, "the FMU has no clocks";
                fmi3SetShiftDecimal(*const fmi3ValueReference, size_t, *const fmi3Float64) => ANY, "the FMU has no clocks";
                fmi3SetShiftFraction(*const fmi3ValueReference, size_t, *const fmi3UInt64, *const fmi3UInt64) => ANY, "the FMU has no clocks";
                fmi3EvaluateDiscreteStates() => ANY, "providesEvaluateDiscreteStates = false";
                fmi3EnterContinuousTimeMode() => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3CompletedIntegratorStep(fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3SetTime(fmi3Float64) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3SetContinuousStates(*const fmi3Float64, size_t) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3GetContinuousStateDerivatives(*mut fmi3Float64, size_t) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3GetEventIndicators(*mut fmi3Float64, size_t) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3GetContinuousStates(*mut fmi3Float64, size_t) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3GetNominalsOfContinuousStates(*mut fmi3Float64, size_t) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3GetNumberOfEventIndicators(*mut size_t) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3GetNumberOfContinuousStates(*mut size_t) => ANY, "Model Exchange only: this is a Co-Simulation instance";
                fmi3ActivateModelPartition(fmi3ValueReference, fmi3Float64) => ANY, "Scheduled Execution only: this is a Co-Simulation instance";
            }
        }
    };
}

/// The typed getters and setters of the types no table has (`export_fmi3!`): any value reference
/// is of another type or unknown, and nothing is read or written.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    (get: $($g:ident $gt:ty),*; set: $($s:ident $st:ty),*;) => {
        $crate::fmi2::__fmi2_functions! { unsafe:
            $(
                /// # Safety
                /// As for `fmi3GetFloat64`; no value is written.
                fn $g(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *mut $gt, _n_values: size_t) -> fmi3Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, stringify!($g), |i| i.no_variables(stringify!($g), GET, slice(vr, nvr), ok)) }
                }
            )*
            $(
                /// # Safety
                /// As for `fmi3SetFloat64`; no value is read.
                fn $s(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: size_t, value: *const $st, _n_values: size_t) -> fmi3Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, stringify!($s), |i| i.no_variables(stringify!($s), SET, slice(vr, nvr), ok)) }
                }
            )*
        }
    };
}

/// The functions this FMU does not provide (`export_fmi3!`): fmi3Error with the reason, where
/// the state allows the call at all. Their other arguments are not read.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_refused {
    ($($name:ident($($ty:ty),*) => $mask:expr, $why:expr;)*) => {
        $(
            /// # Safety
            /// As for `with`; nothing is read or written through the other arguments.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(c: fmi3Instance $(, _: $ty)*) -> fmi3Status {
                // SAFETY: as for `with`.
                unsafe { with::<M>(c, stringify!($name), |i| i.not_provided(stringify!($name), $mask, $why)) }
            }
        )*
    };
}
