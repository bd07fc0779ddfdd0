//! Finite roads and accuracy warnings through the `susp` binary: exit codes and messages.
//!
//! * A filtered-noise grid too fine for the run is refused by `check` and `run` with exit 2,
//!   naming `road.dx` and the bound (it used to pass `check`, and `run --json` printed `null`
//!   metrics or never finished).
//! * A step that is stable but coarse for accuracy is a warning on stderr (exit 0, metrics
//!   printed); with `[sim] accuracy = "strict"` it is a located error, exit 2.

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

const SUSP: &str = env!("CARGO_BIN_EXE_susp");

/// A fresh directory per test (removed when the test passes).
struct TmpDir(PathBuf);

impl Drop for TmpDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn tmp() -> TmpDir {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "susp-reliability-num-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    TmpDir(d)
}

fn susp(dir: &TmpDir, args: &[&str]) -> Output {
    Command::new(SUSP)
        .args(args)
        .current_dir(&dir.0)
        .output()
        .expect("run susp")
}

fn write(dir: &TmpDir, name: &str, text: &str) -> String {
    std::fs::write(dir.0.join(name), text).expect("write scenario");
    name.to_owned()
}

fn noise(dx: &str) -> String {
    format!(
        "name = \"noise\"\n[sim]\nduration = 10.0\ndt = 1e-3\n[vehicle]\nmodel = \"quarter-car\"\n\
         [road]\nkind = \"iso8608\"\nclass = \"C\"\nspeed = 20.0\nmethod = \"filtered-noise\"\ndx = {dx}\n"
    )
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_vanishing_noise_grid_exits_2_for_check_and_run() {
    let d = tmp();
    for dx in ["1e-300", "1e-9"] {
        let f = write(&d, "noise.toml", &noise(dx));
        let check = susp(&d, &["check", &f]);
        assert_eq!(
            check.status.code(),
            Some(2),
            "check dx = {dx}: {}",
            stderr(&check)
        );
        let err = stderr(&check);
        assert!(
            err.contains("noise.toml:") && err.contains("road.dx") && err.contains("at most"),
            "{err}"
        );
        let run = susp(&d, &["run", "--json", "--no-log", &f]);
        assert_eq!(
            run.status.code(),
            Some(2),
            "run dx = {dx}: {}",
            stderr(&run)
        );
        let out = String::from_utf8_lossy(&run.stdout);
        assert!(!out.contains("null"), "no null metrics: {out}");
    }
}

fn coarse(accuracy: Option<&str>) -> String {
    let acc = accuracy.map_or(String::new(), |a| format!("accuracy = \"{a}\"\n"));
    format!(
        "name = \"coarse\"\n[sim]\nduration = 10.0\ndt = 0.04\nlog_rate = 25.0\n{acc}\
         [vehicle]\nmodel = \"quarter-car\"\n[road]\nkind = \"sine\"\namplitude = 0.0254\nfrequency = 1.0\n"
    )
}

#[test]
fn a_coarse_step_is_a_warning_on_stderr() {
    let d = tmp();
    let f = write(&d, "coarse.toml", &coarse(None));
    let check = susp(&d, &["check", &f]);
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
    let err = stderr(&check);
    assert!(
        err.contains("warning: coarse.toml:") && err.contains("steps per period"),
        "{err}"
    );
    let run = susp(&d, &["run", "--json", "--no-log", &f]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(stderr(&run).contains("steps per period"));
    let out: serde_json::Value = serde_json::from_slice(&run.stdout).expect("json");
    assert!(out["metrics"]["sprung_accel_wk_rms"].is_f64(), "{out}");
}

#[test]
fn strict_accuracy_exits_2_at_sim_dt() {
    let d = tmp();
    let f = write(&d, "coarse.toml", &coarse(Some("strict")));
    for args in [vec!["check", &f], vec!["run", "--no-log", &f]] {
        let o = susp(&d, &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains("coarse.toml:4:") && err.contains("sim.dt") && err.contains("strict"),
            "{err}"
        );
    }
}
