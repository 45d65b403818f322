//! The tool's stops' impulses (inputs T_stops_mean, F_stops_mean, from ASST's outputs of the same
//! names): set after a step, the lowest element takes the opposite of h times them at once and
//! alone, its speeds jumping by that over its inertia and mass (I_low, M_low) at the
//! communication point, its positions not; a second set replaces the first. (Coupled, the total
//! momentum stays exact: tests/python/test_coupling.py.)
#![allow(non_snake_case)]

use drillstring::{StringFmu, VARIABLES};
use fmi2::FmuModel;
use fmi2::variables::{Variable, find_by_name};

fn var(name: &str) -> &'static Variable {
    &VARIABLES[find_by_name(&VARIABLES, name).unwrap_or_else(|| panic!("no {name}"))]
}

const H: f64 = 1e-3;

fn stepped(params: &[(&str, f64)]) -> StringFmu {
    let mut m = StringFmu::new();
    m.setup(0.0);
    for &(name, v) in params {
        if var(name).ty == fmi2::variables::VarType::Integer {
            m.set_integer(var(name), v as i32).unwrap();
        } else {
            m.set_real(var(name), v).unwrap();
        }
    }
    m.set_real(var("omega_td"), 2.0).unwrap();
    m.exit_initialization().unwrap();
    m.do_step(0.0, H).unwrap();
    m
}

#[test]
fn the_lowest_element_takes_the_stops_impulse_at_once_and_alone() {
    for params in [
        &[("omega0", 2.0)][..],
        &[("model", 2.0), ("N", 6.0), ("omega0", 2.0)][..],
    ] {
        let mut m = stepped(params);
        let (i_low, m_low) = (m.get_real(var("I_low")).unwrap(), m.get_real(var("M_low")).unwrap());
        let before = [m.get_real(var("omega_end")).unwrap(), m.get_real(var("v_end")).unwrap()];
        let phi = m.get_real(var("Phi_end")).unwrap();
        for (t_stops, f_stops) in [(-2.0e4, -1.5e6), (-3.0e4, -0.5e6)] {
            m.set_real(var("T_stops_mean"), t_stops).unwrap();
            m.set_real(var("F_stops_mean"), f_stops).unwrap();
            let now = [m.get_real(var("omega_end")).unwrap(), m.get_real(var("v_end")).unwrap()];
            let want = [before[0] - H * t_stops / i_low, before[1] - H * f_stops / m_low];
            for k in 0..2 {
                assert!(
                    (now[k] - want[k]).abs() < 1e-12 * want[k].abs().max(1.0),
                    "{params:?}: {now:?} vs {want:?}"
                );
            }
            assert_eq!(m.get_real(var("Phi_end")).unwrap(), phi, "positions do not jump");
        }
    }
}

#[test]
fn the_pendulums_lowest_element_is_its_bha() {
    let m = &mut stepped(&[("J_b", 411.1698), ("m_a", 3e4)]);
    assert_eq!(m.get_real(var("I_low")).unwrap(), 411.1698);
    assert_eq!(m.get_real(var("M_low")).unwrap(), 3e4);
}
