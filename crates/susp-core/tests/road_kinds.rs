//! Every road kind of the road list (`scenario::ROADS`) is read from a scenario the project
//! ships: the first file under `scenarios/` whose `[road]` names the kind parses, resolves to
//! that kind, and gives the road spec the kind means.

use std::path::{Path, PathBuf};

use susp_core::scenario::{ROADS, RoadSpec, Runs, Scenario};

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            toml_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "toml") {
            out.push(p);
        }
    }
}

/// The `[road] kind` a file writes itself (not one it inherits through `extends`).
fn own_road_kind(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc: toml::Table = text.parse().ok()?;
    Some(doc.get("road")?.get("kind")?.as_str()?.to_owned())
}

/// Whether `spec` is the road `kind` reads (a bump under a multi-corner model is its axle bumps).
fn is_of_kind(spec: &RoadSpec, kind: &str, multi_corner: bool) -> bool {
    match spec {
        RoadSpec::Flat => kind == "flat",
        RoadSpec::Sine(_) => kind == "sine",
        RoadSpec::Bump(_) => kind == "bump",
        RoadSpec::AxleBumps(_) => kind == "axle-bumps" || (kind == "bump" && multi_corner),
        RoadSpec::Iso8608 { .. } => kind == "iso8608",
        RoadSpec::Profile(_) => kind == "profile",
    }
}

#[test]
fn every_road_kind_parses_its_shipped_scenario() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files = Vec::new();
    toml_files(&root, &mut files);
    for kind in ROADS {
        let file = files
            .iter()
            .find(|f| own_road_kind(f).as_deref() == Some(kind.name))
            .unwrap_or_else(|| panic!("no shipped scenario has [road] kind = \"{}\"", kind.name));
        let runs =
            Scenario::load(file, Runs::All).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert!(!runs.is_empty());
        for scn in runs {
            let resolved = scn.resolved["road"]["kind"].as_str();
            assert_eq!(resolved, Some(kind.name), "{}", file.display());
            assert!(
                is_of_kind(&scn.road, kind.name, scn.vehicle.model.multi_corner()),
                "{}: kind \"{}\" read as {:?}",
                file.display(),
                kind.name,
                scn.road
            );
            // Every key the resolved road holds is a key of its kind (or `kind` itself).
            let table = scn.resolved["road"].as_table().unwrap();
            for k in table.keys() {
                assert!(
                    k == "kind" || kind.keys.iter().any(|key| key.name == k),
                    "{}: `{k}` is not a key of road kind \"{}\"",
                    file.display(),
                    kind.name
                );
            }
        }
    }
}
