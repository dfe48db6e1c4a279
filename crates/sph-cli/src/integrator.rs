//! The time integrator as a command-line choice (`sph study --integrator`, `cargo xtask bench
//! --integrators`): one `--set` of the case field `time.integrator` each.

/// A time integrator a command runs its cases with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IntegratorArg {
    /// Verlet with the case format's default Euler step every
    /// [`sph_case::DEFAULT_EULER_EVERY`] steps (one force evaluation a step).
    Verlet,
    /// The paper's predictor–corrector (two force evaluations a step).
    PredictorCorrector,
}

impl IntegratorArg {
    /// The `--set FIELD=VALUE` (`sph run --set`) that selects it.
    pub fn set(self) -> String {
        match self {
            IntegratorArg::Verlet => format!(
                "time.integrator=Verlet(euler_every: {})",
                sph_case::DEFAULT_EULER_EVERY
            ),
            IntegratorArg::PredictorCorrector => "time.integrator=PredictorCorrector".into(),
        }
    }

    /// Its name in tables and on a study's first line.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorArg::Verlet => "Verlet",
            IntegratorArg::PredictorCorrector => "predictor-corrector",
        }
    }
}
