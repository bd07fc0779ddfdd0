//! Descriptions of logged signals (name, unit, meaning).

/// One named scalar signal of a plant, road or controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SignalInfo {
    /// Field name in the log and in Python's `Result.signals`.
    pub name: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
}

impl SignalInfo {
    /// A signal description.
    pub const fn new(name: &'static str, unit: &'static str, doc: &'static str) -> Self {
        Self { name, unit, doc }
    }
}

/// A plant input: a scalar (one actuator) or an array (one per corner).
pub trait InputVector: Copy + Default + core::fmt::Debug {
    /// The components.
    fn as_slice(&self) -> &[f64];
    /// The components, writable (the linearisation perturbs one at a time).
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// Every component set to `v`.
    fn splat(v: f64) -> Self;
}

impl InputVector for f64 {
    fn as_slice(&self) -> &[f64] {
        core::slice::from_ref(self)
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        core::slice::from_mut(self)
    }
    fn splat(v: f64) -> Self {
        v
    }
}

impl<const M: usize> InputVector for [f64; M]
where
    [f64; M]: Default,
{
    fn as_slice(&self) -> &[f64] {
        self
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
    fn splat(v: f64) -> Self {
        [v; M]
    }
}
