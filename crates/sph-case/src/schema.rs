//! The case-file data model (RON). Every field is documented with units and default in
//! `docs/case-format.md`; the dotted names used by `--set` are the field paths below
//! (e.g. `fluid.dx`, `time.end`, `fluid.viscosity.alpha`, `fluid.blocks.0.x1`).

use serde::{Deserialize, Serialize};

mod fluid;
mod geometry;
mod output;

pub use fluid::*;
pub use geometry::*;
pub use output::*;

/// 0.92·√2: the paper's smoothing-length factor h = 0.92·√(Δx² + Δz²) for Δx = Δz (eq. 20).
pub const DEFAULT_H_FACTOR: f64 = 0.92 * std::f64::consts::SQRT_2;

/// A complete simulation case.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name, used for output files.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The numerical scheme; default `Paper2018`.
    #[serde(default)]
    pub scheme: Scheme,
    /// Gravity (gx, gz) in m/s²; default (0, −9.81).
    #[serde(default = "default_gravity")]
    pub gravity: (f64, f64),
    /// Fluid phases, particle spacing, kernel, EOS and viscosity, and the fluid blocks.
    pub fluid: Fluid,
    /// Walls and boundary model.
    pub geometry: Geometry,
    /// Time integration.
    pub time: Time,
    /// Output files and probes.
    #[serde(default)]
    pub output: Output,
    /// When fluid particles are taken out of a run, and how many a run may lose.
    #[serde(default)]
    pub exclusion: Exclusion,
}

/// Excluded particles: a fluid particle that leaves the domain (the walls' box widened by the
/// wall layers, below and at the sides) or whose density leaves the band 0.7–1.3 ρ0 is taken
/// out of the computation and listed in `excluded.csv`; more than `max_share` of the fluid
/// particles excluded stops the run (exit status 3).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Exclusion {
    /// The share of the fluid particles (0 to 1) a run may exclude; default 0.01. More
    /// stops it.
    #[serde(default = "default_max_excluded_share")]
    pub max_share: f64,
}

/// The default [`Exclusion::max_share`]: 1 %.
pub const DEFAULT_MAX_EXCLUDED_SHARE: f64 = 0.01;

fn default_max_excluded_share() -> f64 {
    DEFAULT_MAX_EXCLUDED_SHARE
}

impl Default for Exclusion {
    fn default() -> Self {
        Exclusion {
            max_share: DEFAULT_MAX_EXCLUDED_SHARE,
        }
    }
}

/// The numerical scheme: which of the solver's corrections of the seed paper's model run.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
pub enum Scheme {
    /// The seed paper's model exactly, with the options the case file states (its
    /// reproduction: the validation snapshots of this scheme do not change).
    #[default]
    Paper2018,
    /// δ⁺-SPH (Sun et al. 2017): the case's settings plus particle shifting once per step
    /// (`sph-physics/src/sun2017.rs`), the tensile control of Sun et al. (2018), where the
    /// case sets no density diffusion δ-SPH with the hydrostatic correction of Fourtakas et
    /// al. (2019) at the case's δ, modified dynamic walls (English et al. 2021) where the case
    /// has dynamic ones, and no background pressure.
    DeltaPlusSph,
}

/// Time integration (predictor–corrector, eq. 22–24, or Verlet; variable Δt, model.md §2).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// End time (s), > 0.
    pub end: f64,
    /// Courant number C; default 0.2.
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Largest time step allowed (s); default none.
    #[serde(default)]
    pub dt_max: Option<f64>,
    /// The time integration; default `PredictorCorrector`.
    #[serde(default)]
    pub integrator: Integrator,
}

/// The time integration scheme.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Integrator {
    /// The seed paper's predictor–corrector (model.md eq. 22–24): two force evaluations per
    /// step.
    #[default]
    PredictorCorrector,
    /// Verlet (1967) as DualSPHysics applies it (Crespo et al. 2015): one force evaluation per
    /// step, central differences over two steps and an Euler step every `euler_every` steps
    /// (`sph-physics/src/verlet1967.rs`).
    Verlet {
        /// Steps between Euler steps, 1 to 1000; default 40.
        #[serde(default = "default_euler_every")]
        euler_every: u32,
    },
    /// Dual-criteria time stepping (Zhang, Hu & Adams 2020): advective steps set by the flow's
    /// speed, each made of Verlet acoustic sub-steps at `time.cfl`; shifting, the Shepard
    /// filter and surface tension once per advective step
    /// (`sph-physics/src/zhang_hu_adams2020.rs`).
    DualCriteria {
        /// Acoustic sub-steps between Euler steps, 1 to 1000; default 40.
        #[serde(default = "default_euler_every")]
        euler_every: u32,
        /// The advective step's Courant number, in (0, 1]; default 0.25.
        #[serde(default = "default_advective_cfl")]
        advective_cfl: f64,
    },
}

/// DualSPHysics's default number of steps between Verlet's Euler steps.
pub const DEFAULT_EULER_EVERY: u32 = 40;

fn default_euler_every() -> u32 {
    DEFAULT_EULER_EVERY
}

/// Zhang, Hu & Adams's advective Courant number, the dual-criteria default.
pub const DEFAULT_ADVECTIVE_CFL: f64 = 0.25;

fn default_advective_cfl() -> f64 {
    DEFAULT_ADVECTIVE_CFL
}

impl Integrator {
    /// Force evaluations per step.
    pub fn evaluations_per_step(self) -> u32 {
        match self {
            Integrator::PredictorCorrector => 2,
            Integrator::Verlet { .. } => 1,
            // one a sub-step: the estimate's steps are acoustic ones
            Integrator::DualCriteria { .. } => 1,
        }
    }

    /// Its name in tables and on a command's first line.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::PredictorCorrector => "predictor-corrector",
            Integrator::Verlet { .. } => "Verlet",
            Integrator::DualCriteria { .. } => "dual-criteria",
        }
    }

    /// The override (`sph run --set FIELD=VALUE`) that selects it, in the case format's own
    /// syntax (the value is serialised, not spelled out).
    pub fn set(self) -> String {
        let value = ron::ser::to_string(&self).expect("a unit or one-field variant serialises");
        format!("time.integrator={value}")
    }

    /// One line for `sph check`.
    pub fn describe(self) -> String {
        match self {
            Integrator::PredictorCorrector => {
                format!("{}, 2 force evaluations a step", self.name())
            }
            Integrator::Verlet { euler_every } => format!(
                "{}, 1 force evaluation a step, an Euler step every {euler_every}",
                self.name()
            ),
            Integrator::DualCriteria {
                euler_every,
                advective_cfl,
            } => format!(
                "{}, advective steps at C_ad = {advective_cfl} of Verlet sub-steps \
                 (1 force evaluation each, an Euler step every {euler_every} or more)",
                self.name()
            ),
        }
    }
}

fn default_gravity() -> (f64, f64) {
    (0.0, -9.81)
}
fn default_cfl() -> f64 {
    0.2
}

/// Constructors for building a case in code (an embedding program, a test) with every optional
/// field at the default a case file gets when it leaves the field out.
impl Case {
    /// A case named `name` with gravity (0, −9.81) m/s² and the default outputs.
    pub fn new(name: impl Into<String>, fluid: Fluid, geometry: Geometry, time: Time) -> Self {
        Case {
            name: name.into(),
            description: String::new(),
            scheme: Scheme::default(),
            gravity: default_gravity(),
            fluid,
            geometry,
            time,
            output: Output::default(),
            exclusion: Exclusion::default(),
        }
    }
}

impl Time {
    /// Run to `end` (s) at the default Courant number 0.2.
    pub fn new(end: f64) -> Self {
        Time {
            end,
            cfl: default_cfl(),
            dt_max: None,
            integrator: Integrator::default(),
        }
    }
}
