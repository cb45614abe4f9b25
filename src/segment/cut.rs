//! Exact cuts: a working copy of the mesh that is refined as seams are cut into it.
//!
//! Every cut is the zero set of a linear function `d(p) = n · (p − o)` (a plane) restricted to
//! some of its connected pieces (a plane cut within a radius) or to a path between two
//! vertices (one segment of a drawn line). Triangles the chosen zero set crosses are split on
//! it, so the cut runs exactly along the curve: new vertices on edges, new edges on the curve.
//! Cut edges are remembered; patches are what is left connected across uncut edges.
//!
//! A cut looks only at the triangles near it, found through a uniform grid of the input
//! triangles' boxes built once: a split triangle's pieces hang below it (they lie within its
//! box), so the grid finds them through the input triangle they were cut from. The triangles
//! keep the order of a flat list in which every split replaced its triangle by its pieces:
//! [`CutMesh::finish`] makes that list.

use std::collections::{BinaryHeap, HashMap, HashSet};

use glam::DVec3;

use crate::mesh::closest::closest_on_triangle;

/// A crossing this close to a vertex (as a fraction of its edge) goes through the vertex
/// instead: no sliver triangles, and cuts that meet share vertices.
const SNAP: f64 = 0.05;

/// A hash map and set with a fast fixed hasher (the keys are our own vertex and edge numbers,
/// not an attacker's; SipHash was a fifth of segmentation's time).
pub(crate) type FastMap<K, V> = HashMap<K, V, foldhash::fast::FixedState>;
pub(crate) type FastSet<K> = HashSet<K, foldhash::fast::FixedState>;

/// Key of the undirected edge `(a, b)`.
pub(crate) fn key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (u64::from(lo) << 32) | u64::from(hi)
}

/// The triangles on each undirected edge (more than two on a non-manifold edge): the
/// (edge, triangle) pairs sorted by edge, searched by bisection. A sorted list rather than a
/// hash map of vectors: one allocation, and several times faster to build on 100k triangles.
pub(crate) struct EdgeMap {
    pairs: Vec<(u64, u32)>,
}

impl EdgeMap {
    pub(crate) fn new(triangles: &[[u32; 3]]) -> EdgeMap {
        let pairs = crate::mesh::edge_sort::by_edge(triangles, |a, b, t, _| (key(a, b), t));
        EdgeMap { pairs }
    }

    /// The map of the sides of some triangles only, given as (number, corners): the same
    /// answers as the whole map for edges all of whose triangles are among them, built in time
    /// for those.
    pub(crate) fn of_some(triangles: impl Iterator<Item = (u32, [u32; 3])>) -> EdgeMap {
        let mut pairs: Vec<(u64, u32)> = triangles
            .flat_map(|(t, tri)| (0..3).map(move |i| (key(tri[i], tri[(i + 1) % 3]), t)))
            .collect();
        pairs.sort_unstable();
        EdgeMap { pairs }
    }

    /// The triangles on edge `(a, b)`, in increasing order.
    pub(crate) fn faces(&self, a: u32, b: u32) -> EdgeFaces<'_> {
        let k = key(a, b);
        let start = self.pairs.partition_point(|p| p.0 < k);
        let mut end = start;
        while end < self.pairs.len() && self.pairs[end].0 == k {
            end += 1;
        }
        EdgeFaces {
            pairs: &self.pairs[start..end],
        }
    }
}

/// No triangle across this side: a boundary edge.
pub(crate) const BOUNDARY: u32 = u32::MAX;
/// More than one triangle across this side: a non-manifold edge.
pub(crate) const NON_MANIFOLD: u32 = u32::MAX - 1;

impl EdgeMap {
    /// For every triangle side `i` (from corner `i` to corner `i + 1`), the triangle across it,
    /// or [`BOUNDARY`] or [`NON_MANIFOLD`].
    pub(crate) fn across(&self, triangles: &[[u32; 3]]) -> Vec<[u32; 3]> {
        let mut out = vec![[BOUNDARY; 3]; triangles.len()];
        let mut start = 0;
        while start < self.pairs.len() {
            let mut end = start + 1;
            while end < self.pairs.len() && self.pairs[end].0 == self.pairs[start].0 {
                end += 1;
            }
            let run = &self.pairs[start..end];
            for &(k, t) in run {
                let tri = triangles[t as usize];
                let Some(i) = (0..3).find(|&i| key(tri[i], tri[(i + 1) % 3]) == k) else {
                    continue;
                };
                out[t as usize][i] = match run {
                    [_] => BOUNDARY,
                    [a, b] => {
                        if a.1 == t {
                            b.1
                        } else {
                            a.1
                        }
                    }
                    _ => NON_MANIFOLD,
                };
            }
            start = end;
        }
        out
    }
}

/// The triangles on one edge.
pub(crate) struct EdgeFaces<'a> {
    pairs: &'a [(u64, u32)],
}

impl EdgeFaces<'_> {
    pub(crate) fn len(&self) -> usize {
        self.pairs.len()
    }

    /// The two triangles of a manifold interior edge.
    pub(crate) fn pair(&self) -> Option<[u32; 2]> {
        match self.pairs {
            [a, b] => Some([a.1, b.1]),
            _ => None,
        }
    }
}

/// No node: the end of a chain, or a vertex not looked at.
const NONE: u32 = u32::MAX;

/// Pieces of a triangle deeper than this (2 bits a level) renumber every triangle first.
const MAX_DEPTH: u8 = 32;

/// One triangle of the cut mesh, made when the input was copied in or when a cut split one.
/// A triangle a plane cut splits is not alive any more: its pieces are, in its place.
#[derive(Clone, Debug)]
struct Node {
    corners: [u32; 3],
    /// The input triangle it was cut from.
    origin: u32,
    alive: bool,
    /// Its place among the triangles: the order they would have if every plane cut replaced a
    /// triangle in place by its pieces and every point inserted put its new triangles at the
    /// end (as a flat list did). The high 64 bits number the top-level triangles; then 2 bits
    /// a level, the piece's number among its triangle's pieces.
    key: u128,
    depth: u8,
    /// Its pieces after a plane cut: `count` nodes from `first`, in order.
    first: u32,
    count: u8,
    /// The first of the triangles an inserted point split off it (chained by `next`): they
    /// lie within its box, so a search over it finds them.
    extra: u32,
    next: u32,
    /// Its side of the zero set in the cut at hand (+1 or −1).
    label: i8,
}

/// The input triangles by a uniform grid, built once: a triangle is listed in the cell of its
/// box's centre (a search looks as far as the largest half box farther), but for the few
/// larger than half a cell, which every search looks at. Every later triangle lies within the
/// box of the input triangle it was cut from, so it is found through that one.
#[derive(Clone, Debug)]
struct Grid {
    lo: DVec3,
    cell: f64,
    /// 1 / `cell`.
    inverse: f64,
    dims: [usize; 3],
    /// The largest half extent of a listed triangle's box along each axis.
    reach: DVec3,
    /// The triangles larger than half a cell along some axis.
    big: Vec<u32>,
    /// Cell `c`'s triangles are `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    /// The grid of triangles with box centres `centres` and half extents `halves`, all boxes
    /// within `lo..hi`, their mean largest half extent `mean`.
    fn new(centres: &[DVec3], halves: &[DVec3], lo: DVec3, hi: DVec3, mean: f64) -> Grid {
        if centres.is_empty() {
            return Grid {
                lo: DVec3::ZERO,
                cell: 1.0,
                inverse: 1.0,
                dims: [1; 3],
                reach: DVec3::ZERO,
                big: Vec::new(),
                start: vec![0, 0],
                items: Vec::new(),
            };
        }
        let extent = hi - lo;
        let diag = extent.length().max(f64::MIN_POSITIVE);
        // About one cell a triangle, at most four.
        let floor = (diag * 1e-3).max(f64::MIN_POSITIVE);
        let volume = extent.x.max(floor) * extent.y.max(floor) * extent.z.max(floor);
        let n = centres.len();
        // Cells about four times a triangle's mean half extent (but not too many).
        let mut cell = (4.0 * mean)
            .max((volume / (4 * n) as f64).cbrt())
            .max(diag * 1e-4);
        let mut dims;
        loop {
            dims = extent
                .to_array()
                .map(|e| ((e / cell).ceil() as usize).clamp(1, 1 << 10));
            if dims[0] * dims[1] * dims[2] <= 4 * n + 64 {
                break;
            }
            cell *= 1.5;
        }
        let mut grid = Grid {
            lo,
            cell,
            inverse: 1.0 / cell,
            dims,
            reach: DVec3::ZERO,
            big: Vec::new(),
            start: Vec::new(),
            items: Vec::new(),
        };
        let cells = dims[0] * dims[1] * dims[2];
        let limit = 0.5 * cell;
        // Per triangle, its cell (`cells` for a big one: listed apart).
        let of: Vec<u32> = centres
            .iter()
            .zip(halves)
            .enumerate()
            .map(|(t, (&c, &h))| {
                if h.max_element() > limit {
                    grid.big.push(t as u32);
                    cells as u32
                } else {
                    grid.reach = grid.reach.max(h);
                    grid.cell(grid.index(c)) as u32
                }
            })
            .collect();
        let mut start = vec![0u32; cells + 2];
        for &c in &of {
            start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; n - grid.big.len()];
        for (t, &c) in of.iter().enumerate() {
            if (c as usize) < cells {
                items[fill[c as usize] as usize] = t as u32;
                fill[c as usize] += 1;
            }
        }
        start.truncate(cells + 1);
        grid.start = start;
        grid.items = items;
        grid
    }

    /// The cell of `p` along each axis, clamped to the grid.
    fn index(&self, p: DVec3) -> [usize; 3] {
        [0, 1, 2].map(|i| self.along(i, p[i]))
    }

    /// The cell of coordinate `x` along `axis`, clamped to the grid (a cast saturates: below
    /// the grid and NaN give 0).
    fn along(&self, axis: usize, x: f64) -> usize {
        (((x - self.lo[axis]) * self.inverse) as usize).min(self.dims[axis] - 1)
    }

    fn cell(&self, i: [usize; 3]) -> usize {
        (i[2] * self.dims[1] + i[1]) * self.dims[0] + i[0]
    }

    fn items(&self, c: usize) -> &[u32] {
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// The mesh being cut.
#[derive(Clone, Debug)]
pub(crate) struct CutMesh {
    pub positions: Vec<DVec3>,
    /// Undirected edges (see [`key`]) that are cut.
    pub cut: FastSet<u64>,
    /// Vertices that must not move: on a cut already, or an inserted line point.
    pub pinned: Vec<bool>,
    /// Every triangle ever made (the input's first, by their input numbers).
    nodes: Vec<Node>,
    /// The top-level triangles in order: the input's, then those inserted points split off.
    tops: Vec<u32>,
    grid: Grid,
    /// The largest diagonal of an input triangle's box: no triangle is larger (but for moved
    /// vertices).
    longest: f64,
    /// How far vertices have been moved onto planes, summed over the cuts: no part of a
    /// triangle lies farther than this outside its box.
    moved: f64,
    /// A length far above rounding errors of coordinates and far below any feature.
    tiny: f64,
    /// Per vertex, its number among the vertices of the cut at hand ([`NONE`] between cuts).
    local: Vec<u32>,
    /// Per input triangle, the last search that reached it.
    seen: Vec<u32>,
    search: u32,
    /// Scratch for [`CutMesh::near_any`]'s walk down from input triangles, kept from search
    /// to search (grown afresh each time, it was reallocated 400 times on Spot).
    stack: Vec<u32>,
    /// The number of the next top-level triangle's place (see [`Node::key`]).
    next_rank: u64,
    /// After [`CutMesh::finish`], per triangle, its number in the flat list.
    index_of: Vec<u32>,
}

/// The cut mesh as a flat list of triangles, in order, when cutting is done.
pub(crate) struct Refined {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    /// For every triangle, the input mesh triangle it was cut from.
    pub origin: Vec<u32>,
    /// Undirected edges (see [`key`]) that are cut.
    pub cut: FastSet<u64>,
}

/// How to choose the pieces of a plane's zero set to cut.
pub(crate) enum Selection {
    /// Every connected piece lying wholly within `radius` of `centre`.
    Within { centre: DVec3, radius: f64 },
    /// The shortest path along the zero set from vertex `from` to vertex `to` (both on it).
    Path { from: u32, to: u32 },
}

/// What a cut did.
#[derive(Debug, Default)]
pub(crate) struct CutOutcome {
    /// Number of edges of the (refined) mesh newly marked as cut.
    pub edges: usize,
    /// For `Within`: the pieces of the zero set, as (nearest, farthest) distance to the centre.
    pub pieces: Vec<(f64, f64)>,
    /// For `Path`: whether `to` was reachable from `from`.
    pub reached: bool,
}

#[derive(Clone, Copy)]
enum SegKind {
    /// The zero set crosses this triangle.
    Triangle(u32),
    /// The zero set runs along this existing edge.
    Edge,
}

struct Segment {
    nodes: [u32; 2],
    kind: SegKind,
}

/// A plane's zero set on some triangles: the graph of vertex nodes (ids below the vertex
/// count `nv`) and edge-crossing nodes (`nv + k`), with what it was made from.
struct ZeroSet {
    nv: usize,
    /// The corners of the triangles looked at (vertex `verts[i]` is `local[verts[i]] == i`).
    verts: Vec<u32>,
    /// Per corner: whether snapped onto the plane, and its side of it.
    snapped: Vec<bool>,
    signs: Vec<i8>,
    crossing: FastMap<u64, u32>,
    crossing_edge: Vec<(u32, u32)>,
    crossing_pos: Vec<DVec3>,
    segments: Vec<Segment>,
}

impl ZeroSet {
    fn node_pos(&self, positions: &[DVec3], n: u32) -> DVec3 {
        if (n as usize) < self.nv {
            positions[n as usize]
        } else {
            self.crossing_pos[n as usize - self.nv]
        }
    }

    /// A node's number among this zero set's nodes (corners first, then crossings).
    fn compact(&self, local: &[u32], n: u32) -> u32 {
        if (n as usize) < self.nv {
            local[n as usize]
        } else {
            (self.verts.len() + n as usize - self.nv) as u32
        }
    }
}

/// Whether the box `lo..hi`, grown by `grow`, meets the slab `|normal · (p − origin)| <= width`
/// and the ball of `radius` around `centre`.
#[allow(clippy::too_many_arguments)]
fn box_meets(
    lo: DVec3,
    hi: DVec3,
    grow: f64,
    normal: DVec3,
    origin: DVec3,
    width: f64,
    centre: DVec3,
    radius: f64,
) -> bool {
    let (lo, hi) = (lo - grow, hi + grow);
    let mid = (lo + hi) * 0.5;
    let half = (hi - lo) * 0.5;
    let off = normal.dot(mid - origin).abs();
    if off > width + normal.abs().dot(half) {
        return false;
    }
    (lo - centre).max(centre - hi).max(DVec3::ZERO).length() <= radius
}

impl CutMesh {
    pub(crate) fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> CutMesh {
        let n = positions.len();
        // One pass over the triangles' boxes: their centres, bounds, largest half extent.
        let mut centres: Vec<DVec3> = Vec::with_capacity(triangles.len());
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        let mut halves: Vec<DVec3> = Vec::with_capacity(triangles.len());
        let mut mean = 0.0f64;
        let mut diagonal = 0.0f64;
        for t in &triangles {
            let c = t.map(|v| positions[v as usize]);
            let (a, b) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
            centres.push((a + b) * 0.5);
            halves.push((b - a) * 0.5);
            lo = lo.min(a);
            hi = hi.max(b);
            mean += 0.5 * (b - a).max_element();
            diagonal = diagonal.max((b - a).length_squared());
        }
        let mean = mean / triangles.len().max(1) as f64;
        let longest = diagonal.sqrt();
        let scale = positions
            .iter()
            .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
        let nodes = triangles
            .iter()
            .enumerate()
            .map(|(t, &corners)| Node {
                corners,
                origin: t as u32,
                alive: true,
                key: (t as u128) << 64,
                depth: 0,
                first: NONE,
                count: 0,
                extra: NONE,
                next: NONE,
                label: 0,
            })
            .collect();
        CutMesh {
            grid: Grid::new(&centres, &halves, lo, hi, mean),
            tops: (0..triangles.len() as u32).collect(),
            seen: vec![0; triangles.len()],
            nodes,
            longest,
            moved: 0.0,
            tiny: 1e-9 * (scale + longest) + f64::MIN_POSITIVE,
            local: vec![NONE; n],
            search: 0,
            stack: Vec::new(),
            next_rank: triangles.len() as u64,
            index_of: Vec::new(),
            positions,
            cut: FastSet::default(),
            pinned: vec![false; n],
        }
    }

    /// The corners of triangle `t`.
    pub(crate) fn corners(&self, t: u32) -> [u32; 3] {
        self.nodes[t as usize].corners
    }

    /// The triangles alive, in order.
    pub(crate) fn in_order(&self) -> Vec<u32> {
        let mut out = Vec::with_capacity(self.nodes.len());
        let mut stack: Vec<u32> = Vec::new();
        for &top in &self.tops {
            if self.nodes[top as usize].alive {
                out.push(top);
                continue;
            }
            stack.push(top);
            while let Some(t) = stack.pop() {
                let node = &self.nodes[t as usize];
                if node.alive {
                    out.push(t);
                } else {
                    stack.extend((node.first..node.first + u32::from(node.count)).rev());
                }
            }
        }
        out
    }

    /// The cut mesh as a flat list of triangles, in order (the cut mesh is kept to answer
    /// [`CutMesh::nearest_candidates`] in its numbers).
    pub(crate) fn finish(&mut self) -> Refined {
        let order = self.in_order();
        self.index_of = vec![NONE; self.nodes.len()];
        for (i, &t) in order.iter().enumerate() {
            self.index_of[t as usize] = i as u32;
        }
        Refined {
            triangles: order.iter().map(|&t| self.corners(t)).collect(),
            origin: order
                .iter()
                .map(|&t| self.nodes[t as usize].origin)
                .collect(),
            positions: self.positions.clone(),
            cut: self.cut.clone(),
        }
    }

    /// After [`CutMesh::finish`]: the smallest squared distance from `p` to a corner of a
    /// triangle, and the triangles (by their numbers in the flat list, increasing) whose boxes
    /// come no farther than it (squared); `None` for a point that is not finite or a mesh with
    /// no triangle.
    pub(crate) fn nearest_candidates(&mut self, p: DVec3) -> Option<(f64, Vec<u32>)> {
        let (bound, near) = self.candidates(p)?;
        let mut within: Vec<u32> = near
            .into_iter()
            .map(|t| self.index_of[t as usize])
            .collect();
        within.sort_unstable();
        Some((bound, within))
    }

    /// [`CutMesh::nearest_candidates`] at any time, the triangles by their own numbers (in no
    /// order): before any cut, the input triangles' numbers.
    pub(crate) fn candidates(&mut self, p: DVec3) -> Option<(f64, Vec<u32>)> {
        if !p.is_finite() || self.tops.is_empty() {
            return None;
        }
        let far =
            self.grid.lo + DVec3::from_array(self.grid.dims.map(|d| d as f64)) * self.grid.cell;
        let whole = (p - self.grid.lo).abs().max((far - p).abs()).length()
            + self.longest
            + 2.0 * self.moved;
        let corner = |positions: &[DVec3], tri: [u32; 3]| {
            tri.iter()
                .map(|&v| positions[v as usize].distance_squared(p))
                .fold(f64::INFINITY, f64::min)
        };
        // No corner is nearer than the nearest of any triangle's: the one nearest of all has a
        // box within that distance. Any corner's distance bounds it, and the answer does not
        // depend on which (the triangles within the bound are those whose boxes come no
        // farther than the nearest corner): those round the nearest cell listing any give one
        // at the cost of a few cells.
        let mut start = self.corner_bound(p);
        if !start.is_finite() {
            let mut reach = self.grid.cell;
            let first = loop {
                let found = self.near_any(DVec3::X, p, f64::INFINITY, p, reach);
                if !found.is_empty() || reach > whole {
                    break found;
                }
                reach *= 2.0;
            };
            start = first
                .iter()
                .map(|&t| corner(&self.positions, self.corners(t)))
                .fold(f64::INFINITY, f64::min);
        }
        if !start.is_finite() {
            // Too far for squares: every triangle is measured.
            return Some((start, self.in_order()));
        }
        let near = self.near_any(
            DVec3::X,
            p,
            f64::INFINITY,
            p,
            start.sqrt() * (1.0 + 1e-9) + self.tiny,
        );
        let bound = near
            .iter()
            .map(|&t| corner(&self.positions, self.corners(t)))
            .fold(f64::INFINITY, f64::min);
        let within = near
            .into_iter()
            .filter(|&t| {
                let c = self.corners(t).map(|v| self.positions[v as usize]);
                let (lo, hi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
                (lo - p).max(p - hi).max(DVec3::ZERO).length_squared() <= bound
            })
            .collect();
        Some((bound, within))
    }

    /// The smallest squared distance from `p` to a corner of the triangles alive below the
    /// input triangles listed in the nearest ring of cells round `p`'s that lists any, and
    /// below the big ones: at least the smallest of all (infinite when none is alive).
    fn corner_bound(&self, p: DVec3) -> f64 {
        let grid = &self.grid;
        let mut best = f64::INFINITY;
        let mut stack: Vec<u32> = Vec::new();
        let mut measure = |top: u32, best: &mut f64| {
            self.below(top, &mut stack, |t| {
                for v in self.nodes[t as usize].corners {
                    *best = best.min(self.positions[v as usize].distance_squared(p));
                }
            });
        };
        for &t in &grid.big {
            measure(t, &mut best);
        }
        let centre = grid.index(p);
        let rings = grid.dims.iter().copied().max().unwrap_or(1);
        for ring in 0..=rings {
            let lo = centre.map(|c| c.saturating_sub(ring));
            let hi = [0, 1, 2].map(|k| (centre[k] + ring).min(grid.dims[k] - 1));
            let mut found = false;
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    // Only the cells on the ring's shell: all of a row on its faces in z or y,
                    // else the row's two ends (those that are in the grid).
                    let face = z.abs_diff(centre[2]) == ring || y.abs_diff(centre[1]) == ring;
                    let ends = [centre[0].checked_sub(ring), Some(centre[0] + ring)];
                    let mut visit = |x: usize| {
                        for &t in grid.items(grid.cell([x, y, z])) {
                            found = true;
                            measure(t, &mut best);
                        }
                    };
                    if face {
                        (lo[0]..=hi[0]).for_each(&mut visit);
                    } else {
                        for x in ends.into_iter().flatten() {
                            if x < grid.dims[0] {
                                visit(x);
                            }
                        }
                    }
                }
            }
            if found {
                break;
            }
        }
        best
    }

    /// Calls `f` on every triangle alive below triangle `top` (its pieces, and what points
    /// split off it), `stack` being scratch.
    fn below(&self, top: u32, stack: &mut Vec<u32>, mut f: impl FnMut(u32)) {
        stack.push(top);
        while let Some(t) = stack.pop() {
            let Some(node) = self.nodes.get(t as usize) else {
                continue;
            };
            if node.alive {
                f(t);
            } else {
                stack.extend(node.first..node.first + u32::from(node.count));
            }
            let mut e = node.extra;
            while e != NONE {
                stack.push(e);
                e = self.nodes[e as usize].next;
            }
        }
    }

    /// Mean edge length (over triangle sides), 0 for an empty mesh.
    pub(crate) fn mean_edge(&self) -> f64 {
        let order = self.in_order();
        let mut sum = 0.0;
        for &t in &order {
            let t = self.corners(t);
            for i in 0..3 {
                sum +=
                    self.positions[t[i] as usize].distance(self.positions[t[(i + 1) % 3] as usize]);
            }
        }
        sum / (3 * order.len()).max(1) as f64
    }

    /// The triangles alive whose boxes (grown by how far vertices moved) meet the slab
    /// `|normal · (p − origin)| <= width` and the ball of `radius` around `centre`, in no
    /// order: the grid's cells along the plane within the ball, then down from their input
    /// triangles.
    fn near_any(
        &mut self,
        normal: DVec3,
        origin: DVec3,
        width: f64,
        centre: DVec3,
        radius: f64,
    ) -> Vec<u32> {
        // No part of a triangle lies farther than this outside the box of its corners as they
        // are, nor of those its pieces were made from.
        let grow = 2.0 * self.moved + self.tiny;
        let grid = &self.grid;
        // The centres of input triangles' boxes that can hold such a part lie this much
        // farther out.
        let w = width + 2.0 * grow + normal.abs().dot(grid.reach);
        let r = DVec3::splat(radius + 2.0 * grow) + grid.reach;
        let (a0, z0) = (grid.index(centre - r), grid.index(centre + r));
        let axis = if normal.x.abs() >= normal.y.abs() && normal.x.abs() >= normal.z.abs() {
            0
        } else if normal.y.abs() >= normal.z.abs() {
            1
        } else {
            2
        };
        let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
        let no = normal.dot(origin);
        let na = normal[axis];
        self.search = self.search.wrapping_add(1);
        if self.search == 0 {
            self.seen.fill(0);
            self.search = 1;
        }
        let mut stack = std::mem::take(&mut self.stack);
        stack.clear();
        stack.extend_from_slice(&grid.big);
        for &t in &grid.big {
            self.seen[t as usize] = self.search;
        }
        let span = |axis: usize, i: usize| {
            let x0 = grid.lo[axis] + i as f64 * grid.cell;
            let (p, q) = (normal[axis] * x0, normal[axis] * (x0 + grid.cell));
            (p.min(q), p.max(q))
        };
        // Every part of a triangle listed in a cell lies within the cell grown by `pad` (its
        // box's centre is in the cell; its pieces lie within its box as it was, but for
        // moves): a column of cells whose square, so grown, lies farther from the ball's
        // centre than its radius across the plane's main axis holds none in the ball, and
        // along that axis only the cells within the ball's chord there can. A cell a hundredth
        // wider all round, and the grid's outer cells reaching on without end (a coordinate
        // beyond the grid is clamped into them), keep this clear of rounding.
        let pad = grid.reach + DVec3::splat(2.0 * grow + 0.01 * grid.cell);
        let ball = radius + self.tiny;
        let gap = |axis: usize, i: usize| {
            let x0 = grid.lo[axis] + i as f64 * grid.cell;
            let lo = if i == 0 { f64::NEG_INFINITY } else { x0 };
            let hi = if i + 1 == grid.dims[axis] {
                f64::INFINITY
            } else {
                x0 + grid.cell
            };
            (lo - pad[axis] - centre[axis])
                .max(centre[axis] - (hi + pad[axis]))
                .max(0.0)
        };
        let mut at = [0usize; 3];
        for ib in a0[b]..=z0[b] {
            let sb = span(b, ib);
            let gb = gap(b, ib);
            at[b] = ib;
            for ic in a0[c]..=z0[c] {
                let across = gb * gb + gap(c, ic).powi(2);
                if across > ball * ball {
                    continue;
                }
                let chord = (ball * ball - across).sqrt() + pad[axis];
                let sc = span(c, ic);
                at[c] = ic;
                // na · x_a lies in [no − w − (most of the rest), no + w − (least of it)].
                let (p, q) = ((no - w - sb.1 - sc.1) / na, (no + w - sb.0 - sc.0) / na);
                let (x0, x1) = (p.min(q), p.max(q));
                let ka = grid
                    .along(axis, x0 - grow)
                    .max(a0[axis])
                    .max(grid.along(axis, centre[axis] - chord).saturating_sub(1));
                let kz = grid
                    .along(axis, x1 + grow)
                    .min(z0[axis])
                    .min(grid.along(axis, centre[axis] + chord) + 1);
                for ka in ka..=kz {
                    at[axis] = ka;
                    for &t in grid.items(grid.cell(at)) {
                        if self.seen[t as usize] != self.search {
                            self.seen[t as usize] = self.search;
                            stack.push(t);
                        }
                    }
                }
            }
        }
        let out = self.walk(&mut stack, grow, normal, origin, width, centre, radius);
        self.stack = stack;
        out
    }

    /// The triangles alive that [`CutMesh::near_any`] finds down from the triangles of `stack`
    /// (input triangles, each once; it is left empty): those whose boxes grown by `grow` meet
    /// the slab and the ball, below triangles that do.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        stack: &mut Vec<u32>,
        grow: f64,
        normal: DVec3,
        origin: DVec3,
        width: f64,
        centre: DVec3,
        radius: f64,
    ) -> Vec<u32> {
        // As many as the walk starts from: most are found.
        let mut out = Vec::with_capacity(stack.len());
        while let Some(t) = stack.pop() {
            let node = &self.nodes[t as usize];
            // What points split off lies in the triangle as it was before: not below it now.
            let mut e = node.extra;
            while e != NONE {
                stack.push(e);
                e = self.nodes[e as usize].next;
            }
            let c = node.corners.map(|v| self.positions[v as usize]);
            let (lo, hi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
            if !box_meets(lo, hi, grow, normal, origin, width, centre, radius) {
                continue;
            }
            if node.alive {
                out.push(t);
            } else {
                stack.extend(node.first..node.first + u32::from(node.count));
            }
        }
        out
    }

    /// [`CutMesh::near_any`] in order.
    fn near(
        &mut self,
        normal: DVec3,
        origin: DVec3,
        width: f64,
        centre: DVec3,
        radius: f64,
    ) -> Vec<u32> {
        let mut out = self.near_any(normal, origin, width, centre, radius);
        out.sort_unstable_by_key(|&t| self.nodes[t as usize].key);
        out
    }

    /// Cuts along the zero set of `d(p) = normal · (p − origin)` (`normal` of unit length),
    /// choosing pieces by `selection`.
    ///
    /// Only the triangles near the cut are looked at: those whose boxes come within a
    /// triangle's size of the plane and, for `Within`, of the ball (for `Path`, of a ball
    /// round `from` that is grown until the path found is shorter than its radius). Every
    /// piece of the zero set that could be chosen, and every corner of its triangles, is then
    /// seen as a pass over all triangles would see it, so the cut is the same. Only when
    /// nothing would be cut is the whole mesh looked at, for the warning's answers.
    pub(crate) fn cut_plane(
        &mut self,
        normal: DVec3,
        origin: DVec3,
        selection: &Selection,
    ) -> CutOutcome {
        // Triangles, and the moves of vertices onto planes, are no larger than this.
        let size = self.longest + 2.0 * self.moved;
        // Vertices snapped onto the plane lie within a twentieth of an edge of it.
        let width = 0.1 * size + self.tiny;
        match *selection {
            Selection::Within { centre, radius } => {
                let near = self.near(
                    normal,
                    origin,
                    width,
                    centre,
                    radius + size + 4.0 * self.tiny,
                );
                let zs = self.zero_set(normal, origin, selection, &near);
                let (chosen, _) = choose_within(&zs, &self.local, &self.positions, centre, radius);
                let cuts = chosen.iter().any(|&i| match zs.segments[i].kind {
                    SegKind::Triangle(_) => true,
                    SegKind::Edge => {
                        let [a, b] = zs.segments[i].nodes;
                        !self.cut.contains(&key(a, b))
                    }
                });
                if cuts {
                    let edges = self.apply(&zs, &chosen, normal, origin);
                    self.forget(&zs);
                    return CutOutcome {
                        edges,
                        ..CutOutcome::default()
                    };
                }
                self.forget(&zs);
            }
            Selection::Path { from, to } => {
                let start = self.positions[from as usize];
                let mut reach = 1.5 * start.distance(self.positions[to as usize]) + size;
                // From this radius on, the ball holds every triangle.
                let far = self.grid.lo
                    + DVec3::from_array(self.grid.dims.map(|d| d as f64)) * self.grid.cell;
                let whole = (start - self.grid.lo)
                    .abs()
                    .max((far - start).abs())
                    .length()
                    + size;
                while reach < whole {
                    let near =
                        self.near(normal, origin, width, start, reach + size + 4.0 * self.tiny);
                    let zs = self.zero_set(normal, origin, selection, &near);
                    let found = shortest_path(&zs, &self.local, &self.positions, from, to);
                    if let Some((path, length)) = found
                        && length + 4.0 * self.tiny < reach
                    {
                        let edges = self.apply(&zs, &path, normal, origin);
                        self.forget(&zs);
                        return CutOutcome {
                            edges,
                            pieces: Vec::new(),
                            reached: true,
                        };
                    }
                    self.forget(&zs);
                    reach *= 4.0;
                }
            }
        }
        let all = self.in_order();
        let zs = self.zero_set(normal, origin, selection, &all);
        let mut outcome = CutOutcome::default();
        let chosen = match *selection {
            Selection::Within { centre, radius } => {
                let (chosen, pieces) =
                    choose_within(&zs, &self.local, &self.positions, centre, radius);
                outcome.pieces = pieces;
                chosen
            }
            Selection::Path { from, to } => {
                let path = shortest_path(&zs, &self.local, &self.positions, from, to);
                outcome.reached = path.is_some();
                path.map(|p| p.0).unwrap_or_default()
            }
        };
        if !chosen.is_empty() {
            outcome.edges = self.apply(&zs, &chosen, normal, origin);
        }
        self.forget(&zs);
        outcome
    }

    /// The zero set of `d` on triangles `near` (in order): every corner's distance and side
    /// (vertices very near the plane snapped onto it), the crossings and the segments.
    fn zero_set(
        &mut self,
        normal: DVec3,
        origin: DVec3,
        selection: &Selection,
        near: &[u32],
    ) -> ZeroSet {
        let nv = self.positions.len();
        if self.local.len() < nv {
            self.local.resize(nv, NONE);
        }
        // A patch of triangles has about half as many vertices: room for all of them at once
        // (grown as they were met, these two were reallocated 200 times on Spot).
        let mut verts: Vec<u32> = Vec::with_capacity(near.len());
        let mut d: Vec<f64> = Vec::with_capacity(near.len());
        for &t in near {
            for v in self.nodes[t as usize].corners {
                if self.local[v as usize] == NONE {
                    self.local[v as usize] = verts.len() as u32;
                    verts.push(v);
                    d.push(normal.dot(self.positions[v as usize] - origin));
                }
            }
        }
        let local = &self.local;
        let at = |v: u32| local[v as usize] as usize;
        if let Selection::Path { from, to } = *selection {
            for v in [from, to] {
                if local[v as usize] != NONE {
                    d[at(v)] = 0.0;
                }
            }
        }
        // Snap vertices very near the zero set onto it (decided per vertex, so consistently).
        let mut snapped = vec![false; verts.len()];
        for &t in near {
            let tri = self.nodes[t as usize].corners;
            for i in 0..3 {
                let (u, v) = (at(tri[i]), at(tri[(i + 1) % 3]));
                if d[u] * d[v] < 0.0 {
                    let t = d[u] / (d[u] - d[v]);
                    if t < SNAP {
                        snapped[u] = true;
                    } else if t > 1.0 - SNAP {
                        snapped[v] = true;
                    }
                }
            }
        }
        for (dv, s) in d.iter_mut().zip(&snapped) {
            if *s {
                *dv = 0.0;
            }
        }
        // Each vertex's side of the zero set, once (every triangle asks of its corners).
        let signs: Vec<i8> = d
            .iter()
            .map(|&x| {
                if x > 0.0 {
                    1i8
                } else if x < 0.0 {
                    -1
                } else {
                    0
                }
            })
            .collect();
        let sign = |v: u32| signs[at(v)];

        let mut crossing: FastMap<u64, u32> = FastMap::default();
        let mut crossing_edge: Vec<(u32, u32)> = Vec::new();
        let mut segments: Vec<Segment> = Vec::new();
        // Triangles with two corners on the zero set (only they can have a side on it).
        let mut on_zero: Vec<u32> = Vec::new();
        for &t in near {
            let tri = self.nodes[t as usize].corners;
            let s = [sign(tri[0]), sign(tri[1]), sign(tri[2])];
            let plus = s[0] == 1 || s[1] == 1 || s[2] == 1;
            let minus = s[0] == -1 || s[1] == -1 || s[2] == -1;
            self.nodes[t as usize].label = if plus { 1 } else { -1 };
            if u8::from(s[0] == 0) + u8::from(s[1] == 0) + u8::from(s[2] == 0) >= 2 {
                on_zero.push(t);
            }
            if !(plus && minus) {
                continue;
            }
            let mut nodes = [0u32; 2];
            let mut count = 0;
            for i in 0..3 {
                let (u, v) = (tri[i], tri[(i + 1) % 3]);
                let node = if s[i] == 0 {
                    u
                } else if s[i] * s[(i + 1) % 3] < 0 {
                    *crossing.entry(key(u, v)).or_insert_with(|| {
                        crossing_edge.push((u, v));
                        (nv + crossing_edge.len() - 1) as u32
                    })
                } else {
                    continue;
                };
                if count < 2 {
                    nodes[count] = node;
                }
                count += 1;
            }
            if count == 2 {
                segments.push(Segment {
                    nodes,
                    kind: SegKind::Triangle(t),
                });
            }
        }
        // Existing edges on the zero set that separate the two sides. Both triangles of such
        // an edge have two corners on the zero set: only those are looked at, and the edge
        // map is of their sides only.
        let edges = EdgeMap::of_some(on_zero.iter().map(|&t| (t, self.nodes[t as usize].corners)));
        for &t in &on_zero {
            let tri = self.nodes[t as usize].corners;
            for i in 0..3 {
                let (u, v) = (tri[i], tri[(i + 1) % 3]);
                if u < v
                    && sign(u) == 0
                    && sign(v) == 0
                    && let Some([t1, t2]) = edges.faces(u, v).pair()
                    && self.nodes[t1 as usize].label != self.nodes[t2 as usize].label
                {
                    segments.push(Segment {
                        nodes: [u, v],
                        kind: SegKind::Edge,
                    });
                }
            }
        }
        let crossing_pos: Vec<DVec3> = crossing_edge
            .iter()
            .map(|&(u, v)| {
                let (du, dv) = (d[at(u)], d[at(v)]);
                self.positions[u as usize].lerp(self.positions[v as usize], du / (du - dv))
            })
            .collect();
        ZeroSet {
            nv,
            verts,
            snapped,
            signs,
            crossing,
            crossing_edge,
            crossing_pos,
            segments,
        }
    }

    /// Clears the vertex numbering of a zero set.
    fn forget(&mut self, zs: &ZeroSet) {
        for &v in &zs.verts {
            self.local[v as usize] = NONE;
        }
    }

    /// Cuts the `chosen` segments of `zs` into the mesh; the number of edges newly cut.
    fn apply(&mut self, zs: &ZeroSet, chosen: &[usize], normal: DVec3, origin: DVec3) -> usize {
        let nv = zs.nv;
        let at = |local: &[u32], v: u32| local[v as usize] as usize;
        // Move snapped vertices on the chosen pieces exactly onto the plane.
        let mut moved = 0.0f64;
        for &i in chosen {
            for &n in &zs.segments[i].nodes {
                let v = n as usize;
                if v < nv && zs.snapped[at(&self.local, n)] && !self.pinned[v] {
                    let off = normal.dot(self.positions[v] - origin);
                    self.positions[v] -= off * normal;
                    moved = moved.max(off.abs());
                }
            }
        }
        self.moved += moved;
        // Create the crossing vertices.
        let mut vertex_of: FastMap<u32, u32> = FastMap::default();
        let mut split: Vec<u32> = Vec::new();
        for &i in chosen {
            let s = &zs.segments[i];
            for &n in &s.nodes {
                if n as usize >= nv && !vertex_of.contains_key(&n) {
                    let p = zs.crossing_pos[n as usize - nv];
                    vertex_of.insert(n, self.positions.len() as u32);
                    self.positions.push(p);
                    self.pinned.push(true);
                }
            }
            if let SegKind::Triangle(t) = s.kind {
                split.push(t);
            }
        }
        let vid = |n: u32| -> u32 { if (n as usize) < nv { n } else { vertex_of[&n] } };
        // Split edges that were already cut keep being cut on both halves.
        for (&n, &w) in &vertex_of {
            let (u, v) = zs.crossing_edge[n as usize - nv];
            if self.cut.remove(&key(u, v)) {
                self.cut.insert(key(u, w));
                self.cut.insert(key(w, v));
            }
        }
        split.sort_unstable();
        split.dedup();
        if split
            .iter()
            .any(|&t| self.nodes[t as usize].depth >= MAX_DEPTH)
        {
            self.renumber();
        }
        for &t in &split {
            let parent = self.nodes[t as usize].clone();
            let tri = parent.corners;
            let s = tri.map(|v| zs.signs[at(&self.local, v)]);
            let cross = |u: u32, v: u32| vertex_of[&zs.crossing[&key(u, v)]];
            let mut pieces: Vec<[u32; 3]> = Vec::with_capacity(3);
            let mut push = |a: u32, b: u32, c: u32| {
                if a != b && b != c && c != a {
                    pieces.push([a, b, c]);
                }
            };
            if let Some(z) = (0..3).find(|&i| s[i] == 0) {
                // Through corner z and the opposite edge.
                let (a, b, c) = (tri[z], tri[(z + 1) % 3], tri[(z + 2) % 3]);
                let p = cross(b, c);
                push(a, b, p);
                push(a, p, c);
            } else {
                // The lone corner is the one whose sign differs from both others.
                let z = (0..3)
                    .find(|&i| s[i] != s[(i + 1) % 3] && s[i] != s[(i + 2) % 3])
                    .unwrap_or(0);
                let (a, b, c) = (tri[z], tri[(z + 1) % 3], tri[(z + 2) % 3]);
                let (p, q) = (cross(a, b), cross(c, a));
                push(a, p, q);
                push(p, b, c);
                push(p, c, q);
            }
            let first = self.nodes.len() as u32;
            for (k, corners) in pieces.iter().enumerate() {
                let key = parent.key | ((k as u128) << (62 - 2 * u32::from(parent.depth)));
                self.add(*corners, parent.origin, key, parent.depth + 1);
            }
            let node = &mut self.nodes[t as usize];
            node.alive = false;
            node.first = first;
            node.count = pieces.len() as u8;
        }
        let mut edges = 0;
        for &i in chosen {
            let [a, b] = zs.segments[i].nodes.map(vid);
            if a != b && self.cut.insert(key(a, b)) {
                edges += 1;
            }
            self.pinned[a as usize] = true;
            self.pinned[b as usize] = true;
        }
        edges
    }

    /// Makes a triangle; its number.
    fn add(&mut self, corners: [u32; 3], origin: u32, key: u128, depth: u8) -> u32 {
        self.nodes.push(Node {
            corners,
            origin,
            alive: true,
            key,
            depth,
            first: NONE,
            count: 0,
            extra: NONE,
            next: NONE,
            label: 0,
        });
        (self.nodes.len() - 1) as u32
    }

    /// Makes a triangle at the end of the order, split off triangle `from` by a point.
    fn add_last(&mut self, corners: [u32; 3], from: u32) {
        let rank = u128::from(self.next_rank);
        self.next_rank += 1;
        let origin = self.nodes[from as usize].origin;
        let t = self.add(corners, origin, rank << 64, 0);
        self.tops.push(t);
        let extra = self.nodes[from as usize].extra;
        self.nodes[t as usize].next = extra;
        self.nodes[from as usize].extra = t;
    }

    /// Numbers every triangle afresh, in order, as a top-level one would be (when pieces of
    /// pieces are too deep for their keys).
    fn renumber(&mut self) {
        for (i, t) in self.in_order().into_iter().enumerate() {
            let node = &mut self.nodes[t as usize];
            node.key = (i as u128) << 64;
            node.depth = 0;
            self.next_rank = i as u64 + 1;
        }
    }

    /// Inserts a vertex at the point of current triangle `t` with barycentrics `bary`: an
    /// existing corner when close to one, a split edge when close to an edge, else the
    /// triangle split in three. Returns the vertex.
    pub(crate) fn insert_point(&mut self, t: u32, bary: [f64; 3]) -> u32 {
        let tri = self.corners(t);
        if let Some(i) = (0..3).find(|&i| bary[i] > 1.0 - SNAP) {
            self.pinned[tri[i] as usize] = true;
            return tri[i];
        }
        let p = tri.iter().zip(bary).fold(DVec3::ZERO, |acc, (&v, w)| {
            acc + self.positions[v as usize] * w
        });
        let w = self.positions.len() as u32;
        self.positions.push(p);
        self.pinned.push(true);
        if let Some(i) = (0..3).find(|&i| bary[i] < SNAP / 2.0) {
            // On the edge opposite corner i: split it in every triangle that has it.
            let (u, v) = (tri[(i + 1) % 3], tri[(i + 2) % 3]);
            let (pu, pv) = (self.positions[u as usize], self.positions[v as usize]);
            let along = crate::geom::segment_param(p, pu, pv);
            let q = pu.lerp(pv, along);
            self.positions[w as usize] = q;
            // Every triangle with the edge holds the point: those near it are looked at.
            let reach = 4.0 * self.tiny;
            let faces: Vec<u32> = self
                .near(DVec3::X, q, f64::INFINITY, q, reach)
                .into_iter()
                .filter(|&f| {
                    let t = self.corners(f);
                    t.contains(&u) && t.contains(&v)
                })
                .collect();
            for f in faces {
                let ft = self.corners(f);
                let Some(j) = (0..3).find(|&j| key(ft[j], ft[(j + 1) % 3]) == key(u, v)) else {
                    continue;
                };
                let (a, b, c) = (ft[j], ft[(j + 1) % 3], ft[(j + 2) % 3]);
                self.nodes[f as usize].corners = [a, w, c];
                self.add_last([w, b, c], f);
            }
            if self.cut.remove(&key(u, v)) {
                self.cut.insert(key(u, w));
                self.cut.insert(key(w, v));
            }
        } else {
            let [a, b, c] = tri;
            self.nodes[t as usize].corners = [a, b, w];
            self.add_last([b, c, w], t);
            self.add_last([c, a, w], t);
        }
        w
    }

    /// The current triangle cut from input triangle `source` nearest to `p`, with the
    /// barycentrics of the nearest point.
    pub(crate) fn locate(&self, source: u32, p: DVec3) -> Option<(u32, [f64; 3])> {
        // Every triangle cut from it lies below it.
        let mut from: Vec<u32> = Vec::new();
        self.below(source, &mut Vec::new(), |t| from.push(t));
        from.sort_unstable_by_key(|&t| self.nodes[t as usize].key);
        let mut best: Option<(f64, u32, [f64; 3])> = None;
        for t in from {
            let tri = self.corners(t).map(|v| self.positions[v as usize]);
            let (q, bary) = closest_on_triangle(p, &tri);
            let dist = q.distance(p);
            if best.is_none_or(|b| dist < b.0) {
                best = Some((dist, t, bary));
            }
        }
        best.map(|(_, t, b)| (t, b))
    }
}

/// The pieces of the zero set (in order of their first segment) as (nearest, farthest)
/// distance of their nodes to `centre`, and the segments of those lying wholly within
/// `radius` of it.
fn choose_within(
    zs: &ZeroSet,
    local: &[u32],
    positions: &[DVec3],
    centre: DVec3,
    radius: f64,
) -> (Vec<usize>, Vec<(f64, f64)>) {
    let mut uf = UnionFind::new(zs.verts.len() + zs.crossing_edge.len());
    let compact = |n: u32| zs.compact(local, n);
    for s in &zs.segments {
        uf.union(compact(s.nodes[0]), compact(s.nodes[1]));
    }
    // Per piece (root): its number and nearest and farthest node distance.
    let mut piece: FastMap<u32, usize> = FastMap::default();
    let mut pieces: Vec<(f64, f64)> = Vec::new();
    // Per segment, its piece.
    let mut of: Vec<usize> = Vec::with_capacity(zs.segments.len());
    for s in &zs.segments {
        let r = uf.find(compact(s.nodes[0]));
        let k = *piece.entry(r).or_insert_with(|| {
            pieces.push((f64::INFINITY, 0.0));
            pieces.len() - 1
        });
        for &n in &s.nodes {
            let dist = zs.node_pos(positions, n).distance(centre);
            let e = &mut pieces[k];
            e.0 = e.0.min(dist);
            e.1 = e.1.max(dist);
        }
        of.push(k);
    }
    let chosen = (0..zs.segments.len())
        .filter(|&i| pieces[of[i]].1 <= radius)
        .collect();
    (chosen, pieces)
}
/// Dijkstra along the graph of `zs`'s segments (nodes numbered through `local`, see
/// [`ZeroSet::compact`]); the segments of the path from vertex `from` to vertex `to`, and its
/// length. Each node's neighbours are taken in the order of the segments, and of two nodes
/// as far the lower-numbered first.
fn shortest_path(
    zs: &ZeroSet,
    local: &[u32],
    positions: &[DVec3],
    from: u32,
    to: u32,
) -> Option<(Vec<usize>, f64)> {
    // A vertex on no triangle looked at is on no segment: nothing reaches it, nor leaves it.
    if [from, to].iter().any(|&v| local[v as usize] == NONE) {
        return None;
    }
    let nodes = zs.verts.len() + zs.crossing_edge.len();
    let index = |n: u32| zs.compact(local, n) as usize;
    // The neighbours (node, segment) of node `k` are `adj[start[k]..start[k + 1]]`.
    let mut start = vec![0u32; nodes + 1];
    for s in &zs.segments {
        for &n in &s.nodes {
            start[index(n) + 1] += 1;
        }
    }
    for k in 0..nodes {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut adj = vec![(0u32, 0usize); 2 * zs.segments.len()];
    for (i, s) in zs.segments.iter().enumerate() {
        for (n, m) in [(s.nodes[0], s.nodes[1]), (s.nodes[1], s.nodes[0])] {
            let slot = &mut fill[index(n)];
            adj[*slot as usize] = (m, i);
            *slot += 1;
        }
    }
    #[derive(PartialEq)]
    struct Item(f64, u32);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
        }
    }
    // Per node, its distance (NaN: not reached) and the node and segment it was reached by.
    let mut dist = vec![f64::NAN; nodes];
    let mut prev: Vec<Option<(u32, usize)>> = vec![None; nodes];
    let mut heap = BinaryHeap::new();
    dist[index(from)] = 0.0;
    heap.push(Item(0.0, from));
    while let Some(Item(dn, n)) = heap.pop() {
        if n == to {
            break;
        }
        let k = index(n);
        if dn > dist[k] {
            continue;
        }
        let pn = zs.node_pos(positions, n);
        for &(m, seg) in &adj[start[k] as usize..start[k + 1] as usize] {
            let dm = dn + pn.distance(zs.node_pos(positions, m));
            let km = index(m);
            if dist[km].is_nan() || dm < dist[km] {
                dist[km] = dm;
                prev[km] = Some((n, seg));
                heap.push(Item(dm, m));
            }
        }
    }
    if from == to || prev[index(to)].is_none() {
        return None;
    }
    let mut path = Vec::new();
    let mut n = to;
    while n != from {
        let (p, seg) = prev[index(n)]?;
        path.push(seg);
        n = p;
    }
    path.reverse();
    Some((path, dist[index(to)]))
}

/// Union-find with path halving.
pub(crate) struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    pub(crate) fn new(n: usize) -> UnionFind {
        UnionFind {
            parent: (0..n as u32).collect(),
        }
    }

    pub(crate) fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let g = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = g;
            x = g;
        }
        x
    }

    pub(crate) fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            // The smaller root wins, so results do not depend on the order of unions.
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.parent[hi as usize] = lo;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A torus round the z axis (radii 1 and 0.4), `n` × `m` quads in two triangles each.
    fn torus(n: usize, m: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let mut positions = Vec::new();
        for i in 0..n {
            let u = i as f64 / n as f64 * std::f64::consts::TAU;
            for j in 0..m {
                let v = j as f64 / m as f64 * std::f64::consts::TAU;
                let r = 1.0 + 0.4 * v.cos();
                positions.push(DVec3::new(r * u.cos(), r * u.sin(), 0.4 * v.sin()));
            }
        }
        let at = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
        let mut triangles = Vec::new();
        for i in 0..n {
            for j in 0..m {
                triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        (positions, triangles)
    }

    /// A torus with a few plane cuts and a line's points in it: triangles split, points
    /// inserted, vertices moved onto planes.
    fn cut_torus() -> (CutMesh, usize) {
        let (positions, triangles) = torus(40, 16);
        let inputs = triangles.len();
        let mut cm = CutMesh::new(positions, triangles);
        for (v, normal) in [
            (3, DVec3::new(1.0, 0.2, 0.1)),
            (170, DVec3::new(0.1, 1.0, 0.3)),
            (333, DVec3::new(-1.0, 1.0, 0.0)),
            (500, DVec3::new(0.3, -1.0, 0.5)),
        ] {
            // Just off a vertex, so that it is moved onto the plane.
            let normal = normal.normalize();
            let origin = cm.positions[v] - 0.002 * normal;
            cm.cut_plane(
                normal,
                origin,
                &Selection::Within {
                    centre: origin,
                    radius: 1.2,
                },
            );
        }
        for t in [5u32, 77, 301, 640] {
            let t = cm.in_order()[t as usize];
            cm.insert_point(t, [0.3, 0.3, 0.4]);
        }
        assert!(cm.moved > 0.0 && cm.nodes.len() > inputs);
        (cm, inputs)
    }

    fn random(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn the_grid_finds_what_a_walk_from_every_input_triangle_finds() {
        let (mut cm, inputs) = cut_torus();
        let mut next = random(7);
        for k in 0..400 {
            let mut point = || DVec3::new(next(), next(), next()) * 3.0 - 1.5;
            let normal = point().normalize();
            let (origin, centre) = (point(), point());
            let width = if k % 3 == 0 {
                f64::INFINITY
            } else {
                0.3 * next()
            };
            let radius = 2.0 * next() * next();
            let mut got = cm.near_any(normal, origin, width, centre, radius);
            let grow = 2.0 * cm.moved + cm.tiny;
            let mut all = (0..inputs as u32).collect();
            let mut want = cm.walk(&mut all, grow, normal, origin, width, centre, radius);
            got.sort_unstable();
            want.sort_unstable();
            assert_eq!(got, want, "query {k}");
        }
    }

    /// Dijkstra as it was, with hash maps by node number: what [`shortest_path`] must equal.
    fn shortest_path_by_maps(
        segments: &[Segment],
        from: u32,
        to: u32,
        node_pos: &dyn Fn(u32) -> DVec3,
    ) -> Option<(Vec<usize>, f64)> {
        let mut adj: FastMap<u32, Vec<(u32, usize)>> = FastMap::default();
        for (i, s) in segments.iter().enumerate() {
            adj.entry(s.nodes[0]).or_default().push((s.nodes[1], i));
            adj.entry(s.nodes[1]).or_default().push((s.nodes[0], i));
        }
        // Nearest first, then the lower node.
        let mut heap: BinaryHeap<(std::cmp::Reverse<u64>, std::cmp::Reverse<u32>)> =
            BinaryHeap::new();
        let mut dist: FastMap<u32, f64> = FastMap::default();
        let mut prev: FastMap<u32, (u32, usize)> = FastMap::default();
        dist.insert(from, 0.0);
        let order = |d: f64| std::cmp::Reverse(d.to_bits());
        heap.push((order(0.0), std::cmp::Reverse(from)));
        while let Some((d, std::cmp::Reverse(n))) = heap.pop() {
            let dn = f64::from_bits(d.0);
            if n == to {
                break;
            }
            if dn > dist[&n] {
                continue;
            }
            let pn = node_pos(n);
            for &(m, seg) in adj.get(&n).map_or(&[][..], |v| v.as_slice()) {
                let dm = dn + pn.distance(node_pos(m));
                if dist.get(&m).is_none_or(|&old| dm < old) {
                    dist.insert(m, dm);
                    prev.insert(m, (n, seg));
                    heap.push((order(dm), std::cmp::Reverse(m)));
                }
            }
        }
        if from == to || !prev.contains_key(&to) {
            return None;
        }
        let mut path = Vec::new();
        let mut n = to;
        while n != from {
            let (p, seg) = prev[&n];
            path.push(seg);
            n = p;
        }
        path.reverse();
        Some((path, dist[&to]))
    }

    #[test]
    fn the_shortest_path_is_the_one_found_by_hash_maps() {
        let (mut cm, _) = cut_torus();
        let mut next = random(5);
        let mut found = 0;
        for k in 0..200 {
            let mut point = || DVec3::new(next(), next(), next()) * 3.0 - 1.5;
            let (normal, origin) = (point().normalize(), point());
            let near = cm.near(normal, origin, 0.2, origin, 4.0);
            let zs = cm.zero_set(
                normal,
                origin,
                &Selection::Within {
                    centre: origin,
                    radius: 4.0,
                },
                &near,
            );
            let ends: Vec<u32> = zs
                .segments
                .iter()
                .flat_map(|s| s.nodes)
                .filter(|&n| (n as usize) < zs.nv)
                .collect();
            if let (Some(&from), Some(&to)) = (ends.first(), ends.get(k % ends.len().max(1))) {
                let got = shortest_path(&zs, &cm.local, &cm.positions, from, to);
                let want = shortest_path_by_maps(&zs.segments, from, to, &|n| {
                    zs.node_pos(&cm.positions, n)
                });
                assert_eq!(got, want, "plane {k}");
                found += usize::from(got.is_some());
            }
            cm.forget(&zs);
        }
        assert!(found > 0);
    }

    #[test]
    fn the_candidates_are_the_triangles_within_the_nearest_corner() {
        let (mut cm, _) = cut_torus();
        let alive = cm.in_order();
        let mut next = random(11);
        for k in 0..300 {
            // Near the surface, inside the tube, in the hole, far outside.
            let scale = [0.5, 1.5, 3.0, 40.0][k % 4];
            let p = DVec3::new(next(), next(), next()) * 2.0 * scale - scale;
            let corners = |t: u32| cm.corners(t).map(|v| cm.positions[v as usize]);
            let nearest = alive
                .iter()
                .flat_map(|&t| corners(t))
                .map(|q| q.distance_squared(p))
                .fold(f64::INFINITY, f64::min);
            let mut want: Vec<u32> = alive
                .iter()
                .copied()
                .filter(|&t| {
                    let c = corners(t);
                    let (lo, hi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
                    (lo - p).max(p - hi).max(DVec3::ZERO).length_squared() <= nearest
                })
                .collect();
            assert!(cm.corner_bound(p) >= nearest);
            let (bound, mut got) = cm.candidates(p).unwrap();
            got.sort_unstable();
            want.sort_unstable();
            assert_eq!((bound, got), (nearest, want), "point {k}");
        }
    }
}
