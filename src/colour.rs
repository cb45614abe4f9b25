//! Colour: from the model's paint to the yarns of the pattern.
//!
//! * [`Sampler`] tells the colour of the surface nearest to a point (vertex colours, a
//!   material's `Kd`, or its texture at the interpolated UV).
//! * [`paint`] gives every stitch a yarn: it samples the surface under each stitch, quantises
//!   the colours to at most `max_colours` yarns in CIELAB, merges specks smaller than
//!   [`MIN_SPECK`] stitches into what surrounds them, and names each yarn.
//! * [`changes`] lists where the yarn changes in a pattern, in working order.
//! * [`parse_colour`] reads a seam file's `"#rrggbb"` or colour name; [`name_of`] names an RGB.
//!
//! Which paint wins on a face (decided here, for every model): its material's texture when the
//! face has UVs, else the vertex colours, else its material's `Kd`. Vertex colours beat `Kd`
//! because exporters write a default material (Blender's `Kd 0.8 0.8 0.8`) beside vertex
//! colours, so the vertex colours are the finer, deliberate paint. A texture is not multiplied
//! by `Kd` for the same reason: `Kd` beside a `map_Kd` is usually a placeholder.

use std::collections::BTreeMap;

use glam::DVec3;
use lab::Lab;
use serde::{Deserialize, Serialize};

use crate::Warning;
use crate::mesh::Mesh;
use crate::mesh::closest::SurfaceIndex;
use crate::pattern::PatchPattern;
use crate::project::Yarn;

/// Connected areas of one yarn with fewer stitches than this merge into the yarn around them:
/// a crocheter would not change yarn for one or two stitches, and they are mostly texture
/// noise (an anti-aliased border, a nostril).
pub const MIN_SPECK: usize = 4;

/// Two colours closer than this (CIE76 ΔE) are one yarn: the palette never splits a colour
/// into shades a crocheter could not tell apart.
pub const MIN_YARN_DELTA_E: f32 = 10.0;

/// The yarn of a model that has no paint at all.
pub const DEFAULT_YARN: [u8; 3] = [250, 240, 228];

/// Common yarn colour names and a typical yarn of that name. Names are what a crocheter would
/// ask for in a shop; the RGB values are typical acrylic/cotton amigurumi yarns, not web colours
/// ("cream" is a warm off-white, "pink" a soft baby pink).
pub const NAMES: &[(&str, [u8; 3])] = &[
    ("white", [255, 255, 255]),
    ("cream", DEFAULT_YARN),
    ("beige", [225, 205, 175]),
    ("tan", [205, 170, 125]),
    ("light brown", [170, 120, 80]),
    ("brown", [130, 80, 45]),
    ("dark brown", [75, 45, 25]),
    ("black", [20, 20, 20]),
    ("dark grey", [65, 65, 65]),
    ("grey", [128, 128, 128]),
    ("light grey", [190, 190, 190]),
    ("pink", [250, 195, 185]),
    ("dark pink", [220, 90, 140]),
    ("red", [200, 30, 35]),
    ("burgundy", [120, 20, 35]),
    ("orange", [240, 130, 30]),
    ("yellow", [250, 215, 50]),
    ("light yellow", [250, 240, 160]),
    ("light green", [150, 210, 120]),
    ("green", [50, 150, 60]),
    ("dark green", [25, 80, 40]),
    ("teal", [0, 128, 128]),
    ("light blue", [150, 200, 235]),
    ("blue", [30, 60, 200]),
    ("navy", [25, 35, 85]),
    ("lilac", [195, 160, 215]),
    ("purple", [110, 50, 140]),
];

/// Where the yarn changes: stitch `stitch` of round `round` is the first in yarn `to`.
/// `round` and `stitch` are 1-based, as a crocheter counts ("Rnd 3, st 5: change to pink");
/// index `pattern.rounds[round - 1].stitches[stitch - 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ColourChange {
    pub round: usize,
    pub stitch: usize,
    pub from: u16,
    pub to: u16,
}

/// The colour of a mesh's surface at the nearest point to a query.
pub struct Sampler<'a> {
    mesh: &'a Mesh,
    index: SurfaceIndex,
    /// The mesh face of each indexed triangle, when only some faces are indexed.
    faces: Option<Vec<u32>>,
}

impl<'a> Sampler<'a> {
    /// `None` when the model has no paint (no vertex colours, no materials).
    pub fn new(mesh: &'a Mesh) -> Option<Sampler<'a>> {
        if !has_paint(mesh) {
            return None;
        }
        Some(Sampler {
            mesh,
            index: SurfaceIndex::new(&mesh.positions, &mesh.triangles),
            faces: None,
        })
    }

    /// A sampler over only the mesh faces `faces` (a patch's own surface, so stitches where a
    /// hole was filled take the colour around the hole, not that of the limb sewn on there).
    /// `None` when the model has no paint or none of `faces` exists.
    pub fn on_faces(mesh: &'a Mesh, faces: &[u32]) -> Option<Sampler<'a>> {
        if !has_paint(mesh) {
            return None;
        }
        let n = mesh.positions.len();
        // Keep only faces whose corners exist, so index i of the SurfaceIndex is faces[i].
        let faces: Vec<u32> = faces
            .iter()
            .copied()
            .filter(|&f| {
                mesh.triangles
                    .get(f as usize)
                    .is_some_and(|t| t.iter().all(|&v| (v as usize) < n))
            })
            .collect();
        if faces.is_empty() {
            return None;
        }
        let triangles: Vec<[u32; 3]> = faces.iter().map(|&f| mesh.triangles[f as usize]).collect();
        Some(Sampler {
            mesh,
            index: SurfaceIndex::new(&mesh.positions, &triangles),
            faces: Some(faces),
        })
    }

    /// The surface colour nearest to `p` (same units as the mesh), or `None` where the face
    /// there has no paint.
    pub fn colour_at(&self, p: DVec3) -> Option<[u8; 3]> {
        let hit = self.index.closest(p)?;
        let face = match &self.faces {
            Some(faces) => *faces.get(hit.triangle as usize)? as usize,
            None => hit.triangle as usize,
        };
        face_colour(self.mesh, face, hit.bary)
    }
}

/// Whether the mesh carries any paint: vertex colours or a material on some face.
pub fn has_paint(mesh: &Mesh) -> bool {
    let vertex = mesh
        .vertex_colour
        .as_ref()
        .is_some_and(|c| !c.is_empty() && c.len() == mesh.positions.len());
    let material = mesh
        .face_material
        .as_ref()
        .is_some_and(|m| m.iter().any(|&i| (i as usize) < mesh.materials.len()));
    vertex || material
}

/// The colour of triangle `t` at barycentric coordinates `bary` (see the module doc for which
/// paint wins).
pub fn face_colour(mesh: &Mesh, t: usize, bary: [f64; 3]) -> Option<[u8; 3]> {
    let material = mesh
        .face_material
        .as_ref()
        .and_then(|m| m.get(t))
        .and_then(|&i| mesh.materials.get(i as usize));
    if let (Some(texture), Some(uv)) = (
        material.and_then(|m| m.texture.as_ref()),
        mesh.corner_uv.as_ref().and_then(|c| c.get(t)),
    ) {
        let u: f64 = (0..3).map(|k| bary[k] * uv[k][0] as f64).sum();
        let v: f64 = (0..3).map(|k| bary[k] * uv[k][1] as f64).sum();
        if let Some(c) = sample_texture(texture, u, v) {
            return Some(c);
        }
    }
    if let Some(colours) = &mesh.vertex_colour {
        let tri = mesh.triangles.get(t)?;
        let corner = |k: usize| colours.get(tri[k] as usize);
        if let (Some(a), Some(b), Some(c)) = (corner(0), corner(1), corner(2)) {
            let mix = [0, 1, 2]
                .map(|ch| bary[0] * a[ch] as f64 + bary[1] * b[ch] as f64 + bary[2] * c[ch] as f64);
            return Some(mix.map(unit_to_byte));
        }
    }
    material.map(|m| m.diffuse.map(|c| unit_to_byte(c as f64)))
}

/// Bilinear lookup of `texture` at `(u, v)`; v = 0 is the bottom row of the image (OBJ).
/// Coordinates outside 0..1 repeat. `None` for an empty or malformed texture.
pub fn sample_texture(texture: &crate::mesh::Texture, u: f64, v: f64) -> Option<[u8; 3]> {
    let (w, h) = (texture.width as usize, texture.height as usize);
    if w == 0 || h == 0 || texture.rgb.len() < w * h * 3 || !u.is_finite() || !v.is_finite() {
        return None;
    }
    // Repeat outside 0..1 but keep 1.0 itself at the right/top edge, where atlases put it.
    let wrap = |t: f64| {
        if (0.0..=1.0).contains(&t) {
            t
        } else {
            t.rem_euclid(1.0)
        }
    };
    let x = wrap(u) * w as f64 - 0.5;
    let y = (1.0 - wrap(v)) * h as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let clampi = |i: f64, n: usize| (i.max(0.0) as usize).min(n - 1);
    let (xa, xb) = (clampi(x0, w), clampi(x0 + 1.0, w));
    let (ya, yb) = (clampi(y0, h), clampi(y0 + 1.0, h));
    let px = |x: usize, y: usize, ch: usize| texture.rgb[(y * w + x) * 3 + ch] as f64;
    Some([0, 1, 2].map(|ch| {
        let top = px(xa, ya, ch) * (1.0 - fx) + px(xb, ya, ch) * fx;
        let bottom = px(xa, yb, ch) * (1.0 - fx) + px(xb, yb, ch) * fx;
        (top * (1.0 - fy) + bottom * fy).round().clamp(0.0, 255.0) as u8
    }))
}

fn unit_to_byte(c: f64) -> u8 {
    // NaN becomes 0 through the saturating cast.
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Reads `"#rrggbb"` (or `"rrggbb"`, `"#rgb"`) or a colour name from [`NAMES`]
/// (case-insensitive; "gray" = "grey"; `_` and `-` may stand for spaces).
pub fn parse_colour(text: &str) -> Option<[u8; 3]> {
    let t = text.trim();
    let hex = t.strip_prefix('#').unwrap_or(t);
    let digits = |s: &str| u8::from_str_radix(s, 16).ok();
    if hex.chars().all(|c| c.is_ascii_hexdigit()) {
        match hex.len() {
            6 => {
                return Some([
                    digits(&hex[0..2])?,
                    digits(&hex[2..4])?,
                    digits(&hex[4..6])?,
                ]);
            }
            3 => {
                let d = |i: usize| digits(&hex[i..i + 1]).map(|v| v * 17);
                return Some([d(0)?, d(1)?, d(2)?]);
            }
            _ => {}
        }
    }
    let name = t
        .to_ascii_lowercase()
        .replace(['_', '-'], " ")
        .replace("gray", "grey");
    let name = name.split_whitespace().collect::<Vec<_>>().join(" ");
    NAMES.iter().find(|(n, _)| *n == name).map(|(_, rgb)| *rgb)
}

/// The nearest common colour name to `rgb` (CIELAB distance).
pub fn name_of(rgb: [u8; 3]) -> &'static str {
    nearest_names(rgb)[0]
}

/// Every name of [`NAMES`], nearest to `rgb` first.
fn nearest_names(rgb: [u8; 3]) -> Vec<&'static str> {
    let target = lab_of(rgb);
    let mut names: Vec<(f32, &'static str)> = NAMES
        .iter()
        .map(|(n, c)| (d2(target, lab_of(*c)), *n))
        .collect();
    names.sort_by(|a, b| a.0.total_cmp(&b.0));
    names.into_iter().map(|(_, n)| n).collect()
}

type Lab3 = [f32; 3];

fn lab_of(rgb: [u8; 3]) -> Lab3 {
    let l = Lab::from_rgb(&rgb);
    [l.l, l.a, l.b]
}

fn rgb_of(lab: Lab3) -> [u8; 3] {
    Lab {
        l: lab[0],
        a: lab[1],
        b: lab[2],
    }
    .to_rgb()
}

fn d2(a: Lab3, b: Lab3) -> f32 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

fn nearest(lab: Lab3, centres: &[Lab3]) -> usize {
    let mut best = (0, f32::INFINITY);
    for (i, c) in centres.iter().enumerate() {
        let d = d2(lab, *c);
        if d < best.1 {
            best = (i, d);
        }
    }
    best.0
}

/// What the colour stage returns: the palette the stitches' `colour` indexes, and its warnings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Painted {
    pub palette: Vec<Yarn>,
    pub warnings: Vec<Warning>,
}

/// Gives every stitch of `patterns` a yarn and returns the palette its `colour` indexes.
///
/// * `mesh`: the model, in the same units as the stitches' `pos` (millimetres in the pipeline).
/// * `solid`: patch name → yarn colour from the seam file; those patches are worked in that one
///   yarn whatever the paint says.
/// * `max_colours`: the most yarns of the palette (solid colours count; when there are
///   more solid colours than that, all are kept and a warning says so).
///
/// The palette is ordered by stitches, most first, so yarn 0 is the main colour. A model
/// without paint gets one cream yarn. Deterministic: the same input gives the same palette.
/// Each stitch takes the colour of the nearest point of the whole mesh; [`paint_patches`]
/// restricts that to each patch's own faces.
pub fn paint(
    mesh: &Mesh,
    patterns: &mut [PatchPattern],
    solid: &[(String, [u8; 3])],
    max_colours: usize,
) -> Painted {
    paint_patches(mesh, patterns, &[], solid, max_colours)
}

/// [`paint`], with `faces[i]` the mesh faces pattern `i` was made on (a patch's
/// `source_face`s): its stitches take the colour of the nearest point on those faces only.
/// A missing or empty entry means the whole mesh.
pub fn paint_patches(
    mesh: &Mesh,
    patterns: &mut [PatchPattern],
    faces: &[Vec<u32>],
    solid: &[(String, [u8; 3])],
    max_colours: usize,
) -> Painted {
    let mut warnings = Vec::new();
    for (name, _) in solid {
        if !patterns.iter().any(|p| &p.name == name) {
            warnings.push(Warning::patch(
                name.clone(),
                "the seam file gives this patch a colour, but it has no pattern",
            ));
        }
    }
    // Fixed yarns: the distinct solid colours, in seam-file order.
    let mut fixed: Vec<[u8; 3]> = Vec::new();
    for (_, rgb) in solid {
        if !fixed.contains(rgb) {
            fixed.push(*rgb);
        }
    }
    if fixed.len() > max_colours {
        warnings.push(Warning::new(format!(
            "the seam file asks for {} solid colours, more than --colors {}: keeping them all",
            fixed.len(),
            max_colours
        )));
    }
    let solid_of = |name: &str| {
        solid
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, rgb)| fixed.iter().position(|f| f == rgb))
    };

    // Sample the surface under every painted stitch.
    let whole = Sampler::new(mesh);
    let samples: Vec<Vec<Option<[u8; 3]>>> = patterns
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let painted = solid_of(&p.name).is_none();
            let own = match faces.get(i) {
                Some(f) if painted && !f.is_empty() => Sampler::on_faces(mesh, f),
                _ => None,
            };
            let sampler = own.as_ref().or(whole.as_ref()).filter(|_| painted);
            p.rounds
                .iter()
                .flat_map(|r| &r.stitches)
                .map(|s| {
                    let sampler = sampler?;
                    let pos = DVec3::new(s.pos[0] as f64, s.pos[1] as f64, s.pos[2] as f64);
                    sampler.colour_at(pos)
                })
                .collect()
        })
        .collect();

    // Quantise: fixed yarns first (they never move), then free yarns chosen by k-means.
    let mut histogram: BTreeMap<[u8; 3], f64> = BTreeMap::new();
    for rgb in samples.iter().flatten().flatten() {
        *histogram.entry(*rgb).or_default() += 1.0;
    }
    let bins: Vec<(Lab3, f64)> = histogram.iter().map(|(c, w)| (lab_of(*c), *w)).collect();
    let fixed_lab: Vec<Lab3> = fixed.iter().map(|c| lab_of(*c)).collect();
    let total = max_colours.max(fixed.len()).max(1);
    let mut centres = kmeans(&bins, &fixed_lab, total);
    let any_unpainted = patterns
        .iter()
        .zip(&samples)
        .any(|(p, s)| solid_of(&p.name).is_none() && s.iter().any(|c| c.is_none()));
    let fallback = if bins.is_empty() {
        // Unpainted stitches of a model without paint: the default yarn, or a solid yarn
        // that already is that colour.
        if any_unpainted {
            let default = lab_of(DEFAULT_YARN);
            match centres.iter().position(|c| d2(*c, default) < 1.0) {
                Some(i) => i,
                None => {
                    centres.push(default);
                    centres.len() - 1
                }
            }
        } else {
            0
        }
    } else {
        // The heaviest yarn takes the few stitches whose face had no paint.
        let mut weight = vec![0.0; centres.len()];
        for (lab, w) in &bins {
            weight[nearest(*lab, &centres)] += w;
        }
        (0..centres.len())
            .max_by(|&a, &b| weight[a].total_cmp(&weight[b]).then(b.cmp(&a)))
            .unwrap_or(0)
    };
    if centres.is_empty() {
        centres.push(lab_of(DEFAULT_YARN));
    }

    // Assign, merge specks within each painted patch, drop yarns that only fill the borders
    // between two others, and merge the specks that leaves.
    let graphs: Vec<Option<Vec<Vec<usize>>>> = patterns
        .iter()
        .map(|p| solid_of(&p.name).is_none().then(|| neighbours(p)))
        .collect();
    let mut assigned: Vec<Vec<u16>> = patterns
        .iter()
        .zip(&samples)
        .map(|(p, s)| match solid_of(&p.name) {
            Some(f) => vec![f as u16; s.len()],
            None => s
                .iter()
                .map(|c| match c {
                    Some(rgb) => nearest(lab_of(*rgb), &centres) as u16,
                    None => fallback as u16,
                })
                .collect(),
        })
        .collect();
    let merge_all = |assigned: &mut [Vec<u16>]| {
        for (colours, graph) in assigned.iter_mut().zip(&graphs) {
            if let Some(graph) = graph {
                merge_specks(colours, graph, MIN_SPECK);
            }
        }
    };
    merge_all(&mut assigned);
    if drop_blends(&centres, fixed.len(), &samples, &mut assigned, &graphs) {
        merge_all(&mut assigned);
    }

    // Keep the yarns in use, most stitches first (ties: fixed before free, then by order).
    let mut count = vec![0usize; centres.len()];
    for c in assigned.iter().flatten() {
        count[*c as usize] += 1;
    }
    let mut order: Vec<usize> = (0..centres.len()).filter(|&i| count[i] > 0).collect();
    order.sort_by(|&a, &b| count[b].cmp(&count[a]).then(a.cmp(&b)));
    if order.is_empty() {
        order.push(0);
    }
    let mut remap = vec![0u16; centres.len()];
    for (new, &old) in order.iter().enumerate() {
        remap[old] = new as u16;
    }
    for (p, colours) in patterns.iter_mut().zip(&assigned) {
        for (st, c) in p
            .rounds
            .iter_mut()
            .flat_map(|r| &mut r.stitches)
            .zip(colours)
        {
            st.colour = remap[*c as usize];
        }
    }

    // Name the yarns: fixed ones are exactly their seam-file colour; the nearest unused name,
    // so two yarns are never called the same.
    let mut used: Vec<&'static str> = Vec::new();
    let palette = order
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let rgb = fixed.get(i).copied().unwrap_or_else(|| rgb_of(centres[i]));
            let names = nearest_names(rgb);
            let name = match names.iter().find(|n| !used.contains(n)) {
                Some(n) => {
                    used.push(n);
                    n.to_string()
                }
                None => format!("{} {}", names[0], k + 1),
            };
            Yarn { name, rgb }
        })
        .collect();
    Painted { palette, warnings }
}

/// A yarn whose colour lies within this ΔE of a mix of two other yarns may be a blend
/// of them (see [`drop_blends`]).
pub const BLEND_DELTA_E: f32 = 8.0;

/// Drops free yarns that are blends: colours between two other yarns A and B (an anti-aliased
/// texture edge, vertex colours interpolated across a border) whose stitches mostly lie where
/// A and B meet (A and B both within two steps). Such a yarn would only trace borders; its
/// stitches go to A or B, whichever their own colour is nearer. A small area of a genuine
/// in-between colour (Spot's light grey inner ears, between cream and grey) is kept because it
/// does not lie between areas of those two. Returns whether any yarn was dropped.
fn drop_blends(
    centres: &[Lab3],
    fixed: usize,
    samples: &[Vec<Option<[u8; 3]>>],
    assigned: &mut [Vec<u16>],
    graphs: &[Option<Vec<Vec<usize>>>],
) -> bool {
    let mut dropped = false;
    loop {
        let mut count = vec![0usize; centres.len()];
        for (colours, graph) in assigned.iter().zip(graphs) {
            if graph.is_some() {
                for c in colours {
                    count[*c as usize] += 1;
                }
            }
        }
        let mut yarns: Vec<usize> = (fixed..centres.len()).filter(|&y| count[y] > 0).collect();
        yarns.sort_by_key(|&y| (count[y], y));
        let alive: Vec<usize> = (0..centres.len()).filter(|&y| count[y] > 0).collect();
        let mut blend = None;
        'yarns: for &y in &yarns {
            // Pairs whose segment passes near y, nearest first.
            let mut pairs = Vec::new();
            for (i, &a) in alive.iter().enumerate() {
                for &b in &alive[i + 1..] {
                    if a == y || b == y {
                        continue;
                    }
                    let (d, t) = segment_distance(centres[y], centres[a], centres[b]);
                    if d <= BLEND_DELTA_E && (0.15..=0.85).contains(&t) {
                        pairs.push((d, a, b));
                    }
                }
            }
            pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
            for (_, a, b) in pairs {
                let (mut between, mut total) = (0usize, 0usize);
                for (colours, graph) in assigned.iter().zip(graphs) {
                    let Some(graph) = graph else { continue };
                    for (s, &c) in colours.iter().enumerate() {
                        if c as usize != y {
                            continue;
                        }
                        total += 1;
                        let (mut has_a, mut has_b) = (false, false);
                        for &t in &graph[s] {
                            for &u in std::iter::once(&t).chain(&graph[t]) {
                                has_a |= colours[u] as usize == a;
                                has_b |= colours[u] as usize == b;
                            }
                        }
                        between += usize::from(has_a && has_b);
                    }
                }
                if between * 2 >= total {
                    blend = Some((y, a, b));
                    break 'yarns;
                }
            }
        }
        let Some((y, a, b)) = blend else {
            return dropped;
        };
        dropped = true;
        for ((colours, graph), samples) in assigned.iter_mut().zip(graphs).zip(samples) {
            if graph.is_none() {
                continue;
            }
            for (c, sample) in colours.iter_mut().zip(samples) {
                if *c as usize == y {
                    let nearer_b = sample.is_some_and(|rgb| {
                        let lab = lab_of(rgb);
                        d2(lab, centres[b]) < d2(lab, centres[a])
                    });
                    *c = if nearer_b { b } else { a } as u16;
                }
            }
        }
    }
}

/// How far (ΔE) colour `p` is from every mix of colours `a` and `b` — mixes taken in RGB, as
/// texture filtering and vertex-colour interpolation make them — and at which mix (0 at a,
/// 1 at b).
fn segment_distance(p: Lab3, a: Lab3, b: Lab3) -> (f32, f32) {
    let (ra, rb) = (rgb_of(a), rgb_of(b));
    let mut best = (f32::INFINITY, 0.0);
    for k in 0..=64 {
        let t = k as f32 / 64.0;
        let mix = [0, 1, 2].map(|c| (ra[c] as f32 * (1.0 - t) + rb[c] as f32 * t).round() as u8);
        let d = d2(p, lab_of(mix));
        if d < best.0 {
            best = (d, t);
        }
    }
    (best.0.sqrt(), best.1)
}

/// Weighted k-means in CIELAB over histogram `bins` (colour, weight) with `fixed` centres that
/// never move, up to `k` centres in all. Deterministic: farthest-point seeding (weight × d²)
/// from the heaviest bin, then Lloyd iterations. A new centre is only added when some colour is
/// at least [`MIN_YARN_DELTA_E`] from every centre, so a two-colour model gets two yarns.
/// Hand-written: it is a few lines over a few thousand colours, and the crates for it are
/// random-seeded.
fn kmeans(bins: &[(Lab3, f64)], fixed: &[Lab3], k: usize) -> Vec<Lab3> {
    let mut centres: Vec<Lab3> = fixed.to_vec();
    if bins.is_empty() {
        return centres;
    }
    let min_d2 = MIN_YARN_DELTA_E * MIN_YARN_DELTA_E;
    let distance_to_centres = |lab: Lab3, centres: &[Lab3]| {
        centres
            .iter()
            .map(|c| d2(lab, *c))
            .fold(f32::INFINITY, f32::min)
    };
    if centres.is_empty() {
        let heaviest = bins
            .iter()
            .enumerate()
            .max_by(|(i, a), (j, b)| a.1.total_cmp(&b.1).then(j.cmp(i)))
            .map(|(i, _)| i)
            .unwrap_or(0);
        centres.push(bins[heaviest].0);
    }
    let seed = |centres: &mut Vec<Lab3>| {
        while centres.len() < k {
            let best = bins
                .iter()
                .enumerate()
                .map(|(i, (lab, w))| (i, distance_to_centres(*lab, centres), *w))
                .filter(|(_, d, _)| *d >= min_d2)
                .max_by(|a, b| {
                    (a.2 * a.1 as f64)
                        .total_cmp(&(b.2 * b.1 as f64))
                        .then(b.0.cmp(&a.0))
                });
            match best {
                Some((i, _, _)) => centres.push(bins[i].0),
                None => break,
            }
        }
    };
    seed(&mut centres);
    for _ in 0..3 {
        lloyd(bins, &mut centres, fixed.len());
        // Lloyd may merge or empty a centre; drop free centres that ended within
        // MIN_YARN_DELTA_E of another or with no colour, and seed again.
        let before = centres.len();
        let mut kept: Vec<Lab3> = centres[..fixed.len()].to_vec();
        let mut weight = vec![0.0; centres.len()];
        for (lab, w) in bins {
            weight[nearest(*lab, &centres)] += w;
        }
        for (i, c) in centres.iter().enumerate().skip(fixed.len()) {
            if weight[i] > 0.0 && distance_to_centres(*c, &kept) >= min_d2 {
                kept.push(*c);
            }
        }
        if kept.len() == before {
            break;
        }
        centres = kept;
        seed(&mut centres);
    }
    centres
}

fn lloyd(bins: &[(Lab3, f64)], centres: &mut [Lab3], fixed: usize) {
    let mut assignment = vec![usize::MAX; bins.len()];
    for _ in 0..100 {
        let mut changed = false;
        for (b, (lab, _)) in bins.iter().enumerate() {
            let n = nearest(*lab, centres);
            if assignment[b] != n {
                assignment[b] = n;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let mut sum = vec![([0.0f64; 3], 0.0f64); centres.len()];
        for ((lab, w), &a) in bins.iter().zip(&assignment) {
            for (acc, c) in sum[a].0.iter_mut().zip(lab) {
                *acc += *c as f64 * w;
            }
            sum[a].1 += w;
        }
        for (i, (s, w)) in sum.iter().enumerate().skip(fixed) {
            if *w > 0.0 {
                centres[i] = s.map(|v| (v / w) as f32);
            }
        }
    }
}

/// Each stitch's neighbours (flat stitch indices in working order): the stitches before and
/// after it in its round, and the nearest stitch (by position) in the rounds below and above,
/// both ways, so the graph is symmetric.
fn neighbours(pattern: &PatchPattern) -> Vec<Vec<usize>> {
    let mut offsets = Vec::with_capacity(pattern.rounds.len());
    let mut n = 0;
    for r in &pattern.rounds {
        offsets.push(n);
        n += r.stitches.len();
    }
    let mut edges: Vec<Vec<usize>> = vec![Vec::new(); n];
    let link = |a: usize, b: usize, edges: &mut Vec<Vec<usize>>| {
        if a != b {
            edges[a].push(b);
            edges[b].push(a);
        }
    };
    let pos = |s: &crate::pattern::Stitch| glam::Vec3::from_array(s.pos);
    for (r, round) in pattern.rounds.iter().enumerate() {
        let len = round.stitches.len();
        for i in 0..len {
            if len > 1 {
                link(offsets[r] + i, offsets[r] + (i + 1) % len, &mut edges);
            }
        }
        let Some(next) = pattern.rounds.get(r + 1) else {
            continue;
        };
        if next.stitches.is_empty() || len == 0 {
            continue;
        }
        // Brute force: rounds have at most a few hundred stitches.
        let nearest_in = |p: glam::Vec3, round: &crate::pattern::Round| {
            let mut best = (0, f32::INFINITY);
            for (j, s) in round.stitches.iter().enumerate() {
                let d = pos(s).distance_squared(p);
                if d < best.1 {
                    best = (j, d);
                }
            }
            best.0
        };
        for (i, s) in round.stitches.iter().enumerate() {
            let j = nearest_in(pos(s), next);
            link(offsets[r] + i, offsets[r + 1] + j, &mut edges);
        }
        for (j, s) in next.stitches.iter().enumerate() {
            let i = nearest_in(pos(s), round);
            link(offsets[r] + i, offsets[r + 1] + j, &mut edges);
        }
    }
    for e in &mut edges {
        e.sort_unstable();
        e.dedup();
    }
    edges
}

/// Recolours every connected area of one colour smaller than `min_size` stitches with the
/// colour most of its outside neighbours have (ties: the lower yarn index), until none is left.
fn merge_specks(colours: &mut [u16], neighbours: &[Vec<usize>], min_size: usize) {
    let n = colours.len();
    for _ in 0..16 {
        let mut changed = false;
        let mut seen = vec![false; n];
        for start in 0..n {
            if seen[start] {
                continue;
            }
            let colour = colours[start];
            let mut component = vec![start];
            seen[start] = true;
            let mut k = 0;
            while k < component.len() {
                let s = component[k];
                k += 1;
                for &t in &neighbours[s] {
                    if !seen[t] && colours[t] == colour {
                        seen[t] = true;
                        component.push(t);
                    }
                }
            }
            if component.len() >= min_size {
                continue;
            }
            let mut around: BTreeMap<u16, usize> = BTreeMap::new();
            for &s in &component {
                for &t in &neighbours[s] {
                    if colours[t] != colour {
                        *around.entry(colours[t]).or_default() += 1;
                    }
                }
            }
            let best = around
                .iter()
                .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
                .map(|(c, _)| *c);
            if let Some(c) = best {
                for &s in &component {
                    colours[s] = c;
                }
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

/// Where the yarn changes in `pattern`, in working order (the spiral runs on from one round
/// into the next, so a change at the first stitch of a round counts too).
pub fn changes(pattern: &PatchPattern) -> Vec<ColourChange> {
    let mut out = Vec::new();
    let mut previous: Option<u16> = None;
    for (r, round) in pattern.rounds.iter().enumerate() {
        for (s, st) in round.stitches.iter().enumerate() {
            if let Some(from) = previous
                && from != st.colour
            {
                out.push(ColourChange {
                    round: r + 1,
                    stitch: s + 1,
                    from,
                    to: st.colour,
                });
            }
            previous = Some(st.colour);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_hex_and_names() {
        assert_eq!(parse_colour("#8b5a2b"), Some([0x8b, 0x5a, 0x2b]));
        assert_eq!(parse_colour("ff0000"), Some([255, 0, 0]));
        assert_eq!(parse_colour("#fff"), Some([255, 255, 255]));
        assert_eq!(parse_colour("Dark_Gray"), parse_colour("dark grey"));
        assert!(parse_colour("dark grey").is_some());
        assert_eq!(parse_colour("#12345"), None);
        assert_eq!(parse_colour("chartreuse-ish"), None);
        assert_eq!(parse_colour(""), None);
    }

    #[test]
    fn names_round_trip_and_are_distinct() {
        for (name, rgb) in NAMES {
            assert_eq!(name_of(*rgb), *name);
        }
        assert_eq!(name_of([255, 0, 0]), "red");
        assert_eq!(name_of([0, 0, 255]), "blue");
        assert_eq!(name_of([0, 0, 0]), "black");
    }

    #[test]
    fn texture_v_zero_is_the_bottom_row() {
        // 1 × 2 image: top row red, bottom row blue.
        let t = crate::mesh::Texture {
            width: 1,
            height: 2,
            rgb: vec![255, 0, 0, 0, 0, 255],
        };
        assert_eq!(sample_texture(&t, 0.5, 0.0), Some([0, 0, 255]));
        assert_eq!(sample_texture(&t, 0.5, 1.0), Some([255, 0, 0]));
        assert_eq!(sample_texture(&t, 0.5, 0.5), Some([128, 0, 128]));
        assert_eq!(sample_texture(&t, f64::NAN, 0.5), None);
        let broken = crate::mesh::Texture {
            width: 4,
            height: 4,
            rgb: vec![0; 5],
        };
        assert_eq!(sample_texture(&broken, 0.5, 0.5), None);
    }

    #[test]
    fn specks_merge_into_their_surroundings() {
        // A ring of 12 with two odd stitches, and a lone stitch of a third colour.
        let mut colours = vec![0u16; 12];
        colours[3] = 1;
        colours[4] = 1;
        colours[9] = 2;
        let neighbours: Vec<Vec<usize>> =
            (0..12).map(|i| vec![(i + 11) % 12, (i + 1) % 12]).collect();
        merge_specks(&mut colours, &neighbours, 3);
        assert_eq!(colours, vec![0; 12]);
        // An area of the minimum size stays.
        let mut colours = vec![0u16; 12];
        colours[3..6].fill(1);
        merge_specks(&mut colours, &neighbours, 3);
        assert_eq!(colours.iter().filter(|&&c| c == 1).count(), 3);
    }

    #[test]
    fn kmeans_finds_two_colours_not_six() {
        let red = lab_of([200, 30, 35]);
        let blue = lab_of([40, 90, 190]);
        let bins = vec![(red, 100.0), (blue, 80.0), (lab_of([201, 31, 35]), 5.0)];
        let centres = kmeans(&bins, &[], 6);
        assert_eq!(centres.len(), 2);
    }
}
