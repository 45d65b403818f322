//! `asst`: runs the scenarios of Section 4 of the paper and writes CSV, events and plots.
//!
//! ```text
//! asst list
//! asst run figure7 --out out/ [--dt 0.001] [--t-end 5] [--set NAME=VALUE ...] [--no-plots]
//! asst study --out out/
//! asst sweep [figure7] --out DIR --grid P=2e4:1.5e5:64 --grid K_b=9.5e5:9.5e6:64:log [--map max_stroke]
//! asst sweep [figure7] --out DIR --random mu=0.1:0.3 --samples 100000 --seed 1
//! asst map DIR --metric max_stroke [--x P --y K_b] [--mark P=5e4,1e5]
//! asst design --grid tool.P=2e4:8e4:8 --random rock.W_ob=4e4:6e4 --samples 10   # points as CSV
//! asst couple fmu/DrillingSystem.ssp --out DIR [--t-end 60] [--h 1e-3] [--master jacobi] [--set tool.P=4e4 ...]
//! ```
//!
//! Every argument is checked before anything is written; a bad one gets a one-line error on
//! stderr and exit code 2, and the output directory is left untouched. Files are written under
//! temporary names and renamed into place only when all of them are complete.

#![forbid(unsafe_code)]

mod axes;
mod console;
mod couple;
mod plot;
mod progress;
mod run;
mod scenarios;
mod study;
mod suggest;
mod sweep;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::run::LOADING_NAMES;
use crate::sweep::map::{MapJob, parse_marks};
use crate::sweep::{Outcome, Plan, Request};
use asst_model::{Params, SCENARIOS};
use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "asst",
    version,
    about = "Anti stick-slip tool: run the scenarios of Section 4 of the paper",
    arg_required_else_help = true
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// List the named scenarios.
    List,
    /// Run named scenarios and write DIR/<scenario>.csv, DIR/<scenario>_events.json and
    /// DIR/<scenario>.png for each (and DIR/<scenario>_energy.png with energy=1); several
    /// scenarios are also drawn on the same axes in DIR/<a>+<b>.png (figure8: DIR/figure8.png).
    Run {
        /// Scenario names: figure7, figure8a, figure8b, figure8c, figure9 (see `asst list`), or
        /// figure8 for 8a, 8b and 8c compared.
        #[arg(required = true, num_args = 1..)]
        scenarios: Vec<String>,
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Output step \[s\]; rows at i * dt for i = 0, 1, ... while i * dt <= t_end.
        #[arg(long, default_value_t = 1e-3, value_parser = positive, allow_hyphen_values = true)]
        dt: f64,
        /// End time \[s\] (default: the scenario's, 5 s).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        t_end: Option<f64>,
        /// Override a parameter (M_b I_b K_b D_b theta P r_s mu g friction_model stroke e_stroke
        /// e_return energy; energy=1 adds the energy columns and a balance line) or the loading
        /// (Omega_t V_t W_0 W_1 T_0 T_1 omega: Phi_t = Omega_t t, U_t = V_t t,
        /// W_b = W_0 + W_1 sin(omega t), T_b = T_0 + T_1 sin(omega t)). Repeatable.
        #[arg(long = "set", value_name = "NAME=VALUE", value_parser = set_arg)]
        set: Vec<(String, f64)>,
        /// Write only the CSV and the events, no PNG.
        #[arg(long)]
        no_plots: bool,
    },
    /// The Section 4 loading under the screw friction model: the regimes over a grid of P and mu
    /// (DIR/study_regimes.csv and .png) and both models side by side (DIR/study_compare.csv);
    /// prints the tables (docs/physics.md).
    Study {
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// A parameter study: every point of a grid or random design run on all cores and measured
    /// (events, time in each state, largest stroke, peak T_i, dissipation) into DIR/sweep.csv;
    /// Ctrl-C keeps what finished and the same command resumes (docs/sweeps.md).
    Sweep {
        /// Scenario the points start from (see `asst list`; default figure7), or none with --ssp.
        scenario: Option<String>,
        /// Sweep the coupled system of this SSP instead (each point a run of `asst couple`,
        /// measured by its stick-slip measures); names are component.name, as tool.P.
        #[arg(long, value_name = "SSP")]
        ssp: Option<PathBuf>,
        /// Output directory: sweep.json (the plan), sweep.csv (one row per point).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        design: DesignArgs,
        /// A fixed override for every point, as in `asst run` (with --ssp: as in `asst couple`).
        /// Repeatable.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Output step \[s\] of each run (the step at which peak_T_i is sampled; default 1e-3).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        dt: Option<f64>,
        /// With --ssp: the communication step \[s\] of each coupled run.
        #[arg(long, default_value_t = 1e-3, value_parser = positive, allow_hyphen_values = true)]
        h: f64,
        /// With --ssp: the master's algorithm, gauss-seidel or jacobi.
        #[arg(long, default_value = "gauss-seidel")]
        master: String,
        /// End time of each run \[s\] (default: the scenario's, 5 s; the SSP's default experiment).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        t_end: Option<f64>,
        /// Threads (default: all cores).
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
        threads: Option<u16>,
        /// Check the design and print the plan (sweep.json) without running anything.
        #[arg(long)]
        dry_run: bool,
        /// Run the points inside the parameters' domain and record the others as rows with the
        /// status "invalid: ..." (without it, one such point refuses the sweep).
        #[arg(long)]
        skip_invalid: bool,
        /// When done, also write DIR/map_METRIC.png over the first two swept parameters.
        #[arg(long, value_name = "METRIC")]
        map: Option<String>,
        /// Values to mark on the map, NAME=V1,V2,... Repeatable.
        #[arg(long = "mark", value_name = "NAME=V1,V2")]
        mark: Vec<String>,
    },
    /// Run a coupled system (an SSP, e.g. fmu/DrillingSystem.ssp) with the co-simulation master
    /// and write DIR/coupled.csv (every output of every component at every communication point),
    /// DIR/metrics.csv (the stick-slip measures) and DIR/coupled.png (docs/coupling.md).
    Couple {
        /// The SSP: a .ssp archive, or a directory with SystemStructure.ssd.
        ssp: PathBuf,
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// End time \[s\] (default: the SSP's default experiment).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        t_end: Option<f64>,
        /// Communication step \[s\].
        #[arg(long, default_value_t = 1e-3, value_parser = positive, allow_hyphen_values = true)]
        h: f64,
        /// The algorithm: gauss-seidel (the string's end with its derivatives to the tool, the
        /// loads that follow it passed before any step) or jacobi (values only, as libcosim).
        #[arg(long, default_value = "gauss-seidel")]
        master: String,
        /// A start value for a component's parameter or unconnected input, as tool.P=4e4 or
        /// string.omega_td=1.5. Repeatable.
        #[arg(long = "set", value_name = "COMPONENT.NAME=VALUE")]
        set: Vec<String>,
        /// Write only the CSV files, no PNG.
        #[arg(long)]
        no_plots: bool,
    },
    /// The points of a design as CSV on stdout (index, then the values), with any names: for
    /// another program to run them, as python/asst_sweep.py does for the coupled system.
    Design {
        #[command(flatten)]
        design: DesignArgs,
    },
    /// A metric of a finished sweep as a PNG: a heat map over two swept parameters, points for a
    /// random design, a line over one (DIR/map_METRIC.png).
    Map {
        /// The sweep's output directory.
        dir: PathBuf,
        /// The column to colour by, e.g. max_stroke, t_activated, D_total.
        #[arg(long)]
        metric: String,
        /// The parameter across (default: the first swept).
        #[arg(long)]
        x: Option<String>,
        /// The parameter up (default: the second swept, if any).
        #[arg(long)]
        y: Option<String>,
        /// Values to mark, NAME=V1,V2,... Repeatable.
        #[arg(long = "mark", value_name = "NAME=V1,V2")]
        mark: Vec<String>,
        /// The PNG to write (default DIR/map_METRIC.png).
        #[arg(long)]
        png: Option<PathBuf>,
    },
}

/// The design of `asst sweep` and `asst design`.
#[derive(clap::Args, Debug)]
struct DesignArgs {
    /// A grid axis: N values from LO to HI, evenly or (`:log`) evenly in log. Repeatable: the
    /// grid is their product, the first varying slowest.
    #[arg(long = "grid", value_name = "NAME=LO:HI:N[:log]")]
    grid: Vec<String>,
    /// A random axis: uniform in [LO, HI) or (`:log`) in log; needs --samples. Repeatable.
    #[arg(long = "random", value_name = "NAME=LO:HI[:log]")]
    random: Vec<String>,
    /// Random draws (per grid point when both are given).
    #[arg(long)]
    samples: Option<u64>,
    /// Seed of the random draws.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Only the points A <= index < B (one chunk of a distributed sweep).
    #[arg(long, value_name = "A:B")]
    indices: Option<String>,
}

fn positive(text: &str) -> Result<f64, String> {
    match run::parse_number("value", text) {
        Ok(v) if v > 0.0 => Ok(v),
        _ => Err("allowed a finite number > 0".to_string()),
    }
}

fn set_arg(text: &str) -> Result<(String, f64), String> {
    run::parse_set(text).map_err(|e| e.to_string())
}

/// One line, whatever clap or the I/O layer had to say.
fn one_line(text: &str) -> String {
    text.lines()
        .take_while(|l| !l.starts_with("Usage:"))
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("For more information") && !l.starts_with("tip:"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn fail(code: u8, msg: &str) -> ExitCode {
    let msg = one_line(msg);
    if msg.starts_with("error:") {
        tell!("{msg}");
    } else {
        tell!("error: {msg}");
    }
    ExitCode::from(code)
}

fn list() {
    say!("{:<10} {:>6}  description", "scenario", "t_end");
    for s in SCENARIOS {
        say!("{:<10} {:>5}s  {}", s.name, s.t_end, s.description);
    }
    say!();
    say!("parameters for --set: {}", Params::NAMES.join(" "));
    say!("loading for --set:    {}", LOADING_NAMES.join(" "));
}

/// `asst study`: the tables on stdout, the files into `out`.
fn run_study(out: &Path) -> Result<(), String> {
    let text = |e: Box<dyn std::error::Error>| e.to_string();
    let (ps, mus, map) = study::regime_map().map_err(text)?;
    let (csv, md) = study::map_tables(&ps, &mus, &map);
    let png = study::map_png(&ps, &mus, &map).map_err(text)?;
    let (compare_csv, compare_md) = study::compare().map_err(text)?;
    fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for (name, bytes) in [
        ("study_regimes.csv", csv.as_bytes()),
        ("study_regimes.png", &png[..]),
        ("study_compare.csv", compare_csv.as_bytes()),
    ] {
        let path = out.join(name);
        fs::write(&path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        say!("wrote {}", path.display());
    }
    say!("\nRegimes (. never activates, L locks, R ratchets, O oscillates, C cycles):\n\n{md}");
    say!("Both models, t = 10-20 s:\n\n{compare_md}");
    Ok(())
}

fn main() -> ExitCode {
    let code = command();
    match console::stdout_failure() {
        Some(e) => fail(1, &format!("cannot write to stdout: {e}")),
        None => code,
    }
}

fn command() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version
            console::say(format_args!("{}", e.render()));
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // `asst` alone: the help, on stderr.
            console::tell(format_args!("{}", e.render()));
            return ExitCode::from(2);
        }
        Err(e) => return fail(2, &e.to_string()),
    };
    match cli.cmd {
        Cmd::Sweep {
            scenario,
            ssp,
            out,
            design,
            set,
            dt,
            h,
            master,
            t_end,
            threads,
            dry_run,
            skip_invalid,
            map,
            mark,
        } => {
            let marks = match parse_marks(&mark) {
                Ok(m) => m,
                Err(e) => return fail(2, &e),
            };
            let system = match &ssp {
                Some(_) if scenario.is_some() => {
                    return fail(2, "--ssp sweeps the coupled system: give no scenario with it");
                }
                Some(_) if dt.is_some() => {
                    return fail(2, "--dt is the output step of a scenario: with --ssp, --h is the step");
                }
                Some(_) if skip_invalid => {
                    return fail(
                        2,
                        "--skip-invalid is for a scenario's sweep: with --ssp a value an FMU refuses is already its point's row",
                    );
                }
                Some(path) => match cosim::System::load(path) {
                    Ok(s) => Some(s),
                    Err(e) => return fail(2, &e),
                },
                None => None,
            };
            let known: &[&str] = if system.is_some() {
                &couple::measures::MEASURES
            } else {
                &sweep::metrics::COLUMNS
            };
            if let Some(m) = map.as_deref().filter(|m| !known.contains(m)) {
                return fail(2, &format!("--map: {}", sweep::map::unknown_metric(m, known)));
            }
            if out.exists() && !out.is_dir() {
                return fail(2, &format!("--out {} exists and is not a directory", out.display()));
            }
            let plan: Box<dyn sweep::Points> = match (&system, ssp) {
                (Some(system), Some(ssp)) => {
                    let request = sweep::coupled::Request {
                        ssp,
                        t_end,
                        h,
                        master,
                        sets: set,
                        grid: design.grid,
                        random: design.random,
                        samples: design.samples,
                        seed: design.seed,
                        indices: design.indices,
                    };
                    match sweep::coupled::CoupledPlan::new(system, &request) {
                        Ok(plan) => Box::new(plan),
                        Err(e) => return fail(2, &e),
                    }
                }
                _ => {
                    let sets = match set.iter().map(|s| set_arg(s)).collect::<Result<Vec<_>, _>>() {
                        Ok(s) => s,
                        Err(e) => return fail(2, &format!("--set: {e}")),
                    };
                    let request = Request {
                        scenario: scenario.unwrap_or_else(|| "figure7".into()),
                        dt: dt.unwrap_or(1e-3),
                        t_end,
                        sets,
                        grid: design.grid,
                        random: design.random,
                        samples: design.samples,
                        seed: design.seed,
                        indices: design.indices,
                        skip_invalid,
                    };
                    match Plan::new(&request) {
                        Ok(plan) => Box::new(plan),
                        Err(e) => return fail(2, &e),
                    }
                }
            };
            if dry_run {
                console::say(format_args!("{}", plan.manifest()));
                return ExitCode::SUCCESS;
            }
            let start = std::time::Instant::now();
            let threads = threads.map(usize::from);
            match sweep::run(&*plan, &out, threads) {
                Err(e) => fail(1, &e),
                Ok(Outcome::Interrupted { done }) => {
                    tell!(
                        "interrupted: {done} of {} points kept in {}; the same command resumes",
                        plan.len(),
                        out.join(sweep::PARTIAL).display()
                    );
                    ExitCode::from(130)
                }
                Ok(Outcome::Complete {
                    ran,
                    failed,
                    first_failure,
                    invalid,
                }) => {
                    let s = sweep::seconds(start);
                    let cores = threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
                    say!(
                        "sweep: {} points, {ran} run now in {s:.2} s ({:.0} runs/s on {cores} threads)",
                        plan.len(),
                        ran as f64 / s.max(1e-9)
                    );
                    say!("wrote {}", out.join("sweep.csv").display());
                    if invalid > 0 {
                        tell!(
                            "{invalid} of {} points lie outside the parameters' domain: not run, their rows say why (status invalid)",
                            plan.len()
                        );
                    }
                    if let Some(metric) = map {
                        let drawn = MapJob::new(&out, &metric, None, None, marks, None).and_then(|job| job.write());
                        match drawn {
                            Ok(path) => say!("wrote {}", path.display()),
                            Err(e) => return fail(1, &e),
                        }
                    }
                    if failed > 0 {
                        let first = first_failure.unwrap_or_default();
                        return fail(
                            1,
                            &format!(
                                "{failed} of {} points failed (their rows say why); the first, {first}",
                                plan.len()
                            ),
                        );
                    }
                    ExitCode::SUCCESS
                }
            }
        }
        Cmd::Couple {
            ssp,
            out,
            t_end,
            h,
            master,
            set,
            no_plots,
        } => {
            if out.exists() && !out.is_dir() {
                return fail(2, &format!("--out {} exists and is not a directory", out.display()));
            }
            let system = match cosim::System::load(&ssp) {
                Ok(s) => s,
                Err(e) => return fail(2, &e),
            };
            let c = match couple::Couple::new(&system, t_end, h, &master, &set) {
                Ok(c) => c,
                Err(e) => return fail(2, &e),
            };
            match couple::command(&system, &c, &out, !no_plots) {
                Ok((files, summary)) => {
                    say!("{}: {summary}", system.name);
                    for f in files {
                        say!("wrote {}", f.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => fail(1, &e),
            }
        }
        Cmd::Design { design: d } => {
            match sweep::design_table(&d.grid, &d.random, d.samples, d.seed, d.indices.as_deref()) {
                Ok(csv) => {
                    console::say(format_args!("{csv}"));
                    ExitCode::SUCCESS
                }
                Err(e) => fail(2, &e),
            }
        }
        Cmd::Map {
            dir,
            metric,
            x,
            y,
            mark,
            png,
        } => {
            let marks = match parse_marks(&mark) {
                Ok(m) => m,
                Err(e) => return fail(2, &e),
            };
            // What the arguments name is checked first (exit 2), then the map is drawn (exit 1).
            let job = match MapJob::new(&dir, &metric, x, y, marks, png) {
                Ok(job) => job,
                Err(e) => return fail(2, &e),
            };
            match job.write() {
                Ok(path) => {
                    say!("wrote {}", path.display());
                    ExitCode::SUCCESS
                }
                Err(e) => fail(1, &e),
            }
        }
        Cmd::Study { out } => match run_study(&out) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => fail(1, &e),
        },
        Cmd::List => {
            list();
            ExitCode::SUCCESS
        }
        Cmd::Run {
            scenarios,
            out,
            dt,
            t_end,
            set,
            no_plots,
        } => match scenarios::run(&scenarios, &out, dt, t_end, &set, !no_plots) {
            Ok(()) => ExitCode::SUCCESS,
            Err((code, e)) => fail(code, &e),
        },
    }
}
