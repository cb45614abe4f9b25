//! How-to texts: what each chart symbol means and how to make it, step by step, in US or UK
//! terms; and which of them matter for the stitch under the cursor.

use super::Terms;
use crate::export::finishing;
use crate::pattern::{Start, StitchKind};
use crate::project::Project;

/// One thing a crocheter may need explained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topic {
    Sc,
    Inc,
    Dec,
    MagicRing,
    Chain {
        base: u32,
    },
    ColourChange {
        from: u16,
        to: u16,
    },
    /// The end of patch `patch`.
    FastenOff {
        patch: usize,
    },
    /// Stuffing patch `patch`, and closing it or leaving it open to sew on.
    Stuffing {
        patch: usize,
    },
}

/// The topics for round `r`, stitch `s` of patch `p`, the stitch itself first.
pub fn topics(project: &Project, p: usize, r: usize, s: usize) -> Vec<Topic> {
    let Some(pattern) = project.patches.get(p) else {
        return Vec::new();
    };
    let Some(stitch) = pattern
        .rounds
        .get(r)
        .and_then(|round| round.stitches.get(s))
    else {
        return Vec::new();
    };
    let mut out = vec![match stitch.kind {
        StitchKind::Sc => Topic::Sc,
        StitchKind::Inc => Topic::Inc,
        StitchKind::Dec => Topic::Dec,
    }];
    if r == 0 {
        out.push(match pattern.start {
            Start::MagicRing => Topic::MagicRing,
            Start::Chain { base, .. } => Topic::Chain { base },
        });
    }
    // The stitch made just before this one, in working order.
    let before = if s > 0 {
        pattern.rounds[r].stitches.get(s - 1)
    } else {
        pattern.rounds[..r]
            .iter()
            .rev()
            .find_map(|round| round.stitches.last())
    };
    if let Some(b) = before
        && b.colour != stitch.colour
    {
        out.push(Topic::ColourChange {
            from: b.colour,
            to: stitch.colour,
        });
    }
    // The pattern's own finishing (the texts `knit3d print` writes).
    let finish = finishing::piece_finish(project, pattern);
    let last_round = pattern.rounds.len() - 1;
    let last_stitch = r == last_round && s + 1 == pattern.rounds[r].stitches.len();
    let stuffing = match finish.stuff_after {
        Some(a) => r >= a,
        None => last_stitch,
    };
    if stuffing {
        out.push(Topic::Stuffing { patch: p });
    }
    if last_stitch {
        out.push(Topic::FastenOff { patch: p });
    }
    out
}

struct Words {
    sc: &'static str,
    sc_name: &'static str,
    dec: &'static str,
    yo: &'static str,
}

fn words(terms: Terms) -> Words {
    match terms {
        Terms::Us => Words {
            sc: "sc",
            sc_name: "single crochet",
            dec: "sc2tog",
            yo: "yarn over",
        },
        Terms::Uk => Words {
            sc: "dc",
            sc_name: "double crochet",
            dec: "dc2tog",
            yo: "yarn round hook",
        },
    }
}

/// A topic's title and its lines of explanation.
pub fn explain(topic: Topic, terms: Terms, project: &Project) -> (String, Vec<String>) {
    let w = words(terms);
    let (sc, name, dec, yo) = (w.sc, w.sc_name, w.dec, w.yo);
    // At the start of a step: "Yarn over, ...".
    let yo_ = capitalise(yo);
    let yarn = |i: u16| {
        project
            .palette
            .get(i as usize)
            .map_or_else(|| format!("yarn {}", i + 1), |y| y.name.clone())
    };
    let tail = project.settings.yarn.tail_cm;
    let finish = |patch: usize| match project.patches.get(patch) {
        Some(p) => finishing::piece_finish(project, p),
        None => finishing::PieceFinish {
            tail_cm: finishing::SEW_TAIL_CM,
            ..Default::default()
        },
    };
    match topic {
        Topic::Sc => (
            format!("X  {name} ({sc})"),
            vec![
                format!("One stitch worked into one stitch of the round below."),
                format!("1. Insert the hook under both loops of the next stitch."),
                format!("2. {yo_}, pull up a loop (2 loops on the hook)."),
                format!("3. {yo_}, pull through both loops."),
                format!("In round 1 the hook goes into the ring or chain instead."),
            ],
        ),
        Topic::Inc => (
            format!("V  increase (inc): 2 {sc} in one stitch"),
            vec![
                format!("Two stitches worked into the same stitch below: the round grows by one."),
                format!("1. Make one {sc} into the next stitch."),
                format!("2. Make a second {sc} into that same stitch."),
                format!("Both count: the round's total includes them."),
            ],
        ),
        Topic::Dec => (
            format!("Λ  decrease (dec, {dec}): one {sc} over two stitches"),
            vec![
                format!("One stitch worked over two stitches below: the round shrinks by one."),
                format!("Invisible decrease (neatest for toys):"),
                format!("1. Insert the hook into the front loop only of the next stitch,"),
                format!(
                    "   then into the front loop only of the stitch after it (3 loops on the hook)."
                ),
                format!("2. {yo_}, pull through the two front loops (2 loops left)."),
                format!("3. {yo_}, pull through both."),
                format!("Standard {dec}: insert into the next stitch, {yo}, pull up a loop;"),
                format!(
                    "insert into the following stitch, {yo}, pull up a loop; {yo}, pull through all 3."
                ),
            ],
        ),
        Topic::MagicRing => (
            "Magic ring: the start of round 1".to_string(),
            vec![
                format!(
                    "1. Wrap the yarn around two fingers, tail end behind, working yarn crossing over it."
                ),
                format!(
                    "2. Insert the hook under the ring, {yo}, pull up a loop; chain 1 (it does not count)."
                ),
                format!("3. Work round 1's stitches into the ring, over both strands."),
                format!("4. Pull the tail to close the ring tight."),
                format!(
                    "Then keep going in a spiral: do not join rounds. A stitch marker in the first"
                ),
                format!("stitch of each round keeps your place."),
            ],
        ),
        Topic::Chain { base } => {
            let one_side = base.div_ceil(2);
            (
                "Chain start: an oval".to_string(),
                vec![
                    format!(
                        "Round 1 is worked around both sides of a foundation chain ({base} stitches in all)."
                    ),
                    format!("1. Make a slip knot and chain {}.", one_side + 1),
                    format!(
                        "2. Starting in the 2nd chain from the hook, work along the chain ({one_side} stitches)."
                    ),
                    format!(
                        "3. Turn the work and go on along the other side of the chain, into the"
                    ),
                    format!(
                        "   remaining loops ({} stitches), back to the start.",
                        base - one_side
                    ),
                    format!("Then carry on in a spiral, with a marker in the first stitch."),
                ],
            )
        }
        Topic::ColourChange { from, to } => (
            format!("Colour change: {} → {}", yarn(from), yarn(to)),
            vec![
                finishing::COLOUR_CHANGE.to_string(),
                format!("Change in the stitch before, so this stitch shows only the new colour:"),
                format!(
                    "1. Work the last {} stitch up to its final {yo} (2 loops on the hook).",
                    yarn(from)
                ),
                format!(
                    "2. Drop {}, {yo} with {} and pull through.",
                    yarn(from),
                    yarn(to)
                ),
                format!(
                    "3. Go on with {}. Leave the old yarn inside the toy if it comes back soon,",
                    yarn(to)
                ),
                format!(
                    "   else cut it leaving a {tail:.0} cm tail and knot the tails together inside."
                ),
            ],
        ),
        Topic::FastenOff { patch } => {
            let f = finish(patch);
            (
                "Fasten off: the last stitch".to_string(),
                vec![
                    format!("1. Slip stitch into the next stitch for a smooth edge."),
                    format!("2. Cut the yarn, leaving a {} cm tail.", f.tail_cm),
                    format!(
                        "3. {yo_} and pull the tail right through the loop on the hook; pull tight."
                    ),
                    f.end,
                ],
            )
        }
        Topic::Stuffing { patch } => {
            let f = finish(patch);
            let mut lines = Vec::new();
            if f.stuff_after.is_some() {
                lines.push(f.stuff);
                lines.push("Use small tufts of fibrefill, shaping as you go, before the opening gets too small for your fingers.".to_string());
            }
            lines.push(f.end);
            if f.closes {
                lines.push("To close: thread the tail on a tapestry needle, pass it through the front loop of each remaining stitch and pull like a drawstring; push the needle through the toy and out, pull, and cut the tail close.".to_string());
                ("Stuffing and closing".to_string(), lines)
            } else {
                lines.push("This piece stays open: pin it in place and whip stitch through both edges all round (see the assembly).".to_string());
                ("Stuffing and sewing on".to_string(), lines)
            }
        }
    }
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;

    #[test]
    fn topics_follow_the_stitch() {
        let p = samples::ball_project();
        assert_eq!(topics(&p, 0, 0, 0), [Topic::Sc, Topic::MagicRing]);
        assert_eq!(topics(&p, 0, 1, 3), [Topic::Inc]);
        // Round 3 starts in the second yarn.
        assert_eq!(
            topics(&p, 0, 2, 0),
            [Topic::Sc, Topic::ColourChange { from: 0, to: 1 }]
        );
        let last = p.patches[0].rounds[7].stitches.len() - 1;
        assert_eq!(
            topics(&p, 0, 7, last),
            [
                Topic::Dec,
                Topic::Stuffing { patch: 0 },
                Topic::FastenOff { patch: 0 }
            ]
        );
        // Stuffing is explained from the round the pattern starts it on.
        let from = finishing::piece_finish(&p, &p.patches[0])
            .stuff_after
            .unwrap();
        assert!(topics(&p, 0, from, 0).contains(&Topic::Stuffing { patch: 0 }));
        assert!(!topics(&p, 0, from - 1, 0).contains(&Topic::Stuffing { patch: 0 }));
        assert_eq!(topics(&p, 1, 0, 0), [Topic::Sc, Topic::Chain { base: 8 }]);
        // The arm ends wide open: it is sewn on, not closed.
        let last = p.patches[1].rounds[5].stitches.len() - 1;
        assert_eq!(
            topics(&p, 1, 5, last),
            [
                Topic::Dec,
                Topic::Stuffing { patch: 1 },
                Topic::FastenOff { patch: 1 }
            ]
        );
        assert!(topics(&p, 9, 0, 0).is_empty());
    }

    #[test]
    fn finishing_texts_are_the_printed_ones() {
        let p = samples::ball_project();
        let printed =
            crate::export::written_pattern(&p, Terms::Us, crate::export::TextFormat::Text);
        for patch in 0..2 {
            for topic in [Topic::FastenOff { patch }, Topic::Stuffing { patch }] {
                let (_, lines) = explain(topic, Terms::Us, &p);
                let f = finishing::piece_finish(&p, &p.patches[patch]);
                assert!(lines.contains(&f.end), "{topic:?}: {lines:?}");
                assert!(printed.contains(&f.end), "{}", f.end);
                for l in &lines {
                    assert!(!l.contains("30 cm") && !l.contains("lightly,"), "{l}");
                }
            }
        }
    }

    #[test]
    fn terms_change_the_words() {
        let p = samples::ball_project();
        let (us, _) = explain(Topic::Sc, Terms::Us, &p);
        let (uk, lines) = explain(Topic::Sc, Terms::Uk, &p);
        assert!(us.contains("single crochet (sc)"));
        assert!(uk.contains("double crochet (dc)"));
        assert!(lines.iter().any(|l| l.contains("Yarn round hook")));
        let (title, lines) = explain(Topic::Chain { base: 8 }, Terms::Us, &p);
        assert!(title.starts_with("Chain"));
        assert!(lines.iter().any(|l| l.contains("chain 5")));
    }
}
