//! The whole `generate` run on real models (release: `cargo bench --bench pipeline`).

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::pipeline::{self, Input};
use knit3d::settings::Settings;

/// (name, model, seam file) of the models that are here: the public ones may be absent.
fn models() -> Vec<(&'static str, std::path::PathBuf, std::path::PathBuf)> {
    let mut models = vec![(
        "teddy",
        support::repo("patterns/teddy.obj"),
        support::repo("patterns/teddy.seams.ron"),
    )];
    for (name, model, seams) in [
        ("spot", "spot/spot.obj", "spot.seams.ron"),
        (
            "bunny",
            "stanford-bunny/stanford-bunny.obj",
            "bunny.seams.ron",
        ),
    ] {
        if let Some(model) = support::model(model) {
            models.push((name, model, support::fixture(seams)));
        }
    }
    models
}

fn generate(c: &mut Criterion) {
    let mut group = c.benchmark_group("generate");
    group.sample_size(10);
    for (name, model, seams) in models() {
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
