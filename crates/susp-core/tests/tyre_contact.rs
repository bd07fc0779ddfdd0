//! The unilateral tyre against independent truth: a quarter car dropped onto a flat road.
//!
//! With b_t = 0 both phases are linear and time-invariant, x' = A x + b:
//!
//! ```text
//! flight   F_t = W            (the tyre carries nothing: m_u z_u'' = k_s r + b_s r' − W)
//! contact  F_t = k_t z_u      (r = z_s − z_u, W = (m_s + m_u) g)
//! ```
//!
//! so each phase is exact through the matrix exponential of the augmented system, and the
//! phase changes happen where z_u crosses the static tyre deflection W / k_t (found by
//! bisection on the exact solution). The simulated plant (RK4 on the unilateral `min` law) must
//! land and lift off again at those times, and its lift-off metrics must measure the flights.

use nalgebra::{SMatrix, SVector};
use susp_core::GRAVITY;
use susp_core::integrate::rk4_step;
use susp_core::linalg::expm;
use susp_core::metrics::{Accumulator, ControlSample, MetricConfig};
use susp_core::plant::params::ALLEYNE_HEDRICK;
use susp_core::plant::{Plant, QuarterCar, QuarterCarParams, RoadSample, TyreContact};

type V4 = SVector<f64, 4>;

fn params(contact: TyreContact) -> QuarterCarParams {
    let mut p = ALLEYNE_HEDRICK.car;
    p.bt = 0.0;
    p.suspension.contact = contact;
    p
}

/// Exact solution of one phase from `x0` after time `t` (augmented-state exponential).
fn phase(p: &QuarterCarParams, in_contact: bool, x0: &V4, t: f64) -> V4 {
    let w = (p.ms + p.mu) * GRAVITY;
    let kt = if in_contact { p.kt } else { 0.0 };
    let bias = if in_contact { 0.0 } else { -w / p.mu };
    #[rustfmt::skip]
    let m = SMatrix::<f64, 5, 5>::from_row_slice(&[
        0.0, 1.0, 0.0, 0.0, 0.0,
        -p.ks / p.ms, -p.bs / p.ms, p.ks / p.ms, p.bs / p.ms, 0.0,
        0.0, 0.0, 0.0, 1.0, 0.0,
        p.ks / p.mu, p.bs / p.mu, -(p.ks + kt) / p.mu, -p.bs / p.mu, bias,
        0.0, 0.0, 0.0, 0.0, 0.0,
    ]);
    let e = expm(&(m * t));
    let y = e * SVector::<f64, 5>::new(x0[0], x0[1], x0[2], x0[3], 1.0);
    V4::new(y[0], y[1], y[2], y[3])
}

/// First time after 0 at which `g(t)` leaves the sign `sign` it has just after 0 (scan at
/// `step`, then bisection): a phase starts on its boundary, where g(0) = 0.
fn first_root(g: impl Fn(f64) -> f64, sign: f64, step: f64, t_max: f64) -> f64 {
    let mut t = step;
    while t < t_max {
        if g(t).signum() != sign {
            let (mut a, mut b) = (t - step, t);
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                if g(m).signum() == sign || m < step {
                    a = m;
                } else {
                    b = m;
                }
            }
            return 0.5 * (a + b);
        }
        t += step;
    }
    panic!("no root before {t_max} s");
}

/// RK4 run from `x0` on a flat road; returns the times of the lifted/contact changes, the
/// number of lifted samples and the accumulated metrics.
fn simulate(
    p: QuarterCarParams,
    x0: V4,
    dt: f64,
    t_end: f64,
) -> (Vec<f64>, susp_core::metrics::MetricSet) {
    let car = QuarterCar { p };
    let road = RoadSample::default();
    let mut f = |_t: f64, x: &V4| car.derivative(x, &0.0, &road);
    let mut acc = Accumulator::new(MetricConfig {
        dt,
        window: (0.0, t_end),
        travel_limit: None,
    });
    let mut x = x0;
    let mut changes = Vec::new();
    let mut lifted = None;
    let n = (t_end / dt).round() as usize;
    for i in 0..=n {
        let t = i as f64 * dt;
        let y = car.outputs(&x, &0.0, &road);
        acc.push(t, &y, &ControlSample::default());
        let c = &y.corners[0];
        let now = c.static_load - c.tyre_force <= 0.0;
        if lifted.is_some_and(|l| l != now) {
            changes.push(t);
        }
        lifted = Some(now);
        let k1 = f(t, &x);
        x = rk4_step(&mut f, t, &x, dt, &k1);
    }
    (changes, acc.finish())
}

#[test]
fn a_kicked_wheel_lifts_off_flies_and_lands_at_the_exact_times() {
    let p = params(TyreContact::Unilateral);
    let w = (p.ms + p.mu) * GRAVITY;
    let static_defl = w / p.kt;
    // At rest on the road with the wheel thrown up at 2 m/s (as by a sharp bump): the wheel-hop
    // amplitude 2 / √((k_s + k_t)/m_u) ≈ 3.4 cm exceeds the static tyre deflection 1.8 cm.
    let x0 = V4::new(0.0, 0.0, 0.0, 2.0);
    let lift = first_root(
        |t| phase(&p, true, &x0, t)[2] - static_defl,
        -1.0,
        1e-4,
        1.0,
    );
    let x_lift = phase(&p, true, &x0, lift);
    let land = lift
        + first_root(
            |t| phase(&p, false, &x_lift, t)[2] - static_defl,
            1.0,
            1e-4,
            1.0,
        );
    eprintln!("truth: lift off {lift:.6} s, land {land:.6} s");
    let dt = 1e-5;
    let t_end = land + 0.005;
    let (changes, m) = simulate(p, x0, dt, t_end);
    eprintln!("simulated changes: {changes:?}");
    assert_eq!(changes.len(), 2, "lift off and land: {changes:?}");
    for (sim, truth) in changes.iter().zip([lift, land]) {
        assert!(
            (sim - truth).abs() < 3.0 * dt,
            "event at {sim} s, exact {truth} s"
        );
    }
    let liftoff_time = m.get("liftoff_time").unwrap().as_f64();
    assert!(
        ((liftoff_time - (land - lift)).abs()) < 4.0 * dt,
        "{liftoff_time} vs {}",
        land - lift
    );
    assert_eq!(m.get("liftoff_count").unwrap().as_f64(), 1.0);
    assert_eq!(
        m.get("tyre_load_min").unwrap().as_f64(),
        0.0,
        "a unilateral tyre never pulls"
    );
}

#[test]
fn a_bilateral_tyre_holds_the_wheel_down_and_follows_the_linear_solution() {
    let p = params(TyreContact::Bilateral);
    let x0 = V4::new(0.05, 0.0, 0.05, 0.0);
    let car = QuarterCar { p };
    let road = RoadSample::default();
    let mut f = |_t: f64, x: &V4| car.derivative(x, &0.0, &road);
    let (dt, n) = (1e-4, 3000);
    let mut x = x0;
    for i in 0..n {
        let k1 = f(i as f64 * dt, &x);
        x = rk4_step(&mut f, i as f64 * dt, &x, dt, &k1);
    }
    let exact = phase(&p, true, &x0, n as f64 * dt);
    assert!((x - exact).norm() < 1e-9, "{x:?} vs {exact:?}");
    let (_, m) = simulate(p, x0, 1e-4, 0.3);
    assert!(
        m.get("tyre_load_min").unwrap().as_f64() < 0.0,
        "the tyre pulls"
    );
}
