//! The technical editor: every round's parts expanded to stitches against the round below,
//! checked against the count the pattern states and against what the round below provides
//! (DESIGN.md §3, workable), naming the line.

use crate::pattern::StitchKind;
use crate::pipeline::MAX_STITCHES;
use crate::stitch::MAX_ROUND;

use super::ImportError;
use super::parse::{Part, PieceText, RoundText, StartText, Times, label_of};

/// A round read back from its written form: its stitches in working order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ParsedRound {
    /// The stitch kinds, in working order.
    pub stitches: Vec<StitchKind>,
    /// `(index of the first stitch in the new colour, colour name)` for every colour change.
    pub colour_changes: Vec<(usize, String)>,
    /// Worked into a magic ring.
    pub magic_ring: bool,
    /// The total the pattern states.
    pub count: Option<u32>,
}

impl ParsedRound {
    pub fn makes(&self) -> u32 {
        self.stitches.iter().map(|k| k.makes()).sum()
    }

    pub fn consumes(&self) -> u32 {
        self.stitches.iter().map(|&k| StitchKind::into(k)).sum()
    }
}

/// Loops the start gives round 1: `None` for a magic ring (round 1 makes what it says).
pub fn start_loops(start: &StartText) -> Option<u32> {
    match start {
        StartText::Chain { chains, loops } => Some(loops.unwrap_or(2 * chains.saturating_sub(1))),
        StartText::MagicRing | StartText::Unsaid => None,
    }
}

/// Checks and expands every round of a piece (ranges into single rounds). With `lenient`, a
/// round that cannot be read or does not add up becomes a note in `warnings` and a stand-in
/// round of the right count (sc, with incs or decs spread evenly), so the rounds above it can
/// still be checked and followed.
pub fn check_piece(
    piece: &PieceText,
    lenient: bool,
    warnings: &mut Vec<String>,
) -> Result<Vec<ParsedRound>, ImportError> {
    let mut out: Vec<ParsedRound> = Vec::new();
    let chain = matches!(piece.start, StartText::Chain { .. });
    let mut total = 0usize;
    for text in &piece.rounds {
        for r in text.first..=text.last {
            if total > MAX_STITCHES as usize {
                return Err(ImportError::Structure {
                    line: text.line,
                    message: format!("more than {MAX_STITCHES} stitches in one piece"),
                });
            }
            let provides = if r == 1 {
                start_loops(&piece.start)
            } else {
                out.last().map(ParsedRound::makes)
            };
            match check_round(text, r, provides, chain && r == 1, &piece.start) {
                Ok(round) => out.push(round),
                Err(e) if lenient => {
                    warnings.push(e.to_string());
                    out.push(stand_in(text, provides));
                }
                Err(e) => return Err(e),
            }
            total += out.last().map_or(0, |r| r.stitches.len());
        }
    }
    Ok(out)
}

fn check_round(
    text: &RoundText,
    r: usize,
    provides: Option<u32>,
    chain_round: bool,
    start: &StartText,
) -> Result<ParsedRound, ImportError> {
    let label = label_of(r, r);
    if let Some(reason) = &text.unread {
        return Err(ImportError::Unreadable {
            line: text.line,
            label,
            words: text.text.clone(),
            reason: reason.clone(),
        });
    }
    let mut round = ParsedRound {
        magic_ring: r == 1 && provides.is_none(),
        count: text.count,
        ..ParsedRound::default()
    };
    expand(&text.parts, provides, text.count, chain_round, &mut round).map_err(|reason| {
        ImportError::Round {
            line: text.line,
            label: label.clone(),
            reason,
        }
    })?;
    if round.stitches.is_empty() {
        return Err(ImportError::Round {
            line: text.line,
            label,
            reason: "no stitches".into(),
        });
    }
    let made = round.makes();
    if let Some(stated) = text.count
        && stated != made
    {
        return Err(ImportError::Count {
            line: text.line,
            label,
            made,
            stated,
        });
    }
    if let Some(p) = provides {
        let consumes = round.consumes();
        if consumes != p {
            let below = if r == 1 {
                match start {
                    StartText::Chain { chains, .. } => format!("the chain (ch {chains}) gives"),
                    _ => "the start gives".into(),
                }
            } else {
                format!("Rnd {} made", r - 1)
            };
            return Err(ImportError::Below {
                line: text.line,
                label,
                consumes,
                provides: p,
                below,
            });
        }
    }
    Ok(round)
}

/// What a list of parts consumes and makes when every `around` is worked zero times, and how
/// many `around`s it has.
fn measure(parts: &[Part]) -> Result<(u32, u32, usize), String> {
    let (mut into, mut makes, mut arounds) = (0u32, 0u32, 0usize);
    // Sums and products checked against the largest round (no overflow on any count).
    let add = |total: &mut u32, each: u32, times: u32| -> Result<(), String> {
        *total = each
            .checked_mul(times)
            .and_then(|x| total.checked_add(x))
            .filter(|&t| t as usize <= MAX_ROUND)
            .ok_or_else(|| format!("more than {MAX_ROUND} stitches in one round"))?;
        Ok(())
    };
    for part in parts {
        match part {
            Part::Run(k, n) => {
                add(&mut into, StitchKind::into(*k), *n)?;
                add(&mut makes, k.makes(), *n)?;
            }
            Part::Around(_) => arounds += 1,
            Part::Many { sc, times } => {
                add(&mut into, 2, *times)?;
                add(&mut makes, *sc, *times)?;
            }
            Part::Repeat(unit, Times::N(n)) => {
                let (i, m, a) = measure(unit)?;
                if a > 0 {
                    return Err("\"around\" inside a repeat".into());
                }
                add(&mut into, i, *n)?;
                add(&mut makes, m, *n)?;
            }
            Part::Repeat(unit, Times::Around) => {
                let (_, _, a) = measure(unit)?;
                if a > 0 {
                    return Err("\"around\" inside a repeat".into());
                }
                arounds += 1;
            }
            Part::Colour(_) => {}
        }
    }
    Ok((into, makes, arounds))
}

/// Expands the parts into `round`'s stitches. An `around` takes what is left of the round
/// below (or, in a magic ring, what is left of the stated count).
pub(crate) fn expand(
    parts: &[Part],
    provides: Option<u32>,
    count: Option<u32>,
    chain_round: bool,
    round: &mut ParsedRound,
) -> Result<(), String> {
    let (into, makes, arounds) = measure(parts)?;
    if arounds > 1 {
        return Err("more than one \"around\" in a round".into());
    }
    // How many times the one `around` is worked, per unit it consumes (or makes, in a ring).
    let left = match (arounds, provides, count) {
        (0, _, _) => None,
        (_, Some(p), _) => Some((
            p.checked_sub(into)
                .ok_or("more stitches than the round below has before \"around\"")?,
            true,
        )),
        (_, None, Some(c)) => Some((
            c.checked_sub(makes)
                .ok_or("more stitches than the count before \"around\"")?,
            false,
        )),
        (_, None, None) => return Err("\"around\" in round 1 without the round's count".into()),
    };
    let times_for = |unit_into: u32, unit_makes: u32| -> Result<u32, String> {
        let (left, by_into) = left.unwrap_or((0, true));
        let per = if by_into { unit_into } else { unit_makes };
        if per == 0 || left % per != 0 {
            return Err(format!(
                "\"around\" does not fit: {left} stitches left for a repeat of {per}"
            ));
        }
        Ok(left / per)
    };
    push_parts(parts, chain_round, &times_for, round)
}

fn push_parts(
    parts: &[Part],
    chain_round: bool,
    times_for: &dyn Fn(u32, u32) -> Result<u32, String>,
    round: &mut ParsedRound,
) -> Result<(), String> {
    for part in parts {
        match part {
            Part::Run(k, n) => round.stitches.extend(std::iter::repeat_n(*k, *n as usize)),
            Part::Around(k) => {
                let n = times_for(StitchKind::into(*k), k.makes())?;
                round.stitches.extend(std::iter::repeat_n(*k, n as usize));
            }
            Part::Many { sc, times } => {
                if !chain_round {
                    return Err(format!(
                        "{sc} sc in one stitch is not sc, inc or dec: knit3d works only those (it reads it only at the turn of a foundation chain)"
                    ));
                }
                let pair: &[StitchKind] = match sc {
                    3 => &[StitchKind::Sc, StitchKind::Inc],
                    _ => &[StitchKind::Inc, StitchKind::Inc],
                };
                for _ in 0..*times {
                    round.stitches.extend_from_slice(pair);
                }
            }
            Part::Repeat(unit, times) => {
                let n = match times {
                    Times::N(n) => *n,
                    Times::Around => {
                        let (i, m, _) = measure(unit)?;
                        times_for(i, m)?
                    }
                };
                for _ in 0..n {
                    push_parts(unit, chain_round, times_for, round)?;
                }
            }
            Part::Colour(name) => {
                round
                    .colour_changes
                    .retain(|(at, _)| *at != round.stitches.len());
                round
                    .colour_changes
                    .push((round.stitches.len(), name.clone()));
            }
        }
    }
    Ok(())
}

/// A round of the stated count (or the count below) worked evenly from what the round below
/// provides: sc with incs or decs spread evenly. Keeps the piece workable around a round that
/// could not be read.
fn stand_in(text: &RoundText, provides: Option<u32>) -> ParsedRound {
    let mut round = ParsedRound {
        count: text.count,
        ..ParsedRound::default()
    };
    let Some(below) = provides else {
        round.magic_ring = true;
        round.stitches = vec![StitchKind::Sc; text.count.unwrap_or(6).max(1) as usize];
        return round;
    };
    let below = below.max(1);
    let want = text
        .count
        .unwrap_or(below)
        .clamp(below.div_ceil(2), below * 2);
    round.stitches = spread(below, want);
    round
}

/// From `below` stitches to `want` (within half to double): sc with incs or decs spread evenly.
pub fn spread(below: u32, want: u32) -> Vec<StitchKind> {
    let (kind, changes, total) = if want >= below {
        (StitchKind::Inc, want - below, below)
    } else {
        (StitchKind::Dec, below - want, want)
    };
    let (total, changes) = (total as usize, changes as usize);
    (0..total)
        .map(|i| {
            if i * changes / total != (i + 1) * changes / total {
                kind
            } else {
                StitchKind::Sc
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::parse::{TermsChoice, parse_pattern};

    fn rounds(text: &str) -> Result<Vec<ParsedRound>, ImportError> {
        let p = parse_pattern(text, TermsChoice::Auto, false)?;
        check_piece(&p.pieces[0], false, &mut Vec::new())
    }

    #[test]
    fn a_ball_adds_up() {
        let r = rounds(
            "Rnd 1: 6 sc in MR (6)\nRnd 2: inc x6 (12)\nRnd 3: (sc, inc) x6 (18)\nRnds 4-6: sc around (18)\nRnd 7: (sc, dec) x6 (12)\nRnd 8: dec around (6)",
        )
        .unwrap();
        let counts: Vec<u32> = r.iter().map(ParsedRound::makes).collect();
        assert_eq!(counts, [6, 12, 18, 18, 18, 18, 12, 6]);
        assert!(r[0].magic_ring);
    }

    #[test]
    fn a_wrong_count_names_the_line() {
        let e = rounds("Head\nRnd 1: 6 sc in MR (6)\nRnd 2: inc x6 (12)\nRnd 3: (sc, inc) x6 (18)\nRnd 4: (2 sc, inc) x6, sc (24)")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 5, Rnd 4: the stitches make 25, the pattern says (24)"
        );
        let e = rounds("Rnd 1: 6 sc in MR (6)\nRnd 2: (sc, inc) x6 (18)").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2, Rnd 2: the stitches are worked into 12 stitches, but Rnd 1 made 6"
        );
    }

    #[test]
    fn a_chain_turns_at_both_ends() {
        let r = rounds("Ch 7.\nRnd 1: sc in 2nd ch from hook, sc 4, 3 sc in last ch, sc 4, 2 sc in last ch (14)\nRnd 2: sc around (14)")
            .unwrap();
        assert_eq!(r[0].consumes(), 12);
        assert_eq!(r[0].makes(), 14);
        assert_eq!(r[1].stitches.len(), 14);
    }

    #[test]
    fn around_fills_what_is_left() {
        let r = rounds(
            "Rnd 1: 6 sc in MR (6)\nRnd 2: inc around (12)\nRnd 3: sc 2, dec, sc around (11)",
        )
        .unwrap();
        assert_eq!(r[1].stitches, vec![StitchKind::Inc; 6]);
        assert_eq!(r[2].makes(), 11);
    }

    #[test]
    fn spread_is_even_and_workable() {
        for (below, want) in [(6, 12), (12, 18), (18, 12), (10, 10), (7, 13)] {
            let k = spread(below, want);
            assert_eq!(k.iter().map(|&k| StitchKind::into(k)).sum::<u32>(), below);
            assert_eq!(k.iter().map(|k| k.makes()).sum::<u32>(), want);
        }
    }
}
