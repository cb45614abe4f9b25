//! Closed polylines measured by arc length: resampling, and the nearest point to a query.

use glam::DVec3;

use crate::geom::segment_param;

/// A closed polyline (first point not repeated) with its cumulative arc length.
#[derive(Clone, Debug)]
pub(crate) struct Closed {
    pub points: Vec<DVec3>,
    /// `cum[i]` is the arc length from `points[0]` to `points[i]`; `cum[n]` the whole length.
    cum: Vec<f64>,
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
        for i in 0..n {
            s += points[i].distance(points[(i + 1) % n]);
            cum.push(s);
        }
        Closed { points, cum }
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
        let len = self.length();
        let s = s.rem_euclid(len);
        let n = self.points.len();
        // The segment i with cum[i] <= s < cum[i + 1].
        let i = match self.cum.binary_search_by(|c| c.total_cmp(&s)) {
            Ok(i) => i.min(n - 1),
            Err(i) => i.saturating_sub(1).min(n - 1),
        };
        let seg = self.cum[i + 1] - self.cum[i];
        let t = if seg > 0.0 {
            ((s - self.cum[i]) / seg).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.points[i].lerp(self.points[(i + 1) % n], t)
    }

    /// Arc length of the point of the loop nearest to `p`.
    pub fn project(&self, p: DVec3) -> f64 {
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
    /// between each and the next.
    pub fn resample(&self, s0: f64, count: usize) -> (Vec<DVec3>, Vec<DVec3>) {
        let step = self.length() / count as f64;
        let points = (0..count).map(|j| self.at(s0 + j as f64 * step)).collect();
        let mids = (0..count)
            .map(|j| self.at(s0 + (j as f64 + 0.5) * step))
            .collect();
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

/// Whether loop `b` runs the same way round as loop `a` (for loops nested on one surface):
/// walking along `a`, the nearest points on `b` should move forwards on the whole.
pub(crate) fn same_direction(a: &Closed, b: &Closed) -> bool {
    let samples = 12;
    let lb = b.length();
    let mut total = 0.0;
    let mut prev = b.project(a.at(0.0));
    for k in 1..=samples {
        let s = b.project(a.at(a.length() * k as f64 / samples as f64));
        let mut d = s - prev;
        d -= lb * (d / lb).round();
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

    #[test]
    fn direction_of_nested_squares() {
        let a = Closed::new(&square()).unwrap();
        let b = a.scaled(DVec3::new(0.5, 0.5, 0.0), 0.5);
        assert!(same_direction(&a, &b));
        assert!(!same_direction(&a, &b.reversed()));
    }
}
