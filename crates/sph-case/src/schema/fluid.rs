//! `fluid`: the particle spacing, kernel, phases, sound speed, viscosity, density diffusion
//! and surface tension, and the blocks the fluid fills.

use serde::{Deserialize, Serialize};
use sph_kernels::KernelKind;

use super::DEFAULT_H_FACTOR;

/// Fluid description.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Initial particle spacing Δx = Δz (m), > 0.
    pub dx: f64,
    /// h = h_factor · Δx; default 0.92·√2 ≈ 1.3011 (eq. 20).
    #[serde(default = "default_h_factor")]
    pub h_factor: f64,
    /// Smoothing kernel; default WendlandC2.
    #[serde(default)]
    pub kernel: KernelKind,
    /// Phases; the first is the reference phase (walls use its ρ0 and B).
    pub phases: Vec<Phase>,
    /// Fluid blocks, filled on the lattice in order; a later block overwrites an earlier one
    /// where they overlap (an oil disc inside a water rectangle).
    pub blocks: Vec<Block>,
    /// Speed of sound rule.
    #[serde(default)]
    pub sound_speed: SoundSpeed,
    /// Viscosity model.
    #[serde(default)]
    pub viscosity: Viscosity,
    /// Background pressure P_b of the Tait EOS (Pa); default 0.
    #[serde(default)]
    pub background_pressure: f64,
    /// Shepard density filter every N steps; 0 turns it off; default 30.
    #[serde(default = "default_shepard")]
    pub shepard_interval: u32,
    /// Density diffusion (δ-SPH) between particles of the same phase; default off.
    #[serde(default)]
    pub density_diffusion: DensityDiffusion,
    /// Surface-tension coefficient σ (N/m) between the first phase (water) and the others
    /// (Morris 2000 continuum surface force); default none.
    #[serde(default)]
    pub surface_tension: Option<f64>,
    /// The form of the pressure gradient; default: the scheme's (`Symmetric` under
    /// `Paper2018`, `TensileControl` under `DeltaPlusSph`).
    #[serde(default)]
    pub pressure_gradient: Option<PressureGradient>,
}

/// The form of the pressure gradient of the momentum equation (model.md eq. 6).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub enum PressureGradient {
    /// m_j (P_i + P_j)/(ρ_i ρ_j) (eq. 6, the paper's; conserves momentum).
    Symmetric,
    /// The difference form where a pressure is negative inside the fluid (Sun et al. 2018).
    TensileControl,
    /// The difference form m_j (P_j − P_i)/(ρ_i ρ_j) everywhere inside the fluid, the
    /// symmetric form at the free surface (Negi & Ramachandran 2021): no error from the
    /// absolute (hydrostatic) pressure.
    Difference,
}

/// Density diffusion model.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
pub enum DensityDiffusionModel {
    /// No density diffusion (the paper's model; default).
    #[default]
    Off,
    /// Molteni & Colagrossi (2009).
    MolteniColagrossi,
    /// Molteni & Colagrossi with the hydrostatic correction of Fourtakas et al. (2019).
    Fourtakas,
}

/// Density diffusion settings.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DensityDiffusion {
    /// Model; default Off.
    #[serde(default)]
    pub model: DensityDiffusionModel,
    /// δ (dimensionless); default 0.1.
    #[serde(default = "default_delta")]
    pub delta: f64,
}

impl Default for DensityDiffusion {
    fn default() -> Self {
        DensityDiffusion {
            model: DensityDiffusionModel::Off,
            delta: default_delta(),
        }
    }
}

/// A fluid phase.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// Name, referenced by blocks.
    pub name: String,
    /// Reference density ρ0 (kg/m³), > 0.
    pub rho0: f64,
    /// Dynamic viscosity μ (Pa·s), ≥ 0; default 1e-3 (water).
    #[serde(default = "default_mu")]
    pub mu: f64,
    /// Tait exponent γ; default 7.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Speed of sound of this phase (m/s); default: from `fluid.sound_speed` (the same B for
    /// every phase).
    #[serde(default)]
    pub c0: Option<f64>,
}

/// How c0 is chosen (model.md §1, eq. 19).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SoundSpeed {
    /// Speed of sound of the reference phase (m/s). If set, `coefficient`, `u_max` and
    /// `depth` are ignored.
    #[serde(default)]
    pub c0: Option<f64>,
    /// c0 = coefficient · max(u_max, √(|g| · depth)); default 10.
    #[serde(default = "default_c0_coefficient")]
    pub coefficient: f64,
    /// Largest expected speed (m/s); default 0.
    #[serde(default)]
    pub u_max: f64,
    /// Characteristic fluid height (m); default: the height of the fluid blocks.
    #[serde(default)]
    pub depth: Option<f64>,
}

impl Default for SoundSpeed {
    fn default() -> Self {
        SoundSpeed {
            c0: None,
            coefficient: default_c0_coefficient(),
            u_max: 0.0,
            depth: None,
        }
    }
}

/// Viscosity model of the momentum equation (eq. 6–7).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
pub enum ViscosityModel {
    /// Monaghan's artificial viscosity with coefficient `alpha` (SPHysics' default).
    #[default]
    Artificial,
    /// Laminar viscosity of eq. (7) with the phases' μ (harmonic mean across phases).
    Laminar,
}

/// Viscosity settings.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Viscosity {
    /// Model; default Artificial.
    #[serde(default)]
    pub model: ViscosityModel,
    /// α of the artificial viscosity (dimensionless); default 0.01.
    #[serde(default = "default_alpha")]
    pub alpha: f64,
    /// Whether the artificial viscosity also acts between the fluid and no-slip walls
    /// (false: a wall's tangential condition is the laminar viscosity's, free slip under the
    /// artificial viscosity alone); default true.
    #[serde(default = "default_at_walls")]
    pub at_walls: bool,
}

impl Default for Viscosity {
    fn default() -> Self {
        Viscosity {
            model: ViscosityModel::Artificial,
            alpha: default_alpha(),
            at_walls: default_at_walls(),
        }
    }
}

/// A region filled with fluid particles of one phase on the lattice
/// x = x_origin + (i + ½)Δx, z = z_origin + (k + ½)Δx (origin: the lower-left corner of the
/// walls' bounding box).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Block {
    /// Axis-aligned rectangle [x0, x1] × [z0, z1] (m).
    Rectangle {
        /// Phase name.
        phase: String,
        /// Left (m).
        x0: f64,
        /// Bottom (m).
        z0: f64,
        /// Right (m).
        x1: f64,
        /// Top (m).
        z1: f64,
    },
    /// Disc of centre (cx, cz) and radius (m).
    Circle {
        /// Phase name.
        phase: String,
        /// Centre x (m).
        cx: f64,
        /// Centre z (m).
        cz: f64,
        /// Radius (m).
        radius: f64,
    },
    /// Simple polygon with vertices (x, z) in m, at least 3.
    Polygon {
        /// Phase name.
        phase: String,
        /// Vertices (m).
        points: Vec<(f64, f64)>,
    },
}

fn default_h_factor() -> f64 {
    DEFAULT_H_FACTOR
}
fn default_shepard() -> u32 {
    30
}
fn default_mu() -> f64 {
    1.0e-3
}
fn default_gamma() -> f64 {
    7.0
}
fn default_c0_coefficient() -> f64 {
    10.0
}
fn default_alpha() -> f64 {
    0.01
}
fn default_at_walls() -> bool {
    true
}
fn default_delta() -> f64 {
    0.1
}

impl Fluid {
    /// Spacing `dx` (m), the phases and the blocks; every other field at its default.
    pub fn new(dx: f64, phases: Vec<Phase>, blocks: Vec<Block>) -> Self {
        Fluid {
            dx,
            h_factor: default_h_factor(),
            kernel: KernelKind::default(),
            phases,
            blocks,
            sound_speed: SoundSpeed::default(),
            viscosity: Viscosity::default(),
            background_pressure: 0.0,
            shepard_interval: default_shepard(),
            density_diffusion: DensityDiffusion::default(),
            surface_tension: None,
            pressure_gradient: None,
        }
    }
}

impl Phase {
    /// A phase of reference density `rho0` (kg/m³), μ = 1e-3 Pa·s, γ = 7.
    pub fn new(name: impl Into<String>, rho0: f64) -> Self {
        Phase {
            name: name.into(),
            rho0,
            mu: default_mu(),
            gamma: default_gamma(),
            c0: None,
        }
    }
}
