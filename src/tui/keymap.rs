//! The one key map: every key the front end handles, the action it means and the words that
//! explain it. The `?` list and the hint bar are generated from [`BINDINGS`], so help cannot
//! drift from behaviour.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Everything the user can ask for. [`super::App::update`] handles each one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Next round (up the chart).
    Up,
    /// Previous round (down the chart).
    Down,
    Left,
    Right,
    /// "I made this stitch": mark it and advance, wrapping to the next round.
    Made,
    /// Unmark the last stitch marked made and go back to it.
    Undo,
    NextPatch,
    PrevPatch,
    RoundStart,
    RoundEnd,
    FirstRound,
    LastRound,
    /// Go to the first stitch not yet made.
    Resume,
    /// How to make the stitch under the cursor.
    HowTo,
    /// The list of keys.
    Keys,
    /// US ↔ UK terms.
    ToggleTerms,
    /// 1 → 2 → 3 → 1 cells per stitch.
    Zoom,
    /// Show or hide the side panel (on narrow screens: show it instead of the chart).
    TogglePanel,
    /// Show or hide the stuffed toy in 3D (in place of the side panel).
    ToggleToy,
    /// Turn the 3D toy about its vertical axis (`yaw`) or tip it (`pitch`), in steps.
    TurnToy {
        yaw: i8,
        pitch: i8,
    },
    /// Close the open window.
    Close,
    ScrollUp,
    ScrollDown,
    Quit,
    /// Put the cursor on this stitch of the current patch (a click: the loop finds the stitch
    /// drawn under the mouse); `explain` opens its how-to (a right click).
    Select {
        round: usize,
        stitch: usize,
        explain: bool,
    },
    /// Show this tab: a patch, or after the patches the assembly checklist.
    ShowTab(usize),
    /// A reminder (stuffing, the end of a piece) is done: go on.
    Acknowledge,
    /// The aligned chart ↔ the round-by-round chart.
    ToggleChart,
    /// The terminal has this size now.
    Resize {
        width: u16,
        height: u16,
    },
}

/// Where a binding applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Context {
    /// The chart, with no window open.
    Chart,
    /// A help window (keys, how-to) is open.
    Window,
    /// A reminder waits for Enter.
    Prompt,
    /// The assembly checklist: its own keys first, then the chart's (moving, tabs, quitting).
    Assembly,
    Everywhere,
}

/// One key (modifiers other than Ctrl and Alt are ignored, so `G` and `?` match however the
/// terminal reports Shift).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Key {
    pub code: KeyCode,
    pub ctrl: bool,
}

const fn k(code: KeyCode) -> Key {
    Key { code, ctrl: false }
}
const fn c(ch: char) -> Key {
    Key {
        code: KeyCode::Char(ch),
        ctrl: false,
    }
}
const fn ctrl(ch: char) -> Key {
    Key {
        code: KeyCode::Char(ch),
        ctrl: true,
    }
}

pub struct Binding {
    pub keys: &'static [Key],
    pub action: Action,
    pub context: Context,
    /// What the action does, in a crocheter's words.
    pub help: &'static str,
    /// Short label for the hint bar; `None` keeps it out of the bar (it is still in `?`).
    pub hint: Option<&'static str>,
}

const fn b(
    keys: &'static [Key],
    action: Action,
    context: Context,
    help: &'static str,
    hint: Option<&'static str>,
) -> Binding {
    Binding {
        keys,
        action,
        context,
        help,
        hint,
    }
}

use Action as A;
use Context::{Assembly, Chart, Everywhere, Prompt, Window};
use KeyCode as K;

pub const BINDINGS: &[Binding] = &[
    b(
        &[k(K::Enter), c(' ')],
        A::Acknowledge,
        Prompt,
        "done: go on",
        Some("done, go on"),
    ),
    b(
        &[c('u'), k(K::Backspace)],
        A::Undo,
        Prompt,
        "undo the last stitch",
        Some("undo"),
    ),
    b(&[c('q'), ctrl('c')], A::Quit, Prompt, "quit", Some("quit")),
    b(
        &[k(K::Char(' ')), k(K::Enter)],
        A::Made,
        Chart,
        "I made this stitch: mark it and go to the next",
        Some("made it"),
    ),
    b(
        &[c('u'), k(K::Backspace)],
        A::Undo,
        Chart,
        "undo the last stitch marked made (as often as you like)",
        Some("undo"),
    ),
    b(
        &[k(K::Left), c('h')],
        A::Left,
        Chart,
        "previous stitch",
        None,
    ),
    b(&[k(K::Right), c('l')], A::Right, Chart, "next stitch", None),
    b(
        &[k(K::Up), c('k')],
        A::Up,
        Chart,
        "next round (up the chart)",
        None,
    ),
    b(
        &[k(K::Down), c('j')],
        A::Down,
        Chart,
        "previous round (down the chart)",
        None,
    ),
    b(
        &[k(K::Home)],
        A::RoundStart,
        Chart,
        "first stitch of the round",
        None,
    ),
    b(
        &[k(K::End)],
        A::RoundEnd,
        Chart,
        "last stitch of the round",
        None,
    ),
    b(
        &[c('g')],
        A::FirstRound,
        Chart,
        "round 1, first stitch",
        None,
    ),
    b(
        &[c('G')],
        A::LastRound,
        Chart,
        "last round, first stitch",
        None,
    ),
    b(
        &[c('.')],
        A::Resume,
        Chart,
        "go to the first stitch not made yet",
        None,
    ),
    b(
        &[k(K::Tab)],
        A::NextPatch,
        Chart,
        "next patch",
        Some("patch"),
    ),
    b(
        &[k(K::BackTab)],
        A::PrevPatch,
        Chart,
        "previous patch",
        None,
    ),
    b(
        &[c('i')],
        A::HowTo,
        Chart,
        "how to make the stitch under the cursor (or right-click it)",
        Some("how-to"),
    ),
    b(
        &[c('p')],
        A::TogglePanel,
        Chart,
        "show or hide the side panel: written round, yarn, time, warnings",
        Some("panel"),
    ),
    b(
        &[c('3')],
        A::ToggleToy,
        Chart,
        "show or hide the stuffed toy in 3D, the cursor's round lit",
        // Not in the hint bar: at 80 columns it would push "q quit" off the screen.
        None,
    ),
    b(
        &[c('[')],
        A::TurnToy { yaw: -1, pitch: 0 },
        Chart,
        "turn the 3D toy left",
        None,
    ),
    b(
        &[c(']')],
        A::TurnToy { yaw: 1, pitch: 0 },
        Chart,
        "turn the 3D toy right",
        None,
    ),
    b(
        &[c('{')],
        A::TurnToy { yaw: 0, pitch: -1 },
        Chart,
        "tip the 3D toy away",
        None,
    ),
    b(
        &[c('}')],
        A::TurnToy { yaw: 0, pitch: 1 },
        Chart,
        "tip the 3D toy towards you",
        None,
    ),
    b(
        &[c('z')],
        A::Zoom,
        Everywhere,
        "zoom: 1, 2 or 3 cells per stitch",
        None,
    ),
    b(
        &[c('t')],
        A::ToggleTerms,
        Everywhere,
        "US or UK crochet terms (sc / dc)",
        Some("US/UK"),
    ),
    b(
        &[k(K::Up), c('k')],
        A::ScrollUp,
        Window,
        "scroll the window up",
        None,
    ),
    b(
        &[k(K::Down), c('j'), c(' ')],
        A::ScrollDown,
        Window,
        "scroll the window down",
        Some("scroll"),
    ),
    b(
        &[k(K::Esc), c('q'), k(K::Enter), c('i'), c('?')],
        A::Close,
        Window,
        "close the window",
        Some("close"),
    ),
    b(
        &[c('a')],
        A::ToggleChart,
        Chart,
        "the aligned chart: each stitch drawn above the stitches it is worked into",
        None,
    ),
    b(&[c('?')], A::Keys, Chart, "this list of keys", Some("keys")),
    b(
        &[c('q'), ctrl('c')],
        A::Quit,
        Chart,
        "quit (your place is saved after every key)",
        Some("quit"),
    ),
    b(
        &[k(K::Char(' ')), k(K::Enter)],
        A::Made,
        Assembly,
        "on the assembly checklist: tick the step under the cursor",
        Some("done"),
    ),
    b(
        &[c('u'), k(K::Backspace)],
        A::Undo,
        Assembly,
        "on the assembly checklist: untick the last step ticked",
        Some("undo"),
    ),
    b(&[ctrl('c')], A::Quit, Window, "quit", None),
];

/// The action `event` means in `context` (`Chart` or `Window`), if any.
pub fn action_for(event: &KeyEvent, context: Context) -> Option<Action> {
    let key = Key {
        code: event.code,
        ctrl: event.modifiers.contains(KeyModifiers::CONTROL),
    };
    if event.modifiers.contains(KeyModifiers::ALT) {
        return None;
    }
    let find = |context: Context| {
        BINDINGS
            .iter()
            .filter(|b| b.context == context || b.context == Everywhere)
            .find(|b| b.keys.contains(&key))
            .map(|b| b.action)
    };
    match context {
        Assembly => find(Assembly).or_else(|| find(Chart)),
        other => find(other),
    }
}

/// How a key is written in help: `Space`, `←`, `Ctrl-C`, `g`.
pub fn label(key: &Key) -> String {
    let name = match key.code {
        K::Char(' ') => "Space".to_string(),
        K::Char(ch) => ch.to_string(),
        K::Enter => "Enter".into(),
        K::Backspace => "Backspace".into(),
        K::Left => "←".into(),
        K::Right => "→".into(),
        K::Up => "↑".into(),
        K::Down => "↓".into(),
        K::Home => "Home".into(),
        K::End => "End".into(),
        K::Tab => "Tab".into(),
        K::BackTab => "Shift-Tab".into(),
        K::Esc => "Esc".into(),
        other => format!("{other:?}"),
    };
    if key.ctrl {
        format!("Ctrl-{}", name.to_uppercase())
    } else {
        name
    }
}

/// The `?` list: one line per binding that works on the chart, keys then what they do, and the
/// mouse (handled by the same `update`).
pub fn help_lines() -> Vec<(String, &'static str)> {
    let mut lines: Vec<(String, &'static str)> = BINDINGS
        .iter()
        .filter(|b| b.context != Window && b.context != Prompt)
        .map(|b| {
            let keys: Vec<String> = b.keys.iter().map(label).collect();
            (keys.join(" "), b.help)
        })
        .collect();
    lines.push(("click".into(), "put the cursor on that stitch"));
    lines.push(("right-click".into(), "explain that stitch"));
    lines.push(("Esc q".into(), "close a window like this one"));
    lines
}

/// The hint bar in `context`: the first key of each hinted binding with its short label.
pub fn hints(context: Context) -> Vec<(String, &'static str)> {
    let own = |b: &&Binding| b.context == context || b.context == Everywhere;
    let shown: Vec<&Binding> = match context {
        // The checklist's own keys, then the chart's that still mean something there (not
        // the how-to of a stitch: there is none under the cursor).
        Assembly => {
            let mine: Vec<&Binding> = BINDINGS.iter().filter(|b| b.context == Assembly).collect();
            let rest = BINDINGS.iter().filter(|b| {
                b.context == Everywhere
                    || (b.context == Chart
                        && b.action != A::HowTo
                        && !mine.iter().any(|m| m.action == b.action))
            });
            mine.iter().copied().chain(rest).collect()
        }
        _ => BINDINGS.iter().filter(own).collect(),
    };
    shown
        .into_iter()
        .filter_map(|b| b.hint.map(|h| (label(&b.keys[0]), h)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crossterm::event::KeyEvent;

    fn press(code: KeyCode, modifiers: KeyModifiers) -> KeyEvent {
        KeyEvent::new(code, modifiers)
    }

    #[test]
    fn keys_from_the_issue() {
        let chart = |code| action_for(&press(code, KeyModifiers::NONE), Chart);
        assert_eq!(chart(K::Char(' ')), Some(A::Made));
        assert_eq!(chart(K::Enter), Some(A::Made));
        assert_eq!(chart(K::Backspace), Some(A::Undo));
        assert_eq!(chart(K::Char('u')), Some(A::Undo));
        assert_eq!(chart(K::Tab), Some(A::NextPatch));
        assert_eq!(chart(K::Char('i')), Some(A::HowTo));
        assert_eq!(chart(K::Char('?')), Some(A::Keys));
        // Shift is ignored: terminals differ in reporting it for G and Shift-Tab.
        assert_eq!(
            action_for(&press(K::Char('G'), KeyModifiers::SHIFT), Chart),
            Some(A::LastRound)
        );
        assert_eq!(
            action_for(&press(K::BackTab, KeyModifiers::SHIFT), Chart),
            Some(A::PrevPatch)
        );
        assert_eq!(
            action_for(&press(K::Char('c'), KeyModifiers::CONTROL), Chart),
            Some(A::Quit)
        );
        assert_eq!(
            action_for(&press(K::Char('c'), KeyModifiers::CONTROL), Window),
            Some(A::Quit)
        );
        // In a window, q closes it rather than quitting.
        assert_eq!(
            action_for(&press(K::Char('q'), KeyModifiers::NONE), Window),
            Some(A::Close)
        );
        assert_eq!(
            action_for(&press(K::Char('x'), KeyModifiers::NONE), Chart),
            None
        );
    }

    #[test]
    fn no_key_means_two_things_in_one_context() {
        for ctx in [Chart, Window, Prompt, Assembly] {
            let mut seen: Vec<Key> = Vec::new();
            for b in BINDINGS
                .iter()
                .filter(|b| b.context == ctx || b.context == Everywhere)
            {
                for key in b.keys {
                    assert!(!seen.contains(key), "{} bound twice in {ctx:?}", label(key));
                    seen.push(*key);
                }
            }
        }
    }

    /// On the checklist Space ticks a step and the hints say so; the chart's keys still move
    /// and change tabs, and no stitch how-to is offered.
    #[test]
    fn the_assembly_checklist_has_its_own_keys_and_hints() {
        let on = |code| action_for(&press(code, KeyModifiers::NONE), Assembly);
        assert_eq!(on(K::Char(' ')), Some(A::Made));
        assert_eq!(on(K::Char('u')), Some(A::Undo));
        assert_eq!(on(K::Down), Some(A::Down));
        assert_eq!(on(K::Tab), Some(A::NextPatch));
        assert_eq!(on(K::Char('q')), Some(A::Quit));
        let shown: Vec<&str> = hints(Assembly).into_iter().map(|(_, h)| h).collect();
        assert_eq!(shown.first(), Some(&"done"));
        assert!(
            shown.contains(&"patch") && shown.contains(&"quit"),
            "{shown:?}"
        );
        assert!(
            !shown.contains(&"made it") && !shown.contains(&"how-to"),
            "{shown:?}"
        );
        assert_eq!(
            shown.iter().filter(|h| **h == "undo").count(),
            1,
            "{shown:?}"
        );
    }

    #[test]
    fn help_lists_every_chart_binding() {
        let lines = help_lines();
        for b in BINDINGS
            .iter()
            .filter(|b| b.context != Window && b.context != Prompt)
        {
            assert!(lines.iter().any(|(_, h)| *h == b.help));
        }
        assert!(lines.iter().any(|(k, _)| k == "Space Enter"));
    }
}
