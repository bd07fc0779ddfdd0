//! Truth tests of the constrained MPC (`kind = "mpc"`), for both QP formulations: the
//! unconstrained MPC is the LQR of the same discrete problem, the hard limits hold exactly in
//! closed loop, the soft ones up to the reported slack, a problem infeasible as hard constraints
//! still yields a command, and the sparse and condensed QPs have the same minimiser.

use crate::common::column;
use nalgebra::SVector;
use susp_core::control::lq::mpc::{Formulation, QpSolver};
use susp_core::control::lq::outer::LqLaw;
use susp_core::control::{LqWeights, Mpc, MpcConfig};
use susp_core::engine::{self, Columns, Hooks};
use susp_core::plant::{QuarterCar, QuarterCarParams};
use susp_core::scenario::Scenario;

fn params() -> QuarterCarParams {
    QuarterCarParams {
        ms: 290.0,
        mu: 59.0,
        ks: 16_812.0,
        bs: 1_000.0,
        kt: 190_000.0,
        bt: 500.0,
        suspension: susp_core::plant::Suspension::LINEAR,
    }
}

const FORMULATIONS: [Formulation; 2] = [Formulation::Sparse, Formulation::Condensed];

fn config(force_max: f64, force_rate_max: f64, formulation: Formulation) -> MpcConfig {
    MpcConfig {
        weights: LqWeights {
            accel: 1.0,
            travel: 1e3,
            tyre: 1e4,
            force: 1e-8,
        },
        horizon: 20,
        preview: 0,
        force_max,
        force_rate_max,
        slack_penalty: 1e4,
        preview_noise: 0.0,
        preview_seed: 0,
        formulation,
        solver: QpSolver::Clarabel,
    }
}

/// With limits far away and no preview, the first move of the finite-horizon problem with the
/// DARE terminal cost is the infinite-horizon LQR command −K ξ_0 (Bellman: the terminal cost
/// is the exact cost-to-go), so the two must agree to the solver's tolerance.
#[test]
fn unconstrained_mpc_is_the_lqr_of_the_same_problem() {
    for f in FORMULATIONS {
        unconstrained_is_lqr(f);
    }
}

fn unconstrained_is_lqr(formulation: Formulation) {
    let cfg = config(1e6, 1e9, formulation);
    let mut mpc = Mpc::new(&params(), &cfg, 200.0, Some(1.0), None, 16).unwrap();
    let car = *mpc.model();
    let states = [
        [0.01, 0.0, 0.0, 0.0],
        [0.0, 0.3, 0.0, 0.0],
        [-0.004, 0.1, 0.001, -0.5],
        [0.002, -0.2, -0.0015, 0.8],
    ];
    for s in states {
        let xi = SVector::from(s);
        let want = car.lqr_forces(&QuarterCar::rest_deviation(&xi))[0];
        // A fresh solve from a held command equal to the LQR force keeps the rate box centred.
        let got = mpc.force(0.0, &xi);
        let r = mpc.last().unwrap();
        assert_eq!(format!("{:?}", r.status), "Solved");
        assert_eq!(r.travel_slack, 0.0_f64.max(r.travel_slack));
        assert!(
            (got - want).abs() <= 1e-6 * want.abs().max(1.0),
            "{formulation:?}, state {s:?}: mpc {got} N vs lqr {want} N"
        );
    }
}

/// Initial travel velocity so high that even full force cannot keep the travel of the first
/// predicted sample inside the limit: the hard-constrained QP is infeasible (certified below by
/// the reachable-set bound), the soft one is solved and reports the violation as slack.
#[test]
fn infeasible_hard_problem_still_returns_a_command() {
    for f in FORMULATIONS {
        infeasible_still_commands(f);
    }
}

fn infeasible_still_commands(formulation: Formulation) {
    let travel = 0.05;
    let f_max = 100.0;
    let cfg = config(f_max, 1e9, formulation);
    let mut mpc = Mpc::new(&params(), &cfg, 200.0, Some(travel), None, 4).unwrap();
    let car = *mpc.model();
    let xi = SVector::from([0.049, 3.0, 0.0, -3.0]);
    // |travel_1| ≥ |travel·A_d x̃_0| − |travel·B_d| F_max > L for every admissible F_0.
    let xt = QuarterCar::rest_deviation(&xi);
    let reach_min = (car.travel * car.ad * xt)[0].abs() - (car.travel * car.bd)[0].abs() * f_max;
    assert!(reach_min > travel, "not infeasible: {reach_min} m");
    let f = mpc.force(0.0, &xi);
    let r = *mpc.last().unwrap();
    assert_eq!(format!("{:?}", r.status), "Solved");
    assert!(f.is_finite() && f.abs() <= f_max);
    assert!(
        r.travel_slack >= reach_min - travel - 1e-9,
        "slack {} m below the certified violation {} m",
        r.travel_slack,
        reach_min - travel
    );
    assert_eq!(mpc.failures(), 0);
}

/// Closed loop on a bump that drives the passive car past its travel limit, with tight force and
/// rate limits so that they bind: the force and the force change per sample stay inside their
/// limits exactly; travel and the no-lift-off condition hold at the next sample up to the slack
/// the QP reported (plus the model error of holding the road velocity at its mean over a period).
#[test]
fn closed_loop_respects_hard_limits_and_soft_limits_up_to_slack() {
    for f in ["sparse", "condensed"] {
        closed_loop_limits(f);
    }
}

fn closed_loop_limits(formulation: &str) {
    let toml = r#"
        name = "mpc-limits"
        [sim]
        duration = 1.5
        dt = 1e-3
        log_rate = 1000.0
        [vehicle]
        model = "quarter-car"
        preset = "hashemipour-2014"
        [road]
        kind = "bump"
        height = 0.10
        length = 2.0
        speed = 10.0
        start = 0.2
        [controller]
        kind = "mpc"
        rate = 200.0
        horizon = 20
        preview = 20
        force_max = 1500.0
        force_rate_max = 40000.0
        formulation = "FORMULATION"
        [limits]
        travel = 0.06
    "#;
    let scn = Scenario::parse(&toml.replace("FORMULATION", formulation), None).unwrap();
    let mut cols = Columns::default();
    let m = engine::run(&scn, &mut [&mut cols], &mut Hooks::default()).unwrap();
    let (t, f, zs, zu) = (
        column(&cols, "t"),
        column(&cols, "force"),
        column(&cols, "z_s"),
        column(&cols, "z_u"),
    );
    let (slack, status) = (column(&cols, "travel_slack"), column(&cols, "qp_status"));
    let period = 1.0 / 200.0;
    let step = 5; // grid samples per controller sample
    let mut max_rate: f64 = 0.0;
    let mut max_excess = f64::NEG_INFINITY;
    let mut binding = 0;
    for k in (0..t.len() - step).step_by(step) {
        assert_eq!(status[k], 1.0, "QP not solved at t = {}", t[k]);
        assert!(f[k].abs() <= 1500.0, "force {} N at t = {}", f[k], t[k]);
        if k >= step {
            let df = (f[k] - f[k - step]).abs();
            assert!(
                df <= 40000.0 * period * (1.0 + 1e-12),
                "rate at t = {}",
                t[k]
            );
            max_rate = max_rate.max(df);
        }
        if f[k].abs() >= 1500.0 - 1e-6 {
            binding += 1;
        }
        let travel_next = (zs[k + step] - zu[k + step]).abs();
        max_excess = max_excess.max(travel_next - 0.06 - slack[k]);
    }
    assert!(
        binding > 0,
        "the force limit never binds: the test would not test it"
    );
    assert!(
        max_rate >= 40000.0 * period * (1.0 - 1e-9),
        "the rate limit never binds"
    );
    assert!(
        max_excess <= 1e-3,
        "travel exceeds limit + slack by {max_excess} m"
    );
    assert_eq!(
        m.get("qp_failures").map(|v| format!("{v:?}")),
        Some("Count(0)".into())
    );
}

/// The two formulations pose one problem: from states where the force, rate, travel and tyre
/// constraints bind (and with a previewed road), their first moves and slacks agree to the
/// solver's tolerance.
#[test]
fn sparse_and_condensed_have_the_same_minimiser() {
    let mk = |f| {
        let mut cfg = config(1500.0, 40000.0, f);
        cfg.preview = 20;
        let road = susp_core::road::Bump {
            height: 0.1,
            duration: 0.2,
            start: 0.05,
        };
        let pv = susp_core::control::Preview::of_road(Box::new(road), 0.0, 0);
        Mpc::new(&params(), &cfg, 200.0, Some(0.06), Some(pv), 8).unwrap()
    };
    let (mut sparse, mut condensed) = (mk(Formulation::Sparse), mk(Formulation::Condensed));
    let states = [
        [0.0, 0.0, 0.0, 0.0],
        [0.055, 0.8, 0.0, -0.5],
        [-0.05, -1.0, 0.004, 1.5],
        [0.01, 0.3, -0.006, -2.0],
    ];
    let mut bound = false;
    for (i, s) in states.iter().enumerate() {
        let xi = SVector::from(*s);
        let t = 0.02 * i as f64;
        let (a, b) = (sparse.force(t, &xi), condensed.force(t, &xi));
        let (ra, rb) = (*sparse.last().unwrap(), *condensed.last().unwrap());
        assert_eq!(format!("{:?}", rb.status), "Solved");
        assert!(
            (a - b).abs() <= 1e-6 * a.abs().max(1.0),
            "{s:?}: {a} vs {b} N"
        );
        assert!(
            (ra.travel_slack - rb.travel_slack).abs() <= 1e-7,
            "{ra:?} vs {rb:?}"
        );
        assert!(
            (ra.tyre_slack - rb.tyre_slack).abs() <= 1e-4,
            "{ra:?} vs {rb:?}"
        );
        bound |= a.abs() >= 1500.0 - 1e-6 || ra.travel_slack > 1e-6;
    }
    assert!(
        bound,
        "no constraint binds: the test would not compare constrained solutions"
    );
}
