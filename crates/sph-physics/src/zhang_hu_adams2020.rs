//! Dual-criteria time stepping after Zhang, Hu & Adams (2020, *J. Comput. Phys.* 404, 109135):
//! an **advective step** Δt_ad set by the flow's own speed, made of **acoustic sub-steps**
//! Δt_ac set by the sound speed. A case option (`time.integrator: DualCriteria(...)`); the
//! seed paper's predictor–corrector stays the `Paper2018` scheme's.
//!
//! What is advective and what acoustic follows what each costs in this code's loop:
//!
//! - **Once per advective step**: the sort that starts it (the cell list, and with it the
//!   neighbour search, is rebuilt at every sub-step too: see below), particle shifting
//!   ([`crate::sun2017`], with Δt_ad as its step), the Shepard filter ([`crate::shepard`], a
//!   density reinitialisation, as Zhang et al. do at advective steps; its `shepard_interval`
//!   counts acoustic sub-steps, and an advective step ends at the sub-step that brings their
//!   count to a multiple of it, so the filter runs as often in time as with single steps:
//!   counted in advective steps it ran 12 times less often and the coarse flume's waves lost
//!   −6.3 / −8.0 / −9.9 % of their height at 1, 1.5 and 2 L, against Verlet's −3.7 / −3.9 /
//!   −5.5 %) and the post terms (Morris surface tension,
//!   [`crate::morris2000`], model.md eq. 12–14), whose acceleration is **held** over the step's
//!   sub-steps (kept with the particles in their saved arrays 0 and 1, permuted at each sort).
//!   The run loop samples its diagnostics between advective steps.
//! - **Every acoustic sub-step**: the pair loop (continuity 5', pressure gradient 6, interface
//!   term 8, the viscosity 7, the wall model, the density diffusion), gravity, the modified
//!   dynamic walls' extrapolation, the bodies, and one Verlet step ([`crate::verlet1967`]).
//!   Zhang et al. put the viscous force in the advective step; here it rides in the acoustic
//!   pair loop, where it costs a few operations a pair on the geometry the pass computes
//!   anyway: a pass of its own would cost more than it saves. Their sub-steps also reuse the
//!   advective step's neighbour list; this loop has none (each pass scans the cell list's rows),
//!   and a stale cell list would need cells wider by the largest displacement (1.25² × the
//!   candidate pairs at C_ad = 0.25) where a sort costs about 5 % of a step, so every sub-step
//!   sorts.
//!
//! The criteria (model.md §2 for the acoustic one):
//!
//!   Δt_ac = min( C·h/(c_i + v_i), C·√(h/|f_i|), 0.125 h²/ν )          (the single step's, less
//!                                                                         the post terms' limits)
//!   Δt_ad = min( C_ad·h / max(max_i |u_i|, U_ref), C_ad·min_i √(h/|f_i|), Δt_post, Δt_max )
//!
//! over the fluid particles, with f_i the whole acceleration at the step's start, Δt_post the
//! post terms' own limits (the capillary one, 0.25 √(ρ_min h³/(2πσ)): a held surface tension
//! must not act longer than an explicit one could) and C_ad Zhang et al.'s 0.25 by default.
//! U_ref, Zhang et al.'s reference speed, is a tenth of the smallest phase's c0: model.md
//! chooses c0 ≥ 10 max(U_max, √(gH), √(σ/(ρR)), …), so U_ref is at least the largest speed the
//! case expects, and still water (no speed, no net force) takes steps of C_ad·10 h/c0, not
//! one unbounded one. The force criterion keeps a fluid that starts from rest under f to
//! ½ f Δt_ad² ≤ h/32 in a step.
//! Each sub-step takes its own Δt_ac (re-evaluated on its state), and the advective step ends
//! after the sub-step that leaves less than one more Δt_ac of Δt_ad: an advective step is a
//! whole number of acoustic steps, at most Δt_ad long (a last, shorter sub-step to land on
//! t_start + Δt_ad would add a force evaluation to every advective step, 6 % of them on the
//! boom case). An advective step shorter than one Δt_ac is one sub-step of Δt_ad.
//!
//! **Output times.** The run loop samples between steps, so it tells the solver its next
//! output time, the horizon ([`crate::Stepper::set_horizon`]), and an advective step does not
//! pass it: one within Δt_ad is landed on exactly, its length divided evenly into
//! ⌈L/Δt_ac⌉ sub-steps (re-divided at each sub-step as Δt_ac changes); one within
//! Δt_ad + Δt_ac, which would leave a sliver of a step, is reached in two steps of half the
//! distance. The samples are then taken at their own times and the run ends on its end time.
//!
//! Verlet's Euler steps fall on the first sub-step of an advective step (when `euler_every`
//! sub-steps have passed since the last, at the start, and after a Shepard filter), so a
//! checkpoint between advective steps restarts bit for bit ([`crate::Stepper::resumable`]);
//! within a step only a viscous fluid's shorter cycle ([`crate::verlet1967::cycle_length`])
//! forces one.

use crate::forces::Rates;
use crate::monaghan1989::force_time_scale;
use crate::params::Params;
use crate::particles::{Kind, Particles};
use crate::sun2017::max_fluid_speed;
use rayon::prelude::*;

/// The advective step Δt_ad (s, see the module's doc) from the state at its start: `rates`
/// the whole rates there (the held post terms added), `post_limit` the post terms' own Δt
/// limit.
pub(crate) fn advective_dt(
    params: &Params,
    ps: &Particles,
    rates: &Rates,
    post_limit: f64,
    advective_cfl: f64,
) -> f64 {
    let h = params.h;
    let c0_min = params
        .phases
        .iter()
        .map(|p| p.eos.c0)
        .fold(f64::INFINITY, f64::min);
    let by_speed = h / max_fluid_speed(ps).max(0.1 * c0_min);
    let shortest = by_speed.min(force_time_scale(h, ps, rates));
    (advective_cfl * shortest)
        .min(post_limit)
        .min(params.dt_max)
}

/// How an advective step from `t0` ends, given its Δt_ad, the first sub-step's Δt_ac and the
/// run's next output time `horizon` (see the module's doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Span {
    /// Whole sub-steps within this length (s).
    Within(f64),
    /// Exactly this length (s), divided evenly.
    Land(f64),
}

impl Span {
    /// The span of an advective step of `dt_ad` from `t0` with the first Δt_ac `dt_ac`.
    pub(crate) fn new(t0: f64, dt_ad: f64, dt_ac: f64, horizon: f64) -> Span {
        let to_horizon = horizon - t0;
        if to_horizon.is_nan() || to_horizon <= 0.0 || to_horizon >= dt_ad + dt_ac.min(dt_ad) {
            Span::Within(dt_ad)
        } else if to_horizon <= dt_ad {
            Span::Land(to_horizon)
        } else {
            Span::Land(0.5 * to_horizon)
        }
    }

    /// The next sub-step's Δt when `done` (s) of the advective step is done and the acoustic
    /// criterion allows `dt_ac`, and whether it is the step's last: within a length, `dt_ac`,
    /// the last if it leaves less than another (what is left if that is less than `dt_ac`);
    /// landing, what is left divided evenly into sub-steps no longer than `dt_ac`.
    pub(crate) fn substep(self, done: f64, dt_ac: f64) -> (f64, bool) {
        match self {
            Span::Within(len) => {
                let remaining = len - done;
                if dt_ac >= remaining {
                    (remaining, true)
                } else {
                    (dt_ac, remaining - dt_ac < dt_ac)
                }
            }
            Span::Land(len) => {
                let remaining = len - done;
                let k = (remaining / dt_ac).ceil();
                if k <= 1.0 || !k.is_finite() {
                    (remaining, true)
                } else {
                    (remaining / k, false)
                }
            }
        }
    }
}

/// Keeps the accelerations of `post` (the post terms alone, indexed like the particles) with
/// the particles (their saved arrays 0 and 1, permuted with them at each sort).
pub(crate) fn hold(ps: &mut Particles, post: &Rates) {
    let [hx, hz, ..] = &mut ps.saved;
    hx.clone_from(&post.ax);
    hz.clone_from(&post.az);
}

/// Adds the held accelerations ([`hold`]) to the fluid particles' `rates`.
pub(crate) fn add_held(ps: &Particles, rates: &mut Rates) {
    let [hx, hz, ..] = &ps.saved;
    let kind = &ps.kind;
    (rates.ax.par_iter_mut(), rates.az.par_iter_mut())
        .into_par_iter()
        .enumerate()
        .with_min_len(4096)
        .for_each(|(i, (ax, az))| {
            if kind[i] == Kind::Fluid {
                *ax += hx[i];
                *az += hz[i];
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::{fluid, params, phase, wall};
    use crate::ViscosityKind;

    /// The sub-steps of `span` at a constant Δt_ac: their Δts.
    fn walk(span: Span, dt_ac: f64) -> Vec<f64> {
        let (mut done, mut dts) = (0.0, Vec::new());
        loop {
            let (dt, last) = span.substep(done, dt_ac);
            assert!(dt <= dt_ac && dt > 0.0, "{dt}");
            done += dt;
            dts.push(dt);
            if last {
                return dts;
            }
        }
    }

    #[test]
    fn an_advective_step_is_whole_sub_steps_within_its_length() {
        let w = Span::Within(1.0);
        assert_eq!(w.substep(0.0, 2.0), (1.0, true));
        assert_eq!(w.substep(0.0, 1.0), (1.0, true));
        assert_eq!(w.substep(0.0, 0.3), (0.3, false));
        assert_eq!(w.substep(0.6, 0.3), (0.3, true));
        // three of 0.3 in 1.0, none cut short
        assert_eq!(walk(w, 0.3), vec![0.3; 3]);
    }

    #[test]
    fn an_advective_step_lands_on_the_next_output_time() {
        // no horizon, or one beyond the step and another sub-step: the step's own length
        assert_eq!(Span::new(0.0, 1.0, 0.3, f64::INFINITY), Span::Within(1.0));
        assert_eq!(Span::new(2.0, 1.0, 0.3, 2.0), Span::Within(1.0));
        assert_eq!(Span::new(0.0, 1.0, 0.3, 1.3), Span::Within(1.0));
        // within the step: landed on, evenly
        let land = Span::new(0.0, 1.0, 0.3, 0.75);
        assert_eq!(land, Span::Land(0.75));
        let dts = walk(land, 0.3);
        assert_eq!(dts.len(), 3);
        assert!((dts.iter().sum::<f64>() - 0.75).abs() < 1e-15);
        assert!(dts.iter().all(|&d| (d - 0.25).abs() < 1e-15));
        // just past the step: two steps of half the way, not a sliver
        assert_eq!(Span::new(0.0, 1.0, 0.3, 1.2), Span::Land(0.6));
    }

    #[test]
    fn the_advective_step_follows_the_speed_the_force_and_the_limits() {
        let mut ps = Particles::default();
        ps.push(fluid(0.0, 0.0, (2.0, 0.0), 1000.0, 0));
        ps.push(fluid(0.1, 0.0, (0.0, 0.0), 1000.0, 0));
        let p = params(
            vec![phase(1000.0, 20.0, 0.0, 0.0)],
            ViscosityKind::Artificial { alpha: 0.1 },
        );
        let rates = Rates {
            ax: vec![0.0, 0.0],
            az: vec![0.0, -9.81],
            drho: vec![0.0; 2],
            ..Rates::default()
        };
        // c0 = 20 m/s: U_ref = 2 m/s, passed by the first particle's 3 m/s
        ps.vx[0] = 3.0;
        let by_speed = 0.25 * p.h / 3.0;
        let by_force = 0.25 * (p.h / 9.81).sqrt();
        let dt = advective_dt(&p, &ps, &rates, f64::INFINITY, 0.25);
        assert_eq!(dt, by_speed.min(by_force));
        assert_eq!(advective_dt(&p, &ps, &rates, 1e-9, 0.25), 1e-9);
        // still water: U_ref bounds it
        let still = Rates {
            az: vec![0.0, 0.0],
            ..rates.clone()
        };
        ps.vx[0] = 0.0;
        assert_eq!(advective_dt(&p, &ps, &still, 0.5, 0.25), 0.25 * p.h / 2.0);
    }

    /// The pair loop with the held post terms added is the whole evaluation, to the bit: the
    /// split moves where the surface tension is computed, not what it adds.
    #[test]
    fn the_pair_terms_and_the_held_post_terms_make_the_whole_evaluation() {
        use crate::forces::{compute_rates, Parts, Workspace};
        use crate::tests::two_phases_over_a_wall;
        use sph_kernels::{Kernel, WendlandC2};
        use sph_neighbours::CellList;
        // a layer of the light phase over the heavy one, with surface tension
        let (list, mut p) = two_phases_over_a_wall(30, 20, 5, |_, z| z > 0.1);
        p.surface_tension = Some(0.07);
        let mut ps = Particles::default();
        for q in list {
            ps.push(q);
        }
        crate::update_pressure(&mut ps, &p);
        let kernel = WendlandC2::new(p.h);
        let b = sph_neighbours::Bounds::of_points(&ps.x, &ps.z, 0.0);
        let mut cells = CellList::with_reach(b, kernel.support_radius(), 2);
        let order = cells.sort(&ps.x, &ps.z, &ps.id).to_vec();
        ps.permute(&order, false);
        let mut work = Workspace::default();
        let mut eval = |parts| {
            let mut r = Rates::default();
            compute_rates(&kernel, &p, &ps, &cells, &mut r, &mut work, parts);
            r
        };
        let (whole, mut pair, post) = (
            eval(Parts::All),
            eval(Parts::PairTerms),
            eval(Parts::PostTerms),
        );
        assert!(
            post.ax.iter().chain(&post.az).any(|&a| a != 0.0),
            "the interface feels the surface tension"
        );
        assert_eq!(post.drho, vec![0.0; ps.len()]);
        assert!(post.dt_limit < f64::INFINITY && pair.dt_limit < f64::INFINITY);
        hold(&mut ps, &post);
        add_held(&ps, &mut pair);
        assert_eq!(pair.ax, whole.ax);
        assert_eq!(pair.az, whole.az);
        assert_eq!(pair.drho, whole.drho);
        assert_eq!(pair.dt_signal, whole.dt_signal);
        assert_eq!(pair.dt_limit.min(post.dt_limit), whole.dt_limit);
    }

    /// A solver's advective steps: several sub-steps each, ending at every multiple of the
    /// Shepard interval (so the filter keeps its interval in sub-steps) and on the horizon.
    #[test]
    fn advective_steps_end_where_the_filter_falls_due_and_on_the_horizon() {
        use crate::tests::{solver, two_phases_over_a_wall};
        use crate::{Integrator, NoBodies, Stepper};
        let (list, mut p) = two_phases_over_a_wall(20, 10, 3, |_, z| z > 0.06);
        p.surface_tension = Some(0.07);
        p.shepard_interval = 7;
        p.integrator = Integrator::DualCriteria {
            euler_every: 40,
            advective_cfl: 0.25,
        };
        let mut ps = Particles::default();
        for q in list {
            ps.push(q);
        }
        let mut s = solver(ps, p);
        let mut ends = vec![0];
        while s.acoustic_steps() < 60 {
            s.step(&NoBodies);
            ends.push(s.acoustic_steps());
        }
        assert_eq!(s.steps as usize, ends.len() - 1);
        let longest = ends.windows(2).map(|w| w[1] - w[0]).max().unwrap();
        assert!(longest > 1, "sub-steps an advective step: {ends:?}");
        for k in (7..=*ends.last().unwrap()).step_by(7) {
            assert!(ends.contains(&k), "no step ends at sub-step {k}: {ends:?}");
        }
        // a horizon within the next step is landed on
        let t = s.time + 0.5 * s.last_dt;
        s.set_horizon(t);
        s.step(&NoBodies);
        assert!((s.time - t).abs() < 1e-15 * t, "{} against {t}", s.time);
    }

    #[test]
    fn held_accelerations_go_to_the_fluid_only() {
        let mut ps = Particles::default();
        ps.push(fluid(0.0, 0.0, (0.0, 0.0), 1000.0, 0));
        ps.push(wall(0.1, 0.0, 1000.0));
        let post = Rates {
            ax: vec![1.0, 2.0],
            az: vec![3.0, 4.0],
            drho: vec![0.0; 2],
            ..Rates::default()
        };
        hold(&mut ps, &post);
        let mut rates = Rates {
            ax: vec![10.0, 0.0],
            az: vec![20.0, 0.0],
            drho: vec![0.0; 2],
            ..Rates::default()
        };
        add_held(&ps, &mut rates);
        assert_eq!((rates.ax, rates.az), (vec![11.0, 0.0], vec![23.0, 0.0]));
    }
}
