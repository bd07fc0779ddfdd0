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
pub mod estimate;
mod keep_running;
mod lanes;
mod lq;
mod mcap_log;
pub mod multi_corner;
pub mod record;
mod simulate;
pub mod sweep;
mod two_loop;

use std::collections::BTreeMap;

pub use api::{MAX_ROAD_GRID_VALUES, RoadError, road_from_table, sample_road};
pub use atomic_file::AtomicFile;
pub use catalog::catalog;
pub use config::{ConfigError, MAX_STEPS, SimConfig};
pub use keep_running::KeepRunning;
pub use mcap_log::McapRecorder;
pub use record::{Columns, Layout, Recorder};
pub use simulate::{RoadValues, simulate};

use crate::SimError;
use crate::control::hydraulic::force_tracking::ForceTrackingParams;
use crate::control::{AdaptiveForceTracking, AdaptiveRegional, SkyhookForceTracking};
use crate::control::{Lyapunov, OpenLoop, Passive, PidReference, Skyhook, SlidingTwoSurface};
use crate::metrics::MetricSet;
use crate::plant::{HydraulicQuarterCar, QuarterCar};
use crate::road::{FilteredNoiseRoad, Flat, HarmonicRoad, Road};
use crate::scenario::{ControllerKind, ForceTrackingSpec, IsoMethod, Model, RoadSpec, Scenario};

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
        } => Box::new(HarmonicRoad::<HARMONICS>::new(spec, *seed)),
        RoadSpec::Iso8608 {
            spec,
            method: IsoMethod::FilteredNoise,
            seed,
            dx,
            ..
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
    if let Some(body) = scn.vehicle.body {
        return multi_corner::run(scn, body, recorders, hooks);
    }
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
        (ControllerKind::Passive, _) => {
            simulate(&scn.config, &car, &mut Passive, road, recorders, hooks)
        }
        (
            ControllerKind::Lqr {
                force_max, design, ..
            },
            _,
        ) => lq::run_lqr(scn, &car, design, *force_max, road, recorders, hooks),
        (ControllerKind::Mpc { cfg, design }, _) => {
            lq::run_mpc(scn, &car, cfg, design, road, recorders, hooks)
        }
        (ControllerKind::LqInner { law, inner, every }, _) => {
            lq::run_inner(scn, law, inner, *every, road, recorders, hooks)
        }
        (ControllerKind::TwoLoop { outer, inner }, _) => {
            two_loop::run(scn, outer, inner, road, recorders, hooks)
        }
        (ControllerKind::Backstepping(_), _) => {
            unreachable!("the registry restricts backstepping to multi-corner models")
        }
        (ControllerKind::Hinf(law), _) => {
            let mut c = crate::control::lq::hinf::Hinf::new(**law);
            simulate(&scn.config, &car, &mut c, road, recorders, hooks)
        }
        (ControllerKind::Skyhook { c_sky }, _) => simulate(
            &scn.config,
            &car,
            &mut Skyhook::new(*c_sky),
            road,
            recorders,
            hooks,
        ),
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
                Model::QuarterCar => simulate(&scn.config, &car, &mut ol, road, recorders, hooks),
                Model::Hydraulic => simulate(&scn.config, &hyd, &mut ol, road, recorders, hooks),
                Model::ForceActuator => {
                    let fa = crate::plant::ForceActuatorQuarterCar {
                        car: v.car,
                        hyd: v.hyd,
                    };
                    simulate(&scn.config, &fa, &mut ol, road, recorders, hooks)
                }
                Model::FullCar | Model::HalfCar => unreachable!("multi_corner::run drives these"),
            }
        }
        // Hashemipour et al. 2014 laws: the registry restricts them to the hydraulic model; they carry the
        // controller's nominal model, not the simulated one.
        (ControllerKind::PidReference(g), _) => {
            let mut c = PidReference::new(nominal_hydraulic(scn), *g).map_err(lqr_failed)?;
            simulate(&scn.config, &hyd, &mut c, road, recorders, hooks)
        }
        (ControllerKind::Lyapunov(g), _) => {
            let mut c = Lyapunov::new(nominal_hydraulic(scn), *g);
            simulate(&scn.config, &hyd, &mut c, road, recorders, hooks)
        }
        (ControllerKind::SlidingTwoSurface(g), _) => {
            let mut c = SlidingTwoSurface::new(nominal_hydraulic(scn), *g).map_err(lqr_failed)?;
            simulate(&scn.config, &hyd, &mut c, road, recorders, hooks)
        }
        // Alleyne & Hedrick force tracking: likewise hydraulic only, with the nominal model.
        (ControllerKind::ForceTracking(spec), _) => {
            let n = nominal_hydraulic(scn);
            let params = |law| ForceTrackingParams {
                law,
                car: n.car,
                hyd: n.hyd,
            };
            match *spec {
                ForceTrackingSpec::Fixed(law) => {
                    let mut c = SkyhookForceTracking::new(params(law));
                    simulate(&scn.config, &hyd, &mut c, road, recorders, hooks)
                }
                ForceTrackingSpec::Adaptive(law, a) => {
                    let mut c = AdaptiveForceTracking::new(params(law), a);
                    simulate(&scn.config, &hyd, &mut c, road, recorders, hooks)
                }
                ForceTrackingSpec::Regional(law, a) => {
                    let mut c = AdaptiveRegional::new(params(law), a);
                    simulate(&scn.config, &hyd, &mut c, road, recorders, hooks)
                }
            }
        }
    }
}

/// The controller's nominal hydraulic quarter car.
fn nominal_hydraulic(scn: &Scenario) -> HydraulicQuarterCar {
    let n = &scn.controller.nominal;
    HydraulicQuarterCar {
        car: n.car,
        hyd: n.hyd,
    }
}

/// A reference-model design that failed (the parser designs it first, so this is not reached
/// from a validated scenario).
fn lqr_failed(_: crate::linalg::RiccatiError) -> Error {
    Error::Simulation(SimError::Controller {
        time: 0.0,
        what: "LQR design of the sky-hook reference model failed",
    })
}
