//! The statements of Section 4 of the paper about Figures 7, 8 and 9.

use crate::common::{PAPER_SCENARIOS, Run, hand, paper_params, run_stepped};
use asst_model::*;
use std::f64::consts::PI;

const DT: f64 = 1e-3;

fn run(name: &str) -> Run {
    let sc = scenario(name).expect("scenario");
    run_stepped(sc.params, &sc.loading, sc.t_end, DT)
}

/// The named scenarios are those of Section 4: Table 2 with one parameter changed, the loading
/// of Section 4.1, over 0..5 s.
#[test]
fn scenarios_are_the_papers() {
    assert_eq!(SCENARIOS.len(), 5);
    for name in PAPER_SCENARIOS {
        let sc = scenario(name).unwrap_or_else(|| panic!("{name} exists"));
        assert_eq!(sc.name, name);
        assert_eq!(sc.params, paper_params(name), "{name}");
        assert_eq!(sc.t_end, 5.0);
        let l = sc.loading;
        assert_eq!((l.Omega_t, l.V_t), (PI, 0.0), "Phi_t = pi t, U_t = 0");
        assert_eq!((l.W_0, l.W_1, l.T_0, l.T_1), (8e4, 1e4, 8e3, 1e3));
        assert_eq!(l.omega, 2.0 * PI);
        // The inputs the loading gives anchored anywhere are the paper's functions there.
        for t0 in [0.0, 0.3, 1.7, 4.99] {
            let u = l.inputs_at(t0);
            for tau in [0.0, 0.01, 0.25] {
                let t = t0 + tau;
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
                assert!(close(u.Phi_t.eval(tau)[0], PI * t));
                assert!(close(u.Phi_t.eval(tau)[1], PI));
                assert_eq!(u.U_t.eval(tau)[0], 0.0);
                assert!(
                    close(u.W_b.eval(tau)[0], crate::common::PaperLoading::w_b(t)),
                    "W_b at {t}"
                );
                assert!(
                    close(u.T_b.eval(tau)[0], crate::common::PaperLoading::t_b(t)),
                    "T_b at {t}"
                );
            }
        }
    }
    assert!(scenario("figure10").is_none());
}

/// Invariants of every run: Eq (1), Eq (15) at rest with T_e <= T_a, Eq (12), dPhi >= 0, events
/// in time order with consistent from/to, a turn only with dPhi > 0 (transient equilibrium).
#[test]
fn invariants_of_every_scenario() {
    for name in PAPER_SCENARIOS {
        let r = run(name);
        let h = hand(&paper_params(name));
        for o in &r.samples {
            assert!(o.dPhi >= 0.0, "{name} t = {}: dPhi = {}", o.t, o.dPhi);
            assert!((o.dU - h.alpha * o.dPhi).abs() <= 1e-15 * (1.0 + o.dU.abs()), "Eq (1)");
            assert!(
                (o.T_i - (h.T_a + h.k * o.dPhi)).abs() <= 1e-12 * h.T_a,
                "Eq (12) at {}",
                o.t
            );
            assert!((o.T_a - h.T_a).abs() <= 1e-12 * h.T_a);
            let te = crate::common::PaperLoading::t_e(&h, o.t);
            assert!(
                (o.T_e - te).abs() <= 1e-11 * h.T_a,
                "{name}: T_e {} vs Eq (11) {te}",
                o.T_e
            );
            if o.state == ToolState::NonActivated {
                assert_eq!((o.dPhi, o.dPhi_dot), (0.0, 0.0), "{name} t = {}", o.t);
                assert!((o.Phi_b - o.Phi_t).abs() <= 1e-14 * (1.0 + o.Phi_t), "Eq (15)");
                assert_eq!(o.U_b, o.U_t);
                assert!(
                    o.T_e <= o.T_a,
                    "{name} t = {}: at rest with T_e {} > T_a {}",
                    o.t,
                    o.T_e,
                    o.T_a
                );
            } else {
                // Eq (8): activated, the spline couples the torque and the axial force the top
                // passes down: I_b Phi_b'' + T_b = -r_i (M_b U_b'' - P - K_b dU - D_b dU_dot - M_b g + W_b).
                let p = paper_params(name);
                let eq8 = o.T_top + h.r_i * (o.F_top - p.P - p.K_b * o.dU - p.D_b * o.dU_dot);
                assert!(eq8.abs() <= 1e-10 * h.T_a, "{name} t = {}: Eq (8) residual {eq8}", o.t);
                let want = match o.dPhi_dot {
                    v if v > 0.0 => ToolState::Compression,
                    v if v < 0.0 => ToolState::Expansion,
                    _ => o.state,
                };
                assert_eq!(o.state, want, "{name} t = {}: Table 1", o.t);
            }
        }
        let mut state = ToolState::NonActivated;
        let mut last_t = 0.0;
        for e in &r.events {
            assert!(e.t >= last_t, "{name}: events in time order");
            last_t = e.t;
            assert_eq!(e.from, state, "{name}: {e:?} follows {state:?}");
            let ok = match e.kind {
                EventKind::Activation | EventKind::Reactivation => {
                    e.from == ToolState::NonActivated && e.to == ToolState::Compression && e.dPhi == 0.0
                }
                EventKind::Turn => {
                    e.dPhi > 0.0
                        && e.dPhi_dot == 0.0
                        && matches!(
                            (e.from, e.to),
                            (ToolState::Compression, ToolState::Expansion)
                                | (ToolState::Expansion, ToolState::Compression)
                        )
                }
                EventKind::Return => {
                    e.from == ToolState::Expansion
                        && e.to == ToolState::NonActivated
                        && e.dPhi == 0.0
                        && e.dPhi_dot < 0.0
                }
                _ => false,
            };
            assert!(ok, "{name}: inconsistent event {e:?}");
            state = e.to;
        }
        let counts = {
            let mut c = EventCounts::default();
            for e in &r.events {
                c.record(e.kind);
            }
            c
        };
        let sc = scenario(name).unwrap();
        let mut tool = Tool::new(sc.params, 0.0, sc.loading.inputs_at(0.0)).unwrap();
        tool.advance_to(5.0).unwrap();
        assert_eq!(tool.counts(), counts, "{name}: counters match the event list");
    }
}

/// The rests: (return time, next activation time) pairs with a positive-time rest between them.
fn rests(events: &[Event]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for w in events.windows(2) {
        if w[0].kind == EventKind::Return && w[1].kind == EventKind::Activation {
            out.push((w[0].t, w[1].t));
        }
    }
    out
}

/// Figure 7 (Section 4.1): a periodic response that passes through all four states in each
/// period: activation (a) into compression (C), the turn (t) through transient equilibrium into
/// expansion (E), past point (f) where T_e < T_a while still expanding, the return to full
/// expansion, and a rest (R) of positive length until the next activation.
#[test]
fn figure7_is_periodic_through_all_four_states() {
    let r = run("figure7");
    let ev = &r.events;
    // After the first cycle (the tool starts at rest with T_e > T_a and activates at t = 0), each
    // period holds Activation, Turn, Return.
    let first = ev
        .iter()
        .position(|e| e.kind == EventKind::Activation && e.t > 0.0)
        .expect("a rest ends");
    let cycle = &ev[first..];
    assert!(cycle.len() >= 12, "at least four periods: {cycle:?}");
    for (i, e) in cycle.iter().enumerate() {
        let want = [EventKind::Activation, EventKind::Turn, EventKind::Return][i % 3];
        assert_eq!(e.kind, want, "event {i} of the periodic part: {e:?}");
        if i >= 3 {
            let dt = e.t - cycle[i - 3].t;
            assert!(
                (dt - 1.0).abs() <= 1e-9,
                "{:?} at {} repeats after {dt} s, not 1 s",
                e.kind,
                e.t
            );
            assert!((e.dPhi - cycle[i - 3].dPhi).abs() <= 1e-9);
            assert!((e.dPhi_dot - cycle[i - 3].dPhi_dot).abs() <= 1e-9);
        }
        if e.kind == EventKind::Turn {
            assert_eq!((e.from, e.to), (ToolState::Compression, ToolState::Expansion));
            assert!(e.dPhi > 0.0, "transient equilibrium at dPhi > 0");
        }
    }
    // Each full period [a_k, a_{k+1}) holds samples of states 1, 3 and 0; a positive rest; point
    // (f): T_e < T_a while expanding; and (a)-(d): T_e > T_i > T_a early in compression.
    let acts: Vec<f64> = cycle
        .iter()
        .filter(|e| e.kind == EventKind::Activation)
        .map(|e| e.t)
        .collect();
    for w in acts.windows(2) {
        let period: Vec<&Outputs> = r.samples.iter().filter(|o| o.t > w[0] && o.t < w[1]).collect();
        let has = |s: ToolState| period.iter().any(|o| o.state == s);
        assert!(has(ToolState::Compression) && has(ToolState::Expansion) && has(ToolState::NonActivated));
        assert!(
            period.iter().any(|o| o.state == ToolState::Expansion && o.T_e < o.T_a),
            "point (f): expansion goes on with T_e < T_a"
        );
        assert!(
            period
                .iter()
                .any(|o| o.state == ToolState::Compression && o.T_e > o.T_i && o.T_i > o.T_a),
            "section (a)-(d): T_e > T_i > T_a"
        );
        assert!(
            period
                .iter()
                .any(|o| o.state == ToolState::Compression && o.T_i > o.T_e),
            "after (d): T_i > T_e while still compressing"
        );
    }
    let rests = rests(ev);
    assert!(rests.len() >= 4);
    for (ret, act) in rests {
        assert!(
            act - ret > 0.05,
            "a rest of positive length: return {ret}, activation {act}"
        );
    }
}

/// Figure 8(a), P = 0.5e5 N: "the system stays in the activation state all the time ... since
/// the value of T_e remains greater than T_a". Once activated, it never rests for a positive
/// time: every return is followed by a re-activation at the same instant.
#[test]
fn figure8a_never_rests() {
    let r = run("figure8a");
    let ev = &r.events;
    assert_eq!(ev[0].kind, EventKind::Activation);
    assert_eq!(ev.iter().filter(|e| e.kind == EventKind::Activation).count(), 1);
    let returns: Vec<usize> = (0..ev.len()).filter(|&i| ev[i].kind == EventKind::Return).collect();
    assert!(returns.len() >= 4, "the tool does come back to full expansion: {ev:?}");
    for i in returns {
        let next = ev.get(i + 1).expect("a return is followed by an event");
        assert_eq!(next.kind, EventKind::Reactivation, "{next:?}");
        assert_eq!(next.t, ev[i].t, "re-activation at the instant of the return");
    }
    for o in &r.samples[1..] {
        assert_ne!(o.state, ToolState::NonActivated, "at rest at t = {}", o.t);
        assert!(o.T_e > o.T_a, "T_e > T_a all the time (t = {})", o.t);
    }
}

/// Figure 8(c), P = 1.25e5 N: "all the four distinct states can be observed"; in (E) the tool
/// stays activated even though T_e < T_a.
#[test]
fn figure8c_shows_all_four_states() {
    let r = run("figure8c");
    let ev = &r.events;
    let kinds = crate::common::kinds(ev);
    assert!(kinds.contains(&EventKind::Activation));
    assert!(kinds.contains(&EventKind::Return));
    assert!(
        ev.iter()
            .any(|e| e.kind == EventKind::Turn && e.from == ToolState::Compression && e.dPhi > 0.0),
        "a turn through transient equilibrium"
    );
    assert!(ev[0].t > 0.0, "T_e(0) < T_a here: the tool starts at rest");
    assert!(rests(ev).iter().any(|(a, b)| b - a > 0.05), "a rest of positive length");
    for s in [ToolState::NonActivated, ToolState::Compression, ToolState::Expansion] {
        assert!(r.samples.iter().any(|o| o.state == s), "{s:?} occurs");
    }
    assert!(
        r.samples
            .iter()
            .any(|o| o.state == ToolState::Expansion && o.T_e < o.T_a)
    );
}

/// Figure 9, K_b = 9.5e6 N/m: "the tool can expand and compress more frequent in smaller
/// intervals": after the activation (a1) each forcing period holds the sub-cycles C1/E1, C2/E2
/// (C2 entered from E1 through a transient equilibrium, E2 expanding until the tool is fully
/// elongated) and C3/E3, before the tool rests. So: at least three compression phases and three
/// expansion phases per activated stretch, at least one expansion-to-compression turn, and the
/// stretch ends with a return followed by a rest of positive length.
#[test]
fn figure9_has_several_subcycles_per_period() {
    let r = run("figure9");
    let ev = &r.events;
    let rests = rests(ev);
    assert!(rests.len() >= 4, "{ev:#?}");
    // Activated stretches between consecutive rests: [activation ending rest k, return starting rest k+1].
    for w in rests.windows(2) {
        let (a, b) = (w[0].1, w[1].0);
        let stretch: Vec<&Event> = ev.iter().filter(|e| e.t >= a && e.t <= b).collect();
        let into_compression = stretch.iter().filter(|e| e.to == ToolState::Compression).count();
        let into_expansion = stretch.iter().filter(|e| e.to == ToolState::Expansion).count();
        let e_to_c = stretch
            .iter()
            .filter(|e| e.kind == EventKind::Turn && e.from == ToolState::Expansion)
            .count();
        assert!(
            into_compression >= 3 && into_expansion >= 3 && e_to_c >= 1,
            "stretch {a}..{b}: {into_compression} compressions, {into_expansion} expansions, {e_to_c} E->C turns: {stretch:#?}"
        );
        assert!(
            (b - a) < 1.0 && (w[1].1 - a - 1.0).abs() < 1e-9,
            "one stretch per forcing period"
        );
    }
}
