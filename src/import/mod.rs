//! `knit3d import`: a written amigurumi pattern, as people publish it, read into a project the
//! companion opens like a generated one.
//!
//! * [`parse`] reads the text: pieces by heading (`Arms (make 2)`), starts (magic ring or a
//!   chain), round labels and ranges, repeats, stitch words in US or UK terms, stated counts,
//!   colour changes, joins, and keeps every other line as a note for the follower.
//! * [`check`] is the technical editor: each round's stitches against its stated count and the
//!   round below, naming the line.
//! * [`layout`] gives the stitches a starting shape from the stitches alone, for the stuffed
//!   simulation.
//!
//! Entry point: [`import`]. [`read_pieces`] reads a pattern's rounds without building a project
//! (our own printed patterns read back exactly: the round-trip tests).

pub mod check;
pub mod layout;
pub mod parse;

use std::path::Path;

use glam::DVec3;

pub use check::ParsedRound;
pub use parse::TermsChoice;

use crate::error::{Error, Warning};
use crate::pattern::{PatchPattern, Round, Start, Stitch, StitchKind, Terms, check_workable};
use crate::project::{self, ModelInfo, Note, Project, Yarn};
use crate::settings::Settings;

/// Why a written pattern could not be imported. Every message names the line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ImportError {
    #[error("line {line}, {label}: cannot read {words:?}: {reason}")]
    Unreadable {
        line: usize,
        label: String,
        words: String,
        reason: String,
    },
    #[error("line {line}, {label}: the stitches make {made}, the pattern says ({stated})")]
    Count {
        line: usize,
        label: String,
        made: u32,
        stated: u32,
    },
    #[error(
        "line {line}, {label}: the stitches are worked into {consumes} stitches, but {below} {provides}"
    )]
    Below {
        line: usize,
        label: String,
        consumes: u32,
        provides: u32,
        below: String,
    },
    #[error("line {line}, {label}: {reason}")]
    Round {
        line: usize,
        label: String,
        reason: String,
    },
    #[error("line {line}: {message}")]
    Structure { line: usize, message: String },
    #[error("no rounds found (a pattern has lines like \"Rnd 1: 6 sc in magic ring (6)\")")]
    NoRounds,
    #[error("the pattern makes a project knit3d cannot keep: {0}")]
    Project(String),
}

/// The largest written pattern read (a long published pattern is some 50 kB).
pub const MAX_PATTERN_BYTES: u64 = 4 << 20;

/// How to read the pattern and at what gauge.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub terms: TermsChoice,
    /// Keep going past a round that cannot be read or does not add up (a warning and a
    /// stand-in round of the stated count).
    pub lenient: bool,
    pub stitch_width_mm: f64,
    pub row_height_mm: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            terms: TermsChoice::Auto,
            lenient: false,
            stitch_width_mm: 5.0,
            row_height_mm: 5.0,
        }
    }
}

/// An imported pattern.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    pub project: Project,
    /// The terms it was read in.
    pub terms: Terms,
    /// Rounds read (a range counts each round).
    pub rounds: usize,
}

/// A piece read back from a written pattern: the heading's names and every round, with
/// ranges expanded.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedPiece {
    /// The names in the heading, as written (`Left ear`, `right ear`).
    pub names: Vec<String>,
    pub copies: usize,
    pub rounds: Vec<ParsedRound>,
}

/// Reads and checks every piece's rounds.
pub fn read_pieces(text: &str, terms: Terms) -> Result<Vec<ParsedPiece>, ImportError> {
    let pattern = parse::parse_pattern(text, TermsChoice::Given(terms), false)?;
    pattern
        .pieces
        .iter()
        .map(|p| {
            Ok(ParsedPiece {
                names: p.names.clone(),
                copies: p.copies,
                rounds: check::check_piece(p, false, &mut Vec::new())?,
            })
        })
        .collect()
}

/// The toy's name from a pattern's title line: `Teddy — amigurumi crochet pattern` (our own
/// printed title) gives `Teddy`, `Bear head` stays; a line that reads as a sentence or an
/// instruction (`Make a magic ring.`), or holds control characters, is no title.
fn own_title(line: &str) -> Option<String> {
    let name = line
        .trim()
        .strip_suffix(crate::pattern::written::TITLE_SUFFIX.trim_start())
        .map_or(line.trim(), |s| s.trim_end_matches([' ', '—', '-']))
        .trim();
    let sentence = name.ends_with(['.', ':', ';', '!']);
    let ok = !name.is_empty()
        && !sentence
        && name.chars().count() <= 100
        && !name.chars().any(char::is_control);
    ok.then(|| name.to_string())
}

/// Imports a written pattern. `source` names it (the file, whose name is the project's title
/// when the pattern has no title line of its own).
pub fn import(text: &str, source: &str, options: &Options) -> Result<Imported, ImportError> {
    let pattern = parse::parse_pattern(text, options.terms, options.lenient)?;
    let mut warnings = Vec::new();
    let (w, h) = (options.stitch_width_mm, options.row_height_mm);
    let mut palette: Vec<Yarn> = Vec::new();
    let mut patches = Vec::new();
    let mut notes = Vec::new();
    let mut rounds_read = 0;
    let mut colour = None;
    for piece in &pattern.pieces {
        let rounds = check::check_piece(piece, options.lenient, &mut warnings)?;
        rounds_read += rounds.len();
        let start = match piece.start {
            parse::StartText::Chain { .. } => Start::Chain {
                base: check::start_loops(&piece.start).unwrap_or(0),
                path: Vec::new(),
            },
            parse::StartText::MagicRing => Start::MagicRing,
            parse::StartText::Unsaid => {
                warnings.push(format!(
                    "line {}: round 1 does not say what it is worked into; read as a magic ring",
                    piece.rounds.first().map_or(piece.line, |r| r.line)
                ));
                Start::MagicRing
            }
        };
        // The colour it starts in: its own, the one its round 1 opens with, or the last one.
        let opening = piece.colour.clone().or_else(|| {
            rounds
                .first()
                .and_then(|r| r.colour_changes.first())
                .filter(|(at, _)| *at == 0)
                .map(|(_, name)| name.clone())
        });
        if let Some(c) = &opening {
            colour = Some(yarn_index(&mut palette, c));
        }
        let mut current = colour.unwrap_or_else(|| yarn_index(&mut palette, "main colour"));
        let mut built = Vec::new();
        for (r, parsed) in rounds.iter().enumerate() {
            let mut stitches = Vec::with_capacity(parsed.stitches.len());
            for (i, &kind) in parsed.stitches.iter().enumerate() {
                for (_, name) in parsed.colour_changes.iter().filter(|(at, _)| *at == i) {
                    current = yarn_index(&mut palette, name);
                }
                stitches.push(Stitch {
                    kind,
                    into: if r == 0 && matches!(start, Start::MagicRing) {
                        0
                    } else {
                        kind.into()
                    },
                    makes: kind.makes(),
                    colour: current,
                    pos: [0.0; 3],
                });
            }
            built.push(Round { stitches });
        }
        colour = Some(current);
        let names = copy_names(piece);
        let joined = piece.rounds.iter().any(|r| r.joined);
        if patches.len() + names.len() > project::MAX_PATCHES {
            return Err(ImportError::Structure {
                line: piece.line,
                message: format!("more than {} pieces", project::MAX_PATCHES),
            });
        }
        for name in &names {
            let mut patch = PatchPattern {
                name: name.clone(),
                start: start.clone(),
                rounds: built.clone(),
            };
            if let Err(e) = check_workable(&patch) {
                return Err(ImportError::Structure {
                    line: piece.line,
                    message: format!("{}: {e}", display(name)),
                });
            }
            layout::lay_out(&mut patch, w, h);
            patches.push(patch);
            if joined {
                notes.push(Note {
                    patch: Some(name.clone()),
                    after_round: 0,
                    text: "The rounds are joined: at the end of each, sl st to the first stitch and ch 1 (the chain is not a stitch).".into(),
                });
            }
            for n in &piece.notes {
                notes.push(Note {
                    patch: Some(name.clone()),
                    after_round: n.after_round,
                    text: n.text.clone(),
                });
            }
        }
    }
    for n in &pattern.notes {
        notes.push(Note {
            patch: None,
            after_round: 0,
            text: n.text.clone(),
        });
    }
    place_side_by_side(&mut patches, w);
    let settings = Settings {
        stitch_width_mm: w,
        row_height_mm: h,
        ..Settings::default()
    };
    let project = Project {
        format: project::FORMAT.into(),
        version: project::VERSION,
        settings,
        model: ModelInfo {
            path: source.to_string(),
            sha256: sha256_hex(text.as_bytes()),
            vertices: 0,
            faces: 0,
            seams: None,
            title: pattern.title.as_deref().and_then(own_title),
        },
        model_unit_mm: 1.0,
        patches,
        seams: Vec::new(),
        palette,
        warnings: warnings.into_iter().map(Warning::new).collect(),
        timings: Vec::new(),
        stuffed: None,
        notes,
        face: Default::default(),
    };
    project.check().map_err(ImportError::Project)?;
    Ok(Imported {
        project,
        terms: pattern.terms,
        rounds: rounds_read,
    })
}

/// `knit3d import`: reads the pattern file, imports it, and stuffs it (from its stitches
/// alone). Returns the project and a report for the terminal: each piece's rounds, stitches
/// and stuffed size at the gauge, the warnings, and how long the stuffing took.
pub fn import_file(path: &Path, options: &Options) -> crate::Result<(Project, String)> {
    let text = crate::files::read_text(path, MAX_PATTERN_BYTES, "written pattern")?;
    let source = path.to_string_lossy();
    let imported =
        import(&text, &source, options).map_err(|e| Error::input(path, e.to_string()))?;
    let mut project = imported.project;
    let clock = std::time::Instant::now();
    let stuffed = crate::sim::stuff(&project, None);
    let seconds = clock.elapsed().as_secs_f64();
    project.timings.push(("simulation".into(), seconds));
    let mut report = format!(
        "read {} in {} terms: {} piece{}, {} rounds, {} stitches\n",
        path.display(),
        imported.terms.label(),
        project.patches.len(),
        if project.patches.len() == 1 { "" } else { "s" },
        imported.rounds,
        project.stitch_count()
    );
    let mut at = 0;
    for patch in &project.patches {
        let n = patch.stitch_count();
        let size = extent(&stuffed.positions[at..at + n]) / 10.0;
        at += n;
        report.push_str(&format!(
            "  {}: {} rounds, {} stitches, stuffed about {:.1} × {:.1} × {:.1} cm\n",
            display(&patch.name),
            patch.rounds.len(),
            n,
            size.x,
            size.y,
            size.z
        ));
    }
    report.push_str(&format!(
        "stuffed from the stitches alone at {:.1} × {:.1} mm a stitch in {:.0} ms ({} steps)\n",
        project.settings.stitch_width_mm,
        project.settings.row_height_mm,
        seconds * 1000.0,
        stuffed.steps
    ));
    if project.patches.len() > 1 {
        report.push_str(
            "the pieces are stuffed apart, side by side: knit3d does not read where the assembly sews them\n",
        );
    }
    for w in &project.warnings {
        report.push_str(&format!("warning: {w}\n"));
    }
    project.stuffed = Some(stuffed);
    Ok((project, report))
}

/// The size of the bounding box of `points`.
pub fn extent(points: &[[f32; 3]]) -> DVec3 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for p in points {
        let p = DVec3::from(p.map(f64::from));
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if points.is_empty() {
        DVec3::ZERO
    } else {
        hi - lo
    }
}

/// `Left ear` → `left_ear` (the inverse of [`crate::export::written::display_name`]).
fn patch_name(display: &str) -> String {
    display
        .trim()
        .to_lowercase()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join("_")
}

fn display(name: &str) -> String {
    name.replace('_', " ")
}

/// One patch name per copy: the heading's names when it gives one per copy, else the name
/// numbered (`arms_1`, `arms_2`).
fn copy_names(piece: &parse::PieceText) -> Vec<String> {
    if piece.names.len() == piece.copies {
        return piece.names.iter().map(|n| patch_name(n)).collect();
    }
    let base = patch_name(&piece.names.join(" "));
    if piece.copies <= 1 {
        return vec![base];
    }
    (1..=piece.copies).map(|i| format!("{base}_{i}")).collect()
}

/// The palette index of a yarn named `name`, added if new (its colour from the name's last
/// word that is a colour, else a neutral grey).
fn yarn_index(palette: &mut Vec<Yarn>, name: &str) -> u16 {
    if let Some(i) = palette.iter().position(|y| y.name == name) {
        return i as u16;
    }
    let rgb = crate::colour::parse_colour(name)
        .or_else(|| {
            name.split_whitespace()
                .rev()
                .find_map(crate::colour::parse_colour)
        })
        .unwrap_or(if name == "main colour" {
            [245, 235, 215]
        } else {
            [190, 190, 190]
        });
    palette.push(Yarn {
        name: name.to_string(),
        rgb,
    });
    (palette.len() - 1) as u16
}

/// Pieces in a row along x, a few stitches apart, none touching another (so none is sewn).
fn place_side_by_side(patches: &mut [PatchPattern], w: f64) {
    let mut x = 0.0;
    for patch in patches.iter_mut() {
        let (lo, hi) = bounds(patch);
        layout::shift(patch, DVec3::new(x - lo.x, 0.0, 0.0));
        x += hi.x - lo.x + 4.0 * w;
    }
}

fn bounds(patch: &PatchPattern) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for s in patch.rounds.iter().flat_map(|r| &r.stitches) {
        let p = DVec3::from(s.pos.map(f64::from));
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if let Start::Chain { path, .. } = &patch.start {
        for q in path {
            let p = DVec3::from(q.map(f64::from));
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if lo.x > hi.x {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    (lo, hi)
}

fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The stitch kinds of a patch, round by round (for comparing an import with a project).
pub fn kinds(patch: &PatchPattern) -> Vec<Vec<StitchKind>> {
    patch
        .rounds
        .iter()
        .map(|r| r.stitches.iter().map(|s| s.kind).collect())
        .collect()
}

/// Reads one round's words (after its label) on their own, without the rounds around it: an
/// `around` is filled to the stated count.
pub fn read_round(text: &str, terms: Terms) -> Result<ParsedRound, String> {
    let body = parse::parse_round_body(text, terms, false)?;
    let mut round = ParsedRound {
        magic_ring: body.magic_ring,
        count: body.count,
        ..ParsedRound::default()
    };
    check::expand(&body.parts, None, body.count, false, &mut round)?;
    Ok(round)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::written::{fold, round_instructions, round_instructions_coloured};
    use StitchKind::{Dec, Inc, Sc};

    use crate::pattern::written::tests::{rep, round, seq};

    #[test]
    fn folding_never_reorders_and_round_trips() {
        let cases: Vec<Vec<StitchKind>> = vec![
            seq(&[(Inc, 1), (Sc, 5)]),
            seq(&[
                (Sc, 2),
                (Dec, 1),
                (Sc, 2),
                (Dec, 1),
                (Sc, 7),
                (Inc, 2),
                (Sc, 1),
            ]),
            rep(&[(Sc, 4), (Inc, 1), (Sc, 3), (Inc, 1)], 4),
            seq(&[(Dec, 3)]),
            seq(&[(Sc, 1)]),
        ];
        for kinds in cases {
            for terms in [Terms::Us, Terms::Uk] {
                let r = round(&kinds, false);
                let text = round_instructions(&r, terms);
                let parsed = read_round(&text, terms).unwrap();
                assert_eq!(parsed.stitches, kinds, "{text}");
                assert_eq!(parsed.count, Some(r.count()));
                let mut expanded = Vec::new();
                for item in fold(&kinds) {
                    item.expand(&mut expanded);
                }
                assert_eq!(expanded, kinds);
            }
        }
    }

    #[test]
    fn colour_changes_are_written_where_they_happen() {
        let mut r = round(&rep(&[(Sc, 2), (Inc, 1)], 4), false);
        for s in &mut r.stitches[6..] {
            s.colour = 1;
        }
        let names = vec!["cream".to_string(), "brown".to_string()];
        let text = round_instructions_coloured(&r, Terms::Us, &names, Some(0));
        assert_eq!(text, "[sc 2, inc] x2, change to brown, [sc 2, inc] x2 (16)");
        let parsed = read_round(&text, Terms::Us).unwrap();
        assert_eq!(parsed.colour_changes, vec![(6, "brown".to_string())]);
        assert_eq!(parsed.stitches.len(), 12);
        // The previous round ended in brown: the round opens with the change back.
        let text = round_instructions_coloured(&round(&[Sc; 8], false), Terms::Us, &names, Some(1));
        assert_eq!(text, "change to cream, sc in each st around (8)");
        assert_eq!(read_round(&text, Terms::Us).unwrap().stitches.len(), 8);
    }

    #[test]
    fn us_words_are_not_uk_words() {
        assert!(read_round("sc 3 (3)", Terms::Uk).is_err());
        assert!(read_round("[sc, inc x6 (18)", Terms::Us).is_err());
        assert!(read_round("hdc 3 (3)", Terms::Us).is_err());
        assert_eq!(
            read_round("6 dc in magic ring (6)", Terms::Uk).unwrap(),
            ParsedRound {
                stitches: vec![Sc; 6],
                colour_changes: vec![],
                magic_ring: true,
                count: Some(6)
            }
        );
    }

    proptest::proptest! {
        #[test]
        fn any_round_reads_back_to_its_stitches(
            codes in proptest::collection::vec(0u8..3, 1..150),
            uk in proptest::bool::ANY,
        ) {
            let kinds: Vec<StitchKind> = codes.iter().map(|c| [Sc, Inc, Dec][*c as usize]).collect();
            let terms = if uk { Terms::Uk } else { Terms::Us };
            let r = round(&kinds, false);
            let text = round_instructions(&r, terms);
            let parsed = read_round(&text, terms).unwrap();
            proptest::prop_assert_eq!(parsed.stitches, kinds);
            proptest::prop_assert_eq!(parsed.count, Some(r.count()));
        }
    }

    #[test]
    fn a_long_round_folds() {
        let kinds = rep(&[(Sc, 9), (Inc, 1), (Sc, 10), (Dec, 1)], 20);
        let text = round_instructions(&round(&kinds, false), Terms::Us);
        assert_eq!(text, "[sc 9, inc, sc 10, sc2tog] x20 (440)");
    }
}
