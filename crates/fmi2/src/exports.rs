//! The 34 functions of the FMI 2.0 common and Co-Simulation API, written once, in
//! [`export_fmi2!`](crate::export_fmi2): invoked with a model type, it defines the
//! `#[no_mangle] extern "C"` symbols of the cdylib for that model. Each turns the C arguments
//! into references and slices (checking NULL) and runs the instance method inside [`with`], under
//! `catch_unwind`: a panic becomes fmi2Fatal and a log line, and never crosses the C boundary
//! (pitfall 9). This file and `ffi.rs` hold every `unsafe` of the layer.

use crate::ffi::{fmi2Component, fmi2Status};
use crate::instance::{Fail, Instance};
use crate::model::FmuModel;
use std::panic::{AssertUnwindSafe, catch_unwind};

fn status(r: Result<(), Fail>) -> fmi2Status {
    match r {
        Ok(()) => fmi2Status::fmi2OK,
        Err(s) => s,
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown payload".to_string()
    }
}

/// An instance behind a C handle: what a caught panic does to it (it logs, and is lost).
pub trait Guarded {
    fn on_panic(&mut self, f: &str, what: &str) -> fmi2Status;
}

impl<M: FmuModel> Guarded for Instance<M> {
    fn on_panic(&mut self, f: &str, what: &str) -> fmi2Status {
        Instance::on_panic(self, f, what)
    }
}

/// Runs `body` on the instance behind `c`; NULL gives fmi2Error (there is no logger to tell),
/// a panic gives fmi2Fatal.
///
/// # Safety
/// `c` is NULL or a component returned by this library's fmi2Instantiate for model `M` and not
/// yet freed, and no other call on it runs at the same time (the FMI 2.0 calling contract).
pub unsafe fn with<M: FmuModel>(
    c: fmi2Component,
    f: &str,
    body: impl FnOnce(&mut Instance<M>) -> Result<(), Fail>,
) -> fmi2Status {
    // SAFETY: this function's contract is guarded's, for T = Instance<M>.
    unsafe { guarded(c, f, body) }
}

/// [`with`] for any instance type `T` behind a handle (FMI 3.0's too): NULL gives fmi2Error, a
/// panic fmi2Fatal and a log line.
///
/// # Safety
/// `c` is NULL or the handle of a live `T` made by this library (`Box::into_raw`) and not yet
/// freed, and no other call on it runs at the same time.
pub unsafe fn guarded<T: Guarded>(
    c: *mut std::ffi::c_void,
    f: &str,
    body: impl FnOnce(&mut T) -> Result<(), Fail>,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::fmi2Error;
    }
    // SAFETY: by this function's contract `c` points to a live T created by its instantiate
    // (Box::into_raw) that no one else accesses during this call.
    let inst = unsafe { &mut *(c as *mut T) };
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(r) => status(r),
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            // Logging itself must not unwind either.
            catch_unwind(AssertUnwindSafe(|| inst.on_panic(f, &text))).unwrap_or(fmi2Status::fmi2Fatal)
        }
    }
}

/// Defines the 34 `fmi2*` C symbols of the FMI 2.0 common and Co-Simulation API for model `$m`
/// (a type implementing [`FmuModel`](crate::FmuModel)), in a module `fmi2_exports`. Invoke once
/// per cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($m:ty) => {
        #[allow(non_snake_case)]
        pub mod fmi2_exports {
            use super::*;
            use $crate::exports::with;
            use $crate::ffi::*;
            use $crate::instance::Instance;
            use ::std::panic::{AssertUnwindSafe, catch_unwind};
            type M = $m;

            $crate::__fmi2_functions! { safe:
                fn fmi2GetTypesPlatform() -> fmi2String {
                    TYPES_PLATFORM.as_ptr()
                }
                fn fmi2GetVersion() -> fmi2String {
                    VERSION.as_ptr()
                }
            }
            $crate::__fmi2_functions! { unsafe:
                /// # Safety
                /// As for [`with`]; `categories` NULL or n valid string pointers.
                fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: size_t, categories: *const fmi2String) -> fmi2Status {
                    // SAFETY: n pointers, each NULL or a valid C string, by the caller's contract.
                    let cats: Option<Vec<Option<&str>>> =
                        unsafe { slice(categories, n) }.map(|s| s.iter().map(|&p| unsafe { c_str(p) }).collect());
                    // SAFETY: as for `with`.
                    unsafe {
                        with::<M>(c, "fmi2SetDebugLogging", |i| {
                            i.set_debug_logging(on != fmi2False, cats.as_deref())
                        })
                    }
                }
                /// # Safety
                /// The arguments of fmi2Instantiate as the standard defines them: each pointer NULL or valid.
                fn fmi2Instantiate(instance_name: fmi2String, fmu_type: fmi2Type, guid: fmi2String, _resource_location: fmi2String, functions: *const fmi2CallbackFunctions, _visible: fmi2Boolean, logging_on: fmi2Boolean) -> fmi2Component {
                    let r = catch_unwind(|| {
                        // SAFETY: NULL or valid NUL-terminated strings and a valid callback struct, by the
                        // caller's contract; the struct is only read during this call (its fields are copied).
                        let (name, guid, functions) = unsafe { (c_str(instance_name), c_str(guid), functions.as_ref()) };
                        match Instance::<M>::instantiate(name, fmu_type, guid, functions, logging_on != fmi2False) {
                            Some(b) => Box::into_raw(b) as fmi2Component,
                            None => std::ptr::null_mut(),
                        }
                    });
                    r.unwrap_or(std::ptr::null_mut())
                }
                /// # Safety
                /// `c` as for [`with`]; it is invalid afterwards.
                fn fmi2FreeInstance(c: fmi2Component) {
                    if c.is_null() {
                        return;
                    }
                    // SAFETY: `c` came from Box::into_raw in `instantiate` and is freed exactly once, here (the
                    // importer must not use it afterwards). Dropping frees its FMU states too.
                    let b = unsafe { Box::from_raw(c as *mut Instance<M>) };
                    let _ = catch_unwind(AssertUnwindSafe(move || drop(b)));
                }
                /// # Safety
                /// As for [`with`].
                fn fmi2SetupExperiment(c: fmi2Component, _tolerance_defined: fmi2Boolean, _tolerance: fmi2Real, start: fmi2Real, stop_defined: fmi2Boolean, stop: fmi2Real) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe {
                        with::<M>(c, "fmi2SetupExperiment", |i| {
                            i.setup_experiment(start, stop_defined != fmi2False, stop)
                        })
                    }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2EnterInitializationMode", |i| i.enter_initialization_mode()) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode()) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2Terminate", |i| i.terminate()) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2Reset", |i| i.reset()) }
                }
                /// # Safety
                /// As for [`with`]; `vr` and `value` NULL or arrays of `nvr` elements.
                fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2Real) -> fmi2Status {
                    // SAFETY: as documented; the arrays do not overlap the instance.
                    unsafe { with::<M>(c, "fmi2GetReal", |i| i.get_real(slice(vr, nvr), slice_mut(value, nvr))) }
                }
                /// # Safety
                /// As for [`get_real`].
                fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2Integer) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2GetInteger", |i| {
                            i.get_integer(slice(vr, nvr), slice_mut(value, nvr))
                        })
                    }
                }
                /// # Safety
                /// As for [`get_real`]; no value is written.
                fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2Boolean) -> fmi2Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2GetBoolean", |i| {
                            i.no_variables_of_type("fmi2GetBoolean", $crate::lifecycle::allowed::GET, slice(vr, nvr), ok)
                        })
                    }
                }
                /// # Safety
                /// As for [`get_real`]; no value is written.
                fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2String) -> fmi2Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2GetString", |i| {
                            i.no_variables_of_type("fmi2GetString", $crate::lifecycle::allowed::GET, slice(vr, nvr), ok)
                        })
                    }
                }
                /// # Safety
                /// As for [`get_real`].
                fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2Real) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe { with::<M>(c, "fmi2SetReal", |i| i.set_real(slice(vr, nvr), slice(value, nvr))) }
                }
                /// # Safety
                /// As for [`get_real`].
                fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2Integer) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2SetInteger", |i| {
                            i.set_integer(slice(vr, nvr), slice(value, nvr))
                        })
                    }
                }
                /// # Safety
                /// As for [`get_real`]; no value is read.
                fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2Boolean) -> fmi2Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2SetBoolean", |i| {
                            i.no_variables_of_type("fmi2SetBoolean", $crate::lifecycle::allowed::SET, slice(vr, nvr), ok)
                        })
                    }
                }
                /// # Safety
                /// As for [`get_real`]; no value is read.
                fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2String) -> fmi2Status {
                    let ok = nvr == 0 || !value.is_null();
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2SetString", |i| {
                            i.no_variables_of_type("fmi2SetString", $crate::lifecycle::allowed::SET, slice(vr, nvr), ok)
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `state` NULL or a valid pointer to an fmi2FMUstate.
                fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2GetFMUstate", |i| {
                            let Some(slot) = state.as_mut() else {
                                return Err(i.reject("fmi2GetFMUstate", "FMUstate is NULL"));
                            };
                            let existing = (!slot.is_null()).then_some(*slot as usize);
                            let h = i.get_fmu_state(existing)?;
                            *slot = h as fmi2FMUstate;
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]. The state is only looked up by its address, never dereferenced.
                fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2SetFMUstate", |i| i.set_fmu_state(state as usize)) }
                }
                /// # Safety
                /// As for [`get_fmu_state`].
                fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2FreeFMUstate", |i| {
                            let Some(slot) = state.as_mut() else {
                                return Err(i.reject("fmi2FreeFMUstate", "FMUstate is NULL"));
                            };
                            let h = (!slot.is_null()).then_some(*slot as usize);
                            i.free_fmu_state(h)?;
                            *slot = std::ptr::null_mut();
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `size` NULL or valid for a write.
                fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut size_t) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2SerializedFMUstateSize", |i| {
                            let n = i.serialized_size(state as usize)?;
                            match size.as_mut() {
                                Some(s) => {
                                    *s = n;
                                    Ok(())
                                }
                                None => Err(i.reject("fmi2SerializedFMUstateSize", "size is NULL")),
                            }
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `bytes` NULL or `size` writable bytes.
                fn fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: size_t) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2SerializeFMUstate", |i| {
                            let out = if bytes.is_null() {
                                None
                            } else {
                                slice_mut(bytes as *mut u8, size)
                            };
                            i.serialize_fmu_state(state as usize, out)
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `bytes` NULL or `size` readable bytes; `state` NULL or valid for a write.
                fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: size_t, state: *mut fmi2FMUstate) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2DeSerializeFMUstate", |i| {
                            let Some(slot) = state.as_mut() else {
                                return Err(i.reject("fmi2DeSerializeFMUstate", "FMUstate is NULL"));
                            };
                            let input = if bytes.is_null() {
                                None
                            } else {
                                slice(bytes as *const u8, size)
                            };
                            let existing = (!slot.is_null()).then_some(*slot as usize);
                            let h = i.deserialize_fmu_state(input, existing)?;
                            *slot = h as fmi2FMUstate;
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; nothing is read or written through the arrays.
                fn fmi2GetDirectionalDerivative(c: fmi2Component, _unknown: *const fmi2ValueReference, _n_unknown: size_t, _known: *const fmi2ValueReference, _n_known: size_t, _dv_known: *const fmi2Real, _dv_unknown: *mut fmi2Real) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2GetDirectionalDerivative", |i| i.get_directional_derivative()) }
                }
                /// # Safety
                /// As for [`get_real`], with `order` an array of `nvr` too.
                fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2SetRealInputDerivatives", |i| {
                            i.set_real_input_derivatives(slice(vr, nvr), slice(order, nvr), slice(value, nvr))
                        })
                    }
                }
                /// # Safety
                /// As for [`get_real`], with `order` an array of `nvr` too.
                fn fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2GetRealOutputDerivatives", |i| {
                            i.get_real_output_derivatives(slice(vr, nvr), slice(order, nvr), slice_mut(value, nvr))
                        })
                    }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi2DoStep(c: fmi2Component, tc: fmi2Real, h: fmi2Real, _no_prior: fmi2Boolean) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2DoStep", |i| i.do_step(tc, h)) }
                }
                /// # Safety
                /// As for [`with`].
                fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                    // SAFETY: as for `with`.
                    unsafe { with::<M>(c, "fmi2CancelStep", |i| i.cancel_step()) }
                }
                /// # Safety
                /// As for [`with`]; `value` NULL or valid for a write.
                fn fmi2GetStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
                    // SAFETY: as for `with`; nothing is written (the call never succeeds).
                    unsafe {
                        with::<M>(c, "fmi2GetStatus", |i| {
                            i.get_status("fmi2GetStatus", kind, !value.is_null())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `value` NULL or valid for a write.
                fn fmi2GetRealStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2GetRealStatus", |i| {
                            let v = i.get_real_status(kind, !value.is_null())?;
                            *value = v;
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `value` NULL or valid for a write.
                fn fmi2GetIntegerStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
                    // SAFETY: as for `with`; nothing is written (there is no integer status).
                    unsafe {
                        with::<M>(c, "fmi2GetIntegerStatus", |i| {
                            i.get_status("fmi2GetIntegerStatus", kind, !value.is_null())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `value` NULL or valid for a write.
                fn fmi2GetBooleanStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
                    // SAFETY: as documented.
                    unsafe {
                        with::<M>(c, "fmi2GetBooleanStatus", |i| {
                            let v = i.get_boolean_status(kind, !value.is_null())?;
                            *value = v as fmi2Boolean;
                            Ok(())
                        })
                    }
                }
                /// # Safety
                /// As for [`with`]; `value` NULL or valid for a write.
                fn fmi2GetStringStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
                    // SAFETY: as for `with`; nothing is written (there is no string status).
                    unsafe {
                        with::<M>(c, "fmi2GetStringStatus", |i| {
                            i.get_status("fmi2GetStringStatus", kind, !value.is_null())
                        })
                    }
                }
            }
        }
    };
}

/// The `#[no_mangle] extern "C"` form of each function of [`export_fmi2!`](crate::export_fmi2).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_functions {
    (safe: $($(#[$a:meta])* fn $name:ident($($arg:ident: $ty:ty),*) $(-> $ret:ty)? $body:block)*) => {
        $($(#[$a])* #[unsafe(no_mangle)] pub extern "C" fn $name($($arg: $ty),*) $(-> $ret)? $body)*
    };
    (unsafe: $($(#[$a:meta])* fn $name:ident($($arg:ident: $ty:ty),*) $(-> $ret:ty)? $body:block)*) => {
        $($(#[$a])* #[unsafe(no_mangle)] pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? $body)*
    };
}
