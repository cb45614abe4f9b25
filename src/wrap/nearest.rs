//! Distance from a point to a closed polyline, in O(log n) per query.
//!
//! The nearest polyline vertex is found in a bounding-box tree over runs of consecutive vertices
//! (a contour's neighbouring points are near each other in space, so the boxes of a run are
//! tight, and building it costs one pass, no sorting); the distance is then the least over the
//! few segments around that vertex. When the segments are short next to the distance asked for
//! (the wrapping asks for distances around a row height, along contours whose segments are a
//! fraction of one) this is exact but for an error below `L² / (8 d)` for segment length L.
//! A uniform grid would cost O(d / L) segment tests per query, growing with mesh resolution:
//! this keeps the wrapping linear in the number of vertices. Hand-written rather than a
//! spatial-index crate because those bring a dozen dependencies for what is one query.
//!
//! Where two vertices are exactly as near (a contour through a mesh vertex has the same point
//! twice), the answer is the one the previous index, a kd-tree over the vertices, gave (kept
//! for that case only, built when first needed), so the contours are bit for bit what they were.

use std::cell::OnceCell;

use glam::DVec3;

/// Vertices per leaf of the box tree.
const LEAF: usize = 8;
/// Vertices per leaf of the kd-tree that settles ties.
const KD_LEAF: usize = 8;

/// A closed polyline with a box tree over its runs of vertices.
pub(crate) struct PolylineDistance<'a> {
    points: &'a [DVec3],
    /// The segment from each vertex to the next, its direction and squared length worked out
    /// once (the same values the distance to it would compute each time), then the first
    /// three again.
    segments: Vec<Segment>,
    /// A complete binary tree in an array: node `k`'s children are `2k + 1` and `2k + 2`, and
    /// the leaves, from `first_leaf` on, hold `LEAF` consecutive vertices each (those past
    /// the polyline's end an empty box, infinitely far).
    boxes: Vec<Aabb>,
    first_leaf: usize,
    /// Each leaf's vertices coordinate by coordinate (those past the polyline's end infinitely
    /// far), so a leaf's squared distances are worked out side by side.
    leaves: Vec<Leaf>,
    /// The kd-tree over the vertices that breaks ties as the wrapping always has.
    kd: OnceCell<KdTree>,
}

/// The segment from a vertex `a` to the next, `a + ab`.
#[derive(Clone, Copy)]
struct Segment {
    a: DVec3,
    ab: DVec3,
    /// `ab.length_squared()`.
    l2: f64,
    /// Whether `l2` is finite and above zero (nearly always): then the clamped quotient alone
    /// places the nearest point, with no branch on where it falls.
    regular: bool,
    /// Whether `a + ab` is exactly the next vertex.
    exact_end: bool,
}

impl Segment {
    fn new(a: DVec3, b: DVec3) -> Segment {
        let ab = b - a;
        let l2 = ab.length_squared();
        Segment {
            a,
            ab,
            l2,
            regular: l2 > 0.0 && l2 < f64::INFINITY,
            exact_end: a + ab == b,
        }
    }

    /// The squared distance from `q` of the point at `t` along the segment.
    #[inline(always)]
    fn at2(&self, q: DVec3, t: f64) -> f64 {
        (self.a + self.ab * t).distance_squared(q)
    }

    /// The squared distance from `q` of a regular segment, placed by the clamped quotient
    /// whatever it is, with no branch on whether the nearest point is an end (which end it is
    /// was as good as random: the tests of it mispredicted 41 k times a run on Spot). This is
    /// what testing the ends first gave, bit for bit: a quotient rounds to at least 1 where the
    /// dividend is at least the divisor and to at most zero where the dividend is (an infinite
    /// dividend too, the divisor being finite), and a zero of either sign gives the same
    /// distance.
    #[inline(always)]
    fn regular2(&self, q: DVec3) -> f64 {
        let along = (q - self.a).dot(self.ab);
        self.at2(q, (along / self.l2).clamp(0.0, 1.0))
    }

    /// The squared distance from `q`: [`segment_distance_squared`] to the same ends, bit for
    /// bit (the same operations on the same values, `b - a` and its squared length kept).
    #[inline(always)]
    fn distance2(&self, q: DVec3) -> f64 {
        if self.regular {
            return self.regular2(q);
        }
        // A segment of no length (or NaN) has its nearest point at `a`; of infinite length,
        // an infinite dividend is an end, not the quotient's NaN.
        let t = if self.l2 > 0.0 {
            let along = (q - self.a).dot(self.ab);
            if along <= 0.0 {
                0.0
            } else if along >= self.l2 {
                1.0
            } else {
                (along / self.l2).clamp(0.0, 1.0)
            }
        } else {
            0.0
        };
        self.at2(q, t)
    }

    /// What a minimum of [`Self::distance2`] with the nearest vertex's squared distance needs:
    /// where the segment's point nearest `q` is an end that is a vertex, that distance is bit
    /// for bit the vertex's own (`a + ab * 0` is `a`, `a + ab * 1` the next vertex where
    /// `exact_end`), which no such minimum can lower. A regular segment gives its distance
    /// whatever the nearest point is (no branch); any other gives infinity for such an end,
    /// as every segment did (where the nearest vertex's distance is NaN, as only where `q`
    /// has a NaN coordinate, a regular segment's is NaN too, so the minimum is the same).
    #[inline(always)]
    fn inner2(&self, q: DVec3) -> f64 {
        if self.regular {
            return self.regular2(q);
        }
        let along = (q - self.a).dot(self.ab);
        let t = if along <= 0.0 || self.l2 <= 0.0 || self.l2.is_nan() {
            return f64::INFINITY;
        } else if along >= self.l2 {
            if self.exact_end {
                return f64::INFINITY;
            }
            1.0
        } else {
            (along / self.l2).clamp(0.0, 1.0)
        };
        self.at2(q, t)
    }
}

/// The vertices of one leaf, coordinate by coordinate.
#[derive(Clone, Copy)]
struct Leaf {
    x: [f64; LEAF],
    y: [f64; LEAF],
    z: [f64; LEAF],
}

impl Leaf {
    const EMPTY: Leaf = Leaf {
        x: [f64::INFINITY; LEAF],
        y: [f64::INFINITY; LEAF],
        z: [f64::INFINITY; LEAF],
    };

    /// The squared distance from `q` of each vertex, as `DVec3::distance_squared` works it out
    /// (the same operations in the same order).
    #[inline(always)]
    fn distances2(&self, q: DVec3) -> [f64; LEAF] {
        let mut d = [0.0; LEAF];
        for (i, d) in d.iter_mut().enumerate() {
            let (dx, dy, dz) = (self.x[i] - q.x, self.y[i] - q.y, self.z[i] - q.z);
            *d = dx * dx + dy * dy + dz * dz;
        }
        d
    }
}

/// An axis-aligned box.
#[derive(Clone, Copy)]
struct Aabb {
    lo: DVec3,
    hi: DVec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        lo: DVec3::INFINITY,
        hi: DVec3::NEG_INFINITY,
    };

    fn union(self, o: Aabb) -> Aabb {
        Aabb {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// The squared distance from `q` to the box: no more than that of any point in it, in
    /// floating point too (each term is rounded the same way as a point's, and rounding is
    /// monotone). An empty box is infinitely far.
    fn distance2(&self, q: DVec3) -> f64 {
        let g = (self.lo - q).max(q - self.hi).max(DVec3::ZERO);
        g.x * g.x + g.y * g.y + g.z * g.z
    }
}

/// The nearest vertex to a point: its squared distance and index, and whether another vertex
/// is exactly as near.
struct Nearest {
    d2: f64,
    index: u32,
    tie: bool,
}

impl Nearest {
    /// Takes vertex `i` at squared distance `d2` if it is nearer, notes a tie if as near.
    fn offer(&mut self, d2: f64, i: u32) {
        if d2 < self.d2 {
            *self = Nearest {
                d2,
                index: i,
                tie: false,
            };
        } else if d2 == self.d2 && i != self.index {
            self.tie = true;
        }
    }
}

impl<'a> PolylineDistance<'a> {
    pub fn new(points: &'a [DVec3]) -> Self {
        let leaves = points.len().div_ceil(LEAF).max(1).next_power_of_two();
        let first_leaf = leaves - 1;
        let mut boxes = vec![Aabb::EMPTY; first_leaf + leaves];
        let mut leaf_points = vec![Leaf::EMPTY; leaves];
        for (l, run) in points.chunks(LEAF).enumerate() {
            let mut b = Aabb {
                lo: run[0],
                hi: run[0],
            };
            for p in &run[1..] {
                b.lo = b.lo.min(*p);
                b.hi = b.hi.max(*p);
            }
            boxes[first_leaf + l] = b;
            let leaf = &mut leaf_points[l];
            for (i, p) in run.iter().enumerate() {
                (leaf.x[i], leaf.y[i], leaf.z[i]) = (p.x, p.y, p.z);
            }
        }
        for k in (0..first_leaf).rev() {
            boxes[k] = boxes[2 * k + 1].union(boxes[2 * k + 2]);
        }
        let n = points.len();
        // Three more past the end, the first ones again, so the four round any vertex are side
        // by side in the list.
        let mut segments = Vec::with_capacity(n + 3);
        segments.extend(
            (0..n).map(|i| Segment::new(points[i], points[if i + 1 == n { 0 } else { i + 1 }])),
        );
        for k in 0..if n == 0 { 0 } else { 3 } {
            segments.push(segments[k % n]);
        }
        PolylineDistance {
            points,
            segments,
            boxes,
            first_leaf,
            leaves: leaf_points,
            kd: OnceCell::new(),
        }
    }

    /// The distance from `q` to the polyline and the index of its vertex nearest `q`.
    /// `hint`, a vertex likely near `q` (a neighbour's answer), only speeds the search up.
    /// An empty polyline is infinitely far.
    pub fn distance(&self, q: DVec3, hint: Option<u32>) -> (f64, u32) {
        let n = self.points.len();
        if n == 0 {
            return (f64::INFINITY, 0);
        }
        let hint = hint.filter(|&h| (h as usize) < n);
        let found = match hint {
            Some(h) => Nearest {
                d2: self.points[h as usize].distance_squared(q),
                index: h,
                tie: false,
            },
            None => Nearest {
                d2: f64::INFINITY,
                index: 0,
                tie: true,
            },
        };
        self.answer(q, hint, found)
    }

    /// [`Self::distance`], the search started from `warm` (a vertex likely nearer `q` than
    /// the hint, the answer for a point close by). The hint still settles a tie, as in
    /// [`Self::distance`]. No walk along the polyline first: the search opens every box no
    /// farther than the best so far, so where it starts changes only its cost, never its
    /// answer (the set of nearest vertices and the hint decide that), and the start's leaf
    /// holds the nearest vertex nearly always.
    pub fn distance_from(&self, q: DVec3, hint: u32, warm: u32) -> (f64, u32) {
        let n = self.points.len();
        if n == 0 {
            return (f64::INFINITY, 0);
        }
        let hint = Some(hint).filter(|&h| (h as usize) < n);
        let i = below(warm as usize, n);
        let d2 = self.points[i].distance_squared(q);
        let found = Nearest {
            d2,
            index: i as u32,
            tie: false,
        };
        self.answer(q, hint, found)
    }

    /// Like [`Self::distance`], but exact only when the distance is at least `threshold`:
    /// below it, any upper bound under `threshold` is returned. It walks along the polyline
    /// from `hint` to a local minimum first, which is all a point well inside the band needs
    /// (its row is decided: it is nearer than `threshold`), and searches the tree only for the
    /// points near or beyond the threshold.
    pub fn distance_below(&self, q: DVec3, hint: u32, threshold: f64) -> (f64, u32) {
        let n = self.points.len();
        if n < 2 {
            return self.distance(q, Some(hint));
        }
        let (i, best) = walk_down(&self.segments[..n], q, below(hint as usize, n), 64);
        if best < threshold * threshold {
            return (best.sqrt(), i as u32);
        }
        // Start the tree search from the nearer end of the segment found.
        let (a, b) = (i, if i + 1 == n { 0 } else { i + 1 });
        let start = if self.points[a].distance_squared(q) <= self.points[b].distance_squared(q) {
            a
        } else {
            b
        };
        self.distance(q, Some(start as u32))
    }

    /// The distance from the vertex nearest `q`, the search started from `found`: a tie goes
    /// to the hint if it is in it, else to the kd-tree; then the segments around the vertex.
    fn answer(&self, q: DVec3, hint: Option<u32>, mut found: Nearest) -> (f64, u32) {
        self.search(q, &mut found);
        // Every vertex as near as the nearest was offered, so where there is no tie no other
        // vertex is as near: the hint can be in a tie only where there is one.
        if let Some(h) = hint
            && found.tie
            && h != found.index
            && self.points[h as usize].distance_squared(q) == found.d2
        {
            found = Nearest {
                d2: found.d2,
                index: h,
                tie: false,
            };
        }
        let n = self.points.len();
        let (mut d2, j) = if found.tie && hint != Some(found.index) {
            self.kd
                .get_or_init(|| KdTree::new(self.points))
                .nearest(self.points, q, hint)
        } else {
            (found.d2, found.index)
        };
        if n >= 2 {
            // The segments on either side of the nearest vertex, and one more each way, so a
            // nearest vertex just past the nearest segment's end still finds it: side by side,
            // the list running on past its end (four measured with no loop and no branch).
            let at = j as usize;
            let a = if at >= 2 { at - 2 } else { at + n - 2 };
            let s = &self.segments[a..a + 4];
            let near = if s[0].regular & s[1].regular & s[2].regular & s[3].regular {
                let mut near = [0.0; 4];
                for (d, s) in near.iter_mut().zip(s) {
                    *d = s.regular2(q);
                }
                near
            } else {
                [
                    s[0].inner2(q),
                    s[1].inner2(q),
                    s[2].inner2(q),
                    s[3].inner2(q),
                ]
            };
            // (`d2` is the nearest vertex's: a segment nearest `q` at an end needs no care.)
            // The least as `f64::min` takes it, a NaN passed over: where `d2` is no NaN
            // (always but where `q` has one) that is the plain comparison's, one instruction.
            d2 = if d2.is_nan() {
                near.iter().fold(d2, |m, &x| m.min(x))
            } else {
                near.iter().fold(d2, |m, &x| if x < m { x } else { m })
            };
        }
        (d2.sqrt(), j)
    }

    /// Finds the nearest vertex, from the leaf of the one found so far up: every box no
    /// farther than the best so far is opened, so a tie is always seen.
    fn search(&self, q: DVec3, best: &mut Nearest) {
        let mut k = self.first_leaf + best.index as usize / LEAF;
        self.scan(q, k, best);
        while k > 0 {
            let sibling = if k % 2 == 1 { k + 1 } else { k - 1 };
            if self.boxes[sibling].distance2(q) <= best.d2 {
                self.descend(q, sibling, best);
            }
            k = (k - 1) / 2;
        }
    }

    /// Searches the subtree of node `k`, the nearer child first.
    fn descend(&self, q: DVec3, k: usize, best: &mut Nearest) {
        let mut stack = [0u32; 32];
        let mut top = 0;
        let mut k = k;
        loop {
            if k >= self.first_leaf {
                self.scan(q, k, best);
            } else {
                let (a, b) = (2 * k + 1, 2 * k + 2);
                let (da, db) = (self.boxes[a].distance2(q), self.boxes[b].distance2(q));
                let ((near, dn), (far, df)) = if da <= db {
                    ((a, da), (b, db))
                } else {
                    ((b, db), (a, da))
                };
                if df <= best.d2 && top < stack.len() {
                    stack[top] = far as u32;
                    top += 1;
                }
                if dn <= best.d2 {
                    k = near;
                    continue;
                }
            }
            // The next pushed node still no farther than the best.
            loop {
                if top == 0 {
                    return;
                }
                top -= 1;
                k = stack[top] as usize;
                if self.boxes[k].distance2(q) <= best.d2 {
                    break;
                }
            }
        }
    }

    /// Offers the vertices of leaf `k` as [`Nearest::offer`] would one by one, in order: the
    /// least of them is taken if it is nearer than the best so far (the first one at that
    /// distance, a tie if another is too), a tie noted if it is as near (and not the best
    /// itself); nothing when all are farther.
    #[inline(always)]
    fn scan(&self, q: DVec3, k: usize, best: &mut Nearest) {
        let l = k - self.first_leaf;
        let d = self.leaves[l].distances2(q);
        // The least, passing over NaN as an offer does (a NaN is never nearer, nor as near).
        let mut m = f64::INFINITY;
        for &x in &d {
            m = if x < m { x } else { m };
        }
        // (False for a NaN best too, as an offer would leave it.)
        let near = m <= best.d2;
        if !near {
            return;
        }
        let lo = l * LEAF;
        let count = self.points.len().saturating_sub(lo).min(LEAF);
        if m == f64::INFINITY {
            // Only where everything is infinitely far (the padding past the polyline's end is
            // too): offer the real vertices one by one.
            for (i, &x) in d[..count].iter().enumerate() {
                best.offer(x, (lo + i) as u32);
            }
            return;
        }
        // The vertices at the least distance, a bit each (the padding is infinitely far, so
        // never among them).
        let mut at = 0u32;
        for (i, &x) in d.iter().enumerate() {
            at |= u32::from(x == m) << i;
        }
        let first = at.trailing_zeros();
        if m < best.d2 {
            *best = Nearest {
                d2: m,
                index: (lo as u32) + first,
                tie: at.count_ones() > 1,
            };
        } else {
            // As near as the best: a tie unless the best is the only one.
            let own = best.index.wrapping_sub(lo as u32);
            let others = if own < LEAF as u32 {
                at & !(1 << own)
            } else {
                at
            };
            best.tie |= others != 0;
        }
    }
}

/// A balanced kd-tree over the vertices: how the wrapping settled a tie between two vertices
/// exactly as near (the hint if it is one of them, else the first one met).
struct KdTree {
    /// Vertex indices in kd-tree order: the node of range `lo..hi` is at `(lo + hi) / 2`.
    order: Vec<u32>,
    /// The split axis of the node at each position.
    axis: Vec<u8>,
}

impl KdTree {
    fn new(points: &[DVec3]) -> Self {
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        let mut axis = vec![0u8; points.len()];
        kd_build(points, &mut order, &mut axis);
        KdTree { order, axis }
    }

    /// The squared distance to the nearest vertex and its index.
    fn nearest(&self, points: &[DVec3], q: DVec3, hint: Option<u32>) -> (f64, u32) {
        let mut best = (f64::INFINITY, 0u32);
        if let Some(h) = hint {
            best = (points[h as usize].distance_squared(q), h);
        }
        self.search(points, q, 0, points.len(), &mut best);
        best
    }

    fn search(&self, points: &[DVec3], q: DVec3, lo: usize, hi: usize, best: &mut (f64, u32)) {
        if hi - lo <= KD_LEAF {
            for &i in &self.order[lo..hi] {
                let d2 = points[i as usize].distance_squared(q);
                if d2 < best.0 {
                    *best = (d2, i);
                }
            }
            return;
        }
        let mid = (lo + hi) / 2;
        let i = self.order[mid];
        let p = points[i as usize];
        let d2 = p.distance_squared(q);
        if d2 < best.0 {
            *best = (d2, i);
        }
        let ax = self.axis[mid] as usize;
        let delta = q[ax] - p[ax];
        let (near, far) = if delta < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(points, q, near.0, near.1, best);
        if delta * delta < best.0 {
            self.search(points, q, far.0, far.1, best);
        }
    }
}

fn kd_build(points: &[DVec3], order: &mut [u32], axis: &mut [u8]) {
    let n = order.len();
    if n <= KD_LEAF {
        return;
    }
    // Split the widest extent at its median.
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &i in order.iter() {
        lo = lo.min(points[i as usize]);
        hi = hi.max(points[i as usize]);
    }
    let ext = hi - lo;
    let ax = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = n / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        points[a as usize][ax].total_cmp(&points[b as usize][ax])
    });
    axis[mid] = ax as u8;
    let (left, right) = order.split_at_mut(mid);
    let (al, ar) = axis.split_at_mut(mid);
    kd_build(points, left, al);
    kd_build(points, &mut right[1..], &mut ar[1..]);
}

/// `i % n`, without dividing when `i` is already below `n` (as it nearly always is).
#[inline(always)]
fn below(i: usize, n: usize) -> usize {
    if i < n { i } else { i % n }
}

/// Walks round a closed polyline's segments from `start` to a local minimum of their squared
/// distances from `q`, at most `steps` moves, measuring each segment once (the two either side
/// are kept as the walk moves); a tie between the sides goes left. Returns the index and its
/// squared distance.
#[inline(always)]
fn walk_down(segments: &[Segment], q: DVec3, start: usize, steps: usize) -> (usize, f64) {
    let n = segments.len();
    let f = |i: usize| segments[i].distance2(q);
    let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
    let prev = |i: usize| if i == 0 { n - 1 } else { i - 1 };
    let mut i = start;
    let mut best = f(i);
    let (mut l, mut r) = (prev(i), next(i));
    let (mut dl, mut dr) = (f(l), f(r));
    for _ in 0..steps {
        if dl < best && dl <= dr {
            (r, dr, i, best) = (i, best, l, dl);
            l = prev(i);
            dl = f(l);
        } else if dr < best {
            (l, dl, i, best) = (i, best, r, dr);
            r = next(i);
            dr = f(r);
        } else {
            break;
        }
    }
    (i, best)
}

/// Squared distance from `q` to the segment `a`–`b`.
#[cfg(test)]
fn segment_distance_squared(q: DVec3, a: DVec3, b: DVec3) -> f64 {
    crate::geom::closest_on_segment(q, a, b).distance_squared(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force_on_a_circle() {
        let n = 500;
        let pts: Vec<DVec3> = (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                DVec3::new(10.0 * a.cos(), 10.0 * a.sin(), 0.3 * (3.0 * a).sin())
            })
            .collect();
        let tree = PolylineDistance::new(&pts);
        for k in 0..200 {
            let q = DVec3::new(
                (k as f64 * 0.37).sin() * 14.0,
                (k as f64 * 0.91).cos() * 14.0,
                (k as f64 * 0.13).sin() * 3.0,
            );
            let brute = (0..n)
                .map(|i| segment_distance_squared(q, pts[i], pts[(i + 1) % n]))
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            let (d, _) = tree.distance(q, Some((k * 7 % n) as u32));
            assert!((d - brute).abs() < 1e-3, "{d} vs {brute}");
            let (below, _) = tree.distance_below(q, (k * 7 % n) as u32, 4.0);
            if brute >= 4.0 {
                assert!((below - brute).abs() < 1e-3, "{below} vs {brute}");
            } else {
                assert!(below < 4.0 && below >= brute - 1e-9, "{below} vs {brute}");
            }
        }
    }

    /// The box tree gives the kd-tree's answer, ties included: a contour with every point
    /// twice (as where it runs through mesh vertices) and queries on its points and between.
    #[test]
    fn agrees_with_the_kd_tree_on_ties() {
        let mut pts: Vec<DVec3> = Vec::new();
        for i in 0..120 {
            let a = i as f64 / 120.0 * std::f64::consts::TAU;
            let p = DVec3::new(8.0 * a.cos(), 5.0 * a.sin(), (2.0 * a).sin());
            pts.push(p);
            if i % 3 == 0 {
                pts.push(p);
            }
        }
        let tree = PolylineDistance::new(&pts);
        let kd = KdTree::new(&pts);
        let n = pts.len();
        for k in 0..600 {
            let q = if k % 2 == 0 {
                pts[k % n]
            } else {
                DVec3::new(
                    (k as f64 * 0.37).sin() * 10.0,
                    (k as f64 * 0.91).cos() * 7.0,
                    (k as f64 * 0.13).sin() * 2.0,
                )
            };
            for hint in [None, Some((k * 13 % n) as u32), Some((k % n) as u32)] {
                let (d2, j) = kd.nearest(&pts, q, hint);
                let mut expected = d2;
                for s in 0..4 {
                    let a = (j as usize + n + s - 2) % n;
                    expected = expected.min(segment_distance_squared(q, pts[a], pts[(a + 1) % n]));
                }
                let (d, i) = tree.distance(q, hint);
                assert_eq!(
                    (d.to_bits(), i),
                    (expected.sqrt().to_bits(), j),
                    "query {k}"
                );
            }
        }
    }

    /// The search leaves what offering every vertex one by one would: the least squared
    /// distance, whether another vertex is as near, and the vertex where none is; on a contour
    /// with points repeated (exact ties), asked from its points and from between them.
    #[test]
    fn search_leaves_what_one_by_one_offers_would() {
        let mut pts: Vec<DVec3> = Vec::new();
        for i in 0..90 {
            let a = i as f64 / 90.0 * std::f64::consts::TAU;
            let p = DVec3::new(6.0 * a.cos(), 4.0 * a.sin(), 0.5 * (3.0 * a).cos());
            pts.push(p);
            if i % 4 == 1 {
                pts.push(p);
            }
            if i % 9 == 0 {
                pts.push(p);
                pts.push(p);
            }
        }
        let n = pts.len();
        let tree = PolylineDistance::new(&pts);
        for k in 0..600 {
            let q = if k % 3 == 0 {
                pts[k % n]
            } else {
                DVec3::new(
                    (k as f64 * 0.37).sin() * 8.0,
                    (k as f64 * 0.91).cos() * 6.0,
                    (k as f64 * 0.13).sin() * 2.0,
                )
            };
            let warm = k * 7 % n;
            let mut found = Nearest {
                d2: pts[warm].distance_squared(q),
                index: warm as u32,
                tie: false,
            };
            tree.search(q, &mut found);
            let mut one_by_one = Nearest {
                d2: f64::INFINITY,
                index: 0,
                tie: true,
            };
            for (i, p) in pts.iter().enumerate() {
                one_by_one.offer(p.distance_squared(q), i as u32);
            }
            assert_eq!(
                (found.d2.to_bits(), found.tie),
                (one_by_one.d2.to_bits(), one_by_one.tie),
                "query {k}"
            );
            if !found.tie {
                assert_eq!(found.index, one_by_one.index, "query {k}");
            }
        }
    }

    /// The segment distances as they were before they went without branches (kept as the
    /// oracle): the ends tested before dividing, and where the nearest point is an end that
    /// is a vertex, infinity in place of that vertex's distance.
    mod branching {
        use glam::DVec3;

        pub struct Segment {
            pub a: DVec3,
            pub ab: DVec3,
            pub l2: f64,
            pub exact_end: bool,
        }

        impl Segment {
            pub fn new(a: DVec3, b: DVec3) -> Segment {
                let ab = b - a;
                Segment {
                    a,
                    ab,
                    l2: ab.length_squared(),
                    exact_end: a + ab == b,
                }
            }

            pub fn distance2(&self, q: DVec3) -> f64 {
                let t = if self.l2 > 0.0 {
                    let along = (q - self.a).dot(self.ab);
                    if along <= 0.0 {
                        0.0
                    } else if along >= self.l2 {
                        1.0
                    } else {
                        (along / self.l2).clamp(0.0, 1.0)
                    }
                } else {
                    0.0
                };
                (self.a + self.ab * t).distance_squared(q)
            }

            pub fn inner2(&self, q: DVec3) -> f64 {
                let along = (q - self.a).dot(self.ab);
                let t = if along <= 0.0 || self.l2 <= 0.0 || self.l2.is_nan() {
                    return f64::INFINITY;
                } else if along >= self.l2 {
                    if self.exact_end {
                        return f64::INFINITY;
                    }
                    1.0
                } else {
                    (along / self.l2).clamp(0.0, 1.0)
                };
                (self.a + self.ab * t).distance_squared(q)
            }
        }
    }

    /// A random number generator for the tests (xorshift): reproducible, no dependency.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }

        /// Uniform in `-1..1`.
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }

        fn vec(&mut self, scale: f64) -> DVec3 {
            DVec3::new(self.unit(), self.unit(), self.unit()) * scale
        }
    }

    /// Values a coordinate can take that test the edges: zeros of both signs, the tiny and the
    /// huge (the first six, finite), infinities and NaN.
    const ODD: [f64; 10] = [
        0.0,
        -0.0,
        1e-170,
        -3e-160,
        1e160,
        -2e155,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
    ];

    /// The branch-free segment distance is the branching one's bit for bit, and taken as a
    /// minimum with anything no farther than both ends (as the nearest vertex's is; NaN only
    /// where both ends' are) it gives
    /// what the branching one's inner distance did: on random segments and queries, segments
    /// of no length, of lengths whose squares underflow or overflow, and odd coordinates.
    #[test]
    fn branch_free_segments_are_the_branching_ones() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        // The contour's vertices are finite (the loader refuses any other coordinate, and a
        // crossing lies between two vertices); a query may have any coordinates.
        let point = |rng: &mut Rng, base: DVec3, odd: &[f64]| -> DVec3 {
            let mut p = match rng.next() % 6 {
                0 => base,
                1 => base + rng.vec(1e-9),
                2 => rng.vec(1e3),
                _ => base + rng.vec(3.0),
            };
            if rng.next().is_multiple_of(40) {
                let k = (rng.next() % 3) as usize;
                p[k] = odd[(rng.next() % odd.len() as u64) as usize];
            }
            p
        };
        let mut compared = 0;
        for _ in 0..20_000 {
            let a = point(&mut rng, DVec3::ZERO, &ODD[..6]);
            let b = point(&mut rng, a, &ODD[..6]);
            let (new, old) = (Segment::new(a, b), branching::Segment::new(a, b));
            for _ in 0..8 {
                let q = if rng.next().is_multiple_of(3) {
                    a + (b - a) * (rng.unit() * 1.5 + 0.5)
                } else {
                    point(&mut rng, a, &ODD)
                };
                let d = new.distance2(q);
                assert_eq!(d.to_bits(), old.distance2(q).to_bits(), "{a} {b} {q}");
                let inner = new.inner2(q);
                let (da, db) = (a.distance_squared(q), b.distance_squared(q));
                let nearest = da.min(db);
                // (The nearest vertex's distance is NaN only where every vertex's is.)
                for d2 in [nearest, nearest * 0.5, 0.0] {
                    if d2 <= da && d2 <= db || da.is_nan() && db.is_nan() {
                        assert_eq!(
                            d2.min(inner).to_bits(),
                            d2.min(old.inner2(q)).to_bits(),
                            "{a} {b} {q} {d2}"
                        );
                        compared += 1;
                    }
                }
            }
        }
        assert!(compared > 400_000, "{compared}");
    }

    /// The distance is what the nearest vertex (the kd-tree's, ties to the hint) and the
    /// branching segments round it gave, bit for bit: on random contours with repeated points
    /// and segments of no length, asked from their points, near them and anywhere.
    #[test]
    fn distances_are_the_branching_ones() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for round in 0..300 {
            let n = 2 + (rng.next() % 200) as usize;
            let mut pts: Vec<DVec3> = Vec::with_capacity(n);
            let mut p = rng.vec(10.0);
            while pts.len() < n {
                if !rng.next().is_multiple_of(5) {
                    p += rng.vec(0.3);
                }
                pts.push(p);
            }
            let tree = PolylineDistance::new(&pts);
            let kd = KdTree::new(&pts);
            let old: Vec<branching::Segment> = (0..n)
                .map(|i| branching::Segment::new(pts[i], pts[(i + 1) % n]))
                .collect();
            let expected = |q: DVec3, hint: Option<u32>| {
                let (mut d2, j) = kd.nearest(&pts, q, hint);
                for s in 0..4 {
                    d2 = d2.min(old[(j as usize + n + s - 2) % n].inner2(q));
                }
                (d2.sqrt().to_bits(), j)
            };
            for k in 0..60 {
                let at = pts[(rng.next() % n as u64) as usize];
                let q = match k % 4 {
                    0 => at,
                    1 => at + rng.vec(0.2),
                    2 => rng.vec(15.0),
                    _ => at + rng.vec(2.0),
                };
                let (hint, warm) = (
                    (rng.next() % n as u64) as u32,
                    (rng.next() % n as u64) as u32,
                );
                let (d, j) = tree.distance(q, Some(hint));
                assert_eq!((d.to_bits(), j), expected(q, Some(hint)), "{round} {k}");
                let (d, j) = tree.distance(q, None);
                assert_eq!((d.to_bits(), j), expected(q, None), "{round} {k}");
                let (d, j) = tree.distance_from(q, hint, warm);
                assert_eq!((d.to_bits(), j), expected(q, Some(hint)), "{round} {k}");
            }
        }
    }

    /// A segment's distance is the projection's bit for bit: at either end, between, before
    /// and past them, on segments of no length and of lengths far apart.
    #[test]
    fn segment_distance_is_the_projections() {
        let ends = [
            (DVec3::new(1.0, 2.0, 3.0), DVec3::new(4.0, -1.0, 0.5)),
            (DVec3::new(-0.0, 0.0, 1e-9), DVec3::new(1e-9, -2e-9, 0.0)),
            (DVec3::new(3.0, 3.0, 3.0), DVec3::new(3.0, 3.0, 3.0)),
            (DVec3::new(-5.0, 0.1, 7.0), DVec3::new(120.0, 80.0, -40.0)),
            (DVec3::new(0.0, 0.0, 0.0), DVec3::new(1e-170, 0.0, 0.0)),
        ];
        for (a, b) in ends {
            let s = Segment::new(a, b);
            for k in 0..200 {
                let t = k as f64 / 50.0 - 1.5;
                let off = DVec3::new((k as f64).sin(), (k as f64 * 1.7).cos(), 0.3);
                for q in [
                    a + (b - a) * t + off * (k % 5) as f64,
                    a,
                    b,
                    a + (b - a) * t,
                ] {
                    assert_eq!(
                        s.distance2(q).to_bits(),
                        segment_distance_squared(q, a, b).to_bits(),
                        "{a} {b} {q}"
                    );
                }
            }
        }
    }
}
