//! Shared helpers of boomsph's workspace integration tests (`tests/tests/*.rs`): where the
//! workspace, its cases and the built `sph` binary are, scratch folders, a tiny dam-break
//! case, and byte-for-byte comparison of output folders with readable failure messages.
//!
//! The `sph` binary is the one of the workspace's `sph-cli` package, built on first use with
//! the profile and target folder of the running test executable (`cargo build -p sph-cli
//! --bin sph [--release]`), unless `SPH_BIN` names a binary to use instead.

#![forbid(unsafe_code)]

use sph_case::{load_case, Case, Probe};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The workspace root (the folder of the top-level `Cargo.toml`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests package lives in a folder of the workspace root")
        .to_path_buf()
}

/// `cases/<name>` of the workspace.
pub fn case_path(name: &str) -> PathBuf {
    workspace_root().join("cases").join(name)
}

/// The profile folder of the running test executable, `<target>/<profile>` (the executable
/// is `<target>/<profile>/deps/<name>-<hash>`).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the path of the test executable");
    let deps = exe.parent().expect("the test executable's folder");
    assert_eq!(
        deps.file_name(),
        Some(OsStr::new("deps")),
        "expected the test executable {} in a `deps` folder of a Cargo target folder",
        exe.display()
    );
    deps.parent()
        .expect("the profile folder above `deps`")
        .to_path_buf()
}

/// The Cargo target folder of the running test executable.
pub fn target_dir() -> PathBuf {
    profile_dir()
        .parent()
        .expect("the target folder above the profile folder")
        .to_path_buf()
}

/// The `sph` binary (built once per test process, see the crate docs).
pub fn sph_bin() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        if let Some(bin) = std::env::var_os("SPH_BIN") {
            return PathBuf::from(bin);
        }
        let profile = profile_dir();
        let profile_name = profile
            .file_name()
            .and_then(|n| n.to_str())
            .expect("a profile folder name")
            .to_string();
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| env!("CARGO").into());
        let mut cmd = Command::new(cargo);
        cmd.arg("build")
            .arg("--manifest-path")
            .arg(workspace_root().join("Cargo.toml"))
            .arg("--target-dir")
            .arg(target_dir())
            .args(["-p", "sph-cli", "--bin", "sph", "--quiet"]);
        match profile_name.as_str() {
            "debug" => {}
            "release" => {
                cmd.arg("--release");
            }
            other => {
                cmd.args(["--profile", other]);
            }
        }
        let out = cmd
            .output()
            .unwrap_or_else(|e| panic!("running {cmd:?}: {e}"));
        assert!(
            out.status.success(),
            "{cmd:?} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        let bin = profile.join(format!("sph{}", std::env::consts::EXE_SUFFIX));
        assert!(bin.is_file(), "{} was not built", bin.display());
        bin
    })
}

/// A `Command` for the `sph` binary.
pub fn sph_command() -> Command {
    Command::new(sph_bin())
}

/// Runs `sph ARGS...` to completion and returns its output.
pub fn sph<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut cmd = sph_command();
    cmd.args(args);
    cmd.output()
        .unwrap_or_else(|e| panic!("running {cmd:?}: {e}"))
}

/// stdout and stderr of an `Output`, for assertion messages.
pub fn describe(out: &Output) -> String {
    format!(
        "status {}\n--- stdout\n{}\n--- stderr\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// A fresh, empty folder `<target>/tmp/boomsph-tests/<name>`, removed when dropped unless the
/// thread is panicking (a failed test leaves its files for inspection).
pub struct Scratch {
    path: PathBuf,
}

impl Scratch {
    /// Creates (or empties) the folder; `name` must be unique among the tests.
    pub fn new(name: &str) -> Self {
        let path = target_dir().join("tmp").join("boomsph-tests").join(name);
        if path.exists() {
            std::fs::remove_dir_all(&path)
                .unwrap_or_else(|e| panic!("removing {}: {e}", path.display()));
        }
        std::fs::create_dir_all(&path)
            .unwrap_or_else(|e| panic!("creating {}: {e}", path.display()));
        Scratch { path }
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A path inside the folder.
    pub fn join(&self, p: impl AsRef<Path>) -> PathBuf {
        self.path.join(p)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

/// The `--set` items that make `cases/dam-break.ron` tiny: 406 fluid particles (dx = 4 mm,
/// 1193 in all), 0.03 s (about 600 steps), a diagnostics and probe sample every 1 ms and a
/// VTU frame every 5 ms (31 samples, 7 frames).
pub const TINY_DAM_BREAK: &[&str] = &[
    "fluid.dx=0.004",
    "time.end=0.03",
    "output.diagnostics_interval=0.001",
    "output.vtu_interval=0.005",
];

/// The same items as `--set` command-line arguments.
pub fn tiny_dam_break_args() -> Vec<String> {
    TINY_DAM_BREAK
        .iter()
        .flat_map(|s| ["--set".to_string(), s.to_string()])
        .collect()
}

/// `cases/dam-break.ron` with [`TINY_DAM_BREAK`] and then `extra` applied, validated.
pub fn tiny_dam_break(extra: &[&str]) -> Case {
    let sets: Vec<String> = TINY_DAM_BREAK
        .iter()
        .chain(extra)
        .map(|s| s.to_string())
        .collect();
    let path = case_path("dam-break.ron");
    load_case(&path, &sets).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()))
}

/// A probe in the dam-break's water column (wet throughout a tiny run).
pub fn wet_probe() -> Probe {
    Probe {
        name: "column".into(),
        x: 0.02,
        z: 0.02,
    }
}

/// A probe in the dam-break tank's top right corner, where no water comes during a tiny run:
/// its readings are NaN.
pub fn dry_probe() -> Probe {
    Probe {
        name: "corner".into(),
        x: 0.55,
        z: 0.2,
    }
}

/// Every file under `dir`, as sorted paths relative to `dir` with `/` separators.
pub fn files_under(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        let entries =
            std::fs::read_dir(dir).unwrap_or_else(|e| panic!("listing {}: {e}", dir.display()));
        for entry in entries {
            let path = entry.expect("a folder entry").path();
            if path.is_dir() {
                walk(root, &path, out);
            } else {
                let rel = path.strip_prefix(root).expect("a path under the root");
                let parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                out.push(parts.join("/"));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// The files under `dir` that look like temporary files: a name starting with `.` or
/// containing `.tmp`.
pub fn stray_files(dir: &Path) -> Vec<String> {
    files_under(dir)
        .into_iter()
        .filter(|f| {
            let name = f.rsplit('/').next().unwrap_or(f);
            name.starts_with('.') || name.contains(".tmp")
        })
        .collect()
}

/// The 1-based line and column (in characters) of byte offset `at` in `text`.
pub fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// `None` if the two byte strings are equal, else a description of the lines where they differ
/// (how many, and the first few: whole lines if short, else an excerpt around the first
/// differing byte).
pub fn differences(a: &[u8], b: &[u8]) -> Option<String> {
    if a == b {
        return None;
    }
    let la: Vec<&[u8]> = a.split(|&c| c == b'\n').collect();
    let lb: Vec<&[u8]> = b.split(|&c| c == b'\n').collect();
    let differing: Vec<usize> = (0..la.len().max(lb.len()))
        .filter(|&i| la.get(i) != lb.get(i))
        .collect();
    let mut msg = format!(
        "{} of {} lines differ (lengths {} and {} bytes)",
        differing.len(),
        la.len().max(lb.len()),
        a.len(),
        b.len()
    );
    for &i in differing.iter().take(4) {
        let (x, y) = (
            la.get(i).copied().unwrap_or(b""),
            lb.get(i).copied().unwrap_or(b""),
        );
        if x.len().max(y.len()) <= 300 {
            msg.push_str(&format!(
                "\n  line {}:\n    {}\n    {}",
                i + 1,
                String::from_utf8_lossy(x),
                String::from_utf8_lossy(y)
            ));
        } else {
            let at = x
                .iter()
                .zip(y)
                .position(|(p, q)| p != q)
                .unwrap_or(x.len().min(y.len()));
            let cut = |s: &[u8]| {
                let from = at.saturating_sub(60).min(s.len());
                String::from_utf8_lossy(&s[from..(at + 60).min(s.len())]).into_owned()
            };
            msg.push_str(&format!(
                "\n  line {}, column {}:\n    …{}…\n    …{}…",
                i + 1,
                at + 1,
                cut(x),
                cut(y)
            ));
        }
    }
    Some(msg)
}

/// Compares two run output folders byte for byte: `diagnostics.csv`, `probes.csv`, `energy.csv`,
/// `particles.pvd` and every file in `vtu/` (both folders must hold the same VTU names).
/// Returns one message per difference (empty if identical) and the number of files compared.
pub fn compare_outputs(a: &Path, b: &Path) -> (Vec<String>, usize) {
    let vtus = |d: &Path| -> Vec<String> {
        files_under(d)
            .into_iter()
            .filter(|f| f.starts_with("vtu/") && f.ends_with(".vtu"))
            .collect()
    };
    let (va, vb) = (vtus(a), vtus(b));
    let mut problems = Vec::new();
    if va != vb {
        problems.push(format!(
            "different VTU files: {} has {va:?}, {} has {vb:?}",
            a.display(),
            b.display()
        ));
    }
    let mut names = vec![
        "diagnostics.csv".to_string(),
        "probes.csv".to_string(),
        "excluded.csv".to_string(),
        "energy.csv".to_string(),
        "particles.pvd".to_string(),
    ];
    // the wave outputs, where a case has gauges or moving bodies
    for extra in ["gauges.csv", "bodies.csv", "oil.csv"] {
        let (ia, ib) = (a.join(extra).exists(), b.join(extra).exists());
        if ia != ib {
            problems.push(format!(
                "{extra} is in only one of {} and {}",
                a.display(),
                b.display()
            ));
        } else if ia {
            names.push(extra.to_string());
        }
    }
    names.extend(va.into_iter().filter(|f| vb.contains(f)));
    for name in &names {
        let read = |d: &Path| {
            let p = d.join(name);
            std::fs::read(&p).unwrap_or_else(|e| panic!("reading {}: {e}", p.display()))
        };
        if let Some(diff) = differences(&read(a), &read(b)) {
            problems.push(format!("{name} differs: {diff}"));
        }
    }
    (problems, names.len())
}

/// Panics unless [`compare_outputs`] finds the two folders identical; `what` says what was
/// compared. Returns the number of files compared.
pub fn assert_same_outputs(a: &Path, b: &Path, what: &str) -> usize {
    let (problems, n) = compare_outputs(a, b);
    assert!(
        problems.is_empty(),
        "{what}: {} of {n} output files differ between {} and {}:\n{}",
        problems.len(),
        a.display(),
        b.display(),
        problems.join("\n")
    );
    n
}

/// The bit patterns of the particle state (positions, velocities, density, pressure, ids), to
/// compare two runs sample by sample.
pub fn state_bits(ps: &sph_physics::Particles) -> Vec<u64> {
    let mut v = Vec::with_capacity(7 * ps.len());
    for a in [&ps.x, &ps.z, &ps.vx, &ps.vz, &ps.rho, &ps.p] {
        v.extend(a.iter().map(|x| x.to_bits()));
    }
    v.extend(ps.id.iter().map(|&i| u64::from(i)));
    v
}

/// A small valid case (a water column in a tank), with every field the mutations touch written
/// on its own line.
pub const TINY_CASE: &str = r#"// a small valid case for the CLI tests and the corpus
Case(
    name: "tiny",
    description: "a 0.1 m water column in a 0.3 m tank",
    gravity: (0.0, -9.81),
    fluid: (
        dx: 0.01,
        kernel: WendlandC2,
        phases: [(name: "water", rho0: 1000.0, mu: 1.0e-3)],
        blocks: [
            Rectangle(phase: "water", x0: 0.0, z0: 0.0, x1: 0.1, z1: 0.1),
        ],
        sound_speed: (coefficient: 10.0, depth: Some(0.1)),
        viscosity: (model: Artificial, alpha: 0.02),
    ),
    geometry: (
        walls: [Tank(x0: 0.0, z0: 0.0, width: 0.3, height: 0.2)],
    ),
    time: (end: 0.01, cfl: 0.2),
    output: (
        diagnostics_interval: Some(0.001),
        vtu_interval: Some(0.0025),
        probes: [(name: "bed", x: 0.05, z: 0.01)],
    ),
)
"#;
