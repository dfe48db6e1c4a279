//! Point probes: Shepard-interpolated fluid pressure and velocity at fixed points, found with
//! the kiddo k-d tree (point queries away from particles; see `docs/architecture.md`).

use sph_kernels::Kernel;
use sph_neighbours::PointIndex;
use sph_physics::{Kind, Particles};

/// One probe reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeValue {
    /// Pressure (Pa), Σ V_j P_j W / Σ V_j W over fluid neighbours.
    pub p: f64,
    /// Velocity x (m/s).
    pub vx: f64,
    /// Velocity z (m/s).
    pub vz: f64,
    /// Kernel sum Σ V_j W (≈ 1 inside the fluid, → 0 outside).
    pub fluid_fraction: f64,
}

/// Fluid particle index for probe queries, built once per sample.
pub struct ProbeIndex {
    index: PointIndex,
    fluid: Vec<usize>,
}

impl ProbeIndex {
    /// Indexes the fluid particles.
    pub fn new(ps: &Particles) -> Self {
        let fluid: Vec<usize> = (0..ps.len())
            .filter(|&i| ps.kind[i] == Kind::Fluid)
            .collect();
        let x: Vec<f64> = fluid.iter().map(|&i| ps.x[i]).collect();
        let z: Vec<f64> = fluid.iter().map(|&i| ps.z[i]).collect();
        ProbeIndex {
            index: PointIndex::new(&x, &z),
            fluid,
        }
    }

    /// Calls `f(i)` for the particle index i of every fluid particle strictly within `radius`
    /// of (x, z), in increasing order of the index (so sums over them are reproducible).
    pub fn visit_sorted_within<F: FnMut(usize)>(&self, x: f64, z: f64, radius: f64, mut f: F) {
        for k in self.index.within(x, z, radius) {
            f(self.fluid[k]);
        }
    }

    /// Reads the fluid at (x, z). NaN values where no fluid is within the support.
    pub fn sample<K: Kernel>(&self, kernel: &K, ps: &Particles, x: f64, z: f64) -> ProbeValue {
        let mut s = 0.0;
        let mut sp = 0.0;
        let mut svx = 0.0;
        let mut svz = 0.0;
        self.visit_sorted_within(x, z, kernel.support_radius(), |j| {
            let r = ((x - ps.x[j]).powi(2) + (z - ps.z[j]).powi(2)).sqrt();
            let vw = ps.mass[j] / ps.rho[j] * kernel.w(r);
            s += vw;
            sp += vw * ps.p[j];
            svx += vw * ps.vx[j];
            svz += vw * ps.vz[j];
        });
        if s > 0.0 {
            ProbeValue {
                p: sp / s,
                vx: svx / s,
                vz: svz / s,
                fluid_fraction: s,
            }
        } else {
            ProbeValue {
                p: f64::NAN,
                vx: f64::NAN,
                vz: f64::NAN,
                fluid_fraction: 0.0,
            }
        }
    }
}
