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
    let stitches = Stitches::new(pattern);
    // Every curve point's nearest stitch, once (each is a search over the whole piece).
    let nearest: Vec<Option<(usize, usize, f32)>> =
        curve.iter().map(|&q| stitches.nearest(q)).collect();
    let within = |h: &Option<(usize, usize, f32)>| h.filter(|h| h.2.sqrt() <= reach);
    let hits: Vec<(usize, usize)> = nearest
        .iter()
        .filter_map(within)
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
        .zip(&nearest)
        .filter(|(_, h)| within(h).is_some())
        .map(|(&q, _)| q)
        .collect();
    let mut c = [0.0f32; 3];
    for q in &near {
        for k in 0..3 {
            c[k] += q[k] / near.len() as f32;
        }
    }
    let (cr, cs, _) = stitches.nearest(c)?;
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

/// A piece's stitches in working order, in runs of [`Stitches::RUN`] with their bounding
/// boxes, for nearest-stitch searches that skip the runs too far away (a seam of a
/// 58k-stitch toy has hundreds of points, its pieces tens of thousands of stitches).
struct Stitches {
    /// (round, stitch, position) of every stitch, in working order.
    all: Vec<(usize, usize, [f32; 3])>,
    /// Lowest and highest corner of each run's box.
    boxes: Vec<([f32; 3], [f32; 3])>,
}

impl Stitches {
    const RUN: usize = 16;

    fn new(pattern: &PatchPattern) -> Stitches {
        let all: Vec<(usize, usize, [f32; 3])> = pattern
            .indexed_stitches()
            .map(|(r, s, st)| (r, s, st.pos))
            .collect();
        let boxes = all
            .chunks(Self::RUN)
            .map(|run| {
                run.iter().fold(
                    ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
                    |(lo, hi), (_, _, p)| {
                        (
                            [0, 1, 2].map(|k| lo[k].min(p[k])),
                            [0, 1, 2].map(|k| hi[k].max(p[k])),
                        )
                    },
                )
            })
            .collect();
        Stitches { all, boxes }
    }

    /// The stitch nearest `q` with its squared distance: the first in working order of the
    /// equally near ones (what a scan of every stitch in order finds).
    fn nearest(&self, q: [f32; 3]) -> Option<(usize, usize, f32)> {
        let box_d2 = |(lo, hi): &([f32; 3], [f32; 3])| {
            (0..3)
                .map(|k| (lo[k] - q[k]).max(q[k] - hi[k]).max(0.0).powi(2))
                .sum::<f32>()
        };
        let boxes: Vec<f32> = self.boxes.iter().map(box_d2).collect();
        let mut best: Option<(f32, usize)> = None;
        let scan = |run: usize, best: &mut Option<(f32, usize)>| {
            let first = run * Self::RUN;
            for (i, (_, _, p)) in self.all[first..].iter().take(Self::RUN).enumerate() {
                let d = dist2(*p, q);
                if best.is_none_or(|(bd, bi)| d < bd || (d == bd && first + i < bi)) {
                    *best = Some((d, first + i));
                }
            }
        };
        // The run whose box is nearest first, for a near best to start from; then every run
        // whose box is not farther than the best so far (with a margin for rounding, so that
        // an equally near earlier stitch is never skipped).
        let start = (0..boxes.len()).min_by(|&a, &b| boxes[a].total_cmp(&boxes[b]))?;
        scan(start, &mut best);
        for (run, &d_box) in boxes.iter().enumerate() {
            if run != start
                && best.is_none_or(|(d, _)| d_box <= d * (1.0 + 1e-4) + f32::MIN_POSITIVE)
            {
                scan(run, &mut best);
            }
        }
        best.map(|(d, i)| (self.all[i].0, self.all[i].1, d))
    }
}

fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;

    #[test]
    fn the_nearest_stitch_is_what_a_scan_in_order_finds() {
        let project = samples::ball();
        let pattern = &project.patches[0];
        let stitches = Stitches::new(pattern);
        let scan = |q: [f32; 3]| {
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
        // Points all round the ball and beyond it, and every stitch's own place (ties).
        let points = (0..400).map(|k| {
            let k = k as f32;
            [
                (k * 0.37).sin() * 40.0,
                (k * 0.91).cos() * 30.0,
                (k * 0.13).sin() * 60.0,
            ]
        });
        let own = pattern
            .rounds
            .iter()
            .flat_map(|r| r.stitches.iter().map(|s| s.pos));
        for q in points.chain(own) {
            assert_eq!(stitches.nearest(q), scan(q), "{q:?}");
        }
    }
}
