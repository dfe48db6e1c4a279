//! Weakly compressible SPH physics (model.md §1–2): structure-of-arrays particles, the Tait
//! equation of state, the pair loop of the momentum and continuity equations with its
//! viscosity and wall terms, the Shepard filter, and predictor–corrector time stepping.
//!
//! Each model from a paper lives in one file named after it:
//! [`tait`] (eq. 19), [`monaghan1992`] (artificial viscosity), [`monaghan2005`] (laminar
//! multi-fluid viscosity, eq. 7), [`monaghan_kos1999`] (repulsive walls), [`shepard`]
//! (density filter), [`monaghan1989`] (predictor–corrector, eq. 22–24, and Δt),
//! [`molteni_colagrossi2009`] and [`fourtakas2019`] (optional density diffusion),
//! [`grenier2009`] (interface pressure term, eq. 8), [`morris2000`] (surface tension,
//! eq. 9–18), [`altomare2017`] (damping zone).

#![warn(missing_docs)]

pub mod altomare2017;
pub mod body_motion;
pub mod colagrossi_landrini2003;
pub mod crespo2007;
pub mod forces;
pub mod fourtakas2019;
pub mod grenier2009;
pub mod initial;
pub mod molteni_colagrossi2009;
pub mod monaghan1989;
pub mod monaghan1992;
pub mod monaghan2005;
pub mod monaghan_kos1999;
pub mod morris2000;
pub mod params;
pub mod particles;
pub mod scheme;
pub mod shepard;
pub mod solver;
pub mod tait;
pub mod terms;

pub use altomare2017::DampingZone;
pub use body_motion::{BodyMotion, NoBodies};
pub use params::{DensityDiffusion, Params, PhaseParams, ViscosityKind, WallModel};
pub use particles::{flags, Kind, NewParticle, Particles, FIXED_BODY};
pub use solver::{fixed_chunk_sum, update_pressure, Solver};
pub use tait::Tait;

#[cfg(test)]
mod tests;
