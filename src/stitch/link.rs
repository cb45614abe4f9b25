//! Linking a round to the round below with only the three workable cells: sc (1 below → 1),
//! inc (1 below → 2) and dec (2 below → 1), in order around the round.
//!
//! The paper links every point to its nearest point on the next contour and takes the union;
//! that can cross and can make cells no stitch expresses. Here the nearest-point links only
//! give a *density*: a monotone correspondence between the two rounds says how many stitches
//! of one round lie over each stitch of the other. The exact number of increases (or
//! decreases), `|m − n|`, is then spread along the round following that density, smoothed and
//! with a floor so they come out evenly spaced, by error diffusion whose phase changes from
//! round to round so they are staggered rather than stacked.

use glam::DVec3;

use super::StitchKind;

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
        let k = ((prev - r) / nf).round();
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
    let half = |k: usize| -> DVec3 {
        let k = k % (2 * n);
        if k.is_multiple_of(2) {
            points[k / 2]
        } else {
            mids[k / 2]
        }
    };
    let reach = (n / 8).max(6) as isize;
    let mut out = Vec::with_capacity(m);
    let mut prev: Option<(f64, f64)> = None;
    for &p in round {
        let mut found = None;
        if let Some((t, d2)) = prev {
            let centre = (2.0 * (t + n as f64 / m as f64)).round() as isize;
            let mut best = (f64::INFINITY, 0isize);
            for k in centre - reach..=centre + reach {
                let d = half(k.rem_euclid(2 * n as isize) as usize).distance_squared(p);
                if d < best.0 {
                    best = (d, k);
                }
            }
            let interior = best.1 > centre - reach && best.1 < centre + reach;
            if interior && best.0 <= 4.0 * d2.max(1e-12) + 1e-9 {
                found = Some(best.1.rem_euclid(2 * n as isize) as usize);
            }
        }
        let k = found.unwrap_or_else(|| {
            let mut best = (f64::INFINITY, 0usize);
            for k in 0..2 * n {
                let d = half(k).distance_squared(p);
                if d < best.0 {
                    best = (d, k);
                }
            }
            best.1
        });
        let (t, d2) = refine_on_segments(&half, n, k, p);
        out.push(t);
        prev = Some((t, d2));
    }
    out
}

/// The nearest point to `p` on the two half-segments either side of half-sample `k`: its
/// fractional index and squared distance.
fn refine_on_segments(half: &dyn Fn(usize) -> DVec3, n: usize, k: usize, p: DVec3) -> (f64, f64) {
    let mut result = (f64::INFINITY, k as f64 / 2.0);
    for (a, b) in [(k + 2 * n - 1, k), (k, k + 1)] {
        let (pa, pb) = (half(a), half(b));
        let s = crate::geom::segment_param(p, pa, pb);
        let d = p.distance_squared(pa + (pb - pa) * s);
        if d < result.0 {
            result = (d, ((a as f64 + s) / 2.0).rem_euclid(n as f64));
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

/// Chooses exactly `d` of `excess.len()` slots (d ≤ len) for shaping stitches: more where
/// `excess` is larger, evenly spaced where it is flat. `phase` in `[0, 1)` shifts them along
/// the round.
#[cfg(test)]
pub(crate) fn spread(excess: &[f64], d: usize, phase: f64) -> Vec<bool> {
    diffuse(&amounts(excess, d), d, phase)
}

/// How much of a shaping stitch each slot should get (each at most 1, adding up to `d`).
fn amounts(excess: &[f64], d: usize) -> Vec<f64> {
    let len = excess.len();
    if d == 0 || len == 0 {
        return vec![0.0; len];
    }
    if d >= len {
        return vec![1.0; len];
    }
    // Smooth over about half the spacing between shaping stitches so noise in the contours
    // does not move them about, keeping the large-scale variation (an oval's ends).
    let half_width = (len / (2 * d)).clamp(1, 6).min(len / 2);
    let e: Vec<f64> = excess.iter().map(|x| x.max(0.0)).collect();
    let mean_e = e.iter().sum::<f64>() / len as f64;
    let floor = if mean_e > 0.0 { 0.5 * mean_e } else { 1.0 };
    let mut w = vec![0.0; len];
    for (i, wi) in w.iter_mut().enumerate() {
        let mut s = 0.0;
        for k in 0..=2 * half_width {
            s += e[(i + len + k - half_width) % len];
        }
        *wi = s / (2 * half_width + 1) as f64 + floor;
    }
    // Scale so that the amounts, each at most one stitch, add up to d.
    let min_w = w.iter().copied().fold(f64::INFINITY, f64::min);
    let total = |c: f64| w.iter().map(|x| (c * x).min(1.0)).sum::<f64>();
    let (mut lo, mut hi) = (0.0, d as f64 / min_w);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if total(mid) < d as f64 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    w.iter().map(|x| (hi * x).min(1.0)).collect()
}

/// Error diffusion of `a` (from [`amounts`]) into exactly `d` chosen slots.
fn diffuse(a: &[f64], d: usize, phase: f64) -> Vec<bool> {
    let len = a.len();
    let mut chosen = vec![false; len];
    if d == 0 || len == 0 {
        return chosen;
    }
    if d >= len {
        return vec![true; len];
    }
    let sum: f64 = a.iter().sum::<f64>().max(1e-300);
    // Error diffusion.
    let mut acc = phase.rem_euclid(1.0);
    let mut prev_floor = acc.floor();
    let mut carry = 0.0f64;
    let mut placed = 0;
    for i in 0..len {
        acc += a[i] * d as f64 / sum;
        let f = acc.floor();
        carry += f - prev_floor;
        prev_floor = f;
        if carry >= 1.0 && placed < d {
            chosen[i] = true;
            carry -= 1.0;
            placed += 1;
        }
    }
    // Rounding can leave one out: put it where the amount is largest.
    while placed < d {
        let Some(i) = (0..len)
            .filter(|&i| !chosen[i])
            .max_by(|&x, &y| a[x].total_cmp(&a[y]))
        else {
            break;
        };
        chosen[i] = true;
        placed += 1;
    }
    chosen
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
/// one cell, in order.
///
/// First a plan with only the `|m − n|` increases (or decreases) the counts need, spread by
/// [`amounts`] and [`diffuse`]; then [`refine`] may add inc/dec pairs where the plan would slant the stitches
/// by more than about a stitch and a half (a bent tube: incs on the outside of the bend, decs
/// on the inside), keeping to the plan everywhere else.
pub(crate) fn link(t: &[f64], n: usize, phase: f64, shaped_below: &[bool]) -> Vec<Cell> {
    let m = t.len() - 1;
    let x = invert(t, n);
    let away = distance_to_shaped(shaped_below, n);
    // Over below-stitch i lie x[i + 1] − x[i] stitches of this round; under stitch j lie
    // t[j + 1] − t[j] stitches of the round below.
    let (excess, d): (Vec<f64>, usize) = if m >= n {
        ((0..n).map(|i| x[i + 1] - x[i] - 1.0).collect(), m - n)
    } else {
        ((0..m).map(|j| t[j + 1] - t[j] - 1.0).collect(), n - m)
    };
    // Where on the round below a shaping slot sits.
    let below_of = |slot: usize| -> f64 { if m >= n { slot as f64 } else { t[slot] + 0.5 } };
    // Stagger: of a few evenly spread plans (phases a fraction of the spacing apart), take the
    // one whose shaping stitches sit furthest from those of the round below, so they do not
    // stack into ridges (math_crochet's staggered increases).
    let cap = (n as f64 / (2 * d.max(1)) as f64).max(1.0);
    let mut best: Option<(f64, Vec<bool>)> = None;
    let a = amounts(&excess, d);
    for c in 0..PHASES {
        let plan = diffuse(&a, d, phase + c as f64 / PHASES as f64);
        let score: f64 = plan
            .iter()
            .enumerate()
            .filter(|(_, on)| **on)
            .map(|(slot, _)| {
                let b = below_of(slot).rem_euclid(n as f64);
                let k = (b.round() as usize) % n;
                away[k].min(cap)
            })
            .sum();
        if best.as_ref().is_none_or(|(s, _)| score > *s + 1e-9) {
            best = Some((score, plan));
        }
    }
    let plan = best.map(|(_, p)| p).unwrap_or_default();
    let (plan_inc, plan_dec) = if m >= n {
        (plan, vec![false; m])
    } else {
        (vec![false; n], plan)
    };
    refine(&x, m, &plan_inc, &plan_dec).unwrap_or_else(|| follow(n, m, &plan_inc, &plan_dec))
}

/// Phases tried for the stagger.
const PHASES: usize = 6;

/// For every stitch of the round below, how many stitches away (cyclically) the nearest one
/// made by a shaping stitch is (`f64::INFINITY` when there is none).
fn distance_to_shaped(shaped: &[bool], n: usize) -> Vec<f64> {
    let mut away = vec![f64::INFINITY; n];
    if !shaped.iter().take(n).any(|&s| s) {
        return away;
    }
    // Two sweeps round the loop each way.
    let mut last = f64::INFINITY;
    for k in 0..2 * n {
        let i = k % n;
        last = if shaped.get(i).copied().unwrap_or(false) {
            0.0
        } else {
            last + 1.0
        };
        away[i] = away[i].min(last);
    }
    let mut last = f64::INFINITY;
    for k in (0..2 * n).rev() {
        let i = k % n;
        last = if shaped.get(i).copied().unwrap_or(false) {
            0.0
        } else {
            last + 1.0
        };
        away[i] = away[i].min(last);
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

/// Slant (in stitches) a cell may have at no cost: a regular round's cells lean by up to half
/// a stitch either way.
const FREE_SLANT: f64 = 0.75;
/// Cost of a shaping stitch the plan did not ask for, against the squared excess slant.
const UNPLANNED: f64 = 1.5;
/// How far (in stitches) the linking may stray from the correspondence.
const BAND: f64 = 5.0;

/// The cheapest monotone linking with only sc (1 below → 1 top), inc (1 → 2) and dec (2 → 1)
/// cells: dynamic programming over (stitches below consumed, stitches made), as AmiGo's and
/// autoknit's row couplings do. Cost: each cell's slant beyond [`FREE_SLANT`], squared (the
/// slant is how far its top is from where the correspondence `x` maps its bottom), plus
/// [`UNPLANNED`] for an inc or dec the plan does not have. `None` when no linking stays
/// within [`BAND`] of the correspondence.
fn refine(x: &[f64], m: usize, plan_inc: &[bool], plan_dec: &[bool]) -> Option<Vec<Cell>> {
    let n = x.len() - 1;
    let slant = |below: f64, top: f64| -> f64 {
        let s = (below - top).abs() - FREE_SLANT;
        if s > 0.0 { s * s } else { 0.0 }
    };
    let at = |i: f64| -> f64 {
        // The correspondence at a fractional index of the round below.
        let k = (i.floor() as usize).min(n.saturating_sub(1));
        x[k] + (x[k + 1] - x[k]) * (i - k as f64)
    };
    // Band of tops j for each i.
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
    let mut cost = vec![f64::INFINITY; size];
    let mut from = vec![0u8; size];
    let idx = |i: usize, j: usize| -> Option<usize> {
        (j >= lo[i] && j <= hi[i]).then(|| offset[i] + j - lo[i])
    };
    cost[idx(0, 0)?] = 0.0;
    for i in 1..=n {
        for j in lo[i]..=hi[i] {
            let here = offset[i] + j - lo[i];
            let mut best = (f64::INFINITY, 0u8);
            if j >= 1
                && let Some(p) = idx(i - 1, j - 1)
            {
                let c = cost[p] + slant(x[i - 1], (j - 1) as f64);
                if c < best.0 {
                    best = (c, 0);
                }
            }
            if j >= 2
                && let Some(p) = idx(i - 1, j - 2)
            {
                let extra = if plan_inc[i - 1] { 0.0 } else { UNPLANNED };
                let c = cost[p] + slant(x[i - 1], j as f64 - 1.5) + extra;
                if c < best.0 {
                    best = (c, 1);
                }
            }
            if i >= 2
                && j >= 1
                && let Some(p) = idx(i - 2, j - 1)
            {
                let extra = if plan_dec[j - 1] { 0.0 } else { UNPLANNED };
                let c = cost[p] + slant(at(i as f64 - 1.5), (j - 1) as f64) + extra;
                if c < best.0 {
                    best = (c, 2);
                }
            }
            cost[here] = best.0;
            from[here] = best.1;
        }
    }
    let end = idx(n, m)?;
    if !cost[end].is_finite() {
        return None;
    }
    let mut cells = Vec::with_capacity(n.max(m));
    let (mut i, mut j) = (n, m);
    while i > 0 || j > 0 {
        let k = idx(i, j)?;
        let (kind, di, dj) = match from[k] {
            0 => (StitchKind::Sc, 1, 1),
            1 => (StitchKind::Inc, 1, 2),
            _ => (StitchKind::Dec, 2, 1),
        };
        if i < di || j < dj {
            return None;
        }
        i -= di;
        j -= dj;
        cells.push(Cell {
            kind,
            below: i,
            top: j,
        });
    }
    cells.reverse();
    Some(cells)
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
    fn spread_places_exactly_d_evenly() {
        for len in 1..40 {
            for d in 0..=len {
                for phase in [0.0, 0.3, 0.99] {
                    let s = spread(&vec![0.0; len], d, phase);
                    assert_eq!(s.iter().filter(|&&b| b).count(), d, "len {len} d {d}");
                }
            }
        }
        let s = spread(&[0.0; 12], 3, 0.0);
        let at: Vec<usize> = (0..12).filter(|&i| s[i]).collect();
        assert_eq!(at, [3, 7, 11]);
    }

    #[test]
    fn spread_follows_the_density() {
        let mut excess = vec![0.0; 40];
        for x in &mut excess[15..25] {
            *x = 1.0;
        }
        let s = spread(&excess, 5, 0.0);
        let inside = (15..25).filter(|&i| s[i]).count();
        assert!(inside >= 3, "{s:?}");
    }

    #[test]
    fn links_cover_both_rounds() {
        for (n, m) in [(6, 12), (12, 18), (18, 9), (10, 10), (7, 13)] {
            let t: Vec<f64> = (0..=m).map(|j| j as f64 * n as f64 / m as f64).collect();
            let cells = link(&t, n, 0.4, &[]);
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
    fn inverse_of_a_line() {
        let t: Vec<f64> = (0..=12).map(|j| j as f64 / 2.0).collect();
        let x = invert(&t, 6);
        for (i, xi) in x.iter().enumerate() {
            assert!((xi - 2.0 * i as f64).abs() < 1e-12);
        }
    }
}
