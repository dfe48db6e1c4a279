//! The layering of docs/architecture.md, checked on the sources: a crate depends only on the
//! crates below it, and inside `sph-sim` and `sph-cli` a module uses only the modules below
//! it (comments and doc links aside).

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The crates, bottom first.
const CRATES: [&str; 7] = [
    "sph-kernels",
    "sph-neighbours",
    "sph-physics",
    "sph-boundaries",
    "sph-case",
    "sph-sim",
    "sph-cli",
];

/// The modules of `sph-sim`, by level (a module may use those of lower levels).
const SIM_LEVELS: [&[&str]; 6] = [
    &["error", "output", "progress"],
    &["build", "probes", "phase_diagnostics"],
    &["gauges", "exclusion", "noise"],
    &["recorders"],
    &["checkpoint", "report"],
    &["run"],
];

/// The modules of `sph-cli`, by level.
const CLI_LEVELS: [&[&str]; 3] = [
    &["jobs", "progress", "plot", "check", "limits", "integrator"],
    &["render", "sweep"],
    &["study"],
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ sits in the workspace")
        .to_path_buf()
}

/// The boomsph crates named in the `[dependencies]` table of a Cargo.toml.
fn normal_dependencies(manifest: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_deps = false;
    for line in manifest.lines() {
        let l = line.trim();
        if l.starts_with('[') {
            in_deps = l == "[dependencies]";
            continue;
        }
        if in_deps {
            if let Some(name) = l.split(['.', ' ', '=']).next() {
                if name.starts_with("sph-") {
                    out.push(name.to_string());
                }
            }
        }
    }
    out
}

#[test]
fn crates_depend_only_downwards() {
    for (level, krate) in CRATES.iter().enumerate() {
        let path = root().join("crates").join(krate).join("Cargo.toml");
        let manifest = fs::read_to_string(&path).unwrap();
        for dep in normal_dependencies(&manifest) {
            let dl = CRATES
                .iter()
                .position(|c| *c == dep)
                .unwrap_or_else(|| panic!("{krate} depends on unknown crate {dep}"));
            assert!(
                dl < level,
                "{krate} depends on {dep}, which is not below it"
            );
        }
    }
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The top-level module a source file belongs to (`None` for lib.rs and main.rs).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_string_lossy();
    let name = first.trim_end_matches(".rs").to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// The crate modules a file names in code: `crate::m`, and `super::m` in a top-level file.
fn uses(text: &str, top_level: bool) -> Vec<String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        for prefix in ["crate::", "super::"] {
            if prefix == "super::" && !top_level {
                continue;
            }
            let mut rest = code;
            while let Some(k) = rest.find(prefix) {
                rest = &rest[k + prefix.len()..];
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() && name.chars().next().is_some_and(|c| c.is_lowercase()) {
                    out.push(name);
                }
            }
        }
    }
    out
}

fn check_modules(krate: &str, levels: &[&[&str]]) {
    let level: BTreeMap<&str, usize> = levels
        .iter()
        .enumerate()
        .flat_map(|(k, ms)| ms.iter().map(move |m| (*m, k)))
        .collect();
    let src = root().join("crates").join(krate).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut checked = 0;
    for file in files {
        let Some(module) = module_of(&src, &file) else {
            continue;
        };
        let Some(&own) = level.get(module.as_str()) else {
            panic!("{krate}: module `{module}` has no level in the layering table");
        };
        let top_level = file.parent() == Some(src.as_path());
        let text = fs::read_to_string(&file).unwrap();
        for used in uses(&text, top_level) {
            if used == module || used == "tests" {
                continue;
            }
            let Some(&other) = level.get(used.as_str()) else {
                continue; // a macro or item path, not a module
            };
            assert!(
                other < own,
                "{krate}: {} (`{module}`, level {own}) uses `{used}` (level {other}), which is not below it",
                file.display()
            );
            checked += 1;
        }
    }
    assert!(
        checked > 0,
        "{krate}: no module use found (the scan is broken)"
    );
}

#[test]
fn sph_sim_modules_use_only_lower_modules() {
    check_modules("sph-sim", &SIM_LEVELS);
}

#[test]
fn sph_cli_modules_use_only_lower_modules() {
    check_modules("sph-cli", &CLI_LEVELS);
}

#[test]
fn the_scan_sees_a_use_and_skips_comments() {
    let text =
        "use crate::gauges::X;\n// crate::run is only named here\nlet a = super::probes::f();";
    assert_eq!(uses(text, true), vec!["gauges", "probes"]);
    assert_eq!(uses(text, false), vec!["gauges"]);
    assert_eq!(
        normal_dependencies(
            "[dependencies]\nsph-case.workspace = true\n[dev-dependencies]\nsph-cli = 1"
        ),
        vec!["sph-case"]
    );
}
