//! Excluded particles (issue 15, "Excluded particles"): after every step, a fluid particle
//! that has left the domain, or whose density has left the band [`DENSITY_BAND`] of its
//! phase's reference density, is taken out of the computation ([`sph_physics::Stepper::retain`])
//! and listed in `excluded.csv` with its last state; more than the case's
//! `exclusion.max_share` of the fluid particles excluded stops the run
//! ([`SimError::TooManyExcluded`], exit status 3).
//!
//! **The domain** is the walls' bounding box widened by the wall's thickness, (layers + 1) Δx,
//! at the sides and below, and up to the top of the cell grid ([`Built::limit`]) above. A
//! fluid particle beyond it is behind every wall particle: it went through a wall or past the
//! end of one, and falls without end (beyond the grid it would be clamped into the grid's
//! border cells and interact with particles it is nowhere near). Above the walls a splash may
//! rise and fall back; the grid's top is half the walls' extent and four supports above them.
//!
//! **The density band** is DualSPHysics's default `RhopOutMin`/`RhopOutMax` for water,
//! 700–1300 kg/m³, as a ratio: weakly compressible flow keeps ρ/ρ0 within a few per cent (the
//! validation cases stay within 0.89–1.07), so a particle outside it is no longer a fluid
//! particle of the model.
//!
//! The mass of the excluded particles is accounted per phase (`summary.json`, `excluded`),
//! and their count is a column of `diagnostics.csv` and part of the progress line.

use crate::build::Built;
use crate::error::SimError;
use crate::output::csv::CsvTable;
pub use crate::output::summary::{ExcludedSummary, PhaseExcluded};
use sph_case::Case;
use sph_physics::{Kind, Particles};

/// The band of ρ/ρ0 a fluid particle's density must stay in (the default of DualSPHysics's
/// `RhopOutMin`/`RhopOutMax` for water, 700–1300 kg/m³).
pub const DENSITY_BAND: (f64, f64) = (0.7, 1.3);

/// The file of the excluded particles, in the output folder.
pub const EXCLUDED_FILE: &str = "excluded.csv";

/// Columns of `excluded.csv`: when (t, step), which (id, phase), why (`cause`: 1 left the
/// domain, 2 density out of the band) and the particle's last state (position, velocity,
/// ρ/ρ0, mass per unit depth).
pub const EXCLUDED_HEADER: [&str; 11] = [
    "t",
    "step",
    "id",
    "phase",
    "cause",
    "x",
    "z",
    "vx",
    "vz",
    "rho_ratio",
    "mass",
];

/// Why a particle was excluded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cause {
    /// It left the domain.
    Domain = 1,
    /// Its density left the band.
    Density = 2,
}

impl Cause {
    /// The cause of a `cause` column value.
    pub fn of_code(code: f64) -> Option<Cause> {
        match code as i64 {
            1 => Some(Cause::Domain),
            2 => Some(Cause::Density),
            _ => None,
        }
    }

    /// In words.
    pub fn words(self) -> &'static str {
        match self {
            Cause::Domain => "left the domain",
            Cause::Density => "density out of the band",
        }
    }
}

/// The region a fluid particle must stay in (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// Left end.
    pub xmin: f64,
    /// Right end.
    pub xmax: f64,
    /// Bottom.
    pub zmin: f64,
    /// Top.
    pub zmax: f64,
}

impl Domain {
    /// The domain of a built case (see the module's doc).
    pub fn of(built: &Built) -> Domain {
        let wall = (built.layers as f64 + 1.0) * built.params.dx;
        let (x0, z0, x1, z1) = built.walls.bbox().unwrap_or((
            built.limit.xmin,
            built.limit.zmin,
            built.limit.xmax,
            built.limit.zmax,
        ));
        Domain {
            xmin: x0 - wall,
            xmax: x1 + wall,
            zmin: z0 - wall,
            zmax: built.limit.zmax.max(z1 + wall),
        }
    }

    /// Whether (x, z) is inside.
    pub fn contains(&self, x: f64, z: f64) -> bool {
        (self.xmin..=self.xmax).contains(&x) && (self.zmin..=self.zmax).contains(&z)
    }
}

/// The exclusion of one run: its rules and the particles excluded so far.
#[derive(Clone, Debug)]
pub struct Exclusion {
    domain: Domain,
    /// ρ0 of each phase.
    rho0: Vec<f64>,
    /// The band of each phase as densities (kg/m³): [`DENSITY_BAND`] times ρ0.
    band: Vec<(f64, f64)>,
    names: Vec<String>,
    /// The mass of each phase as built (kg/m).
    phase_mass: Vec<f64>,
    max_share: f64,
    /// Fluid particles as built.
    fluid: usize,
    table: CsvTable,
}

impl Exclusion {
    /// The exclusion of a run of `case` as built; nothing excluded yet.
    pub fn new(case: &Case, built: &Built) -> Self {
        let ps = &built.particles;
        let phases = built.params.phases.len();
        let mut phase_mass = vec![0.0; phases];
        for i in (0..ps.len()).filter(|&i| ps.kind[i] == Kind::Fluid) {
            phase_mass[ps.phase[i] as usize] += ps.mass[i];
        }
        Exclusion {
            domain: Domain::of(built),
            rho0: built.params.phases.iter().map(|p| p.eos.rho0).collect(),
            band: (built.params.phases.iter())
                .map(|p| (DENSITY_BAND.0 * p.eos.rho0, DENSITY_BAND.1 * p.eos.rho0))
                .collect(),
            names: case.fluid.phases.iter().map(|p| p.name.clone()).collect(),
            phase_mass,
            max_share: case.exclusion.max_share,
            fluid: ps.n_fluid(),
            table: CsvTable::new(&EXCLUDED_HEADER),
        }
    }

    /// The domain.
    pub fn domain(&self) -> Domain {
        self.domain
    }

    /// The table of the excluded particles so far (`excluded.csv`).
    pub fn table(&self) -> &CsvTable {
        &self.table
    }

    /// Takes up a checkpoint's table.
    pub fn restore(&mut self, table: CsvTable) {
        self.table = table;
    }

    /// Particles excluded so far.
    pub fn count(&self) -> usize {
        self.table.rows().len()
    }

    /// The ids excluded so far.
    pub fn ids(&self) -> impl Iterator<Item = u32> + '_ {
        self.table.rows().iter().map(|r| r[2] as u32)
    }

    /// The rule for one particle: (outside the domain, outside its phase's band), both false
    /// for a wall particle. Without a branch (the comparisons are combined bit by bit), so
    /// that [`Exclusion::any`] is one straight pass; a NaN position or density is outside.
    #[inline(always)]
    fn test(&self, x: f64, z: f64, rho: f64, phase: u8, kind: Kind) -> (bool, bool) {
        let d = &self.domain;
        let (lo, hi) = self.band.get(phase as usize).copied().unwrap_or((0.0, 0.0));
        let fluid = kind == Kind::Fluid;
        let inside = (x >= d.xmin) & (x <= d.xmax) & (z >= d.zmin) & (z <= d.zmax);
        let in_band = (rho >= lo) & (rho <= hi);
        (fluid & !inside, fluid & !in_band)
    }

    /// Why the particle at `i` of `ps` is to be excluded, if it is.
    fn cause(&self, ps: &Particles, i: usize) -> Option<Cause> {
        match self.test(ps.x[i], ps.z[i], ps.rho[i], ps.phase[i], ps.kind[i]) {
            (true, _) => Some(Cause::Domain),
            (false, true) => Some(Cause::Density),
            (false, false) => None,
        }
    }

    /// Whether any particle of `ps` is to be excluded, the common case being none.
    fn any(&self, ps: &Particles) -> bool {
        (ps.x.iter().zip(&ps.z))
            .zip(ps.rho.iter().zip(&ps.phase).zip(&ps.kind))
            .fold(false, |any, ((&x, &z), ((&rho, &phase), &kind))| {
                let (out, off_band) = self.test(x, z, rho, phase, kind);
                any | out | off_band
            })
    }

    /// After a step at `t` (step `step`): the particles of `ps` to exclude, recorded in the
    /// table (in array order), as the flags of those to keep; `None` when there are none.
    pub fn scan(&mut self, ps: &Particles, t: f64, step: u64) -> Option<Vec<bool>> {
        if !self.any(ps) {
            return None;
        }
        let mut keep = vec![true; ps.len()];
        for (i, k) in keep.iter_mut().enumerate() {
            let Some(cause) = self.cause(ps, i) else {
                continue;
            };
            *k = false;
            self.table.push(vec![
                t,
                step as f64,
                f64::from(ps.id[i]),
                f64::from(ps.phase[i]),
                cause as u8 as f64,
                ps.x[i],
                ps.z[i],
                ps.vx[i],
                ps.vz[i],
                ps.rho[i] / self.rho0[ps.phase[i] as usize],
                ps.mass[i],
            ]);
        }
        Some(keep)
    }

    /// The error that stops the run when more than `exclusion.max_share` of the fluid
    /// particles are excluded, at `t` after `step` steps.
    pub fn over_limit(&self, t: f64, step: u64) -> Option<SimError> {
        let count = self.count();
        if (count as f64) <= self.max_share * self.fluid as f64 {
            return None;
        }
        let last = self.table.rows().last()?;
        let by = |c: Cause| {
            self.table
                .rows()
                .iter()
                .filter(|r| Cause::of_code(r[4]) == Some(c))
                .count()
        };
        let causes = [Cause::Domain, Cause::Density]
            .into_iter()
            .map(|c| format!("{} {}", by(c), c.words()))
            .collect::<Vec<_>>()
            .join(", ");
        let d = &self.domain;
        let why = match Cause::of_code(last[4]) {
            Some(Cause::Domain) => format!(
                "left the domain x in [{:.4}, {:.4}] m, z in [{:.4}, {:.4}] m (it went through \
                 a wall or past its end: look for fluid leaking through the walls, or a wall \
                 missing)",
                d.xmin, d.xmax, d.zmin, d.zmax
            ),
            _ => format!(
                "had rho/rho0 = {:.4}, outside [{}, {}] (the flow is {} far beyond weak \
                 compressibility: raise the sound speed or lower the CFL number)",
                last[9],
                DENSITY_BAND.0,
                DENSITY_BAND.1,
                if last[9] > 1.0 {
                    "compressed"
                } else {
                    "torn apart"
                }
            ),
        };
        Some(SimError::TooManyExcluded {
            t,
            step,
            count,
            fluid: self.fluid,
            share: 100.0 * count as f64 / self.fluid.max(1) as f64,
            limit: 100.0 * self.max_share,
            causes,
            id: last[2] as u32,
            phase: last[3] as u8,
            x: last[5],
            z: last[6],
            why,
        })
    }

    /// The excluded particles per phase, for `summary.json`.
    pub fn summary(&self) -> ExcludedSummary {
        let mut phases: Vec<PhaseExcluded> = self
            .names
            .iter()
            .map(|n| PhaseExcluded {
                phase: n.clone(),
                ..Default::default()
            })
            .collect();
        for r in self.table.rows() {
            let Some(p) = phases.get_mut(r[3] as usize) else {
                continue;
            };
            p.particles += 1;
            match Cause::of_code(r[4]) {
                Some(Cause::Domain) => p.left_domain += 1,
                Some(Cause::Density) => p.density += 1,
                None => {}
            }
            p.mass += r[10];
        }
        for (p, &m) in phases.iter_mut().zip(&self.phase_mass) {
            p.mass_share = if m > 0.0 { p.mass / m } else { 0.0 };
        }
        ExcludedSummary {
            particles: self.count(),
            share: self.count() as f64 / self.fluid.max(1) as f64,
            max_share: self.max_share,
            phases,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::build;
    use sph_case::load::parse_case_str;
    use std::path::Path;

    fn tank(max_share: f64) -> (Case, Built) {
        let text = format!(
            "Case(name: \"t\", fluid: (dx: 0.05, phases: [(name: \"water\", rho0: 1000.0, mu: 1e-3), \
             (name: \"oil\", rho0: 900.0, mu: 1e-2)], \
             blocks: [Rectangle(phase: \"water\", x0: 0.0, z0: 0.0, x1: 1.0, z1: 0.3), \
             Rectangle(phase: \"oil\", x0: 0.0, z0: 0.3, x1: 1.0, z1: 0.4)]), \
             geometry: (walls: [Tank(x0: 0.0, z0: 0.0, width: 1.0, height: 0.6)]), \
             time: (end: 1.0), exclusion: (max_share: {max_share}))"
        );
        let case = parse_case_str(&text, Path::new("t.ron")).unwrap();
        let built = build(&case);
        (case, built)
    }

    #[test]
    fn the_domain_is_the_walls_box_widened_by_the_walls() {
        let (_, built) = tank(0.01);
        let d = Domain::of(&built);
        let wall = (built.layers as f64 + 1.0) * 0.05;
        assert!((d.xmin + wall).abs() < 1e-12 && (d.xmax - 1.0 - wall).abs() < 1e-12);
        assert!((d.zmin + wall).abs() < 1e-12);
        assert!(d.zmax >= built.limit.zmax - 1e-12 && d.zmax > 0.6 + wall);
        // every particle as built is inside it
        let ps = &built.particles;
        assert!((0..ps.len()).all(|i| d.contains(ps.x[i], ps.z[i])));
    }

    #[test]
    fn particles_outside_the_domain_or_the_band_are_excluded_and_listed() {
        let (case, built) = tank(0.05);
        let mut ex = Exclusion::new(&case, &built);
        let mut ps = built.particles.clone();
        assert!(ex.scan(&ps, 0.1, 1).is_none());
        let fluid: Vec<usize> = (0..ps.len())
            .filter(|&i| ps.kind[i] == Kind::Fluid)
            .collect();
        let oil = *fluid.iter().find(|&&i| ps.phase[i] == 1).unwrap();
        let (a, b) = (fluid[0], oil);
        ps.z[a] = -1.0;
        ps.rho[b] = 900.0 * 1.31;
        // a wall particle outside is not the exclusion's business
        let w = (0..ps.len())
            .find(|&i| ps.kind[i] == Kind::Boundary)
            .unwrap();
        ps.z[w] = -5.0;
        let keep = ex.scan(&ps, 0.2, 7).unwrap();
        assert_eq!(keep.iter().filter(|k| !**k).count(), 2);
        assert!(!keep[a] && !keep[b] && keep[w]);
        let rows = ex.table().rows();
        assert_eq!(rows[0][..5], [0.2, 7.0, ps.id[a] as f64, 0.0, 1.0]);
        assert_eq!(rows[1][4], 2.0);
        assert!((rows[1][9] - 1.31).abs() < 1e-12);
        assert_eq!(ex.ids().collect::<Vec<_>>(), [ps.id[a], ps.id[b]]);
        let s = ex.summary();
        assert_eq!(s.particles, 2);
        assert_eq!((s.phases[0].left_domain, s.phases[0].density), (1, 0));
        assert_eq!((s.phases[1].left_domain, s.phases[1].density), (0, 1));
        assert!(s.phases[1].mass_share > 0.0 && s.phases[1].mass_share < 0.1);
        // 2 of the fluid particles is below 5 %
        assert!(ex.over_limit(0.2, 7).is_none());
    }

    #[test]
    fn more_than_the_share_stops_the_run_naming_the_last() {
        let (case, built) = tank(0.0);
        let mut ex = Exclusion::new(&case, &built);
        let mut ps = built.particles.clone();
        let i = (0..ps.len()).find(|&i| ps.kind[i] == Kind::Fluid).unwrap();
        ps.x[i] = 7.0;
        ex.scan(&ps, 0.5, 3).unwrap();
        let msg = ex
            .over_limit(0.5, 3)
            .expect("any exclusion stops it at 0")
            .to_string();
        for word in [
            "1 of",
            "excluded",
            "1 left the domain, 0 density out of the band",
            &format!("fluid particle {}", ps.id[i]),
            "(x, z) = (7.000000",
            "excluded.csv",
            "exclusion.max_share",
            "last good sample",
        ] {
            assert!(msg.contains(word), "`{word}` missing from: {msg}");
        }
    }
}
