//! Issue #11's measures of how a crocheter would judge a pattern's shaping, computed from the
//! patterns alone (kinds, into, makes: what the JSON export carries), so they can be run on
//! any project.
//!
//! * `max_change`: the largest change of count from one round to the next after round 2,
//!   against `limit` = 1.3 · 2πh/w (what a flat circle adds a round, with some slack);
//! * `mixed`: rounds (after round 1) with both an inc and a dec;
//! * `efficiency`: Σ|net change| / Σ(incs + decs) after round 2 (1 when no shaping cancels);
//! * `column`: the most rounds running in which an inc is worked into a stitch made by an inc
//!   (or a dec into a dec's), counted only in rounds with room to avoid it;
//! * `stagger`: how far, on average, each shaping stitch is from the nearest shaping stitch of
//!   the previous shaping round, in its own round's local spacing (0.5 is half a spacing);
//! * `side_by_side`: shaping rounds with room (at least two stitches per shaping stitch) where
//!   two incs (or two decs) still sit side by side;
//! * `ring6`: magic-ring starts with round(2πh/w) stitches (6 at w = h);
//! * `repeat`: shaping rounds whose kinds, rotated, are one unit repeated;
//! * `twins`: pairs of patches with stitch-for-stitch identical rounds.
#![allow(dead_code)]

use std::f64::consts::TAU;
use std::fmt;

use knit3d::pattern::{PatchPattern, Start, StitchKind};

#[derive(Clone, Debug, Default)]
pub struct Measures {
    pub max_change: u32,
    pub limit: f64,
    /// (rounds mixing inc and dec, rounds after round 1)
    pub mixed: (usize, usize),
    /// (Σ|net|, Σ(inc + dec)) after round 2
    pub net: (u64, u64),
    pub column: usize,
    /// (Σ distance / spacing, shaping stitches measured)
    pub stagger: (f64, usize),
    /// (rounds with side-by-side shaping, shaping rounds with room)
    pub side_by_side: (usize, usize),
    /// (magic rings of round(2πh/w), magic rings)
    pub ring6: (usize, usize),
    /// (one-unit shaping rounds, shaping rounds)
    pub repeat: (usize, usize),
    pub twins: usize,
}

impl Measures {
    pub fn efficiency(&self) -> f64 {
        if self.net.1 == 0 {
            1.0
        } else {
            self.net.0 as f64 / self.net.1 as f64
        }
    }
    pub fn mixed_share(&self) -> f64 {
        share(self.mixed)
    }
    pub fn stagger_mean(&self) -> f64 {
        if self.stagger.1 == 0 {
            0.5
        } else {
            self.stagger.0 / self.stagger.1 as f64
        }
    }
    pub fn side_share(&self) -> f64 {
        share(self.side_by_side)
    }
    pub fn ring_share(&self) -> f64 {
        if self.ring6.1 == 0 {
            1.0
        } else {
            share(self.ring6)
        }
    }
    pub fn repeat_share(&self) -> f64 {
        share(self.repeat)
    }
}

fn share((a, b): (usize, usize)) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}

impl fmt::Display for Measures {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "max change {} (limit {:.1}); mixed {}/{} ({:.1} %); net/shaping {:.3}; column {}; stagger {:.2}; side by side {}/{} ({:.1} %); ring of 6 {}/{}; one repeat {}/{} ({:.0} %); twins {}",
            self.max_change,
            self.limit,
            self.mixed.0,
            self.mixed.1,
            100.0 * self.mixed_share(),
            self.efficiency(),
            self.column,
            self.stagger_mean(),
            self.side_by_side.0,
            self.side_by_side.1,
            100.0 * self.side_share(),
            self.ring6.0,
            self.ring6.1,
            self.repeat.0,
            self.repeat.1,
            100.0 * self.repeat_share(),
            self.twins,
        )
    }
}

fn is_shaping(k: StitchKind) -> bool {
    k != StitchKind::Sc
}

fn count(p: &PatchPattern, r: usize) -> u32 {
    p.rounds[r].count()
}

/// The stitches of round `r` below, with a room test: at least three stitches below per
/// shaping stitch.
fn shaping_count(p: &PatchPattern, r: usize) -> usize {
    p.rounds[r]
        .stitches
        .iter()
        .filter(|s| is_shaping(s.kind))
        .count()
}

/// Whether a shaping round has room to keep its shaping stitches apart (and out of the
/// column of the round below): at least three stitches below per shaping stitch.
fn has_room(p: &PatchPattern, r: usize) -> bool {
    if r == 0 {
        return false;
    }
    let d = shaping_count(p, r);
    3 * d <= count(p, r - 1) as usize
}

/// The measures of a set of patterns at stitch width `w` and row height `h`.
pub fn measure(patterns: &[PatchPattern], w: f64, h: f64) -> Measures {
    let ring = (TAU * h / w).round() as u32;
    let mut m = Measures {
        limit: 1.3 * TAU * h / w,
        ..Measures::default()
    };
    for p in patterns {
        measure_one(p, ring, &mut m);
    }
    let mut used = vec![false; patterns.len()];
    for a in 0..patterns.len() {
        for b in a + 1..patterns.len() {
            if !used[a] && !used[b] && same_kinds(&patterns[a], &patterns[b]) {
                used[a] = true;
                used[b] = true;
                m.twins += 1;
            }
        }
    }
    m
}

/// Whether two patterns have identical starts and identical kinds in every round.
pub fn same_kinds(a: &PatchPattern, b: &PatchPattern) -> bool {
    let start = |p: &PatchPattern| match &p.start {
        Start::MagicRing => 0,
        Start::Chain { base, .. } => *base,
    };
    start(a) == start(b)
        && a.rounds.len() == b.rounds.len()
        && a.rounds.iter().zip(&b.rounds).all(|(x, y)| {
            x.stitches.len() == y.stitches.len()
                && x.stitches
                    .iter()
                    .zip(&y.stitches)
                    .all(|(s, t)| s.kind == t.kind)
        })
}

fn measure_one(p: &PatchPattern, ring: u32, m: &mut Measures) {
    let rounds = p.rounds.len();
    if matches!(p.start, Start::MagicRing) && rounds > 0 {
        m.ring6.1 += 1;
        if count(p, 0) == ring {
            m.ring6.0 += 1;
        }
    }
    // Which stitch of the round below made each of its loops, and how many rounds running
    // that stitch's kind has been stacked.
    let mut chain_below: Vec<usize> = Vec::new();
    let mut last_shaping: Option<usize> = None;
    for r in 0..rounds {
        let round = &p.rounds[r];
        let kinds: Vec<StitchKind> = round.stitches.iter().map(|s| s.kind).collect();
        let incs = kinds.iter().filter(|&&k| k == StitchKind::Inc).count();
        let decs = kinds.iter().filter(|&&k| k == StitchKind::Dec).count();
        let d = incs + decs;
        if r >= 1 {
            m.mixed.1 += 1;
            if incs > 0 && decs > 0 {
                m.mixed.0 += 1;
            }
        }
        if r >= 2 {
            m.max_change = m.max_change.max(count(p, r).abs_diff(count(p, r - 1)));
            m.net.0 += count(p, r).abs_diff(count(p, r - 1)) as u64;
            m.net.1 += d as u64;
        }
        // Columns.
        let room = has_room(p, r);
        let mut chain_here = Vec::with_capacity(round.stitches.len());
        let mut loop_ix = 0usize;
        let makers = if r >= 1 {
            makers_of(&p.rounds[r - 1].stitches)
        } else {
            Vec::new()
        };
        for s in &round.stitches {
            let mut c = 0;
            if is_shaping(s.kind) && room {
                c = 1;
                if r >= 1 {
                    for k in 0..s.into as usize {
                        if let Some(&mk) = makers.get(loop_ix + k)
                            && p.rounds[r - 1].stitches[mk].kind == s.kind
                        {
                            c = c.max(1 + chain_below.get(mk).copied().unwrap_or(0));
                        }
                    }
                }
            }
            if r >= 1 {
                loop_ix += s.into as usize;
            }
            m.column = m.column.max(c);
            chain_here.push(c);
        }
        chain_below = chain_here;
        if d == 0 || r == 0 {
            continue;
        }
        // Positions of the shaping stitches, as fractions of the round.
        let here = fractions(&round.stitches);
        let n_here = count(p, r) as f64;
        // Side by side.
        let below_n = count(p, r - 1) as usize;
        let len_for_room = if incs >= decs {
            below_n
        } else {
            round.stitches.len()
        };
        if d >= 2 && 2 * d <= len_for_room {
            m.side_by_side.1 += 1;
            let len = kinds.len();
            let side = (0..len).any(|i| {
                let (a, b) = (kinds[i], kinds[(i + 1) % len]);
                is_shaping(a) && a == b
            });
            if side {
                m.side_by_side.0 += 1;
            }
        }
        // Repeats.
        m.repeat.1 += 1;
        if one_unit(&kinds) {
            m.repeat.0 += 1;
        }
        // Stagger against the previous shaping round.
        if room
            && r >= 2
            && d >= 1
            && let Some(prev) = last_shaping
        {
            let there = fractions(&p.rounds[prev].stitches);
            for (i, &f) in here.iter().enumerate() {
                let spacing = if here.len() == 1 {
                    1.0
                } else {
                    let gap = |a: f64, b: f64| (b - a).rem_euclid(1.0);
                    let before = gap(here[(i + here.len() - 1) % here.len()], f);
                    let after = gap(f, here[(i + 1) % here.len()]);
                    0.5 * (before + after)
                };
                let near = there
                    .iter()
                    .map(|&g| {
                        let x = (f - g).rem_euclid(1.0);
                        x.min(1.0 - x)
                    })
                    .fold(f64::INFINITY, f64::min);
                if spacing * n_here >= 1.0 {
                    m.stagger.0 += (near / spacing).min(1.0);
                    m.stagger.1 += 1;
                }
            }
        }
        last_shaping = Some(r);
    }
}

/// For every loop a round makes, the index of the stitch that made it.
fn makers_of(stitches: &[knit3d::pattern::Stitch]) -> Vec<usize> {
    let mut out = Vec::new();
    for (i, s) in stitches.iter().enumerate() {
        for _ in 0..s.makes {
            out.push(i);
        }
    }
    out
}

/// The centres of a round's shaping stitches as fractions of the round (by loops made).
fn fractions(stitches: &[knit3d::pattern::Stitch]) -> Vec<f64> {
    let total: u32 = stitches.iter().map(|s| s.makes).sum();
    let mut made = 0u32;
    let mut out = Vec::new();
    for s in stitches {
        if is_shaping(s.kind) {
            out.push((made as f64 + 0.5 * s.makes as f64) / total.max(1) as f64);
        }
        made += s.makes;
    }
    out
}

/// Whether a round's kinds, read cyclically, are one unit repeated two or more times.
pub fn one_unit(kinds: &[StitchKind]) -> bool {
    let len = kinds.len();
    (1..len)
        .filter(|p| len.is_multiple_of(*p))
        .any(|p| (0..len).all(|i| kinds[i] == kinds[(i + p) % len]))
}
