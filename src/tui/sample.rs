//! Small synthetic projects built in code, with known answers: for tests, benchmarks and trying
//! the front end without running the pipeline.

use crate::Warning;
use crate::pattern::{PatchPattern, Round, Start, Stitch, StitchKind};
use crate::project::{self, ModelInfo, Project, Yarn};
use crate::settings::Settings;

/// Rounds of a patch whose stitch counts (what each round makes) are `counts`, increases and
/// decreases spread evenly; round 1 is worked into `start`. `colour(round, stitch)` picks yarn.
///
/// Each count must differ from the one below by at most a factor of two (else a round cannot be
/// made of sc / inc / dec); the result is workable (`check_workable`).
pub fn patch(
    name: &str,
    start: Start,
    counts: &[u32],
    colour: &dyn Fn(usize, usize) -> u16,
) -> PatchPattern {
    let mut rounds = Vec::new();
    let mut below = start.base();
    for (r, &count) in counts.iter().enumerate() {
        let kinds: Vec<StitchKind> = if below == 0 {
            vec![StitchKind::Sc; count as usize]
        } else {
            spread(below, count)
        };
        let n = kinds.len();
        let stitches = kinds
            .into_iter()
            .enumerate()
            .map(|(s, kind)| {
                let angle = s as f32 / n as f32 * std::f32::consts::TAU;
                let z = r as f32 * 5.0;
                Stitch {
                    kind,
                    into: if below == 0 { 0 } else { kind.into() },
                    makes: kind.makes(),
                    colour: colour(r, s),
                    pos: [angle.cos() * count as f32, angle.sin() * count as f32, z],
                }
            })
            .collect();
        rounds.push(Round { stitches });
        below = count;
    }
    PatchPattern {
        name: name.to_string(),
        start,
        rounds,
    }
}

/// Stitch kinds that turn `below` stitches into `count`, the changes spread evenly.
fn spread(below: u32, count: u32) -> Vec<StitchKind> {
    let (change, kind, total) = if count >= below {
        (count - below, StitchKind::Inc, below)
    } else {
        (below - count, StitchKind::Dec, count)
    };
    // `total` stitches in the round; `change` of them are incs (or decs), placed at the end of
    // each of `change` equal groups, as written patterns do: [sc 3, inc] x6.
    (0..total)
        .map(|i| {
            if change > 0 && ((i + 1) * change) % total < change {
                kind
            } else {
                StitchKind::Sc
            }
        })
        .collect()
}

/// A small two-colour ball (rounds of 6, 12, 18, 24, 24, 18, 12, 6; rounds 3 and 4 in the
/// second yarn) and a chain-started arm, with one warning.
pub fn ball_project() -> Project {
    let ball = patch(
        "ball",
        Start::MagicRing,
        &[6, 12, 18, 24, 24, 18, 12, 6],
        &|r, _| u16::from(r == 2 || r == 3),
    );
    let arm = patch(
        "arm",
        Start::Chain {
            base: 8,
            path: vec![[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]],
        },
        &[8, 12, 12, 12, 12, 10],
        &|r, s| u16::from(r == 5 && s >= 3),
    );
    project_of(
        vec![ball, arm],
        vec![Warning::patch(
            "arm",
            "sew the arm on before closing the ball",
        )],
    )
}

/// One patch of about `stitches` stitches (a tall ball 60 stitches round): for benchmarks.
pub fn large_project(stitches: usize) -> Project {
    let grow: Vec<u32> = (1..=10).map(|i| 6 * i).collect();
    let shrink: Vec<u32> = grow.iter().rev().copied().collect();
    let ends: usize = grow.iter().chain(&shrink).map(|&c| c as usize).sum();
    let even = stitches.saturating_sub(ends) / 60;
    let mut counts = grow;
    counts.extend(std::iter::repeat_n(60, even));
    counts.extend(shrink.iter().skip(1));
    let body = patch("body", Start::MagicRing, &counts, &|r, _| {
        (r / 7 % 3) as u16
    });
    project_of(vec![body], Vec::new())
}

fn project_of(patches: Vec<PatchPattern>, warnings: Vec<Warning>) -> Project {
    Project {
        format: project::FORMAT.to_string(),
        version: project::VERSION,
        settings: Settings::default(),
        model: ModelInfo {
            path: "sample.obj".into(),
            sha256: String::new(),
            vertices: 0,
            faces: 0,
            seams: None,
        },
        model_unit_mm: 1.0,
        patches,
        seams: Vec::new(),
        palette: vec![
            Yarn {
                name: "cream".into(),
                rgb: [245, 235, 215],
            },
            Yarn {
                name: "rose".into(),
                rgb: [200, 80, 110],
            },
            Yarn {
                name: "dark brown".into(),
                rgb: [90, 55, 35],
            },
        ],
        warnings,
        timings: Vec::new(),
        stuffed: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::check_workable;

    #[test]
    fn samples_are_workable() {
        for p in ball_project()
            .patches
            .iter()
            .chain(&large_project(3000).patches)
        {
            check_workable(p).unwrap_or_else(|e| panic!("{}: {e}", p.name));
        }
    }

    #[test]
    fn ball_counts() {
        let p = ball_project();
        let counts: Vec<u32> = p.patches[0].rounds.iter().map(|r| r.count()).collect();
        assert_eq!(counts, [6, 12, 18, 24, 24, 18, 12, 6]);
        // Round 2 of a ball is all increases; round 3 is [sc, inc] x6.
        assert!(
            p.patches[0].rounds[1]
                .stitches
                .iter()
                .all(|s| s.kind == StitchKind::Inc)
        );
        let kinds: Vec<_> = p.patches[0].rounds[2]
            .stitches
            .iter()
            .map(|s| s.kind)
            .collect();
        assert_eq!(kinds.iter().filter(|&&k| k == StitchKind::Inc).count(), 6);
        assert_eq!(kinds[1], StitchKind::Inc);
        let large = large_project(3000);
        let n = large.patches[0].stitch_count();
        assert!((2800..=3200).contains(&n), "{n}");
    }
}
