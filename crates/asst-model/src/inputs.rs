//! The inputs of the tool over a time interval, in a form the solver integrates exactly.
//!
//! Each input is a [`Signal`]: a quadratic in tau = t - t0 (value, first and second derivative at
//! t0) plus at most one harmonic term. That covers the FMI input model (values and input
//! derivatives over a communication step) and the paper's loading (constant plus harmonic)
//! without approximation.

use std::cell::Cell;

/// Entries of a [`SinCosMemo`]. A master stepping by h re-anchors the inputs every step, so the
/// solver evaluates sin and cos of omega (t_{n+1} - t_n); that difference, rounded, takes only a
/// handful of values (for t_n = n 1e-3 over 5 s, 4 values cover 92 % of the steps).
const MEMO_ENTRIES: usize = 4;

/// The sines and cosines of the last arguments asked for: a step length that repeats costs no
/// `sin_cos`, and terms of one frequency evaluated at one instant share one. A pure cache: the
/// values are bit for bit those of `x.sin_cos()`.
#[derive(Clone, Debug)]
pub struct SinCosMemo {
    entries: [Cell<[f64; 3]>; MEMO_ENTRIES],
    next: Cell<usize>,
}

impl Default for SinCosMemo {
    fn default() -> Self {
        Self {
            entries: std::array::from_fn(|_| Cell::new([f64::NAN, 0.0, 1.0])),
            next: Cell::new(0),
        }
    }
}

impl SinCosMemo {
    #[inline]
    pub fn sin_cos(&self, x: f64) -> (f64, f64) {
        // At an anchor: sin(+-0) = +-0 and cos(0) = 1 exactly.
        if x == 0.0 {
            return (x, 1.0);
        }
        for e in &self.entries {
            let [a, s, c] = e.get();
            if a == x {
                return (s, c);
            }
        }
        let (s, c) = x.sin_cos();
        let i = self.next.get();
        self.entries[i].set([x, s, c]);
        self.next.set((i + 1) % MEMO_ENTRIES);
        (s, c)
    }
}

/// a cos(omega tau) + b sin(omega tau).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Harmonic {
    pub omega: f64,
    pub a: f64,
    pub b: f64,
}

impl Harmonic {
    pub const ZERO: Self = Self {
        omega: 0.0,
        a: 0.0,
        b: 0.0,
    };

    /// amp sin(omega t + phase) in absolute time t, written relative to the anchor t0.
    pub fn sine(amp: f64, omega: f64, phase: f64, t0: f64) -> Self {
        let (s, c) = (omega * t0 + phase).sin_cos();
        Self {
            omega,
            a: amp * s,
            b: amp * c,
        }
    }

    /// a = 0 and b = 0 (either zero of each). On the bits: a comparison of floats costs a
    /// test for NaN each, and this is asked for every term of every input at every step.
    #[inline]
    pub fn is_zero(&self) -> bool {
        // Without the sign bit, +0 and -0 are the only doubles whose bits are all zero.
        (self.a.to_bits() | self.b.to_bits()) << 1 == 0
    }

    /// The value and its first three derivatives at tau.
    #[inline]
    pub fn eval(&self, tau: f64) -> [f64; 4] {
        if self.is_zero() {
            return [0.0; 4];
        }
        let w = self.omega;
        if tau == 0.0 {
            // At the anchor, where every step starts.
            return [self.a, w * self.b, -w * w * self.a, -w * w * w * self.b];
        }
        let (s, c) = (w * tau).sin_cos();
        self.eval_sc(s, c)
    }

    /// As [`Harmonic::eval`], with sin and cos taken from (and kept in) `memo`, and without the
    /// test for a zero term: for the solver's forcing and particular terms, never zero by
    /// construction (a zero term would still evaluate to zeros).
    #[inline]
    pub fn eval_with(&self, tau: f64, memo: &SinCosMemo) -> [f64; 4] {
        if tau == 0.0 {
            let w = self.omega;
            return [self.a, w * self.b, -w * w * self.a, -w * w * w * self.b];
        }
        let (s, c) = memo.sin_cos(self.omega * tau);
        self.eval_sc(s, c)
    }

    /// The value and its first three derivatives where sin(omega tau) = s and cos(omega tau) = c.
    #[inline]
    fn eval_sc(&self, s: f64, c: f64) -> [f64; 4] {
        let w = self.omega;
        let f = self.a * c + self.b * s;
        let df = w * (self.b * c - self.a * s);
        [f, df, -w * w * f, -w * w * df]
    }

    /// The integral of the term from tau_a to tau_b: (a sin + b (1 - cos)) / omega at each end,
    /// a (tau_b - tau_a) for a term of frequency 0.
    pub fn integral(&self, tau_a: f64, tau_b: f64) -> f64 {
        if self.is_zero() {
            return 0.0;
        }
        let w = self.omega;
        if w == 0.0 {
            return self.a * (tau_b - tau_a);
        }
        let (sa, ca) = (w * tau_a).sin_cos();
        let (sb, cb) = (w * tau_b).sin_cos();
        (self.a * (sb - sa) - self.b * (cb - ca)) / w
    }

    /// The same term re-anchored at tau0 (so that it reads a' cos(omega s) + b' sin(omega s), s = tau - tau0).
    pub fn shifted(&self, tau0: f64) -> Self {
        let [f, df, ..] = self.eval(tau0);
        let b = if self.omega == 0.0 { 0.0 } else { df / self.omega };
        Self {
            omega: self.omega,
            a: f,
            b,
        }
    }
}

/// An input over an interval: c0 + c1 tau + c2 tau^2 / 2 + harmonic(tau), tau = t - t0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Signal {
    /// Value, first and second derivative of the polynomial part at the anchor.
    pub c: [f64; 3],
    pub harmonic: Harmonic,
}

impl Signal {
    pub const ZERO: Self = Self {
        c: [0.0; 3],
        harmonic: Harmonic::ZERO,
    };

    pub const fn constant(value: f64) -> Self {
        Self {
            c: [value, 0.0, 0.0],
            harmonic: Harmonic::ZERO,
        }
    }

    /// A quadratic given by its value, rate and (constant) second derivative at the anchor.
    pub const fn quadratic(value: f64, d1: f64, d2: f64) -> Self {
        Self {
            c: [value, d1, d2],
            harmonic: Harmonic::ZERO,
        }
    }

    /// The value and its first two derivatives at tau.
    #[inline]
    pub fn eval(&self, tau: f64) -> [f64; 3] {
        let [h, dh, ddh, _] = self.harmonic.eval(tau);
        [
            self.c[0] + tau * (self.c[1] + 0.5 * tau * self.c[2]) + h,
            self.c[1] + tau * self.c[2] + dh,
            self.c[2] + ddh,
        ]
    }

    /// As [`Signal::eval`], with sin and cos taken from (and kept in) `memo`.
    #[inline]
    pub fn eval_with(&self, tau: f64, memo: &SinCosMemo) -> [f64; 3] {
        let [h, dh, ddh, _] = self.harmonic.eval_with(tau, memo);
        [
            self.c[0] + tau * (self.c[1] + 0.5 * tau * self.c[2]) + h,
            self.c[1] + tau * self.c[2] + dh,
            self.c[2] + ddh,
        ]
    }

    /// The integral of the signal from tau_a to tau_b.
    pub fn integral(&self, tau_a: f64, tau_b: f64) -> f64 {
        polynomial_integral(&self.c, tau_a, tau_b) + self.harmonic.integral(tau_a, tau_b)
    }

    /// The same signal re-anchored at tau0.
    pub fn shifted(&self, tau0: f64) -> Self {
        let p = Signal {
            c: self.c,
            harmonic: Harmonic::ZERO,
        }
        .eval(tau0);
        Self {
            c: p,
            harmonic: self.harmonic.shifted(tau0),
        }
    }

    pub fn is_finite(&self) -> bool {
        // v - v is 0 for a finite v and NaN for an infinity or a NaN: one test, no branches.
        #[allow(clippy::eq_op)]
        let z = |v: f64| v - v;
        let h = &self.harmonic;
        z(self.c[0]) + z(self.c[1]) + z(self.c[2]) + z(h.omega) + z(h.a) + z(h.b) == 0.0
    }
}

/// The integral from tau_a to tau_b of c0 + c1 tau + c2 tau^2 / 2.
pub(crate) fn polynomial_integral(c: &[f64; 3], tau_a: f64, tau_b: f64) -> f64 {
    let primitive = |t: f64| t * (c[0] + t * (c[1] / 2.0 + t * c[2] / 6.0));
    primitive(tau_b) - primitive(tau_a)
}

/// The four inputs of the tool over an interval starting at the anchor time.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Rotation of the top section Phi_t \[rad\].
    pub Phi_t: Signal,
    /// Axial displacement of the top section U_t \[m\], positive downwards.
    pub U_t: Signal,
    /// Weight on bit W_b \[N\], the axial load of the rock on the bit, positive upwards on the bit.
    pub W_b: Signal,
    /// Torque on bit T_b [N m], the rock's resisting torque.
    pub T_b: Signal,
}

impl Inputs {
    /// The same inputs re-anchored at tau0.
    pub fn shifted(&self, tau0: f64) -> Self {
        Self {
            Phi_t: self.Phi_t.shifted(tau0),
            U_t: self.U_t.shifted(tau0),
            W_b: self.W_b.shifted(tau0),
            T_b: self.T_b.shifted(tau0),
        }
    }

    pub fn is_finite(&self) -> bool {
        self.Phi_t.is_finite() & self.U_t.is_finite() & self.W_b.is_finite() & self.T_b.is_finite()
    }
}

/// A loading known in closed form for all time: it gives its exact [`Inputs`] anchored at any t0.
pub trait Loading {
    fn inputs_at(&self, t0: f64) -> Inputs;
}

/// The loading of Section 4: Phi_t = Omega_t t, U_t = 0, W_b = W_0 + W_1 sin(w t),
/// T_b = T_0 + T_1 sin(w t).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HarmonicLoading {
    /// Top rotation speed [rad/s] (pi in the paper).
    pub Omega_t: f64,
    /// Top axial speed [m/s] (0 in the paper).
    pub V_t: f64,
    pub W_0: f64,
    pub W_1: f64,
    pub T_0: f64,
    pub T_1: f64,
    /// Angular frequency of the bit loads [rad/s] (2 pi in the paper).
    pub omega: f64,
}

impl HarmonicLoading {
    /// Phi_t = pi t, U_t = 0, W_b = 1e4 (8 + sin 2 pi t) N, T_b = 1e3 (8 + sin 2 pi t) N m.
    pub const fn paper() -> Self {
        Self {
            Omega_t: std::f64::consts::PI,
            V_t: 0.0,
            W_0: 8e4,
            W_1: 1e4,
            T_0: 8e3,
            T_1: 1e3,
            omega: 2.0 * std::f64::consts::PI,
        }
    }
}

impl Loading for HarmonicLoading {
    fn inputs_at(&self, t0: f64) -> Inputs {
        // sin(w t) = sin(w t0) cos(w tau) + cos(w t0) sin(w tau).
        let (s, c) = (self.omega * t0).sin_cos();
        let sine = |amp: f64| Harmonic {
            omega: self.omega,
            a: amp * s,
            b: amp * c,
        };
        Inputs {
            Phi_t: Signal::quadratic(self.Omega_t * t0, self.Omega_t, 0.0),
            U_t: Signal::quadratic(self.V_t * t0, self.V_t, 0.0),
            W_b: Signal {
                c: [self.W_0, 0.0, 0.0],
                harmonic: sine(self.W_1),
            },
            T_b: Signal {
                c: [self.T_0, 0.0, 0.0],
                harmonic: sine(self.T_1),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Harmonic;

    #[test]
    fn a_term_is_zero_exactly_when_both_coefficients_compare_equal_to_zero() {
        let values = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -5e-324,
            1.0,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for a in values {
            for b in values {
                let h = Harmonic { omega: 3.0, a, b };
                assert_eq!(h.is_zero(), a == 0.0 && b == 0.0, "a = {a:e}, b = {b:e}");
            }
        }
    }
}
