//! A law from outside the engine — a Python callable, a caller that steps the run
//! ([`super::stepper`]) — closing the loop of the scenario's plant in place of its
//! `[controller]` kind. It runs through the same [`simulate`](super::simulate) loop as every kind
//! (the same plant, road, grid, `[controller] rate`, metrics and logs), so a law written outside
//! that computes what a kind computes gives that kind's results.
//!
//! At each controller sample the law gets the time and the measured signals — the `/plant`
//! fields of the log, in order: the plant's states, its derived outputs, its tyre loads — and
//! writes the command, one value per plant input (force in N, valve command in m; on a model
//! with semi-active dampers the device command of each corner: the coefficient in N s/m of a
//! CDC damper, the coil current in A of an MR damper, which the device clamps to its range,
//! [`crate::plant::SemiActiveDamper::command_range`]). The measurement buffer is allocated
//! once, before the run.

use super::Driver;
use super::drive::OnQuarterPlant;
use super::{
    CornerRun, Error, Hooks, QuarterRun, Recorder, RoadFn, RoadValues, SemiPlant, SemiRun,
    drive_with,
};
use crate::SimError;
use crate::control::{Context, Controller};
use crate::metrics::MetricSet;
use crate::plant::{MultiCorner, Plant, RoadSample, tyre};
use crate::scenario::Scenario;
use crate::signal::{InputVector, SignalInfo};

/// A control law outside the engine.
pub trait ExternalLaw {
    /// Before the run: the measured signals (name, unit, meaning) in the order
    /// [`ExternalLaw::update`] gets their values, and the commands it writes.
    ///
    /// # Errors
    ///
    /// Stops the run before it starts.
    fn begin(&mut self, measured: &[SignalInfo], commands: &[SignalInfo]) -> Result<(), SimError>;

    /// At a controller sample, time `t` (s): `measured` in the order of `begin`; writes the
    /// command (zeros on entry) into `command`.
    ///
    /// # Errors
    ///
    /// Stops the run at `t` (the engine adds nothing: the law says why).
    fn update(&mut self, t: f64, measured: &[f64], command: &mut [f64]) -> Result<(), SimError>;
}

/// Runs the scenario with `law` in place of its `[controller]` kind, on the same plant, road and
/// grid; the recorders get what they get from [`super::run`].
///
/// # Errors
///
/// As [`super::run`].
pub fn run_external(
    scn: &Scenario,
    law: &mut dyn ExternalLaw,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    drive_with(scn, &mut External(law), recorders, hooks)
}

/// The measured signals of `plant` (the `/plant` fields of its log), in order.
pub fn measured_signals<const N: usize, P: Plant<N>>(plant: &P) -> Vec<SignalInfo> {
    let road = P::Road::default();
    let corners = plant
        .outputs(&plant.equilibrium(&road), &P::Input::default(), &road)
        .n_corners;
    [
        plant.states().as_slice(),
        plant.derived(),
        tyre::load_fields(corners),
    ]
    .concat()
}

struct External<'l>(&'l mut dyn ExternalLaw);

impl Driver for External<'_> {
    fn quarter(&mut self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        run.on_model_plant(self)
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
        let plant = run.plant;
        let mut law = Adapter::new(plant, &mut *self.0)?;
        run.simulate(&mut law)
    }

    /// The law writes the device commands (the plant's inputs) directly.
    fn semi_active<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>>(
        &mut self,
        run: SemiRun<'_, '_, '_, M, C, Q, R>,
    ) -> Result<MetricSet, Error> {
        let mut law = Adapter::new(run.plant, &mut *self.0)?;
        run.simulate_commands(&mut law)
    }
}

impl OnQuarterPlant for External<'_> {
    fn run_on<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
    ) -> Result<MetricSet, Error>
    where
        P: Plant<N, Road = RoadSample> + Copy,
    {
        let mut law = Adapter::new(plant, &mut *self.0)?;
        run.simulate(plant, &mut law)
    }
}

/// The external law as a [`Controller`] of plant `P`: fills the measurements, asks the law.
struct Adapter<'l, 'p, P> {
    law: &'l mut dyn ExternalLaw,
    plant: &'p P,
    measured: Vec<f64>,
}

impl<'l, 'p, P> Adapter<'l, 'p, P> {
    fn new<const N: usize>(plant: &'p P, law: &'l mut dyn ExternalLaw) -> Result<Self, Error>
    where
        P: Plant<N>,
    {
        let names = measured_signals(plant);
        law.begin(&names, plant.inputs())?;
        Ok(Self {
            law,
            plant,
            measured: vec![0.0; names.len()],
        })
    }
}

impl<const N: usize, P: Plant<N>> Controller<N, P> for Adapter<'_, '_, P> {
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<P::Input, SimError> {
        let derived = N + self.plant.derived().len();
        self.measured[..N].copy_from_slice(cx.x.as_slice());
        self.plant
            .derived_values(cx.y, &mut self.measured[N..derived]);
        tyre::write_loads(cx.y, &mut self.measured[derived..]);
        let mut u = P::Input::default();
        self.law.update(cx.t, &self.measured, u.as_mut_slice())?;
        Ok(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::run;

    const SCN: &str = r#"
name = "ext"
[sim]
duration = 1.0
dt = 1e-3
[vehicle]
model = "quarter-car"
[road]
kind = "bump"
height = 0.05
length = 1.0
speed = 10.0
start = 0.2
[controller]
kind = "skyhook"
rate = 500.0
"#;

    /// Sky-hook written outside the engine, reading `z_s_dot` by name.
    struct Sky {
        c_sky: f64,
        velocity: usize,
        calls: usize,
    }

    impl ExternalLaw for Sky {
        fn begin(
            &mut self,
            measured: &[SignalInfo],
            commands: &[SignalInfo],
        ) -> Result<(), SimError> {
            assert_eq!(commands.len(), 1);
            self.velocity = measured.iter().position(|s| s.name == "z_s_dot").unwrap();
            Ok(())
        }
        fn update(
            &mut self,
            _t: f64,
            measured: &[f64],
            command: &mut [f64],
        ) -> Result<(), SimError> {
            self.calls += 1;
            command[0] = -self.c_sky * measured[self.velocity];
            Ok(())
        }
    }

    /// The same law outside and as the registry's kind: the same metrics, bit for bit, and
    /// one call per controller sample (500 Hz over 1 s, both ends).
    #[test]
    fn external_skyhook_equals_the_kind() {
        let scn = Scenario::parse(SCN, None).unwrap();
        let want = run(&scn, &mut [], &mut Hooks::default()).unwrap();
        let mut law = Sky {
            c_sky: 3000.0,
            velocity: 0,
            calls: 0,
        };
        let got = run_external(&scn, &mut law, &mut [], &mut Hooks::default()).unwrap();
        assert_eq!(got.as_slice(), want.as_slice());
        assert_eq!(law.calls, 501);
    }

    /// Karnopp's on–off sky-hook written outside, commanding a CDC damper's coefficient.
    struct OnOff {
        range: (f64, f64),
        velocities: (usize, usize),
    }

    impl ExternalLaw for OnOff {
        fn begin(
            &mut self,
            measured: &[SignalInfo],
            commands: &[SignalInfo],
        ) -> Result<(), SimError> {
            assert_eq!((commands[0].name, commands[0].unit), ("c_cmd_1", "N s/m"));
            let at = |n: &str| measured.iter().position(|s| s.name == n).unwrap();
            self.velocities = (at("z_s_dot"), at("z_u_dot"));
            Ok(())
        }
        fn update(
            &mut self,
            _t: f64,
            measured: &[f64],
            command: &mut [f64],
        ) -> Result<(), SimError> {
            let (vs, vu) = (measured[self.velocities.0], measured[self.velocities.1]);
            let on = 3000.0 * vs * (vs - vu) > 0.0;
            command[0] = if on { self.range.1 } else { self.range.0 };
            Ok(())
        }
    }

    /// On a model with semi-active dampers the external law writes the device command: the
    /// on–off law outside equals `kind = "skyhook-semi"`, bit for bit.
    #[test]
    fn external_semi_active_law_equals_the_kind() {
        let text = SCN
            .replace(
                "model = \"quarter-car\"",
                "model = \"quarter-car\"\ndamper = \"cdc\"\nc_min = 300.0\nc_max = 3000.0\ndamper_bandwidth = 10.0",
            )
            .replace("kind = \"skyhook\"", "kind = \"skyhook-semi\"");
        let scn = Scenario::parse(&text, None).unwrap();
        let want = run(&scn, &mut [], &mut Hooks::default()).unwrap();
        let range = scn.vehicle.damper.unwrap().command_range();
        assert_eq!(range, (300.0, 3000.0));
        let mut law = OnOff {
            range,
            velocities: (0, 0),
        };
        let got = run_external(&scn, &mut law, &mut [], &mut Hooks::default()).unwrap();
        assert_eq!(got.as_slice(), want.as_slice());
    }
}
