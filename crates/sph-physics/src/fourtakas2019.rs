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

/// ρ^H_ji for a pair at vertical offset `dz` = z_i − z_j (m), gravity magnitude `g` (m/s²),
/// with the phase's ρ0, B and γ.
#[inline(always)]
pub fn hydrostatic_density_difference(rho0: f64, b: f64, gamma: f64, g: f64, dz: f64) -> f64 {
    let x = rho0 * g * dz / b;
    rho0 * ((1.0 + x).max(0.0).powf(1.0 / gamma) - 1.0)
}

/// The Molteni–Colagrossi diffusion with this correction, as a term: for fluid neighbours of
/// the same phase, adds [`diffusion_term`] of ρ_j − ρ_i − ρ^H_ji to dρ_i/dt.
#[derive(Clone, Debug)]
pub struct Fourtakas {
    coef: Vec<f64>,
    rho0: Vec<f64>,
    b: Vec<f64>,
    gamma: Vec<f64>,
    g: f64,
}

impl Fourtakas {
    /// The term for coefficient δ, with the case's gravity |g| = −g_z.
    pub fn new(delta: f64, params: &Params) -> Self {
        let ph = &params.phases;
        Fourtakas {
            coef: coefficients(delta, params),
            rho0: ph.iter().map(|p| p.eos.rho0).collect(),
            b: ph.iter().map(|p| p.eos.b).collect(),
            gamma: ph.iter().map(|p| p.eos.gamma).collect(),
            g: -params.gravity.1,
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
            drho -= hydrostatic_density_difference(
                self.rho0[ph],
                self.b[ph],
                self.gamma[ph],
                self.g,
                p.dz,
            );
            s.diff += diffusion_term(*c, drho, p.f, p.r2, p.inv_r2e, p.q.vol);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deeper_is_denser() {
        // j below i (dz > 0): ρ_j − ρ_i should be positive at rest.
        let d = hydrostatic_density_difference(1000.0, 1.4e5, 7.0, 9.81, 0.1);
        let expect = 1000.0 * ((1.0f64 + 1000.0 * 9.81 * 0.1 / 1.4e5).powf(1.0 / 7.0) - 1.0);
        assert!(d > 0.0 && (d - expect).abs() < 1e-12);
    }
}
