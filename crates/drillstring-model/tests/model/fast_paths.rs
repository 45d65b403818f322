//! The allocation-free paths of a step and of every read against their definitions, bit for bit:
//! `System::end_forces` and `System::end_accelerations`, the forces at the top and
//! at the lower end that a step and every read use, against `System::node_forces` and
//! `System::accelerations` (all nodes, the definition): the same bits, for every model, both top
//! and hook modes and states and inputs drawn at random.
#![allow(non_snake_case)]

use drillstring_model::Params;
use drillstring_model::system::{N_INPUTS, System};

/// A reproducible stream of numbers in [-1, 1).
fn draws(seed: u64) -> impl FnMut() -> f64 {
    let mut z = seed;
    move || {
        z = z.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

#[test]
fn the_end_forces_are_the_node_forces_at_the_ends_bit_for_bit() {
    let mut r = draws(7);
    let mut cases = 0;
    for model in [0.0, 1.0, 2.0] {
        for (top_mode, hook_mode) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            for n in [1.0, 2.0, 7.0] {
                let mut p = Params::defaults();
                (p.model, p.top_mode, p.hook_mode, p.N) = (model, top_mode, hook_mode, n);
                let Ok(sys) = System::new(&p, false) else { continue };
                for _ in 0..20 {
                    let x: Vec<f64> = (0..sys.layout.n_ode()).map(|_| 1e3 * r()).collect();
                    let u: [f64; N_INPUTS] = std::array::from_fn(|_| 1e4 * r());
                    let J = [50.0 + 10.0 * r(), 30.0 * r(), 30.0 * r(), 1e4 + 1e3 * r()];
                    let (ft, fa) = sys.node_forces(&x, &u);
                    let f = sys.end_forces(&x, &u);
                    let whole = [ft[0], ft[ft.len() - 1], fa[0], fa[fa.len() - 1]];
                    assert_eq!(
                        f.map(f64::to_bits),
                        whole.map(f64::to_bits),
                        "model {model}, modes {top_mode} {hook_mode}"
                    );
                    let (at, aa) = sys.accelerations(&J, &x, &u);
                    let (alpha, a) = sys.end_accelerations(&J, &f);
                    assert_eq!(sys.low_accelerations(&J, &x, &u), (alpha, a));
                    assert_eq!(
                        (alpha.to_bits(), a.to_bits()),
                        (at[at.len() - 1].to_bits(), aa[aa.len() - 1].to_bits())
                    );
                    cases += 1;
                }
            }
        }
    }
    assert!(cases >= 20 * 20, "{cases} cases");
}

#[test]
fn the_step_without_allocations_is_nalgebras_product_bit_for_bit() {
    use drillstring_model::propagate::{Propagator, gemv};
    use nalgebra::{DMatrix, DVector};
    let mut r = draws(11);
    for (model, n, J) in [
        (0.0, 2.0, [60.8, 0.0, 0.0, 1.11e4]),
        (1.0, 2.0, [27.3, -337.0, -495.0, 6.11e3]),
        (2.0, 20.0, [60.8, 0.0, 0.0, 1.11e4]),
        (2.0, 50.0, [27.3, -337.0, -495.0, 6.11e3]),
    ] {
        let mut p = Params::defaults();
        (p.model, p.N) = (model, n);
        let sys = System::new(&p, false).unwrap();
        let prop = Propagator::new(&sys, &J, 1e-3);
        let x0: Vec<f64> = (0..sys.layout.n_ode()).map(|_| r()).collect();
        let u0: [f64; N_INPUTS] = std::array::from_fn(|_| 1e3 * r());
        let u1: [f64; N_INPUTS] = std::array::from_fn(|_| 1e3 * r());
        // The definition: nalgebra's products and sums, block by block.
        let mut want = x0.clone();
        for b in &prop.blocks {
            let v = |u: &[f64; N_INPUTS]| DVector::from_iterator(b.inputs.len(), b.inputs.iter().map(|&k| u[k]));
            let x1 =
                &b.phi * DVector::from_column_slice(&x0[b.states.clone()]) + &b.gamma0 * v(&u0) + &b.gamma1 * v(&u1);
            want[b.states.clone()].copy_from_slice(x1.as_slice());
        }
        let mut got = x0.clone();
        prop.apply(&mut got, &u0, &u1, &mut Vec::new());
        assert_eq!(
            got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            want.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "model {model}, N {n}"
        );
        // gemv alone, on a wide matrix.
        let m = DMatrix::from_fn(7, 9, |_, _| r());
        let x: Vec<f64> = (0..9).map(|_| r()).collect();
        let mut y = vec![0.0; 7];
        gemv(&m, &x, &mut y);
        assert_eq!(y, (&m * DVector::from_column_slice(&x)).as_slice());
    }
}
