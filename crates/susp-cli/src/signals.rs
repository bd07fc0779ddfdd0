//! SIGINT and SIGTERM: one mechanism for single runs and parameter studies.
//!
//! The first signal only sets a flag: a single run stops at its next progress poll (every few
//! thousand steps), a study after the samples in flight. Either then finishes its log (the MCAP
//! gets its `/log` entry "interrupted at t = …", summary and footer, so it stays readable),
//! prints what it has marked as interrupted and exits with 128 + the signal number: 130 for
//! SIGINT, 143 for SIGTERM, as shells do. The handler restores the default action, so a second
//! signal kills the process at once.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

use susp_core::SimError;
use susp_core::engine::{Layout, Recorder};
use susp_core::metrics::MetricSet;
use susp_core::scenario::Scenario;

use crate::numfmt;

/// Set by the first SIGINT or SIGTERM.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// The signal that set [`STOP`] (0 while none has arrived).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    // Only async-signal-safe operations: atomic stores and signal().
    SIGNAL.store(sig, Ordering::Relaxed);
    STOP.store(true, Ordering::Relaxed);
    // SAFETY: signal() is async-signal-safe; the default action makes a second signal fatal.
    unsafe {
        libc::signal(sig, libc::SIG_DFL);
    }
}

/// Installs the handler for SIGINT and SIGTERM (idempotent).
pub fn install() {
    let handler: extern "C" fn(libc::c_int) = on_signal;
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: the handler only stores to atomics and calls signal(), both
        // async-signal-safe.
        unsafe {
            libc::signal(sig, handler as libc::sighandler_t);
        }
    }
}

/// Whether a signal asked the program to stop.
pub fn stopped() -> bool {
    STOP.load(Ordering::Relaxed)
}

/// The exit status after an interruption: 128 + the signal number (130 SIGINT, 143 SIGTERM).
pub fn exit_code() -> ExitCode {
    let sig = SIGNAL.load(Ordering::Relaxed);
    let sig = if sig > 0 { sig } else { libc::SIGINT };
    ExitCode::from(u8::try_from(128 + sig).unwrap_or(130))
}

/// The signal's name, for messages.
pub fn name() -> &'static str {
    match SIGNAL.load(Ordering::Relaxed) {
        libc::SIGTERM => "SIGTERM",
        _ => "SIGINT",
    }
}

/// A recorder that keeps the metrics of an interrupted run: the engine hands them over
/// ([`Recorder::interrupted`]) just before it ends the run with `SimError::Interrupted`.
#[derive(Default)]
pub struct Partial {
    at: Option<(f64, MetricSet)>,
}

impl Partial {
    /// The time the run was interrupted at (s) and its metrics so far, if it was.
    pub fn take(&mut self) -> Option<(f64, MetricSet)> {
        self.at.take()
    }
}

impl Recorder for Partial {
    fn begin(&mut self, _: &Layout) -> std::io::Result<()> {
        Ok(())
    }
    fn record(&mut self, _: f64, _: &[f64], _: &[f64], _: &[f64]) -> std::io::Result<()> {
        Ok(())
    }
    fn interrupted(&mut self, t: f64, metrics: &MetricSet) {
        self.at = Some((t, *metrics));
    }
    fn end(&mut self, _: f64, _: Result<&MetricSet, &SimError>) -> std::io::Result<()> {
        Ok(())
    }
}

/// The line that marks an interrupted run's metrics (stdout above the table, and stderr).
pub fn interrupted_line(scn: &Scenario, t: f64) -> String {
    format!(
        "interrupted by {} at t = {} s of {} s: the metrics of {} cover the run so far",
        name(),
        numfmt::cell(t),
        numfmt::text(scn.sim.duration),
        scn.name
    )
}
