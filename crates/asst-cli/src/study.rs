//! `asst study`: the loading of Section 4 under the screw friction model
//! (docs/physics.md "The study"). Over a grid of pre-loads P and friction coefficients mu it runs
//! the tool for 20 s (twenty periods of the loading) and names the regime of the last ten: never
//! activates, locks (held for good), ratchets (sticks and slips without coming back to rest),
//! oscillates (activated throughout, no stick), cycles (back to rest every period). For chosen
//! points it compares both friction models period by period. Writes DIR/study_regimes.csv,
//! DIR/study_regimes.png and DIR/study_compare.csv, and prints the tables in Markdown.

use std::fmt::Write as _;

use crate::plot::{FAMILY, Res, encode_png, font};
use asst_model::{Event, EventKind, HarmonicLoading, Loading, Outputs, Params, Tool, ToolState, drive};
use plotters::prelude::*;

/// The regimes, in the order of the map's legend.
pub const REGIMES: [&str; 5] = ["never activates", "locks", "ratchets", "oscillates", "cycles"];

/// Length of a run and the start of the part classified \[s\].
const T_END: f64 = 20.0;
const T_SETTLED: f64 = 10.0;

/// The pre-loads and friction coefficients of the map.
fn grid() -> (Vec<f64>, Vec<f64>) {
    let p = (0..=24).map(|i| i as f64 * 5e3).collect();
    let mu = (0..=15).map(|i| i as f64 * 0.02).collect();
    (p, mu)
}

fn params(p_load: f64, mu: f64, friction_model: f64) -> Params {
    Params {
        P: p_load,
        mu,
        friction_model,
        energy: 1.0,
        ..Params::table2()
    }
}

/// The regime of the last ten periods, from the events.
pub fn regime(events: &[Event]) -> usize {
    if events.is_empty() {
        return 0;
    }
    let late: Vec<&Event> = events.iter().filter(|e| e.t >= T_SETTLED).collect();
    if late.is_empty() {
        return 1;
    }
    if late.iter().any(|e| e.kind == EventKind::Return) {
        4
    } else if late.iter().any(|e| e.kind == EventKind::Stick) {
        2
    } else {
        3
    }
}

/// One point's settled behaviour, per period of the loading (1 s).
pub struct Settled {
    pub regime: usize,
    /// The largest contraction dU over the last ten periods \[m\].
    pub stroke: f64,
    /// Fractions of time in the four states of Table 1.
    pub time_in: [f64; 4],
    /// Energy the spline's friction dissipates per period \[J\] (the paper's model can give less than
    /// zero in compression: this is the net over a period).
    pub friction_per_period: f64,
    /// Its negative part: the work friction does per period (0 with the screw model) \[J\].
    pub friction_work_per_period: f64,
    /// The longest lasting transient equilibrium \[s\].
    pub longest_hold: f64,
}

/// Runs one point at 1 ms and measures its last ten periods.
pub fn settle(p: Params) -> Res<Settled> {
    let loading = HarmonicLoading::paper();
    let mut tool = Tool::new(p, 0.0, loading.inputs_at(0.0))?;
    let n = (T_END / 1e-3).round() as u64;
    let mut rows: Vec<Outputs> = Vec::with_capacity(n as usize + 1);
    rows.push(tool.outputs());
    drive(&mut tool, &loading, 1e-3, n, |t| rows.push(t.outputs()))?;
    let late: Vec<&Outputs> = rows.iter().filter(|o| o.t >= T_SETTLED).collect();
    let mut time_in = [0.0; 4];
    let (mut hold, mut longest, mut negative) = (0.0f64, 0.0f64, 0.0f64);
    for w in late.windows(2) {
        time_in[w[0].state.code() as usize] += 1.0;
        hold = if w[0].state == ToolState::TransientEquilibrium {
            hold + 1e-3
        } else {
            0.0
        };
        longest = longest.max(hold);
        negative += (w[1].energy.D_friction - w[0].energy.D_friction).min(0.0);
    }
    let steps = (late.len() - 1) as f64;
    let periods = (T_END - T_SETTLED) * loading.omega / std::f64::consts::TAU;
    let (first, last) = (late[0], late[late.len() - 1]);
    Ok(Settled {
        regime: regime(tool.events()),
        stroke: late.iter().map(|o| o.dU).fold(0.0, f64::max),
        time_in: time_in.map(|n| n / steps),
        friction_per_period: (last.energy.D_friction - first.energy.D_friction) / periods,
        // (+ 0.0: no negative zero in the tables)
        friction_work_per_period: -negative / periods + 0.0,
        longest_hold: longest,
    })
}

/// The pre-loads P \[N\] and friction coefficients of the map, and the regime code of each point
/// (`map[mu index][P index]`).
pub type RegimeMap = (Vec<f64>, Vec<f64>, Vec<Vec<usize>>);

/// The regime of every grid point under the screw model (events only, one call per run).
pub fn regime_map() -> Res<RegimeMap> {
    let (ps, mus) = grid();
    let loading = HarmonicLoading::paper();
    let mut map = vec![vec![0; ps.len()]; mus.len()];
    for (j, &mu) in mus.iter().enumerate() {
        for (i, &p_load) in ps.iter().enumerate() {
            let mut p = params(p_load, mu, 1.0);
            p.energy = 0.0;
            let mut tool = Tool::new(p, 0.0, loading.inputs_at(0.0))?;
            tool.advance_to(T_END)?;
            map[j][i] = regime(tool.events());
        }
    }
    Ok((ps, mus, map))
}

const COLOURS: [RGBColor; 5] = [
    RGBColor(225, 225, 225),
    RGBColor(250, 215, 90),
    RGBColor(240, 140, 60),
    RGBColor(120, 170, 230),
    RGBColor(60, 160, 90),
];

/// The regime map as a PNG: P across, mu up, one coloured cell per run.
pub fn map_png(ps: &[f64], mus: &[f64], map: &[Vec<usize>]) -> Res<Vec<u8>> {
    font()?;
    let (w, h) = (1100u32, 700u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let (dp, dmu) = (ps[1] - ps[0], mus[1] - mus[0]);
        let x = (ps[0] - dp / 2.0) / 1e3..(ps[ps.len() - 1] + dp / 2.0) / 1e3;
        let y = mus[0] - dmu / 2.0..mus[mus.len() - 1] + dmu / 2.0;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Section 4 loading, screw friction model: regime of t = 10-20 s",
                (FAMILY, 24),
            )
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(x, y)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("pre-load P [kN]")
            .y_desc("friction coefficient mu [-]")
            .label_style((FAMILY, 16))
            .draw()?;
        for (j, row) in map.iter().enumerate() {
            for (i, &r) in row.iter().enumerate() {
                let (cx, cy) = (ps[i] / 1e3, mus[j]);
                chart.draw_series([Rectangle::new(
                    [(cx - dp / 2e3, cy - dmu / 2.0), (cx + dp / 2e3, cy + dmu / 2.0)],
                    COLOURS[r].filled(),
                )])?;
            }
        }
        // The paper's tool (Table 2): where Figure 7 sits on the map.
        let table2 = Params::table2();
        let paper = (table2.P / 1e3, table2.mu);
        chart
            .draw_series([Circle::new(paper, 9, BLACK.stroke_width(3))])?
            .label(format!("Table 2 (P = {} kN, mu = {})", paper.0, paper.1))
            .legend(|(x, y)| Circle::new((x + 8, y), 6, BLACK.stroke_width(3)));
        for (k, name) in REGIMES.iter().enumerate() {
            chart
                .draw_series([Rectangle::new([(0.0, 0.0), (0.0, 0.0)], COLOURS[k].filled())])?
                .label(*name)
                .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 16, y + 7)], COLOURS[k].filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, 16))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    encode_png(&rgb, w, h)
}

/// The map as CSV (P, mu, regime code, regime name) and as a Markdown table (mu down, P across).
pub fn map_tables(ps: &[f64], mus: &[f64], map: &[Vec<usize>]) -> (String, String) {
    let mut csv = String::from("P,mu,regime,name\n");
    let mut md = String::from("| mu \\ P [kN] |");
    for p in ps.iter().step_by(2) {
        let _ = write!(md, " {} |", p / 1e3);
    }
    md.push_str("\n| --- |");
    md.push_str(&" --- |".repeat(ps.len().div_ceil(2)));
    md.push('\n');
    let letters = ['.', 'L', 'R', 'O', 'C'];
    for (j, &mu) in mus.iter().enumerate() {
        let _ = write!(md, "| {mu:.2} |");
        for (i, &p) in ps.iter().enumerate() {
            let r = map[j][i];
            let _ = writeln!(csv, "{p},{mu},{r},{}", REGIMES[r]);
            if i % 2 == 0 {
                let _ = write!(md, " {} |", letters[r]);
            }
        }
        md.push('\n');
    }
    (csv, md)
}

/// The points compared under both models: (P, mu).
pub const COMPARED: [(f64, f64); 4] = [(8e4, 0.05), (6e4, 0.05), (3e4, 0.1), (5e4, 0.19)];

/// Both models side by side at the points of [`COMPARED`], as CSV and Markdown.
pub fn compare() -> Res<(String, String)> {
    let mut csv = String::from(
        "P,mu,model,regime,stroke_m,rest,compression,held,expansion,D_friction_per_period_J,friction_work_per_period_J,longest_hold_s\n",
    );
    let mut md = String::from(
        "| P [kN] | mu | model | regime | max dU [mm] | time at rest / C / held / E [%] | friction per period: net, work done [J] | longest hold [s] |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for (p_load, mu) in COMPARED {
        for (model, name) in [(0.0, "paper"), (1.0, "screw")] {
            let s = settle(params(p_load, mu, model))?;
            let t = s.time_in.map(|f| 100.0 * f);
            let _ = writeln!(
                csv,
                "{p_load},{mu},{name},{},{},{},{},{},{},{},{},{}",
                REGIMES[s.regime],
                s.stroke,
                s.time_in[0],
                s.time_in[1],
                s.time_in[2],
                s.time_in[3],
                s.friction_per_period,
                s.friction_work_per_period,
                s.longest_hold
            );
            let _ = writeln!(
                md,
                "| {} | {mu} | {name} | {} | {:.2} | {:.0} / {:.0} / {:.0} / {:.0} | {:.1}, {:.1} | {:.3} |",
                p_load / 1e3,
                REGIMES[s.regime],
                1e3 * s.stroke,
                t[0],
                t[1],
                t[2],
                t[3],
                s.friction_per_period,
                s.friction_work_per_period,
                s.longest_hold
            );
        }
    }
    Ok((csv, md))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quasi-static edges of the map at mu = 0.19, by hand: from rest the tool activates when
    /// max T_b > r_c (P + M_b g - max W_b), i.e. P < 9e3 / r_c + 9e4 - M_b g = 56.7 kN; it could
    /// expand back to dPhi = 0 only if min T_b < r_e (P + M_b g - min W_b), i.e.
    /// P > 7e3 / r_e + 7e4 - M_b g = 88.1 kN. No pre-load does both, so no full cycle.
    #[test]
    fn the_map_edges_at_mu_0_19_are_the_quasi_static_thresholds() {
        let p = Params::table2();
        let phi = p.mu.atan();
        let (r_c, r_e) = (p.r_s * (p.theta + phi).tan(), p.r_s * (p.theta - phi).tan());
        let activate_below = 9e3 / r_c + 9e4 - p.M_b * p.g;
        let return_above = 7e3 / r_e + 7e4 - p.M_b * p.g;
        assert!((activate_below - 56.7e3).abs() < 100.0 && (return_above - 88.1e3).abs() < 100.0);
        let loading = HarmonicLoading::paper();
        let regime_at = |p_load: f64| {
            let mut tool = Tool::new(params(p_load, p.mu, 1.0), 0.0, loading.inputs_at(0.0)).unwrap();
            tool.advance_to(T_END).unwrap();
            regime(tool.events())
        };
        assert_ne!(regime_at(activate_below * 0.99), 0);
        assert_eq!(regime_at(activate_below * 1.01), 0);
        for p_load in [0.0, 2e4, 4e4, 5.5e4] {
            assert_ne!(regime_at(p_load), 4, "P = {p_load}: a full cycle where none can be");
        }
    }

    #[test]
    fn regimes_follow_the_late_events() {
        let e = |t: f64, kind: EventKind| Event {
            t,
            kind,
            from: ToolState::Compression,
            to: ToolState::Expansion,
            dPhi: 0.1,
            dPhi_dot: 0.0,
        };
        assert_eq!(regime(&[]), 0);
        assert_eq!(regime(&[e(0.1, EventKind::Activation), e(0.4, EventKind::Stick)]), 1);
        assert_eq!(regime(&[e(0.1, EventKind::Activation), e(12.0, EventKind::Stick)]), 2);
        assert_eq!(regime(&[e(0.1, EventKind::Activation), e(12.0, EventKind::Turn)]), 3);
        assert_eq!(regime(&[e(11.0, EventKind::Stick), e(12.0, EventKind::Return)]), 4);
    }
}
