//! The end of the wrapping: what is left inside the last contour becomes a magic ring (a point)
//! or, when it is long and narrow, a foundation chain along its medial axis.

use glam::{DMat3, DVec3};

use super::Centre;

/// A medial axis longer than this many stitch widths is worked as a chain.
pub(crate) const CHAIN_MIN_STITCHES: f64 = 2.0;

/// The centre of the region inside the closed polyline `last`. `region` holds the surface
/// vertices inside it with their distance from it; the medial axis runs along their ridge of
/// greatest distance. Its length is estimated from the loop's principal extents (length minus
/// width, exact for a stadium); longer than [`CHAIN_MIN_STITCHES`] stitch widths `w` it is a
/// [`Centre::Chain`] of points about half a stitch apart, else a [`Centre::Point`].
pub(crate) fn centre(last: &[DVec3], region: &[(DVec3, f64)], w: f64) -> Centre {
    let deepest = region
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|r| r.0);
    let n = last.len();
    if n < 3 {
        let mean = if n == 0 {
            DVec3::ZERO
        } else {
            last.iter().sum::<DVec3>() / n as f64
        };
        return Centre::Point(deepest.unwrap_or(mean));
    }

    // Segment-length-weighted principal axes of the loop.
    let mut weight = 0.0;
    let mut mean = DVec3::ZERO;
    for i in 0..n {
        let (a, b) = (last[i], last[(i + 1) % n]);
        let l = a.distance(b);
        weight += l;
        mean += 0.5 * l * (a + b);
    }
    if weight <= 0.0 {
        return Centre::Point(deepest.unwrap_or(last[0]));
    }
    mean /= weight;
    let mut cov = DMat3::ZERO;
    for i in 0..n {
        let (a, b) = (last[i], last[(i + 1) % n]);
        let l = a.distance(b);
        let m = 0.5 * (a + b) - mean;
        cov += outer(m, m) * l;
    }
    let e1 = dominant(cov, DVec3::X);
    let l1 = e1.dot(cov * e1);
    let e2 = dominant(cov - outer(e1, e1) * l1, e1.any_orthonormal_vector());
    let e2 = (e2 - e1 * e1.dot(e2)).normalize_or(e1.any_orthonormal_vector());

    let (mut smin, mut smax) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut umin, mut umax) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in last {
        let (s, u) = ((p - mean).dot(e1), (p - mean).dot(e2));
        smin = smin.min(s);
        smax = smax.max(s);
        umin = umin.min(u);
        umax = umax.max(u);
    }
    let width = umax - umin;
    let axis = (smax - smin) - width;
    if axis.is_nan() || axis <= CHAIN_MIN_STITCHES * w {
        return Centre::Point(deepest.unwrap_or(mean));
    }

    // Sample the axis about half a stitch apart; at each sample take the deepest region vertex
    // in a slab across the axis, else the middle of the loop's cross-section there.
    let (s0, s1) = (smin + 0.5 * width, smax - 0.5 * width);
    let samples = ((axis / (0.5 * w)).ceil() as usize).clamp(1, 100_000) + 1;
    let half_slab = 0.5 * w;
    let mut chain: Vec<DVec3> = Vec::with_capacity(samples);
    for k in 0..samples {
        let s = s0 + (s1 - s0) * k as f64 / (samples - 1) as f64;
        let ridge = region
            .iter()
            .filter(|(p, _)| ((p - mean).dot(e1) - s).abs() <= half_slab)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|r| r.0);
        let point = ridge.unwrap_or_else(|| {
            let across = last
                .iter()
                .filter(|p| ((*p - mean).dot(e1) - s).abs() <= half_slab);
            let (lo, hi) = across.fold((None::<(f64, DVec3)>, None::<(f64, DVec3)>), |acc, p| {
                let u = (p - mean).dot(e2);
                let lo = match acc.0 {
                    Some((v, _)) if v <= u => acc.0,
                    _ => Some((u, *p)),
                };
                let hi = match acc.1 {
                    Some((v, _)) if v >= u => acc.1,
                    _ => Some((u, *p)),
                };
                (lo, hi)
            });
            match (lo, hi) {
                (Some((_, a)), Some((_, b))) => 0.5 * (a + b),
                _ => mean + e1 * s,
            }
        });
        if chain.last().is_none_or(|q| q.distance(point) > 1e-9) {
            chain.push(point);
        }
    }
    if chain.len() < 2 {
        return Centre::Point(deepest.unwrap_or(mean));
    }
    Centre::Chain(chain)
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// The eigenvector of the largest eigenvalue of a symmetric positive semi-definite matrix, by
/// power iteration (a 3×3 needs nothing more).
fn dominant(m: DMat3, start: DVec3) -> DVec3 {
    // Start off every axis so no eigenvector is missed by symmetry.
    let mut v = (start + DVec3::new(0.31, 0.57, 0.73)).normalize();
    for _ in 0..100 {
        let next = m * v;
        let len = next.length();
        if len.is_nan() || len <= 1e-300 {
            return v;
        }
        v = next / len;
    }
    v
}
