//! The plant models a scenario can name (`[vehicle] model`): one [`ModelInfo`] entry each in
//! the `models!` list below, from which the [`Model`] enum, [`MODEL_NAMES`] (the `model`
//! key's choices), [`MULTI_CORNER_MODELS`], [`model_params`], the known-key set and the
//! `susp list` catalogue all derive. Adding a model: its plant in `plant/`, one entry here
//! (a new parameter group is a key table in `keys.rs`, read in `read_params`), the
//! monomorphised arms that name its plant type (`check_step` in `scenario/mod.rs`,
//! `engine/drive.rs` or `engine/multi_corner.rs`, `linear/scenario.rs`), its tests.

use super::keys::{
    self, CAR_PARAMS, CORNER_ACTUATOR, FORCE_ACTUATOR_PARAMS, FULL_CAR_PARAMS, HALF_CAR_PARAMS,
    HYD_PARAMS, HYD_PLANT, Key, mr_damper, physics, semi_active,
};
use crate::plant::corner_actuator::FORCE_STATES;
use crate::plant::{force_actuator, full_car, half_car, hydraulic, quarter_car};
use crate::signal::SignalInfo;

/// What the scenario reader, the catalogue and the logs know of one plant model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// `[vehicle] model = "…"`.
    pub name: &'static str,
    /// What the model is (`susp list`).
    pub doc: &'static str,
    /// Its `[vehicle]` parameter key groups (after `model` and `preset`): what a scenario may
    /// override and `[perturbation]` may vary.
    pub params: &'static [&'static [Key]],
    /// Its states in state order (that of the logs' `/plant`, `susp linearize` and
    /// `kind = "state-feedback"`'s gain columns), without the corner actuators' lag states.
    pub states: &'static [SignalInfo],
    /// The lag states (one actuator force per corner, N) appended to `states` when its corner
    /// actuators lag (`actuator_tau > 0`): the linear quarter car's and the multi-corner
    /// models'; none for the hydraulic quarter cars, which model their own actuator.
    pub lag_states: &'static [SignalInfo],
    /// Its inputs: what a controller commands, one per actuator.
    pub inputs: &'static [SignalInfo],
    /// One actuator and one road input per corner of a body (a [`BodyParams`] model).
    ///
    /// [`BodyParams`]: super::BodyParams
    pub multi_corner: bool,
    /// The preset its parameters start from when `[vehicle] preset` is absent.
    pub default_preset: &'static str,
}

/// Declares the models: one `Variant => ModelInfo` line a model. The enum's discriminant is
/// the entry's index in [`MODELS`], so [`Model::info`] is an array access.
macro_rules! models {
    ($($(#[$attr:meta])* $variant:ident => $info:expr),* $(,)?) => {
        /// Plant model: one variant an entry of [`MODELS`], in its order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Model {
            $($(#[$attr])* $variant,)*
        }

        /// Every model, in the order of the `model` key's choices and of `susp list`.
        pub const MODELS: &[ModelInfo] = &[$($info),*];

        impl Model {
            /// Every model, in the order of [`MODELS`].
            pub const ALL: [Model; MODELS.len()] = [$(Model::$variant),*];
        }
    };
}

models! {
    /// Linear quarter car with an ideal force actuator.
    QuarterCar => ModelInfo {
        name: "quarter-car",
        doc: "linear 2-DOF quarter car, one force actuator between body and wheel, ideal unless the actuator_* keys add saturation, lag and rate limit (input: force, N)",
        params: &[CAR_PARAMS, CORNER_ACTUATOR, physics::SUSPENSION, semi_active::DAMPER, mr_damper::MR],
        states: &quarter_car::CAR_STATES,
        lag_states: FORCE_STATES.split_at(1).0,
        inputs: &quarter_car::FORCE_INPUT,
        multi_corner: false,
        default_preset: "alleyne-hedrick",
    },
    /// Quarter car with the electro-hydraulic actuator.
    Hydraulic => ModelInfo {
        name: "quarter-car-hydraulic",
        doc: "quarter car with the 6-state electro-hydraulic actuator (input: valve command, m)",
        params: &[CAR_PARAMS, HYD_PARAMS, HYD_PLANT, physics::VALVE, physics::SUSPENSION],
        states: &hydraulic::STATES,
        lag_states: &[],
        inputs: &hydraulic::VALVE_INPUT,
        multi_corner: false,
        default_preset: "alleyne-hedrick",
    },
    /// Quarter car with the fast-valve force actuator (Zhang et al. 2007).
    ForceActuator => ModelInfo {
        name: "quarter-car-force-actuator",
        doc: "quarter car with the fast-valve hydraulic force actuator, 5 states (input: valve opening, m; Zhang et al. 2007)",
        params: &[CAR_PARAMS, FORCE_ACTUATOR_PARAMS, physics::VALVE, physics::SUSPENSION],
        states: &force_actuator::STATES,
        lag_states: &[],
        inputs: &force_actuator::VALVE_INPUT,
        multi_corner: false,
        default_preset: "alleyne-hedrick",
    },
    /// 7-DOF full vehicle (IFAC 2008).
    FullCar => ModelInfo {
        name: "full-car",
        doc: "7-DOF full vehicle (heave, pitch, roll, four wheels) with sin θ / sin φ corner kinematics, one force actuator per corner, ideal unless the actuator_* keys add saturation, lag and rate limit (inputs: force_1..4, N)",
        params: &[FULL_CAR_PARAMS, CORNER_ACTUATOR, physics::SUSPENSION, semi_active::DAMPER, mr_damper::MR],
        states: &full_car::STATES,
        lag_states: &FORCE_STATES,
        inputs: &full_car::FORCE_INPUTS_4,
        multi_corner: true,
        default_preset: "ifac-2008",
    },
    /// 4-DOF pitch-plane half car.
    HalfCar => ModelInfo {
        name: "half-car",
        doc: "4-DOF pitch-plane half car (heave, pitch, front and rear wheels), one force actuator per corner, ideal unless the actuator_* keys add saturation, lag and rate limit (inputs: force_1, force_2, N)",
        params: &[HALF_CAR_PARAMS, CORNER_ACTUATOR, physics::SUSPENSION, semi_active::DAMPER, mr_damper::MR],
        states: &half_car::STATES,
        lag_states: FORCE_STATES.split_at(2).0,
        inputs: &half_car::INPUTS,
        multi_corner: true,
        default_preset: "ifac-2008-half",
    },
}

impl Model {
    /// The model's entry of [`MODELS`].
    pub fn info(self) -> &'static ModelInfo {
        &MODELS[self as usize]
    }

    /// The model of scenario name `name` (`[vehicle] model`).
    pub fn from_name(name: &str) -> Option<Model> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Scenario name.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The model's states in its state order ([`ModelInfo::states`]), without the corner
    /// actuators' lag states, which a multi-corner model with `actuator_tau > 0` appends
    /// ([`Model::lag_states`]).
    pub fn states(self) -> &'static [SignalInfo] {
        self.info().states
    }

    /// The lag states a model appends to [`Model::states`] when its actuators lag.
    pub fn lag_states(self) -> &'static [SignalInfo] {
        self.info().lag_states
    }

    /// The model's inputs: what a controller commands, one per actuator.
    pub fn inputs(self) -> &'static [SignalInfo] {
        self.info().inputs
    }

    /// Whether the model has one actuator and one road input per corner of a body.
    pub fn multi_corner(self) -> bool {
        self.info().multi_corner
    }
}

/// Model names, in the order of [`MODELS`] (the `model` key's choices).
pub const MODEL_NAMES: &[&str] = &keys::names!(MODELS);

/// Multi-corner models (one actuator and one road input per corner), in the order of
/// [`MODELS`].
pub const MULTI_CORNER_MODELS: &[&str] = &{
    const LEN: usize = {
        let (mut n, mut i) = (0, 0);
        while i < MODELS.len() {
            n += MODELS[i].multi_corner as usize;
            i += 1;
        }
        n
    };
    let mut out = [""; LEN];
    let (mut n, mut i) = (0, 0);
    while i < MODELS.len() {
        if MODELS[i].multi_corner {
            out[n] = MODELS[i].name;
            n += 1;
        }
        i += 1;
    }
    out
};

/// The `[vehicle]` parameter key groups of model `name` ([`ModelInfo::params`]; none for a
/// name that is no model).
pub fn model_params(name: &str) -> &'static [&'static [Key]] {
    MODELS
        .iter()
        .find(|m| m.name == name)
        .map_or(&[], |m| m.params)
}

#[cfg(test)]
mod tests {
    use super::{MODEL_NAMES, MODELS, MULTI_CORNER_MODELS, Model, model_params};

    #[test]
    fn the_model_lists_derive_from_the_table() {
        let names: Vec<&str> = MODELS.iter().map(|m| m.name).collect();
        assert_eq!(names, MODEL_NAMES);
        let multi: Vec<&str> = MODELS
            .iter()
            .filter(|m| m.multi_corner)
            .map(|m| m.name)
            .collect();
        assert_eq!(multi, MULTI_CORNER_MODELS);
        assert_eq!(Model::ALL.len(), MODELS.len());
        for (i, m) in Model::ALL.into_iter().enumerate() {
            assert_eq!(m.info(), &MODELS[i]);
            assert_eq!(Model::from_name(m.name()), Some(m));
            assert_eq!(model_params(m.name()), MODELS[i].params);
            // A lagging actuator has one force state per input.
            let lag = m.lag_states().len();
            assert!(lag == 0 || lag == m.inputs().len(), "{}", m.name());
        }
        assert_eq!(Model::from_name("quarter"), None);
        assert!(model_params("quarter").is_empty());
    }
}
