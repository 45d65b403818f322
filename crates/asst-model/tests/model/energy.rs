//! The work-energy balance of the activated oscillator, Eq (9) multiplied by dPhi_dot:
//!
//! ```text
//! d/dt [ M_eq dPhi_dot^2 / 2 + k dPhi^2 / 2 ] = (T_e - T_a) dPhi_dot - c dPhi_dot^2
//! ```
//!
//! so between two events the work of (T_e - T_a) on dPhi equals the change of the oscillator's
//! energy plus what the damper dissipates (nothing for D_b = 0), and a return, a plastic stop at
//! dPhi = 0, removes exactly the kinetic energy M_eq dPhi_dot^2 / 2.
//!
//! The work is integrated here by Gauss-Legendre quadrature (10 points on pieces of at most
//! 0.02 s) of the tool's own outputs T_e and dPhi_dot, sampled by advancing one tool through the
//! nodes; the energies at the ends come from the event records (at a turn dPhi_dot = 0, at an
//! activation dPhi = dPhi_dot = 0, at a return dPhi = 0 and dPhi_dot the speed before the stop),
//! with M_eq and k computed by hand.
//!
//! Tolerance: the integrand is analytic between events with frequencies below 20 rad/s, so on
//! 0.02 s pieces the 10-point rule (exact to degree 19) errs by less than (0.4/2)^20/20! relative,
//! nothing; what remains is rounding: the outputs carry ~1e-13 relative error (they match the
//! Taylor reference to 2e-14 rad on ~1 rad) and the sum of a few hundred terms adds ~1e-14. A
//! bound of 1e-10 of the energy scale leaves a margin of 100-1000 while a relative error of 1e-9
//! in M_eq, k, T_a or the trajectory would show.

use crate::common::{Hand, gauss_legendre, hand, integrate, paper_params, tool_at};
use asst_model::*;

const T_END: f64 = 5.0;

/// Energy of the oscillator after an event (turn or activation: from the record).
fn energy_after(h: &Hand, e: &Event) -> f64 {
    match e.kind {
        EventKind::Turn => 0.5 * h.k * e.dPhi * e.dPhi,
        EventKind::Activation | EventKind::Reactivation => 0.0,
        EventKind::Return => panic!("no motion after a return"),
        other => panic!("the paper's model has no {} event", other.name()),
    }
}

/// Energy just before an event.
fn energy_before(h: &Hand, e: &Event) -> f64 {
    0.5 * h.M_eq * e.dPhi_dot * e.dPhi_dot + 0.5 * h.k * e.dPhi * e.dPhi
}

struct Balance {
    intervals: usize,
    worst: f64,
}

fn balance(params: Params, loading: &impl Loading) -> Balance {
    let h = hand(&params);
    let events = tool_at(params, loading, T_END).events().to_vec();
    let gl = gauss_legendre(10);
    let mut tool = tool_at(params, loading, 0.0);
    let mut out = Balance {
        intervals: 0,
        worst: 0.0,
    };
    for w in events.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.to == ToolState::NonActivated || b.t <= a.t {
            continue;
        }
        let parts = ((b.t - a.t) / 0.02).ceil() as usize;
        let mut scale = 0.0;
        let mut f = |t: f64| {
            tool.advance_to(t).unwrap();
            let o = tool.outputs();
            assert_ne!(o.state, ToolState::NonActivated, "activated between {a:?} and {b:?}");
            let p = (o.T_e - h.T_a) * o.dPhi_dot;
            scale += p.abs();
            p
        };
        let work = integrate(&mut f, a.t, b.t, parts, &gl);
        // The damper's dissipation, integral of c dPhi_dot^2, on the same nodes by a second tool.
        let mut g = {
            let mut t2 = tool_at(params, loading, a.t);
            move |t: f64| {
                t2.advance_to(t).unwrap();
                let o = t2.outputs();
                h.c * o.dPhi_dot * o.dPhi_dot
            }
        };
        let loss = if h.c > 0.0 {
            integrate(&mut g, a.t, b.t, parts, &gl)
        } else {
            0.0
        };
        let de = energy_before(&h, b) - energy_after(&h, a);
        let e_scale = energy_before(&h, b)
            .max(energy_after(&h, a))
            .max(scale / (10 * parts) as f64 * (b.t - a.t));
        let err = (work - loss - de).abs() / e_scale;
        out.worst = out.worst.max(err);
        out.intervals += 1;
        assert!(
            err <= 1e-10,
            "{:?} at {} to {:?} at {}: work {work} - dissipation {loss} vs energy change {de} ({err:.2e} of {e_scale} J)",
            a.kind,
            a.t,
            b.kind,
            b.t
        );
    }
    out
}

#[test]
fn work_equals_energy_change_between_events() {
    for name in ["figure7", "figure8a", "figure8c", "figure9"] {
        let sc = scenario(name).unwrap();
        assert_eq!(sc.params.D_b, 0.0);
        let b = balance(sc.params, &sc.loading);
        assert!(b.intervals >= 10, "{name}: {} intervals", b.intervals);
        eprintln!(
            "{name}: {} intervals, worst |W - dE| = {:.2e} of the energy scale",
            b.intervals, b.worst
        );
    }
}

/// With D_b > 0 the work equals the energy change plus the damper's dissipation.
#[test]
fn work_equals_energy_change_plus_dissipation_when_damped() {
    let sc = scenario("figure7").unwrap();
    let mut p = sc.params;
    p.D_b = 2e4;
    let b = balance(p, &sc.loading);
    assert!(b.intervals >= 10);
    eprintln!("figure7, D_b = 2e4: {} intervals, worst {:.2e}", b.intervals, b.worst);
}

/// At a return the plastic stop removes exactly M_eq dPhi_dot^2 / 2: the event records the speed
/// just before (the limit of dPhi_dot from the left, checked on fresh tools), and afterwards the
/// oscillator energy is 0 (dPhi = dPhi_dot = 0), or grows from 0 after a re-activation.
#[test]
fn plastic_stop_removes_the_kinetic_energy() {
    for name in ["figure7", "figure8a", "figure8c", "figure9"] {
        let sc = scenario(name).unwrap();
        let h = hand(&paper_params(name));
        let events = tool_at(sc.params, &sc.loading, T_END).events().to_vec();
        let returns: Vec<&Event> = events.iter().filter(|e| e.kind == EventKind::Return).collect();
        assert!(!returns.is_empty());
        for r in returns {
            let ke = 0.5 * h.M_eq * r.dPhi_dot * r.dPhi_dot;
            assert!(ke > 0.0);
            // Small enough that the O(delta^2) term of the one-sided Taylor expansion stays below
            // 1e-9 of the speed (the jerk is below 1e3 rad/s^3 here).
            for delta in [1e-8, 1e-10] {
                let before = tool_at(sc.params, &sc.loading, r.t - delta).outputs();
                assert!(
                    before.dPhi > 0.0 && before.dPhi_dot < 0.0,
                    "{name}: expanding before the return at {}",
                    r.t
                );
                // dPhi_dot(t - delta) = dPhi_dot(t) - dPhi_ddot delta + O(delta^2).
                let extrapolated = before.dPhi_dot + before.dPhi_ddot * delta;
                assert!(
                    (extrapolated - r.dPhi_dot).abs() <= 1e-9 * r.dPhi_dot.abs(),
                    "{name}: return at {}: recorded speed {} vs limit {extrapolated}",
                    r.t,
                    r.dPhi_dot
                );
                let e_before = 0.5 * h.M_eq * before.dPhi_dot.powi(2) + 0.5 * h.k * before.dPhi.powi(2);
                // The kinetic energy removed is the limit of the energy from the left:
                // E(t - delta) = ke - M_eq dPhi_dot dPhi_ddot delta + O(delta^2) (dPhi -> 0 as well).
                let slope =
                    h.M_eq * (before.dPhi_dot * before.dPhi_ddot).abs() + h.k * before.dPhi * before.dPhi_dot.abs();
                assert!(
                    (e_before - ke).abs() <= 2.0 * slope * delta + 1e-12 * ke,
                    "{name}: E(t - {delta}) = {e_before} vs {ke}"
                );
                let after = tool_at(sc.params, &sc.loading, r.t + delta).outputs();
                let e_after = 0.5 * h.M_eq * after.dPhi_dot.powi(2) + 0.5 * h.k * after.dPhi.powi(2);
                // From rest under F = T_e - T_a: dPhi_dot ~ F delta / M_eq, so e_after ~ F^2 delta^2 / (2 M_eq).
                let f = (after.T_e - h.T_a).abs();
                assert!(
                    e_after <= 2.0 * f * f * delta * delta / h.M_eq + 1e-20,
                    "{name}: energy {e_after} J just after the return at {} (kinetic before {ke} J)",
                    r.t
                );
            }
        }
    }
}
