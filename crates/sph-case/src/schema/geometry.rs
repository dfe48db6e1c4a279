//! `geometry`: the walls and boundary model, the paddles and their motions, the damping
//! zones and the booms.

use serde::{Deserialize, Serialize};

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
    /// Modified dynamic boundary particles (English et al. 2021): the dynamic particles'
    /// pressure extrapolated from the fluid at each one's ghost node, its mirror image
    /// through the wall.
    ModifiedDynamic,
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
    /// (⌈support·h/Δx⌉) for Dynamic and ModifiedDynamic, 1 for Repulsive.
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
    /// Other rigid bodies (boxes, floats: any closed outline); default none.
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
}

/// A rigid body of boundary particles filling a closed outline (`docs/case-format.md`,
/// "Bodies"): fixed, towed or floating.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name, used for the columns of `bodies.csv`; default "body".
    #[serde(default = "default_body_name")]
    pub name: String,
    /// The outline's vertices (x, z) in m, at rest, in either direction; at least 3, the last
    /// joined to the first.
    pub outline: Vec<(f64, f64)>,
    /// Motion; default Fixed.
    #[serde(default)]
    pub motion: BodyMotionSpec,
}

/// How a body of [`BodySpec`] moves.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub enum BodyMotionSpec {
    /// At rest (default).
    #[default]
    Fixed,
    /// Translation at a constant velocity from t = 0.
    Towed {
        /// Velocity x (m/s).
        vx: f64,
        /// Velocity z (m/s); default 0.
        #[serde(default)]
        vz: f64,
    },
    /// Moved by the fluid, gravity and its lines.
    Floating(Floating),
}

/// A floating rigid body's mass properties, free degrees of freedom and lines (all per metre
/// of depth: the case is 2D).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Floating {
    /// Density (kg/m³) of the body, uniform over its outline: the mass is density × area.
    /// Give exactly one of `density` and `mass`.
    #[serde(default)]
    pub density: Option<f64>,
    /// Mass per metre of depth (kg/m).
    #[serde(default)]
    pub mass: Option<f64>,
    /// Centre of gravity at rest (m); default the outline's centroid. A ballasted float has
    /// it below the centroid.
    #[serde(default)]
    pub cog: Option<(f64, f64)>,
    /// Moment of inertia about the centre of gravity (kg m²/m); default the mass spread
    /// uniformly over the outline (about its centroid, moved to `cog` by the parallel-axis
    /// theorem).
    #[serde(default)]
    pub inertia: Option<f64>,
    /// Horizontal motion free; default true.
    #[serde(default = "default_true")]
    pub surge: bool,
    /// Vertical motion free; default true.
    #[serde(default = "default_true")]
    pub heave: bool,
    /// Rotation free; default true.
    #[serde(default = "default_true")]
    pub pitch: bool,
    /// Mooring and tow lines; default none.
    #[serde(default)]
    pub lines: Vec<Line>,
}

/// A line between a point of a floating body and an anchor (forces per metre of depth).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Line {
    /// A straight elastic line that is slack when shorter than its length: tension
    /// T = k (L − L0) for L > L0, else 0.
    Elastic {
        /// The body's point at rest (m).
        at: (f64, f64),
        /// The anchor (m), fixed; see `speed` for a tow point.
        anchor: (f64, f64),
        /// Unstretched length L0 (m).
        length: f64,
        /// Stiffness k (N/m per m of depth).
        stiffness: f64,
        /// Velocity of the anchor (m/s), a tow point for a towed boom; default (0, 0).
        #[serde(default)]
        speed: (f64, f64),
    },
    /// A quasi-static elastic catenary from an anchor on the bed to the body's point: the
    /// part of the line on the bed carries no friction; its shape and tension solve the
    /// catenary equations at every evaluation.
    Catenary {
        /// The body's point at rest (m).
        at: (f64, f64),
        /// The anchor (m), on the bed.
        anchor: (f64, f64),
        /// Unstretched length (m).
        length: f64,
        /// Submerged weight per metre of line (N/m per m of depth).
        weight: f64,
        /// Axial stiffness EA (N per m of depth).
        stiffness: f64,
    },
}

fn default_true() -> bool {
    true
}

fn default_body_name() -> String {
    "body".to_string()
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
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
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
    /// Floating, moved by the fluid and held by its lines (a moored or towed boom).
    Floating(Floating),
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
            bodies: Vec::new(),
        }
    }
}
