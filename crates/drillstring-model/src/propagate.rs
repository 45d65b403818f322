//! The exact propagation of x' = A(J) x + B u(t) over a step of length h with inputs linear in
//! time, u(t0 + s) = u0 + u1 s: the matrix exponential of the augmented system
//!
//! ```text
//!     d/ds [x; w; r] = [[A, B, 0], [0, 0, I], [0, 0, 0]] [x; w; r],   w(0) = u0, r = u1,
//! ```
//!
//! whose exponential over h has the top row [Phi, Gamma0, Gamma1]: x(h) = Phi x0 + Gamma0 u0 +
//! Gamma1 u1 (nalgebra's `exp`, the scaling and squaring Pade method of Al-Mohy & Higham 2009).
//! When J_tu = J_ut = 0 torsion and axial are independent and each is exponentiated alone.
//! Propagators are cached by the exact bits of h and J ([`Cache`]).

use crate::system::{AXIAL_INPUTS, N_INPUTS, System, TORSION_INPUTS};
use nalgebra::DMatrix;
use std::ops::Range;
use std::sync::Arc;

/// The propagator of one independent part of the state.
#[derive(Clone, Debug)]
pub struct Block {
    /// Its state variables (contiguous) and its inputs.
    pub states: Range<usize>,
    pub inputs: Vec<usize>,
    /// x(h) = phi x(0) + gamma0 u0 + gamma1 u1 on these.
    pub phi: DMatrix<f64>,
    pub gamma0: DMatrix<f64>,
    pub gamma1: DMatrix<f64>,
}

/// The propagator over one step length h for one interface inertia J.
#[allow(non_snake_case)]
#[derive(Clone, Debug)]
pub struct Propagator {
    pub h: f64,
    pub J: [f64; 4],
    pub blocks: Vec<Block>,
}

/// The exponential of the augmented matrix of the block (`a`, `b`) times `h`: (Phi, Gamma0,
/// Gamma1).
pub fn augmented_exp(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (ns, ni) = (a.nrows(), b.ncols());
    let mut m = DMatrix::zeros(ns + 2 * ni, ns + 2 * ni);
    m.view_mut((0, 0), (ns, ns)).copy_from(&(a * h));
    m.view_mut((0, ns), (ns, ni)).copy_from(&(b * h));
    for i in 0..ni {
        m[(ns + i, ns + ni + i)] = h;
    }
    let e = m.exp();
    (
        e.view((0, 0), (ns, ns)).into_owned(),
        e.view((0, ns), (ns, ni)).into_owned(),
        e.view((0, ns + ni), (ns, ni)).into_owned(),
    )
}

#[allow(non_snake_case)]
impl Propagator {
    /// The propagator of `sys` over `h` with the interface inertia `J` (checked by the caller).
    pub fn new(sys: &System, J: &[f64; 4], h: f64) -> Self {
        let (a, b) = sys.state_space(J);
        let n = sys.layout.n_ode();
        let nt = sys.layout.n_torsion();
        let parts: Vec<(Range<usize>, Vec<usize>)> = if J[1] == 0.0 && J[2] == 0.0 {
            vec![(0..nt, TORSION_INPUTS.to_vec()), (nt..n, AXIAL_INPUTS.to_vec())]
        } else {
            vec![(0..n, (0..N_INPUTS).collect())]
        };
        let blocks = parts
            .into_iter()
            .map(|(states, inputs)| {
                let ab = a
                    .view((states.start, states.start), (states.len(), states.len()))
                    .into_owned();
                let bb = DMatrix::from_fn(states.len(), inputs.len(), |i, k| b[(states.start + i, inputs[k])]);
                let (phi, gamma0, gamma1) = augmented_exp(&ab, &bb, h);
                Block {
                    states,
                    inputs,
                    phi,
                    gamma0,
                    gamma1,
                }
            })
            .collect();
        Self { h, J: *J, blocks }
    }

    /// Advances `x` (the propagated state) over the step with inputs u0 + u1 s: on each block
    /// x(h) = Phi x0 + Gamma0 v0 + Gamma1 v1, as nalgebra computes `&phi * x0 + &gamma0 * v0 +
    /// &gamma1 * v1` (the same operations in the same order: [`gemv`]), without allocating;
    /// `scratch` is reused from step to step.
    pub fn apply(&self, x: &mut [f64], u0: &[f64; N_INPUTS], u1: &[f64; N_INPUTS], scratch: &mut Vec<f64>) {
        for b in &self.blocks {
            let (ns, ni) = (b.states.len(), b.inputs.len());
            scratch.clear();
            scratch.resize(3 * ns + 2 * ni, 0.0);
            let (p, rest) = scratch.split_at_mut(ns);
            let (q, rest) = rest.split_at_mut(ns);
            let (r, rest) = rest.split_at_mut(ns);
            let (v0, v1) = rest.split_at_mut(ni);
            for (k, &i) in b.inputs.iter().enumerate() {
                (v0[k], v1[k]) = (u0[i], u1[i]);
            }
            gemv(&b.phi, &x[b.states.clone()], p);
            gemv(&b.gamma0, v0, q);
            gemv(&b.gamma1, v1, r);
            for (k, xi) in x[b.states.clone()].iter_mut().enumerate() {
                *xi = (p[k] + q[k]) + r[k];
            }
        }
    }

    fn key(&self) -> [u64; 5] {
        key(self.h, &self.J)
    }
}

/// y = m x in nalgebra's order for a dynamic matrix times a vector (gemv: the first column's
/// products, then each further column's added, `m[(i, j)] * x[j] + y[i]`), so that the result
/// has the same bits as `&m * x`.
pub fn gemv(m: &DMatrix<f64>, x: &[f64], y: &mut [f64]) {
    let (rows, cols) = m.shape();
    let s = m.as_slice();
    if cols == 0 {
        y.fill(0.0);
        return;
    }
    for i in 0..rows {
        y[i] = s[i] * x[0];
    }
    for j in 1..cols {
        let col = &s[j * rows..(j + 1) * rows];
        for i in 0..rows {
            y[i] += col[i] * x[j];
        }
    }
}

fn key(h: f64, j: &[f64; 4]) -> [u64; 5] {
    [
        h.to_bits(),
        j[0].to_bits(),
        j[1].to_bits(),
        j[2].to_bits(),
        j[3].to_bits(),
    ]
}

/// The last few propagators, keyed by the exact bits of h and J, the most recently used last:
/// a tool alternates between two or three interface inertias.
#[derive(Clone, Debug, Default)]
pub struct Cache {
    entries: Vec<Arc<Propagator>>,
    /// The number of propagators computed so far (for tests and diagnostics).
    pub computed: usize,
}

impl Cache {
    /// The number of propagators kept.
    pub const CAPACITY: usize = 4;

    /// The propagator of `sys` for `h` and `J`, from the cache or computed.
    #[allow(non_snake_case)]
    pub fn get(&mut self, sys: &System, J: &[f64; 4], h: f64) -> Arc<Propagator> {
        let k = key(h, J);
        // Most steps use the propagator of the step before.
        if let Some(p) = self.entries.last().filter(|p| p.key() == k) {
            return p.clone();
        }
        if let Some(i) = self.entries.iter().position(|p| p.key() == k) {
            let p = self.entries.remove(i);
            self.entries.push(p.clone());
            return p;
        }
        let p = Arc::new(Propagator::new(sys, J, h));
        self.computed += 1;
        if self.entries.len() == Self::CAPACITY {
            self.entries.remove(0);
        }
        self.entries.push(p.clone());
        p
    }
}
