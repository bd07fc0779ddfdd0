//! Which semi-active damper device a scenario puts in every strut (`[vehicle] damper`): the one
//! list of the devices ([`super::semi_active`] holds the seam they implement).

use super::cdc::Cdc;
use super::mr_damper::MrDamper;
use super::semi_active::DamperDevice;

/// The semi-active damper a scenario puts in every strut (`[vehicle] damper`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SemiActiveDamper {
    /// Continuously variable damper ([`Cdc`]).
    Cdc(Cdc),
    /// Magnetorheological damper ([`MrDamper`], Spencer et al. 1997).
    Mr(MrDamper),
}

impl SemiActiveDamper {
    /// Largest |λ| of the device's dynamics, rad/s.
    pub fn fastest_mode(&self) -> f64 {
        match self {
            SemiActiveDamper::Cdc(d) => d.fastest_mode(),
            SemiActiveDamper::Mr(d) => d.fastest_mode(),
        }
    }

    /// Its command range (u_min, u_max): a coefficient in N s/m (CDC), a coil current in A
    /// (MR). A command outside is clamped to it by the device.
    pub fn command_range(&self) -> (f64, f64) {
        match self {
            SemiActiveDamper::Cdc(d) => d.command_range(),
            SemiActiveDamper::Mr(d) => d.command_range(),
        }
    }

    /// The hardest damping it gives, N s/m (the strut's fastest modes are those of a linear
    /// damper of this coefficient).
    pub fn max_coefficient(&self) -> f64 {
        match self {
            SemiActiveDamper::Cdc(d) => d.c_max,
            // Before it yields, the Bouc–Wen element locks y to r and the damper is the dashpot
            // c1 (plant/mr_damper.rs).
            SemiActiveDamper::Mr(d) => d.coefficients(d.current_max).2,
        }
    }
}
