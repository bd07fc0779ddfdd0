//! The scenario schema as data: every key of every table, with its unit, range, default and
//! meaning. The parser reads through these descriptions and `susp list` prints them, so the
//! documentation cannot drift from what is accepted.
//!
//! A parser reads a key by name, never by its position in a table, so reordering or inserting
//! keys cannot make it read the wrong one: `t.real_req(key!(keys::SIM, "dt"))`. The `key!` macro
//! evaluates [`named`] in an inline `const` block, so a misspelt name is a build error rather
//! than a panic on some user's scenario:
//!
//! ```
//! use susp_core::scenario::keys::{SIM, named};
//! assert_eq!(const { named(SIM, "dt") }.unit, "s");
//! ```
//!
//! ```compile_fail,E0080
//! use susp_core::scenario::keys::{SIM, named};
//! let _ = const { named(SIM, "dtt") }; // no such key: the constant fails to evaluate
//! ```
//!
//! Tables that share keys are built from the shared keys with [`join`]; the kind list of the
//! `kind` key and the known-key set of [`is_known`](super::registry::is_known) are derived from
//! [`CONTROLLERS`](super::registry::CONTROLLERS) and
//! [`model_params`](super::model_params), so adding a kind or a model adds its keys everywhere at once.

// Each controller kind's keys live with its parser in `scenario/registry/`, which also derives
// the `[controller]` table and the known-key set from them.
pub mod model_inversion;
pub mod mr_damper;
pub mod physics;
pub mod semi_active;

/// The key called `name` in `table`, checked at compile time: `key!(keys::SIM, "dt")`.
macro_rules! key {
    ($table:expr, $name:literal) => {
        const { $crate::scenario::keys::named($table, $name) }
    };
}
pub(crate) use key;

/// The `name` of every entry of a const table (models, road kinds, controller kinds), as an
/// array in table order: the table's name list, derived where a `const` needs it.
macro_rules! names {
    ($table:expr) => {{
        let mut out = [""; $table.len()];
        let mut i = 0;
        while i < out.len() {
            out[i] = $table[i].name;
            i += 1;
        }
        out
    }};
}
pub(crate) use names;

/// The key of `table` called `name`. Panics if there is none, so call it in a const context
/// (the `key!` macro, a `const` item): there the panic is a compile error naming the key.
pub const fn named(table: &'static [Key], name: &str) -> &'static Key {
    let mut i = 0;
    while i < table.len() {
        if same(table[i].name.as_bytes(), name.as_bytes()) {
            return &table[i];
        }
        i += 1;
    }
    panic!("{}", name)
}

/// Byte-wise string equality (`==` on `str` is not `const`).
pub(crate) const fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// `a` followed by `b`: tables that share keys are built from the shared arrays
/// (N = a.len() + b.len(), checked at compile time).
pub const fn join<const N: usize>(a: &[Key], b: &[Key]) -> [Key; N] {
    assert!(a.len() + b.len() == N, "join: N must be the total length");
    let mut out = [Key {
        name: "",
        unit: "",
        kind: Kind::Text,
        default: Default::Optional,
        doc: "",
    }; N];
    let mut i = 0;
    while i < N {
        out[i] = if i < a.len() { a[i] } else { b[i - a.len()] };
        i += 1;
    }
    out
}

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
    /// A strictly increasing list of 2 to `max_len` finite reals (a table's breakpoints).
    Increasing {
        /// Most entries.
        max_len: usize,
    },
    /// true or false.
    Bool,
    /// A matrix: an array of 1 to `max_rows` rows, each an array of 1 to `max_cols` finite
    /// reals, all rows of one length (a gain; its shape is checked against the model).
    Matrix {
        /// Most rows.
        max_rows: usize,
        /// Most columns.
        max_cols: usize,
    },
    /// A list of 1 to `max_len` distinct strings, each an option of the choice key it is read
    /// for (a study's `values`: the options it varies).
    Options {
        /// Most entries.
        max_len: usize,
    },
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

/// An integer key in [min, max].
pub(crate) const fn int(
    name: &'static str,
    unit: &'static str,
    min: i64,
    max: i64,
    default: Default,
    doc: &'static str,
) -> Key {
    Key {
        name,
        unit,
        kind: Kind::Int { min, max },
        default,
        doc,
    }
}

pub(crate) const fn real(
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
pub(crate) const fn pos(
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
pub(crate) const fn choice(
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

/// Top-level keys of composition (`compose.rs`), read before the scenario is: `extends` names a
/// base file, `variant` is the array of `[[variant]]` tables.
pub const COMPOSE: &[Key] = &[
    Key {
        name: "extends",
        unit: "",
        kind: Kind::Text,
        default: Default::Optional,
        doc: "base scenario file, relative to this file: its tables are merged key by key under this file's",
    },
    Key {
        name: "variant",
        unit: "",
        kind: Kind::Text,
        default: Default::Optional,
        doc: "[[variant]] tables: one named run each, overriding keys of any table",
    },
];

/// The keys of one `[[variant]]` besides the tables it overrides.
pub const VARIANT: &[Key] = &[
    Key {
        name: "name",
        unit: "",
        kind: Kind::Text,
        default: Default::Required,
        doc: "variant name, unique in the file: the run is named <name>-<variant>",
    },
    Key {
        name: "description",
        unit: "",
        kind: Kind::Text,
        default: Default::Optional,
        doc: "free text, replacing the file's description",
    },
];

/// The tables a scenario may contain.
pub const TABLES: &[&str] = &[
    "sim",
    "vehicle",
    "road",
    "controller",
    "limits",
    "metrics",
    "perturbation",
];
/// `[perturbation]` keys and the keys of one parameter range.
/// Most samples one study may have.
pub const MAX_SAMPLES: u64 = 1 << 32;

/// Sampling designs.
pub const SAMPLINGS: &[&str] = &["corners", "monte-carlo", "grid"];

/// `[perturbation]` keys (besides the parameter entries).
pub const PERTURBATION: &[Key] = &[
    Key {
        name: "sampling",
        unit: "",
        kind: Kind::Choice(SAMPLINGS),
        default: Default::Required,
        doc: "design: 2^k bound combinations plus nominal, random draws, or a full grid",
    },
    int(
        "samples",
        "",
        1,
        MAX_SAMPLES as i64,
        Default::Optional,
        "monte-carlo: number of parameter points",
    ),
    int(
        "seed",
        "",
        0,
        i64::MAX,
        Default::Int(0),
        "monte-carlo: seed (point p uses ChaCha8 stream p of it)",
    ),
    int(
        "levels",
        "",
        2,
        1000,
        Default::Int(3),
        "grid: values per parameter, min to max",
    ),
    int(
        "road_seeds",
        "",
        1,
        1_000_000,
        Default::Int(1),
        "run every point on this many ISO 8608 roads, seeds [road] seed + 0, 1, …",
    ),
    Key {
        name: "worst_metric",
        unit: "",
        kind: Kind::Text,
        default: Default::Str("sprung_accel_rms"),
        doc: "metric whose largest value is reported as the worst case",
    },
];

/// Keys of one parameter entry (`ms = { rel = 0.3 }`).
pub const PERTURBATION_RANGE: &[Key] = &[
    Key {
        name: "rel",
        unit: "",
        kind: Kind::Real {
            min: 0.0,
            max: 10.0,
            min_open: true,
        },
        default: Default::Optional,
        doc: "relative half-range: nominal (1 ± rel)",
    },
    Key {
        name: "min",
        unit: "parameter unit",
        kind: Kind::Real {
            min: -1e30,
            max: 1e30,
            min_open: false,
        },
        default: Default::Optional,
        doc: "lower bound (with max)",
    },
    Key {
        name: "max",
        unit: "parameter unit",
        kind: Kind::Real {
            min: -1e30,
            max: 1e30,
            min_open: false,
        },
        default: Default::Optional,
        doc: "upper bound (with min)",
    },
    Key {
        name: "dist",
        unit: "",
        kind: Kind::Choice(&["uniform", "normal"]),
        default: Default::Str("uniform"),
        doc: "monte-carlo distribution: uniform on the bounds, or normal about nominal truncated at the bounds (default: the key's physical range)",
    },
    Key {
        name: "rel_std",
        unit: "",
        kind: Kind::Real {
            min: 0.0,
            max: 10.0,
            min_open: true,
        },
        default: Default::Optional,
        doc: "normal: standard deviation / nominal",
    },
    Key {
        name: "std",
        unit: "parameter unit",
        kind: Kind::Real {
            min: 0.0,
            max: 1e30,
            min_open: true,
        },
        default: Default::Optional,
        doc: "normal: standard deviation",
    },
    int(
        "levels",
        "",
        2,
        1000,
        Default::Optional,
        "grid: values of this parameter (default: the table's levels)",
    ),
    Key {
        name: "values",
        unit: "",
        kind: Kind::Options { max_len: 1000 },
        default: Default::Optional,
        doc: "choice key: the options to study (grid: each in turn; monte-carlo: one drawn uniformly; corners: two)",
    },
];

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
    choice(
        "accuracy",
        ACCURACY,
        Default::Str("warn"),
        "an RK4 step with fewer than 10 steps per period of the plant's fastest mode or of the road's highest frequency: a warning, or with \"strict\" an error",
    ),
];

/// `[sim] accuracy` options.
pub const ACCURACY: &[&str] = &["warn", "strict"];

/// Parameter groups of the simulated plant only: a controller's nominal model is ideal (no seal
/// friction, a symmetric valve, ideal corner actuators), so these are not among its keys.
pub const PLANT_ONLY: &[&[Key]] = &[
    HYD_PLANT,
    CORNER_ACTUATOR,
    physics::VALVE,
    physics::SUSPENSION,
    semi_active::DAMPER,
    mr_damper::MR,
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

/// Hydraulic actuator parameters (quarter-car-hydraulic): the fast-valve ones, then `tau`.
pub const HYD_PARAMS: &[Key] = &join::<6>(
    &FAST_VALVE,
    &[pos(
        "tau",
        "s",
        10.0,
        Default::Preset,
        "spool time constant τ",
    )],
);

/// Actuator parameters of quarter-car-force-actuator (the spool is fast: no `tau`), with
/// a = alpha, b = beta, c = gamma.
pub const FORCE_ACTUATOR_PARAMS: &[Key] = &FAST_VALVE;
const FAST_VALVE: [Key; 5] = [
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
];

/// Non-ideal actuator keys of the simulated quarter-car-hydraulic (`[vehicle]` only: the
/// controllers' nominal models are ideal): seal friction and an asymmetric valve (Alleyne & Hedrick).
pub const HYD_PLANT: &[Key] = &[
    real(
        "friction_coulomb",
        "N",
        0.0,
        1e6,
        Default::Real(0.0),
        "seal-friction Coulomb level F_c (F_f = F_c tanh(v/v_s) + b_f v against v = z_s' − z_u')",
    ),
    real(
        "friction_viscous",
        "N s/m",
        0.0,
        1e7,
        Default::Real(0.0),
        "seal-friction viscous coefficient b_f",
    ),
    pos(
        "friction_velocity",
        "m/s",
        10.0,
        Default::Real(0.01),
        "regularisation velocity v_s of the Coulomb friction (tanh width)",
    ),
    pos(
        "alpha_neg",
        "N/m^5",
        1e20,
        Default::Optional,
        "α while x_v < 0 (default: alpha, a symmetric valve)",
    ),
    real(
        "beta_neg",
        "1/s",
        0.0,
        1e6,
        Default::Optional,
        "β while x_v < 0 (default: beta)",
    ),
    pos(
        "gamma_neg",
        "N/(m^2.5 kg^0.5)",
        1e15,
        Default::Optional,
        "γ while x_v < 0 (default: gamma)",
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

const BODY_MASS: Key = pos(
    "body_mass",
    "kg",
    1e6,
    Default::Preset,
    "body (sprung) mass m_s",
);
const PITCH_INERTIA: Key = pos(
    "pitch_inertia",
    "kg m^2",
    1e7,
    Default::Preset,
    "body pitch inertia I_θ about the CG",
);
const WHEEL_MASS_FRONT: Key = pos(
    "wheel_mass_front",
    "kg",
    1e4,
    Default::Preset,
    "unsprung mass m_u of each front wheel",
);
const WHEEL_MASS_REAR: Key = pos(
    "wheel_mass_rear",
    "kg",
    1e4,
    Default::Preset,
    "unsprung mass m_u of each rear wheel",
);
const KS_FRONT: Key = pos(
    "ks_front",
    "N/m",
    1e8,
    Default::Preset,
    "front suspension stiffness k_s",
);
const KS_REAR: Key = pos(
    "ks_rear",
    "N/m",
    1e8,
    Default::Preset,
    "rear suspension stiffness k_s",
);
const BS_FRONT: Key = real(
    "bs_front",
    "N s/m",
    0.0,
    1e7,
    Default::Preset,
    "front suspension damping b_s",
);
const BS_REAR: Key = real(
    "bs_rear",
    "N s/m",
    0.0,
    1e7,
    Default::Preset,
    "rear suspension damping b_s",
);
const KT_FRONT: Key = pos(
    "kt_front",
    "N/m",
    1e9,
    Default::Preset,
    "front tyre stiffness k_t",
);
const KT_REAR: Key = pos(
    "kt_rear",
    "N/m",
    1e9,
    Default::Preset,
    "rear tyre stiffness k_t",
);
const CG_FRONT: Key = pos("cg_front", "m", 10.0, Default::Preset, "CG to front axle a");
const CG_REAR: Key = pos("cg_rear", "m", 10.0, Default::Preset, "CG to rear axle b");

/// `model = "full-car"` parameters (IFAC 2008, Table 1), in `FullCarParams` order.
pub const FULL_CAR_PARAMS: &[Key] = &[
    BODY_MASS,
    PITCH_INERTIA,
    pos(
        "roll_inertia",
        "kg m^2",
        1e7,
        Default::Preset,
        "body roll inertia I_φ about the CG",
    ),
    WHEEL_MASS_FRONT,
    WHEEL_MASS_REAR,
    KS_FRONT,
    KS_REAR,
    BS_FRONT,
    BS_REAR,
    KT_FRONT,
    KT_REAR,
    CG_FRONT,
    CG_REAR,
    pos(
        "cg_right",
        "m",
        10.0,
        Default::Preset,
        "CG to the right wheels c",
    ),
    pos(
        "cg_left",
        "m",
        10.0,
        Default::Preset,
        "CG to the left wheels d",
    ),
];
/// `model = "half-car"` parameters, in `HalfCarParams` order.
pub const HALF_CAR_PARAMS: &[Key] = &[
    BODY_MASS,
    PITCH_INERTIA,
    WHEEL_MASS_FRONT,
    WHEEL_MASS_REAR,
    KS_FRONT,
    KS_REAR,
    BS_FRONT,
    BS_REAR,
    KT_FRONT,
    KT_REAR,
    CG_FRONT,
    CG_REAR,
];

/// Corner actuator dynamics of the force-actuated corner models, the quarter car and the
/// multi-corner models (`[vehicle]`, the same at every corner; see `plant/corner_actuator.rs`).
/// The defaults are ideal actuators.
pub const CORNER_ACTUATOR: &[Key] = &[
    real(
        "actuator_tau",
        "s",
        0.0,
        1.0,
        Default::Real(0.0),
        "first-order lag τ of each corner's force actuator, τ f' = sat(f_c) − f (0: no lag)",
    ),
    pos(
        "actuator_force_max",
        "N",
        1e6,
        Default::Optional,
        "saturation of each commanded corner force, |f| ≤ actuator_force_max (absent: none)",
    ),
    pos(
        "actuator_rate_max",
        "N/s",
        1e9,
        Default::Optional,
        "rate limit |f'| ≤ actuator_rate_max of each lagged corner force (needs actuator_tau > 0; absent: none)",
    ),
];
