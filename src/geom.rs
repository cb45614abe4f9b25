//! Small geometry the stages share, written once: the nearest point of a segment, distances
//! along a mesh's edges, the dominant eigenvector of a symmetric 3×3 matrix.

use glam::{DMat3, DVec3};

/// Where along the segment `a`–`b` the point nearest to `p` lies: `t` in 0..=1 (the point is
/// `a + (b − a) t`); 0 for a segment of no length.
pub fn segment_param(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The point of the segment `a`–`b` nearest to `p`.
pub fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    a + (b - a) * segment_param(p, a, b)
}

/// Distances from the nearest of `from` along the edges of a mesh (Dijkstra), each no more
/// than `limit` (beyond it, and where unreachable, infinite). `neighbours(v)` lists the
/// vertices joined to `v` by an edge.
pub fn edge_distances<'a>(
    positions: &[DVec3],
    from: &[u32],
    limit: f64,
    neighbours: impl Fn(u32) -> &'a [u32],
) -> Vec<f64> {
    use std::cmp::Ordering;
    #[derive(PartialEq)]
    struct Item(f64, u32);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Self) -> Ordering {
            o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
        }
    }
    let mut dist = vec![f64::INFINITY; positions.len()];
    let mut heap = std::collections::BinaryHeap::new();
    for &f in from {
        if let Some(d) = dist.get_mut(f as usize) {
            *d = 0.0;
            heap.push(Item(0.0, f));
        }
    }
    while let Some(Item(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        let p = positions[v as usize];
        for &u in neighbours(v) {
            let du = d + p.distance(positions[u as usize]);
            if du < dist[u as usize] && du <= limit {
                dist[u as usize] = du;
                heap.push(Item(du, u));
            }
        }
    }
    dist
}

/// The dominant eigenvector of a symmetric 3×3 matrix `m` and its eigenvalue, by power iteration
/// from `start` (`iterations` steps; a zero or NaN product stops with an eigenvalue of 0).
/// Written by hand: three dimensions need no linear-algebra crate beyond glam.
pub fn dominant_eigen(m: DMat3, start: DVec3, iterations: usize) -> (DVec3, f64) {
    let mut v = start.normalize();
    for _ in 0..iterations {
        let next = m * v;
        let len = next.length();
        if len.is_nan() || len <= 1e-300 {
            return (v, 0.0);
        }
        v = next / len;
    }
    (v, v.dot(m * v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_points_of_a_segment() {
        let (a, b) = (DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0));
        assert_eq!(segment_param(DVec3::new(0.5, 1.0, 0.0), a, b), 0.25);
        assert_eq!(segment_param(DVec3::new(-1.0, 1.0, 0.0), a, b), 0.0);
        assert_eq!(segment_param(DVec3::new(5.0, 0.0, 3.0), a, b), 1.0);
        assert_eq!(segment_param(DVec3::ONE, a, a), 0.0);
        assert_eq!(
            closest_on_segment(DVec3::new(1.0, 3.0, 0.0), a, b),
            DVec3::new(1.0, 0.0, 0.0)
        );
    }
}
