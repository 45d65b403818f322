//! Law 1: the cutting and wear-flat law of Richard, Germay & Detournay, "A simplified model to
//! explore the root cause of stick-slip vibrations in drilling systems with drag bits",
//! J. Sound Vib. 305 (2007) 432-456, after Detournay & Defourny, IJRMMS 29 (1992) 13-23.
//!
//! As functions of the depth of cut per revolution d (the rock surface, [`crate::surface`]):
//!
//! ```text
//! W_c = a zeta epsilon d,  T_c = a^2 epsilon d / 2         (cutting, d > 0; zero off bottom)
//! W_f = a l sigma,         T_f = mu gamma a W_f / 2         (wear-flat contact, d > 0)
//! W_b = W_c + W_f,         T_b = (T_c + T_f) s(omega)
//! ```
//!
//! The source's contact force W_f is set-valued in [0, a l sigma] when U' = 0, and T_f when
//! omega = 0; here the contact is on with its full value as soon as the bit touches the rock
//! (d > 0), and the sign is regularized ([`crate::sign`]).
//!
//! Backward rotation (omega < 0), which RGD do not consider (their bit sticks, omega >= 0), keeps
//! the same amplitude with the sign reversed: T_b = (T_c + T_f) s(omega) < 0 resists it, while
//! no rock is cut and d stays that at the largest angle reached ([`crate::surface`]).

use crate::Params;
use crate::sign::{dds, ds, s};

/// The cutting forces (W_c, T_c) [N, N m] at depth of cut d; zero for d <= 0.
pub fn cutting(p: &Params, d: f64) -> (f64, f64) {
    if d > 0.0 {
        (p.a * p.zeta * p.epsilon * d, 0.5 * p.a * p.a * p.epsilon * d)
    } else {
        (0.0, 0.0)
    }
}

/// The wear-flat contact forces (W_f, T_f) [N, N m] at depth of cut d; zero for d <= 0.
pub fn wear_flat(p: &Params, d: f64) -> (f64, f64) {
    if d > 0.0 {
        let W_f = p.a * p.l * p.sigma;
        (W_f, 0.5 * p.mu * p.gamma * p.a * W_f)
    } else {
        (0.0, 0.0)
    }
}

/// (W_b, T_b) at depth of cut d and speed omega.
pub fn loads(p: &Params, d: f64, omega: f64) -> (f64, f64) {
    let (W_c, T_c) = cutting(p, d);
    let (W_f, T_f) = wear_flat(p, d);
    (W_c + W_f, (T_c + T_f) * s(omega, p.omega_eps))
}

/// dT_b/domega = (T_c + T_f) s'(omega) [N m s/rad].
pub fn dT_b_domega(p: &Params, d: f64, omega: f64) -> f64 {
    let (_, T_c) = cutting(p, d);
    let (_, T_f) = wear_flat(p, d);
    (T_c + T_f) * ds(omega, p.omega_eps)
}

/// d^2 T_b / domega^2 = (T_c + T_f) s''(omega) [N m s^2/rad^2].
pub fn ddT_b_domega2(p: &Params, d: f64, omega: f64) -> f64 {
    let (_, T_c) = cutting(p, d);
    let (_, T_f) = wear_flat(p, d);
    (T_c + T_f) * dds(omega, p.omega_eps)
}

/// The torque amplitude T_c + T_f on bottom under a weight W_b, from the law's own relation:
/// T_c = a W_c / (2 zeta), W_c = W_b - W_f; below W_f (contact only partly loaded, the source's
/// set-valued contact) the friction T_f = mu gamma a W_b / 2.
pub fn torque_at_weight(p: &Params, W_b: f64) -> f64 {
    let W_f = p.a * p.l * p.sigma;
    let W_c = (W_b - W_f).max(0.0);
    p.a * W_c / (2.0 * p.zeta) + 0.5 * p.mu * p.gamma * p.a * W_b.clamp(0.0, W_f)
}
