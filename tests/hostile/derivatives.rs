//! The derivatives ASST.fmu promises (canInterpolateInputs, maxOutputDerivativeOrder = 1) and the
//! short last step of a master's rounded time, through the host's `derivatives` room (the
//! companions' suites use it too): every Real input takes an order-1 derivative (a generic test),
//! every Real output's derivative is its rate along the inputs' motion (a
//! finite difference over a short step), and a step of 1e-13 s after 10 000 steps moves the
//! outputs by their physics, with values only, velocities or both derivatives.

use crate::fmu;
use fmi_host::derivatives::*;

/// The tool activated and compressing at t0 = 0.3 s (Table 2, the top accelerating, the loads
/// rising), with the energy tallies on: every output moves but the interface inertia, constant
/// while the tool slides, and the impacts' tally.
const PARAMS: &[(&str, f64)] = &[
    ("energy", 1.0),
    ("omega_t_start", 3.0),
    ("v_t_start", 0.002),
    ("D_b", 2e4),
];
const MOTION: &[Motion] = &[
    Motion::new("Phi_t", 0.0, 3.0, 0.8),
    Motion::new("U_t", 0.0, 0.002, 0.01),
    Motion::new("W_b", 8e4, 1e4, -3e3),
    Motion::new("T_b", 8e3, 1.5e3, 200.0),
];
const STILL: &[&str] = &[
    "J_tt", "J_tu", "J_ut", "J_uu", "D_impact", "C_tt", "C_tu", "C_ut", "C_uu", "K_tt", "K_tu", "K_ut", "K_uu",
];

/// The same with the rock's slopes (a stiff, damped rock, a torque that follows the speed, the
/// weight and the angle): the relative motion carries them, the interface damping and stiffness
/// stay 0 while the tool slides. The loads' own derivatives are ignored with slopes, so the
/// differences are taken under the FMU's own input model.
const SLOPES: &[Motion] = &[
    Motion::new("Phi_t", 0.0, 3.0, 0.8),
    Motion::new("U_t", 0.0, 0.002, 0.01),
    Motion::new("W_b", 8e4, 0.0, 0.0),
    Motion::new("T_b", 8e3, 0.0, 0.0),
    Motion::new("dW_b_dPhi", -2e4, 0.0, 0.0),
    Motion::new("dW_b_dU", 5e7, 0.0, 0.0),
    Motion::new("dW_b_dv", 1e5, 0.0, 0.0),
    Motion::new("dT_b_dPhi", 300.0, 0.0, 0.0),
    Motion::new("dT_b_domega", 2.5e3, 0.0, 0.0),
    Motion::new("dT_b_dU", 6.2e6, 0.0, 0.0),
    Motion::new("dT_b_dv", 1.2e4, 0.0, 0.0),
];

/// The outputs' derivatives are those of the FMU's input model over the step: with values and
/// both derivatives of a quadratic motion it is the motion itself, and the difference may set the
/// inputs again after the short step; with velocities only (what OMSimulator passes) the top's
/// velocity reaches the stated one a step late (docs/coupling.md), so the difference is taken
/// under the FMU's own input model, without new inputs.
#[test]
fn every_output_derivative_is_the_rate_along_the_inputs() {
    for (orders, reset) in [(2, true), (2, false), (1, false)] {
        let drive = Drive {
            params: PARAMS,
            motion: MOTION,
            orders,
            unset: &[],
        };
        let report = output_derivatives_are_the_rates_along_the_inputs(fmu(), &drive, 300, 1e-6, STILL, reset);
        for (name, rate, fd) in report {
            println!("orders {orders}, reset {reset}: {name:>12} derivative {rate:+.9e} finite difference {fd:+.9e}");
        }
    }
    let drive = Drive {
        params: PARAMS,
        motion: SLOPES,
        orders: 2,
        unset: &[],
    };
    for (name, rate, fd) in output_derivatives_are_the_rates_along_the_inputs(fmu(), &drive, 300, 1e-6, STILL, false) {
        println!("with slopes: {name:>12} derivative {rate:+.9e} finite difference {fd:+.9e}");
    }
}

#[test]
fn a_rounding_step_moves_the_outputs_by_their_physics() {
    for orders in [0, 1, 2] {
        let drive = Drive {
            params: PARAMS,
            motion: MOTION,
            orders,
            unset: &[],
        };
        for (name, change, bound) in a_rounding_step_moves_the_outputs_by_their_rates_only(fmu(), &drive, 10_000) {
            println!("orders {orders}: {name:>12} moved {change:+.3e} (bound {bound:.3e})");
        }
    }
}
