//! Wrapping (the paper's §2.2): cover a disk-like patch with contours of constant spacing,
//! stepped inward from its outer boundary. Entry point: [`wrap`].
//!
//! Each round computes the Euclidean 3D distance from the previous contour for the vertices of
//! a band next to it only, grown over the mesh from the previous contour through the vertices
//! closer than a row height (so a fold of the surface that comes near in space but is far
//! along the surface is never reached). The iso-line at one row height is traced through the
//! band's triangles with marching triangles ([`march`]); the vertices it leaves behind are
//! covered for good, so a later contour never runs back over them. Distances come from a
//! kd-tree over the contour ([`nearest`]), so one round costs time in proportion to its band
//! and the whole wrapping is linear in the patch's vertices.

mod centre;
mod march;
mod nearest;
mod poles;
mod surface;

use glam::DVec3;

use crate::Warning;
use crate::segment::{Patch, Topology};

use march::{EdgePoint, contour_length, loop_length};
use nearest::PolylineDistance;
use surface::Surface;

/// The contours of one patch, from the outer boundary inward.
#[derive(Clone, Debug, Default)]
pub struct Contours {
    /// Closed polylines (the first point is not repeated), `loops[0]` the outer boundary, each
    /// next one a row height further in. Every loop runs the same way as the outer boundary: the
    /// part of the patch further in lies to its left, seen from the side the patch's triangles
    /// face (outside the model).
    pub loops: Vec<Vec<DVec3>>,
    /// What is left at the centre once no further contour fits.
    pub centre: Centre,
    pub warnings: Vec<Warning>,
}

/// The end of the wrapping at the patch's centre.
#[derive(Clone, Debug)]
pub enum Centre {
    /// A short medial axis: a single point, worked as a magic ring.
    Point(DVec3),
    /// A long medial axis: a foundation chain along this polyline (an oval start).
    Chain(Vec<DVec3>),
}

impl Default for Centre {
    fn default() -> Self {
        Centre::Point(DVec3::ZERO)
    }
}

/// One piece of a wrapped patch: the patch's own piece, or a branch cut off where its rounds
/// split (see [`wrap_pieces`]).
#[derive(Clone, Debug)]
pub struct WrappedPiece {
    pub contours: Contours,
    /// `None` for the patch's own piece; for a branch, the piece it is sewn onto (an index into
    /// the list [`wrap_pieces`] returns, always an earlier one). The branch was cut along its
    /// `contours.loops[0]`, which lies between two rounds of that piece.
    pub parent: Option<usize>,
    /// Surface area the piece's rounds cover, in mm².
    pub area_mm2: f64,
    /// Whether the piece is closed at `contours.loops[0]` (a closed patch: the last round is a
    /// small circle round the closing pole, pulled shut through its front loops) rather than
    /// sewn on or left open there.
    pub closed: bool,
}

/// Edges longer than this many row heights are split before wrapping: crossings are placed
/// exactly on edges, but a contour is straight within a triangle, so triangles much larger
/// than a row would cut the corners of small contours. (0.5 costs Spot twice the time for
/// no difference a crocheter could see.)
const REFINE_ROWS: f64 = 0.75;
/// An innermost contour shorter than this many stitch widths is no round (fewer stitches than
/// a magic ring holds): it is left to the centre.
const MIN_LOOP_STITCHES: f64 = 2.0;
/// A branch with less area than this many stitches, or an opening shorter than this many
/// stitch widths, is too small to be a piece of its own (a nub a row or two high): it is left
/// to the rounds around it, which lie within a stitch of most of it.
const BRANCH_MIN_STITCHES: f64 = 3.0;

/// Wraps a workable patch into contours: the patch's own piece only (see [`wrap_pieces`] for
/// the branches).
pub fn wrap(patch: &Patch, h: f64, w: f64) -> Contours {
    wrap_pieces(patch, h, w)
        .into_iter()
        .next()
        .map(|p| p.contours)
        .unwrap_or_default()
}

/// Wraps a workable patch (a disk after hole filling, or a closed genus-0 surface) into
/// contours, as one piece or several.
///
/// Input: `patch.positions` in mm, `patch.triangles` (holes already filled),
/// `patch.boundaries[0]` the outer boundary (none for a closed patch, which starts from a
/// small circle around its closing pole: see `poles`), `patch.start` the magic ring's pole for
/// a closed patch; `h` (the row height, mm) is the spacing of the contours, `w` (the stitch
/// width, mm) decides what is too small to be a round and how long a
/// centre must be to become a chain.
///
/// Output: the patch's own piece first, then every branch, each with its [`Contours`]:
/// `loops[0]` the outer boundary (or the closing circle, or the cut a branch was taken off
/// along), then one loop per row height inward (every point of `loops[k + 1]` about h from
/// `loops[k]`), and the centre. Where a contour splits into several loops, the one around the
/// largest remaining area goes on and every other becomes a branch piece of its own, wrapped
/// from that loop to its tip (branches of branches too); only nubs smaller than
/// `BRANCH_MIN_STITCHES` stitches are left to the rounds around them.
pub fn wrap_pieces(patch: &Patch, h: f64, w: f64) -> Vec<WrappedPiece> {
    let n = patch.positions.len() as u32;
    // A closed patch may still list the cuts that were filled (where pieces are sewn on).
    let outer = match patch.topology {
        Topology::Sphere => None,
        _ => patch.boundaries.first(),
    };
    let boundary: Vec<DVec3> = outer
        .map(|b| {
            b.vertices
                .iter()
                .filter(|&&v| v < n)
                .map(|&v| patch.positions[v as usize])
                .collect()
        })
        .unwrap_or_default();
    let closed = outer.is_none();
    let single = |contours: Contours| {
        vec![WrappedPiece {
            contours,
            parent: None,
            area_mm2: patch.area,
            closed: false,
        }]
    };
    if !(h.is_finite() && h > 0.0 && w.is_finite() && w > 0.0) || (!closed && boundary.len() < 3) {
        let mut out = Contours::default();
        out.warnings.push(Warning::patch(
            &patch.name,
            "cannot wrap: the row height and stitch width must be positive and the boundary needs three points",
        ));
        out.centre = centre::centre(&boundary, &[], w.abs());
        out.loops.push(boundary);
        return single(out);
    }

    let outer_vertices: &[u32] = outer.map_or(&[], |b| b.vertices.as_slice());
    let surface = Surface::new(
        &patch.positions,
        &patch.triangles,
        outer_vertices,
        REFINE_ROWS * h,
    );
    if closed {
        let pieces = poles::closing_pole(&surface, patch.start)
            .and_then(|pole| wrap_closed(&surface, pole, h, w));
        let Some(mut pieces) = pieces else {
            let mut out = Contours::default();
            out.warnings.push(Warning::patch(
                &patch.name,
                "cannot wrap: the patch is empty",
            ));
            return single(out);
        };
        // The closing pole's cap (inside the first contour) belongs to the patch's own piece.
        let branches: f64 = pieces[1..].iter().map(|p| p.area_mm2).sum();
        pieces[0].area_mm2 = (patch.area - branches).max(0.0);
        return pieces;
    }
    let mut first: Vec<EdgePoint> = surface
        .boundary
        .iter()
        .map(|&v| EdgePoint {
            out: v,
            inn: v,
            pos: surface.positions[v as usize],
        })
        .collect();
    if boundary_runs_backwards(&surface) {
        first.reverse();
    }
    let mut wrapper = Wrapper::new(&surface, h);
    wrap_fronts(&mut wrapper, first, 0, false, w)
}

/// Wraps a closed surface from `pole`: the first contour is the circle one row round it (the
/// last round, closed through its front loops). `None` when no contour fits.
fn wrap_closed(surface: &Surface, pole: u32, h: f64, w: f64) -> Option<Vec<WrappedPiece>> {
    let mut wrapper = Wrapper::new(surface, h);
    let seed = [EdgePoint {
        out: pole,
        inn: pole,
        pos: surface.positions[pole as usize],
    }];
    let step = wrapper.step(&seed, 1);
    let (kept, _) = wrapper.choose(step.loops, 1)?;
    Some(wrap_fronts(&mut wrapper, kept, 1, true, w))
}

/// Wraps from `first` inward until no contour is left, and every branch found on the way from
/// its own first loop. Rounds are numbered on from `round`.
fn wrap_fronts(
    wrapper: &mut Wrapper,
    first: Vec<EdgePoint>,
    mut round: u32,
    closed: bool,
    w: f64,
) -> Vec<WrappedPiece> {
    let surface = wrapper.s;
    let h = wrapper.h;
    // Fronts still to wrap, last first: (piece, its first loop, the vertices beyond it that
    // were set aside when it was found).
    let mut pieces: Vec<WrappedPiece> = vec![WrappedPiece {
        contours: Contours::default(),
        parent: None,
        area_mm2: 0.0,
        closed,
    }];
    let mut fronts: Vec<(usize, Vec<EdgePoint>, Vec<u32>)> = vec![(0, first, Vec::new())];
    // Each round covers at least one vertex or moves the contour along every edge it crosses
    // by a row; this bound is never reached on a sane patch and stops a degenerate one.
    let max_rounds = 2 * surface.positions.len() as u32 + 16;
    while let Some((piece, first, set_aside)) = fronts.pop() {
        for &v in &set_aside {
            wrapper.vertex[v as usize].covered = false;
        }
        let mut out = Contours::default();
        out.loops.push(dedup(first.iter().map(|p| p.pos).collect()));
        let mut prev = first;
        let mut region: Vec<(DVec3, f64)> = Vec::new();
        let mut covered_area = 0.0;
        while round < max_rounds {
            round += 1;
            let step = wrapper.step(&prev, round);
            covered_area += step.area;
            match wrapper.choose(step.loops, round) {
                Some((kept, others)) => {
                    for other in others {
                        let big = other.area >= BRANCH_MIN_STITCHES * w * h
                            && other.opening >= BRANCH_MIN_STITCHES * w
                            && other.first.len() >= 3;
                        if big {
                            pieces.push(WrappedPiece {
                                contours: Contours::default(),
                                parent: Some(piece),
                                area_mm2: 0.0,
                                closed: false,
                            });
                            fronts.push((pieces.len() - 1, other.first, other.members));
                        } else {
                            covered_area += other.area;
                        }
                    }
                    out.loops.push(dedup(kept.iter().map(|p| p.pos).collect()));
                    prev = kept;
                }
                None => {
                    region = wrapper
                        .band
                        .iter()
                        .map(|&v| (surface.positions[v as usize], wrapper.vertex[v as usize].d))
                        .collect();
                    break;
                }
            }
        }
        // Innermost loops too short to hold stitches go to the centre.
        while out.loops.len() > 1
            && out
                .loops
                .last()
                .is_some_and(|l| loop_length(l) < MIN_LOOP_STITCHES * w)
        {
            out.loops.pop();
        }
        let last = out.loops.last().map(Vec::as_slice).unwrap_or(&[]);
        out.centre = centre::centre(last, &region, w);
        pieces[piece].contours = out;
        pieces[piece].area_mm2 = covered_area;
    }
    pieces
}

/// Whether the boundary runs against the triangles' winding (the patch on its right), judged
/// by the majority of its edges.
fn boundary_runs_backwards(s: &Surface) -> bool {
    let n = s.boundary.len();
    let mut vote = 0i64;
    for i in 0..n {
        let (a, b) = (s.boundary[i], s.boundary[(i + 1) % n]);
        for &t in s.triangles_of(a) {
            let t = s.triangles[t as usize];
            for k in 0..3 {
                if t[k] == a && t[(k + 1) % 3] == b {
                    vote += 1;
                } else if t[k] == b && t[(k + 1) % 3] == a {
                    vote -= 1;
                }
            }
        }
    }
    vote < 0
}

/// Drops consecutive points closer than a micrometre (a contour through a vertex meets it
/// from two edges).
fn dedup(mut points: Vec<DVec3>) -> Vec<DVec3> {
    points.dedup_by(|a, b| a.distance_squared(*b) < 1e-12);
    while points.len() > 1 && points[0].distance_squared(points[points.len() - 1]) < 1e-12 {
        points.pop();
    }
    points
}

/// The outcome of one round (its band stays in `Wrapper::band` until the next).
struct Step {
    /// The loops of the new iso-line.
    loops: Vec<Vec<EdgePoint>>,
    /// The area of the vertices the round covered.
    area: f64,
}

/// A component of the surface left beyond a round that is not the one wrapped on: a branch.
struct Other {
    area: f64,
    /// The length of its loops (where it opens onto the round).
    opening: f64,
    /// Its longest loop: where its own wrapping starts.
    first: Vec<EdgePoint>,
    /// Its vertices, marked covered until its own wrapping starts.
    members: Vec<u32>,
}

/// A vertex's state in the wrapping.
#[derive(Clone, Copy, Default)]
struct VertexState {
    /// Distance from the previous contour, valid where `stamp` is the current round.
    d: f64,
    stamp: u32,
    /// The nearest contour vertex found: the next query's head start.
    hint: u32,
    /// Behind the current contour, never to be wrapped again.
    covered: bool,
}

/// The state carried from round to round.
struct Wrapper<'a> {
    s: &'a Surface,
    h: f64,
    /// What each vertex carries, side by side (a vertex's fields are read together).
    vertex: Vec<VertexState>,
    tri_stamp: Vec<u32>,
    /// The last round's band: the vertices that were inside the previous contour and are
    /// closer to it than a row (their distances stay in `d` until the next round), what the
    /// centre is made of when no loop is left.
    band: Vec<u32>,
    /// Buffers kept from round to round.
    outside_seeds: Vec<u32>,
    candidates: Vec<(u32, u8)>,
    prev_pos: Vec<DVec3>,
    trace: march::Scratch,
    /// Flood-fill labels for splitting the region into components (made the first time a
    /// round has more than one loop).
    label_round: Vec<u32>,
    label: Vec<u32>,
}

impl<'a> Wrapper<'a> {
    fn new(s: &'a Surface, h: f64) -> Self {
        let nv = s.positions.len();
        Wrapper {
            s,
            h,
            vertex: vec![VertexState::default(); nv],
            tri_stamp: vec![0; s.triangles.len()],
            band: Vec::new(),
            outside_seeds: Vec::new(),
            candidates: Vec::new(),
            prev_pos: Vec::new(),
            trace: march::Scratch::default(),
            label_round: Vec::new(),
            label: Vec::new(),
        }
    }

    /// One round: the band next to `prev`, its distances, the iso-line one row further in.
    /// Marks the band's vertices nearer than a row as covered.
    fn step(&mut self, prev: &[EdgePoint], round: u32) -> Step {
        let s = self.s;
        let h = self.h;
        let mut prev_pos = std::mem::take(&mut self.prev_pos);
        prev_pos.clear();
        prev_pos.extend(prev.iter().map(|p| p.pos));
        let tree = PolylineDistance::new(&prev_pos);
        let mut queue = std::mem::take(&mut self.band);
        queue.clear();
        let mut outside_seeds = std::mem::take(&mut self.outside_seeds);
        outside_seeds.clear();
        for (k, p) in prev.iter().enumerate() {
            for v in [p.inn, p.out] {
                if self.vertex[v as usize].stamp == round {
                    continue;
                }
                // Behind the contour only a rough value is needed (it places a crossing only
                // on a mesh coarser than a row); ahead of it, exact from a row on.
                let threshold = if self.vertex[v as usize].covered {
                    f64::INFINITY
                } else {
                    h
                };
                let (dist, j) = tree.distance_below(s.positions[v as usize], k as u32, threshold);
                self.vertex[v as usize].stamp = round;
                self.vertex[v as usize].hint = j;
                if self.vertex[v as usize].covered {
                    self.vertex[v as usize].d = -dist;
                    outside_seeds.push(v);
                } else {
                    self.vertex[v as usize].d = dist;
                    if dist < h {
                        queue.push(v);
                    }
                }
            }
        }
        // Grow the band over the mesh through vertices nearer than a row.
        let mut head = 0;
        while head < queue.len() {
            let v = queue[head];
            head += 1;
            let hint = self.vertex[v as usize].hint;
            for &u in s.neighbours(v) {
                let ui = u as usize;
                // One branch on both (whether a neighbour is new is as good as random).
                let known = &self.vertex[ui];
                if known.covered | (known.stamp == round) {
                    continue;
                }
                let (dist, j) = tree.distance_below(s.positions[ui], hint, h);
                self.vertex[ui].stamp = round;
                self.vertex[ui].d = dist;
                self.vertex[ui].hint = j;
                if dist < h {
                    queue.push(u);
                }
            }
        }

        // The triangles the iso-line crosses, each with the mask of its corners inside (ahead of
        // the new contour): every such triangle has a corner in the band or behind the contour
        // (a seed), so it is among theirs. Each is measured the first time it is met; the
        // corner it was met from is not inside.
        let mut candidates = std::mem::take(&mut self.candidates);
        candidates.clear();
        {
            let vertex = &self.vertex[..];
            let tri_stamp = &mut self.tri_stamp[..];
            // Every corner's state is read and combined without a branch: whether a corner is
            // inside is as good as random, and a branch on it mispredicted about every third
            // time. The corner a triangle is met from needs no exception: a band vertex is
            // nearer than a row and a seed is covered, so neither is inside.
            let inside = |v: u32| {
                let v = &vertex[v as usize];
                !v.covered & ((v.stamp != round) | (v.d >= h))
            };
            // Two plain loops (a chained iterator checks which half it is in at every step).
            for part in [&queue, &outside_seeds] {
                for &v in part.iter() {
                    for &t in s.triangles_of(v) {
                        if tri_stamp[t as usize] != round {
                            tri_stamp[t as usize] = round;
                            let c = s.triangles[t as usize];
                            let mask = inside(c[0]) as u8
                                | (inside(c[1]) as u8) << 1
                                | (inside(c[2]) as u8) << 2;
                            if mask != 0 {
                                candidates.push((t, mask));
                            }
                        }
                    }
                }
            }
        }
        let beyond = h + s.max_edge;
        let loops = {
            let vertex = &self.vertex;
            let value = |v: u32| {
                let v = &vertex[v as usize];
                if v.stamp == round {
                    v.d
                } else if v.covered {
                    0.0
                } else {
                    beyond
                }
            };
            let crossing = |out: u32, inn: u32| {
                let (po, pi) = (s.positions[out as usize], s.positions[inn as usize]);
                let (vo, vi) = (value(out), value(inn));
                let linear = if vi > vo {
                    ((h - vo) / (vi - vo)).clamp(0.0, 1.0)
                } else {
                    0.5
                };
                if vertex[out as usize].covered
                    || vertex[out as usize].stamp != round
                    || vertex[inn as usize].stamp != round
                {
                    // An edge from behind the previous contour (a mesh coarser than a row):
                    // the distance is not monotone along it, interpolate.
                    return po.lerp(pi, linear);
                }
                // The distance along the edge is not linear (it bends by about L²/8d): find
                // where it equals a row by regula falsi (Illinois), so the error of one round
                // does not carry into the next.
                let hint = vertex[inn as usize].hint;
                // Each point asked for is near the last one: its answer is the next start.
                let mut warm = hint;
                let (mut t0, mut f0, mut t1, mut f1) = (0.0, vo - h, 1.0, vi - h);
                let mut t = linear;
                let mut side = 0;
                for _ in 0..12 {
                    if f0.is_nan() || f1.is_nan() || f1 <= f0 {
                        break;
                    }
                    t = (t0 * f1 - t1 * f0) / (f1 - f0);
                    let (dist, j) = tree.distance_from(po.lerp(pi, t), hint, warm);
                    warm = j;
                    let f = dist - h;
                    if f.abs() < 1e-4 * h {
                        break;
                    }
                    if f < 0.0 {
                        (t0, f0) = (t, f);
                        if side == -1 {
                            f1 *= 0.5;
                        }
                        side = -1;
                    } else {
                        (t1, f1) = (t, f);
                        if side == 1 {
                            f0 *= 0.5;
                        }
                        side = 1;
                    }
                }
                po.lerp(pi, t.clamp(0.0, 1.0))
            };
            march::trace(s, &candidates, crossing, &mut self.trace)
        };
        drop(tree);
        let mut area = 0.0;
        for &v in &queue {
            self.vertex[v as usize].covered = true;
            area += s.vertex_area[v as usize];
        }
        self.band = queue;
        self.outside_seeds = outside_seeds;
        self.candidates = candidates;
        self.prev_pos = prev_pos;
        Step { loops, area }
    }

    /// Picks the loop to go on with from a round's loops: the one around the largest remaining
    /// area. Every other component of the remaining surface is set aside (marked covered) and
    /// returned with its longest loop and its vertices. `None` when no loop is left.
    fn choose(
        &mut self,
        loops: Vec<Vec<EdgePoint>>,
        round: u32,
    ) -> Option<(Vec<EdgePoint>, Vec<Other>)> {
        let valid = |l: &Vec<EdgePoint>| l.len() >= 3 && contour_length(l) > 1e-9;
        if loops.len() == 1 && valid(&loops[0]) {
            return loops.into_iter().next().map(|l| (l, Vec::new()));
        }
        if loops.is_empty() {
            return None;
        }
        if self.label_round.is_empty() {
            let nv = self.s.positions.len();
            self.label_round = vec![0; nv];
            self.label = vec![0; nv];
        }
        // Grow the components of the remaining surface that the loops bound, all at once,
        // always the smallest so far: once all but one are complete and that one has grown
        // past them, it is the largest and need not be walked to its end (the region left can
        // be most of the patch).
        struct Comp {
            stack: Vec<u32>,
            members: Vec<u32>,
            area: f64,
            done: bool,
            /// Merged into another component met while growing (two loops around one region).
            alias: Option<u32>,
        }
        let mut comps: Vec<Comp> = Vec::new();
        let mut loop_comp: Vec<u32> = Vec::with_capacity(loops.len());
        for l in &loops {
            let seed = l
                .iter()
                .map(|p| p.inn)
                .find(|&v| !self.vertex[v as usize].covered);
            let comp = match seed {
                None => u32::MAX,
                Some(v) if self.label_round[v as usize] == round => self.label[v as usize],
                Some(v) => {
                    let c = comps.len() as u32;
                    self.label_round[v as usize] = round;
                    self.label[v as usize] = c;
                    comps.push(Comp {
                        stack: vec![v],
                        members: vec![v],
                        area: 0.0,
                        done: false,
                        alias: None,
                    });
                    c
                }
            };
            loop_comp.push(comp);
        }
        let resolve = |comps: &[Comp], mut c: u32| {
            while let Some(a) = comps[c as usize].alias {
                c = a;
            }
            c
        };
        let has_valid = |comps: &[Comp], c: u32| {
            (0..loops.len()).any(|i| {
                loop_comp[i] != u32::MAX && resolve(comps, loop_comp[i]) == c && valid(&loops[i])
            })
        };
        loop {
            let open: Vec<u32> = (0..comps.len() as u32)
                .filter(|&c| !comps[c as usize].done && comps[c as usize].alias.is_none())
                .collect();
            let largest_done = comps
                .iter()
                .filter(|c| c.done && c.alias.is_none())
                .map(|c| c.area)
                .fold(0.0, f64::max);
            let c = match open.len() {
                0 => break,
                1 if comps[open[0] as usize].area > largest_done && has_valid(&comps, open[0]) => {
                    break;
                }
                _ => open
                    .iter()
                    .copied()
                    .min_by(|&a, &b| comps[a as usize].area.total_cmp(&comps[b as usize].area))
                    .unwrap_or(open[0]),
            };
            // A batch of steps before choosing again.
            for _ in 0..64 {
                let Some(x) = comps[c as usize].stack.pop() else {
                    comps[c as usize].done = true;
                    break;
                };
                comps[c as usize].area += self.s.vertex_area[x as usize];
                for &u in self.s.neighbours(x) {
                    let ui = u as usize;
                    if self.vertex[ui].covered {
                        continue;
                    }
                    if self.label_round[ui] != round {
                        self.label_round[ui] = round;
                        self.label[ui] = c;
                        comps[c as usize].stack.push(u);
                        comps[c as usize].members.push(u);
                    } else {
                        let other = resolve(&comps, self.label[ui]);
                        if other != c {
                            // The same region: fold the other into this one.
                            let mut o = std::mem::take(&mut comps[other as usize].stack);
                            let mut m = std::mem::take(&mut comps[other as usize].members);
                            let area = comps[other as usize].area;
                            comps[other as usize].alias = Some(c);
                            let this = &mut comps[c as usize];
                            this.stack.append(&mut o);
                            this.members.append(&mut m);
                            this.area += area;
                            this.done = false;
                        }
                    }
                }
            }
        }
        let lengths: Vec<f64> = loops.iter().map(|l| contour_length(l)).collect();
        // The component still growing (if any) is larger than every complete one.
        let area_of = |c: u32| {
            let comp = &comps[c as usize];
            if comp.done { comp.area } else { f64::INFINITY }
        };
        let best = (0..loops.len())
            .filter(|&i| valid(&loops[i]) && loop_comp[i] != u32::MAX)
            .max_by(|&a, &b| {
                let ka = (area_of(resolve(&comps, loop_comp[a])), lengths[a]);
                let kb = (area_of(resolve(&comps, loop_comp[b])), lengths[b]);
                ka.partial_cmp(&kb).unwrap_or(std::cmp::Ordering::Equal)
            })?;
        let keep = resolve(&comps, loop_comp[best]);
        // Set every other component aside: cover its vertices.
        let mut others = Vec::new();
        let mut loops: Vec<Option<Vec<EdgePoint>>> = loops.into_iter().map(Some).collect();
        for c in 0..comps.len() as u32 {
            if c == keep || comps[c as usize].alias.is_some() {
                continue;
            }
            let mut opening = 0.0;
            let mut longest: Option<usize> = None;
            for i in 0..loops.len() {
                if loop_comp[i] != u32::MAX && resolve(&comps, loop_comp[i]) == c {
                    opening += lengths[i];
                    if longest.is_none_or(|j| lengths[i] > lengths[j]) {
                        longest = Some(i);
                    }
                }
            }
            let members = std::mem::take(&mut comps[c as usize].members);
            for &v in &members {
                self.vertex[v as usize].covered = true;
            }
            others.push(Other {
                area: comps[c as usize].area,
                opening,
                first: longest.and_then(|i| loops[i].take()).unwrap_or_default(),
                members,
            });
        }
        loops[best].take().map(|l| (l, others))
    }
}
