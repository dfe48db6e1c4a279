//! Multi-fluid laminar viscosity, model.md eq. (7) (Cleary 1998; Monaghan 2005 §7;
//! Monaghan & Rafiee 2013), 2D (ξ = 2(d + 2) = 8):
//! Π_ij = −16 μ_i μ_j / (ρ_i ρ_j (μ_i + μ_j)) · (u_ij·r_ij)/(|r_ij|² + η²), η² = 0.01 h².
//! The harmonic mean of μ_i, μ_j keeps the viscous stress continuous across a phase interface.
//! It enters (6) as −Σ_j m_j Π_ij ∇_i W_ij. Between fluid and wall both μ are the fluid's.

use crate::params::Params;
use crate::particles::flags;
use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};

/// 16 μ_i μ_j/(μ_i + μ_j) (2·harmonic mean·4), the pair's viscosity coefficient (Pa·s);
/// zero if both viscosities are zero.
#[inline(always)]
pub fn pair_coefficient(mu_i: f64, mu_j: f64) -> f64 {
    let s = mu_i + mu_j;
    if s > 0.0 {
        16.0 * mu_i * mu_j / s
    } else {
        0.0
    }
}

/// Π_ij for a pair with coefficient `coef` = [`pair_coefficient`], 1/ρ_i, 1/ρ_j and
/// `x` = u_ij·r_ij/(|r_ij|² + η²).
#[inline(always)]
pub fn laminar_viscosity(coef: f64, inv_rho_i: f64, inv_rho_j: f64, x: f64) -> f64 {
    -coef * inv_rho_i * inv_rho_j * x
}

/// The laminar viscosity as a term of the bracket of (6): m_j Π_ij for every fluid neighbour
/// (the harmonic mean of the two phases' μ) and every wall neighbour not flagged free-slip
/// (both μ the fluid's). Limits Δt to 0.125 h²/ν_max (model.md §2).
#[derive(Clone, Debug)]
pub struct LaminarViscosity {
    mu: Vec<f64>,
    dt_limit: f64,
}

impl LaminarViscosity {
    /// The term for the case's phases.
    pub fn new(params: &Params) -> Self {
        let nu = params.nu_max();
        LaminarViscosity {
            mu: params.phases.iter().map(|p| p.mu).collect(),
            dt_limit: if nu > 0.0 {
                0.125 * params.h * params.h / nu
            } else {
                f64::INFINITY
            },
        }
    }
}

impl PairTerm for LaminarViscosity {
    /// (μ_i, the same-phase pair coefficient 16 μ_i μ_i/(2 μ_i)).
    type Own = (f64, f64);

    #[inline(always)]
    fn own(&self, h: &Home) -> (f64, f64) {
        let mui = self.mu[h.phase];
        (mui, pair_coefficient(mui, mui))
    }

    #[inline(always)]
    fn fluid_pair(&self, o: &(f64, f64), h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        let phj = p.q.phase as usize;
        let coef = if phj == h.phase {
            o.1
        } else {
            pair_coefficient(o.0, self.mu[phj])
        };
        b.total += p.q.mass * laminar_viscosity(coef, h.nb.inv_rho, p.q.inv_rho, p.xv);
    }

    #[inline(always)]
    fn wall_pair(&self, o: &(f64, f64), h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        if p.q.flags & flags::FREE_SLIP == 0 {
            b.total += p.q.mass * laminar_viscosity(o.1, h.nb.inv_rho, p.q.inv_rho, p.xv);
        }
    }

    fn dt_limit(&self) -> f64 {
        self.dt_limit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_viscosities_give_8_mu() {
        assert!((pair_coefficient(2.0, 2.0) - 16.0).abs() < 1e-12);
    }

    #[test]
    fn harmonic_mean_weights_the_smaller() {
        // 16·1·100/101 ≈ 15.84: dominated by the smaller viscosity.
        assert!((pair_coefficient(1.0, 100.0) - 1600.0 / 101.0).abs() < 1e-12);
    }
}
