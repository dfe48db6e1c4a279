//! The wave cases: `regular-waves-flume` (linear regular waves in a flat flume with a damping
//! zone) and `cnoidal-beach-1in35` (the paper's problem 3, cnoidal waves on a 1:35 beach).
//!
//! Wave height at a gauge = the mean zero-upcrossing height over a window: the record in the
//! window minus its mean is cut at its upcrossings of zero, and each wave's height is its
//! maximum minus its minimum. Windows open one period after the first fully ramped wave can
//! reach the gauge (ramp + travel at the group velocity + one period).

use super::{with_sets, Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::{anyhow, Result};
use sph_boundaries::wavemaker::{CnoidalWave, LinearWave};
use sph_case::{Case, Motion};
use sph_cli::plot::{Series, Style};
use sph_sim::output::csv::CsvTable;
use sph_sim::RunReport;
use std::f64::consts::PI;

mod beach;
mod flume;

pub use beach::run_cnoidal;
pub use flume::run_regular;

/// Statistics of the waves in a window of a gauge record.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveStats {
    /// Mean zero-upcrossing height (m).
    pub height: f64,
    /// Number of whole waves.
    pub waves: usize,
    /// Mean level over the window (m above still water): the set-up (or set-down).
    pub mean: f64,
    /// Mean crest elevation (m above still water).
    pub crest: f64,
    /// Mean trough elevation (m above still water).
    pub trough: f64,
}

/// Zero-upcrossing analysis of η(t) over [t0, t1]; NaN heights where no whole wave fits.
pub fn wave_stats(t: &[f64], eta: &[f64], t0: f64, t1: f64) -> WaveStats {
    let idx: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= t0 && t[i] <= t1 && eta[i].is_finite())
        .collect();
    if idx.len() < 3 {
        return WaveStats {
            height: f64::NAN,
            mean: f64::NAN,
            crest: f64::NAN,
            trough: f64::NAN,
            waves: 0,
        };
    }
    let mean = idx.iter().map(|&i| eta[i]).sum::<f64>() / idx.len() as f64;
    let ups: Vec<usize> = idx
        .windows(2)
        .filter(|w| eta[w[0]] - mean < 0.0 && eta[w[1]] - mean >= 0.0)
        .map(|w| w[1])
        .collect();
    let (mut hs, mut cs, mut ts) = (Vec::new(), Vec::new(), Vec::new());
    for w in ups.windows(2) {
        let seg = &eta[w[0]..w[1]];
        let max = seg
            .iter()
            .cloned()
            .filter(|v| v.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        let min = seg
            .iter()
            .cloned()
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min);
        hs.push(max - min);
        cs.push(max);
        ts.push(min);
    }
    let avg = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    WaveStats {
        height: avg(&hs),
        waves: hs.len(),
        mean,
        crest: avg(&cs),
        trough: avg(&ts),
    }
}

/// The complex amplitude Z of the component at ω of η(t) = Re[Z e^{−iωt}] over [t0, t1]
/// (trapezoidal rule).
pub(super) fn fourier(t: &[f64], eta: &[f64], omega: f64, t0: f64, t1: f64) -> (f64, f64) {
    let (mut re, mut im, mut span) = (0.0, 0.0, 0.0);
    for i in 1..t.len() {
        if t[i - 1] < t0 || t[i] > t1 || !eta[i].is_finite() || !eta[i - 1].is_finite() {
            continue;
        }
        let dt = t[i] - t[i - 1];
        for (tt, e) in [(t[i - 1], eta[i - 1]), (t[i], eta[i])] {
            re += 0.5 * dt * e * (omega * tt).cos();
            im += 0.5 * dt * e * (omega * tt).sin();
        }
        span += dt;
    }
    (2.0 * re / span, 2.0 * im / span)
}

/// The amplitude of the first harmonic at ω of `v(t)` over [t0, t1], about the mean of its
/// samples there (so that a window a sample short of whole periods leaks nothing of the mean).
pub fn amplitude(t: &[f64], v: &[f64], omega: f64, t0: f64, t1: f64) -> f64 {
    let inside: Vec<f64> = t
        .iter()
        .zip(v)
        .filter(|(&t, v)| t >= t0 && t <= t1 && v.is_finite())
        .map(|(_, &v)| v)
        .collect();
    let mean = inside.iter().sum::<f64>() / inside.len().max(1) as f64;
    let about: Vec<f64> = v.iter().map(|v| v - mean).collect();
    let (re, im) = fourier(t, &about, omega, t0, t1);
    re.hypot(im)
}

/// Reflection coefficient |R|/|I| by the two-gauge method of Goda & Suzuki (1976) at the wave
/// number k, from gauges at x1, x2 over [t0, t1].
#[allow(clippy::too_many_arguments)]
pub fn goda_suzuki(
    t: &[f64],
    eta1: &[f64],
    eta2: &[f64],
    x1: f64,
    x2: f64,
    k: f64,
    omega: f64,
    t0: f64,
    t1: f64,
) -> (f64, f64, f64) {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let sub = |a: C, b: C| (a.0 - b.0, a.1 - b.1);
    let ex = |p: f64| (p.cos(), p.sin());
    let abs = |a: C| (a.0 * a.0 + a.1 * a.1).sqrt();
    let z1 = fourier(t, eta1, omega, t0, t1);
    let z2 = fourier(t, eta2, omega, t0, t1);
    // Z(x) = I e^{ikx} + R e^{−ikx}
    let d = 2.0 * (k * (x1 - x2)).sin(); // D = 2i sin(k(x1 − x2))
    let i_num = sub(mul(z1, ex(-k * x2)), mul(z2, ex(-k * x1)));
    let r_num = sub(mul(z2, ex(k * x1)), mul(z1, ex(k * x2)));
    let (ai, ar) = (abs(i_num) / d.abs(), abs(r_num) / d.abs());
    (ar / ai, 2.0 * ai, 2.0 * ar)
}

pub(super) fn first_paddle(case: &Case) -> Result<sph_case::Paddle> {
    case.geometry
        .paddles
        .first()
        .cloned()
        .ok_or_else(|| anyhow!("the case has no paddle"))
}

/// A regular wave paddle's wave: its height (m), period (s) and ramp (periods).
#[derive(Clone, Copy, Debug)]
pub(super) struct RegularWave {
    pub height: f64,
    pub period: f64,
    pub ramp_periods: f64,
}

/// The case's first paddle and its regular wave (`what` names the case's kind in the error
/// when the paddle is not `Regular` with a height).
pub(super) fn regular_paddle(case: &Case, what: &str) -> Result<(sph_case::Paddle, RegularWave)> {
    let paddle = first_paddle(case)?;
    let Motion::Regular {
        height,
        period,
        ramp_periods,
        ..
    } = paddle.motion
    else {
        return Err(anyhow!("the {what}'s paddle must be Regular"));
    };
    let height = height.ok_or_else(|| anyhow!("the {what}'s paddle must give a height"))?;
    Ok((
        paddle,
        RegularWave {
            height,
            period,
            ramp_periods,
        },
    ))
}

pub(super) fn gauge_x(case: &Case, name: &str) -> Result<f64> {
    case.output
        .gauges
        .iter()
        .find(|g| g.name == name)
        .map(|g| g.x)
        .ok_or_else(|| anyhow!("the case has no gauge `{name}`"))
}

pub(super) fn column(t: &CsvTable, name: &str) -> Result<Vec<f64>> {
    t.column(name)
        .ok_or_else(|| anyhow!("no column `{name}` in gauges.csv"))
}

/// The wave height's error at the flume's gauges against the paddle's H (%).
const FLUME_HEIGHT: ByResolution = ByResolution {
    full: Bound::within("wave height error", 0.0, 5.0, "%"),
    coarse: Bound::within("wave height error", 0.0, 25.0, "%"),
};

/// The whole waves a flume gauge's window must hold.
const FLUME_WAVES: Bound = Bound::at_least("waves", 4.0, "");

/// The wave height's error at the toe of the beach against the paddle's H (%).
const TOE_HEIGHT: ByResolution = ByResolution {
    full: Bound::within("wave height error", 0.0, 5.0, "%"),
    coarse: Bound::within("wave height error", 0.0, 30.0, "%"),
};

/// The whole waves the toe's window must hold.
const TOE_WAVES: Bound = Bound::at_least("waves", 3.0, "");

/// Slack of the comparisons of window times (s): rounding only.
const TIME_SLACK: f64 = 1e-9;

/// The flume's gauges at 1, 1.5 and 2 wavelengths from the paddle.
const FLUME_GAUGES: [&str; 3] = ["g1L", "g15L", "g2L"];

/// The window of a gauge and when reflected waves can come back to it (s).
#[derive(Clone, Copy, Debug)]
struct Window {
    /// The gauge's x (m).
    x: f64,
    /// Start.
    start: f64,
    /// End.
    end: f64,
    /// The earliest return of waves reflected in the damping zone.
    reflected: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upcrossing_heights_of_a_sine() {
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
        let eta: Vec<f64> = t
            .iter()
            .map(|&t| 0.03 + 0.04 * (2.0 * PI * t / 1.3).sin())
            .collect();
        let s = wave_stats(&t, &eta, 1.0, 15.0);
        assert!((s.height - 0.08).abs() < 1e-3, "{s:?}");
        assert!((s.mean - 0.03).abs() < 2e-3);
        assert!(s.waves >= 9);
    }

    #[test]
    fn amplitude_of_a_shifted_sine_over_whole_periods() {
        let omega = 2.0 * PI / 1.072;
        let t: Vec<f64> = (0..3000).map(|k| k as f64 * 0.01).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|&t| 0.3 + 0.0137 * (omega * t + 0.4).sin() + 0.002 * (2.0 * omega * t).cos())
            .collect();
        let a = amplitude(&t, &v, omega, 5.0, 5.0 + 4.0 * 1.072);
        // the samples span the window less a part of one interval: 0.5 % at 0.01 s
        assert!((a - 0.0137).abs() < 0.005 * 0.0137, "{a}");
    }

    #[test]
    fn goda_suzuki_separates_incident_and_reflected() {
        let (k, w) = (3.0, 5.0);
        let (ai, ar) = (0.04, 0.01);
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 0.005).collect();
        let at = |x: f64| -> Vec<f64> {
            t.iter()
                .map(|&t| ai * (k * x - w * t).cos() + ar * (k * x + w * t + 0.7).cos())
                .collect()
        };
        let (x1, x2) = (3.0, 3.0 + PI / (2.0 * k));
        let p = 2.0 * PI / w;
        let (kr, hi, hr) = goda_suzuki(&t, &at(x1), &at(x2), x1, x2, k, w, 1.0, 1.0 + 5.0 * p);
        assert!((kr - 0.25).abs() < 0.01, "K_r = {kr}");
        assert!((hi - 0.08).abs() < 0.002 && (hr - 0.02).abs() < 0.002);
    }
}
