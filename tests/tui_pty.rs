//! The real binary in a real terminal (tmux): press keys, kill it with SIGKILL, reopen, and find
//! the same `Round R/N` and `Stitch S/M`; then the same after SIGHUP (a dropped SSH connection,
//! which is what tmux sends when its session is killed). Skipped, saying so, without tmux.

mod support;

use std::path::Path;
use std::process::Command;
use support::tmux::Tmux;

/// `knit3d open PROJECT` in a 100×30 session.
fn open(t: &Tmux, project: &Path) {
    let bin = env!("CARGO_BIN_EXE_knit3d");
    t.start(
        (100, 30),
        &format!("exec '{bin}' open '{}'", project.display()),
    );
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
    let Some(t) = Tmux::new("knit3d-test", "progress-survives-sigkill") else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("knit3d-tui-pty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let project = dir.join("ball.knit.ron");
    knit3d::fixtures::samples::ball_project()
        .save(&project)
        .unwrap();

    open(&t, &project);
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

    open(&t, &project);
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
    open(&t, &project);
    let last = t.wait_for("Round 1/6");
    assert_eq!(place(&last), "Round 1/6  Stitch 2 of (8)", "{last}");
    drop(t);
    let _ = std::fs::remove_dir_all(&dir);
}
