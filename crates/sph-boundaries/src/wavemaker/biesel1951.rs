//! Linear piston wave maker: the dispersion relation and Biesel's transfer function.
//!
//! Biesel, F. & Suquet, F. (1951), "Les appareils générateurs de houle en laboratoire",
//! La Houille Blanche 6; in the form of Dean & Dalrymple (1991), *Water wave mechanics for
//! engineers and scientists*, §6.2. model.md §3, eq. (27)–(32):
//!
//! - paddle X(t) = (S/2) sin(σt) (27), U(t) = (S/2) σ cos(σt) (28);
//! - σ = 2π/T, σ² = g k tanh(kd) (29), k = 2π/L (30), L = L0 tanh(kd) (31), L0 = gT²/(2π) (32);
//! - H/S = 2 (cosh 2kd − 1) / (sinh 2kd + 2kd).

use std::f64::consts::PI;

/// The wave number k (1/m) of a linear wave of period `period` (s) in depth `depth` (m) under
/// gravity `g` (m/s²): the root of σ² = g k tanh(kd) (29), by Newton's method from the
/// deep/shallow-water blend of Fenton & McKee (1990).
pub fn wave_number(period: f64, depth: f64, g: f64) -> f64 {
    let sigma = 2.0 * PI / period;
    let k0 = sigma * sigma / g;
    // Fenton & McKee (1990) explicit approximation, accurate to 1.7 %
    let mut k = k0 / (((k0 * depth).powf(0.75)).tanh()).powf(2.0 / 3.0);
    for _ in 0..50 {
        let t = (k * depth).tanh();
        let f = g * k * t - sigma * sigma;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let dk = f / df;
        k -= dk;
        if dk.abs() < 1e-14 * k {
            break;
        }
    }
    k
}

/// Biesel's piston transfer function H/S = 2 (cosh 2kd − 1) / (sinh 2kd + 2kd).
pub fn height_to_stroke(kd: f64) -> f64 {
    2.0 * ((2.0 * kd).cosh() - 1.0) / ((2.0 * kd).sinh() + 2.0 * kd)
}

/// Derived parameters of a linear regular wave.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearWave {
    /// Wave number k (1/m).
    pub k: f64,
    /// Wavelength L (m).
    pub length: f64,
    /// kd.
    pub kd: f64,
    /// Phase speed L/T (m/s).
    pub celerity: f64,
    /// Group velocity (m/s), n·c with n = ½(1 + 2kd/sinh 2kd).
    pub group_velocity: f64,
    /// Biesel's H/S.
    pub height_to_stroke: f64,
}

impl LinearWave {
    /// The linear wave of period `period` (s) in depth `depth` (m) under gravity `g` (m/s²).
    pub fn new(period: f64, depth: f64, g: f64) -> Self {
        let k = wave_number(period, depth, g);
        let kd = k * depth;
        let length = 2.0 * PI / k;
        let c = length / period;
        let n = 0.5 * (1.0 + 2.0 * kd / (2.0 * kd).sinh());
        LinearWave {
            k,
            length,
            kd,
            celerity: c,
            group_velocity: n * c,
            height_to_stroke: height_to_stroke(kd),
        }
    }

    /// The Ursell number H L² / d³ of a wave of height `height` in depth `depth`.
    pub fn ursell(&self, height: f64, depth: f64) -> f64 {
        height * self.length * self.length / depth.powi(3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn model_md_example() {
        // model.md §3: d = 0.4 m, T = 2 s gives kd = 0.6802, L = 3.695 m, H/S = 0.6772
        let w = LinearWave::new(2.0, 0.4, 9.81);
        assert_relative_eq!(w.kd, 0.6802, epsilon = 5e-5);
        assert_relative_eq!(w.length, 3.695, epsilon = 5e-4);
        assert_relative_eq!(w.height_to_stroke, 0.6772, epsilon = 5e-5);
    }

    #[test]
    fn dispersion_holds_and_limits() {
        for (t, d) in [(0.5, 10.0), (1.2, 0.5), (2.0, 2.5), (20.0, 0.1)] {
            let w = LinearWave::new(t, d, 9.81);
            let s = 2.0 * PI / t;
            assert_relative_eq!(s * s, 9.81 * w.k * (w.k * d).tanh(), max_relative = 1e-12);
            // L = L0 tanh(kd), eq. (31)-(32)
            assert_relative_eq!(
                w.length,
                9.81 * t * t / (2.0 * PI) * w.kd.tanh(),
                max_relative = 1e-12
            );
        }
        // shallow water: H/S → kd; deep water: H/S → 2
        assert_relative_eq!(height_to_stroke(1e-3), 1e-3, max_relative = 1e-3);
        assert_relative_eq!(height_to_stroke(20.0), 2.0, max_relative = 1e-6);
        // the flume: d = 0.5 m, T = 1.2 s, kd ≈ 1.53, L ≈ 2.05 m
        let w = LinearWave::new(1.2, 0.5, 9.81);
        assert_relative_eq!(w.kd, 1.53, epsilon = 0.01);
        assert_relative_eq!(w.length, 2.05, epsilon = 0.01);
    }
}
