//! `kind = "state-feedback"`: u = sat(−K (x − x_rest(r)) − K_r ρ) with the gain K given in the
//! file ([`StateFeedback`]), on every model with an actuator: one row per input of the model, one
//! column per state in the model's order (`susp list --model NAME`), the lag states of lagging
//! corner actuators included; the optional `feedforward` K_r has one row per input and, per
//! wheel, a column of its road height and one of its road velocity (ρ = (z_r1, z_r1', …, z_rC,
//! z_rC'), the order of `susp linearize`'s road inputs).

use nalgebra::SMatrix;

use super::{Law, ParseCx};
use crate::control::StateFeedback;
use crate::engine::{CornerRun, Error, OnQuarterPlant, QuarterRun, RoadValues};
use crate::linear::{CornerLinear, LinearError, LinearModel, QuarterLinear};
use crate::metrics::MetricSet;
use crate::plant::{MultiCorner, Plant, RoadSample, Wheels};
use crate::scenario::keys::{ControllerInfo, Default, Key, Kind, key, pos};
use crate::scenario::reader::Table;
use crate::scenario::{Model, ScenarioError};
use crate::signal::InputVector;

/// The largest state count of a model (the full car with lagging actuators).
const MAX_STATES: usize = 18;

/// `kind = "state-feedback"`.
pub const CTRL_STATE_FEEDBACK: &[Key] = &[
    Key {
        name: "gain",
        unit: "",
        kind: Kind::Matrix {
            max_rows: crate::plant::MAX_CORNERS,
            max_cols: MAX_STATES,
        },
        default: Default::Required,
        doc: "state-feedback gain K, u = −K (x − x_rest(r)): one row per model input, one column per state in the model's order (`susp list --model NAME`), in input units per state unit",
    },
    pos(
        "u_max",
        "",
        1e9,
        Default::Optional,
        "command limit ±u_max in the model input's unit (N for a force, m for a valve command); default: none",
    ),
    Key {
        name: "feedforward",
        unit: "",
        kind: Kind::Matrix {
            max_rows: crate::plant::MAX_CORNERS,
            max_cols: 2 * crate::plant::MAX_CORNERS,
        },
        default: Default::Optional,
        doc: "road feed-forward K_r, u = −K (x − x_rest(r)) − K_r ρ with ρ = (z_r1, z_r1', …, z_rC, z_rC') (the order of susp linearize's road inputs): one row per model input, per wheel a column of its road height (input units per m) and one of its road velocity (per m/s); default: none",
    },
];

const NAME: &str = "state-feedback";

/// `kind = "state-feedback"`: the gain, row-major, and the command limit.
#[derive(Debug, Clone, PartialEq)]
pub struct StateFeedbackSpec {
    /// K row by row: `inputs` rows of the model's state count each.
    pub gain: Vec<f64>,
    /// Rows of K (the model's inputs).
    pub inputs: usize,
    /// Command limit (∞: none), in the model input's unit.
    pub u_max: f64,
    /// K_r row by row (`inputs` rows of 2 `inputs` columns: each wheel's height and velocity),
    /// when given.
    pub feedforward: Option<Vec<f64>>,
}

impl StateFeedbackSpec {
    /// K as a C × N matrix; an error if the parser validated another shape (a scenario
    /// assembled by hand).
    fn gain<const C: usize, const N: usize>(&self) -> Result<SMatrix<f64, C, N>, Error> {
        if self.inputs != C || self.gain.len() != C * N {
            return Err(Error::Design(NAME));
        }
        Ok(SMatrix::from_row_slice(&self.gain))
    }

    fn law<const N: usize, const C: usize, P>(
        &self,
        plant: &P,
    ) -> Result<StateFeedback<N, C>, Error>
    where
        P: Plant<N>,
        P::Road: Wheels,
    {
        let law = StateFeedback::new(plant, self.gain()?, self.u_max);
        let Some(kr) = &self.feedforward else {
            return Ok(law);
        };
        if kr.len() != 2 * C * C {
            return Err(Error::Design(NAME));
        }
        let row = |i: usize| &kr[i * 2 * C..(i + 1) * 2 * C];
        let heights = SMatrix::<f64, C, C>::from_fn(|i, j| row(i)[2 * j]);
        let velocities = SMatrix::<f64, C, C>::from_fn(|i, j| row(i)[2 * j + 1]);
        Ok(law.with_feedforward(heights, velocities))
    }
}

impl OnQuarterPlant for &StateFeedbackSpec {
    fn run_on<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
    ) -> Result<MetricSet, Error>
    where
        P: Plant<N, Road = RoadSample> + Copy,
    {
        let mut law = self.law::<N, 1, _>(plant)?;
        run.simulate(plant, &mut law)
    }
}

/// "a × b" of a row count and a column count.
fn shape(rows: usize, cols: usize) -> String {
    format!("{rows} × {cols}")
}

/// The names of `signals`, comma separated.
fn names(signals: &[crate::signal::SignalInfo]) -> String {
    signals
        .iter()
        .map(|s| s.name)
        .collect::<Vec<_>>()
        .join(", ")
}

impl Law for StateFeedbackSpec {
    const KINDS: &'static [ControllerInfo] = &[ControllerInfo {
        name: NAME,
        doc: "full-state feedback u = sat(−K (x − x_rest(r)) − K_r ρ) with a given gain K (e.g. from susp.lqr on susp.linearize's model), x relative to the rest state on the road under the wheels, as the lqr law, and an optional road feed-forward K_r",
        models: &[
            "quarter-car",
            "quarter-car-force-actuator",
            "quarter-car-hydraulic",
            "full-car",
            "half-car",
        ],
        keys: CTRL_STATE_FEEDBACK,
        nominal: false,
    }];

    fn parse(_: &str, t: &mut Table<'_, '_>, cx: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        let rows = t
            .matrix(key!(CTRL_STATE_FEEDBACK, "gain"))?
            .expect("gain is required");
        let states = cx.vehicle.states();
        let inputs = cx.vehicle.model.inputs();
        let (r, c) = (rows.len(), rows[0].len());
        if r != inputs.len() || c != states.len() {
            let model = cx.vehicle.model.name();
            let lag = if cx.vehicle.actuator.lagged() {
                " (with the lag states of its actuators, actuator_tau > 0)"
            } else {
                ""
            };
            return Err(t.error(
                "gain",
                format!(
                    "gain is {} but model \"{model}\"{lag} needs {}: one row per input ({}), one column per state ({})",
                    shape(r, c),
                    shape(inputs.len(), states.len()),
                    names(inputs),
                    names(&states),
                ),
                Some(format!("`susp list --model {model}` prints the state order")),
            ));
        }
        let u_max = t.real(key!(CTRL_STATE_FEEDBACK, "u_max"), None)?;
        let feedforward = t.matrix(key!(CTRL_STATE_FEEDBACK, "feedforward"))?;
        if let Some(kr) = &feedforward {
            // Every model has one wheel per input.
            let wheels = inputs.len();
            let (fr, fc) = (kr.len(), kr[0].len());
            if fr != inputs.len() || fc != 2 * wheels {
                let model = cx.vehicle.model.name();
                let columns = (1..=wheels).flat_map(|j| [format!("z_r{j}"), format!("z_r{j}'")]);
                return Err(t.error(
                    "feedforward",
                    format!(
                        "feedforward is {} but model \"{model}\" needs {}: one row per input ({}), per wheel ({wheels}) a column of its road height and one of its road velocity ({})",
                        shape(fr, fc),
                        shape(inputs.len(), 2 * wheels),
                        names(inputs),
                        columns.collect::<Vec<_>>().join(", "),
                    ),
                    None,
                ));
            }
        }
        Ok(Self {
            gain: rows.concat(),
            inputs: r,
            u_max: u_max.unwrap_or(f64::INFINITY),
            feedforward: feedforward.map(|kr| kr.concat()),
        })
    }

    fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        run.on_model_plant(&mut &*self)
    }

    fn corners<const N: usize, const C: usize, P>(
        &self,
        run: CornerRun<'_, '_, '_, N, C, P>,
    ) -> Result<MetricSet, Error>
    where
        P: MultiCorner<N, C>,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default + RoadValues,
    {
        let mut law = self.law::<N, C, _>(run.plant)?;
        run.simulate(&mut law)
    }

    /// A static linear law: on the linear quarter car its closed loop (the actuator models'
    /// loops are not linearised by `susp linearize`).
    fn linear_quarter(&self, lin: &QuarterLinear) -> Option<Result<LinearModel, LinearError>> {
        (lin.name == Model::QuarterCar.name()).then(|| match self.law::<4, 1, _>(&lin.car) {
            Ok(law) => lin.closed(NAME, || law),
            Err(_) => Err(LinearError::Design(NAME)),
        })
    }

    fn linear_corners<const N: usize, const C: usize, P>(
        &self,
        lin: &CornerLinear<'_, N, C, P>,
    ) -> Option<Result<LinearModel, LinearError>>
    where
        P: MultiCorner<N, C> + Copy,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default,
    {
        Some(match self.law::<N, C, _>(lin.plant) {
            Ok(law) => lin.closed(NAME, || law),
            Err(_) => Err(LinearError::Design(NAME)),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::engine::{Hooks, run};
    use crate::scenario::Scenario;

    fn scenario(model: &str, controller: &str) -> Scenario {
        let text = format!(
            "name = \"sf\"\n[sim]\nduration = 0.5\ndt = 1e-4\n[vehicle]\nmodel = \"{model}\"\n\
             [road]\nkind = \"bump\"\nheight = 0.05\nlength = 1.0\nspeed = 10.0\nstart = 0.1\n\
             [controller]\n{controller}\n"
        );
        Scenario::parse(&text, None).unwrap()
    }

    /// Sky-hook as a gain on (z_s, z_s', z_u, z_u') is the kind, bit for bit (adding the
    /// zero terms is exact).
    #[test]
    fn skyhook_gain_is_the_skyhook_kind() {
        let sf = scenario(
            "quarter-car",
            "kind = \"state-feedback\"\ngain = [[0.0, 3000.0, 0.0, 0.0]]",
        );
        let sky = scenario("quarter-car", "kind = \"skyhook\"\nc_sky = 3000.0");
        let got = run(&sf, &mut [], &mut Hooks::default()).unwrap();
        let want = run(&sky, &mut [], &mut Hooks::default()).unwrap();
        assert_eq!(got.as_slice(), want.as_slice());
    }

    /// On the actuator models the gain has their state count (5 and 6) and commands the
    /// valve; a zero gain is the open valve at rest: the passive open-loop run.
    #[test]
    fn actuator_models_take_their_own_state_count() {
        for (model, n) in [
            ("quarter-car-force-actuator", 5),
            ("quarter-car-hydraulic", 6),
        ] {
            let zeros = vec!["0.0"; n].join(", ");
            let sf = scenario(
                model,
                &format!("kind = \"state-feedback\"\ngain = [[{zeros}]]"),
            );
            let open = scenario(
                model,
                "kind = \"open-loop\"\nwaveform = \"constant\"\namplitude = 0.0",
            );
            let got = run(&sf, &mut [], &mut Hooks::default()).unwrap();
            let want = run(&open, &mut [], &mut Hooks::default()).unwrap();
            assert_eq!(got.as_slice(), want.as_slice(), "{model}");
        }
    }

    /// A 4-state gain and a road feed-forward on a sine road, z_r = a sin(ω t).
    const SINE: &str = "name = \"ff\"\n[sim]\nduration = 1.0\ndt = 1e-3\n[vehicle]\n\
                        model = \"quarter-car\"\n[road]\nkind = \"sine\"\namplitude = 0.02\n\
                        frequency = 3.0\n[controller]\nkind = \"state-feedback\"\n\
                        gain = [[2000.0, 1500.0, -800.0, 120.0]]\nfeedforward = [[-4000.0, 350.0]]\n";

    /// The same law computed independently, outside the engine: the road from its formula at
    /// the sample time, the quarter car's rest state on it (z_r, 0, z_r, 0), the sum by hand.
    struct ByHand;

    impl crate::engine::external::ExternalLaw for ByHand {
        fn begin(
            &mut self,
            measured: &[crate::signal::SignalInfo],
            _: &[crate::signal::SignalInfo],
        ) -> Result<(), crate::SimError> {
            let names: Vec<&str> = measured[..4].iter().map(|s| s.name).collect();
            assert_eq!(names, ["z_s", "z_s_dot", "z_u", "z_u_dot"]);
            Ok(())
        }
        fn update(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> Result<(), crate::SimError> {
            let w = 2.0 * std::f64::consts::PI * 3.0;
            let (zr, vr) = (0.02 * (w * t).sin(), 0.02 * w * (w * t).cos());
            let k = [2000.0, 1500.0, -800.0, 120.0];
            let dev = [x[0] - zr, x[1], x[2] - zr, x[3]];
            let fb: f64 = k.iter().zip(dev).map(|(k, d)| k * d).sum();
            u[0] = -fb - (-4000.0 * zr + 350.0 * vr);
            Ok(())
        }
    }

    #[test]
    fn feedforward_adds_the_road_terms_to_the_command() {
        let scn = Scenario::parse(SINE, None).unwrap();
        let got = run(&scn, &mut [], &mut Hooks::default()).unwrap();
        let want = crate::engine::external::run_external(
            &scn,
            &mut ByHand,
            &mut [],
            &mut Hooks::default(),
        )
        .unwrap();
        for (a, b) in got.as_slice().iter().zip(want.as_slice()) {
            let (x, y) = (a.value.as_f64(), b.value.as_f64());
            assert!(
                (x - y).abs() <= 1e-10 * x.abs().max(y.abs()),
                "{}: {x} vs {y}",
                a.name
            );
        }
        // The feed-forward moves the run: without it the metrics differ.
        let no_ff = Scenario::parse(
            &SINE.replace("feedforward = [[-4000.0, 350.0]]\n", ""),
            None,
        )
        .unwrap();
        let plain = run(&no_ff, &mut [], &mut Hooks::default()).unwrap();
        assert_ne!(
            plain.get("actuator_force_rms"),
            got.get("actuator_force_rms")
        );
    }

    #[test]
    fn feedforward_of_the_wrong_shape_is_a_located_error() {
        let text = SINE.replace("[[-4000.0, 350.0]]", "[[-4000.0, 350.0, 1.0]]");
        let e = Scenario::parse(&text, Some("ff.toml")).unwrap_err();
        assert_eq!(
            (e.line, e.key.as_str()),
            (14, "controller.feedforward"),
            "{e}"
        );
        assert!(
            e.message.contains("feedforward is 1 × 3")
                && e.message.contains("needs 1 × 2")
                && e.message.contains("z_r1, z_r1'"),
            "{e}"
        );
    }
}
