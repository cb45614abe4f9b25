//! The horizontal diagram (the paper's Fig. 3, right): one line per round, round 1 at the
//! bottom; each stitch its symbol in its yarn colour; round numbers on the left and each
//! round's stitch count on the right. Made stitches are filled in their yarn colour, so the
//! fabric grows on screen as it grows on the hook.
//!
//! [`View`] is the geometry (which rounds and stitches show where); both drawing and mouse
//! clicks use it, so a click lands on the stitch drawn under it.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};

use super::App;
use super::style::{Colours, contrast};

/// Which part of the patch is shown where. Scrolling goes by pages (three quarters of the
/// view), so the chart stays still while the cursor moves and jumps calmly when it must.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct View {
    /// The whole chart area.
    pub area: Rect,
    /// Cells per stitch.
    pub cell: u16,
    /// Width of the round-number column (digits, then a space).
    pub label: u16,
    /// Width of the count column on the right.
    pub count: u16,
    /// The round on the bottom line, and how many rounds fit.
    pub first_round: usize,
    pub rows: usize,
    /// The stitch in the first column, and how many stitches fit across.
    pub first_stitch: usize,
    pub cols: usize,
}

/// The first item of the page holding `cursor`, pages of `step` items over `len`, `fit` visible.
pub(crate) fn page(cursor: usize, len: usize, fit: usize) -> usize {
    if len <= fit || fit == 0 {
        return 0;
    }
    let step = (fit * 3 / 4).max(1);
    ((cursor / step) * step).min(len - fit)
}

impl View {
    pub fn new(app: &App, area: Rect) -> View {
        let pattern = app.project.patches.get(app.patch);
        let rounds = pattern.map_or(0, |p| p.rounds.len());
        let widest = pattern.map_or(0, |p| {
            p.rounds.iter().map(|r| r.stitches.len()).max().unwrap_or(0)
        });
        let biggest = pattern.map_or(0, |p| p.rounds.iter().map(|r| r.count()).max().unwrap_or(0));
        let label = digits(rounds) + 2; // "12 ▸"
        let count = digits(biggest as usize) + 4; // " 24 ✓"
        let cell = u16::from(app.zoom.clamp(1, 3));
        // One column each side for the "more this way" arrows.
        let inner = area.width.saturating_sub(label + count + 2);
        let cols = (inner / cell) as usize;
        let rows = area.height as usize;
        let (r, s) = app.cursor();
        View {
            area,
            cell,
            label,
            count,
            first_round: page(r, rounds, rows),
            rows,
            first_stitch: page(s, widest, cols),
            cols,
        }
    }

    /// Screen line of round `r`, if shown.
    pub fn line_of(&self, r: usize) -> Option<u16> {
        if r < self.first_round || r >= self.first_round + self.rows {
            return None;
        }
        Some(self.area.bottom() - 1 - (r - self.first_round) as u16)
    }

    /// First column of the stitch area.
    fn x0(&self) -> u16 {
        self.area.x + self.label + 1
    }

    /// The (round, stitch) drawn at screen cell (`column`, `row`), if any.
    pub fn stitch_at(&self, column: u16, row: u16) -> Option<(usize, usize)> {
        if !self.area.contains((column, row).into()) || column < self.x0() {
            return None;
        }
        let r = self.first_round + (self.area.bottom() - 1 - row) as usize;
        let s = self.first_stitch + ((column - self.x0()) / self.cell) as usize;
        if s >= self.first_stitch + self.cols {
            return None;
        }
        Some((r, s))
    }
}

pub(crate) fn digits(n: usize) -> u16 {
    n.max(1).ilog10() as u16 + 1
}

/// Draws the chart of the current patch into `area` of `buf`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(pattern) = app.project.patches.get(app.patch) else {
        return;
    };
    let view = View::new(app, area);
    if view.cols == 0 || view.rows == 0 {
        return;
    }
    let (cr, cs) = app.cursor();
    let colours = app.look.colours;
    let dim = Style::new().add_modifier(Modifier::DIM);
    let last = (view.first_round + view.rows).min(pattern.rounds.len());
    for r in view.first_round..last {
        let Some(y) = view.line_of(r) else { continue };
        let round = &pattern.rounds[r];
        let here = r == cr;
        // Round number, the current one marked.
        let label = format!(
            "{:>w$}{}",
            r + 1,
            if here { " ▸" } else { "  " },
            w = (view.label - 2) as usize
        );
        let label_style = if here {
            Style::new().add_modifier(Modifier::BOLD)
        } else {
            dim
        };
        buf.set_stringn(area.x, y, &label, view.label as usize, label_style);
        let x0 = view.x0();
        if view.first_stitch > 0 && !round.stitches.is_empty() {
            buf.set_string(x0 - 1, y, "‹", dim);
        }
        let end = round.stitches.len().min(view.first_stitch + view.cols);
        let start = view.first_stitch.min(end);
        for s in start..end {
            let stitch = &round.stitches[s];
            let rgb = app
                .project
                .palette
                .get(stitch.colour as usize)
                .map_or([200, 200, 200], |y| y.rgb);
            let made = app.is_made(r, s);
            let cursor = here && s == cs;
            let style = stitch_style(colours, rgb, made, cursor);
            let x = x0 + (s - view.first_stitch) as u16 * view.cell;
            let sym = app.look.symbol(stitch.kind);
            let cells: [char; 3] = match (view.cell, cursor) {
                (3, true) => ['[', sym, ']'],
                (3, false) => [' ', sym, ' '],
                (2, true) => [sym, '◂', ' '],
                _ => [sym, ' ', ' '],
            };
            for (i, ch) in cells.iter().take(view.cell as usize).enumerate() {
                if let Some(c) = buf.cell_mut((x + i as u16, y)) {
                    c.set_char(*ch).set_style(style);
                }
            }
        }
        let after = x0 + view.cols as u16 * view.cell;
        if round.stitches.len() > view.first_stitch + view.cols {
            buf.set_string(after, y, "›", dim);
        }
        // The round's count (what the written pattern puts in parentheses), ✓ once made.
        let done =
            (0..round.stitches.len()).all(|s| app.is_made(r, s)) && !round.stitches.is_empty();
        let count = format!(
            " {:>w$}{}",
            round.count(),
            if done { " ✓" } else { "  " },
            w = (view.count - 3) as usize
        );
        let count_x = area.right().saturating_sub(view.count);
        buf.set_stringn(
            count_x,
            y,
            &count,
            view.count as usize,
            if here {
                Style::new().add_modifier(Modifier::BOLD)
            } else {
                dim
            },
        );
    }
}

/// Unmade stitches: the symbol in the yarn's colour. Made: filled with the yarn's colour. The
/// cursor: reversed, bold, so it shows on any background and without colour.
pub(crate) fn stitch_style(colours: Colours, rgb: [u8; 3], made: bool, cursor: bool) -> Style {
    let yarn = colours.yarn(rgb);
    if cursor {
        return match yarn {
            Some(_) => Style::new()
                .fg(Color::Black)
                .bg(Color::White)
                .add_modifier(Modifier::BOLD),
            None => Style::new().add_modifier(Modifier::REVERSED | Modifier::BOLD),
        };
    }
    match (yarn, made) {
        (Some(c), false) => Style::new().fg(c),
        (Some(c), true) => Style::new().fg(contrast(rgb)).bg(c),
        (None, false) => Style::new().add_modifier(Modifier::BOLD),
        (None, true) => Style::new().add_modifier(Modifier::DIM),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;
    use crate::tui::keymap::Action;
    use crate::tui::progress::Progress;
    use crate::tui::style::Look;

    fn app(project: crate::project::Project) -> App {
        let progress = Progress::new(&project);
        App::new(
            project,
            &progress,
            "t".into(),
            Look {
                colours: Colours::None,
                ascii: false,
            },
        )
    }

    #[test]
    fn paging() {
        assert_eq!(page(5, 10, 20), 0);
        assert_eq!(page(5, 100, 20), 0);
        assert_eq!(page(15, 100, 20), 15);
        assert_eq!(page(99, 100, 20), 80);
    }

    #[test]
    fn click_maps_back_to_the_drawn_stitch() {
        let mut a = app(samples::large_project(3000));
        let area = Rect::new(0, 1, 70, 20);
        for _ in 0..400 {
            a.update(Action::Made);
        }
        let view = View::new(&a, area);
        let (r, s) = a.cursor();
        let y = view.line_of(r).unwrap();
        let x = view.x0() + (s - view.first_stitch) as u16 * view.cell;
        assert_eq!(view.stitch_at(x, y), Some((r, s)));
        assert_eq!(
            view.stitch_at(x + 1, y),
            Some((r, s)),
            "both cells of a zoom-2 stitch"
        );
        assert_eq!(
            view.stitch_at(0, y),
            None,
            "the round number is not a stitch"
        );
    }

    #[test]
    fn round_one_is_at_the_bottom() {
        let a = app(samples::ball_project());
        let area = Rect::new(0, 0, 60, 20);
        let view = View::new(&a, area);
        assert_eq!(view.line_of(0), Some(19));
        assert_eq!(view.line_of(7), Some(12));
        let mut buf = Buffer::empty(area);
        render(&a, area, &mut buf);
        let line = |y: u16| {
            (0..60)
                .map(|x| buf[(x, y)].symbol().to_string())
                .collect::<String>()
        };
        assert!(line(19).starts_with("1 ▸ X◂X X X X X "), "{:?}", line(19));
        assert!(line(19).trim_end().ends_with("6"), "{:?}", line(19));
        assert!(line(18).contains("V V V V"), "{:?}", line(18));
        assert!(line(12).contains("Λ Λ Λ Λ Λ Λ"), "{:?}", line(12));
    }
}
