//! The C types of the FMI 2.0 headers (fmi2TypesPlatform.h, fmi2FunctionTypes.h), written by hand,
//! and the one place where the importer's logger is called.

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
/// The headers' `size_t` (array lengths and byte counts), the C type of the platform.
pub type size_t = libc::size_t;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// "default": the types above are those of the standard's default platform.
pub const TYPES_PLATFORM: &CStr = c"default";
pub const VERSION: &CStr = c"2.0";

/// fmi2Status. It arrives from and goes to C as an int.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5,
}

/// fmi2Type as the int it arrives as (validated before use).
pub type fmi2Type = c_int;
pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;

/// fmi2StatusKind as the int it arrives as.
pub type fmi2StatusKind = c_int;
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2Terminated: fmi2StatusKind = 3;

/// The importer's logger: a C variadic whose `message` is a printf format.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(env: fmi2ComponentEnvironment, status: fmi2Status)>;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// The importer's logger and environment, kept by an instance for its lifetime.
pub struct Logger {
    logger: unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
    env: fmi2ComponentEnvironment,
}

// SAFETY: the logger is a plain C function pointer and `env` an opaque token that we never
// dereference; we only hand it back to the importer's logger. FMI 2.0 lets an importer call an
// instance from any thread (one call at a time), so moving the instance between threads is what
// the standard expects; thread safety of the callback itself is the importer's contract.
unsafe impl Send for Logger {}

impl Logger {
    /// The logger of a callback struct, `None` without one.
    pub fn new(functions: &fmi2CallbackFunctions) -> Option<Self> {
        functions.logger.map(|logger| Self {
            logger,
            env: functions.componentEnvironment,
        })
    }

    /// Calls the importer's logger with format "%s" and `message`, so that no '%' in the text is
    /// ever read as a conversion. Interior NUL bytes are replaced.
    pub fn log(&self, instance_name: &CStr, status: fmi2Status, category: &CStr, message: &str) {
        let text = CString::new(message.replace('\0', "?")).unwrap_or_default();
        // SAFETY: the logger comes from the importer's fmi2CallbackFunctions and has the C
        // signature declared above. Every pointer passed is a valid NUL-terminated string that
        // lives until the call returns; the one variadic argument is a `const char*` matching
        // the "%s" format, and `env` is the importer's own componentEnvironment.
        unsafe {
            (self.logger)(
                self.env,
                instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        }
    }
}

/// A C string argument as &str: `None` for NULL or non-UTF-8.
///
/// # Safety
/// `s` is NULL or points to a NUL-terminated string valid for the duration of the call.
pub unsafe fn c_str<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// A C array argument as a slice: empty for n = 0 (the pointer may then be NULL), `None` for a
/// NULL pointer with n > 0.
///
/// # Safety
/// For n > 0, `p` is NULL or points to n valid, initialised elements that nothing writes during
/// the call.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL, n elements valid by the caller's contract, size checked above.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A C output array as a mutable slice: empty for n = 0, `None` for NULL with n > 0.
///
/// # Safety
/// For n > 0, `p` is NULL or points to n writable elements that nothing else accesses during the
/// call.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL, n writable elements by the caller's contract, size checked above.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}
