//! The README's test command builds the workspace once: `cargo test --workspace` (which
//! turns on the features the dev-dependencies ask for), then the tests' `cargo build -p
//! sph-cli --bin sph` and `cargo xtask` (`cargo run -p xtask`), which see no dev-dependencies.
//! If a dependency has other features in the latter two, Cargo compiles it and everything
//! above it again: the solver's stack twice more, about 160 s each on the CI machine. The
//! feature pins in `crates/sph-cli/Cargo.toml` prevent that; this test says which pin is
//! missing when a new dependency brings a new difference.

use boomsph_tests::workspace_root;
use std::collections::BTreeMap;
use std::process::Command;

/// `cargo tree ARGS` as package → its enabled features.
fn features(args: &[&str]) -> BTreeMap<String, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| env!("CARGO").into());
    let out = Command::new(cargo)
        .arg("tree")
        .arg("--manifest-path")
        .arg(workspace_root().join("Cargo.toml"))
        .args(args)
        .args(["--prefix", "none", "--format", "{p} [{f}]"])
        .output()
        .expect("running cargo tree");
    assert!(
        out.status.success(),
        "cargo tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| {
            let l = l.trim_end_matches(" (*)");
            let (pkg, feats) = l.split_once(" [")?;
            Some((pkg.to_string(), feats.trim_end_matches(']').to_string()))
        })
        .collect()
}

#[test]
fn the_sph_and_xtask_builds_reuse_the_test_build() {
    let all = features(&["--workspace", "--edges", "normal,build,dev"]);
    assert!(
        all.keys().any(|p| p.starts_with("sph-sim ")),
        "cargo tree listed no sph-sim: {all:?}"
    );
    let mut differ = Vec::new();
    for pkg in ["sph-cli", "xtask"] {
        for (name, feats) in features(&["--package", pkg, "--edges", "normal,build"]) {
            if let Some(in_tests) = all.get(&name) {
                if *in_tests != feats {
                    differ.push(format!(
                        "{name}: [{feats}] for `-p {pkg}`, [{in_tests}] in the test build"
                    ));
                }
            }
        }
    }
    assert!(
        differ.is_empty(),
        "pin these features in crates/sph-cli/Cargo.toml:\n{}",
        differ.join("\n")
    );
}
