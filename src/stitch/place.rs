//! Where a round's shaping stitches go: the `d` increases (or decreases) the counts need,
//! spaced as evenly as whole numbers allow within the stretch of the round that needs them,
//! never side by side where the round has room to part them, and offset by about half a
//! spacing from the previous shaping round so they do not stack into columns.
//!
//! The density of shaping along the round comes from the correspondence between the rounds
//! (how many stitches of one lie over each stitch of the other). Where it is even all round
//! (a ball, a limb: [`is_even`]), the stitches are placed exactly evenly, so a round whose
//! count allows it reads as one repeat (`[sc 3, inc] x6`). Elsewhere they follow the density
//! (a snout's incs on one side), each slot taking at most half a stitch's worth so two never
//! touch. The positions are the density's quantiles `k + φ`, and the phase φ is the one that
//! keeps them furthest from the previous shaping round's.

/// Phases tried for the stagger.
const PHASES: usize = 16;

/// How far (in shaping stitches) the correspondence may stray from an even spread for the
/// round to be worked evenly all round.
const EVEN_SPREAD: f64 = 1.0;

/// Whether the shaping between a round of `m` stitches and the round below of `n` (with the
/// inverse correspondence `x`: below-stitch `i` lies under `x[i]` of this round) is spread
/// evenly all round: the cumulative shaping the geometry asks for stays within
/// [`EVEN_SPREAD`] shaping stitches of a straight line (an offset allowed).
pub(crate) fn is_even(x: &[f64], m: usize) -> bool {
    let n = x.len().saturating_sub(1);
    if n == 0 || m == n {
        return true;
    }
    let d = m.abs_diff(n) as f64;
    let ratio = m as f64 / n as f64;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, xi) in x.iter().enumerate() {
        let dev = xi - i as f64 * ratio;
        lo = lo.min(dev);
        hi = hi.max(dev);
    }
    0.5 * (hi - lo) <= EVEN_SPREAD + 0.05 * d
}

/// Chooses exactly `d` of `excess.len()` slots (`d ≤ len`). `even`: spread them evenly all
/// round, else by `excess` (where the round needs them; never side by side if `apart` and
/// there is room). `away(slot)`: how far, in slots, the slot is from the last shaping round's
/// stitches and from the one before's (`f64::INFINITY` where there are none).
pub(crate) fn place(
    excess: &[f64],
    d: usize,
    even: bool,
    apart: bool,
    away: &dyn Fn(usize) -> (f64, f64),
) -> Vec<bool> {
    let len = excess.len();
    if d == 0 || len == 0 {
        return vec![false; len];
    }
    if d >= len {
        return vec![true; len];
    }
    let a = if even {
        vec![d as f64 / len as f64; len]
    } else {
        amounts(excess, d, apart)
    };
    let cut = thresholds(&a, d);
    let rising = cut.windows(2).all(|w| w[0] <= w[1]);
    // A slot's share of a plan's score, worked out the first time a plan holds it.
    let mut share: Vec<Option<f64>> = vec![None; len];
    let mut plan = Vec::with_capacity(d);
    let mut best: Option<(f64, Vec<usize>)> = None;
    for c in 0..PHASES {
        // From the middle phase outward, so ties keep the stitches centred on their slots.
        let phase = (0.5 + c as f64 / PHASES as f64).fract();
        quantiles(&a, (&cut, rising), d, phase, &mut plan);
        let score: f64 = plan
            .iter()
            .map(|&slot| {
                *share[slot].get_or_insert_with(|| {
                    // Up to 0.4 of a spacing from the last shaping round, and (counting half)
                    // a quarter from the one before, so the phases turn round rather than
                    // alternate into columns two rounds apart.
                    let spacing = 1.0 / a[slot].max(1e-9);
                    let (last, before) = away(slot);
                    last.min(0.4 * spacing) + 0.5 * before.min(0.25 * spacing)
                })
            })
            .sum();
        if best.as_ref().is_none_or(|(s, _)| score > *s + 1e-9) {
            let (s, slots) = best.get_or_insert_with(|| (score, Vec::with_capacity(d)));
            *s = score;
            slots.clone_from(&plan);
        }
    }
    let mut chosen = vec![false; len];
    for slot in best.map(|(_, p)| p).unwrap_or_default() {
        chosen[slot] = true;
    }
    chosen
}

/// How much of a shaping stitch each slot should get: the excess smoothed over about half a
/// spacing, with a floor so that some reaches everywhere, scaled to add up to `d`, each at
/// most half a stitch where the round has room and `apart` (so no two shaping stitches touch)
/// and at most one otherwise.
pub(crate) fn amounts(excess: &[f64], d: usize, apart: bool) -> Vec<f64> {
    let len = excess.len();
    if d == 0 || len == 0 {
        return vec![0.0; len];
    }
    if d >= len {
        return vec![1.0; len];
    }
    let cap = if apart && 2 * d <= len { 0.5 } else { 1.0 };
    let half_width = (len / (2 * d)).clamp(1, 6).min(len / 2);
    let e: Vec<f64> = excess.iter().map(|x| x.max(0.0)).collect();
    let mean_e = e.iter().sum::<f64>() / len as f64;
    let floor = if mean_e > 0.0 { 0.5 * mean_e } else { 1.0 };
    let mut w = vec![0.0; len];
    for (i, wi) in w.iter_mut().enumerate() {
        let mut s = 0.0;
        // The window's slots round the loop: one division for the first, then a step each.
        let mut at = (i + len - half_width) % len;
        for _ in 0..=2 * half_width {
            s += e[at];
            at = if at + 1 == len { 0 } else { at + 1 };
        }
        *wi = s / (2 * half_width + 1) as f64 + floor;
    }
    let min_w = w.iter().copied().fold(f64::INFINITY, f64::min);
    let total = |c: f64| w.iter().map(|x| (c * x).min(cap)).sum::<f64>();
    let (mut lo, mut hi) = (0.0, d as f64 / min_w);
    // Whether `total` was measured at `lo` (below `d`) and at `hi` (not below).
    let (mut lo_known, mut hi_known) = (false, false);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        // A midpoint that is an end already measured would be measured the same again and
        // leave both ends where they are, every halving after: the search has ended.
        if (mid == lo && lo_known) || (mid == hi && hi_known) {
            break;
        }
        if total(mid) < d as f64 {
            lo = mid;
            lo_known = true;
        } else {
            hi = mid;
            hi_known = true;
        }
    }
    w.iter().map(|x| (hi * x).min(cap)).collect()
}

/// What every phase's [`quantiles`] compare with, the same for all of them: for each slot, the
/// amounts up to and including it, scaled to add up to `d`, less a margin of 1e-9.
fn thresholds(a: &[f64], d: usize) -> Vec<f64> {
    let sum: f64 = a.iter().sum::<f64>().max(1e-300);
    let scale = d as f64 / sum;
    let mut acc = 0.0;
    a.iter()
        .map(|&x| {
            let next = acc + x * scale;
            acc = next;
            next - 1e-9
        })
        .collect()
}

/// The slots (in order, into `slots`) holding the quantiles `k + phase` (k = 0..d) of the
/// amounts `a`: exactly `d` slots, evenly by the amounts. Slot by slot, the next quantile
/// goes into the first slot after the last one taken whose threshold (`cut`, from
/// [`thresholds`]) passes it; the thresholds rise with the slots (the amounts are never
/// negative), so that slot is found by halving, with a walk where they do not (`rising`
/// says which, the same for every phase).
fn quantiles(
    a: &[f64],
    (cut, rising): (&[f64], bool),
    d: usize,
    phase: f64,
    slots: &mut Vec<usize>,
) {
    let len = a.len();
    slots.clear();
    let mut from = 0;
    for k in 0..d {
        let q = k as f64 + phase;
        let i = if rising {
            from + cut[from..].partition_point(|&c| c <= q)
        } else {
            (from..len).find(|&i| q < cut[i]).unwrap_or(len)
        };
        if i == len {
            break;
        }
        slots.push(i);
        from = i + 1;
    }
    // Rounding can leave one out: put it where the amount is largest.
    if slots.len() < d {
        while slots.len() < d {
            let Some(i) = (0..len)
                .filter(|i| !slots.contains(i))
                .max_by(|&x, &y| a[x].total_cmp(&a[y]))
            else {
                break;
            };
            slots.push(i);
        }
        slots.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(s: &[bool]) -> Vec<usize> {
        (0..s.len()).filter(|&i| s[i]).collect()
    }

    #[test]
    fn exactly_d_slots() {
        for len in 1..40 {
            for d in 0..=len {
                for even in [false, true] {
                    let s = place(&vec![0.0; len], d, even, true, &|_| {
                        (f64::INFINITY, f64::INFINITY)
                    });
                    assert_eq!(s.iter().filter(|&&b| b).count(), d, "len {len} d {d}");
                }
            }
        }
    }

    #[test]
    fn even_rounds_are_one_repeat() {
        let s = place(&[0.0; 30], 6, true, true, &|_| {
            (f64::INFINITY, f64::INFINITY)
        });
        let a = at(&s);
        for w in a.windows(2) {
            assert_eq!(w[1] - w[0], 5, "{a:?}");
        }
    }

    #[test]
    fn the_next_round_sits_half_a_spacing_away() {
        let first = at(&place(&[0.0; 24], 6, true, true, &|_| {
            (f64::INFINITY, f64::INFINITY)
        }));
        let away = |slot: usize| {
            first
                .iter()
                .map(|&f| {
                    let x = slot.abs_diff(f);
                    x.min(24 - x) as f64
                })
                .fold(f64::INFINITY, f64::min)
        };
        let away2 = |slot: usize| (away(slot), f64::INFINITY);
        let second = at(&place(&[0.0; 24], 6, true, true, &away2));
        for s in &second {
            assert_eq!(away(*s), 2.0, "{first:?} {second:?}");
        }
    }

    #[test]
    fn concentrated_shaping_stays_where_needed_and_apart() {
        let mut excess = vec![0.0; 40];
        for x in &mut excess[15..25] {
            *x = 1.0;
        }
        let s = place(&excess, 5, false, true, &|_| (f64::INFINITY, f64::INFINITY));
        let a = at(&s);
        assert!(
            a.iter().filter(|&&i| (12..28).contains(&i)).count() >= 3,
            "{a:?}"
        );
        for w in a.windows(2) {
            assert!(w[1] - w[0] >= 2, "{a:?}");
        }
    }

    /// The earlier placing: every phase's quantiles found slot by slot into a fresh list of
    /// flags, every chosen slot's share worked out anew, the amounts halved 60 times.
    fn place_before(
        excess: &[f64],
        d: usize,
        even: bool,
        apart: bool,
        away: &dyn Fn(usize) -> (f64, f64),
    ) -> Vec<bool> {
        let len = excess.len();
        if d == 0 || len == 0 {
            return vec![false; len];
        }
        if d >= len {
            return vec![true; len];
        }
        let a = if even {
            vec![d as f64 / len as f64; len]
        } else {
            // The halving run all 60 times.
            let cap = if apart && 2 * d <= len { 0.5 } else { 1.0 };
            let w: Vec<f64> = {
                let half_width = (len / (2 * d)).clamp(1, 6).min(len / 2);
                let e: Vec<f64> = excess.iter().map(|x| x.max(0.0)).collect();
                let mean_e = e.iter().sum::<f64>() / len as f64;
                let floor = if mean_e > 0.0 { 0.5 * mean_e } else { 1.0 };
                (0..len)
                    .map(|i| {
                        let mut s = 0.0;
                        for k in 0..=2 * half_width {
                            s += e[(i + len - half_width + k) % len];
                        }
                        s / (2 * half_width + 1) as f64 + floor
                    })
                    .collect()
            };
            let min_w = w.iter().copied().fold(f64::INFINITY, f64::min);
            let total = |c: f64| w.iter().map(|x| (c * x).min(cap)).sum::<f64>();
            let (mut lo, mut hi) = (0.0, d as f64 / min_w);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if total(mid) < d as f64 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let full: Vec<f64> = w.iter().map(|x| (hi * x).min(cap)).collect();
            assert_eq!(amounts(excess, d, apart), full);
            full
        };
        let quantiles = |phase: f64| -> Vec<bool> {
            let sum: f64 = a.iter().sum::<f64>().max(1e-300);
            let scale = d as f64 / sum;
            let mut chosen = vec![false; len];
            let (mut acc, mut k) = (0.0, 0usize);
            for i in 0..len {
                let next = acc + a[i] * scale;
                if k < d && (k as f64 + phase) < next - 1e-9 {
                    chosen[i] = true;
                    k += 1;
                }
                acc = next;
            }
            while k < d {
                let Some(i) = (0..len)
                    .filter(|&i| !chosen[i])
                    .max_by(|&x, &y| a[x].total_cmp(&a[y]))
                else {
                    break;
                };
                chosen[i] = true;
                k += 1;
            }
            chosen
        };
        let mut best: Option<(f64, Vec<bool>)> = None;
        for c in 0..PHASES {
            let phase = (0.5 + c as f64 / PHASES as f64).fract();
            let plan = quantiles(phase);
            let score: f64 = plan
                .iter()
                .enumerate()
                .filter(|(_, on)| **on)
                .map(|(slot, _)| {
                    let spacing = 1.0 / a[slot].max(1e-9);
                    let (last, before) = away(slot);
                    last.min(0.4 * spacing) + 0.5 * before.min(0.25 * spacing)
                })
                .sum();
            if best.as_ref().is_none_or(|(s, _)| score > *s + 1e-9) {
                best = Some((score, plan));
            }
        }
        best.map(|(_, p)| p).unwrap_or_default()
    }

    #[test]
    fn placing_is_the_earlier_placing() {
        let mut z = 5u64;
        let mut next = move || {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..3000u32 {
            let len = 1 + (next() * 120.0) as usize;
            let d = (next() * (len as f64 * 0.6)) as usize;
            let spiky = case.is_multiple_of(3);
            let excess: Vec<f64> = (0..len)
                .map(|_| {
                    let x = next() * 2.0 - 0.7;
                    if spiky && next() < 0.8 { -0.2 } else { x }
                })
                .collect();
            let marked: Vec<bool> = (0..len).map(|_| next() < 0.1).collect();
            let away = |slot: usize| {
                let dist = |i: usize| -> f64 {
                    (0..len)
                        .filter(|&j| marked[j])
                        .map(|j| {
                            let x = i.abs_diff(j);
                            x.min(len - x) as f64
                        })
                        .fold(f64::INFINITY, f64::min)
                };
                (dist(slot), dist((slot + 3) % len))
            };
            for even in [false, true] {
                for apart in [false, true] {
                    assert_eq!(
                        place(&excess, d, even, apart, &away),
                        place_before(&excess, d, even, apart, &away),
                        "case {case}"
                    );
                }
            }
        }
    }

    #[test]
    fn evenness_of_a_correspondence() {
        // 30 → 36 linearly: even. All six incs in one stretch: not.
        let x: Vec<f64> = (0..=30).map(|i| i as f64 * 1.2).collect();
        assert!(is_even(&x, 36));
        let x: Vec<f64> = (0..=30)
            .map(|i| i as f64 + (i as f64 - 10.0).clamp(0.0, 6.0))
            .collect();
        assert!(!is_even(&x, 36));
    }
}
