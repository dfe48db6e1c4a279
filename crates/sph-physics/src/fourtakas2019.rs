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

/// ρ^H_ji of one phase, for pairs at vertical offset dz = z_i − z_j (m).
///
/// For |x| = |ρ0 g dz / B| ≤ [`SERIES_LIMIT`] (every pair of a case whose c0 follows the
/// c0 ≥ 10 √(g d) rule: x ≤ γ · 2h / (100 d)) the power is its binomial series to x⁵, whose
/// truncation error, below x⁶ ≤ 1e-18, is under the rounding of f64, with its coefficients
/// computed once: a powf per pair cost a third of a step. Larger |x| take powf.
#[derive(Clone, Copy, Debug)]
pub struct Hydrostatic {
    rho0: f64,
    /// ρ0 g / B (1/m).
    kx: f64,
    /// 1/γ.
    a: f64,
    /// The series' coefficients a, (a−1)/2, (a−2)/3, (a−3)/4, (a−4)/5.
    c: [f64; 5],
}

impl Hydrostatic {
    /// For a phase of reference density `rho0`, Tait B `b` and exponent `gamma`, under gravity
    /// of magnitude `g` (m/s²).
    pub fn new(rho0: f64, b: f64, gamma: f64, g: f64) -> Self {
        let a = 1.0 / gamma;
        Hydrostatic {
            rho0,
            kx: rho0 * g / b,
            a,
            c: [
                a,
                (a - 1.0) / 2.0,
                (a - 2.0) / 3.0,
                (a - 3.0) / 4.0,
                (a - 4.0) / 5.0,
            ],
        }
    }

    /// ρ^H_ji (kg/m³) for the offset `dz` (m).
    #[inline(always)]
    pub fn difference(&self, dz: f64) -> f64 {
        let x = self.kx * dz;
        if x.abs() <= SERIES_LIMIT {
            let c = &self.c;
            let t = 1.0 + c[4] * x;
            let t = 1.0 + c[3] * x * t;
            let t = 1.0 + c[2] * x * t;
            let t = 1.0 + c[1] * x * t;
            self.rho0 * (c[0] * x * t)
        } else {
            self.rho0 * ((1.0 + x).max(0.0).powf(self.a) - 1.0)
        }
    }
}

/// ρ^H_ji for a pair at vertical offset `dz` = z_i − z_j (m), gravity magnitude `g` (m/s²),
/// with the phase's ρ0, B and γ (see [`Hydrostatic`]).
pub fn hydrostatic_density_difference(rho0: f64, b: f64, gamma: f64, g: f64, dz: f64) -> f64 {
    Hydrostatic::new(rho0, b, gamma, g).difference(dz)
}

/// The largest |x| of [`Hydrostatic`]'s series.
pub const SERIES_LIMIT: f64 = 1e-3;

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
        Fourtakas {
            coef: coefficients(delta, params),
            hydrostatic: ph
                .iter()
                .map(|p| Hydrostatic::new(p.eos.rho0, p.eos.b, p.eos.gamma, g))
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
        for &x in &[-1e-3, -3e-4, -1e-6, 0.0, 1e-7, 2e-4, 9.9e-4, 1e-3] {
            let (rho0, b, gamma, g) = (1000.0, 1.0e5, 7.0, 9.81);
            let dz = x * b / (rho0 * g);
            let series = hydrostatic_density_difference(rho0, b, gamma, g, dz);
            let exact = rho0 * ((1.0f64 + x).powf(1.0 / gamma) - 1.0);
            assert!(
                (series - exact).abs() <= 1e-15 * rho0,
                "{x}: {series} {exact}"
            );
        }
    }

    #[test]
    fn deeper_is_denser() {
        // j below i (dz > 0): ρ_j − ρ_i should be positive at rest.
        let d = hydrostatic_density_difference(1000.0, 1.4e5, 7.0, 9.81, 0.1);
        let expect = 1000.0 * ((1.0f64 + 1000.0 * 9.81 * 0.1 / 1.4e5).powf(1.0 / 7.0) - 1.0);
        assert!(d > 0.0 && (d - expect).abs() < 1e-12);
    }
}
