//! From the stitch mesh to rounds in working order.

use super::PatchPattern;
use crate::stitch::StitchMesh;

/// Turns a patch's stitch mesh into its pattern: rounds reversed into working order (round 1 at
/// the centre), every round workable.
pub fn build(stitch_mesh: &StitchMesh, name: &str) -> PatchPattern {
    let _ = (stitch_mesh, name);
    todo!("pattern building")
}
