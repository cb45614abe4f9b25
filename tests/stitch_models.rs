//! The stitch stage on the real stages' contours: the example teddy and ball cut along their
//! seam files and wrapped. Every round of every patch must be workable, the stitches must sit
//! about a stitch apart along a round and a row apart between rounds, and the shaping must be
//! spread rather than stacked.

mod support;

use glam::DVec3;
use knit3d::pattern::{PatchPattern, StitchKind, check_workable};
use knit3d::settings::Settings;
use knit3d::stitch::StitchMesh;
use knit3d::{examples, mesh::Mesh, pattern, seams, segment, stitch, wrap};

fn patterns(
    mut mesh: Mesh,
    seam_text: &str,
    settings: &Settings,
) -> Vec<(StitchMesh, PatchPattern)> {
    let mm =
        knit3d::pipeline::scale_to_mm(&mut mesh, knit3d::settings::Scale::SizeMm(150.0)).unwrap();
    let seams = seams::parse(seam_text, std::path::Path::new("model.seams.ron"))
        .unwrap()
        .scaled(mm);
    let patches = segment::segment(&mesh, Some(&seams)).unwrap();
    patches
        .patches
        .iter()
        .filter(|p| p.topology.is_workable())
        .map(|p| {
            let contours = wrap::wrap(p, settings.row_height_mm, settings.stitch_width_mm);
            let mesh = stitch::stitch(
                &contours,
                settings.stitch_width_mm,
                settings.row_height_mm,
                settings.seed,
            );
            let pattern = pattern::build(&mesh, &p.name);
            (mesh, pattern)
        })
        .collect()
}

fn pos(p: [f32; 3]) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

/// Checks and reports one model's patterns.
fn check(name: &str, all: &[(StitchMesh, PatchPattern)], settings: &Settings) {
    let w = settings.stitch_width_mm;
    assert!(!all.is_empty());
    for (mesh, p) in all {
        check_workable(p).unwrap_or_else(|e| panic!("{name}, {}: {e}", p.name));
        let counts: Vec<u32> = p.rounds.iter().map(|r| r.count()).collect();
        let incs = p
            .rounds
            .iter()
            .flat_map(|r| &r.stitches)
            .filter(|s| s.kind == StitchKind::Inc)
            .count();
        let decs = p
            .rounds
            .iter()
            .flat_map(|r| &r.stitches)
            .filter(|s| s.kind == StitchKind::Dec)
            .count();
        // Spacing of the stitch tops along every round of more than a handful.
        let mut spacing = Vec::new();
        for round in mesh.rounds.iter().filter(|r| r.points.len() >= 12) {
            let n = round.points.len();
            spacing.extend((0..n).map(|j| round.points[j].distance(round.points[(j + 1) % n]) / w));
        }
        let mean_spacing = spacing.iter().sum::<f64>() / spacing.len().max(1) as f64;
        // Distance from every stitch to the nearest of the round below.
        let mut rows = Vec::new();
        for k in 2..p.rounds.len() {
            for s in &p.rounds[k].stitches {
                let d = p.rounds[k - 1]
                    .stitches
                    .iter()
                    .map(|b| pos(s.pos).distance(pos(b.pos)))
                    .fold(f64::INFINITY, f64::min);
                rows.push(d / settings.row_height_mm);
            }
        }
        let mean_rows = rows.iter().sum::<f64>() / rows.len().max(1) as f64;
        // Shaping stitches sitting right on top of one of the round below (stacked).
        let shaping = |k: usize| -> Vec<DVec3> {
            p.rounds[k]
                .stitches
                .iter()
                .filter(|s| s.kind != StitchKind::Sc)
                .map(|s| pos(s.pos))
                .collect()
        };
        let (mut stacked, mut shaped) = (0, 0);
        for k in 2..p.rounds.len() {
            let below = shaping(k - 1);
            let here = shaping(k);
            // Where most stitches shape (a round that doubles), stacking cannot be avoided.
            if 3 * here.len() > p.rounds[k].stitches.len()
                || 3 * below.len() > p.rounds[k - 1].stitches.len()
            {
                continue;
            }
            for s in here {
                shaped += 1;
                let d = below
                    .iter()
                    .map(|b| s.distance(*b))
                    .fold(f64::INFINITY, f64::min);
                if d < 1.2 * settings.row_height_mm {
                    stacked += 1;
                }
            }
        }
        eprintln!(
            "{name:6} {:12} {:3} rounds {:5} stitches {:4} inc {:4} dec; spacing {mean_spacing:.2} w, rows {mean_rows:.2} h; {stacked}/{shaped} stacked; counts {counts:?}; {} warnings",
            p.name,
            p.rounds.len(),
            p.stitch_count(),
            incs,
            decs,
            mesh.warnings.len()
        );
        for w in &mesh.warnings {
            eprintln!("    round {:?}: {}", w.round, w.message);
        }
        // Random placement would stack about a sixth; staggering keeps well under that.
        if shaped >= 50 {
            assert!(
                (stacked as f64) < 0.13 * shaped as f64,
                "{}: {stacked}/{shaped} stacked",
                p.name
            );
        }
        if spacing.len() > 20 {
            assert!(
                (mean_spacing - 1.0).abs() < 0.1,
                "{}: spacing {mean_spacing}",
                p.name
            );
        }
        if rows.len() > 20 {
            assert!(
                (mean_rows - 1.0).abs() < 0.3,
                "{}: rows {mean_rows}",
                p.name
            );
        }
    }
}

#[test]
fn the_teddy_is_workable_everywhere() {
    let settings = Settings::default();
    let all = patterns(examples::teddy(), &examples::teddy_seams(), &settings);
    assert!(all.len() >= 9);
    check("teddy", &all, &settings);
}

#[test]
fn the_ball_is_workable_everywhere() {
    let settings = Settings::default();
    let all = patterns(examples::ball(), &examples::ball_seams(), &settings);
    check("ball", &all, &settings);
}

#[test]
fn other_gauges_and_seeds_are_workable_too() {
    for (w, h, seed) in [(3.0, 3.0, Some(1)), (8.0, 6.0, None)] {
        let settings = Settings {
            stitch_width_mm: w,
            row_height_mm: h,
            seed,
            ..Settings::default()
        };
        let all = patterns(examples::teddy(), &examples::teddy_seams(), &settings);
        for (_, p) in &all {
            check_workable(p).unwrap_or_else(|e| panic!("{w}×{h}, {}: {e}", p.name));
        }
    }
}

/// A public model and its seam file's text, or `None` when the model is not here.
fn shared_model(rel: &str, seams_fixture: &str) -> Option<(Mesh, String)> {
    let mesh = knit3d::mesh::load_obj(&support::model(rel)?).unwrap().0;
    let seams = std::fs::read_to_string(support::fixture(seams_fixture)).unwrap();
    Some((mesh, seams))
}

#[test]
fn spot_the_bunny_and_the_teapot_are_workable_everywhere() {
    let settings = Settings::default();
    for (name, rel, seams) in [
        ("spot", "spot/spot.obj", "spot.seams.ron"),
        (
            "bunny",
            "stanford-bunny/stanford-bunny.obj",
            "bunny.seams.ron",
        ),
        ("teapot", "teapot/teapot.obj", "teapot.seams.ron"),
    ] {
        let Some((mesh, seams)) = shared_model(rel, seams) else {
            continue;
        };
        let all = patterns(mesh, &seams, &settings);
        check(name, &all, &settings);
    }
}
