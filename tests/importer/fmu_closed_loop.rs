//! The FMU in closed loop, through a real importer (the `fmi` crate on the packaged
//! FMU): no impact the master did not mean, outputs continuous in a velocity mismatch,
//! convergence of a C1 top motion to the exact solution, a values-only fallback that recovers the
//! top's acceleration, momentum-exact coupling outputs, and an interface inertia that keeps
//! explicit coupling stable above a light BHA. The independent truths: the closed-form solution
//! of the model library for the same top motion (crates/asst-model/tests/model/common), the momentum balance of the
//! coupled system, and the rigid body at rest.

use crate::closed_loop::{Couple, Drill, Pass, run};
use crate::common;
use crate::fmu_host::{Fmu, Host, OK, load, vr};
use asst_model::{EventKind, Harmonic, HarmonicLoading, Inputs, Loading, Params, Signal};

/// Table 2 (the defaults) with a pre-load so large (T_a = r_i (P + M_b g) = 5.5e6 N m) that the
/// tool never activates under drilling loads: a rigid tool.
const RIGID: &[(&str, f64)] = &[("P", 1e8)];

fn fmu() -> &'static Fmu {
    static F: std::sync::OnceLock<Fmu> = std::sync::OnceLock::new();
    F.get_or_init(load)
}

fn counts(host: &Host) -> Vec<i32> {
    host.get_integer(&[vr("n_activations"), vr("n_turns"), vr("n_returns")])
}

fn set_top_derivatives(host: &Host, order: i32, d: [f64; 2]) {
    assert_eq!(host.set_top_derivatives(order, d), OK);
}

/// Phi_t = 2 t + 0.5 sin t: its value, rate and acceleration.
fn smooth_top(t: f64) -> [f64; 3] {
    [2.0 * t + 0.5 * t.sin(), 2.0 + 0.5 * t.cos(), -0.5 * t.sin()]
}

/// Repro 1 of the issue: exact derivatives of a smooth motion, with a tool that can never
/// activate, counted 2406 activations, turns and returns in 4000 steps. Now none, and the rigid
/// tool moves with the top: omega_b = Phi_t' and T_top = I_b Phi_t'' + T_b to the order of the
/// input model (the blend's acceleration a + (w - w_own)/h is the top's mean acceleration over the
/// step to O(h^2), its velocity at the communication points exact to O(h^3)).
#[test]
fn a_smooth_motion_with_exact_derivatives_makes_no_event() {
    let host = Host::new(fmu(), "smooth", false);
    let h = 1e-3;
    host.init(
        0.0,
        None,
        &[RIGID, &[("omega_t_start", 2.5)]].concat(),
        &[0.0, 0.0, 5e4, 0.0],
    );
    let (mut worst_w, mut worst_t) = (0.0f64, 0.0f64);
    for k in 0..4000 {
        let t = k as f64 * h;
        let [phi, w, a] = smooth_top(t);
        assert_eq!(host.set_inputs(&[phi, 0.0, 5e4, 0.0]), OK);
        set_top_derivatives(&host, 1, [w, 0.0]);
        set_top_derivatives(&host, 2, [a, 0.0]);
        assert_eq!(host.do_step(t, h), OK);
        let o = host.get_real(&[vr("omega_b"), vr("T_top")]);
        let [_, w1, a1] = smooth_top(t + h);
        worst_w = worst_w.max((o[0] - w1).abs());
        // T_top at the end of the step holds the acceleration of the step: a(t + h) - O(h).
        worst_t = worst_t.max((o[1] - 60.8 * a1).abs());
    }
    assert_eq!(counts(&host), [0, 0, 0], "no activation, turn or return");
    // |Phi_t'''| <= 0.5: the velocity error stays O(h^2) (h^2 |Phi'''| / 2 = 2.5e-7), and T_top is
    // I_b times the step's mean acceleration, within I_b h |Phi'''| / 2 = 0.015 N m of a(t + h).
    assert!(worst_w < 1e-6, "omega_b off by {worst_w:e} rad/s");
    assert!(worst_t < 60.8 * h * 0.5, "T_top off by {worst_t:e} N m");
}

/// A mismatch d between the master's velocity and the FMU's own is a correction: the outputs after
/// the step move by O(d) (for the rigid tool, T_top by I_b d / h: the correction spread over the
/// step), linearly in d, and no event is counted. Before: 2 kN m for d = 1e-6 rad/s.
#[test]
fn a_velocity_mismatch_changes_the_outputs_by_its_own_size() {
    let host = Host::new(fmu(), "mismatch", false);
    let h = 1e-3;
    host.init(0.0, None, &[("omega_t_start", 2.0)], &[0.0, 0.0, 5e4, 1e3]);
    let names = ["omega_b", "Phi_b", "dPhi", "T_top", "F_top", "T_e", "T_top_mean"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let step = |k: usize, dw: f64| {
        let t = k as f64 * h;
        assert_eq!(host.set_inputs(&[2.0 * t, 0.0, 5e4, 1e3]), OK);
        set_top_derivatives(&host, 1, [2.0 + dw, 0.0]);
        assert_eq!(host.do_step(t, h), OK);
        host.get_real(&vrs)
    };
    for k in 0..100 {
        step(k, 0.0);
    }
    let before = counts(&host);
    let s = host.get_state();
    let base = step(100, 0.0);
    let mut diffs = Vec::new();
    for d in [1e-6, 2e-6] {
        assert_eq!(host.set_state(s), OK);
        let out = step(100, d);
        assert_eq!(counts(&host), before, "a mismatch of {d} is no event");
        diffs.push(out.iter().zip(&base).map(|(a, b)| a - b).collect::<Vec<_>>());
    }
    host.free_state(s);
    for (i, n) in names.iter().enumerate() {
        let (d1, d2) = (diffs[0][i], diffs[1][i]);
        // O(d): at most the top's inertia times the spread-out acceleration d / h (I_b + M_b alpha
        // r_i of the whole tool, 110 kg m^2 < 200) for the torques, d h for the angles.
        assert!(d1.abs() <= 200.0 * 1e-6 / h, "{n} moved by {d1:e} for d = 1e-6");
        // Linear in d: twice the mismatch, twice the change (to rounding of the outputs).
        assert!(
            (d2 - 2.0 * d1).abs() <= 1e-6 * d1.abs().max(1e-9) + 1e-9,
            "{n}: {d1:e} then {d2:e}"
        );
    }
}

/// The exact solution for a top turning as Phi_t = Omega t + A sin(w t) under the paper's loads:
/// the model library's closed form (each input a quadratic plus one harmonic term).
struct Exact {
    loading: HarmonicLoading,
    amp: f64,
    w: f64,
}

impl Loading for Exact {
    fn inputs_at(&self, t0: f64) -> Inputs {
        let mut u = self.loading.inputs_at(t0);
        u.Phi_t.harmonic = Harmonic::sine(self.amp, self.w, 0.0, t0);
        u
    }
}

/// A C1 top motion stated with exact derivatives converges to the exact solution as h -> 0, with
/// the same events. The error falls by at least 30 from h = 1e-3 to 1e-4 (second order gives 100).
#[test]
fn a_c1_top_motion_with_exact_derivatives_converges_to_the_exact_solution() {
    let exact = Exact {
        loading: HarmonicLoading::paper(),
        amp: 0.3,
        w: 4.0,
    };
    let t_end = 3.0;
    // The exact solution is the same at any step (crates/asst-model/tests/model/step_independence.rs): sampled every 1 ms.
    let reference = common::run_stepped(Params::table2(), &exact, t_end, 1e-3);
    let count = |k: EventKind| reference.events.iter().filter(|e| e.kind == k).count() as i32;
    let expected = [
        count(EventKind::Activation) + count(EventKind::Reactivation),
        count(EventKind::Turn),
        count(EventKind::Return),
    ];
    assert!(expected[2] > 0, "the motion has stops: {expected:?}");
    let mut errors = Vec::new();
    for h in [1e-3, 1e-4] {
        let host = Host::new(fmu(), "c1", false);
        let u0 = exact.inputs_at(0.0);
        let value = |s: &Signal| s.eval(0.0);
        host.init(
            0.0,
            None,
            &[("omega_t_start", value(&u0.Phi_t)[1])],
            &[value(&u0.Phi_t)[0], 0.0, value(&u0.W_b)[0], value(&u0.T_b)[0]],
        );
        let n = (t_end / h).round() as usize;
        let per = (1e-3 / h).round() as usize;
        let mut worst = [0.0f64; 3];
        for k in 0..n {
            let t = k as f64 * h;
            let u = exact.inputs_at(t);
            let v = [u.Phi_t, u.U_t, u.W_b, u.T_b].map(|s| value(&s));
            assert_eq!(host.set_inputs(&v.map(|x| x[0])), OK);
            assert_eq!(host.set_derivatives(1, &v.map(|x| x[1])), OK);
            assert_eq!(host.set_derivatives(2, &v.map(|x| x[2])), OK);
            assert_eq!(host.do_step(t, h), OK);
            if (k + 1) % per == 0 {
                let o = host.get_real(&[vr("omega_b"), vr("dPhi"), vr("T_i")]);
                let r = &reference.samples[(k + 1) / per];
                for (i, (a, b)) in o.iter().zip([r.omega_b, r.dPhi, r.T_i]).enumerate() {
                    worst[i] = worst[i].max((a - b).abs());
                }
            }
        }
        assert_eq!(
            counts(&host),
            expected,
            "h = {h}: the same events as the exact solution"
        );
        errors.push(worst);
    }
    eprintln!(
        "max errors (omega_b, dPhi, T_i) at h = 1e-3: {:?}, 1e-4: {:?}",
        errors[0], errors[1]
    );
    for i in 0..3 {
        assert!(errors[1][i] < errors[0][i] / 30.0, "order of convergence: {errors:?}");
    }
    assert!(errors[1][0] < 1e-6, "omega_b within 1e-6 rad/s at h = 1e-4: {errors:?}");
}

/// Repro 3: values only, a top accelerating uniformly at 10 rad/s^2 with T_b = 1000 N m. The
/// fallback took Phi_t'' = 0 and read T_top = 1000; the second divided difference of the samples
/// recovers the acceleration exactly for a quadratic: T_top = 1000 + I_b 10 = 1608 N m.
#[test]
fn values_only_recovers_the_acceleration_of_the_top() {
    let host = Host::new(fmu(), "values", false);
    let h = 1e-3;
    host.init(0.0, None, RIGID, &[0.0, 0.0, 5e4, 1e3]);
    for k in 0..50 {
        let t = k as f64 * h;
        assert_eq!(host.set_inputs(&[5.0 * t * t, 0.0, 5e4, 1e3]), OK);
        let t_top = host.get_real(&[vr("T_top")])[0];
        if k >= 3 {
            // From the third sample on, and with the own velocity caught up (the first two steps
            // spread the start-up correction), the acceleration is the top's.
            assert!((t_top - (1e3 + 60.8 * 10.0)).abs() < 1e-6, "k = {k}: T_top = {t_top}");
        }
        assert_eq!(host.do_step(t, h), OK);
    }
    assert_eq!(counts(&host), [0, 0, 0]);
}

/// Repro 1 in the loop: a rigid tool under a textbook master (the BHA's speed and acceleration
/// passed at every point) never activates. Before: 18 363 activations in 30 s.
#[test]
fn a_rigid_tool_never_activates_in_the_closed_loop() {
    let drill = Drill::new(3e4, 1.5);
    let tr = run(fmu(), RIGID, &drill, Pass::Derivatives, Couple::Textbook, 1e-3, 30.0).unwrap();
    assert_eq!(tr.counts, [0, 0, 0]);
    // The loop is far from quiet all the same: the bit swings between half and 1.7 times the
    // drive's speed, with the accelerations that the textbook master passes at every point.
    let max = tr.omega_b.iter().cloned().fold(f64::MIN, f64::max);
    let min = tr.omega_b[tr.omega_b.len() / 2..]
        .iter()
        .cloned()
        .fold(f64::MAX, f64::min);
    eprintln!(
        "rigid tool in the loop: bit speed {min} to {max} rad/s, drive {}",
        drill.omega_td
    );
    assert!(max - min > 0.5 * drill.omega_td, "bit speed {min} to {max}");
}

/// Repro 2: the momentum the tool passes up. h T_top_mean and h F_top_mean are the momentum the
/// tool passed over each step, plastic stops included, so the lower part's balance closes to
/// rounding: sum h T_top_mean = I_b (omega_b(T) - omega_b(0)) + sum h T_b, and axially
/// sum h F_top_mean = M_b (v_b(T) - v_b(0)) - M_b g T + sum h W_b. A master that advances a heavy
/// BHA element with them conserves the momentum of element and tool together to rounding.
/// The instantaneous T_top, sampled as a master would, misses the stops' impulses.
#[test]
fn the_momentum_passed_up_is_exact_across_the_stops() {
    let drill = Drill::new(3e4, 1.5);
    let (t_end, m_b, g) = (20.0, 1.11e4, 9.81);
    let tr = run(fmu(), &[], &drill, Pass::Derivatives, Couple::Momentum, 1e-3, t_end).unwrap();
    assert!(tr.counts[2] > 5, "returns (plastic stops) happen: {:?}", tr.counts);
    let bottom_t = tr.sum_t_top_mean - (60.8 * (tr.bit1[0] - tr.bit0[0]) + tr.sum_t_b);
    let bottom_a = tr.sum_f_top_mean - (m_b * (tr.bit1[1] - tr.bit0[1]) - m_b * g * t_end + tr.sum_w_b);
    let system_t = (tr.l1[0] - tr.l0[0]) - (tr.sum_s_t - tr.sum_t_b);
    let system_a = (tr.l1[1] - tr.l0[1]) - (tr.sum_s_a + m_b * g * t_end - tr.sum_w_b);
    let scale_t = tr.sum_t_b.abs();
    let scale_a = tr.sum_w_b.abs();
    eprintln!(
        "momentum: bottom {bottom_t:e} N m s and {bottom_a:e} N s, system {system_t:e} and {system_a:e}, \
         of {scale_t:e} and {scale_a:e}"
    );
    for (what, e, scale) in [
        ("bottom, torsion", bottom_t, scale_t),
        ("bottom, axial", bottom_a, scale_a),
        ("system, torsion", system_t, scale_t),
        ("system, axial", system_a, scale_a),
    ] {
        assert!(e.abs() < 1e-11 * scale, "{what}: {e:e} of {scale:e}");
    }
    let sampled = tr.sum_t_top - (60.8 * (tr.bit1[0] - tr.bit0[0]) + tr.sum_t_b);
    eprintln!("the same balance with T_top sampled at the step starts: {sampled:e} N m s");
    assert!(
        sampled.abs() > 1e-6 * scale_t,
        "T_top sampled closes the balance too: {sampled:e}"
    );
}

/// Repro 3 in the loop: with values only the closed loop converges to the solution with
/// derivatives: the distance between the two falls with h (first order or better).
#[test]
fn values_only_converges_to_the_solution_with_derivatives() {
    let drill = Drill::new(3e4, 1.5);
    // Up to t = 0.95 s: the expansion that ends near t = 1 s comes back to dPhi = 0 almost
    // grazing (dPhi_dot -> 0 as dPhi -> 0), and from there the run depends discontinuously on the
    // inputs, whatever the method (a difference of 1e-6 decides between a return and a turn).
    let t_end = 0.95;
    let reference = run(fmu(), &[], &drill, Pass::Derivatives, Couple::Inertia, 1e-4, t_end).unwrap();
    let distance = |h: f64, pass: Pass| {
        let tr = run(fmu(), &[], &drill, pass, Couple::Inertia, h, t_end).unwrap();
        // The mean distance: a stop's impulse makes omega_b jump, so near an event the samples
        // of two runs differ by the jump for as long as their event times differ, and the mean
        // (not the maximum) measures that shift.
        let per = (h / 1e-4).round() as usize;
        let sum: f64 = tr
            .omega_b
            .iter()
            .enumerate()
            .map(|(k, w)| (w - reference.omega_b[k * per]).abs())
            .sum();
        sum / tr.omega_b.len() as f64
    };
    let (v3, v4) = (distance(1e-3, Pass::Values), distance(1e-4, Pass::Values));
    let d3 = distance(1e-3, Pass::Derivatives);
    eprintln!("mean |omega_b - reference|: values 1e-3 {v3:e}, 1e-4 {v4:e}; derivatives 1e-3 {d3:e}");
    assert!(v4 < v3 / 5.0, "values only converges: {v3:e} -> {v4:e}");
}

/// Over 5 s of stick-slip with stops, values only and velocities only switch the tool as often as
/// the run with derivatives, at every step: no chatter from the estimate (an extrapolating
/// estimate, the slope of the quadratic through three samples, gave 117 activations at 1 ms and
/// 1597 at 0.1 ms, against 11 and 19; the rate of the stated velocities, 16 against 11).
#[test]
fn values_only_switches_the_tool_as_the_run_with_derivatives() {
    let drill = Drill::new(3e4, 1.5);
    for h in [1e-3, 2.5e-4] {
        let d = run(fmu(), &[], &drill, Pass::Derivatives, Couple::Inertia, h, 5.0).unwrap();
        assert!(d.counts[2] >= 5, "stops happen: {:?}", d.counts);
        for pass in [Pass::Values, Pass::Velocities] {
            let v = run(fmu(), &[], &drill, pass, Couple::Inertia, h, 5.0).unwrap();
            eprintln!(
                "h = {h}: (activations, turns, returns) derivatives {:?}, {pass:?} {:?}",
                d.counts, v.counts
            );
            for i in 0..3 {
                let (a, b) = (d.counts[i] as f64, v.counts[i] as f64);
                assert!(
                    (a - b).abs() <= 0.25 * a + 2.0,
                    "h = {h}, {pass:?}: {:?} against {:?}",
                    d.counts,
                    v.counts
                );
            }
        }
    }
}

/// Repro 4: above a BHA element of 1 t (lighter than the tool's lower part, M_b = 11.1 t),
/// explicit coupling with T_top and F_top diverges within a fraction of a second; with the
/// interface inertia added to the element's own it runs 5 s at 1e-3 s, bounded.
#[test]
fn a_light_bha_couples_stably_with_the_interface_inertia() {
    let drill = Drill::new(1e3, 1.5);
    let textbook = run(fmu(), &[], &drill, Pass::Derivatives, Couple::Textbook, 1e-3, 5.0);
    assert!(textbook.is_err(), "the textbook coupling above 1 t should diverge");
    let tr = run(fmu(), &[], &drill, Pass::Derivatives, Couple::Inertia, 1e-3, 5.0).unwrap();
    let max = tr.omega_b.iter().cloned().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(max < 10.0 * drill.omega_td, "bounded bit speed: {max}");
}

/// The split T_top = T_top0 + J_tt Phi_t'' + J_tu U_t'' and F_top = F_top0 + J_ut Phi_t'' +
/// J_uu U_t'' holds in every state: along Figure 7 (rest, compression, expansion), the outputs read
/// with several stated top accelerations are the affine function of them that T_top0, F_top0 and
/// J say (T_top0, F_top0 and J themselves do not move with the accelerations while the state holds).
#[test]
fn the_interface_inertia_is_the_sensitivity_of_the_loads_passed_up() {
    let host = Host::new(fmu(), "split", false);
    let loading = HarmonicLoading::paper();
    let h = 1e-3;
    let value = |s: &Signal| s.eval(0.0);
    host.init(
        0.0,
        None,
        &[("omega_t_start", std::f64::consts::PI)],
        &[0.0, 0.0, 8e4, 8e3],
    );
    let names = ["T_top", "F_top", "T_top0", "F_top0", "J_tt", "J_tu", "J_ut", "J_uu"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut seen = std::collections::BTreeSet::new();
    for k in 0..2000 {
        let t = k as f64 * h;
        let u = loading.inputs_at(t);
        let v = [u.Phi_t, u.U_t, u.W_b, u.T_b].map(|s| value(&s));
        assert_eq!(host.set_inputs(&v.map(|x| x[0])), OK);
        assert_eq!(host.set_derivatives(1, &v.map(|x| x[1])), OK);
        if k % 37 == 0 {
            let state = host.get_integer(&[vr("state")])[0];
            let s = host.get_state();
            let mut reads = Vec::new();
            for (a, b) in [(0.0, 0.0), (3.0, 0.0), (0.0, 0.4), (-2.0, -0.3)] {
                assert_eq!(host.set_state(s), OK);
                set_top_derivatives(&host, 2, [a, b]);
                if host.get_integer(&[vr("state")])[0] != state {
                    continue; // the acceleration changed the state: the split holds per state
                }
                reads.push(((a, b), host.get_real(&vrs)));
            }
            assert_eq!(host.set_state(s), OK);
            host.free_state(s);
            let base = &reads[0].1;
            for ((a, b), o) in &reads {
                let (t_top, f_top) = (base[2] + base[4] * a + base[5] * b, base[3] + base[6] * a + base[7] * b);
                let scale = base[2].abs() + base[3].abs() + 1.0;
                assert!(
                    (o[0] - t_top).abs() <= 1e-12 * scale,
                    "t = {t}, state {state}: T_top {} vs {t_top}",
                    o[0]
                );
                assert!(
                    (o[1] - f_top).abs() <= 1e-12 * scale,
                    "t = {t}, state {state}: F_top {} vs {f_top}",
                    o[1]
                );
                for i in 2..8 {
                    assert_eq!(o[i], base[i], "t = {t}: {} moved with the acceleration", names[i]);
                }
            }
            seen.insert(state);
        }
        assert_eq!(host.set_derivatives(2, &v.map(|x| x[2])), OK);
        assert_eq!(host.do_step(t, h), OK);
    }
    assert!(
        seen.contains(&0) && seen.contains(&1) && seen.contains(&3),
        "states checked: {seen:?}"
    );
}
