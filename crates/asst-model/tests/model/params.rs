//! Table 2, the derived constants of Sections 2-3 against a hand computation, and the validation
//! of meaningless parameter sets.

use crate::common::{hand, table2_by_hand};
use asst_model::*;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn table2_defaults_are_the_papers() {
    let p = Params::table2();
    assert_eq!(p, table2_by_hand());
    assert_eq!(Params::default(), p);
    assert_eq!(p.g, 9.81);
    for name in Params::NAMES {
        let v = p.get(name).expect("every listed name is known");
        let mut q = p;
        q.set(name, v * 2.0 + 1.0).expect("settable");
        assert_eq!(q.get(name), Some(v * 2.0 + 1.0), "{name}");
    }
    assert_eq!(p.get("nonsense"), None);
    assert_eq!(Params::table2().set("nonsense", 1.0), None);
}

/// Section 2 and Eqs (1), (4), (8), (9), (13) with the numbers of Table 2:
///
/// ```text
/// alpha  = r_s tan(theta) = 0.081 tan(pi/4)                      = 0.081 m
/// phi_mu = atan(0.19)                                            = 0.187761946513593415... rad
/// r_i    = 0.081 tan(pi/4 - atan 0.19) = 0.081 (1 - 0.19)/(1 + 0.19)
///        = 0.06561 / 1.19                                        = 0.055134453781512605... m
/// M_eq   = M_b alpha r_i + I_b = 1.11e4 * 0.081 * 0.06561/1.19 + 60.8
///        = 49.571387394957983... + 60.8                          = 110.37138739495798... kg m^2
/// k      = K_b alpha r_i = 9.5e5 * 0.081 * 0.06561/1.19          = 4242.5962184873950... N m/rad
/// T_a    = r_i (P + M_b g) = 0.06561/1.19 * (1e5 + 1.11e4 * 9.81)
///        = 0.06561/1.19 * 208891                                 = 11517.091184873950... N m
/// omega_n = sqrt(k / M_eq)                                       = 6.1999416096395966... rad/s
/// ```
///
/// (tan(pi/4 - phi) = (1 - tan phi)/(1 + tan phi); the decimals were worked out in 30-digit
/// arithmetic.)
#[test]
fn derived_constants_match_hand_computation() {
    let d = Params::table2().validate().expect("Table 2 is valid");
    let r_i_exact = 0.081 * (1.0 - 0.19) / (1.0 + 0.19);
    assert!(rel(d.alpha, 0.081) < 2e-16, "alpha = {}", d.alpha);
    assert!(rel(d.phi_mu, 0.187_761_946_513_593_42) < 1e-15, "phi_mu = {}", d.phi_mu);
    assert!(rel(d.r_i, 0.055_134_453_781_512_605) < 1e-15, "r_i = {}", d.r_i);
    assert!(rel(d.r_i, r_i_exact) < 1e-15);
    assert!(rel(d.M_eq, 110.371_387_394_957_98) < 1e-15, "M_eq = {}", d.M_eq);
    assert!(rel(d.M_eq, 1.11e4 * 0.081 * r_i_exact + 60.8) < 1e-15);
    assert!(rel(d.k, 4_242.596_218_487_395) < 1e-15, "k = {}", d.k);
    assert!(rel(d.T_a, 11_517.091_184_873_95) < 1e-15, "T_a = {}", d.T_a);
    assert!(rel(d.T_a, r_i_exact * 208_891.0) < 1e-15);
    assert_eq!(d.c, 0.0, "Table 2 has D_b = 0");
    assert_eq!(d.zeta, 0.0);
    assert!(rel(d.omega_n, 6.199_941_609_639_597) < 1e-15, "omega_n = {}", d.omega_n);
}

#[test]
fn derived_constants_follow_the_formulas_for_other_sets() {
    let mut p = Params::table2();
    p.D_b = 3.0e4;
    p.theta = 0.9;
    p.mu = 0.3;
    p.r_s = 0.1;
    p.K_b = 2.0e6;
    p.P = 7.0e4;
    let d = p.validate().expect("valid");
    let h = hand(&p);
    for (name, got, want) in [
        ("alpha", d.alpha, h.alpha),
        ("phi_mu", d.phi_mu, h.phi_mu),
        ("r_i", d.r_i, h.r_i),
        ("M_eq", d.M_eq, h.M_eq),
        ("c", d.c, h.c),
        ("k", d.k, h.k),
        ("T_a", d.T_a, h.T_a),
        ("omega_n", d.omega_n, h.omega_n),
        ("zeta", d.zeta, h.c / (2.0 * (h.k * h.M_eq).sqrt())),
    ] {
        assert!(rel(got, want) < 1e-14, "{name}: {got} vs {want}");
    }
}

/// Every meaningless value is refused with a [`ParamError`] naming the parameter and its value.
#[test]
fn every_invalid_parameter_is_named() {
    let phi_mu = 0.19f64.atan();
    let mut cases: Vec<(&str, f64)> = Vec::new();
    for name in ["M_b", "I_b", "K_b", "r_s"] {
        cases.extend([(name, 0.0), (name, -0.0), (name, -1.0), (name, -1e300)]);
    }
    for name in ["D_b", "P", "mu"] {
        cases.extend([(name, -1e-300), (name, -1.0)]);
    }
    cases.extend([
        ("theta", phi_mu),
        ("theta", phi_mu - 1e-12),
        ("theta", 0.0),
        ("theta", -FRAC_PI_4),
        ("theta", FRAC_PI_2),
        ("theta", FRAC_PI_2 + 1e-9),
        ("theta", 3.0),
    ]);
    for name in Params::NAMES {
        cases.extend([(name, f64::NAN), (name, f64::INFINITY), (name, f64::NEG_INFINITY)]);
    }
    for (name, value) in cases {
        let mut p = Params::table2();
        p.set(name, value).unwrap();
        let err = p.validate().expect_err(&format!("{name} = {value} must be refused"));
        assert_eq!(err.name, name, "{name} = {value}: error names {}", err.name);
        assert!(
            err.value == value || (value.is_nan() && err.value.is_nan()),
            "{name} = {value}: error carries {}",
            err.value
        );
        let msg = err.to_string();
        assert!(msg.contains(name), "message {msg:?} must name {name}");
        assert!(!err.allowed.is_empty(), "{name}: the allowed range is stated");
        // The tool refuses the same set, without a panic.
        let inputs = HarmonicLoading::paper().inputs_at(0.0);
        let e = Tool::new(p, 0.0, inputs).expect_err("Tool::new refuses it too");
        assert_eq!(e.name, name);
    }
}

/// theta must lie above atan(mu): raising mu past tan(theta) makes theta invalid.
#[test]
fn mu_too_large_for_theta_names_theta() {
    let mut p = Params::table2();
    p.mu = 1.0; // atan(1) = pi/4 = theta: r_i would be 0
    let err = p.validate().expect_err("r_i = 0 is meaningless");
    assert_eq!(err.name, "theta");
    p.mu = 2.0;
    assert_eq!(p.validate().expect_err("r_i < 0").name, "theta");
}

/// Boundary values that are meaningful are accepted and give finite, positive constants.
#[test]
fn meaningful_boundaries_are_accepted() {
    let phi_mu = 0.19f64.atan();
    let sets: Vec<(&str, f64)> = vec![
        ("D_b", 0.0),
        ("P", 0.0),
        ("mu", 0.0),
        ("theta", phi_mu + 1e-6),
        ("theta", FRAC_PI_2 - 1e-6),
        ("M_b", 1e-9),
        ("I_b", 1e-9),
        ("K_b", 1e-9),
        ("r_s", 1e-9),
        ("D_b", 1e9),
        ("K_b", 1e12),
    ];
    for (name, value) in sets {
        let mut p = Params::table2();
        p.set(name, value).unwrap();
        let d = p
            .validate()
            .unwrap_or_else(|e| panic!("{name} = {value} is meaningful: {e}"));
        for (what, v) in [
            ("alpha", d.alpha),
            ("r_i", d.r_i),
            ("M_eq", d.M_eq),
            ("k", d.k),
            ("omega_n", d.omega_n),
        ] {
            assert!(v.is_finite() && v > 0.0, "{name} = {value}: {what} = {v}");
        }
        for (what, v) in [("c", d.c), ("T_a", d.T_a), ("zeta", d.zeta), ("phi_mu", d.phi_mu)] {
            assert!(v.is_finite() && v >= 0.0, "{name} = {value}: {what} = {v}");
        }
    }
}

/// Finite but absurd magnitudes never yield NaN or infinite constants: either finite constants
/// or a named error.
#[test]
fn extreme_magnitudes_never_give_nan() {
    for name in Params::NAMES {
        for value in [1e300, f64::MAX, 1e-300, f64::MIN_POSITIVE, 5e-324] {
            let mut p = Params::table2();
            p.set(name, value).unwrap();
            match p.validate() {
                Ok(d) => {
                    for v in [d.alpha, d.phi_mu, d.r_i, d.M_eq, d.c, d.k, d.T_a, d.omega_n, d.zeta] {
                        assert!(v.is_finite(), "{name} = {value} gives a non-finite constant: {d:?}");
                    }
                }
                Err(e) => {
                    assert!(Params::NAMES.contains(&e.name), "{name} = {value}: {e}");
                    assert!(!e.to_string().is_empty());
                }
            }
        }
    }
}

/// A natural frequency above MAX_OMEGA_N would make every step cost ~1/omega_n of work (the
/// solver brackets events on cells of 1/16 of the free period): such a set is refused by name.
#[test]
fn a_natural_frequency_beyond_the_bound_is_refused() {
    let mut p = asst_model::Params::table2();
    p.M_b = 1e-6;
    p.I_b = 1e-6;
    p.K_b = 1e12;
    let e = p.validate().expect_err("omega_n = 6.7e7 rad/s must be refused");
    assert_eq!(e.name, "K_b");
    assert_eq!(e.value, 1e12);
    assert!(e.to_string().contains("natural frequency"), "{e}");
    // Figure 9's stiff spring stays far inside the bound.
    let mut p = asst_model::Params::table2();
    p.K_b = 9.5e6;
    assert!(p.validate().unwrap().omega_n < asst_model::MAX_OMEGA_N);
}

/// A finite but absurd value whose derived constant overflows is refused under its own name, not
/// under another parameter of the same product.
#[test]
fn an_overflowing_derived_constant_names_its_cause() {
    for (name, value) in [("M_b", 1e308), ("r_s", 1e200), ("K_b", 1e308)] {
        let mut p = asst_model::Params::table2();
        p.set(name, value).unwrap();
        let e = p
            .validate()
            .expect_err("an overflowing derived constant must be refused");
        assert_eq!((e.name, e.value), (name, value), "{e}");
    }
}
