//! The corner actuator (τ lag, F_max saturation, Ḟ_max rate limit) at the linear quarter car's
//! one corner, against independent truths: the plain car bit for bit when ideal, the textbook
//! step responses of the lag, exact saturation, the lag's ODE on the logged forces, the
//! O(τ) convergence to the ideal loop, the kinds that drive the actuated car (the LQ kinds on
//! their linearisation with the lag state), and the errors.

use nalgebra::SVector;
use susp_core::SimError;
use susp_core::engine::external::{ExternalLaw, run_external};
use susp_core::engine::{self, Columns, Hooks};
use susp_core::integrate::rk4_step;
use susp_core::linear::linearize;
use susp_core::metrics::MetricSet;
use susp_core::plant::params::ALLEYNE_HEDRICK;
use susp_core::plant::{Actuated, CornerActuator, Plant, QuarterCar, RoadSample};
use susp_core::scenario::Scenario;
use susp_core::signal::SignalInfo;

fn car() -> QuarterCar {
    QuarterCar {
        p: ALLEYNE_HEDRICK.car,
    }
}

fn actuator(tau: f64, force_max: f64, rate_max: f64) -> CornerActuator {
    CornerActuator {
        tau,
        force_max,
        rate_max,
    }
}

/// A bump scenario of the linear quarter car with `vehicle` keys added and `controller`.
fn scenario(vehicle: &str, controller: &str) -> Result<Scenario, String> {
    let text = format!(
        "name = \"qa\"\n[sim]\nduration = 2.0\ndt = 1e-4\nlog_rate = 10000.0\n[vehicle]\n\
         model = \"quarter-car\"\n{vehicle}\n[road]\nkind = \"bump\"\nheight = 0.05\n\
         length = 1.0\nspeed = 10.0\nstart = 0.2\n[controller]\n{controller}\n"
    );
    Scenario::parse(&text, Some("qa.toml")).map_err(|e| e.to_string())
}

fn run(scn: &Scenario) -> (MetricSet, Columns) {
    let mut cols = Columns::default();
    let m = engine::run(scn, &mut [&mut cols], &mut Hooks::default()).unwrap();
    (m, cols)
}

fn column<'a>(c: &'a Columns, name: &str) -> &'a [f64] {
    c.column(name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", c.names))
}

fn metric(m: &MetricSet, name: &str) -> f64 {
    m.get(name).unwrap().as_f64()
}

const SKY: &str = "kind = \"skyhook\"\nc_sky = 3000.0";

#[test]
fn ideal_actuator_is_the_plain_car_bit_for_bit() {
    let bare = car();
    let ideal = Actuated::<_, 4, 1>::new(bare, CornerActuator::IDEAL);
    let sat = Actuated::<_, 4, 1>::new(bare, actuator(0.0, 800.0, f64::INFINITY));
    for k in 0..50 {
        let x = SVector::<f64, 4>::from_fn(|i, _| ((k * 4 + i) as f64 * 0.37).sin() * 0.05);
        let road = RoadSample {
            height: (k as f64 * 0.3).cos() * 0.02,
            velocity: (k as f64 * 0.7).sin() * 0.3,
        };
        let u = (k as f64).cos() * 3e3;
        assert_eq!(
            Plant::<4>::derivative(&ideal, &x, &u, &road),
            bare.derivative(&x, &u, &road)
        );
        assert_eq!(
            Plant::<4>::outputs(&ideal, &x, &u, &road),
            bare.outputs(&x, &u, &road)
        );
        // Saturation only: the clamped command, exactly.
        let clamped = u.clamp(-800.0, 800.0);
        assert_eq!(
            Plant::<4>::derivative(&sat, &x, &u, &road),
            bare.derivative(&x, &clamped, &road)
        );
        let y = Plant::<4>::outputs(&sat, &x, &u, &road);
        assert_eq!(y.corners[0].actuator_force, clamped);
    }
    // In a scenario: τ = 0 and a limit never reached give today's car, metric for metric.
    let plain = run(&scenario("", SKY).unwrap()).0;
    let explicit = run(&scenario("actuator_tau = 0.0", SKY).unwrap()).0;
    let loose = run(&scenario("actuator_force_max = 1e6", SKY).unwrap()).0;
    assert_eq!(plain.as_slice(), explicit.as_slice());
    assert_eq!(plain.as_slice(), loose.as_slice());
}

/// RK4 of the lagged car (5 states) from rest under the constant command `u`.
fn step_response(act: CornerActuator, u: f64, dt: f64, steps: usize) -> Vec<(f64, f64)> {
    let plant = Actuated::<_, 4, 1>::new(car(), act);
    let road = RoadSample::default();
    let mut x: SVector<f64, 5> = plant.equilibrium(&road);
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let d = plant.derivative(&x, &u, &road);
        x = rk4_step(
            &mut |_, xs| plant.derivative(xs, &u, &road),
            k as f64 * dt,
            &x,
            dt,
            &d,
        );
        out.push(((k + 1) as f64 * dt, x[4]));
    }
    out
}

#[test]
fn lagged_step_is_the_first_order_response() {
    let tau = 0.02;
    let worst = step_response(
        actuator(tau, f64::INFINITY, f64::INFINITY),
        1200.0,
        1e-4,
        1000,
    )
    .iter()
    .map(|(t, f)| (f - 1200.0 * (1.0 - (-t / tau).exp())).abs())
    .fold(0.0, f64::max);
    assert!(worst < 1e-8, "off f = u (1 − e^(−t/τ)) by {worst} N");
}

#[test]
fn rate_limited_step_ramps_then_approaches_exponentially() {
    let (tau, rate, u) = (0.01, 1e5, 3000.0);
    // Ramp at Ḟ_max until the error is τ Ḟ_max (t₁), then the lag's exponential.
    let t1 = (u - rate * tau) / rate;
    let truth = |t: f64| {
        if t <= t1 {
            rate * t
        } else {
            u - rate * tau * (-(t - t1) / tau).exp()
        }
    };
    let dt = 1e-5;
    let response = step_response(actuator(tau, f64::INFINITY, rate), u, dt, 8000);
    let worst = response
        .iter()
        .map(|(t, f)| (f - truth(*t)).abs())
        .fold(0.0, f64::max);
    // The kink at t₁ costs RK4 one step's worth of O(dt²) error.
    assert!(worst < 1e-3 * u, "off the ramp-exponential by {worst} N");
    // The ramp itself is exact: a linear function is integrated without error.
    let (t, f) = response[(0.5 * t1 / dt) as usize];
    assert!((f - rate * t).abs() < 1e-9 * u, "ramp {f} N at {t} s");
    // A saturated lag stays inside F_max.
    let sat = step_response(actuator(0.005, 800.0, f64::INFINITY), 5000.0, 1e-4, 2000);
    let peak = sat.iter().map(|(_, f)| f.abs()).fold(0.0, f64::max);
    assert!(
        peak <= 800.0 && peak > 799.0,
        "lagged force peaks at {peak} N"
    );
}

#[test]
fn open_loop_step_through_the_lag_is_the_analytic_response() {
    let tau = 0.01;
    let ol = "kind = \"open-loop\"\nwaveform = \"step\"\namplitude = 500.0\nstart = 0.1";
    let scn = scenario(&format!("actuator_tau = {tau}"), ol).unwrap();
    let (_, cols) = run(&scn);
    let (t, f) = (column(&cols, "t"), column(&cols, "actuator_force"));
    let worst = t
        .iter()
        .zip(f)
        .map(|(t, f)| {
            let truth = if *t < 0.1 {
                0.0
            } else {
                500.0 * (1.0 - (-(t - 0.1) / tau).exp())
            };
            (f - truth).abs()
        })
        .fold(0.0, f64::max);
    // The step is held from the first grid point at or after 0.1 s: within one step's rise.
    assert!(worst < 500.0 * 1e-4 / tau * 1.01, "off by {worst} N");
    assert_eq!(column(&cols, "f_1"), f);
}

#[test]
fn skyhook_through_a_saturating_lag_obeys_the_lag_and_the_limit() {
    let tau = 0.005;
    let scn = scenario(
        &format!("actuator_tau = {tau}\nactuator_force_max = 300.0"),
        SKY,
    )
    .unwrap();
    assert_eq!(scn.vehicle.states().len(), 5);
    assert_eq!(scn.vehicle.states()[4].name, "f_1");
    let (m, cols) = run(&scn);
    let (f, cmd) = (column(&cols, "actuator_force"), column(&cols, "force"));
    assert!(f.iter().all(|v| v.abs() <= 300.0));
    assert!(
        cmd.iter().any(|v| v.abs() > 300.0),
        "the law never asked for more than the limit"
    );
    assert!(metric(&m, "actuator_force_peak") <= 300.0);
    // The logged force follows τ f' = sat(f_c) − f (the command held over each step): the
    // trapezoid of the ODE between samples, to O(dt²).
    let dt = 1e-4;
    let mut worst = 0.0f64;
    for k in 0..f.len() - 1 {
        let slope = (f[k + 1] - f[k]) / dt;
        let lag = |i: usize| (cmd[k].clamp(-300.0, 300.0) - f[i]) / tau;
        worst = worst.max((slope - 0.5 * (lag(k) + lag(k + 1))).abs());
    }
    assert!(worst < 1.0, "lag ODE residual {worst} N/s");
    // Sky-hook still takes energy out of the body: the lag does not turn it into a source.
    let passive = run(&scenario(&format!("actuator_tau = {tau}"), "kind = \"passive\"").unwrap()).0;
    assert!(metric(&m, "sprung_accel_rms") < metric(&passive, "sprung_accel_rms"));
}

#[test]
fn the_lagged_loop_converges_to_the_ideal_one_as_tau() {
    let rms = |v: &str| metric(&run(&scenario(v, SKY).unwrap()).0, "sprung_accel_rms");
    let ideal = rms("");
    let (lag4, lag2) = (rms("actuator_tau = 0.004"), rms("actuator_tau = 0.002"));
    // A lag τ perturbs the closed loop by O(τ): halving τ halves the change.
    let ratio = (lag4 - ideal).abs() / (lag2 - ideal).abs();
    assert!(
        (1.6..2.4).contains(&ratio),
        "RMS {ideal} (ideal), {lag2} (2 ms), {lag4} (4 ms): ratio {ratio}"
    );
}

#[test]
fn passive_through_a_lag_is_the_passive_car() {
    // A zero command keeps the lag state at exactly 0 N: the car's run, bit for bit.
    let lagged = run(&scenario("actuator_tau = 0.01", "kind = \"passive\"").unwrap()).0;
    let plain = run(&scenario("", "kind = \"passive\"").unwrap()).0;
    assert_eq!(lagged.as_slice(), plain.as_slice());
}

#[test]
fn state_feedback_takes_the_lag_state_column() {
    let lag = "actuator_tau = 0.01\nactuator_rate_max = 5e4";
    let sf = scenario(
        lag,
        "kind = \"state-feedback\"\ngain = [[0.0, 3000.0, 0.0, 0.0, 0.0]]",
    )
    .unwrap();
    let sky = scenario(lag, SKY).unwrap();
    assert_eq!(run(&sf).0.as_slice(), run(&sky).0.as_slice());
    // A feedback of the lag state itself moves the run.
    let with_f = scenario(
        lag,
        "kind = \"state-feedback\"\ngain = [[0.0, 3000.0, 0.0, 0.0, 0.5]]",
    )
    .unwrap();
    assert_ne!(run(&with_f).0.as_slice(), run(&sky).0.as_slice());
    let e = scenario(
        lag,
        "kind = \"state-feedback\"\ngain = [[0.0, 3000.0, 0.0, 0.0]]",
    )
    .unwrap_err();
    assert!(
        e.contains("needs 1 × 5") && e.contains("f_1") && e.contains("actuator_tau"),
        "{e}"
    );
}

/// Sky-hook written outside the engine, reading `z_s_dot` by name.
struct Sky {
    velocity: usize,
    measured: Vec<&'static str>,
}

impl ExternalLaw for Sky {
    fn begin(&mut self, measured: &[SignalInfo], _: &[SignalInfo]) -> Result<(), SimError> {
        self.measured = measured.iter().map(|s| s.name).collect();
        self.velocity = measured.iter().position(|s| s.name == "z_s_dot").unwrap();
        Ok(())
    }
    fn update(&mut self, _: f64, measured: &[f64], command: &mut [f64]) -> Result<(), SimError> {
        command[0] = -3000.0 * measured[self.velocity];
        Ok(())
    }
}

#[test]
fn an_external_law_drives_the_actuated_car() {
    let scn = scenario("actuator_tau = 0.01\nactuator_force_max = 400.0", SKY).unwrap();
    let want = run(&scn).0;
    let mut law = Sky {
        velocity: 0,
        measured: vec![],
    };
    let got = run_external(&scn, &mut law, &mut [], &mut Hooks::default()).unwrap();
    assert_eq!(got.as_slice(), want.as_slice());
    assert_eq!(
        &law.measured[..5],
        ["z_s", "z_s_dot", "z_u", "z_u_dot", "f_1"]
    );
}

#[test]
fn hinf_is_designed_on_the_actuated_car() {
    let hinf = "kind = \"hinf\"\nforce_max = 2000.0";
    // Behind the lag the force is a state: D12 of full rank needs a weight on the command, as
    // on the fast-valve model — the design's located error says so.
    let e = scenario("actuator_tau = 0.005", hinf).unwrap_err();
    assert!(e.contains("w_force") && e.contains("w_command"), "{e}");
    let weighted = format!("{hinf}\nw_command = 1e-2");
    let (m, cols) = run(&scenario("actuator_tau = 0.005", &weighted).unwrap());
    let ideal = run(&scenario("", &weighted).unwrap()).0;
    let passive = run(&scenario("", "kind = \"passive\"").unwrap()).0;
    assert!(column(&cols, "f_1").iter().all(|f| f.abs() <= 2000.0));
    // The design sees the 5 ms lag: another law than the ideal car's, nearly its comfort (the
    // lag is fast against the body modes), and better than passive.
    let (a, b) = (
        metric(&m, "sprung_accel_rms"),
        metric(&ideal, "sprung_accel_rms"),
    );
    assert!(a != b && (a / b - 1.0).abs() < 0.01, "{a} vs {b}");
    assert!(a < metric(&passive, "sprung_accel_rms"));
}

#[test]
fn lq_kinds_drive_the_actuated_car() {
    let lqr = "kind = \"lqr\"\nforce_max = 2000.0\nrate = 500.0";
    let mpc = "kind = \"mpc\"\nforce_max = 1500.0\nrate = 500.0";
    for law in [lqr, mpc] {
        // Saturation only, never reached: the car's design on the actuated plant, the plain
        // car's run bit for bit.
        // (The MPC's solve times are wall clock: left out.)
        let untimed = |m: &MetricSet| -> Vec<_> {
            m.as_slice()
                .iter()
                .filter(|v| !v.name.starts_with("qp_solve_time"))
                .cloned()
                .collect()
        };
        let plain = run(&scenario("", law).unwrap()).0;
        let loose = run(&scenario("actuator_force_max = 1e6", law).unwrap()).0;
        assert_eq!(untimed(&plain), untimed(&loose), "{law}");
        // Behind a lag (in the LQ model: its fifth state) and a saturation below the law's own
        // limit: the force obeys both limits, the command only the law's.
        let (m, cols) =
            run(&scenario("actuator_tau = 0.01\nactuator_force_max = 800.0", law).unwrap());
        assert!(
            column(&cols, "f_1").iter().all(|f| f.abs() <= 800.0),
            "{law}"
        );
        let cmd = column(&cols, "force");
        assert!(cmd.iter().all(|f| f.abs() <= 2000.0) && cmd.iter().any(|f| f.abs() > 800.0));
        assert!(metric(&m, "sprung_accel_rms").is_finite());
        // A fast lag costs little: within 2 % of the ideal loop's comfort.
        let fast = run(&scenario("actuator_tau = 0.001", law).unwrap()).0;
        let (a, b) = (
            metric(&fast, "sprung_accel_rms"),
            metric(&plain, "sprung_accel_rms"),
        );
        assert!(a != b && (a / b - 1.0).abs() < 0.02, "{law}: {a} vs {b}");
    }
}

#[test]
fn actuator_key_errors_on_the_quarter_car() {
    let e = scenario("actuator_rate_max = 1e4", SKY).unwrap_err();
    assert!(
        e.contains("actuator_rate_max") && e.contains("actuator_tau > 0"),
        "{e}"
    );
    // A lag faster than the step: RK4 needs dt ≤ 2.5 τ.
    let e = scenario("actuator_tau = 2e-5", SKY).unwrap_err();
    assert!(e.contains("dt") && e.contains("too large"), "{e}");
    // A semi-active damper has no force actuator beside it.
    let cdc = "damper = \"cdc\"\nc_min = 300.0\nc_max = 3000.0\nactuator_tau = 0.01";
    let e = scenario(cdc, "kind = \"skyhook-semi\"").unwrap_err();
    assert!(e.contains("damper") && e.contains("actuator_*"), "{e}");
}

#[test]
fn linearize_gives_the_plant_with_its_lag_state() {
    let scn = scenario("actuator_tau = 0.01", SKY).unwrap();
    let lin = linearize(&scn, true).unwrap();
    let names: Vec<&str> = lin.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["z_s", "z_s_dot", "z_u", "z_u_dot", "f_1"]);
    // The lag row: f' = (f_c − f)/τ.
    let force = lin.inputs.iter().position(|c| c.name == "force").unwrap();
    assert!((lin.a[(4, 4)] + 100.0).abs() < 1e-6 && (lin.b[(4, force)] - 100.0).abs() < 1e-6);
    assert!(linearize(&scn, false).is_err());
}
