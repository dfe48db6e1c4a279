//! Piston wave makers: motion laws X(t), U(t) of a paddle that moves rigidly in x.
//!
//! - regular waves, linear theory with Biesel's stroke ([`biesel1951`], model.md eq. 27–32);
//! - cnoidal and solitary waves by Goring's method ([`goring1978`]);
//! - irregular waves from a JONSWAP spectrum ([`hasselmann1973`]);
//! - any signal from a table of (t, X).
//!
//! Periodic and irregular laws start from rest with a ramp r(t) = ½(1 − cos(π t/T_r)) over
//! T_r, applied to the displacement: X = r X_p, U = r U_p + r′ X_p (model.md §3: a ramp over
//! the first period avoids a start-up shock).

pub mod biesel1951;
pub mod elliptic;
pub mod goring1978;
pub mod hasselmann1973;

pub use biesel1951::LinearWave;
pub use goring1978::{CnoidalWave, SolitaryWave};
pub use hasselmann1973::Component;

use std::f64::consts::PI;

/// Piecewise cubic Hermite interpolation of X(t) with the slopes U(t) given at the samples.
/// Outside [t₀, t_n] X is held at its end value and U is zero.
#[derive(Clone, Debug, PartialEq)]
pub struct Hermite {
    /// Sample times (s), increasing.
    pub t: Vec<f64>,
    /// X at the samples (m).
    pub x: Vec<f64>,
    /// dX/dt at the samples (m/s).
    pub u: Vec<f64>,
}

impl Hermite {
    /// A table of samples; `t` must be strictly increasing and the three of equal length ≥ 1.
    pub fn new(t: Vec<f64>, x: Vec<f64>, u: Vec<f64>) -> Self {
        assert!(!t.is_empty() && t.len() == x.len() && t.len() == u.len());
        Hermite { t, x, u }
    }

    /// Samples (t, X) with slopes by finite differences (central inside, one-sided at the ends).
    pub fn from_samples(samples: &[(f64, f64)]) -> Self {
        let n = samples.len();
        let t: Vec<f64> = samples.iter().map(|s| s.0).collect();
        let x: Vec<f64> = samples.iter().map(|s| s.1).collect();
        let u = (0..n)
            .map(|i| {
                if n < 2 {
                    0.0
                } else if i == 0 {
                    (x[1] - x[0]) / (t[1] - t[0])
                } else if i == n - 1 {
                    (x[n - 1] - x[n - 2]) / (t[n - 1] - t[n - 2])
                } else {
                    (x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1])
                }
            })
            .collect();
        Hermite { t, x, u }
    }

    /// (X, U) at time `t`.
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let n = self.t.len();
        if t <= self.t[0] {
            return (self.x[0], 0.0);
        }
        if t >= self.t[n - 1] {
            return (self.x[n - 1], 0.0);
        }
        let i = self.t.partition_point(|&s| s <= t) - 1;
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        let hh = t1 - t0;
        let s = (t - t0) / hh;
        let (x0, x1, m0, m1) = (self.x[i], self.x[i + 1], self.u[i] * hh, self.u[i + 1] * hh);
        let s2 = s * s;
        let s3 = s2 * s;
        let x = (2.0 * s3 - 3.0 * s2 + 1.0) * x0
            + (s3 - 2.0 * s2 + s) * m0
            + (-2.0 * s3 + 3.0 * s2) * x1
            + (s3 - s2) * m1;
        let dx = (6.0 * s2 - 6.0 * s) * x0
            + (3.0 * s2 - 4.0 * s + 1.0) * m0
            + (-6.0 * s2 + 6.0 * s) * x1
            + (3.0 * s2 - 2.0 * s) * m1;
        (x, dx / hh)
    }

    /// (X, U) of the periodic extension with period t_n − t₀.
    pub fn eval_periodic(&self, t: f64) -> (f64, f64) {
        let (t0, t1) = (self.t[0], self.t[self.t.len() - 1]);
        let p = t1 - t0;
        let tt = t0 + (t - t0).rem_euclid(p);
        let n = self.t.len();
        if tt >= self.t[n - 1] {
            return (self.x[n - 1], self.u[n - 1]);
        }
        if tt <= t0 {
            return (self.x[0], self.u[0]);
        }
        self.eval(tt)
    }
}

/// A paddle's motion law, X(t) and U(t) = dX/dt of its displacement from the rest position.
#[derive(Clone, Debug, PartialEq)]
pub enum PaddleLaw {
    /// X = r(t) (S/2) sin(σ t), eq. (27)–(28).
    Regular {
        /// Stroke S (m).
        stroke: f64,
        /// Period T (s).
        period: f64,
        /// Ramp duration T_r (s).
        ramp: f64,
    },
    /// One period of a periodic motion, repeated, with a ramp (cnoidal waves).
    Periodic {
        /// One period, about a zero-mean position.
        period: Hermite,
        /// Ramp duration (s).
        ramp: f64,
    },
    /// A transient motion (solitary wave, a table from a file): X held after its end.
    Transient(Hermite),
    /// A sum of sines with a ramp (irregular waves).
    Components {
        /// The components.
        components: Vec<Component>,
        /// Ramp duration (s).
        ramp: f64,
    },
}

fn ramp(t: f64, tr: f64) -> (f64, f64) {
    if tr <= 0.0 || t >= tr {
        (1.0, 0.0)
    } else if t <= 0.0 {
        (0.0, 0.0)
    } else {
        (
            0.5 * (1.0 - (PI * t / tr).cos()),
            0.5 * PI / tr * (PI * t / tr).sin(),
        )
    }
}

impl PaddleLaw {
    /// (X, U) at time `t` (s).
    pub fn at(&self, t: f64) -> (f64, f64) {
        match self {
            PaddleLaw::Regular {
                stroke,
                period,
                ramp: tr,
            } => {
                let w = 2.0 * PI / period;
                let (r, dr) = ramp(t, *tr);
                let a = 0.5 * stroke;
                (
                    r * a * (w * t).sin(),
                    r * a * w * (w * t).cos() + dr * a * (w * t).sin(),
                )
            }
            PaddleLaw::Periodic { period, ramp: tr } => {
                let (r, dr) = ramp(t, *tr);
                let (x, u) = period.eval_periodic(t);
                (r * x, r * u + dr * x)
            }
            PaddleLaw::Transient(h) => h.eval(t),
            PaddleLaw::Components {
                components,
                ramp: tr,
            } => {
                let (r, dr) = ramp(t, *tr);
                let (mut x, mut u) = (0.0, 0.0);
                for c in components {
                    let ph = c.omega * t + c.phase;
                    x += c.amplitude * ph.sin();
                    u += c.amplitude * c.omega * ph.cos();
                }
                (r * x, r * u + dr * x)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn check_derivative(law: &PaddleLaw, ts: &[f64]) {
        for &t in ts {
            let e = 1e-6;
            let (xp, _) = law.at(t + e);
            let (xm, _) = law.at(t - e);
            let (_, u) = law.at(t);
            assert_relative_eq!(u, (xp - xm) / (2.0 * e), epsilon = 1e-6);
        }
    }

    #[test]
    fn velocity_is_the_derivative_of_position() {
        let ts = [0.13, 0.77, 1.5, 2.3, 4.1];
        check_derivative(
            &PaddleLaw::Regular {
                stroke: 0.1,
                period: 1.2,
                ramp: 2.4,
            },
            &ts,
        );
        let w = CnoidalWave::new(0.12, 2.0, 0.4, 9.81).unwrap();
        check_derivative(
            &PaddleLaw::Periodic {
                period: w.paddle_period(4000),
                ramp: 2.0,
            },
            &ts,
        );
        check_derivative(
            &PaddleLaw::Transient(SolitaryWave::new(0.1, 0.5, 9.81).paddle_motion(4000)),
            &ts,
        );
        check_derivative(
            &PaddleLaw::Components {
                components: hasselmann1973::jonswap_components(0.1, 1.5, 3.3, 0.5, 50, 1, 9.81),
                ramp: 3.0,
            },
            &ts,
        );
    }

    #[test]
    fn starts_at_rest_and_reaches_full_stroke() {
        let law = PaddleLaw::Regular {
            stroke: 0.2,
            period: 1.0,
            ramp: 1.0,
        };
        assert_eq!(law.at(0.0), (0.0, 0.0));
        let (x, _) = law.at(3.25);
        assert_relative_eq!(x, 0.1, epsilon = 1e-12);
    }

    #[test]
    fn hermite_reproduces_cubics_and_holds_ends() {
        let f = |t: f64| 0.3 * t * t * t - t + 2.0;
        let df = |t: f64| 0.9 * t * t - 1.0;
        let ts: Vec<f64> = (0..5).map(|i| i as f64 * 0.5).collect();
        let h = Hermite::new(
            ts.clone(),
            ts.iter().map(|&t| f(t)).collect(),
            ts.iter().map(|&t| df(t)).collect(),
        );
        for t in [0.1, 0.7, 1.33, 1.99] {
            let (x, u) = h.eval(t);
            assert_relative_eq!(x, f(t), epsilon = 1e-12);
            assert_relative_eq!(u, df(t), epsilon = 1e-12);
        }
        assert_eq!(h.eval(5.0), (f(2.0), 0.0));
        let s = Hermite::from_samples(&[(0.0, 0.0), (1.0, 1.0), (2.0, 4.0)]);
        assert_relative_eq!(s.eval(1.0).1, 2.0, epsilon = 1e-12);
    }
}
