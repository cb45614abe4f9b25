//! The real binary in a real terminal (tmux): press keys, kill it with SIGKILL, reopen, and find
//! the same `Round R/N` and `Stitch S/M`; then the same after SIGHUP (a dropped SSH connection,
//! which is what tmux sends when its session is killed). Skipped, saying so, without tmux.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

struct Tmux {
    socket: String,
    dir: PathBuf,
}

/// The tests start tmux servers one at a time (two starting at once can fail on a busy machine).
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

impl Tmux {
    fn cmd(&self, args: &[&str]) -> std::process::Output {
        Command::new("tmux")
            .args(["-L", &self.socket, "-f", "/dev/null"])
            .args(args)
            .output()
            .expect("tmux runs")
    }

    fn open(&self, project: &Path) {
        let bin = env!("CARGO_BIN_EXE_knit3d");
        self.run(&format!("exec '{bin}' open '{}'", project.display()));
    }

    fn run(&self, command: &str) {
        let command = command.to_string();
        let out = self.cmd(&[
            "new-session",
            "-d",
            "-s",
            "k",
            "-x",
            "100",
            "-y",
            "30",
            &command,
        ]);
        assert!(
            out.status.success(),
            "tmux new-session: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.cmd(&["capture-pane", "-p", "-t", "k"]).stdout).into_owned()
    }

    /// Waits (up to 20 s: CI machines are busy) until the screen shows `text`.
    fn wait_for(&self, text: &str) -> String {
        let start = Instant::now();
        loop {
            let screen = self.screen();
            if screen.contains(text) {
                return screen;
            }
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "never saw {text:?}; the screen:\n{screen}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn keys(&self, keys: &[&str]) {
        for k in keys {
            assert!(self.cmd(&["send-keys", "-t", "k", k]).status.success());
        }
    }

    fn pid(&self) -> String {
        let out = self.cmd(&["display-message", "-p", "-t", "k", "#{pane_pid}"]);
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    fn wait_gone(&self) {
        let start = Instant::now();
        while self.cmd(&["has-session", "-t", "k"]).status.success() {
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "the session did not end"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.cmd(&["kill-server"]);
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// "Round 3/8  Stitch 4 of (18)" as shown on the status line.
fn place(screen: &str) -> String {
    let line = screen
        .lines()
        .find(|l| l.contains("Round "))
        .unwrap_or_default();
    let from = line.find("Round ").unwrap_or(0);
    line[from..]
        .split("  ·")
        .next()
        .unwrap_or_default()
        .trim()
        .to_string()
}

#[test]
fn progress_survives_sigkill_and_sighup() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if Command::new("tmux").arg("-V").output().is_err() {
        eprintln!("SKIPPED: tmux is not installed, so the real-terminal test cannot run");
        return;
    }
    let dir = std::env::temp_dir().join(format!("knit3d-tui-pty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let project = dir.join("ball.knit.ron");
    knit3d::fixtures::samples::ball_project()
        .save(&project)
        .unwrap();
    let t = Tmux {
        socket: format!("knit3d-test-{}", std::process::id()),
        dir,
    };

    t.open(&project);
    t.wait_for("Round 1/8  Stitch 1 of (6)");
    // Eight stitches made (round 1 and two of round 2), up a round, over to the arm for two
    // stitches, and back.
    t.keys(&["Space"; 8]);
    t.keys(&["Up", "Tab", "Space", "Enter", "BTab"]);
    // (8 + 2 of 164 stitches: the toy is 6% done only once back from the arm.)
    let before = t.wait_for("· 7% · toy 6%");
    assert!(before.contains(" ball "), "{before}");
    assert!(place(&before).starts_with("Round 3/8  Stitch "), "{before}");
    let pid = t.pid();
    assert!(
        Command::new("kill")
            .args(["-KILL", &pid])
            .status()
            .unwrap()
            .success()
    );
    t.wait_gone();

    t.open(&project);
    let after = t.wait_for("Round 3/8");
    assert_eq!(
        place(&after),
        place(&before),
        "resumed at the same place after kill -9:\n{after}"
    );
    let status = |s: &str| {
        s.lines()
            .find(|l| l.contains("Round "))
            .unwrap_or_default()
            .to_string()
    };
    assert_eq!(status(&after), status(&before), "the same stitches made");
    // Undo still knows the arm's stitches.
    t.keys(&["u"]);
    t.wait_for("Round 1/6  Stitch 2 of (8)");

    // A dropped connection: tmux sends SIGHUP as it kills the session.
    assert!(t.cmd(&["kill-session", "-t", "k"]).status.success());
    t.wait_gone();
    t.open(&project);
    let last = t.wait_for("Round 1/6");
    assert_eq!(place(&last), "Round 1/6  Stitch 2 of (8)", "{last}");
}

/// `knit3d` with no arguments, run from the source tree: the example teddy opens, and it and
/// its progress go to the data directory, never into the source tree.
#[test]
fn first_run_writes_only_into_the_data_directory() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if Command::new("tmux").arg("-V").output().is_err() {
        eprintln!("SKIPPED: tmux is not installed, so the real-terminal test cannot run");
        return;
    }
    let dir = std::env::temp_dir().join(format!("knit3d-first-run-{}", std::process::id()));
    let data = dir.join("data");
    std::fs::create_dir_all(&data).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let listing = |d: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(d)
            .map(|r| {
                r.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    // The follower's lock file (hidden, and never in the source tree).
                    .filter(|n| !n.ends_with("knit3d-lock"))
                    .collect()
            })
            .unwrap_or_default();
        names.sort();
        names
    };
    let before = (listing(root), listing(&root.join("patterns")));
    let t = Tmux {
        socket: format!("knit3d-first-{}", std::process::id()),
        dir: dir.clone(),
    };
    let bin = env!("CARGO_BIN_EXE_knit3d");
    t.run(&format!(
        "cd '{}' && XDG_DATA_HOME='{}' exec '{bin}'",
        root.display(),
        data.display()
    ));
    t.wait_for("Round 1/");
    t.keys(&["Space", "q"]);
    t.wait_gone();
    assert_eq!(
        listing(&data.join("knit3d")),
        ["teddy.knit.progress.ron", "teddy.knit.ron"],
        "the example and its progress are in the data directory"
    );
    assert_eq!((listing(root), listing(&root.join("patterns"))), before);
}
