//! Whole-process timings of `knit3d` against the floor it is measured by, in one paired run:
//! each comparison runs its two commands in turn (A B A B …, after one warm-up of each), so a
//! machine that speeds up or slows down in the middle moves both, and prints the median of the
//! per-pair ratios, in CPU time (user + system, the steadier figure on a loaded machine) and in
//! wall-clock time. The README's speed table comes from its output.
//!
//! ```sh
//! cargo build --release --bin knit3d --example parse_floor --example speed
//! target/release/examples/speed [RUNS]        # RUNS pairs per comparison, default 7
//! ```
//!
//! The models are the shared ones (`KNIT3D_MODELS`, else `../shared/models`); the floor is
//! `examples/parse_floor.rs` (`tobj` parsing the same OBJ, and `image` decoding the same PNG).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// One finished run: CPU seconds (user + system) and wall-clock seconds.
#[derive(Clone, Copy)]
struct Run {
    cpu: f64,
    wall: f64,
}

/// CPU seconds used so far by every child this process has waited for.
fn children_cpu() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
    t(usage.ru_utime) + t(usage.ru_stime)
}

fn run(args: &[String]) -> Run {
    let before = children_cpu();
    let clock = Instant::now();
    let status = Command::new(&args[0])
        .args(&args[1..])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", args[0]));
    let wall = clock.elapsed().as_secs_f64();
    assert!(status.success(), "{} failed: {status}", args.join(" "));
    Run {
        cpu: children_cpu() - before,
        wall,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Runs `a` and `b` in turn `runs` times and prints one table row: medians of each and of the
/// pair-by-pair ratio a / b.
fn pair(label: &str, a: &[String], b: &[String], runs: usize, before_each: &dyn Fn()) -> f64 {
    before_each();
    run(a);
    run(b);
    let mut pairs = Vec::new();
    for _ in 0..runs {
        before_each();
        let ra = run(a);
        let rb = run(b);
        pairs.push((ra, rb));
    }
    let cpu_ratio = median(pairs.iter().map(|(a, b)| a.cpu / b.cpu.max(1e-6)).collect());
    let wall_ratio = median(pairs.iter().map(|(a, b)| a.wall / b.wall).collect());
    let ms = |f: fn(&Run) -> f64, side: usize| {
        1000.0
            * median(
                pairs
                    .iter()
                    .map(|p| f(if side == 0 { &p.0 } else { &p.1 }))
                    .collect(),
            )
    };
    println!(
        "| {label} | {:.0} | {:.0} | {:.0} | {:.0} | **{cpu_ratio:.2}** | {wall_ratio:.2} |",
        ms(|r| r.cpu, 0),
        ms(|r| r.cpu, 1),
        ms(|r| r.wall, 0),
        ms(|r| r.wall, 1),
    );
    cpu_ratio
}

fn strings(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Vec<String> {
    args.iter()
        .map(|a| a.as_ref().to_string_lossy().into_owned())
        .collect()
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".into());
    format!("{cpu}, {cores} cores, load average {load} when it started")
}

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(7);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = root.join("target/release");
    let knit3d = bin.join("knit3d");
    let floor = bin.join("examples/parse_floor");
    for exe in [&knit3d, &floor] {
        assert!(
            exe.exists(),
            "{} is missing: cargo build --release --bin knit3d --example parse_floor --example speed",
            exe.display()
        );
    }
    let models = std::env::var_os("KNIT3D_MODELS")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("../shared/models"));
    let spot = models.join("spot/spot.obj");
    let spot_textured = models.join("spot/spot_textured.obj");
    let texture = models.join("spot/spot_texture.png");
    let bunny = models.join("stanford-bunny/stanford-bunny.obj");
    let fixtures = root.join("tests/fixtures");
    let spot_seams = fixtures.join("spot.seams.ron");
    let bunny_seams = fixtures.join("bunny.seams.ron");
    let tmp = std::env::temp_dir().join(format!("knit3d-speed-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("a temporary directory");
    let out = |name: &str| tmp.join(name);

    let generate = |model: &Path, seams: &Path, project: &Path, big: bool| {
        let mut args = strings(&[&knit3d, &"generate", &model, &"--seams", &seams, &"-o"]);
        args.push(project.display().to_string());
        if big {
            args.extend(
                [
                    "--size-mm",
                    "500",
                    "--stitch-width-mm",
                    "3",
                    "--row-height-mm",
                    "3",
                ]
                .map(String::from),
            );
        }
        args
    };
    let spot_project = out("spot.knit.ron");
    let big_project = out("spot-big.knit.ron");
    let gen_spot = generate(&spot, &spot_seams, &spot_project, false);
    let gen_big = generate(&spot, &spot_seams, &big_project, true);
    // Projects to simulate, remade fresh before each pair (simulate writes into them).
    let sim_spot_file = out("sim-spot.knit.ron");
    let sim_big_file = out("sim-big.knit.ron");
    run(&gen_spot);
    run(&gen_big);
    let stitches = |p: &Path| std::fs::read_to_string(p).unwrap().matches("kind:").count();
    let (small_stitches, big_stitches) = (stitches(&spot_project), stitches(&big_project));
    let fresh = || {
        std::fs::copy(&spot_project, &sim_spot_file).unwrap();
        std::fs::copy(&big_project, &sim_big_file).unwrap();
    };
    let simulate = |p: &Path| strings(&[&knit3d, &"simulate", &p]);
    let nothing = || {};

    println!("Machine: {}; {runs} pairs each, medians.", machine());
    println!();
    println!(
        "| A / B (whole processes) | A cpu ms | B cpu ms | A wall ms | B wall ms | cpu A/B | wall A/B |"
    );
    println!("|---|---|---|---|---|---|---|");
    pair(
        "`generate` Spot / tobj parse of spot.obj",
        &gen_spot,
        &strings(&[&floor, &spot]),
        runs,
        &nothing,
    );
    pair(
        "`generate` Spot textured / parse + PNG decode",
        &generate(
            &spot_textured,
            &spot_seams,
            &out("spot-textured.knit.ron"),
            false,
        ),
        &strings(&[&floor, &spot_textured, &texture]),
        runs,
        &nothing,
    );
    pair(
        "`generate` the Bunny / tobj parse",
        &generate(&bunny, &bunny_seams, &out("bunny.knit.ron"), false),
        &strings(&[&floor, &bunny]),
        runs,
        &nothing,
    );
    pair(
        "`simulate` Spot / `generate` Spot",
        &simulate(&sim_spot_file),
        &gen_spot,
        runs,
        &fresh,
    );
    let ratio = pair(
        &format!(
            "`simulate` 58k Spot / `simulate` Spot ({big_stitches} / {small_stitches} stitches)"
        ),
        &simulate(&sim_big_file),
        &simulate(&sim_spot_file),
        runs.min(3),
        &fresh,
    );
    pair(
        "`generate` 58k Spot / `generate` Spot",
        &gen_big,
        &gen_spot,
        runs.min(3),
        &nothing,
    );
    println!();
    println!(
        "Simulation scaling: {:.1} × the time for {:.1} × the stitches (linear would be equal).",
        ratio,
        big_stitches as f64 / small_stitches as f64
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
