//! A one-pass check of an OBJ's text before `tobj` reads it.
//!
//! Hand-written because `tobj` is lenient (it accepts `nan`, skips bad colour values, keeps
//! faces with zero or out-of-range indices until it fails without saying where) and its errors
//! carry no line numbers. Here every line that `tobj` would read is checked with the same
//! tokenisation, so the user hears the file and the line of the first problem.

use std::path::Path;

use crate::{Error, Result, Warning};

/// What the scan learnt about the file, for the loader's warnings.
#[derive(Debug, Default)]
pub(crate) struct Scan {
    pub vertices: usize,
    pub texcoords: usize,
    pub faces: usize,
    /// Vertices that carry `r g b` (all or none, checked).
    pub coloured: bool,
    /// Some colour component is above 1: the file uses 0..255.
    pub colour_255: bool,
    /// `usemtl` names and the line (1-based) each first appears on.
    pub usemtl: Vec<(String, usize)>,
    /// Face corners without a `vt` index in a file that has texture coordinates.
    pub corners_without_uv: usize,
}

/// Statements of the OBJ format that carry nothing we use (free-form geometry, display and
/// rendering attributes); they are skipped without a word, as `tobj` skips them.
const IGNORED: &[&str] = &[
    "s",
    "vp",
    "p",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "mg",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
    "call",
    "csh",
    "maplib",
    "usemap",
];

/// Checks `text` (the whole OBJ, already known to be UTF-8 without control characters).
pub(crate) fn scan(text: &str, path: &Path, warnings: &mut Vec<Warning>) -> Result<Scan> {
    let mut s = Scan::default();
    let mut normals = 0usize;
    let mut first_coloured: Option<usize> = None;
    let mut first_plain: Option<usize> = None;
    // The largest positive index of each kind and the first line it appears on: checked
    // against the final counts at the end (positive indices may refer forward).
    let mut max_ref = [(0u64, 0usize); 3];
    let mut unknown: Option<(String, usize)> = None;
    let mut unknown_count = 0usize;
    let mut freeform = false;

    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let at = |message: String| Error::input_at(path, n, message);
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        if keyword.starts_with('#') {
            continue;
        }
        match keyword {
            "v" => {
                let rest: Vec<&str> = words.collect();
                if rest.len() < 3 {
                    return Err(at(format!(
                        "a vertex needs three coordinates (`v x y z`), found {}",
                        rest.len()
                    )));
                }
                for w in &rest[..3] {
                    finite(w).map_err(|m| at(format!("vertex coordinate {m}")))?;
                }
                match rest.len() {
                    3 => {}
                    4 => {
                        let w = finite(rest[3]).map_err(|m| at(format!("vertex weight {m}")))?;
                        if w == 0.0 {
                            return Err(at("vertex weight w is 0".into()));
                        }
                    }
                    6 => {
                        for c in &rest[3..] {
                            let c = finite(c).map_err(|m| at(format!("vertex colour {m}")))?;
                            if c < 0.0 {
                                return Err(at(format!("vertex colour {c} is negative")));
                            }
                            s.colour_255 |= c > 1.0;
                        }
                    }
                    k => {
                        return Err(at(format!(
                            "a vertex is `v x y z`, `v x y z w` or `v x y z r g b`; \
                             found {k} numbers"
                        )));
                    }
                }
                if rest.len() == 6 {
                    first_coloured.get_or_insert(n);
                } else {
                    first_plain.get_or_insert(n);
                }
                if let (Some(c), Some(p)) = (first_coloured, first_plain) {
                    return Err(at(format!(
                        "vertex colours are given on some vertices but not others \
                         (line {c} has one, line {p} has none)"
                    )));
                }
                s.vertices += 1;
            }
            "vt" => {
                let rest: Vec<&str> = words.collect();
                if !(2..=3).contains(&rest.len()) {
                    return Err(at(format!(
                        "a texture coordinate is `vt u v`, found {} numbers",
                        rest.len()
                    )));
                }
                for w in &rest {
                    finite(w).map_err(|m| at(format!("texture coordinate {m}")))?;
                }
                s.texcoords += 1;
            }
            "vn" => {
                let rest: Vec<&str> = words.collect();
                if rest.len() != 3 {
                    return Err(at(format!(
                        "a normal is `vn x y z`, found {} numbers",
                        rest.len()
                    )));
                }
                for w in &rest {
                    finite(w).map_err(|m| at(format!("normal {m}")))?;
                }
                normals += 1;
            }
            "f" | "l" => {
                let mut corners = 0usize;
                for word in words {
                    corners += 1;
                    let mut parts = word.split('/');
                    let counts = [s.vertices, s.texcoords, normals];
                    let names = ["vertex", "texture coordinate", "normal"];
                    let mut has_uv = false;
                    for (kind, part) in parts.by_ref().take(3).enumerate() {
                        if part.is_empty() {
                            if kind == 0 {
                                return Err(at(format!(
                                    "face corner `{word}` has no vertex index"
                                )));
                            }
                            continue;
                        }
                        has_uv |= kind == 1;
                        let index: i64 = part.parse().map_err(|_| {
                            at(format!("face corner `{word}`: `{part}` is not an index"))
                        })?;
                        if index == 0 {
                            return Err(at(format!(
                                "face corner `{word}`: {} index 0 (OBJ counts from 1)",
                                names[kind]
                            )));
                        }
                        if index < 0 {
                            if index.unsigned_abs() > counts[kind] as u64 {
                                return Err(at(format!(
                                    "face corner `{word}`: relative {} index {index} is out of \
                                     range ({} defined so far)",
                                    names[kind], counts[kind]
                                )));
                            }
                        } else if index as u64 > max_ref[kind].0 {
                            max_ref[kind] = (index as u64, n);
                        }
                    }
                    if parts.next().is_some() {
                        return Err(at(format!(
                            "face corner `{word}` has more than three indices (v/vt/vn)"
                        )));
                    }
                    if keyword == "f" && !has_uv && s.texcoords > 0 {
                        s.corners_without_uv += 1;
                    }
                }
                if keyword == "l" {
                    continue;
                }
                if corners < 3 {
                    return Err(at(format!(
                        "a face needs at least three corners, found {corners}"
                    )));
                }
                s.faces += 1;
            }
            "o" | "g" | "mtllib" => {}
            "usemtl" => {
                let name = line.split_once(' ').unwrap_or_default().1.trim();
                if name.is_empty() {
                    return Err(at("`usemtl` needs a material name (after one space)".into()));
                }
                if !s.usemtl.iter().any(|(m, _)| m == name) {
                    s.usemtl.push((name.to_string(), n));
                }
            }
            k if IGNORED.contains(&k) => {
                freeform |= matches!(k, "curv" | "curv2" | "surf");
            }
            k => {
                unknown_count += 1;
                if unknown.is_none() {
                    unknown = Some((k.chars().take(40).collect(), n));
                }
            }
        }
    }

    let counts = [s.vertices, s.texcoords, normals];
    let names = ["vertex", "texture coordinate", "normal"];
    for kind in 0..3 {
        let (index, line) = max_ref[kind];
        if index > counts[kind] as u64 {
            return Err(Error::input_at(
                path,
                line,
                format!(
                    "face {} index {index} is out of range (the file has {})",
                    names[kind], counts[kind]
                ),
            ));
        }
    }
    if s.faces == 0 {
        return Err(Error::input(
            path,
            format!(
                "no faces: not a surface ({} vertices, 0 `f` lines)",
                s.vertices
            ),
        ));
    }
    s.coloured = first_coloured.is_some();
    if let Some((word, line)) = unknown {
        let more = match unknown_count - 1 {
            0 => String::new(),
            k => format!(" (and {k} more unknown lines)"),
        };
        warnings.push(Warning::new(format!(
            "{}:{line}: unknown statement `{word}` ignored{more}",
            path.display()
        )));
    }
    if freeform {
        warnings.push(Warning::new(format!(
            "{}: free-form curves and surfaces are ignored; only polygon faces are read",
            path.display()
        )));
    }
    Ok(s)
}

/// Parses a number as `tobj` does (as `f32`) and insists it is finite there.
fn finite(word: &str) -> std::result::Result<f32, String> {
    match word.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("`{word}` is not a finite number")),
        Err(_) => Err(format!("`{word}` is not a number")),
    }
}

/// Finds where a byte buffer stops being text: the 1-based line of the first invalid UTF-8
/// sequence or control character, if any.
pub(crate) fn binary_line(bytes: &[u8]) -> Option<usize> {
    let valid = match std::str::from_utf8(bytes) {
        Ok(_) => bytes.len(),
        Err(e) => e.valid_up_to(),
    };
    let bad = bytes[..valid]
        .iter()
        .position(|&b| b < 0x20 && !matches!(b, b'\n' | b'\r' | b'\t' | 0x0c))
        .unwrap_or(valid);
    (bad < bytes.len()).then(|| 1 + bytes[..bad].iter().filter(|&&b| b == b'\n').count())
}
