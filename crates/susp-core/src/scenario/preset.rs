//! The presets (named parameter sets) and the keys that name a model and its preset:
//! `[vehicle] model` and `preset`, `[controller] preset`. [`PRESET_NAMES`] joins the quarter
//! cars' [`PRESETS`] and the multi-corner models' [`BODY_PRESETS`], so a new preset is one entry
//! of its table.

use super::ScenarioError;
use super::keys::{Default, Key, choice, same};
use super::model::{MODEL_NAMES, MODELS, Model};
use super::multi_corner::BODY_PRESETS;
use super::reader::{Table, quoted};
use crate::plant::params::PRESETS;

/// `[vehicle]` keys common to all models.
pub const VEHICLE: &[Key] = &[
    choice("model", MODEL_NAMES, Default::Required, "plant model"),
    choice(
        "preset",
        PRESET_NAMES,
        Default::Optional,
        "named parameter set of the model (default: alleyne-hedrick for quarter cars, ifac-2008 for full-car, ifac-2008-half for half-car; passenger-car, passenger-car-full and passenger-car-half are a generic passenger car); any parameter below overrides it",
    ),
];

/// `[controller]` keys of the nominal model of model-based controllers (the parameter keys of
/// [`CAR_PARAMS`] and [`HYD_PARAMS`] follow them, defaulting to this preset's values, not to the
/// simulated vehicle's overrides: a perturbed plant runs against a nominal controller).
pub const NOMINAL: &[Key] = &[choice(
    "preset",
    PRESET_NAMES,
    Default::Optional,
    "preset of the controller's nominal model (default: the vehicle's preset, without its overrides)",
)];

/// Preset names: those of the quarter cars' [`PRESETS`](crate::plant::params::PRESETS) and
/// of the multi-corner models' [`BODY_PRESETS`], in byte order (the
/// order of the `preset` key's choices); two presets of one name are a build error.
pub const PRESET_NAMES: &[&str] = &{
    let mut out = [""; PRESETS.len() + BODY_PRESETS.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = if i < PRESETS.len() {
            PRESETS[i].name
        } else {
            BODY_PRESETS[i - PRESETS.len()].name
        };
        // Insertion sort: `out[..=i]` in byte order.
        let mut j = i;
        while j > 0 && before(out[j].as_bytes(), out[j - 1].as_bytes()) {
            let t = out[j];
            out[j] = out[j - 1];
            out[j - 1] = t;
            j -= 1;
        }
        i += 1;
    }
    let mut i = 1;
    while i < out.len() {
        assert!(
            !same(out[i].as_bytes(), out[i - 1].as_bytes()),
            "two presets share a name"
        );
        i += 1;
    }
    out
};

/// Whether `name` is a preset ([`PRESET_NAMES`]; `const`, for the checks of the model table).
const fn is_preset(name: &str) -> bool {
    let mut i = 0;
    while i < PRESET_NAMES.len() {
        if same(PRESET_NAMES[i].as_bytes(), name.as_bytes()) {
            return true;
        }
        i += 1;
    }
    false
}

/// Byte-wise `a < b` (`Ord` on `str` is not `const`).
const fn before(a: &[u8], b: &[u8]) -> bool {
    let mut i = 0;
    while i < a.len() && i < b.len() {
        if a[i] != b[i] {
            return a[i] < b[i];
        }
        i += 1;
    }
    a.len() < b.len()
}

// The presets named as defaults are presets of their own model (`check_preset` would refuse a
// default that is not, on every scenario that leaves `preset` out).
const _: () = {
    let mut i = 0;
    while i < MODELS.len() {
        assert!(
            is_preset(MODELS[i].default_preset),
            "a model's default preset is no preset"
        );
        i += 1;
    }
};

/// Whether `preset` is a parameter set of `model`: a body preset of its own model, or for a
/// quarter car a preset of `plant::params` (the two tables [`PRESET_NAMES`] joins).
fn preset_fits(model: Model, preset: &str) -> bool {
    match BODY_PRESETS.iter().find(|p| p.name == preset) {
        Some(p) => p.params.model() == model,
        None => !model.multi_corner(),
    }
}

/// Whether `preset` belongs to `model`; otherwise the error names the presets that do.
pub(super) fn check_preset(
    t: &Table<'_, '_>,
    model: Model,
    preset: &str,
) -> Result<(), ScenarioError> {
    if preset_fits(model, preset) {
        return Ok(());
    }
    let valid: Vec<&str> = PRESET_NAMES
        .iter()
        .copied()
        .filter(|n| preset_fits(model, n))
        .collect();
    Err(t.error(
        "preset",
        format!(
            "preset \"{preset}\" is not a parameter set of model \"{}\" (its presets: {})",
            model.name(),
            quoted(&valid)
        ),
        None,
    ))
}
