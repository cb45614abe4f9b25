//! Loading the shared models: the Bunny at full scan resolution (35k vertices, 69k triangles,
//! 2.4 MB of text), the unwelded Teapot and the textured Spot (with its 1024² PNG); and
//! `clean` alone on the Bunny as a triangle soup (every face with its own vertices), and the
//! nearest-point index over the Bunny's surface.

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::mesh::closest::SurfaceIndex;
use knit3d::mesh::{Mesh, clean, load_obj};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("mesh");
    group.sample_size(10);
    for (name, file) in [
        ("load bunny", "stanford-bunny/stanford-bunny.obj"),
        ("load teapot", "teapot/teapot.obj"),
        ("load spot_textured", "spot/spot_textured.obj"),
    ] {
        let Some(path) = support::model(file) else {
            continue;
        };
        group.bench_function(name, |b| b.iter(|| load_obj(&path).unwrap()));
    }
    let Some(bunny_path) = support::model("stanford-bunny/stanford-bunny.obj") else {
        group.finish();
        return;
    };
    let (bunny, _) = load_obj(&bunny_path).unwrap();
    let soup = Mesh {
        positions: bunny
            .triangles
            .iter()
            .flat_map(|t| t.map(|v| bunny.positions[v as usize]))
            .collect(),
        triangles: (0..bunny.triangles.len() as u32)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect(),
        ..bunny.clone()
    };
    group.bench_function("clean bunny soup", |b| {
        b.iter(|| clean(soup.clone()).unwrap())
    });
    group.bench_function("surface index bunny", |b| {
        b.iter(|| SurfaceIndex::new(&bunny.positions, &bunny.triangles))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
