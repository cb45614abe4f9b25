//! The crocheter's place, saved beside the project as `<project stem>.progress.ron`
//! (`teddy.knit.ron` → `teddy.knit.progress.ron`), atomically after every action.
//!
//! Kept apart from the project so that regenerating a pattern never throws progress away. Each
//! patch keeps a fingerprint of its shape; when the project changed, the place is carried over
//! by patch name (clamped to the new rounds) and [`Progress::reconcile`] says what it did.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::pattern::PatchPattern;
use crate::project::Project;
use crate::{Error, Result};

pub const FORMAT: &str = "knit3d-progress";
pub const VERSION: u32 = 1;

/// Everything needed to resume exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    pub format: String,
    pub version: u32,
    /// The patch being worked (its name).
    pub current: String,
    /// US or UK terms, as last chosen.
    #[serde(default)]
    pub terms: super::Terms,
    /// Cells per stitch in the chart, 1 to 3.
    #[serde(default = "default_zoom")]
    pub zoom: u8,
    pub patches: Vec<PatchProgress>,
    /// Stitches marked "made", oldest first, for unlimited undo: runs of consecutive stitches.
    #[serde(default)]
    pub history: Vec<Mark>,
}

fn default_zoom() -> u8 {
    2
}

/// One patch's place.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PatchProgress {
    pub name: String,
    /// [`fingerprint`] of the patch this progress was made on.
    pub fingerprint: String,
    /// Stitches per round (`stitches.len()`) of that patch, to carry made stitches over.
    pub rounds: Vec<u32>,
    /// The cursor: round and stitch, 0-based.
    pub cursor: (usize, usize),
    /// Made stitches as half-open ranges of stitch indices counted through the whole patch
    /// (round 1's first stitch is 0).
    pub made: Vec<(usize, usize)>,
}

/// `count` consecutive stitches, from `first` on, of patch `patch`, marked made in one go.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Mark {
    pub patch: String,
    pub first: usize,
    pub count: usize,
}

/// A patch's shape: the kinds of its stitches round by round. Equal fingerprints mean progress
/// applies unchanged.
pub fn fingerprint(pattern: &PatchPattern) -> String {
    let mut h = Sha256::new();
    h.update(format!("{:?}", pattern.start).as_bytes());
    for round in &pattern.rounds {
        for s in &round.stitches {
            h.update([s.kind as u8]);
        }
        h.update(b"/");
    }
    h.finalize()[..12]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Where the progress of the project at `project` is kept.
pub fn path_for(project: &Path) -> PathBuf {
    project.with_extension("progress.ron")
}

/// Made flags of one patch, flattened through its rounds, to ranges.
pub fn to_ranges(made: &[bool]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < made.len() {
        if made[i] {
            let start = i;
            while i < made.len() && made[i] {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

impl Progress {
    /// Fresh progress for `project`: nothing made, every cursor on round 1, stitch 1.
    pub fn new(project: &Project) -> Progress {
        Progress {
            format: FORMAT.into(),
            version: VERSION,
            current: project
                .patches
                .first()
                .map(|p| p.name.clone())
                .unwrap_or_default(),
            terms: super::Terms::Us,
            zoom: default_zoom(),
            patches: project.patches.iter().map(PatchProgress::new).collect(),
            history: Vec::new(),
        }
    }

    /// Reads the progress file at `path`; `Ok(None)` if there is none. A damaged file is an
    /// error (never silently replaced: it holds someone's hours of work).
    pub fn load(path: &Path) -> Result<Option<Progress>> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(Error::io(path, e)),
        };
        let p: Progress = ron::from_str(&text).map_err(|e| Error::Input {
            path: path.to_path_buf(),
            line: Some(e.span.start.line),
            column: Some(e.span.start.col),
            message: format!(
                "damaged progress file ({}); move it away to start the project afresh",
                e.code
            ),
        })?;
        if p.format != FORMAT || p.version > VERSION {
            return Err(Error::input(
                path,
                format!(
                    "not a progress file this knit3d reads ({} {})",
                    p.format, p.version
                ),
            ));
        }
        Ok(Some(p))
    }

    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(3)
            .indentor(" ".to_string());
        ron::ser::to_string_pretty(self, config).expect("progress always serialises")
    }

    /// Writes atomically (a crash at any moment leaves the old or the new file).
    pub fn save(&self, path: &Path) -> Result<()> {
        crate::project::write_atomically(path, self.to_ron().as_bytes())
    }

    /// Fits this progress to `project`: patches whose fingerprint matches keep everything;
    /// changed patches keep their cursor (clamped) and the made stitches that still exist, by
    /// round and stitch, and lose their undo history; new patches start fresh; progress of
    /// patches that no longer exist is dropped. Returns one line per change, for the user.
    pub fn reconcile(&mut self, project: &Project) -> Vec<String> {
        let mut notes = Vec::new();
        let mut old = std::mem::take(&mut self.patches);
        let mut changed = Vec::new();
        for pattern in &project.patches {
            let fp = fingerprint(pattern);
            let Some(i) = old.iter().position(|p| p.name == pattern.name) else {
                if !self.history.is_empty() || !old.is_empty() {
                    notes.push(format!("{}: new patch, starting at round 1", pattern.name));
                }
                self.patches.push(PatchProgress::new(pattern));
                continue;
            };
            let mut p = old.remove(i);
            if p.fingerprint != fp {
                let before = p.cursor;
                p.carry_over(pattern);
                changed.push(p.name.clone());
                notes.push(format!(
                    "{}: the pattern changed; your place carried over (round {} stitch {} → round {} stitch {})",
                    p.name,
                    before.0 + 1,
                    before.1 + 1,
                    p.cursor.0 + 1,
                    p.cursor.1 + 1
                ));
            }
            self.patches.push(p);
        }
        for p in &old {
            if !p.made.is_empty() {
                notes.push(format!(
                    "{}: no longer in the project; its progress was dropped",
                    p.name
                ));
            }
        }
        let names: Vec<&str> = self.patches.iter().map(|p| p.name.as_str()).collect();
        self.history
            .retain(|m| names.contains(&m.patch.as_str()) && !changed.contains(&m.patch));
        if !names.contains(&self.current.as_str()) {
            self.current = names.first().map(|s| s.to_string()).unwrap_or_default();
        }
        self.zoom = self.zoom.clamp(1, 3);
        notes
    }
}

impl PatchProgress {
    pub fn new(pattern: &PatchPattern) -> PatchProgress {
        PatchProgress {
            name: pattern.name.clone(),
            fingerprint: fingerprint(pattern),
            rounds: shape(pattern),
            cursor: (0, 0),
            made: Vec::new(),
        }
    }

    /// Re-fits this progress to a changed `pattern` of the same name.
    fn carry_over(&mut self, pattern: &PatchPattern) {
        let new_shape = shape(pattern);
        let old_starts = starts(&self.rounds);
        let new_starts = starts(&new_shape);
        let mut made = vec![false; new_shape.iter().sum::<u32>() as usize];
        for &(a, b) in &self.made {
            for i in a..b {
                // Flat index in the old shape → (round, stitch) → flat index in the new one.
                let r = old_starts.partition_point(|&s| s <= i).saturating_sub(1);
                let s = i - old_starts.get(r).copied().unwrap_or(0);
                if r < new_shape.len() && s < new_shape[r] as usize {
                    made[new_starts[r] + s] = true;
                }
            }
        }
        self.made = to_ranges(&made);
        let r = self.cursor.0.min(new_shape.len().saturating_sub(1));
        let s = self
            .cursor
            .1
            .min((new_shape.get(r).copied().unwrap_or(1) as usize).saturating_sub(1));
        self.cursor = (r, s);
        self.rounds = new_shape;
        self.fingerprint = fingerprint(pattern);
    }
}

fn shape(pattern: &PatchPattern) -> Vec<u32> {
    pattern
        .rounds
        .iter()
        .map(|r| r.stitches.len() as u32)
        .collect()
}

/// Flat index of each round's first stitch.
pub fn starts(shape: &[u32]) -> Vec<usize> {
    let mut acc = 0;
    shape
        .iter()
        .map(|&n| {
            let s = acc;
            acc += n as usize;
            s
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::sample;

    #[test]
    fn path_beside_project() {
        assert_eq!(
            path_for(Path::new("patterns/teddy.knit.ron")),
            Path::new("patterns/teddy.knit.progress.ron")
        );
    }

    #[test]
    fn ranges() {
        assert_eq!(to_ranges(&[true, true, false, true]), [(0, 2), (3, 4)]);
        assert!(to_ranges(&[false; 3]).is_empty());
    }

    #[test]
    fn unchanged_project_keeps_everything() {
        let project = sample::ball_project();
        let mut p = Progress::new(&project);
        p.patches[0].cursor = (3, 5);
        p.patches[0].made = vec![(0, 20)];
        p.history.push(Mark {
            patch: "ball".into(),
            first: 0,
            count: 20,
        });
        let before = p.clone();
        assert!(p.reconcile(&project).is_empty());
        assert_eq!(p, before);
    }

    #[test]
    fn changed_patch_is_carried_over_by_name_and_clamped() {
        let project = sample::ball_project();
        let mut p = Progress::new(&project);
        p.patches[0].cursor = (7, 5); // last round, stitch 6
        p.patches[0].made = vec![(0, 18)]; // rounds 1 and 2 (6 + 12)
        p.history.push(Mark {
            patch: "ball".into(),
            first: 0,
            count: 18,
        });
        p.history.push(Mark {
            patch: "arm".into(),
            first: 0,
            count: 1,
        });
        // The ball is regenerated smaller: 6, 12, 12, 6.
        let mut smaller = project.clone();
        smaller.patches[0] = sample::patch(
            "ball",
            crate::pattern::Start::MagicRing,
            &[6, 12, 12, 6],
            &|_, _| 0,
        );
        let notes = p.reconcile(&smaller);
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(
            notes[0].starts_with("ball: the pattern changed"),
            "{notes:?}"
        );
        assert_eq!(p.patches[0].cursor, (3, 5));
        assert_eq!(p.patches[0].made, [(0, 18)]);
        // The ball's undo history no longer applies; the arm's does.
        assert_eq!(
            p.history,
            [Mark {
                patch: "arm".into(),
                first: 0,
                count: 1
            }]
        );
    }

    #[test]
    fn round_trips_through_ron() {
        let project = sample::ball_project();
        let mut p = Progress::new(&project);
        p.patches[1].made = vec![(2, 9)];
        let back: Progress = ron::from_str(&p.to_ron()).unwrap();
        assert_eq!(back, p);
    }
}
