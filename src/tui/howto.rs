//! How-to texts: what each chart symbol means and how to make it, step by step, in US or UK
//! terms; and which of them matter for the stitch under the cursor.

use super::Terms;
use crate::pattern::{Start, StitchKind};
use crate::project::Project;

/// One thing a crocheter may need explained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topic {
    Sc,
    Inc,
    Dec,
    MagicRing,
    Chain { base: u32 },
    ColourChange { from: u16, to: u16 },
    FastenOff,
    StuffAndClose { closes: bool },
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
    let last_round = pattern.rounds.len() - 1;
    let closes = pattern.rounds[last_round].count() <= 8 && pattern.rounds.len() > 2;
    if r + 3 > last_round && closes {
        out.push(Topic::StuffAndClose { closes });
    }
    if r == last_round && s + 1 == pattern.rounds[r].stitches.len() {
        out.push(Topic::FastenOff);
        if !closes {
            out.push(Topic::StuffAndClose { closes });
        }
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
        Topic::FastenOff => (
            "Fasten off: the last stitch".to_string(),
            vec![
                format!("1. Slip stitch into the next stitch for a smooth edge."),
                format!(
                    "2. Cut the yarn, leaving a {tail:.0} cm tail (longer if you will sew with it)."
                ),
                format!(
                    "3. {yo_} and pull the tail right through the loop on the hook; pull tight."
                ),
            ],
        ),
        Topic::StuffAndClose { closes: true } => (
            "Stuffing and closing".to_string(),
            vec![
                format!("Stuff firmly before the opening gets too small for your fingers,"),
                format!(
                    "a few rounds before the end: small tufts of fibrefill, shaping as you go."
                ),
                format!(
                    "After fastening off, thread the tail on a tapestry needle and pass it through"
                ),
                format!(
                    "the front loop of each remaining stitch; pull like a drawstring to close."
                ),
                format!("Push the needle through the toy and out, pull, and cut the tail close."),
            ],
        ),
        Topic::StuffAndClose { closes: false } => (
            "Stuffing and sewing on".to_string(),
            vec![
                format!("This patch stays open: it is sewn onto another one."),
                format!("Leave a long tail (about 30 cm) when fastening off, stuff lightly,"),
                format!("pin it in place and whip stitch through both edges all round."),
            ],
        ),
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
                Topic::StuffAndClose { closes: true },
                Topic::FastenOff
            ]
        );
        assert_eq!(topics(&p, 1, 0, 0), [Topic::Sc, Topic::Chain { base: 8 }]);
        // The arm ends wide open: it is sewn on, not closed.
        let last = p.patches[1].rounds[5].stitches.len() - 1;
        assert_eq!(
            topics(&p, 1, 5, last),
            [
                Topic::Dec,
                Topic::FastenOff,
                Topic::StuffAndClose { closes: false }
            ]
        );
        assert!(topics(&p, 9, 0, 0).is_empty());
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
