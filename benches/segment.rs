//! Segmentation of the shared models with their seam files (tests/fixtures), scaled to a
//! 150 mm toy as the pipeline does: the Bunny at full scan resolution (69k triangles, four
//! plane cuts) and Spot (5.9k triangles, ten plane cuts).

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::mesh::Mesh;
use knit3d::seams::{self, SeamFile};
use knit3d::segment::segment;
use knit3d::settings::Scale;

/// The public model at `model` with its seam file, or `None` when the model is not here.
fn scaled(model: &str, seams_file: &str) -> Option<(Mesh, SeamFile)> {
    let loaded = knit3d::pipeline::load_scaled(&support::model(model)?, Scale::SizeMm(150.0))
        .expect("model");
    let path = support::fixture(seams_file);
    let text = std::fs::read_to_string(&path).expect("seam file");
    let seams = seams::parse(&text, &path).expect("seam file parses");
    Some((loaded.mesh, seams.scaled(loaded.model_unit_mm)))
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("segment");
    group.sample_size(10);
    for (name, model, file) in [
        (
            "bunny",
            "stanford-bunny/stanford-bunny.obj",
            "bunny.seams.ron",
        ),
        ("spot", "spot/spot.obj", "spot.seams.ron"),
    ] {
        let Some((mesh, seams)) = scaled(model, file) else {
            continue;
        };
        group.bench_function(name, |b| b.iter(|| segment(&mesh, Some(&seams)).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
