//! `asst sweep`: a parameter study of any scenario over a grid or a seeded random design
//! ([`design`]), each point run and measured ([`metrics`]) on all cores, into DIR/sweep.csv
//! (docs/sweeps.md).
//!
//! * The design and every point are checked before any run starts; a bad one is an error naming
//!   the option, the parameter and the value.
//! * DIR/sweep.json is the plan (scenario, overrides, axes, indices, columns). Rows are appended to
//!   DIR/sweep.partial.csv batch by batch, so Ctrl-C keeps what finished, and a rerun with the
//!   same plan and output resumes; a different plan in the same DIR is refused.
//! * Row i is a function of i alone, and DIR/sweep.csv is sorted by index: the file is the same,
//!   byte for byte, whatever the number of threads, the interruptions, or the split into chunks
//!   (`--indices A:B`, which the Dask entry point python/asst_sweep.py uses).

pub mod coupled;
pub mod design;
pub mod map;
pub mod metrics;

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::progress::{Progress, Unit};
use crate::run::{RunError, RunSpec};
use design::{Axis, Design, parse_axis};
use rayon::prelude::*;

/// What `asst sweep` was asked, before it is checked.
#[derive(Clone, Debug, Default)]
pub struct Request {
    pub scenario: String,
    pub dt: f64,
    pub t_end: Option<f64>,
    pub sets: Vec<(String, f64)>,
    pub grid: Vec<String>,
    pub random: Vec<String>,
    pub samples: Option<u64>,
    pub seed: u64,
    /// `A:B`: only the points A <= i < B.
    pub indices: Option<String>,
    /// Points outside the parameters' domain are rows with the status `invalid: ...`, not run,
    /// instead of refusing the sweep.
    pub skip_invalid: bool,
}

/// A checked sweep: the design, the fixed overrides and the range of points to run.
#[derive(Clone, Debug)]
pub struct Plan {
    scenario: String,
    dt: f64,
    t_end: Option<f64>,
    /// `energy = 1` (for the dissipation), then the user's `--set`s in order.
    sets: Vec<(String, f64)>,
    pub design: Design,
    /// The points run: `first..end`.
    pub first: u64,
    pub end: u64,
    /// The points in the range outside the parameters' domain (with `skip_invalid`).
    pub invalid: u64,
    /// The CSV header and the plan as DIR/sweep.json holds it.
    pub header: String,
    pub manifest: String,
}

/// Rows of a run that stopped early; the rest are in DIR/sweep.partial.csv.
pub const PARTIAL: &str = "sweep.partial.csv";

/// What [`run`] needs of a checked sweep: the points it runs, the file's header, the plan that
/// sweep.json holds (a resumed run must have the same) and one point's CSV row.
pub trait Points: Sync {
    /// The points run: `first..end`.
    fn range(&self) -> (u64, u64);
    fn header(&self) -> &str;
    fn manifest(&self) -> &str;
    /// Runs point i and formats its CSV row (with the newline); a failed run is a row too.
    fn row(&self, i: u64) -> String;
    /// Number of points in the range.
    fn len(&self) -> u64 {
        let (first, end) = self.range();
        end - first
    }
}

impl Points for Plan {
    fn range(&self) -> (u64, u64) {
        (self.first, self.end)
    }
    fn header(&self) -> &str {
        &self.header
    }
    fn manifest(&self) -> &str {
        &self.manifest
    }
    fn row(&self, i: u64) -> String {
        Plan::row(self, i)
    }
}

impl Plan {
    /// Checks the request whole, including every point in its range (`Params::validate` and the
    /// loading), so that no run starts on a design that would fail part way.
    pub fn new(r: &Request) -> Result<Self, String> {
        let axes = |option, texts: &[String]| -> Result<Vec<Axis>, String> {
            texts
                .iter()
                .map(|t| parse_axis(option, t).map_err(|e| e.to_string()))
                .collect()
        };
        let fixed: Vec<&str> = r.sets.iter().map(|(k, _)| k.as_str()).collect();
        let design = Design::new(
            axes("--grid", &r.grid)?,
            axes("--random", &r.random)?,
            r.samples,
            r.seed,
            &fixed,
        )
        .map_err(|e| e.to_string())?;
        let (first, end) = match &r.indices {
            None => (0, design.len()),
            Some(text) => parse_indices(text, design.len())?,
        };
        let mut sets = vec![("energy".to_string(), 1.0)];
        sets.extend(r.sets.iter().cloned());
        let mut plan = Self {
            scenario: r.scenario.clone(),
            dt: r.dt,
            t_end: r.t_end,
            sets,
            design,
            first,
            end,
            invalid: 0,
            header: String::new(),
            manifest: String::new(),
        };
        // The first bad point, in index order whatever the threads.
        let bad = (first..end)
            .into_par_iter()
            .map(|i| plan.spec(i).err().map(|e| (i, e)))
            .find_first(Option::is_some)
            .flatten();
        let base = match bad {
            None => plan.spec(first).map_err(|e| e.to_string())?,
            Some((i, e)) if !r.skip_invalid => {
                return Err(format!(
                    "point {i} ({}): {e}; --skip-invalid runs the other points and records such points as invalid",
                    plan.describe(i)
                ));
            }
            Some((i, e)) => {
                plan.invalid = (first..end).into_par_iter().filter(|&i| plan.spec(i).is_err()).count() as u64;
                let valid = (first..end).into_par_iter().find_first(|&i| plan.spec(i).is_ok());
                match valid {
                    Some(k) => plan.spec(k).map_err(|e| e.to_string())?,
                    None => {
                        return Err(format!(
                            "every one of the {} points is invalid; the first, point {i} ({}): {e}",
                            end - first,
                            plan.describe(i)
                        ));
                    }
                }
            }
        };
        let names: Vec<&str> = plan.design.names().collect();
        plan.header = format!("index,{},{},status", names.join(","), metrics::COLUMNS.join(","));
        let sets: Vec<String> = r.sets.iter().map(|(k, v)| format!("[\"{k}\", {v:e}]")).collect();
        // Only a sweep that skips invalid points says so: the plans of earlier sweeps stay the same.
        let skip = if r.skip_invalid {
            "\n  \"skip_invalid\": true,"
        } else {
            ""
        };
        plan.manifest = format!(
            "{{\n  \"asst_sweep\": 1,\n  \"scenario\": \"{}\",\n  \"t_end\": {:e},\n  \"dt\": {:e},\n  \"set\": [{}],\n  {},{skip}\n  \"points\": {},\n  \"indices\": [{first}, {end}],\n  \"columns\": \"{}\"\n}}\n",
            plan.scenario,
            base.time(base.n),
            plan.dt,
            sets.join(", "),
            plan.design.json(),
            plan.design.len(),
            plan.header
        );
        Ok(plan)
    }

    /// The run of point i: the scenario with the fixed overrides, then the point's values.
    fn spec(&self, i: u64) -> Result<RunSpec, RunError> {
        self.spec_of(self.design.point(i))
    }

    /// The run of the point with these values (in the order of [`Design::names`]).
    fn spec_of(&self, values: Vec<f64>) -> Result<RunSpec, RunError> {
        let mut sets = self.sets.clone();
        sets.extend(self.design.names().map(str::to_string).zip(values));
        RunSpec::new(&self.scenario, self.dt, self.t_end, &sets)
    }

    fn describe(&self, i: u64) -> String {
        let values = self.design.point(i);
        let pairs: Vec<String> = self
            .design
            .names()
            .zip(values)
            .map(|(k, v)| format!("{k} = {v:e}"))
            .collect();
        pairs.join(", ")
    }

    /// Runs point i and formats its CSV row (with the newline). A run the solver stops is a row
    /// with empty metrics and the reason as its status (`error: ...`); so is a point outside the
    /// parameters' domain, not run (`invalid: ...`, only with `skip_invalid`).
    pub fn row(&self, i: u64) -> String {
        let mut line = format!("{i}");
        let values = self.design.point(i);
        for v in &values {
            line.push_str(&format!(",{v:e}"));
        }
        let (status, e) = match self.spec_of(values) {
            Err(e) => ("invalid", e),
            Ok(spec) => match metrics::measure(&spec) {
                Ok(m) => {
                    m.write(&mut line);
                    line.push_str(",ok\n");
                    return line;
                }
                Err(e) => ("error", e),
            },
        };
        line.push_str(&",".repeat(metrics::COLUMNS.len()));
        line.push_str(&format!(",\"{status}: {}\"\n", e.to_string().replace('"', "\"\"")));
        line
    }
}

/// `asst design`: the points of a design as CSV (`index`, then the values in the shortest form
/// that reads back the same f64), names unchecked, for another program to run: the coupled
/// system's sweeps of python/asst_sweep.py. The points are those `asst sweep` would run.
pub fn design_table(
    grid: &[String],
    random: &[String],
    samples: Option<u64>,
    seed: u64,
    indices: Option<&str>,
) -> Result<String, String> {
    let axes = |option, texts: &[String]| -> Result<Vec<Axis>, String> {
        texts
            .iter()
            .map(|t| design::parse_axis_of(option, t, false).map_err(|e| e.to_string()))
            .collect()
    };
    let design =
        Design::new(axes("--grid", grid)?, axes("--random", random)?, samples, seed, &[]).map_err(|e| e.to_string())?;
    let (first, end) = match indices {
        None => (0, design.len()),
        Some(text) => parse_indices(text, design.len())?,
    };
    let names: Vec<&str> = design.names().collect();
    let mut csv = format!("index,{}\n", names.join(","));
    for i in first..end {
        csv.push_str(&i.to_string());
        for v in design.point(i) {
            csv.push_str(&format!(",{v:e}"));
        }
        csv.push('\n');
    }
    Ok(csv)
}

/// Parses `A:B` with A < B <= len.
fn parse_indices(text: &str, len: u64) -> Result<(u64, u64), String> {
    let bad = || format!("--indices '{text}' is invalid: allowed A:B with 0 <= A < B <= {len} (the design's points)");
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (a, b): (u64, u64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a < b && b <= len { Ok((a, b)) } else { Err(bad()) }
}

/// Set by Ctrl-C: no new run starts, the finished ones are kept.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the Ctrl-C handler once per process; a second Ctrl-C exits at once (the rows of
/// finished batches are on disk already).
fn catch_interrupt() {
    static ONCE: OnceLock<()> = OnceLock::new();
    ONCE.get_or_init(|| {
        let _ = ctrlc::set_handler(|| {
            if INTERRUPTED.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
    });
}

/// How a sweep ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// All points are in DIR/sweep.csv; `ran` of them in this call; `failed` of them are rows of
    /// a run that stopped, the first of which `first_failure` quotes; `invalid` of them are points
    /// outside the parameters' domain, not run.
    Complete {
        ran: u64,
        failed: u64,
        first_failure: Option<String>,
        invalid: u64,
    },
    /// Stopped by Ctrl-C with `done` of the points on disk.
    Interrupted { done: u64 },
}

/// Runs the plan into `dir` on `threads` threads (all cores for `None`), resuming what a
/// previous call with the same plan left.
pub fn run(plan: &(impl Points + ?Sized), dir: &Path, threads: Option<usize>) -> Result<Outcome, String> {
    let (first, end) = plan.range();
    let final_csv = dir.join("sweep.csv");
    let manifest = dir.join("sweep.json");
    let partial = dir.join(PARTIAL);
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |e: std::io::Error| format!("cannot write {}: {e}", p.display())
    };
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    match fs::read_to_string(&manifest) {
        Ok(old) if old != plan.manifest() => {
            return Err(format!(
                "{} holds another sweep (its sweep.json differs): choose another --out or remove it",
                dir.display()
            ));
        }
        Ok(_) if final_csv.exists() => return complete(&final_csv, 0),
        Ok(_) => {}
        Err(_) => {
            // A new sweep: no rows of another plan may be resumed.
            if partial.exists() || final_csv.exists() {
                return Err(format!(
                    "{} holds sweep results without their sweep.json: choose another --out or remove them",
                    dir.display()
                ));
            }
            write_atomically(&manifest, plan.manifest().as_bytes()).map_err(io(&manifest))?;
        }
    }
    let (mut done, mut sorted) = resume(plan, &partial)?;
    let mut out = BufWriter::new(
        OpenOptions::new()
            .create(true)
            .append(true)
            .open(&partial)
            .map_err(io(&partial))?,
    );
    if done.count == 0 && fs::metadata(&partial).map(|m| m.len() == 0).unwrap_or(true) {
        writeln!(out, "{}", plan.header()).map_err(io(&partial))?;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("cannot start the threads: {e}"))?;
    if done.count > 0 {
        crate::tell!(
            "resuming {}: {} of {} points are kept in {PARTIAL}, {} to run",
            dir.display(),
            done.count,
            plan.len(),
            plan.len() - done.count
        );
    }
    let progress = Progress::new("sweep", plan.len() - done.count, Unit::Points);
    catch_interrupt();
    let batch = 64 * pool.current_num_threads() as u64;
    let mut ran = 0;
    // The points not done, a batch of indices at a time (no list of all: a design may hold 1e8).
    let mut next = first;
    while next < end {
        let upto = (next + batch).min(end);
        let chunk: Vec<u64> = (next..upto).filter(|&i| !done.has(i - first)).collect();
        next = upto;
        let rows: Vec<Option<String>> = pool.install(|| {
            chunk
                .par_iter()
                .map(|&i| {
                    if INTERRUPTED.load(Ordering::SeqCst) {
                        return None;
                    }
                    let row = plan.row(i);
                    progress.inc();
                    Some(row)
                })
                .collect()
        });
        for (&i, row) in chunk.iter().zip(&rows) {
            if let Some(row) = row {
                out.write_all(row.as_bytes()).map_err(io(&partial))?;
                sorted &= done.last.is_none_or(|l| i > l);
                done.add(i - first, i);
                ran += 1;
            } else {
                sorted = false;
            }
        }
        out.flush().map_err(io(&partial))?;
        if INTERRUPTED.load(Ordering::SeqCst) {
            progress.abandon();
            return Ok(Outcome::Interrupted { done: done.count });
        }
    }
    progress.finish();
    drop(out);
    if sorted {
        fs::rename(&partial, &final_csv).map_err(io(&final_csv))?;
    } else {
        sort_into(&partial, &final_csv)?;
    }
    complete(&final_csv, ran)
}

/// The outcome of a complete sweep: its failed rows counted in `csv` (a row's status is its last
/// column, "ok" or the error).
fn complete(csv: &Path, ran: u64) -> Result<Outcome, String> {
    let text = fs::read_to_string(csv).map_err(|e| format!("cannot read {}: {e}", csv.display()))?;
    let (mut failed, mut invalid) = (0, 0);
    let mut first_failure = None;
    for line in text.lines().skip(1).filter(|l| !l.ends_with(",ok")) {
        if line.ends_with('"') && line.contains(",\"invalid: ") {
            invalid += 1;
            continue;
        }
        failed += 1;
        if first_failure.is_none() {
            let index = line.split(',').next().unwrap_or("?");
            let status = line.split_once(",\"").map_or(line, |(_, s)| s.trim_end_matches('"'));
            first_failure = Some(format!("point {index}: {}", status.replace("\"\"", "\"")));
        }
    }
    Ok(Outcome::Complete {
        ran,
        failed,
        first_failure,
        invalid,
    })
}

/// The points already on disk, by offset from the first.
struct Done {
    bits: Vec<u64>,
    count: u64,
    last: Option<u64>,
}

impl Done {
    fn has(&self, k: u64) -> bool {
        self.bits[(k / 64) as usize] >> (k % 64) & 1 == 1
    }
    fn add(&mut self, k: u64, i: u64) {
        self.bits[(k / 64) as usize] |= 1 << (k % 64);
        self.count += 1;
        self.last = Some(i);
    }
}

/// Reads DIR/sweep.partial.csv: the indices of its complete rows, and whether they are in order.
/// A row cut short by a second Ctrl-C or a crash is cut off the file.
fn resume(plan: &(impl Points + ?Sized), partial: &Path) -> Result<(Done, bool), String> {
    let (first, end) = plan.range();
    let mut done = Done {
        bits: vec![0; plan.len().div_ceil(64) as usize],
        count: 0,
        last: None,
    };
    let Ok(file) = File::open(partial) else {
        return Ok((done, true));
    };
    let bad = |what: &str| format!("{}: {what}; remove it to start the sweep again", partial.display());
    let mut reader = BufReader::new(file);
    let (mut line, mut complete, mut sorted) = (String::new(), 0u64, true);
    while reader.read_line(&mut line).map_err(|e| bad(&e.to_string()))? > 0 {
        if !line.ends_with('\n') {
            break;
        }
        if complete == 0 {
            if line.trim_end() != plan.header() {
                return Err(bad("its header is not this sweep's"));
            }
        } else {
            let i: u64 = line
                .split(',')
                .next()
                .and_then(|s| s.parse().ok())
                .filter(|i| (first..end).contains(i))
                .ok_or_else(|| bad(&format!("line {} has no index of this sweep", complete + 1)))?;
            if done.has(i - first) {
                return Err(bad(&format!("point {i} is in it twice")));
            }
            sorted &= done.last.is_none_or(|l| i > l);
            done.add(i - first, i);
        }
        complete += line.len() as u64;
        line.clear();
    }
    let file = OpenOptions::new()
        .write(true)
        .open(partial)
        .map_err(|e| bad(&e.to_string()))?;
    file.set_len(complete).map_err(|e| bad(&e.to_string()))?;
    Ok((done, sorted))
}

/// Writes the rows of `partial` sorted by index into `dest`, then removes `partial`.
fn sort_into(partial: &Path, dest: &Path) -> Result<(), String> {
    let text = fs::read_to_string(partial).map_err(|e| format!("cannot read {}: {e}", partial.display()))?;
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let mut rows: Vec<(u64, &str)> = lines
        .map(|l| (l.split(',').next().and_then(|s| s.parse().ok()).unwrap_or(u64::MAX), l))
        .collect();
    rows.sort_unstable_by_key(|r| r.0);
    let mut out = String::with_capacity(text.len());
    out.push_str(header);
    out.push('\n');
    for (_, l) in rows {
        out.push_str(l);
        out.push('\n');
    }
    write_atomically(dest, out.as_bytes()).map_err(|e| format!("cannot write {}: {e}", dest.display()))?;
    fs::remove_file(partial).map_err(|e| format!("cannot remove {}: {e}", partial.display()))
}

/// Writes under a temporary name in the same directory, then renames into place.
pub fn write_atomically(dest: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = dest.with_file_name(format!(".asst-tmp-{}-{name}", std::process::id()));
    fs::write(&tmp, bytes)?;
    fs::rename(&tmp, dest)
}

/// Seconds since `start`, for the summary line.
pub fn seconds(start: Instant) -> f64 {
    start.elapsed().as_secs_f64()
}
