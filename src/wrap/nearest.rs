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
    /// The boxes of the implicit tree: node `k` covers a range of vertices, its children
    /// `2k + 1` and `2k + 2` the two halves (the first `(lo + hi) / 2 - lo` and the rest).
    boxes: Vec<[DVec3; 2]>,
    /// The kd-tree over the vertices that breaks ties as the wrapping always has.
    kd: OnceCell<KdTree>,
}

/// The nearest vertex to a point: its squared distance and index, and whether another vertex
/// (not the hint) is exactly as near.
struct Nearest {
    d2: f64,
    index: u32,
    tie: bool,
}

impl<'a> PolylineDistance<'a> {
    pub fn new(points: &'a [DVec3]) -> Self {
        let n = points.len();
        let mut boxes = Vec::new();
        if n > 0 {
            // The deepest level: halving the larger part until it fits a leaf.
            let mut size = n;
            let mut depth = 0;
            while size > LEAF {
                size = size.div_ceil(2);
                depth += 1;
            }
            boxes = vec![[DVec3::ZERO; 2]; (2usize << depth) - 1];
            build_boxes(points, &mut boxes, 0, 0, n);
        }
        PolylineDistance {
            points,
            boxes,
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
        let found = self.nearest(q, hint);
        let (mut d2, j) = if found.tie && hint != Some(found.index) {
            self.kd
                .get_or_init(|| KdTree::new(self.points))
                .nearest(self.points, q, hint)
        } else {
            (found.d2, found.index)
        };
        if n >= 2 {
            let j = j as usize;
            // The segments on either side of the nearest vertex, and one more each way, so a
            // nearest vertex just past the nearest segment's end still finds it.
            for k in 0..4 {
                let a = (j + n + k - 2) % n;
                let b = (a + 1) % n;
                d2 = d2.min(segment_distance_squared(q, self.points[a], self.points[b]));
            }
        }
        (d2.sqrt(), j)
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
        let seg = |i: usize| segment_distance_squared(q, self.points[i], self.points[(i + 1) % n]);
        let mut i = hint as usize % n;
        let mut best = seg(i);
        for _ in 0..64 {
            let (l, r) = ((i + n - 1) % n, (i + 1) % n);
            let (dl, dr) = (seg(l), seg(r));
            if dl < best && dl <= dr {
                (i, best) = (l, dl);
            } else if dr < best {
                (i, best) = (r, dr);
            } else {
                break;
            }
        }
        if best < threshold * threshold {
            return (best.sqrt(), i as u32);
        }
        // Start the tree search from the nearer end of the segment found.
        let (a, b) = (i, (i + 1) % n);
        let start = if self.points[a].distance_squared(q) <= self.points[b].distance_squared(q) {
            a
        } else {
            b
        };
        self.distance(q, Some(start as u32))
    }

    /// The vertex nearest `q`, starting from `hint`'s distance. Boxes exactly as far as the best
    /// so far are still opened, so a tie is always seen.
    fn nearest(&self, q: DVec3, hint: Option<u32>) -> Nearest {
        let mut best = match hint {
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
        if box_distance2(&self.boxes[0], q) <= best.d2 {
            self.visit(q, 0, 0, self.points.len(), &mut best);
        }
        best
    }

    /// Searches node `k` (over `points[lo..hi]`, its box no farther than the best), the nearer
    /// child first.
    fn visit(&self, q: DVec3, k: usize, lo: usize, hi: usize, best: &mut Nearest) {
        if hi - lo <= LEAF {
            for (i, p) in self.points[lo..hi].iter().enumerate() {
                let d2 = p.distance_squared(q);
                if d2 < best.d2 {
                    *best = Nearest {
                        d2,
                        index: (lo + i) as u32,
                        tie: false,
                    };
                } else if d2 == best.d2 && (lo + i) as u32 != best.index {
                    best.tie = true;
                }
            }
            return;
        }
        let mid = (lo + hi) / 2;
        let (a, b) = (2 * k + 1, 2 * k + 2);
        let (da, db) = (
            box_distance2(&self.boxes[a], q),
            box_distance2(&self.boxes[b], q),
        );
        if da <= db {
            if da <= best.d2 {
                self.visit(q, a, lo, mid, best);
            }
            if db <= best.d2 {
                self.visit(q, b, mid, hi, best);
            }
        } else {
            if db <= best.d2 {
                self.visit(q, b, mid, hi, best);
            }
            if da <= best.d2 {
                self.visit(q, a, lo, mid, best);
            }
        }
    }
}

/// Fills the box of node `k` over `points[lo..hi]` and those below it.
fn build_boxes(points: &[DVec3], boxes: &mut [[DVec3; 2]], k: usize, lo: usize, hi: usize) {
    if hi - lo <= LEAF {
        let mut b = [points[lo], points[lo]];
        for p in &points[lo + 1..hi] {
            b[0] = b[0].min(*p);
            b[1] = b[1].max(*p);
        }
        boxes[k] = b;
        return;
    }
    let mid = (lo + hi) / 2;
    build_boxes(points, boxes, 2 * k + 1, lo, mid);
    build_boxes(points, boxes, 2 * k + 2, mid, hi);
    let (a, b) = (boxes[2 * k + 1], boxes[2 * k + 2]);
    boxes[k] = [a[0].min(b[0]), a[1].max(b[1])];
}

/// The squared distance from `q` to a box: no more than that of any point in it, in floating
/// point too (each term is rounded the same way as a point's, and rounding is monotone).
fn box_distance2(b: &[DVec3; 2], q: DVec3) -> f64 {
    let g = (b[0] - q).max(q - b[1]).max(DVec3::ZERO);
    g.x * g.x + g.y * g.y + g.z * g.z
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

/// Squared distance from `q` to the segment `a`–`b`.
pub(crate) fn segment_distance_squared(q: DVec3, a: DVec3, b: DVec3) -> f64 {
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
}
