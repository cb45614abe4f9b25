//! The written form is exact: every printed round, read back by `knit3d import`'s reader
//! ([`knit3d::import::read_pieces`]), expands to the very stitches of
//! the project — kinds, order, counts, colour changes — for every patch, in US and UK terms,
//! in text and Markdown: on synthetic projects with known answers, and on the example models
//! (the teddy, the ball in `patterns/`) taken through `pipeline::generate`.
//!
//! Set `KNIT3D_WRITE_PROJECTS=DIR` to keep the example projects made here (to print or export
//! them by hand).

use knit3d::export::written::display_name;
use knit3d::export::{TextFormat, written_pattern};
use knit3d::fixtures::samples;
use knit3d::import::{self, ParsedPiece};
use knit3d::pattern::{StitchKind, Terms};
use knit3d::pipeline;
use knit3d::project::Project;
use knit3d::settings::Settings;

/// Checks one project's printed pattern against its stitches; returns the rounds checked.
fn check_round_trip(project: &Project) -> usize {
    let mut checked = 0;
    for terms in [Terms::Us, Terms::Uk] {
        for format in [TextFormat::Text, TextFormat::Markdown] {
            let text = written_pattern(project, terms, format);
            let pieces = import::read_pieces(&text, terms)
                .unwrap_or_else(|e| panic!("{terms:?} {format:?}: {e}\n{text}"));
            for patch in &project.patches {
                let name = display_name(&patch.name);
                let piece: &ParsedPiece = pieces
                    .iter()
                    .find(|p| p.names.iter().any(|n| display_name(n) == name))
                    .unwrap_or_else(|| panic!("no piece for {name} in\n{text}"));
                assert_eq!(
                    piece.rounds.len(),
                    patch.rounds.len(),
                    "{name}: rounds\n{text}"
                );
                let mut colour = None;
                for (r, (parsed, round)) in piece.rounds.iter().zip(&patch.rounds).enumerate() {
                    let kinds: Vec<StitchKind> = round.stitches.iter().map(|s| s.kind).collect();
                    assert_eq!(parsed.stitches, kinds, "{name} round {}", r + 1);
                    assert_eq!(parsed.count, Some(round.count()), "{name} round {}", r + 1);
                    assert_eq!(
                        parsed.magic_ring,
                        r == 0 && round.stitches.iter().all(|s| s.into == 0),
                        "{name} round {}",
                        r + 1
                    );
                    // Colour changes: exactly where the stitches' colour differs from the yarn
                    // in hand.
                    let mut want = Vec::new();
                    for (i, s) in round.stitches.iter().enumerate() {
                        if colour.is_some_and(|c| c != s.colour) {
                            want.push((i, project.palette[s.colour as usize].name.clone()));
                        }
                        colour = Some(s.colour);
                    }
                    assert_eq!(parsed.colour_changes, want, "{name} round {}", r + 1);
                    checked += 1;
                }
            }
        }
    }
    checked
}

#[test]
fn the_ball_and_ear_round_trip() {
    assert_eq!(check_round_trip(&samples::ball()), 4 * (9 + 4));
}

#[test]
fn the_chain_started_oval_round_trips() {
    assert_eq!(check_round_trip(&samples::oval()), 4 * 3);
}

#[test]
fn identical_pieces_are_made_twice_and_still_round_trip() {
    let mut project = samples::ball();
    let mut ear = project.patches[1].clone();
    ear.name = "right_ear".into();
    project.patches[1].name = "left_ear".into();
    project.patches.push(ear);
    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    assert!(
        text.contains("Ears (make 2: left ear, right ear)"),
        "{text}"
    );
    check_round_trip(&project);
}

#[test]
fn a_stripe_of_changes_round_trips() {
    // Every third stitch of the head's round 6 in the other colour.
    let mut project = samples::ball();
    for (i, s) in project.patches[0].rounds[5].stitches.iter_mut().enumerate() {
        s.colour = (i % 3 == 0) as u16;
    }
    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    assert!(
        text.contains("Rnd 6: sc, change to cream, sc 2, change to brown, sc, change to cream"),
        "{text}"
    );
    check_round_trip(&project);
}

/// The committed example model `patterns/NAME.obj` with its seam file, through
/// `pipeline::generate` (every real stage, as `knit3d generate` runs them).
fn project_of(name: &str) -> Project {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns");
    let model = dir.join(format!("{name}.obj"));
    let seams = dir.join(format!("{name}.seams.ron"));
    let input = pipeline::Input {
        model: &model,
        seams: Some(&seams),
        settings: Settings::default(),
    };
    let (project, _) = pipeline::generate(&input, &mut |_| {}).unwrap();
    if let Some(dir) = std::env::var_os("KNIT3D_WRITE_PROJECTS") {
        project
            .save(&std::path::Path::new(&dir).join(format!("{name}.knit.ron")))
            .unwrap();
    }
    project
}

#[test]
fn the_teddy_round_trips_and_reads_like_a_pattern() {
    let project = project_of("teddy");
    assert!(project.patches.len() >= 9);
    let rounds: usize = project.patches.iter().map(|p| p.rounds.len()).sum();
    assert_eq!(check_round_trip(&project), 4 * rounds);
    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    for want in [
        "Rnd 1: 6 sc in magic ring (6)",
        "Assembly",
        "light brown",
        "beige",
    ] {
        assert!(text.contains(want), "missing {want:?}:\n{text}");
    }
    // Every seam is placed: "onto the body over rounds a–b" or last round to last round.
    assert!(text.contains("onto the body over rounds"), "{text}");
}

#[test]
fn the_ball_round_trips() {
    let project = project_of("ball");
    let rounds: usize = project.patches.iter().map(|p| p.rounds.len()).sum();
    assert_eq!(check_round_trip(&project), 4 * rounds);
}
