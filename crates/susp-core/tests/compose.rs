//! Composition of scenario files: an `extends` chain and `[[variant]]`s give the metrics of the
//! equivalent separate files bit for bit, and every error is located in the file and line that
//! holds the key (a base file's errors in the base file).

use crate::common::metrics;
use std::path::{Path, PathBuf};

use susp_core::metrics::MetricSet;
use susp_core::scenario::{LoadError, Runs, Scenario, ScenarioError};

/// A fresh directory for one test's files.
fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("susp-compose-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(d: &Path, name: &str, text: &str) -> PathBuf {
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Every metric of `a` and `b` equal bit for bit.
fn same(a: &MetricSet, b: &MetricSet) {
    assert_eq!(a.as_slice().len(), b.as_slice().len());
    for (x, y) in a.as_slice().iter().zip(b.as_slice()) {
        assert_eq!(x.name, y.name);
        assert_eq!(
            format!("{:?}", x.value),
            format!("{:?}", y.value),
            "{}",
            x.name
        );
    }
}

fn load_err(path: &Path, runs: Runs<'_>) -> ScenarioError {
    match Scenario::load(path, runs) {
        Err(LoadError::Scenario(e)) => *e,
        Err(e) => panic!("expected a scenario error, got {e}"),
        Ok(_) => panic!("expected an error"),
    }
}

const SIM: &str = "[sim]\nduration = 1.0\ndt = 1e-3\nlog_rate = 100.0\n";
const VEHICLE: &str = "[vehicle]\nmodel = \"quarter-car\"\npreset = \"hashemipour-2014\"\n";
const ROAD: &str =
    "[road]\nkind = \"bump\"\nheight = 0.05\nlength = 1.0\nspeed = 10.0\nstart = 0.2\n";

#[test]
fn an_extends_chain_equals_the_flat_file() {
    let d = dir("chain");
    write(
        &d,
        "base.toml",
        &format!("name = \"base\"\n{SIM}{VEHICLE}{ROAD}"),
    );
    std::fs::create_dir_all(d.join("sub")).unwrap();
    // The middle file is in another directory: each `extends` is relative to its own file.
    write(
        &d,
        "sub/mid.toml",
        "extends = \"../base.toml\"\n[controller]\nkind = \"skyhook\"\nc_sky = 2500.0\n[vehicle]\nms = 300.0\n",
    );
    let top = write(
        &d,
        "top.toml",
        "extends = \"sub/mid.toml\"\nname = \"top\"\n[road]\nheight = 0.04\n[controller]\nc_sky = 3500.0\n",
    );
    let flat = format!(
        "name = \"top\"\n{SIM}{VEHICLE}ms = 300.0\n{}\n[controller]\nkind = \"skyhook\"\nc_sky = 3500.0\n",
        ROAD.replace("height = 0.05", "height = 0.04")
    );
    let composed = Scenario::from_file(&top).unwrap_or_else(|e| panic!("{e}"));
    let separate = Scenario::parse(&flat, None).unwrap();
    assert_eq!(composed.resolved, separate.resolved);
    assert_eq!(composed.vehicle.car.ms, 300.0);
    same(&metrics(&composed), &metrics(&separate));
    // The merged source stands alone: read again, it is the same scenario.
    let again = Scenario::parse(&composed.source, None).unwrap();
    assert_eq!(again.resolved, composed.resolved);
    assert!(!composed.source.contains("extends"));
}

const VARIANTS: &str = r#"name = "cmp"

[[variant]]
name = "passive"

[[variant]]
name = "skyhook"
description = "sky-hook"
[variant.controller]
kind = "skyhook"
c_sky = 3000.0

[[variant]]
name = "lqr"
[variant.controller]
kind = "lqr"
rate = 500.0
[variant.road]
height = 0.03
"#;

#[test]
fn variants_equal_their_separate_files() {
    let d = dir("variants");
    write(
        &d,
        "base.toml",
        &format!("name = \"base\"\n{SIM}{VEHICLE}{ROAD}"),
    );
    let f = write(
        &d,
        "cmp.toml",
        &format!("extends = \"base.toml\"\n{VARIANTS}"),
    );
    let runs = Scenario::load(&f, Runs::All).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = runs.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["cmp-passive", "cmp-skyhook", "cmp-lqr"]);
    assert_eq!(runs[1].variant.as_deref(), Some("skyhook"));
    assert_eq!(runs[1].description, "sky-hook");
    let controllers = [
        "",
        "[controller]\nkind = \"skyhook\"\nc_sky = 3000.0\n",
        "[controller]\nkind = \"lqr\"\nrate = 500.0\n",
    ];
    for (run, ctl) in runs.iter().zip(controllers) {
        let road = if run.name == "cmp-lqr" {
            ROAD.replace("height = 0.05", "height = 0.03")
        } else {
            ROAD.to_owned()
        };
        let flat = format!("name = \"{}\"\n{SIM}{VEHICLE}{road}{ctl}", run.name);
        let separate = Scenario::parse(&flat, None).unwrap();
        same(&metrics(run), &metrics(&separate));
        // One variant alone is the same run.
        let v = run.variant.as_deref().unwrap();
        let alone = Scenario::load(&f, Runs::Variant(v)).unwrap();
        assert_eq!(alone.len(), 1);
        assert_eq!(alone[0].resolved, run.resolved);
    }
}

#[test]
fn errors_in_a_base_file_name_the_base_file_and_line() {
    let d = dir("base-errors");
    let base = write(
        &d,
        "base.toml",
        &format!("name = \"base\"\n{SIM}{VEHICLE}ms = -3.0\n{ROAD}"),
    );
    let top = write(&d, "top.toml", "extends = \"base.toml\"\nname = \"top\"\n");
    let e = load_err(&top, Runs::One);
    assert_eq!(e.file.as_deref(), Some(base.display().to_string().as_str()));
    assert_eq!((e.line, e.key.as_str()), (9, "vehicle.ms"), "{e}");
    assert!(e.message.contains("out of range"), "{e}");
    // An unknown key in the base, and a syntax error in the base, likewise.
    write(
        &d,
        "base.toml",
        &format!("name = \"base\"\n{SIM}dtt = 1.0\n{VEHICLE}{ROAD}"),
    );
    let e = load_err(&top, Runs::One);
    assert!(e.file.as_deref().unwrap().ends_with("base.toml"), "{e}");
    assert_eq!((e.line, e.key.as_str()), (6, "sim.dtt"), "{e}");
    write(&d, "base.toml", "name = \"base\"\n[sim\n");
    let e = load_err(&top, Runs::One);
    assert!(e.file.as_deref().unwrap().ends_with("base.toml"), "{e}");
    assert_eq!(e.line, 2, "{e}");
    // An error in the top file stays there, after the base's lines.
    write(
        &d,
        "base.toml",
        &format!("name = \"base\"\n{SIM}{VEHICLE}{ROAD}"),
    );
    write(
        &d,
        "top.toml",
        "extends = \"base.toml\"\nname = \"top\"\n\n[sim]\ndt = 7.0\n",
    );
    let e = load_err(&top, Runs::One);
    assert!(e.file.as_deref().unwrap().ends_with("top.toml"), "{e}");
    assert_eq!((e.line, e.key.as_str()), (5, "sim.dt"), "{e}");
}

#[test]
fn errors_in_a_variant_are_located_in_its_file() {
    let d = dir("variant-errors");
    write(
        &d,
        "base.toml",
        &format!("name = \"base\"\n{SIM}{VEHICLE}{ROAD}"),
    );
    let text =
        format!("extends = \"base.toml\"\n{VARIANTS}").replace("c_sky = 3000.0", "c_sky = -1.0");
    let f = write(&d, "cmp.toml", &text);
    let e = load_err(&f, Runs::All);
    assert!(e.file.as_deref().unwrap().ends_with("cmp.toml"), "{e}");
    assert_eq!((e.line, e.key.as_str()), (12, "controller.c_sky"), "{e}");
    // A variant not asked for is not run, nor parsed beyond its name.
    assert!(Scenario::load(&f, Runs::Variant("passive")).is_ok());

    let dup = format!("extends = \"base.toml\"\n{VARIANTS}")
        .replace("name = \"lqr\"", "name = \"passive\"");
    let f = write(&d, "dup.toml", &dup);
    let e = load_err(&f, Runs::All);
    assert_eq!((e.line, e.key.as_str()), (15, "variant[2].name"), "{e}");
    assert!(e.message.contains("used twice (first at line 5)"), "{e}");

    let bad = write(
        &d,
        "bad.toml",
        "extends = \"base.toml\"\nname = \"x\"\n[[variant]]\nname = \"a\"\ncontroler = {}\n",
    );
    let e = load_err(&bad, Runs::All);
    assert_eq!((e.line, e.key.as_str()), (5, "variant[0].controler"), "{e}");
    assert_eq!(e.help.as_deref(), Some("did you mean `controller`?"));

    let nameless = write(
        &d,
        "nameless.toml",
        "extends = \"base.toml\"\nname = \"x\"\n[[variant]]\n[variant.sim]\ndt = 1e-3\n",
    );
    let e = load_err(&nameless, Runs::All);
    assert_eq!(e.key, "variant[0]", "{e}");

    let f = write(
        &d,
        "cmp.toml",
        &format!("extends = \"base.toml\"\n{VARIANTS}"),
    );
    let e = load_err(&f, Runs::One);
    assert!(
        e.message
            .contains("defines 3 variants (\"passive\", \"skyhook\", \"lqr\")"),
        "{e}"
    );
    let e = load_err(&f, Runs::Variant("skyhok"));
    assert_eq!(e.help.as_deref(), Some("did you mean \"skyhook\"?"), "{e}");
    let plain = write(
        &d,
        "plain.toml",
        &format!("name = \"p\"\n{SIM}{VEHICLE}{ROAD}"),
    );
    let e = load_err(&plain, Runs::Variant("skyhook"));
    assert!(e.message.contains("no [[variant]]"), "{e}");
}

#[test]
fn a_cycle_or_a_missing_base_is_a_located_error() {
    let d = dir("cycle");
    let a = write(&d, "a.toml", "extends = \"b.toml\"\nname = \"a\"\n");
    write(&d, "b.toml", "name = \"b\"\n\nextends = \"a.toml\"\n");
    let e = load_err(&a, Runs::One);
    assert!(e.file.as_deref().unwrap().ends_with("b.toml"), "{e}");
    assert_eq!((e.line, e.key.as_str()), (3, "extends"), "{e}");
    assert!(e.message.contains("cycle"), "{e}");
    let own = write(&d, "own.toml", "extends = \"own.toml\"\nname = \"a\"\n");
    assert!(load_err(&own, Runs::One).message.contains("cycle"));

    let m = write(&d, "m.toml", "name = \"m\"\nextends = \"nowhere.toml\"\n");
    let e = load_err(&m, Runs::One);
    assert_eq!((e.line, e.key.as_str()), (2, "extends"), "{e}");
    assert!(e.message.contains("cannot read the base scenario"), "{e}");
    let n = write(&d, "n.toml", "name = \"m\"\nextends = 3\n");
    assert!(load_err(&n, Runs::One).message.contains("must be a string"));
}

#[test]
fn a_base_in_another_directory_keeps_its_relative_paths() {
    let d = dir("paths");
    std::fs::create_dir_all(d.join("sub")).unwrap();
    let csv: String = (0..=40)
        .map(|i| format!("{},{}\n", i as f64 * 0.5, if i == 10 { 0.01 } else { 0.0 }))
        .collect();
    write(&d, "sub/p.csv", &format!("distance,height\n{csv}"));
    write(
        &d,
        "sub/base.toml",
        &format!(
            "name = \"b\"\n{SIM}{VEHICLE}[road]\nkind = \"profile\"\nfile = \"p.csv\"\nspeed = 5.0\n"
        ),
    );
    let top = write(
        &d,
        "top.toml",
        "extends = \"sub/base.toml\"\nname = \"t\"\n[perturbation]\nsampling = \"corners\"\nms = { rel = 0.1 }\n",
    );
    let s = Scenario::from_file(&top).unwrap_or_else(|e| panic!("{e}"));
    // A study's sample re-reads the merged source, without the base: it finds the profile.
    let (_, sample) = s.sample_scenario(1).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sample.road, s.road);
    same(
        &metrics(&s.nominal().unwrap()),
        &metrics(&Scenario::from_file(&d.join("sub/base.toml")).unwrap()),
    );
}
