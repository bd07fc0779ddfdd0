//! Truth tests of the multi-corner models (IFAC 2008): rest, natural frequencies against an
//! independent mass/stiffness eigenproblem, roll symmetry, energy balance, per-wheel roads, the
//! backstepping error system, and the IFAC 2008 claims we reproduce.

use crate::common::{column, metrics, shipped};
use nalgebra::{DMatrix, SMatrix, SVector};
use susp_core::control::{Backstepping, BacksteppingGains, Context, Controller};
use susp_core::engine::multi_corner::{FULL_CAR_WHEELS, corner_road};
use susp_core::engine::{self, Columns, Hooks};
use susp_core::integrate::rk4_step;
use susp_core::linalg::eigenvalues;
use susp_core::plant::full_car::IFAC_2008;
use susp_core::plant::half_car::IFAC_2008_HALF;
use susp_core::plant::{FullCar, FullCarParams, HalfCar, Plant, RoadSample};
use susp_core::scenario::Scenario;

fn flat4() -> [RoadSample; 4] {
    [RoadSample::default(); 4]
}

#[test]
fn static_equilibrium_stays_at_rest() {
    let car = FullCar::new(IFAC_2008);
    let x0 = car.equilibrium(&flat4());
    assert_eq!(x0, SVector::<f64, 14>::zeros());
    let mut x = x0;
    for k in 0..2000 {
        let d = car.derivative(&x, &[0.0; 4], &flat4());
        x = rk4_step(
            &mut |_, xs| car.derivative(xs, &[0.0; 4], &flat4()),
            k as f64 * 1e-3,
            &x,
            1e-3,
            &d,
        );
    }
    assert!(x.amax() == 0.0, "drifted to {x}");

    // A road raised by h everywhere: everything rises by h and stays.
    let h = 0.03;
    let raised = [RoadSample {
        height: h,
        velocity: 0.0,
    }; 4];
    let xe = car.equilibrium(&raised);
    let d = car.derivative(&xe, &[0.0; 4], &raised);
    assert!(d.amax() < 1e-9, "not at rest: {d}");
    assert!((xe[0] - h).abs() < 1e-12 && xe[2].abs() < 1e-12 && xe[4].abs() < 1e-12);

    let half = HalfCar::new(IFAC_2008_HALF);
    let r2 = [RoadSample::default(); 2];
    let d = half.derivative(&half.equilibrium(&r2), &[0.0; 2], &r2);
    assert_eq!(d.amax(), 0.0);
}

/// Central-difference Jacobian of the plant's derivative at rest.
fn jacobian<const N: usize, P: Plant<N>>(p: &P) -> SMatrix<f64, N, N> {
    let x0 = p.equilibrium(&P::Road::default());
    let mut a = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let h = 1e-6;
        let mut e = SVector::<f64, N>::zeros();
        e[j] = h;
        let u = P::Input::default();
        let r = P::Road::default();
        let col = (p.derivative(&(x0 + e), &u, &r) - p.derivative(&(x0 - e), &u, &r)) / (2.0 * h);
        a.set_column(j, &col);
    }
    a
}

/// Natural frequencies (rad/s, ascending) of M q'' + K q = 0, built here from the parameters:
/// q = (z, θ, φ, z_u1..4), M = diag(m_s, I_θ, I_φ, m_u…), K = Σ k_si g_i g_iᵀ + diag(0,0,0,k_t…)
/// with g_i = (1, x_i, y_i, −e_i). Solved as the symmetric problem M^-½ K M^-½.
fn mk_frequencies(p: &FullCarParams) -> Vec<f64> {
    let x = [p.a, p.a, -p.b, -p.b];
    let y = [p.d, -p.c, p.d, -p.c];
    let c = [p.front, p.front, p.rear, p.rear];
    let mut m = DMatrix::<f64>::zeros(7, 7);
    m[(0, 0)] = p.ms;
    m[(1, 1)] = p.i_pitch;
    m[(2, 2)] = p.i_roll;
    let mut k = DMatrix::<f64>::zeros(7, 7);
    for i in 0..4 {
        m[(3 + i, 3 + i)] = c[i].mu;
        let mut g = DMatrix::<f64>::zeros(7, 1);
        g[0] = 1.0;
        g[1] = x[i];
        g[2] = y[i];
        g[3 + i] = -1.0;
        k += c[i].ks * &g * g.transpose();
        k[(3 + i, 3 + i)] += c[i].kt;
    }
    let mut s = DMatrix::<f64>::zeros(7, 7);
    for i in 0..7 {
        s[(i, i)] = 1.0 / m[(i, i)].sqrt();
    }
    let sym = &s * k * &s;
    let mut w: Vec<f64> = sym
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .map(|l| l.sqrt())
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

#[test]
fn linearised_frequencies_match_the_mass_stiffness_eigenproblem() {
    let mut p = IFAC_2008;
    // Undamped, so that the eigenvalues of the state matrix are ±iω exactly.
    p.front.bs = 0.0;
    p.rear.bs = 0.0;
    let a = jacobian(&FullCar::new(p));
    let ev = eigenvalues(&a).expect("eigenvalues");
    let mut w: Vec<f64> = ev.iter().filter(|l| l.im > 0.0).map(|l| l.im).collect();
    w.sort_by(f64::total_cmp);
    for l in &ev {
        assert!(l.re.abs() < 1e-6, "undamped mode with real part {l}");
    }
    let truth = mk_frequencies(&p);
    assert_eq!(w.len(), 7, "{ev:?}");
    for (a, b) in w.iter().zip(&truth) {
        assert!((a - b).abs() < 1e-6 * b, "ω = {a} vs {b} rad/s");
    }
    // Sanity of the truth itself: body bounce near 1.2 Hz, wheel hop near 9.5 Hz.
    assert!((truth[0] / std::f64::consts::TAU - 1.0).abs() < 0.5);
    assert!(truth[6] / std::f64::consts::TAU > 8.0);
}

fn scenario(vehicle: &str, road: &str, controller: &str) -> Scenario {
    let text = format!(
        r#"
        name = "t"
        [sim]
        duration = 6.0
        dt = 1e-3
        log_rate = 1000.0
        [vehicle]
        {vehicle}
        [road]
        {road}
        [controller]
        {controller}
        [limits]
        travel = 0.12
        "#
    );
    Scenario::parse(&text, None).unwrap_or_else(|e| panic!("{e}"))
}

const BUMPS: &str = r#"kind = "axle-bumps"
        amplitude = 0.025"#;

#[test]
fn symmetric_vehicle_on_a_symmetric_road_does_not_roll() {
    let veh = r#"model = "full-car"
        cg_left = 1.5
        cg_right = 1.5"#;
    for ctrl in [
        r#"kind = "passive""#,
        r#"kind = "backstepping""#,
        r#"kind = "skyhook""#,
    ] {
        let scn = scenario(veh, BUMPS, ctrl);
        let mut cols = Columns::default();
        let m = engine::run(&scn, &mut [&mut cols], &mut Hooks::default()).unwrap();
        let phi = column(&cols, "phi");
        let peak = phi.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(peak < 1e-12, "{ctrl}: roll {peak} rad");
        assert!(m.get("roll_accel_rms").unwrap().as_f64() < 1e-10);
        // The bumps do pitch it.
        assert!(m.get("pitch_accel_rms").unwrap().as_f64() > 1e-2);
    }
    // The printed, off-centre CG (c = 1 m, d = 2 m) rolls on the same road.
    let scn = scenario(r#"model = "full-car""#, BUMPS, r#"kind = "passive""#);
    let m = engine::run(&scn, &mut [], &mut Hooks::default()).unwrap();
    assert!(m.get("roll_accel_rms").unwrap().as_f64() > 1e-2);
}

/// T + V of the full car (module doc of `full_car.rs`).
fn energy(p: &FullCarParams, x: &SVector<f64, 14>, road: &[RoadSample; 4]) -> f64 {
    let xa = [p.a, p.a, -p.b, -p.b];
    let ya = [p.d, -p.c, p.d, -p.c];
    let c = [p.front, p.front, p.rear, p.rear];
    let mut e = 0.5 * (p.ms * x[1] * x[1] + p.i_pitch * x[3] * x[3] + p.i_roll * x[5] * x[5]);
    for i in 0..4 {
        let zs = x[0] + xa[i] * x[2].sin() + ya[i] * x[4].sin();
        let (zu, vu) = (x[6 + 2 * i], x[7 + 2 * i]);
        e += 0.5 * c[i].mu * vu * vu
            + 0.5 * c[i].ks * (zs - zu).powi(2)
            + 0.5 * c[i].kt * (zu - road[i].height).powi(2);
    }
    e
}

/// Power into the car: −Σ b_i (z_si' − z_ui')² (dampers) − Σ k_ti (z_ui − z_ri) z_ri' (road).
fn power(p: &FullCarParams, x: &SVector<f64, 14>, road: &[RoadSample; 4]) -> (f64, f64) {
    let xa = [p.a, p.a, -p.b, -p.b];
    let ya = [p.d, -p.c, p.d, -p.c];
    let c = [p.front, p.front, p.rear, p.rear];
    let (mut damp, mut input) = (0.0, 0.0);
    for i in 0..4 {
        let vs = x[1] + xa[i] * x[3] * x[2].cos() + ya[i] * x[5] * x[4].cos();
        let (zu, vu) = (x[6 + 2 * i], x[7 + 2 * i]);
        damp -= c[i].bs * (vs - vu).powi(2);
        input -= c[i].kt * (zu - road[i].height) * road[i].velocity;
    }
    (damp, input)
}

#[test]
fn passive_full_car_energy_balance() {
    let p = IFAC_2008;
    let car = FullCar::new(p);
    // Large bumps (peak 0.2 m) so that the angles reach the nonlinear range.
    let scn = scenario(
        r#"model = "full-car""#,
        r#"kind = "axle-bumps"
        amplitude = 0.1
        rear_start = 1.0"#,
        r#"kind = "passive""#,
    );
    let mut road = corner_road(&scn.road, FULL_CAR_WHEELS, p.a + p.b, p.c + p.d);
    let h = 1e-4;
    let mut x = car.equilibrium(&road(0.0));
    let e0 = energy(&p, &x, &road(0.0));
    let (mut dissipated, mut supplied) = (0.0, 0.0);
    let mut max_theta: f64 = 0.0;
    let n = 30_000;
    for k in 0..n {
        let t = k as f64 * h;
        let r0 = road(t);
        let (d0, i0) = power(&p, &x, &r0);
        let k1 = car.derivative(&x, &[0.0; 4], &r0);
        x = rk4_step(
            &mut |s, xs| car.derivative(xs, &[0.0; 4], &road(s)),
            t,
            &x,
            h,
            &k1,
        );
        let r1 = road(t + h);
        let (d1, i1) = power(&p, &x, &r1);
        dissipated += 0.5 * h * (d0 + d1);
        supplied += 0.5 * h * (i0 + i1);
        max_theta = max_theta.max(x[2].abs());
    }
    let e1 = energy(&p, &x, &road(n as f64 * h));
    let residual = e1 - e0 - dissipated - supplied;
    let scale = supplied.abs().max(dissipated.abs());
    assert!(max_theta > 0.01, "angles stayed small: {max_theta}");
    assert!(scale > 10.0, "too little energy moved: {scale} J");
    assert!(
        residual.abs() < 1e-5 * scale,
        "ΔE = {}, ∫damping = {dissipated}, ∫road = {supplied}, residual {residual} J",
        e1 - e0
    );
}

#[test]
fn rear_wheels_see_the_front_profile_delayed_by_wheelbase_over_speed() {
    let scn = scenario(
        r#"model = "full-car""#,
        r#"kind = "iso8608"
        class = "C"
        speed = 15.0"#,
        r#"kind = "passive""#,
    );
    let wheelbase = IFAC_2008.a + IFAC_2008.b;
    let delay = wheelbase / 15.0;
    let mut road = corner_road(&scn.road, FULL_CAR_WHEELS, wheelbase, 3.0);
    let mut front = corner_road(&scn.road, FULL_CAR_WHEELS, wheelbase, 3.0);
    let mut moved = 0.0f64;
    for k in 0..2000 {
        let t = 1.0 + k as f64 * 1e-3;
        let now = road(t);
        let before = front(t - delay);
        // Identical tracks: left equals right.
        assert_eq!(now[0], now[1]);
        assert_eq!(now[2], now[3]);
        assert!((now[2].height - before[0].height).abs() < 1e-12);
        assert!((now[2].velocity - before[0].velocity).abs() < 1e-9);
        moved = moved.max((now[2].height - now[0].height).abs());
    }
    assert!(moved > 1e-3, "front and rear never differed");

    // Explicit axle bumps: μ (1 − cos 8πt) under the front wheels on [0.5, 0.75] s.
    let scn = scenario(r#"model = "full-car""#, BUMPS, r#"kind = "passive""#);
    let mut road = corner_road(&scn.road, FULL_CAR_WHEELS, wheelbase, 3.0);
    let t = 0.6;
    let want = 0.025 * (1.0 - (8.0 * std::f64::consts::PI * (t - 0.5)).cos());
    let r = road(t);
    assert!((r[0].height - want).abs() < 1e-12 && r[2].height == 0.0);
    assert!((road(3.125)[3].height - 0.05).abs() < 1e-12);
}

/// On its own nominal plant, sampled every 1 ms, the law makes (z1, z2) follow the error system
/// z1' = −(c1 + ε) z1 + z2, z2' = −z1 − c2 z2 of eq. 21, so V = ½(z1² + z2²) never grows by more
/// than the sampling error.
#[test]
fn backstepping_errors_obey_the_lyapunov_decrease() {
    let car = FullCar::new(IFAC_2008);
    let scn = scenario(
        r#"model = "full-car""#,
        r#"kind = "axle-bumps"
        amplitude = 0.06"#,
        r#"kind = "backstepping""#,
    );
    let mut road = corner_road(
        &scn.road,
        FULL_CAR_WHEELS,
        IFAC_2008.a + IFAC_2008.b,
        IFAC_2008.c + IFAC_2008.d,
    );
    let mut c = Backstepping::new(car, BacksteppingGains::IFAC_2008);
    // Start away from zero error: the body is raised 5 cm above its wheels.
    let mut x = SVector::<f64, 14>::zeros();
    x[0] = 0.05;
    let dt = 1e-3;
    let mut v_prev = f64::INFINITY;
    let mut worst_growth: f64 = 0.0;
    let mut phi_active = false;
    for k in 0..6000 {
        let t = k as f64 * dt;
        let r = road(t);
        let y = car.outputs(&x, &[0.0; 4], &r);
        let u = c
            .update(&Context {
                t,
                dt: if k == 0 { 0.0 } else { dt },
                x: &x,
                y: &y,
                road: &r,
            })
            .unwrap();
        let (z1, z2) = c.errors();
        let v = 0.5 * (z1 * z1 + z2 * z2);
        if k > 0 {
            worst_growth = worst_growth.max(v - v_prev);
        }
        v_prev = v;
        let mut sig = [0.0; 6];
        c.signal_values(&mut sig);
        phi_active |= sig[3] > 0.0;
        let k1 = car.derivative(&x, &u, &r);
        x = rk4_step(
            &mut |s, xs| car.derivative(xs, &u, &road(s)),
            t,
            &x,
            dt,
            &k1,
        );
    }
    assert!(phi_active, "the nonlinearity never engaged");
    // V starts at ≈ ½ (0.05 c1... )² ~ 1e-3; growth per step stays at the sampling-error level.
    assert!(worst_growth < 1e-6, "V grew by {worst_growth} in one step");
    assert!(v_prev < 1e-5, "errors did not converge: V = {v_prev}");
}

fn metric(name: &str, scn: &str) -> f64 {
    crate::common::metric(&metrics(&shipped(&format!("ifac-2008/{scn}.toml"))), name)
}

/// The IFAC 2008 claims we reproduce (docs/reproductions/ifac-2008.md), on the shipped scenarios:
/// case I, both active designs beat passive on heave, pitch and roll; case II, only the
/// nonlinear filter keeps every corner inside ±12 cm.
#[test]
fn ifac_2008_claims_we_reproduce() {
    for m in ["heave_accel_rms", "pitch_accel_rms", "roll_accel_rms"] {
        let (p, l, n) = (
            metric(m, "case1-passive"),
            metric(m, "case1-linear"),
            metric(m, "case1-nonlinear"),
        );
        assert!(
            n < p && l < p,
            "{m}: passive {p}, linear {l}, nonlinear {n}"
        );
    }
    for (scn, exceeded) in [
        ("case2-passive", true),
        ("case2-linear", true),
        ("case2-nonlinear", false),
    ] {
        assert_eq!(
            metric("travel_limit_exceeded", scn) == 1.0,
            exceeded,
            "{scn}"
        );
    }
}
