//! Invalid parameters, inputs and states are refused with the offending name and value.
#![allow(non_snake_case)]

use drillstring_model::params::MAX_N;
use drillstring_model::{DrillString, Inputs, Linear, PARAMETERS, ParamError, Params};

fn new_with(name: &str, value: f64) -> Result<DrillString, ParamError> {
    let mut p = Params::defaults();
    p.model = 2.0;
    p.set(name, value).unwrap();
    DrillString::new(&p, &Inputs::default(), 0.0)
}

fn assert_names(r: Result<DrillString, ParamError>, name: &str, value: f64) {
    let e = r.err().unwrap_or_else(|| panic!("{name} = {value} accepted"));
    assert_eq!(e.name, name, "{e}");
    assert!(e.value == value || (e.value.is_nan() && value.is_nan()), "{e}");
    assert!(e.to_string().contains(name), "{e}");
}

#[test]
fn defaults_are_valid_in_every_model_and_mode() {
    for model in [0.0, 1.0, 2.0] {
        for (top, hook) in [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)] {
            let mut p = Params::defaults();
            (p.model, p.top_mode, p.hook_mode, p.N) = (model, top, hook, 8.0);
            DrillString::new(&p, &Inputs::default(), 0.0).unwrap();
        }
    }
    // Every declared default lies in its declared range.
    for d in PARAMETERS {
        assert!(
            d.min.is_none_or(|m| d.start >= m) && d.max.is_none_or(|m| d.start <= m),
            "{}",
            d.name
        );
    }
}

#[test]
fn bad_parameters_are_named() {
    for (name, value) in [
        ("N", 0.0),
        ("N", 2.5),
        ("N", MAX_N + 1.0),
        ("model", 3.0),
        ("model", 0.5),
        ("top_mode", 2.0),
        ("hook_mode", -1.0),
        ("k_t", -1.0),
        ("k2", 0.0),
        ("J_b", 0.0),
        ("c_a", -1.0),
        ("E", -200e9),
        ("rho", f64::NAN),
        ("L_pipe", -1.0),
        ("ID_pipe", 0.2),
        ("zeta_t", -0.1),
        ("g", f64::INFINITY),
    ] {
        assert_names(new_with(name, value), name, value);
    }
    // N = 1 with both sections of non-zero length.
    assert_names(new_with("N", 1.0), "N", 1.0);
    // Products that overflow: named by the parameter that carries them.
    assert_names(new_with("OD_pipe", 1e100), "OD_pipe", 1e100);
    assert_names(new_with("rho", 1e308), "rho", 1e308);
}

#[test]
fn an_indefinite_interface_inertia_is_named() {
    let p = Params::defaults(); // model 0: J_b = 471.9698, m_a = 3e4
    for (J, name, value) in [
        ([-500.0, 0.0, 0.0, 0.0], "J_tt", -500.0),
        ([0.0, 0.0, 0.0, -3e4], "J_uu", -3e4),
        ([0.0, 4e3, 4e3, 0.0], "J_tu", 4e3),
        ([0.0, 1.0, 2e7, 0.0], "J_ut", 2e7),
        // A positive determinant, but not a positive kinetic energy: the symmetric part
        // ((J_tu + J_ut) / 2)^2 = 2.5e17 exceeds J_b m_a = 1.4e7.
        ([0.0, 1.0, -1e9, 0.0], "J_ut", -1e9),
        ([f64::NAN, 0.0, 0.0, 0.0], "J_tt", f64::NAN),
    ] {
        let u = Inputs {
            J,
            ..Default::default()
        };
        assert_names(DrillString::new(&p, &u, 0.0), name, value);
        let mut s = DrillString::new(&p, &Inputs::default(), 0.0).unwrap();
        let e = s.step(&u, 0.01).unwrap_err();
        assert!(e.contains(name), "{e}");
    }
    // Just positive definite is accepted: J_tu J_ut slightly below the diagonal product.
    let ok = Inputs {
        J: [0.0, 3.7e3, 3.8e3, 0.0],
        ..Default::default()
    };
    assert!(3.7e3 * 3.8e3 < p.J_b * p.m_a);
    DrillString::new(&p, &ok, 0.0).unwrap().step(&ok, 0.01).unwrap();
    // The activated tool's J with Table 2 (docs/coupling.md): not symmetric, accepted.
    let tool = Inputs {
        J: [27.3, -337.0, -495.0, 6110.0],
        ..Default::default()
    };
    DrillString::new(&p, &tool, 0.0).unwrap().step(&tool, 0.01).unwrap();
}

#[test]
fn bad_steps_inputs_and_states_are_refused() {
    let p = Params::defaults();
    let u = Inputs::default();
    let mut s = DrillString::new(&p, &u, 0.0).unwrap();
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(s.step(&u, h).unwrap_err().contains("h = "));
    }
    let bad = Inputs {
        T_top0: Linear {
            value: 0.0,
            rate: f64::NAN,
        },
        ..u
    };
    assert!(s.step(&bad, 0.1).unwrap_err().contains("T_top0"));
    assert_names(DrillString::new(&p, &bad, 0.0), "T_top0", f64::NAN);
    let x = s.state().to_vec();
    assert!(DrillString::with_state(&p, &x[1..]).unwrap_err().contains("need"));
    let mut y = x.clone();
    y[2] = f64::INFINITY;
    assert!(
        DrillString::with_state(&p, &y)
            .unwrap_err()
            .contains("state variable 2")
    );
    let mut q = p;
    q.k_t = -1.0;
    assert!(DrillString::with_state(&q, &x).unwrap_err().contains("k_t"));
    assert_eq!(DrillString::natural_frequencies(&q), (vec![], vec![]));
}
