//! Tensile instability control of the δ⁺-SPH scheme: Sun, Colagrossi, Marrone, Antuono &
//! Zhang (2018), "Multi-resolution Delta-plus-SPH with tensile instability control: towards
//! high Reynolds number flows", *Comput. Phys. Commun.* 224, 63–80, their eq. (5). Not in the
//! seed paper's model (model.md): issue 13 adds it so that the `DeltaPlusSph` scheme runs with
//! no background pressure.
//!
//! Where a fluid particle's pressure is negative and it is not in the free-surface band of
//! the last shifting ([`crate::particles::flags::SURFACE`], set by [`crate::sun2017`]), the
//! pressure part of the bracket of eq. (6) takes the difference form
//! m_j (P_j − P_i)/(ρ_i ρ_j) in place of m_j (P_i + P_j)/(ρ_i ρ_j): a negative pressure then
//! pulls no particles together (the tensile instability), while everywhere else, the free
//! surface included, the symmetric, momentum-conserving form of eq. (6) is kept. The
//! difference form carries no error proportional to the absolute pressure, so neither needs
//! a background pressure.

use crate::particles::flags;
use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};

/// The pressure part of the bracket of (6) with tensile control, for fluid and wall
/// neighbours alike (in place of [`crate::colagrossi_landrini2003::PressureGradient`]).
#[derive(Clone, Copy, Debug)]
pub struct TensileControl;

impl TensileControl {
    /// m_j (±P_i + P_j)/(ρ_i ρ_j) as (P'_i V_j + P_j V_j)/ρ_i, P'_i = `own`.
    #[inline(always)]
    fn add(own: f64, h: &Home, p: &Pair, b: &mut Bracket) {
        let m = (own * p.q.vol + p.q.pvol) * h.nb.inv_rho;
        b.pressure = m;
        b.total += m;
    }
}

/// P'_i: −P_i where the difference form applies, else P_i.
pub fn signed_pressure(p: f64, flags: u8) -> f64 {
    if p < 0.0 && flags & flags::SURFACE == 0 {
        -p
    } else {
        p
    }
}

impl PairTerm for TensileControl {
    type Own = f64;

    #[inline(always)]
    fn own(&self, h: &Home) -> f64 {
        signed_pressure(h.p, h.nb.flags)
    }

    #[inline(always)]
    fn fluid_pair(&self, own: &f64, h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        Self::add(*own, h, p, b);
    }

    #[inline(always)]
    fn wall_pair(&self, own: &f64, h: &Home, p: &Pair, b: &mut Bracket, _: &mut Sums) {
        Self::add(*own, h, p, b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_difference_form_only_inside_and_below_zero() {
        assert_eq!(signed_pressure(-3.0, 0), 3.0);
        assert_eq!(signed_pressure(-3.0, flags::SURFACE), -3.0);
        assert_eq!(signed_pressure(3.0, 0), 3.0);
        assert_eq!(signed_pressure(-3.0, flags::FREE_SLIP), 3.0);
    }
}
