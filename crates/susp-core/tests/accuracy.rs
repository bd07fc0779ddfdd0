//! Accuracy, not only stability.
//!
//! `dt = 0.04 s` passes the RK4 stability check on the quarter car and gives body-acceleration
//! metrics tens of percent off. An RK4 step with fewer than 10 steps per period of the plant's
//! fastest mode or of the road's highest frequency is now a warning (`Scenario::warnings`, in the
//! run's `/log`), and with `[sim] accuracy = "strict"` a located error at `sim.dt`. The threshold
//! is checked against converged results here, and no shipped scenario triggers it.

use std::path::{Path, PathBuf};

use crate::common::{parse, root};
use susp_core::SimError;
use susp_core::engine::{self, Hooks, Layout, Recorder};
use susp_core::metrics::MetricSet;
use susp_core::scenario::{Runs, Scenario};

const ISO: &str = "scenarios/examples/iso8608-class-c-20ms.toml";

/// The shipped scenario `file` with `[sim]` lines replaced (`key = value` per line).
fn edited(file: &str, sim: &[(&str, &str)]) -> String {
    let text = std::fs::read_to_string(root().join(file)).expect("shipped scenario");
    let mut out = String::new();
    let mut in_sim = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_sim = line.trim() == "[sim]";
            out.push_str(line);
            out.push('\n');
            if in_sim {
                for (k, v) in sim {
                    out.push_str(&format!("{k} = {v}\n"));
                }
            }
            continue;
        }
        let key = line.split('=').next().unwrap_or("").trim();
        if in_sim && sim.iter().any(|(k, _)| *k == key) {
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn wk_rms(scn: &Scenario) -> f64 {
    let m = engine::run(scn, &mut [], &mut Hooks::default()).expect("runs");
    m.get("sprung_accel_wk_rms").expect("metric").as_f64()
}

#[test]
fn a_step_stable_but_coarse_for_the_fastest_mode_warns() {
    let coarse = parse(&edited(ISO, &[("dt", "0.04"), ("log_rate", "25.0")]));
    let w = coarse.config.warnings().join("\n");
    assert!(w.contains("fastest mode"), "{w}");
    assert!(w.contains("steps per period"), "{w}");
    assert!(w.contains("use dt ≤"), "{w}");
    // The warning is about a real error: tens of percent on the W_k-weighted acceleration
    // (dt = 1e-3 agrees with 1e-4 to 4 digits).
    let converged = wk_rms(&parse(&edited(ISO, &[("dt", "1e-3")])));
    let err = (wk_rms(&coarse) / converged - 1.0).abs();
    assert!(err > 0.2, "dt = 0.04: {:.1} % off", 100.0 * err);
}

#[test]
fn the_threshold_step_is_accurate() {
    // 10 steps per period of the fastest mode (58.8 rad/s) allow dt ≤ 1.07e-2 s: 0.01 s runs
    // without a warning and within 0.5 % of the converged value (the road's 56.6 Hz top line
    // is what the next test warns about).
    let text = edited(ISO, &[("dt", "0.01"), ("log_rate", "100.0")]);
    let scn = parse(&text);
    assert!(
        !scn.config
            .warnings()
            .iter()
            .any(|w| w.contains("fastest mode")),
        "{:?}",
        scn.config.warnings()
    );
    let converged = wk_rms(&parse(&edited(ISO, &[("dt", "1e-3")])));
    let err = (wk_rms(&scn) / converged - 1.0).abs();
    assert!(err < 5e-3, "dt = 0.01: {:.2} % off", 100.0 * err);
}

#[test]
fn a_road_faster_than_the_step_warns() {
    let base = "name = \"t\"\n[sim]\nduration = 1.0\ndt = 1e-3\n[vehicle]\nmodel = \"quarter-car\"\n[road]\n";
    let cases = [
        (
            "kind = \"sine\"\namplitude = 0.01\nfrequency = 200.0",
            "sine frequency",
        ),
        (
            "kind = \"bump\"\nheight = 0.01\nduration = 0.005",
            "bump duration",
        ),
        (
            "kind = \"iso8608\"\nclass = \"C\"\nspeed = 100.0\nn_max = 10.0",
            "n_max · speed",
        ),
        (
            "kind = \"iso8608\"\nclass = \"C\"\nspeed = 20.0\nmethod = \"filtered-noise\"",
            "Nyquist",
        ),
    ];
    for (road, what) in cases {
        let scn = parse(&format!("{base}{road}\n"));
        let w = scn.config.warnings().join("\n");
        assert!(
            w.contains("road's highest frequency") && w.contains(what),
            "{road}: {w}"
        );
    }
    // The same sine at 20 Hz has 50 steps per period.
    let ok = parse(&format!(
        "{base}kind = \"sine\"\namplitude = 0.01\nfrequency = 20.0\n"
    ));
    assert!(
        ok.config.warnings().is_empty(),
        "{:?}",
        ok.config.warnings()
    );
}

#[test]
fn strict_accuracy_is_a_located_error() {
    let text = edited(
        ISO,
        &[
            ("dt", "0.04"),
            ("log_rate", "25.0"),
            ("accuracy", "\"strict\""),
        ],
    );
    let e = Scenario::parse(&text, Some("t.toml")).expect_err("strict");
    assert_eq!(e.key, "sim.dt", "{e}");
    assert!(e.line > 0, "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("steps per period") && msg.contains("strict"),
        "{msg}"
    );
    // "warn" (the default) runs.
    parse(&edited(
        ISO,
        &[
            ("dt", "0.04"),
            ("log_rate", "25.0"),
            ("accuracy", "\"warn\""),
        ],
    ));
}

#[test]
fn dopri5_is_not_held_to_the_rk4_rule() {
    let scn = parse(&edited(
        ISO,
        &[
            ("dt", "0.04"),
            ("log_rate", "25.0"),
            ("method", "\"dopri5\""),
            ("accuracy", "\"strict\""),
        ],
    ));
    assert!(
        scn.config.warnings().is_empty(),
        "{:?}",
        scn.config.warnings()
    );
}

/// Keeps the warnings a run hands its recorders.
#[derive(Default)]
struct Warnings(Vec<(f64, String)>);

impl Recorder for Warnings {
    fn begin(&mut self, _layout: &Layout) -> std::io::Result<()> {
        Ok(())
    }
    fn record(&mut self, _t: f64, _p: &[f64], _r: &[f64], _c: &[f64]) -> std::io::Result<()> {
        Ok(())
    }
    fn warn(&mut self, t: f64, message: &str) -> std::io::Result<()> {
        self.0.push((t, message.into()));
        Ok(())
    }
    fn end(&mut self, _t: f64, _outcome: Result<&MetricSet, &SimError>) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn the_warnings_open_the_runs_log() {
    let scn = parse(&edited(ISO, &[("dt", "0.04"), ("log_rate", "25.0")]));
    assert!(!scn.config.warnings().is_empty());
    let mut rec = Warnings::default();
    engine::run(&scn, &mut [&mut rec], &mut Hooks::default()).expect("runs");
    let logged: Vec<&String> = rec.0.iter().map(|(_, m)| m).collect();
    assert_eq!(logged, scn.config.warnings().iter().collect::<Vec<_>>());
    assert!(rec.0.iter().all(|(t, _)| *t == 0.0));
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("dir").flatten() {
        let p = e.path();
        if p.is_dir() {
            toml_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "toml") {
            out.push(p);
        }
    }
}

#[test]
fn no_shipped_scenario_is_warned_about() {
    let mut files = Vec::new();
    toml_files(&root().join("scenarios"), &mut files);
    assert!(files.len() > 50, "found {} scenarios", files.len());
    // A file with [[variant]]s is one run per variant: each is checked.
    let runs = files
        .iter()
        .flat_map(|f| Scenario::load(f, Runs::All).unwrap_or_else(|e| panic!("{e}")));
    for scn in runs {
        let f = PathBuf::from(scn.file.clone().unwrap_or_default());
        assert!(
            scn.config.warnings().is_empty(),
            "{}: {:?}",
            f.display(),
            scn.config.warnings()
        );
    }
}
