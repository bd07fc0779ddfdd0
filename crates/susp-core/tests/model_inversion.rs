//! Why the model-inverting laws of Hashemipour et al. 2014 lose the robustness study, on the
//! linearised closed loop: the plant has m_s = 190 kg and k_t = 114 000 N/m, the laws keep their
//! nominal 290 kg and 190 000 N/m. With the accelerations computed from the nominal model the
//! perturbed loop is unstable even for small signals (an eigenvalue with positive real part);
//! with the plant's measured accelerations it is stable. The nominal loop is stable either way.
//!
//! The laws are updated at every step in the shipped scenarios and, on a flat road, are static
//! functions of the measured state (the reference model integrated beside the sliding law only
//! scores the tracking), so the closed loop is x' = f(x, u(x)); its Jacobian at rest comes from
//! central differences and its eigenvalues from the crate's QR algorithm.

use nalgebra::{SMatrix, SVector};
use susp_core::control::hydraulic::inverse::{AccelSource, Kinematics};
use susp_core::control::{
    Lyapunov, LyapunovGains, ReferenceDesign, SlidingGains, SlidingTwoSurface,
};
use susp_core::linalg::eigenvalues;
use susp_core::plant::params::HASHEMIPOUR_2014;
use susp_core::plant::{HydraulicQuarterCar, Plant, RoadSample};

type V6 = SVector<f64, 6>;

fn nominal() -> HydraulicQuarterCar {
    HydraulicQuarterCar {
        car: HASHEMIPOUR_2014.car,
        hyd: HASHEMIPOUR_2014.hydraulic,
    }
}

fn perturbed() -> HydraulicQuarterCar {
    let mut p = nominal();
    (p.car.ms, p.car.kt) = (190.0, 114_000.0);
    p
}

/// Largest real part of the closed loop's eigenvalues at rest, 1/s, for the law `law` (valve
/// command from the state and the law's derivatives) on `plant`.
fn fastest_growth(
    plant: &HydraulicQuarterCar,
    source: AccelSource,
    mut law: impl FnMut(&V6, &Kinematics) -> f64,
) -> f64 {
    let road = RoadSample::default();
    let model = nominal();
    let mut closed = |x: &V6| {
        let y = plant.outputs(x, &0.0, &road);
        let kin = Kinematics::sourced(&model, x, &road, 0.0, source, &y);
        let u = law(x, &kin);
        plant.derivative(x, &u, &road)
    };
    // Steps about 1e-6 of each state's working scale (m, m/s, m, m/s, Pa, m).
    let scale = [1e-2, 1e-1, 1e-2, 1e-1, 1e6, 1e-4];
    let mut jac = SMatrix::<f64, 6, 6>::zeros();
    for j in 0..6 {
        let h = 1e-6 * scale[j];
        let mut e = V6::zeros();
        e[j] = h;
        let d = (closed(&e) - closed(&-e)) / (2.0 * h);
        jac.set_column(j, &d);
    }
    let eig = eigenvalues(&jac).expect("finite Jacobian");
    eig.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

fn sliding(source: AccelSource) -> impl FnMut(&V6, &Kinematics) -> f64 {
    let mut c = SlidingTwoSurface::new(
        nominal(),
        SlidingGains {
            reference: ReferenceDesign::PAPER,
            k1: 90.0,
            k2: 90.0,
            accel: source,
            switching: None,
        },
    )
    .unwrap();
    move |x, kin| c.law_with(x, &RoadSample::default(), 0.0, kin)
}

fn lyapunov(source: AccelSource) -> impl FnMut(&V6, &Kinematics) -> f64 {
    let mut c = Lyapunov::new(
        nominal(),
        LyapunovGains {
            lambda: 30.0,
            k_spool: 90.0,
            accel: source,
        },
    );
    move |x, kin| c.law_with(x, kin)
}

/// The perturbed loop's fastest growth rate with model and with measured accelerations.
fn both_sources<L: FnMut(&V6, &Kinematics) -> f64>(
    name: &str,
    law: impl Fn(AccelSource) -> L,
) -> (f64, f64) {
    let [model, measured] = [AccelSource::Model, AccelSource::Measured]
        .map(|source| fastest_growth(&perturbed(), source, law(source)));
    eprintln!("{name}: fastest mode {model:.2} 1/s (model), {measured:.2e} 1/s (measured)");
    (model, measured)
}

#[test]
fn the_perturbed_loop_is_unstable_on_model_accelerations_and_stable_on_measured_ones() {
    // The sliding law: unstable on model accelerations (≈ +8.5 1/s near 12 Hz, as an independent
    // scipy linearisation found), stable on measured ones.
    let (with_model, with_measured) = both_sources("sliding", sliding);
    assert!(
        with_model > 1.0,
        "model accelerations should destabilise: {with_model}"
    );
    assert!(
        with_measured < -0.1,
        "measured accelerations should stabilise: {with_measured}"
    );
    // The Lyapunov law: ≈ +28.5 1/s on model accelerations; on measured ones no mode grows, but
    // the body-height mode is only marginally damped (|Re| < 1e-3 1/s): the law regulates the
    // body acceleration alone (a' = −λ a) and leaves the height to the valve leakage β.
    let (with_model, with_measured) = both_sources("lyapunov", lyapunov);
    assert!(
        with_model > 1.0,
        "model accelerations should destabilise: {with_model}"
    );
    assert!(
        with_measured < 1e-3,
        "measured: no growing mode: {with_measured}"
    );
    // On the nominal plant both sources give the same, stable loop.
    for source in [AccelSource::Model, AccelSource::Measured] {
        let g = fastest_growth(&nominal(), source, sliding(source));
        assert!(g < -0.1, "nominal sliding, {source:?}: {g}");
    }
}
