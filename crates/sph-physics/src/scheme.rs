//! The one place where [`Params`] pick the terms: [`with_scheme`] assembles the tuple of
//! [`PairTerm`]s and the [`PostTerm`]s of a case and hands them, typed, to a
//! [`SchemeUser`], so that the pair loop is compiled once per combination with no dynamic
//! dispatch and no per-pair test of an option.
//!
//! Every scheme has, in this order (the floating-point order of the bracket of eq. 6):
//! continuity (5'), pressure gradient (6), interface term (8), one viscosity (artificial or
//! laminar (7)), one wall model (dynamic boundary particles or repulsive walls), and
//! optionally a density diffusion; then, after the loop, surface tension if σ is set.

use crate::colagrossi_landrini2003::{Continuity, PressureGradient};
use crate::crespo2007::DynamicWalls;
use crate::fourtakas2019::Fourtakas;
use crate::grenier2009::InterfaceTerm;
use crate::molteni_colagrossi2009::MolteniColagrossi;
use crate::monaghan1992::ArtificialViscosity;
use crate::monaghan2005::LaminarViscosity;
use crate::monaghan_kos1999::RepulsiveWalls;
use crate::morris2000::MorrisSurfaceTension;
use crate::params::{DensityDiffusion, Params, ViscosityKind, WallModel};
use crate::terms::{PairTerm, PostTerm};

/// Something run with a case's scheme (the force evaluation; a test; a future backend).
pub trait SchemeUser {
    /// What the run returns.
    type Output;
    /// Runs with the pair terms `terms` and the post terms `post`.
    fn run<T: PairTerm, P: PostTerm>(self, terms: T, post: P) -> Self::Output;
}

/// Assembles the scheme of `params` and runs `user` with it.
pub fn with_scheme<U: SchemeUser>(params: &Params, user: U) -> U::Output {
    let base = (Continuity, PressureGradient, InterfaceTerm::new(params));
    match params.viscosity {
        ViscosityKind::Artificial { alpha } => walls(
            params,
            user,
            (base, ArtificialViscosity::new(alpha, params)),
        ),
        ViscosityKind::Laminar => walls(params, user, (base, LaminarViscosity::new(params))),
    }
}

/// Adds the wall model.
fn walls<U: SchemeUser, T: PairTerm>(params: &Params, user: U, terms: T) -> U::Output {
    match params.walls {
        WallModel::Dynamic => diffusion(params, user, (terms, DynamicWalls)),
        WallModel::Repulsive {
            still_water_level,
            depth,
        } => {
            let w = RepulsiveWalls::new(still_water_level, depth, params);
            diffusion(params, user, (terms, w))
        }
    }
}

/// Adds the density diffusion, then the post terms, and runs.
fn diffusion<U: SchemeUser, T: PairTerm>(params: &Params, user: U, terms: T) -> U::Output {
    let post = MorrisSurfaceTension::new(params);
    match params.density_diffusion {
        DensityDiffusion::None => user.run(terms, post),
        DensityDiffusion::MolteniColagrossi { delta } => {
            user.run((terms, MolteniColagrossi::new(delta, params)), post)
        }
        DensityDiffusion::Fourtakas { delta } => {
            user.run((terms, Fourtakas::new(delta, params)), post)
        }
    }
}
