//! `asst run`'s files: for each scenario its CSV, its events and its plots (the energy balance
//! with `energy = 1`), written under temporary names and renamed into place when all are
//! complete; several scenarios are also drawn on the same axes.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::run::{self, RunResult, RunSpec};
use crate::{plot, say, sweep};

/// A file written under a temporary name in the output directory, renamed when all are done.
struct Pending {
    tmp: PathBuf,
    dest: PathBuf,
}

fn write_outputs(dir: &Path, result: &RunResult, plots: bool) -> Result<Vec<PathBuf>, String> {
    let name = result.spec.scenario.name;
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let pid = std::process::id();
    let pending = |file: String| Pending {
        tmp: dir.join(format!(".asst-tmp-{pid}-{file}")),
        dest: dir.join(file),
    };
    let mut files = vec![pending(format!("{name}.csv")), pending(format!("{name}_events.json"))];
    let energy = result.spec.scenario.params.energy == 1.0;
    if plots {
        files.push(pending(format!("{name}.png")));
        if energy {
            files.push(pending(format!("{name}_energy.png")));
        }
    }
    let create = |p: &Path| {
        fs::File::create(p)
            .map(BufWriter::new)
            .map_err(|e| format!("cannot write {}: {e}", p.display()))
    };
    fn io(p: &Path) -> impl Fn(std::io::Error) -> String + '_ {
        move |e| format!("cannot write {}: {e}", p.display())
    }
    let outcome = (|| {
        run::write_csv(create(&files[0].tmp)?, &result.rows, energy).map_err(io(&files[0].dest))?;
        run::write_events_json(create(&files[1].tmp)?, &result.events).map_err(io(&files[1].dest))?;
        if plots {
            let png = plot::figure_png(result).map_err(|e| format!("cannot plot {}: {e}", files[2].dest.display()))?;
            fs::write(&files[2].tmp, png).map_err(io(&files[2].dest))?;
            if energy {
                let png = plot::energy::energy_png(result)
                    .map_err(|e| format!("cannot plot {}: {e}", files[3].dest.display()))?;
                fs::write(&files[3].tmp, png).map_err(io(&files[3].dest))?;
            }
        }
        for f in &files {
            fs::rename(&f.tmp, &f.dest).map_err(|e| format!("cannot write {}: {e}", f.dest.display()))?;
        }
        Ok(())
    })();
    match outcome {
        Ok(()) => Ok(files.into_iter().map(|f| f.dest).collect()),
        Err(e) => {
            for f in &files {
                let _ = fs::remove_file(&f.tmp);
            }
            Err(e)
        }
    }
}

/// The scenario names of a group: `figure8` is Section 4.2's three pre-loads compared.
const GROUPS: [(&str, &[&str]); 1] = [("figure8", &["figure8a", "figure8b", "figure8c"])];

/// `asst run`: every scenario checked, then run and written; several are also overlaid. A
/// refusal is (2, why), a failure (1, why).
pub fn run(
    names: &[String],
    out: &Path,
    dt: f64,
    t_end: Option<f64>,
    set: &[(String, f64)],
    plots: bool,
) -> Result<(), (u8, String)> {
    let (names, overlay): (Vec<&str>, String) = match names {
        [one] if GROUPS.iter().any(|g| g.0 == one) => {
            let group = GROUPS.iter().find(|g| g.0 == one).map_or(&[][..], |g| g.1);
            (group.to_vec(), one.clone())
        }
        _ => (names.iter().map(String::as_str).collect(), names.join("+")),
    };
    let mut specs = Vec::new();
    for name in &names {
        match RunSpec::new(name, dt, t_end, set) {
            Ok(spec) => specs.push(spec),
            Err(e) => return Err((2, e.to_string())),
        }
    }
    if out.exists() && !out.is_dir() {
        return Err((2, format!("--out {} exists and is not a directory", out.display())));
    }
    let mut results = Vec::new();
    for spec in &specs {
        let result = run::run(spec).map_err(|e| (1, e.to_string()))?;
        let files = write_outputs(out, &result, plots).map_err(|e| (1, e))?;
        say!(
            "{}: {} rows (dt = {} s, t_end = {} s), {} events",
            spec.scenario.name,
            result.rows.len(),
            spec.dt,
            spec.time(spec.n),
            result.events.len()
        );
        if let Some(o) = result.rows.last().filter(|_| spec.scenario.params.energy == 1.0) {
            say!("energy over the run [J]: {}", run::energy_summary(o));
        }
        for f in files {
            say!("wrote {}", f.display());
        }
        results.push(result);
    }
    if plots && results.len() > 1 {
        let path = out.join(format!("{overlay}.png"));
        let drawn = plot::overlay::overlay_png(&results)
            .map_err(|e| format!("cannot plot {}: {e}", path.display()))
            .and_then(|png| {
                sweep::write_atomically(&path, &png).map_err(|e| format!("cannot write {}: {e}", path.display()))
            });
        drawn.map_err(|e| (1, e))?;
        say!("wrote {}", path.display());
    }
    Ok(())
}
