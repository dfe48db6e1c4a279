//! Builds the particles and solver parameters of a case.

use sph_boundaries::{
    fill_lattice, BodyLaw, Boom, MooringLine, Outline, RigidBodies, Shape, WallParticle, WallSet,
};
use sph_case::{
    paddle_law, BodyMotionSpec, BodySpec, BoomMotion, BoomSpec, BoundaryModel, Case,
    DensityDiffusionModel, Floating, Line, Paddle, PressureGradient, Scheme, ViscosityModel,
    WaveInfo,
};
use sph_neighbours::Bounds;
use sph_physics::initial::set_hydrostatic_density;
use sph_physics::{
    flags, DampingZone, DensityDiffusion, FloatingBody, Integrator, Kind, NewParticle, Params,
    Particles, PhaseParams, PressureForm, Shifting, Tait, ViscosityKind, WallModel, FIXED_BODY,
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
    /// Reference point of the moment at rest (m): a paddle's bottom, a boom's waterline point.
    pub pivot: (f64, f64),
    /// The boom's shape at rest, for booms.
    pub boom: Option<Boom>,
    /// Its mass properties, if it floats (its motion is then the solver's).
    pub floating: Option<FloatingBody>,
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

impl Built {
    /// The built-in solver of this case with the kernel `kernel`, behind the [`Stepper`]
    /// trait (e.g. for [`crate::run_with_stepper`] with a backend that wraps it). Not generic,
    /// for the reason of [`Built::first_step`].
    ///
    /// [`Stepper`]: sph_physics::Stepper
    pub fn solver(&self, kernel: sph_kernels::KernelKind) -> Box<dyn sph_physics::Stepper + Send> {
        sph_kernels::with_kernel!(kernel, K => {
            Box::new(sph_physics::Solver::<K>::new(
                self.particles.clone(),
                self.params.clone(),
                self.limit,
            ))
        })
    }

    /// The first time step (s) of a run of this case with the kernel `kernel`, and the heap
    /// bytes per particle the solver then holds (what one evaluation allocated, plus the
    /// integrator's saved state, [`sph_physics::Integrator::saved_arrays`] f64). Not generic, so that a crate which asks (`sph
    /// check`) does not compile the pair loops again for every kernel and scheme.
    pub fn first_step(&self, kernel: sph_kernels::KernelKind) -> (f64, f64) {
        sph_kernels::with_kernel!(kernel, K => {
            let mut s: sph_physics::Solver<K> =
                sph_physics::Solver::new(self.particles.clone(), self.params.clone(), self.limit);
            let dt = s.initial_dt();
            let saved = 8 * self.params.integrator.saved_arrays();
            (dt, s.bytes_per_particle() + saved as f64)
        })
    }
}

/// Fluid lattice points (x, z, phase index) of the case's blocks, inside the walls: the
/// lattice of spacing `fluid.dx` anchored at `origin`, the last block containing a point
/// giving its phase.
pub fn fluid_points(case: &Case, walls: &WallSet, origin: (f64, f64)) -> Vec<(f64, f64, u8)> {
    let shapes: Vec<(Shape, u8)> = case
        .fluid
        .blocks
        .iter()
        .map(|b| (b.shape(), case.phase_index(b.phase())))
        .collect();
    fill_lattice(&shapes, walls, origin, case.fluid.dx)
}

/// Builds particles and parameters. The case must have been validated.
pub fn build(case: &Case) -> Built {
    let f = &case.fluid;
    let dx = f.dx;
    let walls = WallSet::new(case.wall_lines());
    let (wx0, wz0, wx1, wz1) = walls.bbox().unwrap_or((0.0, 0.0, 1.0, 1.0));
    let origin = (wx0, wz0);
    let layers = case.wall_layers();
    let fluid = fluid_points(case, &fluid_walls(case), origin);
    let column = FluidColumn::of(&fluid, dx);
    let c0 = reference_sound_speed(case, column.height);
    let params = params_of(case, c0, &column);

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
            ghost: (0.0, 0.0),
        });
    }
    let rho_ref = f.phases[0].rho0;
    for w in walls.particles(dx, layers) {
        ps.push(boundary_particle(&w, FIXED_BODY, rho_ref, dx));
    }
    let mut bodies = Vec::new();
    for paddle in &case.geometry.paddles {
        let b = paddle_body(case, paddle, bodies.len() as u16 + 1, layers, &mut ps);
        bodies.push(b);
    }
    for spec in &case.geometry.booms {
        let b = boom_body(case, spec, bodies.len() as u16 + 1, layers, &mut ps);
        bodies.push(b);
    }
    for spec in &case.geometry.bodies {
        let b = outline_body(case, spec, bodies.len() as u16 + 1, layers, &mut ps);
        bodies.push(b);
    }
    let motion = RigidBodies {
        laws: bodies.iter().map(|b| b.law.clone()).collect(),
    };
    let mut params = params;
    params.floating = bodies.iter().filter_map(|b| b.floating).collect();
    set_hydrostatic_density(&mut ps, &params, origin.0);

    let ext = (wx1 - wx0).max(wz1 - wz0);
    let margin = 0.5 * ext + 4.0 * f.kernel.support() * params.h;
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
        fluid_height: column.height,
        still_water_level: column.still_water_level,
        bodies,
        motion,
    }
}

/// Every wall the fluid lattice keeps clear of: the fixed walls, the paddles' faces and the
/// booms' outlines.
fn fluid_walls(case: &Case) -> WallSet {
    let mut all_lines = case.wall_lines();
    all_lines.extend(case.geometry.paddles.iter().map(|p| case.paddle_line(p)));
    all_lines.extend(
        case.geometry
            .booms
            .iter()
            .map(|b| case.boom_of(b).wall_line()),
    );
    all_lines.extend(
        case.geometry
            .bodies
            .iter()
            .map(|b| case.body_outline(b).wall_line()),
    );
    WallSet::new(all_lines)
}

/// The vertical extent of the fluid lattice.
struct FluidColumn {
    /// Height of the fluid (m): the depth of the c0 rule (0 without fluid).
    height: f64,
    /// The top of the fluid lattice (m): the still-water level (0 without fluid).
    still_water_level: f64,
}

impl FluidColumn {
    fn of(fluid: &[(f64, f64, u8)], dx: f64) -> Self {
        let (fz_min, fz_max) = fluid
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                (a.0.min(p.1), a.1.max(p.1))
            });
        if fluid.is_empty() {
            FluidColumn {
                height: 0.0,
                still_water_level: 0.0,
            }
        } else {
            FluidColumn {
                height: fz_max - fz_min + dx,
                still_water_level: fz_max + 0.5 * dx,
            }
        }
    }
}

/// c0 of phase 0 (m/s): `sound_speed.c0`, else coefficient · max(u_max, √(g d)) with d the
/// rule's depth (default: the fluid's height).
fn reference_sound_speed(case: &Case, fluid_height: f64) -> f64 {
    let s = &case.fluid.sound_speed;
    let depth = s.depth.unwrap_or(fluid_height);
    let g = case.gravity_magnitude();
    s.c0.unwrap_or_else(|| s.coefficient * s.u_max.max((g * depth).sqrt()))
}

/// The solver's parameters of a case whose phase-0 sound speed is `c0`.
fn params_of(case: &Case, c0: f64, column: &FluidColumn) -> Params {
    let f = &case.fluid;
    let rho_ref = f.phases[0].rho0;
    let phases: Vec<PhaseParams> = f
        .phases
        .iter()
        .map(|p| {
            let c = p.c0.unwrap_or(c0 * (rho_ref / p.rho0).sqrt());
            PhaseParams {
                name: p.name.clone(),
                eos: Tait::new(p.rho0, c, p.gamma, background_pressure(case)),
                mu: p.mu,
            }
        })
        .collect();
    Params {
        dx: f.dx,
        h: f.h_factor * f.dx,
        gravity: case.gravity,
        phases,
        viscosity: match f.viscosity.model {
            ViscosityModel::Artificial => ViscosityKind::Artificial {
                alpha: f.viscosity.alpha,
            },
            ViscosityModel::Laminar => ViscosityKind::Laminar,
        },
        walls: match case.geometry.boundary {
            // δ⁺-SPH's walls are the modified dynamic ones (docs/validation.md, "Modified
            // dynamic walls": better on every case measured)
            BoundaryModel::Dynamic if case.scheme == Scheme::DeltaPlusSph => {
                WallModel::ModifiedDynamic
            }
            BoundaryModel::Dynamic => WallModel::Dynamic,
            BoundaryModel::ModifiedDynamic => WallModel::ModifiedDynamic,
            BoundaryModel::Repulsive => WallModel::Repulsive {
                still_water_level: column.still_water_level,
                depth: column.height,
            },
        },
        cfl: case.time.cfl,
        integrator: match case.time.integrator {
            sph_case::schema::Integrator::PredictorCorrector => Integrator::PredictorCorrector,
            sph_case::schema::Integrator::Verlet { euler_every } => {
                Integrator::Verlet { euler_every }
            }
            sph_case::schema::Integrator::DualCriteria {
                euler_every,
                advective_cfl,
            } => Integrator::DualCriteria {
                euler_every,
                advective_cfl,
            },
        },
        dt_max: case.time.dt_max.unwrap_or(f64::INFINITY),
        shepard_interval: f.shepard_interval,
        surface_tension: f.surface_tension,
        density_diffusion: match f.density_diffusion.model {
            DensityDiffusionModel::Off if case.scheme == Scheme::DeltaPlusSph => {
                DensityDiffusion::Fourtakas {
                    delta: f.density_diffusion.delta,
                }
            }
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
        shifting: match case.scheme {
            Scheme::Paper2018 => Shifting::Off,
            Scheme::DeltaPlusSph => Shifting::Sun2017,
        },
        pressure_form: pressure_form(case),
        // On by default in both schemes: without it the waves keep more height and the dam
        // break's front runs ahead (docs/validation.md, "The walls' artificial viscosity")
        artificial_viscosity_at_walls: f.viscosity.at_walls,
        floating: Vec::new(),
    }
}

/// The pressure gradient's form: the case's `fluid.pressure_gradient`, else the scheme's
/// (symmetric under `Paper2018`, tensile control under `DeltaPlusSph`).
fn pressure_form(case: &Case) -> PressureForm {
    let form = case.fluid.pressure_gradient.unwrap_or(match case.scheme {
        Scheme::Paper2018 => PressureGradient::Symmetric,
        Scheme::DeltaPlusSph => PressureGradient::TensileControl,
    });
    match form {
        PressureGradient::Symmetric => PressureForm::Symmetric,
        PressureGradient::TensileControl => PressureForm::TensileControl,
        PressureGradient::Difference => PressureForm::Difference,
    }
}

/// The background pressure P_b of the equation of state (Pa): the case's under `Paper2018`;
/// none under `DeltaPlusSph`, whose shifting and tensile control keep the particles ordered
/// where pressures are negative, so that no absolute pressure enters the momentum equation
/// (one rule for every case, closed box or free surface; docs/validation.md, "Schemes").
fn background_pressure(case: &Case) -> f64 {
    match case.scheme {
        Scheme::Paper2018 => case.fluid.background_pressure,
        Scheme::DeltaPlusSph => 0.0,
    }
}

/// A boundary particle of `body` at a wall particle's position, at the reference density.
fn boundary_particle(w: &WallParticle, body: u16, rho_ref: f64, dx: f64) -> NewParticle {
    NewParticle {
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
        ghost: (w.ghost.x, w.ghost.y),
    }
}

/// Pushes `walls` onto `ps` as the boundary particles of `body`.
fn push_body(
    ps: &mut Particles,
    walls: impl IntoIterator<Item = WallParticle>,
    body: u16,
    rho_ref: f64,
    dx: f64,
) {
    for w in walls {
        ps.push(boundary_particle(&w, body, rho_ref, dx));
    }
}

/// A paddle's particles (pushed onto `ps` as body `body`) and its body record.
fn paddle_body(
    case: &Case,
    paddle: &Paddle,
    body: u16,
    layers: u32,
    ps: &mut Particles,
) -> BuiltBody {
    let dx = case.fluid.dx;
    let rho_ref = case.fluid.phases[0].rho0;
    let (z0, _) = case.paddle_extent(paddle);
    let g = case.gravity_magnitude();
    let (law, info) = paddle_law(paddle, case.paddle_depth(paddle), g)
        .unwrap_or_else(|e| panic!("paddle `{}`: {e} (the case was not validated)", paddle.name));
    let walls = WallSet::new(vec![case.paddle_line(paddle)]).particles(dx, layers);
    // the bed's particles are below the paddle's bottom
    let own = walls.into_iter().filter(|w| w.pos.y > z0);
    push_body(ps, own, body, rho_ref, dx);
    BuiltBody {
        name: paddle.name.clone(),
        law: BodyLaw::Piston(law),
        wave: Some(info),
        pivot: (paddle.x, z0),
        boom: None,
        floating: None,
    }
}

/// A boom's particles (pushed onto `ps` as body `body`) and its body record.
fn boom_body(
    case: &Case,
    spec: &BoomSpec,
    body: u16,
    layers: u32,
    ps: &mut Particles,
) -> BuiltBody {
    let dx = case.fluid.dx;
    let rho_ref = case.fluid.phases[0].rho0;
    let boom = case.boom_of(spec);
    push_body(ps, boom.particles(dx, layers), body, rho_ref, dx);
    let (law, floating) = match &spec.motion {
        BoomMotion::Fixed => (BodyLaw::Fixed, None),
        BoomMotion::Towed { speed } => (
            BodyLaw::Towed {
                vx: *speed,
                vz: 0.0,
            },
            None,
        ),
        BoomMotion::Floating(f) => floating_law(f, &case.boom_outline(spec), body),
    };
    BuiltBody {
        name: spec.name.clone(),
        law,
        wave: None,
        pivot: (boom.x, boom.waterline),
        boom: Some(boom),
        floating,
    }
}

/// A body of `geometry.bodies` (pushed onto `ps` as body `body`) and its body record; the
/// pivot of its moment is its centroid at rest.
fn outline_body(
    case: &Case,
    spec: &BodySpec,
    body: u16,
    layers: u32,
    ps: &mut Particles,
) -> BuiltBody {
    let dx = case.fluid.dx;
    let rho_ref = case.fluid.phases[0].rho0;
    let outline = case.body_outline(spec);
    push_body(ps, outline.particles(dx, layers), body, rho_ref, dx);
    let (law, floating) = match &spec.motion {
        BodyMotionSpec::Fixed => (BodyLaw::Fixed, None),
        BodyMotionSpec::Towed { vx, vz } => (BodyLaw::Towed { vx: *vx, vz: *vz }, None),
        BodyMotionSpec::Floating(f) => floating_law(f, &outline, body),
    };
    BuiltBody {
        name: spec.name.clone(),
        law,
        wave: None,
        pivot: outline.centroid(),
        boom: None,
        floating,
    }
}

/// The law (its lines) and mass properties of floating body `body` over `outline`.
fn floating_law(f: &Floating, outline: &Outline, body: u16) -> (BodyLaw, Option<FloatingBody>) {
    let m = f.mass_properties(outline);
    let lines = f
        .lines
        .iter()
        .map(|l| match *l {
            Line::Elastic {
                at,
                anchor,
                length,
                stiffness,
                speed,
            } => MooringLine::Elastic {
                at,
                anchor,
                length,
                stiffness,
                speed,
            },
            Line::Catenary {
                at,
                anchor,
                length,
                weight,
                stiffness,
            } => MooringLine::Catenary {
                at,
                anchor,
                length,
                weight,
                stiffness,
            },
        })
        .collect();
    let fb = FloatingBody {
        body,
        mass: m.mass,
        inertia: m.inertia,
        cog0: m.cog,
        free: [f.surge, f.heave, f.pitch],
    };
    (BodyLaw::Floating(lines), Some(fb))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_case::load_case;

    /// The hydrostatic tank of `cases/`, coarsened to dx = 0.1 m, with `sets` applied.
    fn tank(sets: &[&str]) -> Built {
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../cases/hydrostatic.ron");
        let mut all = vec!["fluid.dx=0.1".to_string()];
        all.extend(sets.iter().map(|s| s.to_string()));
        let case = load_case(std::path::Path::new(file), &all).expect("the hydrostatic case");
        build(&case)
    }

    #[test]
    fn the_schemes_pick_their_wall_models() {
        assert_eq!(tank(&[]).params.walls, WallModel::Dynamic);
        let dp = tank(&["scheme=DeltaPlusSph"]).params.walls;
        assert_eq!(dp, WallModel::ModifiedDynamic);
        let asked = tank(&["geometry.boundary=ModifiedDynamic"]).params.walls;
        assert_eq!(asked, WallModel::ModifiedDynamic);
    }

    #[test]
    fn every_wall_particle_has_its_ghost_node_in_front_of_the_walls() {
        let b = tank(&[]);
        let ps = &b.particles;
        let mut walls = 0;
        for i in 0..ps.len() {
            if ps.kind[i] != Kind::Boundary {
                continue;
            }
            walls += 1;
            let k = ps.by_id(ps.id[i]);
            let g = nalgebra::Point2::new(ps.x[i] + ps.gx[k], ps.z[i] + ps.gz[k]);
            let q = b.walls.query(g).unwrap();
            assert!(q.fluid_side && q.distance > 0.0, "particle {i} ghost {g:?}");
        }
        assert!(walls > 100);
    }
}
