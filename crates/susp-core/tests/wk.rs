//! ISO 2631-1 W_k weighting: the analytic gain against the standard's Table 3, and the discrete
//! filter's measured sine gain against the analytic gain.

use susp_core::metrics::wk::{WkFilter, wk_gain};

/// ISO 2631-1:1997 Table 3, W_k weighting factors × 1000 at the one-third-octave nominal
/// frequencies 0.5 … 16 Hz.
const TABLE3: [(f64, f64); 16] = [
    (0.5, 418.0),
    (0.63, 459.0),
    (0.8, 477.0),
    (1.0, 482.0),
    (1.25, 484.0),
    (1.6, 494.0),
    (2.0, 531.0),
    (2.5, 631.0),
    (3.15, 804.0),
    (4.0, 967.0),
    (5.0, 1039.0),
    (6.3, 1054.0),
    (8.0, 1036.0),
    (10.0, 988.0),
    (12.5, 902.0),
    (16.0, 768.0),
];

#[test]
fn analytic_gain_matches_iso_2631_table_3() {
    let mut worst = 0.0f64;
    for &(f, w) in &TABLE3 {
        let g = 1000.0 * wk_gain(f);
        let rel = g / w - 1.0;
        worst = worst.max(rel.abs());
        eprintln!(
            "f = {f:5.2} Hz: wk_gain × 1000 = {g:7.1}, Table 3 {w:6.0} ({:+.2} %)",
            100.0 * rel
        );
        // The table is rounded to 3 significant figures (≤ 0.12 % at 418).
        assert!(rel.abs() < 0.005, "W_k({f} Hz) = {g} vs table {w}");
    }
    eprintln!("worst deviation from Table 3: {:.3} %", 100.0 * worst);
    // Shape: high-pass below 0.4 Hz, low-pass above 100 Hz, flat unit gain near 5–8 Hz.
    assert!(wk_gain(0.05) < 0.01);
    assert!(wk_gain(400.0) < 0.05);
    assert!(wk_gain(0.0).abs() < 1e-12);
}

/// Steady-state amplitude of the filter's response to sin(2π f t) sampled at `dt`, fitted by
/// least squares on sin and cos over an integer number of periods after `settle` seconds.
fn measured_gain(f: f64, dt: f64) -> f64 {
    let mut wk = WkFilter::new(dt);
    let w = core::f64::consts::TAU * f;
    // The slowest pole is the 0.4 Hz high-pass (decay 1/(√2/2 · 2π · 0.4) ≈ 0.56 s): 20 s is
    // > 35 time constants.
    let settle = 20.0;
    let periods = (10.0 * f).ceil().max(8.0); // ≥ 8 periods, ≈ 10 s
    let n_settle = (settle / dt).round() as usize;
    let n_fit = (periods / f / dt).round() as usize;
    let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n_settle + n_fit {
        let t = i as f64 * dt;
        let y = wk.process((w * t).sin());
        if i >= n_settle {
            let (s, c) = (w * t).sin_cos();
            ss += s * s;
            cc += c * c;
            sc += s * c;
            ys += y * s;
            yc += y * c;
        }
    }
    // Solve the 2×2 normal equations for y ≈ a sin + b cos.
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    (a * a + b * b).sqrt()
}

#[test]
fn discrete_filter_gain_matches_analytic_at_1_ms() {
    let mut worst = 0.0f64;
    for &(f, _) in &TABLE3 {
        let g = measured_gain(f, 1e-3);
        let a = wk_gain(f);
        let rel = g / a - 1.0;
        worst = worst.max(rel.abs());
        eprintln!(
            "dt = 1 ms, f = {f:5.2} Hz: discrete {g:.5}, analytic {a:.5} ({:+.3} %)",
            100.0 * rel
        );
        // Required ±2 %; achieved ≤ 0.03 % (prewarped bilinear sections), so hold it to 0.5 %.
        assert!(rel.abs() < 0.005, "discrete W_k at {f} Hz: {g} vs {a}");
    }
    eprintln!("dt = 1 ms: worst deviation {:.3} %", 100.0 * worst);
}

#[test]
fn discrete_filter_gain_at_coarser_steps() {
    // At 5 ms (fs = 200 Hz) the 100 Hz low-pass is left out (above 0.45 fs); the other sections
    // are prewarped at their corners, so the in-band gain is still close at comfort frequencies.
    for &(dt, tol) in &[(2e-3, 0.005), (5e-3, 0.01)] {
        let mut worst = 0.0f64;
        for &f in &[0.5, 1.0, 2.0, 4.0, 8.0, 12.5] {
            let rel = measured_gain(f, dt) / wk_gain(f) - 1.0;
            worst = worst.max(rel.abs());
            assert!(rel.abs() < tol, "dt = {dt}, f = {f}: rel {rel}");
        }
        eprintln!(
            "dt = {dt}: worst deviation at 0.5–12.5 Hz {:.3} %",
            100.0 * worst
        );
    }
}

#[test]
fn filter_is_linear_and_removes_dc() {
    let mut wk = WkFilter::new(1e-3);
    let mut y = 0.0;
    for _ in 0..60_000 {
        y = wk.process(1.0);
    }
    assert!(
        y.abs() < 1e-6,
        "W_k must block a constant acceleration (gravity): {y}"
    );
    let (mut a, mut b, mut c) = (
        WkFilter::new(1e-3),
        WkFilter::new(1e-3),
        WkFilter::new(1e-3),
    );
    for i in 0..5000 {
        let t = i as f64 * 1e-3;
        let (u, v) = ((7.0 * t).sin(), (31.0 * t).cos());
        let lhs = c.process(2.0 * u - 3.0 * v);
        let rhs = 2.0 * a.process(u) - 3.0 * b.process(v);
        assert!(
            (lhs - rhs).abs() < 1e-10 * (1.0 + rhs.abs()),
            "superposition at step {i}: {lhs} vs {rhs}"
        );
    }
}
