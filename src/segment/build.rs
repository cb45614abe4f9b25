//! From a cut mesh to patches: connected pieces across uncut edges, their boundary loops,
//! Euler characteristic and topology, hole filling, and the seams between them.

use glam::DVec3;

use super::cut::{BOUNDARY, EdgeMap, NON_MANIFOLD, Refined, UnionFind, key};
use super::{Boundary, Patch, SeamJoin, Topology};

/// A patch before it is named.
pub(crate) struct Piece {
    pub patch: Patch,
    /// The cut-mesh triangles of the patch, in order (the patch's first `faces` triangles).
    pub mesh_triangles: Vec<u32>,
    /// Per boundary, per edge (from `vertices[i]` to `vertices[i + 1]`): the piece on the
    /// other side, if any.
    pub edge_neighbours: Vec<Vec<Option<usize>>>,
}

/// Splits `mesh` into pieces along its cut edges (and its boundary and non-manifold edges).
/// Returns the pieces in order of their first triangle and, for every cut-mesh triangle,
/// its piece.
///
/// Flat arrays, a flood fill and walks round vertices: two triangles are in one piece, and
/// two corners of one vertex are one vertex of the patch (a wedge), when a chain of joined
/// sides links them.
pub(crate) fn pieces(mesh: &Refined) -> (Vec<Piece>, Vec<usize>) {
    let tris = &mesh.triangles;
    let nt = tris.len();
    let degenerate = tris
        .iter()
        .any(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0]);
    let (across, up, mate) = if degenerate {
        // A side from a vertex to itself: the general map's answers, whatever they are.
        (EdgeMap::new(tris).across(tris), Vec::new(), Vec::new())
    } else {
        sides_across(tris)
    };
    // Only an edge between two vertices that both lie on a cut can be cut: the set is asked
    // about those alone.
    let mut on_cut = vec![false; mesh.positions.len()];
    for &k in &mesh.cut {
        for v in [k >> 32, k & 0xffff_ffff] {
            if let Some(flag) = on_cut.get_mut(v as usize) {
                *flag = true;
            }
        }
    }
    // Per triangle, bit i: side i is joined (two triangles are joined across an edge they
    // alone share, unless it is cut); bit 3 + i: it links them (see [`links`]).
    let mut sides = vec![0u8; nt];
    for t in 0..nt {
        let tri = tris[t];
        let mut bits = 0u8;
        for i in 0..3 {
            let (a, b) = (tri[i], tri[(i + 1) % 3]);
            if across[t][i] < NON_MANIFOLD
                && !(on_cut[a as usize] && on_cut[b as usize] && mesh.cut.contains(&key(a, b)))
            {
                bits |= 1 << i;
                if !degenerate && up[t] & (1 << i) != 0 {
                    bits |= 8 << i;
                }
            }
        }
        sides[t] = bits;
    }
    let (face_of, wedge_of) = if degenerate {
        let (face_of, wedge_of) = links_by_union_find(tris, &across, &sides);
        (face_of, Some(wedge_of))
    } else {
        (links(&across, &sides), None)
    };
    // Pieces in order of their first triangle; each one's triangles, counted first so that
    // its list is made at its size.
    let mut piece_of_root = vec![usize::MAX; nt];
    let mut piece_of = vec![0usize; nt];
    let mut sizes: Vec<usize> = Vec::new();
    for t in 0..nt {
        let r = face_of[t] as usize;
        if piece_of_root[r] == usize::MAX {
            piece_of_root[r] = sizes.len();
            sizes.push(0);
        }
        let p = piece_of_root[r];
        piece_of[t] = p;
        sizes[p] += 1;
    }
    let mut members: Vec<Vec<u32>> = sizes.iter().map(|&n| Vec::with_capacity(n)).collect();
    for t in 0..nt {
        members[piece_of[t]].push(t as u32);
    }
    let mut out = Vec::with_capacity(members.len());
    let mut local = vec![NONE; 3 * nt];
    let sides = Sides {
        mesh,
        across: &across,
        mate: &mate,
        joined: &sides,
        piece_of: &piece_of,
        wedge_of: wedge_of.as_deref(),
    };
    for (pi, mem) in members.into_iter().enumerate() {
        out.push(build_piece(&sides, &mut local, pi, mem));
    }
    (out, piece_of)
}

/// What joined sides link: for every triangle, a triangle standing for its piece. A joined
/// side links its two triangles, and their corners at its ends, when it is looked at from a
/// triangle in which it runs up (`a <= b`): always on a consistently oriented mesh, never
/// when both triangles run down it the same way. For triangles with three distinct corners,
/// whose `sides` say which sides link (bit 3 + i), by a flood fill; their corners are grouped
/// into wedges (the corners that are one vertex of one patch) by [`flood_wedge`].
fn links(across: &[[u32; 3]], sides: &[u8]) -> Vec<u32> {
    let nt = across.len();
    let mut face_of = vec![NONE; nt];
    let mut stack: Vec<u32> = Vec::new();
    for seed in 0..nt as u32 {
        if face_of[seed as usize] != NONE {
            continue;
        }
        face_of[seed as usize] = seed;
        stack.push(seed);
        while let Some(t) = stack.pop() {
            let bits = sides[t as usize];
            for (i, &o) in across[t as usize].iter().enumerate() {
                if bits & (8 << i) != 0 && face_of[o as usize] == NONE {
                    face_of[o as usize] = seed;
                    stack.push(o);
                }
            }
        }
    }
    face_of
}

/// No piece, wedge or vertex yet.
const NONE: u32 = u32::MAX;

/// Marks with `mark` in `label` (per corner, 3 t + i) every corner of the wedge of corner
/// `seed` that is not marked yet: round its vertex across linked sides (`sides`, bit 3 + i),
/// `mate` saying which side of the triangle across each is (see [`sides_across`]). For
/// triangles with three distinct corners.
///
/// A linked side has one triangle across it, so a corner has at most two linked neighbours
/// (across its two sides) and a wedge is a path or a ring of corners: it is walked round the
/// vertex one way from the seed, then the other way, each walk ending where a side is not
/// linked or the corner across is marked (a ring closed). A flood fill with a stack marked the
/// same corners, but its every other test of a neighbour found it marked, without a pattern:
/// on Spot 10.8 k mispredictions and 1.5 M instructions, to the walk's 4.9 k and 1.0 M.
fn flood_wedge(
    (across, mate, sides): (&[[u32; 3]], &[u16], &[u8]),
    seed: u32,
    mark: u32,
    label: &mut [u32],
) {
    label[seed as usize] = mark;
    for first in [true, false] {
        // At corner j of triangle t, going on across the side that starts there (side j) or
        // the one that ends there (side j - 1).
        let (mut t, mut j, mut starts) = ((seed / 3) as usize, seed % 3, first);
        loop {
            let side = if starts {
                j
            } else if j == 0 {
                2
            } else {
                j - 1
            };
            if sides[t] & (8 << side) == 0 {
                break;
            }
            // The corner across at the same vertex: side k across starts there when it runs
            // the same way and the corner is where this side starts, or the other way and it
            // is where this side ends; else it ends there.
            let m = u32::from(mate[t] >> (3 * side));
            let (k, same) = (m & 3, m & 4 != 0);
            let at = if starts == same {
                k
            } else if k == 2 {
                0
            } else {
                k + 1
            };
            let o = across[t][side as usize] as usize;
            let oc = 3 * o + at as usize;
            if label[oc] != NONE {
                break;
            }
            label[oc] = mark;
            // Side k, by which the walk came, starts at the corner or ends there: the walk
            // goes on across the other.
            (t, j, starts) = (o, at, k != at);
        }
    }
}

/// [`links`] for any triangles, a corner repeated or not: union-find over the joined sides
/// that run up, as they are.
fn links_by_union_find(
    tris: &[[u32; 3]],
    across: &[[u32; 3]],
    sides: &[u8],
) -> (Vec<u32>, Vec<u32>) {
    let nt = tris.len();
    let corner = |t: u32, v: u32| -> Option<u32> {
        (0..3)
            .find(|&j| tris[t as usize][j] == v)
            .map(|j| 3 * t + j as u32)
    };
    let mut faces_uf = UnionFind::new(nt);
    let mut corner_uf = UnionFind::new(3 * nt);
    for (t, tri) in tris.iter().enumerate() {
        for i in 0..3 {
            let (a, b) = (tri[i], tri[(i + 1) % 3]);
            if a > b || sides[t] & (1 << i) == 0 {
                continue;
            }
            let (t1, t2) = (t as u32, across[t][i]);
            faces_uf.union(t1, t2);
            for v in [a, b] {
                if let (Some(c1), Some(c2)) = (corner(t1, v), corner(t2, v)) {
                    corner_uf.union(c1, c2);
                }
            }
        }
    }
    (
        (0..nt as u32).map(|t| faces_uf.find(t)).collect(),
        (0..3 * nt as u32).map(|c| corner_uf.find(c)).collect(),
    )
}

/// For triangles with three distinct corners: for every side `i` (from corner `i` to corner
/// `i + 1`), the triangle across it, or [`BOUNDARY`] or [`NON_MANIFOLD`] (the same answers
/// as [`EdgeMap::across`]); per triangle, bit i: the edge of side i has two triangles and
/// runs up (`a < b`) in one of them; and per triangle, for such a side i, bits 3i and 3i + 1:
/// the side of the triangle across that is the same edge, bit 3i + 2: whether that runs the
/// same way. Found among the few sides at each edge's smaller vertex, in linear time.
fn sides_across(tris: &[[u32; 3]]) -> (Vec<[u32; 3]>, Vec<u8>, Vec<u16>) {
    // Per side at its smaller vertex: (the larger vertex, 8 × triangle + 4 × runs up + side).
    let (start, entries) = crate::mesh::edge_sort::by_smaller_vertex(tris, |a, b, t, i| {
        (a.max(b), 8 * t + 4 * u32::from(a < b) + u32::from(i))
    });
    let nv = start.len() - 1;
    let mut across = vec![[BOUNDARY; 3]; tris.len()];
    let mut up = vec![0u8; tris.len()];
    let mut mate = vec![0u16; tris.len()];
    // Per larger vertex, while the sides at one smaller vertex are looked at: that smaller
    // vertex (marking the entry as current), the exclusive or of the sides seen, and how many.
    // With two sides, either one's code with the or gives the other's. Updated without a
    // branch: whether an edge is met for the first time follows no pattern (a branch on it,
    // and one choosing the other of two codes, missed 9.3 k and 12.6 k predictions on Spot).
    let mut seen = vec![(u32::MAX, 0u32, 0u32); nv];
    for v in 0..nv {
        let run = &entries[start[v] as usize..start[v + 1] as usize];
        for &(hi, code) in run {
            let e = &mut seen[hi as usize];
            let kept = 0u32.wrapping_sub(u32::from(e.0 == v as u32));
            *e = (v as u32, (e.1 & kept) ^ code, (e.2 & kept) + 1);
        }
        for &(hi, code) in run {
            let (_, both, n) = seen[hi as usize];
            let (t, i) = ((code / 8) as usize, (code % 4) as usize);
            across[t][i] = match n {
                1 => BOUNDARY,
                2 => {
                    let other = both ^ code;
                    up[t] |= u8::from((code | other) & 4 != 0) << i;
                    let same = (code ^ other) & 4 == 0;
                    mate[t] |= ((other % 4) as u16 | u16::from(same) << 2) << (3 * i);
                    other / 8
                }
                _ => NON_MANIFOLD,
            };
        }
    }
    (across, up, mate)
}

/// What every piece needs to know about the cut mesh's triangle sides.
struct Sides<'a> {
    mesh: &'a Refined,
    across: &'a [[u32; 3]],
    /// See [`sides_across`] (empty when some triangle repeats a corner).
    mate: &'a [u16],
    /// Per triangle, bit i: side i is joined; bit 3 + i: it links (see [`links`]).
    joined: &'a [u8],
    piece_of: &'a [usize],
    /// When some triangle repeats a corner: per corner, the corner standing for its wedge
    /// ([`links_by_union_find`]); else the wedges are flooded when first met.
    wedge_of: Option<&'a [u32]>,
}

/// The piece `pi` of triangles `members`. `local`: per corner (3 t + i) or, when
/// `sides.wedge_of` is given, per wedge, its vertex in its piece once met ([`NONE`] before).
fn build_piece(sides: &Sides, local: &mut [u32], pi: usize, members: Vec<u32>) -> Piece {
    let Sides {
        mesh,
        across,
        mate,
        joined,
        piece_of,
        wedge_of,
    } = *sides;
    let tris = &mesh.triangles;
    // A closed patch has about half as many vertices as triangles.
    let mut positions: Vec<DVec3> = Vec::with_capacity(members.len() / 2 + 3);
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(members.len());
    let mut area = 0.0;
    for &t in &members {
        let tri = tris[t as usize];
        let mut corners = [0u32; 3];
        for i in 0..3 {
            // A wedge's vertex is numbered when the first of its corners is met.
            let c = 3 * t + i as u32;
            let slot = wedge_of.map_or(c, |w| w[c as usize]) as usize;
            if local[slot] == NONE {
                let v = positions.len() as u32;
                positions.push(mesh.positions[tri[i] as usize]);
                match wedge_of {
                    Some(_) => local[slot] = v,
                    None => flood_wedge((across, mate, joined), c, v, local),
                }
            }
            corners[i] = local[slot];
        }
        let [a, b, c] = tri.map(|v| mesh.positions[v as usize]);
        area += 0.5 * (b - a).cross(c - a).length();
        triangles.push(corners);
    }
    // Boundary half-edges: per local start, (local end, the piece across), at most one per
    // start (a later one replaces an earlier, as at a pinch).
    let mut next: Vec<(u32, Option<usize>)> = vec![(NONE, None); positions.len()];
    let mut starts: Vec<u32> = Vec::new();
    let mut interior_edges = 0usize;
    for (k, &t) in members.iter().enumerate() {
        for i in 0..3 {
            if joined[t as usize] & (1 << i) != 0 {
                interior_edges += 1; // counted from both sides
                continue;
            }
            let other = across[t as usize][i];
            let across = (other < NON_MANIFOLD)
                .then(|| piece_of[other as usize])
                .filter(|&q| q != pi);
            let (la, lb) = (triangles[k][i], triangles[k][(i + 1) % 3]);
            if next[la as usize].0 == NONE {
                starts.push(la);
            }
            next[la as usize] = (lb, across);
        }
    }
    let faces = members.len();
    let euler = positions.len() as i64 - (interior_edges / 2 + starts.len()) as i64 + faces as i64;
    // Chain the half-edges into loops.
    let mut used = vec![false; positions.len()];
    let mut boundaries = Vec::new();
    let mut edge_neighbours = Vec::new();
    for &s in &starts {
        if used[s as usize] {
            continue;
        }
        let mut vertices = Vec::new();
        let mut neighbours = Vec::new();
        let mut v = s;
        let mut length = 0.0;
        while !used[v as usize] {
            used[v as usize] = true;
            let (w, across) = next[v as usize];
            if w == NONE {
                break;
            }
            vertices.push(v);
            neighbours.push(across);
            length += positions[v as usize].distance(positions[w as usize]);
            v = w;
        }
        let neighbour = majority(&vertices, &neighbours, &positions);
        boundaries.push(Boundary {
            vertices,
            length,
            neighbour,
        });
        edge_neighbours.push(neighbours);
    }
    // The outer boundary is the longest (ties: the earlier one, so the order is stable).
    let mut order: Vec<usize> = (0..boundaries.len()).collect();
    order.sort_by(|&a, &b| {
        boundaries[b]
            .length
            .total_cmp(&boundaries[a].length)
            .then(a.cmp(&b))
    });
    let mut sorted_b = Vec::with_capacity(order.len());
    let mut sorted_n = Vec::with_capacity(order.len());
    for i in order {
        sorted_b.push(std::mem::replace(
            &mut boundaries[i],
            Boundary {
                vertices: Vec::new(),
                length: 0.0,
                neighbour: None,
            },
        ));
        sorted_n.push(std::mem::take(&mut edge_neighbours[i]));
    }
    let topology = match (sorted_b.len(), euler) {
        (1, 1) => Topology::Disk,
        (0, 2) => Topology::Sphere,
        (b, e) if b >= 2 && e == 2 - b as i64 => Topology::DiskWithHoles { holes: b - 1 },
        (b, e) => Topology::Other {
            boundaries: b,
            euler: e,
        },
    };
    let mut source_face: Vec<Option<u32>> = members
        .iter()
        .map(|&t| Some(mesh.origin[t as usize]))
        .collect();
    if topology.is_workable() {
        for hole in sorted_b.iter().skip(1) {
            fill(&mut positions, &mut triangles, &mut source_face, hole);
        }
    }
    Piece {
        patch: Patch {
            name: String::new(),
            positions,
            triangles,
            source_face,
            boundaries: sorted_b,
            euler,
            topology,
            area,
            faces,
            start: None,
        },
        mesh_triangles: members,
        edge_neighbours: sorted_n,
    }
}

/// The neighbour along most of a loop's length.
fn majority(vertices: &[u32], neighbours: &[Option<usize>], positions: &[DVec3]) -> Option<usize> {
    let mut by: Vec<(usize, f64)> = Vec::new();
    for (i, n) in neighbours.iter().enumerate() {
        let Some(n) = *n else { continue };
        let len = positions[vertices[i] as usize]
            .distance(positions[vertices[(i + 1) % vertices.len()] as usize]);
        match by.iter_mut().find(|e| e.0 == n) {
            Some(e) => e.1 += len,
            None => by.push((n, len)),
        }
    }
    by.iter()
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
        .map(|e| e.0)
}

/// Makes a disk (with holes or not) a closed patch, worked pole to pole: its outer boundary is
/// filled too. Its boundaries stay listed (they are where the pieces cut off are sewn on).
pub(crate) fn close(patch: &mut Patch) {
    if !matches!(
        patch.topology,
        Topology::Disk | Topology::DiskWithHoles { .. }
    ) {
        return;
    }
    if let Some(outer) = patch.boundaries.first() {
        fill(
            &mut patch.positions,
            &mut patch.triangles,
            &mut patch.source_face,
            outer,
        );
    }
    patch.topology = Topology::Sphere;
}

/// Closes a hole with a fan around a new centre vertex (the loop's length-weighted centroid).
fn fill(
    positions: &mut Vec<DVec3>,
    triangles: &mut Vec<[u32; 3]>,
    source: &mut Vec<Option<u32>>,
    hole: &Boundary,
) {
    let n = hole.vertices.len();
    if n < 3 {
        return;
    }
    let mut centre = DVec3::ZERO;
    let mut total = 0.0;
    for i in 0..n {
        let (a, b) = (
            positions[hole.vertices[i] as usize],
            positions[hole.vertices[(i + 1) % n] as usize],
        );
        let l = a.distance(b);
        centre += (a + b) * 0.5 * l;
        total += l;
    }
    centre = if total > 0.0 {
        centre / total
    } else {
        positions[hole.vertices[0] as usize]
    };
    let c = positions.len() as u32;
    positions.push(centre);
    for i in 0..n {
        // The patch lies left of the boundary, so the fan runs the other way round.
        let (a, b) = (hole.vertices[i], hole.vertices[(i + 1) % n]);
        triangles.push([b, a, c]);
        source.push(None);
    }
}

/// The seams between pieces: for every boundary run shared with one other piece (seen from
/// the lower-numbered piece), its polyline. A whole shared loop is closed by repeating its
/// first point at the end.
pub(crate) fn joins(pieces: &[Piece]) -> Vec<SeamJoin> {
    let mut out = Vec::new();
    for (p, piece) in pieces.iter().enumerate() {
        for (b, boundary) in piece.patch.boundaries.iter().enumerate() {
            let nb = &piece.edge_neighbours[b];
            let n = nb.len();
            if n == 0 {
                continue;
            }
            let pos = |i: usize| piece.patch.positions[boundary.vertices[i % n] as usize];
            if nb.iter().all(|&q| q == nb[0]) {
                if let Some(q) = nb[0].filter(|&q| q > p) {
                    out.push(SeamJoin {
                        patches: [p, q],
                        curve: (0..=n).map(pos).collect(),
                    });
                }
                continue;
            }
            // Start at a change of neighbour, then cut the loop into runs.
            let start = (0..n).find(|&i| nb[i] != nb[(i + n - 1) % n]).unwrap_or(0);
            let mut i = 0;
            while i < n {
                let q = nb[(start + i) % n];
                let mut j = i;
                while j < n && nb[(start + j) % n] == q {
                    j += 1;
                }
                if let Some(q) = q.filter(|&q| q > p) {
                    out.push(SeamJoin {
                        patches: [p, q],
                        curve: (start + i..=start + j).map(pos).collect(),
                    });
                }
                i = j;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random triangles on a few vertices (three distinct corners each, either orientation,
    /// edges with one, two or more triangles).
    fn soup(seed: u64, nv: u32, nt: usize) -> Vec<[u32; 3]> {
        let mut x = seed;
        let mut next = |n: u32| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((x >> 33) % u64::from(n)) as u32
        };
        let mut tris = Vec::new();
        while tris.len() < nt {
            let t = [next(nv), next(nv), next(nv)];
            if t[0] != t[1] && t[1] != t[2] && t[2] != t[0] {
                tris.push(t);
            }
        }
        tris
    }

    #[test]
    fn the_flat_answers_are_those_of_the_edge_map_and_union_find() {
        for seed in 0..400 {
            let tris = soup(seed, 4 + (seed % 9) as u32, 1 + (seed % 23) as usize);
            let (across, up, mate) = sides_across(&tris);
            assert_eq!(across, EdgeMap::new(&tris).across(&tris), "{tris:?}");
            let sides: Vec<u8> = (0..tris.len())
                .map(|t| {
                    (0..3).fold(0u8, |bits, i| {
                        // Some edges are cut.
                        let k = key(tris[t][i], tris[t][(i + 1) % 3]);
                        if across[t][i] >= NON_MANIFOLD || k.is_multiple_of(5) {
                            bits
                        } else {
                            bits | 1 << i | (up[t] & (1 << i)) << 3
                        }
                    })
                })
                .collect();
            // Every corner's wedge flooded in turn, marked with its first corner.
            let mut wedge_of = vec![NONE; 3 * tris.len()];
            for c in 0..3 * tris.len() as u32 {
                if wedge_of[c as usize] == NONE {
                    flood_wedge((&across, &mate, &sides), c, c, &mut wedge_of);
                }
            }
            assert_eq!(
                (links(&across, &sides), wedge_of),
                links_by_union_find(&tris, &across, &sides),
                "{tris:?}"
            );
        }
    }
}
