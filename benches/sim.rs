//! The stuffed-shape simulation on Spot (release: `cargo bench --bench sim`).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::pipeline::{self, Input};
use knit3d::settings::Settings;
use knit3d::sim;

fn simulate(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    for (name, model, seams) in [
        ("teddy", "patterns/teddy.obj", "patterns/teddy.seams.ron"),
        (
            "spot",
            "../shared/models/spot/spot.obj",
            "tests/fixtures/spot.seams.ron",
        ),
    ] {
        let (model, seams) = (root.join(model), root.join(seams));
        let input = Input {
            model: &model,
            seams: Some(&seams),
            settings: Settings::default(),
        };
        let (project, _) = pipeline::generate(&input, &mut |_| {}).expect("the model generates");
        group.bench_function(name, |b| b.iter(|| sim::stuff(&project, None)));
    }
    group.finish();
}

criterion_group!(benches, simulate);
criterion_main!(benches);
