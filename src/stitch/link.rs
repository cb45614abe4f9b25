//! Linking a round to the round below with only the three workable cells: sc (1 below → 1),
//! inc (1 below → 2) and dec (2 below → 1), in order around the round.
//!
//! The paper links every point to its nearest point on the next contour and takes the union;
//! that can cross and can make cells no stitch expresses. Here the nearest-point links only
//! give a *density*: a monotone correspondence between the two rounds says how many stitches
//! of one round lie over each stitch of the other. Exactly `|m − n|` increases (or decreases)
//! are then placed by that density ([`place`](super::place)), and never an inc/dec pair: a
//! round that needs no shaping has none.

use glam::DVec3;

use super::StitchKind;
use super::{exact, place};

/// A monotone map from the `m` points of a round to fractional indices of the `n` points of
/// the round below: `t[0] = 0`, `t[m] = n`, non-decreasing. `raw[j]` is the fractional index
/// (in `0..n`, cyclic) on the round below nearest to point `j` (`raw[0]` is not used: the
/// rounds' starts are aligned).
pub(crate) fn correspondence(raw: &[f64], n: usize) -> Vec<f64> {
    let m = raw.len();
    let nf = n as f64;
    let mut t = Vec::with_capacity(m + 1);
    t.push(0.0);
    for &r in raw.iter().skip(1) {
        let prev = *t.last().unwrap_or(&0.0);
        let r = if r.is_finite() { r } else { prev };
        // Unwrap the cyclic index next to the previous one.
        let k = exact::round((prev - r) / nf);
        t.push(r + k * nf);
    }
    t.push(nf);
    if m > 1 {
        isotonic(&mut t[1..m]);
    }
    for x in &mut t[1..m.max(1)] {
        *x = x.clamp(0.0, nf);
    }
    t
}

/// For every point of a round, the fractional index on the round below (resampled into
/// `points` and the `mids` after them) nearest to it.
///
/// Neighbouring points have neighbouring nearest points, so each search first looks within a
/// window around where the previous one ended; it falls back to the whole round when the best
/// there lies on the window's edge or is much further than the previous match (a fold).
pub(crate) fn nearest_indices(round: &[DVec3], points: &[DVec3], mids: &[DVec3]) -> Vec<f64> {
    let n = points.len();
    let m = round.len();
    // Half-sample k: points[k / 2] for even k, mids[k / 2] for odd.
    let halves: Vec<DVec3> = points
        .iter()
        .zip(mids)
        .flat_map(|(&p, &q)| [p, q])
        .collect();
    let h = halves.len() as isize;
    if n == 0 || h < 2 * n as isize {
        return vec![0.0; m];
    }
    let reach = (n / 8).max(6) as isize;
    let mut out = Vec::with_capacity(m);
    let mut prev: Option<(f64, f64)> = None;
    for &p in round {
        let mut found = None;
        if let Some((t, d2)) = prev {
            let centre = exact::round(2.0 * (t + n as f64 / m as f64)) as isize;
            let mut best = (f64::INFINITY, 0isize);
            // k runs over the window, at its half-sample index `at` (k modulo 2n), a stretch
            // of `halves` at a time (up to its end, then on from its start).
            let mut at = (centre - reach).rem_euclid(h) as usize;
            let mut k = centre - reach;
            while k <= centre + reach {
                let take = (halves.len() - at).min((centre + reach - k + 1) as usize);
                for q in &halves[at..at + take] {
                    let d = q.distance_squared(p);
                    if d < best.0 {
                        best = (d, k);
                    }
                    k += 1;
                }
                at = 0;
            }
            let interior = best.1 > centre - reach && best.1 < centre + reach;
            if interior && best.0 <= 4.0 * d2.max(1e-12) + 1e-9 {
                found = Some(best.1.rem_euclid(h) as usize);
            }
        }
        let k = found.unwrap_or_else(|| {
            let mut best = (f64::INFINITY, 0usize);
            for (k, q) in halves.iter().enumerate() {
                let d = q.distance_squared(p);
                if d < best.0 {
                    best = (d, k);
                }
            }
            best.1
        });
        let (t, d2) = refine_on_segments(&halves, n, k, p);
        out.push(t);
        prev = Some((t, d2));
    }
    out
}

/// The nearest point to `p` on the two half-segments either side of half-sample `k` (of the
/// `2n` in `halves`): its fractional index and squared distance.
fn refine_on_segments(halves: &[DVec3], n: usize, k: usize, p: DVec3) -> (f64, f64) {
    let mut result = (f64::INFINITY, k as f64 / 2.0);
    // Half-sample `v` (below 4n) round the loop, without a division.
    let at = |v: usize| halves[if v >= 2 * n { v - 2 * n } else { v }];
    for (a, b) in [(k + 2 * n - 1, k), (k, k + 1)] {
        let (pa, pb) = (at(a), at(b));
        let s = crate::geom::segment_param(p, pa, pb);
        let d = p.distance_squared(pa + (pb - pa) * s);
        if d < result.0 {
            result = (d, exact::rem_euclid((a as f64 + s) / 2.0, n as f64));
        }
    }
    (result.1, result.0)
}

/// The inverse of a monotone map `t` (`t[0] = 0`, `t[m] = n`): for every `i` in `0..=n`, the
/// fractional `j` with `t(j) = i`.
pub(crate) fn invert(t: &[f64], n: usize) -> Vec<f64> {
    let m = t.len() - 1;
    let mut x = Vec::with_capacity(n + 1);
    let mut j = 0;
    for i in 0..=n {
        let target = i as f64;
        while j < m && t[j + 1] <= target {
            j += 1;
        }
        let v = if j >= m {
            m as f64
        } else {
            let span = t[j + 1] - t[j];
            if span > 0.0 {
                j as f64 + ((target - t[j]) / span).clamp(0.0, 1.0)
            } else {
                j as f64
            }
        };
        x.push(v);
    }
    x[0] = 0.0;
    x[n] = m as f64;
    x
}

/// Pool-adjacent-violators: the non-decreasing sequence nearest (least squares) to `v`.
/// Hand-written: a dozen lines, not worth a dependency.
pub(crate) fn isotonic(v: &mut [f64]) {
    let mut blocks: Vec<(f64, usize)> = Vec::with_capacity(v.len());
    for &x in v.iter() {
        blocks.push((x, 1));
        while blocks.len() >= 2 {
            let (s1, c1) = blocks[blocks.len() - 1];
            let (s0, c0) = blocks[blocks.len() - 2];
            if s0 / c0 as f64 > s1 / c1 as f64 {
                blocks.pop();
                let last = blocks.len() - 1;
                blocks[last] = (s0 + s1, c0 + c1);
            } else {
                break;
            }
        }
    }
    let mut i = 0;
    for (s, c) in blocks {
        let mean = s / c as f64;
        for x in &mut v[i..i + c] {
            *x = mean;
        }
        i += c;
    }
}

/// What linking the next round needs to know of a stitch (a loop) of the round below.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Mark {
    /// It stands over the last shaping round's shaping stitches.
    pub last: bool,
    /// It stands over the shaping stitches of the shaping round before that.
    pub before: bool,
    /// It was made by a shaping stitch at the top of a column this many rounds tall: incs (or
    /// decs, when `dec`) each worked into a stitch made by the last, counted as issue #11
    /// counts them (only in rounds with room to avoid it); 0 when made by an sc.
    pub column: u8,
    pub dec: bool,
}

impl Mark {
    /// The marks of the stitches a cell makes, from the marks of the loops it is worked into
    /// (`under`: one, two for a dec). `shaping`: whether its round has any shaping; `room`:
    /// whether it has room to keep its shaping out of the columns below (three stitches below
    /// per shaping stitch).
    pub(crate) fn made(kind: StitchKind, under: &[Mark], shaping: bool, room: bool) -> Mark {
        let any_last = under.iter().any(|u| u.last);
        let stacked = |dec: bool| -> u8 {
            under
                .iter()
                .filter(|u| u.column > 0 && u.dec == dec)
                .map(|u| u.column)
                .max()
                .unwrap_or(0)
        };
        match kind {
            StitchKind::Sc if shaping => Mark {
                before: any_last,
                ..Mark::default()
            },
            StitchKind::Sc => Mark {
                column: 0,
                dec: false,
                ..under.first().copied().unwrap_or_default()
            },
            StitchKind::Inc | StitchKind::Dec => {
                let dec = kind == StitchKind::Dec;
                Mark {
                    last: true,
                    before: any_last,
                    column: if room {
                        stacked(dec).saturating_add(1)
                    } else {
                        0
                    },
                    dec,
                }
            }
        }
    }
}

/// One cell between a round and the round below: a stitch worked into `below` (and the next,
/// for a dec) that makes `top` (and the next, for an inc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Cell {
    pub kind: StitchKind,
    pub below: usize,
    pub top: usize,
}

/// Links a round of `m` points to the round below of `n` points (n/2 ≤ m ≤ 2n), given the
/// correspondence `t` from [`correspondence`]. Every point of both rounds belongs to exactly
/// one cell, in order. Only the `|m − n|` increases (or decreases) the counts need are made,
/// placed by [`place::place`]: evenly all round where the correspondence is even, else where
/// it asks for them, and away from the stitches of the round below that `marks` flags (those
/// standing over the last shaping round's shaping stitches). `regular`: false where the
/// shaping must follow the geometry alone, side by side if need be (round 1 round a chain:
/// the incs go at its ends, as in `3 sc in the last ch`).
pub(crate) fn link(t: &[f64], n: usize, marks: &[Mark], regular: bool) -> Vec<Cell> {
    let m = t.len() - 1;
    let x = invert(t, n);
    let last: Vec<bool> = marks.iter().map(|k| k.last).collect();
    let before: Vec<bool> = marks.iter().map(|k| k.before).collect();
    let away = distance_to_shaped(&last, n);
    let away2 = distance_to_shaped(&before, n);
    // Over below-stitch i lie x[i + 1] − x[i] stitches of this round; under stitch j lie
    // t[j + 1] − t[j] stitches of the round below.
    let (excess, d): (Vec<f64>, usize) = if m >= n {
        ((0..n).map(|i| x[i + 1] - x[i] - 1.0).collect(), m - n)
    } else {
        ((0..m).map(|j| t[j + 1] - t[j] - 1.0).collect(), n - m)
    };
    // How far a shaping slot is from the marked stitches of the round below.
    let away_of = |slot: usize| -> (f64, f64) {
        let b = if m >= n { slot as f64 } else { t[slot] + 0.5 };
        let k = (exact::round(b) as usize) % n.max(1);
        (away[k], away2[k])
    };
    let even = regular && place::is_even(&x, m);
    let plan = place::place(&excess, d, even, regular, &away_of);
    let (plan_inc, plan_dec) = if m >= n {
        (plan, vec![false; m])
    } else {
        (vec![false; n], plan)
    };
    // Round 1 round a chain follows the geometry alone (its incs at the chain's ends).
    if !regular {
        return follow(n, m, &plan_inc, &plan_dec);
    }
    let fine = refine(&x, m, &plan_inc, &plan_dec, marks);
    let fine_faults = fine.as_ref().map(|c| faults(c, n, m, marks));
    if let (Some(cells), Some(0)) = (&fine, fine_faults) {
        return cells.clone();
    }
    // The correspondence jumps further than BAND (a fold, the seam of a tilted cut), so no
    // linking near it keeps the shaping apart and out of columns: the plan's own linking,
    // mended where it would stack a column or put two side by side, if that is better.
    let planned = follow(n, m, &plan_inc, &plan_dec);
    if let Some(mended) = refine(&tops_of(&planned, n, m), m, &plan_inc, &plan_dec, marks)
        && fine_faults.is_none_or(|f| faults(&mended, n, m, marks) < f)
    {
        return mended;
    }
    fine.unwrap_or(planned)
}

/// How many of the faults a linking of a round of `m` to the round below of `n` has:
/// two shaping stitches side by side (round the loop) where the round has room to part them,
/// and shaping stitches that make a column taller than [`MAX_COLUMN`] where it has room.
fn faults(cells: &[Cell], n: usize, m: usize, marks: &[Mark]) -> usize {
    let d = m.abs_diff(n);
    let shaping = |c: &Cell| c.kind != StitchKind::Sc;
    let mut out = 0;
    if 2 * d <= n.min(m) {
        out += (0..cells.len())
            .filter(|&k| shaping(&cells[k]) && shaping(&cells[(k + 1) % cells.len()]))
            .count();
    }
    if 3 * d <= n {
        out += cells
            .iter()
            .filter(|c| {
                shaping(c)
                    && (0..c.kind.into() as usize).any(|k| {
                        marks.get(c.below + k).is_some_and(|u| {
                            u.dec == (c.kind == StitchKind::Dec) && u.column >= MAX_COLUMN
                        })
                    })
            })
            .count();
    }
    out
}

/// For every loop `i` of the round below (and `n`), the top a linking `cells` (of a round of
/// `m` below `n`) works it into: the inverse correspondence the linking itself makes.
fn tops_of(cells: &[Cell], n: usize, m: usize) -> Vec<f64> {
    let mut x: Vec<f64> = (0..=n).map(|i| (i * m) as f64 / n.max(1) as f64).collect();
    for c in cells {
        x[c.below] = c.top as f64;
        if c.kind == StitchKind::Dec && c.below + 1 < n {
            x[c.below + 1] = c.top as f64 + 0.5;
        }
    }
    x[0] = 0.0;
    x[n] = m as f64;
    x
}
/// The most any cell of `cells` leans: how far (in stitches) its top is from where the
/// correspondence `t` (to a round below of `n`) maps its bottom.
pub(crate) fn slant_of(t: &[f64], n: usize, cells: &[Cell]) -> f64 {
    let x = invert(t, n);
    cells
        .iter()
        .map(|c| (x[c.below] - c.top as f64).abs())
        .fold(0.0, f64::max)
}

/// Slant (in stitches) a cell may have at no cost: a regular round's cells lean by up to half
/// a stitch either way.
const FREE_SLANT: f64 = 0.75;
/// Cost of a shaping stitch the plan did not ask for, against the squared excess slant.
/// The most one cell's slant costs (a lean of 3.75 stitches): where the correspondence jumps
/// (a fold, the seam of a tilted cut) every linking leans, and parting the shaping there
/// should not cost more than leaning a little further.
const MAX_SLANT_COST: f64 = 9.0;
const UNPLANNED: f64 = 1.5;
/// Cost of two incs (or decs) side by side where the round has room to part them: as much as
/// a stitch leaning about 6 stitches (the group-cut Spot's and Teapot's junctions of contours
/// put 5 incs together at 8, the bars allowing 5 %).
const SIDE_BY_SIDE: f64 = 30.0;
/// Cost of a shaping stitch worked over one of the last shaping round's (a column).
const STACKED: f64 = 1.0;
/// The tallest column of incs (or decs) worked each into the last's stitch (issue #11: no more
/// than 3 rounds running).
pub(crate) const MAX_COLUMN: u8 = 3;
/// Cost of a shaping stitch that would make a column taller than [`MAX_COLUMN`].
const COLUMN: f64 = 40.0;
/// How far (in stitches) the linking may stray from the correspondence.
const BAND: f64 = 5.0;

/// The cheapest monotone linking with only sc (1 below → 1 top), inc (1 → 2) and dec (2 → 1)
/// cells: dynamic programming over (stitches below consumed, stitches made), as AmiGo's and
/// autoknit's row couplings do. Cost: each cell's slant beyond [`FREE_SLANT`], squared (the
/// slant is how far its top is from where the correspondence `x` maps its bottom), plus
/// [`UNPLANNED`] for an inc or dec the plan does not have, [`SIDE_BY_SIDE`] for two shaping
/// stitches together where the round has room, [`STACKED`] for one over a stitch of the round
/// below that stands over the last shaping round's, [`COLUMN`] for one that would make a column
/// taller than [`MAX_COLUMN`] (`marks`). Only the shaping the counts need: never an inc and a
/// dec in one round. `None` when no linking stays within [`BAND`] stitches of the
/// correspondence.
fn refine(
    x: &[f64],
    m: usize,
    plan_inc: &[bool],
    plan_dec: &[bool],
    marks: &[Mark],
) -> Option<Vec<Cell>> {
    let n = x.len() - 1;
    let (may_inc, may_dec) = (m > n, m < n);
    let room = 2 * m.abs_diff(n) <= n.min(m);
    let side_cost = if room { SIDE_BY_SIDE } else { 0.0 };
    let marked = |i: usize| marks.get(i).is_some_and(|k| k.last);
    // A shaping stitch worked into a loop at the top of a column MAX_COLUMN tall would make
    // it taller (where the round has room to avoid that: three stitches below per shaping).
    let column_room = 3 * m.abs_diff(n) <= n;
    let tall = |i: usize, dec: bool| {
        column_room
            && marks
                .get(i)
                .is_some_and(|k| k.dec == dec && k.column >= MAX_COLUMN)
    };
    // Without a branch on the sign (7.3 k mispredictions on Spot): for s ≤ 0 (or NaN) the
    // max gives a zero and its square +0, as before.
    let slant = |below: f64, top: f64| -> f64 {
        let s = ((below - top).abs() - FREE_SLANT).max(0.0);
        (s * s).min(MAX_SLANT_COST)
    };
    // Keeps the cheaper of a state's cost and a candidate `k` reached by `step`, the earlier on
    // a tie, by masks (the compiler turns a select back into a branch): which candidate wins
    // follows no pattern (branches on it missed 14.6 k predictions on Spot).
    // A step is `4 × op + the state before` (op 0: sc, 1: inc, 2: dec).
    let keep = |cost: &mut f64, from: &mut u8, k: f64, step: u8| {
        let mask = u64::from(k < *cost).wrapping_neg();
        *cost = f64::from_bits(k.to_bits() & mask | cost.to_bits() & !mask);
        *from = step & mask as u8 | *from & !mask as u8;
    };
    let at = |i: f64| -> f64 {
        let k = (i.floor() as usize).min(n.saturating_sub(1));
        x[k] + (x[k + 1] - x[k]) * (i - k as f64)
    };
    let lo: Vec<usize> = (0..=n)
        .map(|i| (x[i] - BAND).floor().max(0.0) as usize)
        .collect();
    let hi: Vec<usize> = (0..=n)
        .map(|i| ((x[i] + BAND).ceil() as usize).min(m))
        .collect();
    if !(lo[n] <= m && m <= hi[n]) {
        return None;
    }
    let width: Vec<usize> = (0..=n).map(|i| hi[i] + 1 - lo[i].min(hi[i] + 1)).collect();
    let mut offset = Vec::with_capacity(n + 2);
    offset.push(0usize);
    for w in &width {
        offset.push(offset[offset.len() - 1] + w);
    }
    let size = offset[n + 1];
    // State bit: whether the last cell was a shaping stitch. `start`: the state before the
    // first cell (1: as if the round's last cell, just before it round the loop, shaped).
    let idx = |i: usize, j: usize| -> Option<usize> {
        (j >= lo[i] && j <= hi[i]).then(|| offset[i] + j - lo[i])
    };
    type Back = Vec<[u8; 2]>;
    let fill = |start: usize| -> Option<(Vec<[f64; 2]>, Back)> {
        let mut cost = vec![[f64::INFINITY; 2]; size];
        let mut from = vec![[0u8; 2]; size];
        cost[idx(0, 0)?][start] = 0.0;
        // Row by row: what depends on the row alone is found once for it, and a cell's
        // predecessors are found by their offset in the rows below (the cell (i', j') is at
        // `offset[i'] + j' - lo[i']` when `lo[i'] <= j' <= hi[i']`, as `idx` says).
        for i in 1..=n {
            let below = x[i - 1];
            let (o1, l1, h1) = (offset[i - 1], lo[i - 1], hi[i - 1]);
            let inc_extra = if plan_inc[i - 1] { 0.0 } else { UNPLANNED }
                + if marked(i - 1) { STACKED } else { 0.0 }
                + if tall(i - 1, false) { COLUMN } else { 0.0 };
            let dec_row = (may_dec && i >= 2).then(|| {
                let stacked = if marked(i - 2) || marked(i - 1) {
                    STACKED
                } else {
                    0.0
                };
                let column = if tall(i - 2, true) || tall(i - 1, true) {
                    COLUMN
                } else {
                    0.0
                };
                (
                    at(i as f64 - 1.5),
                    stacked,
                    column,
                    (offset[i - 2], lo[i - 2], hi[i - 2]),
                )
            });
            for j in lo[i]..=hi[i] {
                let here = offset[i] + j - lo[i];
                // sc
                if j > l1 && j <= h1 + 1 {
                    let p = o1 + (j - 1) - l1;
                    let c = slant(below, (j - 1) as f64);
                    for sb in 0..2 {
                        let k = cost[p][sb] + c;
                        keep(&mut cost[here][0], &mut from[here][0], k, sb as u8);
                    }
                }
                if may_inc && j >= l1 + 2 && j <= h1 + 2 {
                    let p = o1 + (j - 2) - l1;
                    let c = slant(below, j as f64 - 1.5) + inc_extra;
                    for sb in 0..2 {
                        let k = cost[p][sb] + c + if sb == 1 { side_cost } else { 0.0 };
                        keep(&mut cost[here][1], &mut from[here][1], k, 4 + sb as u8);
                    }
                }
                if let Some((mid, stacked, column, (o2, l2, h2))) = dec_row
                    && j > l2
                    && j <= h2 + 1
                {
                    let p = o2 + (j - 1) - l2;
                    let extra = if plan_dec[j - 1] { 0.0 } else { UNPLANNED } + stacked + column;
                    let c = slant(mid, (j - 1) as f64) + extra;
                    for sb in 0..2 {
                        let k = cost[p][sb] + c + if sb == 1 { side_cost } else { 0.0 };
                        keep(&mut cost[here][1], &mut from[here][1], k, 8 + sb as u8);
                    }
                }
            }
        }
        Some((cost, from))
    };
    let end = idx(n, m)?;
    let trace = |from: &Back, mut st: usize| -> Option<Vec<Cell>> {
        let mut cells = Vec::with_capacity(n.max(m));
        let (mut i, mut j) = (n, m);
        while i > 0 || j > 0 {
            let k = idx(i, j)?;
            let (op, prev) = (from[k][st] / 4, from[k][st] % 4);
            let (kind, di, dj) = match op {
                0 => (StitchKind::Sc, 1, 1),
                1 => (StitchKind::Inc, 1, 2),
                _ => (StitchKind::Dec, 2, 1),
            };
            if i < di || j < dj {
                return None;
            }
            i -= di;
            j -= dj;
            st = prev as usize;
            cells.push(Cell {
                kind,
                below: i,
                top: j,
            });
        }
        cells.reverse();
        Some(cells)
    };
    // The round is a loop: its last cell sits beside its first. The first pass starts as if
    // after an sc; when its best ends with a shaping stitch and begins with one, the two sit
    // side by side across the round's start, and a second pass, started as if after a shaping
    // stitch, prices the linkings that end shaping truly.
    let (cost, from) = fill(0)?;
    let st = if cost[end][0] <= cost[end][1] { 0 } else { 1 };
    if !cost[end][st].is_finite() {
        return None;
    }
    let cells = trace(&from, st)?;
    if st == 1 && side_cost > 0.0 && cells.first().is_some_and(|c| c.kind != StitchKind::Sc) {
        let (cost2, from2) = fill(1)?;
        if cost2[end][1] < cost[end][0] {
            return trace(&from2, 1);
        }
        if cost[end][0].is_finite() {
            return trace(&from, 0);
        }
    }
    Some(cells)
}

/// For every stitch of the round below, how many stitches away (cyclically) the nearest one
/// made by a shaping stitch is (`f64::INFINITY` when there is none).
fn distance_to_shaped(shaped: &[bool], n: usize) -> Vec<f64> {
    let mut away = vec![f64::INFINITY; n];
    let is = |i: usize| shaped.get(i).copied().unwrap_or(false);
    let Some(first) = (0..n).find(|&i| is(i)) else {
        return away;
    };
    // One lap round the loop each way from a shaped stitch: each stitch's distance to the
    // nearest shaped one behind it, then ahead of it (whole numbers, so exact).
    let mut last = 0.0;
    let mut i = first;
    for _ in 0..n {
        last = if is(i) { 0.0 } else { last + 1.0 };
        away[i] = last;
        i = if i + 1 == n { 0 } else { i + 1 };
    }
    for _ in 0..n {
        last = if is(i) { 0.0 } else { last + 1.0 };
        away[i] = away[i].min(last);
        i = if i == 0 { n - 1 } else { i - 1 };
    }
    away
}

/// The cells of a plan that has only increases or only decreases.
fn follow(n: usize, m: usize, plan_inc: &[bool], plan_dec: &[bool]) -> Vec<Cell> {
    let mut cells = Vec::with_capacity(n.max(m));
    let (mut below, mut top) = (0, 0);
    while below < n && top < m {
        let kind = if plan_inc[below] && top + 1 < m {
            StitchKind::Inc
        } else if plan_dec[top] && below + 1 < n {
            StitchKind::Dec
        } else {
            StitchKind::Sc
        };
        cells.push(Cell { kind, below, top });
        below += kind.into() as usize;
        top += kind.makes() as usize;
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isotonic_pools_violators() {
        let mut v = [1.0, 3.0, 2.0, 4.0, 0.0];
        isotonic(&mut v);
        assert_eq!(v, [1.0, 2.25, 2.25, 2.25, 2.25]);
    }

    #[test]
    fn links_cover_both_rounds() {
        for (n, m) in [(6, 12), (12, 18), (18, 9), (10, 10), (7, 13)] {
            let t: Vec<f64> = (0..=m).map(|j| j as f64 * n as f64 / m as f64).collect();
            let cells = link(&t, n, &[], true);
            let into: u32 = cells.iter().map(|c| c.kind.into()).sum();
            let makes: u32 = cells.iter().map(|c| c.kind.makes()).sum();
            assert_eq!((into as usize, makes as usize), (n, m));
        }
    }

    #[test]
    fn windowed_nearest_agrees_with_the_whole_search() {
        let ring = |r: f64, n: usize, wobble: f64| -> Vec<DVec3> {
            (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    let r = r + wobble * (5.0 * a).sin();
                    DVec3::new(r * a.cos(), 0.0, r * a.sin())
                })
                .collect()
        };
        let below = ring(30.0, 40, 2.0);
        let mids = ring(30.0, 80, 2.0)
            .into_iter()
            .skip(1)
            .step_by(2)
            .collect::<Vec<_>>();
        let round = ring(35.0, 47, 3.0);
        let fast = nearest_indices(&round, &below, &mids);
        for (p, t) in round.iter().zip(fast) {
            let brute = (0..400)
                .map(|k| k as f64 / 10.0)
                .min_by(|a, b| {
                    let at = |x: f64| {
                        let k = (x.floor() as usize) % 40;
                        below[k]
                            .lerp(mids[k], 2.0 * x.fract().min(0.5))
                            .lerp(below[(k + 1) % 40], (2.0 * x.fract() - 1.0).max(0.0))
                    };
                    at(*a).distance(*p).total_cmp(&at(*b).distance(*p))
                })
                .unwrap();
            let d = (t - brute).abs().min(40.0 - (t - brute).abs());
            assert!(d < 0.2, "{t} vs {brute}");
        }
    }

    #[test]
    fn distances_to_shaped_are_those_of_two_sweeps_of_two_laps() {
        // The earlier form: two laps round the loop each way from the start.
        let two_laps = |shaped: &[bool], n: usize| -> Vec<f64> {
            let mut away = vec![f64::INFINITY; n];
            if !shaped.iter().take(n).any(|&s| s) {
                return away;
            }
            for backward in [false, true] {
                let mut last = f64::INFINITY;
                for j in 0..2 * n {
                    let i = if backward { 2 * n - 1 - j } else { j } % n;
                    last = if shaped.get(i).copied().unwrap_or(false) {
                        0.0
                    } else {
                        last + 1.0
                    };
                    away[i] = away[i].min(last);
                }
            }
            away
        };
        let mut z = 99u64;
        for n in 0..60usize {
            for len in [n.saturating_sub(3), n, n + 2] {
                for _ in 0..20 {
                    let shaped: Vec<bool> = (0..len)
                        .map(|_| {
                            z = z
                                .wrapping_mul(6364136223846793005)
                                .wrapping_add(1442695040888963407);
                            (z >> 33).is_multiple_of(7)
                        })
                        .collect();
                    let (new, old) = (distance_to_shaped(&shaped, n), two_laps(&shaped, n));
                    assert_eq!(new, old, "{shaped:?} {n}");
                }
            }
        }
    }

    #[test]
    fn inverse_of_a_line() {
        let t: Vec<f64> = (0..=12).map(|j| j as f64 / 2.0).collect();
        let x = invert(&t, 6);
        for (i, xi) in x.iter().enumerate() {
            assert!((xi - 2.0 * i as f64).abs() < 1e-12);
        }
    }
}
