//! Where things are on a piece, in the words a pattern uses: a piece's name as a crocheter
//! reads it, and the rounds and stitch a seam runs over. Shared by the written pattern and
//! the finishing steps (so neither imports the other).

use crate::pattern::PatchPattern;

/// How a piece name reads in a pattern: `left_arm` → `Left arm`.
pub fn display_name(name: &str) -> String {
    let spaced = name.replace(['_', '-'], " ");
    let mut chars = spaced.trim().chars();
    match chars.next() {
        Some(c) => c.to_uppercase().chain(chars).collect(),
        None => "Piece".into(),
    }
}

/// Where a seam lies on one piece.
#[derive(Clone, Debug, PartialEq)]
pub struct SeamSpan {
    /// 1-based rounds the seam crosses.
    pub first_round: usize,
    pub last_round: usize,
    /// The seam runs along the piece's last round (it is the piece's open edge).
    pub along_last_round: bool,
    /// The stitch nearest the middle of the seam: (1-based round, 1-based stitch).
    pub centre: (usize, usize),
}

/// Finds the rounds of `pattern` whose stitches lie nearest the seam `curve` (millimetres).
/// Curve points farther than `reach` from every stitch are ignored (they are off this piece).
/// Returns `None` when no curve point is near the piece.
pub fn seam_span(pattern: &PatchPattern, curve: &[[f32; 3]], reach: f32) -> Option<SeamSpan> {
    let nearest = |q: [f32; 3]| -> Option<(usize, usize, f32)> {
        let mut best: Option<(usize, usize, f32)> = None;
        for (r, round) in pattern.rounds.iter().enumerate() {
            for (s, st) in round.stitches.iter().enumerate() {
                let d = dist2(st.pos, q);
                if best.is_none_or(|b| d < b.2) {
                    best = Some((r, s, d));
                }
            }
        }
        best
    };
    let hits: Vec<(usize, usize)> = curve
        .iter()
        .filter_map(|&q| nearest(q))
        .filter(|h| h.2.sqrt() <= reach)
        .map(|h| (h.0, h.1))
        .collect();
    if hits.is_empty() {
        return None;
    }
    let last = pattern.rounds.len() - 1;
    let on_last = hits.iter().filter(|h| h.0 + 1 >= last).count();
    // The seam's middle: the hit nearest the centroid of the near curve points.
    let near: Vec<[f32; 3]> = curve
        .iter()
        .copied()
        .filter(|&q| nearest(q).is_some_and(|h| h.2.sqrt() <= reach))
        .collect();
    let mut c = [0.0f32; 3];
    for q in &near {
        for k in 0..3 {
            c[k] += q[k] / near.len() as f32;
        }
    }
    let (cr, cs, _) = nearest(c)?;
    // Round spread: ignore the outermost tenth on each side so one stray point does not widen it.
    let mut rounds: Vec<usize> = hits.iter().map(|h| h.0).collect();
    rounds.sort_unstable();
    let trim = rounds.len() / 10;
    Some(SeamSpan {
        first_round: rounds[trim] + 1,
        last_round: rounds[rounds.len() - 1 - trim] + 1,
        along_last_round: on_last * 10 >= hits.len() * 8,
        centre: (cr + 1, cs + 1),
    })
}

fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}
