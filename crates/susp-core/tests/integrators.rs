//! Integrators against independent truths: the matrix exponential of a linear system.
//!
//! The reference solution of x' = A x is x(T) = exp(A T) x0 (nalgebra's Padé/scaling-squaring
//! `Matrix::exp`), never our own integrator output.

use nalgebra::{SMatrix, SVector};
use susp_core::SimError;
use susp_core::integrate::{Dopri5, dopri5, rk4_step};

type M4 = SMatrix<f64, 4, 4>;
type V4 = SVector<f64, 4>;

/// A damped 2-DOF chain: wall –k1,c1– m1 –k2,c2– m2. States (q1, q2, q1', q2').
fn chain() -> M4 {
    let (m1, m2) = (1.0, 0.5);
    let (k1, k2) = (4.0, 2.0);
    let (c1, c2) = (0.1, 0.05);
    // M q'' = −K q − C q'.
    let mut a = M4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a[(2, 0)] = -(k1 + k2) / m1;
    a[(2, 1)] = k2 / m1;
    a[(3, 0)] = k2 / m2;
    a[(3, 1)] = -k2 / m2;
    a[(2, 2)] = -(c1 + c2) / m1;
    a[(2, 3)] = c2 / m1;
    a[(3, 2)] = c2 / m2;
    a[(3, 3)] = -c2 / m2;
    a
}

fn x0() -> V4 {
    V4::new(1.0, -0.5, 0.0, 0.3)
}

const T_END: f64 = 8.0;

fn exact(a: &M4, t: f64) -> V4 {
    (a * t).exp() * x0()
}

fn rk4_error(a: &M4, n: usize) -> f64 {
    let h = T_END / n as f64;
    let mut f = |_t: f64, x: &V4| a * x;
    let mut x = x0();
    for i in 0..n {
        let t = i as f64 * h;
        let k1 = f(t, &x);
        x = rk4_step(&mut f, t, &x, h, &k1);
    }
    (x - exact(a, T_END)).norm()
}

fn dp5_error(a: &M4, n: usize) -> f64 {
    let h = T_END / n as f64;
    let mut f = |_t: f64, x: &V4| a * x;
    let mut x = x0();
    let mut k1 = f(0.0, &x);
    for i in 0..n {
        let t = i as f64 * h;
        let tr = dopri5::trial(&mut f, t, &x, h, &k1);
        x = tr.x;
        // FSAL: k7 of this step is f(t + h, x_new).
        k1 = tr.k7;
    }
    (x - exact(a, T_END)).norm()
}

fn orders(errs: &[f64]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn matrix_exponential_reference_is_sane() {
    // exp(A t) must satisfy the semigroup property and d/dt exp(At) x0 = A x(t): checks that
    // the reference itself is trustworthy (central difference, h = 1e-4).
    let a = chain();
    let t = 3.0;
    let x = exact(&a, t);
    let semigroup = (a * 1.0).exp() * ((a * 2.0).exp() * x0());
    assert!((x - semigroup).norm() < 1e-12 * x.norm().max(1.0));
    let h = 1e-4;
    let dx = (exact(&a, t + h) - exact(&a, t - h)) / (2.0 * h);
    assert!(
        (dx - a * x).norm() < 1e-6,
        "d/dt exp(At)x0 != A x: {}",
        (dx - a * x).norm()
    );
}

#[test]
fn rk4_is_fourth_order() {
    let a = chain();
    let errs: Vec<f64> = [40, 80, 160, 320]
        .iter()
        .map(|&n| rk4_error(&a, n))
        .collect();
    let p = orders(&errs);
    eprintln!("rk4 errors {errs:?}, orders {p:?}");
    for q in &p {
        assert!(
            (q - 4.0).abs() < 0.3,
            "rk4 measured order {q} (errors {errs:?})"
        );
    }
    // And it is accurate in absolute terms at a reasonable step.
    // Leading local error z⁵/120 per step, z = h ω_max ≈ 0.025 · 2.83: ≈ 5e-6 over 320 steps.
    assert!(errs[3] < 1e-5, "rk4 error at h = 0.025: {}", errs[3]);
}

#[test]
fn dopri5_fixed_step_is_fifth_order() {
    let a = chain();
    let errs: Vec<f64> = [160, 320, 640, 1280]
        .iter()
        .map(|&n| dp5_error(&a, n))
        .collect();
    let p = orders(&errs);
    eprintln!("dp5 errors {errs:?}, orders {p:?}");
    for q in &p {
        assert!(
            (q - 5.0).abs() < 0.3,
            "dp5 measured order {q} (errors {errs:?})"
        );
    }
    assert!(errs[0] < 1e-6);
}

#[test]
fn dopri5_stability_polynomial_is_the_known_one() {
    // For x' = λx one Dormand–Prince 5 step is x1 = R(z) x0 with
    // R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 + z⁵/120 + z⁶/600  (Hairer–Nørsett–Wanner I, II.5):
    // an exact check of every a_ij and b_i combination that a linear problem sees.
    for &z in &[0.5f64, 0.2, -0.3, -1.7, 0.05, -2.9] {
        let mut f = |_t: f64, x: &SVector<f64, 1>| x * z;
        let x = SVector::<f64, 1>::new(1.0);
        let k1 = f(0.0, &x);
        let tr = dopri5::trial(&mut f, 0.0, &x, 1.0, &k1);
        let r = 1.0
            + z
            + z * z / 2.0
            + z.powi(3) / 6.0
            + z.powi(4) / 24.0
            + z.powi(5) / 120.0
            + z.powi(6) / 600.0;
        assert!(
            (tr.x[0] - r).abs() < 1e-14 * r.abs().max(1.0),
            "z = {z}: {} vs {r}",
            tr.x[0]
        );
    }
}

#[test]
fn dopri5_dense_output_is_fourth_order() {
    // Continuous extension error at θ = 0.3 and 0.7 inside one step: O(h⁵) locally.
    let a = chain();
    let mut f = |_t: f64, x: &V4| a * x;
    for &theta in &[0.3, 0.5, 0.7] {
        let mut errs = Vec::new();
        // Below the integrator's initial step guess, so h_max sets the step; a loose tolerance
        // accepts the first trial.
        for &h in &[0.06, 0.03, 0.015, 0.0075] {
            let mut ig = Dopri5::<4>::new(1.0, 1.0);
            let x = x0();
            let (t1, _) = ig.step(&mut f, 0.0, &x, h).unwrap();
            assert_eq!(t1, h, "the loose tolerance must accept h_max at once");
            errs.push((ig.dense(theta * h) - exact(&a, theta * h)).norm());
        }
        let p = orders(&errs);
        eprintln!("dense θ = {theta}: errors {errs:?}, local orders {p:?}");
        for q in &p[1..] {
            assert!(
                (q - 5.0).abs() < 0.4,
                "dense output local order {q} at θ = {theta}"
            );
        }
    }
}

#[test]
fn dopri5_embedded_error_estimate_is_fourth_order_local() {
    // The embedded difference x5 − x4 of one step is O(h⁵) (local error of the 4th-order
    // solution): halving h divides it by ≈ 32.
    let a = chain();
    let mut f = |_t: f64, x: &V4| a * x;
    let x = x0();
    let k1 = f(0.0, &x);
    let e: Vec<f64> = [0.2, 0.1, 0.05, 0.025]
        .iter()
        .map(|&h| dopri5::trial(&mut f, 0.0, &x, h, &k1).err.norm())
        .collect();
    let p = orders(&e);
    eprintln!("dp5 embedded err {e:?}, local orders {p:?}");
    for q in &p {
        assert!((q - 5.0).abs() < 0.3, "embedded error local order {q}");
    }
    // And the fifth-order solution of one step beats the estimate by far at small h.
    let h = 0.025;
    let tr = dopri5::trial(&mut f, 0.0, &x, h, &k1);
    let true_local = (tr.x - exact(&a, h)).norm();
    assert!(
        true_local < 0.1 * tr.err.norm(),
        "local error {true_local} vs estimate {}",
        tr.err.norm()
    );
}

/// Largest component error of `x` against `x_ref`, in units of atol + rtol · ‖x_ref‖∞ (the
/// tolerance at the size of the solution, so a component crossing zero is not over-weighted).
fn weighted(x: &V4, x_ref: &V4, rtol: f64, atol: f64) -> f64 {
    (x - x_ref).amax() / (atol + rtol * x_ref.amax())
}

#[test]
fn dopri5_adaptive_with_dense_output_tracks_exact_solution() {
    let a = chain();
    for &(rtol, atol) in &[(1e-6, 1e-9), (1e-9, 1e-12)] {
        let mut f = |_t: f64, x: &V4| a * x;
        let mut ig = Dopri5::<4>::new(rtol, atol);
        let (mut t, mut x) = (0.0, x0());
        let mut worst_step = 0.0f64;
        let mut worst_dense = 0.0f64;
        let mut n_dense = 0;
        let dt_out = 0.01; // output grid, finer than the steps
        let mut next_out = dt_out;
        while t < T_END {
            let (t1, x1) = ig
                .step(&mut f, t, &x, T_END - t)
                .expect("smooth linear problem");
            assert!(t1 > t);
            worst_step = worst_step.max(weighted(&x1, &exact(&a, t1), rtol, atol));
            while next_out < t1 - 1e-12 {
                let xd = ig.dense(next_out);
                worst_dense = worst_dense.max(weighted(&xd, &exact(&a, next_out), rtol, atol));
                n_dense += 1;
                next_out += dt_out;
            }
            // Dense output reproduces both ends of the step.
            assert!((ig.dense(t) - x).norm() < 1e-13);
            assert!((ig.dense(t1) - x1).norm() < 1e-13);
            t = t1;
            x = x1;
        }
        assert_eq!(t, T_END, "h_max = T − t must land exactly on the horizon");
        eprintln!(
            "dopri5 rtol {rtol:e}: {} steps, worst step error {worst_step:.2} tol, worst dense error {worst_dense:.2} tol ({n_dense} points)",
            ig.steps()
        );
        assert!(n_dense > 500);
        // Global error over ~5 periods stays within a small multiple of the local tolerance.
        assert!(
            worst_step < 5.0,
            "adaptive global error {worst_step} × tolerance"
        );
        assert!(
            worst_dense < 5.0,
            "dense-output error {worst_dense} × tolerance"
        );
        // It is not wildly over-resolving either (a sanity check on the controller).
        assert!(ig.steps() < 20_000);
    }
}

#[test]
fn dopri5_tolerance_proportionality() {
    // Tightening the tolerance by 1000 must cut the global error by roughly 1000^(5/5)…1000^(4/5):
    // at least ×100.
    let a = chain();
    let run = |tol: f64| {
        let mut f = |_t: f64, x: &V4| a * x;
        let mut ig = Dopri5::<4>::new(tol, tol);
        let (mut t, mut x) = (0.0, x0());
        while t < T_END {
            (t, x) = ig.step(&mut f, t, &x, T_END - t).unwrap();
        }
        (x - exact(&a, T_END)).norm()
    };
    let (e1, e2) = (run(1e-5), run(1e-8));
    eprintln!("tolerance 1e-5 → {e1:.3e}, 1e-8 → {e2:.3e}");
    assert!(e2 < e1 / 100.0);
    assert!(e1 < 1e-3);
}

/// Runs the adaptive integrator to `t_end`, counting right-hand-side evaluations.
fn run_until_error<F>(mut f: F, ig: &mut Dopri5<1>, t_end: f64) -> (Result<f64, SimError>, u64)
where
    F: FnMut(f64, &SVector<f64, 1>) -> SVector<f64, 1>,
{
    let evals = core::cell::Cell::new(0u64);
    let mut g = |t: f64, x: &SVector<f64, 1>| {
        evals.set(evals.get() + 1);
        f(t, x)
    };
    let (mut t, mut x) = (0.0, SVector::<f64, 1>::new(1.0));
    while t < t_end {
        match ig.step(&mut g, t, &x, t_end - t) {
            Ok((t1, x1)) => {
                t = t1;
                x = x1;
            }
            Err(e) => return (Err(e), evals.get()),
        }
        assert!(evals.get() < 2_000_000, "integrator is hanging (t = {t})");
    }
    (Ok(t), evals.get())
}

#[test]
fn dopri5_underflows_on_a_jump_in_the_right_hand_side() {
    // x' = 0 before t = 0.5, 1e15 after: no step straddling t = 0.5 can meet a relative
    // tolerance, so the step shrinks towards the jump until it is below h_min.
    let mut ig = Dopri5::<1>::new(1e-6, 1e-9);
    let (res, evals) = run_until_error(
        |t, _x| SVector::<f64, 1>::new(if t < 0.5 { 0.0 } else { 1e15 }),
        &mut ig,
        1.0,
    );
    match res {
        Err(SimError::StepUnderflow { time, h }) => {
            eprintln!("jump: underflow at t = {time}, h = {h:e}, {evals} evaluations");
            assert!(
                (time - 0.5).abs() < 1e-9,
                "underflow at {time}, expected at the jump"
            );
            assert!(h < ig.h_min);
        }
        other => panic!("expected StepUnderflow, got {other:?}"),
    }
    assert!(evals < 100_000);
}

#[test]
fn dopri5_with_tiny_h_min_still_stops_at_a_jump() {
    // With h_min far below the resolution of t, steps near the jump shrink below ulp(t) and
    // t + h == t: such a step makes no progress and must be reported as underflow, not
    // accepted over and over (which only ends at max_steps = 5e7).
    for h_min in [1e-300, 0.0] {
        let mut ig = Dopri5::<1>::new(1e-6, 1e-9);
        ig.h_min = h_min;
        let (res, evals) = run_until_error(
            |t, _x| SVector::<f64, 1>::new(if t < 0.5 { 0.0 } else { 1e15 }),
            &mut ig,
            1.0,
        );
        match res {
            Err(SimError::StepUnderflow { time, h }) => {
                eprintln!(
                    "h_min = {h_min:e}: underflow at t = {time}, h = {h:e}, {evals} evaluations"
                );
                assert!(
                    (time - 0.5).abs() < 1e-12,
                    "underflow at {time}, expected at the jump"
                );
            }
            other => panic!("h_min = {h_min:e}: expected StepUnderflow, got {other:?}"),
        }
        assert!(evals < 100_000, "{evals} evaluations");
    }
}

#[test]
fn dopri5_underflows_at_finite_time_blow_up() {
    // x' = x², x(0) = 1: x = 1/(1 − t) blows up at t = 1.
    let mut ig = Dopri5::<1>::new(1e-6, 1e-9);
    let (res, evals) = run_until_error(|_t, x| SVector::<f64, 1>::new(x[0] * x[0]), &mut ig, 2.0);
    match res {
        Err(SimError::StepUnderflow { time, .. }) => {
            eprintln!("blow-up: underflow at t = {time}, {evals} evaluations");
            // The numerical singularity sits within the (relative) tolerance of t = 1.
            assert!((time - 1.0).abs() < 1e-5, "underflow at {time}");
        }
        other => panic!("expected StepUnderflow, got {other:?}"),
    }
}

#[test]
fn dopri5_underflows_on_nan_and_on_stiffness_below_h_min() {
    // A right-hand side that turns NaN after t = 0.3: the error norm is not finite, the step
    // shrinks by 5 each retry and the run stops instead of looping.
    let mut ig = Dopri5::<1>::new(1e-6, 1e-9);
    let (res, evals) = run_until_error(
        |t, x| SVector::<f64, 1>::new(if t > 0.3 { f64::NAN } else { -x[0] }),
        &mut ig,
        1.0,
    );
    assert!(
        matches!(res, Err(SimError::StepUnderflow { time, .. }) if (time - 0.3).abs() < 1e-6),
        "{res:?}"
    );
    assert!(evals < 100_000);

    // Stiff: λ = −1e6; explicit stability needs h < 3.3e-6. With h_min = 1e-4 the controller
    // cannot find a stable step and must report underflow (not hang, not return garbage).
    let mut ig = Dopri5::<1>::new(1e-6, 1e-9);
    ig.h_min = 1e-4;
    let (res, evals) = run_until_error(
        |t, x| SVector::<f64, 1>::new(-1e6 * (x[0] - t.cos())),
        &mut ig,
        1.0,
    );
    assert!(
        matches!(res, Err(SimError::StepUnderflow { .. })),
        "{res:?}"
    );
    assert!(evals < 100_000);

    // The same stiff problem with the default h_min does get through (slowly, but correctly).
    let mut ig = Dopri5::<1>::new(1e-6, 1e-9);
    let mut f = |t: f64, x: &SVector<f64, 1>| SVector::<f64, 1>::new(-1e6 * (x[0] - t.cos()));
    let (mut t, mut x) = (0.0, SVector::<f64, 1>::new(1.0));
    while t < 0.01 {
        (t, x) = ig.step(&mut f, t, &x, 0.01 - t).unwrap();
    }
    // Quasi-steady solution x ≈ cos t + sin t / 1e6.
    assert!((x[0] - 0.01f64.cos()).abs() < 1e-5, "{}", x[0]);
}

#[test]
fn dopri5_too_many_steps_is_reported() {
    let a = chain();
    let mut f = |_t: f64, x: &V4| a * x;
    let mut ig = Dopri5::<4>::new(1e-10, 1e-12);
    ig.max_steps = 10;
    let (mut t, mut x) = (0.0, x0());
    let err = loop {
        match ig.step(&mut f, t, &x, T_END - t) {
            Ok((t1, x1)) => (t, x) = (t1, x1),
            Err(e) => break e,
        }
        assert!(t < T_END, "should have run out of steps");
    };
    assert!(
        matches!(err, SimError::TooManySteps { steps: 11, .. }),
        "{err:?}"
    );
}
