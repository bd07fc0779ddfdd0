//! Laws that command the spool of the electro-hydraulic actuator
//! ([`crate::plant::HydraulicQuarterCar`]) and read its load pressure.
//!
//! Hashemipour et al. 2014: the sky-hook reference model optimised by LQR, PID, Lyapunov and
//! two-surface sliding mode against it (model inversion shared in [`inverse`]). Alleyne &
//! Hedrick: sliding force tracking of a sky-hook force ([`force_tracking`], the shared law) with
//! standard and region-dependent adaptation.

pub mod adaptive_force_tracking;
pub mod adaptive_regional;
pub mod force_tracking;
pub mod inverse;
pub mod lyapunov;
pub mod pid_reference;
pub mod reference_model;
pub mod skyhook_force_tracking;
pub mod sliding_two_surface;
