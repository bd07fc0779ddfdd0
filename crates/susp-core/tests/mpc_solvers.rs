//! The Riccati interior-point solver (`solver = "riccati"`) against Clarabel, the reference, on
//! every MPC test problem: each shipped MPC scenario of scenarios/mpc/ (quarter car and full
//! car, with and without preview, bump and ISO road; the full car's force and rate limits
//! bind on its bumps) and quarter-car variants whose force, rate and travel limits all bind
//! (the travel limit infeasible as a hard constraint on the bump, so the slack carries the
//! violation). Not covered: the full car with those tight limits, where one sample's QP
//! (t = 0.735 s) stalls in the Riccati solver (iteration limit; the MPC falls back to the
//! clamped LQR there).
//!
//! Per sample: the loop is closed by the Clarabel MPC, and a second MPC on the Riccati solver
//! solves the same sample's QP — the same measured state, the same preview (its own sensor on
//! the same seeded road) and the same held command (`hold`) — so the two QPs are identical;
//! their first moves must agree to 1e-6 of F_max (measured: ≤ 8e-10 on the quarter car,
//! ≤ 5e-7 on the full car), Clarabel solving at 1e-12 (see `REFERENCE_TOL`). Then every
//! closed-loop metric of the two runs through the engine (the scenario with `solver` set, each
//! solver at its default tolerance) must agree to `METRICS_TOL` (solve times excepted).
//!
//! Clarabel at 1e-12 over thousands of samples, and its 520-variable full-car QP, would take
//! minutes unoptimised; the dev profile compiles the numerics optimised (the workspace's
//! Cargo.toml), so every comparison runs under plain `cargo test`.

use clarabel::solver::SolverStatus;
use susp_core::SimError;
use susp_core::control::lq::mpc::QpSolver;
use susp_core::control::{Context, Controller, Mpc, MpcConfig, Preview};
use susp_core::engine::multi_corner::{FULL_CAR_WHEELS, corner_road};
use susp_core::engine::{self, Hooks, build_road, simulate};
use susp_core::metrics::{MetricSet, MetricValue};
use susp_core::plant::{Actuated, FullCar, QuarterCar};
use susp_core::scenario::{BodyParams, ControllerKind, LqDesign, LqSpec, Scenario};
use susp_core::signal::SignalInfo;

/// First moves must agree to this fraction of F_max.
const FIRST_MOVE_TOL: f64 = 1e-6;
/// Clarabel's tolerance in the first-move comparison: at its default (gap 1e-8) an
/// interior-point iterate is within O(√gap) ≈ 1e-4 of the minimiser where a constraint is
/// weakly active, so the reference solves tighter.
const REFERENCE_TOL: f64 = 1e-12;
/// Closed-loop metrics of the engine's runs (each solver at its default tolerance) agree to
/// this, relative: Clarabel's default gap tolerance 1e-8 leaves its first moves up to
/// ≈ 4e-4 F_max from the minimiser near weakly active constraints on the full car (measured
/// against itself at 1e-12), which the closed loop carries into the metrics.
const METRICS_TOL: f64 = 2e-3;
/// The Riccati solver runs at its shipped tolerance (ε = 1e-9, ε_gap = 1e-12).
const RICCATI_TOL: f64 = 1e-9;

fn scenario(file: &str, edit: &[(&str, &str)]) -> Scenario {
    let path = format!(
        "{}/../../scenarios/mpc/{file}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edit {
        assert!(text.contains(from), "{file}: no `{from}`");
        text = text.replacen(from, to, 1);
    }
    Scenario::parse(&text, None).unwrap()
}

/// The tight variant of `file`: force and rate limits that bind on the bump, and a travel limit
/// `travel` (m) the bump cannot meet with these forces (soft: the slack takes the rest).
fn tight(file: &str, travel: f64) -> Scenario {
    let path = format!(
        "{}/../../scenarios/mpc/{file}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let old = text
        .lines()
        .find(|l| l.starts_with("travel = "))
        .expect("a travel limit")
        .to_owned();
    let new = format!("travel = {travel}");
    let limits = "kind = \"mpc\"\nforce_max = 1200.0\nforce_rate_max = 3e4";
    scenario(
        file,
        &[("kind = \"mpc\"", limits), (old.as_str(), new.as_str())],
    )
}

fn mpc_spec(scn: &Scenario) -> (MpcConfig, &susp_core::scenario::LqProblem) {
    let ControllerKind::Lq(LqSpec {
        law: LqDesign::Mpc { cfg, design },
        ..
    }) = &*scn.controller.kind
    else {
        panic!("{}: an mpc scenario", scn.name);
    };
    (*cfg, design)
}

fn with_solver(cfg: MpcConfig, solver: QpSolver) -> MpcConfig {
    MpcConfig { solver, ..cfg }
}

fn rate(scn: &Scenario) -> f64 {
    scn.controller.rate.unwrap_or(1.0 / scn.sim.dt)
}

/// What a comparison saw: samples, the largest first-move difference / F_max, and how often
/// each limit was active in the Clarabel solution (so that a test cannot pass on idle limits).
#[derive(Debug, Default)]
struct Seen {
    samples: usize,
    /// Samples where Clarabel, at the tight tolerance, stopped short of it (`AlmostSolved` at
    /// reduced accuracy, or `NumericalError`) and was not compared.
    unsolved_reference: usize,
    worst: f64,
    force_active: usize,
    rate_active: usize,
    slack_active: usize,
}

impl Seen {
    /// One sample: Riccati must have solved; with Clarabel solved too, each (Clarabel,
    /// Riccati, held) first-move triple is compared.
    fn sample(
        &mut self,
        statuses: [SolverStatus; 2],
        moves: &[(f64, f64, f64)],
        limits: (f64, f64),
        slack: bool,
    ) {
        assert_eq!(statuses[1], SolverStatus::Solved, "riccati");
        if statuses[0] != SolverStatus::Solved {
            self.unsolved_reference += 1;
            return;
        }
        for &(a, b, held) in moves {
            self.add(a, b, held, limits.0, limits.1, slack);
        }
    }

    fn add(&mut self, a: f64, b: f64, held: f64, force_max: f64, step: f64, slack: bool) {
        self.samples += 1;
        self.worst = self.worst.max((a - b).abs() / force_max);
        let eps = 1e-6 * force_max;
        self.force_active += usize::from(a.abs() > force_max - eps);
        self.rate_active += usize::from((a - held).abs() > step - eps);
        self.slack_active += usize::from(slack);
    }
}

/// The quarter-car MPC pair: Clarabel closes the loop, Riccati solves the same QPs.
struct QuarterTwin {
    main: Mpc<4, 1>,
    other: Mpc<4, 1>,
    /// F_max and Ḟ_max T, N.
    limits: (f64, f64),
    seen: Seen,
}

impl Controller<4, QuarterCar> for QuarterTwin {
    fn update(&mut self, cx: &Context<'_, 4, QuarterCar>) -> Result<f64, SimError> {
        let held = Controller::<4, QuarterCar>::desired_force(&self.main).unwrap();
        self.other.hold([held]);
        let f = self.main.update(cx)?;
        self.other.update(cx)?;
        let (a, b) = (self.main.last().unwrap(), self.other.last().unwrap());
        let slack = a.travel_slack > 1e-6 || a.tyre_slack > 1e-3;
        let ((_, fa), (_, fb)) = (self.main.qp_forces(), self.other.qp_forces());
        let moves = [(fa[0], fb[0], held)];
        self.seen
            .sample([a.status, b.status], &moves, self.limits, slack);
        Ok(f)
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &[]
    }
    fn signal_values(&self, _: &mut [f64]) {}
}

fn quarter_twin(scn: &Scenario) -> Seen {
    let (cfg, design) = mpc_spec(scn);
    let car = design.quarter().unwrap();
    let build = |solver, tol| {
        let preview = (cfg.preview > 0)
            .then(|| Preview::of_road(build_road(&scn.road), cfg.preview_noise, cfg.preview_seed));
        let updates = (scn.sim.duration * rate(scn)).ceil() as usize + 1;
        let mut mpc = Mpc::designed(
            car,
            &with_solver(cfg, solver),
            scn.travel_limit,
            preview,
            updates,
        );
        mpc.set_tolerance(tol);
        mpc
    };
    let mut twin = QuarterTwin {
        main: build(QpSolver::Clarabel, REFERENCE_TOL),
        other: build(QpSolver::Riccati, RICCATI_TOL),
        limits: (cfg.force_max, cfg.force_rate_max / rate(scn)),
        seen: Seen::default(),
    };
    let plant = QuarterCar { p: scn.vehicle.car };
    let mut road = build_road(&scn.road);
    let own = simulate(
        &scn.config,
        &plant,
        &mut twin,
        |t| road.sample(t),
        &mut [],
        &mut Hooks::default(),
    )
    .unwrap();
    // The harness is the engine's run of the same scenario (same plant, road and law).
    let engine = engine::run(scn, &mut [], &mut Hooks::default()).unwrap();
    same_run(&own, &engine, &scn.name);
    twin.seen
}

/// The full car behind ideal corner actuators (as in the shipped scenarios).
type Car = Actuated<FullCar, 14, 4>;

/// The full-car MPC pair.
struct CornerTwin {
    main: Mpc<14, 4>,
    other: Mpc<14, 4>,
    held: [f64; 4],
    /// F_max and Ḟ_max T, N.
    limits: (f64, f64),
    seen: Seen,
}

impl Controller<14, Car> for CornerTwin {
    fn update(&mut self, cx: &Context<'_, 14, Car>) -> Result<[f64; 4], SimError> {
        self.other.hold(self.held);
        let f = self.main.update(cx)?;
        self.other.update(cx)?;
        let ((sa, a), (sb, b)) = (self.main.qp_forces(), self.other.qp_forces());
        let moves: [(f64, f64, f64); 4] = core::array::from_fn(|i| (a[i], b[i], self.held[i]));
        self.seen.sample([sa, sb], &moves, self.limits, false);
        self.held = f;
        Ok(f)
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &[]
    }
    fn signal_values(&self, _: &mut [f64]) {}
}

fn full_car_twin(scn: &Scenario) -> Seen {
    let (cfg, design) = mpc_spec(scn);
    let lq = *design.corners::<14, 4>().unwrap();
    let Some(BodyParams::Full(p)) = scn.vehicle.body else {
        panic!("a full car");
    };
    let road = || corner_road(&scn.road, FULL_CAR_WHEELS, p.a + p.b, p.c + p.d);
    let build = |solver, tol| {
        let sensor = (cfg.preview > 0)
            .then(|| Preview::new(Box::new(road()), cfg.preview_noise, cfg.preview_seed));
        let updates = (scn.sim.duration * rate(scn)).ceil() as usize + 1;
        let mut mpc = Mpc::designed(
            &lq,
            &with_solver(cfg, solver),
            scn.travel_limit,
            sensor,
            updates,
        );
        mpc.set_tolerance(tol);
        mpc
    };
    let mut twin = CornerTwin {
        main: build(QpSolver::Clarabel, REFERENCE_TOL),
        other: build(QpSolver::Riccati, RICCATI_TOL),
        held: [0.0; 4],
        limits: (cfg.force_max, cfg.force_rate_max / rate(scn)),
        seen: Seen::default(),
    };
    let plant = Actuated::new(FullCar::new(p), scn.vehicle.actuator);
    let own = simulate(
        &scn.config,
        &plant,
        &mut twin,
        road(),
        &mut [],
        &mut Hooks::default(),
    )
    .unwrap();
    let engine = engine::run(scn, &mut [], &mut Hooks::default()).unwrap();
    same_run(&own, &engine, &scn.name);
    twin.seen
}

/// The harness closes the same loop as the engine (same plant, road and law; a sanity check
/// only, to 2 %: its Clarabel solves at 1e-12, and the samples where that fails fall back to
/// the LQR, which the engine's run at the default tolerance does not).
fn same_run(own: &MetricSet, engine: &MetricSet, name: &str) {
    let (a, b) = (
        real(own, "sprung_accel_rms"),
        real(engine, "sprung_accel_rms"),
    );
    assert!(
        (a - b).abs() < 2e-2 * b,
        "{name}: harness {a} vs engine {b}"
    );
}

fn real(m: &MetricSet, name: &str) -> f64 {
    m.get(name).map_or(f64::NAN, |v| v.as_f64())
}

/// Every metric of the engine's run with each solver, to `tol` relative (solve times aside).
fn metrics_agree(scn: &Scenario, tol: f64) {
    let text = scn
        .source
        .replacen("kind = \"mpc\"", "kind = \"mpc\"\nsolver = \"riccati\"", 1);
    let ric = Scenario::parse(&text, None).unwrap();
    assert_eq!(mpc_spec(&ric).0.solver, QpSolver::Riccati);
    let a = engine::run(scn, &mut [], &mut Hooks::default()).unwrap();
    let b = engine::run(&ric, &mut [], &mut Hooks::default()).unwrap();
    let (mut compared, mut worst) = (0, (0.0f64, ""));
    for m in a.as_slice() {
        if m.name.starts_with("qp_solve_time") {
            continue;
        }
        let (x, y) = (m.value.as_f64(), real(&b, m.name));
        let scale = x.abs().max(y.abs()).max(1e-12);
        assert!(
            (x - y).abs() <= tol * scale || matches!(m.value, MetricValue::Bool(_)) && x == y,
            "{}: {} = {x} (clarabel) vs {y} (riccati)",
            scn.name,
            m.name
        );
        compared += 1;
        if (x - y).abs() / scale > worst.0 {
            worst = ((x - y).abs() / scale, m.name);
        }
    }
    eprintln!(
        "{}: metrics agree to {:.1e} relative (worst {})",
        scn.name, worst.0, worst.1
    );
    assert!(compared > 10, "{}: {compared} metrics", scn.name);
    assert_eq!(real(&b, "qp_failures"), 0.0, "{}", scn.name);
}

fn check(scn: &Scenario, seen: &Seen) {
    eprintln!("{}: {seen:?}", scn.name);
    assert!(seen.samples > 100, "{}: {seen:?}", scn.name);
    assert!(
        seen.unsolved_reference * 50 < seen.samples,
        "{}: {seen:?}",
        scn.name
    );
    assert!(
        seen.worst <= FIRST_MOVE_TOL,
        "{}: first moves differ by {:e} of F_max",
        scn.name,
        seen.worst
    );
}

const QUARTER: [&str; 5] = [
    "bump-mpc",
    "bump-mpc-preview",
    "bump-mpc-preview-long",
    "iso-mpc",
    "iso-mpc-preview",
];

#[test]
fn quarter_car_first_moves_agree_on_every_mpc_scenario() {
    for file in QUARTER {
        let scn = scenario(file, &[]);
        check(&scn, &quarter_twin(&scn));
    }
}

#[test]
fn quarter_car_first_moves_agree_with_every_limit_binding() {
    for file in ["bump-mpc", "bump-mpc-preview"] {
        let scn = tight(file, 0.05);
        let seen = quarter_twin(&scn);
        check(&scn, &seen);
        assert!(
            seen.force_active > 0 && seen.rate_active > 0 && seen.slack_active > 0,
            "{}: limits idle {seen:?}",
            scn.name
        );
    }
}

#[test]
fn quarter_car_closed_loop_metrics_agree() {
    for file in QUARTER.iter().chain(&[
        "bump-mpc-force-actuator",
        "bump-mpc-preview-force-actuator",
        "bump-mpc-hydraulic",
        "bump-mpc-preview-hydraulic",
    ]) {
        metrics_agree(&scenario(file, &[]), METRICS_TOL);
    }
    metrics_agree(&tight("bump-mpc-preview", 0.05), METRICS_TOL);
}

#[test]
fn full_car_first_moves_agree() {
    for scn in [
        scenario("full-car-bump-mpc", &[]),
        scenario("full-car-bump-mpc-preview", &[]),
    ] {
        let seen = full_car_twin(&scn);
        check(&scn, &seen);
        assert!(
            seen.force_active > 0 && seen.rate_active > 0,
            "{}: {seen:?}",
            scn.name
        );
    }
}

#[test]
fn full_car_closed_loop_metrics_agree() {
    for scn in [
        scenario("full-car-bump-mpc", &[]),
        scenario("full-car-bump-mpc-preview", &[]),
    ] {
        metrics_agree(&scn, METRICS_TOL);
    }
}

/// A quick debug-build check of the full-car adapter on its own: the Riccati MPC's closed loop
/// meets its hard limits and reports no failures (the comparison with Clarabel is above).
#[test]
fn full_car_riccati_mpc_runs_within_its_limits() {
    let scn = scenario(
        "full-car-bump-mpc-preview",
        &[("kind = \"mpc\"", "kind = \"mpc\"\nsolver = \"riccati\"")],
    );
    let m = engine::run(&scn, &mut [], &mut Hooks::default()).unwrap();
    assert_eq!(real(&m, "qp_failures"), 0.0);
    assert!(real(&m, "actuator_force_peak") <= 3000.0 + 1e-9);
    assert!(real(&m, "susp_travel_peak") < 0.12);
}
