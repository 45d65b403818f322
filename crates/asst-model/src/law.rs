//! The spline's two sliding laws and what chooses between them (docs/physics.md, "The screw
//! model").
//!
//! The paper takes one effective radius r_i = r_s tan(theta - phi_mu) for every motion (Eq 8). A
//! power screw has two: the torque the spline passes is T = r L for an axial load L on it, with
//! r_c = r_s tan(theta + phi_mu) while the torque drives the spline against its load and
//! r_e = r_s tan(theta - phi_mu) while the load drives it back. Each sliding phase is Eq (9) with
//! its own r (M_eq, damping, stiffness and T_a with r in place of r_i); with the paper's model both
//! laws are Eq (9) itself. The tool keeps the law in force in its fields `d`, `free`, `forcing`,
//! `part`, `trig_free` and the other one here, and swaps them when the law changes.
//!
//! Which law holds follows the sign of the load on the spline: with x'' eliminated by T = r L,
//! L = N / (I_b + r M_b alpha) with N = I_b L0 + M_b alpha T0, the same sign for both laws, where
//! T0 = I_b Phi_t'' + T_b and L0 = P + K_b alpha dPhi + D_b alpha dPhi' + M_b g - W_b - M_b U_t''
//! are the torque and the load the spline would carry with dPhi'' = 0. Compression (dPhi' > 0)
//! with N > 0, or expansion with N < 0, is driven by the torque: r_c. The other two are driven by
//! the load: r_e. A root of N while sliding is a `Flank` event: the load passes to the other flank
//! of the spline and the law changes, with dPhi and dPhi' continuous.

use crate::dynamics::{Forcing, interface_inertia};
use crate::inputs::{Signal, SinCosMemo};
use crate::oscillator::{Free, Particular};
use crate::params::Derived;
use crate::roots::sign_after;
use crate::tool::Tool;

/// The constants and the closed form of one sliding law: Eq (9) with its radius.
#[derive(Clone, Debug)]
pub(crate) struct Law {
    pub(crate) d: Derived,
    pub(crate) free: Free,
    pub(crate) forcing: Forcing,
    pub(crate) part: Particular,
    pub(crate) trig_free: SinCosMemo,
}

impl Law {
    pub(crate) fn new(d: Derived) -> Self {
        Self {
            free: Free::new(&d),
            d,
            forcing: Forcing::default(),
            part: Particular::default(),
            trig_free: SinCosMemo::default(),
        }
    }
}

/// A signal's value and its first four derivatives at tau (the polynomial part is quadratic),
/// sines and cosines from `memo` (the harmonic's second evaluation is a hit).
fn derivatives(s: &Signal, tau: f64, memo: &SinCosMemo) -> [f64; 5] {
    let [v, d1, d2] = s.eval_with(tau, memo);
    let h = s.harmonic.eval_with(tau, memo);
    let w2 = s.harmonic.omega * s.harmonic.omega;
    [v, d1, d2, h[3], -w2 * h[2]]
}

/// Whether the first of two drives [G, G', G''] is the lower just after the instant: by value,
/// then by rate (the laws' drives are equal where the load on the spline is zero).
pub(crate) fn own_is_lower(own: &[f64; 3], alt: &[f64; 3]) -> bool {
    sign_after(&[own[0] - alt[0], own[1] - alt[1], own[2] - alt[2]]) <= 0.0
}

impl Tool {
    /// Puts the compression law (r_c, `true`) or the expansion law (r_e) in force.
    pub(crate) fn use_law(&mut self, compression: bool) {
        if self.law_c == compression {
            return;
        }
        // The paper's model holds no second law: its two are one.
        if let Some(alt) = self.alt.as_deref_mut() {
            std::mem::swap(&mut self.d, &mut alt.d);
            std::mem::swap(&mut self.free, &mut alt.free);
            std::mem::swap(&mut self.forcing, &mut alt.forcing);
            std::mem::swap(&mut self.part, &mut alt.part);
            std::mem::swap(&mut self.trig_free, &mut alt.trig_free);
            self.j_slide = interface_inertia(&self.p, &self.d, true);
        }
        self.law_c = compression;
    }

    /// With the screw model, puts in force the law of the lower drive (`lower`) or of the higher
    /// one, `own_lower` saying whether the law in force has the lower: a slide out of a held
    /// state compresses under the law whose drive crossed zero upwards (the lower) and expands
    /// under the one that crossed it downwards (the higher).
    pub(crate) fn use_law_of_drive(&mut self, lower: bool, own_lower: bool) {
        if self.d.screw {
            self.use_law(if lower == own_lower { self.law_c } else { !self.law_c });
        }
    }

    /// The law of a slide in direction `sgn` (+1 compression, -1 expansion) under a load of sign
    /// `n_sign` on the spline: r_c where the torque drives the spline, r_e where the load does.
    pub(crate) fn law_for(sgn: f64, n_sign: f64) -> bool {
        sgn * n_sign >= 0.0
    }

    /// The drive of each law with the tool held at dPhi = x, dPhi' = 0:
    /// G_r = T0 - r L0 = F_r - k_r x (Eq 9's right-hand side less the spring), with its first two
    /// rates, for (the law in force, the other one).
    pub(crate) fn drives_held(&self, tau: f64, x: f64) -> ([f64; 3], [f64; 3]) {
        let held = |f: [f64; 3], k: f64| [f[0] - k * x, f[1], f[2]];
        let own = held(self.forcing.eval_with(tau, &self.trig), self.d.k_eq);
        match self.alt.as_deref() {
            Some(alt) => (own, held(alt.forcing.eval_with(tau, &self.trig), alt.d.k_eq)),
            None => (own, own),
        }
    }

    /// N = I_b L0 + M_b alpha T0 (the sign of the load on the spline) and its first two rates at
    /// tau, for the motion x = [dPhi, dPhi', dPhi'', dPhi'''].
    pub(crate) fn flank_indicator(&self, tau: f64, x: [f64; 4]) -> [f64; 4] {
        let p = &self.p;
        let a = self.d.alpha;
        let u = &self.inputs;
        let m = &self.trig;
        let (phi_t, u_t) = (derivatives(&u.Phi_t, tau, m), derivatives(&u.U_t, tau, m));
        let (w_b, t_b) = self.loads_at(tau, x);
        let l0 = [
            p.P + p.K_b * a * x[0] + p.D_b * a * x[1] + p.M_b * p.g - w_b[0] - p.M_b * u_t[2],
            p.K_b * a * x[1] + p.D_b * a * x[2] - w_b[1] - p.M_b * u_t[3],
            p.K_b * a * x[2] + p.D_b * a * x[3] - w_b[2] - p.M_b * u_t[4],
        ];
        let t0 = [
            p.I_b * phi_t[2] + t_b[0],
            p.I_b * phi_t[3] + t_b[1],
            p.I_b * phi_t[4] + t_b[2],
        ];
        let n = |i: usize| p.I_b * l0[i] + p.M_b * a * t0[i];
        [n(0), n(1), n(2), 0.0]
    }

    /// The sign of N just after tau for the motion x.
    pub(crate) fn flank_sign(&self, tau: f64, x: [f64; 4]) -> f64 {
        match sign_after(&self.flank_indicator(tau, x)[..3]) {
            0.0 => 1.0,
            s => s,
        }
    }
}
