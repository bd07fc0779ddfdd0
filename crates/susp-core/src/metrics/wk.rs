//! ISO 2631-1:1997 Annex A frequency weighting W_k (vertical whole-body vibration, seated).
//!
//! Analog definition, s = j2πf, ω_i = 2π f_i:
//!
//! ```text
//! band limit   H_h = s² / (s² + √2 ω1 s + ω1²)           f1 = 0.4 Hz   (high-pass)
//!              H_l = ω2² / (s² + √2 ω2 s + ω2²)           f2 = 100 Hz   (low-pass)
//! a–v trans.   H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²) f3 = f4 = 12.5 Hz, Q4 = 0.63
//! upward step  H_s = (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²)
//!                                 f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91
//! W_k = H_h H_l H_t H_s
//! ```
//!
//! Discretisation: each second-order section is mapped to a biquad by the bilinear (Tustin)
//! transform with frequency prewarping at the section's own characteristic frequency, so its
//! corner is exact; the low-pass section is left out when f2 is above 0.45 × the sample rate
//! (it cannot be represented there, and it is flat far below f2 anyway). At dt = 1 ms the
//! discrete gain is within 1 % of |W_k| from 0.5 to 16 Hz (see the tests).

use crate::num::{TAU, sqrt};

/// ISO 2631-1 W_k corner frequencies (Hz) and quality factors.
pub mod consts {
    /// High-pass band limit, Hz.
    pub const F1: f64 = 0.4;
    /// Low-pass band limit, Hz.
    pub const F2: f64 = 100.0;
    /// Acceleration–velocity transition, Hz.
    pub const F3: f64 = 12.5;
    /// Acceleration–velocity transition pole frequency, Hz.
    pub const F4: f64 = 12.5;
    /// Transition quality factor.
    pub const Q4: f64 = 0.63;
    /// Upward-step zero frequency, Hz.
    pub const F5: f64 = 2.37;
    /// Upward-step zero quality factor.
    pub const Q5: f64 = 0.91;
    /// Upward-step pole frequency, Hz.
    pub const F6: f64 = 3.35;
    /// Upward-step pole quality factor.
    pub const Q6: f64 = 0.91;
}

/// Analog |W_k(j2πf)|, the reference the discrete filter is tested against.
pub fn wk_gain(f: f64) -> f64 {
    use consts::*;
    // |(n0 + n1 s + n2 s²) / (d0 + d1 s + d2 s²)| at s = jω.
    fn mag(n: [f64; 3], d: [f64; 3], w: f64) -> f64 {
        let (nr, ni) = (n[0] - n[2] * w * w, n[1] * w);
        let (dr, di) = (d[0] - d[2] * w * w, d[1] * w);
        sqrt((nr * nr + ni * ni) / (dr * dr + di * di))
    }
    let w = TAU * f;
    let (w1, w2, w3, w4, w5, w6) = (TAU * F1, TAU * F2, TAU * F3, TAU * F4, TAU * F5, TAU * F6);
    let r2 = core::f64::consts::SQRT_2;
    mag([0.0, 0.0, 1.0], [w1 * w1, r2 * w1, 1.0], w)
        * mag([w2 * w2, 0.0, 0.0], [w2 * w2, r2 * w2, 1.0], w)
        * mag(
            [1.0, 1.0 / w3, 0.0],
            [1.0, 1.0 / (Q4 * w4), 1.0 / (w4 * w4)],
            w,
        )
        * mag([w5 * w5, w5 / Q5, 1.0], [w6 * w6, w6 / Q6, 1.0], w)
}

/// A direct-form-II-transposed biquad.
#[derive(Debug, Clone, Copy, Default)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    s: [f64; 2],
}

impl Biquad {
    /// Bilinear transform of (n0 + n1 s + n2 s²) / (d0 + d1 s + d2 s²), prewarped at `w_p`
    /// rad/s, for sample period `dt` s.
    pub fn bilinear(n: [f64; 3], d: [f64; 3], w_p: f64, dt: f64) -> Self {
        // s = K (1 − z⁻¹)/(1 + z⁻¹), K = ω_p / tan(ω_p dt / 2).
        let k = w_p / libm::tan(0.5 * w_p * dt);
        let k2 = k * k;
        let b0 = n[0] + n[1] * k + n[2] * k2;
        let b1 = 2.0 * (n[0] - n[2] * k2);
        let b2 = n[0] - n[1] * k + n[2] * k2;
        let a0 = d[0] + d[1] * k + d[2] * k2;
        let a1 = 2.0 * (d[0] - d[2] * k2);
        let a2 = d[0] - d[1] * k + d[2] * k2;
        Self {
            b: [b0 / a0, b1 / a0, b2 / a0],
            a: [a1 / a0, a2 / a0],
            s: [0.0; 2],
        }
    }

    /// Filters one sample.
    #[inline(always)]
    pub fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[0] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// The discrete W_k filter: a cascade of four (or three) biquads.
#[derive(Debug, Clone, Copy)]
pub struct WkFilter {
    sections: [Biquad; 4],
    n: usize,
}

impl WkFilter {
    /// A W_k filter for samples `dt` seconds apart.
    pub fn new(dt: f64) -> Self {
        use consts::*;
        let (w1, w2, w3, w4, w5, w6) = (TAU * F1, TAU * F2, TAU * F3, TAU * F4, TAU * F5, TAU * F6);
        let r2 = core::f64::consts::SQRT_2;
        let mut sections = [Biquad::default(); 4];
        sections[0] = Biquad::bilinear([0.0, 0.0, 1.0], [w1 * w1, r2 * w1, 1.0], w1, dt);
        sections[1] = Biquad::bilinear(
            [1.0, 1.0 / w3, 0.0],
            [1.0, 1.0 / (Q4 * w4), 1.0 / (w4 * w4)],
            w4,
            dt,
        );
        sections[2] = Biquad::bilinear(
            [w5 * w5, w5 / Q5, 1.0],
            [w6 * w6, w6 / Q6, 1.0],
            sqrt(w5 * w6),
            dt,
        );
        let mut n = 3;
        if F2 < 0.45 / dt {
            sections[3] = Biquad::bilinear([w2 * w2, 0.0, 0.0], [w2 * w2, r2 * w2, 1.0], w2, dt);
            n = 4;
        }
        Self { sections, n }
    }

    /// Weighted value of the next acceleration sample (m/s²).
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let mut y = x;
        for s in &mut self.sections[..self.n] {
            y = s.process(y);
        }
        y
    }
}
