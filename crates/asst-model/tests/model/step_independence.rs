//! Results do not depend on how time is cut: 5 s advanced in one call, or in
//! steps of 1e-4, 1e-3 or 0.1 s (time i dt, `advance_to`, inputs re-anchored each step), give
//! the same Phi_b, U_b, T_e, T_i and state at shared times within 1e-9 of each signal's range,
//! and the same events (kinds identical, times within 1e-12 s), for all five scenarios.

use crate::common::{Run, run_stepped, tool_at};
use asst_model::*;

const T_END: f64 = 5.0;
/// Shared output times: multiples of this.
const SHARED: f64 = 0.1;

#[allow(non_snake_case)]
fn signals(o: &Outputs) -> [(&'static str, f64); 4] {
    [("Phi_b", o.Phi_b), ("U_b", o.U_b), ("T_e", o.T_e), ("T_i", o.T_i)]
}

fn ranges(run: &Run) -> [f64; 4] {
    let mut lo = [f64::INFINITY; 4];
    let mut hi = [f64::NEG_INFINITY; 4];
    for o in &run.samples {
        for (i, (_, v)) in signals(o).iter().enumerate() {
            lo[i] = lo[i].min(*v);
            hi[i] = hi[i].max(*v);
        }
    }
    let mut r = [0.0; 4];
    for i in 0..4 {
        r[i] = hi[i] - lo[i];
        assert!(r[i] > 0.0);
    }
    r
}

/// The sample of `run` (step dt) at the shared time k SHARED.
fn at_shared(run: &Run, dt: f64, k: usize) -> &Outputs {
    let per = (SHARED / dt).round() as usize;
    let o = &run.samples[k * per];
    assert!((o.t - k as f64 * SHARED).abs() < 1e-12);
    o
}

fn same_outputs(name: &str, what: &str, a: &Outputs, b: &Outputs, range: &[f64; 4]) -> f64 {
    assert_eq!(a.state, b.state, "{name} {what} t = {}: state", a.t);
    let mut worst = 0.0f64;
    for (i, ((sig, va), (_, vb))) in signals(a).iter().zip(signals(b)).enumerate() {
        let d = (va - vb).abs() / range[i];
        worst = worst.max(d);
        assert!(
            d <= 1e-9,
            "{name} {what} t = {}: {sig} {va} vs {vb} ({d:.2e} of its range)",
            a.t
        );
    }
    worst
}

fn same_events(name: &str, what: &str, a: &[Event], b: &[Event]) -> f64 {
    assert_eq!(
        crate::common::kinds(a),
        crate::common::kinds(b),
        "{name} {what}: event kinds differ\n{a:?}\n{b:?}"
    );
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        let d = (x.t - y.t).abs();
        worst = worst.max(d);
        assert!(
            d <= 1e-12,
            "{name} {what}: {:?} at {} vs {} ({d:.2e} s)",
            x.kind,
            x.t,
            y.t
        );
        assert_eq!((x.from, x.to), (y.from, y.to));
    }
    worst
}

fn check(name: &str) {
    let sc = scenario(name).unwrap();
    let base_dt = 1e-3;
    let base = run_stepped(sc.params, &sc.loading, T_END, base_dt);
    let range = ranges(&base);
    let n_shared = (T_END / SHARED).round() as usize;
    let (mut worst_out, mut worst_ev) = (0.0f64, 0.0f64);
    for dt in [1e-4, 0.1] {
        let r = run_stepped(sc.params, &sc.loading, T_END, dt);
        let what = format!("dt = {dt} vs 1e-3");
        for k in 0..=n_shared {
            worst_out = worst_out.max(same_outputs(
                name,
                &what,
                at_shared(&r, dt, k),
                at_shared(&base, base_dt, k),
                &range,
            ));
        }
        worst_ev = worst_ev.max(same_events(name, &what, &r.events, &base.events));
    }
    // In one call from 0 to each shared time.
    for k in 1..=n_shared {
        let t = k as f64 * SHARED;
        let tool = tool_at(sc.params, &sc.loading, t);
        let o = tool.outputs();
        worst_out = worst_out.max(same_outputs(name, "one call", &o, at_shared(&base, base_dt, k), &range));
        let upto: Vec<Event> = base.events.iter().filter(|e| e.t <= t).copied().collect();
        if k == n_shared {
            worst_ev = worst_ev.max(same_events(name, "one call to 5 s", tool.events(), &upto));
        }
    }
    eprintln!("{name}: worst output difference {worst_out:.2e} of range, worst event time difference {worst_ev:.2e} s");
}

#[test]
fn step_independence_figure7() {
    check("figure7");
}

#[test]
fn step_independence_figure8a() {
    check("figure8a");
}

#[test]
fn step_independence_figure8b() {
    check("figure8b");
}

#[test]
fn step_independence_figure8c() {
    check("figure8c");
}

#[test]
fn step_independence_figure9() {
    check("figure9");
}

/// Irregular steps (as a master with variable step size) land on the same trajectory too.
#[test]
fn irregular_steps_figure9() {
    let sc = scenario("figure9").unwrap();
    let base = run_stepped(sc.params, &sc.loading, T_END, 1e-3);
    let range = ranges(&base);
    let mut tool = tool_at(sc.params, &sc.loading, 0.0);
    // Steps cycling through 0.7e-3, 13.3e-3, 0.05, 1e-5, ... keeping time as a sum of integers
    // of 1e-5 s so that every multiple of 0.1 s is hit exactly.
    let pattern = [70u64, 1330, 5000, 1, 3599, 17, 2];
    let mut ticks = 0u64;
    let mut j = 0;
    let mut next_shared = 10_000u64;
    while ticks < 500_000 {
        let step = pattern[j % pattern.len()].min(next_shared - ticks);
        j += 1;
        ticks += step;
        let t = ticks as f64 * 1e-5;
        tool.advance_to(t).unwrap();
        tool.set_inputs(sc.loading.inputs_at(t), false).unwrap();
        if ticks == next_shared {
            let k = (ticks / 10_000) as usize;
            same_outputs(
                "figure9",
                "irregular",
                &tool.outputs(),
                at_shared(&base, 1e-3, k),
                &range,
            );
            next_shared += 10_000;
        }
    }
    same_events("figure9", "irregular", tool.events(), &base.events);
}

/// The restorable memory continues the run identically: a tool rebuilt from `memory()` at any
/// instant (inside a compression, an expansion, a rest) reaches the same outputs and counts.
#[test]
fn restored_memory_continues_identically() {
    for name in ["figure7", "figure9"] {
        let sc = scenario(name).unwrap();
        for t_cut in [0.3, 0.65, 0.8, 2.61] {
            let mut a = tool_at(sc.params, &sc.loading, t_cut);
            let mem = a.memory();
            let mut b = Tool::restore(sc.params, &mem).unwrap();
            assert_eq!(b.outputs(), a.outputs(), "{name}: restored at {t_cut}");
            for k in 1..=20 {
                let t = t_cut + k as f64 * 0.2;
                a.advance_to(t).unwrap();
                b.advance_to(t).unwrap();
                assert_eq!(a.outputs(), b.outputs(), "{name}: cut at {t_cut}, t = {t}");
                assert_eq!(a.counts(), b.counts());
            }
        }
    }
}

/// Constant forcing above T_a with D_b = 0: dPhi = (F/k)(1 - cos omega_n t) touches the stop with
/// zero speed once per period, a grazing return. Its events (kinds and times) must not depend on
/// how time is cut: 1e-4 s, 1 ms, 12.3 ms and irregular steps of 1 to 20 ms give the same list.
#[test]
fn grazing_returns_do_not_depend_on_the_step() {
    let p = Params::table2();
    let inputs = |t: f64| Inputs {
        Phi_t: Signal::quadratic(std::f64::consts::PI * t, std::f64::consts::PI, 0.0),
        U_t: Signal::ZERO,
        W_b: Signal::constant(8e4),
        T_b: Signal::constant(8e3),
    };
    let run = |times: &[f64]| {
        let mut tool = Tool::new(p, 0.0, inputs(0.0)).unwrap();
        for &t in times {
            tool.advance_to(t).unwrap();
            tool.set_inputs(inputs(t), false).unwrap();
        }
        tool.events().to_vec()
    };
    let t_end = 5.0;
    let grid = |dt: f64| {
        (1..=(t_end / dt).round() as usize)
            .map(|i| i as f64 * dt)
            .collect::<Vec<_>>()
    };
    // Irregular steps from a fixed linear congruential sequence (1 to 20 ms).
    let mut irregular = Vec::new();
    let (mut t, mut seed) = (0.0, 12345u64);
    while t < t_end {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        t = (t + 1e-3 * (1 + (seed >> 33) % 20) as f64).min(t_end);
        irregular.push(t);
    }
    let reference = run(&grid(1e-3));
    let kinds: Vec<_> = reference.iter().map(|e| e.kind).collect();
    assert_eq!(
        kinds.iter().filter(|k| **k == EventKind::Return).count(),
        4,
        "{reference:#?}"
    );
    for (name, times) in [
        ("1e-4", grid(1e-4)),
        ("12.3e-3", grid(12.3e-3)),
        ("irregular", irregular),
    ] {
        let ev = run(&times);
        assert_eq!(ev.iter().map(|e| e.kind).collect::<Vec<_>>(), kinds, "steps {name}");
        for (a, b) in ev.iter().zip(&reference) {
            assert!((a.t - b.t).abs() < 1e-12, "steps {name}: {} vs {}", a.t, b.t);
        }
    }
}
