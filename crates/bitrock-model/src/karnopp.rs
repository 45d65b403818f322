//! Law 0: the bit friction of Navarro-López & Cortés, "Avoiding harmful oscillations in a
//! drillstring through dynamical analysis", J. Sound Vib. 307 (2007) 152-171, with the bit's
//! viscous damping c_b, under a weight on bit from an axial rock spring and damper.
//!
//! ```text
//! T_b = c_b omega + W_b R_b mu_b(|omega|) s(omega)
//! mu_b(w) = mu_cb + (mu_sb - mu_cb) exp(-gamma_b |w| / v_f)             (Stribeck decay)
//! W_b = max(0, W_ob + k_rock (U - U_0 - rop (t - t_0)) + c_rock (v - rop))
//! ```
//!
//! Karnopp's zero-velocity band D_v (stick when |omega| < D_v and the applied torque is below the
//! static torque mu_sb W_ob R_b) needs the applied torque, which an FMU evaluated at instants does
//! not see; the set-valued sign is regularized instead ([`crate::sign`]). The rock spring is an
//! addition for the coupled demo: the rock surface moves down at rop from the bit's start
//! position U_0, and k_rock = c_rock = 0 give the source's constant weight W_ob.

use crate::sign::{dds, ds, s};
use crate::{Bit, Params};

/// mu_b(w) = mu_cb + (mu_sb - mu_cb) exp(-gamma_b |w| / v_f).
pub fn mu_b(p: &Params, w: f64) -> f64 {
    p.mu_cb + (p.mu_sb - p.mu_cb) * (-p.gamma_b * w.abs() / p.v_f).exp()
}

/// dmu_b/dw at w >= 0: -(mu_sb - mu_cb) (gamma_b / v_f) exp(-gamma_b w / v_f).
pub fn dmu_b(p: &Params, w: f64) -> f64 {
    -(p.mu_sb - p.mu_cb) * (p.gamma_b / p.v_f) * (-p.gamma_b * w.abs() / p.v_f).exp()
}

/// The rock spring's force before the unilateral contact: W_ob + k_rock (U - U_0 - rop (t - t_0))
/// + c_rock (v - rop) \[N\]; the bit is off bottom where it is <= 0.
pub fn contact_force(p: &Params, t0: f64, U_0: f64, t: f64, bit: &Bit) -> f64 {
    p.W_ob + p.k_rock * (bit.U - U_0 - p.rop * (t - t0)) + p.c_rock * (bit.v - p.rop)
}

/// W_b = max(0, contact force) \[N\].
pub fn W_b(p: &Params, t0: f64, U_0: f64, t: f64, bit: &Bit) -> f64 {
    contact_force(p, t0, U_0, t, bit).max(0.0)
}

/// T_b = c_b omega + W_b R_b mu_b(|omega|) s(omega) [N m].
pub fn T_b(p: &Params, W_b: f64, omega: f64) -> f64 {
    p.c_b * omega + W_b * p.R_b * mu_b(p, omega) * s(omega, p.omega_eps)
}

/// dT_b/domega = c_b + W_b R_b [mu_b'(|omega|) |s(omega)| + mu_b(|omega|) s'(omega)]
/// [N m s/rad]; at omega = 0 it is c_b + W_b R_b mu_sb / omega_eps, the largest value.
pub fn dT_b_domega(p: &Params, W_b: f64, omega: f64) -> f64 {
    p.c_b + W_b * friction_slope(p, omega)
}

/// The friction's part of dT_b/domega per unit weight on bit, R_b [mu_b'(|omega|) |s(omega)| +
/// mu_b(|omega|) s'(omega)] [m s/rad].
pub fn friction_slope(p: &Params, omega: f64) -> f64 {
    let sw = s(omega, p.omega_eps);
    p.R_b * (dmu_b(p, omega) * sw.abs() + mu_b(p, omega) * ds(omega, p.omega_eps))
}

/// d^2 mu_b/dw^2 at w >= 0: (mu_sb - mu_cb) (gamma_b / v_f)^2 exp(-gamma_b w / v_f).
pub fn ddmu_b(p: &Params, w: f64) -> f64 {
    let k = p.gamma_b / p.v_f;
    (p.mu_sb - p.mu_cb) * k * k * (-k * w.abs()).exp()
}

/// d^2 T_b / domega^2 = W_b R_b g'(omega), g(omega) = mu_b'(|omega|) |s(omega)| + mu_b(|omega|)
/// s'(omega) even in omega, so with a = |omega| and sigma its sign,
/// g' = sigma (mu_b''(a) s(a) + 2 mu_b'(a) s'(a) + mu_b(a) s''(a)) [N m s^2/rad^2]. At omega = 0 it
/// has a kink (the Stribeck decay in |omega|): `sigma` says which side, the sign of the motion.
pub fn ddT_b_domega2(p: &Params, W_b: f64, omega: f64, sigma: f64) -> f64 {
    let a = omega.abs();
    let e = p.omega_eps;
    W_b * p.R_b * sigma * (ddmu_b(p, a) * s(a, e) + 2.0 * dmu_b(p, a) * ds(a, e) + mu_b(p, a) * dds(a, e))
}

/// dT_b/dW_b = R_b mu_b(|omega|) s(omega) \[m\].
pub fn dT_b_dW_b(p: &Params, omega: f64) -> f64 {
    p.R_b * mu_b(p, omega) * s(omega, p.omega_eps)
}
