//! The checks of the walls of `geometry` and of its wall layers.

use super::bbox::{wall_bbox, Bbox};
use super::checker::{point, Checker};
use crate::schema::{Geometry, Wall};

/// `geometry.walls` and `geometry.layers`; returns the bounding box of the valid walls
/// (`None` if there is none).
pub(super) fn check_walls(c: &mut Checker, geo: &Geometry) -> Option<Bbox> {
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
            } => check_tank(c, &base, (*x0, *z0), *width, *height),
            Wall::Polyline { points, .. } => check_polyline(c, &base, points),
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
    walls_box
}

/// A tank of lower-left corner `(x0, z0)` at `base`; returns whether it is valid.
fn check_tank(c: &mut Checker, base: &str, (x0, z0): (f64, f64), width: f64, height: f64) -> bool {
    let a = c.finite(&format!("{base}.x0"), x0, "a finite left x0 (m)");
    let b = c.finite(&format!("{base}.z0"), z0, "a finite bottom z0 (m)");
    let w_ok = c.positive(&format!("{base}.width"), width, "an inner width > 0 (m)");
    let h_ok = c.positive(&format!("{base}.height"), height, "an inner height > 0 (m)");
    a && b && w_ok && h_ok
}

/// A polyline wall at `base`: at least 2 finite points, no zero-length segment, no point where
/// it turns straight back, no two segments that cross or touch; returns whether it is valid.
fn check_polyline(c: &mut Checker, base: &str, points: &[(f64, f64)]) -> bool {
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
    if !ok {
        return false;
    }
    if let Some(k) = super::segments::fold_back(points) {
        c.err(
            format!("{base}.points.{}", k + 1),
            format!(
                "expected a polyline that does not turn back on itself, found it going back \
                 along its own line at point {k} {}",
                point(points[k])
            ),
        );
        return false;
    }
    if let Some((i, j)) = super::segments::crossing_edges(points, false) {
        c.err(
            format!("{base}.points"),
            format!(
                "expected a polyline that does not cross or touch itself (its wall would have \
                 fluid on both sides), found segment {i}–{} crossing segment {j}–{}",
                i + 1,
                j + 1
            ),
        );
        return false;
    }
    true
}
