//! Roads and results are finite, and a road's work is bounded by the run.
//!
//! A filtered-noise grid too fine for the run (`dx = 1e-300`, `dx = 1e-9`) is a located
//! scenario error naming `road.dx` and the bound; the generator returns NaN (never a wrapped
//! index) past its range or for a NaN time; a non-finite road sample, command or metric stops
//! the run with `SimError::NonFinite` naming the time and the signal, for RK4 and dopri5 alike.

use susp_core::SimError;
use susp_core::control::Passive;
use susp_core::engine::{self, Error, Hooks, Layout, Recorder};
use susp_core::metrics::MetricSet;
use susp_core::plant::{QuarterCar, RoadSample, params};
use susp_core::road::Road;
use susp_core::road::iso8608::{ClassLevel, FilteredNoiseRoad, Iso8608, RoadClass};
use susp_core::scenario::{Scenario, ScenarioError};

fn scenario(sim: &str, road: &str) -> Result<Scenario, ScenarioError> {
    let text =
        format!("name = \"t\"\n[sim]\n{sim}\n[vehicle]\nmodel = \"quarter-car\"\n[road]\n{road}\n");
    Scenario::parse(&text, Some("t.toml"))
}

fn noise_road(dx: &str) -> String {
    format!(
        "kind = \"iso8608\"\nclass = \"C\"\nspeed = 20.0\nmethod = \"filtered-noise\"\ndx = {dx}"
    )
}

fn expect_error(r: Result<Scenario, ScenarioError>, key: &str, words: &[&str]) -> ScenarioError {
    let e = match r {
        Ok(_) => panic!("accepted; expected an error at `{key}`"),
        Err(e) => e,
    };
    assert_eq!(e.key, key, "{e}");
    assert!(e.line > 0, "the error is located: {e}");
    let text = e.to_string();
    for w in words {
        assert!(text.contains(w), "`{w}` missing from: {text}");
    }
    e
}

#[test]
fn a_vanishing_noise_grid_is_a_located_error() {
    // The report: check said ok, run gave 11 null metrics and a peak of 1.9e300.
    expect_error(
        scenario("duration = 10.0\ndt = 1e-3", &noise_road("1e-300")),
        "road.dx",
        &["dx", "noise samples", "at most 1e9"],
    );
}

#[test]
fn a_noise_grid_beyond_the_work_bound_is_refused_before_running() {
    // The report: dx = 1e-9 never finished (t · speed / dx = 2e11 noise samples).
    expect_error(
        scenario("duration = 10.0\ndt = 1e-3", &noise_road("1e-9")),
        "road.dx",
        &[
            "2e11 noise samples",
            "duration = 10 s",
            "speed = 20 m/s",
            "dx ≥",
        ],
    );
}

#[test]
fn a_noise_grid_much_finer_than_the_step_is_refused() {
    // 2e6 samples in all, but 20 000 per step that the integrator never sees.
    expect_error(
        scenario("duration = 0.1\ndt = 1e-3", &noise_road("1e-6")),
        "road.dx",
        &["into one step", "at most 1000"],
    );
    // The bound is per step: the same grid is fine with a step 1000 times shorter.
    scenario(
        "duration = 0.1\ndt = 1e-6\nlog_rate = 1000.0",
        &noise_road("1e-6"),
    )
    .expect("20 noise samples per step");
}

#[test]
fn an_absurd_iso_profile_is_refused() {
    // n_min → 0 makes the variance ∝ 1/n_min: a road of 10^4 m RMS (finite, but no road).
    let road = "kind = \"iso8608\"\ngd_n0 = 1e-3\nspeed = 20.0\nn_min = 1e-12";
    expect_error(
        scenario("duration = 1.0", road),
        "road.gd_n0",
        &["RMS height", "at most 1 m"],
    );
}

#[test]
fn shipped_style_noise_roads_still_pass() {
    scenario("duration = 30.0", &noise_road("0.02")).expect("default grid");
    scenario("duration = 30.0", &noise_road("0.001")).expect("1 mm grid");
}

fn class_c() -> Iso8608 {
    Iso8608 {
        gd_n0: RoadClass::C.gd_n0(ClassLevel::Mean),
        waviness: 2.0,
        n1: 0.011,
        n2: 2.83,
        speed: 20.0,
    }
}

#[test]
fn the_noise_generator_never_wraps_its_index() {
    let mut road = FilteredNoiseRoad::new(&class_c(), 0.02, 7);
    let a = road.sample(1.0);
    assert!(a.height.is_finite() && a.velocity.is_finite());
    // NaN used to give the t = 0 value (NaN.max(0) = 0), and 1e30 s saturated the index.
    for t in [f64::NAN, f64::INFINITY, 1e30, road.max_time() * 1.01] {
        let s = road.sample(t);
        assert!(
            s.height.is_nan() && s.velocity.is_nan(),
            "t = {t}: {s:?} should be NaN (outside the generated range)"
        );
    }
    // Still the same profile afterwards.
    assert_eq!(road.sample(1.0), a);
}

/// Collects everything a run hands to its recorders.
#[derive(Default)]
struct Collect {
    values: Vec<f64>,
    warnings: Vec<String>,
    end: Option<Result<(), SimError>>,
}

impl Recorder for Collect {
    fn begin(&mut self, _layout: &Layout) -> std::io::Result<()> {
        Ok(())
    }
    fn record(&mut self, t: f64, p: &[f64], r: &[f64], c: &[f64]) -> std::io::Result<()> {
        self.values.push(t);
        self.values.extend(p.iter().chain(r).chain(c));
        Ok(())
    }
    fn warn(&mut self, _t: f64, message: &str) -> std::io::Result<()> {
        self.warnings.push(message.into());
        Ok(())
    }
    fn end(&mut self, _t: f64, outcome: Result<&MetricSet, &SimError>) -> std::io::Result<()> {
        self.end = Some(outcome.map(|_| ()).map_err(Clone::clone));
        Ok(())
    }
}

/// Runs the passive quarter car of `sim` on `road`.
fn run_on(
    sim: &str,
    road: impl FnMut(f64) -> RoadSample,
    rec: &mut Collect,
) -> Result<MetricSet, Error> {
    let scn = scenario(sim, "kind = \"flat\"").expect("valid");
    let car = QuarterCar {
        p: params::ALLEYNE_HEDRICK.car,
    };
    let mut recorders: Vec<&mut dyn Recorder> = vec![rec];
    engine::simulate(
        &scn.config,
        &car,
        &mut Passive,
        road,
        &mut recorders,
        &mut Hooks::default(),
    )
}

fn nan_after_half_second(t: f64) -> RoadSample {
    let height = if t >= 0.5 { f64::NAN } else { 0.01 * t };
    RoadSample {
        height,
        velocity: 0.01,
    }
}

#[test]
fn a_nan_road_stops_an_rk4_run_naming_the_road() {
    let mut rec = Collect::default();
    let r = run_on("duration = 1.0\ndt = 1e-3", nan_after_half_second, &mut rec);
    match r {
        Err(Error::Simulation(SimError::NonFinite { time, state, .. })) => {
            assert_eq!(state, "road.height");
            assert!((0.4995..=0.5).contains(&time), "time {time}");
        }
        other => panic!("expected a non-finite road.height, got {other:?}"),
    }
    assert!(
        rec.values.iter().all(|v| v.is_finite()),
        "the log stays finite"
    );
    assert!(matches!(rec.end, Some(Err(SimError::NonFinite { .. }))));
}

#[test]
fn a_nan_road_stops_a_dopri5_run_naming_the_road() {
    let mut rec = Collect::default();
    let r = run_on(
        "duration = 1.0\ndt = 1e-3\nmethod = \"dopri5\"",
        nan_after_half_second,
        &mut rec,
    );
    match r {
        Err(Error::Simulation(SimError::NonFinite { time, state, .. })) => {
            assert_eq!(state, "road.height");
            // The first time the integrator asked the road for, inside the step past 0.5 s.
            assert!((0.5..0.6).contains(&time), "time {time}");
        }
        other => panic!("expected a non-finite road.height, got {other:?}"),
    }
    assert!(
        rec.values.iter().all(|v| v.is_finite()),
        "the log stays finite"
    );
}

#[test]
fn an_overflowing_metric_is_an_error_not_a_null() {
    // A finite road of 1e160 m: every state stays finite, but the sums of squares overflow.
    let mut rec = Collect::default();
    let r = run_on(
        "duration = 1.0\ndt = 1e-3",
        |t| RoadSample {
            height: if t > 0.5 { 1e160 } else { 0.0 },
            velocity: 0.0,
        },
        &mut rec,
    );
    match r {
        Err(Error::Simulation(SimError::NonFinite { time, state, value })) => {
            assert_eq!(time, 1.0, "a metric fails at the end");
            assert!(
                susp_core::metrics::METRICS.iter().any(|m| m.name == state),
                "{state} is a metric"
            );
            assert!(value.is_infinite() || value.is_nan());
        }
        other => panic!("expected a non-finite metric, got {other:?}"),
    }
    assert!(matches!(rec.end, Some(Err(SimError::NonFinite { .. }))));
}
