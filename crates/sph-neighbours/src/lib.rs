//! Neighbour search for the SPH pair loops.
//!
//! - [`CellList`]: a cell-linked list built by a counting sort by (cell, particle id), with
//!   cells of the search radius divided by the reach (1 or 2; the solver uses 2: cells of half
//!   the support radius and a 5×5 block). The particle arrays are kept in cell order (the
//!   caller permutes them with [`CellList::order`]), so each row of the block around a particle
//!   is one contiguous index range, visited in a fixed order: every particle sees its
//!   neighbours in the same order whatever the number of threads. This serves the hot loop.
//! - [`PointIndex`]: a kiddo k-d tree for point queries away from particles (probes, gauges),
//!   where building a grid is not worth it. See `docs/architecture.md` for the measured choice.

#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod cell_list;
mod points;

#[cfg(test)]
mod tests;

pub use cell_list::{apply_permutation, Bounds, CellList, Rows, MAX_REACH};
pub use points::PointIndex;
