//! The same case on 1, 2 and 3 threads gives the same bits: every VTU frame, `diagnostics.csv`,
//! `probes.csv`, `energy.csv`, `particles.pvd`, and the particle state at every diagnostics sample.

use boomsph_tests::{
    assert_same_outputs, dry_probe, state_bits, tiny_dam_break, wet_probe, Scratch,
};
use sph_case::Case;
use sph_sim::{run, RunOptions, RunReport};
use std::path::Path;

/// Runs `case` on `threads` threads into `out`; returns the report and the particle state
/// (bits) at every diagnostics sample, with its step number.
fn run_on(case: &Case, threads: usize, out: &Path) -> (RunReport, Vec<(u64, Vec<u64>)>) {
    let mut opts = RunOptions::new(out);
    opts.threads = Some(threads);
    let mut states = Vec::new();
    let report = run(case, &opts, &mut |s| {
        states.push((s.step, state_bits(s.particles)))
    })
    .unwrap_or_else(|e| panic!("run on {threads} threads: {e:#}"));
    (report, states)
}

#[test]
fn one_two_and_three_threads_give_identical_outputs() {
    let mut case = tiny_dam_break(&[]);
    case.output.probes.push(wet_probe());
    case.output.probes.push(dry_probe());
    let dir = Scratch::new("determinism-threads");

    let (r1, s1) = run_on(&case, 1, &dir.join("t1"));
    // the case must be doing something worth comparing
    assert!(r1.summary.steps > 100, "steps = {}", r1.summary.steps);
    assert_eq!(r1.diagnostics.rows().len(), 31, "diagnostics samples");
    let ke = r1.diagnostics.column("kinetic_energy").unwrap();
    assert!(
        *ke.last().unwrap() > 0.0,
        "the column should be collapsing: kinetic energy {ke:?}"
    );
    let wet = r1.probes.column("column_p").unwrap();
    let dry = r1.probes.column("corner_p").unwrap();
    assert!(wet.iter().all(|p| p.is_finite()), "wet probe: {wet:?}");
    assert!(dry.iter().all(|p| p.is_nan()), "dry probe: {dry:?}");

    for threads in [2, 3] {
        let out = dir.join(format!("t{threads}"));
        let (r, s) = run_on(&case, threads, &out);
        assert_eq!(r.summary.threads, threads);
        assert_eq!(
            (r.summary.steps, r.summary.force_evaluations),
            (r1.summary.steps, r1.summary.force_evaluations),
            "steps and force evaluations on 1 and {threads} threads"
        );
        assert_eq!(s.len(), s1.len(), "number of samples");
        if let Some(k) = (0..s1.len()).find(|&k| s[k] != s1[k]) {
            let n = s1[k].1.len() / 7;
            let fields = ["x", "z", "vx", "vz", "rho", "p", "id"];
            let i = (0..s1[k].1.len())
                .find(|&i| s[k].1[i] != s1[k].1[i])
                .unwrap_or(0);
            panic!(
                "the particle state on {threads} threads first differs from 1 thread at \
                 diagnostics sample {k} (step {} vs {}): `{}` of the particle at sorted index {} \
                 ({:e} vs {:e})",
                s1[k].0,
                s[k].0,
                fields[(i / n).min(6)],
                i % n,
                f64::from_bits(s1[k].1[i]),
                f64::from_bits(s[k].1[i]),
            );
        }
        let files = assert_same_outputs(
            &dir.join("t1"),
            &out,
            &format!("1 thread vs {threads} threads"),
        );
        // diagnostics, probes, excluded, energy (its noise too), the PVD file and 7 VTU frames
        assert_eq!(files, 5 + 7, "7 VTU frames expected");
    }
}

/// A backend behind the `Stepper` trait (here the solver itself, wrapped and boxed) drives the
/// same run loop to the same bits and the same output files as the built-in solver.
#[test]
fn a_stepper_behind_the_trait_gives_the_built_in_bits() {
    use sph_physics::{BodyMotion, Particles, Stepper, StepperState};
    use sph_sim::{run_with_stepper, NoProgress};

    /// A backend the run loop knows only through the trait (the built-in solver, taken
    /// behind the trait from `sph-sim`, so that this test does not compile the pair loops
    /// again).
    struct Wrapped(Box<dyn Stepper + Send>);
    impl Stepper for Wrapped {
        fn step(&mut self, motion: &dyn BodyMotion) -> f64 {
            self.0.step(motion)
        }
        fn particles(&self) -> &Particles {
            self.0.particles()
        }
        fn time(&self) -> f64 {
            self.0.time()
        }
        fn steps(&self) -> u64 {
            self.0.steps()
        }
        fn last_dt(&self) -> f64 {
            self.0.last_dt()
        }
        fn force_evaluations(&self) -> u64 {
            self.0.force_evaluations()
        }
        fn bytes_per_particle(&self) -> f64 {
            self.0.bytes_per_particle()
        }
        fn restore(&mut self, s: StepperState) {
            self.0.restore(s)
        }
        fn retain(&mut self, keep: &[bool]) {
            self.0.retain(keep)
        }
        fn floating(&self) -> Vec<sph_physics::FloatingRecord> {
            self.0.floating()
        }
    }

    let case = tiny_dam_break(&[]);
    let dir = Scratch::new("determinism-stepper");
    let (r1, s1) = run_on(&case, 1, &dir.join("solver"));
    let mut opts = RunOptions::new(dir.join("stepper"));
    opts.threads = Some(1);
    let mut states = Vec::new();
    let mut counted = 0;
    let r2 = run_with_stepper(
        &case,
        &opts,
        |b| {
            let s = Wrapped(b.solver(case.fluid.kernel));
            Box::new(s) as Box<dyn Stepper + Send>
        },
        &mut |s| {
            counted = s.step;
            states.push((s.step, state_bits(s.particles)))
        },
        &mut NoProgress,
    )
    .unwrap();
    assert_eq!(r2.summary.steps, r1.summary.steps);
    assert_eq!(counted, r1.summary.steps, "the observer saw the last step");
    assert!(
        states == s1,
        "the states through the trait differ from the solver's"
    );
    assert_same_outputs(
        &dir.join("solver"),
        &dir.join("stepper"),
        "solver vs stepper",
    );
}
