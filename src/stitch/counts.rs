//! Each round's stitch count: a smooth sequence that follows the surface's own counts
//! (`round(length / w)` of every contour) but that a crocheter can work without ruffles.
//!
//! * Round 1 into a magic ring has `ring` stitches (round(2πh/w): 6 when rows are as tall as
//!   stitches are wide), round 1 into a chain between half and double the chain's loops.
//! * Round 2 at most doubles (or halves) round 1; after it no round changes by more than
//!   `step` stitches (the 1.3 · 2πh/w), and never more than double or half. Where the
//!   contours ask for more (a jump between wrap sides, a branch), the change is spread over the
//!   neighbouring rounds by least squares, so the rounds either side take their share.
//! * A single round that sticks out (a contour longer than both neighbours) is smoothed with
//!   its neighbours first (a median of three): following it would make a ruffle.
//! * Where a round's shaping goes all the way round (`round[r]`), counts whose change divides
//!   the round below (so the round is one unit repeated: `[sc 3, inc] x6`) are preferred, as
//!   long as they cost no more than a count about one stitch (or one in 25) off the
//!   surface's; the last round, which is sewn on, keeps to its own.
//!
//! Dynamic programming over (round, count) with a band of counts each round can reach.

/// Cost of a change of count, per stitch (a tie-break towards even rounds in noisy contours).
const CHANGE: f64 = 0.02;
/// How much more the last round's count (the edge that is sewn on) keeps to its contour.
const EDGE: f64 = 6.0;
/// What round 1 round a chain costs when it is odd or fewer than the chain's loops.
const UNEVEN_START: f64 = 1e3;
/// The worth of a clean repeat, against the squared relative error of a count.
const CLEAN: f64 = 1.05;

/// The counts of every round, in working order.
///
/// `want[r]`: the surface's own count of round r; `chain`: the loops of a foundation chain
/// (`None` for a magic ring of `ring` stitches); `step`: the largest change after round 2;
/// `round[r]`: whether round r's shaping is spread all the way round (clean repeats wanted);
/// `min_round`: the fewest stitches of a round.
pub(crate) fn counts(
    want: &[usize],
    chain: Option<usize>,
    ring: usize,
    step: usize,
    round: &[bool],
    min_round: usize,
) -> Vec<usize> {
    counts_bounded(want, chain, ring, step, round, min_round, true)
}

/// [`counts`], with the bound of the states worth measuring (`bounded`) or without (every
/// state measured, for the tests to compare with).
fn counts_bounded(
    want: &[usize],
    chain: Option<usize>,
    ring: usize,
    step: usize,
    round: &[bool],
    min_round: usize,
    bounded: bool,
) -> Vec<usize> {
    let len = want.len();
    if len == 0 {
        return Vec::new();
    }
    let target = median3(want);
    let step = step.max(1);
    // The band of counts each round may take: what the round below can reach, kept near
    // the surface's count (but never empty).
    let mut lo = vec![0usize; len];
    let mut hi = vec![0usize; len];
    for r in 0..len {
        let (reach_lo, reach_hi) = match (r, chain) {
            (0, None) => (ring, ring),
            (0, Some(base)) => (base.div_ceil(2), 2 * base),
            (1, _) => (lo[0].div_ceil(2), 2 * hi[0]),
            _ => (
                lo[r - 1].saturating_sub(step).max(lo[r - 1].div_ceil(2)),
                (hi[r - 1] + step).min(2 * hi[r - 1]),
            ),
        };
        let reach_lo = reach_lo.max(min_round);
        let reach_hi = reach_hi.max(reach_lo);
        let t = target[r];
        let near_lo = (t / 2).saturating_sub(3 * step);
        let near_hi = 2 * t + 3 * step;
        let (a, b) = (reach_lo.max(near_lo), reach_hi.min(near_hi));
        if a <= b {
            lo[r] = a;
            hi[r] = b;
        } else if near_hi < reach_lo {
            lo[r] = reach_lo;
            hi[r] = reach_lo;
        } else {
            lo[r] = reach_hi;
            hi[r] = reach_hi;
        }
    }
    // Forward pass: cheapest cost of every (round, count), and where it came from.
    // The last round is sewn to its neighbour along the seam: it keeps closer to its length.
    let fidelity = |r: usize, c: usize| -> f64 {
        let t = target[r].max(1) as f64;
        let e = c as f64 - t;
        let weight = if r + 1 == len { EDGE } else { 1.0 };
        weight * e * e / t
    };
    // What a clean repeat is worth: about the fidelity cost of a count one stitch (or one in
    // 25) off the surface's; nothing on the last round, whose length is sewn on.
    let clean_penalty = |r: usize| -> f64 {
        if r + 1 == len {
            return 0.0;
        }
        let t = target[r].max(1) as f64;
        CLEAN * (1.0f64).max(t / 25.0).powi(2) / t
    };
    let mut cost: Vec<Vec<f64>> = Vec::with_capacity(len);
    let mut from: Vec<Vec<usize>> = Vec::with_capacity(len);
    // Round 1 round a foundation chain is worked as every published oval starts: an even
    // count, no fewer than the chain's loops, so that its incs go alike at the chain's two
    // ends (`[sc 2, inc x2] x2`, not `inc x3, sc, inc x2`). Another count only where the band
    // leaves no such one.
    let start = |c: usize| match chain {
        Some(base) if !c.is_multiple_of(2) || c < base => UNEVEN_START,
        _ => 0.0,
    };
    cost.push((lo[0]..=hi[0]).map(|c| fidelity(0, c) + start(c)).collect());
    from.push(vec![0; hi[0] - lo[0] + 1]);
    // The counts the round below may have for a count c of round r.
    let reach_below = |r: usize, c: usize| {
        if r == 1 {
            (c.div_ceil(2), 2 * c)
        } else {
            (
                c.saturating_sub(step).max(c.div_ceil(2)),
                (c + step).min(2 * c),
            )
        }
    };
    // Whether round r wants clean repeats, and what a repeat that is not clean costs there.
    let repeats = |r: usize| (round.get(r).copied().unwrap_or(false), clean_penalty(r));
    // The cost of count c worked over count p below, from `below`, the cost of p: the change
    // and, where clean repeats are wanted, the penalty of one that is not.
    let over = |below: f64, p: usize, c: usize, (even, penalty): (bool, f64)| -> f64 {
        let d = c.abs_diff(p);
        let mut k = below + CHANGE * d as f64;
        if even && d > 0 && (d == 1 || !p.is_multiple_of(d)) {
            k += penalty;
        }
        k
    };
    // Costs only grow along a path, so a (round, count) dearer than some whole path is on no
    // cheapest one: it is left at infinity (not worked out) and, as the round below, not
    // looked at. The chosen path's states cost no more than that path, so each is found as
    // it would be without the bound, while any other state can only come out dearer (a least
    // over fewer candidates): the same counts, from far fewer states measured.
    let bound = if !bounded {
        f64::INFINITY
    } else {
        // The path: round 1 at its cheapest count, each next round at the count nearest its
        // own that can be worked over the last (none: no bound).
        let row0 = |c: usize| cost[0][c - lo[0]];
        let mut p = (lo[0]..=hi[0])
            .min_by(|&a, &b| row0(a).total_cmp(&row0(b)))
            .unwrap_or(lo[0]);
        let mut total = row0(p);
        for r in 1..len {
            let reachable = |c: &usize| {
                let (p_lo, p_hi) = reach_below(r, *c);
                (p_lo..=p_hi).contains(&p)
            };
            let Some(c) = (lo[r]..=hi[r])
                .filter(reachable)
                .min_by_key(|c| c.abs_diff(target[r]))
            else {
                total = f64::INFINITY;
                break;
            };
            total = over(total, p, c, repeats(r)) + fidelity(r, c);
            p = c;
        }
        // Worked out as the programme works out the same path, it is no less than what the
        // programme finds; the margin is only for safety.
        total * (1.0 + 1e-9)
    };
    for r in 1..len {
        let mut row = Vec::with_capacity(hi[r] - lo[r] + 1);
        let mut back = Vec::with_capacity(hi[r] - lo[r] + 1);
        let wants = repeats(r);
        // The counts of the round below that are not dearer than the bound lie in first..=last.
        let below = &cost[r - 1];
        let alive = |p: &usize| below[p - lo[r - 1]] <= bound;
        let first = (lo[r - 1]..=hi[r - 1]).find(alive).unwrap_or(usize::MAX);
        let last = (lo[r - 1]..=hi[r - 1]).rfind(alive).unwrap_or(0);
        for c in lo[r]..=hi[r] {
            let mut best = (f64::INFINITY, lo[r - 1]);
            // A count whose own fidelity is dearer than the bound is on no cheapest path.
            if fidelity(r, c) <= bound {
                let (p_lo, p_hi) = reach_below(r, c);
                for p in p_lo.max(first)..=p_hi.min(last) {
                    let k = over(below[p - lo[r - 1]], p, c, wants);
                    if k < best.0 {
                        best = (k, p);
                    }
                }
            }
            row.push(best.0 + fidelity(r, c));
            back.push(best.1);
        }
        cost.push(row);
        from.push(back);
    }
    // Backtrack from the cheapest last count.
    let last = len - 1;
    let mut c = (lo[last]..=hi[last])
        .min_by(|&a, &b| cost[last][a - lo[last]].total_cmp(&cost[last][b - lo[last]]))
        .unwrap_or(lo[last]);
    let mut out = vec![0; len];
    for r in (0..len).rev() {
        out[r] = c;
        if r > 0 {
            c = from[r][c - lo[r]];
        }
    }
    out
}

/// Each count replaced by the median of it and its neighbours (the ends kept).
fn median3(v: &[usize]) -> Vec<usize> {
    let mut out = v.to_vec();
    for i in 1..v.len().saturating_sub(1) {
        let mut w = [v[i - 1], v[i], v[i + 1]];
        w.sort_unstable();
        out[i] = w[1];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(c: &[usize], chain: Option<usize>, ring: usize, step: usize) {
        if chain.is_none() {
            assert_eq!(c[0], ring);
        }
        for r in 1..c.len() {
            assert!(c[r] <= 2 * c[r - 1] && 2 * c[r] >= c[r - 1], "{c:?}");
            if r >= 2 {
                assert!(c[r].abs_diff(c[r - 1]) <= step, "{c:?}");
            }
        }
    }

    /// The bound leaves every count as measuring every state gives it, on random contours'
    /// counts (smooth, jumping, noisy; magic rings and chains; clean repeats wanted or not).
    #[test]
    fn the_bound_changes_no_count() {
        let mut seed = 11u64;
        let mut next = |n: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % n
        };
        for case in 0..3000 {
            let len = 1 + next(30) as usize;
            let mut w = 3 + next(20) as i64;
            let want: Vec<usize> = (0..len)
                .map(|_| {
                    w += match next(10) {
                        0 => next(60) as i64 - 30,
                        1..=5 => next(9) as i64 - 2,
                        _ => next(3) as i64 - 1,
                    };
                    w = w.clamp(3, 400);
                    w as usize
                })
                .collect();
            let chain = (case % 4 == 0).then(|| 2 + next(20) as usize);
            let ring = 3 + next(10) as usize;
            let step = 1 + next(12) as usize;
            let round: Vec<bool> = (0..len).map(|_| next(2) == 0).collect();
            let min_round = 3;
            let args = (&want[..], chain, ring, step, &round[..], min_round);
            assert_eq!(
                counts_bounded(args.0, args.1, args.2, args.3, args.4, args.5, true),
                counts_bounded(args.0, args.1, args.2, args.3, args.4, args.5, false),
                "{want:?} {chain:?} {ring} {step} {round:?}"
            );
        }
    }

    #[test]
    fn a_disk_grows_by_six() {
        let want: Vec<usize> = (1..=10).map(|k| 6 * k).collect();
        let c = counts(&want, None, 6, 8, &[true; 10], 3);
        assert_eq!(c, want);
    }

    #[test]
    fn jumps_are_spread_over_the_neighbours() {
        let want = [6, 12, 18, 20, 22, 50, 52, 54, 54];
        let c = counts(&want, None, 6, 8, &[false; 9], 3);
        check(&c, None, 6, 8);
        // The jump of 28 is taken over several rounds, before and after it.
        assert!(c[4] > 22 && c[5] < 50, "{c:?}");
    }

    #[test]
    fn a_ruffle_is_smoothed_away() {
        let want = [6, 12, 18, 24, 30, 30, 38, 30, 30, 30];
        let c = counts(&want, None, 6, 8, &[false; 10], 3);
        assert_eq!(c[6], 30, "{c:?}");
    }

    #[test]
    fn round_pieces_take_clean_repeats() {
        let want = [6, 12, 17, 23, 29, 35, 40, 44, 47, 48];
        let round = [true; 10];
        let c = counts(&want, None, 6, 8, &round, 3);
        check(&c, None, 6, 8);
        for r in 1..c.len() {
            let d = c[r].abs_diff(c[r - 1]);
            assert!(d == 0 || (d > 1 && c[r - 1].is_multiple_of(d)), "{c:?}");
            assert!(c[r].abs_diff(want[r]) * 6 <= want[r] + 6, "{c:?}");
        }
    }

    #[test]
    fn decreases_are_limited_too() {
        let want = [6, 12, 18, 40, 40, 30, 12, 6];
        let c = counts(&want, None, 6, 8, &[false; 8], 3);
        check(&c, None, 6, 8);
    }

    #[test]
    fn a_chain_start_stays_within_its_loops() {
        let want = [30, 36, 42];
        let c = counts(&want, Some(10), 6, 8, &[false; 3], 3);
        assert!(c[0] <= 20, "{c:?}");
        check(&c, Some(10), 6, 8);
    }

    #[test]
    fn round_one_round_a_chain_is_even_and_never_fewer_than_its_loops() {
        // The teddy's arm: a chain of 3 loops a side, its first contour 11 stitches long.
        for (want, base) in [([11, 16, 18], 6), ([9, 14, 18], 10), ([27, 33, 38], 16)] {
            let c = counts(&want, Some(base), 6, 8, &[false; 3], 3);
            assert!(
                c[0].is_multiple_of(2) && c[0] >= base,
                "{want:?} {base}: {c:?}"
            );
            check(&c, Some(base), 6, 8);
        }
    }
}
