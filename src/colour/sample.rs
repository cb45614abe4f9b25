//! Sampling the model's paint: the colour of the surface nearest to a point.
//!
//! Which paint wins on a face (decided here, for every model): its material's texture when the
//! face has UVs, else the vertex colours, else its material's `Kd`. Vertex colours beat `Kd`
//! because exporters write a default material (Blender's `Kd 0.8 0.8 0.8`) beside vertex
//! colours, so the vertex colours are the finer, deliberate paint. A texture is not multiplied
//! by `Kd` for the same reason: `Kd` beside a `map_Kd` is usually a placeholder.

use glam::DVec3;

use crate::mesh::closest::SurfaceIndex;
use crate::mesh::{Material, Mesh, Texture};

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
    FacePaint::of(mesh, t).at(bary)
}

/// The paint of one triangle, looked up once for [`FacePaint::at`] to colour many points of
/// it (the face finder samples every face at nine).
pub(super) struct FacePaint<'a> {
    material: Option<&'a Material>,
    /// Its material's texture and its corners' UVs, when it has both.
    texture: Option<(&'a Texture, &'a [[f32; 2]; 3])>,
    vertex: VertexPaint<'a>,
}

/// A triangle's vertex colours.
enum VertexPaint<'a> {
    /// The mesh has none (or not for every corner of it): the material's `Kd` then.
    Missing,
    /// The mesh has vertex colours but no such triangle: no paint.
    NoTriangle,
    Corners([&'a [f32; 3]; 3]),
}

impl<'a> FacePaint<'a> {
    pub(super) fn of(mesh: &'a Mesh, t: usize) -> FacePaint<'a> {
        let material = mesh
            .face_material
            .as_ref()
            .and_then(|m| m.get(t))
            .and_then(|&i| mesh.materials.get(i as usize));
        let texture = material
            .and_then(|m| m.texture.as_ref())
            .zip(mesh.corner_uv.as_ref().and_then(|c| c.get(t)));
        let vertex = match (&mesh.vertex_colour, mesh.triangles.get(t)) {
            (None, _) => VertexPaint::Missing,
            (Some(_), None) => VertexPaint::NoTriangle,
            (Some(colours), Some(tri)) => {
                let corner = |k: usize| colours.get(tri[k] as usize);
                match (corner(0), corner(1), corner(2)) {
                    (Some(a), Some(b), Some(c)) => VertexPaint::Corners([a, b, c]),
                    _ => VertexPaint::Missing,
                }
            }
        };
        FacePaint {
            material,
            texture,
            vertex,
        }
    }

    /// The colour at barycentric coordinates `bary`, or `None` where there is no paint.
    pub(super) fn at(&self, bary: [f64; 3]) -> Option<[u8; 3]> {
        if let Some((texture, uv)) = self.texture {
            let u: f64 = (0..3).map(|k| bary[k] * uv[k][0] as f64).sum();
            let v: f64 = (0..3).map(|k| bary[k] * uv[k][1] as f64).sum();
            if let Some(c) = sample_texture(texture, u, v) {
                return Some(c);
            }
        }
        match self.vertex {
            VertexPaint::NoTriangle => return None,
            VertexPaint::Corners([a, b, c]) => {
                let mix = [0, 1, 2].map(|ch| {
                    bary[0] * a[ch] as f64 + bary[1] * b[ch] as f64 + bary[2] * c[ch] as f64
                });
                return Some(mix.map(unit_to_byte));
            }
            VertexPaint::Missing => {}
        }
        self.material
            .map(|m| m.diffuse.map(|c| unit_to_byte(c as f64)))
    }
}

/// Bilinear lookup of `texture` at `(u, v)`; v = 0 is the bottom row of the image (OBJ).
/// Coordinates outside 0..1 repeat. `None` for an empty or malformed texture.
#[inline]
pub fn sample_texture(texture: &Texture, u: f64, v: f64) -> Option<[u8; 3]> {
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
    let ((x0, xi), (y0, yi)) = (floor(x), floor(y));
    let (fx, fy) = (x - x0, y - y0);
    let clampi = |i: i64, n: usize| i.clamp(0, n as i64 - 1) as usize;
    let (xa, xb) = (clampi(xi, w), clampi(xi + 1, w));
    let (ya, yb) = (clampi(yi, h), clampi(yi + 1, h));
    // The four texels, each its three channels (indexed once, not per channel).
    let texel = |x: usize, y: usize| {
        let i = (y * w + x) * 3;
        let t = &texture.rgb[i..i + 3];
        [t[0] as f64, t[1] as f64, t[2] as f64]
    };
    let (a, b, c, d) = (texel(xa, ya), texel(xb, ya), texel(xa, yb), texel(xb, yb));
    let mut out = [0u8; 3];
    for ch in 0..3 {
        let top = a[ch] * (1.0 - fx) + b[ch] * fx;
        let bottom = c[ch] * (1.0 - fx) + d[ch] * fx;
        out[ch] = to_byte(top * (1.0 - fy) + bottom * fy);
    }
    Some(out)
}

/// `x.floor()` (but 0 for −0), as a float and a whole number, for a finite `x` of magnitude
/// under 2⁵² (a texel coordinate): truncation, one down below zero. By hand because the baseline
/// x86-64 target has no rounding instruction and `floor` is a call into software.
fn floor(x: f64) -> (f64, i64) {
    let t = x as i64;
    if (t as f64) > x {
        ((t - 1) as f64, t - 1)
    } else {
        (t as f64, t)
    }
}

/// `v.round().clamp(0.0, 255.0) as u8` (halves away from zero; NaN and below zero 0),
/// without `round`'s software call (see [`floor`]): below 255 the fraction `v - trunc(v)`
/// is exact.
fn to_byte(v: f64) -> u8 {
    if v.is_nan() || v <= 0.0 {
        return 0;
    }
    if v >= 255.0 {
        return 255;
    }
    let t = v as u8;
    t + u8::from(v - f64::from(t) >= 0.5)
}

fn unit_to_byte(c: f64) -> u8 {
    // NaN becomes 0 through the saturating cast.
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_and_bytes_are_the_library_s() {
        let mut z = 11u64;
        let mut next = move || {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut values = vec![
            0.0, -0.0, 0.5, -0.5, 254.5, 255.0, 255.5, -1.0, 1e-300, -1e-300,
        ];
        for k in -3..300 {
            let k = f64::from(k);
            for x in [k, k + 0.5, k - 0.5] {
                values.extend([x, x.next_up(), x.next_down()]);
            }
        }
        values.extend((0..20_000).map(|_| next() * 1100.0 - 50.0));
        for x in values {
            let (f, i) = floor(x);
            // The same number (−0 becomes 0, which `sample_texture` cannot tell apart).
            assert!(f == x.floor() && i == x.floor() as i64, "{x}");
            assert_eq!(to_byte(x), x.round().clamp(0.0, 255.0) as u8, "{x}");
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(to_byte(x), x.round().clamp(0.0, 255.0) as u8, "{x}");
        }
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
}
