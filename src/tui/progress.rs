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
    /// The assembly checklist: which steps are done, and its cursor.
    #[serde(default)]
    pub assembly: Vec<bool>,
    #[serde(default)]
    pub assembly_cursor: usize,
    /// The checklist was shown rather than a patch.
    #[serde(default)]
    pub on_assembly: bool,
    /// The aligned chart was shown.
    #[serde(default)]
    pub aligned: bool,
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
    /// Seconds of crochet on this patch (gaps between marks, pauses left out) and the
    /// stitches they were measured over: the crocheter's pace.
    #[serde(default)]
    pub seconds: f64,
    #[serde(default)]
    pub timed: u32,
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
            assembly: Vec::new(),
            assembly_cursor: 0,
            on_assembly: false,
            aligned: false,
        }
    }

    /// Reads the progress file at `path`; `Ok(None)` if there is none. A damaged file is an
    /// error (never silently replaced: it holds someone's hours of work).
    pub fn load(path: &Path) -> Result<Option<Progress>> {
        match std::fs::symlink_metadata(path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            _ => {}
        }
        let text = crate::files::read_text(path, crate::files::MAX_PROGRESS_BYTES, "progress")?;
        let p: Progress = ron::from_str(&text).map_err(|e| {
            Error::ron(path, &e, |code| {
                format!("damaged progress file ({code}); move it away to start the project afresh")
            })
        })?;
        if p.format != FORMAT || p.version > VERSION {
            return Err(Error::input(
                path,
                format!(
                    "not a progress file this knit3d reads ({} {})",
                    crate::files::printable(&p.format),
                    p.version
                ),
            ));
        }
        p.check().map_err(|problem| {
            Error::input(
                path,
                format!(
                    "damaged progress file: {problem}; move it away to start the project afresh"
                ),
            )
        })?;
        Ok(Some(p))
    }

    /// Checks what the format cannot: names usable, round sizes within `generate`'s limits,
    /// cursors inside their rounds, made ranges and undo marks inside their patches.
    pub fn check(&self) -> std::result::Result<(), String> {
        use crate::project::{MAX_PATCHES, name_problem};
        use crate::stitch::MAX_ROUND;
        let max_stitches = crate::settings::MAX_STITCHES as usize;
        if !self.current.is_empty()
            && let Some(problem) = name_problem(&self.current)
        {
            return Err(format!("current: {problem}"));
        }
        if self.patches.len() > MAX_PATCHES {
            return Err(format!(
                "{} patches (the most is {MAX_PATCHES})",
                self.patches.len()
            ));
        }
        let mut totals = std::collections::HashMap::new();
        for (i, p) in self.patches.iter().enumerate() {
            let place = format!("patch {} {:?}", i + 1, crate::files::printable(&p.name));
            if let Some(problem) = name_problem(&p.name) {
                return Err(format!("{place}: {problem}"));
            }
            if p.fingerprint.chars().any(char::is_control) {
                return Err(format!("{place}: the fingerprint holds control characters"));
            }
            if p.rounds.len() > max_stitches || p.rounds.iter().any(|&n| n as usize > MAX_ROUND) {
                return Err(format!("{place}: rounds beyond generate's limits"));
            }
            let total: usize = p.rounds.iter().map(|&n| n as usize).sum();
            if total > max_stitches {
                return Err(format!("{place}: more than {max_stitches} stitches"));
            }
            let (r, st) = p.cursor;
            let in_round = p.rounds.get(r).is_some_and(|&n| st < (n as usize).max(1));
            if !(in_round || (p.rounds.is_empty() && p.cursor == (0, 0))) {
                return Err(format!(
                    "{place}: the place (round {}, stitch {}) is not in the patch",
                    r.saturating_add(1),
                    st.saturating_add(1)
                ));
            }
            let mut end = 0;
            for &(a, b) in &p.made {
                if a < end || a >= b || b > total {
                    return Err(format!(
                        "{place}: made stitches {a}..{b} are not in order within its {total} stitches"
                    ));
                }
                end = b;
            }
            if totals.insert(p.name.as_str(), total).is_some() {
                return Err(format!("{place}: another patch has the same name"));
            }
        }
        for (i, m) in self.history.iter().enumerate() {
            let Some(&total) = totals.get(m.patch.as_str()) else {
                return Err(format!(
                    "undo mark {}: no patch {:?}",
                    i + 1,
                    crate::files::printable(&m.patch)
                ));
            };
            if m.count == 0 || m.first.checked_add(m.count).is_none_or(|end| end > total) {
                return Err(format!(
                    "undo mark {}: stitches {}+{} are not in patch {:?}",
                    i + 1,
                    m.first,
                    m.count,
                    crate::files::printable(&m.patch)
                ));
            }
        }
        Ok(())
    }

    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(3)
            .indentor(" ".to_string());
        ron::ser::to_string_pretty(self, config).expect("progress always serialises")
    }

    /// Writes atomically (a crash at any moment leaves the old or the new file).
    pub fn save(&self, path: &Path) -> Result<()> {
        crate::files::write(path, self.to_ron().as_bytes())
    }

    /// Fits this progress to `project`: patches whose fingerprint matches keep everything;
    /// changed patches keep their cursor (clamped) and the made stitches that still exist, by
    /// round and stitch, and lose their undo history; new patches start fresh; progress of
    /// patches that no longer exist is *kept* after the project's own (see [`Progress::absent`]),
    /// so that renaming a patch back brings its progress back. Returns one line per change,
    /// for the user.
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
                    "{}: no longer in the project; its progress is kept in case it comes back",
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
        self.patches.extend(old);
        notes
    }

    /// The progress of patches that are not in `project` (kept by [`Progress::reconcile`]).
    pub fn absent(&self, project: &Project) -> Vec<PatchProgress> {
        self.patches
            .iter()
            .filter(|p| !project.patches.iter().any(|q| q.name == p.name))
            .cloned()
            .collect()
    }
}

/// Saves the progress of one open project, and holds the project for this process: a second
/// `knit3d open` of the same project is refused while the first runs (an advisory lock held by
/// an open file, so a killed process never leaves it stuck).
#[derive(Debug)]
pub struct Saver {
    path: PathBuf,
    /// Held for the lock; closing it (or dying) releases it.
    _lock: Option<std::fs::File>,
    /// Progress of patches no longer in the project, written back with every save.
    absent: Vec<PatchProgress>,
    /// What was last written.
    saved: String,
    /// Why the last save failed, while it stays failed.
    pub failed: Option<String>,
}

/// The lock file of the project at `project`: `.NAME.knit3d-lock` beside it (never removed:
/// removing a lock file while another process waits on it would let two in).
pub fn lock_path(project: &Path) -> PathBuf {
    let name = project
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "project".into());
    project.with_file_name(format!(".{name}.knit3d-lock"))
}

impl Saver {
    /// Takes the lock of the project at `project` (refusing when another process holds it).
    pub fn lock(project: &Path) -> Result<Saver> {
        Ok(Saver {
            path: path_for(project),
            _lock: lock(project)?,
            absent: Vec::new(),
            saved: String::new(),
            failed: None,
        })
    }

    /// Keeps `absent` (progress of patches not in the project) in every save.
    pub fn keep(&mut self, absent: Vec<PatchProgress>) {
        self.absent = absent;
    }

    /// Writes `progress` (with the kept progress of absent patches) if it changed since the
    /// last save. A failure is returned and remembered in [`Saver::failed`] until a save works.
    pub fn save(&mut self, mut progress: Progress) -> Result<()> {
        progress.patches.extend(self.absent.iter().cloned());
        let text = progress.to_ron();
        if text == self.saved {
            return Ok(());
        }
        match crate::files::write(&self.path, text.as_bytes()) {
            Ok(()) => {
                self.saved = text;
                self.failed = None;
                Ok(())
            }
            Err(e) => {
                self.failed = Some(e.to_string());
                Err(e)
            }
        }
    }
}

fn lock(project: &Path) -> Result<Option<std::fs::File>> {
    use std::io::{Read, Seek, Write};
    let path = lock_path(project);
    let mut file = match std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
    {
        Ok(f) => f,
        // A read-only directory: follow without the lock rather than not at all.
        Err(e) if e.kind() == std::io::ErrorKind::PermissionDenied => return Ok(None),
        Err(e) => return Err(Error::io(&path, e)),
    };
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            let pid = holder.trim();
            let who = if pid.chars().all(|c| c.is_ascii_digit()) && !pid.is_empty() {
                format!(" (process {pid})")
            } else {
                String::new()
            };
            return Err(Error::io(
                project,
                std::io::Error::new(
                    std::io::ErrorKind::WouldBlock,
                    format!(
                        "is already open in another knit3d{who}: follow it there, or quit that one first"
                    ),
                ),
            ));
        }
        Err(std::fs::TryLockError::Error(e)) if e.kind() == std::io::ErrorKind::Unsupported => {
            return Ok(None);
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(Error::io(&path, e)),
    }
    let _ = file
        .set_len(0)
        .and_then(|()| file.rewind())
        .and_then(|()| write!(file, "{}", std::process::id()));
    Ok(Some(file))
}

impl PatchProgress {
    pub fn new(pattern: &PatchPattern) -> PatchProgress {
        PatchProgress {
            name: pattern.name.clone(),
            fingerprint: fingerprint(pattern),
            rounds: shape(pattern),
            cursor: (0, 0),
            made: Vec::new(),
            seconds: 0.0,
            timed: 0,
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
    use crate::fixtures::samples;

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
        let project = samples::ball_project();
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
        let project = samples::ball_project();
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
        smaller.patches[0] = samples::patch(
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
        let project = samples::ball_project();
        let mut p = Progress::new(&project);
        p.patches[1].made = vec![(2, 9)];
        let back: Progress = ron::from_str(&p.to_ron()).unwrap();
        assert_eq!(back, p);
    }

    #[test]
    fn a_patch_that_disappears_keeps_its_progress_and_gets_it_back() {
        let project = samples::ball_project();
        let mut p = Progress::new(&project);
        p.patches[1].made = vec![(0, 8)];
        p.patches[1].cursor = (1, 0);
        // Regenerated with the arm renamed: its progress stays in the file.
        let mut renamed = project.clone();
        renamed.patches[1].name = "left arm".into();
        let notes = p.reconcile(&renamed);
        assert!(
            notes
                .iter()
                .any(|n| n.contains("arm: no longer in the project; its progress is kept")),
            "{notes:?}"
        );
        assert_eq!(p.absent(&renamed).len(), 1);
        assert!(p.check().is_ok());
        let back: Progress = ron::from_str(&p.to_ron()).unwrap();
        // Renamed back: the arm's stitches are there again.
        let mut p = back;
        p.reconcile(&project);
        let arm = p.patches.iter().find(|q| q.name == "arm").unwrap();
        assert_eq!(arm.made, [(0, 8)]);
        assert_eq!(arm.cursor, (1, 0));
        assert!(p.absent(&project).iter().all(|q| q.name == "left arm"));
    }

    #[test]
    fn a_saver_keeps_absent_patches_and_remembers_a_failed_save() {
        let dir = std::env::temp_dir().join(format!("knit3d-saver-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let project_path = dir.join("ball.knit.ron");
        let project = samples::ball_project();
        let mut old = Progress::new(&project);
        old.patches[0].name = "gone".into();
        old.patches[0].made = vec![(0, 3)];
        let mut saver = Saver::lock(&project_path).unwrap();
        saver.keep(old.absent(&project));
        saver.save(Progress::new(&project)).unwrap();
        let saved = Progress::load(&path_for(&project_path)).unwrap().unwrap();
        assert_eq!(saved.patches.len(), 3);
        assert_eq!(saved.patches[2].name, "gone");
        assert_eq!(saved.patches[2].made, [(0, 3)]);
        // A second follower of the same project is refused while the first holds it...
        let e = Saver::lock(&project_path).unwrap_err();
        assert!(
            e.to_string().contains("already open in another knit3d"),
            "{e}"
        );
        // ...and lets in once the first has gone (or was killed: the lock goes with the file).
        drop(saver);
        let mut saver = Saver::lock(&project_path).unwrap();
        // A save that cannot be written is remembered until one can.
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(saver.save(Progress::new(&project)).is_err());
        assert!(saver.failed.is_some());
    }

    #[test]
    fn damaged_progress_is_refused_with_the_place() {
        let project = samples::ball_project();
        let good = Progress::new(&project);
        assert!(good.check().is_ok());
        let total = good.patches[0].rounds.iter().sum::<u32>() as usize;
        type Edit = Box<dyn Fn(&mut Progress)>;
        let cases: Vec<(Edit, &str)> = vec![
            (
                Box::new(|p| p.patches[0].made = vec![(0, usize::MAX)]),
                "made stitches",
            ),
            (
                Box::new(|p| p.patches[0].made = vec![(5, 2)]),
                "made stitches",
            ),
            (
                Box::new(|p| p.patches[0].made = vec![(0, 4), (2, 6)]),
                "made stitches",
            ),
            (
                Box::new(|p| p.patches[0].cursor = (99, 0)),
                "round 100, stitch 1",
            ),
            (
                Box::new(|p| p.patches[0].cursor = (0, usize::MAX)),
                "is not in the patch",
            ),
            (Box::new(|p| p.patches[0].rounds = vec![u32::MAX]), "limits"),
            (
                Box::new(|p| p.patches[0].name = "a\x1b[2J".into()),
                "control characters",
            ),
            (Box::new(|p| p.patches[1].name = "ball".into()), "same name"),
            (
                Box::new(move |p| {
                    p.history.push(Mark {
                        patch: "ball".into(),
                        first: total,
                        count: 1,
                    })
                }),
                "undo mark 1",
            ),
            (
                Box::new(|p| {
                    p.history.push(Mark {
                        patch: "ball".into(),
                        first: usize::MAX,
                        count: 2,
                    })
                }),
                "undo mark 1",
            ),
        ];
        for (edit, says) in cases {
            let mut p = good.clone();
            edit(&mut p);
            let problem = p.check().unwrap_err();
            assert!(problem.contains(says), "{says}: {problem}");
        }
    }
}
