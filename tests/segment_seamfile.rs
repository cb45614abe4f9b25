//! Seam file parsing: good files parse, bad ones say where (line:column) and which seam.

use std::path::Path;

use knit3d::Error;
use knit3d::seams::{Seam, parse};

fn err(text: &str) -> (Option<usize>, Option<usize>, String) {
    match parse(text, Path::new("bad.seams.ron")) {
        Err(Error::Input {
            path,
            line,
            column,
            message,
        }) => {
            assert_eq!(path, Path::new("bad.seams.ron"));
            (line, column, message)
        }
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn a_hand_written_file_parses() {
    let text = r#"
// Spot-like: two cuts and two names.
SeamFile(
    seams: [
        Plane(name: "tail", point: (0.5, 0.0, 0), normal: (1, 0, 0), radius: 0.2,),
        Line(points: [(0, 0, 1), (0, 1, 1), (1, 1, 1)], closed: true),
    ],
    patches: [(name: "body", inside: (0, 0, 0), colour: Some("white")), (name: "tail", inside: (0.6, 0, 0), colour: "black")],
)"#;
    let f = parse(text, Path::new("ok.ron")).unwrap();
    assert_eq!(f.seams.len(), 2);
    match &f.seams[1] {
        Seam::Line { points, closed, .. } => {
            assert_eq!(points.len(), 3);
            assert!(closed);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(f.patches[1].colour.as_deref(), Some("black"));
    let scaled = f.scaled(10.0);
    assert_eq!(scaled.patches[1].inside, [6.0, 0.0, 0.0]);
}

#[test]
fn empty_lists_and_missing_fields_are_fine() {
    let f = parse("()", Path::new("x")).unwrap();
    assert!(f.seams.is_empty() && f.patches.is_empty());
}

#[test]
fn syntax_error_gives_line_and_column() {
    let (line, column, message) =
        err("(\n  seams: [\n    Plane(point: (0, 0, 0) normal: (0, 0, 1), radius: 1),\n  ],\n)");
    assert_eq!(line, Some(3));
    assert!(column.is_some(), "{message}");
    let text = Error::Input {
        path: "bad.seams.ron".into(),
        line,
        column,
        message,
    }
    .to_string();
    assert!(text.starts_with("bad.seams.ron:3:"), "{text}");
}

#[test]
fn unknown_field_and_wrong_type_give_line() {
    let (line, column, message) = err(
        "(\n  seams: [\n    Plane(point: (0, 0, 0), normal: (0, 0, 1), radius: 1, colour: 3),\n  ],\n)",
    );
    assert_eq!(line, Some(3), "{message}");
    assert!(column.is_some());
    assert!(message.contains("colour"), "{message}");
    let (line, _, message) = err("(\n  patches: [\n    (name: 3, inside: (0, 0, 0)),\n  ],\n)");
    assert_eq!(line, Some(3), "{message}");
    let (line, _, message) = err("(seams: [\n  Circle(radius: 1),\n])");
    assert_eq!(line, Some(2), "{message}");
}

#[test]
fn zero_normal_names_the_seam_and_its_line() {
    let text = "(\n  seams: [\n    Plane(name: \"ear\", point: (0, 0, 0), normal: (0, 0, 1), radius: 1),\n    // the bad one\n    Plane(name: \"leg\",\n      point: (0, 0, 0), normal: (0, 0, 0), radius: 1),\n  ],\n)";
    let (line, _, message) = err(text);
    assert_eq!(line, Some(5));
    assert!(
        message.contains("\"leg\"") && message.contains("normal"),
        "{message}"
    );
}

#[test]
fn bad_values_are_refused() {
    let cases = [
        (
            "(seams: [\n Plane(point: (0, 0, 0), normal: (0, 1, 0), radius: -2)])",
            2,
            "radius",
        ),
        (
            "(seams: [\n Plane(point: (0, 0, 0), normal: (0, 1, 0), radius: 0)])",
            2,
            "radius",
        ),
        (
            "(seams: [\n Plane(point: (NaN, 0, 0), normal: (0, 1, 0), radius: 1)])",
            2,
            "point",
        ),
        (
            "(seams: [\n Plane(point: (0, 0, 0), normal: (0, inf, 0), radius: 1)])",
            2,
            "normal",
        ),
        (
            "(seams: [Line(points: [(0, 0, 0), (1, 1, 1)]),\n Line(name: \"x\", points: [(0, 0, 0)])])",
            2,
            "at least 2",
        ),
        (
            "(seams: [\n\n Line(points: [(0, 0, 0), (1, 0, 0)], closed: true)])",
            3,
            "at least 3",
        ),
        (
            "(seams: [\n Line(points: [(0, 0, 0), (1, NaN, 0)])])",
            2,
            "point 2",
        ),
        (
            "(patches: [(name: \"a\", inside: (0, 0, 0)),\n (name: \"a\", inside: (1, 0, 0))])",
            2,
            "same name",
        ),
        (
            "(patches: [\n (name: \" \", inside: (0, 0, 0))])",
            2,
            "empty",
        ),
    ];
    for (text, want_line, want) in cases {
        let (line, _, message) = err(text);
        assert_eq!(line, Some(want_line), "{text}: {message}");
        assert!(message.contains(want), "{text}: {message}");
        assert!(
            message.contains("seam") || message.contains("patch"),
            "{message}"
        );
    }
}

#[test]
fn junk_never_panics() {
    for text in [
        "",
        "\0\0\u{1}",
        "(((((",
        "(seams: [Plane(",
        "\"",
        "/*",
        "(seams: 5)",
        "[]",
    ] {
        assert!(parse(text, Path::new("j")).is_err(), "{text:?}");
    }
}
