//! The written pattern `knit3d print` shows: a whole amigurumi pattern in the conventions of
//! published ones — title, finished size, materials, gauge, abbreviations, every piece round by
//! round, where to stuff and close, and how the pieces go together — as plain text or Markdown.
//!
//! Entry point: [`written_pattern`]. [`crate::import::read_pieces`] reads the rounds back (the
//! round-trip test uses it to check that the text is exactly the project's stitches).

use std::fmt::Write;

use crate::pattern::written::{Terms, colour_name, round_instructions_coloured};
use crate::pattern::{PatchPattern, Start, StitchKind};
use crate::project::Project;

use super::finishing::FaceStepKind;
pub use super::place::{SeamSpan, display_name, seam_span};

/// Plain text or Markdown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TextFormat {
    #[default]
    Text,
    Markdown,
}

/// What a chain-started round 1 says before its stitches.
pub const CHAIN_ROUND_PREFIX: &str =
    "starting in the 2nd ch from the hook, work along the chain and back along its other side:";

/// One line `Rnd a–b: text` of a piece.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RoundLine {
    /// 1-based, inclusive.
    pub first: usize,
    pub last: usize,
    pub text: String,
}

/// The rounds of a pattern as written lines: each round with its colour changes, identical
/// consecutive rounds merged into one line.
pub fn round_lines(pattern: &PatchPattern, terms: Terms, names: &[String]) -> Vec<RoundLine> {
    let mut lines: Vec<RoundLine> = Vec::new();
    let mut current: Option<u16> = None;
    for (r, round) in pattern.rounds.iter().enumerate() {
        let mut text = round_instructions_coloured(round, terms, names, current);
        if r == 0 && matches!(pattern.start, Start::Chain { .. }) {
            text = format!("{CHAIN_ROUND_PREFIX} {text}");
        }
        if let Some(last) = round.stitches.last() {
            current = Some(last.colour);
        }
        match lines.last_mut() {
            Some(line) if line.text == text && r > 0 => line.last = r + 1,
            _ => lines.push(RoundLine {
                first: r + 1,
                last: r + 1,
                text,
            }),
        }
    }
    lines
}

impl RoundLine {
    pub fn label(&self) -> String {
        if self.first == self.last {
            format!("Rnd {}", self.first)
        } else {
            format!("Rnd {}–{}", self.first, self.last)
        }
    }
}

/// Standard hook sizes in millimetres.
const HOOKS_MM: [f64; 16] = [
    2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 8.0, 10.0,
];

/// A hook for a gauge: amigurumi sc is ~5 mm wide with a 3–3.5 mm hook (DESIGN.md §1), so
/// about 0.65 × the stitch width, rounded to a standard size.
pub fn hook_mm(stitch_width_mm: f64) -> f64 {
    let want = 0.65 * stitch_width_mm;
    HOOKS_MM
        .iter()
        .copied()
        .min_by(|a, b| (a - want).abs().total_cmp(&(b - want).abs()))
        .unwrap_or(3.25)
}

/// The yarn weight that gives a stitch this wide at amigurumi tension.
pub fn yarn_weight(stitch_width_mm: f64) -> &'static str {
    match stitch_width_mm {
        w if w < 3.5 => "fingering / sport weight",
        w if w < 4.5 => "sport / DK weight",
        w if w < 5.5 => "DK / light worsted weight",
        w if w < 7.0 => "worsted / aran weight",
        w if w < 9.0 => "bulky weight",
        _ => "super bulky weight",
    }
}

/// Whether two starts are worked the same: both magic rings, or chains of as many loops
/// (where the chain lies, mirrored for a twin, does not change the instructions).
fn same_start(a: &Start, b: &Start) -> bool {
    match (a, b) {
        (Start::MagicRing, Start::MagicRing) => true,
        (Start::Chain { base: x, .. }, Start::Chain { base: y, .. }) => x == y,
        _ => false,
    }
}

/// Pieces with the same written rounds are worked the same way: "make 2".
struct Piece<'a> {
    patterns: Vec<&'a PatchPattern>,
    /// Their indices in the project's patches.
    indices: Vec<usize>,
    /// The first pattern's written rounds, written when first asked for: grouping only needs
    /// them for pieces of the same shape (the follower groups a 58k-stitch toy's pieces
    /// without writing its every round).
    lines: std::cell::OnceCell<Vec<RoundLine>>,
    terms: Terms,
    names: &'a [String],
}

impl Piece<'_> {
    fn lines(&self) -> &[RoundLine] {
        self.lines
            .get_or_init(|| round_lines(self.patterns[0], self.terms, self.names))
    }
}

fn pieces<'a>(project: &'a Project, terms: Terms, names: &'a [String]) -> Vec<Piece<'a>> {
    let mut out: Vec<Piece<'a>> = Vec::new();
    // Rounds of as many stitches each: patterns whose written rounds are the same have them.
    let shape = |p: &PatchPattern| {
        p.rounds
            .iter()
            .map(|r| r.stitches.len())
            .collect::<Vec<_>>()
    };
    // The same stitches in the same colours (a twin's): the same written rounds, unwritten.
    let worked_alike = |a: &PatchPattern, b: &PatchPattern| {
        let stitches = |p: &PatchPattern| {
            p.rounds
                .iter()
                .flat_map(|r| {
                    r.stitches
                        .iter()
                        .map(|s| (s.kind, s.into, s.makes, s.colour))
                })
                .collect::<Vec<_>>()
        };
        stitches(a) == stitches(b)
    };
    for (i, p) in project.patches.iter().enumerate() {
        let new = Piece {
            patterns: vec![p],
            indices: vec![i],
            lines: std::cell::OnceCell::new(),
            terms,
            names,
        };
        let first_colour = first_colour(p);
        // A piece with a face (eyes, embroidery) is worked on its own.
        let has_face = |p: &PatchPattern| {
            let face = &project.face;
            face.eyes.iter().any(|e| e.patch == p.name)
                || face.embroidery.iter().any(|e| e.patch == p.name)
        };
        match out.iter_mut().find(|piece| {
            !has_face(p)
                && !has_face(piece.patterns[0])
                && first_colour == first_colour_of(piece)
                && same_start(&piece.patterns[0].start, &p.start)
                && shape(piece.patterns[0]) == shape(p)
                && (worked_alike(piece.patterns[0], p) || piece.lines() == new.lines())
        }) {
            Some(piece) => {
                piece.patterns.push(p);
                piece.indices.push(i);
            }
            None => out.push(new),
        }
    }
    out
}

/// The patches worked alike, as the written pattern groups them under one heading
/// ("Left arm, right arm (make 2)"): indices into the project's patches, in order.
pub fn piece_groups(project: &Project) -> Vec<Vec<usize>> {
    let names: Vec<String> = project.palette.iter().map(|y| y.name.clone()).collect();
    pieces(project, Terms::Us, &names)
        .into_iter()
        .map(|p| p.indices)
        .collect()
}

fn first_colour(p: &PatchPattern) -> Option<u16> {
    p.rounds
        .iter()
        .flat_map(|r| r.stitches.first())
        .map(|s| s.colour)
        .next()
}

fn first_colour_of(piece: &Piece) -> Option<u16> {
    first_colour(piece.patterns[0])
}

/// The heading of a piece: `Head (make 1)`; for twins and copies, what they have in common,
/// then their names: `Ears (make 2: left ear, right ear)`. `all`: every piece's name in the
/// project (copies numbered from one name are headed by that name alone only when they are
/// all the pieces of that name: `Wings (make 2)`, but `Body appliqués (make 2: body appliqué
/// 1, body appliqué 2)` when other body appliqués are worked differently).
fn piece_heading(patterns: &[&PatchPattern], all: &[&str]) -> String {
    let names: Vec<String> = patterns.iter().map(|p| display_name(&p.name)).collect();
    if names.len() == 1 {
        return format!("{} (make 1)", names[0]);
    }
    let lower: Vec<String> = names.iter().map(|n| n.to_lowercase()).collect();
    // Copies numbered from one name (`wings 1`, `wings 2`, as an imported "Wings (make 2)"
    // is kept): the name once, as the pattern wrote it.
    let base = |n: &str| {
        n.rsplit_once(' ')
            .filter(|(_, k)| k.parse::<usize>().is_ok())
            .map(|(b, _)| b.to_string())
    };
    if let Some(first) = base(&names[0])
        && names
            .iter()
            .all(|n| base(n).as_deref() == Some(first.as_str()))
        && all
            .iter()
            .filter(|n| base(&display_name(n)).as_deref() == Some(first.as_str()))
            .count()
            == names.len()
    {
        return format!("{first} (make {})", names.len());
    }
    let words: Vec<Vec<&str>> = lower
        .iter()
        .map(|n| n.split_whitespace().collect())
        .collect();
    // The words every name has in the same place, when all have as many words.
    let common: Vec<&str> = if words.iter().all(|w| w.len() == words[0].len()) {
        (0..words[0].len())
            .filter(|&k| words.iter().all(|w| w[k] == words[0][k]))
            .map(|k| words[0][k])
            .collect()
    } else {
        Vec::new()
    };
    if common.is_empty() {
        let mut list = names.clone();
        for n in list.iter_mut().skip(1) {
            *n = n.to_lowercase();
        }
        return format!("{} (make {})", list.join(", "), names.len());
    }
    let mut group = common.join(" ");
    if !group.ends_with('s') {
        group.push('s');
    }
    let mut first = group.chars();
    let group: String = first
        .next()
        .map(|c| c.to_uppercase().chain(first).collect())
        .unwrap_or_default();
    format!("{group} (make {}: {})", names.len(), lower.join(", "))
}

/// A small writer that knows the two formats.
struct Doc {
    format: TextFormat,
    out: String,
}

impl Doc {
    fn title(&mut self, text: &str) {
        match self.format {
            TextFormat::Text => {
                let _ = writeln!(self.out, "{}\n{}\n", text, "=".repeat(text.chars().count()));
            }
            TextFormat::Markdown => {
                let _ = writeln!(self.out, "# {text}\n");
            }
        }
    }

    fn heading(&mut self, text: &str) {
        match self.format {
            TextFormat::Text => {
                let _ = writeln!(self.out, "{}\n{}\n", text, "-".repeat(text.chars().count()));
            }
            TextFormat::Markdown => {
                let _ = writeln!(self.out, "## {text}\n");
            }
        }
    }

    fn para(&mut self, text: &str) {
        let _ = writeln!(self.out, "{text}\n");
    }

    fn bullets(&mut self, items: &[String]) {
        for item in items {
            let _ = writeln!(self.out, "- {item}");
        }
        self.out.push('\n');
    }

    /// A line of the piece's instructions (a round, or a step such as stuffing).
    fn step(&mut self, label: Option<&str>, text: &str) {
        match (self.format, label) {
            (TextFormat::Text, Some(l)) => {
                let _ = writeln!(self.out, "{l}: {text}");
            }
            (TextFormat::Text, None) => {
                let _ = writeln!(self.out, "{text}");
            }
            (TextFormat::Markdown, Some(l)) => {
                let _ = writeln!(self.out, "- **{l}:** {text}");
            }
            (TextFormat::Markdown, None) => {
                let _ = writeln!(self.out, "- *{text}*");
            }
        }
    }

    fn end_steps(&mut self) {
        self.out.push('\n');
    }
}

/// The whole written pattern of a project.
///
/// Input: the project, US or UK terms, text or Markdown. Output: the pattern, ready to print.
/// The steps, in the order they are printed: title and introduction, materials, gauge,
/// abbreviations, notes on working, each piece's rounds with its stuffing and closing, the
/// assembly, and the generator's warnings.
pub fn written_pattern(project: &Project, terms: Terms, format: TextFormat) -> String {
    let mut doc = Doc {
        format,
        out: String::new(),
    };
    let names: Vec<String> = project.palette.iter().map(|y| y.name.clone()).collect();
    let estimate = crate::yarn::estimate(project);
    let ctx = Context {
        project,
        terms,
        names: &names,
        estimate: &estimate,
        w: project.settings.stitch_width_mm,
        h: project.settings.row_height_mm,
        sc: terms.name(StitchKind::Sc),
    };
    title_and_intro(&mut doc, &ctx);
    materials(&mut doc, &ctx);
    gauge(&mut doc, &ctx);
    abbreviations(&mut doc, &ctx);
    working_notes(&mut doc, &ctx);
    for piece in pieces(project, terms, &names) {
        piece_section(&mut doc, &ctx, &piece);
    }
    assembly(&mut doc, &ctx);
    generator_notes(&mut doc, project);
    let mut out = doc.out;
    while out.ends_with("\n\n") {
        out.pop();
    }
    out
}

/// What every step of the written pattern reads.
struct Context<'a> {
    project: &'a Project,
    terms: Terms,
    /// The yarn names, by palette index.
    names: &'a [String],
    estimate: &'a crate::yarn::YarnEstimate,
    /// Stitch width and row height, mm.
    w: f64,
    h: f64,
    /// The name of a single crochet in these terms.
    sc: &'static str,
}

/// Step 1: the title (the toy's own, else from the model's file name) and a paragraph of size,
/// pieces and time.
fn title_and_intro(doc: &mut Doc, ctx: &Context) {
    let project = ctx.project;
    let sc = ctx.sc;
    let name = project.model.title.clone().unwrap_or_else(|| {
        let stem = std::path::Path::new(&project.model.path)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "toy".into());
        display_name(&stem)
    });
    doc.title(&format!("{name}{}", crate::pattern::written::TITLE_SUFFIX));

    // Finished size: the bounding box of the stitches (they lie on the model's surface).
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for s in project
        .patches
        .iter()
        .flat_map(|p| &p.rounds)
        .flat_map(|r| &r.stitches)
    {
        for k in 0..3 {
            lo[k] = lo[k].min(s.pos[k]);
            hi[k] = hi[k].max(s.pos[k]);
        }
    }
    let total_stitches = project.stitch_count();
    let mut intro = Vec::new();
    if project.is_imported() {
        intro.extend(largest_piece(project));
    } else if total_stitches > 0 {
        let ext: Vec<f32> = (0..3).map(|k| (hi[k] - lo[k]) / 10.0).collect();
        let longest = ext.iter().copied().fold(0.0, f32::max);
        intro.push(format!(
            "Finished size: about {longest:.0} cm at its longest ({:.1} × {:.1} × {:.1} cm), stuffed to the shape of the model.",
            ext[0], ext[1], ext[2]
        ));
    }
    intro.push(format!(
        "Made of {} piece{} worked in continuous rounds of {sc}, {} stitches in all.",
        project.patches.len(),
        if project.patches.len() == 1 { "" } else { "s" },
        total_stitches
    ));
    let estimate = ctx.estimate;
    if estimate.totals.minutes > 0.0 {
        let t = &estimate.time;
        intro.push(format!(
            "About {:.0} m of yarn (the sum of the colours below) and about {} of work: {} of crochet at {:.0} stitches a minute with {} colour change{}, and {} to fasten off, stuff and sew together (see Time below).",
            estimate.totals.yarn_m,
            crate::format::duration(t.total),
            crate::format::duration(t.crochet),
            project.settings.yarn.stitches_per_minute,
            estimate.totals.colour_changes,
            if estimate.totals.colour_changes == 1 { "" } else { "s" },
            crate::format::duration(t.finishing),
        ));
    }
    intro.push(format!("Written in {} crochet terms.", ctx.terms.label()));
    doc.para(&intro.join(" "));
}

/// The size of an imported pattern's largest piece, stuffed (its pieces lie apart: the size
/// of the whole toy is not known).
fn largest_piece(project: &Project) -> Option<String> {
    let mut at = 0;
    let mut best: Option<(&str, [f32; 3])> = None;
    for p in &project.patches {
        let n = p.stitch_count();
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        let stuffed = project
            .stuffed
            .as_ref()
            .and_then(|s| s.positions.get(at..at + n));
        let points: Vec<[f32; 3]> = match stuffed {
            Some(points) => points.to_vec(),
            None => p
                .rounds
                .iter()
                .flat_map(|r| &r.stitches)
                .map(|s| s.pos)
                .collect(),
        };
        at += n;
        for q in &points {
            for k in 0..3 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        let ext = [0, 1, 2].map(|k| ((hi[k] - lo[k]) / 10.0).max(0.0));
        let longest = |e: &[f32; 3]| e.iter().copied().fold(0.0, f32::max);
        if best.is_none_or(|(_, b)| longest(&ext) > longest(&b)) {
            best = Some((&p.name, ext));
        }
    }
    let (name, ext) = best?;
    let longest = ext.iter().copied().fold(0.0, f32::max);
    Some(format!(
        "Finished size: the largest piece, the {}, is about {longest:.0} cm at its longest ({:.1} × {:.1} × {:.1} cm){} at the gauge below; the pieces are measured apart, before they are sewn together.",
        display_name(name).to_lowercase(),
        ext[0],
        ext[1],
        ext[2],
        if project.stuffed.is_some() {
            " stuffed"
        } else {
            ""
        }
    ))
}

/// Step 2: the materials: each yarn with its length, the hook, stuffing and notions.
fn materials(doc: &mut Doc, ctx: &Context) {
    let project = ctx.project;
    let w = ctx.w;
    doc.heading("Materials");
    let mut materials = Vec::new();
    for (i, yarn) in project.palette.iter().enumerate() {
        let hex = format!("#{:02X}{:02X}{:02X}", yarn.rgb[0], yarn.rgb[1], yarn.rgb[2]);
        let length = match ctx.estimate.colours.get(i) {
            Some(c) => format!(
                "about {:.0} m ({} skein{} of {:.0} m)",
                c.length_m,
                c.skeins,
                if c.skeins == 1 { "" } else { "s" },
                project.settings.yarn.skein_m
            ),
            None => "not used".to_string(),
        };
        materials.push(format!(
            "Yarn, {}, in {} ({hex}): {length}",
            yarn_weight(w),
            yarn.name
        ));
    }
    materials.push(format!(
        "Crochet hook: {:.2} mm or the size that gives the gauge below (amigurumi is worked tighter than the yarn label suggests)",
        hook_mm(w)
    ).replace(".00 mm", " mm"));
    if project.palette.len() > 1 {
        materials.push(format!(
            "Yarn in all: about {:.0} m (the lengths above added up; each is rounded up to the metre)",
            ctx.estimate.totals.yarn_m
        ));
    }
    materials.extend(face_materials(project));
    materials.push("Polyester fibrefill stuffing".into());
    materials.push("Stitch marker, tapestry needle, scissors".into());
    doc.bullets(&materials);
}

/// The face's materials: safety eyes by size, and the yarn for each embroidery colour.
fn face_materials(project: &Project) -> Vec<String> {
    let face = &project.face;
    let mut out = Vec::new();
    let mut sizes: Vec<u32> = face.eyes.iter().map(|e| e.size_mm).collect();
    sizes.sort_unstable();
    sizes.dedup();
    for size in sizes {
        let n = face.eyes.iter().filter(|e| e.size_mm == size).count();
        let count = match n {
            2 => "1 pair".to_string(),
            n if n % 2 == 0 => format!("{} pairs", n / 2),
            1 => "1".to_string(),
            n => format!("{n}"),
        };
        out.push(format!(
            "Safety eyes, {size} mm, black, with their washers: {count} (or black yarn to embroider them: see the notes)"
        ));
    }
    let mut yarns: Vec<&str> = Vec::new();
    for e in &face.embroidery {
        if !yarns.contains(&e.yarn.as_str()) {
            yarns.push(&e.yarn);
        }
    }
    for yarn in yarns {
        let what: Vec<&str> = face
            .embroidery
            .iter()
            .filter(|e| e.yarn == yarn)
            .map(|e| e.what.as_str())
            .fold(Vec::new(), |mut v, w| {
                if !v.contains(&w) {
                    v.push(w);
                }
                v
            });
        out.push(format!(
            "A scrap (about 1 m) of {yarn} yarn or embroidery floss, for the {}",
            what.join(" and ")
        ));
    }
    out
}

/// Step 3: the gauge.
fn gauge(doc: &mut Doc, ctx: &Context) {
    let (w, h, sc) = (ctx.w, ctx.h, ctx.sc);
    doc.heading("Gauge");
    doc.para(&format!(
        "Each {sc} is {w:.1} mm wide and each round {h:.1} mm tall: {:.0} {sc} × {:.0} rounds = 5 cm × 5 cm, worked in the round. Check your gauge on a flat circle before you start; use a smaller hook if your stitches are bigger, a larger one if they are smaller. The finished size follows the gauge.",
        50.0 / w,
        50.0 / h
    ));
}

/// Step 4: the abbreviations, only those the pattern uses.
fn abbreviations(doc: &mut Doc, ctx: &Context) {
    let (project, terms) = (ctx.project, ctx.terms);
    doc.heading(&format!("Abbreviations ({} terms)", terms.label()));
    let used = |k: StitchKind| {
        project
            .patches
            .iter()
            .flat_map(|p| &p.rounds)
            .flat_map(|r| &r.stitches)
            .any(|s| s.kind == k)
    };
    let mut abbrev = Vec::new();
    let any_chain = project
        .patches
        .iter()
        .any(|p| matches!(p.start, Start::Chain { .. }));
    let any_ring = project
        .patches
        .iter()
        .any(|p| matches!(p.start, Start::MagicRing));
    abbrev.push("Rnd: round".to_string());
    if any_ring {
        abbrev.push("magic ring: an adjustable loop, pulled closed after the first round".into());
    }
    if any_chain {
        abbrev.push("ch: chain".into());
    }
    for k in [StitchKind::Sc, StitchKind::Inc, StitchKind::Dec] {
        if used(k) {
            abbrev.push(format!("{}: {}", terms.name(k), terms.meaning(k)));
        }
    }
    abbrev.push("st(s): stitch(es)".into());
    abbrev.push("[ ] xN: work the stitches in brackets N times in all".into());
    abbrev.push("(N): the number of stitches at the end of the round".into());
    doc.bullets(&abbrev);
}

/// Step 5: how to work: spiral rounds, the marker, colour changes.
fn working_notes(doc: &mut Doc, ctx: &Context) {
    let sc = ctx.sc;
    doc.heading("Notes");
    let mut notes = vec![
        "Work in continuous rounds (a spiral): do not join at the end of a round and do not turn. Mark the first stitch of every round with the stitch marker and move it up as you go.".into(),
        format!("Every round starts where the one below started; \"{sc} 3\" means one {sc} in each of the next 3 stitches."),
        super::finishing::COLOUR_CHANGE.into(),
    ];
    notes.extend(colour_notes(ctx));
    if !ctx.project.face.eyes.is_empty() {
        notes.push(super::finishing::SAFETY_EYES_NOTE.into());
    }
    doc.bullets(&notes);
    time_notes(doc, ctx);
}

/// The colour work: how many changes each piece has, and how to work changes inside a round.
fn colour_notes(ctx: &Context) -> Vec<String> {
    let e = ctx.estimate;
    if e.totals.colour_changes == 0 {
        return Vec::new();
    }
    let mut items = Vec::new();
    let per_piece: Vec<String> = e
        .patches
        .iter()
        .filter(|p| p.colour_changes > 0)
        .map(|p| {
            format!(
                "{} {}",
                display_name(&p.name).to_lowercase(),
                p.colour_changes
            )
        })
        .collect();
    items.push(format!(
        "Colour changes: {} in all ({}); every other piece is one colour.",
        e.totals.colour_changes,
        per_piece.join(", ")
    ));
    let inside_rounds = ctx
        .project
        .patches
        .iter()
        .flat_map(crate::colour::changes)
        .any(|c| c.stitch > 1);
    if inside_rounds {
        items.push("Changes inside a round are tapestry crochet: carry the colour not in use along the top of the round below and work over it, so it hides inside the stitches (inside the toy); do not cut it between areas of the same round. Changes at the start of a round (\"change to grey at the start of Rnd 5\") are made in the last stitch of the round before.".into());
    }
    items
}

/// The time estimate and what it assumes.
fn time_notes(doc: &mut Doc, ctx: &Context) {
    use crate::format::duration;
    let e = ctx.estimate;
    if e.totals.minutes <= 0.0 {
        return;
    }
    let (t, y) = (&e.time, &ctx.project.settings.yarn);
    doc.heading("Time");
    doc.bullets(&[
        format!(
            "Crochet: {} — {} for the stitches at {:.0} a minute (an inc counts as two), {} for {} colour changes at {} min each.",
            duration(t.crochet),
            duration(t.stitches),
            y.stitches_per_minute,
            duration(t.colour_changes),
            e.totals.colour_changes,
            y.minutes_per_colour_change
        ),
        format!(
            "Finishing: {} — {} to fasten off {} pieces and weave in their ends ({} min each), {} to stuff ({} min per 100 stitches), {} to sew {:.0} cm of seams ({} min per cm).",
            duration(t.finishing),
            duration(t.fasten_off),
            ctx.project.patches.len(),
            y.minutes_per_piece,
            duration(t.stuffing),
            y.stuffing_minutes_per_100_stitches,
            duration(t.sewing),
            t.seam_cm.abs(),
            y.sewing_minutes_per_cm
        ),
        format!(
            "In all: about {}. Your own pace is what counts: `knit3d generate` takes --stitches-per-minute, --minutes-per-colour-change, --minutes-per-piece, --stuffing-minutes-per-100-stitches and --sewing-minutes-per-cm.",
            duration(t.total)
        ),
    ]);
}

/// Step 6, for each piece: its heading, how to start, its rounds with what to do between them
/// (where to start stuffing, or the written pattern's own lines), and how to finish it.
fn piece_section(doc: &mut Doc, ctx: &Context, piece: &Piece) {
    let p = piece.patterns[0];
    let all: Vec<&str> = ctx
        .project
        .patches
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    doc.heading(&piece_heading(&piece.patterns, &all));
    piece_opening(doc, ctx, p);
    let finish = super::finishing::piece_finish(ctx.project, p);
    let face = super::finishing::face_steps(ctx.project, p);
    let eyes_after = |r: usize| {
        face.iter()
            .filter(move |s| s.kind == FaceStepKind::SafetyEyes && s.after_round == r + 1)
    };
    for text in finish.before_start() {
        doc.step(None, &text);
    }
    let last = p.rounds.len();
    for line in split_where_said(piece.lines(), |r| {
        r + 1 < last && (!finish.after_round(r).is_empty() || eyes_after(r).next().is_some())
    }) {
        doc.step(Some(&line.label()), &line.text);
        for r in line.first - 1..line.last {
            for step in eyes_after(r) {
                doc.step(None, &step.text);
            }
        }
        if line.last < last {
            for text in finish.after_round(line.last - 1) {
                doc.step(None, &text);
            }
        }
    }
    doc.step(None, &finish.end);
    for step in face.iter().filter(|s| s.kind == FaceStepKind::Embroidery) {
        doc.step(None, &step.text);
    }
    doc.end_steps();
}

/// The lines split after every round `r` (0-based) that `said(r)` holds for, so that what is
/// said there follows its round ("Rnd 6–8", the stuffing, "Rnd 9–11").
fn split_where_said(lines: &[RoundLine], said: impl Fn(usize) -> bool) -> Vec<RoundLine> {
    let mut out = Vec::new();
    for line in lines {
        let mut first = line.first;
        for r in line.first..line.last {
            // Round r (1-based) is 0-based r - 1.
            if said(r - 1) {
                out.push(RoundLine {
                    first,
                    last: r,
                    text: line.text.clone(),
                });
                first = r + 1;
            }
        }
        out.push(RoundLine {
            first,
            last: line.last,
            text: line.text.clone(),
        });
    }
    out
}

/// How a piece starts: its first yarn and the magic ring or the chain.
fn piece_opening(doc: &mut Doc, ctx: &Context, p: &PatchPattern) {
    let mut opening = Vec::new();
    if let Some(c) = first_colour(p) {
        opening.push(format!("With {}", colour_name(ctx.names, c)));
    }
    let start = match &p.start {
        Start::MagicRing => "make a magic ring.".to_string(),
        Start::Chain { base, .. } => {
            // A chain of n worked from its 2nd ch, along one side and back: 2(n−1) loops.
            let along = base.div_ceil(2);
            format!(
                "ch {}. Round 1 is worked into {base} loops of the chain: {along} along one side and {} back along the other.",
                along + 1,
                base - along
            )
        }
    };
    opening.push(start);
    doc.para(&opening.join(", "));
}

/// Step 7: the assembly, one step per seam, then weaving in the ends.
fn assembly(doc: &mut Doc, ctx: &Context) {
    let steps = super::finishing::assembly_steps(ctx.project);
    if steps.is_empty() {
        return;
    }
    doc.heading("Assembly");
    doc.bullets(&steps);
}

/// Step 8: for a pattern read from a written one, what did not add up (a generated project's
/// warnings are notes for the person generating it, printed by `generate`, not here).
fn generator_notes(doc: &mut Doc, project: &Project) {
    let warnings = project.crocheter_warnings();
    if warnings.is_empty() {
        return;
    }
    doc.heading("Notes from the pattern generator");
    let warnings: Vec<String> = warnings.iter().map(|w| w.to_string()).collect();
    doc.bullets(&warnings);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;

    #[test]
    fn the_ball_reads_like_a_pattern() {
        let text = written_pattern(&samples::ball(), Terms::Us, TextFormat::Text);
        for want in [
            "Rnd 1: 6 sc in magic ring (6)",
            "Rnd 2: inc x6 (12)",
            "Rnd 3: [sc, inc] x6 (18)",
            "Rnd 4: [sc 2, inc] x6 (24)",
            "Rnd 5: sc 6, change to brown, sc 18 (24)",
            "Rnd 6: sc in each st around (24)",
            "Rnd 7: [sc 2, sc2tog] x6 (18)",
            "Rnd 2: inc x6 (12)",
            "Rnd 3–4: sc in each st around (12)",
            "Head (make 1)",
            "With cream, make a magic ring.",
        ] {
            assert!(text.contains(want), "missing {want:?} in\n{text}");
        }
        assert!(text.contains("over rounds 4–6"), "{text}");
    }

    #[test]
    fn generator_notes_are_for_imported_patterns_only() {
        let mut project = samples::ball();
        project.warnings.push(crate::Warning::new(
            "the contour wants 21 stitches but is worked with 16",
        ));
        // Read from a written pattern (no model): what did not add up is the crocheter's.
        let text = written_pattern(&project, Terms::Us, TextFormat::Text);
        assert!(text.contains("wants 21 stitches"), "{text}");
        // Generated from a model: a note for the person generating, not in the pattern.
        project.model.faces = 100;
        let text = written_pattern(&project, Terms::Us, TextFormat::Text);
        assert!(!text.contains("wants 21"), "{text}");
        assert!(!text.contains("Notes from the pattern generator"), "{text}");
    }

    #[test]
    fn uk_terms_say_dc() {
        let text = written_pattern(&samples::ball(), Terms::Uk, TextFormat::Markdown);
        assert!(
            text.contains("- **Rnd 1:** 6 dc in magic ring (6)"),
            "{text}"
        );
        assert!(text.contains("[dc 2, dc2tog] x6 (18)"), "{text}");
        assert!(!text.contains(" sc "), "{text}");
    }

    #[test]
    fn a_chain_start_says_ch_and_both_sides() {
        let text = written_pattern(&samples::oval(), Terms::Us, TextFormat::Text);
        assert!(text.contains("ch 6."), "{text}");
        assert!(
            text.contains(&format!(
                "Rnd 1: {CHAIN_ROUND_PREFIX} [inc, sc 3, inc] x2 (14)"
            )),
            "{text}"
        );
    }
}
