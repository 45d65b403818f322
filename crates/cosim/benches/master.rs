//! The master's speed on a system: `cargo bench -p cosim --bench master -- SSP [T_END] [H] [ALGORITHM] [RUNS] [PROBES]`.
//!
//! Loads the SSP once, then runs it RUNS times (default 5), recording PROBES (a comma-separated
//! list of component.variable; default none), and prints the load time, each run's wall and CPU
//! time, and the CPU per communication step. With `--runs N` in place of RUNS it prints nothing
//! but runs N times: the form scripts/bench-couple.sh counts instructions of.

use std::time::Instant;

use cosim::{Algorithm, Experiment, System};

/// CPU time of this process \[s\] (user + system), from /proc/self/stat's utime and stime.
fn cpu() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks = |k: usize| fields.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // Fields 14 and 15 of stat (utime, stime), counted after the ") " that closes the name.
    (ticks(11) + ticks(12)) / 100.0
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let Some(ssp) = args.first() else {
        eprintln!("usage: master SSP [T_END] [H] [gauss-seidel|jacobi] [RUNS | --runs N] [PROBES]");
        std::process::exit(2);
    };
    let num = |k: usize, d: f64| args.get(k).and_then(|v| v.parse().ok()).unwrap_or(d);
    let (t_end, h) = (num(1, 20.0), num(2, 1e-3));
    let algorithm = args
        .get(3)
        .and_then(|a| Algorithm::parse(a))
        .unwrap_or(Algorithm::GaussSeidel);
    let quiet = args.get(4).is_some_and(|a| a == "--runs");
    let runs: usize = if quiet {
        num(5, 1.0) as usize
    } else {
        num(4, 5.0) as usize
    };
    let probes_arg = if quiet { args.get(6) } else { args.get(5) };
    let started = Instant::now();
    let system = System::load(std::path::Path::new(ssp)).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    });
    let load = started.elapsed().as_secs_f64();
    let probes: Vec<cosim::Probe> = probes_arg
        .map(|list| {
            list.split(',')
                .map(|name| {
                    let (c, v) = name.split_once('.').expect("component.variable");
                    let c = system.component(c).expect("a component");
                    (c, system.components[c].description().position(v).expect("a variable"))
                })
                .collect()
        })
        .unwrap_or_default();
    let ex = Experiment {
        t_end,
        h,
        algorithm,
        settings: &[],
        record: &probes,
    };
    let steps = cosim::steps(t_end, h).expect("whole steps");
    if !quiet {
        println!(
            "{ssp}: loaded in {:.1} ms; {t_end} s at h = {h} s ({steps} steps), {algorithm:?}, {} probes",
            1e3 * load,
            probes.len()
        );
    }
    let mut sum = 0.0;
    for r in 0..runs {
        let (wall, cpu0) = (Instant::now(), cpu());
        cosim::run(&system, &ex, |_, row| sum += row.iter().sum::<f64>()).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(1)
        });
        let (w, c) = (wall.elapsed().as_secs_f64(), cpu() - cpu0);
        if !quiet {
            println!(
                "run {r}: {:.1} ms wall, {:.0} ms CPU, {:.2} us wall per step",
                1e3 * w,
                1e3 * c,
                1e6 * w / steps as f64
            );
        }
    }
    if !quiet {
        println!("(checksum {sum:e})");
    }
}
