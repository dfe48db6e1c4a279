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
//!
//! The difference form is applied by [`crate::colagrossi_landrini2003::PressureGradient`]
//! with `tensile_control` on: it takes [`signed_pressure`] of the particle as its P_i, once
//! per particle (the pair arithmetic is the same, so one compiled loop serves both forms).

use crate::particles::flags;

/// P'_i: −P_i where the difference form applies, else P_i.
pub fn signed_pressure(p: f64, flags: u8) -> f64 {
    if p < 0.0 && flags & flags::SURFACE == 0 {
        -p
    } else {
        p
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
