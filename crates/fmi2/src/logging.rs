//! Logging through the importer's callback: the log categories an instance offers, which of
//! them are on (fmi2SetDebugLogging), and the lines of model events (logEvents).

use crate::FmuModel;
use crate::ffi::fmi2Status;
use crate::instance::{Fail, Instance};
use crate::lifecycle::allowed;
use crate::variables::LOG_CATEGORIES;
use std::ffi::CStr;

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
pub(crate) const ALL_CATEGORIES: u8 = 0b11_1111;
/// Debug builds only: fmi2SetDebugLogging with this category panics inside the instance, so that
/// tests/fmi_hostile.rs can check that a panic becomes fmi2Fatal with a log line and never
/// reaches the host (issue 4). In release builds the category is unknown (fmi2Error).
#[cfg(debug_assertions)]
pub const TEST_PANIC_CATEGORY: &str = "fmi2-test-panic";
/// Messages about failed calls are delivered even when debug logging is off.
pub(crate) const STATUS_CATEGORIES: u8 = 0b01_1110;

impl<M: FmuModel> Instance<M> {
    pub(crate) fn enabled(&self, c: Category) -> bool {
        self.categories & (1 << c as u8) != 0
    }

    pub(crate) fn log(&self, status: fmi2Status, c: Category, msg: &str) {
        if self.enabled(c) {
            self.logger.log(&self.name, status, CATEGORY_NAMES[c as usize], msg);
        }
    }

    /// A line of the call trace (logAll); the text is only built when it is logged.
    pub(crate) fn trace(&self, msg: impl FnOnce() -> String) {
        if self.enabled(Category::All) {
            self.logger.log(
                &self.name,
                fmi2Status::fmi2OK,
                CATEGORY_NAMES[Category::All as usize],
                &msg(),
            );
        }
    }

    /// fmi2SetDebugLogging. `categories` is `None` for a NULL array with n > 0; an entry is
    /// `None` for a NULL or non-UTF-8 name.
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&str>]>) -> Result<(), Fail> {
        const F: &str = "fmi2SetDebugLogging";
        self.allow(F, allowed::SET_DEBUG_LOGGING)?;
        let Some(categories) = categories else {
            return Err(self.fail(F, "categories[] is NULL with nCategories > 0"));
        };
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
                    return Err(self.fail(
                        F,
                        format_args!(
                            "unknown log category {:?} (known: {})",
                            c.unwrap_or("NULL"),
                            known.join(", ")
                        ),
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

    pub(crate) fn log_events(&mut self) {
        let on = self.enabled(Category::Events);
        let Self {
            model, logger, name, ..
        } = self;
        model.drain_events(&mut |e| {
            if on {
                logger.log(
                    name,
                    fmi2Status::fmi2OK,
                    CATEGORY_NAMES[Category::Events as usize],
                    &e.to_string(),
                );
            }
        });
    }
}
