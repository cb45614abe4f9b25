//! The input surface: a triangle mesh read from an OBJ and cleaned into one consistent surface.
//!
//! * [`load_obj`] reads a file (the only I/O in this module) and returns a cleaned [`Mesh`].
//! * [`clean`] welds coincident vertices, drops degenerate faces and unused vertices, splits
//!   non-manifold edges and orients every connected component consistently.

mod clean;
pub mod closest;
pub(crate) mod edge_sort;
mod load;
mod scan;
mod write;

#[cfg(any(test, feature = "fixtures"))]
pub use clean::MeshStats;
pub use clean::{WELD_TOLERANCE, clean};
pub use load::{MAX_OBJ_BYTES, load_obj, load_obj_bytes};
pub use scan::MAX_FACE_CORNERS;
pub use write::obj_string;

use glam::DVec3;

/// A triangle mesh with what the model says about each face: its group and its paint.
///
/// Per-face vectors (`face_group`, `face_material`, `corner_uv`) always have one entry per
/// triangle; per-vertex vectors (`vertex_colour`) one per position.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions, in model units until the pipeline scales them to millimetres.
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    /// Index into `groups` for every triangle (the OBJ's `o`/`g` names).
    pub face_group: Vec<u32>,
    pub groups: Vec<String>,
    /// `v x y z r g b` colours, 0..1, if the OBJ has them.
    pub vertex_colour: Option<Vec<[f32; 3]>>,
    /// Index into `materials` for every triangle, if the OBJ uses materials.
    pub face_material: Option<Vec<u32>>,
    /// Texture coordinates of each triangle's three corners, if the OBJ has them.
    pub corner_uv: Option<Vec<[[f32; 2]; 3]>>,
    pub materials: Vec<Material>,
}

/// A material from the MTL file: its diffuse colour and, optionally, its diffuse texture.
#[derive(Clone, Debug, Default)]
pub struct Material {
    pub name: String,
    /// `Kd`, 0..1.
    pub diffuse: [f32; 3],
    pub texture: Option<Texture>,
}

/// An RGB image, row 0 at the top (as image files store it; OBJ's v = 0 is the bottom row).
#[derive(Clone, Debug, Default)]
pub struct Texture {
    pub width: u32,
    pub height: u32,
    /// `width * height * 3` bytes.
    pub rgb: Vec<u8>,
}

impl Mesh {
    /// Axis-aligned bounding box `(min, max)`; `(0, 0)` for an empty mesh.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let mut it = self.positions.iter();
        let Some(first) = it.next() else {
            return (DVec3::ZERO, DVec3::ZERO);
        };
        it.fold((*first, *first), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
    }

    /// Multiplies every position by `factor` (model units to millimetres).
    pub fn scale(&mut self, factor: f64) {
        for p in &mut self.positions {
            *p *= factor;
        }
    }

    /// The three corner positions of triangle `t`.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Total surface area.
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }
}
