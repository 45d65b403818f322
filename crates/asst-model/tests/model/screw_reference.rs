//! Self-checks of the screw-model reference solver (`crates/asst-model/tests/model/common/screw_reference.rs`) against
//! closed forms, before it judges the model. Nothing here uses the model crate: the reference is
//! included on its own, so that these checks build whatever state `asst_model::Params` is in.
//!
//! 1. mu = 0: the screw model (friction_model 1) and the paper's (0) are the same motion.
//! 2. Constant loads: activation from rest iff T0 > r_c (P + M_b g - W0).
//! 3. Constant loads, D_b = 0: x = (G/k)(1 - cos w_n t) to the first turn at pi / w_n, then a
//!    stick (G_e(x_turn) >= 0) or an expansion x = X_e + (x_turn - X_e) cos(w_e t) and its turn.
//! 4. Bounces at the return stop (e_return = 0.5) from an initial slide: each bounce against the
//!    exact chain of harmonic flights, the accumulation point against the chain's sum and (K_b
//!    tiny) against the bouncing-ball formula, q = e for the paper's model.
//! 5. The end stop: impact at x(t) = x_max, riding it (e_stroke = 0), riding then slipping back
//!    into expansion at once, and a Zeno sequence at the end stop (e_stroke = 0.5).
//! 6. The paper's loading: Eq (9) with the law in force between events (central differences), the
//!    stick band during sticks, and the activation and slip instants against asin closed forms.

#![allow(non_snake_case)]

use crate::common::screw_reference;

use screw_reference::*;
use std::f64::consts::PI;

/// L = P + M_b g - W0: the load term of G at x = v = 0 under constant loads.
fn load_term(p: &ScrewParams, w0: f64) -> f64 {
    p.P + p.M_b * p.g - w0
}

fn kinds(r: &ScrewReference) -> Vec<RefKind> {
    r.events.iter().map(|e| e.kind).collect()
}

fn grid(t_end: f64, n: usize) -> Vec<f64> {
    (1..=n).map(|i| t_end * i as f64 / n as f64).collect()
}

/// Check 1: mu = 0: r_c = r_e = alpha, both models are the same motion: the same events (the screw
/// model may record flanks, which change nothing when both laws are equal) and the same samples.
#[test]
fn mu_zero_screw_and_paper_models_agree() {
    let mut cases = Vec::new();
    for p_pre in [7e4, 5e4, 3e4] {
        cases.push((p_pre, 0.0, 0.0, 0.0, ScrewLoading::paper()));
    }
    // An end stop with restitution at both stops (Zeno sequences at either stop).
    cases.push((3e4, 0.02, 0.5, 0.5, ScrewLoading::paper()));
    // A torque that reverses: N changes sign (flanks under the screw model).
    cases.push((
        3e4,
        0.0,
        0.0,
        0.3,
        ScrewLoading {
            T1: 1.5e4,
            ..ScrewLoading::paper()
        },
    ));
    for (p_pre, stroke, e_s, e_r, load) in cases {
        let mut p = ScrewParams::table2_screw();
        p.mu = 0.0;
        p.P = p_pre;
        p.stroke = stroke;
        p.e_stroke = e_s;
        p.e_return = e_r;
        let times = grid(5.0, 5000);
        let mut a = ScrewReference::new(p, load);
        a.run(5.0, &times);
        let mut b = ScrewReference::new(ScrewParams { screw: false, ..p }, load);
        b.run(5.0, &times);
        let ea: Vec<_> = a.events.iter().filter(|e| e.kind != RefKind::Flank).collect();
        let eb: Vec<_> = b.events.iter().collect();
        assert_eq!(ea.len(), eb.len(), "P = {p_pre}: {:?}\nvs {:?}", kinds(&a), kinds(&b));
        // Without flanks the two runs take the same steps and agree to the bit; a flank ends a
        // step of the screw run early, which changes the rounding only.
        let tol = if a.count(RefKind::Flank) == 0 { 0.0 } else { 1e-12 };
        let mut worst_event = 0.0f64;
        for (x, y) in ea.iter().zip(&eb) {
            assert_eq!(x.kind, y.kind);
            worst_event = worst_event.max((x.t - y.t).abs());
            assert!((x.t - y.t).abs() <= tol, "{x:?} vs {y:?}");
            assert!(
                (x.x - y.x).abs() <= tol && (x.v - y.v).abs() <= tol * 10.0,
                "{x:?} vs {y:?}"
            );
        }
        let worst = a
            .samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| {
                assert_eq!(x.state, y.state, "t = {}", x.t);
                (x.x - y.x).abs().max((x.v - y.v).abs())
            })
            .fold(0.0, f64::max);
        assert!(worst <= tol, "P = {p_pre}: samples differ by {worst:e}");
        eprintln!(
            "mu = 0, P = {p_pre}, stroke {stroke}, e {e_s}/{e_r}: {} events ({} flanks in the screw run), worst event time difference {worst_event:e} s, worst sample difference {worst:e}",
            eb.len(),
            a.count(RefKind::Flank)
        );
        assert!(!eb.is_empty());
    }
}

/// Check 2: Constant loads, D_b = 0, screw model: activation from rest iff G_c(0) = T0 - r_c L > 0.
#[test]
fn activation_threshold_is_r_c_times_the_load() {
    for p_pre in [1e5, 3e4, 0.0] {
        let mut p = ScrewParams::table2_screw();
        p.P = p_pre;
        let d = Derived::new(&p);
        let thr = d.r[C] * load_term(&p, 8e4);
        // Threshold relative margins 1e-9 and 1e-12 on either side.
        for rel in [1e-9, 1e-12] {
            let below = ScrewLoading::constant(8e4, thr * (1.0 - rel));
            let mut r = ScrewReference::new(p, below);
            r.run(10.0, &grid(10.0, 100));
            assert!(r.events.is_empty(), "below: {:?}", r.events);
            assert!(r.samples.iter().all(|s| s.state == REST && s.x == 0.0 && s.v == 0.0));
            let above = ScrewLoading::constant(8e4, thr * (1.0 + rel));
            let mut r = ScrewReference::new(p, above);
            r.run(1e-3, &[]);
            assert_eq!(
                r.events.first().map(|e| (e.t, e.kind)),
                Some((0.0, RefKind::Activation))
            );
            // G_e > G_c: the screw model activates under r_c, the harder law.
            assert!(r.drive(E, 0.0, 0.0, 0.0) > r.drive(C, 0.0, 0.0, 0.0));
        }
        eprintln!("P = {p_pre}: activation threshold T0 = r_c L = {thr:.6} N m");
    }
}

/// x = (G/k)(1 - cos w t) from rest under constant G, D_b = 0, and the sample errors of `r`.
fn check_cosine(r: &ScrewReference, law: usize, t0: f64, t1: f64, x0: f64, center: f64) -> f64 {
    let w = r.d.omega_n(law);
    let mut worst = 0.0f64;
    for s in r.samples.iter().filter(|s| s.t > t0 && s.t < t1) {
        let tau = s.t - t0;
        let x = center + (x0 - center) * (w * tau).cos();
        let v = -(x0 - center) * w * (w * tau).sin();
        let scale = (x0 - center).abs();
        worst = worst.max((s.x - x).abs() / scale).max((s.v - v).abs() / (scale * w));
    }
    worst
}

/// 3a. mu = 0.19 (r_c / r_e = 2.15 > 2): the first turn always sticks under constant loads.
#[test]
fn constant_loads_turn_into_a_stick() {
    let p = ScrewParams::table2_screw();
    let d = Derived::new(&p);
    let l = load_term(&p, 8e4);
    let load = ScrewLoading::constant(8e4, 2e4);
    let g = 2e4 - d.r[C] * l;
    let (k, w) = (d.k[C], d.omega_n(C));
    let t_turn = PI / w;
    let t_end = 10.0 * t_turn;
    let times = grid(t_end, 2000);
    let mut r = ScrewReference::new(p, load);
    r.run(t_end, &times);
    assert_eq!(kinds(&r), [RefKind::Activation, RefKind::Stick], "{:?}", r.events);
    let st = r.events[1];
    let x_turn = 2.0 * g / k;
    eprintln!(
        "stick: turn at {} vs pi / w_n = {t_turn} ({:.1e} s), x {} vs 2G/k = {x_turn} ({:.1e} rel), G_e(x_turn) = {:.1} N m",
        st.t,
        st.t - t_turn,
        st.x,
        (st.x - x_turn) / x_turn,
        r.drive(E, st.t, st.x, 0.0)
    );
    assert!((st.t - t_turn).abs() <= 1e-13, "{} vs {t_turn}", st.t);
    assert!((st.x - x_turn).abs() <= 1e-14 * x_turn);
    assert!(r.drive(E, st.t, st.x, 0.0) >= 0.0 && r.drive(C, st.t, st.x, 0.0) <= 0.0);
    let worst = check_cosine(&r, C, 0.0, t_turn, 0.0, g / k);
    eprintln!("stick: compression samples within {worst:.1e} of the cosine");
    assert!(worst <= 2e-14, "{worst:e}");
    for s in r.samples.iter().filter(|s| s.t > st.t) {
        assert_eq!((s.state, s.x, s.v), (HELD, st.x, 0.0), "t = {}", s.t);
    }
}

/// 3b. mu = 0.1, P = 0 (r_c / r_e = 1.49 < 2): the first turn is a reversal into expansion,
/// x = X_e + (x_turn - X_e) cos(w_e tau) with X_e = G_e(0) / k_e, whose turn at pi / w_e sticks
/// (x_2 = 2 X_e - x_turn lies in the stick band).
#[test]
fn constant_loads_turn_into_expansion_and_stick() {
    let mut p = ScrewParams::table2_screw();
    p.mu = 0.1;
    p.P = 0.0;
    let d = Derived::new(&p);
    let l = load_term(&p, 8e4);
    let load = ScrewLoading::constant(8e4, 8e3);
    let (gc, ge) = (8e3 - d.r[C] * l, 8e3 - d.r[E] * l);
    let (xc, xe) = (gc / d.k[C], ge / d.k[E]);
    let (wc, we) = (d.omega_n(C), d.omega_n(E));
    let (t1, x1) = (PI / wc, 2.0 * xc);
    let (t2, x2) = (t1 + PI / we, 2.0 * xe - 2.0 * xc);
    assert!(x1 > xe && x2 > xc, "the case: X_c {xc} X_e {xe}");
    let t_end = t2 + 5.0;
    let times = grid(t_end, 4000);
    let mut r = ScrewReference::new(p, load);
    r.run(t_end, &times);
    assert_eq!(
        kinds(&r),
        [RefKind::Activation, RefKind::Turn, RefKind::Stick],
        "{:?}",
        r.events
    );
    let (e1, e2) = (r.events[1], r.events[2]);
    assert_eq!((e1.from, e1.to), (COMPRESSION, EXPANSION));
    eprintln!(
        "expansion: turn {:.1e} s, {:.1e} rel; stick {:.1e} s, {:.1e} rel; G_e(x_turn) = {:.1} N m",
        e1.t - t1,
        (e1.x - x1) / x1,
        e2.t - t2,
        (e2.x - x2) / x2,
        r.drive(E, e1.t, e1.x, 0.0)
    );
    assert!((e1.t - t1).abs() <= 1e-13 && (e1.x - x1).abs() <= 1e-14 * x1);
    assert!((e2.t - t2).abs() <= 1e-13 && (e2.x - x2).abs() <= 1e-13 * x2);
    let w1 = check_cosine(&r, C, 0.0, t1, 0.0, xc);
    let w2 = check_cosine(&r, E, t1, t2, x1, xe);
    eprintln!("expansion: compression samples within {w1:.1e}, expansion samples within {w2:.1e}");
    assert!(w1 <= 2e-14 && w2 <= 2e-14, "{w1:e} {w2:e}");
    for s in r.samples.iter().filter(|s| s.t > e2.t) {
        assert_eq!((s.state, s.x, s.v), (HELD, e2.x, 0.0));
    }
}

/// One exact flight off a stop under constant loads and D_b = 0: away from the stop with speed
/// v0, against a centre of the away law at distance d_a behind the stop (frequency w_a), then
/// back from rest against the back law's centre at distance d_b beyond the stop (w_b). Returns
/// (flight time, impact speed), with cancellation-free formulas.
fn exact_flight(v0: f64, d_a: f64, w_a: f64, d_b: f64, w_b: f64) -> (f64, f64) {
    let u = v0 / w_a;
    let amp = (d_a * d_a + u * u).sqrt();
    // Turn: w_a tau_1 = atan2(v0 / w_a, d_a); distance travelled delta = amp - d_a.
    let tau1 = u.atan2(d_a) / w_a;
    let delta = u * u / (amp + d_a);
    // Back: x measured from the back centre starts at d_b + delta, reaches d_b.
    let sq = (delta * (2.0 * d_b + delta)).sqrt();
    let tau2 = sq.atan2(d_b) / w_b;
    (tau1 + tau2, w_b * sq)
}

/// The exact chain of bounce times from a first impact-free flight (the initial slide), until
/// the flights are below 1e-30 s; and the sum (the accumulation point).
fn exact_chain(t_first: f64, v_first: f64, e: f64, d_a: f64, w_a: f64, d_b: f64, w_b: f64) -> (Vec<f64>, f64) {
    let mut times = vec![t_first];
    let mut t = t_first;
    let mut v = e * v_first;
    loop {
        let (tau, vi) = exact_flight(v, d_a, w_a, d_b, w_b);
        t += tau;
        if tau < 1e-30 {
            return (times, t);
        }
        times.push(t);
        v = e * vi;
    }
}

/// Check 4: Bounces at the return stop under constant loads below activation, from an initial slide
/// (x0 = 0, v0 > 0): each bounce time against the exact harmonic chain, the accumulation point
/// against the chain's sum; with K_b tiny also against the bouncing-ball formula with
/// a_c = G_c / M_c, a_e = G_e / M_e (q = e sqrt(a_e / a_c), q = e for the paper's model).
#[test]
fn bounces_at_the_return_stop_match_the_harmonic_chain() {
    for (screw, k_b) in [(true, 9.5e5), (true, 1.0), (false, 9.5e5), (false, 1.0)] {
        let mut p = ScrewParams::table2_screw();
        p.screw = screw;
        p.K_b = k_b;
        p.e_return = 0.5;
        let d = Derived::new(&p);
        let l = load_term(&p, 8e4);
        let t0 = 5e3;
        let load = ScrewLoading::constant(8e4, t0);
        let (fc, fe) = (t0 - d.r[C] * l, t0 - d.r[E] * l);
        assert!(fc < 0.0 && fe < 0.0);
        let v0 = 0.1;
        let mut r = ScrewReference::with_initial(p, load, 0.0, v0);
        r.run(1.0, &[]);
        let k = kinds(&r);
        let nb = r.count(RefKind::Bounce);
        assert_eq!(k.len(), nb + 1 + r.count(RefKind::Turn), "{k:?}");
        assert_eq!(*k.last().unwrap(), RefKind::Return);
        assert_eq!(r.zeno.len(), 1);
        assert_eq!(r.state(), REST);
        let z = r.zeno[0];
        // Away: compression under r_c, centre X_c = F_c / k_c < 0 behind the stop; back: expansion
        // under r_e, centre X_e = F_e / k_e < 0 beyond it.
        let (d_a, d_b) = (-fc / d.k[C], -fe / d.k[E]);
        let (w_a, w_b) = (d.omega_n(C), d.omega_n(E));
        let (tf, vf) = exact_flight(v0, d_a, w_a, d_b, w_b);
        let (chain, t_inf) = exact_chain(tf, vf, 0.5, d_a, w_a, d_b, w_b);
        let bounces: Vec<&RefEvent> = r.events.iter().filter(|e| e.kind == RefKind::Bounce).collect();
        let mut worst = 0.0f64;
        for (i, b) in bounces.iter().enumerate() {
            worst = worst.max((b.t - chain[i]).abs());
        }
        let dt_inf = z.t_inf - t_inf;
        // Uniformly decelerated flights (the bouncing ball).
        let (a_c, a_e) = (fc / d.m[C], fe / d.m[E]);
        let q = 0.5 * (a_e / a_c).sqrt();
        let tau0 = v0 * (1.0 / a_c.abs() + 1.0 / (a_c * a_e).sqrt());
        let t_ball = tau0 / (1.0 - q);
        eprintln!(
            "screw {screw}, K_b {k_b}: {nb} bounces, worst bounce time {worst:.1e} s, accumulation {} vs chain {t_inf} ({dt_inf:.1e} s), ball formula {t_ball} ({:.1e} rel), q {} vs {q} (ball)",
            z.t_inf,
            (z.t_inf - t_ball) / t_ball,
            z.q
        );
        assert!(worst <= 1e-14, "{worst:e}");
        assert!(dt_inf.abs() <= 1e-14, "{dt_inf:e}");
        assert!((z.q - q).abs() <= 1e-6 * q);
        if !screw {
            assert_eq!(q, 0.5, "paper model: q = e");
        }
        if k_b == 1.0 {
            assert!(
                (z.t_inf - t_ball).abs() <= 1e-9 * t_ball,
                "ball: {} vs {t_ball}",
                z.t_inf
            );
        }
        // The impact speeds and the bounce count: the tail after the last bounce is below the
        // Zeno threshold, the one before it was not.
        assert!(z.t_inf - z.t_last < ZENO_TAIL);
    }
}

/// 5a. Compression under constant loads into an end stop at x_max < 2G/k: the impact at
/// (G/k)(1 - cos w t) = x_max with speed (G/k) w sin(w t), then riding (e_stroke = 0) with the
/// torque in the stick band: held for good. Once coasting into the stop (x_max > G/k), once
/// pushed against it (x_max < G/k).
#[test]
fn end_stop_impact_and_ride() {
    for x_max in [0.6, 0.3] {
        let mut p = ScrewParams::table2_screw();
        let d0 = Derived::new(&p);
        p.stroke = x_max * d0.alpha;
        let d = Derived::new(&p);
        assert!((d.x_max - x_max).abs() <= 1e-15);
        let l = load_term(&p, 8e4);
        let load = ScrewLoading::constant(8e4, 2e4);
        let g = 2e4 - d.r[C] * l;
        let (k, w) = (d.k[C], d.omega_n(C));
        let u = d.x_max * k / g;
        assert!(u < 2.0);
        let t_hit = (u * (2.0 - u)).sqrt().atan2(1.0 - u) / w;
        let v_hit = g / k * w * (u * (2.0 - u)).sqrt();
        let times = grid(5.0, 1000);
        let mut r = ScrewReference::new(p, load);
        r.run(5.0, &times);
        assert_eq!(kinds(&r), [RefKind::Activation, RefKind::StrokeEnd], "{:?}", r.events);
        let e = r.events[1];
        eprintln!(
            "end stop x_max {x_max}: impact {:.1e} s, speed {:.1e} rel",
            e.t - t_hit,
            (e.v - v_hit) / v_hit
        );
        assert!((e.t - t_hit).abs() <= 1e-13 && (e.v - v_hit).abs() <= 1e-13 * v_hit);
        assert_eq!((e.from, e.to, e.x), (COMPRESSION, HELD, d.x_max));
        for s in r.samples.iter().filter(|s| s.t > e.t) {
            assert_eq!((s.state, s.x, s.v), (HELD, d.x_max, 0.0));
        }
    }
}

/// 5b. mu = 0.1, P = 0: the stop at X_e < x_max < 2 X_c is met with both drives negative: a
/// plastic impact, a slip into expansion at the same instant, the expansion
/// x = X_e + (x_max - X_e) cos(w_e tau) and a stick at its turn.
#[test]
fn end_stop_ride_slips_back_at_once() {
    let mut p = ScrewParams::table2_screw();
    p.mu = 0.1;
    p.P = 0.0;
    let x_max = 1.25;
    p.stroke = x_max * Derived::new(&p).alpha;
    let d = Derived::new(&p);
    let l = load_term(&p, 8e4);
    let load = ScrewLoading::constant(8e4, 8e3);
    let (gc, ge) = (8e3 - d.r[C] * l, 8e3 - d.r[E] * l);
    let (xc, xe) = (gc / d.k[C], ge / d.k[E]);
    assert!(xe < d.x_max && d.x_max < 2.0 * xc);
    let (wc, we) = (d.omega_n(C), d.omega_n(E));
    let u = d.x_max / xc;
    let t_hit = (u * (2.0 - u)).sqrt().atan2(1.0 - u) / wc;
    let (t2, x2) = (t_hit + PI / we, 2.0 * xe - d.x_max);
    let times = grid(t2 + 1.0, 4000);
    let mut r = ScrewReference::new(p, load);
    r.run(t2 + 1.0, &times);
    assert_eq!(
        kinds(&r),
        [RefKind::Activation, RefKind::StrokeEnd, RefKind::Slip, RefKind::Stick],
        "{:?}",
        r.events
    );
    let (hit, slip, stick) = (r.events[1], r.events[2], r.events[3]);
    assert_eq!(hit.t, slip.t);
    assert_eq!((slip.from, slip.to), (HELD, EXPANSION));
    eprintln!(
        "ride and slip: impact {:.1e} s, stick {:.1e} s ({:.1e} rel)",
        hit.t - t_hit,
        stick.t - t2,
        (stick.x - x2) / x2
    );
    assert!((hit.t - t_hit).abs() <= 1e-13);
    assert!((stick.t - t2).abs() <= 1e-13 && (stick.x - x2).abs() <= 1e-13 * x2);
    let worst = check_cosine(&r, E, hit.t, stick.t, d.x_max, xe);
    assert!(worst <= 2e-14, "{worst:e}");
}

/// 5c. A Zeno sequence at the end stop (e_stroke = 0.5, x_max < X_c: pushed against it): the
/// first impact by the cosine, each bounce against the exact harmonic chain (away under r_e,
/// back under r_c), the closing `StrokeEnd` at the chain's sum, then riding.
#[test]
fn bounces_at_the_end_stop_match_the_harmonic_chain() {
    let mut p = ScrewParams::table2_screw();
    p.e_stroke = 0.5;
    let x_max = 0.3;
    p.stroke = x_max * Derived::new(&p).alpha;
    let d = Derived::new(&p);
    let l = load_term(&p, 8e4);
    let load = ScrewLoading::constant(8e4, 2e4);
    let (fc, fe) = (2e4 - d.r[C] * l, 2e4 - d.r[E] * l);
    let (xc, xe) = (fc / d.k[C], fe / d.k[E]);
    let (wc, we) = (d.omega_n(C), d.omega_n(E));
    let u = d.x_max / xc;
    let t_hit = (u * (2.0 - u)).sqrt().atan2(1.0 - u) / wc;
    let v_hit = xc * wc * (u * (2.0 - u)).sqrt();
    let mut r = ScrewReference::new(p, load);
    let times = grid(2.0, 400);
    r.run(2.0, &times);
    let ends: Vec<&RefEvent> = r.events.iter().filter(|e| e.kind == RefKind::StrokeEnd).collect();
    let k = kinds(&r);
    assert_eq!(k[0], RefKind::Activation);
    assert_eq!(k.len(), 1 + ends.len() + r.count(RefKind::Turn), "{k:?}");
    assert_eq!(r.zeno.len(), 1);
    let z = r.zeno[0];
    // Away: expansion under r_e from x_max, centre X_e > x_max; back: r_c, centre X_c > x_max.
    let (chain, t_inf) = exact_chain(t_hit, v_hit, 0.5, xe - d.x_max, we, xc - d.x_max, wc);
    let mut worst = 0.0f64;
    for (i, e) in ends[..ends.len() - 1].iter().enumerate() {
        worst = worst.max((e.t - chain[i]).abs());
    }
    let last = ends[ends.len() - 1];
    eprintln!(
        "end-stop Zeno: {} impacts, worst {worst:.1e} s, accumulation {:.1e} s vs the chain, q {}",
        ends.len() - 1,
        last.t - t_inf,
        z.q
    );
    assert!(worst <= 1e-14 && (last.t - t_inf).abs() <= 1e-14);
    assert_eq!((last.to, last.v, last.x), (HELD, 0.0, d.x_max));
    assert!(
        r.samples
            .iter()
            .filter(|s| s.t > last.t)
            .all(|s| s.state == HELD && s.x == d.x_max)
    );
}

/// Check 6: The paper's loading under the screw model (P = 3e4, mu = 0.19 and 0.1): between events the
/// samples satisfy M_r x'' = G_r with the law the sliding rule gives (central differences), the
/// torque lies in the stick band while held, and each activation or slip happens where
/// G_c(t, x, 0) = A + B sin(w t) or G_e = 0 by the closed form (asin).
#[test]
fn paper_loading_obeys_the_laws_and_the_held_roots() {
    for mu in [0.19, 0.1] {
        let mut p = ScrewParams::table2_screw();
        p.P = 3e4;
        p.mu = mu;
        let load = ScrewLoading::paper();
        let dt = 1e-4;
        let t_end = 3.0;
        let times: Vec<f64> = (1..=(t_end / dt) as usize).map(|i| i as f64 * dt).collect();
        let mut r = ScrewReference::new(p, load);
        r.run(t_end, &times);
        let d = r.d;
        let s = &r.samples;
        let mut worst = 0.0f64;
        let mut held = 0;
        for i in 1..s.len() - 1 {
            if r.events.iter().any(|e| (e.t - s[i].t).abs() < 2.5 * dt) {
                continue;
            }
            if s[i].state == HELD {
                held += 1;
                let (gc, ge) = (r.drive(C, s[i].t, s[i].x, 0.0), r.drive(E, s[i].t, s[i].x, 0.0));
                assert!(
                    gc.min(ge) <= 0.0 && gc.max(ge) >= 0.0,
                    "t = {}: not in the band",
                    s[i].t
                );
                continue;
            }
            if s[i].state == REST || s[i - 1].state != s[i].state || s[i + 1].state != s[i].state {
                continue;
            }
            let sgn = if s[i].state == COMPRESSION { 1.0 } else { -1.0 };
            let law = if sgn * r.n_ind(s[i].t, s[i].x, s[i].v) > 0.0 {
                C
            } else {
                E
            };
            let acc = (s[i + 1].v - s[i - 1].v) / (2.0 * dt);
            let res = d.m[law] * acc - r.drive(law, s[i].t, s[i].x, s[i].v);
            worst = worst.max(res.abs() / 1e4);
        }
        eprintln!(
            "paper loading mu {mu}: {:?}\n  residual {worst:.1e} (of 1e4 N m), {held} held samples",
            r.events.iter().map(|e| (e.t, e.kind)).collect::<Vec<_>>()
        );
        assert!(worst < 1e-6, "{worst:e}");
        // Activations and slips: a root of G_c or G_e at fixed x, A + B sin(w t) = 0.
        let mut worst_root = 0.0f64;
        // (Not the level-triggered activation at t = 0, nor a slip at the instant of another
        // event: those are not roots.)
        let mut roots = 0;
        for (i, e) in r.events.iter().enumerate() {
            if !matches!(e.kind, RefKind::Activation | RefKind::Slip | RefKind::Reactivation)
                || e.t == 0.0
                || (i > 0 && r.events[i - 1].t == e.t)
            {
                continue;
            }
            roots += 1;
            let law = if e.to == COMPRESSION { C } else { E };
            let l = p.P + p.K_b * d.alpha * e.x + p.M_b * p.g - load.W0;
            let (a, b) = (load.T0 - d.r[law] * l, load.T1 + d.r[law] * load.W1);
            // sin(w t) = -a / b with the sign of the crossing: up for compression.
            let s0 = (-a / b).asin();
            let period = 2.0 * PI / load.w;
            let n = (e.t / period).floor();
            let cands = [s0, PI - s0, s0 + 2.0 * PI, PI - s0 + 2.0 * PI];
            let t = cands
                .iter()
                .map(|c| (n * 2.0 * PI + c) / load.w)
                .min_by(|x, y| (x - e.t).abs().total_cmp(&(y - e.t).abs()))
                .unwrap();
            worst_root = worst_root.max((t - e.t).abs());
        }
        eprintln!("  {roots} activation and slip instants within {worst_root:.1e} s of asin");
        assert!(worst_root <= 1e-12, "{worst_root:e}");
    }
}

/// What the reference sees under the paper's loading with the screw model at P = 1e5, 5e4, 3e4
/// N (mu = 0.19) over 10 s: printed for the record, with what is certain by the threshold
/// asserted (at 1e5 N: max_t G_c(t, 0, 0) < 0, never activated).
#[test]
fn paper_loading_pre_load_survey() {
    for p_pre in [1e5, 5e4, 3e4] {
        let mut p = ScrewParams::table2_screw();
        p.P = p_pre;
        let load = ScrewLoading::paper();
        let d = Derived::new(&p);
        let a = load.T0 - d.r[C] * load_term(&p, load.W0);
        let b = load.T1 + d.r[C] * load.W1;
        let mut r = ScrewReference::new(p, load);
        r.run(10.0, &[]);
        let count = |k| r.count(k);
        eprintln!(
            "P = {p_pre}: max G_c(t, 0, 0) = {:.1} N m; {} events: activation {} turn {} stick {} slip {} return {} reactivation {} flank {}; max dPhi {:.4} rad",
            a + b,
            r.events.len(),
            count(RefKind::Activation),
            count(RefKind::Turn),
            count(RefKind::Stick),
            count(RefKind::Slip),
            count(RefKind::Return),
            count(RefKind::Reactivation),
            count(RefKind::Flank),
            r.events.iter().map(|e| e.x).fold(0.0, f64::max)
        );
        for e in r.events.iter().take(12) {
            eprintln!(
                "    {:.12} {:?} {} -> {} x {:.6e} v {:.6e}",
                e.t, e.kind, e.from, e.to, e.x, e.v
            );
        }
        if a + b < 0.0 {
            assert!(r.events.is_empty());
        } else {
            assert!(count(RefKind::Activation) >= 1);
        }
    }
}

/// 6b. A torque that reverses (T_1 = 1.5e4 N m, T_b down to -7e3 N m), screw model, mu = 0.1:
/// N = I_b L0 + M_b alpha T0 changes sign while expanding. Each `Flank` is a root of N, where
/// both laws give the same acceleration (x'' = -L0 / (M_b alpha), the spline carries no load),
/// and between events the samples follow the law of the sliding rule.
#[test]
fn flanks_are_roots_of_the_spline_load() {
    let p = ScrewParams {
        P: 3e4,
        mu: 0.1,
        ..ScrewParams::table2_screw()
    };
    let load = ScrewLoading {
        T1: 1.5e4,
        ..ScrewLoading::paper()
    };
    let dt = 1e-4;
    let t_end = 3.0;
    let times: Vec<f64> = (1..=(t_end / dt) as usize).map(|i| i as f64 * dt).collect();
    let mut r = ScrewReference::new(p, load);
    r.run(t_end, &times);
    let d = r.d;
    let flanks: Vec<&RefEvent> = r.events.iter().filter(|e| e.kind == RefKind::Flank).collect();
    assert!(flanks.len() >= 2, "{:?}", r.events);
    assert_eq!(r.onset_conflicts, 0);
    let mut worst_n = 0.0f64;
    let mut worst_acc = 0.0f64;
    for e in &flanks {
        let l0 = r.l0(e.t, e.x, e.v);
        let scale = p.I_b * l0.abs() + p.M_b * d.alpha * r.t_b(e.t).abs();
        worst_n = worst_n.max(r.n_ind(e.t, e.x, e.v).abs() / scale);
        let (ac, ae) = (r.drive(C, e.t, e.x, e.v) / d.m[C], r.drive(E, e.t, e.x, e.v) / d.m[E]);
        let a0 = -l0 / (p.M_b * d.alpha);
        worst_acc = worst_acc.max((ac - a0).abs().max((ae - a0).abs()) / a0.abs());
    }
    let s = &r.samples;
    let mut worst = 0.0f64;
    for i in 1..s.len() - 1 {
        if r.events.iter().any(|e| (e.t - s[i].t).abs() < 2.5 * dt)
            || !matches!(s[i].state, COMPRESSION | EXPANSION)
            || s[i - 1].state != s[i].state
            || s[i + 1].state != s[i].state
        {
            continue;
        }
        let sgn = if s[i].state == COMPRESSION { 1.0 } else { -1.0 };
        let law = if sgn * r.n_ind(s[i].t, s[i].x, s[i].v) > 0.0 {
            C
        } else {
            E
        };
        let acc = (s[i + 1].v - s[i - 1].v) / (2.0 * dt);
        worst = worst.max((d.m[law] * acc - r.drive(law, s[i].t, s[i].x, s[i].v)).abs() / 1e4);
    }
    eprintln!(
        "flanks: {} in 3 s, |N| at them {worst_n:.1e} of its terms, accelerations of the two laws {worst_acc:.1e} apart (relative), residual of the sliding law {worst:.1e} (of 1e4 N m)",
        flanks.len()
    );
    assert!(worst_n <= 1e-12 && worst_acc <= 1e-9, "{worst_n:e} {worst_acc:e}");
    assert!(worst < 1e-5, "{worst:e}");
}

/// 4b. The Zeno summation does not depend on where it starts: under the paper's (time-varying)
/// loading, with the end stop at 0.02 m and e_stroke = e_return = 0.5 (the tool runs into the end
/// stop and bounces to rest there; with T_1 = 1.2e4 N m it later also bounces to rest at the
/// return stop), the accumulation points found with the tail thresholds 1e-9, 1e-11, 1e-13 and
/// 1e-15 s agree. The threshold 1e-9 s cuts the sequences 7 to 16 bounces earlier than 1e-15 s.
#[test]
fn zeno_accumulation_does_not_depend_on_the_threshold() {
    for (t1, mu) in [(1e3, 0.19), (1.2e4, 0.1)] {
        let p = ScrewParams {
            P: 3e4,
            mu,
            stroke: 0.02,
            e_stroke: 0.5,
            e_return: 0.5,
            ..ScrewParams::table2_screw()
        };
        let load = ScrewLoading {
            T1: t1,
            ..ScrewLoading::paper()
        };
        let runs: Vec<ScrewReference> = [1e-9, 1e-11, 1e-13, 1e-15]
            .iter()
            .map(|&th| {
                let mut r = ScrewReference::new(p, load);
                r.zeno_threshold = th;
                r.run(2.0, &[]);
                r
            })
            .collect();
        let base = &runs[2];
        assert!(!base.zeno.is_empty());
        let mut worst = 0.0f64;
        for r in &runs {
            assert_eq!(r.zeno.len(), base.zeno.len());
            for (a, b) in r.zeno.iter().zip(&base.zeno) {
                worst = worst.max((a.t_inf - b.t_inf).abs());
            }
        }
        eprintln!(
            "T_1 = {t1}: {} Zeno sequences, {} / {} bounces in the first at thresholds 1e-9 / 1e-15 s, accumulation points within {worst:.1e} s",
            base.zeno.len(),
            runs[0].zeno[0].bounces,
            runs[3].zeno[0].bounces
        );
        assert!(worst <= 1e-14, "{worst:e}");
    }
}
