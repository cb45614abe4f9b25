//! Mirror pieces are twins (issue #11, item 6): the teddy's ears, arms and legs and Spot's
//! ears, horns, front legs and back legs are worked stitch for stitch the same, and `print`
//! writes each pair once as "make 2", naming both.

mod support;

use std::path::Path;

use knit3d::export::{TextFormat, written_pattern};
use knit3d::pattern::{Terms, check_workable};
use knit3d::pipeline::{self, Input};
use knit3d::project::Project;
use knit3d::settings::Settings;

fn generate(model: &Path, seams: &Path) -> Project {
    let input = Input {
        model,
        seams: Some(seams),
        settings: Settings::default(),
    };
    pipeline::generate(&input, &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"))
        .0
}

/// Pairs of patches whose rounds have the same kinds, stitch for stitch.
fn twins(project: &Project) -> Vec<(String, String)> {
    let kinds = |i: usize| -> Vec<Vec<_>> {
        project.patches[i]
            .rounds
            .iter()
            .map(|r| {
                r.stitches
                    .iter()
                    .map(|s| (s.kind, s.into, s.makes))
                    .collect()
            })
            .collect()
    };
    let mut out = Vec::new();
    for a in 0..project.patches.len() {
        for b in a + 1..project.patches.len() {
            if kinds(a) == kinds(b) {
                out.push((
                    project.patches[a].name.clone(),
                    project.patches[b].name.clone(),
                ));
            }
        }
    }
    out
}

fn check(project: &Project, pairs: &[(&str, &str)], headings: &[&str]) {
    for p in &project.patches {
        check_workable(p).unwrap_or_else(|e| panic!("{}: {e}", p.name));
    }
    let found = twins(project);
    let norm = |s: &str| s.replace('_', " ").to_lowercase();
    for (a, b) in pairs {
        assert!(
            found
                .iter()
                .any(|(x, y)| (norm(x) == *a && norm(y) == *b) || (norm(x) == *b && norm(y) == *a)),
            "{a} and {b} are not twins: {found:?}"
        );
    }
    assert_eq!(found.len(), pairs.len(), "{found:?}");
    let text = written_pattern(project, Terms::Us, TextFormat::Text);
    for h in headings {
        assert!(text.contains(h), "missing {h:?} in\n{text}");
    }
}

#[test]
fn the_teddys_ears_arms_and_legs_are_twins() {
    let project = generate(
        &support::repo("patterns/teddy.obj"),
        &support::repo("patterns/teddy.seams.ron"),
    );
    check(
        &project,
        &[
            ("left ear", "right ear"),
            ("left arm", "right arm"),
            ("left leg", "right leg"),
            // The ears' beige insides, twins like the ears.
            ("left ear appliqué", "right ear appliqué"),
        ],
        &[
            "Ears (make 2: left ear, right ear)",
            "Arms (make 2: left arm, right arm)",
            "Legs (make 2: left leg, right leg)",
            "Ear appliqués (make 2: left ear appliqué, right ear appliqué)",
        ],
    );
}

#[test]
fn spots_ears_horns_and_legs_are_twins() {
    let Some(spot) = support::model("spot/spot.obj") else {
        return;
    };
    let project = generate(&spot, &support::fixture("spot.seams.ron"));
    check(
        &project,
        &[
            ("left ear", "right ear"),
            ("left horn", "right horn"),
            ("front left leg", "front right leg"),
            ("back left leg", "back right leg"),
        ],
        &["make 2: "],
    );
}
