//! The vocabulary of the stitches that carry the shape: sc, inc and dec. It lives in the stitch
//! stage, the lowest one that uses it (linking neighbouring rounds); `pattern` and everything
//! above re-use it (`crate::pattern::StitchKind` is the same type).

use serde::{Deserialize, Serialize};

/// The three stitches that carry the shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StitchKind {
    /// Single crochet: one stitch into one stitch. Chart symbol X.
    Sc,
    /// Increase: two sc into the same stitch. Chart symbol V.
    Inc,
    /// Decrease (sc2tog): one sc over two stitches. Chart symbol Λ.
    Dec,
}

impl StitchKind {
    /// Stitches of the round below this stitch is worked into (outside round 1).
    pub fn into(self) -> u32 {
        match self {
            StitchKind::Sc | StitchKind::Inc => 1,
            StitchKind::Dec => 2,
        }
    }

    /// Stitches this stitch adds to its own round.
    pub fn makes(self) -> u32 {
        match self {
            StitchKind::Sc | StitchKind::Dec => 1,
            StitchKind::Inc => 2,
        }
    }

    /// The Japanese chart symbol.
    pub fn symbol(self) -> char {
        match self {
            StitchKind::Sc => 'X',
            StitchKind::Inc => 'V',
            StitchKind::Dec => 'Λ',
        }
    }

    /// The chart symbol for terminals and files without Λ.
    pub fn ascii_symbol(self) -> char {
        match self {
            StitchKind::Sc => 'X',
            StitchKind::Inc => 'V',
            StitchKind::Dec => 'A',
        }
    }
}
