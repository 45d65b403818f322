//! Constant forcing above T_a: the activated tool is the linear oscillator of Eq (9),
//! M_eq x'' + c x' + k x = F with F = T_e - T_a constant, whose motion from rest is known in
//! closed form.
//!
//! * D_b = 0: x(t) = (F/k)(1 - cos omega_n t): turns (maxima 2F/k) at (2n+1) pi/omega_n, and x
//!   comes back to 0 with zero velocity at 2 n pi/omega_n: a tangency with the return surface.
//! * D_b > 0: x(t) = F/k - (F/k) e^{-sigma t} (cos omega_d t + (sigma/omega_d) sin omega_d t),
//!   x'(t) = (F/k)(omega_n^2/omega_d) e^{-sigma t} sin omega_d t: turns at n pi/omega_d, where
//!   |x - F/k| = (F/k) e^{-sigma n pi/omega_d}, so successive turn deflections around F/k shrink
//!   by exp(-sigma T_d/2) per half period, sigma = c/(2 M_eq).
//! * A drop of the forcing after activation gives a genuine return at a closed-form instant.

use crate::common::{Hand, bisect, constant_inputs, hand, table2_by_hand};
use asst_model::*;
use std::f64::consts::PI;

const OMEGA_T: f64 = PI;
/// Constant bit loads of the paper's mean level: W_b = 8e4 N, T_b = 8e3 N m (above T_a).
const W_B: f64 = 8e4;
const T_B: f64 = 8e3;

fn forcing(h: &Hand, w_b: f64, t_b: f64) -> f64 {
    h.r_i * w_b + t_b - h.T_a // Eq (11) with U_t'' = Phi_t'' = 0, minus Eq (13)
}

fn tool(p: Params) -> Tool {
    Tool::new(p, 0.0, constant_inputs(0.0, OMEGA_T, W_B, T_B)).expect("valid")
}

#[test]
fn below_activation_torque_the_tool_stays_rigid() {
    let p = table2_by_hand();
    let h = hand(&p);
    // T_e just below T_a: W_b = 8e4, T_b chosen so that F = -1e-6 N m.
    let t_b = h.T_a - h.r_i * W_B - 1e-6;
    let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, OMEGA_T, W_B, t_b)).unwrap();
    for i in 1..=50 {
        let t = i as f64 * 0.1;
        tool.advance_to(t).unwrap();
        let o = tool.outputs();
        assert_eq!(o.state, ToolState::NonActivated);
        assert_eq!(o.dPhi, 0.0);
        assert_eq!(o.dPhi_dot, 0.0);
        // Eq (15): the bottom moves with the top.
        assert!((o.Phi_b - OMEGA_T * t).abs() <= 1e-15 * OMEGA_T * t, "t = {t}");
        assert_eq!(o.U_b, 0.0);
        assert!((o.omega_b - OMEGA_T).abs() < 1e-15);
    }
    assert!(tool.events().is_empty(), "{:?}", tool.events());
}

#[test]
fn undamped_activation_from_rest_is_the_cosine() {
    let p = table2_by_hand();
    let h = hand(&p);
    let f = forcing(&h, W_B, T_B);
    assert!(f > 0.0);
    let (w, amp) = (h.omega_n, f / h.k);
    let mut tool = tool(p);
    // Level-triggered activation at t = 0.
    assert_eq!(tool.events().len(), 1);
    assert_eq!(tool.events()[0].kind, EventKind::Activation);
    assert_eq!(tool.events()[0].t, 0.0);
    assert_eq!(tool.state(), ToolState::Compression);
    // Sample the first 0.9 of a period densely (no tangency before 2 pi / omega_n).
    let n = 400;
    let t_stop = 0.9 * 2.0 * PI / w;
    let mut worst = 0.0f64;
    for i in 1..=n {
        let t = t_stop * i as f64 / n as f64;
        tool.advance_to(t).unwrap();
        let o = tool.outputs();
        let x = amp * (1.0 - (w * t).cos());
        let v = amp * w * (w * t).sin();
        worst = worst.max((o.dPhi - x).abs() / (2.0 * amp));
        assert!(
            (o.dPhi - x).abs() <= 1e-12 * 2.0 * amp,
            "t = {t}: dPhi {} vs {x}",
            o.dPhi
        );
        assert!(
            (o.dPhi_dot - v).abs() <= 1e-12 * amp * w,
            "t = {t}: dPhi_dot {} vs {v}",
            o.dPhi_dot
        );
        assert!(
            (o.dU - h.alpha * x).abs() <= 1e-12 * 2.0 * amp * h.alpha,
            "Eq (1) at t = {t}"
        );
        let want_state = if t < PI / w {
            ToolState::Compression
        } else {
            ToolState::Expansion
        };
        assert_eq!(o.state, want_state, "t = {t}");
        // Eq (12) and (14).
        assert!((o.T_i - (h.T_a + h.k * o.dPhi)).abs() <= 1e-12 * h.T_a);
        assert!((o.dPhi_ddot - f * (w * t).cos() / h.M_eq).abs() <= 1e-11 * f / h.M_eq);
    }
    eprintln!("undamped cosine: worst |dPhi - closed form| / (2F/k) = {worst:.2e}");
    let ev = tool.events();
    assert_eq!(ev.len(), 2, "{ev:?}");
    let turn = ev[1];
    assert_eq!(turn.kind, EventKind::Turn);
    assert_eq!((turn.from, turn.to), (ToolState::Compression, ToolState::Expansion));
    assert!(
        (turn.t - PI / w).abs() <= 1e-12,
        "turn at {} vs pi/omega_n = {}",
        turn.t,
        PI / w
    );
    assert!(
        (turn.dPhi - 2.0 * amp).abs() <= 1e-13 * 2.0 * amp,
        "amplitude {} vs 2F/k = {}",
        turn.dPhi,
        2.0 * amp
    );
}

/// Events near the full periods 2 j pi/omega_n (j >= 1) and the maxima of an undamped run from
/// rest under constant forcing, sampled at `n` points over `periods` periods.
fn undamped_run(periods: usize, n: usize, tol_x: f64) -> (Hand, f64, Vec<Event>) {
    let p = table2_by_hand();
    let h = hand(&p);
    let f = forcing(&h, W_B, T_B);
    let (w, amp) = (h.omega_n, f / h.k);
    let period = 2.0 * PI / w;
    let mut tool = tool(p);
    for i in 1..=n {
        let t = period * periods as f64 * i as f64 / n as f64 + 0.3e-3; // off the tangency instants
        tool.advance_to(t).unwrap();
        let o = tool.outputs();
        let x = amp * (1.0 - (w * t).cos());
        assert!(
            (o.dPhi - x).abs() <= tol_x * 2.0 * amp,
            "t = {t}: dPhi {} vs {x}",
            o.dPhi
        );
        assert!(o.dPhi >= 0.0);
    }
    (h, amp, tool.events().to_vec())
}

/// Checks the event pattern of the undamped run: maxima (turns C -> E) at (2j+1) pi/omega_n and,
/// near every full period, one group of events: Return + Reactivation, or one Turn E -> C at
/// dPhi ~ 0; all within `tol_t` of the formula.
fn check_undamped_events(h: &Hand, amp: f64, ev: &[Event], periods: usize, tol_t: f64) {
    let w = h.omega_n;
    let period = 2.0 * PI / w;
    let maxima: Vec<_> = ev
        .iter()
        .filter(|e| e.kind == EventKind::Turn && e.from == ToolState::Compression)
        .collect();
    assert_eq!(maxima.len(), periods, "{ev:#?}");
    for (j, e) in maxima.iter().enumerate() {
        let want = (2 * j + 1) as f64 * PI / w;
        assert!(
            (e.t - want).abs() <= tol_t,
            "maximum {j} at {} vs {want}: off by {:.3e} s",
            e.t,
            e.t - want
        );
        assert!((e.dPhi - 2.0 * amp).abs() <= 1e-9 * amp);
    }
    let mut grouped = maxima.len() + 1; // the maxima and the activation at 0
    for j in 1..=periods {
        let t0 = j as f64 * period;
        let near: Vec<_> = ev.iter().filter(|e| (e.t - t0).abs() < 1e-6).collect();
        grouped += near.len();
        let kinds: Vec<_> = near.iter().map(|e| e.kind).collect();
        assert!(
            kinds == [EventKind::Return, EventKind::Reactivation] || kinds == [EventKind::Turn],
            "at 2 pi {j} / omega_n = {t0}: {near:?}"
        );
        for e in near {
            assert!(
                (e.t - t0).abs() <= tol_t,
                "bottom {j} at {} vs 2 pi j/omega_n = {t0}: off by {:.3e} s",
                e.t,
                e.t - t0
            );
            assert!(
                e.dPhi.abs() <= 1e-12 * amp && e.dPhi_dot.abs() <= 1e-6 * amp * w,
                "{e:?}"
            );
        }
    }
    assert_eq!(
        grouped,
        ev.len(),
        "no event away from the maxima and the bottoms: {ev:#?}"
    );
}

/// At t = 2 j pi/omega_n the undamped tool comes back to dPhi = 0 with dPhi_dot = 0 while
/// T_e > T_a: the trajectory is tangent to the return surface. Whatever the solver records
/// there (a return with an immediate re-activation, or a turn at dPhi ~ 0), the motion must
/// continue as the same cosine, with one compression and one expansion per period and no
/// spurious events.
///
/// Tolerance: a return located as a root of dPhi near a double root is conditioned like
/// sqrt(rounding): dPhi ~ (F/M_eq) dt^2/2 with F/M_eq ~ 8 rad/s^2, so a rounding error of 1e-15
/// rad in dPhi moves the root by ~1.6e-8 s; the phase error carries over to the next periods.
/// Hence 1e-7 s on the events and 1e-6 of the amplitude on dPhi. The stricter
/// `undamped_tangency_located_exactly` below asks for what a solver can do (locate the bottom on
/// dPhi_dot, a simple root).
#[test]
fn undamped_tangency_at_full_period_keeps_the_cosine() {
    let periods = 5;
    let (h, amp, ev) = undamped_run(periods, 200 * periods, 1e-6);
    check_undamped_events(&h, amp, &ev, periods, 1e-7);
}

/// The bottoms of the undamped cosine at 2 j pi/omega_n are simple roots of dPhi_dot, so they
/// can be located to 1e-12 s like every other event, and the trajectory then stays on the
/// cosine to 1e-12 of its amplitude.
#[test]
fn undamped_tangency_located_exactly() {
    let periods = 5;
    let (h, amp, ev) = undamped_run(periods, 200 * periods, 1e-11);
    check_undamped_events(&h, amp, &ev, periods, 1e-12);
}

/// Activation, then at t1 the forcing drops to F2 < F1: x(s) = F2/k + (x1 - F2/k) cos w s +
/// (v1/w) sin w s around the new equilibrium reaches 0 while expanding (x1 large enough), at a
/// closed-form instant, with a closed-form speed. With F2 < 0 the tool rests afterwards; with
/// F2 > 0 it re-activates at once (DESIGN s.2).
#[test]
fn forcing_drop_gives_return_at_closed_form_time() {
    let p = table2_by_hand();
    let h = hand(&p);
    let w = h.omega_n;
    let f1 = forcing(&h, W_B, T_B);
    let t1 = 0.8 * PI / w; // still compressing
    let (x1, v1) = (f1 / h.k * (1.0 - (w * t1).cos()), f1 / h.k * w * (w * t1).sin());
    for f2 in [-0.5 * f1, 0.1 * f1] {
        let t_b2 = f2 + h.T_a - h.r_i * W_B; // T_b that gives forcing F2
        let mut tool = tool(p);
        tool.advance_to(t1).unwrap();
        tool.set_inputs(constant_inputs(t1, OMEGA_T, W_B, t_b2), false).unwrap();
        let q = f2 / h.k;
        let x = |s: f64| q + (x1 - q) * (w * s).cos() + v1 / w * (w * s).sin();
        let v = |s: f64| -(x1 - q) * w * (w * s).sin() + v1 * (w * s).cos();
        // The turn: v = 0, first root in (0, pi/w); then the return: x = 0 in (turn, turn + pi/w).
        let s_turn = bisect(v, 0.0, PI / w);
        let s_ret = bisect(x, s_turn, s_turn + 0.999 * PI / w);
        assert!(x(0.5 * (s_turn + s_ret)) > 0.0);
        let t_end = t1 + s_ret + 0.5;
        tool.advance_to(t_end).unwrap();
        let ev = tool.events();
        eprintln!("F2 = {f2}: {ev:#?}");
        let want_kinds: &[EventKind] = if f2 < 0.0 {
            &[EventKind::Activation, EventKind::Turn, EventKind::Return]
        } else {
            &[
                EventKind::Activation,
                EventKind::Turn,
                EventKind::Return,
                EventKind::Reactivation,
            ]
        };
        assert_eq!(crate::common::kinds(&ev[..want_kinds.len().min(ev.len())]), want_kinds);
        let (turn, ret) = (ev[1], ev[2]);
        assert!(
            (turn.t - (t1 + s_turn)).abs() <= 1e-12,
            "turn {} vs {}",
            turn.t,
            t1 + s_turn
        );
        assert!((turn.dPhi - x(s_turn)).abs() <= 1e-12 * x1);
        assert!(
            (ret.t - (t1 + s_ret)).abs() <= 1e-12,
            "return {} vs {}",
            ret.t,
            t1 + s_ret
        );
        assert_eq!((ret.from, ret.to), (ToolState::Expansion, ToolState::NonActivated));
        let v_ret = v(s_ret);
        assert!(v_ret < 0.0);
        assert!(
            (ret.dPhi_dot - v_ret).abs() <= 1e-11 * v_ret.abs(),
            "return speed {} vs {v_ret}",
            ret.dPhi_dot
        );
        assert_eq!(ret.dPhi, 0.0);
        let o = tool.outputs();
        if f2 < 0.0 {
            assert_eq!(ev.len(), 3, "rests after the return: {ev:?}");
            assert_eq!(o.state, ToolState::NonActivated);
            assert_eq!((o.dPhi, o.dPhi_dot), (0.0, 0.0));
        } else {
            let re = ev[3];
            assert_eq!(re.t, ret.t, "re-activation at the instant of the return");
            assert_eq!((re.from, re.to), (ToolState::NonActivated, ToolState::Compression));
            // From rest again at t_r: x = (F2/k)(1 - cos w (t - t_r)).
            let s = t_end - ret.t;
            let want = q * (1.0 - (w * s).cos());
            assert!(
                (o.dPhi - want).abs() <= 1e-11 * x1,
                "after re-activation {} vs {want}",
                o.dPhi
            );
        }
    }
}

#[test]
fn damped_turns_and_decay_rate() {
    let mut p = table2_by_hand();
    p.D_b = 2.0e4; // zeta ~ 0.065
    let h = hand(&p);
    let f = forcing(&h, W_B, T_B);
    let q = f / h.k;
    let sigma = h.c / (2.0 * h.M_eq);
    let wd = (h.omega_n * h.omega_n - sigma * sigma).sqrt();
    assert!(
        sigma > 0.1 && sigma < 0.2 * h.omega_n,
        "an under-damped case: sigma = {sigma}"
    );
    let mut tool = tool(p);
    let t_end = 12.0 * PI / wd;
    let n = 600;
    for i in 1..=n {
        let t = t_end * i as f64 / n as f64 - 1e-3;
        tool.advance_to(t).unwrap();
        let o = tool.outputs();
        let e = (-sigma * t).exp();
        let (s, c) = (wd * t).sin_cos();
        let x = q - q * e * (c + sigma / wd * s);
        let v = q * h.omega_n * h.omega_n / wd * e * s;
        assert!((o.dPhi - x).abs() <= 1e-12 * 2.0 * q, "t = {t}: {} vs {x}", o.dPhi);
        assert!(
            (o.dPhi_dot - v).abs() <= 1e-12 * q * h.omega_n,
            "t = {t}: {} vs {v}",
            o.dPhi_dot
        );
        // Eq (12) with damping.
        assert!((o.T_i - (h.T_a + h.c * o.dPhi_dot + h.k * o.dPhi)).abs() <= 1e-12 * h.T_a);
    }
    let ev = tool.events();
    assert_eq!(ev[0].kind, EventKind::Activation);
    let turns = &ev[1..];
    assert_eq!(turns.len(), 11, "{ev:#?}");
    let ratio = (-sigma * PI / wd).exp();
    for (j, e) in turns.iter().enumerate() {
        let n = (j + 1) as f64;
        assert_eq!(e.kind, EventKind::Turn);
        let (from, to) = if j % 2 == 0 {
            (ToolState::Compression, ToolState::Expansion)
        } else {
            (ToolState::Expansion, ToolState::Compression)
        };
        assert_eq!((e.from, e.to), (from, to), "turn {j}");
        assert!(
            (e.t - n * PI / wd).abs() <= 1e-12,
            "turn {j} at {} vs n pi/omega_d = {}",
            e.t,
            n * PI / wd
        );
        let dev = q * (-sigma * n * PI / wd).exp();
        let want = if j % 2 == 0 { q + dev } else { q - dev };
        assert!(
            (e.dPhi - want).abs() <= 1e-12 * q,
            "turn {j}: dPhi {} vs {want}",
            e.dPhi
        );
        if j > 0 {
            // Successive deflections around F/k shrink by exp(-sigma T_d / 2).
            let r = (e.dPhi - q).abs() / (turns[j - 1].dPhi - q).abs();
            assert!((r - ratio).abs() <= 1e-10 * ratio, "decay ratio {r} vs {ratio}");
        }
    }
    assert!(
        ev.iter().all(|e| e.kind != EventKind::Return),
        "a damped step response never returns"
    );
}

/// The FMI input model: every input a quadratic in time. Eq (11) then gives a quadratic forcing
/// F(t) = r_i M_b U_t'' + I_b Phi_t'' + r_i W_b(t) + T_b(t) - T_a = f0 + f1 t + f2 t^2/2, and the
/// undamped motion from rest is x = q0 + q1 t + q2 t^2/2 - q0 cos w t - (q1/w) sin w t with
/// k q2 = f2, k q1 = f1, k q0 + M_eq q2 = f0. The top accelerations enter T_e (Eq 11).
#[test]
fn quadratic_inputs_follow_the_closed_form() {
    let p = table2_by_hand();
    let h = hand(&p);
    let (phi_dd, u_dd) = (2.0, 0.5); // top angular [rad/s^2] and axial [m/s^2] accelerations
    let (w0, w1, w2) = (8e4, 3e3, -4e3); // W_b and its first two derivatives at 0
    let (tb0, tb1, tb2) = (8e3, 500.0, -900.0);
    let inputs = Inputs {
        Phi_t: Signal::quadratic(0.0, PI, phi_dd),
        U_t: Signal::quadratic(0.0, 0.0, u_dd),
        W_b: Signal::quadratic(w0, w1, w2),
        T_b: Signal::quadratic(tb0, tb1, tb2),
    };
    let f0 = h.r_i * h.M_b * u_dd + h.I_b * phi_dd + h.r_i * w0 + tb0 - h.T_a;
    let f1 = h.r_i * w1 + tb1;
    let f2 = h.r_i * w2 + tb2;
    assert!(f0 > 0.0);
    let w = h.omega_n;
    let q2 = f2 / h.k;
    let q1 = f1 / h.k;
    let q0 = (f0 - h.M_eq * q2) / h.k;
    let x = |t: f64| q0 + q1 * t + 0.5 * q2 * t * t - q0 * (w * t).cos() - q1 / w * (w * t).sin();
    let v = |t: f64| q1 + q2 * t + q0 * w * (w * t).sin() - q1 * (w * t).cos();
    let mut tool = Tool::new(p, 0.0, inputs).unwrap();
    let t_turn = bisect(v, 0.1, 0.9 * 2.0 * PI / w);
    let t_stop = t_turn + 0.1;
    for i in 1..=300 {
        let t = t_stop * i as f64 / 300.0;
        tool.advance_to(t).unwrap();
        let o = tool.outputs();
        let scale = x(t_turn);
        assert!(
            (o.dPhi - x(t)).abs() <= 1e-12 * scale,
            "t = {t}: {} vs {}",
            o.dPhi,
            x(t)
        );
        assert!(
            (o.dPhi_dot - v(t)).abs() <= 1e-12 * scale * w,
            "t = {t}: {} vs {}",
            o.dPhi_dot,
            v(t)
        );
        let te = f0 + f1 * t + 0.5 * f2 * t * t + h.T_a;
        assert!((o.T_e - te).abs() <= 1e-12 * h.T_a, "Eq (11) at {t}: {} vs {te}", o.T_e);
        // Rigid and relative kinematics: Phi_b = Phi_t - dPhi, U_b = U_t - alpha dPhi (Eq 1).
        let phi_t = PI * t + 0.5 * phi_dd * t * t;
        assert!((o.Phi_b - (phi_t - x(t))).abs() <= 1e-12 * phi_t.max(1.0));
        assert!((o.U_b - (0.5 * u_dd * t * t - h.alpha * x(t))).abs() <= 1e-12);
        // Eqs (6), (7): what the top passes down, with x'' = (F - k x)/M_eq (Eq 14).
        let xdd = (te - h.T_a - h.k * x(t)) / h.M_eq;
        let t_top = h.I_b * (phi_dd - xdd) + tb0 + tb1 * t + 0.5 * tb2 * t * t;
        let f_top = h.M_b * (u_dd - h.alpha * xdd) - h.M_b * p.g + w0 + w1 * t + 0.5 * w2 * t * t;
        assert!(
            (o.T_top - t_top).abs() <= 1e-11 * h.T_a,
            "T_top at {t}: {} vs {t_top}",
            o.T_top
        );
        assert!(
            (o.F_top - f_top).abs() <= 1e-11 * 2e5,
            "F_top at {t}: {} vs {f_top}",
            o.F_top
        );
    }
    let ev = tool.events();
    assert_eq!(
        crate::common::kinds(ev),
        [EventKind::Activation, EventKind::Turn],
        "{ev:?}"
    );
    assert!((ev[1].t - t_turn).abs() <= 1e-12, "turn at {} vs {t_turn}", ev[1].t);
}
