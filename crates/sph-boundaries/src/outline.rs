//! The closed outline of a rigid body: its boundary particles, its mass properties (area,
//! centroid, polar moment) and its hydrostatics when it floats upright (Archimedes' draught
//! and the metacentric height, for `sph check`).

use crate::geometry::point_in_polygon_points;
use crate::walls::{WallLine, WallParticle, WallSet};
use nalgebra::Point2;

/// A closed polygon, stored clockwise (so that, as a wall line, the fluid is outside).
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// Vertices (m), clockwise, the last joined to the first.
    pub points: Vec<Point2<f64>>,
}

/// Upright hydrostatics of a floating outline in water of density ρ_w.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hydrostatics {
    /// The waterline level at equilibrium (m).
    pub waterline: f64,
    /// Draught: waterline level minus the outline's lowest point (m).
    pub draught: f64,
    /// Submerged area (m²).
    pub displaced: f64,
    /// Centre of buoyancy z (m).
    pub z_b: f64,
    /// Metacentric height GM = z_B + I_wl/V − z_G (m); positive is stable in pitch.
    pub gm: f64,
}

impl Outline {
    /// The outline through `points` (either direction).
    pub fn new(points: &[(f64, f64)]) -> Self {
        let mut p: Vec<Point2<f64>> = points.iter().map(|&(x, z)| Point2::new(x, z)).collect();
        if signed_area(&p) > 0.0 {
            p.reverse();
        }
        Outline { points: p }
    }

    /// Area (m²).
    pub fn area(&self) -> f64 {
        signed_area(&self.points).abs()
    }

    /// Centroid (m).
    pub fn centroid(&self) -> (f64, f64) {
        centroid(&self.points)
    }

    /// ∫ |r − c|² dA over the outline, c its centroid (m⁴): the moment of inertia of a
    /// uniform unit density.
    pub fn polar_moment(&self) -> f64 {
        let (cx, cz) = self.centroid();
        let p: Vec<Point2<f64>> = self
            .points
            .iter()
            .map(|q| Point2::new(q.x - cx, q.y - cz))
            .collect();
        let n = p.len();
        let mut sum = 0.0;
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            let cross = a.x * b.y - b.x * a.y;
            sum += cross * (a.x * a.x + a.x * b.x + b.x * b.x + a.y * a.y + a.y * b.y + b.y * b.y);
        }
        (sum / 12.0).abs()
    }

    /// The outline as a closed wall line (the fluid outside).
    pub fn wall_line(&self) -> WallLine {
        let mut points = self.points.clone();
        points.push(self.points[0]);
        WallLine {
            points,
            free_slip: false,
        }
    }

    /// Whether (x, z) is inside.
    pub fn contains(&self, x: f64, z: f64) -> bool {
        point_in_polygon_points(&self.points, x, z)
    }

    /// The body's boundary particles: the wall lattice of its outline, `layers` deep,
    /// inside it, none nearer than Δx/2 to the outline ([`WallSet::particles_clear`]).
    pub fn particles(&self, dx: f64, layers: u32) -> Vec<WallParticle> {
        WallSet::new(vec![self.wall_line()])
            .particles_clear(dx, layers)
            .into_iter()
            .filter(|p| self.contains(p.pos.x, p.pos.y))
            .collect()
    }

    /// Lowest and highest z (m).
    pub fn z_range(&self) -> (f64, f64) {
        self.points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            })
    }

    /// The part below the level z = `level`.
    pub fn below(&self, level: f64) -> Vec<Point2<f64>> {
        clip_below(&self.points, level)
    }

    /// Upright equilibrium of a body of `mass` (kg/m) with centre of gravity at height `z_g`
    /// in water of density `rho_w`: None if it sinks (its whole area displaces less).
    pub fn hydrostatics(&self, mass: f64, z_g: f64, rho_w: f64) -> Option<Hydrostatics> {
        let target = mass / rho_w;
        let (lo, hi) = self.z_range();
        if target >= self.area() || target <= 0.0 {
            return None;
        }
        let (mut a, mut b) = (lo, hi);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if signed_area(&self.below(m)).abs() < target {
                a = m;
            } else {
                b = m;
            }
        }
        let waterline = 0.5 * (a + b);
        let sub = self.below(waterline);
        let displaced = signed_area(&sub).abs();
        let z_b = centroid(&sub).1;
        let i_wl = waterplane_moment(&self.points, waterline);
        Some(Hydrostatics {
            waterline,
            draught: waterline - lo,
            displaced,
            z_b,
            gm: z_b + i_wl / displaced - z_g,
        })
    }
}

/// Shoelace signed area (positive counter-clockwise).
fn signed_area(p: &[Point2<f64>]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        * 0.5
}

fn centroid(p: &[Point2<f64>]) -> (f64, f64) {
    let n = p.len();
    let a = signed_area(p);
    let (mut cx, mut cz) = (0.0, 0.0);
    for i in 0..n {
        let (u, v) = (p[i], p[(i + 1) % n]);
        let cross = u.x * v.y - v.x * u.y;
        cx += (u.x + v.x) * cross;
        cz += (u.y + v.y) * cross;
    }
    (cx / (6.0 * a), cz / (6.0 * a))
}

/// Sutherland–Hodgman: the polygon clipped to z ≤ level.
fn clip_below(p: &[Point2<f64>], level: f64) -> Vec<Point2<f64>> {
    let n = p.len();
    let mut out = Vec::with_capacity(n + 2);
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        let (ina, inb) = (a.y <= level, b.y <= level);
        if ina {
            out.push(a);
        }
        if ina != inb {
            let s = (level - a.y) / (b.y - a.y);
            out.push(Point2::new(a.x + s * (b.x - a.x), level));
        }
    }
    out
}

/// The second moment of the waterplane about its centre, I_wl = ∫ (x − x̄)² dx over the
/// chords where z = `level` cuts the polygon (m³ per m of depth).
fn waterplane_moment(p: &[Point2<f64>], level: f64) -> f64 {
    let n = p.len();
    let mut xs: Vec<f64> = (0..n)
        .filter_map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            ((a.y <= level) != (b.y <= level))
                .then(|| a.x + (level - a.y) / (b.y - a.y) * (b.x - a.x))
        })
        .collect();
    xs.sort_by(f64::total_cmp);
    let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
    for c in xs.chunks_exact(2) {
        let (a, b) = (c[0], c[1]);
        s0 += b - a;
        s1 += (b * b - a * a) / 2.0;
        s2 += (b * b * b - a * a * a) / 3.0;
    }
    if s0 > 0.0 {
        s2 - s1 * s1 / s0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f64, z0: f64, w: f64, h: f64) -> Outline {
        Outline::new(&[(x0, z0), (x0 + w, z0), (x0 + w, z0 + h), (x0, z0 + h)])
    }

    #[test]
    fn mass_properties_of_a_rectangle() {
        let r = rect(1.0, 2.0, 0.4, 0.2);
        assert!((r.area() - 0.08).abs() < 1e-15);
        let (cx, cz) = r.centroid();
        assert!((cx - 1.2).abs() < 1e-14 && (cz - 2.1).abs() < 1e-14);
        // (w³h + h³w)/12
        let j = (0.4f64.powi(3) * 0.2 + 0.2f64.powi(3) * 0.4) / 12.0;
        assert!((r.polar_moment() - j).abs() < 1e-15);
        // stored clockwise whichever way it was given
        assert!(signed_area(&r.points) < 0.0);
        assert_eq!(r.points.len(), 4);
    }

    #[test]
    fn a_half_dense_box_floats_at_half_its_height() {
        let r = rect(0.0, 0.0, 0.4, 0.2);
        let m = 500.0 * r.area();
        let h = r.hydrostatics(m, 0.1, 1000.0).unwrap();
        assert!((h.draught - 0.1).abs() < 1e-12, "{h:?}");
        assert!((h.z_b - 0.05).abs() < 1e-12);
        // GM = KB + B²/(12 D) − KG = 0.05 + 0.16/1.2 − 0.1
        assert!((h.gm - (0.05 + 0.16 / 1.2 - 0.1)).abs() < 1e-12, "{h:?}");
        assert!(r.hydrostatics(1000.0 * r.area(), 0.1, 1000.0).is_none());
        // a tall thin box is unstable
        let t = rect(0.0, 0.0, 0.1, 1.0);
        let h = t.hydrostatics(500.0 * t.area(), 0.5, 1000.0).unwrap();
        assert!(h.gm < 0.0, "{h:?}");
    }

    #[test]
    fn particles_fill_the_outline() {
        let r = rect(0.0, 0.0, 0.4, 0.2);
        let dx = 0.02;
        let ps = r.particles(dx, 3);
        assert!(ps.iter().all(|p| r.contains(p.pos.x, p.pos.y)));
        // three layers of a 20 x 10 lattice: all but the 14 x 4 core
        assert_eq!(ps.len(), 20 * 10 - 14 * 4);
    }

    #[test]
    fn particles_of_a_rounded_outline_stand_half_a_spacing_inside_it() {
        // a 0.4 x 0.25 section with bilges of radius 0.05 in six segments each, far shorter
        // than dx: the rows along each one must not claim places on the outline
        let (r, n) = (0.05, 6);
        let arc = |cx: f64, cz: f64, a0: f64| {
            (0..=n).map(move |k| {
                let a = a0 + 0.5 * std::f64::consts::PI * k as f64 / n as f64;
                (cx + r * a.cos(), cz + r * a.sin())
            })
        };
        let pi = std::f64::consts::PI;
        let mut pts: Vec<(f64, f64)> = arc(r, r, pi).collect();
        pts.extend(arc(0.4 - r, r, 1.5 * pi));
        pts.extend([(0.4, 0.25), (0.0, 0.25)]);
        let o = Outline::new(&pts);
        let walls = WallSet::new(vec![o.wall_line()]);
        let dx = 0.04;
        let ps = o.particles(dx, 3);
        assert!(!ps.is_empty());
        for p in &ps {
            let d = walls.query(p.pos).unwrap().distance;
            assert!(
                d >= 0.5 * dx * (1.0 - 1e-6),
                "{:?} is {d} from the outline",
                p.pos
            );
            assert!(o.contains(p.pos.x, p.pos.y));
        }
        // the bottom row is the first layer, Δx/2 above the keel
        let low = ps.iter().map(|p| p.pos.y).fold(f64::INFINITY, f64::min);
        assert!((low - 0.5 * dx).abs() < 1e-9, "{low}");
    }
}
