//! Regenerates `docs/reproductions/alleyne-hedrick.md` from the shipped scenarios of
//! `scenarios/alleyne-hedrick/` (Alleyne & Hedrick), and fails when the committed document is stale.
//!
//! Regenerate with `SUSP_REGENERATE=1 cargo test -p susp-core --test reproduce_alleyne_hedrick`.
//! The qualitative claims that hold (closed-form passive amplitude, sky-hook ≈ ¼ of passive, the
//! force-error ranking) are asserted directly as well. The estimates plot's data
//! (`alleyne-hedrick-estimates.csv`) is written and checked here too; the PNG is drawn from it by
//! `scripts/reports/plot_alleyne_hedrick.py`.

mod common;

use common::{root, shipped};
use std::fmt::Write;

use susp_core::engine::Columns;
use susp_core::metrics::MetricSet;
use susp_core::scenario::Scenario;

struct Run {
    scn: Scenario,
    metrics: MetricSet,
    cols: Columns,
}

fn run(file: &str) -> Run {
    let scn = shipped(&format!("alleyne-hedrick/{file}"));
    let (metrics, cols) = common::run(&scn);
    Run { scn, metrics, cols }
}

impl Run {
    fn m(&self, name: &str) -> f64 {
        self.metrics.get(name).map_or(f64::NAN, |v| v.as_f64())
    }
    /// Mean of a logged column over the metric window.
    fn window_mean(&self, name: &str) -> f64 {
        let i = self.cols.names.iter().position(|n| n == name).unwrap();
        let (t0, t1) = self.scn.window.unwrap_or((0.0, f64::INFINITY));
        let v: Vec<f64> = self.cols.data[0]
            .iter()
            .zip(&self.cols.data[i])
            .filter(|(t, _)| **t >= t0 && **t <= t1)
            .map(|(_, v)| *v)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    }
    /// Time and values of a logged column.
    fn column(&self, name: &str) -> (&[f64], &[f64]) {
        let i = self.cols.names.iter().position(|n| n == name).unwrap();
        (&self.cols.data[0], &self.cols.data[i])
    }
}

/// RMS and peak |x| over t ∈ [t0, t1] of `x` high-passed by a second-order Butterworth
/// section at `fc` Hz (bilinear transform, prewarped; run forward from rest at t = 0): the
/// "high-frequency oscillatory part" of a signal sampled every `t[1] − t[0]` s.
fn high_pass(t: &[f64], x: &[f64], fc: f64, (t0, t1): (f64, f64)) -> (f64, f64) {
    let h = t[1] - t[0];
    let k = (std::f64::consts::PI * fc * h).tan();
    let q = std::f64::consts::FRAC_1_SQRT_2;
    let norm = 1.0 / (1.0 + k / q + k * k);
    let (b0, b1, b2) = (norm, -2.0 * norm, norm);
    let (a1, a2) = (2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm);
    let (mut s1, mut s2) = (0.0, 0.0);
    let (mut sum, mut n, mut peak) = (0.0, 0usize, 0.0f64);
    for (&ti, &xi) in t.iter().zip(x) {
        let y = b0 * xi + s1;
        s1 = b1 * xi - a1 * y + s2;
        s2 = b2 * xi - a2 * y;
        if ti >= t0 && ti <= t1 {
            sum += y * y;
            n += 1;
            peak = peak.max(y.abs());
        }
    }
    ((sum / n as f64).sqrt(), peak)
}

/// Peak |x| over t ∈ [t0, t1].
fn peak_in(t: &[f64], x: &[f64], (t0, t1): (f64, f64)) -> f64 {
    t.iter()
        .zip(x)
        .filter(|(t, _)| **t >= t0 && **t <= t1)
        .fold(0.0, |m, (_, v)| m.max(v.abs()))
}

/// Steady-state body-acceleration amplitude of the linear passive quarter car on a sine of
/// amplitude `z` (m) and frequency `f` (Hz), from the closed-form transfer function:
/// z_u/z_r = T / (m_u s² + S + T − S²/(m_s s² + S)), z_s/z_u = S / (m_s s² + S),
/// S = k_s + b_s s, T = k_t + b_t s.
fn passive_amplitude(scn: &Scenario, z: f64, f: f64) -> f64 {
    let c = &scn.vehicle.car;
    let w = 2.0 * std::f64::consts::PI * f;
    // Complex numbers as (re, im).
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: (f64, f64), b: (f64, f64)| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let sp = (c.ks, c.bs * w);
    let ty = (c.kt, c.bt * w);
    let body = (sp.0 - c.ms * w * w, sp.1);
    let s2 = div(mul(sp, sp), body);
    let wheel = div(ty, (sp.0 + ty.0 - c.mu * w * w - s2.0, sp.1 + ty.1 - s2.1));
    let zs = mul(div(sp, body), wheel);
    (zs.0 * zs.0 + zs.1 * zs.1).sqrt() * w * w * z
}

/// Peak |z_s''| over t ∈ [t0, t1] of the linear passive quarter car started at rest on the road
/// z_r = z sin ωt (`cosine` false, the shipped road) or z_r = z cos ωt (`cosine`: the road height
/// steps to z at t = 0), by RK4 at 0.1 ms: an integration independent of the engine's.
fn passive_peak(scn: &Scenario, z: f64, f: f64, cosine: bool, (t0, t1): (f64, f64)) -> f64 {
    let c = &scn.vehicle.car;
    let w = 2.0 * std::f64::consts::PI * f;
    let road = |t: f64| {
        let (s, co) = (w * t).sin_cos();
        if cosine {
            (z * co, -z * w * s)
        } else {
            (z * s, z * w * co)
        }
    };
    // x = (z_s, z_s', z_u, z_u'); returns (x', z_s'').
    let deriv = |t: f64, x: [f64; 4]| {
        let (zr, vr) = road(t);
        let fs = c.ks * (x[0] - x[2]) + c.bs * (x[1] - x[3]);
        let ft = c.kt * (x[2] - zr) + c.bt * (x[3] - vr);
        let a_s = -fs / c.ms;
        ([x[1], a_s, x[3], (fs - ft) / c.mu], a_s)
    };
    let h = 1e-4;
    let (mut x, mut t, mut peak) = ([0.0; 4], 0.0, 0.0f64);
    let add = |x: [f64; 4], k: [f64; 4], a: f64| core::array::from_fn(|i| x[i] + a * k[i]);
    while t <= t1 {
        let (k1, a) = deriv(t, x);
        if t >= t0 {
            peak = peak.max(a.abs());
        }
        let (k2, _) = deriv(t + h / 2.0, add(x, k1, h / 2.0));
        let (k3, _) = deriv(t + h / 2.0, add(x, k2, h / 2.0));
        let (k4, _) = deriv(t + h, add(x, k3, h));
        x = core::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        t += h;
    }
    peak
}

/// The frequency (Hz) in [lo, hi] at which the closed-form passive amplitude on a sine of
/// amplitude `z` is `target` m/s² (bisection; the amplitude rises monotonically below the body mode).
fn frequency_for(scn: &Scenario, z: f64, target: f64, (mut lo, mut hi): (f64, f64)) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if passive_amplitude(scn, z, mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The numbers behind the qualitative claims the test asserts.
struct Claims {
    /// Passive amplitude from the run and in closed form, m/s².
    passive: (f64, f64),
    /// The independent RK4's steady amplitude (sine start), start-up peak, and cosine-start
    /// steady amplitude, m/s².
    passive_readings: Vec<f64>,
    /// Amplitude of the tracked sky-hook over passive.
    skyhook_ratio: f64,
    /// force_tracking_rel (fixed, standard, region-dependent) per plant (mismatch, asym-valve).
    rel: Vec<[f64; 3]>,
    /// β̂ over its truth and force_tracking_rel with the 1000× β gain.
    beta: (f64, f64),
    /// High-passed (> 5 Hz) body-acceleration RMS over the first second: (soft, stiff tyre).
    stiff_hf: (f64, f64),
}

/// The run of controller `kind` on `plant` among the 2 Hz force-tracking runs.
fn runs_of<'a>(runs: &'a [(&str, &str, Run)], plant: &str, kind: &str) -> &'a Run {
    runs.iter()
        .find(|(p, k, _)| *p == plant && *k == kind)
        .map(|(_, _, r)| r)
        .unwrap()
}

/// Sample rate of the estimates figure's data, Hz.
const ESTIMATES_RATE: f64 = 50.0;

/// CSV of the estimates figure (`scripts/reports/plot_alleyne_hedrick.py` draws it):
/// time, then each estimate over the controller's nominal value (its initial estimate) of the
/// `sets` (run, label, estimate-set suffixes), then β̂ (1/s) of the `beta` runs, at ESTIMATES_RATE.
fn estimates_csv(sets: &[(&Run, &str, &[&str])], beta: &[(&Run, &str)]) -> String {
    let mut names = vec!["t".to_string()];
    let mut cols: Vec<Vec<f64>> = Vec::new();
    let (t, _) = sets[0].0.column("alpha_hat_pos");
    let step = ((1.0 / ESTIMATES_RATE) / (t[1] - t[0])).round() as usize;
    cols.push(t.iter().step_by(step).copied().collect());
    for (r, label, suffixes) in sets {
        let nom = r.scn.controller.nominal.hyd.coefficients(false);
        for suffix in *suffixes {
            for (p, n) in [
                ("alpha", nom.alpha),
                ("beta", nom.beta),
                ("gamma", nom.gamma),
            ] {
                let (_, v) = r.column(&format!("{p}_hat{suffix}"));
                names.push(format!("{label}.{p}{suffix}"));
                cols.push(v.iter().step_by(step).map(|x| x / n).collect());
            }
        }
    }
    for (r, label) in beta {
        let (_, v) = r.column("beta_hat");
        names.push(format!("{label}.beta_hat"));
        cols.push(v.iter().step_by(step).copied().collect());
    }
    csv(&names, &cols)
}

/// CSV text of equally long columns with their header `names`, six decimals.
fn csv(names: &[String], cols: &[Vec<f64>]) -> String {
    let mut out = names.join(",") + "\n";
    for i in 0..cols[0].len() {
        let row: Vec<String> = cols.iter().map(|c| format!("{:.6}", c[i])).collect();
        out += &(row.join(",") + "\n");
    }
    out
}

/// CSV of the sine figure (`plot_alleyne_hedrick.py` draws it): time, then the body
/// acceleration z_s'' (m/s²) of each `(run, label)` at its log rate (the runs share one grid;
/// the time column is the first run's).
fn sine_csv(runs: &[(&Run, &str)]) -> String {
    let (t, _) = runs[0].0.column("sprung_accel");
    let mut names = vec!["t".to_string()];
    let mut cols = vec![t.to_vec()];
    for (r, label) in runs {
        let (rt, a) = r.column("sprung_accel");
        // The same log grid, up to the rounding of each run's own step count.
        assert!(
            rt.len() == t.len() && rt.iter().zip(t).all(|(a, b)| (a - b).abs() < 1e-9),
            "{label}: the sine runs share one log grid"
        );
        names.push(label.to_string());
        cols.push(a.to_vec());
    }
    csv(&names, &cols)
}

fn generate() -> (String, [String; 2], Claims) {
    let mut claims = Claims {
        passive: (0.0, 0.0),
        passive_readings: Vec::new(),
        skyhook_ratio: 0.0,
        rel: Vec::new(),
        beta: (0.0, 0.0),
        stiff_hf: (0.0, 0.0),
    };
    let mut d = String::new();
    let w = &mut d;
    writeln!(
        w,
        "# Reproduction: Alleyne & Hedrick, nonlinear adaptive control of active suspensions\n"
    )
    .unwrap();
    writeln!(w, "Generated by `crates/susp-core/tests/reproduce_alleyne_hedrick.rs` from `scenarios/alleyne-hedrick/*.toml` \
(regenerate: `SUSP_REGENERATE=1 cargo test -p susp-core --test reproduce_alleyne_hedrick`; the same test fails when this file is stale). \
The report's numbers are from `../shared/seeds/001_*.txt`; the report gives figures, not tables, so most comparisons are qualitative.\n").unwrap();

    writeln!(w, "## Settings (where the report is silent) and why\n").unwrap();
    writeln!(w, "* Valve. The report treats the servo valve as fast but lists τ = 1/30 s; with that lag the fast-valve law \
(u = x_v,des) does not track (the α A (z_s' − z_u') compensation arrives late and the force error is of the order of the desired force). \
The plant keeps τ = 1/30 s and every force-tracking scenario uses the second sliding surface (`valve = \"second-surface\"`): \
u = x_v + τ (x̄' − k₂ (x_v − x̄)) inverts the known spool lag, x̄ the desired spool position through a τ_f filter. \
k₂ = 2000 1/s and τ_f = 0.2 ms make the closed spool loop fast against the sliding gain k = 30 1/s (the key's default), \
which is the report's fast-valve assumption made true by control; it needs the controller sampled at 10 kHz (`dt = 1e-4`; \
at 1 kHz k₂ has to stay near 200 1/s, too slow for that compensation). The valve command is not saturated in our model.").unwrap();
    writeln!(w, "* Mismatch. The symmetric-mismatch plant has α = 1.3 α₀, β = 3 β₀, γ = 0.8 γ₀. α is chosen ABOVE nominal on purpose: \
the fixed law leaves the uncompensated flow −(α − α̂) A (z_s' − z_u'), i.e. a hydraulic spring of stiffness (α − α̂) A² ≈ 1.5e6 N/m \
between body and wheel (above k_t = 1.9e5 N/m) — positive for α > α̂, but NEGATIVE for α̂ > α, and a 30 % over-estimated α makes \
the fixed law unstable. So the fixed-law row below is for the benign sign; with the other sign it has no finite error at all.").unwrap();
    writeln!(w, "* Asymmetric valve. Only the orifice coefficient differs by spool direction (γ₊ = 1.2 γ₀, γ₋ = 0.8 γ₀: unequal metering edges), \
on top of α = 1.3 α₀, β = 3 β₀: α (bulk modulus over volume) is a cylinder property and does not depend on the spool direction. \
(An earlier draft also made α and β region-dependent; the fixed law then drove |P_L| to P_s within 0.2 s.)").unwrap();
    writeln!(w, "* Adaptation. θ̂_i' = ρ_i θ_0,i² s φ_i with ρ_α = ρ_β = ρ_γ = 1e-15 1/Pa² (relative rates ρ θ_0 s φ_i of order 1e-2 1/s for α and γ); \
no projection (the report's estimates are free). ρ = 1e-13 drives γ̂ through zero within 0.05 s (the run stops); 1e-14 runs and tracks somewhat better, 1e-15 is the key default. \
With equal normalised gains β̂ hardly moves: β P_L is ≈ 1e-3 of the α A v and γ x_v √· terms of P_L', so β is nearly unexcited.\n").unwrap();

    // 1 Hz body-mode test.
    let lin_p = run("passive-sine-1hz.toml");
    let lin_s = run("skyhook-sine-1hz.toml");
    let hyd_p = run("hydraulic-passive-sine-1hz.toml");
    let hyd_s = run("skyhook-force-tracking-sine-1hz.toml");
    writeln!(w, "## 1. Sky-hook on the 1 Hz, 2.54 cm sine (body mode)\n").unwrap();
    writeln!(
        w,
        "Steady state (last 5 s). Amplitude = peak |z_s''| in the window.\n"
    )
    .unwrap();
    writeln!(w, "| scenario | body accel amplitude (m/s²) | RMS (m/s²) | amplitude / passive | force tracking rel | report |").unwrap();
    writeln!(w, "|---|---|---|---|---|---|").unwrap();
    let pa = lin_p.m("sprung_accel_peak");
    for (r, report) in [
        (&lin_p, "0.277 g = 2.71 m/s²"),
        (&lin_s, "≈ ¼ of passive"),
        (&hyd_p, "(same car as linear passive)"),
        (&hyd_s, "≈ ¼ of passive"),
    ] {
        let ftr = r.m("force_tracking_rel");
        writeln!(
            w,
            "| `{}` | {:.3} | {:.3} | {:.3} | {} | {} |",
            r.scn.name,
            r.m("sprung_accel_peak"),
            r.m("sprung_accel_rms"),
            r.m("sprung_accel_peak") / pa,
            if ftr.is_nan() {
                "–".into()
            } else {
                format!("{ftr:.3}")
            },
            report
        )
        .unwrap();
    }
    let analytic = passive_amplitude(&lin_p.scn, 0.0254, 1.0);
    claims.passive = (pa, analytic);
    claims.skyhook_ratio = hyd_s.m("sprung_accel_peak") / pa;
    writeln!(w, "\nPassive amplitude: ours {:.3} m/s² = {:.3} g, the closed-form transfer function of the linear quarter car \
|z_s/z_r|(j2π·1 Hz) ω² Z gives {analytic:.3} m/s²; the report's 0.277 g = 2.71 m/s² is {:.0} % higher. We keep our number: it is the model's, \
confirmed in closed form, and we do not retune the car. \
Sky-hook: the ideal force cuts the amplitude to {:.2} of passive and the hydraulic actuator tracking it to {:.2} (report ≈ 0.25).\n",
        pa, pa / 9.81, (2.71 / pa - 1.0) * 100.0,
        lin_s.m("sprung_accel_peak") / pa, hyd_s.m("sprung_accel_peak") / pa).unwrap();
    writeln!(w, "![Body acceleration on the 1 Hz sine: passive, sky-hook, tracked sky-hook; passive with the soft and the stiff tyre]\
(alleyne-hedrick-sine.png)\n\nTop: the passive car, the ideal sky-hook force and the hydraulic actuator tracking it on the 1 Hz, 2.54 cm \
sine (the \"about a quarter\" claim); bottom: the passive car with the soft and with the stiff tyre over the first two seconds (the stiff-tyre \
section below). Data: `alleyne-hedrick-sine.csv` ({:.0} Hz, the runs' log).\n", 1.0 / (lin_p.column("sprung_accel").0[1])).unwrap();
    // Readings of the report's 2.71 m/s², each computed (the test asserts none reaches it).
    let (tl, al) = lin_p.column("sprung_accel");
    let startup_log = peak_in(tl, al, (0.0, 5.0));
    let startup = passive_peak(&lin_p.scn, 0.0254, 1.0, false, (0.0, 5.0));
    let steady = passive_peak(&lin_p.scn, 0.0254, 1.0, false, (5.0, 10.0));
    let cosine = passive_peak(&lin_p.scn, 0.0254, 1.0, true, (0.0, 5.0));
    let cosine_steady = passive_peak(&lin_p.scn, 0.0254, 1.0, true, (5.0, 10.0));
    let f_271 = frequency_for(&lin_p.scn, 0.0254, 2.71, (1.0, 1.2));
    let z_271 = 0.0254 * 2.71 / analytic;
    writeln!(w, "Where 2.71 m/s² could come from (each reading computed here; an independent RK4 of the linear car at 0.1 ms, \
not the engine, gives the sine- and cosine-start rows):\n").unwrap();
    writeln!(w, "| reading | peak \\|z_s''\\| (m/s²) |\n|---|---|").unwrap();
    for (reading, v) in [
        ("closed form, 1 Hz steady state", analytic),
        ("sine start from rest, steady state (5–10 s)", steady),
        ("sine start from rest, start-up (0–5 s)", startup),
        (
            "cosine start (road height steps to Z at t = 0), start-up (0–5 s)",
            cosine,
        ),
        ("cosine start, steady state (5–10 s)", cosine_steady),
        (
            "our run's log sampled at 200 Hz, start-up (0–5 s)",
            startup_log,
        ),
    ] {
        writeln!(w, "| {reading} | {v:.3} |").unwrap();
    }
    let cmp = |v: f64, r: f64| {
        if (v / r - 1.0).abs() < 0.01 {
            "within 1 % of"
        } else if v > r {
            "above"
        } else {
            "below"
        }
    };
    let hits = [
        analytic,
        steady,
        startup,
        cosine,
        cosine_steady,
        startup_log,
    ]
    .iter()
    .filter(|v| (**v / 2.71 - 1.0).abs() < 0.01)
    .count();
    writeln!(w, "\n{} The start-up from rest peaks at {startup:.3} m/s², {} the steady amplitude and {} 2.71; a cosine start adds \
the response to a 25.4 mm road step at t = 0, whose wheel-hop ringing peaks at {cosine:.3} m/s² ({} 2.71) before it decays to the \
same steady amplitude ({cosine_steady:.3}). A sampled road or a sampled output cannot raise a peak: the samples of a sine never \
exceed its amplitude (our 200 Hz log reads {startup_log:.3} in the start-up). The amplitude is steep in frequency there (the body \
mode is near 1.2 Hz): 2.71 m/s² is the closed-form amplitude at {f_271:.3} Hz, or at 1 Hz on a sine of {:.2} mm instead of 25.4 mm \
(1 inch); either would be a small difference in the report's simulation, which we cannot check.\n",
        if hits == 0 { "None of these readings gives 2.71 m/s² (within 1 %)." } else { "One of these readings gives 2.71 m/s² within 1 %." },
        cmp(startup, analytic), cmp(startup, 2.71), cmp(cosine, 2.71),
        z_271 * 1000.0).unwrap();
    claims.passive_readings = vec![steady, startup, cosine_steady];

    // 2 Hz force-tracking tests.
    let kinds = ["fixed", "adaptive", "regional"];
    let plants = [
        ("mismatch", "symmetric mismatch"),
        ("asym-valve", "asymmetric valve"),
    ];
    let mut runs = Vec::new();
    writeln!(
        w,
        "## 2. Force tracking on the 2 Hz, 1.27 cm sine with mismatched hydraulic parameters\n"
    )
    .unwrap();
    writeln!(w, "Last 10 s of 30 s. force tracking = RMS of (A P_L − F_f) − F_des; rel = that over RMS F_des.\n").unwrap();
    writeln!(
        w,
        "| plant | controller | force tracking RMS (N) | rel | body accel RMS (m/s²) |"
    )
    .unwrap();
    writeln!(w, "|---|---|---|---|---|").unwrap();
    for (p, pdoc) in plants {
        for k in kinds {
            let r = run(&format!("{k}-{p}-sine-2hz.toml"));
            writeln!(
                w,
                "| {pdoc} | `{}` | {:.2} | {:.4} | {:.3} |",
                r.scn.controller.name(),
                r.m("force_tracking_rms"),
                r.m("force_tracking_rel"),
                r.m("sprung_accel_rms")
            )
            .unwrap();
            runs.push((p, k, r));
        }
    }
    for (p, pdoc) in plants {
        let rel = |k: &str| {
            runs.iter()
                .find(|(q, kk, _)| *q == p && *kk == k)
                .map_or(f64::NAN, |(_, _, r)| r.m("force_tracking_rel"))
        };
        let (f, a, g) = (rel("fixed"), rel("adaptive"), rel("regional"));
        claims.rel.push([f, a, g]);
        let verdict = if f > a && a > g * 1.05 {
            "fixed > standard > region-dependent, as the report claims"
        } else if f > a && f > g {
            "both adaptive schemes beat the fixed law, but region-dependent is not clearly better than standard (within 5 %)"
        } else {
            "the report's ranking does NOT hold"
        };
        writeln!(
            w,
            "\n{pdoc}: rel fixed {f:.3}, standard {a:.3}, region-dependent {g:.3}: {verdict}."
        )
        .unwrap();
    }
    writeln!(w, "\nWhy: the fixed law's error is the hydraulic spring (α − α̂) A² of the uncompensated α; adaptation removes it. \
On the symmetric plant both estimate sets of the region-dependent law see the same truth, so it can only equal the standard one. \
On the asymmetric valve one estimate set cannot fit both γ₊ and γ₋: the standard estimates jump with the spool region \
every half period (the report's \"oscillate between two sets of values\") and α̂, γ̂ drift together toward zero (see the plot; \
a longer run would stop when γ̂ reaches zero, the case projection is for), while each region-dependent set settles within a second.\n").unwrap();

    // Estimates relative to the truth.
    let pe = run("adaptive-mismatch-iso8608.toml");
    writeln!(w, "## 3. Where the estimates go\n").unwrap();
    writeln!(w, "Mean estimate over the metric window divided by the plant's true value (1.000 = converged to the truth); \
the initial estimate is the nominal value, i.e. true/nominal⁻¹ at t = 0.\n").unwrap();
    writeln!(
        w,
        "| scenario | set | α̂/α | β̂/β | γ̂/γ | (α̂/γ̂)/(α/γ) | at t = 0 (α, β, γ) |"
    )
    .unwrap();
    writeln!(w, "|---|---|---|---|---|---|---|").unwrap();
    let mut est_row = |r: &Run, set: &str, suffix: &str, negative: bool| {
        let truth = r.scn.vehicle.hyd.coefficients(negative);
        let nom = r.scn.controller.nominal.hyd.coefficients(false);
        let f = |n: &str| r.window_mean(&format!("{n}_hat{suffix}"));
        writeln!(
            w,
            "| `{}` | {set} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3}, {:.3}, {:.3} |",
            r.scn.name,
            f("alpha") / truth.alpha,
            f("beta") / truth.beta,
            f("gamma") / truth.gamma,
            (f("alpha") / f("gamma")) / (truth.alpha / truth.gamma),
            nom.alpha / truth.alpha,
            nom.beta / truth.beta,
            nom.gamma / truth.gamma,
        )
        .unwrap();
    };
    for (p, k, r) in &runs {
        match (*k, *p) {
            ("adaptive", "mismatch") => est_row(r, "one set", "", false),
            ("adaptive", _) => {
                est_row(r, "one set vs x_v ≥ 0", "", false);
                est_row(r, "one set vs x_v < 0", "", true);
            }
            ("regional", _) => {
                est_row(r, "x_v ≥ 0", "_pos", false);
                est_row(r, "x_v < 0", "_neg", true);
            }
            _ => {}
        }
    }
    est_row(&pe, "one set (ISO 8608 C road)", "", false);
    writeln!(
        w,
        "\n| scenario | force tracking RMS (N) | rel |\n|---|---|---|"
    )
    .unwrap();
    writeln!(
        w,
        "| `{}` | {:.2} | {:.4} |\n",
        pe.scn.name,
        pe.m("force_tracking_rms"),
        pe.m("force_tracking_rel")
    )
    .unwrap();
    writeln!(w, "Persistent excitation. The spool mostly cancels the velocity term, x_v ≈ α A (z_s' − z_u') / (γ √(P_s − sgn P_L)), \
so the regressors of α and γ are nearly collinear: only the ratio α/γ is identified (column (α̂/γ̂)/(α/γ) ≈ 1), \
the individual estimates stop short of the truth, and β, whose term β P_L is ≈ 1e-3 of P_L', is practically unexcited. \
So on the 2 Hz sine the estimates do NOT converge to the true values while the force error does converge — what the \
report's analysis guarantees. The random ISO 8608 road does not fix this: the collinearity comes from the law itself \
(the spool follows the suspension velocity at every frequency), not from a poor road; its estimates still move slowly \
at 30 s and are no closer to the truth. Its force error is larger because the desired force contains wheel-hop-band \
content that the k = 30 1/s surface does not follow.\n").unwrap();
    // β with a gain of its own.
    let pb = run("adaptive-mismatch-sine-2hz-beta.toml");
    let standard = runs
        .iter()
        .find(|(p, k, _)| *p == "mismatch" && *k == "adaptive")
        .map(|(_, _, r)| r)
        .unwrap();
    let beta_true = pb.scn.vehicle.hyd.coefficients(false).beta;
    let beta_ratio = pb.window_mean("beta_hat") / beta_true;
    claims.beta = (beta_ratio, pb.m("force_tracking_rel"));
    writeln!(w, "### A gain of its own for β\n").unwrap();
    writeln!(
        w,
        "| scenario | ρ_β (1/Pa²) | β̂/β | β̂ (1/s) | force tracking rel |\n|---|---|---|---|---|"
    )
    .unwrap();
    for (r, rho) in [(standard, "1e-15"), (&pb, "1e-12")] {
        writeln!(
            w,
            "| `{}` | {rho} | {:.3} | {:.3} | {:.4} |",
            r.scn.name,
            r.window_mean("beta_hat") / beta_true,
            r.window_mean("beta_hat"),
            r.m("force_tracking_rel")
        )
        .unwrap();
    }
    writeln!(w, "\nWith the β gain 1000× the others, β̂ leaves its start within half a second and goes negative: {:.2} on average over the \
last 10 s (β̂/β = {beta_ratio:.3}), still drifting slowly at 30 s (the plot, bottom panel): the report's observation of a negative β estimate {}. β̂ is then not an estimate of the true β but the value that, together with \
α̂ and γ̂, best fits the force error: it absorbs the part of the mismatch the nearly collinear α and γ regressors leave, and the \
force tracking improves from {:.3} to {:.3} (rel).\n",
        pb.window_mean("beta_hat"),
        if beta_ratio < 0.0 { "appears" } else { "does NOT appear" },
        standard.m("force_tracking_rel"), pb.m("force_tracking_rel")).unwrap();

    let estimates = estimates_csv(
        &[
            (
                runs_of(&runs, "asym-valve", "regional"),
                "regional",
                &["_pos", "_neg"],
            ),
            (runs_of(&runs, "asym-valve", "adaptive"), "adaptive", &[""]),
        ],
        &[(standard, "equal-gains"), (&pb, "beta-gain")],
    );

    // The stiff tyre (the report's Figs. 2 and 3).
    let soft = &lin_p;
    let stiff = run("passive-sine-1hz-stiff-tyre.toml");
    let hf = |r: &Run| {
        let (t, a) = r.column("sprung_accel");
        high_pass(t, a, 5.0, (0.0, 1.0))
    };
    let steady = |r: &Run| {
        let (t, a) = r.column("sprung_accel");
        peak_in(t, a, (5.0, 10.0))
    };
    let (hs, hk) = (hf(soft), hf(&stiff));
    let sine = sine_csv(&[
        (soft, "passive"),
        (&lin_s, "skyhook"),
        (&hyd_s, "skyhook-force-tracking"),
        (&stiff, "passive-stiff-tyre"),
    ]);
    claims.stiff_hf = (hs.0, hk.0);
    writeln!(w, "### The stiff tyre\n").unwrap();
    writeln!(w, "The report's passive road test with k_t raised from 190 000 to 19 000 000 N/m (its text; the caption prints 1.9e9), \
`passive-sine-1hz-stiff-tyre.toml` against `passive-sine-1hz.toml`. High-frequency part: the body acceleration through a \
second-order Butterworth high-pass at 5 Hz, over the first second (the start-up, where the wheel-hop mode is excited).\n").unwrap();
    writeln!(w, "| k_t (N/m) | wheel-hop mode (Hz) | high-pass RMS, 0–1 s (m/s²) | high-pass peak, 0–1 s (m/s²) | steady amplitude, 5–10 s (m/s²) |\n|---|---|---|---|---|").unwrap();
    for (r, (rms, peak)) in [(soft, hs), (&stiff, hk)] {
        let c = &r.scn.vehicle.car;
        writeln!(
            w,
            "| {:.0} | {:.1} | {rms:.3} | {peak:.3} | {:.3} |",
            c.kt,
            ((c.kt + c.ks) / c.mu).sqrt() / (2.0 * std::f64::consts::PI),
            steady(r)
        )
        .unwrap();
    }
    writeln!(w, "\nThe stiff tyre moves the wheel-hop mode up and leaves it lightly damped (only b_s damps it), so the start-up \
rings more in the high-frequency part, {:.2}× in RMS and {:.1}× in peak: the report's inference that softer tyres remove a \
high-frequency oscillation from the body acceleration {}. In steady state at 1 Hz, though, the stiff tyre's body-acceleration amplitude is {:.0} % {} — the ride \
benefit of the soft tyre is in the high-frequency band, not at the body mode.\n",
        hk.0 / hs.0,
        hk.1 / hs.1,
        if hk.0 > hs.0 && hk.1 > hs.1 { "holds in our runs (more clearly in the peaks)" } else { "does NOT hold in our runs" },
        (steady(&stiff) / steady(soft) - 1.0).abs() * 100.0,
        if steady(&stiff) < steady(soft) { "lower" } else { "higher" }).unwrap();

    writeln!(w, "## 4. Estimates converging to two sets\n").unwrap();
    writeln!(w, "![estimates](alleyne-hedrick-estimates.png)\n").unwrap();
    writeln!(w, "Drawn by `scripts/reports/plot_alleyne_hedrick.py` (matplotlib) from its data `alleyne-hedrick-estimates.csv` \
({ESTIMATES_RATE:.0} Hz), which this page's generator writes from `regional-asym-valve-sine-2hz.toml` and `adaptive-asym-valve-sine-2hz.toml` \
(top, middle) and the two symmetric-mismatch runs with equal and with the 1000× β gain (bottom), and checks with the page: \
a stale figure fails the same test.").unwrap();
    (d, [estimates, sine], claims)
}

#[test]
fn reproduction_doc_is_current() {
    let (doc, [estimates, sine], c) = generate();
    // The claims that hold, asserted directly (they must survive a regeneration).
    let (ours, closed) = c.passive;
    assert!(
        (ours / closed - 1.0).abs() < 1e-3,
        "passive {ours} vs closed form {closed}"
    );
    // The independent integration agrees with the closed form in steady state, whatever the
    // start, and the start-up from rest stays below the report's 2.71 m/s².
    let [steady, startup, cosine_steady] = c.passive_readings[..] else {
        panic!("three passive readings")
    };
    assert!(
        (steady / closed - 1.0).abs() < 2e-3 && (cosine_steady / closed - 1.0).abs() < 2e-3,
        "RK4 steady {steady}, cosine start {cosine_steady} vs closed form {closed}"
    );
    assert!(
        startup < 2.71,
        "start-up peak {startup} vs the report's 2.71"
    );
    assert!(
        (0.2..0.35).contains(&c.skyhook_ratio),
        "tracked sky-hook / passive = {}",
        c.skyhook_ratio
    );
    for [fixed, standard, regional] in &c.rel {
        assert!(
            fixed > standard && fixed > regional,
            "the fixed law must have the largest force error: {fixed} {standard} {regional}"
        );
    }
    let [_, standard, regional] = c.rel[1];
    assert!(
        regional < 0.5 * standard,
        "asymmetric valve: region-dependent {regional} vs standard {standard}"
    );
    let (beta_ratio, beta_rel) = c.beta;
    assert!(
        beta_ratio < 0.0 && beta_rel < c.rel[0][1],
        "own β gain: β̂/β = {beta_ratio}, rel {beta_rel} vs standard {}",
        c.rel[0][1]
    );
    let (soft_hf, stiff_hf) = c.stiff_hf;
    assert!(
        stiff_hf > soft_hf,
        "stiff tyre high-frequency part {stiff_hf} vs soft {soft_hf}"
    );
    // The page and the estimates figure's data (the PNG is drawn from that CSV).
    for (file, text) in [
        ("alleyne-hedrick.md", &doc),
        ("alleyne-hedrick-estimates.csv", &estimates),
        ("alleyne-hedrick-sine.csv", &sine),
    ] {
        let path = root().join("docs/reproductions").join(file);
        if std::env::var_os("SUSP_REGENERATE").is_some() {
            std::fs::write(&path, text).unwrap();
            continue;
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == *text,
            "{} is stale: regenerate with SUSP_REGENERATE=1 cargo test -p susp-core --test reproduce_alleyne_hedrick \
             (then scripts/reports/plot_alleyne_hedrick.py for the PNG)",
            path.display()
        );
    }
}
