//! Small pure helpers for callers other than the CLI (the Python bindings): a road outside a
//! scenario.

use crate::scenario::{RoadSpec, Scenario, ScenarioError};

/// Validates a road description (the keys of a scenario's `[road]` table) on its own.
///
/// The table is wrapped in a minimal scenario (a 1 s passive quarter car), so the keys, ranges,
/// defaults and error messages are exactly those of `[road]` in a scenario file; error keys read
/// `road.<key>`.
pub fn road_from_table(road: &toml::Table, file: Option<&str>) -> Result<RoadSpec, ScenarioError> {
    let mut sim = toml::Table::new();
    sim.insert("duration".into(), toml::Value::Float(1.0));
    sim.insert("dt".into(), toml::Value::Float(1e-3));
    let mut vehicle = toml::Table::new();
    vehicle.insert("model".into(), toml::Value::String("quarter-car".into()));
    let mut root = toml::Table::new();
    root.insert("name".into(), toml::Value::String("road".into()));
    root.insert("sim".into(), toml::Value::Table(sim));
    root.insert("vehicle".into(), toml::Value::Table(vehicle));
    root.insert("road".into(), toml::Value::Table(road.clone()));
    Scenario::from_table(&root, file).map(|s| s.road)
}

/// Road height (m) and vertical velocity (m/s) at the times `t` (s), in the order given.
pub fn sample_road(spec: &RoadSpec, t: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut road = super::build_road(spec);
    t.iter()
        .map(|&s| {
            let r = road.sample(s);
            (r.height, r.velocity)
        })
        .unzip()
}
