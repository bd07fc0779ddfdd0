//! Corner actuator dynamics of the multi-corner models (the quarter car's: `quarter_car_actuator.rs`) against closed-form truths: the
//! first-order step response, the rate-limited ramp-then-exponential response, exact
//! saturation, the block-triangular spectrum, and the scenario keys and their errors.

use crate::common::column;
use nalgebra::{SMatrix, SVector};
use susp_core::engine::{self, Columns, Hooks};
use susp_core::integrate::rk4_step;
use susp_core::linalg::eigenvalues;
use susp_core::plant::full_car::IFAC_2008;
use susp_core::plant::half_car::IFAC_2008_HALF;
use susp_core::plant::{Actuated, CornerActuator, FullCar, HalfCar, Plant, RoadSample};
use susp_core::scenario::Scenario;

const FLAT: [RoadSample; 4] = [RoadSample {
    height: 0.0,
    velocity: 0.0,
}; 4];

fn lagged(tau: f64, force_max: f64, rate_max: f64) -> Actuated<FullCar, 14, 4> {
    Actuated::new(
        FullCar::new(IFAC_2008),
        CornerActuator {
            tau,
            force_max,
            rate_max,
        },
    )
}

/// RK4 from rest under the constant command `u` for `steps` steps of `dt`; calls `each` with
/// the time and state after every step.
fn integrate(
    car: &Actuated<FullCar, 14, 4>,
    u: [f64; 4],
    dt: f64,
    steps: usize,
    mut each: impl FnMut(f64, &SVector<f64, 18>),
) {
    let mut x: SVector<f64, 18> = car.equilibrium(&FLAT);
    for k in 0..steps {
        let d = car.derivative(&x, &u, &FLAT);
        x = rk4_step(
            &mut |_, xs| car.derivative(xs, &u, &FLAT),
            k as f64 * dt,
            &x,
            dt,
            &d,
        );
        each((k + 1) as f64 * dt, &x);
    }
}

#[test]
fn lag_follows_the_first_order_step_response() {
    let tau = 0.02;
    let car = lagged(tau, f64::INFINITY, f64::INFINITY);
    let u = [1000.0, -500.0, 250.0, 0.0];
    let mut worst = 0.0f64;
    integrate(&car, u, 1e-4, 1000, |t, x| {
        for i in 0..4 {
            let truth = u[i] * (1.0 - (-t / tau).exp());
            worst = worst.max((x[14 + i] - truth).abs());
        }
    });
    assert!(
        worst < 1e-8,
        "lag state off f(t) = u (1 − e^(−t/τ)) by {worst} N"
    );
}

#[test]
fn rate_limit_ramps_then_approaches_exponentially() {
    let (tau, rate, u) = (0.01, 1e5, 3000.0);
    let car = lagged(tau, f64::INFINITY, rate);
    // Ramp at Ḟ_max until the error is τ Ḟ_max, then the lag's exponential.
    let t1 = (u - rate * tau) / rate;
    let truth = |t: f64| {
        if t <= t1 {
            rate * t
        } else {
            u - rate * tau * (-(t - t1) / tau).exp()
        }
    };
    let dt = 1e-5;
    let mut worst = 0.0f64;
    integrate(&car, [u, -u, 0.0, u], dt, 8000, |t, x| {
        worst = worst.max((x[14] - truth(t)).abs());
        assert!((x[15] + truth(t)).abs() < 1e-6 * u + (x[14] - truth(t)).abs());
        assert!(x[16] == 0.0);
        let f_dot = car.derivative(x, &[u, -u, 0.0, u], &FLAT);
        for i in 14..18 {
            assert!(f_dot[i].abs() <= rate, "|f'| = {} > {rate} N/s", f_dot[i]);
        }
    });
    // The kink at t1 costs RK4 one step's worth of O(dt²) error.
    assert!(
        worst < 1e-3 * u * dt / 1e-5,
        "off the ramp-exponential by {worst} N"
    );
}

#[test]
fn saturation_clamps_the_command_exactly_and_the_lagged_force_stays_inside() {
    let bare = FullCar::new(IFAC_2008);
    let sat = Actuated::<_, 14, 4>::new(
        bare,
        CornerActuator {
            force_max: 800.0,
            ..CornerActuator::IDEAL
        },
    );
    let x = SVector::<f64, 14>::from_fn(|i, _| 1e-3 * (i as f64 - 6.5));
    let u = [2000.0, -2000.0, 500.0, -800.0];
    let clamped = [800.0, -800.0, 500.0, -800.0];
    assert_eq!(
        Plant::<14>::derivative(&sat, &x, &u, &FLAT),
        bare.derivative(&x, &clamped, &FLAT)
    );
    let y = Plant::<14>::outputs(&sat, &x, &u, &FLAT);
    let f: Vec<f64> = y.corners().iter().map(|c| c.actuator_force).collect();
    assert_eq!(f, clamped);

    let car = lagged(0.005, 800.0, f64::INFINITY);
    let mut peak = 0.0f64;
    integrate(&car, [5000.0, -5000.0, 100.0, 0.0], 1e-4, 2000, |_, x| {
        peak = peak.max(x.rows(14, 4).amax());
    });
    assert!(peak <= 800.0, "lagged force {peak} N beyond F_max");
    assert!(peak > 799.0, "the lag reaches F_max: {peak} N");
}

#[test]
fn ideal_actuators_are_the_bare_model_bit_for_bit() {
    let bare = HalfCar::new(IFAC_2008_HALF);
    let ideal = Actuated::<_, 8, 2>::new(bare, CornerActuator::IDEAL);
    let road = [RoadSample {
        height: 0.01,
        velocity: -0.2,
    }; 2];
    for k in 0..50 {
        let x = SVector::<f64, 8>::from_fn(|i, _| ((k * 8 + i) as f64 * 0.37).sin() * 0.05);
        let u = [(k as f64).cos() * 3e3, (k as f64 * 1.7).sin() * 3e3];
        assert_eq!(
            Plant::<8>::derivative(&ideal, &x, &u, &road),
            bare.derivative(&x, &u, &road)
        );
        assert_eq!(
            Plant::<8>::outputs(&ideal, &x, &u, &road),
            bare.outputs(&x, &u, &road)
        );
    }
    assert!(Plant::<8>::input_feedthrough(&ideal));
    let lag = Actuated::<_, 8, 2>::new(
        bare,
        CornerActuator {
            tau: 0.01,
            ..CornerActuator::IDEAL
        },
    );
    assert!(!Plant::<10>::input_feedthrough(&lag));
    assert_eq!(Plant::<10>::states(&lag)[8].name, "f_1");
}

fn jacobian<const N: usize, P: Plant<N>>(p: &P) -> SMatrix<f64, N, N> {
    let x0 = p.equilibrium(&P::Road::default());
    SMatrix::<f64, N, N>::from_fn(|i, j| {
        let mut e = SVector::<f64, N>::zeros();
        e[j] = 1e-6;
        let (u, r) = (P::Input::default(), P::Road::default());
        (p.derivative(&(x0 + e), &u, &r)[i] - p.derivative(&(x0 - e), &u, &r)[i]) / 2e-6
    })
}

#[test]
fn lagged_spectrum_is_the_vehicle_spectrum_plus_the_lag_poles() {
    let tau = 0.004;
    let vehicle = eigenvalues(&jacobian::<14, _>(&FullCar::new(IFAC_2008))).unwrap();
    let all = eigenvalues(&jacobian::<18, _>(&lagged(tau, 1e4, 1e6))).unwrap();
    let mut lag_poles = 0;
    for l in all {
        if (l.re + 1.0 / tau).abs() < 1e-6 / tau && l.im.abs() < 1e-6 {
            lag_poles += 1;
        } else {
            assert!(
                vehicle.iter().any(|v| (v - l).norm() < 1e-6 * v.norm()),
                "eigenvalue {l} is neither the vehicle's nor −1/τ"
            );
        }
    }
    assert_eq!(lag_poles, 4);
}

fn case2(actuator: &str, dt: f64) -> Result<Scenario, String> {
    let text = format!(
        r#"
        name = "t"
        [sim]
        duration = 5.0
        dt = {dt}
        log_rate = 1000.0
        [vehicle]
        model = "full-car"
        {actuator}
        [road]
        kind = "axle-bumps"
        amplitude = 0.06
        [controller]
        kind = "backstepping"
        [limits]
        travel = 0.12
        "#
    );
    Scenario::parse(&text, Some("case2.toml")).map_err(|e| e.to_string())
}

fn run(actuator: &str) -> (f64, Columns) {
    let scn = case2(actuator, 1e-3).unwrap();
    let mut cols = Columns::default();
    let m = engine::run(&scn, &mut [&mut cols], &mut Hooks::default()).unwrap();
    (m.get("heave_accel_rms").unwrap().as_f64(), cols)
}

#[test]
fn scenario_actuators_lag_saturate_and_converge_to_ideal() {
    let (ideal, _) = run("");
    let (lag4, cols) = run("actuator_tau = 0.004");
    let (lag2, _) = run("actuator_tau = 0.002");
    // The lag states are logged and are the actuator force of the corners.
    assert_eq!(column(&cols, "f_1"), column(&cols, "actuator_force_1"));
    // A lag τ perturbs the closed loop by O(τ): halving τ halves the change.
    let ratio = (lag4 - ideal).abs() / (lag2 - ideal).abs();
    assert!(
        (1.6..2.4).contains(&ratio),
        "heave RMS {ideal} (ideal), {lag2} (2 ms), {lag4} (4 ms): ratio {ratio}"
    );

    let (_, cols) = run("actuator_force_max = 600.0");
    for i in 1..=4 {
        let f = column(&cols, &format!("actuator_force_{i}"));
        let commanded = column(&cols, &format!("force_{i}"));
        assert!(f.iter().all(|v| v.abs() <= 600.0));
        assert!(
            commanded.iter().any(|v| v.abs() > 600.0),
            "corner {i}: the law never asked for more than the limit"
        );
    }
    let (_, cols) = run("actuator_tau = 0.005\nactuator_rate_max = 2e4");
    let f = column(&cols, "f_3");
    let worst = f
        .windows(2)
        .map(|w| (w[1] - w[0]).abs() / 1e-3)
        .fold(0.0, f64::max);
    assert!(worst <= 2e4 * (1.0 + 1e-9), "logged slew {worst} N/s > 2e4");
}

#[test]
fn actuator_key_errors_name_the_key() {
    let e = case2("actuator_rate_max = 1e4", 1e-3).unwrap_err();
    assert!(
        e.contains("case2.toml") && e.contains("actuator_rate_max") && e.contains("actuator_tau"),
        "{e}"
    );
    let e = case2("actuator_tau = -0.01", 1e-3).unwrap_err();
    assert!(e.contains("actuator_tau"), "{e}");
    // A lag faster than the step: RK4 needs dt ≤ 2.5 τ.
    let e = case2("actuator_tau = 1e-4", 1e-3).unwrap_err();
    assert!(e.contains("dt") && e.contains("too large"), "{e}");
    assert!(case2("actuator_tau = 1e-4", 2e-4).is_ok());
    let e = case2("actuator_tau = 0.01\nactuator_force_max = 0.0", 1e-3).unwrap_err();
    assert!(e.contains("actuator_force_max"), "{e}");
    // The hydraulic quarter cars model their actuator in the plant: the keys are unknown there
    // (the linear quarter car takes them: tests/quarter_car_actuator.rs).
    let e = Scenario::parse(
        "name = \"q\"\n[sim]\nduration = 1.0\ndt = 1e-4\n[vehicle]\nmodel = \"quarter-car-hydraulic\"\nactuator_tau = 0.01\n[road]\nkind = \"flat\"\n",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("actuator_tau"), "{e}");
}
