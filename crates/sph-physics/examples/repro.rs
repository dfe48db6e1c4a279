//! Reproducibility harness: builds small cases in code, runs them a fixed number of steps and
//! prints a bitwise hash of the final state (x, z, vx, vz, ρ, P by particle id) and the wall
//! time, so that a refactor of the pair loop can be checked bit for bit against the original
//! code and timed.
//!
//! ```text
//! cargo run -p sph-physics --release --example repro -- [STEPS] [OUT_DIR]
//! RAYON_NUM_THREADS=1 cargo run -p sph-physics --release --example repro
//! ```
//!
//! Cases: (a) single-phase dam break, dynamic walls, artificial viscosity, Shepard every 30
//! steps, Fourtakas density diffusion (and a Molteni–Colagrossi variant with a free-slip
//! wall, one with a moving piston and no diffusion, and that one with modified dynamic walls,
//! English et al. 2021); (b) two-phase water + oil drop,
//! laminar viscosity, interface term, Morris surface tension, with repulsive walls and with
//! dynamic walls.

use sph_kernels::{Kernel, WendlandC2};
use sph_neighbours::Bounds;
use sph_physics::{
    flags, BodyMotion, DensityDiffusion, Kind, NewParticle, Params, Particles, PhaseParams, Solver,
    Tait, ViscosityKind, WallModel, FIXED_BODY,
};
use std::io::Write;

const DX: f64 = 0.01;

fn phase(name: &str, rho0: f64, c0: f64, mu: f64, pb: f64) -> PhaseParams {
    PhaseParams {
        name: name.into(),
        eos: Tait::new(rho0, c0, 7.0, pb),
        mu,
    }
}

fn fluid(x: f64, z: f64, rho: f64, ph: u8) -> NewParticle {
    NewParticle {
        x,
        z,
        vx: 0.0,
        vz: 0.0,
        rho,
        mass: rho * DX * DX,
        phase: ph,
        kind: Kind::Fluid,
        flags: 0,
        body: 0,
        normal: (0.0, 0.0),
        ghost: (0.0, 0.0),
    }
}

fn wall(x: f64, z: f64, rho: f64, normal: (f64, f64), fl: u8) -> NewParticle {
    NewParticle {
        kind: Kind::Boundary,
        body: FIXED_BODY,
        normal,
        flags: fl,
        ..fluid(x, z, rho, 0)
    }
}

/// Walls of a box [0, nx·DX] × [0, nz·DX]: `layers` layers outside it (one layer on the box
/// edge with normals if `layers == 0`). Free-slip flag on the right wall if `slip`.
fn box_walls(ps: &mut Particles, nx: i32, nz: i32, layers: i32, rho: f64, slip: bool) {
    if layers == 0 {
        for i in 0..=nx {
            ps.push(wall(i as f64 * DX, 0.0, rho, (0.0, 1.0), 0));
        }
        for k in 1..=nz {
            ps.push(wall(0.0, k as f64 * DX, rho, (1.0, 0.0), 0));
            ps.push(wall(nx as f64 * DX, k as f64 * DX, rho, (-1.0, 0.0), 0));
        }
        return;
    }
    for i in -layers..nx + layers {
        for k in -layers..nz {
            let inside = (0..nx).contains(&i) && k >= 0;
            if inside {
                continue;
            }
            let fl = if slip && i >= nx { flags::FREE_SLIP } else { 0 };
            let (x, z) = ((i as f64 + 0.5) * DX, (k as f64 + 0.5) * DX);
            // the ghost node: the mirror image through the nearest point of the box
            let (nx_, nz_) = (x.clamp(0.0, nx as f64 * DX), z.max(0.0));
            ps.push(NewParticle {
                ghost: (2.0 * (nx_ - x), 2.0 * (nz_ - z)),
                ..wall(x, z, rho, (0.0, 0.0), fl)
            });
        }
    }
}

fn limit(nx: i32, nz: i32) -> Bounds {
    Bounds {
        xmin: -0.1,
        zmin: -0.1,
        xmax: nx as f64 * DX + 0.1,
        zmax: nz as f64 * DX + 0.1,
    }
}

/// A piston: body 1 oscillates in x with amplitude 3 mm and period 0.05 s.
struct Piston;

impl BodyMotion for Piston {
    fn state(&self, body: u16, x0: f64, z0: f64, t: f64) -> [f64; 4] {
        if body != 1 {
            return [x0, z0, 0.0, 0.0];
        }
        let (a, w) = (0.003, 2.0 * std::f64::consts::PI / 0.05);
        [x0 + a * (w * t).sin(), z0, a * w * (w * t).cos(), 0.0]
    }
}

fn dam_break(ddt: DensityDiffusion, slip: bool, paddle: bool) -> Solver<WendlandC2> {
    let water = phase("water", 1000.0, 20.0, 1e-3, 0.0);
    let mut ps = Particles::default();
    let (nx, nz) = (60, 40);
    for i in 0..25 {
        for k in 0..30 {
            ps.push(fluid(
                (i as f64 + 0.5) * DX,
                (k as f64 + 0.5) * DX,
                1000.0,
                0,
            ));
        }
    }
    box_walls(&mut ps, nx, nz, 3, 1000.0, slip);
    if paddle {
        // The left wall's three layers above the floor become a moving piston (body 1).
        for i in 0..ps.len() {
            if ps.kind[i] == Kind::Boundary && ps.x[i] < 0.0 && ps.z[i] > 0.0 {
                ps.body[i] = 1;
            }
        }
    }
    let params = Params {
        dx: DX,
        h: 1.3 * DX,
        gravity: (0.0, -9.81),
        phases: vec![water],
        viscosity: ViscosityKind::Artificial { alpha: 0.1 },
        walls: WallModel::Dynamic,
        cfl: 0.2,
        dt_max: f64::INFINITY,
        shepard_interval: 30,
        density_diffusion: ddt,
        surface_tension: None,
        damping: vec![],
        shifting: sph_physics::Shifting::Off,
        pressure_form: sph_physics::PressureForm::Symmetric,
        artificial_viscosity_at_walls: true,
        integrator: Default::default(),
        floating: Vec::new(),
    };
    sph_physics::initial::set_hydrostatic_density(&mut ps, &params, 0.0);
    Solver::new(ps, params, limit(nx, nz))
}

fn two_phase(repulsive: bool) -> Solver<WendlandC2> {
    let water = phase("water", 1000.0, 15.0, 1e-2, 100.0);
    let oil = phase("oil", 800.0, 15.0, 5e-2, 100.0);
    let mut ps = Particles::default();
    let (nx, nz) = (40, 40);
    let (cx, cz, r) = (0.2, 0.18, 0.08);
    for i in 0..nx {
        for k in 0..30 {
            let (x, z) = ((i as f64 + 0.5) * DX, (k as f64 + 0.5) * DX);
            let inside = (x - cx).powi(2) + (z - cz).powi(2) < r * r;
            let (rho, ph) = if inside { (800.0, 1) } else { (1000.0, 0) };
            ps.push(fluid(x, z, rho, ph));
        }
    }
    let walls = if repulsive {
        WallModel::Repulsive {
            still_water_level: 0.3,
            depth: 0.3,
        }
    } else {
        WallModel::Dynamic
    };
    box_walls(
        &mut ps,
        nx,
        nz,
        if repulsive { 0 } else { 3 },
        1000.0,
        false,
    );
    let params = Params {
        dx: DX,
        h: 1.3 * DX,
        gravity: (0.0, -9.81),
        phases: vec![water, oil],
        viscosity: ViscosityKind::Laminar,
        walls,
        cfl: 0.2,
        dt_max: f64::INFINITY,
        shepard_interval: 0,
        density_diffusion: DensityDiffusion::None,
        surface_tension: Some(0.5),
        damping: vec![],
        shifting: sph_physics::Shifting::Off,
        pressure_form: sph_physics::PressureForm::Symmetric,
        artificial_viscosity_at_walls: true,
        integrator: Default::default(),
        floating: Vec::new(),
    };
    sph_physics::initial::set_hydrostatic_density(&mut ps, &params, 0.0);
    Solver::new(ps, params, limit(nx, nz))
}

/// FNV-1a over the bits of the state, particles in id order.
fn hash<K: Kernel>(s: &Solver<K>) -> u64 {
    let ps = &s.particles;
    let mut order: Vec<usize> = (0..ps.len()).collect();
    order.sort_by_key(|&i| ps.id[i]);
    let mut h: u64 = 0xcbf29ce484222325;
    for &i in &order {
        for v in [ps.x[i], ps.z[i], ps.vx[i], ps.vz[i], ps.rho[i], ps.p[i]] {
            for b in v.to_bits().to_le_bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x100000001b3);
            }
        }
    }
    h ^ s.time.to_bits()
}

fn dump<K: Kernel>(s: &Solver<K>, path: &std::path::Path) {
    let ps = &s.particles;
    let mut order: Vec<usize> = (0..ps.len()).collect();
    order.sort_by_key(|&i| ps.id[i]);
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    for &i in &order {
        let v = [ps.x[i], ps.z[i], ps.vx[i], ps.vz[i], ps.rho[i], ps.p[i]];
        let line: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
        writeln!(f, "{} {}", ps.id[i], line.join(" ")).unwrap();
    }
}

/// A case's name and builder.
type Builder = Box<dyn Fn() -> Solver<WendlandC2>>;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let steps: u64 = args.get(1).map_or(300, |s| s.parse().unwrap());
    let out = args.get(2).map(std::path::PathBuf::from);
    let cases: Vec<(&str, Builder)> = vec![
        (
            "dam_fourtakas",
            Box::new(|| dam_break(DensityDiffusion::Fourtakas { delta: 0.1 }, false, false)),
        ),
        (
            "dam_molteni_slip",
            Box::new(|| {
                dam_break(
                    DensityDiffusion::MolteniColagrossi { delta: 0.1 },
                    true,
                    false,
                )
            }),
        ),
        (
            "dam_piston_no_ddt",
            Box::new(|| dam_break(DensityDiffusion::None, false, true)),
        ),
        (
            "dam_piston_mdbc",
            Box::new(|| {
                let mut s = dam_break(DensityDiffusion::None, false, true);
                s.params.walls = WallModel::ModifiedDynamic;
                s
            }),
        ),
        ("two_phase_repulsive", Box::new(|| two_phase(true))),
        ("two_phase_dynamic", Box::new(|| two_phase(false))),
    ];
    let mut total = 0.0;
    for (name, make) in cases {
        let mut s = make();
        let t0 = std::time::Instant::now();
        for _ in 0..steps {
            s.step(&Piston);
        }
        let secs = t0.elapsed().as_secs_f64();
        total += secs;
        println!(
            "{name:22} n={:5} steps={steps} t={:.6e} hash={:016x} wall={secs:.3}s",
            s.particles.len(),
            s.time,
            hash(&s)
        );
        if let Some(dir) = &out {
            std::fs::create_dir_all(dir).unwrap();
            dump(&s, &dir.join(format!("{name}.txt")));
        }
    }
    println!("total wall {total:.3}s");
}
