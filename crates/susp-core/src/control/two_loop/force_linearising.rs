//! Inner force loop of Zhang et al. 2007: feedback
//! linearisation of the fast-valve actuator of
//! [`ForceActuatorQuarterCar`](crate::plant::force_actuator::ForceActuatorQuarterCar) with a
//! force saturation and an anti-windup state ξ.
//!
//! ```text
//! u  = h / ( c A √(P_s − sgn(h) sat(F)/A) )
//! h  = a A² (z_s' − z_u') + (b − λ_t) sat(F) + λ_t (F_d + ξ) + F_d' + ξ'
//! ξ' = −λ_c ξ − k_c λ_c (F − sat(F)),      sat(F) = clamp(F, −F_max, F_max)
//! ```
//!
//! Inside |F| ≤ F_max (and with ξ decayed to 0) substituting u into the plant gives
//! F' = −λ_t (F − F_d) + F_d', i.e. the force error e = F − F_d obeys e' = −λ_t e. Outside, ξ
//! lowers the effective demand F_d + ξ until F returns inside the limit. F_max < P_s A keeps the
//! square root's argument ≥ P_s − F_max/A > 0. The law uses the controller's nominal a, b, c, A,
//! P_s; F and z_s' − z_u' are measured. Every outer loop (sliding mode, LQG) commands it with a
//! desired force F_d and its rate F_d'.

use crate::num::{exp, sgn, sqrt};
use crate::plant::HydraulicParams;

/// Gains and limit of the inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InnerGains {
    /// Force-error decay rate λ_t, 1/s (paper: 1300).
    pub lambda_t: f64,
    /// Anti-windup decay rate λ_c, 1/s (paper: 2200).
    pub lambda_c: f64,
    /// Anti-windup gain k_c (paper: 20).
    pub k_c: f64,
    /// Force saturation F_max, N (below P_s A).
    pub f_max: f64,
}

impl InnerGains {
    /// The paper's gains with F_max = `f_max_ratio` P_s A.
    pub fn paper(hyd: &HydraulicParams, f_max_ratio: f64) -> Self {
        Self {
            lambda_t: 1300.0,
            lambda_c: 2200.0,
            k_c: 20.0,
            f_max: f_max_ratio * hyd.ps * hyd.area,
        }
    }
}

/// The feedback-linearising force controller with its anti-windup state.
#[derive(Debug, Clone, Copy)]
pub struct ForceLinearising {
    hyd: HydraulicParams,
    /// Gains.
    pub gains: InnerGains,
    /// Anti-windup state ξ, N.
    pub xi: f64,
    excess: f64,
}

impl ForceLinearising {
    /// The law for nominal actuator parameters `hyd` (a = α, b = β, c = γ).
    pub fn new(hyd: HydraulicParams, gains: InnerGains) -> Self {
        Self {
            hyd,
            gains,
            xi: 0.0,
            excess: 0.0,
        }
    }

    /// sat(F), N.
    pub fn sat(&self, f: f64) -> f64 {
        f.clamp(-self.gains.f_max, self.gains.f_max)
    }

    /// The valve command u (m) for measured force `f` (N), suspension velocity `v_rel`
    /// (z_s' − z_u', m/s), demand `f_d` (N) and its rate `f_d_dot` (N/s), `dt` s after the
    /// previous call (0 at the first). ξ is advanced over `dt` exactly for the excess F − sat(F)
    /// held since the previous call: ξ(t+dt) = e^(−λ_c dt) ξ − (1 − e^(−λ_c dt)) k_c excess.
    pub fn command(&mut self, dt: f64, f: f64, v_rel: f64, f_d: f64, f_d_dot: f64) -> f64 {
        let g = &self.gains;
        let h = &self.hyd;
        let decay = exp(-g.lambda_c * dt);
        self.xi = decay * self.xi - (1.0 - decay) * g.k_c * self.excess;
        let sat = self.sat(f);
        self.excess = f - sat;
        let xi_dot = -g.lambda_c * self.xi - g.k_c * g.lambda_c * self.excess;
        let hh = h.alpha * h.area * h.area * v_rel
            + (h.beta - g.lambda_t) * sat
            + g.lambda_t * (f_d + self.xi)
            + f_d_dot
            + xi_dot;
        hh / (h.gamma * h.area * sqrt(h.ps - sgn(hh) * sat / h.area))
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::SVector;

    use super::*;
    use crate::integrate::rk4_step;
    use crate::plant::force_actuator::ForceActuatorQuarterCar;
    use crate::plant::params::ALLEYNE_HEDRICK;
    use crate::plant::{Plant, RoadSample};

    /// One RK4 step of the plant on a flat road under the held command `u`.
    fn step(
        plant: &ForceActuatorQuarterCar,
        x: &SVector<f64, 5>,
        u: f64,
        dt: f64,
    ) -> SVector<f64, 5> {
        let road = RoadSample::default();
        let mut f = |_: f64, x: &SVector<f64, 5>| plant.derivative(x, &u, &road);
        let k1 = f(0.0, x);
        rk4_step(&mut f, 0.0, x, dt, &k1)
    }

    /// Closed loop at a constant demand F_d (F_d' = 0) on a moving car, sampled every `dt`
    /// with the command held in between; returns the fitted decay rate of |F − F_d| over
    /// [t0, t1].
    fn decay_rate(dt: f64, f_d: f64, f0: f64) -> f64 {
        let plant = ForceActuatorQuarterCar {
            car: ALLEYNE_HEDRICK.car,
            hyd: ALLEYNE_HEDRICK.hydraulic,
        };
        let mut law = ForceLinearising::new(plant.hyd, InnerGains::paper(&plant.hyd, 0.95));
        // A car already moving, so the a A² (z_s' − z_u') term is exercised.
        let mut x = SVector::from([0.0, 0.3, 0.0, -0.2, f0]);
        let (t0, t1) = (1e-3, 4e-3);
        let (mut e0, mut e1) = (0.0, 0.0);
        let mut t = 0.0;
        let mut first = true;
        while t < t1 + 0.5 * dt {
            if (t - t0).abs() < 0.5 * dt {
                e0 = x[4] - f_d;
            }
            if (t - t1).abs() < 0.5 * dt {
                e1 = x[4] - f_d;
            }
            let u = law.command(if first { 0.0 } else { dt }, x[4], x[1] - x[3], f_d, 0.0);
            first = false;
            x = step(&plant, &x, u, dt);
            t += dt;
        }
        assert!(e0.abs() > 0.0 && e1.abs() > 0.0 && e0.signum() == e1.signum());
        (e0 / e1).ln() / (t1 - t0)
    }

    #[test]
    fn force_error_decays_at_lambda_t() {
        for (f_d, f0) in [(1500.0, 0.0), (-2000.0, 500.0), (0.0, -1000.0)] {
            let rate = decay_rate(1e-6, f_d, f0);
            assert!((rate / 1300.0 - 1.0).abs() < 0.01, "rate {rate} 1/s");
        }
        // Sampled at 100 kHz the zero-order hold costs a few per cent at most.
        let rate = decay_rate(1e-5, 1500.0, 0.0);
        assert!((rate / 1300.0 - 1.0).abs() < 0.03, "rate {rate} 1/s");
    }

    #[test]
    fn saturation_winds_xi_down_and_holds_force_near_the_limit() {
        let plant = ForceActuatorQuarterCar {
            car: ALLEYNE_HEDRICK.car,
            hyd: ALLEYNE_HEDRICK.hydraulic,
        };
        let gains = InnerGains::paper(&plant.hyd, 0.9);
        let mut law = ForceLinearising::new(plant.hyd, gains);
        let dt = 1e-5;
        let mut x = SVector::<f64, 5>::zeros();
        let f_d = 2.0 * plant.force_bound();
        let mut peak: f64 = 0.0;
        for k in 0..5000 {
            let u = law.command(if k == 0 { 0.0 } else { dt }, x[4], 0.0, f_d, 0.0);
            x = step(&plant, &x, u, dt);
            plant.check(0.0, &x).expect("force stays below P_s A");
            peak = peak.max(x[4]);
        }
        assert!(law.xi < 0.0, "ξ winds down against the excess");
        assert!(peak < plant.force_bound());
        assert!((x[4] / gains.f_max - 1.0).abs() < 0.05, "F = {}", x[4]);
    }
}
