//! Prescribed motion of boundary bodies: the interface between the integrator, which moves
//! boundary particles at each sub-step, and whoever prescribes the motion (the wavemaker
//! paddles and towed booms of `sph-boundaries`).

/// Prescribed motion of boundary bodies (paddles, booms): the position and velocity at time
/// `t` of a particle of body `body` whose reference position is (x0, z0).
pub trait BodyMotion: Sync {
    /// Returns [x, z, vx, vz].
    fn state(&self, body: u16, x0: f64, z0: f64, t: f64) -> [f64; 4];
}

/// No moving bodies.
pub struct NoBodies;

impl BodyMotion for NoBodies {
    fn state(&self, _body: u16, x0: f64, z0: f64, _t: f64) -> [f64; 4] {
        [x0, z0, 0.0, 0.0]
    }
}
