//! Checks of a parsed [`Case`] that refuse it before anything runs.
//!
//! Every error names the dotted path of the offending field (the same paths as `--set`,
//! e.g. `fluid.blocks.1.radius`), what was expected (with units) and what was found. All the
//! errors are reported at once.

use std::collections::HashMap;
use std::fmt;

use super::schema::{Block, Case, Wall};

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

mod bodies;
use bodies::{check_booms, check_waves};

#[cfg(test)]
mod tests;
