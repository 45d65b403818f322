//! The BitRock variable table: the single source of modelDescription.xml (build.rs), the GUID and
//! the get/set dispatch of the FMU (src/adapter.rs). An input or output is one line below, an
//! output's line holding its getter and its derivative; a physical parameter is its declaration in the model
//! (`bitrock_model::PARAMETERS`), with the value reference 100 + its index. build.rs compiles this
//! very file as a module, so it uses nothing of this crate.
//!
//! Value references: inputs 0-3, Real outputs 10-24, parameters 100-.

use bitrock_model::{Bit, BitRock, LoadRates, Loads, PARAMETERS};
use fmi2::variables::{Capabilities, ModelInfo, SimpleType, Unit, Variable, concat, names, parameters};

/// Value references, by variable.
pub mod vr {
    pub const PHI_BIT: u32 = 0;
    pub const OMEGA_BIT: u32 = 1;
    pub const U_BIT: u32 = 2;
    pub const V_BIT: u32 = 3;
    pub const W_B: u32 = 10;
    pub const T_B: u32 = 11;
    pub const D_CUT: u32 = 12;
    pub const C_EQ: u32 = 13;
    pub const DW_DPHI: u32 = 14;
    pub const DW_DOMEGA: u32 = 15;
    pub const DW_DU: u32 = 16;
    pub const DW_DV: u32 = 17;
    pub const DT_DPHI: u32 = 18;
    pub const DT_DU: u32 = 19;
    pub const DT_DV: u32 = 20;
    pub const PHI_EVAL: u32 = 21;
    pub const OMEGA_EVAL: u32 = 22;
    pub const U_EVAL: u32 = 23;
    pub const V_EVAL: u32 = 24;
}

/// A Real output and how it is read: from the law, its time, the bit's motion and the loads; and
/// its first time derivative (fmi2GetRealOutputDerivatives) from the loads' rates along the bit's
/// motion that the input derivatives give ([`BitRock::rates`]).
#[derive(Clone, Copy)]
pub struct RealOutput {
    pub var: Variable,
    pub get: fn(&BitRock, f64, &Bit, &Loads) -> f64,
    pub rate: fn(&LoadRates) -> f64,
}

#[rustfmt::skip]
pub const UNITS: [Unit; 14] = [
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1 },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1 },
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0 },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, rad: 0 },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0 },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0 },
    Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1 },
    Unit { name: "N/m", kg: 1, m: 0, s: -2, rad: 0 },
    Unit { name: "N.s/m", kg: 1, m: 0, s: -1, rad: 0 },
    Unit { name: "Pa", kg: 1, m: -1, s: -2, rad: 0 },
    Unit { name: "N/rad", kg: 1, m: 1, s: -2, rad: -1 },
    Unit { name: "N.s/rad", kg: 1, m: 1, s: -1, rad: -1 },
    Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1 },
    Unit { name: "N.s", kg: 1, m: 1, s: -1, rad: 0 },
];

/// Declared types; a parameter takes the first with its unit.
#[rustfmt::skip]
pub const TYPES: [SimpleType; 16] = [
    SimpleType::real("Angle", "Angle", "rad", "Rotation angle"),
    SimpleType::real("AngularVelocity", "AngularVelocity", "rad/s", "Angular velocity"),
    SimpleType::real("Length", "Length", "m", "Length or axial position"),
    SimpleType::real("Velocity", "Velocity", "m/s", "Velocity"),
    SimpleType::real("Force", "Force", "N", "Force"),
    SimpleType::real("Torque", "Torque", "N.m", "Torque"),
    SimpleType::real("RotationalDampingConstant", "RotationalDampingConstant", "N.m.s/rad", "Torsional damping coefficient"),
    SimpleType::real("TranslationalSpringConstant", "TranslationalSpringConstant", "N/m", "Axial stiffness"),
    SimpleType::real("TranslationalDampingConstant", "TranslationalDampingConstant", "N.s/m", "Axial damping coefficient"),
    SimpleType::real("Stress", "Pressure", "Pa", "Specific energy or contact strength"),
    SimpleType::real("Coefficient", "", "", "Dimensionless coefficient"),
    SimpleType::real("ForcePerAngle", "", "N/rad", "Axial force per radian of rotation"),
    SimpleType::real("ForcePerAngularVelocity", "", "N.s/rad", "Axial force per unit angular velocity"),
    SimpleType::real("RotationalSpringConstant", "RotationalSpringConstant", "N.m/rad", "Torque per radian of rotation"),
    SimpleType::real("TorquePerLength", "", "N", "Torque per metre of axial displacement"),
    SimpleType::real("TorquePerVelocity", "", "N.s", "Torque per unit axial velocity"),
];

/// The inputs: the bit's motion (the ASST's outputs Phi_b, omega_b, U_b, v_b).
#[rustfmt::skip]
pub const INPUTS: [Variable; 4] = [
    Variable::input(vr::PHI_BIT, "Phi_bit", "Angle", "rad", 0.0, "Angle of the bit, cumulative (ASST output Phi_b)"),
    Variable::input(vr::OMEGA_BIT, "omega_bit", "AngularVelocity", "rad/s", 0.0, "Angular speed of the bit (ASST output omega_b)"),
    Variable::input(vr::U_BIT, "U_bit", "Length", "m", 0.0, "Axial position of the bit, downwards (ASST output U_b)"),
    Variable::input(vr::V_BIT, "v_bit", "Velocity", "m/s", 0.0, "Axial velocity of the bit, downwards (ASST output v_b)"),
];

// Dependencies: the loads are functions of the bit's motion now (and, for the cutting law, of the
// rock surface its history cut). At initialization the law starts with the bit where the inputs
// put it, so the loads depend on them and on every parameter.
const D_AXIAL: &[&str] = &["Phi_bit", "U_bit", "v_bit"];
const D_ALL: &[&str] = &["Phi_bit", "omega_bit", "U_bit", "v_bit"];
const D_PHI: &[&str] = &["Phi_bit"];
const D_OMEGA: &[&str] = &["omega_bit"];
const D_U: &[&str] = &["U_bit"];
const D_V: &[&str] = &["v_bit"];
/// Every known of initialization: the inputs and the law's parameters.
const KNOWNS: [&str; INPUTS.len() + PARAMETERS.len()] = names(&[&INPUTS, &PARAMS]);

#[allow(clippy::too_many_arguments)]
const fn output(
    vr: u32,
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    description: &'static str,
    deps: &'static [&'static str],
    get: fn(&BitRock, f64, &Bit, &Loads) -> f64,
    rate: fn(&LoadRates) -> f64,
) -> RealOutput {
    RealOutput {
        var: Variable::output(vr, name, ty, unit, description, deps, &KNOWNS),
        get,
        rate,
    }
}

/// The slopes' rates: the linear law of the loads about the bit's motion at a communication point
/// is held over the step (the ASST integrates it implicitly), so their derivative is 0.
const HELD: fn(&LoadRates) -> f64 = |_| 0.0;

/// The Real outputs, sorted by value reference, each with its rate.
#[rustfmt::skip]
pub const REAL_OUTPUTS: [RealOutput; 15] = [
    output(vr::W_B, "W_b", "Force", "N", "Weight on bit: the rock's axial load on the bit, pushing it up (to ASST W_b)", D_AXIAL, |_, _, _, l| l.W_b, |r| r.W_b),
    output(vr::T_B, "T_b", "Torque", "N.m", "Torque on bit: the rock's torque on the bit, resisting the rotation (to ASST T_b)", D_ALL, |_, _, _, l| l.T_b, |r| r.T_b),
    output(vr::D_CUT, "d_cut", "Length", "m", "Depth of cut per revolution (law 1; negative off bottom, where the bit is -d_cut / n above the rock the last blade left; 0 for law 0)", D_AXIAL, |_, _, _, l| l.d, |r| r.d),
    output(vr::C_EQ, "dT_b_domega", "RotationalDampingConstant", "N.m.s/rad", "dT_b/domega_bit now: the damping the law acts with, which bounds the communication step of an explicit coupling (docs/coupling.md); with the six slopes below (to ASST dT_b_domega) the loads' linear law about the bit's motion", D_ALL, |r, t, b, _| r.dT_b_domega(t, b), |r| r.dT_b_domega),
    output(vr::DW_DPHI, "dW_b_dPhi", "ForcePerAngle", "N/rad", "dW_b/dPhi_bit now (law 1: the depth of cut grows as the bit turns ahead; 0 for law 0). Held over a step, the linear law about the bit's motion at the communication point (to ASST dW_b_dPhi): Constant between communication points, its derivative is 0", D_ALL, |r, t, b, _| r.derivatives(t, b).dW_b_dPhi, HELD),
    output(vr::DW_DOMEGA, "dW_b_domega", "ForcePerAngularVelocity", "N.s/rad", "dW_b/domega_bit now: 0 for both laws (the weight does not follow the speed). Held over a step (to ASST dW_b_domega): Constant between communication points, its derivative is 0", D_ALL, |r, t, b, _| r.derivatives(t, b).dW_b_domega, HELD),
    output(vr::DW_DU, "dW_b_dU", "TranslationalSpringConstant", "N/m", "dW_b/dU_bit now: the rock's axial stiffness (law 0: k_rock in contact; law 1: a zeta epsilon dd/dU on bottom; 0 off bottom). Held over a step (to ASST dW_b_dU): Constant between communication points, its derivative is 0", D_ALL, |r, t, b, _| r.derivatives(t, b).dW_b_dU, HELD),
    output(vr::DW_DV, "dW_b_dv", "TranslationalDampingConstant", "N.s/m", "dW_b/dv_bit now: the rock's axial damping (law 0: c_rock in contact; 0 for law 1). Held over a step (to ASST dW_b_dv): Constant between communication points, its derivative is 0", D_ALL, |r, t, b, _| r.derivatives(t, b).dW_b_dv, HELD),
    output(vr::DT_DPHI, "dT_b_dPhi", "RotationalSpringConstant", "N.m/rad", "dT_b/dPhi_bit now (law 1: through the depth of cut; 0 for law 0). Held over a step (to ASST dT_b_dPhi): Constant between communication points, its derivative is 0", D_ALL, |r, t, b, _| r.derivatives(t, b).dT_b_dPhi, HELD),
    output(vr::DT_DU, "dT_b_dU", "TorquePerLength", "N", "dT_b/dU_bit now: the torque's change with the weight the bit's axial position makes (law 0: dT_b/dW_b k_rock in contact). Held over a step (to ASST dT_b_dU): Constant between communication points, its derivative is 0", D_ALL, |r, t, b, _| r.derivatives(t, b).dT_b_dU, HELD),
    output(vr::DT_DV, "dT_b_dv", "TorquePerVelocity", "N.s", "dT_b/dv_bit now (law 0: dT_b/dW_b c_rock in contact; 0 for law 1). Held over a step (to ASST dT_b_dv): Constant between communication points, its derivative is 0", D_ALL, |r, t, b, _| r.derivatives(t, b).dT_b_dv, HELD),
    output(vr::PHI_EVAL, "Phi_eval", "Angle", "rad", "The bit's angle the loads and their slopes are evaluated at: the input Phi_bit as the law holds it (to ASST Phi_b_rock: the point of the linear law, which a master that passes the bit's motion a step late, Jacobi, moves away from the tool's)", D_PHI, |_, _, b, _| b.Phi, |r| r.bit.Phi),
    output(vr::OMEGA_EVAL, "omega_eval", "AngularVelocity", "rad/s", "The bit's speed the loads and their slopes are evaluated at: the input omega_bit (to ASST omega_b_rock)", D_OMEGA, |_, _, b, _| b.omega, |r| r.bit.omega),
    output(vr::U_EVAL, "U_eval", "Length", "m", "The bit's axial position the loads and their slopes are evaluated at: the input U_bit (to ASST U_b_rock)", D_U, |_, _, b, _| b.U, |r| r.bit.U),
    output(vr::V_EVAL, "v_eval", "Velocity", "m/s", "The bit's axial velocity the loads and their slopes are evaluated at: the input v_bit (to ASST v_b_rock)", D_V, |_, _, b, _| b.v, |r| r.bit.v),
];

/// The parameters of the law that are integers: Integer variables of the FMU.
pub const INTEGER_PARAMETERS: [&str; 2] = ["law", "n_blades"];

/// The law's parameters as variables, value references 100 and up.
const PARAMS: [Variable; PARAMETERS.len()] = parameters(100, &PARAMETERS, &TYPES, &INTEGER_PARAMETERS);

const OUTPUTS: [Variable; REAL_OUTPUTS.len()] = {
    let mut out = [Variable::REAL; REAL_OUTPUTS.len()];
    let mut k = 0;
    while k < out.len() {
        out[k] = REAL_OUTPUTS[k].var;
        k += 1;
    }
    out
};

/// The variables, sorted by value reference.
pub const VARIABLES: [Variable; INPUTS.len() + OUTPUTS.len() + PARAMS.len()] = concat(&[&INPUTS, &OUTPUTS, &PARAMS]);

/// Everything modelDescription.xml says.
pub const MODEL_INFO: ModelInfo = ModelInfo {
    model_name: "BitRock",
    model_identifier: "BitRock",
    description: "The rock below the bit: weight and torque on bit from the bit's motion, by the Karnopp/Stribeck bit friction of Navarro-Lopez & Cortes (2007) under a weight from an axial rock spring, or the cutting and wear-flat law of Richard, Germay & Detournay (2007) with the depth of cut from the bit's own angle-indexed history",
    author: "ASST FMU project",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("bitrock ", env!("CARGO_PKG_VERSION"), " build.rs"),
    default_start: 0.0,
    default_stop: 30.0,
    default_step: 1e-3,
    // The law is evaluated at communication points, at the inputs as set; their order-1
    // derivatives (held inputs without them) give the outputs' rates by the chain rule.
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
