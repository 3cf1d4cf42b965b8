//! Stdout that never panics.

use crate::error::{Error, Result};
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes `s` to stdout and flushes. A closed pipe (EPIPE) is not an error:
/// the rest of stdout is discarded and the command goes on to its own exit
/// status; any other failure (`> /dev/full`) is an I/O error (exit 2).
pub fn out(s: &str) -> Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut o = std::io::stdout().lock();
    match o.write_all(s.as_bytes()).and_then(|_| o.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(Error::io("stdout", e)),
    }
}

/// `println!` through [`out`]: `outln!("x = {x}")?`.
#[macro_export]
macro_rules! outln {
    () => { $crate::output::out("\n") };
    ($($t:tt)*) => { $crate::output::out(&format!("{}\n", format_args!($($t)*))) };
}
