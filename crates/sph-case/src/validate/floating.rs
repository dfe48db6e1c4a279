//! The checks of `geometry.bodies` and of floating booms: outlines that enclose an area,
//! floating entries with one of mass and density, a body that floats (it displaces its
//! weight before it is submerged) and is stable in pitch when pitch is free (GM > 0), lines
//! with positive lengths and stiffnesses.

use std::collections::HashMap;

use super::bbox::Bbox;
use super::checker::{num, Checker};
use crate::schema::{BodyMotionSpec, BoomMotion, BoundaryModel, Case, Floating, Line};
use sph_boundaries::Outline;

/// The bodies of `geometry.bodies` and every floating entry (bodies and booms).
pub(super) fn check_bodies(c: &mut Checker, case: &Case, walls_box: Option<Bbox>) {
    let mut names: HashMap<&str, String> = HashMap::new();
    for (i, b) in case.geometry.booms.iter().enumerate() {
        names.insert(&b.name, format!("geometry.booms.{i}"));
    }
    for (i, b) in case.geometry.bodies.iter().enumerate() {
        let base = format!("geometry.bodies.{i}");
        if b.name.trim().is_empty() {
            c.err(
                format!("{base}.name"),
                "expected a non-empty body name, found \"\"",
            );
        } else if let Some(other) = names.get(b.name.as_str()) {
            c.err(
                format!("{base}.name"),
                format!(
                    "expected a unique body name (booms count), found {:?}, the name of {other} too",
                    b.name
                ),
            );
        }
        names.insert(&b.name, base.clone());
        let path = format!("{base}.outline");
        if !check_outline(c, &path, &b.outline, walls_box) {
            continue;
        }
        let outline = case.body_outline(b);
        match &b.motion {
            BodyMotionSpec::Fixed => {}
            BodyMotionSpec::Towed { vx, vz } => {
                c.finite(&format!("{base}.motion.vx"), *vx, "a velocity (m/s)");
                c.finite(&format!("{base}.motion.vz"), *vz, "a velocity (m/s)");
            }
            BodyMotionSpec::Floating(f) => {
                check_floating(c, case, &format!("{base}.motion"), f, &outline)
            }
        }
    }
    for (i, b) in case.geometry.booms.iter().enumerate() {
        if let BoomMotion::Floating(f) = &b.motion {
            let ok = [b.freeboard, b.draught, b.thickness, b.angle, b.x]
                .iter()
                .all(|v| v.is_finite())
                && b.freeboard > 0.0
                && b.draught > 0.0
                && b.thickness > 0.0;
            if ok {
                let outline = case.boom_outline(b);
                check_floating(c, case, &format!("geometry.booms.{i}.motion"), f, &outline);
            }
        }
    }
}

/// At least 3 finite points, inside the walls' box, enclosing an area, no edge crossing
/// another.
fn check_outline(c: &mut Checker, path: &str, pts: &[(f64, f64)], walls_box: Option<Bbox>) -> bool {
    if pts.len() < 3 {
        c.err(
            path,
            format!("expected at least 3 points, found {}", pts.len()),
        );
        return false;
    }
    for (k, &(x, z)) in pts.iter().enumerate() {
        if !(x.is_finite() && z.is_finite()) {
            c.err(
                format!("{path}.{k}"),
                format!("expected a finite point, found ({}, {})", num(x), num(z)),
            );
            return false;
        }
        if let Some(b) = walls_box {
            let (bx0, bz0, bx1, bz1) = (b.x0, b.z0, b.x1, b.z1);
            if x < bx0 || x > bx1 || z < bz0 || z > bz1 {
                c.err(
                    format!("{path}.{k}"),
                    format!(
                        "expected a point within the walls' box [{}, {}] × [{}, {}], found ({}, {})",
                        num(bx0), num(bx1), num(bz0), num(bz1), num(x), num(z)
                    ),
                );
                return false;
            }
        }
    }
    let o = Outline::new(pts);
    if o.area() <= 0.0 {
        c.err(
            path,
            "expected an outline that encloses an area, found 0 m² (collinear points)",
        );
        return false;
    }
    if let Some((a, b)) = super::segments::crossing_edges(pts, true) {
        c.err(
            path,
            format!("expected a simple outline, found edge {a} crossing edge {b} (edge k joins point k to point k + 1)"),
        );
        return false;
    }
    true
}

/// A floating entry at `base` over `outline`.
fn check_floating(c: &mut Checker, case: &Case, base: &str, f: &Floating, outline: &Outline) {
    if case.geometry.boundary == BoundaryModel::Repulsive {
        c.err(
            base,
            "expected geometry.boundary: Dynamic or ModifiedDynamic for a floating body (the repulsive walls' normals do not turn with a body), found Repulsive",
        );
    }
    let ok_mass = match (f.density, f.mass) {
        (Some(d), None) => c.positive(&format!("{base}.density"), d, "a density > 0 (kg/m³)"),
        (None, Some(m)) => c.positive(&format!("{base}.mass"), m, "a mass > 0 (kg/m)"),
        (Some(_), Some(_)) => {
            c.err(
                format!("{base}.mass"),
                "expected exactly one of `density` and `mass`, found both",
            );
            false
        }
        (None, None) => {
            c.err(
                format!("{base}.density"),
                "expected exactly one of `density` and `mass`, found neither",
            );
            false
        }
    };
    let mut ok = ok_mass;
    if let Some(g) = f.cog {
        if !c.finite_point(&format!("{base}.cog"), g) {
            ok = false;
        } else {
            let (lo, hi) = outline.z_range();
            let xs = outline.points.iter().map(|p| p.x);
            let (xlo, xhi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
            if g.0 < xlo || g.0 > xhi || g.1 < lo || g.1 > hi {
                c.err(
                    format!("{base}.cog"),
                    format!(
                        "expected a centre of gravity within the body's box [{}, {}] × [{}, {}], found ({}, {})",
                        num(xlo), num(xhi), num(lo), num(hi), num(g.0), num(g.1)
                    ),
                );
                ok = false;
            }
        }
    }
    if let Some(i) = f.inertia {
        ok &= c.positive(
            &format!("{base}.inertia"),
            i,
            "a moment of inertia > 0 (kg m²/m)",
        );
    }
    if !(f.surge || f.heave || f.pitch) {
        c.err(
            format!("{base}.heave"),
            "expected at least one free degree of freedom (surge, heave, pitch), found none: use a fixed body",
        );
    }
    for (k, line) in f.lines.iter().enumerate() {
        check_line(c, &format!("{base}.lines.{k}"), line);
    }
    if !ok {
        return;
    }
    let props = f.mass_properties(outline);
    let rho_w = case.fluid.phases.first().map_or(1000.0, |p| p.rho0);
    let area = outline.area();
    match outline.hydrostatics(props.mass, props.cog.1, rho_w) {
        None if f.lines.is_empty() => c.err(
            format!("{base}.{}", if f.mass.is_some() { "mass" } else { "density" }),
            format!(
                "expected a body that floats: its mass {} kg/m is more than the {} kg/m of {} m² of water (the phase {:?}), so it sinks",
                num(props.mass), num(rho_w * area), num(area), case.fluid.phases.first().map_or("", |p| p.name.as_str())
            ),
        ),
        Some(h) if f.pitch && h.gm <= 0.0 && f.lines.is_empty() => c.err(
            format!("{base}.{}", if f.cog.is_some() { "cog" } else { "pitch" }),
            format!(
                "expected a body stable in pitch: its metacentric height GM is {} m (≤ 0) with the centre of gravity at z = {} m; lower it (cog) or set pitch: false",
                num(h.gm), num(props.cog.1)
            ),
        ),
        _ => {}
    }
}

fn check_line(c: &mut Checker, base: &str, line: &Line) {
    match line {
        Line::Elastic {
            at,
            anchor,
            length,
            stiffness,
            speed,
        } => {
            c.finite_point(&format!("{base}.at"), *at);
            c.finite_point(&format!("{base}.anchor"), *anchor);
            c.positive(&format!("{base}.length"), *length, "a length > 0 (m)");
            c.positive(
                &format!("{base}.stiffness"),
                *stiffness,
                "a stiffness > 0 (N/m per m)",
            );
            c.finite_point(&format!("{base}.speed"), *speed);
        }
        Line::Catenary {
            at,
            anchor,
            length,
            weight,
            stiffness,
        } => {
            let pts = c.finite_point(&format!("{base}.at"), *at)
                & c.finite_point(&format!("{base}.anchor"), *anchor);
            let l = c.positive(&format!("{base}.length"), *length, "a length > 0 (m)");
            c.positive(
                &format!("{base}.weight"),
                *weight,
                "a submerged weight > 0 (N/m per m)",
            );
            c.positive(
                &format!("{base}.stiffness"),
                *stiffness,
                "an axial stiffness EA > 0 (N per m)",
            );
            if pts && anchor.1 > at.1 {
                c.err(
                    format!("{base}.anchor"),
                    format!(
                        "expected the anchor of a catenary below the body's point (z = {} m), found z = {} m",
                        num(at.1),
                        num(anchor.1)
                    ),
                );
            }
            if pts && l {
                let span = ((at.0 - anchor.0).powi(2) + (at.1 - anchor.1).powi(2)).sqrt();
                if span >= *length * 1.05 {
                    c.err(
                        format!("{base}.length"),
                        format!(
                            "expected a catenary at least as long as the distance from its anchor to the body's point at rest ({} m, with 5 % stretch), found {} m",
                            num(span),
                            num(*length)
                        ),
                    );
                }
            }
        }
    }
}
