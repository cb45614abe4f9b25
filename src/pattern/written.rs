//! The written form of a round, as published amigurumi patterns print it.
//!
//! * [`round_instructions`]: one round → `[sc 3, inc] x6 (30)`; repeats folded to their
//!   shortest true form, starting where the round starts (folding never reorders stitches).
//! * [`round_instructions_coloured`]: the same with `change to NAME` where the yarn changes.
//!
//! Reading written rounds back is [`crate::import`]'s job (it reads published dialects too).
//!
//! US terms by default; UK terms write the same stitches with UK names (US sc = UK dc,
//! sc2tog = dc2tog).

use super::{Round, StitchKind};

/// What follows the toy's name in a written pattern's title line (`Teddy — amigurumi crochet
/// pattern`); `import` reads the name back off it.
pub const TITLE_SUFFIX: &str = " — amigurumi crochet pattern";

/// Which crochet terms to write.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Terms {
    #[default]
    Us,
    Uk,
}

impl Terms {
    /// The abbreviation of a stitch in these terms.
    pub fn name(self, kind: StitchKind) -> &'static str {
        match (self, kind) {
            (Terms::Us, StitchKind::Sc) => "sc",
            (Terms::Uk, StitchKind::Sc) => "dc",
            (_, StitchKind::Inc) => "inc",
            (Terms::Us, StitchKind::Dec) => "sc2tog",
            (Terms::Uk, StitchKind::Dec) => "dc2tog",
        }
    }

    /// What the abbreviation means, for a pattern's abbreviation list.
    pub fn meaning(self, kind: StitchKind) -> &'static str {
        match (self, kind) {
            (Terms::Us, StitchKind::Sc) => "single crochet",
            (Terms::Uk, StitchKind::Sc) => "double crochet (US single crochet)",
            (Terms::Us, StitchKind::Inc) => "increase: 2 sc in the same stitch",
            (Terms::Uk, StitchKind::Inc) => "increase: 2 dc in the same stitch",
            (Terms::Us, StitchKind::Dec) => {
                "decrease: sc 2 stitches together (the invisible decrease works well)"
            }
            (Terms::Uk, StitchKind::Dec) => {
                "decrease: dc 2 stitches together (the invisible decrease works well)"
            }
        }
    }

    /// "US" or "UK".
    pub fn label(self) -> &'static str {
        match self {
            Terms::Us => "US",
            Terms::Uk => "UK",
        }
    }
}

/// One item of a written round: a run of one stitch (`sc 3`, `inc x2`) or a bracketed repeat
/// of runs (`[sc 2, inc] x6`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Item {
    Run(StitchKind, u32),
    Repeat(Vec<(StitchKind, u32)>, u32),
}

impl Item {
    /// The stitch kinds this item stands for, in order.
    pub fn expand(&self, out: &mut Vec<StitchKind>) {
        match self {
            Item::Run(k, n) => out.extend(std::iter::repeat_n(*k, *n as usize)),
            Item::Repeat(unit, times) => {
                for _ in 0..*times {
                    for (k, n) in unit {
                        out.extend(std::iter::repeat_n(*k, *n as usize));
                    }
                }
            }
        }
    }

    pub fn write(&self, terms: Terms) -> String {
        match self {
            Item::Run(k, n) => run_text(*k, *n, terms),
            Item::Repeat(unit, times) => {
                let inner: Vec<String> =
                    unit.iter().map(|(k, n)| run_text(*k, *n, terms)).collect();
                format!("[{}] x{times}", inner.join(", "))
            }
        }
    }
}

fn run_text(kind: StitchKind, n: u32, terms: Terms) -> String {
    let name = terms.name(kind);
    match (kind, n) {
        (_, 1) => name.to_string(),
        (StitchKind::Sc, n) => format!("{name} {n}"),
        (_, n) => format!("{name} x{n}"),
    }
}

/// Run-length encoding of a sequence of kinds.
fn runs(kinds: &[StitchKind]) -> Vec<(StitchKind, u32)> {
    let mut out: Vec<(StitchKind, u32)> = Vec::new();
    for &k in kinds {
        match out.last_mut() {
            Some((last, n)) if *last == k => *n += 1,
            _ => out.push((k, 1)),
        }
    }
    out
}

/// Folds a sequence of stitches into the shortest written form: runs and bracketed repeats,
/// in the order given (the written form starts where the round starts).
///
/// Input: the kinds in working order. Output: items whose expansion is exactly the input.
/// "Shortest" is the length of the written text (US terms, with a small penalty for units that
/// read awkwardly), ties broken by fewer items.
/// A dynamic programme over prefixes: each step appends either a run of one kind or a repeat
/// `[unit] xk` (k ≥ 2, a unit of at least two runs) of a periodic stretch.
pub fn fold(kinds: &[StitchKind]) -> Vec<Item> {
    let n = kinds.len();
    if n == 0 {
        return Vec::new();
    }
    // same[p][j]: how many consecutive k ≥ j have kinds[k] == kinds[k + p]: the stretch
    // kinds[j..j+p+same] has period p. Rounds are at most a few hundred stitches, so the
    // n²/2 table is small.
    let max_p = n / 2;
    let mut same: Vec<Vec<u32>> = vec![Vec::new(); max_p + 1];
    for (p, row) in same.iter_mut().enumerate().skip(1) {
        let mut v = vec![0u32; n - p + 1];
        for j in (0..n - p).rev() {
            v[j] = if kinds[j] == kinds[j + p] {
                v[j + 1] + 1
            } else {
                0
            };
        }
        *row = v;
    }
    // same_kind[j]: length of the run of equal kinds starting at j.
    let mut same_kind = vec![1u32; n];
    for j in (0..n - 1).rev() {
        if kinds[j] == kinds[j + 1] {
            same_kind[j] = same_kind[j + 1] + 1;
        }
    }
    // divisors[len]: the divisors of len from 2 to len / 2, ascending (a sieve: about n log n).
    let mut divisors: Vec<Vec<u32>> = vec![Vec::new(); n + 1];
    for p in 2..=max_p {
        for len in (2 * p..=n).step_by(p) {
            divisors[len].push(p as u32);
        }
    }

    // The candidates' costs ([`item_cost`]) without writing them each time: a run's by its
    // kind and length, a repeat's by where its unit starts and its period (the unit is the
    // same) — written once, with two repeats, and the count's other digits added.
    type Costs =
        std::collections::HashMap<(usize, usize), Option<usize>, foldhash::fast::FixedState>;
    let mut run_costs: Costs = Costs::default();
    let mut unit_costs: Costs = Costs::default();
    let digits = |t: usize| t.to_string().len();
    // best[i]: (cost, items, start, period) for the prefix kinds[..i]: the last item covers
    // kinds[start..i], a run (period 0) or a repeat of the unit kinds[start..start+period].
    let mut best: Vec<(usize, usize, usize, usize)> = vec![(0, 0, 0, 0); n + 1];
    for i in 1..=n {
        let mut choice: Option<(usize, usize, usize, usize)> = None;
        let mut consider = |j: usize, period: usize, item: usize| {
            let (c0, k0, _, _) = best[j];
            let (c, k) = (c0 + item, k0 + 1);
            if choice.is_none_or(|(bc, bk, _, _)| (c, k) < (bc, bk)) {
                choice = Some((c, k, j, period));
            }
        };
        for j in (0..i).rev() {
            let len = i - j;
            // A run of one kind.
            if same_kind[j] as usize >= len {
                let cost = run_costs
                    .entry((kinds[j] as usize, len))
                    .or_insert_with(|| Some(item_cost(&Item::Run(kinds[j], len as u32))))
                    .expect("a run always has a cost");
                consider(j, 0, cost);
            }
            // A repeat of period p, at least twice: p divides len (ascending, as a count
            // from 2 to len / 2 would find them).
            for &p in &divisors[len] {
                let p = p as usize;
                if same[p][j] as usize + p < len {
                    continue;
                }
                // None: a unit of one run is a run, not a repeat.
                let twice = unit_costs.entry((j, p)).or_insert_with(|| {
                    let unit = runs(&kinds[j..j + p]);
                    (unit.len() >= 2).then(|| item_cost(&Item::Repeat(unit, 2)))
                });
                let Some(twice) = *twice else {
                    continue;
                };
                let whole = if len == n {
                    whole_unit_bonus(kinds[j], kinds[j + p - 1])
                } else {
                    0
                };
                consider(j, p, twice + digits(len / p) - 1 - whole);
            }
        }
        let (c, k, j, period) = choice.expect("a run of length 1 is always possible");
        best[i] = (c, k, j, period);
    }
    let mut items = Vec::new();
    let mut i = n;
    while i > 0 {
        let (_, _, j, period) = best[i];
        items.push(if period == 0 {
            Item::Run(kinds[j], (i - j) as u32)
        } else {
            Item::Repeat(runs(&kinds[j..j + period]), ((i - j) / period) as u32)
        });
        i = j;
    }
    items.reverse();
    items
}

const SEP: usize = 2; // ", "

/// What an item costs in [`fold`]: its written length (US terms) and a separator, and for a
/// repeat a little more when it reads awkwardly. Crocheters read `[sc 2, inc]` more easily
/// than its rotations: a unit that begins and ends with the same stitch splits a run across
/// repeats (`[sc, inc, sc] x5`), and one that begins with the shaping stitch is less usual,
/// so both cost a little more than their text.
fn item_cost(item: &Item) -> usize {
    let text = item.write(Terms::Us).len() + SEP;
    match item {
        Item::Repeat(unit, _) => {
            let first = unit[0].0;
            let last = unit[unit.len() - 1].0;
            text + if first == last { SPLIT_RUN } else { 0 }
                + if first != StitchKind::Sc { 1 } else { 0 }
        }
        Item::Run(..) => text,
    }
}

/// What [`item_cost`]'s split-run penalty gives back when one repeat is the whole stretch
/// folded (a whole round, or all of it between colour changes): a designer writes
/// `[sc, inc, sc 3] x2 (12)`, one clean repeat, rather than `sc, inc, sc 4, inc, sc 3`; only
/// beside other items does a unit that splits a run read worse than the runs written out.
fn whole_unit_bonus(first: StitchKind, last: StitchKind) -> usize {
    if first == last { SPLIT_RUN } else { 0 }
}

/// [`item_cost`]'s penalty for a repeat whose unit begins and ends with the same stitch.
const SPLIT_RUN: usize = 8;

/// True when the round is worked into a magic ring (every stitch has `into` 0).
fn in_magic_ring(round: &Round) -> bool {
    !round.stitches.is_empty() && round.stitches.iter().all(|s| s.into == 0)
}

/// One instruction of a written round (`sc 3`, `[sc, inc] x6`, `change to beige`) and the
/// stitches it stands for, so a follower can show which instruction a stitch belongs to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    pub text: String,
    /// The stitches it covers, 0-based in working order; empty for a colour change.
    pub stitches: std::ops::Range<usize>,
    /// For a bracketed repeat: the stitches in one repeat and the number of repeats.
    pub repeat: Option<(usize, u32)>,
}

impl Item {
    /// Stitches this item stands for.
    fn len(&self) -> usize {
        match self {
            Item::Run(_, n) => *n as usize,
            Item::Repeat(unit, times) => {
                unit.iter().map(|(_, n)| *n as usize).sum::<usize>() * *times as usize
            }
        }
    }
}

/// The stitches `kinds` (the first at stitch `offset` of its round) as written parts, without
/// the count.
fn body_parts(
    kinds: &[StitchKind],
    offset: usize,
    magic_ring: bool,
    whole_round: bool,
    terms: Terms,
) -> Vec<Part> {
    let whole = |text: String| {
        vec![Part {
            text,
            stitches: offset..offset + kinds.len(),
            repeat: None,
        }]
    };
    let all_sc = !kinds.is_empty() && kinds.iter().all(|&k| k == StitchKind::Sc);
    if magic_ring && all_sc {
        return whole(format!(
            "{} {} in magic ring",
            kinds.len(),
            terms.name(StitchKind::Sc)
        ));
    }
    if !magic_ring && whole_round && all_sc {
        return whole(format!("{} in each st around", terms.name(StitchKind::Sc)));
    }
    let mut parts = Vec::new();
    let mut at = offset;
    for item in fold(kinds) {
        let n = item.len();
        let repeat = match &item {
            Item::Repeat(_, times) => Some((n / *times as usize, *times)),
            Item::Run(..) => None,
        };
        parts.push(Part {
            text: item.write(terms),
            stitches: at..at + n,
            repeat,
        });
        at += n;
    }
    if magic_ring && let Some(first) = parts.first_mut() {
        first.text = format!("in magic ring: {}", first.text);
    }
    parts
}

/// The stitches of a round (or part of one) written out, without the count.
fn body_text(kinds: &[StitchKind], magic_ring: bool, whole_round: bool, terms: Terms) -> String {
    join(&body_parts(kinds, 0, magic_ring, whole_round, terms))
}

/// The parts' texts, comma separated (as [`round_instructions_coloured`] joins them).
pub fn join(parts: &[Part]) -> String {
    parts
        .iter()
        .map(|p| p.text.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// One round written out: `[sc 3, inc] x6 (30)`, `6 sc in magic ring (6)`,
/// `sc in each st around (36)`; the round's total in parentheses. Colours are not mentioned
/// (see [`round_instructions_coloured`]). A round worked into a magic ring is recognised by
/// its stitches' `into` of 0.
pub fn round_instructions(round: &Round, terms: Terms) -> String {
    let kinds: Vec<StitchKind> = round.stitches.iter().map(|s| s.kind).collect();
    format!(
        "{} ({})",
        body_text(&kinds, in_magic_ring(round), true, terms),
        round.count()
    )
}

/// One round written out with its colour changes: `change to NAME` wherever the yarn changes,
/// including at the start of the round when it differs from `current` (the colour the previous
/// round ended in; `None` for the first round, whose colour the pattern names before it).
/// `names[i]` is the name of palette colour `i`. Repeats are folded within each stretch of one
/// colour, so a change always falls between items.
pub fn round_instructions_coloured(
    round: &Round,
    terms: Terms,
    names: &[String],
    current: Option<u16>,
) -> String {
    format!(
        "{} ({})",
        join(&round_parts(round, terms, names, current)),
        round.count()
    )
}

/// The parts of [`round_instructions_coloured`] (without the count), each with the stitches
/// it stands for.
pub fn round_parts(
    round: &Round,
    terms: Terms,
    names: &[String],
    current: Option<u16>,
) -> Vec<Part> {
    let magic = in_magic_ring(round);
    let mut parts: Vec<Part> = Vec::new();
    let mut current = current;
    let mut i = 0;
    let stitches = &round.stitches;
    let whole_single = stitches
        .first()
        .is_some_and(|f| stitches.iter().all(|s| s.colour == f.colour));
    while i < stitches.len() {
        let colour = stitches[i].colour;
        let mut j = i;
        while j < stitches.len() && stitches[j].colour == colour {
            j += 1;
        }
        if current.is_some_and(|c| c != colour) {
            parts.push(Part {
                text: format!("change to {}", colour_name(names, colour)),
                stitches: i..i,
                repeat: None,
            });
        }
        current = Some(colour);
        let kinds: Vec<StitchKind> = stitches[i..j].iter().map(|s| s.kind).collect();
        let mut body = body_parts(
            &kinds,
            i,
            magic && i == 0 && whole_single,
            whole_single,
            terms,
        );
        if magic && !whole_single && i == 0 {
            // Several colours inside a magic ring: say it once, before the first stitches.
            if let Some(first) = body.first_mut() {
                first.text = format!("in magic ring: {}", first.text);
            }
        }
        parts.extend(body);
        i = j;
    }
    parts
}

/// The name a pattern uses for palette colour `i` (`colour 3` when the palette lacks it).
pub fn colour_name(names: &[String], i: u16) -> String {
    names
        .get(i as usize)
        .cloned()
        .unwrap_or_else(|| format!("colour {i}"))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// [`fold`] as first written: every candidate written out to be costed, every period
    /// tried. The fast one must choose exactly as it does.
    fn fold_by_writing(kinds: &[StitchKind]) -> Vec<Item> {
        let n = kinds.len();
        let mut best: Vec<Option<(usize, usize, usize, Item)>> = vec![None; n + 1];
        let mut cost_at = vec![(0usize, 0usize); n + 1];
        for i in 1..=n {
            let mut choice: Option<(usize, usize, usize, Item)> = None;
            let mut consider = |j: usize, bonus: usize, item: Item| {
                let (c, k) = (cost_at[j].0 + item_cost(&item) - bonus, cost_at[j].1 + 1);
                if choice
                    .as_ref()
                    .is_none_or(|(bc, bk, _, _)| (c, k) < (*bc, *bk))
                {
                    choice = Some((c, k, j, item));
                }
            };
            for j in (0..i).rev() {
                let len = i - j;
                if kinds[j..i].iter().all(|&k| k == kinds[j]) {
                    consider(j, 0, Item::Run(kinds[j], len as u32));
                }
                for p in 2..=len / 2 {
                    if len % p != 0 || (j..i - p).any(|k| kinds[k] != kinds[k + p]) {
                        continue;
                    }
                    let unit = runs(&kinds[j..j + p]);
                    if unit.len() >= 2 {
                        let whole = if len == n {
                            whole_unit_bonus(kinds[j], kinds[j + p - 1])
                        } else {
                            0
                        };
                        consider(j, whole, Item::Repeat(unit, (len / p) as u32));
                    }
                }
            }
            let choice = choice.unwrap();
            cost_at[i] = (choice.0, choice.1);
            best[i] = Some(choice);
        }
        let mut items = Vec::new();
        let mut i = n;
        while i > 0 {
            let (_, _, j, item) = best[i].take().unwrap();
            items.push(item);
            i = j;
        }
        items.reverse();
        items
    }

    #[test]
    fn a_whole_round_that_repeats_is_one_repeat_even_when_its_unit_splits_a_run() {
        use StitchKind::{Inc, Sc};
        let text = |kinds: &[StitchKind]| {
            fold(kinds)
                .iter()
                .map(|i| i.write(Terms::Us))
                .collect::<Vec<_>>()
                .join(", ")
        };
        // The teddy's ear, 10 → 12, and its head's second round, 6 → 8.
        assert_eq!(
            text(&[Sc, Inc, Sc, Sc, Sc, Sc, Inc, Sc, Sc, Sc]),
            "[sc, inc, sc 3] x2"
        );
        assert_eq!(text(&[Sc, Inc, Sc, Sc, Inc, Sc]), "[sc, inc, sc] x2");
    }

    #[test]
    fn fold_chooses_as_writing_out_every_candidate_does() {
        use StitchKind::{Dec, Inc, Sc};
        let mut seed = 12345u64;
        let mut next = |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        for case in 0..300 {
            // Periodic rounds with a few stitches changed, and random ones; up to 130
            // stitches (repeat counts of two and three digits).
            let period = 1 + next(12) as usize;
            let len = 1 + next(if case % 10 == 0 { 130 } else { 60 }) as usize;
            let unit: Vec<StitchKind> = (0..period)
                .map(|_| [Sc, Sc, Inc, Dec][next(4) as usize])
                .collect();
            let mut kinds: Vec<StitchKind> = (0..len).map(|k| unit[k % period]).collect();
            for _ in 0..next(3) {
                let at = next(len as u64) as usize;
                kinds[at] = [Sc, Inc, Dec][next(3) as usize];
            }
            assert_eq!(fold(&kinds), fold_by_writing(&kinds), "{kinds:?}");
        }
    }
    use crate::pattern::Stitch;
    use StitchKind::{Dec, Inc, Sc};

    /// A round of these kinds (shared with the import tests).
    pub(crate) fn round(kinds: &[StitchKind], magic: bool) -> Round {
        Round {
            stitches: kinds
                .iter()
                .map(|&kind| Stitch {
                    kind,
                    into: if magic { 0 } else { kind.into() },
                    makes: kind.makes(),
                    colour: 0,
                    pos: [0.0; 3],
                })
                .collect(),
        }
    }

    pub(crate) fn seq(parts: &[(StitchKind, usize)]) -> Vec<StitchKind> {
        parts
            .iter()
            .flat_map(|&(k, n)| std::iter::repeat_n(k, n))
            .collect()
    }

    pub(crate) fn rep(unit: &[(StitchKind, usize)], times: usize) -> Vec<StitchKind> {
        (0..times).flat_map(|_| seq(unit)).collect()
    }

    #[test]
    fn the_classic_rounds() {
        assert_eq!(
            round_instructions(&round(&[Sc; 6], true), Terms::Us),
            "6 sc in magic ring (6)"
        );
        assert_eq!(
            round_instructions(&round(&[Inc; 6], false), Terms::Us),
            "inc x6 (12)"
        );
        assert_eq!(
            round_instructions(&round(&rep(&[(Sc, 1), (Inc, 1)], 6), false), Terms::Us),
            "[sc, inc] x6 (18)"
        );
        assert_eq!(
            round_instructions(&round(&rep(&[(Sc, 3), (Inc, 1)], 6), false), Terms::Us),
            "[sc 3, inc] x6 (30)"
        );
        assert_eq!(
            round_instructions(&round(&[Sc; 36], false), Terms::Us),
            "sc in each st around (36)"
        );
        assert_eq!(
            round_instructions(&round(&rep(&[(Sc, 1), (Dec, 1)], 6), false), Terms::Uk),
            "[dc, dc2tog] x6 (12)"
        );
    }

    #[test]
    fn a_partial_repeat_at_either_end_is_written_honestly() {
        // 18 → 24 with the increases staggered.
        let mut kinds = vec![Sc];
        kinds.extend(rep(&[(Sc, 2), (Inc, 1)], 5));
        kinds.extend([Sc, Inc]);
        let r = round(&kinds, false);
        assert_eq!((r.consumes(), r.count()), (18, 24));
        assert_eq!(
            round_instructions(&r, Terms::Us),
            "sc, [sc 2, inc] x5, sc, inc (24)"
        );
        let mut kinds = vec![Sc];
        kinds.extend(rep(&[(Sc, 2), (Inc, 1)], 5));
        kinds.extend([Sc, Sc]);
        assert_eq!(
            round_instructions(&round(&kinds, false), Terms::Us),
            "sc 3, [inc, sc 2] x5 (23)"
        );
    }
}
