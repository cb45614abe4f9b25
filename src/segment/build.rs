//! From a cut mesh to patches: connected pieces across uncut edges, their boundary loops,
//! Euler characteristic and topology, hole filling, and the seams between them.

use glam::DVec3;

use super::cut::{CutMesh, EdgeMap, FastMap, NON_MANIFOLD, UnionFind, key};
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
pub(crate) fn pieces(mesh: &CutMesh) -> (Vec<Piece>, Vec<usize>) {
    let tris = &mesh.triangles;
    let nt = tris.len();
    let across = EdgeMap::new(tris).across(tris);
    // Two triangles are joined across an edge they alone share, unless it is cut.
    let joined: Vec<[bool; 3]> = tris
        .iter()
        .zip(&across)
        .map(|(tri, acr)| {
            [0, 1, 2].map(|i| {
                acr[i] < NON_MANIFOLD && !mesh.cut.contains(&key(tri[i], tri[(i + 1) % 3]))
            })
        })
        .collect();
    let mut faces_uf = UnionFind::new(nt);
    // Corners (3 t + i) that are the same vertex of the same patch: wedges.
    let mut corner_uf = UnionFind::new(3 * nt);
    for (t, tri) in tris.iter().enumerate() {
        for i in 0..3 {
            let (a, b) = (tri[i], tri[(i + 1) % 3]);
            if a > b || !joined[t][i] {
                continue;
            }
            let (t1, t2) = (t as u32, across[t][i]);
            {
                faces_uf.union(t1, t2);
                let corner = |t: u32, v: u32| -> Option<u32> {
                    (0..3)
                        .find(|&j| tris[t as usize][j] == v)
                        .map(|j| 3 * t + j as u32)
                };
                for v in [a, b] {
                    if let (Some(c1), Some(c2)) = (corner(t1, v), corner(t2, v)) {
                        corner_uf.union(c1, c2);
                    }
                }
            }
        }
    }
    // Pieces in order of their first triangle.
    let mut piece_of_root = vec![usize::MAX; nt];
    let mut piece_of = vec![0usize; nt];
    let mut members: Vec<Vec<u32>> = Vec::new();
    for t in 0..nt as u32 {
        let r = faces_uf.find(t) as usize;
        if piece_of_root[r] == usize::MAX {
            members.push(Vec::new());
            piece_of_root[r] = members.len() - 1;
        }
        let p = piece_of_root[r];
        piece_of[t as usize] = p;
        members[p].push(t);
    }
    let mut out = Vec::with_capacity(members.len());
    let mut local_of_wedge = vec![u32::MAX; 3 * nt];
    let sides = Sides {
        mesh,
        across: &across,
        joined: &joined,
        piece_of: &piece_of,
    };
    for (pi, mem) in members.into_iter().enumerate() {
        out.push(build_piece(
            &sides,
            &mut corner_uf,
            &mut local_of_wedge,
            pi,
            mem,
        ));
    }
    (out, piece_of)
}

/// What every piece needs to know about the cut mesh's triangle sides.
struct Sides<'a> {
    mesh: &'a CutMesh,
    across: &'a [[u32; 3]],
    joined: &'a [[bool; 3]],
    piece_of: &'a [usize],
}

fn build_piece(
    sides: &Sides,
    corner_uf: &mut UnionFind,
    local_of_wedge: &mut [u32],
    pi: usize,
    members: Vec<u32>,
) -> Piece {
    let Sides {
        mesh,
        across,
        joined,
        piece_of,
    } = *sides;
    let tris = &mesh.triangles;
    let mut positions: Vec<DVec3> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(members.len());
    let mut area = 0.0;
    for &t in &members {
        let tri = tris[t as usize];
        let local = [0, 1, 2].map(|i| {
            let w = corner_uf.find(3 * t + i as u32) as usize;
            if local_of_wedge[w] == u32::MAX {
                positions.push(mesh.positions[tri[i] as usize]);
                local_of_wedge[w] = (positions.len() - 1) as u32;
            }
            local_of_wedge[w]
        });
        let [a, b, c] = tri.map(|v| mesh.positions[v as usize]);
        area += 0.5 * (b - a).cross(c - a).length();
        triangles.push(local);
    }
    // Boundary half-edges: local start -> (local end, mesh edge, the piece across).
    let mut next: FastMap<u32, (u32, Option<usize>)> = FastMap::default();
    let mut starts: Vec<u32> = Vec::new();
    let mut interior_edges = 0usize;
    for (k, &t) in members.iter().enumerate() {
        for i in 0..3 {
            if joined[t as usize][i] {
                interior_edges += 1; // counted from both sides
                continue;
            }
            let other = across[t as usize][i];
            let across = (other < NON_MANIFOLD)
                .then(|| piece_of[other as usize])
                .filter(|&q| q != pi);
            let (la, lb) = (triangles[k][i], triangles[k][(i + 1) % 3]);
            if next.insert(la, (lb, across)).is_none() {
                starts.push(la);
            }
        }
    }
    let faces = members.len();
    let euler = positions.len() as i64 - (interior_edges / 2 + next.len()) as i64 + faces as i64;
    // Chain the half-edges into loops.
    let mut used: FastMap<u32, bool> = FastMap::default();
    let mut boundaries = Vec::new();
    let mut edge_neighbours = Vec::new();
    for &s in &starts {
        if used.contains_key(&s) {
            continue;
        }
        let mut vertices = Vec::new();
        let mut neighbours = Vec::new();
        let mut v = s;
        let mut length = 0.0;
        while !used.contains_key(&v) {
            used.insert(v, true);
            let Some(&(w, across)) = next.get(&v) else {
                break;
            };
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
    let mut sorted_b = Vec::new();
    let mut sorted_n = Vec::new();
    for i in order {
        sorted_b.push(boundaries[i].clone());
        sorted_n.push(edge_neighbours[i].clone());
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
