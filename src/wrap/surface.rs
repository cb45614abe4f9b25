//! The surface the contours are traced on: a patch's triangles, refined so that no edge is much
//! longer than a fraction of a row, with the adjacency the wrapping walks over.

use glam::DVec3;

/// Refinement stops once the mesh has this many triangles, however coarse it still is: a guard
/// against absurd stitch sizes, not a limit any real patch reaches.
const MAX_TRIANGLES: usize = 4_000_000;

/// A triangle mesh with vertex adjacency, its edges numbered, and the outer boundary loop.
pub(crate) struct Surface {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    /// The outer boundary as vertex indices, in the patch's order, refined edges included.
    pub boundary: Vec<u32>,
    /// A third of the area of every triangle around each vertex.
    pub vertex_area: Vec<f64>,
    /// Longest edge after refinement.
    pub max_edge: f64,
    /// CSR adjacency: the neighbours of `v` are `nbr[nbr_start[v]..nbr_start[v + 1]]`, sorted.
    /// The edge from `a` to a larger `b` is numbered by the place of `b` in `nbr`.
    nbr_start: Vec<u32>,
    nbr: Vec<u32>,
    /// CSR vertex to triangles.
    tri_start: Vec<u32>,
    tri: Vec<u32>,
    pub edge_count: usize,
}

impl Surface {
    /// Builds the surface from a patch's positions, triangles and outer boundary, splitting every
    /// edge longer than `max_len` (repeatedly, halving) so iso-lines interpolated linearly along
    /// edges stay close to the true ones. Triangles with an out-of-range or repeated corner are
    /// dropped; boundary indices out of range are dropped.
    pub fn new(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        boundary: &[u32],
        max_len: f64,
    ) -> Surface {
        let n = positions.len() as u32;
        // Room for the midpoints the refinement adds (growing the list copies it).
        let mut kept = Vec::with_capacity(2 * positions.len());
        kept.extend_from_slice(positions);
        let mut positions = kept;
        // Nearly always every position is finite: then no corner needs looking at.
        let finite = positions.iter().all(|p| p.is_finite());
        let mut kept = Vec::with_capacity(triangles.len());
        for &t in triangles {
            let [a, b, c] = t;
            if a < n
                && b < n
                && c < n
                && a != b
                && b != c
                && c != a
                && (finite || t.iter().all(|&v| positions[v as usize].is_finite()))
            {
                kept.push(t);
            }
        }
        let mut triangles = kept;
        let mut boundary: Vec<u32> = boundary.iter().copied().filter(|&v| v < n).collect();
        let max_sq = if max_len.is_finite() && max_len > 0.0 {
            max_len * max_len
        } else {
            f64::INFINITY
        };
        let max_edge = refine(&mut positions, &mut triangles, &mut boundary, max_sq).sqrt();
        let nv = positions.len();
        let mut tri_start = vec![0u32; nv + 1];
        for t in &triangles {
            for &v in t {
                tri_start[v as usize + 1] += 1;
            }
        }
        for i in 0..nv {
            tri_start[i + 1] += tri_start[i];
        }
        let mut fill = tri_start.clone();
        let mut tri = vec![0u32; triangles.len() * 3];
        let mut vertex_area = vec![0.0; nv];
        for (ti, t) in triangles.iter().enumerate() {
            let (a, b, c) = (
                positions[t[0] as usize],
                positions[t[1] as usize],
                positions[t[2] as usize],
            );
            let third = (b - a).cross(c - a).length() / 6.0;
            for &v in t {
                tri[fill[v as usize] as usize] = ti as u32;
                fill[v as usize] += 1;
                vertex_area[v as usize] += third;
            }
        }
        let Adjacency {
            nbr_start,
            nbr,
            edge_count,
        } = Adjacency::new(&triangles, &tri_start, &tri);

        Surface {
            positions,
            triangles,
            boundary,
            vertex_area,
            max_edge,
            nbr_start,
            nbr,
            tri_start,
            tri,
            edge_count: edge_count as usize,
        }
    }

    pub fn neighbours(&self, v: u32) -> &[u32] {
        &self.nbr[self.nbr_start[v as usize] as usize..self.nbr_start[v as usize + 1] as usize]
    }

    pub fn triangles_of(&self, v: u32) -> &[u32] {
        &self.tri[self.tri_start[v as usize] as usize..self.tri_start[v as usize + 1] as usize]
    }

    /// The index of the edge between `a` and `b`, if they are neighbours.
    pub fn edge(&self, a: u32, b: u32) -> Option<u32> {
        let (a, b) = if a < b { (a, b) } else { (b, a) };
        let lo = self.nbr_start[a as usize] as usize;
        let hi = self.nbr_start[a as usize + 1] as usize;
        // A list is a handful long: a scan beats halving.
        self.nbr[lo..hi]
            .iter()
            .position(|&x| x == b)
            .map(|k| (lo + k) as u32)
    }
}

/// Vertex adjacency in CSR form, built by counting (no sort at all). Every undirected edge is
/// numbered by its place in the smaller vertex's list.
struct Adjacency {
    nbr_start: Vec<u32>,
    nbr: Vec<u32>,
    edge_count: u32,
}

impl Adjacency {
    /// From the triangles and the triangles round each vertex (`tri[tri_start[v]..]`).
    #[inline(never)]
    fn new(triangles: &[[u32; 3]], tri_start: &[u32], tri: &[u32]) -> Adjacency {
        let nv = tri_start.len() - 1;
        // Each vertex's list with repeats: the two other corners of every triangle round it.
        // Going through the vertices in order and appending each to the lists of the other
        // corners of its triangles fills every list in ascending order, repeats side by side
        // (a list gets `b` once for each triangle it shares with `b`): sorted without sorting,
        // then compacted.
        let mut fill: Vec<u32> = tri_start[..nv].iter().map(|&s| 2 * s).collect();
        let mut sorted = vec![0u32; 2 * tri.len()];
        for b in 0..nv {
            let v = b as u32;
            for &t in &tri[tri_start[b] as usize..tri_start[b + 1] as usize] {
                let [x, y, z] = triangles[t as usize];
                let (p, q) = if x == v {
                    (y, z)
                } else if y == v {
                    (z, x)
                } else {
                    (x, y)
                };
                for a in [p, q] {
                    let f = &mut fill[a as usize];
                    sorted[*f as usize] = v;
                    *f += 1;
                }
            }
        }
        let mut nbr_start = vec![0u32; nv + 1];
        let mut nbr = Vec::with_capacity(tri.len() + nv);
        for v in 0..nv {
            let mut last = u32::MAX;
            for &u in &sorted[2 * tri_start[v] as usize..2 * tri_start[v + 1] as usize] {
                if u != last {
                    nbr.push(u);
                    last = u;
                }
            }
            nbr_start[v + 1] = nbr.len() as u32;
        }
        let edge_count = nbr.len() as u32;
        Adjacency {
            nbr_start,
            nbr,
            edge_count,
        }
    }
}

/// The key of an undirected edge: the smaller vertex in the high half.
fn edge_key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    ((lo as u64) << 32) | hi as u64
}

/// Sorts `items` by `key` ascending (as `sort_unstable_by_key` does, but stable), a byte at
/// a time from the lowest, passing over the bytes every key has alike (edge keys of a mesh
/// of fewer than 65 536 vertices differ in four). `scratch` is working space.
fn radix_sort<T: Copy + Default>(
    items: &mut Vec<T>,
    scratch: &mut Vec<T>,
    key: impl Fn(&T) -> u64,
) {
    if items.len() < 64 {
        items.sort_unstable_by_key(|x| key(x));
        return;
    }
    let (mut any, mut all) = (0u64, u64::MAX);
    for x in items.iter() {
        let k = key(x);
        any |= k;
        all &= k;
    }
    let varying = any ^ all;
    scratch.clear();
    scratch.resize(items.len(), T::default());
    for shift in (0..64).step_by(8) {
        if (varying >> shift) & 0xff == 0 {
            continue;
        }
        let mut count = [0usize; 256];
        for x in items.iter() {
            count[((key(x) >> shift) & 0xff) as usize] += 1;
        }
        let mut sum = 0;
        for c in count.iter_mut() {
            let here = *c;
            *c = sum;
            sum += here;
        }
        for x in items.iter() {
            let slot = &mut count[((key(x) >> shift) & 0xff) as usize];
            scratch[*slot] = *x;
            *slot += 1;
        }
        std::mem::swap(items, scratch);
    }
}

/// Which of a triangle's edges (`t[i]`–`t[i + 1]`, bit `i`) are longer than `sqrt(max_sq)`,
/// and the longest one's squared length.
#[inline(always)]
fn long_edges(p: &[DVec3], t: [u32; 3], max_sq: f64) -> (u8, f64) {
    let mut mask = 0;
    let mut longest: f64 = 0.0;
    for i in 0..3 {
        let l2 = p[t[i] as usize].distance_squared(p[t[(i + 1) % 3] as usize]);
        if l2 > max_sq {
            mask |= 1 << i;
        }
        longest = longest.max(l2);
    }
    (mask, longest)
}

/// Splits every edge longer than `sqrt(max_sq)` at its midpoint, pass after pass, keeping the
/// mesh conforming (a triangle with one, two or three split edges becomes two, three or four)
/// and the winding of every triangle. The boundary loop gets the midpoints of its split edges.
/// A triangle whose edges are all short is never looked at again (both triangles of a long
/// edge have it), so a few long fan edges cost passes over their own triangles only.
/// Returns the squared length of the longest edge of the refined mesh (each of its triangles'
/// edges is measured as the triangle is made, so no pass over the edges is needed after).
#[inline(never)]
fn refine(
    positions: &mut Vec<DVec3>,
    triangles: &mut Vec<[u32; 3]>,
    boundary: &mut Vec<u32>,
    max_sq: f64,
) -> f64 {
    let mut longest: f64 = 0.0;
    // The triangles still to split, with the mask of their long edges.
    let mut active: Vec<([u32; 3], u8)> = Vec::new();
    // Room for the triangles splitting adds (growing the list copies it).
    let mut done: Vec<[u32; 3]> = Vec::with_capacity(2 * triangles.len());
    for &t in triangles.iter() {
        match long_edges(positions, t, max_sq) {
            (0, l2) => {
                longest = longest.max(l2);
                done.push(t);
            }
            (mask, _) => active.push((t, mask)),
        }
    }
    *triangles = done;
    // The split edges, sorted, and the long edges of the active triangles (the key and the
    // place `3 * triangle + edge`) sorted by key: each one's midpoint is numbered by its key's
    // place among the split edges, with no search.
    let mut split: Vec<u64> = Vec::new();
    let mut long: Vec<(u64, u32)> = Vec::new();
    let mut sorting: Vec<(u64, u32)> = Vec::new();
    let mut mids: Vec<u32> = Vec::new();
    let mut next: Vec<([u32; 3], u8)> = Vec::new();
    // Each pass halves the longest edge; 40 passes cover any ratio of sizes a float holds.
    for _ in 0..40 {
        if active.is_empty() {
            break;
        }
        long.clear();
        for (ti, &(t, mask)) in active.iter().enumerate() {
            for i in 0..3 {
                if mask & (1 << i) != 0 {
                    long.push((edge_key(t[i], t[(i + 1) % 3]), (3 * ti + i) as u32));
                }
            }
        }
        radix_sort(&mut long, &mut sorting, |&(k, _)| k);
        let base = positions.len() as u32;
        split.clear();
        mids.clear();
        mids.resize(3 * active.len(), u32::MAX);
        for &(k, place) in &long {
            if split.last() != Some(&k) {
                split.push(k);
            }
            mids[place as usize] = base + split.len() as u32 - 1;
        }
        if triangles.len() + active.len() + 3 * split.len() > MAX_TRIANGLES {
            break;
        }
        positions.reserve(split.len());
        for &k in &split {
            let (a, b) = ((k >> 32) as usize, (k & 0xffff_ffff) as usize);
            positions.push(0.5 * (positions[a] + positions[b]));
        }
        // Only a long edge can have been split (every long edge of an active triangle was).
        let mid = |a: u32, b: u32| -> Option<u32> {
            split
                .binary_search(&edge_key(a, b))
                .ok()
                .map(|i| base + i as u32)
        };
        next.clear();
        triangles.reserve(active.len() * 2);
        for (ti, &(v, mask)) in active.iter().enumerate() {
            let mid_of = |i: usize| (mask & (1 << i) != 0).then(|| mids[3 * ti + i]);
            // Not `[0, 1, 2].map`: that calls the closure through a function per corner.
            let m = [mid_of(0), mid_of(1), mid_of(2)];
            let mut out = [[0u32; 3]; 4];
            let count = match m.iter().filter(|x| x.is_some()).count() {
                0 => {
                    out[0] = v;
                    1
                }
                1 => {
                    let i = m.iter().position(|x| x.is_some()).unwrap_or(0);
                    let r = [v[i], v[(i + 1) % 3], v[(i + 2) % 3]];
                    let m01 = m[i].unwrap_or(r[0]);
                    out[0] = [r[0], m01, r[2]];
                    out[1] = [m01, r[1], r[2]];
                    2
                }
                2 => {
                    // Rotate so the unsplit edge is (r2, r0).
                    let i = m.iter().position(|x| x.is_none()).unwrap_or(0);
                    let r = [v[(i + 1) % 3], v[(i + 2) % 3], v[i]];
                    let m01 = m[(i + 1) % 3].unwrap_or(r[0]);
                    let m12 = m[(i + 2) % 3].unwrap_or(r[1]);
                    out[0] = [m01, r[1], m12];
                    let p = |x: u32| positions[x as usize];
                    if p(r[0]).distance_squared(p(m12)) < p(m01).distance_squared(p(r[2])) {
                        out[1] = [r[0], m01, m12];
                        out[2] = [r[0], m12, r[2]];
                    } else {
                        out[1] = [r[0], m01, r[2]];
                        out[2] = [m01, m12, r[2]];
                    }
                    3
                }
                _ => {
                    let (m01, m12, m20) = (
                        m[0].unwrap_or(v[0]),
                        m[1].unwrap_or(v[1]),
                        m[2].unwrap_or(v[2]),
                    );
                    out[0] = [v[0], m01, m20];
                    out[1] = [m01, v[1], m12];
                    out[2] = [m20, m12, v[2]];
                    out[3] = [m01, m12, m20];
                    4
                }
            };
            for &t in &out[..count] {
                match long_edges(positions, t, max_sq) {
                    (0, l2) => {
                        longest = longest.max(l2);
                        triangles.push(t);
                    }
                    (mask, _) => next.push((t, mask)),
                }
            }
        }
        std::mem::swap(&mut active, &mut next);
        if boundary.len() >= 2 {
            let mut refined = Vec::with_capacity(boundary.len() * 2);
            for i in 0..boundary.len() {
                let (a, b) = (boundary[i], boundary[(i + 1) % boundary.len()]);
                refined.push(a);
                let long = positions[a as usize].distance_squared(positions[b as usize]) > max_sq;
                if let Some(m) = long.then(|| mid(a, b)).flatten() {
                    refined.push(m);
                }
            }
            *boundary = refined;
        }
    }
    // Whatever the guard left unrefined stays as it is.
    for &(t, _) in &active {
        longest = longest.max(long_edges(positions, t, max_sq).1);
        triangles.push(t);
    }
    longest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radix_sort_sorts_as_sort_unstable() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for len in [0, 5, 63, 64, 100, 1000, 5000] {
            let keys: Vec<u64> = (0..len)
                .map(|i| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    match i % 3 {
                        0 => x & 0x0000_ffff_0000_ffff,
                        1 => x & 0x0f0f,
                        _ => x,
                    }
                })
                .collect();
            let mut expected = keys.clone();
            expected.sort_unstable();
            let mut sorted = keys;
            radix_sort(&mut sorted, &mut Vec::new(), |&k| k);
            assert_eq!(sorted, expected, "{len} keys");
        }
    }

    #[test]
    fn refinement_splits_long_edges_and_keeps_the_boundary() {
        let positions = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(4.0, 0.0, 0.0),
            DVec3::new(0.0, 4.0, 0.0),
        ];
        let s = Surface::new(&positions, &[[0, 1, 2]], &[0, 1, 2], 1.0);
        assert!(s.max_edge <= 1.0 + 1e-12, "{}", s.max_edge);
        let area: f64 = s.vertex_area.iter().sum();
        assert!((area - 8.0).abs() < 1e-9);
        // Every triangle keeps the winding (normal +z).
        for t in &s.triangles {
            let [a, b, c] = t.map(|v| s.positions[v as usize]);
            assert!((b - a).cross(c - a).z > 0.0);
        }
        // The boundary is a loop of boundary edges with length 4 + 4 + 4√2.
        let len: f64 = (0..s.boundary.len())
            .map(|i| {
                let a = s.positions[s.boundary[i] as usize];
                let b = s.positions[s.boundary[(i + 1) % s.boundary.len()] as usize];
                a.distance(b)
            })
            .sum();
        assert!((len - (8.0 + 4.0 * 2f64.sqrt())).abs() < 1e-9, "{len}");
        for i in 0..s.boundary.len() {
            let (a, b) = (s.boundary[i], s.boundary[(i + 1) % s.boundary.len()]);
            assert!(s.edge(a, b).is_some());
        }
    }
}
