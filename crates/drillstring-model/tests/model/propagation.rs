//! The exact step against a second method: a fine RK4 of the equations written out here by hand
//! from the papers (models 0, 1) and from the discretisation (model 2, assembled here), with
//! inputs linear over each step and a coupling, non-symmetric interface inertia; and the step's
//! independence of its size.
#![allow(non_snake_case)]

use drillstring_model::{DrillString, Inputs, Linear, Params};
use std::f64::consts::PI;

const G: f64 = 9.81;

/// The bottom's (alpha, a) from (J_low + J_tt) alpha + J_tu a = St, J_ut alpha + (m_low + J_uu) a = Sa.
fn bottom(J: &[f64; 4], jl: f64, ml: f64, st: f64, sa: f64) -> (f64, f64) {
    let (a11, a22) = (jl + J[0], ml + J[3]);
    let det = a11 * a22 - J[1] * J[2];
    ((st * a22 - J[1] * sa) / det, (a11 * sa - J[2] * st) / det)
}

/// The inputs at s after the step's start: omega_td, T_td, v_hook, F_hook, T_top0, F_top0.
fn at(u: &Inputs, s: f64) -> [f64; 6] {
    [u.omega_td, u.T_td, u.v_hook, u.F_hook, u.T_top0, u.F_top0].map(|l| l.at(s))
}

/// A chain written out: node inertias, springs, dampers, ground dampers; `top` imposed or not.
struct Chain {
    m: Vec<f64>,
    k: Vec<f64>,
    c: Vec<f64>,
    cg: Vec<f64>,
    imposed: bool,
}

/// Forces on the free nodes of a chain for node positions/velocities (the top's included).
fn forces(ch: &Chain, x: &[f64], v: &[f64]) -> Vec<f64> {
    let n = ch.m.len();
    let mut f = vec![0.0; n];
    for i in 0..n {
        f[i] -= ch.cg[i] * v[i];
        if i + 1 < n {
            let s = ch.k[i] * (x[i + 1] - x[i]) + ch.c[i] * (v[i + 1] - v[i]);
            f[i] += s;
            f[i + 1] -= s;
        }
    }
    f
}

/// The reference right-hand side of a two-chain string in the crate's documented state layout
/// (free angles, speeds, phi_td, free positions, velocities, U_hook).
struct Reference {
    t: Chain,
    a: Chain,
}

impl Reference {
    fn rhs(&self, J: &[f64; 4], x: &[f64], u: [f64; 6]) -> Vec<f64> {
        let [omega_td, T_td, v_hook, F_hook, T_top0, F_top0] = u;
        let (nt, na) = (
            self.t.m.len() - self.t.imposed as usize,
            self.a.m.len() - self.a.imposed as usize,
        );
        let b = 2 * nt + 1;
        let mut xt: Vec<f64> = x[..nt].to_vec();
        let mut vt: Vec<f64> = x[nt..2 * nt].to_vec();
        let mut xa: Vec<f64> = x[b..b + na].to_vec();
        let mut va: Vec<f64> = x[b + na..b + 2 * na].to_vec();
        if self.t.imposed {
            xt.insert(0, x[2 * nt]);
            vt.insert(0, omega_td);
        }
        if self.a.imposed {
            xa.insert(0, x[b + 2 * na]);
            va.insert(0, v_hook);
        }
        let mut ft = forces(&self.t, &xt, &vt);
        let mut fa = forces(&self.a, &xa, &va);
        if !self.t.imposed {
            ft[0] += T_td;
        }
        if !self.a.imposed {
            fa[0] -= F_hook;
        }
        for (f, m) in fa.iter_mut().zip(&self.a.m) {
            *f += m * G;
        }
        let (lt, la) = (ft.len() - 1, fa.len() - 1);
        let (alpha, acc) = bottom(J, self.t.m[lt], self.a.m[la], ft[lt] - T_top0, fa[la] - F_top0);
        let mut dx = vec![0.0; x.len()];
        let ot = self.t.imposed as usize;
        let oa = self.a.imposed as usize;
        for i in 0..nt {
            dx[i] = x[nt + i];
            dx[nt + i] = if i + ot == lt {
                alpha
            } else {
                ft[i + ot] / self.t.m[i + ot]
            };
        }
        dx[2 * nt] = omega_td;
        for i in 0..na {
            dx[b + i] = x[b + na + i];
            dx[b + na + i] = if i + oa == la {
                acc
            } else {
                fa[i + oa] / self.a.m[i + oa]
            };
        }
        dx[b + 2 * na] = v_hook;
        dx
    }

    fn rk4(&self, J: &[f64; 4], x: &mut [f64], u: &Inputs, h: f64, n: usize) {
        let dt = h / n as f64;
        for k in 0..n {
            let s = k as f64 * dt;
            let k1 = self.rhs(J, x, at(u, s));
            let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * dt * b).collect();
            let k2 = self.rhs(J, &y, at(u, s + 0.5 * dt));
            let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * dt * b).collect();
            let k3 = self.rhs(J, &y, at(u, s + 0.5 * dt));
            let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + dt * b).collect();
            let k4 = self.rhs(J, &y, at(u, s + dt));
            for i in 0..x.len() {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
}

/// Model 0 (Navarro-Lopez & Suarez 2004) and the axial mass of python/closed_loop.py, by hand.
fn model0(p: &Params) -> Reference {
    Reference {
        t: Chain {
            m: vec![p.J_r, p.J_b],
            k: vec![p.k_t],
            c: vec![p.c_t],
            cg: vec![p.c_r, 0.0],
            imposed: p.top_mode == 0.0,
        },
        a: axial01(p),
    }
}

/// Model 1 (Navarro-Lopez & Cortes 2007, JSV 307, the equations of note section 2.1).
fn model1(p: &Params) -> Reference {
    Reference {
        t: Chain {
            m: vec![p.J1, p.J2, p.J3, p.J4],
            k: vec![p.k1, p.k2, p.k3],
            c: vec![p.c1, p.c2, p.c3],
            cg: vec![p.c_r, 0.0, 0.0, 0.0],
            imposed: p.top_mode == 0.0,
        },
        a: axial01(p),
    }
}

fn axial01(p: &Params) -> Chain {
    if p.hook_mode == 0.0 {
        Chain {
            m: vec![0.0, p.m_a],
            k: vec![p.k_a],
            c: vec![p.c_a],
            cg: vec![0.0, 0.0],
            imposed: true,
        }
    } else {
        Chain {
            m: vec![p.m_a],
            k: vec![],
            c: vec![],
            cg: vec![0.0],
            imposed: false,
        }
    }
}

/// Model 2 with zeta = 0, assembled here: `np` pipe and `nc` collar elements, half of each
/// element's inertia and mass on each of its nodes, mud damping likewise.
fn model2(p: &Params, np: usize, nc: usize) -> Reference {
    let tube = |od: f64, id: f64| (PI / 32.0 * (od.powi(4) - id.powi(4)), PI / 4.0 * (od * od - id * id));
    let mut el = vec![];
    let (ipp, ap) = tube(p.OD_pipe, p.ID_pipe);
    let (ipc, ac) = tube(p.OD_collar, p.ID_collar);
    el.extend(std::iter::repeat_n((p.L_pipe / np as f64, ipp, ap), np));
    el.extend(std::iter::repeat_n((p.L_collar / nc as f64, ipc, ac), nc));
    let n = el.len() + 1;
    let mut t = Chain {
        m: vec![0.0; n],
        k: vec![],
        c: vec![],
        cg: vec![0.0; n],
        imposed: p.top_mode == 0.0,
    };
    let mut a = Chain {
        m: vec![0.0; n],
        k: vec![],
        c: vec![],
        cg: vec![0.0; n],
        imposed: p.hook_mode == 0.0,
    };
    for (e, &(l, ip, ar)) in el.iter().enumerate() {
        for i in [e, e + 1] {
            t.m[i] += p.rho * ip * l / 2.0;
            a.m[i] += p.rho * ar * l / 2.0;
            t.cg[i] += p.c_mud_t * l / 2.0;
            a.cg[i] += p.c_mud_a * l / 2.0;
        }
        t.k.push(p.G * ip / l);
        t.c.push(0.0);
        a.k.push(p.E * ar / l);
        a.c.push(0.0);
    }
    t.m[0] += p.J_td;
    t.cg[0] += p.c_r;
    Reference { t, a }
}

/// Three steps of inputs linear in time (with jumps between steps).
fn step_inputs(J: [f64; 4]) -> Vec<Inputs> {
    (0..3)
        .map(|k| {
            let k = k as f64;
            Inputs {
                omega_td: Linear {
                    value: 1.5 + 0.1 * k,
                    rate: 2.0 - k,
                },
                T_td: Linear {
                    value: 9e3 - 500.0 * k,
                    rate: 4e3,
                },
                v_hook: Linear {
                    value: 5e-3,
                    rate: 0.02 * (k - 1.0),
                },
                F_hook: Linear { value: 2e5, rate: -1e5 },
                T_top0: Linear {
                    value: 3e3 + 200.0 * k,
                    rate: -1e3,
                },
                F_top0: Linear {
                    value: 1e5,
                    rate: 3e5 * (1.0 - k),
                },
                J,
            }
        })
        .collect()
}

/// The largest difference of the states in each kind of variable (angles, speeds, phi_td,
/// positions, velocities, U_hook, the held speed) relative to the largest value of that kind
/// (at least 1e-6): a velocity near zero is measured against the string's other velocities.
fn rel_diff(s: &DrillString, a: &[f64], b: &[f64]) -> f64 {
    let l = s.system().layout;
    let (nt, na, o) = (l.nt, l.na, l.n_torsion());
    let groups = [
        0..nt,
        nt..2 * nt,
        2 * nt..o,
        o..o + na,
        o + na..o + 2 * na,
        o + 2 * na..a.len(),
    ];
    let mut worst: f64 = 0.0;
    for g in groups.into_iter().filter(|g| !g.is_empty()) {
        let scale = a[g.clone()]
            .iter()
            .chain(&b[g.clone()])
            .fold(1e-6_f64, |m, x| m.max(x.abs()));
        let d = a[g.clone()]
            .iter()
            .zip(&b[g])
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        worst = worst.max(d / scale);
    }
    worst
}

fn check_against_rk4(p: &Params, reference: &Reference, label: &str, substeps: usize) -> f64 {
    let J = [250.0, 300.0, 220.0, 1.2e4];
    let inputs = step_inputs(J);
    let mut s = DrillString::new(p, &inputs[0], 1.0).unwrap();
    let n = s.state().len() - 1;
    let mut x = s.state()[..n].to_vec();
    // Leave the steady state at once: kick the lower end.
    x[n / 2] += 0.01;
    let mut with_kick = x.clone();
    with_kick.push(s.state()[n]);
    s = DrillString::with_state(p, &with_kick).unwrap();
    let h = 0.05;
    let mut worst: f64 = 0.0;
    for u in &inputs {
        s.step(u, h).unwrap();
        reference.rk4(&J, &mut x, u, h, substeps);
        let d = rel_diff(&s, &s.state()[..n], &x);
        worst = worst.max(d);
    }
    println!("{label}: {n} states, max relative difference to RK4 over 3 steps = {worst:.2e}");
    assert!(worst < 1e-9, "{label}: {worst:e}");
    worst
}

fn params(model: f64, top: f64, hook: f64) -> Params {
    let mut p = Params::defaults();
    p.model = model;
    p.top_mode = top;
    p.hook_mode = hook;
    p
}

#[test]
fn model0_agrees_with_rk4_in_every_mode() {
    for (top, hook) in [(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0, 0.0)] {
        let p = params(0.0, top, hook);
        check_against_rk4(&p, &model0(&p), &format!("model 0, top {top}, hook {hook}"), 2000);
    }
}

#[test]
fn model1_agrees_with_rk4_in_every_mode() {
    for (top, hook) in [(0.0, 0.0), (1.0, 1.0)] {
        let p = params(1.0, top, hook);
        check_against_rk4(&p, &model1(&p), &format!("model 1, top {top}, hook {hook}"), 2000);
    }
}

#[test]
fn model2_agrees_with_rk4_in_every_mode() {
    for (top, hook) in [(0.0, 0.0), (1.0, 1.0)] {
        let mut p = params(2.0, top, hook);
        p.N = 4.0; // 3 pipe elements, 1 collar element
        p.zeta_t = 0.0;
        p.zeta_a = 0.0;
        p.c_mud_t = 0.5;
        p.c_mud_a = 20.0;
        check_against_rk4(
            &p,
            &model2(&p, 3, 1),
            &format!("model 2 (N = 4), top {top}, hook {hook}"),
            2000,
        );
    }
}

#[test]
fn model2_with_50_elements_agrees_with_rk4() {
    // The default N: 42 pipe and 8 collar elements, axial frequencies up to some 430 rad/s.
    let mut p = params(2.0, 1.0, 1.0);
    p.zeta_t = 0.0;
    p.zeta_a = 0.0;
    p.c_mud_t = 0.5;
    p.c_mud_a = 20.0;
    check_against_rk4(&p, &model2(&p, 42, 8), "model 2 (N = 50), top 1, hook 1", 5000);
}

/// One step of h and ten of h / 10 with the same linear inputs: their largest relative
/// difference.
fn substeps_agree(p: &Params, J: [f64; 4], h: f64) -> f64 {
    let u = step_inputs(J)[1];
    let mut one = DrillString::new(p, &u, 1.0).unwrap();
    let mut ten = one.clone();
    one.step(&u, h).unwrap();
    for k in 0..10 {
        let s = k as f64 * h / 10.0;
        let mut uk = u;
        for (l, l0) in [
            (&mut uk.omega_td, u.omega_td),
            (&mut uk.T_td, u.T_td),
            (&mut uk.v_hook, u.v_hook),
            (&mut uk.F_hook, u.F_hook),
            (&mut uk.T_top0, u.T_top0),
            (&mut uk.F_top0, u.F_top0),
        ] {
            l.value = l0.at(s);
        }
        ten.step(&uk, h / 10.0).unwrap();
    }
    rel_diff(&one, one.state(), ten.state())
}

#[test]
fn one_step_equals_ten_substeps() {
    let coupled = [250.0, 300.0, 220.0, 1.2e4];
    let decoupled = [250.0, 0.0, 0.0, 1.2e4];
    for (model, top, hook, n) in [(0.0, 0.0, 0.0, 50.0), (1.0, 1.0, 1.0, 50.0), (2.0, 1.0, 0.0, 10.0)] {
        let mut p = params(model, top, hook);
        p.N = n;
        for J in [coupled, decoupled] {
            let d = substeps_agree(&p, J, 0.2);
            println!("model {model}, J = {J:?}: 1 step vs 10 substeps, max relative difference {d:.2e}");
            // Model 2 (N = 10): 2e-11 on the axial velocities (5 mm/s: 1e-13 m/s), the rounding
            // of the velocity's sum over elastic terms of some omega_max U ~ 100 m/s that cancel.
            let tol = if model == 2.0 { 1e-10 } else { 1e-11 };
            assert!(d < tol, "{d:e}");
        }
    }
}

#[test]
fn decoupled_blocks_match_the_coupled_exponential() {
    // J_tu = J_ut = 0 takes two exponentials, J_tu = 1e-300 one: the same result.
    let mut p = params(2.0, 1.0, 1.0);
    p.N = 6.0;
    let u = step_inputs([250.0, 0.0, 0.0, 1.2e4])[0];
    let mut a = DrillString::new(&p, &u, 1.0).unwrap();
    let mut b = a.clone();
    let mut ub = u;
    ub.J[1] = 1e-300;
    for _ in 0..5 {
        a.step(&u, 0.1).unwrap();
        b.step(&ub, 0.1).unwrap();
    }
    let d = rel_diff(&a, a.state(), b.state());
    println!("2 blocks vs 1 block: {d:.2e}");
    assert!(d < 1e-12, "{d:e}");
}

#[test]
fn the_cache_keeps_alternating_inertias() {
    let p = params(1.0, 0.0, 0.0);
    let mut u = step_inputs([250.0, 300.0, 220.0, 1.2e4])[0];
    let mut s = DrillString::new(&p, &u, 1.0).unwrap();
    for k in 0..20 {
        u.J[0] = [250.0, 260.0, 270.0][k % 3];
        s.step(&u, 1e-3).unwrap();
    }
    assert_eq!(s.propagators_computed(), 3);
    s.step(&u, 2e-3).unwrap();
    assert_eq!(s.propagators_computed(), 4);
}
