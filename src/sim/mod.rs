//! The stuffed preview: a Plushie-style static simulation of the knitted skin under stuffing
//! pressure (Mori & Igarashi 2007, as the paper uses it).
//!
//! * [`skin`] builds the knitted toy as a mesh from the project: a vertex per stitch, links
//!   along each round (rest length: the stitch width) and to the stitches below (the row
//!   height), patches joined where they are sewn together.
//! * [`simulate`] pushes every vertex out along its normal (the stuffing's pressure) and lets
//!   links resist stretching past their rest length (position-based constraints, which cannot
//!   explode however large the step), until the shape stops moving or the stuffing is used up.
//! * [`settle`] runs it coarse to fine: a large pattern is first stuffed as a coarser one
//!   (`coarse`: every other round, stitches in pairs), whose shape the fine skin starts from
//!   and only settles, so the time grows with the stitches (a skin of N stitches moving out
//!   together takes about √N steps of a local solver; on a quarter of the stitches, half).
//! * [`fidelity`] measures how far the stuffed shape is from the input model.
//!
//! Entry point for a project: [`stuff`]; for the positions alone, [`settle`].

mod coarse;
mod skin;

use glam::DVec3;

pub use coarse::coarser;
pub use skin::{Skin, skin};

use crate::mesh::closest::SurfaceIndex;
use crate::project::Project;
/// The simulation's results are saved in the project, so their types live there.
pub use crate::project::{Deviation, Fidelity, Stuffed};

/// How hard to push and when to stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimSettings {
    /// Outward move per step along the normal, per mm of stitch width times row height (with
    /// 5 mm stitches, a twentieth of the row height). It grows with the square of the link
    /// length, so a coarse level of the simulation stretches its yarn as the fine one does.
    pub pressure: f64,
    /// Constraint passes per step.
    pub iterations: usize,
    pub max_steps: usize,
    /// Stop when the mean motion of a step falls below this fraction of the pressure's push.
    pub tolerance: f64,
    /// How much stuffing: the pushes of all steps add up to at most this fraction of the toy's
    /// size (a skin without bending stiffness never stops rounding out, slower and slower;
    /// this ends it at the same fullness whatever the stitch size).
    pub stuffing: f64,
    /// Patterns of more stitches than this are first stuffed as a coarser pattern (every
    /// other round, stitches in pairs, recursively), and settled from its shape.
    pub coarse_above: usize,
    /// Steps at most on each level finer than the coarsest.
    pub settle_steps: usize,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            pressure: 0.01,
            iterations: 6,
            max_steps: 300,
            tolerance: 0.05,
            stuffing: 0.12,
            coarse_above: 1000,
            settle_steps: 10,
        }
    }
}

/// Simulates a project's stuffed shape. `reference` is the input model (scaled to mm, as the
/// project's stitches are) to measure fidelity against, when it is available.
pub fn stuff(project: &Project, reference: Option<&SurfaceIndex>) -> Stuffed {
    let (skin, positions, steps) = settle(project, &SimSettings::default());
    let stitch_positions = &positions[..skin.stitches];
    let fidelity = reference.map(|r| {
        let names: Vec<String> = project.patches.iter().map(|p| p.name.clone()).collect();
        fidelity(stitch_positions, &skin.vertex_patch, &names, r)
    });
    Stuffed {
        positions: stitch_positions
            .iter()
            .map(|p| p.as_vec3().to_array())
            .collect(),
        steps,
        fidelity,
    }
}

/// The project's skin and the stuffed position of its every vertex, with the number of steps
/// of the finest level. A large pattern is first stuffed as a coarser one (a quarter of the
/// stitches), recursively, and then only settled: the slow part of stuffing, the skin moving
/// out together, is done on few stitches, so the work grows with the stitches, not faster.
pub fn settle(project: &Project, settings: &SimSettings) -> (Skin, Vec<DVec3>, usize) {
    settle_at(project, settings, 1.0)
}

/// [`settle`] for a level whose stitches are `scale` times as wide as the project's stitch
/// width says.
fn settle_at(project: &Project, settings: &SimSettings, scale: f64) -> (Skin, Vec<DVec3>, usize) {
    let skin = skin(project);
    let (w, h) = (
        project.settings.stitch_width_mm,
        project.settings.row_height_mm,
    );
    // A coarse level's rounds are as far apart as its row height says; its stitches stand for
    // `scale` stitches of the project's width.
    let push = settings.pressure * w * scale * h;
    let coarse = (skin.stitches > settings.coarse_above)
        .then(|| coarse::coarser(project))
        .flatten();
    let (start, max_steps) = match coarse {
        Some(c) => {
            let (coarse_skin, positions, _) = settle_at(&c, settings, 2.0 * scale);
            let start = coarse::prolong(&skin, &coarse_skin, &positions, h);
            (start, settings.settle_steps)
        }
        None => {
            let steps = (settings.stuffing * extent(&skin.positions) / push).ceil();
            (
                skin.positions.clone(),
                (steps as usize).clamp(1, settings.max_steps),
            )
        }
    };
    let (positions, steps) = simulate(
        &skin,
        start,
        push,
        &SimSettings {
            max_steps,
            ..*settings
        },
    );
    (skin, positions, steps)
}

/// The largest side of the points' bounding box.
fn extent(points: &[DVec3]) -> f64 {
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    (hi - lo).max_element().max(0.0)
}

/// The project with every stitch moved to its stuffed position (for exporting the stuffed
/// shape with the same writers as the pattern), or `None` if it has not been simulated or the
/// shape no longer fits its stitches.
pub fn stuffed_project(project: &Project) -> Option<Project> {
    let stuffed = project.stuffed.as_ref()?;
    if stuffed.positions.len() != project.stitch_count() {
        return None;
    }
    let mut out = project.clone();
    let stitches = out
        .patches
        .iter_mut()
        .flat_map(|p| &mut p.rounds)
        .flat_map(|r| &mut r.stitches);
    for (stitch, pos) in stitches.zip(&stuffed.positions) {
        stitch.pos = *pos;
    }
    Some(out)
}

/// Runs the simulation from `start` (a position for every skin vertex), pushing `push` mm per
/// step; returns the final positions and the number of steps taken.
pub fn simulate(
    skin: &Skin,
    start: Vec<DVec3>,
    push: f64,
    settings: &SimSettings,
) -> (Vec<DVec3>, usize) {
    let mut x = start;
    let n = x.len();
    if n == 0 {
        return (x, 0);
    }
    let mut normals = vec![DVec3::ZERO; n];
    let mut before = x.clone();
    let mut steps = 0;
    for step in 0..settings.max_steps {
        steps = step + 1;
        before.copy_from_slice(&x);
        vertex_normals(&x, &skin.triangles, &mut normals);
        for (p, nrm) in x.iter_mut().zip(&normals) {
            *p += *nrm * push;
        }
        for _ in 0..settings.iterations {
            for link in &skin.links {
                let (a, b) = (link.a as usize, link.b as usize);
                let d = x[b] - x[a];
                let len = d.length();
                // Yarn resists stretching, not compression: only pull ends together.
                if len > link.rest && len > 0.0 {
                    let fix = d * ((len - link.rest) / len * 0.5);
                    x[a] += fix;
                    x[b] -= fix;
                }
            }
        }
        // Pressure keeps pushing a taut skin by `push` per step, which the links then pull
        // back: the shape has settled when the skin as a whole hardly moves any more.
        let moved = x
            .iter()
            .zip(&before)
            .map(|(a, b)| a.distance(*b))
            .sum::<f64>()
            / n as f64;
        if step > 10 && moved < settings.tolerance * push {
            break;
        }
    }
    (x, steps)
}

/// Area-weighted vertex normals (unit length; zero for isolated vertices).
fn vertex_normals(x: &[DVec3], triangles: &[[u32; 3]], out: &mut [DVec3]) {
    out.iter_mut().for_each(|n| *n = DVec3::ZERO);
    for t in triangles {
        let [a, b, c] = t.map(|i| x[i as usize]);
        let n = (b - a).cross(c - a);
        for &i in t {
            out[i as usize] += n;
        }
    }
    for n in out.iter_mut() {
        *n = n.normalize_or_zero();
    }
}

/// Distance of every stuffed stitch from the reference surface, summarised per patch and
/// overall.
pub fn fidelity(
    positions: &[DVec3],
    vertex_patch: &[u32],
    patch_names: &[String],
    reference: &SurfaceIndex,
) -> Fidelity {
    let distances: Vec<f64> = positions
        .iter()
        .map(|p| reference.closest(*p).map_or(0.0, |h| h.distance))
        .collect();
    let (lo, hi) = positions.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let size = (hi - lo).max_element().max(1e-9);
    let summarise = |mut d: Vec<f64>| -> Deviation {
        if d.is_empty() {
            return Deviation::default();
        }
        d.sort_by(f64::total_cmp);
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let p95 = d[((d.len() - 1) as f64 * 0.95).round() as usize];
        Deviation {
            mean_mm: mean,
            p95_mm: p95,
            mean_percent: 100.0 * mean / size,
            p95_percent: 100.0 * p95 / size,
        }
    };
    let patches = patch_names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let d = distances
                .iter()
                .zip(vertex_patch)
                .filter(|(_, p)| **p as usize == i)
                .map(|(d, _)| *d)
                .collect();
            (name.clone(), summarise(d))
        })
        .collect();
    Fidelity {
        overall: summarise(distances),
        patches,
    }
}
