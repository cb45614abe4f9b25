//! Wrapping (the paper's §2.2): cover a disk-like patch with contours of constant spacing,
//! stepped inward from its outer boundary. Entry point: [`wrap`].

use glam::DVec3;

use crate::Warning;
use crate::segment::Patch;
use crate::settings::Settings;

/// The contours of one patch, from the outer boundary inward.
#[derive(Clone, Debug, Default)]
pub struct Contours {
    /// Closed polylines (the first point is not repeated), `loops[0]` the outer boundary, each
    /// next one a row height further in.
    pub loops: Vec<Vec<DVec3>>,
    /// What is left at the centre once no further contour fits.
    pub centre: Centre,
    pub warnings: Vec<Warning>,
}

/// The end of the wrapping at the patch's centre.
#[derive(Clone, Debug)]
pub enum Centre {
    /// A short medial axis: a single point, worked as a magic ring.
    Point(DVec3),
    /// A long medial axis: a foundation chain along this polyline (an oval start).
    Chain(Vec<DVec3>),
}

impl Default for Centre {
    fn default() -> Self {
        Centre::Point(DVec3::ZERO)
    }
}

/// Wraps a workable patch (a disk after hole filling) into contours.
pub fn wrap(patch: &Patch, settings: &Settings) -> Contours {
    let _ = (patch, settings);
    todo!("wrapping")
}
