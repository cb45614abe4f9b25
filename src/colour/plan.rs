//! The colour plan: the colour work a crocheter would do, made from the painted stitches of a
//! piece after stitching (and the appliqué pieces it adds).
//!
//! Entry point: [`plan`]. For every piece, in this order:
//!
//! 1. **Covered stitches.** Stitches inside a seam that is not the piece's own edge (where the
//!    muzzle, an ear or the head is sewn on top), and those under a safety eye or embroidery,
//!    are hidden: they take the colour of the stitch
//!    worked before them, so they never cost a change.
//! 2. **Bands.** Each round's main colour is the colour most of its visible stitches have.
//! 3. **Islands.** Stitches not in their round's main colour form islands (connected areas of one
//!    colour). An island that is only the fringe of a band (it touches a round whose main colour
//!    is its own and spans at most [`FRINGE_ROUNDS`] rounds) is a wandering border: it takes
//!    the round's main colour, so the border falls on a round start. So does, except in
//!    tapestry, an island along a border between two bands in a colour between theirs (the
//!    blend of the paint's border, fewer than [`BLEND_ROUNDS`] rounds tall). Other islands are
//!    worked as the [`ColourWork`] says:
//!    * `rounds`: every island is dropped (takes its round's main colour): colour changes only
//!      at round starts;
//!    * `tapestry`: every island is kept (the unused yarn is carried inside the piece);
//!    * `applique`: every island of at least [`MIN_APPLIQUE`] stitches becomes a small flat
//!      piece of its own ([`super::applique`]) sewn on over it; the stitches under it take
//!      the round's main colour;
//!    * `auto` (the default): islands of at least [`MIN_ISLAND`] stitches and on average at
//!      least [`MIN_ISLAND_WIDTH`] stitches wide along their rounds are worked in tapestry
//!      (a big spot keeps its own outline for two changes a round); smaller or narrower ones
//!      (which tapestry would turn into slivers of two changes a round) become appliqué, and
//!      those under [`MIN_APPLIQUE`] stitches are dropped.
//! 4. **Runs.** No run of fewer than [`MIN_RUN`] stitches of a colour is left, in working order:
//!    a short run takes the colour of the runs either side when they agree, else its round's
//!    main colour when a neighbour has it, else the longer neighbour's.

use std::collections::BTreeMap;

use glam::Vec3;

use super::applique::MIN_APPLIQUE;
use super::palette::{Lab3, d2, lab_of};
use super::specks::{Neighbours, StitchLinks, neighbours};
use crate::pattern::PatchPattern;
use crate::project::{Seam, Yarn};
use crate::settings::{ColourWork, Settings};

/// The shortest run of one colour a crocheter is asked to work.
pub const MIN_RUN: usize = 3;

/// The smallest island of a colour the default colour work keeps: about a 2 × 3 stitch patch.
/// Smaller areas of paint (a speck of texture, the thin edge of a spot) are not worth two
/// changes in every round they cross.
pub const MIN_ISLAND: usize = 8;

/// The default colour work keeps an island only when it is on average at least this many
/// stitches wide along the rounds it crosses: it costs two changes in every one of them, and a
/// sliver (a spot's thin edge, a streak of texture) does not show enough to be worth it.
pub const MIN_ISLAND_WIDTH: usize = 4;

/// A band's fringe spanning this many rounds or fewer is a wandering border, moved onto the
/// nearest round start.
pub const FRINGE_ROUNDS: usize = 2;

/// Makes the colour plan of every piece (see the module doc) and drops the yarns it no longer
/// uses from `palette` (renumbering the stitches; the order is kept). `seams` are the
/// project's, in the same units as the stitches (millimetres). `hidden[i]`: stitches of
/// pattern `i` under the face (safety eyes, embroidery: see [`super::face`]), hidden like
/// covered ones; may be shorter than `patterns`. `twins`: the mirror twins `(first, second)`
/// (see [`crate::pattern::make_twins`]): a second whose plan comes out nearly the first's
/// (the paint of a symmetric toy, sampled a little differently) takes the first's plan
/// stitch for stitch, appliqués included, so "make 2" stays true in colour. The islands
/// worked as appliqué are appended to `patterns` as pieces of their own (`left ear appliqué`,
/// numbered when a piece has several), each with the seam that sews it on appended to
/// `seams`. `neighbours`: the stitches' links, shared with painting (found here for a
/// pattern past the patterns they are for). Returns how many stitches changed colour.
pub fn plan(
    patterns: &mut Vec<PatchPattern>,
    palette: &mut Vec<Yarn>,
    seams: &mut Vec<Seam>,
    hidden: &[Vec<bool>],
    twins: &[(usize, usize)],
    settings: &Settings,
    neighbours: &StitchLinks,
) -> usize {
    let reach = (settings.stitch_width_mm.max(settings.row_height_mm) * 1.5) as f32;
    let labs: Vec<Lab3> = palette.iter().map(|y| lab_of(y.rgb)).collect();
    let mut plans: Vec<PiecePlan> = patterns
        .iter()
        .enumerate()
        .map(|(i, p)| {
            // A piece of one yarn has nothing to plan: no island, no run to merge, and a
            // covered stitch takes that yarn too (which stitches are covered need not be known).
            let colour = colours(p);
            if colour.windows(2).all(|w| w[0] == w[1]) {
                return PiecePlan {
                    colours: colour,
                    applique: Vec::new(),
                };
            }
            let mut covered = covered_stitches(p, seams, reach);
            if let Some(h) = hidden.get(i) {
                for (c, h) in covered.iter_mut().zip(h) {
                    *c |= *h;
                }
            }
            match neighbours.of(i, p) {
                Some(graph) => plan_piece(p, &covered, graph, &labs, settings.colour_work),
                None => plan_piece(
                    p,
                    &covered,
                    &self::neighbours(p),
                    &labs,
                    settings.colour_work,
                ),
            }
        })
        .collect();
    for &(a, b) in twins {
        if a < plans.len() && b < plans.len() && nearly_alike(&plans[a], &plans[b]) {
            plans[b] = plans[a].clone();
        }
    }
    let mut changed = 0;
    let mut pieces: Vec<(PatchPattern, Seam)> = Vec::new();
    for (p, PiecePlan { colours, applique }) in patterns.iter_mut().zip(plans) {
        let before: Vec<u16> = self::colours(p);
        changed += before.iter().zip(&colours).filter(|(a, b)| a != b).count();
        for (k, (colour, island)) in applique.iter().enumerate() {
            let name = if applique.len() == 1 {
                format!("{} appliqué", p.name)
            } else {
                format!("{} appliqué {}", p.name, k + 1)
            };
            pieces.extend(super::applique::applique(
                p,
                island,
                *colour,
                &name,
                settings.stitch_width_mm as f32,
                settings.row_height_mm as f32,
            ));
        }
        for (st, c) in p
            .rounds
            .iter_mut()
            .flat_map(|r| &mut r.stitches)
            .zip(colours)
        {
            st.colour = c;
        }
    }
    for (piece, seam) in pieces {
        patterns.push(piece);
        seams.push(seam);
    }
    drop_unused(patterns, palette);
    changed
}

/// A twin's plan that differs from its first's in at most this fraction of the stitches is
/// the same colour work, sampled a little differently.
const TWIN_COLOUR_DIFFERENCE: f64 = 0.1;

/// Whether two twins' plans are the same colour work: as many stitches, as many appliqués of
/// the same colours, and at most [`TWIN_COLOUR_DIFFERENCE`] of the stitches differing.
fn nearly_alike(a: &PiecePlan, b: &PiecePlan) -> bool {
    let differ = a
        .colours
        .iter()
        .zip(&b.colours)
        .filter(|(x, y)| x != y)
        .count();
    a.colours.len() == b.colours.len()
        && a.applique.len() == b.applique.len()
        && a.applique.iter().zip(&b.applique).all(|(x, y)| x.0 == y.0)
        && differ as f64 <= TWIN_COLOUR_DIFFERENCE * a.colours.len() as f64
}

/// Removes the yarns no stitch uses (keeping at least one) and renumbers the stitches.
fn drop_unused(patterns: &mut [PatchPattern], palette: &mut Vec<Yarn>) {
    let mut used = vec![false; palette.len()];
    for st in patterns
        .iter()
        .flat_map(|p| p.rounds.iter().flat_map(|r| &r.stitches))
    {
        if let Some(u) = used.get_mut(st.colour as usize) {
            *u = true;
        }
    }
    if used.iter().all(|u| *u) || !used.iter().any(|u| *u) {
        return;
    }
    let mut remap = vec![0u16; palette.len()];
    let mut next = 0u16;
    for (i, u) in used.iter().enumerate() {
        remap[i] = next;
        next += u16::from(*u);
    }
    for st in patterns
        .iter_mut()
        .flat_map(|p| p.rounds.iter_mut().flat_map(|r| &mut r.stitches))
    {
        if let Some(&c) = remap.get(st.colour as usize) {
            st.colour = c;
        }
    }
    let mut i = 0;
    palette.retain(|_| {
        i += 1;
        used[i - 1]
    });
}

fn colours(p: &PatchPattern) -> Vec<u16> {
    p.rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| s.colour)
        .collect()
}

/// The plan of one piece.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PiecePlan {
    /// Every stitch's colour, in working order.
    pub colours: Vec<u16>,
    /// The islands to work as appliqué: their colour and stitches (flat indices in working
    /// order; in `colours` they have the colour around them).
    pub applique: Vec<(u16, Vec<usize>)>,
}

/// The plan of one piece (see the module doc).
///
/// `graph`: its stitches' neighbours; `labs`: the palette's colours in CIELAB, by yarn index
/// (to tell a blend between two bands).
pub fn plan_piece(
    p: &PatchPattern,
    covered: &[bool],
    graph: &Neighbours,
    labs: &[Lab3],
    work: ColourWork,
) -> PiecePlan {
    let mut colour = colours(p);
    let n = colour.len();
    if n == 0 {
        return PiecePlan::default();
    }
    let round_of: Vec<usize> = p
        .rounds
        .iter()
        .enumerate()
        .flat_map(|(r, round)| std::iter::repeat_n(r, round.stitches.len()))
        .collect();
    let main = main_colours(p, &colour, covered);
    let applique = settle_islands(
        &mut colour,
        covered,
        &Rounds {
            of: &round_of,
            main: &main,
        },
        graph,
        labs,
        work,
    );
    fill_covered(&mut colour, covered);
    merge_short_runs(&mut colour, &round_of, &main, MIN_RUN);
    PiecePlan {
        colours: colour,
        applique,
    }
}

/// Each round's main colour: the one most of its visible stitches have (ties: the previous
/// round's, then the lower index). A round with no visible stitch takes the previous main
/// colour (round 1: the piece's main colour).
fn main_colours(p: &PatchPattern, colour: &[u16], covered: &[bool]) -> Vec<u16> {
    let overall = majority(
        colour
            .iter()
            .zip(covered)
            .filter(|(_, c)| !**c)
            .map(|x| *x.0),
    )
    .or_else(|| majority(colour.iter().copied()))
    .unwrap_or(0);
    let mut out: Vec<u16> = Vec::with_capacity(p.rounds.len());
    let mut k = 0;
    for round in &p.rounds {
        let len = round.stitches.len();
        let visible = (k..k + len).filter(|&i| !covered[i]).map(|i| colour[i]);
        let mut count: BTreeMap<u16, usize> = BTreeMap::new();
        for c in visible {
            *count.entry(c).or_default() += 1;
        }
        let previous = out.last().copied().unwrap_or(overall);
        let best = count
            .iter()
            .max_by(|a, b| {
                a.1.cmp(b.1)
                    .then((*a.0 == previous).cmp(&(*b.0 == previous)))
                    .then(b.0.cmp(a.0))
            })
            .map(|(c, _)| *c)
            .unwrap_or(previous);
        out.push(best);
        k += len;
    }
    out
}

fn majority(values: impl Iterator<Item = u16>) -> Option<u16> {
    let mut count: BTreeMap<u16, usize> = BTreeMap::new();
    for c in values {
        *count.entry(c).or_default() += 1;
    }
    count
        .iter()
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
        .map(|(c, _)| *c)
}

/// Step 3 of the module doc: islands kept, dropped, moved onto the round start or given to
/// appliqué (returned: colour and stitches).
fn settle_islands(
    colour: &mut [u16],
    covered: &[bool],
    rounds: &Rounds,
    graph: &Neighbours,
    labs: &[Lab3],
    work: ColourWork,
) -> Vec<(u16, Vec<usize>)> {
    let (round_of, main) = (rounds.of, rounds.main);
    let mut applique = Vec::new();
    let n = colour.len();
    let off = |i: usize, colour: &[u16]| !covered[i] && colour[i] != main[round_of[i]];
    let mut seen = vec![false; n];
    let mut drop: Vec<usize> = Vec::new();
    for start in 0..n {
        if seen[start] || !off(start, colour) {
            continue;
        }
        let c = colour[start];
        let mut island = vec![start];
        seen[start] = true;
        let mut k = 0;
        let mut fringe = false;
        while k < island.len() {
            let s = island[k];
            k += 1;
            for &t in &graph[s] {
                if colour[t] != c {
                    continue;
                }
                if main[round_of[t]] == c {
                    fringe = true;
                } else if !seen[t] && !covered[t] {
                    seen[t] = true;
                    island.push(t);
                }
            }
        }
        let (lo, hi) = island.iter().fold((usize::MAX, 0), |(lo, hi), &s| {
            (lo.min(round_of[s]), hi.max(round_of[s]))
        });
        let wandering_border = fringe && hi - lo < FRINGE_ROUNDS;
        let shows = island.len() >= MIN_ISLAND && island.len() >= MIN_ISLAND_WIDTH * (hi - lo + 1);
        let sewn = island.len() >= MIN_APPLIQUE;
        let blend = hi - lo < BLEND_ROUNDS && is_blend(c, lo, hi, main, labs);

        let how = match work {
            _ if wandering_border => Work::Drop,
            ColourWork::Auto | ColourWork::Applique if blend => Work::Drop,
            ColourWork::Rounds => Work::Drop,
            ColourWork::Tapestry => Work::Tapestry,
            ColourWork::Applique if sewn => Work::Applique,
            ColourWork::Auto if shows => Work::Tapestry,
            ColourWork::Auto if sewn => Work::Applique,
            ColourWork::Applique | ColourWork::Auto => Work::Drop,
        };
        match how {
            Work::Tapestry => {}
            Work::Drop => drop.extend(island),
            Work::Applique => {
                drop.extend(island.iter().copied());
                applique.push((c, island));
            }
        }
    }
    for s in drop {
        colour[s] = main[round_of[s]];
    }
    applique
}

/// Which round each stitch is in, and each round's main colour.
struct Rounds<'a> {
    of: &'a [usize],
    main: &'a [u16],
}

/// An island spanning fewer rounds than this along a border between two bands, in a colour
/// between theirs, is the blend of the paint's border (a grey ring between a grey hoof and a
/// cream leg), not a patch of colour.
pub const BLEND_ROUNDS: usize = 3;

/// Whether colour `c`, on rounds `lo..=hi`, lies between the main colours either side of a
/// change of main colour at or next to those rounds: ΔE(a, c) + ΔE(c, b) at most 1.25 ΔE(a, b).
fn is_blend(c: u16, lo: usize, hi: usize, main: &[u16], labs: &[Lab3]) -> bool {
    let lab = |k: u16| labs.get(k as usize).copied();
    let de = |x: Lab3, y: Lab3| d2(x, y).sqrt();
    let Some(cl) = lab(c) else {
        return false;
    };
    (lo.saturating_sub(1)..=hi).any(|r| {
        let (Some(&a), Some(&b)) = (main.get(r), main.get(r + 1)) else {
            return false;
        };
        match (lab(a), lab(b)) {
            (Some(al), Some(bl)) if a != b && a != c && b != c => {
                de(al, cl) + de(cl, bl) <= 1.25 * de(al, bl)
            }
            _ => false,
        }
    })
}

/// How one island is worked.
enum Work {
    Tapestry,
    Applique,
    /// It takes its round's main colour.
    Drop,
}

/// Covered stitches take the colour of the visible stitch worked before them (at the start of
/// the piece: the first visible stitch after them), so hiding costs no change.
fn fill_covered(colour: &mut [u16], covered: &[bool]) {
    let Some(first) = (0..colour.len()).find(|&i| !covered[i]) else {
        return;
    };
    let mut previous = colour[first];
    for i in 0..colour.len() {
        if covered[i] {
            colour[i] = previous;
        } else {
            previous = colour[i];
        }
    }
}

/// Step 4 of the module doc: no run shorter than `min_run` stitches (unless the piece is
/// shorter than that).
fn merge_short_runs(colour: &mut [u16], round_of: &[usize], main: &[u16], min_run: usize) {
    loop {
        let runs = runs(colour);
        if runs.len() < 2 {
            return;
        }
        // The shortest run (the first of equals) below the minimum.
        let Some((k, &(c, start, len))) = runs
            .iter()
            .enumerate()
            .filter(|(_, r)| r.2 < min_run)
            .min_by_key(|(k, r)| (r.2, *k))
        else {
            return;
        };
        let prev = k.checked_sub(1).map(|j| runs[j]);
        let next = runs.get(k + 1).copied();
        let round_main = main[round_of[start]];
        let to = match (prev, next) {
            (Some(a), Some(b)) if a.0 == b.0 => a.0,
            (Some(a), Some(b)) => {
                if a.0 != round_main && (b.0 == round_main || b.2 > a.2) {
                    b.0
                } else {
                    a.0
                }
            }
            (Some(a), None) => a.0,
            (None, Some(b)) => b.0,
            (None, None) => c,
        };
        colour[start..start + len].fill(to);
    }
}

/// The runs of one colour in working order: (colour, first stitch, length).
pub fn runs(colour: &[u16]) -> Vec<(u16, usize, usize)> {
    let mut out: Vec<(u16, usize, usize)> = Vec::new();
    for (i, &c) in colour.iter().enumerate() {
        match out.last_mut() {
            Some(run) if run.0 == c => run.2 += 1,
            _ => out.push((c, i, 1)),
        }
    }
    out
}

/// The stitches of `p` hidden under pieces sewn on top: inside the curve of a seam of `p` that
/// is not its own edge (its last round). A stitch is inside when it projects into the curve on
/// the curve's best-fit plane and lies near that plane (within the curve's radius, so the far
/// side of the piece is not counted). `reach`: how near (mm) the last round must be to a seam
/// for it to be the piece's edge.
pub fn covered_stitches(p: &PatchPattern, seams: &[Seam], reach: f32) -> Vec<bool> {
    let stitches: Vec<Vec3> = p
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| Vec3::from_array(s.pos))
        .collect();
    let mut covered = vec![false; stitches.len()];
    let last: Vec<Vec3> = p
        .rounds
        .iter()
        .rev()
        .take(2)
        .flat_map(|r| &r.stitches)
        .map(|s| Vec3::from_array(s.pos))
        .collect();
    for seam in seams.iter().filter(|s| s.patches.contains(&p.name)) {
        let curve: Vec<Vec3> = seam.curve.iter().map(|q| Vec3::from_array(*q)).collect();
        if curve.len() < 3 || last.is_empty() {
            continue;
        }
        let on_edge = curve
            .iter()
            .filter(|q| last.iter().any(|s| s.distance(**q) <= reach))
            .count();
        if on_edge * 10 >= curve.len() * 8 {
            continue; // the piece's own edge: sewn onto something else
        }
        let Some(loop_) = Loop::new(&curve) else {
            continue;
        };
        for (c, s) in covered.iter_mut().zip(&stitches) {
            *c |= loop_.contains(*s);
        }
    }
    covered
}

/// A closed seam curve on its best-fit plane.
struct Loop {
    centre: Vec3,
    normal: Vec3,
    u: Vec3,
    v: Vec3,
    radius: f32,
    polygon: Vec<[f32; 2]>,
}

impl Loop {
    fn new(curve: &[Vec3]) -> Option<Loop> {
        let centre = curve.iter().copied().sum::<Vec3>() / curve.len() as f32;
        // Newell's normal of the closed polygon.
        let mut normal = Vec3::ZERO;
        for (i, a) in curve.iter().enumerate() {
            let b = curve[(i + 1) % curve.len()];
            normal += (*a - centre).cross(b - centre);
        }
        let normal = normal.try_normalize()?;
        let u = normal.any_orthonormal_vector();
        let v = normal.cross(u);
        let radius = curve.iter().map(|q| q.distance(centre)).sum::<f32>() / curve.len() as f32;
        let polygon = curve
            .iter()
            .map(|q| [(*q - centre).dot(u), (*q - centre).dot(v)])
            .collect();
        Some(Loop {
            centre,
            normal,
            u,
            v,
            radius,
            polygon,
        })
    }

    fn contains(&self, p: Vec3) -> bool {
        let d = p - self.centre;
        if d.dot(self.normal).abs() > self.radius * 0.3 {
            return false;
        }
        let (x, y) = (d.dot(self.u), d.dot(self.v));
        let mut inside = false;
        let n = self.polygon.len();
        for i in 0..n {
            let [xa, ya] = self.polygon[i];
            let [xb, yb] = self.polygon[(i + 1) % n];
            if (ya > y) != (yb > y) && x < xa + (y - ya) / (yb - ya) * (xb - xa) {
                inside = !inside;
            }
        }
        inside
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_runs_take_the_colour_around_them() {
        let round_of = vec![0; 12];
        let main = vec![0];
        let mut c = vec![0, 0, 0, 0, 1, 0, 0, 0, 2, 2, 0, 0];
        merge_short_runs(&mut c, &round_of, &main, 3);
        assert_eq!(c, vec![0; 12]);
        // Between two different colours: the round's main colour wins.
        let mut c = vec![1, 1, 1, 2, 0, 0, 0, 0];
        merge_short_runs(&mut c, &[0; 8], &[0], 3);
        assert_eq!(c, vec![1, 1, 1, 0, 0, 0, 0, 0]);
        assert!(runs(&c).iter().all(|r| r.2 >= 3));
    }

    /// What `plan` skips for a piece of one yarn: the full plan leaves it as it is, whichever
    /// stitches are covered and however it is worked.
    #[test]
    fn a_piece_of_one_yarn_plans_to_itself() {
        use crate::pattern::{Round, Start, Stitch, StitchKind};
        let rounds = (0..5)
            .map(|r| Round {
                stitches: (0..6 * (r + 1))
                    .map(|j| {
                        let a = std::f32::consts::TAU * j as f32 / (6 * (r + 1)) as f32;
                        Stitch {
                            kind: StitchKind::Sc,
                            into: 1,
                            makes: 1,
                            colour: 2,
                            pos: [r as f32 * a.cos(), r as f32 * a.sin(), 0.0],
                        }
                    })
                    .collect(),
            })
            .collect();
        let p = PatchPattern {
            name: "disk".into(),
            start: Start::MagicRing,
            rounds,
        };
        let n = p.stitch_count();
        let labs: Vec<Lab3> = [[250, 240, 228], [20, 20, 20], [200, 30, 30]]
            .map(lab_of)
            .to_vec();
        let graph = neighbours(&p);
        for covered in [
            vec![false; n],
            vec![true; n],
            (0..n).map(|i| i % 3 == 0).collect(),
        ] {
            for work in [
                ColourWork::Auto,
                ColourWork::Rounds,
                ColourWork::Tapestry,
                ColourWork::Applique,
            ] {
                let plan = plan_piece(&p, &covered, &graph, &labs, work);
                assert_eq!(plan.colours, vec![2; n]);
                assert!(plan.applique.is_empty());
            }
        }
    }

    #[test]
    fn covered_stitches_copy_the_stitch_before() {
        let mut c = vec![1, 2, 2, 0, 0];
        fill_covered(&mut c, &[false, true, true, false, false]);
        assert_eq!(c, vec![1, 1, 1, 0, 0]);
        let mut c = vec![2, 2, 0];
        fill_covered(&mut c, &[true, true, false]);
        assert_eq!(c, vec![0, 0, 0]);
    }
}
