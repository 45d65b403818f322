//! The DrillString variable table: the single source of modelDescription.xml (build.rs), the GUID
//! and the get/set dispatch of the FMU (src/adapter.rs). An input or output is one line below,
//! an output's line holding its getter and its derivative; a physical parameter is its
//! declaration in the model (`drillstring_model::PARAMETERS`), with the value reference 100 + its
//! index. build.rs compiles this very file as a module, so it uses nothing of this crate.
//!
//! Value references (tests/value_references.txt holds every released one): inputs 0-13 and
//! 30-43, Real outputs 20-28, parameters 100-, the FMU's own parameter 200, calculated
//! parameters 201-202.

use drillstring_model::{DrillString, End, Inputs, PARAMETERS};
use fmi2::variables::{
    Capabilities, ModelInfo, SimpleType, Unit, VarType, Variable, concat, names, parameters, sorted,
};

/// Value references, by variable.
pub mod vr {
    pub const OMEGA_TD: u32 = 0;
    pub const T_TD: u32 = 1;
    pub const V_HOOK: u32 = 2;
    pub const F_HOOK: u32 = 3;
    pub const T_TOP0: u32 = 4;
    pub const F_TOP0: u32 = 5;
    pub const J_TT: u32 = 6;
    pub const J_TU: u32 = 7;
    pub const J_UT: u32 = 8;
    pub const J_UU: u32 = 9;
    pub const T_TOP_MEAN: u32 = 10;
    pub const F_TOP_MEAN: u32 = 11;
    pub const T_STOPS_MEAN: u32 = 12;
    pub const F_STOPS_MEAN: u32 = 13;
    pub const C_TT: u32 = 30;
    pub const C_TU: u32 = 31;
    pub const C_UT: u32 = 32;
    pub const C_UU: u32 = 33;
    pub const K_TT: u32 = 34;
    pub const K_TU: u32 = 35;
    pub const K_UT: u32 = 36;
    pub const K_UU: u32 = 37;
    pub const T_SLOPES_MEAN: u32 = 38;
    pub const F_SLOPES_MEAN: u32 = 39;
    pub const PHI_TOOL: u32 = 40;
    pub const OMEGA_TOOL: u32 = 41;
    pub const U_TOOL: u32 = 42;
    pub const V_TOOL: u32 = 43;
    pub const PHI_END: u32 = 20;
    pub const OMEGA_END: u32 = 21;
    pub const U_END: u32 = 22;
    pub const V_END: u32 = 23;
    pub const ALPHA_END: u32 = 24;
    pub const A_END: u32 = 25;
    pub const T_DRIVE: u32 = 26;
    pub const OMEGA_DRIVE: u32 = 27;
    pub const F_HOOK_LOAD: u32 = 28;
    pub const OMEGA0: u32 = 200;
    pub const I_LOW: u32 = 201;
    pub const M_LOW: u32 = 202;
}

/// A Real output and how it is read: from the string, its lower end and the inputs now; and its
/// first time derivative (fmi2GetRealOutputDerivatives), which every Real output has: from the
/// string, the rates of its lower end ([`DrillString::end_rate`]) and the inputs.
#[derive(Clone, Copy)]
pub struct RealOutput {
    pub var: Variable,
    pub get: fn(&DrillString, &End, &Inputs) -> f64,
    pub rate: fn(&DrillString, &End, &Inputs) -> f64,
}

#[rustfmt::skip]
pub const UNITS: [Unit; 22] = [
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1 },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1 },
    Unit { name: "rad/s2", kg: 0, m: 0, s: -2, rad: 1 },
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0 },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, rad: 0 },
    Unit { name: "m/s2", kg: 0, m: 1, s: -2, rad: 0 },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0 },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0 },
    Unit { name: "kg", kg: 1, m: 0, s: 0, rad: 0 },
    Unit { name: "kg.m", kg: 1, m: 1, s: 0, rad: 0 },
    Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0 },
    Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1 },
    Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1 },
    Unit { name: "N/m", kg: 1, m: 0, s: -2, rad: 0 },
    Unit { name: "N.s/m", kg: 1, m: 0, s: -1, rad: 0 },
    Unit { name: "Pa", kg: 1, m: -1, s: -2, rad: 0 },
    Unit { name: "kg/m3", kg: 1, m: -3, s: 0, rad: 0 },
    Unit { name: "N.m.s/rad/m", kg: 1, m: 1, s: -1, rad: -1 },
    Unit { name: "N.s/m2", kg: 1, m: -1, s: -1, rad: 0 },
    Unit { name: "N/rad", kg: 1, m: 1, s: -2, rad: -1 },
    Unit { name: "N.s/rad", kg: 1, m: 1, s: -1, rad: -1 },
    Unit { name: "N.s", kg: 1, m: 1, s: -1, rad: 0 },
];

/// Declared types; a parameter takes the first with its unit.
#[rustfmt::skip]
pub const TYPES: [SimpleType; 24] = [
    SimpleType::real("Angle", "Angle", "rad", "Rotation angle"),
    SimpleType::real("AngularVelocity", "AngularVelocity", "rad/s", "Angular velocity"),
    SimpleType::real("AngularAcceleration", "AngularAcceleration", "rad/s2", "Angular acceleration"),
    SimpleType::real("Length", "Length", "m", "Length or axial position"),
    SimpleType::real("Velocity", "Velocity", "m/s", "Velocity"),
    SimpleType::real("Acceleration", "Acceleration", "m/s2", "Acceleration"),
    SimpleType::real("Force", "Force", "N", "Force"),
    SimpleType::real("Torque", "Torque", "N.m", "Torque"),
    SimpleType::real("Mass", "Mass", "kg", "Mass"),
    SimpleType::real("InertiaCoupling", "", "kg.m", "Load per unit acceleration between the angular and the axial motion"),
    SimpleType::real("Inertia", "MomentOfInertia", "kg.m2", "Moment of inertia about the string's axis"),
    SimpleType::real("RotationalSpringConstant", "RotationalSpringConstant", "N.m/rad", "Torsional stiffness"),
    SimpleType::real("RotationalDampingConstant", "RotationalDampingConstant", "N.m.s/rad", "Torsional damping coefficient"),
    SimpleType::real("TranslationalSpringConstant", "TranslationalSpringConstant", "N/m", "Axial stiffness"),
    SimpleType::real("TranslationalDampingConstant", "TranslationalDampingConstant", "N.s/m", "Axial damping coefficient"),
    SimpleType::real("Modulus", "Pressure", "Pa", "Elastic modulus"),
    SimpleType::real("Density", "Density", "kg/m3", "Mass density"),
    SimpleType::real("RotationalDampingPerLength", "", "N.m.s/rad/m", "Torsional damping per unit length"),
    SimpleType::real("TranslationalDampingPerLength", "", "N.s/m2", "Axial damping per unit length"),
    SimpleType::real("Coefficient", "", "", "Dimensionless coefficient"),
    SimpleType::real("ForcePerAngle", "", "N/rad", "Axial force per radian of rotation"),
    SimpleType::real("ForcePerAngularVelocity", "", "N.s/rad", "Axial force per unit angular velocity"),
    SimpleType::real("TorquePerVelocity", "", "N.s", "Torque per unit axial velocity"),
    SimpleType::real("TorquePerLength", "", "N", "Torque per metre of axial displacement"),
];

const NO_DEPS: &[&str] = &[];

/// What the descriptions of the tool's top motion share.
macro_rules! tool_top {
    ($what:literal) => {
        concat!("The tool's top section's ", $what, " that its split loads are of: once the master sets it, the interface damping and stiffness carry T_top0 and F_top0 from it to the lower end's motion (a tool whose top runs ahead of or behind the string, Jacobi, or one that keeps its top's speed continuous). Held over a step")
    };
}

/// What the descriptions of the interface damping and stiffness share.
macro_rules! interface {
    ($what:literal) => {
        concat!($what, ": over a step the tool's loads follow the lower end's speeds and positions by C (omega - omega_0, v - v_0) + K (Phi - Phi_0), taken implicitly (their rates matched to the end's motion at the step's end); a stated rate of T_top0 or F_top0 is ignored while its row is not 0. Held over a step; 0: none")
    };
}

/// The inputs: the top drive's speed or torque and the hook's speed or load (which of each the
/// parameters `top_mode` and `hook_mode` say), and the loads the tool below passes up in split
/// form (docs/coupling.md): T_top = T_top0 + J_tt alpha + J_tu a, F_top = F_top0 + J_ut alpha +
/// J_uu a, alpha and a the accelerations of the string's lower end; and, optionally, the means
/// of T_top and F_top over the last step, which make the momentum exchanged with the tool exact.
#[rustfmt::skip]
pub const INPUTS: [Variable; 28] = [
    Variable::input(vr::OMEGA_TD, "omega_td", "AngularVelocity", "rad/s", 5.0, "Top-drive speed, imposed when top_mode = 0"),
    Variable::input(vr::T_TD, "T_td", "Torque", "N.m", 0.0, "Top-drive motor torque on the top inertia, imposed when top_mode = 1"),
    Variable::input(vr::V_HOOK, "v_hook", "Velocity", "m/s", 0.0, "Hook speed, downwards, imposed when hook_mode = 0"),
    Variable::input(vr::F_HOOK, "F_hook", "Force", "N", 0.0, "Hook force, an upward pull on the top axial mass, imposed when hook_mode = 1"),
    Variable::input(vr::T_TOP0, "T_top0", "Torque", "N.m", 0.0, "The tool's torque on the string's lower end at zero acceleration (ASST output T_top0)"),
    Variable::input(vr::F_TOP0, "F_top0", "Force", "N", 0.0, "The tool's force on the string's lower end at zero acceleration, downwards on the tool (ASST output F_top0)"),
    Variable::input(vr::J_TT, "J_tt", "Inertia", "kg.m2", 0.0, "Interface inertia of the tool dT_top/dalpha, added to the lowest element (ASST output J_tt)"),
    Variable::input(vr::J_TU, "J_tu", "InertiaCoupling", "kg.m", 0.0, "Interface inertia of the tool dT_top/da (ASST output J_tu)"),
    Variable::input(vr::J_UT, "J_ut", "InertiaCoupling", "kg.m", 0.0, "Interface inertia of the tool dF_top/dalpha (ASST output J_ut)"),
    Variable::input(vr::J_UU, "J_uu", "Mass", "kg", 0.0, "Interface inertia of the tool dF_top/da, added to the lowest axial element (ASST output J_uu)"),
    Variable::input(vr::T_TOP_MEAN, "T_top_mean", "Torque", "N.m", 0.0, "The tool's torque averaged over the last step, its stops' impulses included (ASST output T_top_mean): where set after a step, the momentum it passed up beyond what the split form gave the string is given to the string at the start of the next step"),
    Variable::input(vr::F_TOP_MEAN, "F_top_mean", "Force", "N", 0.0, "The tool's force averaged over the last step, its stops' impulses included (ASST output F_top_mean), used as T_top_mean"),
    Variable::input(vr::T_STOPS_MEAN, "T_stops_mean", "Torque", "N.m", 0.0, "The stops' share of the tool's T_top_mean (ASST output T_stops_mean): where set after a step, the lowest element takes the opposite of h T_stops_mean at once and alone, its speed jumping as the tool's top did at the impacts (the tool resolves them against this element, ASST parameter I_t = I_low); the rest of T_top_mean is shared with the tool as before"),
    Variable::input(vr::F_STOPS_MEAN, "F_stops_mean", "Force", "N", 0.0, "The stops' share of the tool's F_top_mean (ASST output F_stops_mean), used as T_stops_mean (ASST parameter M_t = M_low)"),
    Variable::input(vr::C_TT, "C_tt", "RotationalDampingConstant", "N.m.s/rad", 0.0, interface!("Interface damping of the tool dT_top/domega (ASST output C_tt, the rock's dT_b/domega_b while the tool moves as one body)")),
    Variable::input(vr::C_TU, "C_tu", "TorquePerVelocity", "N.s", 0.0, interface!("Interface damping of the tool dT_top/dv (ASST output C_tu)")),
    Variable::input(vr::C_UT, "C_ut", "ForcePerAngularVelocity", "N.s/rad", 0.0, interface!("Interface damping of the tool dF_top/domega (ASST output C_ut)")),
    Variable::input(vr::C_UU, "C_uu", "TranslationalDampingConstant", "N.s/m", 0.0, interface!("Interface damping of the tool dF_top/dv (ASST output C_uu, the rock's damping)")),
    Variable::input(vr::K_TT, "K_tt", "RotationalSpringConstant", "N.m/rad", 0.0, interface!("Interface stiffness of the tool dT_top/dPhi (ASST output K_tt)")),
    Variable::input(vr::K_TU, "K_tu", "TorquePerLength", "N", 0.0, interface!("Interface stiffness of the tool dT_top/dU (ASST output K_tu)")),
    Variable::input(vr::K_UT, "K_ut", "ForcePerAngle", "N/rad", 0.0, interface!("Interface stiffness of the tool dF_top/dPhi (ASST output K_ut)")),
    Variable::input(vr::K_UU, "K_uu", "TranslationalSpringConstant", "N/m", 0.0, interface!("Interface stiffness of the tool dF_top/dU (ASST output K_uu, the rock's stiffness)")),
    Variable::input(vr::T_SLOPES_MEAN, "T_slopes_mean", "Torque", "N.m", 0.0, "The share of the tool's T_top_mean that its interface damping and stiffness carried over the last step along its own top (ASST output T_slopes_mean): where set after a step, the string leaves that share, and what it gave itself through C and K, out of the momentum correction (they are one load, taken implicitly by the string); unset, both count"),
    Variable::input(vr::F_SLOPES_MEAN, "F_slopes_mean", "Force", "N", 0.0, "The share of the tool's F_top_mean that its interface damping and stiffness carried over the last step (ASST output F_slopes_mean), used as T_slopes_mean"),
    Variable::input(vr::PHI_TOOL, "Phi_tool", "Angle", "rad", 0.0, tool_top!("angle (ASST output Phi_top)")),
    Variable::input(vr::OMEGA_TOOL, "omega_tool", "AngularVelocity", "rad/s", 0.0, tool_top!("angular velocity (ASST output omega_top)")),
    Variable::input(vr::U_TOOL, "U_tool", "Length", "m", 0.0, tool_top!("axial position (ASST output U_top)")),
    Variable::input(vr::V_TOOL, "v_tool", "Velocity", "m/s", 0.0, tool_top!("axial velocity (ASST output v_top)")),
];

// Dependencies. The lower end's position and velocity are states: no direct feedthrough. Its
// accelerations follow the loads of the tool and the imposed drive at once (the lowest element
// may be the top one). The top-drive torque in speed mode follows omega_td through the damper
// next to it; the hook load follows v_hook through the hook's damper. At initialization the
// string starts in the steady state of the inputs (DrillString::new), which depends on all of
// them but the means (which correct a step that has not been taken) and on every parameter.
/// The inputs before the means (their value references are their positions).
const BEFORE_MEANS: usize = vr::T_TOP_MEAN as usize;
const D_ALL: &[&str] = &names::<BEFORE_MEANS>(&[INPUTS.split_at(BEFORE_MEANS).0]);
// The stops' impulses make the lowest element's speeds jump at the communication point: its
// speeds, its accelerations (through the dampers) and, where the lowest element neighbours the
// top, the loads of the drive and the hook follow them at once.
const D_STOPS: &[&str] = &["T_stops_mean", "F_stops_mean"];
const D_ALL_STOPS: &[&str] = &names::<{ BEFORE_MEANS + 2 }>(&[INPUTS.split_at(BEFORE_MEANS).0, D_STOPS_VARS]);
const D_STOPS_VARS: &[Variable] = INPUTS.split_at(BEFORE_MEANS + 2).1.split_at(2).0;
const D_DRIVE: &[&str] = &["omega_td", "T_td", "T_stops_mean"];
const D_HOOK: &[&str] = &["v_hook", "F_hook", "F_stops_mean"];
/// Every known the start depends on: the inputs but the means over a last step (there is none),
/// the model's parameters and omega0.
const KNOWNS: [&str; D_ALL.len() + PARAMETERS.len() + 1] =
    names(&[INPUTS.split_at(BEFORE_MEANS).0, &PARAMS, &[OMEGA0]]);
const I_ALL: &[&str] = &KNOWNS;

#[allow(clippy::too_many_arguments)]
const fn output(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    description: &'static str,
    deps: &'static [&'static str],
    get: fn(&DrillString, &End, &Inputs) -> f64,
    rate: fn(&DrillString, &End, &Inputs) -> f64,
) -> RealOutput {
    let var = Variable::output(vr, name, ty, unit, description, deps, I_ALL);
    RealOutput { var, get, rate }
}

/// The Real outputs, sorted by value reference, each with its rate.
#[rustfmt::skip]
pub const REAL_OUTPUTS: [RealOutput; 9] = [
    output(vr::PHI_END, "Phi_end", "Angle", "rad", "Angle of the string's lower end, the tool's top (to ASST Phi_t)", NO_DEPS, |_, e, _| e.Phi, |_, r, _| r.Phi),
    output(vr::OMEGA_END, "omega_end", "AngularVelocity", "rad/s", "Angular speed of the lower end (the derivative of Phi_end)", D_STOPS, |_, e, _| e.omega, |_, r, _| r.omega),
    output(vr::U_END, "U_end", "Length", "m", "Axial position of the lower end, downwards (to ASST U_t)", NO_DEPS, |_, e, _| e.U, |_, r, _| r.U),
    output(vr::V_END, "v_end", "Velocity", "m/s", "Axial velocity of the lower end, downwards (the derivative of U_end)", D_STOPS, |_, e, _| e.v, |_, r, _| r.v),
    output(vr::ALPHA_END, "alpha_end", "AngularAcceleration", "rad/s2", "Angular acceleration of the lower end under the inputs now", D_ALL_STOPS, |_, e, _| e.alpha, |_, r, _| r.alpha),
    output(vr::A_END, "a_end", "Acceleration", "m/s2", "Axial acceleration of the lower end under the inputs now, downwards", D_ALL_STOPS, |_, e, _| e.a, |_, r, _| r.a),
    output(vr::T_DRIVE, "T_drive", "Torque", "N.m", "Torque the top drive delivers: what imposing omega_td takes (top_mode = 0), or T_td (top_mode = 1)", D_DRIVE, |s, _, u| s.top_drive_torque(u), |s, _, u| s.top_drive_torque_rate(u)),
    output(vr::OMEGA_DRIVE, "omega_drive", "AngularVelocity", "rad/s", "Speed of the top drive now: omega_td as set (top_mode = 0), or that of the top inertia (top_mode = 1)", D_DRIVE, |s, _, u| s.top_drive_speed_with(u), |s, _, u| s.top_drive_speed_rate(u)),
    output(vr::F_HOOK_LOAD, "F_hook_load", "Force", "N", "Force in the hook, upwards: the weight the hook carries", D_HOOK, |s, _, u| s.hook_load(u), |s, _, u| s.hook_load_rate(u)),
];

/// The parameters of the model that are integers (model, modes, number of elements): Integer
/// variables of the FMU.
pub const INTEGER_PARAMETERS: [&str; 4] = ["model", "top_mode", "hook_mode", "N"];

/// The model's parameters as variables, value references 100 and up.
const PARAMS: [Variable; PARAMETERS.len()] = parameters(100, &PARAMETERS, &TYPES, &INTEGER_PARAMETERS);

/// The FMU's own parameter: the speed the string rotates at when it starts.
#[rustfmt::skip]
pub const OMEGA0: Variable = Variable::parameter(vr::OMEGA0, "omega0", "AngularVelocity", "rad/s", 5.0, None, None,
    "Speed at which the whole string rotates at the start, wound up to carry the loads at that speed (DrillString::new)");

const OUTPUTS: [Variable; REAL_OUTPUTS.len()] = {
    let mut out = [Variable::REAL; REAL_OUTPUTS.len()];
    let mut k = 0;
    while k < out.len() {
        out[k] = REAL_OUTPUTS[k].var;
        k += 1;
    }
    out
};

/// The lowest element's inertia and mass: the body the tool's stops resolve their impacts
/// against (ASST parameters I_t and M_t).
#[rustfmt::skip]
pub const CALCULATED: [Variable; 2] = [
    Variable::calculated(vr::I_LOW, "I_low", "Inertia", "kg.m2", "Inertia of the lowest torsional element, the string's lower end: what the tool below takes as I_t (its stops resolve their impacts against it)", &PARAM_NAMES),
    Variable::calculated(vr::M_LOW, "M_low", "Mass", "kg", "Mass of the lowest axial element: what the tool below takes as M_t", &PARAM_NAMES),
];
const PARAM_NAMES: [&str; PARAMETERS.len()] = names(&[&PARAMS]);

/// The variables, sorted by value reference.
pub const VARIABLES: [Variable; INPUTS.len() + OUTPUTS.len() + PARAMS.len() + 1 + CALCULATED.len()] =
    sorted(concat(&[&INPUTS, &OUTPUTS, &PARAMS, &[OMEGA0], &CALCULATED]));

const _: () = assert!(
    PARAMETERS.len() < 100,
    "the parameters' references stay below the own ones"
);
const _: () = assert!(matches!(VARIABLES[0].ty, VarType::Real));

/// Everything modelDescription.xml says.
pub const MODEL_INFO: ModelInfo = ModelInfo {
    model_name: "DrillString",
    model_identifier: "DrillString",
    description: "A linear torsional and axial drill string above the anti stick-slip tool: the 2-DOF pendulum of Navarro-Lopez & Suarez (2004), the 4-DOF model of Navarro-Lopez & Cortes (2007) or N lumped elements from geometry, propagated exactly over a step (matrix exponential); the tool's loads enter in split form with its interface inertia",
    author: "ASST FMU project",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("drillstring ", env!("CARGO_PKG_VERSION"), " build.rs"),
    default_start: 0.0,
    default_stop: 30.0,
    default_step: 1e-3,
    // Inputs are linear over a step (order-1 derivatives; those of the interface inertia and the
    // means, held over a step, are accepted and ignored); every Real output gives its first
    // derivative.
    capabilities: Capabilities {
        variable_step: true,
        max_input_derivative_order: 1,
        max_output_derivative_order: 1,
        get_and_set_state: true,
        serialize_state: true,
    },
    units: &UNITS,
    types: &TYPES,
    variables: &VARIABLES,
};
