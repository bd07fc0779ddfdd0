//! Parameter studies: the designs give the samples they promise, the sample scenarios carry
//! those values on the simulated plant only, results do not depend on the thread count, failed
//! samples are reported while the others run, and `[perturbation]` errors name their key.

use susp_core::engine::sweep::{SweepOptions, nominal_metrics, sweep};
use susp_core::scenario::{Scenario, StudyValue};

const BASE: &str = r#"
name = "study"
[sim]
duration = 0.5
dt = 1e-3
[vehicle]
model = "quarter-car"
preset = "alleyne-hedrick"
ks = 16000.0
[road]
kind = "sine"
amplitude = 0.01
frequency = 1.5
[controller]
kind = "skyhook"
"#;

/// A sample's values, every one a number.
fn numbers(v: &[StudyValue]) -> Vec<f64> {
    v.iter().map(|x| x.as_f64().expect("a number")).collect()
}

fn study(perturbation: &str) -> Scenario {
    Scenario::parse(&format!("{BASE}\n[perturbation]\n{perturbation}"), None)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn parse_err(perturbation: &str) -> String {
    Scenario::parse(&format!("{BASE}\n[perturbation]\n{perturbation}"), None)
        .expect_err("invalid [perturbation]")
        .to_string()
}

#[test]
fn corners_of_k_parameters_are_2_to_the_k_plus_nominal() {
    let s = study(
        "sampling = \"corners\"\nms = { rel = 0.30 }\nkt = { min = 1.0e5, max = 2.0e5 }\nbs = { rel = 0.5 }",
    );
    let p = s.perturbation.as_ref().unwrap();
    assert_eq!(p.len(), (1 << 3) + 1);
    let (ms, kt, bs) = (s.vehicle.car.ms, s.vehicle.car.kt, s.vehicle.car.bs);
    // Hand-written expectation: bit j of (index − 1) selects the upper bound of parameter j.
    let lo = [ms * 0.7, 1.0e5, bs * 0.5];
    let hi = [ms * 1.3, 2.0e5, bs * 1.5];
    let mut seen = Vec::new();
    for i in 0..p.len() {
        let (sample, scn) = s.sample_scenario(i).unwrap();
        let want: Vec<f64> = if i == 0 {
            vec![ms, kt, bs]
        } else {
            (0..3)
                .map(|j| if (i - 1) >> j & 1 == 1 { hi[j] } else { lo[j] })
                .collect()
        };
        assert_eq!(numbers(&sample.values), want, "sample {i}");
        // The values reach the simulated plant …
        let c = scn.vehicle.car;
        assert_eq!([c.ms, c.kt, c.bs], [want[0], want[1], want[2]]);
        // … other [vehicle] overrides stay.
        assert_eq!(c.ks, 16000.0);
        assert!(scn.perturbation.is_none());
        seen.push(want);
    }
    seen.sort_by(|a, b| a.partial_cmp(b).unwrap());
    seen.dedup();
    assert_eq!(seen.len(), 9, "every corner is distinct");
}

#[test]
fn a_model_based_controller_keeps_its_nominal_model() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/hashemipour-2014/sliding-bump-corners.toml"
    ))
    .unwrap();
    let s = Scenario::parse(&text, None).unwrap();
    let (_, scn) = s.sample_scenario(1).unwrap();
    assert_eq!(scn.vehicle.car.ms, 290.0 * 0.7);
    assert_eq!(scn.vehicle.car.kt, 190000.0 * 0.6);
    assert_eq!(scn.controller.nominal.car.ms, 290.0);
    assert_eq!(scn.controller.nominal.car.kt, 190000.0);
}

#[test]
fn grid_spans_min_to_max_with_the_first_parameter_fastest() {
    let s = study(
        "sampling = \"grid\"\nlevels = 3\nms = { min = 200.0, max = 400.0 }\nkt = { min = 1.0e5, max = 3.0e5, levels = 2 }",
    );
    let p = s.perturbation.as_ref().unwrap();
    assert_eq!(p.len(), 6);
    let values: Vec<Vec<f64>> = (0..6).map(|i| numbers(&p.sample(i, 0).values)).collect();
    assert_eq!(
        values,
        vec![
            vec![200.0, 1.0e5],
            vec![300.0, 1.0e5],
            vec![400.0, 1.0e5],
            vec![200.0, 3.0e5],
            vec![300.0, 3.0e5],
            vec![400.0, 3.0e5]
        ]
    );
}

#[test]
fn monte_carlo_draws_are_functions_of_seed_and_index() {
    let s = study(
        "sampling = \"monte-carlo\"\nsamples = 4000\nseed = 11\nms = { rel = 0.2 }\nbs = { dist = \"normal\", rel_std = 0.1 }",
    );
    let p = s.perturbation.as_ref().unwrap();
    let (ms, bs) = (s.vehicle.car.ms, s.vehicle.car.bs);
    let draws: Vec<Vec<f64>> = (0..4000).map(|i| numbers(&p.sample(i, 0).values)).collect();
    // Same index, same values, in any order of evaluation.
    assert_eq!(numbers(&p.sample(1234, 0).values), draws[1234]);
    let other = study(
        "sampling = \"monte-carlo\"\nsamples = 4000\nseed = 12\nms = { rel = 0.2 }\nbs = { dist = \"normal\", rel_std = 0.1 }",
    );
    assert_ne!(
        numbers(&other.perturbation.unwrap().sample(0, 0).values),
        draws[0]
    );
    // Uniform on [0.8, 1.2] ms: mean ms, variance (0.4 ms)²/12; normal: mean bs, std 0.1 bs.
    let n = draws.len() as f64;
    let mean = |j: usize| draws.iter().map(|d| d[j]).sum::<f64>() / n;
    let var = |j: usize| draws.iter().map(|d| (d[j] - mean(j)).powi(2)).sum::<f64>() / (n - 1.0);
    assert!(draws.iter().all(|d| d[0] >= 0.8 * ms && d[0] <= 1.2 * ms));
    let sd_u = 0.4 * ms / 12f64.sqrt();
    assert!((mean(0) - ms).abs() < 4.0 * sd_u / n.sqrt());
    assert!((var(0).sqrt() / sd_u - 1.0).abs() < 0.05);
    assert!((mean(1) - bs).abs() < 4.0 * 0.1 * bs / n.sqrt());
    assert!((var(1).sqrt() / (0.1 * bs) - 1.0).abs() < 0.05);
}

#[test]
fn a_truncated_normal_stays_inside_its_bounds() {
    let s = study(
        "sampling = \"monte-carlo\"\nsamples = 2000\nms = { dist = \"normal\", rel_std = 0.5, min = 250.0, max = 300.0 }",
    );
    let p = s.perturbation.as_ref().unwrap();
    assert!((0..2000).all(|i| {
        let v = p.sample(i, 0).values[0].as_f64().unwrap();
        (250.0..=300.0).contains(&v)
    }));
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let s = study(
        "sampling = \"monte-carlo\"\nsamples = 40\nseed = 3\nms = { rel = 0.3 }\nkt = { dist = \"normal\", rel_std = 0.1 }",
    );
    let nominal = nominal_metrics(&s).unwrap();
    let run = |jobs| {
        let opts = SweepOptions {
            jobs,
            keep_samples: true,
            ..SweepOptions::default()
        };
        sweep(&s, &nominal, &opts).unwrap().to_json()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    assert_eq!(one["completed"], 40);
    assert_eq!(one["samples"].as_array().unwrap().len(), 40);
}

#[test]
fn statistics_match_a_direct_computation() {
    let s = study("sampling = \"monte-carlo\"\nsamples = 25\nms = { rel = 0.3 }");
    let nominal = nominal_metrics(&s).unwrap();
    let opts = SweepOptions {
        keep_samples: true,
        ..SweepOptions::default()
    };
    let r = sweep(&s, &nominal, &opts).unwrap();
    let i = r
        .stats
        .iter()
        .position(|m| m.name == "sprung_accel_rms")
        .unwrap();
    let mut v: Vec<f64> = r
        .samples
        .as_ref()
        .unwrap()
        .iter()
        .map(|x| x.outcome.as_ref().unwrap()[i])
        .collect();
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    v.sort_by(f64::total_cmp);
    let st = &r.stats[i];
    assert!((st.mean - mean).abs() < 1e-12 * mean);
    assert!((st.std - std).abs() < 1e-9 * std);
    assert_eq!((st.min, st.max), (v[0], v[24]));
    // p5 at rank 0.05 · 24 = 1.2 (linear interpolation), p50 at rank 12, p95 at 22.8.
    assert!((st.quantiles[0] - (v[1] + 0.2 * (v[2] - v[1]))).abs() < 1e-15);
    assert_eq!(st.quantiles[1], v[12]);
    assert!((st.quantiles[2] - (v[22] + 0.8 * (v[23] - v[22]))).abs() < 1e-15);
    assert_eq!(
        st.nominal,
        nominal.get("sprung_accel_rms").unwrap().as_f64()
    );
    // The worst case is the largest sprung_accel_rms, with its parameters.
    let w = r.worst.as_ref().unwrap();
    assert_eq!(w.outcome.as_ref().unwrap()[i], v[24]);
}

#[test]
fn a_failing_sample_is_reported_and_the_others_still_run() {
    // The Lyapunov law of Hashemipour et al. 2014 on a lighter body with a softer tyre than its
    // model, unlimited spool: unstable (the state or the command grows past f64) for the softer
    // tyres, stable on the nominal one.
    let text = r#"
name = "div"
[sim]
duration = 1.0
dt = 1e-4
[vehicle]
model = "quarter-car-hydraulic"
preset = "hashemipour-2014"
tyre_contact = "bilateral"
ms = 190.0
[road]
kind = "bump"
height = 0.05
length = 5.0
speed = 10.0
start = 0.25
[controller]
kind = "lyapunov"
[perturbation]
sampling = "grid"
levels = 4
kt = { min = 114000.0, max = 190000.0 }
"#;
    let s = Scenario::parse(text, None).unwrap();
    let nominal = nominal_metrics(&s).unwrap();
    let r = sweep(&s, &nominal, &SweepOptions::default()).unwrap();
    assert_eq!(r.completed, 4);
    assert!(!r.failures.is_empty() && r.failures.len() < 4);
    let f = &r.failures[0];
    assert_eq!(f.index, 0);
    assert!(f.outcome.as_ref().unwrap_err().contains("is not finite"));
    let rms = &r.stats[0];
    assert_eq!(rms.count as usize, 4 - r.failures.len());
}

#[test]
fn cancelling_stops_with_no_samples_counted_twice() {
    let s = study("sampling = \"monte-carlo\"\nsamples = 50\nms = { rel = 0.3 }");
    let nominal = nominal_metrics(&s).unwrap();
    let stop = std::sync::atomic::AtomicBool::new(true);
    let opts = SweepOptions {
        cancel: Some(&stop),
        ..SweepOptions::default()
    };
    let r = sweep(&s, &nominal, &opts).unwrap();
    assert!(r.cancelled);
    assert_eq!(r.completed, 0);
    assert!(r.stats[0].mean.is_nan());
}

#[test]
fn road_seeds_multiply_the_points() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/examples/iso8608-class-c-20ms.toml"
    ))
    .unwrap()
        + "\n[perturbation]\nsampling = \"corners\"\nroad_seeds = 3\nms = { rel = 0.1 }\n";
    let s = Scenario::parse(&text, None).unwrap();
    let p = s.perturbation.as_ref().unwrap();
    assert_eq!(p.len(), 3 * 3, "(2^1 + 1) points × 3 roads");
    let (s7, scn) = s.sample_scenario(7).unwrap();
    assert_eq!(s7.road_seed, Some(8608 + 1));
    assert_eq!(scn.road_seed(), 8609);
    assert_eq!(s7.values, p.sample(6, 0).values, "point 7 / 3 = 2");
}

#[test]
fn perturbation_errors_name_the_key_and_the_range() {
    let e = parse_err("sampling = \"corners\"\nmss = { rel = 0.3 }");
    assert!(
        e.contains("perturbation.mss") && e.contains("did you mean `ms`"),
        "{e}"
    );
    let e = parse_err("sampling = \"corners\"\narea = { rel = 0.3 }");
    assert!(
        e.contains("not a parameter of this scenario's vehicle model"),
        "{e}"
    );
    let e = parse_err("sampling = \"corners\"\nms = { rel = 1.5 }");
    assert!(
        e.contains("perturbation.ms.rel") && e.contains("physical range"),
        "{e}"
    );
    let e = parse_err("sampling = \"corners\"\nms = { dist = \"normal\", rel_std = 0.1 }");
    assert!(e.contains("needs bounds"), "{e}");
    let e = parse_err("sampling = \"monte-carlo\"\nms = { rel = 0.1 }");
    assert!(e.contains("perturbation.samples"), "{e}");
    let e = parse_err("sampling = \"corners\"\nroad_seeds = 2\nms = { rel = 0.1 }");
    assert!(e.contains("perturbation.road_seeds"), "{e}");
    let e = parse_err("sampling = \"corners\"\nms = { rel = 0.1, wat = 1 }");
    assert!(e.contains("perturbation.ms.wat"), "{e}");
    let e =
        parse_err("sampling = \"corners\"\nworst_metric = \"sprung_acel_rms\"\nms = { rel = 0.1 }");
    assert!(e.contains("did you mean \"sprung_accel_rms\""), "{e}");
    let e = parse_err("sampling = \"corners\"\nms = 0.3");
    assert!(e.contains("inline table"), "{e}");
    // Line numbers point into the file.
    let e = Scenario::parse(
        &format!("{BASE}\n[perturbation]\nsampling = \"corners\"\nms = {{ rel = -0.3 }}"),
        Some("x.toml"),
    )
    .unwrap_err();
    assert_eq!(e.line, BASE.lines().count() + 4);
}

/// A shipped scenario shortened to 0.6 s, edited by `edit`, with `perturbation` as its study.
fn shipped_study(file: &str, edit: &[(&str, &str)], perturbation: &str) -> Scenario {
    let text = std::fs::read_to_string(format!(
        "{}/../../scenarios/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let mut text: String = text
        .split("[perturbation]")
        .next()
        .unwrap()
        .lines()
        .map(|l| {
            if l.starts_with("duration = ") {
                "duration = 0.6\n".to_owned()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    for (from, to) in edit {
        assert!(text.contains(from), "{file} has {from}");
        text = text.replace(from, to);
    }
    Scenario::parse(&format!("{text}\n[perturbation]\n{perturbation}"), None)
        .unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Every sample of a study, run through the sweep (which integrates groups of samples side by
/// side), gives exactly what the sample's scenario gives run alone: each metric bit for bit,
/// and the same error for the samples that fail. Covers each controller family the lanes
/// handle, full groups with failures and a partial last group (10 samples in groups of 4).
#[test]
fn grouped_samples_equal_their_runs_alone_bit_for_bit() {
    // Supply pressures down to 1 MPa make some samples break |P_L| < P_s.
    let mc = "sampling = \"monte-carlo\"\nsamples = 10\nseed = 9\nms = { rel = 0.3 }\nkt = { rel = 0.4 }\nps = { min = 1.0e6, max = 1.2e7 }";
    let sliding = "hashemipour-2014/sliding-bump-corners.toml";
    let studies = [
        shipped_study("hashemipour-2014/pid-bump-corners.toml", &[], mc),
        // Lyapunov stops under large m_s and k_t changes (docs/reproductions): small ones.
        shipped_study(
            "hashemipour-2014/lyapunov-bump-corners.toml",
            &[],
            &mc.replace("rel = 0.3", "rel = 0.02")
                .replace("rel = 0.4", "rel = 0.02")
                .replace("min = 1.0e6", "min = 9.0e6"),
        ),
        shipped_study(sliding, &[], mc),
        // A controller sampled at its own rate.
        shipped_study(
            sliding,
            &[(
                "kind = \"sliding-two-surface\"",
                "kind = \"sliding-two-surface\"\nrate = 1000.0",
            )],
            mc,
        ),
        // Dormand–Prince: the group's samples run one after another.
        shipped_study(sliding, &[("method = \"rk4\"", "method = \"dopri5\"")], mc),
        shipped_study(
            "hashemipour-2014/passive-bump.toml",
            &[],
            "sampling = \"monte-carlo\"\nsamples = 10\nms = { rel = 0.3 }",
        ),
        // An open-loop command shared by the lanes, a sine road and a metrics window.
        shipped_study(
            "examples/hydraulic-open-loop-valve.toml",
            &[
                (
                    "kind = \"flat\"",
                    "kind = \"sine\"\namplitude = 0.01\nfrequency = 2.0",
                ),
                ("[limits]", "[metrics]\nwindow = [0.1, 0.5]\n[limits]"),
            ],
            mc,
        ),
    ];
    for s in &studies {
        let nominal = nominal_metrics(s).unwrap();
        let opts = SweepOptions {
            jobs: 2,
            keep_samples: true,
            ..SweepOptions::default()
        };
        let r = sweep(s, &nominal, &opts).unwrap();
        let samples = r.samples.as_ref().unwrap();
        assert_eq!(samples.len(), 10);
        let mut failed = 0;
        for got in samples {
            let (_, scn) = s.sample_scenario(got.index).unwrap();
            let alone = susp_core::engine::run(&scn, &mut [], &mut Default::default());
            match (&got.outcome, alone) {
                (Ok(v), Ok(m)) => {
                    for (stat, x) in r.stats.iter().zip(v) {
                        let y = m.get(stat.name).map_or(f64::NAN, |v| v.as_f64());
                        assert_eq!(
                            x.to_bits(),
                            y.to_bits(),
                            "{} sample {}: {} {x} vs {y}",
                            s.name,
                            got.index,
                            stat.name
                        );
                    }
                }
                (Err(a), Err(b)) => {
                    assert_eq!(*a, b.to_string());
                    failed += 1;
                }
                (a, b) => panic!("{} sample {}: {a:?} vs {b:?}", s.name, got.index),
            }
        }
        assert!(failed < 10, "{}: some samples run to the end", s.name);
    }
}

#[test]
fn the_report_counts_the_samples_that_reach_a_limit() {
    // A 1 mm valve opening held open: the stroke grid 0.1, 3.4, 6.7, 10 mm clips the first
    // sample only (the spool settles at the 1 mm command otherwise).
    let text = r#"
name = "stroke"
[sim]
duration = 0.3
dt = 1e-4
[vehicle]
model = "quarter-car-hydraulic"
spool_max = 5e-3
[road]
kind = "flat"
[controller]
kind = "open-loop"
waveform = "constant"
offset = 1e-3
[perturbation]
sampling = "grid"
levels = 4
spool_max = { min = 1e-4, max = 1e-2 }
"#;
    let s = Scenario::parse(text, None).unwrap();
    let nominal = nominal_metrics(&s).unwrap();
    let r = sweep(&s, &nominal, &SweepOptions::default()).unwrap();
    assert_eq!((r.completed, r.failures.len()), (4, 0));
    let doc = r.to_json();
    assert_eq!(doc["samples_at_limit"]["spool_saturation_time"], 1, "{doc}");
    assert_eq!(doc["samples_at_limit"]["supply_pressure_time"], 0, "{doc}");
    assert_eq!(doc["samples_at_limit"]["liftoff_time"], 0, "{doc}");
}
