//! A generated corpus of malformed case files and `--set` lines: every one must make
//! `sph check` (and a sample, `sph run`) stop cleanly within a timeout and under a memory
//! bound, exit 2 with the file (or the `--set` item) and the field named when it refuses, and
//! never panic. Values that are never valid (NaN, ±inf, the known bad inputs of issue 15)
//! must be refused.

use boomsph_tests::{case_path, sph_bin, Scratch};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use boomsph_tests::TINY_CASE as BASE;

/// A process is killed after this long and counted as a hang.
const TIMEOUT: Duration = Duration::from_secs(20);

/// The address space each `sph` may use (KiB): a case that tries to allocate more fails.
const MEMORY_KIB: u64 = 4 << 20;

/// What one input must do.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Expect {
    /// Be refused (exit 2).
    Refused,
    /// Exit 0 or be refused; never panic or hang.
    Either,
}

/// One input: a case file (written into the scratch folder) and `--set` items.
struct Input {
    name: String,
    /// The case file's bytes, or `None` to use `case`.
    bytes: Option<Vec<u8>>,
    /// A shipped case (when `bytes` is `None`).
    case: PathBuf,
    sets: Vec<String>,
    expect: Expect,
}

/// How one run ended.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Outcome {
    /// Exit 2, the file (or `--set` item) and the field (or a line and column) named.
    Clear,
    /// Exit 0: the input is a valid case.
    Accepted,
    /// Exit 2 without the file or the field named.
    Vague(String),
    /// A panic, a signal or another exit status.
    Crash(String),
    /// Killed after [`TIMEOUT`].
    Hang,
}

/// The byte ranges of the numbers written in `src` (outside strings and comments).
fn numbers(src: &str) -> Vec<std::ops::Range<usize>> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += 1;
                }
                i += 1;
            }
            c if c.is_ascii_digit()
                || (c == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) =>
            {
                let start = i;
                i += 1;
                while i < b.len()
                    && (b[i].is_ascii_digit()
                        || b[i] == b'.'
                        || b[i] == b'e'
                        || (b[i] == b'-' && b[i - 1] == b'e'))
                {
                    i += 1;
                }
                out.push(start..i);
            }
            c if c.is_ascii_alphabetic() || c == b'_' => {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
            }
            _ => i += 1,
        }
    }
    out
}

fn file_input(name: String, src: impl Into<Vec<u8>>, expect: Expect) -> Input {
    Input {
        name,
        bytes: Some(src.into()),
        case: PathBuf::new(),
        sets: Vec::new(),
        expect,
    }
}

fn set_input(case: &str, sets: &[&str], expect: Expect) -> Input {
    Input {
        name: format!("{case} --set {}", sets.join(" --set ")),
        bytes: None,
        case: case_path(case),
        sets: sets.iter().map(|s| s.to_string()).collect(),
        expect,
    }
}

/// The corpus.
fn corpus() -> Vec<Input> {
    let mut v = Vec::new();
    // every number of BASE replaced by a non-finite, negative, zero or huge value
    for (k, r) in numbers(BASE).into_iter().enumerate() {
        for (tag, value, expect) in [
            ("nan", "NaN", Expect::Refused),
            ("inf", "inf", Expect::Refused),
            ("-inf", "-inf", Expect::Refused),
            ("negative", "-1.0", Expect::Either),
            ("zero", "0.0", Expect::Either),
            ("huge", "1e300", Expect::Either),
        ] {
            let src = format!("{}{value}{}", &BASE[..r.start], &BASE[r.end..]);
            v.push(file_input(format!("number{k}-{tag}"), src, expect));
        }
        // a number where a string or a list is expected is a type error
        let src = format!("{}\"x\"{}", &BASE[..r.start], &BASE[r.end..]);
        v.push(file_input(
            format!("number{k}-string"),
            src,
            Expect::Refused,
        ));
    }
    // truncations
    for k in 1..=12 {
        let at = BASE.len() * k / 13;
        v.push(file_input(
            format!("truncated-at-{at}"),
            &BASE.as_bytes()[..at],
            Expect::Refused,
        ));
    }
    // type errors and unknown names
    for (name, from, to) in [
        ("kernel-number", "kernel: WendlandC2", "kernel: 3"),
        ("kernel-unknown", "kernel: WendlandC2", "kernel: Gaussian"),
        (
            "phases-not-a-list",
            "phases: [(name: \"water\", rho0: 1000.0, mu: 1.0e-3)]",
            "phases: 7",
        ),
        ("name-number", "name: \"tiny\"", "name: 12"),
        ("gravity-one", "gravity: (0.0, -9.81)", "gravity: (0.0)"),
        (
            "gravity-three",
            "gravity: (0.0, -9.81)",
            "gravity: (0.0, -9.81, 1.0)",
        ),
        (
            "walls-empty",
            "walls: [Tank(x0: 0.0, z0: 0.0, width: 0.3, height: 0.2)]",
            "walls: []",
        ),
        (
            "blocks-empty",
            "Rectangle(phase: \"water\", x0: 0.0, z0: 0.0, x1: 0.1, z1: 0.1),",
            "",
        ),
        ("unclosed-string", "name: \"tiny\"", "name: \"tiny"),
        (
            "stray-bracket",
            "time: (end: 0.01, cfl: 0.2),",
            "time: (end: 0.01, cfl: 0.2)),",
        ),
        (
            "layers-zero",
            "walls: [Tank",
            "layers: Some(0), walls: [Tank",
        ),
        (
            "layers-huge",
            "walls: [Tank",
            "layers: Some(100000), walls: [Tank",
        ),
        ("h-factor-tiny", "dx: 0.01,", "dx: 0.01, h_factor: 1e-6,"),
        ("h-factor-huge", "dx: 0.01,", "dx: 0.01, h_factor: 1e6,"),
        (
            "c0-tiny",
            "coefficient: 10.0, depth: Some(0.1)",
            "c0: Some(1e-6)",
        ),
        (
            "sigma-one-phase",
            "alpha: 0.02),",
            "alpha: 0.02), surface_tension: Some(1e30),",
        ),
        ("block-thinner-than-dx", "z1: 0.1)", "z1: 0.004)"),
        (
            "polygon-collinear",
            "Rectangle(phase: \"water\", x0: 0.0, z0: 0.0, x1: 0.1, z1: 0.1)",
            "Polygon(phase: \"water\", points: [(0.0, 0.0), (0.05, 0.05), (0.1, 0.1)])",
        ),
        (
            "polygon-bowtie",
            "Rectangle(phase: \"water\", x0: 0.0, z0: 0.0, x1: 0.1, z1: 0.1)",
            "Polygon(phase: \"water\", points: [(0.0, 0.0), (0.1, 0.1), (0.1, 0.0), (0.0, 0.1)])",
        ),
        (
            "u32-negative",
            "walls: [Tank",
            "layers: Some(-3), walls: [Tank",
        ),
        (
            "u32-overflow",
            "walls: [Tank",
            "layers: Some(99999999999), walls: [Tank",
        ),
    ] {
        assert_eq!(BASE.matches(from).count(), 1, "{name}: `{from}` not unique");
        v.push(file_input(
            format!("type-{name}"),
            BASE.replacen(from, to, 1),
            Expect::Refused,
        ));
    }
    // nesting bombs, bytes that are not UTF-8, empty files
    v.push(file_input(
        "nest-bare".into(),
        "[".repeat(30_000),
        Expect::Refused,
    ));
    v.push(file_input(
        "nest-in-field".into(),
        BASE.replacen("probes: [", &format!("probes: {}", "[".repeat(30_000)), 1),
        Expect::Refused,
    ));
    v.push(file_input(
        "nest-closed".into(),
        BASE.replacen(
            "probes: [(name: \"bed\", x: 0.05, z: 0.01)]",
            &format!("probes: {}{}", "[".repeat(5000), "]".repeat(5000)),
            1,
        ),
        Expect::Refused,
    ));
    let mut bytes = BASE.as_bytes().to_vec();
    bytes.splice(60..60, [0xff, 0xfe, 0x80]);
    v.push(file_input("not-utf8".into(), bytes, Expect::Refused));
    v.push(file_input(
        "binary".into(),
        vec![0u8, 159, 146, 150, 7, 255],
        Expect::Refused,
    ));
    v.push(file_input("empty".into(), "", Expect::Refused));
    v.push(file_input(
        "blank".into(),
        "  \n\n// nothing\n",
        Expect::Refused,
    ));
    // the command lines of issue 15
    let refused = Expect::Refused;
    for sets in [
        &["fluid.h_factor=1e-6"][..],
        &["geometry.walls.1=Tank(x0: 1e12, z0: 0, width: 0.1, height: 0.1)"],
        &["fluid.dx=1e-6"],
        &["fluid.h_factor=1e6"],
        &["geometry.layers=Some(100000)"],
        &["gravity=(0, -1e308)"],
        &["output.vtu_interval=Some(1e-12)"],
        &["output.diagnostics_interval=Some(1e-12)"],
        &["fluid.sound_speed=(c0: Some(1e-6))"],
        &["fluid.dx=1.0"],
        &["time.end=1e12"],
        &["time.dt_max=1e-300"],
        &["fluid.dx=[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["],
        &["fluid.dx=NaN"],
        &["gravity=(inf, 0)"],
        &["geometry.walls.1=Polyline(points: [(0.2, 0.0), (0.4, 0.1), (0.4, 0.0), (0.2, 0.1)])"],
        &["geometry.walls.1=Polyline(points: [(0.2, 0.05), (0.4, 0.05), (0.3, 0.05)])"],
        &["exclusion.max_share=1.5"],
        &["exclusion.max_share=NaN"],
        &["time.integrator=Verlet(euler_every: 0)"],
        &["time.integrator=Verlet(euler_every: 100000)"],
        &["time.integrator=Verlet(euler: 3)"],
        &["time.integrator=Verlet"],
        &["time.integrator=Leapfrog"],
        &["time.integrator=DualCriteria(advective_cfl: 0)"],
        &["time.integrator=DualCriteria(advective_cfl: 2.5)"],
        &["time.integrator=DualCriteria(advective_cfl: NaN)"],
        &["time.integrator=DualCriteria(euler_every: 0)"],
        &["time.integrator=DualCriteria(acoustic_cfl: 0.5)"],
    ] {
        v.push(set_input("dam-break.ron", sets, refused));
    }
    v.push(set_input(
        "hysing-bubble.ron",
        &["fluid.surface_tension=Some(1e30)"],
        refused,
    ));
    for motion in [
        "Regular(height: 100, period: 1.2)",
        "Regular(height: 0.05, period: 1e-6)",
        "Regular(stroke: 0.05, period: 1e-6)",
        "Regular(height: 0.05, period: NaN)",
        "Solitary(height: 1.0)",
        "Jonswap(hs: 0.05, tp: 1e-6)",
        "Jonswap(hs: 0.05, tp: 1.2, components: 4000000000)",
        "Cnoidal(height: 0.4, period: 2.0)",
    ] {
        let set = format!("geometry.paddles.0.motion={motion}");
        v.push(set_input("regular-waves-flume.ron", &[&set], refused));
    }
    // every shipped case with a non-finite spacing and end time
    let mut shipped: Vec<_> = std::fs::read_dir(case_path(""))
        .expect("listing cases/")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    shipped.sort();
    for p in &shipped {
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        v.push(set_input(&name, &["fluid.dx=-inf"], refused));
        v.push(set_input(&name, &["time.end=NaN"], refused));
    }
    v
}

/// Runs `sph ARGS` under the memory bound; kills it after [`TIMEOUT`].
fn run(args: &[String]) -> Result<std::process::Output, ()> {
    // sh's $0 is the binary, "$@" the arguments
    let script = format!("ulimit -v {MEMORY_KIB}; exec \"$0\" \"$@\"");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(sph_bin())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawning sh");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("waiting for sph").is_some() {
            return Ok(child.wait_with_output().expect("reading sph's output"));
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// How `sph SUB` of `input` (its file at `path`) ended.
fn outcome(sub: &str, input: &Input, path: &Path, out_dir: &Path) -> Outcome {
    let mut args = vec![sub.to_string(), path.display().to_string()];
    for s in &input.sets {
        args.extend(["--set".to_string(), s.clone()]);
    }
    if sub == "run" {
        args.extend([
            "--quiet".into(),
            "--no-vtu".into(),
            "--out".into(),
            out_dir.display().to_string(),
        ]);
    }
    let Ok(out) = run(&args) else {
        return Outcome::Hang;
    };
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    if stderr.contains("panicked") || stderr.contains("overflow") {
        return Outcome::Crash(stderr);
    }
    match out.status.code() {
        Some(0) => Outcome::Accepted,
        Some(2) => {
            let first = stderr.lines().next().unwrap_or("");
            let origin = if input.sets.is_empty() {
                path.display().to_string()
            } else {
                String::new()
            };
            let named = if input.sets.is_empty() {
                first.starts_with(&origin)
            } else {
                first.starts_with("--set ") || first.starts_with(&path.display().to_string())
            };
            let rest = first.split_once(": ").map_or("", |(_, r)| r);
            let located = first.strip_prefix(&origin).is_some_and(|r| {
                r.starts_with(':') && r[1..].starts_with(|c: char| c.is_ascii_digit())
            });
            if named && (rest.contains("field `") || located) {
                Outcome::Clear
            } else {
                Outcome::Vague(stderr)
            }
        }
        other => Outcome::Crash(format!("exit {other:?}: {stderr}")),
    }
}

#[test]
fn every_malformed_input_stops_cleanly_with_its_field_named() {
    let dir = Scratch::new("corpus");
    let inputs = corpus();
    assert!(inputs.len() >= 100, "only {} inputs", inputs.len());
    let base = dir.join("base.ron");
    std::fs::write(&base, BASE).unwrap();
    let start = Instant::now();
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, &'static str, Outcome)>> = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .clamp(2, 8)
        * 2;
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(input) = inputs.get(k) else { break };
                let path = match &input.bytes {
                    Some(b) => {
                        let p = dir.join(format!("case{k}.ron"));
                        std::fs::write(&p, b).unwrap();
                        p
                    }
                    None => input.case.clone(),
                };
                let o = outcome("check", input, &path, &dir.join(format!("out{k}")));
                let refused = o == Outcome::Clear;
                results.lock().unwrap().push((k, "check", o));
                // a sample through `sph run`: every fifth refused input
                if refused && k.is_multiple_of(5) {
                    let out_dir = dir.join(format!("out{k}"));
                    let o = outcome("run", input, &path, &out_dir);
                    let o = if o == Outcome::Clear && out_dir.exists() {
                        Outcome::Vague(format!("{} was created", out_dir.display()))
                    } else {
                        o
                    };
                    results.lock().unwrap().push((k, "run", o));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| (r.0, r.1));
    let count = |f: &dyn Fn(&Outcome) -> bool| results.iter().filter(|r| f(&r.2)).count();
    let clear = count(&|o| *o == Outcome::Clear);
    let accepted = count(&|o| *o == Outcome::Accepted);
    let vague = count(&|o| matches!(o, Outcome::Vague(_)));
    let crash = count(&|o| matches!(o, Outcome::Crash(_)));
    let hang = count(&|o| *o == Outcome::Hang);
    let wrong: Vec<String> = results
        .iter()
        .filter(|r| r.2 == Outcome::Accepted && inputs[r.0].expect == Expect::Refused)
        .map(|r| format!("`sph {}` accepted {}", r.1, inputs[r.0].name))
        .collect();
    println!(
        "corpus: {} inputs, {} runs in {:.1} s: {clear} clear errors, {accepted} accepted \
         (valid cases), {vague} vague errors, {crash} panics or crashes, {hang} hangs, {} \
         silently accepted though invalid",
        inputs.len(),
        results.len(),
        start.elapsed().as_secs_f64(),
        wrong.len()
    );
    let valid: Vec<&str> = results
        .iter()
        .filter(|r| r.2 == Outcome::Accepted)
        .map(|r| inputs[r.0].name.as_str())
        .collect();
    println!("accepted as valid: {}", valid.join(", "));
    let mut failures: Vec<String> = results
        .iter()
        .filter(|r| !matches!(r.2, Outcome::Clear | Outcome::Accepted))
        .map(|r| format!("`sph {}` of {}: {:?}", r.1, inputs[r.0].name, r.2))
        .collect();
    failures.extend(wrong);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
