//! A nonlinear damper given as a table: force against the strut velocity v = z_s' − z_u'
//! (positive in extension, i.e. rebound), interpolated piecewise linearly between the
//! breakpoints and extrapolated along the first and last segments.
//!
//! ```text
//! F(v) = F_i + (F_{i+1} − F_i) (v − v_i) / (v_{i+1} − v_i),   v_i ≤ v ≤ v_{i+1}
//! ```
//!
//! This is how damper manufacturers and vehicle-dynamics tools specify dampers (a measured
//! force–velocity curve, e.g. Dixon, *The Shock Absorber Handbook*, 2nd ed., 2007, ch. 3),
//! and it expresses the usual asymmetry: more force in rebound (v > 0) than in compression, and
//! the knee where the blow-off valves open. F adds to the strut force P (extension positive)
//! in place of b_s v. The table must be strictly increasing in v and in F and only dissipate
//! (F_i v_i ≥ 0), which the scenario parser checks; no_std, fixed storage, no allocation.

/// Most breakpoints of a table.
pub const MAX_POINTS: usize = 16;

/// A piecewise-linear force–velocity damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperTable {
    len: usize,
    velocity: [f64; MAX_POINTS],
    force: [f64; MAX_POINTS],
}

/// Why a table was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableError {
    /// Fewer than 2 or more than [`MAX_POINTS`] points, or velocity and force lengths differ.
    Length,
    /// Entry `i` of the velocities or forces is not greater than the one before it.
    NotIncreasing(usize),
    /// Entry `i` would generate energy (F_i v_i < 0).
    NotDissipative(usize),
}

impl DamperTable {
    /// The table through the points (`velocity[i]` m/s, `force[i]` N).
    pub fn new(velocity: &[f64], force: &[f64]) -> Result<Self, TableError> {
        let len = velocity.len();
        if !(2..=MAX_POINTS).contains(&len) || force.len() != len {
            return Err(TableError::Length);
        }
        for i in 1..len {
            if velocity[i] <= velocity[i - 1] || force[i] <= force[i - 1] {
                return Err(TableError::NotIncreasing(i));
            }
        }
        if let Some(i) = (0..len).find(|&i| force[i] * velocity[i] < 0.0) {
            return Err(TableError::NotDissipative(i));
        }
        let mut t = DamperTable {
            len,
            velocity: [0.0; MAX_POINTS],
            force: [0.0; MAX_POINTS],
        };
        t.velocity[..len].copy_from_slice(velocity);
        t.force[..len].copy_from_slice(force);
        Ok(t)
    }

    /// The breakpoints' velocities, m/s.
    pub fn velocities(&self) -> &[f64] {
        &self.velocity[..self.len]
    }

    /// The breakpoints' forces, N.
    pub fn forces(&self) -> &[f64] {
        &self.force[..self.len]
    }

    /// F(v), N (module doc).
    #[inline(always)]
    pub fn force(&self, v: f64) -> f64 {
        // The segment i with v_i ≤ v < v_{i+1}, clamped to the first and last (extrapolation).
        let mut i = 0;
        while i + 2 < self.len && v >= self.velocity[i + 1] {
            i += 1;
        }
        let (v0, v1) = (self.velocity[i], self.velocity[i + 1]);
        let (f0, f1) = (self.force[i], self.force[i + 1]);
        f0 + (f1 - f0) * (v - v0) / (v1 - v0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_extrapolates_an_asymmetric_table() {
        // Compression −1500 N at −0.5 m/s, knee 0.1 m/s at 800 N in rebound, 1600 N at 1 m/s.
        let t = DamperTable::new(&[-0.5, 0.0, 0.1, 1.0], &[-1500.0, 0.0, 800.0, 1600.0]).unwrap();
        assert_eq!(t.force(0.0), 0.0);
        assert!((t.force(0.05) - 400.0).abs() < 1e-9);
        assert!((t.force(-0.25) + 750.0).abs() < 1e-9);
        assert!((t.force(0.55) - 1200.0).abs() < 1e-9);
        // Beyond the ends: the end segments' slopes (3000 and 888.9 N s/m).
        assert!((t.force(-1.0) + 3000.0).abs() < 1e-9);
        assert!((t.force(2.0) - (1600.0 + 800.0 / 0.9)).abs() < 1e-9);
    }

    #[test]
    fn refuses_tables_that_are_not_increasing_or_generate_energy() {
        assert_eq!(DamperTable::new(&[0.0], &[0.0]), Err(TableError::Length));
        assert_eq!(
            DamperTable::new(&[0.0, 1.0], &[0.0]),
            Err(TableError::Length)
        );
        assert_eq!(
            DamperTable::new(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0]),
            Err(TableError::NotIncreasing(2))
        );
        assert_eq!(
            DamperTable::new(&[0.0, 1.0, 2.0], &[0.0, 3.0, 2.0]),
            Err(TableError::NotIncreasing(2))
        );
        assert_eq!(
            DamperTable::new(&[-1.0, 1.0], &[100.0, 200.0]),
            Err(TableError::NotDissipative(0))
        );
    }
}
