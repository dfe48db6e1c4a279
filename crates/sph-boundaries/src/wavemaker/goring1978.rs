//! Paddle motion for long waves by Goring's method: the piston moves with the depth-averaged
//! velocity of the target wave at the paddle,
//!
//! ```text
//! dX/dt = c η(X, t) / (d + η(X, t)),
//! ```
//!
//! integrated in time (the phase is taken at the paddle's own position X).
//!
//! Goring, D. G. (1978), *Tsunamis — the propagation of long waves onto a shelf*, PhD thesis,
//! California Institute of Technology, report KH-R-38, §2.2. The solitary wave is the
//! first-order (Boussinesq) one, η = H sech²(κ(x − ct)), κ = √(3H/(4d³)), c = √(g(d + H)).
//! The cnoidal wave is the first-order (Korteweg–de Vries) one,
//! η = η₂ + H cn²(2K(m)(x/λ − t/T) | m), with λ = d √(16 m d/(3H)) K(m),
//! c = √(gd) [1 + (H/(m d))(1 − m/2 − 3E(m)/(2K(m)))], η₂ = (H/m)(1 − m − E/K) (so that the mean
//! of η over a wavelength is zero), and m found from λ/c = T (e.g. Svendsen 2006,
//! *Introduction to nearshore hydrodynamics*, §11.3). For a periodic wave in a closed flume
//! the mean of c η/(d + η) over a period is taken out so that the paddle oscillates about a
//! fixed mean position (no net volume flux through the paddle), as a closed tank requires.
//! Limits: first-order theories, valid for long waves (Ursell number H λ²/d³ ≳ 20, kd ≲ 1);
//! the method sets only the depth-averaged velocity, so the generated wave carries small
//! spurious free harmonics when kd is not small.

use super::elliptic::{cn, complete_ke};
use super::Hermite;

/// A first-order cnoidal wave of height H, period T in depth d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CnoidalWave {
    /// Height H (m).
    pub height: f64,
    /// Period T (s).
    pub period: f64,
    /// Depth d (m).
    pub depth: f64,
    /// Elliptic parameter m (0 < m < 1).
    pub m: f64,
    /// Complementary parameter m₁ = 1 − m, kept to full precision.
    pub m1: f64,
    /// K(m).
    pub k_m: f64,
    /// E(m).
    pub e_m: f64,
    /// Wavelength λ (m).
    pub length: f64,
    /// Phase speed c (m/s).
    pub celerity: f64,
    /// Trough level η₂ below the still-water level (m, negative).
    pub trough: f64,
}

fn cnoidal_for(m1: f64, height: f64, depth: f64, g: f64) -> (f64, f64, f64, f64, f64) {
    let m = 1.0 - m1;
    let (k, e) = complete_ke(m1);
    let length = depth * (16.0 * m * depth / (3.0 * height)).sqrt() * k;
    let c = (g * depth).sqrt() * (1.0 + height / (m * depth) * (1.0 - 0.5 * m - 1.5 * e / k));
    (k, e, length, c, height / m * (1.0 - m - e / k))
}

impl CnoidalWave {
    /// The cnoidal wave of height `height` (m) and period `period` (s) in depth `depth` (m);
    /// `None` if no m in (0, 1) gives that period (a wave too short for cnoidal theory).
    pub fn new(height: f64, period: f64, depth: f64, g: f64) -> Option<Self> {
        // T(m) = λ/c rises with m; bisect in s = −ln(1 − m)
        let t_of = |s: f64| {
            let (_, _, l, c, _) = cnoidal_for((-s).exp(), height, depth, g);
            if c > 0.0 {
                l / c
            } else {
                f64::NAN
            }
        };
        // small m gives a vanishing, then negative, first-order celerity (T → ∞ then < 0):
        // bracket the root scanning down from m₁ = e⁻³⁶ on the long-wave branch
        let mut hi = 36.0f64;
        if t_of(hi).is_nan() || t_of(hi) < period {
            return None;
        }
        let mut lo = hi;
        loop {
            lo *= 0.9;
            let t = t_of(lo);
            if t.is_nan() || t <= 0.0 || lo < 1e-3 {
                return None;
            }
            if t < period {
                break;
            }
            hi = lo;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let tm = t_of(mid);
            if tm.is_nan() || tm <= 0.0 || tm < period {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-13 {
                break;
            }
        }
        let m1 = (-(0.5 * (lo + hi))).exp();
        let (k_m, e_m, length, celerity, trough) = cnoidal_for(m1, height, depth, g);
        Some(CnoidalWave {
            height,
            period,
            depth,
            m: 1.0 - m1,
            m1,
            k_m,
            e_m,
            length,
            celerity,
            trough,
        })
    }

    /// Surface elevation η (m) at phase θ = x/λ − t/T (period 1).
    pub fn eta(&self, theta: f64) -> f64 {
        let c = cn(2.0 * self.k_m * theta, self.m1);
        self.trough + self.height * c * c
    }

    /// One period of the paddle motion (X, U) about a zero-mean position, sampled at `n`
    /// intervals (Goring's method with the mean velocity removed).
    pub fn paddle_period(&self, n: usize) -> Hermite {
        let period = self.period;
        let dt = period / n as f64;
        let rhs = |x: f64, t: f64, ubar: f64| {
            let e = self.eta(x / self.length - t / period);
            self.celerity * e / (self.depth + e) - ubar
        };
        let mut ubar = 0.0;
        let mut xs = vec![0.0; n + 1];
        for _ in 0..30 {
            let mut x = 0.0;
            xs[0] = 0.0;
            for i in 0..n {
                let t = i as f64 * dt;
                let k1 = rhs(x, t, ubar);
                let k2 = rhs(x + 0.5 * dt * k1, t + 0.5 * dt, ubar);
                let k3 = rhs(x + 0.5 * dt * k2, t + 0.5 * dt, ubar);
                let k4 = rhs(x + dt * k3, t + dt, ubar);
                x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                xs[i + 1] = x;
            }
            let drift = x;
            ubar += drift / period;
            if drift.abs() < 1e-13 {
                break;
            }
        }
        let mean = xs[..n].iter().sum::<f64>() / n as f64;
        let t: Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
        let x: Vec<f64> = xs.iter().map(|v| v - mean).collect();
        let u: Vec<f64> = (0..=n).map(|i| rhs(xs[i], t[i], ubar)).collect();
        Hermite::new(t, x, u)
    }
}

/// A first-order solitary wave of height H in depth d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolitaryWave {
    /// Height H (m).
    pub height: f64,
    /// Depth d (m).
    pub depth: f64,
    /// κ = √(3H/(4d³)) (1/m).
    pub kappa: f64,
    /// c = √(g(d + H)) (m/s).
    pub celerity: f64,
}

impl SolitaryWave {
    /// The solitary wave of height `height` (m) in depth `depth` (m).
    pub fn new(height: f64, depth: f64, g: f64) -> Self {
        SolitaryWave {
            height,
            depth,
            kappa: (3.0 * height / (4.0 * depth.powi(3))).sqrt(),
            celerity: (g * (depth + height)).sqrt(),
        }
    }

    /// Goring's stroke estimate S = √(16 H d / 3) (m).
    pub fn stroke_estimate(&self) -> f64 {
        (16.0 * self.height * self.depth / 3.0).sqrt()
    }

    /// Time at which the crest leaves the paddle (s): η at the paddle at t = 0 is 0.2 % of H.
    pub fn crest_time(&self) -> f64 {
        (1.0 / 0.002f64.sqrt()).acosh() / (self.kappa * self.celerity)
    }

    /// The paddle motion from X = 0 at t = 0 to rest after the wave has left, sampled at `n`
    /// intervals over [0, 2·crest_time].
    pub fn paddle_motion(&self, n: usize) -> Hermite {
        let tc = self.crest_time();
        let end = 2.0 * tc;
        let dt = end / n as f64;
        let rhs = |x: f64, t: f64| {
            let s = 1.0 / (self.kappa * (x - self.celerity * (t - tc))).cosh();
            let e = self.height * s * s;
            self.celerity * e / (self.depth + e)
        };
        let mut t = vec![0.0; n + 1];
        let mut xs = vec![0.0; n + 1];
        let mut us = vec![rhs(0.0, 0.0); n + 1];
        let mut x = 0.0;
        for i in 0..n {
            let ti = i as f64 * dt;
            let k1 = rhs(x, ti);
            let k2 = rhs(x + 0.5 * dt * k1, ti + 0.5 * dt);
            let k3 = rhs(x + 0.5 * dt * k2, ti + 0.5 * dt);
            let k4 = rhs(x + dt * k3, ti + dt);
            x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t[i + 1] = ti + dt;
            xs[i + 1] = x;
            us[i + 1] = rhs(x, ti + dt);
        }
        Hermite::new(t, xs, us)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cnoidal_wave_is_consistent() {
        // the paper's problem 3: d = 0.4 m, H = 0.12 m, T = 2 s
        let w = CnoidalWave::new(0.12, 2.0, 0.4, 9.81).expect("a cnoidal wave");
        assert!(w.m > 0.8 && w.m < 0.9, "m = {}", w.m);
        assert_relative_eq!(w.length / w.celerity, 2.0, max_relative = 1e-9);
        // crest − trough = H, zero mean over a wavelength
        let n = 4000;
        let etas: Vec<f64> = (0..n).map(|i| w.eta(i as f64 / n as f64)).collect();
        let max = etas.iter().cloned().fold(f64::MIN, f64::max);
        let min = etas.iter().cloned().fold(f64::MAX, f64::min);
        assert_relative_eq!(max - min, 0.12, max_relative = 1e-9);
        let mean = etas.iter().sum::<f64>() / n as f64;
        assert!(mean.abs() < 1e-9, "mean {mean}");
        // λ close to the linear wavelength √(gd)·T for a long wave
        assert!(w.length > 3.5 && w.length < 4.8, "λ = {}", w.length);
    }

    #[test]
    fn cnoidal_paddle_is_periodic_and_moves_the_right_volume() {
        let w = CnoidalWave::new(0.12, 2.0, 0.4, 9.81).unwrap();
        let p = w.paddle_period(2000);
        let (x0, _) = p.eval(0.0);
        let (x1, _) = p.eval(2.0);
        assert!((x1 - x0).abs() < 1e-9);
        // the volume pushed forward during the crest ≈ the crest volume above the mean level
        let stroke = p.x.iter().cloned().fold(f64::MIN, f64::max)
            - p.x.iter().cloned().fold(f64::MAX, f64::min);
        let n = 4000;
        let crest_vol: f64 = (0..n)
            .map(|i| w.eta(i as f64 / n as f64).max(0.0))
            .sum::<f64>()
            * w.length
            / n as f64;
        assert_relative_eq!(stroke * 0.4, crest_vol, max_relative = 0.25);
    }

    #[test]
    fn solitary_paddle_stroke_is_gorings() {
        let w = SolitaryWave::new(0.1, 0.5, 9.81);
        let p = w.paddle_motion(4000);
        let (xend, uend) = p.eval(*p.t.last().unwrap());
        // Goring's S = √(16Hd/3) is the volume estimate d·S = ∫η dx = 2H/κ, which neglects
        // η against d in the paddle velocity: the paddle's stroke is a little shorter
        let s = w.stroke_estimate();
        assert_relative_eq!(s * 0.5, 2.0 * 0.1 / w.kappa, max_relative = 1e-12);
        assert!(xend < s && xend > 0.85 * s, "stroke {xend} against {s}");
        assert!(uend.abs() < 0.01 * w.celerity * 0.1 / 0.6);
    }
}
