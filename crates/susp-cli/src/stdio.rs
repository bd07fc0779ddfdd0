//! Checked writes to stdout and stderr.
//!
//! The standard `println!`, `print!` and `eprintln!` panic when the write fails, so
//! `susp list --json | head -c 10` (a closed pipe) and `susp run … > /dev/full` (a full device)
//! ended with a panic and exit 101. This module defines macros of the same names that every
//! module of the binary uses instead (`#[macro_use] mod stdio` comes first in `main.rs`, so they
//! shadow the std ones in the whole crate):
//!
//! - stdout closed by the reader (`EPIPE`): nothing more is written to stdout and the program
//!   goes on quietly — the reader wanted no more; the exit status is the command's own (0 for a
//!   listing), which keeps `set -o pipefail` pipelines green, as most Rust CLIs do (Rust ignores
//!   SIGPIPE, so there is no 141).
//! - any other stdout error (ENOSPC on `/dev/full`, EIO): remembered; [`finish`] prints
//!   `error: cannot write to stdout: …` on stderr and the exit status becomes 1.
//! - stderr errors are ignored: there is nowhere left to report them, and the exit status still
//!   says what happened.

use std::io::Write;
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once stdout's reader has gone away: later writes are skipped.
static CLOSED: AtomicBool = AtomicBool::new(false);
/// The first stdout error other than a closed pipe.
static FAILED: Mutex<Option<String>> = Mutex::new(None);

/// Writes to stdout, recording a failure instead of panicking.
pub fn out(args: std::fmt::Arguments<'_>, newline: bool) {
    if CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut o = std::io::stdout().lock();
    let mut r = o.write_fmt(args);
    if newline && r.is_ok() {
        r = o.write_all(b"\n");
    }
    if let Err(e) = r {
        fail(e);
    }
}

/// Writes to stderr; a failure is ignored (see the module documentation).
pub fn err(args: std::fmt::Arguments<'_>) {
    let mut e = std::io::stderr().lock();
    let _ = e.write_fmt(args).and_then(|()| e.write_all(b"\n"));
}

fn fail(e: std::io::Error) {
    CLOSED.store(true, Ordering::Relaxed);
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return;
    }
    if let Ok(mut f) = FAILED.lock()
        && f.is_none()
    {
        *f = Some(e.to_string());
    }
}

/// Flushes stdout and turns a write failure into exit status 1 with a message on stderr;
/// otherwise returns `code` unchanged.
pub fn finish(code: ExitCode) -> ExitCode {
    if !CLOSED.load(Ordering::Relaxed)
        && let Err(e) = std::io::stdout().lock().flush()
    {
        fail(e);
    }
    let failed = FAILED.lock().ok().and_then(|mut f| f.take());
    match failed {
        Some(e) => {
            err(format_args!("error: cannot write to stdout: {e}"));
            ExitCode::from(1)
        }
        None => code,
    }
}

/// `println!` that never panics (see the module documentation).
macro_rules! println {
    () => {
        $crate::stdio::out(format_args!(""), true)
    };
    ($($arg:tt)*) => {
        $crate::stdio::out(format_args!($($arg)*), true)
    };
}

/// `print!` that never panics.
macro_rules! print {
    ($($arg:tt)*) => {
        $crate::stdio::out(format_args!($($arg)*), false)
    };
}

/// `eprintln!` that never panics.
macro_rules! eprintln {
    () => {
        $crate::stdio::err(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::stdio::err(format_args!($($arg)*))
    };
}
