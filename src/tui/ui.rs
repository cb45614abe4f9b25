//! The whole screen, drawn as a pure function of the [`App`]: patch tabs, the chart, the side
//! panel (or, on narrow screens, a strip under the chart), the status line, the key hints, and
//! any open window.

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use super::app::{App, Window};
use super::{aligned, chart, howto, keymap, panel};

/// Screens at least this wide get the side panel beside the chart.
pub const WIDE: u16 = 100;
const PANEL_WIDTH: u16 = 44;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Areas {
    pub tabs: Rect,
    /// The chart's frame, and the stitches' area inside it.
    pub chart_block: Rect,
    pub chart: Rect,
    /// The written round and a summary, under the chart (narrow screens).
    pub strip: Rect,
    pub panel: Rect,
    /// The one-stitch-ahead reminder (a colour change), above the status line.
    pub ahead: Rect,
    pub status: Rect,
    pub hints: Rect,
}

/// Where everything goes on a screen of `app.size`.
pub fn layout(app: &App) -> Areas {
    layout_at(app, Rect::new(0, 0, app.size.0, app.size.1))
}

/// Where everything goes on the screen `area`.
pub fn layout_at(app: &App, area: Rect) -> Areas {
    let ahead_lines = app.ahead().map_or(0, |t| {
        (t.chars().count() + 2)
            .div_ceil(usize::from(area.width.max(1)))
            .min(2) as u16
    });
    let status_lines = status_rows(app, area.width).len() as u16;
    let hint_lines = hint_rows(app, area.width).len() as u16;
    let [tabs, middle, ahead, status, hints] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(ahead_lines),
        Constraint::Length(status_lines),
        Constraint::Length(hint_lines),
    ])
    .areas(area);
    let mut a = Areas {
        tabs,
        ahead,
        status,
        hints,
        ..Areas::default()
    };
    if area.width >= WIDE {
        if app.panel_swapped {
            a.chart_block = middle;
        } else {
            [a.chart_block, a.panel] =
                Layout::horizontal([Constraint::Min(0), Constraint::Length(PANEL_WIDTH)])
                    .areas(middle);
        }
    } else if app.panel_swapped {
        a.panel = middle;
    } else {
        // The written round, wrapped (up to three lines), then the summary line.
        let written = if app.on_assembly {
            0
        } else {
            let text: usize = panel::current_round(app)
                .spans
                .iter()
                .map(|s| s.content.chars().count())
                .sum();
            lines_for(text, area.width).clamp(1, 3)
        };
        [a.chart_block, a.strip] =
            Layout::vertical([Constraint::Min(0), Constraint::Length(written + 1)]).areas(middle);
    }
    a.chart = Block::bordered().inner(a.chart_block);
    a
}

/// Lines a text of `chars` characters takes wrapped at `width` (a little slack for word breaks).
fn lines_for(chars: usize, width: u16) -> u16 {
    let w = usize::from(width.max(1));
    (chars + chars / 8).div_ceil(w).max(1) as u16
}

/// The tabs that fit: (tab index, x, label), scrolled so the current one shows. One tab per
/// patch, then the assembly checklist.
fn tabs(app: &App, area: Rect) -> Vec<(usize, u16, String)> {
    let mut labels: Vec<String> = app
        .project
        .patches
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (done, total) = app.patch_done(i);
            let mark = if total > 0 && done == total {
                " ✓"
            } else {
                ""
            };
            format!(" {}{mark} ", p.name)
        })
        .collect();
    if !app.assembly.is_empty() {
        let mark = if app.assembly_done.iter().all(|&d| d) {
            " ✓"
        } else {
            ""
        };
        labels.push(format!(" assembly{mark} "));
    }
    let current = app.tab();
    let widths: Vec<u16> = labels
        .iter()
        .map(|l| l.chars().count() as u16 + 1)
        .collect();
    let mut first = 0;
    while first < current && widths[first..=current].iter().sum::<u16>() > area.width {
        first += 1;
    }
    let mut x = area.x;
    let mut out = Vec::new();
    for (i, label) in labels.into_iter().enumerate().skip(first) {
        if x >= area.right() {
            break;
        }
        let w = widths[i];
        out.push((i, x, label));
        x = x.saturating_add(w);
    }
    out
}

/// The patch whose tab is at (`column`, `row`).
pub fn tab_at(app: &App, area: Rect, column: u16, row: u16) -> Option<usize> {
    if row != area.y {
        return None;
    }
    tabs(app, area)
        .into_iter()
        .find(|(_, x, l)| column >= *x && column < x + l.chars().count() as u16)
        .map(|(i, _, _)| i)
}

/// Draws the screen.
pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    render(app, area, frame.buffer_mut());
}

/// Draws the screen into `area` of `buf`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let a = layout_at(app, area);
    for (i, x, label) in tabs(app, a.tabs) {
        let style = if i == app.tab() {
            Style::new().add_modifier(Modifier::REVERSED | Modifier::BOLD)
        } else {
            Style::new().add_modifier(Modifier::DIM)
        };
        let room = a.tabs.right().saturating_sub(x) as usize;
        buf.set_stringn(x, a.tabs.y, &label, room, style);
    }
    if !a.chart_block.is_empty() && app.on_assembly {
        assembly(app, a.chart_block, buf);
    } else if !a.chart_block.is_empty() {
        let (k, n) = app.pieces.get(app.patch).copied().unwrap_or((1, 1));
        let title = match app.project.patches.get(app.patch) {
            Some(p) if n > 1 => format!(
                " {} · piece {k} of {n} · patch {}/{} ",
                p.name,
                app.patch + 1,
                app.project.patches.len()
            ),
            Some(p) => format!(
                " {} · patch {}/{} ",
                p.name,
                app.patch + 1,
                app.project.patches.len()
            ),
            None => " no patches ".to_string(),
        };
        let title = if app.aligned {
            format!("{title}· aligned (a) ")
        } else {
            title
        };
        let view = chart::View::new(app, a.chart);
        let rounds = app.rounds();
        let shown_to = (view.first_round + view.rows).min(rounds);
        let bottom = if rounds > view.rows {
            format!(
                " rounds {}–{} of {} ",
                view.first_round + 1,
                shown_to,
                rounds
            )
        } else {
            format!(" {rounds} round{} ", if rounds == 1 { "" } else { "s" })
        };
        Block::bordered()
            .title(title)
            .title_bottom(Line::from(bottom).right_aligned())
            .border_style(Style::new().add_modifier(Modifier::DIM))
            .render(a.chart_block, buf);
        if app.has_patches() && app.aligned {
            aligned::render(app, a.chart, buf);
        } else if app.has_patches() {
            chart::render(app, a.chart, buf);
        } else {
            Paragraph::new("This project has no patches to crochet: see its warnings (p).")
                .wrap(Wrap { trim: true })
                .render(a.chart, buf);
        }
    }
    let totals = panel::totals(app);
    if !a.strip.is_empty() {
        // The written round (wrapped, the cursor's instruction highlighted), then yarn and time.
        let [written, summary] =
            Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(a.strip);
        if !app.on_assembly {
            Paragraph::new(panel::current_round(app))
                .wrap(Wrap { trim: false })
                .render(written, buf);
        }
        panel::summary(app, &totals).render(summary, buf);
    }
    if let Some(text) = app.ahead() {
        Paragraph::new(Line::from(format!("▶ {text}")).bold())
            .wrap(Wrap { trim: false })
            .render(a.ahead, buf);
    }
    if let (Some(toy), Some(view)) = (&app.toy, app.toy_view) {
        // In place of the side panel; on a narrow screen, in place of the chart.
        let room = if a.panel.is_empty() {
            a.chart_block
        } else {
            a.panel
        };
        let block = Block::bordered()
            .title(" Stuffed toy · [ ] turn · { } tip · 3 close ")
            .border_style(Style::new().add_modifier(Modifier::DIM));
        let inner = block.inner(room);
        block.render(room, buf);
        let (r, _) = app.cursor();
        toy.draw(buf, inner, view, (app.patch, r), app.look.colours);
    } else if !a.panel.is_empty() {
        Paragraph::new(panel::lines(app, &totals))
            .wrap(Wrap { trim: false })
            .block(
                Block::bordered()
                    .title(" Pattern ")
                    .border_style(Style::new().add_modifier(Modifier::DIM)),
            )
            .render(a.panel, buf);
    }
    for (rows, area) in [
        (status_rows(app, a.status.width), a.status),
        (hint_rows(app, a.hints.width), a.hints),
    ] {
        for (line, y) in rows.into_iter().zip(area.top()..area.bottom()) {
            line.render(Rect::new(area.x, y, area.width, 1), buf);
        }
    }
    // Over the chart and panel, never over the tabs, status line or hints.
    let middle = Rect::new(
        area.x,
        a.tabs.bottom(),
        area.width,
        a.status.y.saturating_sub(a.tabs.bottom()),
    );
    if let Some(p) = &app.prompt {
        let mut lines: Vec<Line> = p.lines.iter().cloned().map(Line::from).collect();
        lines.push(Line::default());
        lines.push(Line::from("Enter when done · u undo the stitch").dim());
        popup(&format!(" {} ", p.title), lines, 0, middle, buf);
    }
    if let Some(w) = &app.window {
        window(app, w, middle, buf);
    }
}

/// The assembly checklist: every step with its box, the cursor's step highlighted.
fn assembly(app: &App, area: Rect, buf: &mut Buffer) {
    let done = app.assembly_done.iter().filter(|&&d| d).count();
    let block = Block::bordered()
        .title(format!(
            " assembly · {done} of {} done ",
            app.assembly.len()
        ))
        .border_style(Style::new().add_modifier(Modifier::DIM));
    let inner = block.inner(area);
    block.render(area, buf);
    let mut lines = Vec::new();
    let mut cursor_line = 0;
    for (i, step) in app.assembly.iter().enumerate() {
        let mark = if app.assembly_done[i] { "[x]" } else { "[ ]" };
        let text = format!("{mark} {}. {step}", i + 1);
        if i == app.assembly_cursor {
            cursor_line = lines.len();
            lines.push(Line::from(text).add_modifier(Modifier::REVERSED | Modifier::BOLD));
        } else if app.assembly_done[i] {
            lines.push(Line::from(text).dim());
        } else {
            lines.push(Line::from(text));
        }
    }
    // Scroll so the cursor's step shows (each step takes about its wrapped length).
    let width = inner.width.max(1);
    let heights: Vec<u16> = app
        .assembly
        .iter()
        .map(|s| lines_for(s.chars().count() + 8, width))
        .collect();
    let above: u16 = heights[..cursor_line].iter().sum();
    let own = heights.get(cursor_line).copied().unwrap_or(1);
    let scroll = (above + own).saturating_sub(inner.height);
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .scroll((scroll, 0))
        .render(inner, buf);
}

/// `ball  Round 3/8  Stitch 5 of (18)  · cream · X sc · 23% · toy 11%`: where the cursor is,
/// its stitch counted as a crocheter counts a round (stitches made, an increase two:
/// `Stitch 5–6 of (18)`), the round's final count in parentheses as the written pattern has
/// it, the stitch's yarn by name (so it reads without colour) and its kind.
pub fn status_line(app: &App) -> Line<'static> {
    if app.on_assembly {
        let done = app.assembly_done.iter().filter(|&&d| d).count();
        let here = if app.assembly_done.get(app.assembly_cursor) == Some(&true) {
            " (done)"
        } else {
            ""
        };
        return Line::from(format!(
            " assembly  Step {}/{}{here}  · {done} of {} done ",
            app.assembly_cursor + 1,
            app.assembly.len(),
            app.assembly.len()
        ))
        .reversed();
    }
    let Some(p) = app.project.patches.get(app.patch) else {
        return Line::from(" no patches").reversed();
    };
    let (r, s) = app.cursor();
    let pct = |(done, total): (usize, usize)| (done * 100).checked_div(total).unwrap_or(0);
    let (first, last) = app.count_at(r, s);
    let stitch = if first == last {
        format!("{first}")
    } else {
        format!("{first}–{last}")
    };
    let count = p.rounds.get(r).map_or(0, |round| round.count());
    let (k, n) = app.pieces.get(app.patch).copied().unwrap_or((1, 1));
    let piece = if n > 1 {
        format!(" {k} of {n}")
    } else {
        String::new()
    };
    let mut spans = vec![
        Span::raw(format!(" {}{piece} ", p.name)).bold(),
        Span::raw(format!(
            " Round {}/{}  Stitch {stitch} of ({count}) ",
            r + 1,
            p.rounds.len(),
        )),
    ];
    if let Some(st) = app.stitch() {
        let made = if app.is_made(r, s) { " (made)" } else { "" };
        spans.push(Span::raw(format!(" · {} ", app.yarn_name(st.colour))).bold());
        spans.push(Span::raw(format!(
            "· {} {}{made} ",
            app.look.symbol(st.kind),
            app.terms.name(st.kind)
        )));
    }
    spans.push(Span::raw(format!(
        "· {}% · toy {}% ",
        pct(app.patch_done(app.patch)),
        pct(app.toy_done())
    )));
    Line::from(spans).reversed()
}

/// The status line as it fits `width`: one line when it can, else broken between its parts
/// (`left arm 1 of 2  Round 4/5  Stitch 1 of (18)` · yarn and stitch · done) so that nothing is
/// cut off at 80 columns.
pub fn status_rows(app: &App, width: u16) -> Vec<Line<'static>> {
    let line = status_line(app);
    if line.width() <= usize::from(width) || line.spans.len() < 3 {
        return pack(line.spans, line.style, width);
    }
    // Where you are on the first line, what the stitch needs on the second.
    let mut spans = line.spans;
    let mut what = spans.split_off(2);
    let first = what[0].content.trim_start_matches([' ', '·']).to_string();
    what[0].content = format!(" {first}").into();
    let mut rows = pack(spans, line.style, width);
    rows.extend(pack(what, line.style, width));
    rows
}

/// Spans packed greedily into lines of `width` columns, breaking only between spans (a span
/// wider than the screen gets a line of its own, wrapped by the terminal's width at render).
fn pack(spans: Vec<Span<'static>>, style: Style, width: u16) -> Vec<Line<'static>> {
    let width = usize::from(width.max(1));
    let mut lines: Vec<Vec<Span<'static>>> = vec![Vec::new()];
    let mut used = 0;
    for span in spans {
        let w = span.width();
        if used > 0 && used + w > width {
            lines.push(Vec::new());
            used = 0;
        }
        used += w;
        lines.last_mut().expect("one line at least").push(span);
    }
    lines
        .into_iter()
        .map(|spans| Line::from(spans).style(style))
        .collect()
}

/// The key hints, or a message in their place (wrapped by words when it is longer than the
/// screen is wide: at most three lines).
fn hint_rows(app: &App, width: u16) -> Vec<Line<'static>> {
    let Some(m) = &app.message else {
        return pack(hint_line(app).spans, Style::new(), width)
            .into_iter()
            .take(1)
            .collect();
    };
    let words: Vec<Span<'static>> = format!(" {m}")
        .split_inclusive(' ')
        .map(|w| Span::raw(w.to_string()))
        .collect();
    let mut lines = pack(words, Style::new().add_modifier(Modifier::BOLD), width);
    lines.truncate(3);
    lines
}

fn hint_line(app: &App) -> Line<'static> {
    let mut spans = Vec::new();
    for (key, what) in keymap::hints(app.context()) {
        spans.push(Span::raw(format!(" {key}")).bold());
        spans.push(Span::raw(format!(" {what} ")).dim());
    }
    Line::from(spans)
}

/// A centred window over the chart.
fn window(app: &App, w: &Window, area: Rect, buf: &mut Buffer) {
    let (title, lines, scroll): (String, Vec<Line>, u16) = match w {
        Window::Keys { scroll } => (
            " Keys ".into(),
            keymap::help_lines()
                .into_iter()
                .map(|(k, h)| {
                    Line::from(vec![Span::raw(format!("{k:>18}  ")).bold(), Span::raw(h)])
                })
                .collect(),
            *scroll,
        ),
        Window::HowTo { scroll } => {
            let (r, s) = app.cursor();
            let mut lines = vec![Line::from(format!("Round {}, stitch {}", r + 1, s + 1)).dim()];
            for topic in howto::topics(&app.project, app.patch, r, s) {
                let (t, body) = howto::explain(topic, app.terms, &app.project);
                lines.push(Line::default());
                lines.push(Line::from(t).bold());
                lines.extend(body.into_iter().map(Line::from));
            }
            lines.push(Line::default());
            lines.push(
                Line::from(format!(
                    "{} terms (t switches) · ↑↓ scroll · Esc close",
                    match app.terms {
                        super::Terms::Us => "US",
                        super::Terms::Uk => "UK",
                    }
                ))
                .dim(),
            );
            (" How to ".into(), lines, *scroll)
        }
        Window::Notice { lines, scroll } => (
            " Your progress ".into(),
            lines
                .iter()
                .cloned()
                .map(Line::from)
                .chain([Line::default(), Line::from("Esc or Enter to go on").dim()])
                .collect(),
            *scroll,
        ),
    };
    popup(&title, lines, scroll, area, buf);
}

/// A centred, bordered box of `lines` over `area`.
fn popup(title: &str, lines: Vec<Line>, scroll: u16, area: Rect, buf: &mut Buffer) {
    let width = area.width.saturating_sub(4).min(84);
    let text: u16 = lines
        .iter()
        .map(|l| lines_for(l.width(), width.saturating_sub(2)))
        .sum();
    let height = (text + 2).min(area.height);
    let rect = Rect::new(
        area.x + (area.width - width) / 2,
        area.y + (area.height - height) / 2,
        width,
        height,
    );
    Clear.render(rect, buf);
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .scroll((scroll, 0))
        .block(Block::bordered().title(title.to_string()))
        .render(rect, buf);
}
