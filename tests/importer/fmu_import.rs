//! The packaged FMU through a real importer (the `fmi` crate unzips it, parses the XML and loads
//! binaries/linux64/ASST.so), against the model library driven by the same inputs.

use crate::fmu_host::*;
use asst_model::{Inputs, Loading, Signal, Tool, scenario};

const DT: f64 = 1e-3;

/// The FMU's input model over a step: each input a quadratic from its value and first two
/// derivatives at the step start.
fn quadratic(s: &Signal) -> Signal {
    let [v, d1, d2] = s.eval(0.0);
    Signal::quadratic(v, d1, d2)
}

fn quadratics(i: &Inputs) -> Inputs {
    Inputs {
        Phi_t: quadratic(&i.Phi_t),
        U_t: quadratic(&i.U_t),
        W_b: quadratic(&i.W_b),
        T_b: quadratic(&i.T_b),
    }
}

/// Values, first and second derivatives of the four inputs at their anchor.
fn samples(i: &Inputs) -> [[f64; 4]; 3] {
    let e = [i.Phi_t.eval(0.0), i.U_t.eval(0.0), i.W_b.eval(0.0), i.T_b.eval(0.0)];
    [0, 1, 2].map(|k| [e[0][k], e[1][k], e[2][k], e[3][k]])
}

fn param_list(p: &asst_model::Params) -> Vec<(&'static str, f64)> {
    asst_model::Params::NAMES
        .iter()
        .map(|&n| (n, p.get(n).unwrap()))
        .collect()
}

#[derive(Clone, Debug, PartialEq)]
struct Point {
    reals: Vec<f64>,
    ints: Vec<i32>,
}

fn read(h: &Host) -> Point {
    Point {
        reals: h.get_real(&REAL_OUTPUTS.map(vr)),
        ints: h.get_integer(&INT_OUTPUTS.map(vr)),
    }
}

/// Steps i0..i0+n of `loading` at DT with values and input derivatives set before each step.
fn run(h: &Host, loading: &dyn Loading, i0: usize, n: usize) -> Vec<Point> {
    (i0..i0 + n)
        .map(|i| {
            let t = i as f64 * DT;
            let [v, d1, d2] = samples(&loading.inputs_at(t));
            assert_eq!(h.set_inputs(&v), OK);
            assert_eq!(h.set_derivatives(1, &d1), OK);
            assert_eq!(h.set_derivatives(2, &d2), OK);
            assert_eq!(h.do_step(t, DT), OK, "step at t = {t}: {:?}", h.log.take());
            read(h)
        })
        .collect()
}

fn start(h: &Host, name: &str) -> Box<dyn Loading> {
    let sc = scenario(name).unwrap();
    let [v, _, _] = samples(&sc.loading.inputs_at(0.0));
    h.init(0.0, Some(sc.t_end), &param_list(&sc.params), &v);
    Box::new(sc.loading)
}

#[test]
fn figure7_through_the_fmu_matches_the_model_library_at_every_communication_point() {
    let fmu = load();
    let sc = scenario("figure7").unwrap();
    let h = Host::new(&fmu, "figure7", false);
    let loading = start(&h, "figure7");
    let n = (sc.t_end / DT).round() as usize;
    let mut tool = Tool::new(sc.params, 0.0, quadratics(&sc.loading.inputs_at(0.0))).unwrap();
    let mut worst = 0.0f64;
    for i in 0..n {
        let t = i as f64 * DT;
        if i > 0 {
            tool.set_inputs(quadratics(&sc.loading.inputs_at(t)), true).unwrap();
        }
        tool.advance_to((i + 1) as f64 * DT).unwrap();
        let got = run(&h, loading.as_ref(), i, 1).pop().unwrap();
        let o = tool.outputs();
        let want = [
            o.Phi_b, o.U_b, o.omega_b, o.v_b, o.dPhi, o.dU, o.T_e, o.T_i, o.T_top, o.F_top,
        ];
        for (k, (g, w)) in got.reals.iter().zip(want).enumerate() {
            let err = (g - w).abs() / w.abs().max(1.0);
            worst = worst.max(err);
            assert!(
                err <= 1e-12,
                "{} at t = {}: FMU {g}, model {w}",
                REAL_OUTPUTS[k],
                (i + 1) as f64 * DT
            );
        }
        let c = tool.counts();
        let ints = [
            o.state.code(),
            (c.activations + c.reactivations) as i32,
            c.turns as i32,
            c.returns as i32,
        ];
        assert_eq!(got.ints, ints, "integer outputs at step {i}");
    }
    let c = tool.counts();
    assert!(
        c.activations >= 1 && c.turns >= 4 && c.returns >= 4,
        "Figure 7 is periodic with events: {c:?}"
    );
    let mut t_end = 0.0;
    assert_eq!(
        unsafe {
            fmu.binding.fmi2GetRealStatus(
                h.c,
                fmi::fmi2::binding::fmi2StatusKind_fmi2LastSuccessfulTime,
                &mut t_end,
            )
        },
        OK
    );
    assert_eq!(t_end, sc.t_end, "the run ends exactly at the stop time");
    println!("figure7 through the FMU: worst relative deviation from the model library {worst:e}");
}

#[test]
fn restoring_a_state_and_stepping_again_reproduces_the_run_bit_for_bit() {
    let fmu = load();
    let h = Host::new(&fmu, "a", false);
    let loading = start(&h, "figure7");
    run(&h, loading.as_ref(), 0, 1500);
    let s = h.get_state();
    let first = run(&h, loading.as_ref(), 1500, 1000);
    assert_eq!(h.set_state(s), OK);
    let again = run(&h, loading.as_ref(), 1500, 1000);
    assert_eq!(first, again);
    // Serialized, into a fresh instance of the same process.
    let bytes = h.serialize(s);
    let fresh = Host::new(&fmu, "fresh", false);
    let (st, s2) = fresh.deserialize(&bytes);
    assert_eq!(st, OK, "{:?}", fresh.log.take());
    assert_eq!(fresh.set_state(s2), OK, "{:?}", fresh.log.take());
    let continued = run(&fresh, loading.as_ref(), 1500, 1000);
    assert_eq!(first, continued);
    // Serializing the restored state gives the same bytes.
    assert_eq!(fresh.serialize(s2), bytes);
    assert_eq!(fresh.free_state(s2), OK);
    assert_eq!(h.free_state(s), OK);
}

#[test]
fn two_instances_are_independent() {
    let fmu = load();
    let solo = |name: &str| {
        let h = Host::new(&fmu, name, false);
        let l = start(&h, name);
        run(&h, l.as_ref(), 0, 3000)
    };
    let (a_solo, b_solo) = (solo("figure7"), solo("figure9"));
    let a = Host::new(&fmu, "figure7", false);
    let b = Host::new(&fmu, "figure9", false);
    let (la, lb) = (start(&a, "figure7"), start(&b, "figure9"));
    let mut a_run = Vec::new();
    let mut b_run = Vec::new();
    for k in 0..30 {
        a_run.extend(run(&a, la.as_ref(), 100 * k, 100));
        b_run.extend(run(&b, lb.as_ref(), 100 * k, 100));
    }
    assert_eq!(a_run, a_solo);
    assert_eq!(b_run, b_solo);
    assert_ne!(a_solo, b_solo);
}

#[test]
fn reset_equals_a_fresh_instance() {
    let fmu = load();
    let h = Host::new(&fmu, "r", false);
    let l = start(&h, "figure8a");
    let before = run(&h, l.as_ref(), 0, 2000);
    assert_eq!(h.reset(), OK);
    let l = start(&h, "figure8a");
    let after = run(&h, l.as_ref(), 0, 2000);
    let fresh = Host::new(&fmu, "f", false);
    let l = start(&fresh, "figure8a");
    let new = run(&fresh, l.as_ref(), 0, 2000);
    assert_eq!(after, new);
    assert_eq!(before, new);
}

#[test]
fn events_are_logged_with_their_exact_time_and_kind() {
    let fmu = load();
    let h = Host::new(&fmu, "log", true);
    let sc = scenario("figure7").unwrap();
    let l = start(&h, "figure7");
    h.log.take();
    run(&h, l.as_ref(), 0, 2000);
    let mut tool = Tool::new(sc.params, 0.0, quadratics(&sc.loading.inputs_at(0.0))).unwrap();
    let mut events = Vec::new();
    for i in 0..2000 {
        if i > 0 {
            tool.set_inputs(quadratics(&sc.loading.inputs_at(i as f64 * DT)), true)
                .unwrap();
        }
        tool.advance_to((i + 1) as f64 * DT).unwrap();
        events.extend(tool.drain_events());
    }
    let lines: Vec<String> = h
        .log
        .take()
        .into_iter()
        .filter(|(_, c, _)| c == "logEvents")
        .map(|(_, _, m)| m)
        .collect();
    assert!(!events.is_empty());
    assert_eq!(lines.len(), events.len(), "{lines:#?}");
    for (line, e) in lines.iter().zip(&events) {
        assert!(
            line.starts_with(&format!("t = {:?} s: {}", e.t, e.kind.name())),
            "{line} vs {e:?}"
        );
    }
    // The counters agree with the log.
    let ints = h.get_integer(&INT_OUTPUTS.map(vr));
    let n = |k: &str| lines.iter().filter(|l| l.contains(&format!(": {k} "))).count() as i32;
    assert_eq!(ints[1], n("activation") + n("reactivation"));
    assert_eq!(ints[2], n("turn"));
    assert_eq!(ints[3], n("return"));
}

#[test]
fn a_wrong_guid_is_refused() {
    let fmu = load();
    assert!(Host::with_guid(&fmu, "x", "{00000000-0000-0000-0000-000000000000}", false).is_none());
}

#[test]
fn the_fmi_crate_instance_api_runs_the_fmu() {
    use fmi::fmi2::instance::{CoSimulation, Common};
    let fmu = load();
    let mut inst = fmu
        .import
        .instantiate_cs("fmi-crate", false, false)
        .expect("instantiate_cs");
    inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let n = 100;
    for i in 0..n {
        let t = i as f64 * 0.01;
        inst.set_real(&[vr("Phi_t")], &[std::f64::consts::PI * t]).unwrap();
        inst.do_step(t, 0.01, true).unwrap();
    }
    let mut v = [0.0; 2];
    inst.get_real(&[vr("Phi_b"), vr("T_a")], &mut v).unwrap();
    assert!(v.iter().all(|x| x.is_finite()));
    let s = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&s).unwrap();
    let s2 = inst.deserialize_fmu_state(&bytes).unwrap();
    assert!(!fmi::traits::FmiStatus::is_error(&inst.set_fmu_state(&s2)));
    inst.reset().unwrap();
}

fn encode(points: &[Point]) -> String {
    points
        .iter()
        .map(|p| {
            let r: Vec<String> = p.reals.iter().map(|x| format!("{:016x}", x.to_bits())).collect();
            let i: Vec<String> = p.ints.iter().map(|x| x.to_string()).collect();
            format!("{} {}", r.join(" "), i.join(" "))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Run in a child process by the test below: continues from a serialized state.
#[test]
#[ignore = "run by serialized_state_continues_identically_in_another_process"]
fn child_continue_from_serialized_state() {
    let Some(path) = std::env::var_os("ASST_STATE_FILE") else {
        return;
    };
    let bytes = std::fs::read(&path).unwrap();
    let fmu = load();
    let h = Host::new(&fmu, "child", false);
    let (st, s) = h.deserialize(&bytes);
    assert_eq!(st, OK);
    assert_eq!(h.set_state(s), OK);
    let loading = scenario("figure7").unwrap().loading;
    let out = run(&h, &loading, 1500, 500);
    std::fs::write(std::path::Path::new(&path).with_extension("out"), encode(&out)).unwrap();
}

#[test]
fn serialized_state_continues_identically_in_another_process() {
    let fmu = load();
    let h = Host::new(&fmu, "parent", false);
    let loading = start(&h, "figure7");
    run(&h, loading.as_ref(), 0, 1500);
    let s = h.get_state();
    let bytes = h.serialize(s);
    let mine = run(&h, loading.as_ref(), 1500, 500);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("state.bin");
    std::fs::write(&path, &bytes).unwrap();
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "fmu_import::child_continue_from_serialized_state",
            "--ignored",
            "--quiet",
        ])
        .env("ASST_STATE_FILE", &path)
        .status()
        .unwrap();
    assert!(status.success());
    let theirs = std::fs::read_to_string(path.with_extension("out")).unwrap();
    assert_eq!(theirs, encode(&mine));
}

/// The functions a standard's header declares, as tests/standard/<header>.txt lists them (the
/// FMI 2.0 and 3.0 lists that tests/python/test_binary.py reads too).
fn functions(list: &'static str) -> impl Iterator<Item = &'static str> {
    list.lines().filter(|l| !l.is_empty() && !l.starts_with('#'))
}
const FMI2_FUNCTIONS: &str = include_str!("../standard/fmi2Functions.txt");
const FMI3_FUNCTIONS: &str = include_str!("../standard/fmi3Functions.txt");

/// The 34 functions of the FMI 2.0 common and Co-Simulation API, the 75 of FMI 3.0's
/// fmi3Functions.h, and nothing else, are exported.
#[test]
fn exactly_the_34_fmi2_and_75_fmi3_functions_are_exported() {
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(cdylib_path())
        .output()
        .expect("nm (binutils) runs");
    assert!(out.status.success());
    let mut syms: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_string))
        .collect();
    syms.sort();
    let mut want: Vec<&str> = functions(FMI2_FUNCTIONS).collect();
    assert_eq!(want.len(), 34);
    want.extend(functions(FMI3_FUNCTIONS));
    assert_eq!(want.len(), 34 + 75);
    want.sort();
    assert_eq!(syms, want);
}
