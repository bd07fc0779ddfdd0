//! Runs of a model with semi-active dampers (std only): the device of `[vehicle] damper` in
//! every strut of the quarter, half or full car ([`SemiActive`], whose linear damper b_s it
//! replaces), handed to the controller kind's [`Law::semi_active`](crate::scenario::registry)
//! as a [`SemiRun`] (or to a law from outside the engine, [`super::external`], which commands
//! the devices itself). The one place that names the devices: a device with S states per corner
//! runs at M = N + S C states, so each device's arm names its M (a const generic, so the plant
//! and the hot loop stay monomorphised and allocation-free).

use super::{Driver, Error, Hooks, Recorder, RoadValues, build_road, simulate};
use crate::control::Controller;
use crate::control::semi_active::{SemiActiveControl, SemiActiveLaw, SemiActivePlant};
use crate::metrics::MetricSet;
use crate::plant::semi_active::{Struts, Undamped};
use crate::plant::{QuarterCar, RoadSample, SemiActive, SemiActiveDamper};
use crate::scenario::Scenario;
use crate::signal::InputVector;

/// A semi-active plant the engine runs: one whose road it can log.
pub trait SemiPlant<const M: usize, const C: usize>:
    SemiActivePlant<M, C, Road: RoadValues>
{
}

impl<const M: usize, const C: usize, Q: SemiActivePlant<M, C, Road: RoadValues>> SemiPlant<M, C>
    for Q
{
}

/// The road of a run: the road samples at time t (s).
pub trait RoadFn<T>: FnMut(f64) -> T {}

impl<T, F: FnMut(f64) -> T> RoadFn<T> for F {}

/// A run of a semi-active plant `Q` (M states, C corners) over the road `R`.
pub struct SemiRun<'a, 'r, 'h, const M: usize, const C: usize, Q, R> {
    /// The validated scenario.
    pub scn: &'a Scenario,
    /// The simulated plant, its devices in the struts.
    pub plant: &'a Q,
    road: R,
    recorders: &'a mut [&'r mut dyn Recorder],
    hooks: &'a mut Hooks<'h>,
}

impl<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>>
    SemiRun<'_, '_, '_, M, C, Q, R>
{
    /// The error for a kind that cannot drive this model.
    pub fn unsupported(&self, kind: &'static str) -> Error {
        Error::Unsupported {
            kind,
            model: self.scn.vehicle.model.name(),
        }
    }

    /// Runs `law` on the plant: its requests through each corner's device
    /// ([`SemiActiveControl`]), the plant itself as the sensor model.
    pub fn simulate<L: SemiActiveLaw>(self, law: L) -> Result<MetricSet, Error> {
        let mut ctrl = SemiActiveControl::new(law, *self.plant);
        self.simulate_commands(&mut ctrl)
    }

    /// Runs `ctrl`, which writes the device commands themselves (each in the device's unit;
    /// the device clamps them to its range).
    pub(crate) fn simulate_commands<L: Controller<M, Q>>(
        self,
        ctrl: &mut L,
    ) -> Result<MetricSet, Error> {
        simulate(
            &self.scn.config,
            self.plant,
            ctrl,
            self.road,
            self.recorders,
            self.hooks,
        )
    }
}

/// Hands the plant to `driver` (the scenario's controller kind, or an external law).
fn drive<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>, D: Driver>(
    scn: &Scenario,
    plant: &Q,
    road: R,
    driver: &mut D,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let run = SemiRun {
        scn,
        plant,
        road,
        recorders,
        hooks,
    };
    driver.semi_active(run)
}

/// The quarter car of `scn` with its semi-active damper.
pub(crate) fn quarter<D: Driver>(
    scn: &Scenario,
    driver: &mut D,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let car = QuarterCar {
        p: scn.vehicle.car.undamped(),
    };
    let mut road = build_road(&scn.road);
    let road = move |t: f64| road.sample(t);
    match scn.vehicle.damper {
        Some(SemiActiveDamper::Cdc(d)) => drive::<5, 1, _, _, _>(
            scn,
            &SemiActive::new(car, d),
            road,
            driver,
            recorders,
            hooks,
        ),
        Some(SemiActiveDamper::Mr(d)) => drive::<7, 1, _, _, _>(
            scn,
            &SemiActive::new(car, d),
            road,
            driver,
            recorders,
            hooks,
        ),
        None => Err(no_device(scn)),
    }
}

/// The multi-corner model `plant` (already [`Undamped`], N states, C corners) with the
/// semi-active damper of `scn` in every strut, over the wheels' `road`; `M1` = N + C (a device
/// with one state a corner, the CDC damper), `M3` = N + 3 C (three, the MR damper).
pub(crate) fn corners<
    const N: usize,
    const C: usize,
    const M1: usize,
    const M3: usize,
    P,
    R,
    D: Driver,
>(
    scn: &Scenario,
    plant: P,
    road: R,
    driver: &mut D,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error>
where
    P: Struts<N, C, Road = [RoadSample; C]> + Copy,
    R: RoadFn<[RoadSample; C]>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default + RoadValues,
{
    match scn.vehicle.damper {
        Some(SemiActiveDamper::Cdc(d)) => drive::<M1, C, _, _, _>(
            scn,
            &SemiActive::<P, _, N, C, M1>::new(plant, d),
            road,
            driver,
            recorders,
            hooks,
        ),
        Some(SemiActiveDamper::Mr(d)) => drive::<M3, C, _, _, _>(
            scn,
            &SemiActive::<P, _, N, C, M3>::new(plant, d),
            road,
            driver,
            recorders,
            hooks,
        ),
        None => Err(no_device(scn)),
    }
}

/// A hand-assembled scenario routed here without a device (the parser routes only those with
/// one).
fn no_device(scn: &Scenario) -> Error {
    Error::Unsupported {
        kind: scn.controller.kind.name(),
        model: scn.vehicle.model.name(),
    }
}
