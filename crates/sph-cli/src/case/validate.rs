//! Checks of a parsed [`Case`] that refuse it before anything runs.
//!
//! Every error names the dotted path of the offending field (the same paths as `--set`,
//! e.g. `fluid.blocks.1.radius`), what was expected (with units) and what was found. All the
//! errors are reported at once.

use std::collections::HashMap;
use std::fmt;

use super::schema::{Block, Case, Motion, Wall};

/// One validation error: a dotted field path and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldError {
    /// Dotted path like `fluid.dx` or `fluid.blocks.1.radius`; empty for the case as a
    /// whole.
    pub path: String,
    /// What was expected (with units) and what was found.
    pub message: String,
}

impl FieldError {
    /// An error at `path`.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        FieldError {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "field `{}`: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for FieldError {}

/// A number as shown in messages: plain for ordinary magnitudes, scientific otherwise.
pub(crate) fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn point((x, z): (f64, f64)) -> String {
    format!("({}, {})", num(x), num(z))
}

/// An axis-aligned box [x0, x1] × [z0, z1] (m).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bbox {
    x0: f64,
    z0: f64,
    x1: f64,
    z1: f64,
}

impl Bbox {
    fn of_points(points: &[(f64, f64)]) -> Option<Bbox> {
        let mut it = points.iter();
        let &(x, z) = it.next()?;
        let mut b = Bbox {
            x0: x,
            z0: z,
            x1: x,
            z1: z,
        };
        for &(x, z) in it {
            b = b.union(Bbox {
                x0: x,
                z0: z,
                x1: x,
                z1: z,
            });
        }
        Some(b)
    }

    fn union(self, o: Bbox) -> Bbox {
        Bbox {
            x0: self.x0.min(o.x0),
            z0: self.z0.min(o.z0),
            x1: self.x1.max(o.x1),
            z1: self.z1.max(o.z1),
        }
    }

    fn contains(&self, o: &Bbox, tol: f64) -> bool {
        o.x0 >= self.x0 - tol
            && o.x1 <= self.x1 + tol
            && o.z0 >= self.z0 - tol
            && o.z1 <= self.z1 + tol
    }

    fn contains_point(&self, (x, z): (f64, f64), tol: f64) -> bool {
        self.contains(
            &Bbox {
                x0: x,
                z0: z,
                x1: x,
                z1: z,
            },
            tol,
        )
    }

    fn is_finite(&self) -> bool {
        self.x0.is_finite() && self.z0.is_finite() && self.x1.is_finite() && self.z1.is_finite()
    }
}

/// A computed number rounded to 12 significant digits (0.3 − 0.05 shows as 0.25).
fn rounded(v: f64) -> String {
    num(format!("{v:.11e}").parse().unwrap_or(v))
}

impl fmt::Display for Bbox {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "[{}, {}] × [{}, {}] m",
            rounded(self.x0),
            rounded(self.x1),
            rounded(self.z0),
            rounded(self.z1)
        )
    }
}

/// The extent of a wall: a tank [x0, x0 + width] × [z0, z0 + height], a polyline the
/// bounding box of its points.
fn wall_bbox(w: &Wall) -> Option<Bbox> {
    let b = match w {
        Wall::Tank {
            x0,
            z0,
            width,
            height,
            ..
        } => Bbox {
            x0: *x0,
            z0: *z0,
            x1: x0 + width,
            z1: z0 + height,
        },
        Wall::Polyline { points, .. } => Bbox::of_points(points)?,
    };
    b.is_finite().then_some(b)
}

/// The bounding box of a block, if its geometry is valid.
fn block_bbox(b: &Block) -> Option<Bbox> {
    let bb = match b {
        Block::Rectangle { x0, z0, x1, z1, .. } => Bbox {
            x0: *x0,
            z0: *z0,
            x1: *x1,
            z1: *z1,
        },
        Block::Circle { cx, cz, radius, .. } => Bbox {
            x0: cx - radius,
            z0: cz - radius,
            x1: cx + radius,
            z1: cz + radius,
        },
        Block::Polygon { points, .. } => Bbox::of_points(points)?,
    };
    bb.is_finite().then_some(bb)
}

/// Collects errors.
struct Checker {
    errors: Vec<FieldError>,
}

impl Checker {
    fn err(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.errors.push(FieldError::new(path, message));
    }

    /// `v` finite and > 0; `what` like "a spacing > 0 (m)".
    fn positive(&mut self, path: &str, v: f64, what: &str) -> bool {
        let ok = v.is_finite() && v > 0.0;
        if !ok {
            self.err(path, format!("expected {what}, found {}", num(v)));
        }
        ok
    }

    /// `v` finite and ≥ 0.
    fn non_negative(&mut self, path: &str, v: f64, what: &str) -> bool {
        let ok = v.is_finite() && v >= 0.0;
        if !ok {
            self.err(path, format!("expected {what}, found {}", num(v)));
        }
        ok
    }

    /// `v` finite.
    fn finite(&mut self, path: &str, v: f64, what: &str) -> bool {
        let ok = v.is_finite();
        if !ok {
            self.err(path, format!("expected {what}, found {}", num(v)));
        }
        ok
    }

    /// `x` finite and within the walls' x range (if there are walls); `what` like "a gauge".
    fn in_x_range(&mut self, path: &str, x: f64, what: &str, walls: Option<Bbox>, tol: f64) {
        if self.finite(path, x, &format!("{what} position x (m)"))
            && !walls.is_none_or(|w| x >= w.x0 - tol && x <= w.x1 + tol)
        {
            self.err(
                path,
                format!(
                    "expected {what} inside the walls' x range, found {}",
                    num(x)
                ),
            );
        }
    }

    fn finite_point(&mut self, path: &str, p: (f64, f64)) -> bool {
        let ok = p.0.is_finite() && p.1.is_finite();
        if !ok {
            self.err(
                path,
                format!(
                    "expected a point (x, z) of finite coordinates (m), found {}",
                    point(p)
                ),
            );
        }
        ok
    }
}

/// Check `case`; returns all the errors found (empty if the case is valid).
///
/// Refused: Δx ≤ 0; h_factor ≤ 0; no phase, duplicate phase names, ρ0 ≤ 0, μ < 0, γ ≤ 0,
/// c0 ≤ 0; a sound-speed coefficient ≤ 0, u_max < 0, depth ≤ 0 (or c0 = 0 from zero gravity
/// and u_max = 0); α < 0; a background pressure < 0; no block, a block of an unknown phase,
/// a rectangle with x1 ≤ x0 or z1 ≤ z0, a radius ≤ 0, a polygon of fewer than 3 points, a
/// block not inside the walls' bounding box (tolerance Δx·10⁻⁶); no wall, a tank of width or
/// height ≤ 0, a polyline of fewer than 2 points or with a zero-length segment; 0 wall
/// layers; an end time ≤ 0, a CFL number outside (0, 1], dt_max ≤ 0; output intervals < 0;
/// probes outside the walls' bounding box or with duplicate names; an empty case name or one
/// with a path separator; any non-finite number. Paddles: a face outside the walls, a
/// bottom not below the top, a depth ≤ 0, wave heights, strokes and periods ≤ 0, both or
/// neither of `height` and `stroke`, a ramp < 0, a cnoidal wave that first-order theory
/// cannot make, JONSWAP γ < 1 or 0 components, duplicate names. Damping zones of zero length
/// or a rate < 0; gauges and run-up ranges outside the walls, x1 ≤ x0, duplicate names.
pub fn validate(case: &Case) -> Vec<FieldError> {
    let mut c = Checker { errors: Vec::new() };

    // --- case ---
    if case.name.trim().is_empty() {
        c.err(
            "name",
            "expected a non-empty name (used for output files), found \"\"",
        );
    } else if case.name.contains(['/', '\\']) {
        c.err(
            "name",
            format!(
                "expected a name without `/` or `\\` (it names output files), found {:?}",
                case.name
            ),
        );
    }
    let g = case.gravity;
    c.finite("gravity.0", g.0, "a finite gravity component gx (m/s²)");
    c.finite("gravity.1", g.1, "a finite gravity component gz (m/s²)");

    // --- fluid ---
    let f = &case.fluid;
    let dx_ok = c.positive("fluid.dx", f.dx, "a spacing > 0 (m)");
    c.positive(
        "fluid.h_factor",
        f.h_factor,
        "a smoothing-length factor > 0 (h = h_factor·Δx)",
    );
    if f.phases.is_empty() {
        c.err(
            "fluid.phases",
            "expected at least one phase, found an empty list",
        );
    }
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, p) in f.phases.iter().enumerate() {
        let base = format!("fluid.phases.{i}");
        if p.name.is_empty() {
            c.err(
                format!("{base}.name"),
                "expected a non-empty phase name, found \"\"",
            );
        } else if let Some(&j) = seen.get(p.name.as_str()) {
            c.err(
                format!("{base}.name"),
                format!(
                    "expected a unique phase name, found {:?}, the name of phase {j} too",
                    p.name
                ),
            );
        } else {
            seen.insert(&p.name, i);
        }
        c.positive(&format!("{base}.rho0"), p.rho0, "a density ρ0 > 0 (kg/m³)");
        c.non_negative(
            &format!("{base}.mu"),
            p.mu,
            "a dynamic viscosity μ ≥ 0 (Pa·s)",
        );
        c.positive(&format!("{base}.gamma"), p.gamma, "a Tait exponent γ > 0");
        if let Some(c0) = p.c0 {
            c.positive(&format!("{base}.c0"), c0, "a speed of sound c0 > 0 (m/s)");
        }
    }

    let s = &f.sound_speed;
    if let Some(c0) = s.c0 {
        c.positive("fluid.sound_speed.c0", c0, "a speed of sound c0 > 0 (m/s)");
    }
    c.positive(
        "fluid.sound_speed.coefficient",
        s.coefficient,
        "a coefficient > 0 (c0 = coefficient·max(u_max, √(|g|·depth)))",
    );
    let u_ok = c.non_negative(
        "fluid.sound_speed.u_max",
        s.u_max,
        "a largest expected speed ≥ 0 (m/s)",
    );
    if let Some(d) = s.depth {
        c.positive("fluid.sound_speed.depth", d, "a fluid depth > 0 (m)");
    }
    let g_norm = (g.0 * g.0 + g.1 * g.1).sqrt();
    if s.c0.is_none() && u_ok && s.u_max == 0.0 && g_norm == 0.0 {
        c.err(
            "fluid.sound_speed",
            "expected `c0` or `u_max` > 0 (m/s) when gravity is zero, found neither \
             (c0 = coefficient·max(u_max, √(|g|·depth)) would be 0 m/s)",
        );
    }

    c.non_negative(
        "fluid.viscosity.alpha",
        f.viscosity.alpha,
        "an artificial-viscosity coefficient α ≥ 0",
    );
    c.non_negative(
        "fluid.density_diffusion.delta",
        f.density_diffusion.delta,
        "a density-diffusion coefficient δ ≥ 0",
    );
    if let Some(sigma) = f.surface_tension {
        c.positive(
            "fluid.surface_tension",
            sigma,
            "a surface-tension coefficient σ > 0 (N/m)",
        );
        if f.phases.len() < 2 {
            c.err(
                "fluid.surface_tension",
                "expected at least two phases for surface tension (it acts between the first \
                 phase and the others), found one",
            );
        }
    }
    c.non_negative(
        "fluid.background_pressure",
        f.background_pressure,
        "a background pressure ≥ 0 (Pa)",
    );

    // --- walls (before the blocks: their bounding box bounds the blocks) ---
    let geo = &case.geometry;
    let mut walls_box: Option<Bbox> = None;
    if geo.walls.is_empty() {
        c.err(
            "geometry.walls",
            "expected at least one wall, found an empty list",
        );
    }
    for (i, w) in geo.walls.iter().enumerate() {
        let base = format!("geometry.walls.{i}");
        let ok = match w {
            Wall::Tank {
                x0,
                z0,
                width,
                height,
                ..
            } => {
                let a = c.finite(&format!("{base}.x0"), *x0, "a finite left x0 (m)");
                let b = c.finite(&format!("{base}.z0"), *z0, "a finite bottom z0 (m)");
                let w_ok = c.positive(&format!("{base}.width"), *width, "an inner width > 0 (m)");
                let h_ok = c.positive(
                    &format!("{base}.height"),
                    *height,
                    "an inner height > 0 (m)",
                );
                a && b && w_ok && h_ok
            }
            Wall::Polyline { points, .. } => {
                let mut ok = true;
                if points.len() < 2 {
                    c.err(
                        format!("{base}.points"),
                        format!(
                            "expected at least 2 points (x, z) for a polyline, found {}",
                            points.len()
                        ),
                    );
                    ok = false;
                }
                for (j, &p) in points.iter().enumerate() {
                    ok &= c.finite_point(&format!("{base}.points.{j}"), p);
                }
                for (j, pair) in points.windows(2).enumerate() {
                    if pair[0] == pair[1] {
                        c.err(
                            format!("{base}.points.{}", j + 1),
                            format!(
                                "expected a point distinct from the previous one (a segment of \
                                 length > 0), found {} twice in a row",
                                point(pair[1])
                            ),
                        );
                        ok = false;
                    }
                }
                ok
            }
        };
        if ok {
            if let Some(b) = wall_bbox(w) {
                walls_box = Some(walls_box.map_or(b, |a| a.union(b)));
            }
        }
    }
    if geo.layers == Some(0) {
        c.err(
            "geometry.layers",
            "expected at least 1 wall particle layer (or leave it out for the default), found 0",
        );
    }

    // --- blocks ---
    if f.blocks.is_empty() {
        c.err(
            "fluid.blocks",
            "expected at least one fluid block, found an empty list",
        );
    }
    let tol = if dx_ok { f.dx * 1e-6 } else { 0.0 };
    let names: Vec<String> = f.phases.iter().map(|p| format!("{:?}", p.name)).collect();
    for (i, b) in f.blocks.iter().enumerate() {
        let base = format!("fluid.blocks.{i}");
        let (phase, ok) = match b {
            Block::Rectangle {
                phase,
                x0,
                z0,
                x1,
                z1,
            } => {
                let mut ok = true;
                for (k, v) in [("x0", x0), ("z0", z0), ("x1", x1), ("z1", z1)] {
                    ok &= c.finite(&format!("{base}.{k}"), *v, "a finite coordinate (m)");
                }
                if ok && x1 <= x0 {
                    c.err(
                        format!("{base}.x1"),
                        format!(
                            "expected a right side x1 > x0 = {} (m), found {}",
                            num(*x0),
                            num(*x1)
                        ),
                    );
                    ok = false;
                }
                if ok && z1 <= z0 {
                    c.err(
                        format!("{base}.z1"),
                        format!(
                            "expected a top z1 > z0 = {} (m), found {}",
                            num(*z0),
                            num(*z1)
                        ),
                    );
                    ok = false;
                }
                (phase, ok)
            }
            Block::Circle {
                phase,
                cx,
                cz,
                radius,
            } => {
                let a = c.finite(&format!("{base}.cx"), *cx, "a finite centre x (m)");
                let b = c.finite(&format!("{base}.cz"), *cz, "a finite centre z (m)");
                let r = c.positive(&format!("{base}.radius"), *radius, "a radius > 0 (m)");
                (phase, a && b && r)
            }
            Block::Polygon { phase, points } => {
                let mut ok = true;
                if points.len() < 3 {
                    c.err(
                        format!("{base}.points"),
                        format!(
                            "expected at least 3 vertices (x, z) for a polygon, found {}",
                            points.len()
                        ),
                    );
                    ok = false;
                }
                for (j, &p) in points.iter().enumerate() {
                    ok &= c.finite_point(&format!("{base}.points.{j}"), p);
                }
                (phase, ok)
            }
        };
        if !f.phases.is_empty() && !f.phases.iter().any(|p| &p.name == phase) {
            c.err(
                format!("{base}.phase"),
                format!(
                    "expected the name of a phase ({}), found {:?}",
                    names.join(", "),
                    phase
                ),
            );
        }
        if let (true, Some(walls), Some(bb)) = (ok, walls_box, block_bbox(b)) {
            if !walls.contains(&bb, tol) {
                c.err(
                    base,
                    format!(
                        "expected a block inside the walls' bounding box {walls}, found one \
                         spanning {bb}"
                    ),
                );
            }
        }
    }

    // --- time ---
    let t = &case.time;
    c.positive("time.end", t.end, "an end time > 0 (s)");
    if !(t.cfl.is_finite() && t.cfl > 0.0 && t.cfl <= 1.0) {
        c.err(
            "time.cfl",
            format!("expected a Courant number in (0, 1], found {}", num(t.cfl)),
        );
    }
    if let Some(dt) = t.dt_max {
        c.positive("time.dt_max", dt, "a largest time step > 0 (s)");
    }

    // --- output ---
    let o = &case.output;
    if let Some(v) = o.diagnostics_interval {
        c.positive(
            "output.diagnostics_interval",
            v,
            "an interval > 0 (s of simulated time)",
        );
    }
    if let Some(v) = o.vtu_interval {
        c.non_negative(
            "output.vtu_interval",
            v,
            "an interval ≥ 0 (s of simulated time; 0 turns the snapshots off)",
        );
    }
    if let Some(v) = o.checkpoint_wall_s {
        c.non_negative(
            "output.checkpoint_wall_s",
            v,
            "an interval ≥ 0 (s of wall time; 0 turns checkpoints off)",
        );
    }
    for (i, name) in o.phases.iter().enumerate() {
        if !case.fluid.phases.iter().any(|p| &p.name == name) {
            c.err(
                format!("output.phases.{i}"),
                format!(
                    "expected the name of a phase ({}), found `{name}`",
                    case.fluid
                        .phases
                        .iter()
                        .map(|p| format!("`{}`", p.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
        }
    }
    let mut probe_names: HashMap<&str, usize> = HashMap::new();
    for (i, p) in o.probes.iter().enumerate() {
        let base = format!("output.probes.{i}");
        if p.name.is_empty() {
            c.err(
                format!("{base}.name"),
                "expected a non-empty probe name, found \"\"",
            );
        } else if let Some(&j) = probe_names.get(p.name.as_str()) {
            c.err(
                format!("{base}.name"),
                format!(
                    "expected a unique probe name, found {:?}, the name of probe {j} too",
                    p.name
                ),
            );
        } else {
            probe_names.insert(&p.name, i);
        }
        if c.finite_point(&base, (p.x, p.z)) {
            if let Some(walls) = walls_box {
                if !walls.contains_point((p.x, p.z), tol) {
                    c.err(
                        base,
                        format!(
                            "expected a probe inside the walls' bounding box {walls}, found {}",
                            point((p.x, p.z))
                        ),
                    );
                }
            }
        }
    }

    check_waves(&mut c, case, walls_box, tol);
    check_booms(&mut c, case, walls_box, tol);
    c.errors
}

/// The booms and the oil gates.
fn check_booms(c: &mut Checker, case: &Case, walls_box: Option<Bbox>, tol: f64) {
    let f = &case.fluid;
    let layers = case
        .geometry
        .layers
        .unwrap_or(match case.geometry.boundary {
            super::schema::BoundaryModel::Dynamic => {
                (f.kernel.support() * f.h_factor - 1e-9).ceil() as u32
            }
            super::schema::BoundaryModel::Repulsive => 1,
        });
    let mut names: HashMap<&str, String> = HashMap::new();
    for (i, b) in case.geometry.booms.iter().enumerate() {
        let base = format!("geometry.booms.{i}");
        if let Some(other) = names.get(b.name.as_str()) {
            c.err(
                format!("{base}.name"),
                format!(
                    "expected a unique boom name, found {:?}, the name of {other} too",
                    b.name
                ),
            );
        }
        names.insert(&b.name, base.clone());
        c.in_x_range(&format!("{base}.x"), b.x, "a boom", walls_box, tol);
        if let Some(w) = b.waterline {
            c.finite(&format!("{base}.waterline"), w, "a waterline z (m)");
        }
        c.positive(
            &format!("{base}.freeboard"),
            b.freeboard,
            "a freeboard > 0 (m)",
        );
        c.positive(&format!("{base}.draught"), b.draught, "a draught > 0 (m)");
        if c.positive(
            &format!("{base}.thickness"),
            b.thickness,
            "a thickness > 0 (m)",
        ) {
            let need = layers as f64 * f.dx;
            if b.thickness < need * (1.0 - 1e-9) {
                c.err(
                    format!("{base}.thickness"),
                    format!(
                        "expected a boom at least as thick as the {layers} wall layers the kernel needs ({} m at dx = {} m), so that oil cannot tunnel through it; found {} m",
                        num(need), num(f.dx), num(b.thickness)
                    ),
                );
            }
        }
        if !(b.angle.is_finite() && b.angle.abs() < 90.0) {
            c.err(
                format!("{base}.angle"),
                format!(
                    "expected a skirt angle in (−90, 90) degrees, found {}",
                    num(b.angle)
                ),
            );
        }
        if let super::schema::BoomMotion::Towed { speed } = b.motion {
            c.finite(
                &format!("{base}.motion.speed"),
                speed,
                "a towing speed (m/s)",
            );
        }
    }
    for (i, g) in case.output.gates.iter().enumerate() {
        let base = format!("output.gates.{i}");
        if g.name.is_empty() {
            c.err(
                format!("{base}.name"),
                "expected a non-empty gate name, found \"\"",
            );
        } else if let Some(other) = names.get(g.name.as_str()) {
            c.err(format!("{base}.name"), format!("expected a unique gate name (booms are gates too), found {:?}, the name of {other} too", g.name));
        } else {
            names.insert(&g.name, base.clone());
        }
        c.in_x_range(&format!("{base}.x"), g.x, "a gate", walls_box, tol);
        if let Some(f) = &g.follow {
            if !case.geometry.booms.iter().any(|b| &b.name == f) {
                c.err(
                    format!("{base}.follow"),
                    format!(
                        "expected the name of a boom of geometry.booms, found {f:?}{}",
                        if case.geometry.booms.is_empty() {
                            " (the case has no boom)".to_string()
                        } else {
                            format!(
                                " (booms: {})",
                                case.geometry
                                    .booms
                                    .iter()
                                    .map(|b| format!("{:?}", b.name))
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            )
                        }
                    ),
                );
            }
        }
    }
}

/// The paddles, damping zones and gauges.
fn check_waves(c: &mut Checker, case: &Case, walls_box: Option<Bbox>, tol: f64) {
    let mut names: HashMap<&str, usize> = HashMap::new();
    for (i, p) in case.geometry.paddles.iter().enumerate() {
        let base = format!("geometry.paddles.{i}");
        if let Some(&j) = names.get(p.name.as_str()) {
            c.err(
                format!("{base}.name"),
                format!(
                    "expected a unique paddle name, found {:?}, the name of paddle {j} too",
                    p.name
                ),
            );
        }
        names.insert(&p.name, i);
        c.in_x_range(&format!("{base}.x"), p.x, "a paddle", walls_box, tol);
        let (z0, z1) = crate::sim::build::paddle_extent(case, p);
        if !(z0.is_finite() && z1.is_finite() && z1 > z0) {
            c.err(
                format!("{base}.z1"),
                format!(
                    "expected a paddle top above its bottom, found z0 = {}, z1 = {}",
                    num(z0),
                    num(z1)
                ),
            );
        }
        let depth = crate::sim::build::paddle_depth(case, p);
        let depth_ok = c.positive(
            &format!("{base}.depth"),
            depth,
            "a still-water depth > 0 at the paddle (m)",
        );
        let m = format!("{base}.motion");
        let ok = match &p.motion {
            Motion::Regular {
                height,
                stroke,
                period,
                ramp_periods,
            } => {
                let mut ok = c.positive(&format!("{m}.period"), *period, "a period > 0 (s)");
                ok &= c.non_negative(
                    &format!("{m}.ramp_periods"),
                    *ramp_periods,
                    "a ramp ≥ 0 (periods)",
                );
                match (height, stroke) {
                    (Some(h), None) => {
                        ok &= c.positive(&format!("{m}.height"), *h, "a wave height > 0 (m)")
                    }
                    (None, Some(st)) => {
                        ok &= c.positive(&format!("{m}.stroke"), *st, "a stroke > 0 (m)")
                    }
                    _ => {
                        c.err(
                            m.clone(),
                            "expected exactly one of `height` (m) and `stroke` (m)",
                        );
                        ok = false;
                    }
                }
                ok
            }
            Motion::Cnoidal {
                height,
                period,
                ramp_periods,
            } => {
                let mut ok = c.positive(&format!("{m}.height"), *height, "a wave height > 0 (m)");
                ok &= c.positive(&format!("{m}.period"), *period, "a period > 0 (s)");
                ok & c.non_negative(
                    &format!("{m}.ramp_periods"),
                    *ramp_periods,
                    "a ramp ≥ 0 (periods)",
                )
            }
            Motion::Solitary { height } => {
                c.positive(&format!("{m}.height"), *height, "a wave height > 0 (m)")
            }
            Motion::Jonswap {
                hs,
                tp,
                gamma,
                components,
                ramp_periods,
                ..
            } => {
                let mut ok = c.positive(&format!("{m}.hs"), *hs, "a significant height > 0 (m)");
                ok &= c.positive(&format!("{m}.tp"), *tp, "a peak period > 0 (s)");
                ok &= c.non_negative(
                    &format!("{m}.ramp_periods"),
                    *ramp_periods,
                    "a ramp ≥ 0 (periods)",
                );
                if !(gamma.is_finite() && *gamma >= 1.0) {
                    c.err(
                        format!("{m}.gamma"),
                        format!("expected a peak enhancement γ ≥ 1, found {}", num(*gamma)),
                    );
                    ok = false;
                }
                if *components == 0 {
                    c.err(
                        format!("{m}.components"),
                        "expected at least one component, found 0",
                    );
                    ok = false;
                }
                ok
            }
            // the file is read (and its errors reported) when the case is loaded
            Motion::File { .. } => false,
        };
        if ok && depth_ok {
            let g = crate::sim::build::gravity_magnitude(case);
            if let Err(e) = crate::sim::waves::paddle_law(p, depth, g) {
                c.err(m, format!("expected a wave the paddle can make: {e}"));
            }
        }
    }
    for (i, d) in case.geometry.damping.iter().enumerate() {
        let base = format!("geometry.damping.{i}");
        c.finite(&format!("{base}.x_start"), d.x_start, "a position (m)");
        if c.finite(&format!("{base}.x_end"), d.x_end, "a position (m)") && d.x_end == d.x_start {
            c.err(
                format!("{base}.x_end"),
                "expected a zone of non-zero length (x_end ≠ x_start)",
            );
        }
        c.non_negative(&format!("{base}.rate"), d.rate, "a rate ≥ 0 (1/s)");
    }
    let mut gnames: HashMap<&str, String> = HashMap::new();
    let o = &case.output;
    let named = o
        .gauges
        .iter()
        .enumerate()
        .map(|(i, g)| (format!("output.gauges.{i}"), &g.name))
        .chain(
            o.runup
                .iter()
                .enumerate()
                .map(|(i, r)| (format!("output.runup.{i}"), &r.name)),
        );
    for (base, name) in named {
        if name.is_empty() {
            c.err(
                format!("{base}.name"),
                "expected a non-empty gauge name, found \"\"",
            );
        } else if let Some(other) = gnames.get(name.as_str()) {
            c.err(
                format!("{base}.name"),
                format!("expected a unique gauge name, found {name:?}, the name of {other} too"),
            );
        } else {
            gnames.insert(name, base.clone());
        }
    }
    for (i, g) in o.gauges.iter().enumerate() {
        let path = format!("output.gauges.{i}.x");
        c.in_x_range(&path, g.x, "a gauge", walls_box, tol);
    }
    for (i, r) in o.runup.iter().enumerate() {
        let base = format!("output.runup.{i}");
        let ok = c.finite(&format!("{base}.x0"), r.x0, "a position (m)")
            & c.finite(&format!("{base}.x1"), r.x1, "a position (m)");
        if ok && r.x1 <= r.x0 {
            c.err(
                format!("{base}.x1"),
                format!("expected x1 > x0 = {}, found {}", num(r.x0), num(r.x1)),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::schema::*;

    /// A valid dam break: a water column in a 1.6 × 0.6 m tank, with an oil disc and a probe.
    fn dam() -> Case {
        Case {
            name: "dam".into(),
            description: String::new(),
            gravity: (0.0, -9.81),
            fluid: Fluid {
                dx: 0.01,
                h_factor: DEFAULT_H_FACTOR,
                kernel: Default::default(),
                phases: vec![
                    Phase {
                        name: "water".into(),
                        rho0: 1000.0,
                        mu: 1e-3,
                        gamma: 7.0,
                        c0: None,
                    },
                    Phase {
                        name: "oil".into(),
                        rho0: 900.0,
                        mu: 0.05,
                        gamma: 7.0,
                        c0: None,
                    },
                ],
                blocks: vec![
                    Block::Rectangle {
                        phase: "water".into(),
                        x0: 0.0,
                        z0: 0.0,
                        x1: 0.6,
                        z1: 0.3,
                    },
                    Block::Circle {
                        phase: "oil".into(),
                        cx: 0.3,
                        cz: 0.15,
                        radius: 0.05,
                    },
                    Block::Polygon {
                        phase: "oil".into(),
                        points: vec![(0.0, 0.0), (0.1, 0.0), (0.0, 0.1)],
                    },
                ],
                sound_speed: Default::default(),
                viscosity: Default::default(),
                background_pressure: 0.0,
                shepard_interval: 30,
                density_diffusion: Default::default(),
                surface_tension: None,
            },
            geometry: Geometry {
                walls: vec![
                    Wall::Tank {
                        x0: 0.0,
                        z0: 0.0,
                        width: 1.6,
                        height: 0.6,
                        closed: false,
                        side_slip: Slip::NoSlip,
                        bed_slip: Slip::NoSlip,
                    },
                    Wall::Polyline {
                        points: vec![(1.0, 0.0), (1.2, 0.2)],
                        slip: Slip::FreeSlip,
                    },
                ],
                boundary: BoundaryModel::Dynamic,
                layers: None,
                paddles: vec![],
                damping: vec![],
                booms: vec![],
            },
            time: Time {
                end: 1.0,
                cfl: 0.2,
                dt_max: None,
            },
            output: Output {
                probes: vec![Probe {
                    name: "p1".into(),
                    x: 1.6,
                    z: 0.1,
                }],
                ..Default::default()
            },
        }
    }

    fn paths(case: &Case) -> Vec<String> {
        validate(case).into_iter().map(|e| e.path).collect()
    }

    /// The single error of `case`, asserting there is exactly one, at `path`.
    fn one(case: &Case, path: &str) -> String {
        let errs = validate(case);
        assert_eq!(errs.len(), 1, "{errs:#?}");
        assert_eq!(errs[0].path, path, "{errs:#?}");
        errs[0].message.clone()
    }

    fn block(case: &mut Case, i: usize) -> &mut Block {
        &mut case.fluid.blocks[i]
    }

    #[test]
    fn boom_fields_are_checked() {
        let mut c = dam();
        let boom = BoomSpec {
            name: "b".into(),
            x: 0.8,
            waterline: None,
            freeboard: 0.05,
            draught: 0.1,
            thickness: 0.03,
            angle: 30.0,
            motion: BoomMotion::Fixed,
        };
        assert!(validate(&Case {
            geometry: Geometry {
                booms: vec![boom.clone()],
                ..c.geometry.clone()
            },
            ..c.clone()
        })
        .is_empty());
        c.geometry.booms.push(BoomSpec {
            thickness: 0.01,
            angle: 95.0,
            ..boom.clone()
        });
        c.output.gates.push(Gate {
            name: "b".into(),
            x: 7.0,
            follow: Some("nothing".into()),
        });
        let p = paths(&c);
        for want in [
            "geometry.booms.0.thickness",
            "geometry.booms.0.angle",
            "output.gates.0.name",
            "output.gates.0.x",
            "output.gates.0.follow",
        ] {
            assert!(p.iter().any(|q| q == want), "no error at {want}: {p:?}");
        }
        assert!(validate(&c).iter().any(|e| e.message.contains("tunnel")));
    }

    #[test]
    fn wave_fields_are_checked() {
        let mut c = dam();
        c.geometry.paddles.push(Paddle {
            name: "p".into(),
            x: 0.05,
            z0: None,
            z1: None,
            depth: None,
            motion: Motion::Regular {
                height: Some(0.05),
                stroke: Some(0.1),
                period: 1.0,
                ramp_periods: 1.0,
            },
        });
        c.geometry.paddles.push(Paddle {
            name: "p".into(),
            x: 5.0,
            z0: None,
            z1: None,
            depth: None,
            motion: Motion::Cnoidal {
                height: 0.05,
                period: 0.5,
                ramp_periods: 1.0,
            },
        });
        c.geometry.damping.push(Damping {
            x_start: 1.0,
            x_end: 1.0,
            rate: -1.0,
        });
        c.output.gauges.push(Gauge {
            name: "g".into(),
            x: 9.0,
        });
        c.output.runup.push(Runup {
            name: "g".into(),
            x0: 1.0,
            x1: 0.5,
        });
        let p = paths(&c);
        for want in [
            "geometry.paddles.0.motion",
            "geometry.paddles.1.name",
            "geometry.paddles.1.x",
            "geometry.paddles.1.motion",
            "geometry.damping.0.x_end",
            "geometry.damping.0.rate",
            "output.gauges.0.x",
            "output.runup.0.name",
            "output.runup.0.x1",
        ] {
            assert!(p.iter().any(|q| q == want), "no error at {want}: {p:?}");
        }
        assert!(validate(&c)
            .iter()
            .any(|e| e.path == "geometry.paddles.1.motion" && e.message.contains("cnoidal")));
    }

    #[test]
    fn the_dam_break_is_valid() {
        assert_eq!(validate(&dam()), vec![]);
    }

    #[test]
    fn dx_must_be_positive_and_finite() {
        let mut c = dam();
        c.fluid.dx = -0.01;
        assert_eq!(
            one(&c, "fluid.dx"),
            "expected a spacing > 0 (m), found -0.01"
        );
        c.fluid.dx = 0.0;
        assert!(one(&c, "fluid.dx").ends_with("found 0"));
        c.fluid.dx = f64::NAN;
        assert!(one(&c, "fluid.dx").ends_with("found NaN"));
        c.fluid.dx = f64::INFINITY;
        assert!(one(&c, "fluid.dx").ends_with("found inf"));
    }

    #[test]
    fn h_factor_must_be_positive() {
        let mut c = dam();
        c.fluid.h_factor = 0.0;
        assert!(one(&c, "fluid.h_factor").contains("factor > 0"));
    }

    #[test]
    fn phases_must_exist_and_be_unique() {
        let mut c = dam();
        c.fluid.phases.clear();
        let p = paths(&c);
        assert_eq!(p[0], "fluid.phases");
        // no "unknown phase" errors for the blocks when there is no phase at all
        assert_eq!(p.len(), 1, "{p:?}");

        let mut c = dam();
        c.fluid.phases.push(Phase {
            name: "water".into(),
            rho0: 1000.0,
            mu: 1e-3,
            gamma: 7.0,
            c0: None,
        });
        let m = one(&c, "fluid.phases.2.name");
        assert!(m.contains("unique") && m.contains("phase 0"), "{m}");

        let mut c = dam();
        c.fluid.phases[0].name = String::new();
        let p = paths(&c);
        assert_eq!(p[0], "fluid.phases.0.name", "{p:?}");
    }

    #[test]
    fn phase_properties() {
        let mut c = dam();
        c.fluid.phases[0].rho0 = 0.0;
        assert_eq!(
            one(&c, "fluid.phases.0.rho0"),
            "expected a density ρ0 > 0 (kg/m³), found 0"
        );
        let mut c = dam();
        c.fluid.phases[1].mu = -1e-3;
        assert!(one(&c, "fluid.phases.1.mu").contains("≥ 0 (Pa·s), found -0.001"));
        let mut c = dam();
        c.fluid.phases[1].mu = 0.0;
        assert_eq!(validate(&c), vec![], "μ = 0 is allowed");
        let mut c = dam();
        c.fluid.phases[0].gamma = 0.0;
        assert!(one(&c, "fluid.phases.0.gamma").contains("γ > 0"));
        let mut c = dam();
        c.fluid.phases[1].c0 = Some(-3.0);
        assert!(one(&c, "fluid.phases.1.c0").contains("c0 > 0 (m/s), found -3"));
        c.fluid.phases[1].c0 = Some(30.0);
        assert_eq!(validate(&c), vec![]);
    }

    #[test]
    fn sound_speed() {
        let mut c = dam();
        c.fluid.sound_speed.coefficient = 0.0;
        assert!(one(&c, "fluid.sound_speed.coefficient").contains("coefficient > 0"));
        let mut c = dam();
        c.fluid.sound_speed.u_max = -1.0;
        assert!(one(&c, "fluid.sound_speed.u_max").contains("≥ 0 (m/s), found -1"));
        let mut c = dam();
        c.fluid.sound_speed.depth = Some(0.0);
        assert!(one(&c, "fluid.sound_speed.depth").contains("depth > 0 (m)"));
        let mut c = dam();
        c.fluid.sound_speed.c0 = Some(0.0);
        assert!(one(&c, "fluid.sound_speed.c0").contains("c0 > 0"));
    }

    #[test]
    fn zero_gravity_needs_c0_or_u_max() {
        let mut c = dam();
        c.gravity = (0.0, 0.0);
        assert!(one(&c, "fluid.sound_speed").contains("gravity is zero"));
        c.fluid.sound_speed.u_max = 2.0;
        assert_eq!(validate(&c), vec![]);
        c.fluid.sound_speed.u_max = 0.0;
        c.fluid.sound_speed.c0 = Some(20.0);
        assert_eq!(validate(&c), vec![]);
    }

    #[test]
    fn gravity_must_be_finite() {
        let mut c = dam();
        c.gravity = (f64::NAN, -9.81);
        assert!(one(&c, "gravity.0").contains("found NaN"));
        c.gravity = (0.0, f64::NEG_INFINITY);
        assert!(one(&c, "gravity.1").contains("found -inf"));
    }

    #[test]
    fn viscosity_and_background_pressure() {
        let mut c = dam();
        c.fluid.viscosity.alpha = -0.1;
        assert!(one(&c, "fluid.viscosity.alpha").contains("α ≥ 0, found -0.1"));
        let mut c = dam();
        c.fluid.background_pressure = -1.0;
        assert!(one(&c, "fluid.background_pressure").contains("≥ 0 (Pa), found -1"));
        c.fluid.background_pressure = f64::INFINITY;
        assert!(one(&c, "fluid.background_pressure").contains("found inf"));
    }

    #[test]
    fn blocks_must_exist() {
        let mut c = dam();
        c.fluid.blocks.clear();
        assert!(one(&c, "fluid.blocks").contains("at least one fluid block"));
    }

    #[test]
    fn unknown_phase_lists_the_names() {
        let mut c = dam();
        if let Block::Circle { phase, .. } = block(&mut c, 1) {
            *phase = "oli".into();
        }
        assert_eq!(
            one(&c, "fluid.blocks.1.phase"),
            "expected the name of a phase (\"water\", \"oil\"), found \"oli\""
        );
    }

    #[test]
    fn rectangle_sides() {
        let mut c = dam();
        if let Block::Rectangle { x1, .. } = block(&mut c, 0) {
            *x1 = 0.0;
        }
        assert_eq!(
            one(&c, "fluid.blocks.0.x1"),
            "expected a right side x1 > x0 = 0 (m), found 0"
        );
        let mut c = dam();
        if let Block::Rectangle { z1, .. } = block(&mut c, 0) {
            *z1 = -0.1;
        }
        assert!(one(&c, "fluid.blocks.0.z1").contains("z1 > z0 = 0 (m), found -0.1"));
        let mut c = dam();
        if let Block::Rectangle { x0, .. } = block(&mut c, 0) {
            *x0 = f64::NAN;
        }
        assert!(one(&c, "fluid.blocks.0.x0").contains("finite"));
    }

    #[test]
    fn circle_radius() {
        let mut c = dam();
        if let Block::Circle { radius, .. } = block(&mut c, 1) {
            *radius = 0.0;
        }
        assert_eq!(
            one(&c, "fluid.blocks.1.radius"),
            "expected a radius > 0 (m), found 0"
        );
    }

    #[test]
    fn polygon_needs_three_points() {
        let mut c = dam();
        if let Block::Polygon { points, .. } = block(&mut c, 2) {
            points.pop();
        }
        assert_eq!(
            one(&c, "fluid.blocks.2.points"),
            "expected at least 3 vertices (x, z) for a polygon, found 2"
        );
        let mut c = dam();
        if let Block::Polygon { points, .. } = block(&mut c, 2) {
            points[1].1 = f64::NAN;
        }
        assert!(one(&c, "fluid.blocks.2.points.1").contains("finite"));
    }

    #[test]
    fn blocks_inside_the_walls() {
        let mut c = dam();
        if let Block::Rectangle { x1, .. } = block(&mut c, 0) {
            *x1 = 1.7;
        }
        assert_eq!(
            one(&c, "fluid.blocks.0"),
            "expected a block inside the walls' bounding box [0, 1.6] × [0, 0.6] m, found one \
             spanning [0, 1.7] × [0, 0.3] m"
        );
        let mut c = dam();
        if let Block::Circle { cz, .. } = block(&mut c, 1) {
            *cz = 0.02;
        }
        assert!(one(&c, "fluid.blocks.1").contains("[0.25, 0.35] × [-0.03, 0.07] m"));
        let mut c = dam();
        if let Block::Polygon { points, .. } = block(&mut c, 2) {
            points[0] = (-0.5, 0.0);
        }
        one(&c, "fluid.blocks.2");
    }

    #[test]
    fn block_on_the_walls_box_within_tolerance() {
        let mut c = dam();
        if let Block::Rectangle { x1, z1, .. } = block(&mut c, 0) {
            *x1 = 1.6 + 0.01 * 1e-7;
            *z1 = 0.6;
        }
        assert_eq!(validate(&c), vec![]);
        if let Block::Rectangle { x1, .. } = block(&mut c, 0) {
            *x1 = 1.6 + 0.01 * 1e-5;
        }
        one(&c, "fluid.blocks.0");
    }

    #[test]
    fn the_walls_box_is_the_union_of_all_walls() {
        let mut c = dam();
        c.geometry.walls[1] = Wall::Polyline {
            points: vec![(1.6, 0.0), (2.0, 0.0), (2.0, 0.4)],
            slip: Slip::NoSlip,
        };
        if let Block::Rectangle { x1, .. } = block(&mut c, 0) {
            *x1 = 1.9;
        }
        assert_eq!(validate(&c), vec![]);
    }

    #[test]
    fn walls_must_exist() {
        let mut c = dam();
        c.geometry.walls.clear();
        c.output.probes.clear();
        assert!(one(&c, "geometry.walls").contains("at least one wall"));
    }

    #[test]
    fn tank_size() {
        let mut c = dam();
        if let Wall::Tank { width, .. } = &mut c.geometry.walls[0] {
            *width = 0.0;
        }
        // the bounding box is then the polyline's only: the blocks lie outside it
        let errs = validate(&c);
        assert_eq!(errs[0].path, "geometry.walls.0.width");
        assert_eq!(errs[0].message, "expected an inner width > 0 (m), found 0");
        let mut c = dam();
        if let Wall::Tank { height, .. } = &mut c.geometry.walls[0] {
            *height = -1.0;
        }
        assert_eq!(paths(&c)[0], "geometry.walls.0.height");
    }

    #[test]
    fn polyline_points() {
        let mut c = dam();
        c.geometry.walls[1] = Wall::Polyline {
            points: vec![(1.0, 0.0)],
            slip: Slip::NoSlip,
        };
        assert_eq!(
            one(&c, "geometry.walls.1.points"),
            "expected at least 2 points (x, z) for a polyline, found 1"
        );
        c.geometry.walls[1] = Wall::Polyline {
            points: vec![(1.0, 0.0), (1.2, 0.1), (1.2, 0.1)],
            slip: Slip::NoSlip,
        };
        let m = one(&c, "geometry.walls.1.points.2");
        assert!(m.contains("(1.2, 0.1) twice in a row"), "{m}");
    }

    #[test]
    fn layers_zero() {
        let mut c = dam();
        c.geometry.layers = Some(0);
        assert!(one(&c, "geometry.layers").contains("found 0"));
        c.geometry.layers = Some(1);
        assert_eq!(validate(&c), vec![]);
    }

    #[test]
    fn time() {
        let mut c = dam();
        c.time.end = 0.0;
        assert_eq!(one(&c, "time.end"), "expected an end time > 0 (s), found 0");
        c.time.end = f64::INFINITY;
        one(&c, "time.end");
        let mut c = dam();
        for bad in [0.0, 1.5, -0.1, f64::NAN] {
            c.time.cfl = bad;
            assert!(one(&c, "time.cfl").contains("(0, 1]"));
        }
        c.time.cfl = 1.0;
        assert_eq!(validate(&c), vec![]);
        c.time.dt_max = Some(0.0);
        assert!(one(&c, "time.dt_max").contains("> 0 (s), found 0"));
        c.time.dt_max = Some(1e-4);
        assert_eq!(validate(&c), vec![]);
    }

    #[test]
    fn output_intervals() {
        let mut c = dam();
        c.output.diagnostics_interval = Some(-1.0);
        one(&c, "output.diagnostics_interval");
        let mut c = dam();
        c.output.vtu_interval = Some(-0.1);
        assert!(one(&c, "output.vtu_interval").contains("found -0.1"));
        c.output.vtu_interval = Some(0.0);
        assert_eq!(validate(&c), vec![], "0 turns snapshots off");
        c.output.checkpoint_wall_s = Some(f64::NAN);
        one(&c, "output.checkpoint_wall_s");
    }

    #[test]
    fn probes() {
        let mut c = dam();
        c.output.probes[0].x = 2.0;
        assert_eq!(
            one(&c, "output.probes.0"),
            "expected a probe inside the walls' bounding box [0, 1.6] × [0, 0.6] m, found (2, 0.1)"
        );
        let mut c = dam();
        c.output.probes.push(Probe {
            name: "p1".into(),
            x: 0.5,
            z: 0.5,
        });
        assert!(one(&c, "output.probes.1.name").contains("unique"));
    }

    #[test]
    fn case_name() {
        let mut c = dam();
        c.name = " ".into();
        one(&c, "name");
        c.name = "a/b".into();
        one(&c, "name");
    }

    #[test]
    fn all_errors_are_reported_at_once() {
        let mut c = dam();
        c.fluid.dx = -1.0;
        c.time.end = -1.0;
        c.fluid.phases[0].rho0 = -1.0;
        c.geometry.layers = Some(0);
        let p = paths(&c);
        assert_eq!(
            p,
            vec![
                "fluid.dx",
                "fluid.phases.0.rho0",
                "geometry.layers",
                "time.end"
            ]
        );
    }

    #[test]
    fn numbers_in_messages() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-0.01), "-0.01");
        assert_eq!(num(1.5e-7), "1.5e-7");
        assert_eq!(num(2e9), "2e9");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(rounded(0.3 - 0.05), "0.25");
        assert_eq!(rounded(-0.03), "-0.03");
    }

    #[test]
    fn field_error_display() {
        assert_eq!(
            FieldError::new("time.end", "expected x, found y").to_string(),
            "field `time.end`: expected x, found y"
        );
        assert_eq!(FieldError::new("", "m").to_string(), "m");
    }
}
