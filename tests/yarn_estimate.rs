//! Yarn lengths, skeins and time on patterns made in test code, with known answers.

use knit3d::pattern::{PatchPattern, Round, Start, Stitch, StitchKind};
use knit3d::project::Yarn;
use knit3d::settings::{Settings, Swatch};
use knit3d::yarn::{self, RateSource};

fn stitch(kind: StitchKind, colour: u16, first_round: bool) -> Stitch {
    Stitch {
        kind,
        into: if first_round { 0 } else { kind.into() },
        makes: kind.makes(),
        colour,
        pos: [0.0; 3],
    }
}

/// A pattern from rounds of (kind, colour).
fn pattern(name: &str, rounds: &[Vec<(StitchKind, u16)>]) -> PatchPattern {
    PatchPattern {
        name: name.into(),
        start: Start::MagicRing,
        rounds: rounds
            .iter()
            .enumerate()
            .map(|(r, round)| Round {
                stitches: round.iter().map(|&(k, c)| stitch(k, c, r == 0)).collect(),
            })
            .collect(),
    }
}

fn palette(n: usize) -> Vec<Yarn> {
    (0..n)
        .map(|i| Yarn {
            name: format!("yarn {i}"),
            rgb: [i as u8 * 40, 0, 0],
        })
        .collect()
}

/// Round 1: 6 sc; round 2: 6 inc; round 3: [sc, inc] x6; the third round in colour 1.
fn disk() -> PatchPattern {
    use StitchKind::*;
    pattern(
        "disk",
        &[
            vec![(Sc, 0); 6],
            vec![(Inc, 0); 6],
            [(Sc, 1), (Inc, 1)].repeat(6),
        ],
    )
}

fn no_tails() -> Settings {
    let mut s = Settings::default();
    s.yarn.tail_cm = 0.0;
    s
}

#[test]
fn an_inc_counts_as_two_stitches() {
    let e = yarn::estimate_patterns(&[disk()], &palette(2), &no_tails());
    // Colour 0: 6 sc + 6 inc = 18 sc worth; colour 1: 6 sc + 6 inc = 18.
    assert!((e.colours[0].exact_m - 18.0 * 3.1 / 100.0).abs() < 1e-9);
    assert!((e.colours[1].exact_m - 18.0 * 3.1 / 100.0).abs() < 1e-9);
    assert_eq!(e.colours[0].stitches, 12);
    assert_eq!(e.colours[1].stitches, 12);
    assert_eq!(e.totals.stitches, 24);
    // 36 sc worth at 20 a minute, and a minute for the one colour change.
    assert_eq!(e.totals.colour_changes, 1);
    assert!((e.totals.minutes - (36.0 / 20.0 + 1.0)).abs() < 1e-9);
}

#[test]
fn tails_at_every_patch_end_and_colour_change() {
    let mut s = Settings::default();
    s.yarn.tail_cm = 15.0;
    let e = yarn::estimate_patterns(&[disk()], &palette(2), &s);
    assert_eq!(e.totals.colour_changes, 1);
    assert_eq!(e.patches[0].colour_changes, 1);
    // Colour 0: start tail; colour 1: the change and the end.
    assert!((e.colours[0].exact_m - (18.0 * 3.1 + 15.0) / 100.0).abs() < 1e-9);
    assert!((e.colours[1].exact_m - (18.0 * 3.1 + 30.0) / 100.0).abs() < 1e-9);
}

#[test]
fn the_total_is_the_sum_over_colours_and_patches() {
    use StitchKind::*;
    let other = pattern(
        "stripes",
        &[
            vec![(Sc, 2); 6],
            vec![(Inc, 1), (Inc, 2), (Inc, 0), (Inc, 1), (Inc, 2), (Inc, 0)],
            vec![(Sc, 2); 12],
            vec![(Dec, 1); 6],
        ],
    );
    let e = yarn::estimate_patterns(&[disk(), other], &palette(3), &Settings::default());
    let by_colour: f64 = e.colours.iter().map(|c| c.length_m).sum();
    let by_patch: f64 = e.patches.iter().map(|p| p.yarn_m).sum();
    let exact: f64 = e.colours.iter().map(|c| c.exact_m).sum();
    assert!((e.totals.yarn_m - by_colour).abs() < 1e-9);
    assert!((exact - by_patch).abs() < 1e-9);
    // Each colour is what to have of it: its exact length rounded up to the metre.
    for c in &e.colours {
        assert_eq!(c.length_m, c.exact_m.ceil());
    }
    for p in &e.patches {
        assert!((p.yarn_m - p.length_m.iter().sum::<f64>()).abs() < 1e-9);
    }
    let stitches: usize = e.colours.iter().map(|c| c.stitches).sum();
    assert_eq!(stitches, e.totals.stitches);
    assert_eq!(e.totals.stitches, 24 + 30);
    assert_eq!(
        e.totals.skeins,
        e.colours.iter().map(|c| c.skeins).sum::<u32>()
    );
    let minutes: f64 = e.patches.iter().map(|p| p.minutes).sum();
    assert!((e.totals.minutes - minutes).abs() < 1e-9);
}

#[test]
fn lengths_scale_with_the_stitch_size() {
    let base = yarn::estimate_patterns(&[disk()], &palette(2), &no_tails());
    for (w, h) in [(10.0, 5.0), (5.0, 10.0), (10.0, 10.0), (3.0, 4.0)] {
        let mut s = no_tails();
        s.stitch_width_mm = w;
        s.row_height_mm = h;
        let e = yarn::estimate_patterns(&[disk()], &palette(2), &s);
        let factor = w * h / 25.0;
        assert!((e.cm_per_stitch - 3.1 * factor).abs() < 1e-9);
        assert!((e.totals.exact_m - base.totals.exact_m * factor).abs() < 1e-9);
        // The time does not depend on the yarn.
        assert!((e.totals.minutes - base.totals.minutes).abs() < 1e-9);
    }
}

#[test]
fn a_given_rate_wins_over_swatch_and_size() {
    let mut s = no_tails();
    s.yarn.swatch = Some(Swatch {
        stitches: 10,
        rounds: 10,
        cm: 500.0,
    });
    assert_eq!(yarn::rate(&s), (5.0, RateSource::Swatch));
    s.yarn.cm_per_stitch = Some(2.0);
    assert_eq!(yarn::rate(&s), (2.0, RateSource::Given));
    let e = yarn::estimate_patterns(&[disk()], &palette(2), &s);
    assert!((e.totals.exact_m - 36.0 * 2.0 / 100.0).abs() < 1e-9);
}

#[test]
fn a_swatch_calibration_gives_the_rate_back() {
    // Crochet a 20 × 20 swatch at a known rate, measure its yarn, calibrate from it.
    let mut known = no_tails();
    known.yarn.cm_per_stitch = Some(2.7);
    let swatch = pattern(
        "swatch",
        &vec![vec![(StitchKind::Sc, 0); 20]; 20]
            .into_iter()
            .collect::<Vec<_>>(),
    );
    let used_cm = yarn::estimate_patterns(&[swatch], &palette(1), &known)
        .totals
        .exact_m
        * 100.0;
    let mut calibrated = no_tails();
    calibrated.yarn.swatch = Some(Swatch {
        stitches: 20,
        rounds: 20,
        cm: used_cm,
    });
    assert!(calibrated.validate().is_ok());
    assert!((yarn::cm_per_stitch(&calibrated) - 2.7).abs() < 1e-9);
    let a = yarn::estimate_patterns(&[disk()], &palette(2), &known);
    let b = yarn::estimate_patterns(&[disk()], &palette(2), &calibrated);
    assert!((a.totals.exact_m - b.totals.exact_m).abs() < 1e-9);
}

#[test]
fn skeins_per_colour() {
    let mut s = no_tails();
    s.yarn.skein_m = 0.2; // 20 cm skeins: 18 × 3.1 = 55.8 cm needs 3.
    let e = yarn::estimate_patterns(&[disk()], &palette(3), &s);
    assert_eq!(e.colours[0].skeins, 3);
    assert_eq!(e.colours[1].skeins, 3);
    assert_eq!(e.colours[2].skeins, 0);
    assert_eq!(e.totals.skeins, 6);
}

#[test]
fn a_chain_start_adds_half_a_stitch_per_chain() {
    let mut p = pattern("oval", &[vec![(StitchKind::Sc, 0); 8]]);
    p.start = Start::Chain {
        base: 8,
        path: vec![],
    };
    for s in &mut p.rounds[0].stitches {
        s.into = 1;
    }
    let e = yarn::estimate_patterns(&[p], &palette(1), &no_tails());
    assert!((e.totals.exact_m - (8.0 + 4.0 * 0.5) * 3.1 / 100.0).abs() < 1e-9);
}

#[test]
fn colours_outside_the_palette_are_counted_not_lost() {
    let e = yarn::estimate_patterns(&[disk()], &palette(1), &no_tails());
    assert_eq!(e.colours.len(), 2);
    assert_eq!(e.colours[1].name, "colour 2");
    assert!(e.colours[1].length_m > 0.0);
}

#[test]
fn an_empty_project_needs_no_yarn() {
    let e = yarn::estimate_patterns(&[], &palette(1), &Settings::default());
    assert_eq!(e.totals.stitches, 0);
    assert_eq!(
        e.totals.yarn_m.to_bits(),
        0.0f64.to_bits(),
        "+0.0, not -0.0"
    );
    assert_eq!(e.colours[0].skeins, 0);
}

#[test]
fn the_time_is_crochet_and_finishing() {
    // The ball sample: one piece in two colours, no seams.
    let project = knit3d::fixtures::samples::ball();
    let e = yarn::estimate(&project);
    let t = &e.time;
    let y = &project.settings.yarn;
    assert!((t.crochet - (t.stitches + t.colour_changes)).abs() < 1e-9);
    assert!((t.finishing - (t.fasten_off + t.stuffing + t.sewing)).abs() < 1e-9);
    assert!((t.total - (t.crochet + t.finishing)).abs() < 1e-9);
    assert_eq!(e.totals.minutes, t.total);
    assert!(
        (t.colour_changes - e.totals.colour_changes as f64 * y.minutes_per_colour_change).abs()
            < 1e-9
    );
    assert!((t.fasten_off - project.patches.len() as f64 * y.minutes_per_piece).abs() < 1e-9);
    // Every assumption can be overridden: with all of them zero only the stitches are left.
    let mut quick = project.clone();
    quick.settings.yarn.minutes_per_colour_change = 0.0;
    quick.settings.yarn.minutes_per_piece = 0.0;
    quick.settings.yarn.stuffing_minutes_per_100_stitches = 0.0;
    quick.settings.yarn.sewing_minutes_per_cm = 0.0;
    let q = yarn::estimate(&quick);
    assert!((q.totals.minutes - t.stitches).abs() < 1e-9);
}
