//! Wrapping speed: a 150 mm hemisphere (5 mm rows) at three mesh resolutions, each next with
//! about twice the vertices, and the patches of Spot and the Bunny (found by `tests/support`, cut
//! along `tests/fixtures/*.seams.ron`) at 150 mm, Spot's at 3 mm rows too.

#[path = "../tests/wrap_support/shapes.rs"]
mod shapes;
#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::segment::Patch;
use knit3d::settings::Settings;
use knit3d::wrap::wrap;

/// The workable patches of a shared model scaled to 150 mm, or none if it cannot be read or
/// cut (a stage still missing, a model absent).
fn model_patches(relative: &str, seams: &str) -> Vec<Patch> {
    let Some(path) = support::model(relative) else {
        return Vec::new();
    };
    let seams_path = support::repo(seams);
    let run = || -> Option<Vec<Patch>> {
        let knit3d::pipeline::Loaded {
            mesh,
            model_unit_mm: mm,
            ..
        } = std::panic::catch_unwind(|| {
            knit3d::pipeline::load_scaled(&path, knit3d::settings::Scale::SizeMm(150.0))
        })
        .ok()?
        .ok()?;
        let text = std::fs::read_to_string(&seams_path).ok()?;
        let seam_file = knit3d::seams::parse(&text, &seams_path).ok()?.scaled(mm);
        let patches =
            std::panic::catch_unwind(|| knit3d::segment::segment(&mesh, Some(&seam_file)))
                .ok()?
                .ok()?;
        Some(
            patches
                .patches
                .into_iter()
                .filter(|p| p.topology.is_workable())
                .collect(),
        )
    };
    run().unwrap_or_default()
}

fn bench(c: &mut Criterion) {
    let settings = Settings::default();
    let mut group = c.benchmark_group("wrap");
    group.sample_size(20);
    for edge in [2.0, 1.41, 1.0] {
        let patch = shapes::hemisphere(75.0, edge);
        let name = format!("hemisphere 150 mm, {} vertices", patch.positions.len());
        group.bench_function(name, |b| {
            b.iter(|| {
                wrap(
                    std::hint::black_box(&patch),
                    settings.row_height_mm,
                    settings.stitch_width_mm,
                )
            })
        });
    }
    for (name, file, seams) in [
        ("spot", "spot/spot.obj", "tests/fixtures/spot.seams.ron"),
        (
            "bunny",
            "stanford-bunny/stanford-bunny.obj",
            "tests/fixtures/bunny.seams.ron",
        ),
    ] {
        let patches = model_patches(file, seams);
        if patches.is_empty() {
            eprintln!("wrap bench: skipping {name} (it does not load and segment yet)");
            continue;
        }
        let vertices: usize = patches.iter().map(|p| p.positions.len()).sum();
        let label = format!(
            "{name} 150 mm, {} patches, {vertices} vertices",
            patches.len()
        );
        group.bench_function(label, |b| {
            b.iter(|| {
                for p in &patches {
                    std::hint::black_box(wrap(p, settings.row_height_mm, settings.stitch_width_mm));
                }
            })
        });
        // At 3 mm rows the refinement splits most of Spot's triangles (about four times the
        // vertices), so building the refined surface weighs more against the rounds.
        if name == "spot" {
            let label = format!("{name} 150 mm at 3 mm stitches, {} patches", patches.len());
            group.bench_function(label, |b| {
                b.iter(|| {
                    for p in &patches {
                        std::hint::black_box(wrap(p, 3.0, 3.0));
                    }
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
