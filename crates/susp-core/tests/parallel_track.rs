//! Left and right tracks of an ISO 8608 road: the isotropic coherence against closed forms and
//! its defining integral, the parallel-track generator's limits, and the per-wheel roads of a
//! full car. (The realised coherence of simulated roads is measured against scipy in
//! `tests/python/test_tracks.py`.)

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use susp_core::engine::multi_corner::{FULL_CAR_WHEELS, corner_road};
use susp_core::road::parallel_track::{bessel_k, isotropic_coherence};
use susp_core::road::{HarmonicRoad, Iso8608, Road};
use susp_core::scenario::Scenario;

#[test]
fn bessel_k_matches_tables_and_closed_forms() {
    // Abramowitz & Stegun, Table 9.8 (K₀, K₁).
    for (nu, x, k) in [
        (0.0, 1.0, 0.421_024_438_240_708_3),
        (1.0, 0.1, 9.853_844_780_870_606),
        (1.0, 0.5, 1.656_441_120_003_301),
        (1.0, 1.0, 0.601_907_230_197_234_6),
        (1.0, 2.0, 0.139_865_881_816_522_4),
        (1.0, 5.0, 0.004_044_613_445_452_164),
    ] {
        let got = bessel_k(nu, x);
        assert!(
            (got - k).abs() < 1e-12 * k,
            "K_{nu}({x}) = {got}, table {k}"
        );
    }
    // Half-integer orders are elementary: K_½(x) = √(π/2x) e^(−x), K_3/2 = K_½ (1 + 1/x).
    for x in [0.05, 0.3, 1.0, 4.0, 20.0] {
        let half = (PI / (2.0 * x)).sqrt() * (-x).exp();
        assert!((bessel_k(0.5, x) - half).abs() < 1e-12 * half);
        let three_halves = half * (1.0 + 1.0 / x);
        assert!((bessel_k(1.5, x) - three_halves).abs() < 1e-12 * three_halves);
    }
}

/// γ(n) from its definition: ∫ cos(a u) (1 + u²)^(−(w+1)/2) du over its value at a = 0, by
/// composite Simpson on [0, U] (the tail beyond U is below 1e-7 for these w).
fn coherence_by_quadrature(w: f64, norm: f64, a: f64) -> f64 {
    let (upper, steps) = (4000.0, 2_000_000);
    let h = upper / steps as f64;
    let f = |u: f64| (a * u).cos() * (1.0 + u * u).powf(-(w + 1.0) / 2.0);
    let mut s = f(0.0) + f(upper);
    for i in 1..steps {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    2.0 * s * h / 3.0 / norm
}

#[test]
fn isotropic_coherence_is_its_defining_integral() {
    let track = 1.5;
    // ∫(1+u²)^(−3/2) du = 2 and ∫(1+u²)^(−2) du = π/2.
    for (w, norm) in [(2.0, 2.0), (3.0, FRAC_PI_2)] {
        for n in [0.005, 0.02, 0.05, 0.1, 0.3] {
            let a = TAU * n * track;
            let truth = coherence_by_quadrature(w, norm, a);
            let got = isotropic_coherence(w, track, n);
            assert!(
                (got - truth).abs() < 2e-6,
                "w = {w}, n = {n}: γ = {got}, quadrature {truth}"
            );
        }
    }
    // w = 2: γ = a K₁(a); long waves are coherent, short ones are not.
    let a = TAU * 0.1 * 3.0;
    assert!((isotropic_coherence(2.0, 3.0, 0.1) - a * bessel_k(1.0, a)).abs() < 1e-15);
    assert!(isotropic_coherence(2.0, 3.0, 1e-4) > 0.999);
    assert!(isotropic_coherence(2.0, 3.0, 2.0) < 1e-15);
    assert_eq!(isotropic_coherence(2.0, 3.0, 0.0), 1.0);
}

const ISO: Iso8608 = Iso8608 {
    gd_n0: 256e-6,
    waviness: 2.0,
    n1: 0.011,
    n2: 2.83,
    speed: 20.0,
};

#[test]
fn parallel_track_limits_are_the_same_and_an_independent_profile() {
    let mut left = HarmonicRoad::<64>::new(&ISO, 7);
    let mut same = HarmonicRoad::<64>::parallel(&ISO, 7, |_| 1.0);
    let mut other = HarmonicRoad::<64>::parallel(&ISO, 7, |_| 0.0);
    let (mut num, mut den_l, mut den_r) = (0.0, 0.0, 0.0);
    for i in 0..20_000 {
        let t = i as f64 * 0.01;
        let (l, s, o) = (left.sample(t), same.sample(t), other.sample(t));
        assert!(
            (l.height - s.height).abs() < 1e-12,
            "γ = 1 is the same track"
        );
        assert!((l.velocity - s.velocity).abs() < 1e-10);
        num += l.height * o.height;
        den_l += l.height * l.height;
        den_r += o.height * o.height;
    }
    // γ = 0 keeps every line's amplitude (same variance) with unrelated phases.
    assert!(
        (den_r / den_l - 1.0).abs() < 0.5,
        "variance ratio {}",
        den_r / den_l
    );
    assert!((num / (den_l * den_r).sqrt()).abs() < 0.5);
    assert!(
        (0..64).any(|i| {
            let t = i as f64;
            (left.sample(t).height - other.sample(t).height).abs() > 1e-3
        }),
        "independent track equals the left one"
    );
}

fn full_car_road(tracks: &str) -> Scenario {
    let text = format!(
        r#"
        name = "t"
        [sim]
        duration = 2.0
        dt = 1e-3
        [vehicle]
        model = "full-car"
        [road]
        kind = "iso8608"
        class = "C"
        speed = 20.0
        seed = 3
        tracks = "{tracks}"
        "#
    );
    Scenario::parse(&text, None).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn full_car_wheels_see_their_track_and_the_rear_the_delayed_front() {
    let p = susp_core::plant::full_car::IFAC_2008;
    let delay = (p.a + p.b) / 20.0;
    for tracks in ["identical", "independent", "isotropic"] {
        let scn = full_car_road(tracks);
        let mut road = corner_road(&scn.road, FULL_CAR_WHEELS, p.a + p.b, p.c + p.d);
        let mut ahead = corner_road(&scn.road, FULL_CAR_WHEELS, p.a + p.b, p.c + p.d);
        let mut differ = false;
        for i in 0..1000 {
            let t = 0.5 + i as f64 * 1e-3;
            let w = road(t);
            let earlier = ahead(t - delay);
            // Rear-left follows front-left, rear-right follows front-right.
            assert_eq!(w[2], earlier[0], "{tracks}");
            assert_eq!(w[3], earlier[1], "{tracks}");
            differ |= w[0] != w[1];
        }
        assert_eq!(differ, tracks != "identical", "{tracks}");
    }
}

#[test]
fn track_keys_are_checked() {
    let bad = |road: &str, model: &str| {
        Scenario::parse(
            &format!(
                "name = \"t\"\n[sim]\nduration = 1.0\ndt = 1e-3\n[vehicle]\nmodel = \"{model}\"\n[road]\nkind = \"iso8608\"\nclass = \"C\"\nspeed = 20.0\n{road}\n"
            ),
            Some("tracks.toml"),
        )
        .unwrap_err()
        .to_string()
    };
    let e = bad("tracks = \"isotropic\"", "half-car");
    assert!(
        e.contains("tracks.toml") && e.contains("tracks") && e.contains("full-car"),
        "{e}"
    );
    let e = bad("tracks = \"independent\"", "quarter-car");
    assert!(e.contains("tracks"), "{e}");
    let e = bad(
        "tracks = \"isotropic\"\nmethod = \"filtered-noise\"",
        "full-car",
    );
    assert!(e.contains("harmonic"), "{e}");
    let e = bad("tracks = \"coherent\"", "full-car");
    assert!(e.contains("isotropic"), "{e}");
}
