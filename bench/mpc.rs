//! QP solve time of the MPC per controller sample: Clarabel (sparse and condensed) against the
//! Riccati interior-point solver (`solver = "riccati"`), measured in the same run (targets on
//! the project machine: quarter car horizon 20 median ≤ 150 µs, p99 ≤ 500 µs; full car
//! horizon 20 median ≤ 1 ms, p99 ≤ 3 ms).
//!
//! Quarter car, horizons 10, 20 and 40: a closed-loop run on the ISO 8608 class C road with 20
//! samples of preview (scenarios/mpc/iso-mpc-preview.toml, horizon, formulation and solver
//! overridden). Full car, horizon 20: the IFAC 2008 bumps with preview
//! (scenarios/mpc/full-car-bump-mpc-preview.toml). Each run reports the median, p99 and
//! maximum of the per-sample solve times (`qp_solve_time_*` metrics); the ratios are
//! riccati / clarabel-sparse. Then criterion times one quarter-car step of each.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use susp_core::control::lq::mpc::{Formulation, QpSolver};
use susp_core::control::lq::outer::LqLaw;
use susp_core::control::{LqWeights, Mpc, MpcConfig};
use susp_core::engine::{self, Hooks};
use susp_core::metrics::MetricValue;
use susp_core::plant::params;
use susp_core::scenario::Scenario;

const QUARTER: &str = include_str!("../scenarios/mpc/iso-mpc-preview.toml");
const FULL_CAR: &str = include_str!("../scenarios/mpc/full-car-bump-mpc-preview.toml");
/// (formulation, solver) as the scenario keys spell them.
const SOLVERS: [(&str, &str); 3] = [
    ("sparse", "clarabel"),
    ("condensed", "clarabel"),
    ("sparse", "riccati"),
];

fn real(v: Option<MetricValue>) -> f64 {
    match v {
        Some(MetricValue::Real(x)) => x,
        other => panic!("not a real metric: {other:?}"),
    }
}

/// (median, p99, max) solve time of a closed-loop run of `text` with `keys` added to its
/// `[controller]`, s.
fn closed_loop(text: &str, keys: &str) -> [f64; 3] {
    let text = text.replacen("kind = \"mpc\"", &format!("kind = \"mpc\"\n{keys}"), 1);
    let scn = Scenario::parse(&text, None).expect("shipped scenario");
    let m = engine::run(&scn, &mut [], &mut Hooks::default()).expect("run");
    ["median", "p99", "max"].map(|s| real(m.get(&format!("qp_solve_time_{s}"))))
}

fn print(case: &str, name: &str, t: [f64; 3]) {
    println!(
        "{case} {name:>18}: qp_solve_time median {:8.1} us, p99 {:8.1} us, max {:8.1} us",
        t[0] * 1e6,
        t[1] * 1e6,
        t[2] * 1e6
    );
}

fn ratios(case: &str, what: &str, a: [f64; 3], b: [f64; 3]) {
    println!(
        "{case} {what}: median {:.3}, p99 {:.3}, max {:.3}",
        a[0] / b[0],
        a[1] / b[1],
        a[2] / b[2]
    );
}

fn bench(c: &mut Criterion) {
    for h in [10usize, 20, 40] {
        let case = format!("quarter H={h}");
        let t = SOLVERS.map(|(f, s)| {
            let keys = format!("horizon = {h}\nformulation = \"{f}\"\nsolver = \"{s}\"");
            closed_loop(&QUARTER.replace("horizon = 20\n", ""), &keys)
        });
        for ((f, s), t) in SOLVERS.iter().zip(t) {
            print(&case, &format!("{s} {f}"), t);
        }
        ratios(&case, "condensed/sparse (clarabel)", t[1], t[0]);
        ratios(&case, "riccati/clarabel sparse", t[2], t[0]);
    }
    let case = "full car H=20";
    let clarabel = closed_loop(FULL_CAR, "solver = \"clarabel\"");
    let riccati = closed_loop(FULL_CAR, "solver = \"riccati\"");
    print(case, "clarabel sparse", clarabel);
    print(case, "riccati", riccati);
    ratios(case, "riccati/clarabel sparse", riccati, clarabel);

    for (formulation, solver, name) in [
        (Formulation::Sparse, QpSolver::Clarabel, "clarabel"),
        (Formulation::Sparse, QpSolver::Riccati, "riccati"),
    ] {
        let cfg = MpcConfig {
            weights: LqWeights {
                accel: 1.0,
                travel: 1e3,
                tyre: 1e4,
                force: 1e-8,
            },
            horizon: 20,
            preview: 0,
            force_max: 3000.0,
            force_rate_max: 1e5,
            slack_penalty: 1e4,
            preview_noise: 0.0,
            preview_seed: 0,
            formulation,
            solver,
        };
        let p = params::preset("hashemipour-2014").expect("preset").car;
        let mut mpc = Mpc::new(&p, &cfg, 200.0, Some(0.08), None, 0).expect("design");
        let xi = SVector::from([0.02, 0.3, 0.002, -0.5]);
        c.bench_function(&format!("mpc_step_h20_{name}"), |b| {
            b.iter(|| mpc.force(0.0, std::hint::black_box(&xi)))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
