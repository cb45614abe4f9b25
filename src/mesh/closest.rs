//! Nearest point on a triangle surface: a uniform grid over the triangles' bounding boxes.
//!
//! Used wherever something must be laid back on the surface: snapping seam points, sampling the
//! model's paint under a stitch, measuring how far a stuffed shape is from the model.
//! Hand-written rather than a BVH crate because the queries are simple (point → nearest
//! triangle with barycentrics) and a flat grid in CSR form is small, fast to build and has no
//! dependencies.

use glam::DVec3;

/// The nearest surface point to a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The triangle the point lies on.
    pub triangle: u32,
    /// Barycentric coordinates of `point` in that triangle (sum to 1).
    pub bary: [f64; 3],
    pub point: DVec3,
    pub distance: f64,
}

/// A spatial index over a triangle mesh for nearest-point queries.
#[derive(Clone, Debug)]
pub struct SurfaceIndex {
    /// The corners of the listed triangles, in the order of their numbers.
    corners: Vec<[DVec3; 3]>,
    /// The number of each listed triangle in the mesh, when not all are listed ([`around`]);
    /// empty when every triangle is (then `corners[t]` is triangle `t`'s).
    ///
    /// [`around`]: SurfaceIndex::around
    numbers: Vec<u32>,
    /// How many triangles the mesh has with all their corners (all indexed by `new`).
    indexed: usize,
    origin: DVec3,
    cell: f64,
    dims: [usize; 3],
    /// The lowest and highest cell (in each coordinate) of the block of cells whose triangles
    /// are listed: every cell, but in an index made [`around`](SurfaceIndex::around) points.
    listed: [[usize; 3]; 2],
    /// The bounding box (lowest and highest corner) of each listed triangle, as `corners`:
    /// a search tests a triangle's box before the triangle, tens of times a query (working it
    /// out from the corners each time was a sixth of the search's instructions).
    boxes: Vec<[DVec3; 2]>,
    /// CSR layout: triangles of cell `c` are `items[starts[c]..starts[c + 1]]` (indices into
    /// `corners`).
    starts: Vec<u32>,
    items: Vec<u32>,
}

/// The corners of triangle `t`, if they all exist.
fn corners_of(positions: &[DVec3], t: &[u32; 3]) -> Option<[DVec3; 3]> {
    Some([
        *positions.get(t[0] as usize)?,
        *positions.get(t[1] as usize)?,
        *positions.get(t[2] as usize)?,
    ])
}

/// The cells where a search must look are not all listed (an index made
/// [`around`](SurfaceIndex::around) points was asked about a point too far from them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unlisted;

impl SurfaceIndex {
    /// Builds the index. Triangles referring to missing vertices are skipped.
    pub fn new(positions: &[DVec3], triangles: &[[u32; 3]]) -> SurfaceIndex {
        SurfaceIndex::build(positions, triangles, None)
    }

    /// An index of the same grid as [`SurfaceIndex::new`]'s that lists only the triangles of
    /// the cells within `rings` cells of the box round `points`: for a few points, far cheaper
    /// to build. [`closest_listed`](SurfaceIndex::closest_listed) answers as the whole index
    /// would (the same cells searched in the same order, the same triangles in each), or says
    /// that it cannot.
    pub fn around(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        points: &[DVec3],
        rings: usize,
    ) -> SurfaceIndex {
        SurfaceIndex::build(positions, triangles, Some((points, rings)))
    }

    fn build(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        around: Option<(&[DVec3], usize)>,
    ) -> SurfaceIndex {
        let corners_of = |t: &[u32; 3]| corners_of(positions, t);
        let all_present = triangles
            .iter()
            .flatten()
            .all(|&v| (v as usize) < positions.len());
        // The triangles indexed (those whose corners exist), numbered in order.
        let mut corners: Vec<[DVec3; 3]> = Vec::new();
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        let mut extent_sum = 0.0;
        let mut count = 0usize;
        let mut measure = |c: &[DVec3; 3]| {
            let (tlo, thi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
            lo = lo.min(tlo);
            hi = hi.max(thi);
            extent_sum += (thi - tlo).max_element();
            count += 1;
        };
        if around.is_none() && all_present {
            // The usual case, collected at its exact size.
            corners = triangles
                .iter()
                .map(|t| t.map(|v| positions[v as usize]))
                .collect();
            corners.iter().for_each(&mut measure);
        } else if around.is_none() {
            corners = triangles.iter().filter_map(corners_of).collect();
            corners.iter().for_each(&mut measure);
        } else {
            // Only measured here; the listed ones are kept below.
            triangles
                .iter()
                .filter_map(corners_of)
                .for_each(|c| measure(&c));
        }
        if count == 0 {
            lo = DVec3::ZERO;
            hi = DVec3::ZERO;
        }
        let size = (hi - lo).max(DVec3::splat(1e-12));
        // Cells about twice the mean triangle size keep a few triangles per cell; never more
        // than ~4 cells per triangle in all, so memory stays linear.
        let mean = extent_sum / count.max(1) as f64;
        let mut cell = (2.0 * mean).max(size.max_element() / 512.0).max(1e-12);
        let budget = 4.0 * count.max(1) as f64 + 64.0;
        while (size.x / cell + 1.0) * (size.y / cell + 1.0) * (size.z / cell + 1.0) > budget {
            cell *= 1.25;
        }
        let dims = [
            (size.x / cell) as usize + 1,
            (size.y / cell) as usize + 1,
            (size.z / cell) as usize + 1,
        ];
        let mut index = SurfaceIndex {
            corners,
            numbers: Vec::new(),
            indexed: count,
            origin: lo,
            cell,
            dims,
            listed: [[0; 3], dims.map(|d| d - 1)],
            boxes: Vec::new(),
            starts: Vec::new(),
            items: Vec::new(),
        };
        if let Some((points, rings)) = around {
            index.list_around(positions, triangles, points, rings);
        }
        index.fill();
        index
    }

    /// Narrows the listed block to the cells within `rings` of the box round `points` and
    /// keeps the triangles whose boxes may reach it (the others can list in none of its cells).
    fn list_around(
        &mut self,
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        points: &[DVec3],
        rings: usize,
    ) {
        let finite = || points.iter().filter(|p| p.is_finite());
        let (plo, phi) = finite().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        if plo.cmpgt(phi).any() {
            // No point to search round: nothing is listed.
            self.listed = [self.dims, [0; 3]];
            return;
        }
        let (a, b) = (self.cell_of(plo), self.cell_of(phi));
        let low = a.map(|c| c.saturating_sub(rings));
        let high = [0, 1, 2].map(|k| (b[k] + rings).min(self.dims[k] - 1));
        self.listed = [low, high];
        // The block's box, a cell wider all round than rounding in `cell_of` could need.
        let box_lo = self.origin + DVec3::from_array(low.map(|c| c as f64 - 1.0)) * self.cell;
        let box_hi = self.origin + DVec3::from_array(high.map(|c| c as f64 + 2.0)) * self.cell;
        let mut numbers = Vec::new();
        let mut corners = Vec::new();
        for (t, tri) in triangles.iter().enumerate() {
            let Some(c) = corners_of(positions, tri) else {
                continue;
            };
            let (tlo, thi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
            if tlo.cmple(box_hi).all() && thi.cmpge(box_lo).all() {
                numbers.push(t as u32);
                corners.push(c);
            }
        }
        self.numbers = numbers;
        self.corners = corners;
    }

    fn fill(&mut self) {
        let [low, high] = self.listed;
        // Cells are numbered within the listed block (the whole grid, but for an index made
        // round some points).
        let dims = self.block_dims();
        let ncells = dims[0] * dims[1] * dims[2];
        let mut counts = vec![0u32; ncells + 1];
        // Each triangle's cells within the listed block (an empty range when none).
        self.boxes = self
            .corners
            .iter()
            .map(|c| [c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2])])
            .collect();
        let ranges: Vec<([usize; 3], [usize; 3])> = self
            .boxes
            .iter()
            .map(|&[lo, hi]| {
                let (lo, hi) = (self.cell_of(lo), self.cell_of(hi));
                let (lo, hi) = (
                    [0, 1, 2].map(|k| lo[k].max(low[k])),
                    [0, 1, 2].map(|k| hi[k].min(high[k])),
                );
                // Numbered within the block; a triangle beside the block has no cell in it.
                if (0..3).all(|k| lo[k] <= hi[k]) {
                    (
                        [0, 1, 2].map(|k| lo[k] - low[k]),
                        [0, 1, 2].map(|k| hi[k] - low[k]),
                    )
                } else {
                    ([1; 3], [0; 3])
                }
            })
            .collect();
        // Generic rather than `dyn`, so that each use is inlined (it runs for every cell of
        // every triangle, twice).
        fn for_cells(
            dims: [usize; 3],
            (lo, hi): ([usize; 3], [usize; 3]),
            mut f: impl FnMut(usize),
        ) {
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        f(x + dims[0] * (y + dims[1] * z));
                    }
                }
            }
        }
        for r in &ranges {
            for_cells(dims, *r, |c| counts[c + 1] += 1);
        }
        for i in 0..ncells {
            counts[i + 1] += counts[i];
        }
        let mut next = counts.clone();
        let mut items = vec![0u32; counts[ncells] as usize];
        for (t, r) in ranges.iter().enumerate() {
            for_cells(dims, *r, |c| {
                items[next[c] as usize] = t as u32;
                next[c] += 1;
            });
        }
        self.starts = counts;
        self.items = items;
    }

    /// How many cells the listed block has along each axis (none when it is empty).
    fn block_dims(&self) -> [usize; 3] {
        let [low, high] = self.listed;
        [0, 1, 2].map(|k| (high[k] + 1).saturating_sub(low[k]))
    }

    fn cell_of(&self, p: DVec3) -> [usize; 3] {
        let q = (p - self.origin) / self.cell;
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
        [
            clamp(q.x, self.dims[0]),
            clamp(q.y, self.dims[1]),
            clamp(q.z, self.dims[2]),
        ]
    }

    /// Number of triangles indexed (those with all their corners; in an index made
    /// [`around`](SurfaceIndex::around) points, not all of them are listed).
    pub fn len(&self) -> usize {
        self.indexed
    }

    pub fn is_empty(&self) -> bool {
        self.indexed == 0
    }

    /// The nearest surface point to `p`, or `None` for an empty mesh or a non-finite `p`.
    pub fn closest(&self, p: DVec3) -> Option<Hit> {
        self.closest_within(p, f64::INFINITY)
    }

    /// The nearest surface point to `p` if it lies within `reach` of `p` (the same point as
    /// [`closest`](Self::closest) then), else `None`. Searches only the cells within `reach`,
    /// so asking whether a far point is near the surface costs little.
    pub fn closest_within(&self, p: DVec3, reach: f64) -> Option<Hit> {
        // A whole index lists every cell.
        self.search(p, reach).unwrap_or(None)
    }

    /// [`closest`](SurfaceIndex::closest) from an index made [`around`](SurfaceIndex::around)
    /// points: the same answer, or [`Unlisted`] when it would need cells the index does not
    /// list.
    pub fn closest_listed(&self, p: DVec3) -> Result<Option<Hit>, Unlisted> {
        self.search(p, f64::INFINITY)
    }

    /// [`closest_within`](SurfaceIndex::closest_within), or [`Unlisted`] as soon as the block
    /// of cells searched so far would grow past the listed block.
    fn search(&self, p: DVec3, reach: f64) -> Result<Option<Hit>, Unlisted> {
        if self.indexed == 0 || !p.is_finite() || reach.is_nan() || reach < 0.0 {
            return Ok(None);
        }
        let grid_hi = self.origin
            + DVec3::new(
                self.dims[0] as f64,
                self.dims[1] as f64,
                self.dims[2] as f64,
            ) * self.cell;
        // Every triangle lies inside the grid's box: a point farther from it is near none.
        let outside = (self.origin - p).max(p - grid_hi).max(DVec3::ZERO);
        if outside.length() > reach {
            return Ok(None);
        }
        let mut best: Option<Hit> = None;
        let offer = |t: usize, best: &mut Option<Hit>| {
            let (point, bary) = closest_on_triangle(p, &self.corners[t]);
            let distance = point.distance(p);
            if best.is_none_or(|b| distance < b.distance) {
                *best = Some(Hit {
                    triangle: self.numbers.get(t).copied().unwrap_or(t as u32),
                    bary,
                    point,
                    distance,
                });
            }
        };
        // A point farther outside the grid's box than the box is wide would search every ring
        // of cells, each block of them anew (a hand-edited stitch at 1e38 mm kept `simulate`
        // going for minutes): every triangle is looked at once instead. (Only where every cell
        // is listed; a tie may go to another triangle, at the same distance.)
        let whole = self.listed == [[0; 3], self.dims.map(|d| d - 1)];
        if whole && outside.length() > (grid_hi - self.origin).length() {
            for t in 0..self.corners.len() {
                offer(t, &mut best);
            }
            return Ok(best.filter(|b| b.distance <= reach));
        }
        let centre = self.cell_of(p);
        let block = self.block_dims();
        let max_ring = self.dims.iter().copied().max().unwrap_or(1);
        for ring in 0..=max_ring {
            let lo = centre.map(|c| c.saturating_sub(ring));
            let hi = [0, 1, 2].map(|a| (centre[a] + ring).min(self.dims[a] - 1));
            if (0..3).any(|a| lo[a] < self.listed[0][a] || hi[a] > self.listed[1][a]) {
                return Err(Unlisted);
            }
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        let on_shell = [x, y, z]
                            .iter()
                            .zip(centre)
                            .any(|(&v, c)| v.abs_diff(c) == ring);
                        if !on_shell {
                            continue;
                        }
                        // A cell whose box is farther than the best so far holds no nearer
                        // point (a triangle is listed in every cell its box touches, so its
                        // nearest point to `p` lies in a cell at most that far). The margin,
                        // far above rounding, keeps the answer the full search's, ties and all.
                        if let Some(b) = best {
                            let cell_lo =
                                self.origin + DVec3::new(x as f64, y as f64, z as f64) * self.cell;
                            let gap = (cell_lo - p)
                                .max(p - (cell_lo + DVec3::splat(self.cell)))
                                .max(DVec3::ZERO);
                            let bound = b.distance + 1e-6 * self.cell;
                            if gap.length_squared() > bound * bound {
                                continue;
                            }
                        }
                        let [bx, by, _] = block;
                        let [x0, y0, z0] = self.listed[0];
                        let c = (x - x0) + bx * ((y - y0) + by * (z - z0));
                        for &t in &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
                        {
                            // The same test for the triangle's own box: a cell holds triangles
                            // reaching far beyond it, most of them farther than the best.
                            if let Some(b) = best {
                                let [lo, hi] = self.boxes[t as usize];
                                let gap = (lo - p).max(p - hi).max(DVec3::ZERO);
                                let bound = b.distance + 1e-6 * self.cell;
                                if gap.length_squared() > bound * bound {
                                    continue;
                                }
                            }
                            offer(t as usize, &mut best);
                        }
                    }
                }
            }
            // Everything not yet searched lies outside the searched block of cells, at least
            // `margin` away: stop when the best so far (or the reach) is no farther.
            let block_lo =
                self.origin + DVec3::new(lo[0] as f64, lo[1] as f64, lo[2] as f64) * self.cell;
            let block_hi = self.origin
                + DVec3::new(hi[0] as f64 + 1.0, hi[1] as f64 + 1.0, hi[2] as f64 + 1.0)
                    * self.cell;
            let mut margin = f64::INFINITY;
            for a in 0..3 {
                if lo[a] > 0 {
                    margin = margin.min(p[a] - block_lo[a]);
                }
                if hi[a] < self.dims[a] - 1 {
                    margin = margin.min(block_hi[a] - p[a]);
                }
            }
            if best.map_or(reach, |b| b.distance.min(reach)) <= margin {
                break;
            }
        }
        Ok(best.filter(|b| b.distance <= reach))
    }
}

/// The point of triangle `t` nearest to `p`, with its barycentric coordinates
/// (Ericson, *Real-Time Collision Detection*, §5.1.5).
pub fn closest_on_triangle(p: DVec3, t: &[DVec3; 3]) -> (DVec3, [f64; 3]) {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        // d1 - d3 = |ab|², zero only when a and b coincide (then a is as near as any).
        let v = if d1 - d3 > 0.0 { d1 / (d1 - d3) } else { 0.0 };
        return (a + ab * v, [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = if d2 - d6 > 0.0 { d2 / (d2 - d6) } else { 0.0 };
        return (a + ac * w, [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let span = (d4 - d3) + (d5 - d6);
        let w = if span > 0.0 { (d4 - d3) / span } else { 0.0 };
        return (b + (c - b) * w, [0.0, 1.0 - w, w]);
    }
    let denom = va + vb + vc;
    if denom.abs() < f64::MIN_POSITIVE {
        // A degenerate (zero-area) triangle: fall back to its first corner.
        return (a, [1.0, 0.0, 0.0]);
    }
    let (v, w) = (vb / denom, vc / denom);
    (a + ab * v + ac * w, [1.0 - v - w, v, w])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_with_two_corners_in_one_place_is_a_segment_not_nan() {
        let t = [DVec3::ZERO, DVec3::ZERO, DVec3::X];
        for p in [
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::new(-1.0, 0.2, 0.0),
            DVec3::Y,
        ] {
            let (q, bary) = closest_on_triangle(p, &t);
            assert!(
                q.is_finite() && bary.iter().all(|b| b.is_finite()),
                "{p}: {q}"
            );
            assert!((q.y).abs() < 1e-12 && q.x >= 0.0 && q.x <= 1.0, "{p}: {q}");
        }
        let t = [DVec3::X, DVec3::ZERO, DVec3::ZERO];
        let (q, _) = closest_on_triangle(DVec3::new(0.5, 1.0, 0.0), &t);
        assert!(q.distance(DVec3::new(0.5, 0.0, 0.0)) < 1e-12, "{q}");
    }

    /// A unit icosahedron-ish test surface: a subdivided octahedron projected to a sphere.
    fn sphere(levels: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let mut pos = vec![
            DVec3::X,
            -DVec3::X,
            DVec3::Y,
            -DVec3::Y,
            DVec3::Z,
            -DVec3::Z,
        ];
        let mut tris: Vec<[u32; 3]> = vec![
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        for _ in 0..levels {
            let mut next = Vec::new();
            let mut mid = std::collections::HashMap::new();
            let mut midpoint = |a: u32, b: u32, pos: &mut Vec<DVec3>| {
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    pos.push(((pos[a as usize] + pos[b as usize]) * 0.5).normalize());
                    pos.len() as u32 - 1
                })
            };
            for [a, b, c] in tris {
                let (ab, bc, ca) = (
                    midpoint(a, b, &mut pos),
                    midpoint(b, c, &mut pos),
                    midpoint(c, a, &mut pos),
                );
                next.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
            }
            tris = next;
        }
        (pos, tris)
    }

    fn brute(p: DVec3, pos: &[DVec3], tris: &[[u32; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                let c = [pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]];
                closest_on_triangle(p, &c).0.distance(p)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn agrees_with_brute_force_inside_and_far_outside() {
        let (pos, tris) = sphere(3);
        let index = SurfaceIndex::new(&pos, &tris);
        for i in 0..200 {
            let t = i as f64 * 0.731;
            let dir = DVec3::new(t.sin() * (2.0 * t).cos(), t.cos(), (3.0 * t).sin()).normalize();
            // (Far beyond the sphere, each triangle is looked at once: up to f32's limit, as a
            // hand-edited project's stitch may be.)
            let r = [0.0, 0.3, 0.97, 1.0, 1.4, 5.0, 40.0, 3e38][i % 8];
            let p = dir * r;
            let hit = index.closest(p).unwrap();
            assert!(
                (hit.distance - brute(p, &pos, &tris)).abs() < 1e-12 * (1.0 + r),
                "query {p}"
            );
            let [a, b, c] = tris[hit.triangle as usize].map(|v| pos[v as usize]);
            let from_bary = a * hit.bary[0] + b * hit.bary[1] + c * hit.bary[2];
            assert!(from_bary.distance(hit.point) < 1e-12);
        }
    }

    #[test]
    fn within_a_reach_is_the_nearest_point_or_none() {
        let (pos, tris) = sphere(3);
        let index = SurfaceIndex::new(&pos, &tris);
        for i in 0..200 {
            let t = i as f64 * 0.731;
            let dir = DVec3::new(t.sin() * (2.0 * t).cos(), t.cos(), (3.0 * t).sin()).normalize();
            let p = dir * [0.0, 0.3, 0.9, 0.97, 1.0, 1.1, 1.4, 5.0][i % 8];
            let nearest = brute(p, &pos, &tris);
            for reach in [0.0, 0.01, 0.05, 0.2, 0.5, 1.0, 10.0] {
                match index.closest_within(p, reach) {
                    Some(hit) => {
                        assert!(hit.distance <= reach, "query {p} reach {reach}");
                        assert!((hit.distance - nearest).abs() < 1e-12, "query {p}");
                    }
                    None => assert!(nearest > reach, "query {p} reach {reach}"),
                }
            }
        }
    }

    #[test]
    fn an_index_round_some_points_answers_as_the_whole_one() {
        let (pos, tris) = sphere(3);
        let whole = SurfaceIndex::new(&pos, &tris);
        let mut answered = 0;
        for (k, around) in [
            vec![DVec3::new(0.9, 0.3, 0.1), DVec3::new(0.8, 0.5, 0.0)],
            vec![DVec3::new(-0.2, -0.95, 0.3)],
            vec![DVec3::splat(3.0)],
            vec![],
        ]
        .into_iter()
        .enumerate()
        {
            let near = SurfaceIndex::around(&pos, &tris, &around, k);
            assert_eq!(near.len(), whole.len());
            for i in 0..300 {
                let t = i as f64 * 0.731;
                let dir =
                    DVec3::new(t.sin() * (2.0 * t).cos(), t.cos(), (3.0 * t).sin()).normalize();
                // Points on and off the sphere, and the points themselves moved a little.
                let p = match around.get(i % 3) {
                    Some(&q) if i % 2 == 0 => q + dir * 0.02 * (i % 5) as f64,
                    _ => dir * [0.0, 0.9, 1.0, 1.3][i % 4],
                };
                if let Ok(hit) = near.closest_listed(p) {
                    assert_eq!(hit, whole.closest(p), "query {p}");
                    answered += 1;
                }
            }
            // Every point near the surface it was made round is answered (one far off
            // searches more rings than it lists).
            for &q in around.iter().filter(|q| q.length() < 1.1) {
                assert_eq!(near.closest_listed(q), Ok(whole.closest(q)));
            }
        }
        assert!(answered > 100, "{answered}");
    }

    #[test]
    fn empty_mesh_and_nan_give_none() {
        let index = SurfaceIndex::new(&[], &[]);
        assert!(index.closest(DVec3::ZERO).is_none());
        let (pos, tris) = sphere(1);
        let index = SurfaceIndex::new(&pos, &tris);
        assert!(index.closest(DVec3::NAN).is_none());
    }
}
