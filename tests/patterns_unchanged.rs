//! Speed work changes nothing a crocheter sees: the patterns of the example models and the
//! public ones are stitch for stitch what they were (every stitch's kind, `into`, `makes` and
//! colour, round by round, patch by patch), and the stuffed shapes are no farther from their
//! models than they were.
//!
//! A change that alters patterns or the simulation on purpose updates the tables below: the
//! failure message prints the new ones.

mod support;

use std::fmt::Write;
use std::path::PathBuf;

use knit3d::pipeline::{self, Input};
use knit3d::project::Project;
use knit3d::settings::Settings;
use sha2::{Digest, Sha256};

/// (model, seams, stitches, fingerprint of every stitch).
const PATTERNS: &[(&str, &str, usize, &str)] = &[
    (
        "patterns/teddy.obj",
        "patterns/teddy.seams.ron",
        1521,
        "9db17fb3e76124fb",
    ),
    (
        "patterns/ball.obj",
        "patterns/ball.seams.ron",
        2728,
        "f2039fc2045faa74",
    ),
    (
        "spot/spot.obj",
        "tests/fixtures/spot.seams.ron",
        1834,
        "721f4bf4346e76a1",
    ),
    (
        "spot/spot_textured.obj",
        "tests/fixtures/spot.seams.ron",
        1938,
        "01c34c52115e0339",
    ),
    (
        "stanford-bunny/stanford-bunny.obj",
        "tests/fixtures/bunny.seams.ron",
        2053,
        "42e8c198cfa43378",
    ),
    (
        "teapot/teapot.obj",
        "tests/fixtures/teapot.seams.ron",
        1048,
        "45f22df38169ff10",
    ),
];

/// (model, seams, mean %, 95th percentile %) of the stuffed shape's distance to the model, as
/// measured when this table was written; a change may only keep or lower them.
const FIDELITY: &[(&str, &str, f64, f64)] = &[
    // #11's shaping (rounds a crocheter would write: 6 in the ring, no ruffles, no inc/dec
    // pairs, clean repeats): ball 1.54/2.72 → 1.49/2.57, Spot 2.14/5.01 → 2.11/4.87, the
    // teddy 1.17/2.98 → 1.18/3.10; then round 1 drawn in where no round fits inside the
    // innermost contour (no nub at the pole: the teddy's head and the ball): the ball
    // → 1.47/2.51, the teddy → 1.11/2.93; then round 1 round a chain even and no fewer than
    // its loops (an oval started as published patterns do: Spot's muzzle 12, 18, 24): the
    // teddy → 1.11/2.92, Spot → 2.12/4.94 (still nearer than before #11's 2.14/5.01).
    ("patterns/ball.obj", "patterns/ball.seams.ron", 1.47, 2.51),
    ("patterns/teddy.obj", "patterns/teddy.seams.ron", 1.11, 2.92),
    ("spot/spot.obj", "tests/fixtures/spot.seams.ron", 2.12, 4.94),
];

/// How much worse than the table a figure may measure (rounding, not regression).
const SLACK_PERCENT: f64 = 0.006;

fn path(model: &str) -> Option<PathBuf> {
    if model.starts_with("patterns/") {
        Some(support::repo(model))
    } else {
        support::model(model)
    }
}

fn generate(model: &std::path::Path, seams: &str) -> Project {
    let seams = support::repo(seams);
    let input = Input {
        model,
        seams: Some(&seams),
        settings: Settings::default(),
    };
    pipeline::generate(&input, &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"))
        .0
}

/// A digest of every stitch but its position (positions move with rounding; stitches do not).
fn fingerprint(project: &Project) -> String {
    let mut text = String::new();
    for patch in &project.patches {
        let _ = writeln!(text, "{} {:?}", patch.name, patch.start);
        for round in &patch.rounds {
            for s in &round.stitches {
                let _ = write!(text, "{:?}{}{}{} ", s.kind, s.into, s.makes, s.colour);
            }
            text.push('\n');
        }
    }
    Sha256::digest(text.as_bytes())
        .iter()
        .take(8)
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn patterns_are_stitch_for_stitch_what_they_were() {
    let mut wrong = Vec::new();
    let mut table = String::new();
    for &(model, seams, stitches, digest) in PATTERNS {
        let Some(file) = path(model) else { continue };
        let project = generate(&file, seams);
        let (n, d) = (project.stitch_count(), fingerprint(&project));
        let _ = writeln!(table, "    ({model:?}, {seams:?}, {n}, {d:?}),");
        if (n, d.as_str()) != (stitches, digest) {
            wrong.push(model);
        }
    }
    assert!(
        wrong.is_empty(),
        "the patterns of {wrong:?} changed; if that is intended, PATTERNS is now:\n{table}"
    );
}

#[test]
fn stuffed_shapes_are_no_farther_from_their_models() {
    let mut wrong = Vec::new();
    let mut table = String::new();
    for &(model, seams, mean, p95) in FIDELITY {
        let Some(file) = path(model) else { continue };
        let mut project = generate(&file, seams);
        let warning = pipeline::simulate(&mut project, &support::repo("patterns/x.knit.ron"));
        assert!(warning.is_none(), "{warning:?}");
        let f = project
            .stuffed
            .and_then(|s| s.fidelity)
            .expect("the model was there to measure against")
            .overall;
        let _ = writeln!(
            table,
            "    ({model:?}, {seams:?}, {:.2}, {:.2}),",
            f.mean_percent, f.p95_percent
        );
        if f.mean_percent > mean + SLACK_PERCENT || f.p95_percent > p95 + SLACK_PERCENT {
            wrong.push(model);
        }
    }
    assert!(
        wrong.is_empty(),
        "the stuffed shapes of {wrong:?} moved farther from their models; measured now:\n{table}"
    );
}
