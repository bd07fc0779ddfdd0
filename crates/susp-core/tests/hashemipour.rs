//! Hashemipour et al. 2014 laws against independent truths: the sliding surfaces and
//! the Lyapunov body acceleration decay at their design rates on an exact nominal model, the
//! integrated reference model's free response has the LQR closed-loop eigenvalues, the PID
//! integrator is bounded, bad keys are rejected, and the paper's qualitative claims that we
//! reproduce hold on the shipped scenarios.

use crate::common::{metrics, shipped};
use nalgebra::{SMatrix, SVector};
use susp_core::control::hydraulic::inverse::AccelSource;
use susp_core::control::hydraulic::pid_reference::Pid;
use susp_core::control::hydraulic::reference_model::{ReferenceDesign, SkyhookReference};
use susp_core::control::hydraulic::sliding_two_surface::Switching;
use susp_core::control::{Lyapunov, LyapunovGains, SlidingGains, SlidingTwoSurface};

use susp_core::integrate::rk4_step;
use susp_core::linalg::eigenvalues;
use susp_core::plant::params::HASHEMIPOUR_2014;
use susp_core::plant::{HydraulicQuarterCar, Plant, RoadSample};
use susp_core::scenario::Scenario;

type V6 = SVector<f64, 6>;

fn plant() -> HydraulicQuarterCar {
    HydraulicQuarterCar {
        car: HASHEMIPOUR_2014.car,
        hyd: HASHEMIPOUR_2014.hydraulic,
    }
}

const DT: f64 = 1e-5;

/// Closed loop on a flat road with the command held over each step; `probe` reads a value after
/// every update. Returns the probes at each sample.
fn closed_loop(x0: V6, steps: usize, mut law: impl FnMut(&V6) -> (f64, f64)) -> Vec<f64> {
    let p = plant();
    let road = RoadSample::default();
    let mut x = x0;
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        let (u, probe) = law(&x);
        out.push(probe);
        let k1 = p.derivative(&x, &u, &road);
        x = rk4_step(&mut |_, xs| p.derivative(xs, &u, &road), 0.0, &x, DT, &k1);
    }
    out
}

/// Decay rate −ln(|s(t₁)| / |s(t₀)|) / (t₁ − t₀) between samples i0 and i1.
fn rate(s: &[f64], i0: usize, i1: usize) -> f64 {
    -(s[i1].abs() / s[i0].abs()).ln() / ((i1 - i0) as f64 * DT)
}

fn sliding() -> SlidingTwoSurface {
    sliding_with(None)
}

fn sliding_with(switching: Option<Switching>) -> SlidingTwoSurface {
    SlidingTwoSurface::new(
        plant(),
        SlidingGains {
            reference: ReferenceDesign::PAPER,
            k1: 90.0,
            k2: 90.0,
            accel: AccelSource::Model,
            switching,
        },
    )
    .unwrap()
}

/// A state away from the sliding manifold: body displaced and moving, pressure off its target.
fn start() -> V6 {
    V6::from([0.01, 0.05, 0.0, -0.02, 3e5, 0.0])
}

/// The spool position the law wants at `x` (so a test can start on the spool surface).
fn spool_target(c: &mut SlidingTwoSurface, x: &V6) -> f64 {
    c.law(x, &RoadSample::default(), 0.0);
    let mut sig = [0.0; 12];
    use susp_core::control::Controller;
    Controller::<6, HydraulicQuarterCar>::signal_values(c, &mut sig);
    sig[8]
}

/// The pressure surface's decay rate from a start on the spool surface, and its start value,
/// for the sliding law with `switching`.
fn pressure_surface_rate(switching: Option<Switching>) -> (f64, f64) {
    let mut c = sliding_with(switching);
    let mut x0 = start();
    // Iterate x_v onto x_v,des(x) (x_v enters x_v,des only through P_L' in its derivative).
    for _ in 0..5 {
        x0[5] = spool_target(&mut c, &x0);
    }
    let mut c = sliding_with(switching);
    let s1 = closed_loop(x0, 4000, |x| {
        let u = c.law(x, &RoadSample::default(), 0.0);
        let mut sig = [0.0; 12];
        susp_core::control::Controller::<6, HydraulicQuarterCar>::signal_values(&c, &mut sig);
        (u, sig[7])
    });
    (rate(&s1, 0, 3000), s1[0])
}

#[test]
fn pressure_surface_decays_at_k1() {
    let (k, s1) = pressure_surface_rate(None);
    assert!(
        (k - 90.0).abs() < 0.05 * 90.0,
        "s1 decays at {k} 1/s, not 90"
    );
    assert!(
        s1.abs() > 1e4,
        "the test must start off the surface (s1 = {s1})"
    );
}

#[test]
fn pressure_surface_with_a_boundary_layer_decays_at_k1_plus_eta_over_phi() {
    // Inside the layer (|s₁| < φ) s₁' = −k₁ s₁ − η s₁/φ: the rate k₁ + η/φ = 90 + 60 1/s.
    let (k, s1) = pressure_surface_rate(Some(Switching {
        boundary_layer: 1e7,
        eta: 6e8,
    }));
    assert!(
        (k - 150.0).abs() < 0.05 * 150.0,
        "s1 decays at {k} 1/s, not 150"
    );
    assert!(
        s1.abs() > 1e4 && s1.abs() < 1e7,
        "inside the layer: s1 = {s1}"
    );
}

#[test]
fn spool_surface_decays_at_k2() {
    let mut c = sliding();
    let mut x0 = start();
    x0[5] = spool_target(&mut c, &x0) + 2e-4;
    let mut c = sliding();
    let s2 = closed_loop(x0, 4000, |x| {
        let u = c.law(x, &RoadSample::default(), 0.0);
        let mut sig = [0.0; 12];
        susp_core::control::Controller::<6, HydraulicQuarterCar>::signal_values(&c, &mut sig);
        (u, sig[9])
    });
    let k = rate(&s2, 0, 3000);
    assert!(
        (k - 90.0).abs() < 0.05 * 90.0,
        "s2 decays at {k} 1/s, not 90"
    );
}

#[test]
fn lyapunov_law_makes_body_acceleration_decay_at_lambda() {
    let lambda = 30.0;
    let gains = LyapunovGains {
        lambda,
        k_spool: 90.0,
        accel: AccelSource::Model,
    };
    let p = plant();
    let road = RoadSample::default();
    let mut x0 = V6::from([0.0, 0.0, 0.0, 0.0, 3e5, 0.0]);
    // Start on the spool target so that a' = −λ a holds from t = 0.
    for _ in 0..5 {
        let mut c = Lyapunov::new(p, gains);
        c.law(&x0, &road, 0.0);
        let mut sig = [0.0; 6];
        susp_core::control::Controller::<6, HydraulicQuarterCar>::signal_values(&c, &mut sig);
        x0[5] = sig[3];
    }
    let mut c = Lyapunov::new(p, gains);
    let accel = closed_loop(x0, 6000, |x| {
        let u = c.law(x, &road, 0.0);
        let mut sig = [0.0; 6];
        susp_core::control::Controller::<6, HydraulicQuarterCar>::signal_values(&c, &mut sig);
        (u, p.outputs(x, &u, &road).sprung_accel)
    });
    let k = rate(&accel, 0, 5000);
    assert!(accel[0].abs() > 0.1, "a(0) = {}", accel[0]);
    assert!(
        (k - lambda).abs() < 0.05 * lambda,
        "a decays at {k} 1/s, not λ = {lambda}"
    );
}

#[test]
fn integrated_reference_model_has_the_lqr_eigenvalues() {
    let mut r = SkyhookReference::new(&HASHEMIPOUR_2014.car, &ReferenceDesign::PAPER).unwrap();
    // State-transition matrix over T from the integrated free response (road at rest).
    let t = 0.01;
    let mut phi = SMatrix::<f64, 4, 4>::zeros();
    for j in 0..4 {
        let mut e = SVector::<f64, 4>::zeros();
        e[j] = 1.0;
        r.set_state(e);
        r.advance(0.0, &RoadSample::default());
        r.advance(t, &RoadSample::default());
        phi.set_column(j, r.state());
    }
    let mu = eigenvalues(&phi).unwrap();
    let mut got: Vec<(f64, f64)> = mu
        .iter()
        .map(|m| (m.norm().ln() / t, m.arg() / t))
        .collect();
    let mut want: Vec<(f64, f64)> = r.closed_loop.iter().map(|l| (l.re, l.im)).collect();
    let key = |a: &(f64, f64), b: &(f64, f64)| (a.0, a.1).partial_cmp(&(b.0, b.1)).unwrap();
    got.sort_by(key);
    want.sort_by(key);
    for (g, w) in got.iter().zip(&want) {
        let scale = (w.0 * w.0 + w.1 * w.1).sqrt();
        assert!(
            ((g.0 - w.0).powi(2) + (g.1 - w.1).powi(2)).sqrt() < 1e-6 * scale,
            "eigenvalue {g:?} of the integrated model vs {w:?} from lqr"
        );
        assert!(w.0 < 0.0, "the LQR closed loop must be stable: {w:?}");
    }
}

#[test]
fn pid_integrator_is_bounded_and_recovers_from_saturation() {
    let mut pid = Pid {
        kp: 5e-6,
        ki: 5e-5,
        kd: 0.0,
        t_filter: 5e-3,
        u_max: 1e-3,
        ..Pid::default()
    };
    let mut u = 0.0;
    for _ in 0..100_000 {
        u = pid.update(10.0, 1e-3);
    }
    // Conditional integration stops the integrator where K_p e + K_i ∫e reaches u_max.
    assert!((u - 1e-3).abs() < 1e-6, "u = {u}");
    assert!(
        pid.ki * pid.integral <= pid.u_max * (1.0 + 1e-12),
        "K_i ∫e = {}",
        pid.ki * pid.integral
    );
    // Without windup the output leaves saturation within (u_max/K_i)/|e| s of an error reversal;
    // an unclamped integrator (∫e = 1000 m/s) would need 10 000 s.
    let mut steps = 0;
    while pid.update(-10.0, 1e-3) >= 1e-3 {
        steps += 1;
        assert!(steps < 3_000, "still saturated after {steps} steps");
    }
}

fn parse_err(text: &str) -> String {
    Scenario::parse(text, Some("t.toml"))
        .unwrap_err()
        .to_string()
}

const HEAD: &str = "name = \"t\"\n[sim]\nduration = 0.1\ndt = 1e-4\n[road]\nkind = \"flat\"\n";

#[test]
fn bad_keys_are_rejected_with_their_ranges() {
    let hyd = "[vehicle]\nmodel = \"quarter-car-hydraulic\"\npreset = \"hashemipour-2014\"\n";
    let e = parse_err(&format!(
        "{HEAD}{hyd}[controller]\nkind = \"sliding-two-surface\"\nk1 = -1.0\n"
    ));
    assert!(e.contains("k1") && e.contains("t.toml"), "{e}");
    let e = parse_err(&format!(
        "{HEAD}{hyd}[controller]\nkind = \"pid-reference\"\nr = 0.0\n"
    ));
    assert!(e.contains("r"), "{e}");
    let e = parse_err(&format!(
        "{HEAD}{hyd}[controller]\nkind = \"lyapunov\"\nlamda = 3.0\n"
    ));
    assert!(e.contains("lambda"), "{e}");
    let e = parse_err(&format!(
        "{HEAD}[vehicle]\nmodel = \"quarter-car\"\n[controller]\nkind = \"lyapunov\"\n"
    ));
    assert!(e.contains("quarter-car-hydraulic"), "{e}");
    // An undamped nominal model with Q = 0: no stabilising Riccati solution.
    let e = parse_err(&format!(
        "{HEAD}{hyd}[controller]\nkind = \"sliding-two-surface\"\nc_sky = 0.0\nbs = 0.0\nbt = 0.0\n\
         q_tyre = 0.0\nq_wheel_velocity = 0.0\nq_travel = 0.0\nq_body_velocity = 0.0\n"
    ));
    assert!(e.contains("LQR design"), "{e}");
}

fn metric(file: &str, name: &str) -> f64 {
    crate::common::metric(
        &metrics(&shipped(&format!("hashemipour-2014/{file}.toml"))),
        name,
    )
}

#[test]
fn sliding_beats_passive_and_stays_in_the_workspace() {
    for road in ["bump", "random"] {
        let s = metric(&format!("sliding-{road}"), "sprung_accel_rms");
        let p = metric(&format!("passive-{road}"), "sprung_accel_rms");
        assert!(s < p, "{road}: sliding {s} vs passive {p} m/s²");
        let travel = metric(&format!("sliding-{road}"), "susp_travel_peak");
        assert!(travel < 0.08, "{road}: sliding travel {travel} m");
    }
}
