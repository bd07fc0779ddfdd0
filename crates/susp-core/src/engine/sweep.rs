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
//! Statistics per metric, over the samples that succeeded: mean, sample standard deviation
//! (n − 1 in the denominator; Welford's update), min, max, and the 5 %, 50 % and 95 % quantiles.
//! Quantiles are exact (linear interpolation between order statistics, numpy's default
//! `percentile`) up to [`EXACT_QUANTILES`] samples; past that the values are halved
//! deterministically into a compactor hierarchy (Manku–Rajagopalan–Lindsay), whose rank error is
//! at most H / (2 [`EXACT_QUANTILES`]) of N with H = log2(N / EXACT_QUANTILES) levels — 4e-5 at
//! a million samples — and whose memory grows with log N only.

use std::ops::Range;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde_json::{Map, Value, json};

use super::lanes::{LANES, run_lanes};
use super::{Error, Hooks, KeepRunning, McapRecorder, Recorder, log_metadata, run};
use crate::metrics::MetricSet;
use crate::scenario::{Perturbation, Sample, Scenario};

/// Samples kept exactly for the quantiles (per metric) before compaction starts.
pub const EXACT_QUANTILES: usize = 1 << 16;

/// Quantiles reported, as fractions.
pub const QUANTILES: [(&str, f64); 3] = [("p5", 0.05), ("p50", 0.5), ("p95", 0.95)];

/// The outcome of one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleResult {
    /// Sample index.
    pub index: usize,
    /// Parameter values, in [`Perturbation::params`] order.
    pub values: Vec<f64>,
    /// Road seed when the study varies it.
    pub road_seed: Option<u64>,
    /// Metric values in [`Summary::metrics`] order (NaN: not reported), or why the sample failed.
    pub outcome: Result<Vec<f64>, String>,
}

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

/// Statistics of one metric over a study.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricStats {
    /// Metric name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Value of the nominal run.
    pub nominal: f64,
    /// Samples that reported it.
    pub count: u64,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (NaN below two samples).
    pub std: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// The [`QUANTILES`], in order.
    pub quantiles: [f64; 3],
}

/// The result of a study.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// Scenario name.
    pub name: String,
    /// The study.
    pub perturbation: Perturbation,
    /// Samples in the study.
    pub total: usize,
    /// Samples run (a prefix of the indices; less than total when cancelled).
    pub completed: usize,
    /// Whether the study was cancelled.
    pub cancelled: bool,
    /// Per-metric statistics, in report order.
    pub stats: Vec<MetricStats>,
    /// The sample with the largest worst-case metric.
    pub worst: Option<SampleResult>,
    /// Samples that failed, with their errors.
    pub failures: Vec<SampleResult>,
    /// Every sample, when asked for.
    pub samples: Option<Vec<SampleResult>>,
    /// The first per-sample log (`log_dir`) that could not be written, with the OS error: an
    /// I/O failure of the study, not a failure of that sample (whose metrics count). It stops
    /// the study like a cancellation; the statistics cover the `completed` samples.
    pub log_error: Option<String>,
}

/// Streaming quantiles: exact up to [`EXACT_QUANTILES`], then a deterministic compactor.
#[derive(Debug, Clone, Default)]
struct Quantiles {
    /// Level h holds values of weight 2^h.
    levels: Vec<Vec<f64>>,
    /// Alternates which half a compaction keeps, per level (unbiased on average).
    odd: Vec<bool>,
}

impl Quantiles {
    fn push(&mut self, x: f64) {
        if self.levels.is_empty() {
            self.levels.push(Vec::new());
            self.odd.push(false);
        }
        self.levels[0].push(x);
        let mut h = 0;
        while self.levels[h].len() >= 2 * EXACT_QUANTILES {
            let mut buf = std::mem::take(&mut self.levels[h]);
            buf.sort_by(f64::total_cmp);
            let start = self.odd[h] as usize;
            self.odd[h] = !self.odd[h];
            if self.levels.len() == h + 1 {
                self.levels.push(Vec::new());
                self.odd.push(false);
            }
            self.levels[h + 1].extend(buf.into_iter().skip(start).step_by(2));
            h += 1;
        }
    }

    /// Quantile q ∈ [0, 1]: exact (linear between order statistics) while uncompacted.
    fn get(&self, q: f64) -> f64 {
        let mut items: Vec<(f64, u64)> = self
            .levels
            .iter()
            .enumerate()
            .flat_map(|(h, l)| l.iter().map(move |&x| (x, 1u64 << h)))
            .collect();
        if items.is_empty() {
            return f64::NAN;
        }
        items.sort_by(|a, b| a.0.total_cmp(&b.0));
        if self.levels.len() == 1 {
            let pos = q * (items.len() - 1) as f64;
            let i = pos.floor() as usize;
            let j = (i + 1).min(items.len() - 1);
            let f = pos - i as f64;
            return items[i].0 + (items[j].0 - items[i].0) * f;
        }
        let total: u64 = items.iter().map(|i| i.1).sum();
        let target = q * (total - 1) as f64;
        let mut seen = 0u64;
        for (x, w) in &items {
            seen += w;
            if seen as f64 > target {
                return *x;
            }
        }
        items[items.len() - 1].0
    }
}

/// Running statistics of one metric.
#[derive(Debug, Clone)]
struct Running {
    count: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
    quantiles: Quantiles,
}

impl Default for Running {
    fn default() -> Self {
        Self {
            count: 0,
            mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            quantiles: Quantiles::default(),
        }
    }
}

impl Running {
    fn push(&mut self, x: f64) {
        if x.is_nan() {
            return;
        }
        self.count += 1;
        let d = x - self.mean;
        self.mean += d / self.count as f64;
        self.m2 += d * (x - self.mean);
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        self.quantiles.push(x);
    }
}

/// Folds sample results, in index order, into the study's statistics.
pub struct Summary {
    base: Scenario,
    names: Vec<(&'static str, &'static str)>,
    nominal: Vec<f64>,
    worst_at: Option<usize>,
    running: Vec<Running>,
    next: usize,
    worst: Option<SampleResult>,
    failures: Vec<SampleResult>,
    samples: Option<Vec<SampleResult>>,
}

/// Metric values of a run in the order of `names` (NaN where absent).
fn values_of(m: &MetricSet, names: &[(&'static str, &'static str)]) -> Vec<f64> {
    names
        .iter()
        .map(|(n, _)| m.get(n).map_or(f64::NAN, |v| v.as_f64()))
        .collect()
}

impl Summary {
    /// Statistics of `base`'s study around its nominal run's metrics.
    pub fn new(base: &Scenario, nominal: &MetricSet, keep_samples: bool) -> Self {
        let names: Vec<_> = nominal
            .as_slice()
            .iter()
            .map(|m| (m.name, m.unit))
            .collect();
        let worst_metric = base
            .perturbation
            .as_ref()
            .map_or("sprung_accel_rms", |p| p.worst_metric.as_str());
        Self {
            base: base.clone(),
            nominal: values_of(nominal, &names),
            worst_at: names.iter().position(|(n, _)| *n == worst_metric),
            running: vec![Running::default(); names.len()],
            names,
            next: 0,
            worst: None,
            failures: Vec::new(),
            samples: keep_samples.then(Vec::new),
        }
    }

    /// Metric names and units, in the order of [`SampleResult::outcome`] values.
    pub fn metrics(&self) -> &[(&'static str, &'static str)] {
        &self.names
    }

    /// Metric values given by name (e.g. from another process) in this study's order (NaN where
    /// absent).
    pub fn align<S: AsRef<str>>(&self, named: &[(S, f64)]) -> Vec<f64> {
        self.names
            .iter()
            .map(|(n, _)| {
                named
                    .iter()
                    .find(|(k, _)| k.as_ref() == *n)
                    .map_or(f64::NAN, |(_, v)| *v)
            })
            .collect()
    }

    /// Adds the next sample (results must come in index order: 0, 1, 2, …).
    pub fn push(&mut self, r: SampleResult) -> Result<(), String> {
        if r.index != self.next {
            return Err(format!(
                "sample {} arrived where sample {} was expected (results must be in index order)",
                r.index, self.next
            ));
        }
        self.next += 1;
        match &r.outcome {
            Ok(v) => {
                if v.len() != self.names.len() {
                    return Err(format!(
                        "sample {} has {} metrics, the study {}",
                        r.index,
                        v.len(),
                        self.names.len()
                    ));
                }
                for (s, x) in self.running.iter_mut().zip(v) {
                    s.push(*x);
                }
                if let Some(w) = self.worst_at {
                    let best = self.worst.as_ref().and_then(|b| b.outcome.as_ref().ok());
                    if best.is_none_or(|b| v[w] > b[w]) {
                        self.worst = Some(r.clone());
                    }
                }
            }
            Err(_) => self.failures.push(r.clone()),
        }
        if let Some(s) = &mut self.samples {
            s.push(r);
        }
        Ok(())
    }

    /// The report; `cancelled` says the study stopped early.
    pub fn finish(self, cancelled: bool) -> SweepReport {
        let p = self
            .base
            .perturbation
            .clone()
            .expect("a study has [perturbation]");
        let stats = self
            .names
            .iter()
            .zip(&self.running)
            .zip(&self.nominal)
            .map(|(((name, unit), s), &nominal)| {
                let some = s.count > 0;
                MetricStats {
                    name,
                    unit,
                    nominal,
                    count: s.count,
                    mean: if some { s.mean } else { f64::NAN },
                    std: if s.count > 1 {
                        (s.m2 / (s.count - 1) as f64).sqrt()
                    } else {
                        f64::NAN
                    },
                    min: if some { s.min } else { f64::NAN },
                    max: if some { s.max } else { f64::NAN },
                    quantiles: QUANTILES.map(|(_, q)| s.quantiles.get(q)),
                }
            })
            .collect();
        SweepReport {
            name: self.base.name.clone(),
            total: p.len(),
            perturbation: p,
            completed: self.next,
            cancelled,
            stats,
            worst: self.worst,
            failures: self.failures,
            samples: self.samples,
            log_error: None,
        }
    }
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
    base: &Scenario,
    index: usize,
    logs: Option<&SampleLogs>,
    cancel: Option<&AtomicBool>,
) -> Option<RawSample> {
    if stopped(cancel) || logs.is_some_and(SampleLogs::failed) {
        return None;
    }
    match base.sample_scenario(index) {
        Ok((sample, scn)) => run_sample(sample, &scn, logs, cancel),
        Err(e) => {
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
    base: &Scenario,
    range: Range<usize>,
    logs: Option<&SampleLogs>,
    cancel: Option<&AtomicBool>,
) -> Vec<Option<RawSample>> {
    let one_by_one = |range: Range<usize>| {
        range
            .map(|i| run_raw(base, i, logs, cancel))
            .collect::<Vec<_>>()
    };
    if logs.is_some() || range.len() != LANES || stopped(cancel) {
        return one_by_one(range);
    }
    let mut built = Vec::with_capacity(LANES);
    for i in range.clone() {
        match base.sample_scenario(i) {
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

impl SampleResult {
    /// A sample's result with its metrics in the order `names` (NaN where absent).
    pub fn new(raw: RawSample, names: &[(&'static str, &'static str)]) -> Self {
        let (s, outcome) = raw;
        Self {
            index: s.index,
            values: s.values,
            road_seed: s.road_seed,
            outcome: outcome.map(|m| values_of(&m, names)),
        }
    }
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
    let pool = pool(jobs)?;
    Ok(pool.install(|| {
        groups(range)
            .into_par_iter()
            .flat_map_iter(|g| run_group(base, g, None, None).into_iter().flatten())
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
    let pool = pool(opts.jobs)?;
    let mut summary = Summary::new(base, nominal, opts.keep_samples);
    let names = summary.names.clone();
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
                    let rs = run_group(base, g, logs.as_ref(), opts.cancel);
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

fn num(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

impl SweepReport {
    fn params_json(&self, values: &[f64]) -> Value {
        let m: Map<String, Value> = self
            .perturbation
            .params
            .iter()
            .zip(values)
            .map(|(p, v)| (p.key.name.to_owned(), num(*v)))
            .collect();
        Value::Object(m)
    }

    fn sample_json(&self, r: &SampleResult) -> Value {
        let metrics = match &r.outcome {
            Ok(v) => Value::Object(
                self.stats
                    .iter()
                    .zip(v)
                    .map(|(s, x)| (s.name.to_owned(), num(*x)))
                    .collect(),
            ),
            Err(_) => Value::Null,
        };
        json!({
            "index": r.index,
            "parameters": self.params_json(&r.values),
            "road_seed": r.road_seed,
            "status": if r.outcome.is_ok() { "ok" } else { "failed" },
            "metrics": metrics,
            "error": r.outcome.as_ref().err(),
        })
    }

    /// The report as JSON (the CLI's `--json`, and what the Python `SweepResult` reads).
    pub fn to_json(&self) -> Value {
        let p = &self.perturbation;
        let params: Vec<Value> = p
            .params
            .iter()
            .map(|r| {
                let dist = match r.dist {
                    crate::scenario::Dist::Uniform => json!({"kind": "uniform"}),
                    crate::scenario::Dist::Normal { std } => json!({"kind": "normal", "std": std}),
                };
                json!({"name": r.key.name, "unit": r.key.unit, "nominal": r.nominal,
                       "min": num(r.lo), "max": num(r.hi), "dist": dist, "levels": r.levels})
            })
            .collect();
        let stats: Map<String, Value> = self
            .stats
            .iter()
            .map(|s| {
                let mut o = json!({"unit": s.unit, "nominal": num(s.nominal), "count": s.count,
                    "mean": num(s.mean), "std": num(s.std), "min": num(s.min), "max": num(s.max)});
                for ((q, _), v) in QUANTILES.iter().zip(s.quantiles) {
                    o[*q] = num(v);
                }
                (s.name.to_owned(), o)
            })
            .collect();
        let mut doc = json!({
            "name": self.name,
            "sampling": p.sampling_name(),
            "parameters": params,
            "road_seeds": p.road_seeds,
            "total": self.total,
            "completed": self.completed,
            "failed": self.failures.len(),
            "cancelled": self.cancelled,
            "log_error": self.log_error,
            "worst_metric": p.worst_metric,
            "statistics": stats,
            "worst": self.worst.as_ref().map(|w| self.sample_json(w)),
            "failures": self.failures.iter().map(|f| self.sample_json(f)).collect::<Vec<_>>(),
        });
        if let Some(s) = &self.samples {
            doc["samples"] = s.iter().map(|r| self.sample_json(r)).collect();
        }
        doc
    }
}

#[cfg(test)]
mod tests {
    use super::{EXACT_QUANTILES, Quantiles};

    /// A permutation of 0..n (n prime to the multiplier), so the true q-quantile is q (n − 1).
    fn filled(n: u64) -> Quantiles {
        let mut q = Quantiles::default();
        for i in 0..n {
            q.push(((i * 7919) % n) as f64);
        }
        q
    }

    #[test]
    fn quantiles_are_exact_below_the_compaction_threshold() {
        let n = 1001;
        let q = filled(n);
        assert_eq!(q.levels.len(), 1);
        assert_eq!(q.get(0.05), 50.0);
        assert_eq!(q.get(0.5), 500.0);
        assert_eq!(q.get(0.95), 950.0);
        assert_eq!(q.get(0.001), 1.0);
    }

    #[test]
    fn compacted_quantiles_stay_within_the_rank_error_bound() {
        let n = 5 * EXACT_QUANTILES as u64 + 123;
        let q = filled(n);
        let h = q.levels.len() as f64 - 1.0;
        assert!(h >= 1.0, "compaction happened");
        let stored: usize = q.levels.iter().map(Vec::len).sum();
        assert!(
            stored < 3 * EXACT_QUANTILES,
            "memory stays bounded: {stored}"
        );
        let bound = h / (2 * EXACT_QUANTILES) as f64 * n as f64 + 1.0;
        for p in [0.05, 0.5, 0.95] {
            let err = (q.get(p) - p * (n - 1) as f64).abs();
            assert!(err <= bound, "p{p}: rank error {err} > {bound}");
        }
    }
}
