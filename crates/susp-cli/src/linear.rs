//! `susp linearize` and `susp frf`: the state-space model of a scenario at rest and its
//! frequency response (see `susp_core::linear`).

use std::path::PathBuf;
use std::process::ExitCode;

use serde_json::{Value, json};
use susp_core::linear::{self, Channel, Frf, LinearError, LinearModel};
use susp_core::scenario::Scenario;

use crate::numfmt;

/// Arguments of `susp linearize`.
#[derive(Debug, clap::Args)]
pub struct LinearizeArgs {
    /// Scenario files (TOML).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Print JSON: {"name", "model", "law", "states", "inputs", "outputs", "x0", "a", "b", "c",
    /// "d"} (a list for several files; matrices as lists of rows).
    #[arg(long)]
    json: bool,
    /// The `[vehicle]` plant alone, whatever the controller (its command is an input).
    #[arg(long)]
    open_loop: bool,
}

/// A frequency grid `START:STOP:N` (Hz, N points).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    start: f64,
    stop: f64,
    n: usize,
}

fn parse_grid(s: &str) -> Result<Grid, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let [a, b, n] = parts.as_slice() else {
        return Err(format!(
            "`{s}` is not START:STOP:N (Hz, Hz, count), e.g. 0.1:30:300"
        ));
    };
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|_| format!("`{t}` in `{s}` is not a number"))
    };
    let n = n
        .trim()
        .parse::<usize>()
        .map_err(|_| format!("`{n}` in `{s}` is not a count"))?;
    let g = Grid {
        start: num(a)?,
        stop: num(b)?,
        n,
    };
    // Checked here so that a bad grid is a usage error before any scenario is read.
    linear::freq_grid(g.start, g.stop, g.n, false)?;
    if n > MAX_FREQS {
        return Err(format!("{n} frequencies: at most {MAX_FREQS}"));
    }
    Ok(g)
}

/// Most frequencies of one call (each is one complex solve of the model's size).
const MAX_FREQS: usize = 100_000;

/// Arguments of `susp frf`.
#[derive(Debug, clap::Args)]
pub struct FrfArgs {
    /// Scenario files (TOML).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Frequencies START:STOP:N in Hz, N points from START to STOP inclusive.
    #[arg(long, value_name = "START:STOP:N", default_value = "0.1:30:300", value_parser = parse_grid)]
    freqs: Grid,
    /// Space the frequencies geometrically (for a Bode plot) instead of evenly.
    #[arg(long)]
    log: bool,
    /// The input: `road_height` (per m of a road profile, every wheel in phase),
    /// `road_velocity` (per m/s of it), `road_height_i` / `road_velocity_i` (wheel i of a
    /// multi-corner model alone), or the actuator command (`force`, `force_i`, the valve
    /// command of the hydraulic models with --open-loop).
    #[arg(long, default_value = "road_height")]
    input: String,
    /// Comma-separated outputs (default: all): the plant's logged signals (`sprung_accel`,
    /// `susp_travel`, `tyre_deflection`, `actuator_force`, …) and `tyre_force`.
    #[arg(long, value_delimiter = ',')]
    outputs: Vec<String>,
    /// Print JSON: {"name", "model", "law", "input", "freqs", "outputs": [{"name", "unit",
    /// "gain", "phase_deg", "wk_weighted_gain"}]} (a list for several files).
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print CSV: scenario,output,unit,input,input_unit,freq_hz,gain,phase_deg,wk_weighted_gain.
    #[arg(long)]
    csv: bool,
    /// The `[vehicle]` plant alone, whatever the controller (analytic method).
    #[arg(long)]
    open_loop: bool,
    /// `analytic` (from the linearisation; linear laws) or `sine-sweep` (any quarter-car
    /// scenario: one simulation per frequency on a sine road, the first harmonic of each output
    /// fitted after the transient; the outputs are the logged /plant fields).
    #[arg(long, value_enum, default_value_t = Method::Analytic)]
    method: Method,
    /// Sine sweep: road height amplitude, m.
    #[arg(long, value_name = "M", default_value_t = 0.01)]
    amplitude: f64,
    /// Sine sweep: time left for the transient before the fit, s (default max(5 s, 5 periods)).
    #[arg(long, value_name = "S")]
    settle: Option<f64>,
    /// Sine sweep: worker threads (default: one per core). Results are identical for any number.
    #[arg(long, value_name = "N", default_value_t = 0)]
    jobs: usize,
}

/// How `susp frf` computes the response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// G(jω) of the linearised loop.
    Analytic,
    /// First harmonic of simulations on sine roads.
    SineSweep,
}

/// Exit status of a linearisation error: a model that cannot be evaluated is a failure while
/// working (1); a law that is not linear or a name that does not exist is bad usage (2).
fn fail(file: &str, e: &LinearError) -> ExitCode {
    eprintln!("error: {file}: {e}");
    match e {
        LinearError::Law(_) | LinearError::Pole(_) | LinearError::SweepRun(_) => ExitCode::from(1),
        _ => ExitCode::from(2),
    }
}

/// Every scenario's linear model, or the exit status of the first failure.
fn models(files: &[PathBuf], open_loop: bool) -> Result<Vec<(Scenario, LinearModel)>, ExitCode> {
    let scenarios = crate::load_all(files)?;
    let mut out = Vec::with_capacity(scenarios.len());
    for scn in scenarios {
        let file = scn.file.clone().unwrap_or_default();
        match linear::linearize(&scn, open_loop) {
            Ok(m) => out.push((scn, m)),
            Err(e) => return Err(fail(&file, &e)),
        }
    }
    Ok(out)
}

fn channels(v: &[Channel]) -> Value {
    Value::Array(
        v.iter()
            .map(|c| json!({"name": c.name, "unit": c.unit, "doc": c.doc}))
            .collect(),
    )
}

fn rows(m: &linear::DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| json!(m.row(i).iter().collect::<Vec<_>>()))
            .collect(),
    )
}

/// One document, or a list for several files.
fn print_json(items: Vec<Value>, files: usize) {
    let doc = if files == 1 && items.len() == 1 {
        items.into_iter().next().unwrap_or(Value::Null)
    } else {
        Value::Array(items)
    };
    println!(
        "{}",
        serde_json::to_string_pretty(&doc).expect("JSON of plain values")
    );
}

/// A model's law as text.
fn law_text(law: Option<&str>) -> String {
    law.map_or("the plant alone".into(), |l| format!("closed by {l}"))
}

/// A matrix with named rows and columns.
fn matrix_text(
    title: &str,
    m: &linear::DMatrix<f64>,
    rows: &[Channel],
    cols: &[Channel],
) -> String {
    let cells: Vec<Vec<String>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| numfmt::cell(m[(i, j)])).collect())
        .collect();
    let w0 = rows
        .iter()
        .map(|c| c.name.len())
        .max()
        .unwrap_or(1)
        .max(title.len());
    let widths: Vec<usize> = (0..m.ncols())
        .map(|j| {
            cells
                .iter()
                .map(|r| r[j].len())
                .chain([cols[j].name.len()])
                .max()
                .unwrap_or(1)
        })
        .collect();
    let mut out = format!("{title:<w0$}");
    for (c, w) in cols.iter().zip(&widths) {
        out += &format!("  {:>w$}", c.name);
    }
    out.push('\n');
    for (r, row) in rows.iter().zip(&cells) {
        out += &format!("{:<w0$}", r.name);
        for (v, w) in row.iter().zip(&widths) {
            out += &format!("  {v:>w$}");
        }
        out.push('\n');
    }
    out
}

/// `susp linearize`.
pub fn cmd_linearize(a: &LinearizeArgs) -> ExitCode {
    let models = match models(&a.files, a.open_loop) {
        Ok(m) => m,
        Err(code) => return code,
    };
    if a.json {
        let items = models
            .iter()
            .map(|(s, m)| {
                json!({
                    "name": s.name, "model": m.model, "law": m.law,
                    "states": channels(&m.states), "inputs": channels(&m.inputs),
                    "outputs": channels(&m.outputs), "x0": m.x0,
                    "a": rows(&m.a), "b": rows(&m.b), "c": rows(&m.c), "d": rows(&m.d),
                })
            })
            .collect();
        print_json(items, a.files.len());
        return ExitCode::SUCCESS;
    }
    for (s, m) in &models {
        let unit = |v: &[Channel]| {
            v.iter()
                .map(|c| format!("{} [{}]", c.name, c.unit))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!("{}: {} at rest, {}", s.name, m.model, law_text(m.law));
        println!("x' = A x + B u,  y = C x + D u");
        println!("states:  {}", unit(&m.states));
        println!("inputs:  {}", unit(&m.inputs));
        println!("outputs: {}\n", unit(&m.outputs));
        print!("{}", matrix_text("A", &m.a, &m.states, &m.states));
        print!("\n{}", matrix_text("B", &m.b, &m.states, &m.inputs));
        print!("\n{}", matrix_text("C", &m.c, &m.outputs, &m.states));
        print!("\n{}\n", matrix_text("D", &m.d, &m.outputs, &m.inputs));
    }
    ExitCode::SUCCESS
}

/// The frequency response of one scenario, with its model's and law's names.
fn frf_of(
    scn: &Scenario,
    a: &FrfArgs,
    freqs: &[f64],
) -> Result<(&'static str, Option<&'static str>, Frf), LinearError> {
    let outputs: Vec<&str> = a.outputs.iter().map(String::as_str).collect();
    if a.method == Method::SineSweep {
        let opts = linear::SweepOptions {
            amplitude: a.amplitude,
            settle: a.settle,
            jobs: a.jobs,
        };
        let r = linear::sine_sweep(scn, &a.input, &outputs, freqs, &opts)?;
        return Ok((scn.vehicle.model.name(), Some(scn.controller.name()), r));
    }
    let m = linear::linearize(scn, a.open_loop)?;
    let r = linear::frequency_response(&m, &a.input, &outputs, freqs)?;
    Ok((m.model, m.law, r))
}

/// `susp frf`.
pub fn cmd_frf(a: &FrfArgs) -> ExitCode {
    let g = &a.freqs;
    let freqs = match linear::freq_grid(g.start, g.stop, g.n, a.log) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: --freqs: {e}");
            return ExitCode::from(2);
        }
    };
    if a.open_loop && a.method == Method::SineSweep {
        eprintln!("error: --open-loop is for the analytic method: a sine sweep runs the scenario");
        return ExitCode::from(2);
    }
    if let Err(e) = crate::guard::check_jobs(a.jobs) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let scenarios = match crate::load_all(&a.files) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let mut results = Vec::with_capacity(scenarios.len());
    for s in &scenarios {
        match frf_of(s, a, &freqs) {
            Ok((model, law, r)) => results.push((s, model, law, r)),
            Err(e) => return fail(s.file.as_deref().unwrap_or(""), &e),
        }
    }
    if a.json {
        let items = results
            .iter()
            .map(|(s, model, law, r)| {
                let outs: Vec<Value> = (0..r.outputs.len())
                    .map(|o| {
                        json!({
                            "name": r.outputs[o].name, "unit": r.outputs[o].unit,
                            "gain": r.gain(o), "phase_deg": r.phase_deg(o),
                            "wk_weighted_gain": r.weighted_gain(o),
                        })
                    })
                    .collect();
                json!({
                    "name": s.name, "model": model, "law": law,
                    "input": {"name": r.input.name, "unit": r.input.unit},
                    "freqs": r.freqs, "outputs": outs,
                })
            })
            .collect();
        print_json(items, a.files.len());
        return ExitCode::SUCCESS;
    }
    if a.csv {
        println!("scenario,output,unit,input,input_unit,freq_hz,gain,phase_deg,wk_weighted_gain");
    }
    for (s, model, law, r) in &results {
        if !a.csv {
            println!(
                "{}: {}, {}; per {} [{}]",
                s.name,
                model,
                law_text(*law),
                r.input.name,
                r.input.unit
            );
        }
        for o in 0..r.outputs.len() {
            let (gain, phase, wk) = (r.gain(o), r.phase_deg(o), r.weighted_gain(o));
            let out = &r.outputs[o];
            if !a.csv {
                println!(
                    "  {} [{}]\n  {:>12}  {:>14}  {:>11}  {:>14}",
                    out.name, out.unit, "freq_hz", "gain", "phase_deg", "wk_gain"
                );
            }
            for k in 0..r.freqs.len() {
                let w = wk.as_ref().map(|w| w[k]);
                if a.csv {
                    println!(
                        "{},{},{},{},{},{},{},{},{}",
                        s.name,
                        out.name,
                        out.unit,
                        r.input.name,
                        r.input.unit,
                        r.freqs[k],
                        gain[k],
                        phase[k],
                        w.map_or(String::new(), |w| w.to_string())
                    );
                } else {
                    println!(
                        "  {:>12}  {:>14}  {:>11}  {:>14}",
                        numfmt::cell(r.freqs[k]),
                        numfmt::cell(gain[k]),
                        format!("{:.2}", phase[k]),
                        w.map_or("-".into(), numfmt::cell)
                    );
                }
            }
        }
    }
    ExitCode::SUCCESS
}
