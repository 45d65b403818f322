//! The closed form of the activated tool: the linear oscillator of Eq (9) in x = dPhi,
//!
//! ```text
//! M_eq x'' + c x' + k x = F(tau),   F = T_e - T_a,   c = D_b alpha r_i,   k = K_b alpha r_i
//! ```
//!
//! for a forcing that is a quadratic plus harmonic terms ([`Forcing`]). Its solution is a
//! particular solution found by undetermined coefficients (`Particular`) plus the free response
//! e^{-sigma s} (y0 C(s) + w S(s)) (`Free`), so x and its first three derivatives are known in
//! closed form at any instant.

use crate::dynamics::{Forcing, MAX_HARMONICS};
use crate::inputs::{Harmonic, SinCosMemo};
use crate::params::Derived;

/// The particular solution of Eq (9) for a [`Forcing`]: q0 + q1 tau + q2 tau^2 / 2 plus one
/// term per harmonic of the forcing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Particular {
    q: [f64; 3],
    /// Non-resonant terms A cos + B sin, or (resonance, c = 0 and omega = omega_n) tau (A cos + B sin).
    pub(crate) terms: [(Harmonic, bool); MAX_HARMONICS],
    /// The frequency response used for each term, by frequency.
    gains: [(f64, Gain); MAX_HARMONICS],
    n: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Gain {
    Regular { re: f64, im: f64 },
    Resonant { inv_2mw: f64 },
}

impl Default for Gain {
    fn default() -> Self {
        Gain::Regular { re: 0.0, im: 0.0 }
    }
}

impl Particular {
    /// The particular solution for `f`. The frequency responses of `previous` are reused for the
    /// harmonics whose frequency has not changed, which is every step of a steady loading.
    #[cfg(test)]
    pub(crate) fn new(d: &Derived, f: &Forcing, previous: &Particular) -> Self {
        let mut p = *previous;
        p.update(d, f);
        p
    }

    /// Becomes the particular solution for `f`, in place (no struct built and copied each step),
    /// keeping the frequency responses of the harmonics whose frequency has not changed.
    pub(crate) fn update(&mut self, d: &Derived, f: &Forcing) {
        let (m, c, k) = (d.M_eq, d.c_eq, d.k_eq);
        let [f0, f1, f2] = f.poly;
        let q2 = f2 / k;
        let q1 = (f1 - c * q2) / k;
        let q0 = (f0 - m * q2 - c * q1) / k;
        self.q = [q0, q1, q2];
        let previous_n = self.n;
        for (i, h) in f.harmonics().iter().enumerate() {
            let w = h.omega;
            let gain = match self.gains[i] {
                (omega, g) if i < previous_n && omega == w => g,
                _ => Self::gain(d, w),
            };
            self.gains[i] = (w, gain);
            self.terms[i] = match gain {
                // A cos + B sin with (k - m w^2) A + c w B = a and (k - m w^2) B - c w A = b.
                Gain::Regular { re, im } => (
                    Harmonic {
                        omega: w,
                        a: re * h.a - im * h.b,
                        b: re * h.b + im * h.a,
                    },
                    false,
                ),
                // Undamped resonance: x_p = tau (A cos + B sin) with 2 m w (B cos - A sin) = a cos + b sin.
                Gain::Resonant { inv_2mw } => (
                    Harmonic {
                        omega: w,
                        a: -h.b * inv_2mw,
                        b: h.a * inv_2mw,
                    },
                    true,
                ),
            };
        }
        self.n = f.harmonics().len();
    }

    /// Forgets the frequency responses kept for reuse: the oscillator's constants changed.
    pub(crate) fn forget_gains(&mut self) {
        self.n = 0;
    }

    /// The oscillator's response to a harmonic of frequency w: 1 / (k - m w^2 + i c w).
    fn gain(d: &Derived, w: f64) -> Gain {
        let (m, c, k) = (d.M_eq, d.c_eq, d.k_eq);
        let kk = k - m * w * w;
        let cc = c * w;
        let det = kk * kk + cc * cc;
        if det > (1e-12 * k) * (1e-12 * k) {
            Gain::Regular {
                re: kk / det,
                im: cc / det,
            }
        } else {
            Gain::Resonant {
                inv_2mw: 1.0 / (2.0 * m * w),
            }
        }
    }

    /// x_p, x_p', x_p'', x_p''' at tau.
    #[inline]
    #[cfg(test)]
    pub(crate) fn eval(&self, tau: f64) -> [f64; 4] {
        self.eval_with(tau, &SinCosMemo::default())
    }

    /// As [`Particular::eval`], with sines and cosines taken from (and kept in) `memo`.
    #[inline(always)]
    pub(crate) fn eval_with(&self, tau: f64, memo: &SinCosMemo) -> [f64; 4] {
        let [q0, q1, q2] = self.q;
        let mut out = [q0 + tau * (q1 + 0.5 * tau * q2), q1 + tau * q2, q2, 0.0];
        for (h, resonant) in &self.terms[..self.n] {
            let s = h.eval_with(tau, memo);
            if *resonant {
                out[0] += tau * s[0];
                out[1] += s[0] + tau * s[1];
                out[2] += 2.0 * s[1] + tau * s[2];
                out[3] += 3.0 * s[2] + tau * s[3];
            } else {
                for i in 0..4 {
                    out[i] += s[i];
                }
            }
        }
        out
    }
}

/// The free response e^{-sigma s} (y0 C(s) + w S(s)), where C and S solve u'' = -lambda u with
/// C(0) = 1, C'(0) = 0, S(0) = 0, S'(0) = 1 and lambda = k/m - sigma^2 (cos and sin for the
/// under-damped tool, 1 and s when critically damped, cosh and sinh when over-damped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Free {
    pub(crate) sigma: f64,
    pub(crate) lambda: f64,
    /// sqrt(|lambda|).
    pub(crate) root: f64,
    /// The undamped natural frequency sqrt(k / M_eq) of the oscillator integrated (the tool's
    /// own, [`Derived::omega_n`], without the rock's slopes).
    pub(crate) omega_0: f64,
}

impl Free {
    /// The free response of Eq (9) with the constants it integrates, c_eq and k_eq (> 0); a
    /// negative c_eq (the rock's velocity weakening) makes sigma < 0, a response that grows.
    pub(crate) fn new(d: &Derived) -> Self {
        let sigma = d.c_eq / (2.0 * d.M_eq);
        let lambda = d.k_eq / d.M_eq - sigma * sigma;
        Self {
            sigma,
            lambda,
            root: lambda.abs().sqrt(),
            omega_0: (d.k_eq / d.M_eq).sqrt(),
        }
    }

    /// The fastest rate of the free response [1/s or rad/s]: |sigma| + sqrt(|lambda|).
    pub(crate) fn fastest(&self) -> f64 {
        self.sigma.abs() + self.root
    }

    /// (e^{-sigma s} C(s), e^{-sigma s} S(s)), without overflow in the over-damped case.
    #[inline]
    #[cfg(test)]
    pub(crate) fn basis(&self, s: f64) -> (f64, f64) {
        self.basis_with(s, &SinCosMemo::default())
    }

    /// As [`Free::basis`], with sin and cos taken from (and kept in) `memo`.
    #[inline(always)]
    pub(crate) fn basis_with(&self, s: f64, memo: &SinCosMemo) -> (f64, f64) {
        if self.lambda > 0.0 {
            let e = if self.sigma == 0.0 {
                1.0
            } else {
                (-self.sigma * s).exp()
            };
            let (sn, cs) = memo.sin_cos(self.root * s);
            (e * cs, e * sn / self.root)
        } else if self.lambda < 0.0 {
            let bs = self.root * s;
            if bs.abs() < 1.0 {
                // Near critical damping: sinh keeps its digits where the exponentials would cancel.
                let e = (-self.sigma * s).exp();
                return (e * bs.cosh(), e * bs.sinh() / self.root);
            }
            let p = ((self.root - self.sigma) * s).exp();
            let q = (-(self.root + self.sigma) * s).exp();
            (0.5 * (p + q), 0.5 * (p - q) / self.root)
        } else {
            let e = (-self.sigma * s).exp();
            (e, e * s)
        }
    }

    /// The shortest time scale of the free response: its period, or 2 pi / omega_0 when it does
    /// not oscillate. (An over-damped response's fast mode, e^(-(sigma + root) s), is monotone
    /// and dies out: the cells follow the natural frequency, which the rock's stiffness raises.)
    pub(crate) fn period(&self) -> f64 {
        std::f64::consts::TAU / if self.lambda > 0.0 { self.root } else { self.omega_0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    fn derived(d_b: f64, k_b: f64) -> Derived {
        let mut p = Params::table2();
        p.D_b = d_b;
        p.K_b = k_b;
        p.validate().unwrap()
    }

    fn forcing(d: &Derived) -> Forcing {
        let mut f = Forcing {
            poly: [120.0, -35.0, 8.0],
            ..Default::default()
        };
        f.harmonics[0] = Harmonic {
            omega: 2.0 * std::f64::consts::PI,
            a: 300.0,
            b: -700.0,
        };
        f.harmonics[1] = Harmonic {
            omega: d.omega_n * 1.7,
            a: -50.0,
            b: 20.0,
        };
        f.n_harmonics = 2;
        f
    }

    /// The residual of Eq (9), M_eq x'' + c x' + k x - F, relative to the size of its terms.
    fn residual(d: &Derived, x: [f64; 4], f: f64) -> f64 {
        let terms = [d.M_eq * x[2], d.c * x[1], d.k * x[0], f];
        let scale = terms.iter().map(|t| t.abs()).fold(1e-300, f64::max);
        (terms[0] + terms[1] + terms[2] - terms[3]).abs() / scale
    }

    #[test]
    fn particular_solution_satisfies_eq_9() {
        // Undamped, lightly damped and over-damped (D_b large) tools.
        for d_b in [0.0, 2e4, 5e6] {
            let d = derived(d_b, 9.5e5);
            let f = forcing(&d);
            let p = Particular::new(&d, &f, &Particular::default());
            for tau in [0.0, 0.013, 0.37, 2.9] {
                let x = p.eval(tau);
                assert!(residual(&d, x, f.eval(tau)[0]) < 1e-12, "D_b {d_b} tau {tau}");
                // The third derivative agrees with the derivative of Eq (9): m x''' + c x'' + k x' = F'.
                let r = d.M_eq * x[3] + d.c * x[2] + d.k * x[1] - f.rate(tau);
                assert!(
                    r.abs() < 1e-9 * (d.k * x[1].abs() + f.rate(tau).abs() + 1.0),
                    "jerk D_b {d_b}"
                );
            }
        }
    }

    #[test]
    fn resonant_forcing_has_a_growing_particular_solution() {
        let d = derived(0.0, 9.5e5);
        let mut f = Forcing {
            poly: [0.0; 3],
            ..Default::default()
        };
        f.harmonics[0] = Harmonic {
            omega: d.omega_n,
            a: 10.0,
            b: 4.0,
        };
        f.n_harmonics = 1;
        let p = Particular::new(&d, &f, &Particular::default());
        assert!(p.terms[0].1, "exact resonance must take the secular form");
        for tau in [0.5, 3.0, 40.0] {
            assert!(residual(&d, p.eval(tau), f.eval(tau)[0]) < 1e-11);
        }
    }

    #[test]
    fn free_response_solves_the_homogeneous_equation_from_its_initial_values() {
        // Under-damped, critically damped (c^2 = 4 k m) and over-damped.
        let d0 = derived(0.0, 9.5e5);
        let critical = 2.0 * (d0.k * d0.M_eq).sqrt() / (d0.alpha * d0.r_i);
        for d_b in [0.0, 3e4, critical, 4.0 * critical] {
            let d = derived(d_b, 9.5e5);
            let free = Free::new(&d);
            let (y0, v0) = (0.3, -1.1);
            let w = v0 + free.sigma * y0;
            let y = |s: f64| {
                let (ec, es) = free.basis(s);
                y0 * ec + w * es
            };
            assert!((y(0.0) - y0).abs() < 1e-15);
            let hstep = 1e-5;
            for s in [0.0, 0.2, 1.3] {
                let (ym, yc, yp) = (y(s - hstep), y(s), y(s + hstep));
                let dy = (yp - ym) / (2.0 * hstep);
                let ddy = (yp - 2.0 * yc + ym) / (hstep * hstep);
                let scale = d.k * yc.abs() + d.M_eq * ddy.abs() + 1e-3;
                assert!(
                    (d.M_eq * ddy + d.c * dy + d.k * yc).abs() < 1e-4 * scale,
                    "D_b {d_b} s {s}"
                );
                if s == 0.0 {
                    // Central difference: truncation error h^2 y''' / 6, below 1e-7 for these rates.
                    assert!((dy - v0).abs() < 1e-6, "initial rate D_b {d_b}: {dy}");
                }
            }
        }
    }
}
