//! Specks: which stitches neighbour which on a piece, and merging areas of one yarn too small
//! to crochet into the yarn around them.

use std::collections::BTreeMap;

use crate::pattern::PatchPattern;

/// Connected areas of one yarn with fewer stitches than this merge into the yarn around them:
/// a crocheter would not change yarn for one or two stitches, and they are mostly texture
/// noise (an anti-aliased border, a nostril).
pub const MIN_SPECK: usize = 4;

/// Each stitch's neighbours (flat stitch indices in working order): the stitches before and
/// after it in its round, and the nearest stitch (by position) in the rounds below and above,
/// both ways, so the graph is symmetric.
pub(super) fn neighbours(pattern: &PatchPattern) -> Vec<Vec<usize>> {
    let mut offsets = Vec::with_capacity(pattern.rounds.len());
    let mut n = 0;
    for r in &pattern.rounds {
        offsets.push(n);
        n += r.stitches.len();
    }
    let mut edges: Vec<Vec<usize>> = vec![Vec::new(); n];
    let link = |a: usize, b: usize, edges: &mut Vec<Vec<usize>>| {
        if a != b {
            edges[a].push(b);
            edges[b].push(a);
        }
    };
    let pos = |s: &crate::pattern::Stitch| glam::Vec3::from_array(s.pos);
    for (r, round) in pattern.rounds.iter().enumerate() {
        let len = round.stitches.len();
        for i in 0..len {
            if len > 1 {
                link(offsets[r] + i, offsets[r] + (i + 1) % len, &mut edges);
            }
        }
        let Some(next) = pattern.rounds.get(r + 1) else {
            continue;
        };
        if next.stitches.is_empty() || len == 0 {
            continue;
        }
        // Brute force: rounds have at most a few hundred stitches.
        let nearest_in = |p: glam::Vec3, round: &crate::pattern::Round| {
            let mut best = (0, f32::INFINITY);
            for (j, s) in round.stitches.iter().enumerate() {
                let d = pos(s).distance_squared(p);
                if d < best.1 {
                    best = (j, d);
                }
            }
            best.0
        };
        for (i, s) in round.stitches.iter().enumerate() {
            let j = nearest_in(pos(s), next);
            link(offsets[r] + i, offsets[r + 1] + j, &mut edges);
        }
        for (j, s) in next.stitches.iter().enumerate() {
            let i = nearest_in(pos(s), round);
            link(offsets[r] + i, offsets[r + 1] + j, &mut edges);
        }
    }
    for e in &mut edges {
        e.sort_unstable();
        e.dedup();
    }
    edges
}

/// Recolours every connected area of one colour smaller than `min_size` stitches with the
/// colour most of its outside neighbours have (ties: the lower yarn index), until none is left.
pub(super) fn merge_specks(colours: &mut [u16], neighbours: &[Vec<usize>], min_size: usize) {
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
    fn specks_merge_into_their_surroundings() {
        // A ring of 12 with two odd stitches, and a lone stitch of a third colour.
        let mut colours = vec![0u16; 12];
        colours[3] = 1;
        colours[4] = 1;
        colours[9] = 2;
        let neighbours: Vec<Vec<usize>> =
            (0..12).map(|i| vec![(i + 11) % 12, (i + 1) % 12]).collect();
        merge_specks(&mut colours, &neighbours, 3);
        assert_eq!(colours, vec![0; 12]);
        // An area of the minimum size stays.
        let mut colours = vec![0u16; 12];
        colours[3..6].fill(1);
        merge_specks(&mut colours, &neighbours, 3);
        assert_eq!(colours.iter().filter(|&&c| c == 1).count(), 3);
    }
}
