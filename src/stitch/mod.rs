//! Resampling and meshing (the paper's §2.3): place stitches along every contour at the stitch
//! width, and link each round to the round below with only sc, inc and dec, so that every round
//! is workable (DESIGN.md §3). Entry point: [`stitch`].
//!
//! Steps, in working order (from the centre outward, the reverse of wrapping):
//! 1. clean every contour and make every loop run the same way as the outer boundary
//!    (`loops[0]` keeps the direction the wrapping gave it);
//! 2. choose each round's stitch count, `round(length / w)`, adjusted where a round would more
//!    than double or halve the one below (a warning says so) — counts are never fudged later;
//! 3. choose round 1's start (nearest a fixed direction, at random with `settings.seed`, or at
//!    the chain's first end), then on each next round the point nearest the previous start, so
//!    the spiral's jog runs in a line; resample every round from its start by arc length;
//! 4. link each round to the one below ([`link`]): increases or decreases spread by the
//!    geometry, evenly and staggered from round to round.

mod kind;
mod link;
mod polyline;

use glam::DVec3;

use crate::Warning;
use crate::settings::Settings;
use crate::wrap::{Centre, Contours};
use polyline::{Closed, Open};

pub use kind::StitchKind;

/// The fewest stitches of a round worked into a magic ring.
pub const MIN_RING: usize = 6;
/// A round worked into a magic ring with more stitches than this gets smaller rounds added
/// inside it (a ring of 13+ stitches cannot be pulled closed neatly).
pub const MAX_RING: usize = 12;
/// The fewest stitches of any round.
pub const MIN_ROUND: usize = 3;
/// The most stitches of one round (a guard against absurd scales; 500 m of round at 5 mm).
pub const MAX_ROUND: usize = 100_000;

/// A patch's stitches, round by round in working order, each linked to the round below.
#[derive(Clone, Debug, Default)]
pub struct StitchMesh {
    /// What round 1 is worked into.
    pub start: StitchStart,
    /// Working order: `rounds[0]` is round 1 (at the centre), the last lies on the outer
    /// boundary.
    pub rounds: Vec<StitchRound>,
    /// Where a round's count had to be adjusted to stay workable, or contours were unusable.
    /// `round` is 1-based in working order; the patch is not known here.
    pub warnings: Vec<Warning>,
}

/// What round 1 is worked into.
#[derive(Clone, Debug)]
pub enum StitchStart {
    /// A magic ring at this point (round 1's stitches are worked into it, consuming nothing).
    MagicRing { centre: DVec3 },
    /// A foundation chain along `path`; round 1 is worked into `loops`, the chain's stitches
    /// along one side and back along the other, in order.
    Chain { path: Vec<DVec3>, loops: Vec<DVec3> },
}

impl Default for StitchStart {
    fn default() -> Self {
        StitchStart::MagicRing {
            centre: DVec3::ZERO,
        }
    }
}

impl StitchStart {
    /// Loops the start provides to round 1.
    pub fn base(&self) -> usize {
        match self {
            StitchStart::MagicRing { .. } => 0,
            StitchStart::Chain { loops, .. } => loops.len(),
        }
    }
}

/// One round.
#[derive(Clone, Debug, Default)]
pub struct StitchRound {
    /// The contour (index into [`Contours::loops`]) the round's stitch tops lie on; `None` for a
    /// round added inside the innermost contour to close a magic ring.
    pub contour: Option<usize>,
    /// The tops of the round's stitches (the loops the next round is worked into), evenly
    /// spaced by arc length from the round's start, in working direction.
    pub points: Vec<DVec3>,
    /// `mids[j]` is the point on the contour halfway between `points[j]` and `points[j + 1]`.
    pub mids: Vec<DVec3>,
    /// The stitches in the order they are made. Together they consume every loop of the
    /// round below (or the start) once and make every point of this round once.
    pub stitches: Vec<StitchCell>,
}

impl StitchRound {
    /// Stitches this round provides to the next one.
    pub fn count(&self) -> usize {
        self.points.len()
    }
}

/// One stitch: a cell between a round and the round below.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StitchCell {
    pub kind: StitchKind,
    /// The first loop of the round below (or of the start) it is worked into (a dec takes the
    /// next one too). 0 and meaningless for stitches worked into a magic ring.
    pub below: usize,
    /// The first of this round's points it makes (an inc makes the next one too).
    pub top: usize,
    /// The stitch's centre: halfway between its top and its bottom, in mm.
    pub pos: DVec3,
}

/// Resamples a patch's contours into stitches and links every round to the one below.
///
/// Input: the contours (`loops[0]` the outer boundary, then inward; the centre a point or a
/// chain), the stitch width `w` in mm and the `seed` of a random start (`None`: the start is
/// chosen deterministically). Output: rounds in working order whose
/// stitches are only sc / inc / dec and consume exactly what the round below makes. Never
/// panics: unusable contours are skipped with a warning, and a patch with no usable contour
/// becomes a single round at its centre.
pub fn stitch(contours: &Contours, w: f64, seed: Option<u64>) -> StitchMesh {
    let w = if w.is_finite() && w > 0.0 {
        w
    } else {
        Settings::default().stitch_width_mm
    };
    let mut warnings = Vec::new();

    // 1. Clean and orient, outer boundary first.
    let mut outer_first: Vec<(Option<usize>, Closed)> = Vec::new();
    for (i, raw) in contours.loops.iter().enumerate() {
        let Some(mut c) = Closed::new(raw) else {
            warnings.push(Warning::new(format!(
                "contour {i} has fewer than three usable points; skipped"
            )));
            continue;
        };
        if let Some((_, prev)) = outer_first.last()
            && !polyline::same_direction(prev, &c)
        {
            c = c.reversed();
        }
        outer_first.push((Some(i), c));
    }
    let mut loops: Vec<(Option<usize>, Closed)> = outer_first.into_iter().rev().collect();

    let desired = |c: &Closed| -> usize {
        let n = (c.length() / w).round();
        if n.is_finite() {
            (n as usize).clamp(MIN_ROUND, MAX_ROUND)
        } else {
            MIN_ROUND
        }
    };

    // 2. The start, and any rounds it needs.
    let chain = match &contours.centre {
        Centre::Chain(path) => Open::new(path),
        Centre::Point(_) => None,
    };
    let centre = match &contours.centre {
        Centre::Point(p) if p.is_finite() => *p,
        Centre::Chain(path) if !path.is_empty() => {
            let fin: Vec<DVec3> = path.iter().copied().filter(|p| p.is_finite()).collect();
            if fin.is_empty() {
                DVec3::ZERO
            } else {
                fin.iter().copied().sum::<DVec3>() / fin.len() as f64
            }
        }
        _ => loops
            .first()
            .map(|(_, c)| c.centroid())
            .unwrap_or(DVec3::ZERO),
    };

    let mut rounds: Vec<StitchRound> = Vec::with_capacity(loops.len() + 1);
    let start = if let Some(chain) = chain {
        let first_count = balanced(&loops.iter().map(|(_, c)| desired(c)).collect::<Vec<_>>())
            .first()
            .copied();
        // Chain stitches along the path; enough loops that round 1 at most doubles them and
        // at most halves them.
        let along = (chain.length() / w).round().max(1.0) as usize;
        let k = match first_count {
            Some(c1) => along.clamp(c1.div_ceil(4).max(1), c1.max(1)),
            None => along.clamp(2, MAX_ROUND / 2),
        };
        let step = chain.length() / k as f64;
        let side: Vec<DVec3> = (0..k).map(|i| chain.at((i as f64 + 0.5) * step)).collect();
        let mut base = side.clone();
        base.extend(side.iter().rev());
        StitchStart::Chain {
            path: chain.points.clone(),
            loops: base,
        }
    } else {
        // Rings wider than MAX_RING get rounds added inside the innermost contour.
        let mut added = 0;
        while let Some((_, inner)) = loops.first()
            && desired(inner) > MAX_RING
            && added < 8
        {
            let smaller = inner.scaled(centre, 0.5);
            loops.insert(0, (None, smaller));
            added += 1;
        }
        if added > 0 {
            warnings.push(Warning::new(format!(
                "the centre is far inside the innermost contour: {added} round(s) added to close the magic ring"
            )));
        }
        StitchStart::MagicRing { centre }
    };

    // A patch with no usable contour: one round at the centre.
    if loops.is_empty() {
        let points: Vec<DVec3> = match &start {
            StitchStart::Chain { loops, .. } => loops.clone(),
            StitchStart::MagicRing { centre } => vec![*centre; MIN_RING],
        };
        let stitches = points
            .iter()
            .enumerate()
            .map(|(j, &p)| StitchCell {
                kind: StitchKind::Sc,
                below: if start.base() > 0 { j } else { 0 },
                top: j,
                pos: p,
            })
            .collect();
        rounds.push(StitchRound {
            contour: None,
            mids: points.clone(),
            points,
            stitches,
        });
        return StitchMesh {
            start,
            rounds,
            warnings,
        };
    }

    // 3. Counts, from the centre outward, each within half and double of the one below.
    let want = balanced(&loops.iter().map(|(_, c)| desired(c)).collect::<Vec<_>>());
    let mut counts: Vec<usize> = Vec::with_capacity(loops.len());
    for (r, (_, c)) in loops.iter().enumerate() {
        let (lo, hi) = match (r, &start) {
            (0, StitchStart::MagicRing { .. }) => (MIN_RING, MAX_RING.max(desired(c))),
            (0, s) => (s.base().div_ceil(2), 2 * s.base()),
            _ => (counts[r - 1].div_ceil(2), 2 * counts[r - 1]),
        };
        let lo = lo.max(MIN_ROUND);
        let n = want[r].clamp(lo, hi.max(lo));
        let wanted = desired(c);
        // Warn where a round's stitches are made more than a tenth wider or narrower.
        if n.abs_diff(wanted) * 10 > wanted && !(r == 0 && n == MIN_RING) {
            warnings.push(Warning {
                patch: None,
                round: Some(r as u32 + 1),
                message: format!(
                    "the contour wants {wanted} stitches but is worked with {n}, so that it and the rounds either side can be worked into each other (add a seam or change the stitch size)"
                ),
            });
        }
        counts.push(n);
    }

    // 4. Starts and resampling.
    let (first_points, first_mids) = {
        let c = &loops[0].1;
        let s0 = match (&start, seed) {
            (StitchStart::Chain { path, .. }, _) => c.project(path[0]),
            (_, Some(seed)) => unit_random(seed) * c.length(),
            (_, None) => {
                // The point furthest towards a fixed direction (+X, ties broken towards −Z).
                let dir = DVec3::new(1.0, 0.0, -1e-3);
                let mid = c.centroid();
                let best = c
                    .points
                    .iter()
                    .copied()
                    .max_by(|a, b| (*a - mid).dot(dir).total_cmp(&(*b - mid).dot(dir)))
                    .unwrap_or(c.points[0]);
                c.project(best)
            }
        };
        c.resample(s0, counts[0])
    };
    let first = match &start {
        StitchStart::MagicRing { centre } => (0..counts[0])
            .map(|j| StitchCell {
                kind: StitchKind::Sc,
                below: 0,
                top: j,
                pos: (first_points[j] + *centre) * 0.5,
            })
            .collect(),
        StitchStart::Chain { path, loops: base } => {
            link_to_chain(&first_points, &first_mids, path, base)
        }
    };
    rounds.push(StitchRound {
        contour: loops[0].0,
        points: first_points,
        mids: first_mids,
        stitches: first,
    });

    for r in 1..loops.len() {
        let (contour, c) = &loops[r];
        let below = &rounds[r - 1];
        let s0 = c.project(below.points[0]);
        let (points, mids) = c.resample(s0, counts[r]);
        let raw = link::nearest_indices(&points, &below.points, &below.mids);
        let t = link::correspondence(&raw, below.count());
        let shaped = shaped_tops(below);
        let cells = link::link(&t, below.count(), phase(r), &shaped);
        let stitches = cells
            .iter()
            .map(|cell| {
                let top = match cell.kind {
                    StitchKind::Inc => mids[cell.top],
                    _ => points[cell.top],
                };
                let bottom = match cell.kind {
                    StitchKind::Dec => below.mids[cell.below],
                    _ => below.points[cell.below],
                };
                StitchCell {
                    kind: cell.kind,
                    below: cell.below,
                    top: cell.top,
                    pos: (top + bottom) * 0.5,
                }
            })
            .collect();
        rounds.push(StitchRound {
            contour: *contour,
            points,
            mids,
            stitches,
        });
    }

    StitchMesh {
        start,
        rounds,
        warnings,
    }
}

/// Stitch counts where neighbouring contours' lengths jump by more than double (or half),
/// which no round of sc, inc and dec can bridge: the round on the short side gets more
/// stitches (or, for halving, fewer) by the geometric mean of the jump, so that the outer one
/// is adjusted by the same ratio later instead of taking all of it.
fn balanced(want: &[usize]) -> Vec<usize> {
    let mut out = want.to_vec();
    for k in (0..out.len().saturating_sub(1)).rev() {
        let (inner, outer) = (out[k] as f64, out[k + 1] as f64);
        // A little over double is left to the forward clamp (6 → 13 is worked 6 → 12).
        if outer > 2.2 * inner {
            out[k] = (inner * outer / 2.0).sqrt().ceil() as usize;
        } else if 2.2 * outer < inner {
            out[k] = ((2.0 * inner * outer).sqrt().floor() as usize).max(MIN_ROUND);
        }
    }
    out
}

/// Round 1 worked into a foundation chain's loops (`base`: along the chain and back). The
/// correspondence comes from projecting round 1 onto the chain: the arc length along the
/// chain rises on the first side and falls on the way back.
fn link_to_chain(
    points: &[DVec3],
    mids: &[DVec3],
    path: &[DVec3],
    base: &[DVec3],
) -> Vec<StitchCell> {
    let n = base.len();
    let k = n / 2;
    let raw: Vec<f64> = match Open::new(path) {
        Some(chain) if k > 0 => {
            let len = chain.length();
            let s: Vec<f64> = points.iter().map(|&p| chain.project(p)).collect();
            let turn = (0..s.len())
                .max_by(|&a, &b| s[a].total_cmp(&s[b]))
                .unwrap_or(0);
            s.iter()
                .enumerate()
                .map(|(j, &sj)| {
                    let u = if j <= turn { sj } else { 2.0 * len - sj };
                    (u * k as f64 / len - 0.5).rem_euclid(n as f64)
                })
                .collect()
        }
        _ => (0..points.len())
            .map(|j| j as f64 * n as f64 / points.len() as f64)
            .collect(),
    };
    let t = link::correspondence(&raw, n);
    link::link(&t, n, 0.0, &[])
        .into_iter()
        .map(|cell| {
            let top = match cell.kind {
                StitchKind::Inc => mids[cell.top],
                _ => points[cell.top],
            };
            let bottom = match cell.kind {
                StitchKind::Dec => (base[cell.below] + base[(cell.below + 1) % n]) * 0.5,
                _ => base[cell.below],
            };
            StitchCell {
                kind: cell.kind,
                below: cell.below,
                top: cell.top,
                pos: (top + bottom) * 0.5,
            }
        })
        .collect()
}

/// Which of a round's points were made by an inc or a dec.
fn shaped_tops(round: &StitchRound) -> Vec<bool> {
    let mut shaped = vec![false; round.points.len()];
    for cell in &round.stitches {
        match cell.kind {
            StitchKind::Sc => {}
            StitchKind::Dec => shaped[cell.top] = true,
            StitchKind::Inc => {
                shaped[cell.top] = true;
                if let Some(s) = shaped.get_mut(cell.top + 1) {
                    *s = true;
                }
            }
        }
    }
    shaped
}

/// The phase of round `r`'s shaping stitches: golden-ratio steps, so that increases of
/// neighbouring rounds fall between each other instead of stacking into corners.
fn phase(r: usize) -> f64 {
    (0.5 + r as f64 * 0.618_033_988_749_894_9).fract()
}

/// A reproducible number in `[0, 1)` from a seed (SplitMix64). Hand-written: one number per
/// patch does not need a random-number crate.
fn unit_random(seed: u64) -> f64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}
