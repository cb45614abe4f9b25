//! The stuffed-shape simulation on the teddy, Spot and the 58k-stitch Spot (release:
//! `cargo bench --bench sim`).

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::pipeline::{self, Input};
use knit3d::settings::{Scale, Settings};
use knit3d::sim;

fn simulate(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    // The 58k-stitch Spot: 50 cm at 3 mm stitches (32 times the stitches of the default).
    let big = Settings {
        scale: Scale::SizeMm(500.0),
        stitch_width_mm: 3.0,
        row_height_mm: 3.0,
        ..Settings::default()
    };
    for (name, model, seams, settings) in [
        (
            "teddy",
            Some(support::repo("patterns/teddy.obj")),
            "patterns/teddy.seams.ron",
            Settings::default(),
        ),
        (
            "spot",
            support::model("spot/spot.obj"),
            "tests/fixtures/spot.seams.ron",
            Settings::default(),
        ),
        (
            "spot-58k",
            support::model("spot/spot.obj"),
            "tests/fixtures/spot.seams.ron",
            big,
        ),
    ] {
        let Some(model) = model else { continue };
        let seams = support::repo(seams);
        let input = Input {
            model: &model,
            seams: Some(&seams),
            settings,
        };
        let (project, _) = pipeline::generate(&input, &mut |_| {}).expect("the model generates");
        group.bench_function(name, |b| b.iter(|| sim::stuff(&project, None)));
    }
    group.finish();
}

criterion_group!(benches, simulate);
criterion_main!(benches);
