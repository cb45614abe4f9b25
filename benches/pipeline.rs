//! The whole `generate` run on real models (release: `cargo bench --bench pipeline`).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::pipeline::{self, Input};
use knit3d::settings::Settings;

fn models() -> [(&'static str, &'static str, &'static str); 3] {
    [
        ("teddy", "patterns/teddy.obj", "patterns/teddy.seams.ron"),
        (
            "spot",
            "../shared/models/spot/spot.obj",
            "tests/fixtures/spot.seams.ron",
        ),
        (
            "bunny",
            "../shared/models/stanford-bunny/stanford-bunny.obj",
            "tests/fixtures/bunny.seams.ron",
        ),
    ]
}

fn generate(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut group = c.benchmark_group("generate");
    group.sample_size(10);
    for (name, model, seams) in models() {
        let (model, seams) = (root.join(model), root.join(seams));
        let input = Input {
            model: &model,
            seams: Some(&seams),
            settings: Settings::default(),
        };
        group.bench_function(name, |b| {
            b.iter(|| pipeline::generate(&input, &mut |_| {}).expect("the model generates"))
        });
    }
    group.finish();
}

criterion_group!(benches, generate);
criterion_main!(benches);
