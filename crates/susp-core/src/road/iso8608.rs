//! Random roads with the ISO 8608 displacement PSD
//!
//! ```text
//! G_d(n) = G_d(n0) (n / n0)^(−w),   n0 = 0.1 cycles/m,  w = 2 by default,
//! ```
//!
//! for spatial frequency n (cycles/m) inside a band [n1, n2] (default 0.011–2.83 cycles/m). At a
//! constant speed v (m/s) the profile is z_r(t) = z(v t). Two generators:
//!
//! * [`HarmonicRoad`]: a sum of `K` cosines z = Σ A_k cos(2π n_k x + φ_k), spatial frequencies
//!   log-spaced across the band (so every octave gets K / log₂(n2/n1) lines), amplitudes
//!   A_k = √(2 ∫ G_d dn) over each line's sub-band (so the variance is exactly
//!   ∫_{n1}^{n2} G_d dn = G_d(n0) n0² (1/n1 − 1/n2) for w = 2), phases uniform and seeded.
//!   The velocity is analytic.
//! * [`FilteredNoiseRoad`]: white noise through the first-order shaping filter
//!   z' = −2π n1 v z + w(t), whose spectrum is G_d(n0) n0² / (n² + n1²) (w = 2 only), sampled
//!   exactly (AR(1)) on a spatial grid `dx` and linearly interpolated, so its velocity is the
//!   slope of the current segment. Its variance is π G_d(n0) n0² / (2 n1).
//!
//! Both are deterministic functions of their seed (ChaCha8).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::{Road, RoadSample};
use crate::num::{TAU, ln, powf, sincos, sqrt};

/// Reference spatial frequency n0 of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// An ISO 8608 road class, A (smoothest) to H.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoadClass {
    /// Class A.
    A,
    /// Class B.
    B,
    /// Class C.
    C,
    /// Class D.
    D,
    /// Class E.
    E,
    /// Class F.
    F,
    /// Class G.
    G,
    /// Class H.
    H,
}

/// Where inside a class's range G_d(n0) is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClassLevel {
    /// Lower class limit (geometric mean / 2).
    Lower,
    /// Geometric mean.
    Mean,
    /// Upper class limit (geometric mean × 2).
    Upper,
}

impl RoadClass {
    /// Every class, A to H.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// The class named by one letter, A–H.
    pub fn from_letter(s: &str) -> Option<Self> {
        const LETTERS: [&str; 8] = ["A", "B", "C", "D", "E", "F", "G", "H"];
        LETTERS.iter().position(|l| *l == s).map(|i| Self::ALL[i])
    }

    /// G_d(n0) in m³ (= m² per cycle/m): the geometric mean 16e-6 · 4^i for class i, or a
    /// class limit (mean / 2, mean × 2).
    pub fn gd_n0(self, level: ClassLevel) -> f64 {
        let mean = 16e-6 * powf(4.0, self as u8 as f64);
        match level {
            ClassLevel::Lower => mean / 2.0,
            ClassLevel::Mean => mean,
            ClassLevel::Upper => mean * 2.0,
        }
    }
}

/// The PSD model and speed shared by both generators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso8608 {
    /// G_d(n0), m³.
    pub gd_n0: f64,
    /// Waviness w (ISO 8608: 2).
    pub waviness: f64,
    /// Lower band limit n1, cycles/m.
    pub n1: f64,
    /// Upper band limit n2, cycles/m.
    pub n2: f64,
    /// Vehicle speed v, m/s.
    pub speed: f64,
}

impl Iso8608 {
    /// G_d(n), m³.
    pub fn psd(&self, n: f64) -> f64 {
        self.gd_n0 * powf(n / N0, -self.waviness)
    }

    /// ∫_a^b G_d(n) dn, m².
    pub fn band_power(&self, a: f64, b: f64) -> f64 {
        let w = self.waviness;
        let c = self.gd_n0 * powf(N0, w);
        if (w - 1.0).abs() < 1e-12 {
            c * ln(b / a)
        } else {
            c * (powf(b, 1.0 - w) - powf(a, 1.0 - w)) / (1.0 - w)
        }
    }

    /// Variance of the band-limited profile, m².
    pub fn variance(&self) -> f64 {
        self.band_power(self.n1, self.n2)
    }
}

/// ISO 8608 profile as a sum of `K` cosines with seeded random phases (see the module docs).
#[derive(Debug, Clone)]
pub struct HarmonicRoad<const K: usize> {
    amplitude: [f64; K],
    omega: [f64; K],
    phase: [f64; K],
}

impl<const K: usize> HarmonicRoad<K> {
    /// A profile of `spec` with phases drawn from `seed`.
    pub fn new(spec: &Iso8608, seed: u64) -> Self {
        let (amplitude, omega) = Self::lines(spec);
        Self {
            amplitude,
            omega,
            phase: phases(seed, 0),
        }
    }

    /// The parallel track of `new(spec, seed)` with coherence γ(n) (`coherence`, a function of
    /// the spatial frequency in cycles/m with values in [0, 1]): line k of the left track,
    /// A_k cos(θ_k + φ_k), has on this track the partner
    ///
    /// ```text
    /// A_k (γ_k cos(θ_k + φ_k) + √(1 − γ_k²) cos(θ_k + ψ_k)) = A_k R_k cos(θ_k + χ_k)
    /// ```
    ///
    /// with ψ_k independent phases (ChaCha8 stream 1 of `seed`). Over the random phases both
    /// tracks have power A_k²/2 per line and cross-power γ_k A_k²/2: the PSD of `spec` and the
    /// coherence γ. γ ≡ 0 gives an independent track, γ ≡ 1 the same track.
    pub fn parallel(spec: &Iso8608, seed: u64, coherence: impl Fn(f64) -> f64) -> Self {
        let (amplitude, omega) = Self::lines(spec);
        let (phi, psi) = (phases::<K>(seed, 0), phases::<K>(seed, 1));
        let mut road = Self {
            amplitude,
            omega,
            phase: [0.0; K],
        };
        for k in 0..K {
            let g = coherence(omega[k] / (TAU * spec.speed)).clamp(0.0, 1.0);
            let s = sqrt(1.0 - g * g);
            let (re, im) = (
                g * libm::cos(phi[k]) + s * libm::cos(psi[k]),
                g * libm::sin(phi[k]) + s * libm::sin(psi[k]),
            );
            road.amplitude[k] *= libm::hypot(re, im);
            road.phase[k] = libm::atan2(im, re);
        }
        road
    }

    /// Amplitudes A_k (m) and angular frequencies 2π n_k v (rad/s) of the lines (module doc).
    fn lines(spec: &Iso8608) -> ([f64; K], [f64; K]) {
        let mut amplitude = [0.0; K];
        let mut omega = [0.0; K];
        let ratio = spec.n2 / spec.n1;
        for k in 0..K {
            let a = spec.n1 * powf(ratio, k as f64 / K as f64);
            let b = spec.n1 * powf(ratio, (k + 1) as f64 / K as f64);
            amplitude[k] = sqrt(2.0 * spec.band_power(a, b));
            omega[k] = TAU * sqrt(a * b) * spec.speed;
        }
        (amplitude, omega)
    }

    /// Amplitudes A_k (m), angular frequencies ω_k (rad/s) and phases φ_k (rad) of the lines.
    pub(crate) fn lines_parts(&self) -> (&[f64; K], &[f64; K], &[f64; K]) {
        (&self.amplitude, &self.omega, &self.phase)
    }

    /// The profile at time `t`.
    pub fn eval(&self, t: f64) -> RoadSample {
        let (mut z, mut v) = (0.0, 0.0);
        for k in 0..K {
            let (s, c) = sincos(self.omega[k] * t + self.phase[k]);
            z += self.amplitude[k] * c;
            v -= self.amplitude[k] * self.omega[k] * s;
        }
        RoadSample {
            height: z,
            velocity: v,
        }
    }
}

impl<const K: usize> Road for HarmonicRoad<K> {
    fn sample(&mut self, t: f64) -> RoadSample {
        self.eval(t)
    }
}

/// K phases uniform on [0, 2π) from ChaCha8 stream `stream` of `seed`.
fn phases<const K: usize>(seed: u64, stream: u64) -> [f64; K] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    core::array::from_fn(|_| TAU * rng.random::<f64>())
}

/// Length of the filtered-noise road's window of grid values kept for stepping back.
const WINDOW: usize = 64;

/// ISO 8608 profile (w = 2) from white noise through a first-order shaping filter (see the
/// module docs).
#[derive(Debug, Clone)]
pub struct FilteredNoiseRoad {
    phi: f64,
    innovation_std: f64,
    stationary_std: f64,
    dt_grid: f64,
    seed: u64,
    stream: u64,
    rng: ChaCha8Rng,
    /// Grid values z_k for k in (newest − WINDOW, newest].
    window: [f64; WINDOW],
    newest: usize,
}

impl FilteredNoiseRoad {
    /// A profile of `spec` (its waviness must be 2) on a spatial grid `dx` (m) from `seed`.
    pub fn new(spec: &Iso8608, dx: f64, seed: u64) -> Self {
        Self::on_stream(spec, dx, seed, 0)
    }

    /// As [`FilteredNoiseRoad::new`], from ChaCha8 stream `stream` of `seed`: streams of one
    /// seed are independent profiles (stream 1 is the right track of independent tracks).
    pub fn on_stream(spec: &Iso8608, dx: f64, seed: u64, stream: u64) -> Self {
        let a = TAU * spec.n1 * spec.speed;
        let dt_grid = dx / spec.speed;
        let phi = crate::num::exp(-a * dt_grid);
        let var = core::f64::consts::PI * spec.gd_n0 * N0 * N0 / (2.0 * spec.n1);
        let mut road = Self {
            phi,
            innovation_std: sqrt(var * (1.0 - phi * phi)),
            stationary_std: sqrt(var),
            dt_grid,
            seed,
            stream,
            rng: ChaCha8Rng::seed_from_u64(seed),
            window: [0.0; WINDOW],
            newest: 0,
        };
        road.restart();
        road
    }

    /// Stationary variance π G_d(n0) n0² / (2 n1), m².
    pub fn variance(&self) -> f64 {
        self.stationary_std * self.stationary_std
    }

    fn restart(&mut self) {
        self.rng = ChaCha8Rng::seed_from_u64(self.seed);
        self.rng.set_stream(self.stream);
        let z0: f64 = self.rng.sample(StandardNormal);
        self.window[0] = self.stationary_std * z0;
        self.newest = 0;
    }

    fn advance(&mut self) {
        let xi: f64 = self.rng.sample(StandardNormal);
        let z = self.phi * self.window[self.newest % WINDOW] + self.innovation_std * xi;
        self.newest += 1;
        self.window[self.newest % WINDOW] = z;
    }

    /// Grid values (z_k, z_{k+1}); replays the sequence from the seed when z_k has left the
    /// window (never in a forward run).
    fn segment(&mut self, k: usize) -> (f64, f64) {
        if k + WINDOW <= self.newest {
            self.restart();
        }
        while self.newest < k + 1 {
            self.advance();
        }
        (self.window[k % WINDOW], self.window[(k + 1) % WINDOW])
    }
}

/// Most grid values a [`FilteredNoiseRoad`] generates: reaching grid point k draws k noise
/// samples (≈ 10 ns each, so this bound is ≈ 10 s of work), and a scenario whose
/// `duration · speed / dx` exceeds it is rejected. Past it (or for a NaN time) the road returns
/// a NaN sample, which the engine reports as a non-finite road, rather than an index that
/// saturates and wraps.
pub const MAX_NOISE_SAMPLES: f64 = 1e9;

impl FilteredNoiseRoad {
    /// Latest time (s) the profile is generated for: [`MAX_NOISE_SAMPLES`] grid steps.
    pub fn max_time(&self) -> f64 {
        (MAX_NOISE_SAMPLES - 1.0) * self.dt_grid
    }
}

impl Road for FilteredNoiseRoad {
    /// Before t = 0 the profile holds its t = 0 value; a NaN time or one past
    /// [`FilteredNoiseRoad::max_time`] gives NaN height and velocity.
    fn sample(&mut self, t: f64) -> RoadSample {
        let s = t.max(0.0) / self.dt_grid;
        // f64::max(NaN, 0) is 0: test t itself for NaN (an infinite t gives an infinite s).
        if t.is_nan() || s >= MAX_NOISE_SAMPLES - 1.0 {
            return RoadSample {
                height: f64::NAN,
                velocity: f64::NAN,
            };
        }
        let k = s as usize;
        let frac = s - k as f64;
        let (z0, z1) = self.segment(k);
        RoadSample {
            height: z0 + frac * (z1 - z0),
            velocity: (z1 - z0) / self.dt_grid,
        }
    }
}
