//! Shared helpers of the model's integration tests: the paper's data written out by hand, the
//! constants of Sections 2-3 computed from their formulas (not from `asst_model::Derived`), and
//! drivers that run the tool through its public API the way an importer does.

#![allow(dead_code, non_snake_case)]

pub mod reference;
pub mod screw_reference;

use asst_model::*;
use std::f64::consts::PI;

/// Constants of Sections 2-3 computed here from the paper's formulas (Eqs 1, 4, 8, 9, 12, 13).
#[derive(Clone, Copy, Debug)]
pub struct Hand {
    pub alpha: f64,
    pub phi_mu: f64,
    pub r_i: f64,
    pub M_eq: f64,
    /// D_b alpha r_i (Eq 9).
    pub c: f64,
    /// K_b alpha r_i (Eq 9).
    pub k: f64,
    pub T_a: f64,
    pub omega_n: f64,
    pub M_b: f64,
    pub I_b: f64,
}

pub fn hand(p: &Params) -> Hand {
    let alpha = p.r_s * p.theta.tan(); // Eq (1): alpha = L / 2 pi = r_s tan(theta)
    let phi_mu = p.mu.atan(); // Eq (4)
    let r_i = p.r_s * (p.theta - phi_mu).tan(); // Eq (8)
    let M_eq = p.M_b * alpha * r_i + p.I_b; // Eq (9), left-hand side
    let k = p.K_b * alpha * r_i;
    Hand {
        alpha,
        phi_mu,
        r_i,
        M_eq,
        c: p.D_b * alpha * r_i,
        k,
        T_a: r_i * (p.P + p.M_b * p.g), // Eq (13)
        omega_n: (k / M_eq).sqrt(),
        M_b: p.M_b,
        I_b: p.I_b,
    }
}

/// Table 2 written out from the paper (not `Params::table2()`), g = 9.81 (DESIGN s.2).
pub fn table2_by_hand() -> Params {
    Params {
        M_b: 1.11e4,
        I_b: 60.8,
        K_b: 9.5e5,
        D_b: 0.0,
        theta: PI / 4.0,
        P: 1e5,
        r_s: 0.081,
        mu: 0.19,
        g: 9.81,
        // The paper's model: one friction law, unlimited stroke, plastic return stop.
        friction_model: 0.0,
        stroke: 0.0,
        e_stroke: 0.0,
        e_return: 0.0,
        energy: 0.0,
        // The paper's top: its motion is imposed (no inertia of its own).
        I_t: 0.0,
        M_t: 0.0,
    }
}

/// The parameters of the paper's scenarios (Section 4), by hand.
pub fn paper_params(name: &str) -> Params {
    let mut p = table2_by_hand();
    match name {
        "figure7" | "figure8b" => {}
        "figure8a" => p.P = 0.5e5,
        "figure8c" => p.P = 1.25e5,
        "figure9" => p.K_b = 9.5e6,
        _ => panic!("no such scenario {name}"),
    }
    p
}

pub const PAPER_SCENARIOS: [&str; 5] = ["figure7", "figure8a", "figure8b", "figure8c", "figure9"];

/// The paper's loading of Section 4.1 as plain functions of absolute time:
/// Phi_t = pi t, U_t = 0, W_b = 1e4 (8 + sin 2 pi t), T_b = 1e3 (8 + sin 2 pi t).
pub struct PaperLoading;

impl PaperLoading {
    pub const OMEGA_T: f64 = PI;
    pub const OMEGA: f64 = 2.0 * PI;
    pub fn w_b(t: f64) -> f64 {
        1e4 * (8.0 + (2.0 * PI * t).sin())
    }
    pub fn t_b(t: f64) -> f64 {
        1e3 * (8.0 + (2.0 * PI * t).sin())
    }
    /// T_e of Eq (11) for this loading (U_t'' = Phi_t'' = 0).
    pub fn t_e(h: &Hand, t: f64) -> f64 {
        h.r_i * Self::w_b(t) + Self::t_b(t)
    }
}

/// Inputs that hold constant loads W_b, T_b and a top turning at Omega_t (Phi_t'' = 0, U_t = 0),
/// anchored at t0.
pub fn constant_inputs(t0: f64, omega_t: f64, w_b: f64, t_b: f64) -> Inputs {
    Inputs {
        Phi_t: Signal::quadratic(omega_t * t0, omega_t, 0.0),
        U_t: Signal::ZERO,
        W_b: Signal::constant(w_b),
        T_b: Signal::constant(t_b),
    }
}

/// A run of the tool: the outputs after every step (time i dt) and all events.
pub struct Run {
    pub samples: Vec<Outputs>,
    pub events: Vec<Event>,
}

/// Drives the tool over [0, t_end] with steps dt, as an importer does: time i dt, `advance_to`,
/// then the inputs re-anchored with `loading.inputs_at(t)`.
pub fn run_stepped(params: Params, loading: &impl Loading, t_end: f64, dt: f64) -> Run {
    let mut tool = Tool::new(params, 0.0, loading.inputs_at(0.0)).expect("valid parameters");
    let n = (t_end / dt).round() as usize;
    let mut samples = Vec::with_capacity(n + 1);
    samples.push(tool.outputs());
    drive(&mut tool, loading, dt, n as u64, |tool| samples.push(tool.outputs())).expect("advance");
    Run {
        samples,
        events: tool.events().to_vec(),
    }
}

/// A fresh tool advanced from 0 to t in one call under the loading anchored at 0.
pub fn tool_at(params: Params, loading: &impl Loading, t: f64) -> Tool {
    let mut tool = Tool::new(params, 0.0, loading.inputs_at(0.0)).expect("valid parameters");
    if t > 0.0 {
        tool.advance_to(t).expect("advance");
    }
    tool
}

/// Finds a root of f in [a, b] (f(a), f(b) of opposite signs) by bisection to the last bit.
pub fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    assert!(fa * f(b) <= 0.0, "no sign change in [{a}, {b}]");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (f(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Gauss-Legendre nodes and weights on [-1, 1] with n points: the roots of P_n by Newton's
/// iteration from Chebyshev-like guesses, weights 2 / ((1 - x^2) P_n'(x)^2).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-17 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out.reverse();
    out
}

/// The integral of f over [a, b], split into `parts` equal pieces, each by the rule `gl`.
pub fn integrate(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64, parts: usize, gl: &[(f64, f64)]) -> f64 {
    let h = (b - a) / parts as f64;
    let mut sum = 0.0;
    for j in 0..parts {
        let (lo, hi) = (
            a + j as f64 * h,
            if j + 1 == parts { b } else { a + (j + 1) as f64 * h },
        );
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        for &(x, w) in gl {
            sum += half * w * f(mid + half * x);
        }
    }
    sum
}

pub fn kinds(events: &[Event]) -> Vec<EventKind> {
    events.iter().map(|e| e.kind).collect()
}
