//! A jump of the top velocities stated as an impulse (DESIGN s.2): Eq (9) integrated over the
//! jump gives M_eq d(dPhi_dot) = I_b dOmega_t + r_i M_b dV_t. From rest a positive jump
//! activates the tool; a negative one does nothing (the parts cannot separate backwards).

use crate::common::{bisect, hand, table2_by_hand};
use asst_model::*;
use std::f64::consts::PI;

/// Constant bit loads below the activation torque of Table 2 (F = T_e - T_a < 0).
const W_B: f64 = 8e4;
const T_B: f64 = 6e3;

/// Inputs anchored at t0 with the top at Phi_t0, turning at omega_t and moving down at v_t.
fn top(_t0: f64, phi_t0: f64, omega_t: f64, u_t0: f64, v_t: f64) -> Inputs {
    Inputs {
        Phi_t: Signal::quadratic(phi_t0, omega_t, 0.0),
        U_t: Signal::quadratic(u_t0, v_t, 0.0),
        W_b: Signal::constant(W_B),
        T_b: Signal::constant(T_B),
    }
}

#[test]
fn positive_rotation_jump_activates_from_rest() {
    let p = table2_by_hand();
    let h = hand(&p);
    let f = h.r_i * W_B + T_B - h.T_a;
    assert!(f < 0.0, "below activation: the tool rests without the impulse");
    let t1 = 0.25;
    let d_omega = 0.8;
    let mut tool = Tool::new(p, 0.0, top(0.0, 0.0, PI, 0.0, 0.0)).unwrap();
    tool.advance_to(t1).unwrap();
    assert_eq!(tool.state(), ToolState::NonActivated);
    assert!(tool.events().is_empty());
    tool.set_inputs(top(t1, PI * t1, PI + d_omega, 0.0, 0.0), true).unwrap();
    let o = tool.outputs();
    let v0 = h.I_b * d_omega / h.M_eq;
    assert!(
        (o.dPhi_dot - v0).abs() <= 1e-14 * v0,
        "dPhi_dot {} vs I_b dOmega / M_eq = {v0}",
        o.dPhi_dot
    );
    assert_eq!(o.dPhi, 0.0);
    assert_eq!(o.state, ToolState::Compression);
    assert!(
        (o.omega_b - (PI + d_omega - v0)).abs() < 1e-14,
        "the bottom keeps part of its speed"
    );
    let ev = tool.events();
    assert_eq!(ev.len(), 1, "{ev:?}");
    assert_eq!((ev[0].kind, ev[0].t), (EventKind::Activation, t1));
    // Afterwards: x(s) = (F/k)(1 - cos w s) + (v0/w) sin w s until it comes back to 0 (F < 0).
    let w = h.omega_n;
    let x = |s: f64| f / h.k * (1.0 - (w * s).cos()) + v0 / w * (w * s).sin();
    let xd = |s: f64| f / h.k * w * (w * s).sin() + v0 * (w * s).cos();
    let s_turn = bisect(xd, 1e-9, PI / w);
    let s_ret = bisect(x, s_turn, 2.0 * PI / w - 1e-9);
    tool.advance_to(t1 + s_ret + 0.1).unwrap();
    let ev = tool.events();
    assert_eq!(
        crate::common::kinds(ev),
        [EventKind::Activation, EventKind::Turn, EventKind::Return],
        "{ev:?}"
    );
    assert!(
        (ev[1].t - (t1 + s_turn)).abs() <= 1e-12,
        "turn {} vs {}",
        ev[1].t,
        t1 + s_turn
    );
    assert!((ev[1].dPhi - x(s_turn)).abs() <= 1e-12 * x(s_turn));
    assert!(
        (ev[2].t - (t1 + s_ret)).abs() <= 1e-12,
        "return {} vs {}",
        ev[2].t,
        t1 + s_ret
    );
    assert!((ev[2].dPhi_dot - xd(s_ret)).abs() <= 1e-12 * v0);
    assert_eq!(tool.state(), ToolState::NonActivated);
}

#[test]
fn positive_axial_jump_activates_from_rest() {
    let p = table2_by_hand();
    let h = hand(&p);
    let t1 = 0.4;
    let d_v = 0.02; // the top moves down faster: compression (U positive downwards)
    let mut tool = Tool::new(p, 0.0, top(0.0, 0.0, PI, 0.0, 0.0)).unwrap();
    tool.advance_to(t1).unwrap();
    tool.set_inputs(top(t1, PI * t1, PI, 0.0, d_v), true).unwrap();
    let v0 = h.r_i * h.M_b * d_v / h.M_eq;
    let o = tool.outputs();
    assert!(
        (o.dPhi_dot - v0).abs() <= 1e-14 * v0,
        "{} vs r_i M_b dV_t / M_eq = {v0}",
        o.dPhi_dot
    );
    assert!((o.dU_dot - h.alpha * v0).abs() <= 1e-14 * v0);
    assert!((o.v_b - (d_v - h.alpha * v0)).abs() <= 1e-15);
    assert_eq!(o.state, ToolState::Compression);
    assert_eq!(tool.events().len(), 1);
    // Both together add up.
    let mut tool = Tool::new(p, 0.0, top(0.0, 0.0, PI, 0.0, 0.0)).unwrap();
    tool.advance_to(t1).unwrap();
    tool.set_inputs(top(t1, PI * t1, PI + 0.3, 0.0, d_v), true).unwrap();
    let both = (h.I_b * 0.3 + h.r_i * h.M_b * d_v) / h.M_eq;
    assert!((tool.outputs().dPhi_dot - both).abs() <= 1e-14 * both);
}

#[test]
fn negative_jump_at_rest_does_nothing() {
    let p = table2_by_hand();
    for (d_omega, d_v) in [(-0.8, 0.0), (0.0, -0.02), (-0.1, -0.1)] {
        let mut tool = Tool::new(p, 0.0, top(0.0, 0.0, PI, 0.0, 0.0)).unwrap();
        tool.advance_to(0.3).unwrap();
        tool.set_inputs(top(0.3, 0.3 * PI, PI + d_omega, 0.0, d_v), true)
            .unwrap();
        let o = tool.outputs();
        assert_eq!(o.state, ToolState::NonActivated, "jump ({d_omega}, {d_v})");
        assert_eq!((o.dPhi, o.dPhi_dot), (0.0, 0.0));
        assert!(
            (o.omega_b - (PI + d_omega)).abs() < 1e-15,
            "rigid body: the bottom follows the top"
        );
        assert!((o.v_b - d_v).abs() < 1e-15);
        tool.advance_to(1.0).unwrap();
        assert!(tool.events().is_empty(), "{:?}", tool.events());
        assert_eq!(tool.state(), ToolState::NonActivated);
    }
}

/// Without `impulse` the same velocity change is a corrected estimate, not an event.
#[test]
fn jump_without_impulse_flag_is_no_event() {
    let p = table2_by_hand();
    let mut tool = Tool::new(p, 0.0, top(0.0, 0.0, PI, 0.0, 0.0)).unwrap();
    tool.advance_to(0.3).unwrap();
    tool.set_inputs(top(0.3, 0.3 * PI, PI + 0.8, 0.0, 0.02), false).unwrap();
    assert_eq!(tool.outputs().dPhi_dot, 0.0);
    assert_eq!(tool.state(), ToolState::NonActivated);
    tool.advance_to(1.0).unwrap();
    assert!(tool.events().is_empty());
}

/// While activated, an impulse adds the same jump to dPhi_dot and leaves dPhi unchanged.
#[test]
fn impulse_while_activated_adds_the_jump() {
    let p = table2_by_hand();
    let h = hand(&p);
    let t_b = 8e3; // above T_a: activates at t = 0
    let inputs = |t0: f64, omega: f64| Inputs {
        Phi_t: Signal::quadratic(PI * t0, omega, 0.0),
        U_t: Signal::ZERO,
        W_b: Signal::constant(W_B),
        T_b: Signal::constant(t_b),
    };
    let mut tool = Tool::new(p, 0.0, inputs(0.0, PI)).unwrap();
    tool.advance_to(0.2).unwrap();
    let before = tool.outputs();
    assert_eq!(before.state, ToolState::Compression);
    for d_omega in [0.5, -4.0] {
        let mut t = tool.clone();
        let o0 = t.outputs();
        t.set_inputs(inputs(0.2, PI + d_omega), true).unwrap();
        let o = t.outputs();
        let dv = h.I_b * d_omega / h.M_eq;
        assert!((o.dPhi_dot - (o0.dPhi_dot + dv)).abs() <= 1e-13, "jump {d_omega}");
        assert_eq!(o.dPhi, o0.dPhi);
        let want = if o.dPhi_dot > 0.0 {
            ToolState::Compression
        } else {
            ToolState::Expansion
        };
        assert_eq!(o.state, want);
        if d_omega < 0.0 {
            // The jump reverses the relative motion: a turn at the instant of the jump.
            let ev = t.events();
            assert_eq!(ev.last().unwrap().kind, EventKind::Turn, "{ev:?}");
            assert_eq!(ev.last().unwrap().t, 0.2);
        }
    }
}

/// Rounding in a master's stated derivatives is not an impact: finite-difference slopes of a
/// sampled Phi_t = pi t jitter by about an ulp over h (3.6e-12 rad/s at h = 1 ms). Such a jump at
/// rest must not activate the tool, while a jump a thousand times above the threshold does.
#[test]
fn rounding_level_jumps_are_not_impulses() {
    let p = table2_by_hand();
    let t1 = 0.25;
    let threshold = IMPULSE_THRESHOLD * (1.0 + PI);
    for (jump, activates) in [(3.6e-12, false), (0.5 * threshold, false), (1e3 * threshold, true)] {
        let mut tool = Tool::new(p, 0.0, top(0.0, 0.0, PI, 0.0, 0.0)).unwrap();
        tool.advance_to(t1).unwrap();
        // The relative-velocity jump I_b dOmega / M_eq must exceed the threshold, so scale the
        // stated top jump up by M_eq / I_b.
        let h = hand(&p);
        let d_omega = jump * h.M_eq / h.I_b;
        tool.set_inputs(top(t1, PI * t1, PI + d_omega, 0.0, 0.0), true).unwrap();
        let activated = tool.events().iter().any(|e| e.kind == EventKind::Activation);
        assert_eq!(activated, activates, "relative-velocity jump {jump:e} rad/s");
    }
}
