//! Mutation fuzzing of the four readers: OBJ models, seam files, project files, progress files.
//!
//! Each case takes one of our good files and damages it: byte flips, truncations, deleted
//! ranges, splices of one part into another, and numbers replaced by hostile ones (`-1`,
//! `4294967295`, `1e300`, `inf`, `NaN`, ...). Whatever comes out, the reader must return a
//! value or a clean bad-input error (exit status 2, one line, naming the file), never panic or
//! hang; and what a reader accepts must be usable: an accepted project is printed, exported
//! and estimated, an accepted progress file is fitted to its project and opened in the app.
//!
//! `KNIT3D_FUZZ_CASES` sets the cases per reader (default 200, kept fast for CI), e.g.
//! `KNIT3D_FUZZ_CASES=20000 cargo test --release --test fuzz_readers` for a longer run.

mod support;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use knit3d::Error;
use knit3d::project::Project;
use knit3d::tui::progress::Progress;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn patterns(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("patterns")
        .join(name)
}

fn cases() -> u32 {
    std::env::var("KNIT3D_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200)
}

/// One damage to a file.
#[derive(Clone, Debug)]
enum Damage {
    Flip {
        at: usize,
        byte: u8,
    },
    Truncate {
        at: usize,
    },
    Delete {
        at: usize,
        len: usize,
    },
    /// Copies `len` bytes from `from` and inserts them at `to`.
    Splice {
        from: usize,
        len: usize,
        to: usize,
    },
    /// Replaces the number (run of digits) at or after `at` by `hostile[which]`.
    Number {
        at: usize,
        which: usize,
    },
}

const HOSTILE: &[&str] = &[
    "-1",
    "0",
    "4294967295",
    "18446744073709551615",
    "99999999999999999999999",
    "1e300",
    "-1e300",
    "1e-300",
    "inf",
    "NaN",
    "65535",
    "2147483648",
];

fn damage() -> impl Strategy<Value = Damage> {
    let at = any::<usize>();
    prop_oneof![
        3 => (at, any::<u8>()).prop_map(|(at, byte)| Damage::Flip { at, byte }),
        1 => at.prop_map(|at| Damage::Truncate { at }),
        1 => (at, 1usize..64).prop_map(|(at, len)| Damage::Delete { at, len }),
        1 => (at, 1usize..256, any::<usize>())
            .prop_map(|(from, len, to)| Damage::Splice { from, len, to }),
        4 => (at, 0..HOSTILE.len()).prop_map(|(at, which)| Damage::Number { at, which }),
    ]
}

fn apply(bytes: &mut Vec<u8>, d: &Damage) {
    if bytes.is_empty() {
        return;
    }
    let n = bytes.len();
    match *d {
        Damage::Flip { at, byte } => bytes[at % n] = byte,
        Damage::Truncate { at } => bytes.truncate(at % n),
        Damage::Delete { at, len } => {
            let a = at % n;
            bytes.drain(a..(a + len).min(n));
        }
        Damage::Splice { from, len, to } => {
            let a = from % n;
            let piece = bytes[a..(a + len).min(n)].to_vec();
            let t = to % n;
            bytes.splice(t..t, piece);
        }
        Damage::Number { at, which } => {
            let start = at % n;
            let Some(first) = (start..n).find(|&i| bytes[i].is_ascii_digit()) else {
                return;
            };
            let end = (first..n)
                .find(|&i| !(bytes[i].is_ascii_digit() || bytes[i] == b'.'))
                .unwrap_or(n);
            bytes.splice(first..end, HOSTILE[which].bytes());
        }
    }
}

/// A bad-input error must be exit status 2, one line, naming the file.
fn clean_error(e: &Error, path: &Path) -> std::result::Result<(), TestCaseError> {
    let text = e.to_string();
    prop_assert_eq!(e.exit_code(), 2, "{}", text);
    prop_assert!(!text.contains('\n'), "one line: {}", text);
    prop_assert!(
        text.starts_with(&path.display().to_string()),
        "names the file: {}",
        text
    );
    Ok(())
}

struct Outcome {
    accepted: AtomicUsize,
    refused: AtomicUsize,
}

/// Runs `check` on `cases()` damaged copies of `good`, written to `file` each time.
fn fuzz(
    name: &str,
    good: &[u8],
    file: &Path,
    check: impl Fn(&Path) -> std::result::Result<bool, TestCaseError>,
) {
    let outcome = Outcome {
        accepted: AtomicUsize::new(0),
        refused: AtomicUsize::new(0),
    };
    let config = Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    runner
        .run(&prop::collection::vec(damage(), 1..4), |damages| {
            let mut bytes = good.to_vec();
            for d in &damages {
                apply(&mut bytes, d);
            }
            std::fs::write(file, &bytes).unwrap();
            let accepted = check(file)?;
            let counter = if accepted {
                &outcome.accepted
            } else {
                &outcome.refused
            };
            counter.fetch_add(1, Ordering::Relaxed);
            Ok(())
        })
        .unwrap();
    eprintln!(
        "fuzz {name}: {} cases, {} accepted, {} refused cleanly, no panic",
        cases(),
        outcome.accepted.load(Ordering::Relaxed),
        outcome.refused.load(Ordering::Relaxed)
    );
}

/// A fresh, empty directory for one test (removed when dropped).
fn scratch(name: &str) -> support::Scratch {
    support::scratch(&format!("fuzz-{name}"))
}

/// A small OBJ with what the reader handles beyond triangles: groups, quads and an N-gon,
/// texture coordinates, vertex colours, materials (the MTL beside it), a comment.
const SMALL_OBJ: &str = "# a box\nmtllib box.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\n\
v 0 1 0 1 1 0\nv 0 0 1 0 1 1\nv 1 0 1 1 0 1\nv 1 1 1 1 1 1\nv 0 1 1 0 0 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
o bottom\nusemtl red\nf 1/1 4/4 3/3 2/2\no top\nusemtl blue\nf 5/1 6/2 7/3 8/4\n\
g sides\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
const SMALL_MTL: &str = "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\nmap_Kd nothing.png\n";

#[test]
fn damaged_models_are_read_or_refused_cleanly() {
    let dir = scratch("obj");
    let file = dir.join("model.obj");
    fuzz(
        "ball.obj",
        &std::fs::read(patterns("ball.obj")).unwrap(),
        &file,
        |path| match knit3d::mesh::load_obj(path) {
            Ok(_) => Ok(true),
            Err(e) => clean_error(&e, path).map(|()| false),
        },
    );
    std::fs::write(dir.join("box.mtl"), SMALL_MTL).unwrap();
    let file = dir.join("box.obj");
    fuzz(
        "box.obj",
        SMALL_OBJ.as_bytes(),
        &file,
        |path| match knit3d::mesh::load_obj(path) {
            Ok(_) => Ok(true),
            Err(e) => clean_error(&e, path).map(|()| false),
        },
    );
}

#[test]
fn damaged_seam_files_are_read_or_refused_cleanly() {
    let dir = scratch("seams");
    for name in ["teddy.seams.ron", "ball.seams.ron"] {
        let file = dir.join(name);
        fuzz(
            name,
            &std::fs::read(patterns(name)).unwrap(),
            &file,
            |path| {
                let parsed = knit3d::files::read_text(path, knit3d::files::MAX_SEAMS_BYTES, "seam")
                    .and_then(|text| knit3d::seams::parse(&text, path));
                match parsed {
                    Ok(_) => Ok(true),
                    Err(e) => clean_error(&e, path).map(|()| false),
                }
            },
        );
    }
}

/// Everything that reads an accepted project, run for the panic it must not have.
fn use_project(project: &Project) {
    use knit3d::export::{TextFormat, written_pattern};
    use knit3d::pattern::Terms;
    let _ = written_pattern(project, Terms::Us, TextFormat::Text);
    let _ = written_pattern(project, Terms::Uk, TextFormat::Markdown);
    let _ = knit3d::export::json::to_json(project);
    let _ = knit3d::export::svg::chart_sheet(project, Terms::Us);
    let _ = knit3d::export::obj::to_obj(project, None);
    let _ = knit3d::yarn::estimate(project);
    let progress = Progress::new(project);
    let mut app = knit3d::tui::App::new(project.clone(), &progress, "p".into(), look());
    for action in [knit3d::tui::Action::Made, knit3d::tui::Action::NextPatch] {
        app.update(action);
    }
    draw(&app);
}

fn look() -> knit3d::tui::Look {
    knit3d::tui::Look {
        colours: knit3d::tui::Colours::None,
        ascii: false,
    }
}

/// Draws the app on a test terminal (no tty), for the panic it must not have.
fn draw(app: &knit3d::tui::App) {
    let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(100, 30)).unwrap();
    terminal.draw(|f| knit3d::tui::ui::draw(f, app)).unwrap();
}

#[test]
fn damaged_projects_are_read_and_usable_or_refused_cleanly() {
    let dir = scratch("project");
    let file = dir.join("ball.knit.ron");
    fuzz(
        "ball.knit.ron",
        &std::fs::read(patterns("ball.knit.ron")).unwrap(),
        &file,
        |path| match Project::load(path) {
            Ok(project) => {
                use_project(&project);
                Ok(true)
            }
            Err(e) => clean_error(&e, path).map(|()| false),
        },
    );
}

#[test]
fn damaged_progress_is_read_and_usable_or_refused_cleanly() {
    let dir = scratch("progress");
    let project = knit3d::fixtures::samples::ball_project();
    let mut good = Progress::new(&project);
    good.patches[0].made = vec![(0, 20), (25, 30)];
    good.patches[0].cursor = (3, 2);
    good.patches[1].made = vec![(0, 8)];
    good.history.push(knit3d::tui::progress::Mark {
        patch: "ball".into(),
        first: 25,
        count: 5,
    });
    let file = dir.join("ball.knit.progress.ron");
    fuzz(
        "progress",
        good.to_ron().as_bytes(),
        &file,
        |path| match Progress::load(path) {
            Ok(Some(mut p)) => {
                p.reconcile(&project);
                let mut app = knit3d::tui::App::new(project.clone(), &p, "ball".into(), look());
                for action in [
                    knit3d::tui::Action::Undo,
                    knit3d::tui::Action::Made,
                    knit3d::tui::Action::NextPatch,
                    knit3d::tui::Action::Undo,
                ] {
                    app.update(action);
                }
                let _ = app.progress().to_ron();
                draw(&app);
                Ok(true)
            }
            Ok(None) => Ok(false),
            Err(e) => clean_error(&e, path).map(|()| false),
        },
    );
}
