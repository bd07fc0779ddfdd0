//! `susp linearize` and `susp frf` end to end: the matrices and responses as JSON and CSV
//! against the quarter car's equations, and their usage errors (exit 2).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

mod common;
use common::{code, text, tmpdir};

const SUSP: &str = env!("CARGO_BIN_EXE_susp");

fn shipped(rel: &str) -> String {
    let p: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(rel);
    assert!(p.is_file(), "{} missing", p.display());
    p.display().to_string()
}

fn susp(args: &[&str]) -> Output {
    let d = tmpdir("linear");
    Command::new(SUSP)
        .current_dir(&d)
        .args(args)
        .output()
        .expect("run susp")
}

fn json(o: &Output) -> Value {
    code(o, 0);
    serde_json::from_slice(&o.stdout).expect("JSON")
}

const SKYHOOK: &str = "alleyne-hedrick/skyhook-sine-1hz.toml";

/// Alleyne & Hedrick's car: m_s = 290 kg, k_s = 16 812 N/m, b_s = 1000 N s/m; sky-hook
/// c = 3000 N s/m: the body row of the closed loop is (−k_s, −(b_s + c), k_s, b_s) / m_s.
#[test]
fn linearize_prints_the_closed_loop_with_names() {
    let v = json(&susp(&["linearize", "--json", &shipped(SKYHOOK)]));
    assert_eq!(v["law"], "skyhook");
    assert_eq!(v["model"], "quarter-car");
    let names = |k: &str| -> Vec<String> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|c| c["name"].as_str().unwrap().to_owned())
            .collect()
    };
    assert_eq!(names("states"), ["z_s", "z_s_dot", "z_u", "z_u_dot"]);
    assert_eq!(names("inputs"), ["road_height", "road_velocity", "force"]);
    assert_eq!(names("outputs")[0], "sprung_accel");
    let want = [
        -16_812.0 / 290.0,
        -4_000.0 / 290.0,
        16_812.0 / 290.0,
        1_000.0 / 290.0,
    ];
    for (j, w) in want.iter().enumerate() {
        let got = v["a"][1][j].as_f64().unwrap();
        assert!(
            (got - w).abs() < 1e-9 * w.abs(),
            "A[1][{j}] = {got}, want {w}"
        );
    }
    // The plant alone keeps the passive damper only.
    let open = json(&susp(&[
        "linearize",
        "--json",
        "--open-loop",
        &shipped(SKYHOOK),
    ]));
    assert_eq!(open["law"], Value::Null);
    let got = open["a"][1][1].as_f64().unwrap();
    assert!((got + 1_000.0 / 290.0).abs() < 1e-12, "{got}");
    // Text: every matrix, named.
    let o = susp(&["linearize", &shipped(SKYHOOK)]);
    code(&o, 0);
    let t = text(&o.stdout);
    for s in [
        "closed by skyhook",
        "\nA ",
        "\nB ",
        "\nC ",
        "\nD ",
        "road_velocity",
        "tyre_force",
    ] {
        assert!(t.contains(s), "{s:?} missing in\n{t}");
    }
}

/// The quasi-static limit: far below the body mode the passive body follows the road, so its
/// acceleration per road height is −ω² (|G| → ω², phase → ±180°); JSON and CSV agree.
#[test]
fn frf_json_and_csv_agree_and_follow_the_road_at_low_frequency() {
    let file = shipped("alleyne-hedrick/passive-sine-1hz.toml");
    let args = [
        "frf",
        file.as_str(),
        "--freqs",
        "0.01:10:5",
        "--log",
        "--outputs",
        "sprung_accel,susp_travel",
    ];
    let v = json(&susp(&[&args[..], &["--json"]].concat()));
    assert_eq!(v["input"]["name"], "road_height");
    let freqs: Vec<f64> = v["freqs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_f64().unwrap())
        .collect();
    assert_eq!(freqs.len(), 5);
    assert!(
        (freqs[2] - 0.316_227_766_016_837_94).abs() < 1e-12,
        "{freqs:?}"
    );
    let accel = &v["outputs"][0];
    assert_eq!(accel["name"], "sprung_accel");
    let g0 = accel["gain"][0].as_f64().unwrap();
    let w2 = (std::f64::consts::TAU * 0.01).powi(2);
    assert!((g0 - w2).abs() < 1e-3 * w2, "{g0} vs {w2}");
    assert!(accel["phase_deg"][0].as_f64().unwrap().abs() > 179.0);
    assert!(
        accel["wk_weighted_gain"][0].as_f64().unwrap() < g0,
        "W_k attenuates 0.01 Hz"
    );
    assert_eq!(
        v["outputs"][1]["wk_weighted_gain"],
        Value::Null,
        "travel is not weighted"
    );

    let o = susp(&[&args[..], &["--csv"]].concat());
    code(&o, 0);
    let t = text(&o.stdout);
    let lines: Vec<&str> = t.lines().collect();
    assert_eq!(
        lines[0],
        "scenario,output,unit,input,input_unit,freq_hz,gain,phase_deg,wk_weighted_gain"
    );
    assert_eq!(lines.len(), 1 + 2 * 5);
    let first: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(first[1], "sprung_accel");
    assert_eq!(
        first[6].parse::<f64>().unwrap(),
        g0,
        "CSV and JSON print the same number"
    );
    assert!(
        lines[6].ends_with(','),
        "no weighted gain for travel: {}",
        lines[6]
    );
}

#[test]
fn usage_errors_exit_2_and_name_the_problem() {
    let lyapunov = shipped("hashemipour-2014/lyapunov-bump.toml");
    for (args, want) in [
        (
            vec!["linearize", lyapunov.as_str()],
            "`lyapunov` controller is not a linear law",
        ),
        (
            vec!["frf", lyapunov.as_str()],
            "`lyapunov` controller is not a linear law",
        ),
        (
            vec!["frf", &shipped(SKYHOOK), "--outputs", "body"],
            "unknown output `body`; allowed: sprung_accel",
        ),
        (
            vec!["frf", &shipped(SKYHOOK), "--input", "road"],
            "unknown input `road`; allowed: road_height, road_velocity, force\n",
        ),
        (
            vec!["frf", &shipped(SKYHOOK), "--freqs", "1:30"],
            "is not START:STOP:N",
        ),
        (
            vec!["frf", &shipped(SKYHOOK), "--freqs", "0:30:10"],
            "0 < start <= stop",
        ),
        (
            vec!["frf", &shipped(SKYHOOK), "--json", "--csv"],
            "cannot be used with",
        ),
    ] {
        let o = susp(&args);
        code(&o, 2);
        let e = text(&o.stderr);
        assert!(e.contains(want), "{args:?}: {e}");
    }
    // The plant of a nonlinear scenario is still available.
    let v = json(&susp(&[
        "frf",
        &lyapunov,
        "--open-loop",
        "--input",
        "valve_command",
        "--freqs",
        "1:1:1",
        "--json",
    ]));
    assert_eq!(v["outputs"][0]["name"], "sprung_accel");
    let help = text(&susp(&["--help"]).stdout);
    assert!(help.contains("linearize") && help.contains("frf"), "{help}");
}

/// `--method sine-sweep` simulates the scenario on sine roads: on the passive car it agrees
/// with the analytic response (0.5 %, 1°), for any number of jobs.
#[test]
fn sine_sweep_agrees_with_the_analytic_response() {
    let file = shipped("alleyne-hedrick/passive-sine-1hz.toml");
    let base = [
        "frf",
        file.as_str(),
        "--freqs",
        "0.5:12:3",
        "--outputs",
        "sprung_accel,susp_travel",
        "--json",
    ];
    let analytic = json(&susp(&base));
    let sweep = json(&susp(
        &[
            &base[..],
            &[
                "--method",
                "sine-sweep",
                "--amplitude",
                "0.02",
                "--jobs",
                "2",
            ],
        ]
        .concat(),
    ));
    assert_eq!(sweep["law"], "passive");
    for o in 0..2 {
        for k in 0..3 {
            let g = |v: &Value, key: &str| v["outputs"][o][key][k].as_f64().unwrap();
            let (ga, gs) = (g(&analytic, "gain"), g(&sweep, "gain"));
            assert!(
                (gs - ga).abs() < 5e-3 * ga,
                "output {o} freq {k}: {gs} vs {ga}"
            );
            let dp = (g(&sweep, "phase_deg") - g(&analytic, "phase_deg") + 540.0) % 360.0 - 180.0;
            assert!(dp.abs() < 1.0, "output {o} freq {k}: phase off by {dp}°");
        }
    }
    let one = json(&susp(
        &[
            &base[..],
            &[
                "--method",
                "sine-sweep",
                "--amplitude",
                "0.02",
                "--jobs",
                "1",
            ],
        ]
        .concat(),
    ));
    assert_eq!(
        one["outputs"], sweep["outputs"],
        "identical for any number of jobs"
    );
    let o = susp(&[&base[..], &["--method", "sine-sweep", "--open-loop"]].concat());
    code(&o, 2);
    assert!(text(&o.stderr).contains("--open-loop is for the analytic method"));
}
