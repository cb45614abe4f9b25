//! The knobs of a run: scale, gauge, colours, yarn. Saved in the project so a pattern can
//! always say how it was made.

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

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
    pub yarn: YarnSettings,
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
            swatch: None,
        }
    }
}

impl Settings {
    /// Refuses zero, negative and non-finite values, naming the option.
    pub fn validate(&self) -> Result<()> {
        let (scale_name, scale) = match self.scale {
            Scale::UnitMm(v) => ("--unit-mm", v),
            Scale::SizeMm(v) => ("--size-mm", v),
        };
        positive(scale_name, scale)?;
        positive("--stitch-width-mm", self.stitch_width_mm)?;
        positive("--row-height-mm", self.row_height_mm)?;
        if let Some(c) = self.yarn.cm_per_stitch {
            positive("--yarn-cm-per-stitch", c)?;
        }
        if let Some(s) = self.yarn.swatch {
            if s.stitches == 0 || s.rounds == 0 {
                return Err(Error::Usage(
                    "--swatch needs at least one stitch and one round".into(),
                ));
            }
            positive("--swatch yarn length", s.cm)?;
        }
        positive("--skein-m", self.yarn.skein_m)?;
        positive("--stitches-per-minute", self.yarn.stitches_per_minute)?;
        if !(self.yarn.tail_cm.is_finite() && self.yarn.tail_cm >= 0.0) {
            return Err(Error::Usage(format!(
                "--tail-cm must be zero or a positive number, not {}",
                self.yarn.tail_cm
            )));
        }
        if self.max_colours == 0 {
            return Err(Error::Usage("--colors must be at least 1".into()));
        }
        // A stitch smaller than a tenth of a millimetre or a toy bigger than 100 m would
        // produce millions of stitches: refuse rather than run out of memory.
        if self.stitch_width_mm < 0.5 || self.row_height_mm < 0.5 {
            return Err(Error::Usage(
                "stitches smaller than 0.5 mm cannot be crocheted: use a larger --stitch-width-mm / --row-height-mm".into(),
            ));
        }
        Ok(())
    }
}

fn positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::Usage(format!(
            "{name} must be a positive number, not {value}"
        )))
    }
}
