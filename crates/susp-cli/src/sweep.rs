//! `susp run` on a scenario with `[perturbation]`: the parameter study, its statistics table,
//! worst case and failures, `--json`, `--samples-csv` and `--log-samples`.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use susp_core::engine::AtomicFile;
use susp_core::engine::sweep::{QUANTILES, SampleResult, SweepOptions, SweepReport, sweep};
use susp_core::scenario::{Scenario, StudyValue};

use crate::comparison::Format;

/// The study flags of `susp run`.
pub struct StudyArgs {
    /// Worker threads (0: one per core).
    pub jobs: usize,
    /// CSV of every sample.
    pub samples_csv: Option<PathBuf>,
    /// Directory for one MCAP per sample.
    pub log_samples: Option<PathBuf>,
}

/// Runs the study of the one scenario with `[perturbation]`; `None` when no scenario has one.
pub fn dispatch(
    scenarios: &[Scenario],
    log: impl Fn(&Scenario) -> Option<PathBuf>,
    format: Format,
    args: &StudyArgs,
) -> Option<ExitCode> {
    if !scenarios.iter().any(|s| s.perturbation.is_some()) {
        if args.samples_csv.is_some() || args.log_samples.is_some() {
            eprintln!("error: --samples-csv and --log-samples need a scenario with [perturbation]");
            return Some(ExitCode::from(2));
        }
        return None;
    }
    if scenarios.len() > 1 {
        eprintln!(
            "error: a scenario with [perturbation] is a study: run it on its own (one file; \
             --variant NAME picks one variant of a file)"
        );
        return Some(ExitCode::from(2));
    }
    let json = match format {
        Format::Table => false,
        Format::Json => true,
        Format::Csv | Format::Markdown => {
            eprintln!(
                "error: a parameter study prints --format table or json (every sample as CSV: --samples-csv PATH)"
            );
            return Some(ExitCode::from(2));
        }
    };
    Some(study(
        &scenarios[0],
        log(&scenarios[0]).as_deref(),
        json,
        args,
    ))
}

fn study(scn: &Scenario, log: Option<&Path>, json: bool, args: &StudyArgs) -> ExitCode {
    let file = scn.file.as_deref().unwrap_or("<scenario>");
    let nominal = match scn.nominal() {
        Ok(n) => n,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    // The nominal run is logged like any single run; it anchors the statistics. A nominal log
    // that cannot be written is reported, and the study still runs and prints (exit 1).
    let nominal_run = crate::run_one(&nominal, log);
    let mut io_failed = false;
    match &nominal_run.log {
        Ok(Some(p)) if !json => {
            eprintln!("{}: nominal log written to {}", scn.name, p.display());
        }
        Ok(_) => {}
        Err(e) => {
            eprintln!("error: {file}: nominal run: {e}");
            io_failed = true;
        }
    }
    let nominal_metrics = match nominal_run.metrics {
        Ok(crate::RunOutcome {
            interrupted_at: Some(t),
            ..
        }) => {
            eprintln!("{}", crate::signals::interrupted_line(&nominal, t));
            eprintln!("interrupted: the study's nominal run did not finish; no samples ran");
            return crate::signals::exit_code();
        }
        Ok(o) => o.metrics,
        Err(e) => {
            eprintln!("error: {file}: nominal run: {e}");
            return ExitCode::from(1);
        }
    };
    if let Some(d) = &args.log_samples
        && let Err(e) = std::fs::create_dir_all(d)
    {
        // An output directory that cannot be created is an I/O failure, as in `main.rs`.
        eprintln!("error: cannot create {}: {e}", d.display());
        return ExitCode::from(1);
    }
    let total = scn.perturbation.as_ref().map_or(0, |p| p.len());
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} [{bar:40}] {pos}/{len} samples, {per_sec}, eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(scn.name.clone());
        b
    });
    let progress = |n: usize| {
        if let Some(b) = &bar {
            b.set_position(n as u64);
        }
    };
    // SIGINT/SIGTERM (installed by `cmd_run`) stop the study after the samples in flight.
    let opts = SweepOptions {
        jobs: args.jobs,
        keep_samples: json || args.samples_csv.is_some(),
        log_dir: args.log_samples.clone(),
        cancel: Some(&crate::signals::STOP),
        progress: Some(&progress),
    };
    let report = sweep(scn, &nominal_metrics, &opts);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {file}: {e}");
            return ExitCode::from(1);
        }
    };
    // Written before the statistics are printed, reported after them: a CSV that cannot be
    // written does not hide the results.
    let csv = args
        .samples_csv
        .as_deref()
        .map_or(Ok(()), |path| write_csv(path, &report));
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report.to_json()).expect("JSON of plain values")
        );
    } else {
        print!("{}", text(&report));
    }
    if report.cancelled {
        eprintln!(
            "interrupted: statistics cover samples 0..{} of {}",
            report.completed, report.total
        );
    }
    if let Some(e) = &report.log_error {
        eprintln!(
            "error: {file}: {e}; the study stopped there: statistics cover samples 0..{} of {}",
            report.completed, report.total
        );
        io_failed = true;
    }
    if let Err(e) = csv {
        eprintln!("error: --samples-csv not written: {e}");
        io_failed = true;
    }
    if report.cancelled && report.log_error.is_none() {
        // 130 (SIGINT) or 143 (SIGTERM), like an interrupted single run.
        crate::signals::exit_code()
    } else if io_failed
        || report.cancelled
        || (report.completed > 0 && report.failures.len() == report.completed)
    {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn fmt(x: f64) -> String {
    crate::numfmt::cell(x)
}

fn params_text(report: &SweepReport, r: &SampleResult) -> String {
    let mut parts: Vec<String> = report
        .perturbation
        .params
        .iter()
        .zip(&r.values)
        .map(|(p, v)| match v {
            StudyValue::Number(x) => {
                format!("{} = {} {}", p.name, crate::numfmt::text(*x), p.key.unit)
            }
            StudyValue::Choice(o) => format!("{} = \"{o}\"", p.name),
        })
        .collect();
    if let Some(s) = r.road_seed {
        parts.push(format!("road seed {s}"));
    }
    parts.join(", ")
}

/// The statistics table, the worst case and the failures.
fn text(report: &SweepReport) -> String {
    let p = &report.perturbation;
    let mut out = format!(
        "{}: {} study, {} of {} samples, {} failed\n",
        report.name,
        p.sampling_name(),
        report.completed,
        report.total,
        report.failures.len()
    );
    for r in &p.params {
        out += &match &r.choice {
            Some(c) => format!(
                "  {} in {{{}}} (nominal \"{}\")\n",
                r.name,
                c.options
                    .iter()
                    .map(|o| format!("\"{o}\""))
                    .collect::<Vec<_>>()
                    .join(", "),
                c.nominal
            ),
            None => format!(
                "  {} in [{}, {}] {} (nominal {})\n",
                r.name,
                crate::numfmt::text(r.lo),
                crate::numfmt::text(r.hi),
                r.key.unit,
                crate::numfmt::text(r.nominal)
            ),
        };
    }
    let mut header = vec!["nominal", "mean", "std", "min", "max"];
    header.extend(QUANTILES.iter().map(|(q, _)| *q));
    let rows: Vec<Vec<String>> = report
        .stats
        .iter()
        .map(|s| {
            let mut row = vec![
                fmt(s.nominal),
                fmt(s.mean),
                fmt(s.std),
                fmt(s.min),
                fmt(s.max),
            ];
            row.extend(s.quantiles.iter().map(|q| fmt(*q)));
            row
        })
        .collect();
    let w0 = report
        .stats
        .iter()
        .map(|s| s.name.len())
        .max()
        .unwrap_or(6)
        .max(6);
    let widths: Vec<usize> = (0..header.len())
        .map(|j| {
            rows.iter()
                .map(|r| r[j].len())
                .chain([header[j].len()])
                .max()
                .unwrap_or(8)
        })
        .collect();
    out += &format!("{:<w0$}", "metric");
    for (h, w) in header.iter().zip(&widths) {
        out += &format!("  {h:>w$}");
    }
    out += "  unit\n";
    for (s, row) in report.stats.iter().zip(&rows) {
        out += &format!("{:<w0$}", s.name);
        for (c, w) in row.iter().zip(&widths) {
            out += &format!("  {c:>w$}");
        }
        out += &format!("  {}\n", s.unit);
    }
    let limits: Vec<String> = report
        .stats
        .iter()
        .filter(|s| susp_core::engine::sweep::LIMIT_METRICS.contains(&s.name))
        .map(|s| format!("{} {}/{}", s.name, s.positive, s.count))
        .collect();
    if !limits.is_empty() {
        out += &format!("samples at a limit: {}\n", limits.join(", "));
    }
    if let Some(w) = &report.worst {
        let at = report.stats.iter().position(|s| s.name == p.worst_metric);
        let value = match (&w.outcome, at) {
            (Ok(v), Some(i)) => fmt(v[i]),
            _ => "-".into(),
        };
        out += &format!(
            "worst case: max {} = {value} at sample {} ({})\n",
            p.worst_metric,
            w.index,
            params_text(report, w)
        );
    }
    for f in report.failures.iter().take(10) {
        out += &format!(
            "failed: sample {} ({}): {}\n",
            f.index,
            params_text(report, f),
            f.outcome.as_ref().err().map_or("", String::as_str)
        );
    }
    if report.failures.len() > 10 {
        out += &format!("… and {} more failed samples\n", report.failures.len() - 10);
    }
    out
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// One row per sample: index, road_seed, status, the parameters, the metrics, error. The file
/// appears at `path` only once complete (an [`AtomicFile`]); errors name the path.
fn write_csv(path: &Path, report: &SweepReport) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(AtomicFile::create(path)?);
    let mut header = vec!["index".to_owned(), "road_seed".into(), "status".into()];
    header.extend(report.perturbation.params.iter().map(|p| p.name.clone()));
    header.extend(report.stats.iter().map(|s| s.name.to_owned()));
    header.push("error".into());
    writeln!(w, "{}", header.join(","))?;
    for r in report.samples.iter().flatten() {
        let mut row = vec![
            r.index.to_string(),
            r.road_seed.map_or(String::new(), |s| s.to_string()),
            if r.outcome.is_ok() { "ok" } else { "failed" }.into(),
        ];
        row.extend(r.values.iter().map(|v| match v {
            StudyValue::Number(x) => x.to_string(),
            StudyValue::Choice(o) => csv_field(o),
        }));
        match &r.outcome {
            Ok(v) => {
                row.extend(v.iter().map(|x| {
                    if x.is_nan() {
                        String::new()
                    } else {
                        x.to_string()
                    }
                }));
                row.push(String::new());
            }
            Err(e) => {
                row.extend(report.stats.iter().map(|_| String::new()));
                row.push(csv_field(e));
            }
        }
        writeln!(w, "{}", row.join(","))?;
    }
    w.into_inner().map_err(|e| e.into_error())?.commit()
}
