//! Multi-corner models in the engine (std only): the road under each wheel, built from the
//! scenario's `[road]`, and the dispatch of their controllers.
//!
//! - `axle-bumps`: explicit inputs, one 1 − cos bump under both front wheels and one under both
//!   rear wheels at their own start times (IFAC 2008).
//! - `bump` (parsed into `axle-bumps`): the rear bump one wheelbase after the front one.
//! - A measured `profile` (its left and right tracks) and an `iso8608` road at the vehicle
//!   speed v: the front wheels see their track's profile at t,
//!   the rear wheels the same profile delayed by the wheelbase over the speed, (a + b) / v.
//!   Before the profile reaches them (t < delay) the rear wheels stand on its start height.
//! - Left and right tracks (full car, `[road] tracks`): identical (full coherence), independent
//!   (the right track from ChaCha8 stream 1 of the seed), or correlated by the isotropic
//!   coherence γ(n) of [`crate::road::parallel_track`] for the track width c + d (harmonic
//!   method: [`crate::road::HarmonicRoad::parallel`]).
//! - Every corner's actuator has the scenario's [`CornerActuator`](crate::plant::CornerActuator)
//!   dynamics (ideal by default).

use super::Driver;
use super::{CornerRun, Error, HARMONICS, Hooks, Recorder, RoadValues, build_road};
use crate::metrics::MetricSet;
use crate::plant::semi_active::Undamped;
use crate::plant::{Actuated, FullCar, HalfCar, MultiCorner, RoadSample};
use crate::road::parallel_track::isotropic_coherence;
use crate::road::{Bump, FilteredNoiseRoad, HarmonicSpline, Road};
use crate::scenario::{AxleBumps, BodyParams, IsoMethod, RoadSpec, Scenario, Tracks};
use crate::signal::{InputVector, SignalInfo};

/// Where a wheel runs: on the rear axle (it sees the front profile delayed by wheelbase /
/// speed) and on the right track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wheel {
    /// On the rear axle.
    pub rear: bool,
    /// On the right track.
    pub right: bool,
}

/// The full car's wheels: 1 front-left, 2 front-right, 3 rear-left, 4 rear-right.
pub const FULL_CAR_WHEELS: [Wheel; 4] = [
    Wheel {
        rear: false,
        right: false,
    },
    Wheel {
        rear: false,
        right: true,
    },
    Wheel {
        rear: true,
        right: false,
    },
    Wheel {
        rear: true,
        right: true,
    },
];
/// The half car's wheels: 1 front, 2 rear (one track).
pub const HALF_CAR_WHEELS: [Wheel; 2] = [
    Wheel {
        rear: false,
        right: false,
    },
    Wheel {
        rear: true,
        right: false,
    },
];

impl AxleBumps {
    /// The bump under the front (`rear = false`) or rear axle: z_r = μ (1 − cos 2π(t − t₀)/D),
    /// peak 2μ.
    pub fn bump(&self, rear: bool) -> Bump {
        Bump {
            height: 2.0 * self.amplitude,
            duration: self.duration,
            start: if rear {
                self.rear_start
            } else {
                self.front_start
            },
        }
    }
}

/// The ISO 8608 profile of the right track (`tracks`, `track_width` apart from the left one).
fn right_track(spec: &RoadSpec, track_width: f64) -> Box<dyn Road + Send> {
    match *spec {
        RoadSpec::Iso8608 {
            spec: iso,
            method,
            seed,
            dx,
            tracks,
        } => match (tracks, method) {
            (Tracks::Identical, _) => build_road(spec),
            (Tracks::Independent, IsoMethod::FilteredNoise) => {
                Box::new(FilteredNoiseRoad::on_stream(&iso, dx, seed, 1))
            }
            (Tracks::Independent, IsoMethod::Harmonic) => {
                Box::new(HarmonicSpline::<HARMONICS>::parallel(&iso, seed, |_| 0.0))
            }
            (Tracks::Isotropic, _) => {
                Box::new(HarmonicSpline::<HARMONICS>::parallel(&iso, seed, |n| {
                    isotropic_coherence(iso.waviness, track_width, n)
                }))
            }
        },
        _ => build_road(spec),
    }
}

/// The road under `wheels` of a vehicle with wheelbase `wheelbase` and track width
/// `track_width` (m), as a function of time (a flat road when the spec is neither `axle-bumps`,
/// `iso8608` nor `profile`: the parser admits no other kind for multi-corner models).
pub fn corner_road<const C: usize>(
    spec: &RoadSpec,
    wheels: [Wheel; C],
    wheelbase: f64,
    track_width: f64,
) -> impl FnMut(f64) -> [RoadSample; C] + Send + use<C> {
    // One generator per wheel: each keeps its own cursor moving forward in time.
    let mut sources: Vec<(Box<dyn Road + Send>, f64)> = wheels
        .iter()
        .map(|w| -> (Box<dyn Road + Send>, f64) {
            let delay = match spec {
                RoadSpec::Iso8608 { spec: iso, .. } if w.rear => wheelbase / iso.speed,
                RoadSpec::Profile(p) if w.rear => wheelbase / p.speed,
                _ => 0.0,
            };
            let road: Box<dyn Road + Send> = match spec {
                RoadSpec::AxleBumps(b) => Box::new(b.bump(w.rear)),
                RoadSpec::Profile(p) => Box::new(p.track(w.right)),
                _ if w.right => right_track(spec, track_width),
                _ => build_road(spec),
            };
            (road, delay)
        })
        .collect();
    move |t| {
        let mut out = [RoadSample::default(); C];
        for (o, (road, delay)) in out.iter_mut().zip(sources.iter_mut()) {
            *o = road.sample((t - *delay).max(0.0));
        }
        out
    }
}

/// Road log fields of wheels 1..4.
const WHEEL_FIELDS: [SignalInfo; 8] = [
    SignalInfo::new("height_1", "m", "road height under wheel 1"),
    SignalInfo::new("velocity_1", "m/s", "road vertical velocity under wheel 1"),
    SignalInfo::new("height_2", "m", "road height under wheel 2"),
    SignalInfo::new("velocity_2", "m/s", "road vertical velocity under wheel 2"),
    SignalInfo::new("height_3", "m", "road height under wheel 3"),
    SignalInfo::new("velocity_3", "m/s", "road vertical velocity under wheel 3"),
    SignalInfo::new("height_4", "m", "road height under wheel 4"),
    SignalInfo::new("velocity_4", "m/s", "road vertical velocity under wheel 4"),
];

impl<const C: usize> RoadValues for [RoadSample; C]
where
    [RoadSample; C]: Default,
{
    fn fields() -> Vec<SignalInfo> {
        WHEEL_FIELDS[..2 * C].to_vec()
    }
    fn write(&self, out: &mut Vec<f64>) {
        for s in self {
            out.push(s.height);
            out.push(s.velocity);
        }
    }
    #[inline(always)]
    fn non_finite(&self) -> Option<(&'static str, f64)> {
        const NAMES: [(&str, &str); 4] = [
            ("road.height_1", "road.velocity_1"),
            ("road.height_2", "road.velocity_2"),
            ("road.height_3", "road.velocity_3"),
            ("road.height_4", "road.velocity_4"),
        ];
        self.iter()
            .zip(NAMES)
            .find_map(|(s, (h, v))| super::simulate::road_sample_non_finite(s, h, v))
    }
}

/// Where a vehicle's wheels run: what the per-wheel road of a scenario needs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Footprint<const C: usize> {
    wheels: [Wheel; C],
    /// a + b, m.
    wheelbase: f64,
    /// c + d, m (0 for one track).
    track_width: f64,
}

impl<const C: usize> Footprint<C> {
    /// A fresh instance of the scenario's road under the wheels.
    pub(crate) fn road(
        &self,
        spec: &RoadSpec,
    ) -> impl FnMut(f64) -> [RoadSample; C] + Send + use<C> {
        corner_road(spec, self.wheels, self.wheelbase, self.track_width)
    }
}

/// Runs a scenario of a multi-corner model: builds the per-wheel road, the plant and the
/// controller, and dispatches to [`simulate`](super::simulate) for the model's state size.
pub(crate) fn run<D: Driver>(
    scn: &Scenario,
    body: BodyParams,
    driver: &mut D,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let nominal = scn.controller.nominal.body.unwrap_or(body);
    match (body, nominal) {
        (BodyParams::Full(p), BodyParams::Full(n)) => {
            let feet = Footprint {
                wheels: FULL_CAR_WHEELS,
                wheelbase: p.a + p.b,
                track_width: p.c + p.d,
            };
            if scn.vehicle.damper.is_some() {
                let (plant, road) = (FullCar::new(p.undamped()), feet.road(&scn.road));
                return super::semi_active::corners::<14, 4, 18, 26, _, _, _>(
                    scn, plant, road, driver, recorders, hooks,
                );
            }
            let models = (FullCar::new(p), FullCar::new(n));
            actuated::<14, 4, 18, _, _>(scn, models, &feet, driver, recorders, hooks)
        }
        (BodyParams::Half(p), BodyParams::Half(n)) => {
            let feet = Footprint {
                wheels: HALF_CAR_WHEELS,
                wheelbase: p.a + p.b,
                track_width: 0.0,
            };
            if scn.vehicle.damper.is_some() {
                let (plant, road) = (HalfCar::new(p.undamped()), feet.road(&scn.road));
                return super::semi_active::corners::<8, 2, 10, 14, _, _, _>(
                    scn, plant, road, driver, recorders, hooks,
                );
            }
            let models = (HalfCar::new(p), HalfCar::new(n));
            actuated::<8, 2, 10, _, _>(scn, models, &feet, driver, recorders, hooks)
        }
        _ => unreachable!("the nominal model is a preset of the simulated model"),
    }
}

/// The simulated model and the controller's (`models`, N states, C corners) behind the
/// scenario's corner actuators: N states when they do not lag, L = N + C when they do. The
/// controller's model is wrapped alike so that it reads the same state vector.
fn actuated<const N: usize, const C: usize, const L: usize, P, D: Driver>(
    scn: &Scenario,
    models: (P, P),
    feet: &Footprint<C>,
    driver: &mut D,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error>
where
    P: MultiCorner<N, C>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    let act = scn.vehicle.actuator;
    let (plant, nominal) = (Actuated::new(models.0, act), Actuated::new(models.1, act));
    if act.lagged() {
        let run = CornerRun::<L, C, _>::new(scn, (&plant, nominal), feet, recorders, hooks);
        driver.corners(run)
    } else {
        let run = CornerRun::<N, C, _>::new(scn, (&plant, nominal), feet, recorders, hooks);
        driver.corners(run)
    }
}
