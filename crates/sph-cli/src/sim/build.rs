//! Builds the particles and solver parameters of a case.

use super::waves::{paddle_law, WaveInfo};
use crate::case::{
    Block, BoomMotion, BoomSpec, BoundaryModel, Case, DensityDiffusionModel, Paddle, Slip,
    ViscosityModel, Wall,
};
use nalgebra::Point2;
use sph_boundaries::{tank, BodyLaw, Boom, RigidBodies, WallLine, WallParticle, WallSet};
use sph_neighbours::Bounds;
use sph_physics::initial::set_hydrostatic_density;
use sph_physics::{
    flags, DampingZone, DensityDiffusion, Kind, NewParticle, Params, Particles, PhaseParams, Tait,
    ViscosityKind, WallModel, FIXED_BODY,
};

/// A moving rigid body of a case (a paddle), body index = position in [`Built::bodies`] + 1.
#[derive(Clone, Debug)]
pub struct BuiltBody {
    /// Name (columns of `bodies.csv`).
    pub name: String,
    /// Motion law.
    pub law: BodyLaw,
    /// Derived wave parameters (paddles).
    pub wave: Option<WaveInfo>,
    /// Ids of the body's face-layer particles (within Δx of its face).
    pub face: Vec<u32>,
    /// Face normal (into the fluid) of each face particle.
    pub face_normals: Vec<(f64, f64)>,
    /// Reference point of the moment at rest (m): a paddle's bottom, a boom's waterline point.
    pub pivot: (f64, f64),
    /// The boom's shape at rest, for booms.
    pub boom: Option<Boom>,
}

/// Everything a run needs, derived from a case.
#[derive(Clone, Debug)]
pub struct Built {
    /// Initial particles, fluid first, then walls.
    pub particles: Particles,
    /// Solver parameters.
    pub params: Params,
    /// The walls.
    pub walls: WallSet,
    /// Region the cell grid may cover (m).
    pub limit: Bounds,
    /// Number of wall layers used.
    pub layers: u32,
    /// Lower-left corner of the walls' bounding box: the lattice origin (m).
    pub origin: (f64, f64),
    /// Reference speed of sound c0 (m/s) of phase 0.
    pub c0: f64,
    /// Height of the fluid (m), the depth used by the c0 rule.
    pub fluid_height: f64,
    /// Still-water level: the top of the fluid lattice (m).
    pub still_water_level: f64,
    /// Moving bodies.
    pub bodies: Vec<BuiltBody>,
    /// Their motion, for the solver.
    pub motion: RigidBodies,
}

/// The bottom and top (z0, z1) of a paddle (m): its own, else the walls' extent.
pub fn paddle_extent(case: &Case, paddle: &Paddle) -> (f64, f64) {
    let walls = WallSet::new(wall_lines(case));
    let (_, wz0, _, wz1) = walls.bbox().unwrap_or((0.0, 0.0, 1.0, 1.0));
    (paddle.z0.unwrap_or(wz0), paddle.z1.unwrap_or(wz1))
}

/// The still-water depth in front of a paddle (m): its `depth`, else the top of the fluid
/// blocks minus the paddle's bottom.
pub fn paddle_depth(case: &Case, paddle: &Paddle) -> f64 {
    let top = blocks_top(case);
    paddle.depth.unwrap_or(top - paddle_extent(case, paddle).0)
}

/// The top of the fluid blocks (m): the still-water level of the case as written.
pub fn blocks_top(case: &Case) -> f64 {
    case.fluid
        .blocks
        .iter()
        .map(|b| block_bbox(b).3)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The boom of a case's boom entry, at rest.
pub fn boom_of(case: &Case, spec: &BoomSpec) -> Boom {
    Boom {
        x: spec.x,
        waterline: spec.waterline.unwrap_or_else(|| blocks_top(case)),
        freeboard: spec.freeboard,
        draught: spec.draught,
        thickness: spec.thickness,
        angle_deg: spec.angle,
    }
}

/// |g| of a case (m/s²).
pub fn gravity_magnitude(case: &Case) -> f64 {
    (case.gravity.0.powi(2) + case.gravity.1.powi(2)).sqrt()
}

/// The wall line of a paddle's face: from its top down to its bottom, the fluid on +x.
pub fn paddle_line(case: &Case, paddle: &Paddle) -> WallLine {
    let (z0, z1) = paddle_extent(case, paddle);
    WallLine {
        points: vec![Point2::new(paddle.x, z1), Point2::new(paddle.x, z0)],
        free_slip: false,
    }
}

/// The wall lines of a case.
pub fn wall_lines(case: &Case) -> Vec<WallLine> {
    let mut lines = Vec::new();
    for w in &case.geometry.walls {
        match w {
            Wall::Tank {
                x0,
                z0,
                width,
                height,
                closed,
                side_slip,
                bed_slip,
            } => lines.extend(tank(
                *x0,
                *z0,
                *width,
                *height,
                *closed,
                *side_slip == Slip::FreeSlip,
                *bed_slip == Slip::FreeSlip,
            )),
            Wall::Polyline { points, slip } => lines.push(WallLine {
                points: points.iter().map(|&(x, z)| Point2::new(x, z)).collect(),
                free_slip: *slip == Slip::FreeSlip,
            }),
        }
    }
    lines
}

/// True if the point lies inside the block.
pub fn block_contains(b: &Block, x: f64, z: f64) -> bool {
    match b {
        Block::Rectangle { x0, z0, x1, z1, .. } => x >= *x0 && x <= *x1 && z >= *z0 && z <= *z1,
        Block::Circle { cx, cz, radius, .. } => {
            (x - cx) * (x - cx) + (z - cz) * (z - cz) <= radius * radius
        }
        Block::Polygon { points, .. } => point_in_polygon(points, x, z),
    }
}

/// Even–odd rule.
fn point_in_polygon(pts: &[(f64, f64)], x: f64, z: f64) -> bool {
    let mut inside = false;
    let n = pts.len();
    let mut j = n - 1;
    for i in 0..n {
        let (xi, zi) = pts[i];
        let (xj, zj) = pts[j];
        if (zi > z) != (zj > z) && x < (xj - xi) * (z - zi) / (zj - zi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Bounding box (xmin, zmin, xmax, zmax) of a block.
pub fn block_bbox(b: &Block) -> (f64, f64, f64, f64) {
    match b {
        Block::Rectangle { x0, z0, x1, z1, .. } => (*x0, *z0, *x1, *z1),
        Block::Circle { cx, cz, radius, .. } => {
            (cx - radius, cz - radius, cx + radius, cz + radius)
        }
        Block::Polygon { points, .. } => points.iter().fold(
            (
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ),
            |b, &(x, z)| (b.0.min(x), b.1.min(z), b.2.max(x), b.3.max(z)),
        ),
    }
}

fn block_phase(b: &Block) -> &str {
    match b {
        Block::Rectangle { phase, .. }
        | Block::Circle { phase, .. }
        | Block::Polygon { phase, .. } => phase,
    }
}

/// Fluid lattice points (x, z, phase index) of the case's blocks, inside the walls.
pub fn fluid_points(case: &Case, walls: &WallSet, origin: (f64, f64)) -> Vec<(f64, f64, u8)> {
    let dx = case.fluid.dx;
    let phase_index = |name: &str| {
        case.fluid
            .phases
            .iter()
            .position(|p| p.name == name)
            .unwrap_or(0) as u8
    };
    let mut bb = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for b in &case.fluid.blocks {
        let (a, c, d, e) = block_bbox(b);
        bb = (bb.0.min(a), bb.1.min(c), bb.2.max(d), bb.3.max(e));
    }
    if !bb.0.is_finite() {
        return Vec::new();
    }
    let i0 = ((bb.0 - origin.0) / dx).floor() as i64 - 1;
    let i1 = ((bb.2 - origin.0) / dx).ceil() as i64 + 1;
    let k0 = ((bb.1 - origin.1) / dx).floor() as i64 - 1;
    let k1 = ((bb.3 - origin.1) / dx).ceil() as i64 + 1;
    let mut out = Vec::new();
    for k in k0..=k1 {
        let z = origin.1 + (k as f64 + 0.5) * dx;
        for i in i0..=i1 {
            let x = origin.0 + (i as f64 + 0.5) * dx;
            let Some(b) = case
                .fluid
                .blocks
                .iter()
                .rev()
                .find(|b| block_contains(b, x, z))
            else {
                continue;
            };
            if let Some(q) = walls.query(Point2::new(x, z)) {
                if !q.fluid_side || q.distance < 0.5 * dx * (1.0 - 1e-6) {
                    continue;
                }
            }
            out.push((x, z, phase_index(block_phase(b))));
        }
    }
    out
}

/// Builds particles and parameters. The case must have been validated.
pub fn build(case: &Case) -> Built {
    let f = &case.fluid;
    let dx = f.dx;
    let h = f.h_factor * dx;
    let walls = WallSet::new(wall_lines(case));
    let (wx0, wz0, wx1, wz1) = walls.bbox().unwrap_or((0.0, 0.0, 1.0, 1.0));
    let mut all_lines = wall_lines(case);
    all_lines.extend(case.geometry.paddles.iter().map(|p| paddle_line(case, p)));
    all_lines.extend(
        case.geometry
            .booms
            .iter()
            .map(|b| boom_of(case, b).wall_line()),
    );
    let fluid_walls = WallSet::new(all_lines);
    let origin = (wx0, wz0);
    let layers = case
        .geometry
        .layers
        .unwrap_or(match case.geometry.boundary {
            BoundaryModel::Dynamic => (f.kernel.support() * f.h_factor - 1e-9).ceil() as u32,
            BoundaryModel::Repulsive => 1,
        });
    let fluid = fluid_points(case, &fluid_walls, origin);
    let (fz_min, fz_max) = fluid
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.1), a.1.max(p.1))
        });
    let fluid_height = if fluid.is_empty() {
        0.0
    } else {
        fz_max - fz_min + dx
    };
    let g = gravity_magnitude(case);
    let depth = f.sound_speed.depth.unwrap_or(fluid_height);
    let c0 = f
        .sound_speed
        .c0
        .unwrap_or_else(|| f.sound_speed.coefficient * f.sound_speed.u_max.max((g * depth).sqrt()));
    let rho_ref = f.phases[0].rho0;
    let phases: Vec<PhaseParams> = f
        .phases
        .iter()
        .map(|p| {
            let c = p.c0.unwrap_or(c0 * (rho_ref / p.rho0).sqrt());
            PhaseParams {
                name: p.name.clone(),
                eos: Tait::new(p.rho0, c, p.gamma, f.background_pressure),
                mu: p.mu,
            }
        })
        .collect();
    let still_water_level = if fluid.is_empty() {
        0.0
    } else {
        fz_max + 0.5 * dx
    };
    let params = Params {
        dx,
        h,
        gravity: case.gravity,
        phases,
        viscosity: match f.viscosity.model {
            ViscosityModel::Artificial => ViscosityKind::Artificial {
                alpha: f.viscosity.alpha,
            },
            ViscosityModel::Laminar => ViscosityKind::Laminar,
        },
        walls: match case.geometry.boundary {
            BoundaryModel::Dynamic => WallModel::Dynamic,
            BoundaryModel::Repulsive => WallModel::Repulsive {
                still_water_level,
                depth: fluid_height,
            },
        },
        cfl: case.time.cfl,
        dt_max: case.time.dt_max.unwrap_or(f64::INFINITY),
        shepard_interval: f.shepard_interval,
        surface_tension: f.surface_tension,
        density_diffusion: match f.density_diffusion.model {
            DensityDiffusionModel::Off => DensityDiffusion::None,
            DensityDiffusionModel::MolteniColagrossi => DensityDiffusion::MolteniColagrossi {
                delta: f.density_diffusion.delta,
            },
            DensityDiffusionModel::Fourtakas => DensityDiffusion::Fourtakas {
                delta: f.density_diffusion.delta,
            },
        },
        damping: case
            .geometry
            .damping
            .iter()
            .map(|d| DampingZone {
                x_start: d.x_start,
                x_end: d.x_end,
                rate: d.rate,
            })
            .collect(),
    };

    let mut ps = Particles::default();
    for &(x, z, phase) in &fluid {
        let rho0 = params.phases[phase as usize].eos.rho0;
        ps.push(NewParticle {
            x,
            z,
            vx: 0.0,
            vz: 0.0,
            rho: rho0,
            mass: rho0 * dx * dx,
            phase,
            kind: Kind::Fluid,
            flags: 0,
            body: 0,
            normal: (0.0, 0.0),
        });
    }
    let boundary = |w: &WallParticle, body: u16| NewParticle {
        x: w.pos.x,
        z: w.pos.y,
        vx: 0.0,
        vz: 0.0,
        rho: rho_ref,
        mass: rho_ref * dx * dx,
        phase: 0,
        kind: Kind::Boundary,
        flags: if w.free_slip { flags::FREE_SLIP } else { 0 },
        body,
        normal: (w.normal.x, w.normal.y),
    };
    for w in walls.particles(dx, layers) {
        ps.push(boundary(&w, FIXED_BODY));
    }
    let mut bodies = Vec::new();
    for (k, paddle) in case.geometry.paddles.iter().enumerate() {
        let body = (k + 1) as u16;
        let (z0, _) = paddle_extent(case, paddle);
        let (law, info) = paddle_law(paddle, paddle_depth(case, paddle), g).unwrap_or_else(|e| {
            panic!("paddle `{}`: {e} (the case was not validated)", paddle.name)
        });
        let mut face = Vec::new();
        let mut face_normals = Vec::new();
        for w in WallSet::new(vec![paddle_line(case, paddle)]).particles(dx, layers) {
            if w.pos.y <= z0 {
                continue; // the bed's particles are below
            }
            if paddle.x - w.pos.x < dx {
                face.push(ps.len() as u32);
                face_normals.push((w.normal.x, w.normal.y));
            }
            ps.push(boundary(&w, body));
        }
        bodies.push(BuiltBody {
            name: paddle.name.clone(),
            law: BodyLaw::Piston(law),
            wave: Some(info),
            face,
            face_normals,
            pivot: (paddle.x, z0),
            boom: None,
        });
    }
    for spec in &case.geometry.booms {
        let body = (bodies.len() + 1) as u16;
        let boom = boom_of(case, spec);
        let outline = WallSet::new(vec![boom.wall_line()]);
        let mut face = Vec::new();
        let mut face_normals = Vec::new();
        for w in boom.particles(dx, layers) {
            if outline.query(w.pos).is_some_and(|q| q.distance < dx) {
                face.push(ps.len() as u32);
                face_normals.push((w.normal.x, w.normal.y));
            }
            ps.push(boundary(&w, body));
        }
        bodies.push(BuiltBody {
            name: spec.name.clone(),
            law: match spec.motion {
                BoomMotion::Fixed => BodyLaw::Fixed,
                BoomMotion::Towed { speed } => BodyLaw::Towed { vx: speed, vz: 0.0 },
            },
            wave: None,
            face,
            face_normals,
            pivot: (boom.x, boom.waterline),
            boom: Some(boom),
        });
    }
    let motion = RigidBodies {
        laws: bodies.iter().map(|b| b.law.clone()).collect(),
    };
    set_hydrostatic_density(&mut ps, &params, origin.0);

    let ext = (wx1 - wx0).max(wz1 - wz0);
    let margin = 0.5 * ext + 4.0 * f.kernel.support() * h;
    let limit = Bounds {
        xmin: wx0 - margin,
        zmin: wz0 - margin,
        xmax: wx1 + margin,
        zmax: wz1 + margin,
    };
    Built {
        particles: ps,
        params,
        walls,
        limit,
        layers,
        origin,
        c0,
        fluid_height,
        still_water_level,
        bodies,
        motion,
    }
}
