//! The energy balance of a run with `energy = 1` as one PNG: where the net work done on the tool
//! went (stored in the spring and the motion, dissipated by the spline's friction, the damper and
//! the stops) and their sum drawn under it, the residual of the balance, and the large works of
//! the top and the bit that nearly cancel.

use super::{FAMILY, Res, encode_png, font, span_pad, tick};
use crate::run::RunResult;
use asst_model::Outputs;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

const WIDTH: u32 = 1500;
const HEIGHT: u32 = 1100;

/// The destinations of the net work, in the order they are stacked: (name, colour, value).
type Part = (&'static str, RGBColor, fn(&Outputs) -> f64);
const PARTS: [Part; 4] = [
    ("dE_stored: stored (spring, motion)", RGBColor(90, 140, 220), |o| {
        o.dE_stored
    }),
    ("D_friction: spline friction", RGBColor(240, 150, 50), |o| {
        o.energy.D_friction
    }),
    ("D_damper: damper D_b", RGBColor(120, 190, 110), |o| o.energy.D_damper),
    ("D_impact: stops", RGBColor(200, 80, 80), |o| o.energy.D_impact),
];

/// The net work done on the tool: the top's, the bit's and gravity's.
fn net(o: &Outputs) -> f64 {
    o.energy.W_top + o.energy.W_bit + o.energy.W_g
}

type Chart<'a> = ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn chart<'a>(
    area: &DrawingArea<BitMapBackend<'a>, Shift>,
    title: &str,
    y_desc: &str,
    t: (f64, f64),
    y: std::ops::Range<f64>,
) -> Res<Chart<'a>> {
    let mut c = ChartBuilder::on(area)
        .caption(title, (FAMILY, 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(90)
        .build_cartesian_2d(t.0..t.1, y.clone())?;
    c.configure_mesh()
        .x_desc("time t [s]")
        .y_desc(y_desc)
        .x_label_formatter(&|v| tick(*v, t.1 - t.0))
        .y_label_formatter(&|v| tick(*v, y.end - y.start))
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 15))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    Ok(c)
}

fn legend(c: &mut Chart<'_>) -> Res<()> {
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FAMILY, 14))
        .draw()?;
    Ok(())
}

/// The energy balance of `result` (a run with the tallies on) as PNG bytes.
pub fn energy_png(result: &RunResult) -> Res<Vec<u8>> {
    font()?;
    let rows = &result.rows;
    let t = (rows[0].t, rows[rows.len() - 1].t.max(rows[0].t + 1e-9));
    let last = &rows[rows.len() - 1];
    let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(96);
        let s = &result.spec.scenario;
        let big = (FAMILY, 24).into_text_style(&head);
        let small = (FAMILY, 15).into_text_style(&head);
        head.draw_text(
            &format!("ASST, scenario {}: the energy balance (energy = 1)", s.name),
            &big,
            (14, 6),
        )?;
        head.draw_text(&super::header::beyond_the_paper(&s.params), &small, (14, 40))?;
        head.draw_text(
            &format!("over the run [J]: {}", crate::run::energy_summary(last)),
            &small,
            (14, 64),
        )?;
        let (top, bottom) = body.split_vertically((HEIGHT - 96) * 11 / 20);
        let (residual, works) = bottom.split_horizontally(WIDTH / 2);

        // The net work, each of its destinations (friction may give back: the paper's law does
        // work in compression) and their sum, which the net work lies on.
        let sum = |o: &Outputs| PARTS.iter().map(|p| (p.2)(o)).sum::<f64>();
        let y = span_pad(
            rows.iter()
                .flat_map(|o| PARTS.iter().map(move |p| (p.2)(o)).chain([net(o), sum(o)])),
            0.05,
            0.3,
        );
        let mut c = chart(&top, "where the net work W_top + W_bit + W_g went", "energy [J]", t, y)?;
        let grey = RGBColor(150, 150, 150);
        c.draw_series(LineSeries::new(
            rows.iter().map(|o| (o.t, sum(o))),
            grey.stroke_width(7),
        ))?
        .label("their sum: stored + dissipated")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], grey.stroke_width(7)));
        for (name, colour, value) in PARTS {
            c.draw_series(LineSeries::new(
                rows.iter().map(|o| (o.t, value(o))),
                colour.stroke_width(2),
            ))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
        c.draw_series(DashedLineSeries::new(
            rows.iter().map(|o| (o.t, net(o))),
            8,
            5,
            BLACK.stroke_width(2),
        ))?
        .label("net work W_top + W_bit + W_g")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
        legend(&mut c)?;

        // The residual: the balance closes to rounding.
        let r = span_pad(rows.iter().map(Outputs::energy_residual), 0.1, 0.1);
        let mut c = ChartBuilder::on(&residual)
            .caption("residual: net work - (stored + dissipated)", (FAMILY, 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(90)
            .build_cartesian_2d(t.0..t.1, r)?;
        c.configure_mesh()
            .x_desc("time t [s]")
            .y_desc("residual [J]")
            .x_label_formatter(&|v| tick(*v, t.1 - t.0))
            .y_label_formatter(&|v| if *v == 0.0 { "0".into() } else { format!("{v:.1e}") })
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        c.draw_series(LineSeries::new(
            rows.iter().map(|o| (o.t, o.energy_residual())),
            BLACK.stroke_width(1),
        ))?;

        // The works of the top and the bit: large, of opposite signs.
        let kilo = |v: f64| v * 1e-3;
        let w = span_pad(
            rows.iter().flat_map(|o| [kilo(o.energy.W_top), kilo(-o.energy.W_bit)]),
            0.05,
            0.3,
        );
        let mut c = chart(&works, "the works of the top and of the bit", "work [kJ]", t, w)?;
        let red = RGBColor(220, 30, 30);
        let blue = RGBColor(20, 70, 200);
        c.draw_series(LineSeries::new(
            rows.iter().map(|o| (o.t, kilo(o.energy.W_top))),
            red.stroke_width(2),
        ))?
        .label("W_top: the top on the tool")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], red.stroke_width(2)));
        c.draw_series(DashedLineSeries::new(
            rows.iter().map(|o| (o.t, kilo(-o.energy.W_bit))),
            8,
            5,
            blue.stroke_width(2),
        ))?
        .label("-W_bit: the bit on the rock")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], blue.stroke_width(2)));
        legend(&mut c)?;
        root.present()?;
    }
    encode_png(&rgb, WIDTH, HEIGHT)
}
