//! Classical fourth-order Runge–Kutta:
//!
//! ```text
//! k1 = f(t, x)            k2 = f(t + h/2, x + h/2 k1)
//! k3 = f(t + h/2, x + h/2 k2)   k4 = f(t + h, x + h k3)
//! x(t + h) ≈ x + h/6 (k1 + 2 k2 + 2 k3 + k4)     (global error O(h⁴))
//! ```

use nalgebra::SVector;

/// One RK4 step from (t, x) of size h, given k1 = f(t, x) (the engine has already evaluated it
/// to read the plant's outputs, so it is not computed twice).
#[inline(always)]
pub fn rk4_step<const N: usize, F>(
    f: &mut F,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
    k1: &SVector<f64, N>,
) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let half = 0.5 * h;
    let k2 = f(t + half, &(x + k1 * half));
    let k3 = f(t + half, &(x + k2 * half));
    let k4 = f(t + h, &(x + k3 * h));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}
