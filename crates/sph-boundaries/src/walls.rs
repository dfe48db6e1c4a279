//! Wall geometry and its boundary particles.
//!
//! A wall is a polyline with the fluid on its LEFT when walked from the first point to the
//! last (counter-clockwise around the fluid). Its particles are laid in `layers` rows parallel
//! to each segment, at depths (l + ½)Δx behind the wall line (l = 0, 1, …), at a spacing of
//! about Δx along it, so that a fluid lattice at (i + ½)Δx in front of the line continues the
//! wall lattice without a gap. Each segment's rows are extended by `layers`·Δx past its ends to
//! fill corners; of the candidates only those behind the union of all walls (on the wall side of
//! the nearest segment, within `layers`·Δx) are kept, and of two candidates closer than Δx/2 the
//! first one generated. Straight walls, tanks, slopes and beaches all come from this one rule.

use nalgebra::{Point2, Vector2};
use std::collections::HashMap;

/// One polyline wall.
#[derive(Clone, Debug, PartialEq)]
pub struct WallLine {
    /// Vertices (m), at least two; fluid on the left.
    pub points: Vec<Point2<f64>>,
    /// Free-slip (no viscous term between fluid and this wall).
    pub free_slip: bool,
}

/// A generated wall particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallParticle {
    /// Position (m).
    pub pos: Point2<f64>,
    /// Unit wall normal, pointing into the fluid.
    pub normal: Vector2<f64>,
    /// From the particle to its ghost node, its mirror image through the nearest point of the
    /// walls (a corner's vertex where that is nearest), twice its distance to the wall line:
    /// where the modified dynamic boundary condition (`sph_physics::english2021`) samples
    /// the fluid for it.
    pub ghost: Vector2<f64>,
    /// From a free-slip wall.
    pub free_slip: bool,
}

#[derive(Clone, Copy, Debug)]
struct Segment {
    a: Point2<f64>,
    t: Vector2<f64>,
    n: Vector2<f64>,
    len: f64,
    line: usize,
}

/// All walls of a case, with distance and side queries.
#[derive(Clone, Debug)]
pub struct WallSet {
    lines: Vec<WallLine>,
    segments: Vec<Segment>,
}

/// Result of a distance query against a [`WallSet`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallDistance {
    /// Distance to the nearest wall line (m).
    pub distance: f64,
    /// True if the point is on the fluid side of the nearest wall.
    pub fluid_side: bool,
    /// Unit normal (into the fluid) at the nearest point.
    pub normal: Vector2<f64>,
    /// The nearest point of the walls.
    pub nearest: Point2<f64>,
    /// Index of the wall line.
    pub line: usize,
}

impl WallSet {
    /// The set of walls. Zero-length segments are skipped.
    pub fn new(lines: Vec<WallLine>) -> Self {
        let mut segments = Vec::new();
        for (li, l) in lines.iter().enumerate() {
            for w in l.points.windows(2) {
                let d = w[1] - w[0];
                let len = d.norm();
                if len <= 0.0 {
                    continue;
                }
                let t = d / len;
                segments.push(Segment {
                    a: w[0],
                    t,
                    n: Vector2::new(-t.y, t.x),
                    len,
                    line: li,
                });
            }
        }
        WallSet { lines, segments }
    }

    /// The wall lines.
    pub fn lines(&self) -> &[WallLine] {
        &self.lines
    }

    /// Distance from `p` to the nearest wall and the side it is on. Where the nearest point is a
    /// vertex shared by several segments, the side follows the sum of their normals.
    pub fn query(&self, p: Point2<f64>) -> Option<WallDistance> {
        let mut best = f64::INFINITY;
        let mut found: Vec<(usize, Point2<f64>)> = Vec::new();
        for (k, s) in self.segments.iter().enumerate() {
            let u = (p - s.a).dot(&s.t).clamp(0.0, s.len);
            let q = s.a + s.t * u;
            let d = (p - q).norm();
            let tol = 1e-9 * (1.0 + best.abs().min(1e6));
            if d < best - tol {
                best = d;
                found.clear();
                found.push((k, q));
            } else if (d - best).abs() <= tol {
                found.push((k, q));
            }
        }
        let &(k0, q0) = found.first()?;
        let mut nsum = Vector2::zeros();
        for &(k, _) in &found {
            nsum += self.segments[k].n;
        }
        let normal = if nsum.norm() > 1e-12 {
            nsum.normalize()
        } else {
            self.segments[k0].n
        };
        let side = (p - q0).dot(&normal);
        Some(WallDistance {
            distance: best,
            fluid_side: side > 0.0 || (best == 0.0),
            normal,
            nearest: q0,
            line: self.segments[k0].line,
        })
    }

    /// Bounding box (xmin, zmin, xmax, zmax) of all wall vertices.
    pub fn bbox(&self) -> Option<(f64, f64, f64, f64)> {
        let mut it = self.lines.iter().flat_map(|l| l.points.iter());
        let first = it.next()?;
        let mut b = (first.x, first.y, first.x, first.y);
        for p in it {
            b.0 = b.0.min(p.x);
            b.1 = b.1.min(p.y);
            b.2 = b.2.max(p.x);
            b.3 = b.3.max(p.y);
        }
        Some(b)
    }

    /// Boundary particles for all walls, `layers` rows deep at spacing `dx`, in a fixed
    /// (deterministic) order.
    pub fn particles(&self, dx: f64, layers: u32) -> Vec<WallParticle> {
        self.lattice(dx, layers, 0.0)
    }

    /// As [`WallSet::particles`], but no particle lies nearer than Δx/2 to any wall line, so
    /// that the first layer stands Δx/2 behind the surface everywhere. On straight walls
    /// meeting at right angles this is the same set; where an outline is made of segments
    /// shorter than Δx (a rounded bilge), the rows that [`WallSet::particles`] extends past
    /// each short segment's ends would otherwise claim places on the outline itself, and the
    /// body would stand Δx/2 proud of its outline there (`geometry.bodies` use this).
    pub fn particles_clear(&self, dx: f64, layers: u32) -> Vec<WallParticle> {
        self.lattice(dx, layers, 0.5 * dx * (1.0 - 1e-6))
    }

    /// The layered lattice of [`WallSet::particles`], keeping only candidates at least
    /// `clear` from every wall line.
    fn lattice(&self, dx: f64, layers: u32, clear: f64) -> Vec<WallParticle> {
        let depth = layers as f64 * dx;
        let mut kept: Vec<WallParticle> = Vec::new();
        let cell = 0.5 * dx;
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        let key = |p: &Point2<f64>| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
        let ext = layers as i64 + 1;
        for (si, s) in self.segments.iter().enumerate() {
            let ns = ((s.len / dx).round() as i64).max(1);
            let ds = s.len / ns as f64;
            // Extend the rows past an end only where another segment joins it (a corner);
            // a free end stops where the wall stops.
            let b = s.a + s.t * s.len;
            let joined = |p: Point2<f64>| {
                self.segments.iter().enumerate().any(|(k, o)| {
                    k != si
                        && ((o.a - p).norm() < 1e-9 * (1.0 + dx)
                            || (o.a + o.t * o.len - p).norm() < 1e-9 * (1.0 + dx))
                })
            };
            let k0 = if joined(s.a) { -ext } else { 0 };
            let k1 = if joined(b) { ns + ext } else { ns };
            for l in 0..layers {
                let off = (l as f64 + 0.5) * dx;
                for k in k0..k1 {
                    let along = (k as f64 + 0.5) * ds;
                    let p = s.a + s.t * along - s.n * off;
                    let Some(q) = self.query(p) else { continue };
                    if q.fluid_side || q.distance > depth + 1e-9 * dx || q.distance < clear {
                        continue;
                    }
                    let (cx, cz) = key(&p);
                    let mut clash = false;
                    'outer: for ix in cx - 1..=cx + 1 {
                        for iz in cz - 1..=cz + 1 {
                            if let Some(v) = grid.get(&(ix, iz)) {
                                for &m in v {
                                    if (kept[m].pos - p).norm() < 0.5 * dx {
                                        clash = true;
                                        break 'outer;
                                    }
                                }
                            }
                        }
                    }
                    if clash {
                        continue;
                    }
                    grid.entry((cx, cz)).or_default().push(kept.len());
                    kept.push(WallParticle {
                        pos: p,
                        normal: q.normal,
                        ghost: 2.0 * (q.nearest - p),
                        free_slip: self.lines[q.line].free_slip,
                    });
                }
            }
        }
        kept
    }
}

/// The walls of a rectangular tank [x0, x0 + width] × [z0, z0 + height]: sides with `side_slip`
/// (free-slip if true), bed (and lid, if `closed`) with `bed_slip`.
pub fn tank(
    x0: f64,
    z0: f64,
    width: f64,
    height: f64,
    closed: bool,
    side_free_slip: bool,
    bed_free_slip: bool,
) -> Vec<WallLine> {
    let (x1, z1) = (x0 + width, z0 + height);
    let p = Point2::new;
    let mut v = vec![
        WallLine {
            points: vec![p(x0, z1), p(x0, z0)],
            free_slip: side_free_slip,
        },
        WallLine {
            points: vec![p(x0, z0), p(x1, z0)],
            free_slip: bed_free_slip,
        },
        WallLine {
            points: vec![p(x1, z0), p(x1, z1)],
            free_slip: side_free_slip,
        },
    ];
    if closed {
        v.push(WallLine {
            points: vec![p(x1, z1), p(x0, z1)],
            free_slip: bed_free_slip,
        });
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tank_walls_continue_the_fluid_lattice() {
        let dx = 0.1;
        let set = WallSet::new(tank(0.0, 0.0, 1.0, 0.5, false, false, false));
        let parts = set.particles(dx, 3);
        // Bed: 10 + 2·3 columns × 3 rows; sides: 5 rows × 3 columns each; the two outermost
        // corner particles (2.5√2·dx > 3dx behind the corner) are not needed.
        assert_eq!(parts.len(), 16 * 3 + 2 * 5 * 3 - 2);
        for w in &parts {
            // every particle sits on the lattice (i + ½)dx
            let fx = (w.pos.x / dx - 0.5).round() - (w.pos.x / dx - 0.5);
            let fz = (w.pos.y / dx - 0.5).round() - (w.pos.y / dx - 0.5);
            assert!(fx.abs() < 1e-9 && fz.abs() < 1e-9, "{:?}", w.pos);
            // and outside the fluid box, no higher than the walls
            assert!(w.pos.x < 0.0 || w.pos.x > 1.0 || w.pos.y < 0.0);
            assert!(w.pos.y < 0.5);
        }
        // no duplicates
        for (i, a) in parts.iter().enumerate() {
            for b in &parts[i + 1..] {
                assert!((a.pos - b.pos).norm() > 0.5 * dx);
            }
        }
        // corner filled: (−0.05, −0.05) present
        assert!(parts
            .iter()
            .any(|w| (w.pos - Point2::new(-0.05, -0.05)).norm() < 1e-9));
        // bed normals point up, left wall normals point right
        let bed = parts
            .iter()
            .find(|w| (w.pos - Point2::new(0.55, -0.15)).norm() < 1e-9)
            .unwrap();
        assert!((bed.normal - Vector2::new(0.0, 1.0)).norm() < 1e-12);
        let left = parts
            .iter()
            .find(|w| (w.pos - Point2::new(-0.15, 0.25)).norm() < 1e-9)
            .unwrap();
        assert!((left.normal - Vector2::new(1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn ghost_nodes_mirror_each_particle_through_the_nearest_wall_point() {
        let dx = 0.1;
        let set = WallSet::new(tank(0.0, 0.0, 1.0, 0.5, false, false, false));
        let parts = set.particles(dx, 3);
        let at = |x: f64, z: f64| {
            parts
                .iter()
                .find(|w| (w.pos - Point2::new(x, z)).norm() < 1e-9)
                .unwrap()
                .ghost
        };
        // under the bed: straight up, twice the depth
        assert!((at(0.55, -0.25) - Vector2::new(0.0, 0.5)).norm() < 1e-12);
        // behind the left wall: to the right
        assert!((at(-0.05, 0.25) - Vector2::new(0.1, 0.0)).norm() < 1e-12);
        // in the corner: through the corner's vertex
        assert!((at(-0.15, -0.05) - Vector2::new(0.3, 0.1)).norm() < 1e-12);
        // every ghost lies on the fluid side, twice its particle's distance from the walls
        // away from it
        for w in &parts {
            let g = set.query(w.pos + w.ghost).unwrap();
            let me = set.query(w.pos).unwrap();
            assert!(g.fluid_side && g.distance > 0.0, "{:?}", w.pos);
            assert!(
                (w.ghost.norm() - 2.0 * me.distance).abs() < 1e-12,
                "{:?}",
                w.pos
            );
        }
    }

    #[test]
    fn side_queries() {
        let set = WallSet::new(tank(0.0, 0.0, 1.0, 1.0, false, true, false));
        let q = set.query(Point2::new(0.5, 0.2)).unwrap();
        assert!(q.fluid_side && (q.distance - 0.2).abs() < 1e-12);
        let q = set.query(Point2::new(0.5, -0.2)).unwrap();
        assert!(!q.fluid_side);
        let q = set.query(Point2::new(-0.1, -0.1)).unwrap();
        assert!(!q.fluid_side);
        let q = set.query(Point2::new(0.05, 0.5)).unwrap();
        assert!(q.fluid_side && set.lines()[q.line].free_slip);
    }

    #[test]
    fn sloping_beach_has_particles_under_the_slope_only() {
        let dx = 0.05;
        let p = Point2::new;
        let set = WallSet::new(vec![WallLine {
            points: vec![p(0.0, 1.0), p(0.0, 0.0), p(2.0, 0.0), p(4.0, 1.0)],
            free_slip: false,
        }]);
        let parts = set.particles(dx, 3);
        for w in &parts {
            let q = set.query(w.pos).unwrap();
            assert!(!q.fluid_side);
            assert!(q.distance <= 3.0 * dx + 1e-9);
        }
        // the slope is covered: a point just under the middle of the slope has a particle near
        let mid = p(3.0, 0.5) - Vector2::new(-1.0, 2.0).normalize() * (0.5 * dx);
        assert!(parts.iter().any(|w| (w.pos - mid).norm() < 0.75 * dx));
    }
}
