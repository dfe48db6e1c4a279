//! Checks of a parsed [`Case`] that refuse it before anything runs.
//!
//! Every error names the dotted path of the offending field (the same paths as `--set`,
//! e.g. `fluid.blocks.1.radius`), what was expected (with units) and what was found. All the
//! errors are reported at once.

use std::collections::HashMap;

use super::error::in_field;
use super::schema::{Case, Integrator, Output, Time};

mod bbox;
mod bodies;
mod checker;
mod floating;
mod fluid;
mod geometry;
mod physics;
mod segments;

#[cfg(test)]
use bbox::rounded;
use bbox::Bbox;
pub(crate) use checker::num;
use checker::{point, Checker};

/// One validation error: a dotted field path and what is wrong with it.
///
/// Displayed as ``field `fluid.dx`: expected a spacing > 0 (m), found -0.01``, or the message
/// alone for an empty path.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}{message}", in_field(Some(.path.as_str()).filter(|p| !p.is_empty())))]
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
    check_case(&mut c, case);
    let dx_ok = fluid::check_fluid(&mut c, case);
    // the walls before the blocks: their bounding box bounds the blocks
    let walls_box = geometry::check_walls(&mut c, &case.geometry);
    let tol = if dx_ok { case.fluid.dx * 1e-6 } else { 0.0 };
    fluid::check_blocks(&mut c, &case.fluid, walls_box, tol);
    check_time(&mut c, &case.time);
    check_output(&mut c, case, walls_box, tol);
    let speeds = bodies::check_waves(&mut c, case, walls_box, tol);
    bodies::check_booms(&mut c, case, walls_box, tol);
    floating::check_bodies(&mut c, case, walls_box);
    if c.errors.is_empty() {
        // the checks that take the case's derived quantities, valid only on a valid case
        if let Some(walls) = walls_box {
            fluid::check_block_lattice(&mut c, &case.fluid, (walls.x0, walls.z0));
        }
        physics::check_compressibility(&mut c, case, &speeds);
    }
    c.errors
}

/// The case as a whole: its name and gravity.
fn check_case(c: &mut Checker, case: &Case) {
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
    let share = case.exclusion.max_share;
    if !(share.is_finite() && (0.0..=1.0).contains(&share)) {
        c.err(
            "exclusion.max_share",
            format!(
                "expected the share of fluid particles a run may exclude, 0 to 1 (0.01 is 1 %), \
                 found {}",
                num(share)
            ),
        );
    }
    let g = case.gravity;
    let ok = c.finite("gravity.0", g.0, "a finite gravity component gx (m/s²)")
        & c.finite("gravity.1", g.1, "a finite gravity component gz (m/s²)");
    let norm = g.0.hypot(g.1);
    if ok && norm > physics::MAX_GRAVITY {
        c.err(
            "gravity",
            format!(
                "expected a gravity |g| ≤ {} m/s² (about 100 times the Earth's), found |g| = {} \
                 m/s²",
                physics::MAX_GRAVITY,
                num(norm)
            ),
        );
    }
}

/// `time`: the end time, the Courant number and the largest step.
fn check_time(c: &mut Checker, t: &Time) {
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
    let euler_every = match t.integrator {
        Integrator::PredictorCorrector => None,
        Integrator::Verlet { euler_every } => Some(euler_every),
        Integrator::DualCriteria {
            euler_every,
            advective_cfl,
        } => {
            if !(advective_cfl.is_finite() && advective_cfl > 0.0 && advective_cfl <= 1.0) {
                c.err(
                    "time.integrator.advective_cfl",
                    format!(
                        "expected an advective Courant number in (0, 1], found {}",
                        num(advective_cfl)
                    ),
                );
            }
            Some(euler_every)
        }
    };
    if let Some(euler_every) = euler_every {
        if !(1..=1000).contains(&euler_every) {
            c.err(
                "time.integrator.euler_every",
                format!("expected 1 to 1000 steps between Euler steps, found {euler_every}"),
            );
        }
    }
}

/// `output`: the intervals, the phases written and the probes.
fn check_output(c: &mut Checker, case: &Case, walls_box: Option<Bbox>, tol: f64) {
    let o = &case.output;
    check_intervals(c, o);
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
    check_probes(c, o, walls_box, tol);
}

/// The diagnostics, snapshot and checkpoint intervals.
fn check_intervals(c: &mut Checker, o: &Output) {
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
}

/// The probes: unique non-empty names, inside the walls' bounding box.
fn check_probes(c: &mut Checker, o: &Output, walls_box: Option<Bbox>, tol: f64) {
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
}

#[cfg(test)]
mod tests;
