//! Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner, "Solving ODEs I",
//! II.4–II.6): a seven-stage embedded pair with first-same-as-last, local extrapolation (the
//! fifth-order solution is propagated), a PI step-size controller and the fourth-order
//! continuous extension of Hairer's `dopri5` for dense output between steps.
//!
//! Error norm: ‖e‖ = √(mean_i (e_i / (atol + rtol · max(|x_i|, |x_new,i|)))²); a step is
//! accepted when ‖e‖ ≤ 1.

use nalgebra::SVector;

use crate::SimError;
use crate::num::{powf, sqrt};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Result of one fixed-size Dormand–Prince step.
#[derive(Debug, Clone, Copy)]
pub struct Trial<const N: usize> {
    /// Fifth-order solution at t + h.
    pub x: SVector<f64, N>,
    /// Difference between the fifth- and fourth-order solutions.
    pub err: SVector<f64, N>,
    /// f(t + h, x) (first stage of the next step).
    pub k7: SVector<f64, N>,
    /// Dense-output coefficient h Σ d_i k_i.
    dense5: SVector<f64, N>,
}

/// One Dormand–Prince step of size `h` from (t, x) with k1 = f(t, x), no step control.
pub fn trial<const N: usize, F>(
    f: &mut F,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
    k1: &SVector<f64, N>,
) -> Trial<N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k2 = f(t + C2 * h, &(x + k1 * (h * A21)));
    let k3 = f(t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h));
    let k4 = f(t + C4 * h, &(x + (k1 * A41 + k2 * A42 + k3 * A43) * h));
    let k5 = f(
        t + C5 * h,
        &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
    );
    let k6 = f(
        t + h,
        &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
    );
    let x_new = x + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
    let k7 = f(t + h, &x_new);
    let err = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
    let dense5 = (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h;
    Trial {
        x: x_new,
        err,
        k7,
        dense5,
    }
}

/// Adaptive Dormand–Prince integrator state (tolerances, step size, FSAL stage, dense output).
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (state units).
    pub atol: f64,
    /// Smallest step allowed before [`SimError::StepUnderflow`], s.
    pub h_min: f64,
    /// Step budget before [`SimError::TooManySteps`].
    pub max_steps: u64,
    h: f64,
    k1: Option<SVector<f64, N>>,
    err_old: f64,
    steps: u64,
    // Dense output of the last accepted step [t0, t0 + h_last].
    t0: f64,
    h_last: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> Dopri5<N> {
    /// An integrator with the given tolerances.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            h_min: 1e-12,
            max_steps: 50_000_000,
            h: 0.0,
            k1: None,
            err_old: 1e-4,
            steps: 0,
            t0: 0.0,
            h_last: 0.0,
            r: [SVector::zeros(); 5],
        }
    }

    /// Forgets the stored first stage: call when the right-hand side changes discontinuously
    /// (a new held command).
    pub fn invalidate(&mut self) {
        self.k1 = None;
    }

    /// Accepted steps so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    fn norm(&self, e: &SVector<f64, N>, x0: &SVector<f64, N>, x1: &SVector<f64, N>) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.atol + self.rtol * x0[i].abs().max(x1[i].abs());
            let r = e[i] / sc;
            s += r * r;
        }
        sqrt(s / N as f64)
    }

    /// Initial step guess (Hairer's `hinit`, simplified to one explicit Euler probe).
    fn initial_step<F>(
        &self,
        f: &mut F,
        t: f64,
        x: &SVector<f64, N>,
        k1: &SVector<f64, N>,
        h_max: f64,
    ) -> f64
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let zero = SVector::zeros();
        let d0 = self.norm(x, x, x);
        let d1 = self.norm(k1, x, x);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(h_max);
        let x1 = x + k1 * h0;
        let k2 = f(t + h0, &x1);
        let d2 = self.norm(&(k2 - k1), &zero, &zero) / h0;
        let dm = d1.max(d2);
        let h1 = if dm <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            powf(0.01 / dm, 0.2)
        };
        (100.0 * h0).min(h1).min(h_max)
    }

    /// Advances from (t, x) by one accepted step no longer than `h_max`, retrying with smaller
    /// steps as needed. Returns the new time and state; [`Dopri5::dense`] then interpolates
    /// inside the step.
    pub fn step<F>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &SVector<f64, N>,
        h_max: f64,
    ) -> Result<(f64, SVector<f64, N>), SimError>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let k1 = match self.k1 {
            Some(k) => k,
            None => f(t, x),
        };
        if self.h <= 0.0 {
            self.h = self.initial_step(f, t, x, &k1, h_max);
        }
        let mut h = self.h.min(h_max);
        loop {
            // Also when h is lost in the rounding of t (Hairer's test 0.1 |h| <= |t| uround):
            // such a step cannot advance t, and accepting it would loop until max_steps.
            if h < self.h_min || 0.1 * h <= f64::EPSILON * t.abs() {
                return Err(SimError::StepUnderflow { time: t, h });
            }
            let tr = trial(f, t, x, h, &k1);
            let err = self.norm(&tr.err, x, &tr.x);
            if err.is_finite() && err <= 1.0 {
                // PI controller (Hairer's beta = 0.04).
                let err = err.max(1e-10);
                let fac = (0.9 * powf(err, -0.17) * powf(self.err_old, 0.04)).clamp(0.2, 10.0);
                self.err_old = err;
                self.steps += 1;
                if self.steps > self.max_steps {
                    return Err(SimError::TooManySteps {
                        time: t,
                        steps: self.steps,
                    });
                }
                let dx = tr.x - x;
                let bspl = k1 * h - dx;
                self.r = [*x, dx, bspl, dx - tr.k7 * h - bspl, tr.dense5];
                self.t0 = t;
                self.h_last = h;
                // A step cut short by h_max says nothing about the error-controlled size.
                if h >= self.h || fac < 1.0 {
                    self.h = h * fac;
                }
                self.k1 = Some(tr.k7);
                return Ok((t + h, tr.x));
            }
            let fac = if err.is_finite() {
                (0.9 * powf(err, -0.2)).clamp(0.2, 1.0)
            } else {
                0.2
            };
            h *= fac;
            self.h = h;
        }
    }

    /// Dense output at time `t` inside the last accepted step (fourth order).
    pub fn dense(&self, t: f64) -> SVector<f64, N> {
        let th = (t - self.t0) / self.h_last;
        let th1 = 1.0 - th;
        let [r1, r2, r3, r4, r5] = &self.r;
        r1 + (r2 + (r3 + (r4 + r5 * th1) * th) * th1) * th
    }
}
