//! The semi-active damper seam and the CDC damper against independent truths: a damper that can
//! only dissipate (F v ≤ 0 at every step, under every law, on the quarter and the full car), the
//! first-order lag's 1 − e⁻¹ at one time constant, a CDC damper pinned to one coefficient against
//! the passive car with that b_s, and the parser's located errors.

use crate::common::{column, run};
use susp_core::control::{Context, Controller};
use susp_core::engine::{Columns, Hooks, SimConfig, simulate};
use susp_core::plant::params::ALLEYNE_HEDRICK;
use susp_core::plant::semi_active::Undamped;
use susp_core::plant::{Cdc, QuarterCar, RoadSample, SemiActive};
use susp_core::scenario::Scenario;

const LAWS: [&str; 7] = [
    "kind = \"skyhook-semi\"",
    "kind = \"skyhook-semi\"\nmode = \"continuous\"",
    "kind = \"groundhook-semi\"\nmode = \"continuous\"",
    "kind = \"hybrid-semi\"",
    "kind = \"add\"",
    "kind = \"sh-add\"",
    "kind = \"clipped-lqr\"",
];

const CDC: &str = "damper = \"cdc\"\nc_min = 300.0\nc_max = 3000.0\ndamper_bandwidth = 10.0";

/// A run of `model` with `[vehicle]` lines `vehicle` and `[controller]` lines `ctrl` over a
/// class C road at 20 m/s for `duration` s, every step logged.
fn scenario(model: &str, vehicle: &str, ctrl: &str, duration: f64) -> Result<Scenario, String> {
    let text = format!(
        r#"name = "semi"
[sim]
duration = {duration}
dt = 1e-3
log_rate = 1000.0
[vehicle]
model = "{model}"
{vehicle}
[road]
kind = "iso8608"
class = "C"
speed = 20.0
seed = 16
[controller]
{ctrl}
"#
    );
    Scenario::parse(&text, Some("semi.toml")).map_err(|e| e.to_string())
}

/// F v ≤ 0 at every step of every law on the quarter car: F the damper's force on the body (the
/// logged actuator force), v = z_s' − z_u' from the logged states; and the coefficient state
/// never leaves [c_min, c_max].
#[test]
fn every_law_only_dissipates_on_the_quarter_car() {
    for law in LAWS {
        let scn = scenario("quarter-car", CDC, law, 1.0).unwrap();
        let (m, cols) = run(&scn);
        let f = column(&cols, "actuator_force");
        let (vs, vu) = (column(&cols, "z_s_dot"), column(&cols, "z_u_dot"));
        let c = column(&cols, "c_1");
        let mut worst = 0.0f64;
        for k in 0..f.len() {
            worst = worst.max(f[k] * (vs[k] - vu[k]));
            assert!(
                (300.0 - 1e-9..=3000.0 + 1e-9).contains(&c[k]),
                "{law}: c = {}",
                c[k]
            );
        }
        assert!(worst <= 0.0, "{law}: F v = {worst} W > 0");
        let p = m.get("damper_power_mean").unwrap().as_f64();
        assert!(p > 0.0, "{law}: dissipated power {p}");
        // The law moves the damper: the coefficient is not pinned to an end.
        let mean = m.get("damper_coefficient_mean").unwrap().as_f64();
        assert!(mean > 300.0 && mean < 3000.0, "{law}: mean c {mean}");
    }
}

/// On the full car every law runs at every corner, each corner's coefficient stays in range
/// (so its force c v² ≥ 0 dissipates) and each corner dissipates.
#[test]
fn every_law_runs_and_dissipates_at_every_corner_of_the_full_car() {
    for law in LAWS {
        let scn = scenario("full-car", CDC, law, 0.5).unwrap();
        let (m, cols) = run(&scn);
        for i in 1..=4 {
            let c = column(&cols, &format!("c_{i}"));
            assert!(
                c.iter().all(|c| (300.0 - 1e-9..=3000.0 + 1e-9).contains(c)),
                "{law}: corner {i}"
            );
            let p = m.get(&format!("damper_power_mean_{i}")).unwrap().as_f64();
            assert!(p > 0.0, "{law}: corner {i} power {p}");
        }
        let total: f64 = (1..=4)
            .map(|i| m.get(&format!("damper_power_mean_{i}")).unwrap().as_f64())
            .sum();
        let p = m.get("damper_power_mean").unwrap().as_f64();
        assert!((p - total).abs() <= 1e-9 * total, "{law}: {p} vs {total}");
    }
}

/// A CDC damper whose range is one coefficient (to 1e-9) is the passive damper b_s = c: the
/// metrics of any law agree with the passive car's to 1e-6.
#[test]
fn a_pinned_cdc_damper_is_the_passive_damper() {
    let pinned = "damper = \"cdc\"\nc_min = 1000.0\nc_max = 1000.000001\ndamper_bandwidth = 20.0";
    for model in ["quarter-car", "half-car"] {
        let bs = if model == "quarter-car" {
            "bs = 1000.0"
        } else {
            "bs_front = 1000.0\nbs_rear = 1000.0"
        };
        let passive = run(&scenario(model, bs, "kind = \"passive\"", 1.0).unwrap()).0;
        let semi = run(&scenario(model, pinned, "kind = \"add\"", 1.0).unwrap()).0;
        for name in [
            "sprung_accel_wk_rms",
            "susp_travel_rms",
            "tyre_load_ratio_rms",
        ] {
            let (a, b) = (
                passive.get(name).unwrap().as_f64(),
                semi.get(name).unwrap().as_f64(),
            );
            assert!((a - b).abs() <= 1e-6 * a, "{model} {name}: {a} vs {b}");
        }
    }
}

/// A law that always asks for c_max, from rest at c_min.
struct Hardest;

impl Controller<5, SemiActive<QuarterCar, Cdc, 4, 1, 5>> for Hardest {
    fn update(
        &mut self,
        _: &Context<'_, 5, SemiActive<QuarterCar, Cdc, 4, 1, 5>>,
    ) -> Result<[f64; 1], susp_core::SimError> {
        Ok([3000.0])
    }
}

/// Through the engine, a command step from c_min to c_max reaches 63.2 % (1 − e⁻¹) of the step
/// at t = 1/(2π f_b).
#[test]
fn a_command_step_reaches_63_percent_at_one_time_constant() {
    let cdc = Cdc {
        c_min: 300.0,
        c_max: 3000.0,
        bandwidth: 10.0 / (2.0 * std::f64::consts::PI), // τ = 0.1 s
    };
    let car = QuarterCar {
        p: ALLEYNE_HEDRICK.car.undamped(),
    };
    let plant = SemiActive::<_, _, 4, 1, 5>::new(car, cdc);
    let cfg = SimConfig::new(0.2, 1e-3).unwrap();
    let mut cols = Columns::default();
    simulate(
        &cfg,
        &plant,
        &mut Hardest,
        |_| RoadSample::default(),
        &mut [&mut cols],
        &mut Hooks::default(),
    )
    .unwrap();
    let (t, c) = (column(&cols, "t"), column(&cols, "c_1"));
    let k = t.iter().position(|t| (t - 0.1).abs() < 1e-9).unwrap();
    let frac = (c[k] - 300.0) / 2700.0;
    assert!((frac - (1.0 - (-1.0f64).exp())).abs() < 1e-6, "{frac}");
}

/// Located errors: a law without a device, a device under a force law, a reversed range, device
/// keys on a passive damper, a device beside the damper table.
#[test]
fn the_parser_refuses_what_does_not_fit() {
    let cases = [
        ("", "kind = \"sh-add\"", "damper = \"passive\""),
        (CDC, "kind = \"skyhook\"", "semi-active damper"),
        (
            "damper = \"cdc\"\nc_min = 3000.0\nc_max = 300.0",
            "kind = \"add\"",
            "c_max = 300 N s/m must be greater",
        ),
        (
            "c_max = 2000.0",
            "kind = \"passive\"",
            "`c_max` sets a semi-active damper",
        ),
        (
            "damper = \"cdc\"\ndamper_velocity = [-1.0, 1.0]\ndamper_force = [-1000.0, 1000.0]",
            "kind = \"add\"",
            "damper table",
        ),
    ];
    for (vehicle, ctrl, want) in cases {
        let err = scenario("quarter-car", vehicle, ctrl, 1.0).unwrap_err();
        assert!(err.contains(want), "{vehicle} / {ctrl}: {err}");
        assert!(err.contains("semi.toml:"), "located: {err}");
    }
    let err = scenario(
        "full-car",
        &format!("{CDC}\nactuator_tau = 0.01"),
        "kind = \"add\"",
        1.0,
    )
    .unwrap_err();
    assert!(err.contains("actuator"), "{err}");
}
