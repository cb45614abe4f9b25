//! The pattern: rounds of stitches in working order, as a crocheter makes them.
//!
//! The contract every part relies on (DESIGN.md §3): round 1 is at the centre; every stitch has
//! `into` (stitches of the round below it is worked into) and `makes` (stitches it adds to its
//! own round); a patch is *workable* when every round consumes exactly what the round below
//! made, and round 1 consumes exactly what the start provides. [`check_workable`] checks it.

mod build;
mod twins;
pub mod written;

pub use build::build;
pub use twins::make_twins;
pub use written::{Terms, round_instructions};

/// The sc / inc / dec vocabulary, defined by the stitch stage below.
pub use crate::stitch::StitchKind;

use serde::{Deserialize, Serialize};

/// One stitch of a round.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stitch {
    pub kind: StitchKind,
    /// Stitches of the round below consumed (0 for stitches worked into a magic ring).
    pub into: u32,
    /// Stitches added to this round.
    pub makes: u32,
    /// Index into the project's yarn palette.
    pub colour: u16,
    /// The stitch's centre on the input surface, in millimetres (the pipeline's units).
    pub pos: [f32; 3],
}

/// One round of the spiral, in the order the stitches are made.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Round {
    pub stitches: Vec<Stitch>,
}

impl Round {
    /// Stitches this round provides to the next one.
    pub fn count(&self) -> u32 {
        self.stitches.iter().map(|s| s.makes).sum()
    }

    /// Stitches of the round below this round consumes.
    pub fn consumes(&self) -> u32 {
        self.stitches.iter().map(|s| s.into).sum()
    }
}

/// How the first round begins.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Start {
    /// Round 1 is worked into a magic ring (its stitches have `into` 0).
    MagicRing,
    /// An oval start: a foundation chain whose loops (`base`, both sides of the chain) round 1
    /// is worked into. `path` is the chain's centre line on the surface, in millimetres.
    Chain { base: u32, path: Vec<[f32; 3]> },
}

impl Start {
    /// Stitches the start provides to round 1.
    pub fn base(&self) -> u32 {
        match self {
            Start::MagicRing => 0,
            Start::Chain { base, .. } => *base,
        }
    }
}

/// The pattern of one patch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PatchPattern {
    pub name: String,
    pub start: Start,
    /// Working order: `rounds[0]` is round 1.
    pub rounds: Vec<Round>,
}

impl PatchPattern {
    pub fn stitch_count(&self) -> usize {
        self.rounds.iter().map(|r| r.stitches.len()).sum()
    }

    /// Every stitch in working order with its round and its place in the round.
    pub fn indexed_stitches(&self) -> impl Iterator<Item = (usize, usize, &Stitch)> + '_ {
        self.rounds.iter().enumerate().flat_map(|(r, round)| {
            round
                .stitches
                .iter()
                .enumerate()
                .map(move |(s, st)| (r, s, st))
        })
    }
}

/// Why a pattern cannot be crocheted.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Unworkable {
    #[error("round {round} is worked into {consumes} stitches but the {below} provides {provides}")]
    Mismatch {
        round: usize,
        consumes: u32,
        provides: u32,
        below: &'static str,
    },
    #[error(
        "round {round}, stitch {stitch}: a {kind:?} cannot be worked into {into} and make {makes}"
    )]
    BadStitch {
        round: usize,
        stitch: usize,
        kind: StitchKind,
        into: u32,
        makes: u32,
    },
    #[error("the pattern has no rounds")]
    Empty,
}

/// Checks DESIGN.md §3: every round consumes exactly what the round below (or the start)
/// provides, and every stitch's `into`/`makes` agree with its kind.
pub fn check_workable(pattern: &PatchPattern) -> Result<(), Unworkable> {
    if pattern.rounds.is_empty() {
        return Err(Unworkable::Empty);
    }
    for (r, round) in pattern.rounds.iter().enumerate() {
        for (s, st) in round.stitches.iter().enumerate() {
            let into_ok = if r == 0 {
                st.into
                    == if matches!(pattern.start, Start::MagicRing) {
                        0
                    } else {
                        st.kind.into()
                    }
            } else {
                st.into == st.kind.into()
            };
            if !into_ok || st.makes != st.kind.makes() {
                return Err(Unworkable::BadStitch {
                    round: r + 1,
                    stitch: s + 1,
                    kind: st.kind,
                    into: st.into,
                    makes: st.makes,
                });
            }
        }
        let (provides, below) = if r == 0 {
            (pattern.start.base(), "start")
        } else {
            (pattern.rounds[r - 1].count(), "round below")
        };
        if round.consumes() != provides {
            return Err(Unworkable::Mismatch {
                round: r + 1,
                consumes: round.consumes(),
                provides,
                below,
            });
        }
    }
    Ok(())
}
