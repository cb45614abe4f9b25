//! A shape without a model: where each stitch of an imported piece starts, from its stitches
//! alone, so the stuffed simulation ([`crate::sim::stuff`]) has a skin to inflate.
//!
//! Each round is laid on a circle (a stadium, for a piece started on a chain) whose length is
//! the round's stitches × w, each round h further along the surface than the one below: a
//! surface of revolution that is already nearly taut. The simulation does the rest.

use std::f64::consts::PI;

use glam::DVec3;

use crate::pattern::{PatchPattern, Start};

/// Sets every stitch's `pos` (and a chain start's path) of `pattern`, in mm, with the piece's
/// first round at the origin and its rounds stacked up the y axis. `w` × `h`: the stitch size.
/// Returns the corners of its bounding box.
pub fn lay_out(pattern: &mut PatchPattern, w: f64, h: f64) -> (DVec3, DVec3) {
    // Half the length of the chain's straight sides (0 for a magic ring).
    let half = match &pattern.start {
        Start::MagicRing => 0.0,
        Start::Chain { base, .. } => (base.div_ceil(2).max(1) - 1) as f64 * w / 2.0,
    };
    if let Start::Chain { base, path } = &mut pattern.start {
        let n = base.div_ceil(2).max(2) as usize;
        *path = (0..n)
            .map(|i| {
                let x = -half + 2.0 * half * i as f64 / (n - 1) as f64;
                [x as f32, 0.0, 0.0]
            })
            .collect();
    }
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let (mut y, mut radius) = (0.0f64, 0.0f64);
    // A piece that closes (its last round a small fraction of its widest) is stuffed round:
    // its rounds start on a ball whose pole-to-pole meridian is the rounds' height, never
    // wider than their stitches allow, so the 6-increase flat start domes as stuffing pushes
    // it out. An open piece (a disk, a cup, a tube) starts as its stitches lie.
    let counts: Vec<f64> = pattern
        .rounds
        .iter()
        .map(|r| r.count().max(1) as f64)
        .collect();
    let widest = counts.iter().copied().fold(0.0, f64::max);
    let closes = counts.len() >= 3 && counts.last().is_some_and(|&c| c <= (widest / 3.0).max(8.0));
    let meridian = (counts.len() as f64 + 1.0) * h;
    for (k, round) in pattern.rounds.iter_mut().enumerate() {
        let count = counts[k];
        // Perimeter 4·half + 2π·r = count × w.
        let mut r = ((count * w - 4.0 * half) / (2.0 * PI)).max(0.05 * w);
        if closes {
            let ball = meridian / PI * (PI * (k as f64 + 1.0) * h / meridian).sin();
            r = r.min(ball.max(0.05 * w));
        }
        let dr = r - radius;
        y += (h * h - dr * dr).max(0.0).sqrt();
        radius = r;
        let mut at = 0.0;
        for s in &mut round.stitches {
            let t = (at + f64::from(s.makes) * 0.5) / count;
            at += f64::from(s.makes);
            let p = stadium(t, half, r, y);
            lo = lo.min(p);
            hi = hi.max(p);
            s.pos = p.as_vec3().to_array();
        }
    }
    if pattern.rounds.is_empty() {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    (
        lo.min(DVec3::new(-half, 0.0, 0.0)),
        hi.max(DVec3::new(half, 0.0, 0.0)),
    )
}

/// The point a fraction `t` of the way round a stadium (straight sides 2·half along x,
/// semicircles of radius `r` at their ends) at height `y`, starting at (−half, y, −r) and
/// running along +x first (the way round 1 works along the chain).
fn stadium(t: f64, half: f64, r: f64, y: f64) -> DVec3 {
    let straight = 2.0 * half;
    let arc = PI * r;
    let s = t.rem_euclid(1.0) * (2.0 * straight + 2.0 * arc);
    if s < straight {
        DVec3::new(-half + s, y, -r)
    } else if s < straight + arc {
        let a = -PI / 2.0 + (s - straight) / r;
        DVec3::new(half + r * a.cos(), y, r * a.sin())
    } else if s < 2.0 * straight + arc {
        DVec3::new(half - (s - straight - arc), y, r)
    } else {
        let a = PI / 2.0 + (s - 2.0 * straight - arc) / r;
        DVec3::new(-half + r * a.cos(), y, r * a.sin())
    }
}

/// Moves a piece's stitches (and chain path) by `by`.
pub fn shift(pattern: &mut PatchPattern, by: DVec3) {
    let by = by.as_vec3().to_array();
    let add = |p: &mut [f32; 3]| {
        for k in 0..3 {
            p[k] += by[k];
        }
    };
    for s in pattern.rounds.iter_mut().flat_map(|r| &mut r.stitches) {
        add(&mut s.pos);
    }
    if let Start::Chain { path, .. } = &mut pattern.start {
        path.iter_mut().for_each(add);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stadium_with_no_straight_is_a_circle() {
        for t in [0.0, 0.1, 0.37, 0.5, 0.9] {
            let p = stadium(t, 0.0, 2.0, 1.0);
            assert!((p.x.hypot(p.z) - 2.0).abs() < 1e-9);
            assert_eq!(p.y, 1.0);
        }
        // Its length is the perimeter asked for: 4·half + 2π·r.
        let (half, r) = (3.0, 1.0);
        let n = 1000;
        let len: f64 = (0..n)
            .map(|i| {
                stadium(i as f64 / n as f64, half, r, 0.0).distance(stadium(
                    (i + 1) as f64 / n as f64,
                    half,
                    r,
                    0.0,
                ))
            })
            .sum();
        assert!((len - (4.0 * half + 2.0 * PI * r)).abs() < 0.01, "{len}");
    }
}
