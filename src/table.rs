//! The ASST variable table: the single source of modelDescription.xml (build.rs), the GUID, and
//! the get/set dispatch of the FMU (src/adapter). build.rs compiles this very file as a module
//! (with the layer and the model as build-dependencies), so it uses nothing of this crate.
//!
//! Value references are unique over all types: inputs 0-3, Real outputs 10-27, parameters
//! 100-110, calculated parameters 200-203, Integer outputs 300-303.

use fmi2::variables::{Capabilities, Causality, Initial, ModelInfo, SimpleType, Unit, VarType, Variability, Variable};

/// Value references, by variable (the table below uses these; the FMU dispatches on them).
pub mod vr {
    pub const PHI_T: u32 = 0;
    pub const U_T: u32 = 1;
    pub const W_B: u32 = 2;
    pub const T_B: u32 = 3;
    pub const PHI_B: u32 = 10;
    pub const U_B: u32 = 11;
    pub const OMEGA_B: u32 = 12;
    pub const V_B: u32 = 13;
    pub const D_PHI: u32 = 14;
    pub const D_U: u32 = 15;
    pub const T_E: u32 = 16;
    pub const T_I: u32 = 17;
    pub const T_TOP: u32 = 18;
    pub const F_TOP: u32 = 19;
    pub const T_TOP_MEAN: u32 = 20;
    pub const F_TOP_MEAN: u32 = 21;
    pub const T_TOP0: u32 = 22;
    pub const F_TOP0: u32 = 23;
    pub const J_TT: u32 = 24;
    pub const J_TU: u32 = 25;
    pub const J_UT: u32 = 26;
    pub const J_UU: u32 = 27;
    pub const M_B: u32 = 100;
    pub const I_B: u32 = 101;
    pub const K_B: u32 = 102;
    pub const D_B: u32 = 103;
    pub const THETA: u32 = 104;
    pub const P: u32 = 105;
    pub const R_S: u32 = 106;
    pub const MU: u32 = 107;
    pub const G: u32 = 108;
    pub const OMEGA_T_START: u32 = 109;
    pub const V_T_START: u32 = 110;
    pub const ALPHA: u32 = 200;
    pub const R_I: u32 = 201;
    pub const M_EQ: u32 = 202;
    pub const T_A: u32 = 203;
    pub const STATE: u32 = 300;
    pub const N_ACTIVATIONS: u32 = 301;
    pub const N_TURNS: u32 = 302;
    pub const N_RETURNS: u32 = 303;
}

/// Units of the UnitDefinitions.
pub const UNITS: [Unit; 13] = [
    Unit {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
    },
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N.m",
        kg: 1,
        m: 2,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "kg.m2",
        kg: 1,
        m: 2,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "N/m",
        kg: 1,
        m: 0,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N.s/m",
        kg: 1,
        m: 0,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 1,
    },
    Unit {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "m/rad",
        kg: 0,
        m: 1,
        s: 0,
        rad: -1,
    },
    Unit {
        name: "kg.m",
        kg: 1,
        m: 1,
        s: 0,
        rad: 0,
    },
];

const fn real_type(
    name: &'static str,
    quantity: &'static str,
    unit: &'static str,
    description: &'static str,
) -> SimpleType {
    SimpleType {
        name,
        ty: VarType::Real,
        quantity,
        unit,
        description,
        min: None,
        max: None,
    }
}

/// Declared types of the TypeDefinitions.
pub const TYPES: [SimpleType; 15] = [
    real_type("Angle", "Angle", "rad", "Rotation angle"),
    real_type("Length", "Length", "m", "Length or axial displacement"),
    real_type("Force", "Force", "N", "Force"),
    real_type("Torque", "Torque", "N.m", "Torque"),
    real_type("Mass", "Mass", "kg", "Mass"),
    real_type(
        "Inertia",
        "MomentOfInertia",
        "kg.m2",
        "Moment of inertia about the tool axis",
    ),
    real_type(
        "TranslationalSpringConstant",
        "TranslationalSpringConstant",
        "N/m",
        "Axial spring stiffness",
    ),
    real_type(
        "TranslationalDampingConstant",
        "TranslationalDampingConstant",
        "N.s/m",
        "Axial damping coefficient",
    ),
    real_type("Acceleration", "Acceleration", "m/s2", "Acceleration"),
    real_type("AngularVelocity", "AngularVelocity", "rad/s", "Angular velocity"),
    real_type("Velocity", "Velocity", "m/s", "Velocity"),
    real_type(
        "LeadPerAngle",
        "",
        "m/rad",
        "Axial travel per radian of relative rotation",
    ),
    real_type("Coefficient", "", "", "Dimensionless coefficient"),
    real_type(
        "InertiaCoupling",
        "",
        "kg.m",
        "Load per unit acceleration between the angular and the axial motion",
    ),
    SimpleType {
        name: "ToolStateCode",
        ty: VarType::Integer,
        quantity: "",
        unit: "",
        description: "State of Table 1: 0 non-activated, 1 compression, 2 transient equilibrium, 3 expansion",
        min: Some(0.0),
        max: Some(3.0),
    },
];

const NO_DEPS: &[&str] = &[];

const fn input(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    start: f64,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        unit,
        declared_type: ty,
        description,
        start: Some(start),
        min: None,
        max: None,
        output_deps: NO_DEPS,
        initial_deps: NO_DEPS,
    }
}

const fn output(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    description: &'static str,
    output_deps: &'static [&'static str],
    initial_deps: &'static [&'static str],
) -> Variable {
    Variable {
        name,
        vr,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
        unit,
        declared_type: ty,
        description,
        start: None,
        min: None,
        max: None,
        output_deps,
        initial_deps,
    }
}

const fn int_output(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    description: &'static str,
    max: Option<f64>,
    output_deps: &'static [&'static str],
    initial_deps: &'static [&'static str],
) -> Variable {
    Variable {
        name,
        vr,
        ty: VarType::Integer,
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: Some(Initial::Calculated),
        unit: "",
        declared_type: ty,
        description,
        start: None,
        min: Some(0.0),
        max,
        output_deps,
        initial_deps,
    }
}

#[allow(clippy::too_many_arguments)]
const fn parameter(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    start: f64,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        unit,
        declared_type: ty,
        description,
        start: Some(start),
        min,
        max,
        output_deps: NO_DEPS,
        initial_deps: NO_DEPS,
    }
}

const fn calculated(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    description: &'static str,
    initial_deps: &'static [&'static str],
) -> Variable {
    Variable {
        name,
        vr,
        ty: VarType::Real,
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Calculated),
        unit,
        declared_type: ty,
        description,
        start: None,
        min: None,
        max: None,
        output_deps: NO_DEPS,
        initial_deps,
    }
}

// Dependencies. At a communication point (Outputs) an output depends directly on an input when
// setting that input changes it before the next step: Phi_b = Phi_t - dPhi and U_b = U_t - dU
// follow the top at once. The top's velocity is continuous (the FMU's own at the end of the last
// step), so omega_b and v_b do not follow a new sample; its acceleration over the coming step
// does (without input derivatives it comes from the sample history), and so does T_e of Eq (11)
// with r_i M_b U_t'' + I_b Phi_t'' + r_i W_b + T_b: T_top (Eq 7), F_top (Eq 6), the state (sign of
// Eq 14, activation when T_e > T_a) and the activation count follow T_e. T_top0, F_top0 and the
// interface inertia J leave the accelerations out but follow the state, which an activation at
// the communication point changes. dPhi, dU, T_i (Eq 12), the turn/return counts and the means
// over the last step are states of the motion: no direct feedthrough.
const D_PHI_T: &[&str] = &["Phi_t"];
const D_U_T: &[&str] = &["U_t"];
const D_ALL: &[&str] = &["Phi_t", "U_t", "W_b", "T_b"];
// At initialization the tool is at rest (dPhi = dPhi_dot = 0) and the knowns are the inputs and
// the parameters. r_i = r_s tan(theta - atan mu) (Eq 8), alpha = r_s tan theta (Eq 1),
// M_eq = M_b alpha r_i + I_b (Eq 9), T_a = r_i (P + M_b g) (Eq 13), T_e of Eq (11) with the top
// accelerations given as input derivatives (M_b, I_b).
const I_ALPHA: &[&str] = &["theta", "r_s"];
const I_R_I: &[&str] = &["theta", "r_s", "mu"];
const I_M_EQ: &[&str] = &["M_b", "I_b", "theta", "r_s", "mu"];
const I_T_A: &[&str] = &["M_b", "theta", "P", "r_s", "mu", "g"];
const I_T_E: &[&str] = &["W_b", "T_b", "M_b", "I_b", "theta", "r_s", "mu"];
// T_top, F_top, state, n_activations: T_e against T_a, and the acceleration (T_e - T_a) / M_eq.
const I_ACT: &[&str] = &["W_b", "T_b", "M_b", "I_b", "theta", "P", "r_s", "mu", "g"];
// The interface inertia: I_b, M_b, alpha, r_i and M_eq in the state holding, which T_e against T_a
// decides (a threshold, as for the Integer unknowns).
const I_J: &[&str] = I_ACT;

/// The ASST variables, sorted by value reference.
pub const VARIABLES: [Variable; 41] = [
    input(
        vr::PHI_T,
        "Phi_t",
        "Angle",
        "rad",
        0.0,
        "Rotation of the top section Phi_t, positive in the sense of drilling rotation",
    ),
    input(
        vr::U_T,
        "U_t",
        "Length",
        "m",
        0.0,
        "Axial displacement of the top section U_t, positive downwards",
    ),
    input(
        vr::W_B,
        "W_b",
        "Force",
        "N",
        8e4,
        "Weight on bit W_b: axial load of the rock on the bit, positive when it pushes the bit upwards (start: 8e4 N, the mean load of Section 4.1)",
    ),
    input(
        vr::T_B,
        "T_b",
        "Torque",
        "N.m",
        8e3,
        "Torque on bit T_b: the rock's resisting torque, positive against the rotation (start: 8e3 N.m, the mean load of Section 4.1)",
    ),
    output(
        vr::PHI_B,
        "Phi_b",
        "Angle",
        "rad",
        "Rotation of the lower part (BHA below the tool) Phi_b = Phi_t - dPhi",
        D_PHI_T,
        D_PHI_T,
    ),
    output(
        vr::U_B,
        "U_b",
        "Length",
        "m",
        "Axial displacement of the lower part U_b = U_t - dU, positive downwards",
        D_U_T,
        D_U_T,
    ),
    output(
        vr::OMEGA_B,
        "omega_b",
        "AngularVelocity",
        "rad/s",
        "Angular velocity of the lower part, dPhi_b/dt",
        NO_DEPS,
        &["omega_t_start"],
    ),
    output(
        vr::V_B,
        "v_b",
        "Velocity",
        "m/s",
        "Axial velocity of the lower part dU_b/dt, positive downwards",
        NO_DEPS,
        &["v_t_start"],
    ),
    output(
        vr::D_PHI,
        "dPhi",
        "Angle",
        "rad",
        "Relative rotation dPhi = Phi_t - Phi_b >= 0: the lag of the bit behind the top (Eq 1)",
        NO_DEPS,
        NO_DEPS,
    ),
    output(
        vr::D_U,
        "dU",
        "Length",
        "m",
        "Axial contraction of the tool dU = U_t - U_b = alpha dPhi >= 0 (Eq 1): the bit retracts by dU",
        NO_DEPS,
        NO_DEPS,
    ),
    output(
        vr::T_E,
        "T_e",
        "Torque",
        "N.m",
        "External torque compressing the tool, T_e = r_i M_b U_t'' + I_b Phi_t'' + r_i W_b + T_b (Eq 11)",
        D_ALL,
        I_T_E,
    ),
    output(
        vr::T_I,
        "T_i",
        "Torque",
        "N.m",
        "Internal torque that expands the tool, T_i = T_a + D_b alpha r_i dPhi' + K_b alpha r_i dPhi (Eq 12)",
        NO_DEPS,
        I_T_A,
    ),
    output(
        vr::T_TOP,
        "T_top",
        "Torque",
        "N.m",
        "Torque the top section passes to the lower part, I_b Phi_b'' + T_b (Eq 7), positive in the sense of rotation; the lower part acts on the top with its opposite",
        D_ALL,
        I_ACT,
    ),
    output(
        vr::F_TOP,
        "F_top",
        "Force",
        "N",
        "Axial force the top section passes to the lower part, M_b U_b'' - M_b g + W_b (Eq 6), positive downwards; the lower part acts on the top with its opposite",
        D_ALL,
        I_ACT,
    ),
    output(
        vr::T_TOP_MEAN,
        "T_top_mean",
        "Torque",
        "N.m",
        "T_top averaged over the last communication step, the impulses of the stops included: h T_top_mean is the angular momentum the tool passed up over the step, I_b (omega_b(t + h) - omega_b(t)) + int T_b (Eq 7 integrated); before the first step the value at the start",
        NO_DEPS,
        I_ACT,
    ),
    output(
        vr::F_TOP_MEAN,
        "F_top_mean",
        "Force",
        "N",
        "F_top averaged over the last communication step, the impulses of the stops included: M_b (v_b(t + h) - v_b(t)) / h - M_b g + mean W_b (Eq 6 integrated); before the first step the value at the start",
        NO_DEPS,
        I_ACT,
    ),
    output(
        vr::T_TOP0,
        "T_top0",
        "Torque",
        "N.m",
        "The part of T_top that does not depend on the top's accelerations: T_top = T_top0 + J_tt Phi_t'' + J_tu U_t'' in the state holding",
        D_ALL,
        I_ACT,
    ),
    output(
        vr::F_TOP0,
        "F_top0",
        "Force",
        "N",
        "The part of F_top that does not depend on the top's accelerations: F_top = F_top0 + J_ut Phi_t'' + J_uu U_t'' in the state holding",
        D_ALL,
        I_ACT,
    ),
    output(
        vr::J_TT,
        "J_tt",
        "Inertia",
        "kg.m2",
        "Interface inertia dT_top/dPhi_t'': I_b at rest, I_b M_b alpha r_i / M_eq activated",
        D_ALL,
        I_J,
    ),
    output(
        vr::J_TU,
        "J_tu",
        "InertiaCoupling",
        "kg.m",
        "Interface inertia dT_top/dU_t'': 0 at rest, -I_b r_i M_b / M_eq activated",
        D_ALL,
        I_J,
    ),
    output(
        vr::J_UT,
        "J_ut",
        "InertiaCoupling",
        "kg.m",
        "Interface inertia dF_top/dPhi_t'': 0 at rest, -M_b alpha I_b / M_eq activated",
        D_ALL,
        I_J,
    ),
    output(
        vr::J_UU,
        "J_uu",
        "Mass",
        "kg",
        "Interface inertia dF_top/dU_t'': M_b at rest, M_b I_b / M_eq activated",
        D_ALL,
        I_J,
    ),
    parameter(
        vr::M_B,
        "M_b",
        "Mass",
        "kg",
        1.11e4,
        Some(0.0),
        None,
        "Mass of the BHA below the tool M_b (Table 2), > 0",
    ),
    parameter(
        vr::I_B,
        "I_b",
        "Inertia",
        "kg.m2",
        60.8,
        Some(0.0),
        None,
        "Inertia of the BHA below the tool I_b (Table 2), > 0",
    ),
    parameter(
        vr::K_B,
        "K_b",
        "TranslationalSpringConstant",
        "N/m",
        9.5e5,
        Some(0.0),
        None,
        "Axial spring stiffness K_b (Table 2), > 0",
    ),
    parameter(
        vr::D_B,
        "D_b",
        "TranslationalDampingConstant",
        "N.s/m",
        0.0,
        Some(0.0),
        None,
        "Axial damping D_b (Table 2), >= 0",
    ),
    parameter(
        vr::THETA,
        "theta",
        "Angle",
        "rad",
        std::f64::consts::FRAC_PI_4,
        Some(0.0),
        Some(std::f64::consts::FRAC_PI_2),
        "Lead angle of the helical spline theta (Table 2); atan(mu) < theta < pi/2 so that r_i > 0",
    ),
    parameter(
        vr::P,
        "P",
        "Force",
        "N",
        1e5,
        Some(0.0),
        None,
        "Static pre-load of the spring P (Eq 2, Table 2), >= 0",
    ),
    parameter(
        vr::R_S,
        "r_s",
        "Length",
        "m",
        0.081,
        Some(0.0),
        None,
        "Mean radius of the spline thread r_s (Table 2), > 0",
    ),
    parameter(
        vr::MU,
        "mu",
        "Coefficient",
        "",
        0.19,
        Some(0.0),
        None,
        "Friction coefficient of the thread mu (Table 2), >= 0",
    ),
    parameter(
        vr::G,
        "g",
        "Acceleration",
        "m/s2",
        9.81,
        Some(0.0),
        None,
        "Gravitational acceleration g, >= 0",
    ),
    parameter(
        vr::OMEGA_T_START,
        "omega_t_start",
        "AngularVelocity",
        "rad/s",
        0.0,
        None,
        None,
        "Angular velocity of the top (and of the tool at rest with it) at the start when the master gives no input derivative (0: the top starts from rest)",
    ),
    parameter(
        vr::V_T_START,
        "v_t_start",
        "Velocity",
        "m/s",
        0.0,
        None,
        None,
        "Axial velocity of the top (and of the tool at rest with it) at the start when the master gives no input derivative, positive downwards",
    ),
    calculated(
        vr::ALPHA,
        "alpha",
        "LeadPerAngle",
        "m/rad",
        "Constraint constant alpha = r_s tan(theta): dU = alpha dPhi (Eq 1)",
        I_ALPHA,
    ),
    calculated(
        vr::R_I,
        "r_i",
        "Length",
        "m",
        "Effective radius of the internal constraint r_i = r_s tan(theta - atan(mu)) (Eq 8)",
        I_R_I,
    ),
    calculated(
        vr::M_EQ,
        "M_eq",
        "Inertia",
        "kg.m2",
        "Equivalent inertia M_eq = M_b alpha r_i + I_b (Eq 9)",
        I_M_EQ,
    ),
    calculated(
        vr::T_A,
        "T_a",
        "Torque",
        "N.m",
        "Activation torque T_a = r_i (P + M_b g) (Eq 13)",
        I_T_A,
    ),
    int_output(
        vr::STATE,
        "state",
        "ToolStateCode",
        "State of Table 1 holding just after the current time: 0 non-activated, 1 compression, 2 transient equilibrium (lasting), 3 expansion",
        Some(3.0),
        D_ALL,
        I_ACT,
    ),
    int_output(
        vr::N_ACTIVATIONS,
        "n_activations",
        "",
        "Number of activations since the start, re-activations at a return included",
        None,
        D_ALL,
        I_ACT,
    ),
    int_output(
        vr::N_TURNS,
        "n_turns",
        "",
        "Number of turns (dPhi' = 0 with dPhi > 0) since the start",
        None,
        NO_DEPS,
        NO_DEPS,
    ),
    int_output(
        vr::N_RETURNS,
        "n_returns",
        "",
        "Number of returns (plastic stops at dPhi = 0) since the start",
        None,
        NO_DEPS,
        NO_DEPS,
    ),
];

/// Everything modelDescription.xml says.
pub const MODEL_INFO: ModelInfo = ModelInfo {
    model_name: "ASST",
    model_identifier: "ASST",
    description: "Anti Stick-Slip Tool after 'Internal Mechanics of Anti Stick-Slip Tool': a helical spline with a pre-loaded spring between the top section and the BHA below, exact event-located solution of Eqs (1)-(16)",
    author: "ASST FMU project",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("asst ", env!("CARGO_PKG_VERSION"), " build.rs"),
    default_start: 0.0,
    default_stop: 5.0,
    default_step: 1e-3,
    // Inputs are quadratics over a step from derivatives of orders 1 and 2; T_top, F_top and the
    // motion of the lower part give their first derivative.
    capabilities: Capabilities {
        variable_step: true,
        max_input_derivative_order: 2,
        max_output_derivative_order: 1,
        get_and_set_state: true,
        serialize_state: true,
    },
    units: &UNITS,
    types: &TYPES,
    variables: &VARIABLES,
};
