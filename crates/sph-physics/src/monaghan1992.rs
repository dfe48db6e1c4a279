//! Artificial viscosity of Monaghan (1992), model.md §1 ("SPHysics' own default"):
//! Π_ij = −α c̄_ij μ_ij / ρ̄_ij for u_ij·r_ij < 0 (else 0), μ_ij = h u_ij·r_ij/(r_ij² + η²),
//! η² = 0.01 h², c̄ and ρ̄ the pair means. It enters the momentum equation (6) as
//! −Σ_j m_j Π_ij ∇_i W_ij.

use crate::params::Params;
use crate::particles::flags;
use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};

/// Π_ij of the artificial viscosity (m⁵/(kg·s²) per unit mass: same units as P/ρ²).
///
/// `x` = u_ij·r_ij/(|r_ij|² + η²) (1/s), `h` smoothing length, `alpha` α,
/// `c_mean` = (c_i + c_j)/2, `inv_rho_mean` = 2/(ρ_i + ρ_j). Branch-free: the sign test is
/// a `min`, so the pair loop has no unpredictable branch on the approach direction.
#[inline(always)]
pub fn artificial_viscosity(alpha: f64, h: f64, x: f64, c_mean: f64, inv_rho_mean: f64) -> f64 {
    -alpha * c_mean * h * x.min(0.0) * inv_rho_mean
}

/// The artificial viscosity as a term of the bracket of (6): m_j Π_ij for every fluid
/// neighbour (c̄ the pair mean of the phases' c0) and, where
/// [`Params::artificial_viscosity_at_walls`], every wall neighbour not flagged free-slip
/// (c̄ = c_i).
#[derive(Clone, Debug)]
pub struct ArtificialViscosity {
    alpha: f64,
    h: f64,
    c0: Vec<f64>,
    at_walls: bool,
}

impl ArtificialViscosity {
    /// The term for coefficient α with the case's h and phases.
    pub fn new(alpha: f64, params: &Params) -> Self {
        ArtificialViscosity {
            alpha,
            h: params.h,
            c0: params.phases.iter().map(|p| p.eos.c0).collect(),
            at_walls: params.artificial_viscosity_at_walls,
        }
    }
}

impl PairTerm for ArtificialViscosity {
    const NEEDS_RHO_MEAN: bool = true;
    type Own = ();

    #[inline(always)]
    fn own(&self, _: &Home) {}

    #[inline(always)]
    fn fluid_pair(&self, _: &(), h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        let phj = p.q.phase as usize;
        let c_mean = if phj == h.phase {
            h.c0
        } else {
            0.5 * (h.c0 + self.c0[phj])
        };
        b.total +=
            p.q.mass * artificial_viscosity(self.alpha, self.h, p.xv, c_mean, p.inv_rho_mean);
    }

    #[inline(always)]
    fn wall_pair(&self, _: &(), h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        if self.at_walls && p.q.flags & flags::FREE_SLIP == 0 {
            b.total +=
                p.q.mass * artificial_viscosity(self.alpha, self.h, p.xv, h.c0, p.inv_rho_mean);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_on_approach_and_positive() {
        assert_eq!(artificial_viscosity(0.1, 0.01, 1.0, 10.0, 1e-3), 0.0);
        let pi = artificial_viscosity(0.1, 0.01, -10.0, 10.0, 1e-3);
        assert!(pi > 0.0);
    }
}
