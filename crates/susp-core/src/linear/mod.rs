//! Linear analysis (std only): the state-space model of a scenario at rest, and its frequency
//! response.
//!
//! - [`jacobian`]: the one linearisation of any [`Plant`] (central differences at rest on a
//!   flat road), shared by the RK4 step check, the multi-corner LQ design and this module.
//! - [`law`]: a static linear law's gains, read off its own `update`.
//! - [`scenario`]: the plant and law a scenario names, as a [`LinearModel`]: the plant alone
//!   (`open_loop`) or closed by a linear law (passive, sky-hook, LQR).
//! - [`hinf_plant`]: the H∞ generalised plant of a linearised vehicle with its weighting
//!   filters, and the design of `kind = "hinf"` on it.
//! - [`frf`]: G(jω) = C (jωI − A)⁻¹ B + D over a frequency grid, with the ISO 2631-1 W_k
//!   weighted gain of the accelerations.
//! - [`sweep`]: the same response of any quarter-car scenario, linear or not, by simulation
//!   (first harmonic on sine roads).
//!
//! The model is
//!
//! ```text
//! x' = A x + B (r, u),   y = C x + D (r, u)
//! ```
//!
//! with the state x of the plant (deviation from rest), the inputs: every wheel's road height
//! z_r (m) and velocity z_r' (m/s), then the actuator command (the plant's input: a force in N
//! or a valve command in m, added to the law's), and the outputs: the plant's logged signals
//! and the dynamic tyre forces. A physical road profile moves height and velocity together
//! (z_r' = jω z_r): [`frf`] combines the two columns.

pub mod frf;
pub mod hinf_plant;
pub mod jacobian;
pub mod law;
pub mod scenario;
pub mod sweep;

pub use nalgebra::{Complex, DMatrix};

pub use frf::{Frf, freq_grid, frequency_response};
pub use jacobian::{PlantJacobians, Wheels, linearise, output_signals};
pub use law::{LawGains, law_gains};
pub use scenario::{CornerLinear, QuarterLinear, linearize};
pub use sweep::{SweepOptions, sine_sweep};

use crate::SimError;
use crate::plant::Plant;
use crate::signal::SignalInfo;

/// A named signal of a linear model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Channel {
    /// Name (`z_s`, `road_height`, `force`, `sprung_accel`, …).
    pub name: String,
    /// SI unit.
    pub unit: String,
    /// What it is.
    pub doc: String,
}

impl From<&SignalInfo> for Channel {
    fn from(s: &SignalInfo) -> Self {
        Self {
            name: s.name.into(),
            unit: s.unit.into(),
            doc: s.doc.into(),
        }
    }
}

/// Why a scenario has no linear model or frequency response.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearError {
    /// The scenario's law is not a static linear feedback.
    #[error(
        "the `{law}` controller is not a linear law: the closed loop is linearised for passive, \
         skyhook, lqr, hinf and open-loop only (the plant alone: --open-loop, open_loop=True; any law: \
         the sine sweep)"
    )]
    NotLinear {
        /// The law's kind.
        law: &'static str,
    },
    /// A closed loop of the linear quarter car behind a lagging or saturating corner actuator:
    /// only its plant is linearised.
    #[error(
        "the `{law}` loop of the quarter car behind a non-ideal actuator (actuator_tau, \
         actuator_force_max, actuator_rate_max) is not linearised: its plant alone is (--open-loop, \
         open_loop=True; the lag state f_1 included); any law: the sine sweep"
    )]
    ActuatedQuarter {
        /// The law's kind.
        law: &'static str,
    },
    /// The law failed at an update about rest.
    #[error("the law failed at rest: {0}")]
    Law(#[from] SimError),
    /// The scenario's stored design is not of its model (a hand-assembled scenario).
    #[error("the {0} design of the scenario is not of its model's size")]
    Design(&'static str),
    /// An input name that the model does not have.
    #[error("unknown input `{name}`; allowed: {}", allowed.join(", "))]
    UnknownInput {
        /// The name asked for.
        name: String,
        /// The names allowed.
        allowed: Vec<String>,
    },
    /// An output name that the model does not have.
    #[error("unknown output `{name}`; allowed: {}", allowed.join(", "))]
    UnknownOutput {
        /// The name asked for.
        name: String,
        /// The names allowed.
        allowed: Vec<String>,
    },
    /// A frequency that is not finite and positive.
    #[error("frequency {0} Hz is not finite and positive")]
    Frequency(f64),
    /// A sine sweep that cannot be run as asked (model, amplitude, frequency against dt).
    #[error("sine sweep: {0}")]
    Sweep(String),
    /// A run of a sine sweep failed (the frequency and the engine's error).
    #[error("sine sweep: {0}")]
    SweepRun(String),
    /// jω is a pole of the model (a pole on the imaginary axis).
    #[error("the model has a pole at {0} Hz on the imaginary axis: its response there is infinite")]
    Pole(f64),
}

/// A linear state-space model (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// The vehicle model's scenario name.
    pub model: &'static str,
    /// The law closing the loop, or None for the plant alone.
    pub law: Option<&'static str>,
    /// Rest values of the states, in their units (all zero for heights from equilibrium).
    pub x0: Vec<f64>,
    /// State matrix (states × states).
    pub a: DMatrix<f64>,
    /// Input matrix (states × inputs).
    pub b: DMatrix<f64>,
    /// Output matrix (outputs × states).
    pub c: DMatrix<f64>,
    /// Feedthrough (outputs × inputs).
    pub d: DMatrix<f64>,
    /// The states.
    pub states: Vec<Channel>,
    /// The inputs: road height and velocity per wheel, then the actuator command.
    pub inputs: Vec<Channel>,
    /// The outputs.
    pub outputs: Vec<Channel>,
    /// Wheels (road inputs come first, two per wheel).
    pub wheels: usize,
}

/// The road inputs of `wheels` wheels: `road_height`, `road_velocity` (one wheel) or
/// `road_height_i`, `road_velocity_i`.
fn road_channels(wheels: usize) -> Vec<Channel> {
    let suffix = |i: usize| {
        if wheels == 1 {
            String::new()
        } else {
            format!("_{}", i + 1)
        }
    };
    let mut out = Vec::with_capacity(2 * wheels);
    for i in 0..wheels {
        let s = suffix(i);
        out.push(Channel {
            name: format!("road_height{s}"),
            unit: "m".into(),
            doc: format!("road height z_r under wheel {}", i + 1),
        });
        out.push(Channel {
            name: format!("road_velocity{s}"),
            unit: "m/s".into(),
            doc: format!("road vertical velocity z_r' under wheel {}", i + 1),
        });
    }
    out
}

impl LinearModel {
    /// The plant alone, linearised at rest ([`linearise`]).
    pub fn plant<const N: usize, P: Plant<N>>(plant: &P, model: &'static str) -> Self
    where
        P::Road: Wheels,
    {
        let j = linearise(plant);
        let wheels = j.b_r.ncols() / 2;
        let mut inputs = road_channels(wheels);
        inputs.extend(plant.inputs().iter().map(Channel::from));
        Self {
            model,
            law: None,
            x0: j.x0.as_slice().to_vec(),
            a: DMatrix::from_fn(N, N, |r, c| j.a[(r, c)]),
            b: concat_columns(&j.b_r, &j.b_u),
            c: j.c.clone(),
            d: concat_columns(&j.d_r, &j.d_u),
            states: plant.states().iter().map(Channel::from).collect(),
            inputs,
            outputs: output_signals(plant).iter().map(Channel::from).collect(),
            wheels,
        }
    }

    /// The loop closed by the static law u = K_x x + K_r r + v, v the command input:
    /// A + B_u K_x, B_r + B_u K_r, C + D_u K_x, D_r + D_u K_r.
    pub fn closed(mut self, law: &'static str, k: &LawGains) -> Self {
        let roads = 2 * self.wheels;
        let m = self.b.ncols() - roads;
        let b_u = self.b.columns(roads, m).into_owned();
        let d_u = self.d.columns(roads, m).into_owned();
        self.a += &b_u * &k.k_x;
        self.c += &d_u * &k.k_x;
        let br = &b_u * &k.k_r;
        let dr = &d_u * &k.k_r;
        let mut b_r = self.b.columns_mut(0, roads);
        b_r += &br;
        let mut d_r = self.d.columns_mut(0, roads);
        d_r += &dr;
        self.law = Some(law);
        self
    }

    /// The loop closed by a dynamic linear law with states ξ_K: u = C_K ξ_K + D_K y_m + v,
    /// ξ_K' = A_K ξ_K + B_K y_m, measuring y_m = C_m x + D_m r (no feedthrough of u: the law
    /// removes its own command from what it measures). The states are extended by ξ_K:
    /// A = [[A + B_u D_K C_m, B_u C_K], [B_K C_m, A_K]], B = [[B_r + B_u D_K D_m, B_u],
    /// [B_K D_m, 0]], C = [C + D_u D_K C_m, D_u C_K], D_r + D_u D_K D_m.
    pub fn closed_dynamic(mut self, law: &'static str, k: &DynamicLaw) -> Self {
        if k.d.iter().any(|v| *v != 0.0) {
            // The static part first (skipped when zero, so a law without one adds no −0 + 0).
            let gains = LawGains {
                k_x: &k.d * &k.measure_c,
                k_r: &k.d * &k.measure_d,
            };
            self = self.closed(law, &gains);
        }
        let (n, nk) = (self.a.nrows(), k.a.nrows());
        let roads = 2 * self.wheels;
        let m = self.b.ncols() - roads;
        let b_u = self.b.columns(roads, m).into_owned();
        let d_u = self.d.columns(roads, m).into_owned();
        let mut a = DMatrix::zeros(n + nk, n + nk);
        a.view_mut((0, 0), (n, n)).copy_from(&self.a);
        a.view_mut((0, n), (n, nk)).copy_from(&(&b_u * &k.c));
        a.view_mut((n, 0), (nk, n))
            .copy_from(&(&k.b * &k.measure_c));
        a.view_mut((n, n), (nk, nk)).copy_from(&k.a);
        let mut b = DMatrix::zeros(n + nk, self.b.ncols());
        b.view_mut((0, 0), (n, self.b.ncols())).copy_from(&self.b);
        b.view_mut((n, 0), (nk, roads))
            .copy_from(&(&k.b * &k.measure_d));
        let mut c = DMatrix::zeros(self.c.nrows(), n + nk);
        c.view_mut((0, 0), (self.c.nrows(), n)).copy_from(&self.c);
        c.view_mut((0, n), (self.c.nrows(), nk))
            .copy_from(&(&d_u * &k.c));
        self.x0.extend(std::iter::repeat_n(0.0, nk));
        self.states.extend((1..=nk).map(|i| Channel {
            name: format!("{law}_{i}"),
            unit: String::new(),
            doc: format!("state {i} of the {law} controller"),
        }));
        (self.a, self.b, self.c) = (a, b, c);
        self.law = Some(law);
        self
    }

    /// Rows of C and of the road columns of D for the outputs `names` (a law's measurements).
    pub fn measurement(&self, names: &[&str]) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        let rows: Vec<usize> = names
            .iter()
            .map(|n| self.outputs.iter().position(|c| c.name == *n))
            .collect::<Option<_>>()?;
        let roads = 2 * self.wheels;
        let c = DMatrix::from_fn(rows.len(), self.c.ncols(), |i, j| self.c[(rows[i], j)]);
        let d = DMatrix::from_fn(rows.len(), roads, |i, j| self.d[(rows[i], j)]);
        Some((c, d))
    }

    /// The same model named as closed by `law` with no gain (passive: zero force; open loop:
    /// the command is the input).
    pub fn with_law(mut self, law: &'static str) -> Self {
        self.law = Some(law);
        self
    }
}

/// A dynamic linear law (see [`LinearModel::closed_dynamic`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicLaw {
    /// A_K.
    pub a: DMatrix<f64>,
    /// B_K (controller states × measurements).
    pub b: DMatrix<f64>,
    /// C_K (inputs × controller states).
    pub c: DMatrix<f64>,
    /// D_K (inputs × measurements; zero for a strictly proper law).
    pub d: DMatrix<f64>,
    /// C_m: the measurements' rows of the plant's C.
    pub measure_c: DMatrix<f64>,
    /// D_m: their road columns of D.
    pub measure_d: DMatrix<f64>,
}

/// [left | right].
fn concat_columns(left: &DMatrix<f64>, right: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, a) = (left.nrows(), left.ncols());
    DMatrix::from_fn(n, a + right.ncols(), |i, j| {
        if j < a {
            left[(i, j)]
        } else {
            right[(i, j - a)]
        }
    })
}
