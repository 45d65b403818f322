//! The ASST variable table: the single source of modelDescription.xml (build.rs), the GUID and
//! the get/set dispatch of the FMU (src/adapter). Each variable is declared once: an input,
//! output or calculated parameter by one line below, whose getter is part of the line; a
//! physical parameter by its declaration in the model (`asst_model::PARAMETERS`: name, unit,
//! Table 2 value, range, description), at the value reference `PARAMETER_VRS` gives it. build.rs
//! compiles this very file as a module (with the layer and the model as build-dependencies), so
//! it uses nothing of this crate.
//!
//! Value references are unique over all types and never move (tests/value_references.rs): inputs
//! 0-3 and the rock's slopes and their point 400-411, Real outputs 10-50, the model's parameters 100-113 and
//! 116-117, the FMU's own 114-115, calculated parameters 200-205, Integer outputs 300-307.

use asst_model::{Derived, EventCounts, Outputs, PARAMETERS, Tool, ToolState};
pub use fmi2::variables::same;
use fmi2::variables::{Capabilities, ModelInfo, SimpleType, Unit, VarType, Variable, concat, parameters_at, sorted};

/// Value references, by variable (the table below uses these; the FMU dispatches on them). The
/// parameters of [`PARAMETERS`] take 100, 101, ... in their order.
pub mod vr {
    pub const PHI_T: u32 = 0;
    pub const U_T: u32 = 1;
    pub const W_B: u32 = 2;
    pub const T_B: u32 = 3;
    pub const DW_DPHI: u32 = 400;
    pub const DW_DOMEGA: u32 = 401;
    pub const DW_DU: u32 = 402;
    pub const DW_DV: u32 = 403;
    pub const DT_DPHI: u32 = 404;
    pub const DT_DOMEGA: u32 = 405;
    pub const DT_DU: u32 = 406;
    pub const DT_DV: u32 = 407;
    pub const PHI_B_ROCK: u32 = 408;
    pub const OMEGA_B_ROCK: u32 = 409;
    pub const U_B_ROCK: u32 = 410;
    pub const V_B_ROCK: u32 = 411;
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
    pub const W_TOP: u32 = 28;
    pub const W_BIT: u32 = 29;
    pub const W_G: u32 = 30;
    pub const DE_STORED: u32 = 31;
    pub const D_FRICTION: u32 = 32;
    pub const D_DAMPER: u32 = 33;
    pub const D_IMPACT: u32 = 34;
    pub const T_STOPS_MEAN: u32 = 35;
    pub const F_STOPS_MEAN: u32 = 36;
    pub const C_TT: u32 = 37;
    pub const C_TU: u32 = 38;
    pub const C_UT: u32 = 39;
    pub const C_UU: u32 = 40;
    pub const K_TT: u32 = 41;
    pub const K_TU: u32 = 42;
    pub const K_UT: u32 = 43;
    pub const K_UU: u32 = 44;
    pub const T_SLOPES_MEAN: u32 = 45;
    pub const F_SLOPES_MEAN: u32 = 46;
    pub const PHI_TOP: u32 = 47;
    pub const OMEGA_TOP: u32 = 48;
    pub const U_TOP: u32 = 49;
    pub const V_TOP: u32 = 50;
    pub const M_B: u32 = super::parameter_vr("M_b");
    pub const I_B: u32 = super::parameter_vr("I_b");
    pub const K_B: u32 = super::parameter_vr("K_b");
    pub const D_B: u32 = super::parameter_vr("D_b");
    pub const THETA: u32 = super::parameter_vr("theta");
    pub const P: u32 = super::parameter_vr("P");
    pub const R_S: u32 = super::parameter_vr("r_s");
    pub const MU: u32 = super::parameter_vr("mu");
    pub const G: u32 = super::parameter_vr("g");
    pub const OMEGA_T_START: u32 = 114;
    pub const V_T_START: u32 = 115;
    pub const ALPHA: u32 = 200;
    pub const R_I: u32 = 201;
    pub const M_EQ: u32 = 202;
    pub const T_A: u32 = 203;
    pub const R_C: u32 = 204;
    pub const R_E: u32 = 205;
    pub const STATE: u32 = 300;
    pub const N_ACTIVATIONS: u32 = 301;
    pub const N_TURNS: u32 = 302;
    pub const N_RETURNS: u32 = 303;
    pub const N_STICKS: u32 = 304;
    pub const N_STROKE_ENDS: u32 = 305;
    pub const N_BOUNCES: u32 = 306;
    pub const N_FLANKS: u32 = 307;
}

/// The means over the last step that outputs show: [T_top_mean, F_top_mean, T_stops_mean,
/// F_stops_mean, T_slopes_mean, F_slopes_mean].
pub type Means = [f64; 6];

/// A Real output and how it is read: from the tool's outputs at the communication point and
/// the [`Means`] over the last step; and its first time derivative (fmi2GetRealOutputDerivatives),
/// which every Real output has.
#[derive(Clone, Copy)]
pub struct RealOutput {
    pub var: Variable,
    pub get: fn(&Outputs, &Means) -> f64,
    pub rate: Rate,
}

/// The first derivative of a Real output just after the current time, under the inputs in
/// force: from the outputs and the tool (its derived constants, its inputs anchored at the
/// current time, the rates of [`asst_model::Rates`]).
pub type Rate = fn(&Outputs, &Tool) -> f64;

/// A calculated parameter and how it follows from the parameters.
#[derive(Clone, Copy)]
pub struct Calculated {
    pub var: Variable,
    pub get: fn(&Derived) -> f64,
}

/// An Integer output and how it is read from the state and the event counts (clamped to i32).
#[derive(Clone, Copy)]
pub struct IntOutput {
    pub var: Variable,
    pub get: fn(ToolState, &EventCounts) -> u64,
}

/// Units of the UnitDefinitions.
#[rustfmt::skip]
pub const UNITS: [Unit; 19] = [
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1 },
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0 },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0 },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0 },
    Unit { name: "kg", kg: 1, m: 0, s: 0, rad: 0 },
    Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0 },
    Unit { name: "N/m", kg: 1, m: 0, s: -2, rad: 0 },
    Unit { name: "N.s/m", kg: 1, m: 0, s: -1, rad: 0 },
    Unit { name: "m/s2", kg: 0, m: 1, s: -2, rad: 0 },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1 },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, rad: 0 },
    Unit { name: "m/rad", kg: 0, m: 1, s: 0, rad: -1 },
    Unit { name: "kg.m", kg: 1, m: 1, s: 0, rad: 0 },
    Unit { name: "J", kg: 1, m: 2, s: -2, rad: 0 },
    Unit { name: "N/rad", kg: 1, m: 1, s: -2, rad: -1 },
    Unit { name: "N.s/rad", kg: 1, m: 1, s: -1, rad: -1 },
    Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1 },
    Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1 },
    Unit { name: "N.s", kg: 1, m: 1, s: -1, rad: 0 },
];

/// Declared types of the TypeDefinitions.
#[rustfmt::skip]
pub const TYPES: [SimpleType; 22] = [
    SimpleType::real("Angle", "Angle", "rad", "Rotation angle"),
    SimpleType::real("Length", "Length", "m", "Length or axial displacement"),
    SimpleType::real("Force", "Force", "N", "Force"),
    SimpleType::real("Torque", "Torque", "N.m", "Torque"),
    SimpleType::real("Mass", "Mass", "kg", "Mass"),
    SimpleType::real("Inertia", "MomentOfInertia", "kg.m2", "Moment of inertia about the tool axis"),
    SimpleType::real("TranslationalSpringConstant", "TranslationalSpringConstant", "N/m", "Axial spring stiffness"),
    SimpleType::real("TranslationalDampingConstant", "TranslationalDampingConstant", "N.s/m", "Axial damping coefficient"),
    SimpleType::real("Acceleration", "Acceleration", "m/s2", "Acceleration"),
    SimpleType::real("AngularVelocity", "AngularVelocity", "rad/s", "Angular velocity"),
    SimpleType::real("Velocity", "Velocity", "m/s", "Velocity"),
    SimpleType::real("LeadPerAngle", "", "m/rad", "Axial travel per radian of relative rotation"),
    SimpleType::real("Coefficient", "", "", "Dimensionless coefficient"),
    SimpleType::real("InertiaCoupling", "", "kg.m", "Load per unit acceleration between the angular and the axial motion"),
    SimpleType::real("Energy", "Energy", "J", "Work or energy"),
    SimpleType::real("ForcePerAngle", "", "N/rad", "Axial force per radian of rotation"),
    SimpleType::real("ForcePerAngularVelocity", "", "N.s/rad", "Axial force per unit angular velocity"),
    SimpleType::real("RotationalSpringConstant", "RotationalSpringConstant", "N.m/rad", "Torque per radian of rotation"),
    SimpleType::real("RotationalDampingConstant", "RotationalDampingConstant", "N.m.s/rad", "Torque per unit angular velocity"),
    SimpleType::real("TorquePerVelocity", "", "N.s", "Torque per unit axial velocity"),
    SimpleType::real("TorquePerLength", "", "N", "Torque per metre of axial displacement"),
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

#[allow(clippy::too_many_arguments)]
const fn output(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    description: &'static str,
    output_deps: &'static [&'static str],
    initial_deps: &'static [&'static str],
    get: fn(&Outputs, &Means) -> f64,
    rate: Rate,
) -> RealOutput {
    let var = Variable::output(vr, name, ty, unit, description, output_deps, initial_deps);
    RealOutput { var, get, rate }
}

#[allow(clippy::too_many_arguments)]
const fn int_output(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    description: &'static str,
    max: Option<f64>,
    output_deps: &'static [&'static str],
    initial_deps: &'static [&'static str],
    get: fn(ToolState, &EventCounts) -> u64,
) -> IntOutput {
    let var = Variable {
        min: Some(0.0),
        max,
        ..Variable::output(vr, name, ty, "", description, output_deps, initial_deps).integer()
    };
    IntOutput { var, get }
}

/// The value reference of each of the model's parameters, in the order of [`PARAMETERS`]: Table 2
/// and the options at 100-113, then (after the FMU's own omega_t_start and v_t_start, 114 and 115)
/// the top's inertia. A value reference is never moved or reused: a new parameter takes the next
/// free one (tests/value_references.rs holds every released one).
const PARAMETER_VRS: [(&str, u32); PARAMETERS.len()] = [
    ("M_b", 100),
    ("I_b", 101),
    ("K_b", 102),
    ("D_b", 103),
    ("theta", 104),
    ("P", 105),
    ("r_s", 106),
    ("mu", 107),
    ("g", 108),
    ("friction_model", 109),
    ("stroke", 110),
    ("e_stroke", 111),
    ("e_return", 112),
    ("energy", 113),
    ("I_t", 116),
    ("M_t", 117),
];

/// The references of [`PARAMETER_VRS`] in the order of [`PARAMETERS`], checked against its names.
const fn parameter_vrs() -> [u32; PARAMETERS.len()] {
    let mut out = [0; PARAMETERS.len()];
    let mut k = 0;
    while k < PARAMETERS.len() {
        assert!(
            same(PARAMETER_VRS[k].0, PARAMETERS[k].name),
            "PARAMETER_VRS follows PARAMETERS"
        );
        out[k] = PARAMETER_VRS[k].1;
        k += 1;
    }
    out
}

/// The model's parameters as FMU variables, at the references of [`PARAMETER_VRS`]: each of the
/// first of [`TYPES`] with its unit.
const PARAMS: [Variable; PARAMETERS.len()] = parameters_at(&parameter_vrs(), &PARAMETERS, &TYPES, &INTEGER_PARAMETERS);

/// The model's parameters that are Integer variables (a choice, not a quantity).
pub const INTEGER_PARAMETERS: [&str; 2] = ["friction_model", "energy"];

/// A parameter of the FMU's own (not of the model's physics).
const fn own_parameter(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    Variable::parameter(vr, name, ty, unit, 0.0, None, None, description)
}

/// The value reference of the model parameter called `name` (`PARAMETER_VRS`).
pub const fn parameter_vr(name: &str) -> u32 {
    let mut i = 0;
    while i < PARAMETER_VRS.len() {
        if same(PARAMETER_VRS[i].0, name) {
            return PARAMETER_VRS[i].1;
        }
        i += 1;
    }
    panic!("no such parameter")
}

const fn calculated(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    description: &'static str,
    initial_deps: &'static [&'static str],
    get: fn(&Derived) -> f64,
) -> Calculated {
    let var = Variable::calculated(vr, name, ty, unit, description, initial_deps);
    Calculated { var, get }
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
// The interface damping and stiffness are the rock's slopes while the lower part moves with the
// top, zero while it slides: each its slope and the state (D_ALL, as the interface inertia).
const fn and(slope: &'static str) -> [&'static str; 5] {
    ["Phi_t", "U_t", "W_b", "T_b", slope]
}
const D_C_TT: &[&str] = &and("dT_b_domega");
const D_C_TU: &[&str] = &and("dT_b_dv");
const D_C_UT: &[&str] = &and("dW_b_domega");
const D_C_UU: &[&str] = &and("dW_b_dv");
const D_K_TT: &[&str] = &and("dT_b_dPhi");
const D_K_TU: &[&str] = &and("dT_b_dU");
const D_K_UT: &[&str] = &and("dW_b_dPhi");
const D_K_UU: &[&str] = &and("dW_b_dU");
// At initialization the tool is at rest (dPhi = dPhi_dot = 0) and the knowns are the inputs and
// the parameters. r_i = r_s tan(theta - atan mu) (Eq 8), alpha = r_s tan theta (Eq 1),
// M_eq = M_b alpha r_i + I_b (Eq 9), T_a = r_i (P + M_b g) (Eq 13), T_e of Eq (11) with the top
// accelerations given as input derivatives (M_b, I_b).
const I_ALPHA: &[&str] = &["theta", "r_s"];
const I_R_I: &[&str] = &["theta", "r_s", "mu"];
const I_R_C: &[&str] = &["theta", "r_s", "mu", "friction_model"];
const I_M_EQ: &[&str] = &["M_b", "I_b", "theta", "r_s", "mu"];
const I_T_A: &[&str] = &["M_b", "theta", "P", "r_s", "mu", "g"];
// At rest the outputs T_e and T_i take the law of the rest and of compression: r_c, which the
// friction model chooses (r_c = r_i in the paper's model).
const I_T_I: &[&str] = &["M_b", "theta", "P", "r_s", "mu", "g", "friction_model"];
const I_T_E: &[&str] = &["W_b", "T_b", "M_b", "I_b", "theta", "r_s", "mu", "friction_model"];
// T_top, F_top, state, n_activations: T_e against T_a, and the acceleration (T_e - T_a) / M_eq.
const I_ACT: &[&str] = &[
    "W_b",
    "T_b",
    "M_b",
    "I_b",
    "theta",
    "P",
    "r_s",
    "mu",
    "g",
    "friction_model",
];
// The interface inertia: I_b, M_b, alpha, r_i and M_eq in the state holding, which T_e against T_a
// decides (a threshold, as for the Integer unknowns).
const I_J: &[&str] = I_ACT;
// The interface damping and stiffness: a slope at rest, in the state T_e against T_a decides.
const fn at_start(slope: &'static str) -> [&'static str; 11] {
    [
        "W_b",
        "T_b",
        slope,
        "M_b",
        "I_b",
        "theta",
        "P",
        "r_s",
        "mu",
        "g",
        "friction_model",
    ]
}
const I_C_TT: &[&str] = &at_start("dT_b_domega");
const I_C_TU: &[&str] = &at_start("dT_b_dv");
const I_C_UT: &[&str] = &at_start("dW_b_domega");
const I_C_UU: &[&str] = &at_start("dW_b_dv");
const I_K_TT: &[&str] = &at_start("dT_b_dPhi");
const I_K_TU: &[&str] = &at_start("dT_b_dU");
const I_K_UT: &[&str] = &at_start("dW_b_dPhi");
const I_K_UU: &[&str] = &at_start("dW_b_dU");

/// What the slope inputs' descriptions share: their use and default.
macro_rules! slope {
    ($what:literal) => {
        concat!($what, " at the communication point (BitRock's output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part's motion, integrated with the relative motion (docs/coupling.md, \"The rock's slopes\"). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives")
    };
}

/// What the descriptions of the rock's point share.
macro_rules! point {
    ($what:literal) => {
        concat!("The lower part's ", $what, " at which the rock evaluated W_b, T_b and their slopes: once the master sets it, the linear law is about this motion rather than the lower part's at the communication point (a master that passes the bit's motion a step late, Jacobi, gives the loads of the motion before). Held over the step: an input derivative is ignored")
    };
}

/// The inputs: Phi_t and U_t, the top's motion; W_b and T_b, the rock's loads on the bit; the
/// rock's slopes, the partial derivatives of W_b and T_b with respect to the lower part's motion,
/// and the motion they are of.
#[rustfmt::skip]
pub const INPUTS: [Variable; 16] = [
    Variable::input(vr::PHI_T, "Phi_t", "Angle", "rad", 0.0, "Rotation of the top section Phi_t, positive in the sense of drilling rotation"),
    Variable::input(vr::U_T, "U_t", "Length", "m", 0.0, "Axial displacement of the top section U_t, positive downwards"),
    Variable::input(vr::W_B, "W_b", "Force", "N", 8e4, "Weight on bit W_b: axial load of the rock on the bit, positive when it pushes the bit upwards (start: 8e4 N, the mean load of Section 4.1)"),
    Variable::input(vr::T_B, "T_b", "Torque", "N.m", 8e3, "Torque on bit T_b: the rock's resisting torque, positive against the rotation (start: 8e3 N.m, the mean load of Section 4.1)"),
    Variable::input(vr::DW_DPHI, "dW_b_dPhi", "ForcePerAngle", "N/rad", 0.0, slope!("dW_b/dPhi_b, the weight on bit's slope with the lower part's angle,")),
    Variable::input(vr::DW_DOMEGA, "dW_b_domega", "ForcePerAngularVelocity", "N.s/rad", 0.0, slope!("dW_b/domega_b, with its angular velocity,")),
    Variable::input(vr::DW_DU, "dW_b_dU", "TranslationalSpringConstant", "N/m", 0.0, slope!("dW_b/dU_b, with its axial position (the rock's axial stiffness),")),
    Variable::input(vr::DW_DV, "dW_b_dv", "TranslationalDampingConstant", "N.s/m", 0.0, slope!("dW_b/dv_b, with its axial velocity (the rock's axial damping),")),
    Variable::input(vr::DT_DPHI, "dT_b_dPhi", "RotationalSpringConstant", "N.m/rad", 0.0, slope!("dT_b/dPhi_b, the torque on bit's slope with the lower part's angle,")),
    Variable::input(vr::DT_DOMEGA, "dT_b_domega", "RotationalDampingConstant", "N.m.s/rad", 0.0, slope!("dT_b/domega_b, with its angular velocity (the friction's damping; negative where it weakens with speed),")),
    Variable::input(vr::DT_DU, "dT_b_dU", "TorquePerLength", "N", 0.0, slope!("dT_b/dU_b, with its axial position,")),
    Variable::input(vr::DT_DV, "dT_b_dv", "TorquePerVelocity", "N.s", 0.0, slope!("dT_b/dv_b, with its axial velocity,")),
    Variable::input(vr::PHI_B_ROCK, "Phi_b_rock", "Angle", "rad", 0.0, point!("angle Phi_b (BitRock's Phi_eval)")),
    Variable::input(vr::OMEGA_B_ROCK, "omega_b_rock", "AngularVelocity", "rad/s", 0.0, point!("angular velocity omega_b (BitRock's omega_eval)")),
    Variable::input(vr::U_B_ROCK, "U_b_rock", "Length", "m", 0.0, point!("axial position U_b (BitRock's U_eval)")),
    Variable::input(vr::V_B_ROCK, "v_b_rock", "Velocity", "m/s", 0.0, point!("axial velocity v_b (BitRock's v_eval)")),
];

/// What the descriptions of the interface damping and stiffness share.
macro_rules! interface {
    ($what:literal) => {
        concat!($what, " over the step from the communication point, from the rock's slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString's input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0")
    };
}

/// The Real outputs, sorted by value reference, each with its rate: omega_b = Phi_t' - dPhi',
/// v_b likewise (Eq 1), T_i of Eq (12) and T_e of Eq (11) differentiated (the FMU's inputs are
/// quadratic over a step, so Phi_t''' and U_t''' vanish), T_top, F_top, T_top0, F_top0 and the
/// energy tallies' powers from the model; 0 for the means over the last step (constant until the
/// next), the interface inertia, damping and stiffness (constant in a state) and the impacts'
/// tally (it only jumps).
#[rustfmt::skip]
pub const REAL_OUTPUTS: [RealOutput; 41] = [
    output(vr::PHI_B, "Phi_b", "Angle", "rad", "Rotation of the lower part (BHA below the tool) Phi_b = Phi_t - dPhi", D_PHI_T, D_PHI_T, |o, _| o.Phi_b, |o, _| o.omega_b),
    output(vr::U_B, "U_b", "Length", "m", "Axial displacement of the lower part U_b = U_t - dU, positive downwards", D_U_T, D_U_T, |o, _| o.U_b, |o, _| o.v_b),
    output(vr::OMEGA_B, "omega_b", "AngularVelocity", "rad/s", "Angular velocity of the lower part, dPhi_b/dt", NO_DEPS, &["omega_t_start"], |o, _| o.omega_b, |o, t| t.inputs_now().Phi_t.eval(0.0)[2] - o.dPhi_ddot),
    output(vr::V_B, "v_b", "Velocity", "m/s", "Axial velocity of the lower part dU_b/dt, positive downwards", NO_DEPS, &["v_t_start"], |o, _| o.v_b, |o, t| t.inputs_now().U_t.eval(0.0)[2] - t.derived().alpha * o.dPhi_ddot),
    output(vr::D_PHI, "dPhi", "Angle", "rad", "Relative rotation dPhi = Phi_t - Phi_b >= 0: the lag of the bit behind the top (Eq 1)", NO_DEPS, NO_DEPS, |o, _| o.dPhi, |o, _| o.dPhi_dot),
    output(vr::D_U, "dU", "Length", "m", "Axial contraction of the tool dU = U_t - U_b = alpha dPhi >= 0 (Eq 1): the bit retracts by dU", NO_DEPS, NO_DEPS, |o, _| o.dU, |o, _| o.dU_dot),
    output(vr::T_E, "T_e", "Torque", "N.m", "External torque compressing the tool, T_e = r_i M_b U_t'' + I_b Phi_t'' + r_i W_b + T_b (Eq 11), with the radius of the law in force (r_c at rest and compressing, r_e expanding, with friction_model = 1)", D_ALL, I_T_E, |o, _| o.T_e, |o, t| t.derived().r_i * o.W_b_rate + o.T_b_rate),
    output(vr::T_I, "T_i", "Torque", "N.m", "Internal torque that expands the tool, T_i = T_a + D_b alpha r_i dPhi' + K_b alpha r_i dPhi (Eq 12), with the radius of the law in force (r_c or r_e with friction_model = 1)", NO_DEPS, I_T_I, |o, _| o.T_i, |o, t| t.derived().c * o.dPhi_ddot + t.derived().k * o.dPhi_dot),
    output(vr::T_TOP, "T_top", "Torque", "N.m", "Torque the top section passes to the lower part, I_b Phi_b'' + T_b (Eq 7), positive in the sense of rotation; the lower part acts on the top with its opposite", D_ALL, I_ACT, |o, _| o.T_top, |o, _| o.T_top_rate),
    output(vr::F_TOP, "F_top", "Force", "N", "Axial force the top section passes to the lower part, M_b U_b'' - M_b g + W_b (Eq 6), positive downwards; the lower part acts on the top with its opposite", D_ALL, I_ACT, |o, _| o.F_top, |o, _| o.F_top_rate),
    output(vr::T_TOP_MEAN, "T_top_mean", "Torque", "N.m", "T_top averaged over the last communication step, the impulses of the stops included: h T_top_mean is the angular momentum the tool passed up over the step, I_b (omega_b(t + h) - omega_b(t)) + int T_b (Eq 7 integrated); before the first step the value at the start. Constant between communication points: its derivative is 0", NO_DEPS, I_ACT, |_, m| m[0], |_, _| 0.0),
    output(vr::F_TOP_MEAN, "F_top_mean", "Force", "N", "F_top averaged over the last communication step, the impulses of the stops included: M_b (v_b(t + h) - v_b(t)) / h - M_b g + mean W_b (Eq 6 integrated); before the first step the value at the start. Constant between communication points: its derivative is 0", NO_DEPS, I_ACT, |_, m| m[1], |_, _| 0.0),
    output(vr::T_TOP0, "T_top0", "Torque", "N.m", "The part of T_top that does not depend on the top's accelerations: T_top = T_top0 + J_tt Phi_t'' + J_tu U_t'' in the state holding", D_ALL, I_ACT, |o, _| o.T_top0, |_, t| t.rates().T_top0),
    output(vr::F_TOP0, "F_top0", "Force", "N", "The part of F_top that does not depend on the top's accelerations: F_top = F_top0 + J_ut Phi_t'' + J_uu U_t'' in the state holding", D_ALL, I_ACT, |o, _| o.F_top0, |_, t| t.rates().F_top0),
    output(vr::J_TT, "J_tt", "Inertia", "kg.m2", "Interface inertia dT_top/dPhi_t'': I_b at rest, I_b M_b alpha r_i / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0", D_ALL, I_J, |o, _| o.J[0], |_, _| 0.0),
    output(vr::J_TU, "J_tu", "InertiaCoupling", "kg.m", "Interface inertia dT_top/dU_t'': 0 at rest, -I_b r_i M_b / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0", D_ALL, I_J, |o, _| o.J[1], |_, _| 0.0),
    output(vr::J_UT, "J_ut", "InertiaCoupling", "kg.m", "Interface inertia dF_top/dPhi_t'': 0 at rest, -M_b alpha I_b / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0", D_ALL, I_J, |o, _| o.J[2], |_, _| 0.0),
    output(vr::J_UU, "J_uu", "Mass", "kg", "Interface inertia dF_top/dU_t'': M_b at rest, M_b I_b / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0", D_ALL, I_J, |o, _| o.J[3], |_, _| 0.0),
    output(vr::W_TOP, "W_top", "Energy", "J", "Work of the top section on the tool since the start, int (T_top Phi_t' + F_top U_t') dt (0 unless energy = 1)", NO_DEPS, NO_DEPS, |o, _| o.energy.W_top, |_, t| t.rates().energy[0]),
    output(vr::W_BIT, "W_bit", "Energy", "J", "Work of the rock's loads on the bit since the start, -int (T_b Phi_b' + W_b U_b') dt, negative while drilling (0 unless energy = 1)", NO_DEPS, NO_DEPS, |o, _| o.energy.W_bit, |_, t| t.rates().energy[1]),
    output(vr::W_G, "W_g", "Energy", "J", "Work of gravity on the lower part since the start, M_b g (U_b - U_b(start)) (0 unless energy = 1)", NO_DEPS, NO_DEPS, |o, _| o.energy.W_g, |_, t| t.rates().energy[2]),
    output(vr::DE_STORED, "dE_stored", "Energy", "J", "Change since the start of the stored energy, the lower part's kinetic energy plus the spring's P dU + K_b dU^2 / 2; W_top + W_bit + W_g = dE_stored + D_friction + D_damper + D_impact (0 unless energy = 1)", NO_DEPS, NO_DEPS, |o, _| o.dE_stored, |_, t| t.rates().energy[3]),
    output(vr::D_FRICTION, "D_friction", "Energy", "J", "Energy dissipated by the spline's friction since the start, int (T_top - alpha L) dPhi' dt; >= 0 at every instant with friction_model = 1, negative in compression with the paper's model (0 unless energy = 1)", NO_DEPS, NO_DEPS, |o, _| o.energy.D_friction, |_, t| t.rates().energy[4]),
    output(vr::D_DAMPER, "D_damper", "Energy", "J", "Energy dissipated by the axial damper D_b since the start (0 unless energy = 1)", NO_DEPS, NO_DEPS, |o, _| o.energy.D_damper, |_, t| t.rates().energy[5]),
    output(vr::D_IMPACT, "D_impact", "Energy", "J", "Energy taken by the impacts at the return stop and the end stop since the start (0 unless energy = 1); it changes only at an impact: its derivative is 0", NO_DEPS, NO_DEPS, |o, _| o.energy.D_impact, |_, _| 0.0),
    output(vr::T_STOPS_MEAN, "T_stops_mean", "Torque", "N.m", "The stops' share of T_top_mean: the angular momentum the lower part took at the impacts of the last step, over h (0 without one). Against a top of inertia I_t the top took the opposite at once: a master gives it to the body of inertia I_t alone (DrillString's T_stops_mean), the rest of T_top_mean as before. Constant between communication points: its derivative is 0", NO_DEPS, NO_DEPS, |_, m| m[2], |_, _| 0.0),
    output(vr::F_STOPS_MEAN, "F_stops_mean", "Force", "N", "The stops' share of F_top_mean: the axial momentum the lower part took at the impacts of the last step, over h (0 without one); against a top of mass M_t, for the body of mass M_t alone (DrillString's F_stops_mean). Constant between communication points: its derivative is 0", NO_DEPS, NO_DEPS, |_, m| m[3], |_, _| 0.0),
    output(vr::C_TT, "C_tt", "RotationalDampingConstant", "N.m.s/rad", interface!("Interface damping dT_top/dPhi_t': dT_b/domega_b"), D_C_TT, I_C_TT, |o, _| o.C[0], |_, _| 0.0),
    output(vr::C_TU, "C_tu", "TorquePerVelocity", "N.s", interface!("Interface damping dT_top/dU_t': dT_b/dv_b"), D_C_TU, I_C_TU, |o, _| o.C[1], |_, _| 0.0),
    output(vr::C_UT, "C_ut", "ForcePerAngularVelocity", "N.s/rad", interface!("Interface damping dF_top/dPhi_t': dW_b/domega_b"), D_C_UT, I_C_UT, |o, _| o.C[2], |_, _| 0.0),
    output(vr::C_UU, "C_uu", "TranslationalDampingConstant", "N.s/m", interface!("Interface damping dF_top/dU_t': dW_b/dv_b"), D_C_UU, I_C_UU, |o, _| o.C[3], |_, _| 0.0),
    output(vr::K_TT, "K_tt", "RotationalSpringConstant", "N.m/rad", interface!("Interface stiffness dT_top/dPhi_t: dT_b/dPhi_b"), D_K_TT, I_K_TT, |o, _| o.K[0], |_, _| 0.0),
    output(vr::K_TU, "K_tu", "TorquePerLength", "N", interface!("Interface stiffness dT_top/dU_t: dT_b/dU_b"), D_K_TU, I_K_TU, |o, _| o.K[1], |_, _| 0.0),
    output(vr::K_UT, "K_ut", "ForcePerAngle", "N/rad", interface!("Interface stiffness dF_top/dPhi_t: dW_b/dPhi_b"), D_K_UT, I_K_UT, |o, _| o.K[2], |_, _| 0.0),
    output(vr::K_UU, "K_uu", "TranslationalSpringConstant", "N/m", interface!("Interface stiffness dF_top/dU_t: dW_b/dU_b"), D_K_UU, I_K_UU, |o, _| o.K[3], |_, _| 0.0),
    output(vr::T_SLOPES_MEAN, "T_slopes_mean", "Torque", "N.m", "The share of T_top_mean that the interface damping and stiffness of the last step's start carry along the tool's own top over the step: the mean of C_tt dPhi_t' + C_tu dU_t' + K_tt dPhi_t + K_tu dU_t, each the change since the step's start (0 when the step started sliding). A master that takes C and K on its body over the step (DrillString's input of the same name) has given that much already. Constant between communication points: its derivative is 0", NO_DEPS, NO_DEPS, |_, m| m[4], |_, _| 0.0),
    output(vr::F_SLOPES_MEAN, "F_slopes_mean", "Force", "N", "The share of F_top_mean that the interface damping and stiffness of the last step's start carry along the tool's own top over the step: the mean of C_ut dPhi_t' + C_uu dU_t' + K_ut dPhi_t + K_uu dU_t (DrillString's input of the same name). Constant between communication points: its derivative is 0", NO_DEPS, NO_DEPS, |_, m| m[5], |_, _| 0.0),
    output(vr::PHI_TOP, "Phi_top", "Angle", "rad", "The top section's angle as the tool has it now, the one its loads are of: Phi_t as set, or after a step the tool's own (DrillString's Phi_tool: the interface stiffness carries the loads to the string's own)", D_PHI_T, D_PHI_T, |o, _| o.Phi_t, |o, _| o.omega_t),
    output(vr::OMEGA_TOP, "omega_top", "AngularVelocity", "rad/s", "The top section's angular velocity as the tool has it now, the one its loads are of: its own, continuous (DrillString's omega_tool: the interface damping carries the loads to the string's own)", D_PHI_T, &["omega_t_start"], |o, _| o.omega_t, |_, t| t.inputs_now().Phi_t.eval(0.0)[2]),
    output(vr::U_TOP, "U_top", "Length", "m", "The top section's axial position as the tool has it now (DrillString's U_tool)", D_U_T, D_U_T, |o, _| o.U_t, |o, _| o.v_t),
    output(vr::V_TOP, "v_top", "Velocity", "m/s", "The top section's axial velocity as the tool has it now, its own (DrillString's v_tool)", D_U_T, &["v_t_start"], |o, _| o.v_t, |_, t| t.inputs_now().U_t.eval(0.0)[2]),
];

/// The FMU's own parameters: the top's velocity at the start, when no input derivative gives it.
#[rustfmt::skip]
const OWN_PARAMETERS: [Variable; 2] = [
    own_parameter(vr::OMEGA_T_START, "omega_t_start", "AngularVelocity", "rad/s", "Angular velocity of the top (and of the tool at rest with it) at the start when the master gives no input derivative (0: the top starts from rest)"),
    own_parameter(vr::V_T_START, "v_t_start", "Velocity", "m/s", "Axial velocity of the top (and of the tool at rest with it) at the start when the master gives no input derivative, positive downwards"),
];

/// The calculated parameters (Eqs 1, 8, 9, 13).
#[rustfmt::skip]
pub const CALCULATED: [Calculated; 6] = [
    calculated(vr::ALPHA, "alpha", "LeadPerAngle", "m/rad", "Constraint constant alpha = r_s tan(theta): dU = alpha dPhi (Eq 1)", I_ALPHA, |d| d.alpha),
    calculated(vr::R_I, "r_i", "Length", "m", "Effective radius of the internal constraint r_i = r_s tan(theta - atan(mu)) (Eq 8)", I_R_I, |d| d.r_i),
    calculated(vr::M_EQ, "M_eq", "Inertia", "kg.m2", "Equivalent inertia M_eq = M_b alpha r_i + I_b (Eq 9)", I_M_EQ, |d| d.M_eq),
    calculated(vr::T_A, "T_a", "Torque", "N.m", "Activation torque T_a = r_i (P + M_b g) (Eq 13)", I_T_A, |d| d.T_a),
    calculated(vr::R_C, "r_c", "Length", "m", "Effective radius of the spline while the torque drives it: r_s tan(theta + atan(mu)) with friction_model = 1, r_i with the paper's model; from rest the tool activates above r_c (P + M_b g - W_b - M_b U_t'')", I_R_C, |d| d.r_c),
    calculated(vr::R_E, "r_e", "Length", "m", "Effective radius of the spline while the spring drives it back: r_s tan(theta - atan(mu)), the paper's r_i, in both models", I_R_I, |d| d.r_e),
];

/// The Integer outputs.
#[rustfmt::skip]
pub const INT_OUTPUTS: [IntOutput; 8] = [
    int_output(vr::STATE, "state", "ToolStateCode", "State of Table 1 holding just after the current time: 0 non-activated, 1 compression, 2 transient equilibrium (lasting), 3 expansion", Some(3.0), D_ALL, I_ACT, |s, _| s.code() as u64),
    int_output(vr::N_ACTIVATIONS, "n_activations", "", "Number of activations since the start, re-activations at a return included", None, D_ALL, I_ACT, |_, c| c.activations.saturating_add(c.reactivations)),
    int_output(vr::N_TURNS, "n_turns", "", "Number of turns (dPhi' = 0 with dPhi > 0) since the start", None, NO_DEPS, NO_DEPS, |_, c| c.turns),
    int_output(vr::N_RETURNS, "n_returns", "", "Number of returns (plastic stops at dPhi = 0) since the start", None, NO_DEPS, NO_DEPS, |_, c| c.returns),
    int_output(vr::N_STICKS, "n_sticks", "", "Number of sticks (dPhi' = 0 held for a positive time with friction_model = 1) since the start", None, NO_DEPS, NO_DEPS, |_, c| c.sticks),
    int_output(vr::N_STROKE_ENDS, "n_stroke_ends", "", "Number of impacts at the end stop dU = stroke since the start (a sequence of bounces ending at rest on it counts its end too)", None, NO_DEPS, NO_DEPS, |_, c| c.stroke_ends),
    int_output(vr::N_BOUNCES, "n_bounces", "", "Number of bounces off the return stop (e_return > 0) since the start", None, NO_DEPS, NO_DEPS, |_, c| c.bounces),
    int_output(vr::N_FLANKS, "n_flanks", "", "Number of changes of the loaded flank of the spline (the axial load on it changed sign while sliding, friction_model = 1) since the start", None, NO_DEPS, NO_DEPS, |_, c| c.flanks),
];

const N_VARIABLES: usize =
    INPUTS.len() + REAL_OUTPUTS.len() + PARAMETERS.len() + OWN_PARAMETERS.len() + CALCULATED.len() + INT_OUTPUTS.len();

const REAL_OUTPUT_VARS: [Variable; REAL_OUTPUTS.len()] = {
    let mut out = [Variable::REAL; REAL_OUTPUTS.len()];
    let mut k = 0;
    while k < out.len() {
        out[k] = REAL_OUTPUTS[k].var;
        k += 1;
    }
    out
};

const CALCULATED_VARS: [Variable; CALCULATED.len()] = {
    let mut out = [Variable::REAL; CALCULATED.len()];
    let mut k = 0;
    while k < out.len() {
        out[k] = CALCULATED[k].var;
        k += 1;
    }
    out
};

const INT_OUTPUT_VARS: [Variable; INT_OUTPUTS.len()] = {
    let mut out = [Variable::REAL; INT_OUTPUTS.len()];
    let mut k = 0;
    while k < out.len() {
        out[k] = INT_OUTPUTS[k].var;
        k += 1;
    }
    out
};

/// The ASST variables, sorted by value reference.
pub const VARIABLES: [Variable; N_VARIABLES] = sorted(concat(&[
    &INPUTS,
    &REAL_OUTPUT_VARS,
    &PARAMS,
    &OWN_PARAMETERS,
    &CALCULATED_VARS,
    &INT_OUTPUT_VARS,
]));

/// Everything modelDescription.xml says.
pub const MODEL_INFO: ModelInfo = ModelInfo {
    model_name: "ASST",
    model_identifier: "ASST",
    description: "Anti Stick-Slip Tool after 'Internal Mechanics of Anti Stick-Slip Tool': a helical spline with a pre-loaded spring between the top section and the BHA below, exact event-located solution of Eqs (1)-(16). Give the top's motion and the rock's loads: the default experiment holds the top at rest under the mean loads of Section 4.1, where T_e > T_a, so the tool activates at t = 0 and the bit turns backwards (documentation/index.html)",
    author: "ASST FMU project",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("asst ", env!("CARGO_PKG_VERSION"), " build.rs"),
    default_start: 0.0,
    default_stop: 5.0,
    default_step: 1e-3,
    // Inputs are quadratics over a step from derivatives of orders 1 and 2; every Real output
    // gives its first derivative.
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
