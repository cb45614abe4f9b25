//! `knit3d generate`: the stages in order, each timed, from an OBJ to a [`Project`].

use std::path::Path;
use std::time::Instant;

use crate::mesh::Mesh;
use crate::pattern::{PatchPattern, StitchKind};
use crate::project::{self, ModelInfo, Project};
use crate::segment::{Patches, Topology};
use crate::settings::{Scale, Settings};
use crate::{Error, Result, Warning, colour, mesh, pattern, seams, segment, stitch, wrap};

/// The most stitches a pattern may have (kept with the other limits of a run, in `settings`).
pub use crate::settings::MAX_STITCHES;

/// What to generate from.
#[derive(Clone, Debug)]
pub struct Input<'a> {
    pub model: &'a Path,
    pub seams: Option<&'a Path>,
    pub settings: Settings,
}

/// The pipeline's stages, reported to a progress callback as they begin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Load,
    Segmentation,
    /// Wrapping and stitching the patches: `done` of the `count` are done so far (heard
    /// first with 0, then as each is done).
    Patches {
        done: usize,
        count: usize,
    },
    Colour,
}

/// One line of the table `generate` prints per patch.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchRow {
    pub name: String,
    pub faces: usize,
    pub area_cm2: f64,
    pub boundaries: usize,
    /// The topology of the patch the piece was cut from.
    pub topology: Topology,
    /// For a branch cut off where the rounds split: the piece it is sewn onto.
    pub branch_of: Option<String>,
    /// For a limb cut off automatically (no seam file): the piece it is sewn onto.
    pub limb_of: Option<String>,
    /// For an appliqué (a colour island made as a piece of its own): the piece it is sewn on.
    pub applique_on: Option<String>,
    /// `None` when the patch was not knitted (one with a handle, say).
    pub knitted: Option<PatchCounts>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PatchCounts {
    pub rounds: usize,
    pub stitches: usize,
    pub largest_round: u32,
    pub incs: usize,
    pub decs: usize,
}

impl PatchCounts {
    pub fn of(pattern: &PatchPattern) -> PatchCounts {
        let count = |k| {
            pattern
                .rounds
                .iter()
                .flat_map(|r| &r.stitches)
                .filter(|s| s.kind == k)
                .count()
        };
        PatchCounts {
            rounds: pattern.rounds.len(),
            stitches: pattern.stitch_count(),
            largest_round: pattern.rounds.iter().map(|r| r.count()).max().unwrap_or(0),
            incs: count(StitchKind::Inc),
            decs: count(StitchKind::Dec),
        }
    }
}

/// A model read once, cleaned and scaled to millimetres.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The cleaned surface, in millimetres.
    pub mesh: Mesh,
    /// Millimetres per model unit (the factor the mesh was scaled by).
    pub model_unit_mm: f64,
    /// Warnings of loading and cleaning.
    pub warnings: Vec<Warning>,
    /// SHA-256 of the file's bytes, as read.
    pub sha256: String,
}

/// Reads the OBJ at `path` once, cleans it and scales it to millimetres by `scale` (the one
/// place a model is brought to size: `generate`, the tests and the benches use it).
///
/// Errors: those of [`mesh::load_obj`], and bad input when `scale` asks for a size of a model
/// with no extent.
pub fn load_scaled(path: &Path, scale: Scale) -> Result<Loaded> {
    let bytes = crate::files::read(path, mesh::MAX_OBJ_BYTES, "OBJ")?;
    let sha256 = sha256_hex(&bytes);
    let (mesh, model_unit_mm, warnings) = mesh_scaled(path, bytes, scale)?;
    Ok(Loaded {
        mesh,
        model_unit_mm,
        warnings,
        sha256,
    })
}

/// The OBJ at `path` (its `bytes`) loaded and scaled to millimetres, with the millimetres per
/// model unit and the loader's warnings ([`load_scaled`] without the file's hash).
fn mesh_scaled(path: &Path, bytes: Vec<u8>, scale: Scale) -> Result<(Mesh, f64, Vec<Warning>)> {
    let (mut mesh, warnings) = mesh::load_obj_bytes(path, bytes)?;
    let model_unit_mm = scale_to_mm(&mut mesh, scale)
        .ok_or_else(|| Error::input(path, "the model has no extent (all vertices coincide)"))?;
    Ok((mesh, model_unit_mm, warnings))
}

/// Scales `mesh` (in model units) to millimetres: by the given millimetres per unit, or so that
/// its longest side is the given size. Returns the millimetres per unit, or `None` (the mesh
/// untouched) when a size is asked of a mesh with no extent.
pub fn scale_to_mm(mesh: &mut Mesh, scale: Scale) -> Option<f64> {
    let model_unit_mm = match scale {
        Scale::UnitMm(mm) => mm,
        Scale::SizeMm(size) => {
            let (lo, hi) = mesh.bounds();
            let longest = (hi - lo).max_element();
            if longest.is_nan() || longest <= 0.0 {
                return None;
            }
            size / longest
        }
    };
    mesh.scale(model_unit_mm);
    Some(model_unit_mm)
}

/// Runs every stage. `progress` hears each stage as it begins.
pub fn generate(
    input: &Input,
    progress: &mut dyn FnMut(Stage),
) -> Result<(Project, Vec<PatchRow>)> {
    input.settings.validate()?;
    let mut timings = Vec::new();
    let mut warnings: Vec<Warning> = Vec::new();

    progress(Stage::Load);
    let clock = Instant::now();
    // Load first: it names a missing file, a directory or a huge one as bad input. The model
    // is read once: the bytes that are loaded are the bytes that are hashed.
    let Loaded {
        mut mesh,
        model_unit_mm,
        warnings: load_warnings,
        sha256,
    } = load_scaled(input.model, input.settings.scale)?;
    warnings.extend(load_warnings);
    // Names are data: a group or material name never reaches a terminal or a file raw.
    for name in mesh
        .groups
        .iter_mut()
        .chain(mesh.materials.iter_mut().map(|m| &mut m.name))
    {
        *name = crate::files::printable(name).into_owned();
    }
    let seam_file = match input.seams {
        Some(path) => {
            let text = crate::files::read_text(path, crate::files::MAX_SEAMS_BYTES, "seam")?;
            Some(seams::parse(&text, path)?)
        }
        None => None,
    };
    // A typo in a size (metres for millimetres) would otherwise run for minutes and take
    // gigabytes before producing a pattern nobody could make.
    let stitches = mesh.area() / (input.settings.stitch_width_mm * input.settings.row_height_mm);
    if stitches.is_nan() || stitches > MAX_STITCHES {
        return Err(Error::Usage(format!(
            "{}: at this size the toy would need about {stitches:.0} stitches (more than {MAX_STITCHES:.0}): choose a smaller --size-mm / --unit-mm or larger stitches",
            input.model.display()
        )));
    }
    let seam_file = seam_file.map(|s| s.scaled(model_unit_mm));
    timings.push(("load".to_string(), clock.elapsed().as_secs_f64()));

    progress(Stage::Segmentation);
    let clock = Instant::now();
    // Without a seam file or groups, a closed model is cut into a body and its limbs.
    let single_group = (1..mesh.triangles.len()).all(|t| {
        mesh.face_group.get(t).copied().unwrap_or(0)
            == mesh.face_group.first().copied().unwrap_or(0)
    });
    let automatic = if seam_file.is_none() && single_group {
        segment::cut_automatically(
            &mesh,
            input.settings.row_height_mm,
            input.settings.stitch_width_mm,
        )
    } else {
        None
    };
    let (cut, auto) = match automatic {
        Some((patches, auto)) => (patches, Some(auto)),
        None => (segment::segment(&mesh, seam_file.as_ref())?, None),
    };
    let Patches {
        patches,
        seams: joins,
        warnings: seg_warnings,
    } = cut;
    warnings.extend(seg_warnings);
    timings.push(("segmentation".to_string(), clock.elapsed().as_secs_f64()));

    // The automatic cut's limbs are sewn onto its main piece.
    let limb_of = |name: &str| {
        let auto = auto.as_ref()?;
        auto.limbs
            .iter()
            .any(|l| l.name == name)
            .then(|| segment::AUTO_BODY.to_string())
    };
    let mut wrapping = 0.0;
    let mut meshing = 0.0;
    let mut rows = Vec::new();
    let mut patterns = Vec::new();
    // The mesh faces each pattern lies on, so its stitches take their own patch's paint.
    let mut pattern_faces: Vec<Vec<u32>> = Vec::new();
    // Where every branch cut off a patch is sewn back on.
    let mut branch_seams: Vec<project::Seam> = Vec::new();
    // The patches are wrapped and stitched side by side (each alone: the results do not
    // depend on the order or the thread), then taken in order.
    let worked = work_patches(&patches, &input.settings, progress);
    for (patch, worked) in patches.iter().zip(worked) {
        // `None`: a patch that cannot be worked (one with a handle, say).
        let Some(Worked {
            pieces,
            names,
            stitched,
            wrap_seconds,
            mesh_seconds,
        }) = worked
        else {
            rows.push(PatchRow {
                name: patch.name.clone(),
                faces: patch.faces,
                area_cm2: patch.area / 100.0,
                boundaries: patch.boundaries.len(),
                topology: patch.topology,
                branch_of: None,
                limb_of: limb_of(&patch.name),
                applique_on: None,
                knitted: None,
            });
            // Say where a seam would open the handle, in the model's own units.
            if let Some((point, normal, radius)) = segment::handle_cut(
                &patch.positions,
                &patch.triangles,
                input.settings.row_height_mm,
            ) {
                let p = point / model_unit_mm;
                warnings.push(Warning::patch(
                    &patch.name,
                    format!(
                        "to open its handle, add this seam to a seam file (model units) and pass --seams: Plane(name: \"handle\", point: ({:.4}, {:.4}, {:.4}), normal: ({:.3}, {:.3}, {:.3}), radius: {:.4})",
                        p.x,
                        p.y,
                        p.z,
                        normal.x,
                        normal.y,
                        normal.z,
                        radius / model_unit_mm
                    ),
                ));
            }
            continue;
        };
        wrapping += wrap_seconds;
        meshing += mesh_seconds;
        for (k, (piece, (stitch_warnings, pattern))) in pieces.iter().zip(stitched).enumerate() {
            let contours = &piece.contours;
            warnings.extend(contours.warnings.iter().cloned());
            warnings.extend(stitch_warnings);
            rows.push(PatchRow {
                name: names[k].clone(),
                faces: if k == 0 { patch.faces } else { 0 },
                area_cm2: piece.area_mm2 / 100.0,
                boundaries: if k == 0 { patch.boundaries.len() } else { 1 },
                topology: patch.topology,
                branch_of: piece.parent.map(|p| names[p].clone()),
                limb_of: if k == 0 { limb_of(&patch.name) } else { None },
                applique_on: None,
                knitted: Some(PatchCounts::of(&pattern)),
            });
            if let (Some(parent), Some(cut)) = (piece.parent, contours.loops.first()) {
                // The branch is sewn on where it was cut off: along its last round.
                let mut curve: Vec<[f32; 3]> = cut.iter().map(|p| p.as_vec3().to_array()).collect();
                curve.extend(curve.first().copied());
                branch_seams.push(project::Seam {
                    patches: [names[parent].clone(), names[k].clone()],
                    curve,
                    applique: false,
                });
            }
            patterns.push(pattern);
            pattern_faces.push(source_faces(patch));
        }
    }
    // Mirror pieces (a left and a right ear) are worked stitch for stitch the same.
    let clock = Instant::now();
    let twins = pattern::make_twins(&mut patterns, input.settings.stitch_width_mm);
    for &(_, b) in &twins {
        if let Some(row) = rows.iter_mut().find(|r| r.name == patterns[b].name) {
            row.knitted = Some(PatchCounts::of(&patterns[b]));
        }
    }
    meshing += clock.elapsed().as_secs_f64();
    timings.push(("wrapping".to_string(), wrapping));
    timings.push(("meshing".to_string(), meshing));

    progress(Stage::Colour);
    let clock = Instant::now();
    let solid = solid_colours(seam_file.as_ref(), input.seams)?;
    // The face first (from the model's paint, not the stitches'): the stitches under the eyes
    // do not compete for yarns.
    let colour::FaceFound { face, hidden } = colour::find_face(
        &mesh,
        &patterns,
        &pattern_faces,
        input.settings.stitch_width_mm,
    );
    // Which stitches neighbour which, for painting and the plan alike.
    let neighbours = colour::StitchLinks::new(patterns.len());
    let colour::Painted {
        mut palette,
        warnings: colour_warnings,
    } = colour::paint_visible(
        &mesh,
        &mut patterns,
        &pattern_faces,
        &solid,
        input.settings.max_colours,
        &hidden,
        &neighbours,
    );
    warnings.extend(colour_warnings);
    let mut seams: Vec<project::Seam> = joins
        .iter()
        .map(|j| project::Seam {
            patches: j.patches.map(|i| patches[i].name.clone()),
            curve: j.curve.iter().map(|p| p.as_vec3().to_array()).collect(),
            applique: false,
        })
        .chain(branch_seams)
        .collect();
    let pieces = patterns.len();
    colour::plan(
        &mut patterns,
        &mut palette,
        &mut seams,
        &hidden,
        &twins,
        &input.settings,
        &neighbours,
    );
    for (p, seam) in patterns[pieces..]
        .iter()
        .zip(&seams[seams.len() + pieces - patterns.len()..])
    {
        rows.push(PatchRow {
            name: p.name.clone(),
            faces: 0,
            area_cm2: p.stitch_count() as f64
                * input.settings.stitch_width_mm
                * input.settings.row_height_mm
                / 100.0,
            boundaries: 1,
            topology: Topology::Disk,
            branch_of: None,
            limb_of: None,
            applique_on: Some(seam.patches[0].clone()),
            knitted: Some(PatchCounts::of(p)),
        });
    }
    timings.push(("colour".to_string(), clock.elapsed().as_secs_f64()));

    let project = Project {
        format: project::FORMAT.to_string(),
        version: project::VERSION,
        settings: input.settings.clone(),
        model: ModelInfo {
            path: input.model.display().to_string(),
            sha256,
            vertices: mesh.positions.len(),
            faces: mesh.triangles.len(),
            seams: input.seams.map(|p| p.display().to_string()),
            title: None,
        },
        model_unit_mm,
        patches: patterns,
        seams,
        palette,
        warnings,
        timings,
        stuffed: None,
        notes: Vec::new(),
        face,
    };
    Ok((project, rows))
}

/// The names of a patch's pieces: its own name, then `NAME branch 1`, `NAME branch 2`, … for
/// the branches in the order the wrapping found them.
/// A workable patch wrapped into pieces, each stitched and built into its pattern.
struct Worked {
    pieces: Vec<wrap::WrappedPiece>,
    names: Vec<String>,
    /// Per piece: the stitch stage's warnings (named for the piece) and the pattern.
    stitched: Vec<(Vec<Warning>, PatchPattern)>,
    wrap_seconds: f64,
    mesh_seconds: f64,
}

/// Wraps and stitches one patch (`None` for one that cannot be worked).
fn work_patch(patch: &segment::Patch, settings: &Settings) -> Option<Worked> {
    if !patch.topology.is_workable() {
        return None;
    }
    let clock = Instant::now();
    let pieces = wrap::wrap_pieces(patch, settings.row_height_mm, settings.stitch_width_mm);
    let wrap_seconds = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let names = piece_names(&patch.name, &pieces);
    let stitched = pieces
        .iter()
        .zip(&names)
        .map(|(piece, name)| {
            let stitch_mesh = stitch::stitch(
                &piece.contours,
                settings.stitch_width_mm,
                settings.row_height_mm,
                settings.seed,
            );
            // The stitch stage does not know which patch it is working on.
            let warnings = stitch_mesh
                .warnings
                .iter()
                .map(|w| Warning {
                    patch: Some(name.clone()),
                    ..w.clone()
                })
                .collect();
            (warnings, pattern::build(&stitch_mesh, name))
        })
        .collect();
    Some(Worked {
        pieces,
        names,
        stitched,
        wrap_seconds,
        mesh_seconds: clock.elapsed().as_secs_f64(),
    })
}

/// [`work_patch`] of every patch, in order, shared out over the machine's cores (the largest
/// patches first, so that one big patch does not start last). `progress` hears how many are
/// done, on the calling thread.
///
/// By hand rather than with `rayon`: one scoped pool over a dozen items, results in order and
/// the progress callback kept on this thread are a few lines of `std`.
fn work_patches(
    patches: &[segment::Patch],
    settings: &Settings,
    progress: &mut dyn FnMut(Stage),
) -> Vec<Option<Worked>> {
    let count = patches.len();
    let mut order: Vec<usize> = (0..count).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(patches[i].triangles.len()));
    let threads = if worth_more_threads(patches, settings) {
        std::thread::available_parallelism()
            .map_or(1, std::num::NonZero::get)
            .min(count)
    } else {
        1
    };
    let mut results: Vec<Option<Worked>> = (0..count).map(|_| None).collect();
    progress(Stage::Patches { done: 0, count });
    // This thread works too (alone on one core; one more thread than it must have would cost
    // more page faults than it saves), taking what the others finished between its own
    // patches (with one thread, all of them, nothing spawned). The threads share one malloc arena (`main.rs`, `keep_freed_memory`).
    let next = std::sync::atomic::AtomicUsize::new(0);
    let take = || {
        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        order.get(k).copied()
    };
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::scope(|scope| {
        for _ in 1..threads {
            let send = send.clone();
            scope.spawn(move || {
                while let Some(i) = take() {
                    if send.send((i, work_patch(&patches[i], settings))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(send);
        let mut done = 0;
        let mut finish = |i: usize, worked, progress: &mut dyn FnMut(Stage)| {
            results[i] = worked;
            done += 1;
            progress(Stage::Patches { done, count });
        };
        while let Some(i) = take() {
            let worked = work_patch(&patches[i], settings);
            finish(i, worked, progress);
            for (i, worked) in receive.try_iter() {
                finish(i, worked, progress);
            }
        }
        for (i, worked) in receive.iter() {
            finish(i, worked, progress);
        }
    });
    results
}

/// Whether the patches hold enough work for more threads than this one to pay. A second
/// thread costs a fixed price: its start, and the malloc lock it shares with this one (waits
/// on it are a context switch each, dozens a run). Paired runs on 2 cores (one thread against two,
/// 16–60 pairs): Spot (1.7k stitches, 7k triangles) took 0.93 × the CPU time on one
/// thread and 1.02 × the wall time, Spot at 200 mm (3.1k stitches) 0.91 × and 1.01 ×, the teddy
/// 0.96 × and 1.00 ×, Suzanne and the Teapot 0.97–0.98 × and 0.99–1.02 ×: no time saved, only
/// CPU spent. From Spot at 250 mm (4.8k stitches) on, and on the Bunny (2.1k stitches but 72k
/// triangles), the second thread saved 13–34 % of the wall time.
fn worth_more_threads(patches: &[segment::Patch], settings: &Settings) -> bool {
    /// Stitches (the patches' area over a stitch's) and triangles from which more threads pay.
    const STITCHES: f64 = 4000.0;
    const TRIANGLES: usize = 30_000;
    let area: f64 = patches.iter().map(|p| p.area).sum();
    let triangles: usize = patches.iter().map(|p| p.triangles.len()).sum();
    // (A NaN area compares false: one thread.)
    area / (settings.stitch_width_mm * settings.row_height_mm) > STITCHES || triangles > TRIANGLES
}

fn piece_names(name: &str, pieces: &[wrap::WrappedPiece]) -> Vec<String> {
    (0..pieces.len())
        .map(|k| {
            if k == 0 {
                name.to_string()
            } else {
                format!("{name} branch {k}")
            }
        })
        .collect()
}

/// The distinct mesh faces a patch was cut from (not its hole-filling fans).
fn source_faces(patch: &segment::Patch) -> Vec<u32> {
    let mut faces: Vec<u32> = patch.source_face.iter().flatten().copied().collect();
    faces.sort_unstable();
    faces.dedup();
    faces
}

/// The seam file's solid patch colours, parsed; an unknown colour is an error naming the file.
fn solid_colours(
    seam_file: Option<&seams::SeamFile>,
    path: Option<&Path>,
) -> Result<Vec<(String, [u8; 3])>> {
    let Some(file) = seam_file else {
        return Ok(Vec::new());
    };
    file.patches
        .iter()
        .filter_map(|p| Some((p, p.colour.as_ref()?)))
        .map(|(p, text)| match colour::parse_colour(text) {
            Some(rgb) => Ok((p.name.clone(), rgb)),
            None => Err(Error::input(
                path.unwrap_or(Path::new("seams")),
                format!(
                    "patch {:?}: colour {text:?} is neither \"#rrggbb\" nor a colour name ({})",
                    p.name,
                    colour::NAMES
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
        })
        .collect()
}

fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The seam file the automatic cut makes for `input`'s model (no seam file, one group), in the
/// model's own units, to be saved and edited (`generate --write-seams`); `None` when the model
/// is not cut automatically.
pub fn automatic_seams(input: &Input) -> Result<Option<seams::SeamFile>> {
    input.settings.validate()?;
    let loaded = load_scaled(input.model, input.settings.scale)?;
    let single_group = loaded
        .mesh
        .face_group
        .iter()
        .all(|&g| g == loaded.mesh.face_group.first().copied().unwrap_or(0));
    if input.seams.is_some() || !single_group {
        return Ok(None);
    }
    Ok(segment::cut_automatically(
        &loaded.mesh,
        input.settings.row_height_mm,
        input.settings.stitch_width_mm,
    )
    .map(|(_, auto)| auto.seams.scaled(1.0 / loaded.model_unit_mm)))
}

/// `knit3d simulate`: stuffs the project's pattern and stores the shape in the project.
///
/// The fidelity is measured against the input model when it can still be read (its path as
/// saved, or relative to the project file); otherwise the shape is stored without it and the
/// returned warning says why.
pub fn simulate(project: &mut Project, project_path: &Path) -> Option<Warning> {
    if project.model.faces == 0 {
        // Imported from a written pattern (`knit3d import`): no model to measure against.
        project.stuffed = Some(crate::sim::stuff(project, None));
        return None;
    }
    let saved = Path::new(&project.model.path);
    let beside = project_path
        .parent()
        .map(|d| d.join(saved.file_name().unwrap_or_default()));
    let candidates = std::iter::once(saved.to_path_buf()).chain(beside);
    let mut warning = None;
    let mut reference = None;
    for path in candidates {
        // The reference surface alone: no hash of the file (a tenth of simulating Spot).
        let mesh = crate::files::read(&path, mesh::MAX_OBJ_BYTES, "OBJ")
            .and_then(|bytes| mesh_scaled(&path, bytes, Scale::UnitMm(project.model_unit_mm)));
        match mesh {
            Ok((mesh, ..)) => {
                reference = Some(crate::mesh::closest::SurfaceIndex::new(
                    &mesh.positions,
                    &mesh.triangles,
                ));
                warning = None;
                break;
            }
            Err(e) => {
                warning = Some(Warning::new(format!(
                    "fidelity not measured: cannot read the model ({e})"
                )))
            }
        }
    }
    project.stuffed = Some(crate::sim::stuff(project, reference.as_ref()));
    warning
}
