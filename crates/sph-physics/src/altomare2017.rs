//! Numerical damping zone (sponge layer) at the end of a flume without a beach.
//!
//! After Altomare, Domínguez, Crespo, González-Cao, Suzuki, Gómez-Gesteira & Troch (2017),
//! "Long-crested wave generation and absorption for SPH-based DualSPHysics model", Coastal
//! Engineering 127, §2.3: over a zone from `x_start` to `x_end` the fluid velocity relaxes
//! towards zero with a rate that grows smoothly from zero at the zone's start,
//!
//! ```text
//! u ← u · exp(−β(x) Δt),  β(x) = rate · s²,  s = clamp((x − x_start)/(x_end − x_start), 0, 1),
//! ```
//!
//! applied once per step after the corrector (model.md eq. 24). The quadratic ramp keeps the
//! reflection from the zone's start small; `x_end` may lie on either side of `x_start`.

/// One damping zone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampingZone {
    /// Where the damping starts (β = 0) (m).
    pub x_start: f64,
    /// Where it reaches its full rate (m); beyond it β = rate.
    pub x_end: f64,
    /// Full relaxation rate β (1/s).
    pub rate: f64,
}

impl DampingZone {
    /// β(x) (1/s).
    pub fn beta(&self, x: f64) -> f64 {
        let len = self.x_end - self.x_start;
        if len == 0.0 {
            return 0.0;
        }
        let s = ((x - self.x_start) / len).clamp(0.0, 1.0);
        self.rate * s * s
    }
}

/// The factor exp(−Σ β Δt) by which the velocity of a fluid particle at `x` is multiplied.
pub fn damping_factor(zones: &[DampingZone], x: f64, dt: f64) -> f64 {
    if zones.is_empty() {
        return 1.0;
    }
    let b: f64 = zones.iter().map(|z| z.beta(x)).sum();
    (-b * dt).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_and_direction() {
        let z = DampingZone {
            x_start: 5.0,
            x_end: 8.0,
            rate: 10.0,
        };
        assert_eq!(z.beta(4.0), 0.0);
        assert!((z.beta(6.5) - 2.5).abs() < 1e-12);
        assert_eq!(z.beta(9.0), 10.0);
        let left = DampingZone {
            x_start: 1.0,
            x_end: 0.0,
            rate: 4.0,
        };
        assert_eq!(left.beta(2.0), 0.0);
        assert!((left.beta(0.5) - 1.0).abs() < 1e-12);
        assert_eq!(damping_factor(&[], 7.0, 0.1), 1.0);
        assert!((damping_factor(&[z], 9.0, 0.1) - (-1.0f64).exp()).abs() < 1e-12);
    }
}
