//! The front end's speed. One frame drawn into ratatui's `TestBackend` (target: ≤ 2 ms a
//! frame): the Bunny's largest patch (generated from the shared model with its seam file) and a
//! synthetic 3000-stitch patch, at 120×40 with the side panel and at 80×24. And the 58k-stitch
//! Spot: opening its project as `knit3d open` does before the first frame (target ≤ 100 ms)
//! and a frame of its largest piece in the chart, the aligned chart and the 3D toy, at 80×24
//! and 100×30 (`cargo bench --bench tui -- 58k`).

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::fixtures::samples;
use knit3d::project::Project;
use knit3d::settings::{Scale, Settings};
use knit3d::tui::{self, Action, App, Colours, Look, Progress, progress, ui};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::path::{Path, PathBuf};

const LOOK: Look = Look {
    colours: Colours::True,
    ascii: false,
};
const OPTIONS: tui::Options = tui::Options {
    terms: None,
    ascii: false,
};

/// The Bunny through the real pipeline, if the shared model is there.
fn bunny() -> Option<Project> {
    let model = support::model("stanford-bunny/stanford-bunny.obj")?;
    let seams = support::fixture("bunny.seams.ron");
    let input = knit3d::pipeline::Input {
        model: &model,
        seams: seams.exists().then_some(seams.as_path()),
        settings: knit3d::settings::Settings::default(),
    };
    match knit3d::pipeline::generate(&input, &mut |_| {}) {
        Ok((p, _)) => Some(p),
        Err(e) => {
            eprintln!("no Bunny ({e}): benchmarking the synthetic patch only");
            None
        }
    }
}

fn frame(c: &mut Criterion) {
    let mut projects = vec![("3000-stitch patch", samples::large_project(3000))];
    if let Some(b) = bunny() {
        projects.push(("Bunny's largest patch", b));
    }
    for (what, project) in projects {
        let largest = (0..project.patches.len())
            .max_by_key(|&i| project.patches[i].stitch_count())
            .unwrap_or(0);
        let stitches = project.patches.get(largest).map_or(0, |p| p.stitch_count());
        let progress = Progress::new(&project);
        for (w, h) in [(120, 40), (80, 24)] {
            let look = Look {
                colours: Colours::True,
                ascii: false,
            };
            let mut app = App::new(project.clone(), &progress, "bench".into(), look);
            app.update(Action::Resize {
                width: w,
                height: h,
            });
            while app.patch != largest {
                app.update(Action::NextPatch);
            }
            // Half the patch made: filled and open stitches, the cursor mid-chart.
            for _ in 0..stitches / 2 {
                app.update(Action::Made);
            }
            let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
            c.bench_function(
                &format!("draw {what} ({stitches} stitches) at {w}x{h}"),
                |b| {
                    b.iter(|| {
                        terminal.draw(|f| ui::draw(f, &app)).unwrap();
                    })
                },
            );
        }
    }
}

/// The 58k-stitch Spot (50 cm at 3 mm stitches: `--size-mm 500 --stitch-width-mm 3
/// --row-height-mm 3`), generated and saved into a temporary directory, if the shared model is
/// there.
fn big_spot(dir: &Path) -> Option<PathBuf> {
    let model = support::model("spot/spot.obj")?;
    let seams = support::repo("tests/fixtures/spot.seams.ron");
    let input = knit3d::pipeline::Input {
        model: &model,
        seams: Some(&seams),
        settings: Settings {
            scale: Scale::SizeMm(500.0),
            stitch_width_mm: 3.0,
            row_height_mm: 3.0,
            ..Settings::default()
        },
    };
    let (project, _) = knit3d::pipeline::generate(&input, &mut |_| {}).expect("Spot generates");
    let path = dir.join("spot-58k.knit.ron");
    project.save(&path).expect("a temporary project");
    Some(path)
}

/// What `knit3d open` does before its first frame: take the project's lock, read the project
/// and its progress, make the app, save the progress, size the app to the terminal.
fn open(path: &Path, width: u16, height: u16) -> App {
    let mut saver = progress::Saver::lock(path).expect("the lock");
    let (mut app, _, absent) = tui::load(path, OPTIONS, LOOK).expect("the project opens");
    saver.keep(absent);
    saver.save(app.progress()).expect("progress saved");
    app.update(Action::Resize { width, height });
    app
}

/// Opening the 58k Spot's project (target ≤ 100 ms), and one frame of its largest piece in
/// each view (target ≤ 2 ms): the chart, the aligned chart (`a`) and the stuffed toy (`3`),
/// at 80×24 and 100×30.
fn big(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let Some(path) = big_spot(dir.path()) else {
        return;
    };
    // Once before timing: the progress file exists from then on, as when a crocheter comes back.
    let app = open(&path, 80, 24);
    let stitches = app.project.stitch_count();
    let mut group = c.benchmark_group("58k Spot");
    group.sample_size(20);
    group.bench_function(format!("open ({stitches} stitches)"), |b| {
        b.iter(|| open(&path, 80, 24))
    });
    let largest = (0..app.project.patches.len())
        .max_by_key(|&i| app.project.patches[i].stitch_count())
        .unwrap_or(0);
    let piece = app.project.patches[largest].stitch_count();
    for (w, h) in [(80, 24), (100, 30)] {
        let mut app = open(&path, w, h);
        while app.patch != largest {
            app.update(Action::NextPatch);
        }
        // Half the piece made: filled and open stitches, the cursor mid-chart.
        for _ in 0..piece / 2 {
            app.update(Action::Made);
        }
        let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
        for view in ["chart", "aligned chart", "toy"] {
            match view {
                "aligned chart" => app.update(Action::ToggleChart),
                // Back to the chart, with the toy beside it (simulated here, once).
                "toy" => {
                    app.update(Action::ToggleChart);
                    app.update(Action::ToggleToy);
                }
                _ => {}
            }
            group.bench_function(
                format!("draw the {view} of its largest piece ({piece} stitches) at {w}x{h}"),
                |b| {
                    b.iter(|| {
                        terminal.draw(|f| ui::draw(f, &app)).unwrap();
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, frame, big);
criterion_main!(benches);
