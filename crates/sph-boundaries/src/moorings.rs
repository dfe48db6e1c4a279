//! Mooring and tow lines of floating bodies, quasi-static: the tension follows from where the
//! body's point is at each force evaluation, with no line dynamics.
//!
//! - **Elastic line** (a spring that goes slack): T = k (L − L₀) for L > L₀, else 0, along
//!   the straight line from the body's point to the anchor; the anchor may move at a constant
//!   speed (a tow point).
//! - **Elastic catenary** with part of its length resting on a frictionless bed: the
//!   horizontal and vertical tension (H, V) at the body's point solve the closed-form
//!   equations of an elastic catenary (Irvine 1981, *Cable Structures*; in the form of
//!   Jonkman 2007, NREL/TP-500-41958, eq. 2-1 to 2-4): with w the submerged weight per
//!   metre, L the unstretched length, EA the axial stiffness, x_F, z_F the body's point
//!   relative to the anchor,
//!   - some of the line on the bed (L_B = L − V/w > 0):
//!     x_F = L_B + (H/w) asinh(V/H) + H L/EA,
//!     z_F = (H/w)(√(1 + (V/H)²) − 1) + V²/(2 EA w);
//!   - fully suspended (V ≥ w L):
//!     x_F = (H/w)[asinh(V/H) − asinh((V − wL)/H)] + H L/EA,
//!     z_F = (H/w)[√(1 + (V/H)²) − √(1 + ((V − wL)/H)²)] + (V L − w L²/2)/EA;
//!
//!   solved by Newton's method from the starting values of Peyrot & Goulois (1979). A line so
//!   slack that x_F ≤ L − z_F hangs vertically from the body to the bed: H = 0, V = w z_F.

/// One line between a body point and an anchor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MooringLine {
    /// A straight elastic line, slack below its length.
    Elastic {
        /// The body's point at rest (m).
        at: (f64, f64),
        /// The anchor at t = 0 (m).
        anchor: (f64, f64),
        /// Unstretched length L₀ (m).
        length: f64,
        /// Stiffness k (N/m per m of depth).
        stiffness: f64,
        /// Anchor velocity (m/s).
        speed: (f64, f64),
    },
    /// A quasi-static elastic catenary from an anchor on the bed.
    Catenary {
        /// The body's point at rest (m).
        at: (f64, f64),
        /// The anchor (m).
        anchor: (f64, f64),
        /// Unstretched length L (m).
        length: f64,
        /// Submerged weight per metre w (N/m per m of depth).
        weight: f64,
        /// Axial stiffness EA (N per m of depth).
        stiffness: f64,
    },
}

/// A line's pull on the body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinePull {
    /// Tension at the body's point (N/m).
    pub tension: f64,
    /// Force on the body x (N/m).
    pub fx: f64,
    /// Force on the body z (N/m).
    pub fz: f64,
}

impl MooringLine {
    /// The body's point at rest (m).
    pub fn at(&self) -> (f64, f64) {
        match *self {
            MooringLine::Elastic { at, .. } | MooringLine::Catenary { at, .. } => at,
        }
    }

    /// The line's stiffness along its axis (N/m per m), for the body's Δt limit: k, or
    /// EA/L for a catenary (its stiffest, taut limit).
    pub fn stiffness(&self) -> f64 {
        match *self {
            MooringLine::Elastic { stiffness, .. } => stiffness,
            MooringLine::Catenary {
                stiffness, length, ..
            } => stiffness / length,
        }
    }

    /// The pull on the body when its point is at `p` (m) at time `t` (s).
    pub fn pull(&self, p: (f64, f64), t: f64) -> LinePull {
        match *self {
            MooringLine::Elastic {
                anchor,
                length,
                stiffness,
                speed,
                ..
            } => {
                let a = anchor_at(anchor, speed, t);
                let (dx, dz) = (a.0 - p.0, a.1 - p.1);
                let l = (dx * dx + dz * dz).sqrt();
                if l <= length || l == 0.0 {
                    return LinePull::default();
                }
                let tension = stiffness * (l - length);
                LinePull {
                    tension,
                    fx: tension * dx / l,
                    fz: tension * dz / l,
                }
            }
            MooringLine::Catenary {
                anchor,
                length,
                weight,
                stiffness,
                ..
            } => {
                let xf = p.0 - anchor.0;
                let zf = p.1 - anchor.1;
                let (h, v) = catenary(xf.abs(), zf.max(0.0), length, weight, stiffness);
                LinePull {
                    tension: (h * h + v * v).sqrt(),
                    fx: -h * xf.signum(),
                    fz: -v,
                }
            }
        }
    }
}

impl MooringLine {
    /// The line's shape at time `t` when the body's point is at `p` (m): `n` ≥ 2 points from
    /// the anchor (first) to `p` (last), evenly spaced in unstretched length along the line.
    /// An elastic line is drawn straight, taut or slack. A catenary is its quasi-static
    /// profile: the part on the bed, then the suspended part by the parametric form of the
    /// elastic catenary (Irvine 1981) that gives the equations of the module documentation
    /// at the fairlead; a line so slack that it hangs vertically lies on the bed to below the
    /// body's point, then rises to it.
    pub fn shape(&self, p: (f64, f64), t: f64, n: usize) -> Vec<(f64, f64)> {
        let n = n.max(2);
        let frac = |k: usize| k as f64 / (n - 1) as f64;
        match *self {
            MooringLine::Elastic { anchor, speed, .. } => {
                let a = anchor_at(anchor, speed, t);
                (0..n)
                    .map(|k| {
                        let f = frac(k);
                        (a.0 + f * (p.0 - a.0), a.1 + f * (p.1 - a.1))
                    })
                    .collect()
            }
            MooringLine::Catenary {
                anchor,
                length: l,
                weight: w,
                stiffness: ea,
                ..
            } => {
                let xf = p.0 - anchor.0;
                let zf = (p.1 - anchor.1).max(0.0);
                let sign = if xf < 0.0 { -1.0 } else { 1.0 };
                let (h, v) = catenary(xf.abs(), zf, l, w, ea);
                // (x, z) relative to the anchor at unstretched length s from it
                let along = |s: f64| -> (f64, f64) {
                    if h == 0.0 {
                        // slack: on the bed to below the point, then straight up
                        let bed = (l - zf).max(0.0);
                        return if s <= bed {
                            (xf.abs() * s / bed.max(f64::MIN_POSITIVE), 0.0)
                        } else {
                            (xf.abs(), (s - bed).min(zf))
                        };
                    }
                    // vertical tension at the anchor's end of the suspended part
                    let (grounded, va) = if v < w * l {
                        (l - v / w, 0.0)
                    } else {
                        (0.0, v - w * l)
                    };
                    if s <= grounded {
                        return (s * (1.0 + h / ea), 0.0);
                    }
                    let sigma = s - grounded;
                    let (ra, rs) = (va / h, (va + w * sigma) / h);
                    (
                        grounded * (1.0 + h / ea)
                            + (h / w) * (rs.asinh() - ra.asinh())
                            + h * sigma / ea,
                        (h / w) * ((1.0 + rs * rs).sqrt() - (1.0 + ra * ra).sqrt())
                            + (va * sigma + 0.5 * w * sigma * sigma) / ea,
                    )
                };
                (0..n)
                    .map(|k| {
                        let (x, z) = along(frac(k) * l);
                        (anchor.0 + sign * x, anchor.1 + z)
                    })
                    .collect()
            }
        }
    }
}

/// Where an anchor that starts at `anchor` and moves at `speed` is at `t`.
fn anchor_at(anchor: (f64, f64), speed: (f64, f64), t: f64) -> (f64, f64) {
    (anchor.0 + speed.0 * t, anchor.1 + speed.1 * t)
}

/// (x_F, z_F) of an elastic catenary with fairlead tensions (H, V) (the equations of the
/// module documentation).
fn catenary_ends(h: f64, v: f64, l: f64, w: f64, ea: f64) -> (f64, f64) {
    let vh = v / h;
    if v < w * l {
        let lb = l - v / w;
        (
            lb + (h / w) * vh.asinh() + h * l / ea,
            (h / w) * ((1.0 + vh * vh).sqrt() - 1.0) + v * v / (2.0 * ea * w),
        )
    } else {
        let va = (v - w * l) / h;
        (
            (h / w) * (vh.asinh() - va.asinh()) + h * l / ea,
            (h / w) * ((1.0 + vh * vh).sqrt() - (1.0 + va * va).sqrt())
                + (v * l - 0.5 * w * l * l) / ea,
        )
    }
}

/// Fairlead tensions (H, V) of an elastic catenary of length `l`, weight `w` per metre and
/// stiffness `ea` whose fairlead is `xf` ≥ 0 along and `zf` ≥ 0 above its anchor.
pub fn catenary(xf: f64, zf: f64, l: f64, w: f64, ea: f64) -> (f64, f64) {
    if xf <= l - zf {
        // slack: hangs vertically from the fairlead, the rest on the bed
        return (0.0, w * zf);
    }
    // Peyrot & Goulois starting values
    let lambda = if xf == 0.0 {
        1e6
    } else if (xf * xf + zf * zf).sqrt() >= l {
        0.2
    } else {
        (3.0 * ((l * l - zf * zf) / (xf * xf) - 1.0)).sqrt()
    };
    let mut h = (w * xf / (2.0 * lambda)).abs().max(1e-6 * w * l);
    let mut v = 0.5 * w * (zf / lambda.tanh() + l);
    let scale = l.max(1e-12);
    for _ in 0..100 {
        let (x, z) = catenary_ends(h, v, l, w, ea);
        let (ex, ez) = (x - xf, z - zf);
        if ex.abs().max(ez.abs()) < 1e-12 * scale {
            break;
        }
        let dh = 1e-7 * h.max(1e-9 * w * l);
        let dv = 1e-7 * v.abs().max(1e-9 * w * l);
        let (xh, zh) = catenary_ends(h + dh, v, l, w, ea);
        let (xv, zv) = catenary_ends(h, v + dv, l, w, ea);
        let (a, b) = ((xh - x) / dh, (xv - x) / dv);
        let (c, d) = ((zh - z) / dh, (zv - z) / dv);
        let det = a * d - b * c;
        if det == 0.0 || !det.is_finite() {
            break;
        }
        let step_h = (d * ex - b * ez) / det;
        let step_v = (a * ez - c * ex) / det;
        // damped: H stays positive
        let mut s = 1.0;
        while h - s * step_h <= 0.0 {
            s *= 0.5;
        }
        h -= s * step_h;
        v -= s * step_v;
    }
    (h, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A taut elastic tow line whose anchor moves away at 0.5 m/s.
    fn tow_line() -> MooringLine {
        MooringLine::Elastic {
            at: (0.0, 0.0),
            anchor: (1.0, 0.0),
            length: 1.0,
            stiffness: 10.0,
            speed: (0.5, 0.0),
        }
    }

    #[test]
    fn an_elastic_line_pulls_only_when_stretched() {
        let l = MooringLine::Elastic {
            at: (0.0, 0.0),
            anchor: (3.0, -4.0),
            length: 4.0,
            stiffness: 100.0,
            speed: (0.0, 0.0),
        };
        let p = l.pull((0.0, 0.0), 0.0);
        assert!((p.tension - 100.0).abs() < 1e-12);
        assert!((p.fx - 60.0).abs() < 1e-12 && (p.fz + 80.0).abs() < 1e-12);
        assert_eq!(l.pull((1.0, -1.0), 0.0), LinePull::default());
        // a tow point moving away
        let tow = tow_line();
        assert!((tow.pull((0.0, 0.0), 2.0).fx - 10.0).abs() < 1e-12);
    }

    #[test]
    fn the_catenary_satisfies_its_equations() {
        let (l, w, ea) = (10.0, 20.0, 1e6);
        for (xf, zf) in [(8.0, 3.0), (9.3, 3.0), (6.0, 5.0), (2.5, 7.9)] {
            let (h, v) = catenary(xf, zf, l, w, ea);
            let (x, z) = catenary_ends(h, v, l, w, ea);
            assert!(
                (x - xf).abs() < 1e-8 && (z - zf).abs() < 1e-8,
                "({xf}, {zf}): H {h}, V {v} give ({x}, {z})"
            );
            assert!(h > 0.0 && v > 0.0);
        }
        // slack: hangs vertically
        assert_eq!(catenary(3.0, 4.0, 10.0, 20.0, 1e6), (0.0, 80.0));
    }

    #[test]
    fn a_line_is_drawn_from_its_anchor_to_the_body() {
        let (l, w, ea) = (10.0, 20.0, 1e4);
        for (fair, anchor) in [
            ((8.0, 3.0), (0.0, 0.0)),  // partly on the bed
            ((-9.3, 3.0), (0.0, 0.0)), // left of its anchor, nearly taut
            ((6.0, 7.9), (0.0, 0.0)),  // fully suspended
            ((2.0, 4.0), (1.0, -1.0)), // slack: hangs vertically
        ] {
            let line = MooringLine::Catenary {
                at: (0.0, 0.0),
                anchor,
                length: l,
                weight: w,
                stiffness: ea,
            };
            let pts = line.shape(fair, 0.0, 33);
            assert_eq!(pts.len(), 33);
            assert_eq!(pts[0], anchor);
            let last = pts[32];
            assert!(
                (last.0 - fair.0).hypot(last.1 - fair.1) < 1e-6,
                "{fair:?}: ends at {last:?}"
            );
            // never below the anchor's bed, and rising or level from the anchor
            for p in pts.windows(2) {
                assert!(p[1].1 >= p[0].1 - 1e-12, "{fair:?}: {pts:?}");
            }
            // the stretched length is the unstretched length plus at most T L / EA
            let drawn: f64 = pts
                .windows(2)
                .map(|p| (p[1].0 - p[0].0).hypot(p[1].1 - p[0].1))
                .sum();
            let t = line.pull(fair, 0.0).tension;
            assert!(
                drawn <= l + t * l / ea + 1e-6
                    && drawn > 0.98 * l.min((fair.0 - anchor.0).abs() + fair.1 - anchor.1),
                "{fair:?}: length {drawn}"
            );
        }
        // a taut elastic tow line, its anchor moving
        let tow = tow_line();
        assert_eq!(
            tow.shape((0.0, 0.0), 2.0, 3),
            vec![(2.0, 0.0), (1.0, 0.0), (0.0, 0.0)]
        );
    }

    #[test]
    fn an_inextensible_catenary_matches_the_classical_formula() {
        // with the line partly on the bed: x_F = L − L_s + a asinh(L_s/a), L_s = √(z(z + 2a)),
        // a = H/w
        let (l, w) = (10.0, 5.0);
        let (h, v) = catenary(8.5, 2.0, l, w, 1e12);
        let a = h / w;
        let ls = (2.0 * (2.0 + 2.0 * a)).sqrt();
        assert!(
            (v - w * ls).abs() < 1e-6 * v,
            "V {v} against w L_s {}",
            w * ls
        );
        assert!((l - ls + a * (ls / a).asinh() - 8.5).abs() < 1e-6);
        // the pull on a body right of its anchor is towards the anchor and down
        let line = MooringLine::Catenary {
            at: (0.0, 0.0),
            anchor: (-8.5, -2.0),
            length: l,
            weight: w,
            stiffness: 1e12,
        };
        let p = line.pull((0.0, 0.0), 0.0);
        assert!((p.fx + h).abs() < 1e-9 && (p.fz + v).abs() < 1e-9);
    }
}
