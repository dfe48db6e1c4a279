//! Density diffusion ("δ-SPH") of Molteni & Colagrossi (2009), a case option (off by
//! default, so the paper's model stays reproducible), applied between fluid particles of the
//! SAME phase only:
//!
//! dρ_i/dt += δ h c0 Σ_j ψ_ij · ∇_i W_ij V_j,  ψ_ij = 2 (ρ_j − ρ_i) r_ji/(|r_ij|² + η²),
//!
//! with r_ji = r_j − r_i, V_j = m_j/ρ_j. With ∇_i W_ij = F r_ij this is
//! δ h c0 · 2 (ρ_j − ρ_i) (−F r²)/(r² + η²) · V_j. See [`crate::fourtakas2019`] for the variant
//! that leaves the hydrostatic density profile alone.

use crate::params::Params;
use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};

/// δ h c0 Σ-term of one pair: 2 δhc0 (Δρ)(−F r²)/(r² + η²) V_j, with `drho` = ρ_j − ρ_i
/// (already corrected for the hydrostatic part in the Fourtakas variant), `coef` = δ h c0,
/// `inv_r2e` = 1/(r² + η²).
#[inline(always)]
pub fn diffusion_term(coef: f64, drho: f64, f: f64, r2: f64, inv_r2e: f64, vol_j: f64) -> f64 {
    2.0 * coef * drho * (-f * r2) * inv_r2e * vol_j
}

/// δ h c0 per phase, the coefficient of the diffusion (both variants).
pub(crate) fn coefficients(delta: f64, params: &Params) -> Vec<f64> {
    params
        .phases
        .iter()
        .map(|p| delta * params.h * p.eos.c0)
        .collect()
}

/// The density diffusion as a term: for fluid neighbours of the same phase, adds
/// [`diffusion_term`] of ρ_j − ρ_i to dρ_i/dt.
#[derive(Clone, Debug)]
pub struct MolteniColagrossi {
    coef: Vec<f64>,
}

impl MolteniColagrossi {
    /// The term for coefficient δ.
    pub fn new(delta: f64, params: &Params) -> Self {
        MolteniColagrossi {
            coef: coefficients(delta, params),
        }
    }
}

impl PairTerm for MolteniColagrossi {
    /// δ h c0 of particle i's phase.
    type Own = f64;

    #[inline(always)]
    fn own(&self, h: &Home) -> f64 {
        self.coef[h.phase]
    }

    #[inline(always)]
    fn fluid_pair(&self, c: &f64, h: &Home, p: &Pair, _: &mut Bracket, s: &mut Sums) {
        if p.q.phase as usize == h.phase {
            let drho = p.q.rho - h.nb.rho;
            s.diff += diffusion_term(*c, drho, p.f, p.r2, p.inv_r2e, p.q.vol);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diffuses_towards_the_denser_neighbour() {
        // F < 0 inside the support.
        assert!(diffusion_term(1.0, 2.0, -3.0, 1e-4, 1e4, 1e-4) > 0.0);
        assert!(diffusion_term(1.0, -2.0, -3.0, 1e-4, 1e4, 1e-4) < 0.0);
    }
}
