//! The run's time-series outputs as recorders: one per table, each knowing its file, its
//! header, how to take one row from the state at a sample, and what it must keep in a
//! checkpoint. The run loop ([`crate::run()`](fn@crate::run)) holds them as one list, in the order of
//! [`recorders`], and samples, checkpoints, restores and writes them without naming any.
//!
//! Adding a table is one `Recorder` implementation and one line in [`recorders`].

use crate::build::Built;
use crate::gauges::{
    body_header, body_row, gauge_header, gauge_row, oil_header, oil_row, OilRoutes,
};
use crate::noise::noise_energy;
use crate::output::csv::CsvTable;
use crate::phase_diagnostics::{phase_stats, CSV_HEADER};
use crate::probes::ProbeIndex;
use sph_case::Case;
use sph_kernels::Kernel;
use sph_physics::{fixed_chunk_sum, FloatingRecord, Kind, Particles};

/// The files of the fixed recorders, in the order of [`recorders`] (and of
/// [`crate::RunReport`]'s fields): diagnostics, probes, gauges, bodies, oil. The phase tables
/// follow as `phase_<name>.csv`.
pub const TABLE_FILES: [&str; 5] = [
    "diagnostics.csv",
    "probes.csv",
    "gauges.csv",
    "bodies.csv",
    "oil.csv",
];

/// The state a recorder sees at a sample: always between steps, after the corrector.
pub struct At<'a, K: Kernel> {
    /// The case being run.
    pub case: &'a Case,
    /// The built case.
    pub built: &'a Built,
    /// The solver's kernel.
    pub kernel: &'a K,
    /// The particles, in the solver's (cell) order.
    pub particles: &'a Particles,
    /// A k-d tree of the fluid particles, built once per sample when a probe, gauge or run-up
    /// gauge needs it.
    pub index: Option<&'a ProbeIndex>,
    /// Simulated time (s).
    pub t: f64,
    /// Steps so far.
    pub steps: u64,
    /// The last Δt (s).
    pub last_dt: f64,
    /// The floating bodies' states and loads.
    pub floating: &'a [FloatingRecord],
    /// The fluid's load on each body in this state, by body index
    /// ([`sph_physics::Stepper::body_loads`]).
    pub body_loads: &'a [[f64; 3]],
    /// Fluid particles excluded so far ([`crate::exclusion`]).
    pub excluded: usize,
}

/// What a recorder keeps in a checkpoint: its table so far and any other state (as byte
/// vectors).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecorderState {
    /// The recorder's file name (the key a restart matches by).
    pub file: String,
    /// Rows so far.
    pub table: CsvTable,
    /// Other state (the oil routes), opaque to the run loop.
    pub extra: Vec<Vec<u8>>,
}

/// One output table of a run.
pub trait Recorder<K: Kernel>: Send {
    /// The file, relative to the output folder (e.g. `diagnostics.csv`).
    fn file(&self) -> String;
    /// The table so far.
    fn table(&self) -> &CsvTable;
    /// Adds the row of one sample.
    fn sample(&mut self, at: &At<K>);
    /// Whether the file is written: by default when the table has a column besides `t`.
    fn written(&self) -> bool {
        self.table().header().len() > 1
    }
    /// Extra state a checkpoint must keep (default: none).
    fn extra(&self) -> Vec<Vec<u8>> {
        Vec::new()
    }
    /// Takes back the table and extra state of a checkpoint.
    fn restore(&mut self, state: RecorderState);
    /// Whether the table needs the fluid k-d tree at a sample.
    fn needs_index(&self) -> bool {
        false
    }
    /// The checkpoint state.
    fn state(&self) -> RecorderState {
        RecorderState {
            file: self.file(),
            table: self.table().clone(),
            extra: self.extra(),
        }
    }
}

/// The recorders of a case, in the order the files are written and the tables appear in
/// [`crate::RunReport`]: diagnostics, probes, gauges, bodies, oil, then one per
/// `output.phases` entry.
pub fn recorders<K: Kernel>(case: &Case, built: &Built) -> Vec<Box<dyn Recorder<K>>> {
    let mut r: Vec<Box<dyn Recorder<K>>> = vec![
        Box::new(Diagnostics::new()),
        Box::new(Probes::new(case)),
        Box::new(Gauges::new(case)),
        Box::new(Bodies::new(built)),
        Box::new(Oil::new(case, built)),
    ];
    for name in &case.output.phases {
        r.push(Box::new(PhaseTable::new(name, case.phase_index(name))));
    }
    r.push(Box::new(Energy::new()));
    if let Some(lines) = Lines::new(built) {
        r.push(Box::new(lines));
    }
    r
}

fn table_of(header: &[String]) -> CsvTable {
    CsvTable::new(&header.iter().map(String::as_str).collect::<Vec<_>>())
}

/// `diagnostics.csv`: t, step, Δt, kinetic energy, max speed, fluid outside the walls' box,
/// the fluid particles excluded so far, the range of ρ/ρ0 and of the fluid pressure.
pub struct Diagnostics(CsvTable);

/// Columns of `diagnostics.csv`.
pub const DIAGNOSTICS_HEADER: [&str; 11] = [
    "t",
    "step",
    "dt",
    "kinetic_energy",
    "max_speed",
    "fluid_outside",
    "excluded",
    "min_rho_ratio",
    "max_rho_ratio",
    "min_fluid_pressure",
    "max_fluid_pressure",
];

impl Diagnostics {
    /// An empty table.
    pub fn new() -> Self {
        Diagnostics(CsvTable::new(&DIAGNOSTICS_HEADER))
    }
}

impl Default for Diagnostics {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: Kernel> Recorder<K> for Diagnostics {
    fn file(&self) -> String {
        TABLE_FILES[0].into()
    }
    fn table(&self) -> &CsvTable {
        &self.0
    }
    fn written(&self) -> bool {
        true
    }
    fn restore(&mut self, s: RecorderState) {
        self.0 = s.table;
    }
    fn sample(&mut self, at: &At<K>) {
        self.0.push(diag_row(at));
    }
}

fn diag_row<K: Kernel>(at: &At<K>) -> Vec<f64> {
    let ps = at.particles;
    let n = ps.len();
    let ke = fixed_chunk_sum(n, |i| {
        if ps.kind[i] == Kind::Fluid {
            0.5 * ps.mass[i] * (ps.vx[i] * ps.vx[i] + ps.vz[i] * ps.vz[i])
        } else {
            0.0
        }
    });
    let mut vmax = 0.0f64;
    let mut outside = 0usize;
    let mut rmin = f64::INFINITY;
    let mut rmax = 0.0f64;
    let mut pmin = f64::INFINITY;
    let mut pmax = f64::NEG_INFINITY;
    let (x0, z0, x1, z1) = at.built.walls.bbox().unwrap_or((0.0, 0.0, 0.0, 0.0));
    for i in 0..n {
        if ps.kind[i] != Kind::Fluid {
            continue;
        }
        vmax = vmax.max((ps.vx[i] * ps.vx[i] + ps.vz[i] * ps.vz[i]).sqrt());
        if ps.x[i] < x0 || ps.x[i] > x1 || ps.z[i] < z0 || ps.z[i] > z1 + (z1 - z0) {
            outside += 1;
        }
        let r = ps.rho[i] / at.built.params.phases[ps.phase[i] as usize].eos.rho0;
        rmin = rmin.min(r);
        rmax = rmax.max(r);
        pmin = pmin.min(ps.p[i]);
        pmax = pmax.max(ps.p[i]);
    }
    vec![
        at.t,
        at.steps as f64,
        at.last_dt,
        ke,
        vmax,
        outside as f64,
        at.excluded as f64,
        if rmin.is_finite() { rmin } else { 1.0 },
        if rmax > 0.0 { rmax } else { 1.0 },
        if pmin.is_finite() { pmin } else { 0.0 },
        if pmax.is_finite() { pmax } else { 0.0 },
    ]
}

/// `probes.csv`: p, u_x, u_z and the fluid fraction at each `output.probes` point.
pub struct Probes {
    table: CsvTable,
    points: Vec<(f64, f64)>,
}

impl Probes {
    /// An empty table for the case's probes.
    pub fn new(case: &Case) -> Self {
        let mut h = vec!["t".to_string()];
        for pr in &case.output.probes {
            for q in ["p", "vx", "vz", "fluid_fraction"] {
                h.push(format!("{}_{}", pr.name, q));
            }
        }
        Probes {
            table: table_of(&h),
            points: case.output.probes.iter().map(|p| (p.x, p.z)).collect(),
        }
    }
}

impl<K: Kernel> Recorder<K> for Probes {
    fn file(&self) -> String {
        TABLE_FILES[1].into()
    }
    fn table(&self) -> &CsvTable {
        &self.table
    }
    fn written(&self) -> bool {
        true
    }
    fn needs_index(&self) -> bool {
        !self.points.is_empty()
    }
    fn restore(&mut self, s: RecorderState) {
        self.table = s.table;
    }
    fn sample(&mut self, at: &At<K>) {
        let mut row = vec![at.t];
        if let Some(idx) = at.index.filter(|_| !self.points.is_empty()) {
            for &(x, z) in &self.points {
                let v = idx.sample(at.kernel, at.particles, x, z);
                row.extend([v.p, v.vx, v.vz, v.fluid_fraction]);
            }
        }
        self.table.push(row);
    }
}

/// `gauges.csv`: the free-surface elevation at each wave gauge and the run-up.
pub struct Gauges(CsvTable);

impl Gauges {
    /// An empty table for the case's gauges.
    pub fn new(case: &Case) -> Self {
        Gauges(table_of(&gauge_header(case)))
    }
}

impl<K: Kernel> Recorder<K> for Gauges {
    fn file(&self) -> String {
        TABLE_FILES[2].into()
    }
    fn table(&self) -> &CsvTable {
        &self.0
    }
    fn needs_index(&self) -> bool {
        self.0.header().len() > 1
    }
    fn restore(&mut self, s: RecorderState) {
        self.0 = s.table;
    }
    fn sample(&mut self, at: &At<K>) {
        self.0.push(gauge_row(
            at.kernel,
            at.particles,
            at.index,
            at.case,
            at.built,
            at.t,
        ));
    }
}

/// `bodies.csv`: each moving body's displacement, velocity, force and moment.
pub struct Bodies(CsvTable);

impl Bodies {
    /// An empty table for the built case's bodies.
    pub fn new(built: &Built) -> Self {
        Bodies(table_of(&body_header(built)))
    }
}

impl<K: Kernel> Recorder<K> for Bodies {
    fn file(&self) -> String {
        TABLE_FILES[3].into()
    }
    fn table(&self) -> &CsvTable {
        &self.0
    }
    fn restore(&mut self, s: RecorderState) {
        self.0 = s.table;
    }
    fn sample(&mut self, at: &At<K>) {
        self.0
            .push(body_row(at.built, at.t, at.floating, at.body_loads));
    }
}

/// `oil.csv`: the oil past each gate and boom, with the routes it took (kept in checkpoints).
pub struct Oil {
    table: CsvTable,
    routes: OilRoutes,
}

impl Oil {
    /// An empty table for the case's gates and booms.
    pub fn new(case: &Case, built: &Built) -> Self {
        Oil {
            table: table_of(&oil_header(case, built)),
            routes: OilRoutes::new(case, built, built.particles.len()),
        }
    }
}

impl<K: Kernel> Recorder<K> for Oil {
    fn file(&self) -> String {
        TABLE_FILES[4].into()
    }
    fn table(&self) -> &CsvTable {
        &self.table
    }
    fn extra(&self) -> Vec<Vec<u8>> {
        self.routes.routes.clone()
    }
    fn restore(&mut self, s: RecorderState) {
        self.table = s.table;
        if s.extra.len() == self.routes.routes.len() {
            // a checkpoint is written after the first sample
            self.routes = OilRoutes {
                routes: s.extra,
                started: true,
            };
        }
    }
    fn sample(&mut self, at: &At<K>) {
        let row = oil_row(
            at.particles,
            at.case,
            at.built,
            at.t,
            at.floating,
            &mut self.routes,
        );
        self.table.push(row);
    }
}

/// `phase_<name>.csv`: the statistics of one phase (`output.phases`).
pub struct PhaseTable {
    name: String,
    phase: u8,
    table: CsvTable,
}

impl PhaseTable {
    /// An empty table for phase `phase`, named `name`.
    pub fn new(name: &str, phase: u8) -> Self {
        PhaseTable {
            name: name.to_string(),
            phase,
            table: CsvTable::new(&CSV_HEADER),
        }
    }
}

impl<K: Kernel> Recorder<K> for PhaseTable {
    fn file(&self) -> String {
        format!("phase_{}.csv", self.name)
    }
    fn table(&self) -> &CsvTable {
        &self.table
    }
    fn written(&self) -> bool {
        true
    }
    fn restore(&mut self, s: RecorderState) {
        self.table = s.table;
    }
    fn sample(&mut self, at: &At<K>) {
        let st = phase_stats(at.kernel, at.particles, self.phase, at.case.fluid.dx, at.t);
        self.table.push(st.row());
    }
}

/// Points per line in `lines.csv`.
pub const LINE_POINTS: usize = 16;

/// `lines.csv` (cases with mooring or tow lines only): each line's shape at each sample,
/// [`LINE_POINTS`] points from the anchor to the body, for `sph render` and plots. The
/// tensions are in `bodies.csv`.
pub struct Lines(CsvTable);

impl Lines {
    /// The table of the case's lines; None when it has none.
    pub fn new(built: &Built) -> Option<Self> {
        let mut h = vec!["t".to_string()];
        for b in &built.bodies {
            let Some(fb) = &b.floating else { continue };
            let n = built.motion.law(fb.body).map_or(0, |l| l.lines().len());
            for i in 0..n {
                for k in 0..LINE_POINTS {
                    h.push(format!("{}_line{i}_x{k}", b.name));
                    h.push(format!("{}_line{i}_z{k}", b.name));
                }
            }
        }
        (h.len() > 1).then(|| Lines(table_of(&h)))
    }
}

impl<K: Kernel> Recorder<K> for Lines {
    fn file(&self) -> String {
        "lines.csv".into()
    }
    fn table(&self) -> &CsvTable {
        &self.0
    }
    fn restore(&mut self, s: RecorderState) {
        self.0 = s.table;
    }
    fn sample(&mut self, at: &At<K>) {
        let mut row = vec![at.t];
        for b in &at.built.bodies {
            let Some(fb) = &b.floating else { continue };
            let state = at
                .floating
                .iter()
                .find(|r| r.body.body == fb.body)
                .map_or(sph_physics::RigidState::at_rest(fb), |r| r.state);
            for shape in at.built.motion.line_shapes(fb, &state, at.t, LINE_POINTS) {
                row.extend(shape.into_iter().flat_map(|(x, z)| [x, z]));
            }
        }
        self.0.push(row);
    }
}

/// Columns of `energy.csv`.
pub const ENERGY_HEADER: [&str; 13] = [
    "t",
    "fluid_kinetic",
    "fluid_potential",
    "fluid_internal",
    "wall_internal",
    "bodies_kinetic",
    "bodies_potential",
    "total",
    "fluid_px",
    "fluid_pz",
    "bodies_px",
    "bodies_pz",
    "fluid_noise",
];

/// `energy.csv`: the energy budget and momentum of the fluid and the floating bodies (J/m and
/// kg·m/s per m of depth). Potential energy is −m g·r (zero at the origin); internal energy
/// is Σ m e(ρ) of the phase's equation of state ([`sph_physics::Tait::internal_energy`]),
/// for the fluid and, apart, for the boundary particles (whose density the dynamic boundary
/// condition changes); a floating body's kinetic energy is ½ M |v|² + ½ I Ω². Without
/// dissipation and without paddles (which do work on the fluid), `total` stays constant: its
/// drift measures what the scheme loses or gains. `fluid_noise` is the part of
/// `fluid_kinetic` that is particle-scale noise, the departure of each particle's velocity from
/// the linear fit of its neighbours' ([`crate::noise`]); it is not a separate term of `total`.
pub struct Energy(CsvTable);

impl Energy {
    /// An empty table.
    pub fn new() -> Self {
        Energy(CsvTable::new(&ENERGY_HEADER))
    }
}

impl Default for Energy {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: Kernel> Recorder<K> for Energy {
    fn file(&self) -> String {
        "energy.csv".into()
    }
    fn table(&self) -> &CsvTable {
        &self.0
    }
    fn restore(&mut self, s: RecorderState) {
        self.0 = s.table;
    }
    fn needs_index(&self) -> bool {
        true
    }
    fn sample(&mut self, at: &At<K>) {
        let ps = at.particles;
        let params = &at.built.params;
        let (gx, gz) = params.gravity;
        let fluid = |i: usize| ps.kind[i] == Kind::Fluid;
        let sum = |f: &(dyn Fn(usize) -> f64 + Sync)| fixed_chunk_sum(ps.len(), f);
        let e = |i: usize| {
            ps.mass[i]
                * params.phases[ps.phase[i] as usize]
                    .eos
                    .internal_energy(ps.rho[i])
        };
        let only = |cond: bool, v: f64| if cond { v } else { 0.0 };
        let kinetic = sum(&|i| {
            only(
                fluid(i),
                0.5 * ps.mass[i] * (ps.vx[i] * ps.vx[i] + ps.vz[i] * ps.vz[i]),
            )
        });
        let potential = sum(&|i| only(fluid(i), -ps.mass[i] * (gx * ps.x[i] + gz * ps.z[i])));
        let internal = sum(&|i| only(fluid(i), e(i)));
        let wall = sum(&|i| only(!fluid(i), e(i)));
        let px = sum(&|i| only(fluid(i), ps.mass[i] * ps.vx[i]));
        let pz = sum(&|i| only(fluid(i), ps.mass[i] * ps.vz[i]));
        let (mut bk, mut bp, mut bpx, mut bpz) = (0.0, 0.0, 0.0, 0.0);
        for r in at.floating {
            let (m, s) = (r.body.mass, &r.state);
            bk += 0.5 * m * (s.vx * s.vx + s.vz * s.vz) + 0.5 * r.body.inertia * s.omega * s.omega;
            bp += -m * (gx * s.x + gz * s.z);
            bpx += m * s.vx;
            bpz += m * s.vz;
        }
        let total = kinetic + potential + internal + wall + bk + bp;
        let noise = at
            .index
            .map_or(f64::NAN, |index| noise_energy(at.kernel, ps, index));
        self.0.push(vec![
            at.t, kinetic, potential, internal, wall, bk, bp, total, px, pz, bpx, bpz, noise,
        ]);
    }
}
