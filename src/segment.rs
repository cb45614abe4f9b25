//! Segmentation: cut the cleaned mesh along the user's seams into patches, and find each
//! patch's topology. Entry point: [`segment`].
//!
//! A patch that is a disk, or a disk with holes, goes on to wrapping: its longest boundary is
//! the outer one and every other hole is filled with a fan around a new centre vertex (the
//! crocheter makes a bowl and sews the limbs on afterwards). A closed patch or one of higher
//! genus is reported with a warning and left out.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::Warning;
use crate::mesh::Mesh;
use crate::seams::SeamFile;

/// What kind of surface a patch is, from its boundaries and Euler characteristic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Topology {
    /// One boundary, χ = 1: ready to wrap.
    Disk,
    /// One outer boundary and `holes` more, χ = 1 − holes: the holes are filled.
    DiskWithHoles { holes: usize },
    /// No boundary, χ = 2: needs a seam.
    Sphere,
    /// Anything else (a torus, a disk with a handle): needs more seams.
    Other { boundaries: usize, euler: i64 },
}

impl Topology {
    /// Whether this patch can be wrapped into rounds.
    pub fn is_workable(self) -> bool {
        matches!(self, Topology::Disk | Topology::DiskWithHoles { .. })
    }
}

/// A closed boundary loop of a patch.
#[derive(Clone, Debug)]
pub struct Boundary {
    /// Vertex indices into the patch's `positions`, in order around the loop (not repeated at
    /// the end), running so that the patch lies to the left when seen from outside.
    pub vertices: Vec<u32>,
    pub length: f64,
    /// The patch on the other side of this seam, if any (index into [`Patches::patches`]).
    pub neighbour: Option<usize>,
}

/// One piece of the toy, crocheted separately. Positions are in the same units as the mesh it
/// was cut from (millimetres, in the pipeline).
#[derive(Clone, Debug)]
pub struct Patch {
    pub name: String,
    pub positions: Vec<DVec3>,
    /// Triangles of the patch, including the fans that fill its holes.
    pub triangles: Vec<[u32; 3]>,
    /// For every triangle, the mesh triangle it was cut from (`None` for hole-filling fans).
    pub source_face: Vec<Option<u32>>,
    /// All boundary loops of the patch as cut, the outer one (the longest) first. Holes that
    /// were filled are still listed here: they are where other patches are sewn on.
    pub boundaries: Vec<Boundary>,
    /// Euler characteristic V − E + F of the patch as cut (before filling).
    pub euler: i64,
    pub topology: Topology,
    /// Surface area as cut (before filling), in squared mesh units.
    pub area: f64,
    /// Number of mesh faces (triangles after cutting) in the patch, before filling.
    pub faces: usize,
}

/// Where two patches meet: the crocheter sews them together along this curve.
#[derive(Clone, Debug, PartialEq)]
pub struct SeamJoin {
    /// The two patches, by index into [`Patches::patches`].
    pub patches: [usize; 2],
    /// The shared boundary, as a polyline in mesh units.
    pub curve: Vec<DVec3>,
}

/// The result of segmentation.
#[derive(Clone, Debug, Default)]
pub struct Patches {
    /// Every patch, workable or not (check [`Patch::topology`]).
    pub patches: Vec<Patch>,
    pub seams: Vec<SeamJoin>,
    pub warnings: Vec<Warning>,
}

/// Cuts `mesh` into patches along the seams of `seams` (or, without a seam file, along the
/// OBJ's groups when there are several, else into connected components).
pub fn segment(mesh: &Mesh, seams: Option<&SeamFile>) -> crate::Result<Patches> {
    let _ = (mesh, seams);
    todo!("segmentation")
}
