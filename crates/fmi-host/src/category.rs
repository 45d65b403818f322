//! The bookkeeping of a category of bad calls: each is answered with fmi2Error (fmi2Fatal only
//! where the standard requires it) and exactly one log line at that status naming the function
//! and what was wrong, and leaves the instance in the error state. Failures are collected and
//! reported together, with the number of calls tried.

use crate::c_api::{ERROR, Status, status_name};
use crate::case::{Case, assert_in_state};
use crate::description::Var;
use crate::fmi2_table::St::{self, Error};
use crate::fmu::Fmu;
use crate::log::{LogLine, assert_no_violations};

pub struct Category {
    pub fmu: &'static Fmu,
    pub name: &'static str,
    pub tried: usize,
    pub failures: Vec<String>,
}

impl Category {
    pub fn new(fmu: &'static Fmu, name: &'static str) -> Category {
        Category {
            fmu,
            name,
            tried: 0,
            failures: Vec::new(),
        }
    }

    pub fn fail(&mut self, id: &str, why: String) -> bool {
        self.failures.push(format!("[{}] {id}: {why}", self.name));
        false
    }

    /// One bad call: `rc` is one of `allowed`; at fmi2Error or fmi2Fatal the log holds exactly one
    /// line, at that status, naming `func` and, of each group of `words`, one alternative
    /// (case-insensitive).
    pub fn check(
        &mut self,
        id: &str,
        rc: Status,
        allowed: &[Status],
        log: &[LogLine],
        func: &str,
        words: &[Vec<String>],
    ) -> bool {
        self.tried += 1;
        if !allowed.contains(&rc) {
            let want: Vec<String> = allowed.iter().map(|s| status_name(*s)).collect();
            return self.fail(
                id,
                format!("returned {}, expected one of {want:?}; log {log:?}", status_name(rc)),
            );
        }
        if rc < ERROR {
            return true;
        }
        if log.len() != 1 {
            return self.fail(
                id,
                format!("{} with {} log lines, not one: {log:?}", status_name(rc), log.len()),
            );
        }
        let line = &log[0];
        if line.status != rc {
            return self.fail(
                id,
                format!("log line at {}, returned {}", status_name(line.status), status_name(rc)),
            );
        }
        let text = line.text.to_lowercase();
        if !text.contains(&func.to_lowercase()) {
            return self.fail(id, format!("log line {:?} does not name {func}", line.text));
        }
        for group in words {
            if !group.iter().any(|w| text.contains(&w.to_lowercase())) {
                return self.fail(id, format!("log line {:?} names none of {group:?}", line.text));
            }
        }
        true
    }

    /// After a bad call: the instance is in state `expected`.
    pub fn check_state(&mut self, id: &str, case: &Case, expected: St) {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| assert_in_state(case, expected, id)));
        if let Err(e) = r {
            self.fail(id, format!("state after the call: {}", panic_text(&e)));
        }
    }

    /// A bad call on a fresh instance in `state`: checked, then the error state checked.
    pub fn on(&mut self, id: &str, state: St, func: &str, words: &[Vec<String>], call: impl FnOnce(&Case) -> Status) {
        let case = self.fmu.at(state, id);
        let rc = call(&case);
        let log = case.inst.take_log();
        if self.check(id, rc, &[ERROR], &log, func, words) {
            self.check_state(id, &case, Error);
        }
    }

    pub fn finish(self) {
        assert_no_violations();
        eprintln!(
            "hostile category {:<32} {:>5} bad calls tried, {} failures",
            self.name,
            self.tried,
            self.failures.len()
        );
        assert!(
            self.failures.is_empty(),
            "{} failures:\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
    }
}

/// The message of a caught panic.
pub fn panic_text(e: &Box<dyn std::any::Any + Send>) -> String {
    e.downcast_ref::<String>()
        .cloned()
        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

/// A variable's name, the one word a log line must name for it.
pub fn name_words(v: &Var) -> Vec<String> {
    vec![v.name.clone()]
}

pub fn w(alts: &[&str]) -> Vec<String> {
    alts.iter().map(|s| s.to_string()).collect()
}

/// The ways a log line may spell a number.
pub fn value_words(v: f64) -> Vec<String> {
    if v.is_nan() {
        return w(&["nan"]);
    }
    if v.is_infinite() {
        return w(&[if v > 0.0 { "inf" } else { "-inf" }]);
    }
    let mut out = vec![format!("{v}"), format!("{v:?}"), format!("{v:e}")];
    // C's %g: 1e+300
    let e = format!("{v:e}");
    if let Some((m, x)) = e.split_once('e')
        && !x.starts_with('-')
    {
        out.push(format!("{m}e+{x}"));
    }
    out
}

/// xorshift64*: reproducible random bytes.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
}
