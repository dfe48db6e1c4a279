//! Tait equation of state, model.md eq. (19) (Batchelor 1967; Monaghan 1994):
//! P = B[(ρ/ρ0)^γ − 1] + P_b, B = ρ0 c0²/γ.

/// The Tait equation of state of one phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    /// Reference density ρ0 (kg/m³).
    pub rho0: f64,
    /// Speed of sound c0 (m/s).
    pub c0: f64,
    /// Exponent γ.
    pub gamma: f64,
    /// B = ρ0 c0²/γ (Pa).
    pub b: f64,
    /// Background pressure P_b (Pa).
    pub pb: f64,
}

impl Tait {
    /// The EOS for ρ0, c0, γ and background pressure P_b.
    pub fn new(rho0: f64, c0: f64, gamma: f64, pb: f64) -> Self {
        Tait {
            rho0,
            c0,
            gamma,
            b: rho0 * c0 * c0 / gamma,
            pb,
        }
    }

    /// Pressure (Pa) at density ρ (kg/m³).
    #[inline]
    pub fn pressure(&self, rho: f64) -> f64 {
        let ratio = rho / self.rho0;
        // γ = 7 is the common case: three multiplications instead of powf.
        let pow = if self.gamma == 7.0 {
            let r2 = ratio * ratio;
            let r3 = r2 * ratio;
            r3 * r3 * ratio
        } else {
            ratio.powf(self.gamma)
        };
        self.b * (pow - 1.0) + self.pb
    }

    /// Internal (compression) energy per unit mass at density ρ (J/kg), zero at ρ0:
    /// e(ρ) = ∫_{ρ0}^{ρ} P(ρ')/ρ'² dρ' = (B/ρ0) (r^{γ−1} − 1)/(γ − 1) + (P_b − B)(1/ρ0 − 1/ρ),
    /// r = ρ/ρ0 ((B/ρ0) ln r for γ = 1): the work the pressure stores, so that a flow without
    /// dissipation keeps kinetic + potential + internal energy.
    pub fn internal_energy(&self, rho: f64) -> f64 {
        let r = rho / self.rho0;
        let stiff = if self.gamma == 1.0 {
            r.ln()
        } else {
            (r.powf(self.gamma - 1.0) - 1.0) / (self.gamma - 1.0)
        };
        self.b / self.rho0 * stiff + (self.pb - self.b) * (1.0 / self.rho0 - 1.0 / rho)
    }

    /// Density (kg/m³) at which the gauge pressure above P_b is `p_gauge` (Pa): the inverse of
    /// [`Tait::pressure`], ρ = ρ0 (1 + p_gauge/B)^{1/γ}.
    #[inline]
    pub fn density_for_gauge_pressure(&self, p_gauge: f64) -> f64 {
        self.rho0 * (1.0 + p_gauge / self.b).powf(1.0 / self.gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_is_pb_at_rest_density() {
        let t = Tait::new(1000.0, 20.0, 7.0, 5.0);
        assert_eq!(t.pressure(1000.0), 5.0);
    }

    #[test]
    fn internal_energy_is_the_integral_of_p_over_rho_squared() {
        for (gamma, pb) in [(7.0, 0.0), (7.0, 500.0), (1.0, 20.0), (3.5, 0.0)] {
            let t = Tait::new(1000.0, 20.0, gamma, pb);
            assert_eq!(t.internal_energy(1000.0), 0.0);
            for rho in [990.0, 1003.0, 1020.0] {
                let d = 1e-3;
                let de = (t.internal_energy(rho + d) - t.internal_energy(rho - d)) / (2.0 * d);
                let p = t.pressure(rho) / (rho * rho);
                assert!(
                    (de - p).abs() < 1e-6 * p.abs().max(1e-3),
                    "γ {gamma}: {de} vs {p}"
                );
            }
        }
    }

    #[test]
    fn inverse_round_trips() {
        for gamma in [7.0, 1.0, 3.5] {
            let t = Tait::new(800.0, 15.0, gamma, 0.0);
            for p in [0.0, 10.0, 2.0e4] {
                let rho = t.density_for_gauge_pressure(p);
                assert!((t.pressure(rho) - p).abs() < 1e-9 * (1.0 + p));
            }
        }
    }

    #[test]
    fn gamma7_fast_path_matches_powf() {
        let t = Tait::new(1000.0, 30.0, 7.0, 0.0);
        let rho = 1012.345;
        let slow = t.b * ((rho / 1000.0f64).powf(7.0) - 1.0);
        assert!((t.pressure(rho) - slow).abs() < 1e-9 * slow.abs());
    }
}
