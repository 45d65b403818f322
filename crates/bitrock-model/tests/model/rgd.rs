#![allow(non_snake_case)]
//! Law 1 (Richard, Germay & Detournay 2007) in steady drilling, off bottom, over long runs and
//! under backward rotation, against closed forms with the Aarsnes numbers.

use bitrock_model::surface::MAX_POINTS;
use bitrock_model::{Bit, BitRock, Params};
use std::f64::consts::PI;

fn rgd() -> Params {
    let mut p = Params::defaults();
    p.law = 1.0;
    p
}

/// The bit turning at Omega and descending at V from (Phi_0, U_0) at t = 0.
fn steady(Omega: f64, V: f64, t: f64) -> Bit {
    Bit {
        Phi: 0.25 + Omega * t,
        omega: Omega,
        U: 3.0 + V * t,
        v: V,
    }
}

/// W_b and T_b of the source at depth of cut d with the Aarsnes numbers (a 0.108, zeta 0.6,
/// eps 60 MPa, sigma 60 MPa, l 11 mm, mu 0.6, gamma 1) and s = tanh(w / 0.1).
fn closed(d: f64, w: f64) -> (f64, f64) {
    let (a, zeta, eps, sigma, l, mu, gamma) = (0.108, 0.6, 60e6, 60e6, 11e-3, 0.6, 1.0);
    (
        a * zeta * eps * d + a * l * sigma,
        (0.5 * a * a * eps * d + 0.5 * mu * gamma * a * a * l * sigma) * (w / 0.1_f64).tanh(),
    )
}

fn close(x: f64, y: f64, rel: f64) -> bool {
    (x - y).abs() <= rel * y.abs().max(1e-300)
}

#[test]
fn defaults_of_law_1() {
    let p = rgd();
    assert_eq!(
        (p.a, p.zeta, p.epsilon, p.sigma, p.l, p.mu, p.gamma, p.n_blades),
        (0.108, 0.6, 60e6, 60e6, 11e-3, 0.6, 1.0, 4.0)
    );
    // d0 = 2 pi V_0 / Omega_0 with V_0 = 30 m/h, Omega_0 = 30 rpm: 1/60 m per revolution.
    assert!((p.d0 - 1.0_f64 / 60.0).abs() < 1e-16);
    let W_f = 0.108 * 11e-3 * 60e6;
    assert!((W_f - 71280.0_f64).abs() < 1e-8);
}

#[test]
fn steady_drilling_closed_form_after_the_first_blade_pitch() {
    let p = rgd();
    let (Omega, V) = (2.0, 0.01);
    let d_ss = 2.0 * PI * V / Omega;
    let pitch = PI / 2.0;
    let mut r = BitRock::new(&p, 0.0, steady(Omega, V, 0.0)).unwrap();
    // At the start: the initial helix gives d0.
    assert!(close(r.loads(0.0, &steady(Omega, V, 0.0)).d, p.d0, 1e-12));
    let h = 1e-3;
    let mut worst: f64 = 0.0;
    for k in 1..=20_000 {
        let t = k as f64 * h;
        let b = steady(Omega, V, t);
        let l = r.loads(t, &b);
        // d0 + n t (V - d0 Omega / 2 pi) during the first pitch (the helix), then 2 pi V / Omega.
        let d = if Omega * t < pitch {
            p.d0 + 4.0 * t * (V - p.d0 * Omega / (2.0 * PI))
        } else {
            d_ss
        };
        worst = worst.max((l.d - d).abs() / d);
        let (W, T) = closed(d, Omega);
        assert!(
            close(l.W_b, W, 1e-11) && close(l.T_b, T, 1e-11),
            "t {t}: {l:?} vs {W} {T}"
        );
        // A query between communication points (pure): the same closed form.
        if Omega * t > pitch {
            let m = r.loads(t + 0.37 * h, &steady(Omega, V, t + 0.37 * h));
            assert!(close(m.d, d_ss, 1e-11));
        }
        r.accept(t, &b);
    }
    println!("steady drilling: d_ss = {d_ss:.6e} m, worst relative error of d {worst:.2e}");
    assert!(worst < 1e-11);
    // d_ss itself: W_b = 0.108*0.6*60e6*d + 71280, T_b amplitude = 0.5*0.108^2*60e6*d + 2309.472.
    let l = r.loads(20.0, &steady(Omega, V, 20.0));
    assert!(close(l.W_b, 3.888e6 * d_ss + 71280.0, 1e-11));
    assert!(close(l.T_b, (349920.0 * d_ss + 2309.472) * (20.0_f64).tanh(), 1e-11));
}

#[test]
fn depth_of_cut_is_independent_of_the_sampling_for_linear_motion() {
    let p = rgd();
    let (Omega, V) = (PI, 30.0 / 3600.0);
    let d_ss = 2.0 * PI * V / Omega;
    let mut worst: f64 = 0.0;
    for steps in [
        vec![1e-4],
        vec![1e-3],
        vec![3.7e-3],
        vec![0.2],
        vec![0.8],
        vec![1e-3, 7e-3, 2e-4, 0.05, 3e-3],
    ] {
        let mut r = BitRock::new(&p, 0.0, steady(Omega, V, 0.0)).unwrap();
        let mut t = 0.0;
        let mut k = 0;
        while t < 5.0 {
            t += steps[k % steps.len()];
            k += 1;
            let b = steady(Omega, V, t);
            if Omega * t > PI / 2.0 {
                let d = r.loads(t, &b).d;
                worst = worst.max((d - d_ss).abs() / d_ss);
            }
            r.accept(t, &b);
        }
        // Also the final value after the run.
        assert!(
            close(r.loads(t, &steady(Omega, V, t)).d, d_ss, 1e-11),
            "steps {steps:?}"
        );
    }
    println!("sampling independence: d_ss {d_ss:.6e}, worst relative deviation {worst:.2e}");
    assert!(worst < 1e-11);
}

#[test]
fn off_bottom_gives_zero_and_the_rock_keeps_its_profile() {
    let p = rgd();
    let (Omega, V) = (2.0, 0.01);
    let mut r = BitRock::new(&p, 0.0, steady(Omega, V, 0.0)).unwrap();
    let h = 1e-3;
    let mut t = 0.0;
    while t < 3.0 {
        t += h;
        r.accept(t, &steady(Omega, V, t));
    }
    // Lift by 5 cm and keep turning for two revolutions: no load, no cut.
    let t_lift = t;
    let lifted = |t: f64| Bit {
        U: steady(Omega, V, t_lift).U - 0.05,
        ..steady(Omega, V, t)
    };
    while t < t_lift + 2.0 * 2.0 * PI / Omega {
        t += h;
        let l = r.loads(t, &lifted(t));
        assert_eq!((l.W_b, l.T_b), (0.0, 0.0));
        assert!(l.d < 0.0);
        r.accept(t, &lifted(t));
    }
    // Back down to 1 mm below the depth at the lift: the rock surface under the next blade is
    // the profile cut in the last pitch before the lift (a sawtooth of period 2 pi / n in angle).
    let pitch = PI / 2.0;
    let Phi_L = steady(Omega, V, t_lift).Phi;
    let U_L = steady(Omega, V, t_lift).U;
    let x = pitch / 2.0;
    let phi_max = r.surface().unwrap().phi_max();
    // The first angle beyond Phi_max congruent to Phi_L - pitch + x (mid-tooth).
    let Phi = Phi_L + (((phi_max - Phi_L - x) / pitch).floor() + 1.0) * pitch + x;
    let b = Bit {
        Phi,
        omega: Omega,
        U: U_L + 1e-3,
        v: 0.0,
    };
    let S = 3.0 + V * (Phi_L - pitch + x - 0.25) / Omega;
    let l = r.loads(t, &b);
    // Only after the bit has turned past Phi_max is the query in the stored profile.
    assert!(Phi > r.surface().unwrap().phi_max() && Phi - pitch < r.surface().unwrap().phi_max());
    assert!(
        close(l.d, 4.0 * (U_L + 1e-3 - S), 1e-9),
        "{} vs {}",
        l.d,
        4.0 * (U_L + 1e-3 - S)
    );
    let (W, T) = closed(l.d, Omega);
    assert!(close(l.W_b, W, 1e-9) && close(l.T_b, T, 1e-9));
}

#[test]
fn history_stays_bounded() {
    let p = rgd();
    // 1e5 points of steady drilling at h = 1 ms, then 1e5 creeping points (tiny angle steps),
    // then 1e5 irregular ones.
    let mut r = BitRock::new(&p, 0.0, steady(3.0, 0.01, 0.0)).unwrap();
    let mut max_len = 0;
    let mut t = 0.0;
    let mut Phi = 0.0;
    let mut U = 0.0;
    let mut seed: u64 = 12345;
    for k in 0..300_000 {
        let dphi = match k / 100_000 {
            0 => 3e-3,
            1 => 1e-7,
            _ => {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
                if u < 0.2 { -1e-2 * u } else { 1e-4 * 10f64.powf(3.0 * u) }
            }
        };
        t += 1e-3;
        Phi += dphi;
        U += 1e-5 + dphi.max(0.0) * 1e-3;
        r.accept(
            t,
            &Bit {
                Phi,
                omega: dphi / 1e-3,
                U,
                v: 0.0,
            },
        );
        let s = r.surface().unwrap();
        max_len = max_len.max(s.len());
        assert!(s.len() <= MAX_POINTS);
    }
    println!("history: at most {max_len} points over 3e5 accepted points (bound {MAX_POINTS})");
    assert!(max_len <= MAX_POINTS);
    // The parts of such a state are accepted back.
    let (sc, hist) = r.parts();
    assert!(BitRock::from_parts(&p, &sc, &hist).is_ok());
}

#[test]
fn backward_rotation_cuts_nothing_and_keeps_the_depth_at_the_maximum_angle() {
    let p = rgd();
    let (Omega, V) = (2.0, 0.01);
    let d_ss = 2.0 * PI * V / Omega;
    let mut r = BitRock::new(&p, 0.0, steady(Omega, V, 0.0)).unwrap();
    let h = 1e-3;
    let mut t = 0.0;
    while t < 3.0 {
        t += h;
        r.accept(t, &steady(Omega, V, t));
    }
    let stop = steady(Omega, V, t);
    let before = r.parts();
    // Standing at Phi_max: the full steady depth of cut; T_b = 0 (s(0) = 0).
    let l = r.loads(t, &Bit { omega: 0.0, ..stop });
    assert!(close(l.d, d_ss, 1e-11));
    assert_eq!(l.T_b, 0.0);
    // Turning back by up to 3 revolutions at -1 rad/s, at the same depth: d stays d_ss, W_b
    // stays, T_b reverses; the stored profile does not change.
    let mut Phi = stop.Phi;
    for _ in 0..20_000 {
        Phi -= 1e-3;
        t += h;
        let b = Bit {
            Phi,
            omega: -1.0,
            ..stop
        };
        let l = r.loads(t, &b);
        let (W, T) = closed(d_ss, -1.0);
        assert!(close(l.d, d_ss, 1e-11) && close(l.W_b, W, 1e-11) && close(l.T_b, T, 1e-11));
        assert!(l.T_b < 0.0);
        r.accept(t, &b);
    }
    assert_eq!(r.parts(), before);
    // Pressed 1 mm deeper while backward: the rock ahead of the cutters at Phi_max responds.
    let l = r.loads(
        t,
        &Bit {
            Phi,
            omega: -1.0,
            U: stop.U + 1e-3,
            v: 0.0,
        },
    );
    assert!(close(l.d, d_ss + 4e-3, 1e-10));
    // Forward again: nothing new until the bit passes Phi_max, then cutting resumes from there.
    while Phi < stop.Phi {
        Phi += 2e-3;
        t += h;
        r.accept(
            t,
            &Bit {
                Phi: Phi.min(stop.Phi),
                omega: 2.0,
                ..stop
            },
        );
    }
    assert_eq!(r.parts(), before);
    let b = Bit {
        Phi: stop.Phi + 0.01,
        omega: 2.0,
        U: stop.U + 2e-4,
        v: 0.0,
    };
    // d = n [U - S(Phi - pitch)], S linear with slope V / Omega in angle.
    let want = 4.0 * (2e-4 + V / Omega * (PI / 2.0 - 0.01));
    assert!(close(r.loads(t, &b).d, want, 1e-9));
    r.accept(t, &b);
    assert_eq!(r.surface().unwrap().phi_max(), stop.Phi + 0.01);
}

#[test]
fn a_step_longer_than_a_blade_pitch_uses_the_chord() {
    let p = rgd();
    let (Omega, V) = (2.0, 0.01);
    let mut r = BitRock::new(&p, 0.0, steady(Omega, V, 0.0)).unwrap();
    r.accept(0.1, &steady(Omega, V, 0.1));
    // 2 s later: turned 4 rad > pi/2 since the last point; linear motion: still 2 pi V / Omega.
    let l = r.loads(2.1, &steady(Omega, V, 2.1));
    assert!(close(l.d, 2.0 * PI * V / Omega, 1e-12));
    let d = r.derivatives(2.1, &steady(Omega, V, 2.1));
    assert!(close(d.dW_b_dU, 0.108 * 0.6 * 60e6 * 2.0 * PI / 4.0, 1e-12));
}

#[test]
fn derivatives_against_finite_differences() {
    let p = rgd();
    let (Omega, V) = (2.0, 0.01);
    let mut r = BitRock::new(&p, 0.0, steady(Omega, V, 0.0)).unwrap();
    for k in 1..2000 {
        r.accept(k as f64 * 1e-3, &steady(Omega, V, k as f64 * 1e-3));
    }
    let t = 2.0005;
    for w in [-1.0, 0.0, 0.05, 2.0] {
        let b = Bit {
            omega: w,
            ..steady(Omega, V, t)
        };
        let d = r.derivatives(t, &b);
        let e = 1e-7;
        let f = |b: Bit| r.loads(t, &b);
        let dW_dU = (f(Bit { U: b.U + e, ..b }).W_b - f(Bit { U: b.U - e, ..b }).W_b) / (2.0 * e);
        let dT_dU = (f(Bit { U: b.U + e, ..b }).T_b - f(Bit { U: b.U - e, ..b }).T_b) / (2.0 * e);
        let dT_dw = (f(Bit { omega: w + e, ..b }).T_b - f(Bit { omega: w - e, ..b }).T_b) / (2.0 * e);
        assert!(close(d.dW_b_dU, dW_dU, 1e-6), "{d:?} {dW_dU}");
        assert!((d.dT_b_dU - dT_dU).abs() < 1e-6 * dT_dU.abs().max(1.0));
        // (at 2 rad/s the slope is 8e3 sech^2(20) ~ 1e-13: the difference quotient is rounding)
        assert!(
            (d.dT_b_domega - dT_dw).abs() < 1e-5 * dT_dw.abs() + 1e-4,
            "w {w}: {d:?} {dT_dw}"
        );
        // The angle: the blade meets the rock a pitch behind, dd/dPhi = -n S'(Phi - 2 pi / n).
        let dW_dPhi = (f(Bit { Phi: b.Phi + e, ..b }).W_b - f(Bit { Phi: b.Phi - e, ..b }).W_b) / (2.0 * e);
        let dT_dPhi = (f(Bit { Phi: b.Phi + e, ..b }).T_b - f(Bit { Phi: b.Phi - e, ..b }).T_b) / (2.0 * e);
        assert!(close(d.dW_b_dPhi, dW_dPhi, 1e-6), "{d:?} {dW_dPhi}");
        assert!(
            (d.dT_b_dPhi - dT_dPhi).abs() < 1e-6 * dT_dPhi.abs().max(1.0),
            "{d:?} {dT_dPhi}"
        );
        assert!(
            d.dW_b_dPhi < 0.0,
            "turning ahead over a surface that rises behind cuts less: {d:?}"
        );
        assert_eq!((d.dW_b_dv, d.dT_b_dv, d.dW_b_domega), (0.0, 0.0, 0.0));
        // dW_b/dU = a zeta eps n = 1.5552e7 N/m (the note's 1.6e7).
        assert!(close(d.dW_b_dU, 0.108 * 0.6 * 60e6 * 4.0, 1e-12));
    }
    let off = Bit {
        U: 0.0,
        ..steady(Omega, V, t)
    };
    let d_off = r.derivatives(t, &off);
    assert_eq!((d_off.dW_b_dU, d_off.dW_b_dPhi, d_off.dT_b_dPhi), (0.0, 0.0, 0.0));
}
