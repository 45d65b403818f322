//! BitRock.fmu on the workspace's hostile host (`crates/fmi-host`, which ASST.fmu's suite uses
//! too): the categories that need nothing of this FMU and the FMI 2.0 state machine, then its own:
//! each bad call answered with fmi2Error (fmi2Fatal only for an internal panic) and exactly one log
//! line, the instance left in the error state. The parameters without physical meaning are those
//! that `bitrock_model::Params::validate` refuses; every call is timed against the host's guard,
//! also a long run of the cutting law whose rock surface holds its most points.
//!
//! Run with `--nocapture` to see the number of bad calls per category.

use fmi_host::fmu_states::{self, Source};
use fmi_host::*;

use crate::fmu;

// The categories that need nothing of this FMU but its XML, and the state machine.
fmi_host::generic_tests!(fmu);
use std::time::Instant;

/// Table entries with one parameter changed (value, why); `law` and `n_blades` are Integer,
/// set through fmi2SetInteger (which does not check the XML's min and max): validation at
/// fmi2ExitInitializationMode refuses them.
#[rustfmt::skip]
const WITHOUT_MEANING: &[(&str, f64, &str)] = &[
    ("law", 2.0, "no law 2"), ("law", -1.0, "negative"), ("law", i32::MAX as f64, "i32::MAX"),
    ("n_blades", 0.0, "no blade"), ("n_blades", -4.0, "negative"), ("n_blades", 1001.0, "above 1000"),
    ("n_blades", i32::MIN as f64, "i32::MIN"),
    ("v_f", 0.0, "Stribeck velocity = 0"), ("R_b", 0.0, "bit radius = 0"), ("omega_eps", 0.0, "no regularization"),
    ("a", 0.0, "bit radius = 0"), ("zeta", 0.0, "zeta = 0"), ("mu_sb", 0.4, "mu_sb < mu_cb"),
    ("mu_cb", 0.9, "mu_cb > mu_sb"), ("mu_sb", 0.0, "mu_sb = 0 < mu_cb"),
    ("c_b", -50.0, "damping < 0"), ("mu_cb", -0.5, "friction < 0"), ("gamma_b", -0.9, "decay < 0"),
    ("v_f", -1.0, "velocity < 0"), ("W_ob", -5e4, "weight < 0"), ("k_rock", -1.0, "stiffness < 0"),
    ("c_rock", -1.0, "damping < 0"), ("rop", -1.0, "rate < 0"), ("epsilon", -60e6, "energy < 0"),
    ("sigma", -1.0, "strength < 0"), ("l", -11e-3, "length < 0"), ("mu", -0.6, "friction < 0"),
    ("gamma", -1.0, "gamma < 0"), ("d0", -1.0, "depth < 0"), ("zeta", -0.6, "zeta < 0"),
    ("W_ob", 1e13, "absurd magnitude"), ("epsilon", 1e300, "absurd magnitude"), ("a", -1e300, "absurd magnitude"),
];

/// Huge or tiny but accepted magnitudes: the first step is finite or refused with one line.
#[rustfmt::skip]
const ABSURD: &[(&str, f64)] = &[
    ("W_ob", 1e11), ("k_rock", 1e11), ("c_rock", 1e11), ("c_b", 1e11), ("omega_eps", 1e-300),
    ("v_f", 1e-300), ("R_b", 1e11), ("rop", 1e11), ("gamma_b", 1e11), ("omega_eps", 1e11),
    ("mu_sb", 1e11), ("epsilon", 1e11), ("d0", 1e11),
];

#[test]
fn parameters_without_physical_meaning() {
    values::parameters_without_physical_meaning(fmu(), WITHOUT_MEANING, ABSURD);
}

/// The cutting law with extreme values (refused at initialization, naming a parameter of the
/// product that overflows, or stepping finitely), and sets that pass through a meaningless
/// combination but end valid.
#[test]
fn parameter_combinations() {
    let mut cat = Category::new(fmu(), "parameter combinations");
    type Set = &'static [(&'static str, f64)];
    #[rustfmt::skip]
    let extreme: [(Set, &[&str]); 8] = [
        (&[("law", 1.0), ("omega_eps", 1e-300)], &["omega_eps"]),
        (&[("law", 1.0), ("a", 1e11), ("epsilon", 1e11), ("n_blades", 1000.0)], &["n_blades", "a", "epsilon"]),
        (&[("a", 1e11), ("epsilon", 1e11), ("n_blades", 1000.0), ("omega_eps", 1e-300)], &["omega_eps", "a"]),
        (&[("W_ob", 1e11), ("R_b", 1e11), ("mu_sb", 1e11), ("omega_eps", 1e-300)], &["omega_eps", "W_ob", "R_b"]),
        (&[("law", 1.0), ("n_blades", 1000.0), ("d0", 1e11)], &["d0"]),
        (&[("law", 1.0), ("sigma", 1e11), ("l", 1e11), ("mu", 1e11), ("gamma", 1e11)], &["gamma", "sigma", "l"]),
        (&[("law", 1.0), ("zeta", 1e-300)], &["zeta"]),
        (&[("law", 1.0), ("a", 1e-300)], &["a"]),
    ];
    for (set, names) in extreme {
        values::accepted_or_refused(&mut cat, &format!("{set:?}"), set, names);
    }
    // mu_cb raised above mu_sb first, then mu_sb above it; law 1 with n_blades 0 then 3.
    for set in [
        &[("mu_cb", 0.9), ("mu_sb", 1.0)],
        &[("n_blades", 0.0), ("n_blades", 3.0)],
    ] {
        let i = fmu().initialized("transient", None, &[set[0], set[1], ("law", 1.0)]);
        assert_eq!(i.step_from(0.0), OK, "{:?}", i.log());
        cat.tried += 1;
    }
    cat.finish();
}

/// The bit turning and drilling, `n` steps from t = 0 (0.01 rad and 1 um per step).
fn turn(i: &Inst, n: usize) {
    let vrs: Vec<u32> = ["Phi_bit", "omega_bit", "U_bit", "v_bit"]
        .iter()
        .map(|v| fmu().md.vr(v))
        .collect();
    for k in 0..n {
        let t = k as f64 * DT;
        assert_eq!(i.set_reals(&vrs, &[10.0 * t, 10.0, 1e-4 + 1e-3 * t, 1e-3]), OK);
        assert_eq!(i.do_step(t, DT), OK, "{:?}", i.log());
    }
}

/// The cutting law after 20 steps: a rock surface of 20 points.
const SOURCE: Source = Source {
    params: &[("law", 1.0)],
    drive: |i| turn(i, 20),
};

#[test]
fn bad_serialized_states() {
    fmu_states::bad_serialized_states(fmu(), Some(&SOURCE));
}

/// Bounded work of the cutting law: one blade (the longest surface, one revolution) turned by
/// just over its merge width per step, so that the surface grows to its most points (1026), then
/// on, backwards and forwards; every call within the host's 1 s limit; the full state serialized,
/// restored and stepped. Then calls made slow on purpose: steps of 1e300 s with a drilling rock
/// spring (the weight grows with rop t), refused or finite.
#[test]
fn bounded_work_of_the_longest_rock_surface() {
    let md = &fmu().md;
    let vrs: Vec<u32> = ["Phi_bit", "omega_bit", "U_bit", "v_bit"]
        .iter()
        .map(|v| md.vr(v))
        .collect();
    let i = fmu().initialized("longest surface", None, &[("law", 1.0), ("n_blades", 1.0)]);
    let dphi = 2.0 * std::f64::consts::PI / 1024.0 * 1.01;
    let (started, mut t) = (Instant::now(), 0.0);
    for k in 0..3000 {
        let phi = if k < 2500 {
            k as f64 * dphi
        } else {
            (5000 - k) as f64 * dphi
        };
        assert_eq!(i.set_reals(&vrs, &[phi, 1.0, 1e-4 * k as f64, 1e-4]), OK);
        assert_eq!(i.do_step(t, DT), OK, "step {k}: {:?}", i.log());
        t += DT;
    }
    eprintln!("3000 steps of the longest rock surface: {:?}", started.elapsed());
    let bytes = {
        let mut st = snapshot(&i);
        let mut n = 0usize;
        // SAFETY: the instance's own state, a buffer of its size.
        unsafe {
            assert_eq!(i.call("size", |f, c| (f.serialized_fmu_state_size)(c, st, &mut n)), OK);
            let mut buf = vec![0u8; n];
            assert_eq!(
                i.call("serialize", |f, c| (f.serialize_fmu_state)(c, st, buf.as_mut_ptr(), n)),
                OK
            );
            assert_eq!((fmu().f.free_fmu_state)(i.c, &mut st), OK);
            buf
        }
    };
    assert!(
        bytes.len() > 1000 * 16,
        "the surface is at its longest: {} bytes",
        bytes.len()
    );
    let j = fmu().initialized("restored", None, &[]);
    let mut st = std::ptr::null_mut();
    // SAFETY: bytes.len() readable bytes, a valid out pointer, then the state made.
    unsafe {
        let rc = j.call("deserialize", |f, c| {
            (f.de_serialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut st)
        });
        assert_eq!(rc, OK, "{:?}", j.log());
        assert_eq!(j.call("fmi2SetFMUstate", |f, c| (f.set_fmu_state)(c, st)), OK);
    }
    assert_eq!(j.do_step(t, DT), OK, "{:?}", j.log());
    let mut cat = Category::new(fmu(), "slow calls");
    for (law, h) in [(0.0, 1e300), (0.0, 1e12), (1.0, 1e300)] {
        let id = format!("law {law}, one step of {h:e} s");
        let i = fmu().initialized(&id, None, &[("law", law), ("k_rock", 1e11), ("rop", 1.0)]);
        let rc = i.step_from(0.0);
        assert_eq!(rc, OK, "{:?}", i.log());
        let rc = i.do_step(DT, h);
        let log = i.take_log();
        cat.check(&id, rc, &[OK, ERROR], &log, "fmi2DoStep", &[]);
        if rc == OK {
            let (rc, y) = i.outputs();
            if !(rc == OK || rc == ERROR) || (rc == OK && y.iter().any(|v| !v.is_finite())) {
                cat.fail(&id, format!("outputs {} {y:?}", status_name(rc)));
            }
        }
    }
    let (took, what) = slowest_call();
    eprintln!("the slowest FMI call so far: {what}, {took:?}");
    cat.finish();
}
