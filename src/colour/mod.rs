//! Colour: from the model's paint to the yarns of the pattern.
//!
//! * [`Sampler`] (in [`sample`]) tells the colour of the surface nearest to a point (vertex
//!   colours, a material's `Kd`, or its texture at the interpolated UV).
//! * [`paint`] gives every stitch a yarn: it samples the surface under each stitch, quantises
//!   the colours to at most `max_colours` yarns in CIELAB ([`palette`]), merges specks
//!   smaller than [`MIN_SPECK`] stitches into what surrounds them ([`specks`]), and names each
//!   yarn ([`names`]).
//! * [`plan`] turns the painted stitches into colour work a crocheter would do: runs of at
//!   least three stitches, borders on round starts, nothing spent under pieces sewn on top.
//! * [`face`] finds the face: small dark painted features become safety eyes and
//!   embroidery ([`crate::project::Face`]); the stitches under them are hidden from the plan.
//! * [`applique`] makes the small flat pieces the plan sews on for islands of colour.
//! * [`changes`] lists where the yarn changes in a pattern, in working order.
//! * [`parse_colour`] reads a seam file's `"#rrggbb"` or colour name; [`name_of`] names an RGB.

pub mod applique;
mod changes;
pub mod face;
mod names;
mod paint;
mod palette;
pub mod plan;
pub mod sample;
mod specks;

pub use changes::{ColourChange, changes};
pub use face::{FaceFound, find_face};
pub use names::{DEFAULT_YARN, NAMES, name_of, parse_colour};
pub use paint::{Painted, paint, paint_patches, paint_visible};
pub use palette::{BLEND_DELTA_E, MIN_YARN_DELTA_E};
pub use plan::plan;
pub use sample::{Sampler, face_colour, has_paint, sample_texture};
pub use specks::{MIN_SPECK, Neighbours, StitchLinks};
