//! Progress of a long run on stderr: a bar with the rate and the time left on a terminal; off a
//! terminal (a log file, a pipe, CI) a plain line every `ASST_PROGRESS` seconds (default 10; 0
//! turns progress off), with the same rate and time left, so that a log says how far a run got.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

/// What is counted.
#[derive(Clone, Copy, Debug)]
pub enum Unit {
    /// Runs of a sweep.
    Points,
    /// Communication steps of length h \[s\]: shown as simulated seconds.
    Steps { h: f64 },
}

/// The interval between lines off a terminal, from `ASST_PROGRESS` (seconds); `None`: no progress.
pub fn interval() -> Option<Duration> {
    let text = std::env::var("ASST_PROGRESS").unwrap_or_default();
    let seconds = if text.trim().is_empty() {
        10.0
    } else {
        text.trim().parse::<f64>().ok().filter(|s| s.is_finite() && *s >= 0.0)?
    };
    (seconds > 0.0).then(|| Duration::from_secs_f64(seconds))
}

/// A duration as an engineer reads it: 42 s, 3 min 05 s, 2 h 07 min.
pub fn duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "?".into();
    }
    let s = seconds.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

/// The progress of `total` units of work, updated from any thread.
pub struct Progress {
    what: String,
    unit: Unit,
    total: u64,
    done: AtomicU64,
    start: Instant,
    bar: Option<ProgressBar>,
    /// Off a terminal: the interval and when the last line was written.
    log: Option<(Duration, Mutex<Instant>)>,
}

impl Progress {
    /// `what` names the run in each line ("sweep", "couple").
    pub fn new(what: &str, total: u64, unit: Unit) -> Self {
        let every = interval();
        let terminal = std::io::stderr().is_terminal();
        let bar = (terminal && every.is_some() && total > 0).then(|| bar(total, unit));
        let now = Instant::now();
        Self {
            what: what.into(),
            unit,
            total,
            done: AtomicU64::new(0),
            start: now,
            bar,
            log: every.filter(|_| !terminal).map(|e| (e, Mutex::new(now))),
        }
    }

    /// One more unit done.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.update(done);
    }

    /// `done` units done in all.
    pub fn set(&self, done: u64) {
        self.done.store(done, Ordering::Relaxed);
        self.update(done);
    }

    fn update(&self, done: u64) {
        if let Some(bar) = &self.bar {
            bar.set_position(done);
        }
        if let Some((every, last)) = &self.log {
            let now = Instant::now();
            // One thread writes; the others go on.
            if let Ok(mut last) = last.try_lock()
                && now.duration_since(*last) >= *every
            {
                *last = now;
                crate::tell!("{}", self.line(done, now));
            }
        }
    }

    /// The plain line: `sweep: 1200 of 4096 points (29 %), 48 points/s, 1 min 00 s left`.
    pub fn line(&self, done: u64, now: Instant) -> String {
        let elapsed = now.duration_since(self.start).as_secs_f64().max(1e-9);
        let rate = done as f64 / elapsed;
        let left = if done > 0 {
            duration((self.total - done.min(self.total)) as f64 / rate)
        } else {
            "?".into()
        };
        let percent = 100.0 * done as f64 / self.total.max(1) as f64;
        match self.unit {
            Unit::Points => format!(
                "{}: {done} of {} points ({percent:.0} %), {} points/s, {left} left",
                self.what,
                self.total,
                rate_text(rate)
            ),
            Unit::Steps { h } => format!(
                "{}: {} of {} s simulated ({percent:.0} %), {} s per s, {left} left",
                self.what,
                seconds_text(done as f64 * h),
                seconds_text(self.total as f64 * h),
                rate_text(rate * h)
            ),
        }
    }

    /// The bar cleared (the summary line follows).
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }

    /// The bar left as it stands (an interruption's message follows).
    pub fn abandon(&self) {
        if let Some(bar) = &self.bar {
            bar.abandon();
        }
    }
}

fn rate_text(rate: f64) -> String {
    if rate >= 10.0 {
        format!("{rate:.0}")
    } else {
        format!("{rate:.2}")
    }
}

fn seconds_text(s: f64) -> String {
    let t = format!("{s:.1}");
    t.strip_suffix(".0").map(str::to_string).unwrap_or(t)
}

fn bar(total: u64, unit: Unit) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    let template = match unit {
        Unit::Points => "{bar:30} {pos}/{len} points, {rate}, ETA {eta}",
        Unit::Steps { .. } => "{bar:30} {sim} s simulated, {rate}, ETA {eta}",
    };
    if let Ok(style) = ProgressStyle::with_template(template) {
        let style = style
            .with_key("rate", move |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = match unit {
                    Unit::Points => write!(w, "{}/s", rate_text(s.per_sec())),
                    Unit::Steps { h } => write!(w, "{} s per s", rate_text(s.per_sec() * h)),
                };
            })
            .with_key("sim", move |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                if let Unit::Steps { h } = unit {
                    let total = s.len().unwrap_or(0) as f64 * h;
                    let _ = write!(w, "{}/{}", seconds_text(s.pos() as f64 * h), seconds_text(total));
                }
            });
        bar.set_style(style);
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_minutes_and_hours() {
        assert_eq!(duration(42.4), "42 s");
        assert_eq!(duration(185.0), "3 min 05 s");
        assert_eq!(duration(7620.0), "2 h 07 min");
        assert_eq!(duration(f64::INFINITY), "?");
    }

    #[test]
    fn a_line_says_the_rate_and_the_time_left() {
        let p = Progress::new("sweep", 4000, Unit::Points);
        // 1000 points in 20 s: 50 per second, 3000 left take 60 s.
        let line = p.line(1000, p.start + Duration::from_secs(20));
        assert_eq!(line, "sweep: 1000 of 4000 points (25 %), 50 points/s, 1 min 00 s left");
        let c = Progress::new("couple", 60_000, Unit::Steps { h: 1e-3 });
        // 15 s simulated in 5 s: 3 s per s, 45 s left to simulate take 15 s.
        let line = c.line(15_000, c.start + Duration::from_secs(5));
        assert_eq!(line, "couple: 15 of 60 s simulated (25 %), 3.00 s per s, 15 s left");
    }
}
