//! Tests of the core: the pair loop's conservation and symmetry, the integrator's order, the
//! Shepard filter and the Morris curvature. Particles are built through the public
//! [`Particles`]/[`NewParticle`]/[`Params`] API, as the case builder does.

mod conservation;
mod integrator;
mod shepard_morris;

use crate::{
    DensityDiffusion, Kind, NewParticle, Params, Particles, PhaseParams, Solver, Tait,
    ViscosityKind, WallModel, FIXED_BODY,
};
use sph_kernels::WendlandC2;
use sph_neighbours::Bounds;

/// Lattice spacing of the test sets (m).
pub(crate) const DX: f64 = 0.01;

/// A phase with γ = 7.
pub(crate) fn phase(rho0: f64, c0: f64, mu: f64, pb: f64) -> PhaseParams {
    PhaseParams {
        name: format!("rho{rho0}"),
        eos: Tait::new(rho0, c0, 7.0, pb),
        mu,
    }
}

/// Parameters with no gravity, no walls' special models, no filter.
pub(crate) fn params(phases: Vec<PhaseParams>, viscosity: ViscosityKind) -> Params {
    Params {
        dx: DX,
        h: 1.3 * DX,
        gravity: (0.0, 0.0),
        phases,
        viscosity,
        walls: WallModel::Dynamic,
        cfl: 0.2,
        dt_max: f64::INFINITY,
        shepard_interval: 0,
        density_diffusion: DensityDiffusion::None,
        surface_tension: None,
        damping: vec![],
        shifting: crate::Shifting::Off,
        tensile_control: false,
        integrator: Default::default(),
        floating: Vec::new(),
    }
}

/// A fluid particle of lattice volume DX² at (x, z).
pub(crate) fn fluid(x: f64, z: f64, v: (f64, f64), rho: f64, phase: u8) -> NewParticle {
    NewParticle {
        x,
        z,
        vx: v.0,
        vz: v.1,
        rho,
        mass: rho * DX * DX,
        phase,
        kind: Kind::Fluid,
        flags: 0,
        body: 0,
        normal: (0.0, 0.0),
        ghost: (0.0, 0.0),
    }
}

/// A fixed boundary particle.
pub(crate) fn wall(x: f64, z: f64, rho: f64) -> NewParticle {
    NewParticle {
        kind: Kind::Boundary,
        body: FIXED_BODY,
        ..fluid(x, z, (0.0, 0.0), rho, 0)
    }
}

/// A deterministic pseudo-random number in [-1, 1) (64-bit LCG).
pub(crate) fn noise(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// A solver over `ps` with a generous cell-grid limit.
pub(crate) fn solver(ps: Particles, params: Params) -> Solver<WendlandC2> {
    let limit = Bounds {
        xmin: -1.0,
        zmin: -1.0,
        xmax: 1.0,
        zmax: 1.0,
    };
    Solver::new(ps, params, limit)
}

/// Σ m v (kg m/s per m) over the fluid.
pub(crate) fn momentum(ps: &Particles) -> (f64, f64) {
    let mut m = (0.0, 0.0);
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Fluid {
            m.0 += ps.mass[i] * ps.vx[i];
            m.1 += ps.mass[i] * ps.vz[i];
        }
    }
    m
}
