//! From the stitch mesh to rounds in working order.

use super::{PatchPattern, Round, Start, Stitch, StitchKind};
use crate::stitch::{StitchMesh, StitchStart};

/// Turns a patch's stitch mesh into its pattern: round 1 at the centre (into a magic ring, or
/// into the foundation chain's `base` loops), the last round on the outer boundary. Every
/// stitch gets its kind, `into`/`makes`, colour 0 (the colour stage paints later) and its
/// centre in mm. The stitch mesh is already workable; a mesh with no rounds (the `Default`)
/// becomes a single magic-ring round of six.
pub fn build(stitch_mesh: &StitchMesh, name: &str) -> PatchPattern {
    let start = match &stitch_mesh.start {
        StitchStart::MagicRing { .. } => Start::MagicRing,
        StitchStart::Chain { path, loops } => Start::Chain {
            base: loops.len() as u32,
            path: path.iter().map(|p| p.as_vec3().to_array()).collect(),
        },
    };
    let ring = matches!(start, Start::MagicRing);
    let mut rounds: Vec<Round> = stitch_mesh
        .rounds
        .iter()
        .enumerate()
        .map(|(r, round)| Round {
            stitches: round
                .stitches
                .iter()
                .map(|cell| Stitch {
                    kind: cell.kind,
                    into: if r == 0 && ring { 0 } else { cell.kind.into() },
                    makes: cell.kind.makes(),
                    colour: 0,
                    pos: cell.pos.as_vec3().to_array(),
                })
                .collect(),
        })
        .collect();
    if rounds.is_empty() {
        let centre = match &stitch_mesh.start {
            StitchStart::MagicRing { centre } => centre.as_vec3().to_array(),
            StitchStart::Chain { .. } => [0.0; 3],
        };
        let kind = StitchKind::Sc;
        let into = if ring { 0 } else { 1 };
        let count = if ring {
            crate::stitch::MIN_RING
        } else {
            start.base() as usize
        };
        rounds.push(Round {
            stitches: vec![
                Stitch {
                    kind,
                    into,
                    makes: 1,
                    colour: 0,
                    pos: centre,
                };
                count
            ],
        });
    }
    PatchPattern {
        name: name.to_string(),
        start,
        rounds,
    }
}
