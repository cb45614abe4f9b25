//! Reading a written pattern: lines → pieces → rounds → parts (stitch runs, repeats, colour
//! changes), in the dialects published amigurumi patterns use. Nothing here counts stitches
//! against each other: that is [`super::check`]'s job. A word this reader does not know is an
//! error naming the line and the words, never a guess.

use crate::pattern::{StitchKind, Terms};

use super::ImportError;

/// How many times a bracketed repeat is worked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Times {
    N(u32),
    /// `(sc, inc) around`, `rep from * around`: as often as the round below allows.
    Around,
}

/// One part of a written round.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Part {
    /// `sc 3`, `3 sc`, `inc x2`, `2 sc in next st`, `sc2tog`.
    Run(StitchKind, u32),
    /// `sc around`, `sc in each st around`: into every stitch of the round below left over.
    Around(StitchKind),
    /// `3 sc in next st`: `sc` stitches in one, `times` times. Only a chain's turn can take
    /// it: 3 are then one sc and one inc, 4 two incs, in the two loops (one on each side) of
    /// the end chain.
    Many {
        sc: u32,
        times: u32,
    },
    Repeat(Vec<Part>, Times),
    /// `change to white`, `with pink`.
    Colour(String),
}

/// How a piece starts.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum StartText {
    /// Not said (yet).
    #[default]
    Unsaid,
    MagicRing,
    /// `ch N`; `loops` when the pattern says how many loops round 1 is worked into.
    Chain {
        chains: u32,
        loops: Option<u32>,
    },
}

/// One round line (or a range of identical rounds).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RoundText {
    /// 1-based line number in the file.
    pub line: usize,
    /// First and last round the line stands for (1-based, inclusive).
    pub first: usize,
    pub last: usize,
    pub parts: Vec<Part>,
    /// The total the pattern states: `(18)`, `[18]`, `{18 sts}`.
    pub count: Option<u32>,
    pub magic_ring: bool,
    /// Joined with a slip stitch (and a chain) rather than worked as a spiral.
    pub joined: bool,
    /// The words after the label, as written (for `--lenient` and messages).
    pub text: String,
    /// With `--lenient`: why the round could not be read (its parts are then empty).
    pub unread: Option<String>,
}

/// A line of the pattern that is neither a heading nor a round: kept for the follower.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NoteText {
    pub line: usize,
    /// Rounds of the piece worked before the note (0: before round 1).
    pub after_round: usize,
    pub text: String,
}

/// One piece of the pattern, as written.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PieceText {
    /// The line of its heading (or of its first round).
    pub line: usize,
    /// The names in its heading (`Left ear, right ear (make 2)` → two), display form.
    pub names: Vec<String>,
    /// How many to make (`(make 2)`).
    pub copies: usize,
    pub start: StartText,
    /// The colour it starts in (`With cream, make a magic ring.`).
    pub colour: Option<String>,
    pub rounds: Vec<RoundText>,
    pub notes: Vec<NoteText>,
}

/// A whole pattern, as written.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PatternText {
    /// The title (the first line), if any.
    pub title: Option<String>,
    pub terms: Terms,
    pub pieces: Vec<PieceText>,
    /// Lines after the pieces (assembly, finishing) and under non-piece headings after them.
    pub notes: Vec<NoteText>,
}

/// Which terms to read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TermsChoice {
    #[default]
    Auto,
    Given(Terms),
}

/// Reads a whole pattern. With `lenient`, a round whose words cannot be read is kept with its
/// text (see [`RoundText::unread`]) instead of stopping the import.
pub fn parse_pattern(
    text: &str,
    terms: TermsChoice,
    lenient: bool,
) -> Result<PatternText, ImportError> {
    let terms = match terms {
        TermsChoice::Given(t) => t,
        TermsChoice::Auto => detect_terms(text),
    };
    let mut out = PatternText {
        terms,
        ..PatternText::default()
    };
    let mut reader = Reader {
        out: &mut out,
        pending_heading: None,
        in_assembly: false,
        generator_notes: false,
        start_pending: None,
        waiting: Vec::new(),
        pending_colour: None,
    };
    let lines: Vec<&str> = text.lines().collect();
    for (i, raw) in lines.iter().enumerate() {
        let number = i + 1;
        let (line, marked_heading) = strip_markdown(raw);
        if line.is_empty() {
            continue;
        }
        if is_underline(&line) {
            continue;
        }
        let underlined = lines
            .get(i + 1)
            .is_some_and(|next| is_underline(next.trim()));
        if let Some((first, last, body)) = round_label(&line) {
            reader.round(number, first, last, body, lenient)?;
            continue;
        }
        if reader.out.title.is_none() && reader.out.pieces.is_empty() {
            reader.out.title = Some(line.clone());
        }
        let lower = line.to_lowercase();
        // `With pink` and `Change to white` look like headings but name the yarn.
        let yarn = leading_colour(&lower).is_some() || colour_change_line(&lower).is_some();
        if marked_heading || underlined || (looks_like_heading(&line) && !yarn) {
            reader.heading(number, &line);
            continue;
        }
        reader.statement(number, &line);
    }
    reader.flush_waiting();
    if out.pieces.iter().all(|p| p.rounds.is_empty()) {
        return Err(ImportError::NoRounds);
    }
    out.pieces.retain(|p| !p.rounds.is_empty());
    Ok(out)
}

struct Reader<'a> {
    out: &'a mut PatternText,
    /// A heading not yet given to a piece: (line, text).
    pending_heading: Option<(usize, String)>,
    /// Under an assembly / finishing heading: lines are the project's notes.
    in_assembly: bool,
    /// Under the heading of our own printed generator warnings: not the crocheter's lines.
    generator_notes: bool,
    /// Lines after a heading or a start line, before a round says whose they are.
    waiting: Vec<NoteText>,
    /// A colour named on a line of its own, for the next round.
    pending_colour: Option<String>,
    /// A start line (`ch 7`, `make a magic ring`) read before round 1 of the next piece.
    start_pending: Option<(StartText, Option<String>)>,
}

impl Reader<'_> {
    fn heading(&mut self, line: usize, text: &str) {
        // The lines under the heading before this one, if no round followed them.
        self.flush_waiting();
        let lower = text.to_lowercase();
        let assembly = [
            "assembly",
            "assembling",
            "finishing",
            "making up",
            "to finish",
            "sewing",
            "putting it together",
        ];
        self.in_assembly = assembly.iter().any(|a| lower.starts_with(a));
        self.generator_notes = lower.starts_with(GENERATOR_NOTES);
        if self.in_assembly || self.generator_notes {
            return;
        }
        self.pending_heading = Some((line, text.to_string()));
        // Kept as a note too, in case it is not a heading after all ("Stuff firmly").
        self.note(line, text);
    }

    fn note(&mut self, line: usize, text: &str) {
        if self.generator_notes {
            return;
        }
        let mut note = NoteText {
            line,
            after_round: 0,
            text: text.to_string(),
        };
        if self.in_assembly {
            if !self.out.pieces.is_empty() {
                self.out.notes.push(note);
            }
            return;
        }
        match self.out.pieces.last_mut() {
            Some(piece) if self.pending_heading.is_none() && self.start_pending.is_none() => {
                note.after_round = piece.rounds.last().map_or(0, |r| r.last);
                piece.notes.push(note);
            }
            // After a heading or a start line: the next piece's, or a section's of its own.
            _ => self.waiting.push(note),
        }
    }

    /// Lines under a heading that no round followed: a section of their own, the toy's notes
    /// (before the first piece: the preamble, not kept); a heading-like line alone is the
    /// last piece's after all.
    fn flush_waiting(&mut self) {
        let waiting = std::mem::take(&mut self.waiting);
        let heading = self.pending_heading.take().map(|(l, _)| l);
        let Some(piece) = self.out.pieces.last_mut() else {
            return;
        };
        if let [lone] = waiting.as_slice()
            && Some(lone.line) == heading
        {
            piece.notes.push(NoteText {
                after_round: piece.rounds.last().map_or(0, |r| r.last),
                ..lone.clone()
            });
            return;
        }
        self.out
            .notes
            .extend(waiting.into_iter().filter(|n| Some(n.line) != heading));
    }

    /// A line that is not a round: a start, a colour, or a note.
    fn statement(&mut self, line: usize, text: &str) {
        let lower = text.to_lowercase();
        let colour = leading_colour(&lower);
        let start = start_of(&lower);
        if let Some(start) = start {
            self.start_pending = Some((start, colour));
            return;
        }
        if let Some(name) = colour.or_else(|| colour_change_line(&lower))
            && !self.in_assembly
        {
            // A colour for the next round: kept as a change at its start (the stitches carry
            // it, so print and the follower say it where it happens, not as a note too).
            self.pending_colour = Some(name);
            return;
        }
        self.note(line, text);
    }

    /// A piece named by the pending heading (if any), with the lines written under it.
    fn new_piece(&mut self, line: usize) {
        let mut piece = PieceText {
            line,
            names: vec![format!("Piece {}", self.out.pieces.len() + 1)],
            copies: 1,
            ..PieceText::default()
        };
        if let Some((l, text)) = self.pending_heading.take() {
            (piece.names, piece.copies) = heading_names(&text);
            piece.line = l;
        }
        piece.notes = std::mem::take(&mut self.waiting)
            .into_iter()
            .filter(|n| n.line != piece.line)
            .collect();
        self.in_assembly = false;
        self.generator_notes = false;
        self.out.pieces.push(piece);
    }

    fn round(
        &mut self,
        line: usize,
        first: usize,
        last: usize,
        body: &str,
        lenient: bool,
    ) -> Result<(), ImportError> {
        let label = label_of(first, last);
        if last < first {
            return Err(ImportError::Structure {
                line,
                message: format!("{label}: the range runs backwards"),
            });
        }
        let needs_piece = match self.out.pieces.last() {
            None => true,
            Some(p) => first == 1 && !p.rounds.is_empty(),
        };
        if needs_piece || (first == 1 && self.pending_heading.is_some()) {
            self.new_piece(line);
        } else if let Some(piece) = self.out.pieces.last_mut() {
            // Lines waiting in the middle of a piece (after a heading-like line that was not
            // one): the piece's, after its last round.
            let after = piece.rounds.last().map_or(0, |r| r.last);
            piece.notes.extend(
                std::mem::take(&mut self.waiting)
                    .into_iter()
                    .map(|n| NoteText {
                        after_round: after,
                        ..n
                    }),
            );
        }
        self.pending_heading = None;
        let terms = self.out.terms;
        let piece = self.out.pieces.last_mut().expect("a piece was made");
        if let Some((start, colour)) = self.start_pending.take() {
            piece.start = start;
            if colour.is_some() {
                piece.colour = colour;
            }
        }
        let expected = piece.rounds.last().map_or(1, |r| r.last + 1);
        if first != expected {
            return Err(ImportError::Structure {
                line,
                message: format!("{label} follows Rnd {}", expected - 1),
            });
        }
        let mut round = match parse_round_body(body, terms, first == 1) {
            Ok(r) => r,
            Err(reason) if lenient => RoundBody {
                unread: Some(reason),
                ..RoundBody::default()
            },
            Err(reason) => {
                return Err(ImportError::Unreadable {
                    line,
                    label,
                    words: body.trim().to_string(),
                    reason,
                });
            }
        };
        if first == 1 {
            if let Some(chains) = round.chain.take()
                && !matches!(piece.start, StartText::Chain { .. })
            {
                piece.start = StartText::Chain {
                    chains,
                    loops: None,
                };
            }
            if round.magic_ring && piece.start == StartText::Unsaid {
                piece.start = StartText::MagicRing;
            }
        }
        // A colour named on the line before this round opens it (round 1: the piece starts in it).
        if let Some(name) = self.pending_colour.take() {
            if piece.rounds.is_empty() && piece.colour.is_none() {
                piece.colour = Some(name);
            } else {
                round.parts.insert(0, Part::Colour(name));
            }
        }
        piece.rounds.push(RoundText {
            line,
            first,
            last,
            parts: round.parts,
            count: round.count,
            magic_ring: round.magic_ring,
            joined: round.joined,
            text: body.trim().to_string(),
            unread: round.unread,
        });
        Ok(())
    }
}

/// The heading `knit3d print` puts over the generator's warnings (lowercase).
const GENERATOR_NOTES: &str = "notes from the pattern generator";

/// `Rnd 4` or `Rnd 5–8`.
pub fn label_of(first: usize, last: usize) -> String {
    if first == last {
        format!("Rnd {first}")
    } else {
        format!("Rnd {first}–{last}")
    }
}

/// Removes Markdown decoration; says whether the line was marked as a heading (`#`).
fn strip_markdown(raw: &str) -> (String, bool) {
    let mut line = raw.trim();
    let mut heading = false;
    if line.starts_with('#') {
        line = line.trim_start_matches('#').trim();
        heading = true;
    }
    for bullet in ["- ", "+ ", "> ", "* "] {
        if let Some(rest) = line.strip_prefix(bullet) {
            line = rest.trim_start();
            break;
        }
    }
    // A numbered list item "3. " (but not "3 row:").
    if let Some(dot) = line.find(". ")
        && dot > 0
        && dot <= 3
        && line[..dot].chars().all(|c| c.is_ascii_digit())
        && round_label(line).is_none()
    {
        line = line[dot + 2..].trim_start();
    }
    let cleaned = line.replace("**", "").replace("__", "");
    let cleaned = cleaned.trim();
    // A whole line in emphasis: `*Head*`.
    let cleaned = match cleaned.strip_prefix('*').and_then(|s| s.strip_suffix('*')) {
        // (Not a repeat `*sc, inc*`: a sentence ends with a full stop.)
        Some(inner) if !inner.contains('*') && (!inner.contains(',') || inner.ends_with('.')) => {
            inner.trim()
        }
        _ => cleaned,
    };
    (cleaned.to_string(), heading)
}

fn is_underline(line: &str) -> bool {
    line.len() >= 3 && (line.chars().all(|c| c == '-') || line.chars().all(|c| c == '='))
}

/// A short line without a sentence's end and without stitches: `Head`, `Arms (make 2):`.
fn looks_like_heading(line: &str) -> bool {
    let words = line.split_whitespace().count();
    let lower = line.to_lowercase();
    if words == 0 || words > 7 || line.ends_with('.') || line.ends_with(',') {
        return false;
    }
    if lower.contains("make ") && lower.contains('(') {
        return true;
    }
    let first = line.chars().next().unwrap_or(' ');
    if !first.is_alphabetic() || start_of(&lower).is_some() {
        return false;
    }
    let stitchy = tokens(&lower)
        .iter()
        .any(|t| matches!(t, Tok::Word(w) if STITCH_WORDS.contains(&w.as_str())));
    !stitchy && (line.ends_with(':') || first.is_uppercase())
}

const STITCH_WORDS: &[&str] = &[
    "sc", "dc", "inc", "dec", "sc2tog", "dc2tog", "ch", "slst", "mr", "hdc", "tr", "htr",
];

/// A name with its first letter upper case (`left ear` → `Left ear`).
fn capitalised(name: &str) -> String {
    let mut chars = name.chars();
    chars
        .next()
        .map(|c| c.to_uppercase().chain(chars).collect())
        .unwrap_or_default()
}

/// The names and copies of a heading: `Ears (make 2: left ear, right ear)`,
/// `Left ear, right ear (make 2)`, `Arms (make 2):`, `Legs x2`, `EARS (MAKE 2 IN BROWN)`.
fn heading_names(text: &str) -> (Vec<String>, usize) {
    let mut head = text.trim().trim_end_matches(':').trim().to_string();
    let mut copies = 1usize;
    let lower = head.to_lowercase();
    if let Some(open) = lower.rfind('(')
        && let Some(n) = lower[open..]
            .trim_start_matches('(')
            .trim_start_matches("make")
            .split(|c: char| !c.is_ascii_digit())
            .find(|s| !s.is_empty())
            .and_then(|s| s.parse::<usize>().ok())
        && lower[open..].contains(')')
    {
        copies = n.max(1);
        // `Ears (make 2: left ear, right ear)`: the pieces are named inside.
        let inside = head[open + 1..].split(')').next().unwrap_or("");
        if let Some((_, list)) = inside.split_once(':') {
            let names: Vec<String> = list
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(capitalised)
                .collect();
            if names.len() == copies {
                return (names, copies);
            }
        }
        head.truncate(open);
    } else if let Some(rest) = lower.rsplit_once(" x")
        && let Ok(n) = rest.1.trim().parse::<usize>()
    {
        copies = n.max(1);
        head.truncate(rest.0.len());
    } else if let Some(at) = lower.find("make ")
        && let Some(n) = lower[at + 5..]
            .split_whitespace()
            .next()
            .and_then(|s| s.parse::<usize>().ok())
    {
        copies = n.max(1);
        head.truncate(at);
    }
    let head = head
        .trim()
        .trim_end_matches(['-', '–', ':', ','])
        .trim()
        .to_string();
    let head = if head.is_empty() {
        "Piece".to_string()
    } else {
        head
    };
    let names: Vec<String> = head
        .split(", ")
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect();
    if copies > 1 && names.len() == copies {
        return (names, copies);
    }
    (vec![head], copies)
}

/// The round label at the start of a line: `Rnd 3:`, `R3:`, `Round 3.`, `Rnds 5–8:`,
/// `R7-8:`, `Rounds 6 to 10:`, `3 row:`, `9-16 row:`, `3rd round:`. Returns the first and last
/// round and the rest of the line.
fn round_label(line: &str) -> Option<(usize, usize, &str)> {
    let lower = line.to_lowercase();
    let bytes = lower.as_str();
    // Form 1: a word, then the numbers.
    let words = [
        "rounds", "round", "rnds", "rnd", "rows", "row", "rds", "rd", "r",
    ];
    for w in words {
        if let Some(rest) = bytes.strip_prefix(w) {
            let rest = rest.strip_prefix('.').unwrap_or(rest);
            if !rest.starts_with(|c: char| c.is_ascii_digit() || c == ' ') {
                continue;
            }
            let (first, last, used) = numbers(rest)?;
            let after = rest[used..].trim_start();
            let body = label_end(after)?;
            return Some((first, last, &line[line.len() - body.len()..]));
        }
    }
    // Form 2: the numbers, then the word.
    let (first, last, used) = numbers(bytes)?;
    let after = bytes[used..].trim_start();
    let after = ["st ", "nd ", "rd ", "th "]
        .iter()
        .find_map(|s| after.strip_prefix(s.trim_end()))
        .unwrap_or(after)
        .trim_start();
    let word = words
        .iter()
        .find(|w| after.starts_with(**w) && w.len() > 1)?;
    let after = &after[word.len()..];
    let body = label_end(after)?;
    Some((first, last, &line[line.len() - body.len()..]))
}

/// `N`, `N-M`, `N–M`, `N to M`, `N through M`: (first, last, bytes used).
fn numbers(s: &str) -> Option<(usize, usize, usize)> {
    let start = s.len() - s.trim_start().len();
    let digits = |from: usize| {
        let t = &s[from..];
        let n = t.chars().take_while(|c| c.is_ascii_digit()).count();
        (n > 0).then(|| (t[..n].parse::<usize>().ok(), from + n))
    };
    let (first, mut used) = digits(start)?;
    let first = first?;
    let mut last = first;
    let rest = &s[used..];
    let trimmed = rest.trim_start();
    for sep in ["-", "–", "—", "to ", "through ", "thru ", "&"] {
        if let Some(after) = trimmed.strip_prefix(sep) {
            let skip = rest.len() - trimmed.len() + sep.len();
            let after_trim = after.trim_start();
            // `Rnd 5-Rnd 8`, `R7-R8`.
            let mut lead = after.len() - after_trim.len();
            for w in ["rnd ", "rnd", "r"] {
                if after_trim.starts_with(w)
                    && after_trim[w.len()..].starts_with(|c: char| c.is_ascii_digit())
                {
                    lead += w.len();
                    break;
                }
            }
            if let Some((Some(n), end)) = digits(used + skip + lead) {
                last = n;
                used = end;
            }
            break;
        }
    }
    Some((first, last, used))
}

/// After the numbers: an optional `(5 rounds)`, then `:` or `.` (or `)`); returns the body.
fn label_end(after: &str) -> Option<&str> {
    let mut after = after.trim_start();
    if after.starts_with('(')
        && let Some(close) = after.find(')')
        && after[..close].contains("r")
        && after[1..close]
            .trim_start()
            .starts_with(|c: char| c.is_ascii_digit())
    {
        after = after[close + 1..].trim_start();
    }
    after
        .strip_prefix(':')
        .or_else(|| after.strip_prefix('.'))
        .or_else(|| after.strip_prefix(')'))
        .or_else(|| after.strip_prefix(" -"))
        .or_else(|| after.strip_prefix('-'))
        .or_else(|| after.strip_prefix('–'))
        .map(str::trim_start)
}

/// `make a magic ring`, `ch 7`, `chain 12.` (a line that starts the piece).
fn start_of(lower: &str) -> Option<StartText> {
    let toks = normalise(tokens(lower));
    if round_label(lower).is_some() {
        return None;
    }
    let words: Vec<&Tok> = toks.iter().collect();
    if words.iter().any(|t| matches!(t, Tok::Word(w) if w == "mr")) {
        return Some(StartText::MagicRing);
    }
    for (i, t) in words.iter().enumerate() {
        if matches!(t, Tok::Word(w) if w == "ch")
            && let Some(Tok::Num(n)) = words.get(i + 1)
            && *n >= 2
        {
            // Our own patterns say how many loops round 1 is worked into.
            let loops = lower.find("worked into ").and_then(|at| {
                lower[at + 12..]
                    .split_whitespace()
                    .next()
                    .and_then(|n| n.parse::<u32>().ok())
            });
            return Some(StartText::Chain { chains: *n, loops });
        }
    }
    None
}

/// `With cream, make a magic ring.` → `cream`.
fn leading_colour(lower: &str) -> Option<String> {
    let rest = lower
        .strip_prefix("with ")
        .or_else(|| lower.strip_prefix("using "))?;
    let end = rest.find([',', '.', ';']).unwrap_or(rest.len());
    colour_words(&rest[..end])
}

/// `Change to white.`, `Switch to pink yarn`.
fn colour_change_line(lower: &str) -> Option<String> {
    let rest = [
        "change to ",
        "switch to ",
        "change colour to ",
        "change color to ",
    ]
    .iter()
    .find_map(|p| lower.strip_prefix(p))?;
    let end = rest.find([',', '.', ';']).unwrap_or(rest.len());
    colour_words(&rest[..end])
}

fn colour_words(s: &str) -> Option<String> {
    let mut words: Vec<&str> = s
        .split_whitespace()
        .filter(|w| !["yarn", "the", "a"].contains(w))
        .collect();
    if words.len() > 1 && ["colour", "color"].contains(&words[0]) {
        words.remove(0);
    }
    (!words.is_empty() && words.len() <= 3).then(|| words.join(" "))
}

/// `US` unless the pattern says UK terms or uses UK words (dc, dc2tog) and no US ones. What the
/// text says about its terms comes before what its title says (a title `Ball (UK terms)`
/// printed "in US crochet terms" is in US terms); when neither decides, the words do.
pub fn detect_terms(text: &str) -> Terms {
    let lower = text.to_lowercase();
    let trimmed = lower.trim_start();
    let (title, rest) = trimmed.split_once('\n').unwrap_or((trimmed, ""));
    let says = |t: &str| {
        let uk = t.contains("uk terms") || t.contains("uk crochet terms");
        let us = t.contains("us terms") || t.contains("us crochet terms");
        match (uk, us) {
            (true, false) => Some(Terms::Uk),
            (false, true) => Some(Terms::Us),
            _ => None,
        }
    };
    if let Some(terms) = says(rest).or_else(|| says(title)) {
        return terms;
    }
    let (mut us, mut uk) = (0, 0);
    for line in lower.lines() {
        let Some((_, _, body)) = round_label(line) else {
            continue;
        };
        for t in normalise(tokens(body)) {
            if let Tok::Word(w) = t {
                match w.as_str() {
                    "sc" | "sc2tog" | "sc3tog" | "hdc" => us += 1,
                    "dc" | "dc2tog" | "dc3tog" | "htr" => uk += 1,
                    _ => {}
                }
            }
        }
    }
    if uk > 0 && us == 0 {
        Terms::Uk
    } else {
        Terms::Us
    }
}

// ---------------------------------------------------------------------------------------------
// The words of one round.

#[derive(Clone, Debug, PartialEq, Eq)]
enum Tok {
    Word(String),
    Num(u32),
    Open(char),
    Close(char),
    Star,
    /// `,` `;` `:` `-` `.`
    Sep(char),
}

/// A round's body read into parts.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RoundBody {
    pub parts: Vec<Part>,
    pub count: Option<u32>,
    pub magic_ring: bool,
    pub joined: bool,
    /// `ch N` at the start of round 1: a chain start.
    pub chain: Option<u32>,
    pub unread: Option<String>,
}

/// Splits a (lower-case) text into tokens.
fn tokens(s: &str) -> Vec<Tok> {
    let mut out = Vec::new();
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut Vec<Tok>| {
        if !word.is_empty() {
            split_word(word, out);
            word.clear();
        }
    };
    for c in s.chars() {
        match c {
            c if c.is_alphanumeric() || c == '\'' => word.push(c),
            _ => {
                flush(&mut word, &mut out);
                match c {
                    '(' | '[' | '{' => out.push(Tok::Open(c)),
                    ')' | ']' | '}' => out.push(Tok::Close(c)),
                    '*' => out.push(Tok::Star),
                    ',' | ';' | ':' | '.' | '+' => out.push(Tok::Sep(c)),
                    '-' | '–' | '—' => out.push(Tok::Sep('-')),
                    '×' => out.push(Tok::Word("x".into())),
                    '&' => out.push(Tok::Word("and".into())),
                    _ => {}
                }
            }
        }
    }
    flush(&mut word, &mut out);
    out
}

const COMPOUNDS: &[&str] = &[
    "sc2tog", "dc2tog", "sc3tog", "dc3tog", "hdc2tog", "htr2tog", "1st", "2nd", "3rd",
];

/// `x6` → x 6, `6x` → 6 x, `2sc` → 2 sc; `sc2tog`, `2nd` stay whole.
fn split_word(word: &str, out: &mut Vec<Tok>) {
    if COMPOUNDS.contains(&word)
        || (word.ends_with("th") && word[..word.len() - 2].parse::<u32>().is_ok())
    {
        out.push(Tok::Word(word.to_string()));
        return;
    }
    let mut cur = String::new();
    let mut digits = false;
    for c in word.chars() {
        let d = c.is_ascii_digit();
        if !cur.is_empty() && d != digits {
            push_piece(&cur, digits, out);
            cur.clear();
        }
        digits = d;
        cur.push(c);
    }
    if !cur.is_empty() {
        push_piece(&cur, digits, out);
    }
}

fn push_piece(s: &str, digits: bool, out: &mut Vec<Tok>) {
    if digits {
        match s.parse::<u32>() {
            Ok(n) => out.push(Tok::Num(n)),
            Err(_) => out.push(Tok::Word(s.to_string())),
        }
    } else {
        out.push(Tok::Word(s.to_string()));
    }
}

/// Synonyms to one word each: `single crochet` → sc, `magic ring` → mr, `sl st` → slst,
/// `inv dec` → dec, `sc 2 tog` → sc2tog, `stitches` → st, number words → numbers.
fn normalise(toks: Vec<Tok>) -> Vec<Tok> {
    let mut out: Vec<Tok> = Vec::with_capacity(toks.len());
    let mut i = 0;
    let word = |k: usize| match toks.get(k) {
        Some(Tok::Word(w)) => Some(w.as_str()),
        _ => None,
    };
    while i < toks.len() {
        let w0 = word(i);
        let w1 = word(i + 1);
        let w2 = word(i + 2);
        let two = |a: &str, b: &[&str]| w0 == Some(a) && w1.is_some_and(|w| b.contains(&w));
        let (tok, used) = if two("single", &["crochet", "crochets"]) {
            (Tok::Word("sc".into()), 2)
        } else if w0 == Some("half")
            && w1 == Some("double")
            && w2.is_some_and(|w| w.starts_with("crochet"))
        {
            (Tok::Word("hdc".into()), 3)
        } else if two("double", &["crochet", "crochets"]) {
            (Tok::Word("dc".into()), 2)
        } else if two("treble", &["crochet", "crochets"]) {
            (Tok::Word("tr".into()), 2)
        } else if two("magic", &["ring", "circle", "loop"])
            || two("adjustable", &["ring", "loop", "circle"])
        {
            (Tok::Word("mr".into()), 2)
        } else if two("sl", &["st", "sts", "stitch"]) || two("slip", &["st", "stitch", "stitches"])
        {
            (Tok::Word("slst".into()), 2)
        } else if two("inv", &["dec", "decrease"])
            || two("invisible", &["dec", "decrease", "decreases", "decs"])
        {
            (Tok::Word("dec".into()), 2)
        } else if (w0 == Some("sc") || w0 == Some("dc"))
            && toks.get(i + 1) == Some(&Tok::Num(2))
            && w2 == Some("tog")
        {
            (Tok::Word(format!("{}2tog", w0.unwrap_or("sc"))), 3)
        } else if let Some(w) = w0 {
            let one = match w {
                "scs" => "sc",
                "increase" | "increases" | "incs" | "increasing" => "inc",
                "decrease" | "decreases" | "decs" | "decreasing" | "invdec" => "dec",
                "stitch" | "stitches" | "sts" | "st's" | "stitch's" => "st",
                "time" => "times",
                "chain" | "chains" | "chs" => "ch",
                "repeat" | "rep" | "repeating" => "rep",
                "slst" | "ss" => "slst",
                "ring" | "circle" => "ring",
                _ => w,
            };
            match number_word(one) {
                Some(n) => (Tok::Num(n), 1),
                None if one == "twice" => {
                    out.push(Tok::Num(2));
                    (Tok::Word("times".into()), 1)
                }
                None => (Tok::Word(one.to_string()), 1),
            }
        } else {
            (toks[i].clone(), 1)
        };
        out.push(tok);
        i += used;
    }
    out
}

fn number_word(w: &str) -> Option<u32> {
    let words = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
        "eleven", "twelve",
    ];
    words.iter().position(|x| *x == w).map(|n| n as u32)
}

/// Words that say where a stitch goes, not what it is.
const FILLER: &[&str] = &[
    "in",
    "into",
    "the",
    "a",
    "an",
    "of",
    "next",
    "same",
    "st",
    "following",
    "work",
    "remaining",
    "over",
    "blo",
    "flo",
    "back",
    "front",
    "loop",
    "loops",
    "only",
    "both",
    "then",
    "and",
    "each",
    "every",
    "around",
    "last",
    "first",
    "1st",
    "2nd",
    "from",
    "hook",
    "ch",
    "it",
    "on",
    "other",
    "side",
    "opposite",
    "along",
    "its",
    "to",
    "end",
    "stitches",
    "continue",
    "continuing",
    "working",
    "round",
    "rnd",
    "all",
    "more",
    "sc's",
    "made",
];

/// Reads the words after a round's label. `first_round`: round 1 (where `ch N` starts a chain
/// and `3 sc in the last ch` turns it).
pub fn parse_round_body(text: &str, terms: Terms, first_round: bool) -> Result<RoundBody, String> {
    let mut out = RoundBody::default();
    let lower = text.trim().to_lowercase();
    let mut body = lower.trim_end_matches(['.', ';', ' ']).trim().to_string();
    // Our own chain round's preamble.
    for phrase in [
        "starting in the 2nd ch from the hook, work along the chain and back along its other side:",
        "work along the chain and back along its other side:",
    ] {
        if let Some(at) = body.find(phrase) {
            body.replace_range(at..at + phrase.len(), " ");
        }
    }
    out.count = take_count(&mut body);
    let mut toks = normalise(tokens(&body));
    take_join(&mut toks, &mut out, first_round);
    if toks.iter().any(|t| matches!(t, Tok::Word(w) if w == "mr")) {
        out.magic_ring = true;
    }
    // `1 sc - 1 inc x6`: a dashed list with one count after it repeats as a whole.
    let dashed = toks.contains(&Tok::Sep('-'))
        && !toks
            .iter()
            .any(|t| matches!(t, Tok::Sep(',') | Tok::Open(_)));
    let mut whole_times = None;
    if dashed && let Some(n) = times_suffix(&toks) {
        toks.truncate(toks.len() - 2);
        whole_times = Some(n);
    }
    let mut p = Parser {
        toks: &toks,
        at: 0,
        terms,
        first_round,
    };
    let mut parts = p.sequence(None)?;
    if p.at < toks.len() {
        return Err(format!("cannot read {:?}", words_of(&toks[p.at..])));
    }
    if let Some(n) = whole_times {
        parts = vec![Part::Repeat(parts, Times::N(n))];
    }
    out.parts = parts;
    if let Some(Part::Colour(_)) = out.parts.last()
        && out.parts.len() == 1
    {
        // Only a colour: not a round anyone can work.
        return Err("no stitches".into());
    }
    Ok(out)
}

/// `... x6` or `... 6 times` at the very end: the count.
fn times_suffix(toks: &[Tok]) -> Option<u32> {
    match toks.get(toks.len().checked_sub(2)?..)? {
        [Tok::Word(x), Tok::Num(n)] if x == "x" => Some(*n),
        [Tok::Num(n), Tok::Word(t)] if t == "times" || t == "x" => Some(*n),
        _ => None,
    }
}

/// Removes the stated total at the end: `(18)`, `[18]`, `{18 sts}`, `(18 st)`, `= 18`,
/// `- 18 sts`.
fn take_count(body: &mut String) -> Option<u32> {
    let trimmed = body.trim_end();
    let close = trimmed.chars().last()?;
    let open = match close {
        ')' => '(',
        ']' => '[',
        '}' => '{',
        _ => {
            // `= 18`, `- 18 sts`, `— 18 sts`
            for sep in ['=', '-', '–', '—'] {
                if let Some(at) = trimmed.rfind(sep) {
                    let tail = trimmed[at + sep.len_utf8()..].trim();
                    if let Some(n) = count_words(tail)
                        && (sep == '=' || tail.contains("st"))
                    {
                        body.truncate(at);
                        return Some(n);
                    }
                }
            }
            return None;
        }
    };
    let at = trimmed.rfind(open)?;
    let n = count_words(&trimmed[at + 1..trimmed.len() - 1])?;
    body.truncate(at);
    // `(24) [24 sts]`: a second count the same.
    Some(n)
}

/// `18`, `18 sts`, `18 stitches`, `18 sc`, `total 18`.
fn count_words(s: &str) -> Option<u32> {
    let words: Vec<&str> = s
        .split_whitespace()
        .filter(|w| {
            ![
                "total", "sts", "st", "stitches", "sc", "dc", "=", "in", "all",
            ]
            .contains(w)
        })
        .collect();
    match words.as_slice() {
        [n] => n.parse().ok(),
        _ => None,
    }
}

/// `ch 1` at the start and `sl st to (the) first st (to join)` / `join` at the end: a joined
/// round. At the start of round 1, `ch N` with N ≥ 2 is the foundation chain.
fn take_join(toks: &mut Vec<Tok>, out: &mut RoundBody, first_round: bool) {
    // Leading `ch N,`.
    if let [Tok::Word(w), Tok::Num(n), rest @ ..] = toks.as_slice()
        && w == "ch"
    {
        let n = *n;
        let skip = if matches!(rest.first(), Some(Tok::Sep(_))) {
            3
        } else {
            2
        };
        if first_round && n >= 2 {
            out.chain = Some(n);
        } else if n <= 2 {
            out.joined = true;
        } else {
            return;
        }
        toks.drain(..skip.min(toks.len()));
    }
    // Trailing `, sl st (in|to|into) (the) first st (to join)`, `, join`.
    let words: Vec<Option<&str>> = toks
        .iter()
        .map(|t| match t {
            Tok::Word(w) => Some(w.as_str()),
            _ => None,
        })
        .collect();
    for i in 0..words.len() {
        let is_join = (words[i] == Some("slst")
            && words[i + 1..].iter().all(|w| {
                w.is_some_and(|w| {
                    [
                        "in",
                        "into",
                        "to",
                        "the",
                        "first",
                        "1st",
                        "st",
                        "sc",
                        "dc",
                        "join",
                        "beginning",
                        "beg",
                        "of",
                        "round",
                        "rnd",
                        "with",
                        "a",
                        "ch",
                    ]
                    .contains(&w)
                }) || w.is_none()
            }))
            || (words[i] == Some("join")
                && words[i + 1..].iter().all(|w| {
                    w.is_none_or(|w| {
                        [
                            "with",
                            "a",
                            "slst",
                            "to",
                            "the",
                            "first",
                            "1st",
                            "st",
                            "sc",
                            "dc",
                            "in",
                            "into",
                            "beginning",
                            "beg",
                        ]
                        .contains(&w)
                    })
                }));
        if is_join
            && (i == 0 || matches!(toks[i - 1], Tok::Sep(_)))
            && toks[i..]
                .iter()
                .all(|t| matches!(t, Tok::Word(_) | Tok::Sep(_) | Tok::Num(1)))
        {
            let from = if i > 0 { i - 1 } else { 0 };
            toks.truncate(from);
            out.joined = true;
            break;
        }
    }
}

fn words_of(toks: &[Tok]) -> String {
    let mut s = String::new();
    for t in toks {
        let piece = match t {
            Tok::Word(w) => w.clone(),
            Tok::Num(n) => n.to_string(),
            Tok::Open(c) | Tok::Close(c) | Tok::Sep(c) => c.to_string(),
            Tok::Star => "*".into(),
        };
        if !s.is_empty()
            && !matches!(t, Tok::Sep(_) | Tok::Close(_))
            && !s.ends_with(['(', '[', '{'])
        {
            s.push(' ');
        }
        s.push_str(&piece);
    }
    s
}

struct Parser<'a> {
    toks: &'a [Tok],
    at: usize,
    terms: Terms,
    first_round: bool,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at)
    }

    fn word_at(&self, k: usize) -> Option<&str> {
        match self.toks.get(self.at + k) {
            Some(Tok::Word(w)) => Some(w.as_str()),
            _ => None,
        }
    }

    /// Parts until `close` (or the end, or `rep from *` inside a `*` group).
    fn sequence(&mut self, close: Option<Tok>) -> Result<Vec<Part>, String> {
        let mut parts = Vec::new();
        loop {
            match self.peek() {
                None => break,
                Some(t) if Some(t) == close.as_ref() => break,
                Some(Tok::Close(_)) => break,
                Some(Tok::Sep(_)) => {
                    self.at += 1;
                    continue;
                }
                Some(Tok::Word(w)) if w == "rep" && close == Some(Tok::Star) => break,
                _ => {}
            }
            self.element(&mut parts)?;
        }
        Ok(parts)
    }

    fn element(&mut self, parts: &mut Vec<Part>) -> Result<(), String> {
        match self.peek().cloned() {
            Some(Tok::Open(c)) => {
                self.at += 1;
                let want = match c {
                    '(' => ')',
                    '[' => ']',
                    _ => '}',
                };
                let inner = self.sequence(Some(Tok::Close(want)))?;
                match self.peek() {
                    Some(Tok::Close(got)) if *got == want => self.at += 1,
                    _ => return Err(format!("an unclosed {c}")),
                }
                self.group(inner, parts)
            }
            Some(Tok::Star) => {
                self.at += 1;
                let inner = self.sequence(Some(Tok::Star))?;
                match self.peek() {
                    Some(Tok::Star) => {
                        self.at += 1;
                        self.group(inner, parts)
                    }
                    Some(Tok::Word(w)) if w == "rep" => {
                        // `*sc, inc; rep from * 5 more times` / `rep from * around`.
                        self.at += 1;
                        while matches!(self.word_at(0), Some("from")) {
                            self.at += 1;
                        }
                        if self.peek() == Some(&Tok::Star) {
                            self.at += 1;
                        }
                        let times = self.times()?.ok_or("a repeat from * without a count")?;
                        if !inner.is_empty() {
                            parts.push(Part::Repeat(inner, times));
                        }
                        Ok(())
                    }
                    _ => {
                        // `*` with nothing closing it: the stars are decoration.
                        parts.extend(inner);
                        Ok(())
                    }
                }
            }
            Some(Tok::Close(c)) => Err(format!("an unopened {c}")),
            _ => {
                let start = self.at;
                while let Some(t) = self.peek() {
                    match t {
                        Tok::Word(_) | Tok::Num(_) => self.at += 1,
                        _ => break,
                    }
                }
                let phrase = &self.toks[start..self.at];
                if let Some(part) = phrase_part(phrase, self.terms, self.first_round)? {
                    parts.push(part);
                }
                Ok(())
            }
        }
    }

    /// After a closed group: its repeat count, if any.
    fn group(&mut self, inner: Vec<Part>, parts: &mut Vec<Part>) -> Result<(), String> {
        match self.times()? {
            Some(times) => {
                if inner.is_empty() {
                    return Err("a repeat of nothing".into());
                }
                parts.push(Part::Repeat(inner, times));
            }
            None => parts.extend(inner),
        }
        Ok(())
    }

    /// `x6`, `x 6`, `6 times`, `* 6`, `6x`, `rep 6 times`, `around`, `5 more times` (6).
    fn times(&mut self) -> Result<Option<Times>, String> {
        let save = self.at;
        if matches!(self.word_at(0), Some("rep")) {
            self.at += 1;
        }
        let mut more = false;
        let result = match (self.peek().cloned(), self.toks.get(self.at + 1).cloned()) {
            (Some(Tok::Word(x)), Some(Tok::Num(n))) if x == "x" => {
                self.at += 2;
                Some(Times::N(n))
            }
            (Some(Tok::Star), Some(Tok::Num(n))) => {
                self.at += 2;
                Some(Times::N(n))
            }
            (Some(Tok::Num(n)), Some(Tok::Word(w))) if w == "times" || w == "x" => {
                self.at += 2;
                Some(Times::N(n))
            }
            (Some(Tok::Num(n)), Some(Tok::Word(w))) if w == "more" => {
                self.at += 2;
                more = true;
                Some(Times::N(n + 1))
            }
            (Some(Tok::Word(w)), _) if w == "around" => {
                self.at += 1;
                Some(Times::Around)
            }
            (Some(Tok::Word(w)), _) if w == "to" && self.word_at(1) == Some("end") => {
                self.at += 2;
                Some(Times::Around)
            }
            _ => None,
        };
        if result.is_none() {
            self.at = save;
            return Ok(None);
        }
        // Trailing words: `times`, `in total`, `in all`.
        loop {
            match self.word_at(0) {
                Some("times") => self.at += 1,
                Some("in") if matches!(self.word_at(1), Some("total" | "all")) => self.at += 2,
                Some("total") => self.at += 1,
                _ => break,
            }
        }
        let _ = more;
        Ok(result)
    }
}

/// What a stitch word means in `terms`: a kind, or why it is refused.
fn stitch_word(w: &str, terms: Terms) -> Option<Result<StitchKind, String>> {
    let refuse = |what: &str| {
        Some(Err(format!(
            "{w} ({what}) is not sc, inc or dec: knit3d works only those"
        )))
    };
    match (w, terms) {
        ("sc", Terms::Us) | ("dc", Terms::Uk) => Some(Ok(StitchKind::Sc)),
        ("inc", _) => Some(Ok(StitchKind::Inc)),
        ("dec", _) | ("sc2tog", Terms::Us) | ("dc2tog", Terms::Uk) => Some(Ok(StitchKind::Dec)),
        ("sc", Terms::Uk) => Some(Err("sc is a US term but this pattern is read in UK terms (try --terms us)".into())),
        ("sc2tog", Terms::Uk) => Some(Err("sc2tog is a US term but this pattern is read in UK terms (try --terms us)".into())),
        ("dc", Terms::Us) => Some(Err("dc is a US double crochet, not sc, inc or dec (if the pattern is in UK terms, try --terms uk)".into())),
        ("dc2tog", Terms::Us) => Some(Err("dc2tog is a US double-crochet decrease (if the pattern is in UK terms, try --terms uk)".into())),
        ("sc3tog" | "dc3tog", _) => refuse("three stitches together"),
        ("hdc" | "hdc2tog", _) => refuse("half double crochet"),
        ("htr" | "htr2tog", _) => refuse("UK half treble"),
        ("tr" | "dtr" | "trc", _) => refuse("treble"),
        ("bobble" | "popcorn" | "puff" | "picot" | "cluster" | "bob", _) => refuse("a textured stitch"),
        ("fpsc" | "bpsc" | "fpdc" | "bpdc" | "fphdc" | "bphdc", _) => refuse("a post stitch"),
        ("slst", _) => refuse("a slip stitch in the round"),
        _ => None,
    }
}

/// One phrase between separators: a stitch run, a colour change, or only words about where
/// (`in magic ring`), which make no part.
fn phrase_part(phrase: &[Tok], terms: Terms, first_round: bool) -> Result<Option<Part>, String> {
    let words = || words_of(phrase);
    let first = match phrase.first() {
        Some(Tok::Word(w)) => w.as_str(),
        _ => "",
    };
    // Colour changes.
    if ["change", "switch", "with", "using", "join"].contains(&first) {
        let rest: Vec<String> = phrase[1..]
            .iter()
            .filter_map(|t| match t {
                Tok::Word(w)
                    if !["to", "yarn", "colour", "color", "the", "a", "in", "and"]
                        .contains(&w.as_str()) =>
                {
                    Some(w.clone())
                }
                _ => None,
            })
            .collect();
        if (1..=3).contains(&rest.len())
            && rest
                .iter()
                .all(|w| stitch_word(w, terms).is_none() && w != "mr")
        {
            return Ok(Some(Part::Colour(rest.join(" "))));
        }
    }
    let mut kind: Option<StitchKind> = None;
    let mut kind_at = 0;
    let mut nums: Vec<(usize, u32)> = Vec::new();
    let has = |w: &str| phrase.iter().any(|t| matches!(t, Tok::Word(x) if x == w));
    let (each, around, mr) = (
        has("each") || has("every"),
        has("around"),
        has("mr") || has("ring"),
    );
    let one_place =
        has("next") || has("same") || has("last") || has("first") || has("ch") || has("2nd");
    let has_in = has("in") || has("into");
    let mut times_word = false;
    for (i, t) in phrase.iter().enumerate() {
        match t {
            Tok::Num(n) => nums.push((i, *n)),
            Tok::Star => {}
            Tok::Word(w) => {
                if let Some(k) = stitch_word(w, terms) {
                    let k = k?;
                    if kind.is_some() {
                        return Err(format!("two stitches in one item: {:?}", words()));
                    }
                    kind = Some(k);
                    kind_at = i;
                } else if w == "x" || w == "times" {
                    times_word = true;
                } else if w == "mr" || w == "ring" || w == "make" || w == "tog" {
                } else if !FILLER.contains(&w.as_str()) {
                    return Err(format!(
                        "{w:?} is not a stitch knit3d knows (in {:?})",
                        words()
                    ));
                }
            }
            _ => {}
        }
    }
    let _ = times_word;
    let Some(kind) = kind else {
        if nums.is_empty() || mr {
            // Only words about where: `in magic ring`, `on the other side`.
            return Ok(None);
        }
        return Err(format!("{:?} names no stitch", words()));
    };
    let before: Vec<u32> = nums
        .iter()
        .filter(|(i, _)| *i < kind_at)
        .map(|(_, n)| *n)
        .collect();
    let after: Vec<u32> = nums
        .iter()
        .filter(|(i, _)| *i > kind_at)
        .map(|(_, n)| *n)
        .collect();
    if before.len() > 1 || after.len() > 1 {
        return Err(format!("too many numbers in {:?}", words()));
    }
    let (pre, post) = (before.first().copied(), after.first().copied());
    // `2 sc in next st`, `2 sc in each of next 3 sts`, `3 sc in the last ch`.
    if kind == StitchKind::Sc
        && let Some(m) = pre
        && m >= 2
        && has_in
        && !mr
        && (one_place || each)
        && (post != Some(m) || each)
    {
        let n = post.unwrap_or(1);
        return match m {
            2 if around && post.is_none() => Ok(Some(Part::Around(StitchKind::Inc))),
            2 => Ok(Some(Part::Run(StitchKind::Inc, n))),
            3 | 4 if first_round || n == 1 => Ok(Some(Part::Many { sc: m, times: n })),
            _ => Err(format!(
                "{m} sc in one stitch is not sc, inc or dec: knit3d works only those"
            )),
        };
    }
    let n = match (pre, post) {
        (Some(a), Some(b)) if a == b => a,
        (Some(_), Some(_)) => return Err(format!("two different counts in {:?}", words())),
        (Some(a), None) | (None, Some(a)) => a,
        (None, None) if around => return Ok(Some(Part::Around(kind))),
        (None, None) => 1,
    };
    if n == 0 {
        return Err(format!("zero stitches in {:?}", words()));
    }
    Ok(Some(Part::Run(kind, n)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use StitchKind::{Dec, Inc, Sc};

    fn body(s: &str) -> RoundBody {
        parse_round_body(s, Terms::Us, false).unwrap_or_else(|e| panic!("{s}: {e}"))
    }

    #[test]
    fn labels_in_every_dialect() {
        for (line, want) in [
            ("Rnd 3: sc", (3, 3)),
            ("R3: sc", (3, 3)),
            ("Round 3: sc", (3, 3)),
            ("3 row: sc", (3, 3)),
            ("Rnd 5–8: sc", (5, 8)),
            ("Rnds 5-8: sc", (5, 8)),
            ("R7-8: sc", (7, 8)),
            ("Rounds 6 to 10: sc", (6, 10)),
            ("9-16 row: sc", (9, 16)),
            ("3rd round: sc", (3, 3)),
            ("Rnd 5 - Rnd 8: sc", (5, 8)),
            ("Rnds 6-10 (5 rnds): sc", (6, 10)),
            ("Row 4. sc", (4, 4)),
        ] {
            let (a, b, rest) = round_label(line).unwrap_or_else(|| panic!("{line}"));
            assert_eq!((a, b), want, "{line}");
            assert_eq!(rest, "sc", "{line}");
        }
        for not in [
            "Rows of stitches",
            "Right arm",
            "Rnd",
            "Round and round we go",
        ] {
            assert!(round_label(not).is_none(), "{not}");
        }
    }

    #[test]
    fn repeats_in_every_dialect() {
        let want = Part::Repeat(vec![Part::Run(Sc, 1), Part::Run(Inc, 1)], Times::N(6));
        for s in [
            "[sc, inc] x6",
            "(sc, inc) x 6",
            "(1 sc, inc) * 6",
            "*sc, inc* 6 times",
            "*sc, inc; rep from * 5 more times",
            "1 sc - 1 inc x6",
            "(sc in next st, 2 sc in next st) 6 times",
            "{sc, inc} ×6",
            "(sc, inc)x6",
        ] {
            assert_eq!(body(s).parts, vec![want.clone()], "{s}");
        }
        assert_eq!(
            body("(inc, sc in next 2 sts) 6 times").parts,
            vec![Part::Repeat(
                vec![Part::Run(Inc, 1), Part::Run(Sc, 2)],
                Times::N(6)
            )]
        );
        assert_eq!(
            body("1 sc, inc, (2 sc, inc) x5, 1 sc").parts,
            vec![
                Part::Run(Sc, 1),
                Part::Run(Inc, 1),
                Part::Repeat(vec![Part::Run(Sc, 2), Part::Run(Inc, 1)], Times::N(5)),
                Part::Run(Sc, 1)
            ]
        );
        assert_eq!(
            body("(sc 2, dec) around").parts,
            vec![Part::Repeat(
                vec![Part::Run(Sc, 2), Part::Run(Dec, 1)],
                Times::Around
            )]
        );
    }

    #[test]
    fn stitch_words() {
        for (s, want) in [
            ("sc", Part::Run(Sc, 1)),
            ("inc", Part::Run(Inc, 1)),
            ("2 sc in next st", Part::Run(Inc, 1)),
            ("2 sc in the same st", Part::Run(Inc, 1)),
            ("dec", Part::Run(Dec, 1)),
            ("sc2tog", Part::Run(Dec, 1)),
            ("invdec", Part::Run(Dec, 1)),
            ("inv dec", Part::Run(Dec, 1)),
            ("6 inc", Part::Run(Inc, 6)),
            ("inc x6", Part::Run(Inc, 6)),
            ("sc in each st around", Part::Around(Sc)),
            ("24 sc", Part::Run(Sc, 24)),
            ("sc around", Part::Around(Sc)),
            ("sc 3", Part::Run(Sc, 3)),
            ("sc in next 3 sts", Part::Run(Sc, 3)),
            ("3 sc in next 3 sts", Part::Run(Sc, 3)),
            ("2 sc in each of next 3 sts", Part::Run(Inc, 3)),
            ("2 sc in each st around", Part::Around(Inc)),
            ("inc in every st", Part::Run(Inc, 1)),
            ("3 sc in next st", Part::Many { sc: 3, times: 1 }),
            ("sc in blo around", Part::Around(Sc)),
            ("single crochet 4", Part::Run(Sc, 4)),
        ] {
            assert_eq!(body(s).parts, vec![want], "{s}");
        }
    }

    #[test]
    fn counts_in_every_bracket() {
        for s in [
            "sc (18)",
            "sc [18]",
            "sc {18 sts}",
            "sc (18 sts)",
            "sc = 18",
            "sc - 18 sts",
            "sc (18 st).",
        ] {
            assert_eq!(body(s).count, Some(18), "{s}");
        }
        assert_eq!(body("(sc, inc) x6").count, None);
    }

    #[test]
    fn magic_rings_chains_and_joins() {
        for s in [
            "6 sc in magic ring",
            "6 sc in a magic circle",
            "6 sc in MR",
            "MR 6 sc",
            "make a magic ring, 6 sc in ring",
            "6 sc into adjustable ring",
        ] {
            let b = body(s);
            assert!(b.magic_ring, "{s}");
            assert_eq!(b.parts, vec![Part::Run(Sc, 6)], "{s}");
        }
        let b = parse_round_body(
            "ch 7, sc in 2nd ch from hook, sc 4, 3 sc in last ch, sc 4, 2 sc in last ch (14)",
            Terms::Us,
            true,
        )
        .unwrap();
        assert_eq!(b.chain, Some(7));
        assert_eq!(b.count, Some(14));
        assert_eq!(
            b.parts,
            vec![
                Part::Run(Sc, 1),
                Part::Run(Sc, 4),
                Part::Many { sc: 3, times: 1 },
                Part::Run(Sc, 4),
                Part::Run(Inc, 1)
            ]
        );
        for s in [
            "ch 1, (sc, inc) x6, sl st to first st (18)",
            "(sc, inc) x6, join with sl st to first sc (18)",
            "(sc, inc) x6, sl st in first st, ch 1 (18)",
        ] {
            let b = body(s);
            assert!(b.joined, "{s}");
            assert_eq!(b.count, Some(18), "{s}");
        }
    }

    #[test]
    fn colours_and_refusals() {
        assert_eq!(
            body("sc 3, change to white, sc 3").parts,
            vec![
                Part::Run(Sc, 3),
                Part::Colour("white".into()),
                Part::Run(Sc, 3)
            ]
        );
        for (s, word) in [
            ("hdc in each st around", "hdc"),
            ("sc, bobble, sc", "bobble"),
            ("sc 3, dc 3", "dc"),
            ("sc, puff st", "puff"),
            ("sc 3, frobnicate", "frobnicate"),
        ] {
            let e = parse_round_body(s, Terms::Us, false).unwrap_err();
            assert!(e.contains(word), "{s}: {e}");
        }
        let uk = parse_round_body("[dc, inc] x6 (18)", Terms::Uk, false).unwrap();
        assert_eq!(
            uk.parts,
            vec![Part::Repeat(
                vec![Part::Run(Sc, 1), Part::Run(Inc, 1)],
                Times::N(6)
            )]
        );
        assert!(parse_round_body("dc2tog x6", Terms::Uk, false).is_ok());
        assert!(parse_round_body("sc 3", Terms::Uk, false).is_err());
    }

    #[test]
    fn lines_belong_where_they_were_written() {
        let text = "Toy\nMaterials\nSome yarn\n\nHead\nRnd 1: 6 sc in MR (6)\nStuff firmly\nRnd 2: inc x6 (12)\n\nArm (make 2)\nWork in back loops.\nWith pink\nRnd 1: 6 sc in MR (6)\nFasten off.\n\nFace\nEmbroider the nose.\n";
        let p = parse_pattern(text, TermsChoice::Auto, false).unwrap();
        let notes = |i: usize| -> Vec<(usize, &str)> {
            p.pieces[i]
                .notes
                .iter()
                .map(|n| (n.after_round, n.text.as_str()))
                .collect()
        };
        // A heading-like line inside a piece is its line; the preamble is not kept.
        assert_eq!(notes(0), [(1, "Stuff firmly")]);
        // Lines under a heading before round 1 are that piece's; its colour too.
        assert_eq!(notes(1), [(0, "Work in back loops."), (1, "Fasten off.")]);
        assert_eq!(p.pieces[1].colour.as_deref(), Some("pink"));
        assert_eq!(p.pieces[0].colour, None);
        // A section of no rounds after the pieces is the toy's.
        let toy: Vec<&str> = p.notes.iter().map(|n| n.text.as_str()).collect();
        assert_eq!(toy, ["Embroider the nose."]);
    }

    #[test]
    fn headings() {
        assert_eq!(
            heading_names("Arms (make 2)"),
            (vec!["Arms".to_string()], 2)
        );
        assert_eq!(
            heading_names("Left ear, right ear (make 2)"),
            (vec!["Left ear".to_string(), "right ear".to_string()], 2)
        );
        assert_eq!(
            heading_names("Ears (make 2: left ear, right ear)"),
            (vec!["Left ear".to_string(), "Right ear".to_string()], 2)
        );
        assert_eq!(
            heading_names("Front legs (make 2: front left leg, front right leg):"),
            (
                vec!["Front left leg".to_string(), "Front right leg".to_string()],
                2
            )
        );
        assert_eq!(heading_names("Head:"), (vec!["Head".to_string()], 1));
        assert_eq!(
            heading_names("LEGS (MAKE 2 IN BROWN)"),
            (vec!["LEGS".to_string()], 2)
        );
        assert_eq!(heading_names("Legs x2"), (vec!["Legs".to_string()], 2));
        assert!(looks_like_heading("Head"));
        assert!(looks_like_heading("Arms (make 2):"));
        assert!(!looks_like_heading("Stuff firmly."));
        assert!(!looks_like_heading("With yellow, make a magic ring."));
        assert_eq!(
            detect_terms("Rnd 1: 6 dc in MR (6)\nRnd 2: inc x6 (12)"),
            Terms::Uk
        );
        assert_eq!(detect_terms("Rnd 1: 6 sc in MR (6)"), Terms::Us);
    }
}
