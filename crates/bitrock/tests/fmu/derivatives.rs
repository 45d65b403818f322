//! The derivatives BitRock.fmu promises (canInterpolateInputs, maxOutputDerivativeOrder = 1) and
//! the short last step of a master's rounded time, through the workspace's generic C-like host:
//! every Real input takes an order-1 derivative, every Real output's derivative is the rate of the
//! loads along the bit's motion the input derivatives give (the chain rule of `BitRock::rates`),
//! for both laws; a step of 1e-13 s moves the outputs by their physics.

use fmi_host::derivatives::*;

use crate::fmu;

/// The bit turning at about 2 rad/s and drilling down at about 1 cm/s, both accelerating.
const MOTION: &[Motion] = &[
    Motion::new("Phi_bit", 0.0, 2.0, 0.4),
    Motion::new("omega_bit", 2.0, 0.4, 0.0),
    Motion::new("U_bit", 0.0, 0.01, 2e-3),
    Motion::new("v_bit", 0.01, 2e-3, 0.0),
];

/// Law 0 on a stiff, damped rock whose surface moves down (every term of the weight on bit), and
/// law 1 (the rock surface it cut, sampled at each step, a blade pitch behind after 1 s).
const KARNOPP: &[(&str, f64)] = &[("k_rock", 5e7), ("c_rock", 1e5), ("rop", 9e-3), ("omega_eps", 0.05)];
const RGD: &[(&str, f64)] = &[("law", 1.0)];

#[test]
fn every_output_derivative_is_the_rate_along_the_inputs() {
    for (params, still) in [(KARNOPP, &["d_cut"][..]), (RGD, &[][..])] {
        for n in [200, 1000] {
            let drive = Drive {
                params,
                motion: MOTION,
                orders: 1,
                unset: &[],
            };
            for (name, rate, fd) in
                output_derivatives_are_the_rates_along_the_inputs(fmu(), &drive, n, 1e-6, still, true)
            {
                println!("{params:?} at {n} steps: {name:>12} derivative {rate:+.9e} finite difference {fd:+.9e}");
            }
        }
    }
}

#[test]
fn a_rounding_step_moves_the_outputs_by_their_physics() {
    for params in [KARNOPP, RGD] {
        for orders in [0, 1] {
            let drive = Drive {
                params,
                motion: MOTION,
                orders,
                unset: &[],
            };
            for (name, change, bound) in a_rounding_step_moves_the_outputs_by_their_rates_only(fmu(), &drive, 10_000) {
                println!("{params:?}, orders {orders}: {name:>12} moved {change:+.3e} (bound {bound:.3e})");
            }
        }
    }
}
