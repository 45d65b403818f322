//! Natural frequencies against closed forms: the uniform fixed-free bar (model 2) and the
//! lumped models 0 and 1; the damping ratio of model 2's first modes against zeta_t, zeta_a.
#![allow(non_snake_case)]

use drillstring_model::system::System;
use drillstring_model::{DrillString, Params};
use std::f64::consts::FRAC_PI_2;

/// Model 2 with one uniform section of the default drill pipe, 1200 m.
fn uniform(n: f64) -> Params {
    let mut p = Params::defaults();
    p.model = 2.0;
    p.N = n;
    p.L_pipe = 1200.0;
    p.L_collar = 0.0;
    p
}

/// The relative errors of the first torsional and axial frequencies against the fixed-free bar,
/// (pi / 2) sqrt(G / rho) / L and (pi / 2) sqrt(E / rho) / L.
fn errors(p: &Params) -> (f64, f64) {
    let l = p.L_pipe + p.L_collar;
    let (t, a) = DrillString::natural_frequencies(p);
    let wt = FRAC_PI_2 * (p.G / p.rho).sqrt() / l;
    let wa = FRAC_PI_2 * (p.E / p.rho).sqrt() / l;
    ((t[0] - wt).abs() / wt, (a[0] - wa).abs() / wa)
}

#[test]
fn uniform_string_converges_to_the_fixed_free_bar_as_one_over_n_squared() {
    let mut last: Option<(f64, f64)> = None;
    for n in [10.0, 20.0, 40.0, 50.0] {
        let (et, ea) = errors(&uniform(n));
        println!("N = {n}: first torsional error {et:.3e}, first axial error {ea:.3e}");
        if let Some((lt, la)) = last.filter(|_| n == 20.0 || n == 40.0) {
            // Doubling N divides the error by 4 (second order).
            for r in [lt / et, la / ea] {
                assert!((r - 4.0).abs() < 0.05, "ratio {r}");
            }
        }
        last = Some((et, ea));
        // The lumped string's first frequency is 2 sqrt(k/m) sin(pi / (4 N)): error
        // (pi / (4 N))^2 / 6 = 0.103 / N^2.
        assert!((et * n * n - 0.1028).abs() < 2e-3, "{}", et * n * n);
        assert!((ea * n * n - 0.1028).abs() < 2e-3);
    }
    let (et, ea) = errors(&uniform(50.0));
    assert!(et < 5e-3 && ea < 5e-3);
}

#[test]
fn collars_of_the_pipe_section_make_a_uniform_string_too() {
    let mut p = uniform(50.0);
    p.L_pipe = 1000.0;
    p.L_collar = 200.0;
    p.OD_collar = p.OD_pipe;
    p.ID_collar = p.ID_pipe;
    let (et, ea) = errors(&p);
    println!("pipe 1000 m + 'collars' 200 m of pipe, N = 50: errors {et:.3e}, {ea:.3e}");
    assert!(et < 1e-4 && ea < 1e-4);
    // The higher modes too: (2 k - 1) times the first, within the discretisation error.
    let (t, _) = DrillString::natural_frequencies(&p);
    for k in 1..4 {
        let r = t[k] / t[0] / (2 * k + 1) as f64;
        assert!((r - 1.0).abs() < 5e-3, "mode {k}: {r}");
    }
}

#[test]
fn lumped_models_have_their_closed_form_frequencies() {
    let mut p = Params::defaults();
    let (t, a) = DrillString::natural_frequencies(&p);
    assert_eq!(t.len(), 1);
    assert!((t[0] - (p.k_t / p.J_b).sqrt()).abs() < 1e-12);
    assert!((a[0] - (p.k_a / p.m_a).sqrt()).abs() < 1e-12);
    // Model 1: the characteristic polynomial det(K - w^2 J) of the 3 free inertias at each
    // eigen-frequency vanishes.
    p.model = 1.0;
    let (t, _) = DrillString::natural_frequencies(&p);
    assert_eq!(t.len(), 3);
    for w in t {
        let l = w * w;
        let (a11, a12) = (p.k1 + p.k2 - l * p.J2, -p.k2);
        let (a22, a23) = (p.k2 + p.k3 - l * p.J3, -p.k3);
        let a33 = p.k3 - l * p.J4;
        let det = a11 * (a22 * a33 - a23 * a23) - a12 * (a12 * a33);
        let scale = (p.k1 + p.k2) * (p.k2 + p.k3) * p.k3;
        assert!(det.abs() < 1e-10 * scale, "w = {w}: det {det}");
    }
}

/// The damping ratios -Re(s) / |s| of the complex eigenvalues of A (speed modes, J = 0),
/// ascending in |s|; torsional ones first if `torsion`.
fn damping_ratios(p: &Params, torsion: bool) -> Vec<(f64, f64)> {
    let sys = System::new(p, false).unwrap();
    let (a, _) = sys.state_space(&[0.0; 4]);
    let nt = sys.layout.n_torsion();
    let block = if torsion {
        a.view((0, 0), (nt, nt)).into_owned()
    } else {
        let n = a.nrows() - nt;
        a.view((nt, nt), (n, n)).into_owned()
    };
    let mut z: Vec<(f64, f64)> = block
        .complex_eigenvalues()
        .iter()
        .filter(|s| s.im > 0.0)
        .map(|s| (s.norm(), -s.re / s.norm()))
        .collect();
    z.sort_by(|a, b| a.0.total_cmp(&b.0));
    z
}

#[test]
fn model2_first_modes_have_the_damping_ratios_zeta() {
    let mut p = Params::defaults();
    p.model = 2.0;
    p.N = 20.0;
    p.zeta_t = 0.05;
    p.zeta_a = 0.08;
    for (torsion, zeta) in [(true, p.zeta_t), (false, p.zeta_a)] {
        let (w, z) = damping_ratios(&p, torsion)[0];
        println!("model 2 default geometry, torsion {torsion}: first mode |s| = {w:.4} rad/s, zeta = {z:.6}");
        assert!((z - zeta).abs() < 1e-9, "{z}");
    }
}

#[test]
fn model1_first_mode_damping_ratio() {
    // The basis of the default zeta_t = zeta_a = 0.04 (params.rs).
    let mut p = Params::defaults();
    p.model = 1.0;
    let z = damping_ratios(&p, true);
    println!("model 1, top held: (|s|, zeta) = {z:?}");
    assert!((z[0].1 - 0.0397).abs() < 1e-4, "{:?}", z[0]);
    assert_eq!(Params::defaults().zeta_t, 0.04);
    p.model = 0.0;
    let z = damping_ratios(&p, true);
    println!("model 0, top held: (|s|, zeta) = {z:?}");
    // A single mode: zeta = c_t / (2 sqrt(k_t J_b)).
    assert!((z[0].1 - p.c_t / (2.0 * (p.k_t * p.J_b).sqrt())).abs() < 1e-12);
}
