//! Reading OBJ files (in one pass, [`read`]), their MTL files with `tobj` and `map_Kd`
//! textures with `image`.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use super::scan::{Found, binary_line, plain_text, read};
use super::{Material, Mesh, Texture, clean};
use crate::{Error, Result, Warning};

/// The largest OBJ we read. The Stanford bunny at full scan resolution is 2.4 MB; a file
/// a hundred times larger is not a toy, and refusing it up front avoids running out of memory.
pub const MAX_OBJ_BYTES: u64 = 256 << 20;
/// The largest MTL file we read.
const MAX_MTL_BYTES: u64 = 16 << 20;
/// The largest decoded texture (bytes the decoder may allocate).
const MAX_TEXTURE_BYTES: u64 = 256 << 20;

/// Reads an OBJ (and its MTL and textures, when present) into a cleaned [`Mesh`].
///
/// * `path`: a Wavefront OBJ. Triangles, quads and polygons (fan-triangulated), any number of
///   `o`/`g` groups (merged into one mesh; each face keeps its group's name, faces before any
///   group take the file's stem), `v x y z [r g b]`, `vt`, `usemtl`/`mtllib`.
///
/// Returns the mesh after [`clean`] and the warnings of loading and cleaning (a missing MTL
/// or texture, an unknown material, a repaired non-manifold edge, …).
///
/// Errors: [`Error::Input`] naming the file, and the line where there is one, for a missing
/// file, a directory, an empty or binary file, a file larger than [`MAX_OBJ_BYTES`], a
/// malformed line, a non-finite number, a zero or out-of-range index, or no faces at all
/// (also none left after cleaning).
pub fn load_obj(path: &Path) -> Result<(Mesh, Vec<Warning>)> {
    load_obj_bytes(path, crate::files::read(path, MAX_OBJ_BYTES, "OBJ")?)
}

/// [`load_obj`] of the bytes already read from `path` (by [`crate::files::read`]), so that a
/// caller that also hashes them reads the file once.
pub fn load_obj_bytes(path: &Path, bytes: Vec<u8>) -> Result<(Mesh, Vec<Warning>)> {
    let text = checked_text(path, bytes, "OBJ")?;
    // A byte-order mark would glue itself to the first keyword.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();

    // MTL files are read here rather than by `tobj::load_mtl`, so that a missing or broken one
    // is a warning naming the file, and its directory is kept to find the textures.
    let mut mtl_warnings = Vec::new();
    let mut materials: Vec<(tobj::Material, PathBuf)> = Vec::new();
    let mut read_files: HashSet<PathBuf> = HashSet::new();
    let mut mtllib = |name: &str| -> Vec<String> {
        // `mtllib a.mtl b.mtl` names several files; a file name may hold spaces, so the
        // whole rest of the line is tried first.
        let whole = dir.join(name);
        let files: Vec<PathBuf> = if !whole.exists() && name.split_whitespace().count() > 1 {
            name.split_whitespace().map(|w| dir.join(w)).collect()
        } else {
            vec![whole]
        };
        let mut names = Vec::new();
        for mtl_path in files {
            // A file named again adds nothing (and is not read again).
            if !read_files.insert(mtl_path.clone()) {
                continue;
            }
            let mtl_dir = mtl_path.parent().unwrap_or(Path::new("")).to_path_buf();
            for m in read_mtl(&mtl_path, &mut mtl_warnings) {
                names.push(m.name.clone());
                materials.push((m, mtl_dir.clone()));
            }
        }
        names
    };
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "model".into());
    let mut warnings = Vec::new();
    let (mut mesh, found) = read(text, path, &stem, &mut warnings, &mut mtllib)?;
    warnings.extend(mtl_warnings);
    if !materials.is_empty() || !found.usemtl.is_empty() {
        attach_materials(&mut mesh, &materials, &found, path, &mut warnings);
    }
    if found.colour_255 {
        warnings.push(Warning::new(format!(
            "{}: vertex colours above 1 read as 0..255",
            path.display()
        )));
    }
    if found.corners_without_uv > 0 && mesh.corner_uv.is_some() {
        warnings.push(Warning::new(format!(
            "{}: {} face corners have no texture coordinate; they reuse a neighbour's",
            path.display(),
            found.corners_without_uv
        )));
    }

    let (mesh, clean_warnings) = clean(mesh).map_err(|e| match e {
        Error::Input { message, .. } => Error::input(path, message),
        other => other,
    })?;
    warnings.extend(clean_warnings);
    Ok((mesh, warnings))
}

/// Reads a whole file as text, refusing directories, huge files, empty files and binary data
/// with one line each.
fn read_text(path: &Path, limit: u64, what: &str) -> Result<String> {
    checked_text(path, crate::files::read(path, limit, what)?, what)
}

/// Refuses empty files and binary data with one line each.
fn checked_text(path: &Path, bytes: Vec<u8>, what: &str) -> Result<String> {
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(Error::input(path, "the file is empty"));
    }
    // Nearly every model is plain ASCII text: one quick look over it says so, and the slower
    // search for the line of the first binary byte is only needed when it is not.
    if !plain_text(&bytes)
        && let Some(line) = binary_line(&bytes)
    {
        return Err(Error::input_at(
            path,
            line,
            format!("not an {what} file: binary data (not UTF-8 text)"),
        ));
    }
    String::from_utf8(bytes).map_err(|_| Error::input(path, "not UTF-8 text"))
}

/// Reads one MTL file. Whatever goes wrong is a warning and no materials.
fn read_mtl(path: &Path, warnings: &mut Vec<Warning>) -> Vec<tobj::Material> {
    let text = match read_text(path, MAX_MTL_BYTES, "MTL") {
        Ok(text) => text,
        Err(e) => {
            warnings.push(Warning::new(format!(
                "{e}; the material colours and textures are not used"
            )));
            return Vec::new();
        }
    };
    // tobj panics on `Kd` with fewer than three numbers and fails without a line on other bad
    // numbers: check colour lines here and leave out the bad ones.
    let mut kept = String::with_capacity(text.len());
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if let Some(k @ ("Ka" | "Kd" | "Ks" | "Ke")) = words.next() {
            let rest: Vec<&str> = words.collect();
            let ok = rest.len() >= 3
                && rest[..3]
                    .iter()
                    .all(|w| w.parse::<f32>().is_ok_and(f32::is_finite));
            if !ok {
                warnings.push(Warning::new(format!(
                    "{}:{}: `{k}` needs three numbers; line ignored",
                    path.display(),
                    i + 1
                )));
                continue;
            }
        }
        kept.push_str(line);
        kept.push('\n');
    }
    match tobj::load_mtl_buf(&mut kept.as_bytes()) {
        Ok((materials, _)) => materials,
        Err(e) => {
            warnings.push(Warning::new(format!(
                "{}: cannot read as MTL ({e}); the material colours and textures are not used",
                path.display()
            )));
            Vec::new()
        }
    }
}

/// Converts tobj's materials, loads their textures and gives faces without a known material a
/// plain default one.
fn attach_materials(
    mesh: &mut Mesh,
    materials: &[(tobj::Material, PathBuf)],
    found: &Found,
    path: &Path,
    warnings: &mut Vec<Warning>,
) {
    for (m, dir) in materials {
        let texture = m
            .diffuse_texture
            .as_deref()
            .and_then(|t| load_texture(dir, t, &m.name, warnings));
        mesh.materials.push(Material {
            name: m.name.clone(),
            diffuse: m.diffuse.unwrap_or([0.8; 3]).map(|c| c.clamp(0.0, 1.0)),
            texture,
        });
    }
    let defined: HashSet<&str> = materials.iter().map(|(m, _)| m.name.as_str()).collect();
    for (name, line) in &found.usemtl {
        if !defined.contains(name.as_str()) {
            warnings.push(Warning::new(format!(
                "{}:{line}: material `{name}` is not in any MTL file; its faces get a plain colour",
                path.display()
            )));
        }
    }
    let Some(face_material) = mesh.face_material.as_mut() else {
        // Materials were defined but no face uses one.
        mesh.materials.clear();
        return;
    };
    if face_material.contains(&u32::MAX) {
        let default = mesh.materials.len() as u32;
        mesh.materials.push(Material {
            name: "default".into(),
            diffuse: [0.8; 3],
            texture: None,
        });
        for m in face_material.iter_mut() {
            if *m == u32::MAX {
                *m = default;
            }
        }
    }
}

/// Loads a `map_Kd` texture. `spec` is the rest of the `map_Kd` line: options (`-s 1 1 1`)
/// may come before the file name, and the name may hold spaces.
fn load_texture(
    dir: &Path,
    spec: &str,
    material: &str,
    warnings: &mut Vec<Warning>,
) -> Option<Texture> {
    // Windows exporters write backslashes and absolute paths: try the whole name, then the
    // last word (after options), then its bare file name beside the MTL.
    let spec = spec.replace('\\', "/");
    let last = spec.split_whitespace().last().unwrap_or(&spec);
    let bare = Path::new(last)
        .file_name()
        .map(Path::new)
        .unwrap_or(Path::new(last));
    let candidates = [dir.join(&spec), dir.join(last), dir.join(bare)];
    let file = candidates
        .iter()
        .find(|c| c.is_file())
        .unwrap_or(&candidates[1])
        .clone();
    // Through `files::read`: a FIFO or a device named as a texture must not hang the load.
    let decoded = crate::files::read(&file, MAX_TEXTURE_BYTES, "image")
        .map_err(|e| e.to_string())
        .map(|bytes| image::ImageReader::new(std::io::Cursor::new(bytes)))
        .and_then(|mut r| {
            let mut limits = image::Limits::default();
            limits.max_alloc = Some(MAX_TEXTURE_BYTES);
            r.limits(limits);
            r.with_guessed_format().map_err(|e| e.to_string())
        })
        .and_then(|r| r.decode().map_err(|e| e.to_string()));
    match decoded {
        Ok(img) => {
            let rgb = img.to_rgb8();
            Some(Texture {
                width: rgb.width(),
                height: rgb.height(),
                rgb: rgb.into_raw(),
            })
        }
        Err(e) => {
            warnings.push(Warning::new(format!(
                "{}: texture of material `{material}` cannot be read ({e}); its plain colour is used",
                file.display()
            )));
            None
        }
    }
}
