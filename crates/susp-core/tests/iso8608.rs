//! ISO 8608 random roads against the standard's PSD: Welch estimates of octave-band power,
//! variances, class values, determinism and velocity consistency.

use susp_core::road::iso8608::{
    ClassLevel, FilteredNoiseRoad, HarmonicRoad, Iso8608, N0, RoadClass,
};
use susp_core::road::{HarmonicSpline, Road};

const SPEED: f64 = 20.0;
const N1: f64 = 0.011;
const N2: f64 = 2.83;

fn class_c() -> Iso8608 {
    Iso8608 {
        gd_n0: RoadClass::C.gd_n0(ClassLevel::Mean),
        waviness: 2.0,
        n1: N1,
        n2: N2,
        speed: SPEED,
    }
}

/// ∫_a^b G_d(n0) (n/n0)^(−2) dn written out: G_d(n0) n0² (1/a − 1/b).
fn iso_band(gd: f64, a: f64, b: f64) -> f64 {
    gd * N0 * N0 * (1.0 / a - 1.0 / b)
}

/// ∫_a^b G_d(n0) n0² / (n² + n1²) dn = G_d(n0) n0² / n1 (atan(b/n1) − atan(a/n1)): the spectrum
/// of the first-order shaping filter.
fn filter_band(gd: f64, a: f64, b: f64) -> f64 {
    gd * N0 * N0 / N1 * ((b / N1).atan() - (a / N1).atan())
}

/// In-place iterative radix-2 FFT (decimation in time), forward (e^{−i…}).
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    assert!(n.is_power_of_two() && im.len() == n);
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let ang = -core::f64::consts::TAU / len as f64;
        for k in 0..half {
            // Twiddles computed directly (not by recurrence) to keep round-off at 1 ulp.
            let (s, c) = (ang * k as f64).sin_cos();
            let mut start = 0;
            while start < n {
                let (a, b) = (start + k, start + k + half);
                let tr = re[b] * c - im[b] * s;
                let ti = re[b] * s + im[b] * c;
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
                start += len;
            }
        }
        len <<= 1;
    }
}

/// Welch one-sided PSD (Hann window, 50 % overlap) of `x` sampled at `fs`; returns (psd, df).
fn welch(x: &[f64], fs: f64, nseg: usize) -> (Vec<f64>, f64) {
    let w: Vec<f64> = (0..nseg)
        .map(|i| 0.5 - 0.5 * (core::f64::consts::TAU * i as f64 / nseg as f64).cos())
        .collect();
    let u: f64 = w.iter().map(|v| v * v).sum();
    let mut psd = vec![0.0; nseg / 2 + 1];
    let mut count = 0;
    let mut start = 0;
    while start + nseg <= x.len() {
        let mut re: Vec<f64> = x[start..start + nseg]
            .iter()
            .zip(&w)
            .map(|(a, b)| a * b)
            .collect();
        let mut im = vec![0.0; nseg];
        fft(&mut re, &mut im);
        for (k, p) in psd.iter_mut().enumerate() {
            let mag2 = re[k] * re[k] + im[k] * im[k];
            let one_sided = if k == 0 || k == nseg / 2 { 1.0 } else { 2.0 };
            *p += one_sided * mag2 / (fs * u);
        }
        count += 1;
        start += nseg / 2;
    }
    assert!(count > 0);
    for p in &mut psd {
        *p /= count as f64;
    }
    (psd, fs / nseg as f64)
}

/// Σ PSD df over bins whose centre lies in [f_lo, f_hi).
fn band(psd: &[f64], df: f64, f_lo: f64, f_hi: f64) -> f64 {
    psd.iter()
        .enumerate()
        .filter(|(k, _)| (*k as f64 * df) >= f_lo && (*k as f64 * df) < f_hi)
        .map(|(_, p)| p * df)
        .sum()
}

/// The octave bands n1·2^i, the last one closed at n2.
fn octaves() -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    let mut a = N1;
    while a * 2.0 < N2 * 0.999 {
        let b = if a * 4.0 > N2 { N2 } else { a * 2.0 };
        v.push((a, b));
        a = b;
    }
    assert_eq!(v.last().unwrap().1, N2);
    v
}

#[test]
fn fft_matches_direct_dft() {
    let n = 64;
    let x: Vec<f64> = (0..n)
        .map(|i| ((i * 7 % 13) as f64 - 6.0) * 0.3 + (i as f64 * 0.4).sin())
        .collect();
    let (mut re, mut im) = (x.clone(), vec![0.0; n]);
    fft(&mut re, &mut im);
    for k in 0..n {
        let (mut sr, mut si) = (0.0, 0.0);
        for (i, v) in x.iter().enumerate() {
            let a = -core::f64::consts::TAU * (k * i) as f64 / n as f64;
            sr += v * a.cos();
            si += v * a.sin();
        }
        assert!(
            (re[k] - sr).abs() < 1e-10 && (im[k] - si).abs() < 1e-10,
            "bin {k}"
        );
    }
    // Welch of a unit-amplitude sine: band power 0.5 (Parseval with the Hann normalisation).
    let fs = 100.0;
    let s: Vec<f64> = (0..8192)
        .map(|i| (core::f64::consts::TAU * 7.3 * i as f64 / fs).sin())
        .collect();
    let (psd, df) = welch(&s, fs, 1024);
    let p = band(&psd, df, 6.0, 9.0);
    assert!((p - 0.5).abs() < 1e-3, "sine power {p}");
}

#[test]
fn harmonic_road_octave_band_power_matches_iso_psd() {
    let spec = class_c();
    let road_gen = HarmonicRoad::<256>::new(&spec, 7);
    // Top line ≈ 2.82 cycles/m × 20 m/s = 56 Hz < Nyquist 64 Hz.
    let fs = 128.0;
    // Adjacent low lines are 0.005 Hz apart (beat period ≈ 200 s), so segments must be much
    // longer than that for the periodogram to separate them: 512 s, Δf = 0.002 Hz.
    let nseg = 65_536;
    let n = nseg * 2; // 3 segments at 50 % overlap
    let x: Vec<f64> = (0..n)
        .map(|i| road_gen.eval(i as f64 / fs).height)
        .collect();
    octave_powers_match(&spec, &x, fs, nseg, "harmonic");
    // The engine's generator, the spline of the same sum, has the same statistics.
    let mut spline = HarmonicSpline::<256>::new(&spec, 7);
    let y: Vec<f64> = (0..n)
        .map(|i| spline.sample(i as f64 / fs).height)
        .collect();
    octave_powers_match(&spec, &y, fs, nseg, "harmonic spline");
}

/// Welch's per-octave band powers of `x` (sampled at `fs`) against ∫ G_d dn, within 15 %, and
/// the total within 2 %.
fn octave_powers_match(spec: &Iso8608, x: &[f64], fs: f64, nseg: usize, what: &str) {
    let (psd, df) = welch(x, fs, nseg);
    let gd = spec.gd_n0;
    let mut worst = 0.0f64;
    for (a, b) in octaves() {
        let est = band(&psd, df, a * SPEED, b * SPEED);
        let truth = iso_band(gd, a, b);
        let rel = est / truth - 1.0;
        eprintln!(
            "{what}: band [{a:.4}, {b:.4}] c/m: Welch {est:.4e} m², ∫G_d dn {truth:.4e} m², {:+.2} %",
            100.0 * rel
        );
        worst = worst.max(rel.abs());
        assert!(rel.abs() < 0.15, "band [{a}, {b}]: {est} vs {truth}");
    }
    eprintln!("{what}: worst octave deviation {:.2} %", 100.0 * worst);
    // The total across the band: ∫_{n1}^{n2} G_d dn, also against the crate's own formula.
    let total = band(&psd, df, N1 * SPEED * 0.9, N2 * SPEED * 1.02);
    let sigma2 = iso_band(gd, N1, N2);
    assert!((spec.variance() / sigma2 - 1.0).abs() < 1e-12);
    assert!(
        (total / sigma2 - 1.0).abs() < 0.02,
        "total band power {total} vs {sigma2}"
    );
}

#[test]
fn harmonic_road_variance() {
    let spec = class_c();
    let sigma2 = iso_band(spec.gd_n0, N1, N2);
    // The lowest lines beat with periods of ~200 s: average over 8000 s (the
    // sample variance of a sum of cosines does not need the Nyquist rate).
    // 128 lines at 5 Hz over 8000 s.
    for seed in [1u64, 2] {
        let r = HarmonicRoad::<128>::new(&spec, seed);
        let n = 40_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let z = r.eval(i as f64 * 0.2 + 0.0123).height;
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        eprintln!(
            "harmonic seed {seed}: variance {var:.4e} m² vs G_d(n0) n0² (1/n1 − 1/n2) = {sigma2:.4e} ({:+.2} %)",
            100.0 * (var / sigma2 - 1.0)
        );
        assert!((var / sigma2 - 1.0).abs() < 0.03);
    }
}

#[test]
fn filtered_noise_octave_band_power_and_variance() {
    let spec = class_c();
    let gd = spec.gd_n0;
    // Sample at the generator's grid (dx = 5 cm → 400 Hz at 20 m/s), so there is no
    // interpolation smoothing; aliasing from above 10 cycles/m adds ≤ 4 % at 2.83 cycles/m.
    let dx = 0.05;
    let fs = SPEED / dx;
    let mut road = FilteredNoiseRoad::new(&spec, dx, 11);
    let nseg = 32_768; // 82 s, 18 bins in the lowest octave
    let n = nseg * 16; // 31 half-overlapping segments
    let x: Vec<f64> = (0..n).map(|i| road.sample(i as f64 / fs).height).collect();
    let (psd, df) = welch(&x, fs, nseg);
    for (a, b) in octaves() {
        let est = band(&psd, df, a * SPEED, b * SPEED);
        let truth = filter_band(gd, a, b);
        let iso = iso_band(gd, a, b);
        let rel = est / truth - 1.0;
        eprintln!(
            "filtered: band [{a:.4}, {b:.4}] c/m: Welch {est:.4e}, shaping filter {truth:.4e} ({:+.2} %), ∫G_d dn {iso:.4e} (filter/ISO {:.3})",
            100.0 * rel,
            truth / iso
        );
        assert!(rel.abs() < 0.15, "band [{a}, {b}]: {est} vs {truth}");
        // Above 2 n1 the shaping filter is the ISO PSD within 25 %; at 4 n1 within 6 %.
        if a >= 4.0 * N1 {
            assert!(
                (est / iso - 1.0).abs() < 0.15,
                "band [{a}, {b}] vs ISO: {est} vs {iso}"
            );
        }
    }
    // Variance π G_d(n0) n0² / (2 n1): a long, coarse run (correlation length 1/(2π n1) ≈ 14.5 m,
    // 1e6 grid points of 0.5 m ≈ 34 000 correlation lengths; estimator σ ≈ 0.8 %).
    let dx = 0.5;
    let mut road = FilteredNoiseRoad::new(&spec, dx, 12);
    let sigma2 = core::f64::consts::PI * gd * N0 * N0 / (2.0 * N1);
    assert!((road.variance() / sigma2 - 1.0).abs() < 1e-12);
    let n = 1_000_000;
    let (mut s1, mut s2) = (0.0, 0.0);
    for i in 0..n {
        let z = road.sample(i as f64 * dx / SPEED).height;
        s1 += z;
        s2 += z * z;
    }
    let mean = s1 / n as f64;
    let var = s2 / n as f64 - mean * mean;
    eprintln!(
        "filtered: variance {var:.4e} m² vs π G_d(n0) n0²/(2 n1) = {sigma2:.4e} ({:+.2} %)",
        100.0 * (var / sigma2 - 1.0)
    );
    assert!((var / sigma2 - 1.0).abs() < 0.05);
}

#[test]
fn class_values_follow_iso_8608() {
    let letters = ["A", "B", "C", "D", "E", "F", "G", "H"];
    for (i, c) in RoadClass::ALL.iter().enumerate() {
        let mean = 16e-6 * 4f64.powi(i as i32);
        assert!(
            (c.gd_n0(ClassLevel::Mean) / mean - 1.0).abs() < 1e-12,
            "{c:?}"
        );
        assert!((c.gd_n0(ClassLevel::Lower) / (mean / 2.0) - 1.0).abs() < 1e-12);
        assert!((c.gd_n0(ClassLevel::Upper) / (mean * 2.0) - 1.0).abs() < 1e-12);
        assert_eq!(RoadClass::from_letter(letters[i]), Some(*c));
    }
    // Spot values from the standard's table (geometric means, 1e-6 m³): A 16, C 256, H 262 144.
    assert!((RoadClass::A.gd_n0(ClassLevel::Mean) - 16e-6).abs() < 1e-18);
    assert!((RoadClass::C.gd_n0(ClassLevel::Mean) - 256e-6).abs() < 1e-18);
    assert!((RoadClass::H.gd_n0(ClassLevel::Mean) - 262_144e-6).abs() < 1e-15);
    // Class limits touch: the upper limit of one class is the lower limit of the next.
    for w in RoadClass::ALL.windows(2) {
        assert!(
            (w[0].gd_n0(ClassLevel::Upper) / w[1].gd_n0(ClassLevel::Lower) - 1.0).abs() < 1e-12
        );
    }
    assert_eq!(RoadClass::from_letter("I"), None);
    assert_eq!(RoadClass::from_letter("c"), None);
    let spec = class_c();
    assert!((spec.psd(N0) - 256e-6).abs() < 1e-18);
    assert!((spec.psd(1.0) - 256e-6 * 0.01).abs() < 1e-18);
}

#[test]
fn seeds_are_deterministic() {
    let spec = class_c();
    let sample_h = |seed: u64| {
        let mut r = HarmonicRoad::<64>::new(&spec, seed);
        (0..2000)
            .map(|i| r.sample(i as f64 * 0.01))
            .collect::<Vec<_>>()
    };
    let sample_f = |seed: u64| {
        let mut r = FilteredNoiseRoad::new(&spec, 0.05, seed);
        (0..2000)
            .map(|i| r.sample(i as f64 * 0.0013))
            .collect::<Vec<_>>()
    };
    for (a, b, c) in [
        (sample_h(5), sample_h(5), sample_h(6)),
        (sample_f(5), sample_f(5), sample_f(6)),
    ] {
        for (p, q) in a.iter().zip(&b) {
            assert_eq!(p.height.to_bits(), q.height.to_bits());
            assert_eq!(p.velocity.to_bits(), q.velocity.to_bits());
        }
        let differing = a
            .iter()
            .zip(&c)
            .filter(|(p, q)| p.height != q.height)
            .count();
        assert!(
            differing > 1990,
            "different seeds must give different profiles ({differing} differ)"
        );
    }
}

#[test]
fn sample_order_does_not_matter() {
    let spec = class_c();
    // Filtered noise: going far forward, then back past the kept window, replays the same values.
    let mut fresh = FilteredNoiseRoad::new(&spec, 0.05, 3);
    let want: Vec<_> = [0.5, 1.0, 1.7].iter().map(|&t| fresh.sample(t)).collect();
    let mut r = FilteredNoiseRoad::new(&spec, 0.05, 3);
    let _ = r.sample(30.0);
    for (t, w) in [0.5, 1.0, 1.7].iter().zip(&want) {
        assert_eq!(r.sample(*t), *w, "t = {t}");
    }
    // A step back by one RK4 sub-step (inside the window) also matches.
    let _ = r.sample(2.0);
    let mut fresh = FilteredNoiseRoad::new(&spec, 0.05, 3);
    assert_eq!(r.sample(1.9995), fresh.sample(1.9995));
    // Harmonic: the two-slot cache never returns a stale value.
    let mut h = HarmonicRoad::<32>::new(&spec, 9);
    for &t in &[0.0, 0.5, 0.5, 0.25, 0.0, 0.5, 1.0, 0.25] {
        assert_eq!(h.sample(t), h.eval(t), "t = {t}");
    }
}

#[test]
fn velocity_is_the_derivative_of_height() {
    let spec = class_c();
    let h = HarmonicRoad::<256>::new(&spec, 4);
    let dt = 1e-6;
    let mut vrms = 0.0;
    let mut worst = 0.0f64;
    for i in 0..500 {
        let t = 0.37 + i as f64 * 0.0213;
        let num = (h.eval(t + dt).height - h.eval(t - dt).height) / (2.0 * dt);
        let v = h.eval(t).velocity;
        vrms += v * v;
        worst = worst.max((num - v).abs());
    }
    let vrms = (vrms / 500.0).sqrt();
    assert!(vrms > 0.01);
    assert!(
        worst < 1e-6 * vrms.max(1.0),
        "harmonic: |central difference − velocity| up to {worst}"
    );

    // Filtered noise: linear between grid points, so the velocity is the exact slope of the
    // segment containing t.
    let dx = 0.05;
    let dtg = dx / SPEED;
    let mut r = FilteredNoiseRoad::new(&spec, dx, 8);
    for k in 0..400 {
        let t0 = k as f64 * dtg;
        let (ta, tb) = (t0 + 0.2 * dtg, t0 + 0.7 * dtg);
        let (a, b) = (r.sample(ta), r.sample(tb));
        let slope = (b.height - a.height) / (tb - ta);
        assert!(
            (a.velocity - slope).abs() < 1e-7 * slope.abs().max(1e-3),
            "k = {k}: {} vs {slope}",
            a.velocity
        );
        assert_eq!(a.velocity, b.velocity);
    }
    // And it integrates back: Σ v dt over grid segments = z(T) − z(0).
    let mut r = FilteredNoiseRoad::new(&spec, dx, 8);
    let z0 = r.sample(0.0).height;
    let mut integral = 0.0;
    for k in 0..1000 {
        integral += r.sample((k as f64 + 0.5) * dtg).velocity * dtg;
    }
    let z1 = r.sample(1000.0 * dtg + 1e-12).height;
    assert!(
        (integral - (z1 - z0)).abs() < 1e-9,
        "∫v dt = {integral}, Δz = {}",
        z1 - z0
    );
}
