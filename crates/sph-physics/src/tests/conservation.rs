//! The pair loop: Newton's third law for an isolated pair, momentum over many steps, a closed
//! box, a lattice at rest, and independence of the particles' order.

use super::*;
use crate::NoBodies;

/// m_i a_i + m_j a_j relative to |m_i a_i|, after one force evaluation of a lone pair.
fn pair_imbalance(ps: Particles, params: Params) -> f64 {
    let mut s = solver(ps, params);
    s.initial_dt();
    let (ps, r) = (&s.particles, s.rates());
    let fx = [ps.mass[0] * r.ax[0], ps.mass[1] * r.ax[1]];
    let fz = [ps.mass[0] * r.az[0], ps.mass[1] * r.az[1]];
    let scale = fx[0].hypot(fz[0]);
    assert!(scale > 0.0, "the pair must interact");
    (fx[0] + fx[1]).hypot(fz[0] + fz[1]) / scale
}

#[test]
fn isolated_pair_forces_are_equal_and_opposite() {
    // Same phase, artificial viscosity, approaching, different densities and masses.
    let mut ps = Particles::default();
    ps.push(fluid(0.0, 0.0, (0.3, 0.1), 1003.0, 0));
    let mut b = fluid(0.011, 0.004, (-0.2, 0.0), 998.0, 0);
    b.mass *= 1.7;
    ps.push(b);
    let p = params(
        vec![phase(1000.0, 20.0, 1e-3, 50.0)],
        ViscosityKind::Artificial { alpha: 0.1 },
    );
    assert!(pair_imbalance(ps, p) < 1e-14);

    // Two phases: laminar viscosity and the interface term (8).
    let mut ps = Particles::default();
    ps.push(fluid(0.0, 0.0, (0.3, 0.1), 1002.0, 0));
    ps.push(fluid(0.009, -0.006, (-0.2, 0.05), 801.0, 1));
    let p = params(
        vec![
            phase(1000.0, 20.0, 1e-2, 50.0),
            phase(800.0, 20.0, 5e-2, 50.0),
        ],
        ViscosityKind::Laminar,
    );
    assert!(pair_imbalance(ps, p) < 1e-14);
}

/// The horizontal acceleration of a fluid particle sliding at 1 m/s over a row of wall
/// particles at its rest density (the row symmetric about it, so the pressure pushes it only
/// up), with the artificial viscosity at the walls or not.
fn drag_over_a_wall(at_walls: bool, viscosity: ViscosityKind) -> f64 {
    let mut ps = Particles::default();
    ps.push(fluid(0.0, 0.6 * DX, (1.0, 0.0), 1000.0, 0));
    for i in -4..=4 {
        ps.push(wall(f64::from(i) * DX, -0.4 * DX, 1000.0));
    }
    let mut p = params(vec![phase(1000.0, 20.0, 1e-2, 0.0)], viscosity);
    p.artificial_viscosity_at_walls = at_walls;
    let mut s = solver(ps, p);
    s.initial_dt();
    let i = (0..s.particles.len())
        .find(|&i| s.particles.kind[i] == Kind::Fluid)
        .expect("one fluid particle");
    s.rates().ax[i]
}

#[test]
fn the_walls_artificial_viscosity_is_a_friction_that_can_be_left_out() {
    let av = ViscosityKind::Artificial { alpha: 0.1 };
    let with = drag_over_a_wall(true, av);
    let without = drag_over_a_wall(false, av);
    assert!(with < -1.0, "the wall's artificial viscosity drags: {with}");
    assert!(without.abs() < 1e-9 * with.abs(), "free slip: {without}");
    // The laminar viscosity is not this switch's: it drags either way, the same.
    let lam = drag_over_a_wall(true, ViscosityKind::Laminar);
    assert!(lam < 0.0 && lam == drag_over_a_wall(false, ViscosityKind::Laminar));
}

#[test]
fn isolated_pair_conserves_momentum_over_many_steps() {
    let mut ps = Particles::default();
    ps.push(fluid(0.0, 0.0, (0.5, 0.2), 1001.0, 0));
    ps.push(fluid(0.012, 0.003, (-0.4, -0.1), 999.0, 1));
    let p = params(
        vec![
            phase(1000.0, 20.0, 1e-2, 100.0),
            phase(800.0, 15.0, 5e-2, 100.0),
        ],
        ViscosityKind::Artificial { alpha: 0.5 },
    );
    let mut s = solver(ps, p);
    let m0 = momentum(&s.particles);
    let scale = s.particles.mass[0] * 0.5;
    for _ in 0..500 {
        s.step(&NoBodies);
    }
    let m1 = momentum(&s.particles);
    assert!((m1.0 - m0.0).abs() < 1e-13 * scale, "{m0:?} -> {m1:?}");
    assert!((m1.1 - m0.1).abs() < 1e-13 * scale, "{m0:?} -> {m1:?}");
}

/// Internal energy per unit mass of the Tait EOS relative to ρ0: e(ρ) − e(ρ0), de/dρ = P/ρ².
fn internal_energy(eos: &Tait, rho: f64) -> f64 {
    let e = |r: f64| {
        eos.b * (r / eos.rho0).powf(eos.gamma) / (r * (eos.gamma - 1.0)) + (eos.b - eos.pb) / r
    };
    e(rho) - e(eos.rho0)
}

/// A 10 × 10 fluid block moving right at 0.5 m/s inside a closed box of fixed dynamic boundary
/// particles (three layers), gravity off, symmetric about the box's mid-height.
fn closed_box() -> Solver<WendlandC2> {
    let mut ps = Particles::default();
    let (nx, nz) = (30, 20);
    for i in 0..10 {
        for k in 5..15 {
            let (x, z) = ((i as f64 + 17.5) * DX, (k as f64 + 0.5) * DX);
            ps.push(fluid(x, z, (0.5, 0.0), 1000.0, 0));
        }
    }
    for i in -3..nx + 3 {
        for k in -3..nz + 3 {
            if !((0..nx).contains(&i) && (0..nz).contains(&k)) {
                ps.push(wall((i as f64 + 0.5) * DX, (k as f64 + 0.5) * DX, 1000.0));
            }
        }
    }
    let p = params(
        vec![phase(1000.0, 20.0, 1e-3, 0.0)],
        ViscosityKind::Artificial { alpha: 0.1 },
    );
    solver(ps, p)
}

/// Kinetic + internal energy of every particle (walls at rest, their internal energy by the
/// wall EOS), per metre of depth.
fn total_energy(s: &Solver<WendlandC2>) -> f64 {
    let ps = &s.particles;
    let eos = &s.params.phases[0].eos;
    (0..ps.len())
        .map(|i| {
            let ke = 0.5 * (ps.vx[i] * ps.vx[i] + ps.vz[i] * ps.vz[i]);
            ps.mass[i] * (ke + internal_energy(eos, ps.rho[i]))
        })
        .sum()
}

#[test]
fn closed_box_energy_does_not_grow_and_vertical_momentum_stays_zero() {
    // What is asserted, and why:
    // - The walls are held fixed (infinite mass), so the fluid's momentum is NOT conserved:
    //   the walls take the x-momentum the fluid loses when it hits the right wall. So only
    //   the fluid's x-momentum falling is asserted, not its conservation.
    // - The set is mirror-symmetric about the box's mid-height and gravity is off, so the
    //   fluid's vertical momentum stays zero up to round-off.
    // - The semi-discrete equations conserve kinetic + internal energy of fluid AND wall
    //   particles (the pressure work on the fluid equals the P/ρ² dρ/dt of both sides, the
    //   walls doing no work as they do not move) less what the artificial viscosity
    //   dissipates; so the total may fall but must not grow beyond the time-integration
    //   error, asserted as 1 % of the initial kinetic energy.
    // - No fluid particle leaves the box.
    let mut s = closed_box();
    let e0 = total_energy(&s);
    let ke0 = 0.5 * 100.0 * 1000.0 * DX * DX * 0.25;
    let px0 = momentum(&s.particles).0;
    let mut e_max = e0;
    for _ in 0..1000 {
        s.step(&NoBodies);
        e_max = e_max.max(total_energy(&s));
        let (_, pz) = momentum(&s.particles);
        assert!(pz.abs() < 1e-10 * px0, "vertical momentum {pz}");
    }
    assert!(
        s.time > 0.05,
        "the block must reach the wall: t = {}",
        s.time
    );
    assert!(
        e_max - e0 < 0.01 * ke0,
        "energy grew by {} of KE0",
        (e_max - e0) / ke0
    );
    assert!(momentum(&s.particles).0 < 0.9 * px0);
    let ps = &s.particles;
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Fluid {
            assert!((0.0..0.30).contains(&ps.x[i]) && (0.0..0.20).contains(&ps.z[i]));
        }
    }
}

/// A 30 × 30 lattice of one phase at rest at density `rho`.
fn lattice(rho: f64, pb: f64) -> Solver<WendlandC2> {
    let mut ps = Particles::default();
    for i in 0..30 {
        for k in 0..30 {
            ps.push(fluid(i as f64 * DX, k as f64 * DX, (0.0, 0.0), rho, 0));
        }
    }
    let mut p = params(
        vec![phase(1000.0, 20.0, 1e-3, pb)],
        ViscosityKind::Artificial { alpha: 0.1 },
    );
    p.density_diffusion = DensityDiffusion::MolteniColagrossi { delta: 0.1 };
    solver(ps, p)
}

#[test]
fn uniform_lattice_at_rest_stays_at_rest() {
    // Uniform pressure P > 0: the interior (beyond two supports from the edge, where the
    // lattice is symmetric about every particle) has no acceleration beyond round-off of the
    // scale P/(ρ h).
    let mut s = lattice(1001.0, 0.0);
    s.initial_dt();
    let ps = &s.particles;
    let scale = ps.p[0] / (ps.rho[0] * s.params.h);
    assert!(scale > 0.0);
    let margin = 2.0 * 2.0 * s.params.h;
    let mut checked = 0;
    for i in 0..ps.len() {
        let (x, z) = (ps.x[i], ps.z[i]);
        if x > margin && z > margin && x < 0.29 - margin && z < 0.29 - margin {
            let a = s.rates().ax[i].hypot(s.rates().az[i]);
            assert!(a < 1e-12 * scale, "interior |a| = {a} of scale {scale}");
            assert!(s.rates().drho[i].abs() == 0.0);
            checked += 1;
        }
    }
    assert!(checked > 100);

    // At the reference density with no background pressure the whole lattice, edges included,
    // is force-free: after 50 steps nothing has moved.
    let mut s = lattice(1000.0, 0.0);
    let before: Vec<(u32, f64, f64)> = (0..s.particles.len())
        .map(|i| (s.particles.id[i], s.particles.x[i], s.particles.z[i]))
        .collect();
    for _ in 0..50 {
        s.step(&NoBodies);
    }
    let ps = &s.particles;
    let mut pos = vec![(0.0, 0.0); ps.len()];
    for i in 0..ps.len() {
        pos[ps.id[i] as usize] = (ps.x[i], ps.z[i]);
        assert!(ps.vx[i] == 0.0 && ps.vz[i] == 0.0 && ps.rho[i] == 1000.0);
    }
    for (id, x, z) in before {
        let (x1, z1) = pos[id as usize];
        assert!((x1 - x).abs() < 1e-15 && (z1 - z).abs() < 1e-15);
    }
}

/// A jittered two-phase set with walls below and random velocities, built in the given order.
fn jittered(reverse: bool) -> (Particles, Params) {
    let (mut list, mut p) = two_phases_over_a_wall(24, 18, 7, |x, z| {
        (x - 0.12).powi(2) + (z - 0.09).powi(2) < 0.05f64.powi(2)
    });
    if reverse {
        list.reverse();
    }
    let mut ps = Particles::default();
    for q in list {
        ps.push(q);
    }
    p.surface_tension = Some(0.3);
    (ps, p)
}

/// (ax, az, dρ/dt) by construction index after one force evaluation (reversed sets mapped
/// back).
fn rates_by_construction(ps: Particles, p: Params, reverse: bool) -> Vec<[f64; 3]> {
    let mut s = solver(ps, p);
    s.initial_dt();
    let n = s.particles.len();
    let mut out = vec![[0.0; 3]; n];
    for i in 0..n {
        let id = s.particles.id[i] as usize;
        let k = if reverse { n - 1 - id } else { id };
        out[k] = [s.rates().ax[i], s.rates().az[i], s.rates().drho[i]];
    }
    out
}

#[test]
fn particle_order_does_not_change_the_rates() {
    let (ps, p) = jittered(false);
    let reference = rates_by_construction(ps.clone(), p.clone(), false);
    // The same particles (ids travelling with them) in a shuffled order: the neighbour sort
    // depends only on positions and ids, so the rates are bitwise the same.
    let mut shuffled = ps;
    let mut order: Vec<u32> = (0..shuffled.len() as u32).collect();
    let mut seed = 3u64;
    for k in (1..order.len()).rev() {
        let j = ((noise(&mut seed) + 1.0) * 0.5 * (k + 1) as f64) as usize % (k + 1);
        order.swap(k, j);
    }
    shuffled.permute(&order, false);
    assert_eq!(reference, rates_by_construction(shuffled, p.clone(), false));
    // Built in reverse order (new ids, so neighbours are summed in another order): the same
    // rates up to round-off.
    let (ps, p) = jittered(true);
    let reversed = rates_by_construction(ps, p, true);
    let scale = reference
        .iter()
        .map(|r| [r[0].hypot(r[1]), r[2].abs()])
        .fold([0.0f64; 2], |m, v| [m[0].max(v[0]), m[1].max(v[1])]);
    for (a, b) in reference.iter().zip(&reversed) {
        assert!((a[0] - b[0]).abs() <= 1e-12 * scale[0], "{a:?} {b:?}");
        assert!((a[1] - b[1]).abs() <= 1e-12 * scale[0], "{a:?} {b:?}");
        assert!((a[2] - b[2]).abs() <= 1e-12 * scale[1], "{a:?} {b:?}");
    }
}
