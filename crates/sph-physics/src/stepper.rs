//! [`Stepper`]: what a run loop needs of a solver, so that another backend (another kernel
//! set-up, a GPU port, a test double) can drive the same loop: advance one step under a
//! prescribed body motion, and read the state, the time, the step count and the last Δt.
//!
//! [`Solver`] implements it by delegating to its own methods and fields. A run loop written
//! against `S: Stepper` (or `&mut dyn Stepper`) samples between steps only, on
//! [`Stepper::particles`] after the final stage (24).

use crate::body_motion::BodyMotion;
use crate::monaghan2003::{BodyLoad, FloatingRecord, RigidState};
use crate::particles::Particles;
use crate::solver::Solver;
use sph_kernels::Kernel;

/// One time-stepping backend.
pub trait Stepper {
    /// Advances one step with boundary bodies moved by `motion`; returns Δt (s).
    fn step(&mut self, motion: &dyn BodyMotion) -> f64;
    /// The particles after the last completed step (in the backend's own order; use `id`).
    fn particles(&self) -> &Particles;
    /// Simulated time (s).
    fn time(&self) -> f64;
    /// Completed steps.
    fn steps(&self) -> u64;
    /// Completed time steps of the sound-speed criterion: [`Stepper::steps`] by default; the
    /// acoustic sub-steps of dual-criteria time stepping ([`crate::zhang_hu_adams2020`]), whose
    /// [`Stepper::step`] is an advective step.
    fn acoustic_steps(&self) -> u64 {
        self.steps()
    }
    /// The last Δt (s); 0 before the first step.
    fn last_dt(&self) -> f64;
    /// Force evaluations so far.
    fn force_evaluations(&self) -> u64;
    /// Heap bytes per particle the backend holds (for the run's summary).
    fn bytes_per_particle(&self) -> f64;
    /// The run's next output time (s): a backend whose steps can be long against the output
    /// intervals (dual-criteria time stepping) does not step past it; ignored by default.
    fn set_horizon(&mut self, _t: f64) {}
    /// Takes up a saved state (a checkpoint's), replacing the particles and the counters.
    fn restore(&mut self, state: StepperState);
    /// Takes the particles at the positions `keep` marks false (in the order of
    /// [`Stepper::particles`]) out of the computation for good, between steps
    /// ([`Particles::retain`]).
    fn retain(&mut self, keep: &[bool]);
    /// Whether the next step depends on nothing but what [`StepperState`] holds, so that a
    /// checkpoint taken now restarts bit for bit (a multistep integrator between its
    /// restarts is not); true by default.
    fn resumable(&self) -> bool {
        true
    }
    /// The floating bodies ([`crate::monaghan2003`]): their states after the last step and
    /// their loads at the last force evaluation; none by default.
    fn floating(&self) -> Vec<FloatingRecord> {
        Vec::new()
    }
    /// The fluid's load on every body in the current state, as [F_x, F_z, moment about the
    /// origin] by body index ([`Solver::body_loads`]); none by default.
    fn body_loads(&mut self) -> Vec<[f64; 3]> {
        Vec::new()
    }
}

/// The state a checkpoint keeps of a [`Stepper`]: everything the next step depends on.
#[derive(Clone, Debug)]
pub struct StepperState {
    /// The particles (in any order: the next step sorts them by cell and id).
    pub particles: Particles,
    /// Simulated time (s).
    pub time: f64,
    /// Completed steps.
    pub steps: u64,
    /// Force evaluations so far.
    pub force_evaluations: u64,
    /// The last Δt (s).
    pub last_dt: f64,
    /// The floating bodies' states, one per floating body of the case.
    pub rigid: Vec<RigidState>,
    /// Their loads at the last force evaluation (reported at the next sample).
    pub loads: Vec<BodyLoad>,
}

impl<T: Stepper + ?Sized> Stepper for Box<T> {
    fn step(&mut self, motion: &dyn BodyMotion) -> f64 {
        (**self).step(motion)
    }
    fn particles(&self) -> &Particles {
        (**self).particles()
    }
    fn time(&self) -> f64 {
        (**self).time()
    }
    fn steps(&self) -> u64 {
        (**self).steps()
    }
    fn acoustic_steps(&self) -> u64 {
        (**self).acoustic_steps()
    }
    fn last_dt(&self) -> f64 {
        (**self).last_dt()
    }
    fn force_evaluations(&self) -> u64 {
        (**self).force_evaluations()
    }
    fn bytes_per_particle(&self) -> f64 {
        (**self).bytes_per_particle()
    }
    fn set_horizon(&mut self, t: f64) {
        (**self).set_horizon(t)
    }
    fn restore(&mut self, state: StepperState) {
        (**self).restore(state)
    }
    fn retain(&mut self, keep: &[bool]) {
        (**self).retain(keep)
    }
    fn resumable(&self) -> bool {
        (**self).resumable()
    }
    fn floating(&self) -> Vec<FloatingRecord> {
        (**self).floating()
    }
    fn body_loads(&mut self) -> Vec<[f64; 3]> {
        (**self).body_loads()
    }
}

impl<K: Kernel> Stepper for Solver<K> {
    fn step(&mut self, motion: &dyn BodyMotion) -> f64 {
        Solver::step(self, motion)
    }

    fn particles(&self) -> &Particles {
        &self.particles
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn steps(&self) -> u64 {
        self.steps
    }

    fn acoustic_steps(&self) -> u64 {
        match self.params.integrator {
            // one force evaluation a sub-step
            crate::Integrator::DualCriteria { .. } => self.force_evaluations,
            _ => self.steps,
        }
    }

    fn last_dt(&self) -> f64 {
        self.last_dt
    }

    fn force_evaluations(&self) -> u64 {
        self.force_evaluations
    }

    fn bytes_per_particle(&self) -> f64 {
        Solver::bytes_per_particle(self)
    }

    fn set_horizon(&mut self, t: f64) {
        Solver::set_horizon(self, t)
    }

    fn restore(&mut self, s: StepperState) {
        self.particles = s.particles;
        self.time = s.time;
        self.steps = s.steps;
        self.force_evaluations = s.force_evaluations;
        self.last_dt = s.last_dt;
        self.set_rigid_states(s.rigid, s.loads);
        self.forget_level();
    }

    fn resumable(&self) -> bool {
        Solver::resumable(self)
    }

    fn retain(&mut self, keep: &[bool]) {
        self.particles.retain(keep);
    }

    fn floating(&self) -> Vec<FloatingRecord> {
        Solver::floating(self)
    }

    fn body_loads(&mut self) -> Vec<[f64; 3]> {
        Solver::body_loads(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::{fluid, params, phase, solver};
    use crate::{NoBodies, ViscosityKind};

    /// A run loop written against the trait only.
    fn run_until(s: &mut dyn Stepper, t_end: f64) -> u64 {
        while s.time() < t_end {
            s.step(&NoBodies);
        }
        s.steps()
    }

    #[test]
    fn a_solver_drives_a_generic_run_loop() {
        let mut ps = Particles::default();
        ps.push(fluid(0.0, 0.0, (0.1, 0.0), 1000.0, 0));
        ps.push(fluid(0.011, 0.0, (-0.1, 0.0), 1000.0, 0));
        let p = params(
            vec![phase(1000.0, 20.0, 1e-3, 0.0)],
            ViscosityKind::Artificial { alpha: 0.1 },
        );
        let mut s = solver(ps, p);
        let n = run_until(&mut s, 1e-3);
        assert!(n > 0 && s.time >= 1e-3 && Stepper::last_dt(&s) > 0.0);
        assert_eq!(n, s.steps);
        assert_eq!(Stepper::particles(&s).len(), 2);
        // one taken out: the other runs on alone
        let gone = Stepper::particles(&s).id[0];
        Stepper::retain(&mut s, &[false, true]);
        run_until(&mut s, 2e-3);
        assert_eq!(Stepper::particles(&s).len(), 1);
        assert_ne!(Stepper::particles(&s).id[0], gone);
        assert!(s.time >= 2e-3);
    }
}
