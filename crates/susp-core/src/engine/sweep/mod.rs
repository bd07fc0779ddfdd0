//! Parameter studies: every sample of a scenario's `[perturbation]` run in parallel, with
//! streaming statistics, the worst case and the failures (std only).
//!
//! Samples run on a rayon pool in blocks of consecutive indices (within a block, groups of four
//! consecutive samples share one run loop, see `engine/lanes.rs`, and give the results of their
//! runs alone); each block's results are folded into the statistics in index order, so every
//! number is the same on 1 thread or 64 (and the same when a Python executor runs the chunks on
//! other machines and [`Summary`] folds them).
//! Memory is flat in the number of samples: a block holds its results only until they are
//! folded, and per-sample results are kept only when asked.
//!
//! This module runs the samples; `stats.rs` folds their results into the statistics, and
//! `report.rs` holds what a study returns and its JSON.

mod report;
mod stats;

use std::ops::Range;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

pub use report::{LIMIT_METRICS, QUANTILES};
pub use report::{MetricStats, SampleResult, SweepReport};
pub use stats::{EXACT_QUANTILES, Summary};

use super::lanes::{LANES, run_lanes};
use super::{Error, Hooks, KeepRunning, McapRecorder, Recorder, log_metadata, run};
use crate::metrics::MetricSet;
use crate::scenario::{Perturbation, Sample, Scenario, Study};

/// How to run a study.
#[derive(Default)]
pub struct SweepOptions<'a> {
    /// Worker threads (0: one per core).
    pub jobs: usize,
    /// Keep every sample's result in the report.
    pub keep_samples: bool,
    /// Write one MCAP per sample into this directory (`<name>-<index>.mcap`).
    pub log_dir: Option<PathBuf>,
    /// Set from another thread (Ctrl-C) to stop; the report then covers the samples before the
    /// first one that did not finish.
    pub cancel: Option<&'a AtomicBool>,
    /// Called with the number of finished samples, from worker threads.
    pub progress: Option<&'a (dyn Fn(usize) + Sync)>,
}

/// The outcome of one sample before it is aligned to the study's metric order.
pub type RawSample = (Sample, Result<MetricSet, String>);

/// Where a study's per-sample logs go, and the first of them that could not be written.
///
/// Each log is a [`KeepRunning`] recorder, so a sample whose log fails still has its metrics:
/// the failure is the study's I/O error (reported apart from the samples' simulation failures),
/// and it stops the study like a cancellation, since the next logs would fail alike (a full
/// disk, a read-only directory).
struct SampleLogs {
    dir: PathBuf,
    failed: AtomicBool,
    /// The failed sample with the lowest index, and its error.
    first: Mutex<Option<(usize, String)>>,
}

impl SampleLogs {
    fn new(dir: PathBuf) -> Self {
        Self {
            dir,
            failed: AtomicBool::new(false),
            first: Mutex::new(None),
        }
    }

    fn failed(&self) -> bool {
        self.failed.load(Ordering::Relaxed)
    }

    fn fail(&self, index: usize, e: &std::io::Error) {
        // A poisoned lock only means another worker panicked while holding it; the value is
        // still a valid Option.
        let mut first = self.first.lock().unwrap_or_else(|p| p.into_inner());
        if first.as_ref().is_none_or(|(i, _)| index < *i) {
            *first = Some((index, format!("log of sample {index}: {e}")));
        }
        self.failed.store(true, Ordering::Relaxed);
    }

    fn error(self) -> Option<String> {
        let first = self.first.into_inner().unwrap_or_else(|p| p.into_inner());
        first.map(|(_, e)| e)
    }
}

/// Runs one sample; `None` when `cancel` interrupted it or a sample log failed.
fn run_raw(
    study: &Study<'_>,
    index: usize,
    logs: Option<&SampleLogs>,
    cancel: Option<&AtomicBool>,
) -> Option<RawSample> {
    if stopped(cancel) || logs.is_some_and(SampleLogs::failed) {
        return None;
    }
    match study.sample(index) {
        Ok((sample, scn)) => run_sample(sample, &scn, logs, cancel),
        Err(e) => {
            let base = study.base();
            let p = base.perturbation.as_ref()?;
            Some((p.sample(index, base.road_seed()), Err(e.to_string())))
        }
    }
}

fn stopped(cancel: Option<&AtomicBool>) -> bool {
    cancel.is_some_and(|c| c.load(Ordering::Relaxed))
}

/// Runs one sample's scenario; `None` when `cancel` interrupted it.
fn run_sample(
    sample: Sample,
    scn: &Scenario,
    logs: Option<&SampleLogs>,
    cancel: Option<&AtomicBool>,
) -> Option<RawSample> {
    let mut mcap = logs.map(|l| {
        let path = l.dir.join(format!("{}-{:06}.mcap", scn.name, sample.index));
        KeepRunning::new(McapRecorder::create(&path, log_metadata(scn)))
    });
    let mut recorders: Vec<&mut dyn Recorder> = Vec::new();
    if let Some(m) = mcap.as_mut() {
        recorders.push(m);
    }
    let mut keep_going = |_: f64| !stopped(cancel);
    let mut hooks = Hooks {
        progress: Some(&mut keep_going),
    };
    let outcome = run(scn, &mut recorders, &mut hooks).map_err(|e| e.to_string());
    drop(recorders);
    if let (Some(l), Some(Err(e))) = (logs, mcap.map(KeepRunning::into_result)) {
        l.fail(sample.index, &e);
    }
    interrupted_or(sample, outcome, cancel)
}

/// A finished sample, or `None` when it failed because `cancel` interrupted it.
fn interrupted_or(
    sample: Sample,
    outcome: Result<MetricSet, String>,
    cancel: Option<&AtomicBool>,
) -> Option<RawSample> {
    if outcome.is_err() && stopped(cancel) {
        return None;
    }
    Some((sample, outcome))
}

/// Runs the consecutive samples `range` (at most [`LANES`]), side by side in one run loop when
/// they form a full group that [`run_lanes`] covers and nothing is logged, else one by one.
/// Either way each sample's result is the same.
fn run_group(
    study: &Study<'_>,
    range: Range<usize>,
    logs: Option<&SampleLogs>,
    cancel: Option<&AtomicBool>,
) -> Vec<Option<RawSample>> {
    let one_by_one = |range: Range<usize>| {
        range
            .map(|i| run_raw(study, i, logs, cancel))
            .collect::<Vec<_>>()
    };
    if logs.is_some() || range.len() != LANES || stopped(cancel) {
        return one_by_one(range);
    }
    let mut built = Vec::with_capacity(LANES);
    for i in range.clone() {
        match study.sample(i) {
            Ok(x) => built.push(x),
            // The sample runs alone to report its error.
            Err(_) => return one_by_one(range),
        }
    }
    let (samples, scns): (Vec<Sample>, Vec<Scenario>) = built.into_iter().unzip();
    let scns: [Scenario; LANES] = scns.try_into().expect("one scenario per index");
    let mut keep_going = |_: f64| !stopped(cancel);
    let mut hooks = Hooks {
        progress: Some(&mut keep_going),
    };
    match run_lanes(&scns, &mut hooks) {
        Some(results) => samples
            .into_iter()
            .zip(results)
            .map(|(s, r)| interrupted_or(s, r.map_err(|e| e.to_string()), cancel))
            .collect(),
        None => samples
            .into_iter()
            .zip(&scns)
            .map(|(s, scn)| run_sample(s, scn, logs, cancel))
            .collect(),
    }
}

/// `range` cut into the groups [`run_group`] takes.
fn groups(range: Range<usize>) -> Vec<Range<usize>> {
    range
        .clone()
        .step_by(LANES)
        .map(|i| i..(i + LANES).min(range.end))
        .collect()
}

/// Runs samples `range` of `base`'s study on `jobs` threads (0: one per core), in index order:
/// the unit of work a distributed executor runs (see the Python `susp.sweep`).
pub fn run_chunk(
    base: &Scenario,
    range: Range<usize>,
    jobs: usize,
) -> Result<Vec<RawSample>, String> {
    let total = base.perturbation.as_ref().map_or(0, Perturbation::len);
    if range.end > total {
        return Err(format!(
            "samples {}..{} requested; the study has {total}",
            range.start, range.end
        ));
    }
    let study = base.study().map_err(|e| e.to_string())?;
    let pool = pool(jobs)?;
    Ok(pool.install(|| {
        groups(range)
            .into_par_iter()
            .flat_map_iter(|g| run_group(&study, g, None, None).into_iter().flatten())
            .collect()
    }))
}

fn pool(jobs: usize) -> Result<rayon::ThreadPool, String> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("cannot start {jobs} worker threads: {e}"))
}

/// The nominal run of a study (no log) and its metric order.
pub fn nominal_metrics(base: &Scenario) -> Result<MetricSet, Error> {
    let scn = base
        .nominal()
        .map_err(|e| Error::Io(std::io::Error::other(e.to_string())))?;
    run(&scn, &mut [], &mut Hooks::default())
}

/// Runs `base`'s study around the metrics of its nominal run (see [`nominal_metrics`]; the CLI
/// runs the nominal itself to log it).
pub fn sweep(
    base: &Scenario,
    nominal: &MetricSet,
    opts: &SweepOptions<'_>,
) -> Result<SweepReport, String> {
    let p = base
        .perturbation
        .as_ref()
        .ok_or("the scenario has no [perturbation] table")?;
    let total = p.len();
    let study = base.study().map_err(|e| e.to_string())?;
    let pool = pool(opts.jobs)?;
    let mut summary = Summary::new(base, nominal, opts.keep_samples);
    let names = summary.metrics().to_vec();
    // Long enough blocks that the barrier at each block's end costs little (≤ one group of
    // lanes per thread in 32), short enough that Ctrl-C and memory stay prompt.
    let block = 32 * LANES * pool.current_num_threads().max(1);
    let done = AtomicUsize::new(0);
    let logs = opts.log_dir.clone().map(SampleLogs::new);
    let log_failed = || logs.as_ref().is_some_and(SampleLogs::failed);
    let mut cancelled = false;
    let mut start = 0;
    while start < total && !cancelled {
        let end = (start + block).min(total);
        let results: Vec<Option<SampleResult>> = pool.install(|| {
            groups(start..end)
                .into_par_iter()
                .flat_map_iter(|g| {
                    let len = g.len();
                    let rs = run_group(&study, g, logs.as_ref(), opts.cancel);
                    let n = done.fetch_add(len, Ordering::Relaxed) + len;
                    if let Some(f) = opts.progress {
                        f(n);
                    }
                    rs.into_iter()
                        .map(|r| r.map(|raw| SampleResult::new(raw, &names)))
                })
                .collect()
        });
        for r in results {
            match r {
                Some(r) => summary.push(r)?,
                None => {
                    cancelled = true;
                    break;
                }
            }
        }
        cancelled |= opts.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) || log_failed();
        start = end;
    }
    // A study stopped by a failed sample log is not "cancelled": it failed, with an I/O error.
    let log_error = logs.and_then(SampleLogs::error);
    let interrupted = opts.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let mut report = summary.finish(cancelled && (log_error.is_none() || interrupted));
    report.log_error = log_error;
    Ok(report)
}
