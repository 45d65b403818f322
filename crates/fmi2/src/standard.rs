//! What an instance's core takes from the standard it serves: the states in which its calls are
//! legal, where a failed call leaves it, what its states are called, and the frame of its
//! serialized FMU states. [`FMI2`] is FMI 2.0's; an FMI 3.0 layer on the same core brings its own.
//! The core ([`crate::Instance`]) checks, dispatches and logs the same way for both.

use crate::fmu_state::Frame;
use crate::lifecycle::{LifeState, allowed};
use crate::variables::VarType;

/// The states (bit masks of [`LifeState::bit`]) in which each call of the core is legal.
#[derive(Clone, Copy, Debug)]
pub struct Allowed {
    pub set_debug_logging: u16,
    pub enter_initialization: u16,
    pub exit_initialization: u16,
    pub get: u16,
    pub set: u16,
    pub output_derivatives: u16,
    pub do_step: u16,
    pub terminate: u16,
    pub reset: u16,
    pub fmu_state: u16,
}

/// One standard's side of an instance.
#[derive(Clone, Copy, Debug)]
pub struct Standard {
    /// Where a call that returns an error leaves the instance (fatal stays fatal): FMI 2.0's error
    /// state; FMI 3.0's terminated (section 2.3.1).
    pub error_state: LifeState,
    /// A state's name in the standard's state machine.
    pub state_name: fn(LifeState) -> &'static str,
    pub allowed: Allowed,
    /// The frame of the serialized FMU states.
    pub frame: Frame,
    /// The names of the capabilities to get and set, and to serialize, FMU states.
    pub state_capabilities: [&'static str; 2],
    /// The names of the types of Real and of Integer variables.
    pub type_names: [&'static str; 2],
    /// Whether the lines of a failed call reach the logger whatever the debug logging (FMI 3.0);
    /// FMI 2.0 lets fmi2SetDebugLogging switch them off.
    pub errors_always_logged: bool,
}

impl Standard {
    /// The name of `ty` in this standard.
    pub fn type_name(&self, ty: VarType) -> &'static str {
        match ty {
            VarType::Real => self.type_names[0],
            VarType::Integer => self.type_names[1],
        }
    }
}

/// FMI 2.0 Co-Simulation: the state table of section 4.2.4 ([`allowed`]) and the layout of
/// `fmu_state` (magic `FMI2STAT`, version 1).
pub const FMI2: Standard = Standard {
    error_state: LifeState::Error,
    state_name: LifeState::name,
    allowed: Allowed {
        set_debug_logging: allowed::SET_DEBUG_LOGGING,
        enter_initialization: allowed::ENTER_INITIALIZATION_MODE,
        exit_initialization: allowed::EXIT_INITIALIZATION_MODE,
        get: allowed::GET,
        set: allowed::SET,
        output_derivatives: allowed::GET_REAL_OUTPUT_DERIVATIVES,
        do_step: allowed::DO_STEP,
        terminate: allowed::TERMINATE,
        reset: allowed::RESET,
        fmu_state: allowed::FMU_STATE,
    },
    frame: Frame {
        magic: b"FMI2STAT",
        version: 1,
        known: allowed::FMI2_STATES,
        held: allowed::FMI2_STATES & !(LifeState::Fatal.bit() | LifeState::StepInProgress.bit()),
    },
    state_capabilities: ["canGetAndSetFMUstate", "canSerializeFMUstate"],
    type_names: [VarType::Real.xml(), VarType::Integer.xml()],
    errors_always_logged: false,
};
