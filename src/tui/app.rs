//! All the front end's state, and [`App::update`]: one action in, the new state out. No
//! terminal here, so every behaviour is unit-tested directly.

use super::Terms;
use super::keymap::{Action, Context};
use super::progress::{self, Mark, PatchProgress, Progress};
use super::style::Look;
use crate::export::finishing::{self, FaceStep, FaceStepKind, PieceFinish};
use crate::pattern::written::{Part, round_parts};
use crate::pattern::{Round, Stitch};
use crate::project::Project;

/// Marks further apart than this (seconds) are a pause, not crochet time.
pub const PAUSE_S: f64 = 300.0;
/// Timed stitches needed before "time left" uses the crocheter's own pace.
pub const PACE_AFTER: u32 = 30;

/// A reminder at the right moment (stuffing, safety eyes, the end of a piece) that must be
/// acknowledged (Enter) before the cursor moves on. The texts are the written pattern's
/// ([`crate::export::finishing`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Prompt {
    pub title: String,
    pub lines: Vec<String>,
    /// The piece's last stitch: acknowledging goes on to the next unfinished piece.
    pub piece_done: bool,
}

/// A window over the chart.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Window {
    /// The key list (`?`).
    Keys { scroll: u16 },
    /// How to make the stitch under the cursor (`i`, right click).
    HowTo { scroll: u16 },
    /// Something the user must read before going on (the pattern changed under their progress).
    Notice { lines: Vec<String>, scroll: u16 },
}

pub struct App {
    pub project: Project,
    /// The project file's name, for the title.
    pub title: String,
    /// The patch being shown (index into `project.patches`).
    pub patch: usize,
    /// Per patch: the cursor (round, stitch), 0-based.
    pub cursors: Vec<(usize, usize)>,
    /// Per patch: made flags, flattened through the rounds.
    pub made: Vec<Vec<bool>>,
    /// Per patch: flat index of each round's first stitch.
    pub starts: Vec<Vec<usize>>,
    /// Stitches marked made, oldest first (runs), for undo.
    pub history: Vec<Mark>,
    pub terms: Terms,
    /// Cells per stitch, 1 to 3.
    pub zoom: u8,
    pub window: Option<Window>,
    /// `p` was pressed: on a wide screen the side panel is hidden; on a narrow one the whole
    /// panel is shown instead of the chart.
    pub panel_swapped: bool,
    /// The terminal's size, for mouse clicks and layout.
    pub size: (u16, u16),
    /// A one-action message ("Nothing to undo").
    pub message: Option<String>,
    pub look: Look,
    pub quit: bool,
    /// The project's yarn and time ([`crate::yarn::estimate`]), counted once.
    pub yarn: crate::yarn::YarnEstimate,
    /// The stuffed toy, simulated the first time the 3D view is opened.
    pub toy: Option<super::toy3d::Toy3d>,
    /// Where the 3D view looks from, while it is shown.
    pub toy_view: Option<crate::preview::View>,
    /// Per patch: how it is stuffed and finished (the written pattern's texts).
    pub finishes: Vec<PieceFinish>,
    /// Per patch: its face steps (safety eyes, embroidery), as `print` says them.
    pub faces: Vec<Vec<FaceStep>>,
    /// Per patch: piece k of n (1-based) among the pieces worked alike ("make 2").
    pub pieces: Vec<(usize, usize)>,
    /// The assembly steps, their done flags and the checklist's cursor.
    pub assembly: Vec<String>,
    pub assembly_done: Vec<bool>,
    pub assembly_cursor: usize,
    /// The assembly checklist is shown instead of a patch.
    pub on_assembly: bool,
    /// The reminder waiting for Enter, if any.
    pub prompt: Option<Prompt>,
    /// The aligned chart (each stitch above the stitches it is worked into) instead of the
    /// round-by-round one.
    pub aligned: bool,
    /// Seconds (any fixed origin) at this action: set by the loop before each update.
    pub now: f64,
    /// When the last stitch was marked, for the timer.
    pub last_mark_at: Option<f64>,
    /// Per patch: seconds of crochet and the stitches they were measured over (saved).
    pub worked: Vec<(f64, u32)>,
    /// Seconds of crochet in this session.
    pub session_s: f64,
    /// A stitch beyond unmade ones was asked to be marked: (patch, flat); a second Space marks it.
    pub confirm: Option<(usize, usize)>,
    /// Rounds written out ([`App::round_parts`]), by (patch, round, terms): a frame writes
    /// the cursor's round and the next, and writing a round of a big toy's takes milliseconds.
    written: std::cell::RefCell<WrittenRounds>,
}

type WrittenRounds = std::collections::HashMap<(usize, usize, Terms), Vec<Part>>;

impl App {
    /// The app for `project`, resuming `progress` (already reconciled with the project).
    pub fn new(project: Project, progress: &Progress, title: String, look: Look) -> App {
        let mut cursors = Vec::new();
        let mut made = Vec::new();
        let mut starts = Vec::new();
        for pattern in &project.patches {
            let shape: Vec<u32> = pattern
                .rounds
                .iter()
                .map(|r| r.stitches.len() as u32)
                .collect();
            let total = shape.iter().sum::<u32>() as usize;
            let st = progress::starts(&shape);
            let saved = progress.patches.iter().find(|p| p.name == pattern.name);
            let mut flags = vec![false; total];
            let mut cursor = (0, 0);
            if let Some(p) = saved {
                for &(a, b) in &p.made {
                    for f in flags.iter_mut().take(b.min(total)).skip(a) {
                        *f = true;
                    }
                }
                let r = p.cursor.0.min(shape.len().saturating_sub(1));
                let s = p
                    .cursor
                    .1
                    .min((shape.get(r).copied().unwrap_or(1) as usize).saturating_sub(1));
                cursor = (r, s);
            }
            cursors.push(cursor);
            made.push(flags);
            starts.push(st);
        }
        let patch = project
            .patches
            .iter()
            .position(|p| p.name == progress.current)
            .unwrap_or(0);
        let finishes = project
            .patches
            .iter()
            .map(|p| finishing::piece_finish(&project, p))
            .collect();
        let faces = project
            .patches
            .iter()
            .map(|p| finishing::face_steps(&project, p))
            .collect();
        let mut pieces = vec![(1, 1); project.patches.len()];
        for group in crate::export::written::piece_groups(&project) {
            for (k, &i) in group.iter().enumerate() {
                pieces[i] = (k + 1, group.len());
            }
        }
        let assembly = finishing::assembly_steps(&project);
        let mut assembly_done = progress.assembly.clone();
        assembly_done.resize(assembly.len(), false);
        let worked = project
            .patches
            .iter()
            .map(|pattern| {
                progress
                    .patches
                    .iter()
                    .find(|p| p.name == pattern.name)
                    .map_or((0.0, 0), |p| (p.seconds, p.timed))
            })
            .collect();
        App {
            yarn: crate::yarn::estimate(&project),
            toy: None,
            toy_view: None,
            finishes,
            faces,
            pieces,
            assembly_cursor: progress
                .assembly_cursor
                .min(assembly.len().saturating_sub(1)),
            on_assembly: progress.on_assembly && !assembly.is_empty(),
            assembly,
            assembly_done,
            prompt: None,
            aligned: progress.aligned,
            now: 0.0,
            last_mark_at: None,
            worked,
            session_s: 0.0,
            confirm: None,
            project,
            title,
            patch,
            cursors,
            made,
            starts,
            history: progress.history.clone(),
            terms: progress.terms,
            zoom: progress.zoom.clamp(1, 3),
            window: None,
            panel_swapped: false,
            size: (80, 24),
            message: None,
            look,
            quit: false,
            written: Default::default(),
        }
    }

    /// Round `r` of the shown patch as written parts ([`round_parts`], with the colour the
    /// rounds before it end in), written once and kept.
    pub fn round_parts(&self, r: usize) -> Vec<Part> {
        let Some(round) = self.round_of_patch(r) else {
            return Vec::new();
        };
        let key = (self.patch, r, self.terms);
        let mut written = self.written.borrow_mut();
        if written.len() > 64 {
            written.clear();
        }
        written
            .entry(key)
            .or_insert_with(|| {
                let names: Vec<String> = self
                    .project
                    .palette
                    .iter()
                    .map(|y| y.name.clone())
                    .collect();
                let before = self.colour_before(r);
                round_parts(round, self.terms, &names, before)
            })
            .clone()
    }

    /// The colour the rounds of the shown patch before `r` end in (`None` before round 1).
    pub fn colour_before(&self, r: usize) -> Option<u16> {
        let pattern = self.project.patches.get(self.patch)?;
        pattern.rounds[..r.min(pattern.rounds.len())]
            .iter()
            .rev()
            .find_map(|round| round.stitches.last())
            .map(|s| s.colour)
    }

    /// The progress to save: exactly what reopening needs.
    pub fn progress(&self) -> Progress {
        Progress {
            format: progress::FORMAT.into(),
            version: progress::VERSION,
            current: self
                .project
                .patches
                .get(self.patch)
                .map(|p| p.name.clone())
                .unwrap_or_default(),
            terms: self.terms,
            zoom: self.zoom,
            patches: self
                .project
                .patches
                .iter()
                .enumerate()
                .map(|(i, pattern)| PatchProgress {
                    cursor: self.cursors[i],
                    made: progress::to_ranges(&self.made[i]),
                    seconds: self.worked[i].0,
                    timed: self.worked[i].1,
                    ..PatchProgress::new(pattern)
                })
                .collect(),
            history: self.history.clone(),
            assembly: self.assembly_done.clone(),
            assembly_cursor: self.assembly_cursor,
            on_assembly: self.on_assembly,
            aligned: self.aligned,
        }
    }

    /// Which bindings apply now.
    pub fn context(&self) -> Context {
        if self.window.is_some() {
            Context::Window
        } else if self.prompt.is_some() {
            Context::Prompt
        } else if self.on_assembly {
            Context::Assembly
        } else {
            Context::Chart
        }
    }

    /// The name of palette colour `i`.
    pub fn yarn_name(&self, i: u16) -> String {
        crate::pattern::written::colour_name(
            &self
                .project
                .palette
                .iter()
                .map(|y| y.name.clone())
                .collect::<Vec<_>>(),
            i,
        )
    }

    /// The stitch after the cursor's, in working order (the next round's first at a round's end).
    pub fn next_stitch(&self) -> Option<&Stitch> {
        let (r, s) = self.cursor();
        let p = self.project.patches.get(self.patch)?;
        p.rounds.get(r)?.stitches.get(s + 1).or_else(|| {
            p.rounds[r + 1..]
                .iter()
                .find_map(|round| round.stitches.first())
        })
    }

    /// The one-stitch-ahead reminder: on the stitch before a colour change (not yet made),
    /// what to do in this stitch.
    pub fn ahead(&self) -> Option<String> {
        if self.on_assembly || self.prompt.is_some() {
            return None;
        }
        let (r, s) = self.cursor();
        let here = self.stitch()?;
        let next = self.next_stitch()?;
        if next.colour == here.colour || self.is_made(r, s) {
            return None;
        }
        Some(finishing::colour_change_ahead(&self.yarn_name(next.colour)))
    }

    /// Stitches of round `r` made up to and including stitch `s`, counted as a crocheter counts
    /// a round (an increase makes two): the first and last of the stitch's own.
    pub fn count_at(&self, r: usize, s: usize) -> (u32, u32) {
        let Some(round) = self.round_of_patch(r) else {
            return (0, 0);
        };
        let before: u32 = round.stitches.iter().take(s).map(|st| st.makes).sum();
        let own = round.stitches.get(s).map_or(1, |st| st.makes);
        (before + 1, before + own)
    }

    /// The crocheter's own pace (stitches a minute), once enough stitches were timed.
    pub fn pace(&self) -> Option<f64> {
        let (secs, n) = self
            .worked
            .iter()
            .fold((0.0, 0), |(a, b), &(s, t)| (a + s, b + t));
        (n >= PACE_AFTER && secs > 0.0).then(|| f64::from(n) * 60.0 / secs)
    }

    pub fn has_patches(&self) -> bool {
        !self.project.patches.is_empty()
    }

    /// The cursor (round, stitch) of the current patch.
    pub fn cursor(&self) -> (usize, usize) {
        self.cursors.get(self.patch).copied().unwrap_or((0, 0))
    }

    /// Rounds of the current patch.
    pub fn rounds(&self) -> usize {
        self.project
            .patches
            .get(self.patch)
            .map_or(0, |p| p.rounds.len())
    }

    /// Round `r` of the current patch, if it has one.
    fn round_of_patch(&self, r: usize) -> Option<&Round> {
        self.project
            .patches
            .get(self.patch)
            .and_then(|p| p.rounds.get(r))
    }

    /// Stitches in round `r` of the current patch.
    pub fn round_len(&self, r: usize) -> usize {
        self.round_of_patch(r).map_or(0, |r| r.stitches.len())
    }

    /// The stitch under the cursor, if the patch has one there.
    pub fn stitch(&self) -> Option<&Stitch> {
        let (r, s) = self.cursor();
        self.round_of_patch(r)?.stitches.get(s)
    }

    /// Flat index (through the patch) of round `r`, stitch `s` of the current patch.
    pub fn flat(&self, r: usize, s: usize) -> usize {
        self.starts[self.patch].get(r).copied().unwrap_or(0) + s
    }

    pub fn is_made(&self, r: usize, s: usize) -> bool {
        self.made
            .get(self.patch)
            .and_then(|m| m.get(self.flat(r, s)))
            .copied()
            .unwrap_or(false)
    }

    /// Made and total stitches of patch `i`.
    pub fn patch_done(&self, i: usize) -> (usize, usize) {
        self.made
            .get(i)
            .map_or((0, 0), |m| (m.iter().filter(|&&x| x).count(), m.len()))
    }

    /// Made and total stitches of the whole toy.
    pub fn toy_done(&self) -> (usize, usize) {
        (0..self.made.len())
            .map(|i| self.patch_done(i))
            .fold((0, 0), |(a, b), (c, d)| (a + c, b + d))
    }

    fn set_cursor(&mut self, r: usize, s: usize) {
        if let Some(c) = self.cursors.get_mut(self.patch) {
            *c = (r, s);
        }
    }

    /// Next stitch, wrapping to the next round; `false` at the patch's last stitch.
    fn step_forward(&mut self) -> bool {
        let (r, s) = self.cursor();
        if s + 1 < self.round_len(r) {
            self.set_cursor(r, s + 1);
            return true;
        }
        // Skip empty rounds (none in a workable pattern, but never trust input).
        let mut next = r + 1;
        while next < self.rounds() {
            if self.round_len(next) > 0 {
                self.set_cursor(next, 0);
                return true;
            }
            next += 1;
        }
        false
    }

    fn step_back(&mut self) -> bool {
        let (r, s) = self.cursor();
        if s > 0 {
            self.set_cursor(r, s - 1);
            return true;
        }
        let mut prev = r;
        while prev > 0 {
            prev -= 1;
            let n = self.round_len(prev);
            if n > 0 {
                self.set_cursor(prev, n - 1);
                return true;
            }
        }
        false
    }

    fn go_round(&mut self, r: usize) {
        let (_, s) = self.cursor();
        let s = s.min(self.round_len(r).saturating_sub(1));
        self.set_cursor(r, s);
    }

    fn mark_made(&mut self) {
        let (r, s) = self.cursor();
        if self.stitch().is_none() {
            return;
        }
        let flat = self.flat(r, s);
        if self.made[self.patch][flat] {
            return;
        }
        self.made[self.patch][flat] = true;
        if let Some(t) = self.last_mark_at {
            let gap = self.now - t;
            if (0.0..PAUSE_S).contains(&gap) {
                self.worked[self.patch].0 += gap;
                self.worked[self.patch].1 += 1;
                self.session_s += gap;
            }
        }
        self.last_mark_at = Some(self.now);
        let name = &self.project.patches[self.patch].name;
        match self.history.last_mut() {
            Some(m) if &m.patch == name && m.first + m.count == flat => m.count += 1,
            _ => self.history.push(Mark {
                patch: name.clone(),
                first: flat,
                count: 1,
            }),
        }
    }

    fn undo(&mut self) {
        let Some(mark) = self.history.last_mut() else {
            self.message = Some("Nothing to undo.".into());
            return;
        };
        mark.count -= 1;
        let (name, flat) = (mark.patch.clone(), mark.first + mark.count);
        if mark.count == 0 {
            self.history.pop();
        }
        let Some(p) = self.project.patches.iter().position(|p| p.name == name) else {
            return;
        };
        self.patch = p;
        if let Some(f) = self.made[p].get_mut(flat) {
            *f = false;
        }
        let starts = &self.starts[p];
        let r = starts.partition_point(|&s| s <= flat).saturating_sub(1);
        let s = flat - starts.get(r).copied().unwrap_or(0);
        self.set_cursor(r, s);
        self.message = Some(format!(
            "Undone: round {} stitch {} is not made.",
            r + 1,
            s + 1
        ));
    }

    /// The first unmade stitch of the current patch before the cursor, if any.
    fn first_unmade_before_cursor(&self) -> Option<(usize, usize)> {
        let (r, s) = self.cursor();
        let flat = self.flat(r, s);
        let first = self.made.get(self.patch)?.iter().position(|&m| !m)?;
        if first >= flat {
            return None;
        }
        let starts = &self.starts[self.patch];
        let fr = starts.partition_point(|&x| x <= first).saturating_sub(1);
        Some((fr, first - starts[fr]))
    }

    /// Space on a stitch: mark it, then either a reminder (stuffing, the end of the piece) that
    /// waits for Enter, or the next stitch.
    fn made_it(&mut self) {
        let (r, s) = self.cursor();
        let was = self.is_made(r, s);
        self.mark_made();
        let last_of_round = s + 1 == self.round_len(r);
        if !was && self.is_made(r, s) && last_of_round {
            let name = crate::export::written::display_name(&self.project.patches[self.patch].name);
            let f = &self.finishes[self.patch];
            let face = &self.faces[self.patch];
            let face_here = |kind: FaceStepKind| {
                face.iter()
                    .filter(move |st| st.kind == kind && st.after_round == r + 1)
                    .map(|st| st.text.clone())
            };
            // Safety eyes first: they go in before the stuffing.
            let mut lines: Vec<String> = face_here(FaceStepKind::SafetyEyes).collect();
            let eyes = !lines.is_empty();
            let piece_done = r + 1 == self.rounds();
            let stuff = !piece_done && f.stuff_after == Some(r);
            let mut title = match (eyes, stuff) {
                (true, true) => format!("{name}: insert safety eyes now, then stuff"),
                (true, false) => format!("{name}: insert safety eyes now"),
                (false, true) => format!("{name}: time to stuff"),
                (false, false) => format!("{name}: end of round {}", r + 1),
            };
            if !piece_done {
                lines.extend(f.after_round(r));
            }
            if piece_done {
                let (k, n) = self.pieces[self.patch];
                title = if n > 1 {
                    format!("{name} is finished (piece {k} of {n})")
                } else {
                    format!("{name} is finished")
                };
                lines.push(f.end.clone());
                lines.extend(face_here(FaceStepKind::Embroidery));
                let (done, total) = self.patch_done(self.patch);
                if done < total {
                    lines.push(format!(
                        "{} stitches of it are not marked yet (. goes to the first).",
                        total - done
                    ));
                }
            }
            if !lines.is_empty() {
                self.prompt = Some(Prompt {
                    title,
                    lines,
                    piece_done,
                });
                return;
            }
        }
        if !self.step_forward() {
            let name = &self.project.patches[self.patch].name;
            let (done, total) = self.patch_done(self.patch);
            self.message = Some(if done == total {
                format!("{name} is finished! Tab for the next piece.")
            } else {
                format!(
                    "Last stitch of {name}; {} stitches are not marked yet (. goes to the first).",
                    total - done
                )
            });
        }
    }

    /// Enter on a reminder: it is done; the cursor moves on (after a piece: to the next
    /// unfinished piece, or the assembly once every piece is made).
    fn acknowledge(&mut self) {
        let Some(prompt) = self.prompt.take() else {
            return;
        };
        if !prompt.piece_done {
            self.step_forward();
            return;
        }
        let n = self.project.patches.len();
        let next = (1..n).map(|d| (self.patch + d) % n).find(|&i| {
            let (done, total) = self.patch_done(i);
            done < total
        });
        match next {
            Some(i) => {
                self.show_tab(i);
                let (k, m) = self.pieces[i];
                let name = crate::export::written::display_name(&self.project.patches[i].name);
                self.message = Some(if m > 1 {
                    format!("Next: {name} (piece {k} of {m}).")
                } else {
                    format!("Next: {name}.")
                });
            }
            None if !self.assembly.is_empty() => {
                self.show_tab(n);
                self.message = Some("Every piece is made: now the assembly.".into());
            }
            None => self.message = Some("Every piece is made!".into()),
        }
    }

    /// Tabs: one per patch, then the assembly (when the toy has one).
    pub fn tabs(&self) -> usize {
        self.project.patches.len() + usize::from(!self.assembly.is_empty())
    }

    /// The tab shown: the patch's index, or `patches.len()` for the assembly.
    pub fn tab(&self) -> usize {
        if self.on_assembly {
            self.project.patches.len()
        } else {
            self.patch
        }
    }

    fn show_tab(&mut self, i: usize) {
        if i < self.project.patches.len() {
            self.patch = i;
            self.on_assembly = false;
        } else if !self.assembly.is_empty() {
            self.on_assembly = true;
        }
        self.prompt = None;
    }

    /// Space on an assembly step: done (or not done again), then the next step.
    fn assembly_mark(&mut self) {
        let i = self.assembly_cursor;
        let Some(done) = self.assembly_done.get_mut(i) else {
            return;
        };
        *done = !*done;
        if *done {
            if i + 1 < self.assembly.len() {
                self.assembly_cursor = i + 1;
            } else if self.assembly_done.iter().all(|&d| d) {
                self.message = Some("The toy is finished!".into());
            }
        } else {
            self.message = Some(format!("Step {} is not done.", i + 1));
        }
    }

    /// Undo on the checklist: the step before the cursor (or at it) is not done.
    fn assembly_undo(&mut self) {
        let i = (0..=self
            .assembly_cursor
            .min(self.assembly.len().saturating_sub(1)))
            .rev()
            .find(|&i| self.assembly_done[i]);
        match i {
            Some(i) => {
                self.assembly_done[i] = false;
                self.assembly_cursor = i;
                self.message = Some(format!("Undone: step {} is not done.", i + 1));
            }
            None => self.message = Some("Nothing to undo.".into()),
        }
    }

    /// Applies one action.
    pub fn update(&mut self, action: Action) {
        self.message = None;
        let confirm = self.confirm.take();
        if !self.has_patches() {
            if matches!(action, Action::Quit) {
                self.quit = true;
            }
            return;
        }
        // A reminder waits for Enter (Space, "made it", counts as done too); the cursor stays.
        let action = match action {
            Action::Made if self.prompt.is_some() => Action::Acknowledge,
            a => a,
        };
        if self.prompt.is_some()
            && self.window.is_none()
            && !matches!(
                action,
                Action::Acknowledge
                    | Action::Undo
                    | Action::Quit
                    | Action::Resize { .. }
                    | Action::Keys
                    | Action::HowTo
                    | Action::ToggleTerms
                    | Action::Zoom
            )
        {
            self.message = Some("Enter when done (u undoes the stitch).".into());
            return;
        }
        if action == Action::Made
            && !self.on_assembly
            && let Some(first) = self.first_unmade_before_cursor()
        {
            let flat = self.flat(self.cursor().0, self.cursor().1);
            if confirm != Some((self.patch, flat)) {
                self.confirm = Some((self.patch, flat));
                let (r, s) = first;
                self.message = Some(format!(
                    "Round {} stitch {} is not made yet: Space again marks this one anyway, . goes there.",
                    r + 1,
                    s + 1
                ));
                return;
            }
        }
        if self.on_assembly {
            let n = self.assembly.len();
            match action {
                Action::Down | Action::Right => {
                    self.assembly_cursor = (self.assembly_cursor + 1).min(n.saturating_sub(1));
                    return;
                }
                Action::Up | Action::Left => {
                    self.assembly_cursor = self.assembly_cursor.saturating_sub(1);
                    return;
                }
                Action::RoundStart | Action::FirstRound => {
                    self.assembly_cursor = 0;
                    return;
                }
                Action::RoundEnd | Action::LastRound => {
                    self.assembly_cursor = n.saturating_sub(1);
                    return;
                }
                Action::Resume => {
                    self.assembly_cursor = self
                        .assembly_done
                        .iter()
                        .position(|d| !d)
                        .unwrap_or(self.assembly_cursor);
                    return;
                }
                _ => {}
            }
        }
        let (r, _) = self.cursor();
        match action {
            Action::Up => {
                if r + 1 < self.rounds() {
                    self.go_round(r + 1);
                }
            }
            Action::Down => {
                if r > 0 {
                    self.go_round(r - 1);
                }
            }
            Action::Right => {
                self.step_forward();
            }
            Action::Left => {
                self.step_back();
            }
            Action::Made if self.on_assembly => self.assembly_mark(),
            Action::Made => self.made_it(),
            Action::Acknowledge => self.acknowledge(),
            Action::Undo if self.on_assembly => self.assembly_undo(),
            Action::Undo => {
                self.prompt = None;
                self.undo();
            }
            Action::NextPatch => self.show_tab((self.tab() + 1) % self.tabs()),
            Action::PrevPatch => self.show_tab((self.tab() + self.tabs() - 1) % self.tabs()),
            Action::ShowTab(i) => self.show_tab(i),
            Action::Select {
                round,
                stitch,
                explain,
            } => {
                if round < self.rounds() && stitch < self.round_len(round) {
                    self.set_cursor(round, stitch);
                    if explain {
                        self.window = Some(Window::HowTo { scroll: 0 });
                    }
                }
            }
            Action::ToggleChart => self.aligned = !self.aligned,
            Action::RoundStart => self.set_cursor(r, 0),
            Action::RoundEnd => self.set_cursor(r, self.round_len(r).saturating_sub(1)),
            Action::FirstRound => self.set_cursor(0, 0),
            Action::LastRound => self.set_cursor(self.rounds().saturating_sub(1), 0),
            Action::Resume => match self.made[self.patch].iter().position(|&m| !m) {
                Some(flat) => {
                    let starts = &self.starts[self.patch];
                    let r = starts.partition_point(|&s| s <= flat).saturating_sub(1);
                    self.set_cursor(r, flat - starts[r]);
                }
                None => self.message = Some("Every stitch of this patch is made.".into()),
            },
            Action::HowTo => self.window = Some(Window::HowTo { scroll: 0 }),
            Action::Keys => self.window = Some(Window::Keys { scroll: 0 }),
            Action::ToggleTerms => {
                self.terms = match self.terms {
                    Terms::Us => Terms::Uk,
                    Terms::Uk => Terms::Us,
                };
                self.message = Some(match self.terms {
                    Terms::Us => "US terms: sc = single crochet.".into(),
                    Terms::Uk => "UK terms: dc = double crochet (US sc).".into(),
                });
            }
            Action::Zoom => self.zoom = self.zoom % 3 + 1,
            Action::TogglePanel => self.panel_swapped = !self.panel_swapped,
            Action::ToggleToy => {
                if self.toy_view.take().is_none() {
                    if self.toy.is_none() {
                        self.toy = Some(super::toy3d::Toy3d::new(&self.project));
                    }
                    self.toy_view = Some(crate::preview::View::default());
                }
            }
            Action::TurnToy { yaw, pitch } => {
                if let Some(view) = &mut self.toy_view {
                    let step = std::f64::consts::PI / 12.0;
                    view.yaw += f64::from(yaw) * step;
                    view.pitch = (view.pitch + f64::from(pitch) * step).clamp(-1.5, 1.5);
                } else {
                    self.message = Some("Press 3 to show the stuffed toy first.".into());
                }
            }
            Action::Close => self.window = None,
            Action::ScrollUp | Action::ScrollDown => {
                let down = action == Action::ScrollDown;
                if let Some(
                    Window::Keys { scroll }
                    | Window::HowTo { scroll }
                    | Window::Notice { scroll, .. },
                ) = &mut self.window
                {
                    *scroll = if down {
                        scroll.saturating_add(1).min(200)
                    } else {
                        scroll.saturating_sub(1)
                    };
                }
            }
            Action::Quit => self.quit = true,
            Action::Resize { width, height } => self.size = (width, height),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;
    use crate::tui::style::Colours;

    fn app() -> App {
        let project = samples::ball_project();
        let progress = Progress::new(&project);
        App::new(
            project,
            &progress,
            "ball.knit.ron".into(),
            Look {
                colours: Colours::None,
                ascii: false,
            },
        )
    }

    #[test]
    fn the_3d_view_opens_turns_and_closes() {
        let mut a = app();
        a.update(Action::TurnToy { yaw: 1, pitch: 0 });
        assert!(
            a.toy_view.is_none() && a.message.is_some(),
            "nothing to turn yet"
        );
        a.update(Action::ToggleToy);
        let start = a.toy_view.expect("3 shows the toy");
        assert!(a.toy.is_some(), "the toy is simulated on first view");
        a.update(Action::TurnToy { yaw: 1, pitch: 0 });
        a.update(Action::TurnToy { yaw: 0, pitch: -1 });
        let turned = a.toy_view.unwrap();
        assert!(turned.yaw > start.yaw && turned.pitch < start.pitch);
        // The cursor still moves while the toy is shown.
        a.update(Action::Up);
        assert_eq!(a.cursor().0, 1);
        a.update(Action::ToggleToy);
        assert!(a.toy_view.is_none());
    }

    #[test]
    fn made_advances_and_wraps_to_the_next_round() {
        let mut a = app();
        for _ in 0..6 {
            a.update(Action::Made);
        }
        assert_eq!(
            a.cursor(),
            (1, 0),
            "six stitches of round 1 made: round 2, stitch 1"
        );
        assert_eq!(a.patch_done(0), (6, a.project.patches[0].stitch_count()));
        assert_eq!(a.history.len(), 1, "consecutive stitches are one run");
        assert_eq!(a.history[0].count, 6);
    }

    #[test]
    fn undo_is_unlimited_and_goes_back_to_the_stitch() {
        let mut a = app();
        for _ in 0..10 {
            a.update(Action::Made);
        }
        a.update(Action::NextPatch);
        a.update(Action::Made);
        assert_eq!(a.toy_done().0, 11);
        a.update(Action::Undo);
        assert_eq!((a.patch, a.cursor()), (1, (0, 0)));
        for _ in 0..10 {
            a.update(Action::Undo);
        }
        assert_eq!((a.patch, a.cursor()), (0, (0, 0)));
        assert_eq!(a.toy_done().0, 0);
        a.update(Action::Undo);
        assert_eq!(a.message.as_deref(), Some("Nothing to undo."));
    }

    #[test]
    fn cursor_keys_move_within_the_patch() {
        let mut a = app();
        a.update(Action::Left);
        assert_eq!(a.cursor(), (0, 0), "nothing before round 1 stitch 1");
        a.update(Action::RoundEnd);
        assert_eq!(a.cursor(), (0, 5));
        a.update(Action::Up);
        assert_eq!(a.cursor(), (1, 5), "round 2 keeps the stitch column");
        a.update(Action::Up);
        a.update(Action::RoundEnd);
        assert_eq!(a.cursor(), (2, 11));
        a.update(Action::Right);
        assert_eq!(a.cursor(), (3, 0), "right wraps into the next round");
        a.update(Action::Left);
        assert_eq!(a.cursor(), (2, 11));
        a.update(Action::LastRound);
        assert_eq!(a.cursor(), (7, 0));
        a.update(Action::Up);
        assert_eq!(a.cursor(), (7, 0));
        a.update(Action::RoundStart);
        a.update(Action::FirstRound);
        assert_eq!(a.cursor(), (0, 0));
        // Moving never marks anything.
        assert_eq!(a.toy_done().0, 0);
    }

    #[test]
    fn patches_keep_their_own_cursor() {
        let mut a = app();
        a.update(Action::Up);
        a.update(Action::NextPatch);
        assert_eq!((a.patch, a.cursor()), (1, (0, 0)));
        a.update(Action::NextPatch);
        assert_eq!((a.patch, a.cursor()), (0, (1, 0)));
        a.update(Action::PrevPatch);
        assert_eq!(a.patch, 1);
    }

    #[test]
    fn last_stitch_says_finished() {
        let mut a = app();
        let n = a.project.patches[0].stitch_count();
        while a.patch_done(0).0 < n {
            a.update(Action::Made);
        }
        let prompt = a.prompt.clone().expect("the end of a piece is a reminder");
        assert!(
            prompt.piece_done && prompt.title.contains("finished"),
            "{prompt:?}"
        );
        assert!(prompt.lines.contains(&a.finishes[0].end));
        a.update(Action::Made);
        assert_eq!(a.prompt, None);
        assert_eq!(a.patch, 1, "on to the next unfinished piece");
        assert_eq!(a.message.as_deref(), Some("Next: Arm."));
        a.update(Action::PrevPatch);
        a.update(Action::Made);
        assert_eq!(a.patch_done(0), (n, n));
        a.update(Action::Resume);
        assert_eq!(
            a.message.as_deref(),
            Some("Every stitch of this patch is made.")
        );
    }

    /// Marks stitches until the cursor is at `(r, s)`, acknowledging any reminder on the way.
    fn work_to(a: &mut App, r: usize, s: usize) {
        for _ in 0..10_000 {
            if a.cursor() == (r, s) {
                return;
            }
            a.update(Action::Made);
        }
        panic!("never reached round {} stitch {}", r + 1, s + 1);
    }

    #[test]
    fn stuffing_prompt_waits_for_enter_with_the_printed_text() {
        let mut a = app();
        let after = a.finishes[0].stuff_after.expect("the ball is stuffed");
        let last = a.round_len(after) - 1;
        work_to(&mut a, after, last);
        assert_eq!(a.prompt, None, "no reminder before the round is done");
        a.update(Action::Made);
        let prompt = a.prompt.clone().expect("stuffing is a reminder");
        assert!(prompt.title.contains("stuff"), "{prompt:?}");
        assert_eq!(prompt.lines, [a.finishes[0].stuff.clone()]);
        let printed =
            crate::export::written_pattern(&a.project, Terms::Us, crate::export::TextFormat::Text);
        assert!(printed.contains(&prompt.lines[0]), "one source of truth");
        assert_eq!(a.context(), Context::Prompt);
        // The cursor waits: moving is refused with a line saying why.
        a.update(Action::Up);
        assert_eq!(a.cursor(), (after, last));
        assert!(a.message.as_deref().unwrap().contains("Enter"));
        a.update(Action::Acknowledge);
        assert_eq!((a.prompt.clone(), a.cursor()), (None, (after + 1, 0)));
        // Undo from a reminder takes the stitch back and drops the reminder.
        let last_round = a.rounds() - 1;
        work_to(&mut a, last_round, 0);
        let before = a.patch_done(0).0;
        a.update(Action::Undo);
        assert_eq!(a.patch_done(0).0, before - 1);
    }

    #[test]
    fn safety_eyes_prompt_on_their_round_with_the_printed_text() {
        let mut project = samples::ball_project();
        let name = project.patches[0].name.clone();
        for stitch in [3, 8] {
            project.face.eyes.push(crate::project::SafetyEye {
                patch: name.clone(),
                round: 3,
                stitch,
                size_mm: 6,
                painted_mm: 6.0,
                pos: [0.0; 3],
            });
        }
        let progress = Progress::new(&project);
        let look = Look {
            colours: Colours::None,
            ascii: false,
        };
        let mut a = App::new(project, &progress, "ball.knit.ron".into(), look);
        let steps = &a.faces[0];
        assert_eq!(steps.len(), 1);
        let eyes = steps[0].clone();
        // They go in once the rounds around them are worked, at the latest before stuffing.
        let after = eyes.after_round - 1;
        let stuffed = a.finishes[0].stuff_after == Some(after);
        let last = a.round_len(after) - 1;
        work_to(&mut a, after, last);
        assert_eq!(a.prompt, None);
        a.update(Action::Made);
        let prompt = a.prompt.clone().expect("the eyes are a reminder");
        assert!(
            prompt.title.contains("insert safety eyes now"),
            "{prompt:?}"
        );
        assert_eq!(prompt.lines[0], eyes.text);
        assert_eq!(prompt.lines.len(), if stuffed { 2 } else { 1 });
        let printed =
            crate::export::written_pattern(&a.project, Terms::Us, crate::export::TextFormat::Text);
        assert!(printed.contains(&eyes.text), "one source of truth");
        a.update(Action::Acknowledge);
        assert_eq!(a.cursor(), (after + 1, 0));
    }

    #[test]
    fn colour_change_is_announced_one_stitch_ahead() {
        let mut a = app();
        // Round 3 of the ball starts in the second yarn: the change is in round 2's last stitch.
        work_to(&mut a, 1, 4);
        assert_eq!(a.ahead(), None);
        a.update(Action::Made);
        assert_eq!(a.cursor(), (1, 5));
        let rose = a.project.palette[1].name.clone();
        assert_eq!(
            a.ahead(),
            Some(format!(
                "next stitch: change to {rose} — change in this stitch's last pull-through"
            ))
        );
        a.update(Action::Made);
        assert_eq!(a.ahead(), None, "changed: nothing more to say");
    }

    #[test]
    fn stitches_count_as_a_crocheter_counts() {
        let mut a = app();
        // Round 2 is inc x6: stitch 2 (an inc) makes stitches 3 and 4 of 12.
        a.update(Action::Up);
        a.update(Action::Right);
        assert_eq!(a.count_at(1, 1), (3, 4));
        assert_eq!(a.count_at(0, 5), (6, 6));
    }

    #[test]
    fn marking_out_of_order_asks_first() {
        let mut a = app();
        a.update(Action::Right);
        a.update(Action::Right);
        a.update(Action::Made);
        assert!(!a.is_made(0, 2), "refused the first time");
        assert_eq!(
            a.message.as_deref(),
            Some(
                "Round 1 stitch 1 is not made yet: Space again marks this one anyway, . goes there."
            )
        );
        a.update(Action::Made);
        assert!(a.is_made(0, 2), "marked when asked twice");
        assert_eq!(a.cursor(), (0, 3));
        // Another key in between asks again.
        a.update(Action::Made);
        a.update(Action::Right);
        a.update(Action::Made);
        assert!(!a.is_made(0, 4));
    }

    #[test]
    fn timer_measures_pace_from_marks_leaving_pauses_out() {
        let mut a = app();
        assert_eq!(a.pace(), None);
        for i in 0..=40 {
            a.now = f64::from(i) * 3.0;
            a.update(Action::Made);
        }
        // A long pause is not crochet time.
        a.now += 3600.0;
        a.update(Action::Made);
        assert_eq!(a.worked[0], (120.0, 40));
        assert_eq!(a.session_s, 120.0);
        assert!((a.pace().unwrap() - 20.0).abs() < 1e-9);
        let saved = a.progress();
        let b = App::new(a.project.clone(), &saved, a.title.clone(), a.look);
        assert_eq!(b.worked, a.worked, "time per piece is saved");
        assert_eq!(b.session_s, 0.0, "a new session");
    }

    fn teddy() -> App {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns/teddy.knit.ron");
        let project = Project::load(&path).expect("the example teddy loads");
        let progress = Progress::new(&project);
        App::new(project, &progress, "teddy".into(), app().look)
    }

    #[test]
    fn assembly_checklist_has_its_own_cursor_and_is_saved() {
        let mut a = teddy();
        let steps = crate::export::finishing::assembly_steps(&a.project);
        assert_eq!(a.assembly, steps, "the printed assembly, step by step");
        assert!(steps.len() > 2);
        let n = a.project.patches.len();
        assert_eq!(a.tabs(), n + 1);
        a.update(Action::PrevPatch);
        assert!(a.on_assembly, "the checklist is the last tab");
        a.update(Action::Made);
        a.update(Action::Made);
        assert_eq!(a.assembly_done[..3], [true, true, false]);
        assert_eq!(a.assembly_cursor, 2);
        a.update(Action::Up);
        assert_eq!(a.assembly_cursor, 1);
        a.update(Action::Undo);
        assert_eq!(a.assembly_done[..2], [true, false]);
        a.update(Action::Down);
        a.update(Action::Down);
        let saved = a.progress();
        assert_eq!((saved.assembly_cursor, saved.on_assembly), (3, true));
        let b = App::new(a.project.clone(), &saved, a.title.clone(), a.look);
        assert_eq!(
            (b.on_assembly, b.assembly_cursor, &b.assembly_done),
            (true, 3, &a.assembly_done)
        );
        // The patches' cursors did not move.
        assert_eq!(b.cursors, a.cursors);
        a.update(Action::NextPatch);
        assert_eq!((a.on_assembly, a.patch), (false, 0));
    }

    #[test]
    fn pieces_worked_alike_count_piece_k_of_n() {
        let mut project = samples::ball_project();
        let mut twin = project.patches[1].clone();
        twin.name = "arm 2".into();
        project.patches.push(twin);
        let progress = Progress::new(&project);
        let a = App::new(project, &progress, "t".into(), app().look);
        assert_eq!(a.pieces, [(1, 1), (1, 2), (2, 2)]);
    }

    #[test]
    fn resume_finds_the_first_unmade_stitch() {
        let mut a = app();
        for _ in 0..8 {
            a.update(Action::Made);
        }
        a.update(Action::LastRound);
        a.update(Action::Resume);
        assert_eq!(a.cursor(), (1, 2));
    }

    #[test]
    fn progress_round_trips_through_the_app() {
        let mut a = app();
        for _ in 0..9 {
            a.update(Action::Made);
        }
        a.update(Action::NextPatch);
        a.update(Action::Up);
        a.update(Action::ToggleTerms);
        a.update(Action::Zoom);
        let saved = a.progress();
        let mut b = App::new(a.project.clone(), &saved, a.title.clone(), a.look);
        assert_eq!(b.progress(), saved);
        assert_eq!(
            (b.patch, b.cursor(), b.terms, b.zoom),
            (1, (1, 0), Terms::Uk, 3)
        );
        b.update(Action::Undo);
        assert_eq!((b.patch, b.cursor()), (0, (1, 2)));
    }

    #[test]
    fn windows_open_scroll_and_close() {
        let mut a = app();
        a.update(Action::HowTo);
        assert_eq!(a.window, Some(Window::HowTo { scroll: 0 }));
        assert_eq!(a.context(), Context::Window);
        a.update(Action::ScrollDown);
        a.update(Action::ScrollDown);
        a.update(Action::ScrollUp);
        assert_eq!(a.window, Some(Window::HowTo { scroll: 1 }));
        a.update(Action::Close);
        assert_eq!(a.window, None);
        a.update(Action::Keys);
        assert_eq!(a.window, Some(Window::Keys { scroll: 0 }));
    }

    #[test]
    fn zoom_cycles_one_to_three() {
        let mut a = app();
        assert_eq!(a.zoom, 2);
        a.update(Action::Zoom);
        a.update(Action::Zoom);
        assert_eq!(a.zoom, 1);
    }

    #[test]
    fn empty_project_does_not_panic() {
        let mut project = samples::ball_project();
        project.patches.clear();
        let progress = Progress::new(&project);
        let mut a = App::new(
            project,
            &progress,
            "empty".into(),
            Look {
                colours: Colours::None,
                ascii: true,
            },
        );
        for action in [
            Action::Made,
            Action::Undo,
            Action::NextPatch,
            Action::Up,
            Action::Select {
                round: 3,
                stitch: 3,
                explain: true,
            },
            Action::ShowTab(4),
        ] {
            a.update(action);
        }
        assert_eq!(a.toy_done(), (0, 0));
        a.update(Action::Quit);
        assert!(a.quit);
    }
}
