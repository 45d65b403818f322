//! Every event is located within 1e-12 s: on fresh tools advanced in one call
//! to t_event - delta and t_event + delta (delta = 1e-12 s), the event has not happened yet and
//! has happened, and the event function has the right sign on each side:
//! - activation: T_e - T_a <= 0 before (at rest), the tool compressing after;
//! - turn: dPhi_dot of the old direction before, of the new one after, dPhi > 0 on both sides;
//! - return: dPhi > 0 and dPhi_dot < 0 before; at rest or re-activated from dPhi = 0 after.
//!
//! (The reference comparison in model_reference.rs checks the same times against an independent
//! root.)

use crate::common::tool_at;
use asst_model::*;

const DELTA: f64 = 1e-12;

fn check(name: &str) -> usize {
    let sc = scenario(name).unwrap();
    let all = tool_at(sc.params, &sc.loading, 5.0).events().to_vec();
    let mut checked = 0;
    for (i, e) in all.iter().enumerate() {
        if e.t - DELTA <= 0.0 {
            continue; // the activation at t = 0 has no "before"
        }
        // Events at the same instant (return + re-activation) count together.
        let n_before = all.iter().filter(|x| x.t < e.t).count();
        let n_upto = all.iter().filter(|x| x.t <= e.t).count();
        assert!(i >= n_before && i < n_upto);
        let before = tool_at(sc.params, &sc.loading, e.t - DELTA);
        let after = tool_at(sc.params, &sc.loading, e.t + DELTA);
        assert_eq!(
            before.events().len(),
            n_before,
            "{name}: {:?} at {} already happened by t - {DELTA}",
            e.kind,
            e.t
        );
        assert_eq!(
            after.events().len(),
            n_upto,
            "{name}: {:?} at {} not yet happened by t + {DELTA}",
            e.kind,
            e.t
        );
        let (ob, oa) = (before.outputs(), after.outputs());
        match e.kind {
            EventKind::Activation => {
                assert_eq!(ob.state, ToolState::NonActivated);
                assert!(ob.T_e <= ob.T_a, "{name}: T_e > T_a before the activation at {}", e.t);
                assert!(oa.T_e > oa.T_a, "{name}: T_e <= T_a after the activation at {}", e.t);
                assert_eq!(oa.state, ToolState::Compression);
            }
            EventKind::Turn => {
                let (sb, sa) = if e.from == ToolState::Compression {
                    (1.0, -1.0)
                } else {
                    (-1.0, 1.0)
                };
                assert!(
                    ob.dPhi_dot * sb > 0.0,
                    "{name}: turn at {}: dPhi_dot before = {}",
                    e.t,
                    ob.dPhi_dot
                );
                assert!(
                    oa.dPhi_dot * sa > 0.0,
                    "{name}: turn at {}: dPhi_dot after = {}",
                    e.t,
                    oa.dPhi_dot
                );
                assert!(ob.dPhi > 0.0 && oa.dPhi > 0.0);
                assert_eq!((ob.state, oa.state), (e.from, e.to));
            }
            EventKind::Return => {
                assert!(
                    ob.dPhi > 0.0 && ob.dPhi_dot < 0.0,
                    "{name}: not expanding before the return at {}",
                    e.t
                );
                assert_eq!(ob.state, ToolState::Expansion);
                // After: at rest, or re-activated from rest at the return (dPhi ~ F delta^2 / 2 M_eq).
                assert!(
                    oa.dPhi < 1e-18,
                    "{name}: dPhi = {} after the return at {}",
                    oa.dPhi,
                    e.t
                );
                assert!(oa.dPhi_dot >= 0.0);
            }
            EventKind::Reactivation => {
                assert!(oa.T_e > oa.T_a);
                assert_eq!(oa.state, ToolState::Compression);
            }
            other => panic!("the paper's model has no {} event", other.name()),
        }
        checked += 1;
    }
    checked
}

#[test]
fn events_located_within_1e12_figure7() {
    assert!(check("figure7") >= 14);
}

#[test]
fn events_located_within_1e12_figure8a() {
    assert!(check("figure8a") >= 14);
}

#[test]
fn events_located_within_1e12_figure8c() {
    assert!(check("figure8c") >= 14);
}

#[test]
fn events_located_within_1e12_figure9() {
    assert!(check("figure9") >= 40);
}

/// A step boundary placed exactly on an event, or one ulp either side of it, with the inputs
/// re-anchored there: no event is lost or doubled, and the rest of the run is unchanged.
#[test]
fn step_boundary_on_an_event() {
    for name in ["figure7", "figure8a", "figure9"] {
        let sc = scenario(name).unwrap();
        let all = tool_at(sc.params, &sc.loading, 5.0).events().to_vec();
        let end = tool_at(sc.params, &sc.loading, 5.0).outputs();
        for e in all.iter().filter(|e| e.t > 0.0) {
            for cut in [e.t, e.t.next_down(), e.t.next_up()] {
                let mut tool = tool_at(sc.params, &sc.loading, cut);
                if cut == e.t {
                    // The state sampled at t is the one holding just after t.
                    let last = all.iter().rfind(|x| x.t == e.t).unwrap();
                    assert_eq!(
                        tool.state(),
                        last.to,
                        "{name}: state at the instant of {:?} at {}",
                        e.kind,
                        e.t
                    );
                    assert_eq!(tool.events().len(), all.iter().filter(|x| x.t <= e.t).count());
                }
                tool.set_inputs(sc.loading.inputs_at(cut), false).unwrap();
                let mid = tool.time() + 1e-3;
                tool.advance_to(mid).unwrap();
                tool.set_inputs(sc.loading.inputs_at(mid), false).unwrap();
                tool.advance_to(5.0).unwrap();
                let got = tool.events();
                assert_eq!(
                    crate::common::kinds(got),
                    crate::common::kinds(&all),
                    "{name}: boundary at {cut} ({:?} at {}): {got:?}",
                    e.kind,
                    e.t
                );
                for (a, b) in got.iter().zip(&all) {
                    assert!(
                        (a.t - b.t).abs() <= 1e-12,
                        "{name}: cut {cut}: {:?} at {} vs {}",
                        a.kind,
                        a.t,
                        b.t
                    );
                }
                let o = tool.outputs();
                assert_eq!(o.state, end.state);
                assert!(
                    (o.dPhi - end.dPhi).abs() <= 1e-11,
                    "{name}: cut {cut}: dPhi(5) {} vs {}",
                    o.dPhi,
                    end.dPhi
                );
            }
        }
    }
}
