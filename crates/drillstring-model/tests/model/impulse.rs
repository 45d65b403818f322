//! `DrillString::apply_impulse`: the momentum a master gives the lower end, shared with the tool
//! through the interface inertia, against the momentum balance (M + J) \[jump\] = impulse, M the lowest element's inertia and mass from the sources and the geometry.
#![allow(non_snake_case)]

use drillstring_model::{DrillString, Inputs, Params};
use std::f64::consts::PI;

#[test]
fn an_impulse_changes_the_momentum_of_the_lower_end_and_the_tool_by_itself() {
    for (model, J) in [
        (0.0, [60.8, 0.0, 0.0, 1.11e4]),
        (1.0, [35.2, -120.0, -95.0, 2.4e3]),
        (2.0, [60.8, -80.0, -80.0, 1.11e4]),
    ] {
        let mut p = Params::defaults();
        p.model = model;
        p.N = 10.0;
        let u = Inputs { J, ..Inputs::default() };
        let mut s = DrillString::new(&p, &u, 2.0).unwrap();
        let before = s.end(&u);
        let impulse = [37.0, -410.0];
        s.apply_impulse(impulse, &J).unwrap();
        let after = s.end(&u);
        let (dw, dv) = (after.omega - before.omega, after.v - before.v);
        // The lowest element's inertia and mass: J_b and m_a (model 0), J4 and m_a (model 1), half
        // a collar element of 100 m (model 2: 2 of the 10 elements on 200 m of collars).
        let (m_t, m_a) = match model as i32 {
            0 => (p.J_b, p.m_a),
            1 => (p.J4, p.m_a),
            _ => {
                let ip = PI / 32.0 * (p.OD_collar.powi(4) - p.ID_collar.powi(4));
                let a = PI / 4.0 * (p.OD_collar.powi(2) - p.ID_collar.powi(2));
                (p.rho * ip * 50.0, p.rho * a * 50.0)
            }
        };
        let balance = [(m_t + J[0]) * dw + J[1] * dv, J[2] * dw + (m_a + J[3]) * dv];
        for k in 0..2 {
            assert!(
                (balance[k] - impulse[k]).abs() <= 1e-12 * impulse[k].abs(),
                "model {model}: {balance:?} against {impulse:?}"
            );
        }
        assert_eq!((after.Phi, after.U), (before.Phi, before.U), "positions do not jump");
    }
}

#[test]
fn an_impulse_with_an_indefinite_interface_inertia_is_refused_by_name() {
    let p = Params::defaults();
    let mut s = DrillString::new(&p, &Inputs::default(), 0.0).unwrap();
    let e = s.apply_impulse([1.0, 1.0], &[-1e6, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(e.contains("J_tt") && e.contains("-1000000"), "{e}");
}
