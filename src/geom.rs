//! Small geometry the stages share, written once: the nearest point of a segment.

use glam::DVec3;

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
