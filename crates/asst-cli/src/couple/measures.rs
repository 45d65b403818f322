//! The stick-slip measures of a coupled drilling run, by the names and definitions of
//! python/drilling_system.py's `metrics`: over the second half of the run (the first settles),
//!
//! * `stick_fraction`: the share of communication points where the bit turns slower than 5 % of
//!   the top drive (a regularized bit law lets a stuck bit creep at up to about omega_eps);
//! * `peak_bit_over_top`: the largest bit speed over the mean top-drive speed;
//! * `TOB_swing`, `T_drive_swing`: the range between the 1st and 99th percentiles of the torque
//!   on bit and of the top-drive torque (a stop's impact is a one-sample spike whose height
//!   depends on where a communication point falls);
//! * `time_activated`: the share of points where the tool is not at rest (state != 0);
//! * `max_stroke`: the largest contraction dU of the tool.
//!
//! The percentiles interpolate linearly between order statistics as numpy's default does, so
//! that the Python master's measures of the same samples are these to rounding.

/// The measures' names (the columns of metrics.csv and of a coupled sweep), in order.
pub const MEASURES: [&str; 6] = [
    "stick_fraction",
    "peak_bit_over_top",
    "TOB_swing",
    "T_drive_swing",
    "time_activated",
    "max_stroke",
];

/// The unit of a measure (FMI notation, "" for a ratio).
pub fn unit(name: &str) -> Option<&'static str> {
    match name {
        "TOB_swing" | "T_drive_swing" => Some("N.m"),
        "max_stroke" => Some("m"),
        n if MEASURES.contains(&n) => Some(""),
        _ => None,
    }
}

/// What a measure says, in words for a plot's title.
pub fn words(name: &str) -> Option<&'static str> {
    Some(match name {
        "stick_fraction" => "share of time the bit sticks",
        "peak_bit_over_top" => "peak bit speed over top-drive speed",
        "TOB_swing" => "swing of the torque on bit",
        "T_drive_swing" => "swing of the top-drive torque",
        "time_activated" => "share of time the tool is activated",
        "max_stroke" => "largest stroke",
        _ => return None,
    })
}

/// The signals the measures read, by the drilling system's names: (role, `component.variable`).
pub const SIGNALS: [(&str, &str); 7] = [
    ("omega_td", "string.omega_drive"),
    ("omega_bit", "tool.omega_b"),
    ("TOB", "rock.T_b"),
    ("T_drive", "string.T_drive"),
    ("state", "tool.state"),
    ("stroke", "tool.dU"),
    ("WOB", "rock.W_b"),
];

const OMEGA_TD: usize = 0;
const OMEGA_BIT: usize = 1;
const TOB: usize = 2;
const T_DRIVE: usize = 3;
const STATE: usize = 4;
const STROKE: usize = 5;

/// The samples of [`SIGNALS`] at every communication point.
#[derive(Clone, Debug, Default)]
pub struct Signals {
    pub time: Vec<f64>,
    pub columns: [Vec<f64>; SIGNALS.len()],
}

impl Signals {
    /// Appends one point; `values` in the order of [`SIGNALS`].
    pub fn push(&mut self, t: f64, values: &[f64]) {
        self.time.push(t);
        for (c, &v) in self.columns.iter_mut().zip(values) {
            c.push(v);
        }
    }

    /// The samples of the role `name` ([`SIGNALS`]).
    pub fn get(&self, name: &str) -> &[f64] {
        let k = SIGNALS.iter().position(|(n, _)| *n == name).expect("a role of SIGNALS");
        &self.columns[k]
    }

    /// The measures of [`MEASURES`] over the second half.
    pub fn measures(&self) -> [f64; MEASURES.len()] {
        let k = self.time.len() / 2;
        let tail = |c: usize| &self.columns[c][k..];
        let omega = mean(tail(OMEGA_TD));
        let w = tail(OMEGA_BIT);
        let stuck = w.iter().filter(|v| v.abs() < 0.05 * omega).count();
        let active = tail(STATE).iter().filter(|&&s| s != 0.0).count();
        let n = w.len() as f64;
        [
            stuck as f64 / n,
            w.iter().copied().fold(f64::NEG_INFINITY, f64::max) / omega,
            swing(tail(TOB)),
            swing(tail(T_DRIVE)),
            active as f64 / n,
            tail(STROKE).iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ]
    }
}

/// The mean by pairwise summation (numpy's), so that a constant's mean is the constant.
fn mean(x: &[f64]) -> f64 {
    fn sum(x: &[f64]) -> f64 {
        if x.len() <= 8 {
            x.iter().sum()
        } else {
            let (a, b) = x.split_at(x.len() / 2);
            sum(a) + sum(b)
        }
    }
    sum(x) / x.len() as f64
}

/// The q-th quantile (0 <= q <= 1) of sorted values, interpolated linearly between the order
/// statistics at (n - 1) q, as numpy's `percentile` (method "linear").
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let at = q * (n - 1) as f64;
    let below = at.floor();
    let g = at - below;
    let i = (below as usize).min(n - 1);
    let (a, b) = (sorted[i], sorted[(i + 1).min(n - 1)]);
    // numpy's lerp: from the nearer end, so that g = 0 and g = 1 give the order statistics.
    if g >= 0.5 {
        b - (b - a) * (1.0 - g)
    } else {
        a + (b - a) * g
    }
}

/// The range between the 1st and 99th percentiles.
pub fn swing(x: &[f64]) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    quantile(&s, 0.99) - quantile(&s, 0.01)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_numpys() {
        // numpy.percentile(np.arange(1, 102), [1, 99]) = [2, 100]; of [0, 1, 2, 10]: 0.03, 9.76.
        let x: Vec<f64> = (1..=101).map(f64::from).collect();
        assert_eq!((quantile(&x, 0.01), quantile(&x, 0.99)), (2.0, 100.0));
        let y = [0.0, 1.0, 2.0, 10.0];
        assert!((quantile(&y, 0.01) - 0.03).abs() < 1e-15);
        assert!((quantile(&y, 0.99) - 9.76).abs() < 1e-14);
        assert_eq!(swing(&[5.0; 10]), 0.0);
    }

    #[test]
    fn measures_count_the_second_half() {
        let mut s = Signals::default();
        // First half: a stuck bit, activated; second half: the bit at twice the top's speed for
        // half the points and stuck for the other half, the tool at rest.
        for k in 0..8 {
            let late = k >= 4;
            let bit = if late && k % 2 == 0 { 4.0 } else { 0.0 };
            let state = if late { 0.0 } else { 1.0 };
            s.push(
                k as f64,
                &[2.0, bit, 100.0 * k as f64, 0.0, state, 1e-3 * k as f64, 0.0],
            );
        }
        let m = s.measures();
        assert_eq!(m[0], 0.5, "stick fraction");
        assert_eq!(m[1], 2.0, "peak over top");
        assert_eq!(m[4], 0.0, "time activated");
        assert_eq!(m[5], 7e-3, "max stroke");
        // TOB 400, 500, 600, 700: percentiles 403 and 697.
        assert!((m[2] - 294.0).abs() < 1e-9, "{}", m[2]);
    }
}
