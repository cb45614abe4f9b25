//! `knit3d print PROJECT [--terms us|uk] [--format text|markdown]`.

mod support;

use std::process::Command;

use knit3d::fixtures::samples;

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_knit3d"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn print_writes_the_pattern_in_us_and_uk_terms() {
    let dir = std::env::temp_dir().join(format!("knit3d-print-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ball.knit.ron");
    samples::ball().save(&path).unwrap();
    let p = path.to_str().unwrap();

    let (code, us, _) = run(&["print", p]);
    assert_eq!(code, Some(0));
    assert!(us.contains("Rnd 1: 6 sc in magic ring (6)"), "{us}");
    assert!(us.contains("Abbreviations (US terms)"));

    let (code, uk, _) = run(&["print", p, "--terms", "uk", "--format", "markdown"]);
    assert_eq!(code, Some(0));
    assert!(uk.contains("- **Rnd 1:** 6 dc in magic ring (6)"), "{uk}");
    assert!(uk.contains("## Abbreviations (UK terms)"));

    let (code, _, err) = run(&["print", "/nonexistent/teddy.knit.ron"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("teddy.knit.ron"), "{err}");
    let (code, _, _) = run(&["print", p, "--terms", "fr"]);
    assert_eq!(code, Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The generator's notes ("the contour wants 21 stitches but is worked with 16") are for the
/// person generating: `generate` writes them on stderr, and neither its report on stdout nor
/// `print` carries them (issue #11, item 8). The Bunny's head needs such notes (its rounds
/// jump between its ears); Spot no longer does.
#[test]
fn generator_notes_go_to_stderr_not_into_the_pattern() {
    let Some(bunny) = support::model("stanford-bunny/stanford-bunny.obj") else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("knit3d-notes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bunny.knit.ron");
    let seams = support::fixture("bunny.seams.ron");
    let (code, out, err) = run(&[
        "generate",
        bunny.to_str().unwrap(),
        "--seams",
        seams.to_str().unwrap(),
        "-o",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.lines().any(|l| l.starts_with("note: ")), "{err}");
    for line in err.lines().filter(|l| !l.trim().is_empty()) {
        assert!(line.starts_with("note: "), "{line:?} in\n{err}");
    }
    assert!(
        !out.contains("note: ") && !out.contains("warnings:"),
        "{out}"
    );
    let (code, pattern, _) = run(&["print", path.to_str().unwrap()]);
    assert_eq!(code, Some(0));
    assert!(
        !pattern.contains("Notes from the pattern generator"),
        "{pattern}"
    );
    assert!(!pattern.contains("the contour wants"), "{pattern}");
    let _ = std::fs::remove_dir_all(&dir);
}
