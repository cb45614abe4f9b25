//! All the front end's state, and [`App::update`]: one action in, the new state out. No
//! terminal here, so every behaviour is unit-tested directly.

use super::Terms;
use super::chart;
use super::keymap::{Action, Context};
use super::progress::{self, Mark, PatchProgress, Progress};
use super::style::Look;
use super::ui;
use crate::pattern::Stitch;
use crate::project::Project;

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
}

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
        App {
            yarn: crate::yarn::estimate(&project),
            toy: None,
            toy_view: None,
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
        }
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
                    ..PatchProgress::new(pattern)
                })
                .collect(),
            history: self.history.clone(),
        }
    }

    /// Which bindings apply now.
    pub fn context(&self) -> Context {
        if self.window.is_some() {
            Context::Window
        } else {
            Context::Chart
        }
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

    /// Stitches in round `r` of the current patch.
    pub fn round_len(&self, r: usize) -> usize {
        self.project
            .patches
            .get(self.patch)
            .and_then(|p| p.rounds.get(r))
            .map_or(0, |r| r.stitches.len())
    }

    /// The stitch under the cursor, if the patch has one there.
    pub fn stitch(&self) -> Option<&Stitch> {
        let (r, s) = self.cursor();
        self.project
            .patches
            .get(self.patch)?
            .rounds
            .get(r)?
            .stitches
            .get(s)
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

    /// Applies one action.
    pub fn update(&mut self, action: Action) {
        self.message = None;
        if !self.has_patches() {
            if matches!(action, Action::Quit) {
                self.quit = true;
            }
            return;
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
            Action::Made => {
                self.mark_made();
                if !self.step_forward() {
                    let name = &self.project.patches[self.patch].name;
                    let (done, total) = self.patch_done(self.patch);
                    self.message = Some(if done == total {
                        format!(
                            "{name} is finished! Fasten off (i explains how); Tab for the next patch."
                        )
                    } else {
                        format!(
                            "Last stitch of {name}; {} stitches are not marked yet (. goes to the first).",
                            total - done
                        )
                    });
                }
            }
            Action::Undo => self.undo(),
            Action::NextPatch => self.patch = (self.patch + 1) % self.project.patches.len(),
            Action::PrevPatch => {
                let n = self.project.patches.len();
                self.patch = (self.patch + n - 1) % n;
            }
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
            Action::Click { column, row } | Action::RightClick { column, row } => {
                if self.window.is_some() {
                    self.window = None;
                    return;
                }
                let areas = ui::layout(self);
                if let Some((r, s)) = chart::View::new(self, areas.chart).stitch_at(column, row) {
                    self.set_cursor(r, s);
                    if matches!(action, Action::RightClick { .. }) {
                        self.window = Some(Window::HowTo { scroll: 0 });
                    }
                } else if let Some(i) = ui::tab_at(self, areas.tabs, column, row) {
                    self.patch = i;
                }
            }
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
        for _ in 0..n {
            a.update(Action::Made);
        }
        assert_eq!(a.patch_done(0), (n, n));
        assert!(
            a.message.as_deref().unwrap().contains("finished"),
            "{:?}",
            a.message
        );
        a.update(Action::Made);
        assert_eq!(a.patch_done(0), (n, n));
        a.update(Action::Resume);
        assert_eq!(
            a.message.as_deref(),
            Some("Every stitch of this patch is made.")
        );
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
            Action::Click { column: 3, row: 3 },
        ] {
            a.update(action);
        }
        assert_eq!(a.toy_done(), (0, 0));
        a.update(Action::Quit);
        assert!(a.quit);
    }
}
