//! What an axis of a map says: its quantity in a unit an engineer reads (kN rather than 2.00e4
//! N, mm rather than 0.08 m, `[-]` for a pure number) and its ticks at round values, evenly or
//! (a log axis) at 1, 2 and 5 of each decade.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;

/// A linear coordinate whose ticks are the given values (plotters' own are evenly spaced in the
/// drawing coordinate, which for a log axis drawn in log10 falls on values like 1.58e7).
pub struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    pub fn new(range: Range<f64>, ticks: Vec<f64>) -> Self {
        Self {
            inner: range.into(),
            ticks,
        }
    }
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            vec![]
        } else {
            self.ticks.clone()
        }
    }
}

/// A quantity's unit scaled for its values: shown value = value / `factor`, in `unit`.
#[derive(Clone, Debug, PartialEq)]
pub struct Scale {
    pub factor: f64,
    pub unit: String,
}

/// The scale for values up to `largest` in magnitude of a quantity in `unit` (FMI notation).
/// `dimensionless` says a pure number (shown as `[-]`) from a count (no unit shown).
pub fn scale(unit: &str, largest: f64, dimensionless: bool) -> Scale {
    let prefixed = |base: &str| {
        let (factor, prefix) = if largest >= 1e9 {
            (1e9, "G")
        } else if largest >= 1e6 {
            (1e6, "M")
        } else if largest >= 1e3 {
            (1e3, "k")
        } else {
            (1.0, "")
        };
        Scale {
            factor,
            unit: format!("{prefix}{base}"),
        }
    };
    match unit {
        "N" | "J" | "N/m" | "N.s/m" => prefixed(unit),
        "N.m" => {
            let s = prefixed("N");
            Scale {
                unit: format!("{} m", s.unit),
                ..s
            }
        }
        "m" if largest > 0.0 && largest < 1.0 => Scale {
            factor: 1e-3,
            unit: "mm".into(),
        },
        "" if dimensionless => Scale {
            factor: 1.0,
            unit: "-".into(),
        },
        _ => Scale {
            factor: 1.0,
            unit: unit.replace('.', " "),
        },
    }
}

impl Scale {
    /// `name [unit]`, or the name alone for a count.
    pub fn label(&self, name: &str) -> String {
        if self.unit.is_empty() {
            name.to_string()
        } else {
            format!("{name} [{}]", self.unit)
        }
    }
}

/// A round step near `span / 8`: 1, 2 or 5 times a power of ten.
fn step(span: f64) -> f64 {
    let raw = (span / 8.0).max(f64::MIN_POSITIVE);
    let decade = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * decade)
}

/// Ticks at round values within `lo..=hi` (in the axis's own values).
pub fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
    // Also a NaN end: no span to tick.
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return vec![lo];
    }
    let s = step(hi - lo);
    let first = (lo / s - 1e-9).ceil() as i64;
    let last = (hi / s + 1e-9).floor() as i64;
    // k s, with 0 exactly zero (and no -0).
    (first..=last)
        .map(|k| if k == 0 { 0.0 } else { k as f64 * s })
        .collect()
}

/// Ticks of a log axis within `lo..=hi` (values > 0): the decades, then 2 and 5 of each when
/// there are fewer than three, then every integer multiple when still fewer.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    for multiples in [
        &[1.0][..],
        &[1.0, 2.0, 5.0],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ] {
        let ticks: Vec<f64> = (a..=b)
            .flat_map(|d| multiples.iter().map(move |m| m * 10f64.powi(d)))
            .filter(|v| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9))
            .collect();
        if ticks.len() >= 3 || multiples.len() == 9 {
            return ticks;
        }
    }
    unreachable!()
}

/// A tick's label: up to four significant digits, no trailing zeros, no exponent between 1e-3
/// and 1e5.
pub fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_take_the_prefix_of_their_values() {
        assert_eq!(
            scale("N", 1.6e5, false),
            Scale {
                factor: 1e3,
                unit: "kN".into()
            }
        );
        assert_eq!(
            scale("N/m", 2e7, false),
            Scale {
                factor: 1e6,
                unit: "MN/m".into()
            }
        );
        assert_eq!(
            scale("N.m", 9e3, false),
            Scale {
                factor: 1e3,
                unit: "kN m".into()
            }
        );
        assert_eq!(
            scale("m", 0.18, false),
            Scale {
                factor: 1e-3,
                unit: "mm".into()
            }
        );
        assert_eq!(scale("", 0.3, true).label("mu"), "mu [-]");
        assert_eq!(scale("", 12.0, false).label("activations"), "activations");
        assert_eq!(scale("s", 5.0, false).label("t_rest"), "t_rest [s]");
    }

    #[test]
    fn ticks_fall_on_round_values() {
        assert_eq!(
            linear_ticks(20.0, 160.0),
            vec![20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 140.0, 160.0]
        );
        assert_eq!(
            linear_ticks(0.05, 0.3),
            vec![0.05, 0.1, 0.15000000000000002, 0.2, 0.25, 0.30000000000000004]
        );
        assert_eq!(linear_ticks(-1.0, 1.0), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        // 0.5 to 20 MN/m: 1 and 10, then 2 and 5 of each decade.
        assert_eq!(log_ticks(0.5, 20.0), vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        assert_eq!(log_ticks(1e-3, 1.0), vec![1e-3, 1e-2, 0.1, 1.0]);
        assert_eq!(tick_label(0.15000000000000002), "0.15");
        assert_eq!(tick_label(160.0), "160");
        assert_eq!(tick_label(9.5), "9.5");
        assert_eq!(tick_label(2e7), "2.0e7");
    }
}
