//! Mirror twins: patches that are mirror images (or copies) of each other — a left and a
//! right ear — are worked stitch for stitch the same, so the pattern can say "make 2".
//!
//! Two patterns are twins when they start the same way, have about the same number of
//! stitches (their areas agree within a few percent) and their stitches' positions match
//! after moving one onto the other by a reflection or rigid motion that maps the model's axes
//! onto themselves (the left and right of a symmetric toy, or a copy moved along). The second
//! then takes the first's rounds, its stitch positions carried across by that motion.

use glam::{DMat3, DVec3};

use super::{PatchPattern, Start};

/// How much the two stitch counts may differ, as a fraction.
const AREA: f64 = 0.05;
/// Stitch positions compared per patch (evenly through its stitches).
const SAMPLES: usize = 160;

/// Finds mirror twins among `patterns` and gives the second of every pair the first's rounds.
/// `w`: the stitch width in mm, the scale of how closely the shapes must match. Returns the
/// pairs `(first, second)`, each pattern in at most one.
pub fn make_twins(patterns: &mut [PatchPattern], w: f64) -> Vec<(usize, usize)> {
    let clouds: Vec<Vec<DVec3>> = patterns.iter().map(cloud).collect();
    let mut paired = vec![false; patterns.len()];
    let mut pairs = Vec::new();
    for a in 0..patterns.len() {
        for b in a + 1..patterns.len() {
            if paired[a] || paired[b] || !similar(&patterns[a], &patterns[b]) {
                continue;
            }
            if let Some(motion) = matching_motion(&clouds[a], &clouds[b], w) {
                let rounds = patterns[a]
                    .rounds
                    .iter()
                    .map(|round| {
                        let mut round = round.clone();
                        for s in &mut round.stitches {
                            s.pos = motion.apply(s.pos);
                        }
                        round
                    })
                    .collect();
                let start = match &patterns[a].start {
                    Start::MagicRing => Start::MagicRing,
                    Start::Chain { base, path } => Start::Chain {
                        base: *base,
                        path: path.iter().map(|&p| motion.apply(p)).collect(),
                    },
                };
                patterns[b].rounds = rounds;
                patterns[b].start = start;
                paired[a] = true;
                paired[b] = true;
                pairs.push((a, b));
            }
        }
    }
    pairs
}

/// Same kind of start, stitch counts within [`AREA`], as many rounds, and every round's
/// count within a tenth (at least one stitch) of the other's: the twin's edge, sewn on,
/// keeps about its own length.
fn similar(a: &PatchPattern, b: &PatchPattern) -> bool {
    let (sa, sb) = (a.stitch_count() as f64, b.stitch_count() as f64);
    std::mem::discriminant(&a.start) == std::mem::discriminant(&b.start)
        && (sa - sb).abs() <= AREA * sa.max(sb)
        && a.rounds.len() == b.rounds.len()
        && a.rounds.iter().zip(&b.rounds).all(|(x, y)| {
            let (m, n) = (x.count(), y.count());
            m.abs_diff(n) <= (m.max(n) / 10).max(1)
        })
}

/// Up to [`SAMPLES`] stitch positions, evenly through the pattern.
fn cloud(p: &PatchPattern) -> Vec<DVec3> {
    let all: Vec<DVec3> = p
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| DVec3::new(s.pos[0] as f64, s.pos[1] as f64, s.pos[2] as f64))
        .filter(|p| p.is_finite())
        .collect();
    let step = (all.len() / SAMPLES).max(1);
    all.into_iter().step_by(step).collect()
}

/// A reflection or rigid motion `p ↦ axes · (p − from) + to`.
struct Motion {
    axes: DMat3,
    from: DVec3,
    to: DVec3,
}

impl Motion {
    fn apply(&self, p: [f32; 3]) -> [f32; 3] {
        let p = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        (self.axes * (p - self.from) + self.to).as_vec3().to_array()
    }
}

/// The motion, among those mapping the axes onto themselves (with any signs) after moving
/// centroid onto centroid, that carries `a` onto `b` best (the simplest, among those that fit
/// about as well), if its mean distance from each point to the other cloud is under a stitch.
fn matching_motion(a: &[DVec3], b: &[DVec3], w: f64) -> Option<Motion> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let centroid = |c: &[DVec3]| c.iter().copied().sum::<DVec3>() / c.len() as f64;
    let (ca, cb) = (centroid(a), centroid(b));
    let b_sorted = Sorted::new(b);
    // `a` in order along its widest axis, once: a motion maps that axis onto one of its own,
    // each coordinate moved by a sign, a shift and rounding (all monotone), so the moved
    // points in this order (or reversed, for a flipped axis) are in order along that one.
    // (Where every number stays far from overflowing, so no moved coordinate is infinite or
    // NaN and out of that order.)
    let a_sorted = Sorted::new(a);
    let exact = a.iter().chain(b).all(|p| p.abs().max_element() < 1e300);
    let mut best: Option<(f64, f64, Motion)> = None;
    for perm in [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ] {
        for signs in 0..8u32 {
            let col = |k: usize| {
                let mut v = DVec3::ZERO;
                v[perm[k]] = if signs & (1 << k) != 0 { -1.0 } else { 1.0 };
                v
            };
            let motion = Motion {
                axes: DMat3::from_cols(col(0), col(1), col(2)),
                from: ca,
                to: cb,
            };
            let moved = |p: &DVec3| motion.axes * (*p - ca) + cb;
            // A thin piece (an ear) fits turned over nearly as well as mirrored, with its
            // inside out: the simplest motion (fewest flips, axes kept) wins unless another
            // fits clearly better.
            let flips = signs.count_ones() as f64;
            let turned = if perm == [0, 1, 2] { 0.0 } else { 1.0 };
            let weight = 1.0 + 0.15 * flips + 0.5 * turned;
            // A motion stops being measured once it cannot beat the best so far: the score
            // only grows as distances are added (a bound, so the same motion wins).
            let beaten = |m1: f64, m2: f64| {
                best.as_ref()
                    .is_some_and(|(bs, _, _)| 0.5 * (m1 + m2) * weight >= *bs)
            };
            let Some(m1) = mean_nearest(a.iter().map(moved), &b_sorted, |m| beaten(m, 0.0)) else {
                continue;
            };
            let moved_sorted = if exact {
                let axis = a_sorted.axis;
                let mut points: Vec<DVec3> = a_sorted.points.iter().map(moved).collect();
                if signs & (1 << axis) != 0 {
                    points.reverse();
                }
                Sorted::ordered(points, perm[axis])
            } else {
                Sorted::new(&a.iter().map(moved).collect::<Vec<_>>())
            };
            let Some(m2) = mean_nearest(b.iter().copied(), &moved_sorted, |m| beaten(m1, m)) else {
                continue;
            };
            let d = 0.5 * (m1 + m2);
            let score = d * weight;
            if best.as_ref().is_none_or(|(bs, _, _)| score < *bs) {
                best = Some((score, d, motion));
            }
        }
    }
    best.filter(|(_, d, _)| *d < w).map(|(_, _, m)| m)
}

/// Points in order along an axis (the one they spread most along, unless made from another
/// sorted cloud), for [`Sorted::nearest_squared`].
struct Sorted {
    points: Vec<DVec3>,
    /// Each point's coordinate along the axis (read in a row by the walk, without choosing
    /// the coordinate point by point).
    keys: Vec<f64>,
    /// The axis (0, 1, 2: x, y, z).
    axis: usize,
}

impl Sorted {
    fn new(points: &[DVec3]) -> Sorted {
        let (lo, hi) = points
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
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
        let mut points = points.to_vec();
        points.sort_unstable_by(|p, q| p[axis].total_cmp(&q[axis]));
        Sorted::ordered(points, axis)
    }

    /// Points already in order along `axis`.
    fn ordered(points: Vec<DVec3>, axis: usize) -> Sorted {
        let keys = points.iter().map(|p| p[axis]).collect();
        Sorted { points, keys, axis }
    }

    /// The least squared distance from `p` to the points: the same number as the least over
    /// all of them, found walking out from `p` along the axis both ways and stopping where the
    /// distance along it alone is already farther (a rounded sum of squares is never less
    /// than one of its terms). Any order of the points that does not fall along the axis
    /// gives the same number.
    fn nearest_squared(&self, p: DVec3) -> f64 {
        let at = p[self.axis];
        let from = self.keys.partition_point(|&k| k < at);
        let mut best = f64::INFINITY;
        for (&k, q) in self.keys[from..].iter().zip(&self.points[from..]) {
            let dx = k - at;
            if dx * dx > best {
                break;
            }
            let d = p.distance_squared(*q);
            if d < best {
                best = d;
            }
        }
        for (&k, q) in self.keys[..from].iter().zip(&self.points[..from]).rev() {
            let dx = at - k;
            if dx * dx > best {
                break;
            }
            let d = p.distance_squared(*q);
            if d < best {
                best = d;
            }
        }
        best
    }
}

/// The mean distance from each point of `a` to its nearest in `b`, or `None` as soon as
/// `give_up` says so of the mean so far (a lower bound of the whole mean: every distance not
/// yet added is at least 0; a mean that would have been given up later is beaten all the
/// same, so asking after every point changes nothing but how soon).
fn mean_nearest(
    a: impl ExactSizeIterator<Item = DVec3>,
    b: &Sorted,
    give_up: impl Fn(f64) -> bool,
) -> Option<f64> {
    let n = a.len().max(1) as f64;
    let mut sum = 0.0;
    for p in a {
        sum += b.nearest_squared(p).sqrt();
        if give_up(sum / n) {
            return None;
        }
    }
    Some(sum / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::{Round, Stitch, StitchKind};

    fn cup(x: f32, mirror: bool, extra: usize) -> PatchPattern {
        let mut rounds = Vec::new();
        for r in 0..6 {
            let n = 6 * (r + 1) + if r == 5 { extra } else { 0 };
            let stitches = (0..n)
                .map(|j| {
                    let a = std::f32::consts::TAU * j as f32 / n as f32;
                    let rr = 5.0 * (r + 1) as f32;
                    // Lopsided, so that the mirror image is not the same shape turned.
                    let lean = 0.3 * rr * a.cos().max(0.0);
                    Stitch {
                        kind: if j % 3 == 0 {
                            StitchKind::Inc
                        } else {
                            StitchKind::Sc
                        },
                        into: 1,
                        makes: 1,
                        colour: 0,
                        pos: [
                            x + rr * a.cos() * if mirror { -1.0 } else { 1.0 },
                            rr * a.sin(),
                            lean + r as f32 * 5.0,
                        ],
                    }
                })
                .collect();
            rounds.push(Round { stitches });
        }
        PatchPattern {
            name: "cup".into(),
            start: Start::MagicRing,
            rounds,
        }
    }

    #[test]
    fn the_nearest_is_that_of_a_search_of_all() {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0
        };
        let points: Vec<DVec3> = (0..300)
            .map(|_| DVec3::new(next(), next(), next()))
            .collect();
        let sorted = Sorted::new(&points[..200]);
        for p in &points[150..] {
            let all = points[..200]
                .iter()
                .map(|q| p.distance_squared(*q))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(sorted.nearest_squared(*p).to_bits(), all.to_bits());
        }
        assert_eq!(Sorted::new(&[]).nearest_squared(DVec3::ZERO), f64::INFINITY);
    }

    #[test]
    fn a_moved_sorted_cloud_is_in_order_along_the_moved_axis() {
        let mut seed = 3u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 7.0
        };
        let a: Vec<DVec3> = (0..120)
            .map(|_| DVec3::new(next(), 0.5 * next(), 2.0 * next()))
            .collect();
        let (ca, cb) = (DVec3::new(1.0, -2.0, 0.25), DVec3::new(-30.0, 4.0, 9.5));
        let sorted = Sorted::new(&a);
        for perm in [[0, 1, 2], [1, 2, 0], [2, 1, 0]] {
            for signs in 0..8u32 {
                let col = |k: usize| {
                    let mut v = DVec3::ZERO;
                    v[perm[k]] = if signs & (1 << k) != 0 { -1.0 } else { 1.0 };
                    v
                };
                let axes = DMat3::from_cols(col(0), col(1), col(2));
                let mut points: Vec<DVec3> = sorted
                    .points
                    .iter()
                    .map(|&p| axes * (p - ca) + cb)
                    .collect();
                if signs & (1 << sorted.axis) != 0 {
                    points.reverse();
                }
                let axis = perm[sorted.axis];
                assert!(points.windows(2).all(|w| w[0][axis] <= w[1][axis]));
            }
        }
    }

    #[test]
    fn mirror_images_become_twins() {
        let mut p = vec![
            cup(100.0, false, 0),
            cup(-100.0, true, 2),
            cup(0.0, false, 30),
        ];
        let pairs = make_twins(&mut p, 5.0);
        assert_eq!(pairs, [(0, 1)]);
        assert_eq!(p[0].rounds.len(), p[1].rounds.len());
        for (a, b) in p[0].rounds.iter().zip(&p[1].rounds) {
            assert_eq!(a.stitches.len(), b.stitches.len());
            for (s, t) in a.stitches.iter().zip(&b.stitches) {
                assert_eq!(s.kind, t.kind);
                // The second's stitches sit on its own side, mirrored.
                assert!((s.pos[0] + t.pos[0]).abs() < 0.5, "{:?} {:?}", s.pos, t.pos);
                assert!((s.pos[2] - t.pos[2]).abs() < 0.5, "{:?} {:?}", s.pos, t.pos);
            }
        }
    }

    #[test]
    fn different_shapes_stay_apart() {
        let mut a = cup(100.0, false, 0);
        let b = a.clone();
        for s in a.rounds.iter_mut().flat_map(|r| &mut r.stitches) {
            s.pos[2] *= 3.0;
        }
        let mut p = vec![a, b];
        assert!(make_twins(&mut p, 5.0).is_empty());
    }
}
