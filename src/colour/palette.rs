//! The palette: colours in CIELAB, a deterministic k-means that never splits a colour into
//! shades closer than [`MIN_YARN_DELTA_E`], and dropping yarns that only trace the borders
//! between two others ([`drop_blends`]).

use lab::Lab;

/// Two colours closer than this (CIE76 ΔE) are one yarn: the palette never splits a colour
/// into shades a crocheter could not tell apart.
pub const MIN_YARN_DELTA_E: f32 = 10.0;

pub(super) type Lab3 = [f32; 3];

pub(super) fn lab_of(rgb: [u8; 3]) -> Lab3 {
    let l = Lab::from_rgb(&rgb);
    [l.l, l.a, l.b]
}

pub(super) fn rgb_of(lab: Lab3) -> [u8; 3] {
    Lab {
        l: lab[0],
        a: lab[1],
        b: lab[2],
    }
    .to_rgb()
}

pub(super) fn d2(a: Lab3, b: Lab3) -> f32 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

pub(super) fn nearest(lab: Lab3, centres: &[Lab3]) -> usize {
    let mut best = (0, f32::INFINITY);
    for (i, c) in centres.iter().enumerate() {
        let d = d2(lab, *c);
        if d < best.1 {
            best = (i, d);
        }
    }
    best.0
}

/// A yarn whose colour lies within this ΔE of a mix of two other yarns may be a blend
/// of them (see [`drop_blends`]).
pub const BLEND_DELTA_E: f32 = 8.0;

/// Drops free yarns that are blends: colours between two other yarns A and B (an anti-aliased
/// texture edge, vertex colours interpolated across a border) whose stitches mostly lie where
/// A and B meet (A and B both within two steps). Such a yarn would only trace borders; its
/// stitches go to A or B, whichever their own colour is nearer. A small area of a genuine
/// in-between colour (Spot's light grey inner ears, between cream and grey) is kept because it
/// does not lie between areas of those two. Returns whether any yarn was dropped.
pub(super) fn drop_blends(
    centres: &[Lab3],
    fixed: usize,
    samples: &[Vec<Option<[u8; 3]>>],
    assigned: &mut [Vec<u16>],
    graphs: &[Option<&super::specks::Neighbours>],
) -> bool {
    let mut dropped = false;
    loop {
        let mut count = vec![0usize; centres.len()];
        for (colours, graph) in assigned.iter().zip(graphs) {
            if graph.is_some() {
                for c in colours {
                    count[*c as usize] += 1;
                }
            }
        }
        let mut yarns: Vec<usize> = (fixed..centres.len()).filter(|&y| count[y] > 0).collect();
        yarns.sort_by_key(|&y| (count[y], y));
        let alive: Vec<usize> = (0..centres.len()).filter(|&y| count[y] > 0).collect();
        let mut blend = None;
        'yarns: for &y in &yarns {
            // Pairs whose segment passes near y, nearest first.
            let mut pairs = Vec::new();
            for (i, &a) in alive.iter().enumerate() {
                for &b in &alive[i + 1..] {
                    if a == y || b == y {
                        continue;
                    }
                    let (d, t) = segment_distance(centres[y], centres[a], centres[b]);
                    if d <= BLEND_DELTA_E && (0.15..=0.85).contains(&t) {
                        pairs.push((d, a, b));
                    }
                }
            }
            pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
            for (_, a, b) in pairs {
                let (mut between, mut total) = (0usize, 0usize);
                for (colours, graph) in assigned.iter().zip(graphs) {
                    let Some(graph) = graph else { continue };
                    for (s, &c) in colours.iter().enumerate() {
                        if c as usize != y {
                            continue;
                        }
                        total += 1;
                        let (mut has_a, mut has_b) = (false, false);
                        for &t in &graph[s] {
                            for &u in std::iter::once(&t).chain(&graph[t]) {
                                has_a |= colours[u] as usize == a;
                                has_b |= colours[u] as usize == b;
                            }
                        }
                        between += usize::from(has_a && has_b);
                    }
                }
                if between * 2 >= total {
                    blend = Some((y, a, b));
                    break 'yarns;
                }
            }
        }
        let Some((y, a, b)) = blend else {
            return dropped;
        };
        dropped = true;
        for ((colours, graph), samples) in assigned.iter_mut().zip(graphs).zip(samples) {
            if graph.is_none() {
                continue;
            }
            for (c, sample) in colours.iter_mut().zip(samples) {
                if *c as usize == y {
                    let nearer_b = sample.is_some_and(|rgb| {
                        let lab = lab_of(rgb);
                        d2(lab, centres[b]) < d2(lab, centres[a])
                    });
                    *c = if nearer_b { b } else { a } as u16;
                }
            }
        }
    }
}

/// How far (ΔE) colour `p` is from every mix of colours `a` and `b` — mixes taken in RGB, as
/// texture filtering and vertex-colour interpolation make them — and at which mix (0 at a,
/// 1 at b).
fn segment_distance(p: Lab3, a: Lab3, b: Lab3) -> (f32, f32) {
    let (ra, rb) = (rgb_of(a), rgb_of(b));
    let mut best = (f32::INFINITY, 0.0);
    for k in 0..=64 {
        let t = k as f32 / 64.0;
        let mix = [0, 1, 2].map(|c| (ra[c] as f32 * (1.0 - t) + rb[c] as f32 * t).round() as u8);
        let d = d2(p, lab_of(mix));
        if d < best.0 {
            best = (d, t);
        }
    }
    (best.0.sqrt(), best.1)
}

/// Weighted k-means in CIELAB over histogram `bins` (colour, weight) with `fixed` centres that
/// never move, up to `k` centres in all. Deterministic: farthest-point seeding (weight × d²)
/// from the heaviest bin, then Lloyd iterations. A new centre is only added when some colour is
/// at least [`MIN_YARN_DELTA_E`] from every centre, so a two-colour model gets two yarns.
/// Hand-written: it is a few lines over a few thousand colours, and the crates for it are
/// random-seeded.
pub(super) fn kmeans(bins: &[(Lab3, f64)], fixed: &[Lab3], k: usize) -> Vec<Lab3> {
    let mut centres: Vec<Lab3> = fixed.to_vec();
    if bins.is_empty() {
        return centres;
    }
    let min_d2 = MIN_YARN_DELTA_E * MIN_YARN_DELTA_E;
    let distance_to_centres = |lab: Lab3, centres: &[Lab3]| {
        centres
            .iter()
            .map(|c| d2(lab, *c))
            .fold(f32::INFINITY, f32::min)
    };
    if centres.is_empty() {
        let heaviest = bins
            .iter()
            .enumerate()
            .max_by(|(i, a), (j, b)| a.1.total_cmp(&b.1).then(j.cmp(i)))
            .map(|(i, _)| i)
            .unwrap_or(0);
        centres.push(bins[heaviest].0);
    }
    let seed = |centres: &mut Vec<Lab3>| {
        while centres.len() < k {
            let best = bins
                .iter()
                .enumerate()
                .map(|(i, (lab, w))| (i, distance_to_centres(*lab, centres), *w))
                .filter(|(_, d, _)| *d >= min_d2)
                .max_by(|a, b| {
                    (a.2 * a.1 as f64)
                        .total_cmp(&(b.2 * b.1 as f64))
                        .then(b.0.cmp(&a.0))
                });
            match best {
                Some((i, _, _)) => centres.push(bins[i].0),
                None => break,
            }
        }
    };
    seed(&mut centres);
    for _ in 0..3 {
        lloyd(bins, &mut centres, fixed.len());
        // Lloyd may merge or empty a centre; drop free centres that ended within
        // MIN_YARN_DELTA_E of another or with no colour, and seed again.
        let before = centres.len();
        let mut kept: Vec<Lab3> = centres[..fixed.len()].to_vec();
        let mut weight = vec![0.0; centres.len()];
        for (lab, w) in bins {
            weight[nearest(*lab, &centres)] += w;
        }
        for (i, c) in centres.iter().enumerate().skip(fixed.len()) {
            if weight[i] > 0.0 && distance_to_centres(*c, &kept) >= min_d2 {
                kept.push(*c);
            }
        }
        if kept.len() == before {
            break;
        }
        centres = kept;
        seed(&mut centres);
    }
    centres
}

fn lloyd(bins: &[(Lab3, f64)], centres: &mut [Lab3], fixed: usize) {
    let mut assignment = vec![usize::MAX; bins.len()];
    for _ in 0..100 {
        let mut changed = false;
        for (b, (lab, _)) in bins.iter().enumerate() {
            let n = nearest(*lab, centres);
            if assignment[b] != n {
                assignment[b] = n;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let mut sum = vec![([0.0f64; 3], 0.0f64); centres.len()];
        for ((lab, w), &a) in bins.iter().zip(&assignment) {
            for (acc, c) in sum[a].0.iter_mut().zip(lab) {
                *acc += *c as f64 * w;
            }
            sum[a].1 += w;
        }
        for (i, (s, w)) in sum.iter().enumerate().skip(fixed) {
            if *w > 0.0 {
                centres[i] = s.map(|v| (v / w) as f32);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kmeans_finds_two_colours_not_six() {
        let red = lab_of([200, 30, 35]);
        let blue = lab_of([40, 90, 190]);
        let bins = vec![(red, 100.0), (blue, 80.0), (lab_of([201, 31, 35]), 5.0)];
        let centres = kmeans(&bins, &[], 6);
        assert_eq!(centres.len(), 2);
    }
}
