//! The lifecycle of an instance: the states of the FMI 2.0 Co-Simulation state machine (and the
//! one state FMI 3.0 adds to them, event mode) and, from the FMI 2.0 state table (section 4.2.4),
//! the states in which each function may be called and the variables that may be set in each.

use crate::variables::{Causality, Initial, Variability, Variable};

/// The states of the FMI 2.0 Co-Simulation state machine (section 4.2.4 of the standard).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum LifeState {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    /// Only with asynchronous steps, which this layer never runs.
    StepInProgress = 3,
    /// Only after fmi2Discard from fmi2DoStep, which this layer never returns.
    StepFailed = 4,
    /// Only after fmi2CancelStep, which is never legal here (no step is ever in progress).
    StepCanceled = 5,
    Terminated = 6,
    Error = 7,
    Fatal = 8,
    /// FMI 3.0 only (section 2.3.5): between fmi3EnterEventMode (or fmi3ExitInitializationMode
    /// with event mode used) and fmi3EnterStepMode. FMI 3.0's step mode is [`Self::StepComplete`].
    EventMode = 9,
}

impl LifeState {
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }

    pub const fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "instantiated",
            Self::InitializationMode => "initializationMode",
            Self::StepComplete => "stepComplete",
            Self::StepInProgress => "stepInProgress",
            Self::StepFailed => "stepFailed",
            Self::StepCanceled => "stepCanceled",
            Self::Terminated => "terminated",
            Self::Error => "error",
            Self::Fatal => "fatal",
            Self::EventMode => "eventMode",
        }
    }

    pub(crate) fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            0 => Self::Instantiated,
            1 => Self::InitializationMode,
            2 => Self::StepComplete,
            3 => Self::StepInProgress,
            4 => Self::StepFailed,
            5 => Self::StepCanceled,
            6 => Self::Terminated,
            7 => Self::Error,
            8 => Self::Fatal,
            9 => Self::EventMode,
            _ => return None,
        })
    }
}

/// The states in which each function may be called, from the state table of the FMI 2.0
/// standard (Co-Simulation, section 4.2.4). fmi2GetTypesPlatform, fmi2GetVersion and
/// fmi2Instantiate take no instance.
pub mod allowed {
    use super::LifeState::*;

    const I: u16 = Instantiated.bit();
    const IM: u16 = InitializationMode.bit();
    const SC: u16 = StepComplete.bit();
    const SIP: u16 = StepInProgress.bit();
    const SF: u16 = StepFailed.bit();
    const SCA: u16 = StepCanceled.bit();
    const T: u16 = Terminated.bit();
    const E: u16 = Error.bit();

    pub const SET_DEBUG_LOGGING: u16 = I | IM | SC | SIP | SF | SCA | T | E;
    pub const FREE_INSTANCE: u16 = I | IM | SC | SF | SCA | T | E;
    pub const SETUP_EXPERIMENT: u16 = I;
    pub const ENTER_INITIALIZATION_MODE: u16 = I;
    pub const EXIT_INITIALIZATION_MODE: u16 = IM;
    pub const TERMINATE: u16 = SC | SF;
    pub const RESET: u16 = I | IM | SC | SF | SCA | T | E;
    pub const GET: u16 = IM | SC | SF | SCA | T | E;
    pub const SET: u16 = I | IM | SC;
    pub const FMU_STATE: u16 = I | IM | SC | SF | SCA | T | E;
    pub const GET_DIRECTIONAL_DERIVATIVE: u16 = IM | SC | SF | SCA | T | E;
    pub const SET_REAL_INPUT_DERIVATIVES: u16 = I | IM | SC;
    pub const GET_REAL_OUTPUT_DERIVATIVES: u16 = SC | SF | SCA | T | E;
    pub const DO_STEP: u16 = SC;
    pub const CANCEL_STEP: u16 = SIP;
    pub const GET_STATUS: u16 = SC | SIP | SF | T;
    /// The states of FMI 2.0's state machine (all but FMI 3.0's event mode).
    pub const FMI2_STATES: u16 = I | IM | SC | SIP | SF | SCA | T | E | Fatal.bit();
}

/// Whether a variable may be set in state `life`: conditions 1, 3 and 6 of the Co-Simulation state
/// table of FMI 2.0 (section 4.2.4). Instantiated: variability != constant with initial = exact
/// or approx; initialization mode: those with initial = exact, and inputs; stepComplete: inputs
/// and tunable parameters (fixed parameters are fixed from then on). One leniency: inputs are
/// accepted in the instantiated state too (the standard leaves them out because they have no
/// initial attribute; FMPy sets input start values there). FMI 3.0's rules are the same with its
/// event mode as stepComplete (section 2.3.5: inputs and tunable parameters), and inputs, whose
/// initial is exact there, settable when instantiated by the rule itself.
#[inline]
pub(crate) fn settable(life: LifeState, var: &Variable) -> bool {
    let exact_or_approx = matches!(var.initial, Some(Initial::Exact | Initial::Approx));
    var.variability != Variability::Constant
        && match life {
            LifeState::Instantiated => exact_or_approx || var.causality == Causality::Input,
            LifeState::InitializationMode => var.initial == Some(Initial::Exact) || var.causality == Causality::Input,
            LifeState::StepComplete | LifeState::EventMode => {
                var.causality == Causality::Input
                    || (var.causality == Causality::Parameter && var.variability == Variability::Tunable)
            }
            _ => false,
        }
}

/// Why `var` may not be set in the state called `state` (where [`settable`] is false).
pub(crate) fn not_settable(state: &str, var: &Variable) -> String {
    format!(
        "{} ({} {}) cannot be set in state {state}",
        var.name,
        var.variability.xml(),
        var.causality.xml(),
    )
}
