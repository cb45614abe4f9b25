//! Resampling and meshing (the paper's §2.3): place stitches along every contour at the stitch
//! width, and link each round to the round below with only sc, inc and dec, so that every round
//! is workable (DESIGN.md §3). Entry point: [`stitch`].
//!
//! Steps, in working order (from the centre outward, the reverse of wrapping), each a function:
//! 1. [`working_loops`]: clean every contour and make every loop run the same way as the outer
//!    boundary (`loops[0]` keeps the direction the wrapping gave it);
//! 2. [`choose_start`]: a magic ring of round(2πh/w) stitches (6 at w = h), with rounds added
//!    inside an innermost contour more than 1.1 rings long and 4/3 rows from the centre (one
//!    nearer is drawn in to the ring's length: round 1 takes its place), and between it and a
//!    second contour much longer than two rings; or a foundation chain for an oval centre;
//! 3. [`round_counts`]: each round's count ([`counts`]): the contours' own `round(length / w)`,
//!    smoothed so that after round 2 no round changes by more than 1.3 · 2πh/w (jumps are
//!    spread over the neighbouring rounds), with clean repeats where the shaping goes evenly
//!    all round;
//! 4. [`first_round`] and [`next_round`]: round 1 from a start nearest a fixed direction (at
//!    random with `settings.seed`, or at the chain's first end), each next round from the point
//!    nearest the previous start, so the spiral's jog runs in a line; every round resampled by
//!    arc length and linked to the one below ([`link`]) with only the incs or decs its count
//!    needs, placed by [`place`]: evenly within the stretch that needs them, apart, and away
//!    from the last two shaping rounds'. Where the surface bends so that the stitches would
//!    lean, the round takes a few stitches more (or fewer) and the next gives them back: a
//!    bend worked over two rounds, never an inc and a dec in one round.

mod counts;
mod exact;
mod kind;
mod link;
mod place;
mod polyline;

use glam::DVec3;

use crate::Warning;
use crate::settings::Settings;
use crate::wrap::{Centre, Contours};
use link::Mark;
use polyline::{Closed, Open};

pub use kind::StitchKind;

/// The fewest stitches of a round worked into a magic ring.
pub const MIN_RING: usize = 6;
/// A round worked into a magic ring with more stitches than this gets smaller rounds added
/// inside it (a ring of 13+ stitches cannot be pulled closed neatly).
pub const MAX_RING: usize = 12;
/// A ring's round may lie on a contour up to this many times its own length; a longer
/// innermost contour gets a round added inside it (the first rounds then keep their height).
const RING_STRETCH: f64 = 1.1;
/// A round fits inside the innermost contour only if the contour lies more than this many
/// row heights from the centre (on average, by arc length): one round from the centre to a
/// contour `d` away is `|d − h|` off a row's height, two rounds are `|d/2 − h|` each, and two
/// are nearer from `d = 4h/3`. Nearer than that, round 1 takes the contour's place, drawn in
/// towards the centre to the ring's length (where 6 sc in a magic ring lie), so the pole is
/// not raised by a round squeezed in (`6, 8, 14` works up a nub that stuffing pushes out).
const ROOM: f64 = 4.0 / 3.0;
/// An innermost contour longer than this many times the ring's round is worth a note.
const FAR_CENTRE: f64 = 1.6;
/// A round whose stitches would lean by more than this many stitches (a bend of the surface)
/// is worked as a bend over two rounds ([`stitch`]).
const BEND_SLANT: f64 = 1.5;
/// The most stitches a bend adds to one round (and takes back in the next).
const MAX_BEND: usize = 3;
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
/// chain), the stitch width `w` and row height `h` in mm, and the `seed` of a random start
/// (`None`: the start is chosen deterministically). Output: rounds in working order whose
/// stitches are only sc / inc / dec and consume exactly what the round below makes. Never
/// panics: unusable contours are skipped with a warning, and a patch with no usable contour
/// becomes a single round at its centre.
pub fn stitch(contours: &Contours, w: f64, h: f64, seed: Option<u64>) -> StitchMesh {
    let gauge = Gauge::of(w, h);
    let mut warnings = Vec::new();
    let mut loops = working_loops(contours, &mut warnings);
    let centre = centre_of(contours, &loops);
    let start = choose_start(contours, &mut loops, centre, &gauge, &mut warnings);
    if loops.is_empty() {
        return lone_round(start, warnings);
    }
    let counts = round_counts(&loops, &start, &gauge, &mut warnings);
    let mut rounds: Vec<StitchRound> = Vec::with_capacity(loops.len());
    rounds.push(first_round(&loops[0], &start, counts[0], seed));
    let mut marks = vec![Mark::default(); counts[0]];
    // Whether the round below took a bend's stitches (so this one gives them back).
    let mut bent = false;
    for r in 1..loops.len() {
        let (mut round, mut next_marks, mut slant) =
            next_round(&loops[r], &rounds[r - 1], counts[r], &marks);
        let below = rounds[r - 1].count();
        let bend_here = r >= 2 && r + 1 < loops.len() && slant > BEND_SLANT && !bent;
        bent = false;
        if bend_here {
            // A bend (one side of the round grows, the other shrinks) worked in two rounds,
            // never with an inc and a dec in one: this round takes a few more stitches (or
            // fewer, in a decreasing stretch) where the surface grows, the next gives them
            // back where it shrinks.
            let up = counts[r] >= below;
            for b in 1..=MAX_BEND {
                let c = if up {
                    counts[r] + b
                } else {
                    counts[r].saturating_sub(b)
                };
                // Within the step of both neighbours, and no more than double or half either.
                let next = counts[r + 1];
                if c < MIN_ROUND
                    || c.abs_diff(below) > gauge.step
                    || c.abs_diff(next) > gauge.step
                    || c > 2 * below
                    || 2 * c < below
                    || next > 2 * c
                    || 2 * next < c
                {
                    break;
                }
                let (r2, m2, s2) = next_round(&loops[r], &rounds[r - 1], c, &marks);
                if s2 < slant - 0.25 {
                    (round, next_marks, slant) = (r2, m2, s2);
                    bent = true;
                    if s2 <= BEND_SLANT {
                        break;
                    }
                }
            }
        }
        rounds.push(round);
        marks = next_marks;
    }
    StitchMesh {
        start,
        rounds,
        warnings,
    }
}

/// Stitch width and row height, in mm, and what follows from them.
struct Gauge {
    w: f64,
    h: f64,
    /// Stitches of a magic ring: round(2πh/w), 6 when rows are as tall as stitches are wide.
    ring: usize,
    /// The largest change of count from one round to the next after round 2: 1.3 · 2πh/w.
    step: usize,
}

impl Gauge {
    fn of(w: f64, h: f64) -> Gauge {
        let ok = |x: f64, default: f64| if x.is_finite() && x > 0.0 { x } else { default };
        let defaults = Settings::default();
        let w = ok(w, defaults.stitch_width_mm);
        let h = ok(h, defaults.row_height_mm);
        let flat = std::f64::consts::TAU * h / w;
        Gauge {
            w,
            h,
            ring: (flat.round() as usize).clamp(MIN_ROUND, MAX_RING),
            step: ((1.3 * flat).floor() as usize).max(2),
        }
    }

    /// A contour's own count: `round(length / w)`.
    fn desired(&self, c: &Closed) -> usize {
        let n = (c.length() / self.w).round();
        if n.is_finite() {
            (n as usize).clamp(MIN_ROUND, MAX_ROUND)
        } else {
            MIN_ROUND
        }
    }
}

/// A patch's loops in working order (innermost first), each with its index into
/// [`Contours::loops`] (`None` for a round added inside the innermost contour).
type Loops = Vec<(Option<usize>, Closed)>;

/// Step 1: every usable contour, cleaned, running the same way as the outer boundary
/// (`loops[0]` keeps the direction the wrapping gave it), innermost first.
fn working_loops(contours: &Contours, warnings: &mut Vec<Warning>) -> Loops {
    let mut outer_first: Loops = Vec::new();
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
    outer_first.into_iter().rev().collect()
}

/// The patch's centre: its centre point, the middle of its chain, or the innermost contour's
/// centroid.
fn centre_of(contours: &Contours, loops: &Loops) -> DVec3 {
    match &contours.centre {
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
    }
}

/// Step 2: what round 1 is worked into. A chain (for an oval centre) gets enough loops that
/// round 1 at most doubles and at most halves them. A magic ring whose innermost contour is
/// much longer than the ring's round gets smaller rounds added inside it (a warning says so)
/// where there is room for them ([`ROOM`]); where there is not, round 1 lies on the contour
/// drawn in to the ring's length.
fn choose_start(
    contours: &Contours,
    loops: &mut Loops,
    centre: DVec3,
    gauge: &Gauge,
    warnings: &mut Vec<Warning>,
) -> StitchStart {
    let chain = match &contours.centre {
        Centre::Chain(path) => Open::new(path),
        Centre::Point(_) => None,
    };
    if let Some(chain) = chain {
        let first_count = loops.first().map(|(_, c)| gauge.desired(c));
        let along = (chain.length() / gauge.w).round().max(1.0) as usize;
        let k = match first_count {
            Some(c1) => along.clamp(c1.div_ceil(4).max(1), c1.max(1)),
            None => along.clamp(2, MAX_ROUND / 2),
        };
        let step = chain.length() / k as f64;
        let side: Vec<DVec3> = (0..k).map(|i| chain.at((i as f64 + 0.5) * step)).collect();
        let mut base = side.clone();
        base.extend(side.iter().rev());
        return StitchStart::Chain {
            path: chain.points.clone(),
            loops: base,
        };
    }
    // A ring's round may lie on a contour up to RING_STRETCH times its length; beyond that,
    // rounds are added inside, each about a ring's length (at least half the one outside it).
    let limit = (RING_STRETCH * gauge.ring as f64).ceil() as usize;
    // Worth a note only when the centre is far inside (more than FAR_CENTRE rings' length).
    let far = loops.first().is_some_and(|(_, inner)| {
        gauge.desired(inner) > (FAR_CENTRE * gauge.ring as f64).ceil() as usize
    });
    let mut added = 0;
    // A round fits inside an innermost contour only more than ROOM rows from the centre;
    // nearer, round 1 takes the contour's place, drawn in to the ring's length.
    let room = |c: &Closed| c.mean_distance(centre) > ROOM * gauge.h;
    while let Some((_, inner)) = loops.first()
        && gauge.desired(inner) > limit
        && room(inner)
        && added < 8
    {
        let factor = (gauge.ring as f64 / gauge.desired(inner) as f64).max(0.5);
        let smaller = inner.scaled(centre, factor);
        loops.insert(0, (None, smaller));
        added += 1;
    }
    if let Some((_, inner)) = loops.first()
        && gauge.desired(inner) > limit
    {
        let factor = (gauge.ring as f64 / gauge.desired(inner) as f64).max(0.5);
        loops[0] = (None, inner.scaled(centre, factor));
    }
    // Round 2 at most doubles the ring: a second contour much longer than that (the centre
    // off to one side of the first) gets a round between, the second scaled towards the
    // centre to about double the ring.
    if loops.len() >= 2 && gauge.desired(&loops[1].1) > 5 * gauge.ring / 2 {
        let factor = 2.0 * gauge.ring as f64 / gauge.desired(&loops[1].1) as f64;
        let between = loops[1].1.scaled(centre, factor);
        loops.insert(1, (None, between));
        added += 1;
    }
    if added > 0 && far {
        warnings.push(Warning::new(format!(
            "the centre is far inside the innermost contour: {added} round(s) added to close the magic ring"
        )));
    }
    StitchStart::MagicRing { centre }
}

/// A patch with no usable contour: one round at the centre.
fn lone_round(start: StitchStart, warnings: Vec<Warning>) -> StitchMesh {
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
    StitchMesh {
        start,
        rounds: vec![StitchRound {
            contour: None,
            mids: points.clone(),
            points,
            stitches,
        }],
        warnings,
    }
}

/// Step 3: every round's count ([`counts::counts`]): the contours' own counts, smoothed so no
/// round changes by more than the gauge's step after round 2, with clean repeats where a
/// round's shaping goes evenly all the way round (judged on a first resampling at the
/// contours' own counts). A warning notes where a round's stitches are more than a fifth
/// wider or narrower than its contour asks (a note for the person generating).
fn round_counts(
    loops: &Loops,
    start: &StitchStart,
    gauge: &Gauge,
    warnings: &mut Vec<Warning>,
) -> Vec<usize> {
    let want: Vec<usize> = loops.iter().map(|(_, c)| gauge.desired(c)).collect();
    let mut even = vec![false; loops.len()];
    let mut below: Option<(Vec<DVec3>, Vec<DVec3>)> = None;
    for (r, (_, c)) in loops.iter().enumerate() {
        let s0 = match &below {
            Some((points, _)) => c.project(points[0]),
            None => 0.0,
        };
        let (points, mids) = c.resample(s0, want[r]);
        if let Some((bp, bm)) = &below {
            let raw = link::nearest_indices(&points, bp, bm);
            let t = link::correspondence(&raw, bp.len());
            even[r] = place::is_even(&link::invert(&t, bp.len()), points.len());
        }
        below = Some((points, mids));
    }
    let chain = match start {
        StitchStart::Chain { loops, .. } => Some(loops.len()),
        StitchStart::MagicRing { .. } => None,
    };
    let counts = counts::counts(&want, chain, gauge.ring, gauge.step, &even, MIN_ROUND);
    for (r, (&n, &wanted)) in counts.iter().zip(&want).enumerate() {
        if n.abs_diff(wanted) * 5 > wanted && !(r == 0 && n == gauge.ring) {
            warnings.push(Warning {
                patch: None,
                round: Some(r as u32 + 1),
                message: format!(
                    "the contour wants {wanted} stitches but is worked with {n}, so that the counts change smoothly from round to round (add a seam or change the stitch size)"
                ),
            });
        }
    }
    counts
}

/// Step 4a: round 1 on the innermost contour, from its start (nearest a fixed direction, at
/// random with `seed`, or at the chain's first end), worked into the start.
fn first_round(
    (contour, c): &(Option<usize>, Closed),
    start: &StitchStart,
    count: usize,
    seed: Option<u64>,
) -> StitchRound {
    let s0 = match (start, seed) {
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
    let (points, mids) = c.resample(s0, count);
    let stitches = match start {
        StitchStart::MagicRing { centre } => (0..count)
            .map(|j| StitchCell {
                kind: StitchKind::Sc,
                below: 0,
                top: j,
                pos: (points[j] + *centre) * 0.5,
            })
            .collect(),
        StitchStart::Chain { path, loops: base } => link_to_chain(&points, &mids, path, base),
    };
    StitchRound {
        contour: *contour,
        points,
        mids,
        stitches,
    }
}

/// Step 4b: the next round on its contour, from the point nearest the round below's start
/// (so the spiral's jog runs in a line), resampled by arc length and linked to the round
/// below ([`link::link`]). `marks`: which of the round below's stitches stand over the last
/// two shaping rounds' shaping stitches (for the stagger) and the columns of incs or decs
/// they top; returns the same for this round.
fn next_round(
    (contour, c): &(Option<usize>, Closed),
    below: &StitchRound,
    count: usize,
    marks: &[Mark],
) -> (StitchRound, Vec<Mark>, f64) {
    let s0 = c.project(below.points[0]);
    let (points, mids) = c.resample(s0, count);
    let raw = link::nearest_indices(&points, &below.points, &below.mids);
    let t = link::correspondence(&raw, below.count());
    let cells = link::link(&t, below.count(), marks, true);
    let slant = link::slant_of(&t, below.count(), &cells);
    let shaping = cells
        .iter()
        .filter(|cell| cell.kind != StitchKind::Sc)
        .count();
    let room = 3 * shaping <= below.count();
    let mut next_marks = vec![Mark::default(); points.len()];
    // The mark of loop `i` of the round below (`i` at most its count: the last wraps round to
    // the first, without a division).
    let mark = |i: usize| {
        let len = marks.len();
        let i = if len > 0 && i >= len { i % len } else { i };
        marks.get(i).copied().unwrap_or_default()
    };
    for cell in &cells {
        let under = [mark(cell.below), mark(cell.below + 1)];
        let made = Mark::made(
            cell.kind,
            &under[..cell.kind.into() as usize],
            shaping > 0,
            room,
        );
        for k in 0..cell.kind.makes() as usize {
            if let Some(s) = next_marks.get_mut(cell.top + k) {
                *s = made;
            }
        }
    }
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
    (
        StitchRound {
            contour: *contour,
            points,
            mids,
            stitches,
        },
        next_marks,
        slant,
    )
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
    link::link(&t, n, &[], false)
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

/// A reproducible number in `[0, 1)` from a seed (SplitMix64). Hand-written: one number per
/// patch does not need a random-number crate.
fn unit_random(seed: u64) -> f64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}
