//! Logging through the importer's callback: the log categories an instance offers, which of
//! them are on (fmi2SetDebugLogging, fmi3SetDebugLogging), and one line per message, handed to
//! the [`Sink`] of the standard in use (the importer's logger of FMI 2.0 or of FMI 3.0).

use crate::ffi::{Logger, fmi2Status};
use crate::variables::LOG_CATEGORIES;
use std::ffi::{CStr, CString};

/// Log categories, in the order of [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    All = 5,
}

pub(crate) const CATEGORY_NAMES: [&CStr; 6] = [
    c"logEvents",
    c"logStatusWarning",
    c"logStatusDiscard",
    c"logStatusError",
    c"logStatusFatal",
    c"logAll",
];
const ALL_CATEGORIES: u8 = 0b11_1111;
/// Debug builds only: fmi2SetDebugLogging with this category panics inside the instance, so that
/// the hostile host's tests (crates/fmi-host) can check that a panic becomes fmi2Fatal with a log
/// line and never reaches the host. In release builds the category is unknown (fmi2Error).
#[cfg(debug_assertions)]
pub const TEST_PANIC_CATEGORY: &str = "fmi2-test-panic";
/// Messages about failed calls are delivered even when debug logging is off.
const STATUS_CATEGORIES: u8 = 0b01_1110;

/// Where the lines of an instance's log go: the importer's logger, called with the instance's
/// name, the status (fmi2Status and fmi3Status number OK to Fatal alike), the category and the
/// message. FMI 2.0's logger ([`Logger`]) is one; an FMI 3.0 layer brings its own.
pub trait Sink: Send {
    fn log(&self, instance_name: &CStr, status: fmi2Status, category: &CStr, message: &str);
}

impl Sink for Logger {
    fn log(&self, instance_name: &CStr, status: fmi2Status, category: &CStr, message: &str) {
        Logger::log(self, instance_name, status, category, message);
    }
}

/// The log of one instance: its name, the importer's logger, the categories that are on and
/// those that no fmi2SetDebugLogging can switch off.
pub(crate) struct Log {
    name: CString,
    sink: Box<dyn Sink>,
    categories: u8,
    always: u8,
}

impl Log {
    /// A log with every category on (`logging_on`) or only the status categories.
    pub(crate) fn new(name: CString, sink: Box<dyn Sink>, logging_on: bool) -> Self {
        Self {
            name,
            sink,
            categories: if logging_on { ALL_CATEGORIES } else { STATUS_CATEGORIES },
            always: 0,
        }
    }

    /// The same log with the lines of fmi2Error and fmi2Fatal (fmi3Error, fmi3Fatal) delivered
    /// whatever the categories: the FMI 3.0 standard's development version asks it ("error
    /// logging is always enabled unless the logMessage callback function pointer is NULL",
    /// section 2.3.1 since modelica/fmi-standard#2097, after 3.0.2, whose text still disables all
    /// logging with loggingOn = fmi3False); docs/fmi3.md says why the FMUs follow it.
    pub(crate) fn with_errors_always(mut self) -> Self {
        self.always = (1 << Category::Error as u8) | (1 << Category::Fatal as u8);
        self
    }

    pub(crate) fn enabled(&self, c: Category) -> bool {
        (self.categories | self.always) & (1 << c as u8) != 0
    }

    /// One line in category `c`, if it is on.
    pub(crate) fn line(&self, status: fmi2Status, c: Category, msg: &str) {
        if self.enabled(c) {
            self.sink.log(&self.name, status, CATEGORY_NAMES[c as usize], msg);
        }
    }

    /// A line of the call trace (logAll); the text is only built when it is logged.
    pub(crate) fn trace(&self, msg: impl FnOnce() -> String) {
        if self.enabled(Category::All) {
            self.line(fmi2Status::fmi2OK, Category::All, &msg());
        }
    }

    /// fmi2SetDebugLogging's categories: all of them or only the status ones for an empty list,
    /// else those named switched on or off. An unknown name (`None`: NULL or not UTF-8) changes
    /// nothing and is the error returned.
    pub(crate) fn set(&mut self, on: bool, categories: &[Option<&str>]) -> Result<(), String> {
        if categories.is_empty() {
            self.categories = if on { ALL_CATEGORIES } else { STATUS_CATEGORIES };
            return Ok(());
        }
        #[cfg(debug_assertions)]
        if categories.contains(&Some(TEST_PANIC_CATEGORY)) {
            panic!("test-only panic path (debug builds): log category {TEST_PANIC_CATEGORY}");
        }
        let mut bits = 0u8;
        for c in categories {
            match c.and_then(|c| LOG_CATEGORIES.iter().position(|(n, _)| *n == c)) {
                Some(i) if i == Category::All as usize => bits |= ALL_CATEGORIES,
                Some(i) => bits |= 1 << i,
                None => {
                    let known: Vec<_> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "unknown log category {:?} (known: {})",
                        c.unwrap_or("NULL"),
                        known.join(", ")
                    ));
                }
            }
        }
        if on {
            self.categories |= bits;
        } else {
            self.categories &= !bits;
        }
        Ok(())
    }
}
