//! The controller registry: every `[controller] kind` a scenario can name.
//!
//! Each file here is one kind (or one family of kinds that share keys and a design) and owns
//! everything about it: its keys (name, unit, range, default, doc), its parser, the design the
//! parser validates and keeps, and how the engine builds and runs its law on each model it
//! drives — the `Law` trait. The list at the bottom (`registry!`) is the one place that names
//! them all; the [`ControllerKind`] enum, the `kind` key's choices, the `susp list` catalogue, the
//! known-key set and the dispatch of single runs, sweep lanes and the multi-corner models are all
//! derived from it, and so is `susp linearize` (a linear kind says how it closes the loop:
//! `Law::linear_quarter`, `Law::linear_corners`). A law written once for every corner model
//! (sky-hook) gives `Law::corner_law` instead of the per-model arms. Adding a controller: its
//! law in `control/`, its file here, one line in the list, its tests.

mod alleyne_hedrick;
mod backstepping;
mod hashemipour;
mod hinf;
mod lq;
mod open_loop;
mod passive;
mod semi_active;
mod skyhook;
mod state_feedback;
mod two_loop;

pub use alleyne_hedrick::ForceTrackingSpec;
pub use backstepping::BacksteppingSpec;
pub use hashemipour::HashemipourSpec;
pub use hinf::HinfSpec;
pub use lq::{ForceLoop, LqDesign, LqProblem, LqSpec};
pub use open_loop::OpenLoopSpec;
pub use passive::PassiveSpec;
pub use semi_active::SemiActiveSpec;
pub use skyhook::SkyhookSpec;
pub use state_feedback::StateFeedbackSpec;
pub use two_loop::{OuterDesign, TwoLoopSpec};

use super::FIXED_GROUPS;
use super::keys::{ControllerInfo, Default, Key, choice, pos};
use super::reader::Table;
use super::{ScenarioError, Sim, Vehicle};
use crate::control::{Controller, Passive};
use crate::engine::lanes::{LANES, LaneResults};
use crate::engine::{
    CornerRun, Error, Hooks, OnQuarterCar, QuarterRun, RoadFn, RoadValues, SemiPlant, SemiRun,
};
use crate::linear::{CornerLinear, LinearError, LinearModel, QuarterLinear};
use crate::metrics::MetricSet;
use crate::plant::{CornerModel, MultiCorner, Plant, RoadSample};
use crate::signal::InputVector;

use super::Scenario;

/// What a kind's parser knows besides its own keys.
#[derive(Debug, Clone, Copy)]
pub struct ParseCx<'a> {
    /// The simulated vehicle. A kind with a nominal model (`ControllerInfo::nominal`) reads
    /// of it only its model, its corner actuators and whether it has a semi-active damper: a
    /// study's sample that changes other `[vehicle]` values keeps the design
    /// (`perturbation.rs`, `Edit::kept_controller`).
    pub vehicle: &'a Vehicle,
    /// The controller's nominal model: the `[controller]` preset and parameters for a kind that
    /// carries one (`ControllerInfo::nominal`), else a copy of the vehicle.
    pub nominal: &'a Vehicle,
    /// `[sim]`.
    pub sim: &'a Sim,
    /// `[controller] rate`, Hz (None: every grid step).
    pub rate: Option<f64>,
}

impl ParseCx<'_> {
    /// The controller's sample rate, Hz.
    pub fn rate_hz(&self) -> f64 {
        self.rate.unwrap_or(1.0 / self.sim.dt)
    }

    /// The controller's sample period, s.
    pub fn period(&self) -> f64 {
        self.rate.map_or(self.sim.dt, |r| 1.0 / r)
    }
}

/// A controller kind: its keys and parser, and how the engine runs the law it designs.
///
/// A kind implements the runs of the models its [`ControllerInfo::models`] list; the others keep
/// the default, an [`Error::Unsupported`] that only a scenario assembled by hand can reach.
pub(crate) trait Law: Sized + Clone + PartialEq + core::fmt::Debug {
    /// The kinds this type reads (`kind = "…"`; one, or a family sharing keys and a design),
    /// with their docs, models and keys, in the order `susp list` shows them.
    const KINDS: &'static [ControllerInfo];

    /// Reads `[controller]` for `kind` (one of [`Law::KINDS`]); a design solved while
    /// validating (a Riccati equation, a Kalman gain) is kept in the result for the engine.
    fn parse(kind: &str, t: &mut Table<'_, '_>, cx: &ParseCx<'_>) -> Result<Self, ScenarioError>;

    /// The `kind` this design was read from (a family of kinds overrides it).
    fn name(&self) -> &'static str {
        Self::KINDS.first().map_or("", |k| k.name)
    }

    /// A law written once for every corner model ([`CornerModel`]: the quarter car and the
    /// multi-corner models), built on `nominal`, the controller's model of the plant. A kind
    /// that has one needs no `quarter` or `corners` of its own: their defaults run it (and,
    /// with [`Law::LINEAR_CORNER_LAW`], so do `linear_quarter` and `linear_corners`). None:
    /// the kind runs through its own arms.
    fn corner_law<const N: usize, const C: usize, P: CornerModel<N, C>>(
        &self,
        _nominal: P,
    ) -> Option<impl Controller<N, P> + Clone> {
        None::<Passive>
    }

    /// Whether [`Law::corner_law`] is a static linear feedback (its loop can be linearised).
    const LINEAR_CORNER_LAW: bool = false;

    /// Runs the law on a one-corner (quarter-car) model (default: the [`Law::corner_law`] on
    /// the linear quarter car behind its corner actuator).
    fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        run.on_quarter_car(&mut CornerLawOnCar(self))
    }

    /// Runs the law on a multi-corner model (default: the [`Law::corner_law`]).
    fn corners<const N: usize, const C: usize, P>(
        &self,
        run: CornerRun<'_, '_, '_, N, C, P>,
    ) -> Result<MetricSet, Error>
    where
        P: MultiCorner<N, C>,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default + RoadValues,
    {
        let name = self.name();
        run.simulate_corner_law(name, |nominal| self.corner_law(nominal))
    }

    /// Whether the kind's laws command semi-active dampers (`[vehicle] damper` other than
    /// "passive"): it then runs through [`Law::semi_active`] on every model, and the parser
    /// refuses it without such a damper and every other kind with one.
    const SEMI_ACTIVE: bool = false;

    /// Runs the law on a model with semi-active dampers in its struts (the quarter car is its
    /// one-corner case): `run.simulate(law)` with a
    /// [`SemiActiveLaw`](crate::control::semi_active::SemiActiveLaw).
    fn semi_active<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>>(
        &self,
        run: SemiRun<'_, '_, '_, M, C, Q, R>,
    ) -> Result<MetricSet, Error> {
        Err(run.unsupported(self.name()))
    }

    /// Runs a group of sweep samples (scenarios equal but for the vehicle's parameters) side by
    /// side in one loop ([`crate::engine::lanes`]); None when the kind does not, and the sweep
    /// runs them one by one.
    fn lanes(&self, _scns: &[Scenario; LANES], _hooks: &mut Hooks<'_>) -> Option<LaneResults> {
        None
    }

    /// The loop this law closes on a quarter-car model, linearised at rest (`susp linearize`);
    /// None: the law is not linear (default: a linear [`Law::corner_law`] on the linear car).
    fn linear_quarter(&self, lin: &QuarterLinear) -> Option<Result<LinearModel, LinearError>> {
        let law = self
            .corner_law(lin.car)
            .filter(|_| Self::LINEAR_CORNER_LAW)?;
        Some(lin.closed(self.name(), move || law.clone()))
    }

    /// The loop this law closes on a multi-corner model, linearised at rest; None: the law is
    /// not linear (default: a linear [`Law::corner_law`] on the nominal model).
    fn linear_corners<const N: usize, const C: usize, P>(
        &self,
        lin: &CornerLinear<'_, N, C, P>,
    ) -> Option<Result<LinearModel, LinearError>>
    where
        P: MultiCorner<N, C> + Copy,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default,
    {
        let law = self
            .corner_law(lin.nominal)
            .filter(|_| Self::LINEAR_CORNER_LAW)?;
        Some(lin.closed(self.name(), move || law.clone()))
    }
}

/// A kind's [`Law::corner_law`] on the quarter car's plant, built on its nominal model.
struct CornerLawOnCar<'a, L>(&'a L);

impl<L: Law> OnQuarterCar for CornerLawOnCar<'_, L> {
    fn run_on_car<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
        nominal: P,
    ) -> Result<MetricSet, Error>
    where
        P: CornerModel<N, 1> + Plant<N, Road = RoadSample>,
    {
        match self.0.corner_law(nominal) {
            Some(mut law) => run.simulate(plant, &mut law),
            None => Err(run.unsupported(self.0.name())),
        }
    }
}

/// `a` then each of `rest`: the registry's kind lists as one array (N, the total, checked at
/// compile time).
const fn concat<const N: usize>(lists: &[&[ControllerInfo]]) -> [ControllerInfo; N] {
    let mut out = [lists[0][0]; N];
    let (mut i, mut l) = (0, 0);
    while l < lists.len() {
        let mut k = 0;
        while k < lists[l].len() {
            out[i] = lists[l][k];
            i += 1;
            k += 1;
        }
        l += 1;
    }
    assert!(i == N, "concat: N must be the total length");
    out
}

/// Declares the registry: one `Variant(Type)` line a [`Law`] type.
macro_rules! registry {
    ($($variant:ident($ty:ty)),* $(,)?) => {
        /// `[controller] kind` and its validated parameters and design: one variant a
        /// `Law` type of the registry.
        #[derive(Debug, Clone, PartialEq)]
        pub enum ControllerKind {
            $(
                #[allow(missing_docs)]
                $variant($ty),
            )*
        }

        /// Every controller kind, in the order `susp list` shows them.
        pub const CONTROLLERS: &[ControllerInfo] =
            &concat::<{ 0 $(+ <$ty as Law>::KINDS.len())* }>(&[$(<$ty as Law>::KINDS),*]);

        /// The kinds that command semi-active dampers (`Law::SEMI_ACTIVE`).
        pub const SEMI_ACTIVE_KINDS: &[&str] = &{
            const LISTS: &[(&[ControllerInfo], bool)] = &[$((<$ty as Law>::KINDS, <$ty as Law>::SEMI_ACTIVE)),*];
            const LEN: usize = {
                let (mut n, mut l) = (0, 0);
                while l < LISTS.len() {
                    if LISTS[l].1 {
                        n += LISTS[l].0.len();
                    }
                    l += 1;
                }
                n
            };
            let mut out = [""; LEN];
            let (mut i, mut l) = (0, 0);
            while l < LISTS.len() {
                let mut k = 0;
                while LISTS[l].1 && k < LISTS[l].0.len() {
                    out[i] = LISTS[l].0[k].name;
                    i += 1;
                    k += 1;
                }
                l += 1;
            }
            out
        };

        impl ControllerKind {
            /// The `kind` of the scenario.
            pub fn name(&self) -> &'static str {
                match self {
                    $(Self::$variant(law) => law.name(),)*
                }
            }

            /// Reads `[controller]` of `kind` (a name of [`CONTROLLERS`]).
            pub(crate) fn parse(
                kind: &str,
                t: &mut Table<'_, '_>,
                cx: &ParseCx<'_>,
            ) -> Result<Self, ScenarioError> {
                $(
                    if <$ty as Law>::KINDS.iter().any(|k| k.name == kind) {
                        return Ok(Self::$variant(<$ty as Law>::parse(kind, t, cx)?));
                    }
                )*
                unreachable!("the `kind` key's choices are the registry's names")
            }

            /// Runs the law on a one-corner model: the dispatch point of every single run.
            pub(crate) fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
                match self {
                    $(Self::$variant(law) => law.quarter(run),)*
                }
            }

            /// Runs the law on a multi-corner model.
            pub(crate) fn corners<const N: usize, const C: usize, P>(
                &self,
                run: CornerRun<'_, '_, '_, N, C, P>,
            ) -> Result<MetricSet, Error>
            where
                P: MultiCorner<N, C>,
                [f64; C]: InputVector,
                [RoadSample; C]: core::default::Default + RoadValues,
            {
                match self {
                    $(Self::$variant(law) => law.corners(run),)*
                }
            }

            /// Runs the law on a model with semi-active dampers.
            pub(crate) fn semi_active<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>>(
                &self,
                run: SemiRun<'_, '_, '_, M, C, Q, R>,
            ) -> Result<MetricSet, Error> {
                match self {
                    $(Self::$variant(law) => law.semi_active(run),)*
                }
            }

            /// The linearised loop on a quarter-car model, when the law is linear.
            pub(crate) fn linear_quarter(
                &self,
                lin: &QuarterLinear,
            ) -> Option<Result<LinearModel, LinearError>> {
                match self {
                    $(Self::$variant(law) => law.linear_quarter(lin),)*
                }
            }

            /// The linearised loop on a multi-corner model, when the law is linear.
            pub(crate) fn linear_corners<const N: usize, const C: usize, P>(
                &self,
                lin: &CornerLinear<'_, N, C, P>,
            ) -> Option<Result<LinearModel, LinearError>>
            where
                P: MultiCorner<N, C> + Copy,
                [f64; C]: InputVector,
                [RoadSample; C]: core::default::Default,
            {
                match self {
                    $(Self::$variant(law) => law.linear_corners(lin),)*
                }
            }

            /// Runs a group of sweep samples side by side, when the kind does.
            pub(crate) fn lanes(
                &self,
                scns: &[Scenario; LANES],
                hooks: &mut Hooks<'_>,
            ) -> Option<LaneResults> {
                match self {
                    $(Self::$variant(law) => law.lanes(scns, hooks),)*
                }
            }
        }
    };
}

registry! {
    Passive(PassiveSpec),
    Skyhook(SkyhookSpec),
    OpenLoop(OpenLoopSpec),
    Hashemipour(HashemipourSpec),
    ForceTracking(ForceTrackingSpec),
    Lq(LqSpec),
    Hinf(HinfSpec),
    StateFeedback(StateFeedbackSpec),
    Backstepping(BacksteppingSpec),
    TwoLoop(TwoLoopSpec),
    SemiActive(SemiActiveSpec),
}

/// Whether `kind` commands semi-active dampers.
pub fn is_semi_active(kind: &str) -> bool {
    SEMI_ACTIVE_KINDS.contains(&kind)
}

/// Controller kinds (the names of [`CONTROLLERS`], as the `kind` key's choices).
pub const CONTROLLER_KINDS: &[&str] = &super::keys::names!(CONTROLLERS);

/// `[controller]` keys common to every kind.
pub const CONTROLLER: &[Key] = &[
    choice(
        "kind",
        CONTROLLER_KINDS,
        Default::Str("passive"),
        "control law",
    ),
    pos(
        "rate",
        "Hz",
        1e7,
        Default::Optional,
        "sample rate with zero-order hold (default: every step; 1/dt must be a multiple)",
    ),
];

/// Whether `name` is a key of any table, model, road or controller kind: tells a misspelt key from a
/// key of another table or kind.
pub fn is_known(name: &str) -> bool {
    let models = super::MODELS.iter().flat_map(|m| m.params.iter().copied());
    let kinds = CONTROLLERS.iter().map(|c| c.keys);
    let roads = super::ROADS.iter().map(|r| r.keys);
    FIXED_GROUPS
        .iter()
        .copied()
        .chain([CONTROLLER])
        .chain(models)
        .chain(roads)
        .chain(kinds)
        .any(|g| g.iter().any(|k| k.name == name))
}

#[cfg(test)]
mod tests {
    use super::{CONTROLLER_KINDS, CONTROLLERS, is_known};

    #[test]
    fn known_keys_come_from_every_table_model_and_kind() {
        for name in [
            "name",
            "dt",
            "window",
            "actuator_tau",
            "tau",
            "switch_gain",
            "kappa_4",
            "front_start",
            "class_level",
        ] {
            assert!(is_known(name), "{name}");
        }
        assert!(!is_known("dtt"));
    }

    #[test]
    fn controller_kinds_are_the_registry_names() {
        let names: Vec<&str> = CONTROLLERS.iter().map(|c| c.name).collect();
        assert_eq!(names, CONTROLLER_KINDS);
    }
}
