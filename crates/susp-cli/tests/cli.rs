//! The `susp` binary end to end: output, log placement, exit codes, `check` and `list`, and the
//! scenario documentation that must cover every key of the catalogue.
//!
//! Every test runs the binary in its own fresh directory under the system temp dir.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod common;
use common::{code, files_in, text, tmpdir};

/// The metric names of the issue: the public interface of `susp run --json`.
const METRIC_NAMES: [&str; 14] = [
    "sprung_accel_rms",
    "sprung_accel_peak",
    "sprung_accel_wk_rms",
    "vdv",
    "mtvv",
    "crest_factor",
    "susp_travel_rms",
    "susp_travel_peak",
    "travel_limit_exceeded",
    "tyre_deflection_rms",
    "tyre_load_ratio_rms",
    "actuator_force_rms",
    "actuator_force_peak",
    "control_energy",
];
// What the parser accepts: the catalogue must list exactly these.
use susp_core::scenario::registry::CONTROLLER_KINDS as CONTROLLERS;
use susp_core::scenario::{MODEL_NAMES as MODELS, PRESET_NAMES as PRESETS, ROAD_KINDS as ROADS};

fn sorted(v: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = v.iter().map(|s| s.to_string()).collect();
    v.sort();
    v
}

fn shipped(rel: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(rel);
    assert!(p.is_file(), "{} missing", p.display());
    p
}

fn susp(dir: &Path, args: &[&str]) -> Output {
    common::susp_in(dir, args)
}
/// Expands `{a,b}` alternatives and `[x]` optional parts of a file pattern.
fn expand_pattern(p: &str) -> Vec<String> {
    let open = p.find(['{', '[']);
    let Some(i) = open else {
        return vec![p.to_owned()];
    };
    let close = if &p[i..=i] == "{" { '}' } else { ']' };
    let j = i + p[i..].find(close).expect("balanced pattern");
    let (head, inner, tail) = (&p[..i], &p[i + 1..j], &p[j + 1..]);
    let options: Vec<&str> = if close == '}' {
        inner.split(',').collect()
    } else {
        vec![inner, ""]
    };
    options
        .iter()
        .flat_map(|o| expand_pattern(&format!("{head}{o}{tail}")))
        .collect()
}

#[test]
fn patterns_expand() {
    let mut v = expand_pattern("a/{b,c}-d[-e].toml");
    v.sort();
    assert_eq!(
        v,
        ["a/b-d-e.toml", "a/b-d.toml", "a/c-d-e.toml", "a/c-d.toml"]
    );
}

fn is_mcap(p: &Path) -> bool {
    let b = std::fs::read(p).unwrap_or_default();
    b.len() > 16 && b.starts_with(b"\x89MCAP0\r\n") && b.ends_with(b"\x89MCAP0\r\n")
}

/// Writes a scenario into `dir`.
fn write(dir: &Path, file: &str, body: &str) -> PathBuf {
    let p = dir.join(file);
    std::fs::write(&p, body).unwrap();
    p
}

/// A short linear-car scenario.
fn short(name: &str, controller: &str) -> String {
    format!(
        r#"name = "{name}"
[sim]
duration = 1.0
dt = 1e-3
log_rate = 100.0
[vehicle]
model = "quarter-car"
[road]
kind = "sine"
amplitude = 0.01
frequency = 2.0
[controller]
{controller}
[limits]
travel = 0.08
"#
    )
}

/// Diverges: the Lyapunov law of Hashemipour et al. 2014 on a plant whose body is 100 kg lighter
/// and whose tyre is 40 % softer than the law's model, with an unlimited spool: the model-
/// acceleration feedback makes the loop unstable and the state grows past f64 at t ≈ 0.95 s
/// (with the paper's bilateral tyre).
const BLOWUP: &str = include_str!("../../../tests/fixtures/blowup.toml");

#[test]
fn run_prints_a_table_and_writes_the_log_in_the_current_dir() {
    let d = tmpdir("run");
    let f = shipped("examples/bump-passive.toml");
    let o = susp(&d, &[f.to_str().unwrap()]);
    code(&o, 2); // no subcommand: bad usage
    let o = susp(&d, &["run", f.to_str().unwrap()]);
    code(&o, 0);
    let out = text(&o.stdout);
    let header = out.lines().next().unwrap();
    assert!(
        header.starts_with("metric") && header.contains("bump-passive"),
        "{out}"
    );
    for m in METRIC_NAMES {
        let row = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(m))
            .unwrap_or_else(|| panic!("no row {m}:\n{out}"));
        let cell = row.split_whitespace().nth(1).unwrap();
        assert!(
            cell.parse::<f64>().is_ok() || cell == "false" || cell == "true",
            "{row}"
        );
    }
    assert!(
        out.contains("m/s^1.75") && out.contains("N^2 s"),
        "units column: {out}"
    );
    assert_eq!(files_in(&d), ["bump-passive.mcap"]);
    assert!(is_mcap(&d.join("bump-passive.mcap")));
    assert!(text(&o.stderr).contains("log written to bump-passive.mcap"));
}

#[test]
fn json_output_has_the_metric_names() {
    let d = tmpdir("json");
    let f = shipped("alleyne-hedrick/skyhook-sine-1hz.toml");
    let o = susp(&d, &["run", "--json", "--no-log", f.to_str().unwrap()]);
    code(&o, 0);
    let v: Value = serde_json::from_str(&text(&o.stdout)).expect("stdout is JSON");
    assert_eq!(v["name"], "ah-skyhook-sine-1hz");
    let m = v["metrics"].as_object().expect("metrics object");
    for name in METRIC_NAMES {
        let x = &m[name];
        if name == "travel_limit_exceeded" {
            assert_eq!(x, &Value::Bool(false), "1-inch sine stays inside ±8 cm");
        } else {
            assert!(x.as_f64().is_some_and(f64::is_finite), "{name} = {x}");
        }
    }
    // Sky-hook force is on: the actuator metrics are not zero.
    assert!(m["actuator_force_rms"].as_f64().unwrap() > 1.0);
    assert!(m["control_energy"].as_f64().unwrap() > 0.0);
}

#[test]
fn several_files_give_columns_and_a_json_list() {
    let d = tmpdir("several");
    let a = shipped("alleyne-hedrick/passive-sine-1hz.toml");
    let b = shipped("alleyne-hedrick/skyhook-sine-1hz.toml");
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let o = susp(&d, &["run", "--no-log", a, b]);
    code(&o, 0);
    let out = text(&o.stdout);
    let cols: Vec<&str> = out.lines().next().unwrap().split_whitespace().collect();
    assert_eq!(
        cols,
        [
            "metric",
            "ah-passive-sine-1hz",
            "ah-skyhook-sine-1hz",
            "unit"
        ]
    );
    let row: Vec<&str> = out
        .lines()
        .find(|l| l.starts_with("sprung_accel_rms "))
        .unwrap()
        .split_whitespace()
        .collect();
    let (passive, skyhook): (f64, f64) = (row[1].parse().unwrap(), row[2].parse().unwrap());
    assert!(skyhook < 0.5 * passive, "{row:?}");

    let o = susp(&d, &["run", "--no-log", "--json", a, b]);
    code(&o, 0);
    let v: Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    let list = v.as_array().expect("a list for several files");
    assert_eq!(list.len(), 2);
    assert_eq!(list[0]["name"], "ah-passive-sine-1hz");
    assert_eq!(list[1]["name"], "ah-skyhook-sine-1hz");
    // The table and the JSON agree (the table rounds to 6 decimals).
    let j = list[0]["metrics"]["sprung_accel_rms"].as_f64().unwrap();
    assert!((j - passive).abs() <= 5e-7, "{j} vs {passive}");
    assert!(files_in(&d).is_empty(), "--no-log: {:?}", files_in(&d));
}

#[test]
fn output_and_out_dir() {
    let d = tmpdir("out");
    write(&d, "a.toml", &short("alpha", "kind = \"passive\""));
    write(
        &d,
        "b.toml",
        &short("beta", "kind = \"skyhook\"\nc_sky = 2000.0"),
    );

    let o = susp(&d, &["run", "-o", "logs-one.mcap", "a.toml"]);
    code(&o, 0);
    assert_eq!(files_in(&d), ["a.toml", "b.toml", "logs-one.mcap"]);
    assert!(is_mcap(&d.join("logs-one.mcap")));

    let o = susp(&d, &["run", "--out-dir", "logs/nested", "a.toml", "b.toml"]);
    code(&o, 0);
    assert_eq!(
        files_in(&d.join("logs/nested")),
        ["alpha.mcap", "beta.mcap"]
    );
    assert!(is_mcap(&d.join("logs/nested/beta.mcap")));
    assert_eq!(files_in(&d), ["a.toml", "b.toml", "logs", "logs-one.mcap"]);

    // One -o for several scenarios is bad usage.
    let o = susp(&d, &["run", "-o", "x.mcap", "a.toml", "b.toml"]);
    code(&o, 2);
    assert!(text(&o.stderr).contains("--out-dir"), "{}", text(&o.stderr));
    assert!(!d.join("x.mcap").exists());
}

#[test]
fn no_log_writes_nothing() {
    let d = tmpdir("nolog");
    let f = shipped("examples/bump-skyhook.toml");
    let o = susp(&d, &["run", "--no-log", f.to_str().unwrap()]);
    code(&o, 0);
    assert!(text(&o.stdout).contains("bump-skyhook"));
    assert!(files_in(&d).is_empty(), "{:?}", files_in(&d));
    assert!(!text(&o.stderr).contains("log written"));
}

#[test]
fn bad_scenario_exits_2_naming_file_line_column_and_key() {
    let d = tmpdir("bad");
    let body = short("typo", "kind = \"passive\"").replace("duration = 1.0", "dutation = 1.0");
    write(&d, "bad.toml", &body);
    for cmd in ["run", "check"] {
        let o = susp(&d, &[cmd, "bad.toml"]);
        code(&o, 2);
        let err = text(&o.stderr);
        assert!(err.contains("bad.toml:3:1: `sim.dutation`"), "{cmd}: {err}");
        assert!(err.contains("did you mean `duration`?"), "{cmd}: {err}");
        assert!(o.stdout.is_empty(), "{cmd}");
    }
    assert_eq!(files_in(&d), ["bad.toml"], "no log for an invalid scenario");

    // Out of range: the message gives the allowed range.
    write(
        &d,
        "mass.toml",
        &short("m", "kind = \"passive\"").replace("[road]", "ms = -3\n[road]"),
    );
    let o = susp(&d, &["run", "mass.toml"]);
    code(&o, 2);
    let err = text(&o.stderr);
    assert!(
        err.contains("mass.toml:8:6: `vehicle.ms`") && err.contains("(0, 100000] kg"),
        "{err}"
    );

    // A good and a bad file: nothing runs.
    write(&d, "good.toml", &short("good", "kind = \"passive\""));
    let o = susp(&d, &["run", "good.toml", "bad.toml"]);
    code(&o, 2);
    assert!(!d.join("good.mcap").exists());

    // A file that does not exist.
    let o = susp(&d, &["run", "missing.toml"]);
    code(&o, 2);
    assert!(text(&o.stderr).contains("missing.toml: cannot read scenario"));
}

#[test]
fn bad_usage_exits_2() {
    let d = tmpdir("usage");
    write(&d, "a.toml", &short("alpha", "kind = \"passive\""));
    for args in [
        &["run"][..],
        &["frobnicate"],
        &["run", "--bogus", "a.toml"],
        &["run", "-o", "x.mcap", "--no-log", "a.toml"],
        &["run", "--out-dir", "d", "--no-log", "a.toml"],
        &["check"],
        &["list", "extra"],
    ] {
        let o = susp(&d, args);
        code(&o, 2);
        assert!(!o.stderr.is_empty(), "{args:?}");
    }
    assert_eq!(files_in(&d), ["a.toml"]);
    let o = susp(&d, &["--help"]);
    code(&o, 0);
    let help = text(&o.stdout);
    for c in ["run", "check", "list"] {
        assert!(help.contains(c), "{help}");
    }
    let o = susp(&d, &["run", "--help"]);
    code(&o, 0);
    assert!(
        text(&o.stdout).contains("current directory"),
        "default log place documented"
    );
    let o = susp(&d, &["--version"]);
    code(&o, 0);
    assert!(text(&o.stdout).contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn simulation_failure_exits_1_with_time_state_and_a_partial_log() {
    let d = tmpdir("blowup");
    write(&d, "blowup.toml", BLOWUP);
    let o = susp(&d, &["check", "blowup.toml"]);
    code(&o, 0); // valid as a scenario: it fails only when run
    let o = susp(&d, &["run", "blowup.toml"]);
    code(&o, 1);
    let err = text(&o.stderr);
    assert!(err.contains("blowup.toml"), "{err}");
    assert!(err.contains("simulation stopped at t = 0.9"), "{err}");
    assert!(err.contains("`z_s` is not finite (+infinity)"), "{err}");
    assert!(err.contains("partial log: blowup.mcap"), "{err}");
    assert!(o.stdout.is_empty(), "no table for a failed run");
    let o = susp(&d, &["run", "--json", "--no-log", "blowup.toml"]);
    code(&o, 1);
    assert!(
        o.stdout.is_empty(),
        "no JSON for a failed single run: {}",
        text(&o.stdout)
    );

    let bytes = std::fs::read(d.join("blowup.mcap")).unwrap();
    let mut errors = Vec::new();
    let mut plant = 0;
    let mut metrics = 0;
    for m in mcap::MessageStream::new(&bytes).expect("a complete MCAP file") {
        let m = m.unwrap();
        match m.channel.topic.as_str() {
            "/log" => {
                assert_eq!(m.channel.schema.as_ref().unwrap().name, "foxglove.Log");
                let v: Value = serde_json::from_slice(&m.data).unwrap();
                if v["level"] == 4 {
                    errors.push((m.log_time, v));
                }
            }
            "/plant" => plant += 1,
            "/metrics" => metrics += 1,
            _ => {}
        }
    }
    assert_eq!(errors.len(), 1, "one ERROR message");
    let (t, v) = &errors[0];
    let msg = v["message"].as_str().unwrap();
    assert!(msg.contains("z_s") && msg.contains("t = 0.9"), "{msg}");
    assert!(
        (900_000_000..=1_000_000_000).contains(t),
        "error logged at its sim time: {t}"
    );
    assert_eq!(v["timestamp"]["sec"], 0);
    assert_eq!(v["timestamp"]["nsec"].as_u64(), Some(*t));
    assert!(
        plant > 900 && plant < 1001,
        "partial: {plant} /plant messages"
    );
    assert_eq!(metrics, 0, "no metrics for a failed run");

    // With several files, the others still run and report; the exit code says one failed.
    write(&d, "good.toml", &short("good", "kind = \"passive\""));
    let o = susp(
        &d,
        &["run", "--no-log", "--json", "good.toml", "blowup.toml"],
    );
    code(&o, 1);
    let v: Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    assert_eq!(v.as_array().map(Vec::len), Some(1));
    assert_eq!(v[0]["name"], "good");
}

#[test]
fn check_validates_without_running() {
    let d = tmpdir("check");
    let all = [
        "alleyne-hedrick/passive-sine-1hz.toml",
        "alleyne-hedrick/skyhook-sine-1hz.toml",
        "examples/bump-passive.toml",
        "examples/bump-skyhook.toml",
        "examples/hydraulic-open-loop-valve.toml",
        "examples/iso8608-class-c-20ms.toml",
    ]
    .map(|f| shipped(f).display().to_string());
    let args: Vec<&str> = std::iter::once("check")
        .chain(all.iter().map(String::as_str))
        .collect();
    let o = susp(&d, &args);
    code(&o, 0);
    let out = text(&o.stdout);
    assert_eq!(
        out.lines().filter(|l| l.contains(": ok (")).count(),
        all.len(),
        "{out}"
    );
    assert!(out.contains("ok (iso8608-class-c-20ms)"), "{out}");
    assert!(files_in(&d).is_empty());

    write(
        &d,
        "iso.toml",
        &short("iso", "kind = \"passive\"").replace(
            "kind = \"sine\"\namplitude = 0.01\nfrequency = 2.0",
            "kind = \"iso8608\"\nclass = \"Z\"\nspeed = 20.0",
        ),
    );
    let o = susp(&d, &["check", &all[0], "iso.toml"]);
    code(&o, 2);
    let err = text(&o.stderr);
    assert!(err.contains("iso.toml:10:9: `road.class`"), "{err}");
    assert!(err.contains("\"A\", \"B\", \"C\""), "{err}");
}

fn list_json() -> Value {
    let d = tmpdir("listjson");
    let o = susp(&d, &["list", "--json"]);
    code(&o, 0);
    serde_json::from_str(&text(&o.stdout)).expect("list --json is JSON")
}

fn names(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap_or_else(|| panic!("not a list: {v}"))
        .iter()
        .map(|x| x["name"].as_str().unwrap().to_owned())
        .collect()
}

/// Every key name of the catalogue, with the table or kind it belongs to.
fn catalogue_keys(c: &Value) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for t in [
        "sim",
        "vehicle",
        "controller",
        "limits",
        "metrics_table",
        "perturbation",
        "perturbation_range",
        "composition",
        "variant",
    ] {
        for k in names(&c[t]) {
            out.push((t.to_owned(), k));
        }
    }
    for s in ["models", "controllers", "roads"] {
        for m in c[s].as_array().unwrap() {
            for k in names(&m["keys"]) {
                out.push((m["name"].as_str().unwrap().to_owned(), k));
            }
        }
    }
    out
}

#[test]
fn list_mentions_every_model_preset_controller_road_metric_and_key() {
    let d = tmpdir("list");
    let o = susp(&d, &["list"]);
    code(&o, 0);
    let out = text(&o.stdout);
    let c = list_json();

    for (section, accepted) in [
        ("models", MODELS),
        ("presets", PRESETS),
        ("controllers", CONTROLLERS),
        ("roads", ROADS),
    ] {
        let mut listed = names(&c[section]);
        listed.sort();
        assert_eq!(listed, sorted(accepted), "catalogue section `{section}`");
    }
    let metrics = names(&c["metrics"]);
    for m in METRIC_NAMES {
        assert!(metrics.iter().any(|x| x == m), "catalogue lacks metric {m}");
    }
    let words: Vec<&str> = out.split_whitespace().collect();
    for n in MODELS.iter().chain(PRESETS).chain(CONTROLLERS).chain(ROADS) {
        assert!(words.contains(n), "`susp list` does not mention {n}");
    }
    for m in &metrics {
        assert!(
            words.contains(&m.as_str()),
            "`susp list` does not mention metric {m}"
        );
    }
    for (owner, k) in catalogue_keys(&c) {
        assert!(
            words.contains(&k.as_str()),
            "`susp list` does not show key {owner}.{k}"
        );
    }
    // Preset values with units: the Alleyne & Hedrick body mass.
    let ah = &c["presets"][0]["parameters"];
    let ms = ah
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "ms")
        .unwrap();
    assert_eq!(ms["value"].as_f64(), Some(290.0));
    assert_eq!(ms["unit"], "kg");
    assert!(
        out.lines()
            .any(|l| l.contains("ms") && l.contains("290") && l.contains("kg")),
        "{out}"
    );
    // Ranges are in the catalogue.
    let dt = c["sim"]
        .as_array()
        .unwrap()
        .iter()
        .find(|k| k["name"] == "dt")
        .unwrap();
    assert_eq!(dt["allowed"]["min_exclusive"], true);
    assert_eq!(dt["unit"], "s");
}

/// The catalogue is the tables it derives from: every model of `MODELS` with its key groups,
/// states, lag states and inputs, every road of `ROADS` with its doc and keys, and every preset
/// of the two preset tables, in their order (quarter-car presets, then body presets) and none
/// beside them.
#[test]
fn list_json_shows_every_model_road_and_preset_of_the_tables_with_its_keys() {
    use susp_core::plant::params::PRESETS as CAR_PRESETS;
    use susp_core::scenario::{BODY_PRESETS, MODELS as MODEL_TABLE, ROADS as ROAD_TABLE};
    let c = list_json();
    let group_names = |groups: &[&[susp_core::scenario::keys::Key]]| -> Vec<String> {
        groups
            .iter()
            .flat_map(|g| g.iter().map(|k| k.name.to_owned()))
            .collect()
    };
    let signal_names = |s: &[susp_core::signal::SignalInfo]| -> Vec<String> {
        s.iter().map(|x| x.name.to_owned()).collect()
    };
    let models = c["models"].as_array().unwrap();
    assert_eq!(models.len(), MODEL_TABLE.len());
    for (m, listed) in MODEL_TABLE.iter().zip(models) {
        assert_eq!(listed["name"], m.name);
        assert_eq!(listed["doc"], m.doc);
        for (field, expected) in [
            ("keys", group_names(m.params)),
            ("states", signal_names(m.states)),
            ("lag_states", signal_names(m.lag_states)),
            ("inputs", signal_names(m.inputs)),
        ] {
            assert_eq!(names(&listed[field]), expected, "{}.{field}", m.name);
        }
    }
    let roads = c["roads"].as_array().unwrap();
    assert_eq!(roads.len(), ROAD_TABLE.len());
    for (r, listed) in ROAD_TABLE.iter().zip(roads) {
        assert_eq!(listed["name"], r.name);
        assert_eq!(listed["doc"], r.doc);
        assert_eq!(names(&listed["keys"]), group_names(&[r.keys]), "{}", r.name);
        // Every key with its unit and doc, as the table has it.
        for (k, lk) in r.keys.iter().zip(listed["keys"].as_array().unwrap()) {
            assert_eq!(lk["unit"], k.unit, "{}.{}", r.name, k.name);
            assert_eq!(lk["doc"], k.doc, "{}.{}", r.name, k.name);
        }
    }
    let tables: Vec<&str> = CAR_PRESETS
        .iter()
        .map(|p| p.name)
        .chain(BODY_PRESETS.iter().map(|p| p.name))
        .collect();
    assert_eq!(names(&c["presets"]), tables);
    // The `preset` key's choices are the same names (sorted).
    let vehicle = c["vehicle"].as_array().unwrap();
    let preset = vehicle.iter().find(|k| k["name"] == "preset").unwrap();
    let choices: Vec<&str> = preset["allowed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(sorted(&choices), sorted(&tables));
    let model = vehicle.iter().find(|k| k["name"] == "model").unwrap();
    assert_eq!(
        names(&c["models"]),
        model["allowed"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_owned())
            .collect::<Vec<_>>()
    );
}

/// `scenarios/README.md` documents every key, model, preset, controller, road and metric of the
/// catalogue, so the documentation cannot drift from what the parser accepts. A controller
/// kind's keys may instead be documented only in `docs/controllers.md`, which
/// `scripts/reports/controller_keys.py` generates from the registry (a pytest keeps it current).
#[test]
fn scenario_readme_documents_every_key() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc =
        std::fs::read_to_string(root.join("scenarios/README.md")).expect("scenarios/README.md");
    let kinds_doc =
        std::fs::read_to_string(root.join("docs/controllers.md")).expect("docs/controllers.md");
    let c = list_json();
    let kinds = names(&c["controllers"]);
    let mut missing = Vec::new();
    for (owner, k) in catalogue_keys(&c) {
        // Keys appear as the first cell of a table row: | `name` | unit | ...
        let row = |l: &str| l.trim_start().starts_with(&format!("| `{k}` |"));
        let generated = kinds.contains(&owner) && kinds_doc.lines().any(row);
        if !generated && !doc.lines().any(row) {
            missing.push(format!("{owner}.{k}"));
        }
    }
    for section in ["models", "presets", "controllers", "roads", "metrics"] {
        for n in names(&c[section]) {
            if !doc.contains(&format!("`{n}`")) {
                missing.push(format!("{section}: {n}"));
            }
        }
    }
    for topic in [
        "/plant",
        "/road",
        "/control",
        "/metrics",
        "/log",
        "foxglove.Log",
    ] {
        if !doc.contains(&format!("`{topic}`")) {
            missing.push(format!("log channel {topic}"));
        }
    }
    for table in [
        "[sim]",
        "[vehicle]",
        "[road]",
        "[controller]",
        "[limits]",
        "[metrics]",
    ] {
        if !doc.contains(table) {
            missing.push(format!("table {table}"));
        }
    }
    assert!(
        missing.is_empty(),
        "scenarios/README.md does not document: {missing:?}"
    );

    // Every shipped scenario is listed, literally or by a shell-style pattern in backticks
    // (`a/{b,c}-d[-e].toml`: braces list alternatives, brackets an optional part).
    let listed: std::collections::BTreeSet<String> = doc
        .split('`')
        .skip(1)
        .step_by(2)
        .filter(|t| t.ends_with(".toml"))
        .flat_map(expand_pattern)
        .chain(
            doc.split([' ', ',', '\n'])
                .map(|w| w.trim_end_matches('.').to_owned()),
        )
        .collect();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for sub in files_in(&root) {
        let dir = root.join(&sub);
        if dir.is_dir() {
            for f in files_in(&dir).into_iter().filter(|f| f.ends_with(".toml")) {
                let rel = format!("{sub}/{f}");
                assert!(
                    listed.contains(&rel),
                    "scenarios/README.md does not list {rel}"
                );
            }
        }
    }
}
