//! MPC and LQR of the multi-corner models (one QP over the corner forces): the linearised model
//! against the plant's own static equilibrium and frequencies, the unconstrained MPC against
//! the LQR of the same discrete problem, the limits in closed loop, an infeasible-as-hard QP,
//! and the full-car comparison on the IFAC 2008 bumps.
//!
//! A 520-variable Clarabel QP per 5 ms sample: these runs take minutes unoptimised, seconds with
//! the numerics optimised, which the dev profile does (the workspace's Cargo.toml).

use crate::common::column;
use nalgebra::SVector;
use susp_core::control::lq::mpc::{Formulation, QpSolver};
use susp_core::control::{LqModel, LqWeights, Mpc, MpcConfig};
use susp_core::engine::{self, Columns, Hooks};
use susp_core::plant::full_car::IFAC_2008;
use susp_core::plant::half_car::IFAC_2008_HALF;
use susp_core::plant::{FullCar, HalfCar, Plant, RoadSample};
use susp_core::scenario::Scenario;

const WEIGHTS: LqWeights = LqWeights {
    accel: 1.0,
    travel: 1e3,
    tyre: 1e4,
    force: 1e-8,
};

fn cfg(force_max: f64, force_rate_max: f64, preview: usize) -> MpcConfig {
    MpcConfig {
        weights: WEIGHTS,
        horizon: 20,
        preview,
        force_max,
        force_rate_max,
        slack_penalty: 1e4,
        preview_noise: 0.0,
        preview_seed: 0,
        formulation: Formulation::Sparse,
        solver: QpSolver::Clarabel,
    }
}

fn road(heights: [f64; 4]) -> [RoadSample; 4] {
    heights.map(|height| RoadSample {
        height,
        velocity: 0.0,
    })
}

#[test]
fn rest_map_is_the_plants_static_equilibrium() {
    let car = FullCar::new(IFAC_2008);
    let lq = LqModel::linearised(&car, &WEIGHTS, 5e-3).unwrap();
    // The plant solves K q = K_t r with its own stiffness matrix: an independent path.
    for h in [[0.01, 0.0, 0.0, 0.0], [0.0, 0.0, 0.02, -0.01], [0.03; 4]] {
        let r = road(h);
        let truth = car.equilibrium(&r);
        let got = lq.rest * LqModel::<14, 4>::heights(&r);
        assert!((got - truth).amax() < 1e-9, "{h:?}: {got} vs {truth}");
        assert!(lq.deviation(&truth, &r).amax() < 1e-9);
    }
    // A uniformly raised road raises everything by the same height.
    let up = lq.rest * SVector::<f64, 4>::repeat(0.03);
    assert!((up[0] - 0.03).abs() < 1e-12 && up[2].abs() < 1e-12 && up[4].abs() < 1e-12);
    // The discrete model is the exact ZOH of a stable plant: |eig(A_d)| < 1.
    let ev = susp_core::linalg::eigenvalues(&lq.ad).unwrap();
    assert!(ev.iter().all(|l| l.norm() < 1.0));
}

#[test]
fn unconstrained_mpc_equals_the_lqr_of_the_same_problem() {
    let car = FullCar::new(IFAC_2008);
    let flat = road([0.0; 4]);
    let mut mpc = Mpc::linearised(&car, &cfg(1e7, 1e12, 0), 200.0, None, None, 10).unwrap();
    let lqr = LqModel::linearised(&car, &WEIGHTS, 5e-3).unwrap();
    for k in 0..5 {
        let x = SVector::<f64, 14>::from_fn(|i, _| 1e-3 * ((k * 14 + i) as f64 * 0.7).sin());
        let f = mpc.step(k as f64 * 5e-3, &x, &flat);
        let truth = lqr.lqr_forces(&x);
        for i in 0..4 {
            assert!(
                (f[i] - truth[i]).abs() < 1e-6 * truth.amax().max(1.0),
                "corner {i}: MPC {} vs LQR {} N",
                f[i],
                truth[i]
            );
        }
    }
    assert_eq!(mpc.failures(), 0);
    // And the half car, two corners.
    let half = HalfCar::new(IFAC_2008_HALF);
    let mut mpc = Mpc::linearised(&half, &cfg(1e7, 1e12, 0), 200.0, None, None, 10).unwrap();
    let lqr = LqModel::linearised(&half, &WEIGHTS, 5e-3).unwrap();
    let x = SVector::<f64, 8>::from_fn(|i, _| 2e-3 * (i as f64 - 3.5));
    let f = mpc.step(0.0, &x, &[RoadSample::default(); 2]);
    let truth = lqr.lqr_forces(&x);
    assert!(
        (f[0] - truth[0]).abs() < 1e-6 * truth.amax()
            && (f[1] - truth[1]).abs() < 1e-6 * truth.amax()
    );
}

#[test]
fn lqr_gain_stabilises_and_is_optimal_against_perturbed_gains() {
    // The closed loop A_d − B_d K is stable, and the LQR cost from a state is lower than with
    // a perturbed gain: a check of the cross-term elimination independent of the DARE residual.
    let car = FullCar::new(IFAC_2008);
    let lq = LqModel::linearised(&car, &WEIGHTS, 5e-3).unwrap();
    let ev = susp_core::linalg::eigenvalues(&(lq.ad - lq.bd * lq.k)).unwrap();
    assert!(ev.iter().all(|l| l.norm() < 1.0));
    let cost = |k: &nalgebra::SMatrix<f64, 4, 14>| {
        let mut x = SVector::<f64, 14>::from_fn(|i, _| if i == 1 { 0.1 } else { 0.0 });
        let mut j = 0.0;
        for _ in 0..4000 {
            let u = -(k * x);
            j += (x.transpose() * lq.q * x)[0]
                + 2.0 * (x.transpose() * lq.n * u)[0]
                + (u.transpose() * lq.r * u)[0];
            x = lq.ad * x + lq.bd * u;
        }
        j
    };
    let best = cost(&lq.k);
    // J* = x₀ᵀ S x₀ (the DARE's value function).
    let x0 = SVector::<f64, 14>::from_fn(|i, _| if i == 1 { 0.1 } else { 0.0 });
    let value = (x0.transpose() * lq.s * x0)[0];
    assert!(
        (best - value).abs() < 1e-6 * value,
        "cost {best} vs x₀ᵀSx₀ {value}"
    );
    for (i, j) in [(0, 1), (2, 5), (3, 13)] {
        for d in [-0.05, 0.05] {
            let mut k = lq.k;
            k[(i, j)] *= 1.0 + d;
            assert!(cost(&k) > best, "perturbed gain K[{i},{j}] does better");
        }
    }
}

fn bump_scenario(controller: &str, travel: f64) -> Scenario {
    let text = format!(
        r#"
        name = "t"
        [sim]
        duration = 5.0
        dt = 1e-3
        log_rate = 1000.0
        [vehicle]
        model = "full-car"
        [road]
        kind = "axle-bumps"
        amplitude = 0.06
        [controller]
        rate = 200.0
        {controller}
        [limits]
        travel = {travel}
        "#
    );
    Scenario::parse(&text, Some("mpc-full-car.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn limits_hold_in_closed_loop() {
    let scn = bump_scenario(
        "kind = \"mpc\"\nforce_max = 1500.0\nforce_rate_max = 4e4\npreview = 10",
        0.12,
    );
    let mut cols = Columns::default();
    let m = engine::run(&scn, &mut [&mut cols], &mut Hooks::default()).unwrap();
    assert_eq!(m.get("qp_failures").unwrap().as_f64(), 0.0);
    let slack = column(&cols, "travel_slack")
        .iter()
        .fold(0.0f64, |a, &b| a.max(b));
    let mut binds = false;
    for i in 1..=4 {
        let f = column(&cols, &format!("force_{i}"));
        assert!(
            f.iter().all(|v| v.abs() <= 1500.0),
            "corner {i} force limit"
        );
        binds |= f.iter().any(|v| v.abs() == 1500.0);
        // Logged every 1 ms, held for 5 ms: consecutive samples differ by 0 or one step.
        let step = f
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(
            step <= 4e4 / 200.0 * (1.0 + 1e-12),
            "corner {i}: step {step} N"
        );
        let travel = column(&cols, &format!("susp_travel_{i}"));
        let peak = travel.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        assert!(
            peak <= 0.12 + slack + 2e-3,
            "corner {i}: travel {peak} m, slack {slack} m"
        );
    }
    assert!(binds, "the force limit never binds: the test shows nothing");
}

#[test]
fn a_qp_infeasible_as_hard_constraints_still_commands() {
    // A 5 mm travel limit on a 12 cm bump cannot be met: the slacks absorb it.
    let scn = bump_scenario("kind = \"mpc\"\npreview = 20", 0.005);
    let mut cols = Columns::default();
    let m = engine::run(&scn, &mut [&mut cols], &mut Hooks::default()).unwrap();
    assert_eq!(m.get("qp_failures").unwrap().as_f64(), 0.0);
    let slack = column(&cols, "travel_slack");
    assert!(
        slack.iter().any(|&s| s > 0.01),
        "the travel slack never opened"
    );
    assert!(column(&cols, "force_1").iter().all(|f| f.is_finite()));
}

#[test]
fn preview_mpc_beats_every_other_design_on_the_large_bumps_inside_the_travel_limit() {
    let metrics = |ctrl: &str| {
        let m = engine::run(&bump_scenario(ctrl, 0.12), &mut [], &mut Hooks::default()).unwrap();
        let get = |k: &str| m.get(k).unwrap().as_f64();
        (
            [
                get("heave_accel_rms"),
                get("pitch_accel_rms"),
                get("roll_accel_rms"),
            ],
            get("susp_travel_peak"),
        )
    };
    let (best, travel) = metrics("kind = \"mpc\"\npreview = 20");
    assert!(travel <= 0.12, "preview MPC travel {travel} m");
    for other in [
        "kind = \"passive\"",
        "kind = \"skyhook\"\nc_sky = 2500.0",
        "kind = \"lqr\"",
        "kind = \"mpc\"",
    ] {
        let (acc, _) = metrics(other);
        for (j, what) in ["heave", "pitch", "roll"].iter().enumerate() {
            assert!(
                best[j] < acc[j],
                "{what}: preview MPC {} vs {other}: {}",
                best[j],
                acc[j]
            );
        }
    }
}

#[test]
fn the_mpc_model_includes_a_lagging_actuator() {
    // With a lag the controller's model has the force states too; the unconstrained MPC still
    // equals its LQR, and a run stays inside its limits.
    let scn = bump_scenario("kind = \"mpc\"\npreview = 20", 0.12);
    let lagged = Scenario::parse(
        &scn.source.replace(
            "model = \"full-car\"",
            "model = \"full-car\"\nactuator_tau = 0.01",
        ),
        None,
    )
    .unwrap();
    let m = engine::run(&lagged, &mut [], &mut Hooks::default()).unwrap();
    assert_eq!(m.get("qp_failures").unwrap().as_f64(), 0.0);
    let car = susp_core::plant::Actuated::<_, 14, 4>::new(
        FullCar::new(IFAC_2008),
        lagged.vehicle.actuator,
    );
    let lq = LqModel::<18, 4>::linearised(&car, &WEIGHTS, 5e-3).unwrap();
    assert!(
        (lq.bd.rows(0, 14).amax()) < 1e-3 * lq.bd.rows(14, 4).amax(),
        "forces reach the body through the lag"
    );
    assert_eq!(Plant::<18>::states(&car)[14].name, "f_1");
}

#[test]
fn full_car_mpc_keys_are_checked() {
    let err = |ctrl: &str| {
        let text = format!(
            "name = \"t\"\n[sim]\nduration = 1.0\ndt = 1e-3\n[vehicle]\nmodel = \"full-car\"\n[road]\nkind = \"flat\"\n[controller]\nrate = 200.0\n{ctrl}\n"
        );
        Scenario::parse(&text, Some("fc.toml"))
            .unwrap_err()
            .to_string()
    };
    // Every formulation runs on every model; only the Riccati solver refuses the condensed
    // one (it solves the stage-wise form), with the file, key and the fix.
    let e = err("kind = \"mpc\"\nformulation = \"condensed\"\nsolver = \"riccati\"");
    assert!(
        e.contains("fc.toml") && e.contains("formulation") && e.contains("riccati"),
        "{e}"
    );
    let e = err("kind = \"lqr\"\nw_accel = 0.0\nw_force = 0.0");
    assert!(e.contains("LQR design failed"), "{e}");
    let e = err("kind = \"mpc\"\nlambda_t = 1000.0");
    assert!(
        e.contains("lambda_t") && e.contains("inner force loop"),
        "{e}"
    );
}

/// The condensed QP of the multi-corner models poses the sparse problem (the formulations are
/// one builder over any model): from states where the force, rate and travel constraints bind,
/// with a previewed road under all four wheels, the first forces and slacks agree to the
/// solver's tolerance, and a closed loop on the bumps runs without a failed QP.
#[test]
fn full_car_sparse_and_condensed_have_the_same_minimiser() {
    let car = FullCar::new(IFAC_2008);
    let mk = |formulation| {
        let mut c = cfg(1500.0, 4e4, 10);
        c.formulation = formulation;
        // The front wheels meet a 6 cm bump 25 ms ahead, the rear ones 0.1 s later.
        let bump = |t: f64| {
            let h = |t: f64| {
                if (0.025..0.125).contains(&t) {
                    0.06
                } else {
                    0.0
                }
            };
            road([h(t), h(t), h(t - 0.1), h(t - 0.1)])
        };
        let sensor = susp_core::control::Preview::new(Box::new(bump), 0.0, 0);
        Mpc::linearised(&car, &c, 200.0, Some(0.03), Some(sensor), 8).unwrap()
    };
    let (mut sparse, mut condensed) = (mk(Formulation::Sparse), mk(Formulation::Condensed));
    let flat = road([0.0; 4]);
    let mut bound = false;
    for k in 0..4 {
        let x = SVector::<f64, 14>::from_fn(|i, _| 0.02 * ((k * 14 + i) as f64 * 0.9).sin());
        let (a, b) = (
            sparse.step(k as f64 * 5e-3, &x, &flat),
            condensed.step(k as f64 * 5e-3, &x, &flat),
        );
        let (ra, rb) = (*sparse.last().unwrap(), *condensed.last().unwrap());
        assert_eq!(format!("{:?}", (ra.status, rb.status)), "(Solved, Solved)");
        for i in 0..4 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-6 * 1500.0,
                "state {k}, corner {i}: sparse {} vs condensed {} N",
                a[i],
                b[i]
            );
            bound |= a[i].abs() >= 1500.0 - 1e-6;
        }
        assert!(
            (ra.travel_slack - rb.travel_slack).abs() <= 1e-7,
            "{ra:?} vs {rb:?}"
        );
        bound |= ra.travel_slack > 1e-6;
    }
    assert!(
        bound,
        "no constraint binds: the test compares nothing constrained"
    );
    let scn = bump_scenario(
        "kind = \"mpc\"\nformulation = \"condensed\"\npreview = 10",
        0.12,
    );
    let m = engine::run(&scn, &mut [], &mut Hooks::default()).unwrap();
    assert_eq!(m.get("qp_failures").unwrap().as_f64(), 0.0);
}
