//! Cleaning a triangle soup into one consistent, manifold surface.

use std::collections::HashMap;

use glam::DVec3;

use super::Mesh;
use crate::{Error, Result, Warning};

/// Vertices closer than this fraction of the bounding box diagonal are one vertex.
pub const WELD_TOLERANCE: f64 = 1e-6;

/// How many places a warning lists before it only counts.
const LIST: usize = 3;

/// Cleans a mesh into a manifold, consistently oriented surface. Pure: no I/O.
///
/// In: any triangle mesh whose per-face and per-vertex attributes have the right lengths.
/// Out: the same surface with
/// 1. coincident vertices welded (closer than [`WELD_TOLERANCE`] × the bounding-box diagonal;
///    their vertex colours averaged),
/// 2. degenerate faces (repeated vertex, or thinner than the weld tolerance) and duplicate
///    faces dropped,
/// 3. non-manifold edges (more than two faces) and non-manifold vertices (two fans meeting at a
///    point, a bowtie) split apart, with a warning naming where,
/// 4. every connected component oriented consistently (breadth-first flipping) and, when it is
///    closed (or nearly: it encloses a clear volume), outward (positive signed volume),
/// 5. unused vertices dropped.
///
/// Every per-face attribute (`face_group`, `face_material`, `corner_uv`) and per-vertex one
/// (`vertex_colour`) stays aligned. Errors ([`Error::Input`] with the path `mesh`, which the
/// loader replaces by the file's) for non-finite positions, out-of-range indices, attribute
/// vectors of the wrong length, and a mesh with no faces left.
pub fn clean(mesh: Mesh) -> Result<(Mesh, Vec<Warning>)> {
    validate(&mesh)?;
    let mut warnings = Vec::new();
    let mut mesh = weld(mesh);
    drop_degenerate(&mut mesh, &mut warnings);
    if mesh.triangles.is_empty() {
        return Err(Error::input(
            "mesh",
            "no faces left: every face is degenerate (zero area or a repeated vertex)",
        ));
    }
    let edges = make_manifold(&mut mesh, &mut warnings);
    orient(&mut mesh, edges, &mut warnings);
    drop_unused(&mut mesh);
    Ok((mesh, warnings))
}

fn validate(mesh: &Mesh) -> Result<()> {
    let bad = |m: String| Err(Error::input("mesh", m));
    if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return bad(format!("vertex {} is not finite", i + 1));
    }
    let n = mesh.positions.len();
    if n > u32::MAX as usize {
        return bad("too many vertices".into());
    }
    if let Some(t) = mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&v| v as usize >= n))
    {
        return bad(format!("face {} refers to a missing vertex", t + 1));
    }
    let f = mesh.triangles.len();
    let lengths = [
        ("face_group", Some(mesh.face_group.len()), f),
        (
            "face_material",
            mesh.face_material.as_ref().map(Vec::len),
            f,
        ),
        ("corner_uv", mesh.corner_uv.as_ref().map(Vec::len), f),
        (
            "vertex_colour",
            mesh.vertex_colour.as_ref().map(Vec::len),
            n,
        ),
    ];
    for (name, len, want) in lengths {
        if let Some(len) = len
            && len != want
        {
            return bad(format!("{name} has {len} entries, expected {want}"));
        }
    }
    if let Some(g) = mesh
        .face_group
        .iter()
        .find(|&&g| g as usize >= mesh.groups.len())
    {
        return bad(format!("face group {g} is not in the group list"));
    }
    if let Some(fm) = &mesh.face_material
        && let Some(m) = fm.iter().find(|&&m| m as usize >= mesh.materials.len())
    {
        return bad(format!("face material {m} is not in the material list"));
    }
    Ok(())
}

fn diagonal(mesh: &Mesh) -> f64 {
    let (lo, hi) = mesh.bounds();
    (hi - lo).length()
}

/// Welds vertices within the tolerance on a grid of cell size = tolerance: a vertex only
/// joins a vertex in its own or one of the 26 neighbouring cells. Greedy: each vertex joins the
/// first earlier representative within reach — the first in the order of the cells (x, then
/// y, then z) and, within a cell, the earliest — so the result follows the file's order.
///
/// The vertices within reach of each other are found first, in one sweep over the vertices
/// in order along a slanted direction (no axis, so that the many vertices a flat side or a
/// grid puts at one coordinate are spread along it): a vertex within reach lies less than
/// twice the reach further along it (more than rounding could make up), and nearly every
/// vertex has none, so the greedy pass then needs no lookups for it. A cell `(x, y, z)` is packed into one number,
/// `x << 42 | y << 21 | z`, which orders as the triple: every coordinate lies in `0..=10^6`
/// (a vertex is at most the diagonal, 10^6 tolerances, from the lowest corner), below 2^21.
fn weld(mut mesh: Mesh) -> Mesh {
    let tol = WELD_TOLERANCE * diagonal(&mesh);
    let n = mesh.positions.len();
    let mut map = vec![0u32; n];
    let mut reps: Vec<u32> = Vec::new();
    if tol > 0.0 {
        const BITS: u32 = 21;
        const MASK: u64 = (1 << BITS) - 1;
        let (lo, _) = mesh.bounds();
        let cell = |p: DVec3| {
            let c = ((p - lo) / tol).floor();
            // Never clamped (see above) but for rounding at the far corner.
            let [x, y, z] = [c.x, c.y, c.z].map(|v| (v as u64).min(MASK - 1));
            x << (2 * BITS) | y << BITS | z
        };
        let positions = &mesh.positions;
        let cells: Vec<u64> = positions.iter().map(|&p| cell(p)).collect();
        // Whether two cells are the same or neighbours: each coordinate at most one apart.
        let neighbours = |a: u64, b: u64| {
            (0..3).all(|k| ((a >> (BITS * k)) & MASK).abs_diff((b >> (BITS * k)) & MASK) <= 1)
        };
        // The slanted direction (weights 1, ρ⁻¹, ρ⁻² of the plastic number ρ, which no
        // small whole numbers relate), measured from the lowest corner: never negative, so its
        // bits order as it does. How far two vertices within reach can be along it.
        const SLANT: DVec3 = DVec3::new(1.0, 0.754_877_666_246_693, 0.569_840_290_998_053);
        let along: Vec<f64> = positions.iter().map(|&p| (p - lo).dot(SLANT)).collect();
        let window = 2.0 * (SLANT.x + SLANT.y + SLANT.z) * tol;
        // Position along the direction and vertex in one number: sorting it sorts by both.
        let mut order: Vec<u128> = along
            .iter()
            .enumerate()
            .map(|(i, s)| u128::from(s.to_bits()) << 32 | i as u128)
            .collect();
        order.sort_unstable();
        // (vertex, the cell of an earlier vertex within reach, that vertex).
        let mut near: Vec<(u32, u64, u32)> = Vec::new();
        for (at, &e) in order.iter().enumerate() {
            let i = e as u32;
            let s = along[i as usize];
            for &f in &order[at + 1..] {
                let k = f as u32;
                if along[k as usize] - s > window {
                    break;
                }
                let (i, j) = (i.max(k), i.min(k));
                if neighbours(cells[i as usize], cells[j as usize])
                    && positions[j as usize].distance(positions[i as usize]) <= tol
                {
                    near.push((i, cells[j as usize], j));
                }
            }
        }
        near.sort_unstable();
        let mut rep_of = vec![u32::MAX; n];
        let mut next = near.iter().peekable();
        for (i, m) in map.iter_mut().enumerate() {
            let mut found = None;
            while let Some(&(_, _, j)) = next.next_if(|e| e.0 as usize == i) {
                if found.is_none() && rep_of[j as usize] != u32::MAX {
                    found = Some(rep_of[j as usize]);
                }
            }
            *m = found.unwrap_or_else(|| {
                let r = reps.len() as u32;
                reps.push(i as u32);
                rep_of[i] = r;
                r
            });
        }
    } else {
        // All vertices at one point (or none): they are one vertex.
        reps.extend((n > 0).then_some(0));
    }
    if let Some(colours) = &mesh.vertex_colour {
        let mut sum = vec![[0f32; 4]; reps.len()];
        for (i, c) in colours.iter().enumerate() {
            let s = &mut sum[map[i] as usize];
            for k in 0..3 {
                s[k] += c[k];
            }
            s[3] += 1.0;
        }
        mesh.vertex_colour = Some(
            sum.iter()
                .map(|s| [s[0] / s[3], s[1] / s[3], s[2] / s[3]])
                .collect(),
        );
    }
    // Nothing welded (the usual case): every vertex is its own representative, in order.
    if reps.len() < n {
        mesh.positions = reps.iter().map(|&i| mesh.positions[i as usize]).collect();
        for t in &mut mesh.triangles {
            *t = t.map(|v| map[v as usize]);
        }
    }
    mesh
}

/// Keeps the faces for which `keep` is true, with their attributes.
fn retain_faces(mesh: &mut Mesh, keep: &[bool]) {
    if !keep.contains(&false) {
        return;
    }
    fn filter<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
        let mut i = 0;
        v.retain(|_| {
            i += 1;
            keep[i - 1]
        });
    }
    filter(&mut mesh.triangles, keep);
    filter(&mut mesh.face_group, keep);
    if let Some(m) = &mut mesh.face_material {
        filter(m, keep);
    }
    if let Some(uv) = &mut mesh.corner_uv {
        filter(uv, keep);
    }
}

/// Drops faces with a repeated vertex, faces thinner than the weld tolerance, and second
/// copies of a face (the same three vertices). A face together with its reverse is a fin of
/// no thickness (two quads folded over each other, say): both go, since keeping either leaves
/// three faces on its edges.
fn drop_degenerate(mesh: &mut Mesh, warnings: &mut Vec<Warning>) {
    let tol = WELD_TOLERANCE * diagonal(mesh);
    let (mut repeated, mut thin, mut duplicate) = (0usize, 0usize, 0usize);
    let mut keep = vec![true; mesh.triangles.len()];
    // The sorted corners and the face, packed so that sorting compares one number.
    let mut sorted: Vec<u128> = Vec::with_capacity(mesh.triangles.len());
    for (t, kept) in keep.iter_mut().enumerate() {
        let [a, b, c] = mesh.triangles[t];
        if a == b || b == c || a == c {
            repeated += 1;
            *kept = false;
            continue;
        }
        let [pa, pb, pc] = mesh.corners(t);
        let longest = pa.distance(pb).max(pb.distance(pc)).max(pc.distance(pa));
        // Twice the area over the longest side is the smallest height.
        if (pb - pa).cross(pc - pa).length() <= tol * longest {
            thin += 1;
            *kept = false;
            continue;
        }
        // The corners in order, by min and max (a sort of three missed 7.2 k predictions on
        // Spot): the middle one is what the exclusive or of all three leaves of the others.
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        let [a, b, c] = [lo, a ^ b ^ c ^ lo ^ hi, hi].map(u128::from);
        sorted.push(a << 96 | b << 64 | c << 32 | t as u128);
    }
    sort_by_first_corner(&mut sorted, mesh.positions.len());
    let mut fins = Vec::new();
    for run in runs(&sorted, |&e| e >> 32).filter(|r| r.len() > 1) {
        let first = mesh.triangles[run[0] as u32 as usize];
        let same = |t: [u32; 3]| (0..3).any(|r| [t[r], t[(r + 1) % 3], t[(r + 2) % 3]] == first);
        let reversed = run[1..]
            .iter()
            .any(|&e| !same(mesh.triangles[e as u32 as usize]));
        if reversed {
            fins.push(run[0] as u32);
        } else {
            duplicate += run.len() - 1;
        }
        for &e in &run[usize::from(!reversed)..] {
            keep[e as u32 as usize] = false;
        }
    }
    // Name each fin by the edge it made non-manifold (more than two faces), else its centre.
    let fins: Vec<DVec3> = if fins.is_empty() {
        Vec::new()
    } else {
        let kept: Vec<[u32; 3]> = (0..keep.len())
            .filter(|&t| keep[t])
            .map(|t| mesh.triangles[t])
            .chain(fins.iter().map(|&t| mesh.triangles[t as usize]))
            .collect();
        let mut count: HashMap<(u32, u32), usize> = HashMap::new();
        for e in edge_runs(&kept) {
            *count.entry(e.0).or_default() += 1;
        }
        fins.iter()
            .map(|&f| {
                let t = mesh.triangles[f as usize];
                (0..3)
                    .map(|k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3])))
                    .find(|e| count.get(e).is_some_and(|&n| n > 2))
                    .map_or_else(
                        || mesh.corners(f as usize).iter().sum::<DVec3>() / 3.0,
                        |(a, b)| (mesh.positions[a as usize] + mesh.positions[b as usize]) / 2.0,
                    )
            })
            .collect()
    };
    retain_faces(mesh, &keep);
    if repeated + thin > 0 {
        warnings.push(Warning::new(format!(
            "dropped {} degenerate faces ({repeated} with a repeated vertex after welding, \
             {thin} of zero area)",
            repeated + thin
        )));
    }
    if duplicate > 0 {
        warnings.push(Warning::new(format!(
            "dropped {duplicate} duplicate faces (the same three vertices as another face)"
        )));
    }
    if !fins.is_empty() {
        warnings.push(Warning::new(format!(
            "repaired {} non-manifold edges by removing folded faces (a face and its reverse, \
             a fin of no thickness) at {}",
            fins.len(),
            list_places(&fins)
        )));
    }
}

/// Sorts faces packed as `smallest corner << 96 | … | face` (corners below `vertices`) in
/// linear time: a counting sort on the smallest corner, then a sort of each corner's few
/// faces — the order of a full sort.
fn sort_by_first_corner(keys: &mut Vec<u128>, vertices: usize) {
    let mut start = vec![0u32; vertices + 1];
    for &k in keys.iter() {
        start[(k >> 96) as usize + 1] += 1;
    }
    for v in 0..vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut out = vec![0u128; keys.len()];
    for &k in keys.iter() {
        let slot = &mut fill[(k >> 96) as usize];
        out[*slot as usize] = k;
        *slot += 1;
    }
    for v in 0..vertices {
        out[start[v] as usize..start[v + 1] as usize].sort_unstable();
    }
    *keys = out;
}

/// An undirected edge (smaller vertex first), a face on it and which of the face's edges it is.
type EdgeFace = ((u32, u32), u32, u8);

/// Pairs of faces joined on an edge, and the faces left over.
type Pairing = (Vec<(u32, u32)>, Vec<u32>);

/// The faces around each undirected edge: `(face, k)` where edge `k` of a face runs from its
/// corner `k` to corner `k + 1`. Sorted by edge, so each edge is one run.
fn edge_runs(triangles: &[[u32; 3]]) -> Vec<EdgeFace> {
    super::edge_sort::by_edge(triangles, |a, b, f, k| ((a.min(b), a.max(b)), f, k))
}

fn runs<T, K: PartialEq>(v: &[T], key: impl Fn(&T) -> K) -> impl Iterator<Item = &[T]> {
    let mut start = 0;
    std::iter::from_fn(move || {
        let k = key(v.get(start)?);
        let mut end = start + 1;
        while end < v.len() && key(&v[end]) == k {
            end += 1;
        }
        let run = &v[start..end];
        start = end;
        Some(run)
    })
}

/// A disjoint-set forest over corners.
struct Sets(Vec<u32>);

impl Sets {
    fn find(&mut self, mut x: u32) -> u32 {
        while self.0[x as usize] != x {
            let parent = self.0[self.0[x as usize] as usize];
            self.0[x as usize] = parent;
            x = parent;
        }
        x
    }
    fn union(&mut self, a: u32, b: u32) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b) as usize] = a.min(b);
        }
    }
}

fn format_point(p: DVec3) -> String {
    format!("({:.4}, {:.4}, {:.4})", p.x, p.y, p.z)
}

fn list_places(points: &[DVec3]) -> String {
    let mut s: Vec<String> = points.iter().take(LIST).map(|p| format_point(*p)).collect();
    if points.len() > LIST {
        s.push(format!("and {} more", points.len() - LIST));
    }
    s.join(", ")
}

/// Pairs the faces around each edge (twins), then gives every fan of faces around a vertex
/// (corners joined through twin edges) its own copy of the vertex. On an edge with more than
/// two faces the faces are paired by angle around the edge, neighbours with opposite
/// directions along it (two sheets touching along an edge come apart); the others become
/// boundary there. Returns the faces around each edge ([`edge_runs`]) when no face changed
/// (the usual case), so orienting need not sort them again.
fn make_manifold(mesh: &mut Mesh, warnings: &mut Vec<Warning>) -> Option<Vec<EdgeFace>> {
    let edges = edge_runs(&mesh.triangles);
    let mut sets = Sets((0..3 * mesh.triangles.len() as u32).collect());
    let mut edge_places = Vec::new();
    let mut on_bad_edge = std::collections::HashSet::new();
    for run in runs(&edges, |e| e.0) {
        let (a, b) = run[0].0;
        let around;
        let pairs = match run.len() {
            1 => continue,
            // The usual edge: the corners of its two faces at either end are joined, found
            // from the sides themselves (side k of a face runs from its corner k to k + 1).
            2 => {
                // Per face, its corners at a and at b, the side's start read once.
                let at = |(_, f, k): EdgeFace| {
                    let start = mesh.triangles[f as usize][k as usize];
                    let (here, next) = (3 * f + u32::from(k), 3 * f + [1, 2, 0][k as usize]);
                    let corner = |v: u32| if start == v { here } else { next };
                    (corner(a), corner(b))
                };
                let ((fa, fb), (ga, gb)) = (at(run[0]), at(run[1]));
                sets.union(fa, ga);
                sets.union(fb, gb);
                continue;
            }
            _ => {
                edge_places.push((mesh.positions[a as usize] + mesh.positions[b as usize]) / 2.0);
                on_bad_edge.extend([a, b]);
                around = pair_around_edge(mesh, run).0;
                &around[..]
            }
        };
        for &(f, g) in pairs {
            for v in [a, b] {
                sets.union(corner(mesh, f, v), corner(mesh, g, v));
            }
        }
    }
    let split = split_vertices(mesh, &mut sets);
    let pinched: Vec<DVec3> = split
        .iter()
        .filter(|v| !on_bad_edge.contains(v))
        .map(|&v| mesh.positions[v as usize])
        .collect();
    // Faces left unpaired on a non-manifold edge may still be tied to their old neighbours
    // around a vertex, so the split could not separate them: detach them outright.
    for _ in 0..if edge_places.is_empty() { 0 } else { 4 } {
        let edges = edge_runs(&mesh.triangles);
        let mut detached = false;
        for run in runs(&edges, |e| e.0).filter(|r| r.len() > 2) {
            let (a, b) = run[0].0;
            for f in pair_around_edge(mesh, run).1 {
                detach(mesh, f, [a, b]);
                detached = true;
            }
        }
        if !detached {
            break;
        }
    }
    if !edge_places.is_empty() {
        warnings.push(Warning::new(format!(
            "split {} non-manifold edges (more than two faces on one edge) at {}",
            edge_places.len(),
            list_places(&edge_places)
        )));
    }
    if !pinched.is_empty() {
        warnings.push(Warning::new(format!(
            "split {} non-manifold vertices (surfaces touching at a point) at {}",
            pinched.len(),
            list_places(&pinched)
        )));
    }
    // Faces change only where a vertex was split or a face detached (on a bad edge).
    (split.is_empty() && edge_places.is_empty()).then_some(edges)
}

/// The corner of face `f` at vertex `v`, as an index into the corner sets.
fn corner(mesh: &Mesh, f: u32, v: u32) -> u32 {
    let k = mesh.triangles[f as usize]
        .iter()
        .position(|&x| x == v)
        .unwrap_or(0);
    3 * f + k as u32
}

/// Pairs the faces on a non-manifold edge: sorted by angle around the edge, each face is
/// paired with its next neighbour when they run along the edge in opposite directions. Of the
/// two ways to start, the one whose pairs enclose solid (each pair's wedge lies behind the
/// faces' normals) wins, so two solids touching along an edge come apart as two solids.
/// Returns the pairs and the faces left over.
fn pair_around_edge(mesh: &Mesh, run: &[EdgeFace]) -> Pairing {
    let (a, b) = run[0].0;
    let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
    let axis = (pb - pa).try_normalize().unwrap_or(DVec3::X);
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    struct Around {
        angle: f64,
        face: u32,
        forward: bool,
        /// The face's normal points away from the wedge that follows it (counter-clockwise).
        solid_after: bool,
    }
    let mut around: Vec<Around> = run
        .iter()
        .map(|&(_, f, k)| {
            let t = mesh.triangles[f as usize];
            let third = t[(k as usize + 2) % 3];
            let w = mesh.positions[third as usize] - pa;
            let [p0, p1, p2] = mesh.corners(f as usize);
            let normal = (p1 - p0).cross(p2 - p0);
            Around {
                angle: w.dot(v).atan2(w.dot(u)),
                face: f,
                forward: t[k as usize] == a,
                solid_after: normal.dot(axis.cross(w)) < 0.0,
            }
        })
        .collect();
    around.sort_by(|x, y| x.angle.total_cmp(&y.angle).then(x.face.cmp(&y.face)));
    let n = around.len();
    let mut best: Option<(usize, Pairing)> = None;
    for start in 0..2.min(n) {
        let mut used = vec![false; n];
        let mut pairs = Vec::new();
        let mut solid = 0;
        for step in 0..n {
            let i = (start + step) % n;
            let j = (i + 1) % n;
            if !used[i] && !used[j] && i != j && around[i].forward != around[j].forward {
                used[i] = true;
                used[j] = true;
                pairs.push((around[i].face, around[j].face));
                solid += usize::from(around[i].solid_after);
            }
        }
        let left: Vec<u32> = (0..n)
            .filter(|&i| !used[i])
            .map(|i| around[i].face)
            .collect();
        let score = 2 * pairs.len() + usize::from(solid * 2 > pairs.len());
        if best.as_ref().is_none_or(|b| score > b.0) {
            best = Some((score, (pairs, left)));
        }
    }
    best.map(|b| b.1).unwrap_or_default()
}

/// Gives each set of corners of a vertex its own vertex (the first keeps the old index).
/// Returns the vertices that were split (once each).
fn split_vertices(mesh: &mut Mesh, sets: &mut Sets) -> Vec<u32> {
    let mut first_root: Vec<u32> = vec![u32::MAX; mesh.positions.len()];
    let mut copy_of_root: HashMap<u32, u32> = HashMap::new();
    let mut split = Vec::new();
    let mut was_split = vec![false; mesh.positions.len()];
    for f in 0..mesh.triangles.len() {
        for k in 0..3 {
            let v = mesh.triangles[f][k];
            let root = sets.find((3 * f + k) as u32);
            let first = &mut first_root[v as usize];
            if *first == u32::MAX {
                *first = root;
            } else if *first != root {
                let new = *copy_of_root.entry(root).or_insert_with(|| {
                    if !was_split[v as usize] {
                        was_split[v as usize] = true;
                        split.push(v);
                    }
                    mesh.positions.push(mesh.positions[v as usize]);
                    if let Some(c) = &mut mesh.vertex_colour {
                        c.push(c[v as usize]);
                    }
                    (mesh.positions.len() - 1) as u32
                });
                mesh.triangles[f][k] = new;
            }
        }
    }
    split
}

/// Gives face `f` fresh copies of the vertices `edge`.
fn detach(mesh: &mut Mesh, f: u32, edge: [u32; 2]) {
    for k in 0..3 {
        let v = mesh.triangles[f as usize][k];
        if edge.contains(&v) {
            mesh.positions.push(mesh.positions[v as usize]);
            if let Some(c) = &mut mesh.vertex_colour {
                c.push(c[v as usize]);
            }
            mesh.triangles[f as usize][k] = (mesh.positions.len() - 1) as u32;
        }
    }
}

/// Flips faces so that each connected component is consistently oriented, then turns closed
/// components (and open ones that clearly enclose a volume) outward. `edges`: the mesh's
/// [`edge_runs`], if already at hand.
fn orient(mesh: &mut Mesh, edges: Option<Vec<EdgeFace>>, warnings: &mut Vec<Warning>) {
    let nf = mesh.triangles.len();
    let edges = edges.unwrap_or_else(|| edge_runs(&mesh.triangles));
    // Neighbour across each edge: (face, same direction along the edge?).
    let mut twin = vec![[None::<(u32, bool)>; 3]; nf];
    let mut boundary = vec![false; nf];
    for run in runs(&edges, |e| e.0) {
        match run {
            [(_, f, k), (_, g, j)] => {
                let same = mesh.triangles[*f as usize][*k as usize]
                    == mesh.triangles[*g as usize][*j as usize];
                twin[*f as usize][*k as usize] = Some((*g, same));
                twin[*g as usize][*j as usize] = Some((*f, same));
            }
            _ => {
                for &(_, f, _) in run {
                    boundary[f as usize] = true;
                }
            }
        }
    }
    let mut flip = vec![false; nf];
    let mut component = vec![u32::MAX; nf];
    let mut components: Vec<Vec<u32>> = Vec::new();
    let mut non_orientable = 0;
    for seed in 0..nf {
        if component[seed] != u32::MAX {
            continue;
        }
        let id = components.len() as u32;
        // Breadth first: the component's faces, in the order they are met, are the queue.
        let mut faces = vec![seed as u32];
        component[seed] = id;
        let mut conflict = false;
        let mut head = 0;
        while let Some(&f) = faces.get(head) {
            head += 1;
            let f = f as usize;
            for &(g, same) in twin[f].iter().flatten() {
                // Opposite directions along a shared edge are consistent.
                let want = flip[f] ^ same;
                let g = g as usize;
                if component[g] == u32::MAX {
                    component[g] = id;
                    flip[g] = want;
                    faces.push(g as u32);
                } else if flip[g] != want {
                    conflict = true;
                }
            }
        }
        non_orientable += conflict as usize;
        components.push(faces);
    }
    for (f, &flipped) in flip.iter().enumerate() {
        if flipped {
            flip_face(mesh, f);
        }
    }
    for faces in &components {
        let closed = faces.iter().all(|&f| !boundary[f as usize]);
        let centre = faces
            .iter()
            .map(|&f| mesh.positions[mesh.triangles[f as usize][0] as usize])
            .sum::<DVec3>()
            / faces.len() as f64;
        let relative = |f: u32| mesh.corners(f as usize).map(|p| p - centre);
        let volume: f64 = faces
            .iter()
            .map(|&f| {
                let [a, b, c] = relative(f);
                a.dot(b.cross(c)) / 6.0
            })
            .fold(0.0, |sum, v| sum + v);
        // A sphere encloses 0.094 × area^1.5; an open surface with a few holes still
        // encloses a clear volume, a sheet none to speak of. (The area is only needed for an
        // open part turned inward.)
        let encloses = || {
            let area: f64 = faces
                .iter()
                .map(|&f| {
                    let [a, b, c] = relative(f);
                    0.5 * (b - a).cross(c - a).length()
                })
                .fold(0.0, |sum, v| sum + v);
            volume.abs() > 0.01 * area.powf(1.5)
        };
        if volume < 0.0 && (closed || encloses()) {
            for &f in faces {
                flip_face(mesh, f as usize);
            }
        }
    }
    if non_orientable > 0 {
        warnings.push(Warning::new(format!(
            "{non_orientable} connected parts cannot be oriented consistently (like a Möbius \
             strip); their faces keep mixed orientations"
        )));
    }
}

fn flip_face(mesh: &mut Mesh, f: usize) {
    mesh.triangles[f].swap(1, 2);
    if let Some(uv) = &mut mesh.corner_uv {
        uv[f].swap(1, 2);
    }
}

/// Drops vertices no face uses, keeping the order of the rest.
fn drop_unused(mesh: &mut Mesh) {
    let mut map = vec![u32::MAX; mesh.positions.len()];
    for t in &mesh.triangles {
        for &v in t {
            map[v as usize] = 0;
        }
    }
    let mut next = 0u32;
    for m in map.iter_mut() {
        if *m == 0 {
            *m = next;
            next += 1;
        }
    }
    // Every vertex used (the usual case): the map is the identity.
    if next as usize == mesh.positions.len() {
        return;
    }
    let keep = |i: &usize| map[*i] != u32::MAX;
    mesh.positions = (0..mesh.positions.len())
        .filter(keep)
        .map(|i| mesh.positions[i])
        .collect();
    if let Some(c) = &mesh.vertex_colour {
        mesh.vertex_colour = Some((0..c.len()).filter(keep).map(|i| c[i]).collect());
    }
    for t in &mut mesh.triangles {
        *t = t.map(|v| map[v as usize]);
    }
}

/// Topology counts of a mesh, for tests (behind the `fixtures` feature).
#[cfg(any(test, feature = "fixtures"))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshStats {
    pub vertices: usize,
    pub faces: usize,
    /// Edges with exactly one face.
    pub boundary_edges: usize,
    /// Edges with more than two faces.
    pub non_manifold_edges: usize,
    /// Closed loops of boundary edges.
    pub boundary_loops: usize,
    /// Edge-connected components.
    pub components: usize,
}

#[cfg(any(test, feature = "fixtures"))]
impl Mesh {
    /// Counts vertices, faces, boundary edges and loops, non-manifold edges and components.
    pub fn stats(&self) -> MeshStats {
        let edges = edge_runs(&self.triangles);
        let mut boundary: Vec<(u32, u32)> = Vec::new();
        let mut non_manifold = 0;
        let mut sets = Sets((0..self.triangles.len() as u32).collect());
        for run in runs(&edges, |e| e.0) {
            match run.len() {
                1 => boundary.push(run[0].0),
                2 => {}
                _ => non_manifold += 1,
            }
            for w in run.windows(2) {
                sets.union(w[0].1, w[1].1);
            }
        }
        let components = (0..self.triangles.len() as u32)
            .filter(|&f| sets.find(f) == f)
            .count();
        // Boundary loops: components of the graph of boundary edges.
        let mut ids: HashMap<u32, u32> = HashMap::new();
        for &(a, b) in &boundary {
            for v in [a, b] {
                let n = ids.len() as u32;
                ids.entry(v).or_insert(n);
            }
        }
        let mut loops = Sets((0..ids.len() as u32).collect());
        for &(a, b) in &boundary {
            loops.union(ids[&a], ids[&b]);
        }
        let boundary_loops = (0..ids.len() as u32)
            .filter(|&v| loops.find(v) == v)
            .count();
        MeshStats {
            vertices: self.positions.len(),
            faces: self.triangles.len(),
            boundary_edges: boundary.len(),
            non_manifold_edges: non_manifold,
            boundary_loops,
            components,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weld's rule, by brute force: each vertex joins the earlier representative within
    /// the tolerance (in a neighbouring cell) that is first by cell, then by index.
    fn weld_map_by_rule(positions: &[DVec3], tol: f64, lo: DVec3, by_cell: bool) -> Vec<u32> {
        let cell = |p: DVec3| {
            let c = ((p - lo) / tol).floor();
            (c.x as i64, c.y as i64, c.z as i64)
        };
        let mut reps: Vec<u32> = Vec::new();
        let mut map = Vec::new();
        for (i, &p) in positions.iter().enumerate() {
            let (x, y, z) = cell(p);
            let found = (0..reps.len())
                .filter(|&r| {
                    let q = positions[reps[r] as usize];
                    let (a, b, c) = cell(q);
                    (a - x).abs() <= 1
                        && (b - y).abs() <= 1
                        && (c - z).abs() <= 1
                        && q.distance(p) <= tol
                })
                .min_by_key(|&r| {
                    let c = cell(positions[reps[r] as usize]);
                    (if by_cell { c } else { (0, 0, 0) }, r)
                });
            map.push(match found {
                Some(r) => r as u32,
                None => {
                    reps.push(i as u32);
                    (reps.len() - 1) as u32
                }
            });
        }
        map
    }

    #[test]
    fn welding_joins_the_first_representative_in_cell_order() {
        // Clusters of points about a tolerance apart, so that a vertex often has several
        // representatives within reach, in different cells.
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut positions = vec![DVec3::ZERO, DVec3::ONE];
        let tol = WELD_TOLERANCE * 3f64.sqrt();
        for _ in 0..60 {
            let centre = DVec3::new(next(), next(), next());
            for _ in 0..12 {
                let jitter = DVec3::new(next(), next(), next()) - 0.5;
                positions.push(centre + jitter * 3.0 * tol);
            }
        }
        let (map, welded, lo, tol) = welded_by_the_rule(&positions);
        // The points are close enough for the order of the cells to matter.
        assert_ne!(map, weld_map_by_rule(&positions, tol, lo, false));
        let reps = map.iter().max().unwrap() + 1;
        assert!((reps as usize) < positions.len() * 2 / 3, "{reps}");
        assert_eq!(welded.positions.len(), reps as usize);
    }

    /// Welds `positions` (three at a time a face) and checks each face's vertices against the
    /// rule's; returns the rule's map, the welded mesh, its lowest corner and tolerance.
    fn welded_by_the_rule(positions: &[DVec3]) -> (Vec<u32>, Mesh, DVec3, f64) {
        let n = positions.len() as u32;
        let mesh = Mesh {
            triangles: (0..n / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
            positions: positions.to_vec(),
            ..Mesh::default()
        };
        let (lo, _) = mesh.bounds();
        let tol = WELD_TOLERANCE * diagonal(&mesh);
        let map = weld_map_by_rule(positions, tol, lo, true);
        let welded = weld(mesh.clone());
        for (t, tri) in mesh.triangles.iter().enumerate() {
            assert_eq!(welded.triangles[t], tri.map(|v| map[v as usize]));
        }
        (map, welded, lo, tol)
    }

    #[test]
    fn welding_a_flat_grid_follows_the_rule() {
        // Every vertex of a grid on the plane x = 0 (all at one x, in rows at one y and
        // columns at one z), each written twice, the second a little off or a tolerance away.
        let mut positions = Vec::new();
        for k in 0..3 {
            for (i, j) in (0..30).flat_map(|i| (0..30).map(move |j| (i, j))) {
                let off = [0.0, 3e-7, 1.5e-6][k] * (1 + (i * j) % 3) as f64;
                positions.push(DVec3::new(0.0, i as f64 / 29.0 + off, j as f64 / 29.0));
            }
        }
        let (_, welded, _, _) = welded_by_the_rule(&positions);
        assert!(welded.positions.len() < positions.len(), "nothing welded");
    }
}
