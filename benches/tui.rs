//! One frame of the front end drawn into ratatui's `TestBackend` (target: ≤ 2 ms a frame):
//! the Bunny's largest patch (generated from the shared model with its seam file) and a
//! synthetic 3000-stitch patch, at 120×40 with the side panel and at 80×24.

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::fixtures::samples;
use knit3d::project::Project;
use knit3d::tui::{Action, App, Colours, Look, Progress, ui};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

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

criterion_group!(benches, frame);
criterion_main!(benches);
