//! H∞ synthesis on random generalised plants (n ≤ 10, general D12 and D21 with cross terms):
//! the closed loop is stable and its peak gain, measured on a dense frequency grid, is at most
//! γ (1 + 1e-3) — and at least 0.99 γ, which certifies γ within 1 % of the optimum (no
//! controller does better than the optimum, and this one reaches γ). Broken DGKF assumptions
//! are typed errors that say which.

use nalgebra::{Complex, DMatrix};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use susp_core::linalg::{HinfError, hinfsyn};

fn random(rng: &mut ChaCha8Rng, r: usize, c: usize) -> DMatrix<f64> {
    let normal = Normal::new(0.0, 0.6).expect("a valid normal");
    DMatrix::from_fn(r, c, |_, _| normal.sample(rng))
}

/// σ_max of D + C (jωI − A)⁻¹ B.
fn sigma_max(m: &[DMatrix<f64>; 4], w: f64) -> f64 {
    let [a, b, c, d] = m;
    let n = a.nrows();
    let cx = |x: &DMatrix<f64>| x.map(|v| Complex::new(v, 0.0));
    let s = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, w) - cx(a);
    let g = cx(c) * s.lu().solve(&cx(b)).expect("no pole on the axis") + cx(d);
    g.singular_values().max()
}

/// The peak over a log grid of 800 points from 1e-3 times the slowest pole's modulus to 1e3
/// times the fastest, refined around the largest.
fn peak(m: &[DMatrix<f64>; 4]) -> f64 {
    peak_on(m, 800)
}

/// [`peak`] on `points` grid points.
fn peak_on(m: &[DMatrix<f64>; 4], points: usize) -> f64 {
    let poles: Vec<f64> = m[0]
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .collect();
    let lo = poles
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(1e-9)
        * 1e-3;
    let hi = poles.iter().copied().fold(0.0, f64::max).max(lo * 1e3) * 1e3;
    let grid: Vec<f64> = (0..points)
        .map(|k| lo * (hi / lo).powf(k as f64 / (points - 1) as f64))
        .collect();
    let (mut best, mut at) = (sigma_max(m, 0.0), 0usize);
    for (k, &w) in grid.iter().enumerate() {
        let s = sigma_max(m, w);
        if s > best {
            (best, at) = (s, k);
        }
    }
    let (lo, hi) = (
        grid[at.saturating_sub(1)],
        grid[(at + 1).min(grid.len() - 1)],
    );
    for k in 0..=200 {
        best = best.max(sigma_max(m, lo + (hi - lo) * k as f64 / 200.0));
    }
    best
}

#[test]
fn random_plants_meet_their_gamma_and_gamma_is_optimal() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    // Sizes up to 10 states; one and two controls and measurements.
    for (case, n) in [2, 3, 5, 7, 10].into_iter().enumerate() {
        let (ncon, nmeas) = (1 + case % 2, 1 + (case / 2) % 2);
        let (m1, p1) = (nmeas + case % 3, ncon + 1);
        let a = random(&mut rng, n, n) * 2.0;
        let b = random(&mut rng, n, m1 + ncon);
        let c = random(&mut rng, p1 + nmeas, n);
        let mut d = DMatrix::zeros(p1 + nmeas, m1 + ncon);
        d.view_mut((0, m1), (p1, ncon))
            .copy_from(&(random(&mut rng, p1, ncon) + DMatrix::identity(p1, ncon)));
        d.view_mut((p1, 0), (nmeas, m1))
            .copy_from(&(random(&mut rng, nmeas, m1) + DMatrix::identity(nmeas, m1)));
        let design =
            hinfsyn(&a, &b, &c, &d, nmeas, ncon).unwrap_or_else(|e| panic!("case {case}: {e}"));
        let cl = &design.closed_loop;
        let eig = cl[0].complex_eigenvalues();
        assert!(
            eig.iter().all(|l| l.re < 0.0),
            "case {case}: unstable closed loop {eig}"
        );
        let g = design.gamma;
        let pk = peak(cl);
        assert!(
            pk <= g * (1.0 + 1e-3),
            "case {case} (n = {n}): peak {pk} above γ = {g}"
        );
        assert!(
            pk >= 0.99 * g,
            "case {case} (n = {n}): peak {pk} well below γ = {g}: not optimal"
        );
    }
}

#[test]
fn broken_assumptions_are_named() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -0.5]);
    let b = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 1.0]);
    let c = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let mut d = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 0.0, 1.0, 1.0, 0.0]);
    assert!(hinfsyn(&a, &b, &c, &d, 1, 1).is_ok());
    let which = |d: &DMatrix<f64>, b: &DMatrix<f64>| match hinfsyn(&a, b, &c, d, 1, 1) {
        Err(HinfError::Assumption { assumption, .. }) => assumption,
        other => panic!("{other:?}"),
    };
    d[(0, 0)] = 0.5;
    assert_eq!(which(&d, &b), "D11 = 0");
    d[(0, 0)] = 0.0;
    d[(1, 1)] = 0.0;
    assert_eq!(which(&d, &b), "D12 full column rank");
    d[(1, 1)] = 1.0;
    // An unstable mode the control cannot reach.
    let a_bad = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let b_bad = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 1.0, 1.0]);
    let e = hinfsyn(&a_bad, &b_bad, &c, &d, 1, 1).unwrap_err();
    assert!(e.to_string().contains("(A, B2) stabilisable"), "{e}");
    // An undamped mode that z does not see: an invariant zero of (A, B2, C1, D12) at ±j.
    let a_osc = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let mut c_blind = c.clone();
    c_blind.row_mut(0).fill(0.0);
    let e = hinfsyn(&a_osc, &b, &c_blind, &d, 1, 1).unwrap_err();
    assert!(
        e.to_string()
            .contains("(A, B2, C1, D12) on the imaginary axis"),
        "{e}"
    );
    let e = hinfsyn(&a, &b, &c, &d, 0, 1).unwrap_err();
    assert!(matches!(e, HinfError::Shape(_)), "{e}");
}

/// `kind = "hinf"` on the shipped bump: designed while validating, it halves the passive body
/// acceleration from travel and acceleration measurements; a design without a penalised
/// control (w_accel = w_force = 0) is a scenario error naming the broken assumption.
#[test]
fn hinf_controller_beats_passive_and_reports_broken_designs() {
    use susp_core::engine::{Hooks, run};
    use susp_core::scenario::{ControllerKind, Scenario};

    let text = include_str!("../../../scenarios/examples/hinf-bump.toml");
    let scn = Scenario::parse(text, None).unwrap();
    let ControllerKind::Hinf(susp_core::scenario::HinfSpec::Quarter(law)) = &*scn.controller.kind
    else {
        panic!("an hinf scenario");
    };
    assert!(law.gamma.is_finite() && law.gamma > 0.0);
    let rms = |s: &Scenario| {
        run(s, &mut [], &mut Hooks::default())
            .unwrap()
            .get("sprung_accel_rms")
            .unwrap()
            .as_f64()
    };
    let passive = Scenario::parse(
        include_str!("../../../scenarios/mpc/bump-passive.toml"),
        None,
    )
    .unwrap();
    let (h, p) = (rms(&scn), rms(&passive));
    assert!(h < 0.6 * p, "hinf {h} vs passive {p}");
    let bad = text.replace(
        "kind = \"hinf\"",
        "kind = \"hinf\"\nw_accel = 0.0\nw_force = 0.0",
    );
    let e = Scenario::parse(&bad, None).unwrap_err().to_string();
    assert!(
        e.contains("D12 full column rank") && e.contains("controller.w_force"),
        "{e}"
    );
}

/// The H∞ closed loop linearises (plant and controller states, the continuous design) and is
/// stable; the sampled law, run every 0.25 ms step by sine sweep, follows it to 0.5 % and 1°
/// (the sampling of the controller is all that separates them).
#[test]
fn hinf_closed_loop_linearises_and_matches_its_sine_sweep() {
    use susp_core::linear::{SweepOptions, frequency_response, linearize, sine_sweep};
    use susp_core::scenario::Scenario;

    let text = include_str!("../../../scenarios/examples/hinf-bump.toml")
        .replace("rate = 200.0\n", "")
        .replace("dt = 1e-3", "dt = 2.5e-4");
    let scn = Scenario::parse(&text, None).unwrap();
    let model = linearize(&scn, false).unwrap();
    assert_eq!(model.law, Some("hinf"));
    assert_eq!(model.a.nrows(), 8);
    assert!(model.a.complex_eigenvalues().iter().all(|l| l.re < 0.0));
    let freqs = [0.5, 1.5, 4.0, 9.0];
    let outs = ["sprung_accel", "susp_travel"];
    let want = frequency_response(&model, "road_height", &outs, &freqs).unwrap();
    let opts = SweepOptions {
        amplitude: 0.005,
        settle: None,
        jobs: 2,
    };
    let got = sine_sweep(&scn, "road_height", &outs, &freqs, &opts).unwrap();
    for (o, name) in outs.iter().enumerate() {
        for (k, f) in freqs.iter().enumerate() {
            let (g, w) = (got.response[o][k], want.response[o][k]);
            let gain = (g.norm() - w.norm()).abs() / w.norm();
            let phase = (g / w).arg().to_degrees().abs();
            assert!(gain < 5e-3 && phase < 1.0, "{name} at {f} Hz: {g} vs {w}");
        }
    }
}

/// The plant a scenario's H∞ law is designed on (its `[vehicle]`, linearised at rest; the
/// scenario read without its controller, which would design the law).
fn vehicle_of(text: &str) -> susp_core::linear::LinearModel {
    let head = text.split("[controller]").next().unwrap();
    let scn = susp_core::scenario::Scenario::parse(head, None).unwrap();
    susp_core::linear::linearize(&scn, true).unwrap()
}

/// The default keys of `kind = "hinf"` as weights (constant filters).
fn flat_weights() -> susp_core::linear::hinf_plant::HinfWeighting {
    use susp_core::linear::hinf_plant::{HinfWeighting, Weight};
    HinfWeighting {
        accel: Weight::constant(1.0),
        travel: 10.0,
        tyre: 100.0,
        force: Weight::constant(1e-4),
        command: 0.0,
        road: 1.0,
        road_corner: None,
        noise_travel: 1e-3,
        noise_accel: 0.1,
        noise_force: 10.0,
    }
}

const BUMP: &str = include_str!("../../../scenarios/examples/hinf-bump.toml");
const FILTERS: &str = include_str!("../../../scenarios/examples/hinf-filters-bump.toml");
const VALVE: &str = include_str!("../../../scenarios/examples/hinf-force-actuator-bump.toml");
const FULL: &str = include_str!("../../../scenarios/examples/hinf-full-car-bump.toml");

/// The generalised plant assembled from the linearised quarter car (relative to the road:
/// ξ = x − E z_r) poses the problem that `control/lq/hinf.rs` writes out by hand in other
/// coordinates: the same optimal γ (to the bisection's 1e-4), output and state feedback —
/// and state feedback, which measures more, needs no larger γ.
#[test]
fn generalised_plant_of_the_quarter_car_is_the_analytic_one() {
    use susp_core::control::lq::hinf::{HinfLaw, HinfWeights};
    use susp_core::linear::hinf_plant::{Measurements, default_measurements, design};
    use susp_core::plant::params;

    let model = vehicle_of(BUMP);
    let w = flat_weights();
    let meas = Measurements::Outputs(default_measurements(&model));
    assert_eq!(
        meas,
        Measurements::Outputs(vec!["sprung_accel".into(), "susp_travel".into()])
    );
    let (_, syn) = design(&model, &w, &meas, 5e-3, 1e4).unwrap();
    let analytic = HinfWeights {
        accel: 1.0,
        travel: 10.0,
        tyre: 100.0,
        force: 1e-4,
        road: 1.0,
        noise_travel: 1e-3,
        noise_accel: 0.1,
    };
    let car = params::HASHEMIPOUR_2014.car;
    let old = HinfLaw::new(&car, &analytic, 5e-3, 1e4).unwrap();
    assert!(
        (syn.gamma - old.gamma).abs() < 3e-4 * old.gamma,
        "{} vs {}",
        syn.gamma,
        old.gamma
    );
    let (_, state) = design(&model, &w, &Measurements::State, 5e-3, 1e4).unwrap();
    assert!(
        state.gamma <= syn.gamma * (1.0 + 1e-4),
        "{} vs {}",
        state.gamma,
        syn.gamma
    );
}

/// Every model's design with filters meets its weighted bound: the generalised closed loop is
/// stable and its peak gain on a dense grid is at most γ (1 + 1e-3); and the closed loop of the
/// simulated vehicle with the continuous controller (`susp linearize`) is stable.
#[test]
fn every_model_meets_its_weighted_bound() {
    use susp_core::linear::hinf_plant::{Measurements, Weight, default_measurements, design};
    use susp_core::linear::linearize;
    use susp_core::scenario::Scenario;

    let mut filtered = flat_weights();
    filtered.accel = Weight::comfort(1.0, 1.0, 8.0, 0.1);
    filtered.force = Weight::rising(1e-4, 5.0, 100.0);
    filtered.road_corner = Some(20.0);
    let mut valve = flat_weights();
    valve.command = 10.0;
    // The full car's design (18 states, seconds in a debug build) is checked by its scenario in
    // release (tests/python/test_hinf.py); the half car is the same code on two corners.
    let half = FULL
        .replace("model = \"full-car\"", "model = \"half-car\"")
        .replace("\"ifac-2008\"", "\"ifac-2008-half\"");
    let cases = [
        ("quarter, filters", FILTERS, filtered.clone(), false),
        ("quarter, filters, state", FILTERS, filtered, true),
        ("fast valve", VALVE, valve.clone(), false),
        ("fast valve, state", VALVE, valve, true),
        ("half car", half.as_str(), flat_weights(), false),
    ];
    for (case, text, w, state) in cases {
        let model = vehicle_of(text);
        let meas = if state {
            Measurements::State
        } else {
            Measurements::Outputs(default_measurements(&model))
        };
        let (_, syn) =
            design(&model, &w, &meas, 1e-3, 1e4).unwrap_or_else(|e| panic!("{case}: {e}"));
        let cl = &syn.closed_loop;
        let stable = cl[0].complex_eigenvalues().iter().all(|l| l.re < 0.0);
        assert!(stable, "{case}: unstable weighted loop");
        let p = peak_on(cl, 300);
        assert!(
            p <= syn.gamma * (1.0 + 1e-3),
            "{case}: peak {p} above γ {}",
            syn.gamma
        );
        assert!(
            p >= 0.9 * syn.gamma,
            "{case}: peak {p} far below γ {}",
            syn.gamma
        );
    }
    for text in [FILTERS, VALVE, half.as_str()] {
        let scn = Scenario::parse(text, None).unwrap();
        let lin = linearize(&scn, false).unwrap();
        assert_eq!(lin.law, Some("hinf"));
        let worst = lin
            .a
            .complex_eigenvalues()
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst < 0.0, "{}: closed loop pole at Re {worst}", scn.name);
    }
}

/// A comfort weight three times larger in 1–8 Hz (the same outside: w_a = 3, floor 1/3) lowers
/// the closed loop's body acceleration over road velocity in that band.
#[test]
fn comfort_band_lowers_body_acceleration_in_the_band() {
    use susp_core::linear::frequency_response;
    use susp_core::linear::hinf_plant::{
        Measurements, Weight, closed_loop, default_measurements, design,
    };

    let model = vehicle_of(BUMP);
    let meas = Measurements::Outputs(default_measurements(&model));
    let band_gain = |w: &susp_core::linear::hinf_plant::HinfWeighting| {
        let (law, _) = design(&model, w, &meas, 1e-3, 1e4).unwrap();
        let cl = closed_loop(model.clone(), &law).unwrap();
        let freqs: Vec<f64> = (0..15).map(|k| 1.0 * 8f64.powf(k as f64 / 14.0)).collect();
        let r = frequency_response(&cl, "road_velocity", &["sprung_accel"], &freqs).unwrap();
        r.response[0].iter().map(|g| g.norm()).sum::<f64>() / freqs.len() as f64
    };
    let flat = flat_weights();
    let mut band = flat_weights();
    band.accel = Weight::comfort(3.0, 1.0, 8.0, 1.0 / 3.0);
    assert!((band.accel.gain(1e-3) - 1.0).abs() < 0.01);
    assert!((band.accel.gain(8f64.sqrt()) - 3.0).abs() < 1e-9);
    let (g_flat, g_band) = (band_gain(&flat), band_gain(&band));
    assert!(g_band < 0.9 * g_flat, "band {g_band} vs flat {g_flat}");
}

/// The keys' errors: an unknown measurement lists the model's outputs at the key; the fast-valve
/// model without a command weight breaks D12's rank (named); a list of outputs parses; a
/// bound and its weight together are refused.
#[test]
fn hinf_keys_report_located_errors() {
    use susp_core::scenario::Scenario;

    let with = |text: &str, keys: &str| {
        text.replace("kind = \"hinf\"", &format!("kind = \"hinf\"\n{keys}"))
    };
    let err = |t: String| Scenario::parse(&t, None).unwrap_err().to_string();
    let e = err(with(
        BUMP,
        "measurements = [\"susp_travel\", \"body_accel\"]",
    ));
    assert!(
        e.contains("controller.measurements")
            && e.contains("body_accel")
            && e.contains("tyre_deflection"),
        "{e}"
    );
    let e = err(VALVE.replace("w_command = 10.0\n", ""));
    assert!(
        e.contains("D12 full column rank") && e.contains("w_command"),
        "{e}"
    );
    let e = err(with(BUMP, "travel_bound = 0.08\nw_travel = 3.0"));
    assert!(e.contains("controller.travel_bound"), "{e}");
    let e = err(with(BUMP, "measurements = \"all\""));
    assert!(e.contains("\"state\""), "{e}");
    let listed = with(BUMP, "measurements = [\"susp_travel\", \"tyre_force\"]");
    Scenario::parse(&listed, None).unwrap_or_else(|e| panic!("{e}"));
}
