//! The rock's loads as a linear law of the bit's motion over an interval (docs/coupling.md, "The
//! rock's slopes"): the bit-side counterpart of the interface inertia.
//!
//! A bit-rock law evaluated at an instant gives W_b, T_b and their partial derivatives with
//! respect to the bit's motion q_b = (Phi_b, omega_b, U_b, v_b) there ([`Slopes`]). Over the
//! interval from the instant, the tool takes
//!
//! ```text
//! W_b(tau) = W_k(tau) + dW_b/dq_b . (q_b(tau) - q_b(0)),    T_b likewise,
//! ```
//!
//! W_k the load as given (held, or with its own rates). With Eq (1), Phi_b = Phi_t - x,
//! omega_b = Phi_t' - x', U_b = U_t - alpha x, v_b = U_t' - alpha x' (x = dPhi), each load splits
//! into a part that the top's motion drives and a part linear in the relative motion:
//!
//! ```text
//! W_b = W_free(tau) - k_W (x - x(0)) - c_W (x' - x'(0)),   k_W = dW_b/dPhi_b + alpha dW_b/dU_b,
//!                                                         c_W = dW_b/domega_b + alpha dW_b/dv_b,
//! W_free(tau) = W_k(tau) + dW_b/dq_b . (q_t(tau) - q_t(0)),
//! ```
//!
//! q_t = (Phi_t, Phi_t', U_t, U_t'), and T_b likewise. In T_e of Eq (11), r_i W_b + T_b, the
//! relative part moves to the left of Eq (9):
//!
//! ```text
//! M_eq x'' + (c + r_i c_W + c_T) x' + (k + r_i k_W + k_T) x
//!     = T_e,free(tau) - T_a + (r_i k_W + k_T) x(0) + (r_i c_W + c_T) x'(0)
//! ```
//!
//! (the motion since the start written as it is, so that at the start itself the loads and every
//! output are those of the loads as given, bit for bit).
//!
//! still a linear oscillator with constant coefficients over the interval and a forcing as
//! smooth as the top's motion: the closed form and the event location stay exact. At rest
//! (x = 0) the lower part moves with the top and the slopes only change the forcing. The tool's
//! own c and k keep their meaning in T_i (Eq 12) and the damper's dissipation; what the slopes
//! add is the rock's (its work is in W_bit).
//!
//! Negative slopes. A damping share below zero (the Stribeck law weakens with speed in slip,
//! dT_b/domega_b < 0) is integrated as it is: the free response grows as e^(-sigma t), exactly,
//! which is the linearised physics of the stick-slip instability. A stiffness share below zero
//! (the torque of a bit turning backwards falls with the weight, dT_b/dU_b < 0) would make the
//! relative motion statically unstable and, as it passes k + share = 0, the particular solution
//! singular: the negative one of k_W and k_T is then scaled down until the share is 0
//! ([`Slopes::relative_share`]); that part of the loads' change with the relative motion is held
//! over the interval, as without slopes, while their part that the top's motion drives stays.

use crate::inputs::{Harmonic, Signal};
use crate::oscillator::Free;
use crate::params::Derived;
use crate::tool::Tool;

/// The partial derivatives of the rock's loads on the bit with respect to the bit's motion at the
/// start of an interval, in the order (Phi_b, omega_b, U_b, v_b).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slopes {
    /// dW_b/dPhi_b [N/rad], dW_b/domega_b [N s/rad], dW_b/dU_b [N/m], dW_b/dv_b [N s/m].
    pub W_b: [f64; 4],
    /// dT_b/dPhi_b [N m/rad], dT_b/domega_b [N m s/rad], dT_b/dU_b \[N\], dT_b/dv_b [N s].
    pub T_b: [f64; 4],
}

/// The share of the loads linear in the relative motion: W_b = W_free - k\[0\] x - c\[0\] x',
/// T_b = T_free - k\[1\] x - c\[1\] x' (module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Relative {
    /// [k_W, k_T] [N/rad, N m/rad].
    pub k: [f64; 2],
    /// [c_W, c_T] [N s/rad, N m s/rad].
    pub c: [f64; 2],
}

impl Relative {
    /// The stiffness and damping the loads add to Eq (9) with the spline's radius r:
    /// (r k_W + k_T, r c_W + c_T).
    pub fn on_spline(&self, r: f64) -> (f64, f64) {
        (r * self.k[0] + self.k[1], r * self.c[0] + self.c[1])
    }
}

impl Slopes {
    pub const ZERO: Self = Self {
        W_b: [0.0; 4],
        T_b: [0.0; 4],
    };

    /// No slope at all: the loads are as given (held, or with their own rates).
    pub fn is_zero(&self) -> bool {
        self.W_b.iter().chain(&self.T_b).all(|&v| v == 0.0)
    }

    pub fn is_finite(&self) -> bool {
        self.W_b.iter().chain(&self.T_b).all(|v| v.is_finite())
    }

    /// The relative share of these slopes through the spline (Eq 1): k = d/dPhi_b + alpha
    /// d/dU_b, c = d/domega_b + alpha d/dv_b, for W_b and T_b.
    pub fn relative(&self, alpha: f64) -> Relative {
        let k = |s: &[f64; 4]| s[0] + alpha * s[2];
        let c = |s: &[f64; 4]| s[1] + alpha * s[3];
        Relative {
            k: [k(&self.W_b), k(&self.T_b)],
            c: [c(&self.W_b), c(&self.T_b)],
        }
    }

    /// The share linear in the relative motion that the tool integrates, for the spline radii
    /// `radii` (the paper's r_i, or the screw model's r_c and r_e): [`Slopes::relative`], unless
    /// the stiffness it adds to Eq (9), r k_W + k_T, is negative for one of the radii; then the
    /// negative one of k_W and k_T (or both) scaled by the largest factor in [0, 1] that makes it
    /// 0 for every radius (module documentation). The top's part of the law stays as it is.
    pub fn relative_share(&self, alpha: f64, radii: &[f64]) -> Relative {
        let mut rel = self.relative(alpha);
        let mut scale: f64 = 1.0;
        for &r in radii {
            let terms = [r * rel.k[0], rel.k[1]];
            if terms[0] + terms[1] < 0.0 {
                let pos: f64 = terms.iter().map(|t| t.max(0.0)).sum();
                let neg: f64 = -terms.iter().map(|t| t.min(0.0)).sum::<f64>();
                scale = scale.min(pos / neg);
            }
        }
        if scale < 1.0 {
            for k in &mut rel.k {
                if *k < 0.0 {
                    *k *= scale;
                }
            }
        }
        rel
    }

    /// The loads over the interval on the bit as the law gives them, split as the tool takes
    /// them (module documentation): the parts W_free and T_free that the top's motion drives,
    /// from the loads `w` and `t` as given (their values at the start and their own rates) and
    /// the top's motion `phi_t` and `u_t` over the interval. `None` when the harmonic terms of
    /// the loads and of the top do not share one frequency (a signal holds one harmonic; the
    /// FMU's inputs have none).
    pub fn free_loads(&self, w: &Signal, t: &Signal, phi_t: &Signal, u_t: &Signal) -> Option<(Signal, Signal)> {
        let free = |load: &Signal, s: &[f64; 4]| -> Option<Signal> {
            let mut out = *load;
            // q_t(tau) - q_t(0): the polynomial parts of the angle and its rate from the top's
            // coefficients [value, rate, acceleration] at the anchor.
            for (top, (d_pos, d_vel)) in [(phi_t, (s[0], s[1])), (u_t, (s[2], s[3]))] {
                let [_, c1, c2] = top.c;
                out.c[1] += d_pos * c1 + d_vel * c2;
                out.c[2] += d_pos * c2;
                let h = &top.harmonic;
                if !h.is_zero() {
                    // The harmonic's value a cos + b sin and its rate w (b cos - a sin), less
                    // their values at the anchor.
                    let term = Harmonic {
                        omega: h.omega,
                        a: d_pos * h.a + d_vel * h.omega * h.b,
                        b: d_pos * h.b - d_vel * h.omega * h.a,
                    };
                    out.c[0] -= term.a;
                    out.harmonic = merge(&out.harmonic, &term)?;
                }
            }
            Some(out)
        };
        Some((free(w, &self.W_b)?, free(t, &self.T_b)?))
    }
}

impl Tool {
    /// The rock's slopes in force, as given ([`Tool::set_inputs_with`]).
    pub fn slopes(&self) -> Slopes {
        self.slopes
    }

    /// int W_b dt and int T_b dt over the motion since the last call, and forgets them: kept
    /// while the rock's slopes are in force (`None` without: the loads are then the inputs, and
    /// their integrals those of the signals).
    pub fn take_load_integrals(&mut self) -> Option<[f64; 2]> {
        let integrals = std::mem::take(&mut self.load_integrals);
        self.rock_on.then_some(integrals)
    }

    /// The interface damping and stiffness now, [C_tt, C_tu, C_ut, C_uu] and [K_tt, K_tu, K_ut,
    /// K_uu]: how the loads the tool passes up follow the top's speeds and positions through the
    /// rock's slopes over an interval from now while the lower part moves with the top (at rest,
    /// or held: the slopes of T_b and W_b as they are); zero while it slides, where the relative
    /// motion carries them ([`crate::Outputs::C`]).
    pub fn interface_slopes(&self) -> ([f64; 4], [f64; 4]) {
        if self.active && !self.held {
            return ([0.0; 4], [0.0; 4]);
        }
        let s = &self.slopes;
        (
            [s.T_b[1], s.T_b[3], s.W_b[1], s.W_b[3]],
            [s.T_b[0], s.T_b[2], s.W_b[0], s.W_b[2]],
        )
    }

    /// Puts `slopes` in force: the oscillator's constants with the rock's share (Eq 9,
    /// [`crate::rock`]) for both laws; false when they are those in force already. The inputs
    /// must be loaded again after it (the forcing's particular solution and the search cells
    /// follow the constants).
    pub(crate) fn use_slopes(&mut self, slopes: Slopes) -> bool {
        if slopes == self.slopes {
            return false;
        }
        self.slopes = slopes;
        let alpha = self.d.alpha;
        let radii: Vec<f64> = std::iter::once(self.d.r_i)
            .chain(self.alt.as_deref().map(|a| a.d.r_i))
            .collect();
        self.rel = slopes.relative_share(alpha, &radii);
        self.rock_on = !slopes.is_zero();
        let rel = self.rel;
        let with_rock = |d: &mut Derived| {
            let (k, c) = rel.on_spline(d.r_i);
            d.k_eq = d.k + k;
            d.c_eq = d.c + c;
        };
        with_rock(&mut self.d);
        self.free = Free::new(&self.d);
        self.part.forget_gains();
        if let Some(alt) = self.alt.as_deref_mut() {
            with_rock(&mut alt.d);
            alt.free = Free::new(&alt.d);
            alt.part.forget_gains();
        }
        // The search cells follow the new constants.
        self.cell = 0.0;
        true
    }

    /// The rock's loads at tau for the relative motion x = [dPhi, dPhi', dPhi'', dPhi''']:
    /// W_b and T_b, each [value, rate, second derivative]: the free parts less the share linear
    /// in the relative motion ([`crate::rock`]); the inputs W_b and T_b without slopes.
    #[inline]
    pub(crate) fn loads_at(&self, tau: f64, x: [f64; 4]) -> ([f64; 3], [f64; 3]) {
        let w = self.inputs.W_b.eval_with(tau, &self.trig);
        let t = self.inputs.T_b.eval_with(tau, &self.trig);
        if !self.rock_on {
            return (w, t);
        }
        (self.less_relative(w, 0, &x), self.less_relative(t, 1, &x))
    }

    /// A load's free part `f` [value, rate, second derivative] less the relative share of load
    /// `i` (0 W_b, 1 T_b) for the motion x since the anchor.
    #[inline]
    pub(crate) fn less_relative(&self, f: [f64; 3], i: usize, x: &[f64; 4]) -> [f64; 3] {
        let (k, c) = (self.rel.k[i], self.rel.c[i]);
        let [x0, v0] = self.rock_anchor;
        [
            f[0] - k * (x[0] - x0) - c * (x[1] - v0),
            f[1] - k * x[1] - c * x[2],
            f[2] - k * x[2] - c * x[3],
        ]
    }

    /// What the anchor's relative motion adds to the forcing of Eq (9) under the law `d`: the
    /// relative share through the spline at the motion where the loads were given, (r k_W +
    /// k_T) x(0) + (r c_W + c_T) x'(0) (module documentation).
    pub(crate) fn anchor_share(&self, d: &Derived) -> f64 {
        let (k, c) = self.rel.on_spline(d.r_i);
        k * self.rock_anchor[0] + c * self.rock_anchor[1]
    }

    /// The loads' free parts after the top's speeds jumped by `jump` at tau ([`Tool::jump_top`]):
    /// W_b by dW_b/domega_b jump_omega + dW_b/dv_b jump_v at once and by the angle and position
    /// slopes times jump (tau' - tau) after it, T_b likewise; the forcing of Eq (9) follows.
    pub(crate) fn loads_follow_top_jump(&mut self, tau: f64, jump: [f64; 2]) {
        let s = self.slopes;
        for (signal, d) in [(&mut self.inputs.W_b, &s.W_b), (&mut self.inputs.T_b, &s.T_b)] {
            let (d_pos, d_vel) = (d[0] * jump[0] + d[2] * jump[1], d[1] * jump[0] + d[3] * jump[1]);
            signal.c[0] += d_vel - d_pos * tau;
            signal.c[1] += d_pos;
        }
        self.forcing.rebuild(&self.p, &self.d, &self.inputs);
        self.forcing.poly[0] += self.anchor_share(&self.d);
        self.part.update(&self.d, &self.forcing);
        if let Some(mut alt) = self.alt.take() {
            alt.forcing.rebuild(&self.p, &alt.d, &self.inputs);
            alt.forcing.poly[0] += self.anchor_share(&alt.d);
            alt.part.update(&alt.d, &alt.forcing);
            self.alt = Some(alt);
        }
    }
}

/// The sum of two harmonic terms of one frequency (either zero), or `None`.
fn merge(a: &Harmonic, b: &Harmonic) -> Option<Harmonic> {
    if a.is_zero() {
        return Some(*b);
    }
    if b.is_zero() {
        return Some(*a);
    }
    (a.omega == b.omega).then_some(Harmonic {
        omega: a.omega,
        a: a.a + b.a,
        b: a.b + b.b,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The free parts and the relative share give back the linear law at any instant: W_k(tau) +
    /// S . (q_b(tau) - q_b(0)) for a top with a harmonic and any relative motion.
    #[test]
    fn the_split_loads_are_the_linear_law_of_the_bits_motion() {
        let s = Slopes {
            W_b: [-7.0e4, 0.0, 5e7, 1e5],
            T_b: [300.0, 1.2e5, 4.0e6, 8e3],
        };
        let alpha = 0.081;
        let w = Signal::quadratic(5e4, -400.0, 30.0);
        let t = Signal::quadratic(7e3, 10.0, 0.0);
        let phi_t = Signal {
            c: [3.0, 2.0, 0.5],
            harmonic: Harmonic {
                omega: 4.0,
                a: 0.01,
                b: -0.02,
            },
        };
        let u_t = Signal::quadratic(1.5, 0.01, -0.2);
        let (x0, v0) = (0.03, -0.4);
        let rel = s.relative(alpha);
        let (wf, tf) = s.free_loads(&w, &t, &phi_t, &u_t).unwrap();
        // Any relative motion, here x = x0 + v0 tau + tau^2.
        let motion = |tau: f64| (x0 + v0 * tau + tau * tau, v0 + 2.0 * tau);
        let bit = |tau: f64| {
            let (x, v) = motion(tau);
            let (p, u) = (phi_t.eval(tau), u_t.eval(tau));
            [p[0] - x, p[1] - v, u[0] - alpha * x, u[1] - alpha * v]
        };
        let q0 = bit(0.0);
        for tau in [0.0, 1e-3, 0.37] {
            let (x, v) = motion(tau);
            let q = bit(tau);
            let law =
                |given: &Signal, d: &[f64; 4]| given.eval(tau)[0] + (0..4).map(|i| d[i] * (q[i] - q0[i])).sum::<f64>();
            let split_w = wf.eval(tau)[0] - rel.k[0] * (x - x0) - rel.c[0] * (v - v0);
            let split_t = tf.eval(tau)[0] - rel.k[1] * (x - x0) - rel.c[1] * (v - v0);
            let (lw, lt) = (law(&w, &s.W_b), law(&t, &s.T_b));
            assert!((split_w - lw).abs() < 1e-9 * lw.abs(), "W at {tau}: {split_w} {lw}");
            assert!((split_t - lt).abs() < 1e-9 * lt.abs(), "T at {tau}: {split_t} {lt}");
        }
        // Two harmonic frequencies do not fit a signal.
        let u_h = Signal {
            harmonic: Harmonic {
                omega: 9.0,
                a: 1e-3,
                b: 0.0,
            },
            ..u_t
        };
        assert!(s.free_loads(&w, &t, &phi_t, &u_h).is_none());
    }

    #[test]
    fn a_negative_stiffness_share_is_scaled_to_zero_and_a_positive_one_kept() {
        let alpha = 0.081;
        let r_i = 0.0551;
        // A bit turning backwards: dT_b/dU_b = -R_b mu k_rock.
        let s = Slopes {
            W_b: [0.0, 0.0, 5e7, 1e5],
            T_b: [0.0, 900.0, -0.155575 * 0.8 * 5e7, -0.155575 * 0.8 * 1e5],
        };
        let full = s.relative(alpha);
        assert!(full.on_spline(r_i).0 < 0.0);
        let rel = s.relative_share(alpha, &[r_i]);
        let (k, c) = rel.on_spline(r_i);
        assert!(k.abs() < 1e-9 * r_i * alpha * 5e7, "share {k}");
        // The weight's positive share and both damping shares are kept.
        assert_eq!((rel.k[0], rel.c), (full.k[0], full.c));
        assert_eq!(c, full.on_spline(r_i).1);
        // Forwards the share is positive: kept as it is, for every radius.
        let f = Slopes {
            T_b: [0.0, 900.0, 0.155575 * 0.8 * 5e7, 0.0],
            ..s
        };
        assert_eq!(f.relative_share(alpha, &[r_i, 0.12]), f.relative(alpha));
    }
}
