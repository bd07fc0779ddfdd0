//! Coherence of two parallel wheel tracks of a random road under the isotropy assumption
//! (Dodds & Robson, J. Sound Vib. 31, 1973): the road surface is a homogeneous, isotropic random
//! field whose profile along any line has the ISO 8608 PSD G_d(n) ∝ n^(−w). Two tracks a
//! lateral distance B apart (the vehicle's track width, m) then have the cross-PSD
//! G_LR(n) = γ(n) G_d(n) with the real coherence function
//!
//! ```text
//! γ(n) = ∫ cos(2π n B u) (1 + u²)^(−(w+1)/2) du / ∫ (1 + u²)^(−(w+1)/2) du
//!      = 2^(1−ν) / Γ(ν) · a^ν K_ν(a),        a = 2π n B,  ν = w / 2,
//! ```
//!
//! (for w = 2: γ = a K₁(a)), because the isotropic 2-D spectrum that projects onto n^(−w) along
//! every line is ∝ |k|^(−(w+1)). γ falls from 1 at long wavelengths to 0 for wavelengths short
//! against B; the magnitude-squared coherence a spectrum analyser shows is γ².
//!
//! The modified Bessel function comes from K_ν(a) = ∫₀^∞ e^(−a cosh t) cosh(ν t) dt by the
//! trapezoidal rule, which converges geometrically for this analytic, doubly exponentially
//! decaying integrand (the step 0.1 is far below what double precision needs).

/// γ(n) of tracks `track_width` m apart on a road of waviness `waviness`, at spatial frequency
/// `n` cycles/m (module doc).
pub fn isotropic_coherence(waviness: f64, track_width: f64, n: f64) -> f64 {
    let a = core::f64::consts::TAU * n * track_width;
    if a <= 0.0 {
        return 1.0;
    }
    let nu = waviness / 2.0;
    let scale = libm::pow(2.0, 1.0 - nu) / libm::tgamma(nu) * libm::pow(a, nu);
    scale * bessel_k(nu, a)
}

/// Modified Bessel function of the second kind K_ν(a), a > 0 (module doc).
pub fn bessel_k(nu: f64, a: f64) -> f64 {
    const H: f64 = 0.1;
    let mut sum = 0.5 * libm::exp(-a);
    let mut t = H;
    loop {
        // e^(−a cosh t) cosh(ν t), with the exponents combined so neither factor overflows.
        let term =
            0.5 * (libm::exp(nu * t - a * libm::cosh(t)) + libm::exp(-nu * t - a * libm::cosh(t)));
        sum += term;
        // t = 60 only for a < 1e-24, where the caller's γ is 1 to double precision anyway.
        if term < 1e-18 * sum || t > 60.0 {
            return H * sum;
        }
        t += H;
    }
}
