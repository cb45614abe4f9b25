//! Closed polylines measured by arc length: resampling, and the nearest point to a query.

use glam::DVec3;

use super::exact;
use crate::geom::segment_param;

/// Segments of a closed polyline under one bounding box of [`Closed::project`]'s search.
const CHUNK: usize = 16;

/// A closed polyline (first point not repeated) with its cumulative arc length.
#[derive(Clone, Debug)]
pub(crate) struct Closed {
    pub points: Vec<DVec3>,
    /// `cum[i]` is the arc length from `points[0]` to `points[i]`; `cum[n]` the whole length.
    cum: Vec<f64>,
    /// Whether `cum` rises strictly (so the segment at an arc length is one and only one, and a
    /// walk along the loop finds the one a binary search does).
    rising: bool,
    /// `boxes[c]`: the least and greatest coordinates of the points of segments
    /// `c · CHUNK .. (c + 1) · CHUNK` (both ends of each).
    boxes: Vec<(DVec3, DVec3)>,
    /// The largest magnitude of any coordinate, for the rounding margin of the boxes' bounds.
    scale: f64,
}

impl Closed {
    /// Cleans a contour: drops non-finite points and repeated points. `None` when fewer than
    /// three distinct points or no length remain.
    pub fn new(raw: &[DVec3]) -> Option<Closed> {
        let mut points: Vec<DVec3> = Vec::with_capacity(raw.len());
        for &p in raw {
            if !p.is_finite() {
                continue;
            }
            if points
                .last()
                .is_some_and(|q| q.distance_squared(p) <= 1e-18)
            {
                continue;
            }
            points.push(p);
        }
        while points.len() > 1 && points[0].distance_squared(points[points.len() - 1]) <= 1e-18 {
            points.pop();
        }
        if points.len() < 3 {
            return None;
        }
        let closed = Closed::from_clean(points);
        (closed.length() > 1e-9 && closed.length().is_finite()).then_some(closed)
    }

    fn from_clean(points: Vec<DVec3>) -> Closed {
        let n = points.len();
        let mut cum = Vec::with_capacity(n + 1);
        let mut s = 0.0;
        cum.push(0.0);
        // Segment i runs from point i to the next, the last back to the first.
        for (i, p) in points.iter().enumerate() {
            s += p.distance(points[next(i, n)]);
            cum.push(s);
        }
        let rising = cum.windows(2).all(|w| w[0] < w[1]);
        let boxes = (0..n.div_ceil(CHUNK))
            .map(|c| {
                let first = points[c * CHUNK];
                (c * CHUNK + 1..=((c + 1) * CHUNK).min(n))
                    .map(|i| points[if i == n { 0 } else { i }])
                    .fold((first, first), |(lo, hi), q| (lo.min(q), hi.max(q)))
            })
            .collect();
        let scale = points
            .iter()
            .map(|q| q.abs().max_element())
            .fold(0.0, f64::max);
        Closed {
            points,
            cum,
            rising,
            boxes,
            scale,
        }
    }

    pub fn length(&self) -> f64 {
        self.cum[self.points.len()]
    }

    /// The same loop running the other way.
    pub fn reversed(&self) -> Closed {
        let mut points = self.points.clone();
        points.reverse();
        Closed::from_clean(points)
    }

    /// The loop scaled by `factor` about `centre`.
    pub fn scaled(&self, centre: DVec3, factor: f64) -> Closed {
        Closed::from_clean(
            self.points
                .iter()
                .map(|&p| centre + (p - centre) * factor)
                .collect(),
        )
    }

    /// The point at arc length `s` (taken modulo the length).
    pub fn at(&self, s: f64) -> DVec3 {
        let s = exact::rem_euclid(s, self.length());
        let i = self.segment_at(s);
        self.point_on(i, s)
    }

    /// The segment i with `cum[i] <= s < cum[i + 1]` (the last for `s` at the whole length).
    fn segment_at(&self, s: f64) -> usize {
        let n = self.points.len();
        match self.cum.binary_search_by(|c| c.total_cmp(&s)) {
            Ok(i) => i.min(n - 1),
            Err(i) => i.saturating_sub(1).min(n - 1),
        }
    }

    /// [`Closed::segment_at`] found walking on from segment `i` (back to the start when `s`
    /// lies before it): the same segment, where arc lengths rise strictly and `s` is a number.
    fn segment_from(&self, i: usize, s: f64) -> usize {
        if !self.rising || s.is_nan() {
            return self.segment_at(s);
        }
        let n = self.points.len();
        let mut i = if self.cum[i] <= s { i } else { 0 };
        while i + 1 < n && self.cum[i + 1] <= s {
            i += 1;
        }
        i
    }

    /// The point at arc length `s` (in `0..=length`) on segment `i`.
    fn point_on(&self, i: usize, s: f64) -> DVec3 {
        let n = self.points.len();
        let seg = self.cum[i + 1] - self.cum[i];
        let t = if seg > 0.0 {
            ((s - self.cum[i]) / seg).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.points[i].lerp(self.points[next(i, n)], t)
    }

    /// Arc length of the point of the loop nearest to `p`: of its segment nearest to `p`, the
    /// first of equally near ones (0 when none is at a finite distance).
    ///
    /// The same number as [`Closed::project_every`], which measures every segment: the
    /// segments are measured box by box ([`CHUNK`] segments a box), the nearest box first, and
    /// a box is passed over when it is farther from `p` than the nearest segment so far, by
    /// more than rounding could make up (so none of its segments could have been chosen).
    pub fn project(&self, p: DVec3) -> f64 {
        if !p.is_finite() {
            return self.project_every(p);
        }
        // Every coordinate of a segment's nearest point, as computed, lies within a few
        // rounding errors of its box; `tol` is many times that.
        let tol = 1e-12 * (self.scale + p.abs().max_element());
        let bound = |(lo, hi): (DVec3, DVec3)| -> f64 {
            let gap = (lo - p).max(p - hi).max(DVec3::ZERO) - DVec3::splat(tol);
            gap.max(DVec3::ZERO).length_squared() * (1.0 - 1e-12)
        };
        // Each box's bound is worked out once, for choosing the first box and for passing over
        // the others (on the stack for a loop of up to 64 boxes: no allocation per query).
        let mut stack = [0.0; 64];
        let mut heap = Vec::new();
        let bounds: &mut [f64] = if self.boxes.len() <= stack.len() {
            &mut stack[..self.boxes.len()]
        } else {
            heap.resize(self.boxes.len(), 0.0);
            &mut heap
        };
        for (slot, &b) in bounds.iter_mut().zip(&self.boxes) {
            *slot = bound(b);
        }
        let bounds = &*bounds;
        let nearest_box = bounds
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |(c, _)| c);
        let n = self.points.len();
        // (squared distance, segment, arc length); segment n: none yet.
        let mut best = (f64::INFINITY, n, 0.0);
        let scan = |c: usize, best: &mut (f64, usize, f64)| {
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                let a = self.points[i];
                let b = self.points[next(i, n)];
                let t = segment_param(p, a, b);
                let d = p.distance_squared(a + (b - a) * t);
                if d < best.0 || (d == best.0 && i < best.1 && best.1 < n) {
                    *best = (d, i, self.cum[i] + t * (self.cum[i + 1] - self.cum[i]));
                }
            }
        };
        scan(nearest_box, &mut best);
        for (c, &bound) in bounds.iter().enumerate() {
            if c != nearest_box && bound <= best.0 {
                scan(c, &mut best);
            }
        }
        best.2
    }

    /// [`Closed::project`] measuring every segment, in order.
    fn project_every(&self, p: DVec3) -> f64 {
        let n = self.points.len();
        let mut best = (f64::INFINITY, 0.0);
        for i in 0..n {
            let a = self.points[i];
            let b = self.points[(i + 1) % n];
            let t = segment_param(p, a, b);
            let d = p.distance_squared(a + (b - a) * t);
            if d < best.0 {
                best = (d, self.cum[i] + t * (self.cum[i + 1] - self.cum[i]));
            }
        }
        best.1
    }

    /// `count` points evenly spaced by arc length from arc length `s0`, and the points halfway
    /// between each and the next: each [`Closed::at`], its segment found walking on from the
    /// last one's.
    pub fn resample(&self, s0: f64, count: usize) -> (Vec<DVec3>, Vec<DVec3>) {
        let step = self.length() / count as f64;
        let len = self.length();
        let mut points = Vec::with_capacity(count);
        let mut mids = Vec::with_capacity(count);
        // Points and mids in one walk along the loop, each mid after its point (the segment
        // at an arc length is the same whichever segment the walk sets out from).
        let mut i = 0;
        for j in 0..count {
            for (offset, out) in [(0.0, &mut points), (0.5, &mut mids)] {
                let s = exact::rem_euclid(s0 + (j as f64 + offset) * step, len);
                // The first point's segment is searched for (not walked to from the start):
                // the same segment, fewer steps.
                i = if j == 0 && offset == 0.0 {
                    self.segment_at(s)
                } else {
                    self.segment_from(i, s)
                };
                out.push(self.point_on(i, s));
            }
        }
        (points, mids)
    }

    /// The centroid of the vertices.
    pub fn centroid(&self) -> DVec3 {
        self.points.iter().copied().sum::<DVec3>() / self.points.len() as f64
    }

    /// The mean distance of the loop's points from `p`, by arc length (each edge counted by
    /// its midpoint).
    pub fn mean_distance(&self, p: DVec3) -> f64 {
        let n = self.points.len();
        let sum: f64 = (0..n)
            .map(|i| {
                let (a, b) = (self.points[i], self.points[(i + 1) % n]);
                a.distance(b) * ((a + b) * 0.5).distance(p)
            })
            .sum();
        sum / self.length().max(f64::MIN_POSITIVE)
    }
}

/// The point after point `i` of a closed polyline of `n` points (without a division, which
/// costs more than the rest of a segment's arithmetic).
fn next(i: usize, n: usize) -> usize {
    if i + 1 == n { 0 } else { i + 1 }
}

/// Whether loop `b` runs the same way round as loop `a` (for loops nested on one surface):
/// walking along `a`, the nearest points on `b` should move forwards on the whole.
pub(crate) fn same_direction(a: &Closed, b: &Closed) -> bool {
    let samples = 12;
    let lb = b.length();
    let mut total = 0.0;
    let first = b.project(a.at(0.0));
    let mut prev = first;
    for k in 1..=samples {
        let along = a.length() * k as f64 / samples as f64;
        // The last sample is the first again when its arc length comes back to 0 exactly
        // (`at` takes it modulo the length): the same point, so the same projection.
        let s = if k == samples && exact::rem_euclid(along, a.length()).to_bits() == 0 {
            first
        } else {
            b.project(a.at(along))
        };
        let mut d = s - prev;
        d -= lb * exact::round(d / lb);
        total += d;
        prev = s;
    }
    total >= 0.0
}

/// An open polyline (a foundation chain's centre line) with its cumulative arc length.
#[derive(Clone, Debug)]
pub(crate) struct Open {
    pub points: Vec<DVec3>,
    cum: Vec<f64>,
}

impl Open {
    /// Drops non-finite and repeated points; `None` when no length remains.
    pub fn new(raw: &[DVec3]) -> Option<Open> {
        let mut points: Vec<DVec3> = Vec::with_capacity(raw.len());
        for &p in raw {
            if p.is_finite()
                && !points
                    .last()
                    .is_some_and(|q| q.distance_squared(p) <= 1e-18)
            {
                points.push(p);
            }
        }
        if points.len() < 2 {
            return None;
        }
        let mut cum = vec![0.0];
        for w in points.windows(2) {
            cum.push(cum[cum.len() - 1] + w[0].distance(w[1]));
        }
        let open = Open { points, cum };
        (open.length() > 1e-9 && open.length().is_finite()).then_some(open)
    }

    pub fn length(&self) -> f64 {
        self.cum[self.cum.len() - 1]
    }

    /// The point at arc length `s`, clamped to the ends.
    pub fn at(&self, s: f64) -> DVec3 {
        let s = s.clamp(0.0, self.length());
        let last = self.points.len() - 2;
        let i = match self.cum.binary_search_by(|c| c.total_cmp(&s)) {
            Ok(i) => i.min(last),
            Err(i) => i.saturating_sub(1).min(last),
        };
        let seg = self.cum[i + 1] - self.cum[i];
        let t = if seg > 0.0 {
            ((s - self.cum[i]) / seg).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.points[i].lerp(self.points[i + 1], t)
    }

    /// Arc length of the point of the polyline nearest to `p`.
    pub fn project(&self, p: DVec3) -> f64 {
        let mut best = (f64::INFINITY, 0.0);
        for i in 0..self.points.len() - 1 {
            let (a, b) = (self.points[i], self.points[i + 1]);
            let t = segment_param(p, a, b);
            let d = p.distance_squared(a + (b - a) * t);
            if d < best.0 {
                best = (d, self.cum[i] + t * (self.cum[i + 1] - self.cum[i]));
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<DVec3> {
        vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn arc_length_of_a_square() {
        let c = Closed::new(&square()).unwrap();
        assert!((c.length() - 4.0).abs() < 1e-12);
        assert!(c.at(1.5).distance(DVec3::new(1.0, 0.5, 0.0)) < 1e-12);
        assert!(c.at(-0.5).distance(DVec3::new(0.0, 0.5, 0.0)) < 1e-12);
        assert!((c.project(DVec3::new(2.0, 0.5, 0.0)) - 1.5).abs() < 1e-12);
    }

    #[test]
    fn degenerate_loops_are_refused() {
        assert!(Closed::new(&[]).is_none());
        assert!(Closed::new(&[DVec3::ONE; 5]).is_none());
        assert!(Closed::new(&[DVec3::ZERO, DVec3::X, DVec3::NAN]).is_none());
        let mut s = square();
        s.push(DVec3::new(f64::INFINITY, 0.0, 0.0));
        s.push(s[0]);
        assert_eq!(Closed::new(&s).unwrap().points.len(), 4);
    }

    /// A wobbly loop of `n` points round the origin, from a reproducible stream of numbers.
    fn wobbly(n: usize, seed: u64) -> Closed {
        let mut z = seed;
        let mut next = move || {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        let points: Vec<DVec3> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                let r = 40.0 + 10.0 * next();
                DVec3::new(r * a.cos(), 5.0 * next() - 2.5, r * a.sin())
            })
            .collect();
        Closed::new(&points).unwrap()
    }

    #[test]
    fn boxed_projection_is_the_plain_scan_bit_for_bit() {
        for (n, seed) in [(3, 1), (17, 2), (40, 3), (333, 4), (1000, 5)] {
            let c = wobbly(n, seed);
            for k in 0..500 {
                let a = 0.37 * k as f64;
                let r = 1.0 + 0.15 * k as f64;
                let p = DVec3::new(r * a.cos(), (k % 7) as f64 - 3.0, r * a.sin());
                assert_eq!(c.project(p).to_bits(), c.project_every(p).to_bits());
                // A point on the loop itself (ties between neighbouring segments).
                let q = c.points[k % n];
                assert_eq!(c.project(q).to_bits(), c.project_every(q).to_bits());
            }
            let p = DVec3::new(f64::NAN, 0.0, 0.0);
            assert_eq!(c.project(p).to_bits(), c.project_every(p).to_bits());
        }
    }

    #[test]
    fn resampling_walks_to_the_points_at_finds() {
        for (n, seed) in [(3, 1), (40, 3), (333, 4)] {
            let c = wobbly(n, seed);
            for (s0, count) in [(0.0, 7), (12.3, 50), (-4.0, 91), (1e3, 333), (0.0, 1000)] {
                let (points, mids) = c.resample(s0, count);
                let step = c.length() / count as f64;
                for j in 0..count {
                    assert_eq!(points[j], c.at(s0 + j as f64 * step));
                    assert_eq!(mids[j], c.at(s0 + (j as f64 + 0.5) * step));
                }
            }
        }
    }

    #[test]
    fn direction_of_nested_squares() {
        let a = Closed::new(&square()).unwrap();
        let b = a.scaled(DVec3::new(0.5, 0.5, 0.0), 0.5);
        assert!(same_direction(&a, &b));
        assert!(!same_direction(&a, &b.reversed()));
    }
}
