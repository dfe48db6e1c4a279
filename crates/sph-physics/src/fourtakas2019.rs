//! The hydrostatic correction of the density diffusion term by Fourtakas, Dominguez, Vacondio
//! & Rogers (2019), "Local uniform stencil (LUST) boundary condition…", Computers & Fluids 190
//! (the "DDT" of DualSPHysics): the Molteni–Colagrossi term ([`crate::molteni_colagrossi2009`])
//! acts on ρ_j − ρ_i − ρ^H_ji, with the hydrostatic density difference
//!
//! ρ^H_ji = ρ0 [ (1 + ρ0 |g| (z_i − z_j)/B)^{1/γ} − 1 ],
//!
//! so that a fluid at rest under gravity, whose density rises with depth, is not diffused.

use crate::molteni_colagrossi2009::{coefficients, diffusion_term};
use crate::params::Params;
use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};
use sph_kernels::{Kernel, QuinticSpline};

/// ρ^H_ji of one phase, for pairs at vertical offset dz = z_i − z_j (m).
///
/// The power is replaced by its binomial series, with its coefficients computed once, where
/// that is exact to the rounding of f64 (the terms fall as |x|ⁿ/n):
/// - to x⁵ by Horner's rule for |x| = |ρ0 g dz / B| ≤ [`SHORT_LIMIT`] (truncation below
///   x⁶ ≤ 10⁻¹⁸), taken for every pair of a case whose pairs all have such an x (the reach of
///   its kernel given to [`Hydrostatic::new`]; the dam-break column of the benchmark);
/// - to x^[`SERIES_TERMS`] by Estrin's scheme (pairs of terms, then pairs of pairs in x², x⁴,
///   x⁸: a chain of five multiply–adds where Horner's rule has twelve) for |x| ≤
///   [`SERIES_LIMIT`] (truncation below |x|¹²/12 ≤ 2·10⁻¹⁷ of the leading term). A case whose
///   c0 follows the c0 ≥ 10 √(g d) rule has x ≤ γ · 2h / (100 d): 0.014 for the flume at
///   h = 2 dx, 0.009 for the Hysing bubble, where a powf per pair had cost a third of a
///   DeltaPlusSph step;
/// - powf beyond.
#[derive(Clone, Copy, Debug)]
pub struct Hydrostatic {
    rho0: f64,
    /// ρ0 g / B (1/m).
    kx: f64,
    /// 1/γ.
    a: f64,
    /// Every pair of the case has |x| ≤ [`SHORT_LIMIT`].
    short: bool,
    /// The ratios of the binomial coefficients of (1 + x)^a, c_k = (a − k)/(k + 1), for
    /// Horner's rule (the first five).
    c: [f64; 5],
    /// The binomial coefficients d_k = C(a, k + 1) = c_0 c_1 ⋯ c_k, k = 0 … SERIES_TERMS − 1,
    /// for Estrin's scheme.
    d: [f64; SERIES_TERMS],
}

impl Hydrostatic {
    /// For a phase of reference density `rho0`, Tait B `b` and exponent `gamma`, under gravity
    /// of magnitude `g` (m/s²), for pairs at most `reach` (m) apart (the kernel's support; a
    /// larger reach only costs speed).
    pub fn new(rho0: f64, b: f64, gamma: f64, g: f64, reach: f64) -> Self {
        let a = 1.0 / gamma;
        let kx = rho0 * g / b;
        Hydrostatic {
            rho0,
            kx,
            a,
            short: (kx * reach).abs() <= SHORT_LIMIT,
            c: std::array::from_fn(|k| (a - k as f64) / (k as f64 + 1.0)),
            d: std::array::from_fn(|k| {
                (0..=k).fold(1.0, |c, n| c * (a - n as f64) / (n as f64 + 1.0))
            }),
        }
    }

    /// ρ^H_ji (kg/m³) for the offset `dz` (m).
    #[inline(always)]
    pub fn difference(&self, dz: f64) -> f64 {
        let x = self.kx * dz;
        if self.short && x.abs() <= SHORT_LIMIT {
            let c = &self.c;
            let t = 1.0 + c[4] * x;
            let t = 1.0 + c[3] * x * t;
            let t = 1.0 + c[2] * x * t;
            let t = 1.0 + c[1] * x * t;
            self.rho0 * (c[0] * x * t)
        } else if x.abs() <= SERIES_LIMIT {
            let d = &self.d;
            let (x2, x4) = (x * x, x * x * x * x);
            let e: [f64; 6] = std::array::from_fn(|k| d[2 * k] + d[2 * k + 1] * x);
            let lo = (e[0] + e[1] * x2) + (e[2] + e[3] * x2) * x4;
            let hi = e[4] + e[5] * x2;
            self.rho0 * x * (lo + hi * (x4 * x4))
        } else {
            self.rho0 * ((1.0 + x).max(0.0).powf(self.a) - 1.0)
        }
    }
}

/// ρ^H_ji for a pair at vertical offset `dz` = z_i − z_j (m), gravity magnitude `g` (m/s²),
/// with the phase's ρ0, B and γ (see [`Hydrostatic`]).
pub fn hydrostatic_density_difference(rho0: f64, b: f64, gamma: f64, g: f64, dz: f64) -> f64 {
    Hydrostatic::new(rho0, b, gamma, g, dz.abs()).difference(dz)
}

/// The largest |x| of [`Hydrostatic`]'s series to x⁵.
pub const SHORT_LIMIT: f64 = 1e-3;

/// The largest |x| of [`Hydrostatic`]'s series to x^[`SERIES_TERMS`].
pub const SERIES_LIMIT: f64 = 0.05;

/// The number of terms of [`Hydrostatic`]'s longer series.
pub const SERIES_TERMS: usize = 12;
// `Hydrostatic::difference` spells out Estrin's scheme for twelve terms.
const _: () = assert!(SERIES_TERMS == 12);

/// The Molteni–Colagrossi diffusion with this correction, as a term: for fluid neighbours of
/// the same phase, adds [`diffusion_term`] of ρ_j − ρ_i − ρ^H_ji to dρ_i/dt.
#[derive(Clone, Debug)]
pub struct Fourtakas {
    coef: Vec<f64>,
    hydrostatic: Vec<Hydrostatic>,
}

impl Fourtakas {
    /// The term for coefficient δ, with the case's gravity |g| = −g_z.
    pub fn new(delta: f64, params: &Params) -> Self {
        let ph = &params.phases;
        let g = -params.gravity.1;
        // The widest support of the kernels, the quintic spline's: a pair is never farther
        // apart (a reach larger than the case's kernel has only costs speed).
        let reach = <QuinticSpline as Kernel>::SUPPORT * params.h;
        Fourtakas {
            coef: coefficients(delta, params),
            hydrostatic: ph
                .iter()
                .map(|p| Hydrostatic::new(p.eos.rho0, p.eos.b, p.eos.gamma, g, reach))
                .collect(),
        }
    }
}

impl PairTerm for Fourtakas {
    /// δ h c0 of particle i's phase.
    type Own = f64;

    #[inline(always)]
    fn own(&self, h: &Home) -> f64 {
        self.coef[h.phase]
    }

    #[inline(always)]
    fn fluid_pair(&self, c: &f64, h: &Home, p: &Pair, _: &mut Bracket, s: &mut Sums) {
        let ph = h.phase;
        if p.q.phase as usize == ph {
            let mut drho = p.q.rho - h.nb.rho;
            drho -= self.hydrostatic[ph].difference(p.dz);
            s.diff += diffusion_term(*c, drho, p.f, p.r2, p.inv_r2e, p.q.vol);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_matches_the_power() {
        // Across the series' range, to a few units in the last place of the difference, for
        // γ = 7 and a γ near 1. The reference is expm1(a ln1p x), accurate to a few units in
        // the last place relative: (1 + x).powf(a) − 1 loses the rounding of 1 + x.
        for gamma in [7.0, 1.4] {
            for i in -100..=100 {
                let x = SERIES_LIMIT * f64::from(i) / 100.0;
                let (rho0, b, g) = (1000.0, 1.0e5, 9.81);
                let dz = x * b / (rho0 * g);
                let series = hydrostatic_density_difference(rho0, b, gamma, g, dz);
                let exact = rho0 * (x.ln_1p() / gamma).exp_m1();
                assert!(
                    (series - exact).abs() <= 8.0 * f64::EPSILON * exact.abs(),
                    "γ {gamma}, x {x}: {series} {exact}"
                );
            }
        }
        // Beyond the range the power itself is taken.
        let x = 2.0 * SERIES_LIMIT;
        let dz = x * 1.0e5 / (1000.0 * 9.81);
        let d = hydrostatic_density_difference(1000.0, 1.0e5, 7.0, 9.81, dz);
        assert_eq!(d, 1000.0 * ((1.0f64 + x).powf(1.0 / 7.0) - 1.0));
    }

    #[test]
    fn deeper_is_denser() {
        // j below i (dz > 0): ρ_j − ρ_i should be positive at rest.
        let d = hydrostatic_density_difference(1000.0, 1.4e5, 7.0, 9.81, 0.1);
        let expect = 1000.0 * ((1.0f64 + 1000.0 * 9.81 * 0.1 / 1.4e5).powf(1.0 / 7.0) - 1.0);
        assert!(d > 0.0 && (d - expect).abs() < 1e-12);
    }
}
