//! Scenario files: TOML in, a validated [`Scenario`] out (std only).
//!
//! Every key is described once in [`keys`]; the parser reads through those descriptions, so an
//! unknown key, a missing key, a wrong type or an out-of-range value is reported with the file,
//! line, column and dotted key, the allowed range, and the nearest valid key. The resolved
//! scenario (defaults and preset values filled in) is kept as TOML for logs and Python. See
//! `scenarios/README.md` for the format.

mod compose;
mod error;
pub mod keys;
mod model;
mod mr_damper;
pub(crate) mod multi_corner;
pub mod numerics;
mod perturbation;
mod physics;
mod preset;
mod reader;
pub mod registry;
mod road;
mod road_profile;
mod semi_active;

use std::path::Path;

use toml::de::DeTable;

pub use compose::{MAX_EXTENDS, Runs};
pub use error::ScenarioError;
use keys::key;
pub use model::{MODEL_NAMES, MODELS, MULTI_CORNER_MODELS, Model, ModelInfo, model_params};
pub use multi_corner::{BODY_PRESETS, BodyParams, BodyPreset};
pub use perturbation::{
    Choice, Dist, ParamRange, Perturbation, STUDY_TABLES, Sample, Sampling, Study, StudyValue,
};
pub use preset::{NOMINAL, PRESET_NAMES, VEHICLE};
pub use reader::{MAX_SOURCE_BYTES, number_text};
use reader::{Source, Table, nearest, quoted};
pub use registry::{
    BacksteppingSpec, ControllerKind, ForceLoop, ForceTrackingSpec, HashemipourSpec, HinfSpec,
    LqDesign, LqProblem, LqSpec, OpenLoopSpec, OuterDesign, PassiveSpec, SkyhookSpec, TwoLoopSpec,
};
pub use road::{AxleBumps, IsoMethod, ROAD, ROAD_KINDS, ROADS, RoadKind, RoadSpec, Tracks};
pub use road_profile::ProfileSpec;

use crate::engine::config::{ConfigError, MAX_STEPS, SimConfig};
use crate::integrate::Method;
use crate::plant::params::{self, Preset};
use crate::plant::{
    CornerActuator, FullCar, HalfCar, HydraulicParams, HydraulicQuarterCar, Plant, QuarterCar,
    QuarterCarParams,
};
use crate::signal::SignalInfo;

/// The key groups of no controller kind, model or road kind (those come from the controller
/// registry, [`model_params`] and the road list [`ROADS`]).
pub(crate) const FIXED_GROUPS: &[&[keys::Key]] = &[
    keys::TOP,
    keys::SIM,
    VEHICLE,
    ROAD,
    keys::LIMITS,
    keys::METRICS,
];
/// `[sim]`: time span, step and integrator.
#[derive(Debug, Clone, PartialEq)]
pub struct Sim {
    /// Simulated time, s.
    pub duration: f64,
    /// Step (RK4) or sample grid (dopri5), s.
    pub dt: f64,
    /// Integrator.
    pub method: Method,
    /// Log rate, Hz.
    pub log_rate: f64,
    /// `accuracy = "strict"`: a step too coarse for the plant or the road is an error, not a
    /// warning ([`numerics`]).
    pub strict: bool,
}

impl Vehicle {
    /// The simulated plant's states in order: the model's, then the lag states of lagging
    /// corner actuators.
    pub fn states(&self) -> Vec<SignalInfo> {
        let lag = if self.actuator.lagged() {
            self.model.lag_states()
        } else {
            &[]
        };
        [self.model.states(), lag].concat()
    }
}

/// `[vehicle]`: model and parameters (preset values with overrides applied).
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Model.
    pub model: Model,
    /// Preset the parameters started from.
    pub preset: &'static str,
    /// Mechanical parameters.
    pub car: QuarterCarParams,
    /// Actuator parameters (used by the hydraulic model).
    pub hyd: HydraulicParams,
    /// Parameters of a multi-corner model (None for quarter cars, whose `car` and `hyd` are
    /// then the only parameters; multi-corner models leave those at the alleyne-hedrick values
    /// and never read them).
    pub body: Option<BodyParams>,
    /// Corner actuator dynamics of the linear quarter car and the multi-corner models (ideal
    /// for the hydraulic quarter cars, which model their actuator in the plant).
    pub actuator: CornerActuator,
    /// The semi-active damper in every strut (None: the passive damper b_s).
    pub damper: Option<crate::plant::SemiActiveDamper>,
}

/// `[controller]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerSpec {
    /// Law and its parameters, with the design solved while validating; shared by the samples
    /// of a study that leave the design's inputs as they were (`perturbation.rs`).
    pub kind: std::sync::Arc<ControllerKind>,
    /// Sample rate, Hz (None: every grid step).
    pub rate: Option<f64>,
    /// The controller's nominal model: the vehicle's preset (or `[controller] preset`) with the
    /// `[controller]` parameter overrides, independent of the simulated vehicle's overrides.
    pub nominal: Vehicle,
}

impl ControllerSpec {
    /// Name of the law (`kind`).
    pub fn name(&self) -> &'static str {
        self.kind.name()
    }
}

/// Longest file name most file systems allow (ext4, XFS, Btrfs, APFS, NTFS: 255 bytes).
pub const MAX_FILE_NAME_BYTES: usize = 255;

/// Longest scenario `name`, bytes: its log `<name>.mcap` must be a valid file name, and so must a
/// study's sample logs `<name>-<index>.mcap` (`--log-samples`; the index has at most 10 digits,
/// a study having at most 2³² samples), so the name leaves room for the longer of the two.
pub const MAX_NAME_BYTES: usize = MAX_FILE_NAME_BYTES - ".mcap".len() - "-".len() - 10;

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// File it came from.
    pub file: Option<String>,
    /// The TOML text it was parsed from; for a file that `extends` another or a `[[variant]]`,
    /// the merged document (self-contained, without `extends` or `variant`).
    pub source: String,
    /// The `[[variant]]` this run is (its `name` is then `<name>-<variant>`).
    pub variant: Option<String>,
    /// `[sim]`.
    pub sim: Sim,
    /// The run's grid, integrator, rates and metric settings, from `[sim]`, `[controller]
    /// rate`, `[metrics]` and `[limits]`: what [`crate::engine::simulate`] needs.
    pub config: SimConfig,
    /// `[vehicle]`.
    pub vehicle: Vehicle,
    /// `[road]`.
    pub road: RoadSpec,
    /// `[controller]`.
    pub controller: ControllerSpec,
    /// `[limits] travel`, m.
    pub travel_limit: Option<f64>,
    /// `[metrics] window`, s.
    pub window: Option<(f64, f64)>,
    /// `[perturbation]`: a parameter study of the simulated plant.
    pub perturbation: Option<Perturbation>,
    /// The scenario with every default and preset value filled in.
    pub resolved: toml::Table,
}

/// Error reading a scenario file: I/O or content.
#[derive(Debug)]
pub enum LoadError {
    /// The file could not be read.
    Io(String, std::io::Error),
    /// The content is invalid.
    Scenario(Box<ScenarioError>),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Io(p, e) => write!(f, "{p}: cannot read scenario: {e}"),
            LoadError::Scenario(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for LoadError {}

impl Scenario {
    /// Reads and validates a scenario file: a regular file of at most
    /// [`MAX_SOURCE_BYTES`] bytes of UTF-8 TOML, with the files it `extends`. A file with
    /// `[[variant]]`s is an error naming them ([`Self::load`] reads those).
    pub fn from_file(path: &Path) -> Result<Self, LoadError> {
        Self::load(path, Runs::One).map(one)
    }

    /// The runs of a scenario file that `runs` selects ([`Runs`]): one scenario, or its
    /// variants in file order.
    pub fn load(path: &Path, runs: Runs<'_>) -> Result<Vec<Self>, LoadError> {
        let shown = path.display().to_string();
        let text = reader::read_source(path, &shown)?;
        compose::runs(&text, Some(&shown), Some(path), runs)
            .map_err(|e| LoadError::Scenario(Box::new(e)))
    }

    /// Validates scenario text; `file` names it in errors (and a relative `extends` starts from
    /// its directory; without it, from the current directory).
    pub fn parse(text: &str, file: Option<&str>) -> Result<Self, ScenarioError> {
        Self::parse_runs(text, file, Runs::One).map(one)
    }

    /// [`Self::load`] for text.
    pub fn parse_runs(
        text: &str,
        file: Option<&str>,
        runs: Runs<'_>,
    ) -> Result<Vec<Self>, ScenarioError> {
        compose::runs(text, file, None, runs)
    }

    /// Validates a scenario given as a TOML table (e.g. converted from a Python dict).
    pub fn from_table(table: &toml::Table, file: Option<&str>) -> Result<Self, ScenarioError> {
        Self::from_table_runs(table, file, Runs::One).map(one)
    }

    /// [`Self::load`] for a TOML table.
    pub fn from_table_runs(
        table: &toml::Table,
        file: Option<&str>,
        runs: Runs<'_>,
    ) -> Result<Vec<Self>, ScenarioError> {
        let text = toml::to_string(table).map_err(|e| ScenarioError {
            file: file.map(str::to_owned),
            line: 0,
            column: 0,
            key: String::new(),
            message: format!("cannot represent the scenario as TOML: {e}"),
            help: None,
        })?;
        Self::parse_runs(&text, file, runs)
    }
}

/// The one scenario of a [`Runs::One`] read.
fn one(mut runs: Vec<Scenario>) -> Scenario {
    runs.pop().expect("Runs::One reads exactly one scenario")
}

fn sub<'a, 'i>(
    src: &'a Source<'a>,
    root: &'a DeTable<'i>,
    name: &str,
    root_span: std::ops::Range<usize>,
) -> Result<Table<'a, 'i>, ScenarioError> {
    match root.iter().find(|(k, _)| k.get_ref().as_ref() == name) {
        None => Ok(Table::new(
            src,
            name,
            root_span.start..root_span.start,
            None,
        )),
        Some((k, v)) => match v.get_ref().as_table() {
            Some(t) => Ok(Table::new(src, name, k.span(), Some(t))),
            None => Err(src.error(
                &v.span(),
                name,
                format!("`{name}` must be a table ([{name}])"),
                None,
            )),
        },
    }
}

pub(crate) fn parse_root(
    src: &Source<'_>,
    root: &DeTable<'_>,
    span: std::ops::Range<usize>,
) -> Result<Scenario, ScenarioError> {
    parse_doc(src, root, span, None)
}

/// Reads the document `root`; with `edit`, as a sample of the study of `edit.base`: the edit's
/// values are read in place of the document's, the `[perturbation]` is left out, and the base's
/// controller is kept when the sample leaves its design's inputs as they were
/// ([`perturbation::Edit::kept_controller`]).
pub(crate) fn parse_doc(
    src: &Source<'_>,
    root: &DeTable<'_>,
    span: std::ops::Range<usize>,
    edit: Option<&perturbation::Edit<'_>>,
) -> Result<Scenario, ScenarioError> {
    let set = |table: &str| edit.map_or(&[][..], |e| e.values(table));
    for (k, v) in root.iter() {
        let name: &str = k.get_ref().as_ref();
        let known_table = keys::TABLES.contains(&name);
        let known_key = keys::TOP.iter().any(|t| t.name == name);
        if !known_table && !known_key {
            let candidates = keys::TABLES
                .iter()
                .copied()
                .chain(keys::TOP.iter().map(|k| k.name));
            let help = nearest(name, candidates).map(|n| format!("did you mean `{n}`?"));
            let what = if v.get_ref().is_table() {
                "table"
            } else {
                "top-level key"
            };
            return Err(src.error(
                &k.span(),
                name,
                format!(
                    "unknown {what} `{name}` (tables: {}; keys: name, description)",
                    keys::TABLES.join(", ")
                ),
                help,
            ));
        }
    }
    // Unknown top-level names were rejected above, so only `name` and `description` are read
    // here; the tables follow.
    let mut top = Table::new(src, "", span.start..span.start, Some(root));
    let name = top.text(key!(keys::TOP, "name"))?.unwrap_or_default();
    // The name becomes the log's file name: keep it a plain, visible file stem.
    let plain = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
    if name.is_empty() || name.starts_with('.') || !name.chars().all(plain) {
        return Err(top.error(
            "name",
            format!("name \"{name}\" must be a non-empty file stem of letters, digits, '-', '_' and '.' (not starting with '.')"),
            Some("it names the log file <name>.mcap".into()),
        ));
    }
    if name.len() > MAX_NAME_BYTES {
        return Err(top.error(
            "name",
            format!(
                "name has {} characters; at most {MAX_NAME_BYTES} are allowed",
                name.len()
            ),
            Some(format!(
                "it names the log file <name>.mcap, and a file name has at most {MAX_FILE_NAME_BYTES} bytes"
            )),
        ));
    }
    let description = top
        .text(key!(keys::TOP, "description"))?
        .unwrap_or_default();

    let mut sim_t = sub(src, root, "sim", span.clone())?;
    let sim = parse_sim(&mut sim_t)?;
    let mut veh_t = sub(src, root, "vehicle", span.clone())?.with_set(set("vehicle"));
    let vehicle = parse_vehicle(&mut veh_t)?;
    let mut road_t = sub(src, root, "road", span.clone())?.with_set(set("road"));
    let (road, road_kind) = road::parse(&mut road_t, &vehicle)?;
    numerics::check_road(&road_t, &road, &sim)?;
    let mut ctl_t = sub(src, root, "controller", span.clone())?.with_set(set("controller"));
    let kept = edit.and_then(|e| e.kept_controller(&vehicle));
    let controller = match kept {
        Some(c) => c.clone(),
        None => parse_controller(&mut ctl_t, &vehicle, &sim)?,
    };
    let mut lim_t = sub(src, root, "limits", span.clone())?.with_set(set("limits"));
    let travel_limit = lim_t.real(key!(keys::LIMITS, "travel"), None)?;
    let mut met_t = sub(src, root, "metrics", span.clone())?;
    let window = met_t.pair(key!(keys::METRICS, "window"))?;
    if let Some((t0, t1)) = window
        && (t0 < 0.0 || t1 > sim.duration + 1e-12)
    {
        return Err(met_t.error(
            "window",
            format!(
                "window [{t0}, {t1}] s must lie inside [0, duration = {}] s",
                sim.duration
            ),
            None,
        ));
    }
    let rho = check_step(&sim_t, &sim, &vehicle)?;
    let warnings = numerics::accuracy(&sim_t, &sim, vehicle.model.name(), rho, &road)?;
    let config =
        sim_config(&sim, controller.rate, window, travel_limit, &warnings).map_err(|e| {
            let (table, key) = match e.setting {
                "controller_rate" => (&ctl_t, "rate"),
                "window" => (&met_t, "window"),
                "travel_limit" => (&lim_t, "travel"),
                key => (&sim_t, key),
            };
            table.error(key, e.message, None)
        })?;

    let mut resolved = top.out;
    // Suggestions for an unknown key come from the keys valid for the chosen model or kind
    // only: a bump key on a sine road is not "did you mean `height`?".
    let vehicle_keys: Vec<&[keys::Key]> = core::iter::once(VEHICLE)
        .chain(vehicle.model.info().params.iter().copied())
        .collect();
    let road_keys: &[&[keys::Key]] = &[ROAD, road_kind.keys];
    let info = registry::CONTROLLERS
        .iter()
        .find(|c| c.name == controller.name())
        .expect("CONTROLLERS lists every kind");
    let mut controller_keys: Vec<&[keys::Key]> = vec![registry::CONTROLLER, info.keys];
    if info.nominal {
        // The nominal model is ideal: no seal friction, a symmetric valve.
        controller_keys.extend(
            vehicle_keys[1..]
                .iter()
                .copied()
                .filter(|g| !keys::PLANT_ONLY.contains(g)),
        );
        controller_keys.push(NOMINAL);
    }
    let controller_keys = &controller_keys[..];
    for (t, keys) in [
        (sim_t, &[keys::SIM][..]),
        (veh_t, &vehicle_keys[..]),
        (road_t, road_keys),
        (ctl_t, controller_keys),
        (lim_t, &[keys::LIMITS][..]),
        (met_t, &[keys::METRICS][..]),
    ] {
        let path = t.path.clone();
        if let (Some(_), Some(e), "controller") = (kept, edit, path.as_str()) {
            // The kept design's table was read with it.
            if let Some(table) = e.base.resolved.get("controller") {
                resolved.insert(path, table.clone());
            }
            continue;
        }
        let context = context_of(&path, &resolved_kind(&t));
        let table = t.finish(keys, &context)?;
        if !table.is_empty() {
            resolved.insert(path, toml::Value::Table(table));
        }
    }
    let perturbation = if edit.is_some() {
        None
    } else {
        let mut pert_t = sub(src, root, "perturbation", span.clone())?;
        let studied = perturbation::Studied {
            groups: [
                ("vehicle", &vehicle_keys[1..]),
                ("road", road_keys),
                ("controller", controller_keys),
                ("limits", &[keys::LIMITS]),
            ],
            resolved: &resolved,
        };
        let perturbation = perturbation::parse(&mut pert_t, root, &studied, &road)?;
        pert_t.finish(&[keys::PERTURBATION], " in [perturbation]")?;
        perturbation
    };
    Ok(Scenario {
        name,
        description,
        file: src.file.map(str::to_owned),
        source: src.text.to_owned(),
        variant: None,
        sim,
        config,
        vehicle,
        road,
        controller,
        travel_limit,
        window,
        perturbation,
        resolved,
    })
}

fn resolved_kind(t: &Table<'_, '_>) -> String {
    ["kind", "model"]
        .iter()
        .find_map(|k| t.out.get(*k).and_then(|v| v.as_str()).map(str::to_owned))
        .unwrap_or_default()
}

fn context_of(path: &str, kind: &str) -> String {
    match (path, kind.is_empty()) {
        (_, true) => format!(" in [{path}]"),
        ("vehicle", false) => format!(" for model \"{kind}\""),
        (_, false) => format!(" for {path} kind \"{kind}\""),
    }
}

/// The validated settings as a [`SimConfig`] (its own checks repeat the parser's, so a failure
/// here is reported like any other invalid value).
fn sim_config(
    sim: &Sim,
    controller_rate: Option<f64>,
    window: Option<(f64, f64)>,
    travel_limit: Option<f64>,
    warnings: &[String],
) -> Result<SimConfig, ConfigError> {
    let mut c = SimConfig::new(sim.duration, sim.dt)?
        .with_method(sim.method)?
        .with_log_rate(sim.log_rate)?;
    if let Some(rate) = controller_rate {
        c = c.with_controller_rate(rate)?;
    }
    if let Some((t0, t1)) = window {
        c = c.with_window(t0, t1)?;
    }
    if let Some(limit) = travel_limit {
        c = c.with_travel_limit(limit)?;
    }
    for w in warnings {
        c = c.with_warning(w.as_str());
    }
    Ok(c)
}

fn parse_sim(t: &mut Table<'_, '_>) -> Result<Sim, ScenarioError> {
    if !t.present() {
        return Err(t.src.error(
            &t.span(),
            "sim",
            "missing table [sim] (needs at least `duration`)".into(),
            None,
        ));
    }
    let duration = t.real_req(key!(keys::SIM, "duration"))?;
    let dt = t.real_req(key!(keys::SIM, "dt"))?;
    let method = t.choice(key!(keys::SIM, "method"))?.unwrap_or("rk4");
    let rtol = t.real_req(key!(keys::SIM, "rtol"))?;
    let atol = t.real_req(key!(keys::SIM, "atol"))?;
    let log_rate = t.real_req(key!(keys::SIM, "log_rate"))?;
    let strict = t.choice(key!(keys::SIM, "accuracy"))? == Some("strict");
    if dt > duration {
        return Err(t.error(
            "dt",
            format!("dt = {dt} s is longer than duration = {duration} s"),
            None,
        ));
    }
    let steps = duration / dt;
    if steps > MAX_STEPS {
        return Err(t.error(
            "dt",
            format!("dt = {dt} s gives {steps:.3e} steps over duration = {duration} s; at most {MAX_STEPS:.0e} are allowed"),
            None,
        ));
    }
    if (steps - steps.round()).abs() > 1e-6 * steps.max(1.0) {
        return Err(t.error(
            "duration",
            format!("duration = {duration} s is not a whole number of steps dt = {dt} s ({steps:.4} steps)"),
            Some(format!("use duration = {} s", steps.round() * dt)),
        ));
    }
    check_multiple(t, "log_rate", log_rate, dt)?;
    let method = if method == "dopri5" {
        Method::Dopri5 { rtol, atol }
    } else {
        Method::Rk4
    };
    Ok(Sim {
        duration,
        dt,
        method,
        log_rate,
        strict,
    })
}

/// Requires 1/(rate dt) to be a whole number of grid steps.
fn check_multiple(t: &Table<'_, '_>, key: &str, rate: f64, dt: f64) -> Result<(), ScenarioError> {
    let ratio = 1.0 / (rate * dt);
    if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
        let lo = ratio.floor().max(1.0);
        let help = format!(
            "the grid rate is 1/dt = {} Hz; {key} = {} or {} Hz would fit",
            1.0 / dt,
            1.0 / (lo * dt),
            1.0 / ((lo + 1.0) * dt)
        );
        return Err(t.error(
            key,
            format!("{key} = {rate} Hz is not 1/dt divided by a whole number (dt = {dt} s)"),
            Some(help),
        ));
    }
    Ok(())
}

fn parse_vehicle(t: &mut Table<'_, '_>) -> Result<Vehicle, ScenarioError> {
    if !t.present() {
        return Err(t.src.error(
            &t.span(),
            "vehicle",
            "missing table [vehicle] (needs at least `model`)".into(),
            None,
        ));
    }
    let model = t
        .choice(key!(VEHICLE, "model"))?
        .and_then(Model::from_name)
        .unwrap_or(Model::QuarterCar);
    let preset_name = t
        .choice(key!(VEHICLE, "preset"))?
        .unwrap_or(model.info().default_preset);
    preset::check_preset(t, model, preset_name)?;
    t.out
        .insert("preset".into(), toml::Value::String(preset_name.into()));
    let mut v = read_params(t, model, preset_name)?;
    if model == Model::Hydraulic {
        read_plant_actuator(t, &mut v.hyd)?;
    }
    if matches!(model, Model::Hydraulic | Model::ForceActuator) {
        physics::read_valve(t, &mut v.hyd)?;
    }
    physics::read_suspension(t, &mut v)?;
    if model.info().params.contains(&keys::CORNER_ACTUATOR) {
        v.actuator = multi_corner::read_actuator(t)?;
    }
    if model.info().params.contains(&keys::semi_active::DAMPER) {
        semi_active::read_damper(t, &mut v)?;
    }
    Ok(v)
}

/// Seal friction and the x_v < 0 coefficients of the simulated hydraulic actuator
/// ([`keys::HYD_PLANT`]); the latter default to the x_v ≥ 0 ones (a symmetric valve).
fn read_plant_actuator(
    t: &mut Table<'_, '_>,
    h: &mut HydraulicParams,
) -> Result<(), ScenarioError> {
    h.friction.coulomb = t.real_req(key!(keys::HYD_PLANT, "friction_coulomb"))?;
    h.friction.viscous = t.real_req(key!(keys::HYD_PLANT, "friction_viscous"))?;
    h.friction.velocity = t.real_req(key!(keys::HYD_PLANT, "friction_velocity"))?;
    for (key, slot, symmetric) in [
        (
            key!(keys::HYD_PLANT, "alpha_neg"),
            &mut h.alpha_neg,
            h.alpha,
        ),
        (key!(keys::HYD_PLANT, "beta_neg"), &mut h.beta_neg, h.beta),
        (
            key!(keys::HYD_PLANT, "gamma_neg"),
            &mut h.gamma_neg,
            h.gamma,
        ),
    ] {
        *slot = t.real(key, None)?.unwrap_or(symmetric);
        t.out.insert(key.name.into(), toml::Value::Float(*slot));
    }
    Ok(())
}

/// The preset `preset_name` of `model` with the parameter overrides of table `t`.
fn read_params(
    t: &mut Table<'_, '_>,
    model: Model,
    preset_name: &str,
) -> Result<Vehicle, ScenarioError> {
    if model.multi_corner() {
        let body = multi_corner::read_body(t, preset_name)?;
        let unused = params::ALLEYNE_HEDRICK;
        return Ok(Vehicle {
            model,
            preset: BODY_PRESETS
                .iter()
                .find(|p| p.name == preset_name)
                .expect("check_preset accepted it")
                .name,
            car: unused.car,
            hyd: unused.hydraulic,
            body: Some(body),
            actuator: CornerActuator::IDEAL,
            damper: None,
        });
    }
    let preset: &Preset = params::preset(preset_name).expect("PRESET_NAMES lists every preset");
    let c = preset.car;
    let mut v = [c.ms, c.mu, c.ks, c.bs, c.kt, c.bt];
    for (slot, key) in v.iter_mut().zip(keys::CAR_PARAMS) {
        *slot = t.real(key, Some(*slot))?.unwrap_or(*slot);
    }
    let car = QuarterCarParams {
        ms: v[0],
        mu: v[1],
        ks: v[2],
        bs: v[3],
        kt: v[4],
        bt: v[5],
        suspension: crate::plant::Suspension::LINEAR,
    };
    let h = preset.hydraulic;
    let mut w = [h.area, h.ps, h.alpha, h.beta, h.gamma, h.tau];
    if model == Model::Hydraulic {
        for (slot, key) in w.iter_mut().zip(keys::HYD_PARAMS) {
            *slot = t.real(key, Some(*slot))?.unwrap_or(*slot);
        }
    } else if model == Model::ForceActuator {
        // The fast-valve model has no spool: every actuator key but `tau`.
        for (slot, key) in w.iter_mut().zip(keys::HYD_PARAMS) {
            if keys::FORCE_ACTUATOR_PARAMS.contains(key) {
                *slot = t.real(key, Some(*slot))?.unwrap_or(*slot);
            }
        }
    } else if let Some(k) = keys::HYD_PARAMS.iter().find(|k| t.has(k.name)) {
        return Err(t.error(
            k.name,
            format!(
                "`{}` ({}) is an actuator parameter of model \"quarter-car-hydraulic\", not of \"{}\"",
                k.name,
                k.doc,
                model.name()
            ),
            Some("remove it, or set model = \"quarter-car-hydraulic\"".into()),
        ));
    }
    let hyd = HydraulicParams::symmetric(w[0], w[1], w[2], w[3], w[4], w[5]);
    Ok(Vehicle {
        model,
        preset: preset.name,
        car,
        hyd,
        body: None,
        actuator: CornerActuator::IDEAL,
        damper: None,
    })
}

fn parse_controller(
    t: &mut Table<'_, '_>,
    vehicle: &Vehicle,
    sim: &Sim,
) -> Result<ControllerSpec, ScenarioError> {
    let kind = t
        .choice(key!(registry::CONTROLLER, "kind"))?
        .unwrap_or("passive");
    let rate = t.real(key!(registry::CONTROLLER, "rate"), None)?;
    let info = registry::CONTROLLERS
        .iter()
        .find(|c| c.name == kind)
        .expect("CONTROLLERS lists every kind");
    semi_active::check_kind(t, kind, registry::is_semi_active(kind), vehicle)?;
    if !info.models.contains(&vehicle.model.name()) {
        return Err(t.error(
            "kind",
            format!(
                "controller \"{kind}\" needs model {}, not \"{}\"",
                quoted(info.models),
                vehicle.model.name()
            ),
            None,
        ));
    }
    let nominal = if info.nominal {
        let preset = t.choice(key!(NOMINAL, "preset"))?.unwrap_or(vehicle.preset);
        t.out
            .insert("preset".into(), toml::Value::String(preset.into()));
        read_params(t, vehicle.model, preset)?
    } else {
        vehicle.clone()
    };
    if let Some(r) = rate {
        check_multiple(t, "rate", r, sim.dt)?;
    }
    let cx = registry::ParseCx {
        vehicle,
        nominal: &nominal,
        sim,
        rate,
    };
    Ok(ControllerSpec {
        kind: std::sync::Arc::new(ControllerKind::parse(kind, t, &cx)?),
        rate,
        nominal,
    })
}

/// Largest eigenvalue modulus of the plant linearised at rest, rad/s ([`crate::linear`]).
fn fastest_mode<const N: usize, P: Plant<N>>(plant: &P) -> f64
where
    P::Road: crate::linear::Wheels,
{
    let jac = crate::linear::linearise(plant).a;
    // Dynamic storage: a const-generic Schur would need DimSub bounds on every caller.
    let dynamic = nalgebra::DMatrix::from_iterator(N, N, jac.iter().copied());
    match nalgebra::linalg::Schur::try_new(dynamic, 1e-12, 10_000) {
        Some(s) => s
            .complex_eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max),
        // Gershgorin bound when the QR iteration does not settle.
        None => (0..N)
            .map(|i| jac.row(i).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max),
    }
}

/// RK4 is stable for |λ| dt ≲ 2.78 on the real axis and 2.83 on the imaginary axis; 2.5 keeps
/// a margin so that the step also resolves the mode.
const RK4_STABILITY: f64 = 2.5;

/// Checks an RK4 step against the stability limit of the plant's fastest mode, and returns
/// that mode's |λ| (rad/s; 0 for dopri5, whose steps are its own) for the accuracy check.
fn check_step(t: &Table<'_, '_>, sim: &Sim, vehicle: &Vehicle) -> Result<f64, ScenarioError> {
    if sim.method != Method::Rk4 {
        return Ok(0.0);
    }
    if let Some(crate::plant::SemiActiveDamper::Mr(d)) = &vehicle.damper {
        mr_damper::check_step(t, sim.dt, d)?;
    }
    let vehicle = &semi_active::stiffest(vehicle);
    let lag = if vehicle.actuator.lagged() {
        1.0 / vehicle.actuator.tau
    } else {
        0.0
    };
    let rho = match vehicle.model {
        Model::QuarterCar => fastest_mode(&QuarterCar { p: vehicle.car }),
        Model::Hydraulic => fastest_mode(&HydraulicQuarterCar {
            car: vehicle.car,
            hyd: vehicle.hyd,
        }),
        Model::ForceActuator => fastest_mode(&crate::plant::ForceActuatorQuarterCar {
            car: vehicle.car,
            hyd: vehicle.hyd,
        }),
        Model::FullCar | Model::HalfCar => match vehicle.body {
            Some(BodyParams::Full(p)) => fastest_mode(&FullCar::new(p)),
            Some(BodyParams::Half(p)) => fastest_mode(&HalfCar::new(p)),
            None => unreachable!("multi-corner models carry their body parameters"),
        },
    }
    // The corner actuators' lag mode −1/τ: the force states do not depend on the vehicle's,
    // so the Jacobian is block triangular and its eigenvalues are the union of the blocks'.
    .max(lag)
    // The device's own modes (a lag that does not depend on the vehicle's states, like the
    // actuators' above).
    .max(vehicle.damper.map_or(0.0, |d| d.fastest_mode()));
    let dt_max = RK4_STABILITY / rho;
    if sim.dt > dt_max {
        return Err(t.error(
            "dt",
            format!(
                "dt = {} s is too large for the fastest mode of \"{}\" (|λ| = {rho:.1} rad/s): RK4 needs dt ≤ {dt_max:.3e} s",
                sim.dt,
                vehicle.model.name()
            ),
            Some("reduce dt, or use method = \"dopri5\"".into()),
        ));
    }
    Ok(rho)
}
