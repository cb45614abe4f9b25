//! Reading OBJ files with `tobj`, their MTL files and `map_Kd` textures with `image`.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::DVec3;

use super::scan::{Scan, binary_line, scan};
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
    let mut warnings = Vec::new();
    let found = scan(text, path, &mut warnings)?;
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();

    // MTL files are read here rather than by `tobj::load_mtl`, so that a missing or broken one
    // is a warning naming the file, and its directory is kept to find the textures.
    let mtl_warnings = RefCell::new(Vec::new());
    let mtl_dirs: RefCell<Vec<(usize, PathBuf)>> = RefCell::new(Vec::new());
    let loaded = RefCell::new(0usize);
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let result = tobj::load_obj_buf(&mut text.as_bytes(), &options, |name| {
        // `mtllib a.mtl b.mtl` names several files; tobj passes the whole rest of the line
        // (a file name may hold spaces), so fall back to the words when that is not a file.
        let whole = dir.join(name);
        let files: Vec<PathBuf> = match name.to_str() {
            Some(words) if !whole.exists() && words.split_whitespace().count() > 1 => {
                words.split_whitespace().map(|w| dir.join(w)).collect()
            }
            _ => vec![whole],
        };
        let mut all: Vec<tobj::Material> = Vec::new();
        let mut map = HashMap::new();
        for mtl_path in files {
            let (materials, names) = read_mtl(&mtl_path, &mut mtl_warnings.borrow_mut())?;
            let start = *loaded.borrow() + all.len();
            mtl_dirs.borrow_mut().push((
                start,
                mtl_path.parent().unwrap_or(Path::new("")).to_path_buf(),
            ));
            map.extend(names.into_iter().map(|(n, i)| (n, i + all.len())));
            all.extend(materials);
        }
        *loaded.borrow_mut() += all.len();
        Ok((all, map.into_iter().collect()))
    });
    // The scan has checked every line tobj reads, so this is unexpected, but still no panic.
    let (models, materials) =
        result.map_err(|e| Error::input(path, format!("cannot read as OBJ: {e}")))?;
    warnings.extend(mtl_warnings.into_inner());
    let tobj_materials = materials.unwrap_or_default();

    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "model".into());
    let mut mesh = assemble(&models, &found, &stem);
    if !tobj_materials.is_empty() || !found.usemtl.is_empty() {
        attach_materials(
            &mut mesh,
            &tobj_materials,
            &mtl_dirs.into_inner(),
            &found,
            path,
            &mut warnings,
        );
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
    if let Some(line) = binary_line(&bytes) {
        return Err(Error::input_at(
            path,
            line,
            format!("not an {what} file: binary data (not UTF-8 text)"),
        ));
    }
    String::from_utf8(bytes).map_err(|_| Error::input(path, "not UTF-8 text"))
}

/// Reads one MTL file. Whatever goes wrong is a warning and no materials.
fn read_mtl(path: &Path, warnings: &mut Vec<Warning>) -> tobj::MTLLoadResult {
    let text = match read_text(path, MAX_MTL_BYTES, "MTL") {
        Ok(text) => text,
        Err(e) => {
            warnings.push(Warning::new(format!(
                "{e}; the material colours and textures are not used"
            )));
            return Ok(Default::default());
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
        Ok(m) => Ok(m),
        Err(e) => {
            warnings.push(Warning::new(format!(
                "{}: cannot read as MTL ({e}); the material colours and textures are not used",
                path.display()
            )));
            Ok(Default::default())
        }
    }
}

/// Merges tobj's models (one per group and material) into one mesh.
fn assemble(models: &[tobj::Model], found: &Scan, stem: &str) -> Mesh {
    let mut mesh = Mesh::default();
    let mut group_index: HashMap<String, u32> = HashMap::new();
    let any_uv = models.iter().any(|m| !m.mesh.texcoord_indices.is_empty());
    let any_material = models.iter().any(|m| m.mesh.material_id.is_some());
    let mut colours = Vec::new();
    let mut uvs = Vec::new();
    let mut face_material = Vec::new();
    let colour_scale = if found.colour_255 { 1.0 / 255.0 } else { 1.0 };
    for model in models {
        let m = &model.mesh;
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)),
        );
        if found.coloured {
            colours.extend(m.vertex_color.chunks_exact(3).map(|c| {
                [
                    (c[0] * colour_scale).clamp(0.0, 1.0),
                    (c[1] * colour_scale).clamp(0.0, 1.0),
                    (c[2] * colour_scale).clamp(0.0, 1.0),
                ]
            }));
            // tobj gives a colour for every position it keeps when the file colours all.
            colours.resize(mesh.positions.len(), [1.0; 3]);
        }
        let name = match model.name.as_str() {
            "unnamed_object" | "" => stem.to_string(),
            n => n.to_string(),
        };
        let next = group_index.len() as u32;
        let group = *group_index.entry(name.clone()).or_insert_with(|| {
            mesh.groups.push(name);
            next
        });
        let triangles = m.indices.len() / 3;
        for t in 0..triangles {
            let i = &m.indices[3 * t..3 * t + 3];
            mesh.triangles.push([base + i[0], base + i[1], base + i[2]]);
            mesh.face_group.push(group);
            if any_material {
                // Faces without a material get one past the MTL's: see attach_materials.
                face_material.push(m.material_id.map_or(u32::MAX, |id| id as u32));
            }
            if any_uv {
                let uv = |k: usize| -> [f32; 2] {
                    m.texcoord_indices
                        .get(3 * t + k)
                        .and_then(|&j| {
                            let j = j as usize;
                            Some([*m.texcoords.get(2 * j)?, *m.texcoords.get(2 * j + 1)?])
                        })
                        .unwrap_or([0.0, 0.0])
                };
                uvs.push([uv(0), uv(1), uv(2)]);
            }
        }
    }
    if found.coloured {
        mesh.vertex_colour = Some(colours);
    }
    if any_uv {
        mesh.corner_uv = Some(uvs);
    }
    if any_material {
        mesh.face_material = Some(face_material);
    }
    mesh
}

/// Converts tobj's materials, loads their textures and gives faces without a known material a
/// plain default one.
fn attach_materials(
    mesh: &mut Mesh,
    materials: &[tobj::Material],
    mtl_dirs: &[(usize, PathBuf)],
    found: &Scan,
    path: &Path,
    warnings: &mut Vec<Warning>,
) {
    for (index, m) in materials.iter().enumerate() {
        let dir = mtl_dirs
            .iter()
            .rev()
            .find(|(start, _)| *start <= index)
            .map_or(Path::new(""), |(_, d)| d.as_path());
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
    for (name, line) in &found.usemtl {
        if !materials.iter().any(|m| &m.name == name) {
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
