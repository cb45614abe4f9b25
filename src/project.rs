//! The saved project: everything the front end and the exporters need, so that opening a
//! project never needs the OBJ. RON, versioned, pretty and readable.
//!
//! The crocheter's progress is *not* in this file: it lives beside it (see
//! [`crate::tui`]), so regenerating a pattern never throws progress away.

use std::path::{Path, PathBuf};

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
    pub stuffed: Option<crate::sim::Stuffed>,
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
}

/// Two patches sewn together along a curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Seam {
    /// Patch names.
    pub patches: [String; 2],
    /// The shared boundary on the surface, in millimetres.
    pub curve: Vec<[f32; 3]>,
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
    pub fn from_ron(text: &str, path: &Path) -> Result<Project> {
        // Read the header first so a newer file says "newer" rather than "malformed".
        #[derive(Deserialize)]
        struct Header {
            format: String,
            version: u32,
        }
        let header: Header = ron::from_str(text).map_err(|e| ron_error(path, &e))?;
        if header.format != FORMAT {
            return Err(Error::input(
                path,
                format!("not a knit3d project (format is {:?})", header.format),
            ));
        }
        if header.version > VERSION {
            return Err(Error::input(
                path,
                format!(
                    "project version {} is newer than this knit3d reads ({VERSION}): update knit3d",
                    header.version
                ),
            ));
        }
        ron::from_str(text).map_err(|e| ron_error(path, &e))
    }

    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(6)
            .indentor(" ".to_string());
        ron::ser::to_string_pretty(self, config).expect("a project always serialises")
    }

    pub fn load(path: &Path) -> Result<Project> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let text = std::str::from_utf8(&bytes)
            .map_err(|_| Error::input(path, "not a project file (not UTF-8 text)"))?;
        Project::from_ron(text, path)
    }

    /// Writes atomically: a temporary file beside the target, then a rename.
    pub fn save(&self, path: &Path) -> Result<()> {
        write_atomically(path, self.to_ron().as_bytes())
    }

    /// Total stitches over all patches.
    pub fn stitch_count(&self) -> usize {
        self.patches.iter().map(|p| p.stitch_count()).sum()
    }
}

/// Writes `bytes` to `path` so that a crash at any moment leaves either the old or the new file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "project".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

fn ron_error(path: &Path, e: &ron::error::SpannedError) -> Error {
    Error::Input {
        path: path.to_path_buf(),
        line: Some(e.span.start.line),
        column: Some(e.span.start.col),
        message: format!("damaged project file: {}", e.code),
    }
}
