//! The one engine behind the CLI and the Python bindings (std only): a validated
//! [`Scenario`] in, a [`MetricSet`] out, signals to any number of [`Recorder`]s.
//!
//! [`run`] builds the road, the plant and the controller the scenario names and calls
//! [`simulate`] monomorphised for that plant, so the hot loop is generic over fixed-size
//! states with no allocation per step.

mod api;
mod catalog;
mod mcap_log;
pub mod record;
mod simulate;

use std::collections::BTreeMap;

pub use api::{road_from_table, sample_road};
pub use catalog::catalog;
pub use mcap_log::McapRecorder;
pub use record::{Columns, Layout, Recorder};
pub use simulate::{RoadValues, simulate};

use crate::SimError;
use crate::control::{OpenLoop, Passive, Skyhook};
use crate::metrics::MetricSet;
use crate::plant::{HydraulicQuarterCar, QuarterCar};
use crate::road::{FilteredNoiseRoad, Flat, HarmonicRoad, Road};
use crate::scenario::{ControllerKind, IsoMethod, Model, RoadSpec, Scenario};

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The simulation stopped (divergence, invariant, interruption).
    #[error("{0}")]
    Simulation(#[from] SimError),
    /// Writing the log failed.
    #[error("log: {0}")]
    Io(#[from] std::io::Error),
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

/// The road a scenario describes.
pub fn build_road(spec: &RoadSpec) -> Box<dyn Road + Send> {
    match spec {
        RoadSpec::Flat => Box::new(Flat),
        RoadSpec::Sine(s) => Box::new(*s),
        RoadSpec::Bump(b) => Box::new(*b),
        RoadSpec::Iso8608 {
            spec,
            method: IsoMethod::Harmonic,
            seed,
            ..
        } => Box::new(HarmonicRoad::<HARMONICS>::new(spec, *seed)),
        RoadSpec::Iso8608 {
            spec,
            method: IsoMethod::FilteredNoise,
            seed,
            dx,
        } => Box::new(FilteredNoiseRoad::new(spec, *dx, *seed)),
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

/// Runs a validated scenario.
pub fn run(
    scn: &Scenario,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let mut road = build_road(&scn.road);
    let road = |t: f64| road.sample(t);
    let v = &scn.vehicle;
    let car = QuarterCar { p: v.car };
    let hyd = HydraulicQuarterCar {
        car: v.car,
        hyd: v.hyd,
    };
    let sampled = scn.controller.rate.is_some();
    match (&scn.controller.kind, v.model) {
        // Passive means spring and damper only: a hydraulic cylinder with a closed valve would
        // still be a stiff spring, so the actuator is removed.
        (ControllerKind::Passive, _) => simulate(scn, &car, &mut Passive, road, recorders, hooks),
        (ControllerKind::Skyhook { c_sky }, _) => {
            simulate(scn, &car, &mut Skyhook::new(*c_sky), road, recorders, hooks)
        }
        (
            &ControllerKind::OpenLoop {
                waveform,
                amplitude,
                offset,
                frequency,
                start,
            },
            model,
        ) => {
            let mut ol = OpenLoop::new(waveform, amplitude, offset, frequency, start, sampled);
            match model {
                Model::QuarterCar => simulate(scn, &car, &mut ol, road, recorders, hooks),
                Model::Hydraulic => simulate(scn, &hyd, &mut ol, road, recorders, hooks),
            }
        }
    }
}
