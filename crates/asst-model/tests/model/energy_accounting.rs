//! The energy accounting (`energy` = 1): the tallies the tool integrates close the
//! work-energy balance W_top + W_bit + W_g = dE_stored + D_friction + D_damper + D_impact to
//! rounding at every step, the work of gravity agrees with its exact value M_b g (U_b - U_b(0)),
//! and the spline dissipates at every instant with the screw model but does work in compression
//! with the paper's (r_i < alpha).

use crate::common::{paper_params, run_stepped, table2_by_hand};
use asst_model::*;

struct Balance {
    /// The largest |residual| over the run, relative to the largest term.
    worst: f64,
    /// The most negative step increment of D_friction, relative to the largest term.
    min_friction_step: f64,
    last: Outputs,
}

fn balance(mut p: Params, loading: &HarmonicLoading, t_end: f64) -> Balance {
    p.energy = 1.0;
    let run = run_stepped(p, loading, t_end, 1e-3);
    let u_b0 = run.samples[0].U_b;
    let (mut worst, mut min_step, mut scale) = (0.0f64, 0.0f64, 1.0f64);
    let mut previous = 0.0;
    for o in &run.samples {
        let e = &o.energy;
        scale = [
            e.W_top,
            e.W_bit,
            e.W_g,
            o.dE_stored,
            e.D_friction,
            e.D_damper,
            e.D_impact,
        ]
        .iter()
        .fold(scale, |m, v| m.max(v.abs()));
        let residual = e.W_top + e.W_bit + e.W_g - o.dE_stored - e.D_friction - e.D_damper - e.D_impact;
        worst = worst.max(residual.abs() / scale);
        min_step = min_step.min((e.D_friction - previous) / scale);
        previous = e.D_friction;
        // Gravity's work is exact: M_b g times the lower part's descent.
        let w_g = p.M_b * p.g * (o.U_b - u_b0);
        assert!(
            (e.W_g - w_g).abs() <= 1e-12 * scale,
            "t = {}: W_g {} vs {w_g}",
            o.t,
            e.W_g
        );
    }
    eprintln!("worst residual {worst:e} of {scale:e} J, D_friction step min {min_step:e}");
    Balance {
        worst,
        min_friction_step: min_step,
        last: *run.samples.last().unwrap(),
    }
}

/// Measured worst residuals are 1e-15 to 1e-14 of the largest term (the quadrature is exact to
/// rounding between events, see src/energy.rs); 1e-12 leaves a margin while a wrong factor in any
/// power (alpha for r, a sign, a missed impact) would show at 1e-3 or more.
const BALANCE_TOL: f64 = 1e-12;

#[test]
fn the_screw_model_closes_the_balance_and_its_friction_only_dissipates() {
    let mut p = table2_by_hand();
    p.friction_model = 1.0;
    p.P = 1e4;
    let b = balance(p, &HarmonicLoading::paper(), 5.0);
    assert!(b.worst <= BALANCE_TOL, "residual {:e}", b.worst);
    assert!(b.last.energy.D_friction > 100.0, "{:?}", b.last.energy);
    assert!(
        b.min_friction_step >= -1e-15,
        "friction did work: {:e}",
        b.min_friction_step
    );
}

#[test]
fn the_papers_friction_does_work_in_compression() {
    let b = balance(paper_params("figure7"), &HarmonicLoading::paper(), 5.0);
    assert!(b.worst <= BALANCE_TOL, "residual {:e}", b.worst);
    // r_i < alpha: compressing the tool takes less work than the spring stores.
    assert!(b.min_friction_step < -1e-6, "{:e}", b.min_friction_step);
}

#[test]
fn impacts_and_the_damper_are_accounted_for() {
    let mut p = table2_by_hand();
    p.friction_model = 1.0;
    p.P = 3e4;
    p.mu = 0.1;
    p.stroke = 0.02;
    p.e_stroke = 0.5;
    p.e_return = 0.5;
    p.D_b = 2e4;
    let loading = HarmonicLoading {
        T_1: 1.2e4,
        ..HarmonicLoading::paper()
    };
    let b = balance(p, &loading, 5.0);
    assert!(b.worst <= BALANCE_TOL, "residual {:e}", b.worst);
    let e = b.last.energy;
    assert!(e.D_impact > 0.0 && e.D_damper > 0.0, "{e:?}");
    assert!(b.min_friction_step >= -1e-15, "{:e}", b.min_friction_step);
}

#[test]
fn without_accounting_the_tallies_stay_zero() {
    let run = run_stepped(paper_params("figure7"), &HarmonicLoading::paper(), 1.0, 1e-3);
    let last = run.samples.last().unwrap();
    assert_eq!(last.energy, Energy::default());
    assert_eq!(last.dE_stored, 0.0);
}
