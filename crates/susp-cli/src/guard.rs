//! Resource guards of `susp run`, checked before anything runs or is written: the number of
//! worker threads, the steps of a run or study and the size of its logs.
//!
//! Each guard names the estimate, the limit and the flag that raises it; a refused call exits
//! with status 2 (bad usage), like an invalid scenario.

use susp_core::engine::estimate::RunEstimate;
use susp_core::scenario::Scenario;

/// Default `--max-log-size`: 1 GiB of MCAP logs for one call.
pub const DEFAULT_MAX_LOG_BYTES: u64 = 1 << 30;
/// Default `--max-steps` of a single run: 10⁹ grid steps (minutes of RK4 at 50–150 ns a step).
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000_000;
/// Default `--max-steps` of a parameter study, samples × steps: 10¹¹ (about an hour on 2 cores
/// at 50 ns a step; the benchmark study of 10 000 samples × 10⁵ steps is 10⁹).
pub const DEFAULT_MAX_STUDY_STEPS: u64 = 100_000_000_000;
/// Most worker threads per available core (`--jobs`): more threads only add switching and
/// memory (each holds its samples in flight), `--jobs 10000` made a 0.03 s study take 105 s.
pub const JOBS_PER_CORE: usize = 4;

/// The limits given on the command line (`None`: the default).
#[derive(Debug, Clone, Copy, Default)]
pub struct Limits {
    /// `--max-log-size`, bytes.
    pub max_log_bytes: Option<u64>,
    /// `--max-steps`.
    pub max_steps: Option<u64>,
}

/// The largest `--jobs`: [`JOBS_PER_CORE`] × the available parallelism.
pub fn max_jobs() -> usize {
    JOBS_PER_CORE * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `--jobs N`: 0 (one per core) up to [`max_jobs`].
pub fn check_jobs(jobs: usize) -> Result<(), String> {
    let max = max_jobs();
    if jobs > max {
        let cores = max / JOBS_PER_CORE;
        return Err(format!(
            "--jobs {jobs} is above the maximum {max} ({JOBS_PER_CORE} × the {cores} available \
             core{}); results are identical for any number of jobs",
            if cores == 1 { "" } else { "s" }
        ));
    }
    Ok(())
}

/// Parses a byte size: a number of bytes with an optional binary suffix `K`, `M`, `G`, `T`
/// (also `KiB`, `MiB`, …, `KB`, … — all powers of 1024), e.g. `500M`, `2GiB`, `1.5G`.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '_'))
        .unwrap_or(t.len());
    let (num, suffix) = t.split_at(split);
    let scale: u64 = match suffix.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1,
        "k" | "kb" | "kib" => 1 << 10,
        "m" | "mb" | "mib" => 1 << 20,
        "g" | "gb" | "gib" => 1 << 30,
        "t" | "tb" | "tib" => 1 << 40,
        _ => {
            return Err(format!(
                "`{text}` is not a size (e.g. 1073741824, 500M, 2G, 1TiB)"
            ));
        }
    };
    let x: f64 = num
        .replace('_', "")
        .parse()
        .map_err(|_| format!("`{text}` is not a size (e.g. 1073741824, 500M, 2G, 1TiB)"))?;
    let bytes = x * scale as f64;
    if !(bytes.is_finite() && bytes >= 0.0 && bytes < u64::MAX as f64) {
        return Err(format!("`{text}` is out of range"));
    }
    Ok(bytes as u64)
}

/// Parses a step count: an integer or a number in exponent form (`1e12`).
pub fn parse_count(text: &str) -> Result<u64, String> {
    let t = text.trim().replace('_', "");
    if let Ok(n) = t.parse::<u64>() {
        return Ok(n);
    }
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 && x < u64::MAX as f64 && x.fract() == 0.0 => {
            Ok(x as u64)
        }
        _ => Err(format!(
            "`{text}` is not a whole number of steps (e.g. 5000000000 or 5e9)"
        )),
    }
}

/// A byte count for messages: `1.50 GiB = 1610612736 bytes`.
pub fn bytes_text(b: u64) -> String {
    const UNITS: [&str; 5] = ["bytes", "KiB", "MiB", "GiB", "TiB"];
    let mut x = b as f64;
    let mut u = 0;
    while x >= 1024.0 && u + 1 < UNITS.len() {
        x /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{b} bytes")
    } else {
        format!("{x:.2} {} = {b} bytes", UNITS[u])
    }
}

/// What one call will run and write, for the guards.
pub struct Plan<'a> {
    /// The scenarios.
    pub scenarios: &'a [Scenario],
    /// Whether a log is written per run (not `--no-log`).
    pub log: bool,
    /// Whether a study writes one log per sample (`--log-samples`).
    pub log_samples: bool,
}

/// Checks the steps and log bytes of the whole call against the limits.
pub fn check_size(plan: &Plan<'_>, limits: &Limits) -> Result<(), String> {
    let max_log = limits.max_log_bytes.unwrap_or(DEFAULT_MAX_LOG_BYTES);
    let mut log_bytes: u64 = 0;
    for scn in plan.scenarios {
        let file = scn.file.as_deref().unwrap_or("<scenario>");
        let needs_log = plan.log || (scn.perturbation.is_some() && plan.log_samples);
        let est = scn.estimate(needs_log);
        let runs = scn.perturbation.as_ref().map_or(1, |p| p.len() as u64);
        match &scn.perturbation {
            None => {
                let max = limits.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
                if est.steps > max {
                    return Err(format!(
                        "{file}: the run would take {} steps (duration / dt), above the limit \
                         of {max}; raise it with --max-steps N if this is intended",
                        est.steps
                    ));
                }
            }
            Some(_) => {
                let max = limits.max_steps.unwrap_or(DEFAULT_MAX_STUDY_STEPS);
                let total = est.steps.saturating_mul(runs);
                if total > max {
                    return Err(format!(
                        "{file}: the study would take {total} sample-steps ({runs} samples × {} \
                         steps), above the limit of {max}; raise it with --max-steps N if this \
                         is intended",
                        est.steps
                    ));
                }
            }
        }
        log_bytes = log_bytes.saturating_add(call_log_bytes(&est, plan, runs, scn));
    }
    if log_bytes > max_log {
        let what = if plan.scenarios.len() == 1 {
            plan.scenarios[0]
                .file
                .as_deref()
                .unwrap_or("<scenario>")
                .to_owned()
                + ": the log"
        } else {
            "the logs".to_owned()
        };
        let samples: u64 = plan
            .scenarios
            .iter()
            .map(|s| RunEstimate::new(s, 0).log_samples)
            .fold(0, u64::saturating_add);
        return Err(format!(
            "{what} would take about {}, {samples} samples at [sim] log_rate, above the limit \
             of {}; raise it with --max-log-size SIZE (e.g. 20G), lower log_rate, or use \
             --no-log",
            bytes_text(log_bytes),
            bytes_text(max_log)
        ));
    }
    Ok(())
}

/// Log bytes one scenario of the call writes: its log (for a study, the nominal run's) and,
/// with `--log-samples`, one per sample.
fn call_log_bytes(est: &RunEstimate, plan: &Plan<'_>, runs: u64, scn: &Scenario) -> u64 {
    let mut b = if plan.log { est.log_bytes } else { 0 };
    if scn.perturbation.is_some() && plan.log_samples {
        b = b.saturating_add(est.log_bytes.saturating_mul(runs));
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_counts_parse() {
        assert_eq!(parse_size("1024"), Ok(1024));
        assert_eq!(parse_size("2G"), Ok(2 << 30));
        assert_eq!(parse_size("1.5KiB"), Ok(1536));
        assert_eq!(parse_size("500 MB"), Ok(500 << 20));
        assert!(parse_size("lots").is_err());
        assert!(parse_size("-1").is_err());
        assert_eq!(parse_count("5e9"), Ok(5_000_000_000));
        assert_eq!(parse_count("1_000"), Ok(1000));
        assert!(parse_count("1.5").is_err());
    }
}
