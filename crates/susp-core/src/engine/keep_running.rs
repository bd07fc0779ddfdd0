//! A recorder whose failure costs its output, not the run.

use std::io;

use super::record::{Layout, Recorder};
use crate::SimError;
use crate::metrics::MetricSet;

/// Wraps a recorder (the MCAP log) so that an I/O failure does not stop the simulation.
///
/// A full disk, a read-only directory or a log that cannot be created must not throw away a
/// finished simulation's metrics: the first error is kept, the inner recorder is dropped at once
/// (an [`McapRecorder`](super::McapRecorder) then removes its temporary file, so no partial log
/// is left) and every later call does nothing. The run goes on without the log; the caller asks
/// [`KeepRunning::into_result`] afterwards and reports the log's failure as an I/O error of its
/// own, beside the metrics. The CLI and `--log-samples` use it; Python's `log=` does not, since
/// an exception carries no result.
pub struct KeepRunning<R> {
    inner: Option<R>,
    error: Option<io::Error>,
}

impl<R: Recorder> KeepRunning<R> {
    /// The recorder, or the error that prevented creating it (the run then records nothing).
    pub fn new(recorder: io::Result<R>) -> Self {
        match recorder {
            Ok(r) => Self {
                inner: Some(r),
                error: None,
            },
            Err(e) => Self {
                inner: None,
                error: Some(e),
            },
        }
    }

    /// The first error, if any.
    pub fn error(&self) -> Option<&io::Error> {
        self.error.as_ref()
    }

    /// The recorder after the run, or the first error it (or its creation) raised.
    pub fn into_result(self) -> io::Result<Option<R>> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.inner),
        }
    }

    fn call(&mut self, f: impl FnOnce(&mut R) -> io::Result<()>) -> io::Result<()> {
        if let Some(r) = self.inner.as_mut()
            && let Err(e) = f(r)
        {
            self.error = Some(e);
            // Dropping discards the partial output.
            self.inner = None;
        }
        Ok(())
    }
}

impl<R: Recorder> Recorder for KeepRunning<R> {
    fn begin(&mut self, layout: &Layout) -> io::Result<()> {
        self.call(|r| r.begin(layout))
    }

    fn record(&mut self, t: f64, plant: &[f64], road: &[f64], control: &[f64]) -> io::Result<()> {
        self.call(|r| r.record(t, plant, road, control))
    }

    fn warn(&mut self, t: f64, message: &str) -> io::Result<()> {
        self.call(|r| r.warn(t, message))
    }

    fn end(&mut self, t: f64, outcome: Result<&MetricSet, &SimError>) -> io::Result<()> {
        self.call(|r| r.end(t, outcome))
    }
}
