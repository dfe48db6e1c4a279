//! Run-time parameters of the solver, built once from a case.

use crate::tait::Tait;

/// One fluid phase: its equation of state and viscosity.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseParams {
    /// Name.
    pub name: String,
    /// Equation of state (eq. 19).
    pub eos: Tait,
    /// Dynamic viscosity μ (Pa·s).
    pub mu: f64,
}

/// Viscosity model of the momentum equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ViscosityKind {
    /// Monaghan (1992) artificial viscosity with coefficient α.
    Artificial {
        /// α.
        alpha: f64,
    },
    /// Laminar viscosity of eq. (7) with the phases' μ.
    Laminar,
}

/// How walls act on the fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallModel {
    /// Dynamic boundary particles: pressure from continuity + EOS, as fluid pairs.
    Dynamic,
    /// Modified dynamic boundary particles (English et al. 2021, [`crate::english2021`]):
    /// pressure extrapolated from the fluid at each particle's ghost node.
    ModifiedDynamic,
    /// Monaghan & Kos (1999) repulsive force from one layer of wall particles.
    Repulsive {
        /// Still-water level z (m), for the force's depth factor.
        still_water_level: f64,
        /// Still-water depth h0 (m).
        depth: f64,
    },
}

/// Density diffusion between fluid particles of the same phase (δ-SPH), a case option.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DensityDiffusion {
    /// None (the paper's model).
    None,
    /// Molteni & Colagrossi (2009) with coefficient δ.
    MolteniColagrossi {
        /// δ (dimensionless, typically 0.1).
        delta: f64,
    },
    /// Molteni & Colagrossi with the hydrostatic correction of Fourtakas et al. (2019).
    Fourtakas {
        /// δ (dimensionless, typically 0.1).
        delta: f64,
    },
}

/// Particle shifting once per step, a case option (through the case's scheme).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shifting {
    /// None (the paper's model).
    #[default]
    Off,
    /// The δ⁺-SPH shifting of Sun et al. (2017) ([`crate::sun2017`]).
    Sun2017,
}

/// The form of the pressure part of the bracket of eq. (6), chosen per particle (a case option
/// through `fluid.pressure_gradient` and the case's scheme).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PressureForm {
    /// m_j (P_i + P_j)/(ρ_i ρ_j) everywhere (eq. 6, the paper's): conserves momentum, carries
    /// an error proportional to the absolute pressure on a disordered particle set.
    #[default]
    Symmetric,
    /// The tensile instability control of [`crate::sun2018`]: the difference form where a
    /// particle's pressure is negative and it is not at the free surface.
    TensileControl,
    /// The difference form m_j (P_j − P_i)/(ρ_i ρ_j) at every particle not at the free
    /// surface, whatever its pressure ([`crate::negi_ramachandran2021`]): no error from the
    /// absolute pressure, momentum not conserved to round-off.
    Difference,
}

/// The time integration, a case option (`time.integrator`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Integrator {
    /// The predictor–corrector of [`crate::monaghan1989`] (model.md eq. 22–24): two force
    /// evaluations per step (the paper's).
    #[default]
    PredictorCorrector,
    /// The Verlet scheme of [`crate::verlet1967`]: one force evaluation per step, an Euler
    /// step every `euler_every` steps.
    Verlet {
        /// Steps between Euler steps (≥ 1; DualSPHysics's default 40).
        euler_every: u32,
    },
    /// Dual-criteria time stepping ([`crate::zhang_hu_adams2020`]): advective steps set by
    /// the flow's speed, each made of Verlet acoustic sub-steps set by the sound speed.
    DualCriteria {
        /// Acoustic sub-steps between Verlet's Euler steps (≥ 1), as `Verlet`'s.
        euler_every: u32,
        /// The advective step's Courant number C_ad in (0, 1] (Zhang et al.'s 0.25).
        advective_cfl: f64,
    },
}

impl Integrator {
    /// The per-particle f64 arrays it saves at each step ([`crate::Particles`]' saved
    /// state): the predictor–corrector x, z, u_x, u_z and ρ at the start of the step, Verlet
    /// u_x, u_z and ρ of the step before.
    pub fn saved_arrays(&self) -> usize {
        match self {
            Integrator::PredictorCorrector => 5,
            Integrator::Verlet { .. } => 3,
            // and the advective terms held over the advective step (a_x, a_z)
            Integrator::DualCriteria { .. } => 5,
        }
    }
}

/// Everything the force loop and the integrator need besides the particles.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Initial particle spacing Δx (m).
    pub dx: f64,
    /// Smoothing length h (m).
    pub h: f64,
    /// Gravity (gx, gz) (m/s²).
    pub gravity: (f64, f64),
    /// Phases; index 0 is the reference (wall) phase.
    pub phases: Vec<PhaseParams>,
    /// Viscosity model.
    pub viscosity: ViscosityKind,
    /// Wall model.
    pub walls: WallModel,
    /// Courant number C.
    pub cfl: f64,
    /// Time integration.
    pub integrator: Integrator,
    /// Largest Δt (s).
    pub dt_max: f64,
    /// Shepard filter every N steps (0: off).
    pub shepard_interval: u32,
    /// Density diffusion.
    pub density_diffusion: DensityDiffusion,
    /// Surface-tension coefficient σ (N/m) between phase 0 and the other phases (Morris 2000),
    /// if any.
    pub surface_tension: Option<f64>,
    /// Damping zones (sponge layers) acting on the fluid velocity; none by default.
    pub damping: Vec<crate::altomare2017::DampingZone>,
    /// Particle shifting.
    pub shifting: Shifting,
    /// The form of the pressure gradient of eq. (6) ([`PressureForm`]). The two forms other
    /// than the symmetric one read the free-surface flags the shifting sets: with shifting
    /// off, every particle counts as interior.
    pub pressure_form: PressureForm,
    /// Whether the artificial viscosity acts between fluid and no-slip wall particles (the
    /// paper's dynamic boundary particles are fluid pairs in every term). Without it the
    /// artificial viscosity is a fluid–fluid term only, and a wall's tangential condition is
    /// the laminar viscosity's where the case has one (free slip under the artificial
    /// viscosity): its wall friction ∝ α c0 u does not shrink with h (docs/validation.md).
    pub artificial_viscosity_at_walls: bool,
    /// Floating bodies ([`crate::monaghan2003`]): their boundary particles move with the
    /// body the fluid moves; none by default.
    pub floating: Vec<crate::monaghan2003::FloatingBody>,
}

impl Params {
    /// η² = 0.01 h², the singularity guard of the viscous terms.
    pub fn eta2(&self) -> f64 {
        0.01 * self.h * self.h
    }

    /// Smallest reference density over the phases (kg/m³).
    pub fn rho0_min(&self) -> f64 {
        self.phases
            .iter()
            .map(|p| p.eos.rho0)
            .fold(f64::INFINITY, f64::min)
    }

    /// Largest kinematic viscosity μ/ρ0 over the phases (m²/s).
    pub fn nu_max(&self) -> f64 {
        self.phases
            .iter()
            .map(|p| p.mu / p.eos.rho0)
            .fold(0.0, f64::max)
    }
}
