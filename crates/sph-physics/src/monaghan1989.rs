//! Predictor–corrector time integration of Monaghan (1989), model.md eq. (22)–(24), with the
//! variable time step of Monaghan & Kos (1999) as in SPHysics (model.md §2).
//!
//! predictor: u½ = uⁿ + ½Δt Fⁿ, ρ½ = ρⁿ + ½Δt Dⁿ, r½ = rⁿ + ½Δt uⁿ, P½ = EOS(ρ½)   (22)
//! corrector: u½ = uⁿ + ½Δt F½, ρ½ = ρⁿ + ½Δt D½, r½ = rⁿ + ½Δt u½                 (23)
//! final:     φⁿ⁺¹ = 2φ½ − φⁿ for u, ρ, r; Pⁿ⁺¹ = EOS(ρⁿ⁺¹)                          (24)
//!
//! Δt = min(C Δt_f, C Δt_cv, 0.125 h²/ν_max [laminar viscosity only],
//!          0.25 √(ρ_min h³/(2πσ)) [surface tension only]),
//! Δt_f = min_i √(h/|f_i|), Δt_cv = min_i h/(c_i + max_j |h u_ij·r_ij/(r_ij² + η²)|).
//! Boundary particles follow their body's prescribed motion at every sub-step; their density
//! is integrated like the fluid's (dynamic boundary particles).

use crate::altomare2017::damping_factor;
pub use crate::body_motion::{BodyMotion, NoBodies};
use crate::monaghan2003::Poses;
use crate::params::Params;
use crate::particles::{Kind, Particles, FIXED_BODY};
use crate::terms::{Bracket, Home, Pair, PairTerm, Sums};
use rayon::prelude::*;

/// The signal speed of Δt_cv as a term of every scheme: max_j |h u_ij·r_ij/(r_ij² + η²)|
/// over all pairs within the support, walls included (into [`Sums::signal`], then
/// `Rates::dt_signal`). Boundary particles take theirs in [`crate::crespo2007`].
#[derive(Clone, Copy, Debug)]
pub struct SignalSpeed {
    h: f64,
}

impl SignalSpeed {
    /// The term at the case's h.
    pub fn new(params: &Params) -> Self {
        SignalSpeed { h: params.h }
    }

    #[inline(always)]
    fn add(&self, p: &Pair, s: &mut Sums) {
        s.signal = s.signal.max((self.h * p.xv).abs());
    }
}

impl PairTerm for SignalSpeed {
    type Own = ();

    #[inline(always)]
    fn own(&self, _: &Home) {}

    #[inline(always)]
    fn fluid_pair(&self, _: &(), _: &Home, p: &Pair, _: &mut Bracket, s: &mut Sums) {
        self.add(p, s);
    }

    #[inline(always)]
    fn wall_pair(&self, _: &(), _: &Home, p: &Pair, _: &mut Bracket, s: &mut Sums) {
        self.add(p, s);
    }

    #[inline(always)]
    fn taken_wall_pair(&self, _: &(), _: &Home, p: &Pair, s: &mut Sums) {
        self.add(p, s);
    }
}

/// The stable time step for the rates of the current state (s).
pub fn time_step(params: &Params, particles: &Particles, rates: &crate::forces::Rates) -> f64 {
    let dt_f = force_time_scale(params.h, particles, rates);
    // The signal-speed condition comes with the rates (`Rates::dt_signal`); the terms' own
    // limits (laminar viscosity, surface tension) too, from the evaluation.
    let dt = (params.cfl * dt_f.min(rates.dt_signal)).min(rates.dt_limit);
    dt.min(params.dt_max)
}

/// The force criterion's time scale Δt_f = min_i √(h/|f_i|) over the fluid particles
/// (model.md §2; infinite where no fluid particle feels a force).
pub(crate) fn force_time_scale(h: f64, particles: &Particles, rates: &crate::forces::Rates) -> f64 {
    // min over particles; min is exact and order-independent, so this is deterministic.
    (0..particles.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            if particles.kind[i] == Kind::Fluid {
                let f = (rates.ax[i] * rates.ax[i] + rates.az[i] * rates.az[i]).sqrt();
                if f > 0.0 {
                    (h / f).sqrt()
                } else {
                    f64::INFINITY
                }
            } else {
                f64::INFINITY
            }
        })
        .reduce(|| f64::INFINITY, f64::min)
}

/// Saves (x, z, vx, vz, ρ) as the state at the start of the step.
pub(crate) fn save_state(ps: &mut Particles) {
    let [sx, sz, svx, svz, srho] = &mut ps.saved;
    sx.clone_from(&ps.x);
    sz.clone_from(&ps.z);
    svx.clone_from(&ps.vx);
    svz.clone_from(&ps.vz);
    srho.clone_from(&ps.rho);
}

/// Which sub-step to perform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stage {
    /// Predictor (22), rates at tⁿ, positions advanced with uⁿ.
    Predictor,
    /// Corrector (23) followed by the final extrapolation (24).
    CorrectorFinal,
}

/// Advances the particles from the saved state by ½Δt with `rates` (22 or 23), and for the
/// corrector applies (24). Boundary particles take their body's state at the stage's time
/// from `bodies` (a floating body's from its rigid state at the stage).
pub(crate) fn advance(
    ps: &mut Particles,
    rates: &crate::forces::Rates,
    params: &Params,
    dt: f64,
    stage: Stage,
    bodies: &Poses,
) {
    let half = 0.5 * dt;
    let base = ps.id_base();
    let Particles {
        x,
        z,
        vx,
        vz,
        rho,
        p,
        kind,
        phase,
        body,
        x0,
        z0,
        id,
        saved,
        ..
    } = ps;
    let [sx, sz, svx, svz, srho] = &*saved;
    let eos: Vec<_> = params.phases.iter().map(|ph| ph.eos).collect();
    (
        x.par_iter_mut(),
        z.par_iter_mut(),
        vx.par_iter_mut(),
        vz.par_iter_mut(),
        rho.par_iter_mut(),
        p.par_iter_mut(),
    )
        .into_par_iter()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, (xi, zi, vxi, vzi, rhoi, pi))| {
            let r_half = srho[i] + half * rates.drho[i];
            let new_rho = match stage {
                Stage::Predictor => r_half,
                Stage::CorrectorFinal => 2.0 * r_half - srho[i],
            };
            *rhoi = new_rho;
            match kind[i] {
                Kind::Fluid => {
                    let saved = [sx[i], sz[i], svx[i], svz[i]];
                    let a = [rates.ax[i], rates.az[i]];
                    [*xi, *zi, *vxi, *vzi] =
                        advance_fluid(saved, a, half, dt, stage, &params.damping);
                    *pi = eos[phase[i] as usize].pressure(new_rho);
                }
                Kind::Boundary => {
                    let k = (id[i] - base) as usize;
                    let state = [xi, zi, vxi, vzi];
                    (*rhoi, *pi) =
                        boundary_particle(new_rho, body[i], (x0[k], z0[k]), bodies, &eos[0], state);
                }
            }
        });
}

/// A boundary particle after a stage or step to the density `rho`: (its density, its
/// pressure), its [x, z, vx, vz] in `state` its body's (at the stage's time in `bodies`) if it
/// is on a moving body, from its reference position `at0`. Dynamic boundary particles never go
/// below the reference density: a wall in tension would pull the fluid onto it (as
/// DualSPHysics clamps).
#[inline(always)]
pub(crate) fn boundary_particle(
    rho: f64,
    body: u16,
    at0: (f64, f64),
    bodies: &Poses,
    eos: &crate::tait::Tait,
    state: [&mut f64; 4],
) -> (f64, f64) {
    // (a comparison, not `max`: a NaN stays NaN, for the run's non-finite check to see)
    let rho = if rho < eos.rho0 { eos.rho0 } else { rho };
    if body != FIXED_BODY {
        let [x, z, vx, vz] = state;
        [*x, *z, *vx, *vz] = bodies.particle(body, at0.0, at0.1);
    }
    (rho, eos.pressure(rho))
}

/// A fluid particle's [x, z, vx, vz] after the stage, from its saved state and acceleration.
#[inline(always)]
fn advance_fluid(
    saved: [f64; 4],
    a: [f64; 2],
    half: f64,
    dt: f64,
    stage: Stage,
    damping: &[crate::altomare2017::DampingZone],
) -> [f64; 4] {
    let [sx, sz, svx, svz] = saved;
    let ux_half = svx + half * a[0];
    let uz_half = svz + half * a[1];
    match stage {
        Stage::Predictor => [sx + half * svx, sz + half * svz, ux_half, uz_half],
        Stage::CorrectorFinal => {
            let x_half = sx + half * ux_half;
            let z_half = sz + half * uz_half;
            let x = 2.0 * x_half - sx;
            let z = 2.0 * z_half - sz;
            let damp = damping_factor(damping, x, dt);
            let vx = (2.0 * ux_half - svx) * damp;
            let vz = (2.0 * uz_half - svz) * damp;
            [x, z, vx, vz]
        }
    }
}
