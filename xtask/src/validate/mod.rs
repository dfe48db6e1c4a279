//! The validation cases: each runs a case file (coarsened for CI unless `--full`), computes its
//! metrics against reference data, writes `target/validation/<case>/report.md` with plots, and
//! checks the metrics two ways: an insta snapshot of the metrics rounded to what is physically
//! meaningful (catches change) and physical bounds (catch wrongness).

mod bound;
mod dam_break;
mod floating;
mod floating_decay;
mod floating_waves;
mod hydrostatic;
mod hysing;
mod laplace;
mod noise;
mod oil_beach;
mod oil_plume;
mod phases;
pub(crate) mod report;
mod sloshing;
mod square_droplet;
mod towing;
mod waves;

pub use bound::{Bound, ByResolution};
pub use report::{Outcome, Plot};

use anyhow::{Context, Result};
use sph_case::{apply_overrides, load_case, Case, Scheme};
use sph_sim::{run as run_case, RunOptions, RunReport, Sample};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The usual factor by which the coarse (CI) run multiplies the case file's particle spacing;
/// a case may state its own ([`ValidationCase::coarsen`]) to stay within its CI budget.
pub const COARSEN: f64 = 2.0;

/// A validation case.
pub struct ValidationCase {
    /// Name.
    pub name: &'static str,
    /// The case file's stem (the case of [`Ctx::case`]).
    pub file: &'static str,
    /// One line.
    pub description: &'static str,
    /// Coarse (CI) spacing = case file spacing × this.
    pub coarsen: f64,
    /// Run by `cargo xtask validate` without names. A case that does not yet meet its coarse
    /// bound is run only when named, so CI stays meaningful; docs/validation.md says why.
    pub default: bool,
    /// Its outcome comes from one run, which `--reuse DIR` can read back instead of running.
    pub reusable: bool,
    /// What its coarse run costs (s on one thread of the development machine, measured in
    /// CI's `cargo xtask validate`, docs/validation.md): the runs start longest first.
    pub coarse_cost_s: f64,
    /// Runs it; returns the outcome.
    pub run: fn(&Ctx) -> Result<Outcome>,
}

/// All validation cases, in the order they run.
pub const CASES: &[ValidationCase] = &[
    ValidationCase {
        name: "hydrostatic",
        file: "hydrostatic",
        description: "still water: pressure vs rho g d, rest, free surface level",
        coarsen: COARSEN,
        default: true,
        reusable: false,
        coarse_cost_s: 14.0,
        run: hydrostatic::run_case,
    },
    ValidationCase {
        name: "dam-break",
        file: "dam-break",
        description: "Martin & Moyce (1952) surge front, n^2 = 2",
        coarsen: COARSEN,
        default: true,
        reusable: false,
        coarse_cost_s: 16.0,
        run: dam_break::run_case,
    },
    ValidationCase {
        name: "laplace-droplet",
        file: "laplace-droplet",
        description: "static droplet: Laplace pressure jump sigma/R",
        coarsen: COARSEN,
        default: true,
        reusable: false,
        coarse_cost_s: 11.0,
        run: laplace::run_case,
    },
    ValidationCase {
        name: "square-droplet",
        file: "square-droplet",
        description: "Morris (2000) square droplet: circularity and area",
        coarsen: COARSEN,
        default: true,
        reusable: false,
        coarse_cost_s: 29.0,
        run: square_droplet::run_case,
    },
    ValidationCase {
        name: "floating-box",
        file: "floating-box",
        description: "floating box settling at the Archimedes draught, level",
        coarsen: COARSEN,
        default: true,
        reusable: true,
        coarse_cost_s: 152.0,
        run: floating::run_case,
    },
    ValidationCase {
        name: "floating-decay",
        file: "floating-decay",
        description: "Sundsdal et al. (2025) section: heave and roll decay periods",
        coarsen: 4.0,
        default: true,
        reusable: true,
        coarse_cost_s: 89.0,
        run: floating_decay::run_case,
    },
    ValidationCase {
        name: "floating-waves",
        file: "floating-waves",
        description: "Sundsdal et al. (2025) section in regular waves: heave and roll responses",
        coarsen: 4.0,
        // run when named: CI runs the moored section below, which covers the same coupling and
        // waves with the lines as well, and two of them would cost CI over six minutes
        default: false,
        reusable: true,
        coarse_cost_s: 380.0,
        run: floating_waves::run_case,
    },
    ValidationCase {
        name: "floating-waves-moored",
        file: "floating-waves-moored",
        description: "the same section on soft sway springs: heave, roll, sway, spring tension",
        coarsen: 4.0,
        default: true,
        reusable: true,
        coarse_cost_s: 380.0,
        run: floating_waves::run_case,
    },
    ValidationCase {
        name: "oil-plume-0.8",
        file: "oil-plume-0.8",
        description: "oil plume rising in still water against Batchelor's law",
        coarsen: 3.0,
        default: true,
        reusable: false,
        coarse_cost_s: 114.0,
        run: oil_plume::run_case,
    },
    ValidationCase {
        name: "hysing-bubble",
        file: "hysing-bubble",
        description: "Hysing et al. (2009) rising bubble, test case 1",
        coarsen: 2.5,
        default: true,
        reusable: false,
        coarse_cost_s: 63.0,
        run: hysing::run_case,
    },
    ValidationCase {
        name: "regular-waves-flume",
        file: "regular-waves-flume",
        description: "linear regular waves: heights at 1, 1.5, 2 L; damping-zone reflection",
        coarsen: 2.5,
        default: true,
        reusable: true,
        coarse_cost_s: 346.0,
        run: waves::run_regular,
    },
    ValidationCase {
        name: "cnoidal-beach-1in35",
        file: "cnoidal-beach-1in35",
        description: "cnoidal waves on a 1:35 beach (the paper's problem 3)",
        coarsen: 2.5,
        default: true,
        reusable: true,
        coarse_cost_s: 243.0,
        run: waves::run_cnoidal,
    },
    ValidationCase {
        name: "sloshing-tank",
        file: "sloshing-tank",
        description: "first sloshing mode: frequency vs linear theory, decay vs 2 nu k^2",
        coarsen: COARSEN,
        default: true,
        reusable: true,
        coarse_cost_s: 60.0,
        run: sloshing::run_case,
    },
    ValidationCase {
        name: "oil-beach",
        file: "oil-beach-no-boom",
        description:
            "the boom study: oil past x = 12.5 m with no boom and booms at 0, -30, +30 deg",
        coarsen: 2.0,
        default: true,
        reusable: false,
        coarse_cost_s: 262.0,
        run: oil_beach::run_case,
    },
    ValidationCase {
        name: "boom-towing",
        file: "boom-towing",
        description:
            "a boom towed against an oil slick: the escaped share (--full: U = 0.1-0.6 m/s)",
        coarsen: 2.5,
        default: true,
        reusable: false,
        coarse_cost_s: 97.0,
        run: towing::run_case,
    },
];

/// What a case's runner gets.
pub struct Ctx {
    /// The case, at the resolution to run.
    pub case: Case,
    /// Coarse (CI) or full resolution.
    pub full: bool,
    /// Threads.
    pub threads: Option<usize>,
    /// `target/validation/<case>/`
    pub dir: PathBuf,
    /// The coarsening factor of this case (1 with `--full`).
    pub coarsen: f64,
    /// The project root.
    pub root: PathBuf,
    /// `--reuse DIR`: the output folder of a finished run of this case, read back instead of
    /// running it (only for [`ValidationCase::reusable`] cases).
    pub reuse: Option<PathBuf>,
    /// The `--set` overrides applied to the case file (the snapshot is not compared when any).
    pub sets: Vec<String>,
}

impl Ctx {
    /// Runs `case` into `dir/run`, or with `--reuse` reads back the finished run named there
    /// (which must be a run of a case of the same name).
    pub fn run_or_reuse(&self, case: &Case) -> Result<RunReport> {
        if let Some(dir) = &self.reuse {
            let report = RunReport::read(dir)?;
            if report.summary.case != case.name {
                anyhow::bail!(
                    "{} holds a run of `{}`, not of `{}`",
                    dir.display(),
                    report.summary.case,
                    case.name
                );
            }
            eprintln!(
                "  reusing the run in {} (to t = {} s)",
                dir.display(),
                report.summary.simulated_time_s
            );
            return Ok(report);
        }
        self.run_in(case, "run", &mut |_| {})
    }

    /// Runs `case` into `dir/<sub>` at the requested threads, `sample` called at every
    /// sample.
    pub fn run_in(
        &self,
        case: &Case,
        sub: &str,
        sample: &mut (dyn FnMut(&Sample) + Send),
    ) -> Result<RunReport> {
        run_into(case, &self.dir.join(sub), self.threads, sample)
    }

    /// The requested threads, or all cores.
    pub fn threads_or_cores(&self) -> usize {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        self.threads.unwrap_or(cores).max(1)
    }

    /// The rows of a reference data file under cases/reference/.
    pub fn read_reference(&self, file: &str) -> Result<Vec<Vec<f64>>> {
        let path = self.reference(file);
        let (_, rows) = sph_sim::output::csv::read_csv(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        Ok(rows)
    }

    /// Path of a reference data file under cases/reference/.
    pub fn reference(&self, file: &str) -> PathBuf {
        self.root.join("cases").join("reference").join(file)
    }
}

/// The workspace root (xtask's parent).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

/// Runs `case` into `dir` on `threads` (default: all cores), `sample` called at every sample.
pub fn run_into(
    case: &Case,
    dir: &Path,
    threads: Option<usize>,
    sample: &mut (dyn FnMut(&Sample) + Send),
) -> Result<RunReport> {
    for w in case.lattice_warnings() {
        eprintln!("warning: {}: {w}", case.name);
    }
    let mut opts = RunOptions::new(dir);
    opts.threads = threads;
    Ok(run_case(case, &opts, sample)?)
}

/// `case` with the `FIELD=VALUE` overrides `sets` applied, as `sph run --set`.
pub fn with_sets(case: &Case, sets: &[String]) -> Result<Case> {
    apply_overrides(case, sets).map_err(|e| anyhow::anyhow!("{e}"))
}

/// Loads `cases/<name>.ron`, its spacing multiplied by `coarsen` unless `full`. (The plume's
/// coarse spacing, 3 × 0.05 m, leaves its 10 m tank 66.67 spacings wide: docs/validation.md,
/// "The pressure gradient's form", says what that costs and what the fitting spacing gives.)
pub fn load(name: &str, full: bool, coarsen: f64) -> Result<Case> {
    let path = root().join("cases").join(format!("{name}.ron"));
    let case = load_case(&path, &[]).map_err(|e| anyhow::anyhow!("{e}"))?;
    if full {
        return Ok(case);
    }
    let dx = case.fluid.dx * coarsen;
    with_sets(&case, &[format!("fluid.dx={dx}")])
}

/// What `cargo xtask validate` was asked to do.
#[derive(Clone, Debug, Default)]
pub struct Request {
    /// The cases to run (all of the default set if empty).
    pub names: Vec<String>,
    /// At the case files' resolution.
    pub full: bool,
    /// Threads (default: all cores).
    pub threads: Option<usize>,
    /// Cases run side by side, each on one thread unless `threads` says otherwise (default:
    /// the cores, at most 2, when `threads` is not given; else 1).
    pub jobs: Option<usize>,
    /// `FIELD=VALUE` overrides applied to each case after its coarsening, as `sph run --set`.
    pub sets: Vec<String>,
    /// The output folder of a finished run to analyse instead of running (one reusable case).
    pub reuse: Option<PathBuf>,
    /// The scheme to run each case with (default: the case file's); a scheme other than
    /// `Paper2018` has its own snapshots and its own folder `target/validation/<case>-<scheme>/`.
    pub scheme: Option<Scheme>,
}

/// Refuses a request that names an unknown case, or `--reuse` without exactly one reusable
/// case.
fn check_request(req: &Request) -> Result<()> {
    let names = &req.names;
    if let Some(dir) = &req.reuse {
        let reusable: Vec<&str> = CASES
            .iter()
            .filter(|c| c.reusable)
            .map(|c| c.name)
            .collect();
        if names.len() != 1 || !reusable.contains(&names[0].as_str()) {
            anyhow::bail!(
                "--reuse {} needs exactly one of the single-run cases named: {}",
                dir.display(),
                reusable.join(", ")
            );
        }
    }
    for n in names {
        if !CASES.iter().any(|c| c.name == n) {
            anyhow::bail!(
                "unknown validation case `{n}`; known: {}",
                CASES.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
            );
        }
    }
    Ok(())
}

/// Whether `vc` is to run: named, or in the default set when none is named.
fn selected(vc: &ValidationCase, names: &[String]) -> bool {
    if names.is_empty() && !vc.default {
        eprintln!(
            "skip {} (not in the default set: run `cargo xtask validate {}`)",
            vc.name, vc.name
        );
        return false;
    }
    names.is_empty() || names.iter().any(|n| n == vc.name)
}

/// Runs one case and writes its report; returns whether it passed and its summary line.
fn run_one(vc: &ValidationCase, req: &Request, root: &Path) -> Result<(bool, String)> {
    let full = req.full;
    let mut case = with_sets(&load(vc.file, full, vc.coarsen)?, &req.sets)?;
    if let Some(scheme) = req.scheme {
        case.scheme = scheme;
    }
    let folder = format!("{}{}", vc.name, report::scheme_suffix(case.scheme));
    let dir = root.join("target").join("validation").join(folder);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    eprintln!(
        "validate {} ({}, dx = {} m, scheme {:?})",
        vc.name,
        if full { "full" } else { "coarse" },
        case.fluid.dx,
        case.scheme
    );
    let t0 = Instant::now();
    let ctx = Ctx {
        case,
        full,
        threads: req.threads,
        dir: dir.clone(),
        coarsen: if full { 1.0 } else { vc.coarsen },
        root: root.to_path_buf(),
        reuse: req.reuse.clone(),
        sets: req.sets.clone(),
    };
    let mut outcome = (vc.run)(&ctx).with_context(|| format!("validation case {}", vc.name))?;
    let wall = t0.elapsed().as_secs_f64();
    let leaks = leaks(ctx.reuse.as_ref().unwrap_or(&dir.join("run")), &dir);
    for l in &leaks {
        eprintln!("  [note] {l}");
        outcome.notes.push(l.clone());
    }
    let ok = report::finish(vc.name, &ctx, &outcome, wall)?;
    // one run in run/, or several in sub-folders of the case's folder
    let pvd = ctx
        .reuse
        .as_ref()
        .unwrap_or(&dir.join("run"))
        .join("particles.pvd");
    let paraview = if pvd.exists() {
        pvd.display().to_string()
    } else {
        format!("{}/*/particles.pvd", dir.display())
    };
    let line = format!(
        "{:<14} {}  ({:.0} s)  report: {}  ParaView: {paraview}{}",
        vc.name,
        if ok { "PASS" } else { "FAIL" },
        wall,
        dir.join("report.md").display(),
        if leaks.is_empty() {
            String::new()
        } else {
            format!("  [fluid left the walls or was excluded: {}]", leaks.len())
        }
    );
    Ok((ok, line))
}

/// What the runs of a case say of fluid outside the walls' box (`fluid_outside` of
/// `diagnostics.csv`) and of fluid excluded (its `excluded`, [`sph_sim::exclusion`]): one
/// sentence per run that had any, for the report and the summary line. A run is `run` or, for
/// a case of several runs, each sub-folder of `dir`.
fn leaks(run: &Path, dir: &Path) -> Vec<String> {
    let mut runs = vec![run.to_path_buf()];
    if !run.join("diagnostics.csv").is_file() {
        runs = std::fs::read_dir(dir)
            .map(|d| {
                let mut v: Vec<PathBuf> = d
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.join("diagnostics.csv").is_file())
                    .collect();
                v.sort();
                v
            })
            .unwrap_or_default();
    }
    let mut out = Vec::new();
    for r in runs {
        let Ok(table) = sph_sim::output::CsvTable::read(&r.join("diagnostics.csv")) else {
            continue;
        };
        let Some(t) = table.column("t") else {
            continue;
        };
        let name = r.file_name().and_then(|s| s.to_str()).unwrap_or("run");
        // the fluid as built: what is left plus what was excluded; read field by field, so
        // that the note is given for a summary of any version (or a partial one)
        let summary = std::fs::read_to_string(r.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok());
        let fluid = summary.as_ref().and_then(|v| {
            Some(
                v["fluid_particles"].as_f64()? + v["excluded"]["particles"].as_f64().unwrap_or(0.0),
            )
        });
        let share = |n: f64| {
            fluid.map_or(String::new(), |f| {
                format!(" ({:.2} % of the fluid)", 100.0 * n / f)
            })
        };
        for (column, what) in [
            ("fluid_outside", "fluid particles left the walls' box"),
            ("excluded", "fluid particles were excluded"),
        ] {
            let Some(n) = table.column(column) else {
                continue;
            };
            let Some(first) = n.iter().position(|&v| v > 0.0) else {
                continue;
            };
            let most = n.iter().cloned().fold(0.0, f64::max);
            out.push(format!(
                "{name}: {what}: first at t = {:.2} s, at most {most}{}, {} at the end \
                 (diagnostics.csv, `{column}`)",
                t[first],
                share(most),
                n.last().copied().unwrap_or(0.0)
            ));
        }
    }
    out
}

/// The cases that `cargo xtask validate` with no case named and no `--scheme` (what CI runs)
/// also runs with the `DeltaPlusSph` scheme, after the whole set with the case files' scheme:
/// the two schemes side by side at a CI cost of a few minutes. `--scheme DeltaPlusSph` runs
/// every case with it.
pub const BOTH_SCHEMES: &[&str] = &["dam-break", "laplace-droplet", "hysing-bubble"];

/// The cost of a run with the `DeltaPlusSph` scheme over the paper's (per particle-step,
/// `cargo xtask bench`: docs/performance.md).
const DELTA_PLUS_COST: f64 = 2.0;

/// The order in which the tasks start: the longest first (by [`ValidationCase::coarse_cost_s`],
/// times [`DELTA_PLUS_COST`] for a second-scheme run, times coarsen³ at full resolution: the
/// particles grow as 1/dx² and the steps as 1/dx), so that two workers finish together.
fn longest_first(tasks: &[(&ValidationCase, Request, &str)], full: bool) -> Vec<usize> {
    let cost = |(vc, r, _): &(&ValidationCase, Request, &str)| {
        let scheme = if r.scheme == Some(Scheme::DeltaPlusSph) {
            DELTA_PLUS_COST
        } else {
            1.0
        };
        let size = if full { vc.coarsen.powi(3) } else { 1.0 };
        vc.coarse_cost_s * scheme * size
    };
    let mut order: Vec<usize> = (0..tasks.len()).collect();
    order.sort_by(|&a, &b| cost(&tasks[b]).total_cmp(&cost(&tasks[a])));
    order
}

/// Where a worker leaves one case's result (pass, summary line).
type Slot = std::sync::Mutex<Option<Result<(bool, String)>>>;

/// Runs the requested cases. Returns whether every check passed.
///
/// With `jobs` > 1 the cases run side by side, each on `threads` (default 1), the longest
/// first ([`longest_first`]), so that the cores stay busy; the results do not depend on the
/// thread count, and the summary lines are printed in the list's order.
pub fn run(req: &Request) -> Result<bool> {
    check_request(req)?;
    let root = root();
    let mut tasks: Vec<(&ValidationCase, Request, &str)> = CASES
        .iter()
        .filter(|vc| selected(vc, &req.names))
        .map(|vc| (vc, req.clone(), ""))
        .collect();
    if req.names.is_empty() && req.scheme.is_none() {
        let second = Request {
            scheme: Some(Scheme::DeltaPlusSph),
            ..req.clone()
        };
        for vc in CASES.iter().filter(|vc| BOTH_SCHEMES.contains(&vc.name)) {
            tasks.push((vc, second.clone(), "  [DeltaPlusSph]"));
        }
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = req
        .jobs
        .unwrap_or(if req.threads.is_none() {
            cores.min(2)
        } else {
            1
        })
        .clamp(1, tasks.len().max(1));
    if jobs > 1 {
        for t in &mut tasks {
            t.1.threads = Some(req.threads.unwrap_or(1));
        }
    }
    let order = longest_first(&tasks, req.full);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<Slot> = tasks.iter().map(|_| Slot::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&i) = order.get(k) else {
                    break;
                };
                let (vc, r, _) = &tasks[i];
                let out = run_one(vc, r, &root);
                *results[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(out);
            });
        }
    });
    let mut all_ok = true;
    let mut lines = Vec::new();
    for ((_, _, tag), res) in tasks.iter().zip(results) {
        let res = res.into_inner().unwrap_or_else(|e| e.into_inner());
        let (ok, line) = res.expect("every task ran")?;
        all_ok &= ok;
        lines.push(format!("{line}{tag}"));
    }
    println!();
    for l in &lines {
        println!("{l}");
    }
    Ok(all_ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cases_run_with_both_schemes_exist_and_run_by_default() {
        for name in BOTH_SCHEMES {
            let vc = CASES.iter().find(|c| c.name == *name);
            assert!(vc.is_some_and(|c| c.default), "{name}");
        }
    }

    #[test]
    fn the_longest_runs_start_first() {
        let req = Request::default();
        let second = Request {
            scheme: Some(Scheme::DeltaPlusSph),
            ..Default::default()
        };
        let case = |name: &str| CASES.iter().find(|c| c.name == name).unwrap();
        let tasks = vec![
            (case("dam-break"), req.clone(), ""),
            (case("regular-waves-flume"), req.clone(), ""),
            (case("hysing-bubble"), req.clone(), ""),
            (case("hysing-bubble"), second, ""),
        ];
        assert_eq!(longest_first(&tasks, false), vec![1, 3, 2, 0]);
        for vc in CASES {
            assert!(vc.coarse_cost_s > 0.0, "{}", vc.name);
        }
    }

    #[test]
    fn fluid_that_left_the_walls_is_reported() {
        let dir = std::env::temp_dir().join(format!("boomsph-leaks-{}", std::process::id()));
        let run = dir.join("run");
        std::fs::create_dir_all(&run).unwrap();
        let write = |rows: &str| {
            std::fs::write(
                run.join("diagnostics.csv"),
                format!("t,fluid_outside\n{rows}"),
            )
            .unwrap()
        };
        std::fs::write(run.join("summary.json"), r#"{"fluid_particles": 800}"#).unwrap();
        write("0,0\n1,0\n");
        assert!(leaks(&run, &dir).is_empty());
        write("0,0\n1.5,4\n2,2\n");
        let l = leaks(&run, &dir);
        assert_eq!(l.len(), 1, "{l:?}");
        assert!(
            l[0].contains("t = 1.50 s")
                && l[0].contains("at most 4 (0.50 %")
                && l[0].contains("2 at the end"),
            "{l:?}"
        );
        // excluded particles: their share of the fluid built (those in the run and those out)
        std::fs::write(
            run.join("summary.json"),
            r#"{"fluid_particles": 790, "excluded": {"particles": 10}}"#,
        )
        .unwrap();
        std::fs::write(
            run.join("diagnostics.csv"),
            "t,fluid_outside,excluded\n0,0,0\n1,0,3\n2,0,10\n",
        )
        .unwrap();
        let l = leaks(&run, &dir);
        assert_eq!(l.len(), 1, "{l:?}");
        assert!(
            l[0].contains("were excluded: first at t = 1.00 s, at most 10 (1.25 %")
                && l[0].contains("`excluded`"),
            "{l:?}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn reuse_needs_one_single_run_case() {
        for names in [vec![], vec!["hydrostatic".to_string()]] {
            let req = Request {
                names,
                reuse: Some(PathBuf::from("nowhere")),
                ..Default::default()
            };
            let err = run(&req).unwrap_err().to_string();
            assert!(
                err.contains("regular-waves-flume") && err.contains("cnoidal-beach-1in35"),
                "{err}"
            );
        }
    }

    #[test]
    fn reuse_of_a_folder_without_a_finished_run_is_refused() {
        let req = Request {
            names: vec!["regular-waves-flume".to_string()],
            reuse: Some(std::env::temp_dir().join("boomsph-no-such-run")),
            ..Default::default()
        };
        let err = format!("{:#}", run(&req).unwrap_err());
        assert!(err.contains("summary.json"), "{err}");
    }
}
