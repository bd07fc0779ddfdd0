//! Bump and rebound stops against an invariant: without dampers the quarter car is conservative,
//! so its energy (kinetic + suspension spring + stops + tyre, heights from equilibrium, where
//! gravity is balanced by the static preload) stays constant to the integrator's accuracy while
//! the wheel bangs into both stops; the error falls with the step.

use nalgebra::SVector;
use susp_core::integrate::rk4_step;
use susp_core::metrics::{Accumulator, ControlSample, MetricConfig};
use susp_core::plant::params::ALLEYNE_HEDRICK;
use susp_core::plant::{Plant, QuarterCar, QuarterCarParams, RoadSample, Stops, TyreContact};

type V4 = SVector<f64, 4>;

fn car() -> QuarterCar {
    let mut p: QuarterCarParams = ALLEYNE_HEDRICK.car;
    (p.bs, p.bt) = (0.0, 0.0);
    p.suspension.contact = TyreContact::Bilateral;
    p.suspension.stops = Stops {
        bump_clearance: 0.02,
        rebound_clearance: 0.03,
        stiffness: 2e5,
        cubic: 1e9,
    };
    QuarterCar { p }
}

fn energy(c: &QuarterCar, x: &V4) -> f64 {
    let p = &c.p;
    let r = x[0] - x[2];
    0.5 * p.ms * x[1] * x[1]
        + 0.5 * p.mu * x[3] * x[3]
        + 0.5 * p.ks * r * r
        + p.suspension.stops.energy(r)
        + 0.5 * p.kt * x[2] * x[2]
}

/// Largest relative energy error over 1 s at step `dt`, and the metrics of the run.
fn run(dt: f64) -> (f64, susp_core::metrics::MetricSet) {
    let c = car();
    let road = RoadSample::default();
    let mut f = |_t: f64, x: &V4| c.derivative(x, &0.0, &road);
    // The wheel thrown up at 3 m/s: it compresses the bump stop, then the rebound one.
    let mut x = V4::new(0.0, 0.0, 0.0, 3.0);
    let e0 = energy(&c, &x);
    let mut acc = Accumulator::new(MetricConfig {
        dt,
        window: (0.0, 1.0),
        travel_limit: None,
    });
    let mut worst = 0.0f64;
    let n = (1.0 / dt).round() as usize;
    for i in 0..=n {
        let t = i as f64 * dt;
        acc.push(t, &c.outputs(&x, &0.0, &road), &ControlSample::default());
        worst = worst.max((energy(&c, &x) - e0).abs() / e0);
        let k1 = f(t, &x);
        x = rk4_step(&mut f, t, &x, dt, &k1);
    }
    (worst, acc.finish())
}

#[test]
fn an_undamped_car_hitting_its_stops_conserves_energy_to_the_integrators_order() {
    let (coarse, m) = run(1e-4);
    let (fine, _) = run(5e-5);
    eprintln!("relative energy error: dt = 1e-4 s {coarse:.3e}, 5e-5 s {fine:.3e}");
    let stop_time = m.get("bump_stop_time").unwrap().as_f64();
    let peak = m.get("bump_stop_force_peak").unwrap().as_f64();
    eprintln!("stops engaged {stop_time} s, peak {peak} N");
    assert!(
        stop_time > 0.05 && peak > 1e3,
        "the stops must be hit: {stop_time} s, {peak} N"
    );
    assert!(coarse < 5e-5, "{coarse}");
    // Fourth order away from the engagements, at least second order across them.
    assert!(coarse / fine > 4.0, "error ratio {}", coarse / fine);
}
