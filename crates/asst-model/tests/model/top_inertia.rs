//! The stops against a top of finite inertia (I_t, M_t > 0, crates/asst-model/src/stops.rs): the
//! stop's impulse acts on dPhi alone, so the momenta I_t omega_t + I_b omega_b and
//! M_t v_t + M_b v_b are the same just before and just after a return, the top's speeds jump by
//! I_b / (I_t + I_b) and M_b alpha / (M_t + M_b) times the jump of dPhi', the two bodies lose the
//! kinetic energy of their relative motion (reduced inertias), and the energy balance closes. A
//! top of huge inertia is the paper's imposed top. Expected values come from the closed form of
//! the free oscillation after an activating impulse (Eq 9 with constant forcing), written here.
#![allow(non_snake_case)]

use asst_model::*;
use std::f64::consts::PI;

/// Constant bit loads below the activation torque of Table 2 (the tool returns after an impulse).
const W_B: f64 = 8e4;
const T_B: f64 = 6e3;
const OMEGA: f64 = PI;
const V_T: f64 = 0.01;

fn top(phi_t0: f64, omega_t: f64, u_t0: f64, v_t: f64) -> Inputs {
    Inputs {
        Phi_t: Signal::quadratic(phi_t0, omega_t, 0.0),
        U_t: Signal::quadratic(u_t0, v_t, 0.0),
        W_b: Signal::constant(W_B),
        T_b: Signal::constant(T_B),
    }
}

/// A tool at rest turned by the top at OMEGA, given an activating jump of d_omega at t1, run to t.
fn kicked(I_t: f64, M_t: f64, t: f64) -> (Tool, Params) {
    let p = Params {
        I_t,
        M_t,
        energy: 1.0,
        ..Params::table2()
    };
    let t1 = 0.25;
    let mut tool = Tool::new(p, 0.0, top(0.0, OMEGA, 0.0, V_T)).unwrap();
    tool.advance_to(t1).unwrap();
    tool.set_inputs(top(OMEGA * t1, OMEGA + 0.8, V_T * t1, V_T), true)
        .unwrap();
    tool.advance_to(t).unwrap();
    (tool, p)
}

#[test]
fn a_return_keeps_the_momenta_of_top_and_lower_part_and_takes_their_relative_energy() {
    let (I_t, M_t) = (411.0, 3e4);
    // The return's time and speed from a first run.
    let (tool, p) = kicked(I_t, M_t, 2.0);
    let ret = tool
        .events()
        .iter()
        .find(|e| e.kind == EventKind::Return)
        .copied()
        .expect("a return");
    let v = ret.dPhi_dot;
    assert!(v < -0.1, "the tool comes back fast: {v}");
    let d = p.validate().unwrap();
    let (before, _) = kicked(I_t, M_t, ret.t - 1e-9);
    let (after, _) = kicked(I_t, M_t, ret.t + 1e-9);
    let (wt0, wb0) = (before.top_velocity(), before.bit_velocity());
    let (wt1, wb1) = (after.top_velocity(), after.bit_velocity());
    // Over 2 ns the finite loads change the momenta by at most load * 2e-9: ~1e-4 N m s here.
    let momentum = |wt: [f64; 2], wb: [f64; 2]| [I_t * wt[0] + p.I_b * wb[0], M_t * wt[1] + p.M_b * wb[1]];
    let (m0, m1) = (momentum(wt0, wb0), momentum(wt1, wb1));
    assert!((m1[0] - m0[0]).abs() < 2e-3, "angular momentum {m0:?} -> {m1:?}");
    assert!((m1[1] - m0[1]).abs() < 2e-2, "axial momentum {m0:?} -> {m1:?}");
    // The jumps, from the return's speed v (dPhi' goes from v to 0).
    let (dw, du) = (p.I_b * (-v) / (I_t + p.I_b), p.M_b * d.alpha * (-v) / (M_t + p.M_b));
    assert!(
        (wt1[0] - wt0[0] - dw).abs() < 1e-6 * dw.abs(),
        "top speed jump {} vs {dw}",
        wt1[0] - wt0[0]
    );
    assert!(
        (wt1[1] - wt0[1] - du).abs() < 1e-6 * du.abs(),
        "top velocity jump {} vs {du}",
        wt1[1] - wt0[1]
    );
    assert!(
        (wb1[0] - wt1[0]).abs() < 1e-12 && (wb1[1] - wt1[1]).abs() < 1e-12,
        "at rest with the top"
    );
    // The stop takes the relative motion's energy: reduced inertias.
    let mu = I_t * p.I_b / (I_t + p.I_b) + d.alpha * d.alpha * M_t * p.M_b / (M_t + p.M_b);
    let taken = after.outputs().energy.D_impact - before.outputs().energy.D_impact;
    assert!(
        (taken - 0.5 * mu * v * v).abs() < 1e-9 * taken,
        "D_impact {taken} vs {}",
        0.5 * mu * v * v
    );
    // And the balance closes over the whole run.
    let o = tool.outputs();
    let scale = o.energy.W_top.abs().max(o.energy.W_bit.abs()).max(o.energy.D_impact);
    assert!(
        o.energy_residual().abs() < 1e-12 * scale,
        "residual {} of {scale}",
        o.energy_residual()
    );
}

#[test]
fn a_top_of_huge_inertia_is_the_imposed_top() {
    let (imposed, _) = kicked(0.0, 0.0, 3.0);
    let (heavy, _) = kicked(1e15, 1e18, 3.0);
    let (a, b) = (imposed.events(), heavy.events());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.kind, y.kind);
        assert!((x.t - y.t).abs() < 1e-12, "{x:?} {y:?}");
    }
    let (oa, ob) = (imposed.outputs(), heavy.outputs());
    assert!((oa.omega_b - ob.omega_b).abs() < 1e-10 && (oa.v_b - ob.v_b).abs() < 1e-10);
    assert!((oa.energy.D_impact - ob.energy.D_impact).abs() < 1e-9 * oa.energy.D_impact);
}

#[test]
fn a_negative_top_inertia_is_refused_by_name() {
    for name in ["I_t", "M_t"] {
        let mut p = Params::table2();
        p.set(name, -1.0);
        let e = p.validate().unwrap_err();
        assert_eq!((e.name, e.value), (name, -1.0));
    }
}
