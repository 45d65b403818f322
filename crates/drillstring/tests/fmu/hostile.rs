//! DrillString.fmu on the workspace's hostile host (`crates/fmi-host`, which ASST.fmu's suite uses
//! too): the categories that need nothing of this FMU and the FMI 2.0 state machine, then its own:
//! each bad call answered with fmi2Error (fmi2Fatal only for an internal panic) and exactly one log
//! line, the instance left in the error state. The parameters without physical meaning are those
//! that `drillstring_model::Params::validate` refuses; the interface inertia of the tool must keep
//! the lowest element's mass matrix positive definite; every call is timed against the host's guard
//! (the largest string in tests/bounded_work.rs, a test binary of its own, so that no other test
//! competes for the cores while it is timed).
//!
//! Run with `--nocapture` to see the number of bad calls per category and the slowest calls.

use fmi_host::fmu_states::{self, Source};
use fmi_host::*;

use crate::fmu;

/// Table entries with one parameter changed (value, why); the Integer ones go through
/// fmi2SetInteger, which does not check the XML's min and max: validation at
/// fmi2ExitInitializationMode refuses them.
#[rustfmt::skip]
const WITHOUT_MEANING: &[(&str, f64, &str)] = &[
    ("N", 0.0, "no element"), ("N", 201.0, "above MAX_N = 200"), ("N", -1.0, "negative"),
    ("N", 1.0, "one element for pipe and collars"), ("N", i32::MAX as f64, "i32::MAX"),
    ("N", i32::MIN as f64, "i32::MIN"),
    ("model", 3.0, "no model 3"), ("model", -1.0, "negative"), ("top_mode", 2.0, "no mode 2"),
    ("top_mode", -1.0, "negative"), ("hook_mode", 2.0, "no mode 2"), ("hook_mode", 7.0, "no mode 7"),
    ("k_t", 0.0, "stiffness = 0"), ("k_t", -861.5, "stiffness < 0"), ("k_t", -f64::MIN_POSITIVE, "stiffness < 0"),
    ("J_r", 0.0, "inertia = 0"), ("J_b", -471.97, "inertia < 0"), ("J1", 0.0, "inertia = 0"),
    ("J4", -1.0, "inertia < 0"), ("k2", 0.0, "stiffness = 0"), ("k3", -1.0, "stiffness < 0"),
    ("m_a", 0.0, "mass = 0"), ("k_a", 0.0, "stiffness = 0"), ("c_t", -1.0, "damping < 0"),
    ("c_r", -425.0, "damping < 0"), ("c_a", -2e4, "damping < 0"), ("c3", -1.0, "damping < 0"),
    ("ID_pipe", 0.127, "ID = OD"), ("ID_pipe", 0.2, "ID > OD"), ("ID_collar", 0.17145, "ID = OD"),
    ("ID_collar", 1.0, "ID > OD"), ("ID_pipe", -0.1, "ID < 0"), ("OD_pipe", 0.0, "OD = 0"),
    ("OD_collar", 0.05, "OD < ID"), ("rho", -7850.0, "density < 0"), ("rho", 0.0, "density = 0"),
    ("E", 0.0, "modulus = 0"), ("G", -79.3e9, "modulus < 0"), ("zeta_t", -0.04, "damping ratio < 0"),
    ("zeta_a", -1.0, "damping ratio < 0"), ("c_mud_t", -1.0, "damping < 0"), ("g", -9.81, "gravity < 0"),
    ("L_pipe", -1000.0, "length < 0"), ("L_collar", -1.0, "length < 0"), ("J_td", -930.0, "inertia < 0"),
    ("k_t", 1e13, "absurd magnitude"), ("rho", 1e300, "absurd magnitude"), ("U_hook0", -1e300, "absurd magnitude"),
    ("omega0", 1e13, "absurd magnitude"),
];

/// Huge or tiny but accepted magnitudes: the first step is finite or refused with one line.
#[rustfmt::skip]
const ABSURD: &[(&str, f64)] = &[
    ("k_t", 1e11), ("k_t", 1e-300), ("J_b", 1e-300), ("J_r", 1e-300), ("c_t", 1e11), ("c_r", 1e11),
    ("m_a", 1e-300), ("k_a", 1e11), ("c_a", 1e11), ("g", 1e11), ("omega0", 1e11), ("U_hook0", 1e11),
    ("J_b", 1e11), ("E", 1e-300), ("G", 1e11), ("rho", 1e-300),
];

#[test]
fn parameters_without_physical_meaning() {
    values::parameters_without_physical_meaning(fmu(), WITHOUT_MEANING, ABSURD);
}

/// What only a combination refuses (no length at all); model 2 with extreme geometry, refused at
/// initialization or stepping finitely; a set passing through a meaningless combination that ends
/// valid.
#[test]
fn parameter_combinations() {
    let mut cat = Category::new(fmu(), "parameter combinations");
    let case = fmu().at(InitializationMode, "no length");
    assert_eq!((case.inst.set("L_pipe", 0.0), case.inst.set("L_collar", 0.0)), (OK, OK));
    let rc = case.inst.exit_init();
    let log = case.inst.take_log();
    if cat.check(
        "no length",
        rc,
        &[ERROR],
        &log,
        "fmi2ExitInitializationMode",
        &[w(&["L_pipe"])],
    ) {
        cat.check_state("no length", &case, Error);
    }
    #[rustfmt::skip]
    let extreme: [&[(&str, f64)]; 10] = [
        &[("model", 2.0), ("N", 1.0)], &[("model", 2.0), ("E", 1e-300)], &[("model", 2.0), ("G", 1e-300)],
        &[("model", 2.0), ("rho", 1e-300)], &[("model", 2.0), ("rho", 1e-100)], &[("model", 2.0), ("rho", 1e-12)],
        &[("model", 2.0), ("ID_pipe", 0.0), ("OD_pipe", 1e-300)], &[("model", 2.0), ("zeta_t", 1e11)],
        &[("model", 2.0), ("L_pipe", 1e-300)], &[("model", 2.0), ("L_collar", 0.0), ("L_pipe", 1e11)],
    ];
    for set in extreme {
        let (last, _) = *set.last().unwrap();
        // A tiny L_pipe makes the axial stiffness E A / L overflow: the model names E (with its
        // value), the factor it checks, not the length.
        let names = if last == "L_pipe" {
            vec!["L_pipe", "E"]
        } else {
            vec![last]
        };
        values::accepted_or_refused(&mut cat, &format!("{set:?}"), set, &names);
    }
    let i = fmu().initialized(
        "transient",
        None,
        &[("ID_pipe", 0.2), ("OD_pipe", 0.25), ("model", 2.0)],
    );
    assert_eq!(i.step_from(0.0), OK, "{:?}", i.log());
    cat.tried += 1;
    cat.finish();
}

/// Model 1 with the hook in load mode and a coupling interface inertia, three steps, and input
/// derivatives set for the next step: every part of the adapter's state in use.
fn drive(i: &Inst) {
    for (k, (name, v)) in [("T_top0", 2e3), ("F_top0", 1e4), ("F_hook", 2.5e5), ("omega_td", 6.0)]
        .into_iter()
        .enumerate()
    {
        assert_eq!(i.set(name, v), OK);
        assert_eq!(i.do_step(k as f64 * DT, DT), OK, "{:?}", i.log());
    }
    let vrs = [fmu().md.vr("omega_td"), fmu().md.vr("T_top0")];
    let (orders, values) = ([1, 1], [0.5, -20.0]);
    // SAFETY: arrays of two elements.
    let rc = i.call("fmi2SetRealInputDerivatives", |f, c| unsafe {
        (f.set_real_input_derivatives)(c, vrs.as_ptr(), 2, orders.as_ptr(), values.as_ptr())
    });
    assert_eq!(rc, OK, "{:?}", i.log());
}

const SOURCE: Source = Source {
    params: &[
        ("model", 1.0),
        ("hook_mode", 1.0),
        ("J_tt", 100.0),
        ("J_tu", 1.5),
        ("J_ut", 1.5),
        ("J_uu", 500.0),
    ],
    drive,
};

#[test]
fn bad_serialized_states() {
    fmu_states::bad_serialized_states(fmu(), Some(&SOURCE));
}

/// Interface inertias for which the lowest element's mass matrix is not positive definite: refused
/// by the step that would use them (or by fmi2ExitInitializationMode when set before it), naming
/// the input and its value, for each model; the instance is then in the error state.
#[test]
fn an_indefinite_interface_inertia_is_refused() {
    let mut cat = Category::new(fmu(), "indefinite interface inertia");
    type Set = &'static [(&'static str, f64)];
    let bad: [(Set, &str, f64); 6] = [
        (&[("J_tt", -1e6)], "J_tt", -1e6),
        (&[("J_tt", -471.9698)], "J_tt", -471.9698),
        (&[("J_uu", -1e9)], "J_uu", -1e9),
        (&[("J_tu", 1e6), ("J_ut", 1e6)], "J_tu", 1e6),
        (&[("J_tu", 1.0), ("J_ut", 1e9)], "J_ut", 1e9),
        (&[("J_tt", -1e6), ("J_uu", -1e9)], "J_tt", -1e6),
    ];
    for model in [0.0, 1.0, 2.0] {
        for (set, name, value) in bad {
            if model != 0.0 && name == "J_tt" && value == -471.9698 {
                continue; // that is model 0's J_b exactly
            }
            let words = [w(&[name]), value_words(value)];
            // (where set, then the call that must refuse it)
            for when in ["after a step", "before the first step", "in initialization mode"] {
                let id = format!("model {model}: {set:?} {when}");
                let inst = fmu().inst(&id);
                assert_eq!(inst.setup(0.0, None), OK);
                assert_eq!(inst.enter_init(), OK);
                assert_eq!(inst.set("model", model), OK);
                if when != "in initialization mode" {
                    assert_eq!(inst.exit_init(), OK, "{id}: {:?}", inst.log());
                }
                let t = if when == "after a step" { DT } else { 0.0 };
                if t > 0.0 {
                    assert_eq!(inst.step_from(0.0), OK);
                }
                for (p, v) in set {
                    assert_eq!(inst.set(p, *v), OK, "{id}: {:?}", inst.log());
                }
                inst.take_log();
                let (rc, fname) = if when == "in initialization mode" {
                    (inst.exit_init(), "fmi2ExitInitializationMode")
                } else {
                    (inst.do_step(t, DT), "fmi2DoStep")
                };
                let log = inst.take_log();
                let case = Case {
                    inst,
                    t,
                    snapshot: std::ptr::null_mut(),
                };
                if cat.check(&id, rc, &[ERROR], &log, fname, &words) {
                    cat.check_state(&id, &case, Error);
                }
            }
        }
    }
    cat.finish();
}

/// Input derivatives the string does not take: of order 2 (the inputs are linear over a step).
#[test]
fn input_derivatives_not_taken() {
    let mut cat = Category::new(fmu(), "input derivatives not taken");
    let md = &fmu().md;
    for v in md.by("Real", "input") {
        let (vr, words) = (v.vr, vec![w(&[&v.name]), w(&["2"])]);
        cat.on(
            &format!("d2/dt2 {}", v.name),
            StepComplete,
            "fmi2SetRealInputDerivatives",
            &words,
            |case| {
                // SAFETY: one-element arrays.
                case.inst.call("fmi2SetRealInputDerivatives", |f, c| unsafe {
                    (f.set_real_input_derivatives)(c, &vr, 1, &2, &1.0)
                })
            },
        );
    }
    cat.finish();
}

/// The first derivatives of the inputs held over a step (the interface inertia, the tool's means
/// over the last step) are accepted, as canInterpolateInputs promises for every Real input, and
/// ignored: one line at the debug category logAll says so, and the step is bit for bit the step
/// without them.
#[test]
fn derivatives_of_held_inputs_are_accepted_and_ignored() {
    let md = &fmu().md;
    let outputs = |ignored: Option<(&str, f64)>| {
        let i = fmu().try_inst("held", true).expect("instantiate");
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), OK);
        assert_eq!(i.step_from(0.0), OK);
        i.take_log();
        if let Some((name, value)) = ignored {
            let vr = md.vr(name);
            // SAFETY: one-element arrays.
            let rc = i.call("fmi2SetRealInputDerivatives", |f, c| unsafe {
                (f.set_real_input_derivatives)(c, &vr, 1, &1, &value)
            });
            assert_eq!(rc, OK, "{name}: {:?}", i.log());
            let log = i.take_log();
            assert_eq!(log.len(), 1, "{name}: {log:?}");
            let line = &log[0];
            assert_eq!((line.status, line.category.as_str()), (OK, "logAll"), "{line:?}");
            for word in ["fmi2SetRealInputDerivatives", name, &format!("{value:?}"), "ignored"] {
                assert!(line.text.contains(word), "{word:?} in {line:?}");
            }
        }
        assert_eq!(i.do_step(DT, DT), OK, "{:?}", i.log());
        let (s, y) = i.outputs();
        assert_eq!(s, OK);
        y
    };
    let plain = outputs(None);
    for name in ["J_tt", "J_tu", "J_ut", "J_uu", "T_top_mean", "F_top_mean"] {
        // Any value, also one far beyond what a used derivative may be (OMSimulator's divided
        // difference of a mean over its last step of 1e-13 s was 4.6e15 N/s).
        for value in [123.0, 4.6e15] {
            let y = outputs(Some((name, value)));
            assert!(
                y.iter().zip(&plain).all(|(a, b)| a.to_bits() == b.to_bits()),
                "{name}: {y:?} vs {plain:?}"
            );
        }
    }
    assert_no_violations();
}
