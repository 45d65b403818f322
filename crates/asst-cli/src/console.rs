//! What the command line prints, without a panic when the reader has gone: `print!` panics on a
//! closed pipe (`asst list | head -1`), so every line goes through [`say`] (stdout) or [`tell`]
//! (stderr), which drop what a closed pipe cannot take and keep any other failure for the exit
//! status ([`stdout_failure`]).

use std::fmt;
use std::io::{self, Write};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);
static STDOUT_FAILED: Mutex<Option<String>> = Mutex::new(None);

/// Writes to stdout: nothing once the reader has closed it, the first other failure kept.
pub fn say(args: fmt::Arguments<'_>) {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.flush()) {
        if e.kind() == io::ErrorKind::BrokenPipe {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
        } else if let Ok(mut failed) = STDOUT_FAILED.lock() {
            failed.get_or_insert_with(|| e.to_string());
        }
    }
}

/// Writes to stderr; a stderr that cannot take it has no one to tell.
pub fn tell(args: fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.flush());
}

/// Why stdout failed, other than a reader that closed it.
pub fn stdout_failure() -> Option<String> {
    STDOUT_FAILED.lock().ok().and_then(|f| f.clone())
}

/// `println!` on stdout through [`say`].
#[macro_export]
macro_rules! say {
    () => { $crate::console::say(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::console::say(format_args!("{}\n", format_args!($($arg)*))) };
}

/// `eprintln!` on stderr through [`tell`].
#[macro_export]
macro_rules! tell {
    ($($arg:tt)*) => { $crate::console::tell(format_args!("{}\n", format_args!($($arg)*))) };
}
