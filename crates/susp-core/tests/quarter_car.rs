//! Linear quarter car against hand-derived truths: the frequency response of the mechanics and
//! the energy balance.

use nalgebra::{Complex, SVector};
use susp_core::integrate::rk4_step;
use susp_core::plant::params::{ALLEYNE_HEDRICK, HASHEMIPOUR_2014};
use susp_core::plant::{Plant, QuarterCar, QuarterCarParams, RoadSample};
use susp_core::road::{Bump, Road, Sine};

type V4 = SVector<f64, 4>;
type C = Complex<f64>;

/// |z_s''| / |z_r| at ω (rad/s) from the mechanics written out by hand:
///
/// ```text
/// m_s z_s'' = −k_s (z_s − z_u) − b_s (z_s' − z_u')
/// m_u z_u'' =  k_s (z_s − z_u) + b_s (z_s' − z_u') − k_t (z_u − z_r) − b_t (z_u' − z_r')
/// ```
///
/// With z = Z e^{jωt}:
///
/// ```text
/// [ k_s + jω b_s − ω² m_s          −(k_s + jω b_s)                     ] [Z_s]   [      0       ]
/// [ −(k_s + jω b_s)     k_s + k_t + jω (b_s + b_t) − ω² m_u ] [Z_u] = [ (k_t + jω b_t) Z_r ]
/// ```
fn accel_gain(p: &QuarterCarParams, w: f64) -> f64 {
    let j = C::new(0.0, 1.0);
    let susp = C::new(p.ks, 0.0) + j * (w * p.bs);
    let tyre = C::new(p.kt, 0.0) + j * (w * p.bt);
    let a11 = susp - w * w * p.ms;
    let a12 = -susp;
    let a21 = -susp;
    let a22 = susp + tyre - w * w * p.mu;
    let (b1, b2) = (C::new(0.0, 0.0), tyre);
    // Cramer's rule.
    let det = a11 * a22 - a12 * a21;
    let zs = (b1 * a22 - a12 * b2) / det;
    let zu = (a11 * b2 - a21 * b1) / det;
    // Residual check of the solve itself.
    assert!((a11 * zs + a12 * zu - b1).norm() < 1e-9 * p.kt);
    assert!((a21 * zs + a22 * zu - b2).norm() < 1e-9 * p.kt);
    (zs * (-w * w)).norm()
}

/// Simulated steady-state |z_s''| amplitude: RK4 at `dt`, max over the last `periods` periods.
fn simulated_accel_amplitude(
    p: &QuarterCarParams,
    amp: f64,
    f: f64,
    dt: f64,
    t_settle: f64,
    periods: f64,
) -> f64 {
    let car = QuarterCar { p: *p };
    let mut road = Sine {
        amplitude: amp,
        frequency: f,
        start: 0.0,
    };
    let mut x = car.equilibrium(&road.sample(0.0));
    let n_settle = (t_settle / dt).round() as usize;
    let n_meas = (periods / f / dt).round() as usize;
    let mut peak = 0.0f64;
    for i in 0..n_settle + n_meas {
        let t = i as f64 * dt;
        let mut rhs = |t: f64, x: &V4| car.derivative(x, &0.0, &road.sample(t));
        let k1 = rhs(t, &x);
        x = rk4_step(&mut rhs, t, &x, dt, &k1);
        if i + 1 >= n_settle {
            let t1 = t + dt;
            let y = car.outputs(&x, &0.0, &road.sample(t1));
            peak = peak.max(y.sprung_accel.abs());
        }
    }
    peak
}

#[test]
fn sine_road_steady_state_acceleration_matches_transfer_function() {
    let amp = 0.0254;
    for (name, p) in [
        ("alleyne-hedrick", ALLEYNE_HEDRICK.car),
        ("hashemipour (b_t = 500)", HASHEMIPOUR_2014.car),
    ] {
        for &f in &[0.5, 1.0, 1.5, 3.0, 6.0, 9.5, 15.0] {
            let w = core::f64::consts::TAU * f;
            let expected = amp * accel_gain(&p, w);
            // Required: 0.5 %. Achieved ≤ 3e-5; the bound is set by the sampled peak (≤ 2.8e-4 at 15 Hz).
            // Body mode decays at ζω ≈ 1.7 1/s: 12 s leaves < 1e-8 of the transient.
            let got = simulated_accel_amplitude(&p, amp, f, 5e-4, 12.0, 3.0);
            let rel = (got - expected).abs() / expected;
            eprintln!(
                "{name}: f = {f:5.2} Hz  analytic {expected:.5} m/s²  simulated {got:.5} m/s²  rel err {rel:.2e}"
            );
            assert!(
                rel < 1e-3,
                "{name} at {f} Hz: simulated {got}, analytic {expected} (rel {rel:.3e})"
            );
        }
    }
}

#[test]
fn transfer_function_limits() {
    // Independent sanity of the hand-written solve: at ω → 0 the car follows the road
    // (|Z_s / Z_r| → 1, so |z_s''| ≈ ω²); the body resonance sits near √(k_s k_t / (k_s + k_t) / m_s).
    let p = ALLEYNE_HEDRICK.car;
    let w = 1e-3;
    assert!((accel_gain(&p, w) / (w * w) - 1.0).abs() < 1e-4);
    let w_body = (p.ks * p.kt / (p.ks + p.kt) / p.ms).sqrt();
    let disp = |w: f64| accel_gain(&p, w) / (w * w);
    let mut best = (0.0, 0.0);
    let mut w = 1.0;
    while w < 20.0 {
        if disp(w) > best.1 {
            best = (w, disp(w));
        }
        w += 0.01;
    }
    assert!(
        (best.0 - w_body).abs() / w_body < 0.1,
        "body resonance at {} rad/s, expected ≈ {w_body}",
        best.0
    );
}

/// Mechanical energy of the quarter car: kinetic + suspension spring + tyre spring.
fn energy(p: &QuarterCarParams, x: &V4, zr: f64) -> f64 {
    0.5 * p.ms * x[1] * x[1]
        + 0.5 * p.mu * x[3] * x[3]
        + 0.5 * p.ks * (x[0] - x[2]).powi(2)
        + 0.5 * p.kt * (x[2] - zr).powi(2)
}

/// Simpson's rule on uniformly spaced samples (odd count).
fn simpson(y: &[f64], h: f64) -> f64 {
    assert!(y.len() % 2 == 1);
    let n = y.len() - 1;
    let mut s = y[0] + y[n];
    for (i, v) in y.iter().enumerate().take(n).skip(1) {
        s += if i % 2 == 1 { 4.0 * v } else { 2.0 * v };
    }
    s * h / 3.0
}

#[test]
fn free_response_energy_decay_equals_damper_dissipation() {
    // Flat road, released from a displaced state. d/dt E = −b_s (z_s' − z_u')² − b_t z_u'².
    let p = HASHEMIPOUR_2014.car;
    let car = QuarterCar { p };
    let flat = RoadSample::default();
    let dt = 1e-4;
    let n = 30_000; // 3 s
    let mut x = V4::new(0.05, 0.0, -0.01, 0.2);
    let e0 = energy(&p, &x, 0.0);
    let mut diss = Vec::with_capacity(n + 1);
    let d = |x: &V4| p.bs * (x[1] - x[3]).powi(2) + p.bt * x[3] * x[3];
    diss.push(d(&x));
    for i in 0..n {
        let t = i as f64 * dt;
        let mut rhs = |_t: f64, x: &V4| car.derivative(x, &0.0, &flat);
        let k1 = rhs(t, &x);
        x = rk4_step(&mut rhs, t, &x, dt, &k1);
        diss.push(d(&x));
    }
    let e1 = energy(&p, &x, 0.0);
    let dissipated = simpson(&diss, dt);
    let balance = (e0 - e1 - dissipated) / e0;
    eprintln!(
        "free response: E0 = {e0:.6} J, E(T) = {e1:.3e} J, ∫D dt = {dissipated:.6} J, balance {balance:.2e} of E0"
    );
    assert!(e1 < 0.05 * e0, "most energy should be gone after 3 s");
    assert!(
        balance.abs() < 1e-7,
        "energy balance off by {balance:e} of E0"
    );
}

#[test]
fn road_driven_energy_balance() {
    // With road input (z_r, z_r') and tyre damping:
    //   d/dt [½m_s z_s'² + ½m_u z_u'² + ½k_s (z_s−z_u)² + ½k_t (z_u−z_r)²]
    //     = −b_s (z_s'−z_u')² − b_t (z_u'−z_r')² + [k_t (z_r−z_u) + b_t (z_r'−z_u')] z_r'
    // (the last term is the power the road delivers through the tyre).
    // Plus an actuator force F: it adds F (z_s' − z_u').
    let p = HASHEMIPOUR_2014.car;
    let car = QuarterCar { p };
    let dt = 1e-4;
    let n = 20_000; // 2 s
    // Bump from t = 0.1 s to 0.35 s on the grid (1 − cos: z_r' continuous).
    let mut road = Bump {
        height: 0.05,
        duration: 0.25,
        start: 0.1,
    };
    let force = |t: f64| 300.0 * (7.0 * t).sin();
    let mut x = car.equilibrium(&road.sample(0.0));
    let power = |x: &V4, r: &RoadSample, f: f64| {
        let diss = p.bs * (x[1] - x[3]).powi(2) + p.bt * (x[3] - r.velocity).powi(2);
        let road_in = (p.kt * (r.height - x[2]) + p.bt * (r.velocity - x[3])) * r.velocity;
        let act = f * (x[1] - x[3]);
        (diss, road_in, act)
    };
    let (mut dv, mut rv, mut av) = (Vec::new(), Vec::new(), Vec::new());
    let r0 = road.sample(0.0);
    let e0 = energy(&p, &x, r0.height);
    let (d0, w0, a0) = power(&x, &r0, force(0.0));
    dv.push(d0);
    rv.push(w0);
    av.push(a0);
    for i in 0..n {
        let t = i as f64 * dt;
        let mut rhs = |t: f64, x: &V4| car.derivative(x, &force(t), &road.sample(t));
        let k1 = rhs(t, &x);
        x = rk4_step(&mut rhs, t, &x, dt, &k1);
        let t1 = (i + 1) as f64 * dt;
        let r = road.sample(t1);
        let (d, w, a) = power(&x, &r, force(t1));
        dv.push(d);
        rv.push(w);
        av.push(a);
    }
    let r_end = road.sample(n as f64 * dt);
    let e1 = energy(&p, &x, r_end.height);
    let (diss, work, act) = (simpson(&dv, dt), simpson(&rv, dt), simpson(&av, dt));
    let scale = work.abs() + diss.abs() + act.abs();
    let balance = (e1 - e0) - (work + act - diss);
    eprintln!(
        "road-driven: ΔE = {:.6} J, road work {work:.6} J, actuator work {act:.6} J, dissipated {diss:.6} J, imbalance {:.2e} of the flows",
        e1 - e0,
        balance / scale
    );
    assert!(work > 1.0, "the bump must do work on the car");
    // Simpson across the bump's kinks in z_r'' is O(dt²) there: still ≪ 1e-6 of the flows.
    assert!(
        (balance / scale).abs() < 1e-6,
        "energy imbalance {balance:e} J (flows {scale} J)"
    );
}

#[test]
fn outputs_are_consistent_with_state_and_road() {
    let p = HASHEMIPOUR_2014.car;
    let car = QuarterCar { p };
    let x = V4::new(0.03, -0.2, 0.01, 0.4);
    let r = RoadSample {
        height: 0.005,
        velocity: 0.1,
    };
    let f = 120.0;
    let dx = car.derivative(&x, &f, &r);
    let y = car.outputs(&x, &f, &r);
    // Hand-computed accelerations.
    let susp = p.ks * (0.03 - 0.01) + p.bs * (-0.2 - 0.4);
    let tyre = p.kt * (0.01 - 0.005) + p.bt * (0.4 - 0.1);
    let a_s = (f - susp) / p.ms;
    let a_u = (susp - tyre - f) / p.mu;
    assert!((dx[0] - x[1]).abs() < 1e-15 && (dx[2] - x[3]).abs() < 1e-15);
    assert!(
        (dx[1] - a_s).abs() < 1e-12 * a_s.abs().max(1.0),
        "{} vs {a_s}",
        dx[1]
    );
    assert!(
        (dx[3] - a_u).abs() < 1e-12 * a_u.abs().max(1.0),
        "{} vs {a_u}",
        dx[3]
    );
    assert_eq!(y.sprung_accel, dx[1]);
    let c = y.corners()[0];
    assert!((c.susp_travel - 0.02).abs() < 1e-15);
    assert!((c.susp_velocity + 0.6).abs() < 1e-15);
    assert!((c.tyre_deflection - 0.005).abs() < 1e-15);
    assert!((c.tyre_force - tyre).abs() < 1e-9);
    assert!((c.static_load - (p.ms + p.mu) * susp_core::GRAVITY).abs() < 1e-9);
    assert_eq!(c.actuator_force, f);
    // Momentum: total external force on both masses is the tyre force only (F is internal).
    assert!((p.ms * dx[1] + p.mu * dx[3] + tyre).abs() < 1e-9);
}
