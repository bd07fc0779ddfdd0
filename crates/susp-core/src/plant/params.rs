//! Physical parameters of the quarter-car plants and the named presets of the source papers.

/// Linear quarter-car parameters (seed notes, "Notation" and 000 Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCarParams {
    /// Sprung (quarter body) mass m_s, kg.
    pub ms: f64,
    /// Unsprung (wheel) mass m_u, kg.
    pub mu: f64,
    /// Suspension stiffness k_s, N/m.
    pub ks: f64,
    /// Suspension damping b_s, N s/m.
    pub bs: f64,
    /// Tyre stiffness k_t, N/m.
    pub kt: f64,
    /// Tyre damping b_t, N s/m (0: none).
    pub bt: f64,
}

/// Electro-hydraulic actuator parameters (seed notes, "Electro-hydraulic actuator").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydraulicParams {
    /// Piston area A, m².
    pub area: f64,
    /// Supply pressure P_s, Pa.
    pub ps: f64,
    /// α = 4 β_e / V_t, N/m⁵.
    pub alpha: f64,
    /// Leakage coefficient β = α C_tp, 1/s.
    pub beta: f64,
    /// Orifice coefficient γ = α C_d w √(1/ρ), N/(m^(5/2) kg^(1/2)).
    pub gamma: f64,
    /// Spool time constant τ, s.
    pub tau: f64,
}

/// A named parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    /// Name used in scenarios (`preset = "…"`).
    pub name: &'static str,
    /// Where the numbers come from.
    pub source: &'static str,
    /// Vehicle parameters.
    pub car: QuarterCarParams,
    /// Actuator parameters.
    pub hydraulic: HydraulicParams,
}

/// Alleyne & Hedrick (seed 001): no tyre damping, A = 3.35e-4 m², γ = 1.545e9.
pub const ALLEYNE_HEDRICK: Preset = Preset {
    name: "alleyne-hedrick",
    source: "seed 001, Alleyne & Hedrick, IEEE TCST 1995 (parameter table)",
    car: QuarterCarParams {
        ms: 290.0,
        mu: 59.0,
        ks: 16_812.0,
        bs: 1_000.0,
        kt: 190_000.0,
        bt: 0.0,
    },
    hydraulic: HydraulicParams {
        area: 3.35e-4,
        ps: 10_342_500.0,
        alpha: 4.515e13,
        beta: 1.0,
        gamma: 1.545e9,
        tau: 1.0 / 30.0,
    },
};

/// Hashemipour, Rezaei & Khaliji 2014 (seed 000, Table 1): tyre damping 500 N s/m,
/// A = 3.354e-4 m², γ = 1.5459e9.
pub const HASHEMIPOUR_2014: Preset = Preset {
    name: "hashemipour-2014",
    source: "seed 000, Hashemipour et al., Res. J. Recent Sci. 2014, Table 1",
    car: QuarterCarParams {
        ms: 290.0,
        mu: 59.0,
        ks: 16_812.0,
        bs: 1_000.0,
        kt: 190_000.0,
        bt: 500.0,
    },
    hydraulic: HydraulicParams {
        area: 3.354e-4,
        ps: 10_342_500.0,
        alpha: 4.515e13,
        beta: 1.0,
        gamma: 1.5459e9,
        tau: 1.0 / 30.0,
    },
};

/// Every preset, in the order `susp list` shows them.
pub const PRESETS: &[Preset] = &[ALLEYNE_HEDRICK, HASHEMIPOUR_2014];

/// The preset called `name`.
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}
