//! The extended model (screw friction, sticking, a finite stroke, restitution at the stops)
//! against a second, independent method written only for the tests
//! (`crates/asst-model/tests/model/common/screw_reference.rs`: adaptive Taylor-series integration of each sliding law with
//! its own event location and its own switching rules, itself checked against closed forms by
//! `crates/asst-model/tests/model/screw_reference.rs`), over 10 s.
//!
//! Compared: the event sequences (kind, from, to), event times within 1e-9 s, dPhi within 1e-9 rad
//! at every event and every output step (dt = 0.01 s), dPhi_dot within 1e-9 rad/s, the state
//! codes; for the model stepped as an importer drives it and in one call to `advance_to`.
//!
//! Zeno sequences: the reference simulates bounce by bounce until the predicted remaining tail is
//! below 1e-13 s, then puts the tool on the stop at the accumulation point (a `Return` with
//! dPhi_dot = 0 at the return stop, a `StrokeEnd` with dPhi_dot = 0 at the end stop). The model
//! may sum up its sequences at a different depth, so the bounces (and the turns between them)
//! within `ZENO_WINDOW` before a sequence's end are left out of the one-to-one comparison; the
//! closing event itself is compared (time within 1e-9 s), and so is every earlier bounce.

#![allow(non_snake_case)]

use crate::common::screw_reference;

use asst_model::*;
use screw_reference::*;
use std::collections::BTreeMap;
use std::f64::consts::PI;

const DT: f64 = 0.01;
const T_END: f64 = 10.0;
/// Event times \[s\], the bound against the second method.
const EVENT_TOL: f64 = 1e-9;
/// dPhi \[rad\] and dPhi_dot [rad/s].
const X_TOL: f64 = 1e-9;
/// Bounces closer than this to the end of their Zeno sequence are not compared one by one \[s\].
const ZENO_WINDOW: f64 = 1e-6;

/// The model's parameters; the struct update keeps this compiling if `Params` gains fields.
#[allow(clippy::needless_update)]
fn model_params(p: &ScrewParams) -> Params {
    Params {
        M_b: p.M_b,
        I_b: p.I_b,
        K_b: p.K_b,
        D_b: p.D_b,
        theta: p.theta,
        P: p.P,
        r_s: p.r_s,
        mu: p.mu,
        g: p.g,
        friction_model: if p.screw { 1.0 } else { 0.0 },
        stroke: p.stroke,
        e_stroke: p.e_stroke,
        e_return: p.e_return,
        energy: 0.0,
        ..Params::table2()
    }
}

fn model_loading(l: &ScrewLoading) -> HarmonicLoading {
    HarmonicLoading {
        Omega_t: PI,
        V_t: 0.0,
        W_0: l.W0,
        W_1: l.W1,
        T_0: l.T0,
        T_1: l.T1,
        omega: l.w,
    }
}

#[allow(unreachable_patterns)]
fn kind_of(k: EventKind) -> RefKind {
    match k {
        EventKind::Activation => RefKind::Activation,
        EventKind::Turn => RefKind::Turn,
        EventKind::Return => RefKind::Return,
        EventKind::Reactivation => RefKind::Reactivation,
        EventKind::Stick => RefKind::Stick,
        EventKind::Slip => RefKind::Slip,
        EventKind::Flank => RefKind::Flank,
        EventKind::StrokeEnd => RefKind::StrokeEnd,
        EventKind::Bounce => RefKind::Bounce,
        other => panic!("event kind {other:?} unknown to the reference"),
    }
}

/// An event of either solver.
#[derive(Clone, Copy, Debug)]
struct Ev {
    t: f64,
    kind: RefKind,
    from: u8,
    to: u8,
    x: f64,
    v: f64,
}

fn from_model(e: &Event) -> Ev {
    Ev {
        t: e.t,
        kind: kind_of(e.kind),
        from: e.from.code() as u8,
        to: e.to.code() as u8,
        x: e.dPhi,
        v: e.dPhi_dot,
    }
}

fn from_ref(e: &RefEvent) -> Ev {
    Ev {
        t: e.t,
        kind: e.kind,
        from: e.from,
        to: e.to,
        x: e.x,
        v: e.v,
    }
}

/// The end of a Zeno sequence: a return or a stroke end recorded at rest (dPhi_dot = 0).
fn is_zeno_end(e: &Ev) -> bool {
    matches!(e.kind, RefKind::Return | RefKind::StrokeEnd) && e.v == 0.0
}

/// An impact: dPhi_dot jumps there.
fn is_impact(e: &Ev) -> bool {
    matches!(e.kind, RefKind::Return | RefKind::StrokeEnd | RefKind::Bounce) && e.v != 0.0
}

/// The events less those inside a Zeno window (before any of `ends`).
fn comparable(events: &[Ev], ends: &[f64]) -> Vec<Ev> {
    events
        .iter()
        .filter(|e| {
            !(matches!(e.kind, RefKind::Bounce | RefKind::StrokeEnd | RefKind::Turn)
                && !is_zeno_end(e)
                && ends.iter().any(|&te| e.t > te - ZENO_WINDOW && e.t < te + EVENT_TOL))
        })
        .copied()
        .collect()
}

fn show(events: &[Ev]) -> String {
    events
        .iter()
        .take(60)
        .map(|e| {
            format!(
                "\n  {:.12} {:?} {}->{} x {:.9e} v {:.6e}",
                e.t, e.kind, e.from, e.to, e.x, e.v
            )
        })
        .collect()
}

/// The event sequences of the model and the reference, one to one outside the Zeno windows.
/// Returns the worst time difference.
fn compare_events(name: &str, model: &[Ev], reference: &[Ev]) -> f64 {
    let mut ends: Vec<f64> = model
        .iter()
        .chain(reference)
        .filter(|e| is_zeno_end(e))
        .map(|e| e.t)
        .collect();
    ends.sort_by(f64::total_cmp);
    let (m, r) = (comparable(model, &ends), comparable(reference, &ends));
    let mk: Vec<RefKind> = m.iter().map(|e| e.kind).collect();
    let rk: Vec<RefKind> = r.iter().map(|e| e.kind).collect();
    if mk != rk {
        let first = mk
            .iter()
            .zip(&rk)
            .position(|(a, b)| a != b)
            .unwrap_or(mk.len().min(rk.len()));
        let lo = first.saturating_sub(3);
        panic!(
            "{name}: event sequences differ at #{first} ({} model, {} reference events compared)\nmodel:{}\nreference:{}",
            m.len(),
            r.len(),
            show(&m[lo.min(m.len())..]),
            show(&r[lo.min(r.len())..])
        );
    }
    let mut worst = 0.0f64;
    for (a, b) in m.iter().zip(&r) {
        let dt = (a.t - b.t).abs();
        worst = worst.max(dt);
        assert!(
            dt <= EVENT_TOL,
            "{name}: {:?} at {} (model) vs {} (reference): {dt:.2e} s",
            a.kind,
            a.t,
            b.t
        );
        assert!(
            (a.x - b.x).abs() <= X_TOL,
            "{name}: {:?} at {}: dPhi {} (model) vs {} (reference)",
            a.kind,
            a.t,
            a.x,
            b.x
        );
        if is_impact(b) {
            assert!(
                (a.v - b.v).abs() <= X_TOL * b.v.abs().max(1.0),
                "{name}: {:?} at {}: impact speed {} (model) vs {} (reference)",
                a.kind,
                a.t,
                a.v,
                b.v
            );
        }
        if !is_zeno_end(b) {
            assert_eq!(
                (a.from, a.to),
                (b.from, b.to),
                "{name}: {:?} at {}: states (model) vs (reference)",
                a.kind,
                a.t
            );
        }
    }
    worst
}

struct Case {
    name: &'static str,
    p: ScrewParams,
    load: ScrewLoading,
    /// Event kinds the reference must show in this case (so that the case tests what it says).
    expect: &'static [RefKind],
}

fn run_case(c: &Case) {
    let params = model_params(&c.p);
    let loading = model_loading(&c.load);
    let n = (T_END / DT).round() as u64;
    let times: Vec<f64> = (1..=n).map(|i| i as f64 * DT).collect();

    let mut r = ScrewReference::new(c.p, c.load);
    r.run(T_END, &times);
    assert_eq!(
        r.onset_conflicts, 0,
        "{}: the case meets the onset-law corner (module doc)",
        c.name
    );
    let ref_events: Vec<Ev> = r.events.iter().map(from_ref).collect();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for e in &ref_events {
        *counts.entry(format!("{:?}", e.kind)).or_default() += 1;
    }
    for k in c.expect {
        assert!(r.count(*k) > 0, "{}: the reference shows no {k:?}: {counts:?}", c.name);
    }

    // The model stepped as an importer steps it.
    let mut tool = Tool::new(params, 0.0, loading.inputs_at(0.0)).expect("valid parameters");
    let mut samples = Vec::with_capacity(n as usize);
    drive(&mut tool, &loading, DT, n, |tool| samples.push(tool.outputs())).expect("advance");
    let model_events: Vec<Ev> = tool.events().iter().map(from_model).collect();
    let worst_event = compare_events(c.name, &model_events, &ref_events);

    // The same in one call (the model's longest intervals).
    let mut one = Tool::new(params, 0.0, loading.inputs_at(0.0)).expect("valid parameters");
    one.advance_to(T_END).expect("advance");
    let one_events: Vec<Ev> = one.events().iter().map(from_model).collect();
    let worst_one = compare_events(&format!("{} (one call)", c.name), &one_events, &ref_events);

    // Samples, away from velocity jumps and Zeno windows.
    let ends: Vec<f64> = ref_events
        .iter()
        .chain(&model_events)
        .filter(|e| is_zeno_end(e))
        .map(|e| e.t)
        .collect();
    let impacts: Vec<f64> = ref_events
        .iter()
        .chain(&model_events)
        .filter(|e| is_impact(e))
        .map(|e| e.t)
        .collect();
    let all: Vec<f64> = ref_events.iter().chain(&model_events).map(|e| e.t).collect();
    assert_eq!(samples.len(), r.samples.len());
    let (mut worst_x, mut worst_v, mut compared) = (0.0f64, 0.0f64, 0);
    for (o, s) in samples.iter().zip(&r.samples) {
        assert!((o.t - s.t).abs() < 1e-15);
        if ends.iter().any(|&te| s.t > te - ZENO_WINDOW && s.t <= te + EVENT_TOL) {
            continue;
        }
        let dx = (o.dPhi - s.x).abs();
        worst_x = worst_x.max(dx);
        assert!(
            dx <= X_TOL,
            "{} t = {}: dPhi {} (model) vs {} (reference)",
            c.name,
            s.t,
            o.dPhi,
            s.x
        );
        if impacts.iter().any(|&ti| (ti - s.t).abs() <= EVENT_TOL) {
            continue;
        }
        let dv = (o.dPhi_dot - s.v).abs();
        worst_v = worst_v.max(dv);
        assert!(
            dv <= X_TOL,
            "{} t = {}: dPhi_dot {} (model) vs {} (reference)",
            c.name,
            s.t,
            o.dPhi_dot,
            s.v
        );
        if !all.iter().any(|&te| (te - s.t).abs() <= EVENT_TOL) {
            assert_eq!(o.state.code() as u8, s.state, "{} t = {}: state", c.name, s.t);
        }
        compared += 1;
    }
    eprintln!(
        "{}: reference {} events {counts:?}, {} Zeno sequences, {} steps; model {} events (one call {}); worst |dt_event| {worst_event:.2e} s (one call {worst_one:.2e}), |d dPhi| {worst_x:.2e} rad, |d dPhi_dot| {worst_v:.2e} rad/s over {compared} samples",
        c.name,
        ref_events.len(),
        r.zeno.len(),
        r.steps,
        model_events.len(),
        one_events.len()
    );
}

fn screw(P: f64, mu: f64) -> ScrewParams {
    ScrewParams {
        P,
        mu,
        ..ScrewParams::table2_screw()
    }
}

/// The paper's loading with a larger torque amplitude T_1 [N m] (the mean and W_b as in Section 4).
fn big_torque(t1: f64) -> ScrewLoading {
    ScrewLoading {
        T1: t1,
        ..ScrewLoading::paper()
    }
}

use RefKind::*;

/// Section 4's loading, screw model, P = 3e4 N, mu = 0.19 (Table 2). The reference sees one
/// activation at t = 0 and a stick at 0.4513 s (dPhi = 0.6157 rad) that holds for good:
/// r_c / r_e = 2.15 and the torque stays inside the stick band [r_e L0, r_c L0] at that stroke.
#[test]
fn section4_screw_p3e4_mu019_agrees_with_reference() {
    run_case(&Case {
        name: "section4 screw P = 3e4 mu = 0.19",
        p: screw(3e4, 0.19),
        load: ScrewLoading::paper(),
        expect: &[Activation, Stick],
    });
}

/// mu = 0.1: a turn into expansion, then sticks and slips twice per period.
#[test]
fn section4_screw_p3e4_mu01_agrees_with_reference() {
    run_case(&Case {
        name: "section4 screw P = 3e4 mu = 0.1",
        p: screw(3e4, 0.1),
        load: ScrewLoading::paper(),
        expect: &[Activation, Turn, Stick, Slip],
    });
}

/// The same, damped (D_b = 2e4 N s/m).
#[test]
fn section4_screw_p3e4_mu01_damped_agrees_with_reference() {
    run_case(&Case {
        name: "section4 screw P = 3e4 mu = 0.1 D_b = 2e4",
        p: ScrewParams {
            D_b: 2e4,
            ..screw(3e4, 0.1)
        },
        load: ScrewLoading::paper(),
        expect: &[Activation, Turn, Stick, Slip],
    });
}

/// P = 5e4: one activation (at 0.1093 s) and a lasting stick; P = 1e5: never activated
/// (max_t G_c(t, 0, 0) = -5148 N m).
#[test]
fn section4_screw_other_pre_loads_agree_with_reference() {
    run_case(&Case {
        name: "section4 screw P = 5e4",
        p: screw(5e4, 0.19),
        load: ScrewLoading::paper(),
        expect: &[Activation, Stick],
    });
    run_case(&Case {
        name: "section4 screw P = 1e5",
        p: screw(1e5, 0.19),
        load: ScrewLoading::paper(),
        expect: &[],
    });
}

/// Section 4's loading with stroke = 0.02 m, e_stroke = e_return = 0.5 (screw, P = 3e4,
/// mu = 0.19): the tool runs into the end stop, bounces to a Zeno accumulation there and rides
/// the stop for good.
#[test]
fn section4_stroke_restitution_agrees_with_reference() {
    run_case(&Case {
        name: "section4 screw stroke 0.02 e 0.5/0.5",
        p: ScrewParams {
            stroke: 0.02,
            e_stroke: 0.5,
            e_return: 0.5,
            ..screw(3e4, 0.19)
        },
        load: ScrewLoading::paper(),
        expect: &[Activation, StrokeEnd, Turn],
    });
}

/// T_1 = 1.2e4 N m, stroke 0.02 m, e 0.5 / 0.5, mu = 0.1: once a period a Zeno sequence at the
/// end stop, a ride, a slip back, a Zeno sequence at the return stop, rest, a new activation.
#[test]
fn big_torque_stroke_restitution_agrees_with_reference() {
    run_case(&Case {
        name: "T_1 1.2e4 screw stroke 0.02 e 0.5/0.5",
        p: ScrewParams {
            stroke: 0.02,
            e_stroke: 0.5,
            e_return: 0.5,
            ..screw(3e4, 0.1)
        },
        load: big_torque(1.2e4),
        expect: &[Activation, StrokeEnd, Turn, Slip, Bounce, Return],
    });
}

/// Plastic stops (e = 0) with T_1 = 1.5e4, mu = 0.05: rides of the end stop, slips, returns.
#[test]
fn big_torque_plastic_stroke_agrees_with_reference() {
    run_case(&Case {
        name: "T_1 1.5e4 screw stroke 0.02 e 0/0",
        p: ScrewParams {
            stroke: 0.02,
            ..screw(3e4, 0.05)
        },
        load: big_torque(1.5e4),
        expect: &[Activation, StrokeEnd, Slip, Return],
    });
}

/// T_1 = 1.5e4 N m: T_b dips to -7e3 N m and N = I_b L0 + M_b alpha T0 changes sign during the
/// expansions: a flank, then the return.
#[test]
fn torque_reversal_flank_agrees_with_reference() {
    run_case(&Case {
        name: "T_1 1.5e4 screw flank",
        p: screw(3e4, 0.1),
        load: big_torque(1.5e4),
        expect: &[Activation, Turn, Flank, Return],
    });
}

/// K_b = 9.5e6 N/m (Figure 9's), T_1 = 1.5e4, mu = 0.05: fast oscillations, returns that
/// reactivate at once, sticks, slips.
#[test]
fn stiff_spring_reactivation_agrees_with_reference() {
    run_case(&Case {
        name: "K_b 9.5e6 T_1 1.5e4 mu 0.05",
        p: ScrewParams {
            K_b: 9.5e6,
            ..screw(3e4, 0.05)
        },
        load: big_torque(1.5e4),
        expect: &[Activation, Turn, Stick, Slip, Return, Reactivation],
    });
}

/// The paper's friction model (friction_model 0), P = 3e4, T_1 = 1.2e4, stroke 0.02 m,
/// e 0.5 / 0.5: Zeno sequences at both stops, rides, slips.
#[test]
fn paper_model_stroke_restitution_agrees_with_reference() {
    run_case(&Case {
        name: "paper model T_1 1.2e4 stroke 0.02 e 0.5/0.5",
        p: ScrewParams {
            screw: false,
            stroke: 0.02,
            e_stroke: 0.5,
            e_return: 0.5,
            ..screw(3e4, 0.19)
        },
        load: big_torque(1.2e4),
        expect: &[Activation, StrokeEnd, Turn, Slip, Bounce, Return],
    });
}

/// A plastic end stop and e_return = 0.5 (screw, T_1 = 1.2e4, mu = 0.1): Zeno sequences at the
/// return stop only, where dPhi = 0 is exact (no loss of relative precision in the tiny flights).
#[test]
fn return_stop_zeno_agrees_with_reference() {
    run_case(&Case {
        name: "T_1 1.2e4 screw stroke 0.02 e 0/0.5",
        p: ScrewParams {
            stroke: 0.02,
            e_return: 0.5,
            ..screw(3e4, 0.1)
        },
        load: big_torque(1.2e4),
        expect: &[Activation, StrokeEnd, Turn, Slip, Bounce, Return],
    });
}

/// The paper's model, Table 2 (P = 1e5) with K_b = 9.5e6 and e_return = 0.5, no end stop:
/// activations, bounces to rest at the return stop.
#[test]
fn paper_model_return_bounces_agree_with_reference() {
    run_case(&Case {
        name: "paper model K_b 9.5e6 e_return 0.5",
        p: ScrewParams {
            screw: false,
            K_b: 9.5e6,
            e_return: 0.5,
            ..screw(1e5, 0.19)
        },
        load: ScrewLoading::paper(),
        expect: &[Activation, Turn, Bounce, Return],
    });
}

/// mu = 0: both friction models are the same motion; the model's two runs agree with each other
/// and with the reference (Section 4's loading, P = 5e4).
#[test]
fn mu_zero_models_agree_with_reference() {
    for screw_model in [true, false] {
        run_case(&Case {
            name: if screw_model { "mu = 0 screw" } else { "mu = 0 paper" },
            p: ScrewParams {
                screw: screw_model,
                ..screw(5e4, 0.0)
            },
            load: ScrewLoading::paper(),
            expect: &[Activation, Turn],
        });
    }
}
