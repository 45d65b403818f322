//! The C types of the FMI 3.0 headers (fmi3PlatformTypes.h, fmi3FunctionTypes.h), written by
//! hand, and the one place where the importer's logger (fmi3LogMessageCallback) is called.
//! Booleans arrive as the byte C99's `bool` is, read as nonzero or not, so that a host's stray
//! value is no undefined behaviour here.

use fmi2::ffi::fmi2Status;
use fmi2::logging::Sink;
use std::ffi::{CStr, CString, c_char, c_int, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C99 `bool`, one byte: 0 is false, anything else true (written 0 or 1).
pub type fmi3Boolean = u8;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = fmi3Boolean;
/// The headers' `size_t`.
pub type size_t = libc::size_t;

pub const fmi3True: fmi3Boolean = 1;
pub const fmi3False: fmi3Boolean = 0;

pub const VERSION: &CStr = c"3.0";

/// fmi3Status, an int in C.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi3Status {
    fmi3OK = 0,
    fmi3Warning = 1,
    fmi3Discard = 2,
    fmi3Error = 3,
    fmi3Fatal = 4,
}

impl From<fmi2Status> for fmi3Status {
    /// The core's status as FMI 3.0's, which numbers OK to Fatal alike (FMI 3.0 has no Pending,
    /// which the core never returns to an FMI 3.0 call).
    fn from(s: fmi2Status) -> Self {
        match s {
            fmi2Status::fmi2OK => Self::fmi3OK,
            fmi2Status::fmi2Warning => Self::fmi3Warning,
            fmi2Status::fmi2Discard => Self::fmi3Discard,
            fmi2Status::fmi2Error | fmi2Status::fmi2Pending => Self::fmi3Error,
            fmi2Status::fmi2Fatal => Self::fmi3Fatal,
        }
    }
}

/// fmi3DependencyKind, an int in C.
pub type fmi3DependencyKind = c_int;
pub const fmi3Dependent: fmi3DependencyKind = 5;

/// fmi3IntervalQualifier, an int in C.
pub type fmi3IntervalQualifier = c_int;

pub type fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(env: fmi3InstanceEnvironment, status: fmi3Status, category: fmi3String, message: fmi3String),
>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(env: fmi3InstanceEnvironment)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        env: fmi3InstanceEnvironment,
        intermediate_update_time: fmi3Float64,
        intermediate_variable_set_requested: fmi3Boolean,
        intermediate_variable_get_allowed: fmi3Boolean,
        intermediate_step_finished: fmi3Boolean,
        can_return_early: fmi3Boolean,
        early_return_requested: *mut fmi3Boolean,
        early_return_time: *mut fmi3Float64,
    ),
>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// The importer's logMessage and instanceEnvironment, kept by an instance for its lifetime; a
/// NULL logMessage (which FMI 3.0 allows) drops every line.
pub struct Logger {
    logger: fmi3LogMessageCallback,
    env: fmi3InstanceEnvironment,
}

// SAFETY: the logger is a plain C function pointer and `env` an opaque token that we never
// dereference; we only hand it back to the importer's logger. FMI 3.0 lets an importer call an
// instance from any thread (one call at a time), so moving the instance between threads is what
// the standard expects; thread safety of the callback itself is the importer's contract.
unsafe impl Send for Logger {}

impl Logger {
    pub fn new(logger: fmi3LogMessageCallback, env: fmi3InstanceEnvironment) -> Self {
        Self { logger, env }
    }
}

impl Sink for Logger {
    /// One message: its `#` doubled, since FMI 3.0 reads `#vr#` in a message as a variable
    /// (section 2.3.1); interior NUL bytes replaced. FMI 3.0's logger takes no instance name.
    fn log(&self, _instance_name: &CStr, status: fmi2Status, category: &CStr, message: &str) {
        let Some(logger) = self.logger else { return };
        let text = CString::new(message.replace('\0', "?").replace('#', "##")).unwrap_or_default();
        // SAFETY: the logger comes from the importer's fmi3InstantiateCoSimulation and has the C
        // signature declared above. Every pointer passed is a valid NUL-terminated string that
        // lives until the call returns, and `env` is the importer's own instanceEnvironment.
        unsafe { logger(self.env, status.into(), category.as_ptr(), text.as_ptr()) }
    }
}

/// Writes `v` through `p` if `p` is not NULL; whether it could.
///
/// # Safety
/// `p` is NULL or valid for a write of a `T`.
pub unsafe fn put<T>(p: *mut T, v: T) -> bool {
    // SAFETY: non-NULL pointers are valid for a write by the caller's contract.
    match unsafe { p.as_mut() } {
        Some(slot) => {
            *slot = v;
            true
        }
        None => false,
    }
}
