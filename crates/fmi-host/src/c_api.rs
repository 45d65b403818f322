//! The C types and functions of the FMI 2.0 headers (fmi2TypesPlatform.h, fmi2FunctionTypes.h),
//! written here from the standard and not taken from the workspace's layer: the host must not
//! trust the implementation it tests.

use std::ffi::{c_char, c_int, c_void};

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;
pub const MODEL_EXCHANGE: c_int = 0;
pub const CO_SIMULATION: c_int = 1;
// fmi2StatusKind
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

pub fn status_name(s: Status) -> String {
    match s {
        OK => "fmi2OK".into(),
        WARNING => "fmi2Warning".into(),
        DISCARD => "fmi2Discard".into(),
        ERROR => "fmi2Error".into(),
        FATAL => "fmi2Fatal".into(),
        PENDING => "fmi2Pending".into(),
        other => format!("<invalid status {other}>"),
    }
}

/// `fmi2CallbackLogger`: a C variadic. Stable Rust may call and store such pointers, not define
/// the function, hence src/logger.c.
pub type LoggerFn = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: Option<LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub component_environment: *mut c_void,
}

type Vr = u32;
macro_rules! fmi_fns {
    ($($field:ident = $sym:literal : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The 34 functions of the FMI 2.0 common and Co-Simulation API, resolved by name.
        pub struct Fns { $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)* }
        /// Every exported name, in the order of the FMI 2.0 state table.
        pub const ALL_FUNCTIONS: &[&str] = &[$($sym),*];
        impl Fns {
            /// Every function from `lib`, or a panic naming the one it does not export.
            pub fn load(lib: &libloading::Library) -> Fns {
                // SAFETY: each symbol is declared with the exact C signature of fmi2Functions.h.
                unsafe {
                    Fns { $($field: *lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(concat!($sym, "\0").as_bytes())
                        .unwrap_or_else(|e| panic!("the FMU does not export {}: {e}", $sym)),)* }
                }
            }
        }
    };
}

fmi_fns! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(Component, c_int, usize, *const *const c_char) -> Status;
    instantiate = "fmi2Instantiate": fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component;
    free_instance = "fmi2FreeInstance": fn(Component);
    setup_experiment = "fmi2SetupExperiment": fn(Component, c_int, f64, f64, c_int, f64) -> Status;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Component) -> Status;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Component) -> Status;
    terminate = "fmi2Terminate": fn(Component) -> Status;
    reset = "fmi2Reset": fn(Component) -> Status;
    get_real = "fmi2GetReal": fn(Component, *const Vr, usize, *mut f64) -> Status;
    get_integer = "fmi2GetInteger": fn(Component, *const Vr, usize, *mut c_int) -> Status;
    get_boolean = "fmi2GetBoolean": fn(Component, *const Vr, usize, *mut c_int) -> Status;
    get_string = "fmi2GetString": fn(Component, *const Vr, usize, *mut *const c_char) -> Status;
    set_real = "fmi2SetReal": fn(Component, *const Vr, usize, *const f64) -> Status;
    set_integer = "fmi2SetInteger": fn(Component, *const Vr, usize, *const c_int) -> Status;
    set_boolean = "fmi2SetBoolean": fn(Component, *const Vr, usize, *const c_int) -> Status;
    set_string = "fmi2SetString": fn(Component, *const Vr, usize, *const *const c_char) -> Status;
    get_fmu_state = "fmi2GetFMUstate": fn(Component, *mut *mut c_void) -> Status;
    set_fmu_state = "fmi2SetFMUstate": fn(Component, *mut c_void) -> Status;
    free_fmu_state = "fmi2FreeFMUstate": fn(Component, *mut *mut c_void) -> Status;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Component, *mut c_void, *mut usize) -> Status;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Component, *mut c_void, *mut u8, usize) -> Status;
    de_serialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Component, *const u8, usize, *mut *mut c_void) -> Status;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Status;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Component, *const Vr, usize, *const c_int, *const f64) -> Status;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Component, *const Vr, usize, *const c_int, *mut f64) -> Status;
    do_step = "fmi2DoStep": fn(Component, f64, f64, c_int) -> Status;
    cancel_step = "fmi2CancelStep": fn(Component) -> Status;
    get_status = "fmi2GetStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_real_status = "fmi2GetRealStatus": fn(Component, c_int, *mut f64) -> Status;
    get_integer_status = "fmi2GetIntegerStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_string_status = "fmi2GetStringStatus": fn(Component, c_int, *mut *const c_char) -> Status;
}
