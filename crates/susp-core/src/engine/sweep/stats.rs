//! Streaming statistics of a study, folded in index order (std only).
//!
//! Statistics per metric, over the samples that succeeded: mean, sample standard deviation
//! (n − 1 in the denominator; Welford's update), min, max, and the 5 %, 50 % and 95 % quantiles.
//! Quantiles are exact (linear interpolation between order statistics, numpy's default
//! `percentile`) up to [`EXACT_QUANTILES`] samples; past that the values are halved
//! deterministically into a compactor hierarchy (Manku–Rajagopalan–Lindsay), whose rank error is
//! at most H / (2 [`EXACT_QUANTILES`]) of N with H = log2(N / EXACT_QUANTILES) levels — 4e-5 at
//! a million samples — and whose memory grows with log N only.

use super::report::{MetricStats, QUANTILES, SampleResult, SweepReport, values_of};
use crate::metrics::MetricSet;
use crate::scenario::Scenario;

/// Samples kept exactly for the quantiles (per metric) before compaction starts.
pub const EXACT_QUANTILES: usize = 1 << 16;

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
    /// Samples with a value above zero (for a limit metric: samples that reached the limit).
    positive: u64,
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
            positive: 0,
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
        self.positive += (x > 0.0) as u64;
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
                    positive: s.positive,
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
