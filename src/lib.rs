//! knit3d: turn a closed 3D surface into a crochet (amigurumi) pattern.
//!
//! The library is a one-way pipeline of plain data, one module per stage:
//!
//! ```text
//! Mesh ──segment──▶ Patches ──wrap──▶ Contours ──stitch──▶ StitchMesh ──pattern──▶ PatchPattern ──▶ Project
//! ```
//!
//! * [`mesh`] reads an OBJ and cleans it (weld, orient, validate) into a [`mesh::Mesh`].
//! * [`seams`] parses the user's seam file; [`segment`] cuts the mesh into [`segment::Patch`]es.
//! * [`wrap`] covers each patch with iso-distance contours stepped inward from its boundary.
//! * [`stitch`] resamples the contours into stitches and links neighbouring rounds.
//! * [`pattern`] turns the stitch mesh into rounds of sc / inc / dec in working order.
//! * [`colour`] and [`yarn`] carry the model's paint onto the stitches and count the yarn.
//! * [`project`] is the saved file the front end ([`tui`]) opens; [`export`] writes other formats.
//! * [`pipeline`] runs the stages in order and times them; the binary is a thin shell over it.
//!
//! Test scaffolding is behind the `fixtures` feature (on for the crate's tests, benches and
//! examples): `fixtures` (sample projects, the written pattern's parser) and `examples` (the
//! teddy and ball models in code).

pub mod colour;
pub mod error;
#[cfg(feature = "fixtures")]
pub mod examples;
pub mod export;
pub mod files;
#[cfg(any(test, feature = "fixtures"))]
pub mod fixtures;
pub mod format;
pub mod geom;
pub mod import;
pub mod mesh;
pub mod pattern;
pub mod pipeline;
pub mod preview;
pub mod project;
pub mod seams;
pub mod segment;
pub mod settings;
pub mod sim;
pub mod stitch;
pub mod tui;
pub mod wrap;
pub mod yarn;

pub use error::{Error, Result, Warning};
