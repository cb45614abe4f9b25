//! Distance from a point to a closed polyline, in O(log n) per query.
//!
//! A balanced kd-tree over the polyline's vertices finds the nearest vertex; the distance is then
//! the least over the few segments around it. When the segments are short next to the distance
//! asked for (the wrapping asks for distances around a row height, along contours whose segments
//! are a fraction of one) this is exact but for an error below `L² / (8 d)` for segment length L.
//! A uniform grid would cost O(d / L) segment tests per query, growing with mesh resolution:
//! this keeps the wrapping linear in the number of vertices. Hand-written (60 lines) rather than
//! a kd-tree crate because those bring a dozen dependencies for what is one query.

use glam::DVec3;

const LEAF: usize = 8;

/// A closed polyline with a kd-tree over its vertices.
pub(crate) struct PolylineDistance<'a> {
    points: &'a [DVec3],
    /// Vertex indices in kd-tree order: the node of range `lo..hi` is at `(lo + hi) / 2`.
    order: Vec<u32>,
    /// The split axis of the node at each position.
    axis: Vec<u8>,
}

impl<'a> PolylineDistance<'a> {
    pub fn new(points: &'a [DVec3]) -> Self {
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        let mut axis = vec![0u8; points.len()];
        build(points, &mut order, &mut axis);
        PolylineDistance {
            points,
            order,
            axis,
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
        let mut best = (f64::INFINITY, 0u32);
        if let Some(h) = hint.filter(|&h| (h as usize) < n) {
            best = (self.points[h as usize].distance_squared(q), h);
        }
        self.search(q, 0, n, &mut best);
        let j = best.1 as usize;
        let mut d2 = best.0;
        if n >= 2 {
            // The segments on either side of the nearest vertex, and one more each way, so a
            // nearest vertex just past the nearest segment's end still finds it.
            for k in 0..4 {
                let a = (j + n + k - 2) % n;
                let b = (a + 1) % n;
                d2 = d2.min(segment_distance_squared(q, self.points[a], self.points[b]));
            }
        }
        (d2.sqrt(), best.1)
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

    fn search(&self, q: DVec3, lo: usize, hi: usize, best: &mut (f64, u32)) {
        if hi - lo <= LEAF {
            for &i in &self.order[lo..hi] {
                let d2 = self.points[i as usize].distance_squared(q);
                if d2 < best.0 {
                    *best = (d2, i);
                }
            }
            return;
        }
        let mid = (lo + hi) / 2;
        let i = self.order[mid];
        let p = self.points[i as usize];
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
        self.search(q, near.0, near.1, best);
        if delta * delta < best.0 {
            self.search(q, far.0, far.1, best);
        }
    }
}

fn build(points: &[DVec3], order: &mut [u32], axis: &mut [u8]) {
    let n = order.len();
    if n <= LEAF {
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
    build(points, left, al);
    build(points, &mut right[1..], &mut ar[1..]);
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
}
