//! Cell-linked list sorted by (cell, id).

use rayon::prelude::*;
use std::ops::Range;

/// An axis-aligned box (m) that the cell grid covers. Particles outside it are clamped into the
/// border cells, which keeps every true neighbour pair in adjacent cells (clamping is monotone).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lower x (m).
    pub xmin: f64,
    /// Lower z (m).
    pub zmin: f64,
    /// Upper x (m).
    pub xmax: f64,
    /// Upper z (m).
    pub zmax: f64,
}

impl Bounds {
    /// The smallest box holding all points, grown by `margin` on every side.
    pub fn of_points(x: &[f64], z: &[f64], margin: f64) -> Self {
        let mut b = Bounds {
            xmin: f64::INFINITY,
            zmin: f64::INFINITY,
            xmax: f64::NEG_INFINITY,
            zmax: f64::NEG_INFINITY,
        };
        for (&xi, &zi) in x.iter().zip(z) {
            b.xmin = b.xmin.min(xi);
            b.xmax = b.xmax.max(xi);
            b.zmin = b.zmin.min(zi);
            b.zmax = b.zmax.max(zi);
        }
        if !b.xmin.is_finite() {
            return Bounds {
                xmin: 0.0,
                zmin: 0.0,
                xmax: 0.0,
                zmax: 0.0,
            };
        }
        b.xmin -= margin;
        b.zmin -= margin;
        b.xmax += margin;
        b.zmax += margin;
        b
    }
}

/// Relative amount by which the binning width exceeds the nominal cell size.
///
/// With bins of exactly the cell size, rounding breaks the cell-list invariant: for a particle
/// exactly on a cell border, (x − xmin)/cell can round to just below the integer k (cell k − 1)
/// while a partner a hair less than one cell further (a true neighbour, r² < cell²) rounds into
/// cell k + 1, two cells away, and is missed (the unit tests construct such pairs). The computed
/// bin coordinate u = fl(fl(x − xmin)·fl(1/w)) has a relative error ≤ 3ε, i.e. an absolute
/// error ≤ 3ε·u, and the r² test admits distances up to cell·(1 + O(ε)); bins of width
/// w = cell·(1 + BIN_MARGIN) therefore keep every pair with r² < cell² in adjacent bins as long
/// as 6ε·u < BIN_MARGIN, i.e. for grids of up to ~10⁵ cells per axis. The widening changes
/// nothing else: the radius test is still r² < radius² with radius ≤ the nominal cell size.
const BIN_MARGIN: f64 = 1e-9;

/// Largest supported reach (cells searched on each side).
pub const MAX_REACH: usize = 2;

/// The 2·reach + 1 contiguous row ranges of a neighbour block (unused entries empty).
pub type Rows = [Range<usize>; 2 * MAX_REACH + 1];

/// Cell-linked list over a fixed grid of square cells.
///
/// The bins are a relative 1e-9 wider than the nominal cell size (see `BIN_MARGIN` in the
/// source), so that rounding can never put two particles closer than one cell size into
/// non-adjacent cells, including particles placed exactly on cell borders.
#[derive(Clone, Debug)]
pub struct CellList {
    xmin: f64,
    zmin: f64,
    /// Nominal cell size (m), the largest admissible search radius.
    cell: f64,
    /// 1 / (cell·(1 + BIN_MARGIN)).
    inv_cell: f64,
    nx: usize,
    nz: usize,
    /// `cell_start[c]..cell_start[c + 1]` are the (sorted) particles of cell c.
    cell_start: Vec<u32>,
    /// Sorted position k holds the particle that was at index `order[k]` before the sort.
    order: Vec<u32>,
    keys: Vec<u32>,
    pos_of_id: Vec<u32>,
    /// Cell of each particle in sorted order.
    sorted_cell: Vec<u32>,
    /// Cells searched on each side: 1 (cells of the radius) or 2 (cells of half the radius).
    reach: usize,
}

impl CellList {
    /// A grid of cells of side `cell_size` (m; at least the support radius) covering `bounds`.
    pub fn new(bounds: Bounds, cell_size: f64) -> Self {
        assert!(
            cell_size > 0.0 && cell_size.is_finite(),
            "cell size must be positive and finite"
        );
        let inv_cell = 1.0 / (cell_size * (1.0 + BIN_MARGIN));
        let nx = (((bounds.xmax - bounds.xmin) * inv_cell).floor() as usize + 1).max(1);
        let nz = (((bounds.zmax - bounds.zmin) * inv_cell).floor() as usize + 1).max(1);
        CellList {
            xmin: bounds.xmin,
            zmin: bounds.zmin,
            cell: cell_size,
            inv_cell,
            nx,
            nz,
            cell_start: vec![0; nx * nz + 1],
            order: Vec::new(),
            keys: Vec::new(),
            pos_of_id: Vec::new(),
            sorted_cell: Vec::new(),
            reach: 1,
        }
    }

    /// A grid for neighbour radius `radius` with cells of `radius / reach` (reach 1 or 2),
    /// searching `reach` cells on each side: with reach 2 the 5×5 block of half-size cells
    /// holds 31 % fewer candidates than the 3×3 block of full-size ones. The visiting order is
    /// still fixed: by rows, each row one contiguous range.
    pub fn with_reach(bounds: Bounds, radius: f64, reach: usize) -> Self {
        assert!((1..=MAX_REACH).contains(&reach), "reach must be 1 or 2");
        let mut c = CellList::new(bounds, radius / reach as f64);
        c.reach = reach;
        c
    }

    /// Cells searched on each side.
    pub fn reach(&self) -> usize {
        self.reach
    }

    /// Re-targets the grid at new bounds (same cell size), keeping the buffers: the solver
    /// calls this before every sort, so sorting allocates nothing in steady state. The cell
    /// starts are given back where the grid shrinks to less than half of them.
    pub fn set_bounds(&mut self, bounds: Bounds) {
        let nx = (((bounds.xmax - bounds.xmin) * self.inv_cell).floor() as usize + 1).max(1);
        let nz = (((bounds.zmax - bounds.zmin) * self.inv_cell).floor() as usize + 1).max(1);
        self.xmin = bounds.xmin;
        self.zmin = bounds.zmin;
        self.nx = nx;
        self.nz = nz;
        // A grid less than half as large as the buffer was made for (the first grid may be
        // the whole domain a run may reach) gives the excess back.
        if self.cell_start.capacity() > 2 * (nx * nz + 1) {
            self.cell_start = vec![0; nx * nz + 1];
        }
    }

    /// Heap bytes held (cell starts and the sort's buffers).
    pub fn heap_bytes(&self) -> usize {
        4 * (self.cell_start.capacity()
            + self.order.capacity()
            + self.keys.capacity()
            + self.pos_of_id.capacity()
            + self.sorted_cell.capacity())
    }

    /// Nominal cell side (m); the largest radius [`CellList::for_each_within`] accepts is
    /// `cell_size() · reach()`.
    pub fn cell_size(&self) -> f64 {
        self.cell
    }

    /// Number of cells in x and z.
    pub fn dims(&self) -> (usize, usize) {
        (self.nx, self.nz)
    }

    /// Cell coordinates of a point, clamped to the grid (points outside the bounds, ±∞ included,
    /// go to the border cells; NaN goes to cell 0).
    #[inline]
    pub fn cell_coords(&self, x: f64, z: f64) -> (usize, usize) {
        // Truncation is floor for the non-negative values kept by `max(0)`; NaN becomes 0
        // through `as`.
        let cx = ((x - self.xmin) * self.inv_cell).max(0.0);
        let cz = ((z - self.zmin) * self.inv_cell).max(0.0);
        let cx = (cx as usize).min(self.nx - 1);
        let cz = (cz as usize).min(self.nz - 1);
        (cx, cz)
    }

    /// Sorts particles by (cell, id): returns the permutation `order` with which the caller
    /// must rearrange every particle array (`new[k] = old[order[k]]`, see
    /// [`apply_permutation`]); after that, the list describes the new order. The ids must be
    /// distinct; they may have gaps (particles taken out of a run keep theirs). The result depends only on positions and ids, not on the previous
    /// order, so a run restarted from a checkpoint sorts exactly as the original did.
    pub fn sort(&mut self, x: &[f64], z: &[f64], id: &[u32]) -> &[u32] {
        let n = x.len();
        assert_eq!(z.len(), n);
        assert_eq!(id.len(), n);
        let nx = self.nx;
        self.keys.resize(n, 0);
        {
            let mut keys = std::mem::take(&mut self.keys);
            let this = &*self;
            keys.par_iter_mut()
                .zip(x.par_iter().zip(z.par_iter()))
                .with_min_len(4096)
                .for_each(|(k, (&xi, &zi))| {
                    let (cx, cz) = this.cell_coords(xi, zi);
                    *k = (cz * nx + cx) as u32;
                });
            self.keys = keys;
        }
        // position of each id, u32::MAX for the ids of particles no longer there
        let ids = id.iter().max().map_or(0, |&m| m as usize + 1);
        self.pos_of_id.clear();
        self.pos_of_id.resize(ids, u32::MAX);
        for (k, &i) in id.iter().enumerate() {
            self.pos_of_id[i as usize] = k as u32;
        }
        let ncell = self.nx * self.nz;
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &k in &self.keys {
            self.cell_start[k as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.order.resize(n, 0);
        // cell_start[c] serves as cell c's write position: it ends as the start of cell c + 1,
        // and one shift puts every start back (no per-cell buffer beside it)
        for &k in self.pos_of_id.iter().filter(|&&k| k != u32::MAX) {
            let c = self.keys[k as usize] as usize;
            self.order[self.cell_start[c] as usize] = k;
            self.cell_start[c] += 1;
        }
        self.cell_start.copy_within(0..ncell, 1);
        self.cell_start[0] = 0;
        // the cell of each sorted particle, in parallel over particles (not a pass over every
        // cell: the grid may have several cells per particle)
        self.sorted_cell.resize(n, 0);
        let (keys, order) = (&self.keys, &self.order);
        self.sorted_cell
            .par_iter_mut()
            .zip(order.par_iter())
            .with_min_len(4096)
            .for_each(|(c, &k)| *c = keys[k as usize]);
        &self.order
    }

    /// The permutation of the last [`CellList::sort`].
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// The (sorted) particle indices of cell (cx, cz).
    #[inline]
    pub fn cell_range(&self, cx: usize, cz: usize) -> Range<usize> {
        let c = cz * self.nx + cx;
        self.cell_start[c] as usize..self.cell_start[c + 1] as usize
    }

    /// [`CellList::neighbour_ranges`] of the particle at sorted index `k` (after the caller
    /// applied the last sort's permutation), without recomputing its cell.
    #[inline]
    pub fn particle_ranges(&self, k: usize) -> Rows {
        self.rows_of(self.cell_of(k))
    }

    /// The cell (index `cz·nx + cx`) of the particle at sorted index `k`.
    #[inline]
    pub fn cell_of(&self, k: usize) -> usize {
        self.sorted_cell[k] as usize
    }

    /// The sorted particles that the particles of cells `first..=last` can have as
    /// neighbours: every particle of the cell rows their neighbour rows reach, as one
    /// contiguous range (whole rows, so a few cells more than the rows hold at their ends).
    #[inline]
    pub fn span_of_cells(&self, first: usize, last: usize) -> Range<usize> {
        let z0 = (first / self.nx).saturating_sub(self.reach);
        let z1 = (last / self.nx + self.reach).min(self.nz - 1);
        self.cell_start[z0 * self.nx] as usize..self.cell_start[(z1 + 1) * self.nx] as usize
    }

    /// The neighbour rows of cell `c` (see [`CellList::particle_ranges`]).
    #[inline]
    pub fn rows_of(&self, c: usize) -> Rows {
        self.rows_of_cell(c % self.nx, c / self.nx)
    }

    /// The 2·reach + 1 row ranges around cell (cx, cz) (unused entries empty).
    #[inline]
    fn rows_of_cell(&self, cx: usize, cz: usize) -> Rows {
        let r = self.reach;
        let x0 = cx.saturating_sub(r);
        let x1 = (cx + r).min(self.nx - 1);
        let row = |rz: usize| {
            let base = rz * self.nx;
            self.cell_start[base + x0] as usize..self.cell_start[base + x1 + 1] as usize
        };
        let mut out: Rows = Default::default();
        let z0 = cz.saturating_sub(r);
        let z1 = (cz + r).min(self.nz - 1);
        for (k, rz) in (z0..=z1).enumerate() {
            out[k] = row(rz);
        }
        out
    }

    #[inline]
    fn ranges_of_cell(&self, cx: usize, cz: usize) -> [Range<usize>; 3] {
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.nx - 1);
        let row = |rz: Option<usize>| match rz {
            Some(rz) if rz < self.nz => {
                let base = rz * self.nx;
                self.cell_start[base + x0] as usize..self.cell_start[base + x1 + 1] as usize
            }
            _ => 0..0,
        };
        [row(cz.checked_sub(1)), row(Some(cz)), row(Some(cz + 1))]
    }

    /// The up to three contiguous index ranges (rows z−1, z, z+1 of the cells x−1..x+1) that
    /// hold every particle within one cell size of the point (x, z), in a fixed order
    /// (for reach 1; see [`CellList::with_reach`]).
    #[inline]
    pub fn neighbour_ranges(&self, x: f64, z: f64) -> [Range<usize>; 3] {
        let (cx, cz) = self.cell_coords(x, z);
        self.ranges_of_cell(cx, cz)
    }

    /// Calls `f(j, dx, dz, r²)` for every particle j with |r_p − r_j| < radius (the point itself
    /// included if it is a particle), with dx = x − x_j, dz = z − z_j, in a fixed order.
    /// `radius` must not exceed the cell size.
    #[inline]
    pub fn for_each_within<F: FnMut(usize, f64, f64, f64)>(
        &self,
        px: f64,
        pz: f64,
        x: &[f64],
        z: &[f64],
        radius: f64,
        mut f: F,
    ) {
        debug_assert!(radius <= self.cell * self.reach as f64 * (1.0 + 1e-12));
        let r2max = radius * radius;
        let (cx, cz) = self.cell_coords(px, pz);
        for range in self.rows_of_cell(cx, cz) {
            for j in range {
                let dx = px - x[j];
                let dz = pz - z[j];
                let r2 = dx * dx + dz * dz;
                if r2 < r2max {
                    f(j, dx, dz, r2);
                }
            }
        }
    }
}

/// Rearranges `v` by `order` (`v_new[k] = v_old[order[k]]`), using `scratch` as workspace.
pub fn apply_permutation<T: Copy + Send + Sync>(
    v: &mut Vec<T>,
    order: &[u32],
    scratch: &mut Vec<T>,
) {
    debug_assert_eq!(v.len(), order.len());
    scratch.clear();
    scratch.extend(order.iter().map(|&k| v[k as usize]));
    std::mem::swap(v, scratch);
}
