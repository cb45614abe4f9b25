//! Reading an OBJ's text in one pass: every line is checked and what it says is built into a
//! [`Mesh`] at once.
//!
//! Hand-written because `tobj` is lenient (it accepts `nan`, skips bad colour values, keeps
//! faces with zero or out-of-range indices until it fails without saying where), its errors
//! carry no line numbers, and checking the text first and letting `tobj` parse it again read
//! every line twice. The mesh is built as `tobj` builds it (so patterns do not change with the
//! reader): one part per `o`/`g` group and material, each part's vertices in the order its
//! faces first use them, polygons fanned from their first corner, `v x y z w` divided by `w`,
//! numbers read as `f32`.

use std::collections::HashMap;
use std::path::Path;

use glam::DVec3;

use super::Mesh;
use crate::{Error, Result, Warning};

/// What the reader learnt about the file besides the mesh, for the loader's warnings.
#[derive(Debug, Default)]
pub(crate) struct Found {
    /// Some colour component is above 1: the file uses 0..255 (the mesh's colours are scaled).
    pub colour_255: bool,
    /// `usemtl` names and the line (1-based) each first appears on.
    pub usemtl: Vec<(String, usize)>,
    /// Face corners without a `vt` index in a file that has texture coordinates.
    pub corners_without_uv: usize,
}

/// The most corners one face may have. A polygon is fanned into `corners - 2` triangles, all
/// sharing its first vertex; a toy's faces have a handful of corners (a cylinder's cap a few
/// hundred). A fan of thousands of slivers makes the later stages slow (measured: a flat
/// 2000-gon generates in 3 s, an 8000-gon in 35 s, growing as the square), so a larger face is
/// a broken or hostile file, refused at its line before it costs time and memory downstream.
pub const MAX_FACE_CORNERS: usize = 1_000;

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

/// A texture coordinate index that the corner does not have.
const NO_UV: u32 = u32::MAX;

/// The names of the index kinds, as the messages say them.
const KINDS: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// One run of faces with one group name and one material (`tobj`'s "model").
struct Part {
    name: String,
    material: Option<usize>,
    /// Range into `Reader::corners` (three per triangle).
    corners: std::ops::Range<usize>,
    /// Texture coordinates defined when the part ended: a part ended before any `vt` has none.
    texcoords: usize,
}

/// The reader's state between lines.
struct Reader<'p, 'm> {
    path: &'p Path,
    /// Loads an MTL file named by `mtllib` (the rest of the line) and returns the names of its
    /// materials, in order.
    mtllib: &'m mut dyn FnMut(&str) -> Vec<String>,
    positions: Vec<[f32; 3]>,
    colours: Vec<[f32; 3]>,
    texcoords: Vec<[f32; 2]>,
    normals: usize,
    /// `(vertex, texture coordinate or NO_UV)` of every triangle corner, 0-based.
    corners: Vec<(u32, u32)>,
    parts: Vec<Part>,
    /// The current part: its name, material and first corner.
    name: String,
    material: Option<usize>,
    part_start: usize,
    faces: usize,
    /// Every material name of the MTL files read so far (a later definition wins).
    materials: HashMap<String, usize>,
    material_count: usize,
    first_coloured: Option<usize>,
    first_plain: Option<usize>,
    /// The largest positive index of each kind and the first line it appears on: checked
    /// against the final counts at the end (positive indices may refer forward).
    max_ref: [(u64, usize); 3],
    unknown: Option<(String, usize)>,
    unknown_count: usize,
    freeform: bool,
    usemtl_seen: HashMap<String, ()>,
    found: Found,
}

/// Reads `text` (the whole OBJ, already known to be UTF-8 without control characters) into a
/// mesh that is not yet cleaned (faces outside any group in the group `stem`). `mtllib` is called for every `mtllib` line with the rest of
/// the line and returns the names of the materials it loaded; materials are numbered in the
/// order they were loaded, and a face's material is the one its `usemtl` named when it was read.
///
/// Errors: [`Error::Input`] naming `path` and the line of the first problem.
pub(crate) fn read(
    text: &str,
    path: &Path,
    stem: &str,
    warnings: &mut Vec<Warning>,
    mtllib: &mut dyn FnMut(&str) -> Vec<String>,
) -> Result<(Mesh, Found)> {
    let mut r = Reader {
        path,
        mtllib,
        positions: Vec::new(),
        colours: Vec::new(),
        texcoords: Vec::new(),
        normals: 0,
        corners: Vec::new(),
        parts: Vec::new(),
        name: "unnamed_object".into(),
        material: None,
        part_start: 0,
        faces: 0,
        materials: HashMap::new(),
        material_count: 0,
        first_coloured: None,
        first_plain: None,
        max_ref: [(0, 0); 3],
        unknown: None,
        unknown_count: 0,
        freeform: false,
        usemtl_seen: HashMap::new(),
        found: Found::default(),
    };
    let ascii = text.is_ascii();
    let (mut at, mut n) = (0, 0);
    while at < text.len() {
        n += 1;
        // The plain lines nearly every file consists of are read at once, their end found as
        // they are read; anything else (and every problem) goes the long way, which says what
        // is wrong.
        if ascii && let Some(next) = r.plain_line(text.as_bytes(), at, n) {
            at = next;
            continue;
        }
        let (line, next) = line_at(text, at);
        r.line(line, n, ascii)?;
        at = next;
    }
    r.finish(stem, warnings)
}

/// The words of a line: the ASCII splitter is the faster, and on ASCII text the same.
enum Words<'a> {
    Ascii(std::str::SplitAsciiWhitespace<'a>),
    Unicode(std::str::SplitWhitespace<'a>),
}

impl<'a> Iterator for Words<'a> {
    type Item = &'a str;
    fn next(&mut self) -> Option<&'a str> {
        match self {
            Words::Ascii(w) => w.next(),
            Words::Unicode(w) => w.next(),
        }
    }
}

/// The word of `bytes` at `*at` (up to ASCII whitespace or the end; `*at` moves past it) if it
/// is a face corner of one to three `/`-separated parts, each plain digits (at most 18, not 0)
/// or empty (but the first): its indices. `None` for anything else (signs, relative indices,
/// zero, garbage), which [`Reader::corner`] reads and reports in full.
fn plain_corner(bytes: &[u8], at: &mut usize) -> Option<[Option<u64>; 3]> {
    let mut parts = [None; 3];
    let mut kind = 0;
    let mut i = *at;
    loop {
        // One part's digits (more than 18 are refused after them), then what ends it.
        let mut value = 0;
        let count = digit_run(bytes, &mut i, &mut value);
        if count > 18 {
            return None;
        }
        parts[kind] = (count > 0).then_some(value);
        match bytes.get(i) {
            Some(b'/') if kind < 2 => {
                kind += 1;
                i += 1;
            }
            Some(b) if !b.is_ascii_whitespace() => return None,
            _ => break,
        }
    }
    *at = i;
    (parts[0].is_some() && parts.iter().flatten().all(|&i| i > 0)).then_some(parts)
}

/// Moves `*i` past the ASCII digits of `bytes` there, appending them to `*value`
/// (`value × 10 + digit` each, wrapping: callers refuse runs too long for a `u64`), and
/// returns how many there were.
fn digit_run(bytes: &[u8], i: &mut usize, value: &mut u64) -> usize {
    let start = *i;
    while let Some(digit) = bytes
        .get(*i)
        .map(|b| b.wrapping_sub(b'0'))
        .filter(|&d| d < 10)
    {
        *value = value.wrapping_mul(10).wrapping_add(u64::from(digit));
        *i += 1;
    }
    *i - start
}

/// `10^n` for the digits of a run of `n` ≤ 8.
const POW10_U64: [u64; 9] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
];

/// [`digit_run`] eight bytes at a time while eight are left: which are digits by whole-word
/// arithmetic, and their value by three multiplies (Lemire's), rather than a loop per digit
/// whose exit, at a length that varies from number to number, the branch predictor misses.
/// For the digits after a point (five to eight in a typical OBJ: on Spot 15 k mispredictions
/// fewer and 0.4 M instructions); a run of one to four digits (before a point, a corner's
/// index) is cheaper digit by digit.
fn digit_run_wide(bytes: &[u8], i: &mut usize, value: &mut u64) -> usize {
    const ONES: u64 = 0x0101_0101_0101_0101;
    let start = *i;
    while let Some(chunk) = bytes.get(*i..*i + 8) {
        let word = u64::from_le_bytes(chunk.try_into().unwrap_or_default());
        // Digits become 0..=9 and nothing else is below 10; a byte is below 10 when adding
        // 0x76 leaves its top bit clear (a byte of 0x8a or more sets it itself, and the carry it
        // may pass on reaches only later bytes, past the first that is not a digit).
        let d = word ^ (0x30 * ONES);
        let not_digit = (d.wrapping_add(0x76 * ONES) | d) & (0x80 * ONES);
        let n = (not_digit.trailing_zeros() / 8) as usize;
        // The run's n bytes moved to the top (the rest shifted out), so that the first is the
        // most significant of eight digits, zeros before it.
        let x = if n == 0 { 0 } else { d << (64 - 8 * n) };
        // Pairs, then fours, then all eight.
        let x = x.wrapping_mul(10).wrapping_add(x >> 8);
        let x = (x & 0x0000_00ff_0000_00ff)
            .wrapping_mul(100 + (1_000_000 << 32))
            .wrapping_add(((x >> 16) & 0x0000_00ff_0000_00ff).wrapping_mul(1 + (10_000 << 32)))
            >> 32;
        *value = value.wrapping_mul(POW10_U64[n]).wrapping_add(x);
        *i += n;
        if n < 8 {
            return *i - start;
        }
    }
    digit_run(bytes, i, value);
    *i - start
}

/// The line of `text` that begins at byte `at`, as [`str::lines`] gives it (up to the next
/// `\n`, a `\r` before it dropped), and where the next one begins.
fn line_at(text: &str, at: usize) -> (&str, usize) {
    let rest = &text[at..];
    match rest.bytes().position(|b| b == b'\n') {
        Some(end) => {
            let line = &rest[..end];
            (line.strip_suffix('\r').unwrap_or(line), at + end + 1)
        }
        None => (rest, text.len()),
    }
}

/// Whether `b` separates the words of a line: ASCII whitespace but the line break.
fn is_space(b: u8) -> bool {
    b.is_ascii_whitespace() && b != b'\n'
}

/// Moves `*at` past the spaces ([`is_space`]) of `text` there.
fn skip_spaces(text: &[u8], at: &mut usize) {
    while text.get(*at).is_some_and(|&b| is_space(b)) {
        *at += 1;
    }
}

/// Whether `*at` is where the line ends (its `\n`, or the end of the text).
fn line_end(text: &[u8], at: usize) -> bool {
    text.get(at).is_none_or(|&b| b == b'\n')
}

/// Up to `N` words into an array; returns how many there were in all.
fn take<'a, const N: usize>(words: Words<'a>, out: &mut [&'a str; N]) -> usize {
    let mut count = 0;
    for w in words {
        if count < N {
            out[count] = w;
        }
        count += 1;
    }
    count
}

impl Reader<'_, '_> {
    fn at(&self, n: usize, message: String) -> Error {
        Error::input_at(self.path, n, message)
    }

    fn line(&mut self, line: &str, n: usize, ascii: bool) -> Result<()> {
        let mut words = if ascii {
            Words::Ascii(line.split_ascii_whitespace())
        } else {
            Words::Unicode(line.split_whitespace())
        };
        let Some(keyword) = words.next() else {
            return Ok(());
        };
        match keyword {
            k if k.starts_with('#') => Ok(()),
            "v" => self.vertex(words, n),
            "vt" => self.texcoord(words, n),
            "vn" => self.normal(words, n),
            "f" => self.face(words, n),
            "l" => self.polyline(words, n),
            "o" | "g" => {
                self.group(line);
                Ok(())
            }
            "mtllib" => {
                let rest = line.split_once(' ').unwrap_or_default().1.trim();
                for name in (self.mtllib)(rest) {
                    self.materials.insert(name, self.material_count);
                    self.material_count += 1;
                }
                Ok(())
            }
            "usemtl" => self.usemtl(line, n),
            k if IGNORED.contains(&k) => {
                self.freeform |= matches!(k, "curv" | "curv2" | "surf");
                Ok(())
            }
            k => {
                self.unknown_count += 1;
                if self.unknown.is_none() {
                    self.unknown = Some((k.chars().take(40).collect(), n));
                }
                Ok(())
            }
        }
    }

    /// `v x y z`, `v x y z w` or `v x y z r g b`.
    fn vertex(&mut self, words: Words, n: usize) -> Result<()> {
        let mut rest = [""; 6];
        let count = take(words, &mut rest);
        if count < 3 {
            return Err(self.at(
                n,
                format!("a vertex needs three coordinates (`v x y z`), found {count}"),
            ));
        }
        let mut p = [0f32; 3];
        for (x, w) in p.iter_mut().zip(&rest) {
            *x = finite(w).map_err(|m| self.at(n, format!("vertex coordinate {m}")))?;
        }
        match count {
            3 => {}
            4 => {
                let w = finite(rest[3]).map_err(|m| self.at(n, format!("vertex weight {m}")))?;
                if w == 0.0 {
                    return Err(self.at(n, "vertex weight w is 0".into()));
                }
                p = p.map(|x| x / w);
            }
            6 => {
                let mut c = [0f32; 3];
                for (x, w) in c.iter_mut().zip(&rest[3..]) {
                    *x = finite(w).map_err(|m| self.at(n, format!("vertex colour {m}")))?;
                    if *x < 0.0 {
                        return Err(self.at(n, format!("vertex colour {x} is negative")));
                    }
                    self.found.colour_255 |= *x > 1.0;
                }
                self.colours.push(c);
            }
            k => {
                return Err(self.at(
                    n,
                    format!(
                        "a vertex is `v x y z`, `v x y z w` or `v x y z r g b`; \
                         found {k} numbers"
                    ),
                ));
            }
        }
        if count == 6 {
            self.first_coloured.get_or_insert(n);
        } else {
            self.first_plain.get_or_insert(n);
        }
        if let (Some(c), Some(p)) = (self.first_coloured, self.first_plain) {
            return Err(self.at(
                n,
                format!(
                    "vertex colours are given on some vertices but not others \
                     (line {c} has one, line {p} has none)"
                ),
            ));
        }
        self.positions.push(p);
        Ok(())
    }

    /// `vt u v [w]`.
    fn texcoord(&mut self, words: Words, n: usize) -> Result<()> {
        let mut rest = [""; 3];
        let count = take(words, &mut rest);
        if !(2..=3).contains(&count) {
            return Err(self.at(
                n,
                format!("a texture coordinate is `vt u v`, found {count} numbers"),
            ));
        }
        let mut uv = [0f32; 3];
        for (x, w) in uv.iter_mut().zip(&rest[..count]) {
            *x = finite(w).map_err(|m| self.at(n, format!("texture coordinate {m}")))?;
        }
        self.texcoords.push([uv[0], uv[1]]);
        Ok(())
    }

    /// `vn x y z`: checked and counted (normals are not used).
    fn normal(&mut self, words: Words, n: usize) -> Result<()> {
        let mut rest = [""; 3];
        let count = take(words, &mut rest);
        if count != 3 {
            return Err(self.at(n, format!("a normal is `vn x y z`, found {count} numbers")));
        }
        for w in &rest {
            finite(w).map_err(|m| self.at(n, format!("normal {m}")))?;
        }
        self.normals += 1;
        Ok(())
    }

    /// One corner `v`, `v/vt`, `v//vn` or `v/vt/vn`: its 0-based vertex and texture
    /// coordinate (or [`NO_UV`]).
    fn corner(&mut self, word: &str, n: usize) -> Result<(u32, u32)> {
        if let Some(parts) = plain_corner(word.as_bytes(), &mut 0) {
            return Ok(self.plain_indices(parts, n));
        }
        let counts = [self.positions.len(), self.texcoords.len(), self.normals];
        let mut resolved = [u32::MAX; 3];
        let mut parts = word.split('/');
        for (kind, part) in parts.by_ref().take(3).enumerate() {
            if part.is_empty() {
                if kind == 0 {
                    return Err(self.at(n, format!("face corner `{word}` has no vertex index")));
                }
                continue;
            }
            let index: i64 = part.parse().map_err(|_| {
                self.at(n, format!("face corner `{word}`: `{part}` is not an index"))
            })?;
            if index == 0 {
                return Err(self.at(
                    n,
                    format!(
                        "face corner `{word}`: {} index 0 (OBJ counts from 1)",
                        KINDS[kind]
                    ),
                ));
            }
            if index < 0 {
                if index.unsigned_abs() > counts[kind] as u64 {
                    return Err(self.at(
                        n,
                        format!(
                            "face corner `{word}`: relative {} index {index} is out of \
                             range ({} defined so far)",
                            KINDS[kind], counts[kind]
                        ),
                    ));
                }
                resolved[kind] = (counts[kind] as i64 + index) as u32;
            } else {
                if index as u64 > self.max_ref[kind].0 {
                    self.max_ref[kind] = (index as u64, n);
                }
                // Beyond u32 it is out of range anyway: the end of the file says so.
                resolved[kind] = u32::try_from(index - 1).unwrap_or(u32::MAX - 1);
            }
        }
        if parts.next().is_some() {
            return Err(self.at(
                n,
                format!("face corner `{word}` has more than three indices (v/vt/vn)"),
            ));
        }
        Ok((resolved[0], resolved[1]))
    }

    /// The corner of [`plain_corner`]'s indices (counted from 1, as nearly every file writes
    /// them), resolved as [`corner`](Self::corner) resolves them.
    fn plain_indices(&mut self, parts: [Option<u64>; 3], n: usize) -> (u32, u32) {
        let mut resolved = [u32::MAX; 3];
        for (kind, index) in parts.into_iter().enumerate() {
            let Some(index) = index else { continue };
            if index > self.max_ref[kind].0 {
                self.max_ref[kind] = (index, n);
            }
            resolved[kind] = u32::try_from(index - 1).unwrap_or(u32::MAX - 1);
        }
        (resolved[0], resolved[1])
    }

    /// The face corner at `*at` (after spaces) of line `n`, counted: `Some(None)` at the
    /// line's end, `None` at a corner that is not plain ([`plain_corner`]).
    #[inline(always)]
    fn plain_face_corner(
        &mut self,
        text: &[u8],
        at: &mut usize,
        n: usize,
    ) -> Option<Option<(u32, u32)>> {
        skip_spaces(text, at);
        if line_end(text, *at) {
            return Some(None);
        }
        let corner = self.plain_indices(plain_corner(text, at)?, n);
        if corner.1 == NO_UV && !self.texcoords.is_empty() {
            self.found.corners_without_uv += 1;
        }
        Some(Some(corner))
    }

    /// Reads line `n` at once if it is one of the plain lines nearly every file consists of: `v`
    /// with three (or, coloured, six) [`plain_f32`] numbers, `vt` with two or three, `vn` with
    /// three, or `f` with three to [`MAX_FACE_CORNERS`] [`plain_corner`]s (or an empty line). The
    /// line begins at byte `start` of `text`. Returns where the next line begins if it did; if
    /// not, nothing changed, and [`line`](Self::line) reads it the long way, which finds the
    /// same and says what is wrong with the rest.
    fn plain_line(&mut self, text: &[u8], start: usize, n: usize) -> Option<usize> {
        let mut at = start;
        skip_spaces(text, &mut at);
        let word = at;
        while text.get(at).is_some_and(|b| !b.is_ascii_whitespace()) {
            at += 1;
        }
        match &text[word..at] {
            // Only spaces: the line ends here.
            b"" => {}
            b"v" => {
                let mut x = [0f32; 6];
                match plain_numbers(text, &mut at, &mut x) {
                    3 if self.first_coloured.is_none() => {
                        self.first_plain.get_or_insert(n);
                    }
                    6 if self.first_plain.is_none() && x[3..].iter().all(|&c| c >= 0.0) => {
                        self.found.colour_255 |= x[3..].iter().any(|&c| c > 1.0);
                        self.colours.push([x[3], x[4], x[5]]);
                        self.first_coloured.get_or_insert(n);
                    }
                    _ => return None,
                }
                self.positions.push([x[0], x[1], x[2]]);
            }
            b"vt" => {
                let mut x = [0f32; 3];
                if !(2..=3).contains(&plain_numbers(text, &mut at, &mut x)) {
                    return None;
                }
                self.texcoords.push([x[0], x[1]]);
            }
            b"vn" => {
                if plain_numbers(text, &mut at, &mut [0f32; 3]) != 3 {
                    return None;
                }
                self.normals += 1;
            }
            b"f" => {
                // Read straight into the mesh; a corner that is not plain (or one too many)
                // undoes the line, for the long way to read again.
                let saved = (
                    self.corners.len(),
                    self.max_ref,
                    self.found.corners_without_uv,
                );
                // The first two corners, then the rest, each making a triangle with them (a
                // loop choosing by the corner's number missed 12.9 k predictions on Spot).
                let plain = 'line: {
                    let mut two = [(0, 0); 2];
                    for corner in &mut two {
                        match self.plain_face_corner(text, &mut at, n) {
                            Some(Some(c)) => *corner = c,
                            _ => break 'line false,
                        }
                    }
                    let [first, mut previous] = two;
                    let mut count = 2;
                    loop {
                        if count == MAX_FACE_CORNERS {
                            skip_spaces(text, &mut at);
                            break line_end(text, at);
                        }
                        let corner = match self.plain_face_corner(text, &mut at, n) {
                            Some(Some(c)) => c,
                            Some(None) => break count >= 3,
                            None => break false,
                        };
                        self.corners.extend([first, previous, corner]);
                        previous = corner;
                        count += 1;
                    }
                };
                if !plain {
                    self.corners.truncate(saved.0);
                    (self.max_ref, self.found.corners_without_uv) = (saved.1, saved.2);
                    return None;
                }
                self.faces += 1;
            }
            _ => return None,
        }
        // At the line's end: the next begins past its `\n`.
        Some(at + 1)
    }

    /// `f c1 c2 c3 ...`: fanned into triangles from the first corner.
    fn face(&mut self, words: Words, n: usize) -> Result<()> {
        let start = self.corners.len();
        let mut first = (0, 0);
        let mut previous = (0, 0);
        let mut count = 0usize;
        for word in words {
            let corner = self.corner(word, n)?;
            if corner.1 == NO_UV && !self.texcoords.is_empty() {
                self.found.corners_without_uv += 1;
            }
            count += 1;
            if count > MAX_FACE_CORNERS {
                return Err(self.at(
                    n,
                    format!(
                        "a face with more than {MAX_FACE_CORNERS} corners (the limit for one \
                         polygon)"
                    ),
                ));
            }
            match count {
                1 => first = corner,
                2 => {}
                _ => self.corners.extend([first, previous, corner]),
            }
            previous = corner;
        }
        if count < 3 {
            self.corners.truncate(start);
            return Err(self.at(
                n,
                format!("a face needs at least three corners, found {count}"),
            ));
        }
        self.faces += 1;
        Ok(())
    }

    /// `l v1 v2 ...`: a polyline, checked like a face's corners and not used.
    fn polyline(&mut self, words: Words, n: usize) -> Result<()> {
        for word in words {
            self.corner(word, n)?;
        }
        Ok(())
    }

    /// Ends the current part if it has faces (as `tobj` does on `o`, `g` and a new material).
    fn end_part(&mut self) {
        if self.corners.len() > self.part_start {
            self.parts.push(Part {
                name: self.name.clone(),
                material: self.material,
                corners: self.part_start..self.corners.len(),
                texcoords: self.texcoords.len(),
            });
            self.part_start = self.corners.len();
        }
    }

    /// `o name` or `g name`: the rest of the line after its first character is the name.
    fn group(&mut self, line: &str) {
        self.end_part();
        let size = line.chars().next().map_or(0, char::len_utf8);
        self.name = line[size..].trim().to_owned();
        if self.name.is_empty() {
            self.name = "unnamed_object".to_owned();
        }
    }

    /// `usemtl name` (the rest of the line after one space).
    fn usemtl(&mut self, line: &str, n: usize) -> Result<()> {
        let name = line.split_once(' ').unwrap_or_default().1.trim();
        if name.is_empty() {
            return Err(self.at(n, "`usemtl` needs a material name (after one space)".into()));
        }
        if !self.usemtl_seen.contains_key(name) {
            self.usemtl_seen.insert(name.to_string(), ());
            self.found.usemtl.push((name.to_string(), n));
        }
        let material = self.materials.get(name).copied();
        if material != self.material {
            self.end_part();
        }
        self.material = material;
        Ok(())
    }

    /// The checks only the whole file can answer, the warnings, and the mesh.
    fn finish(mut self, stem: &str, warnings: &mut Vec<Warning>) -> Result<(Mesh, Found)> {
        let counts = [self.positions.len(), self.texcoords.len(), self.normals];
        for kind in 0..3 {
            let (index, line) = self.max_ref[kind];
            if index > counts[kind] as u64 {
                return Err(Error::input_at(
                    self.path,
                    line,
                    format!(
                        "face {} index {index} is out of range (the file has {})",
                        KINDS[kind], counts[kind]
                    ),
                ));
            }
        }
        if self.faces == 0 {
            return Err(Error::input(
                self.path,
                format!(
                    "no faces: not a surface ({} vertices, 0 `f` lines)",
                    self.positions.len()
                ),
            ));
        }
        if let Some((word, line)) = &self.unknown {
            let more = match self.unknown_count - 1 {
                0 => String::new(),
                k => format!(" (and {k} more unknown lines)"),
            };
            warnings.push(Warning::new(format!(
                "{}:{line}: unknown statement `{word}` ignored{more}",
                self.path.display()
            )));
        }
        if self.freeform {
            warnings.push(Warning::new(format!(
                "{}: free-form curves and surfaces are ignored; only polygon faces are read",
                self.path.display()
            )));
        }
        // The last part is kept even without faces: its name is a group, its material counts.
        self.parts.push(Part {
            name: std::mem::take(&mut self.name),
            material: self.material,
            corners: self.part_start..self.corners.len(),
            texcoords: self.texcoords.len(),
        });
        let mesh = self.build(stem);
        Ok((mesh, self.found))
    }

    /// Builds the mesh part by part: each part gets its own copy of the vertices it uses, in
    /// the order it first uses them (the cleaning welds them back together).
    /// Faces outside any named group take `stem` (the file's) as their group.
    fn build(&self, stem: &str) -> Mesh {
        let mut mesh = Mesh::default();
        let coloured = self.first_coloured.is_some();
        let any_uv = self
            .parts
            .iter()
            .any(|p| p.texcoords > 0 && !p.corners.is_empty());
        let any_material = self.parts.iter().any(|p| p.material.is_some());
        let colour_scale = if self.found.colour_255 {
            1.0 / 255.0
        } else {
            1.0
        };
        let triangles = self.corners.len() / 3;
        mesh.triangles.reserve(triangles);
        // Each file vertex once, as a file of one part uses them (more parts may add copies).
        mesh.positions.reserve(self.positions.len());
        mesh.face_group.reserve(triangles);
        let mut colours = Vec::new();
        let mut uvs = Vec::with_capacity(if any_uv { triangles } else { 0 });
        let mut face_material = Vec::new();
        let mut group_index: HashMap<&str, u32> = HashMap::new();
        // The part's index of each file vertex (u32::MAX: not used yet in this part).
        let mut local = vec![u32::MAX; self.positions.len()];
        let mut used: Vec<u32> = Vec::new();
        for part in &self.parts {
            let base = mesh.positions.len() as u32;
            let name = match part.name.as_str() {
                "unnamed_object" => stem,
                n => n,
            };
            let next = group_index.len() as u32;
            let group = *group_index.entry(name).or_insert_with(|| {
                mesh.groups.push(name.to_string());
                next
            });
            let corners = &self.corners[part.corners.clone()];
            let mut last_uv = None;
            for tri in corners.chunks_exact(3) {
                let mut t = [0u32; 3];
                let mut uv = [[0f32; 2]; 3];
                for (k, &(v, vt)) in tri.iter().enumerate() {
                    let slot = &mut local[v as usize];
                    if *slot == u32::MAX {
                        *slot = used.len() as u32;
                        used.push(v);
                        let p = self.positions[v as usize];
                        mesh.positions
                            .push(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
                        if coloured {
                            colours.push(
                                self.colours[v as usize]
                                    .map(|c| (c * colour_scale).clamp(0.0, 1.0)),
                            );
                        }
                    }
                    t[k] = base + *slot;
                    if any_uv && part.texcoords > 0 {
                        // A corner without `vt` reuses the previous corner's (the first
                        // corner of a part, the file's first).
                        let j = if vt == NO_UV {
                            last_uv.unwrap_or(0)
                        } else {
                            vt as usize
                        };
                        last_uv = Some(j);
                        uv[k] = self.texcoords[j];
                    }
                }
                mesh.triangles.push(t);
                mesh.face_group.push(group);
                if any_material {
                    // Faces without a material get one past the MTL's: see attach_materials.
                    face_material.push(part.material.map_or(u32::MAX, |id| id as u32));
                }
                if any_uv {
                    uvs.push(uv);
                }
            }
            for &v in &used {
                local[v as usize] = u32::MAX;
            }
            used.clear();
        }
        if coloured {
            mesh.vertex_colour = Some(colours);
        }
        if any_uv {
            mesh.corner_uv = Some(uvs);
        }
        if any_material {
            mesh.face_material = Some(face_material);
        }
        mesh
    }
}

/// Reads the words of the line at `*at` in `text` as [`plain_f32`]s into `out`, up to the
/// line's end (where `*at` is left): how many there are, or 0 when there are more than `out`
/// holds or one is not plain.
fn plain_numbers(text: &[u8], at: &mut usize, out: &mut [f32]) -> usize {
    let mut count = 0;
    loop {
        skip_spaces(text, at);
        if line_end(text, *at) {
            return count;
        }
        match (out.get_mut(count), plain_f32(text, at)) {
            (Some(x), Some(value)) => *x = value,
            _ => return 0,
        }
        count += 1;
    }
}

/// Powers of ten that are exact `f32`s (5^10 < 2^24).
const POW10: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];

/// The word of `bytes` at `*at` (up to ASCII whitespace or the end; `*at` moves past it) if it
/// is a plain decimal — an optional sign, digits with at most one point among them — whose
/// digits (at most 19) make an integer `m` ≤ 2^24 with at most ten after the point, as `str::parse::<f32>`
/// reads it; `None` for anything else. Both `m` and 10^k are exact `f32`s, so the one correctly
/// rounded division gives the correctly rounded value of the decimal, which is what the
/// standard parser returns (its own fast path is this one): the same bits, without its set-up.
fn plain_f32(bytes: &[u8], at: &mut usize) -> Option<f32> {
    let mut i = *at;
    let negative = bytes.get(i) == Some(&b'-');
    i += usize::from(negative || bytes.get(i) == Some(&b'+'));
    // The digits before the point, then those after it; more than 2^24 (or digits enough to
    // wrap) is refused after them.
    let mut m = 0u64;
    let before = digit_run(bytes, &mut i, &mut m);
    let after_point = if bytes.get(i) == Some(&b'.') {
        i += 1;
        digit_run_wide(bytes, &mut i, &mut m)
    } else {
        0
    };
    let ends = bytes.get(i).is_none_or(u8::is_ascii_whitespace);
    if !ends || before + after_point == 0 || before + after_point > 19 || m > 1 << 24 {
        return None;
    }
    *at = i;
    // `x` is +0 or more: setting its sign bit is negating it, without a branch on the sign
    // (2.8 k mispredictions on Spot).
    let x = m as f32 / *POW10.get(after_point)?;
    Some(f32::from_bits(x.to_bits() | u32::from(negative) << 31))
}

/// Parses a number as `tobj` does (as `f32`) and insists it is finite there.
fn finite(word: &str) -> std::result::Result<f32, String> {
    match word.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("`{word}` is not a finite number")),
        Err(_) => Err(format!("`{word}` is not a number")),
    }
}

/// Whether `bytes` are ASCII without control characters but for line ends, tabs and form
/// feeds: text, as [`binary_line`] would find, in one quick pass (the test is branch-free over
/// blocks of bytes, so the compiler vectorises it).
pub(crate) fn plain_text(bytes: &[u8]) -> bool {
    let plain = |b: u8| (0x20..0x80).contains(&b) || matches!(b, b'\n' | b'\r' | b'\t' | 0x0c);
    let mut blocks = bytes.chunks_exact(64);
    let whole = blocks
        .by_ref()
        .all(|block| block.iter().fold(true, |ok, &b| ok & plain(b)));
    whole && blocks.remainder().iter().all(|&b| plain(b))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_those_of_str_lines() {
        for text in [
            "",
            "\n",
            "a",
            "a\n",
            "a\r\nb",
            "a\r\n\r\nb\r",
            "\r\n",
            "a\rb\n\n",
            "é\nü\r\n",
        ] {
            let mut ours = Vec::new();
            let mut at = 0;
            while at < text.len() {
                let (line, next) = line_at(text, at);
                ours.push(line);
                at = next;
            }
            assert_eq!(ours, text.lines().collect::<Vec<_>>(), "{text:?}");
        }
    }

    #[test]
    fn plain_numbers_are_read_as_the_standard_parser_reads_them() {
        let check = |word: &str| {
            let mut at = 0;
            let plain = plain_f32(word.as_bytes(), &mut at);
            if let Some(x) = plain {
                let std: f32 = word.parse().unwrap();
                assert_eq!(x.to_bits(), std.to_bits(), "{word}");
            }
            // With more text after it, the word is read eight bytes at a time.
            for after in [" 12345678", "\n0.5 -0.25", "\t\t\t\t\t\t\t\t"] {
                let mut at_long = 0;
                let long = plain_f32(format!("{word}{after}").as_bytes(), &mut at_long);
                assert_eq!(long.map(f32::to_bits), plain.map(f32::to_bits), "{word}");
                assert_eq!(at_long, at, "{word}");
            }
        };
        // Every digit count and point position near the limits, and pseudo-random mantissas.
        let mut seed = 0x2545f4914f6cdd1du64;
        let mut taken = 0;
        for i in 0..200_000u64 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let m = match i % 4 {
                0 => seed % (1 << 24) + 1,
                1 => (1 << 24) - (seed % 1000),
                2 => seed % 100_000_000,
                _ => seed % 10_000,
            };
            let digits = m.to_string();
            let point = (seed >> 40) as usize % (digits.len() + 12);
            let word = if point <= digits.len() {
                format!(
                    "{}.{}",
                    &digits[..digits.len() - point],
                    &digits[digits.len() - point..]
                )
            } else {
                format!("0.{}{digits}", "0".repeat(point - digits.len()))
            };
            let word = if seed & 1 == 1 {
                format!("-{word}")
            } else {
                word
            };
            taken += usize::from(plain_f32(word.as_bytes(), &mut 0).is_some());
            check(&word);
        }
        assert!(taken > 50_000, "{taken}");
        for word in [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.0",
            "1",
            "5.",
            ".5",
            "-.5",
            "+.5",
            "16777216",
            "16777217",
            "1.6777216",
            "0.0000000001",
            "0.00000000001",
            "12345678.9",
            "007.50",
            "1e5",
            "inf",
            "nan",
            "-",
            ".",
            "",
            "1.2.3",
            "--1",
            "+-1",
            "1-",
            "0x10",
            "1_0",
            "３",
            "12345678",
            "123456789",
            "1234567.8",
            "0.12345678",
            "-0.000000012345678",
            "000000000000000001",
            "0000000000000000001",
            "00000000000000000001",
            "99999999999999999999.9",
            "1.0000000\u{e9}",
        ] {
            check(word);
        }
        for not_plain in [
            "1e5", "inf", "nan", "-", ".", "", "1.2.3", "--1", "16777217", "1_0",
        ] {
            assert_eq!(plain_f32(not_plain.as_bytes(), &mut 0), None, "{not_plain}");
        }
    }

    #[test]
    fn plain_text_is_what_binary_line_accepts_as_ascii() {
        for bytes in [
            &b""[..],
            b"v 1 2 3\r\n\tf\x0c 1 2 3\n",
            b"v 1 2 3\x00",
            b"\x1fv",
            b"caf\xc3\xa9",
            b"\x7f",
        ] {
            let mut long = b"v 0.5 0.25 0.125\n".repeat(9);
            long.extend_from_slice(bytes);
            for b in [bytes, &long[..]] {
                assert_eq!(
                    plain_text(b),
                    b.is_ascii() && binary_line(b).is_none(),
                    "{b:?}"
                );
            }
        }
    }

    #[test]
    fn plain_corners_are_read_as_in_full() {
        // Read a byte at a time (at the text's end) or eight (with more after it), the same.
        let plain_corner = |word: &[u8], at: &mut usize| {
            let found = super::plain_corner(word, at);
            for after in [&b" 12345678/9"[..], b"\n", b"\r\n        "] {
                let (long, mut at_long) = ([word, after].concat(), 0);
                assert_eq!(super::plain_corner(&long, &mut at_long), found, "{word:?}");
                assert_eq!(at_long, *at, "{word:?}");
            }
            found
        };
        assert_eq!(
            plain_corner(b"12345678/123456789/1234567", &mut 0),
            Some([Some(12345678), Some(123456789), Some(1234567)])
        );
        assert_eq!(
            plain_corner(b"123456789012345678", &mut 0),
            Some([Some(123456789012345678), None, None])
        );
        assert_eq!(plain_corner(b"12", &mut 0), Some([Some(12), None, None]));
        assert_eq!(plain_corner(b"3/4", &mut 0), Some([Some(3), Some(4), None]));
        assert_eq!(
            plain_corner(b"3//5", &mut 0),
            Some([Some(3), None, Some(5)])
        );
        assert_eq!(
            plain_corner(b"3/4/5", &mut 0),
            Some([Some(3), Some(4), Some(5)])
        );
        assert_eq!(
            plain_corner(b"3/4/", &mut 0),
            Some([Some(3), Some(4), None])
        );
        for other in [
            "",
            "/4",
            "0",
            "3/0",
            "-1",
            "+3",
            "3/4/5/6",
            "3a",
            "1234567890123456789",
            "３",
        ] {
            assert_eq!(plain_corner(other.as_bytes(), &mut 0), None, "{other:?}");
        }
    }

    /// What [`read`] makes of `text`: the mesh and findings, or the error, as text.
    fn read_as_text(text: &str) -> String {
        let mut warnings = Vec::new();
        match read(text, Path::new("m.obj"), "m", &mut warnings, &mut |_| {
            Vec::new()
        }) {
            Ok((mesh, found)) => format!("{mesh:?} {found:?} {warnings:?}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn plain_lines_are_read_as_the_long_way_reads_them() {
        // A text with a non-ASCII line (a comment, read as nothing) goes the long way line by
        // line; the same text without it reads its plain lines at once.
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = |n: usize| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % n as u64) as usize
        };
        let spaces = [" ", " ", " ", "  ", "\t", " \t", "\x0c"];
        let numbers = [
            "1",
            "-0.5",
            "+.25",
            "5.",
            "0.125",
            "1e-3",
            "-",
            ".",
            "0000000000000000000001.5",
            "16777217",
            "1.2.3",
            "nan",
            "0.00000000001",
            "3x",
        ];
        let corners = [
            "1",
            "2",
            "3",
            "1/1",
            "2/2",
            "3/1",
            "1//1",
            "2/1/1",
            "3/",
            "-1",
            "0",
            "1/0",
            "9",
            "+1",
            "1/2/3/4",
            "/1",
            "1234567890123456789",
        ];
        let mut meshes = 0;
        for _ in 0..3000 {
            let mut text = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 1\n");
            for _ in 0..next(8) {
                let mut words: Vec<&str> = match next(9) {
                    0..=2 => vec!["v"],
                    3 => vec!["vt"],
                    4 => vec!["vn"],
                    5..=7 => vec!["f"],
                    _ => vec![["#", "g", "", "s", "usemtl"][next(5)]],
                };
                // Most lines are well formed, so that many texts make a mesh.
                let plain = next(8) > 0;
                let count = match (words[0], plain) {
                    ("v" | "vn", true) => 3,
                    ("vt", true) => 2 + next(2),
                    ("f", true) => 3 + next(2),
                    _ => [3, 3, 3, 2, 4, 6, 1, 0][next(8)],
                };
                for _ in 0..count {
                    words.push(match (words[0], plain) {
                        ("f", true) => corners[next(4)],
                        ("f", false) => corners[next(corners.len())],
                        (_, true) => numbers[next(5)],
                        _ => numbers[next(numbers.len())],
                    });
                }
                if next(6) == 0 {
                    text.push_str(spaces[next(spaces.len())]);
                }
                for (k, w) in words.iter().enumerate() {
                    if k > 0 {
                        text.push_str(spaces[next(spaces.len())]);
                    }
                    text.push_str(w);
                }
                if next(6) == 0 {
                    text.push_str(spaces[next(spaces.len())]);
                }
                text.push_str(["\n", "\n", "\r\n", "\n\n"][next(4)]);
            }
            if next(4) == 0 {
                text.pop();
            }
            // (After a last line without its line break, the comment gets one of its own.)
            let long = match text.ends_with('\n') {
                true => format!("{text}# \u{e9}\n"),
                false => format!("{text}\n# \u{e9}"),
            };
            let read = read_as_text(&text);
            meshes += usize::from(!read.starts_with("m.obj"));
            assert_eq!(read, read_as_text(&long), "{text:?}");
        }
        assert!(meshes > 300, "{meshes}");
    }
}
