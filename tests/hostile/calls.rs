//! The ASST's own categories of bad calls: the parameter sets of Table 2 without physical meaning
//! (r_i <= 0, a mass <= 0, absurd magnitudes), bad serialized states of its FMU state, and calls
//! made slow on purpose.

use crate::fmu;
use fmi_host::{Category, ERROR, OK, fmu_states, values, w};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// Table 2 with one parameter changed: each is refused, either at once by fmi2SetReal or, since
/// parameters may pass through meaningless combinations while they are set one by one, at
/// fmi2ExitInitializationMode; either way with one error line naming the parameter and its value.
/// Absurd magnitudes that the parameter check lets through must still fail cleanly: refused at
/// initialization, or the first step refused with one line (the solver's cap on events per
/// step), never a NaN, never a hang.
#[test]
fn parameter_sets_without_physical_meaning() {
    let atan_mu = 0.19f64.atan();
    let cases: &[(&str, f64, &str)] = &[
        ("M_b", 0.0, "mass = 0"),
        ("M_b", -1.11e4, "mass < 0"),
        ("M_b", -f64::MIN_POSITIVE, "mass < 0"),
        ("I_b", 0.0, "inertia = 0"),
        ("I_b", -60.8, "inertia < 0"),
        ("K_b", 0.0, "stiffness = 0"),
        ("K_b", -9.5e5, "stiffness < 0"),
        ("r_s", 0.0, "r_s = 0 (r_i = 0)"),
        ("r_s", -0.081, "r_s < 0 (r_i < 0)"),
        ("theta", atan_mu, "theta = phi_mu: r_i = 0"),
        ("theta", 0.1, "theta < phi_mu: r_i < 0"),
        ("theta", 0.0, "theta = 0"),
        ("theta", -FRAC_PI_4, "theta < 0"),
        ("theta", FRAC_PI_2, "theta = pi/2: alpha infinite"),
        ("theta", 2.0, "theta > pi/2"),
        ("mu", 1.5, "mu > tan(theta): r_i < 0"),
        ("mu", 1.0, "mu = tan(theta): r_i = 0"),
        ("mu", -0.19, "mu < 0"),
        ("D_b", -1.0, "damping < 0"),
        ("P", -1e5, "pre-load < 0"),
        ("g", -9.81, "gravity < 0"),
    ];
    #[rustfmt::skip]
    let absurd: &[(&str, f64)] = &[
        ("K_b", 1e308), ("K_b", 1e30), ("K_b", 1e12), ("D_b", 1e308), ("D_b", 1e12), ("P", 1e300),
        ("P", 1e12), ("I_b", 1e-300), ("I_b", 1e308), ("I_b", 1e12), ("M_b", 1e12), ("M_b", 1e308),
        ("M_b", f64::MAX), ("g", 1e308), ("r_s", 1e200), ("r_s", 1e12),
    ];
    values::parameters_without_physical_meaning(fmu(), cases, absurd);
}

/// A set that passes through a meaningless combination but ends valid is accepted: theta first
/// below atan(mu), then mu lowered below tan(theta).
#[test]
fn a_transient_meaningless_combination_is_accepted() {
    let i = fmu().inst("transient-combination");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_init(), OK);
    let rc1 = i.set_real("theta", 0.15);
    let rc2 = i.set_real("mu", 0.1);
    assert_eq!((rc1, rc2), (OK, OK), "{:?}", i.log());
    assert_eq!(i.exit_init(), OK, "theta 0.15 > atan(0.1) is valid: {:?}", i.log());
}

/// The tool's state after the first step of the paper's loading, truncated, flipped, forged.
#[test]
fn bad_serialized_states() {
    fmu_states::bad_serialized_states(fmu(), None);
}

/// Calls made slow on purpose: parameters, inputs and input derivatives a host sets directly,
/// then one long or busy step. Each call is either done within the host's limit on every call
/// (one second) or refused with one line that names fmi2DoStep and says what to do; never a
/// silent multi-second computation.
#[test]
fn calls_made_slow_on_purpose() {
    let mut cat = Category::new(fmu(), "slow calls");
    // A light tool with a natural frequency just below MAX_OMEGA_N = 1e5 rad/s: with M_b = 1 kg
    // and I_b = 0.1 kg m^2, M_eq = 0.1045 kg m^2 and alpha r_i = 0.004466 m^2/rad, so
    // omega_n = sqrt(K_b alpha r_i / M_eq) = 0.95e5 rad/s at K_b = 2.11e11 N/m.
    let fast: &'static [(&'static str, f64)] = &[("M_b", 1.0), ("I_b", 0.1), ("K_b", 2.11e11)];
    let fast_damped: &'static [(&'static str, f64)] = &[("M_b", 1.0), ("I_b", 0.1), ("K_b", 2.11e11), ("D_b", 1e12)];
    type Params = &'static [(&'static str, f64)];
    let cases: [(&str, Params, f64, bool); 7] = [
        ("fastest tool, one step of 100 s", fast, 100.0, false),
        ("fastest tool, one step of 0.1 s", fast, 0.1, true),
        ("Table 2, held loads, one step of 1e4 s", &[], 1e4, false),
        ("Table 2, one step of 1e5 s", &[], 1e5, false),
        ("K_b = 1e-300, one step of 1e6 s", &[("K_b", 1e-300)], 1e6, true),
        ("D_b = 1e12, one step of 100 s", &[("D_b", 1e12)], 100.0, true),
        ("fastest tool, D_b = 1e12, step 1 s", fast_damped, 1.0, true),
    ];
    for (id, params, h, must_run) in cases {
        let i = fmu().inst(id);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        for (name, v) in params {
            assert_eq!(i.set_real(name, *v), OK, "{id}: {name}");
        }
        // Loads above the activation torque: the tool keeps switching.
        assert_eq!(i.set_real("T_b", 9e3), OK);
        assert_eq!(i.exit_init(), OK, "{id}: {:?}", i.log());
        let rc = i.do_step(0.0, h);
        let log = i.take_log();
        let words = [w(&["shorter steps", "steps of at most"])];
        if must_run {
            cat.check(id, rc, &[OK], &log, "fmi2DoStep", &[]);
        } else {
            cat.check(id, rc, &[ERROR], &log, "fmi2DoStep", &words);
        }
        // Input derivatives of absurd size on the fastest tool: 1 ms steps stay bounded.
        let j = fmu().inst(id);
        assert_eq!(j.setup(0.0, None), OK);
        assert_eq!(j.enter_init(), OK);
        for (name, v) in fast {
            assert_eq!(j.set_real(name, *v), OK);
        }
        assert_eq!(j.exit_init(), OK);
        let vrs = [fmu().md.vr("Phi_t"), fmu().md.vr("T_b")];
        for (k, d) in [1e12, -1e12, 1e9].into_iter().enumerate() {
            let (orders, values) = ([1, 2], [d, d]);
            // SAFETY: arrays of two elements.
            let rc = j.call("fmi2SetRealInputDerivatives", |f, c| unsafe {
                (f.set_real_input_derivatives)(c, vrs.as_ptr(), 2, orders.as_ptr(), values.as_ptr())
            });
            assert_eq!(rc, OK);
            let rc = j.do_step(k as f64 * 1e-3, 1e-3);
            let log = j.take_log();
            cat.check(
                &format!("{id}: derivatives {d:e}"),
                rc,
                &[OK, ERROR],
                &log,
                "fmi2DoStep",
                &[],
            );
            if rc != OK {
                break;
            }
        }
    }
    cat.finish();
}
