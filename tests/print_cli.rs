//! `knit3d print PROJECT [--terms us|uk] [--format text|markdown]`.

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
