//! The derivative a fixed-step loop integrates, specialised once per run for what the plant's
//! configuration leaves out.
//!
//! A plant's [`Plant::derivative`] tests every nonlinear element it may have (end stops, seal
//! friction, a damper table, valve limits, an asymmetric valve) on every call, four times a
//! step. Those tests cannot change during a run, so [`Plant::with_kernels`] decides them once
//! and hands the run loop a [`Kernel`] whose type says what is left: the plant itself
//! ([`AsIs`]), or a specialised evaluation without the elements that are off. The run loop is
//! monomorphised for the kernel, so the tests vanish from the hot loop. A kernel gives exactly
//! the plant's own values, bit for bit: an element left out is one whose contribution is an
//! exact identity (a zero force added, a clamp to ±∞, equal coefficients selected).

use nalgebra::SVector;

use super::{Outputs, Plant};

/// The derivative and grid-point outputs of a plant `P`, evaluated as [`Plant::derivative`]
/// and [`Plant::outputs`] would, bit for bit.
pub trait Kernel<const N: usize, P: Plant<N>> {
    /// x' = f(x, u, road), as [`Plant::derivative`].
    fn derivative(&self, x: &SVector<f64, N>, u: &P::Input, road: &P::Road) -> SVector<f64, N>;
    /// The derivative and the outputs at one point, as [`Plant::derivative_outputs`].
    fn derivative_outputs(
        &self,
        x: &SVector<f64, N>,
        u: &P::Input,
        road: &P::Road,
    ) -> (SVector<f64, N>, Outputs);
}

/// The plant's own methods: the kernel of any plant.
#[derive(Debug, Clone, Copy)]
pub struct AsIs<'a, P>(pub &'a P);

impl<const N: usize, P: Plant<N>> Kernel<N, P> for AsIs<'_, P> {
    #[inline(always)]
    fn derivative(&self, x: &SVector<f64, N>, u: &P::Input, road: &P::Road) -> SVector<f64, N> {
        self.0.derivative(x, u, road)
    }
    #[inline(always)]
    fn derivative_outputs(
        &self,
        x: &SVector<f64, N>,
        u: &P::Input,
        road: &P::Road,
    ) -> (SVector<f64, N>, Outputs) {
        self.0.derivative_outputs(x, u, road)
    }
}

/// What runs with one kernel per plant (the engine's RK4 loop over `L` lanes).
pub trait KernelUser<const N: usize, P: Plant<N>, const L: usize> {
    /// What the run returns.
    type Output;
    /// Runs with `kernels[i]` standing for plant i.
    fn run<K: Kernel<N, P>>(self, kernels: [K; L]) -> Self::Output;
}
