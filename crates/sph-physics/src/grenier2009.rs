//! Interface pressure term R_ij, model.md eq. (8): Grenier, Antuono, Colagrossi, Le Touzé &
//! Alessandrini (2009), "An Hamiltonian interface SPH formulation for multi-fluid and free
//! surface flows", J. Comput. Phys. 228, as modified by Monaghan & Rafiee (2013), "A simple SPH
//! algorithm for multi-fluid flow with high density ratios", Int. J. Numer. Meth. Fluids 71:
//!
//! R_ij = χ · |ρ0_i − ρ0_j|/(ρ0_i + ρ0_j) · |(P_i + P_j)/(ρ_i ρ_j)|,
//!
//! added to the bracket of the momentum equation (6) only for pairs of DIFFERENT phases (never
//! with wall particles). It is repulsive whichever particle is the heavier, and keeps the
//! phases from interpenetrating where the pressure gradient would pull a light particle into
//! the heavy phase.

use crate::params::Params;
use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};

/// χ, one value for the whole project (model.md §1: "found by numerical experiment, usually
/// 0.01–0.1"). 0.05 is the middle of that range; it acts on |P_i + P_j| and so depends on the
/// background pressure P_b a case states. Change it only with a stated physical reason.
pub const CHI: f64 = 0.05;

/// χ |ρ0_i − ρ0_j|/(ρ0_i + ρ0_j): the pair's constant factor.
#[inline(always)]
pub fn interface_coefficient(rho0_i: f64, rho0_j: f64) -> f64 {
    CHI * (rho0_i - rho0_j).abs() / (rho0_i + rho0_j)
}

/// m_j R_ij given the pair coefficient and m_j (P_i + P_j)/(ρ_i ρ_j) (the pressure part of the
/// bracket, already multiplied by m_j).
#[inline(always)]
pub fn interface_term(coef: f64, m_pressure_term: f64) -> f64 {
    coef * m_pressure_term.abs()
}

/// The interface term as a term of the bracket of (6): for fluid neighbours of another phase,
/// m_j R_ij from the pressure part of the bracket (so it must come right after
/// [`crate::colagrossi_landrini2003::PressureGradient`] and before the viscosity).
#[derive(Clone, Debug)]
pub struct InterfaceTerm {
    rho0: Vec<f64>,
}

impl InterfaceTerm {
    /// The term for the case's phases.
    pub fn new(params: &Params) -> Self {
        InterfaceTerm {
            rho0: params.phases.iter().map(|p| p.eos.rho0).collect(),
        }
    }
}

impl PairTerm for InterfaceTerm {
    type Own = ();

    #[inline(always)]
    fn own(&self, _: &Home) {}

    #[inline(always)]
    fn fluid_pair(&self, _: &(), h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        let phj = p.q.phase as usize;
        if phj != h.phase {
            let chi = interface_coefficient(self.rho0[h.phase], self.rho0[phj]);
            b.total += interface_term(chi, b.pressure);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_and_zero_for_equal_densities() {
        assert_eq!(interface_coefficient(1000.0, 1000.0), 0.0);
        assert_eq!(
            interface_coefficient(1000.0, 800.0),
            interface_coefficient(800.0, 1000.0)
        );
        assert!((interface_coefficient(1000.0, 800.0) - CHI / 9.0).abs() < 1e-15);
    }

    #[test]
    fn always_repulsive() {
        assert!(interface_term(0.1, -5.0) > 0.0);
        assert!(interface_term(0.1, 5.0) > 0.0);
    }
}
