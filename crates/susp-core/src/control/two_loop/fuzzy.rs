//! A small two-input Mamdani fuzzy inference system (no_std): triangular memberships on a
//! uniform partition, min for AND, centre-average (height) defuzzification.
//!
//! Each input has `M` labels whose triangles peak at the centres c_i = −1 + 2i/(M−1) of the
//! normalised range [−1, 1] and reach zero at the neighbouring centres; the outer labels are
//! shoulders (membership 1 beyond ±1). The labels therefore form a partition of unity, so at most
//! two labels per input are active and the rule weights never all vanish.
//!
//! With rule weights w_ij = min(μ_i(x₁), μ_j(x₂)) and rule consequents y_ij (the centres of the
//! output sets), the output is
//!
//! ```text
//! y = Σ_ij w_ij y_ij / Σ_ij w_ij
//! ```
//!
//! (Wang, *A Course in Fuzzy Systems and Control*, 1997, centre-average defuzzifier). Zhang et al. 2007
//! (Zhang et al. 2007) tunes its sliding-mode gain with such a system but the extracted text
//! stops before the rule base; [`GAIN_TUNER`] is our design, documented there.

/// Membership of `x` (normalised, any real) in label `i` of a uniform `m`-label partition of
/// [−1, 1] with shoulders at both ends.
pub fn membership(x: f64, i: usize, m: usize) -> f64 {
    let width = 2.0 / (m - 1) as f64;
    let centre = -1.0 + width * i as f64;
    let x = x.clamp(-1.0, 1.0);
    (1.0 - (x - centre).abs() / width).max(0.0)
}

/// Rule table of a two-input system: `rules[i][j]` is the output-set centre of the rule
/// "if x₁ is label i and x₂ is label j".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FuzzySystem<const M: usize> {
    /// Output-set centres per (x₁ label, x₂ label).
    pub rules: [[f64; M]; M],
}

impl<const M: usize> FuzzySystem<M> {
    /// Centre-average output for normalised inputs `x1`, `x2`.
    pub fn infer(&self, x1: f64, x2: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..M {
            let m1 = membership(x1, i, M);
            if m1 == 0.0 {
                continue;
            }
            for j in 0..M {
                let w = m1.min(membership(x2, j, M));
                num += w * self.rules[i][j];
                den += w;
            }
        }
        // The partition of unity keeps den ≥ 1/2 (the strongest rule has weight ≥ 1/2).
        num / den
    }
}

/// Output set "small" of the gain tuner: factor on the nominal switching gain.
pub const GAIN_SMALL: f64 = 0.4;
/// Output set "medium".
pub const GAIN_MEDIUM: f64 = 1.0;
/// Output set "big".
pub const GAIN_BIG: f64 = 1.6;

/// Switching-gain tuner of the dynamic sliding mode (our design for Zhang et al. 2007).
///
/// Inputs: x₁ = σ / φ (sliding variable over the boundary layer) and x₂ = σ' / K₀ (its rate over
/// the nominal switching rate), each with labels N, Z, P. Output: the factor K / K₀.
///
/// | σ \ σ' | N   | Z   | P   |
/// |--------|-----|-----|-----|
/// | N      | big | med | small |
/// | Z      | med | small | med |
/// | P      | small | med | big |
///
/// Reasoning: on the surface and at rest (Z, Z) a small gain suffices and chatters least; moving
/// away from the surface (σ σ' > 0) needs the big gain to turn the motion round; approaching it
/// (σ σ' < 0) the small gain avoids overshoot through the boundary layer.
pub const GAIN_TUNER: FuzzySystem<3> = FuzzySystem {
    rules: [
        [GAIN_BIG, GAIN_MEDIUM, GAIN_SMALL],
        [GAIN_MEDIUM, GAIN_SMALL, GAIN_MEDIUM],
        [GAIN_SMALL, GAIN_MEDIUM, GAIN_BIG],
    ],
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memberships_match_hand_values() {
        // Three labels: centres −1, 0, 1, width 1.
        assert_eq!(membership(-0.25, 0, 3), 0.25);
        assert_eq!(membership(-0.25, 1, 3), 0.75);
        assert_eq!(membership(-0.25, 2, 3), 0.0);
        // Shoulders saturate outside [−1, 1].
        assert_eq!(membership(-7.0, 0, 3), 1.0);
        assert_eq!(membership(3.0, 2, 3), 1.0);
        assert_eq!(membership(3.0, 1, 3), 0.0);
        // Five labels: centres −1, −0.5, 0, 0.5, 1, width 0.5.
        assert!((membership(0.6, 3, 5) - 0.8).abs() < 1e-15);
        assert!((membership(0.6, 4, 5) - 0.2).abs() < 1e-15);
    }

    #[test]
    fn memberships_are_a_partition_of_unity() {
        for k in -300..=300 {
            let x = k as f64 / 100.0;
            let sum: f64 = (0..3).map(|i| membership(x, i, 3)).sum();
            assert!((sum - 1.0).abs() < 1e-12, "x = {x}: Σμ = {sum}");
        }
    }

    #[test]
    fn defuzzification_matches_a_hand_calculation() {
        // x₁ = 0.5: Z 0.5, P 0.5. x₂ = −0.2: N 0.2, Z 0.8.
        // Weights (min): (Z,N) 0.2 → med, (Z,Z) 0.5 → small, (P,N) 0.2 → small, (P,Z) 0.5 → med.
        // y = (0.2·1.0 + 0.5·0.4 + 0.2·0.4 + 0.5·1.0) / 1.4 = 0.98 / 1.4 = 0.7.
        let y = GAIN_TUNER.infer(0.5, -0.2);
        assert!((y - 0.7).abs() < 1e-12, "y = {y}");
        // A single active rule returns its consequent exactly.
        assert_eq!(GAIN_TUNER.infer(1.0, 1.0), GAIN_BIG);
        assert_eq!(GAIN_TUNER.infer(0.0, 0.0), GAIN_SMALL);
        assert_eq!(GAIN_TUNER.infer(-4.0, 9.0), GAIN_SMALL);
    }

    #[test]
    fn output_stays_inside_the_consequent_range() {
        for a in -12..=12 {
            for b in -12..=12 {
                let y = GAIN_TUNER.infer(a as f64 / 8.0, b as f64 / 8.0);
                assert!((GAIN_SMALL..=GAIN_BIG).contains(&y));
            }
        }
    }
}
