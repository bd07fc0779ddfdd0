//! The MR damper (`[vehicle] damper = "mr"`, Spencer et al. 1997) in the struts, against
//! independent truths: every semi-active law runs on it and every run dissipates (the energy
//! ∫ D r' dt from the logged force and strut velocity, and the metric agreeing with it); the
//! scenario check refuses the default step naming dt, and at the step it allows, halving the step
//! moves the metrics by less than 0.1 % (the run is converged); the parser's located errors.

use crate::common::{column, run};
use susp_core::engine::{self, Columns, Hooks};
use susp_core::scenario::Scenario;
use susp_core::scenario::registry::SEMI_ACTIVE_KINDS;

/// Every semi-active kind with its defaults, and the continuous sky-hook.
fn laws() -> Vec<String> {
    let mut laws: Vec<String> = SEMI_ACTIVE_KINDS
        .iter()
        .map(|k| format!("kind = \"{k}\""))
        .collect();
    laws.push("kind = \"skyhook-semi\"\nmode = \"continuous\"".into());
    laws
}

/// The shipped MR scenario, whose lines the tests rewrite.
const SHIPPED: &str =
    include_str!("../../../scenarios/semi-active/quarter-iso-c-20ms-sh-add-mr.toml");

/// `text` with `from` replaced by `to` (`from` must be there: the shipped file changed else).
fn sub(text: String, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "the shipped MR scenario has no `{from}`"
    );
    text.replacen(from, to, 1)
}

/// The shipped MR scenario (class C road at 20 m/s) as `model` with the extra `[vehicle]` lines
/// `vehicle`, law `ctrl`, step `dt`, for `duration` s with metrics over the whole run, logged at
/// 1 kHz.
fn scenario(
    model: &str,
    vehicle: &str,
    ctrl: &str,
    dt: f64,
    duration: f64,
) -> Result<Scenario, String> {
    let car = if model == "quarter-car" {
        "model = \"quarter-car\"\npreset = \"alleyne-hedrick\"".to_owned()
    } else {
        format!("model = \"{model}\"")
    };
    let mut text = SHIPPED.to_owned();
    for (from, to) in [
        ("duration = 10.0", format!("duration = {duration}")),
        ("dt = 1.25e-5", format!("dt = {dt}")),
        ("log_rate = 200.0", "log_rate = 1000.0".to_owned()),
        ("model = \"quarter-car\"\npreset = \"alleyne-hedrick\"", car),
        (
            "current_max = 2.25",
            format!("current_max = 2.25\n{vehicle}"),
        ),
        ("kind = \"sh-add\"", ctrl.to_owned()),
        (
            "window = [2.0, 10.0]",
            format!("window = [0.0, {duration}]"),
        ),
    ] {
        text = sub(text, from, &to);
    }
    Scenario::parse(&text, Some("mr.toml")).map_err(|e| e.to_string())
}

/// Strut speeds below 0.5 m/s (those of these short runs; a faster strut would stop the run at
/// the bound of z): the check allows dt ≤ 3.1e-5 s.
const SLOWER: &str = "mr_speed_max = 0.5";

/// The energy the strut damper of the quarter car absorbs over the log, J: ∫ D r' dt by the
/// trapezoid rule, D = −(force on the body), r' = z_s' − z_u'.
fn dissipated(cols: &Columns) -> (f64, f64) {
    let (t, f) = (column(cols, "t"), column(cols, "actuator_force"));
    let (vs, vu) = (column(cols, "z_s_dot"), column(cols, "z_u_dot"));
    let p: Vec<f64> = (0..t.len()).map(|k| -f[k] * (vs[k] - vu[k])).collect();
    let e = (1..t.len())
        .map(|k| 0.5 * (p[k] + p[k - 1]) * (t[k] - t[k - 1]))
        .sum();
    (e, t[t.len() - 1] - t[0])
}

/// Every law runs on the MR quarter car; each run absorbs energy over the run (∫ D r' dt > 0,
/// although D r' < 0 for moments after velocity reversals: the hysteresis), the current stays in
/// [0, i_max], and `damper_power_mean` is that energy over the duration (to the 1 kHz log's
/// sampling of the 40 kHz run: 2 %).
#[test]
fn every_law_runs_on_the_mr_damper_and_every_run_dissipates() {
    for law in laws() {
        let scn = scenario("quarter-car", SLOWER, &law, 2.5e-5, 0.3).unwrap();
        let (m, cols) = run(&scn);
        let (energy, span) = dissipated(&cols);
        assert!(energy > 0.0, "{law}: absorbed {energy} J");
        let u = column(&cols, "mr_current_1");
        assert!(u.iter().all(|u| (0.0..=2.25).contains(u)), "{law}");
        let p = m.get("damper_power_mean").unwrap().as_f64();
        assert!(
            (p - energy / span).abs() < 0.02 * p,
            "{law}: {p} W vs {} W",
            energy / span
        );
    }
    // On the full car, every corner.
    let scn = scenario("full-car", SLOWER, "kind = \"sh-add\"", 2.5e-5, 0.2).unwrap();
    let m = run(&scn).0;
    for i in 1..=4 {
        let p = m.get(&format!("damper_power_mean_{i}")).unwrap().as_f64();
        assert!(p > 0.0, "corner {i}: {p} W");
    }
}

/// The default step (1 ms) is refused, naming dt and the step the damper needs; at the step the
/// check allows, halving it moves the comfort, travel and tyre-load metrics by < 0.1 %.
#[test]
fn the_step_is_refused_or_converged() {
    let err = scenario("quarter-car", "", "kind = \"sh-add\"", 1e-3, 0.5).unwrap_err();
    assert!(
        err.contains("mr.toml:") && err.contains("dt = 0.001 s is too large for the mr damper"),
        "{err}"
    );
    assert!(err.contains("dt ≤ 1.577e-5 s"), "{err}");
    let metrics =
        |dt: f64| run(&scenario("quarter-car", "", "kind = \"sh-add\"", dt, 0.2).unwrap()).0;
    let (a, b) = (metrics(1.5625e-5), metrics(7.8125e-6));
    for name in [
        "sprung_accel_rms",
        "susp_travel_rms",
        "tyre_load_ratio_rms",
        "damper_power_mean",
    ] {
        let (x, y) = (a.get(name).unwrap().as_f64(), b.get(name).unwrap().as_f64());
        assert!(
            (x - y).abs() < 1e-3 * y.abs(),
            "{name}: {x} at dt, {y} at dt/2"
        );
    }
}

/// A step the check allows for slow struts only (mr_speed_max = 0.05 m/s) stops the run when
/// the struts go faster and z overshoots its bound, naming the state and the step.
#[test]
fn a_step_too_large_for_the_strut_speed_stops_the_run() {
    let scn = scenario(
        "quarter-car",
        "mr_speed_max = 0.05",
        "kind = \"sh-add\"",
        2e-4,
        1.0,
    )
    .unwrap();
    let err = engine::run(&scn, &mut [], &mut Hooks::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("mr_z_1") && err.contains("[sim] dt"), "{err}");
}

/// Located errors: another device's keys, γ + β ≤ 0, a key out of range.
#[test]
fn the_parser_refuses_what_does_not_fit() {
    let cases = [
        (
            "c_min = 300.0",
            "`c_min` sets a semi-active damper (the cdc damper), but damper = \"mr\"",
        ),
        ("mr_beta = -4e6", "gamma + beta > 0"),
        ("current_lag = -1.0", "current_lag"),
    ];
    for (vehicle, want) in cases {
        let err = scenario("quarter-car", vehicle, "kind = \"add\"", 1e-5, 0.1).unwrap_err();
        assert!(
            err.contains(want) && err.contains("mr.toml:"),
            "{vehicle}: {err}"
        );
    }
    let err = Scenario::parse(
        "name = \"x\"\n[sim]\nduration = 1.0\n[vehicle]\nmodel = \"quarter-car\"\ndamper = \"cdc\"\nmr_a = 200.0\n[road]\nkind = \"flat\"\n[controller]\nkind = \"add\"\n",
        Some("mr.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("`mr_a` sets a semi-active damper (the mr damper)"),
        "{err}"
    );
}
