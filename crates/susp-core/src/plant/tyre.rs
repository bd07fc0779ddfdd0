//! The tyre's vertical contact, written once for every model (the quarter cars through
//! `quarter_car::car_accels`, the half and full car through `corner::corner_forces`, both
//! evaluating one corner with `corner::corner_force`).
//!
//! Heights are measured from static equilibrium, so the tyre's static load W (N) is balanced by
//! gravity and the models carry only the dynamic force F_t = k_t δ + b_t δ', δ = z_u − z_r
//! (positive when the tyre unloads). The total load on the road is N = W − F_t.
//!
//! ```text
//! bilateral    F_t = k_t δ + b_t δ'                 (the papers' linear tyre: N may be < 0)
//! unilateral   F_t = min(k_t δ + b_t δ', W)         (N = max(0, W − k_t δ − b_t δ') ≥ 0)
//! ```
//!
//! A unilateral tyre never pulls the wheel down: once the load reaches zero the wheel flies
//! (F_t = W exactly cancels its share of gravity) until it lands again — the point-contact
//! "wheel hop" model (e.g. Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 5; Wong,
//! *Theory of Ground Vehicles*, 4th ed., §7). While N > 0 both laws are the same expression, so
//! a run whose tyres never unload is unchanged bit for bit.

use crate::plant::{MAX_CORNERS, Outputs};
use crate::signal::SignalInfo;

/// The logged total tyre load of a single-corner plant (`/plant` field `tyre_load`).
pub const TYRE_LOAD: SignalInfo = SignalInfo::new(
    "tyre_load",
    "N",
    "total tyre load on the road W − F_t (static + dynamic; 0 in flight)",
);

/// The logged total tyre load of each corner of a multi-corner model (`tyre_load_i`).
pub const TYRE_LOADS: [SignalInfo; MAX_CORNERS] = [
    SignalInfo::new(
        "tyre_load_1",
        "N",
        "total tyre load of corner 1 (static + dynamic)",
    ),
    SignalInfo::new(
        "tyre_load_2",
        "N",
        "total tyre load of corner 2 (static + dynamic)",
    ),
    SignalInfo::new(
        "tyre_load_3",
        "N",
        "total tyre load of corner 3 (static + dynamic)",
    ),
    SignalInfo::new(
        "tyre_load_4",
        "N",
        "total tyre load of corner 4 (static + dynamic)",
    ),
];

/// The tyre-load log fields of a plant with `corners` corners: `tyre_load` for one,
/// `tyre_load_1…` for several, none for a plant that reports no corner.
pub fn load_fields(corners: usize) -> &'static [SignalInfo] {
    match corners {
        1 => core::slice::from_ref(&TYRE_LOAD),
        n => &TYRE_LOADS[..n.min(MAX_CORNERS)],
    }
}

/// Writes each corner's total tyre load N = W − F_t (N) of `y` into `out` (one per corner).
#[inline]
pub fn write_loads(y: &Outputs, out: &mut [f64]) {
    for (o, c) in out.iter_mut().zip(y.corners()) {
        *o = c.tyre_load();
    }
}

/// How the tyre meets the road.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TyreContact {
    /// The linear spring (and damper) of the papers, which can pull the wheel down.
    #[default]
    Bilateral,
    /// The tyre only pushes: the wheel leaves the road when its load reaches zero.
    Unilateral,
}

impl TyreContact {
    /// Scenario name.
    pub fn name(self) -> &'static str {
        match self {
            TyreContact::Bilateral => "bilateral",
            TyreContact::Unilateral => "unilateral",
        }
    }

    /// Dynamic tyre force F_t, N, for the linear part `linear` = k_t δ + b_t δ' and static load
    /// `static_load` W (module doc).
    #[inline(always)]
    pub fn force(self, linear: f64, static_load: f64) -> f64 {
        match self {
            TyreContact::Bilateral => linear,
            // min(linear, W) as a comparison: the same value (W > 0; a NaN `linear` gives W
            // either way) without f64::min's NaN fix-up on every derivative.
            TyreContact::Unilateral => {
                if linear < static_load {
                    linear
                } else {
                    static_load
                }
            }
        }
    }
}

/// Whether a tyre with dynamic force `tyre_force` and static load `static_load` carries no load
/// (N = W − F_t ≤ 0): in flight with a unilateral tyre, pulling with a bilateral one.
#[inline(always)]
pub fn lifted(tyre_force: f64, static_load: f64) -> bool {
    static_load - tyre_force <= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unilateral_caps_the_unloading_force_at_the_static_load() {
        let w = 3000.0;
        for f in [-5000.0, 0.0, 2999.0] {
            assert_eq!(TyreContact::Unilateral.force(f, w), f);
            assert!(!lifted(f, w));
        }
        assert_eq!(TyreContact::Unilateral.force(4000.0, w), w);
        assert!(lifted(TyreContact::Unilateral.force(4000.0, w), w));
        assert_eq!(TyreContact::Bilateral.force(4000.0, w), 4000.0);
        assert!(lifted(4000.0, w));
    }
}
