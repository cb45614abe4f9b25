//! What the integration tests share: the one way to find the public models.
//!
//! The public models (Spot, the Bunny, the Teapot, Suzanne) are not in this repository. A test
//! that needs one asks [`model`]: the directory is `KNIT3D_MODELS`, else `../shared/models`
//! beside this checkout. When the model is not there the test prints
//! `skipped: Spot not found; set KNIT3D_MODELS` on stderr and passes, unless
//! `KNIT3D_REQUIRE_MODELS=1` (set by `.ci/run`), which makes a missing model a failure.
//!
//! [`tmux`] is the one helper for the tests that run the binary in a real terminal.
//!
//! Include it with `mod support;` (benches with `#[path = "../tests/support/mod.rs"]`).
#![allow(dead_code)]

pub mod coverage;
pub mod tmux;

use std::io::Write;
use std::path::{Path, PathBuf};

/// The directory of the public models: `KNIT3D_MODELS`, else `../shared/models` beside the crate.
pub fn models_dir() -> PathBuf {
    match std::env::var_os("KNIT3D_MODELS") {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/models"),
    }
}

/// Whether a missing model is a failure (`KNIT3D_REQUIRE_MODELS=1`, as in CI).
pub fn models_required() -> bool {
    std::env::var("KNIT3D_REQUIRE_MODELS").is_ok_and(|v| v == "1")
}

/// The name a crocheter knows a model by, from its directory: `spot/spot.obj` → "Spot".
fn display_name(relative: &str) -> String {
    let dir = relative.split('/').next().unwrap_or(relative);
    match dir {
        "spot" => "Spot".to_string(),
        "stanford-bunny" => "Bunny".to_string(),
        "teapot" => "Teapot".to_string(),
        "suzanne" => "Suzanne".to_string(),
        other => other.to_string(),
    }
}

/// The public model at `relative` (e.g. `"spot/spot.obj"`) under [`models_dir`], or `None`
/// after printing why the caller skips. Panics instead when models are required.
///
/// ```ignore
/// let Some(path) = support::model("spot/spot.obj") else { return };
/// ```
pub fn model(relative: &str) -> Option<PathBuf> {
    let path = models_dir().join(relative);
    if path.is_file() {
        return Some(path);
    }
    let name = display_name(relative);
    if models_required() {
        panic!(
            "{name} not found at {} and KNIT3D_REQUIRE_MODELS=1; set KNIT3D_MODELS",
            path.display()
        );
    }
    // Straight to the process's stderr, past the test harness's capture, so that a plain
    // `cargo test` shows what it skipped.
    let _ = writeln!(
        std::io::stderr(),
        "skipped: {name} not found; set KNIT3D_MODELS"
    );
    None
}

/// A file of this repository, from its path relative to the crate root.
pub fn repo(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// A seam file in `tests/fixtures/`.
pub fn fixture(name: &str) -> PathBuf {
    repo("tests/fixtures").join(name)
}

/// The yarn of every stitch of a piece, in working order (round 1 first).
pub fn colours(p: &knit3d::pattern::PatchPattern) -> Vec<u16> {
    p.rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| s.colour)
        .collect()
}

/// Distance from `p` to the closed polyline `l` (its last point joined to its first).
pub fn distance_to_loop(p: glam::DVec3, l: &[glam::DVec3]) -> f64 {
    (0..l.len())
        .map(|i| knit3d::geom::closest_on_segment(p, l[i], l[(i + 1) % l.len()]).distance(p))
        .fold(f64::INFINITY, f64::min)
}

/// A fresh directory for one test, removed with everything in it when it is dropped (even when
/// the test fails), so the suite leaves nothing behind in the temporary directory. It derefs to
/// its path: `dir.join("ball.obj")`.
pub struct Scratch(tempfile::TempDir);

/// A [`Scratch`] directory named `knit3d-<name>-…`.
pub fn scratch(name: &str) -> Scratch {
    Scratch(
        tempfile::Builder::new()
            .prefix(&format!("knit3d-{name}-"))
            .tempdir()
            .expect("a temporary directory"),
    )
}

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}
