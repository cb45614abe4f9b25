//! `knit3d import` on a corpus of written patterns (`tests/fixtures/patterns/`, written for
//! these tests in the dialects published patterns use): the right counts per round, refusals
//! that name the line, shapes with known answers from the stitches alone (a ball is round and
//! as big as its widest round, a 6-increase disk is flat, a tube is a tube), and round trips
//! both ways with `knit3d print`.

use std::path::PathBuf;

use glam::DVec3;
use knit3d::export::{TextFormat, written_pattern};
use knit3d::fixtures::samples;
use knit3d::import::{self, ImportError, Options, TermsChoice};
use knit3d::pattern::{Start, StitchKind, Terms, check_workable};
use knit3d::project::Project;
use knit3d::sim;

fn fixture(name: &str) -> (PathBuf, String) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/patterns")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    (path, text)
}

fn import_text(text: &str, options: &Options) -> Result<Project, ImportError> {
    import::import(text, "pattern.txt", options).map(|i| i.project)
}

fn import_fixture(name: &str) -> Project {
    let (_, text) = fixture(name);
    import_text(&text, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Stitch counts of every round of every patch.
fn counts(project: &Project) -> Vec<(String, Vec<u32>)> {
    project
        .patches
        .iter()
        .map(|p| (p.name.clone(), p.rounds.iter().map(|r| r.count()).collect()))
        .collect()
}

fn ball_counts() -> Vec<u32> {
    let mut c = vec![6, 12, 18, 24, 30, 36];
    c.extend([36; 6]);
    c.extend([30, 24, 18, 12, 6]);
    c
}

#[test]
fn every_pattern_of_the_corpus_has_the_right_counts() {
    let ball = vec![("ball".to_string(), ball_counts())];
    assert_eq!(counts(&import_fixture("ball.txt")), ball);
    assert_eq!(counts(&import_fixture("ball_dialects.md")), ball);
    let joined = import_fixture("ball_joined.txt");
    assert_eq!(
        counts(&joined)[0].1,
        [6, 12, 18, 24, 30, 30, 30, 30, 30, 24, 18, 12, 6]
    );
    let uk = import_fixture("ball_uk.txt");
    assert_eq!(counts(&uk)[0].1, [6, 12, 18, 24, 24, 24, 24, 24, 18, 12, 6]);
    let head = import_fixture("head.txt");
    let mut want = vec![6, 12, 18, 24, 30, 36, 42];
    want.extend([42; 8]);
    want.extend([36, 30, 24, 18, 12, 6]);
    assert_eq!(counts(&head), [("head".to_string(), want)]);
    let body = import_fixture("body.txt");
    assert_eq!(
        counts(&body)[0].1,
        [
            6, 12, 18, 24, 30, 36, 36, 36, 36, 36, 30, 30, 30, 24, 24, 24, 18
        ]
    );
    let oval = import_fixture("oval.txt");
    assert_eq!(counts(&oval)[0].1, [14, 20, 26, 26, 26, 26, 26, 26]);
    assert!(matches!(
        oval.patches[0].start,
        Start::Chain { base: 12, .. }
    ));
    for project in [&joined, &uk, &head, &body, &oval] {
        for p in &project.patches {
            check_workable(p).unwrap();
        }
    }
}

#[test]
fn the_chick_has_its_pieces_twins_colours_and_notes() {
    let chick = import_fixture("chick.md");
    let names: Vec<&str> = chick.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["body", "wings_1", "wings_2", "beak", "feet_1", "feet_2"]
    );
    let c = counts(&chick);
    assert_eq!(c[1].1, [5, 10, 10, 10, 10]);
    assert_eq!(c[1].1, c[2].1);
    assert_eq!(c[3].1, [4, 6]);
    assert_eq!(c[4].1, [8]);
    // The feet start on a chain of 4: 3 loops along each side.
    assert!(matches!(
        chick.patches[4].start,
        Start::Chain { base: 6, .. }
    ));
    let yarn: Vec<&str> = chick.palette.iter().map(|y| y.name.as_str()).collect();
    assert_eq!(yarn, ["yellow", "orange"]);
    assert_eq!(chick.patches[3].rounds[0].stitches[0].colour, 1);
    // Stuffing, eyes and closing lines are kept where they were written; assembly for the
    // whole toy.
    let body_notes: Vec<(usize, &str)> = chick
        .notes
        .iter()
        .filter(|n| n.patch.as_deref() == Some("body"))
        .map(|n| (n.after_round, n.text.as_str()))
        .collect();
    assert!(body_notes.contains(&(11, "Insert the safety eyes between rounds 8 and 9.")));
    assert!(body_notes.contains(&(13, "Stuff firmly.")));
    assert!(body_notes.contains(&(15, "Fasten off and close the hole.")));
    assert!(
        chick
            .notes
            .iter()
            .any(|n| n.patch.is_none() && n.text.starts_with("Sew the wings"))
    );
    // No heading or material became a note of a piece.
    assert!(
        !chick
            .notes
            .iter()
            .any(|n| n.text.contains("Materials") || n.text.contains("Wings (make"))
    );
}

#[test]
fn a_wrong_count_names_its_line() {
    let (_, text) = fixture("count_error.txt");
    let e = import_text(&text, &Options::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 8, Rnd 4: the stitches make 25, the pattern says (24)"
    );
    // Lenient: a warning, and the round stands in at its stated count so the rounds above it
    // still add up.
    let lenient = Options {
        lenient: true,
        ..Options::default()
    };
    let project = import_text(&text, &lenient).unwrap();
    assert_eq!(project.warnings.len(), 1, "{:?}", project.warnings);
    assert_eq!(counts(&project)[0].1, [6, 12, 18, 24, 30]);
}

#[test]
fn a_stitch_it_does_not_work_is_refused_naming_the_line_and_words() {
    for (name, line, word) in [
        ("refuse_hdc.txt", 8, "hdc"),
        ("refuse_bobble.txt", 6, "bobble"),
    ] {
        let (_, text) = fixture(name);
        let e = import_text(&text, &Options::default()).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("line {line}, Rnd ")),
            "{name}: {msg}"
        );
        assert!(msg.contains(word), "{name}: {msg}");
        assert!(matches!(e, ImportError::Unreadable { .. }), "{name}: {e:?}");
    }
    // UK terms read as US: "dc" is a US double crochet, refused with a hint.
    let (_, text) = fixture("ball_uk.txt");
    let us = Options {
        terms: TermsChoice::Given(Terms::Us),
        ..Options::default()
    };
    let e = import_text(&text, &us).unwrap_err().to_string();
    assert!(e.contains("--terms uk"), "{e}");
    // Lenient: the hdc round is followed as written, a stand-in of its count.
    let lenient = Options {
        lenient: true,
        ..Options::default()
    };
    let (_, text) = fixture("refuse_hdc.txt");
    let project = import_text(&text, &lenient).unwrap();
    assert_eq!(counts(&project)[0].1, [6, 12, 18, 18, 18]);
    assert!(project.warnings[0].to_string().contains("line 8, Rnd 4"));
}

#[test]
fn the_command_exits_2_naming_the_file_and_line() {
    let (path, _) = fixture("count_error.txt");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_knit3d"))
        .arg("import")
        .arg(&path)
        .arg("-o")
        .arg(std::env::temp_dir().join("knit3d-import-never-written.knit.ron"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.trim()
            .ends_with("line 8, Rnd 4: the stitches make 25, the pattern says (24)"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// The stuffed shape of every patch: the extent of its bounding box in mm.
fn stuffed_extents(project: &Project) -> Vec<DVec3> {
    let stuffed = sim::stuff(project, None);
    let mut at = 0;
    project
        .patches
        .iter()
        .map(|p| {
            let n = p.stitch_count();
            let e = import::extent(&stuffed.positions[at..at + n]);
            at += n;
            e
        })
        .collect()
}

#[test]
fn a_ball_from_its_stitches_alone_is_round_and_as_big_as_its_widest_round() {
    for name in ["ball.txt", "head.txt"] {
        let project = import_fixture(name);
        let e = stuffed_extents(&project)[0];
        let (lo, hi) = (e.min_element(), e.max_element());
        eprintln!("{name}: {:.1} × {:.1} × {:.1} mm", e.x, e.y, e.z);
        assert!(lo > 0.9 * hi, "{name}: not round: {e:?}");
        // Circumference ≈ count × w at the widest round.
        let widest = project.patches[0]
            .rounds
            .iter()
            .map(|r| r.count())
            .max()
            .unwrap() as f64;
        let diameter = widest * project.settings.stitch_width_mm / std::f64::consts::PI;
        assert!(
            (hi / diameter - 1.0).abs() < 0.12,
            "{name}: {hi:.1} mm across, its widest round implies {diameter:.1}"
        );
    }
}

#[test]
fn a_flat_start_stays_flat_and_a_tube_is_a_tube() {
    let disk = import_fixture("disk.txt");
    let e = stuffed_extents(&disk)[0];
    let diameter = 60.0 * 5.0 / std::f64::consts::PI;
    eprintln!("disk: {e:?}");
    // Rounds go up y: a disk is thin along y and as wide as its last round across.
    assert!(e.y < 0.15 * e.x.min(e.z), "not flat: {e:?}");
    assert!((e.x.max(e.z) / diameter - 1.0).abs() < 0.12, "{e:?}");

    let tube = import_fixture("tube.txt");
    let e = stuffed_extents(&tube)[0];
    eprintln!("tube: {e:?}");
    let width = 12.0 * 5.0 / std::f64::consts::PI;
    assert!(
        (e.x / width - 1.0).abs() < 0.2 && (e.z / width - 1.0).abs() < 0.2,
        "{e:?}"
    );
    // 22 rounds of 5 mm, the first two flat.
    assert!(e.y > 90.0 && e.y < 115.0, "{e:?}");
}

/// The stitch kinds of every patch, round by round.
fn kinds(project: &Project) -> Vec<(String, Vec<Vec<StitchKind>>)> {
    project
        .patches
        .iter()
        .map(|p| (p.name.clone(), import::kinds(p)))
        .collect()
}

/// Every start, for comparing (chain paths differ: one is on the model).
fn starts(project: &Project) -> Vec<Option<u32>> {
    project
        .patches
        .iter()
        .map(|p| match &p.start {
            Start::MagicRing => None,
            Start::Chain { base, .. } => Some(*base),
        })
        .collect()
}

fn reimport(project: &Project, terms: Terms, format: TextFormat) -> Project {
    let text = written_pattern(project, terms, format);
    let options = Options {
        terms: TermsChoice::Auto,
        ..Options::default()
    };
    import_text(&text, &options).unwrap_or_else(|e| panic!("{terms:?} {format:?}: {e}\n{text}"))
}

#[test]
fn import_print_import_is_stable() {
    for name in [
        "ball.txt",
        "ball_dialects.md",
        "ball_joined.txt",
        "ball_uk.txt",
        "head.txt",
        "body.txt",
        "chick.md",
        "oval.txt",
        "disk.txt",
        "tube.txt",
    ] {
        let first = import_fixture(name);
        for terms in [Terms::Us, Terms::Uk] {
            for format in [TextFormat::Text, TextFormat::Markdown] {
                let again = reimport(&first, terms, format);
                assert_eq!(kinds(&again), kinds(&first), "{name} {terms:?} {format:?}");
                assert_eq!(starts(&again), starts(&first), "{name}");
                let colours = |p: &Project| -> Vec<Vec<String>> {
                    p.patches
                        .iter()
                        .map(|q| {
                            q.rounds
                                .iter()
                                .flat_map(|r| &r.stitches)
                                .map(|s| p.palette[s.colour as usize].name.clone())
                                .collect()
                        })
                        .collect()
                };
                assert_eq!(colours(&again), colours(&first), "{name} {terms:?}");
                let third = reimport(&again, terms, format);
                assert_eq!(kinds(&third), kinds(&again), "{name}");
            }
        }
    }
}

#[test]
fn our_own_printed_patterns_import_to_our_stitches() {
    for project in [samples::ball(), samples::oval()] {
        for terms in [Terms::Us, Terms::Uk] {
            for format in [TextFormat::Text, TextFormat::Markdown] {
                let imported = reimport(&project, terms, format);
                assert_eq!(kinds(&imported), kinds(&project), "{terms:?} {format:?}");
                assert_eq!(starts(&imported), starts(&project));
            }
        }
    }
}

/// The pattern's own lines of `patch`: (rounds worked before it, text).
fn notes_of(project: &Project) -> Vec<(Option<String>, usize, String)> {
    project
        .notes
        .iter()
        .map(|n| (n.patch.clone(), n.after_round, n.text.clone()))
        .collect()
}

#[test]
fn print_says_an_imported_patterns_own_lines_where_it_wrote_them() {
    let chick = import_fixture("chick.md");
    let text = written_pattern(&chick, Terms::Us, TextFormat::Text);
    for said in [
        "Rnd 6–11: sc in each st around (30)\nInsert the safety eyes between rounds 8 and 9.\nRnd 12:",
        "Rnd 13: [sc 2, sc2tog] x6 (18)\nStuff firmly.\nRnd 14:",
        "Rnd 15: sc2tog x6 (6)\nFasten off and close the hole.\n",
        "Rnd 3–5: sc in each st around (10)\nFasten off, leaving a tail for sewing. Do not stuff.\n",
        "- Sew the wings to the sides of the body at round 9.\n- Sew the beak",
    ] {
        assert!(text.contains(said), "{said:?} not in:\n{text}");
    }
    // Its words, not ours: no stuffing worked out from the counts, no made-up tail.
    assert!(!text.contains("Start stuffing firmly now"), "{text}");
    assert!(!text.contains("Stuff it firmly as you sew it on"), "{text}");
    // Twins are one piece made twice, the chain-started feet too; the pieces are measured
    // apart, not as a toy of the model's shape.
    assert_eq!(text.matches("(make 2").count(), 2, "{text}");
    assert!(!text.contains("shape of the model"), "{text}");
    assert!(
        text.contains("the largest piece, the body, is about 5 cm"),
        "{text}"
    );
    // A colour change line is said where it happens, in the round it opens.
    let striped = import_fixture("ball_joined.txt");
    let text = written_pattern(&striped, Terms::Us, TextFormat::Text);
    assert!(text.contains("Rnd 4: change to red,"), "{text}");
    assert!(text.contains("Rnd 5: change to white,"), "{text}");
    assert!(!text.contains("\nChange to red."), "said twice:\n{text}");
}

#[test]
fn an_imported_patterns_lines_survive_print_and_import() {
    for name in [
        "chick.md",
        "ball.txt",
        "ball_joined.txt",
        "body.txt",
        "head.txt",
    ] {
        let first = import_fixture(name);
        assert!(!first.notes.is_empty(), "{name}");
        for terms in [Terms::Us, Terms::Uk] {
            for format in [TextFormat::Text, TextFormat::Markdown] {
                let again = reimport(&first, terms, format);
                assert_eq!(
                    notes_of(&again),
                    notes_of(&first),
                    "{name} {terms:?} {format:?}"
                );
            }
        }
    }
}

/// Marks stitches of the current piece, acknowledging nothing, until a prompt stops it.
fn work_until_prompt(app: &mut knit3d::tui::App) -> knit3d::tui::app::Prompt {
    for _ in 0..10_000 {
        if let Some(p) = &app.prompt {
            return p.clone();
        }
        app.update(knit3d::tui::Action::Made);
    }
    panic!("no prompt");
}

#[test]
fn the_companion_follows_an_imported_pattern_with_its_prompts_twins_and_assembly() {
    use knit3d::tui::{Action, App, Colours, Look, Progress};
    let chick = import_fixture("chick.md");
    let look = Look {
        colours: Colours::None,
        ascii: false,
    };
    let mut app = App::new(chick.clone(), &Progress::new(&chick), "chick".into(), look);
    // The pattern's lines, at the end of the rounds they follow, waiting for Enter.
    let p = work_until_prompt(&mut app);
    assert_eq!(app.cursor(), (10, 29));
    assert_eq!(p.lines, ["Insert the safety eyes between rounds 8 and 9."]);
    app.update(Action::Acknowledge);
    assert_eq!(app.cursor(), (11, 0));
    let p = work_until_prompt(&mut app);
    assert_eq!(app.cursor().0, 12);
    assert_eq!(p.title, "Body: time to stuff");
    assert_eq!(p.lines, ["Stuff firmly."]);
    app.update(Action::Acknowledge);
    let p = work_until_prompt(&mut app);
    assert_eq!(p.title, "Body is finished");
    assert_eq!(p.lines, ["Fasten off and close the hole."]);
    app.update(Action::Acknowledge);
    // Then the first wing, one of two.
    assert_eq!(app.project.patches[app.patch].name, "wings_1");
    let p = work_until_prompt(&mut app);
    assert_eq!(p.title, "Wings 1 is finished (piece 1 of 2)");
    assert_eq!(
        p.lines,
        ["Fasten off, leaving a tail for sewing. Do not stuff."]
    );
    app.update(Action::Acknowledge);
    assert_eq!(app.pieces[app.patch], (2, 2));
    // The assembly checklist is the pattern's.
    assert_eq!(
        app.assembly,
        [
            "Sew the wings to the sides of the body at round 9.",
            "Sew the beak between the eyes and the feet under the body."
        ]
    );
    // What is saved reopens at the same place.
    let saved = app.progress();
    let again = App::new(chick.clone(), &saved, "chick".into(), look);
    assert_eq!(again.patch, app.patch);
    assert_eq!(again.cursor(), app.cursor());
    assert_eq!(again.progress(), saved);

    // A colour change from a line of its own is announced one stitch ahead.
    let striped = import_fixture("ball_joined.txt");
    let mut app = App::new(
        striped.clone(),
        &Progress::new(&striped),
        "striped".into(),
        look,
    );
    // Stitches as worked (an inc is one stitch into one): round 3's last is its 12th.
    for _ in 0..6 + 6 + 11 {
        app.update(Action::Made);
        if app.prompt.is_some() {
            app.update(Action::Acknowledge);
        }
    }
    assert_eq!(app.cursor(), (2, 11));
    let ahead = app.ahead().expect("the change is announced");
    assert!(ahead.starts_with("next stitch: change to red"), "{ahead}");
}

/// The title a project prints: the first line of `print`.
fn printed_title(project: &Project) -> String {
    written_pattern(project, Terms::Us, TextFormat::Text)
        .lines()
        .next()
        .unwrap_or_default()
        .to_string()
}

/// A pattern keeps its own title through import, whatever the file is called: our printed
/// teddy read back from `pattern.txt` is still the teddy, in text and in Markdown; a published
/// pattern's title line (`Bear head`) is its title; without one, the file name is.
#[test]
fn an_imported_pattern_keeps_its_own_title() {
    let mut teddy = samples::ball_project();
    teddy.model.path = "patterns/teddy.obj".into();
    assert_eq!(printed_title(&teddy), "Teddy — amigurumi crochet pattern");
    for format in [TextFormat::Text, TextFormat::Markdown] {
        let again = reimport(&teddy, Terms::Us, format);
        assert_eq!(again.model.title.as_deref(), Some("Teddy"), "{format:?}");
        assert_eq!(printed_title(&again), printed_title(&teddy), "{format:?}");
        // And once more: import → print → import is stable.
        let third = reimport(&again, Terms::Uk, format);
        assert_eq!(printed_title(&third), printed_title(&teddy), "{format:?}");
    }
    let head = import_fixture("head.txt");
    assert_eq!(
        printed_title(&head),
        "Bear head — amigurumi crochet pattern"
    );
    let untitled = import_text(
        "Make a magic ring.\nRnd 1: 6 sc in MR (6)\nRnd 2: inc x6 (12)\n",
        &Options::default(),
    )
    .unwrap();
    assert_eq!(untitled.model.title, None);
    assert_eq!(
        printed_title(&untitled),
        "Pattern — amigurumi crochet pattern"
    );
}
