//! Several runs on the same axes (Figure 8's point is the comparison of 8a, 8b and 8c): the
//! stroke, the bit's speed, the internal torque against each run's activation torque, and the
//! rotational phase portrait, one colour per run, under a header that says what differs between
//! the runs and what each did.

use super::{FAMILY, Res, encode_png, font, span_pad, tick};
use crate::run::{LOADING_NAMES, RunResult, loading_get};
use asst_model::{EventKind, Outputs, Params, ToolState};
use plotters::coord::Shift;
use plotters::prelude::*;

const WIDTH: u32 = 1600;
const HEIGHT: u32 = 1150;
/// One colour per run (blue, orange, green, purple, brown), told apart also by line width.
const COLOURS: [RGBColor; 5] = [
    RGBColor(20, 70, 200),
    RGBColor(230, 120, 0),
    RGBColor(0, 140, 70),
    RGBColor(150, 40, 170),
    RGBColor(120, 80, 40),
];

/// The parameters and loading terms whose values differ between the runs.
fn differing(runs: &[RunResult]) -> Vec<&'static str> {
    let value = |r: &RunResult, n: &str| {
        let s = &r.spec.scenario;
        s.params
            .get(n)
            .or_else(|| loading_get(&s.loading, n))
            .unwrap_or(f64::NAN)
    };
    Params::NAMES
        .iter()
        .chain(&LOADING_NAMES)
        .copied()
        .filter(|n| {
            runs.iter()
                .any(|r| value(r, n).to_bits() != value(&runs[0], n).to_bits())
        })
        .collect()
}

/// What a run did: its largest stroke, its activations and its time activated.
fn summary(r: &RunResult) -> String {
    let stroke = r.rows.iter().map(|o| o.dU).fold(0.0, f64::max);
    let activations = r
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Activation | EventKind::Reactivation))
        .count();
    let steps = r.rows.windows(2);
    let active: f64 = steps
        .filter(|w| w[0].state != ToolState::NonActivated)
        .map(|w| w[1].t - w[0].t)
        .sum();
    let t_end = r.rows.last().map_or(0.0, |o| o.t);
    format!(
        "largest stroke {:.1} mm, {activations} activations, activated {active:.2} s of {t_end} s",
        1e3 * stroke
    )
}

/// A value drawn against `x`: of a run, at one of its rows.
type Signal<'a> = &'a dyn Fn(&RunResult, &Outputs) -> f64;

/// One panel: `y` of every run against `x` (time unless a portrait), with `extra` lines dashed.
#[allow(clippy::too_many_arguments)]
fn panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    runs: &[RunResult],
    x: fn(&Outputs) -> f64,
    y: Signal<'_>,
    extra: Option<Signal<'_>>,
) -> Res<()> {
    let all = || runs.iter().flat_map(|r| r.rows.iter().map(move |o| (r, o)));
    let xr = span_pad(all().map(|(_, o)| x(o)), 0.02, 0.02);
    let yr = span_pad(
        all().flat_map(|(r, o)| [Some(y(r, o)), extra.map(|e| e(r, o))].into_iter().flatten()),
        0.05,
        0.08,
    );
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, 20))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(80)
        .build_cartesian_2d(xr.clone(), yr.clone())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| tick(*v, xr.end - xr.start))
        .y_label_formatter(&|v| tick(*v, yr.end - yr.start))
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 15))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    // The first run widest, so that a later one drawn over it leaves it visible.
    for (k, r) in runs.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let width = 2 + (runs.len() - 1 - k).min(2) as u32;
        chart.draw_series(LineSeries::new(
            r.rows.iter().map(|o| (x(o), y(r, o))),
            colour.stroke_width(width),
        ))?;
        if let Some(e) = extra {
            chart.draw_series(DashedLineSeries::new(
                r.rows.iter().map(|o| (x(o), e(r, o))),
                8,
                6,
                colour.stroke_width(2),
            ))?;
        }
    }
    Ok(())
}

/// The runs overlaid, as PNG bytes.
pub fn overlay_png(runs: &[RunResult]) -> Res<Vec<u8>> {
    font()?;
    let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let head_height = 50 + 24 * runs.len() as u32;
        let (head, body) = root.split_vertically(head_height);
        let big = (FAMILY, 24).into_text_style(&head);
        let small = (FAMILY, 16).into_text_style(&head);
        let names: Vec<&str> = runs.iter().map(|r| r.spec.scenario.name).collect();
        let differ = differing(runs);
        let title = if differ.is_empty() {
            format!("ASST: {} compared (the same parameters and loading)", names.join(", "))
        } else {
            format!(
                "ASST: {} compared: they differ in {}",
                names.join(", "),
                differ.join(", ")
            )
        };
        head.draw_text(&title, &big, (14, 8))?;
        for (k, r) in runs.iter().enumerate() {
            let y = 44 + 24 * k as i32;
            let colour = COLOURS[k % COLOURS.len()];
            head.draw(&PathElement::new(
                vec![(14, y + 9), (50, y + 9)],
                colour.stroke_width(4),
            ))?;
            let s = &r.spec.scenario;
            let values: Vec<String> = differ
                .iter()
                .map(|n| {
                    let v = s
                        .params
                        .get(n)
                        .or_else(|| loading_get(&s.loading, n))
                        .unwrap_or(f64::NAN);
                    let unit = crate::run::unit_of(n).unwrap_or("");
                    let scale = crate::axes::scale(unit, v.abs(), false);
                    let unit = if scale.unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {}", scale.unit)
                    };
                    format!("{n} = {}{unit}", crate::axes::tick_label(v / scale.factor))
                })
                .collect();
            let what = if values.is_empty() {
                String::new()
            } else {
                format!(" ({})", values.join(", "))
            };
            head.draw_text(&format!("{}{what}: {}", s.name, summary(r)), &small, (60, y))?;
        }
        let panels = body.split_evenly((2, 2));
        panel(
            &panels[0],
            "stroke dU = U_t - U_b (Eq 1)",
            "time t [s]",
            "dU [mm]",
            runs,
            |o| o.t,
            &|_, o| 1e3 * o.dU,
            None,
        )?;
        panel(
            &panels[1],
            "bit speed ω_b (the top's ω_t dashed)",
            "time t [s]",
            "angular velocity [rad/s]",
            runs,
            |o| o.t,
            &|_, o| o.omega_b,
            Some(&|_, o| o.omega_b + o.dPhi_dot),
        )?;
        panel(
            &panels[2],
            "internal torque T_i (each run's T_a dashed, Eqs 12-13)",
            "time t [s]",
            "torque [kN m]",
            runs,
            |o| o.t,
            &|_, o| 1e-3 * o.T_i,
            Some(&|_, o| 1e-3 * o.T_a),
        )?;
        panel(
            &panels[3],
            "rotational phase portrait",
            "ΔΦ = Φ_t − Φ_b [rad]",
            "dΔΦ/dt [rad/s]",
            runs,
            |o| o.dPhi,
            &|_, o| o.dPhi_dot,
            None,
        )?;
        root.present()?;
    }
    encode_png(&rgb, WIDTH, HEIGHT)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::{RunSpec, run};

    #[test]
    fn the_header_names_what_differs_between_the_runs() {
        let runs: Vec<RunResult> = ["figure8a", "figure8b", "figure8c"]
            .iter()
            .map(|n| run(&RunSpec::new(n, 1e-2, Some(1.0), &[]).unwrap()).unwrap())
            .collect();
        // Section 4.2: Figure 8 varies the pre-load P alone.
        assert_eq!(differing(&runs), vec!["P"]);
        assert!(differing(&runs[..1]).is_empty());
        assert!(overlay_png(&runs).unwrap().starts_with(b"\x89PNG"));
    }
}
