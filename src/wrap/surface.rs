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
    /// Adjacency: the neighbours of `v` are `nbr[r[0]..r[1]]` for `r = nbr_range[v]`, sorted
    /// (each list has room for two entries per triangle round its vertex, and some left unused).
    nbr_range: Vec<[u32; 2]>,
    nbr: Vec<u32>,
    /// CSR vertex to triangles.
    tri_start: Vec<u32>,
    tri: Vec<u32>,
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
        let mut boundary: Vec<u32> = boundary.iter().copied().filter(|&v| v < n).collect();
        let max_sq = if max_len.is_finite() && max_len > 0.0 {
            max_len * max_len
        } else {
            f64::INFINITY
        };
        let Finished {
            triangles,
            count,
            area: vertex_area,
            longest,
        } = refine(&mut positions, triangles, finite, &mut boundary, max_sq);
        let max_edge = longest.sqrt();
        let nv = positions.len();
        // Vertex to triangles by counting (the counts came with the triangles): each list in
        // triangle order. Beside each entry, the triangle's two other corners in its winding,
        // so the adjacency below reads them in order instead of looking the triangle up.
        let mut tri_start = Vec::with_capacity(nv + 1);
        tri_start.push(0u32);
        let mut sum = 0;
        tri_start.extend(count.iter().map(|&c| {
            sum += c;
            sum
        }));
        let mut fill = count;
        fill.copy_from_slice(&tri_start[..nv]);
        let mut tri = vec![0u32; 3 * triangles.len()];
        let mut others = vec![[0u32; 2]; 3 * triangles.len()];
        for (ti, t) in triangles.iter().enumerate() {
            for (v, o) in [
                (t[0], [t[1], t[2]]),
                (t[1], [t[2], t[0]]),
                (t[2], [t[0], t[1]]),
            ] {
                let f = &mut fill[v as usize];
                tri[*f as usize] = ti as u32;
                others[*f as usize] = o;
                *f += 1;
            }
        }
        let Adjacency { nbr_range, nbr } = Adjacency::new(&tri_start, &others);

        Surface {
            positions,
            triangles,
            boundary,
            vertex_area,
            max_edge,
            nbr_range,
            nbr,
            tri_start,
            tri,
        }
    }

    pub fn neighbours(&self, v: u32) -> &[u32] {
        let [lo, hi] = self.nbr_range[v as usize];
        &self.nbr[lo as usize..hi as usize]
    }

    pub fn triangles_of(&self, v: u32) -> &[u32] {
        &self.tri[self.tri_start[v as usize] as usize..self.tri_start[v as usize + 1] as usize]
    }
}

/// Vertex adjacency, built by counting (no sort at all).
struct Adjacency {
    nbr_range: Vec<[u32; 2]>,
    nbr: Vec<u32>,
}

impl Adjacency {
    /// From the triangles round each vertex: `others[tri_start[v]..tri_start[v + 1]]` holds, for
    /// each triangle round `v`, its two other corners.
    #[inline(never)]
    fn new(tri_start: &[u32], others: &[[u32; 2]]) -> Adjacency {
        let nv = tri_start.len() - 1;
        // Going through the vertices in order and appending each to the lists of the other
        // corners of its triangles fills every list in ascending order, repeats side by side
        // (a list gets `b` once for each triangle it shares with `b`): sorted without sorting.
        // A repeat is the list's last entry, so it is dropped as it comes: every entry is
        // written where the list's next one goes, and the list only grows past it when it is
        // no repeat (a branch on that mispredicted about every third time). A repeat written
        // stays within the list's room: a list gets two entries per triangle round its vertex,
        // so while a repeat is still to come, fewer than that have been kept. Each list stays
        // in its room (closing the gaps would cost a pass over every list); while filling, a
        // list's range holds where its next entry goes and the last entry it got.
        let mut nbr_range: Vec<[u32; 2]> =
            tri_start[..nv].iter().map(|&s| [2 * s, u32::MAX]).collect();
        let mut nbr = vec![0u32; 2 * others.len()];
        for b in 0..nv {
            let v = b as u32;
            for pq in &others[tri_start[b] as usize..tri_start[b + 1] as usize] {
                for &a in pq {
                    let c = &mut nbr_range[a as usize];
                    nbr[c[0] as usize] = v;
                    c[0] += (c[1] != v) as u32;
                    c[1] = v;
                }
            }
        }
        for (r, &s) in nbr_range.iter_mut().zip(tri_start) {
            *r = [2 * s, r[0]];
        }
        Adjacency { nbr_range, nbr }
    }
}

/// The key of an undirected edge: the smaller vertex in the high half.
fn edge_key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    ((lo as u64) << 32) | hi as u64
}

/// Numbers the midpoints of a pass's long edges in the order of their keys, by counting:
/// the edges are put in lists by their smaller corner (a counting sort over the corners'
/// range), each list (a vertex's few long edges) is sorted by the larger corner by insertion,
/// and the lists are read in order. Cheaper than sorting the keys: one counting pass, not one
/// per byte that varies. Its buffers are kept from pass to pass.
#[derive(Default)]
struct Numbering {
    /// Where each smaller corner's list ends, once filled.
    end: Vec<u32>,
    /// The edges by smaller corner: the larger corner and the place.
    by_lo: Vec<[u32; 2]>,
}

impl Numbering {
    /// For the long edges `long` (`[smaller corner, larger corner, place in long]`), lists the
    /// distinct edges' keys in `split`, ascending, and replaces each edge's place by `base` plus
    /// the place of its key there.
    fn number(&mut self, long: &mut [[u32; 3]], base: u32, split: &mut Vec<u64>) {
        split.clear();
        let (lo_min, lo_max) = long
            .iter()
            .fold((u32::MAX, 0), |(a, b), e| (a.min(e[0]), b.max(e[0])));
        if long.is_empty() {
            return;
        }
        let span = (lo_max - lo_min) as usize + 1;
        let end = &mut self.end;
        end.clear();
        end.resize(span, 0);
        for e in long.iter() {
            end[(e[0] - lo_min) as usize] += 1;
        }
        // Each list's start, then (each entry moving its list's cursor on) each list's end.
        let mut sum = 0;
        for c in end.iter_mut() {
            let here = *c;
            *c = sum;
            sum += here;
        }
        let by_lo = &mut self.by_lo;
        by_lo.clear();
        by_lo.resize(long.len(), [0; 2]);
        for e in long.iter() {
            let c = &mut end[(e[0] - lo_min) as usize];
            by_lo[*c as usize] = [e[1], e[2]];
            *c += 1;
        }
        let mut begin = 0;
        for (i, &stop) in end.iter().enumerate() {
            // Most corners in the range have no long edge.
            if stop as usize == begin {
                continue;
            }
            let list = &mut by_lo[begin..stop as usize];
            begin = stop as usize;
            for k in 1..list.len() {
                let x = list[k];
                let mut j = k;
                while j > 0 && list[j - 1][0] > x[0] {
                    list[j] = list[j - 1];
                    j -= 1;
                }
                list[j] = x;
            }
            let lo = lo_min as u64 + i as u64;
            let mut last = u32::MAX;
            for &[hi, place] in list.iter() {
                if hi != last {
                    split.push((lo << 32) | hi as u64);
                    last = hi;
                }
                long[place as usize][2] = base + split.len() as u32 - 1;
            }
        }
    }
}

/// A triangle measured: which of its edges (`t[i]`–`t[i + 1]`, bit `i`) are longer than
/// `sqrt(max_sq)`, the longest one's squared length, and the two sides from its first corner
/// (a finished triangle's area comes from them, so its corners are read once).
struct Measured {
    mask: u8,
    longest: f64,
    ab: DVec3,
    ac: DVec3,
}

#[inline(always)]
fn measure(p: &[DVec3], t: [u32; 3], max_sq: f64) -> Measured {
    measure_corners(p[t[0] as usize], p[t[1] as usize], p[t[2] as usize], max_sq)
}

/// [`measure`] of the triangle with corners `a`, `b`, `c`.
#[inline(always)]
fn measure_corners(a: DVec3, b: DVec3, c: DVec3, max_sq: f64) -> Measured {
    let (ab, ac) = (b - a, c - a);
    // Each squared length has the bits `distance_squared` gives either way round (a difference
    // taken the other way only changes its components' signs).
    let l2 = [
        ab.length_squared(),
        (c - b).length_squared(),
        ac.length_squared(),
    ];
    let mut mask = 0;
    let mut longest: f64 = 0.0;
    for (i, &l) in l2.iter().enumerate() {
        if l > max_sq {
            mask |= 1 << i;
        }
        longest = longest.max(l);
    }
    Measured {
        mask,
        longest,
        ab,
        ac,
    }
}

/// The triangles the refinement has finished, in their final order, and what is tallied per
/// vertex as each is finished (in that order, so every sum comes out as a later pass over the
/// triangles would make it, without that pass reading the positions again).
struct Finished {
    triangles: Vec<[u32; 3]>,
    /// How many triangles are round each vertex.
    count: Vec<u32>,
    /// A third of the area of every triangle round each vertex.
    area: Vec<f64>,
    /// The squared length of the longest edge.
    longest: f64,
}

impl Finished {
    /// Finishes `t`, measured as `m`.
    #[inline(always)]
    fn push(&mut self, t: [u32; 3], m: &Measured) {
        self.longest = self.longest.max(m.longest);
        let third = m.ab.cross(m.ac).length() / 6.0;
        for v in t {
            self.count[v as usize] += 1;
            self.area[v as usize] += third;
        }
        self.triangles.push(t);
    }
}

/// Splits every edge longer than `sqrt(max_sq)` at its midpoint, pass after pass, keeping the
/// mesh conforming (a triangle with one, two or three split edges becomes two, three or four)
/// and the winding of every triangle. The boundary loop gets the midpoints of its split edges.
/// Of the `input` triangles, those with a corner out of range or repeated are dropped, and
/// (unless every position is `finite`) those with a corner not finite.
/// A triangle whose edges are all short is never looked at again (both triangles of a long
/// edge have it), so a few long fan edges cost passes over their own triangles only.
/// Each triangle's edges are measured as the triangle is made, so no pass over the edges is
/// needed after.
#[inline(never)]
fn refine(
    positions: &mut Vec<DVec3>,
    input: &[[u32; 3]],
    finite: bool,
    boundary: &mut Vec<u32>,
    max_sq: f64,
) -> Finished {
    // Room for the triangles splitting adds (growing the list copies it).
    // Sized for the vertices as they come (with room for the midpoints, as the positions).
    let mut done = Finished {
        triangles: Vec::with_capacity(2 * input.len()),
        count: Vec::with_capacity(positions.capacity()),
        area: Vec::with_capacity(positions.capacity()),
        longest: 0.0,
    };
    done.count.resize(positions.len(), 0);
    done.area.resize(positions.len(), 0.0);
    // The triangles still to split, with the mask of their long edges. (Room for all of them
    // up front, and for four children each in `next`, saved copying but raised the peak memory
    // of a 500 mm Spot at 3 mm rows by 5.5 MB: the lists grow as they are filled.)
    let mut active: Vec<([u32; 3], u8)> = Vec::new();
    for &t in input {
        let [a, b, c] = t;
        // Looking the corners up checks their range; then no flag is branched on alone.
        let (Some(&pa), Some(&pb), Some(&pc)) = (
            positions.get(a as usize),
            positions.get(b as usize),
            positions.get(c as usize),
        ) else {
            continue;
        };
        if (a == b) | (b == c) | (c == a)
            || !(finite || pa.is_finite() && pb.is_finite() && pc.is_finite())
        {
            continue;
        }
        match measure_corners(pa, pb, pc, max_sq) {
            m if m.mask == 0 => done.push(t, &m),
            m => active.push((t, m.mask)),
        }
    }
    // The split edges, sorted, and the long edges of the active triangles (their corners,
    // smaller first, and their place in the list, which the numbering replaces by the
    // midpoint's number): each midpoint is numbered by its edge's place among the split edges,
    // with no search.
    let mut split: Vec<u64> = Vec::new();
    let mut long: Vec<[u32; 3]> = Vec::new();
    let mut numbering = Numbering::default();
    let mut next: Vec<([u32; 3], u8)> = Vec::new();
    // Each pass halves the longest edge; 40 passes cover any ratio of sizes a float holds.
    for _ in 0..40 {
        if active.is_empty() {
            break;
        }
        long.clear();
        long.reserve(3 * active.len());
        for &(t, mask) in &active {
            for i in 0..3 {
                if mask & (1 << i) != 0 {
                    let (a, b) = (t[i], t[(i + 1) % 3]);
                    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                    long.push([lo, hi, long.len() as u32]);
                }
            }
        }
        let base = positions.len() as u32;
        numbering.number(&mut long, base, &mut split);
        if done.triangles.len() + active.len() + 3 * split.len() > MAX_TRIANGLES {
            break;
        }
        positions.reserve(split.len());
        for &k in &split {
            let (a, b) = ((k >> 32) as usize, (k & 0xffff_ffff) as usize);
            positions.push(0.5 * (positions[a] + positions[b]));
        }
        done.count.resize(positions.len(), 0);
        done.area.resize(positions.len(), 0.0);
        // Only a long edge can have been split (every long edge of an active triangle was).
        let mid = |a: u32, b: u32| -> Option<u32> {
            split
                .binary_search(&edge_key(a, b))
                .ok()
                .map(|i| base + i as u32)
        };
        next.clear();
        done.triangles.reserve(active.len() * 2);
        // The long edges come in the order of the triangles, each one's in the order of its edges.
        let mut long_mids = long.iter().map(|e| e[2]);
        for &(v, mask) in &active {
            let mut mid_of = |i: usize| {
                if mask & (1 << i) != 0 {
                    long_mids.next()
                } else {
                    None
                }
            };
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
                match measure(positions, t, max_sq) {
                    m if m.mask == 0 => done.push(t, &m),
                    m => next.push((t, m.mask)),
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
        done.push(t, &measure(positions, t, max_sq));
    }
    done
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn midpoints_are_numbered_in_the_order_of_their_keys() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut numbering = Numbering::default();
        for len in [0, 1, 5, 64, 100, 1000, 5000] {
            // Edges among 300 vertices (many repeated), as a pass lists them.
            let long: Vec<[u32; 3]> = (0..len)
                .map(|place| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    let (a, b) = ((x % 300) as u32, ((x >> 20) % 299) as u32);
                    let b = if b >= a { b + 1 } else { b };
                    [a.min(b), a.max(b), place as u32]
                })
                .collect();
            let mut keys: Vec<u64> = long.iter().map(|e| edge_key(e[0], e[1])).collect();
            keys.sort_unstable();
            keys.dedup();
            let mut numbered = long.clone();
            let mut split = Vec::new();
            numbering.number(&mut numbered, 1000, &mut split);
            assert_eq!(split, keys, "{len} edges");
            for (e, n) in long.iter().zip(&numbered) {
                let k = keys.binary_search(&edge_key(e[0], e[1])).unwrap();
                assert_eq!(n[..2], e[..2]);
                assert_eq!(n[2], 1000 + k as u32);
            }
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
            assert!(s.neighbours(a).contains(&b) && s.neighbours(b).contains(&a));
        }
    }
}
