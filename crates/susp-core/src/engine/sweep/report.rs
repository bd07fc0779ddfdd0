//! What a study returns: the per-sample results, the per-metric statistics, and the report with
//! its JSON (the CLI's `--json`, what the Python `SweepResult` reads).

use serde_json::{Map, Value, json};

use super::RawSample;
use crate::metrics::MetricSet;
use crate::scenario::{Perturbation, StudyValue};

/// Quantiles reported, as fractions.
pub const QUANTILES: [(&str, f64); 3] = [("p5", 0.05), ("p50", 0.5), ("p95", 0.95)];

/// Metric values of a run in the order of `names` (NaN where absent).
pub(super) fn values_of(m: &MetricSet, names: &[(&'static str, &'static str)]) -> Vec<f64> {
    names
        .iter()
        .map(|(n, _)| m.get(n).map_or(f64::NAN, |v| v.as_f64()))
        .collect()
}

/// The outcome of one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleResult {
    /// Sample index.
    pub index: usize,
    /// Parameter values, in [`Perturbation::params`] order.
    pub values: Vec<StudyValue>,
    /// Road seed when the study varies it.
    pub road_seed: Option<u64>,
    /// Metric values in [`Summary::metrics`](super::Summary::metrics) order (NaN: not
    /// reported), or why the sample failed.
    pub outcome: Result<Vec<f64>, String>,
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
    /// Samples whose value was above zero.
    pub positive: u64,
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

/// The metrics of a physical limit (time spent at it, or whether it was passed): the report
/// counts, for each, the samples that reached it (`samples_at_limit`) — what used to stop a run
/// is now a number of samples.
pub const LIMIT_METRICS: &[&str] = &[
    "supply_pressure_time",
    "spool_saturation_time",
    "liftoff_time",
    "bump_stop_time",
    "travel_limit_exceeded",
];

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

/// Inserts `x` under `key` when it is finite. A value that does not exist (the spread of one
/// sample, a parameter or metric of a failed sample) is left out rather than written as null:
/// the document holds numbers only.
fn put(o: &mut Map<String, Value>, key: &str, x: f64) {
    if x.is_finite() {
        o.insert(key.to_owned(), json!(x));
    }
}

/// Inserts `v` under `key` when there is one.
fn put_some<T: serde::Serialize>(o: &mut Map<String, Value>, key: &str, v: Option<T>) {
    if let Some(v) = v {
        o.insert(key.to_owned(), json!(v));
    }
}

impl SweepReport {
    fn params_json(&self, values: &[StudyValue]) -> Value {
        let mut m = Map::new();
        for (p, v) in self.perturbation.params.iter().zip(values) {
            match v {
                StudyValue::Number(x) => put(&mut m, &p.name, *x),
                StudyValue::Choice(o) => {
                    m.insert(p.name.clone(), json!(o));
                }
            }
        }
        Value::Object(m)
    }

    /// One sample: `metrics` when it finished, `error` when it failed, `road_seed` on a
    /// random road.
    fn sample_json(&self, r: &SampleResult) -> Value {
        let mut o = Map::new();
        o.insert("index".into(), json!(r.index));
        o.insert("parameters".into(), self.params_json(&r.values));
        put_some(&mut o, "road_seed", r.road_seed);
        let status = if r.outcome.is_ok() { "ok" } else { "failed" };
        o.insert("status".into(), json!(status));
        match &r.outcome {
            Ok(v) => {
                let mut m = Map::new();
                for (s, x) in self.stats.iter().zip(v) {
                    put(&mut m, s.name, *x);
                }
                o.insert("metrics".into(), Value::Object(m));
            }
            Err(e) => {
                o.insert("error".into(), json!(e));
            }
        }
        Value::Object(o)
    }

    /// The report as JSON (the CLI's `--json`, and what the Python `SweepResult` reads). It holds
    /// finite numbers only: a value that does not exist is left out (`std` of a single sample,
    /// `worst` when no sample finished, `log_error` when the logs were written).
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
                let mut o = Map::new();
                o.insert("name".into(), json!(r.name));
                o.insert("unit".into(), json!(r.key.unit));
                match &r.choice {
                    // A choice key: its nominal option and the options studied.
                    Some(c) => {
                        o.insert("nominal".into(), json!(c.nominal));
                        o.insert("values".into(), json!(c.options));
                    }
                    None => {
                        o.insert("nominal".into(), json!(r.nominal));
                        put(&mut o, "min", r.lo);
                        put(&mut o, "max", r.hi);
                    }
                }
                o.insert("dist".into(), dist);
                o.insert("levels".into(), json!(r.levels));
                Value::Object(o)
            })
            .collect();
        let stats: Map<String, Value> = self
            .stats
            .iter()
            .map(|s| {
                let mut o = Map::new();
                o.insert("unit".into(), json!(s.unit));
                put(&mut o, "nominal", s.nominal);
                o.insert("count".into(), json!(s.count));
                for (key, x) in [
                    ("mean", s.mean),
                    ("std", s.std),
                    ("min", s.min),
                    ("max", s.max),
                ] {
                    put(&mut o, key, x);
                }
                for ((q, _), v) in QUANTILES.iter().zip(s.quantiles) {
                    put(&mut o, q, v);
                }
                (s.name.to_owned(), Value::Object(o))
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
            "worst_metric": p.worst_metric,
            "statistics": stats,
            "failures": self.failures.iter().map(|f| self.sample_json(f)).collect::<Vec<_>>(),
        });
        let at_limit: Map<String, Value> = self
            .stats
            .iter()
            .filter(|s| LIMIT_METRICS.contains(&s.name))
            .map(|s| (s.name.to_owned(), json!(s.positive)))
            .collect();
        if !at_limit.is_empty() {
            doc["samples_at_limit"] = Value::Object(at_limit);
        }
        if let Some(e) = &self.log_error {
            doc["log_error"] = json!(e);
        }
        if let Some(w) = &self.worst {
            doc["worst"] = self.sample_json(w);
        }
        if let Some(s) = &self.samples {
            doc["samples"] = s.iter().map(|r| self.sample_json(r)).collect();
        }
        doc
    }
}
