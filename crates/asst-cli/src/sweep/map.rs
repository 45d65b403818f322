//! A metric of a sweep over one or two swept parameters as a PNG (issue 11): a heat map of cells
//! for a grid, coloured points for a random design, a line for one parameter. Where several runs
//! share a cell (draws per grid point, or parameters not on the map) the cell shows their mean.
//! A log axis is drawn in log10 with its labels in the parameter's own values.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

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
    pub title: String,
    /// The axes' and the colour bar's words (the names with their units).
    pub x_label: String,
    pub y_label: String,
    pub metric_label: String,
}

/// The (x, y, mean metric) of each cell, from the rows of sweep.csv whose status is ok.
fn cells(csv: &str, spec: &MapSpec) -> Result<Vec<(f64, f64, f64)>, String> {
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
        if fields.last() != Some(&"ok") {
            continue;
        }
        let num = |k: usize| fields.get(k).and_then(|s| s.parse::<f64>().ok());
        let (Some(x), Some(m)) = (num(cx), num(cm)) else {
            continue;
        };
        let y = cy.and_then(num).unwrap_or(0.0);
        let e = sums.entry((x.to_bits(), y.to_bits())).or_insert((x, y, 0.0, 0));
        e.2 += m;
        e.3 += 1;
    }
    if sums.is_empty() {
        return Err(format!(
            "sweep.csv has no finished run with a value of '{}'",
            spec.metric
        ));
    }
    Ok(sums.into_values().map(|(x, y, s, n)| (x, y, s / n as f64)).collect())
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

/// A label for a value drawn in log10 or as itself.
fn label(v: f64, log: bool) -> String {
    let v = if log { 10f64.powf(v) } else { v };
    let a = v.abs();
    if a != 0.0 && !(1e-2..1e4).contains(&a) {
        format!("{v:.2e}")
    } else {
        format!("{}", (v * 1e3).round() / 1e3)
    }
}

/// The PNG of the metric of `csv` (the text of a sweep.csv).
pub fn map_png(csv: &str, spec: &MapSpec) -> Res<Vec<u8>> {
    let cells = cells(csv, spec)?;
    font()?;
    let tx = |v: f64| if spec.log_x { v.log10() } else { v };
    let ty = |v: f64| if spec.log_y { v.log10() } else { v };
    let (vmin, vmax) = cells
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| (l.min(c.2), h.max(c.2)));
    let norm = |v: f64| if vmax > vmin { (v - vmin) / (vmax - vmin) } else { 0.5 };
    let xs = distinct(cells.iter().map(|c| tx(c.0)).collect());
    let ys = distinct(cells.iter().map(|c| ty(c.1)).collect());
    let grid = xs.len() * ys.len() == cells.len();
    let (ex, ey) = (edges(&xs), edges(&ys));
    let (w, h) = (1100u32, 750u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let (main, bar) = root.split_horizontally(w - 150);
        let x_range = ex[0]..ex[ex.len() - 1];
        let y_range = match spec.y {
            Some(_) => ey[0]..ey[ey.len() - 1],
            None => {
                let pad = 0.05 * (vmax - vmin).max(vmax.abs() * 1e-3).max(1e-300);
                vmin - pad..vmax + pad
            }
        };
        let mut chart = ChartBuilder::on(&main)
            .caption(&spec.title, (FAMILY, 22))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(x_range, y_range)?;
        let y_desc = if spec.y.is_some() {
            &spec.y_label
        } else {
            &spec.metric_label
        };
        let (log_x, log_y) = (spec.log_x, spec.log_y && spec.y.is_some());
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(format!("{}{}", spec.x_label, if log_x { " (log)" } else { "" }))
            .y_desc(format!("{y_desc}{}", if log_y { " (log)" } else { "" }))
            .x_label_formatter(&|v| label(*v, log_x))
            .y_label_formatter(&|v| label(*v, log_y))
            .label_style((FAMILY, 15))
            .draw()?;
        match spec.y {
            None => {
                chart.draw_series(LineSeries::new(
                    cells.iter().map(|c| (tx(c.0), c.2)),
                    BLUE.stroke_width(2),
                ))?;
            }
            Some(_) if grid => {
                for &(x, y, v) in &cells {
                    let (i, j) = (xs.partition_point(|&c| c < tx(x)), ys.partition_point(|&c| c < ty(y)));
                    chart.draw_series([Rectangle::new(
                        [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                        colour(norm(v)).filled(),
                    )])?;
                }
            }
            Some(_) => {
                chart.draw_series(
                    cells
                        .iter()
                        .map(|&(x, y, v)| Circle::new((tx(x), ty(y)), 4, colour(norm(v)).filled())),
                )?;
            }
        }
        let mark = |name: &str| spec.marks.iter().find(|(n, _)| n == name).map(|(_, v)| v.clone());
        let (mx, my) = (
            mark(&spec.x).unwrap_or_default(),
            spec.y.as_deref().and_then(mark).unwrap_or_default(),
        );
        let style = ShapeStyle::from(&RED).stroke_width(2);
        let (y0, y1) = (chart.y_range().start, chart.y_range().end);
        let (x0, x1) = (chart.x_range().start, chart.x_range().end);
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
            let mut scale = ChartBuilder::on(&bar)
                .margin_top(60)
                .margin_bottom(66)
                .margin_right(70)
                .y_label_area_size(0)
                .right_y_label_area_size(60)
                .caption(&spec.metric_label, (FAMILY, 15))
                .build_cartesian_2d(0.0..1.0, vmin..vmax.max(vmin + 1e-300))?;
            scale
                .configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .y_label_formatter(&|v| label(*v, false))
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

/// Writes the map of `metric` for the sweep in `dir`; x and y default to its first two swept
/// parameters.
pub fn write_map(
    dir: &Path,
    metric: &str,
    x: Option<String>,
    y: Option<String>,
    marks: Vec<(String, Vec<f64>)>,
    png: Option<PathBuf>,
) -> Result<PathBuf, String> {
    let read = |name: &str| {
        let path = dir.join(name);
        fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let (csv, manifest) = (read("sweep.csv")?, read("sweep.json")?);
    let swept: Vec<String> = csv
        .lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .skip(1)
        .take_while(|c| *c != super::metrics::COLUMNS[0] && *c != crate::couple::measures::MEASURES[0])
        .map(str::to_string)
        .collect();
    let x = x
        .or_else(|| swept.first().cloned())
        .ok_or("the sweep has no swept parameter")?;
    let y = y.or_else(|| swept.iter().find(|s| **s != x).cloned());
    let scenario = ["\"scenario\": \"", "\"ssp\": \""]
        .iter()
        .find_map(|key| manifest.split(key).nth(1).and_then(|s| s.split('"').next()))
        .unwrap_or("sweep");
    let spec = MapSpec {
        metric: metric.to_string(),
        log_x: is_log_axis(&manifest, &x),
        log_y: y.as_deref().is_some_and(|y| is_log_axis(&manifest, y)),
        title: format!(
            "{scenario}: {metric}{}",
            if y.is_some() { " (mean per cell)" } else { "" }
        ),
        x_label: super::label(&x),
        y_label: y.as_deref().map(super::label).unwrap_or_default(),
        metric_label: super::label(metric),
        x,
        y,
        marks,
    };
    let bytes = map_png(&csv, &spec).map_err(|e| e.to_string())?;
    let path = png.unwrap_or_else(|| dir.join(format!("map_{metric}.png")));
    super::write_atomically(&path, &bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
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
        assert_eq!(c, vec![(1e4, 0.1, 0.03), (2e4, 0.1, 0.06)]);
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
