//! Cell list and point index against brute force.

use crate::{apply_permutation, Bounds, CellList, PointIndex};

/// A small deterministic generator (Knuth's MMIX LCG, top 53 bits for floats): no dependency, and
/// the same sequence on every platform.
struct Lcg(u64);

impl Lcg {
    fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Uniform in 0..n.
    fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() >> 33) % n as u64) as usize
    }

    /// Fisher–Yates shuffle.
    fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            v.swap(i, self.below(i + 1));
        }
    }
}

/// The same r² as the cell list and the pair loops.
#[inline]
fn r2(px: f64, pz: f64, x: f64, z: f64) -> f64 {
    let dx = px - x;
    let dz = pz - z;
    dx * dx + dz * dz
}

/// Indices j with r² < radius², ascending.
fn brute(px: f64, pz: f64, x: &[f64], z: &[f64], radius: f64) -> Vec<usize> {
    let r2max = radius * radius;
    (0..x.len())
        .filter(|&j| r2(px, pz, x[j], z[j]) < r2max)
        .collect()
}

/// Particle arrays after a sort and the permutation.
struct Sorted {
    cells: CellList,
    x: Vec<f64>,
    z: Vec<f64>,
    id: Vec<u32>,
}

fn sort_and_permute(bounds: Bounds, cell: f64, x: &[f64], z: &[f64], id: &[u32]) -> Sorted {
    let mut cells = CellList::new(bounds, cell);
    let order = cells.sort(x, z, id).to_vec();
    assert_eq!(order.as_slice(), cells.order());
    let (mut x, mut z, mut id) = (x.to_vec(), z.to_vec(), id.to_vec());
    let mut sf = Vec::new();
    apply_permutation(&mut x, &order, &mut sf);
    apply_permutation(&mut z, &order, &mut sf);
    let mut su = Vec::new();
    apply_permutation(&mut id, &order, &mut su);
    Sorted { cells, x, z, id }
}

/// Every particle's `for_each_within` set at `radius` equals the brute-force set.
fn assert_all_match_brute_force(s: &Sorted, radius: f64) {
    for i in 0..s.x.len() {
        let mut got = Vec::new();
        s.cells
            .for_each_within(s.x[i], s.z[i], &s.x, &s.z, radius, |j, _, _, _| got.push(j));
        got.sort_unstable();
        assert_eq!(
            got,
            brute(s.x[i], s.z[i], &s.x, &s.z, radius),
            "radius {radius}, particle at ({:e}, {:e})",
            s.x[i],
            s.z[i]
        );
    }
}

/// A particle cloud that exercises every edge case: random interior points; points exactly on
/// cell borders (x = xmin + k·cell, z = zmin + m·cell, as the floating-point products come
/// out) and one ulp either side of them, so that pairs sit at distance just below, at and just
/// above one cell; duplicates; points exactly on the upper bounds; and points outside the bounds
/// on every side and at the corners (clamped into the border cells).
fn cloud(rng: &mut Lcg, b: Bounds, cell: f64, n_random: usize) -> (Vec<f64>, Vec<f64>) {
    let (w, hgt) = (b.xmax - b.xmin, b.zmax - b.zmin);
    let mut x = Vec::new();
    let mut z = Vec::new();
    let mut push = |a: f64, c: f64| {
        x.push(a);
        z.push(c);
    };
    for _ in 0..n_random {
        push(rng.range(b.xmin, b.xmax), rng.range(b.zmin, b.zmax));
    }
    let kx = (w / cell).floor() as i64;
    let kz = (hgt / cell).floor() as i64;
    // Border lattice, with points sliding along the borders and one-ulp neighbours.
    for k in -1..=kx + 1 {
        for m in -1..=kz + 1 {
            let bx = b.xmin + k as f64 * cell;
            let bz = b.zmin + m as f64 * cell;
            push(bx, bz);
            if (k + m) % 3 == 0 {
                push(bx.next_down(), bz);
                push(bx, bz.next_up());
                push(bx.next_up(), bz.next_down());
            }
            push(bx, rng.range(b.zmin, b.zmax));
            push(rng.range(b.xmin, b.xmax), bz);
        }
    }
    // Upper bounds exactly, the corners, duplicates.
    for (a, c) in [
        (b.xmax, b.zmax),
        (b.xmin, b.zmax),
        (b.xmax, b.zmin),
        (b.xmin, b.zmin),
        (b.xmax, 0.5 * (b.zmin + b.zmax)),
        (b.xmax, 0.5 * (b.zmin + b.zmax)),
        (0.5 * (b.xmin + b.xmax), b.zmax),
    ] {
        push(a, c);
    }
    // Outside the bounds (clamped into border cells): near the edge, far away, at the corners.
    for _ in 0..n_random / 10 + 20 {
        let far = if rng.unit() < 0.5 { 0.6 } else { 4.0 };
        let out = rng.range(0.0, far * cell);
        let along_x = rng.range(b.xmin - cell, b.xmax + cell);
        let along_z = rng.range(b.zmin - cell, b.zmax + cell);
        match rng.below(8) {
            0 => push(b.xmin - out, along_z),
            1 => push(b.xmax + out, along_z),
            2 => push(along_x, b.zmin - out),
            3 => push(along_x, b.zmax + out),
            4 => push(b.xmin - out, b.zmin - rng.range(0.0, cell)),
            5 => push(b.xmax + out, b.zmax + rng.range(0.0, cell)),
            6 => push(b.xmin - out, b.zmax + rng.range(0.0, cell)),
            _ => push(b.xmax + out, b.zmin - rng.range(0.0, cell)),
        }
    }
    (x, z)
}

/// Bounds and cell sizes with awkward roundings: cell sizes that are not binary fractions, a
/// domain not starting at 0, a domain that is not a whole number of cells, a single-cell grid.
fn configurations() -> Vec<(Bounds, f64)> {
    let dx = 0.01;
    vec![
        (
            Bounds {
                xmin: 0.0,
                zmin: 0.0,
                xmax: 1.0,
                zmax: 0.5,
            },
            0.1,
        ),
        (
            Bounds {
                xmin: -0.3,
                zmin: 0.7,
                xmax: 0.41,
                zmax: 1.05,
            },
            2.0 * 0.92 * 2f64.sqrt() * dx,
        ),
        (
            Bounds {
                xmin: 12.345,
                zmin: -3.21,
                xmax: 13.0,
                zmax: -2.9,
            },
            1.0 / 30.0,
        ),
        (
            Bounds {
                xmin: -1.0,
                zmin: -1.0,
                xmax: 1.0,
                zmax: 1.0,
            },
            0.25,
        ),
        (
            Bounds {
                xmin: 0.2,
                zmin: 0.2,
                xmax: 0.2,
                zmax: 0.2,
            },
            0.05,
        ),
        (
            Bounds {
                xmin: 0.0,
                zmin: 0.0,
                xmax: 0.3,
                zmax: 0.3,
            },
            0.026,
        ),
    ]
}

#[test]
fn for_each_within_matches_brute_force() {
    let mut rng = Lcg(0x5eed);
    for (b, cell) in configurations() {
        let (x, z) = cloud(&mut rng, b, cell, 1500);
        let n = x.len();
        let id: Vec<u32> = (0..n as u32).collect();
        let s = sort_and_permute(b, cell, &x, &z, &id);
        for radius in [cell, 0.7 * cell, 0.0] {
            for i in 0..n {
                let mut got = Vec::new();
                s.cells
                    .for_each_within(s.x[i], s.z[i], &s.x, &s.z, radius, |j, dx, dz, rr| {
                        assert_eq!(dx, s.x[i] - s.x[j]);
                        assert_eq!(dz, s.z[i] - s.z[j]);
                        assert_eq!(rr, dx * dx + dz * dz);
                        got.push(j);
                    });
                let mut sorted = got.clone();
                sorted.sort_unstable();
                sorted.dedup();
                assert_eq!(sorted.len(), got.len(), "a neighbour was visited twice");
                let want = brute(s.x[i], s.z[i], &s.x, &s.z, radius);
                assert_eq!(
                    sorted, want,
                    "cell {cell}, radius {radius}, particle id {} at ({:e}, {:e})",
                    s.id[i], s.x[i], s.z[i]
                );
                if radius > 0.0 {
                    assert!(got.contains(&i), "a particle is its own neighbour");
                }
            }
        }
    }
}

#[test]
fn for_each_within_at_arbitrary_points_matches_brute_force() {
    let mut rng = Lcg(77);
    for (b, cell) in configurations() {
        let (x, z) = cloud(&mut rng, b, cell, 800);
        let id: Vec<u32> = (0..x.len() as u32).collect();
        let s = sort_and_permute(b, cell, &x, &z, &id);
        let (px, pz) = cloud(&mut rng, b, cell, 300);
        for (&qx, &qz) in px.iter().zip(&pz) {
            let mut got = Vec::new();
            s.cells
                .for_each_within(qx, qz, &s.x, &s.z, cell, |j, _, _, _| got.push(j));
            got.sort_unstable();
            assert_eq!(
                got,
                brute(qx, qz, &s.x, &s.z, cell),
                "probe ({qx:e}, {qz:e})"
            );
        }
    }
}

/// Pairs at exactly one cell of distance (not neighbours, r² < radius² is strict) and one ulp
/// closer (neighbours) across every cell border of a lattice of cells.
#[test]
fn pairs_straddling_cell_borders() {
    for (b, cell) in configurations() {
        let kx = ((b.xmax - b.xmin) / cell).floor() as i64;
        let mut x = Vec::new();
        let mut z = Vec::new();
        for k in -2..=kx + 2 {
            let a = b.xmin + k as f64 * cell;
            let zc = 0.5 * (b.zmin + b.zmax);
            for xa in [a, a.next_down(), a.next_up()] {
                x.push(xa);
                z.push(zc);
                // Partner at (just under, exactly, just over) one cell in x, and in z.
                for xb in [
                    xa + cell,
                    (xa + cell).next_down(),
                    (xa + cell).next_up(),
                    xa - cell,
                ] {
                    x.push(xb);
                    z.push(zc);
                }
                x.push(xa);
                z.push(zc + cell);
                x.push(xa);
                z.push((zc + cell).next_down());
            }
        }
        let id: Vec<u32> = (0..x.len() as u32).collect();
        let s = sort_and_permute(b, cell, &x, &z, &id);
        assert_all_match_brute_force(&s, cell);
    }
}

/// As [`pairs_straddling_cell_borders`], on a grid of 10⁵ cells in x (where the rounding error
/// of the bin coordinate is largest), with border points at random cells along it.
#[test]
fn pairs_straddling_cell_borders_on_a_large_grid() {
    let mut rng = Lcg(123);
    let cell = 2.0 * 0.92 * 2f64.sqrt() * 0.01;
    let b = Bounds {
        xmin: -0.3,
        zmin: 1.1,
        xmax: -0.3 + 1e5 * cell,
        zmax: 1.1 + 2.0 * cell,
    };
    let mut x = Vec::new();
    let mut z = Vec::new();
    for _ in 0..300 {
        let k = rng.below(100_000) as f64;
        let a = b.xmin + k * cell;
        let zc = b.zmin + cell;
        for xa in [a, a.next_down(), a.next_up()] {
            for xb in [
                xa,
                xa + cell,
                (xa + cell).next_down(),
                (xa + cell).next_up(),
            ] {
                x.push(xb);
                z.push(zc);
                x.push(xb);
                z.push((zc + cell).next_down());
            }
        }
    }
    let id: Vec<u32> = (0..x.len() as u32).collect();
    let s = sort_and_permute(b, cell, &x, &z, &id);
    assert!(s.cells.dims().0 >= 99_999);
    assert_all_match_brute_force(&s, cell);
}

/// Sorted order is by (cell, id): cell index non-decreasing, and ids ascending inside a cell;
/// the cell ranges partition 0..n and hold exactly the particles of their cell.
#[test]
fn sort_is_by_cell_then_id() {
    let mut rng = Lcg(3);
    for (b, cell) in configurations() {
        // More than two of the sort's chunks of 4 096 (where `cell_of` is found by
        // bisection), with empty cells among them.
        let (x, z) = cloud(&mut rng, b, cell, 9000);
        let n = x.len();
        // Ids are a random permutation of 0..n, not the array positions, with gaps: every
        // seventh id is missing (particles taken out of a run keep their ids).
        let mut id: Vec<u32> = (0..n as u32).map(|k| k + k / 6).collect();
        rng.shuffle(&mut id);
        let s = sort_and_permute(b, cell, &x, &z, &id);

        let mut seen = vec![false; n];
        for &k in s.cells.order() {
            assert!(!seen[k as usize], "order is not a permutation");
            seen[k as usize] = true;
        }
        assert!(seen.iter().all(|&v| v));

        let (nx, nz) = s.cells.dims();
        let key = |k: usize| {
            let (cx, cz) = s.cells.cell_coords(s.x[k], s.z[k]);
            assert!(cx < nx && cz < nz);
            (cz * nx + cx, s.id[k])
        };
        for k in 1..n {
            assert!(key(k - 1) < key(k), "not sorted by (cell, id) at {k}");
        }
        let mut next = 0;
        for cz in 0..nz {
            for cx in 0..nx {
                let r = s.cells.cell_range(cx, cz);
                assert_eq!(r.start, next, "cell ranges must be contiguous");
                next = r.end;
                for k in r {
                    assert_eq!(s.cells.cell_coords(s.x[k], s.z[k]), (cx, cz));
                }
            }
        }
        assert_eq!(next, n);
        for k in 0..n {
            assert_eq!(s.cells.cell_of(k), key(k).0, "cell_of({k})");
        }

        // Re-sorting sorted arrays is the identity.
        let mut again = CellList::new(b, cell);
        let order = again.sort(&s.x, &s.z, &s.id);
        assert!(order.iter().enumerate().all(|(k, &o)| o as usize == k));
    }
}

/// The sorted order, and every particle's visiting order, depend only on positions and ids:
/// the same particles in a different initial array order sort identically.
#[test]
fn sort_and_visiting_order_are_deterministic() {
    let mut rng = Lcg(99);
    for (b, cell) in configurations() {
        let (x, z) = cloud(&mut rng, b, cell, 1200);
        let n = x.len();
        let id: Vec<u32> = (0..n as u32).collect();
        let reference = sort_and_permute(b, cell, &x, &z, &id);
        let visits = |s: &Sorted| -> Vec<Vec<u32>> {
            (0..n)
                .map(|i| {
                    let mut v = Vec::new();
                    s.cells
                        .for_each_within(s.x[i], s.z[i], &s.x, &s.z, cell, |j, _, _, _| {
                            v.push(s.id[j])
                        });
                    v
                })
                .collect()
        };
        let ref_visits = visits(&reference);
        for _ in 0..3 {
            let mut perm: Vec<usize> = (0..n).collect();
            rng.shuffle(&mut perm);
            let px: Vec<f64> = perm.iter().map(|&k| x[k]).collect();
            let pz: Vec<f64> = perm.iter().map(|&k| z[k]).collect();
            let pid: Vec<u32> = perm.iter().map(|&k| id[k]).collect();
            let s = sort_and_permute(b, cell, &px, &pz, &pid);
            assert_eq!(s.id, reference.id);
            assert_eq!(s.x, reference.x);
            assert_eq!(s.z, reference.z);
            assert_eq!(visits(&s), ref_visits);
        }
    }
}

/// Clamping: points outside the bounds land in the border cells.
#[test]
fn outside_points_are_clamped_into_border_cells() {
    let b = Bounds {
        xmin: 0.0,
        zmin: 0.0,
        xmax: 1.0,
        zmax: 0.5,
    };
    let c = CellList::new(b, 0.1);
    let (nx, nz) = c.dims();
    // The bins are a relative 1e-9 wider than 0.1, so 1.0 × 0.5 is 10 × 5 bins, the upper
    // bounds falling (just) inside the last ones.
    assert_eq!((nx, nz), (10, 5));
    assert_eq!(c.cell_size(), 0.1);
    assert_eq!(c.cell_coords(-5.0, -5.0), (0, 0));
    assert_eq!(c.cell_coords(50.0, 50.0), (nx - 1, nz - 1));
    assert_eq!(c.cell_coords(-1e300, 0.25).0, 0);
    assert_eq!(c.cell_coords(f64::INFINITY, f64::NEG_INFINITY), (nx - 1, 0));
    assert_eq!(c.cell_coords(f64::NAN, f64::NAN), (0, 0));
    assert_eq!(c.cell_coords(1.0, 0.5), (9, 4));
    assert_eq!(c.cell_coords(0.0, 0.0), (0, 0));
    assert_eq!(c.cell_coords(0.05, 0.15), (0, 1));
    assert_eq!(c.cell_coords(0.95, 0.45), (9, 4));
    assert_eq!(c.cell_coords(1.07, 0.53), (9, 4));
}

#[test]
fn neighbour_ranges_are_ordered_and_disjoint() {
    let mut rng = Lcg(5);
    let (b, cell) = configurations()[1];
    let (x, z) = cloud(&mut rng, b, cell, 2000);
    let id: Vec<u32> = (0..x.len() as u32).collect();
    let s = sort_and_permute(b, cell, &x, &z, &id);
    for i in 0..x.len() {
        let [a, m, c] = s.cells.neighbour_ranges(s.x[i], s.z[i]);
        assert!(m.contains(&i));
        for (p, q) in [(&a, &m), (&m, &c)] {
            if !p.is_empty() && !q.is_empty() {
                assert!(p.end <= q.start);
            }
        }
    }
}

#[test]
fn empty_and_single_particle() {
    let b = Bounds::of_points(&[], &[], 1.0);
    assert_eq!(
        b,
        Bounds {
            xmin: 0.0,
            zmin: 0.0,
            xmax: 0.0,
            zmax: 0.0
        }
    );
    let mut c = CellList::new(b, 0.1);
    assert!(c.sort(&[], &[], &[]).is_empty());
    let mut called = false;
    c.for_each_within(0.0, 0.0, &[], &[], 0.1, |_, _, _, _| called = true);
    assert!(!called);

    let s = sort_and_permute(
        Bounds::of_points(&[3.0], &[4.0], 0.0),
        0.5,
        &[3.0],
        &[4.0],
        &[0],
    );
    let mut got = Vec::new();
    s.cells
        .for_each_within(3.0, 4.0, &s.x, &s.z, 0.5, |j, dx, dz, r2| {
            got.push((j, dx, dz, r2))
        });
    assert_eq!(got, vec![(0, 0.0, 0.0, 0.0)]);
}

#[test]
fn bounds_of_points_with_margin() {
    let b = Bounds::of_points(&[1.0, -2.0, 0.5], &[3.0, 4.0, -1.0], 0.25);
    assert_eq!(
        b,
        Bounds {
            xmin: -2.25,
            zmin: -1.25,
            xmax: 1.25,
            zmax: 4.25
        }
    );
}

#[test]
fn apply_permutation_gathers() {
    let mut v = vec![10, 11, 12, 13];
    let mut scratch = Vec::new();
    apply_permutation(&mut v, &[2, 0, 3, 1], &mut scratch);
    assert_eq!(v, vec![12, 10, 13, 11]);
}

#[test]
fn point_index_matches_brute_force() {
    let mut rng = Lcg(2024);
    for (b, cell) in configurations() {
        let (x, z) = cloud(&mut rng, b, cell, 1000);
        let idx = PointIndex::new(&x, &z);
        assert_eq!(idx.len(), x.len());
        assert!(!idx.is_empty());
        let (px, pz) = cloud(&mut rng, b, cell, 200);
        // Probes away from particles, and at every particle (the point itself is within).
        let probes = px.iter().zip(&pz).chain(x.iter().zip(&z));
        for (&qx, &qz) in probes {
            for radius in [cell, 2.5 * cell, 0.3 * cell] {
                let want = brute(qx, qz, &x, &z, radius);
                let got = idx.within(qx, qz, radius);
                assert_eq!(got, want, "probe ({qx:e}, {qz:e}), radius {radius}");
                assert_eq!(idx.count_within(qx, qz, radius), want.len());
            }
        }
    }
}

/// Strictly within: points at exactly `radius` are excluded (kiddo's default is inclusive).
#[test]
fn point_index_is_strictly_within() {
    let mut x = Vec::new();
    let mut z = Vec::new();
    for a in -3..=3 {
        for c in -3..=3 {
            x.push(a as f64);
            z.push(c as f64);
        }
    }
    let idx = PointIndex::new(&x, &z);
    let centre = x
        .iter()
        .zip(&z)
        .position(|(&a, &c)| a == 0.0 && c == 0.0)
        .unwrap();
    assert_eq!(idx.within(0.0, 0.0, 1.0), vec![centre]);
    assert_eq!(idx.count_within(0.0, 0.0, 1.0), 1);
    // Radius 2: the 3×3 block (r² ≤ 2 < 4); (±2, 0), (0, ±2) at r² = 4 are excluded.
    assert_eq!(idx.within(0.0, 0.0, 2.0).len(), 9);
    assert_eq!(idx.within(0.0, 0.0, 2.0f64.next_up()).len(), 13);
    assert_eq!(idx.within(0.0, 0.0, 2.0), brute(0.0, 0.0, &x, &z, 2.0));
    assert_eq!(idx.within(0.0, 0.0, 0.0), Vec::<usize>::new());

    let empty = PointIndex::new(&[], &[]);
    assert!(empty.is_empty());
    assert!(empty.within(0.0, 0.0, 1.0).is_empty());
    assert_eq!(empty.count_within(0.0, 0.0, 1.0), 0);
}

/// The cell list and the point index agree.
#[test]
fn cell_list_and_point_index_agree() {
    let mut rng = Lcg(11);
    let (b, cell) = configurations()[1];
    let (x, z) = cloud(&mut rng, b, cell, 3000);
    let id: Vec<u32> = (0..x.len() as u32).collect();
    let s = sort_and_permute(b, cell, &x, &z, &id);
    let idx = PointIndex::new(&s.x, &s.z);
    for i in 0..x.len() {
        let mut got = Vec::new();
        s.cells
            .for_each_within(s.x[i], s.z[i], &s.x, &s.z, cell, |j, _, _, _| got.push(j));
        got.sort_unstable();
        assert_eq!(got, idx.within(s.x[i], s.z[i], cell));
    }
}

/// `span_of_cells` holds every row of every cell of a block of sorted particles, for blocks
/// of every size, with reach 1 and 2.
#[test]
fn a_block_span_holds_its_cells_rows() {
    let mut rng = Lcg(0xfeed);
    for (b, radius) in configurations() {
        for reach in [1, 2] {
            let (x, z) = cloud(&mut rng, b, radius, 3000);
            let n = x.len();
            let id: Vec<u32> = (0..n as u32).collect();
            let mut cells = CellList::with_reach(b, radius, reach);
            cells.sort(&x, &z, &id);
            for block in [1, 37, 500, n] {
                for lo in (0..n).step_by(block) {
                    let hi = (lo + block).min(n);
                    let span = cells.span_of_cells(cells.cell_of(lo), cells.cell_of(hi - 1));
                    assert!(span.start <= lo && hi <= span.end);
                    for i in lo..hi {
                        for r in cells
                            .rows_of(cells.cell_of(i))
                            .iter()
                            .filter(|r| !r.is_empty())
                        {
                            assert!(span.start <= r.start && r.end <= span.end, "{r:?} {span:?}");
                        }
                    }
                }
            }
        }
    }
}

/// The solver's configuration: cells of half the radius, 5×5 block (`with_reach(.., 2)`).
/// Every particle's rows (`particle_ranges`, and `rows_of(cell_of(k))`) must hold exactly the
/// brute-force neighbours within the radius, and `for_each_within` must agree.
#[test]
fn reach_two_rows_match_brute_force() {
    let mut rng = Lcg(0xbeef);
    for (b, radius) in configurations() {
        let (x, z) = cloud(&mut rng, b, radius, 1500);
        let n = x.len();
        let id: Vec<u32> = (0..n as u32).collect();
        let mut cells = CellList::with_reach(b, radius, 2);
        assert_eq!(cells.reach(), 2);
        let order = cells.sort(&x, &z, &id).to_vec();
        let (mut xs, mut zs) = (x.clone(), z.clone());
        let mut sf = Vec::new();
        apply_permutation(&mut xs, &order, &mut sf);
        apply_permutation(&mut zs, &order, &mut sf);
        for i in 0..n {
            let rows = cells.particle_ranges(i);
            assert_eq!(rows, cells.rows_of(cells.cell_of(i)));
            let mut got: Vec<usize> = rows
                .iter()
                .cloned()
                .flatten()
                .filter(|&j| r2(xs[i], zs[i], xs[j], zs[j]) < radius * radius)
                .collect();
            let len = got.len();
            got.sort_unstable();
            got.dedup();
            assert_eq!(got.len(), len, "rows overlap");
            assert_eq!(
                got,
                brute(xs[i], zs[i], &xs, &zs, radius),
                "radius {radius}"
            );
            let mut via = Vec::new();
            cells.for_each_within(xs[i], zs[i], &xs, &zs, radius, |j, _, _, _| via.push(j));
            via.sort_unstable();
            assert_eq!(via, got);
        }
    }
}
