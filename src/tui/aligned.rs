//! The aligned chart (the paper's horizontal diagram, as Japanese charts draw it): round 1 at
//! the bottom and each stitch drawn above the stitch or stitches it is worked into. A stitch's
//! place is where its base lies along the round below (as a fraction of that round), so an
//! sc stands straight over its stitch, a V's two loops carry two stitches fanned out above
//! it, and a Λ sits between the two stitches it gathers: a round's shaping reads from the
//! picture. The widest round fills `zoom` cells per stitch; rounds wider than the screen
//! scroll sideways with the cursor.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};

use super::App;
use super::chart::{digits, page, stitch_style};
use crate::pattern::PatchPattern;

/// Where each stitch of a patch goes across the aligned chart, as a fraction of a round
/// (0 to 1): per round, per stitch.
pub fn places(pattern: &PatchPattern) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(pattern.rounds.len());
    let mut below = f64::from(pattern.start.base());
    for round in &pattern.rounds {
        let n = round.stitches.len().max(1) as f64;
        let mut at = 0u32;
        let row = round
            .stitches
            .iter()
            .enumerate()
            .map(|(s, st)| {
                let f = if st.into == 0 || below <= 0.0 {
                    (s as f64 + 0.5) / n
                } else {
                    (f64::from(at) + f64::from(st.into) / 2.0) / below
                };
                at += st.into;
                f.clamp(0.0, 1.0)
            })
            .collect();
        out.push(row);
        below = f64::from(round.count());
    }
    out
}

/// Which part of the aligned chart shows where.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    pub area: Rect,
    pub cell: u16,
    /// Round-number column and count column widths.
    pub label: u16,
    pub count: u16,
    /// Columns of the whole chart: the widest round times the cell.
    pub width: usize,
    /// The first chart column shown and how many fit.
    pub first_col: usize,
    pub cols: usize,
    pub first_round: usize,
    pub rows: usize,
    /// Per round, per stitch: its chart column.
    pub columns: Vec<Vec<usize>>,
}

impl View {
    pub fn new(app: &App, area: Rect) -> View {
        let pattern = app.project.patches.get(app.patch);
        let rounds = pattern.map_or(0, |p| p.rounds.len());
        let widest = pattern.map_or(0, |p| {
            p.rounds
                .iter()
                .map(|r| r.stitches.len().max(r.count() as usize))
                .max()
                .unwrap_or(0)
        });
        let biggest = pattern.map_or(0, |p| p.rounds.iter().map(|r| r.count()).max().unwrap_or(0));
        let label = digits(rounds) + 2;
        let count = digits(biggest as usize) + 4;
        let cell = u16::from(app.zoom.clamp(1, 3));
        let width = widest * cell as usize;
        let cols = area.width.saturating_sub(label + count + 2) as usize;
        let columns: Vec<Vec<usize>> = pattern.map_or_else(Vec::new, |p| {
            places(p)
                .into_iter()
                .map(|row| {
                    row.into_iter()
                        .map(|f| ((f * width as f64) as usize).min(width.saturating_sub(1)))
                        .collect()
                })
                .collect()
        });
        let (r, s) = app.cursor();
        let cursor_col = columns
            .get(r)
            .and_then(|row| row.get(s))
            .copied()
            .unwrap_or(0);
        let rows = area.height as usize;
        View {
            area,
            cell,
            label,
            count,
            width,
            first_col: page(cursor_col, width + cell as usize, cols),
            cols,
            first_round: page(r, rounds, rows),
            rows,
            columns,
        }
    }

    fn x0(&self) -> u16 {
        self.area.x + self.label + 1
    }

    /// Screen line of round `r`, if shown.
    pub fn line_of(&self, r: usize) -> Option<u16> {
        if r < self.first_round || r >= self.first_round + self.rows {
            return None;
        }
        Some(self.area.bottom() - 1 - (r - self.first_round) as u16)
    }

    /// Screen column of a chart column, if shown.
    fn x_of(&self, col: usize) -> Option<u16> {
        (col >= self.first_col && col + self.cell as usize <= self.first_col + self.cols)
            .then(|| self.x0() + (col - self.first_col) as u16)
    }

    /// The (round, stitch) drawn at (`column`, `row`): the stitch of that round nearest the
    /// click, within a cell.
    pub fn stitch_at(&self, app: &App, column: u16, row: u16) -> Option<(usize, usize)> {
        if !self.area.contains((column, row).into()) || column < self.x0() {
            return None;
        }
        let r = self.first_round + (self.area.bottom() - 1 - row) as usize;
        if r >= app.rounds() {
            return None;
        }
        let col = self.first_col + (column - self.x0()) as usize;
        let (s, d) = self.columns[r]
            .iter()
            .enumerate()
            .map(|(s, &c)| (s, col.abs_diff(c)))
            .min_by_key(|&(_, d)| d)?;
        (d < self.cell as usize + 1).then_some((r, s))
    }
}

/// Draws the aligned chart of the current patch into `area` of `buf`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(pattern) = app.project.patches.get(app.patch) else {
        return;
    };
    let view = View::new(app, area);
    if view.cols == 0 || view.rows == 0 {
        return;
    }
    let (cr, cs) = app.cursor();
    let dim = Style::new().add_modifier(Modifier::DIM);
    let last = (view.first_round + view.rows).min(pattern.rounds.len());
    for r in view.first_round..last {
        let Some(y) = view.line_of(r) else { continue };
        let round = &pattern.rounds[r];
        let here = r == cr;
        let label = format!(
            "{:>w$}{}",
            r + 1,
            if here { " ▸" } else { "  " },
            w = (view.label - 2) as usize
        );
        let bold = Style::new().add_modifier(Modifier::BOLD);
        buf.set_stringn(
            area.x,
            y,
            &label,
            view.label as usize,
            if here { bold } else { dim },
        );
        let cols = &view.columns[r];
        if cols.first().is_some_and(|&c| c < view.first_col) {
            buf.set_string(view.x0() - 1, y, "‹", dim);
        }
        if cols
            .last()
            .is_some_and(|&c| c + view.cell as usize > view.first_col + view.cols)
        {
            buf.set_string(view.x0() + view.cols as u16, y, "›", dim);
        }
        for (s, stitch) in round.stitches.iter().enumerate() {
            let Some(x) = view.x_of(cols[s]) else {
                continue;
            };
            let rgb = app
                .project
                .palette
                .get(stitch.colour as usize)
                .map_or([200, 200, 200], |y| y.rgb);
            let cursor = here && s == cs;
            let style = stitch_style(app.look.colours, rgb, app.is_made(r, s), cursor);
            let sym = app.look.symbol(stitch.kind);
            if let Some(c) = buf.cell_mut((x, y)) {
                c.set_char(sym).set_style(style);
            }
            if cursor
                && view.cell > 1
                && let Some(c) = buf.cell_mut((x + 1, y))
            {
                c.set_char('◂').set_style(style);
            }
        }
        let done =
            !round.stitches.is_empty() && (0..round.stitches.len()).all(|s| app.is_made(r, s));
        let count = format!(
            " {:>w$}{}",
            round.count(),
            if done { " ✓" } else { "  " },
            w = (view.count - 3) as usize
        );
        buf.set_stringn(
            area.right().saturating_sub(view.count),
            y,
            &count,
            view.count as usize,
            if here { bold } else { dim },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;
    use crate::pattern::Start;

    #[test]
    fn stitches_sit_over_what_they_are_worked_into() {
        // 6 in a ring, inc x6, [sc, inc] x6, then [sc, dec] x4 (18 → 12).
        let p = samples::patch("t", Start::MagicRing, &[6, 12, 18, 12], &|_, _| 0);
        let f = places(&p);
        // Round 2's incs sit over round 1's stitches, one each.
        for (two, one) in f[1].iter().zip(&f[0]) {
            assert!((two - one).abs() < 1e-9);
        }
        // Round 3 is worked into round 2's 12 loops: the k-th stitch over loop k.
        assert!((f[2][0] - 0.5 / 12.0).abs() < 1e-9);
        // A decrease sits between the two loops it gathers: on the boundary between them.
        let round = &p.rounds[3];
        let mut at = 0;
        for (s, st) in round.stitches.iter().enumerate() {
            if st.into == 2 {
                assert!((f[3][s] - f64::from(at + 1) / 18.0).abs() < 1e-9);
            }
            at += st.into;
        }
        // Every round's places go left to right.
        for row in &f {
            assert!(row.windows(2).all(|w| w[0] < w[1]), "{row:?}");
        }
    }
}
