//! The panels of the paper's Figures 7-9 as one PNG: (a) axial motion, axial forces and the axial
//! phase portrait; (b) rotational motion, the torques of Eqs (11)-(13) and the rotational phase
//! portrait. Time histories are shaded by state (C compression, E expansion, R rest, i.e.
//! non-activated, TE lasting transient equilibrium); phase portraits are coloured by state and
//! mark the events.
//!
//! Text uses DejaVu Sans embedded in the binary (assets/fonts, Bitstream Vera licence), so nothing
//! depends on system fonts or fontconfig.

pub mod energy;
mod header;
pub mod overlay;

use std::ops::Range;
use std::sync::OnceLock;

use crate::run::RunResult;
use asst_model::{EventKind, Loading, Outputs, ToolState};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

const FONT: &[u8] = include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/fonts/DejaVuSans.ttf"));
pub(crate) const FAMILY: &str = "sans-serif";

const WIDTH: u32 = 1800;
const HEIGHT: u32 = 1080;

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

pub(crate) type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// Registers the embedded font once per process.
pub(crate) fn font() -> Res<()> {
    static OK: OnceLock<bool> = OnceLock::new();
    if *OK.get_or_init(|| register_font(FAMILY, FontStyle::Normal, FONT).is_ok()) {
        Ok(())
    } else {
        Err("the embedded font does not parse".into())
    }
}

/// A range around the values with margins (fractions of the data range below and above), never
/// empty.
pub(crate) fn span_pad(values: impl Iterator<Item = f64>, below: f64, above: f64) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return -1.0..1.0;
    }
    // A constant: a tenth of its magnitude around it, or a unit range around 0.
    let range = if hi > lo {
        hi - lo
    } else if lo != 0.0 {
        0.1 * lo.abs()
    } else {
        1.0
    };
    (lo - below * range)..(hi + above * range)
}

fn span(values: impl Iterator<Item = f64>) -> Range<f64> {
    span_pad(values, 0.06, 0.06)
}

/// A tick label with as many decimals as the tick spacing (about a tenth of the axis range)
/// needs, and no "-0".
pub(crate) fn tick(v: f64, range: f64) -> String {
    let decimals = (-(range / 10.0).log10().floor()).clamp(0.0, 9.0) as usize;
    let v = if v.abs() < 0.5 * 10f64.powi(-(decimals as i32)) {
        0.0
    } else {
        v
    };
    format!("{v:.decimals$}")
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
    /// Points at event times (t, value before, value after), merged into the rows so that a jump
    /// (the plastic stop of a return) is drawn where it happens and as a jump.
    at_events: Vec<(f64, f64, f64)>,
}

/// The line through the rows and the event points, in time order, cut at the jumps.
fn merged(rows: &[Outputs], l: &Line<'_>) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = vec![];
    let mut pts = Vec::with_capacity(rows.len());
    let mut ev = l.at_events.iter().peekable();
    for o in rows {
        while let Some(&(t, before, after)) = ev.next_if(|e| e.0 <= o.t) {
            pts.push((t, before));
            pieces.push(std::mem::take(&mut pts));
            pts.push((t, after));
        }
        pts.push((o.t, (l.y)(o)));
    }
    pieces.push(pts);
    pieces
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
    // Headroom above the data for the legend and the state letters.
    let yr = span_pad(lines.iter().flat_map(|l| rows.iter().map(|o| (l.y)(o))), 0.05, 0.32);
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
        .x_label_formatter(&|v| tick(*v, t1 - t0))
        .y_label_formatter(&|v| tick(*v, yr.end - yr.start))
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let run_list = runs(rows);
    let band = |a: usize, b: usize| (rows[a].t, if b < rows.len() { rows[b].t } else { t1 });
    chart.draw_series(run_list.iter().map(|&(s, a, b)| {
        let (ta, tb) = band(a, b);
        Rectangle::new([(ta, yr.start), (tb, yr.end)], shade(s).filled())
    }))?;
    // The paper's section letters C, E, R, at the top of each band wide enough for one.
    let letter_y = yr.end - 0.04 * (yr.end - yr.start);
    let style = TextStyle::from((FAMILY, 14).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    let letters: Vec<_> = run_list
        .iter()
        .filter_map(|&(s, a, b)| {
            let (ta, tb) = band(a, b);
            let px = chart.backend_coord(&(tb, 0.0)).0 - chart.backend_coord(&(ta, 0.0)).0;
            (px >= 11).then(|| Text::new(letter(s), (0.5 * (ta + tb), letter_y), style.clone()))
        })
        .collect();
    chart.draw_series(letters)?;
    // One pixel in time units, for the jumps: plotters draws steep lines of width 2 only in part,
    // so a jump is a filled rectangle two pixels wide.
    let px = (t1 - t0) / f64::from(chart.plotting_area().dim_in_pixel().0.max(1));
    for l in lines {
        let style = l.color.stroke_width(2);
        let color = l.color;
        for (k, pts) in merged(rows, l).into_iter().enumerate() {
            let series = if l.dashed {
                chart.draw_series(DashedLineSeries::new(pts, 7, 5, style))?
            } else {
                chart.draw_series(LineSeries::new(pts, style))?
            };
            if k == 0 {
                let len = if l.dashed { 12 } else { 24 };
                series
                    .label(l.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], color.stroke_width(2)));
            }
        }
        chart.draw_series(
            l.at_events
                .iter()
                .map(|&(t, a, b)| Rectangle::new([(t - px, a), (t + px, b)], color.filled())),
        )?;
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
        .x_label_formatter(&|v| tick(*v, xr.end - xr.start))
        .y_label_formatter(&|v| tick(*v, vr.end - vr.start))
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
    for (st, pts) in pieces {
        let color = strong(st);
        if st == ToolState::NonActivated {
            // At rest the tool sits at the origin (Eq 15).
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 6, color.filled())))?;
        } else {
            chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?;
        }
    }
    let grey = BLACK.mix(0.6).stroke_width(1);
    for (a, b) in jumps {
        chart.draw_series(DashedLineSeries::new(vec![a, b], 4, 4, grey))?;
    }
    for e in &result.events {
        let p = (scale * e.dPhi, scale * e.dPhi_dot);
        match e.kind {
            EventKind::Turn | EventKind::Stick | EventKind::Slip => {
                chart.draw_series([Circle::new(p, 5, BLACK.stroke_width(2))])?
            }
            EventKind::Return | EventKind::Bounce | EventKind::StrokeEnd => {
                chart.draw_series([Cross::new(p, 6, BLACK.stroke_width(2))])?
            }
            EventKind::Flank => chart.draw_series([Circle::new(p, 3, BLACK.filled())])?,
            EventKind::Activation | EventKind::Reactivation => {
                chart.draw_series([TriangleMarker::new(p, 7, BLACK.filled())])?
            }
        };
    }
    Ok(())
}

/// The six panels of `result` as PNG bytes.
pub fn figure_png(result: &RunResult) -> Res<Vec<u8>> {
    let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    draw(&mut rgb, result)?;
    encode_png(&rgb, WIDTH, HEIGHT)
}

/// An RGB buffer of width x height as PNG bytes.
pub(crate) fn encode_png(rgb: &[u8], width: u32, height: u32) -> Res<Vec<u8>> {
    let mut png_bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut png_bytes, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Default);
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut w = enc.write_header()?;
    w.write_image_data(rgb)?;
    w.finish()?;
    Ok(png_bytes)
}

fn draw(rgb: &mut [u8], result: &RunResult) -> Res<()> {
    font()?;
    let s = &result.spec.scenario;
    let d = s.params.validate()?;
    let (r_i, alpha) = (d.r_i, d.alpha);
    let rows = &result.rows;

    let root = BitMapBackend::with_buffer(rgb, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE)?;
    let (head, body) = root.split_vertically(144);
    let p = &s.params;
    let l = &s.loading;
    let big = (FAMILY, 26).into_text_style(&head);
    let small = (FAMILY, 15).into_text_style(&head);
    let changed =
        asst_model::scenario(s.name).is_none_or(|named| named.params != s.params || named.loading != s.loading);
    let title = format!(
        "ASST, scenario {}: {}{}",
        s.name,
        s.description,
        if changed {
            ", with --set overrides (values below)"
        } else {
            ""
        }
    );
    head.draw_text(&title, &big, (14, 6))?;
    head.draw_text(
        &format!(
            "M_b = {} kg, I_b = {} kg m², K_b = {:e} N/m, D_b = {} N s/m, θ = {:.4} rad, P = {:e} N, r_s = {} m, μ = {}, \
             g = {} m/s²;   Φ_t = {:.6} t rad, U_t = {} t m, W_b = {:e} + {:e} sin({:.4} t) N, \
             T_b = {:e} + {:e} sin({:.4} t) N m",
            p.M_b, p.I_b, p.K_b, p.D_b, p.theta, p.P, p.r_s, p.mu, p.g, l.Omega_t, l.V_t, l.W_0, l.W_1, l.omega, l.T_0,
            l.T_1, l.omega
        ),
        &small,
        (14, 42),
    )?;
    head.draw_text(&header::beyond_the_paper(p), &small, (14, 64))?;
    // The keys: state shading of the time histories, colours and marks of the phase portraits.
    let y = 94;
    let mut x = 14;
    let text = |x: &mut i32, t: &str| -> Res<()> {
        head.draw_text(t, &small, (*x, y))?;
        *x += head.estimate_text_size(t, &small)?.0 as i32 + 16;
        Ok(())
    };
    text(&mut x, "time histories shaded by state:")?;
    for st in [
        ToolState::Compression,
        ToolState::Expansion,
        ToolState::NonActivated,
        ToolState::TransientEquilibrium,
    ] {
        head.draw(&Rectangle::new([(x, y - 2), (x + 22, y + 16)], shade(st).filled()))?;
        head.draw(&Rectangle::new([(x, y - 2), (x + 22, y + 16)], BLACK.mix(0.5)))?;
        x += 28;
        let name = if st == ToolState::TransientEquilibrium {
            "lasting transient eq."
        } else {
            st.name()
        };
        text(&mut x, &format!("{} {}", letter(st), name))?;
    }
    let y = y + 24;
    let mut x = 14;
    let text = |x: &mut i32, t: &str| -> Res<()> {
        head.draw_text(t, &small, (*x, y))?;
        *x += head.estimate_text_size(t, &small)?.0 as i32 + 16;
        Ok(())
    };
    text(&mut x, "phase portraits:")?;
    let yc = y + 8;
    for st in [ToolState::Compression, ToolState::Expansion] {
        head.draw(&PathElement::new(
            vec![(x, yc), (x + 24, yc)],
            strong(st).stroke_width(3),
        ))?;
        x += 30;
        text(&mut x, &format!("{} {}", letter(st), st.name()))?;
    }
    head.draw(&Circle::new((x + 6, yc), 6, strong(ToolState::NonActivated).filled()))?;
    x += 18;
    text(&mut x, "R at rest (origin)")?;
    head.draw(&TriangleMarker::new((x + 6, yc), 7, BLACK.filled()))?;
    x += 18;
    text(&mut x, "activation")?;
    head.draw(&Circle::new((x + 6, yc), 5, BLACK.stroke_width(2)))?;
    x += 18;
    text(&mut x, "turn (transient eq.)")?;
    head.draw(&Cross::new((x + 6, yc), 6, BLACK.stroke_width(2)))?;
    x += 18;
    text(&mut x, "return")?;
    head.draw(&PathElement::new(
        vec![(x, yc), (x + 24, yc)],
        BLACK.mix(0.6).stroke_width(1),
    ))?;
    x += 30;
    text(&mut x, "plastic stop (jump)")?;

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
                at_events: vec![],
            },
            Line {
                label: "U_b bottom",
                color: BOTTOM,
                dashed: false,
                y: Box::new(|o| o.U_b),
                at_events: vec![],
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
                at_events: vec![],
            },
            Line {
                label: "F_i = T_i/r_i",
                color: BOTTOM,
                dashed: false,
                y: Box::new(move |o| o.T_i / r_i * 1e-3),
                at_events: vec![],
            },
            Line {
                label: "F_a = P + M_b g",
                color: TOP,
                dashed: true,
                y: Box::new(move |o| o.T_a / r_i * 1e-3),
                at_events: vec![],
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
                at_events: vec![],
            },
            Line {
                label: "ω_b bottom",
                color: BOTTOM,
                dashed: false,
                y: Box::new(|o| o.omega_b),
                at_events: result
                    .events
                    .iter()
                    .filter(|e| e.kind == EventKind::Return)
                    .map(|e| {
                        let omega_t = s.loading.inputs_at(e.t).Phi_t.eval(0.0)[1];
                        (e.t, omega_t - e.dPhi_dot, omega_t)
                    })
                    .collect(),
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
                at_events: vec![],
            },
            Line {
                label: "T_i internal",
                color: BOTTOM,
                dashed: false,
                y: Box::new(|o| o.T_i * 1e-3),
                at_events: vec![],
            },
            Line {
                label: "T_a activation",
                color: TOP,
                dashed: true,
                y: Box::new(|o| o.T_a * 1e-3),
                at_events: vec![],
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
