//! Exact cuts: a working copy of the mesh that is refined as seams are cut into it.
//!
//! Every cut is the zero set of a linear function `d(p) = n · (p − o)` (a plane) restricted to
//! some of its connected pieces (a plane cut within a radius) or to a path between two
//! vertices (one segment of a drawn line). Triangles the chosen zero set crosses are split on
//! it, so the cut runs exactly along the curve: new vertices on edges, new edges on the curve.
//! Cut edges are remembered; patches are what is left connected across uncut edges.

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

    /// The map of the sides of some triangles only (`subset`, in increasing order; every
    /// triangle on an edge asked about must be among them): the same answers as the whole
    /// map for those edges, built in time for the subset.
    pub(crate) fn of_some(triangles: &[[u32; 3]], subset: &[u32]) -> EdgeMap {
        let mut pairs: Vec<(u64, u32)> = subset
            .iter()
            .flat_map(|&t| {
                let tri = triangles[t as usize];
                (0..3).map(move |i| (key(tri[i], tri[(i + 1) % 3]), t))
            })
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

/// The mesh being cut.
#[derive(Clone, Debug)]
pub(crate) struct CutMesh {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    /// For every triangle, the input mesh triangle it was cut from.
    pub origin: Vec<u32>,
    /// Undirected edges (see [`key`]) that are cut.
    pub cut: FastSet<u64>,
    /// Vertices that must not move: on a cut already, or an inserted line point.
    pub pinned: Vec<bool>,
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

impl CutMesh {
    pub(crate) fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> CutMesh {
        let n = positions.len();
        CutMesh {
            origin: (0..triangles.len() as u32).collect(),
            positions,
            triangles,
            cut: FastSet::default(),
            pinned: vec![false; n],
        }
    }

    /// Mean edge length (over triangle sides), 0 for an empty mesh.
    pub(crate) fn mean_edge(&self) -> f64 {
        let mut sum = 0.0;
        for t in &self.triangles {
            for i in 0..3 {
                sum +=
                    self.positions[t[i] as usize].distance(self.positions[t[(i + 1) % 3] as usize]);
            }
        }
        sum / (3 * self.triangles.len()).max(1) as f64
    }

    /// Cuts along the zero set of `d(p) = normal · (p − origin)` (`normal` of unit length),
    /// choosing pieces by `selection`.
    pub(crate) fn cut_plane(
        &mut self,
        normal: DVec3,
        origin: DVec3,
        selection: &Selection,
    ) -> CutOutcome {
        let nv = self.positions.len();
        let mut d: Vec<f64> = self
            .positions
            .iter()
            .map(|p| normal.dot(*p - origin))
            .collect();
        if let Selection::Path { from, to } = *selection {
            d[from as usize] = 0.0;
            d[to as usize] = 0.0;
        }
        // Snap vertices very near the zero set onto it (decided per vertex, so consistently).
        let mut snapped = vec![false; nv];
        for tri in &self.triangles {
            for i in 0..3 {
                let (u, v) = (tri[i] as usize, tri[(i + 1) % 3] as usize);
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
        let sign = |v: u32| signs[v as usize];

        // The zero set as a graph: vertex nodes (ids < nv) and edge-crossing nodes (nv + k).
        let mut crossing: FastMap<u64, u32> = FastMap::default();
        let mut crossing_edge: Vec<(u32, u32)> = Vec::new();
        let mut segments: Vec<Segment> = Vec::new();
        let mut node_of_crossing = |u: u32, v: u32, crossing_edge: &mut Vec<(u32, u32)>| {
            *crossing.entry(key(u, v)).or_insert_with(|| {
                crossing_edge.push((u, v));
                (nv + crossing_edge.len() - 1) as u32
            })
        };
        let mut label = vec![0i8; self.triangles.len()];
        // Triangles with two corners on the zero set (only they can have a side on it).
        let mut on_zero: Vec<u32> = Vec::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            let s = [sign(tri[0]), sign(tri[1]), sign(tri[2])];
            let plus = s[0] == 1 || s[1] == 1 || s[2] == 1;
            let minus = s[0] == -1 || s[1] == -1 || s[2] == -1;
            label[t] = if plus { 1 } else { -1 };
            if u8::from(s[0] == 0) + u8::from(s[1] == 0) + u8::from(s[2] == 0) >= 2 {
                on_zero.push(t as u32);
            }
            if !(plus && minus) {
                continue;
            }
            let mut nodes = Vec::with_capacity(2);
            for i in 0..3 {
                let (u, v) = (tri[i], tri[(i + 1) % 3]);
                if s[i] == 0 {
                    nodes.push(u);
                } else if s[i] * s[(i + 1) % 3] < 0 {
                    nodes.push(node_of_crossing(u, v, &mut crossing_edge));
                }
            }
            if let [a, b] = nodes[..] {
                segments.push(Segment {
                    nodes: [a, b],
                    kind: SegKind::Triangle(t as u32),
                });
            }
        }
        // Existing edges on the zero set that separate the two sides. Both triangles of such
        // an edge have two corners on the zero set: only those are looked at, and the edge
        // map is of their sides only (a map of the whole mesh was the costliest step of a cut).
        let edges = EdgeMap::of_some(&self.triangles, &on_zero);
        for &t in &on_zero {
            let tri = self.triangles[t as usize];
            for i in 0..3 {
                let (u, v) = (tri[i], tri[(i + 1) % 3]);
                if u < v
                    && sign(u) == 0
                    && sign(v) == 0
                    && let Some([t1, t2]) = edges.faces(u, v).pair()
                    && label[t1 as usize] != label[t2 as usize]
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
                let (du, dv) = (d[u as usize], d[v as usize]);
                self.positions[u as usize].lerp(self.positions[v as usize], du / (du - dv))
            })
            .collect();
        let positions = &self.positions;
        let node_pos = |n: u32| -> DVec3 {
            if (n as usize) < nv {
                positions[n as usize]
            } else {
                crossing_pos[n as usize - nv]
            }
        };

        let mut outcome = CutOutcome::default();
        let chosen: Vec<usize> = match *selection {
            Selection::Within { centre, radius } => {
                let nn = nv + crossing_edge.len();
                let mut uf = UnionFind::new(nn);
                for s in &segments {
                    uf.union(s.nodes[0], s.nodes[1]);
                }
                // Per piece (root): nearest and farthest node distance.
                let mut piece: FastMap<u32, (f64, f64)> = FastMap::default();
                let mut order: Vec<u32> = Vec::new();
                for s in &segments {
                    for &n in &s.nodes {
                        let r = uf.find(n);
                        let dist = node_pos(n).distance(centre);
                        let e = piece.entry(r).or_insert_with(|| {
                            order.push(r);
                            (f64::INFINITY, 0.0)
                        });
                        e.0 = e.0.min(dist);
                        e.1 = e.1.max(dist);
                    }
                }
                outcome.pieces = order.iter().map(|r| piece[r]).collect();
                (0..segments.len())
                    .filter(|&i| piece[&uf.find(segments[i].nodes[0])].1 <= radius)
                    .collect()
            }
            Selection::Path { from, to } => {
                let path = shortest_path(&segments, from, to, &node_pos);
                outcome.reached = path.is_some();
                path.unwrap_or_default()
            }
        };
        if chosen.is_empty() {
            return outcome;
        }

        // Move snapped vertices on the chosen pieces exactly onto the plane.
        for &i in &chosen {
            for &n in &segments[i].nodes {
                let v = n as usize;
                if v < nv && snapped[v] && !self.pinned[v] {
                    let off = normal.dot(self.positions[v] - origin);
                    self.positions[v] -= off * normal;
                }
            }
        }
        // Create the crossing vertices.
        let mut vertex_of: FastMap<u32, u32> = FastMap::default();
        // The crossed triangles to split, in increasing order.
        let mut split: Vec<u32> = Vec::new();
        for &i in &chosen {
            let s = &segments[i];
            for &n in &s.nodes {
                if n as usize >= nv && !vertex_of.contains_key(&n) {
                    let p = crossing_pos[n as usize - nv];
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
            let (u, v) = crossing_edge[n as usize - nv];
            if self.cut.remove(&key(u, v)) {
                self.cut.insert(key(u, w));
                self.cut.insert(key(w, v));
            }
        }
        // Split the crossed triangles (the others are copied over in runs).
        split.sort_unstable();
        split.dedup();
        let old_tris = std::mem::take(&mut self.triangles);
        let old_origin = std::mem::take(&mut self.origin);
        self.triangles.reserve(old_tris.len() + 2 * split.len());
        self.origin.reserve(old_origin.len() + 2 * split.len());
        let mut copied = 0;
        for &t in &split {
            let t = t as usize;
            self.triangles.extend_from_slice(&old_tris[copied..t]);
            self.origin.extend_from_slice(&old_origin[copied..t]);
            copied = t + 1;
            let tri = &old_tris[t];
            let s = tri.map(sign);
            let o = old_origin[t];
            let mut push = |tris: &mut Vec<[u32; 3]>, a: u32, b: u32, c: u32| {
                if a != b && b != c && c != a {
                    tris.push([a, b, c]);
                    self.origin.push(o);
                }
            };
            let cross = |u: u32, v: u32| vertex_of[&crossing[&key(u, v)]];
            if let Some(z) = (0..3).find(|&i| s[i] == 0) {
                // Through corner z and the opposite edge.
                let (a, b, c) = (tri[z], tri[(z + 1) % 3], tri[(z + 2) % 3]);
                let p = cross(b, c);
                push(&mut self.triangles, a, b, p);
                push(&mut self.triangles, a, p, c);
            } else {
                // The lone corner is the one whose sign differs from both others.
                let z = (0..3)
                    .find(|&i| s[i] != s[(i + 1) % 3] && s[i] != s[(i + 2) % 3])
                    .unwrap_or(0);
                let (a, b, c) = (tri[z], tri[(z + 1) % 3], tri[(z + 2) % 3]);
                let (p, q) = (cross(a, b), cross(c, a));
                push(&mut self.triangles, a, p, q);
                push(&mut self.triangles, p, b, c);
                push(&mut self.triangles, p, c, q);
            }
        }
        self.triangles.extend_from_slice(&old_tris[copied..]);
        self.origin.extend_from_slice(&old_origin[copied..]);
        for &i in &chosen {
            let [a, b] = segments[i].nodes.map(vid);
            if a != b && self.cut.insert(key(a, b)) {
                outcome.edges += 1;
            }
            self.pinned[a as usize] = true;
            self.pinned[b as usize] = true;
        }
        outcome
    }

    /// Inserts a vertex at the point of current triangle `t` with barycentrics `bary`: an
    /// existing corner when close to one, a split edge when close to an edge, else the
    /// triangle split in three. Returns the vertex.
    pub(crate) fn insert_point(&mut self, t: usize, bary: [f64; 3]) -> u32 {
        let tri = self.triangles[t];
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
            self.positions[w as usize] = pu.lerp(pv, along);
            let faces: Vec<u32> = (0..self.triangles.len() as u32)
                .filter(|&f| {
                    let t = self.triangles[f as usize];
                    t.contains(&u) && t.contains(&v)
                })
                .collect();
            for f in faces {
                let f = f as usize;
                let ft = self.triangles[f];
                let Some(j) = (0..3).find(|&j| key(ft[j], ft[(j + 1) % 3]) == key(u, v)) else {
                    continue;
                };
                let (a, b, c) = (ft[j], ft[(j + 1) % 3], ft[(j + 2) % 3]);
                self.triangles[f] = [a, w, c];
                self.triangles.push([w, b, c]);
                self.origin.push(self.origin[f]);
            }
            if self.cut.remove(&key(u, v)) {
                self.cut.insert(key(u, w));
                self.cut.insert(key(w, v));
            }
        } else {
            let [a, b, c] = tri;
            self.triangles[t] = [a, b, w];
            self.triangles.push([b, c, w]);
            self.triangles.push([c, a, w]);
            let o = self.origin[t];
            self.origin.push(o);
            self.origin.push(o);
        }
        w
    }

    /// The current triangle cut from input triangle `source` nearest to `p`, with the
    /// barycentrics of the nearest point.
    pub(crate) fn locate(&self, source: u32, p: DVec3) -> Option<(usize, [f64; 3])> {
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        for (t, &o) in self.origin.iter().enumerate() {
            if o != source {
                continue;
            }
            let tri = self.triangles[t].map(|v| self.positions[v as usize]);
            let (q, bary) = closest_on_triangle(p, &tri);
            let dist = q.distance(p);
            if best.is_none_or(|b| dist < b.0) {
                best = Some((dist, t, bary));
            }
        }
        best.map(|(_, t, b)| (t, b))
    }
}

/// Dijkstra along the zero-set graph; the segments of the path from `from` to `to`.
fn shortest_path(
    segments: &[Segment],
    from: u32,
    to: u32,
    node_pos: &dyn Fn(u32) -> DVec3,
) -> Option<Vec<usize>> {
    let mut adj: FastMap<u32, Vec<(u32, usize)>> = FastMap::default();
    for (i, s) in segments.iter().enumerate() {
        adj.entry(s.nodes[0]).or_default().push((s.nodes[1], i));
        adj.entry(s.nodes[1]).or_default().push((s.nodes[0], i));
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
    let mut dist: FastMap<u32, f64> = FastMap::default();
    let mut prev: FastMap<u32, (u32, usize)> = FastMap::default();
    let mut heap = BinaryHeap::new();
    dist.insert(from, 0.0);
    heap.push(Item(0.0, from));
    while let Some(Item(dn, n)) = heap.pop() {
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
                heap.push(Item(dm, m));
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
    Some(path)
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
