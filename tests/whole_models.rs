//! The whole surface of the real models is crocheted: every point within a stitch width of a
//! stitch (branches are pieces, not caps), and separate surfaces are placed in the assembly.
//! Each test prints its coverage, and what it would be without the branch pieces (the caps
//! of before), for the README.

mod support;

use knit3d::export::{TextFormat, written_pattern};
use knit3d::pattern::{Terms, check_workable};
use knit3d::pipeline::{self, Input};
use knit3d::project::Project;
use knit3d::settings::Settings;
use support::coverage::{self, Coverage};

fn generate(model: &std::path::Path, seams: Option<&str>) -> Project {
    let seams = seams.map(|s| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(s));
    let input = Input {
        model,
        seams: seams.as_deref(),
        settings: Settings::default(),
    };
    let (project, _) = pipeline::generate(&input, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    for p in &project.patches {
        check_workable(p).unwrap_or_else(|e| panic!("{}: {e}", p.name));
    }
    project
}

/// Coverage with every piece, and with only the pieces that are not branches.
fn coverages(project: &Project, model: &std::path::Path) -> (Coverage, Coverage) {
    let all = coverage::project_coverage(project, model);
    let mut trunk = project.clone();
    trunk.patches.retain(|p| !p.name.contains(" branch "));
    let without = coverage::project_coverage(&trunk, model);
    eprintln!(
        "{}: coverage {:.2} % ({:.1} cm² uncovered); without branch pieces {:.2} % ({:.1} cm²)",
        model.display(),
        100.0 * all.fraction,
        all.uncovered / 100.0,
        100.0 * without.fraction,
        without.uncovered / 100.0
    );
    (all, without)
}

#[test]
fn the_bunny_is_covered_with_its_head_between_the_ears() {
    let Some(model) = support::model("stanford-bunny/stanford-bunny.obj") else {
        return;
    };
    let project = generate(&model, Some("tests/fixtures/bunny.seams.ron"));
    assert!(
        !project
            .warnings
            .iter()
            .any(|w| w.message.contains("capped")),
        "{:?}",
        project.warnings
    );
    let (all, _) = coverages(&project, &model);
    assert!(all.fraction >= 0.99, "{all:?}");
    // The head's two branches (between the ears) are pieces sewn onto the head.
    let branches: Vec<&str> = project
        .patches
        .iter()
        .map(|p| p.name.as_str())
        .filter(|n| n.starts_with("head branch"))
        .collect();
    assert_eq!(branches.len(), 2, "{branches:?}");
    for b in &branches {
        assert!(
            project
                .seams
                .iter()
                .any(|s| s.patches == ["head".to_string(), b.to_string()]),
            "{b} is not sewn onto the head"
        );
    }
}

#[test]
fn spot_and_the_teddy_are_covered() {
    for (model, seams) in [
        (
            support::model("spot/spot.obj"),
            "tests/fixtures/spot.seams.ron",
        ),
        (
            Some(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns/teddy.obj")),
            "patterns/teddy.seams.ron",
        ),
    ] {
        let Some(model) = model else { continue };
        let project = generate(&model, Some(seams));
        let (all, _) = coverages(&project, &model);
        assert!(all.fraction >= 0.99, "{}: {all:?}", model.display());
    }
}

#[test]
fn the_teapot_places_its_lid_spout_and_handle() {
    let Some(model) = support::model("teapot/teapot.obj") else {
        return;
    };
    let project = generate(&model, Some("tests/fixtures/teapot.seams.ron"));
    let (all, _) = coverages(&project, &model);
    assert!(all.fraction >= 0.97, "{all:?}");
    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    let assembly = &text[text.find("Assembly").expect("an assembly")..];
    for piece in ["lid", "spout", "handle"] {
        assert!(
            assembly
                .lines()
                .any(|l| l.contains(&format!("the {piece}")) && l.contains("body")),
            "{piece} is not placed on the body:\n{assembly}"
        );
    }
    assert!(assembly.contains("onto the body over rounds"), "{assembly}");
}

/// Without a seam file the model is cut automatically: a closed body and its limbs, each
/// sewn on where it was cut, every round workable and (almost) every point covered.
fn cut_automatically(model: &std::path::Path, at_least: usize) -> Project {
    let project = generate(model, None);
    let names: Vec<&str> = project.patches.iter().map(|p| p.name.as_str()).collect();
    eprintln!("{}: {names:?}", model.display());
    assert!(names.len() >= at_least, "{names:?}");
    assert_eq!(names[0], "body", "{names:?}");
    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    let assembly = &text[text.find("Assembly").expect("an assembly")..];
    // Every limb cut off (not the separate parts: Suzanne's eyeballs) is placed on the body.
    let limbs = names[1..].iter().filter(|n| !n.starts_with("patch "));
    for name in limbs {
        assert!(
            assembly
                .lines()
                .any(|l| l.contains(&format!("the {name} ")) && l.contains("onto the body")),
            "{name} is not placed on the body:\n{assembly}"
        );
    }
    project
}

#[test]
fn spot_without_a_seam_file_is_cut_into_a_body_and_its_limbs() {
    let Some(model) = support::model("spot/spot.obj") else {
        return;
    };
    // Before: one piece worked pole to pole, its legs reached from one side (98.0 %).
    let project = cut_automatically(&model, 4);
    let names: Vec<&str> = project.patches.iter().map(|p| p.name.as_str()).collect();
    for limb in [
        "front left leg",
        "front right leg",
        "back left leg",
        "back right leg",
        "left ear",
        "right ear",
    ] {
        assert!(names.contains(&limb), "{limb} missing: {names:?}");
    }
    let (all, _) = coverages(&project, &model);
    assert!(all.fraction >= 0.98, "{all:?}");
}

#[test]
fn the_bunny_without_a_seam_file_is_a_body_its_ears_and_tail() {
    let Some(model) = support::model("stanford-bunny/stanford-bunny.obj") else {
        return;
    };
    // Before: one piece from its base (the holes' rim) with its ears as branches (99.3 %).
    let project = cut_automatically(&model, 4);
    let names: Vec<&str> = project.patches.iter().map(|p| p.name.as_str()).collect();
    for limb in ["left ear", "right ear", "tail"] {
        assert!(names.contains(&limb), "{limb} missing: {names:?}");
    }
    let (all, _) = coverages(&project, &model);
    assert!(all.fraction >= 0.98, "{all:?}");
}

#[test]
fn suzanne_without_a_seam_file_is_workable_and_covered() {
    let Some(model) = support::model("suzanne/suzanne.obj") else {
        return;
    };
    // A head, open at the eyes, with separate eyeballs: the chin and an ear are cut off (the
    // other ear's cut cannot be followed on so coarse a mesh: it stays a branch of the body).
    let project = cut_automatically(&model, 2);
    let (all, _) = coverages(&project, &model);
    assert!(all.fraction >= 0.98, "{all:?}");
}
