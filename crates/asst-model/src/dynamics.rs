//! Eqs (9)-(14): the torques on the tool and the forcing of the activated oscillator.

use crate::inputs::{Harmonic, Inputs, SinCosMemo, polynomial_integral};
use crate::params::{Derived, Params};

/// The most harmonic terms a forcing can hold: one per input.
pub const MAX_HARMONICS: usize = 4;

/// The forcing of Eq (9) over an interval, F(tau) = T_e(tau) - T_a:
/// f0 + f1 tau + f2 tau^2 / 2 plus harmonic terms (those of equal frequency merged).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forcing {
    pub poly: [f64; 3],
    pub harmonics: [Harmonic; MAX_HARMONICS],
    pub n_harmonics: usize,
}

impl Forcing {
    fn add_harmonic(&mut self, scale: f64, h: &Harmonic) {
        if h.is_zero() || scale == 0.0 {
            return;
        }
        let (a, b) = (scale * h.a, scale * h.b);
        for slot in &mut self.harmonics[..self.n_harmonics] {
            if slot.omega == h.omega {
                slot.a += a;
                slot.b += b;
                return;
            }
        }
        self.harmonics[self.n_harmonics] = Harmonic { omega: h.omega, a, b };
        self.n_harmonics += 1;
    }

    /// F = T_e - T_a with T_e of Eq (11): r_i M_b U_t'' + I_b Phi_t'' + r_i W_b + T_b.
    pub fn new(p: &Params, d: &Derived, u: &Inputs) -> Self {
        let mut f = Forcing::default();
        f.rebuild(p, d, u);
        f
    }

    /// Becomes the forcing of `u`, in place (no struct built and copied each step).
    #[inline]
    pub fn rebuild(&mut self, p: &Params, d: &Derived, u: &Inputs) {
        let (r_i, m_b) = (d.r_i, p.M_b);
        self.poly = [
            r_i * m_b * u.U_t.c[2] + p.I_b * u.Phi_t.c[2] + r_i * u.W_b.c[0] + u.T_b.c[0] - d.T_a,
            r_i * u.W_b.c[1] + u.T_b.c[1],
            r_i * u.W_b.c[2] + u.T_b.c[2],
        ];
        self.n_harmonics = 0;
        // The second derivative of a harmonic is -omega^2 times itself.
        let w2 = |h: &Harmonic| -h.omega * h.omega;
        self.add_harmonic(r_i * m_b * w2(&u.U_t.harmonic), &u.U_t.harmonic);
        self.add_harmonic(p.I_b * w2(&u.Phi_t.harmonic), &u.Phi_t.harmonic);
        self.add_harmonic(r_i, &u.W_b.harmonic);
        self.add_harmonic(1.0, &u.T_b.harmonic);
    }

    pub fn harmonics(&self) -> &[Harmonic] {
        &self.harmonics[..self.n_harmonics]
    }

    /// F, F', F'' at tau.
    #[inline]
    pub fn eval(&self, tau: f64) -> [f64; 3] {
        let [f0, f1, f2] = self.poly;
        let mut out = [f0 + tau * (f1 + 0.5 * tau * f2), f1 + tau * f2, f2];
        for h in self.harmonics() {
            let [v, dv, ddv, _] = h.eval(tau);
            out[0] += v;
            out[1] += dv;
            out[2] += ddv;
        }
        out
    }

    /// As [`Forcing::eval`], with sines and cosines taken from (and kept in) `memo`.
    #[inline(always)]
    pub fn eval_with(&self, tau: f64, memo: &SinCosMemo) -> [f64; 3] {
        let [f0, f1, f2] = self.poly;
        let mut out = [f0 + tau * (f1 + 0.5 * tau * f2), f1 + tau * f2, f2];
        for h in self.harmonics() {
            let [v, dv, ddv, _] = h.eval_with(tau, memo);
            out[0] += v;
            out[1] += dv;
            out[2] += ddv;
        }
        out
    }

    /// F and its first N - 1 derivatives at tau.
    pub fn derivatives<const N: usize>(&self, tau: f64) -> [f64; N] {
        self.derivatives_with(tau, &SinCosMemo::default())
    }

    /// As [`Forcing::derivatives`], with sines and cosines taken from (and kept in) `memo`.
    pub fn derivatives_with<const N: usize>(&self, tau: f64, memo: &SinCosMemo) -> [f64; N] {
        let mut out = [0.0; N];
        let [f0, f1, f2] = self.poly;
        let poly = [f0 + tau * (f1 + 0.5 * tau * f2), f1 + tau * f2, f2];
        for (o, p) in out.iter_mut().zip(poly) {
            *o = p;
        }
        for h in self.harmonics() {
            let [v, dv, ..] = h.eval_with(tau, memo);
            let (mut even, mut odd) = (v, dv);
            for n in (0..N).step_by(2) {
                out[n] += even;
                if n + 1 < N {
                    out[n + 1] += odd;
                }
                even *= -h.omega * h.omega;
                odd *= -h.omega * h.omega;
            }
        }
        out
    }

    /// F' at tau only.
    #[inline]
    pub fn rate(&self, tau: f64) -> f64 {
        let mut r = self.poly[1] + tau * self.poly[2];
        for h in self.harmonics() {
            r += h.eval(tau)[1];
        }
        r
    }

    /// The integral of F from tau_a to tau_b.
    pub fn integral(&self, tau_a: f64, tau_b: f64) -> f64 {
        let harmonics: f64 = self.harmonics().iter().map(|h| h.integral(tau_a, tau_b)).sum();
        polynomial_integral(&self.poly, tau_a, tau_b) + harmonics
    }

    /// The shortest period of the harmonic terms, or infinity.
    pub fn shortest_period(&self) -> f64 {
        self.harmonics()
            .iter()
            .filter(|h| h.omega != 0.0)
            .map(|h| std::f64::consts::TAU / h.omega.abs())
            .fold(f64::INFINITY, f64::min)
    }
}

/// The relative acceleration of Eq (14), dPhi'' = (F - c dPhi' - k dPhi) / M_eq with
/// F = T_e - T_a, c = D_b alpha r_i and k = K_b alpha r_i: Eq (9) solved for the acceleration.
/// With the rock's slopes F is T_e - T_a with the loads' free parts and c, k take the loads'
/// share linear in the relative motion (`c_eq`, `k_eq`; [`crate::rock`]).
/// Differentiated n times, Eq (9) keeps this form in the next derivatives, so the same function
/// gives the jerk from (F', dPhi', dPhi'') and every term of the Taylor series of a stretch.
#[allow(non_snake_case)]
#[inline(always)]
pub fn dPhi_ddot(d: &Derived, F: f64, dPhi: f64, dPhi_dot: f64) -> f64 {
    (F - d.c_eq * dPhi_dot - d.k_eq * dPhi) / d.M_eq
}

/// Eq (14) with the tool's own c and k, for F = T_e - T_a with the rock's loads as they are at
/// the motion (dPhi, dPhi'): the same relative acceleration as [`dPhi_ddot`] with the loads'
/// free parts and c_eq, k_eq; and without slopes the same expression.
#[allow(non_snake_case)]
#[inline(always)]
pub fn dPhi_ddot_own(d: &Derived, F: f64, dPhi: f64, dPhi_dot: f64) -> f64 {
    (F - d.c * dPhi_dot - d.k * dPhi) / d.M_eq
}

/// Internal torque of Eq (12): T_i = T_a + D_b alpha r_i dPhi_dot + K_b alpha r_i dPhi.
#[allow(non_snake_case)]
#[inline]
pub fn T_i(d: &Derived, dPhi: f64, dPhi_dot: f64) -> f64 {
    d.T_a + d.c * dPhi_dot + d.k * dPhi
}

/// The interface inertia [J_tt, J_tu, J_ut, J_uu] of the tool seen from its top: the loads it
/// passes up grow by J times the top's accelerations (Phi_t'', U_t'').
///
/// At rest (Eq 15) the lower part moves with the top: T_top = I_b Phi_t'' + T_b and
/// F_top = M_b U_t'' - M_b g + W_b, so J = diag(I_b, M_b). Activated, Eq (14) gives
/// dPhi'' = (r_i M_b U_t'' + I_b Phi_t'' + ...) / M_eq, and with Phi_b'' = Phi_t'' - dPhi'' and
/// U_b'' = U_t'' - alpha dPhi'' in Eqs (7) and (6):
///
/// ```text
/// J_tt = I_b (1 - I_b / M_eq) = I_b M_b alpha r_i / M_eq     J_tu = -I_b r_i M_b / M_eq
/// J_ut = -M_b alpha I_b / M_eq                              J_uu = M_b (1 - alpha r_i M_b / M_eq) = M_b I_b / M_eq
/// ```
///
/// J_tu and J_ut differ (by r_i / alpha) because the spline's friction makes the constraint
/// non-ideal: the matrix is not symmetric.
pub fn interface_inertia(p: &Params, d: &Derived, active: bool) -> [f64; 4] {
    if !active {
        return [p.I_b, 0.0, 0.0, p.M_b];
    }
    let (i_b, m_b) = (p.I_b, p.M_b);
    [
        i_b * (m_b * d.alpha * d.r_i) / d.M_eq,
        -i_b * d.r_i * m_b / d.M_eq,
        -m_b * d.alpha * i_b / d.M_eq,
        m_b * i_b / d.M_eq,
    ]
}
