//! The coupled run as one PNG: six panels (bit and top-drive speed, torque and weight on bit, the
//! tool's stroke and state, the top-drive torque), each over the whole run (left) and over one
//! stick-slip cycle near its end (right), under a header with the settings and the measures.

use std::ops::Range;

use super::measures::{MEASURES, Signals};
use crate::plot::{FAMILY, Res, encode_png, font, span_pad, tick};
use plotters::coord::Shift;
use plotters::prelude::*;

const WIDTH: u32 = 1800;
const HEIGHT: u32 = 1500;
const BIT: RGBColor = RGBColor(20, 70, 200);
const TOP: RGBColor = RGBColor(220, 30, 30);

/// The panels: (role, second role drawn dashed, axis label, scale).
const PANELS: [(&str, Option<&str>, &str, f64); 6] = [
    ("omega_bit", Some("omega_td"), "speed [rad/s]", 1.0),
    ("TOB", None, "torque on bit [kN m]", 1e-3),
    ("WOB", None, "weight on bit [kN]", 1e-3),
    ("stroke", None, "tool stroke dU [mm]", 1e3),
    ("state", None, "tool state (0 rest, 1 C, 2 TE, 3 E)", 1.0),
    ("T_drive", None, "top-drive torque [kN m]", 1e-3),
];

/// The window of one stick-slip cycle at the end: between the last two breakaways of the bit
/// (its speed rising through 5 % of the top drive's) in the second half, or the last sixth of
/// the run where there are fewer.
fn zoom(s: &Signals) -> Range<usize> {
    let n = s.time.len();
    let (w, top) = (s.get("omega_bit"), s.get("omega_td"));
    let rises: Vec<usize> = (n / 2 + 1..n)
        .filter(|&k| w[k - 1].abs() < 0.05 * top[k - 1] && w[k].abs() >= 0.05 * top[k])
        .collect();
    match rises.as_slice() {
        [.., a, b] if b - a >= 10 => {
            let pad = (b - a) / 8;
            a.saturating_sub(pad)..(b + pad).min(n)
        }
        _ => n - n / 6..n,
    }
}

fn panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    s: &Signals,
    range: Range<usize>,
    (role, second, label, scale): (&str, Option<&str>, &str, f64),
) -> Res<()> {
    let t = &s.time[range.clone()];
    let (t0, t1) = (t[0], t[t.len() - 1].max(t[0] + 1e-9));
    let main: Vec<f64> = s.get(role)[range.clone()].iter().map(|v| v * scale).collect();
    let other: Option<Vec<f64>> = second.map(|r| s.get(r)[range.clone()].iter().map(|v| v * scale).collect());
    let yr = span_pad(main.iter().chain(other.iter().flatten()).copied(), 0.06, 0.12);
    let mut chart = ChartBuilder::on(area)
        .margin(6)
        .x_label_area_size(34)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, yr.clone())?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(label)
        .x_label_formatter(&|v| tick(*v, t1 - t0))
        .y_label_formatter(&|v| tick(*v, yr.end - yr.start))
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 15))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let pts = |y: &[f64]| {
        let mut out = Vec::with_capacity(2 * y.len());
        for (k, (&x, &v)) in t.iter().zip(y).enumerate() {
            // The state holds until the next point: drawn as steps.
            if role == "state" && k > 0 {
                out.push((x, y[k - 1]));
            }
            out.push((x, v));
        }
        out
    };
    chart.draw_series(LineSeries::new(pts(&main), BIT.stroke_width(2)))?;
    if let Some(o) = &other {
        chart.draw_series(DashedLineSeries::new(pts(o), 8, 5, TOP.stroke_width(2)))?;
    }
    Ok(())
}

/// The figure of a run, with `title` and its measures in the header.
pub fn png(s: &Signals, title: &str, measures: &[f64]) -> Res<Vec<u8>> {
    font()?;
    let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(96);
        let big = (FAMILY, 24).into_text_style(&head);
        let small = (FAMILY, 16).into_text_style(&head);
        head.draw_text(title, &big, (14, 8))?;
        let parts: Vec<String> = MEASURES
            .iter()
            .zip(measures)
            .map(|(n, v)| format!("{n} = {v:.4}"))
            .collect();
        head.draw_text(&format!("over the second half: {}", parts.join(", ")), &small, (14, 44))?;
        // The key, in the header: inside a panel it would hide the curves.
        let key = 66;
        head.draw(&PathElement::new(
            vec![(14, key + 8), (44, key + 8)],
            BIT.stroke_width(3),
        ))?;
        head.draw_text("the bit (and every signal of the tool and the rock)", &small, (52, key))?;
        for a in [460, 476] {
            head.draw(&PathElement::new(
                vec![(a, key + 8), (a + 10, key + 8)],
                TOP.stroke_width(3),
            ))?;
        }
        head.draw_text("the top drive's speed", &small, (494, key))?;
        let z = zoom(s);
        let (left, right) = body.split_horizontally(WIDTH * 3 / 5);
        let note = format!(
            "one cycle near the end: {:.2} to {:.2} s",
            s.time[z.start],
            s.time[z.end - 1]
        );
        let (lhead, left) = left.split_vertically(24);
        let (rhead, right) = right.split_vertically(24);
        lhead.draw_text("the whole run", &small, (80, 2))?;
        rhead.draw_text(&note, &small, (80, 2))?;
        let rows_l = left.split_evenly((PANELS.len(), 1));
        let rows_r = right.split_evenly((PANELS.len(), 1));
        for (k, p) in PANELS.iter().enumerate() {
            panel(&rows_l[k], s, 0..s.time.len(), *p)?;
            panel(&rows_r[k], s, z.clone(), *p)?;
        }
        root.present()?;
    }
    encode_png(&rgb, WIDTH, HEIGHT)
}
