//! The seam file: the user's segmentation of the model, in RON, written by hand.
//!
//! A seam file lists *seams* (where to cut) and *patches* (names for the pieces):
//!
//! ```ron
//! (
//!     seams: [
//!         // Cut off an ear: the plane through `point` with `normal`, only within `radius`
//!         // of `point` (the pieces of the plane's intersection with the surface that lie
//!         // wholly inside that ball are cut; others are left alone).
//!         Plane(name: "left ear", point: (-0.45, 1.35, 0.0), normal: (-0.6, 0.8, 0.0), radius: 0.3),
//!         // A line drawn on the surface: each point is snapped to the surface and consecutive
//!         // points are joined along it. Closed, or ending on a boundary or another seam.
//!         Line(name: "belly", points: [(0.0, 0.2, 0.5), (0.3, 0.1, 0.45), (0.0, 0.0, 0.5)], closed: true),
//!     ],
//!     patches: [
//!         // The piece containing the surface point nearest to `inside` is called `name`.
//!         (name: "head", inside: (0.0, 1.2, 0.0)),
//!         // `colour` (optional) overrides the model's paint with one yarn colour.
//!         (name: "muzzle", inside: (0.0, 1.0, 0.5), colour: "#8b5a2b"),
//!     ],
//! )
//! ```
//!
//! * Coordinates are in the model's own units, as read from the OBJ.
//! * `name` of a seam is optional (messages then say `seam 2`, counting from 1); `closed` is
//!   optional (default `false`); both lists are optional.
//! * Optional values may be written bare (`name: "ear"`) or as `Some("ear")`.
//! * Comments (`//`, `/* */`) and trailing commas are allowed; the outer parentheses may be
//!   written `SeamFile(...)`.
//!
//! Entry point: [`parse`]. Every error names the file, the line (and column for syntax errors)
//! and, for a bad value, the seam or patch it is in.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeamFile {
    #[serde(default)]
    pub seams: Vec<Seam>,
    #[serde(default)]
    pub patches: Vec<NamedPatch>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Seam {
    /// The plane through `point` with `normal`, cutting the surface only within `radius` of
    /// `point`: the connected pieces of the plane's intersection with the surface that lie
    /// wholly within `radius` of `point` are cut.
    Plane {
        #[serde(default)]
        name: Option<String>,
        point: [f64; 3],
        normal: [f64; 3],
        radius: f64,
    },
    /// A polyline drawn on the surface: each point is snapped to the surface and consecutive
    /// points are joined along it. Closed, or ending on a boundary or another seam.
    Line {
        #[serde(default)]
        name: Option<String>,
        points: Vec<[f64; 3]>,
        #[serde(default)]
        closed: bool,
    },
}

impl Seam {
    pub fn name(&self) -> Option<&str> {
        match self {
            Seam::Plane { name, .. } | Seam::Line { name, .. } => name.as_deref(),
        }
    }

    /// How messages name seam `index` (0-based): `seam 3 "left ear"` or `seam 3`.
    pub fn label(&self, index: usize) -> String {
        match self.name() {
            Some(name) => format!("seam {} \"{}\"", index + 1, crate::files::printable(name)),
            None => format!("seam {}", index + 1),
        }
    }
}

/// Names the patch that contains `inside` (the nearest surface point to it), and optionally
/// gives it a solid yarn colour that overrides the model's paint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedPatch {
    pub name: String,
    pub inside: [f64; 3],
    /// `"#rrggbb"` or a common colour name.
    #[serde(default)]
    pub colour: Option<String>,
    /// For a closed patch (no boundary): where its magic ring goes. It is worked from there
    /// to the far side of the patch and closed there.
    #[serde(default)]
    pub start: Option<[f64; 3]>,
    /// Work the patch closed, pole to pole, even where it was cut: every cut is a hole that is
    /// closed (the pieces cut off there are sewn on over it), as a body with its limbs cut
    /// off is made.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub closed: bool,
}

/// Parses a seam file's text.
///
/// * `text`: the file's contents; `path`: its name, for messages.
///
/// Returns the seams and named patches, checked: finite coordinates, non-zero normals,
/// positive radii, lines of at least two points (three when closed), non-empty and distinct
/// patch names. Errors are [`Error::Input`] naming `path` with the line and column (syntax
/// and type errors, from RON's spans) or the line and the seam or patch (bad values).
pub fn parse(text: &str, path: &Path) -> Result<SeamFile> {
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let file: SeamFile = options.from_str(text).map_err(|e| {
        Error::ron(path, &e, |code| {
            format!("not a seam file knit3d can read: {code}")
        })
    })?;
    let lines = EntryLines::find(text);
    let at = |line: Option<usize>, message: String| Error::Input {
        path: path.to_path_buf(),
        line,
        column: None,
        message,
    };
    if let Some(problem) = size_problem(&file) {
        return Err(at(None, problem));
    }
    for (i, seam) in file.seams.iter().enumerate() {
        let line = lines.seams.get(i).copied();
        let label = seam.label(i);
        let problem = match seam
            .name()
            .filter(|n| !n.trim().is_empty())
            .and_then(crate::files::name_problem)
        {
            Some(problem) => Some(problem),
            None => seam_problem(seam),
        };
        if let Some(problem) = problem {
            return Err(at(line, format!("{label}: {problem}")));
        }
    }
    let mut seen = std::collections::HashSet::new();
    for (i, patch) in file.patches.iter().enumerate() {
        let line = lines.patches.get(i).copied();
        let problem = if let Some(problem) = crate::files::name_problem(&patch.name) {
            Some(problem)
        } else if !finite(&patch.inside) {
            Some("`inside` is not a finite point".to_string())
        } else if patch.start.is_some_and(|p| !finite(&p)) {
            Some("`start` is not a finite point".to_string())
        } else if !seen.insert(patch.name.as_str()) {
            Some("another patch has the same name".to_string())
        } else {
            None
        };
        if let Some(problem) = problem {
            let label = if patch.name.trim().is_empty() {
                format!("patch {}", i + 1)
            } else {
                format!(
                    "patch {} \"{}\"",
                    i + 1,
                    crate::files::printable(&patch.name)
                )
            };
            return Err(at(line, format!("{label}: {problem}")));
        }
    }
    Ok(file)
}

/// The most seams a seam file may list (a toy has tens; each plane cut walks the surface).
pub const MAX_SEAMS: usize = 1000;
/// The most points of one `Line` seam.
pub const MAX_LINE_POINTS: usize = 10_000;
/// The most points of all `Line` seams together.
pub const MAX_POINTS: usize = 100_000;
/// The most named patches.
pub const MAX_PATCHES: usize = 1000;

/// A seam file beyond the limits that keep segmentation quick, named.
fn size_problem(file: &SeamFile) -> Option<String> {
    let points = |s: &Seam| match s {
        Seam::Line { points, .. } => points.len(),
        Seam::Plane { .. } => 0,
    };
    let total: usize = file.seams.iter().map(points).sum();
    if file.seams.len() > MAX_SEAMS {
        Some(format!(
            "{} seams: the most a seam file may list is {MAX_SEAMS}",
            file.seams.len()
        ))
    } else if let Some(i) = file.seams.iter().position(|s| points(s) > MAX_LINE_POINTS) {
        Some(format!(
            "{}: {} points: the most in one line is {MAX_LINE_POINTS}",
            file.seams[i].label(i),
            points(&file.seams[i])
        ))
    } else if total > MAX_POINTS {
        Some(format!(
            "{total} line points in all: the most is {MAX_POINTS}"
        ))
    } else if file.patches.len() > MAX_PATCHES {
        Some(format!(
            "{} patches: the most a seam file may name is {MAX_PATCHES}",
            file.patches.len()
        ))
    } else {
        None
    }
}

fn finite(p: &[f64; 3]) -> bool {
    p.iter().all(|c| c.is_finite())
}

fn seam_problem(seam: &Seam) -> Option<String> {
    match seam {
        Seam::Plane {
            point,
            normal,
            radius,
            ..
        } => {
            if !finite(point) {
                Some("`point` is not a finite point".into())
            } else if !finite(normal) {
                Some("`normal` is not a finite vector".into())
            } else if normal.iter().map(|c| c * c).sum::<f64>() == 0.0 {
                Some("`normal` is zero: give the direction the cut plane faces".into())
            } else if !radius.is_finite() || *radius <= 0.0 {
                Some(format!("`radius` must be a positive number, not {radius}"))
            } else {
                None
            }
        }
        Seam::Line { points, closed, .. } => {
            let needed = if *closed { 3 } else { 2 };
            if points.len() < needed {
                Some(format!(
                    "a{} line needs at least {needed} points, this one has {}",
                    if *closed { " closed" } else { "n open" },
                    points.len()
                ))
            } else {
                (points.iter().position(|p| !finite(p)))
                    .map(|k| format!("point {} is not a finite point", k + 1))
            }
        }
    }
}

/// The 1-based line where each entry of the `seams` and `patches` lists starts, found by
/// scanning the text (RON gives spans for errors only). Used to place errors about values.
#[derive(Debug, Default)]
struct EntryLines {
    seams: Vec<usize>,
    patches: Vec<usize>,
}

impl EntryLines {
    fn find(text: &str) -> EntryLines {
        let mut out = EntryLines::default();
        let bytes = text.as_bytes();
        let mut line = 1;
        let mut depth = 0usize;
        // The top-level field whose list we are in, and whether the next token starts an entry.
        let mut list: Option<bool> = None; // Some(true) = seams, Some(false) = patches
        let mut expect_entry = false;
        let mut last_ident: Option<(usize, usize)> = None;
        let mut pending_field: Option<bool> = None;
        let mut i = 0;
        while i < bytes.len() {
            let b = bytes[i];
            // Skip comments and strings, counting their lines.
            if b == b'/' && bytes.get(i + 1) == Some(&b'/') {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            if b == b'/' && bytes.get(i + 1) == Some(&b'*') {
                i += 2;
                while i < bytes.len() && !(bytes[i] == b'*' && bytes.get(i + 1) == Some(&b'/')) {
                    line += usize::from(bytes[i] == b'\n');
                    i += 1;
                }
                i += 2;
                continue;
            }
            if b == b'\n' {
                line += 1;
                i += 1;
                continue;
            }
            if b.is_ascii_whitespace() {
                i += 1;
                continue;
            }
            if expect_entry && b != b']' {
                let entries = if list == Some(true) {
                    &mut out.seams
                } else {
                    &mut out.patches
                };
                entries.push(line);
                expect_entry = false;
            }
            match b {
                b'"' => {
                    i += 1;
                    while i < bytes.len() && bytes[i] != b'"' {
                        if bytes[i] == b'\\' {
                            i += 1;
                        }
                        line += usize::from(bytes.get(i) == Some(&b'\n'));
                        i += 1;
                    }
                }
                b'(' | b'[' | b'{' => {
                    depth += 1;
                    if b == b'[' && depth == 2 {
                        list = pending_field.take();
                        expect_entry = list.is_some();
                    }
                }
                b')' | b']' | b'}' => {
                    if depth == 2 && b == b']' {
                        list = None;
                        expect_entry = false;
                    }
                    depth = depth.saturating_sub(1);
                }
                b',' if depth == 2 && list.is_some() => expect_entry = true,
                b':' if depth == 1 => {
                    pending_field = match last_ident.map(|(s, e)| &text[s..e]) {
                        Some("seams") => Some(true),
                        Some("patches") => Some(false),
                        _ => None,
                    };
                }
                _ if b.is_ascii_alphabetic() || b == b'_' => {
                    let start = i;
                    while i + 1 < bytes.len()
                        && (bytes[i + 1].is_ascii_alphanumeric() || bytes[i + 1] == b'_')
                    {
                        i += 1;
                    }
                    last_ident = Some((start, i + 1));
                }
                _ => {}
            }
            i += 1;
        }
        out
    }
}

impl SeamFile {
    /// The same seams with every coordinate and radius multiplied by `factor` (model units to
    /// millimetres).
    pub fn scaled(mut self, factor: f64) -> SeamFile {
        let scale = |p: &mut [f64; 3]| p.iter_mut().for_each(|c| *c *= factor);
        for seam in &mut self.seams {
            match seam {
                Seam::Plane { point, radius, .. } => {
                    scale(point);
                    *radius *= factor;
                }
                Seam::Line { points, .. } => points.iter_mut().for_each(scale),
            }
        }
        for patch in &mut self.patches {
            scale(&mut patch.inside);
            if let Some(start) = &mut patch.start {
                scale(start);
            }
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str) -> Result<SeamFile> {
        parse(text, Path::new("t.seams.ron"))
    }

    #[test]
    fn doc_example_parses() {
        let text = r##"(
    seams: [
        Plane(name: "left ear", point: (-0.45, 1.35, 0.0), normal: (-0.6, 0.8, 0.0), radius: 0.3),
        Line(points: [(0.0, 0.2, 0.5), (0.3, 0.1, 0.45)]),
    ],
    patches: [
        (name: "head", inside: (0.0, 1.2, 0.0)),
        (name: "muzzle", inside: (0.0, 1.0, 0.5), colour: Some("#8b5a2b")),
    ],
)"##;
        let f = parse_str(text).unwrap();
        assert_eq!(f.seams.len(), 2);
        assert_eq!(f.seams[0].name(), Some("left ear"));
        assert_eq!(f.seams[1].name(), None);
        assert_eq!(f.patches[1].colour.as_deref(), Some("#8b5a2b"));
    }

    #[test]
    fn entry_lines_skip_comments_and_strings() {
        let text = "SeamFile(\n  // seams: [ (\n  seams: [\n    Plane(name: \"a, [b\", point: (0,0,0),\n      normal: (0,0,1), radius: 1),\n    /* x,\n */ Line(points: []),\n  ],\n  patches: [(name: \"p\", inside: (0,0,0))],\n)";
        let lines = EntryLines::find(text);
        assert_eq!(lines.seams, vec![4, 7]);
        assert_eq!(lines.patches, vec![9]);
    }
}
