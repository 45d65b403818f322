//! The derivatives DrillString.fmu promises (canInterpolateInputs, maxOutputDerivativeOrder = 1)
//! and the short last step of a master's rounded time, through the workspace's generic C-like
//! host: every Real input takes an order-1 derivative (those of the inputs held over a step are
//! ignored, `hostile`), every Real output's derivative is its rate along the inputs'
//! motion, in speed and in torque and load mode, for the pendulum and the distributed string; a
//! step of 1e-13 s moves the outputs by their physics.

use fmi_host::derivatives::*;

use crate::fmu;

/// The inputs linear in time (the string takes order-1 derivatives), the tool's split loads of an
/// activated ASST (docs/coupling.md), its interface inertia held.
const MOTION: &[Motion] = &[
    Motion::new("omega_td", 2.0, 0.5, 0.0),
    Motion::new("T_td", 6e3, 800.0, 0.0),
    Motion::new("v_hook", 1e-3, 2e-4, 0.0),
    Motion::new("F_hook", 1.2e5, -3e3, 0.0),
    Motion::new("T_top0", 4e3, 600.0, 0.0),
    Motion::new("F_top0", -3e4, 2e3, 0.0),
    Motion::new("J_tt", 27.3, 0.0, 0.0),
    Motion::new("J_tu", -337.0, 0.0, 0.0),
    Motion::new("J_ut", -495.0, 0.0, 0.0),
    Motion::new("J_uu", 6110.0, 0.0, 0.0),
];

/// The tool's means over the last step are not set: set, they give the string the momentum the
/// tool took beyond what the split loads gave it (an impulse), which only the tool can say
/// consistently (tests/python/test_coupling.py runs them coupled); so do its stops' shares.
const UNSET: &[&str] = &["T_top_mean", "F_top_mean", "T_stops_mean", "F_stops_mean"];

/// Speed mode and torque/load mode of the pendulum (model 0), and the distributed string of 8
/// elements (model 2).
const CASES: [&[(&str, f64)]; 3] = [
    &[("omega0", 2.0)],
    &[("top_mode", 1.0), ("hook_mode", 1.0), ("omega0", 2.0)],
    &[("model", 2.0), ("N", 8.0), ("omega0", 2.0)],
];

#[test]
fn every_output_derivative_is_the_rate_along_the_inputs() {
    for params in CASES {
        let drive = Drive {
            params,
            motion: MOTION,
            orders: 1,
            unset: UNSET,
        };
        for (name, rate, fd) in output_derivatives_are_the_rates_along_the_inputs(fmu(), &drive, 200, 1e-6, &[], true) {
            println!("{params:?}: {name:>12} derivative {rate:+.9e} finite difference {fd:+.9e}");
        }
    }
}

#[test]
fn a_rounding_step_moves_the_outputs_by_their_physics() {
    for params in CASES {
        for orders in [0, 1] {
            let drive = Drive {
                params,
                motion: MOTION,
                orders,
                unset: UNSET,
            };
            for (name, change, bound) in a_rounding_step_moves_the_outputs_by_their_rates_only(fmu(), &drive, 10_000) {
                println!("{params:?}, orders {orders}: {name:>12} moved {change:+.3e} (bound {bound:.3e})");
            }
        }
    }
}
