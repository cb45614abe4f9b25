//! Issue #11's shaping measures (tests/shaping/mod.rs) on the example teddy and ball, Spot
//! and the Bunny cut along their seam files, and analytic shapes (a hemisphere, a flat disk;
//! the ball is the sphere). Each test prints its numbers (`cargo test --release --test
//! shaping_models -- --nocapture`) and holds them to the bars.

#[path = "wrap_support/shapes.rs"]
mod shapes;
mod shaping;
mod support;

use std::path::Path;

use knit3d::pattern::{self, PatchPattern, check_workable};
use knit3d::pipeline::{self, Input};
use knit3d::settings::Settings;
use knit3d::{stitch, wrap};
use shaping::{Measures, measure};
use support::{fixture, model, repo};

fn generate(model: &Path, seams: &Path) -> Vec<PatchPattern> {
    let input = Input {
        model,
        seams: Some(seams),
        settings: Settings::default(),
    };
    let (project, _) = pipeline::generate(&input, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    for p in &project.patches {
        check_workable(p).unwrap_or_else(|e| panic!("{}: {e}", p.name));
    }
    project.patches
}

fn report(name: &str, patterns: &[PatchPattern]) -> Measures {
    let s = Settings::default();
    let m = measure(patterns, s.stitch_width_mm, s.row_height_mm);
    eprintln!("{name:10} {m}");
    m
}

/// The bars every model is held to (issue #11, "How it is checked").
fn bars(name: &str, m: &Measures) {
    assert!(
        m.max_change as f64 <= m.limit,
        "{name}: a round changes by {}",
        m.max_change
    );
    assert!(m.mixed_share() <= 0.03, "{name}: mixed {:?}", m.mixed);
    assert!(
        m.efficiency() >= 0.97,
        "{name}: net/shaping {}",
        m.efficiency()
    );
    assert!(m.column <= 3, "{name}: column of {}", m.column);
    assert!(
        m.stagger_mean() > 0.3,
        "{name}: stagger {}",
        m.stagger_mean()
    );
    assert!(
        m.side_share() <= 0.05,
        "{name}: side by side {:?}",
        m.side_by_side
    );
    assert!(m.ring_share() >= 0.9, "{name}: rings {:?}", m.ring6);
}

#[test]
fn the_teddy() {
    let p = generate(
        &repo("patterns/teddy.obj"),
        &repo("patterns/teddy.seams.ron"),
    );
    let m = report("teddy", &p);
    {
        bars("teddy", &m);
        // Ears, arms and legs, and the two inner-ear appliqués (cut alike).
        assert_eq!(m.twins, 4);
    }
}

#[test]
fn the_ball() {
    let p = generate(&repo("patterns/ball.obj"), &repo("patterns/ball.seams.ron"));
    let m = report("ball", &p);
    {
        bars("ball", &m);
        assert!(m.repeat_share() >= 0.8, "ball: repeats {:?}", m.repeat);
    }
}

#[test]
fn spot() {
    let Some(path) = model("spot/spot.obj") else {
        return;
    };
    let p = generate(&path, &fixture("spot.seams.ron"));
    let m = report("spot", &p);
    {
        bars("spot", &m);
        assert_eq!(m.twins, 4);
    }
}

#[test]
fn the_bunny() {
    let Some(path) = model("stanford-bunny/stanford-bunny.obj") else {
        return;
    };
    let p = generate(&path, &fixture("bunny.seams.ron"));
    let m = report("bunny", &p);
    {
        bars("bunny", &m);
    }
}

fn analytic(patch: &knit3d::segment::Patch) -> PatchPattern {
    let s = Settings::default();
    let contours = wrap::wrap(patch, s.row_height_mm, s.stitch_width_mm);
    let mesh = stitch::stitch(&contours, s.stitch_width_mm, s.row_height_mm, s.seed);
    let p = pattern::build(&mesh, &patch.name);
    check_workable(&p).unwrap();
    p
}

#[test]
fn a_hemisphere_and_a_disk() {
    // The repeats are counted over all three sizes: a small disk has only three shaping rounds.
    let (mut hemispheres, mut disks) = (Vec::new(), Vec::new());
    for r in [20.0, 35.0, 50.0] {
        let p = analytic(&shapes::hemisphere(r, 2.5));
        bars(
            "hemisphere",
            &report(&format!("hemi {r}"), std::slice::from_ref(&p)),
        );
        hemispheres.push(p);
        let p = analytic(&shapes::disk(r, r, 2.5));
        bars(
            "disk",
            &report(&format!("disk {r}"), std::slice::from_ref(&p)),
        );
        disks.push(p);
    }
    for (name, all) in [("hemispheres", &hemispheres), ("disks", &disks)] {
        let m = report(name, all);
        assert!(m.repeat_share() >= 0.8, "{name}: repeats {:?}", m.repeat);
    }
}
