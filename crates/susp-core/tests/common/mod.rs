//! Helpers shared by the core's integration tests: each test binary that needs them declares
//! `mod common;` and uses its own subset.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use susp_core::engine::{self, Columns, Hooks};
use susp_core::metrics::MetricSet;
use susp_core::scenario::Scenario;

/// The repository's root directory.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The shipped scenario `scenarios/<rel>`, validated.
pub fn shipped(rel: &str) -> Scenario {
    let path = root().join("scenarios").join(rel);
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The scenario of TOML `text` (as file `t.toml`), validated.
pub fn parse(text: &str) -> Scenario {
    Scenario::parse(text, Some("t.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The metrics of a run of `scn`, without a recorder.
pub fn metrics(scn: &Scenario) -> MetricSet {
    engine::run(scn, &mut [], &mut Hooks::default()).unwrap_or_else(|e| panic!("{}: {e}", scn.name))
}

/// A run of `scn`: its metrics and every logged signal.
pub fn run(scn: &Scenario) -> (MetricSet, Columns) {
    let mut cols = Columns::default();
    let m = engine::run(scn, &mut [&mut cols], &mut Hooks::default())
        .unwrap_or_else(|e| panic!("{}: {e}", scn.name));
    (m, cols)
}

/// The logged signal `name`.
pub fn column<'a>(c: &'a Columns, name: &str) -> &'a [f64] {
    c.column(name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", c.names))
}

/// The value of metric `name`.
pub fn metric(m: &MetricSet, name: &str) -> f64 {
    m.get(name)
        .unwrap_or_else(|| panic!("no metric {name}"))
        .as_f64()
}
