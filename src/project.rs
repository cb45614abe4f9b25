//! The saved project: everything the front end and the exporters need, so that opening a
//! project never needs the OBJ. RON, versioned, pretty and readable.
//!
//! The crocheter's progress is *not* in this file: it lives beside it (see
//! [`crate::tui`]), so regenerating a pattern never throws progress away.

mod stitches;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::pattern::PatchPattern;
use crate::settings::Settings;
use crate::{Error, Result, Warning};

/// The `format` field of every project file.
pub const FORMAT: &str = "knit3d-project";
/// The newest project version this build reads and the one it writes.
pub const VERSION: u32 = 1;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Project {
    pub format: String,
    pub version: u32,
    pub settings: Settings,
    pub model: ModelInfo,
    /// Millimetres per model unit: the scale actually used.
    pub model_unit_mm: f64,
    /// The patches that could be knitted, each with its rounds.
    pub patches: Vec<PatchPattern>,
    /// Where patches are sewn together.
    pub seams: Vec<Seam>,
    /// The yarn colours; every stitch's `colour` indexes this.
    pub palette: Vec<Yarn>,
    pub warnings: Vec<Warning>,
    /// Seconds per pipeline stage, in order (load, segmentation, wrapping, meshing, ...).
    pub timings: Vec<(String, f64)>,
    /// The stuffed shape from the simulation, if it has been run.
    #[serde(default)]
    pub stuffed: Option<Stuffed>,
    /// Lines of an imported pattern that are not rounds (stuffing, closing, sewing), kept for
    /// the follower.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<Note>,
    /// The toy's face (safety eyes, embroidery), from the model's small dark paint.
    #[serde(default, skip_serializing_if = "Face::is_empty")]
    pub face: Face,
}

/// The toy's face: what the model's small dark painted features become (made by
/// `colour::face` in `generate`). A pair of eyes becomes **safety eyes**, inserted while their
/// piece is worked, before it is stuffed and closed; a nose or a mouth becomes **embroidery**.
///
/// `knit3d print` writes it (the materials list the eyes, the notes carry the safety note for
/// children under 3, each piece says when to insert or embroider), and the follower prompts
/// from the same steps: `export::finishing::face_steps(project, piece)` gives each step of a
/// piece with the round after which it is done (`FaceStep::after_round`) and its text.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Face {
    /// Safety eyes, in pairs as found (usually one pair).
    pub eyes: Vec<SafetyEye>,
    /// Embroidered features (nose, mouth), largest first.
    pub embroidery: Vec<Embroidery>,
}

impl Face {
    pub fn is_empty(&self) -> bool {
        self.eyes.is_empty() && self.embroidery.is_empty()
    }
}

/// One safety eye. Rounds and stitches are 1-based, as the pattern prints them ("Rnd 10",
/// "st 12", counting from the first stitch of the round).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SafetyEye {
    /// The piece it goes into.
    pub patch: String,
    /// Its post goes between Rnd `round` and Rnd `round + 1`.
    pub round: usize,
    /// Above this stitch of Rnd `round`.
    pub stitch: usize,
    /// The standard size (diameter) to buy, in mm (6, 8, 9, 10, 12, 15, ...).
    pub size_mm: u32,
    /// The diameter of the painted eye it replaces, in mm.
    pub painted_mm: f32,
    /// Where the painted eye is on the surface, in millimetres (the stitches' units).
    pub pos: [f32; 3],
}

/// How an embroidered feature is stitched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EmbroideryStitch {
    /// A small filled area (a nose): straight stitches side by side until it is covered.
    Satin,
    /// A line (a mouth): back stitch along it.
    Back,
}

/// One embroidered feature. Rounds and stitches are 1-based, as printed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Embroidery {
    /// The piece it is embroidered on.
    pub patch: String,
    /// What it is: "nose", "nostril", "mouth", "mark".
    pub what: String,
    pub stitch: EmbroideryStitch,
    /// The rounds it spans, first and last.
    pub rounds: [usize; 2],
    /// Its middle: st `centre[1]` of Rnd `centre[0]`.
    pub centre: [usize; 2],
    /// For a line, its two ends as [round, stitch]; for an area, the ends of its long axis.
    pub ends: [[usize; 2]; 2],
    /// Its painted length and width, in mm.
    pub size_mm: [f32; 2],
    /// The painted colour, and the name of the yarn (or floss) to embroider it in.
    pub rgb: [u8; 3],
    pub yarn: String,
    /// Where it is on the surface, in millimetres.
    pub pos: [f32; 3],
}

/// A line of a written pattern that is not a round, where it was written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Note {
    /// The piece it belongs to; `None` for the assembly and other whole-toy notes.
    pub patch: Option<String>,
    /// Rounds of the piece worked before it (0: before round 1).
    pub after_round: usize,
    pub text: String,
}

/// Which model the project was made from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelInfo {
    /// The OBJ path as given on the command line.
    pub path: String,
    /// SHA-256 of the OBJ file's bytes, hex.
    pub sha256: String,
    pub vertices: usize,
    pub faces: usize,
    /// The seam file used, if any.
    pub seams: Option<String>,
    /// The toy's own title, when its source has one (a written pattern's title line, from
    /// `knit3d import`); without it the written pattern names the toy after the file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
}

/// Two patches sewn together along a curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Seam {
    /// Patch names.
    pub patches: [String; 2],
    /// The shared boundary on the surface, in millimetres.
    pub curve: Vec<[f32; 3]>,
    /// The second piece is an appliqué (a colour island made as a flat piece) sewn flat onto
    /// the first along its last round; `curve` is that round.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub applique: bool,
}

/// One yarn of the palette.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Yarn {
    /// A readable colour name ("cream", "dark brown").
    pub name: String,
    pub rgb: [u8; 3],
}

impl Project {
    /// Parses a project file's text, refusing other formats and newer versions.
    ///
    /// The text is parsed once (a 58k-stitch project is 5 MB; its stitch lists are read by
    /// [`stitches::read`], the rest by `ron`); only when that fails is its header read on its
    /// own, so that a newer file or another format says so rather than "damaged".
    pub fn from_ron(text: &str, path: &Path) -> Result<Project> {
        #[derive(Deserialize)]
        struct Header {
            format: String,
            version: u32,
        }
        let header_ok = |format: &str, version: u32| {
            if format != FORMAT {
                return Err(Error::input(
                    path,
                    format!("not a knit3d project (format is {format:?})"),
                ));
            }
            if version > VERSION {
                return Err(Error::input(
                    path,
                    format!(
                        "project version {version} is newer than this knit3d reads ({VERSION}): update knit3d"
                    ),
                ));
            }
            Ok(())
        };
        let read = stitches::read(text).map_or_else(|| ron::from_str(text), Ok);
        let project: Project = match read {
            Ok(project) => project,
            Err(e) => {
                let header: Header = ron::from_str(text).map_err(|e| ron_error(path, &e))?;
                header_ok(&header.format, header.version)?;
                return Err(ron_error(path, &e));
            }
        };
        header_ok(&project.format, project.version)?;
        project
            .check()
            .map_err(|problem| Error::input(path, format!("damaged project file: {problem}")))?;
        Ok(project)
    }

    /// The project file's text: `ron`'s pretty form (depth 6, one-space indent), with the
    /// stitch lists (nearly all of the file) written by [`stitches::write`], byte for byte
    /// what `ron` writes for them.
    pub fn to_ron(&self) -> String {
        stitches::write(self).unwrap_or_else(|| ron_text(self))
    }

    /// Reads and checks the project at `path` ([`crate::files::read_text`], then
    /// [`Project::from_ron`]): a file that is not one, or one that is damaged, is bad input
    /// naming the file and the place.
    pub fn load(path: &Path) -> Result<Project> {
        let text = crate::files::read_text(path, crate::files::MAX_PROJECT_BYTES, "project")?;
        Project::from_ron(&text, path)
    }

    /// Writes atomically ([`crate::files::write`]).
    pub fn save(&self, path: &Path) -> Result<()> {
        crate::files::write(path, self.to_ron().as_bytes())
    }

    /// Total stitches over all patches.
    pub fn stitch_count(&self) -> usize {
        self.patches.iter().map(|p| p.stitch_count()).sum()
    }

    /// Read from a written pattern (`knit3d import`): no model behind it, so its pieces lie
    /// apart, side by side, not where they are sewn.
    pub fn is_imported(&self) -> bool {
        self.model.faces == 0
    }
}

/// `value` in the project file's `ron` form.
fn ron_text<T: Serialize>(value: &T) -> String {
    let config = ron::ser::PrettyConfig::new()
        .depth_limit(6)
        .indentor(" ".to_string());
    ron::ser::to_string_pretty(value, config).expect("a project always serialises")
}

impl Project {
    /// The face's pieces exist and its rounds and stitches lie on them.
    fn check_face(&self) -> std::result::Result<(), String> {
        let piece = |name: &str| self.patches.iter().find(|p| p.name == name);
        let on = |p: &PatchPattern, [r, s]: [usize; 2]| {
            r >= 1
                && p.rounds
                    .get(r - 1)
                    .is_some_and(|round| s >= 1 && s <= round.stitches.len())
        };
        for (i, eye) in self.face.eyes.iter().enumerate() {
            let Some(p) = piece(&eye.patch) else {
                return Err(format!(
                    "face, eye {}: no patch {:?}",
                    i + 1,
                    crate::files::printable(&eye.patch)
                ));
            };
            if !on(p, [eye.round, eye.stitch]) || eye.round >= p.rounds.len() {
                return Err(format!(
                    "face, eye {}: not between two rounds of {:?}",
                    i + 1,
                    p.name
                ));
            }
            if !(finite3(&eye.pos)
                && eye.painted_mm.is_finite()
                && (1..=100).contains(&eye.size_mm))
            {
                return Err(format!("face, eye {}: not a finite size and place", i + 1));
            }
        }
        for (i, e) in self.face.embroidery.iter().enumerate() {
            let Some(p) = piece(&e.patch) else {
                return Err(format!(
                    "face, embroidery {}: no patch {:?}",
                    i + 1,
                    crate::files::printable(&e.patch)
                ));
            };
            let places = [e.centre, e.ends[0], e.ends[1]];
            if !places.iter().all(|&at| on(p, at))
                || e.rounds[0] > e.rounds[1]
                || e.rounds[1] > p.rounds.len()
                || e.rounds[0] == 0
            {
                return Err(format!(
                    "face, embroidery {}: not on the rounds of {:?}",
                    i + 1,
                    p.name
                ));
            }
            if let Some(problem) = name_problem(&e.yarn).or_else(|| name_problem(&e.what)) {
                return Err(format!("face, embroidery {}: {problem}", i + 1));
            }
            if !(finite3(&e.pos) && e.size_mm.iter().all(|v| v.is_finite())) {
                return Err(format!(
                    "face, embroidery {}: not a finite size and place",
                    i + 1
                ));
            }
        }
        Ok(())
    }
}

fn ron_error(path: &Path, e: &ron::error::SpannedError) -> Error {
    Error::ron(path, e, |code| format!("damaged project file: {code}"))
}

/// The simulated stuffed shape (`sim::stuff`) and how faithful it is to the model; saved in
/// the project so that opening it needs no simulation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stuffed {
    /// One position per stitch, patch by patch, round by round, in the project's order, in mm.
    pub positions: Vec<[f32; 3]>,
    /// Simulation steps taken.
    pub steps: usize,
    /// Distance from the input model, if it was available to measure against.
    pub fidelity: Option<Fidelity>,
}

/// Distance between the stuffed shape and the input model.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Fidelity {
    pub overall: Deviation,
    pub patches: Vec<(String, Deviation)>,
}

/// Mean and 95th-percentile distance, in mm and as a percentage of the toy's size (the longest
/// side of its bounding box).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Deviation {
    pub mean_mm: f64,
    pub p95_mm: f64,
    pub mean_percent: f64,
    pub p95_percent: f64,
}

/// The most patches a project may have (a toy has tens).
pub const MAX_PATCHES: usize = 10_000;
/// The most yarns a palette may have.
pub const MAX_PALETTE: usize = 1024;
/// Names are checked where every file's names are (`files`): re-exported for the readers here.
pub use crate::files::{MAX_NAME, name_problem};

fn finite3(p: &[f32; 3]) -> bool {
    p.iter().all(|v| v.is_finite())
}

impl Project {
    /// The warnings meant for the crocheter: those of reading a written pattern (`knit3d
    /// import`: a round that does not add up). A generated project's warnings are notes for
    /// the person generating it (`generate` prints them on stderr); the printed pattern and
    /// the follower leave them out.
    pub fn crocheter_warnings(&self) -> &[Warning] {
        if self.is_imported() {
            &self.warnings
        } else {
            &[]
        }
    }

    /// Checks what the file format cannot: the settings within `generate`'s limits, every patch
    /// workable (DESIGN.md §3) and within the stitch limits, colours in the palette, names
    /// usable, numbers finite. Returns the place and what is wrong.
    pub fn check(&self) -> std::result::Result<(), String> {
        use crate::settings::MAX_STITCHES;
        use crate::stitch::MAX_ROUND;
        self.settings
            .validate()
            .map_err(|e| format!("settings: {e}"))?;
        if !(self.model_unit_mm.is_finite() && self.model_unit_mm > 0.0) {
            return Err(format!(
                "model_unit_mm is {}, not a positive number",
                self.model_unit_mm
            ));
        }
        for (what, text) in [
            ("model.path", Some(&self.model.path)),
            ("model.seams", self.model.seams.as_ref()),
            ("model.title", self.model.title.as_ref()),
        ] {
            if let Some(text) = text
                && text.chars().any(char::is_control)
            {
                return Err(format!("{what} holds control characters"));
            }
        }
        if self.patches.len() > MAX_PATCHES {
            return Err(format!(
                "{} patches (the most is {MAX_PATCHES})",
                self.patches.len()
            ));
        }
        if self.palette.len() > MAX_PALETTE {
            return Err(format!(
                "{} yarns in the palette (the most is {MAX_PALETTE})",
                self.palette.len()
            ));
        }
        for (i, yarn) in self.palette.iter().enumerate() {
            if let Some(problem) = name_problem(&yarn.name) {
                return Err(format!("palette, yarn {}: {problem}", i + 1));
            }
        }
        let mut total = 0usize;
        for (i, patch) in self.patches.iter().enumerate() {
            let place = format!("patch {} {:?}", i + 1, crate::files::printable(&patch.name));
            if let Some(problem) = name_problem(&patch.name) {
                return Err(format!("{place}: {problem}"));
            }
            if self.patches[..i].iter().any(|p| p.name == patch.name) {
                return Err(format!("{place}: another patch has the same name"));
            }
            if let crate::pattern::Start::Chain { path, .. } = &patch.start {
                if path.len() > MAX_ROUND {
                    return Err(format!("{place}: the foundation chain has too many points"));
                }
                if !path.iter().all(finite3) {
                    return Err(format!("{place}: the foundation chain is not finite"));
                }
            }
            if patch.rounds.len() > MAX_STITCHES as usize {
                return Err(format!("{place}: {} rounds", patch.rounds.len()));
            }
            for (r, round) in patch.rounds.iter().enumerate() {
                if round.stitches.len() > MAX_ROUND {
                    return Err(format!(
                        "{place}, round {}: {} stitches (the most in a round is {MAX_ROUND})",
                        r + 1,
                        round.stitches.len()
                    ));
                }
                total += round.stitches.len();
                if total > MAX_STITCHES as usize {
                    return Err(format!(
                        "more than {MAX_STITCHES} stitches (generate's limit)"
                    ));
                }
                for (s, st) in round.stitches.iter().enumerate() {
                    if usize::from(st.colour) >= self.palette.len() {
                        return Err(format!(
                            "{place}, round {} stitch {}: colour {} is not in the palette of {}",
                            r + 1,
                            s + 1,
                            st.colour,
                            self.palette.len()
                        ));
                    }
                    if !finite3(&st.pos) {
                        return Err(format!(
                            "{place}, round {} stitch {}: the position is not finite",
                            r + 1,
                            s + 1
                        ));
                    }
                }
            }
            crate::pattern::check_workable(patch).map_err(|e| format!("{place}: {e}"))?;
        }
        self.check_face()?;
        for (i, seam) in self.seams.iter().enumerate() {
            for name in &seam.patches {
                if let Some(problem) = name_problem(name) {
                    return Err(format!("seam {}: {problem}", i + 1));
                }
            }
            if seam.curve.len() > MAX_STITCHES as usize || !seam.curve.iter().all(finite3) {
                return Err(format!(
                    "seam {}: the curve is not a finite line of points",
                    i + 1
                ));
            }
        }
        for (i, w) in self.warnings.iter().enumerate() {
            let texts = [Some(&w.message), w.patch.as_ref()];
            if texts
                .iter()
                .flatten()
                .any(|t| t.chars().any(char::is_control))
            {
                return Err(format!("warning {}: holds control characters", i + 1));
            }
        }
        for (name, seconds) in &self.timings {
            if name.chars().any(char::is_control) || !(seconds.is_finite() && *seconds >= 0.0) {
                return Err(format!(
                    "timings: {:?} is not a time",
                    crate::files::printable(name)
                ));
            }
        }
        if let Some(stuffed) = &self.stuffed {
            if stuffed.positions.len() != total {
                return Err(format!(
                    "stuffed: {} positions for {total} stitches",
                    stuffed.positions.len()
                ));
            }
            if !stuffed.positions.iter().all(finite3) {
                return Err("stuffed: a position is not finite".into());
            }
            if let Some(f) = &stuffed.fidelity {
                let all = std::iter::once(&f.overall).chain(f.patches.iter().map(|(_, d)| d));
                for d in all {
                    let numbers = [d.mean_mm, d.p95_mm, d.mean_percent, d.p95_percent];
                    if !numbers.iter().all(|v| v.is_finite() && *v >= 0.0) {
                        return Err("stuffed: a fidelity distance is not a distance".into());
                    }
                }
                if f.patches.iter().any(|(n, _)| name_problem(n).is_some()) {
                    return Err("stuffed: a fidelity patch name is not a name".into());
                }
            }
        }
        Ok(())
    }
}
