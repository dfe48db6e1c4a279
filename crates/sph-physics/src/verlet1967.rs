//! Verlet time integration with one force evaluation per step: the central-difference scheme
//! of Verlet (1967, *Phys. Rev.* 159, 98) as DualSPHysics applies it to WCSPH (Crespo et al.
//! 2015, *Comput. Phys. Commun.* 187, 204, §2.4), with an Euler step every N steps that keeps
//! the two interleaved sequences of the central difference together. An option of the time
//! integration (`time.integrator: Verlet`); the seed paper's predictor–corrector
//! ([`crate::monaghan1989`], model.md eq. 22–24) stays the default and the `Paper2018` scheme's.
//!
//! With Fⁿ = (du/dt)ⁿ and Dⁿ = (dρ/dt)ⁿ evaluated once, on the state at tⁿ:
//!
//!   rⁿ⁺¹ = rⁿ + Δtₙ uⁿ + ½Δtₙ² Fⁿ
//!   uⁿ⁺¹ = uⁿ⁻¹ + (Δtₙ₋₁ + Δtₙ) Fⁿ,   ρⁿ⁺¹ = ρⁿ⁻¹ + (Δtₙ₋₁ + Δtₙ) Dⁿ        (Verlet step)
//!   uⁿ⁺¹ = uⁿ + Δtₙ Fⁿ,                ρⁿ⁺¹ = ρⁿ + Δtₙ Dⁿ                    (Euler step)
//!
//! and Pⁿ⁺¹ = EOS(ρⁿ⁺¹). The first step, every `euler_every`-th step after it, the first step
//! after a restore and the step after a Shepard filter ([`crate::shepard`], which filters ρⁿ
//! only: a central step would carry the unfiltered ρⁿ⁻¹ on) are Euler steps, and viscous
//! fluids take them sooner (below).
//!
//! Crespo et al. write the Verlet step with 2Δtₙ for a step that is nearly constant; here the span is the true one, t⁽ⁿ⁺¹⁾ − t⁽ⁿ⁻¹⁾ = Δtₙ₋₁ + Δtₙ. For the
//! acoustic part of the equations (u and ρ driving each other) the central difference is
//! neutrally stable for ωΔt < 1, where the predictor–corrector grows as 1 + ¼(ωΔt)⁴ per step and
//! leans on the viscosity; its odd–even mode is what the Euler steps remove.
//!
//! Viscosity: for a diffusive term u̇ = −μu the central difference is unstable at any Δt (its
//! second root grows as 1 + μΔt per step); only the Euler steps stop it. The laminar
//! viscosity's fastest mode has μ ≈ 16ν/h² (the bound behind its Δt ≤ 0.125 h²/ν,
//! model.md §2), the artificial viscosity's ν = αhc0/8; so the steps between Euler steps are
//! at most h²/(16 ν Δt) (`cycle_length`), which keeps that growth within e per cycle. Water
//! (ν = 10⁻⁶ m²/s) never comes near it; the Laplace droplet (ν = 0.05 m²/s) takes an Euler step
//! every 4 at the CI resolution.
//!
//! Boundary particles: a wall's density is integrated like the fluid's (dynamic boundary
//! particles, clamped at ρ0 as in [`crate::monaghan1989`]); a moving body's particles take its
//! prescribed (or rigid) state at tⁿ⁺¹. A floating body ([`crate::monaghan2003`]) steps the
//! same way in surge, heave and pitch. Damping zones ([`crate::altomare2017`]) act on uⁿ⁺¹ over
//! the span the update covers (Δtₙ₋₁ + Δtₙ, or Δtₙ for an Euler step).
//!
//! The state before the step (uⁿ⁻¹, ρⁿ⁻¹) is kept in the particles' saved arrays, permuted with
//! them at each sort. A checkpoint holds one time level only, so a run loop checkpoints when
//! the next step is an Euler step ([`crate::Stepper::resumable`]): a restart is then the same
//! run, bit for bit.

use crate::altomare2017::damping_factor;
use crate::monaghan1989::boundary_particle;
use crate::monaghan2003::{Poses, RigidState};
use crate::params::{Params, ViscosityKind};
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// The kind of step [`advance`] takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum VerletStep {
    /// uⁿ⁺¹ = uⁿ + Δt Fⁿ (no earlier level needed).
    Euler,
    /// uⁿ⁺¹ = uⁿ⁻¹ + span Fⁿ, with span = Δtₙ₋₁ + Δtₙ.
    Central {
        /// Δtₙ₋₁ + Δtₙ (s).
        span: f64,
    },
}

impl VerletStep {
    /// The time the velocity and density update spans (s).
    fn span(self, dt: f64) -> f64 {
        match self {
            VerletStep::Euler => dt,
            VerletStep::Central { span } => span,
        }
    }
}

/// The number of steps from one Euler step to the next at Δt = `dt`: `euler_every`, or fewer
/// where the viscosity's fastest mode would grow by more than e over the central steps
/// between them (the module's doc); at least 1.
pub(crate) fn cycle_length(params: &Params, dt: f64, euler_every: u32) -> u32 {
    let c_max = params.phases.iter().map(|p| p.eos.c0).fold(0.0, f64::max);
    let nu = match params.viscosity {
        ViscosityKind::Laminar => params.nu_max(),
        ViscosityKind::Artificial { alpha } => alpha * params.h * c_max / 8.0,
    };
    let bound = params.h * params.h / (16.0 * nu * dt);
    if bound.is_finite() && bound < euler_every as f64 {
        (bound.floor() as u32).max(1)
    } else {
        euler_every.max(1)
    }
}

/// Advances every particle by one step `step` of Δt = `dt` with the rates of the current
/// state, keeping the current velocity and density as the level before the next step. Moving
/// boundary particles take their body's state at tⁿ⁺¹ from `bodies`.
pub(crate) fn advance(
    ps: &mut Particles,
    rates: &crate::forces::Rates,
    params: &Params,
    dt: f64,
    step: VerletStep,
    bodies: &Poses,
) {
    let n = ps.len();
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
    // the saved arrays 2, 3, 4 hold uⁿ⁻¹ (x, z) and ρⁿ⁻¹; 0 and 1 are unused (and not
    // allocated)
    for s in &mut saved[2..] {
        s.resize(n, 0.0);
    }
    let [_, _, svx, svz, srho] = saved;
    let eos: Vec<_> = params.phases.iter().map(|ph| ph.eos).collect();
    let span = step.span(dt);
    let central = matches!(step, VerletStep::Central { .. });
    (
        x.par_iter_mut(),
        z.par_iter_mut(),
        vx.par_iter_mut(),
        vz.par_iter_mut(),
        rho.par_iter_mut(),
        p.par_iter_mut(),
        svx.par_iter_mut(),
        svz.par_iter_mut(),
        srho.par_iter_mut(),
    )
        .into_par_iter()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, (xi, zi, vxi, vzi, rhoi, pi, pvx, pvz, prho))| {
            // the level the update starts from: n − 1 (central) or n (Euler)
            let (bvx, bvz, brho) = if central {
                (*pvx, *pvz, *prho)
            } else {
                (*vxi, *vzi, *rhoi)
            };
            let new_rho = brho + span * rates.drho[i];
            [*pvx, *pvz, *prho] = [*vxi, *vzi, *rhoi];
            match kind[i] {
                Kind::Fluid => {
                    let (ax, az) = (rates.ax[i], rates.az[i]);
                    let nx = *xi + dt * *vxi + 0.5 * dt * dt * ax;
                    let nz = *zi + dt * *vzi + 0.5 * dt * dt * az;
                    let damp = damping_factor(&params.damping, nx, span);
                    *vxi = (bvx + span * ax) * damp;
                    *vzi = (bvz + span * az) * damp;
                    *xi = nx;
                    *zi = nz;
                    *rhoi = new_rho;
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

/// A floating body's state after one step from its state `s` at tⁿ, its state `prev` at tⁿ⁻¹
/// (used by a central step only) and its accelerations `a` = (a_x, a_z, dΩ/dt) at tⁿ.
pub(crate) fn advance_body(
    s: &RigidState,
    prev: &RigidState,
    a: [f64; 3],
    dt: f64,
    step: VerletStep,
) -> RigidState {
    let span = step.span(dt);
    let b = match step {
        VerletStep::Euler => s,
        VerletStep::Central { .. } => prev,
    };
    let half_dt2 = 0.5 * dt * dt;
    RigidState {
        x: s.x + dt * s.vx + half_dt2 * a[0],
        z: s.z + dt * s.vz + half_dt2 * a[1],
        theta: s.theta + dt * s.omega + half_dt2 * a[2],
        vx: b.vx + span * a[0],
        vz: b.vz + span * a[1],
        omega: b.omega + span * a[2],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64, vx: f64) -> RigidState {
        RigidState {
            x,
            vx,
            ..RigidState::default()
        }
    }

    /// A harmonic oscillator ẍ = −ω²x stepped with an Euler step every 40: the central steps
    /// alone are neutral; each Euler step adds about ½(ωΔt)² to the amplitude, so after 20
    /// periods it is 4.6 % high at 100 steps a period and 0.9 % at 200 (the error falls faster
    /// than Δt²), and the phase converges with it.
    #[test]
    fn an_oscillators_amplitude_and_phase_converge_with_the_euler_steps() {
        let omega = 2.0 * std::f64::consts::PI;
        let run = |dt: f64| {
            let per_period = (1.0 / dt).round() as usize;
            let steps = per_period * 20;
            let (mut s, mut prev) = (at(1.0, 0.0), at(1.0, 0.0));
            let mut peak: f64 = 0.0;
            for k in 0..steps {
                let step = if k % 40 == 0 {
                    VerletStep::Euler
                } else {
                    VerletStep::Central { span: 2.0 * dt }
                };
                let next = advance_body(&s, &prev, [-omega * omega * s.x, 0.0, 0.0], dt, step);
                (prev, s) = (s, next);
                if k + per_period >= steps {
                    peak = peak.max(s.x.abs());
                }
            }
            // x(20 periods) = 1
            ((peak - 1.0).abs(), (s.x - 1.0).abs())
        };
        let (a1, x1) = run(0.01);
        let (a2, x2) = run(0.005);
        assert!(a1 < 0.05 && a2 < a1 / 3.0, "amplitude errors {a1} {a2}");
        assert!(x1 < 0.05 && x2 < x1 / 3.0, "errors at 20 periods {x1} {x2}");
    }

    /// Water at the dam break's α keeps the case's cycle; a viscous droplet (ν = 0.05 m²/s at
    /// h = 0.0325 m, Δt = 3.25e-4 s: ν Δt/h² = 0.0154) is held to 4 steps.
    #[test]
    fn the_viscosity_shortens_the_cycle_where_it_would_grow() {
        use crate::tests::{params, phase};
        let mut p = params(
            vec![phase(1000.0, 20.0, 0.0, 0.0)],
            ViscosityKind::Artificial { alpha: 0.02 },
        );
        p.h = 0.0325;
        assert_eq!(cycle_length(&p, 0.2 * p.h / 20.0, 40), 40);
        let mut p = params(vec![phase(1.0, 20.0, 0.05, 0.0)], ViscosityKind::Laminar);
        p.h = 0.0325;
        assert_eq!(cycle_length(&p, 3.25e-4, 40), 4);
        assert_eq!(cycle_length(&p, 1.0, 40), 1);
    }

    /// An Euler step needs no earlier level; a central step takes its velocity from it.
    #[test]
    fn euler_and_central_steps_start_from_their_own_levels() {
        let (s, prev) = (at(0.0, 1.0), at(-0.1, 0.5));
        let e = advance_body(&s, &prev, [2.0, 0.0, 0.0], 0.1, VerletStep::Euler);
        assert!((e.vx - 1.2).abs() < 1e-15 && (e.x - 0.11).abs() < 1e-15);
        let c = advance_body(
            &s,
            &prev,
            [2.0, 0.0, 0.0],
            0.1,
            VerletStep::Central { span: 0.2 },
        );
        assert!((c.vx - 0.9).abs() < 1e-15 && (c.x - 0.11).abs() < 1e-15);
    }
}
