//! A coarser version of a pattern, to start the simulation from: every other round (always the
//! last, which is sewn) with its stitches taken in pairs, each pair one stitch making (and
//! worked into) as many loops as the two. The stuffed shape of the coarse toy, carried back to
//! the stitches of the fine one, leaves the fine simulation only the small wrinkles to settle,
//! which a few steps do: the slow part of stuffing (the whole skin moving out together) is
//! settled on a quarter of the stitches, and that recursively.

use glam::DVec3;

use super::skin::{PointGrid, Skin};
use crate::pattern::{PatchPattern, Round, Stitch};
use crate::project::Project;

/// The coarser project (rows twice as tall), or `None` when it would not be much smaller.
pub fn coarser(project: &Project) -> Option<Project> {
    let patches: Vec<PatchPattern> = project
        .patches
        .iter()
        .map(|patch| {
            let last = patch.rounds.len().saturating_sub(1);
            let rounds = patch
                .rounds
                .iter()
                .enumerate()
                .filter(|(k, _)| (last - k) % 2 == 0)
                .map(|(_, round)| Round {
                    stitches: round
                        .stitches
                        .chunks(2)
                        .map(|pair| Stitch {
                            into: pair.iter().map(|s| s.into).sum(),
                            makes: pair.iter().map(|s| s.makes).sum(),
                            ..pair[0]
                        })
                        .collect(),
                })
                .collect();
            PatchPattern {
                name: patch.name.clone(),
                start: patch.start.clone(),
                rounds,
            }
        })
        .collect();
    let fine = project.stitch_count();
    let coarse: usize = patches.iter().map(|p| p.stitch_count()).sum();
    if 3 * coarse > fine {
        return None;
    }
    let mut settings = project.settings.clone();
    settings.row_height_mm *= 2.0;
    Some(Project {
        format: project.format.clone(),
        version: project.version,
        settings,
        model: project.model.clone(),
        model_unit_mm: project.model_unit_mm,
        patches,
        seams: project.seams.clone(),
        palette: Vec::new(),
        warnings: Vec::new(),
        timings: Vec::new(),
        stuffed: None,
        notes: Vec::new(),
        face: Default::default(),
    })
}

/// Start positions for the fine skin: each vertex moved as the coarse vertices of its patch
/// around it moved (the nearest at rest and its neighbours, by inverse square distance).
pub fn prolong(fine: &Skin, coarse: &Skin, coarse_positions: &[DVec3], cell: f64) -> Vec<DVec3> {
    let patches = coarse
        .vertex_patch
        .iter()
        .max()
        .map_or(0, |&p| p as usize + 1);
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); patches];
    for (v, &p) in coarse.vertex_patch.iter().enumerate() {
        members[p as usize].push(v);
    }
    let grids: Vec<PointGrid> = members
        .iter()
        .map(|m| PointGrid::new(&coarse.positions, m.iter().copied(), cell))
        .collect();
    // The coarse skin's neighbours of every vertex (CSR).
    let n = coarse.positions.len();
    let mut starts = vec![0u32; n + 1];
    for l in &coarse.links {
        starts[l.a as usize + 1] += 1;
        starts[l.b as usize + 1] += 1;
    }
    for i in 0..n {
        starts[i + 1] += starts[i];
    }
    let mut fill = starts.clone();
    let mut nbrs = vec![0u32; starts[n] as usize];
    for l in &coarse.links {
        nbrs[fill[l.a as usize] as usize] = l.b;
        fill[l.a as usize] += 1;
        nbrs[fill[l.b as usize] as usize] = l.a;
        fill[l.b as usize] += 1;
    }
    fine.positions
        .iter()
        .zip(&fine.vertex_patch)
        .map(|(&p, &patch)| {
            let near = grids
                .get(patch as usize)
                .and_then(|g| g.nearest(&coarse.positions, p));
            let Some(u) = near else { return p };
            let u = u as usize;
            let moved = |v: usize| coarse_positions[v] - coarse.positions[v];
            let mut sum = DVec3::ZERO;
            let mut weight = 0.0;
            let floor = cell * cell * 1e-4;
            let around = &nbrs[starts[u] as usize..starts[u + 1] as usize];
            for &v in std::iter::once(&(u as u32)).chain(around) {
                let v = v as usize;
                if coarse.vertex_patch[v] != patch {
                    continue;
                }
                let wgt = 1.0 / (coarse.positions[v].distance_squared(p) + floor);
                sum += moved(v) * wgt;
                weight += wgt;
            }
            p + sum / weight
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;

    #[test]
    fn every_other_round_in_pairs_keeping_the_last_and_every_loop() {
        let fine = samples::ball();
        let coarse = coarser(&fine).expect("a quarter of the stitches");
        assert_eq!(
            coarse.settings.row_height_mm,
            2.0 * fine.settings.row_height_mm
        );
        for (f, c) in fine.patches.iter().zip(&coarse.patches) {
            assert_eq!(c.rounds.len(), f.rounds.len().div_ceil(2), "{}", f.name);
            let kept = f.rounds.iter().rev().step_by(2);
            for (fr, cr) in kept.zip(c.rounds.iter().rev()) {
                assert_eq!(cr.stitches.len(), fr.stitches.len().div_ceil(2));
                assert_eq!(cr.count(), fr.count(), "loops made");
                let into = |r: &Round| r.stitches.iter().map(|s| s.into).sum::<u32>();
                assert_eq!(into(cr), into(fr), "loops worked into");
                assert_eq!(cr.stitches[0].pos, fr.stitches[0].pos);
            }
        }
        // A pattern of one-stitch rounds would not get smaller: no coarser level.
        let mut thin = fine.clone();
        for p in &mut thin.patches {
            p.rounds.iter_mut().for_each(|r| r.stitches.truncate(1));
        }
        assert!(coarser(&thin).is_none());
    }

    #[test]
    fn the_fine_skin_starts_where_the_coarse_one_moved() {
        let fine = samples::ball();
        let coarse = coarser(&fine).unwrap();
        let (fs, cs) = (super::super::skin(&fine), super::super::skin(&coarse));
        let shift = DVec3::new(1.0, -2.0, 0.5);
        let moved: Vec<DVec3> = cs.positions.iter().map(|p| *p + shift).collect();
        let start = prolong(&fs, &cs, &moved, fine.settings.row_height_mm);
        assert_eq!(start.len(), fs.positions.len());
        for (s, p) in start.iter().zip(&fs.positions) {
            assert!(s.distance(*p + shift) < 1e-9, "{s} vs {}", *p + shift);
        }
    }
}
