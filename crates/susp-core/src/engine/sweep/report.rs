//! What a study returns: the per-sample results, the per-metric statistics, and the report with
//! its JSON (the CLI's `--json`, what the Python `SweepResult` reads).

use serde_json::{Map, Value, json};

use super::RawSample;
use crate::metrics::MetricSet;
use crate::scenario::Perturbation;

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
    pub values: Vec<f64>,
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
