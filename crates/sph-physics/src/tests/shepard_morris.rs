//! The Shepard filter on an irregular two-phase set, and the Morris curvature of a disc.

use super::*;
use crate::morris2000::{surface_tension, Csf};
use crate::shepard::{shepard_filter, WallsFilter};
use sph_kernels::Kernel;
use sph_neighbours::CellList;

/// Sorts `ps` into a fresh cell list (reach 2, as the solver's).
fn sorted(ps: &mut Particles, kernel: &WendlandC2) -> CellList {
    let b = Bounds::of_points(&ps.x, &ps.z, 0.0);
    let mut cells = CellList::with_reach(b, kernel.support_radius(), 2);
    let order = cells.sort(&ps.x, &ps.z, &ps.id).to_vec();
    ps.permute(&order, false);
    cells
}

#[test]
fn shepard_reproduces_a_constant_per_phase_on_an_irregular_set() {
    // Two phases of constant but different densities, interleaved on a jittered lattice with
    // varied masses, and boundary particles of yet another density below: each fluid
    // particle keeps its own phase's density (no mixing with the other phase or the walls).
    let mut seed = 11u64;
    let mut ps = Particles::default();
    for i in 0..20 {
        for k in 0..20 {
            let x = (i as f64 + 0.3 * noise(&mut seed)) * DX;
            let z = (k as f64 + 0.3 * noise(&mut seed)) * DX;
            let ph = u8::from(noise(&mut seed) > 0.0);
            let rho = [1000.0, 850.0][ph as usize];
            let mut q = fluid(x, z, (0.0, 0.0), rho, ph);
            q.mass *= 1.0 + 0.3 * noise(&mut seed);
            ps.push(q);
        }
    }
    for i in 0..20 {
        ps.push(wall(i as f64 * DX, -DX, 1200.0));
    }
    let kernel = WendlandC2::new(1.3 * DX);
    let cells = sorted(&mut ps, &kernel);
    shepard_filter(&kernel, &mut ps, &cells, WallsFilter::All);
    for i in 0..ps.len() {
        let expect = match (ps.kind[i], ps.phase[i]) {
            (Kind::Boundary, _) => 1200.0,
            (Kind::Fluid, 0) => 1000.0,
            _ => 850.0,
        };
        assert!(
            (ps.rho[i] - expect).abs() < 1e-12 * expect,
            "{} vs {expect}",
            ps.rho[i]
        );
    }
}

#[test]
fn beside_modified_walls_the_filter_leaves_particles_near_a_wall_alone() {
    // A column of water on a bed, its densities perturbed: with `KeepNearWalls` the particles
    // within a support of the bed keep their own density, the others are filtered, exactly as
    // with `All`.
    let mut ps = Particles::default();
    let mut seed = 5u64;
    for i in 0..12 {
        for k in 0..12 {
            let rho = 1000.0 * (1.0 + 0.01 * noise(&mut seed));
            ps.push(fluid(
                (i as f64 + 0.5) * DX,
                (k as f64 + 0.5) * DX,
                (0.0, 0.0),
                rho,
                0,
            ));
        }
    }
    for i in -4..16 {
        for l in 0..3 {
            ps.push(wall((i as f64 + 0.5) * DX, -(l as f64 + 0.5) * DX, 1000.0));
        }
    }
    let kernel = WendlandC2::new(1.3 * DX);
    let cells = sorted(&mut ps, &kernel);
    let before = ps.rho.clone();
    let mut all = ps.clone();
    shepard_filter(&kernel, &mut all, &cells, WallsFilter::All);
    shepard_filter(&kernel, &mut ps, &cells, WallsFilter::KeepNearWalls);
    let reach = kernel.support_radius();
    let (mut kept, mut filtered) = (0, 0);
    for (i, &old) in before.iter().enumerate() {
        if ps.kind[i] != Kind::Fluid {
            assert_eq!(ps.rho[i], old);
            continue;
        }
        // the bed's top layer stands at z = -DX/2
        if ps.z[i] + 0.5 * DX < reach {
            assert_eq!(ps.rho[i], old, "kept beside the wall");
            assert_ne!(all.rho[i], old, "the plain filter changes it");
            kept += 1;
        } else {
            assert_eq!(ps.rho[i], all.rho[i], "filtered as before");
            assert_ne!(ps.rho[i], old);
            filtered += 1;
        }
    }
    assert!(
        kept >= 24 && filtered >= 72,
        "{kept} kept, {filtered} filtered"
    );
}

/// (plain mean, |n|-weighted mean, count) of κR over the interface band of a disc of phase 1,
/// radius `r0`, inside phase 0 on a square lattice.
fn disc_curvature(r0: f64) -> (f64, f64, usize) {
    let mut ps = Particles::default();
    for i in -25..=25 {
        for k in -25..=25 {
            let (x, z) = (i as f64 * DX + 0.5 * DX, k as f64 * DX + 0.5 * DX);
            let ph = u8::from(x.hypot(z) < r0);
            ps.push(fluid(x, z, (0.0, 0.0), [1000.0, 800.0][ph as usize], ph));
        }
    }
    let kernel = WendlandC2::new(1.3 * DX);
    let cells = sorted(&mut ps, &kernel);
    let mut csf = Csf::default();
    surface_tension(&kernel, 0.1, &ps, &cells, &mut csf);
    let (mut sum, mut wsum, mut wk, mut count) = (0.0, 0.0, 0.0, 0);
    for i in 0..ps.len() {
        let k = csf.curvature[i];
        if (ps.x[i].hypot(ps.z[i]) - r0).abs() < 1.5 * DX && k != 0.0 {
            let w = csf.normal[i][0].hypot(csf.normal[i][1]);
            sum += k * r0;
            wsum += w;
            wk += w * k * r0;
            count += 1;
        }
    }
    (sum / count as f64, wk / wsum, count)
}

#[test]
fn morris_curvature_of_a_disc_is_one_over_r() {
    // A disc of phase 1 inside phase 0 on a square lattice, R = 8 and 12 Δx. In the interface
    // band (particles with a normal, N_i = 1, within 1.5 Δx of the circle) the mean κ and the
    // |n_i|-weighted mean κ (the weight with which κ enters the force (18)) are 1/R within
    // 10 %. Single values scatter widely on a lattice (κR from about −2.5 to 4 at R = 12 Δx:
    // the raw-colour normals of a staircase), so they are not asserted one by one.
    for r0 in [8.0 * DX, 12.0 * DX] {
        let (mean, weighted, count) = disc_curvature(r0);
        assert!(count > 50, "{count} band particles");
        assert!((mean - 1.0).abs() < 0.10, "R = {r0}: mean κR = {mean}");
        assert!(
            (weighted - 1.0).abs() < 0.10,
            "R = {r0}: weighted κR = {weighted}"
        );
    }
}

#[test]
fn morris_normals_equal_an_all_pairs_sum_where_the_scan_is_skipped_too() {
    // Three phases in blobs on a jittered lattice, walls below: the normal (13) of the
    // sweep, which skips the scan where no other phase is in a particle's rows, equals the
    // sum over all pairs, and is exactly zero where that sum has no term.
    let mut seed = 5u64;
    let mut ps = Particles::default();
    for i in 0..40 {
        for k in 0..30 {
            let x = (i as f64 + 0.3 * noise(&mut seed)) * DX;
            let z = (k as f64 + 0.3 * noise(&mut seed)) * DX;
            let ph = if (x - 0.3 * 40.0 * DX).hypot(z - 15.0 * DX) < 5.0 * DX {
                1
            } else if x > 30.0 * DX && z > 20.0 * DX {
                2
            } else {
                0
            };
            ps.push(fluid(
                x,
                z,
                (0.0, 0.0),
                [1000.0, 800.0, 900.0][ph as usize],
                ph,
            ));
        }
    }
    for i in 0..40 {
        ps.push(wall(i as f64 * DX, -DX, 1000.0));
    }
    let kernel = WendlandC2::new(1.3 * DX);
    let cells = sorted(&mut ps, &kernel);
    let mut csf = Csf::default();
    surface_tension(&kernel, 0.1, &ps, &cells, &mut csf);
    let r2max = kernel.support_radius().powi(2);
    let colour = |p: u8| f64::from(u8::from(p == 0));
    let (mut zero, mut nonzero) = (0, 0);
    for i in 0..ps.len() {
        let (mut nx, mut nz, mut terms) = (0.0, 0.0, 0);
        for j in 0..ps.len() {
            let other = ps.phase[j] != ps.phase[i];
            if ps.kind[i] != Kind::Fluid || ps.kind[j] != Kind::Fluid || !other {
                continue;
            }
            let (dx, dz) = (ps.x[i] - ps.x[j], ps.z[i] - ps.z[j]);
            let r2 = dx * dx + dz * dz;
            if r2 < r2max {
                let f = kernel.grad_factor_within(r2.sqrt());
                let s = ps.mass[j] / ps.rho[j] * (colour(ps.phase[j]) - colour(ps.phase[i])) * f;
                nx += s * dx;
                nz += s * dz;
                terms += 1;
            }
        }
        let [gx, gz] = csf.normal[i];
        if terms == 0 {
            assert_eq!([gx, gz], [0.0, 0.0], "particle {i}");
            zero += 1;
        } else {
            let scale = nx.hypot(nz).max(1e-300);
            assert!(
                (gx - nx).hypot(gz - nz) <= 1e-12 * scale.max(1.0),
                "particle {i}"
            );
            nonzero += u32::from(nx != 0.0 || nz != 0.0);
        }
    }
    assert!(
        zero > 600 && nonzero > 100,
        "{zero} without, {nonzero} with a normal"
    );
}
