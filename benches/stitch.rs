//! Resampling, linking and pattern building on synthetic contours of a 150 mm sphere (5 mm
//! stitches): a hemisphere open at its equator (24 rounds, 94 stitches at the equator) and
//! the sphere open in a small cap (increases then decreases, 45 rounds); mirror twins of two
//! such spheres; and writing a project of 20 000 stitches as text.

use std::f64::consts::{PI, TAU};

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use knit3d::settings::Settings;
use knit3d::wrap::{Centre, Contours};
use knit3d::{pattern, stitch};

/// Latitude circles of a sphere of radius `r`, from polar angle `from` down to the pole at
/// −Y, every `h` of arc, with as many vertices as marching triangles would give on a mesh of
/// about 3000 vertices.
fn sphere(r: f64, h: f64, from: f64) -> Contours {
    let mut loops = Vec::new();
    let mut polar = from;
    while (PI - polar) * r >= 0.5 * h {
        let rho = r * polar.sin();
        let n = ((TAU * rho / 4.0).ceil() as usize).max(8);
        loops.push(
            (0..n)
                .map(|i| {
                    let a = TAU * i as f64 / n as f64 + polar;
                    DVec3::new(rho * a.cos(), r * polar.cos(), rho * a.sin())
                })
                .collect(),
        );
        polar += h / r;
    }
    Contours {
        loops,
        centre: Centre::Point(DVec3::new(0.0, -r, 0.0)),
        warnings: Vec::new(),
    }
}

fn bench(c: &mut Criterion) {
    let settings = Settings::default();
    let hemisphere = sphere(75.0, 5.0, PI / 2.0);
    let open_sphere = sphere(75.0, 5.0, 0.1);
    c.bench_function("stitch hemisphere 150 mm", |b| {
        b.iter(|| {
            stitch::stitch(
                std::hint::black_box(&hemisphere),
                settings.stitch_width_mm,
                settings.row_height_mm,
                settings.seed,
            )
        })
    });
    c.bench_function("stitch sphere 150 mm", |b| {
        b.iter(|| {
            stitch::stitch(
                std::hint::black_box(&open_sphere),
                settings.stitch_width_mm,
                settings.row_height_mm,
                settings.seed,
            )
        })
    });
    let mesh = stitch::stitch(
        &open_sphere,
        settings.stitch_width_mm,
        settings.row_height_mm,
        settings.seed,
    );
    c.bench_function("pattern::build sphere 150 mm", |b| {
        b.iter(|| pattern::build(std::hint::black_box(&mesh), "sphere"))
    });
    // Two pieces that are mirror images (the sphere and the sphere mirrored in x, moved
    // aside): make_twins tries its 48 motions of one onto the other.
    let left = pattern::build(&mesh, "left");
    let mut right = left.clone();
    right.name = "right".into();
    for s in right.rounds.iter_mut().flat_map(|r| &mut r.stitches) {
        s.pos[0] = 300.0 - s.pos[0];
    }
    c.bench_function("pattern::make_twins mirrored spheres", |b| {
        b.iter_batched(
            || vec![left.clone(), right.clone()],
            |mut patterns| pattern::make_twins(&mut patterns, settings.stitch_width_mm),
            criterion::BatchSize::SmallInput,
        )
    });
    // Saving: a project of 20 000 stitches as text.
    let project = knit3d::fixtures::samples::large_project(20_000);
    c.bench_function("Project::to_ron 20k stitches", |b| {
        b.iter(|| std::hint::black_box(&project).to_ron())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
