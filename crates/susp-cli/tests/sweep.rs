//! `susp run` on a study: the same JSON for any `--jobs`, the CSV and per-sample logs, the
//! nominal log, and usage errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const STUDY: &str = r#"
name = "cli-study"
[sim]
duration = 0.5
dt = 1e-3
[vehicle]
model = "quarter-car"
preset = "alleyne-hedrick"
[road]
kind = "sine"
amplitude = 0.01
frequency = 1.5
[controller]
kind = "skyhook"
[perturbation]
sampling = "monte-carlo"
samples = 12
seed = 9
ms = { rel = 0.3 }
kt = { dist = "normal", rel_std = 0.1 }
"#;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("susp-cli-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn susp(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_susp"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

#[test]
fn json_is_the_same_for_any_number_of_jobs() {
    let d = dir("jobs");
    std::fs::write(d.join("s.toml"), STUDY).unwrap();
    let run = |jobs: &str| {
        let o = susp(&d, &["run", "s.toml", "--json", "--no-log", "--jobs", jobs]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let one = run("1");
    assert_eq!(one, run("2"));
    assert_eq!(one["samples"].as_array().unwrap().len(), 12);
    assert_eq!(one["completed"], 12);
    let st = &one["statistics"]["sprung_accel_rms"];
    assert!(st["min"].as_f64() <= st["p50"].as_f64() && st["p50"].as_f64() <= st["max"].as_f64());
}

#[test]
fn csv_logs_and_the_table() {
    let d = dir("files");
    std::fs::write(d.join("s.toml"), STUDY).unwrap();
    let o = susp(
        &d,
        &[
            "run",
            "s.toml",
            "--samples-csv",
            "samples.csv",
            "--log-samples",
            "logs",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(
        table.contains("monte-carlo study, 12 of 12 samples, 0 failed"),
        "{table}"
    );
    assert!(table.contains("p95") && table.contains("worst case: max sprung_accel_rms"));
    let csv = std::fs::read_to_string(d.join("samples.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 13);
    assert!(lines[0].starts_with("index,road_seed,status,ms,kt,sprung_accel_rms"));
    assert!(lines[1].starts_with("0,,ok,"));
    // The nominal run is logged as a single run would be; one log per sample on request.
    assert!(d.join("cli-study.mcap").is_file());
    assert!(d.join("logs/cli-study-000011.mcap").is_file());
    assert_eq!(std::fs::read_dir(d.join("logs")).unwrap().count(), 12);
}

/// A study of a choice key names its options: the table, the CSV and the JSON.
#[test]
fn a_choice_key_is_named_by_its_options() {
    let d = dir("choice");
    let text = STUDY
        .replace(
            "kind = \"sine\"\namplitude = 0.01\nfrequency = 1.5",
            "kind = \"iso8608\"\nclass = \"C\"\nspeed = 20.0",
        )
        .replace(
            "sampling = \"monte-carlo\"\nsamples = 12\nseed = 9\nms = { rel = 0.3 }\nkt = { dist = \"normal\", rel_std = 0.1 }",
            "sampling = \"grid\"\nroad.class = { values = [\"B\", \"E\"] }",
        );
    std::fs::write(d.join("s.toml"), text).unwrap();
    let o = susp(&d, &["run", "s.toml", "--no-log", "--samples-csv", "x.csv"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(
        table.contains("road.class in {\"B\", \"E\"} (nominal \"C\")")
            && table.contains("at sample 1 (road.class = \"E\")"),
        "{table}"
    );
    let csv = std::fs::read_to_string(d.join("x.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(
        rows[0].starts_with("index,road_seed,status,road.class,"),
        "{csv}"
    );
    assert!(
        rows[1].starts_with("0,,ok,B,") && rows[2].starts_with("1,,ok,E,"),
        "{csv}"
    );
    let o = susp(&d, &["run", "s.toml", "--no-log", "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(doc["samples"][1]["parameters"]["road.class"], "E");
    assert_eq!(doc["worst"]["parameters"]["road.class"], "E");
}

#[test]
fn a_study_runs_on_its_own() {
    let d = dir("usage");
    std::fs::write(d.join("s.toml"), STUDY).unwrap();
    std::fs::write(
        d.join("plain.toml"),
        STUDY.split("[perturbation]").next().unwrap(),
    )
    .unwrap();
    let o = susp(&d, &["run", "s.toml", "plain.toml", "--no-log"]);
    assert_eq!(o.status.code(), Some(2));
    let o = susp(
        &d,
        &["run", "plain.toml", "--no-log", "--samples-csv", "x.csv"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("[perturbation]"));
}
