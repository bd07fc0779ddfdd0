//! Parameter studies from Python: the Rust side of `susp.sweep` (python/susp/_sweep.py).
//!
//! Three private functions: `_sweep_run` runs a whole study on the Rust thread pool;
//! `_sweep_chunk` runs a range of sample indices and returns plain, picklable Python data, the
//! unit of work an executor (Dask, Ray, a process pool) ships to workers; `_sweep_collect` folds
//! those results, in index order, through the same `Summary` as `_sweep_run`. A study is
//! identified by its scenario TOML text, so a chunk is a function of (text, start, stop) alone.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use susp_core::engine::sweep::{self, SampleResult, Summary, SweepOptions};
use susp_core::scenario::{Perturbation, Scenario, StudyValue};

use susp_core::engine::Hooks;
use susp_core::engine::external::run_external;

use crate::external::PyLaw;
use crate::{guard, json_to_py, load_variant, scenario_err, signal_check};

/// How often a study on the Rust pool looks for Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

fn parse(py: Python<'_>, text: &str, file: Option<&str>) -> PyResult<Scenario> {
    let scn = guard(|| Scenario::parse(text, file))?.map_err(|e| scenario_err(py, &e))?;
    if scn.perturbation.is_none() {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "the scenario has no [perturbation] table: use susp.run for a single run",
        ));
    }
    Ok(scn)
}

fn nominal(py: Python<'_>, scn: &Scenario) -> PyResult<susp_core::metrics::MetricSet> {
    py.detach(|| guard(|| sweep::nominal_metrics(scn)))?
        .map_err(|e| crate::exc::SimulationError::new_err(format!("nominal run: {e}")))
}

/// The study's nominal run with the Python `controller` closing the loop.
fn nominal_with(
    py: Python<'_>,
    scn: &Scenario,
    controller: &Py<PyAny>,
) -> PyResult<susp_core::metrics::MetricSet> {
    let base = scn.nominal().map_err(|e| scenario_err(py, &e))?;
    run_with(py, &base, controller)?
        .map_err(|e| crate::exc::SimulationError::new_err(format!("nominal run: {e}")))
}

/// One run of `scn` with the Python `controller` (Ctrl-C honoured): its metrics or why it
/// stopped; the controller's own exception is raised.
fn run_with(
    py: Python<'_>,
    scn: &Scenario,
    controller: &Py<PyAny>,
) -> PyResult<Result<susp_core::metrics::MetricSet, String>> {
    let mut law = PyLaw::new(controller.clone_ref(py));
    let mut interrupt: Option<PyErr> = None;
    let outcome = py.detach(|| {
        guard(|| {
            let mut check = signal_check(&mut interrupt, None);
            let mut hooks = Hooks {
                progress: Some(&mut check),
            };
            run_external(scn, &mut law, &mut [], &mut hooks)
        })
    })?;
    if let Some(e) = law.error.take().or(interrupt) {
        return Err(e);
    }
    Ok(outcome.map_err(|e| e.to_string()))
}

/// `(text, file, total, name)`: the study's TOML text (of a composed file or a variant: the
/// merged, self-contained document), file name, number of samples and scenario name.
#[pyfunction]
#[pyo3(signature = (scenario, variant = None))]
fn _sweep_plan(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    variant: Option<&str>,
) -> PyResult<(String, Option<String>, usize, String)> {
    let scn = load_variant(py, scenario, variant)?;
    let total = match &scn.perturbation {
        Some(p) => p.len(),
        None => {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "the scenario has no [perturbation] table: use susp.run for a single run",
            ));
        }
    };
    Ok((scn.source, scn.file, total, scn.name))
}

/// The whole study on `jobs` Rust threads (0: one per core): the report as a dict. `progress`
/// (a reporter of `susp/_progress.py`) is called with the fraction of samples done every
/// [`POLL`] from this thread, never from the workers.
#[pyfunction]
#[pyo3(signature = (text, file, jobs = 0, progress = None))]
fn _sweep_run<'py>(
    py: Python<'py>,
    text: &str,
    file: Option<&str>,
    jobs: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let scn = parse(py, text, file)?;
    let nominal = nominal(py, &scn)?;
    let total = scn.perturbation.as_ref().map_or(1, |p| p.len()).max(1);
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    // Workers report out of order: the largest count is the progress.
    let count = |n: usize| {
        done.fetch_max(n, Ordering::Relaxed);
    };
    let opts = SweepOptions {
        jobs,
        keep_samples: true,
        cancel: Some(&cancel),
        progress: progress.as_ref().map(|_| &count as &(dyn Fn(usize) + Sync)),
        ..SweepOptions::default()
    };
    // The study runs without the GIL; this thread wakes every POLL to look for Ctrl-C and to
    // report progress (an exception of the reporter stops the study like Ctrl-C).
    let (report, interrupted) = py.detach(|| {
        std::thread::scope(|s| {
            let h = s.spawn(|| guard(|| sweep::sweep(&scn, &nominal, &opts)));
            let mut interrupted = None;
            while !h.is_finished() {
                std::thread::sleep(POLL);
                if interrupted.is_some() {
                    continue;
                }
                let fraction = done.load(Ordering::Relaxed) as f64 / total as f64;
                let checked = Python::attach(|py| {
                    py.check_signals()?;
                    match &progress {
                        Some(p) => p.call1(py, (fraction,)).map(drop),
                        None => Ok(()),
                    }
                });
                if let Err(e) = checked {
                    cancel.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
            (h.join().expect("guarded"), interrupted)
        })
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    let report = report?.map_err(pyo3::exceptions::PyRuntimeError::new_err)?;
    json_to_py(py, &report.to_json())
}

/// Samples `start..stop`: a list of `(index, values, road_seed, metrics, error)` with `values`
/// the parameter values, `metrics` a dict (None when the sample failed) and `error` a string
/// (None when it ran). With `controller` (a Python law, see `susp.run`) the samples run one
/// after another on this thread with it in place of the scenario's kind.
#[pyfunction]
#[pyo3(signature = (text, file, start, stop, jobs = 1, controller = None))]
fn _sweep_chunk<'py>(
    py: Python<'py>,
    text: &str,
    file: Option<&str>,
    start: usize,
    stop: usize,
    jobs: usize,
    controller: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let scn = parse(py, text, file)?;
    let raw = match &controller {
        None => py
            .detach(|| guard(|| sweep::run_chunk(&scn, start..stop.max(start), jobs)))?
            .map_err(pyo3::exceptions::PyValueError::new_err)?,
        Some(c) => {
            let mut raw = Vec::new();
            let study = scn.study().map_err(|e| scenario_err(py, &e))?;
            for i in start..stop.max(start) {
                let (sample, s) = study.sample(i).map_err(|e| scenario_err(py, &e))?;
                raw.push((sample, run_with(py, &s, c)?));
            }
            raw
        }
    };
    let out = PyList::empty(py);
    for (s, outcome) in raw {
        let (metrics, error) = match outcome {
            Ok(m) => {
                let d = PyDict::new(py);
                for x in m.as_slice() {
                    d.set_item(x.name, x.value.as_f64())?;
                }
                (d.into_any(), py.None().into_bound(py))
            }
            Err(e) => (py.None().into_bound(py), e.into_pyobject(py)?.into_any()),
        };
        let item = PyTuple::new(
            py,
            [
                s.index.into_pyobject(py)?.into_any(),
                values_py(py, &s.values)?.into_any(),
                s.road_seed.into_pyobject(py)?.into_any(),
                metrics,
                error,
            ],
        )?;
        out.append(item)?;
    }
    Ok(out)
}

/// A sample's parameter values as Python data: a float per numeric key, a str per choice key.
fn values_py<'py>(py: Python<'py>, values: &[StudyValue]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for v in values {
        match v {
            StudyValue::Number(x) => out.append(x)?,
            StudyValue::Choice(o) => out.append(o)?,
        }
    }
    Ok(out)
}

/// The parameter values of a chunk's sample (see [`values_py`]) back as the study's: an option
/// of a choice key is one of the options its entry lists.
fn values_of(p: &Perturbation, list: &Bound<'_, PyAny>) -> PyResult<Vec<StudyValue>> {
    let items: Vec<Bound<'_, PyAny>> = list.extract()?;
    if items.len() != p.params.len() {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{} parameter values for a study of {}",
            items.len(),
            p.params.len()
        )));
    }
    p.params
        .iter()
        .zip(items)
        .map(|(r, v)| match &r.choice {
            None => Ok(StudyValue::Number(v.extract()?)),
            Some(c) => {
                let s: String = v.extract()?;
                c.options
                    .iter()
                    .find(|o| **o == s)
                    .map(|o| StudyValue::Choice(o))
                    .ok_or_else(|| {
                        pyo3::exceptions::PyValueError::new_err(format!(
                            "\"{s}\" is not an option {} studies ({})",
                            r.name,
                            c.options.join(", ")
                        ))
                    })
            }
        })
        .collect()
}

/// One sample as a chunk returns it: index, parameter values, road seed, metrics or error.
type ChunkItem = (
    usize,
    Vec<StudyValue>,
    Option<u64>,
    Option<Vec<(String, f64)>>,
    Option<String>,
);

/// The report (a dict) of a study from its chunks' results, concatenated in index order; the
/// nominal run with `controller` when the samples ran with it.
#[pyfunction]
#[pyo3(signature = (text, file, results, controller = None))]
fn _sweep_collect<'py>(
    py: Python<'py>,
    text: &str,
    file: Option<&str>,
    results: &Bound<'py, PyList>,
    controller: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let scn = parse(py, text, file)?;
    let nominal = match &controller {
        Some(c) => nominal_with(py, &scn, c)?,
        None => nominal(py, &scn)?,
    };
    let mut summary = Summary::new(&scn, &nominal, true);
    let study = scn.perturbation.as_ref().expect("parse checked it");
    for item in results.iter() {
        let (index, values, road_seed, metrics, error): ChunkItem = {
            let t = item.cast::<PyTuple>()?;
            let metrics = t.get_item(3)?;
            let metrics = if metrics.is_none() {
                None
            } else {
                let d = metrics.cast::<PyDict>()?;
                Some(
                    d.iter()
                        .map(|(k, v)| Ok((k.extract::<String>()?, v.extract::<f64>()?)))
                        .collect::<PyResult<Vec<_>>>()?,
                )
            };
            (
                t.get_item(0)?.extract()?,
                values_of(study, &t.get_item(1)?)?,
                t.get_item(2)?.extract()?,
                metrics,
                t.get_item(4)?.extract()?,
            )
        };
        let outcome = match (metrics, error) {
            (Some(m), _) => Ok(summary.align(&m)),
            (None, e) => Err(e.unwrap_or_else(|| "failed".into())),
        };
        summary
            .push(SampleResult {
                index,
                values,
                road_seed,
                outcome,
            })
            .map_err(pyo3::exceptions::PyValueError::new_err)?;
    }
    let report = summary.finish(false);
    if report.completed != report.total {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{} sample results for a study of {}",
            report.completed, report.total
        )));
    }
    json_to_py(py, &report.to_json())
}

/// Adds the study functions to the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep_run, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep_collect, m)?)?;
    Ok(())
}
