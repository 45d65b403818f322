//! The design of a sweep: axes over the parameters and loading terms that `asst run
//! --set` accepts, as a grid (`--grid NAME=LO:HI:N[:log]`), a seeded random draw
//! (`--random NAME=LO:HI[:log] --samples N --seed S`) or both (every grid point gets N draws).
//!
//! Point `i` is computed from `i` alone: the grid index is decomposed (the first `--grid` varies
//! slowest, the last fastest, the draws fastest of all) and a random value is a counter-based hash
//! of (seed, i, axis). So any split of the indices (threads, chunks, Dask workers) gives the same
//! points, bit for bit.

use std::fmt;

use crate::run::{LOADING_NAMES, parse_number};
use asst_model::Params;

/// How values are spread between LO and HI.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    Linear,
    /// Evenly in log(value); LO > 0.
    Log,
}

/// One swept parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub name: String,
    pub lo: f64,
    pub hi: f64,
    /// Number of grid values; `None` for a random axis.
    pub n: Option<u64>,
    pub spacing: Spacing,
}

impl Axis {
    /// The k-th of the n grid values: LO and HI exactly at the ends.
    fn grid_value(&self, k: u64, n: u64) -> f64 {
        if n == 1 || k == 0 {
            return self.lo;
        }
        if k == n - 1 {
            return self.hi;
        }
        self.at(k as f64 / (n - 1) as f64)
    }

    /// The value at fraction s of the range, in its spacing.
    fn at(&self, s: f64) -> f64 {
        match self.spacing {
            Spacing::Linear => self.lo + (self.hi - self.lo) * s,
            Spacing::Log => (self.lo.ln() + (self.hi.ln() - self.lo.ln()) * s).exp(),
        }
    }

    /// The axis as the manifest writes it.
    fn json(&self) -> String {
        let spacing = match self.spacing {
            Spacing::Linear => "linear",
            Spacing::Log => "log",
        };
        let n = self.n.map(|n| format!(", \"n\": {n}")).unwrap_or_default();
        format!(
            "{{\"name\": \"{}\", \"lo\": {:e}, \"hi\": {:e}{n}, \"spacing\": \"{spacing}\"}}",
            self.name, self.lo, self.hi
        )
    }
}

/// Why a design was refused; every message names the option and the parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum DesignError {
    Syntax {
        option: &'static str,
        text: String,
    },
    UnknownParameter {
        option: &'static str,
        name: String,
    },
    BadName {
        option: &'static str,
        name: String,
    },
    NotANumber {
        option: &'static str,
        name: String,
        what: &'static str,
        text: String,
    },
    BadCount {
        option: &'static str,
        name: String,
        text: String,
    },
    EmptyRange {
        option: &'static str,
        name: String,
        lo: f64,
        hi: f64,
    },
    LogNotPositive {
        option: &'static str,
        name: String,
        lo: f64,
    },
    Twice(String),
    SamplesWithoutRandom,
    RandomWithoutSamples,
    NoAxis,
    TooManyPoints,
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let form = |o: &str| {
            if o == "--grid" {
                "NAME=LO:HI:N[:log]"
            } else {
                "NAME=LO:HI[:log]"
            }
        };
        match self {
            Self::Syntax { option, text } => write!(f, "{option} '{text}' is not of the form {}", form(option)),
            Self::UnknownParameter { option, name } => match crate::suggest::closest(name, crate::run::set_names()) {
                Some(k) => write!(f, "{option}: unknown parameter '{name}': did you mean '{k}'?"),
                None => write!(
                    f,
                    "{option}: unknown parameter '{name}' (known: {}, {})",
                    Params::NAMES.join(", "),
                    LOADING_NAMES.join(", ")
                ),
            },
            Self::BadName { option, name } => {
                write!(f, "{option}: '{name}' is not a name (letters, digits, _ and .)")
            }
            Self::NotANumber {
                option,
                name,
                what,
                text,
            } => match crate::suggest::unit_hint(name, text, crate::run::unit_of(name).unwrap_or("")) {
                Some(hint) => write!(f, "{option} {name}: {what} '{text}' is not a number: {hint}"),
                None => write!(f, "{option} {name}: {what} '{text}' is not a finite number"),
            },
            Self::BadCount { option, name, text } => write!(
                f,
                "{option} {name}: count N = '{text}' is invalid: allowed an integer >= 2 (or 1 with LO = HI)"
            ),
            Self::EmptyRange { option, name, lo, hi } => {
                write!(f, "{option} {name}: LO = {lo} > HI = {hi}: allowed LO <= HI")
            }
            Self::LogNotPositive { option, name, lo } => {
                write!(f, "{option} {name}: a log axis needs LO > 0, got LO = {lo}")
            }
            Self::Twice(name) => write!(f, "parameter {name} is given twice (in --grid, --random or --set)"),
            Self::SamplesWithoutRandom => write!(f, "--samples needs at least one --random axis"),
            Self::RandomWithoutSamples => write!(f, "--random needs --samples N (N >= 1)"),
            Self::NoAxis => write!(f, "a sweep needs at least one --grid or --random axis"),
            Self::TooManyPoints => write!(f, "the design has more than {MAX_POINTS:e} points"),
        }
    }
}

impl std::error::Error for DesignError {}

/// The most points a design may have: beyond it the index arithmetic and the done-set of a
/// resumed run would not fit.
pub const MAX_POINTS: u64 = 1 << 40;

/// Parses one `--grid` (`with_count`) or `--random` axis over a parameter or loading term of the
/// tool (`asst run --set`).
pub fn parse_axis(option: &'static str, text: &str) -> Result<Axis, DesignError> {
    parse_axis_of(option, text, true)
}

/// As [`parse_axis`]; without `tool_names`, NAME may be any name of letters, digits, `_` and `.`
/// (`asst design`, whose points another program runs: the coupled system's `tool.P`).
pub fn parse_axis_of(option: &'static str, text: &str, tool_names: bool) -> Result<Axis, DesignError> {
    let with_count = option == "--grid";
    let syntax = || DesignError::Syntax {
        option,
        text: text.to_string(),
    };
    let (name, range) = text.split_once('=').ok_or_else(syntax)?;
    let name = name.trim().to_string();
    let known = if tool_names {
        Params::NAMES.contains(&name.as_str()) || LOADING_NAMES.contains(&name.as_str())
    } else {
        !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
    };
    if !known {
        return Err(if tool_names {
            DesignError::UnknownParameter { option, name }
        } else {
            DesignError::BadName { option, name }
        });
    }
    let mut parts: Vec<&str> = range.split(':').map(str::trim).collect();
    let spacing = if parts.last() == Some(&"log") {
        parts.pop();
        Spacing::Log
    } else {
        Spacing::Linear
    };
    if parts.len() != if with_count { 3 } else { 2 } {
        return Err(syntax());
    }
    let number = |what: &'static str, text: &str| {
        parse_number(&name, text).map_err(|_| DesignError::NotANumber {
            option,
            name: name.clone(),
            what,
            text: text.to_string(),
        })
    };
    let (lo, hi) = (number("LO", parts[0])?, number("HI", parts[1])?);
    if lo > hi {
        return Err(DesignError::EmptyRange { option, name, lo, hi });
    }
    if spacing == Spacing::Log && lo <= 0.0 {
        return Err(DesignError::LogNotPositive { option, name, lo });
    }
    let n = if with_count {
        let bad = || DesignError::BadCount {
            option,
            name: name.clone(),
            text: parts[2].to_string(),
        };
        let n: u64 = parts[2].parse().map_err(|_| bad())?;
        if n == 0 || (n == 1 && lo != hi) {
            return Err(bad());
        }
        Some(n)
    } else {
        None
    };
    Ok(Axis {
        name,
        lo,
        hi,
        n,
        spacing,
    })
}

/// A whole design: the grid axes, the random axes and their number of draws per grid point.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    pub grid: Vec<Axis>,
    pub random: Vec<Axis>,
    /// Draws per grid point (1 without random axes).
    pub samples: u64,
    pub seed: u64,
    len: u64,
}

impl Design {
    /// Checks the axes together: each name once (also against the fixed `--set` names), draws
    /// with random axes only, and a size that fits.
    pub fn new(
        grid: Vec<Axis>,
        random: Vec<Axis>,
        samples: Option<u64>,
        seed: u64,
        fixed: &[&str],
    ) -> Result<Self, DesignError> {
        let mut seen: Vec<&str> = fixed.to_vec();
        for a in grid.iter().chain(&random) {
            if seen.contains(&a.name.as_str()) {
                return Err(DesignError::Twice(a.name.clone()));
            }
            seen.push(&a.name);
        }
        let samples = match (random.is_empty(), samples) {
            (true, None) => 1,
            (true, Some(_)) => return Err(DesignError::SamplesWithoutRandom),
            (false, None | Some(0)) => return Err(DesignError::RandomWithoutSamples),
            (false, Some(n)) => n,
        };
        if grid.is_empty() && random.is_empty() {
            return Err(DesignError::NoAxis);
        }
        let len = grid
            .iter()
            .filter_map(|a| a.n)
            .try_fold(samples, u64::checked_mul)
            .filter(|&n| n <= MAX_POINTS)
            .ok_or(DesignError::TooManyPoints)?;
        Ok(Self {
            grid,
            random,
            samples,
            seed,
            len,
        })
    }

    /// Number of points.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// The swept names: the grid axes, then the random ones.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.grid.iter().chain(&self.random).map(|a| a.name.as_str())
    }

    /// The values of point `i` (< len), in the order of [`Design::names`].
    pub fn point(&self, i: u64) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.grid.len() + self.random.len());
        let mut g = i / self.samples;
        for a in self.grid.iter().rev() {
            let n = a.n.unwrap_or(1);
            values.push(a.grid_value(g % n, n));
            g /= n;
        }
        values.reverse();
        for (k, a) in self.random.iter().enumerate() {
            values.push(a.at(uniform(self.seed, i, k as u64)));
        }
        values
    }

    /// The axes as the manifest writes them.
    pub fn json(&self) -> String {
        let list = |axes: &[Axis]| axes.iter().map(Axis::json).collect::<Vec<_>>().join(", ");
        format!(
            "\"grid\": [{}],\n  \"random\": [{}],\n  \"samples\": {},\n  \"seed\": {}",
            list(&self.grid),
            list(&self.random),
            self.samples,
            self.seed
        )
    }
}

/// SplitMix64's finaliser: a bijection of u64 whose outputs pass BigCrush as a counter hash.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform number in [0, 1) for (seed, point, axis), with 53 random bits.
pub fn uniform(seed: u64, i: u64, axis: u64) -> f64 {
    let x = mix(mix(mix(seed) ^ i) ^ axis);
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(grid: &[&str], random: &[&str], samples: Option<u64>) -> Result<Design, DesignError> {
        let g = grid.iter().map(|t| parse_axis("--grid", t)).collect::<Result<_, _>>()?;
        let r = random
            .iter()
            .map(|t| parse_axis("--random", t))
            .collect::<Result<_, _>>()?;
        Design::new(g, r, samples, 7, &["W_1"])
    }

    #[test]
    fn grid_points_run_the_last_axis_fastest_with_exact_ends() {
        let d = design(&["P=2e4:1.5e5:3", "K_b=9.5e5:9.5e7:3:log"], &[], None).unwrap();
        assert_eq!(d.len(), 9);
        assert_eq!(d.point(0), [2e4, 9.5e5]);
        assert_eq!(d.point(2), [2e4, 9.5e7]);
        assert_eq!(d.point(8), [1.5e5, 9.5e7]);
        let [p, k] = d.point(4)[..] else { unreachable!() };
        assert_eq!(p, 8.5e4);
        // The geometric mean, to rounding of exp(ln).
        assert!((k / 9.5e6 - 1.0).abs() < 1e-14, "{k}");
    }

    #[test]
    fn draws_are_a_function_of_the_index_and_fill_the_range() {
        let d = design(&["P=1e4:2e4:2"], &["mu=0.1:0.3", "K_b=1e5:1e7:log"], Some(1000)).unwrap();
        assert_eq!(d.len(), 2000);
        let points: Vec<Vec<f64>> = (0..2000).map(|i| d.point(i)).collect();
        assert_eq!(points[999][0], 1e4);
        assert_eq!(points[1000][0], 2e4);
        assert_eq!(d.point(1234), points[1234]);
        // A uniform mean is 0.2 with a standard error of 0.2 / sqrt(12 * 2000) = 0.0013; the log
        // axis has half its draws below the geometric mean 1e6.
        let mean = points.iter().map(|p| p[1]).sum::<f64>() / 2000.0;
        assert!((mean - 0.2).abs() < 0.006, "{mean}");
        assert!(
            points
                .iter()
                .all(|p| (0.1..0.3).contains(&p[1]) && (1e5..1e7).contains(&p[2]))
        );
        let below = points.iter().filter(|p| p[2] < 1e6).count();
        assert!((900..1100).contains(&below), "{below}");
        // Another seed, other draws.
        let other = Design { seed: 8, ..d.clone() };
        assert_ne!(other.point(5), d.point(5));
    }

    #[test]
    fn every_bad_axis_is_refused_by_name() {
        let err = |grid: &[&str], random: &[&str], samples| design(grid, random, samples).unwrap_err().to_string();
        assert!(err(&["P=1:2"], &[], None).contains("--grid 'P=1:2'"));
        assert!(err(&["Q=1:2:3"], &[], None).contains("unknown parameter 'Q'"));
        assert!(err(&["P=a:2:3"], &[], None).contains("P: LO 'a'"));
        assert!(err(&["P=1:inf:3"], &[], None).contains("P: HI 'inf'"));
        assert!(err(&["P=1:2:0"], &[], None).contains("count N = '0'"));
        assert!(err(&["P=1:2:1"], &[], None).contains("count N = '1'"));
        assert!(err(&["P=1:2:2.5"], &[], None).contains("count N = '2.5'"));
        assert!(err(&["P=3:2:4"], &[], None).contains("P: LO = 3 > HI = 2"));
        assert!(err(&["P=0:2:4:log"], &[], None).contains("P: a log axis needs LO > 0"));
        assert!(err(&["P=1:2:2", "P=1:2:2"], &[], None).contains("P is given twice"));
        assert!(err(&["W_1=1:2:2"], &[], None).contains("W_1 is given twice"));
        assert!(err(&["P=1:2:2"], &[], Some(3)).contains("--samples needs"));
        assert!(err(&[], &["mu=0:1"], None).contains("--random needs --samples"));
        assert!(err(&[], &[], None).contains("at least one"));
        assert!(err(&["P=1:2:2000000", "mu=0:1:1000000"], &[], None).contains("more than"));
        assert_eq!(design(&["P=5:5:1"], &[], None).unwrap().point(0), [5.0]);
    }
}
