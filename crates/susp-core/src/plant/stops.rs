//! Bump and rebound stops of a suspension strut: elastic end stops that engage when the travel
//! r = z_s − z_u (positive in extension, from static equilibrium) passes a clearance.
//!
//! ```text
//! bump (compression)  e = −r − c_b > 0:   P_stop = −(k e + k₃ e³)
//! rebound (extension) e =  r − c_r > 0:   P_stop =   k e + k₃ e³
//! otherwise                                P_stop = 0
//! ```
//!
//! P_stop adds to the suspension force P (extension positive: it pulls the body down and the
//! wheel up), so a bump stop pushes the body up and the wheel down. The stop is elastic and
//! conservative, with potential V(e) = k e²/2 + k₃ e⁴/4 (a progressive rubber or polyurethane
//! stop: the cubic term models its stiffening, as in the common polynomial bump-stop fits, e.g.
//! Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 6). The force is continuous at
//! engagement (zero at e = 0), so RK4 keeps its accuracy except for the step that crosses it.
//! Without clearances (infinite, the default) the strut is untouched bit for bit.

/// The end stops of a strut (the same stiffness for the bump and the rebound stop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stops {
    /// Compression travel c_b at which the bump stop engages, m (infinite: none).
    pub bump_clearance: f64,
    /// Extension travel c_r at which the rebound stop engages, m (infinite: none).
    pub rebound_clearance: f64,
    /// Linear stiffness k, N/m.
    pub stiffness: f64,
    /// Cubic (progressive) coefficient k₃, N/m³.
    pub cubic: f64,
}

impl Stops {
    /// No stops.
    pub const NONE: Stops = Stops {
        bump_clearance: f64::INFINITY,
        rebound_clearance: f64::INFINITY,
        stiffness: 0.0,
        cubic: 0.0,
    };

    /// P_stop at travel `r`, N (module doc).
    #[inline(always)]
    pub fn force(&self, r: f64) -> f64 {
        if r < -self.bump_clearance {
            -self.elastic(-r - self.bump_clearance)
        } else if r > self.rebound_clearance {
            self.elastic(r - self.rebound_clearance)
        } else {
            0.0
        }
    }

    /// Potential energy V stored in the stops at travel `r`, J.
    pub fn energy(&self, r: f64) -> f64 {
        let e = if r < -self.bump_clearance {
            -r - self.bump_clearance
        } else if r > self.rebound_clearance {
            r - self.rebound_clearance
        } else {
            0.0
        };
        0.5 * self.stiffness * e * e + 0.25 * self.cubic * e * e * e * e
    }

    #[inline(always)]
    fn elastic(&self, e: f64) -> f64 {
        self.stiffness * e + self.cubic * e * e * e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_push_back_past_their_clearances_only() {
        let s = Stops {
            bump_clearance: 0.05,
            rebound_clearance: 0.08,
            stiffness: 1e5,
            cubic: 1e8,
        };
        for r in [-0.05, 0.0, 0.08] {
            assert_eq!(s.force(r), 0.0);
            assert_eq!(s.energy(r), 0.0);
        }
        // 1 cm into the bump stop: −(1e5 · 0.01 + 1e8 · 1e-6) = −1100 N (pushes the body up).
        assert!((s.force(-0.06) + 1100.0).abs() < 1e-9);
        assert!((s.force(0.09) - 1100.0).abs() < 1e-9);
        // V' = P_stop (central difference).
        let h = 1e-7;
        for r in [-0.07, 0.1] {
            let dv = (s.energy(r + h) - s.energy(r - h)) / (2.0 * h);
            assert!(
                (dv - s.force(r)).abs() < 1e-5 * s.force(r).abs(),
                "{dv} vs {}",
                s.force(r)
            );
        }
        assert_eq!(Stops::NONE.force(-1e9), 0.0);
    }
}
