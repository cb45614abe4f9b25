//! How much of a surface the stitches cover: a point of the surface is covered when a stitch
//! lies within one stitch width of it. A pattern that follows every part of the model covers
//! all of it (a point between four stitches is at most 0.71 w from one); a branch left out
//! (capped) shows as the area farther than w from every stitch.
#![allow(dead_code)]

use std::collections::HashMap;

use glam::DVec3;

/// The covered share of a surface and the area left uncovered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coverage {
    /// Covered area over total area, 0..=1.
    pub fraction: f64,
    /// Area farther than the reach from every stitch, in the surface's units squared.
    pub uncovered: f64,
    pub total: f64,
}

/// The coverage of the triangles `triangles` (over `positions`) by stitches at `stitches`,
/// each reaching `reach` (one stitch width). Every triangle is sampled on a barycentric grid
/// fine enough that samples are at most a quarter of the reach apart; each sample stands for
/// an equal share of its triangle's area.
pub fn coverage(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    stitches: &[DVec3],
    reach: f64,
) -> Coverage {
    let grid = Grid::new(stitches, reach);
    let (mut total, mut uncovered) = (0.0, 0.0);
    for t in triangles {
        let [a, b, c] = t.map(|v| positions[v as usize]);
        let area = 0.5 * (b - a).cross(c - a).length();
        if area.is_nan() || area <= 0.0 {
            continue;
        }
        let longest = a.distance(b).max(b.distance(c)).max(c.distance(a));
        let n = ((4.0 * longest / reach).ceil() as usize).clamp(1, 200);
        // Sample the centres of the n² sub-triangles.
        let mut samples = 0usize;
        let mut missed = 0usize;
        for i in 0..n {
            for j in 0..n - i {
                // The centre of the upward sub-triangle at (i, j), and of the downward one
                // beside it where there is one.
                let mut centres = vec![(i as f64 + 1.0 / 3.0, j as f64 + 1.0 / 3.0)];
                if i + j + 1 < n {
                    centres.push((i as f64 + 2.0 / 3.0, j as f64 + 2.0 / 3.0));
                }
                for (u, v) in centres {
                    let p = a + (b - a) * (u / n as f64) + (c - a) * (v / n as f64);
                    samples += 1;
                    if !grid.within(p, reach) {
                        missed += 1;
                    }
                }
            }
        }
        total += area;
        uncovered += area * missed as f64 / samples.max(1) as f64;
    }
    Coverage {
        fraction: if total > 0.0 {
            1.0 - uncovered / total
        } else {
            1.0
        },
        uncovered,
        total,
    }
}

/// Every stitch position of a project, in its millimetres.
pub fn stitch_positions(project: &knit3d::project::Project) -> Vec<DVec3> {
    project
        .patches
        .iter()
        .flat_map(|p| &p.rounds)
        .flat_map(|r| &r.stitches)
        .map(|s| DVec3::new(s.pos[0] as f64, s.pos[1] as f64, s.pos[2] as f64))
        .collect()
}

/// The coverage of a whole model (loaded from `model`, scaled as the project was) by a
/// project's stitches.
pub fn project_coverage(project: &knit3d::project::Project, model: &std::path::Path) -> Coverage {
    let (mut mesh, _) = knit3d::mesh::load_obj(model).expect("the model loads");
    mesh.scale(project.model_unit_mm);
    coverage(
        &mesh.positions,
        &mesh.triangles,
        &stitch_positions(project),
        project.settings.stitch_width_mm,
    )
}

/// A uniform hash grid of points with cells as wide as the reach.
struct Grid<'a> {
    points: &'a [DVec3],
    cell: f64,
    cells: HashMap<[i64; 3], Vec<u32>>,
}

impl<'a> Grid<'a> {
    fn new(points: &'a [DVec3], cell: f64) -> Self {
        let mut cells: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for (i, p) in points.iter().enumerate() {
            cells.entry(Self::key(*p, cell)).or_default().push(i as u32);
        }
        Grid {
            points,
            cell,
            cells,
        }
    }

    fn key(p: DVec3, cell: f64) -> [i64; 3] {
        (p / cell).floor().as_i64vec3().to_array()
    }

    fn within(&self, p: DVec3, reach: f64) -> bool {
        let k = Self::key(p, self.cell);
        let r2 = reach * reach;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = self.cells.get(&[k[0] + dx, k[1] + dy, k[2] + dz])
                        && list
                            .iter()
                            .any(|&i| self.points[i as usize].distance_squared(p) <= r2)
                    {
                        return true;
                    }
                }
            }
        }
        false
    }
}
