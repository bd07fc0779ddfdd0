//! The scenario schema as data: every key of every table, with its unit, range, default and
//! meaning. The parser reads through these descriptions and `susp list` prints them, so the
//! documentation cannot drift from what is accepted.

/// Type and allowed values of a key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A finite real number in [min, max]; `min_open` excludes min itself.
    Real {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
        /// Whether min is excluded.
        min_open: bool,
    },
    /// An integer in [min, max].
    Int {
        /// Lower bound.
        min: i64,
        /// Upper bound.
        max: i64,
    },
    /// One of the listed strings.
    Choice(&'static [&'static str]),
    /// Free text.
    Text,
    /// A pair [a, b] of reals with a < b.
    Pair,
    /// true or false.
    Bool,
}

/// Default of a key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Default {
    /// The key must be given.
    Required,
    /// Optional, no value when absent.
    Optional,
    /// This real number.
    Real(f64),
    /// This integer.
    Int(i64),
    /// This string.
    Str(&'static str),
    /// This boolean.
    Bool(bool),
    /// Taken from the vehicle preset.
    Preset,
}

/// One scenario key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// Name in the TOML table.
    pub name: &'static str,
    /// SI unit ("" when dimensionless).
    pub unit: &'static str,
    /// Type and range.
    pub kind: Kind,
    /// Default.
    pub default: Default,
    /// Meaning.
    pub doc: &'static str,
}

const fn real(
    name: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
    default: Default,
    doc: &'static str,
) -> Key {
    Key {
        name,
        unit,
        kind: Kind::Real {
            min,
            max,
            min_open: false,
        },
        default,
        doc,
    }
}
const fn pos(
    name: &'static str,
    unit: &'static str,
    max: f64,
    default: Default,
    doc: &'static str,
) -> Key {
    Key {
        name,
        unit,
        kind: Kind::Real {
            min: 0.0,
            max,
            min_open: true,
        },
        default,
        doc,
    }
}
const fn choice(
    name: &'static str,
    options: &'static [&'static str],
    default: Default,
    doc: &'static str,
) -> Key {
    Key {
        name,
        unit: "",
        kind: Kind::Choice(options),
        default,
        doc,
    }
}

/// Top-level keys.
pub const TOP: &[Key] = &[
    Key {
        name: "name",
        unit: "",
        kind: Kind::Text,
        default: Default::Required,
        doc: "scenario name (log file stem, table column)",
    },
    Key {
        name: "description",
        unit: "",
        kind: Kind::Text,
        default: Default::Str(""),
        doc: "free text",
    },
];

/// The tables a scenario may contain.
pub const TABLES: &[&str] = &["sim", "vehicle", "road", "controller", "limits", "metrics"];

/// Integration methods.
pub const METHODS: &[&str] = &["rk4", "dopri5"];

/// `[sim]`.
pub const SIM: &[Key] = &[
    pos("duration", "s", 1e6, Default::Required, "simulated time"),
    pos(
        "dt",
        "s",
        1.0,
        Default::Real(1e-3),
        "RK4 step; for dopri5 the metric and control sample grid",
    ),
    choice(
        "method",
        METHODS,
        Default::Str("rk4"),
        "integrator: fixed-step rk4 or adaptive dopri5",
    ),
    pos(
        "rtol",
        "",
        0.1,
        Default::Real(1e-6),
        "dopri5 relative tolerance",
    ),
    pos(
        "atol",
        "state unit",
        1.0,
        Default::Real(1e-9),
        "dopri5 absolute tolerance",
    ),
    pos(
        "log_rate",
        "Hz",
        1e7,
        Default::Real(100.0),
        "rate of /plant, /road and /control messages (1/dt must be a multiple)",
    ),
];

/// Plant models.
pub const MODELS: &[(&str, &str)] = &[
    (
        "quarter-car",
        "linear 2-DOF quarter car, ideal actuator force between body and wheel (input: force, N)",
    ),
    (
        "quarter-car-hydraulic",
        "quarter car with the 6-state electro-hydraulic actuator (input: valve command, m)",
    ),
];

/// Model names.
pub const MODEL_NAMES: &[&str] = &["quarter-car", "quarter-car-hydraulic"];
/// Preset names.
pub const PRESET_NAMES: &[&str] = &["alleyne-hedrick", "hashemipour-2014"];

/// `[vehicle]` keys common to all models.
pub const VEHICLE: &[Key] = &[
    choice("model", MODEL_NAMES, Default::Required, "plant model"),
    choice(
        "preset",
        PRESET_NAMES,
        Default::Str("alleyne-hedrick"),
        "named parameter set; any parameter below overrides it",
    ),
];

/// Mechanical parameters (every quarter-car model).
pub const CAR_PARAMS: &[Key] = &[
    pos(
        "ms",
        "kg",
        1e5,
        Default::Preset,
        "sprung (quarter body) mass m_s",
    ),
    pos(
        "mu",
        "kg",
        1e4,
        Default::Preset,
        "unsprung (wheel) mass m_u",
    ),
    pos(
        "ks",
        "N/m",
        1e8,
        Default::Preset,
        "suspension stiffness k_s",
    ),
    real(
        "bs",
        "N s/m",
        0.0,
        1e7,
        Default::Preset,
        "suspension damping b_s",
    ),
    pos("kt", "N/m", 1e9, Default::Preset, "tyre stiffness k_t"),
    real("bt", "N s/m", 0.0, 1e7, Default::Preset, "tyre damping b_t"),
];

/// Hydraulic actuator parameters (quarter-car-hydraulic).
pub const HYD_PARAMS: &[Key] = &[
    pos("area", "m^2", 1.0, Default::Preset, "piston area A"),
    pos("ps", "Pa", 1e9, Default::Preset, "supply pressure P_s"),
    pos("alpha", "N/m^5", 1e20, Default::Preset, "α = 4 β_e / V_t"),
    real(
        "beta",
        "1/s",
        0.0,
        1e6,
        Default::Preset,
        "leakage coefficient β = α C_tp",
    ),
    pos(
        "gamma",
        "N/(m^2.5 kg^0.5)",
        1e15,
        Default::Preset,
        "orifice coefficient γ = α C_d w √(1/ρ)",
    ),
    pos("tau", "s", 10.0, Default::Preset, "spool time constant τ"),
];

/// Road kinds.
pub const ROAD_KINDS: &[&str] = &["flat", "sine", "bump", "iso8608"];

/// `[road]` kind key.
pub const ROAD: &[Key] = &[choice(
    "kind",
    ROAD_KINDS,
    Default::Required,
    "road profile",
)];
/// `[road] kind = "sine"`.
pub const ROAD_SINE: &[Key] = &[
    real(
        "amplitude",
        "m",
        0.0,
        1.0,
        Default::Required,
        "sine amplitude (z_r = a sin 2πf(t − start))",
    ),
    pos("frequency", "Hz", 1e3, Default::Required, "frequency"),
    real(
        "start",
        "s",
        0.0,
        1e6,
        Default::Real(0.0),
        "start time (flat before)",
    ),
];
/// `[road] kind = "bump"`.
pub const ROAD_BUMP: &[Key] = &[
    real(
        "height",
        "m",
        -1.0,
        1.0,
        Default::Required,
        "peak height of the 1 − cos bump",
    ),
    pos(
        "duration",
        "s",
        1e3,
        Default::Optional,
        "time over the bump (or give length and speed)",
    ),
    pos(
        "length",
        "m",
        1e3,
        Default::Optional,
        "bump length along the road (with speed)",
    ),
    pos(
        "speed",
        "m/s",
        200.0,
        Default::Optional,
        "vehicle speed (with length)",
    ),
    real(
        "start",
        "s",
        0.0,
        1e6,
        Default::Real(0.0),
        "time the wheel reaches the bump",
    ),
];
/// ISO 8608 classes.
pub const CLASSES: &[&str] = &["A", "B", "C", "D", "E", "F", "G", "H"];
/// `[road] kind = "iso8608"`.
pub const ROAD_ISO: &[Key] = &[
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
    Key {
        name: "seed",
        unit: "",
        kind: Kind::Int {
            min: 0,
            max: i64::MAX,
        },
        default: Default::Int(0),
        doc: "random seed (phases or noise)",
    },
    pos(
        "dx",
        "m",
        10.0,
        Default::Real(0.02),
        "filtered-noise spatial grid",
    ),
];

/// A controller kind: its name, meaning, the models it drives, its own keys, and whether it
/// carries a nominal model (the `preset` and parameter keys of `[controller]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerInfo {
    /// `kind = "…"`.
    pub name: &'static str,
    /// What the law does.
    pub doc: &'static str,
    /// Models it can drive.
    pub models: &'static [&'static str],
    /// Its keys (besides `kind` and `rate`).
    pub keys: &'static [Key],
    /// Whether it uses a nominal plant model, set apart from the simulated plant's parameters.
    pub nominal: bool,
}

/// Every controller kind, in the order `susp list` shows them.
pub const CONTROLLERS: &[ControllerInfo] = &[
    ControllerInfo {
        name: "passive",
        doc: "no actuator force (on the hydraulic model the actuator is removed)",
        models: MODEL_NAMES,
        keys: &[],
        nominal: false,
    },
    ControllerInfo {
        name: "skyhook",
        doc: "ideal sky-hook damper F = −c_sky z_s'",
        models: &["quarter-car"],
        keys: CTRL_SKYHOOK,
        nominal: false,
    },
    ControllerInfo {
        name: "open-loop",
        doc: "open-loop command waveform applied to every plant input",
        models: MODEL_NAMES,
        keys: CTRL_OPEN_LOOP,
        nominal: false,
    },
];

/// Controller kinds (the names of [`CONTROLLERS`], as the `kind` key's choices).
pub const CONTROLLER_KINDS: &[&str] = &["passive", "skyhook", "open-loop"];

/// `[controller]` keys of the nominal model of model-based controllers (the parameter keys of
/// [`CAR_PARAMS`] and [`HYD_PARAMS`] follow them, defaulting to this preset's values, not to the
/// simulated vehicle's overrides: a perturbed plant runs against a nominal controller).
pub const NOMINAL: &[Key] = &[choice(
    "preset",
    PRESET_NAMES,
    Default::Optional,
    "preset of the controller's nominal model (default: the vehicle's preset, without its overrides)",
)];
/// `[controller]` keys common to every kind.
pub const CONTROLLER: &[Key] = &[
    choice(
        "kind",
        CONTROLLER_KINDS,
        Default::Str("passive"),
        "control law",
    ),
    pos(
        "rate",
        "Hz",
        1e7,
        Default::Optional,
        "sample rate with zero-order hold (default: every step; 1/dt must be a multiple)",
    ),
];
/// `kind = "skyhook"`.
pub const CTRL_SKYHOOK: &[Key] = &[real(
    "c_sky",
    "N s/m",
    0.0,
    1e7,
    Default::Real(3000.0),
    "sky-hook damping (F = −c_sky z_s')",
)];
/// Open-loop waveforms.
pub const WAVEFORMS: &[&str] = &["constant", "sine", "step"];
/// `kind = "open-loop"`.
pub const CTRL_OPEN_LOOP: &[Key] = &[
    choice("waveform", WAVEFORMS, Default::Required, "command shape"),
    real(
        "amplitude",
        "input unit",
        -1e9,
        1e9,
        Default::Real(0.0),
        "amplitude (N for a force, m for a valve command)",
    ),
    real(
        "offset",
        "input unit",
        -1e9,
        1e9,
        Default::Real(0.0),
        "offset added to the waveform",
    ),
    pos("frequency", "Hz", 1e4, Default::Real(1.0), "sine frequency"),
    real(
        "start",
        "s",
        0.0,
        1e6,
        Default::Real(0.0),
        "start of the step or sine",
    ),
];

/// `[limits]`.
pub const LIMITS: &[Key] = &[pos(
    "travel",
    "m",
    10.0,
    Default::Optional,
    "suspension travel limit ±travel (travel_limit_exceeded)",
)];
/// `[metrics]`.
pub const METRICS: &[Key] = &[Key {
    name: "window",
    unit: "s",
    kind: Kind::Pair,
    default: Default::Optional,
    doc: "[t0, t1]: restrict every metric to this time window",
}];

/// Every key group, for telling a misspelt key from a key of another table or kind.
const ALL: &[&[Key]] = &[
    TOP,
    SIM,
    VEHICLE,
    CAR_PARAMS,
    HYD_PARAMS,
    ROAD,
    ROAD_SINE,
    ROAD_BUMP,
    ROAD_ISO,
    CONTROLLER,
    CTRL_SKYHOOK,
    CTRL_OPEN_LOOP,
    LIMITS,
    METRICS,
];

/// Whether `name` is a key of any table or kind.
pub fn is_known(name: &str) -> bool {
    ALL.iter().any(|g| g.iter().any(|k| k.name == name))
}

#[cfg(test)]
mod tests {
    #[test]
    fn controller_kinds_match_the_registry() {
        let names: Vec<&str> = super::CONTROLLERS.iter().map(|c| c.name).collect();
        assert_eq!(names, super::CONTROLLER_KINDS);
    }
}
