//! The two stops of the tool's travel and what happens at them: the return stop at dPhi = 0 (the
//! tool fully expanded, Eq 15) and, with a finite `stroke`, the end stop at dU = stroke.
//!
//! An impact changes dPhi' from v to -e v, e the stop's coefficient of restitution (`e_return`,
//! `e_stroke`). With e = 0 the impact is plastic: at the return stop the tool is at rest again
//! (the paper's return), at the end stop it rides the stop while the load holds it there. With
//! e > 0 it bounces. Near a stop, over a bounce of speed v, the drives of the two laws are constant
//! to first order, so the bounces are those of a ball under two constant accelerations: a_away
//! decelerating the flight away from the stop and a_back bringing it back. A flight of speed v
//! lasts v / |a_away| + v / sqrt(a_away a_back) and returns at speed v sqrt(a_back / a_away), so
//! the bounce speeds and durations fall by q = e sqrt(a_back / a_away) each time and, for q < 1,
//! the whole sequence ends at rest after the finite time T = (first flight) / (1 - q): Zeno
//! behaviour. The solver follows the bounces one by one while they are long; once the rest of the
//! sequence T is so short that the drives cannot change over it (omega_max T <= [`ZENO_REACH`], so
//! the accumulation point errs by about omega_max T of T) and it ends inside the interval, the
//! tool is put at rest on the stop at t + T: the accumulation point, computed, whatever the step.
//!
//! The top is the paper's: its motion is imposed (an infinite inertia), and an impact changes the
//! lower part's speeds alone. A drill string's top has the inertia I_t and mass M_t of its lowest
//! element: with them (> 0) the stop's impulse, which acts on dPhi alone, keeps the momenta
//! I_t omega_t + I_b omega_b and M_t v_t + M_b v_b, so both bodies jump: the top by
//! I_b d(dPhi') / (I_t + I_b) and M_b alpha d(dPhi') / (M_t + M_b), the lower part by the rest.
//! The top's motion then continues from its new speeds: the inputs over the rest of the step get
//! the jump, and the top reaches the next communication point with the speed the impact left it,
//! which a master that keeps the momentum the tool passes up (T_top_mean) gives its element too.
//! In a loop the string's lowest element meets the lower part's impact at once, as it does in a
//! real string, instead of one step later through the master (docs/coupling.md).

use crate::energy::Piece;
use crate::law::own_is_lower;
use crate::roots::sign_after;
use crate::state::{EventKind, ToolState};
use crate::tool::Tool;

/// The largest omega_max T of a bounce sequence's remainder summed in closed form (see the
/// module's documentation): its accumulation point then errs by less than 1e-8 of T, some 1e-16 s
/// with Table 2.
pub const ZENO_REACH: f64 = 1e-8;

impl Tool {
    /// An impact at tau that changes dPhi' from `v` to `v_after`: its energy, and against a top
    /// of finite inertia (I_t, M_t) the jump of the top's speeds (module documentation).
    pub(crate) fn impact(&mut self, tau: f64, v: f64, v_after: f64) {
        let dv = v_after - v;
        let jump = self.top_jump(dv);
        self.tally_impact(tau, v, v_after, jump);
        // The lower part's speeds jump by the top's less the relative ones (Eq 1).
        self.stops.momentum[0] += self.p.I_b * (jump[0] - dv);
        self.stops.momentum[1] += self.p.M_b * (jump[1] - self.d.alpha * dv);
        self.stops.top_jump[0] += jump[0];
        self.stops.top_jump[1] += jump[1];
        if jump != [0.0; 2] {
            self.jump_top(tau, jump);
        }
    }

    /// The reduced inertia and mass of the relative motion against the top: I_t I_b / (I_t +
    /// I_b) and M_t M_b / (M_t + M_b), or I_b and M_b against a top of infinite inertia (0).
    pub(crate) fn reduced_inertia(&self) -> [f64; 2] {
        let reduced = |top: f64, own: f64| if top == 0.0 { own } else { top * own / (top + own) };
        [reduced(self.p.I_t, self.p.I_b), reduced(self.p.M_t, self.p.M_b)]
    }

    /// The jumps of the top's angular and axial speed when dPhi' jumps by `dv` at a stop: the
    /// stop's impulse acts on dPhi alone, so I_t omega_t + I_b omega_b and M_t v_t + M_b v_b are
    /// kept, with omega_b = omega_t - dPhi' and v_b = v_t - alpha dPhi' (Eq 1):
    /// d_omega_t = I_b dv / (I_t + I_b), d_v_t = M_b alpha dv / (M_t + M_b); none against a top
    /// of infinite inertia (I_t, M_t = 0).
    pub(crate) fn top_jump(&self, dv: f64) -> [f64; 2] {
        let p = &self.p;
        let jump = |top: f64, own: f64, lead: f64| if top == 0.0 { 0.0 } else { own * lead * dv / (top + own) };
        [jump(p.I_t, p.I_b, 1.0), jump(p.M_t, p.M_b, self.d.alpha)]
    }

    /// dPhi reached 0 while expanding at speed `v` < 0, at tau.
    /// Returns the time after it (later than tau at the end of a bounce sequence).
    pub(crate) fn return_stop(&mut self, tau: f64, tau_end: f64, v: f64) -> f64 {
        self.x = 0.0;
        self.gap = self.d.x_max;
        if self.p.e_return == 0.0 || v >= 0.0 {
            self.impact(tau, v, 0.0);
            self.return_to_rest(self.t, v);
            return tau;
        }
        self.bounce(tau, tau_end, v, 1.0)
    }

    /// dPhi reached the end stop x_max while compressing at speed `v` > 0, at tau.
    /// Returns the time after it (later than tau at the end of a bounce sequence).
    pub(crate) fn stroke_stop(&mut self, tau: f64, tau_end: f64, v: f64) -> f64 {
        self.x = self.d.x_max;
        self.gap = 0.0;
        if self.p.e_stroke == 0.0 || v <= 0.0 {
            self.impact(tau, v, 0.0);
            self.v = 0.0;
            self.held = true;
            let (from, to) = (ToolState::Compression, ToolState::TransientEquilibrium);
            self.push(self.t, EventKind::StrokeEnd, from, to, v);
            return tau;
        }
        self.bounce(tau, tau_end, v, -1.0)
    }

    /// The elastic part of an impact at speed `v`: dPhi' becomes -e v, away from the stop in
    /// direction `away` (+1 off the return stop, -1 off the end stop).
    fn bounce(&mut self, tau: f64, tau_end: f64, v: f64, away: f64) -> f64 {
        let (e, kind, from, to) = if away > 0.0 {
            (
                self.p.e_return,
                EventKind::Bounce,
                ToolState::Expansion,
                ToolState::Compression,
            )
        } else {
            (
                self.p.e_stroke,
                EventKind::StrokeEnd,
                ToolState::Compression,
                ToolState::Expansion,
            )
        };
        let v_after = -e * v;
        self.impact(tau, v, v_after);
        self.v = v_after;
        self.push(self.t, kind, from, to, v);
        self.after_bounce(tau, tau_end, away, e)
    }

    /// After a bounce away from a stop in direction `away` (+1 from the return stop, -1 from the
    /// end stop) with restitution `e`, at speed self.v: the law of the flight, and the sequence's
    /// accumulation point when the rest of it is short enough (module documentation).
    fn after_bounce(&mut self, tau: f64, tau_end: f64, away: f64, e: f64) -> f64 {
        let x = self.x;
        let probe = [x, self.v, 0.0, 0.0];
        let n_sign = self.flank_sign(tau, probe);
        let (own, alt) = self.drives_held(tau, x);
        let away_c = Tool::law_for(away, n_sign);
        let back_c = Tool::law_for(-away, n_sign);
        let accel = |c: bool| {
            let (g, m) = if c == self.law_c {
                (own[0], self.d.M_eq)
            } else {
                (alt[0], self.alt.as_ref().map_or(self.d.M_eq, |a| a.d.M_eq))
            };
            g / m
        };
        let (a_away, a_back) = (accel(away_c), accel(back_c));
        if self.d.screw {
            self.use_law(away_c);
        }
        // Both accelerations must point into the stop for the flights to come back.
        if !(a_away * away < 0.0 && a_back * away < 0.0) {
            return tau;
        }
        let (a_away, a_back) = (a_away.abs(), a_back.abs());
        let q = e * (a_back / a_away).sqrt();
        let speed = self.v.abs();
        let first = speed / a_away + speed / (a_away * a_back).sqrt();
        let rest = first / (1.0 - q);
        if !(q < 1.0 && rest * self.omega_max <= ZENO_REACH && tau + rest <= tau_end) {
            return tau;
        }
        // The accumulation point: the tool at rest on the stop. What the bounces had left of the
        // kinetic energy the stop takes; the work of the loads over the remainder is held still.
        self.tally(tau, tau + rest, Piece::Held(x));
        self.impact(tau + rest, self.v, 0.0);
        self.t = self.t_in + tau + rest;
        self.v = 0.0;
        if away > 0.0 {
            self.x = 0.0;
            self.return_to_rest(self.t, 0.0);
        } else {
            self.held = true;
            self.push(
                self.t,
                EventKind::StrokeEnd,
                ToolState::Expansion,
                ToolState::TransientEquilibrium,
                0.0,
            );
        }
        tau + rest
    }

    /// The plastic stop at dPhi = 0: the tool is at rest again (Eq 15), and activates again at once
    /// if the torque is above the threshold.
    pub(crate) fn return_to_rest(&mut self, t: f64, dphi_dot: f64) {
        self.x = 0.0;
        self.gap = self.d.x_max;
        self.push(
            t,
            EventKind::Return,
            ToolState::Expansion,
            ToolState::NonActivated,
            dphi_dot,
        );
        self.x = 0.0;
        self.v = 0.0;
        self.active = false;
        self.held = false;
        if self.d.screw {
            self.use_law(true);
        }
        self.trigger_at_rest(true);
    }

    /// Level-triggered activation at the current instant: min G > 0 just after it (T_e > T_a with
    /// the paper's model; above r_c (P + M_b g - W_b - M_b U_t'') with the screw model).
    pub(crate) fn trigger_at_rest(&mut self, after_return: bool) {
        let tau = self.t - self.t_in;
        let (own, alt) = self.drives_held(tau, 0.0);
        if sign_after(&own) > 0.0 && sign_after(&alt) > 0.0 {
            self.use_law_of_drive(true, own_is_lower(&own, &alt));
            self.active = true;
            self.x = 0.0;
            self.gap = self.d.x_max;
            self.v = 0.0;
            let kind = if after_return {
                EventKind::Reactivation
            } else {
                EventKind::Activation
            };
            self.push(self.t, kind, ToolState::NonActivated, ToolState::Compression, 0.0);
        }
    }
}
