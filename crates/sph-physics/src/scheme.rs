//! The one place where [`Params`] pick the terms: [`with_scheme`] assembles the tuple of
//! [`PairTerm`]s and the [`PostTerm`]s of a case and hands them, typed, to a
//! [`SchemeUser`], so that the pair loop is compiled once per combination with no dynamic
//! dispatch and no per-pair test of an option. Options that change no pair's arithmetic are
//! plain fields instead, read once per particle, so that they add no combination to compile
//! (each costs about 0.3 s of the release build): the pressure gradient's form (P_i of its
//! bracket) and whether boundary particles gather continuity (dynamic against modified
//! dynamic walls).
//!
//! Every scheme has, in this order (the floating-point order of the bracket of eq. 6):
//! the CFL signal speed, continuity (5'), pressure gradient (6) (or its tensile-controlled
//! or difference form, [`crate::sun2018`], [`crate::negi_ramachandran2021`]), interface term (8), one viscosity (artificial or
//! laminar (7)), one wall model (dynamic boundary particles or repulsive walls), and
//! optionally a density diffusion; then, after the loop, surface tension if σ is set.

use crate::colagrossi_landrini2003::{Continuity, PressureGradient};
use crate::crespo2007::DynamicWalls;
use crate::english2021::MODIFIED_DYNAMIC_WALLS;
use crate::fourtakas2019::Fourtakas;
use crate::grenier2009::InterfaceTerm;
use crate::molteni_colagrossi2009::MolteniColagrossi;
use crate::monaghan1989::SignalSpeed;
use crate::monaghan1992::ArtificialViscosity;
use crate::monaghan2005::LaminarViscosity;
use crate::monaghan_kos1999::RepulsiveWalls;
use crate::morris2000::MorrisSurfaceTension;
use crate::params::{DensityDiffusion, Params, PressureForm, ViscosityKind, WallModel};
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
    with_pressure_form(params, params.pressure_form, user)
}

/// [`with_scheme`] with the pressure gradient in `form` instead of the scheme's own (every
/// other term as `params` chooses): the bodies' load takes the symmetric form under any scheme
/// ([`crate::forces::wall_reactions`]).
pub fn with_pressure_form<U: SchemeUser>(
    params: &Params,
    form: PressureForm,
    user: U,
) -> U::Output {
    viscosity(params, user, PressureGradient { form })
}

/// Adds the viscosity to the base terms with the pressure gradient `pressure`.
fn viscosity<U: SchemeUser, G: PairTerm>(params: &Params, user: U, pressure: G) -> U::Output {
    let base = (
        SignalSpeed::new(params),
        Continuity,
        pressure,
        InterfaceTerm::new(params),
    );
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
        WallModel::Dynamic => diffusion(params, user, (terms, DynamicWalls::DYNAMIC)),
        WallModel::ModifiedDynamic => diffusion(params, user, (terms, MODIFIED_DYNAMIC_WALLS)),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::{params, phase};

    /// Reports the scheme's type, its flags and its Δt limit.
    struct Describe;

    impl SchemeUser for Describe {
        type Output = (String, bool, bool, bool, f64);
        fn run<T: PairTerm, P: PostTerm>(self, terms: T, post: P) -> Self::Output {
            (
                std::any::type_name::<(T, P)>().to_string(),
                T::NEEDS_RHO_MEAN,
                T::TAKES_WALL_PAIRS,
                terms.wall_continuity(),
                terms.dt_limit().min(post.dt_limit()),
            )
        }
    }

    #[test]
    fn params_pick_the_terms() {
        let mut p = params(
            vec![phase(1000.0, 20.0, 1e-3, 0.0)],
            ViscosityKind::Artificial { alpha: 0.1 },
        );
        let (name, rho_mean, takes, dbc, dt) = with_scheme(&p, Describe);
        assert!(name.contains("ArtificialViscosity") && name.contains("DynamicWalls"));
        assert!(!name.contains("Molteni") && !name.contains("Fourtakas"));
        assert!(rho_mean && !takes && dbc && dt == f64::INFINITY);

        // modified dynamic walls: the same compiled loop, no continuity on the walls
        p.walls = WallModel::ModifiedDynamic;
        let (name_m, _, takes, dbc, _) = with_scheme(&p, Describe);
        assert!(name_m == name && !takes && !dbc);

        p.viscosity = ViscosityKind::Laminar;
        p.walls = WallModel::Repulsive {
            still_water_level: 0.0,
            depth: 1.0,
        };
        p.density_diffusion = DensityDiffusion::Fourtakas { delta: 0.1 };
        p.surface_tension = Some(0.07);
        let (name, rho_mean, takes, dbc, dt) = with_scheme(&p, Describe);
        assert!(name.contains("LaminarViscosity") && name.contains("RepulsiveWalls"));
        assert!(name.contains("Fourtakas") && name.contains("MorrisSurfaceTension"));
        assert!(!rho_mean && takes && !dbc);
        let lam = 0.125 * p.h * p.h / p.nu_max();
        let cap = crate::morris2000::capillary_dt(p.rho0_min(), p.h, 0.07);
        assert_eq!(dt, lam.min(cap));
    }
}
