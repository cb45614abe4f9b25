//! The stitch lists of a project file, read and written without `ron`: they are nearly all of
//! the file (a 58k-stitch toy's project is 5 MB of lines like
//! `(kind: sc, into: 1, makes: 1, colour: 0, pos: (1.7, -31.7, 76.2)),`) and `ron` reads them
//! at about 30 MB/s, too slow for the follower to open a big toy at once. Every list in the
//! form [`Project::to_ron`](super::Project::to_ron) writes is read here and emptied in the
//! text, and `ron` reads the rest; a list in any other form (comments, other field orders,
//! hexadecimal numbers, `NaN`) leaves the whole text to `ron`, so what is read never differs.
//!
//! The points of the seams' curves and of the stuffed shape (`knit3d simulate`'s, a point per
//! stitch) are lists of the same kind, read and written here alike.
//!
//! Writing is the same split the other way: `ron` writes the project with every round's list
//! empty, and every seam's curve and the stuffed shape's points, and the lists are
//! written into those places here, in `ron`'s own form (its pretty configuration's
//! indentation, its `{:?}` floats), so the file is byte for byte what `ron` alone would write
//! (a test compares them).

use std::fmt::Write as _;

use serde::Deserialize;
use serde::de::IntoDeserializer;

use super::{Project, Seam, Stuffed};
use crate::pattern::{PatchPattern, Round, Stitch, StitchKind};

/// How a round's stitch list stands in the text `ron` writes when it is empty: on a line of its
/// own at the round's depth (five levels of one-space indent). A string's text cannot hold it,
/// since `ron` writes a string's line breaks as `\n`.
const EMPTY: &str = "\n     stitches: [],\n";

/// How a seam's curve stands in the text `ron` writes when it is empty (at a seam's depth:
/// three levels).
const EMPTY_CURVE: &str = "\n   curve: [],\n";

/// How the stuffed shape's points stand in the text `ron` writes when they are none (two
/// levels deep).
const EMPTY_POSITIONS: &str = "\n  positions: [],\n";

/// The project's text with its stitch lists written here and the rest by `ron`; `None` (for
/// `ron` to write it all) should the empty lists not be found one for each round.
pub(super) fn write(project: &Project) -> Option<String> {
    let skeleton = Project {
        format: project.format.clone(),
        version: project.version,
        settings: project.settings.clone(),
        model: project.model.clone(),
        model_unit_mm: project.model_unit_mm,
        patches: project
            .patches
            .iter()
            .map(|p| PatchPattern {
                name: p.name.clone(),
                start: p.start.clone(),
                rounds: vec![Round::default(); p.rounds.len()],
            })
            .collect(),
        seams: project
            .seams
            .iter()
            .map(|s| Seam {
                patches: s.patches.clone(),
                curve: Vec::new(),
                applique: s.applique,
            })
            .collect(),
        palette: project.palette.clone(),
        warnings: project.warnings.clone(),
        timings: project.timings.clone(),
        stuffed: project.stuffed.as_ref().map(|s| Stuffed {
            positions: Vec::new(),
            steps: s.steps,
            fidelity: s.fidelity.clone(),
        }),
        notes: project.notes.clone(),
        face: project.face.clone(),
    };
    let text = super::ron_text(&skeleton);
    let rounds = project.patches.iter().flat_map(|p| &p.rounds);
    let stitches: usize = rounds.clone().map(|r| r.stitches.len()).sum();
    let stuffed = project.stuffed.as_ref().map(|s| &s.positions[..]);
    let points =
        project.seams.iter().map(|s| s.curve.len()).sum::<usize>() + stuffed.map_or(0, <[_]>::len);
    // Each stitch's line is under a hundred bytes, each point's under fifty.
    let mut out = String::with_capacity(text.len() + stitches * 100 + points * 50);
    let mut shortest = zmij::Buffer::new();
    let mut rest = text.as_str();
    for round in rounds {
        let list = (EMPTY, "\n      ", &round.stitches[..]);
        rest = fill_list(&mut out, rest, list, write_stitch, &mut shortest)?;
    }
    (!rest.contains(EMPTY)).then_some(())?;
    // The seams come after the patches.
    for seam in &project.seams {
        let list = (EMPTY_CURVE, "\n    ", &seam.curve[..]);
        rest = fill_list(&mut out, rest, list, write_floats, &mut shortest)?;
    }
    (!rest.contains(EMPTY_CURVE)).then_some(())?;
    // The stuffed shape comes after the seams.
    if let Some(positions) = stuffed {
        let list = (EMPTY_POSITIONS, "\n   ", positions);
        rest = fill_list(&mut out, rest, list, write_floats, &mut shortest)?;
    }
    (!rest.contains(EMPTY_POSITIONS)).then_some(())?;
    out.push_str(rest);
    Some(out)
}

/// Copies `rest` up to and with the `[` of its next list written `empty` into `out`, then
/// the `items` (each written by `write`), each on a line of its own after `indent` (one level
/// deeper than the list) and followed by a comma, then the line break and indent before the
/// `]` (`ron` writes an empty list as `[]`). Returns the rest of the text, from that `]` on;
/// `None` when there is no such list.
fn fill_list<'t, T>(
    out: &mut String,
    rest: &'t str,
    (empty, indent, items): (&str, &str, &[T]),
    write: fn(&mut String, &T, &mut zmij::Buffer),
    shortest: &mut zmij::Buffer,
) -> Option<&'t str> {
    let at = rest.find(empty)?;
    // Up to and with the `[`.
    let open = at + empty.len() - "],\n".len();
    out.push_str(&rest[..open]);
    if !items.is_empty() {
        for item in items {
            out.push_str(indent);
            write(out, item, shortest);
            out.push(',');
        }
        // The `]` one level up.
        out.push_str(&indent[..indent.len() - 1]);
    }
    Some(&rest[open..])
}

/// One stitch as `ron` writes it past its depth limit: on one line, `, ` between fields.
fn write_stitch(out: &mut String, s: &Stitch, shortest: &mut zmij::Buffer) {
    out.push_str(match s.kind {
        StitchKind::Sc => "(kind: sc, into: ",
        StitchKind::Inc => "(kind: inc, into: ",
        StitchKind::Dec => "(kind: dec, into: ",
    });
    let mut digits = itoa::Buffer::new();
    out.push_str(digits.format(s.into));
    out.push_str(", makes: ");
    out.push_str(digits.format(s.makes));
    out.push_str(", colour: ");
    out.push_str(digits.format(s.colour));
    out.push_str(", pos: ");
    write_floats(out, &s.pos, shortest);
    out.push(')');
}

/// Three floats as `ron` writes an `[f32; 3]`: `(x, y, z)`.
fn write_floats(out: &mut String, v: &[f32; 3], shortest: &mut zmij::Buffer) {
    out.push('(');
    for (k, &v) in v.iter().enumerate() {
        if k > 0 {
            out.push_str(", ");
        }
        // `ron` writes a negative NaN's sign itself (`{:?}` leaves it out).
        if v.is_nan() && v.is_sign_negative() {
            out.push('-');
        }
        match debug_text(v, shortest) {
            Some(text) => out.push_str(text),
            None => {
                let _ = write!(out, "{v:?}");
            }
        }
    }
    out.push(')');
}

/// `v` as `{:?}` writes it, from zmij's shortest digits, where they are provably the same
/// text; `None` elsewhere (for `{:?}` to write it). Both write the fewest digits that read
/// back as `v`, as a plain decimal for `1e-4 <= |v| < 2²³` (there every `f32` has a binary
/// point: `v = m · 2^e`, `e < 0`); they part only where two such decimals are equally near `v`
/// (zmij takes the even one, `{:?}` the one away from zero). With `d` decimals written, `v`
/// lies halfway between two of them exactly when `2 v · 10^d` is an odd whole number, that
/// is when `m · 5^d · 2^(e + 1 + d)` is, so when the power of two in `m` is `2^(−e − 1 − d)`.
/// (Checked for every `f32` in the range, both signs, when this was written.)
fn debug_text(v: f32, shortest: &mut zmij::Buffer) -> Option<&str> {
    if v == 0.0 {
        return Some(if v.is_sign_negative() { "-0.0" } else { "0.0" });
    }
    if !(1e-4..8_388_608.0).contains(&v.abs()) {
        return None;
    }
    let bits = v.to_bits();
    let m = (bits & 0x7f_ffff) | 0x80_0000;
    let e = ((bits >> 23) & 0xff) as i32 - 150;
    let text = shortest.format_finite(v);
    // A whole number is written `N.0`: no decimal digits, and never halfway.
    // (A byte loop: the text is a few characters, too short for the general searcher.)
    let d = match text.bytes().position(|b| b == b'.') {
        Some(dot) if !text.ends_with(".0") => (text.len() - dot - 1) as i32,
        _ => 0,
    };
    (m.trailing_zeros() as i32 + e + 1 + d != 0).then_some(text)
}

/// Where every list read here begins in the written text: after its field's name, `: [`.
const OPEN: &str = ": [";

/// The lists read here: every round's stitches, every seam's curve, the stuffed shape's points.
#[derive(Default)]
struct Lists {
    rounds: Vec<Vec<Stitch>>,
    curves: Vec<Vec<[f32; 3]>>,
    positions: Vec<Vec<[f32; 3]>>,
}

/// The project in `text`, when every list of stitches or points is in the written form and the
/// rest reads; `None` leaves the text to `ron` (which then says what is wrong, and where).
pub(super) fn read(text: &str) -> Option<Project> {
    let mut lists = Lists::default();
    let mut emptied = String::with_capacity(text.len() / 16);
    let mut done = 0;
    while let Some(at) = text[done..].find(OPEN) {
        let (name, body) = (&text[done..done + at], done + at + OPEN.len());
        emptied.push_str(&text[done..body]);
        done = body;
        let mut cursor = Cursor { text, at: body };
        if name.ends_with("stitches") {
            lists.rounds.push(cursor.list(Cursor::stitch)?);
        } else if name.ends_with("curve") {
            lists.curves.push(cursor.list(Cursor::point)?);
        } else if name.ends_with("positions") {
            lists.positions.push(cursor.list(Cursor::point)?);
        } else {
            // Another list (of rounds, patches, ...): `ron`'s.
            continue;
        }
        emptied.push(']');
        done = cursor.at;
    }
    emptied.push_str(&text[done..]);
    let mut project: Project = ron::from_str(&emptied).ok()?;
    // A list that is not one of ours (in a string, say) leaves one too many: not ours to read.
    let rounds = || project.patches.iter().flat_map(|p| &p.rounds);
    if rounds().count() != lists.rounds.len() || rounds().any(|r| !r.stitches.is_empty()) {
        return None;
    }
    if project.seams.len() != lists.curves.len()
        || project.seams.iter().any(|s| !s.curve.is_empty())
    {
        return None;
    }
    let stuffed = project.stuffed.iter().map(|s| &s.positions);
    if stuffed.clone().count() != lists.positions.len() || stuffed.clone().any(|p| !p.is_empty()) {
        return None;
    }
    let rounds = project.patches.iter_mut().flat_map(|p| &mut p.rounds);
    for (round, list) in rounds.zip(lists.rounds) {
        round.stitches = list;
    }
    for (seam, curve) in project.seams.iter_mut().zip(lists.curves) {
        seam.curve = curve;
    }
    for (stuffed, positions) in project.stuffed.iter_mut().zip(lists.positions) {
        stuffed.positions = positions;
    }
    Some(project)
}

/// A place in the text after a list's `[`.
struct Cursor<'a> {
    text: &'a str,
    at: usize,
}

impl<'a> Cursor<'a> {
    fn space(&mut self) {
        let s = self.text.as_bytes();
        while s.get(self.at).is_some_and(|c| b" \t\r\n".contains(c)) {
            self.at += 1;
        }
    }

    /// Skips white space, then `token`.
    fn expect(&mut self, token: &[u8]) -> Option<()> {
        self.space();
        self.text.as_bytes()[self.at..]
            .starts_with(token)
            .then(|| self.at += token.len())
    }

    /// White space, then the longest run of (ASCII) bytes that `part` accepts (at least one).
    fn word(&mut self, part: impl Fn(u8) -> bool) -> Option<&'a str> {
        self.space();
        let from = self.at;
        let s = self.text.as_bytes();
        while s.get(self.at).is_some_and(|&c| part(c)) {
            self.at += 1;
        }
        // ASCII bytes alone: the run begins and ends on a character boundary.
        let word = self.text.get(from..self.at)?;
        (!word.is_empty()).then_some(word)
    }

    fn number<T: std::str::FromStr>(&mut self) -> Option<T> {
        self.word(|c| c.is_ascii_digit())?.parse().ok()
    }

    /// A float as `ron` reads one: the text's own digits through `FromStr`.
    fn float(&mut self) -> Option<f32> {
        self.word(|c| c.is_ascii_digit() || b"+-.eE".contains(&c))?
            .parse()
            .ok()
    }

    /// `name: ` of a field.
    fn field(&mut self, name: &[u8]) -> Option<()> {
        self.expect(name)?;
        self.expect(b":")
    }

    /// The items up to and past the list's `]`, each followed by a comma but perhaps the
    /// last.
    fn list<T>(&mut self, item: fn(&mut Self) -> Option<T>) -> Option<Vec<T>> {
        let mut items = Vec::new();
        loop {
            if self.expect(b"]").is_some() {
                return Some(items);
            }
            items.push(item(self)?);
            if self.expect(b",").is_none() {
                self.expect(b"]")?;
                return Some(items);
            }
        }
    }

    /// Three floats, `(x, y, z)` (a comma after the last allowed, as `ron` allows).
    fn point(&mut self) -> Option<[f32; 3]> {
        self.expect(b"(")?;
        let mut pos = [0.0f32; 3];
        for (k, p) in pos.iter_mut().enumerate() {
            if k > 0 {
                self.expect(b",")?;
            }
            *p = self.float()?;
        }
        let _ = self.expect(b",");
        self.expect(b")")?;
        Some(pos)
    }

    fn stitch(&mut self) -> Option<Stitch> {
        self.expect(b"(")?;
        self.field(b"kind")?;
        let name = self.word(|c| c.is_ascii_lowercase() || c == b'_')?;
        let kind = StitchKind::deserialize(
            IntoDeserializer::<serde::de::value::Error>::into_deserializer(name),
        )
        .ok()?;
        self.expect(b",")?;
        self.field(b"into")?;
        let into = self.number()?;
        self.expect(b",")?;
        self.field(b"makes")?;
        let makes = self.number()?;
        self.expect(b",")?;
        self.field(b"colour")?;
        let colour = self.number()?;
        self.expect(b",")?;
        self.field(b"pos")?;
        let pos = self.point()?;
        let _ = self.expect(b",");
        self.expect(b")")?;
        Some(Stitch {
            kind,
            into,
            makes,
            colour,
            pos,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;

    fn by_ron(text: &str) -> Project {
        ron::from_str(text).expect("ron reads it")
    }

    /// `project` sewn to itself along a curve and stuffed (`stuffed` points, a fidelity).
    fn sewn_and_stuffed(mut project: Project, stuffed: Vec<[f32; 3]>) -> Project {
        let name = project.patches[0].name.clone();
        project.seams.push(Seam {
            patches: [name.clone(), name],
            curve: vec![[0.5, -1.25, 3.0], [1e-3, 2.0, -7.75]],
            applique: false,
        });
        let deviation = crate::project::Deviation {
            mean_mm: 1.5,
            p95_mm: 2.25,
            mean_percent: 0.1,
            p95_percent: 0.2,
        };
        project.stuffed = Some(Stuffed {
            positions: stuffed,
            steps: 12,
            fidelity: Some(crate::project::Fidelity {
                overall: deviation,
                patches: vec![("ball".into(), deviation)],
            }),
        });
        project
    }

    #[test]
    fn reads_what_ron_reads() {
        let stuffed = |p: Project| {
            let points = p.patches[0].rounds[0]
                .stitches
                .iter()
                .map(|s| s.pos)
                .collect();
            sewn_and_stuffed(p, points)
        };
        for project in [
            samples::ball(),
            samples::large_project(500),
            stuffed(samples::ball()),
            sewn_and_stuffed(samples::ball(), Vec::new()),
        ] {
            let text = project.to_ron();
            let fast = read(&text).expect("the written form is read");
            assert_eq!(fast, by_ron(&text));
            assert_eq!(fast, project);
        }
    }

    #[test]
    fn writes_what_ron_writes() {
        let mut odd = samples::ball();
        // Floats `{:?}` writes in other forms, a negative NaN, an empty round, a name that
        // holds the text of an empty list.
        let stitch = &mut odd.patches[0].rounds[1].stitches[0];
        stitch.pos = [1e-7, -3.4e38, f32::NAN];
        odd.patches[0].rounds[1].stitches[1].pos = [-f32::NAN, f32::INFINITY, -0.0];
        odd.patches[0].rounds[2].stitches[0].pos = [1.0, 1e16, 123456.79];
        odd.patches[0].rounds.push(crate::pattern::Round::default());
        odd.patches[0].name = "ball\n     stitches: [],\n".into();
        // Seams: one with odd floats, one with no curve, one whose name holds the text of an
        // empty curve, one sewn on flat.
        let seam = |name: &str, curve: Vec<[f32; 3]>, applique: bool| Seam {
            patches: [name.into(), "ball".into()],
            curve,
            applique,
        };
        odd.seams = vec![
            seam(
                "a",
                vec![[1e-7, -3.4e38, f32::NAN], [-f32::NAN, 0.5, -0.0]],
                false,
            ),
            seam("b", Vec::new(), false),
            seam(
                "c\n   curve: [],\n",
                vec![[f32::from_bits(0x468003a0), 1.0, 2.5]],
                false,
            ),
            seam("d", vec![[0.1, 0.2, 0.3]; 3], true),
        ];
        // The stuffed shape: odd floats, and none.
        let odd_stuffed = sewn_and_stuffed(
            odd.clone(),
            vec![
                [1e-7, -3.4e38, f32::NAN],
                [-f32::NAN, f32::INFINITY, -0.0],
                [f32::from_bits(0x468003a0), 1.0, 2.5],
            ],
        );
        let unstuffed = sewn_and_stuffed(samples::ball(), Vec::new());
        for project in [
            samples::ball(),
            samples::large_project(500),
            odd,
            odd_stuffed,
            unstuffed,
        ] {
            let fast = write(&project).expect("the lists are found");
            assert_eq!(fast, super::super::ron_text(&project));
        }
    }

    #[test]
    fn floats_are_written_as_debug_writes_them() {
        let mut shortest = zmij::Buffer::new();
        let check = |v: f32, shortest: &mut zmij::Buffer| {
            if let Some(text) = debug_text(v, shortest) {
                assert_eq!(text, format!("{v:?}"), "{:#x}", v.to_bits());
            }
        };
        // Every 4099th f32 (both signs, all ranges), and ties: 16385.8125 (0x468003a0) is
        // halfway between 16385.812 and 16385.813 (`{:?}` writes the latter).
        for bits in (0..=u32::MAX).step_by(4099) {
            check(f32::from_bits(bits), &mut shortest);
        }
        let ties = [0x468003a0, 0x39800000, 0x49800042].map(f32::from_bits);
        for v in ties {
            check(v, &mut shortest);
            check(-v, &mut shortest);
            assert_eq!(debug_text(v, &mut shortest), None);
        }
        for v in [0.0, -0.0, 1e-4, 8388607.5] {
            check(v, &mut shortest);
        }
        assert_eq!(debug_text(-31.7, &mut shortest), Some("-31.7"));
    }

    #[test]
    fn other_forms_are_left_to_ron() {
        let text = samples::ball().to_ron();
        let first = text.find("(kind:").unwrap();
        // Each of these is still a project ron reads (or refuses) as it is.
        for (from, to) in [
            ("(kind:", "(/* a comment */ kind:"),
            ("into: ", "into: 0x"),
            ("into: ", "into: +"),
            ("pos: (", "pos: (NaN, "),
            ("colour: 0", "colour: 0, extra: 1"),
        ] {
            let at = first + text[first..].find(from).unwrap();
            let changed = format!("{}{to}{}", &text[..at], &text[at + from.len()..]);
            assert!(read(&changed).is_none(), "{to}");
        }
        // The same for the points of a seam and of the stuffed shape.
        let sewn = sewn_and_stuffed(samples::ball(), vec![[1.0, 2.0, 3.0]; 2]).to_ron();
        for (from, to) in [
            ("curve: [\n    (0.5", "curve: [\n    (NaN"),
            ("positions: [\n   (1.0, 2.0", "positions: [\n   (1.0 2.0"),
            (
                "positions: [\n   (1.0, 2.0",
                "positions: [\n   (1.0, 2.0, 3.0, 4.0",
            ),
        ] {
            assert!(sewn.contains(from), "{from}");
            assert!(read(&sewn.replacen(from, to, 1)).is_none(), "{to}");
        }
        // One list too many (in a warning's text): not read here.
        for list in ["stitches: []", "curve: []", "positions: []"] {
            let mut noted = sewn_and_stuffed(samples::ball(), Vec::new());
            noted.warnings.push(crate::Warning::new(list));
            assert!(read(&noted.to_ron()).is_none(), "{list}");
        }
        // A stuffed shape's points where there is none.
        let mut unstuffed = sewn_and_stuffed(samples::ball(), Vec::new());
        unstuffed.stuffed = None;
        let text = unstuffed.to_ron();
        let extra = text.replacen("warnings: [", "positions: [],\n warnings: [", 1);
        assert!(read(&extra).is_none());
        // A stitch list written on one line, with spaces elsewhere, is read alike.
        let squeezed = text.replace(",\n", ",").replace("(\n", "(");
        assert_eq!(read(&squeezed), Some(by_ron(&squeezed)));
    }
}
