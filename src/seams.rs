//! The seam file: the user's segmentation of the model, in RON, written by hand.
//!
//! ```ron
//! (
//!     seams: [
//!         // Cut off an ear: the plane through `point` with `normal`, only within `radius`.
//!         Plane(name: "left ear", point: (-0.45, 1.35, 0.0), normal: (-0.6, 0.8, 0.0), radius: 0.3),
//!         // A line drawn on the surface, snapped to it and joined along it.
//!         Line(name: "belly", points: [(0.0, 0.2, 0.5), (0.3, 0.1, 0.45)], closed: false),
//!     ],
//!     patches: [
//!         (name: "head", inside: (0.0, 1.2, 0.0)),
//!         (name: "muzzle", inside: (0.0, 1.0, 0.5), colour: Some("#8b5a2b")),
//!     ],
//! )
//! ```
//!
//! Coordinates are in the model's own units, as read from the OBJ. Entry point: [`parse`].

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::Result;

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeamFile {
    #[serde(default)]
    pub seams: Vec<Seam>,
    #[serde(default)]
    pub patches: Vec<NamedPatch>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Seam {
    /// The plane through `point` with `normal`, cutting the surface only within `radius` of
    /// `point`.
    Plane {
        #[serde(default)]
        name: Option<String>,
        point: [f64; 3],
        normal: [f64; 3],
        radius: f64,
    },
    /// A polyline drawn on the surface: each point is snapped to the surface and consecutive
    /// points are joined along it. Closed, or ending on a boundary or another seam.
    Line {
        #[serde(default)]
        name: Option<String>,
        points: Vec<[f64; 3]>,
        #[serde(default)]
        closed: bool,
    },
}

/// Names the patch that contains `inside` (the nearest surface point to it), and optionally
/// gives it a solid yarn colour that overrides the model's paint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedPatch {
    pub name: String,
    pub inside: [f64; 3],
    /// `"#rrggbb"` or a common colour name.
    #[serde(default)]
    pub colour: Option<String>,
}

/// Parses a seam file's text; errors name `path` with the line and column.
pub fn parse(text: &str, path: &Path) -> Result<SeamFile> {
    let _ = (text, path);
    todo!("seam file parsing")
}

impl SeamFile {
    /// The same seams with every coordinate and radius multiplied by `factor` (model units to
    /// millimetres).
    pub fn scaled(mut self, factor: f64) -> SeamFile {
        let scale = |p: &mut [f64; 3]| p.iter_mut().for_each(|c| *c *= factor);
        for seam in &mut self.seams {
            match seam {
                Seam::Plane { point, radius, .. } => {
                    scale(point);
                    *radius *= factor;
                }
                Seam::Line { points, .. } => points.iter_mut().for_each(scale),
            }
        }
        for patch in &mut self.patches {
            scale(&mut patch.inside);
        }
        self
    }
}
