//! The knitting companion (`knit3d open`): follow a pattern stitch by stitch in the terminal.
//!
//! The architecture is the simplest honest loop (ratatui's todo-list example, gitui's key map):
//!
//! * all state is in an [`App`]; keys and mouse become [`Action`]s through the one key map
//!   ([`keymap::BINDINGS`], which also writes the `?` list and the hint bar);
//! * [`App::update`] applies one action (unit-tested without a terminal);
//! * [`ui::draw`] draws the screen as a pure function of the app;
//! * after every action the progress is saved beside the project
//!   ([`progress::path_for`]), atomically, so a `kill -9` loses nothing.
//!
//! [`open`] runs it on the real terminal (its loop turns clicks into actions through the
//! layout: [`click`]; small projects made in code for its tests are in
//! `crate::fixtures::samples`).

pub mod aligned;
pub mod app;
pub mod chart;
pub mod howto;
pub mod keymap;
pub mod panel;
pub mod progress;
pub mod style;
pub mod toy3d;
pub mod ui;

pub use crate::pattern::Terms;
pub use app::App;
pub use keymap::Action;
pub use progress::Progress;
pub use style::{Colours, Look};

use std::io::stdout;
use std::path::Path;
use std::time::Duration;

use crossterm::event::{self, Event, KeyEventKind, MouseButton, MouseEventKind};
use crossterm::execute;

use crate::project::Project;
use crate::{Error, Result};

/// How to open a project.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Terms to use; `None` keeps what the progress file says (US the first time).
    pub terms: Option<Terms>,
    pub ascii: bool,
}

/// Loads `path` and its progress, fitted to the project (notes say what changed, if anything),
/// and the kept progress of patches no longer in the project.
pub fn load(
    path: &Path,
    options: Options,
    look: Look,
) -> Result<(App, Vec<String>, Vec<progress::PatchProgress>)> {
    let project = Project::load(path)?;
    let progress_path = progress::path_for(path);
    let (progress, notes) = match Progress::load(&progress_path)? {
        Some(mut p) => {
            let notes = p.reconcile(&project);
            (p, notes)
        }
        None => (Progress::new(&project), Vec::new()),
    };
    let absent = progress.absent(&project);
    let title = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| crate::files::printable(&n.to_string_lossy()).into_owned(),
    );
    let mut app = App::new(project, &progress, title, look);
    if let Some(t) = options.terms {
        app.terms = t;
    }
    Ok((app, notes, absent))
}

/// Opens the project at `path` in the terminal until the user quits (or SIGHUP, SIGINT,
/// SIGTERM: the terminal is restored, and the progress is already saved).
pub fn open(path: &Path, options: Options) -> Result<()> {
    let look = Look {
        colours: Colours::from_env(),
        ascii: options.ascii,
    };
    // One follower per project: a second `open` is refused before it reads anything.
    let mut saver = progress::Saver::lock(path)?;
    let (mut app, notes, absent) = load(path, options, look)?;
    saver.keep(absent);
    if !notes.is_empty() {
        let mut lines = vec![
            "This project was regenerated since you last worked on it.".to_string(),
            String::new(),
        ];
        lines.extend(notes);
        app.window = Some(app::Window::Notice { lines, scroll: 0 });
    }
    // Save straight away: a reconciled progress is written before any key, so the note is
    // shown once and the file always matches the project.
    saver.save(app.progress())?;

    // A dropped SSH connection (SIGHUP), Ctrl-C from outside raw mode or `kill -INT` (SIGINT),
    // a polite kill (SIGTERM): restore the terminal and leave at once. crossterm's poll can
    // spin on a dead tty without returning, so a flag checked by the loop would never be read;
    // a thread of its own hears the signal instead. Progress is saved after every action
    // (atomically), so leaving at once loses nothing.
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGHUP, SIGINT, SIGTERM])
        .map_err(|e| Error::io(path, e))?;
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            let _ = execute!(
                stdout(),
                event::DisableMouseCapture,
                crossterm::cursor::Show
            );
            ratatui::restore();
            std::process::exit(128 + signal);
        }
    });

    let mut terminal = ratatui::try_init().map_err(|e| Error::io("the terminal", e))?;
    // ratatui's panic hook restores raw mode and the screen; add mouse capture to what is undone.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let _ = execute!(stdout(), event::DisableMouseCapture);
        hook(info);
    }));
    let _ = execute!(stdout(), event::EnableMouseCapture);
    let result = run(&mut terminal, &mut app, &mut saver);
    let _ = execute!(stdout(), event::DisableMouseCapture);
    ratatui::restore();
    result
}

fn run(
    terminal: &mut ratatui::DefaultTerminal,
    app: &mut App,
    saver: &mut progress::Saver,
) -> Result<()> {
    let tty = |e| Error::io("the terminal", e);
    let size = terminal.size().map_err(tty)?;
    app.update(Action::Resize {
        width: size.width,
        height: size.height,
    });
    let mut dirty = true;
    // `q` pressed once while the progress could not be saved: the next `q` quits anyway.
    let mut warned = false;
    while !app.quit {
        // Draw only when something changed: no flicker, nothing sent over a quiet SSH link.
        if dirty {
            terminal.draw(|f| ui::draw(f, app)).map_err(tty)?;
            dirty = false;
        }
        if !event::poll(Duration::from_millis(250)).map_err(tty)? {
            continue;
        }
        let Some(action) = action_for(&event::read().map_err(tty)?, app) else {
            continue;
        };
        app.now = now();
        app.update(action);
        dirty = true;
        if let Err(e) = saver.save(app.progress()) {
            app.message = Some(format!("could not save your progress: {e}"));
        }
        if app.quit && saver.failed.is_some() && !warned {
            app.quit = false;
            warned = true;
            // The key facts first: a status line is cut at the terminal's width.
            app.message = Some(format!(
                "Progress NOT saved: q again quits without it ({})",
                saver.failed.as_deref().unwrap_or_default()
            ));
        } else if saver.failed.is_none() {
            warned = false;
        }
    }
    Ok(())
}

/// Seconds since the Unix epoch: the timer's clock.
fn now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// What a terminal event means for `app`. A click is turned into the stitch or tab drawn
/// under it here, through the layout, so the app itself knows nothing of the screen.
pub fn action_for(event: &Event, app: &App) -> Option<Action> {
    match event {
        Event::Key(key) if key.kind != KeyEventKind::Release => {
            keymap::action_for(key, app.context())
        }
        Event::Mouse(m) => match m.kind {
            MouseEventKind::Down(MouseButton::Left | MouseButton::Right) => {
                let explain = m.kind == MouseEventKind::Down(MouseButton::Right);
                click(app, m.column, m.row, explain)
            }
            _ if app.prompt.is_some() => None,
            MouseEventKind::ScrollUp if app.window.is_some() => Some(Action::ScrollUp),
            MouseEventKind::ScrollDown if app.window.is_some() => Some(Action::ScrollDown),
            MouseEventKind::ScrollUp => Some(Action::Up),
            MouseEventKind::ScrollDown => Some(Action::Down),
            _ => None,
        },
        Event::Resize(width, height) => Some(Action::Resize {
            width: *width,
            height: *height,
        }),
        _ => None,
    }
}

/// A click at (`column`, `row`): closes an open window; else selects the stitch or the tab
/// drawn there.
pub fn click(app: &App, column: u16, row: u16, explain: bool) -> Option<Action> {
    if app.window.is_some() {
        return Some(Action::Close);
    }
    if app.prompt.is_some() {
        return None;
    }
    let areas = ui::layout(app);
    if let Some(i) = ui::tab_at(app, areas.tabs, column, row) {
        return Some(Action::ShowTab(i));
    }
    if app.on_assembly {
        return None;
    }
    let (round, stitch) = if app.aligned {
        aligned::View::new(app, areas.chart).stitch_at(app, column, row)?
    } else {
        chart::View::new(app, areas.chart).stitch_at(column, row)?
    };
    Some(Action::Select {
        round,
        stitch,
        explain,
    })
}
