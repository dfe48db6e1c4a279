//! Axis-aligned bounding boxes of walls and blocks, for the checks that a block, probe or
//! gauge lies inside the walls.

use std::fmt;

use super::checker::num;
use crate::schema::{Block, Wall};

/// An axis-aligned box [x0, x1] × [z0, z1] (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Bbox {
    pub(super) x0: f64,
    pub(super) z0: f64,
    pub(super) x1: f64,
    pub(super) z1: f64,
}

impl Bbox {
    pub(super) fn of_points(points: &[(f64, f64)]) -> Option<Bbox> {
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

    pub(super) fn union(self, o: Bbox) -> Bbox {
        Bbox {
            x0: self.x0.min(o.x0),
            z0: self.z0.min(o.z0),
            x1: self.x1.max(o.x1),
            z1: self.z1.max(o.z1),
        }
    }

    pub(super) fn contains(&self, o: &Bbox, tol: f64) -> bool {
        o.x0 >= self.x0 - tol
            && o.x1 <= self.x1 + tol
            && o.z0 >= self.z0 - tol
            && o.z1 <= self.z1 + tol
    }

    pub(super) fn contains_point(&self, (x, z): (f64, f64), tol: f64) -> bool {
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

    pub(super) fn is_finite(&self) -> bool {
        self.x0.is_finite() && self.z0.is_finite() && self.x1.is_finite() && self.z1.is_finite()
    }
}

/// A computed number rounded to 12 significant digits (0.3 − 0.05 shows as 0.25).
pub(super) fn rounded(v: f64) -> String {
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
pub(super) fn wall_bbox(w: &Wall) -> Option<Bbox> {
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
pub(super) fn block_bbox(b: &Block) -> Option<Bbox> {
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
