//! The predictor–corrector (monaghan1989.rs, eq. 22–24) is second order, and Verlet
//! (verlet1967.rs) with its Euler steps at least that: their stage functions driven directly on
//! one particle with rates of a smooth ODE, no pair loop.

use super::*;
use crate::forces::Rates;
use crate::monaghan1989::{advance, save_state, Stage};
use crate::monaghan2003::Poses;
use crate::NoBodies;

const OMEGA: f64 = 7.0;
const LAMBDA: f64 = 3.0;

/// Rates of ẍ = −ω² x, z̈ = −ω² z (a harmonic oscillator) and ρ̇ = −λ(ρ − ρ0).
fn rates_of(ps: &Particles, rates: &mut Rates) {
    rates.ax = vec![-OMEGA * OMEGA * ps.x[0]];
    rates.az = vec![-OMEGA * OMEGA * ps.z[0]];
    rates.drho = vec![-LAMBDA * (ps.rho[0] - 1000.0)];
}

/// The particle at t = 0 and the parameters (no viscosity).
fn start() -> (Particles, crate::Params) {
    let mut ps = Particles::default();
    ps.push(fluid(1.0, 0.0, (0.0, OMEGA), 1010.0, 0));
    let p = params(vec![phase(1000.0, 20.0, 0.0, 0.0)], ViscosityKind::Laminar);
    (ps, p)
}

/// The (x, ρ) error at t = 1 s against the exact solution x = cos ωt, z = sin ωt,
/// ρ − ρ0 = 10 e^{−λt}.
fn error_at_1s(ps: &Particles) -> (f64, f64) {
    let ex = (ps.x[0] - OMEGA.cos()).hypot(ps.z[0] - OMEGA.sin());
    let er = (ps.rho[0] - 1000.0 - 10.0 * (-LAMBDA).exp()).abs();
    (ex, er)
}

/// (x, ρ) error at t = 1 s after `n` steps of Δt = 1/n, each taken by `step(particles, rates,
/// params, step index, t, Δt)`.
fn error_after(
    n: usize,
    mut step: impl FnMut(&mut Particles, &mut Rates, &crate::Params, usize, f64, f64),
) -> (f64, f64) {
    let (mut ps, p) = start();
    let dt = 1.0 / n as f64;
    let mut rates = Rates::default();
    for k in 0..n {
        step(&mut ps, &mut rates, &p, k, k as f64 * dt, dt);
    }
    error_at_1s(&ps)
}

/// (x, ρ) error at t = 1 s with `n` predictor–corrector steps.
fn error(n: usize) -> (f64, f64) {
    error_after(n, |ps, rates, p, _, t, dt| {
        rates_of(ps, rates);
        save_state(ps);
        advance(
            ps,
            rates,
            p,
            dt,
            Stage::Predictor,
            &Poses::new(&NoBodies, t + 0.5 * dt, &[], &[]),
        );
        rates_of(ps, rates);
        advance(
            ps,
            rates,
            p,
            dt,
            Stage::CorrectorFinal,
            &Poses::new(&NoBodies, t + dt, &[], &[]),
        );
    })
}

#[test]
fn predictor_corrector_is_second_order() {
    let (ex1, er1) = error(400);
    let (ex2, er2) = error(800);
    let (ex3, er3) = error(1600);
    for (a, b) in [(ex1, ex2), (ex2, ex3), (er1, er2), (er2, er3)] {
        let order = (a / b).log2();
        assert!(
            (1.8..2.2).contains(&order),
            "observed order {order} ({a} -> {b})"
        );
    }
}

/// (x, ρ) error at t = 1 s with `n` Verlet steps (verlet1967.rs), an Euler step every 40.
fn verlet_error(n: usize) -> (f64, f64) {
    use crate::verlet1967::{advance, VerletStep};
    error_after(n, |ps, rates, p, k, t, dt| {
        rates_of(ps, rates);
        let kind = if k % 40 == 0 {
            VerletStep::Euler
        } else {
            VerletStep::Central { span: 2.0 * dt }
        };
        advance(
            ps,
            rates,
            p,
            dt,
            kind,
            &Poses::new(&NoBodies, t + dt, &[], &[]),
        );
    })
}

/// Verlet with its Euler steps converges at second order or better here: the Euler steps'
/// first-order errors come once every 40 steps.
#[test]
fn verlet_converges_at_second_order() {
    let e: Vec<(f64, f64)> = [400, 800, 1600].map(verlet_error).to_vec();
    for w in e.windows(2) {
        for (a, b) in [(w[0].0, w[1].0), (w[0].1, w[1].1)] {
            let order = (a / b).log2();
            assert!(order > 1.8, "observed order {order} ({a} -> {b})");
        }
    }
}
