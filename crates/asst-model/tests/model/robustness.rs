//! Never a panic, never a NaN: meaningful but extreme parameter sets run to the end
//! with finite outputs, and meaningless calls are refused with an error.

use crate::common::{paper_params, run_stepped};
use asst_model::*;

fn all_finite(o: &Outputs) -> bool {
    [
        o.t,
        o.Phi_t,
        o.U_t,
        o.W_b,
        o.T_b,
        o.Phi_b,
        o.U_b,
        o.omega_b,
        o.v_b,
        o.dPhi,
        o.dU,
        o.dPhi_dot,
        o.dU_dot,
        o.dPhi_ddot,
        o.T_e,
        o.T_i,
        o.T_a,
        o.T_top,
        o.F_top,
    ]
    .iter()
    .all(|v| v.is_finite())
}

#[test]
fn extreme_but_valid_parameters_run_to_the_end() {
    let sets: Vec<(&str, f64)> = vec![
        ("K_b", 1e10),                                 // omega_n ~ 640 rad/s: many short sub-cycles
        ("K_b", 1e2),                                  // a very soft spring
        ("D_b", 1e8),                                  // strongly over-damped
        ("D_b", 3.0686e5),                             // near critical damping
        ("P", 0.0),                                    // no pre-load
        ("P", 1e7),                                    // never activates
        ("mu", 0.0),                                   // no friction
        ("theta", 0.1882),                             // just above atan(mu): r_i tiny
        ("theta", std::f64::consts::FRAC_PI_2 - 1e-4), // just below pi/2: alpha huge
        ("I_b", 1e-6),                                 // almost no inertia
        ("M_b", 1e-3),                                 // almost no mass
    ];
    let loading = HarmonicLoading::paper();
    for (name, value) in sets {
        let mut p = paper_params("figure7");
        p.set(name, value).unwrap();
        p.validate()
            .unwrap_or_else(|e| panic!("{name} = {value} is meaningful: {e}"));
        let run = run_stepped(p, &loading, 2.0, 0.01);
        for o in &run.samples {
            assert!(
                all_finite(o),
                "{name} = {value}: non-finite output at t = {}: {o:?}",
                o.t
            );
            assert!(o.dPhi >= 0.0, "{name} = {value}: dPhi = {} at {}", o.dPhi, o.t);
        }
        for w in run.events.windows(2) {
            assert!(w[0].t <= w[1].t && w[1].t.is_finite());
        }
        eprintln!("{name} = {value}: {} events in 2 s", run.events.len());
    }
}

#[test]
fn meaningless_calls_are_refused() {
    let loading = HarmonicLoading::paper();
    let mut tool = Tool::new(paper_params("figure7"), 0.0, loading.inputs_at(0.0)).unwrap();
    tool.advance_to(0.5).unwrap();
    for t in [0.5, 0.4, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(tool.advance_to(t).is_err(), "advance_to({t}) from 0.5 must be refused");
    }
    for h in [0.0, -1e-3, f64::NAN] {
        assert!(tool.advance(h).is_err(), "advance({h})");
    }
    let mut bad = loading.inputs_at(0.5);
    bad.W_b.c[0] = f64::NAN;
    assert!(tool.set_inputs(bad, false).is_err());
    let mut bad = loading.inputs_at(0.5);
    bad.Phi_t.harmonic.omega = f64::INFINITY;
    assert!(tool.set_inputs(bad, true).is_err());
    // The tool is untouched by the refused calls.
    assert_eq!(tool.time(), 0.5);
    assert!(all_finite(&tool.outputs()));
    tool.advance_to(1.0).unwrap();
    let fresh = crate::common::tool_at(paper_params("figure7"), &loading, 1.0);
    let (a, b) = (tool.outputs(), fresh.outputs());
    assert!((a.dPhi - b.dPhi).abs() <= 1e-12 && a.state == b.state);
}
