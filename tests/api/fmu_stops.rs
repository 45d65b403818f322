//! The ASST FMU's side of a stop against a top of finite inertia (I_t, M_t): the stops' share of
//! the momentum passed up (T_stops_mean, F_stops_mean) is the lower part's momentum jump at the
//! impact over h, and a master that states the next sample of the top without the jump (one that
//! has not taken the stop's momentum yet) gets the step of one that states it with the jump. The
//! expected values come from the momentum balance of the impact (I_t omega_t + I_b omega_b kept).

use asst::{ToolFmu, VARIABLES};
use fmi2::FmuModel;
use fmi2::variables::{Variable, find_by_name};

fn var(name: &str) -> &'static Variable {
    &VARIABLES[find_by_name(&VARIABLES, name).unwrap_or_else(|| panic!("no {name}"))]
}

const I_T: f64 = 411.0;
const M_T: f64 = 3e4;
const H: f64 = 1e-3;
const OMEGA: f64 = 2.0;

/// A tool driven at OMEGA by a top stated with its velocity, given an activating kick, stepped
/// until the first step that holds a return; returns the FMU after that step and the step's start.
fn through_a_return() -> (ToolFmu, f64) {
    let mut m = ToolFmu::new();
    m.setup(0.0);
    for (name, v) in [
        ("I_t", I_T),
        ("M_t", M_T),
        ("omega_t_start", OMEGA),
        ("W_b", 8e4),
        ("T_b", 6e3),
    ] {
        m.set_real(var(name), v).unwrap();
    }
    m.exit_initialization().unwrap();
    let mut t = 0.0;
    let mut returns = 0.0;
    for k in 0..3000 {
        // A kick of the top's speed at 0.2 s activates the tool; it comes back within a second.
        let w = if k >= 200 { OMEGA + 0.8 } else { OMEGA };
        let phi = OMEGA * t + if k >= 200 { 0.8 * (t - 0.2) } else { 0.0 };
        m.set_real(var("Phi_t"), phi).unwrap();
        m.set_input_derivative(var("Phi_t"), 1, w).unwrap();
        m.do_step(t, t + H).unwrap();
        t += H;
        let now = f64::from(m.get_integer(var("n_returns")).unwrap());
        if now > returns {
            return (m, t - H);
        }
        returns = now;
    }
    panic!("no return in 3 s");
}

#[test]
fn the_stops_share_of_the_momentum_is_the_lower_parts_jump_at_the_impact() {
    let (mut m, _) = through_a_return();
    let t_stops = m.get_real(var("T_stops_mean")).unwrap();
    let f_stops = m.get_real(var("F_stops_mean")).unwrap();
    // The lower part came back faster than the top and stopped against it: it gave momentum up.
    assert!(t_stops < 0.0 && f_stops < 0.0, "{t_stops} {f_stops}");
    // After the return it moves with the top; before it, dPhi' was v < 0. Its speed jumped by
    // I_t v / (I_t + I_b) (the top's by -I_b v / (I_t + I_b)): the stops' share h T_stops_mean is
    // I_b times that (I_b = 60.8, M_b = 1.11e4), and axially M_b M_t alpha v / (M_t + M_b).
    let (i_b, m_b) = (60.8, 1.11e4);
    let alpha = 0.081 * std::f64::consts::FRAC_PI_4.tan();
    let v = H * t_stops * (I_T + i_b) / (I_T * i_b);
    let axial = m_b * M_T * alpha * v / (M_T + m_b) / H;
    assert!(
        (f_stops - axial).abs() < 1e-9 * axial.abs(),
        "F_stops_mean {f_stops} vs {axial} from T_stops_mean"
    );
    assert!(v < -0.01, "the return's speed {v}");
    // The next step holds no stop: the shares are 0 again.
    let t = 1.0;
    m.set_real(var("Phi_t"), 0.0).unwrap();
    m.do_step(t, t + H).ok();
    let after = m.get_real(var("T_stops_mean")).unwrap();
    assert_eq!(after, 0.0);
}

#[test]
fn a_master_that_states_the_top_before_its_jump_gets_the_step_of_one_that_states_it_after() {
    let (base, t0) = through_a_return();
    let t1 = t0 + H;
    // The top's jump at the stop: the lower part's momentum jump, h T_stops_mean, over -I_t.
    let mut probe = base.clone();
    let jump = -H * probe.get_real(var("T_stops_mean")).unwrap() / I_T;
    assert!(jump > 1e-3, "the top sped up at the stop: {jump}");
    let own = probe.get_real(var("omega_b")).unwrap(); // at rest with the top after the return
    let run = |w: f64| {
        let mut m = base.clone();
        m.set_real(var("Phi_t"), OMEGA * t1 + 0.8 * (t1 - 0.2)).unwrap();
        m.set_input_derivative(var("Phi_t"), 1, w).unwrap();
        let t_e = m.get_real(var("T_e")).unwrap();
        m.do_step(t1, t1 + H).unwrap();
        (
            t_e,
            m.get_real(var("omega_b")).unwrap(),
            m.get_integer(var("n_activations")).unwrap(),
        )
    };
    let (with, without) = (run(own), run(own - jump));
    assert!(
        (with.0 - without.0).abs() < 1e-6 * with.0.abs(),
        "T_e {} vs {}",
        with.0,
        without.0
    );
    assert!((with.1 - without.1).abs() < 1e-9, "omega_b {} vs {}", with.1, without.1);
    assert_eq!(with.2, without.2);
    // A master two jumps off is not lagging: its velocity is a correction, spread over the step.
    let off = run(own - 2.0 * jump);
    assert!(
        (off.0 - with.0).abs() > 1.0,
        "a real mismatch moves T_e: {} vs {}",
        off.0,
        with.0
    );
}
