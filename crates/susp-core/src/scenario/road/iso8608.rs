//! `[road] kind = "iso8608"`: a random road of the ISO 8608 PSD G_d(n) = G_d(n0) (n/n0)^−w,
//! by a harmonic sum or filtered white noise ([`crate::road::iso8608`]), with the left and right
//! tracks of a full car identical, independent or isotropically coherent.

use super::{RoadKind, RoadSpec};
use crate::road::iso8608::{ClassLevel, Iso8608, RoadClass};
use crate::scenario::keys::{Default, Key, choice, int, key, pos, real};
use crate::scenario::reader::{Table, quoted};
use crate::scenario::{ScenarioError, Vehicle};

/// The road kind.
pub(super) const KIND: RoadKind = RoadKind {
    name: "iso8608",
    doc: "random road with the ISO 8608 PSD G_d(n) = G_d(n0) (n/n0)^−w",
    keys: KEYS,
    parse,
};

/// ISO 8608 classes.
pub const CLASSES: &[&str] = &["A", "B", "C", "D", "E", "F", "G", "H"];

/// `[road] kind = "iso8608"`.
pub const KEYS: &[Key] = &[
    choice(
        "class",
        CLASSES,
        Default::Optional,
        "ISO 8608 class (or give gd_n0)",
    ),
    choice(
        "class_level",
        &["lower", "mean", "upper"],
        Default::Str("mean"),
        "G_d(n0) at the class's lower limit, geometric mean or upper limit",
    ),
    pos(
        "gd_n0",
        "m^3",
        1.0,
        Default::Optional,
        "explicit G_d(n0) at n0 = 0.1 cycles/m",
    ),
    pos("speed", "m/s", 200.0, Default::Required, "vehicle speed"),
    real(
        "waviness",
        "",
        0.5,
        4.0,
        Default::Real(2.0),
        "PSD exponent w",
    ),
    pos(
        "n_min",
        "cycles/m",
        10.0,
        Default::Real(0.011),
        "lower spatial-frequency band limit n1",
    ),
    pos(
        "n_max",
        "cycles/m",
        100.0,
        Default::Real(2.83),
        "upper spatial-frequency band limit n2",
    ),
    choice(
        "method",
        &["harmonic", "filtered-noise"],
        Default::Str("harmonic"),
        "sum of seeded cosines, or white noise through a first-order filter (w = 2)",
    ),
    int(
        "seed",
        "",
        0,
        i64::MAX,
        Default::Int(0),
        "random seed (phases or noise)",
    ),
    pos(
        "dx",
        "m",
        10.0,
        Default::Real(0.02),
        "filtered-noise spatial grid (at most 1e9 grid values over the run, 1000 per step)",
    ),
    choice(
        "tracks",
        TRACKS,
        Default::Str("identical"),
        "left and right tracks of a full car: the same profile, independent profiles, or the isotropic coherence γ(n) for the track width c + d (harmonic method)",
    ),
];

/// `[road] tracks` of an ISO 8608 road.
pub const TRACKS: &[&str] = &["identical", "independent", "isotropic"];

/// How an ISO 8608 profile is generated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IsoMethod {
    /// Sum of seeded cosines.
    Harmonic,
    /// Shaped white noise (w = 2).
    FilteredNoise,
}

/// The right wheel track of a full car on an ISO 8608 road, relative to the left one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tracks {
    /// The same profile (full coherence).
    Identical,
    /// An independent profile of the same PSD (ChaCha8 stream 1 of the seed).
    Independent,
    /// Correlated by the isotropic coherence γ(n) for the track width
    /// ([`crate::road::parallel_track`]).
    Isotropic,
}

fn parse(t: &mut Table<'_, '_>, _: &Vehicle) -> Result<RoadSpec, ScenarioError> {
    let class = t.choice(key!(KEYS, "class"))?;
    let level = match t.choice(key!(KEYS, "class_level"))?.unwrap_or("mean") {
        "lower" => ClassLevel::Lower,
        "upper" => ClassLevel::Upper,
        _ => ClassLevel::Mean,
    };
    let explicit = t.real(key!(KEYS, "gd_n0"), None)?;
    let gd_n0 = match (class, explicit) {
        (Some(c), None) => {
            let v = RoadClass::from_letter(c)
                .expect("CLASSES lists A..H")
                .gd_n0(level);
            t.out.insert("gd_n0".into(), toml::Value::Float(v));
            v
        }
        (None, Some(g)) => g,
        // The resolved scenario records the class's G_d(n0) next to the class; reading it back
        // must give the same road, so a pair that agrees is accepted.
        (Some(c), Some(g)) => {
            let v = RoadClass::from_letter(c)
                .expect("CLASSES lists A..H")
                .gd_n0(level);
            if (g - v).abs() > 1e-9 * v {
                return Err(t.error(
                    "gd_n0",
                    format!(
                        "give either `class` or `gd_n0`, not both (class \"{c}\" means gd_n0 = {v:e} m^3)"
                    ),
                    None,
                ));
            }
            v
        }
        (None, None) => {
            return Err(t.error(
                "class",
                format!(
                    "an ISO 8608 road needs `class` (one of {}) or `gd_n0` (m^3)",
                    quoted(CLASSES)
                ),
                None,
            ));
        }
    };
    let speed = t.real_req(key!(KEYS, "speed"))?;
    let waviness = t.real_req(key!(KEYS, "waviness"))?;
    let n1 = t.real_req(key!(KEYS, "n_min"))?;
    let n2 = t.real_req(key!(KEYS, "n_max"))?;
    if n1 >= n2 {
        return Err(t.error(
            "n_max",
            format!("n_max = {n2} cycles/m must exceed n_min = {n1} cycles/m"),
            None,
        ));
    }
    let method = match t.choice(key!(KEYS, "method"))?.unwrap_or("harmonic") {
        "filtered-noise" => IsoMethod::FilteredNoise,
        _ => IsoMethod::Harmonic,
    };
    let seed = t.int(key!(KEYS, "seed"))?.unwrap_or(0) as u64;
    let dx = t.real_req(key!(KEYS, "dx"))?;
    let tracks = match t.choice(key!(KEYS, "tracks"))?.unwrap_or("identical") {
        "independent" => Tracks::Independent,
        "isotropic" => Tracks::Isotropic,
        _ => Tracks::Identical,
    };
    if method == IsoMethod::FilteredNoise && tracks == Tracks::Isotropic {
        return Err(t.error(
            "tracks",
            "tracks = \"isotropic\" needs method = \"harmonic\": the coherence is imposed line by line".into(),
            Some("use method = \"harmonic\", or tracks = \"independent\"".into()),
        ));
    }
    if method == IsoMethod::FilteredNoise && (waviness - 2.0).abs() > 1e-12 {
        return Err(t.error(
            "waviness",
            format!("method \"filtered-noise\" realises waviness w = 2 only (got {waviness})"),
            Some("use method = \"harmonic\" for other waviness values".into()),
        ));
    }
    Ok(RoadSpec::Iso8608 {
        spec: Iso8608 {
            gd_n0,
            waviness,
            n1,
            n2,
            speed,
        },
        method,
        seed,
        dx,
        tracks,
    })
}
