//! The solver state and one time step: neighbour sort, rates, predictor, sort, rates,
//! corrector (two force evaluations per step), or with Verlet sort, rates, step (one), or with
//! dual criteria an advective step of Verlet acoustic sub-steps ([`crate::zhang_hu_adams2020`]).

use crate::english2021::{extrapolate_walls, WallExtrapolation};
use crate::forces::{compute_rates, has_post_terms, Parts, Rates, Workspace};
use crate::monaghan1989::{advance, save_state, time_step, BodyMotion, Stage};
use crate::monaghan2003::{
    advance_body, fluid_loads, reaction_loads, BodyLoad, FloatingRecord, Poses, RigidState,
};
use crate::params::{Integrator, Params, Shifting, WallModel};
use crate::particles::{Kind, Particles, FIXED_BODY};
use crate::shepard::{shepard_filter, WallsFilter};
use crate::stepper::Stepper;
use crate::sun2017::{shift_particles, ShiftWork};
use crate::verlet1967::{self, VerletStep};
use crate::zhang_hu_adams2020 as dual;
use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbours::{Bounds, CellList};

/// Cells searched on each side in the pair loop (cells of support/CELL_REACH).
pub const CELL_REACH: usize = 2;

/// A running simulation, generic over the kernel so that the pair loop is monomorphised.
pub struct Solver<K: Kernel> {
    /// The particles (in cell order after each sort).
    pub particles: Particles,
    /// Parameters.
    pub params: Params,
    /// Kernel at the case's h.
    pub kernel: K,
    /// Simulated time (s).
    pub time: f64,
    /// Completed steps.
    pub steps: u64,
    /// Force evaluations so far (two per step).
    pub force_evaluations: u64,
    /// The last Δt (s).
    pub last_dt: f64,
    limit: Bounds,
    cells: CellList,
    rates: Rates,
    work: Workspace,
    shift: ShiftWork,
    walls: WallExtrapolation,
    /// The floating bodies' states (one per `params.floating`), after the last step.
    rigid: Vec<RigidState>,
    /// Their loads at the last force evaluation.
    loads: Vec<BodyLoad>,
    /// Whether any boundary particle belongs to a body (a paddle, a boom, a fixed, towed or
    /// floating body): [`Solver::body_loads`] has something to measure.
    has_bodies: bool,
    /// With Verlet: the floating bodies' states one step before `rigid`.
    rigid_prev: Vec<RigidState>,
    /// With Verlet: the steps since the last Euler step, that one included; `None` while the
    /// particles' saved arrays hold no level before the current one (at the start and after
    /// a restore).
    since_euler: Option<u32>,
    /// With Verlet and dual criteria: the last Verlet step's Δt (with dual criteria the last
    /// acoustic sub-step's; `last_dt` is the advective step's).
    sub_dt: f64,
    /// With dual criteria: the post terms' rates at the start of the advective step.
    post: Rates,
    /// The run's next output time, which a dual-criteria step does not pass (s; infinite if
    /// none is set).
    horizon: f64,
}

impl<K: Kernel> Solver<K> {
    /// A solver over `particles`; pressures are set from the EOS. `limit` bounds the cell grid
    /// (particles beyond it are clamped into its border cells).
    pub fn new(mut particles: Particles, params: Params, limit: Bounds) -> Self {
        let kernel = K::new(params.h);
        update_pressure(&mut particles, &params);
        let cells = CellList::with_reach(limit, kernel.support_radius(), CELL_REACH);
        let has_bodies = (0..particles.len())
            .any(|k| particles.kind[k] == Kind::Boundary && particles.body[k] != FIXED_BODY);
        Solver {
            particles,
            kernel,
            time: 0.0,
            steps: 0,
            force_evaluations: 0,
            last_dt: 0.0,
            limit,
            cells,
            rates: Rates::default(),
            work: Workspace::default(),
            shift: ShiftWork::default(),
            walls: WallExtrapolation::default(),
            rigid: params.floating.iter().map(RigidState::at_rest).collect(),
            loads: vec![BodyLoad::default(); params.floating.len()],
            has_bodies,
            rigid_prev: params.floating.iter().map(RigidState::at_rest).collect(),
            since_euler: None,
            sub_dt: 0.0,
            post: Rates::default(),
            horizon: f64::INFINITY,
            params,
        }
    }

    /// Sorts the particles into cell order on their current positions.
    pub fn sort(&mut self) {
        self.sort_with(true);
    }

    /// Sorts; permutes the integrator's saved state only if `with_saved`.
    fn sort_with(&mut self, with_saved: bool) {
        let ps = &self.particles;
        let b = Bounds::of_points(&ps.x, &ps.z, 0.0);
        let l = self.limit;
        let bounds = Bounds {
            xmin: b.xmin.max(l.xmin),
            zmin: b.zmin.max(l.zmin),
            xmax: b.xmax.min(l.xmax).max(b.xmin.max(l.xmin)),
            zmax: b.zmax.min(l.zmax).max(b.zmin.max(l.zmin)),
        };
        self.cells.set_bounds(bounds);
        let order = self.cells.sort(&ps.x, &ps.z, &ps.id);
        self.particles.permute(order, with_saved);
    }

    /// Heap bytes per particle held by the solver (particles, integrator state, rates, the
    /// packed neighbour records and the cell list), after at least one step.
    pub fn bytes_per_particle(&self) -> f64 {
        let n = self.particles.len().max(1);
        (self.particles.heap_bytes()
            + self.rates.heap_bytes()
            + self.work.heap_bytes()
            + self.shift.heap_bytes()
            + self.walls.heap_bytes()
            + self.cells.heap_bytes()) as f64
            / n as f64
    }

    /// The cell list of the last sort.
    pub fn cells(&self) -> &CellList {
        &self.cells
    }

    /// Rates of the last force evaluation (indexed like the particles at that time).
    pub fn rates(&self) -> &Rates {
        &self.rates
    }

    /// Scratch of the last force evaluation: the surface-tension sweeps
    /// ([`Workspace::csf`], formerly `Rates::csf`).
    pub fn workspace(&self) -> &Workspace {
        &self.work
    }

    /// The time step the next step would take, from one force evaluation of the current state
    /// (the state is not advanced; the evaluation is not counted), with the bodies at rest in
    /// their reference positions.
    pub fn initial_dt(&mut self) -> f64 {
        self.sort();
        self.set_walls(&crate::NoBodies, self.time);
        self.evaluate(Parts::All);
        time_step(&self.params, &self.particles, &self.rates)
    }

    /// With modified dynamic walls, sets the boundary particles' pressure from the fluid at
    /// their ghost nodes, the bodies placed by `motion` at `t` (the floating ones by their
    /// current rigid states); nothing otherwise.
    fn set_walls(&mut self, motion: &dyn BodyMotion, t: f64) {
        if self.params.walls != WallModel::ModifiedDynamic {
            return;
        }
        let poses = Poses::new(motion, t, &self.params.floating, &self.rigid);
        extrapolate_walls(
            &self.kernel,
            &self.params,
            &mut self.particles,
            &self.cells,
            &poses,
            &mut self.walls,
        );
    }

    /// One force evaluation (the scheme's `parts`) of the current (sorted) state into
    /// `self.rates`.
    fn evaluate(&mut self, parts: Parts) {
        compute_rates(
            &self.kernel,
            &self.params,
            &self.particles,
            &self.cells,
            &mut self.rates,
            &mut self.work,
            parts,
        );
    }

    /// Scratch of the last particle shifting ([`crate::sun2017`]), if the scheme shifts.
    pub fn shift_work(&self) -> &ShiftWork {
        &self.shift
    }

    /// Advances one step with the case's integrator; returns Δt. With shifting, the particles
    /// are first shifted once on the sorted state, with the last step's Δt, and sorted again.
    pub fn step(&mut self, motion: &dyn BodyMotion) -> f64 {
        match self.params.integrator {
            Integrator::PredictorCorrector => self.step_predictor_corrector(motion),
            Integrator::Verlet { euler_every } => self.step_verlet(motion, euler_every),
            Integrator::DualCriteria {
                euler_every,
                advective_cfl,
            } => self.step_dual(motion, euler_every, advective_cfl),
        }
    }

    /// What every integrator does before its step's first force evaluation: sort (permuting
    /// the saved level if `with_saved`), shift, and the Shepard filter when it is due.
    fn prepare(&mut self, with_saved: bool) {
        self.sort_with(with_saved);
        if self.params.shifting == Shifting::Sun2017 && self.last_dt > 0.0 {
            shift_particles(
                &self.kernel,
                &self.params,
                &mut self.particles,
                &self.cells,
                self.last_dt,
                &mut self.shift,
            );
            self.sort_with(with_saved);
        }
        if self.shepard_due() {
            let which = match self.params.walls {
                WallModel::ModifiedDynamic => WallsFilter::KeepNearWalls,
                _ => WallsFilter::All,
            };
            shepard_filter(&self.kernel, &mut self.particles, &self.cells, which);
            update_pressure(&mut self.particles, &self.params);
        }
    }

    /// Whether the Shepard filter runs before the next step: every `shepard_interval` steps,
    /// with dual criteria every `shepard_interval` acoustic sub-steps (an advective step ends
    /// where their count reaches a multiple of it).
    fn shepard_due(&self) -> bool {
        let n = Stepper::acoustic_steps(self);
        self.params.shepard_interval > 0
            && n > 0
            && n.is_multiple_of(self.params.shepard_interval as u64)
    }

    /// With Verlet: whether the next step is an Euler step: the first, the first after a
    /// restore, the one after a Shepard filter (which filters the current density only: a
    /// central step would carry the unfiltered level before it on), and one every
    /// `euler_every` steps or sooner where the viscosity needs it
    /// ([`verlet1967::cycle_length`], at the last Verlet step's Δt).
    fn next_is_euler(&self, euler_every: u32) -> bool {
        match self.since_euler {
            None => true,
            Some(k) => {
                k >= verlet1967::cycle_length(&self.params, self.sub_dt, euler_every)
                    || self.shepard_due()
            }
        }
    }

    /// One force evaluation of the prepared state at `t` (walls set, loads on the floating
    /// bodies taken) and the step it allows: (the bodies' accelerations, Δt). With `held`
    /// the held post terms are added ([`dual::add_held`]).
    fn evaluate_at(
        &mut self,
        motion: &dyn BodyMotion,
        t: f64,
        parts: Parts,
        held: bool,
    ) -> (Vec<[f64; 3]>, f64) {
        self.set_walls(motion, t);
        self.evaluate(parts);
        if held {
            dual::add_held(&self.particles, &mut self.rates);
        }
        self.force_evaluations += 1;
        let a = self.body_accelerations(motion, t);
        let dt = time_step(&self.params, &self.particles, &self.rates)
            .min(self.body_dt_limit(motion, &a));
        (a, dt)
    }

    /// One predictor–corrector step ([`crate::monaghan1989`], eq. 22–24).
    fn step_predictor_corrector(&mut self, motion: &dyn BodyMotion) -> f64 {
        // the saved state is stale here: it is overwritten below
        self.prepare(false);
        let t = self.time;
        let (a_n, dt) = self.evaluate_at(motion, t, Parts::All, false);
        save_state(&mut self.particles);
        let saved = std::mem::take(&mut self.rigid);
        self.rigid = advance_bodies(&saved, &a_n, dt, Stage::Predictor);
        advance(
            &mut self.particles,
            &self.rates,
            &self.params,
            dt,
            Stage::Predictor,
            &Poses::new(motion, t + 0.5 * dt, &self.params.floating, &self.rigid),
        );
        self.sort();
        self.set_walls(motion, t + 0.5 * dt);
        self.evaluate(Parts::All);
        self.force_evaluations += 1;
        let a_half = self.body_accelerations(motion, t + 0.5 * dt);
        self.rigid = advance_bodies(&saved, &a_half, dt, Stage::CorrectorFinal);
        advance(
            &mut self.particles,
            &self.rates,
            &self.params,
            dt,
            Stage::CorrectorFinal,
            &Poses::new(motion, t + dt, &self.params.floating, &self.rigid),
        );
        self.finish_step(t, dt)
    }

    /// One Verlet step ([`crate::verlet1967`]): an Euler step where `next_is_euler` says so,
    /// a central one otherwise.
    fn step_verlet(&mut self, motion: &dyn BodyMotion, euler_every: u32) -> f64 {
        let central = !self.next_is_euler(euler_every);
        // the level before the step is needed by a central step only
        self.prepare(central);
        let t = self.time;
        let (a_n, dt) = self.evaluate_at(motion, t, Parts::All, false);
        self.verlet_advance(motion, t, dt, &a_n, central);
        self.finish_step(t, dt)
    }

    /// Advances the particles and the floating bodies (accelerations `a_n`) by one Verlet step
    /// of Δt = `dt` from `t` with the current rates: a central step if `central`, an Euler
    /// step otherwise.
    fn verlet_advance(
        &mut self,
        motion: &dyn BodyMotion,
        t: f64,
        dt: f64,
        a_n: &[[f64; 3]],
        central: bool,
    ) {
        let step = if central {
            VerletStep::Central {
                span: self.sub_dt + dt,
            }
        } else {
            VerletStep::Euler
        };
        let next: Vec<RigidState> = (self.rigid.iter().zip(&self.rigid_prev).zip(a_n))
            .map(|((s, p), &a)| verlet1967::advance_body(s, p, a, dt, step))
            .collect();
        self.rigid_prev = std::mem::replace(&mut self.rigid, next);
        verlet1967::advance(
            &mut self.particles,
            &self.rates,
            &self.params,
            dt,
            step,
            &Poses::new(motion, t + dt, &self.params.floating, &self.rigid),
        );
        self.since_euler = Some(if central {
            self.since_euler.map_or(1, |k| k + 1)
        } else {
            1
        });
        self.sub_dt = dt;
    }

    /// One advective step of dual-criteria time stepping ([`crate::zhang_hu_adams2020`]):
    /// the advective work (sort, shifting, Shepard filter, the post terms held), then Verlet
    /// acoustic sub-steps, each sorted and evaluated without the post terms, until the
    /// advective step is covered.
    fn step_dual(&mut self, motion: &dyn BodyMotion, euler_every: u32, advective_cfl: f64) -> f64 {
        let mut central = !self.next_is_euler(euler_every);
        // the saved arrays hold the level before the step and the held post terms
        self.prepare(true);
        let held = has_post_terms(&self.params);
        self.post.dt_limit = f64::INFINITY;
        if held {
            compute_rates(
                &self.kernel,
                &self.params,
                &self.particles,
                &self.cells,
                &mut self.post,
                &mut self.work,
                Parts::PostTerms,
            );
            dual::hold(&mut self.particles, &self.post);
        }
        let t0 = self.time;
        let (mut t, mut span) = (t0, None);
        loop {
            if span.is_some() {
                self.sort_with(true);
            }
            let (a_n, dt_ac) = self.evaluate_at(motion, t, Parts::PairTerms, held);
            let span = *span.get_or_insert_with(|| {
                let dt_ad = dual::advective_dt(
                    &self.params,
                    &self.particles,
                    &self.rates,
                    self.post.dt_limit,
                    advective_cfl,
                );
                dual::Span::new(t0, dt_ad, dt_ac, self.horizon)
            });
            let (dt, last) = span.substep(t - t0, dt_ac);
            self.verlet_advance(motion, t, dt, &a_n, central);
            t += dt;
            // the step also ends where the Shepard filter falls due, so that the filter keeps
            // its interval in sub-steps
            if last || self.shepard_due() {
                return self.finish_step(t0, t - t0);
            }
            // within the step only a viscous fluid's cycle forces an Euler step
            central = self
                .since_euler
                .is_some_and(|k| k < verlet1967::cycle_length(&self.params, self.sub_dt, u32::MAX));
        }
    }

    /// Counts a step of Δt = `dt` from `t`; returns Δt.
    fn finish_step(&mut self, t: f64, dt: f64) -> f64 {
        self.time = t + dt;
        self.steps += 1;
        self.last_dt = dt;
        dt
    }

    /// Whether the next step depends on nothing but the state a checkpoint keeps
    /// ([`crate::StepperState`]): always with the predictor–corrector; with Verlet when the
    /// next step is an Euler step, and with dual criteria when the next advective step's first
    /// sub-step is.
    pub fn resumable(&self) -> bool {
        match self.params.integrator {
            Integrator::PredictorCorrector => true,
            Integrator::Verlet { euler_every } => self.next_is_euler(euler_every),
            Integrator::DualCriteria { euler_every, .. } => self.next_is_euler(euler_every),
        }
    }

    /// Sets the run's next output time, which a dual-criteria step does not pass
    /// ([`crate::zhang_hu_adams2020`]); the other integrators' steps are not changed by it.
    pub fn set_horizon(&mut self, t: f64) {
        self.horizon = t;
    }

    /// Forgets the level before the current one (a restored state has none): the next Verlet
    /// step is an Euler step.
    pub(crate) fn forget_level(&mut self) {
        self.since_euler = None;
    }
}

impl<K: Kernel> Solver<K> {
    /// The floating bodies with their states after the last step and their loads at the
    /// last force evaluation.
    pub fn floating(&self) -> Vec<FloatingRecord> {
        (self
            .params
            .floating
            .iter()
            .zip(&self.rigid)
            .zip(&self.loads))
        .map(|((&body, &state), &load)| FloatingRecord { body, state, load })
        .collect()
    }

    /// Sets the floating bodies' states and last loads (a checkpoint's); one of each per
    /// body.
    pub fn set_rigid_states(&mut self, states: Vec<RigidState>, loads: Vec<BodyLoad>) {
        let n = self.params.floating.len();
        assert!(
            states.len() == n && loads.len() == n,
            "one state and one load per floating body"
        );
        self.rigid = states;
        self.loads = loads;
    }

    /// The loads on the floating bodies in the current (just evaluated) state at `t` and
    /// their accelerations (kept in `self.loads`).
    fn body_accelerations(&mut self, motion: &dyn BodyMotion, t: f64) -> Vec<[f64; 3]> {
        if self.params.floating.is_empty() {
            return Vec::new();
        }
        let fluid = fluid_loads(
            &self.kernel,
            &self.params,
            &self.particles,
            &self.cells,
            &self.rigid,
        );
        let bodies = &self.params.floating;
        self.loads = (bodies.iter().zip(&self.rigid).zip(fluid))
            .map(|((b, s), fluid)| BodyLoad {
                fluid,
                external: motion.load(b, s, t),
            })
            .collect();
        (bodies.iter().zip(&self.loads))
            .map(|(b, l)| b.accelerations(l, self.params.gravity))
            .collect()
    }

    /// The fluid's load on every body (not the fixed walls) in the current state, as [F_x,
    /// F_z, moment about the origin] (N/m, N m/m) by body index: the reaction of its
    /// fluid–body pairs ([`reaction_loads`], the sum that moves a floating body), with the
    /// particles' positions and pressures after the last step (sorted into cell order first,
    /// which the next step does anyway: the run's course does not change). Empty for a case
    /// with no body.
    pub fn body_loads(&mut self) -> Vec<[f64; 3]> {
        if !self.has_bodies {
            return Vec::new();
        }
        self.sort();
        reaction_loads(
            &self.kernel,
            &self.params,
            &self.particles,
            &self.cells,
            &|body| body != FIXED_BODY,
        )
    }

    /// The smallest Δt limit of the floating bodies.
    fn body_dt_limit(&self, motion: &dyn BodyMotion, a: &[[f64; 3]]) -> f64 {
        (self.params.floating.iter().zip(a))
            .map(|(b, &a)| b.dt_limit(a, self.params.cfl, self.params.h, motion.stiffness(b.body)))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Each body's state after `stage` from its state at the start of the step.
fn advance_bodies(saved: &[RigidState], a: &[[f64; 3]], dt: f64, stage: Stage) -> Vec<RigidState> {
    (saved.iter().zip(a))
        .map(|(s, &a)| advance_body(s, a, dt, stage))
        .collect()
}

/// Sets every particle's pressure from its density (walls use phase 0's EOS).
pub fn update_pressure(ps: &mut Particles, params: &Params) {
    let eos: Vec<_> = params.phases.iter().map(|p| p.eos).collect();
    let Particles {
        p,
        rho,
        phase,
        kind,
        ..
    } = ps;
    p.par_iter_mut()
        .enumerate()
        .with_min_len(4096)
        .for_each(|(i, pi)| {
            let e = match kind[i] {
                Kind::Fluid => &eos[phase[i] as usize],
                Kind::Boundary => &eos[0],
            };
            *pi = e.pressure(rho[i]);
        });
}

/// Σ_i f(i) over `0..n` in fixed chunks of 1024 summed in order: the same bits for any number
/// of threads.
pub fn fixed_chunk_sum<F: Fn(usize) -> f64 + Sync>(n: usize, f: F) -> f64 {
    const CHUNK: usize = 1024;
    let parts: Vec<f64> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut s = 0.0;
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                s += f(i);
            }
            s
        })
        .collect();
    parts.iter().sum()
}
