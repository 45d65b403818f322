//! `asst couple`: the coupled drilling system of an SSP (fmu/DrillingSystem.ssp: top drive ->
//! DrillString.fmu -> ASST.fmu -> BitRock.fmu) run by the `cosim` master, into
//!
//! * DIR/coupled.csv: `time`, then every output of every component as `component.variable`, one
//!   row per communication point from the start, 17 significant digits;
//! * DIR/metrics.csv: the stick-slip measures of the run ([`measures`]);
//! * DIR/coupled.png: bit and top-drive speed, the loads on the bit, the tool's stroke and state
//!   and the top-drive torque, over the run and over its last part.
//!
//! Everything is checked before a file is written; the files are written under temporary names
//! and renamed into place when the run is complete, so a failed run leaves nothing under a final
//! name.

pub mod measures;
mod plot;

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::progress::{Progress, Unit};
use cosim::description::{Causality, Type};
use cosim::{Algorithm, Experiment, Failure, Probe, Setting, System};
use measures::{MEASURES, SIGNALS, Signals};

/// What a coupled run is asked, checked against its system.
#[derive(Clone, Debug)]
pub struct Couple {
    pub t_end: f64,
    pub h: f64,
    pub algorithm: Algorithm,
    pub settings: Vec<Setting>,
}

impl Couple {
    /// Checks the options against `system`: the end time (default: the SSP's default experiment)
    /// and the step, the algorithm, every `--set`.
    pub fn new(system: &System, t_end: Option<f64>, h: f64, master: &str, sets: &[String]) -> Result<Self, String> {
        let t_end = match t_end.or(system.stop_time.map(|s| s - system.start_time)) {
            Some(t) => t,
            None => return Err("the SSP has no default experiment: give --t-end".into()),
        };
        cosim::steps(t_end, h).map_err(|e| format!("--t-end {t_end} --h {h}: {e}"))?;
        let algorithm = Algorithm::parse(master)
            .ok_or_else(|| format!("--master '{master}' is unknown: allowed gauss-seidel, jacobi"))?;
        let settings = sets.iter().map(|s| setting(system, s)).collect::<Result<_, _>>()?;
        Ok(Self {
            t_end,
            h,
            algorithm,
            settings,
        })
    }

    fn experiment<'a>(&'a self, record: &'a [Probe]) -> Experiment<'a> {
        Experiment {
            t_end: self.t_end,
            h: self.h,
            algorithm: self.algorithm,
            settings: &self.settings,
            record,
        }
    }
}

/// A `--set component.name=VALUE` checked against the system, with a guess at a mistyped name.
pub fn setting(system: &System, text: &str) -> Result<Setting, String> {
    system.setting(text).map_err(|e| {
        let (name, value) = text.split_once('=').unwrap_or((text, ""));
        let name = name.trim();
        let known = system.settable();
        if known.iter().any(|k| k == name) {
            // A value typed with its unit: what to type instead, in the FMU's unit.
            let unit = name.split_once('.').and_then(|(c, v)| {
                let d = system.components[system.component(c).ok()?].description();
                d.variables[d.position(v)?].unit.clone()
            });
            return match crate::suggest::unit_hint(name, value, unit.as_deref().unwrap_or("")) {
                Some(hint) => format!("--set {name}: '{}' is not a number: {hint}", value.trim()),
                None => e,
            };
        }
        // A variable the component lacks (not one it has but that cannot be set): a guess at it.
        let Some((c, var)) = name.split_once('.') else {
            return e;
        };
        let Ok(k) = system.component(c) else {
            return e;
        };
        if system.components[k].description().position(var).is_some() {
            return e;
        }
        let own = known.iter().filter_map(|n| n.strip_prefix(&format!("{c}.")));
        match crate::suggest::closest(var, own) {
            Some(v) => format!("--set {name}: {c} has no variable {var}: did you mean '{c}.{v}'?"),
            None => e,
        }
    })
}

/// Every output of every component, in the SSP's order of components and each FMU's order of
/// variables (Strings cannot be recorded).
pub fn outputs(system: &System) -> Vec<Probe> {
    let mut out = Vec::new();
    for (c, comp) in system.components.iter().enumerate() {
        for (v, var) in comp.description().variables.iter().enumerate() {
            if var.causality == Causality::Output && var.ty != Type::String {
                out.push((c, v));
            }
        }
    }
    out
}

/// The probes of the measures' signals, or why the system has none of them.
pub fn signal_probes(system: &System) -> Result<Vec<Probe>, String> {
    SIGNALS
        .iter()
        .map(|(_, name)| {
            let (c, v) = name.split_once('.').unwrap_or_default();
            let comp = system
                .component(c)
                .map_err(|e| format!("no stick-slip measures: {e}"))?;
            let var = system.components[comp]
                .description()
                .position(v)
                .ok_or_else(|| format!("no stick-slip measures: the system has no {name}"))?;
            Ok((comp, var))
        })
        .collect()
}

/// Runs `couple` recording only the measures' signals: what a sweep does for each point.
pub fn measure(system: &System, couple: &Couple, probes: &[Probe]) -> Result<Signals, Failure> {
    let mut s = Signals::default();
    cosim::run(system, &couple.experiment(probes), |t, row| s.push(t, row))?;
    Ok(s)
}

/// The measures as metrics.csv holds them (header and one row).
pub fn metrics_csv(values: &[f64]) -> String {
    let row: Vec<String> = values.iter().map(|v| format!("{v:e}")).collect();
    format!("{}\n{}\n", MEASURES.join(","), row.join(","))
}

/// `asst couple`: runs and writes DIR/coupled.csv, DIR/metrics.csv and (with `plot`)
/// DIR/coupled.png; returns the files written and a summary line.
pub fn command(system: &System, couple: &Couple, dir: &Path, plot: bool) -> Result<(Vec<PathBuf>, String), String> {
    let probes = outputs(system);
    let signals = signal_probes(system).ok();
    let columns: Vec<usize> = signals
        .iter()
        .flatten()
        .map(|p| probes.iter().position(|q| q == p).expect("a signal is an output"))
        .collect();
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let pid = std::process::id();
    let tmp = |name: &str| dir.join(format!(".asst-tmp-{pid}-{name}"));
    let mut names = vec!["coupled.csv"];
    if signals.is_some() {
        names.push("metrics.csv");
        if plot {
            names.push("coupled.png");
        }
    }
    let written: Vec<(PathBuf, PathBuf)> = names.iter().map(|n| (tmp(n), dir.join(n))).collect();
    let outcome = (|| -> Result<String, String> {
        let csv_path = &written[0].0;
        let file = fs::File::create(csv_path).map_err(|e| format!("cannot write {}: {e}", written[0].1.display()))?;
        let mut csv = BufWriter::new(file);
        let mut header = String::from("time");
        for &(c, v) in &probes {
            header.push(',');
            header.push_str(&system.label(c, v));
        }
        let io = |e: std::io::Error| format!("cannot write {}: {e}", written[0].1.display());
        writeln!(csv, "{header}").map_err(io)?;
        let mut s = Signals::default();
        let mut line = String::with_capacity(32 * (probes.len() + 1));
        let mut failed_io = None;
        let mut sub = vec![0.0; columns.len()];
        let started = Instant::now();
        let steps = cosim::steps(couple.t_end, couple.h).unwrap_or(0);
        let progress = Progress::new("couple", steps, Unit::Steps { h: couple.h });
        let mut step = 0;
        let r = cosim::run(system, &couple.experiment(&probes), |t, row| {
            progress.set(step);
            step += 1;
            line.clear();
            number(&mut line, t);
            for &v in row {
                line.push(',');
                number(&mut line, v);
            }
            line.push('\n');
            if failed_io.is_none()
                && let Err(e) = csv.write_all(line.as_bytes())
            {
                failed_io = Some(e);
            }
            if !columns.is_empty() {
                for (x, &k) in sub.iter_mut().zip(&columns) {
                    *x = row[k];
                }
                s.push(t, &sub);
            }
        });
        let seconds = started.elapsed().as_secs_f64();
        progress.finish();
        r.map_err(|f| f.to_string())?;
        if let Some(e) = failed_io {
            return Err(io(e));
        }
        csv.flush().map_err(io)?;
        let steps = s.time.len().max(1) - 1;
        let mut summary = format!(
            "{} s in {steps} steps of {} s ({}) in {seconds:.3} s",
            couple.t_end,
            couple.h,
            match couple.algorithm {
                Algorithm::GaussSeidel => "gauss-seidel",
                Algorithm::Jacobi => "jacobi",
            }
        );
        if signals.is_some() {
            let m = s.measures();
            fs::write(&written[1].0, metrics_csv(&m))
                .map_err(|e| format!("cannot write {}: {e}", written[1].1.display()))?;
            let parts: Vec<String> = MEASURES.iter().zip(m).map(|(n, v)| format!("{n} {v:.4}")).collect();
            summary.push_str(&format!("; {}", parts.join(", ")));
            if plot {
                let title = format!("{}: {}", system.name, settings_text(system, couple));
                let png =
                    plot::png(&s, &title, &m).map_err(|e| format!("cannot plot {}: {e}", written[2].1.display()))?;
                fs::write(&written[2].0, png).map_err(|e| format!("cannot write {}: {e}", written[2].1.display()))?;
            }
        } else {
            summary.push_str("; no stick-slip measures: the system lacks their signals");
        }
        Ok(summary)
    })();
    match outcome {
        Ok(summary) => {
            for (t, d) in &written {
                fs::rename(t, d).map_err(|e| format!("cannot write {}: {e}", d.display()))?;
            }
            Ok((written.into_iter().map(|(_, d)| d).collect(), summary))
        }
        Err(e) => {
            for (t, _) in &written {
                let _ = fs::remove_file(t);
            }
            Err(e)
        }
    }
}

/// The run's step, algorithm and settings, for a plot's title.
pub fn settings_text(system: &System, couple: &Couple) -> String {
    let mut parts = vec![format!("h = {} s", couple.h)];
    for s in &couple.settings {
        let value = match s.value {
            cosim::ssp::Value::Real(x) => format!("{x}"),
            cosim::ssp::Value::Integer(n) => n.to_string(),
            cosim::ssp::Value::Boolean(b) => b.to_string(),
        };
        parts.push(format!("{} = {value}", system.label(s.component, s.var)));
    }
    parts.join(", ")
}

/// A float with 17 significant digits: enough to read back the same f64.
fn number(out: &mut String, v: f64) {
    use std::fmt::Write as _;
    let _ = write!(out, "{v:.16e}");
}
