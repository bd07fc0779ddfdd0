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
use wide::f64x4;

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

/// Four plants' derivative at once, lane j of each `f64x4` plant j's (the lanes of a parameter
/// study, `engine/lanes.rs`): lane j of [`KernelX4::derivative`] is the [`Kernel::derivative`]
/// of plant j's kernel, bit for bit.
///
/// What makes that exact: the scalar kernel's operations in its order, each an IEEE-754
/// operation lane by lane (add, subtract, multiply, divide and square root are correctly
/// rounded in SIMD as in scalar code; no fused multiply-add, which the scalar build, for the
/// baseline x86-64 target, does not use either), the scalar kernel's branches as exact selects of
/// the value it takes, and parameters computed from parameters alone (a static load) computed
/// once by the same expression.
pub trait KernelX4<const N: usize, P: Plant<N>>: Sized {
    /// The four plants as lanes, or `None` when this form does not cover one of them.
    fn new(plants: [&P; 4]) -> Option<Self>;
    /// x' = f(x, u, road) of the four lanes (state i of lane j in `x[i]` lane j; lane j's
    /// command `u[j]`) on their common road.
    fn derivative(&self, x: &[f64x4; N], u: &[P::Input; 4], road: &P::Road) -> [f64x4; N];
    /// The derivative at one point, and lane j's outputs handed to `each(j, outputs)` in turn:
    /// as [`Kernel::derivative_outputs`] of each plant (the grid point's first stage).
    fn derivative_outputs(
        &self,
        x: &[f64x4; N],
        u: &[P::Input; 4],
        road: &P::Road,
        each: impl FnMut(usize, &Outputs),
    ) -> [f64x4; N];
}

/// What runs with one kernel per plant (the engine's RK4 loop over `L` lanes).
pub trait KernelUser<const N: usize, P: Plant<N>, const L: usize> {
    /// What the run returns.
    type Output;
    /// Runs with `kernels[i]` standing for plant i.
    fn run<K: Kernel<N, P>>(self, kernels: [K; L]) -> Self::Output;
    /// Runs as [`KernelUser::run`], with `X` to evaluate four plants at once where it can
    /// ([`KernelX4::new`]): what a plant calls whose kernels have an f64×4 form.
    fn run_x4<K: Kernel<N, P>, X: KernelX4<N, P>>(self, kernels: [K; L]) -> Self::Output
    where
        Self: Sized,
    {
        self.run(kernels)
    }
}
