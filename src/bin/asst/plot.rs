//! The panels of the paper's Figures 7-9 as one PNG: (a) axial motion, axial forces and the axial
//! phase portrait; (b) rotational motion, the torques of Eqs (11)-(13) and the rotational phase
//! portrait. Time histories are shaded by state (C compression, E expansion, R rest, i.e.
//! non-activated, TE lasting transient equilibrium); phase portraits are coloured by state and
//! mark the events.
//!
//! Text uses DejaVu Sans embedded in the binary (assets/fonts, Bitstream Vera licence), so nothing
//! depends on system fonts or fontconfig.

use std::ops::Range;
use std::sync::Once;

use asst::model::{EventKind, Outputs, ToolState};
use asst::run::RunResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

const FONT: &[u8] = include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/fonts/DejaVuSans.ttf"));
const FAMILY: &str = "sans-serif";

const WIDTH: u32 = 1800;
const HEIGHT: u32 = 1060;

/// Top (red, dashed, as the paper's red dotted lines) and bottom (blue) motion.
const TOP: RGBColor = RGBColor(220, 30, 30);
const BOTTOM: RGBColor = RGBColor(20, 70, 200);

/// Pale shading of the time histories and the strong line colour of the phase portraits, by state.
fn shade(s: ToolState) -> RGBColor {
    match s {
        ToolState::NonActivated => RGBColor(236, 236, 236),
        ToolState::Compression => RGBColor(255, 222, 190),
        ToolState::TransientEquilibrium => RGBColor(255, 250, 150),
        ToolState::Expansion => RGBColor(200, 238, 205),
    }
}

fn strong(s: ToolState) -> RGBColor {
    match s {
        ToolState::NonActivated => RGBColor(90, 90, 90),
        ToolState::Compression => RGBColor(230, 110, 0),
        ToolState::TransientEquilibrium => RGBColor(190, 0, 190),
        ToolState::Expansion => RGBColor(0, 145, 60),
    }
}

fn letter(s: ToolState) -> &'static str {
    match s {
        ToolState::NonActivated => "R",
        ToolState::Compression => "C",
        ToolState::TransientEquilibrium => "TE",
        ToolState::Expansion => "E",
    }
}

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn font_once() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is a compile-time constant that parses: a failure here is a build defect.
        register_font(FAMILY, FontStyle::Normal, FONT).unwrap_or_else(|_| panic!("embedded font does not parse"));
    });
}

/// A range around the values with a margin, never empty.
fn span(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return -1.0..1.0;
    }
    let pad = if hi > lo {
        0.06 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-9)
    };
    (lo - pad)..(hi + pad)
}

/// Runs of equal state: (state, first row, one past the last row).
fn runs(rows: &[Outputs]) -> Vec<(ToolState, usize, usize)> {
    let mut out: Vec<(ToolState, usize, usize)> = Vec::new();
    for (i, o) in rows.iter().enumerate() {
        match out.last_mut() {
            Some((s, _, end)) if *s == o.state => *end = i + 1,
            _ => out.push((o.state, i, i + 1)),
        }
    }
    out
}

struct Line<'a> {
    label: &'a str,
    color: RGBColor,
    dashed: bool,
    y: Box<dyn Fn(&Outputs) -> f64 + 'a>,
}

/// A time history with state shading.
fn history(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    y_desc: &str,
    rows: &[Outputs],
    lines: &[Line<'_>],
) -> Res<()> {
    let t0 = rows.first().map_or(0.0, |o| o.t);
    let t1 = rows.last().map_or(1.0, |o| o.t).max(t0 + 1e-9);
    let yr = span(lines.iter().flat_map(|l| rows.iter().map(|o| (l.y)(o))));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, 22))
        .margin(8)
        .x_label_area_size(44)
        .y_label_area_size(84)
        .build_cartesian_2d(t0..t1, yr.clone())?;
    chart
        .configure_mesh()
        .x_desc("time t [s]")
        .y_desc(y_desc)
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let run_list = runs(rows);
    chart.draw_series(run_list.iter().map(|&(s, a, b)| {
        let ta = rows[a].t;
        let tb = if b < rows.len() { rows[b].t } else { t1 };
        Rectangle::new([(ta, yr.start), (tb, yr.end)], shade(s).filled())
    }))?;
    for l in lines {
        let pts: Vec<(f64, f64)> = rows.iter().map(|o| (o.t, (l.y)(o))).collect();
        let style = l.color.stroke_width(2);
        let color = l.color;
        if l.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts, 7, 5, style))?
                .label(l.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 12, y)], color.stroke_width(2)));
        } else {
            chart
                .draw_series(LineSeries::new(pts, style))?
                .label(l.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FAMILY, 15))
        .draw()?;
    Ok(())
}

/// The trajectory in the (dPhi, dPhi_dot) plane, times `scale`, cut at the events so that each
/// piece holds one state and ends exactly at the event (the output rows alone would join the last
/// expansion row straight to the rest point). Also the velocity jumps of the plastic stops.
type Pt = (f64, f64);
#[allow(clippy::type_complexity)]
fn pieces(result: &RunResult, scale: f64) -> (Vec<(ToolState, Vec<Pt>)>, Vec<(Pt, Pt)>) {
    let mut out = Vec::new();
    let mut jumps = Vec::new();
    // The tool starts at rest (Tool::new); an activation at t = 0 comes first among the events.
    let mut state = ToolState::NonActivated;
    let mut cur: Vec<Pt> = Vec::new();
    let mut events = result.events.iter().peekable();
    for o in &result.rows {
        while let Some(e) = events.next_if(|e| e.t <= o.t) {
            let before = (scale * e.dPhi, scale * e.dPhi_dot);
            cur.push(before);
            out.push((state, std::mem::take(&mut cur)));
            let after = if e.kind == EventKind::Return {
                let rest = (scale * e.dPhi, 0.0);
                jumps.push((before, rest));
                rest
            } else {
                before
            };
            state = e.to;
            cur.push(after);
        }
        cur.push((scale * o.dPhi, scale * o.dPhi_dot));
    }
    out.push((state, cur));
    (out, jumps)
}

/// A phase portrait (x against x_dot), coloured by state, with the events marked.
#[allow(clippy::too_many_arguments)]
fn portrait(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    result: &RunResult,
    scale: f64,
    x: impl Fn(&Outputs) -> f64,
    v: impl Fn(&Outputs) -> f64,
) -> Res<()> {
    let rows = &result.rows;
    let xr = span(rows.iter().map(&x));
    let vr = span(rows.iter().map(&v));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, 22))
        .margin(8)
        .x_label_area_size(44)
        .y_label_area_size(84)
        .build_cartesian_2d(xr.clone(), vr.clone())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    // Zero velocity: transient equilibrium lies on this axis (point t of Figure 7).
    chart.draw_series(LineSeries::new(
        vec![(xr.start, 0.0), (xr.end, 0.0)],
        BLACK.mix(0.4).stroke_width(1),
    ))?;
    let (pieces, jumps) = pieces(result, scale);
    let mut labelled = [false; 4];
    for (st, pts) in pieces {
        let color = strong(st);
        let k = st.code() as usize;
        let series = if st == ToolState::NonActivated {
            // At rest the tool sits at the origin (Eq 15).
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 6, color.filled())))?
        } else {
            chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?
        };
        if !labelled[k] {
            labelled[k] = true;
            let label = if st == ToolState::NonActivated {
                "R non-activated (origin)".to_string()
            } else {
                format!("{} {}", letter(st), st.name())
            };
            series.label(label).legend(move |(x, y)| {
                if st == ToolState::NonActivated {
                    Circle::new((x + 12, y), 5, color.filled()).into_dyn()
                } else {
                    PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3)).into_dyn()
                }
            });
        }
    }
    if !jumps.is_empty() {
        let grey = BLACK.mix(0.6).stroke_width(1);
        for (i, (a, b)) in jumps.into_iter().enumerate() {
            let s = chart.draw_series(DashedLineSeries::new(vec![a, b], 4, 4, grey))?;
            if i == 0 {
                s.label("plastic stop (velocity jump)")
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey));
            }
        }
    }
    let kinds = [
        (EventKind::Activation, "a activation"),
        (EventKind::Turn, "t turn (transient eq.)"),
        (EventKind::Return, "r return"),
        (EventKind::Reactivation, "re-activation"),
    ];
    for (kind, label) in kinds {
        let pts: Vec<(f64, f64)> = result
            .events
            .iter()
            .filter(|e| e.kind == kind)
            .map(|e| (scale * e.dPhi, scale * e.dPhi_dot))
            .collect();
        if pts.is_empty() {
            continue;
        }
        let series = match kind {
            EventKind::Turn => chart.draw_series(pts.iter().map(|&p| Circle::new(p, 5, BLACK.stroke_width(2))))?,
            EventKind::Activation | EventKind::Reactivation => {
                chart.draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 7, BLACK.filled())))?
            }
            EventKind::Return => chart.draw_series(pts.iter().map(|&p| Cross::new(p, 6, BLACK.stroke_width(2))))?,
        };
        series.label(label).legend(move |(x, y)| match kind {
            EventKind::Turn => Circle::new((x + 10, y), 5, BLACK.stroke_width(2)).into_dyn(),
            EventKind::Return => Cross::new((x + 10, y), 6, BLACK.stroke_width(2)).into_dyn(),
            _ => TriangleMarker::new((x + 10, y), 7, BLACK.filled()).into_dyn(),
        });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FAMILY, 15))
        .draw()?;
    Ok(())
}

/// The six panels of `result` as PNG bytes.
pub fn figure_png(result: &RunResult) -> Res<Vec<u8>> {
    let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    draw(&mut rgb, result)?;
    let mut png_bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut png_bytes, WIDTH, HEIGHT);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Best);
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut w = enc.write_header()?;
    w.write_image_data(&rgb)?;
    w.finish()?;
    Ok(png_bytes)
}

fn draw(rgb: &mut [u8], result: &RunResult) -> Res<()> {
    font_once();
    let s = &result.spec.scenario;
    let d = s.params.validate()?;
    let (r_i, alpha) = (d.r_i, d.alpha);
    let rows = &result.rows;

    let root = BitMapBackend::with_buffer(rgb, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE)?;
    let (head, body) = root.split_vertically(74);
    let p = &s.params;
    let l = &s.loading;
    head.draw_text(
        &format!("ASST, scenario {}: {}", s.name, s.description),
        &(FAMILY, 26).into_text_style(&head),
        (14, 8),
    )?;
    head.draw_text(
        &format!(
            "M_b = {} kg, I_b = {} kg m², K_b = {:e} N/m, D_b = {} N s/m, θ = {:.4} rad, P = {:e} N, r_s = {} m, μ = {};  \
             Φ_t = {:.6} t, W_b = {:e} + {:e} sin({:.4} t) N, T_b = {:e} + {:e} sin({:.4} t) N m",
            p.M_b, p.I_b, p.K_b, p.D_b, p.theta, p.P, p.r_s, p.mu, l.Omega_t, l.W_0, l.W_1, l.omega, l.T_0, l.T_1, l.omega
        ),
        &(FAMILY, 15).into_text_style(&head),
        (14, 42),
    )?;
    // The state key of the shading, at the right of the second line.
    let mut x = WIDTH as i32 - 640;
    head.draw_text("shading:", &(FAMILY, 15).into_text_style(&head), (x, 8))?;
    x += 70;
    for st in [
        ToolState::Compression,
        ToolState::TransientEquilibrium,
        ToolState::Expansion,
        ToolState::NonActivated,
    ] {
        head.draw(&Rectangle::new([(x, 6), (x + 22, 24)], shade(st).filled()))?;
        head.draw(&Rectangle::new([(x, 6), (x + 22, 24)], BLACK.mix(0.5)))?;
        let text = match st {
            ToolState::NonActivated => "R non-activated",
            ToolState::Compression => "C compression",
            ToolState::TransientEquilibrium => "TE",
            ToolState::Expansion => "E expansion",
        };
        head.draw_text(text, &(FAMILY, 15).into_text_style(&head), (x + 28, 8))?;
        x += 28 + 9 * text.len() as i32 + 18;
    }

    let panels = body.split_evenly((2, 3));
    history(
        &panels[0],
        "(a) axial motion: top U_t, bottom U_b",
        "U [m] (positive down)",
        rows,
        &[
            Line {
                label: "U_t top",
                color: TOP,
                dashed: true,
                y: Box::new(|o| o.U_t),
            },
            Line {
                label: "U_b bottom",
                color: BOTTOM,
                dashed: false,
                y: Box::new(|o| o.U_b),
            },
        ],
    )?;
    history(
        &panels[1],
        "(a) axial forces: T_e/r_i, T_i/r_i, T_a/r_i (Eq 10)",
        "force [kN]",
        rows,
        &[
            Line {
                label: "F_e = T_e/r_i",
                color: BLACK,
                dashed: false,
                y: Box::new(move |o| o.T_e / r_i * 1e-3),
            },
            Line {
                label: "F_i = T_i/r_i",
                color: BOTTOM,
                dashed: false,
                y: Box::new(move |o| o.T_i / r_i * 1e-3),
            },
            Line {
                label: "F_a = P + M_b g",
                color: TOP,
                dashed: true,
                y: Box::new(move |o| o.T_a / r_i * 1e-3),
            },
        ],
    )?;
    portrait(
        &panels[2],
        "(a) axial phase portrait",
        "ΔU = U_t − U_b [m]",
        "dΔU/dt [m/s]",
        result,
        alpha,
        |o| o.dU,
        |o| o.dU_dot,
    )?;
    history(
        &panels[3],
        "(b) rotational motion: top ω_t, bottom ω_b",
        "angular velocity [rad/s]",
        rows,
        &[
            Line {
                label: "ω_t top",
                color: TOP,
                dashed: true,
                y: Box::new(|o| o.omega_b + o.dPhi_dot),
            },
            Line {
                label: "ω_b bottom",
                color: BOTTOM,
                dashed: false,
                y: Box::new(|o| o.omega_b),
            },
        ],
    )?;
    history(
        &panels[4],
        "(b) torques T_e, T_i, T_a (Eqs 11-13)",
        "torque [kN m]",
        rows,
        &[
            Line {
                label: "T_e external",
                color: BLACK,
                dashed: false,
                y: Box::new(|o| o.T_e * 1e-3),
            },
            Line {
                label: "T_i internal",
                color: BOTTOM,
                dashed: false,
                y: Box::new(|o| o.T_i * 1e-3),
            },
            Line {
                label: "T_a activation",
                color: TOP,
                dashed: true,
                y: Box::new(|o| o.T_a * 1e-3),
            },
        ],
    )?;
    portrait(
        &panels[5],
        "(b) rotational phase portrait",
        "ΔΦ = Φ_t − Φ_b [rad]",
        "dΔΦ/dt [rad/s]",
        result,
        1.0,
        |o| o.dPhi,
        |o| o.dPhi_dot,
    )?;
    root.present()?;
    Ok(())
}
