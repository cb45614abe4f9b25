//! The one tmux helper: the real binary in a real terminal on a private tmux server, for the
//! tests that press keys and read the screen. Skipped, saying so, where tmux is not installed.
//!
//! ```ignore
//! let Some(t) = support::tmux::Tmux::new("knit3d-pty", "sigkill") else { return };
//! t.start((100, 30), &format!("exec '{bin}' open '{project}'"));
//! t.wait_for("Round 1/");
//! t.keys(&["Space", "q"]);
//! ```

use std::process::{Command, Output};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// Tests start tmux servers one at a time (two starting at once can fail on a busy machine).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// How long a test waits for the screen (CI machines are busy).
const PATIENCE: Duration = Duration::from_secs(20);

/// A private tmux server (`tmux -L NAME-PID`) with one session `k`; killed on drop.
pub struct Tmux {
    socket: String,
    _one: MutexGuard<'static, ()>,
}

impl Tmux {
    /// A private server named after `server`; None (with a visible skip line naming `test`)
    /// when tmux is not installed.
    pub fn new(server: &str, test: &str) -> Option<Tmux> {
        let one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        if Command::new("tmux").arg("-V").output().is_err() {
            eprintln!("skipped: tmux is not installed, so the {test} test cannot run");
            return None;
        }
        Some(Tmux {
            socket: format!("{server}-{}", std::process::id()),
            _one: one,
        })
    }

    /// Runs tmux on this server with `args`.
    pub fn cmd(&self, args: &[&str]) -> Output {
        Command::new("tmux")
            .args(["-L", &self.socket, "-f", "/dev/null"])
            .args(args)
            .output()
            .expect("tmux runs")
    }

    /// Starts the session `k` of `width`×`height` running the shell command `command`. A
    /// server that fails to start on a loaded machine is tried twice more.
    pub fn start(&self, (width, height): (u16, u16), command: &str) {
        let (w, h) = (width.to_string(), height.to_string());
        let mut errors = Vec::new();
        for _ in 0..3 {
            let out = self.cmd(&["new-session", "-d", "-s", "k", "-x", &w, "-y", &h, command]);
            if out.status.success() {
                return;
            }
            errors.push(String::from_utf8_lossy(&out.stderr).trim().to_string());
            let _ = self.cmd(&["kill-server"]);
            std::thread::sleep(Duration::from_millis(300));
        }
        panic!("tmux new-session failed three times: {errors:?}");
    }

    /// The screen's text now.
    pub fn screen(&self) -> String {
        String::from_utf8_lossy(&self.cmd(&["capture-pane", "-p", "-t", "k"]).stdout).into_owned()
    }

    /// Waits until the screen shows `text`, and returns it.
    pub fn wait_for(&self, text: &str) -> String {
        self.wait_until(&format!("{text:?}"), |s| s.contains(text))
    }

    /// Waits until `ok` holds of the screen (`what` says what was awaited when it never does).
    pub fn wait_until(&self, what: &str, ok: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let screen = self.screen();
            if ok(&screen) {
                return screen;
            }
            assert!(
                start.elapsed() < PATIENCE,
                "never saw {what}; the screen:\n{screen}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Sends each of `keys` (tmux key names: `Space`, `Enter`, `BTab`, `q`).
    pub fn keys(&self, keys: &[&str]) {
        for k in keys {
            assert!(self.cmd(&["send-keys", "-t", "k", k]).status.success());
        }
    }

    /// The process id of the pane's command.
    pub fn pid(&self) -> String {
        let out = self.cmd(&["display-message", "-p", "-t", "k", "#{pane_pid}"]);
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    /// Waits until the session has ended.
    pub fn wait_gone(&self) {
        let start = Instant::now();
        while self.cmd(&["has-session", "-t", "k"]).status.success() {
            assert!(start.elapsed() < PATIENCE, "the session did not end");
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.cmd(&["kill-server"]);
    }
}
