//! Open-loop command signal applied to every input of a plant:
//!
//! ```text
//! constant: u(t) = offset + amplitude
//! step:     u(t) = offset + amplitude · [t ≥ start]
//! sine:     u(t) = offset + amplitude · sin(2π f (t − start)) · [t ≥ start]
//! ```
//!
//! u is in the plant input's unit (N for a force, m for a valve command).

use core::marker::PhantomData;

use super::{Context, Controller};
use crate::SimError;
use crate::num::{TAU, sin};
use crate::plant::Plant;
use crate::signal::InputVector;

/// Shape of an open-loop command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Waveform {
    /// offset + amplitude.
    Constant,
    /// offset, then offset + amplitude from `start`.
    Step,
    /// offset + amplitude sin(2π f (t − start)) from `start`.
    Sine,
}

/// Open-loop waveform generator.
#[derive(Debug, Clone, Copy)]
pub struct OpenLoop<I> {
    /// Shape.
    pub waveform: Waveform,
    /// Amplitude, input unit.
    pub amplitude: f64,
    /// Offset, input unit.
    pub offset: f64,
    /// Frequency (sine), Hz.
    pub frequency: f64,
    /// Start time, s.
    pub start: f64,
    /// Whether the engine holds samples (a `rate` was given) instead of evaluating the
    /// waveform continuously.
    pub sampled: bool,
    _input: PhantomData<I>,
}

impl<I: InputVector> OpenLoop<I> {
    /// A waveform generator.
    pub fn new(
        waveform: Waveform,
        amplitude: f64,
        offset: f64,
        frequency: f64,
        start: f64,
        sampled: bool,
    ) -> Self {
        Self {
            waveform,
            amplitude,
            offset,
            frequency,
            start,
            sampled,
            _input: PhantomData,
        }
    }

    /// The scalar command at `t`.
    pub fn value(&self, t: f64) -> f64 {
        let active = t >= self.start;
        self.offset
            + match self.waveform {
                Waveform::Constant => self.amplitude,
                Waveform::Step if active => self.amplitude,
                Waveform::Sine if active => {
                    self.amplitude * sin(TAU * self.frequency * (t - self.start))
                }
                _ => 0.0,
            }
    }
}

impl<const N: usize, P: Plant<N>> Controller<N, P> for OpenLoop<P::Input> {
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<P::Input, SimError> {
        Ok(P::Input::splat(self.value(cx.t)))
    }
    fn command_at(&self, t: f64) -> Option<P::Input> {
        (!self.sampled).then(|| P::Input::splat(self.value(t)))
    }
}
