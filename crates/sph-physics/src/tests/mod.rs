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
        pressure_form: crate::PressureForm::Symmetric,
        artificial_viscosity_at_walls: true,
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

/// Two phases (ρ0 1000 and 800 kg/m³, μ 0.01 and 0.05 Pa·s) on an `nx` × `nz` lattice
/// jittered by ±0.2 Δx, moving at up to 0.1 m/s, over three rows of wall particles; the
/// lighter phase where `light(x, z)`: the particles in construction order, and laminar
/// viscosity, gravity and Fourtakas's density diffusion.
pub(crate) fn two_phases_over_a_wall(
    nx: i32,
    nz: i32,
    mut seed: u64,
    light: impl Fn(f64, f64) -> bool,
) -> (Vec<NewParticle>, Params) {
    let mut list = Vec::new();
    for i in 0..nx {
        for k in 0..nz {
            let x = (i as f64 + 0.5 + 0.2 * noise(&mut seed)) * DX;
            let z = (k as f64 + 0.5 + 0.2 * noise(&mut seed)) * DX;
            let v = (0.1 * noise(&mut seed), 0.1 * noise(&mut seed));
            let ph = u8::from(light(x, z));
            let rho = [1000.0, 800.0][ph as usize] * (1.0 + 0.002 * noise(&mut seed));
            list.push(fluid(x, z, v, rho, ph));
        }
    }
    for i in -3..nx + 3 {
        for k in -3..0 {
            list.push(wall((i as f64 + 0.5) * DX, (k as f64 + 0.5) * DX, 1000.0));
        }
    }
    let mut p = params(
        vec![
            phase(1000.0, 20.0, 1e-2, 50.0),
            phase(800.0, 20.0, 5e-2, 50.0),
        ],
        ViscosityKind::Laminar,
    );
    p.gravity = (0.0, -9.81);
    p.density_diffusion = DensityDiffusion::Fourtakas { delta: 0.1 };
    (list, p)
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
