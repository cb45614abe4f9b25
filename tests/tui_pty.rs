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
        let command = format!("exec '{bin}' open '{}'", project.display());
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

/// "Round 3/8  Stitch 3/12" as shown on the status line.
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
    t.wait_for("Round 1/8  Stitch 1/6");
    // Eight stitches made (round 1 and two of round 2), up a round, over to the arm for two
    // stitches, and back.
    t.keys(&["Space"; 8]);
    t.keys(&["Up", "Tab", "Space", "Enter", "BTab"]);
    // (8 + 2 of 164 stitches: the toy is 6% done only once back from the arm.)
    let before = t.wait_for("Round 3/8  Stitch 3/12  · patch 7% · toy 6% done");
    assert!(before.contains(" ball "), "{before}");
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
    t.wait_for("Round 1/6  Stitch 2/8");

    // A dropped connection: tmux sends SIGHUP as it kills the session.
    assert!(t.cmd(&["kill-session", "-t", "k"]).status.success());
    t.wait_gone();
    t.open(&project);
    let last = t.wait_for("Round 1/6");
    assert_eq!(place(&last), "Round 1/6  Stitch 2/8", "{last}");
}
