//! Appliqué: a colour island that is not a band becomes its own small flat piece, crocheted
//! separately and sewn on where the island was (as amigurumi cows get their spots and bears
//! their inner ears).
//!
//! Entry point: [`applique`]. From the island's stitches on its piece it takes the island's
//! middle, the surface's plane there, and the island's long axis, length and width (from the
//! spread of its stitches, scaled so the outline's area is the island's). The piece is then a
//! flat disc from a magic ring when the island is round, or a flat oval from a foundation chain
//! as long as the island is longer than wide, worked in rounds out to the island's width: six
//! increases a round, three at each end. Its stitches lie flat on that plane over the island,
//! and its seam is its last round, so the assembly says where to sew it.

use glam::Vec3;

use crate::pattern::{PatchPattern, Round, Start, Stitch, StitchKind};
use crate::project::Seam;

/// Islands smaller than this many stitches are not worth a piece: they take the colour around
/// them.
pub const MIN_APPLIQUE: usize = 4;

/// How far above the piece below an appliqué's stitches lie (mm): it is sewn on top.
const LIFT_MM: f32 = 1.0;

/// The flat piece for the island `island` (flat stitch indices in working order) of `base`,
/// worked in yarn `colour` and named `name`, with the seam that sews it on. `w`, `h`: the
/// stitch width and round height (mm). `None` when the island has no stitches.
pub fn applique(
    base: &PatchPattern,
    island: &[usize],
    colour: u16,
    name: &str,
    w: f32,
    h: f32,
) -> Option<(PatchPattern, Seam)> {
    let stitches: Vec<(usize, usize, Vec3)> = base
        .indexed_stitches()
        .map(|(r, s, st)| (r, s, Vec3::from_array(st.pos)))
        .collect();
    let points: Vec<Vec3> = island
        .iter()
        .filter_map(|&i| stitches.get(i).map(|s| s.2))
        .collect();
    if points.is_empty() {
        return None;
    }
    let centre = points.iter().copied().sum::<Vec3>() / points.len() as f32;
    let (u, v) = tangent_plane(base, &stitches, centre)?;
    // The spread on the plane: the long axis and the extents along and across it.
    let (mut xx, mut yy, mut xy) = (0.0f32, 0.0f32, 0.0f32);
    for p in &points {
        let d = *p - centre;
        let (x, y) = (d.dot(u), d.dot(v));
        xx += x * x;
        yy += y * y;
        xy += x * y;
    }
    let n = points.len() as f32;
    let (xx, yy, xy) = (xx / n, yy / n, xy / n);
    let mean = (xx + yy) / 2.0;
    let root = (((xx - yy) / 2.0).powi(2) + xy * xy).sqrt();
    let angle = 0.5 * (2.0 * xy).atan2(xx - yy);
    let long = u * angle.cos() + v * angle.sin();
    let across = u.cross(v).cross(long).normalize_or_zero();
    let mut length = (4.0 * (mean + root).sqrt()).max(w);
    let mut width = (4.0 * (mean - root).max(0.0).sqrt()).max(h);
    // Scale the outline (an ellipse) to the island's area.
    let area = n * w * h;
    let scale = (area / (std::f32::consts::FRAC_PI_4 * length * width)).sqrt();
    length *= scale;
    width *= scale;
    let rounds = ((width / (2.0 * h)).round() as usize).max(1);
    let side = ((length - width) / w).round().max(0.0) as usize;
    // Outward: away from the middle of the piece (its stitches' mean).
    let middle = stitches.iter().map(|s| s.2).sum::<Vec3>() / stitches.len() as f32;
    let mut normal = long.cross(across).normalize_or_zero();
    if normal.dot(centre - middle) < 0.0 {
        normal = -normal;
    }
    // A point of the flat piece, laid on the piece below: at the height of the nearest stitch
    // there (so it follows the curve of the body), a millimetre above it.
    let place = |x: f32, y: f32| {
        let q = centre + long * x * w + across * y * h;
        let below = stitches
            .iter()
            .map(|s| s.2)
            .min_by(|a, b| a.distance_squared(q).total_cmp(&b.distance_squared(q)))
            .unwrap_or(q);
        (q + normal * ((below - q).dot(normal) + LIFT_MM)).to_array()
    };
    let pattern = flat_piece(name, side, rounds, colour, place);
    let mut curve: Vec<[f32; 3]> = pattern
        .rounds
        .last()
        .map(|r| r.stitches.iter().map(|s| s.pos).collect())
        .unwrap_or_default();
    curve.extend(curve.first().copied());
    let seam = Seam {
        patches: [base.name.clone(), name.to_string()],
        curve,
        applique: true,
    };
    Some((pattern, seam))
}

/// The surface's plane at `at` on `base`: along its round, and across the rounds (from the
/// nearest stitch to its neighbours in its round and the nearest in the rounds either side).
fn tangent_plane(
    base: &PatchPattern,
    stitches: &[(usize, usize, Vec3)],
    at: Vec3,
) -> Option<(Vec3, Vec3)> {
    let &(r, s, p) = stitches.iter().min_by(|a, b| {
        a.2.distance_squared(at)
            .total_cmp(&b.2.distance_squared(at))
    })?;
    let round = &base.rounds[r].stitches;
    let pos = |k: usize| Vec3::from_array(round[k % round.len()].pos);
    let along = (pos(s + 1) - pos(s + round.len() - 1)).normalize_or_zero();
    let nearest_in = |r: usize| {
        base.rounds.get(r).and_then(|round| {
            round
                .stitches
                .iter()
                .map(|st| Vec3::from_array(st.pos))
                .min_by(|a, b| a.distance_squared(p).total_cmp(&b.distance_squared(p)))
        })
    };
    let above = nearest_in(r + 1).unwrap_or(p);
    let below = r.checked_sub(1).and_then(nearest_in).unwrap_or(p);
    let up = above - below;
    let normal = along.cross(up).try_normalize().or_else(|| {
        // A round of one stitch, or no round either side: any plane through the round.
        along.try_normalize().map(|a| a.any_orthonormal_vector())
    })?;
    let u = if along.length_squared() > 0.0 {
        along
    } else {
        normal.any_orthonormal_vector()
    };
    Some((u, normal.cross(u)))
}

/// A flat disc (`side` 0: magic ring) or oval (`side` sc along each straight side: a chain of
/// `side + 3`) of `rounds` rounds in yarn `colour`, every round six stitches longer. `place`
/// maps a point of the flat piece, in stitch widths along its long axis and round heights
/// across it, to the surface.
pub fn flat_piece(
    name: &str,
    side: usize,
    rounds: usize,
    colour: u16,
    place: impl Fn(f32, f32) -> [f32; 3],
) -> PatchPattern {
    let stitch = |kind: StitchKind, into: u32| Stitch {
        kind,
        into,
        makes: kind.makes(),
        colour,
        pos: [0.0; 3],
    };
    let mut out: Vec<Round> = Vec::with_capacity(rounds);
    // Stitches of each end of the round below (the two ends grow, the sides stay).
    let mut end: usize;
    let start = if side == 0 {
        out.push(Round {
            stitches: (0..6).map(|_| stitch(StitchKind::Sc, 0)).collect(),
        });
        end = 3;
        Start::MagicRing
    } else {
        let mut first = Vec::new();
        for _ in 0..2 {
            first.extend((0..side).map(|_| stitch(StitchKind::Sc, 1)));
            first.extend((0..2).map(|_| stitch(StitchKind::Inc, 1)));
        }
        out.push(Round { stitches: first });
        end = 4;
        let a = side as f32 / 2.0 + 0.5;
        Start::Chain {
            base: 2 * (side as u32 + 2),
            path: vec![place(-a, 0.0), place(a, 0.0)],
        }
    };
    for _ in 1..rounds {
        let mut round = Vec::new();
        for _ in 0..2 {
            round.extend((0..side).map(|_| stitch(StitchKind::Sc, 1)));
            // Three increases spread over the end.
            let incs: Vec<usize> = (0..3).map(|j| (2 * j + 1) * end / 6).collect();
            round.extend((0..end).map(|k| {
                stitch(
                    if incs.contains(&k) {
                        StitchKind::Inc
                    } else {
                        StitchKind::Sc
                    },
                    1,
                )
            }));
        }
        end += 3;
        out.push(Round { stitches: round });
    }
    // Positions: round k on a stadium of half-width k − 0.5 rounds around the straight middle.
    let half = side as f32 / 2.0;
    for (k, round) in out.iter_mut().enumerate() {
        let radius = k as f32 + 0.5;
        let straight = 2.0 * half;
        let curve = std::f32::consts::PI * radius;
        let perimeter = 2.0 * (straight + curve);
        let n = round.stitches.len();
        for (j, st) in round.stitches.iter_mut().enumerate() {
            let t = (j as f32 + 0.5) / n as f32 * perimeter;
            let (x, y) = stadium(t, half, radius, straight, curve);
            st.pos = place(x, y);
        }
    }
    PatchPattern {
        name: name.to_string(),
        start,
        rounds: out,
    }
}

/// The point at arc length `t` round a stadium: along the top side left to right, round the
/// right end, back along the bottom, round the left end.
fn stadium(t: f32, half: f32, radius: f32, straight: f32, curve: f32) -> (f32, f32) {
    if t < straight {
        (-half + t, radius)
    } else if t < straight + curve {
        let a = (t - straight) / radius;
        (half + radius * a.sin(), radius * a.cos())
    } else if t < 2.0 * straight + curve {
        (half - (t - straight - curve), -radius)
    } else {
        let a = (t - 2.0 * straight - curve) / radius;
        (-half - radius * a.sin(), -radius * a.cos())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::check_workable;

    #[test]
    fn flat_discs_and_ovals_are_workable_and_grow_by_six() {
        for side in [0, 1, 3, 6] {
            for rounds in 1..6 {
                let p = flat_piece("spot", side, rounds, 1, |x, y| [x, y, 0.0]);
                check_workable(&p).unwrap_or_else(|e| panic!("side {side}, {rounds}: {e}"));
                let counts: Vec<u32> = p.rounds.iter().map(|r| r.count()).collect();
                let first = if side == 0 { 6 } else { 2 * side as u32 + 8 };
                assert_eq!(counts[0], first);
                assert!(counts.windows(2).all(|w| w[1] == w[0] + 6), "{counts:?}");
                assert!(
                    p.rounds
                        .iter()
                        .flat_map(|r| &r.stitches)
                        .all(|s| s.colour == 1)
                );
                // The last round is as wide as its rounds and as long as its side.
                let last = &p.rounds[rounds - 1].stitches;
                let max_y = last.iter().map(|s| s.pos[1]).fold(0.0, f32::max);
                let r = rounds as f32 - 0.5;
                assert!(max_y <= r + 1e-4 && max_y >= 0.8 * r, "{max_y}");
            }
        }
    }

    #[test]
    fn a_round_island_becomes_a_disc_and_a_long_one_an_oval() {
        // A flat grid of stitches 5 mm apart: 20 rounds of 40 along x, rounds along y.
        let rounds: Vec<Round> = (0..20)
            .map(|r| Round {
                stitches: (0..40)
                    .map(|s| Stitch {
                        kind: StitchKind::Sc,
                        into: 1,
                        makes: 1,
                        colour: 0,
                        pos: [s as f32 * 5.0, r as f32 * 5.0, 0.0],
                    })
                    .collect(),
            })
            .collect();
        let base = PatchPattern {
            name: "body".into(),
            start: Start::MagicRing,
            rounds,
        };
        let at = |r: usize, s: usize| r * 40 + s;
        // 4 × 4 stitches: a disc about 2 cm across, 2 rounds.
        let square: Vec<usize> = (5..9)
            .flat_map(|r| (10..14).map(move |s| at(r, s)))
            .collect();
        let (disc, seam) = applique(&base, &square, 2, "body appliqué 1", 5.0, 5.0).unwrap();
        assert_eq!(disc.start, Start::MagicRing);
        assert_eq!(disc.rounds.len(), 2);
        assert_eq!(
            seam.patches,
            ["body".to_string(), "body appliqué 1".to_string()]
        );
        // 3 rounds × 12 stitches along a round: an oval from a chain, along x.
        let long: Vec<usize> = (5..8)
            .flat_map(|r| (10..22).map(move |s| at(r, s)))
            .collect();
        let (oval, _) = applique(&base, &long, 2, "body appliqué 2", 5.0, 5.0).unwrap();
        assert!(
            matches!(oval.start, Start::Chain { .. }),
            "{:?}",
            oval.start
        );
        let xs: Vec<f32> = oval
            .rounds
            .last()
            .unwrap()
            .stitches
            .iter()
            .map(|s| s.pos[0])
            .collect();
        let span = xs.iter().copied().fold(f32::MIN, f32::max)
            - xs.iter().copied().fold(f32::MAX, f32::min);
        assert!((40.0..=75.0).contains(&span), "{span}");
        check_workable(&oval).unwrap();
    }
}
