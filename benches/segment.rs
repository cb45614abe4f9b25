//! Segmentation of the shared models with their seam files (tests/fixtures), scaled to a
//! 150 mm toy as the pipeline does: the Bunny at full scan resolution (69k triangles, four
//! plane cuts) and Spot (5.9k triangles, ten plane cuts).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::mesh::{Mesh, load_obj};
use knit3d::seams::{self, SeamFile};
use knit3d::segment::segment;

fn scaled(model: &str, seams_file: &str) -> (Mesh, SeamFile) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (mut mesh, _) = load_obj(&root.join("../shared/models").join(model)).expect("model");
    let path = root.join("tests/fixtures").join(seams_file);
    let text = std::fs::read_to_string(&path).expect("seam file");
    let seams = seams::parse(&text, &path).expect("seam file parses");
    let (lo, hi) = mesh.bounds();
    let factor = 150.0 / (hi - lo).max_element();
    mesh.scale(factor);
    (mesh, seams.scaled(factor))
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
        let (mesh, seams) = scaled(model, file);
        group.bench_function(name, |b| b.iter(|| segment(&mesh, Some(&seams)).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
