//! The stuffed preview: a Plushie-style static simulation of the knitted skin under stuffing
//! pressure. Entry point: `simulate` (not yet written).

use serde::{Deserialize, Serialize};

/// The simulated stuffed shape: one vertex per stitch (patch by patch, round by round, in the
/// project's order), in millimetres, and how far it is from the input model.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stuffed {
    pub positions: Vec<[f32; 3]>,
}
