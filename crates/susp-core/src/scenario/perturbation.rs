//! `[perturbation]`: a parameter study of the simulated plant (std only).
//!
//! Each entry names a numeric key and its range (or a choice key and its options): a bare name
//! is a `[vehicle]` parameter of the chosen model, on which the controller keeps its nominal model
//! ([`super::ControllerSpec::nominal`]), so the study measures robustness to a plant that differs
//! from the model the controller was designed on; a dotted name `TABLE.KEY` is any real or
//! integer key of [`STUDY_TABLES`] valid in this scenario (`controller.c_sky`, `road.speed`,
//! `limits.travel`, `road.seed`), checked against that key's own range. An integer key takes
//! whole values only (uniform draws are uniform over the integers in [min, max]; grid levels and
//! normal draws are rounded to the nearest). A choice key (`road.class`) lists the options to
//! study, `values = ["A", "B", "C"]`, each checked against the key's own options: a grid takes
//! each in turn, a Monte Carlo point draws one, every option equally likely, a corners study takes
//! two (the first its lower corner, the second its upper). Internally the options are the
//! integers 0 … n − 1 of an integer key, so a choice is drawn and crossed exactly as one.
//!
//! ```toml
//! [perturbation]
//! sampling = "corners"                         # or "monte-carlo" (samples, seed), "grid" (levels)
//! ms = { rel = 0.30 }                          # nominal (1 ± 0.30), uniform
//! kt = { min = 1.0e5, max = 2.5e5 }            # absolute bounds, N/m
//! bs = { dist = "normal", rel_std = 0.1 }      # truncated at the key's physical range
//! controller.c_sky = { min = 1e3, max = 4e3 }  # any table's key (also "controller.c_sky")
//! road.class = { values = ["B", "C", "D"] }    # a choice key: the options to study
//! road_seeds = 4                               # every point on 4 ISO 8608 road seeds
//! ```
//!
//! A study has `points` parameter points and `road_seeds` roads, `points × road_seeds` samples;
//! sample `s` is point `s / road_seeds` on road seed `seed + s % road_seeds` (the `[road] seed`
//! plus an offset). Corners: point 0 is the nominal plant, point `c + 1` takes parameter `j` at
//! its upper bound where bit `j` of `c` is set (parameters in file order), so k parameters give
//! 2^k + 1 points. Grid: `levels` equally spaced values from min to max per parameter, the first
//! parameter varying fastest. Monte Carlo: point `p` draws its values, in file order, from the
//! ChaCha8 stream number `p` of `seed`: every sample is a function of (seed, index) alone, so a
//! study gives bit-identical results on any number of threads or machines.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use toml::Spanned;
use toml::de::{DeString, DeTable, DeValue};

use super::keys::{Key, Kind, MAX_SAMPLES, PERTURBATION, PERTURBATION_RANGE, key};
use super::reader::{Table, describe, nearest, quoted};
use super::{RoadSpec, Scenario, ScenarioError};

/// How the parameter points are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// The nominal point and all 2^k combinations of the bounds.
    Corners,
    /// `samples` independent draws from `seed`.
    MonteCarlo {
        /// Number of points.
        samples: u64,
        /// Seed of the per-point ChaCha8 streams.
        seed: u64,
    },
    /// The Cartesian product of `levels` values per parameter.
    Grid,
}

/// How one parameter is drawn (Monte Carlo); corners and grids use the bounds only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    /// Uniform on [lo, hi].
    Uniform,
    /// Normal N(nominal, std²), truncated to [lo, hi] by rejection.
    Normal {
        /// Standard deviation, the parameter's unit.
        std: f64,
    },
}

/// The tables whose keys a study may vary (a bare name is a `[vehicle]` key).
pub const STUDY_TABLES: &[&str] = &["vehicle", "road", "controller", "limits"];

/// The keys a study may vary in this scenario, by table: the key groups valid for its model,
/// road kind and controller kind, and the resolved tables (their nominal values).
pub(crate) struct Studied<'a> {
    /// `(table, key groups)` for each of [`STUDY_TABLES`].
    pub groups: [(&'static str, &'a [&'a [Key]]); 4],
    /// The resolved scenario.
    pub resolved: &'a toml::Table,
}

/// The options a study takes of a choice key.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// The key's value in the unperturbed scenario.
    pub nominal: &'static str,
    /// The options studied, in file order (option i is position i of the range 0 … n − 1).
    pub options: Vec<&'static str>,
}

/// One parameter's value in a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StudyValue {
    /// A real or integer key's value, in the key's unit (an integer key's is whole).
    Number(f64),
    /// An option of a choice key.
    Choice(&'static str),
}

impl StudyValue {
    /// The number, or None for a choice.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            StudyValue::Number(x) => Some(*x),
            StudyValue::Choice(_) => None,
        }
    }

    /// The option, or None for a number.
    pub fn as_choice(&self) -> Option<&'static str> {
        match self {
            StudyValue::Number(_) => None,
            StudyValue::Choice(o) => Some(o),
        }
    }
}

/// The range of one perturbed parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamRange {
    /// Its name as the file writes it (`ms`, `controller.c_sky`): the name of its values in a
    /// study's results.
    pub name: String,
    /// The table that holds the key ([`STUDY_TABLES`]).
    pub table: &'static str,
    /// The key.
    pub key: Key,
    /// Its value in the unperturbed scenario (NaN for a choice key: see `choice`).
    pub nominal: f64,
    /// Lower bound (for a normal: the truncation, at least the key's physical range; for a
    /// choice key 0, its first option).
    pub lo: f64,
    /// Upper bound (for a choice key n − 1, its last option).
    pub hi: f64,
    /// Distribution.
    pub dist: Dist,
    /// Grid levels (for a choice key: its n options).
    pub levels: u32,
    /// The options studied, for a choice key.
    pub choice: Option<Choice>,
}

/// A validated `[perturbation]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct Perturbation {
    /// Design.
    pub sampling: Sampling,
    /// Perturbed parameters, in file order.
    pub params: Vec<ParamRange>,
    /// Road seeds per point (1: the scenario's road only).
    pub road_seeds: u64,
    /// Metric whose maximum is the worst case.
    pub worst_metric: String,
}

/// One sample of a study: parameter values (in [`Perturbation::params`] order) and road seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Sample index, 0-based.
    pub index: usize,
    /// Parameter values.
    pub values: Vec<StudyValue>,
    /// ISO 8608 road seed when `road_seeds > 1`.
    pub road_seed: Option<u64>,
}

/// Tries before a truncated normal gives up rejecting and clamps (an interval many σ away).
const MAX_REJECTIONS: usize = 10_000;

/// Reads `[perturbation]` (absent: `None`); `studied` gives the keys it may vary.
pub(crate) fn parse(
    t: &mut Table<'_, '_>,
    root: &DeTable<'_>,
    studied: &Studied<'_>,
    road: &RoadSpec,
) -> Result<Option<Perturbation>, ScenarioError> {
    let Some(map) = root
        .iter()
        .find(|(k, _)| k.get_ref().as_ref() == "perturbation")
        .and_then(|(_, v)| v.get_ref().as_table())
    else {
        return Ok(None);
    };
    let sampling = t
        .choice(key!(PERTURBATION, "sampling"))?
        .unwrap_or("corners");
    let samples = t.int(key!(PERTURBATION, "samples"))?;
    let seed = t.int(key!(PERTURBATION, "seed"))?.unwrap_or(0) as u64;
    let levels = t.int(key!(PERTURBATION, "levels"))?.unwrap_or(3) as u32;
    let road_seeds = t.int(key!(PERTURBATION, "road_seeds"))?.unwrap_or(1) as u64;
    let worst_metric = t
        .text(key!(PERTURBATION, "worst_metric"))?
        .unwrap_or_default();
    let metric_names = crate::metrics::METRICS.iter().map(|m| m.name);
    if !metric_names.clone().any(|m| m == worst_metric) {
        return Err(t.error(
            "worst_metric",
            format!("unknown metric \"{worst_metric}\" (see `susp list` for the metrics)"),
            nearest(&worst_metric, metric_names).map(|n| format!("did you mean \"{n}\"?")),
        ));
    }
    let sampling = match sampling {
        "monte-carlo" => Sampling::MonteCarlo {
            samples: samples.ok_or_else(|| {
                t.error(
                    "samples",
                    "sampling = \"monte-carlo\" needs `samples` (number of parameter points)"
                        .into(),
                    None,
                )
            })? as u64,
            seed,
        },
        other => {
            if samples.is_some() {
                return Err(t.error(
                    "samples",
                    format!("`samples` applies to sampling = \"monte-carlo\", not \"{other}\""),
                    None,
                ));
            }
            if other == "grid" {
                Sampling::Grid
            } else {
                Sampling::Corners
            }
        }
    };
    if road_seeds > 1 && !matches!(road, RoadSpec::Iso8608 { .. }) {
        return Err(t.error(
            "road_seeds",
            "road_seeds > 1 varies the seed of an ISO 8608 road; this scenario's road has none"
                .into(),
            Some("use [road] kind = \"iso8608\", or remove road_seeds".into()),
        ));
    }
    let mut ranges: Vec<ParamRange> = Vec::new();
    for (k, v) in map.iter() {
        let name: &str = k.get_ref().as_ref();
        if PERTURBATION.iter().any(|p| p.name == name) {
            continue;
        }
        t.raw(name);
        // `controller.c_sky = {…}` is a table `controller` of ranges; `"controller.c_sky"` names
        // table and key at once; a bare name is a `[vehicle]` key.
        let entries: Vec<(String, &Spanned<DeString<'_>>, &Spanned<DeValue<'_>>)> =
            match v.get_ref() {
                DeValue::Table(inner) if super::keys::TABLES.contains(&name) => inner
                    .iter()
                    .map(|(ik, iv)| (format!("{name}.{}", ik.get_ref()), ik, iv))
                    .collect(),
                _ => vec![(name.to_owned(), k, v)],
            };
        for (full, k, v) in entries {
            let (table, key) = studied_key(t, studied, &full, k)?;
            if let Some(other) = ranges
                .iter()
                .find(|r| r.table == table && r.key.name == key.name)
            {
                return Err(t.src.error(
                    &k.span(),
                    &t.full_key(&full),
                    format!("`{full}` is varied twice (also as `{}`)", other.name),
                    None,
                ));
            }
            if table == "road" && key.name == "seed" && road_seeds > 1 {
                return Err(t.src.error(
                    &k.span(),
                    &t.full_key(&full),
                    "`road.seed` and road_seeds both vary the road's seed: give one".into(),
                    None,
                ));
            }
            let DeValue::Table(inner) = v.get_ref() else {
                return Err(t.src.error(
                    &v.span(),
                    &t.full_key(&full),
                    format!(
                        "`{full}` must be an inline table such as {{ rel = 0.3 }}, {{ min = …, max = … }} or {{ dist = \"normal\", rel_std = 0.1 }}"
                    ),
                    None,
                ));
            };
            let nominal = studied
                .resolved
                .get(table)
                .and_then(|t| t.get(key.name))
                .ok_or_else(|| {
                    t.src.error(
                        &k.span(),
                        &t.full_key(&full),
                        format!(
                            "`{full}` has no value in this scenario to vary around: set it in [{table}]"
                        ),
                        None,
                    )
                })?;
            let mut r = Table::new(t.src, &t.full_key(&full), k.span(), Some(inner));
            let mut range = match key.kind {
                Kind::Choice(opts) => {
                    // The resolved value is one of the options: the parser checked it.
                    let nominal = nominal
                        .as_str()
                        .and_then(|v| opts.iter().copied().find(|o| *o == v))
                        .unwrap_or(opts[0]);
                    parse_choice(&mut r, &key, nominal, sampling)?
                }
                _ => {
                    let nominal = nominal
                        .as_float()
                        .or(nominal.as_integer().map(|i| i as f64))
                        .unwrap_or(f64::NAN);
                    parse_range(&mut r, &key, nominal, levels, sampling)?
                }
            };
            r.finish(
                &[PERTURBATION_RANGE],
                " in a [perturbation] parameter range",
            )?;
            range.name = full;
            range.table = table;
            ranges.push(range);
        }
    }
    if ranges.is_empty() && road_seeds == 1 {
        return Err(t.error(
            "sampling",
            "[perturbation] perturbs nothing: add a [vehicle] parameter range such as ms = { rel = 0.3 }, or road_seeds > 1".into(),
            None,
        ));
    }
    let p = Perturbation {
        sampling,
        params: ranges,
        road_seeds,
        worst_metric,
    };
    let total = (p.points() as u128) * road_seeds as u128;
    if total > MAX_SAMPLES as u128 {
        return Err(t.error(
            "sampling",
            format!("the study has {total} samples; at most {MAX_SAMPLES} are supported"),
            None,
        ));
    }
    Ok(Some(p))
}

/// The table and key that the study entry `full` (at `k`) names, checked against the keys
/// this scenario's tables take.
fn studied_key(
    t: &Table<'_, '_>,
    studied: &Studied<'_>,
    full: &str,
    k: &Spanned<DeString<'_>>,
) -> Result<(&'static str, Key), ScenarioError> {
    let at = |message: String, help: Option<String>| {
        t.src.error(&k.span(), &t.full_key(full), message, help)
    };
    let (table, name) = full.split_once('.').unwrap_or(("vehicle", full));
    let Some((table, groups)) = studied.groups.iter().find(|(n, _)| *n == table) else {
        return Err(at(
            format!(
                "`{full}`: a study varies keys of {} (a bare name is a [vehicle] parameter)",
                STUDY_TABLES
                    .iter()
                    .map(|t| format!("[{t}]"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            nearest(table, STUDY_TABLES.iter().copied())
                .map(|n| format!("did you mean `{n}.{name}`?")),
        ));
    };
    let studiable = |k: &&Key| {
        matches!(
            k.kind,
            Kind::Real { .. } | Kind::Int { .. } | Kind::Choice(_)
        )
    };
    let dotted = full.contains('.');
    let keys = groups.iter().flat_map(|g| g.iter());
    let Some(key) = keys.clone().find(|k| k.name == name) else {
        let valid: Vec<String> = keys
            .filter(studiable)
            .map(|k| match dotted {
                true => format!("{table}.{}", k.name),
                false => k.name.to_owned(),
            })
            .chain(
                PERTURBATION
                    .iter()
                    .filter(|_| !dotted)
                    .map(|p| p.name.to_owned()),
            )
            .collect();
        let what = match (dotted, super::registry::is_known(name)) {
            (false, true) => "is not a parameter of this scenario's vehicle model".into(),
            (true, true) => format!(
                "is not a key of this scenario's [{table}] (its model, road or controller kind has none)"
            ),
            (false, false) => "is neither a [perturbation] key nor a [vehicle] parameter".into(),
            (true, false) => format!("is not a key of [{table}]"),
        };
        return Err(at(
            format!("`{full}` {what}"),
            nearest(full, valid.iter().map(String::as_str))
                .map(|n| format!("did you mean `{n}`?"))
                .or_else(|| Some(format!("keys a study may vary here: {}", valid.join(", ")))),
        ));
    };
    if !studiable(&key) {
        return Err(at(
            format!(
                "`{full}` is {}: a study varies real, integer and choice keys only",
                describe(key)
            ),
            None,
        ));
    }
    if key.name == "kind" {
        // Another kind takes other keys: its samples would not be this scenario's variations.
        return Err(at(
            format!("`{full}` chooses which keys [{table}] takes: a study cannot vary it"),
            Some("compare kinds as [[variant]] runs of one file".into()),
        ));
    }
    Ok((table, *key))
}

fn parse_range(
    r: &mut Table<'_, '_>,
    key: &Key,
    nominal: f64,
    levels: u32,
    sampling: Sampling,
) -> Result<ParamRange, ScenarioError> {
    if r.has("values") {
        return Err(r.error(
            "values",
            format!(
                "`values` lists the options of a choice key; `{}` is {}",
                key.name,
                describe(key)
            ),
            Some("give `rel`, or `min` and `max`".into()),
        ));
    }
    let rel = r.real(key!(PERTURBATION_RANGE, "rel"), None)?;
    let min = r.real(key!(PERTURBATION_RANGE, "min"), None)?;
    let max = r.real(key!(PERTURBATION_RANGE, "max"), None)?;
    let normal = r.choice(key!(PERTURBATION_RANGE, "dist"))? == Some("normal");
    let rel_std = r.real(key!(PERTURBATION_RANGE, "rel_std"), None)?;
    let std = r.real(key!(PERTURBATION_RANGE, "std"), None)?;
    let levels = r
        .int(key!(PERTURBATION_RANGE, "levels"))?
        .map_or(levels, |l| l as u32);
    let (phys_lo, phys_hi, min_open) = match key.kind {
        Kind::Real { min, max, min_open } => (min, max, min_open),
        Kind::Int { min, max } => (min as f64, max as f64, false),
        _ => {
            return Err(r.error("", format!("`{}` is not a numeric key", key.name), None));
        }
    };
    let bounds = match (rel, min, max) {
        (Some(rel), None, None) => {
            let (a, b) = (nominal * (1.0 - rel), nominal * (1.0 + rel));
            Some((a.min(b), a.max(b)))
        }
        (None, Some(a), Some(b)) if a < b => Some((a, b)),
        (None, Some(a), Some(b)) => {
            return Err(r.error("max", format!("max = {b} must exceed min = {a}"), None));
        }
        (None, None, None) => None,
        (Some(_), _, _) => {
            return Err(r.error(
                "rel",
                "give either `rel` or `min` and `max`, not both".into(),
                None,
            ));
        }
        (None, Some(_), None) | (None, None, Some(_)) => {
            let missing = if min.is_some() { "max" } else { "min" };
            return Err(r.error(
                if min.is_some() { "min" } else { "max" },
                format!("`min` and `max` go together: `{missing}` is missing"),
                None,
            ));
        }
    };
    if let Some((a, b)) = bounds {
        let below = |x: f64| if min_open { x <= phys_lo } else { x < phys_lo };
        if below(a) || b > phys_hi {
            let (which, x) = if below(a) { ("min", a) } else { ("max", b) };
            let shown = if rel.is_some() { "rel" } else { which };
            return Err(r.error(
                shown,
                format!(
                    "the range [{a}, {b}] {} leaves the physical range of `{}` ({}: {}): {which} = {x}",
                    key.unit,
                    key.name,
                    key.doc,
                    describe(key)
                ),
                None,
            ));
        }
    }
    let dist = if normal {
        let std = match (rel_std, std) {
            (Some(s), None) => s * nominal.abs(),
            (None, Some(s)) => s,
            _ => {
                return Err(r.error(
                    "rel_std",
                    "dist = \"normal\" needs exactly one of `rel_std` (fraction of nominal) or `std` (parameter unit)".into(),
                    None,
                ));
            }
        };
        if std <= 0.0 {
            return Err(r.error(
                "rel_std",
                format!(
                    "the nominal `{}` is 0, so rel_std gives no spread: use `std`",
                    key.name
                ),
                None,
            ));
        }
        Dist::Normal { std }
    } else {
        if let Some(name) = [("rel_std", rel_std), ("std", std)]
            .iter()
            .find_map(|(n, v)| v.map(|_| *n))
        {
            return Err(r.error(name, format!("`{name}` applies to dist = \"normal\""), None));
        }
        Dist::Uniform
    };
    let (lo, hi) = match (bounds, dist) {
        (Some(b), _) => b,
        (None, Dist::Normal { .. })
            if sampling == Sampling::Grid || sampling == Sampling::Corners =>
        {
            return Err(r.error(
                "rel",
                format!(
                    "sampling = \"{}\" needs bounds for `{}`: `rel` or `min` and `max`",
                    if sampling == Sampling::Grid {
                        "grid"
                    } else {
                        "corners"
                    },
                    key.name
                ),
                None,
            ));
        }
        (None, Dist::Normal { .. }) => (phys_lo, phys_hi),
        (None, Dist::Uniform) => {
            return Err(r.error(
                "rel",
                format!(
                    "`{}` needs a range: `rel` (e.g. 0.3 for ±30 %), `min` and `max`, or dist = \"normal\" with {}",
                    key.name,
                    quoted(&["rel_std", "std"])
                ),
                None,
            ));
        }
    };
    Ok(ParamRange {
        name: key.name.to_owned(),
        table: "vehicle",
        key: *key,
        nominal,
        lo,
        hi,
        dist,
        levels,
        choice: None,
    })
}

/// The entry of a choice key: its `values`, every one an option of the key.
fn parse_choice(
    r: &mut Table<'_, '_>,
    key: &Key,
    nominal: &'static str,
    sampling: Sampling,
) -> Result<ParamRange, ScenarioError> {
    let Kind::Choice(opts) = key.kind else {
        unreachable!("{} is not a choice", key.name)
    };
    let example = || format!("values = [{}]", quoted(&opts[..opts.len().min(3)]));
    let numeric = PERTURBATION_RANGE.iter().filter(|k| k.name != "values");
    if let Some(k) = numeric.map(|k| k.name).find(|k| r.has(k)) {
        return Err(r.error(
            k,
            format!(
                "`{k}` applies to a numeric key; `{}` is a choice key ({}: {})",
                key.name,
                key.doc,
                describe(key)
            ),
            Some(format!("list the options to study: {}", example())),
        ));
    }
    let options = r
        .options(key!(PERTURBATION_RANGE, "values"), key)?
        .ok_or_else(|| {
            r.error(
                "values",
                format!(
                    "`{}` is a choice key: list the options to study in `values` ({})",
                    key.name,
                    describe(key)
                ),
                Some(example()),
            )
        })?;
    if sampling == Sampling::Corners && options.len() != 2 {
        return Err(r.error(
            "values",
            format!(
                "sampling = \"corners\" takes two options of a choice key, its lower and upper corner; `values` lists {}",
                options.len()
            ),
            Some("list two, or use sampling = \"grid\" to take each in turn".into()),
        ));
    }
    let n = options.len();
    Ok(ParamRange {
        name: key.name.to_owned(),
        table: "vehicle",
        key: *key,
        nominal: f64::NAN,
        lo: 0.0,
        hi: (n - 1) as f64,
        dist: Dist::Uniform,
        levels: n as u32,
        choice: Some(Choice { nominal, options }),
    })
}

impl ParamRange {
    /// Whether `x` lies in the truncation interval (the key's open lower bound excluded).
    fn admits(&self, x: f64) -> bool {
        let open =
            matches!(self.key.kind, Kind::Real { min, min_open: true, .. } if min == self.lo);
        (if open { x > self.lo } else { x >= self.lo }) && x <= self.hi
    }

    /// Whether the range is over integers (an integer key, or a choice key's option numbers):
    /// its values are whole.
    fn integer(&self) -> bool {
        matches!(self.key.kind, Kind::Int { .. }) || self.choice.is_some()
    }

    /// The value at position `x` of the range: the number (whole for an integer key), or the
    /// option numbered `x` of a choice key.
    fn value(&self, x: f64) -> StudyValue {
        match &self.choice {
            Some(c) => StudyValue::Choice(
                c.options[(x.round().max(0.0) as usize).min(c.options.len() - 1)],
            ),
            None => StudyValue::Number(self.whole(x)),
        }
    }

    /// The value in the unperturbed scenario.
    pub fn nominal_value(&self) -> StudyValue {
        match &self.choice {
            Some(c) => StudyValue::Choice(c.nominal),
            None => StudyValue::Number(self.whole(self.nominal)),
        }
    }

    /// `v` as the TOML value of the key (an integer key's as an integer).
    fn toml_value(&self, v: StudyValue) -> toml::Value {
        match v {
            StudyValue::Choice(o) => toml::Value::String(o.to_owned()),
            StudyValue::Number(x) if self.integer() => toml::Value::Integer(x as i64),
            StudyValue::Number(x) => toml::Value::Float(x),
        }
    }

    /// `x` as a value of the key: rounded to the nearest integer for an integer key.
    fn whole(&self, x: f64) -> f64 {
        if self.integer() { x.round() } else { x }
    }

    fn draw(&self, rng: &mut ChaCha8Rng) -> f64 {
        match self.dist {
            // Every integer of [lo, hi] equally likely.
            Dist::Uniform if self.integer() => {
                let (lo, hi) = (self.lo.ceil(), self.hi.floor());
                (lo + ((hi - lo + 1.0) * rng.random::<f64>()).floor()).min(hi)
            }
            Dist::Uniform => self.lo + (self.hi - self.lo) * rng.random::<f64>(),
            Dist::Normal { std } => {
                for _ in 0..MAX_REJECTIONS {
                    let z: f64 = rng.sample(StandardNormal);
                    let x = self.whole(self.nominal + std * z);
                    if self.admits(x) {
                        return x;
                    }
                }
                self.nominal.clamp(self.lo, self.hi)
            }
        }
    }

    /// Grid value `i` of `levels`, from lo to hi.
    fn level(&self, i: u64) -> f64 {
        let f = i as f64 / (self.levels - 1) as f64;
        if i + 1 == self.levels as u64 {
            self.hi
        } else {
            self.lo + (self.hi - self.lo) * f
        }
    }
}

impl Perturbation {
    /// Number of parameter points.
    pub fn points(&self) -> u64 {
        match self.sampling {
            Sampling::Corners => (1u64 << self.params.len().min(63)) + 1,
            Sampling::MonteCarlo { samples, .. } => samples,
            Sampling::Grid => self
                .params
                .iter()
                .map(|p| p.levels as u64)
                .fold(1u64, u64::saturating_mul),
        }
    }

    /// Number of samples (points × road seeds).
    pub fn len(&self) -> usize {
        (self.points() * self.road_seeds) as usize
    }

    /// Whether the study is empty (never: a point has at least one sample).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample `index` (< [`Self::len`]); `base_road_seed` is the scenario's `[road] seed`.
    pub fn sample(&self, index: usize, base_road_seed: u64) -> Sample {
        let point = index as u64 / self.road_seeds;
        let road_seed = (self.road_seeds > 1)
            .then(|| base_road_seed.wrapping_add(index as u64 % self.road_seeds));
        let positions: Vec<f64> = match self.sampling {
            Sampling::Corners if point == 0 => {
                let values = self.params.iter().map(ParamRange::nominal_value).collect();
                return Sample {
                    index,
                    values,
                    road_seed,
                };
            }
            Sampling::Corners => {
                let c = point - 1;
                self.params
                    .iter()
                    .enumerate()
                    .map(|(j, p)| if c >> j & 1 == 1 { p.hi } else { p.lo })
                    .collect()
            }
            Sampling::MonteCarlo { seed, .. } => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(point);
                self.params.iter().map(|p| p.draw(&mut rng)).collect()
            }
            Sampling::Grid => {
                let mut rest = point;
                self.params
                    .iter()
                    .map(|p| {
                        let i = rest % p.levels as u64;
                        rest /= p.levels as u64;
                        p.level(i)
                    })
                    .collect()
            }
        };
        let values = self
            .params
            .iter()
            .zip(positions)
            .map(|(p, x)| p.value(x))
            .collect();
        Sample {
            index,
            values,
            road_seed,
        }
    }

    /// Name of the design.
    pub fn sampling_name(&self) -> &'static str {
        match self.sampling {
            Sampling::Corners => "corners",
            Sampling::MonteCarlo { .. } => "monte-carlo",
            Sampling::Grid => "grid",
        }
    }
}

/// The table `name` of `doc`, created when absent (`None`: `name` is not a table).
fn sub_table<'t>(doc: &'t mut toml::Table, name: &str) -> Option<&'t mut toml::Table> {
    doc.entry(name)
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
}

/// An error of `scn`'s study that no line of its file causes.
fn unlocated(scn: &Scenario, message: String) -> ScenarioError {
    ScenarioError {
        file: scn.file.clone(),
        line: 0,
        column: 0,
        key: String::new(),
        message,
        help: None,
    }
}

/// What a sample changes of the validated scenario `base`: the values it sets, by table of
/// [`STUDY_TABLES`] (a sample's road seed is `road.seed`).
pub(crate) struct Edit<'a> {
    /// The study's scenario.
    pub base: &'a Scenario,
    /// `(key, value)` pairs of each of [`STUDY_TABLES`], in that order.
    sets: [Vec<(&'a str, toml::Value)>; 4],
}

impl Edit<'_> {
    /// The values set in `table` (none for a table a study does not vary).
    pub fn values(&self, table: &str) -> &[(&str, toml::Value)] {
        STUDY_TABLES
            .iter()
            .position(|t| *t == table)
            .map_or(&[][..], |i| &self.sets[i])
    }

    /// The base's controller, design included, when the sample cannot change it: it sets no
    /// `[controller]` key, and the kind is designed on its nominal model, which the sample's
    /// `[vehicle]` values do not reach (`vehicle` is the sample's: the design reads of it only
    /// what [`super::registry::ParseCx::vehicle`] lists, compared here).
    pub fn kept_controller(&self, vehicle: &super::Vehicle) -> Option<&super::ControllerSpec> {
        let base = self.base;
        let info = super::registry::CONTROLLERS
            .iter()
            .find(|c| c.name == base.controller.name())?;
        let same_vehicle = vehicle.model == base.vehicle.model
            && vehicle.actuator == base.vehicle.actuator
            && vehicle.damper.is_some() == base.vehicle.damper.is_some();
        (info.nominal && same_vehicle && self.values("controller").is_empty())
            .then_some(&base.controller)
    }
}

/// The samples of a study, built from its validated scenario with changed parameters.
///
/// The scenario's document is read once, when the study starts; a sample re-reads its tables
/// through the parser with its values set over the document's ([`Self::with_params`]), so it
/// is validated like a hand-edited file, and keeps the base's controller design when its values
/// do not reach the design's inputs (a `[vehicle]` study of a kind designed on its nominal
/// model: its DARE, CARE, Kalman gain, H∞ synthesis or MPC set-up is solved once a study).
pub struct Study<'s> {
    base: &'s Scenario,
    /// The scenario's document.
    doc: Spanned<DeTable<'s>>,
    /// The document without `[perturbation]`, for each sample's [`Scenario::source`].
    plain: toml::Table,
}

impl Scenario {
    /// The `[road] seed` of an ISO 8608 road (0 for other roads).
    pub fn road_seed(&self) -> u64 {
        match self.road {
            RoadSpec::Iso8608 { seed, .. } => seed,
            _ => 0,
        }
    }

    /// The study of this scenario: its document read once, for [`Study::sample`].
    pub fn study(&self) -> Result<Study<'_>, ScenarioError> {
        let err = |message: String| unlocated(self, message);
        let doc = DeTable::parse(&self.source)
            .map_err(|e| err(format!("cannot re-read the scenario: {}", e.message())))?;
        let mut plain: toml::Table =
            serde::Deserialize::deserialize(toml::de::Deserializer::from(doc.clone()))
                .map_err(|e| err(format!("cannot re-read the scenario: {e}")))?;
        plain.remove("perturbation");
        Ok(Study {
            base: self,
            doc,
            plain,
        })
    }

    /// This scenario without its `[perturbation]`, with keys set to `values` and the road seed
    /// replaced ([`Study::with_params`]).
    pub fn with_params(
        &self,
        values: &[(&str, toml::Value)],
        road_seed: Option<u64>,
    ) -> Result<Scenario, ScenarioError> {
        self.study()?.with_params(values, road_seed)
    }

    /// Sample `index` of this scenario's study as a plain scenario ([`Study::sample`]; a study
    /// of many samples reads its document once with [`Self::study`]).
    pub fn sample_scenario(&self, index: usize) -> Result<(Sample, Scenario), ScenarioError> {
        self.study()?.sample(index)
    }

    /// This scenario without its `[perturbation]`: the nominal run of a study.
    pub fn nominal(&self) -> Result<Scenario, ScenarioError> {
        if self.perturbation.is_none() {
            return Ok(self.clone());
        }
        self.with_params(&[], None)
    }
}

impl<'s> Study<'s> {
    /// The study's scenario.
    pub fn base(&self) -> &'s Scenario {
        self.base
    }

    fn err(&self, message: String) -> ScenarioError {
        unlocated(self.base, message)
    }

    /// Sample `index` of the study as a plain scenario.
    pub fn sample(&self, index: usize) -> Result<(Sample, Scenario), ScenarioError> {
        let p = self
            .base
            .perturbation
            .as_ref()
            .ok_or_else(|| ScenarioError {
                key: "perturbation".into(),
                ..self.err("the scenario has no [perturbation] table".into())
            })?;
        let s = p.sample(index, self.base.road_seed());
        let pairs: Vec<(&str, toml::Value)> = p
            .params
            .iter()
            .zip(&s.values)
            .map(|(r, &v)| (r.name.as_str(), r.toml_value(v)))
            .collect();
        let scn = self.with_params(&pairs, s.road_seed)?;
        Ok((s, scn))
    }

    /// The scenario without its `[perturbation]`, with keys set to `values` (`(name, value)`
    /// pairs; a bare name is a `[vehicle]` key, a dotted one `TABLE.KEY` of [`STUDY_TABLES`])
    /// and, if given, the ISO 8608 road seed replaced.
    ///
    /// The values go through the scenario parser like a hand-edited file, so every key of the
    /// table is accepted (whoever added it), out-of-range values and a step too long for the
    /// perturbed plant's fastest mode are errors, and the controller's nominal model, read from
    /// the preset and `[controller]`, stays as it was unless a `controller.` key is set. The
    /// tables are read from the study's document with the values set over it, without a text
    /// to parse; a sample they refuse is read again as the text of the edited document, so its
    /// error is located in that text exactly as a hand-edited file's would be.
    pub fn with_params(
        &self,
        values: &[(&str, toml::Value)],
        road_seed: Option<u64>,
    ) -> Result<Scenario, ScenarioError> {
        let mut doc = self.plain.clone();
        let mut sets: [Vec<(&str, toml::Value)>; 4] = Default::default();
        let mut studied = true;
        for (name, v) in values {
            let (table, key) = name.split_once('.').unwrap_or(("vehicle", name));
            sub_table(&mut doc, table)
                .ok_or_else(|| self.err(format!("[{table}] is not a table")))?
                .insert(key.to_owned(), v.clone());
            match STUDY_TABLES.iter().position(|t| *t == table) {
                Some(i) => sets[i].push((key, v.clone())),
                None => studied = false,
            }
        }
        if let Some(seed) = road_seed {
            let seed =
                i64::try_from(seed).map_err(|_| self.err(format!("road seed {seed} > 2^63")))?;
            sub_table(&mut doc, "road")
                .ok_or_else(|| self.err("[road] is not a table".into()))?
                .insert("seed".into(), toml::Value::Integer(seed));
            sets[1].retain(|(k, _)| *k != "seed");
            sets[1].push(("seed", toml::Value::Integer(seed)));
        }
        let source = toml::to_string(&doc)
            .map_err(|e| self.err(format!("cannot represent the scenario as TOML: {e}")))?;
        let edit = Edit {
            base: self.base,
            sets,
        };
        let file = self.base.file.as_deref();
        if !studied {
            return Scenario::parse(&source, file);
        }
        let src = super::reader::Source::single(&self.base.source, file, super::registry::is_known);
        match super::parse_doc(&src, self.doc.get_ref(), self.doc.span(), Some(&edit)) {
            Ok(mut scn) => {
                scn.source = source;
                Ok(scn)
            }
            // The edited document as text, read as a file: the error where it says.
            Err(refused) => {
                let read = Scenario::parse(&source, file);
                debug_assert!(
                    read.is_err(),
                    "the text accepts a sample the study refused: {refused}"
                );
                read
            }
        }
    }
}
