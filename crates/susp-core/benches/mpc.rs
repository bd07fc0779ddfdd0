//! QP solve time of the MPC per controller sample, horizons 10, 20 and 40, in both QP
//! formulations measured in the same run (target on the project machine: horizon 20 median
//! ≤ 150 µs, p99 ≤ 500 µs).
//!
//! For each horizon and formulation a closed-loop run on the ISO 8608 class C road with 20
//! samples of preview (scenarios/mpc/iso-mpc-preview.toml, horizon and formulation overridden)
//! reports the median, p99 and maximum of the per-sample solve times (`qp_solve_time_*`
//! metrics) and the condensed/sparse ratios, then criterion times one step of each.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use susp_core::control::lq::mpc::{Formulation, QpSolver};
use susp_core::control::{LqWeights, Mpc, MpcConfig};
use susp_core::engine::{self, Hooks};
use susp_core::metrics::MetricValue;
use susp_core::plant::params;
use susp_core::scenario::Scenario;

const SCENARIO: &str = include_str!("../../../scenarios/mpc/iso-mpc-preview.toml");
const FORMULATIONS: [(Formulation, &str); 2] = [
    (Formulation::Sparse, "sparse"),
    (Formulation::Condensed, "condensed"),
];

fn real(v: Option<MetricValue>) -> f64 {
    match v {
        Some(MetricValue::Real(x)) => x,
        other => panic!("not a real metric: {other:?}"),
    }
}

/// (median, p99, max) solve time of a closed-loop run, s.
fn closed_loop(h: usize, formulation: &str) -> [f64; 3] {
    let text = SCENARIO.replace(
        "horizon = 20",
        &format!("horizon = {h}\nformulation = \"{formulation}\""),
    );
    let scn = Scenario::parse(&text, None).expect("shipped scenario");
    let m = engine::run(&scn, &mut [], &mut Hooks::default()).expect("run");
    ["median", "p99", "max"].map(|s| real(m.get(&format!("qp_solve_time_{s}"))))
}

fn bench(c: &mut Criterion) {
    for h in [10usize, 20, 40] {
        let [sparse, condensed] = FORMULATIONS.map(|(_, name)| closed_loop(h, name));
        for ((_, name), t) in FORMULATIONS.iter().zip([sparse, condensed]) {
            println!(
                "horizon {h} {name:>9}: qp_solve_time median {:.1} us, p99 {:.1} us, max {:.1} us",
                t[0] * 1e6,
                t[1] * 1e6,
                t[2] * 1e6
            );
        }
        println!(
            "horizon {h} condensed/sparse: median {:.2}, p99 {:.2}, max {:.2}",
            condensed[0] / sparse[0],
            condensed[1] / sparse[1],
            condensed[2] / sparse[2]
        );
        for (formulation, name) in FORMULATIONS {
            let cfg = MpcConfig {
                weights: LqWeights {
                    accel: 1.0,
                    travel: 1e3,
                    tyre: 1e4,
                    force: 1e-8,
                },
                horizon: h,
                preview: 0,
                force_max: 3000.0,
                force_rate_max: 1e5,
                slack_penalty: 1e4,
                preview_noise: 0.0,
                preview_seed: 0,
                formulation,
                solver: QpSolver::Clarabel,
            };
            let p = params::preset("hashemipour-2014").expect("preset").car;
            let mut mpc = Mpc::new(&p, &cfg, 200.0, Some(0.08), None, 0).expect("design");
            let xi = SVector::from([0.02, 0.3, 0.002, -0.5]);
            c.bench_function(&format!("mpc_step_h{h}_{name}"), |b| {
                b.iter(|| mpc.step(0.0, std::hint::black_box(&xi)))
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
