//! Whole-screen snapshots of the front end through ratatui's `TestBackend`: the text and every
//! cell's colours and modifiers (the buffer's `Debug` form lists style changes).

use knit3d::fixtures::samples;
use knit3d::tui::{Action, App, Colours, Look, Progress, ui};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn app(project: knit3d::project::Project, colours: Colours, size: (u16, u16)) -> App {
    let progress = Progress::new(&project);
    let mut app = App::new(
        project,
        &progress,
        "ball.knit.ron".into(),
        Look {
            colours,
            ascii: false,
        },
    );
    app.update(Action::Resize {
        width: size.0,
        height: size.1,
    });
    app
}

fn screen(app: &App) -> String {
    let mut terminal = Terminal::new(TestBackend::new(app.size.0, app.size.1)).unwrap();
    terminal.draw(|f| ui::draw(f, app)).unwrap();
    format!("{:?}", terminal.backend().buffer())
}

/// The index of the patch called `name`.
fn patch(app: &App, name: &str) -> usize {
    app.project
        .patches
        .iter()
        .position(|p| p.name == name)
        .unwrap_or_else(|| panic!("no patch {name:?}"))
}

/// Round 1 and half of round 2 made: made stitches filled, the cursor on round 2.
fn working(app: &mut App) {
    for _ in 0..9 {
        app.update(Action::Made);
    }
}

/// The example teddy, generated from `patterns/` by the real pipeline (once per test run).
fn teddy() -> knit3d::project::Project {
    static TEDDY: std::sync::OnceLock<knit3d::project::Project> = std::sync::OnceLock::new();
    TEDDY
        .get_or_init(|| {
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns");
            let model = dir.join("teddy.obj");
            let seams = dir.join("teddy.seams.ron");
            let input = knit3d::pipeline::Input {
                model: &model,
                seams: Some(&seams),
                settings: knit3d::settings::Settings::default(),
            };
            knit3d::pipeline::generate(&input, &mut |_| {})
                .expect("the teddy generates")
                .0
        })
        .clone()
}

// The teddy's screens follow the pipeline: when a stage changes the teddy's pattern on
// purpose, review and accept these two snapshots (`cargo insta review`, or without cargo-insta:
// `INSTA_UPDATE=always cargo test --test tui_snapshots teddy` and read the diff in git).
#[test]
fn teddy_80x24() {
    let mut a = app(teddy(), Colours::Palette256, (80, 24));
    working(&mut a);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn teddy_120x40_body() {
    let mut a = app(teddy(), Colours::True, (120, 40));
    let body = patch(&a, "body");
    while a.patch != body {
        a.update(Action::NextPatch);
    }
    for _ in 0..100 {
        a.update(Action::Made);
    }
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn ball_80x24_256_colours() {
    let mut a = app(samples::ball_project(), Colours::Palette256, (80, 24));
    working(&mut a);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn ball_120x40_true_colour() {
    let mut a = app(samples::ball_project(), Colours::True, (120, 40));
    working(&mut a);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn ball_80x24_no_colour_ascii() {
    let project = samples::ball_project();
    let progress = Progress::new(&project);
    let mut a = App::new(
        project,
        &progress,
        "ball".into(),
        Look {
            colours: Colours::None,
            ascii: true,
        },
    );
    a.update(Action::Resize {
        width: 80,
        height: 24,
    });
    working(&mut a);
    a.update(Action::LastRound);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn how_to_window_uk_terms() {
    let mut a = app(samples::ball_project(), Colours::True, (80, 24));
    working(&mut a);
    a.update(Action::ToggleTerms);
    a.update(Action::HowTo);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn keys_window_120x40() {
    let mut a = app(samples::ball_project(), Colours::True, (120, 40));
    a.update(Action::Keys);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn narrow_panel_behind_a_key() {
    let mut a = app(samples::ball_project(), Colours::Palette256, (80, 24));
    a.update(Action::TogglePanel);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn large_patch_scrolls_to_follow_the_cursor() {
    let mut a = app(samples::large_project(3000), Colours::None, (80, 24));
    for _ in 0..1500 {
        a.update(Action::Made);
    }
    a.update(Action::RoundEnd);
    insta::assert_snapshot!(screen(&a));
}

#[test]
fn clicking_a_drawn_stitch_puts_the_cursor_there() {
    let mut a = app(samples::ball_project(), Colours::None, (80, 24));
    let text = screen(&a);
    // Find round 3's row (the line starting "│3") and click its fourth stitch.
    let lines: Vec<&str> = text
        .lines()
        .filter(|l| l.trim_start().starts_with('"'))
        .collect();
    let row = lines.iter().position(|l| l.contains("│3  ")).unwrap() as u16;
    let col = lines[row as usize]
        .trim_start()
        .trim_start_matches('"')
        .chars()
        .position(|c| c == 'X')
        .unwrap() as u16;
    let click = knit3d::tui::click(&a, col + 6, row, false).expect("a stitch is there");
    a.update(click);
    assert_eq!(a.cursor(), (2, 3));
    let right_click = knit3d::tui::click(&a, col, row, true).expect("a stitch is there");
    a.update(right_click);
    assert_eq!(a.cursor(), (2, 0));
    assert!(a.window.is_some(), "a right click explains the stitch");
}

/// Text only (no styles): for the views whose layout is the point.
fn text(app: &App) -> String {
    let mut terminal = Terminal::new(TestBackend::new(app.size.0, app.size.1)).unwrap();
    terminal.draw(|f| ui::draw(f, app)).unwrap();
    let buf = terminal.backend().buffer();
    (0..buf.area.height)
        .map(|y| {
            (0..buf.area.width)
                .map(|x| buf[(x, y)].symbol().to_string())
                .collect::<String>()
                .trim_end()
                .to_string()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn aligned_chart_teddy_80x24() {
    let mut a = app(teddy(), Colours::None, (80, 24));
    working(&mut a);
    a.update(Action::ToggleChart);
    insta::assert_snapshot!(text(&a));
}

#[test]
fn aligned_chart_body_scrolls_with_the_cursor_100x30() {
    let mut a = app(teddy(), Colours::None, (100, 30));
    a.update(Action::ToggleChart);
    let body = patch(&a, "body");
    a.update(Action::ShowTab(body));
    for _ in 0..12 {
        a.update(Action::Up);
    }
    a.update(Action::RoundEnd);
    insta::assert_snapshot!(text(&a));
}

#[test]
fn colour_change_announced_one_stitch_ahead_80x24() {
    let mut a = app(samples::ball_project(), Colours::None, (80, 24));
    for _ in 0..11 {
        a.update(Action::Made);
    }
    insta::assert_snapshot!(text(&a));
}

#[test]
fn stuffing_prompt_80x24() {
    let mut a = app(teddy(), Colours::None, (80, 24));
    let after = a.finishes[0].stuff_after.unwrap();
    while a.prompt.is_none() {
        a.update(Action::Made);
    }
    assert_eq!(a.cursor().0, after);
    insta::assert_snapshot!(text(&a));
}

#[test]
fn assembly_checklist_100x30() {
    let mut a = app(teddy(), Colours::None, (100, 30));
    a.update(Action::PrevPatch);
    a.update(Action::Made);
    a.update(Action::Made);
    insta::assert_snapshot!(text(&a));
}

/// A twin piece at 80 columns: the status line (`left arm 1 of 2 … · light brown · X sc …`) is
/// longer than the screen, so it breaks between its parts onto a second line, never cut off;
/// so does a message longer than the hint line (marking a stitch out of order).
#[test]
fn twin_piece_status_line_wraps_at_80x24() {
    let mut a = app(teddy(), Colours::None, (80, 24));
    let arm = patch(&a, "left arm");
    a.update(Action::ShowTab(arm));
    a.update(Action::Up);
    a.update(Action::Right);
    a.update(Action::Made);
    let screen = text(&a);
    let lines: Vec<&str> = screen.lines().collect();
    let status = lines
        .iter()
        .position(|l| l.contains("left arm 1 of 2  Round 2/"))
        .expect("the status line");
    assert!(
        lines[status + 1].starts_with(" light brown · X sc"),
        "{screen}"
    );
    assert!(lines[status + 1].contains("% · toy "), "{screen}");
    assert!(
        lines[status + 2].contains("not made yet") && lines[status + 3].contains("there"),
        "{screen}"
    );
    assert!(lines.len() <= 24);
    insta::assert_snapshot!(screen);
}
