//! `asst sweep --ssp`: a study of the coupled system of an SSP over any of its components'
//! parameters and unconnected inputs (`--grid tool.P=2e4:1e5:9`), each point one coupled run of
//! the `cosim` master measured by the stick-slip measures of `asst couple`
//! (crate::couple::measures): a point's row holds what `asst couple --set ...` writes into
//! metrics.csv for the same settings.
//!
//! The system is loaded once (its FMUs unpacked and their libraries loaded once per process); each
//! run makes its own instances, on any thread. The names and the types of every point are checked
//! before any run; a value an FMU refuses, or a step it fails, is that point's row, with the FMU's
//! message, and the sweep goes on.

use std::path::Path;

use super::Points;
use super::design::{Axis, Design, parse_axis_of};
use crate::couple::measures::MEASURES;
use crate::couple::{self, Couple};
use cosim::{Probe, Setting, System};

/// What `asst sweep --ssp` was asked, before it is checked.
#[derive(Clone, Debug, Default)]
pub struct Request {
    pub ssp: std::path::PathBuf,
    pub t_end: Option<f64>,
    pub h: f64,
    pub master: String,
    pub sets: Vec<String>,
    pub grid: Vec<String>,
    pub random: Vec<String>,
    pub samples: Option<u64>,
    pub seed: u64,
    pub indices: Option<String>,
}

/// A checked coupled sweep.
pub struct CoupledPlan<'s> {
    system: &'s System,
    /// The fixed settings, the end, the step and the algorithm of every run.
    couple: Couple,
    design: Design,
    probes: Vec<Probe>,
    first: u64,
    end: u64,
    header: String,
    manifest: String,
}

/// FNV-1a of the SSP's bytes: a resumed sweep must run the same system.
fn fingerprint(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    Ok(format!("{h:016x}"))
}

impl<'s> CoupledPlan<'s> {
    pub fn new(system: &'s System, r: &Request) -> Result<Self, String> {
        let couple = Couple::new(system, r.t_end, r.h, &r.master, &r.sets)?;
        let probes = couple::signal_probes(system)?;
        let axes = |option, texts: &[String]| -> Result<Vec<Axis>, String> {
            texts
                .iter()
                .map(|t| parse_axis_of(option, t, false).map_err(|e| e.to_string()))
                .collect()
        };
        let fixed: Vec<String> = r
            .sets
            .iter()
            .map(|s| s.split('=').next().unwrap_or("").trim().to_string())
            .collect();
        let fixed: Vec<&str> = fixed.iter().map(String::as_str).collect();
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
            Some(text) => super::parse_indices(text, design.len())?,
        };
        let mut plan = Self {
            system,
            couple,
            design,
            probes,
            first,
            end,
            header: String::new(),
            manifest: String::new(),
        };
        // Every point's names and types (the FMUs judge the values when the point runs).
        for i in first..end {
            plan.settings(&plan.design.point(i))
                .map_err(|e| format!("point {i}: {e}"))?;
        }
        let names: Vec<&str> = plan.design.names().collect();
        plan.header = format!("index,{},{},status", names.join(","), MEASURES.join(","));
        let sets: Vec<String> = r.sets.iter().map(|s| format!("\"{}\"", s.replace('"', "'"))).collect();
        plan.manifest = format!(
            "{{\n  \"asst_sweep\": 1,\n  \"ssp\": \"{}\",\n  \"ssp_fnv1a\": \"{}\",\n  \"t_end\": {:e},\n  \"h\": {:e},\n  \"master\": \"{}\",\n  \"set\": [{}],\n  {},\n  \"points\": {},\n  \"indices\": [{first}, {end}],\n  \"columns\": \"{}\"\n}}\n",
            r.ssp.display().to_string().replace('\\', "/").replace('"', "'"),
            fingerprint(&r.ssp)?,
            plan.couple.t_end,
            plan.couple.h,
            r.master,
            sets.join(", "),
            plan.design.json(),
            plan.design.len(),
            plan.header
        );
        Ok(plan)
    }

    /// The fixed settings, then the point's values.
    fn settings(&self, values: &[f64]) -> Result<Vec<Setting>, String> {
        let mut out = self.couple.settings.clone();
        for (name, v) in self.design.names().zip(values) {
            out.push(couple::setting(self.system, &format!("{name}={v:e}"))?);
        }
        Ok(out)
    }
}

impl Points for CoupledPlan<'_> {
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
        let values = self.design.point(i);
        let mut line = format!("{i}");
        for v in &values {
            line.push_str(&format!(",{v:e}"));
        }
        let outcome = self.settings(&values).and_then(|settings| {
            let run = Couple {
                settings,
                ..self.couple.clone()
            };
            couple::measure(self.system, &run, &self.probes).map_err(|f| f.to_string())
        });
        match outcome {
            Ok(signals) => {
                for m in signals.measures() {
                    line.push_str(&format!(",{m:e}"));
                }
                line.push_str(",ok\n");
            }
            Err(e) => {
                line.push_str(&",".repeat(MEASURES.len()));
                line.push_str(&format!(",\"error: {}\"\n", e.replace('"', "\"\"")));
            }
        }
        line
    }
}
