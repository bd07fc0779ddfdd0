//! Frequency response of a [`LinearModel`]:
//!
//! ```text
//! G(jω) = C (jωI − A)⁻¹ b(jω) + d(jω),   ω = 2π f
//! ```
//!
//! for one input. A road input is a physical profile, so its height and velocity move together
//! (z_r' = jω z_r): per wheel b = B_h + jω B_v (input `road_height`: per metre of road height,
//! the transmissibility of a height output), or that over jω (`road_velocity`: per m/s of road
//! velocity, the form of a white-velocity road such as ISO 8608 class roads with waviness 2).
//! `road_height` without a wheel number moves every wheel in phase (heave); `road_height_i`
//! moves wheel i alone. Any other input is one column (the actuator command).
//!
//! The gain of an acceleration output (unit m/s²) is also given weighted by the ISO 2631-1
//! comfort filter, |W_k(j2πf)| |G| ([`crate::metrics::wk::wk_gain`]).

use nalgebra::{Complex, DMatrix, DVector};

use super::{Channel, LinearError, LinearModel};
use crate::metrics::wk::wk_gain;

/// A frequency response: one complex gain per output and frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Frf {
    /// Frequencies, Hz.
    pub freqs: Vec<f64>,
    /// The input.
    pub input: Channel,
    /// The outputs.
    pub outputs: Vec<Channel>,
    /// `response[o][k]`: output o per unit input at `freqs[k]`.
    pub response: Vec<Vec<Complex<f64>>>,
}

impl Frf {
    /// |G| of output `o` at each frequency, output unit per input unit.
    pub fn gain(&self, o: usize) -> Vec<f64> {
        self.response[o].iter().map(|g| g.norm()).collect()
    }

    /// arg G of output `o` at each frequency, degrees in (−180, 180].
    pub fn phase_deg(&self, o: usize) -> Vec<f64> {
        self.response[o]
            .iter()
            .map(|g| g.arg().to_degrees())
            .collect()
    }

    /// |W_k| |G| of output `o` when it is an acceleration (m/s²), else None.
    pub fn weighted_gain(&self, o: usize) -> Option<Vec<f64>> {
        (self.outputs[o].unit == "m/s^2").then(|| {
            self.freqs
                .iter()
                .zip(&self.response[o])
                .map(|(f, g)| wk_gain(*f) * g.norm())
                .collect()
        })
    }
}

/// `n` frequencies from `start` to `stop` Hz inclusive, evenly (or, with `log`, geometrically)
/// spaced.
///
/// # Errors
///
/// A bound that is not finite and positive, `stop < start` or `n` = 0 (`n` = 1 needs
/// start = stop).
pub fn freq_grid(start: f64, stop: f64, n: usize, log: bool) -> Result<Vec<f64>, String> {
    if !(start.is_finite() && start > 0.0 && stop.is_finite() && stop >= start) {
        return Err(format!(
            "the frequencies must satisfy 0 < start <= stop (finite), got {start}:{stop}"
        ));
    }
    if n == 0 || (n == 1 && start != stop) {
        return Err(format!(
            "{n} frequencies cannot span {start} to {stop} Hz (need at least 2)"
        ));
    }
    if n == 1 {
        return Ok(vec![start]);
    }
    let last = (n - 1) as f64;
    Ok((0..n)
        .map(|k| {
            let s = k as f64 / last;
            if log {
                start * (stop / start).powf(s)
            } else {
                start + (stop - start) * s
            }
        })
        .collect())
}

/// Complex vector pair (b, d) of one input at one frequency.
type Column = (DVector<Complex<f64>>, DVector<Complex<f64>>);

/// An input of the response: a road profile under a set of wheels, or one model column.
enum Input {
    /// Road profile under `wheels`, per m of height or (`per_velocity`) per m/s.
    Road {
        wheels: Vec<usize>,
        per_velocity: bool,
    },
    /// Column j of B and D.
    Column(usize),
}

impl Input {
    /// Resolves `name` against `model` (module doc), with its channel.
    fn parse(model: &LinearModel, name: &str) -> Result<(Self, Channel), LinearError> {
        let unknown = || {
            let mut allowed = vec!["road_height".to_string(), "road_velocity".to_string()];
            for c in &model.inputs {
                if !allowed.contains(&c.name) {
                    allowed.push(c.name.clone());
                }
            }
            LinearError::UnknownInput {
                name: name.into(),
                allowed,
            }
        };
        for (prefix, per_velocity) in [("road_height", false), ("road_velocity", true)] {
            if let Some(rest) = name.strip_prefix(prefix) {
                let wheels = wheel_set(rest, model.wheels).ok_or_else(unknown)?;
                let channel = Channel {
                    name: name.into(),
                    unit: if per_velocity { "m/s" } else { "m" }.into(),
                    doc: format!("{} of a road profile", &prefix[5..]),
                };
                let input = Input::Road {
                    wheels,
                    per_velocity,
                };
                return Ok((input, channel));
            }
        }
        let roads = 2 * model.wheels;
        let j = model.inputs[roads..]
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(unknown)?
            + roads;
        Ok((Input::Column(j), model.inputs[j].clone()))
    }

    /// (b, d) at ω rad/s.
    fn at(&self, model: &LinearModel, w: f64) -> Column {
        let complex = |m: &DMatrix<f64>, j: usize| m.column(j).map(|v| Complex::new(v, 0.0));
        match self {
            Input::Column(j) => (complex(&model.b, *j), complex(&model.d, *j)),
            Input::Road {
                wheels,
                per_velocity,
            } => {
                let jw = Complex::new(0.0, w);
                // Per metre of height: B_h + jω B_v; per m/s: that / (jω).
                let scale = if *per_velocity {
                    jw.inv()
                } else {
                    Complex::new(1.0, 0.0)
                };
                let mut b = DVector::zeros(model.a.nrows());
                let mut d = DVector::zeros(model.c.nrows());
                for &i in wheels {
                    b += (complex(&model.b, 2 * i) + complex(&model.b, 2 * i + 1) * jw) * scale;
                    d += (complex(&model.d, 2 * i) + complex(&model.d, 2 * i + 1) * jw) * scale;
                }
                (b, d)
            }
        }
    }
}

/// The wheels named by the suffix after `road_height` / `road_velocity`: "" every wheel, "_i"
/// wheel i of a multi-corner model.
fn wheel_set(suffix: &str, wheels: usize) -> Option<Vec<usize>> {
    if suffix.is_empty() {
        return Some((0..wheels).collect());
    }
    let i: usize = suffix.strip_prefix('_')?.parse().ok()?;
    (wheels > 1 && (1..=wheels).contains(&i)).then(|| vec![i - 1])
}

/// The frequency response of `model` from `input` to `outputs` (every output when empty) at
/// `freqs` Hz (module doc).
///
/// # Errors
///
/// An unknown input or output name (with the allowed ones), a frequency that is not finite and
/// positive, a pole on the imaginary axis at one of the frequencies.
pub fn frequency_response(
    model: &LinearModel,
    input: &str,
    outputs: &[&str],
    freqs: &[f64],
) -> Result<Frf, LinearError> {
    let (column, channel) = Input::parse(model, input)?;
    let picked: Vec<usize> = if outputs.is_empty() {
        (0..model.outputs.len()).collect()
    } else {
        outputs
            .iter()
            .map(|name| {
                model
                    .outputs
                    .iter()
                    .position(|c| c.name == *name)
                    .ok_or_else(|| LinearError::UnknownOutput {
                        name: (*name).into(),
                        allowed: model.outputs.iter().map(|c| c.name.clone()).collect(),
                    })
            })
            .collect::<Result<_, _>>()?
    };
    let n = model.a.nrows();
    let a = model.a.map(|v| Complex::new(v, 0.0));
    let c = model.c.map(|v| Complex::new(v, 0.0));
    let mut response = vec![Vec::with_capacity(freqs.len()); picked.len()];
    for &f in freqs {
        if !(f.is_finite() && f > 0.0) {
            return Err(LinearError::Frequency(f));
        }
        let w = core::f64::consts::TAU * f;
        let m = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, w) - &a;
        let (b, d) = column.at(model, w);
        let x = m.lu().solve(&b).ok_or(LinearError::Pole(f))?;
        let y = &c * x + d;
        if y.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
            return Err(LinearError::Pole(f));
        }
        for (r, &o) in response.iter_mut().zip(&picked) {
            r.push(y[o]);
        }
    }
    Ok(Frf {
        freqs: freqs.to_vec(),
        input: channel,
        outputs: picked.iter().map(|&o| model.outputs[o].clone()).collect(),
        response,
    })
}
