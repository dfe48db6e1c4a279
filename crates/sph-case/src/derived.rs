//! Quantities derived from a case as written: the wall lines, a paddle's extent and still-water
//! depth, the still-water level, |g|, a boom at rest, and each fluid block as a
//! [`Shape`] of `sph-boundaries`' geometry.

use crate::schema::{Block, BoomSpec, BoundaryModel, Case, Paddle, Slip, Wall};
use nalgebra::Point2;
use sph_boundaries::{tank, Boom, Outline, Shape, WallLine, WallSet};

impl Case {
    /// The wall lines of the case's `geometry.walls`, in order.
    pub fn wall_lines(&self) -> Vec<WallLine> {
        self.geometry.walls.iter().flat_map(Wall::lines).collect()
    }

    /// The bottom and top (z0, z1) of a paddle (m): its own, else the walls' extent.
    pub fn paddle_extent(&self, paddle: &Paddle) -> (f64, f64) {
        let walls = WallSet::new(self.wall_lines());
        let (_, wz0, _, wz1) = walls.bbox().unwrap_or((0.0, 0.0, 1.0, 1.0));
        (paddle.z0.unwrap_or(wz0), paddle.z1.unwrap_or(wz1))
    }

    /// The still-water depth in front of a paddle (m): its `depth`, else the top of the fluid
    /// blocks minus the paddle's bottom.
    pub fn paddle_depth(&self, paddle: &Paddle) -> f64 {
        let top = self.blocks_top();
        paddle.depth.unwrap_or(top - self.paddle_extent(paddle).0)
    }

    /// The wall line of a paddle's face: from its top down to its bottom, the fluid on +x.
    pub fn paddle_line(&self, paddle: &Paddle) -> WallLine {
        let (z0, z1) = self.paddle_extent(paddle);
        WallLine {
            points: vec![Point2::new(paddle.x, z1), Point2::new(paddle.x, z0)],
            free_slip: false,
        }
    }

    /// The top of the fluid blocks (m): the still-water level of the case as written
    /// (−∞ without blocks).
    pub fn blocks_top(&self) -> f64 {
        self.fluid
            .blocks
            .iter()
            .map(|b| b.bbox().3)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The boom of a case's boom entry, at rest.
    pub fn boom_of(&self, spec: &BoomSpec) -> Boom {
        Boom {
            x: spec.x,
            waterline: spec.waterline.unwrap_or_else(|| self.blocks_top()),
            freeboard: spec.freeboard,
            draught: spec.draught,
            thickness: spec.thickness,
            angle_deg: spec.angle,
        }
    }

    /// The number of wall particle layers: `geometry.layers`, else
    /// [`Case::default_wall_layers`].
    pub fn wall_layers(&self) -> u32 {
        self.geometry.layers.unwrap_or(self.default_wall_layers())
    }

    /// The wall layers the boundary model needs: enough to cover the kernel support for
    /// dynamic walls, modified or not (⌈support·h/Δx⌉), and one for repulsive walls.
    pub fn default_wall_layers(&self) -> u32 {
        let f = &self.fluid;
        match self.geometry.boundary {
            BoundaryModel::Dynamic | BoundaryModel::ModifiedDynamic => {
                (f.kernel.support() * f.h_factor - 1e-9).ceil() as u32
            }
            BoundaryModel::Repulsive => 1,
        }
    }

    /// The height of the fluid as written (m): the top of the fluid blocks minus their bottom
    /// (the built lattice's column differs by less than Δx); 0 without blocks.
    pub fn blocks_height(&self) -> f64 {
        let (lo, hi) = self
            .fluid
            .blocks
            .iter()
            .map(|b| b.bbox())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, b| {
                (a.0.min(b.1), a.1.max(b.3))
            });
        if hi >= lo {
            hi - lo
        } else {
            0.0
        }
    }

    /// The speed of sound of the reference phase (m/s) the run will use, from the case as
    /// written: `sound_speed.c0`, else coefficient · max(u_max, √(|g| · depth)) with depth
    /// `sound_speed.depth`, else [`Case::blocks_height`].
    pub fn reference_c0(&self) -> f64 {
        let s = &self.fluid.sound_speed;
        let depth = s.depth.unwrap_or_else(|| self.blocks_height());
        s.c0.unwrap_or_else(|| {
            s.coefficient * s.u_max.max((self.gravity_magnitude() * depth).sqrt())
        })
    }

    /// The speed of sound of each phase (m/s): its own `c0`, else the reference c0 scaled to
    /// the same B, c0·√(ρ_ref/ρ0).
    pub fn phase_sound_speeds(&self) -> Vec<f64> {
        let c0 = self.reference_c0();
        let phases = &self.fluid.phases;
        let rho_ref = phases.first().map_or(1.0, |p| p.rho0);
        phases
            .iter()
            .map(|p| p.c0.unwrap_or(c0 * (rho_ref / p.rho0).sqrt()))
            .collect()
    }

    /// |g| of a case (m/s²).
    pub fn gravity_magnitude(&self) -> f64 {
        (self.gravity.0.powi(2) + self.gravity.1.powi(2)).sqrt()
    }

    /// The index of the phase named `name` in `fluid.phases` (0 if there is none: a
    /// validated case names only declared phases).
    pub fn phase_index(&self, name: &str) -> u8 {
        self.fluid
            .phases
            .iter()
            .position(|p| p.name == name)
            .unwrap_or(0) as u8
    }
}

impl Block {
    /// The block's region.
    pub fn shape(&self) -> Shape<'_> {
        match self {
            Block::Rectangle { x0, z0, x1, z1, .. } => Shape::Rectangle {
                x0: *x0,
                z0: *z0,
                x1: *x1,
                z1: *z1,
            },
            Block::Circle { cx, cz, radius, .. } => Shape::Circle {
                cx: *cx,
                cz: *cz,
                radius: *radius,
            },
            Block::Polygon { points, .. } => Shape::Polygon(points),
        }
    }

    /// True if the point lies inside the block.
    pub fn contains(&self, x: f64, z: f64) -> bool {
        self.shape().contains(x, z)
    }

    /// The block's area (m²): a polygon's by the shoelace formula (its absolute value).
    pub fn area(&self) -> f64 {
        match self {
            Block::Rectangle { x0, z0, x1, z1, .. } => (x1 - x0) * (z1 - z0),
            Block::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
            Block::Polygon { points, .. } => polygon_area(points).abs(),
        }
    }

    /// Bounding box (xmin, zmin, xmax, zmax) of the block (m).
    pub fn bbox(&self) -> (f64, f64, f64, f64) {
        self.shape().bbox()
    }

    /// The name of the block's phase.
    pub fn phase(&self) -> &str {
        match self {
            Block::Rectangle { phase, .. }
            | Block::Circle { phase, .. }
            | Block::Polygon { phase, .. } => phase,
        }
    }
}

/// The mass properties of a floating body, derived from its outline and its
/// [`Floating`](crate::schema::Floating) entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Mass per metre of depth (kg/m).
    pub mass: f64,
    /// Centre of gravity at rest (m).
    pub cog: (f64, f64),
    /// Moment of inertia about the centre of gravity (kg m²/m).
    pub inertia: f64,
}

impl crate::schema::Floating {
    /// Mass, centre of gravity and inertia over `outline`: the mass from `mass` or
    /// density × area, the centre of gravity from `cog` or the centroid, the inertia from
    /// `inertia` or the mass spread uniformly over the outline, moved to the centre of
    /// gravity by the parallel-axis theorem.
    pub fn mass_properties(&self, outline: &Outline) -> MassProperties {
        let area = outline.area();
        let mass = self
            .mass
            .unwrap_or_else(|| self.density.unwrap_or(0.0) * area);
        let c = outline.centroid();
        let cog = self.cog.unwrap_or(c);
        let inertia = self.inertia.unwrap_or_else(|| {
            let d2 = (cog.0 - c.0).powi(2) + (cog.1 - c.1).powi(2);
            mass / area * outline.polar_moment() + mass * d2
        });
        MassProperties { mass, cog, inertia }
    }
}

/// A rigid body of the case that may float: its name, outline at rest and motion.
#[derive(Clone, Debug)]
pub struct CaseBody<'a> {
    /// Name.
    pub name: &'a str,
    /// Outline at rest.
    pub outline: Outline,
    /// Its floating entry, if it floats.
    pub floating: Option<&'a crate::schema::Floating>,
}

impl Case {
    /// The outline of `geometry.bodies` entry `spec`.
    pub fn body_outline(&self, spec: &crate::schema::BodySpec) -> Outline {
        Outline::new(&spec.outline)
    }

    /// The outline of a boom at rest.
    pub fn boom_outline(&self, spec: &BoomSpec) -> Outline {
        let mut pts: Vec<(f64, f64)> = self
            .boom_of(spec)
            .outline()
            .iter()
            .map(|p| (p.x, p.y))
            .collect();
        pts.pop(); // the outline repeats its first point
        Outline::new(&pts)
    }

    /// The booms and bodies of the case, booms first (their body indices follow the
    /// paddles' in the same order).
    pub fn rigid_bodies(&self) -> Vec<CaseBody<'_>> {
        use crate::schema::{BodyMotionSpec, BoomMotion};
        let booms = self.geometry.booms.iter().map(|b| CaseBody {
            name: &b.name,
            outline: self.boom_outline(b),
            floating: match &b.motion {
                BoomMotion::Floating(f) => Some(f),
                _ => None,
            },
        });
        let bodies = self.geometry.bodies.iter().map(|b| CaseBody {
            name: &b.name,
            outline: self.body_outline(b),
            floating: match &b.motion {
                BodyMotionSpec::Floating(f) => Some(f),
                _ => None,
            },
        });
        booms.chain(bodies).collect()
    }

    /// Number of floating bodies.
    pub fn floating_count(&self) -> usize {
        self.rigid_bodies()
            .iter()
            .filter(|b| b.floating.is_some())
            .count()
    }
}

/// The signed area of a polygon (m²; positive counter-clockwise), by the shoelace formula.
pub fn polygon_area(points: &[(f64, f64)]) -> f64 {
    let n = points.len();
    let mut a = 0.0;
    for i in 0..n {
        let (x0, z0) = points[i];
        let (x1, z1) = points[(i + 1) % n];
        a += x0 * z1 - x1 * z0;
    }
    0.5 * a
}

impl Wall {
    /// The wall lines of this wall: a tank's sides and bed (and lid), a polyline itself.
    pub fn lines(&self) -> Vec<WallLine> {
        match self {
            Wall::Tank {
                x0,
                z0,
                width,
                height,
                closed,
                side_slip,
                bed_slip,
            } => tank(
                *x0,
                *z0,
                *width,
                *height,
                *closed,
                *side_slip == Slip::FreeSlip,
                *bed_slip == Slip::FreeSlip,
            ),
            Wall::Polyline { points, slip } => vec![WallLine {
                points: points.iter().map(|&(x, z)| Point2::new(x, z)).collect(),
                free_slip: *slip == Slip::FreeSlip,
            }],
        }
    }
}
