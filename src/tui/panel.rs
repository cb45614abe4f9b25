//! The side panel: the current round written out, yarn (per colour, total, and what remains
//! from the cursor on), the time estimate, and the project's warnings.

use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::{Line, Span};

use super::App;
use crate::pattern::round_instructions;

/// Yarn and time, for the whole toy and for what is left from the cursor on.
#[derive(Clone, Debug, PartialEq)]
pub struct Totals {
    /// Per palette colour: metres in all, metres left.
    pub colours: Vec<(f64, f64)>,
    pub metres: f64,
    pub metres_left: f64,
    pub minutes: f64,
    pub minutes_left: f64,
}

/// Yarn and time. A stitch's yarn and time go by what it makes (an increase is two stitches'
/// worth); "left" counts the stitches not marked made.
pub fn totals(app: &App) -> Totals {
    let settings = &app.project.settings;
    let yarn = &settings.yarn;
    // DESIGN.md §1: about 12.4 cm of yarn per cm² of fabric.
    let cm_per_stitch = yarn
        .cm_per_stitch
        .unwrap_or(12.4 * settings.stitch_width_mm / 10.0 * settings.row_height_mm / 10.0);
    let mut colours = vec![(0.0, 0.0); app.project.palette.len()];
    let mut work = (0.0, 0.0);
    for (p, pattern) in app.project.patches.iter().enumerate() {
        let mut i = 0;
        let mut last_colour = None;
        for round in &pattern.rounds {
            for st in &round.stitches {
                let made = app.made[p].get(i).copied().unwrap_or(false);
                let c = st.colour as usize;
                if c >= colours.len() {
                    colours.resize(c + 1, (0.0, 0.0));
                }
                let mut cm = f64::from(st.makes) * cm_per_stitch;
                // A tail at every new yarn (the patch start and each colour change).
                if last_colour != Some(c) {
                    cm += yarn.tail_cm;
                    last_colour = Some(c);
                }
                colours[c].0 += cm / 100.0;
                work.0 += f64::from(st.makes);
                if !made {
                    colours[c].1 += cm / 100.0;
                    work.1 += f64::from(st.makes);
                }
                i += 1;
            }
        }
    }
    let pace = yarn.stitches_per_minute.max(0.1);
    Totals {
        metres: colours.iter().map(|c| c.0).sum(),
        metres_left: colours.iter().map(|c| c.1).sum(),
        colours,
        minutes: work.0 / pace,
        minutes_left: work.1 / pace,
    }
}

/// "2 h 05 min", "40 min".
pub fn duration(minutes: f64) -> String {
    let m = minutes.round() as u64;
    if m >= 60 {
        format!("{} h {:02} min", m / 60, m % 60)
    } else {
        format!("{m} min")
    }
}

/// The current round and the next, written out: `Rnd 3: [sc, inc] x6 (18)`.
pub fn written_lines(app: &App) -> Vec<Line<'static>> {
    let Some(pattern) = app.project.patches.get(app.patch) else {
        return Vec::new();
    };
    let (r, _) = app.cursor();
    let mut lines = Vec::new();
    if let Some(round) = pattern.rounds.get(r) {
        lines.push(Line::from(vec![
            Span::styled(
                format!("Rnd {}: ", r + 1),
                Style::new().add_modifier(Modifier::BOLD),
            ),
            Span::raw(round_instructions(round, app.terms)),
        ]));
    }
    if let Some(next) = pattern.rounds.get(r + 1) {
        lines.push(
            Line::from(format!(
                "next  Rnd {}: {}",
                r + 2,
                round_instructions(next, app.terms)
            ))
            .dim(),
        );
    }
    lines
}

/// The whole panel's text.
pub fn lines(app: &App, totals: &Totals) -> Vec<Line<'static>> {
    let heading = |s: &str| Line::from(s.to_string()).bold().underlined();
    let mut out = vec![heading("This round")];
    out.extend(written_lines(app));
    out.push(Line::default());
    out.push(heading("Yarn            in all     left"));
    for (i, y) in app.project.palette.iter().enumerate() {
        let (all, left) = totals.colours.get(i).copied().unwrap_or((0.0, 0.0));
        if all == 0.0 {
            continue;
        }
        let swatch = match app.look.colours.yarn(y.rgb) {
            Some(c) => Span::styled("██ ", Style::new().fg(c)),
            None => Span::raw("   "),
        };
        out.push(Line::from(vec![
            swatch,
            Span::raw(format!(
                "{:<11}{:>6.1} m {:>6.1} m",
                truncate(&y.name, 11),
                all,
                left
            )),
        ]));
    }
    out.push(Line::from(format!(
        "   {:<11}{:>6.1} m {:>6.1} m",
        "total", totals.metres, totals.metres_left
    )));
    out.push(Line::default());
    out.push(heading("Time"));
    out.push(Line::from(format!(
        "about {} in all, {} left",
        duration(totals.minutes),
        duration(totals.minutes_left)
    )));
    out.push(
        Line::from(format!(
            "at {} stitches a minute",
            app.project.settings.yarn.stitches_per_minute
        ))
        .dim(),
    );
    if !app.project.warnings.is_empty() {
        out.push(Line::default());
        out.push(heading("Warnings"));
        for w in &app.project.warnings {
            out.push(Line::from(format!("• {w}")));
        }
    }
    out
}

/// One line for narrow screens, under the written round.
pub fn summary(app: &App, totals: &Totals) -> Line<'static> {
    let warnings = match app.project.warnings.len() {
        0 => String::new(),
        1 => " · 1 warning".into(),
        n => format!(" · {n} warnings"),
    };
    Line::from(format!(
        "yarn left {:.1} of {:.1} m · about {} left{warnings} · p: more",
        totals.metres_left,
        totals.metres,
        duration(totals.minutes_left)
    ))
    .dim()
}

fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::keymap::Action;
    use crate::tui::progress::Progress;
    use crate::tui::sample;
    use crate::tui::style::{Colours, Look};

    #[test]
    fn yarn_left_shrinks_as_stitches_are_made() {
        let project = sample::ball_project();
        let progress = Progress::new(&project);
        let mut app = App::new(
            project,
            &progress,
            "t".into(),
            Look {
                colours: Colours::None,
                ascii: false,
            },
        );
        let before = totals(&app);
        assert_eq!(before.metres, before.metres_left);
        // 5 mm stitches: 3.1 cm each; the ball makes 120 stitches, the arm 66.
        let stitches: f64 = 120.0 + 66.0;
        let tails = 0.15 * 5.0; // ball: 3 yarn starts; arm: 2
        assert!(
            (before.metres - (stitches * 0.031 + tails)).abs() < 1e-9,
            "{}",
            before.metres
        );
        assert!((before.minutes - stitches / 20.0).abs() < 1e-9);
        for _ in 0..6 {
            app.update(Action::Made);
        }
        let after = totals(&app);
        assert!((before.metres_left - after.metres_left - (6.0 * 0.031 + 0.15)).abs() < 1e-9);
        assert!((before.minutes_left - after.minutes_left - 6.0 / 20.0).abs() < 1e-9);
    }

    #[test]
    fn durations() {
        assert_eq!(duration(40.2), "40 min");
        assert_eq!(duration(125.0), "2 h 05 min");
    }
}
