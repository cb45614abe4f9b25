//! Resampling and meshing (the paper's §2.3): place stitches along every contour at the stitch
//! width, and link each round to the next. Entry point: [`stitch`].

use crate::settings::Settings;
use crate::wrap::Contours;

/// Stitch positions per contour and the links between neighbouring contours.
#[derive(Clone, Debug, Default)]
pub struct StitchMesh {}

pub fn stitch(contours: &Contours, settings: &Settings) -> StitchMesh {
    let _ = (contours, settings);
    todo!("resampling and linking")
}
