//! The spline of the harmonic ISO 8608 road against the direct sum of its cosines: within the
//! Hermite remainder bound everywhere, the same value for a time in any call order, and the
//! velocity the derivative of the height.

use susp_core::road::harmonic_spline::{ANCHOR_EVERY, THETA};
use susp_core::road::{HarmonicRoad, HarmonicSpline, Iso8608, Road};

/// Class C at 20 m/s over the default band.
const SPEC: Iso8608 = Iso8608 {
    gd_n0: 256e-6,
    waviness: 2.0,
    n1: 0.011,
    n2: 2.83,
    speed: 20.0,
};

/// A fixed pseudo-random sequence in [0, 1) (64-bit LCG, Knuth's MMIX constants).
fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// Σ A_k and Σ A_k ω_k of the road's K lines, from the PSD: A_k = √(2 ∫ G_d dn) over line k's
/// log-spaced sub-band, at ω_k = 2π √(a b) v (the construction `HarmonicRoad` documents).
fn amplitude_sums(spec: &Iso8608, k: usize) -> (f64, f64) {
    let ratio = spec.n2 / spec.n1;
    let (mut sa, mut saw) = (0.0, 0.0);
    for i in 0..k {
        let a = spec.n1 * ratio.powf(i as f64 / k as f64);
        let b = spec.n1 * ratio.powf((i + 1) as f64 / k as f64);
        let amp = (2.0 * spec.band_power(a, b)).sqrt();
        sa += amp;
        saw += amp * std::f64::consts::TAU * (a * b).sqrt() * spec.speed;
    }
    (sa, saw)
}

#[test]
fn spline_is_the_harmonic_sum_within_the_hermite_bound() {
    let exact = HarmonicRoad::<256>::new(&SPEC, 11);
    let mut spline = HarmonicSpline::<256>::new(&SPEC, 11);
    // The fastest line is just below 2π n2 v; the spacing is θ / ω_max.
    let omega_top = std::f64::consts::TAU * SPEC.n2 * SPEC.speed;
    assert!(spline.node_spacing() >= THETA / omega_top);
    assert!(spline.node_spacing() < 1.02 * THETA / omega_top);
    // Bound of the module docs, per line 2.7e-10 A_k (height) and 1.1e-9 A_k ω_k (velocity,
    // taken as 1.5e-9), plus the rotation's rounding after up to ANCHOR_EVERY nodes.
    let (sa, saw) = amplitude_sums(&SPEC, 256);
    let round = 1e-13 * ANCHOR_EVERY as f64 / 1024.0;
    let (tol_z, tol_v) = (2.7e-10 * sa + round * sa, 1.5e-9 * saw + round * saw);
    let mut worst = (0.0f64, 0.0f64);
    let mut check = |t: f64, spline: &mut HarmonicSpline<256>| {
        let (a, b) = (spline.sample(t), exact.eval(t));
        worst.0 = worst.0.max((a.height - b.height).abs());
        worst.1 = worst.1.max((a.velocity - b.velocity).abs());
    };
    // An RK4 grid (t_k, t_k + dt/2) over several anchors, then random times (an adaptive
    // integrator, a rear wheel's delayed time) including before t = 0.
    let dt = 1e-4;
    for k in 0..40_000 {
        check(k as f64 * dt, &mut spline);
        check(k as f64 * dt + 0.5 * dt, &mut spline);
    }
    let mut state = 5;
    for _ in 0..2000 {
        check(-1.0 + 40.0 * uniform(&mut state), &mut spline);
    }
    eprintln!(
        "spline vs direct sum: height {:.2e} m (bound {tol_z:.2e}), velocity {:.2e} m/s (bound {tol_v:.2e})",
        worst.0, worst.1
    );
    assert!(worst.0 <= tol_z, "height error {} > {tol_z}", worst.0);
    assert!(worst.1 <= tol_v, "velocity error {} > {tol_v}", worst.1);
}

#[test]
fn a_time_gives_the_same_sample_in_any_call_order() {
    let times: Vec<f64> = {
        let mut state = 9;
        (0..600)
            .map(|_| -0.5 + 30.0 * uniform(&mut state))
            .collect()
    };
    let mut forward = HarmonicSpline::<64>::new(&SPEC, 3);
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let want: Vec<_> = sorted.iter().map(|&t| forward.sample(t)).collect();
    // Backwards, and shuffled (jumps across anchors both ways and inside the kept window).
    let mut backward = HarmonicSpline::<64>::new(&SPEC, 3);
    for (t, w) in sorted.iter().zip(&want).rev() {
        let got = backward.sample(*t);
        assert_eq!(got.height.to_bits(), w.height.to_bits(), "t = {t}");
        assert_eq!(got.velocity.to_bits(), w.velocity.to_bits(), "t = {t}");
    }
    let mut shuffled = HarmonicSpline::<64>::new(&SPEC, 3);
    for &t in &times {
        let i = sorted.partition_point(|&s| s < t);
        let got = shuffled.sample(t);
        assert_eq!(got.height.to_bits(), want[i].height.to_bits(), "t = {t}");
        assert_eq!(
            got.velocity.to_bits(),
            want[i].velocity.to_bits(),
            "t = {t}"
        );
    }
    // A dense forward pass (an RK4 grid) rotates across anchors; a fresh spline jumps to each
    // time from its anchor.
    let mut dense = HarmonicSpline::<64>::new(&SPEC, 3);
    let h = dense.node_spacing();
    for j in 0..(3 * ANCHOR_EVERY as usize + 10) {
        let t = j as f64 * 0.5 * h;
        let got = dense.sample(t);
        if j % 97 == 0 {
            let mut fresh = HarmonicSpline::<64>::new(&SPEC, 3);
            assert_eq!(got, fresh.sample(t), "t = {t}");
        }
    }
    // Stepping back by less than a node, as a rejected adaptive step does.
    let mut stepper = HarmonicSpline::<64>::new(&SPEC, 3);
    let mut fresh = HarmonicSpline::<64>::new(&SPEC, 3);
    let h = stepper.node_spacing();
    for j in 0..3000 {
        let t = j as f64 * 0.7 * h;
        let _ = stepper.sample(t + 3.0 * h);
        assert_eq!(stepper.sample(t), fresh.sample(t), "t = {t}");
    }
}

#[test]
fn velocity_is_the_derivative_of_the_spline_height() {
    let mut spline = HarmonicSpline::<256>::new(&SPEC, 4);
    let h = spline.node_spacing();
    // Inside one interval the spline is a polynomial: integrating the velocity over a node
    // interval with Gauss–Legendre (5 points: exact up to degree 9 ≥ 8) gives the height change.
    let gl = [
        (0.0, 128.0 / 225.0),
        (
            0.538_469_310_105_683_1,
            (322.0 + 13.0 * 70f64.sqrt()) / 900.0,
        ),
        (
            -0.538_469_310_105_683_1,
            (322.0 + 13.0 * 70f64.sqrt()) / 900.0,
        ),
        (0.906_179_845_938_664, (322.0 - 13.0 * 70f64.sqrt()) / 900.0),
        (
            -0.906_179_845_938_664,
            (322.0 - 13.0 * 70f64.sqrt()) / 900.0,
        ),
    ];
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for j in 0..500 {
        let (a, b) = ((j as f64 + 0.01) * h, (j as f64 + 0.99) * h);
        let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
        let integral: f64 = gl
            .iter()
            .map(|(x, w)| w * r * spline.sample(m + r * x).velocity)
            .sum();
        let dz = spline.sample(b).height - spline.sample(a).height;
        worst = worst.max((integral - dz).abs());
        scale = scale.max(dz.abs());
    }
    assert!(scale > 1e-5);
    assert!(worst < 1e-12 * scale.max(1e-3), "|∫v − Δz| up to {worst}");
}

#[test]
fn non_finite_times_give_nan_and_far_times_the_direct_sum() {
    let mut spline = HarmonicSpline::<32>::new(&SPEC, 1);
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let r = spline.sample(t);
        assert!(r.height.is_nan() && r.velocity.is_nan(), "t = {t}");
    }
    let far = 1e13;
    assert_eq!(spline.sample(far), spline.exact().eval(far));
}
