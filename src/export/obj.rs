//! `knit3d export --format obj`: the stitch mesh as a Wavefront OBJ for any 3D viewer.
//!
//! One face per stitch, laid on the model between its round and the round below: its top edge
//! is the stitch's own span along its round (from the midpoint with the previous stitch to the
//! midpoint with the next), its bottom edge the span of the stitches of the round below it is
//! worked into. An sc is a quad, so is an inc (one below, two above: a wedge that widens) and a
//! dec (two below, one above); round 1 fans in to the magic ring's centre (triangles) or down
//! to the foundation chain. Faces carry their yarn colour twice over: as vertex colours
//! (`v x y z r g b`, read by MeshLab, Blender and most viewers) and as one material per yarn
//! (`usemtl`, with [`mtl`] written beside the OBJ). Coordinates are the input model's own, like
//! the JSON's `pos`; vertices are not shared, so colours stay flat per stitch.

use std::fmt::Write;

use crate::pattern::{PatchPattern, Round, Start};
use crate::project::Project;

type P = [f64; 3];

fn mid(a: P, b: P) -> P {
    [
        (a[0] + b[0]) / 2.0,
        (a[1] + b[1]) / 2.0,
        (a[2] + b[2]) / 2.0,
    ]
}

fn lerp(a: P, b: P, t: f64) -> P {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

fn pos(p: [f32; 3]) -> P {
    p.map(|v| v as f64)
}

/// Corners between consecutive stitches of a closed round: `c[k]` is where stitch `k` begins,
/// `c[k + 1]` where it ends (`c[n] == c[0]`).
fn stitch_corners(round: &Round) -> Vec<P> {
    let n = round.stitches.len();
    let mut c: Vec<P> = (0..n)
        .map(|k| {
            mid(
                pos(round.stitches[(k + n - 1) % n].pos),
                pos(round.stitches[k].pos),
            )
        })
        .collect();
    if let Some(&first) = c.first() {
        c.push(first);
    }
    c
}

/// Corners between the *slots* a round provides to the next (an inc provides two): the
/// stitch's span split evenly among its slots.
fn slot_corners(round: &Round, corners: &[P]) -> Vec<P> {
    let mut out = Vec::new();
    for (k, st) in round.stitches.iter().enumerate() {
        let m = st.makes.max(1);
        for j in 0..m {
            out.push(lerp(corners[k], corners[k + 1], j as f64 / m as f64));
        }
    }
    if let Some(&first) = out.first() {
        out.push(first);
    }
    out
}

/// The nearest point to `q` on a polyline.
fn nearest_on(path: &[P], q: P) -> P {
    let mut best = path.first().copied().unwrap_or(q);
    let mut best_d = f64::INFINITY;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let v = |x: P| glam::DVec3::from_array(x);
        let t = crate::geom::segment_param(v(q), v(a), v(b));
        let p = lerp(a, b, t);
        let d = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>();
        if d < best_d {
            best_d = d;
            best = p;
        }
    }
    best
}

/// One face per stitch of a patch: the polygon's corners (millimetres) and its colour index.
pub fn stitch_faces(p: &PatchPattern) -> Vec<(Vec<P>, u16)> {
    let mut faces = Vec::new();
    let mut below: Option<Vec<P>> = None;
    for round in &p.rounds {
        if round.stitches.is_empty() {
            continue;
        }
        let corners = stitch_corners(round);
        let mut slot = 0usize;
        for (k, st) in round.stitches.iter().enumerate() {
            let top = [corners[k], corners[k + 1]];
            let face = match &below {
                Some(slots) => {
                    let a = slot.min(slots.len() - 1);
                    let b = (slot + st.into as usize).min(slots.len() - 1);
                    vec![slots[a], slots[b], top[1], top[0]]
                }
                None => match &p.start {
                    Start::Chain { path, .. } if path.len() >= 2 => {
                        let path: Vec<P> = path.iter().map(|&q| pos(q)).collect();
                        vec![
                            nearest_on(&path, top[0]),
                            nearest_on(&path, top[1]),
                            top[1],
                            top[0],
                        ]
                    }
                    _ => {
                        // The magic ring's centre: the mean of round 1.
                        let n = round.stitches.len() as f64;
                        let mut c = [0.0; 3];
                        for s in &round.stitches {
                            for (ck, sk) in c.iter_mut().zip(s.pos) {
                                *ck += sk as f64 / n;
                            }
                        }
                        vec![c, top[1], top[0]]
                    }
                },
            };
            slot += st.into as usize;
            faces.push((face, st.colour));
        }
        below = Some(slot_corners(round, &corners));
    }
    faces
}

/// The OBJ text. `mtllib` names the material file to reference (`None`: vertex colours only).
pub fn to_obj(project: &Project, mtllib: Option<&str>) -> String {
    let unit = if project.model_unit_mm.is_finite() && project.model_unit_mm > 0.0 {
        project.model_unit_mm
    } else {
        1.0
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# knit3d stitch mesh: one face per stitch, in the model's own units ({} mm per unit)",
        unit
    );
    let _ = writeln!(out, "# model: {}", project.model.path);
    if let Some(lib) = mtllib {
        let _ = writeln!(out, "mtllib {lib}");
    }
    let colour = |c: u16| {
        project
            .palette
            .get(c as usize)
            .map_or([0.5; 3], |y| y.rgb.map(|v| v as f64 / 255.0))
    };
    let mut next_vertex = 1usize;
    for p in &project.patches {
        let _ = writeln!(out, "o {}", p.name.replace(char::is_whitespace, "_"));
        let mut current: Option<u16> = None;
        for (face, c) in stitch_faces(p) {
            if mtllib.is_some() && current != Some(c) {
                let _ = writeln!(out, "usemtl yarn{c}");
                current = Some(c);
            }
            let [r, g, b] = colour(c);
            for v in &face {
                let _ = writeln!(
                    out,
                    "v {:.6} {:.6} {:.6} {r:.4} {g:.4} {b:.4}",
                    v[0] / unit,
                    v[1] / unit,
                    v[2] / unit
                );
            }
            out.push('f');
            for i in 0..face.len() {
                let _ = write!(out, " {}", next_vertex + i);
            }
            out.push('\n');
            next_vertex += face.len();
        }
    }
    out
}

/// The material file: one diffuse colour per yarn, `yarn0`, `yarn1`, ...
pub fn mtl(project: &Project) -> String {
    let mut out = String::from("# knit3d yarn colours\n");
    for (i, y) in project.palette.iter().enumerate() {
        let [r, g, b] = y.rgb.map(|v| v as f64 / 255.0);
        let _ = writeln!(
            out,
            "newmtl yarn{i}\n# {}\nKd {r:.4} {g:.4} {b:.4}\nKa 0 0 0\nKs 0 0 0\nd 1\nillum 1\n",
            y.name
        );
    }
    out
}
