//! The size of a run, estimated from the case alone before anything is built: particles,
//! wall layers, cells, memory, time steps and output frames; and the [`Limits`] beyond which
//! `sph check` and `sph run` refuse a case (unless `--allow-large`).
//!
//! Every figure is computed in `f64` from the case's numbers, so no count can overflow: a
//! tank at x = 10¹² m gives ~10²⁶ cells, which the limit refuses, instead of an allocation
//! that aborts the program.

use crate::schema::{Case, ViscosityModel};
use crate::validate::FieldError;

/// Bytes per particle of a run: the particle arrays, the integrator's saved state, the rates,
/// the packed neighbour records and the cell list's per-particle buffers (`sph check` of the
/// shipped cases measures 180 to 260 bytes a particle after one evaluation, the cell starts
/// included; the figure is kept above that for the output buffers and the checkpoint's).
pub const BYTES_PER_PARTICLE: f64 = 350.0;

/// Bytes per cell of the cell grid (its `u32` cell start).
pub const BYTES_PER_CELL: f64 = 4.0;

/// Cells per neighbour radius of the solver's grid (`sph_physics::solver::CELL_REACH`).
const CELL_REACH: f64 = 2.0;

/// Particle and cell counts the program cannot hold at all, whatever the limits: particle
/// and cell indices are 32-bit.
pub const HARD_MAX_COUNT: f64 = u32::MAX as f64;

/// Which term sets the estimated time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepLimit {
    /// The acoustic (CFL) limit C·h/c0.
    Acoustic,
    /// The body-force limit C·√(h/|g|).
    Gravity,
    /// The laminar viscous limit 0.125 h²/ν of the phase at this index.
    Viscous(usize),
    /// The capillary limit 0.25 √(ρ_min h³/(2πσ)).
    Capillary,
    /// `time.dt_max`.
    DtMax,
}

impl StepLimit {
    /// A short description for messages.
    pub fn describe(self) -> &'static str {
        match self {
            StepLimit::Acoustic => "the acoustic limit C·h/c0",
            StepLimit::Gravity => "the body-force limit C·√(h/|g|)",
            StepLimit::Viscous(_) => "the viscous limit 0.125·h²/ν",
            StepLimit::Capillary => "the capillary limit 0.25·√(ρ h³/(2πσ))",
            StepLimit::DtMax => "time.dt_max",
        }
    }
}

/// The size of a run of a case, from the case alone.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Fluid particles of each block (its area / Δx²; overlaps are counted twice).
    pub fluid_per_block: Vec<f64>,
    /// All fluid particles.
    pub fluid_particles: f64,
    /// Wall particles of each fixed wall of `geometry.walls`.
    pub wall_per_wall: Vec<f64>,
    /// Boundary particles of each paddle.
    pub paddle_particles: Vec<f64>,
    /// Boundary particles of each boom, then of each body of `geometry.bodies`.
    pub boom_particles: Vec<f64>,
    /// All boundary particles (walls, paddles and booms).
    pub boundary_particles: f64,
    /// Wall particle layers.
    pub layers: u32,
    /// Smoothing length h (m).
    pub h: f64,
    /// Cells of the neighbour grid (the walls' box with the solver's margin, cells of
    /// support·h/2).
    pub cells: f64,
    /// Memory of the run (bytes).
    pub memory_bytes: f64,
    /// The largest speed of sound of the phases (m/s).
    pub c0_max: f64,
    /// The first time step (s), from the case's limits with the fluid at rest.
    pub dt: f64,
    /// The term that sets [`Estimate::dt`].
    pub dt_limit: StepLimit,
    /// Time steps to `time.end` at [`Estimate::dt`].
    pub steps: f64,
    /// VTU frames written (0 when they are off).
    pub vtu_frames: f64,
    /// Rows of the diagnostics tables.
    pub diagnostics_rows: f64,
}

impl Estimate {
    /// The estimate of a validated case (for a case that is not valid the figures may be
    /// NaN or infinite, never a panic).
    pub fn of(case: &Case) -> Estimate {
        let f = &case.fluid;
        let dx = f.dx;
        let h = f.h_factor * dx;
        let layers = case.wall_layers();
        let nl = layers as f64;
        let fluid_per_block: Vec<f64> = f.blocks.iter().map(|b| b.area() / (dx * dx)).collect();
        let fluid_particles = fluid_per_block.iter().sum();
        // a line of length L gives ⌈L/Δx⌉ particles a layer, and each of its joined ends
        // up to layers + 1 more
        let line_particles = |points: &[nalgebra::Point2<f64>]| -> f64 {
            points
                .windows(2)
                .map(|p| nl * ((p[1] - p[0]).norm() / dx + 2.0 * (nl + 1.0)))
                .sum()
        };
        let wall_per_wall: Vec<f64> = case
            .geometry
            .walls
            .iter()
            .map(|w| w.lines().iter().map(|l| line_particles(&l.points)).sum())
            .collect();
        let paddle_particles: Vec<f64> = case
            .geometry
            .paddles
            .iter()
            .map(|p| line_particles(&case.paddle_line(p).points))
            .collect();
        let boom_particles: Vec<f64> = case
            .geometry
            .booms
            .iter()
            .map(|b| line_particles(&case.boom_of(b).wall_line().points))
            .chain(
                case.geometry
                    .bodies
                    .iter()
                    .map(|b| line_particles(&case.body_outline(b).wall_line().points)),
            )
            .collect();
        let boundary_particles = wall_per_wall.iter().sum::<f64>()
            + paddle_particles.iter().sum::<f64>()
            + boom_particles.iter().sum::<f64>();
        let cells = cell_count(case, h);
        let memory_bytes =
            (fluid_particles + boundary_particles) * BYTES_PER_PARTICLE + cells * BYTES_PER_CELL;
        let c0_max = case.phase_sound_speeds().into_iter().fold(0.0_f64, |a, c| {
            if c.is_nan() {
                c
            } else {
                a.max(c)
            }
        });
        let (dt, dt_limit) = first_step(case, h, c0_max);
        let end = case.time.end;
        let vtu_frames = match case.output.vtu_interval {
            Some(0.0) => 0.0,
            Some(v) => (end / v).floor() + 1.0,
            None => 51.0,
        };
        let diagnostics_rows = case
            .output
            .diagnostics_interval
            .map_or(201.0, |v| (end / v).floor() + 1.0);
        Estimate {
            fluid_per_block,
            fluid_particles,
            wall_per_wall,
            paddle_particles,
            boom_particles,
            boundary_particles,
            layers,
            h,
            cells,
            memory_bytes,
            c0_max,
            dt,
            dt_limit,
            steps: end / dt,
            vtu_frames,
            diagnostics_rows,
        }
    }

    /// All particles.
    pub fn particles(&self) -> f64 {
        self.fluid_particles + self.boundary_particles
    }

    /// The estimate as one line for `sph check`.
    pub fn render(&self) -> String {
        format!(
            "estimate    ~{} fluid + ~{} boundary particles, ~{} cells, ~{:.1} MiB, ~{} steps \
             (dt ~{:.3e} s, {}), {} VTU frames, {} diagnostics rows",
            count(self.fluid_particles),
            count(self.boundary_particles),
            count(self.cells),
            self.memory_bytes / MIB,
            count(self.steps),
            self.dt,
            self.dt_limit.describe(),
            count(self.vtu_frames),
            count(self.diagnostics_rows),
        )
    }

    /// The errors of a case whose run would exceed `limits`, each naming the field that drives
    /// the figure, the figure and the limit; empty if the run fits.
    pub fn refusals(&self, case: &Case, limits: &Limits) -> Vec<FieldError> {
        let mut out = Vec::new();
        let lift = |flag: &str| {
            if limits.lifted {
                // under `--allow-large` only a limit given on the command line is finite
                format!(" (set by `{flag}`)")
            } else {
                format!(" (`{flag}` raises this limit, `--allow-large` lifts it)")
            }
        };
        let n = self.particles();
        if !within(n, HARD_MAX_COUNT) {
            out.push(FieldError::new(
                self.particle_driver(case),
                format!(
                    "expected at most {} particles (32-bit particle indices; not lifted by \
                     `--allow-large`), found ~{} ({})",
                    count(HARD_MAX_COUNT),
                    count(n),
                    self.breakdown(case)
                ),
            ));
        } else if !within(self.memory_bytes, limits.memory_bytes) {
            let field = if self.cells * BYTES_PER_CELL > n * BYTES_PER_PARTICLE {
                self.cell_driver(case)
            } else {
                self.particle_driver(case)
            };
            out.push(FieldError::new(
                field,
                format!(
                    "expected a run that fits in {:.0} MiB of memory ({}{}), found ~{:.0} \
                     MiB: {}, ~{} cells",
                    limits.memory_bytes / MIB,
                    limits.memory_source,
                    if limits.lifted {
                        ""
                    } else {
                        "; `--max-memory` raises this limit, `--allow-large` lifts it"
                    },
                    self.memory_bytes / MIB,
                    self.breakdown(case),
                    count(self.cells)
                ),
            ));
        }
        if !within(self.cells, HARD_MAX_COUNT.min(limits.cells)) && out.is_empty() {
            out.push(FieldError::new(
                self.cell_driver(case),
                format!(
                    "expected a neighbour grid of at most {} cells{}, found ~{} (the walls' box \
                     with its margin, in cells of support·h/2 = {} m)",
                    count(HARD_MAX_COUNT.min(limits.cells)),
                    if limits.cells < HARD_MAX_COUNT {
                        lift("--max-cells")
                    } else {
                        " (not lifted by `--allow-large`)".to_string()
                    },
                    count(self.cells),
                    crate::validate::num(case.fluid.kernel.support() * self.h / CELL_REACH)
                ),
            ));
        }
        if !within(self.steps, limits.steps) {
            out.push(FieldError::new(
                self.step_driver(case),
                format!(
                    "expected at most {} time steps{}, found ~{}: time.end = {} s at \
                     dt ~ {:.3e} s ({})",
                    count(limits.steps),
                    lift("--max-steps"),
                    count(self.steps),
                    crate::validate::num(case.time.end),
                    self.dt,
                    self.dt_limit.describe()
                ),
            ));
        }
        if !within(self.vtu_frames, limits.vtu_frames) {
            out.push(FieldError::new(
                "output.vtu_interval",
                format!(
                    "expected at most {} VTU frames{}, found {} (time.end = {} s every {} s)",
                    count(limits.vtu_frames),
                    lift("--max-vtu-frames"),
                    count(self.vtu_frames),
                    crate::validate::num(case.time.end),
                    crate::validate::num(case.output.vtu_interval.unwrap_or(0.0))
                ),
            ));
        }
        if !within(self.diagnostics_rows, limits.diagnostics_rows) {
            out.push(FieldError::new(
                "output.diagnostics_interval",
                format!(
                    "expected at most {} diagnostics rows{}, found {} (time.end = {} s every \
                     {} s)",
                    count(limits.diagnostics_rows),
                    lift("--max-diagnostics-rows"),
                    count(self.diagnostics_rows),
                    crate::validate::num(case.time.end),
                    crate::validate::num(case.output.diagnostics_interval.unwrap_or(0.0))
                ),
            ));
        }
        out
    }

    /// "~N fluid (dx = ...) + ~M boundary particles in L layers".
    fn breakdown(&self, case: &Case) -> String {
        format!(
            "~{} fluid particles at dx = {} m + ~{} boundary particles in {} layers",
            count(self.fluid_particles),
            crate::validate::num(case.fluid.dx),
            count(self.boundary_particles),
            self.layers
        )
    }

    /// The field that drives the particle count: `fluid.dx` when the fluid dominates, else
    /// `geometry.layers` when it is written, else the largest wall, paddle or boom.
    fn particle_driver(&self, case: &Case) -> String {
        if self.fluid_particles >= self.boundary_particles || self.boundary_particles.is_nan() {
            return "fluid.dx".into();
        }
        let default_layers = case.default_wall_layers();
        if case.geometry.layers.is_some_and(|l| l > default_layers) {
            return "geometry.layers".into();
        }
        let parts = [
            ("geometry.walls", &self.wall_per_wall),
            ("geometry.paddles", &self.paddle_particles),
            ("geometry.booms", &self.boom_particles),
        ];
        let mut best = ("fluid.dx".to_string(), -1.0);
        for (name, v) in parts {
            for (i, &n) in v.iter().enumerate() {
                if n > best.1 {
                    best = (format!("{name}.{i}"), n);
                }
            }
        }
        best.0
    }

    /// The field that drives the cell count: a wall far from the fluid when the walls' box is
    /// over 100 times the blocks' box, else `fluid.h_factor` when h < Δx, else `fluid.dx`.
    fn cell_driver(&self, case: &Case) -> String {
        let blocks = case
            .fluid
            .blocks
            .iter()
            .map(|b| b.bbox())
            .reduce(|a, b| (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3)));
        let walls: Vec<(f64, f64, f64, f64)> = case
            .geometry
            .walls
            .iter()
            .enumerate()
            .map(|(i, _)| wall_box(case, i))
            .collect();
        if let (Some(b), Some(all)) = (
            blocks,
            walls
                .iter()
                .copied()
                .reduce(|a, b| (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3))),
        ) {
            let area = |r: (f64, f64, f64, f64)| (r.2 - r.0).max(0.0) * (r.3 - r.1).max(0.0);
            if !within(area(all), 100.0 * area(b)) {
                // the wall farthest from the blocks
                let far = |w: &(f64, f64, f64, f64)| {
                    let dx = (b.0 - w.2).max(w.0 - b.2).max(0.0);
                    let dz = (b.1 - w.3).max(w.1 - b.3).max(0.0);
                    let span = (w.2 - w.0).max(w.3 - w.1);
                    dx.max(dz).max(span)
                };
                let (i, _) = walls.iter().enumerate().fold((0, -1.0), |acc, (i, w)| {
                    let d = far(w);
                    if d > acc.1 || d.is_nan() {
                        (i, d)
                    } else {
                        acc
                    }
                });
                return format!("geometry.walls.{i}");
            }
        }
        if case.fluid.h_factor < 1.0 {
            "fluid.h_factor".into()
        } else {
            "fluid.dx".into()
        }
    }

    /// The field that drives the step count: the term that sets dt when the case sets it
    /// explicitly (σ, μ, dt_max, an explicit c0), else `time.end`.
    fn step_driver(&self, case: &Case) -> String {
        match self.dt_limit {
            StepLimit::Capillary => "fluid.surface_tension".into(),
            StepLimit::Viscous(k) => format!("fluid.phases.{k}.mu"),
            StepLimit::DtMax => "time.dt_max".into(),
            StepLimit::Gravity => "gravity".into(),
            StepLimit::Acoustic => {
                let speeds = case.phase_sound_speeds();
                let k = speeds
                    .iter()
                    .enumerate()
                    .fold(
                        (0, f64::NEG_INFINITY),
                        |a, (i, &c)| {
                            if c > a.1 {
                                (i, c)
                            } else {
                                a
                            }
                        },
                    )
                    .0;
                if case.fluid.phases.get(k).is_some_and(|p| p.c0.is_some()) {
                    format!("fluid.phases.{k}.c0")
                } else if case.fluid.sound_speed.c0.is_some() {
                    "fluid.sound_speed.c0".into()
                } else {
                    "time.end".into()
                }
            }
        }
    }
}

/// The bounding box (x0, z0, x1, z1) of wall `i` (m).
fn wall_box(case: &Case, i: usize) -> (f64, f64, f64, f64) {
    match &case.geometry.walls[i] {
        crate::schema::Wall::Tank {
            x0,
            z0,
            width,
            height,
            ..
        } => (*x0, *z0, x0 + width, z0 + height),
        crate::schema::Wall::Polyline { points, .. } => points.iter().fold(
            (
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ),
            |a, p| (a.0.min(p.0), a.1.min(p.1), a.2.max(p.0), a.3.max(p.1)),
        ),
    }
}

/// The cells of the solver's grid: the walls' box grown on every side by half its larger
/// extent plus 4·support·h (`sph_sim::build`), in cells of support·h/2.
fn cell_count(case: &Case, h: f64) -> f64 {
    let n = case.geometry.walls.len();
    if n == 0 {
        return 0.0;
    }
    let b = (0..n).map(|i| wall_box(case, i)).fold(
        (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ),
        |a, w| (a.0.min(w.0), a.1.min(w.1), a.2.max(w.2), a.3.max(w.3)),
    );
    let support = case.fluid.kernel.support();
    let ext = (b.2 - b.0).max(b.3 - b.1);
    let margin = 0.5 * ext + 4.0 * support * h;
    let cell = support * h / CELL_REACH;
    let nx = ((b.2 - b.0 + 2.0 * margin) / cell).floor() + 1.0;
    let nz = ((b.3 - b.1 + 2.0 * margin) / cell).floor() + 1.0;
    nx * nz
}

/// The first time step (s) with the fluid at rest (accelerations |g|, no viscous speed) and
/// the term that sets it, as `sph_physics::monaghan1989::time_step` takes it.
fn first_step(case: &Case, h: f64, c0_max: f64) -> (f64, StepLimit) {
    let f = &case.fluid;
    let cfl = case.time.cfl;
    let mut best = (cfl * h / c0_max, StepLimit::Acoustic);
    let mut take = |dt: f64, why: StepLimit| {
        if dt < best.0 || dt.is_nan() {
            best = (dt, why);
        }
    };
    let g = case.gravity_magnitude();
    if g > 0.0 {
        take(cfl * (h / g).sqrt(), StepLimit::Gravity);
    }
    if f.viscosity.model == ViscosityModel::Laminar {
        let (k, nu) = f
            .phases
            .iter()
            .enumerate()
            .map(|(k, p)| (k, p.mu / p.rho0))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if nu > 0.0 {
            take(0.125 * h * h / nu, StepLimit::Viscous(k));
        }
    }
    if let Some(sigma) = f.surface_tension.filter(|&s| s > 0.0) {
        if f.phases.len() > 1 {
            let rho_min = f
                .phases
                .iter()
                .map(|p| p.rho0)
                .fold(f64::INFINITY, f64::min);
            take(
                0.25 * (rho_min * h * h * h / (2.0 * std::f64::consts::PI * sigma)).sqrt(),
                StepLimit::Capillary,
            );
        }
    }
    if let Some(dt_max) = case.time.dt_max {
        take(dt_max, StepLimit::DtMax);
    }
    best
}

const MIB: f64 = 1024.0 * 1024.0;

/// A count for messages: whole below 10⁷, else like `2.8e18`.
fn count(v: f64) -> String {
    if v.is_finite() && v.abs() < 1e7 {
        format!("{:.0}", v)
    } else if v.is_finite() {
        format!("{v:.2e}")
    } else {
        format!("{v}")
    }
}

/// The sizes beyond which a case is refused before it is built.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Memory of the run (bytes).
    pub memory_bytes: f64,
    /// Where the memory limit comes from, for messages ("half of this machine's 23.4 GiB").
    pub memory_source: String,
    /// Cells of the neighbour grid.
    pub cells: f64,
    /// Time steps.
    pub steps: f64,
    /// VTU frames.
    pub vtu_frames: f64,
    /// Diagnostics rows.
    pub diagnostics_rows: f64,
    /// Whether these are the lifted limits of `--allow-large` (only the hard ones left).
    pub lifted: bool,
}

/// The default step limit: 10⁸ steps.
pub const MAX_STEPS: f64 = 1e8;
/// The default VTU frame limit: 10⁵ frames.
pub const MAX_VTU_FRAMES: f64 = 1e5;
/// The default diagnostics row limit: 10⁷ rows.
pub const MAX_DIAGNOSTICS_ROWS: f64 = 1e7;
/// The default cell limit: 10⁹ cells (4 GB of cell starts).
pub const MAX_CELLS: f64 = 1e9;
/// The memory assumed when `/proc/meminfo` cannot be read: 16 GiB (the limit is half).
pub const FALLBACK_MEMORY_BYTES: f64 = 16.0 * 1024.0 * MIB;

impl Limits {
    /// The default limits: memory at most half of this machine's RAM (`MemTotal` of
    /// `/proc/meminfo`, else half of [`FALLBACK_MEMORY_BYTES`]), [`MAX_CELLS`] cells,
    /// [`MAX_STEPS`] steps, [`MAX_VTU_FRAMES`] VTU frames and [`MAX_DIAGNOSTICS_ROWS`]
    /// diagnostics rows.
    pub fn for_this_machine() -> Limits {
        let (total, source) = match machine_memory_bytes() {
            Some(b) => (
                b,
                format!("half of this machine's {:.1} GiB", b / (1024.0 * MIB)),
            ),
            None => (
                FALLBACK_MEMORY_BYTES,
                format!(
                    "half of an assumed {:.0} GiB: /proc/meminfo could not be read",
                    FALLBACK_MEMORY_BYTES / (1024.0 * MIB)
                ),
            ),
        };
        Limits {
            memory_bytes: 0.5 * total,
            memory_source: source,
            cells: MAX_CELLS,
            steps: MAX_STEPS,
            vtu_frames: MAX_VTU_FRAMES,
            diagnostics_rows: MAX_DIAGNOSTICS_ROWS,
            lifted: false,
        }
    }

    /// The limits of a command line: [`Limits::lifted`] with `--allow-large`, else
    /// [`Limits::for_this_machine`].
    pub fn of_command(allow_large: bool) -> Limits {
        if allow_large {
            Limits::lifted()
        } else {
            Limits::for_this_machine()
        }
    }

    /// The limits of `--allow-large`: none but the hard ones ([`HARD_MAX_COUNT`] particles
    /// and cells, and finite figures).
    pub fn lifted() -> Limits {
        Limits {
            memory_bytes: f64::MAX,
            memory_source: "no limit".into(),
            cells: HARD_MAX_COUNT,
            steps: f64::MAX,
            vtu_frames: f64::MAX,
            diagnostics_rows: f64::MAX,
            lifted: true,
        }
    }
}

/// Limits set one by one on the command line (`--max-memory`, `--max-cells`, `--max-steps`,
/// `--max-vtu-frames`, `--max-diagnostics-rows`): each given one replaces that limit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LimitOverrides {
    /// Memory of the run (bytes).
    pub memory_bytes: Option<f64>,
    /// Cells of the neighbour grid (never above [`HARD_MAX_COUNT`]).
    pub cells: Option<f64>,
    /// Time steps.
    pub steps: Option<f64>,
    /// VTU frames.
    pub vtu_frames: Option<f64>,
    /// Diagnostics rows.
    pub diagnostics_rows: Option<f64>,
}

impl Limits {
    /// These limits with the given ones replaced (the cells at most [`HARD_MAX_COUNT`]).
    pub fn with(mut self, o: &LimitOverrides) -> Limits {
        if let Some(m) = o.memory_bytes {
            self.memory_bytes = m;
            self.memory_source = "set by `--max-memory`".into();
        }
        if let Some(c) = o.cells {
            self.cells = c.min(HARD_MAX_COUNT);
        }
        if let Some(n) = o.steps {
            self.steps = n;
        }
        if let Some(n) = o.vtu_frames {
            self.vtu_frames = n;
        }
        if let Some(n) = o.diagnostics_rows {
            self.diagnostics_rows = n;
        }
        self
    }
}

/// `MemTotal` of `/proc/meminfo` (bytes), if it can be read.
fn machine_memory_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    (kb > 0.0).then_some(kb * 1024.0)
}

#[cfg(test)]
mod tests;

/// `v ≤ limit`, false for NaN.
pub(crate) fn within(v: f64, limit: f64) -> bool {
    v <= limit
}
