//! ns per RK4 step of the hydraulic quarter car (sine road, sine valve command): the whole
//! engine (scenario → `engine::run`, logging off, metrics on) next to a hand-written loop of the
//! same model in the same run, so the two are compared on the same machine state; and the
//! engine on an ISO 8608 road (harmonic, class A at 20 m/s: classes B and C drive this open-loop valve
//! past the supply pressure), whose target is ≤ 1.2× the sine road.
//!
//! Run: `cargo bench -p susp-core --bench engine`.
//!
//! Instructions per step, load-independent (the README's callgrind counts): the bench binary
//! with `--once <engine|hand|iso> <seconds>` runs that case once, for that many simulated
//! seconds, and exits; the count per step is (a 2 s run − a 1 s run) / 10⁴ steps, which cancels
//! the start-up and the parse:
//!
//! ```text
//! cargo bench -p susp-core --bench engine --no-run     # prints the binary's path, BIN
//! valgrind --tool=callgrind BIN --once engine 2        # and 1; likewise hand, iso
//! ```

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group};
use susp_core::engine::{self, Hooks};
use susp_core::scenario::Scenario;

const SCENARIO: &str = r#"
name = "bench-hydraulic-sine"
[sim]
duration = 10.0
dt = 1e-4
method = "rk4"
[vehicle]
model = "quarter-car-hydraulic"
preset = "alleyne-hedrick"
[road]
kind = "sine"
amplitude = 0.0127
frequency = 2.0
[controller]
kind = "open-loop"
waveform = "sine"
amplitude = 5e-4
frequency = 2.0
"#;

/// The `[road]` of [`SCENARIO`] and its ISO 8608 replacement.
const SINE_ROAD: &str = "kind = \"sine\"\namplitude = 0.0127\nfrequency = 2.0\n";
const ISO_ROAD: &str = "kind = \"iso8608\"\nclass = \"A\"\nspeed = 20.0\n";

/// The model written out by hand with plain arrays: what a user would code without susp, with the
/// physics the engine's default plant has (a tyre that cannot pull, the orifice flow valid at
/// every pressure drop with its laminar band; the seal friction, stroke and command limits are
/// off in this preset, and the engine's kernel for such a plant leaves their tests out too).
/// Road and valve waveforms take their parameters at run time, as the engine's do, so the
/// compiler cannot fold the two sines into one.
mod hand {
    use std::f64::consts::TAU;

    const MS: f64 = 290.0;
    const MU: f64 = 59.0;
    const KS: f64 = 16_812.0;
    const BS: f64 = 1_000.0;
    const KT: f64 = 190_000.0;
    const A: f64 = 3.35e-4;
    const PS: f64 = 10_342_500.0;
    const ALPHA: f64 = 4.515e13;
    const BETA: f64 = 1.0;
    const GAMMA: f64 = 1.545e9;
    const TAU_V: f64 = 1.0 / 30.0;
    /// Static tyre load (m_s + m_u) g, N.
    const W: f64 = (MS + MU) * 9.806_65;
    /// Half-width of the orifice's laminar band, Pa.
    const DP_T: f64 = 1e4;

    /// Signed square root of the pressure drop, smoothed to a cubic inside ±DP_T, √Pa.
    fn root(dp: f64) -> f64 {
        if dp.abs() >= DP_T {
            dp.signum() * dp.abs().sqrt()
        } else {
            let r = dp / DP_T;
            dp / (4.0 * DP_T.sqrt()) * (5.0 - r * r)
        }
    }

    /// Road amplitude (m) and frequency (Hz); valve amplitude (m) and frequency (Hz).
    pub struct Inputs {
        pub road: (f64, f64),
        pub valve: (f64, f64),
    }

    fn f(inp: &Inputs, t: f64, x: &[f64; 6]) -> [f64; 6] {
        let zr = inp.road.0 * (TAU * inp.road.1 * t).sin();
        let u = inp.valve.0 * (TAU * inp.valve.1 * t).sin();
        let susp = KS * (x[0] - x[2]) + BS * (x[1] - x[3]);
        let tyre = (KT * (x[2] - zr)).min(W);
        let force = A * x[4];
        let sg = if x[5] >= 0.0 { 1.0 } else { -1.0 };
        let q = GAMMA * x[5] * root(PS - sg * x[4]);
        [
            x[1],
            (force - susp) / MS,
            x[3],
            (susp - tyre - force) / MU,
            -BETA * x[4] - ALPHA * A * (x[1] - x[3]) + q,
            (u - x[5]) / TAU_V,
        ]
    }

    fn axpy(x: &[f64; 6], k: &[f64; 6], h: f64) -> [f64; 6] {
        std::array::from_fn(|i| x[i] + h * k[i])
    }

    /// Integrates `steps` RK4 steps of size `dt`; returns the final state.
    pub fn run(inp: &Inputs, steps: u64, dt: f64) -> [f64; 6] {
        let mut x = [0.0; 6];
        for k in 0..steps {
            let t = k as f64 * dt;
            let k1 = f(inp, t, &x);
            let k2 = f(inp, t + 0.5 * dt, &axpy(&x, &k1, 0.5 * dt));
            let k3 = f(inp, t + 0.5 * dt, &axpy(&x, &k2, 0.5 * dt));
            let k4 = f(inp, t + dt, &axpy(&x, &k3, dt));
            x = std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
        }
        x
    }
}

/// The benchmark scenario on `road` (a `[road]` body) over `seconds` of simulated time.
fn scenario(road: &str, seconds: f64) -> Scenario {
    let text = SCENARIO
        .replace(SINE_ROAD, road)
        .replace("duration = 10.0", &format!("duration = {seconds:?}"));
    Scenario::parse(&text, None).expect("benchmark scenario is valid")
}

/// The hand loop's road and valve waveforms (those of [`SCENARIO`]).
const HAND_INPUTS: hand::Inputs = hand::Inputs {
    road: (0.0127, 2.0),
    valve: (5e-4, 2.0),
};

/// `--once <engine|hand|iso> <seconds>`: one run of that case, for callgrind.
fn once(case: &str, seconds: f64) {
    match case {
        "engine" | "iso" => {
            let road = if case == "iso" { ISO_ROAD } else { SINE_ROAD };
            let scn = scenario(road, seconds);
            black_box(engine::run(&scn, &mut [], &mut Hooks::default()).expect("run succeeds"));
        }
        "hand" => {
            let dt = 1e-4;
            let steps = (seconds / dt).round() as u64;
            black_box(hand::run(
                black_box(&HAND_INPUTS),
                black_box(steps),
                black_box(dt),
            ));
        }
        other => panic!("--once takes engine, hand or iso, not {other:?}"),
    }
}

fn bench(c: &mut Criterion) {
    let scn = scenario(SINE_ROAD, 10.0);
    let steps = scn.config.steps();
    let mut g = c.benchmark_group("hydraulic_rk4_10s_dt1e-4");
    g.throughput(Throughput::Elements(steps));
    g.sample_size(30);
    g.bench_function("engine", |b| {
        b.iter(|| {
            engine::run(black_box(&scn), &mut [], &mut Hooks::default()).expect("run succeeds")
        })
    });
    g.bench_function("hand_written", |b| {
        b.iter(|| {
            hand::run(
                black_box(&HAND_INPUTS),
                black_box(steps),
                black_box(scn.sim.dt),
            )
        })
    });
    let iso = scenario(ISO_ROAD, 10.0);
    assert_ne!(iso.road, scn.road, "the ISO case replaces the sine road");
    g.bench_function("engine_iso8608", |b| {
        b.iter(|| {
            engine::run(black_box(&iso), &mut [], &mut Hooks::default()).expect("run succeeds")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--once") {
        let case = args.get(i + 1).expect("--once <engine|hand|iso> <seconds>");
        let seconds = args
            .get(i + 2)
            .and_then(|s| s.parse().ok())
            .expect("--once <case> <seconds>: seconds a number");
        return once(case, seconds);
    }
    // What `criterion_main!` expands to.
    benches();
    Criterion::default().configure_from_args().final_summary();
}
