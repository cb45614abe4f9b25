//! The stuffed-shape simulation on Spot (release: `cargo bench --bench sim`).

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::pipeline::{self, Input};
use knit3d::settings::Settings;
use knit3d::sim;

fn simulate(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    for (name, model, seams) in [
        (
            "teddy",
            Some(support::repo("patterns/teddy.obj")),
            "patterns/teddy.seams.ron",
        ),
        (
            "spot",
            support::model("spot/spot.obj"),
            "tests/fixtures/spot.seams.ron",
        ),
    ] {
        let Some(model) = model else { continue };
        let seams = support::repo(seams);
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
