//! The whole pipeline on every model we have: our own examples and the shared real models.
//! Every round of every patch must be workable (DESIGN.md §3).

mod support;

use std::path::Path;

use knit3d::pattern::check_workable;
use knit3d::pipeline::{self, Input};
use knit3d::project::Project;
use knit3d::settings::Settings;

use support::repo;

/// Generates `model` (a path in this repository) with `seams` and checks every patch.
fn generate(model: &str, seams: Option<&str>) -> Project {
    generate_at(&repo(model), seams)
}

/// Generates the public model at `rel`, or `None` (the test skips) when it is not here.
fn generate_shared(rel: &str, seams: &str) -> Option<Project> {
    Some(generate_at(&support::model(rel)?, Some(seams)))
}

fn generate_at(model: &Path, seams: Option<&str>) -> Project {
    let model = model.to_path_buf();
    let seams = seams.map(repo);
    let input = Input {
        model: &model,
        seams: seams.as_deref(),
        settings: Settings::default(),
    };
    let (project, rows) = pipeline::generate(&input, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        !project.patches.is_empty(),
        "{}: no patch was knitted",
        model.display()
    );
    for pattern in &project.patches {
        check_workable(pattern)
            .unwrap_or_else(|e| panic!("{}: patch {}: {e}", model.display(), pattern.name));
    }
    assert_eq!(
        rows.iter().filter(|r| r.knitted.is_some()).count(),
        project.patches.len()
    );
    project
}

fn names(project: &Project) -> Vec<&str> {
    let mut n: Vec<&str> = project.patches.iter().map(|p| p.name.as_str()).collect();
    n.sort();
    n
}

#[test]
fn teddy() {
    let p = generate("patterns/teddy.obj", Some("patterns/teddy.seams.ron"));
    // Nine pieces and the two inner ears, appliqués sewn onto the ears.
    assert_eq!(p.patches.len(), 11, "{:?}", names(&p));
}

#[test]
fn ball() {
    generate("patterns/ball.obj", Some("patterns/ball.seams.ron"));
}

#[test]
fn spot() {
    let Some(p) = generate_shared("spot/spot_textured.obj", "tests/fixtures/spot.seams.ron") else {
        return;
    };
    assert!(p.patches.len() >= 10, "{:?}", names(&p));
}

#[test]
fn bunny() {
    let Some(p) = generate_shared(
        "stanford-bunny/stanford-bunny.obj",
        "tests/fixtures/bunny.seams.ron",
    ) else {
        return;
    };
    assert!(p.patches.len() >= 4, "{:?}", names(&p));
}

#[test]
fn teapot() {
    let Some(p) = generate_shared("teapot/teapot.obj", "tests/fixtures/teapot.seams.ron") else {
        return;
    };
    assert!(p.patches.len() >= 4, "{:?}", names(&p));
}

#[test]
fn a_project_survives_saving_and_loading() {
    let p = generate("patterns/ball.obj", Some("patterns/ball.seams.ron"));
    let text = p.to_ron();
    let back = Project::from_ron(&text, Path::new("ball.knit.ron")).unwrap();
    assert_eq!(back, p);
}

#[test]
fn damaged_and_newer_projects_are_refused_clearly() {
    let p = generate("patterns/ball.obj", Some("patterns/ball.seams.ron"));
    let text = p.to_ron();
    let path = Path::new("ball.knit.ron");
    let cut = Project::from_ron(&text[..text.len() / 2], path).unwrap_err();
    assert_eq!(cut.exit_code(), 2);
    assert!(cut.to_string().starts_with("ball.knit.ron:"), "{cut}");
    let newer = text.replacen("version: 1", "version: 99", 1);
    let e = Project::from_ron(&newer, path).unwrap_err().to_string();
    assert!(e.contains("newer"), "{e}");
    let e = Project::from_ron("\u{0}\u{1}junk", path).unwrap_err();
    assert_eq!(e.exit_code(), 2);
}

/// The stuffed shape stays close to the model: the number to improve when the pattern improves.
fn stuffed_fidelity(model: &Path, seams: &str) -> knit3d::project::Fidelity {
    let mut project = generate_at(model, Some(seams));
    let warning = pipeline::simulate(&mut project, &repo("patterns/x.knit.ron"));
    assert!(warning.is_none(), "{warning:?}");
    let exported = knit3d::sim::stuffed_project(&project).expect("a stuffed project exports");
    let moved = exported
        .patches
        .iter()
        .zip(&project.patches)
        .any(|(a, b)| a.rounds != b.rounds);
    assert!(moved, "the stuffed shape moves the stitches off the model");
    let stuffed = project.stuffed.expect("simulate stores the shape");
    assert_eq!(
        stuffed.positions.len(),
        project
            .patches
            .iter()
            .map(|p| p.stitch_count())
            .sum::<usize>()
    );
    assert!(stuffed.positions.iter().flatten().all(|c| c.is_finite()));
    stuffed
        .fidelity
        .expect("the model was there to measure against")
}

#[test]
fn stuffed_shapes_stay_close_to_their_models() {
    // (model, seams, mean %, 95th percentile %) of the toy's size.
    // The public Spot is skipped (with a line on stderr) when it is not here.
    for (model, seams, mean, p95) in [
        (
            Some(repo("patterns/ball.obj")),
            "patterns/ball.seams.ron",
            3.0,
            5.0,
        ),
        (
            Some(repo("patterns/teddy.obj")),
            "patterns/teddy.seams.ron",
            2.0,
            5.0,
        ),
        (
            support::model("spot/spot.obj"),
            "tests/fixtures/spot.seams.ron",
            3.0,
            7.0,
        ),
    ] {
        let Some(model) = model else { continue };
        let f = stuffed_fidelity(&model, seams);
        let name = model.display();
        assert!(
            f.overall.mean_percent < mean && f.overall.p95_percent < p95,
            "{name}: {:?}",
            f.overall
        );
        assert!(
            f.patches.iter().all(|(_, d)| d.mean_percent < 2.0 * mean),
            "{name}: {:?}",
            f.patches
        );
    }
}

#[test]
fn a_huge_size_is_refused_before_any_work() {
    let model = repo("patterns/ball.obj");
    let settings = Settings {
        // 50 m: within --size-mm's range, but far too many stitches.
        scale: knit3d::settings::Scale::SizeMm(5e4),
        ..Settings::default()
    };
    let input = Input {
        model: &model,
        seams: None,
        settings,
    };
    let e = pipeline::generate(&input, &mut |_| {}).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("stitches"), "{e}");
}
