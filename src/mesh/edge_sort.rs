//! Every (edge, face) of a triangle list in the order of its undirected edge, built in linear
//! time by counting sorts on the edge's vertices. Mesh cleaning and segmentation both need it
//! (written once here).

/// One entry per side of every triangle, made by `entry(lo, hi, face, side)` (side `k` runs
/// from corner `k` to corner `k + 1`; `lo` is the smaller of its vertices, `hi` the larger), in
/// the order of the sides' edges: by smaller vertex, then larger, then face and side. That is
/// the order of sorting the whole list, provided an entry orders as those four do.
///
/// Two stable counting sorts of the sides (by the larger vertex, then by the smaller): no
/// comparisons. Sorting each smaller vertex's few entries instead cost Spot 1.0 M instructions
/// and 18.6 k mispredictions (an insertion sort's every step is a guess).
pub(crate) fn by_edge<T>(triangles: &[[u32; 3]], entry: impl Fn(u32, u32, u32, u8) -> T) -> Vec<T> {
    let vertices = triangles
        .iter()
        .flatten()
        .max()
        .map_or(0, |&v| v as usize + 1);
    let edges = |t: &[u32; 3]| {
        [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])].map(|(a, b)| (a.min(b), a.max(b)))
    };
    // Per vertex, where its sides (by larger vertex, and by smaller) begin: counted one
    // place on, then summed.
    let mut larger = vec![0u32; vertices + 1];
    let mut smaller = vec![0u32; vertices + 1];
    for t in triangles {
        for (lo, hi) in edges(t) {
            larger[hi as usize + 1] += 1;
            smaller[lo as usize + 1] += 1;
        }
    }
    for v in 1..=vertices {
        larger[v] += larger[v - 1];
        smaller[v] += smaller[v - 1];
    }
    // Sides as (lo, hi, 4 × face + side): a mesh has fewer than 2^30 triangles (their corners
    // alone would fill 12 GB).
    let sides = 3 * triangles.len();
    let mut by_larger = vec![[0u32; 3]; sides];
    for (f, t) in (0u32..).zip(triangles) {
        for (k, (lo, hi)) in (0..).zip(edges(t)) {
            let slot = &mut larger[hi as usize];
            by_larger[*slot as usize] = [lo, hi, 4 * f + k];
            *slot += 1;
        }
    }
    let mut order = vec![[0u32; 3]; sides];
    for &side in &by_larger {
        let slot = &mut smaller[side[0] as usize];
        order[*slot as usize] = side;
        *slot += 1;
    }
    order
        .iter()
        .map(|&[lo, hi, s]| entry(lo, hi, s >> 2, (s & 3) as u8))
        .collect()
}

/// The entries of [`by_edge`] grouped by their edge's smaller vertex only (a counting sort;
/// within a group in triangle order), and where each group starts: vertex `v`'s entries are
/// `entries[start[v]..start[v + 1]]`.
pub(crate) fn by_smaller_vertex<T: Copy + Default>(
    triangles: &[[u32; 3]],
    entry: impl Fn(u32, u32, u32, u8) -> T,
) -> (Vec<u32>, Vec<T>) {
    let vertices = triangles
        .iter()
        .flatten()
        .max()
        .map_or(0, |&v| v as usize + 1);
    let mut start = vec![0u32; vertices + 1];
    for t in triangles {
        for k in 0..3 {
            start[t[k].min(t[(k + 1) % 3]) as usize + 1] += 1;
        }
    }
    for v in 0..vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut entries = vec![T::default(); 3 * triangles.len()];
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3u8 {
            let (a, b) = (t[k as usize], t[(k as usize + 1) % 3]);
            let slot = &mut fill[a.min(b) as usize];
            entries[*slot as usize] = entry(a, b, f as u32, k);
            *slot += 1;
        }
    }
    (start, entries)
}

#[cfg(test)]
mod tests {
    use super::by_edge;

    type Entry = ((u32, u32), u32, u8);

    fn entry(a: u32, b: u32, f: u32, k: u8) -> Entry {
        ((a.min(b), a.max(b)), f, k)
    }

    /// What `by_edge` must equal: every side's entry, the whole list sorted.
    fn full_sort(tris: &[[u32; 3]]) -> Vec<Entry> {
        let mut all = Vec::new();
        for (f, t) in tris.iter().enumerate() {
            for k in 0..3u8 {
                all.push(entry(t[k as usize], t[(k as usize + 1) % 3], f as u32, k));
            }
        }
        all.sort_unstable();
        all
    }

    #[test]
    fn the_order_is_that_of_a_full_sort() {
        let tris = [[0, 1, 2], [2, 1, 3], [3, 4, 2], [4, 0, 2], [5, 3, 1]];
        assert_eq!(by_edge(&tris, entry), full_sort(&tris));
    }

    #[test]
    fn the_order_is_that_of_a_full_sort_on_random_meshes() {
        let mut seed = 99u64;
        let mut next = |n: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) % n) as u32
        };
        for size in [1, 5, 40, 300] {
            // Repeated vertices and repeated faces included.
            let tris: Vec<[u32; 3]> = (0..size)
                .map(|_| [next(size / 2 + 3), next(size / 2 + 3), next(size / 2 + 3)])
                .collect();
            assert_eq!(by_edge(&tris, entry), full_sort(&tris));
        }
    }
}
