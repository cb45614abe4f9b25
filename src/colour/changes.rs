//! Where the yarn changes in a pattern, in working order.

use serde::{Deserialize, Serialize};

use crate::pattern::PatchPattern;

/// Where the yarn changes: stitch `stitch` of round `round` is the first in yarn `to`.
/// `round` and `stitch` are 1-based, as a crocheter counts ("Rnd 3, st 5: change to pink");
/// index `pattern.rounds[round - 1].stitches[stitch - 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ColourChange {
    pub round: usize,
    pub stitch: usize,
    pub from: u16,
    pub to: u16,
}

/// Where the yarn changes in `pattern`, in working order (the spiral runs on from one round
/// into the next, so a change at the first stitch of a round counts too).
pub fn changes(pattern: &PatchPattern) -> Vec<ColourChange> {
    let mut out = Vec::new();
    let mut previous: Option<u16> = None;
    for (r, round) in pattern.rounds.iter().enumerate() {
        for (s, st) in round.stitches.iter().enumerate() {
            if let Some(from) = previous
                && from != st.colour
            {
                out.push(ColourChange {
                    round: r + 1,
                    stitch: s + 1,
                    from,
                    to: st.colour,
                });
            }
            previous = Some(st.colour);
        }
    }
    out
}
