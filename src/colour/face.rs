//! The face: a model's small dark painted features become safety eyes and embroidery.
//!
//! Entry point: [`find_face`]. In steps:
//!
//! 1. **Dark paint.** Every mesh face is sampled at the centres of its nine sub-triangles
//!    (so a painted eye smaller than a face is still seen). A sample is dark when its CIELAB
//!    lightness is at most [`DARK_L`] and at least [`DARKER_BY`] below the median lightness of
//!    its piece's paint.
//! 2. **Features.** Faces with dark samples, joined across shared edges, are features: each has
//!    its dark area, middle, long axis, length and width (from the spread of its dark samples on
//!    its own plane), colour, and the piece under its middle.
//! 3. **Eyes.** Of the round features (length at most [`EYE_MAX_ASPECT`] × width) from
//!    [`EYE_MIN_MM`] to [`EYE_MAX_MM`] across, the eyes are the pair most alike in size (at most
//!    [`EYE_PAIR_RATIO`] apart), between 1.2 and 8 eye sizes apart, darkest first. Each becomes a
//!    safety eye of the [`EYE_SIZES_MM`] size nearest its painted diameter, placed between the two
//!    rounds it lies between, above the nearest stitch of the lower one.
//! 4. **Embroidery.** The other features no bigger than [`EMBROIDERY_MAX_MM`] and near the eyes
//!    (within [`FACE_REACH`] eye spacings of their middle) are embroidered: a line (length at least
//!    [`LINE_ASPECT`] × width) in back stitch (a mouth), an area in satin stitch (a nose, or two
//!    nostrils).
//!
//! The stitches under every feature are returned too: the colour plan treats them as hidden
//! (they take the colour around them), so an eye is never also worked in tapestry.
//! No face without a pair of eyes: a lone dark patch of paint is left to the colour plan.

use std::collections::HashMap;

use glam::{DVec3, Vec3};

use super::names::name_of;
use super::palette::lab_of;
use super::sample::{FacePaint, has_paint};
use crate::mesh::Mesh;
use crate::pattern::PatchPattern;
use crate::project::{Embroidery, EmbroideryStitch, Face, SafetyEye};

/// Safety eye sizes sold for toys, in mm (the diameter of the eye).
pub const EYE_SIZES_MM: [u32; 11] = [6, 8, 9, 10, 12, 15, 18, 20, 24, 26, 30];
/// The darkest paint a feature may be made of is any; the lightest is this CIELAB L*.
pub const DARK_L: f32 = 45.0;
/// A feature is at least this much darker (L*) than the paint of its piece.
pub const DARKER_BY: f32 = 25.0;
/// An eye is round: its length at most this many times its width.
pub const EYE_MAX_ASPECT: f64 = 2.2;
/// Painted eyes from this diameter (mm; smaller dark dots are noise or nostrils)...
pub const EYE_MIN_MM: f64 = 2.0;
/// ... to this one (a bigger dark area is a patch of colour, not an eye).
pub const EYE_MAX_MM: f64 = 30.0;
/// The two eyes of a pair differ in diameter by at most this factor.
pub const EYE_PAIR_RATIO: f64 = 1.5;
/// A feature this long (mm) or longer is colour work, not embroidery.
pub const EMBROIDERY_MAX_MM: f64 = 40.0;
/// Embroidery lies within this many eye spacings of the middle between the eyes.
pub const FACE_REACH: f64 = 2.5;
/// A feature at least this many times longer than wide is a line.
pub const LINE_ASPECT: f64 = 3.0;

/// What [`find_face`] finds: the face, and for every pattern which of its stitches (in working
/// order) lie under a feature.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceFound {
    pub face: Face,
    pub hidden: Vec<Vec<bool>>,
}

/// Finds the face of a painted model (see the module doc).
///
/// * `mesh`: the model in the stitches' units (millimetres in the pipeline).
/// * `patterns`: the pieces, with stitch positions on the mesh.
/// * `faces[i]`: the mesh faces pattern `i` was made on (may be empty: then every face is
///   judged against the whole model's paint).
/// * `stitch_mm`: the stitch width.
pub fn find_face(
    mesh: &Mesh,
    patterns: &[PatchPattern],
    faces: &[Vec<u32>],
    stitch_mm: f64,
) -> FaceFound {
    let mut found = FaceFound {
        face: Face::default(),
        hidden: patterns
            .iter()
            .map(|p| vec![false; p.stitch_count()])
            .collect(),
    };
    if !has_paint(mesh) || patterns.is_empty() {
        return found;
    }
    let features = features(mesh, patterns, faces);
    let Some((a, b)) = eye_pair(&features) else {
        return found;
    };
    let middle = (features[a].centre + features[b].centre) / 2.0;
    let spacing = features[a].centre.distance(features[b].centre);
    // A pair is bought as one size: the one nearest their mean painted diameter.
    let size_mm = eye_size((features[a].diameter() + features[b].diameter()) / 2.0);
    for k in [a, b] {
        let f = &features[k];
        let p = &patterns[f.piece];
        if let Some(eye) = safety_eye(p, f, size_mm) {
            found.face.eyes.push(eye);
            hide(&mut found.hidden[f.piece], p, f, stitch_mm);
        }
    }
    let mut rest: Vec<&Feature> = features
        .iter()
        .enumerate()
        .filter(|(k, f)| {
            *k != a
                && *k != b
                && f.length <= EMBROIDERY_MAX_MM
                && f.centre.distance(middle) <= FACE_REACH * spacing
        })
        .map(|(_, f)| f)
        .collect();
    rest.sort_by(|x, y| y.area.total_cmp(&x.area));
    let areas = rest.iter().filter(|f| !f.is_line()).count();
    let mut lines = 0;
    for f in rest {
        let p = &patterns[f.piece];
        let what = if f.is_line() {
            lines += 1;
            if lines == 1 { "mouth" } else { "line" }
        } else if areas == 2 {
            "nostril"
        } else if found.face.embroidery.iter().any(|e| e.what == "nose") {
            "mark"
        } else {
            "nose"
        };
        if let Some(e) = embroidery(p, f, what) {
            found.face.embroidery.push(e);
            hide(&mut found.hidden[f.piece], p, f, stitch_mm);
        }
    }
    found
}

/// A connected area of dark paint.
#[derive(Clone, Debug)]
struct Feature {
    /// The pattern under its middle.
    piece: usize,
    /// Its middle, on the surface.
    centre: DVec3,
    /// The direction it is longest in.
    axis: DVec3,
    /// Dark area, mm².
    area: f64,
    /// Extent along its long axis and across it, mm.
    length: f64,
    width: f64,
    /// Mean colour of its dark paint.
    rgb: [u8; 3],
    /// Mean lightness of its dark paint.
    lightness: f32,
}

impl Feature {
    /// The diameter of a disc of its area.
    fn diameter(&self) -> f64 {
        2.0 * (self.area / std::f64::consts::PI).sqrt()
    }

    fn is_line(&self) -> bool {
        self.length >= LINE_ASPECT * self.width.max(1e-9)
    }

    fn is_round(&self) -> bool {
        self.length <= EYE_MAX_ASPECT * self.width
    }
}

/// Barycentric centres of the 9 sub-triangles of a triangle cut in thirds.
fn sample_points() -> Vec<[f64; 3]> {
    let n = 3.0;
    let mut out = Vec::with_capacity(9);
    for i in 0..3 {
        for j in 0..3 - i {
            let (a, b) = ((i as f64 + 1.0 / 3.0) / n, (j as f64 + 1.0 / 3.0) / n);
            out.push([a, b, 1.0 - a - b]);
            if i + j < 2 {
                let (a, b) = ((i as f64 + 2.0 / 3.0) / n, (j as f64 + 2.0 / 3.0) / n);
                out.push([a, b, 1.0 - a - b]);
            }
        }
    }
    out
}

/// Steps 1 and 2 of the module doc.
fn features(mesh: &Mesh, patterns: &[PatchPattern], faces: &[Vec<u32>]) -> Vec<Feature> {
    let nt = mesh.triangles.len();
    let nv = mesh.positions.len();
    // The piece each mesh face belongs to (the first pattern made on it).
    let mut piece_of: Vec<Option<usize>> = vec![None; nt];
    for (i, list) in faces.iter().enumerate().take(patterns.len()) {
        for &f in list {
            if let Some(slot) = piece_of.get_mut(f as usize)
                && slot.is_none()
            {
                *slot = Some(i);
            }
        }
    }
    let points = sample_points();
    // Per face: its samples' lightness and colour, face after face (those of face `t` are
    // `sampled[sample_start[t]..sample_start[t + 1]]`).
    let mut sampled: Vec<(f32, [u8; 3])> = Vec::with_capacity(nt * points.len());
    let mut sample_start: Vec<usize> = Vec::with_capacity(nt + 1);
    let mut lightness: Vec<Vec<f32>> = vec![Vec::new(); patterns.len() + 1];
    // A texture's samples repeat their colours: each colour's lightness is worked out once.
    let mut lightness_of: HashMap<[u8; 3], f32, foldhash::fast::FixedState> = HashMap::default();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        sample_start.push(sampled.len());
        if tri.iter().any(|&v| v as usize >= nv) {
            continue;
        }
        let paint = FacePaint::of(mesh, t);
        for bary in &points {
            if let Some(rgb) = paint.at(*bary) {
                let l = *lightness_of.entry(rgb).or_insert_with(|| lab_of(rgb)[0]);
                sampled.push((l, rgb));
                lightness[piece_of[t].unwrap_or(patterns.len())].push(l);
            }
        }
    }
    sample_start.push(sampled.len());
    let samples = |t: usize| &sampled[sample_start[t]..sample_start[t + 1]];
    let mut all: Vec<f32> = lightness.iter().flatten().copied().collect();
    let overall = median(&mut all);
    let reference: Vec<f32> = lightness
        .iter_mut()
        .map(|l| if l.len() >= 20 { median(l) } else { overall })
        .collect();
    let dark_at = |t: usize, l: f32| {
        let r = reference[piece_of[t].unwrap_or(patterns.len())];
        l <= DARK_L && l <= r - DARKER_BY
    };
    let dark: Vec<bool> = (0..nt)
        .map(|t| samples(t).iter().any(|&(l, _)| dark_at(t, l)))
        .collect();
    // Dark faces joined across shared edges.
    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for t in (0..nt).filter(|&t| dark[t]) {
        let tri = mesh.triangles[t];
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    let mut seen = vec![false; nt];
    let mut out = Vec::new();
    let stitches: Vec<Vec<Vec3>> = patterns
        .iter()
        .map(|p| {
            p.rounds
                .iter()
                .flat_map(|r| &r.stitches)
                .map(|s| Vec3::from_array(s.pos))
                .collect()
        })
        .collect();
    for start in 0..nt {
        if !dark[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        let mut group = vec![start];
        let mut k = 0;
        while k < group.len() {
            let t = group[k];
            k += 1;
            let tri = mesh.triangles[t];
            for e in 0..3 {
                let (a, b) = (tri[e], tri[(e + 1) % 3]);
                for &u in edges.get(&(a.min(b), a.max(b))).into_iter().flatten() {
                    if !seen[u] {
                        seen[u] = true;
                        group.push(u);
                    }
                }
            }
        }
        // The dark samples: position, weight (area), colour.
        let mut pts: Vec<(DVec3, f64)> = Vec::new();
        let mut rgb = [0.0f64; 3];
        let (mut l_sum, mut normal) = (0.0f64, DVec3::ZERO);
        for &t in &group {
            let [a, b, c] = mesh.triangles[t].map(|v| mesh.positions[v as usize]);
            let n = (b - a).cross(c - a);
            normal += n;
            let w = n.length() / 2.0 / points.len() as f64;
            for (bary, (l, col)) in points.iter().zip(samples(t)) {
                if dark_at(t, *l) {
                    pts.push((a * bary[0] + b * bary[1] + c * bary[2], w));
                    for ch in 0..3 {
                        rgb[ch] += col[ch] as f64 * w;
                    }
                    l_sum += *l as f64 * w;
                }
            }
        }
        let area: f64 = pts.iter().map(|p| p.1).sum();
        if area <= 0.0 {
            continue;
        }
        let centre = pts.iter().map(|(p, w)| *p * *w).sum::<DVec3>() / area;
        let (axis, length, width) = spread(&pts, centre, normal, area);
        // The piece under its middle: the one with the nearest stitch.
        let at = centre.as_vec3();
        let Some(piece) = (0..patterns.len())
            .filter_map(|i| {
                let d = stitches[i]
                    .iter()
                    .map(|s| s.distance_squared(at))
                    .fold(f32::INFINITY, f32::min);
                d.is_finite().then_some((i, d))
            })
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(i, _)| i)
        else {
            continue;
        };
        out.push(Feature {
            piece,
            centre,
            axis,
            area,
            length,
            width,
            rgb: rgb.map(|c| (c / area).round().clamp(0.0, 255.0) as u8),
            lightness: (l_sum / area) as f32,
        });
    }
    out
}

fn median(values: &mut [f32]) -> f32 {
    if values.is_empty() {
        return 100.0;
    }
    // The middle of the sorted order, found without sorting the rest.
    *values
        .select_nth_unstable_by(values.len() / 2, f32::total_cmp)
        .1
}

/// The long axis of weighted points on the plane of `normal`, and their extent along and
/// across it (a uniform ellipse of semi-axis a has variance a²/4 along it: extent 4σ).
fn spread(pts: &[(DVec3, f64)], centre: DVec3, normal: DVec3, area: f64) -> (DVec3, f64, f64) {
    let n = normal.try_normalize().unwrap_or(DVec3::Z);
    let u = n.any_orthonormal_vector();
    let v = n.cross(u);
    let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
    for (p, w) in pts {
        let d = *p - centre;
        let (x, y) = (d.dot(u), d.dot(v));
        xx += x * x * w;
        yy += y * y * w;
        xy += x * y * w;
    }
    let (xx, yy, xy) = (xx / area, yy / area, xy / area);
    let mean = (xx + yy) / 2.0;
    let root = (((xx - yy) / 2.0).powi(2) + xy * xy).sqrt();
    let (big, small) = (mean + root, (mean - root).max(0.0));
    let angle = 0.5 * (2.0 * xy).atan2(xx - yy);
    let axis = u * angle.cos() + v * angle.sin();
    // A feature is at least as wide as its area allows for its length.
    let length = 4.0 * big.sqrt();
    let width = (4.0 * small.sqrt()).max(if length > 0.0 {
        4.0 * area / (std::f64::consts::PI * length)
    } else {
        0.0
    });
    (axis, length.max(width), width)
}

/// Step 3: the two features that are the eyes, if any pair qualifies: alike in size, apart
/// by 1.2 to 8 eye sizes; of those, the darkest pair, then the biggest.
fn eye_pair(features: &[Feature]) -> Option<(usize, usize)> {
    let candidates: Vec<usize> = (0..features.len())
        .filter(|&k| {
            let f = &features[k];
            f.is_round() && (EYE_MIN_MM..=EYE_MAX_MM).contains(&f.diameter())
        })
        .collect();
    let mut best: Option<(f32, f64, usize, usize)> = None;
    for (i, &a) in candidates.iter().enumerate() {
        for &b in &candidates[i + 1..] {
            let (fa, fb) = (&features[a], &features[b]);
            let (da, db) = (fa.diameter(), fb.diameter());
            let size = da.max(db);
            if size > EYE_PAIR_RATIO * da.min(db) {
                continue;
            }
            let apart = fa.centre.distance(fb.centre);
            if apart < 1.2 * size || apart > 8.0 * size {
                continue;
            }
            // Darkness counted in steps of 10 L*, so a pair of black eyes beats grey spots.
            let dark = (fa.lightness.max(fb.lightness) / 10.0).floor();
            let better = match best {
                None => true,
                Some((d, s, _, _)) => dark < d || (dark == d && size > s),
            };
            if better {
                best = Some((dark, size, a, b));
            }
        }
    }
    best.map(|(_, _, a, b)| (a, b))
}

/// The nearest stitch of `p` to `at`: (round, stitch), 0-based, and the squared distance.
fn nearest_in(
    p: &PatchPattern,
    at: Vec3,
    rounds: std::ops::Range<usize>,
) -> Option<(usize, usize, f32)> {
    let mut best: Option<(usize, usize, f32)> = None;
    for r in rounds {
        let Some(round) = p.rounds.get(r) else {
            continue;
        };
        for (s, st) in round.stitches.iter().enumerate() {
            let d = Vec3::from_array(st.pos).distance_squared(at);
            if best.is_none_or(|b| d < b.2) {
                best = Some((r, s, d));
            }
        }
    }
    best
}

/// The standard eye size nearest a painted diameter (mm).
pub fn eye_size(painted_mm: f64) -> u32 {
    EYE_SIZES_MM
        .iter()
        .copied()
        .min_by(|a, b| {
            (*a as f64 - painted_mm)
                .abs()
                .total_cmp(&(*b as f64 - painted_mm).abs())
        })
        .unwrap_or(EYE_SIZES_MM[0])
}

/// Where a safety eye of `size_mm` goes: between the two rounds it lies between, above the
/// nearest stitch of the lower one. `None` on a piece of one round.
fn safety_eye(p: &PatchPattern, f: &Feature, size_mm: u32) -> Option<SafetyEye> {
    let n = p.rounds.len();
    if n < 2 {
        return None;
    }
    let at = f.centre.as_vec3();
    let (r, _, _) = nearest_in(p, at, 0..n)?;
    let lower = if r == 0 {
        0
    } else if r + 1 == n {
        r - 1
    } else {
        let below = nearest_in(p, at, r - 1..r).map_or(f32::INFINITY, |b| b.2);
        let above = nearest_in(p, at, r + 1..r + 2).map_or(f32::INFINITY, |b| b.2);
        if above <= below { r } else { r - 1 }
    };
    let (_, s, _) = nearest_in(p, at, lower..lower + 1)?;
    Some(SafetyEye {
        patch: p.name.clone(),
        round: lower + 1,
        stitch: s + 1,
        size_mm,
        painted_mm: f.diameter() as f32,
        pos: at.to_array(),
    })
}

/// Step 4: one embroidered feature, placed on the stitches of `p`.
fn embroidery(p: &PatchPattern, f: &Feature, what: &str) -> Option<Embroidery> {
    let all = 0..p.rounds.len();
    let place =
        |at: DVec3| nearest_in(p, at.as_vec3(), all.clone()).map(|(r, s, _)| [r + 1, s + 1]);
    let centre = place(f.centre)?;
    let half = f.axis * (f.length / 2.0);
    let ends = [place(f.centre - half)?, place(f.centre + half)?];
    let lo = ends.iter().chain([&centre]).map(|e| e[0]).min()?;
    let hi = ends.iter().chain([&centre]).map(|e| e[0]).max()?;
    Some(Embroidery {
        patch: p.name.clone(),
        what: what.to_string(),
        stitch: if f.is_line() {
            EmbroideryStitch::Back
        } else {
            EmbroideryStitch::Satin
        },
        rounds: [lo, hi],
        centre,
        ends,
        size_mm: [f.length as f32, f.width as f32],
        rgb: f.rgb,
        yarn: name_of(f.rgb).to_string(),
        pos: f.centre.as_vec3().to_array(),
    })
}

/// Marks the stitches of `p` under feature `f`: within half a stitch of it (of the segment
/// along its long axis, widened by half its width), and always the nearest one.
fn hide(hidden: &mut [bool], p: &PatchPattern, f: &Feature, stitch_mm: f64) {
    let half = f.axis * ((f.length - f.width).max(0.0) / 2.0);
    let (a, b) = (f.centre - half, f.centre + half);
    let reach = f.width / 2.0 + stitch_mm / 2.0;
    let mut nearest = (usize::MAX, f64::INFINITY);
    for (i, s) in p.rounds.iter().flat_map(|r| &r.stitches).enumerate() {
        let q = Vec3::from_array(s.pos).as_dvec3();
        let d = q.distance(crate::geom::closest_on_segment(q, a, b));
        if d <= reach {
            hidden[i] = true;
        }
        if d < nearest.1 {
            nearest = (i, d);
        }
    }
    if let Some(h) = hidden.get_mut(nearest.0) {
        *h = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eye_sizes_are_the_nearest_sold() {
        assert_eq!(eye_size(3.0), 6);
        assert_eq!(eye_size(6.4), 6);
        assert_eq!(eye_size(8.6), 9);
        assert_eq!(eye_size(11.2), 12);
        assert_eq!(eye_size(80.0), 30);
    }

    #[test]
    fn nine_samples_inside_the_triangle() {
        let pts = sample_points();
        assert_eq!(pts.len(), 9);
        for b in &pts {
            assert!(b.iter().all(|&x| x > 0.0 && x < 1.0), "{b:?}");
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        let mean: [f64; 3] = [0, 1, 2].map(|k| pts.iter().map(|b| b[k]).sum::<f64>() / 9.0);
        assert!(mean.iter().all(|m| (m - 1.0 / 3.0).abs() < 1e-12));
    }

    #[test]
    fn a_disc_spreads_to_its_diameter() {
        // Points filling a disc of radius 5 on the xy plane.
        let mut pts = Vec::new();
        for i in -50..=50 {
            for j in -50..=50 {
                let (x, y) = (i as f64 / 10.0, j as f64 / 10.0);
                if x * x + y * y <= 25.0 {
                    pts.push((DVec3::new(x, y, 0.0), 0.01));
                }
            }
        }
        let area: f64 = pts.iter().map(|p| p.1).sum();
        let (_, length, width) = spread(&pts, DVec3::ZERO, DVec3::Z, area);
        assert!((length - 10.0).abs() < 0.3, "{length}");
        assert!((width - 10.0).abs() < 0.3, "{width}");
    }
}
