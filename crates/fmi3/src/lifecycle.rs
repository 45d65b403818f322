//! FMI 3.0's side of the core ([`FMI3`]): the states of the Co-Simulation state machine that
//! this layer enters (sections 2.3 and 4.2: instantiated, initialization mode, event mode, step
//! mode, terminated, and fatal), where each call is legal, and the frame of its FMU states.
//! FMI 3.0's step mode is the core's stepComplete; an error leaves the instance terminated.

use fmi2::fmu_state::Frame;
use fmi2::lifecycle::LifeState::{self, *};
use fmi2::standard::{Allowed, Standard};

const I: u16 = Instantiated.bit();
const IM: u16 = InitializationMode.bit();
const EM: u16 = EventMode.bit();
const SM: u16 = StepComplete.bit();
const T: u16 = Terminated.bit();

/// Every state but fatal: the super state "FMU State Settable" (section 2.3.1).
pub const SETTABLE: u16 = I | IM | EM | SM | T;
/// fmi3Get{VariableType}: in every state (instantiated: the start values, section 2.3.2).
pub const GET: u16 = SETTABLE;
/// fmi3Set{VariableType}: before and during initialization, in event and step mode (which
/// variables, `fmi2::lifecycle`'s rule).
pub const SET: u16 = I | IM | EM | SM;
/// The functions of other interface types or capabilities, refused with a reason in any state.
pub const ANY: u16 = SETTABLE;
/// fmi3EnterEventMode and fmi3DoStep: step mode (section 4.2.1).
pub const STEP_MODE: u16 = SM;
/// fmi3EnterStepMode and fmi3UpdateDiscreteStates: event mode (sections 2.3.5, 4.2.1).
pub const EVENT_MODE: u16 = EM;
/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative (not provided): where they would be
/// legal.
pub const DERIVATIVES: u16 = IM | EM | SM | T;

/// A state's name in FMI 3.0's state machine.
pub fn state_name(life: LifeState) -> &'static str {
    match life {
        Instantiated => "Instantiated",
        InitializationMode => "InitializationMode",
        EventMode => "EventMode",
        StepComplete => "StepMode",
        Terminated => "Terminated",
        Fatal => "fatal",
        // Not states of FMI 3.0: the core never enters them for an FMI 3.0 instance.
        StepInProgress | StepFailed | StepCanceled | Error => life.name(),
    }
}

/// FMI 3.0 Co-Simulation, as this layer serves it.
pub const FMI3: Standard = Standard {
    error_state: Terminated,
    state_name,
    allowed: Allowed {
        set_debug_logging: SETTABLE,
        enter_initialization: I,
        exit_initialization: IM,
        get: GET,
        set: SET,
        // Section 4.2.1: in step mode, and terminated (section 2.3.8).
        output_derivatives: SM | T,
        do_step: STEP_MODE,
        // The super state Initialized (section 2.3.4).
        terminate: EM | SM,
        reset: SETTABLE,
        fmu_state: SETTABLE,
    },
    frame: Frame {
        magic: b"FMI3STAT",
        version: 1,
        known: SETTABLE | Fatal.bit(),
        held: SETTABLE,
    },
    state_capabilities: ["canGetAndSetFMUState", "canSerializeFMUState"],
    type_names: ["Float64", "Int32"],
    // Error logging always enabled: section 2.3.1 of the standard after 3.0.2
    // (modelica/fmi-standard#2097); docs/fmi3.md, the state machine.
    errors_always_logged: true,
};
