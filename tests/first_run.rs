//! A clean command line: a closed pipe (`knit3d print P | head`) ends quietly with status 0.

use std::io::Read;
use std::process::{Command, Stdio};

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
