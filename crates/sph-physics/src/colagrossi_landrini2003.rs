//! The two terms every scheme has, in the multi-fluid form of Colagrossi & Landrini (2003),
//! "Numerical simulation of interfacial flows by smoothed particle hydrodynamics", J. Comput.
//! Phys. 191 (and Monaghan & Rafiee 2013), model.md §1:
//!
//! - continuity, volume form (5'): dρ_i/dt = ρ_i Σ_j V_j u_ij·∇_i W_ij, V_j = m_j/ρ_j, over
//!   fluid and wall neighbours ([`Continuity`]);
//! - the pressure gradient of the momentum equation (6): the bracket's
//!   m_j (P_i + P_j)/(ρ_i ρ_j), computed as (P_i V_j + P_j V_j)/ρ_i from the packed V_j and
//!   P_j V_j, so the loop multiplies instead of dividing ([`PressureGradient`]).

use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};

/// The continuity sum of (5') (the loop multiplies it by ρ_i).
#[derive(Clone, Copy, Debug)]
pub struct Continuity;

impl PairTerm for Continuity {
    type Own = ();

    #[inline(always)]
    fn own(&self, _: &Home) {}

    #[inline(always)]
    fn fluid_pair(&self, _: &(), _: &Home, p: &Pair, _: &mut Bracket, s: &mut Sums) {
        s.cont += p.q.vol * p.udotr * p.f;
    }

    #[inline(always)]
    fn wall_pair(&self, _: &(), _: &Home, p: &Pair, _: &mut Bracket, s: &mut Sums) {
        s.cont += p.q.vol * p.udotr * p.f;
    }
}

/// The pressure part of the bracket of (6), for fluid and wall neighbours alike.
#[derive(Clone, Copy, Debug)]
pub struct PressureGradient;

impl PressureGradient {
    /// m_j (P_i + P_j)/(ρ_i ρ_j) as (P_i V_j + P_j V_j)/ρ_i.
    #[inline(always)]
    fn add(h: &Home, p: &Pair, b: &mut Bracket) {
        let m = (h.p * p.q.vol + p.q.pvol) * h.nb.inv_rho;
        b.pressure = m;
        b.total += m;
    }
}

impl PairTerm for PressureGradient {
    type Own = ();

    #[inline(always)]
    fn own(&self, _: &Home) {}

    #[inline(always)]
    fn fluid_pair(&self, _: &(), h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        Self::add(h, p, b);
    }

    #[inline(always)]
    fn wall_pair(&self, _: &(), h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        Self::add(h, p, b);
    }
}
