//! A group of four samples run side by side (`engine/lanes.rs`), with the RK4 stages in f64×4
//! lanes (`plant/kernel_x4.rs`) and with the scalar fallback ([`lanes::set_simd`]), gives every
//! sample exactly what it gives run alone: each metric bit for bit (and the same error for a
//! sample that fails), on the hydraulic quarter car under an open-loop command and the linear
//! quarter car under the passive law.

use susp_core::engine::{self, Hooks, lanes};
use susp_core::scenario::Scenario;

/// `file`'s scenario over 0.4 s with `edit` applied and the study `perturbation`.
fn study(file: &str, edit: &[(&str, &str)], perturbation: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(path).unwrap();
    text = text.replace("duration = 5.0", "duration = 0.4");
    text = text.replace("duration = 10.0", "duration = 0.4");
    for (from, to) in edit {
        assert!(text.contains(from), "{file} has {from}");
        text = text.replace(from, to);
    }
    Scenario::parse(&format!("{text}\n[perturbation]\n{perturbation}"), None)
        .unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Every metric's bits, or the error's text.
fn outcome(
    r: Result<susp_core::metrics::MetricSet, engine::Error>,
) -> Result<Vec<(String, u64)>, String> {
    r.map(|m| {
        m.as_slice()
            .iter()
            .map(|x| (x.name.to_string(), x.value.as_f64().to_bits()))
            .collect()
    })
    .map_err(|e| e.to_string())
}

/// Runs the first `groups` groups of `study` as lanes, with and without f64×4, against each
/// sample alone; returns how many samples failed (their error must be the same too).
fn check(study: &Scenario, groups: usize) -> usize {
    let mut failed = 0;
    for g in 0..groups {
        let scns: [Scenario; lanes::LANES] =
            core::array::from_fn(|j| study.sample_scenario(g * lanes::LANES + j).unwrap().1);
        let alone: Vec<_> = scns
            .iter()
            .map(|s| outcome(engine::run(s, &mut [], &mut Hooks::default())))
            .collect();
        for simd in [true, false] {
            lanes::set_simd(simd);
            let got = lanes::run_lanes(&scns, &mut Hooks::default()).expect("a covered group");
            for (j, (got, alone)) in got.into_iter().zip(&alone).enumerate() {
                assert_eq!(
                    &outcome(got),
                    alone,
                    "{} group {g} lane {j}, f64x4 {simd}",
                    study.name
                );
            }
        }
        lanes::set_simd(true);
        failed += alone.iter().filter(|a| a.is_err()).count();
    }
    failed
}

/// One test: the switch is the process's, and the two runs of a group must see their own value.
#[test]
fn lanes_equal_their_runs_alone_with_and_without_f64x4() {
    assert!(
        lanes::simd(),
        "the f64x4 path is on by default on this target"
    );
    hydraulic();
    linear_quarter_car();
}

fn hydraulic() {
    // A sine road, a metrics window, a valve command driving low supply pressures past P_s.
    let s = study(
        "examples/hydraulic-open-loop-valve.toml",
        &[
            (
                "kind = \"flat\"",
                "kind = \"sine\"\namplitude = 0.01\nfrequency = 2.0",
            ),
            ("[limits]", "[metrics]\nwindow = [0.1, 0.3]\n[limits]"),
            ("amplitude = 5e-4", "amplitude = 5e-3"),
        ],
        "sampling = \"monte-carlo\"\nsamples = 12\nseed = 5\nms = { rel = 0.3 }\nkt = { rel = 0.4 }\nps = { min = 1.0e6, max = 1.2e7 }",
    );
    assert_eq!(check(&s, 3), 0);
}

fn linear_quarter_car() {
    // The paper's bilateral tyre, then the unilateral one; the passive law.
    let window = ("window = [5.0, 10.0]", "window = [0.1, 0.4]");
    let unilateral = (
        "tyre_contact = \"bilateral\"",
        "tyre_contact = \"unilateral\"",
    );
    for edit in [vec![window], vec![window, unilateral]] {
        let s = study(
            "alleyne-hedrick/passive-sine-1hz.toml",
            &edit,
            "sampling = \"monte-carlo\"\nsamples = 8\nseed = 3\nms = { rel = 0.3 }\nkt = { rel = 0.4 }",
        );
        check(&s, 2);
    }
}
