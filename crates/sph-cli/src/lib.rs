//! The `sph` command's library: the commands above the embeddable driver
//! ([`sph_sim`]) and the case format ([`sph_case`]): `sph check` ([`check`]), the integrator choice ([`integrator`]), the boom study
//! ([`study`], `sph study`), sweeps over case fields ([`sweep`]), PNG line plots ([`plot`]),
//! PNG/GIF pictures of a run's particles ([`render`]), the size-limit options ([`limits`]), the progress bar ([`progress`]) and a
//! queue of runs at once ([`jobs`]).

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod check;
pub mod integrator;
pub mod jobs;
pub mod limits;
pub mod plot;
pub mod progress;
pub mod render;
pub mod study;
pub mod sweep;
