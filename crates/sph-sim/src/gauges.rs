//! Wave gauges: free-surface elevation on vertical lines, run-up on slopes, and the force of
//! the fluid on the moving bodies (paddles), sampled into `gauges.csv` and `bodies.csv`.
//!
//! Free surface at a gauge x: the fluid fraction φ(z) = Σ_j V_j W(|(x, z) − r_j|) of the fluid
//! particles (≈ 1 inside the fluid, ½ on a free surface, 0 outside) is scanned from above the
//! highest fluid particle within the kernel support of the line down to the bed, in steps of
//! Δx/4; the surface is the first (highest) z where φ reaches ½, linearly interpolated
//! between the two scan points that bracket it. The elevation is that z minus the still-water
//! level. NaN where the line holds no fluid.
//!
//! Force on a body: F = −Σ_b P_b Δx n_b over the body's face layer (its boundary particles
//! within Δx of the face, n_b the face normal into the fluid), per unit width (N/m): the
//! pressure of the dynamic boundary particles acting on the face they stand for. It includes
//! the hydrostatic part. The moment (N·m/m, counter-clockwise positive) is taken about the
//! body's pivot (a paddle's bottom, a boom's waterline point), moving with the body.
//!
//! Oil (every phase but the first) at the gates (`output.gates` and every boom's x, moving with
//! a towed boom): the share of the oil mass beyond the gate (%), the number of oil particles
//! beyond it, and for a boom the number of oil particles inside its body (tunnelling, which
//! must stay zero: inside its outline by more than Δx/2, past the first row of its particles;
//! a fluid particle closer to a face than that sits in the ordinary fluid–wall gap) and the split of the passing oil into what went under the skirt and what
//! went over the freeboard. An oil particle's route is decided at the first sample that finds
//! it beyond the boom's gate: below the boom's waterline point (moving with the boom) it went
//! under, at or above it over. Oil that starts beyond a gate has no route and counts in
//! neither share, so under + over = passed when all oil starts upstream. The route is kept
//! when a particle drifts back upstream and crosses again, and is decided from samples, so
//! `output.diagnostics_interval` should be short against the time oil takes to cross the
//! boom's thickness (the default, end/200, is 0.05 s for a 10 s run).
//!
//! The oil thickness profile along x ([`oil_profile`]): the oil volume (Σ m/ρ over oil
//! particles, m²/m in 2-D) in bins of width 2Δx, divided by the bin width: the thickness of
//! the oil layer the particles would make if they were stacked in one column per bin.

use super::build::Built;
use super::probes::ProbeIndex;
use crate::output::csv::CsvTable;
use sph_case::Case;
use sph_kernels::Kernel;
use sph_physics::{FloatingRecord, Kind, Particles, RigidState};

/// Column names of `gauges.csv`.
pub fn gauge_header(case: &Case) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for g in &case.output.gauges {
        h.push(format!("{}_eta", g.name));
    }
    for r in &case.output.runup {
        h.push(format!("{}_z", r.name));
    }
    h
}

/// Column names of `bodies.csv`.
pub fn body_header(built: &Built) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for b in &built.bodies {
        for q in ["x", "u", "fx", "fz", "moment"] {
            h.push(format!("{}_{q}", b.name));
        }
        if let Some(fb) = &b.floating {
            for q in [
                "z",
                "w",
                "angle_deg",
                "omega_deg_s",
                "fluid_fx",
                "fluid_fz",
                "fluid_moment",
            ] {
                h.push(format!("{}_{q}", b.name));
            }
            let lines = built.motion.law(fb.body).map_or(0, |l| l.lines().len());
            for i in 0..lines {
                h.push(format!("{}_line{i}_tension", b.name));
            }
        }
    }
    h
}

/// An oil gate of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct OilGate {
    /// Column prefix.
    pub name: String,
    /// x at t = 0 (m).
    pub x: f64,
    /// The body (index into [`Built::bodies`]) whose displacement moves the gate.
    pub moves_with: Option<usize>,
    /// Whether the gate is a boom's own (with the tunnelling count and the under/over split).
    pub is_boom: bool,
}

/// The oil gates of a case: `output.gates` in order, then every boom's.
pub fn gates(case: &Case, built: &Built) -> Vec<OilGate> {
    let body_named = |n: &str| {
        built
            .bodies
            .iter()
            .position(|b| b.boom.is_some() && b.name == n)
    };
    let mut g: Vec<OilGate> = case
        .output
        .gates
        .iter()
        .map(|g| OilGate {
            name: g.name.clone(),
            x: g.x,
            moves_with: g.follow.as_deref().and_then(body_named),
            is_boom: false,
        })
        .collect();
    for (k, b) in built.bodies.iter().enumerate() {
        if let Some(boom) = &b.boom {
            g.push(OilGate {
                name: b.name.clone(),
                x: boom.x,
                moves_with: Some(k),
                is_boom: true,
            });
        }
    }
    g
}

/// Column names of `oil.csv` (only `t` when the case has no oil or no gate).
pub fn oil_header(case: &Case, built: &Built) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    if case.fluid.phases.len() < 2 {
        return h;
    }
    for OilGate { name, is_boom, .. } in gates(case, built) {
        h.push(format!("{name}_passed_percent"));
        h.push(format!("{name}_passed_count"));
        if is_boom {
            h.push(format!("{name}_inside_count"));
            h.push(format!("{name}_under_percent"));
            h.push(format!("{name}_over_percent"));
        }
    }
    h
}

/// How each oil particle passed each boom gate (by particle id): the state the under/over
/// split of `oil.csv` needs, kept in checkpoints.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OilRoutes {
    /// One entry per gate of [`gates`] (empty for a gate that is not a boom's), indexed by
    /// particle id: [`ROUTE_NONE`], [`ROUTE_UNDER`], [`ROUTE_OVER`] or [`ROUTE_START`].
    pub routes: Vec<Vec<u8>>,
    /// Whether the first sample has been taken (the oil beyond a gate then is
    /// [`ROUTE_START`]).
    pub started: bool,
}

/// Not (yet) beyond the gate.
pub const ROUTE_NONE: u8 = 0;
/// Went under the skirt: first found beyond the gate below the boom's waterline point.
pub const ROUTE_UNDER: u8 = 1;
/// Went over the freeboard: first found beyond the gate at or above the waterline point.
pub const ROUTE_OVER: u8 = 2;
/// Beyond the gate at the first sample: no route.
pub const ROUTE_START: u8 = 3;

impl OilRoutes {
    /// Empty routes for the gates of `case` and a run of `n` particles.
    pub fn new(case: &Case, built: &Built, n: usize) -> Self {
        OilRoutes {
            routes: gates(case, built)
                .iter()
                .map(|g| {
                    if g.is_boom {
                        vec![ROUTE_NONE; n]
                    } else {
                        Vec::new()
                    }
                })
                .collect(),
            started: false,
        }
    }
}

/// One oil gate's time series, read from the columns of `oil.csv` that [`oil_header`] names:
/// the typed form in which the sweep, the boom study and the renderer read a run's oil.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GateSeries {
    /// The gate's name (a boom's gate is the boom's name).
    pub name: String,
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Share of the oil mass beyond the gate (%), NaN without oil.
    pub passed_percent: Vec<f64>,
    /// Oil particles beyond the gate.
    pub passed_count: Vec<f64>,
    /// For a boom: oil particles more than Δx/2 inside its body (tunnelling).
    pub inside_count: Option<Vec<f64>>,
    /// For a boom: the share that went under the skirt (%).
    pub under_percent: Option<Vec<f64>>,
    /// For a boom: the share that went over the freeboard (%).
    pub over_percent: Option<Vec<f64>>,
}

impl GateSeries {
    /// Every gate of an `oil.csv` table, in column order.
    pub fn all(oil: &CsvTable) -> Vec<GateSeries> {
        let t = oil.column("t").unwrap_or_default();
        oil.header()
            .iter()
            .filter_map(|h| h.strip_suffix("_passed_percent"))
            .map(|name| {
                let col = |q: &str| oil.column(&format!("{name}_{q}"));
                GateSeries {
                    name: name.to_string(),
                    t: t.clone(),
                    passed_percent: col("passed_percent").unwrap_or_default(),
                    passed_count: col("passed_count").unwrap_or_default(),
                    inside_count: col("inside_count"),
                    under_percent: col("under_percent"),
                    over_percent: col("over_percent"),
                }
            })
            .collect()
    }

    /// The first gate of an `oil.csv` table (the one a study or a sweep reports).
    pub fn first(oil: &CsvTable) -> Option<GateSeries> {
        GateSeries::all(oil).into_iter().next()
    }
}

/// One row of `oil.csv`; updates `routes` (the first sample marks the oil already beyond a
/// gate as [`ROUTE_START`]).
pub fn oil_row(
    ps: &Particles,
    case: &Case,
    built: &Built,
    t: f64,
    floating: &[FloatingRecord],
    routes: &mut OilRoutes,
) -> Vec<f64> {
    let mut row = vec![t];
    if case.fluid.phases.len() < 2 {
        return row;
    }
    let oil: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid && ps.phase[i] > 0)
        .collect();
    let total: f64 = oil.iter().map(|&i| ps.mass[i]).sum();
    let percent = |m: f64| {
        if total > 0.0 {
            // + 0.0: an empty sum is −0.0, which would print as "-0"
            100.0 * m / total + 0.0
        } else {
            f64::NAN
        }
    };
    let first = !routes.started;
    routes.started = true;
    for (g, gate) in gates(case, built).into_iter().enumerate() {
        let shift = gate
            .moves_with
            .map_or(0.0, |k| BodyPose::of(built, k, t, floating).dx);
        let xg = gate.x + shift;
        let beyond: Vec<usize> = oil.iter().copied().filter(|&i| ps.x[i] > xg).collect();
        let m: f64 = beyond.iter().map(|&i| ps.mass[i]).sum();
        row.push(percent(m));
        row.push(beyond.len() as f64);
        if let Some(k) = gate.moves_with.filter(|_| gate.is_boom) {
            let b = built.bodies[k].boom.expect("a boom body");
            let faces = b.prepared();
            let pose = BodyPose::of(built, k, t, floating);
            let dz = pose.dz;
            // past the first row of the boom's particles, Δx/2 inside its faces
            let inside = oil
                .iter()
                .filter(|&&i| {
                    let (x0, z0) = pose.to_rest(ps.x[i], ps.z[i]);
                    faces.depth_inside(x0, z0) > 0.5 * built.params.dx
                })
                .count();
            row.push(inside as f64);
            let route = &mut routes.routes[g];
            let (mut under, mut over) = (0.0, 0.0);
            for &i in &beyond {
                let r = &mut route[ps.id[i] as usize];
                if *r == ROUTE_NONE {
                    *r = if first {
                        ROUTE_START
                    } else if ps.z[i] < b.waterline + dz {
                        ROUTE_UNDER
                    } else {
                        ROUTE_OVER
                    };
                }
                match *r {
                    ROUTE_UNDER => under += ps.mass[i],
                    ROUTE_OVER => over += ps.mass[i],
                    _ => {}
                }
            }
            row.push(percent(under));
            row.push(percent(over));
        }
    }
    row
}

/// The oil thickness profile along x (see the module doc): rows of (bin centre x, thickness
/// m, particles), bins of width 2Δx over `[x0, x1]`; empty without oil.
pub fn oil_profile(ps: &Particles, x0: f64, x1: f64, dx: f64) -> Vec<[f64; 3]> {
    let w = 2.0 * dx;
    let n = (((x1 - x0) / w).ceil() as usize).max(1);
    let mut vol = vec![0.0; n];
    let mut count = vec![0usize; n];
    let mut any = false;
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Fluid && ps.phase[i] > 0 {
            let k = (((ps.x[i] - x0) / w).floor().max(0.0) as usize).min(n - 1);
            vol[k] += ps.mass[i] / ps.rho[i];
            count[k] += 1;
            any = true;
        }
    }
    if !any {
        return Vec::new();
    }
    (0..n)
        .map(|k| [x0 + (k as f64 + 0.5) * w, vol[k] / w, count[k] as f64])
        .collect()
}

/// The free-surface elevation (m above `still_water_level`) at `x`, NaN if no fluid is there.
pub fn surface_elevation<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    index: &ProbeIndex,
    x: f64,
    z_bottom: f64,
    still_water_level: f64,
    dx: f64,
) -> f64 {
    let reach = kernel.support_radius();
    let top = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid && (ps.x[i] - x).abs() < reach)
        .map(|i| ps.z[i])
        .fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return f64::NAN;
    }
    let step = 0.25 * dx;
    let mut z = top + reach;
    let mut phi_above = 0.0;
    while z > z_bottom {
        let phi = index.sample(kernel, ps, x, z).fluid_fraction;
        if phi >= 0.5 {
            let zs = if phi > phi_above {
                z + step * (phi - 0.5) / (phi - phi_above)
            } else {
                z
            };
            return zs - still_water_level;
        }
        phi_above = phi;
        z -= step;
    }
    f64::NAN
}

/// The highest z of fluid with x in [x0, x1] whose fluid fraction is at least 0.3; NaN if none.
pub fn runup<K: Kernel>(kernel: &K, ps: &Particles, index: &ProbeIndex, x0: f64, x1: f64) -> f64 {
    let mut cand: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid && ps.x[i] >= x0 && ps.x[i] <= x1)
        .collect();
    cand.sort_by(|&a, &b| ps.z[b].total_cmp(&ps.z[a]).then(ps.id[a].cmp(&ps.id[b])));
    cand.into_iter()
        .find(|&i| index.sample(kernel, ps, ps.x[i], ps.z[i]).fluid_fraction >= 0.3)
        .map_or(f64::NAN, |i| ps.z[i])
}

/// One row of `gauges.csv`; `index` is the fluid index of this sample (`None` when the case
/// has no gauge).
pub fn gauge_row<K: Kernel>(
    kernel: &K,
    ps: &Particles,
    index: Option<&ProbeIndex>,
    case: &Case,
    built: &Built,
    t: f64,
) -> Vec<f64> {
    let mut row = vec![t];
    let Some(index) =
        index.filter(|_| !(case.output.gauges.is_empty() && case.output.runup.is_empty()))
    else {
        return row;
    };
    let zb = built.walls.bbox().map_or(f64::NEG_INFINITY, |b| b.1);
    for g in &case.output.gauges {
        row.push(surface_elevation(
            kernel,
            ps,
            index,
            g.x,
            zb,
            built.still_water_level,
            case.fluid.dx,
        ));
    }
    for r in &case.output.runup {
        row.push(runup(kernel, ps, index, r.x0, r.x1));
    }
    row
}

/// Where a body is: the displacement of its reference frame and its angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPose {
    /// Displacement x of the body's centre of rotation from rest (m).
    pub dx: f64,
    /// Displacement z (m).
    pub dz: f64,
    /// Angle from rest (rad, counter-clockwise).
    pub theta: f64,
    /// Velocity x of the centre of rotation (m/s).
    pub vx: f64,
    /// Velocity z (m/s).
    pub vz: f64,
    /// Angular velocity (rad/s).
    pub omega: f64,
    /// The centre of rotation at rest (m): a floating body's centre of gravity.
    pub centre0: (f64, f64),
}

impl BodyPose {
    /// Body `k` of `built` at `t`: its law's, or for a floating body its state in `floating`.
    pub fn of(built: &Built, k: usize, t: f64, floating: &[FloatingRecord]) -> Self {
        let b = &built.bodies[k];
        if let Some(fb) = &b.floating {
            if let Some(r) = floating.iter().find(|r| r.body.body == fb.body) {
                let s = &r.state;
                return BodyPose {
                    dx: s.x - fb.cog0.0,
                    dz: s.z - fb.cog0.1,
                    theta: s.theta,
                    vx: s.vx,
                    vz: s.vz,
                    omega: s.omega,
                    centre0: fb.cog0,
                };
            }
        }
        let [dx, dz, vx, vz] = b.law.at(t);
        BodyPose {
            dx,
            dz,
            theta: 0.0,
            vx,
            vz,
            omega: 0.0,
            centre0: b.pivot,
        }
    }

    /// Where the point now at (x, z) was at rest (the inverse of the body's rigid motion).
    pub fn to_rest(&self, x: f64, z: f64) -> (f64, f64) {
        let (cx, cz) = (self.centre0.0 + self.dx, self.centre0.1 + self.dz);
        let (s, c) = self.theta.sin_cos();
        let (rx, rz) = (x - cx, z - cz);
        (
            self.centre0.0 + c * rx + s * rz,
            self.centre0.1 - s * rx + c * rz,
        )
    }

    /// Where the point at rest at (x0, z0) is now.
    pub fn from_rest(&self, x0: f64, z0: f64) -> (f64, f64) {
        let (s, c) = self.theta.sin_cos();
        let (rx, rz) = (x0 - self.centre0.0, z0 - self.centre0.1);
        (
            self.centre0.0 + self.dx + c * rx - s * rz,
            self.centre0.1 + self.dz + s * rx + c * rz,
        )
    }
}

/// One row of `bodies.csv`: each body's displacement, velocity and the fluid's load on it (N/m,
/// and the moment about its pivot, N m/m) in this state, the reaction of its fluid–body pairs
/// (`body_loads`, by body index, moments about the origin; NaN where missing); for a floating
/// body also its heave, angle, the coupling's load at the last force evaluation with its moment
/// about the centre of gravity ([`sph_physics::monaghan2003`]), and each line's tension.
pub fn body_row(
    built: &Built,
    t: f64,
    floating: &[FloatingRecord],
    body_loads: &[[f64; 3]],
) -> Vec<f64> {
    let mut row = vec![t];
    for (k, b) in built.bodies.iter().enumerate() {
        let pose = BodyPose::of(built, k, t, floating);
        let (px, pz) = pose.from_rest(b.pivot.0, b.pivot.1);
        let [fx, fz, m] = body_loads
            .get(k + 1)
            .map_or([f64::NAN; 3], |&[fx, fz, m0]| {
                [fx, fz, m0 - (px * fz - pz * fx)]
            });
        row.extend([pose.dx, pose.vx, fx, fz, m]);
        if let Some(fb) = &b.floating {
            let rec = floating.iter().find(|r| r.body.body == fb.body);
            let (load, state) = rec.map_or((Default::default(), RigidState::at_rest(fb)), |r| {
                (r.load, r.state)
            });
            row.extend([
                pose.dz,
                pose.vz,
                pose.theta.to_degrees(),
                pose.omega.to_degrees(),
                load.fluid[0],
                load.fluid[1],
                load.fluid[2],
            ]);
            row.extend(built.motion.pulls(fb, &state, t).iter().map(|p| p.tension));
        }
    }
    row
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::build;
    use sph_case::parse_case_str;
    use std::path::Path;

    /// Water 0.2 m deep in a 1 m tank, an oil layer over x ∈ [0.1, 0.3] m, a boom at
    /// x = 0.6 m whose waterline point is at z = 0.2 m.
    const TANK: &str = r#"Case(
        name: "routes",
        fluid: (
            dx: 0.02,
            phases: [(name: "water", rho0: 1000.0), (name: "oil", rho0: 800.0)],
            blocks: [
                Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 1.0, z1: 0.2),
                Rectangle(phase: "oil", x0: 0.1, z0: 0.16, x1: 0.3, z1: 0.2),
            ],
        ),
        geometry: (
            walls: [Tank(x0: 0.0, z0: 0.0, width: 1.0, height: 0.3)],
            booms: [(name: "boom", x: 0.6, freeboard: 0.05, draught: 0.1, thickness: 0.06)],
        ),
        time: (end: 0.01),
    )"#;

    fn col(case: &Case, built: &Built, row: &[f64], name: &str) -> f64 {
        let h = oil_header(case, built);
        row[h.iter().position(|c| c == name).expect(name)]
    }

    #[test]
    fn passing_oil_is_split_by_the_side_of_the_waterline_it_crossed_on() {
        let case = parse_case_str(TANK, Path::new("routes.ron")).unwrap_or_else(|e| panic!("{e}"));
        let built = build(&case);
        let mut ps = built.particles.clone();
        let mut routes = OilRoutes::new(&case, &built, ps.len());
        let first = oil_row(&ps, &case, &built, 0.0, &[], &mut routes);
        assert_eq!(col(&case, &built, &first, "boom_passed_percent"), 0.0);
        let oil: Vec<usize> = (0..ps.len())
            .filter(|&i| ps.kind[i] == Kind::Fluid && ps.phase[i] == 1)
            .collect();
        let n = oil.len() as f64;
        // two oil particles beyond the boom below its waterline point, one above
        for (&i, z) in oil.iter().zip([0.05, 0.1, 0.22]) {
            ps.x[i] = 0.8;
            ps.z[i] = z;
        }
        let row = oil_row(&ps, &case, &built, 0.1, &[], &mut routes);
        let pct = |k: f64| 100.0 * k / n;
        assert!((col(&case, &built, &row, "boom_passed_percent") - pct(3.0)).abs() < 1e-9);
        assert!((col(&case, &built, &row, "boom_under_percent") - pct(2.0)).abs() < 1e-9);
        assert!((col(&case, &built, &row, "boom_over_percent") - pct(1.0)).abs() < 1e-9);
        // the route stays with the particle: the one that went under is now above the water
        ps.z[oil[0]] = 0.25;
        let row = oil_row(&ps, &case, &built, 0.2, &[], &mut routes);
        assert!((col(&case, &built, &row, "boom_under_percent") - pct(2.0)).abs() < 1e-9);
        // one drifts back upstream: it no longer counts
        ps.x[oil[1]] = 0.2;
        let row = oil_row(&ps, &case, &built, 0.3, &[], &mut routes);
        assert!((col(&case, &built, &row, "boom_under_percent") - pct(1.0)).abs() < 1e-9);
        assert_eq!(col(&case, &built, &row, "boom_passed_count"), 2.0);
    }

    #[test]
    fn oil_beyond_a_gate_at_the_start_has_no_route() {
        let src = TANK.replace("x0: 0.1, z0: 0.16, x1: 0.3", "x0: 0.7, z0: 0.16, x1: 0.9");
        let case = parse_case_str(&src, Path::new("routes.ron")).unwrap_or_else(|e| panic!("{e}"));
        let built = build(&case);
        let mut routes = OilRoutes::new(&case, &built, built.particles.len());
        let row = oil_row(&built.particles, &case, &built, 0.0, &[], &mut routes);
        assert_eq!(col(&case, &built, &row, "boom_passed_percent"), 100.0);
        assert_eq!(col(&case, &built, &row, "boom_under_percent"), 0.0);
        assert_eq!(col(&case, &built, &row, "boom_over_percent"), 0.0);
    }

    #[test]
    fn a_gate_that_follows_a_towed_boom_moves_with_it() {
        let src = TANK
            .replace(
                "thickness: 0.06)",
                "thickness: 0.06, motion: Towed(speed: -2.0))",
            )
            .replace(
                "time: (end: 0.01),",
                "time: (end: 0.01),\n        output: (gates: [(name: \"behind\", x: 0.7, follow: Some(\"boom\"))]),",
            );
        let case = parse_case_str(&src, Path::new("routes.ron")).unwrap_or_else(|e| panic!("{e}"));
        let built = build(&case);
        let g = gates(&case, &built);
        assert_eq!(g[0].name, "behind");
        assert!(!g[0].is_boom && g[0].moves_with.is_some());
        let mut routes = OilRoutes::new(&case, &built, built.particles.len());
        // at t = 0.25 s the boom has moved to x = 0.1 and the gate to x = 0.2: half the layer
        // (x ∈ [0.1, 0.3]) is beyond it
        let row = oil_row(&built.particles, &case, &built, 0.25, &[], &mut routes);
        let p = col(&case, &built, &row, "behind_passed_percent");
        assert!((p - 50.0).abs() < 1e-9, "{p}");
    }

    #[test]
    fn the_oil_profile_holds_the_oil_volume() {
        let case = parse_case_str(TANK, Path::new("routes.ron")).unwrap_or_else(|e| panic!("{e}"));
        let built = build(&case);
        let ps = &built.particles;
        let prof = oil_profile(ps, 0.0, 1.0, 0.02);
        let w = 0.04;
        let vol: f64 = prof.iter().map(|r| r[1] * w).sum();
        let want: f64 = (0..ps.len())
            .filter(|&i| ps.kind[i] == Kind::Fluid && ps.phase[i] == 1)
            .map(|i| ps.mass[i] / ps.rho[i])
            .sum();
        assert!((vol - want).abs() < 1e-12 * want.max(1.0));
        // the 4 cm layer over x ∈ [0.1, 0.3]: about 0.04 m thick there, nothing elsewhere
        let at = |x: f64| prof.iter().find(|r| (r[0] - x).abs() < 0.021).map(|r| r[1]);
        assert!((at(0.2).unwrap() - 0.04).abs() < 0.005, "{:?}", at(0.2));
        assert_eq!(at(0.7), Some(0.0));
        assert_eq!(
            prof.iter().map(|r| r[2]).sum::<f64>() as usize,
            (0..ps.len())
                .filter(|&i| ps.kind[i] == Kind::Fluid && ps.phase[i] == 1)
                .count()
        );
    }
}
