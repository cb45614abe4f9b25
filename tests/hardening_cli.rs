//! The real binary against hostile inputs and outputs: devices, FIFOs, links, a full disk, a
//! closed pipe, an output that is an input, absurd sizes, edited project files, names with
//! control characters. Every one is one line on stderr and exit status 2 (bad input) or 1
//! (anything else); never a panic, never a hang, never an input replaced.

mod support;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};
use support::tmux::Tmux;

const BIN: &str = env!("CARGO_BIN_EXE_knit3d");

fn patterns() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns")
}

/// A fresh directory holding copies of the ball's model, seams and project (removed when
/// dropped).
fn workdir(name: &str) -> support::Scratch {
    let dir = support::scratch(&format!("harden-{name}"));
    for f in ["ball.obj", "ball.seams.ron", "ball.knit.ron"] {
        std::fs::copy(patterns().join(f), dir.join(f)).unwrap();
    }
    dir
}

/// Runs knit3d with `args`, killing it (and failing) if it takes over 60 s: a hang is a bug.
fn run_in(dir: &Path, args: &[&str], stdout: Stdio) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("knit3d {args:?} hung");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn run(dir: &Path, args: &[&str]) -> Output {
    run_in(dir, args, Stdio::piped())
}

/// Expects exit status `code` and one line on stderr containing each of `says`.
fn fails(out: &Output, code: i32, says: &[&str]) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.starts_with("knit3d: "), "{err}");
    for s in says {
        assert!(err.contains(s), "{s:?} not in {err}");
    }
    err
}

#[test]
fn devices_fifos_and_directories_are_refused_at_once_naming_the_file() {
    let dir = workdir("devices");
    let fifo = dir.join("pipe.obj");
    let have_fifo = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    let mut cases = vec![
        ("/dev/zero".to_string(), "a character device"),
        (dir.display().to_string(), "a directory"),
    ];
    if have_fifo {
        cases.push((fifo.display().to_string(), "a FIFO"));
    }
    for (path, says) in &cases {
        let out = run(&dir, &["generate", path, "-o", "out.knit.ron"]);
        fails(&out, 2, &[path, says]);
        let out = run(
            &dir,
            &["generate", "ball.obj", "--seams", path, "-o", "o.knit.ron"],
        );
        fails(&out, 2, &[path, says]);
        let out = run(&dir, &["print", path]);
        fails(&out, 2, &[path, says]);
    }
    assert!(!dir.join("out.knit.ron").exists());
}

#[test]
fn a_model_passed_as_the_seam_file_is_named_as_no_seam_file() {
    let dir = workdir("model-as-seams");
    let out = run(
        &dir,
        &[
            "generate",
            "ball.obj",
            "--seams",
            "ball.obj",
            "-o",
            "o.knit.ron",
        ],
    );
    fails(&out, 2, &["ball.obj:", "not a seam file"]);
    assert!(!dir.join("o.knit.ron").exists());
}

#[test]
fn an_output_never_replaces_an_input() {
    let dir = workdir("inputs");
    let before: Vec<Vec<u8>> = ["ball.obj", "ball.seams.ron", "ball.knit.ron"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    let spelled = format!("../{}/ball.obj", dir.file_name().unwrap().to_string_lossy());
    for target in ["ball.obj", "ball.seams.ron", spelled.as_str()] {
        let out = run(
            &dir,
            &[
                "generate",
                "ball.obj",
                "--seams",
                "ball.seams.ron",
                "-o",
                target,
            ],
        );
        fails(&out, 2, &["refusing to write over it"]);
    }
    for (format, target) in [
        ("json", "ball.knit.ron"),
        ("obj", "ball.obj"),
        ("md", "ball.seams.ron"),
    ] {
        let out = run(
            &dir,
            &["export", "ball.knit.ron", "--format", format, "-o", target],
        );
        fails(&out, 2, &["refusing to write over it"]);
    }
    let after: Vec<Vec<u8>> = ["ball.obj", "ball.seams.ron", "ball.knit.ron"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    assert!(before == after, "the inputs are untouched");
}

#[test]
fn a_full_disk_or_a_closed_pipe_is_an_error_not_a_panic() {
    let dir = workdir("full");
    if Path::new("/dev/full").exists() {
        let out = run(
            &dir,
            &[
                "export",
                "ball.knit.ron",
                "--format",
                "json",
                "-o",
                "/dev/full",
            ],
        );
        fails(&out, 1, &["/dev/full"]);
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = run_in(&dir, &["print", "ball.knit.ron"], Stdio::from(full));
        fails(&out, 1, &["standard output"]);
        // /dev/null is a device too, but one that can be written through.
        let out = run(
            &dir,
            &[
                "export",
                "ball.knit.ron",
                "--format",
                "md",
                "-o",
                "/dev/null",
            ],
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // `knit3d print … | head -c 10`: the reader leaves early.
    let mut child = Command::new(BIN)
        .args(["print", "ball.knit.ron"])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 10];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(matches!(out.status.code(), Some(0 | 1)), "{err}");
}

#[test]
fn links_are_written_through_and_fifos_are_not_replaced() {
    let dir = workdir("links");
    std::fs::write(dir.join("real.json"), "old").unwrap();
    std::os::unix::fs::symlink("real.json", dir.join("link.json")).unwrap();
    let out = run(
        &dir,
        &[
            "export",
            "ball.knit.ron",
            "--format",
            "json",
            "-o",
            "link.json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::symlink_metadata(dir.join("link.json"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(dir.join("real.json"))
            .unwrap()
            .contains("knit3d-pattern")
    );
    let fifo = dir.join("out.json");
    if Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        let out = run(
            &dir,
            &[
                "export",
                "ball.knit.ron",
                "--format",
                "json",
                "-o",
                "out.json",
            ],
        );
        fails(&out, 2, &["out.json", "a FIFO"]);
        use std::os::unix::fs::FileTypeExt;
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }
    // Nothing but what we made is left in the directory: no temporary files.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("tmp"))
        .collect();
    assert!(names.is_empty(), "{names:?}");
}

#[test]
fn absurd_sizes_are_refused_naming_the_limit() {
    let dir = workdir("sizes");
    for (flag, value) in [
        ("--size-mm", "1e-300"),
        ("--size-mm", "1e300"),
        ("--unit-mm", "1e-300"),
        ("--skein-m", "1e-300"),
        ("--stitch-width-mm", "1e300"),
        ("--row-height-mm", "0"),
        ("--stitches-per-minute", "1e-300"),
        ("--tail-cm", "1e300"),
        ("--yarn-cm-per-stitch", "1e-300"),
        ("--colors", "100000"),
    ] {
        let out = run(
            &dir,
            &["generate", "ball.obj", "-o", "x.knit.ron", flag, value],
        );
        fails(&out, 2, &[flag, "must be from"]);
    }
    let out = run(
        &dir,
        &[
            "generate",
            "ball.obj",
            "-o",
            "x.knit.ron",
            "--swatch",
            "0,0,1",
        ],
    );
    fails(&out, 2, &["--swatch"]);
}

/// The ball's project with `from` replaced by `to` (once), printed.
fn edited(dir: &Path, from: &str, to: &str) -> Output {
    let text = std::fs::read_to_string(dir.join("ball.knit.ron")).unwrap();
    assert!(text.contains(from), "{from}");
    std::fs::write(dir.join("edited.knit.ron"), text.replacen(from, to, 1)).unwrap();
    run(dir, &["print", "edited.knit.ron"])
}

#[test]
fn an_edited_project_is_refused_with_the_place_and_what_is_wrong() {
    let dir = workdir("edited");
    for (from, to, says) in [
        (
            "colour: 0,",
            "colour: 999,",
            "colour 999 is not in the palette",
        ),
        // The ball's first sc worked into one stitch is in round 3 (round 2 is inc x6).
        ("into: 1, makes: 1", "into: 4294967295, makes: 1", "round 3"),
        (
            "(kind: sc, into: 1, makes: 1",
            "(kind: inc, into: 1, makes: 1",
            "round 3",
        ),
        ("skein_m: 100.0", "skein_m: 1e-300", "--skein-m"),
        (
            "stitch_width_mm: 5.0",
            "stitch_width_mm: inf",
            "--stitch-width-mm",
        ),
        (
            "model_unit_mm: 75.0",
            "model_unit_mm: -1.0",
            "model_unit_mm",
        ),
        (
            "name: \"ball\"",
            "name: \"ba\\u{1b}[2Jll\"",
            "control characters",
        ),
        ("pos: (2.485767", "pos: (1e300", "not finite"),
        (
            "start: MagicRing",
            "start: Chain(base: 4294967295, path: [])",
            "round 1",
        ),
    ] {
        let out = edited(&dir, from, to);
        let err = fails(&out, 2, &["edited.knit.ron: damaged project file", says]);
        assert!(!err.contains('\x1b'), "{err}");
    }
    // Half a file (a disk that filled up mid-copy).
    let text = std::fs::read(dir.join("ball.knit.ron")).unwrap();
    std::fs::write(dir.join("half.knit.ron"), &text[..text.len() / 2]).unwrap();
    fails(
        &run(&dir, &["print", "half.knit.ron"]),
        2,
        &["half.knit.ron:"],
    );
}

#[test]
fn seam_files_with_a_bom_and_crlf_read_and_bad_names_are_refused() {
    let dir = workdir("seams");
    let text = std::fs::read_to_string(dir.join("ball.seams.ron")).unwrap();
    let dos = format!("\u{feff}{}", text.replace('\n', "\r\n"));
    std::fs::write(dir.join("dos.seams.ron"), dos).unwrap();
    let out = run(
        &dir,
        &[
            "generate",
            "ball.obj",
            "--seams",
            "dos.seams.ron",
            "-o",
            "dos.knit.ron",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let made = std::fs::read_to_string(dir.join("dos.knit.ron")).unwrap();
    assert!(made.contains("name: \"ball\""));

    let bad = text.replace("name: \"ball\"", "name: \"ball\\u{7}\\r\"");
    std::fs::write(dir.join("bad.seams.ron"), bad).unwrap();
    let out = run(
        &dir,
        &[
            "generate",
            "ball.obj",
            "--seams",
            "bad.seams.ron",
            "-o",
            "bad.knit.ron",
        ],
    );
    let err = fails(&out, 2, &["bad.seams.ron:", "control characters"]);
    assert!(!err.contains('\x07') && !err.contains('\r'), "{err:?}");
}

#[test]
fn the_limits_of_a_seam_file_name_themselves() {
    let dir = workdir("seamlimits");
    let points: Vec<String> = (0..knit3d::seams::MAX_LINE_POINTS + 1)
        .map(|i| format!("({}, 0.0, 1.0)", i as f64 * 1e-4))
        .collect();
    let long = format!("(seams: [Line(points: [{}])])", points.join(","));
    std::fs::write(dir.join("long.seams.ron"), long).unwrap();
    let out = run(
        &dir,
        &[
            "generate",
            "ball.obj",
            "--seams",
            "long.seams.ron",
            "-o",
            "l.knit.ron",
        ],
    );
    fails(&out, 2, &["long.seams.ron", "the most in one line is"]);
    let planes: Vec<String> = (0..knit3d::seams::MAX_SEAMS + 1)
        .map(|_| "Plane(point: (0,0,0), normal: (0,1,0), radius: 0.1)".to_string())
        .collect();
    std::fs::write(
        dir.join("planes.seams.ron"),
        format!("(seams: [{}])", planes.join(",")),
    )
    .unwrap();
    let out = run(
        &dir,
        &[
            "generate",
            "ball.obj",
            "--seams",
            "planes.seams.ron",
            "-o",
            "p.knit.ron",
        ],
    );
    fails(
        &out,
        2,
        &["planes.seams.ron", "the most a seam file may list"],
    );
    // Many patches with one name: found at once, not after comparing every pair.
    let names: Vec<String> = (0..500)
        .map(|_| "(name: \"x\", inside: (0,1,0))".to_string())
        .collect();
    std::fs::write(
        dir.join("dup.seams.ron"),
        format!("(patches: [{}])", names.join(",")),
    )
    .unwrap();
    let out = run(
        &dir,
        &[
            "generate",
            "ball.obj",
            "--seams",
            "dup.seams.ron",
            "-o",
            "d.knit.ron",
        ],
    );
    fails(
        &out,
        2,
        &[
            "dup.seams.ron",
            "patch 2 \"x\": another patch has the same name",
        ],
    );
}

/// `knit3d open ball.knit.ron` of `dir` in a 100×30 session on a private tmux server, once its
/// chart is drawn; None (with a visible skip line) when tmux is not installed.
fn follow_ball(server: &str, dir: &Path, test: &str) -> Option<Tmux> {
    let t = Tmux::new(server, test)?;
    t.start(
        (100, 30),
        &format!(
            "'{BIN}' open '{}'; echo EXIT $?; sleep 60",
            dir.join("ball.knit.ron").display()
        ),
    );
    t.wait_for("Round 1/");
    Some(t)
}

#[test]
fn a_second_follower_is_refused_and_a_signal_restores_the_terminal() {
    let dir = workdir("followers");
    let Some(t) = follow_ball("knit3d-harden", &dir, "two-followers") else {
        return;
    };
    t.keys(&["Space", "Space"]);
    t.wait_for("Stitch 3 of");

    // B: refused at once, before it touches the terminal or the progress.
    let out = run(&dir, &["open", "ball.knit.ron"]);
    fails(
        &out,
        1,
        &["ball.knit.ron", "already open in another knit3d"],
    );

    // A polite kill: the terminal comes back (normal screen, no mouse reporting), the progress
    // is there.
    let shell = String::from_utf8_lossy(
        &t.cmd(&["display-message", "-p", "-t", "k", "#{pane_pid}"])
            .stdout,
    )
    .trim()
    .to_string();
    let child = Command::new("pgrep").args(["-P", &shell]).output().unwrap();
    let pid = String::from_utf8_lossy(&child.stdout)
        .lines()
        .next()
        .unwrap_or_default()
        .to_string();
    assert!(!pid.is_empty(), "knit3d runs under the pane's shell");
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    t.wait_for("EXIT 143");
    let flags = t.cmd(&[
        "display-message",
        "-p",
        "-t",
        "k",
        "#{alternate_on} #{mouse_any_flag}",
    ]);
    assert_eq!(String::from_utf8_lossy(&flags.stdout).trim(), "0 0");
    let progress = std::fs::read_to_string(dir.join("ball.knit.progress.ron")).unwrap();
    assert!(progress.contains("made: [(0, 2)]"), "{progress}");
    // The lock went with the process: a new follower may take it.
    knit3d::tui::progress::Saver::lock(&dir.join("ball.knit.ron")).unwrap();
}

#[test]
fn quitting_after_a_failed_save_asks_first() {
    let dir = workdir("failedsave");
    let Some(t) = follow_ball("knit3d-harden-save", &dir, "failed-save") else {
        return;
    };
    // The progress file can no longer be written (a directory stands in its way, as a full
    // disk would: even root cannot replace it).
    let progress = dir.join("ball.knit.progress.ron");
    std::fs::remove_file(&progress).unwrap();
    std::fs::create_dir(&progress).unwrap();
    t.keys(&["Space"]);
    t.wait_for("could not save your progress");
    t.keys(&["q"]);
    t.wait_until("the question", |s| {
        s.contains("NOT saved") && s.contains("q again")
    });
    t.keys(&["q"]);
    t.wait_for("EXIT 0");
}
