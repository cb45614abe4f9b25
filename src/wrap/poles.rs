//! The poles of a closed patch: where the magic ring goes and where the piece is closed.
//!
//! A closed patch is worked as a crocheter works a ball or a body: a magic ring at one pole,
//! rounds to the other, decrease and close. The wrapping runs the other way (from the closing
//! pole, where the first contour is a small circle, to wherever the contours end), so the
//! closing pole is the one chosen here: the vertex farthest along the surface from the start
//! pole, which is the seam file's `start` point when there is one, else the end of the patch's
//! longest axis that points up (+y; +x, then +z, for an axis across y).

use glam::{DMat3, DVec3};

use super::surface::Surface;

/// The vertex to close at (the wrapping's seed): the farthest along the surface from the
/// start pole, which is the vertex nearest `start` when given, else the end of the longest axis.
pub(crate) fn closing_pole(s: &Surface, start: Option<DVec3>) -> Option<u32> {
    if s.positions.is_empty() {
        return None;
    }
    let from = match start.filter(|p| p.is_finite()) {
        Some(p) => nearest_vertex(s, p),
        None => axis_end(s),
    };
    Some(farthest(s, from))
}

/// The surface vertex nearest `p` (a linear scan: once per patch).
fn nearest_vertex(s: &Surface, p: DVec3) -> u32 {
    (0..s.positions.len() as u32)
        .min_by(|&a, &b| {
            s.positions[a as usize]
                .distance_squared(p)
                .total_cmp(&s.positions[b as usize].distance_squared(p))
        })
        .unwrap_or(0)
}

/// The vertex farthest along the longest axis (the area-weighted principal direction),
/// at the end that points up. When the patch is about as long every way (a ball), the axis is
/// +y itself.
fn axis_end(s: &Surface) -> u32 {
    let total: f64 = s.vertex_area.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return 0;
    }
    let mean = s
        .positions
        .iter()
        .zip(&s.vertex_area)
        .map(|(p, a)| *p * *a)
        .sum::<DVec3>()
        / total;
    let mut cov = DMat3::ZERO;
    for (p, a) in s.positions.iter().zip(&s.vertex_area) {
        let d = *p - mean;
        cov += DMat3::from_cols(d * d.x, d * d.y, d * d.z) * *a;
    }
    let (axis, ratio) = principal(cov);
    // Within 10 % of the next extent there is no longest axis to speak of.
    let mut axis = if ratio < 1.1 { DVec3::Y } else { axis };
    let key = [axis.y, axis.x, axis.z];
    if key
        .iter()
        .find(|c| c.abs() > 1e-6)
        .is_some_and(|&c| c < 0.0)
    {
        axis = -axis;
    }
    (0..s.positions.len() as u32)
        .max_by(|&a, &b| {
            axis.dot(s.positions[a as usize])
                .total_cmp(&axis.dot(s.positions[b as usize]))
                .then(b.cmp(&a))
        })
        .unwrap_or(0)
}

/// The dominant eigenvector of a symmetric 3×3 matrix and how much larger its eigenvalue is
/// than the next one (power iteration, then again on the deflated matrix).
fn principal(m: DMat3) -> (DVec3, f64) {
    let power = |m: DMat3, start: DVec3| crate::geom::dominant_eigen(m, start, 200);
    let (e1, l1) = power(m, DVec3::new(0.31, 0.57, 0.73));
    let deflated = m - DMat3::from_cols(e1 * e1.x, e1 * e1.y, e1 * e1.z) * l1;
    let (_, l2) = power(deflated, e1.any_orthonormal_vector() + 0.1 * e1);
    let ratio = if l2 > 1e-300 {
        (l1 / l2).sqrt()
    } else {
        f64::INFINITY
    };
    (e1, ratio)
}

/// The vertex farthest from `from` along the surface's edges (Dijkstra; on a mesh refined to
/// a fraction of a row the path lengths are within a few percent of geodesic ones, plenty to
/// pick a pole). Ties go to the lower index.
pub(crate) fn farthest(s: &Surface, from: u32) -> u32 {
    let dist =
        crate::geom::edge_distances(&s.positions, &[from], f64::INFINITY, |v| s.neighbours(v));
    let mut best = (0.0, from);
    for (v, &d) in dist.iter().enumerate() {
        if d.is_finite() && (d > best.0 || (d == best.0 && (v as u32) < best.1)) {
            best = (d, v as u32);
        }
    }
    best.1
}
