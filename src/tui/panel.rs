//! The side panel: the current round written out, yarn (per colour, total, and what remains
//! from the cursor on), the time estimate, and the project's warnings.

use crate::format::duration;
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::{Line, Span};

use super::App;
use crate::pattern::PatchPattern;
use crate::pattern::written::{colour_name, join};

/// Yarn and time, for the whole toy and for what is left.
#[derive(Clone, Debug, PartialEq)]
pub struct Totals {
    /// Per palette colour: metres in all, metres left.
    pub colours: Vec<(f64, f64)>,
    pub metres: f64,
    pub metres_left: f64,
    pub minutes: f64,
    pub minutes_left: f64,
}

/// Yarn and time: the totals are [`crate::yarn::estimate`]'s (kept in the app); "left" is each
/// patch's share of them in the stitches not yet marked made, weighted as the estimate weighs
/// them ([`crate::yarn::stitch_units`]: an increase is two stitches' worth).
pub fn totals(app: &App) -> Totals {
    let est = &app.yarn;
    let n = est.colours.len();
    let mut left = vec![0.0; n];
    let mut minutes_left = 0.0;
    for (p, pattern) in app.project.patches.iter().enumerate() {
        let Some(py) = est.patches.get(p) else {
            continue;
        };
        let mut all = vec![0.0; n];
        let mut open = vec![0.0; n];
        for (i, st) in pattern.rounds.iter().flat_map(|r| &r.stitches).enumerate() {
            let c = (st.colour as usize).min(n.saturating_sub(1));
            let u = crate::yarn::stitch_units(st.kind);
            all[c] += u;
            if !app.made[p].get(i).copied().unwrap_or(false) {
                open[c] += u;
            }
        }
        let share = |o: f64, a: f64| if a > 0.0 { o / a } else { 0.0 };
        for c in 0..n {
            // Scaled to the colour's length rounded up to the metre, so "left" starts at it.
            let rounding = share(est.colours[c].length_m, est.colours[c].exact_m);
            left[c] +=
                py.length_m.get(c).copied().unwrap_or(0.0) * share(open[c], all[c]) * rounding;
        }
        minutes_left += py.minutes * share(open.iter().sum(), all.iter().sum());
    }
    // Fastening off, stuffing and sewing come after the stitches.
    minutes_left += est.time.finishing;
    Totals {
        colours: est
            .colours
            .iter()
            .map(|c| c.length_m)
            .zip(left.iter().copied())
            .collect(),
        metres: est.totals.yarn_m,
        metres_left: left.iter().sum(),
        minutes: est.totals.minutes,
        minutes_left,
    }
}

/// The current round and the next, written out: `Rnd 3: [sc, inc] x6 (18)`, the instruction
/// the cursor is in highlighted and, in a repeat, which repeat it is ("repeat 3 of 6").
pub fn written_lines(app: &App) -> Vec<Line<'static>> {
    let Some(pattern) = app.project.patches.get(app.patch) else {
        return Vec::new();
    };
    let (r, _) = app.cursor();
    let mut lines = Vec::new();
    if pattern.rounds.get(r).is_some() {
        lines.push(current_round(app));
    }
    if pattern.rounds.get(r + 1).is_some() {
        lines.push(
            Line::from(format!(
                "next  Rnd {}: {}",
                r + 2,
                written(app, pattern, r + 1)
            ))
            .dim(),
        );
    }
    lines
}

/// The cursor's round, its parts as spans, the one holding the cursor highlighted.
pub fn current_round(app: &App) -> Line<'static> {
    let Some(pattern) = app.project.patches.get(app.patch) else {
        return Line::default();
    };
    let (r, s) = app.cursor();
    let Some(round) = pattern.rounds.get(r) else {
        return Line::default();
    };
    let names: Vec<String> = app.project.palette.iter().map(|y| y.name.clone()).collect();
    let before = app.colour_before(r);
    let mut spans = vec![Span::styled(
        format!("Rnd {}: ", r + 1),
        Style::new().add_modifier(Modifier::BOLD),
    )];
    if let (None, Some(first)) = (before, round.stitches.first())
        && names.len() > 1
    {
        spans.push(Span::raw(format!(
            "with {}: ",
            colour_name(&names, first.colour)
        )));
    }
    let parts = app.round_parts(r);
    let mut repeat = None;
    for (i, part) in parts.iter().enumerate() {
        if i > 0 {
            spans.push(Span::raw(", "));
        }
        if part.stitches.contains(&s) {
            spans.push(Span::styled(
                part.text.clone(),
                Style::new().add_modifier(Modifier::REVERSED | Modifier::BOLD),
            ));
            if let Some((unit, times)) = part.repeat {
                repeat = Some(((s - part.stitches.start) / unit.max(1) + 1, times));
            }
        } else {
            spans.push(Span::raw(part.text.clone()));
        }
    }
    spans.push(Span::raw(format!(" ({})", round.count())));
    if let Some((k, n)) = repeat {
        spans.push(Span::styled(
            format!("  repeat {k} of {n}"),
            Style::new().add_modifier(Modifier::BOLD),
        ));
    }
    Line::from(spans)
}

/// Round `r` written out with its colour changes (`change to beige`); round 1 names its yarn.
fn written(app: &App, pattern: &PatchPattern, r: usize) -> String {
    let names: Vec<String> = app.project.palette.iter().map(|y| y.name.clone()).collect();
    let round = &pattern.rounds[r];
    let before = app.colour_before(r);
    // What round_instructions_coloured writes, from the parts the app keeps.
    let text = format!("{} ({})", join(&app.round_parts(r)), round.count());
    match (before, round.stitches.first()) {
        (None, Some(first)) if names.len() > 1 => {
            format!("with {}: {text}", colour_name(&names, first.colour))
        }
        _ => text,
    }
}

/// Time: this session, this piece, the crocheter's pace and what is left at it.
fn time_lines(app: &App, totals: &Totals) -> Vec<Line<'static>> {
    let mut out = vec![Line::from(format!(
        "about {} in all, {} left",
        duration(totals.minutes),
        duration(totals.minutes_left)
    ))];
    let piece = app
        .project
        .patches
        .get(app.patch)
        .map(|p| crate::export::written::display_name(&p.name).to_lowercase())
        .unwrap_or_default();
    let on_piece = app.worked.get(app.patch).map_or(0.0, |w| w.0);
    out.push(Line::from(format!(
        "this session {} · {piece} {}",
        duration(app.session_s / 60.0),
        duration(on_piece / 60.0)
    )));
    match app.pace() {
        Some(pace) => out.push(Line::from(format!(
            "your pace {pace:.0} st/min: {} left",
            duration(totals.minutes_left * app.project.settings.yarn.stitches_per_minute / pace)
        ))),
        None => out.push(
            Line::from(format!(
                "at {} stitches a minute (yours after {} stitches)",
                app.project.settings.yarn.stitches_per_minute,
                super::app::PACE_AFTER
            ))
            .dim(),
        ),
    }
    out
}

/// The whole panel's text.
pub fn lines(app: &App, totals: &Totals) -> Vec<Line<'static>> {
    let heading = |s: &str| Line::from(s.to_string()).bold().underlined();
    let mut out = Vec::new();
    if app.on_assembly {
        // The checklist is beside it: how far the toy is, not a piece's round.
        let done = app.assembly_done.iter().filter(|&&d| d).count();
        let (made, all) = app.toy_done();
        out.push(heading("Assembly"));
        out.push(Line::from(format!(
            "{done} of {} steps done",
            app.assembly.len()
        )));
        out.push(Line::from(format!("{made} of {all} stitches made")).dim());
    } else {
        out.push(heading("This round"));
        out.extend(written_lines(app));
    }
    out.push(Line::default());
    out.push(heading("Yarn            in all     left"));
    for (i, y) in app.yarn.colours.iter().enumerate() {
        let (all, left) = totals.colours.get(i).copied().unwrap_or((0.0, 0.0));
        if y.stitches == 0 {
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
    let skeins = app.yarn.totals.skeins;
    out.push(
        Line::from(format!(
            "   {skeins} skein{} of {} m",
            if skeins == 1 { "" } else { "s" },
            app.project.settings.yarn.skein_m
        ))
        .dim(),
    );
    out.push(Line::default());
    out.push(heading("Time"));
    out.extend(time_lines(app, totals));
    if !app.project.crocheter_warnings().is_empty() {
        out.push(Line::default());
        out.push(heading("Warnings"));
        for w in app.project.crocheter_warnings() {
            out.push(Line::from(format!("• {w}")));
        }
    }
    out
}

/// One line for narrow screens, under the written round.
pub fn summary(app: &App, totals: &Totals) -> Line<'static> {
    let warnings = match app.project.crocheter_warnings().len() {
        0 => String::new(),
        1 => " · 1 warning".into(),
        n => format!(" · {n} warnings"),
    };
    let left = match app.pace() {
        Some(pace) => format!(
            "{} left at your pace",
            duration(totals.minutes_left * app.project.settings.yarn.stitches_per_minute / pace)
        ),
        None => format!("about {} left", duration(totals.minutes_left)),
    };
    Line::from(format!(
        "yarn left {:.1} of {:.1} m · {left}{warnings} · p: more",
        totals.metres_left, totals.metres,
    ))
    .dim()
}

fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;
    use crate::tui::keymap::Action;
    use crate::tui::progress::Progress;
    use crate::tui::style::{Colours, Look};

    #[test]
    fn yarn_left_shrinks_as_stitches_are_made() {
        let project = samples::ball_project();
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
        assert_eq!(before.metres, app.yarn.totals.yarn_m);
        assert!((before.metres - before.metres_left).abs() < 1e-9);
        assert!((before.minutes - before.minutes_left).abs() < 1e-9);
        // Round 1 of the ball: 6 sc in cream, a share of the cream the ball uses.
        for _ in 0..6 {
            app.update(Action::Made);
        }
        let after = totals(&app);
        let ball = &app.yarn.patches[0];
        // The ball's cream stitches: rounds 1, 2 and 5 to 8 (6 + 6 + 24 + 18 + 12 + 6 sc-units
        // of 120 minus rounds 3 and 4's 42 rose units).
        let cream_units = 120.0 - 42.0;
        let cream = &app.yarn.colours[0];
        let expect = ball.length_m[0] * 6.0 / cream_units * cream.length_m / cream.exact_m;
        assert!((before.colours[0].1 - after.colours[0].1 - expect).abs() < 1e-9);
        assert_eq!(before.colours[1], after.colours[1], "no rose made yet");
        assert!(
            (before.minutes_left - after.minutes_left - ball.minutes * 6.0 / 120.0).abs() < 1e-9
        );
    }

    #[test]
    fn durations() {
        assert_eq!(duration(40.2), "40 min");
        assert_eq!(duration(125.0), "2 h 05 min");
    }
}
