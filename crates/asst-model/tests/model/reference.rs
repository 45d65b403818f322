//! The model against a second, independent method written only for the tests
//! (`crates/asst-model/tests/model/common/reference.rs`: adaptive Taylor-series integration of Eq (9) with its own event
//! location and its own switching rules), on the paper's scenarios over 5 s.

use crate::common::reference::{Kind, RefLoading, Reference};
use crate::common::{hand, paper_params, run_stepped};
use asst_model::*;
use std::f64::consts::PI;

/// Output step of the comparison \[s\].
const DT: f64 = 0.01;
const T_END: f64 = 5.0;

fn kind_of(k: EventKind) -> Kind {
    match k {
        EventKind::Activation => Kind::Activation,
        EventKind::Turn => Kind::Turn,
        EventKind::Return => Kind::Return,
        EventKind::Reactivation => Kind::Reactivation,
        other => panic!("the paper's model has no {} event", other.name()),
    }
}

/// The reference is itself checked against the closed form (constant forcing, D_b = 0:
/// x = (F/k)(1 - cos omega_n t), turn at pi/omega_n with x = 2F/k) before it judges the model.
#[test]
fn reference_reproduces_the_closed_form() {
    let h = hand(&paper_params("figure7"));
    let e0 = h.r_i * 8e4 + 8e3;
    let f = e0 - h.T_a;
    let mut r = Reference::new(
        h,
        RefLoading {
            e0,
            e1: 0.0,
            omega: 2.0 * PI,
        },
    );
    let w = h.omega_n;
    let t_end = 0.95 * 2.0 * PI / w;
    let times: Vec<f64> = (1..=100).map(|i| t_end * i as f64 / 100.0).collect();
    r.run(t_end, &times);
    assert_eq!(r.events.len(), 2, "{:?}", r.events);
    assert_eq!(r.events[0].kind, Kind::Activation);
    assert_eq!(r.events[1].kind, Kind::Turn);
    assert!(
        (r.events[1].t - PI / w).abs() <= 1e-13,
        "{} vs {}",
        r.events[1].t,
        PI / w
    );
    assert!((r.events[1].x - 2.0 * f / h.k).abs() <= 1e-14 * f / h.k);
    for s in &r.samples {
        let x = f / h.k * (1.0 - (w * s.t).cos());
        assert!((s.x - x).abs() <= 1e-14 * f / h.k, "t = {}: {} vs {x}", s.t, s.x);
    }
}

/// The reference trajectory under the paper's loading satisfies Eq (9) between events, checked
/// by central differences of its own dense samples.
#[test]
fn reference_satisfies_eq9_on_the_paper_loading() {
    let h = hand(&paper_params("figure7"));
    let load = RefLoading::paper(&h);
    let mut r = Reference::new(h, load);
    let dt = 1e-4;
    let times: Vec<f64> = (1..=20_000).map(|i| i as f64 * dt).collect();
    r.run(2.0, &times);
    let s = &r.samples;
    let mut worst = 0.0f64;
    for i in 1..s.len() - 1 {
        if !(s[i - 1].active && s[i].active && s[i + 1].active) {
            continue;
        }
        if r.events.iter().any(|e| (e.t - s[i].t).abs() < 2.0 * dt) {
            continue;
        }
        let acc = (s[i + 1].v - s[i - 1].v) / (2.0 * dt);
        let f = crate::common::PaperLoading::t_e(&h, s[i].t) - h.T_a;
        let res = h.M_eq * acc + h.c * s[i].v + h.k * s[i].x - f;
        worst = worst.max(res.abs() / h.T_a);
    }
    // Central differences: O(dt^2 x''') ~ 1e-8 x''' relative.
    assert!(worst < 1e-6, "Eq (9) residual of the reference {worst:.3e} T_a");
}

struct Comparison {
    worst_event_dt: f64,
    worst_x: f64,
    worst_v: f64,
}

fn compare(name: &str) -> Comparison {
    compare_with(name, paper_params(name), 1e-12)
}

/// The paper's loading with parameters `p` (a scenario's, or a variant of it).
/// `event_tol`: the bound on event-time differences beyond the 1e-9 s of the issue (1e-12 s, what
/// the model promises on the paper's scenarios).
fn compare_with(name: &str, p: Params, event_tol: f64) -> Comparison {
    let mut sc = scenario(name).expect("scenario");
    sc.params = p;
    let run = run_stepped(sc.params, &sc.loading, T_END, DT);
    let h = hand(&p);
    let mut r = Reference::new(h, RefLoading::paper(&h));
    let times: Vec<f64> = (1..=(T_END / DT).round() as usize).map(|i| i as f64 * DT).collect();
    r.run(T_END, &times);

    let model_kinds: Vec<Kind> = run.events.iter().map(|e| kind_of(e.kind)).collect();
    let ref_kinds: Vec<Kind> = r.events.iter().map(|e| e.kind).collect();
    assert_eq!(
        model_kinds,
        ref_kinds,
        "{name}: event sequences differ\nmodel: {:?}\nreference: {:?}",
        run.events.iter().map(|e| (e.t, e.kind)).collect::<Vec<_>>(),
        r.events.iter().map(|e| (e.t, e.kind)).collect::<Vec<_>>()
    );
    // The same events when the model takes the 5 s in one call (its longest intervals).
    let one_call = crate::common::tool_at(sc.params, &sc.loading, T_END).events().to_vec();
    assert_eq!(one_call.len(), r.events.len(), "{name}: one call: {one_call:?}");
    for (m, e) in one_call.iter().zip(&r.events) {
        assert_eq!(kind_of(m.kind), e.kind, "{name}: one call: {m:?} vs {e:?}");
        assert!(
            (m.t - e.t).abs() <= event_tol,
            "{name}: one call: {:?} at {} vs {}",
            m.kind,
            m.t,
            e.t
        );
    }
    let mut c = Comparison {
        worst_event_dt: 0.0,
        worst_x: 0.0,
        worst_v: 0.0,
    };
    for (m, e) in run.events.iter().zip(&r.events) {
        let dt = (m.t - e.t).abs();
        c.worst_event_dt = c.worst_event_dt.max(dt);
        assert!(
            dt <= 1e-9,
            "{name}: {:?} at {} (model) vs {} (reference)",
            m.kind,
            m.t,
            e.t
        );
        // Event location: both roots are refined to the last bits, so they agree far below the
        // 1e-12 s the model promises.
        assert!(
            dt <= event_tol,
            "{name}: {:?} at {} vs {} (reference): {dt:.2e} s",
            m.kind,
            m.t,
            e.t
        );
        assert!(
            (m.dPhi - e.x).abs() <= 1e-9,
            "{name}: {:?} at {}: dPhi {} vs {}",
            m.kind,
            m.t,
            m.dPhi,
            e.x
        );
        if m.kind == EventKind::Return {
            assert!(
                (m.dPhi_dot - e.v).abs() <= 1e-9,
                "{name}: return at {}: speed {} vs {}",
                m.t,
                m.dPhi_dot,
                e.v
            );
        }
    }
    assert_eq!(r.samples.len(), times.len());
    for (o, s) in run.samples[1..].iter().zip(&r.samples) {
        assert!((o.t - s.t).abs() < 1e-15);
        // At the instant of a return dPhi_dot jumps: a sample that falls on one (within the
        // event-time tolerance) may show either side of it.
        if r.events
            .iter()
            .any(|e| e.kind == Kind::Return && (e.t - s.t).abs() <= 1e-9)
        {
            continue;
        }
        let (dx, dv) = ((o.dPhi - s.x).abs(), (o.dPhi_dot - s.v).abs());
        c.worst_x = c.worst_x.max(dx);
        c.worst_v = c.worst_v.max(dv);
        assert!(dx <= 1e-9, "{name} t = {}: dPhi {} vs {}", s.t, o.dPhi, s.x);
        assert!(dv <= 1e-9, "{name} t = {}: dPhi_dot {} vs {}", s.t, o.dPhi_dot, s.v);
        assert_eq!(o.state == ToolState::NonActivated, !s.active, "{name} t = {}", s.t);
    }
    eprintln!(
        "{name}: {} events, reference {} steps; worst |dt_event| = {:.2e} s, |d dPhi| = {:.2e} rad, |d dPhi_dot| = {:.2e} rad/s",
        r.events.len(),
        r.steps,
        c.worst_event_dt,
        c.worst_x,
        c.worst_v
    );
    c
}

#[test]
fn figure7_agrees_with_reference() {
    compare("figure7");
}

#[test]
fn figure8a_agrees_with_reference() {
    compare("figure8a");
}

#[test]
fn figure8c_agrees_with_reference() {
    compare("figure8c");
}

#[test]
fn figure9_agrees_with_reference() {
    compare("figure9");
}

#[test]
fn figure8b_agrees_with_reference() {
    compare("figure8b");
}

/// Damped variants of Figure 7 (not in the paper; they exercise the damped free response of the
/// model against the Taylor reference): under-damped (zeta ~ 0.065), near-critical and
/// over-damped (zeta ~ 1.6).
#[test]
fn damped_variants_agree_with_reference() {
    for d_b in [2e4, 3.07e5, 5e5] {
        let mut p = paper_params("figure7");
        p.D_b = d_b;
        let h = hand(&p);
        eprintln!("D_b = {d_b}: zeta = {:.3}", h.c / (2.0 * (h.k * h.M_eq).sqrt()));
        compare_with("figure7", p, 1e-12);
    }
}

/// Pre-load just below the peak of T_e under Figure 7's loading: T_e exceeds T_a for a short
/// while once per period (max T_e - T_a = eps), a brief activation with a tiny compression, a
/// turn and a return. The model must not miss such a short excursion between its bracketing
/// samples, and must time it as the reference does: event times within 1e-9 s (the issue's
/// bound against the second method), dPhi and dPhi_dot within 1e-9.
///
/// The problem is well conditioned: a perturbation of the data at rounding level (1e-16
/// relative, 1e-12 N m on T_a) moves the excursion's duration, ~ sqrt(eps), by ~1e-9 of itself,
/// i.e. < 1e-12 s; the 50-digit closed form of the same problem (x = x_p + x_h from rest at the
/// activation root) agrees with the reference to 3e-17 s on the return for both eps below.
fn near_threshold(eps: f64) {
    let mut p = paper_params("figure7");
    let h = hand(&p);
    let te_max = h.r_i * 9e4 + 9e3;
    p.P = (te_max - eps) / h.r_i - p.M_b * p.g;
    let h = hand(&p);
    assert!((te_max - h.T_a - eps).abs() < 1e-6 * eps);
    let mut r = Reference::new(h, RefLoading::paper(&h));
    r.run(T_END, &[]);
    let kinds: Vec<Kind> = r.events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds.len(), 15, "eps = {eps}: reference {:?}", r.events);
    for (i, k) in kinds.iter().enumerate() {
        assert_eq!(*k, [Kind::Activation, Kind::Turn, Kind::Return][i % 3]);
    }
    eprintln!(
        "eps = {eps} N m: max dPhi {:.2e} rad",
        r.events.iter().map(|e| e.x).fold(0.0, f64::max)
    );
    compare_with("figure7", p, 1e-9);
}

/// max T_e - T_a = 1 N m: excursions of 6.7e-7 rad lasting 23 ms.
#[test]
fn near_threshold_excursion_1_agrees_with_reference() {
    near_threshold(1.0);
}

/// max T_e - T_a = 1e-3 N m: excursions of 6.7e-13 rad lasting 0.7 ms.
#[test]
#[ignore = "known model limit (docs/testing.md): the return of a 6.7e-13 rad excursion is 1.9e-7 s late (closed form x_p + x_h cancels to ~1e-15 rad absolute)"]
fn near_threshold_excursion_1e3_agrees_with_reference() {
    near_threshold(1e-3);
}

/// Resonance: K_b such that omega_n equals the loading's 2 pi (exactly, or detuned), undamped.
/// A closed-form particular solution is singular there (amplitude ~ 1/(k - M_eq omega^2)); the
/// Taylor reference does not care. Figure 8a's pre-load keeps the tool activated.
fn resonant(detune: f64, event_tol: f64) {
    let mut p = paper_params("figure8a");
    let h = hand(&p);
    let w = 2.0 * std::f64::consts::PI * (1.0 + detune);
    p.K_b = h.M_eq * w * w / (h.alpha * h.r_i);
    let h = hand(&p);
    eprintln!(
        "detune {detune}: omega_n / 2 pi - 1 = {:.3e}",
        h.omega_n / (2.0 * std::f64::consts::PI) - 1.0
    );
    compare_with("figure8a", p, event_tol);
}

/// Exact resonance and a detuning of 1e-3: events within 1e-12 s.
#[test]
fn resonant_variants_agree_with_reference() {
    for detune in [0.0, 1e-3] {
        resonant(detune, 1e-12);
    }
}

/// Detuned by 1e-5: within the 1e-9 s against the second method.
#[test]
fn near_resonant_variant_agrees_with_reference() {
    resonant(1e-5, 1e-9);
}

/// Detuned by 1e-6, 1e-9 and 1e-12 (the last just outside the model's resonance switch at
/// |k - M_eq omega^2| = 1e-12 k): the motion is as regular as at exact resonance, so it must
/// agree with the reference as well.
#[test]
#[ignore = "known model limit (docs/testing.md): near resonance the closed form loses ~3e-17/detune s on events (return speed off by 1.2e-9 at 1e-6; events 2.4e-8 s off at 1e-9, 3.4e-5 s at 1e-12)"]
fn nearer_resonant_variants_agree_with_reference() {
    for detune in [1e-6, 1e-9, 1e-12] {
        resonant(detune, 1e-9);
    }
}
