//! Electro-hydraulic quarter car: the pressure law against hand computation, the load pressure
//! at and past the supply (physics, not a stop), and the non-finite checks.

use nalgebra::SVector;
use susp_core::SimError;
use susp_core::integrate::rk4_step;
use susp_core::plant::params::{ALLEYNE_HEDRICK, HASHEMIPOUR_2014};
use susp_core::plant::{HydraulicQuarterCar, Plant, RoadSample};

type V6 = SVector<f64, 6>;

fn plant() -> HydraulicQuarterCar {
    HydraulicQuarterCar {
        car: ALLEYNE_HEDRICK.car,
        hyd: ALLEYNE_HEDRICK.hydraulic,
    }
}

#[test]
fn pressure_and_valve_derivatives_match_hand_computation() {
    let pl = plant();
    let h = pl.hyd;
    let road = RoadSample::default();
    // Car at rest (zero velocities), constant spool position: P_L' = −β P_L + γ x_v √(P_s − sgn(x_v) P_L).
    for &(p_l, x_v, u) in &[
        (2.0e6, 1.0e-4, 1.0e-4),
        (-3.0e6, 2.0e-4, 0.0),
        (4.0e6, -1.5e-4, -1.5e-4),
        (-5.0e6, -3.0e-5, 2.0e-5),
        (0.0, 0.0, 0.0),
    ] {
        let x = V6::from([0.0, 0.0, 0.0, 0.0, p_l, x_v]);
        let d = pl.derivative(&x, &u, &road);
        let s = if x_v >= 0.0 { 1.0 } else { -1.0 };
        let expected = -h.beta * p_l + h.gamma * x_v * (h.ps - s * p_l).sqrt();
        assert!(
            (d[4] - expected).abs() <= 1e-12 * expected.abs().max(1.0),
            "P_L' = {} vs {expected} at P_L = {p_l}, x_v = {x_v}",
            d[4]
        );
        assert!((d[5] - (u - x_v) * 30.0).abs() < 1e-12, "x_v' = {}", d[5]);
        // The force A P_L pushes the body up and the wheel down.
        let f = h.area * p_l;
        assert!((d[1] - f / pl.car.ms).abs() < 1e-9);
        assert!((d[3] + f / pl.car.mu).abs() < 1e-9);
    }
    // Numbers written out once: P_L = 2 MPa, x_v = 0.1 mm: 1.545e9 · 1e-4 · √8 342 500 − β · 2e6.
    let x = V6::from([0.0, 0.0, 0.0, 0.0, 2.0e6, 1.0e-4]);
    let d = pl.derivative(&x, &1.0e-4, &road);
    let by_hand = 1.545e9 * 1.0e-4 * 2_888.338_622_8 - 2.0e6;
    assert!(
        (d[4] - by_hand).abs() / by_hand < 1e-8,
        "{} vs {by_hand}",
        d[4]
    );
    // With a suspension velocity: −α A (z_s' − z_u') more.
    let x = V6::from([0.0, 0.1, 0.0, -0.05, 2.0e6, 1.0e-4]);
    let d = pl.derivative(&x, &1.0e-4, &road);
    let expected = by_hand - 4.515e13 * 3.35e-4 * 0.15;
    assert!(
        (d[4] - expected).abs() / expected.abs() < 1e-8,
        "{} vs {expected}",
        d[4]
    );
    // Static balance of the pressure law: with the car at rest the steady load pressure for
    // x_v > 0 solves β P = γ x_v √(P_s − P); P_L' vanishes there.
    let x_v = 1.0e-5;
    let c = (h.gamma * x_v / h.beta).powi(2);
    let p_star = (-c + (c * c + 4.0 * c * h.ps).sqrt()) / 2.0; // P² + c P − c P_s = 0
    let d = pl.derivative(&V6::from([0.0, 0.0, 0.0, 0.0, p_star, x_v]), &x_v, &road);
    assert!(
        d[4].abs() < 1e-6 * h.beta * p_star,
        "P_L' at the static balance = {}",
        d[4]
    );
    assert!(p_star < h.ps);
}

/// Runs the plant with the mechanics locked (wheel and body held: their derivatives are zeroed)
/// and a constant valve command, checking after every step. Returns the last state and the
/// check's verdict.
fn locked_run(
    pl: HydraulicQuarterCar,
    u: f64,
    dt: f64,
    t_end: f64,
) -> (V6, Result<(), SimError>, f64, usize) {
    let road = RoadSample::default();
    let mut x = pl.equilibrium(&road);
    let mut f = |_t: f64, x: &V6| {
        let mut d = pl.derivative(x, &u, &road);
        for i in 0..4 {
            d[i] = 0.0;
        }
        d
    };
    let n = (t_end / dt).round() as usize;
    let mut max_abs_p = 0.0f64;
    for i in 0..n {
        let t = i as f64 * dt;
        let k1 = f(t, &x);
        for v in k1.iter() {
            assert!(v.is_finite(), "derivative not finite at t = {t}: {k1:?}");
        }
        x = rk4_step(&mut f, t, &x, dt, &k1);
        for v in x.iter() {
            assert!(!v.is_nan(), "NaN state at t = {}", t + dt);
        }
        max_abs_p = max_abs_p.max(x[4].abs());
        let r = pl.check(t + dt, &x);
        if r.is_err() {
            return (x, r, max_abs_p, i + 1);
        }
    }
    (x, Ok(()), max_abs_p, n)
}

#[test]
fn large_valve_command_on_locked_wheel_settles_at_the_supply_pressure_without_stopping() {
    // The exact solution creeps up to the static balance β P* = γ x_v g(P_s − P*), inside the
    // orifice's laminar band (P_s − P* ≈ β P_s / (γ x_v g'(0)) with g'(0) = 5 / (4 √Δp_t)). RK4
    // at 10 µs resolves the band's bounded stiffness γ x_v g'(0) ≈ 3e4 1/s; the run continues
    // (no invariant stop) and P_L never passes P_s by more than the integrator's overshoot.
    let h = plant().hyd;
    for &u in &[5e-3, -5e-3] {
        let (x, r, max_p, _) = locked_run(plant(), u, 1e-5, 0.3);
        assert!(r.is_ok(), "u = {u}: {r:?}");
        let g0 = 5.0 / (4.0 * h.valve.transition.sqrt());
        let gap = h.beta * h.ps / (h.gamma * u.abs() * g0);
        eprintln!("u = {u}: P_L = {:.9e}, P_s − P* ≈ {gap:.3e} Pa", x[4]);
        assert_eq!(x[4].signum(), u.signum());
        assert!(
            (h.ps - x[4].abs() - gap).abs() < 1e-3 * gap.max(1.0),
            "P_L = {}",
            x[4]
        );
        assert!(max_p < h.ps + 1.0, "max |P_L| = {max_p}");
    }
}

#[test]
fn load_pressure_past_the_supply_is_pushed_back_by_the_reversed_flow() {
    // Start at |P_L| = 1.2 P_s with the spool open the same way: the old law had no real root
    // there (and stopped the run); the reversing orifice drives P_L back below P_s, flowing
    // −γ x_v √(|P_L| − P_s) at first.
    let pl = plant();
    let h = pl.hyd;
    let road = RoadSample::default();
    for s in [1.0, -1.0] {
        let x_v = s * 1e-4;
        let x = V6::from([0.0, 0.0, 0.0, 0.0, s * 1.2 * h.ps, x_v]);
        let d = pl.derivative(&x, &x_v, &road);
        let expected = -h.beta * x[4] - h.gamma * x_v * (0.2 * h.ps).sqrt();
        assert!(
            (d[4] - expected).abs() <= 1e-12 * expected.abs(),
            "{} vs {expected}",
            d[4]
        );
        assert_eq!(d[4].signum(), -s, "pushed back towards P_s");
        assert_eq!(pl.check(0.5, &x), Ok(()), "|P_L| > P_s is not an error");
        let y = pl.outputs(&x, &x_v, &road);
        assert!(
            y.valve
                .is_some_and(|v| v.supply_exceeded && !v.spool_saturated)
        );
    }
}

#[test]
fn moderate_valve_command_approaches_supply_pressure_without_tripping() {
    // Exact solution: P_L → P* < P_s monotonically (static balance β P* = γ x_v √(P_s − P*)).
    // With a small step RK4 follows it, |P_L| creeps toward P_s and the check stays quiet.
    // The balance lies 50 kPa below P_s: outside a 10 kPa laminar band, where the orifice is
    // the papers' square root and P* has the closed form below.
    let mut pl = plant();
    pl.hyd.valve.transition = 1e4;
    let h = pl.hyd;
    for &u in &[3e-5, -3e-5] {
        // P_s − P* ≈ (P_s β / (γ x_v))² ≈ 50 kPa; the spool lag (τ = 33 ms) and the approach
        // rate near P* (≈ 100 1/s) are both settled after 0.6 s. RK4 at 0.1 ms: h λ ≈ 0.01.
        let (x, r, max_p, _) = locked_run(pl, u, 1e-4, 0.6);
        assert!(r.is_ok(), "u = {u}: {r:?}");
        let c = (h.gamma * u.abs() / h.beta).powi(2);
        let p_star = (-c + (c * c + 4.0 * c * h.ps).sqrt()) / 2.0;
        eprintln!(
            "u = {u}: P_L = {:.6e}, P* = {p_star:.6e}, P_s = {:.6e}",
            x[4], h.ps
        );
        assert!(max_p < h.ps);
        assert!(
            x[4].abs() > 0.99 * h.ps,
            "|P_L| should approach P_s: {}",
            x[4]
        );
        assert!(
            (x[4].abs() - p_star).abs() < 1e-6 * h.ps,
            "P_L = {} vs static balance {p_star}",
            x[4]
        );
        assert_eq!(x[4].signum(), u.signum());
    }
}

#[test]
fn check_reports_non_finite_states_by_name() {
    let pl = plant();
    let ps = pl.hyd.ps;
    let ok = V6::from([0.01, 0.0, 0.0, 0.0, 0.999 * ps, 1e-3]);
    assert_eq!(pl.check(0.0, &ok), Ok(()));
    for &p in &[ps, -ps, 1.2 * ps, -3.0 * ps] {
        let x = V6::from([0.0, 0.0, 0.0, 0.0, p, 1e-3]);
        assert_eq!(pl.check(1.5, &x), Ok(()), "P_L = {p}");
        let d = pl.derivative(&x, &1e-3, &RoadSample::default());
        assert!(d.iter().all(|v| v.is_finite()), "{d:?}");
    }
    let names = ["z_s", "z_s_dot", "z_u", "z_u_dot", "p_l", "x_v"];
    for (i, name) in names.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = ok;
            x[i] = bad;
            match pl.check(2.0, &x) {
                Err(SimError::NonFinite { state, value, time }) => {
                    assert_eq!(state, *name);
                    assert_eq!(time, 2.0);
                    assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad));
                }
                other => panic!("state {name} = {bad}: expected NonFinite, got {other:?}"),
            }
        }
    }
    // A NaN pressure is NonFinite.
    let mut x = ok;
    x[4] = f64::NAN;
    assert!(matches!(
        pl.check(0.0, &x),
        Err(SimError::NonFinite { state: "p_l", .. })
    ));
    // State names exposed by the plant agree.
    let st = pl.states();
    for (i, name) in names.iter().enumerate() {
        assert_eq!(st[i].name, *name);
    }
}

#[test]
fn hashemipour_preset_and_outputs() {
    let pl = HydraulicQuarterCar {
        car: HASHEMIPOUR_2014.car,
        hyd: HASHEMIPOUR_2014.hydraulic,
    };
    let x = V6::from([0.02, 0.1, 0.0, -0.1, 1.0e6, 0.0]);
    let y = pl.outputs(&x, &0.0, &RoadSample::default());
    let c = y.corners()[0];
    assert!((c.actuator_force - 3.354e-4 * 1.0e6).abs() < 1e-9);
    assert!(!pl.input_feedthrough());
    // x_v = 0 closes the valve: only leakage and the piston velocity move P_L.
    let d = pl.derivative(&x, &0.0, &RoadSample::default());
    let expected = -1.0e6 - 4.515e13 * 3.354e-4 * 0.2;
    assert!((d[4] - expected).abs() < 1e-6 * expected.abs());
}
