//! A control law written outside susp, run through the engine with its metrics and an MCAP log,
//! without a scenario file.
//!
//! ```sh
//! cargo run -p susp-core --example custom_controller -- [OUT.mcap]
//! ```
//!
//! The law is a force-limited sky-hook: the ideal sky-hook force −c z_s' (Karnopp 1974) clamped
//! to what an actuator of ±F_max can give, F = clamp(−c z_s', −F_max, F_max). It is compared
//! with the passive car on a 5 cm, 0.4 s 1 − cos bump; the log (default `custom-controller.mcap`)
//! opens in Foxglove like any `susp run` log, with the unclamped demand as `/control.demand`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use susp_core::SimError;
use susp_core::control::{Context, Controller, Passive};
use susp_core::engine::{Hooks, McapRecorder, Recorder, SimConfig, simulate};
use susp_core::plant::{QuarterCar, params};
use susp_core::road::{Bump, Road};
use susp_core::signal::SignalInfo;

/// F = clamp(−c z_s', ±F_max): sky-hook damping `c` (N s/m) within the actuator's force limit
/// `f_max` (N).
struct LimitedSkyhook {
    c: f64,
    f_max: f64,
    /// The unclamped demand −c z_s' of the last sample, N (logged).
    demand: f64,
}

impl Controller<4, QuarterCar> for LimitedSkyhook {
    fn update(&mut self, cx: &Context<'_, 4, QuarterCar>) -> Result<f64, SimError> {
        self.demand = -self.c * cx.y.sprung_velocity;
        Ok(self.demand.clamp(-self.f_max, self.f_max))
    }

    fn signals(&self) -> &'static [SignalInfo] {
        const SIGNALS: [SignalInfo; 1] = [SignalInfo::new(
            "demand",
            "N",
            "sky-hook demand −c z_s' before the force limit",
        )];
        &SIGNALS
    }

    fn signal_values(&self, out: &mut [f64]) {
        out[0] = self.demand;
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("custom-controller.mcap"), PathBuf::from);
    let car = QuarterCar {
        p: params::ALLEYNE_HEDRICK.car,
    };
    let bump = Bump {
        height: 0.05,  // m
        duration: 0.4, // s
        start: 0.5,    // s
    };
    // 3 s at dt = 1 ms (RK4), the law at 500 Hz, the log at 200 Hz, a ±8 cm travel limit.
    let cfg = SimConfig::new(3.0, 1e-3)?
        .with_controller_rate(500.0)?
        .with_log_rate(200.0)?
        .with_travel_limit(0.08)?;

    let mut road = bump;
    let passive = simulate(
        &cfg,
        &car,
        &mut Passive,
        |t| road.sample(t),
        &mut [],
        &mut Hooks::default(),
    )?;

    let mut law = LimitedSkyhook {
        c: 3000.0,
        f_max: 400.0,
        demand: 0.0,
    };
    let metadata = BTreeMap::from([("example".to_owned(), "custom_controller".to_owned())]);
    let mut log = McapRecorder::create(&out, metadata)?;
    let mut road = bump;
    let limited = simulate(
        &cfg,
        &car,
        &mut law,
        |t| road.sample(t),
        &mut [&mut log as &mut dyn Recorder],
        &mut Hooks::default(),
    )?;
    log.finish()?;

    println!(
        "{:<24} {:>12} {:>12}",
        "metric", "passive", "limited sky-hook"
    );
    for name in [
        "sprung_accel_rms",
        "susp_travel_peak",
        "actuator_force_peak",
    ] {
        let value =
            |m: &susp_core::metrics::MetricSet| m.get(name).map_or(f64::NAN, |v| v.as_f64());
        println!(
            "{name:<24} {:>12.4} {:>12.4}",
            value(&passive),
            value(&limited)
        );
    }
    println!("log: {}", out.display());
    Ok(())
}
