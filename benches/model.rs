//! Figures of the exact solver of the `asst-model` crate on the paper's
//! scenarios (Section 4), and a table of error against cost beside two fixed-step RK4 baselines of
//! Eq (16) written here, independently of the model crate.
//!
//! Run everything with `cargo bench --bench model`, or some sections with
//! `cargo bench --bench model -- tool parts reference table`. `-- profile [scenario] [reps]` runs
//! only the exact solver's driving loop, for `valgrind --tool=callgrind` (see
//! docs/benchmarks-model.md); `-- dump <scenario> <dt> <file> [NAME=VALUE ...]` writes every
//! output and event with round-trip digits, to check a solver change bit for bit. Without
//! `--bench` among its arguments (as under
//! `cargo test --all-targets`) the binary runs a tiny smoke workload, so that it stays quick.
//!
//! CPU time is the thread's CPU clock (CLOCK_THREAD_CPUTIME_ID), so that other processes on a
//! shared machine inflate it less than wall time. Figures are printed, never asserted.

use std::hint::black_box;

use asst_model::{EventKind, HarmonicLoading, Inputs, Loading, Params, Tool, drive, scenario};

/// Output (communication) step of the benchmark \[s\].
const DT_OUT: f64 = 1e-3;
/// Issue 2's target: at most 100 ns of CPU per 1 ms output step (0.5 ms for the 5 s scenario).
const TARGET_NS_PER_STEP: f64 = 100.0;
/// Issue 2's target: every event within 1e-12 s.
const TARGET_EVENT_ERR: f64 = 1e-12;

// ------------------------------------------------------------------------------------------------
// Timing

/// CPU time of the calling thread \[s\].
fn cpu_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime only writes one timespec into `ts`, a valid and exclusively borrowed
    // local; CLOCK_THREAD_CPUTIME_ID is supported by every Linux kernel we run on.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

#[derive(Clone, Copy, Debug)]
struct Timing {
    median: f64,
    min: f64,
    reps: usize,
}

/// Median and minimum CPU time of `reps` runs of `f`, after one warm-up run.
fn time_runs(reps: usize, mut f: impl FnMut()) -> Timing {
    f();
    let mut v: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let a = cpu_seconds();
            f();
            cpu_seconds() - a
        })
        .collect();
    v.sort_by(f64::total_cmp);
    Timing {
        median: v[v.len() / 2],
        min: v[0],
        reps: v.len(),
    }
}

/// As [`time_runs`], with as many repetitions as fit in about `budget` seconds (3 to `max_reps`).
fn time_budget(budget: f64, max_reps: usize, mut f: impl FnMut()) -> Timing {
    let a = cpu_seconds();
    f();
    let once = (cpu_seconds() - a).max(1e-9);
    let reps = ((budget / once) as usize).clamp(3, max_reps);
    time_runs(reps, f)
}

/// PASS/MISS beside a target; a smoke run (unoptimised, tiny workload) gives no verdict.
fn pass(full: bool, ok: bool) -> &'static str {
    match (full, ok) {
        (false, _) => "n/a (smoke run)",
        (true, true) => "PASS",
        (true, false) => "MISS",
    }
}

// ------------------------------------------------------------------------------------------------
// Traces and their comparison

/// Events compared by class: a re-activation is an activation from rest, as a fixed-step method
/// cannot tell the two apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    Activation,
    Turn,
    Return,
}

impl Class {
    fn of(kind: EventKind) -> Self {
        match kind {
            EventKind::Activation | EventKind::Reactivation | EventKind::Slip => Self::Activation,
            EventKind::Turn | EventKind::Stick | EventKind::Flank => Self::Turn,
            EventKind::Return | EventKind::Bounce | EventKind::StrokeEnd => Self::Return,
        }
    }
}

/// Phi_b at t = i DT_OUT, i = 1..=n, and the events in time order.
#[derive(Clone, Debug, Default)]
struct Trace {
    phi_b: Vec<f64>,
    events: Vec<(f64, Class)>,
}

impl Trace {
    fn clear(&mut self) {
        self.phi_b.clear();
        self.events.clear();
    }
}

/// Worst event time error of `a` against `b`: per class, the Hausdorff distance of the two sets
/// of event times, so that a missed event and a spurious one both count (infinite when a class
/// occurs in one trace only).
fn event_error(a: &[(f64, Class)], b: &[(f64, Class)]) -> f64 {
    let one_way = |x: &[(f64, Class)], y: &[(f64, Class)]| {
        x.iter()
            .map(|&(t, c)| {
                y.iter()
                    .filter(|e| e.1 == c)
                    .map(|e| (e.0 - t).abs())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}

/// max |Phi_b(a) - Phi_b(b)| on the shared output grid.
fn phi_b_error(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "traces on different grids");
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

// ------------------------------------------------------------------------------------------------
// The exact solver, driven as an FMI master would

/// The typical driving loop of the model API: advance, set the inputs anchored at the new time,
/// read all outputs, every `dt` up to n dt.
fn run_tool(params: Params, loading: &HarmonicLoading, n: usize, dt: f64, trace: &mut Trace) {
    trace.clear();
    let mut tool = Tool::new(params, 0.0, loading.inputs_at(0.0)).expect("valid parameters");
    drive(&mut tool, loading, dt, n as u64, |tool| {
        // black_box of a reference: the outputs are built, and not copied again for the read.
        let o = tool.outputs();
        let o = black_box(&o);
        trace.phi_b.push(o.Phi_b);
    })
    .expect("advance");
    trace
        .events
        .extend(tool.events().iter().map(|e| (e.t, Class::of(e.kind))));
}

// ------------------------------------------------------------------------------------------------
// The fixed-step RK4 baselines (Section 4's method) and the independent reference: benches/model/rk4.rs

#[path = "model/rk4.rs"]
mod rk4;
use rk4::*;

// ------------------------------------------------------------------------------------------------
// Sections

struct Bench {
    full: bool,
    sections: Vec<String>,
}

impl Bench {
    fn wants(&self, s: &str) -> bool {
        self.sections.is_empty() || self.sections.iter().any(|x| x == s)
    }
}

fn n_out(t_end: f64) -> usize {
    (t_end / DT_OUT).round() as usize
}

/// CPU time of the whole scenario through the model API, median of many repetitions.
fn section_tool(b: &Bench) {
    println!("== Exact solver (asst_model::Tool), 5 s, output every 1 ms ==");
    println!("   loop: advance_to(i*dt); set_inputs(loading.inputs_at(t), false); outputs()");
    println!(
        "{:<10} {:>6} {:>12} {:>12} {:>12} {:>7}   target",
        "scenario", "reps", "median [ms]", "min [ms]", "ns/step", "events"
    );
    let names: &[&str] = if b.full {
        &["figure7", "figure8a", "figure8b", "figure8c", "figure9"]
    } else {
        &["figure7"]
    };
    let mut trace = Trace::default();
    for name in names {
        let s = scenario(name).expect("named scenario");
        let n = n_out(s.t_end);
        let reps = if b.full { 200 } else { 1 };
        let tm = time_runs(reps, || run_tool(s.params, &s.loading, n, DT_OUT, &mut trace));
        let ns = tm.median / n as f64 * 1e9;
        let target_ms = TARGET_NS_PER_STEP * n as f64 * 1e-6;
        println!(
            "{:<10} {:>6} {:>12.4} {:>12.4} {:>12.1} {:>7}   < {:.1} ms: {}",
            name,
            tm.reps,
            tm.median * 1e3,
            tm.min * 1e3,
            ns,
            trace.events.len(),
            target_ms,
            pass(b.full, ns <= TARGET_NS_PER_STEP)
        );
    }
    println!();
}

/// The driving loop taken apart through the public API (the paper's loading extrapolates exactly
/// from its anchor, so the loop without set_inputs follows the same trajectory).
fn section_parts(b: &Bench) {
    println!("== Cost of the parts of the driving loop, figure7 (ns per 1 ms output step, median) ==");
    let s = scenario("figure7").expect("figure7");
    let n = n_out(s.t_end);
    let reps = if b.full { 100 } else { 1 };
    let loading = s.loading;
    let per = |t: Timing| t.median / n as f64 * 1e9;
    let full = time_runs(reps, || {
        let mut tool = Tool::new(s.params, 0.0, loading.inputs_at(0.0)).unwrap();
        drive(&mut tool, &loading, DT_OUT, n as u64, |tool| {
            black_box(&tool.outputs());
        })
        .unwrap();
    });
    let adv_out = time_runs(reps, || {
        let mut tool = Tool::new(s.params, 0.0, loading.inputs_at(0.0)).unwrap();
        for i in 1..=n {
            tool.advance_to(i as f64 * DT_OUT).unwrap();
            black_box(&tool.outputs());
        }
    });
    let adv = time_runs(reps, || {
        let mut tool = Tool::new(s.params, 0.0, loading.inputs_at(0.0)).unwrap();
        for i in 1..=n {
            tool.advance_to(i as f64 * DT_OUT).unwrap();
        }
        black_box(tool.memory());
    });
    let one_call = time_runs(reps, || {
        let mut tool = Tool::new(s.params, 0.0, loading.inputs_at(0.0)).unwrap();
        tool.advance_to(s.t_end).unwrap();
        black_box(tool.memory());
    });
    // In compression, just re-anchored, as outputs() is called in the loop.
    let mut tool = Tool::new(s.params, 0.0, loading.inputs_at(0.0)).unwrap();
    tool.advance_to(0.3).unwrap();
    tool.set_inputs(loading.inputs_at(0.3), false).unwrap();
    let inputs_at = time_runs(reps, || {
        for i in 1..=n {
            black_box(loading.inputs_at(black_box(i as f64 * DT_OUT)));
        }
    });
    let set_inputs = time_runs(reps, || {
        let inputs = loading.inputs_at(0.3);
        for _ in 1..=n {
            tool.set_inputs(black_box(inputs), false).unwrap();
        }
    });
    let outputs = time_runs(reps, || {
        for _ in 1..=n {
            black_box(black_box(&tool).outputs());
        }
    });
    let state = time_runs(reps, || {
        for _ in 1..=n {
            black_box(black_box(&tool).state());
        }
    });
    let rows = [
        ("full loop (advance_to + set_inputs + outputs)", per(full)),
        ("advance_to + outputs, never re-anchored", per(adv_out)),
        ("advance_to only, never re-anchored", per(adv)),
        ("the 5 s in one advance_to (all events located)", per(one_call)),
        ("loading.inputs_at", per(inputs_at)),
        ("set_inputs (Forcing, Particular, grid)", per(set_inputs)),
        ("outputs() (t = 0.3 s, compression, re-anchored)", per(outputs)),
        ("  of which state()", per(state)),
    ];
    for (what, ns) in rows {
        println!("  {what:<48} {ns:>8.1}");
    }
    println!();
}

/// The exact solver against an independent high-accuracy run: the RK4 of Eq (14) at small steps
/// with events located on the RK4 sub-step itself.
fn section_reference(b: &Bench) -> f64 {
    println!("== Exact solver against an independent reference (RK4 of Eq 14, events as roots on the sub-step) ==");
    let mut worst = 0.0f64;
    let names: &[&str] = if b.full { &["figure7", "figure9"] } else { &["figure7"] };
    for name in names {
        let s = scenario(name).expect("scenario");
        let n = if b.full { n_out(s.t_end) } else { 50 };
        let mut exact = Trace::default();
        run_tool(s.params, &s.loading, n, DT_OUT, &mut exact);
        let steps: &[f64] = if b.full { &[4e-5, 2e-5, 1e-5] } else { &[1e-4] };
        let mut prev: Option<Trace> = None;
        for &h in steps {
            let mut r = Trace::default();
            Rk4::new(&s.params, &s.loading, h, Locate::Root, true).run(n, &mut r);
            let de = event_error(&exact.events, &r.events);
            let dp = phi_b_error(&exact.phi_b, &r.phi_b);
            let self_diff = prev
                .as_ref()
                .map(|p| {
                    format!(
                        "; vs h = {:.0e}: events {:.2e} s, Phi_b {:.2e} rad",
                        2.0 * h,
                        event_error(&p.events, &r.events),
                        phi_b_error(&p.phi_b, &r.phi_b)
                    )
                })
                .unwrap_or_default();
            println!(
                "  {name:<8} h = {h:.0e}: {} events (exact {}), exact vs ref: events {de:.2e} s, Phi_b {dp:.2e} rad{self_diff}",
                r.events.len(),
                exact.events.len()
            );
            if h == *steps.last().unwrap() {
                worst = worst.max(de);
            }
            prev = Some(r);
        }
    }
    println!(
        "  worst event time difference, exact vs finest reference: {worst:.2e} s (target {TARGET_EVENT_ERR:.0e} s): {}",
        pass(b.full, worst <= TARGET_EVENT_ERR)
    );
    println!();
    worst
}

/// Error against cost: the exact solver beside the RK4 baselines at three steps.
fn section_table(b: &Bench) {
    let names: &[&str] = if b.full { &["figure7", "figure9"] } else { &["figure7"] };
    for name in names {
        let s = scenario(name).expect("scenario");
        let n = if b.full { n_out(s.t_end) } else { 20 };
        println!(
            "== Error against cost, {name}, {} s, output every 1 ms ==",
            n as f64 * DT_OUT
        );
        let h_ref = if b.full { 1e-5 } else { 1e-4 };
        println!("   RK4 rows: errors against the exact solver's events and Phi_b (checked itself in 'reference');");
        println!("   exact-solver row: against the independent RK4 reference (h = {h_ref:.0e}, root-located events)");
        println!(
            "{:<30} {:>8} {:>12} {:>12} {:>14} {:>14} {:>8}",
            "method", "step [s]", "ns/1ms step", "total [ms]", "event err [s]", "Phi_b err[rad]", "events"
        );
        let budget = if b.full { 0.4 } else { 0.0 };
        let mut exact = Trace::default();
        let tm = time_budget(budget, 200, || run_tool(s.params, &s.loading, n, DT_OUT, &mut exact));
        let mut reference = Trace::default();
        Rk4::new(&s.params, &s.loading, h_ref, Locate::Root, true).run(n, &mut reference);
        let row = |method: &str, step: &str, tm: Timing, t: &Trace, against: &Trace| {
            println!(
                "{:<30} {:>8} {:>12.1} {:>12.4} {:>14.2e} {:>14.2e} {:>4}/{:<3}",
                method,
                step,
                tm.median / n as f64 * 1e9,
                tm.median * 1e3,
                event_error(&t.events, &against.events),
                phi_b_error(&t.phi_b, &against.phi_b),
                t.events.len(),
                against.events.len()
            );
        };
        row("exact (asst_model::Tool)", "1e-3*", tm, &exact, &reference);
        let steps: &[f64] = if b.full { &[1e-3, 1e-4, 1e-5] } else { &[1e-3] };
        for locate in [Locate::StepEnd, Locate::Linear, Locate::Root] {
            for &h in steps {
                let rk = Rk4::new(&s.params, &s.loading, h, locate, false);
                let mut t = Trace::default();
                let tm = time_budget(budget, 200, || rk.run(n, &mut t));
                row(locate.name(), &format!("{h:.0e}"), tm, &t, &exact);
            }
        }
        println!("   * the exact solver's step is the 1 ms communication step; it locates events inside it.");
        println!(
            "   target: events within {TARGET_EVENT_ERR:.0e} s at <= {TARGET_NS_PER_STEP} ns per 1 ms step \
             ({:.2} ms for the run): exact solver {:.1} ns/step: {}",
            TARGET_NS_PER_STEP * n as f64 * 1e-6,
            tm.median / n as f64 * 1e9,
            pass(b.full, tm.median / n as f64 * 1e9 <= TARGET_NS_PER_STEP)
        );
        println!();
    }
}

/// Only the exact solver's loop, for a profiler: `profile [scenario] [reps] [NAME=VALUE ...]
/// [dt=DT] [pre=1]`, the parameters of Table 2 overridden, the output step DT (default 1 ms) and
/// with `pre=1` the loading evaluated before the runs, so that the loop is the model's alone;
/// prints the time per step, the events per run and the steps per run (scripts/bench-step.sh).
fn profile(args: &[String]) {
    let name = args.first().map(String::as_str).unwrap_or("figure7");
    let reps: usize = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(20);
    let mut s = scenario(name).unwrap_or_else(|| panic!("unknown scenario {name}"));
    let mut dt = DT_OUT;
    let mut loading_before = false;
    for set in args.iter().skip(2) {
        let (k, v) = set.split_once('=').expect("NAME=VALUE");
        let v: f64 = v.parse().expect("a number");
        if k == "dt" {
            dt = v;
        } else if k == "pre" {
            loading_before = v != 0.0;
        } else {
            s.params.set(k, v).unwrap_or_else(|| panic!("unknown parameter {k}"));
        }
    }
    let n = (s.t_end / dt).round() as usize;
    let mut trace = Trace::default();
    // With pre=1 the loading is evaluated before the runs: the loop is the model's alone.
    let inputs: Vec<Inputs> = if loading_before {
        (0..=n).map(|i| s.loading.inputs_at(i as f64 * dt)).collect()
    } else {
        Vec::new()
    };
    let a = cpu_seconds();
    for _ in 0..reps {
        if loading_before {
            trace.clear();
            let mut tool = Tool::new(s.params, 0.0, inputs[0]).expect("valid parameters");
            for (i, u) in inputs.iter().enumerate().skip(1) {
                tool.advance_to(i as f64 * dt).expect("advance");
                tool.set_inputs(*u, false).expect("finite inputs");
                let o = tool.outputs();
                trace.phi_b.push(black_box(&o).Phi_b);
            }
            trace
                .events
                .extend(tool.events().iter().map(|e| (e.t, Class::of(e.kind))));
        } else {
            run_tool(s.params, &s.loading, n, dt, &mut trace);
        }
    }
    let cpu = cpu_seconds() - a;
    println!(
        "profile {name}: {reps} runs, {:.1} ns per {dt} s step, {} events per run, {n} steps per run",
        cpu / (reps * n) as f64 * 1e9,
        trace.events.len()
    );
}

/// `dump <scenario> <dt> <file> [NAME=VALUE ...]`: the exact solver's outputs every dt and its events, as text with
/// round-trip precision, to check that an optimisation of the solver leaves its results unchanged
/// (compare two dumps with `cmp`, or with a tolerance).
fn dump(args: &[String]) {
    let name = args.first().map(String::as_str).unwrap_or("figure7");
    let dt: f64 = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(DT_OUT);
    let path = args.get(2).map(String::as_str).unwrap_or("dump.txt");
    let mut s = scenario(name).unwrap_or_else(|| panic!("unknown scenario {name}"));
    for set in args.iter().skip(3) {
        let (k, v) = set.split_once('=').expect("NAME=VALUE");
        s.params.set(k, v.parse().expect("a number")).expect("a parameter name");
    }
    let n = (s.t_end / dt).round() as usize;
    let mut tool = Tool::new(s.params, 0.0, s.loading.inputs_at(0.0)).expect("valid");
    let mut text = String::from("t Phi_b U_b omega_b v_b dPhi dPhi_dot T_e T_i T_top F_top state\n");
    for i in 1..=n {
        let t = i as f64 * dt;
        tool.advance_to(t).expect("advance");
        tool.set_inputs(s.loading.inputs_at(t), false).expect("inputs");
        let o = tool.outputs();
        text += &format!(
            "{:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {}\n",
            o.t,
            o.Phi_b,
            o.U_b,
            o.omega_b,
            o.v_b,
            o.dPhi,
            o.dPhi_dot,
            o.T_e,
            o.T_i,
            o.T_top,
            o.F_top,
            o.state.code()
        );
    }
    for e in tool.events() {
        text += &format!("event {e}\n");
    }
    std::fs::write(path, text).expect("write dump");
    println!(
        "dump {name}: {n} steps of {dt} s, {} events -> {path}",
        tool.events().len()
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let full = args.iter().any(|a| a == "--bench");
    let words: Vec<String> = args.iter().filter(|a| !a.starts_with('-')).cloned().collect();
    if words.first().map(String::as_str) == Some("dump") {
        dump(&words[1..]);
        return;
    }
    if words.first().map(String::as_str) == Some("profile") {
        profile(&words[1..]);
        return;
    }
    let b = Bench { full, sections: words };
    if !full {
        println!("benches/model.rs: smoke run (use `cargo bench --bench model` for the figures)");
    }
    if b.wants("tool") {
        section_tool(&b);
    }
    if b.wants("parts") {
        section_parts(&b);
    }
    if b.wants("reference") {
        section_reference(&b);
    }
    if b.wants("table") {
        section_table(&b);
    }
}
