//! A study's samples are built from its validated scenario, not re-read from text: each sample
//! equals (every field, its design included) the scenario that the text of its values gives
//! when read as a file, a refused sample gives that text's located error, and a `[vehicle]`
//! study of a kind designed on its nominal model shares the base's design instead of solving
//! it again.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use susp_core::scenario::{Runs, Scenario};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// Every shipped scenario file, sorted.
fn shipped() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&scenarios_dir(), &mut out);
    out.sort();
    out
}

/// The scenario that the text of a sample (its `source`, the edited document) gives when read
/// as a file: the independent truth a sample built from the validated scenario must equal.
fn from_text(sample: &Scenario) -> Result<Scenario, String> {
    Scenario::parse(&sample.source, sample.file.as_deref()).map_err(|e| e.to_string())
}

fn load(rel: &str) -> Scenario {
    let path = scenarios_dir().join(rel);
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `base` (a shipped scenario's text) with `[perturbation]` `study` in place of its own.
fn with_study(rel: &str, study: &str) -> Scenario {
    let text = std::fs::read_to_string(scenarios_dir().join(rel)).unwrap();
    let text = text.split("[perturbation]").next().unwrap();
    Scenario::parse(&format!("{text}\n[perturbation]\n{study}"), Some(rel))
        .unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn every_shipped_study_sample_equals_the_scenario_its_text_gives() {
    let mut studies = 0;
    for path in shipped() {
        let Ok(runs) = Scenario::load(&path, Runs::All) else {
            continue;
        };
        for base in runs.iter().filter(|s| s.perturbation.is_some()) {
            studies += 1;
            let study = base.study().unwrap();
            let n = base.perturbation.as_ref().unwrap().len();
            // The first samples, one in the middle and the last.
            for i in [0, 1, 2, 3, n / 2, n - 1] {
                let (_, got) = study.sample(i).unwrap_or_else(|e| panic!("{e}"));
                assert!(got.perturbation.is_none());
                let want = from_text(&got).unwrap();
                assert_eq!(got, want, "{} sample {i}", path.display());
            }
            assert_eq!(
                base.nominal().unwrap(),
                from_text(&base.nominal().unwrap()).unwrap()
            );
        }
    }
    assert!(studies >= 6, "{studies} shipped studies");
}

/// Each real `[vehicle]` value of one shipped scenario per controller kind and model, 5 % up,
/// built from the validated scenario, equals the scenario its text gives: the design a sample
/// keeps (or solves again) is the one the file would give, on every kind.
#[test]
fn vehicle_values_give_the_scenario_their_text_gives_on_every_kind() {
    let mut seen: Vec<(String, String)> = Vec::new();
    let mut kept = 0;
    for path in shipped() {
        let Ok(runs) = Scenario::load(&path, Runs::All) else {
            continue;
        };
        let base = &runs[0];
        let which = (
            base.controller.name().to_owned(),
            base.vehicle.model.name().to_owned(),
        );
        if seen.contains(&which) {
            continue;
        }
        seen.push(which);
        let study = base.study().unwrap();
        let vehicle = base.resolved["vehicle"].as_table().unwrap();
        for (key, v) in vehicle {
            let Some(x) = v.as_float().filter(|x| *x != 0.0) else {
                continue;
            };
            let values = [(key.as_str(), toml::Value::Float(x * 1.05))];
            let got = study.with_params(&values, None);
            let shown = format!("{}: {key} = {}", path.display(), x * 1.05);
            match got {
                Ok(got) => {
                    assert_eq!(got, from_text(&got).unwrap(), "{shown}");
                    kept += usize::from(Arc::ptr_eq(&got.controller.kind, &base.controller.kind));
                }
                // A value the file refuses: the located error of the text (a bound 5 % off).
                Err(e) => {
                    let mut doc: toml::Table = base.source.parse().unwrap();
                    doc.remove("perturbation");
                    doc["vehicle"]
                        .as_table_mut()
                        .unwrap()
                        .insert(key.clone(), toml::Value::Float(x * 1.05));
                    let text = toml::to_string(&doc).unwrap();
                    let want = Scenario::parse(&text, base.file.as_deref()).unwrap_err();
                    assert_eq!(e, want, "{shown}");
                }
            }
        }
    }
    assert!(seen.len() >= 20, "{} kinds and models", seen.len());
    assert!(kept > 100, "{kept} samples kept their design");
}

#[test]
fn a_vehicle_study_shares_the_design_and_a_controller_study_solves_its_own() {
    let vehicle = "sampling = \"grid\"\nlevels = 2\nms = { rel = 0.2 }\nkt = { rel = 0.2 }";
    for rel in [
        "mpc/bump-mpc-hydraulic.toml",
        "mpc/full-car-bump-lqr.toml",
        "zhang-2007/lqg-bump-nominal.toml",
        "examples/hinf-bump.toml",
    ] {
        let vehicle = if rel.contains("full-car") {
            vehicle
                .replace("ms =", "body_mass =")
                .replace("kt =", "kt_front =")
        } else {
            vehicle.to_owned()
        };
        let base = with_study(rel, &vehicle);
        let study = base.study().unwrap();
        for i in 0..base.perturbation.as_ref().unwrap().len() {
            let (_, s) = study.sample(i).unwrap();
            assert_ne!(
                s.vehicle, base.vehicle,
                "{rel} sample {i} changes the plant"
            );
            assert!(
                Arc::ptr_eq(&s.controller.kind, &base.controller.kind),
                "{rel} sample {i}: the design is solved again"
            );
        }
    }
    // A [controller] value is the design's input: the sample solves its own, which is the one
    // its text gives.
    let base = with_study(
        "examples/hinf-bump.toml",
        "sampling = \"grid\"\nlevels = 2\ncontroller.force_max = { rel = 0.2 }",
    );
    let study = base.study().unwrap();
    for i in 0..2 {
        let (_, s) = study.sample(i).unwrap();
        assert!(!Arc::ptr_eq(&s.controller.kind, &base.controller.kind));
        assert_ne!(s.controller.kind, base.controller.kind);
        assert_eq!(s, from_text(&s).unwrap());
    }
}

#[test]
fn a_refused_sample_gives_the_located_error_of_its_text() {
    // A lighter body on a stiffer tyre moves the wheel-hop mode past what dt = 1 ms resolves.
    let base = with_study(
        "mpc/bump-lqr.toml",
        "sampling = \"grid\"\nlevels = 2\nmu = { min = 5.0, max = 40.0 }\nkt = { min = 1.0e5, max = 1.0e8 }",
    );
    let study = base.study().unwrap();
    let (_, e) = (0..4)
        .find_map(|i| study.sample(i).err().map(|e| (i, e)))
        .expect("a sample too stiff for the step");
    assert_eq!(e.key, "sim.dt", "{e}");
    assert!(e.message.contains("too large for the fastest mode"), "{e}");
    assert_eq!(e.file.as_deref(), Some("mpc/bump-lqr.toml"));
    assert!(e.line > 0, "located in the sample's text: {e}");
}

#[test]
fn a_road_seed_and_a_choice_reach_the_road_only() {
    let base = with_study(
        "examples/iso8608-class-c-20ms.toml",
        "sampling = \"grid\"\nroad.class = { values = [\"B\", \"D\"] }\nroad_seeds = 2",
    );
    let study = base.study().unwrap();
    for i in 0..4 {
        let (sample, s) = study.sample(i).unwrap();
        assert_eq!(s.road_seed(), base.road_seed() + i as u64 % 2);
        assert_eq!(sample.road_seed, Some(s.road_seed()));
        assert_eq!(s.vehicle, base.vehicle);
        assert_eq!(s, from_text(&s).unwrap());
    }
    // The nominal run of a study is the scenario without it.
    assert_eq!(
        load("examples/iso8608-class-c-20ms.toml").perturbation,
        None
    );
}
