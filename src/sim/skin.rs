//! The knitted toy as a mesh: a vertex per stitch, links with the pattern's rest lengths, and
//! triangles between neighbouring rounds (for normals).

use std::collections::HashSet;

use glam::DVec3;

use crate::pattern::{PatchPattern, Start};
use crate::project::Project;

/// The links made so far, by their ends (smaller first).
type Seen = HashSet<(u32, u32), foldhash::fast::FixedState>;

/// A link that resists stretching past `rest`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    pub a: u32,
    pub b: u32,
    pub rest: f64,
}

/// The skin of the stuffed toy. Vertices `0..stitches` are the project's stitches in order
/// (patch, round, stitch); after them come helper vertices (magic ring centres, chain stitches).
#[derive(Clone, Debug, Default)]
pub struct Skin {
    pub positions: Vec<DVec3>,
    /// The patch (index into `project.patches`) of every vertex.
    pub vertex_patch: Vec<u32>,
    pub stitches: usize,
    pub links: Vec<Link>,
    /// Outward-facing triangles between rounds, used for normals.
    pub triangles: Vec<[u32; 3]>,
}

/// One side of a strip between two rounds: vertices in order around the round, each with the
/// centre of the span of loops it occupies, as a fraction of the round (0..1).
struct Side {
    vertex: Vec<u32>,
    param: Vec<f64>,
    /// Loops in the round (to turn a fraction back into stitch widths).
    loops: f64,
}

/// Builds the skin of `project`: every patch's stitch mesh, joined along the seams.
pub fn skin(project: &Project) -> Skin {
    let w = project.settings.stitch_width_mm;
    let h = project.settings.row_height_mm;
    let mut skin = Skin::default();
    let mut firsts = Vec::new();
    for (p, patch) in project.patches.iter().enumerate() {
        firsts.push(skin.positions.len());
        for st in patch.rounds.iter().flat_map(|r| &r.stitches) {
            skin.positions.push(DVec3::from(st.pos.map(f64::from)));
            skin.vertex_patch.push(p as u32);
        }
    }
    skin.stitches = skin.positions.len();
    let mut seen = Seen::default();
    let mut marks = Vec::new();
    for (p, patch) in project.patches.iter().enumerate() {
        let tri_start = skin.triangles.len();
        patch_strips(&mut skin, &mut seen, patch, p, firsts[p], w, h);
        orient_patch(&mut skin, tri_start, &mut marks, p as u32 + 1);
    }
    sew(&mut skin, &mut seen, project, &firsts, h);
    skin
}

fn add_link(skin: &mut Skin, seen: &mut Seen, a: u32, b: u32, rest: f64) {
    if a != b && seen.insert((a.min(b), a.max(b))) {
        skin.links.push(Link { a, b, rest });
    }
}

fn patch_strips(
    skin: &mut Skin,
    seen: &mut Seen,
    patch: &PatchPattern,
    p: usize,
    first: usize,
    w: f64,
    h: f64,
) {
    let Some(round1) = patch.rounds.first() else {
        return;
    };
    // The start: a magic ring pulled tight to a point, or the chain's stitches.
    let mut lower = match &patch.start {
        Start::MagicRing => {
            let n = round1.stitches.len().max(1) as f64;
            let centre = round1
                .stitches
                .iter()
                .map(|s| DVec3::from(s.pos.map(f64::from)))
                .sum::<DVec3>()
                / n;
            let v = push_helper(skin, centre, p);
            Side {
                vertex: vec![v],
                param: vec![0.0],
                loops: 1.0,
            }
        }
        Start::Chain { base, path } => {
            let base = (*base).max(1) as usize;
            let chain_len = base.div_ceil(2);
            let pts: Vec<DVec3> = path.iter().map(|q| DVec3::from(q.map(f64::from))).collect();
            let verts: Vec<u32> = (0..chain_len)
                .map(|i| {
                    let pos = sample_polyline(&pts, i as f64 / (chain_len.max(2) - 1) as f64);
                    push_helper(skin, pos, p)
                })
                .collect();
            for pair in verts.windows(2) {
                add_link(skin, seen, pair[0], pair[1], w);
            }
            // Loop l of the chain: along one side and back along the other.
            let vertex = (0..base)
                .map(|l| {
                    verts[if l < chain_len {
                        l
                    } else {
                        (2 * chain_len - 1 - l).min(chain_len - 1)
                    }]
                })
                .collect();
            let param = (0..base).map(|l| (l as f64 + 0.5) / base as f64).collect();
            Side {
                vertex,
                param,
                loops: base as f64,
            }
        }
    };
    let mut next = first as u32;
    for round in &patch.rounds {
        let n = round.stitches.len();
        let vertex: Vec<u32> = (0..n as u32).map(|i| next + i).collect();
        next += n as u32;
        // Along the round: neighbours one stitch width per loop apart.
        if n >= 2 {
            for i in 0..n {
                let j = (i + 1) % n;
                if n == 2 && j == 0 {
                    break;
                }
                let rest = w * f64::from(round.stitches[i].makes + round.stitches[j].makes) * 0.5;
                add_link(skin, seen, vertex[i], vertex[j], rest);
            }
        }
        // Where each stitch sits among the loops of the round below it is worked into.
        let consumed: u32 = round.stitches.iter().map(|s| s.into).sum();
        let upper_param: Vec<f64> = if consumed == 0 {
            (0..n).map(|i| (i as f64 + 0.5) / n.max(1) as f64).collect()
        } else {
            let mut at = 0.0;
            round
                .stitches
                .iter()
                .map(|s| {
                    let c = (at + f64::from(s.into) * 0.5) / f64::from(consumed);
                    at += f64::from(s.into);
                    c
                })
                .collect()
        };
        let upper = Side {
            vertex,
            param: upper_param,
            loops: f64::from(consumed.max(1)),
        };
        zip(skin, seen, &lower, &upper, w, h);
        let made: u32 = round.stitches.iter().map(|s| s.makes).sum();
        let mut at = 0.0;
        let param = round
            .stitches
            .iter()
            .map(|s| {
                let c = (at + f64::from(s.makes) * 0.5) / f64::from(made.max(1));
                at += f64::from(s.makes);
                c
            })
            .collect();
        lower = Side {
            vertex: upper.vertex,
            param,
            loops: f64::from(made.max(1)),
        };
    }
}

fn push_helper(skin: &mut Skin, pos: DVec3, patch: usize) -> u32 {
    skin.positions.push(pos);
    skin.vertex_patch.push(patch as u32);
    skin.positions.len() as u32 - 1
}

/// The point a fraction `t` (0..1) of the way along a polyline's vertices.
fn sample_polyline(pts: &[DVec3], t: f64) -> DVec3 {
    match pts.len() {
        0 => DVec3::ZERO,
        1 => pts[0],
        n => {
            let x = t.clamp(0.0, 1.0) * (n - 1) as f64;
            let i = (x.floor() as usize).min(n - 2);
            pts[i].lerp(pts[i + 1], x - i as f64)
        }
    }
}

/// Triangulates the strip between two rounds by walking both in order of their loop fractions,
/// and links each upper stitch to the lower stitches beside it.
fn zip(skin: &mut Skin, seen: &mut Seen, lower: &Side, upper: &Side, w: f64, h: f64) {
    let (m, n) = (lower.vertex.len(), upper.vertex.len());
    if m == 0 || n == 0 {
        return;
    }
    let loops = lower.loops.max(upper.loops);
    let rest = |a: f64, b: f64| {
        let d = (a - b).abs();
        let d = d.min(1.0 - d) * loops * w;
        (h * h + d * d).sqrt()
    };
    let (mut i, mut j) = (0usize, 0usize);
    while i < m || j < n {
        let (li, uj) = (lower.vertex[i % m], upper.vertex[j % n]);
        let (lp, up) = (lower.param[i % m], upper.param[j % n]);
        add_link(skin, seen, li, uj, rest(lp, up));
        let next_lower = lower.param[(i + 1) % m] + if i + 1 >= m { 1.0 } else { 0.0 };
        let next_upper = upper.param[(j + 1) % n] + if j + 1 >= n { 1.0 } else { 0.0 };
        if j >= n || (i < m && next_lower < next_upper) {
            let ln = lower.vertex[(i + 1) % m];
            if ln != li {
                skin.triangles.push([li, ln, uj]);
            }
            i += 1;
        } else {
            let un = upper.vertex[(j + 1) % n];
            if un != uj {
                skin.triangles.push([li, un, uj]);
            }
            j += 1;
        }
    }
}

/// Flips the patch's triangles (from `tri_start` on) if most of them face inward, judged from
/// the patch's own centre of mass: a crocheted patch is worked with its right side out.
/// `marks` (kept from patch to patch) tells a vertex already counted: it is marked `mark`.
fn orient_patch(skin: &mut Skin, tri_start: usize, marks: &mut Vec<u32>, mark: u32) {
    let tris = &skin.triangles[tri_start..];
    if tris.is_empty() {
        return;
    }
    // The centre of the triangles' vertices, each once, in the order they first come (a
    // `HashSet` of them took 2.2 M instructions of simulating Spot, and summed them in the
    // order of its random hash seed: only the sign of `outward` below is used).
    marks.resize(skin.positions.len(), 0);
    let (mut sum, mut count) = (DVec3::ZERO, 0usize);
    for &v in tris.iter().flatten() {
        if std::mem::replace(&mut marks[v as usize], mark) != mark {
            sum += skin.positions[v as usize];
            count += 1;
        }
    }
    let centre = sum / count as f64;
    let outward: f64 = tris
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| skin.positions[i as usize]);
            ((a + b + c) / 3.0 - centre).dot((b - a).cross(c - a))
        })
        .sum();
    if outward < 0.0 {
        for t in &mut skin.triangles[tri_start..] {
            t.swap(1, 2);
        }
    }
}

/// Sews each patch's last round onto the patch it is joined to: every stitch of the last round
/// is tied to the nearest stitch of the other patch.
fn sew(skin: &mut Skin, seen: &mut Seen, project: &Project, firsts: &[usize], h: f64) {
    let index_of = |name: &str| project.patches.iter().position(|p| p.name == name);
    for seam in &project.seams {
        let (Some(a), Some(b)) = (index_of(&seam.patches[0]), index_of(&seam.patches[1])) else {
            continue;
        };
        let curve: Vec<DVec3> = seam
            .curve
            .iter()
            .map(|q| DVec3::from(q.map(f64::from)))
            .collect();
        for (x, y) in [(a, b), (b, a)] {
            let patch = &project.patches[x];
            let Some(last) = patch.rounds.last() else {
                continue;
            };
            let last_first = firsts[x] + patch.stitch_count() - last.stitches.len();
            let last_verts: Vec<usize> = (last_first..last_first + last.stitches.len()).collect();
            // Only a last round that runs along this seam is sewn here.
            let mean = last_verts
                .iter()
                .map(|&v| distance_to_polyline(skin.positions[v], &curve))
                .sum::<f64>()
                / last_verts.len().max(1) as f64;
            if curve.is_empty() || mean > 1.5 * h {
                continue;
            }
            let other = firsts[y]..firsts[y] + project.patches[y].stitch_count();
            let grid = PointGrid::new(&skin.positions, other, h);
            for v in last_verts {
                if let Some(nearest) = grid.nearest(&skin.positions, skin.positions[v]) {
                    add_link(skin, seen, v as u32, nearest, 0.25 * h);
                }
            }
        }
    }
}

/// A uniform grid over some of the skin's vertices, for nearest-vertex queries in time
/// independent of how many there are (sewing every stitch of a last round onto the nearest
/// stitch of the other patch was quadratic). Dense, in CSR form, over the box of the vertices'
/// cells (cells grown until there are at most a few per vertex): a cell is an index, not a hash
/// lookup, so the empty cells a search passes cost next to nothing (the hashed grid took 9.1 M
/// instructions and 107 k mispredicted branches of simulating Spot).
pub(super) struct PointGrid {
    cell: f64,
    /// The cell coordinates (`floor(p / cell)`) of the grid's first cell.
    lo: [i64; 3],
    dims: [usize; 3],
    /// The vertices of cell `c` (numbered x fastest) are `items[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl PointGrid {
    /// A grid of cells `cell` wide, or wider where that would make many more cells than
    /// vertices (the cell size changes only how fast a search is, not what it finds).
    pub(super) fn new(
        positions: &[DVec3],
        vertices: impl IntoIterator<Item = usize>,
        cell: f64,
    ) -> PointGrid {
        let vertices: Vec<u32> = vertices.into_iter().map(|v| v as u32).collect();
        let (lo, hi) = vertices.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &v| (lo.min(positions[v as usize]), hi.max(positions[v as usize])),
        );
        let mut cell = cell.max(1e-9);
        let budget = 4.0 * vertices.len() as f64 + 64.0;
        let span = |cell: f64| ((hi / cell).floor() - (lo / cell).floor() + 1.0).max(DVec3::ONE);
        while !vertices.is_empty() && span(cell).element_product() > budget {
            cell *= 1.25;
        }
        let key = |p: DVec3| (p / cell).floor().as_i64vec3().to_array();
        let lo = if vertices.is_empty() { [0; 3] } else { key(lo) };
        let dims = if vertices.is_empty() {
            [0; 3]
        } else {
            span(cell).as_uvec3().to_array().map(|d| d as usize)
        };
        let index = |p: DVec3| {
            let k = key(p);
            let at = |a: usize| (k[a] - lo[a]) as usize;
            at(0) + dims[0] * (at(1) + dims[1] * at(2))
        };
        let cells: Vec<usize> = vertices
            .iter()
            .map(|&v| index(positions[v as usize]))
            .collect();
        let mut starts = vec![0u32; dims.iter().product::<usize>() + 1];
        for &c in &cells {
            starts[c + 1] += 1;
        }
        for c in 1..starts.len() {
            starts[c] += starts[c - 1];
        }
        let mut next = starts.clone();
        let mut items = vec![0u32; vertices.len()];
        for (&v, &c) in vertices.iter().zip(&cells) {
            items[next[c] as usize] = v;
            next[c] += 1;
        }
        PointGrid {
            cell,
            lo,
            dims,
            starts,
            items,
        }
    }

    /// The nearest vertex to `p`, the lowest-numbered of equally near ones (as a scan in
    /// order finds).
    pub(super) fn nearest(&self, positions: &[DVec3], p: DVec3) -> Option<u32> {
        if self.items.is_empty() {
            return None;
        }
        let dims = self.dims.map(|d| d as i64);
        // p's cell, relative to the grid; one beyond it at most (a far point searches from the
        // grid's edge).
        let c: [i64; 3] = std::array::from_fn(|a| {
            let k = (p[a] / self.cell).floor() - self.lo[a] as f64;
            k.clamp(-1.0, dims[a] as f64) as i64
        });
        let (mut best, mut best_v) = (f64::INFINITY, u32::MAX);
        // Shells of cells at Chebyshev distance r from p's cell, from the first that holds a
        // cell of the grid.
        let first = (0..3).map(|a| (-c[a]).max(c[a] - dims[a] + 1)).max();
        for r in first.unwrap_or(0).max(0).. {
            let lo = c.map(|k| (k - r).max(0));
            let hi: [i64; 3] = std::array::from_fn(|a| (c[a] + r).min(dims[a] - 1));
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    let row = (y + dims[1] * z) * dims[0];
                    let mut visit = |x: i64| {
                        let at = (row + x) as usize;
                        let vs =
                            &self.items[self.starts[at] as usize..self.starts[at + 1] as usize];
                        for &v in vs {
                            let d = p.distance_squared(positions[v as usize]);
                            if d < best || (d == best && v < best_v) {
                                (best, best_v) = (d, v);
                            }
                        }
                    };
                    if (z - c[2]).abs() == r || (y - c[1]).abs() == r {
                        (lo[0]..=hi[0]).for_each(&mut visit);
                    } else {
                        // Inside the shell's block: only its two ends along x are new.
                        for x in [c[0] - r, c[0] + r] {
                            if (lo[0]..=hi[0]).contains(&x) {
                                visit(x);
                            }
                        }
                    }
                }
            }
            // Every vertex not yet seen lies in a cell outside the block searched, so beyond
            // one of its faces that has cells of the grid outside it: stop when the best is
            // nearer than the nearest such face (less a slack far above rounding).
            let mut margin = f64::INFINITY;
            for a in 0..3 {
                let face = |k: i64| (self.lo[a] + k) as f64 * self.cell;
                let slack = |f: f64| 1e-9 * (self.cell + p[a].abs() + f.abs());
                if lo[a] > 0 {
                    let f = face(lo[a]);
                    margin = margin.min(p[a] - f - slack(f));
                }
                if hi[a] < dims[a] - 1 {
                    let f = face(hi[a] + 1);
                    margin = margin.min(f - p[a] - slack(f));
                }
            }
            if margin == f64::INFINITY || (margin > 0.0 && best < margin * margin) {
                break;
            }
        }
        (best_v != u32::MAX).then_some(best_v)
    }
}

fn distance_to_polyline(p: DVec3, pts: &[DVec3]) -> f64 {
    if pts.len() == 1 {
        return p.distance(pts[0]);
    }
    pts.windows(2)
        .map(|s| p.distance(crate::geom::closest_on_segment(p, s[0], s[1])))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_finds_what_a_scan_finds() {
        // Points on a lumpy sphere, some repeated (ties go to the lower index, as a scan's).
        let pts: Vec<DVec3> = (0..900)
            .map(|i| {
                let (a, b) = ((i % 30) as f64 * 0.21, (i / 30) as f64 * 0.1);
                DVec3::new(a.cos() * b.sin(), a.sin() * b.sin(), b.cos()) * (20.0 + (i % 7) as f64)
            })
            .chain([DVec3::ZERO, DVec3::ZERO])
            .collect();
        let range = 10..pts.len();
        let grid = PointGrid::new(&pts, range.clone(), 3.0);
        for k in 0..300 {
            let q = DVec3::new(
                (k as f64 * 0.37).sin() * 40.0,
                (k as f64 * 0.91).cos() * 30.0,
                (k as f64 * 0.13).sin() * 60.0,
            );
            let scan = range.clone().min_by(|&i, &j| {
                q.distance_squared(pts[i])
                    .total_cmp(&q.distance_squared(pts[j]))
            });
            assert_eq!(grid.nearest(&pts, q), scan.map(|v| v as u32), "{q}");
        }
        assert_eq!(grid.nearest(&pts, DVec3::ZERO), Some(900));
        assert_eq!(
            PointGrid::new(&pts, 0..0, 3.0).nearest(&pts, DVec3::ZERO),
            None
        );
    }

    #[test]
    fn every_patch_faces_out_by_its_old_judge() {
        // The judge as it was (the centre of a `HashSet` of the vertices): after `skin`, every
        // patch's triangles face out from it, as they did.
        use crate::fixtures::samples;
        let mut judged = 0;
        for project in [samples::ball(), samples::ball_project(), samples::oval()] {
            let skin = skin(&project);
            for p in 0..project.patches.len() as u32 {
                let tris: Vec<[u32; 3]> = skin
                    .triangles
                    .iter()
                    .filter(|t| skin.vertex_patch[t[0] as usize] == p)
                    .copied()
                    .collect();
                let verts: HashSet<u32> = tris.iter().flatten().copied().collect();
                let centre = verts
                    .iter()
                    .map(|&v| skin.positions[v as usize])
                    .sum::<DVec3>()
                    / verts.len() as f64;
                let outward: f64 = tris
                    .iter()
                    .map(|t| {
                        let [a, b, c] = t.map(|i| skin.positions[i as usize]);
                        ((a + b + c) / 3.0 - centre).dot((b - a).cross(c - a))
                    })
                    .sum();
                // (A sample laid flat has no inside: zero.)
                assert!(outward >= 0.0, "patch {p}: {outward}");
                judged += usize::from(outward > 0.0);
            }
        }
        assert!(judged > 0);
    }

    #[test]
    fn the_grid_finds_what_a_scan_finds_on_random_clouds() {
        // A small generator of its own (xorshift), so the cases are the same every run.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..60 {
            let n = 1 + (next() * 400.0) as usize;
            let spread = [0.01, 1.0, 30.0, 500.0][case % 4];
            // Points on a coarse lattice (many ties and repeats), some on a plane (a grid one
            // cell thick), some spread out.
            let pts: Vec<DVec3> = (0..n)
                .map(|_| {
                    let v = DVec3::new(next(), next(), next()) * spread - spread * 0.5;
                    match case % 3 {
                        0 => (v / spread * 8.0).round() * spread / 8.0,
                        1 => DVec3::new(v.x, v.y, 2.0),
                        _ => v,
                    }
                })
                .collect();
            let skip = n / 5;
            let range = skip..n;
            let cell = [1e-6, 0.3, 3.0, 1e4][(case / 4) % 4];
            let grid = PointGrid::new(&pts, range.clone(), cell);
            for k in 0..200 {
                let q = match k % 4 {
                    // Near the points, on them, or far away.
                    0 => pts[(next() * n as f64) as usize],
                    1 => (DVec3::new(next(), next(), next()) - 0.5) * spread * 1.5,
                    2 => (DVec3::new(next(), next(), next()) - 0.5) * spread * 1e6,
                    _ => ((DVec3::new(next(), next(), next()) - 0.5) * 16.0).round() * spread / 8.0,
                };
                let scan = range.clone().min_by(|&i, &j| {
                    q.distance_squared(pts[i])
                        .total_cmp(&q.distance_squared(pts[j]))
                });
                assert_eq!(
                    grid.nearest(&pts, q),
                    scan.map(|v| v as u32),
                    "case {case}, {q}"
                );
            }
        }
    }
}
