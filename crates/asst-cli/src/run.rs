//! Runs a named scenario of Section 4 with parameter and loading overrides, and writes its results.
//!
//! The half of the `asst` command line without plots or argument parsing: scenario + overrides ->
//! rows + events, and the exact text formats of the CSV and the events JSON. The rows come from
//! the model's one driving loop, [`asst_model::drive`].

use std::fmt::{self, Write as _};
use std::io::{self, Write};

use asst_model::{
    Event, HarmonicLoading, Loading, Outputs, ParamError, Params, SCENARIOS, Scenario, SolveError, Tool, scenario,
};

/// The CSV header: the names of [`Outputs::COLUMNS`], then `state`, then with `energy` the
/// names of [`Outputs::ENERGY_COLUMNS`].
pub fn csv_header(energy: bool) -> String {
    let mut names: Vec<&str> = Outputs::COLUMNS.iter().map(|(name, _)| *name).collect();
    names.push("state");
    if energy {
        names.extend(Outputs::ENERGY_COLUMNS.iter().map(|(name, _)| *name));
    }
    names.join(",")
}

/// The parameters of [`HarmonicLoading`] that `--set` accepts, beside [`Params::NAMES`].
pub const LOADING_NAMES: [&str; 7] = ["Omega_t", "V_t", "W_0", "W_1", "T_0", "T_1", "omega"];

/// The units of [`LOADING_NAMES`], in order (FMI notation).
pub const LOADING_UNITS: [&str; LOADING_NAMES.len()] = ["rad/s", "m/s", "N", "N", "N.m", "N.m", "rad/s"];

/// The unit of a parameter or a loading term that `--set` takes.
pub fn unit_of(name: &str) -> Option<&'static str> {
    asst_model::PARAMETERS
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.unit)
        .or_else(|| LOADING_NAMES.iter().position(|n| *n == name).map(|k| LOADING_UNITS[k]))
}

/// `unknown parameter 'K_B': did you mean 'K_b'?`, or with the list of names when none is close.
pub fn unknown_parameter(name: &str) -> String {
    match crate::suggest::closest(name, set_names()) {
        Some(k) => format!("unknown parameter '{name}': did you mean '{k}'?"),
        None => format!(
            "unknown parameter '{name}' (known: {}, {})",
            Params::NAMES.join(", "),
            LOADING_NAMES.join(", ")
        ),
    }
}

/// `'1e5kN' of P is not a number: values take no unit: ...`, or `'abc' of P is not a finite number`.
pub fn not_a_number(name: &str, text: &str) -> String {
    match crate::suggest::unit_hint(name, text, unit_of(name).unwrap_or("")) {
        Some(hint) => format!("'{text}' of {name} is not a number: {hint}"),
        None => format!("'{text}' of {name} is not a finite number"),
    }
}

/// The energy balance over a run with `energy = 1`, as one line.
pub fn energy_summary(o: &Outputs) -> String {
    let e = &o.energy;
    format!(
        "W_top {:.6e}, W_bit {:.6e}, W_g {:.6e} = dE_stored {:.6e} + D_friction {:.6e} + D_damper {:.6e} + D_impact {:.6e} (residual {:.1e})",
        e.W_top,
        e.W_bit,
        e.W_g,
        o.dE_stored,
        e.D_friction,
        e.D_damper,
        e.D_impact,
        o.energy_residual()
    )
}

/// Every name `--set` takes.
pub fn set_names() -> impl Iterator<Item = &'static str> {
    Params::NAMES.iter().chain(&LOADING_NAMES).copied()
}

/// The most output rows a run may produce (5 s at 1 ms is 5001); beyond it a typo such as
/// `--dt 1e-12` would exhaust memory and disk (a row is about 200 bytes in memory and 380 in the CSV).
pub const MAX_ROWS: f64 = 1e7;

/// Why a run was refused or failed. Every message is one line and names the culprit.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    UnknownScenario(String),
    /// `--set` text without `=`.
    BadSetSyntax(String),
    UnknownParameter(String),
    /// The value of `name` is not a finite number.
    NotANumber {
        name: String,
        text: String,
    },
    InvalidParam(ParamError),
    InvalidLoading {
        name: &'static str,
        value: f64,
    },
    BadDt(f64),
    BadTEnd(f64),
    TooManyRows {
        dt: f64,
        t_end: f64,
    },
    Solve(SolveError),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownScenario(s) => {
                let names: Vec<&str> = SCENARIOS.iter().map(|s| s.name).collect();
                write!(f, "unknown scenario '{s}' (known: {})", names.join(", "))
            }
            Self::BadSetSyntax(s) => write!(f, "'{s}' is not of the form NAME=VALUE"),
            Self::UnknownParameter(s) => f.write_str(&unknown_parameter(s)),
            Self::NotANumber { name, text } => write!(f, "value {}", not_a_number(name, text)),
            Self::InvalidParam(e) => write!(f, "{e}"),
            Self::InvalidLoading { name, value } => {
                write!(
                    f,
                    "loading parameter {name} = {value} is invalid: allowed a finite number"
                )
            }
            Self::BadDt(v) => write!(f, "output step dt = {v} is invalid: allowed a finite number > 0"),
            Self::BadTEnd(v) => write!(f, "end time t_end = {v} is invalid: allowed a finite number > 0"),
            Self::TooManyRows { dt, t_end } => write!(
                f,
                "t_end / dt = {t_end} / {dt} gives more than {MAX_ROWS:e} output rows: choose a larger dt"
            ),
            Self::Solve(e) => write!(f, "the solver stopped: {e}"),
        }
    }
}

impl std::error::Error for RunError {}

impl From<ParamError> for RunError {
    fn from(e: ParamError) -> Self {
        Self::InvalidParam(e)
    }
}

impl From<SolveError> for RunError {
    fn from(e: SolveError) -> Self {
        Self::Solve(e)
    }
}

/// Parses a number the way the command line accepts it: finite only (`f64::from_str` would also
/// take "NaN" and "inf").
pub fn parse_number(name: &str, text: &str) -> Result<f64, RunError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(RunError::NotANumber {
            name: name.to_string(),
            text: text.to_string(),
        }),
    }
}

/// Parses `NAME=VALUE` with a known NAME and a finite VALUE. Whether the value has physical
/// meaning is checked by [`Params::validate`] once all overrides are applied.
pub fn parse_set(text: &str) -> Result<(String, f64), RunError> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| RunError::BadSetSyntax(text.to_string()))?;
    let name = name.trim();
    if !Params::NAMES.contains(&name) && !LOADING_NAMES.contains(&name) {
        return Err(RunError::UnknownParameter(name.to_string()));
    }
    Ok((name.to_string(), parse_number(name, value)?))
}

fn loading_slot<'a>(l: &'a mut HarmonicLoading, name: &str) -> Option<(&'static str, &'a mut f64)> {
    Some(match name {
        "Omega_t" => ("Omega_t", &mut l.Omega_t),
        "V_t" => ("V_t", &mut l.V_t),
        "W_0" => ("W_0", &mut l.W_0),
        "W_1" => ("W_1", &mut l.W_1),
        "T_0" => ("T_0", &mut l.T_0),
        "T_1" => ("T_1", &mut l.T_1),
        "omega" => ("omega", &mut l.omega),
        _ => return None,
    })
}

/// The value of a loading parameter by name.
pub fn loading_get(l: &HarmonicLoading, name: &str) -> Option<f64> {
    let mut copy = *l;
    loading_slot(&mut copy, name).map(|(_, v)| *v)
}

/// A scenario with its overrides applied and checked, ready to run: nothing can be refused
/// after this but a solver failure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec {
    pub scenario: Scenario,
    /// Output step \[s\].
    pub dt: f64,
    /// Number of output steps: rows are at i * dt for i in 0..=n.
    pub n: u64,
}

impl RunSpec {
    /// Looks up the scenario by name, applies the overrides in order, and checks everything:
    /// the parameters (Params::validate), the loading (finite), dt and t_end (finite, > 0).
    /// `t_end = None` keeps the scenario's own end time.
    pub fn new(name: &str, dt: f64, t_end: Option<f64>, sets: &[(String, f64)]) -> Result<Self, RunError> {
        let mut s = scenario(name).ok_or_else(|| RunError::UnknownScenario(name.to_string()))?;
        for (k, v) in sets {
            if s.params.set(k, *v).is_some() {
                continue;
            }
            match loading_slot(&mut s.loading, k) {
                Some((_, slot)) => *slot = *v,
                None => return Err(RunError::UnknownParameter(k.clone())),
            }
        }
        s.params.validate()?;
        for name in LOADING_NAMES {
            let v = loading_get(&s.loading, name).unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(RunError::InvalidLoading { name, value: v });
            }
        }
        if let Some(t) = t_end {
            s.t_end = t;
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(RunError::BadDt(dt));
        }
        if !(s.t_end.is_finite() && s.t_end > 0.0) {
            return Err(RunError::BadTEnd(s.t_end));
        }
        let steps = s.t_end / dt;
        if steps >= MAX_ROWS {
            return Err(RunError::TooManyRows { dt, t_end: s.t_end });
        }
        // The last row is the last multiple of dt not beyond t_end, forgiving the rounding of
        // t_end / dt (5 / 0.001 = 5000.000000000001).
        let n = (steps * (1.0 + 4.0 * f64::EPSILON)).floor() as u64;
        Ok(Self { scenario: s, dt, n })
    }

    /// Time of output row i.
    pub fn time(&self, i: u64) -> f64 {
        i as f64 * self.dt
    }
}

/// The result of a run: one row of outputs per output step (including t = 0) and all events.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub spec: RunSpec,
    pub rows: Vec<Outputs>,
    pub events: Vec<Event>,
}

/// Runs the spec: the tool starts at rest at t = 0 under the loading (level-triggered
/// activation at once if T_e > T_a), then the driving loop of the module documentation.
pub fn run(spec: &RunSpec) -> Result<RunResult, RunError> {
    let s = &spec.scenario;
    let (rows, events) = drive(s.params, &s.loading, spec.dt, spec.n)?;
    Ok(RunResult {
        spec: *spec,
        rows,
        events,
    })
}

/// The driving loop for any [`Loading`]: a tool at rest at t = 0, outputs at t = i dt for
/// i = 0..=n (t = 0 included), each step `advance_to(t)` then `set_inputs(loading.inputs_at(t),
/// false)`; all events in time order.
pub fn drive(params: Params, loading: &dyn Loading, dt: f64, n: u64) -> Result<(Vec<Outputs>, Vec<Event>), RunError> {
    let mut tool = Tool::new(params, 0.0, loading.inputs_at(0.0))?;
    let mut rows = Vec::with_capacity(n as usize + 1);
    let mut events: Vec<Event> = tool.drain_events().collect();
    rows.push(tool.outputs());
    asst_model::drive(&mut tool, loading, dt, n, |tool| {
        events.extend(tool.drain_events());
        rows.push(tool.outputs());
    })?;
    Ok((rows, events))
}

/// A float with 17 significant digits: enough to read back the same f64.
fn num(out: &mut String, v: f64) {
    let _ = write!(out, "{v:.16e}");
}

/// Writes the CSV: [`csv_header`], then one row per output step, the columns of
/// [`Outputs::COLUMNS`] as floats with 17 significant digits and the state as its integer code
/// (0 non-activated, 1 compression, 2 transient equilibrium, 3 expansion).
/// With `energy`, the energy columns follow.
pub fn write_csv<W: Write>(mut w: W, rows: &[Outputs], energy: bool) -> io::Result<()> {
    let mut line = String::with_capacity(400);
    writeln!(w, "{}", csv_header(energy))?;
    for o in rows {
        line.clear();
        for (k, (_, column)) in Outputs::COLUMNS.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            num(&mut line, column(o));
        }
        let _ = write!(line, ",{}", o.state.code());
        if energy {
            for (_, column) in &Outputs::ENERGY_COLUMNS {
                line.push(',');
                num(&mut line, column(o));
            }
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    w.flush()
}

/// Writes the events as a JSON list of `{"t", "kind", "from", "to", "dPhi", "dPhi_dot"}`, one
/// object a line; floats in the shortest form that reads back the same f64 (always finite: the
/// solver refuses non-finite states).
pub fn write_events_json<W: Write>(mut w: W, events: &[Event]) -> io::Result<()> {
    let mut s = String::from("[");
    for (k, e) in events.iter().enumerate() {
        s.push_str(if k == 0 { "\n  " } else { ",\n  " });
        let _ = write!(
            s,
            "{{\"t\": {:e}, \"kind\": \"{}\", \"from\": {}, \"to\": {}, \"dPhi\": {:e}, \"dPhi_dot\": {:e}}}",
            e.t,
            e.kind.name(),
            e.from.code(),
            e.to.code(),
            e.dPhi,
            e.dPhi_dot
        );
    }
    s.push_str(if events.is_empty() { "]\n" } else { "\n]\n" });
    w.write_all(s.as_bytes())?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_set_accepts_params_and_loading_and_rejects_the_rest() {
        assert_eq!(parse_set("M_b=2e4").unwrap(), ("M_b".to_string(), 2e4));
        assert_eq!(parse_set("omega = 3").unwrap(), ("omega".to_string(), 3.0));
        assert!(matches!(parse_set("M_b"), Err(RunError::BadSetSyntax(_))));
        assert!(matches!(parse_set("X=1"), Err(RunError::UnknownParameter(_))));
        for bad in ["M_b=abc", "M_b=NaN", "M_b=inf", "M_b=-inf", "M_b="] {
            assert!(matches!(parse_set(bad), Err(RunError::NotANumber { .. })), "{bad}");
        }
    }

    #[test]
    fn spec_rejects_meaningless_values_by_name() {
        let set = |k: &str, v: f64| vec![(k.to_string(), v)];
        let e = RunSpec::new("figure7", 1e-3, None, &set("M_b", -1.0)).unwrap_err();
        assert!(e.to_string().contains("M_b"), "{e}");
        let e = RunSpec::new("figure7", 1e-3, None, &set("theta", 2.0)).unwrap_err();
        assert!(e.to_string().contains("theta"), "{e}");
        assert!(matches!(
            RunSpec::new("figure7", 0.0, None, &[]),
            Err(RunError::BadDt(_))
        ));
        assert!(matches!(
            RunSpec::new("figure7", 1e-3, Some(-1.0), &[]),
            Err(RunError::BadTEnd(_))
        ));
        assert!(matches!(
            RunSpec::new("figure7", 1e-3, Some(f64::NAN), &[]),
            Err(RunError::BadTEnd(_))
        ));
        assert!(matches!(
            RunSpec::new("figure10", 1e-3, None, &[]),
            Err(RunError::UnknownScenario(_))
        ));
        assert!(matches!(
            RunSpec::new("figure7", 1e-12, None, &[]),
            Err(RunError::TooManyRows { .. })
        ));
    }

    #[test]
    fn overrides_reach_params_and_loading() {
        let sets = vec![("P".to_string(), 1.25e5), ("W_1".to_string(), 2e4)];
        let spec = RunSpec::new("figure7", 1e-3, Some(2.0), &sets).unwrap();
        assert_eq!(spec.scenario.params.P, 1.25e5);
        assert_eq!(spec.scenario.loading.W_1, 2e4);
        assert_eq!(spec.scenario.t_end, 2.0);
        assert_eq!(spec.n, 2000);
    }

    /// The runner re-anchors the inputs at every output step; for the paper's loading that must
    /// change nothing but rounding, so a coarse and a fine output step agree at shared times
    /// (within 1e-9 of each signal's range).
    #[test]
    fn output_step_does_not_change_the_trajectory() {
        for name in ["figure7", "figure9"] {
            // Binary fractions, so that the shared times are the same f64.
            let fine = run(&RunSpec::new(name, 1.0 / 1024.0, Some(2.0), &[]).unwrap()).unwrap();
            let coarse = run(&RunSpec::new(name, 0.125, Some(2.0), &[]).unwrap()).unwrap();
            assert_eq!(coarse.rows.len(), 17);
            let range = |f: Get| {
                let (lo, hi) = fine
                    .rows
                    .iter()
                    .map(f)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
                hi - lo
            };
            type Get = fn(&Outputs) -> f64;
            let signals: [(&str, Get); 4] = [
                ("Phi_b", |o| o.Phi_b),
                ("U_b", |o| o.U_b),
                ("T_i", |o| o.T_i),
                ("omega_b", |o| o.omega_b),
            ];
            for (k, c) in coarse.rows.iter().enumerate() {
                let f = &fine.rows[128 * k];
                assert_eq!(c.t, f.t);
                assert_eq!(c.state, f.state, "{name} state at {}", c.t);
                for (sig, get) in signals {
                    let tol = 1e-9 * range(get);
                    assert!(
                        (get(c) - get(f)).abs() <= tol,
                        "{name} {sig} at {}: {} vs {}",
                        c.t,
                        get(c),
                        get(f)
                    );
                }
            }
            assert_eq!(fine.events.len(), coarse.events.len(), "{name}");
            for (a, b) in fine.events.iter().zip(&coarse.events) {
                assert_eq!(a.kind, b.kind);
                assert!((a.t - b.t).abs() <= 1e-9, "{name} event at {} vs {}", a.t, b.t);
            }
        }
    }

    #[test]
    fn row_count_counts_the_last_multiple_of_dt() {
        assert_eq!(RunSpec::new("figure7", 1e-3, None, &[]).unwrap().n, 5000);
        assert_eq!(RunSpec::new("figure7", 0.3, Some(1.0), &[]).unwrap().n, 3);
        assert_eq!(RunSpec::new("figure7", 0.1, Some(0.3), &[]).unwrap().n, 3);
    }
}
