//! Everything written from a project: the text report `generate` prints, and the export
//! formats.
//!
//! * [`written_pattern`]: the pattern as a crocheter reads it (text or Markdown).
//! * [`json::to_json`]: the `knit3d-pattern` v1 JSON of DESIGN.md §4.
//! * [`svg`]: printable charts per patch; [`obj`]: the stitch mesh for 3D viewers.
//! * [`export`]: what `knit3d export` does: one of those, to a file, a directory or stdout.

pub mod finishing;
pub mod json;
pub mod obj;
mod place;
mod report;
pub mod svg;
pub mod written;

pub use report::{fidelity_report, notes, report, yarn_summary};
pub use written::{TextFormat, written_pattern};

use std::path::{Path, PathBuf};

use crate::files;
use crate::pattern::Terms;
use crate::project::Project;
use crate::{Error, Result};

/// What `knit3d export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Export {
    Json,
    /// Charts: to a file or stdout, one sheet of every chart; to a directory (an existing one,
    /// or a path without `.svg`), `PATCH-rows.svg` and `PATCH-rounds.svg` per patch.
    Svg(Terms),
    /// The written pattern as Markdown.
    Markdown(Terms),
    /// The stitch mesh; to a file, with its `.mtl` beside it.
    Obj,
}

/// Writes `project` in `format` to `output` (standard output when `None`). Returns the files
/// written.
pub fn export(project: &Project, format: Export, output: Option<&Path>) -> Result<Vec<PathBuf>> {
    let single = |text: String| -> Result<Vec<PathBuf>> {
        match output {
            Some(path) => {
                files::write(path, text.as_bytes())?;
                Ok(vec![path.to_path_buf()])
            }
            None => {
                files::stdout(&text)?;
                Ok(Vec::new())
            }
        }
    };
    match format {
        Export::Json => single(json::to_json(project)),
        Export::Markdown(terms) => {
            let mut text = written_pattern(project, terms, TextFormat::Markdown);
            text.push('\n');
            single(text)
        }
        Export::Obj => match output {
            Some(path) => {
                let mtl_path = path.with_extension("mtl");
                let mtl_name = mtl_path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "stitches.mtl".into());
                files::write(&mtl_path, obj::mtl(project).as_bytes())?;
                files::write(path, obj::to_obj(project, Some(&mtl_name)).as_bytes())?;
                Ok(vec![path.to_path_buf(), mtl_path])
            }
            None => single(obj::to_obj(project, None)),
        },
        Export::Svg(terms) => match output {
            Some(dir)
                if dir.is_dir()
                    || !dir
                        .extension()
                        .is_some_and(|e| e.eq_ignore_ascii_case("svg")) =>
            {
                std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
                let mut written = Vec::new();
                for p in &project.patches {
                    let stem = file_stem(&p.name);
                    for (suffix, text) in [
                        ("rows", svg::rows_chart(p, &project.palette, terms)),
                        ("rounds", svg::rounds_chart(p, &project.palette, terms)),
                    ] {
                        let path = dir.join(format!("{stem}-{suffix}.svg"));
                        files::write(&path, text.as_bytes())?;
                        written.push(path);
                    }
                }
                Ok(written)
            }
            _ => single(svg::chart_sheet(project, terms)),
        },
    }
}

/// A patch name as a file name: letters, digits, `-` and `_` kept, the rest `_`.
fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "patch".into() } else { s }
}
