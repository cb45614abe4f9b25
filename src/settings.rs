//! The knobs of a run: scale, gauge, colours, yarn. Saved in the project so a pattern can
//! always say how it was made.

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// The most stitches a pattern may have: about 400 hours of crochet at 20 a minute. `generate`
/// refuses a size that would need more, and a project file holding more is refused on load.
pub const MAX_STITCHES: f64 = 500_000.0;

/// How model units become millimetres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Scale {
    /// Millimetres per model unit.
    UnitMm(f64),
    /// The longest side of the finished toy's bounding box, in millimetres.
    SizeMm(f64),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    pub scale: Scale,
    /// Width of one single crochet along its round.
    pub stitch_width_mm: f64,
    /// Height of one round.
    pub row_height_mm: f64,
    /// `None`: the start point of each patch is chosen deterministically. `Some(seed)`: at
    /// random, as the paper does, but reproducibly.
    pub seed: Option<u64>,
    /// The most yarn colours the palette may use.
    pub max_colours: usize,
    /// How colour areas are worked (`--colour-work`).
    pub colour_work: ColourWork,
    pub yarn: YarnSettings,
}

/// How the colour areas of a piece are worked (see [`crate::colour::plan`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ColourWork {
    /// Bands change at round starts; big, wide islands of paint are worked in tapestry,
    /// smaller ones (of four stitches or more) as appliqué, specks left out.
    #[default]
    Auto,
    /// Colour changes only at round starts: every round is one colour.
    Rounds,
    /// Every island of paint is worked in, carrying the unused yarn inside the piece.
    Tapestry,
    /// Every island of paint (of at least four stitches) that is not a band becomes a small
    /// flat piece of its own, sewn on where it was.
    #[serde(alias = "appliqué")]
    Applique,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct YarnSettings {
    /// Yarn used by one single crochet; `None` derives it from the stitch size (DESIGN.md §1).
    pub cm_per_stitch: Option<f64>,
    /// Tail left at every colour change and at the start and end of every patch.
    pub tail_cm: f64,
    /// Length of one skein (ball) of yarn.
    pub skein_m: f64,
    /// Working pace.
    pub stitches_per_minute: f64,
    /// Time of one colour change: joining the new yarn, and later securing or carrying the
    /// old one and weaving in its ends.
    pub minutes_per_colour_change: f64,
    /// Time to fasten off one piece and weave in its ends.
    pub minutes_per_piece: f64,
    /// Stuffing, per 100 stitches of the toy's surface.
    pub stuffing_minutes_per_100_stitches: f64,
    /// Sewing pieces together, per centimetre of seam (pinning, whip stitch through both
    /// pieces about every 5 mm).
    pub sewing_minutes_per_cm: f64,
    /// A swatch the crocheter measured: the rate when `cm_per_stitch` is not given.
    pub swatch: Option<Swatch>,
}

/// A crocheted swatch of `stitches` × `rounds` single crochet that used `cm` of yarn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Swatch {
    pub stitches: u32,
    pub rounds: u32,
    pub cm: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            scale: Scale::SizeMm(150.0),
            stitch_width_mm: 5.0,
            row_height_mm: 5.0,
            seed: None,
            max_colours: 6,
            colour_work: ColourWork::Auto,
            yarn: YarnSettings::default(),
        }
    }
}

impl Default for YarnSettings {
    fn default() -> Self {
        YarnSettings {
            cm_per_stitch: None,
            tail_cm: 15.0,
            skein_m: 100.0,
            stitches_per_minute: 20.0,
            minutes_per_colour_change: 1.0,
            minutes_per_piece: 3.0,
            stuffing_minutes_per_100_stitches: 1.5,
            sewing_minutes_per_cm: 0.5,
            swatch: None,
        }
    }
}

/// Limits that name themselves: each value `generate` takes, with the range it must lie in.
/// Outside these a run would produce nonsense ("inf sc", "4294967295 skeins") or millions of
/// stitches; the range is said in the message.
pub mod limits {
    /// `--size-mm`: 5 mm to 100 m.
    pub const SIZE_MM: (f64, f64) = (5.0, 100_000.0);
    /// `--unit-mm`: a micrometre to a kilometre per model unit.
    pub const UNIT_MM: (f64, f64) = (1e-3, 1e6);
    /// `--stitch-width-mm`, `--row-height-mm`: stitches that can be crocheted.
    pub const STITCH_MM: (f64, f64) = (0.5, 100.0);
    /// `--yarn-cm-per-stitch`.
    pub const CM_PER_STITCH: (f64, f64) = (0.05, 1000.0);
    /// `--tail-cm` (zero allowed).
    pub const TAIL_CM: (f64, f64) = (0.0, 1000.0);
    /// `--skein-m`: 10 cm to 100 km.
    pub const SKEIN_M: (f64, f64) = (0.1, 100_000.0);
    /// `--stitches-per-minute`.
    pub const PACE: (f64, f64) = (0.1, 1000.0);
    /// The time estimate's minutes per colour change, piece, 100 stitches of stuffing, cm of
    /// seam.
    pub const MINUTES: (f64, f64) = (0.0, 1000.0);
    /// `--colors`.
    pub const COLOURS: (usize, usize) = (1, 64);
    /// `--swatch` stitches and rounds.
    pub const SWATCH_COUNT: (u32, u32) = (1, 10_000);
    /// `--swatch` yarn length in cm.
    pub const SWATCH_CM: (f64, f64) = (0.01, 1e7);
}

impl Settings {
    /// Refuses values outside [`limits`] (zero, negative, non-finite, absurd), naming the
    /// option and its range.
    pub fn validate(&self) -> Result<()> {
        use limits::*;
        match self.scale {
            Scale::UnitMm(v) => within("--unit-mm", v, UNIT_MM)?,
            Scale::SizeMm(v) => within("--size-mm", v, SIZE_MM)?,
        }
        within("--stitch-width-mm", self.stitch_width_mm, STITCH_MM)?;
        within("--row-height-mm", self.row_height_mm, STITCH_MM)?;
        if let Some(c) = self.yarn.cm_per_stitch {
            within("--yarn-cm-per-stitch", c, CM_PER_STITCH)?;
        }
        if let Some(s) = self.yarn.swatch {
            let (lo, hi) = SWATCH_COUNT;
            if !(lo..=hi).contains(&s.stitches) || !(lo..=hi).contains(&s.rounds) {
                return Err(Error::Usage(format!(
                    "--swatch needs {lo} to {hi} stitches and rounds, not {} and {}",
                    s.stitches, s.rounds
                )));
            }
            within("--swatch yarn length (cm)", s.cm, SWATCH_CM)?;
        }
        within("--skein-m", self.yarn.skein_m, SKEIN_M)?;
        within("--stitches-per-minute", self.yarn.stitches_per_minute, PACE)?;
        within("--tail-cm", self.yarn.tail_cm, TAIL_CM)?;
        for (name, value) in [
            (
                "--minutes-per-colour-change",
                self.yarn.minutes_per_colour_change,
            ),
            ("--minutes-per-piece", self.yarn.minutes_per_piece),
            (
                "--stuffing-minutes-per-100-stitches",
                self.yarn.stuffing_minutes_per_100_stitches,
            ),
            ("--sewing-minutes-per-cm", self.yarn.sewing_minutes_per_cm),
        ] {
            within(name, value, MINUTES)?;
        }
        let (lo, hi) = COLOURS;
        if !(lo..=hi).contains(&self.max_colours) {
            return Err(Error::Usage(format!(
                "--colors must be from {lo} to {hi}, not {}",
                self.max_colours
            )));
        }
        Ok(())
    }
}

fn within(name: &str, value: f64, (lo, hi): (f64, f64)) -> Result<()> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Error::Usage(format!(
            "{name} must be from {lo} to {hi}, not {value}"
        )))
    }
}
