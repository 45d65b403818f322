//! Steady states against their algebraic closed forms: long runs from rest (torque and speed
//! drive, hook speed), and the start of `DrillString::new` staying steady.
#![allow(non_snake_case)]

use drillstring_model::{DrillString, Inputs, Linear, Params};
use std::f64::consts::PI;

fn params(model: f64, top: f64, hook: f64) -> Params {
    let mut p = Params::defaults();
    p.model = model;
    p.top_mode = top;
    p.hook_mode = hook;
    p
}

/// `n` steps of `h` with constant inputs.
fn run(s: &mut DrillString, u: &Inputs, h: f64, n: usize) {
    for _ in 0..n {
        s.step(u, h).unwrap();
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-12)
}

/// A uniform model 2 string of the default pipe, 1200 m, with mud damping.
fn uniform(top: f64, hook: f64, n: f64) -> Params {
    let mut p = params(2.0, top, hook);
    p.N = n;
    p.L_pipe = 1200.0;
    p.L_collar = 0.0;
    p.c_mud_t = 0.2;
    p.c_mud_a = 5.0;
    p
}

fn pipe_sections(p: &Params) -> (f64, f64) {
    let ip = PI / 32.0 * (p.OD_pipe.powi(4) - p.ID_pipe.powi(4));
    let a = PI / 4.0 * (p.OD_pipe.powi(2) - p.ID_pipe.powi(2));
    (ip, a)
}

#[test]
fn torque_driven_pendulum_reaches_the_algebraic_speed() {
    let p = params(0.0, 1.0, 0.0);
    for T_top0 in [0.0, 2000.0] {
        let u = Inputs {
            T_td: Linear::constant(6000.0),
            T_top0: Linear::constant(T_top0),
            J: [60.8, 0.0, 0.0, 1.11e4],
            ..Default::default()
        };
        // From rest: the time constant (J_r + J_b) / c_r is 6 s.
        let mut s = DrillString::new(&p, &u, 0.0).unwrap();
        run(&mut s, &u, 1.0, 300);
        let omega = (6000.0 - T_top0) / p.c_r;
        let e = s.end(&u);
        println!(
            "T_top0 = {T_top0}: omega_r = {}, omega_b = {}, closed form {omega}",
            s.top_drive_speed(),
            e.omega
        );
        assert!(close(s.top_drive_speed(), omega, 1e-10) && close(e.omega, omega, 1e-10));
        let windup = s.top_drive_angle() - e.Phi;
        assert!((windup - T_top0 / p.k_t).abs() < 1e-9, "windup {windup}");
        assert!(e.alpha.abs() < 1e-10);
        assert_eq!(s.top_drive_torque(&u), 6000.0);
    }
}

#[test]
fn torque_driven_4dof_and_distributed_strings_reach_the_algebraic_speed() {
    let T_td = 9000.0;
    let T0 = 3000.0;
    let u = Inputs {
        T_td: Linear::constant(T_td),
        T_top0: Linear::constant(T0),
        ..Default::default()
    };
    let p = params(1.0, 1.0, 0.0);
    let mut s = DrillString::new(&p, &u, 0.0).unwrap();
    run(&mut s, &u, 2.0, 300);
    let omega = (T_td - T0) / p.c_r;
    assert!(close(s.end(&u).omega, omega, 1e-10));
    let windup = s.top_drive_angle() - s.end(&u).Phi;
    assert!(close(windup, T0 * (1.0 / p.k1 + 1.0 / p.k2 + 1.0 / p.k3), 1e-10));

    // Model 2, uniform, with mud damping c per metre: omega = (T_td - T0) / (c_r + c L); the
    // twist of the string (T0 L + c omega L^2 / 2) / (G Ip), exact for the lumped string too.
    let p = uniform(1.0, 0.0, 12.0);
    let mut s = DrillString::new(&p, &u, 0.0).unwrap();
    run(&mut s, &u, 2.0, 400);
    let l = p.L_pipe;
    let omega = (T_td - T0) / (p.c_r + p.c_mud_t * l);
    let (ip, _) = pipe_sections(&p);
    let twist = (T0 * l + p.c_mud_t * omega * l * l / 2.0) / (p.G * ip);
    let e = s.end(&u);
    println!(
        "model 2: omega {} (closed form {omega}), twist {} ({twist})",
        e.omega,
        s.top_drive_angle() - e.Phi
    );
    assert!(close(e.omega, omega, 1e-9) && close(s.top_drive_speed(), omega, 1e-9));
    assert!(close(s.top_drive_angle() - e.Phi, twist, 1e-9));
}

#[test]
fn speed_driven_top_drive_torque_is_the_load_plus_damping() {
    let omega = 2.0;
    let T0 = 3000.0;
    let u = Inputs {
        omega_td: Linear::constant(omega),
        T_top0: Linear::constant(T0),
        J: [100.0, 0.0, 0.0, 1e4],
        ..Default::default()
    };
    for model in [0.0, 1.0] {
        let p = params(model, 0.0, 0.0);
        // Model 1's first top-held mode decays at zeta w = 0.016 1/s: run 2400 s.
        let mut s = DrillString::new(&p, &u, 0.0).unwrap();
        run(&mut s, &u, 2.0, 1200);
        let tq = s.top_drive_torque(&u);
        println!(
            "model {model}: top-drive torque {tq}, closed form {}",
            T0 + p.c_r * omega
        );
        assert!(close(tq, T0 + p.c_r * omega, 1e-10));
        assert!(close(s.end(&u).omega, omega, 1e-10));
        assert_eq!(s.top_drive_speed(), omega);
        let compliance = if model == 0.0 {
            1.0 / p.k_t
        } else {
            1.0 / p.k1 + 1.0 / p.k2 + 1.0 / p.k3
        };
        assert!(close(s.top_drive_angle() - s.end(&u).Phi, T0 * compliance, 1e-10));
        assert!(close(s.top_drive_angle(), omega * 2400.0, 1e-14));
    }
    let p = uniform(0.0, 0.0, 12.0);
    let mut s = DrillString::new(&p, &u, 0.0).unwrap();
    run(&mut s, &u, 2.0, 300);
    let l = p.L_pipe;
    let (ip, _) = pipe_sections(&p);
    assert!(close(
        s.top_drive_torque(&u),
        T0 + omega * (p.c_r + p.c_mud_t * l),
        1e-10
    ));
    let twist = (T0 * l + p.c_mud_t * omega * l * l / 2.0) / (p.G * ip);
    assert!(close(s.top_drive_angle() - s.end(&u).Phi, twist, 1e-10));
    // A ramp of the speed adds J_top d(omega_td)/dt.
    let mut ramp = u;
    ramp.omega_td.rate = 0.5;
    let j_top = p.J_td + p.rho * ip * l / 12.0 / 2.0;
    assert!(close(
        s.top_drive_torque(&ramp) - s.top_drive_torque(&u),
        j_top * 0.5,
        1e-12
    ));
}

#[test]
fn hook_load_is_the_weight_less_the_bottom_force() {
    let F0 = 1e5;
    let g = 9.81;
    // Models 0, 1: from a start without F_top0, the hook at U_hook0 = 2 m, at rest.
    let mut p = params(0.0, 0.0, 0.0);
    p.U_hook0 = 2.0;
    let u0 = Inputs {
        J: [0.0, 0.0, 0.0, 1.11e4],
        ..Default::default()
    };
    let u = Inputs {
        F_top0: Linear::constant(F0),
        ..u0
    };
    let mut s = DrillString::new(&p, &u0, 0.0).unwrap();
    assert!(close(s.hook_load(&u0), p.m_a * g, 1e-14));
    run(&mut s, &u, 1.0, 300);
    assert!(close(s.hook_load(&u), p.m_a * g - F0, 1e-10));
    assert!(close(s.end(&u).U, 2.0 + (p.m_a * g - F0) / p.k_a, 1e-12));

    // Model 2, default geometry (pipe over collars): the weight of both sections; the bottom's
    // position from the stretch of each section under the weight below it, exact for the
    // lumped string (the midpoint rule of a linear tension).
    let mut p = params(2.0, 0.0, 0.0);
    p.N = 20.0;
    let mut s = DrillString::new(&p, &u0, 0.0).unwrap();
    run(&mut s, &u, 1.0, 400);
    let area = |od: f64, id: f64| PI / 4.0 * (od * od - id * id);
    let (ap, ac) = (area(p.OD_pipe, p.ID_pipe), area(p.OD_collar, p.ID_collar));
    let (wp, wc) = (p.rho * g * ap * p.L_pipe, p.rho * g * ac * p.L_collar);
    let hl = s.hook_load(&u);
    println!("model 2: hook load {hl}, closed form {}", wp + wc - F0);
    assert!(close(hl, wp + wc - F0, 1e-9));
    let stretch = (wc - F0 + wp / 2.0) * p.L_pipe / (p.E * ap) + (wc / 2.0 - F0) * p.L_collar / (p.E * ac);
    assert!(
        close(s.end(&u).U - p.U_hook0, stretch, 1e-9),
        "{} vs {stretch}",
        s.end(&u).U
    );

    // Moving down at v with mud drag c per metre: the hook holds c L v less.
    let p = uniform(0.0, 0.0, 12.0);
    let v = 0.01;
    let uv = Inputs {
        v_hook: Linear::constant(v),
        ..u
    };
    let mut s = DrillString::new(&p, &u0, 0.0).unwrap();
    run(&mut s, &uv, 1.0, 400);
    let w = p.rho * g * pipe_sections(&p).1 * p.L_pipe;
    assert!(close(s.hook_load(&uv), w - F0 - p.c_mud_a * p.L_pipe * v, 1e-9));
    assert!(close(s.end(&uv).v, v, 1e-9));
}

/// `new`'s start stays steady under inputs that balance it: after a step the angles have moved
/// by omega0 h and the positions by v h, speeds and accelerations unchanged (zero).
#[test]
fn the_start_is_a_steady_state() {
    let (omega0, v, T0, F0) = (1.5, 0.004, 2500.0, 8e4);
    for model in [0.0, 1.0, 2.0] {
        for (top, hook) in [(0.0, 0.0), (1.0, 1.0)] {
            let mut p = params(model, top, hook);
            p.N = 10.0;
            p.c_mud_t = 0.3;
            p.c_mud_a = 4.0;
            let (ground_t, weight, drag) = if model == 2.0 {
                let l = p.L_pipe + p.L_collar;
                let area = |od: f64, id: f64| PI / 4.0 * (od * od - id * id);
                let w =
                    p.rho * p.g * (area(p.OD_pipe, p.ID_pipe) * p.L_pipe + area(p.OD_collar, p.ID_collar) * p.L_collar);
                (p.c_r + p.c_mud_t * l, w, p.c_mud_a * l)
            } else {
                (p.c_r, p.m_a * p.g, 0.0)
            };
            let u = Inputs {
                omega_td: Linear::constant(omega0),
                T_td: Linear::constant(T0 + omega0 * ground_t),
                v_hook: Linear::constant(v),
                F_hook: Linear::constant(weight - F0 - drag * v),
                T_top0: Linear::constant(T0),
                F_top0: Linear::constant(F0),
                J: [200.0, 30.0, 25.0, 1e4],
            };
            let s0 = DrillString::new(&p, &u, omega0).unwrap();
            let e0 = s0.end(&u);
            assert!(e0.alpha.abs() < 1e-9 && e0.a.abs() < 1e-9, "{e0:?}");
            let mut s = s0.clone();
            let h = 0.3;
            run(&mut s, &u, h, 1);
            let e = s.end(&u);
            let label = format!("model {model}, top {top}, hook {hook}");
            assert!(
                close(e.Phi, e0.Phi + omega0 * h, 1e-10),
                "{label}: {} {}",
                e.Phi,
                e0.Phi + omega0 * h
            );
            assert!(close(e.U, e0.U + v * h, 1e-10), "{label}");
            assert!(close(e.omega, omega0, 1e-10) && close(e.v, v, 1e-9), "{label}: {e:?}");
            assert!(close(s.top_drive_torque(&u), T0 + omega0 * ground_t, 1e-10), "{label}");
            assert!(close(s.hook_load(&u), weight - F0 - drag * v, 1e-10), "{label}");
        }
    }
}

#[test]
fn a_state_round_trips() {
    let p = params(2.0, 1.0, 1.0);
    let u = Inputs {
        T_td: Linear {
            value: 5e3,
            rate: 100.0,
        },
        J: [200.0, 30.0, 25.0, 1e4],
        ..Default::default()
    };
    let mut a = DrillString::new(&p, &u, 1.0).unwrap();
    a.step(&u, 0.01).unwrap();
    let mut b = DrillString::with_state(&p, a.state()).unwrap();
    a.step(&u, 0.01).unwrap();
    b.step(&u, 0.01).unwrap();
    assert_eq!(a.state(), b.state());
    // 4 (N + 1) + 2 propagated values and the held top-drive speed.
    assert_eq!(a.state().len(), 4 * 51 + 2 + 1);
}

#[test]
fn a_string_is_clone_debug_and_send() {
    fn check<T: Clone + std::fmt::Debug + Send + Sync>() {}
    check::<DrillString>();
}
