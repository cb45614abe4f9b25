//! One frame of the front end drawn into ratatui's `TestBackend`: a large patch (about 3000
//! stitches, 60 round) at 120×40 with the side panel, and at 80×24. Target: ≤ 2 ms a frame.

use criterion::{Criterion, criterion_group, criterion_main};
use knit3d::tui::{Action, App, Colours, Look, Progress, sample, ui};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn frame(c: &mut Criterion) {
    let project = sample::large_project(3000);
    let progress = Progress::new(&project);
    for (w, h) in [(120, 40), (80, 24)] {
        let mut app = App::new(
            project.clone(),
            &progress,
            "large".into(),
            Look {
                colours: Colours::True,
                ascii: false,
            },
        );
        app.update(Action::Resize {
            width: w,
            height: h,
        });
        for _ in 0..1500 {
            app.update(Action::Made);
        }
        let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
        c.bench_function(&format!("draw a 3000-stitch patch at {w}x{h}"), |b| {
            b.iter(|| {
                terminal.draw(|f| ui::draw(f, &app)).unwrap();
            })
        });
    }
}

criterion_group!(benches, frame);
criterion_main!(benches);
