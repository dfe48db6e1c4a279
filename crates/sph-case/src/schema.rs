//! The case-file data model (RON). Every field is documented with units and default in
//! `docs/case-format.md`; the dotted names used by `--set` are the field paths below
//! (e.g. `fluid.dx`, `time.end`, `fluid.viscosity.alpha`, `fluid.blocks.0.x1`).

use serde::{Deserialize, Serialize};
use sph_kernels::KernelKind;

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
}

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
}

impl Default for Viscosity {
    fn default() -> Self {
        Viscosity {
            model: ViscosityModel::Artificial,
            alpha: default_alpha(),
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

/// Wall slip condition (model.md §2).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
pub enum Slip {
    /// The viscous term acts between fluid and wall (default).
    #[default]
    NoSlip,
    /// No viscous term between fluid and wall.
    FreeSlip,
}

/// Boundary model.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
pub enum BoundaryModel {
    /// Dynamic boundary particles (Dalrymple & Knio 2001; Crespo et al. 2007), default.
    #[default]
    Dynamic,
    /// Repulsive boundary force of Monaghan & Kos (1999) on one layer of wall particles.
    Repulsive,
}

/// One wall.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Wall {
    /// A rectangular tank [x0, x0 + width] × [z0, z0 + height], open at the top unless
    /// `closed`.
    Tank {
        /// Left (m).
        x0: f64,
        /// Bottom (m).
        z0: f64,
        /// Inner width (m), > 0.
        width: f64,
        /// Inner height (m), > 0.
        height: f64,
        /// Close the top with a wall; default false.
        #[serde(default)]
        closed: bool,
        /// Slip of the side walls; default NoSlip.
        #[serde(default)]
        side_slip: Slip,
        /// Slip of the bed (and the lid); default NoSlip.
        #[serde(default)]
        bed_slip: Slip,
    },
    /// A polyline of vertices (x, z) in m, the fluid on the LEFT when walking from the first
    /// point to the last (counter-clockwise around the fluid).
    Polyline {
        /// Vertices (m), at least 2.
        points: Vec<(f64, f64)>,
        /// Slip; default NoSlip.
        #[serde(default)]
        slip: Slip,
    },
}

/// Walls.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// The walls.
    pub walls: Vec<Wall>,
    /// Boundary model; default Dynamic.
    #[serde(default)]
    pub boundary: BoundaryModel,
    /// Number of wall particle layers; default: enough to cover the kernel support
    /// (⌈support·h/Δx⌉) for Dynamic, 1 for Repulsive.
    #[serde(default)]
    pub layers: Option<u32>,
    /// Piston wave makers; default none.
    #[serde(default)]
    pub paddles: Vec<Paddle>,
    /// Damping zones (sponge layers) that relax the fluid velocity to zero; default none.
    #[serde(default)]
    pub damping: Vec<Damping>,
    /// Oil booms; default none.
    #[serde(default)]
    pub booms: Vec<BoomSpec>,
}

/// An oil boom: a rigid barrier of boundary particles (`docs/boom.md`: geometry and the sign
/// of the skirt angle). The defaults are fixed lengths, the same at every resolution.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoomSpec {
    /// Name, used for the columns of `bodies.csv` and `oil.csv`; default "boom".
    #[serde(default = "default_boom_name")]
    pub name: String,
    /// x of the middle of the boom at the waterline (m).
    pub x: f64,
    /// Still-water level at the boom (m); default: the top of the fluid blocks.
    #[serde(default)]
    pub waterline: Option<f64>,
    /// Height above the waterline (m); default 0.3.
    #[serde(default = "default_freeboard")]
    pub freeboard: f64,
    /// Skirt depth below the waterline, along the skirt (m); default 0.6.
    #[serde(default = "default_draught")]
    pub draught: f64,
    /// Thickness (m); default 0.25.
    #[serde(default = "default_boom_thickness")]
    pub thickness: f64,
    /// Skirt angle θ (degrees), positive turning the skirt's lower edge towards +x; default 0.
    #[serde(default)]
    pub angle: f64,
    /// Motion; default Fixed.
    #[serde(default)]
    pub motion: BoomMotion,
}

/// How a boom moves.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub enum BoomMotion {
    /// At rest (default).
    #[default]
    Fixed,
    /// Towed at a constant horizontal speed (m/s; positive towards +x) from t = 0.
    Towed {
        /// Speed (m/s).
        speed: f64,
    },
}

/// A piston wave maker: a vertical wall of boundary particles whose face is at x at rest, with
/// the fluid on its right (+x), moved horizontally by `motion` (model.md §3).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Paddle {
    /// Name, used for the columns of `bodies.csv`; default "paddle".
    #[serde(default = "default_paddle_name")]
    pub name: String,
    /// x of the paddle face at rest (m).
    pub x: f64,
    /// Bottom of the paddle (m); default: the bottom of the walls.
    #[serde(default)]
    pub z0: Option<f64>,
    /// Top of the paddle (m); default: the top of the walls.
    #[serde(default)]
    pub z1: Option<f64>,
    /// Still-water depth in front of the paddle for the wave theory (m); default: the still-water
    /// level (top of the fluid blocks) minus the paddle's bottom.
    #[serde(default)]
    pub depth: Option<f64>,
    /// Motion law.
    pub motion: Motion,
}

/// A paddle motion law. Periodic and irregular laws start with a ramp of the displacement,
/// r(t) = ½(1 − cos(πt/T_r)), over `ramp_periods` periods.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Motion {
    /// Linear regular waves, X = (S/2) sin(2πt/T) (eq. 27–28); give exactly one of `height`
    /// (the stroke then follows by Biesel's transfer function, model.md §3) and `stroke`.
    Regular {
        /// Target wave height H (m).
        #[serde(default)]
        height: Option<f64>,
        /// Stroke S (m), peak to peak.
        #[serde(default)]
        stroke: Option<f64>,
        /// Period T (s).
        period: f64,
        /// Ramp length in periods; default 1.
        #[serde(default = "default_ramp")]
        ramp_periods: f64,
    },
    /// First-order cnoidal waves by Goring's method (paddle velocity = the wave's depth-averaged
    /// velocity c·η/(d + η), its mean removed).
    Cnoidal {
        /// Wave height H (m).
        height: f64,
        /// Period T (s).
        period: f64,
        /// Ramp length in periods; default 1.
        #[serde(default = "default_ramp")]
        ramp_periods: f64,
    },
    /// One solitary wave of height H by Goring's method; the paddle starts at once and stops
    /// after a stroke of about √(16Hd/3).
    Solitary {
        /// Wave height H (m).
        height: f64,
    },
    /// Irregular waves from a JONSWAP spectrum: linear components, each with Biesel's stroke,
    /// phases from `seed`.
    Jonswap {
        /// Significant wave height H_m0 (m).
        hs: f64,
        /// Peak period T_p (s).
        tp: f64,
        /// Peak enhancement factor γ; default 3.3.
        #[serde(default = "default_gamma_jonswap")]
        gamma: f64,
        /// Number of components over [0.5, 3]·f_p; default 100.
        #[serde(default = "default_components")]
        components: u32,
        /// Seed of the random phases; default 1.
        #[serde(default = "default_seed")]
        seed: u64,
        /// Ramp length in peak periods; default 2.
        #[serde(default = "default_ramp_jonswap")]
        ramp_periods: f64,
    },
    /// Displacement X(t) from a CSV file of two columns `t,x` (s, m), a header line allowed,
    /// interpolated by cubic Hermite splines; X is held after the last line. A relative path
    /// is taken from the case file's folder.
    File {
        /// Path of the CSV file.
        path: String,
        /// The samples, read when the case is loaded.
        #[serde(skip)]
        samples: Vec<(f64, f64)>,
    },
}

/// A damping zone: the fluid velocity is relaxed as u ← u·exp(−β Δt) with
/// β = rate·s², s = (x − x_start)/(x_end − x_start) clamped to [0, 1].
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    /// Start of the zone (m): no damping there.
    pub x_start: f64,
    /// End of the zone (m): the full rate there and beyond (may be left of `x_start`).
    pub x_end: f64,
    /// Full rate β (1/s); default 10.
    #[serde(default = "default_damping_rate")]
    pub rate: f64,
}

/// Time integration (predictor–corrector, eq. 22–24; variable Δt, model.md §2).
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
}

/// Outputs.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Interval of the CSV diagnostics and probe samples (s); default: end/200.
    #[serde(default)]
    pub diagnostics_interval: Option<f64>,
    /// Interval of VTU particle snapshots (s); default end/50; 0 turns them off.
    #[serde(default)]
    pub vtu_interval: Option<f64>,
    /// Point probes (pressure and velocity).
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// Phases whose statistics (centre of mass, rise velocity, highest point, area, contour
    /// area, perimeter, circularity) are written to `phase_<name>.csv`; default none.
    #[serde(default)]
    pub phases: Vec<String>,
    /// Checkpoint every this many seconds of wall time; default 600; 0 turns it off.
    #[serde(default)]
    pub checkpoint_wall_s: Option<f64>,
    /// Free-surface gauges (written to `gauges.csv` at `diagnostics_interval`); default none.
    #[serde(default)]
    pub gauges: Vec<Gauge>,
    /// Run-up gauges (highest fluid point over an x range, in `gauges.csv`); default none.
    #[serde(default)]
    pub runup: Vec<Runup>,
    /// Oil gates: the share of oil beyond an x, in `oil.csv` (every boom is a gate too);
    /// default none.
    #[serde(default)]
    pub gates: Vec<Gate>,
}

/// An oil gate: the share of the oil (every phase but the first) beyond x.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gate {
    /// Column prefix in `oil.csv`.
    pub name: String,
    /// x (m); for a gate that follows a boom, its x at t = 0.
    pub x: f64,
    /// The name of a boom the gate moves with (a towed boom: oil that has escaped is a fixed
    /// distance behind it); `None`: the gate stays at x.
    #[serde(default)]
    pub follow: Option<String>,
}

/// A free-surface gauge: the elevation above the still-water level of the highest point on
/// the vertical line at x where the kernel-summed fluid fraction Σ V_j W is 0.5.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gauge {
    /// Column name in `gauges.csv`.
    pub name: String,
    /// x (m).
    pub x: f64,
}

/// A run-up gauge: the highest z reached by fluid with x in [x0, x1] (a fluid particle counts
/// if the fluid fraction at its position is at least 0.3, so lone drops are not run-up).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Runup {
    /// Column name in `gauges.csv`.
    pub name: String,
    /// Left end of the range (m).
    pub x0: f64,
    /// Right end of the range (m).
    pub x1: f64,
}

/// A point probe: Shepard-interpolated pressure and velocity of the fluid at (x, z).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Column name in `probes.csv`.
    pub name: String,
    /// x (m).
    pub x: f64,
    /// z (m).
    pub z: f64,
}

fn default_gravity() -> (f64, f64) {
    (0.0, -9.81)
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
fn default_delta() -> f64 {
    0.1
}
fn default_cfl() -> f64 {
    0.2
}
fn default_paddle_name() -> String {
    "paddle".to_string()
}
fn default_ramp() -> f64 {
    1.0
}
fn default_ramp_jonswap() -> f64 {
    2.0
}
fn default_gamma_jonswap() -> f64 {
    3.3
}
fn default_components() -> u32 {
    100
}
fn default_seed() -> u64 {
    1
}
fn default_damping_rate() -> f64 {
    10.0
}
fn default_boom_name() -> String {
    "boom".to_string()
}
fn default_freeboard() -> f64 {
    0.3
}
fn default_draught() -> f64 {
    0.6
}
fn default_boom_thickness() -> f64 {
    0.25
}

/// Constructors for building a case in code (an embedding program, a test) with every optional
/// field at the default a case file gets when it leaves the field out.
impl Case {
    /// A case named `name` with gravity (0, −9.81) m/s² and the default outputs.
    pub fn new(name: impl Into<String>, fluid: Fluid, geometry: Geometry, time: Time) -> Self {
        Case {
            name: name.into(),
            description: String::new(),
            gravity: default_gravity(),
            fluid,
            geometry,
            time,
            output: Output::default(),
        }
    }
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

impl Geometry {
    /// The walls, dynamic boundary particles, no paddles, damping zones or booms.
    pub fn new(walls: Vec<Wall>) -> Self {
        Geometry {
            walls,
            boundary: BoundaryModel::default(),
            layers: None,
            paddles: Vec::new(),
            damping: Vec::new(),
            booms: Vec::new(),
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
        }
    }
}
