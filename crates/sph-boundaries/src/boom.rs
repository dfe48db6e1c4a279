//! A fixed oil boom: a rigid barrier of boundary particles standing in the water.
//!
//! The boom is placed at `x` (the middle of its thickness at the waterline) on the still-water
//! level `waterline`. Above the waterline it is a vertical rectangle of width `thickness` and
//! height `freeboard`. Below it, the skirt of depth `draught` is the same rectangle rotated by
//! the skirt angle θ about the waterline point (x, waterline): θ > 0 turns the skirt's lower
//! edge towards +x (the direction the waves travel, towards the beach), θ < 0 towards the
//! paddle, θ = 0 is a vertical boom. The outline is the hexagon through the top corners, the
//! waterline corners and the rotated bottom corners (`docs/boom.md` has the figure).
//!
//! Its particles are the wall particles of that closed outline, walked clockwise so that the
//! fluid is outside: `layers` rows inside every face, so a boom at least `layers`·Δx thick is
//! solid to the kernel and no fluid particle sees through it.

use crate::geometry::point_in_polygon_points;
use crate::walls::{WallLine, WallSet};
use nalgebra::Point2;

/// The shape and place of a boom (m, degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boom {
    /// x of the middle of the boom at the waterline (m).
    pub x: f64,
    /// Still-water level z (m).
    pub waterline: f64,
    /// Height above the waterline (m).
    pub freeboard: f64,
    /// Skirt depth below the waterline, along the skirt (m).
    pub draught: f64,
    /// Thickness (m).
    pub thickness: f64,
    /// Skirt angle θ (degrees), positive towards +x.
    pub angle_deg: f64,
}

impl Boom {
    /// The point at offset (u across, w up) from the waterline point in the skirt's frame.
    fn skirt_point(&self, u: f64, w: f64) -> Point2<f64> {
        let (s, c) = self.angle_deg.to_radians().sin_cos();
        Point2::new(self.x + u * c - w * s, self.waterline + u * s + w * c)
    }

    /// The outline, clockwise (the fluid on the left walking it), closed (first = last).
    pub fn outline(&self) -> Vec<Point2<f64>> {
        let t = 0.5 * self.thickness;
        let top = self.waterline + self.freeboard;
        let p = vec![
            Point2::new(self.x - t, top),
            Point2::new(self.x + t, top),
            Point2::new(self.x + t, self.waterline),
            self.skirt_point(t, -self.draught),
            self.skirt_point(-t, -self.draught),
            Point2::new(self.x - t, self.waterline),
            Point2::new(self.x - t, top),
        ];
        p
    }

    /// The lowest point of the skirt (m): where oil must pass to go under the boom.
    pub fn skirt_bottom(&self) -> f64 {
        self.outline()
            .iter()
            .map(|p| p.y)
            .fold(f64::INFINITY, f64::min)
    }

    /// The boom as a closed wall line (no-slip).
    pub fn wall_line(&self) -> WallLine {
        WallLine {
            points: self.outline(),
            free_slip: false,
        }
    }

    /// True if (x, z) is inside the boom's outline.
    pub fn contains(&self, x: f64, z: f64) -> bool {
        point_in_polygon_points(&self.outline(), x, z)
    }

    /// How far (x, z) is inside the boom's outline (m): the distance to the nearest face, ≤ 0
    /// outside (then −distance). For many points, [`Boom::prepared`] builds the outline once.
    pub fn depth_inside(&self, x: f64, z: f64) -> f64 {
        self.prepared().depth_inside(x, z)
    }

    /// The boom's outline and faces, built once for many [`PreparedBoom::depth_inside`] queries.
    pub fn prepared(&self) -> PreparedBoom {
        PreparedBoom {
            faces: WallSet::new(vec![self.wall_line()]),
        }
    }

    /// The boundary particles of the boom, `layers` rows inside its faces at spacing `dx`.
    pub fn particles(&self, dx: f64, layers: u32) -> Vec<crate::walls::WallParticle> {
        WallSet::new(vec![self.wall_line()])
            .particles(dx, layers)
            .into_iter()
            .filter(|p| self.contains(p.pos.x, p.pos.y))
            .collect()
    }
}

/// A boom's faces, built once: the queries of [`Boom::depth_inside`] without rebuilding the
/// outline per point (the oil gauges ask it for every oil particle at every sample).
#[derive(Clone, Debug)]
pub struct PreparedBoom {
    faces: WallSet,
}

impl PreparedBoom {
    /// As [`Boom::depth_inside`].
    pub fn depth_inside(&self, x: f64, z: f64) -> f64 {
        let d = self
            .faces
            .query(Point2::new(x, z))
            .map_or(f64::INFINITY, |q| q.distance);
        if point_in_polygon_points(&self.faces.lines()[0].points, x, z) {
            d
        } else {
            -d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boom(angle: f64) -> Boom {
        Boom {
            x: 12.5,
            waterline: 2.5,
            freeboard: 0.3,
            draught: 0.6,
            thickness: 0.25,
            angle_deg: angle,
        }
    }

    #[test]
    fn skirt_turns_about_the_waterline() {
        let b = boom(30.0);
        let o = b.outline();
        // bottom corners: the rotated ones, 0.6 m from the waterline corners' midpoint
        let mid = Point2::new(0.5 * (o[3].x + o[4].x), 0.5 * (o[3].y + o[4].y));
        assert!((mid.x - (12.5 + 0.6 * 0.5)).abs() < 1e-12, "{mid:?}");
        assert!((mid.y - (2.5 - 0.6 * 30f64.to_radians().cos())).abs() < 1e-12);
        assert!((boom(0.0).skirt_bottom() - 1.9).abs() < 1e-12);
        assert!(boom(-30.0).outline()[3].x < 12.5);
        assert!(b.contains(12.5, 2.6) && b.contains(mid.x, mid.y + 0.05));
        assert!(!b.contains(12.5 - 0.3, 2.0) && !b.contains(12.5, 3.0));
    }

    #[test]
    fn depth_inside_is_the_distance_to_the_nearest_face() {
        let b = boom(0.0);
        // the middle of the 0.25 m thickness, well below the top: 0.125 m from both sides
        assert!((b.depth_inside(12.5, 2.5) - 0.125).abs() < 1e-12);
        assert!((b.depth_inside(12.4, 2.5) - 0.025).abs() < 1e-12);
        // outside: minus the distance to the upstream face
        assert!((b.depth_inside(12.3, 2.5) + 0.075).abs() < 1e-12);
        // below the skirt's bottom (z = 1.9)
        assert!((b.depth_inside(12.5, 1.8) + 0.1).abs() < 1e-12);
    }

    #[test]
    fn particles_fill_the_boom_and_face_the_water() {
        for angle in [-30.0, 0.0, 30.0] {
            let b = boom(angle);
            let dx = 0.05;
            let ps = b.particles(dx, 3);
            assert!(ps.iter().all(|p| b.contains(p.pos.x, p.pos.y)));
            // about its area (0.9 × 0.25 m) / dx², the whole body being within 3 layers
            let n = ps.len() as f64;
            let area = 0.9 * 0.25 / (dx * dx);
            assert!(
                n > 0.7 * area && n < 1.3 * area,
                "{angle}°: {n} particles, area {area}"
            );
            // no two closer than dx/2
            for (i, p) in ps.iter().enumerate() {
                for q in &ps[i + 1..] {
                    assert!((p.pos - q.pos).norm() >= 0.5 * dx - 1e-12);
                }
            }
        }
    }
}
