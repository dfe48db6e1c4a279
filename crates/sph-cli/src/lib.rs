//! The `sph` command's library: case files ([`case`]), the simulation driver ([`sim`]), the
//! output writers ([`output`]), PNG line plots ([`plot`]) and PNG/GIF
//! pictures of a run's particles ([`render`]). `xtask` uses it to run the validation cases in-process.
//! [`sweep`] runs one case over a list or range of values of any field (`sph sweep`).

#![warn(missing_docs)]

pub mod case;
pub mod check;
pub mod jobs;
pub mod output;
pub mod plot;
pub mod render;
pub mod sim;
pub mod sweep;
