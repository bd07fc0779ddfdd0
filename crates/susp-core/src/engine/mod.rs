//! The one engine behind the CLI and the Python bindings (std only): a validated
//! [`Scenario`] in, a [`MetricSet`] out, signals to any number of [`Recorder`]s.
//!
//! [`run`] builds the road, the plant and the controller the scenario names and calls
//! [`simulate`] monomorphised for that plant, so the hot loop is generic over fixed-size
//! states with no allocation per step.

mod api;
pub mod atomic_file;
mod catalog;
pub mod config;
mod drive;
pub mod estimate;
pub mod external;
mod keep_running;
pub mod lanes;
mod log_reader;
mod mcap_log;
pub mod multi_corner;
pub mod record;
mod semi_active;
mod simulate;
pub mod stepper;
pub mod sweep;

use std::collections::BTreeMap;

pub use api::{MAX_ROAD_GRID_VALUES, RoadError, road_from_table, sample_road};
pub use atomic_file::AtomicFile;
pub use catalog::catalog;
pub use config::{ConfigError, MAX_STEPS, SimConfig};
pub(crate) use drive::{CarPlant, OnQuarterCar, OnQuarterPlant};
pub use drive::{CornerRun, QuarterRun};
pub(crate) use drive::{design_failed, hydraulic, nominal_hydraulic};
pub use keep_running::KeepRunning;
pub use log_reader::{Log, LogError, parse_log, read_log};
pub use mcap_log::McapRecorder;
pub use record::{Columns, Layout, Recorder};
pub use semi_active::{RoadFn, SemiPlant, SemiRun};
pub use simulate::{RoadValues, simulate};

use crate::SimError;
use crate::metrics::MetricSet;
use crate::plant::{MultiCorner, RoadSample};
use crate::road::{FilteredNoiseRoad, Flat, HarmonicSpline, Road};
use crate::scenario::{ControllerKind, IsoMethod, RoadSpec, Scenario};
use crate::signal::InputVector;

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The simulation stopped (divergence, invariant, interruption).
    #[error("{0}")]
    Simulation(#[from] SimError),
    /// Writing the log failed.
    #[error("log: {0}")]
    Io(#[from] std::io::Error),
    /// The scenario's stored controller design is not of its model (only a scenario assembled
    /// by hand, not by the parser, can hold one).
    #[error("the {0} design of the scenario is not of its model's size")]
    Design(&'static str),
    /// The scenario's controller kind cannot drive its model (only a scenario assembled by
    /// hand, not by the parser, can ask for one).
    #[error("controller \"{kind}\" cannot drive model \"{model}\"")]
    Unsupported {
        /// `[controller] kind`.
        kind: &'static str,
        /// `[vehicle] model`.
        model: &'static str,
    },
}

/// Callbacks into the caller during a run.
#[derive(Default)]
pub struct Hooks<'a> {
    /// Called every few thousand steps with the fraction done; returning false interrupts the
    /// run (Ctrl-C).
    pub progress: Option<&'a mut dyn FnMut(f64) -> bool>,
}

/// Number of cosines of the harmonic ISO 8608 road (32 per octave over the default band).
pub const HARMONICS: usize = 256;

/// The road a scenario describes (the left track of a full car).
pub fn build_road(spec: &RoadSpec) -> Box<dyn Road + Send> {
    match spec {
        RoadSpec::Flat => Box::new(Flat),
        RoadSpec::Sine(s) => Box::new(*s),
        RoadSpec::Bump(b) => Box::new(*b),
        // A single wheel of an axle-bumps road sees the front bump.
        RoadSpec::AxleBumps(b) => Box::new(b.bump(false)),
        RoadSpec::Iso8608 {
            spec,
            method: IsoMethod::Harmonic,
            seed,
            ..
        // The spline of the harmonic sum (to 1e-10 of each line): a polynomial per time
        // instead of 256 sines.
        } => Box::new(HarmonicSpline::<HARMONICS>::new(spec, *seed)),
        RoadSpec::Iso8608 {
            spec,
            method: IsoMethod::FilteredNoise,
            seed,
            dx,
            ..
        } => Box::new(FilteredNoiseRoad::new(spec, *dx, *seed)),
        RoadSpec::Profile(p) => Box::new(p.track(false)),
    }
}

/// Metadata written into the log: enough to reproduce the run.
pub fn log_metadata(scn: &Scenario) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("susp_version".into(), crate::VERSION.into());
    m.insert("scenario_name".into(), scn.name.clone());
    m.insert("scenario_file".into(), scn.file.clone().unwrap_or_default());
    m.insert("scenario_source".into(), scn.source.clone());
    m.insert(
        "scenario_resolved".into(),
        toml::to_string(&scn.resolved).unwrap_or_default(),
    );
    m
}

/// Runs a validated scenario: its controller kind (the registry, `scenario/registry/`) builds
/// the law for the model and runs it.
pub fn run(
    scn: &Scenario,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    drive_with(scn, &mut &*scn.controller.kind, recorders, hooks)
}

/// What closes the loop of a run on the plant the scenario names: the scenario's `[controller]`
/// kind (the registry's [`ControllerKind`]), or a law from outside the engine
/// ([`external`]). [`run`] builds the plant and hands it here.
pub(crate) trait Driver {
    /// Runs on a one-corner (quarter-car) model.
    fn quarter(&mut self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error>;

    /// Runs on a multi-corner model behind its corner actuators.
    fn corners<const N: usize, const C: usize, P>(
        &mut self,
        run: CornerRun<'_, '_, '_, N, C, P>,
    ) -> Result<MetricSet, Error>
    where
        P: MultiCorner<N, C>,
        [f64; C]: InputVector,
        [RoadSample; C]: Default + RoadValues;

    /// Runs on a model with semi-active dampers in its struts (any model: the quarter car is
    /// the one-corner case), commanding the devices.
    fn semi_active<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>>(
        &mut self,
        run: SemiRun<'_, '_, '_, M, C, Q, R>,
    ) -> Result<MetricSet, Error>;
}

impl Driver for &ControllerKind {
    fn quarter(&mut self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        ControllerKind::quarter(self, run)
    }

    fn corners<const N: usize, const C: usize, P>(
        &mut self,
        run: CornerRun<'_, '_, '_, N, C, P>,
    ) -> Result<MetricSet, Error>
    where
        P: MultiCorner<N, C>,
        [f64; C]: InputVector,
        [RoadSample; C]: Default + RoadValues,
    {
        ControllerKind::corners(self, run)
    }

    fn semi_active<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>>(
        &mut self,
        run: SemiRun<'_, '_, '_, M, C, Q, R>,
    ) -> Result<MetricSet, Error> {
        ControllerKind::semi_active(self, run)
    }
}

/// [`run`] with the loop closed by `driver`.
fn drive_with<D: Driver>(
    scn: &Scenario,
    driver: &mut D,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    match scn.vehicle.body {
        Some(body) => multi_corner::run(scn, body, driver, recorders, hooks),
        None if scn.vehicle.damper.is_some() => semi_active::quarter(scn, driver, recorders, hooks),
        None => driver.quarter(QuarterRun::new(scn, recorders, hooks)),
    }
}
