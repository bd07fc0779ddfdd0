//! `[perturbation]`: a parameter study of the simulated plant (std only).
//!
//! Each entry names a `[vehicle]` parameter of the chosen model and its range; the controller
//! keeps its nominal model ([`super::ControllerSpec::nominal`]), so the study measures
//! robustness to a plant that differs from the model the controller was designed on.
//!
//! ```toml
//! [perturbation]
//! sampling = "corners"                         # or "monte-carlo" (samples, seed), "grid" (levels)
//! ms = { rel = 0.30 }                          # nominal (1 ± 0.30), uniform
//! kt = { min = 1.0e5, max = 2.5e5 }            # absolute bounds, N/m
//! bs = { dist = "normal", rel_std = 0.1 }      # truncated at the key's physical range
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
use toml::de::{DeTable, DeValue};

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

/// The range of one perturbed parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamRange {
    /// The `[vehicle]` key.
    pub key: Key,
    /// Its value in the unperturbed scenario.
    pub nominal: f64,
    /// Lower bound (for a normal: the truncation, at least the key's physical range).
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Distribution.
    pub dist: Dist,
    /// Grid levels.
    pub levels: u32,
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
    pub values: Vec<f64>,
    /// ISO 8608 road seed when `road_seeds > 1`.
    pub road_seed: Option<u64>,
}

/// Tries before a truncated normal gives up rejecting and clamps (an interval many σ away).
const MAX_REJECTIONS: usize = 10_000;

/// Reads `[perturbation]` (absent: `None`). `params` are the `[vehicle]` parameter key groups
/// of the chosen model, `vehicle` the resolved `[vehicle]` table (nominal values).
pub(crate) fn parse(
    t: &mut Table<'_, '_>,
    root: &DeTable<'_>,
    params: &[&[Key]],
    vehicle: Option<&toml::Table>,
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
    let mut ranges = Vec::new();
    for (k, v) in map.iter() {
        let name: &str = k.get_ref().as_ref();
        if PERTURBATION.iter().any(|p| p.name == name) {
            continue;
        }
        let Some(key) = params
            .iter()
            .flat_map(|g| g.iter())
            .find(|p| p.name == name)
        else {
            let valid = params
                .iter()
                .flat_map(|g| g.iter().map(|p| p.name))
                .chain(PERTURBATION.iter().map(|p| p.name));
            let what = if super::registry::is_known(name) {
                "is not a parameter of this scenario's vehicle model"
            } else {
                "is neither a [perturbation] key nor a [vehicle] parameter"
            };
            return Err(t.src.error(
                &k.span(),
                &t.full_key(name),
                format!("`{name}` {what}"),
                nearest(name, valid.clone())
                    .map(|n| format!("did you mean `{n}`?"))
                    .or_else(|| {
                        Some(format!(
                            "perturbable parameters: {}",
                            valid.collect::<Vec<_>>().join(", ")
                        ))
                    }),
            ));
        };
        t.raw(name);
        let DeValue::Table(inner) = v.get_ref() else {
            return Err(t.src.error(
                &v.span(),
                &t.full_key(name),
                format!(
                    "`{name}` must be an inline table such as {{ rel = 0.3 }}, {{ min = …, max = … }} or {{ dist = \"normal\", rel_std = 0.1 }}"
                ),
                None,
            ));
        };
        let nominal = vehicle
            .and_then(|v| v.get(name))
            .and_then(toml::Value::as_float)
            .expect("the resolved [vehicle] holds every parameter of its model");
        let mut r = Table::new(t.src, &t.full_key(name), k.span(), Some(inner));
        ranges.push(parse_range(&mut r, key, nominal, levels, sampling)?);
        r.finish(
            &[PERTURBATION_RANGE],
            " in a [perturbation] parameter range",
        )?;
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

fn parse_range(
    r: &mut Table<'_, '_>,
    key: &Key,
    nominal: f64,
    levels: u32,
    sampling: Sampling,
) -> Result<ParamRange, ScenarioError> {
    let rel = r.real(key!(PERTURBATION_RANGE, "rel"), None)?;
    let min = r.real(key!(PERTURBATION_RANGE, "min"), None)?;
    let max = r.real(key!(PERTURBATION_RANGE, "max"), None)?;
    let normal = r.choice(key!(PERTURBATION_RANGE, "dist"))? == Some("normal");
    let rel_std = r.real(key!(PERTURBATION_RANGE, "rel_std"), None)?;
    let std = r.real(key!(PERTURBATION_RANGE, "std"), None)?;
    let levels = r
        .int(key!(PERTURBATION_RANGE, "levels"))?
        .map_or(levels, |l| l as u32);
    let Kind::Real {
        min: phys_lo,
        max: phys_hi,
        min_open,
    } = key.kind
    else {
        return Err(r.error(
            "",
            format!("`{}` is not a real-valued parameter", key.name),
            None,
        ));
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
        key: *key,
        nominal,
        lo,
        hi,
        dist,
        levels,
    })
}

impl ParamRange {
    /// Whether `x` lies in the truncation interval (the key's open lower bound excluded).
    fn admits(&self, x: f64) -> bool {
        let open =
            matches!(self.key.kind, Kind::Real { min, min_open: true, .. } if min == self.lo);
        (if open { x > self.lo } else { x >= self.lo }) && x <= self.hi
    }

    fn draw(&self, rng: &mut ChaCha8Rng) -> f64 {
        match self.dist {
            Dist::Uniform => self.lo + (self.hi - self.lo) * rng.random::<f64>(),
            Dist::Normal { std } => {
                for _ in 0..MAX_REJECTIONS {
                    let z: f64 = rng.sample(StandardNormal);
                    let x = self.nominal + std * z;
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
        let values = match self.sampling {
            Sampling::Corners if point == 0 => self.params.iter().map(|p| p.nominal).collect(),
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

impl Scenario {
    /// The `[road] seed` of an ISO 8608 road (0 for other roads).
    pub fn road_seed(&self) -> u64 {
        match self.road {
            RoadSpec::Iso8608 { seed, .. } => seed,
            _ => 0,
        }
    }

    /// This scenario without its `[perturbation]`, with `[vehicle]` parameters set to `values`
    /// (`(key, value)` pairs) and, if given, the ISO 8608 road seed replaced.
    ///
    /// The values go through the scenario parser like a hand-edited file, so every `[vehicle]`
    /// key of the model is accepted (whoever added it), out-of-range values and a step too long
    /// for the perturbed plant's fastest mode are errors, and the controller's nominal model,
    /// read from the preset and `[controller]`, stays as it was.
    pub fn with_params(
        &self,
        values: &[(&str, f64)],
        road_seed: Option<u64>,
    ) -> Result<Scenario, ScenarioError> {
        let err = |message: String| ScenarioError {
            file: self.file.clone(),
            line: 0,
            column: 0,
            key: String::new(),
            message,
            help: None,
        };
        let mut doc: toml::Table = self
            .source
            .parse()
            .map_err(|e| err(format!("cannot re-read the scenario: {e}")))?;
        doc.remove("perturbation");
        let vehicle =
            sub_table(&mut doc, "vehicle").ok_or_else(|| err("[vehicle] is not a table".into()))?;
        for (k, v) in values {
            vehicle.insert((*k).to_owned(), toml::Value::Float(*v));
        }
        if let Some(seed) = road_seed {
            let seed = i64::try_from(seed).map_err(|_| err(format!("road seed {seed} > 2^63")))?;
            sub_table(&mut doc, "road")
                .ok_or_else(|| err("[road] is not a table".into()))?
                .insert("seed".into(), toml::Value::Integer(seed));
        }
        Scenario::from_table(&doc, self.file.as_deref())
    }

    /// Sample `index` of this scenario's study as a plain scenario.
    pub fn sample_scenario(&self, index: usize) -> Result<(Sample, Scenario), ScenarioError> {
        let p = self.perturbation.as_ref().ok_or_else(|| ScenarioError {
            file: self.file.clone(),
            line: 0,
            column: 0,
            key: "perturbation".into(),
            message: "the scenario has no [perturbation] table".into(),
            help: None,
        })?;
        let s = p.sample(index, self.road_seed());
        let pairs: Vec<(&str, f64)> = p
            .params
            .iter()
            .zip(&s.values)
            .map(|(r, v)| (r.key.name, *v))
            .collect();
        let scn = self.with_params(&pairs, s.road_seed)?;
        Ok((s, scn))
    }

    /// This scenario without its `[perturbation]`: the nominal run of a study.
    pub fn nominal(&self) -> Result<Scenario, ScenarioError> {
        if self.perturbation.is_none() {
            return Ok(self.clone());
        }
        self.with_params(&[], None)
    }
}
