#![allow(non_snake_case)]
//! Law 0 (Navarro-López & Cortés 2007 bit friction under a rock-spring weight) against closed
//! forms written out here with the source's numbers, and the stability limit of the
//! regularization against a direct explicit simulation.

use bitrock_model::{Bit, BitRock, Params, min_omega_eps};

fn bit(Phi: f64, omega: f64, U: f64, v: f64) -> Bit {
    Bit { Phi, omega, U, v }
}

/// T_b of the source with its numbers: c_b = 50, R_b = 0.155575, mu_cb 0.5, mu_sb 0.8,
/// gamma_b 0.9, v_f 1, and s = tanh(w / eps).
fn t_b_closed(W: f64, w: f64, eps: f64) -> f64 {
    50.0 * w + W * 0.155575 * (0.5 + 0.3 * (-0.9 * w.abs()).exp()) * (w / eps).tanh()
}

#[test]
fn defaults_are_the_sources_values() {
    let p = Params::defaults();
    assert_eq!(p.law, 0.0);
    assert_eq!(
        (p.c_b, p.mu_cb, p.mu_sb, p.gamma_b, p.v_f, p.R_b),
        (50.0, 0.5, 0.8, 0.9, 1.0, 0.155575)
    );
    assert_eq!((p.W_ob, p.k_rock, p.c_rock), (5e4, 0.0, 0.0));
    assert_eq!(p.omega_eps, 0.1);
    assert!((p.rop - 30.0 / 3600.0).abs() < 1e-18);
    assert_eq!(Params::NAMES.len(), 21);
}

#[test]
fn constant_weight_and_closed_form_torque_at_several_speeds() {
    let p = Params::defaults();
    let b0 = bit(0.3, 0.0, 12.0, 0.0);
    let r = BitRock::new(&p, 5.0, b0).unwrap();
    for w in [
        -20.0, -3.0, -0.4, -0.05, -1e-3, 0.0, 1e-3, 0.05, 0.4, 1.0, 3.0, 4.34, 20.0,
    ] {
        for (t, U, v) in [(5.0, 12.0, 0.0), (60.0, 11.0, 1.0)] {
            let l = r.loads(t, &bit(7.0, w, U, v));
            assert_eq!(l.W_b, 5e4, "k_rock = c_rock = 0: constant W_ob");
            assert_eq!(l.d, 0.0);
            let want = t_b_closed(5e4, w, 0.1);
            assert!(
                (l.T_b - want).abs() <= 1e-12 * want.abs().max(1.0),
                "w {w}: {} vs {want}",
                l.T_b
            );
            // odd in omega
            let m = r.loads(t, &bit(7.0, -w, U, v));
            assert_eq!(m.T_b, -l.T_b);
        }
    }
}

#[test]
fn rock_spring_weight() {
    let mut p = Params::defaults();
    p.k_rock = 1e6;
    p.c_rock = 1e4;
    p.rop = 0.01;
    let r = BitRock::new(&p, 2.0, bit(0.0, 0.0, 0.3, 0.01)).unwrap();
    // At the start with v = rop: W_ob.
    assert_eq!(r.loads(2.0, &bit(0.0, 1.0, 0.3, 0.01)).W_b, 5e4);
    // 1 s later, 12 mm lower (2 mm into the rock that moved 10 mm), v = 0.011.
    let l = r.loads(3.0, &bit(5.0, 2.0, 0.312, 0.011));
    let W = 5e4 + 1e6 * 0.002 + 1e4 * 0.001;
    assert!((l.W_b - W).abs() < 1e-6, "{} vs {W}", l.W_b);
    assert!((l.T_b - t_b_closed(W, 2.0, 0.1)).abs() < 1e-9 * l.T_b);
    // Lifted 6 cm above the moving rock: off bottom, only the viscous term remains.
    let off = r.loads(3.0, &bit(5.0, 2.0, 0.25, 0.0));
    assert_eq!(off.W_b, 0.0);
    assert_eq!(off.T_b, 50.0 * 2.0);
}

#[test]
fn stribeck_limits_with_the_regularization_error_bounded() {
    // |T_b - c_b w - W R_b mu_lim| <= W R_b [|mu_b(w) - mu_lim| + mu_sb * 2 exp(-2|w|/eps)],
    // |mu_b(w) - mu_sb| <= (mu_sb - mu_cb) gamma_b |w| / v_f, |mu_b(w) - mu_cb| = 0.3 exp(-0.9|w|).
    let mut p = Params::defaults();
    p.omega_eps = 1e-4;
    let r = BitRock::new(&p, 0.0, bit(0.0, 0.0, 0.0, 0.0)).unwrap();
    let WR = 5e4 * 0.155575;
    let at = |w: f64| (r.loads(0.0, &bit(0.0, w, 0.0, 0.0)).T_b - 50.0 * w) / WR;
    for w in [2e-3_f64, 5e-3, 1e-2] {
        let bound = 0.3 * 0.9 * w + 0.8 * 2.0 * (-2.0 * w / 1e-4).exp();
        assert!((at(w) - 0.8).abs() <= bound, "0+: w {w}: {} (bound {bound})", at(w));
        assert!((at(-w) + 0.8).abs() <= bound);
    }
    assert!((at(2e-3) - 0.8).abs() < 6e-4);
    for w in [20.0_f64, 40.0, 80.0] {
        let bound = 0.3 * (-0.9 * w).exp() + 0.8 * 2.0 * (-2.0 * w / 1e-4).exp();
        // + rounding of T_b - c_b w (a few ulps of 50 w / (W R_b))
        assert!((at(w) - 0.5).abs() <= bound + 1e-14, "large w {w}: {}", at(w));
    }
    // Default eps = 0.1: the error of the regularized torque against the set-valued law, away
    // from 0, stays within W R_b mu_sb 2 exp(-2|w|/eps).
    let q = Params::defaults();
    let r = BitRock::new(&q, 0.0, bit(0.0, 0.0, 0.0, 0.0)).unwrap();
    for w in [0.2_f64, 0.5, 1.0, 2.0] {
        let exact = 50.0 * w + WR * (0.5 + 0.3 * (-0.9 * w).exp());
        let err = (r.loads(0.0, &bit(0.0, w, 0.0, 0.0)).T_b - exact).abs();
        let bound = WR * 0.8 * 2.0 * (-2.0 * w / 0.1).exp();
        assert!(err <= bound * (1.0 + 1e-9) + 1e-9, "w {w}: error {err}, bound {bound}");
    }
}

#[test]
fn torque_driven_equilibrium_of_the_research_note() {
    // Torque-driven 2-DOF pendulum at T_m = 6000 N m: 425 w + T_b(w) = 6000 (c_r = 425 on the
    // top, c_b = 50 in T_b): the note's closed form 475 w + 7778.75 (0.5 + 0.3 e^{-0.9 w}) = 6000
    // gives "4.34" rad/s; solved here by a fixed point, 4.3450 (the regularization error at
    // 4.3 rad/s is 2 e^{-87}).
    let r = BitRock::new(&Params::defaults(), 0.0, bit(0.0, 0.0, 0.0, 0.0)).unwrap();
    let f = |w: f64| 425.0 * w + r.loads(0.0, &bit(0.0, w, 0.0, 0.0)).T_b - 6000.0;
    let (mut lo, mut hi) = (1.0, 10.0);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        if f(m) > 0.0 { hi = m } else { lo = m }
    }
    let mut w = 4.0_f64;
    for _ in 0..200 {
        w = (6000.0 - 7778.75 * (0.5 + 0.3 * (-0.9 * w).exp())) / 475.0;
    }
    assert!((lo - w).abs() < 1e-9, "equilibrium {lo} vs closed form {w}");
    assert!((w - 4.345).abs() < 5e-4 && (lo - 4.34).abs() < 0.006);
}

#[test]
fn derivatives_against_finite_differences() {
    let mut p = Params::defaults();
    p.k_rock = 2e6;
    p.c_rock = 3e4;
    let r = BitRock::new(&p, 0.0, bit(0.0, 0.0, 1.0, p.rop)).unwrap();
    for w in [-2.0, -0.07, 0.0, 0.03, 0.1, 1.5] {
        let b = bit(1.0, w, 1.004, 0.012);
        let d = r.derivatives(1.0, &b);
        let h = 1e-6;
        let fd = |f: &dyn Fn(f64) -> Bit| (r.loads(1.0, &f(h)).T_b - r.loads(1.0, &f(-h)).T_b) / (2.0 * h);
        let dT_dw = fd(&|e| bit(1.0, w + e, 1.004, 0.012));
        assert!(
            (d.dT_b_domega - dT_dw).abs() < 1e-5 * dT_dw.abs().max(1.0),
            "w {w}: {d:?} {dT_dw}"
        );
        let W = |b: Bit| r.loads(1.0, &b).W_b;
        let dW_dU = (W(bit(1.0, w, 1.004 + h, 0.012)) - W(bit(1.0, w, 1.004 - h, 0.012))) / (2.0 * h);
        let dW_dv = (W(bit(1.0, w, 1.004, 0.012 + h)) - W(bit(1.0, w, 1.004, 0.012 - h))) / (2.0 * h);
        assert!((d.dW_b_dU - dW_dU).abs() < 1e-6 * dW_dU);
        assert!((d.dW_b_dv - dW_dv).abs() < 1e-6 * dW_dv);
        assert_eq!((r.dW_b_dU(1.0, &b), r.dW_b_dv(1.0, &b)), (2e6, 3e4));
        let dT_dU = fd(&|e| bit(1.0, w, 1.004 + e, 0.012));
        assert!((d.dT_b_dU - dT_dU).abs() < 1e-6 * dT_dU.abs().max(1.0));
        assert_eq!(r.dT_b_domega(1.0, &b), d.dT_b_domega);
        let dT_dv = fd(&|e| bit(1.0, w, 1.004, 0.012 + e));
        assert!((d.dT_b_dv - dT_dv).abs() < 1e-6 * dT_dv.abs().max(1.0), "{d:?} {dT_dv}");
        // Neither load follows the angle, nor the weight the speed.
        assert_eq!((d.dW_b_dPhi, d.dT_b_dPhi, d.dW_b_domega), (0.0, 0.0, 0.0));
        let dT_dPhi = fd(&|e| bit(1.0 + e, w, 1.004, 0.012));
        assert_eq!(dT_dPhi, 0.0);
    }
    // At 0 the slope is c_b + W R_b mu_sb / eps.
    let d0 = r.derivatives(0.0, &bit(0.0, 0.0, 1.0, p.rop)).dT_b_domega;
    assert!((d0 - (50.0 + 5e4 * 0.155575 * 0.8 / 0.1)).abs() < 1e-9 * d0);
}

/// Steps an inertia I driven by the law's torque only, explicitly (the torque of the step's
/// start held over the step), and returns |omega_N / omega_0|.
fn growth(p: &Params, inertia: f64, h: f64, steps: usize) -> f64 {
    let r = BitRock::new(p, 0.0, bit(0.0, 0.0, 0.0, 0.0)).unwrap();
    let w0 = 1e-4 * p.omega_eps;
    let mut w = w0;
    for _ in 0..steps {
        w -= h * r.loads(0.0, &bit(0.0, w, 0.0, 0.0)).T_b / inertia;
    }
    (w / w0).abs()
}

#[test]
fn stability_limit_against_explicit_simulation() {
    for inertia in [60.8, 471.97] {
        for h in [1e-3, 1e-4] {
            let mut p = Params::defaults();
            let lim = min_omega_eps(&p, 5e4, inertia, h);
            let want = h * 5e4 * 0.155575 * 0.8 / (2.0 * inertia - h * 50.0);
            assert!((lim - want).abs() < 1e-15 * want);
            p.omega_eps = 1.02 * lim;
            let above = growth(&p, inertia, h, 2000);
            p.omega_eps = 0.98 * lim;
            let below = growth(&p, inertia, h, 2000);
            println!("I {inertia} h {h}: limit {lim:.6e} rad/s, |w_N/w_0| above {above:.2e}, below {below:.2e}");
            assert!(above < 1e-10, "stable above the limit: {above}");
            assert!(below > 1e3, "unstable below the limit: {below}");
        }
    }
    // The default omega_eps = 0.1 is above the limit for the ASST's BHA at h = 1 ms.
    let p = Params::defaults();
    assert!(min_omega_eps(&p, 5e4, 60.8, 1e-3) < 0.6 * p.omega_eps);
    // A step too long for the viscous part alone: no omega_eps helps.
    assert_eq!(min_omega_eps(&p, 5e4, 1.0, 0.05), f64::INFINITY);
}
