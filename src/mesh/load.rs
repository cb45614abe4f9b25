//! Reading OBJ files with `tobj`.

use std::path::Path;

use super::Mesh;
use crate::{Result, Warning};

/// Reads an OBJ (and its MTL and textures, when present) into a cleaned [`Mesh`].
pub fn load_obj(path: &Path) -> Result<(Mesh, Vec<Warning>)> {
    let _ = path;
    todo!("OBJ loading")
}
