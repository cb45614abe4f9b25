//! A clean first run: `knit3d` with no arguments writes only into the data directory, and a
//! closed pipe (`knit3d print P | head`) ends quietly with status 0.

mod support;

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use support::tmux::Tmux;

#[test]
fn a_closed_pipe_ends_quietly_with_status_0() {
    let project = concat!(env!("CARGO_MANIFEST_DIR"), "/patterns/teddy.knit.ron");
    for args in [
        vec!["export", project, "--format", "json"],
        vec!["print", project],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_knit3d"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Read a little, as `head -c 10` does, and close the pipe.
        let mut first = [0u8; 10];
        child.stdout.take().unwrap().read_exact(&mut first).unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "{args:?}: {:?}", out.status);
        assert_eq!(String::from_utf8_lossy(&out.stderr), "", "{args:?}");
    }
}

/// Every file and directory under `dir` (ignored ones included) with its size, leaving out the
/// directories named in `skip` (relative to `dir`).
fn tree(dir: &Path, skip: &[&str]) -> BTreeSet<(PathBuf, u64)> {
    let mut out = BTreeSet::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.filter_map(|e| e.ok()) {
            let path = e.path();
            let rel = path.strip_prefix(dir).unwrap().to_path_buf();
            if skip.iter().any(|s| rel == Path::new(s)) {
                continue;
            }
            let Ok(meta) = std::fs::symlink_metadata(&path) else {
                continue;
            };
            if meta.is_dir() {
                todo.push(path);
                out.insert((rel, 0));
            } else {
                out.insert((rel, meta.len()));
            }
        }
    }
    out
}

/// `knit3d` with no arguments, run from the source tree at 80×24: the first screen is the
/// example teddy's chart with its current round, and the example and its progress go to the
/// data directory, never into the source tree (ignored files included) or beside the binary.
#[test]
fn first_run_writes_only_into_the_data_directory() {
    let Some(t) = Tmux::new("knit3d-first", "first-run") else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("knit3d-first-run-{}", std::process::id()));
    let data = dir.join("data");
    std::fs::create_dir_all(&data).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = Path::new(env!("CARGO_BIN_EXE_knit3d"));
    // The build directory and git's own files change under other builds; the binary's own
    // directory is looked at on its own (its files, not what cargo does in its subdirectories).
    let skip = ["target", ".git"];
    let beside_bin = |d: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("knit3d") || n.contains("teddy") || n.contains("progress"))
            .collect();
        names.sort();
        names
    };
    let before = (tree(root, &skip), beside_bin(bin.parent().unwrap()));
    t.start(
        (80, 24),
        &format!(
            "cd '{}' && XDG_DATA_HOME='{}' exec '{}'",
            root.display(),
            data.display(),
            bin.display()
        ),
    );
    let first = t.wait_for("Round 1/");
    assert!(
        first.contains("head · patch 1/") && first.contains("Rnd 1:"),
        "the chart with its current round:\n{first}"
    );
    t.keys(&["Space", "q"]);
    t.wait_gone();
    let kept: Vec<String> = tree(&data.join("knit3d"), &[])
        .into_iter()
        .map(|(p, _)| p.display().to_string())
        .filter(|n| !n.ends_with("knit3d-lock"))
        .collect();
    assert_eq!(
        kept,
        ["teddy.knit.progress.ron", "teddy.knit.ron"],
        "the example and its progress are in the data directory"
    );
    assert_eq!(
        (tree(root, &skip), beside_bin(bin.parent().unwrap())),
        before
    );
    drop(t);
    let _ = std::fs::remove_dir_all(&dir);
}
