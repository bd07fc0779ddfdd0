//! The `mpc` and `lqr` laws of the linear quarter car over the actuators' force loops:
//! the inner loop tracks the held demand within the bound its error dynamics give, the demand
//! keeps the MPC's hard limits, and as the inner loop becomes ideal the composed run converges to
//! the run of the same law on the linear car (the independent truth: a plant with an ideal force
//! actuator, which is what the law's prediction model assumes).

use crate::common::{column, run};
use susp_core::engine::Columns;
use susp_core::metrics::{MetricSet, MetricValue};
use susp_core::scenario::Scenario;

/// MPC sample period T, s (200 Hz).
const PERIOD: f64 = 5e-3;
/// Inner-loop samples per MPC sample (grid step 1e-4 s, inner loop every step).
const EVERY: usize = 50;

/// The 10 cm bump of `scenarios/mpc/` on `model`, with `controller` lines, logged every step.
fn bump(model: &str, controller: &str) -> Scenario {
    let toml = format!(
        r#"
        name = "mpc-inner"
        [sim]
        duration = 1.5
        dt = 1e-4
        method = "rk4"
        log_rate = 10000.0
        [vehicle]
        model = "{model}"
        preset = "hashemipour-2014"
        # The papers' bilateral tyre: on this 10 cm bump a unilateral one lifts the wheel off,
        # a switch that turns the inner loop's small force lag into a large difference between
        # runs, where the limit tests below need a smooth plant.
        tyre_contact = "bilateral"
        [road]
        kind = "bump"
        height = 0.10
        length = 2.0
        speed = 10.0
        start = 0.3
        [controller]
        {controller}
        [limits]
        travel = 0.08
        "#
    );
    Scenario::parse(&toml, None).unwrap_or_else(|e| panic!("{e}"))
}

fn real(m: &MetricSet, name: &str) -> f64 {
    match m.get(name) {
        Some(MetricValue::Real(v)) => v,
        other => panic!("{name}: {other:?}"),
    }
}

fn failures(m: &MetricSet) -> u64 {
    match m.get("qp_failures") {
        Some(MetricValue::Count(n)) => n,
        other => panic!("qp_failures: {other:?}"),
    }
}

const MPC: &str = r#"kind = "mpc"
        outer_rate = 200.0
        horizon = 20
        preview = 20
        force_max = 1000.0
        force_rate_max = 40000.0"#;

/// The demand seen by the inner loop is the MPC's first move, held for one period: it changes
/// only at MPC samples, stays within ±force_max and changes by at most Ḟ_max T per sample
/// (exactly: the controller projects onto the hard box), and both limits bind on this bump.
fn check_demand(cols: &Columns, force_max: f64, rate_max: f64) {
    let f_d = column(cols, "f_d");
    let step_max = rate_max * PERIOD;
    let (mut at_max, mut at_rate) = (false, false);
    for (i, w) in f_d.windows(2).enumerate() {
        assert!(w[1].abs() <= force_max, "demand {} N", w[1]);
        at_max |= w[1].abs() >= force_max - 1e-6;
        let jump = (w[1] - w[0]).abs();
        if (i + 1) % EVERY != 0 {
            assert_eq!(jump, 0.0, "demand moved between MPC samples at row {i}");
        } else {
            assert!(jump <= step_max * (1.0 + 1e-12), "demand step {jump} N");
            at_rate |= jump >= step_max - 1e-6;
        }
    }
    assert!(
        at_max && at_rate,
        "limits never bind: the test would not test them"
    );
}

/// Fast-valve plant, nominal parameters. Inside the saturation the inner loop makes the force
/// error obey e' = −λ_t e with F_d' = 0 between MPC samples, so each demand step (≤ Ḟ_max T)
/// decays by ρ = e^(−λ_t T) before the next: |e| ≤ Ḟ_max T / (1 − ρ), and at the end of a period
/// |e| ≤ ρ Ḟ_max T / (1 − ρ) (0.15 % of the step). The inner loop itself is sampled (10 kHz, valve
/// command held): within a step the term a A² (z_s' − z_u') it cancels drifts by
/// a A² v̇_rel dt, which leaves a lag error a A² v̇_rel dt / (2 λ_t) (≈ 0.2 N per m/s² here);
/// the bound adds twice that for the largest relative acceleration of the run.
#[test]
fn fast_valve_force_tracks_the_mpc_demand_within_the_rate_bound() {
    let scn = bump("quarter-car-force-actuator", MPC);
    let (m, cols) = run(&scn);
    check_demand(&cols, 1000.0, 40000.0);
    let (f, f_d) = (column(&cols, "force"), column(&cols, "f_d"));
    let (vs, vu) = (column(&cols, "z_s_dot"), column(&cols, "z_u_dot"));
    let dt = scn.sim.dt;
    let accel_rel = (1..vs.len())
        .map(|i| ((vs[i] - vu[i]) - (vs[i - 1] - vu[i - 1])).abs() / dt)
        .fold(0.0, f64::max);
    let h = &scn.controller.nominal.hyd;
    let lambda_t = 1300.0;
    let drift = h.alpha * h.area * h.area * accel_rel * dt / lambda_t;
    let rho = (-lambda_t * PERIOD).exp();
    let step = 40000.0 * PERIOD;
    let bound = step / (1.0 - rho) + drift;
    let settled_bound = rho * step / (1.0 - rho) + drift;
    let (worst, settled) = tracking_errors(f, f_d);
    assert!(worst <= bound, "error {worst} N > bound {bound} N");
    assert!(
        settled <= settled_bound,
        "error at the end of a period {settled} N > {settled_bound} N"
    );
    // The bound is not vacuous: the steps do reach the rate limit.
    assert!(worst >= 0.9 * step, "largest error {worst} N");
    assert_eq!(failures(&m), 0);
    assert!(real(&m, "sprung_accel_rms").is_finite());
}

/// The largest force error |F(t_i) − F_d(t_{i−1})| (the force against the demand held up to
/// t_i) over the run, and the largest at the end of an MPC period, N.
fn tracking_errors(f: &[f64], f_d: &[f64]) -> (f64, f64) {
    let (mut worst, mut settled): (f64, f64) = (0.0, 0.0);
    for i in 1..f.len() {
        let e = (f[i] - f_d[i - 1]).abs();
        worst = worst.max(e);
        if i % EVERY == 0 {
            settled = settled.max(e);
        }
    }
    (worst, settled)
}

/// Hydraulic plant with the spool lag τ = 1/30 s: the sliding law on s = P_L − F_d/A with
/// s' = −k s (k = 1000 1/s) through the second spool surface (k₂ = 2000 1/s, 0.2 ms filter).
/// The cascade is second order, so the bound of the fast-valve test does not apply as is: a
/// demand step ΔF excites both poles (the error overshoots past ΔF), and the spool's lag
/// (1/k₂ + τ_f ≈ 0.7 ms) leaves a larger drift error from the α A (z_s' − z_u') flow term than
/// the fast valve's. Measured on this bump: the error stays below 1.2 Ḟ_max T and at the end
/// of every period below 0.25 Ḟ_max T; the test allows 1.5 and 0.35.
#[test]
fn hydraulic_force_tracks_the_mpc_demand() {
    let ctl = format!(
        "{MPC}
        sliding_gain = 1000.0
        valve = \"second-surface\"
        valve_gain = 2000.0
        valve_filter = 2e-4"
    );
    let (m, cols) = run(&bump("quarter-car-hydraulic", &ctl));
    check_demand(&cols, 1000.0, 40000.0);
    let (f, f_d) = (column(&cols, "actuator_force"), column(&cols, "f_d"));
    let step = 40000.0 * PERIOD;
    let (worst, settled) = tracking_errors(f, f_d);
    assert!(worst <= 1.5 * step, "error {worst} N");
    assert!(settled <= 0.35 * step, "settled error {settled} N");
    assert_eq!(failures(&m), 0);
}

/// Largest differences of body velocity (m/s) and travel (m) between two runs on the same grid
/// (continuous states: the body acceleration jumps with every demand step on the linear car
/// and ramps on the actuator, so its largest difference is ΔF/m_s whatever λ_t).
fn distance(a: &Columns, b: &Columns) -> (f64, f64) {
    let d = |n: &str| {
        column(a, n)
            .iter()
            .zip(column(b, n))
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    (d("z_s_dot"), d("susp_travel"))
}

/// The law on the linear car (ideal force actuator) is the limit of the composed controller as
/// the inner loop's bandwidth λ_t grows: each demand step reaches the body as a force lag of
/// ~1/λ_t, so the distance to the linear run shrinks in proportion to 1/λ_t (at least 5× for
/// a 10× faster loop; λ_t dt ≤ 0.5 keeps the sampled loop monotone). The MPC keeps its travel
/// constraint active on this bump; its rate limit is lifted here, since a binding rate limit
/// makes the law non-smooth in the state and amplifies small differences (measured: only 2×
/// closer for 10× faster).
#[test]
fn ideal_inner_loop_limit_is_the_linear_car_run() {
    let mpc = MPC
        .replace("force_max = 1000.0", "force_max = 3000.0")
        .replace("force_rate_max = 40000.0", "force_rate_max = 1e8");
    for law in [mpc.as_str(), "kind = \"lqr\"\n        outer_rate = 200.0"] {
        let linear = law.replace("outer_rate", "rate");
        let (_, lin) = run(&bump("quarter-car", &linear));
        let dist: Vec<(f64, f64)> = [500.0, 5000.0]
            .iter()
            .map(|lambda_t| {
                let ctl = format!("{law}\n        lambda_t = {lambda_t}");
                distance(&run(&bump("quarter-car-force-actuator", &ctl)).1, &lin)
            })
            .collect();
        let (slow, fast) = (dist[0], dist[1]);
        assert!(
            fast.0 * 5.0 < slow.0 && fast.1 * 5.0 < slow.1,
            "{law}: {dist:?}"
        );
        assert!(fast.0 < 2e-3 && fast.1 < 2e-4, "{law}: {dist:?}");
    }
}

/// Bad inner-loop settings are located errors naming the key and the reason.
#[test]
fn inner_loop_keys_are_checked_against_the_model() {
    let err = |model: &str, controller: &str| {
        let toml = format!(
            "name = \"x\"\n[sim]\nduration = 1.0\ndt = 1e-4\n[vehicle]\nmodel = \"{model}\"\n\
             preset = \"hashemipour-2014\"\n[road]\nkind = \"flat\"\n[controller]\n{controller}\n"
        );
        Scenario::parse(&toml, None)
            .expect_err(controller)
            .to_string()
    };
    let cases = [
        (
            "quarter-car",
            "kind = \"mpc\"\nlambda_t = 100.0",
            "`lambda_t` is a key of an inner force loop",
        ),
        (
            "quarter-car",
            "kind = \"lqr\"\nouter_rate = 100.0",
            "`outer_rate` is a key of an inner force loop",
        ),
        (
            "quarter-car-hydraulic",
            "kind = \"mpc\"\nlambda_t = 100.0",
            "`lambda_t` is a key of the feedback-linearising loop",
        ),
        (
            "quarter-car-force-actuator",
            "kind = \"lqr\"\nsliding_gain = 100.0",
            "`sliding_gain` is a key of the sliding force loop",
        ),
        (
            "quarter-car-force-actuator",
            "kind = \"mpc\"\nouter_rate = 300.0",
            "outer_rate = 300 Hz must be the inner loop's rate 10000 Hz",
        ),
        (
            "quarter-car-force-actuator",
            "kind = \"mpc\"\nrate = 1000.0\nouter_rate = 2000.0",
            "outer_rate = 2000 Hz must be the inner loop's rate 1000 Hz",
        ),
        (
            "quarter-car-force-actuator",
            "kind = \"mpc\"\nouter_rate = 200.0\nforce_max = 3300.0",
            "force_max = 3300 N must be below the inner loop's saturation",
        ),
        (
            "quarter-car-hydraulic",
            "kind = \"lqr\"\nouter_rate = 200.0\nforce_max = 3500.0",
            "force_max = 3500 N must be below the actuator's stall force P_s A = 3468.9 N",
        ),
    ];
    for (model, controller, want) in cases {
        let e = err(model, controller);
        assert!(e.contains(want), "{model} / {controller}: {e}");
        assert!(e.starts_with("<scenario>:"), "not located: {e}");
    }
}
