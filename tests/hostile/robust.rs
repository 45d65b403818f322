//! Threads and divergent input through the C API, and the native C host.
//!
//! * The native host (tests/host/host.c) runs a full Figure 7 simulation; under valgrind in
//!   `memory` and scripts/valgrind.sh, natively here.
//! * 8 instances stepped at once in 8 threads give bit-identical results to stepping them one
//!   after another.
//! * Non-monotonic or wildly jumping top rotation, huge torques, a stop time far past the
//!   default: every step is fmi2OK or fmi2Warning, or a refused input (fmi2Error with its line),
//!   and no output is ever NaN.

use crate::{fmu, input_vrs, paper_inputs};
use fmi_host::{DT, ERROR, OK, WARNING, assert_no_violations, status_name};
use std::path::PathBuf;
use std::process::Command;

/// tests/host/host.c compiled by gcc with `flags` into the target's temporary directory as `name`.
pub fn c_host(name: &str, flags: &[&str]) -> PathBuf {
    let out = fmu().tmp_file(name);
    let st = Command::new("gcc")
        .args(flags)
        .args(["-Wall", "-Werror", "-o"])
        .arg(&out)
        .arg(fmu().manifest_dir().join("tests/host/host.c"))
        .args(["-ldl", "-lm"])
        .status()
        .expect("gcc must be installed for the C host");
    assert!(st.success(), "gcc failed on tests/host/host.c");
    out
}

/// The native C host runs Figure 7 to the end: 5000 steps, every output finite, the FMU state
/// serialized, restored and stepped, then reset and freed. (valgrind: scripts/valgrind.sh)
#[test]
fn native_host_runs_figure7() {
    let out = c_host("host", &["-O1"]);
    let xml = fmu().model_description_file();
    let run = Command::new(&out)
        .arg(fmu().so_path())
        .arg(&xml)
        .arg("simulate")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    eprintln!("{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(run.status.success(), "host failed");
    assert!(
        stdout.contains("steps=5000") && stdout.contains("non_finite=0"),
        "{stdout}"
    );
    let run = Command::new(&out)
        .arg(fmu().so_path())
        .arg(&xml)
        .args(["cycles", "2000"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let _ = std::fs::remove_file(&out);
}

// ---------------------------------------------------------------------------------------------
// Threads

/// One run: instance `k` with its own pre-load P (Figure 8's range), Figure 7 loading, `steps`
/// steps; returns the bits of every output after every step.
fn run_trace(k: usize, steps: usize) -> Vec<u64> {
    let i = fmu().inst(&format!("thread-{k}"));
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.set_real("P", 0.5e5 + 0.1e5 * k as f64), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.exit_init(), OK);
    let vrs = input_vrs();
    let (reals, ints) = fmu().md.output_vrs();
    let mut trace = Vec::with_capacity(steps * (reals.len() + ints.len()));
    for s in 0..steps {
        let t = s as f64 * DT;
        assert_eq!(i.set_reals(&vrs, &paper_inputs(t)), OK);
        assert_eq!(i.do_step(t, DT), OK);
        let (rc, y) = i.get_reals(&reals);
        assert_eq!(rc, OK);
        trace.extend(y.iter().map(|v| v.to_bits()));
        let (rc, n) = i.get_integers(&ints);
        assert_eq!(rc, OK);
        trace.extend(n.iter().map(|v| *v as u64));
    }
    trace
}

#[test]
fn eight_threads_give_the_sequential_results_bit_for_bit() {
    let steps = 2000;
    let sequential: Vec<Vec<u64>> = (0..8).map(|k| run_trace(k, steps)).collect();
    let barrier = std::sync::Arc::new(std::sync::Barrier::new(8));
    let handles: Vec<_> = (0..8)
        .map(|k| {
            let b = barrier.clone();
            std::thread::spawn(move || {
                b.wait();
                run_trace(k, steps)
            })
        })
        .collect();
    let parallel: Vec<Vec<u64>> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    for k in 0..8 {
        assert_eq!(
            parallel[k], sequential[k],
            "instance {k} differs between threads and sequence"
        );
    }
    // and the instances really differ from each other (the parameter reached each one)
    assert_ne!(sequential[0], sequential[7]);
    assert_no_violations();
}

/// Instances created in one thread and stepped in another, interleaved step by step.
#[test]
fn instances_move_between_threads() {
    let steps = 500;
    let reference = run_trace(3, steps);
    let i = fmu().inst("migrant");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.set_real("P", 0.5e5 + 0.1e5 * 3.0), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.exit_init(), OK);
    let vrs = input_vrs();
    let (reals, ints) = fmu().md.output_vrs();
    let mut trace = Vec::new();
    let mut inst = i;
    for s in 0..steps {
        let (v, r, n) = (vrs.clone(), reals.clone(), ints.clone());
        let (back, part) = std::thread::spawn(move || {
            let t = s as f64 * DT;
            assert_eq!(inst.set_reals(&v, &paper_inputs(t)), OK);
            assert_eq!(inst.do_step(t, DT), OK);
            let mut part: Vec<u64> = inst.get_reals(&r).1.iter().map(|x| x.to_bits()).collect();
            part.extend(inst.get_integers(&n).1.iter().map(|x| *x as u64));
            (inst, part)
        })
        .join()
        .unwrap();
        inst = back;
        trace.extend(part);
    }
    assert_eq!(trace, reference);
}

// ---------------------------------------------------------------------------------------------
// Divergent input

/// Inputs (Phi_t, U_t, W_b, T_b) as a function of time.
type InputFn = Box<dyn Fn(f64) -> [f64; 4]>;

struct Watch {
    steps: usize,
    warnings: usize,
    /// inputs refused by fmi2SetReal, or steps refused by fmi2DoStep (each with one line)
    refused: usize,
}

/// Steps with `input(t)` from 0 by `h` for `n` steps, checking every output after every step.
/// Inputs may be refused (fmi2Error with its one line: the run ends there); steps must be fmi2OK
/// or fmi2Warning, or, where `may_refuse_step`, fmi2Error with one line naming fmi2DoStep (a
/// step the solver cannot do, such as one with more events than its cap). After a successful
/// step every output is read: fmi2OK and no NaN.
fn drive(id: &str, stop: Option<f64>, h: f64, n: usize, input: &dyn Fn(f64) -> [f64; 4]) -> Watch {
    drive_ext(id, stop, h, n, input, false)
}

fn drive_ext(
    id: &str,
    stop: Option<f64>,
    h: f64,
    n: usize,
    input: &dyn Fn(f64) -> [f64; 4],
    may_refuse_step: bool,
) -> Watch {
    let i = fmu().inst(id);
    assert_eq!(i.setup(0.0, stop), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.exit_init(), OK);
    let vrs = input_vrs();
    let (reals, ints) = fmu().md.output_vrs();
    let names: Vec<String> = fmu().md.by("Real", "output").iter().map(|v| v.name.clone()).collect();
    let mut w = Watch {
        steps: 0,
        warnings: 0,
        refused: 0,
    };
    for s in 0..n {
        let t = s as f64 * h;
        let u = input(t);
        let rc = i.set_reals(&vrs, &u);
        if rc == ERROR {
            let log = i.take_problems();
            assert_eq!(log.len(), 1, "{id}: a refused input logs one line: {log:?}");
            w.refused += 1;
            return w;
        }
        assert!(
            rc == OK || rc == WARNING,
            "{id}: set inputs {u:?} at t = {t}: {}: {:?}",
            status_name(rc),
            i.log()
        );
        let rc = i.do_step(t, h);
        if rc == ERROR && may_refuse_step {
            let log = i.take_problems();
            assert!(
                log.len() == 1 && log[0].text.contains("fmi2DoStep"),
                "{id}: a refused step logs one line: {log:?}"
            );
            w.refused += 1;
            return w;
        }
        assert!(
            rc == OK || rc == WARNING,
            "{id}: DoStep at t = {t} with inputs {u:?}: {}: {:?}",
            status_name(rc),
            i.log()
        );
        if rc == WARNING {
            w.warnings += 1;
        }
        let (rc, y) = i.get_reals(&reals);
        assert_eq!(rc, OK, "{id}: {:?}", i.log());
        for (k, v) in y.iter().enumerate() {
            assert!(
                !v.is_nan(),
                "{id}: output {} is NaN at t = {} (inputs {u:?})",
                names[k],
                t + h
            );
        }
        let (rc, st) = i.get_integers(&ints);
        assert_eq!(rc, OK);
        let state = st[0];
        assert!((0..=3).contains(&state), "{id}: state {state}");
        w.steps += 1;
    }
    i.take_log();
    w
}

#[test]
fn non_monotonic_and_jumping_top_rotation() {
    let pi = std::f64::consts::PI;
    let paper = paper_inputs;
    let cases: Vec<(&str, InputFn)> = vec![
        (
            "top rotating backwards",
            Box::new(move |t| {
                let mut u = paper(t);
                u[0] = -pi * t;
                u
            }),
        ),
        (
            "top oscillating fast",
            Box::new(move |t| {
                let mut u = paper(t);
                u[0] = 10.0 * (200.0 * t).sin();
                u
            }),
        ),
        (
            "top jumping by +-1000 rad",
            Box::new(move |t| {
                let mut u = paper(t);
                u[0] = if (t * 1000.0).round() as i64 % 2 == 0 {
                    1000.0
                } else {
                    -1000.0
                };
                u
            }),
        ),
        (
            "top jumping by 1e6 rad once",
            Box::new(move |t| {
                let mut u = paper(t);
                if t > 0.5 {
                    u[0] += 1e6
                };
                u
            }),
        ),
        (
            "top at 1e11 rad",
            Box::new(move |t| {
                let mut u = paper(t);
                u[0] = 1e11 + t;
                u
            }),
        ),
        (
            "axial top jumping 1 m",
            Box::new(move |t| {
                let mut u = paper(t);
                u[1] = if (t * 1000.0).round() as i64 % 2 == 0 {
                    1.0
                } else {
                    -1.0
                };
                u
            }),
        ),
        (
            "top standing still",
            Box::new(move |t| {
                let mut u = paper(t);
                u[0] = 0.0;
                u
            }),
        ),
    ];
    for (id, f) in cases {
        let w = drive(id, None, DT, 2000, &*f);
        eprintln!(
            "{id}: {} steps, {} warnings, {} refused",
            w.steps, w.warnings, w.refused
        );
        assert_eq!((w.steps, w.refused), (2000, 0), "{id}");
    }
    assert_no_violations();
}

/// The paper's loading with input `k` (0 Phi_t, 1 U_t, 2 W_b, 3 T_b) replaced by `v(t)`.
fn with_input(k: usize, v: impl Fn(f64) -> f64 + 'static) -> InputFn {
    Box::new(move |t| {
        let mut u = paper_inputs(t);
        u[k] = v(t);
        u
    })
}

/// +a and -a on alternate steps.
fn alternating(a: f64) -> impl Fn(f64) -> f64 {
    move |t| if (t * 1000.0).round() as i64 % 2 == 0 { a } else { -a }
}

#[test]
fn huge_torques_and_forces() {
    // Beyond 1e12 (the FMU's bound on absurd magnitudes, MAX_MAGNITUDE) an input is refused at
    // once with one line: defined behaviour. Up to it, the run goes on and no output is NaN.
    let absurd: Vec<(&str, InputFn)> = vec![
        ("T_b = 1e300", with_input(3, |_| 1e300)),
        ("T_b = -1e300", with_input(3, |_| -1e300)),
        ("W_b = 1e300", with_input(2, |_| 1e300)),
        ("W_b = -1e300", with_input(2, |_| -1e300)),
        ("all 1e300", Box::new(|_| [1e300; 4])),
        ("T_b = f64::MAX", with_input(3, |_| f64::MAX)),
        ("T_b alternating +-1e300", with_input(3, alternating(1e300))),
    ];
    for (id, f) in absurd {
        let w = drive_ext(id, None, DT, 1000, &*f, true);
        eprintln!("{id}: {} steps, {} refused", w.steps, w.refused);
        assert_eq!(
            (w.steps, w.refused),
            (0, 1),
            "{id}: refused at the input or at the first step"
        );
    }
    let huge: Vec<(&str, InputFn)> = vec![
        ("T_b = 1e12", with_input(3, |_| 1e12)),
        ("T_b = -1e12", with_input(3, |_| -1e12)),
        ("W_b = 1e12", with_input(2, |_| 1e12)),
        ("W_b = -1e12", with_input(2, |_| -1e12)),
        ("all four at 1e12", Box::new(|_| [1e12; 4])),
        ("T_b alternating +-1e12", with_input(3, alternating(1e12))),
        ("W_b alternating +-1e12", with_input(2, alternating(1e12))),
        ("T_b = 1e9", with_input(3, |_| 1e9)),
        ("W_b tiny 1e-300", with_input(2, |_| 1e-300)),
    ];
    for (id, f) in huge {
        let w = drive(id, None, DT, 1000, &*f);
        eprintln!("{id}: {} steps, {} warnings", w.steps, w.warnings);
        assert_eq!((w.steps, w.refused), (1000, 0), "{id}");
    }
    assert_no_violations();
}

#[test]
fn stop_time_far_past_the_default() {
    // 1e4 s in 1 s steps with a defined stop time of 1e6 s, and 1e6 s in one step.
    let w = drive("long run, 1 s steps", Some(1e6), 1.0, 10_000, &paper_inputs);
    eprintln!("long run: {} steps, {} warnings", w.steps, w.warnings);
    assert_eq!(w.steps, 10_000);
    // Single steps of 1e3..1e6 s with held inputs: the undamped tool keeps returning and
    // re-activating (a few events per second), so a long enough step exceeds the solver's cap on
    // events per step (1e4 s) or its bound on root-search cells (1e5 and 1e6 s, refused before any
    // work) and is refused with one line: defined, within the timing guard of every call, and the
    // instance recovers by fmi2SetFMUstate or fmi2Reset (checked by the host's state machine).
    for h in [1e3, 1e4, 1e5, 1e6] {
        let w = drive_ext(&format!("one step of {h:e} s"), Some(1e6), h, 1, &paper_inputs, true);
        eprintln!("one step of {h:e} s: {} steps, {} refused", w.steps, w.refused);
    }
    let w = drive_ext("no stop time, steps of 100 s", None, 100.0, 100, &paper_inputs, false);
    eprintln!("steps of 100 s: {} steps, {} warnings", w.steps, w.warnings);
    assert_no_violations();
}
