//! How a toy is finished, in one place: where stuffing starts, how each piece ends (the
//! fasten-off tail, closing or leaving open), how to change colour, and the assembly steps.
//! `knit3d print` writes these texts and the companion (`knit3d open`) prompts with the same
//! ones, so the two never disagree.
//!
//! Entry points: [`piece_finish`] for one piece, [`face_steps`] for its safety eyes and
//! embroidery, [`assembly_steps`] for the whole toy, [`COLOUR_CHANGE`] and
//! [`colour_change_ahead`] for colour changes.
//!
//! A pattern read by `knit3d import` brings its own words (its stuffing, closing and sewing
//! lines, kept as the project's notes): where a piece has them they are what is said, in the
//! places the pattern says them, instead of the texts worked out here.

use crate::pattern::PatchPattern;
use crate::project::Project;

use super::place::{SeamSpan, display_name, seam_span};

/// The tail left on a piece whose last round is drawn closed.
pub const CLOSE_TAIL_CM: u32 = 20;
/// The tail left on a piece that is sewn on (enough to sew it all the way round).
pub const SEW_TAIL_CM: u32 = 40;

/// How to change colour, as the pattern's notes say it.
pub const COLOUR_CHANGE: &str = "To change colour, work the last stitch before the change until two loops are left on the hook, then finish it with the new colour. Carry or cut the old yarn as you prefer.";

/// The one-stitch-ahead reminder: said while working the stitch before a change.
pub fn colour_change_ahead(to: &str) -> String {
    format!("next stitch: change to {to} — change in this stitch's last pull-through")
}

/// How one piece is finished.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PieceFinish {
    /// Stuffing starts at the end of this round (0-based), once the piece narrows to about
    /// 70% of its widest round, well before the opening is too small for fingers.
    pub stuff_after: Option<usize>,
    /// What the pattern says there.
    pub stuff: String,
    /// What the pattern says after the last round: stuffing, fastening off, closing.
    pub end: String,
    /// The tail to leave when fastening off, in cm.
    pub tail_cm: u32,
    /// The last round is drawn closed (else the open edge is sewn onto another piece).
    pub closes: bool,
    /// The piece's own written lines (an imported pattern's notes), each with the rounds worked
    /// before it (0: before round 1), in the pattern's order, the end ones excluded (they are
    /// [`PieceFinish::end`]). When the piece has any, they replace the stuffing worked out here.
    pub notes: Vec<(usize, String)>,
    /// [`PieceFinish::end`] is the pattern's own last lines.
    pub own_end: bool,
}

impl PieceFinish {
    /// What is said at the end of 0-based round `r` (not the piece's last): the pattern's own
    /// lines after it, else the stuffing reminder on the round stuffing starts.
    pub fn after_round(&self, r: usize) -> Vec<String> {
        if self.from_pattern() {
            return self
                .notes
                .iter()
                .filter(|(after, _)| *after == r + 1)
                .map(|(_, t)| t.clone())
                .collect();
        }
        if self.stuff_after == Some(r) {
            vec![self.stuff.clone()]
        } else {
            Vec::new()
        }
    }

    /// What is said before round 1 (after the magic ring or the chain): the pattern's own lines.
    pub fn before_start(&self) -> Vec<String> {
        self.notes
            .iter()
            .filter(|(after, _)| *after == 0)
            .map(|(_, t)| t.clone())
            .collect()
    }

    /// The piece is finished as its written pattern says (it was imported with notes).
    pub fn from_pattern(&self) -> bool {
        !self.notes.is_empty() || self.own_end
    }
}

/// How far from a seam's curve a stitch still counts as on it, for a project's gauge.
pub fn seam_reach(project: &Project) -> f32 {
    let s = &project.settings;
    (s.stitch_width_mm.max(s.row_height_mm) * 1.5) as f32
}

/// How the piece `p` of `project` is stuffed and finished: as its written pattern says, if it
/// was imported with notes ([`Project::notes`]), else worked out from its rounds.
pub fn piece_finish(project: &Project, p: &PatchPattern) -> PieceFinish {
    let generated = worked_out(project, p);
    let last = p.rounds.len();
    let own: Vec<(usize, String)> = project
        .notes
        .iter()
        .filter(|n| n.patch.as_deref() == Some(p.name.as_str()))
        .map(|n| (n.after_round.min(last), n.text.clone()))
        .collect();
    if own.is_empty() {
        return generated;
    }
    let (end, notes): (Vec<_>, Vec<_>) = own
        .into_iter()
        .partition(|(after, _)| *after == last && last > 0);
    let stuffing = notes
        .iter()
        .find(|(after, t)| *after > 0 && t.to_lowercase().contains("stuff"));
    let end_text = end
        .iter()
        .map(|(_, t)| t.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    let lower = end_text.to_lowercase();
    PieceFinish {
        stuff_after: stuffing.map(|(after, _)| after - 1),
        stuff: stuffing.map_or_else(String::new, |(_, t)| t.clone()),
        closes: if end.is_empty() {
            generated.closes
        } else {
            lower.contains("close") || lower.contains("pull tight")
        },
        tail_cm: tail_in(&lower).unwrap_or(generated.tail_cm),
        own_end: !end.is_empty(),
        end: if end.is_empty() {
            generated.end
        } else {
            end_text
        },
        notes,
    }
}

/// The tail a written line asks for: `leaving a 30 cm tail`.
fn tail_in(lower: &str) -> Option<u32> {
    let at = lower.find(" cm")?;
    let digits: String = lower[..at]
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_digit())
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    digits.parse().ok()
}

/// How the piece is finished, worked out from its rounds and the seams.
fn worked_out(project: &Project, p: &PatchPattern) -> PieceFinish {
    let reach = seam_reach(project);
    let counts: Vec<u32> = p.rounds.iter().map(|r| r.count()).collect();
    let max = counts.iter().copied().max().unwrap_or(0);
    let widest = counts.iter().rposition(|&c| c == max).unwrap_or(0);
    let last = counts.len().saturating_sub(1);
    let last_count = counts.last().copied().unwrap_or(0);
    // (An appliqué sewn onto this piece does not make its edge a seam.)
    let sewn_at_edge = project.seams.iter().any(|s| {
        s.patches.contains(&p.name)
            && !(s.applique && s.patches[0] == p.name)
            && seam_span(p, &s.curve, reach).is_some_and(|sp| sp.along_last_round)
    });
    let closing = last_count * 10 < max * 8;
    let stuff_after = if closing {
        (widest..last)
            .find(|&r| counts[r + 1] * 10 <= max * 7)
            .filter(|&r| r < last)
    } else {
        None
    };
    let stuff = format!(
        "Start stuffing firmly now (after Rnd {}), and keep adding stuffing as the opening narrows.",
        stuff_after.unwrap_or(0) + 1
    );
    let (end, tail_cm, closes) = if closing && !sewn_at_edge && last_count <= 8 {
        (
            format!(
                "Finish stuffing. Fasten off, leaving a {CLOSE_TAIL_CM} cm tail; weave it through the front loops of the last round, pull tight to close the hole, and hide the end inside."
            ),
            CLOSE_TAIL_CM,
            true,
        )
    } else if closing {
        (
            format!(
                "Finish stuffing. Fasten off, leaving a long tail (about {SEW_TAIL_CM} cm) for sewing."
            ),
            SEW_TAIL_CM,
            false,
        )
    } else {
        let stuffing = match depth_ratio(p) {
            d if d < 0.3 => "Do not stuff: it stays flat.",
            d if d < 0.6 => "Stuff it lightly as you sew it on.",
            _ => "Stuff it firmly as you sew it on.",
        };
        (
            format!(
                "Fasten off, leaving a long tail (about {SEW_TAIL_CM} cm) for sewing. {stuffing}"
            ),
            SEW_TAIL_CM,
            false,
        )
    };
    PieceFinish {
        stuff_after,
        stuff,
        end,
        tail_cm,
        closes,
        notes: Vec::new(),
        own_end: false,
    }
}

/// The assembly, step by step: one step per seam (pin and sew, with the rounds it lies
/// over), then weaving in the ends; an imported pattern's own assembly lines (its notes of no
/// piece) after them. Empty for a toy of one piece without seams or such lines.
pub fn assembly_steps(project: &Project) -> Vec<String> {
    let written: Vec<String> = project
        .notes
        .iter()
        .filter(|n| n.patch.is_none())
        .map(|n| n.text.clone())
        .collect();
    if project.seams.is_empty() {
        return written;
    }
    let reach = seam_reach(project);
    let mut steps = Vec::new();
    for seam in &project.seams {
        let find = |name: &str| project.patches.iter().find(|p| p.name == name);
        let (Some(a), Some(b)) = (find(&seam.patches[0]), find(&seam.patches[1])) else {
            steps.push(format!(
                "Sew {} to {} along their shared edge (one of them could not be worked: see the warnings).",
                display_name(&seam.patches[0]),
                display_name(&seam.patches[1])
            ));
            continue;
        };
        let sa = seam_span(a, &seam.curve, reach);
        if seam.applique {
            let on = match &sa {
                Some(span) => span_words(a, span),
                None => display_name(&a.name).to_lowercase(),
            };
            steps.push(format!(
                "Sew the {} flat onto the {on}, where its colour is on the model: pin it, then whip stitch all the way round its last round (Rnd {}).",
                display_name(&b.name).to_lowercase(),
                b.rounds.len()
            ));
            continue;
        }
        let sb = seam_span(b, &seam.curve, reach);
        steps.push(assembly_step(a, sa.as_ref(), b, sb.as_ref()));
    }
    steps.push("Weave in all the ends.".into());
    steps.extend(written);
    steps
}

/// How deep an open piece is for its opening: the distance from its centre (round 1) to the
/// middle of its last round, over the last round's diameter. A flat ear is ~0.2, a half ball
/// 0.5, a limb more than 1.
fn depth_ratio(p: &PatchPattern) -> f64 {
    let centroid = |r: &crate::pattern::Round| {
        let n = r.stitches.len().max(1) as f64;
        let mut c = [0.0f64; 3];
        for s in &r.stitches {
            for (ck, sk) in c.iter_mut().zip(s.pos) {
                *ck += sk as f64 / n;
            }
        }
        c
    };
    let (Some(first), Some(last)) = (p.rounds.first(), p.rounds.last()) else {
        return 0.0;
    };
    let (a, b) = (centroid(first), centroid(last));
    let depth = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
    let radius = last
        .stitches
        .iter()
        .map(|s| {
            (0..3)
                .map(|k| (s.pos[k] as f64 - b[k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum::<f64>()
        / last.stitches.len().max(1) as f64;
    if radius > 0.0 {
        depth / (2.0 * radius)
    } else {
        0.0
    }
}

fn span_words(p: &PatchPattern, s: &SeamSpan) -> String {
    let rounds = if s.first_round == s.last_round {
        format!("round {}", s.first_round)
    } else {
        format!("rounds {}–{}", s.first_round, s.last_round)
    };
    format!(
        "{} over {rounds}, centred on st {} of Rnd {} (counting from the first stitch of the round)",
        display_name(&p.name).to_lowercase(),
        s.centre.1,
        s.centre.0
    )
}

fn last_round_words(p: &PatchPattern) -> String {
    let n = p.rounds.len();
    format!(
        "the last round of the {} (Rnd {n}, {} sts)",
        display_name(&p.name).to_lowercase(),
        p.rounds.last().map_or(0, |r| r.count())
    )
}

/// One assembly instruction for a seam between `a` and `b`, from where it lies on each.
fn assembly_step(
    a: &PatchPattern,
    sa: Option<&SeamSpan>,
    b: &PatchPattern,
    sb: Option<&SeamSpan>,
) -> String {
    let edge = |s: Option<&SeamSpan>| s.is_some_and(|s| s.along_last_round);
    // A piece whose first rounds lie on the seam is sewn on by its closed start (a tube's
    // far end, closed as a filled hole, against the body).
    let at_start =
        |s: Option<&SeamSpan>| s.is_some_and(|s| !s.along_last_round && s.last_round <= 2);
    let by_start = match (at_start(sa), at_start(sb), sa, sb) {
        (true, false, _, Some(span)) => Some((a, b, span)),
        (false, true, Some(span), _) => Some((b, a, span)),
        _ => None,
    };
    if let Some((piece, onto, span)) = by_start {
        return format!(
            "Sew the closed start (Rnd 1) of the {} flat onto the {}.",
            display_name(&piece.name).to_lowercase(),
            span_words(onto, span)
        );
    }
    match (edge(sa), edge(sb)) {
        (true, true) => format!(
            "Sew {} to {}, stitch to stitch; stuff firmly before the gap closes.",
            last_round_words(a),
            last_round_words(b)
        ),
        (true, false) | (false, true) => {
            let (edge_piece, body, span) = if edge(sa) { (a, b, sb) } else { (b, a, sa) };
            match span {
                Some(span) => format!(
                    "Pin {} onto the {}, then sew it on all the way round.",
                    last_round_words(edge_piece),
                    span_words(body, span)
                ),
                None => format!(
                    "Sew {} onto the {} where the model joins them.",
                    last_round_words(edge_piece),
                    display_name(&body.name).to_lowercase()
                ),
            }
        }
        (false, false) => match (sa, sb) {
            (Some(x), Some(y)) => {
                format!("Sew the {} to the {}.", span_words(a, x), span_words(b, y))
            }
            _ => format!(
                "Sew the {} to the {} where the model joins them.",
                display_name(&a.name).to_lowercase(),
                display_name(&b.name).to_lowercase()
            ),
        },
    }
}

/// The safety note the pattern's notes carry when a toy has safety eyes.
pub const SAFETY_EYES_NOTE: &str = "Safety eyes are not safe for children under 3 (a pulled-off eye can be swallowed): for a toy for a child under 3, embroider the eyes instead, in satin stitch with black yarn, where the safety eyes would go.";

/// What a face step is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceStepKind {
    /// Insert the safety eyes: once the rounds around them are worked, before stuffing (the
    /// washers go on from the inside, so it must still be open).
    SafetyEyes,
    /// Embroider a feature: after the piece is fastened off (before it is sewn on).
    Embroidery,
}

/// One step of a piece's face (see [`crate::project::Face`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FaceStep {
    /// Done once this many rounds of the piece are worked (1-based: after Rnd `after_round`).
    /// Safety eyes come before that round's stuffing step, embroidery after the piece's end.
    pub after_round: usize,
    pub kind: FaceStepKind,
    /// What the pattern says (and the follower prompts).
    pub text: String,
}

/// The face steps of piece `p`, in working order: its safety eyes (one step for all of them)
/// and each embroidered feature.
pub fn face_steps(project: &Project, p: &PatchPattern) -> Vec<FaceStep> {
    let mut steps = Vec::new();
    let eyes: Vec<&crate::project::SafetyEye> = project
        .face
        .eyes
        .iter()
        .filter(|e| e.patch == p.name && e.round < p.rounds.len())
        .collect();
    let rounds = p.rounds.len();
    if let Some(highest) = eyes.iter().map(|e| e.round + 1).max() {
        let finish = piece_finish(project, p);
        let after = finish
            .stuff_after
            .map_or(rounds, |s| s + 1)
            .max(highest)
            .min(rounds);
        steps.push(FaceStep {
            after_round: after,
            kind: FaceStepKind::SafetyEyes,
            text: eyes_text(p, &eyes),
        });
    }
    for e in project.face.embroidery.iter().filter(|e| e.patch == p.name) {
        steps.push(FaceStep {
            after_round: rounds,
            kind: FaceStepKind::Embroidery,
            text: embroidery_text(p, e),
        });
    }
    steps
}

fn eyes_text(p: &PatchPattern, eyes: &[&crate::project::SafetyEye]) -> String {
    const COUNTING: &str = "counting from the first stitch of the round";
    let sizes: Vec<u32> = eyes.iter().map(|e| e.size_mm).collect();
    let one_size = sizes.iter().all(|&s| s == sizes[0]);
    let what = match (eyes.len(), one_size) {
        (1, _) => format!("the {} mm safety eye", sizes[0]),
        (_, true) => format!("the {} mm safety eyes", sizes[0]),
        _ => "the safety eyes".to_string(),
    };
    let finish = "Check that they sit level and look right, then push the washers on firmly from the inside, before you stuff.";
    let level = eyes.len() == 2 && eyes[0].round == eyes[1].round;
    if level && one_size {
        let (a, b) = (
            eyes[0].stitch.min(eyes[1].stitch),
            eyes[0].stitch.max(eyes[1].stitch),
        );
        let n = p.rounds[eyes[0].round - 1].stitches.len();
        let apart = (b - a).min(n + a - b);
        return format!(
            "Insert {what} between Rnd {} and {}, {apart} sts apart (above st {a} and st {b} of Rnd {}, {COUNTING}). {finish}",
            eyes[0].round,
            eyes[0].round + 1,
            eyes[0].round
        );
    }
    let each: Vec<String> = eyes
        .iter()
        .map(|e| {
            format!(
                "{}between Rnd {} and {} above st {} of Rnd {}",
                if one_size {
                    String::new()
                } else {
                    format!("a {} mm eye ", e.size_mm)
                },
                e.round,
                e.round + 1,
                e.stitch,
                e.round
            )
        })
        .collect();
    format!("Insert {what}: {} ({COUNTING}). {finish}", each.join("; "))
}

fn embroidery_text(p: &PatchPattern, e: &crate::project::Embroidery) -> String {
    use crate::project::EmbroideryStitch;
    let rounds = if e.rounds[0] == e.rounds[1] {
        format!("Rnd {}", e.rounds[0])
    } else {
        format!("Rnd {}–{}", e.rounds[0], e.rounds[1])
    };
    let piece = display_name(&p.name).to_lowercase();
    let size = format!("about {:.0} × {:.0} mm", e.size_mm[0], e.size_mm[1]);
    match e.stitch {
        EmbroideryStitch::Satin => format!(
            "Embroider the {} in {} yarn (or embroidery floss) on the {piece}, over {rounds}, centred on st {} of Rnd {} (counting from the first stitch of the round): {size}. Work satin stitch: straight stitches side by side across it, close together, until it is covered; hide the ends inside.",
            e.what, e.yarn, e.centre[1], e.centre[0]
        ),
        EmbroideryStitch::Back => format!(
            "Embroider the {} in {} yarn (or embroidery floss) on the {piece}: back stitch from st {} of Rnd {} to st {} of Rnd {} (counting from the first stitch of the round), {:.0} mm long; hide the ends inside.",
            e.what, e.yarn, e.ends[0][1], e.ends[0][0], e.ends[1][1], e.ends[1][0], e.size_mm[0]
        ),
    }
}
