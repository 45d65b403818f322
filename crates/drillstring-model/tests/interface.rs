//! The interface damping and stiffness taken implicitly over a step (`DrillString::step_with`)
//! against the exact solution of the string with that damper and spring attached to its lower
//! end: T_top = T_0 + C_tt omega + C_tu v + K_tt Phi + K_tu U, F_top likewise, over the whole
//! interval, the matrix exponential of the string's state space with the interface's columns
//! added (nalgebra), no steps at all. Stepped, the loads at each communication point are given
//! as T_top0 at the end's motion there (what the tool passes) and their change over the step
//! follows the end implicitly: second order in h, and stable for a damper that an explicit step
//! could not carry.
#![allow(non_snake_case)]

use drillstring_model::propagate::augmented_exp;
use drillstring_model::system::{F_TOP0, GRAVITY, N_INPUTS, T_TOP0};
use drillstring_model::{DrillString, Inputs, Interface, Linear, Params};
use nalgebra::DVector;

/// The 2-DOF pendulum at its defaults with the tool's interface inertia at rest (I_b, M_b) or
/// while it slides (coupled).
fn pendulum() -> Params {
    let mut p = Params::defaults();
    p.set("model", 0.0).expect("a parameter");
    p
}

const AT_REST: [f64; 4] = [60.8, 0.0, 0.0, 1.11e4];
const SLIDING: [f64; 4] = [27.3, -337.0, -495.0, 6110.0];

/// A stiff, damped rock through a rigid tool: the bit's friction slope in its stick band, the
/// torque's change with the weight, the rock spring and damper.
fn rock() -> Interface {
    Interface {
        C: [1.2e5, 1.2e4, 0.0, 1e5],
        K: [300.0, 6.2e6, -2e4, 5e7],
    }
}

/// The end's [omega, v, Phi, U] in the string's state.
fn end(s: &DrillString) -> [f64; 4] {
    let e = s.end(&Inputs::default());
    [e.omega, e.v, e.Phi, e.U]
}

/// The loads at the end's motion e: T_0 + C (omega, v) + K (Phi, U), F_0 likewise.
fn loads(i: &Interface, t0: f64, f0: f64, e: &[f64; 4]) -> (f64, f64) {
    let row = |r: usize| i.C[2 * r] * e[0] + i.C[2 * r + 1] * e[1] + i.K[2 * r] * e[2] + i.K[2 * r + 1] * e[3];
    (t0 + row(0), f0 + row(1))
}

/// The string's inputs: the drive at 2 rad/s, the hook still, the loads as given.
fn inputs(J: [f64; 4], t_top0: f64, f_top0: f64) -> Inputs {
    Inputs {
        omega_td: Linear::constant(2.0),
        T_top0: Linear::constant(t_top0),
        F_top0: Linear::constant(f_top0),
        J,
        ..Inputs::default()
    }
}

/// Runs [0, t_end] in steps of h with the interface implicit (`Some`) or explicit (`None`: the
/// loads at each point held), from the string `s0`; returns the end's motion.
fn stepped(s0: &DrillString, J: [f64; 4], i: &Interface, h: f64, t_end: f64, implicit: bool) -> [f64; 4] {
    let (t0, f0) = (6e3, 5e4);
    let mut s = s0.clone();
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        let (t, f) = loads(i, t0, f0, &end(&s));
        let u = inputs(J, t, f);
        if implicit {
            s.step_with(&u, i, h).unwrap();
        } else {
            s.step(&u, h).unwrap();
        }
    }
    end(&s)
}

/// The exact solution over t_end: x' = (A + the interface's columns) x + B u, the loads' constant
/// parts as the inputs.
fn exact(s0: &DrillString, J: [f64; 4], i: &Interface, t_end: f64) -> [f64; 4] {
    let sys = s0.system();
    let l = sys.layout;
    let n = l.n_ode();
    let (a, b) = sys.state_space(&J);
    // The interface adds T_top0 = C_tt omega + ..., F_top0 = ... as functions of the state: the
    // columns of B for T_top0 and F_top0 times the rows of C and K on the end's state variables.
    let (it, ia) = (l.nt - 1, l.na - 1);
    let vars = [l.speed(it), l.velocity(ia), l.angle(it), l.position(ia)];
    let coefficient = |row: usize, k: usize| if k < 2 { i.C[2 * row + k] } else { i.K[2 * row + k - 2] };
    let mut a_full = a.clone();
    for (k, &var) in vars.iter().enumerate() {
        for (row, input) in [(0, T_TOP0), (1, F_TOP0)] {
            let col = b.column(input) * coefficient(row, k);
            let mut target = a_full.column_mut(var);
            target += col;
        }
    }
    let (phi, gamma0, _) = augmented_exp(&a_full, &b, t_end);
    let mut u0 = [0.0; N_INPUTS];
    u0[0] = 2.0;
    u0[T_TOP0] = 6e3;
    u0[F_TOP0] = 5e4;
    u0[GRAVITY] = 1.0;
    let x0 = DVector::from_column_slice(&s0.state()[..n]);
    let x = &phi * x0 + &gamma0 * DVector::from_column_slice(&u0);
    let mut s = s0.clone();
    let mut state = s0.state().to_vec();
    state[..n].copy_from_slice(x.as_slice());
    s.restore(&state);
    end(&s)
}

fn start(J: [f64; 4]) -> DrillString {
    let (t, f) = loads(&rock(), 6e3, 5e4, &[0.0; 4]);
    DrillString::new(&pendulum(), &inputs(J, t, f), 0.0).unwrap()
}

#[test]
fn the_implicit_interface_converges_at_second_order_to_the_string_with_the_rock_attached() {
    for J in [AT_REST, SLIDING] {
        let s0 = start(J);
        let t_end = 0.2;
        let truth = exact(&s0, J, &rock(), t_end);
        let mut errors = Vec::new();
        for h in [2e-3, 1e-3, 5e-4] {
            let e = stepped(&s0, J, &rock(), h, t_end, true);
            // The end's speed relative to its change over the interval, and its velocity.
            let err = [(e[0] - truth[0]).abs(), (e[1] - truth[1]).abs()];
            println!(
                "J {J:?}, h = {h}: omega {:.9e} (exact {:.9e}), v {:.9e} (exact {:.9e})",
                e[0], truth[0], e[1], truth[1]
            );
            errors.push(err);
        }
        for k in 0..2 {
            for w in errors.windows(2) {
                let ratio = w[0][k] / w[1][k];
                println!("  ratio of the errors at halved h: {ratio:.3}");
                assert!(
                    (3.5..4.6).contains(&ratio),
                    "J {J:?}, component {k}: second order, ratio {ratio}"
                );
            }
        }
    }
}

#[test]
fn a_damper_too_stiff_for_an_explicit_step_stays_bounded_implicitly() {
    // C_tt h / (J_low + J_tt) = 2.5e6 x 1e-3 / 472 = 5.3: the explicit step (the loads held over
    // the step) multiplies a deviation of the end's speed by 1 - 5.3 each step; the implicit one
    // by (1 - 2.6) / (1 + 2.6).
    let i = Interface {
        C: [2.5e6, 0.0, 0.0, 1e5],
        K: [0.0, 0.0, 0.0, 5e7],
    };
    let s0 = start(AT_REST);
    let implicit = stepped(&s0, AT_REST, &i, 1e-3, 0.5, true);
    let explicit = stepped(&s0, AT_REST, &i, 1e-3, 0.5, false);
    let truth = exact(&s0, AT_REST, &i, 0.5);
    println!(
        "omega at 0.5 s: implicit {:e}, explicit {:e}, exact {:e}",
        implicit[0], explicit[0], truth[0]
    );
    assert!(
        explicit[0].abs() > 1e6 * truth[0].abs().max(1e-3),
        "the explicit step must diverge"
    );
    assert!((implicit[0] - truth[0]).abs() < 1e-3 * truth[0].abs().max(1e-3));
}

#[test]
fn no_interface_is_the_step_bit_for_bit() {
    let s0 = start(SLIDING);
    let (mut a, mut b) = (s0.clone(), s0.clone());
    let u = inputs(SLIDING, 7e3, 4e4);
    for _ in 0..50 {
        a.step(&u, 1e-3).unwrap();
        let r = b.step_with(&u, &Interface::NONE, 1e-3).unwrap();
        assert_eq!(r.rates, [0.0; 2]);
    }
    assert_eq!(a.state(), b.state());
}
