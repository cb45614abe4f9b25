//! Specks: which stitches neighbour which on a piece, and merging areas of one yarn too small
//! to crochet into the yarn around them.

use std::cell::OnceCell;
use std::collections::BTreeMap;

use glam::Vec3;

use crate::pattern::PatchPattern;

/// Connected areas of one yarn with fewer stitches than this merge into the yarn around them:
/// a crocheter would not change yarn for one or two stitches, and they are mostly texture
/// noise (an anti-aliased border, a nostril).
pub const MIN_SPECK: usize = 4;

/// Each stitch's neighbours (flat stitch indices in working order), as [`neighbours`] finds
/// them: `graph[s]` lists those of stitch `s`, sorted, without repeats. Kept flat (one list
/// after another) rather than a list per stitch.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Neighbours {
    /// The neighbours of stitch `s` are `flat[start[s]..start[s + 1]]`.
    start: Vec<usize>,
    flat: Vec<usize>,
}

impl std::ops::Index<usize> for Neighbours {
    type Output = [usize];

    fn index(&self, s: usize) -> &[usize] {
        &self.flat[self.start[s]..self.start[s + 1]]
    }
}

impl Neighbours {
    /// From a list per stitch (each sorted, without repeats).
    #[cfg(test)]
    fn from_lists(lists: &[Vec<usize>]) -> Neighbours {
        let mut start = vec![0];
        let mut flat = Vec::new();
        for list in lists {
            flat.extend_from_slice(list);
            start.push(flat.len());
        }
        Neighbours { start, flat }
    }
}

/// The [`neighbours`] of every pattern's stitches, by pattern: what painting and the colour
/// plan both walk (the stitches do not move between them). Each pattern's are found when
/// first asked for: a piece of one yarn, or a palette of one, never needs them.
#[derive(Debug, Default)]
pub struct StitchLinks {
    of: Vec<OnceCell<Neighbours>>,
}

impl StitchLinks {
    /// Links for `count` patterns, none found yet.
    pub fn new(count: usize) -> StitchLinks {
        StitchLinks {
            of: (0..count).map(|_| OnceCell::new()).collect(),
        }
    }

    /// The neighbours of `pattern`'s stitches, pattern `i` of those these links are for
    /// (found now if not yet); `None` past the last.
    pub fn of(&self, i: usize, pattern: &PatchPattern) -> Option<&Neighbours> {
        Some(self.of.get(i)?.get_or_init(|| neighbours(pattern)))
    }
}

/// Each stitch's neighbours (flat stitch indices in working order): the stitches before and
/// after it in its round, and the nearest stitch (by position) in the rounds below and above,
/// both ways, so the graph is symmetric. Each list is sorted, without repeats.
pub(super) fn neighbours(pattern: &PatchPattern) -> Neighbours {
    let mut offsets = Vec::with_capacity(pattern.rounds.len() + 1);
    let mut n = 0;
    for r in &pattern.rounds {
        offsets.push(n);
        n += r.stitches.len();
    }
    offsets.push(n);
    let pos: Vec<Vec3> = pattern
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| Vec3::from_array(s.pos))
        .collect();
    let rounds: Vec<Round<'_>> = offsets
        .windows(2)
        .map(|w| Round::new(&pos[w[0]..w[1]]))
        .collect();
    // Every link (a, b), a != b, each way round; repeats are dropped below.
    let mut links: Vec<(u32, u32)> = Vec::with_capacity(4 * n);
    for (r, round) in rounds.iter().enumerate() {
        let (here, len) = (offsets[r], round.points.len());
        if len > 1 {
            links.extend((0..len).map(|i| ((here + i) as u32, (here + (i + 1) % len) as u32)));
        }
        let Some(next) = rounds.get(r + 1) else {
            continue;
        };
        if next.points.is_empty() || len == 0 {
            continue;
        }
        let above = offsets[r + 1];
        let mut hint = 0;
        for (i, &p) in round.points.iter().enumerate() {
            hint = next.nearest(p, hint);
            links.push(((here + i) as u32, (above + hint) as u32));
        }
        let mut hint = 0;
        for (j, &p) in next.points.iter().enumerate() {
            hint = round.nearest(p, hint);
            links.push(((here + hint) as u32, (above + j) as u32));
        }
    }
    // Gathered by stitch (counting how many links each has), then sorted and deduplicated
    // in place, each list moved down over the repeats dropped before it.
    let mut start = vec![0usize; n + 1];
    for &(a, b) in &links {
        if a != b {
            start[a as usize + 1] += 1;
            start[b as usize + 1] += 1;
        }
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut flat = vec![0usize; start[n]];
    for &(a, b) in &links {
        if a != b {
            let (a, b) = (a as usize, b as usize);
            flat[fill[a]] = b;
            fill[a] += 1;
            flat[fill[b]] = a;
            fill[b] += 1;
        }
    }
    let mut kept = 0;
    for i in 0..n {
        let (from, to) = (start[i], start[i + 1]);
        start[i] = kept;
        flat[from..to].sort_unstable();
        for k in from..to {
            if kept == start[i] || flat[kept - 1] != flat[k] {
                flat[kept] = flat[k];
                kept += 1;
            }
        }
    }
    start[n] = kept;
    flat.truncate(kept);
    Neighbours { start, flat }
}

/// Rounds of up to this many stitches are scanned whole by [`Round::nearest`].
const SCAN: usize = 64;

/// One round's stitch positions, with the finite ones in order along the axis the round
/// spreads most along, for [`Round::nearest`].
struct Round<'a> {
    points: &'a [Vec3],
    /// The axis (0, 1, 2: x, y, z).
    axis: usize,
    /// (coordinate along the axis, index) of every finite stitch, in order.
    sorted: Vec<(f32, u32)>,
}

impl<'a> Round<'a> {
    fn new(points: &'a [Vec3]) -> Round<'a> {
        let finite = || points.iter().enumerate().filter(|(_, p)| p.is_finite());
        let (lo, hi) = finite().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), (_, p)| {
            (lo.min(*p), hi.max(*p))
        });
        let spread = hi - lo;
        let axis = if spread.x >= spread.y && spread.x >= spread.z {
            0
        } else if spread.y >= spread.z {
            1
        } else {
            2
        };
        let mut sorted: Vec<(f32, u32)> = finite().map(|(j, p)| (p[axis], j as u32)).collect();
        sorted.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Round {
            points,
            axis,
            sorted,
        }
    }

    /// The index of the stitch nearest to `p`, the first of equally near ones (0 when none is
    /// at a finite distance): what a scan of every stitch finds. `hint` (the answer for the
    /// stitch before, say) is measured first; the walk then goes out from `p` both ways along
    /// the axis and stops where the distance along it alone is farther than the best (a
    /// rounded sum of squares is never less than one of its terms). A stitch that is not
    /// finite is never nearest.
    fn nearest(&self, p: Vec3, hint: usize) -> usize {
        // A short round is scanned whole: fewer branches than the walk, and as quick.
        if !p.is_finite() || self.points.len() <= SCAN {
            let mut best = (0, f32::INFINITY);
            for (j, q) in self.points.iter().enumerate() {
                let d = q.distance_squared(p);
                if d < best.1 {
                    best = (j, d);
                }
            }
            return best.0;
        }
        let mut best = (0usize, f32::INFINITY);
        let consider = |j: usize, best: &mut (usize, f32)| {
            let d = self.points[j].distance_squared(p);
            if d < best.1 || (d == best.1 && j < best.0) {
                *best = (j, d);
            }
        };
        if hint < self.points.len() {
            consider(hint, &mut best);
        }
        let at = p[self.axis];
        let from = self.sorted.partition_point(|&(x, _)| x < at);
        for &(x, j) in &self.sorted[from..] {
            let dx = x - at;
            if dx * dx > best.1 {
                break;
            }
            consider(j as usize, &mut best);
        }
        for &(x, j) in self.sorted[..from].iter().rev() {
            let dx = x - at;
            if dx * dx > best.1 {
                break;
            }
            consider(j as usize, &mut best);
        }
        best.0
    }
}

/// Recolours every connected area of one colour smaller than `min_size` stitches with the
/// colour most of its outside neighbours have (ties: the lower yarn index), until none is left.
pub(super) fn merge_specks(colours: &mut [u16], neighbours: &Neighbours, min_size: usize) {
    let n = colours.len();
    for _ in 0..16 {
        let mut changed = false;
        let mut seen = vec![false; n];
        for start in 0..n {
            if seen[start] {
                continue;
            }
            let colour = colours[start];
            let mut component = vec![start];
            seen[start] = true;
            let mut k = 0;
            while k < component.len() {
                let s = component[k];
                k += 1;
                for &t in &neighbours[s] {
                    if !seen[t] && colours[t] == colour {
                        seen[t] = true;
                        component.push(t);
                    }
                }
            }
            if component.len() >= min_size {
                continue;
            }
            let mut around: BTreeMap<u16, usize> = BTreeMap::new();
            for &s in &component {
                for &t in &neighbours[s] {
                    if colours[t] != colour {
                        *around.entry(colours[t]).or_default() += 1;
                    }
                }
            }
            let best = around
                .iter()
                .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
                .map(|(c, _)| *c);
            if let Some(c) = best {
                for &s in &component {
                    colours[s] = c;
                }
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_by_x_is_the_first_nearest_of_a_scan() {
        let mut z = 7u64;
        let mut next = move || {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((z >> 40) as f32 / (1u64 << 24) as f32) * 20.0 - 10.0
        };
        for len in [1, 2, 5, 40, 300] {
            let mut points: Vec<Vec3> = (0..len)
                .map(|_| Vec3::new(next().round(), next(), next().round() * 0.5))
                .collect();
            // Repeated points (ties) and a point that is not finite.
            if len > 4 {
                points[3] = points[1];
                points[4] = Vec3::new(f32::NAN, 0.0, 0.0);
            }
            let round = Round::new(&points);
            for k in 0..400 {
                let p = if k % 5 == 0 {
                    points[k % len]
                } else {
                    Vec3::new(next().round(), next(), next())
                };
                let mut scan = (0, f32::INFINITY);
                for (j, q) in points.iter().enumerate() {
                    let d = q.distance_squared(p);
                    if d < scan.1 {
                        scan = (j, d);
                    }
                }
                assert_eq!(round.nearest(p, k % (len + 1)), scan.0);
            }
            assert_eq!(round.nearest(Vec3::NAN, 1), 0);
        }
    }

    #[test]
    fn specks_merge_into_their_surroundings() {
        // A ring of 12 with two odd stitches, and a lone stitch of a third colour.
        let mut colours = vec![0u16; 12];
        colours[3] = 1;
        colours[4] = 1;
        colours[9] = 2;
        let lists: Vec<Vec<usize>> = (0..12)
            .map(|i| {
                let mut list = vec![(i + 11) % 12, (i + 1) % 12];
                list.sort_unstable();
                list
            })
            .collect();
        let neighbours = Neighbours::from_lists(&lists);
        merge_specks(&mut colours, &neighbours, 3);
        assert_eq!(colours, vec![0; 12]);
        // An area of the minimum size stays.
        let mut colours = vec![0u16; 12];
        colours[3..6].fill(1);
        merge_specks(&mut colours, &neighbours, 3);
        assert_eq!(colours.iter().filter(|&&c| c == 1).count(), 3);
    }
}
