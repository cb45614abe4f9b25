//! Yarn: how much of each colour a pattern uses, how many skeins to buy, how long it takes.
//!
//! * [`cm_per_stitch`] is the yarn one single crochet uses: `--yarn-cm-per-stitch` when given,
//!   else from the crocheter's swatch (`--swatch`), else from the stitch size (DESIGN.md §1:
//!   worsted sc fabric takes ≈ 12.4 cm of yarn per cm², ≈ 3.1 cm for a 5 mm × 5 mm stitch).
//! * [`estimate`] counts a whole [`Project`]: per colour (stitches, metres, skeins), per patch,
//!   and in total (stitches, metres, minutes), and the time ([`TimeEstimate`]).
//!
//! What counts: an inc is two stitches' worth of yarn and work, a dec (one sc over two) one; a
//! foundation chain (oval start) is half a stitch per chain; a tail of `settings.yarn.tail_cm`
//! at the start and the end of every patch and at every colour change (charged to the yarn
//! joined there).
//!
//! **One yarn total everywhere.** Each colour's `length_m` is what to have of it: the exact
//! figure (`exact_m`) rounded up to the whole metre. The total `yarn_m` is the sum of those, so
//! the materials list, `generate`, the follower and the JSON all add up to the same number.
//!
//! **The time** is the crochet (stitches at `stitches_per_minute`) plus every colour change
//! (`minutes_per_colour_change`: join the new yarn, and later secure or carry the old), and the
//! finishing: every piece fastened off with its ends woven in (`minutes_per_piece`), the
//! stuffing (`stuffing_minutes_per_100_stitches` of the toy's surface) and the sewing
//! (`sewing_minutes_per_cm` of seam, from the project's seams). Each figure is a setting, so a
//! crocheter who knows their pace can say so.

use serde::{Deserialize, Serialize};

use crate::pattern::{PatchPattern, Start, StitchKind};
use crate::project::{Project, Yarn};
use crate::settings::Settings;

/// Centimetres of yarn per square centimetre of worsted single crochet fabric (DESIGN.md §1:
/// 31.4 inches per square inch).
pub const CM_PER_CM2: f64 = 12.4;

/// Yarn (and time) of one foundation chain stitch, in single crochets: a chain is one loop
/// where an sc is two, so about half.
pub const CHAIN_STITCH: f64 = 0.5;

/// Where the per-stitch rate came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RateSource {
    /// `--yarn-cm-per-stitch`.
    Given,
    /// `--swatch`.
    Swatch,
    /// Derived from the stitch size.
    StitchSize,
}

/// Yarn of one colour of the palette.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColourYarn {
    /// Index into the palette (the stitches' `colour`).
    pub index: usize,
    pub name: String,
    pub rgb: [u8; 3],
    /// Stitches of the pattern in this colour (an inc is one stitch here).
    pub stitches: usize,
    /// Yarn to have: `exact_m` rounded up to the whole metre.
    pub length_m: f64,
    /// Yarn needed, tails included.
    pub exact_m: f64,
    /// Skeins of `settings.yarn.skein_m` to buy (0 for an unused colour).
    pub skeins: u32,
}

/// Yarn and time of one patch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PatchYarn {
    pub name: String,
    pub stitches: usize,
    pub colour_changes: usize,
    /// Metres of each palette colour (exact), indexed like [`YarnEstimate::colours`].
    pub length_m: Vec<f64>,
    /// All colours together (exact).
    pub yarn_m: f64,
    /// Crocheting the piece: its stitches and its colour changes.
    pub minutes: f64,
}

/// The whole project's totals.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct YarnTotals {
    pub stitches: usize,
    pub colour_changes: usize,
    /// Sum over the colours' `length_m` (each rounded up to the metre).
    pub yarn_m: f64,
    /// Sum over the colours' `exact_m`.
    pub exact_m: f64,
    /// Sum over the colours.
    pub skeins: u32,
    /// The whole time: crochet and finishing ([`TimeEstimate::total`]).
    pub minutes: f64,
}

/// How long the toy takes, in minutes, part by part (see the module doc).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeEstimate {
    /// The stitches at the crocheter's pace.
    pub stitches: f64,
    /// Every colour change.
    pub colour_changes: f64,
    /// Every piece fastened off and its ends woven in.
    pub fasten_off: f64,
    pub stuffing: f64,
    /// Sewing the pieces together along every seam.
    pub sewing: f64,
    /// The centimetres of seam sewn.
    pub seam_cm: f64,
    /// Stitches and colour changes.
    pub crochet: f64,
    /// Fastening off, stuffing and sewing.
    pub finishing: f64,
    /// Crochet and finishing.
    pub total: f64,
}

/// What [`estimate`] returns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct YarnEstimate {
    /// The rate used: yarn per single crochet.
    pub cm_per_stitch: f64,
    pub rate_source: RateSource,
    /// One entry per palette colour, in palette order.
    pub colours: Vec<ColourYarn>,
    /// One entry per patch, in project order.
    pub patches: Vec<PatchYarn>,
    pub totals: YarnTotals,
    pub time: TimeEstimate,
}

/// Yarn one single crochet uses, in centimetres, and where that figure came from.
pub fn rate(settings: &Settings) -> (f64, RateSource) {
    if let Some(cm) = settings.yarn.cm_per_stitch {
        return (cm, RateSource::Given);
    }
    if let Some(s) = settings.yarn.swatch {
        let stitches = s.stitches as f64 * s.rounds as f64;
        if stitches > 0.0 {
            return (s.cm / stitches, RateSource::Swatch);
        }
    }
    let area_cm2 = (settings.stitch_width_mm / 10.0) * (settings.row_height_mm / 10.0);
    (CM_PER_CM2 * area_cm2, RateSource::StitchSize)
}

/// Yarn one single crochet uses, in centimetres (see [`rate`]).
pub fn cm_per_stitch(settings: &Settings) -> f64 {
    rate(settings).0
}

/// Single crochets' worth of yarn and work in one stitch: sc 1, inc 2, dec 1.
pub fn stitch_units(kind: StitchKind) -> f64 {
    match kind {
        StitchKind::Sc | StitchKind::Dec => 1.0,
        StitchKind::Inc => 2.0,
    }
}

/// Counts the yarn of a project (see the module doc for what counts).
pub fn estimate(project: &Project) -> YarnEstimate {
    let seam_mm: f64 = project.seams.iter().map(|s| curve_length(&s.curve)).sum();
    let mut e = estimate_patterns(&project.patches, &project.palette, &project.settings);
    e.time = time(&e, seam_mm / 10.0, &project.settings);
    e.totals.minutes = e.time.total;
    e
}

/// The length of a seam curve (closed when its ends meet), in its own units.
fn curve_length(curve: &[[f32; 3]]) -> f64 {
    let d = |a: &[f32; 3], b: &[f32; 3]| {
        (0..3)
            .map(|k| (a[k] as f64 - b[k] as f64).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    curve.windows(2).map(|w| d(&w[0], &w[1])).sum()
}

/// The time of a project whose yarn is `e`, with `seam_cm` of seams to sew.
fn time(e: &YarnEstimate, seam_cm: f64, settings: &Settings) -> TimeEstimate {
    let y = &settings.yarn;
    let colour_changes = e.totals.colour_changes as f64 * y.minutes_per_colour_change;
    let crochet = total(e.patches.iter().map(|p| p.minutes));
    let stitches = crochet - colour_changes;
    let fasten_off = e.patches.len() as f64 * y.minutes_per_piece;
    let stuffing = e.totals.stitches as f64 / 100.0 * y.stuffing_minutes_per_100_stitches;
    let sewing = seam_cm * y.sewing_minutes_per_cm;
    let finishing = fasten_off + stuffing + sewing;
    TimeEstimate {
        stitches,
        colour_changes,
        fasten_off,
        stuffing,
        sewing,
        seam_cm,
        crochet,
        finishing,
        total: crochet + finishing,
    }
}

/// [`estimate`] for patterns not yet in a project: the crochet time only (no seams to sew,
/// nothing to stuff or fasten off is counted). Stitches whose `colour` is outside `palette`
/// get colours of their own ("colour N", grey) rather than being lost.
pub fn estimate_patterns(
    patterns: &[PatchPattern],
    palette: &[Yarn],
    settings: &Settings,
) -> YarnEstimate {
    let (cm_per_stitch, rate_source) = rate(settings);
    let tail_cm = settings.yarn.tail_cm;
    let spm = settings.yarn.stitches_per_minute;
    let used = patterns
        .iter()
        .flat_map(|p| p.rounds.iter().flat_map(|r| &r.stitches))
        .map(|s| s.colour as usize + 1)
        .max()
        .unwrap_or(0);
    let n = palette.len().max(used);

    let mut stitches_by_colour = vec![0usize; n];
    let mut patches = Vec::with_capacity(patterns.len());
    for p in patterns {
        let mut units = vec![0.0f64; n];
        let mut tails = vec![0usize; n];
        let mut stitches = 0;
        let mut changes = 0;
        let mut previous: Option<usize> = None;
        for st in p.rounds.iter().flat_map(|r| &r.stitches) {
            let c = st.colour as usize;
            match previous {
                None => tails[c] += 1,
                Some(prev) if prev != c => {
                    tails[c] += 1;
                    changes += 1;
                }
                _ => {}
            }
            previous = Some(c);
            units[c] += stitch_units(st.kind);
            stitches_by_colour[c] += 1;
            stitches += 1;
        }
        if let Some(last) = previous {
            tails[last] += 1;
            if let Start::Chain { base, .. } = &p.start {
                // The chain is made in the first stitch's yarn; its loops are worked on both
                // sides, so it has about half as many chains as loops.
                let first = p.rounds.iter().flat_map(|r| &r.stitches).next();
                let c = first.map_or(last, |s| s.colour as usize);
                units[c] += base.div_ceil(2) as f64 * CHAIN_STITCH;
            }
        }
        let length_m: Vec<f64> = (0..n)
            .map(|c| (units[c] * cm_per_stitch + tails[c] as f64 * tail_cm) / 100.0)
            .collect();
        patches.push(PatchYarn {
            name: p.name.clone(),
            stitches,
            colour_changes: changes,
            yarn_m: total(length_m.iter().copied()),
            minutes: total(units.iter().copied()) / spm
                + changes as f64 * settings.yarn.minutes_per_colour_change,
            length_m,
        });
    }

    let colours: Vec<ColourYarn> = (0..n)
        .map(|c| {
            let exact_m = total(patches.iter().map(|p| p.length_m[c]));
            let length_m = exact_m.ceil();
            let (name, rgb) = match palette.get(c) {
                Some(y) => (y.name.clone(), y.rgb),
                None => (format!("colour {}", c + 1), [128, 128, 128]),
            };
            ColourYarn {
                index: c,
                name,
                rgb,
                stitches: stitches_by_colour[c],
                length_m,
                exact_m,
                skeins: skeins(exact_m, settings.yarn.skein_m),
            }
        })
        .collect();
    let totals = YarnTotals {
        stitches: patches.iter().map(|p| p.stitches).sum(),
        colour_changes: patches.iter().map(|p| p.colour_changes).sum(),
        yarn_m: total(colours.iter().map(|c| c.length_m)),
        exact_m: total(colours.iter().map(|c| c.exact_m)),
        skeins: colours.iter().map(|c| c.skeins).sum(),
        minutes: total(patches.iter().map(|p| p.minutes)),
    };
    let crochet = totals.minutes;
    let changes = totals.colour_changes as f64 * settings.yarn.minutes_per_colour_change;
    YarnEstimate {
        cm_per_stitch,
        rate_source,
        colours,
        patches,
        totals,
        time: TimeEstimate {
            stitches: crochet - changes,
            colour_changes: changes,
            crochet,
            total: crochet,
            ..TimeEstimate::default()
        },
    }
}

/// A sum that starts at +0.0 (std's float `sum` starts at -0.0, which prints as "-0.0").
fn total(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |a, b| a + b)
}

/// Skeins of `skein_m` metres that hold `length_m`: whole skeins, at least one for any yarn.
pub fn skeins(length_m: f64, skein_m: f64) -> u32 {
    if length_m <= 0.0 || !length_m.is_finite() {
        return 0;
    }
    if skein_m <= 0.0 || !skein_m.is_finite() {
        return 1;
    }
    (length_m / skein_m).ceil().min(u32::MAX as f64) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_rate_is_about_three_cm_for_a_five_mm_stitch() {
        let s = Settings::default();
        assert!((cm_per_stitch(&s) - 3.1).abs() < 1e-9);
        assert_eq!(rate(&s).1, RateSource::StitchSize);
    }

    #[test]
    fn skeins_round_up() {
        assert_eq!(skeins(0.0, 100.0), 0);
        assert_eq!(skeins(0.1, 100.0), 1);
        assert_eq!(skeins(100.0, 100.0), 1);
        assert_eq!(skeins(100.1, 100.0), 2);
    }
}
