//! `[vehicle]` keys of the physical limits of the plants (`plant/valve.rs`, …): the simulated
//! plant's only, never a controller's nominal model, which stays the papers' smooth model.

use super::{Default, Key, Kind, choice, pos, real};

/// Valve limits and orifice transition of the hydraulic models (`quarter-car-hydraulic`,
/// `quarter-car-force-actuator`).
pub const VALVE: &[Key] = &[
    pos(
        "spool_max",
        "m",
        1.0,
        Default::Optional,
        "spool stroke x_max: the spool stops at |x_v| = x_max and the orifice opening is clamped to it (default: none); the fast-valve model clamps its opening u",
    ),
    pos(
        "command_max",
        "m",
        1.0,
        Default::Optional,
        "valve command limit u_max: the valve driver passes clamp(u, ±u_max) (default: none)",
    ),
    pos(
        "orifice_transition",
        "Pa",
        1e8,
        Default::Real(crate::plant::Valve::DEFAULT_TRANSITION),
        "half-width Δp_t of the orifice's laminar band: flow ∝ √|Δp| sgn Δp for |Δp| ≥ Δp_t (reversing past the supply pressure), a C¹ cubic inside (Merritt 1967)",
    ),
];

/// Tyre contact names.
pub const TYRE_CONTACTS: &[&str] = &["unilateral", "bilateral"];

/// The corner's nonlinear elements (every model; `plant/suspension.rs`).
pub const SUSPENSION: &[Key] = &[
    choice(
        "tyre_contact",
        TYRE_CONTACTS,
        Default::Str("unilateral"),
        "tyre contact law (unilateral: the tyre only pushes, the wheel leaves the road at zero load and lands again; bilateral: the papers' linear tyre, which can pull)",
    ),
    pos(
        "bump_stop_clearance",
        "m",
        10.0,
        Default::Optional,
        "compression travel c_b from static equilibrium at which the bump stop engages (default: none)",
    ),
    pos(
        "rebound_stop_clearance",
        "m",
        10.0,
        Default::Optional,
        "extension travel c_r from static equilibrium at which the rebound stop engages (default: none)",
    ),
    pos(
        "bump_stop_stiffness",
        "N/m",
        1e9,
        Default::Real(1e5),
        "linear stiffness k of both stops, P_stop = k e + k₃ e³ for a penetration e",
    ),
    real(
        "bump_stop_cubic",
        "N/m^3",
        0.0,
        1e15,
        Default::Real(0.0),
        "progressive (cubic) coefficient k₃ of both stops",
    ),
    Key {
        name: "damper_velocity",
        unit: "m/s",
        kind: Kind::Increasing {
            max_len: crate::plant::damper::MAX_POINTS,
        },
        default: Default::Optional,
        doc: "breakpoints v_i of a piecewise-linear damper F(v), v = z_s' − z_u' (positive in rebound), replacing b_s v (with damper_force)",
    },
    Key {
        name: "damper_force",
        unit: "N",
        kind: Kind::Increasing {
            max_len: crate::plant::damper::MAX_POINTS,
        },
        default: Default::Optional,
        doc: "damper forces F_i at damper_velocity (F_i v_i ≥ 0; extrapolated along the end segments)",
    },
];
