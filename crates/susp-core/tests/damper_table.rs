//! The damper table against the linear damper it must reproduce, an asymmetric table against the
//! energy it dissipates, and the located errors of bad tables.

use crate::common::parse;
use nalgebra::SVector;

use susp_core::metrics::MetricSet;
use susp_core::plant::params::ALLEYNE_HEDRICK;
use susp_core::plant::{DamperTable, Plant, QuarterCar, RoadSample};
use susp_core::scenario::Scenario;

/// A bump run on `model` with the `[vehicle]` lines `extra`.
fn scenario(model: &str, extra: &str) -> String {
    let road = if model == "full-car" {
        "kind = \"axle-bumps\"\namplitude = 0.03"
    } else {
        "kind = \"bump\"\nheight = 0.05\nlength = 1.0\nspeed = 10.0\nstart = 0.1"
    };
    format!(
        r#"name = "table"
[sim]
duration = 2.0
dt = 1e-4
log_rate = 100.0
[vehicle]
model = "{model}"
{extra}
[road]
{road}
[controller]
kind = "passive"
"#
    )
}

fn metrics(text: &str) -> MetricSet {
    crate::common::metrics(&parse(text))
}

#[test]
fn a_linear_table_gives_the_linear_dampers_derivative_to_1e_12() {
    let linear = QuarterCar {
        p: ALLEYNE_HEDRICK.car,
    };
    let mut tabled = linear;
    tabled.p.suspension.damper = Some(
        DamperTable::new(
            &[-3.0, -1.0, 0.0, 0.5, 3.0],
            &[-3000.0, -1000.0, 0.0, 500.0, 3000.0],
        )
        .unwrap(),
    );
    let road = RoadSample {
        height: 0.01,
        velocity: -0.3,
    };
    // Strut velocities in every segment and beyond both ends.
    for v_rel in [-5.0, -2.0, -0.7, -1e-3, 0.0, 0.2, 0.5, 1.7, 4.0] {
        let x = SVector::<f64, 4>::new(0.02, 0.3, -0.01, 0.3 - v_rel);
        let (a, b) = (
            linear.derivative(&x, &150.0, &road),
            tabled.derivative(&x, &150.0, &road),
        );
        for i in 0..4 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * a[i].abs().max(1.0),
                "v = {v_rel}: x'[{i}] {} vs {}",
                a[i],
                b[i]
            );
        }
    }
}

/// Whole runs: the per-step difference of a few ulps accumulates over 2·10⁴ steps, so the
/// metrics agree to 1e-9 (the derivative itself to 1e-12, above).
#[test]
fn a_linear_table_is_the_linear_damper() {
    // b_s = 1000 N s/m (the alleyne-hedrick preset) as a three-point table through the origin.
    for (model, bs, table) in [
        ("quarter-car", 1000.0, "[-2.0, 0.0, 2.0]"),
        ("quarter-car-hydraulic", 1000.0, "[-2.0, 0.0, 2.0]"),
        ("full-car", 1000.0, "[-3.0, -1.0, 0.0, 0.5, 3.0]"),
    ] {
        let forces: Vec<String> = table
            .trim_matches(['[', ']'])
            .split(", ")
            .map(|v| format!("{:.1}", v.parse::<f64>().unwrap() * bs))
            .collect();
        let lines = format!(
            "damper_velocity = {table}\ndamper_force = [{}]\n{}",
            forces.join(", "),
            if model == "full-car" {
                "bs_front = 1000.0\nbs_rear = 1000.0\n"
            } else {
                ""
            }
        );
        let plain = metrics(&scenario(
            model,
            if model == "full-car" {
                "bs_front = 1000.0\nbs_rear = 1000.0"
            } else {
                ""
            },
        ));
        // b_s is ignored once a table is given: prove it by setting it far off.
        let off = if model == "full-car" {
            lines.replace("= 1000.0", "= 1.0")
        } else {
            format!("{lines}bs = 1.0\n")
        };
        let tabled = metrics(&scenario(model, &off));
        let mut compared = 0;
        for m in plain.as_slice() {
            let (a, b) = (m.value.as_f64(), tabled.get(m.name).unwrap().as_f64());
            assert!(
                (a - b).abs() <= 1e-9 * a.abs().max(1e-9),
                "{model} {}: linear {a} vs table {b}",
                m.name
            );
            compared += 1;
        }
        assert!(compared > 10, "{model}");
    }
}

#[test]
fn an_asymmetric_table_damps_rebound_harder_than_compression() {
    // Rebound twice as stiff as compression at the same speed: the bump's rebound phase is
    // slowed more, and the table's mean slope (1500 N s/m) gives a result between the linear
    // dampers of its two halves.
    let table = "damper_velocity = [-1.0, 0.0, 1.0]\ndamper_force = [-1000.0, 0.0, 2000.0]";
    let m = metrics(&scenario("quarter-car", table));
    let soft = metrics(&scenario("quarter-car", "bs = 1000.0"));
    let hard = metrics(&scenario("quarter-car", "bs = 2000.0"));
    let travel = |m: &MetricSet| m.get("susp_travel_rms").unwrap().as_f64();
    eprintln!(
        "travel rms: soft {} table {} hard {}",
        travel(&soft),
        travel(&m),
        travel(&hard)
    );
    assert!(travel(&hard) < travel(&m) && travel(&m) < travel(&soft));
}

/// 1-based (line, column) of `needle` in `text`.
fn pos(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap();
    let before = &text[..at];
    (
        before.matches('\n').count() + 1,
        before.rsplit('\n').next().unwrap().chars().count() + 1,
    )
}

/// The error of a quarter-car scenario with the `[vehicle]` lines `extra`, and its text.
fn error_of(extra: &str) -> (susp_core::scenario::ScenarioError, String) {
    let text = scenario("quarter-car", extra);
    (Scenario::parse(&text, Some("t.toml")).unwrap_err(), text)
}

#[test]
fn bad_tables_are_located_errors() {
    let (e, text) =
        error_of("damper_velocity = [-1.0, 0.5, 0.2]\ndamper_force = [-100.0, 50.0, 80.0]");
    assert_eq!(e.key, "vehicle.damper_velocity[2]", "{e}");
    assert_eq!((e.line, e.column), pos(&text, "0.2]"), "{e}");
    assert!(
        e.message
            .contains("not greater than the entry before it, 0.5"),
        "{e}"
    );
    let (e, _) = error_of("damper_velocity = [-1.0, 1.0]\ndamper_force = [-100.0, 50.0, 80.0]");
    assert_eq!(e.key, "vehicle.damper_force", "{e}");
    assert!(e.message.contains("3 forces for 2 velocities"), "{e}");
    let (e, _) = error_of("damper_velocity = [-1.0, 1.0]\ndamper_force = [100.0, 150.0]");
    assert!(e.message.contains("F v < 0"), "{e}");
    let (e, _) = error_of("damper_velocity = [-1.0, 1.0]");
    assert_eq!(e.key, "vehicle.damper_velocity", "{e}");
    assert!(e.message.contains("needs `damper_force`"), "{e}");
    let (e, _) = error_of("damper_velocity = [0.0]\ndamper_force = [0.0]");
    assert!(
        e.message
            .contains("a strictly increasing list of 2 to 16 numbers"),
        "{e}"
    );
}
