#![allow(non_snake_case)]
//! Serialization round trip and the errors: each names the parameter (or the part) and the value.

use bitrock_model::surface::MAX_POINTS;
use bitrock_model::{Bit, BitRock, PARAMETERS, Params};

fn drill(p: &Params, steps: usize) -> (BitRock, f64) {
    let mut r = BitRock::new(
        p,
        0.5,
        Bit {
            Phi: 1.0,
            omega: 0.0,
            U: 2.0,
            v: 0.0,
        },
    )
    .unwrap();
    let mut t = 0.5;
    for k in 0..steps {
        t += 1e-3;
        let x = k as f64 * 1e-3;
        let b = Bit {
            Phi: 1.0 + 2.0 * x + 0.3 * (3.0 * x).sin(),
            omega: 2.0,
            U: 2.0 + 0.01 * x + 1e-4 * (7.0 * x).sin(),
            v: 0.01,
        };
        r.accept(t, &b);
    }
    (r, t)
}

#[test]
fn round_trip_is_exact_for_both_laws() {
    for law in [0.0, 1.0] {
        let mut p = Params::defaults();
        p.law = law;
        p.k_rock = 1e6;
        let (r, t) = drill(&p, 3000);
        let (sc, hist) = r.parts();
        assert_eq!(sc.len(), bitrock_model::N_SCALARS);
        assert_eq!(hist.is_empty(), law == 0.0);
        let mut q = BitRock::from_parts(&p, &sc, &hist).unwrap();
        assert_eq!(q.parts(), (sc.clone(), hist.clone()));
        let mut r = r;
        for k in 0..500 {
            let tk = t + k as f64 * 1e-3;
            let b = Bit {
                Phi: 7.0 + 1e-3 * k as f64,
                omega: 1.0,
                U: 2.03 + 1e-6 * k as f64,
                v: 1e-3,
            };
            let (lr, lq) = (r.loads(tk, &b), q.loads(tk, &b));
            assert_eq!(lr.W_b.to_bits(), lq.W_b.to_bits());
            assert_eq!(lr.T_b.to_bits(), lq.T_b.to_bits());
            assert_eq!(lr.d.to_bits(), lq.d.to_bits());
            r.accept(tk, &b);
            q.accept(tk, &b);
        }
        assert_eq!(r.parts(), q.parts());
    }
}

#[test]
fn every_non_finite_parameter_is_named() {
    for decl in PARAMETERS {
        for bad in [f64::NAN, f64::INFINITY] {
            let mut p = Params::defaults();
            p.set(decl.name, bad).unwrap();
            let e = BitRock::new(
                &p,
                0.0,
                Bit {
                    Phi: 0.0,
                    omega: 0.0,
                    U: 0.0,
                    v: 0.0,
                },
            )
            .unwrap_err();
            assert_eq!(e.name, decl.name);
            assert!(
                e.to_string().contains(decl.name) && e.to_string().contains(&format!("{bad}")),
                "{e}"
            );
        }
    }
}

#[test]
fn out_of_range_values_are_named_with_their_value() {
    let cases: &[(&str, f64)] = &[
        ("law", 0.5),
        ("law", 2.0),
        ("law", -1.0),
        ("n_blades", 2.5),
        ("n_blades", 0.0),
        ("n_blades", 1e4),
        ("omega_eps", 0.0),
        ("v_f", 0.0),
        ("R_b", -0.1),
        ("a", 0.0),
        ("zeta", 0.0),
        ("c_b", -1.0),
        ("W_ob", -1.0),
        ("k_rock", -1.0),
        ("c_rock", -1.0),
        ("rop", -1e-3),
        ("epsilon", -1.0),
        ("sigma", -1.0),
        ("l", -1e-3),
        ("mu", -0.1),
        ("gamma", -1.0),
        ("d0", -1e-3),
        ("mu_sb", 0.4),
        ("omega_eps", 1e-310),
    ];
    for &(name, value) in cases {
        let mut p = Params::defaults();
        p.set(name, value).unwrap();
        let e = p.validate().unwrap_err();
        assert_eq!((e.name, e.value), (name, value), "{e}");
        let msg = e.to_string();
        assert!(msg.contains(name) && msg.contains(&format!("{value}")), "{msg}");
        println!("{msg}");
    }
    // Overflowing products name their largest factor.
    let mut p = Params::defaults();
    p.a = 1e150;
    p.epsilon = 1e200;
    let e = p.validate().unwrap_err();
    assert_eq!((e.name, e.value), ("epsilon", 1e200), "{e}");
    // The declared ranges agree with the defaults.
    for decl in PARAMETERS {
        assert!(decl.min.is_none_or(|m| decl.start >= m) && decl.max.is_none_or(|m| decl.start <= m));
    }
    // A non-finite start is named too.
    let e = BitRock::new(
        &Params::defaults(),
        0.0,
        Bit {
            Phi: 0.0,
            omega: 0.0,
            U: f64::NAN,
            v: 0.0,
        },
    )
    .unwrap_err();
    assert_eq!(e.name, "U");
}

#[test]
fn from_parts_refuses_bad_states_with_a_message() {
    let mut p = Params::defaults();
    p.law = 1.0;
    let (r, _) = drill(&p, 3000);
    let (sc, hist) = r.parts();
    let refuse = |sc: &[f64], hist: &[(f64, f64)], word: &str| {
        let e = BitRock::from_parts(&p, sc, hist).unwrap_err();
        assert!(e.contains(word), "{e:?} should mention {word:?}");
        println!("{e}");
    };
    refuse(&sc[..2], &hist, "scalars");
    refuse(&[0.0, f64::NAN, 0.0], &hist, "Phi_0");
    refuse(&sc, &[], "empty");
    let mut h = hist.clone();
    h.swap(3, 4);
    refuse(&sc, &h, "unsorted");
    let mut h = hist.clone();
    h[5].1 = f64::INFINITY;
    refuse(&sc, &h, "not finite");
    // Unpruned: a point more than a pitch before the last one, not the first.
    let mut h = vec![(-10.0, 0.0), (-9.0, 0.0)];
    h.extend_from_slice(&hist);
    refuse(&sc, &h, "not pruned");
    let h: Vec<(f64, f64)> = (0..MAX_POINTS + 1).map(|k| (k as f64 * 1e-3, 0.0)).collect();
    refuse(&sc, &h, "more than");
    let h: Vec<(f64, f64)> = (0..10).map(|k| (k as f64 * 1e-6, 0.0)).collect();
    refuse(&sc, &h, "closer");
    // Law 0 keeps no history; invalid parameters are refused by name.
    let q = Params::defaults();
    let e = BitRock::from_parts(&q, &sc, &hist).unwrap_err();
    assert!(e.contains("law 0"), "{e}");
    let mut bad = p;
    bad.n_blades = 3.5;
    let e = BitRock::from_parts(&bad, &sc, &hist).unwrap_err();
    assert!(e.contains("n_blades") && e.contains("3.5"), "{e}");
}
