//! The regularized sign s(omega) = tanh(omega / omega_eps) of both laws.
//!
//! The friction and cutting torques are set-valued at omega = 0 (Navarro-López & Cortés 2007,
//! Eq. of the Karnopp model; Richard, Germay & Detournay 2007, Eq. for T_f). A co-simulation FMU
//! evaluates its law at instants and cannot hold a stick phase by an event, so the sign is
//! regularized. tanh is chosen over the algebraic w / sqrt(w^2 + omega_eps^2) (used by NORCE's
//! `Simulator4nDOF`, `Detournay.cs`): both have the same slope 1/omega_eps at 0, hence the same
//! stability limit ([`crate::min_omega_eps`]), but the error of tanh away from 0 is exponentially
//! small, `1 - tanh(x) <= 2 exp(-2x)`, against `1 - x / sqrt(1 + x^2) <= 1 / (2 x^2)` for the
//! algebraic form: at |omega| = 10 omega_eps, 4e-9 against 5e-3.

/// s(omega) = tanh(omega / omega_eps).
pub fn s(omega: f64, omega_eps: f64) -> f64 {
    (omega / omega_eps).tanh()
}

/// ds/domega = 1 / (omega_eps cosh^2(omega / omega_eps)) [s/rad].
pub fn ds(omega: f64, omega_eps: f64) -> f64 {
    let c = (omega / omega_eps).cosh();
    1.0 / (omega_eps * c * c)
}

/// d^2 s/domega^2 = -2 tanh(omega / omega_eps) / (omega_eps^2 cosh^2(omega / omega_eps)) [s^2/rad^2].
pub fn dds(omega: f64, omega_eps: f64) -> f64 {
    let x = omega / omega_eps;
    let c = x.cosh();
    -2.0 * x.tanh() / (omega_eps * omega_eps * c * c)
}

/// An upper bound of |s(omega) - sign(omega)|: 2 exp(-2 |omega| / omega_eps).
pub fn error_bound(omega: f64, omega_eps: f64) -> f64 {
    2.0 * (-2.0 * omega.abs() / omega_eps).exp()
}
