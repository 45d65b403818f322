//! What the tool shows at one instant: [`Outputs`] (Eqs 1, 6, 7, 11-14), the loads it passes up
//! split into their part without the top's accelerations and the interface inertia
//! ([`crate::interface_inertia`]); [`Rates`], the time derivatives of the outputs whose rates
//! `Outputs` does not carry.

use crate::dynamics::{self, interface_inertia};
use crate::energy::Energy;
use crate::inputs::Signal;
use crate::state::ToolState;
use crate::tool::{Tool, signal_at};

/// Everything about the tool's motion that the outputs need at one instant.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    pub t: f64,
    pub Phi_t: f64,
    pub U_t: f64,
    /// The top's velocities Phi_t' [rad/s] and U_t' [m/s].
    pub omega_t: f64,
    pub v_t: f64,
    pub W_b: f64,
    pub T_b: f64,
    /// Rotation of the lower part Phi_b = Phi_t - dPhi \[rad\].
    pub Phi_b: f64,
    /// Axial displacement of the lower part U_b = U_t - dU \[m\], positive downwards.
    pub U_b: f64,
    /// Angular velocity of the lower part [rad/s].
    pub omega_b: f64,
    /// Axial velocity of the lower part [m/s], positive downwards.
    pub v_b: f64,
    pub dPhi: f64,
    pub dU: f64,
    pub dPhi_dot: f64,
    pub dU_dot: f64,
    /// Relative acceleration dPhi'' of Eq (14) [rad/s^2].
    pub dPhi_ddot: f64,
    /// External torque of Eq (11) [N m].
    pub T_e: f64,
    /// Internal torque of Eq (12) [N m].
    pub T_i: f64,
    /// Activation torque of Eq (13) [N m].
    pub T_a: f64,
    /// Torque the top section passes to the lower part through the spline, I_b Phi_b'' + T_b
    /// (Eq 7) [N m], positive in the sense of rotation. The lower part acts on the top with its
    /// opposite.
    pub T_top: f64,
    /// Axial force the top section passes to the lower part, M_b U_b'' - M_b g + W_b (Eq 6) \[N\],
    /// positive downwards. The lower part acts on the top with its opposite.
    pub F_top: f64,
    /// The part of T_top that does not depend on the top's accelerations:
    /// T_top = T_top0 + J_tt Phi_t'' + J_tu U_t'' in the state holding [N m].
    pub T_top0: f64,
    /// The part of F_top that does not depend on the top's accelerations:
    /// F_top = F_top0 + J_ut Phi_t'' + J_uu U_t'' \[N\].
    pub F_top0: f64,
    /// The interface inertia: how T_top and F_top depend on the top's angular and axial
    /// accelerations, [J_tt, J_tu, J_ut, J_uu] [kg m^2, kg m, kg m, kg] ([`interface_inertia`]).
    pub J: [f64; 4],
    /// The interface damping and stiffness: how T_top and F_top follow the top's speeds and
    /// positions through the rock's slopes over a step from now while the lower part moves with
    /// the top (at rest, or held), T_top = T_top0 + J_tt Phi_t'' + J_tu U_t'' + C_tt (Phi_t' -
    /// Phi_t'(now)) + C_tu (U_t' - U_t'(now)) + K_tt (Phi_t - Phi_t(now)) + K_tu (U_t - U_t(now)),
    /// F_top likewise: [C_tt, C_tu, C_ut, C_uu] = [dT_b/domega_b, dT_b/dv_b, dW_b/domega_b,
    /// dW_b/dv_b] and K with the angle and position slopes; zero while sliding, where the
    /// relative motion carries them.
    pub C: [f64; 4],
    pub K: [f64; 4],
    /// The rates of the rock's loads W_b and T_b now [N/s, N m/s].
    pub W_b_rate: f64,
    pub T_b_rate: f64,
    /// dT_top/dt and dF_top/dt just after the current time, under the inputs in force [N m/s, N/s].
    pub T_top_rate: f64,
    pub F_top_rate: f64,
    pub state: ToolState,
    /// The energy tallies since the start (zero unless `energy` = 1).
    pub energy: Energy,
    /// The change of E_kin + E_spring since the start (zero unless `energy` = 1) \[J\].
    pub dE_stored: f64,
}

/// A column of a time history: its name and its value in a row of outputs.
pub type Column = (&'static str, fn(&Outputs) -> f64);

impl Outputs {
    /// The columns of a time history, named as in the paper: the time, the inputs, the motion of
    /// the lower part and the relative motion, the torques of Eqs (11)-(13) (the command line's
    /// CSV, whose last column is the state code).
    pub const COLUMNS: [Column; 14] = [
        ("time", |o| o.t),
        ("Phi_t", |o| o.Phi_t),
        ("U_t", |o| o.U_t),
        ("W_b", |o| o.W_b),
        ("T_b", |o| o.T_b),
        ("Phi_b", |o| o.Phi_b),
        ("U_b", |o| o.U_b),
        ("omega_b", |o| o.omega_b),
        ("v_b", |o| o.v_b),
        ("dPhi", |o| o.dPhi),
        ("dU", |o| o.dU),
        ("T_e", |o| o.T_e),
        ("T_i", |o| o.T_i),
        ("T_a", |o| o.T_a),
    ];
}

impl Outputs {
    /// The energy columns of a time history with `energy` = 1 (docs/physics.md, "Energy"): the
    /// work done on the tool and where it went since the start \[J\].
    pub const ENERGY_COLUMNS: [Column; 7] = [
        ("W_top", |o| o.energy.W_top),
        ("W_bit", |o| o.energy.W_bit),
        ("W_g", |o| o.energy.W_g),
        ("dE_stored", |o| o.dE_stored),
        ("D_friction", |o| o.energy.D_friction),
        ("D_damper", |o| o.energy.D_damper),
        ("D_impact", |o| o.energy.D_impact),
    ];

    /// W_top + W_bit + W_g - dE_stored - D_friction - D_damper - D_impact: zero to rounding.
    pub fn energy_residual(&self) -> f64 {
        let e = &self.energy;
        e.W_top + e.W_bit + e.W_g - self.dE_stored - e.D_friction - e.D_damper - e.D_impact
    }
}

/// The time derivatives just after the current time, under the inputs in force, of the outputs
/// whose rates [`Outputs`] does not carry (the others follow from its fields and the inputs).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    /// dT_top0/dt [N m/s].
    pub T_top0: f64,
    /// dF_top0/dt [N/s].
    pub F_top0: f64,
    /// The rates of the energy tallies in the order of [`Outputs::ENERGY_COLUMNS`] \[W\]: the
    /// powers P_top, P_bit, P_g, d/dt (E_kin + E_spring), P_friction, P_damper (module
    /// [`crate::energy`]) and 0 for the impacts, which change their tally only at an instant.
    /// All zero unless `energy` = 1.
    pub energy: [f64; 7],
}

impl Tool {
    /// The rates of [`Rates`] now. T_top0 = T_b - I_b R / M_eq and F_top0 = W_b - M_b g - M_b
    /// alpha R / M_eq while sliding (R / M_eq the relative acceleration of Eq 14 without the top's
    /// accelerations), so their rates hold d/dt (R / M_eq) = (r_i W_b' + T_b' - c dPhi'' - k dPhi')
    /// / M_eq, with the relative acceleration dPhi'' that moves dPhi'; held, T_b' and W_b'.
    #[allow(non_snake_case)]
    pub fn rates(&self) -> Rates {
        let o = self.outputs();
        let tau = self.t - self.t_in;
        let (d, p) = (&self.d, &self.p);
        let [_, w_free_rate, _] = signal_at(&self.inputs.W_b, tau);
        let [_, t_free_rate, _] = signal_at(&self.inputs.T_b, tau);
        let (w_b_rate, t_b_rate) = (o.W_b_rate, o.T_b_rate);
        let (T_top0, F_top0) = if self.active && !self.held {
            // R with the loads' free parts and the constants c_eq, k_eq of Eq (9) with the
            // rock's share ([`crate::rock`]), the same R.
            let rest_rate = dynamics::dPhi_ddot(d, d.r_i * w_free_rate + t_free_rate, o.dPhi_dot, o.dPhi_ddot);
            (t_b_rate - p.I_b * rest_rate, w_b_rate - p.M_b * d.alpha * rest_rate)
        } else {
            (t_b_rate, w_b_rate)
        };
        let energy = if self.accounting() {
            let [p_top, p_bit, p_g, p_friction, p_damper] = self.powers(tau, [o.dPhi, o.dPhi_dot, o.dPhi_ddot, 0.0]);
            // d/dt (I_b omega_b^2 / 2 + M_b v_b^2 / 2 + P dU + K_b dU^2 / 2), with omega_b' =
            // Phi_t'' - dPhi'' and v_b' = U_t'' - alpha dPhi'' (Eq 1).
            let [_, _, acc_t] = signal_at(&self.inputs.Phi_t, tau);
            let [_, _, a_t] = signal_at(&self.inputs.U_t, tau);
            let stored = p.I_b * o.omega_b * (acc_t - o.dPhi_ddot)
                + p.M_b * o.v_b * (a_t - d.alpha * o.dPhi_ddot)
                + (p.P + p.K_b * o.dU) * o.dU_dot;
            [p_top, p_bit, p_g, stored, p_friction, p_damper, 0.0]
        } else {
            [0.0; 7]
        };
        Rates { T_top0, F_top0, energy }
    }

    /// The lower part's angular and axial velocity at the current time, [omega_b, v_b]: the
    /// values of [`Tool::outputs`], without building the rest.
    pub fn bit_velocity(&self) -> [f64; 2] {
        let [omega_t, v_t] = self.top_velocity();
        [omega_t - self.v, v_t - self.d.alpha * self.v]
    }

    /// Whether the lower part slides relative to the top now (activated and not held): what
    /// decides the interface inertia, damping and stiffness.
    pub fn slides(&self) -> bool {
        self.active && !self.held
    }

    /// The top's velocities [Phi_t', U_t'] at the current time, under the inputs in force.
    pub fn top_velocity(&self) -> [f64; 2] {
        let tau = self.t - self.t_in;
        [
            signal_at(&self.inputs.Phi_t, tau)[1],
            signal_at(&self.inputs.U_t, tau)[1],
        ]
    }

    /// All outputs at the current time.
    #[allow(non_snake_case)]
    pub fn outputs(&self) -> Outputs {
        let tau = self.t - self.t_in;
        let signal = |s: &Signal| signal_at(s, tau);
        let [phi_t, omega_t, alpha_t] = signal(&self.inputs.Phi_t);
        let [u_t, v_t, a_t] = signal(&self.inputs.U_t);
        // The loads' free parts (the loads themselves without the rock's slopes).
        let [w_free, w_free_rate, _] = signal(&self.inputs.W_b);
        let [t_free, t_free_rate, _] = signal(&self.inputs.T_b);
        let [f, f_rate, _] = self.forcing.eval_with(tau, &self.trig);
        let d = &self.d;
        let p = &self.p;
        let (x, v) = (self.x, self.v);
        // Held (at rest, stuck or riding the end stop) the lower part moves with the top.
        let sliding = self.active && !self.held;
        let (acc, jerk, w, t, f_b) = if self.rock_on {
            // The loads: the free parts less the share linear in the relative motion since the
            // anchor; T_e of Eq (11) with them and Eq (14) with the tool's own c and k, so that
            // at the anchor every value is that of the loads as given, bit for bit.
            let at_rest = [x, v, 0.0, 0.0];
            let w0 = self.less_relative([w_free, w_free_rate, 0.0], 0, &at_rest)[0];
            let t0 = self.less_relative([t_free, t_free_rate, 0.0], 1, &at_rest)[0];
            let f_b = d.r_i * p.M_b * a_t + p.I_b * alpha_t + d.r_i * w0 + t0 - d.T_a;
            let (acc, jerk) = if sliding {
                let (k, c) = self.rel.on_spline(d.r_i);
                let acc = dynamics::dPhi_ddot_own(d, f_b, x, v);
                (acc, dynamics::dPhi_ddot_own(d, f_rate - k * v - c * acc, v, acc))
            } else {
                (0.0, 0.0)
            };
            let motion = [x, v, acc, jerk];
            let w = self.less_relative([w_free, w_free_rate, 0.0], 0, &motion);
            let t = self.less_relative([t_free, t_free_rate, 0.0], 1, &motion);
            (acc, jerk, w, t, f_b)
        } else {
            let (acc, jerk) = if sliding {
                // Eq (14) and its derivative.
                let acc = dynamics::dPhi_ddot(d, f, x, v);
                (acc, dynamics::dPhi_ddot(d, f_rate, v, acc))
            } else {
                (0.0, 0.0)
            };
            let (w, t) = ([w_free, w_free_rate, 0.0], [t_free, t_free_rate, 0.0]);
            (acc, jerk, w, t, f)
        };
        let ([w_b, w_b_rate, _], [t_b, t_b_rate, _]) = (w, t);
        let J = if sliding {
            self.j_slide
        } else {
            interface_inertia(p, d, false)
        };
        // The loads passed up without the top's accelerations: Eqs (7) and (6) with Eq (14), the
        // forcing taken without its acceleration terms r_i M_b U_t'' + I_b Phi_t'' (Eq 11).
        let (T_top0, F_top0) = if sliding {
            // R of Eq (14) with the loads (their free parts without the rock's slopes).
            let rest = dynamics::dPhi_ddot_own(d, d.r_i * w_b + t_b - d.T_a, x, v);
            (t_b - p.I_b * rest, w_b - p.M_b * p.g - p.M_b * d.alpha * rest)
        } else {
            (t_b, w_b - p.M_b * p.g)
        };
        let (C, K) = self.interface_slopes();
        Outputs {
            t: self.t,
            Phi_t: phi_t,
            U_t: u_t,
            omega_t,
            v_t,
            W_b: w_b,
            T_b: t_b,
            Phi_b: phi_t - x,
            U_b: u_t - d.alpha * x,
            omega_b: omega_t - v,
            v_b: v_t - d.alpha * v,
            dPhi: x,
            dU: d.alpha * x,
            dPhi_dot: v,
            dU_dot: d.alpha * v,
            dPhi_ddot: acc,
            T_e: f_b + d.T_a,
            T_i: dynamics::T_i(d, x, v),
            T_a: d.T_a,
            T_top: self.p.I_b * (alpha_t - acc) + t_b,
            F_top: self.p.M_b * (a_t - d.alpha * acc) - self.p.M_b * self.p.g + w_b,
            T_top0,
            F_top0,
            J,
            C,
            K,
            W_b_rate: w_b_rate,
            T_b_rate: t_b_rate,
            // The inputs are at most quadratic plus harmonic terms; the top's third derivatives
            // enter through the harmonic part only.
            T_top_rate: p.I_b * (self.inputs.Phi_t.harmonic.eval(tau)[3] - jerk) + t_b_rate,
            F_top_rate: p.M_b * (self.inputs.U_t.harmonic.eval(tau)[3] - d.alpha * jerk) + w_b_rate,
            state: self.state_with(acc),
            energy: self.energy,
            dE_stored: if self.accounting() {
                self.stored_energy_with(omega_t, v_t, x, v) - self.energy.E_start
            } else {
                0.0
            },
        }
    }
}
