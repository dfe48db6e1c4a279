//! The time integrator as a command-line choice (`sph study --integrator`, `cargo xtask bench
//! --integrators`): one value of the case field `time.integrator` each (its name and its
//! `--set` are [`sph_case::Integrator`]'s).

/// A time integrator a command runs its cases with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IntegratorArg {
    /// Verlet with the case format's default Euler step every
    /// [`sph_case::DEFAULT_EULER_EVERY`] steps (one force evaluation a step).
    Verlet,
    /// The paper's predictor–corrector (two force evaluations a step).
    PredictorCorrector,
    /// Dual-criteria time stepping: advective steps at the case format's default Courant
    /// number of Verlet acoustic sub-steps (one force evaluation each).
    DualCriteria,
}

impl IntegratorArg {
    /// The case field's value it stands for.
    pub fn integrator(self) -> sph_case::Integrator {
        match self {
            IntegratorArg::Verlet => sph_case::Integrator::Verlet {
                euler_every: sph_case::DEFAULT_EULER_EVERY,
            },
            IntegratorArg::PredictorCorrector => sph_case::Integrator::PredictorCorrector,
            IntegratorArg::DualCriteria => sph_case::Integrator::DualCriteria {
                euler_every: sph_case::DEFAULT_EULER_EVERY,
                advective_cfl: sph_case::DEFAULT_ADVECTIVE_CFL,
            },
        }
    }
}
