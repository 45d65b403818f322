//! What one run of a sweep records: the events by kind, the time in each state of
//! Table 1, the largest contraction, the peak internal torque and the energy dissipated.
//!
//! The counts, the times and the largest contraction are exact: times are summed between the
//! located events, and dPhi is monotone between events (its rate keeps its sign within a state
//! of Table 1), so its largest value is at an event or at the end. The peak |T_i| (Eq 12) is
//! sampled at the output step `dt`. The dissipation is the model's own accounting (`energy` = 1,
//! docs/physics.md), left empty when a run sets `energy` = 0.

use std::fmt::Write as _;

use crate::run::{RunError, RunSpec};
use asst_model::{EventCounts, Loading, Tool, ToolState};

/// The metric columns of a sweep's CSV, in order.
pub const COLUMNS: [&str; 19] = [
    "activations",
    "turns",
    "returns",
    "reactivations",
    "sticks",
    "slips",
    "flanks",
    "stroke_ends",
    "bounces",
    "t_rest",
    "t_compression",
    "t_held",
    "t_expansion",
    "t_activated",
    "max_dPhi",
    "max_stroke",
    "peak_T_i",
    "D_friction",
    "D_total",
];

/// The unit of a metric column (FMI notation, "" for a count).
pub fn unit(name: &str) -> Option<&'static str> {
    COLUMNS.iter().position(|c| *c == name).map(|k| match COLUMNS[k] {
        n if n.starts_with("t_") => "s",
        "max_dPhi" => "rad",
        "max_stroke" => "m",
        "peak_T_i" => "N.m",
        n if n.starts_with("D_") => "J",
        _ => "",
    })
}

/// What a metric column measures, in words for a plot's title.
pub fn words(name: &str) -> Option<&'static str> {
    Some(match name {
        "activations" => "activations",
        "turns" => "turns",
        "returns" => "returns",
        "reactivations" => "re-activations",
        "sticks" => "sticks",
        "slips" => "slips",
        "flanks" => "changes of flank",
        "stroke_ends" => "impacts on the end stop",
        "bounces" => "bounces",
        "t_rest" => "time at rest",
        "t_compression" => "time in compression",
        "t_held" => "time held (transient equilibrium)",
        "t_expansion" => "time in expansion",
        "t_activated" => "time activated",
        "max_dPhi" => "largest relative rotation",
        "max_stroke" => "largest stroke",
        "peak_T_i" => "peak internal torque",
        "D_friction" => "energy dissipated by friction",
        "D_total" => "energy dissipated",
        _ => return None,
    })
}

/// The metrics of one run.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    pub counts: EventCounts,
    /// Time in each state of Table 1, by its code \[s\].
    pub time_in: [f64; 4],
    /// The largest relative rotation dPhi \[rad\].
    pub max_dPhi: f64,
    /// The largest contraction dU = alpha dPhi \[m\] (Eq 1).
    pub max_stroke: f64,
    /// The largest |T_i| at the output steps [N m].
    pub peak_T_i: f64,
    /// Energy dissipated by the spline's friction, and by friction, damper and stops together \[J\];
    /// `None` without the accounting.
    pub D_friction: Option<f64>,
    pub D_total: Option<f64>,
}

/// Runs the spec (a tool at rest at t = 0, outputs at every dt, as `asst run`) and measures it.
#[allow(non_snake_case)]
pub fn measure(spec: &RunSpec) -> Result<Metrics, RunError> {
    let s = &spec.scenario;
    let mut tool = Tool::new(s.params, 0.0, s.loading.inputs_at(0.0))?;
    let mut time_in = [0.0; 4];
    let mut last = 0.0;
    let mut max_dPhi = 0.0f64;
    let mut peak_T_i = 0.0f64;
    let mut account = |tool: &mut Tool| {
        for e in tool.drain_events() {
            time_in[e.from.code() as usize] += e.t - last;
            last = e.t;
            max_dPhi = max_dPhi.max(e.dPhi);
        }
        let o = tool.outputs();
        max_dPhi = max_dPhi.max(o.dPhi);
        peak_T_i = peak_T_i.max(o.T_i.abs());
    };
    account(&mut tool);
    asst_model::drive(&mut tool, &s.loading, spec.dt, spec.n, &mut account)?;
    let end = tool.time();
    time_in[tool.state().code() as usize] += end - last;
    let e = tool.outputs().energy;
    let accounted = s.params.energy == 1.0;
    Ok(Metrics {
        counts: tool.counts(),
        time_in,
        max_dPhi,
        max_stroke: tool.derived().alpha * max_dPhi,
        peak_T_i,
        D_friction: accounted.then_some(e.D_friction),
        D_total: accounted.then_some(e.D_friction + e.D_damper + e.D_impact),
    })
}

impl Metrics {
    /// Appends the columns of [`COLUMNS`] to a CSV line, each after a comma; floats in the
    /// shortest form that reads back the same f64.
    pub fn write(&self, line: &mut String) {
        let c = &self.counts;
        for n in [
            c.activations,
            c.turns,
            c.returns,
            c.reactivations,
            c.sticks,
            c.slips,
            c.flanks,
            c.stroke_ends,
            c.bounces,
        ] {
            let _ = write!(line, ",{n}");
        }
        let rest = self.time_in[ToolState::NonActivated.code() as usize];
        let activated = self.time_in.iter().sum::<f64>() - rest;
        for v in [
            Some(rest),
            Some(self.time_in[ToolState::Compression.code() as usize]),
            Some(self.time_in[ToolState::TransientEquilibrium.code() as usize]),
            Some(self.time_in[ToolState::Expansion.code() as usize]),
            Some(activated),
            Some(self.max_dPhi),
            Some(self.max_stroke),
            Some(self.peak_T_i),
            self.D_friction,
            self.D_total,
        ] {
            line.push(',');
            if let Some(v) = v {
                let _ = write!(line, "{v:e}");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use asst_model::Outputs;

    /// Against the sampled history of `asst run` at a fine step: the states' times agree to the
    /// step, the largest contraction is at least the sampled one and within the motion of one step.
    #[test]
    fn metrics_agree_with_the_sampled_history() {
        for name in ["figure7", "figure8a", "figure9"] {
            let energy = vec![("energy".to_string(), 1.0)];
            let spec = RunSpec::new(name, 1e-3, None, &energy).unwrap();
            let m = measure(&spec).unwrap();
            let fine = crate::run::run(&RunSpec::new(name, 1e-4, None, &energy).unwrap()).unwrap();
            let mut sampled = [0.0; 4];
            for w in fine.rows.windows(2) {
                sampled[w[0].state.code() as usize] += w[1].t - w[0].t;
            }
            let events = fine.events.len() as f64;
            for (k, (exact, step)) in m.time_in.iter().zip(sampled).enumerate() {
                assert!(
                    (exact - step).abs() <= 1e-4 * events,
                    "{name} state {k}: {exact} vs {step}"
                );
            }
            assert!((m.time_in.iter().sum::<f64>() - 5.0).abs() < 1e-12);
            let max = |f: fn(&Outputs) -> f64| fine.rows.iter().map(f).fold(0.0, f64::max);
            let (dphi, rate) = (max(|o| o.dPhi), max(|o| o.dPhi_dot.abs()));
            assert!(m.max_dPhi >= dphi && m.max_dPhi <= dphi + rate * 1e-4, "{name}");
            assert_eq!(
                m.max_stroke,
                spec.scenario.params.r_s * spec.scenario.params.theta.tan() * m.max_dPhi
            );
            assert!(m.peak_T_i <= max(|o| o.T_i.abs()) && m.peak_T_i > 0.99 * max(|o| o.T_i.abs()));
            let last = fine.rows.last().unwrap();
            // The same integral, by quadrature over other pieces (the steps differ).
            let d = m.D_friction.unwrap();
            assert!((d - last.energy.D_friction).abs() <= 1e-9 * d.abs(), "{name}: {d}");
            let c = fine
                .events
                .iter()
                .filter(|e| e.kind == asst_model::EventKind::Return)
                .count();
            assert_eq!(m.counts.returns, c as u64);
        }
    }

    #[test]
    fn without_the_accounting_the_dissipation_is_left_empty() {
        let spec = RunSpec::new("figure7", 1e-3, Some(0.5), &[]).unwrap();
        let mut line = String::new();
        measure(&spec).unwrap().write(&mut line);
        assert!(line.ends_with(",,"), "{line}");
        assert_eq!(line.matches(',').count(), COLUMNS.len());
    }
}
