//! Rigid boundary bodies moved by a prescribed law (piston paddles and towed booms) or
//! floating ([`BodyLaw::Floating`]: the solver integrates their motion, `sph_physics::monaghan2003`;
//! this crate gives the load of their lines, [`crate::moorings`]).
//!
//! Body 0 is the fixed walls ([`sph_physics::FIXED_BODY`]); body b ≥ 1 is `laws[b − 1]`. A
//! particle of a body with reference position (x₀, z₀) is at (x₀ + X(t), z₀) with velocity
//! (U(t), 0): the predictor–corrector sets position and velocity at each sub-step's time
//! (t + Δt/2, then t + Δt), model.md eq. (22)–(24) and (27)–(28).

use crate::moorings::{LinePull, MooringLine};
use crate::wavemaker::PaddleLaw;
use sph_physics::{BodyMotion, FloatingBody, RigidState};

/// How one rigid body moves.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyLaw {
    /// Horizontal motion of a piston paddle.
    Piston(PaddleLaw),
    /// Translation at constant velocity (vx, vz) (m/s) from the reference position.
    Towed {
        /// Velocity x (m/s).
        vx: f64,
        /// Velocity z (m/s).
        vz: f64,
    },
    /// At rest.
    Fixed,
    /// Floating: moved by the solver, held by these lines.
    Floating(Vec<MooringLine>),
}

impl BodyLaw {
    /// Displacement (dx, dz) and velocity (vx, vz) at `t`.
    pub fn at(&self, t: f64) -> [f64; 4] {
        match self {
            BodyLaw::Piston(l) => {
                let (x, u) = l.at(t);
                [x, 0.0, u, 0.0]
            }
            BodyLaw::Towed { vx, vz } => [vx * t, vz * t, *vx, *vz],
            // a floating body's motion is the solver's; its law has no displacement
            BodyLaw::Fixed | BodyLaw::Floating(_) => [0.0; 4],
        }
    }

    /// The lines of a floating body (none for the others).
    pub fn lines(&self) -> &[MooringLine] {
        match self {
            BodyLaw::Floating(lines) => lines,
            _ => &[],
        }
    }
}

/// The moving bodies of a case.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RigidBodies {
    /// Law of body b at index b − 1.
    pub laws: Vec<BodyLaw>,
}

impl RigidBodies {
    /// The law of body `body` (None for the fixed walls).
    pub fn law(&self, body: u16) -> Option<&BodyLaw> {
        (body as usize)
            .checked_sub(1)
            .and_then(|b| self.laws.get(b))
    }

    /// Each line's pull on floating body `b` in state `s` at `t`.
    pub fn pulls(&self, b: &FloatingBody, s: &RigidState, t: f64) -> Vec<LinePull> {
        self.attached_pulls(b, s, t).map(|(_, pull)| pull).collect()
    }

    /// The shape of each line of floating body `b` in state `s` at `t`: `n` points from the
    /// anchor to the body ([`MooringLine::shape`]).
    pub fn line_shapes(
        &self,
        b: &FloatingBody,
        s: &RigidState,
        t: f64,
        n: usize,
    ) -> Vec<Vec<(f64, f64)>> {
        self.lines_of(b)
            .iter()
            .map(|line| line.shape(s.point(b, line.at()), t, n))
            .collect()
    }

    /// The lines of floating body `b` (none if it has no law).
    fn lines_of(&self, b: &FloatingBody) -> &[MooringLine] {
        self.law(b.body).map(|l| l.lines()).unwrap_or_default()
    }

    /// Each line of floating body `b`: where it is attached now (m) and its pull there.
    fn attached_pulls<'a>(
        &'a self,
        b: &'a FloatingBody,
        s: &'a RigidState,
        t: f64,
    ) -> impl Iterator<Item = ((f64, f64), LinePull)> + 'a {
        self.lines_of(b).iter().map(move |line| {
            let p = s.point(b, line.at());
            (p, line.pull(p, t))
        })
    }
}

impl BodyMotion for RigidBodies {
    fn load(&self, b: &FloatingBody, s: &RigidState, t: f64) -> [f64; 3] {
        let mut f = [0.0; 3];
        for ((px, pz), pull) in self.attached_pulls(b, s, t) {
            f[0] += pull.fx;
            f[1] += pull.fz;
            f[2] += (px - s.x) * pull.fz - (pz - s.z) * pull.fx;
        }
        f
    }

    fn stiffness(&self, body: u16) -> f64 {
        self.law(body)
            .map_or(0.0, |l| l.lines().iter().map(MooringLine::stiffness).sum())
    }

    fn state(&self, body: u16, x0: f64, z0: f64, t: f64) -> [f64; 4] {
        match (body as usize)
            .checked_sub(1)
            .and_then(|b| self.laws.get(b))
        {
            Some(l) => {
                let [dx, dz, vx, vz] = l.at(t);
                [x0 + dx, z0 + dz, vx, vz]
            }
            None => [x0, z0, 0.0, 0.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bodies_move_by_their_law() {
        let b = RigidBodies {
            laws: vec![
                BodyLaw::Towed { vx: 0.5, vz: 0.0 },
                BodyLaw::Piston(PaddleLaw::Regular {
                    stroke: 0.2,
                    period: 1.0,
                    ramp: 0.0,
                }),
            ],
        };
        assert_eq!(b.state(0, 1.0, 2.0, 3.0), [1.0, 2.0, 0.0, 0.0]);
        assert_eq!(b.state(1, 1.0, 2.0, 2.0), [2.0, 2.0, 0.5, 0.0]);
        let s = b.state(2, 1.0, 2.0, 0.25);
        assert!((s[0] - 1.1).abs() < 1e-12 && s[2].abs() < 1e-12);
        assert_eq!(b.state(9, 1.0, 2.0, 3.0), [1.0, 2.0, 0.0, 0.0]);
    }
}
