//! A metric of a sweep over one or two swept parameters as a PNG: a heat map of cells
//! for a grid, coloured points for a random design, a line for one parameter. Where several runs
//! share a cell (draws per grid point, or parameters not on the map) the cell shows their mean.
//! A log axis is drawn in log10 with its labels in the parameter's own values.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use crate::axes::{self, Scale, Ticked};
use crate::plot::{FAMILY, Res, encode_png, font};
use plotters::prelude::*;

/// What to draw.
#[derive(Clone, Debug, Default)]
pub struct MapSpec {
    pub metric: String,
    pub x: String,
    /// `None`: a line of the metric over x.
    pub y: Option<String>,
    pub log_x: bool,
    pub log_y: bool,
    /// Values marked by lines on the axis of that name (and circles where two cross).
    pub marks: Vec<(String, Vec<f64>)>,
    /// What is shown and of which sweep, in words.
    pub title: String,
    /// The units of x, y and the metric (FMI notation), and whether each is a pure number.
    pub x_unit: (String, bool),
    pub y_unit: (String, bool),
    pub metric_unit: (String, bool),
}

/// One cell: (x, y, the mean metric of its finished runs, or `None` when none finished: every run
/// in it invalid or failed).
type Cell = (f64, f64, Option<f64>);

/// The cells of the rows of sweep.csv.
fn cells(csv: &str, spec: &MapSpec) -> Result<Vec<Cell>, String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("sweep.csv has no column '{name}' (columns: {})", header.join(", ")))
    };
    let (cx, cm) = (column(&spec.x)?, column(&spec.metric)?);
    let cy = spec.y.as_deref().map(column).transpose()?;
    let mut sums: BTreeMap<(u64, u64), (f64, f64, f64, u32)> = BTreeMap::new();
    for line in lines {
        let fields: Vec<&str> = line.splitn(header.len(), ',').collect();
        let num = |k: usize| fields.get(k).and_then(|s| s.parse::<f64>().ok());
        let Some(x) = num(cx) else {
            continue;
        };
        let y = cy.and_then(num).unwrap_or(0.0);
        let e = sums.entry((x.to_bits(), y.to_bits())).or_insert((x, y, 0.0, 0));
        if let (Some(&"ok"), Some(m)) = (fields.last(), num(cm)) {
            e.2 += m;
            e.3 += 1;
        }
    }
    if sums.values().all(|c| c.3 == 0) {
        return Err(format!(
            "sweep.csv has no finished run with a value of '{}'",
            spec.metric
        ));
    }
    Ok(sums
        .into_values()
        .map(|(x, y, s, n)| (x, y, (n > 0).then(|| s / n as f64)))
        .collect())
}

/// Viridis, by five of its anchors, at t in [0, 1].
fn colour(t: f64) -> RGBColor {
    const V: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let s = t.clamp(0.0, 1.0) * 4.0;
    let k = (s.floor() as usize).min(3);
    let f = s - k as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    RGBColor(
        mix(V[k].0, V[k + 1].0),
        mix(V[k].1, V[k + 1].1),
        mix(V[k].2, V[k + 1].2),
    )
}

/// The edges of the cells around sorted distinct centres (midpoints, half a step beyond the ends).
fn edges(centres: &[f64]) -> Vec<f64> {
    if centres.len() == 1 {
        return vec![centres[0] - 0.5, centres[0] + 0.5];
    }
    let mut e = vec![centres[0] - (centres[1] - centres[0]) / 2.0];
    e.extend(centres.windows(2).map(|w| (w[0] + w[1]) / 2.0));
    let n = centres.len();
    e.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
    e
}

fn distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// An axis in drawing coordinates (log10 of the values for a log axis): its range, its ticks
/// and the scale of its labels.
struct Drawn {
    range: std::ops::Range<f64>,
    ticks: Vec<f64>,
    scale: Scale,
    log: bool,
}

impl Drawn {
    fn new(range: std::ops::Range<f64>, log: bool, (unit, pure): &(String, bool)) -> Self {
        let values = |v: f64| if log { 10f64.powf(v) } else { v };
        let largest = values(range.start).abs().max(values(range.end).abs());
        let scale = axes::scale(unit, largest, *pure);
        let (lo, hi) = (values(range.start) / scale.factor, values(range.end) / scale.factor);
        let ticks = if log {
            axes::log_ticks(lo, hi)
                .into_iter()
                .map(|t| (t * scale.factor).log10())
                .collect()
        } else {
            axes::linear_ticks(lo, hi)
                .into_iter()
                .map(|t| t * scale.factor)
                .collect()
        };
        Self {
            range,
            ticks,
            scale,
            log,
        }
    }

    fn label(&self, v: f64) -> String {
        let v = if self.log { 10f64.powf(v) } else { v };
        axes::tick_label(v / self.scale.factor)
    }
}

/// The marks' legend text: `P = 50, 100, 125 kN; K_b = 0.95, 9.5 MN/m`.
fn marks_text(spec: &MapSpec, x: &Drawn, y: Option<&Drawn>) -> String {
    let mut parts = vec![];
    for (name, axis) in [(Some(&spec.x), Some(x)), (spec.y.as_ref(), y)] {
        let (Some(name), Some(axis)) = (name, axis) else {
            continue;
        };
        if let Some((_, values)) = spec.marks.iter().find(|(n, _)| n == name) {
            let v: Vec<String> = values.iter().map(|v| axes::tick_label(v / axis.scale.factor)).collect();
            let unit = if axis.scale.unit.is_empty() || axis.scale.unit == "-" {
                String::new()
            } else {
                format!(" {}", axis.scale.unit)
            };
            parts.push(format!("{name} = {}{unit}", v.join(", ")));
        }
    }
    parts.join("; ")
}

/// The PNG of the metric of `csv` (the text of a sweep.csv).
pub fn map_png(csv: &str, spec: &MapSpec) -> Res<Vec<u8>> {
    let cells = cells(csv, spec)?;
    font()?;
    let tx = |v: f64| if spec.log_x { v.log10() } else { v };
    let ty = |v: f64| if spec.log_y { v.log10() } else { v };
    let (vmin, vmax) = cells
        .iter()
        .filter_map(|c| c.2)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let norm = |v: f64| if vmax > vmin { (v - vmin) / (vmax - vmin) } else { 0.5 };
    let xs = distinct(cells.iter().map(|c| tx(c.0)).collect());
    let ys = distinct(cells.iter().map(|c| ty(c.1)).collect());
    let grid = xs.len() * ys.len() == cells.len();
    let (ex, ey) = (edges(&xs), edges(&ys));
    let (w, h) = (1100u32, 780u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(74);
        let (main, bar) = body.split_horizontally(w - 150);
        let x_axis = Drawn::new(ex[0]..ex[ex.len() - 1], spec.log_x, &spec.x_unit);
        let y_axis = match spec.y {
            Some(_) => Drawn::new(ey[0]..ey[ey.len() - 1], spec.log_y, &spec.y_unit),
            None => {
                let pad = 0.06 * (vmax - vmin).max(vmax.abs() * 1e-3).max(1e-300);
                Drawn::new(vmin - pad..vmax + pad, false, &spec.metric_unit)
            }
        };
        let metric_scale = axes::scale(&spec.metric_unit.0, vmin.abs().max(vmax.abs()), spec.metric_unit.1);
        // The header: the title, then the keys of the marks and of the empty cells.
        let shared = csv.lines().count().saturating_sub(1) > cells.len();
        let title = format!(
            "{}{}",
            spec.title,
            if shared { " (mean of the runs in each cell)" } else { "" }
        );
        head.draw_text(&title, &(FAMILY, 22).into_text_style(&head), (16, 10))?;
        let small = (FAMILY, 15).into_text_style(&head);
        let mut kx = 16;
        let marks = marks_text(spec, &x_axis, spec.y.as_ref().map(|_| &y_axis));
        if !marks.is_empty() {
            for a in [kx, kx + 18] {
                head.draw(&PathElement::new(vec![(a, 51), (a + 12, 51)], RED.stroke_width(2)))?;
            }
            let text = format!("marked: {marks}");
            head.draw_text(&text, &small, (kx + 38, 43))?;
            kx += 60 + head.estimate_text_size(&text, &small)?.0 as i32;
        }
        if spec.y.is_some() && cells.iter().any(|c| c.2.is_none()) {
            head.draw(&Rectangle::new([(kx, 43), (kx + 18, 59)], EMPTY.filled()))?;
            head.draw_text("no finished run (invalid or failed points)", &small, (kx + 26, 43))?;
        }
        let mut chart = ChartBuilder::on(&main)
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(
                Ticked::new(x_axis.range.clone(), x_axis.ticks.clone()),
                Ticked::new(y_axis.range.clone(), y_axis.ticks.clone()),
            )?;
        let (log_x, log_y) = (spec.log_x, spec.log_y && spec.y.is_some());
        let y_desc = match spec.y {
            Some(ref y) => y_axis.scale.label(y),
            None => metric_scale.label(&spec.metric),
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(format!(
                "{}{}",
                x_axis.scale.label(&spec.x),
                if log_x { " (log)" } else { "" }
            ))
            .y_desc(format!("{y_desc}{}", if log_y { " (log)" } else { "" }))
            .x_label_formatter(&|v| x_axis.label(*v))
            .y_label_formatter(&|v| y_axis.label(*v))
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 16))
            .draw()?;
        match spec.y {
            None => {
                let pts: Vec<(f64, f64)> = cells.iter().filter_map(|c| c.2.map(|m| (tx(c.0), m))).collect();
                chart.draw_series(LineSeries::new(pts.clone(), BLUE.stroke_width(2)))?;
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, BLUE.filled())))?;
            }
            Some(_) if grid => {
                for &(x, y, v) in &cells {
                    let (i, j) = (xs.partition_point(|&c| c < tx(x)), ys.partition_point(|&c| c < ty(y)));
                    let fill = v.map_or(EMPTY, |v| colour(norm(v)));
                    chart.draw_series([Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], fill.filled())])?;
                }
            }
            Some(_) => {
                chart.draw_series(
                    cells.iter().map(|&(x, y, v)| {
                        Circle::new((tx(x), ty(y)), 4, v.map_or(EMPTY, |v| colour(norm(v))).filled())
                    }),
                )?;
            }
        }
        let mark = |name: &str| spec.marks.iter().find(|(n, _)| n == name).map(|(_, v)| v.clone());
        let (mx, my) = (
            mark(&spec.x).unwrap_or_default(),
            spec.y.as_deref().and_then(mark).unwrap_or_default(),
        );
        let style = ShapeStyle::from(&RED).stroke_width(2);
        let (y0, y1) = (y_axis.range.start, y_axis.range.end);
        let (x0, x1) = (x_axis.range.start, x_axis.range.end);
        for &x in &mx {
            chart.draw_series(DashedLineSeries::new([(tx(x), y0), (tx(x), y1)], 8, 6, style))?;
        }
        for &y in &my {
            chart.draw_series(DashedLineSeries::new([(x0, ty(y)), (x1, ty(y))], 8, 6, style))?;
        }
        for &x in &mx {
            for &y in &my {
                chart.draw_series([Circle::new((tx(x), ty(y)), 7, style)])?;
            }
        }
        if spec.y.is_some() {
            let ticks: Vec<f64> = axes::linear_ticks(vmin / metric_scale.factor, vmax / metric_scale.factor)
                .into_iter()
                .map(|t| t * metric_scale.factor)
                .collect();
            let mut scale = ChartBuilder::on(&bar)
                .margin_top(46)
                .margin_bottom(66)
                .margin_right(60)
                .y_label_area_size(0)
                .right_y_label_area_size(60)
                .caption(metric_scale.label(&spec.metric), (FAMILY, 15))
                .build_cartesian_2d(0.0..1.0, Ticked::new(vmin..vmax.max(vmin + 1e-300), ticks))?;
            scale
                .configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .y_label_formatter(&|v| axes::tick_label(*v / metric_scale.factor))
                .label_style((FAMILY, 13))
                .draw()?;
            let steps = 100;
            scale.draw_series((0..steps).map(|k| {
                let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
                let (va, vb) = (vmin + (vmax - vmin) * a, vmin + (vmax - vmin) * b);
                Rectangle::new([(0.0, va), (1.0, vb)], colour((a + b) / 2.0).filled())
            }))?;
        }
        root.present()?;
    }
    encode_png(&rgb, w, h)
}

/// The colour of a cell without a finished run.
const EMPTY: RGBColor = RGBColor(215, 215, 215);

/// Whether the axis `name` of a sweep.json is a log axis.
pub fn is_log_axis(manifest: &str, name: &str) -> bool {
    let key = format!("\"name\": \"{name}\"");
    manifest
        .split('{')
        .find(|object| object.contains(&key))
        .is_some_and(|object| object.contains("\"spacing\": \"log\""))
}

/// Parses the `--mark NAME=V1,V2,...` options.
pub fn parse_marks(texts: &[String]) -> Result<Vec<(String, Vec<f64>)>, String> {
    texts
        .iter()
        .map(|t| {
            let (name, values) = t
                .split_once('=')
                .ok_or_else(|| format!("--mark '{t}' is not of the form NAME=V1,V2,..."))?;
            let values = values
                .split(',')
                .map(|v| crate::run::parse_number(name, v).map_err(|e| format!("--mark: {e}")))
                .collect::<Result<Vec<f64>, String>>()?;
            Ok((name.trim().to_string(), values))
        })
        .collect()
}

/// The unit of a swept name or a metric (FMI notation) and whether it is a pure number (`[-]`);
/// a count has neither, and so has a coupled sweep's `component.name` (its unit is the FMU's).
fn unit(name: &str) -> (String, bool) {
    if let Some(u) = crate::run::unit_of(name) {
        (u.to_string(), u.is_empty())
    } else if let Some(u) = super::metrics::unit(name) {
        (u.to_string(), false)
    } else if let Some(u) = crate::couple::measures::unit(name) {
        (u.to_string(), u.is_empty())
    } else {
        (String::new(), false)
    }
}

/// The unknown metric `m` refused, with the known ones or a guess.
pub fn unknown_metric(m: &str, known: &[&str]) -> String {
    match crate::suggest::closest(m, known.iter().copied()) {
        Some(k) => format!("unknown metric '{m}': did you mean '{k}'?"),
        None => format!("unknown metric '{m}' (known: {})", known.join(", ")),
    }
}

/// A map asked of a finished sweep, its arguments checked against the sweep's files.
pub struct MapJob {
    csv: String,
    spec: MapSpec,
    path: PathBuf,
}

impl MapJob {
    /// Reads the sweep in `dir` and checks the metric and the axes against its columns; x and y
    /// default to its first two swept parameters.
    pub fn new(
        dir: &Path,
        metric: &str,
        x: Option<String>,
        y: Option<String>,
        marks: Vec<(String, Vec<f64>)>,
        png: Option<PathBuf>,
    ) -> Result<Self, String> {
        let read = |name: &str| {
            let path = dir.join(name);
            fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
        };
        let (csv, manifest) = (read("sweep.csv")?, read("sweep.json")?);
        let columns: Vec<&str> = csv.lines().next().unwrap_or_default().split(',').collect();
        let swept: Vec<String> = columns
            .iter()
            .skip(1)
            .take_while(|c| **c != super::metrics::COLUMNS[0] && **c != crate::couple::measures::MEASURES[0])
            .map(|c| c.to_string())
            .collect();
        let measured: Vec<&str> = columns[1 + swept.len()..]
            .iter()
            .copied()
            .filter(|c| *c != "status")
            .collect();
        if !measured.contains(&metric) {
            return Err(format!("--metric: {}", unknown_metric(metric, &measured)));
        }
        for (option, name) in [("--x", &x), ("--y", &y)] {
            if let Some(name) = name.as_deref().filter(|n| !swept.iter().any(|s| s == n)) {
                let known: Vec<&str> = swept.iter().map(String::as_str).collect();
                return Err(format!(
                    "{option}: '{name}' is not a swept parameter of {}{} (swept: {})",
                    dir.display(),
                    crate::suggest::did_you_mean(name, known.iter().copied()),
                    known.join(", ")
                ));
            }
        }
        for (name, _) in &marks {
            if !swept.iter().any(|s| s == name) {
                return Err(format!(
                    "--mark: '{name}' is not a swept parameter (swept: {})",
                    swept.join(", ")
                ));
            }
        }
        let x = x
            .or_else(|| swept.first().cloned())
            .ok_or("the sweep has no swept parameter")?;
        let y = y.or_else(|| swept.iter().find(|s| **s != x).cloned());
        let scenario = ["\"scenario\": \"", "\"ssp\": \""]
            .iter()
            .find_map(|key| manifest.split(key).nth(1).and_then(|s| s.split('"').next()))
            .unwrap_or("sweep");
        let words = super::metrics::words(metric)
            .or_else(|| crate::couple::measures::words(metric))
            .unwrap_or(metric);
        let over = match &y {
            Some(y) => format!("{x} and {y}"),
            None => x.clone(),
        };
        let mut first = words.chars();
        let words = first
            .next()
            .map_or_else(String::new, |c| c.to_uppercase().chain(first).collect());
        let spec = MapSpec {
            metric: metric.to_string(),
            log_x: is_log_axis(&manifest, &x),
            log_y: y.as_deref().is_some_and(|y| is_log_axis(&manifest, y)),
            title: format!("{words} ({metric}) over {over}: {scenario}"),
            x_unit: unit(&x),
            y_unit: y.as_deref().map(unit).unwrap_or_default(),
            metric_unit: unit(metric),
            x,
            y,
            marks,
        };
        let path = png.unwrap_or_else(|| dir.join(format!("map_{metric}.png")));
        Ok(Self { csv, spec, path })
    }

    /// Draws the map and writes it; returns its path.
    pub fn write(self) -> Result<PathBuf, String> {
        let bytes = map_png(&self.csv, &self.spec).map_err(|e| e.to_string())?;
        super::write_atomically(&self.path, &bytes)
            .map_err(|e| format!("cannot write {}: {e}", self.path.display()))?;
        Ok(self.path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: &str = "index,P,mu,max_stroke,status\n\
        0,1e4,1e-1,2e-2,ok\n1,1e4,1e-1,4e-2,ok\n2,1e4,2e-1,,\"error: x, y\"\n3,2e4,1e-1,6e-2,ok\n";

    #[test]
    fn cells_average_runs_that_share_them_and_skip_failures() {
        let spec = MapSpec {
            metric: "max_stroke".into(),
            x: "P".into(),
            y: Some("mu".into()),
            ..MapSpec::default()
        };
        let c = cells(CSV, &spec).unwrap();
        // The failed run of (1e4, 0.2) leaves its cell without a value.
        assert_eq!(
            c,
            vec![(1e4, 0.1, Some(0.03)), (1e4, 0.2, None), (2e4, 0.1, Some(0.06))]
        );
        let bad = MapSpec {
            metric: "nothing".into(),
            ..spec.clone()
        };
        assert!(cells(CSV, &bad).unwrap_err().contains("no column 'nothing'"));
        assert!(map_png(CSV, &spec).unwrap().starts_with(b"\x89PNG"));
    }

    #[test]
    fn log_axes_are_read_from_the_manifest() {
        let m = "\"grid\": [{\"name\": \"P\", \"lo\": 1e4, \"hi\": 2e4, \"n\": 3, \"spacing\": \"linear\"}, \
                 {\"name\": \"K_b\", \"lo\": 1e5, \"hi\": 1e6, \"n\": 3, \"spacing\": \"log\"}]";
        assert!(is_log_axis(m, "K_b"));
        assert!(!is_log_axis(m, "P"));
        assert!(!is_log_axis(m, "mu"));
    }
}
