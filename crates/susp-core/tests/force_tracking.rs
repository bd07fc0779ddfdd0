//! Alleyne & Hedrick: seal friction and the asymmetric valve of the hydraulic plant
//! against hand computation; the sliding force-tracking law against its design equation
//! s' = −k s; the adaptive laws against their Lyapunov function.

use nalgebra::SVector;
use susp_core::control::hydraulic::adaptive_force_tracking::AdaptationParams;
use susp_core::control::hydraulic::force_tracking::{
    ForceTrackingLaw, ForceTrackingParams, ValveLaw,
};
use susp_core::control::{
    AdaptiveForceTracking, AdaptiveRegional, Context, Controller, SkyhookForceTracking,
};
use susp_core::integrate::rk4_step;
use susp_core::plant::hydraulic::Coefficients;
use susp_core::plant::params::{ALLEYNE_HEDRICK, SealFriction};
use susp_core::plant::{HydraulicQuarterCar, Plant, RoadSample};

fn plant() -> HydraulicQuarterCar {
    HydraulicQuarterCar {
        car: ALLEYNE_HEDRICK.car,
        hyd: ALLEYNE_HEDRICK.hydraulic,
    }
}

#[test]
fn friction_model_values() {
    let f = SealFriction {
        coulomb: 120.0,
        viscous: 40.0,
        velocity: 0.01,
    };
    assert_eq!(f.force(0.0), 0.0);
    // At v = v_s: F_c tanh(1) + b_f v_s.
    let at_vs = 120.0 * 1f64.tanh() + 40.0 * 0.01;
    assert!((f.force(0.01) - at_vs).abs() < 1e-9);
    assert!((f.force(-0.01) + at_vs).abs() < 1e-9);
    // Far past v_s the Coulomb part saturates at F_c.
    assert!((f.force(1.0) - (120.0 + 40.0)).abs() < 1e-9);
    assert!((f.force(-1.0) + (120.0 + 40.0)).abs() < 1e-9);
    assert_eq!(SealFriction::NONE.force(0.3), 0.0);
}

#[test]
fn friction_acts_against_the_relative_velocity() {
    let smooth = plant();
    let mut rough = plant();
    rough.hyd.friction = SealFriction {
        coulomb: 150.0,
        viscous: 300.0,
        velocity: 0.02,
    };
    // Extension (z_s' > z_u') with some load pressure.
    let x = SVector::<f64, 6>::from([0.01, 0.2, 0.0, -0.1, 2e5, 1e-5]);
    let road = RoadSample::default();
    let ff = rough.hyd.friction.force(0.3);
    assert!(ff > 0.0);
    let (d0, d1) = (
        smooth.derivative(&x, &0.0, &road),
        rough.derivative(&x, &0.0, &road),
    );
    let (ms, mu) = (smooth.car.ms, smooth.car.mu);
    assert!((d1[1] - d0[1] + ff / ms).abs() < 1e-9, "body pulled down");
    assert!((d1[3] - d0[3] - ff / mu).abs() < 1e-9, "wheel pushed up");
    assert_eq!(d1[4], d0[4], "friction does not enter the pressure law");
    let y = rough.outputs(&x, &0.0, &road);
    let force = rough.hyd.area * 2e5 - ff;
    assert!((y.corners[0].actuator_force - force).abs() < 1e-9);
}

#[test]
fn region_dependent_coefficients_switch_with_the_spool_sign() {
    let mut pl = plant();
    let h = &mut pl.hyd;
    (h.alpha_neg, h.beta_neg, h.gamma_neg) = (2.0 * h.alpha, 5.0, 0.5 * h.gamma);
    let h = pl.hyd;
    let (p_l, v) = (1e6, 0.05);
    for (x_v, c) in [(2e-5, h.coefficients(false)), (-2e-5, h.coefficients(true))] {
        let x = SVector::<f64, 6>::from([0.0, v, 0.0, 0.0, p_l, x_v]);
        let root = (h.ps - x_v.signum() * p_l).sqrt();
        let hand = -c.beta * p_l - c.alpha * h.area * v + c.gamma * x_v * root;
        let got = pl.derivative(&x, &0.0, &RoadSample::default())[4];
        assert!(
            (got - hand).abs() < 1e-9 * hand.abs(),
            "{x_v}: {got} vs {hand}"
        );
    }
    assert_eq!(h.coefficients(true).beta, 5.0);
    assert_eq!(h.coefficients(false).beta, 1.0);
    // The default (preset) valve is symmetric.
    let sym = ALLEYNE_HEDRICK.hydraulic;
    assert_eq!(sym.coefficients(true), sym.coefficients(false));
}

/// A fast valve (τ = 10 µs) so that x_v ≈ x_v,des, as the design of s' = −k s assumes. The
/// hydraulic stiffness α A² is so large that a spool lag of τ leaves an error of order
/// τ α A (z_s'' − z_u'') in s': at τ = 0.1 ms that is already 20 % of k s.
fn fast_valve_plant() -> HydraulicQuarterCar {
    let mut p = plant();
    p.hyd.tau = 1e-5;
    p
}

fn law(k: f64) -> ForceTrackingLaw {
    ForceTrackingLaw {
        c_sky: 3000.0,
        k,
        valve: ValveLaw::Fast,
    }
}

fn sine_road(t: f64) -> RoadSample {
    let (a, w) = (0.0127, 2.0 * std::f64::consts::PI * 2.0);
    RoadSample {
        height: a * (w * t).sin(),
        velocity: a * w * (w * t).cos(),
    }
}

/// Runs `ctrl` on `plant` from `x0` with RK4 at `dt` for `n` steps, calling `probe` after each
/// controller update.
fn run<C: Controller<6, HydraulicQuarterCar>>(
    plant: &HydraulicQuarterCar,
    ctrl: &mut C,
    x0: SVector<f64, 6>,
    dt: f64,
    n: usize,
    road: impl Fn(f64) -> RoadSample,
    mut probe: impl FnMut(f64, &C),
) {
    let mut x = x0;
    let mut u = 0.0;
    for k in 0..n {
        let t = k as f64 * dt;
        let r = road(t);
        let y = plant.outputs(&x, &u, &r);
        u = ctrl
            .update(&Context {
                t,
                dt: if k == 0 { 0.0 } else { dt },
                x: &x,
                y: &y,
                road: &r,
            })
            .unwrap();
        probe(t, ctrl);
        let k1 = plant.derivative(&x, &u, &r);
        x = rk4_step(
            &mut |s, xs| plant.derivative(xs, &u, &road(s)),
            t,
            &x,
            dt,
            &k1,
        );
        plant.check(t + dt, &x).unwrap();
    }
}

#[test]
fn sliding_variable_decays_at_the_sliding_gain() {
    let pl = fast_valve_plant();
    let k = 40.0;
    let mut ctrl = SkyhookForceTracking::new(ForceTrackingParams {
        law: law(k),
        car: pl.car,
        hyd: pl.hyd,
    });
    // Start at rest with a load pressure the sky-hook force does not ask for: s(0) = 2e5 Pa.
    let x0 = SVector::<f64, 6>::from([0.0, 0.0, 0.0, 0.0, 2e5, 0.0]);
    let dt = 2e-6;
    let mut s = Vec::new();
    run(
        &pl,
        &mut ctrl,
        x0,
        dt,
        50_000,
        |_| RoadSample::default(),
        |t, c| {
            let mut out = [0.0; 4];
            c.signal_values(&mut out);
            s.push((t, out[2]));
        },
    );
    // Skip the valve's first few time constants, then fit ln s over about three 1/k.
    let (t0, s0) = s[500];
    let (t1, s1) = s[37_500];
    assert!(s0 > 0.0 && s1 > 0.0, "s keeps its sign: {s0} {s1}");
    let rate = (s0 / s1).ln() / (t1 - t0);
    assert!(
        (rate - k).abs() < 0.05 * k,
        "measured decay rate {rate:.3} 1/s vs k = {k} 1/s"
    );
}

const ADAPT: AdaptationParams = AdaptationParams {
    gains: [1e-13, 1e-13, 1e-13],
    bounds: None,
};

/// V(t) along a run must not increase by more than integration error: the largest rise between
/// samples stays a tiny fraction of V(0), and V ends well below V(0).
fn assert_non_increasing(v: &[f64]) {
    let v0 = v[0];
    let worst_rise = v.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    assert!(
        worst_rise < 1e-4 * v0,
        "V rose by {worst_rise:e} (V0 = {v0:e})"
    );
    let last = *v.last().unwrap();
    assert!(last < v0, "V end {last:e} vs V0 {v0:e}");
}

#[test]
fn standard_adaptation_lyapunov_function_is_non_increasing() {
    let nominal = fast_valve_plant();
    let mut truth_plant = nominal;
    (
        truth_plant.hyd.alpha,
        truth_plant.hyd.beta,
        truth_plant.hyd.gamma,
    ) = (0.7 * nominal.hyd.alpha, 3.0, 1.3 * nominal.hyd.gamma);
    truth_plant.hyd = susp_core::plant::HydraulicParams::symmetric(
        nominal.hyd.area,
        nominal.hyd.ps,
        0.7 * nominal.hyd.alpha,
        3.0,
        1.3 * nominal.hyd.gamma,
        nominal.hyd.tau,
    );
    let truth = truth_plant.hyd.coefficients(false);
    let mut ctrl = AdaptiveForceTracking::new(
        ForceTrackingParams {
            law: law(30.0),
            car: nominal.car,
            hyd: nominal.hyd,
        },
        ADAPT,
    );
    let mut v = Vec::new();
    run(
        &truth_plant,
        &mut ctrl,
        truth_plant.equilibrium(&RoadSample::default()),
        2e-6,
        250_000,
        sine_road,
        |_, c| {
            let s = c.last().s;
            v.push(s * s / 2.0 + c.estimate().lyapunov_term(c.adaptation(), &truth));
        },
    );
    assert_non_increasing(&v);
}

#[test]
fn regional_adaptation_lyapunov_function_is_non_increasing() {
    let nominal = fast_valve_plant();
    let mut truth_plant = nominal;
    let h = &mut truth_plant.hyd;
    (h.alpha, h.beta, h.gamma) = (0.8 * h.alpha, 2.0, 1.3 * h.gamma);
    (h.alpha_neg, h.beta_neg, h.gamma_neg) =
        (1.2 * nominal.hyd.alpha, 0.5, 0.8 * nominal.hyd.gamma);
    let (pos, neg): (Coefficients, Coefficients) = (h.coefficients(false), h.coefficients(true));
    let mut ctrl = AdaptiveRegional::new(
        ForceTrackingParams {
            law: law(30.0),
            car: nominal.car,
            hyd: nominal.hyd,
        },
        ADAPT,
    );
    let mut v = Vec::new();
    run(
        &truth_plant,
        &mut ctrl,
        truth_plant.equilibrium(&RoadSample::default()),
        2e-6,
        250_000,
        sine_road,
        |_, c| {
            let s = c.last().s;
            let (ep, en) = c.estimates();
            let a = c.adaptation();
            v.push(s * s / 2.0 + ep.lyapunov_term(a, &pos) + en.lyapunov_term(a, &neg));
        },
    );
    assert_non_increasing(&v);
}
