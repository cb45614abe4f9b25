//! Small synthetic projects with known answers, built in code: for tests, examples and docs of
//! the exporters, independent of the pipeline stages that make real projects.
//!
//! * [`ball`]: a head (magic ring, 6 12 18 24 24 24 18 12 6, two colours, a stripe that starts
//!   mid-round) and an ear (a cup: 6 12 12 12) sewn onto the head's side around rounds 4–6.
//! * [`oval`]: one patch started on a foundation chain (base 10: ch 6) in a single colour.

use std::f32::consts::{PI, TAU};

use crate::pattern::{PatchPattern, Round, Start, Stitch, StitchKind};
use crate::project::{self, ModelInfo, Project, Seam, Yarn};
use crate::settings::Settings;

/// A round of `kinds`, worked into the round below (or a magic ring), at `positions`.
fn round(kinds: &[StitchKind], magic_ring: bool, colour: impl Fn(usize) -> u16) -> Round {
    Round {
        stitches: kinds
            .iter()
            .enumerate()
            .map(|(i, &kind)| Stitch {
                kind,
                into: if magic_ring { 0 } else { kind.into() },
                makes: kind.makes(),
                colour: colour(i),
                pos: [0.0; 3],
            })
            .collect(),
    }
}

/// Kinds that take a round of `below` stitches to `above` (increases or decreases spread
/// evenly, the shaping stitch last in each repeat).
pub fn shaping(below: u32, above: u32) -> Vec<StitchKind> {
    use StitchKind::{Dec, Inc, Sc};
    let mut out = Vec::new();
    if above == below {
        out.resize(below as usize, Sc);
    } else if above > below {
        let incs = (above - below).min(below);
        // `incs` groups of `below` stitches, each ending with an inc.
        let mut done = 0;
        for g in 0..incs {
            let end = (below * (g + 1)) / incs;
            out.extend(std::iter::repeat_n(Sc, (end - done - 1) as usize));
            out.push(Inc);
            done = end;
        }
    } else {
        let decs = (below - above).min(below / 2);
        let mut done = 0;
        for g in 0..decs {
            let end = (below * (g + 1)) / decs;
            out.extend(std::iter::repeat_n(Sc, (end - done - 2) as usize));
            out.push(Dec);
            done = end;
        }
    }
    out
}

/// Lays each round's stitches on a ring: round `r` gets its centre and radius from `ring(r)`,
/// an axis frame `(u, v)` spanning the ring's plane; the first stitch at angle 0, the others in
/// working order (counter-clockwise about `u × v`).
fn lay(rounds: &mut [Round], ring: impl Fn(usize) -> ([f32; 3], f32), u: [f32; 3], v: [f32; 3]) {
    for (r, round) in rounds.iter_mut().enumerate() {
        let (c, radius) = ring(r);
        let n = round.stitches.len() as f32;
        for (i, s) in round.stitches.iter_mut().enumerate() {
            let a = TAU * (i as f32 + 0.5) / n;
            let (sa, ca) = a.sin_cos();
            s.pos = [0, 1, 2].map(|k| c[k] + radius * (ca * u[k] + sa * v[k]));
        }
    }
}

fn project(patches: Vec<PatchPattern>, seams: Vec<Seam>, palette: Vec<Yarn>) -> Project {
    Project {
        format: project::FORMAT.to_string(),
        version: project::VERSION,
        settings: Settings::default(),
        model: ModelInfo {
            path: "sample.obj".into(),
            sha256: "0".repeat(64),
            vertices: 0,
            faces: 0,
            seams: None,
        },
        model_unit_mm: 10.0,
        patches,
        seams,
        palette,
        warnings: Vec::new(),
        timings: Vec::new(),
        stuffed: None,
    }
}

/// The head's radius in millimetres: its widest round (24 sc of 5 mm) is its equator.
pub const BALL_RADIUS_MM: f32 = 24.0 * 5.0 / TAU;

/// A ball (head) and an ear sewn on its side. Head: rounds 6 12 18 24 24 24 18 12 6 from a
/// magic ring at the bottom (−z) to the top; rounds 1–4 cream, round 5 brown from its 7th
/// stitch on, rounds 6–9 brown. Ear: 6 12 12 12, cream, a cup whose open last round touches the
/// head's equator on the +x side. One seam: the ear's last round on the head.
pub fn ball() -> Project {
    let counts = [6u32, 12, 18, 24, 24, 24, 18, 12, 6];
    let mut rounds = Vec::new();
    let mut below = 0;
    for (r, &n) in counts.iter().enumerate() {
        let kinds = if r == 0 {
            vec![StitchKind::Sc; n as usize]
        } else {
            shaping(below, n)
        };
        let colour = move |i: usize| match r {
            0..=3 => 0,
            4 if i < 6 => 0,
            _ => 1,
        };
        rounds.push(round(&kinds, r == 0, colour));
        below = n;
    }
    let radius = BALL_RADIUS_MM;
    let rows = counts.len() as f32;
    lay(
        &mut rounds,
        |r| {
            let polar = PI * (r as f32 + 0.5) / rows;
            ([0.0, 0.0, -radius * polar.cos()], radius * polar.sin())
        },
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    );
    let head = PatchPattern {
        name: "head".into(),
        start: Start::MagicRing,
        rounds,
    };

    // The ear: a small cup on the +x side, its axis along x, its rim on the head's surface.
    let ear_counts = [6u32, 12, 12, 12];
    let mut ear_rounds = Vec::new();
    let mut below = 0;
    for (r, &n) in ear_counts.iter().enumerate() {
        let kinds = if r == 0 {
            vec![StitchKind::Sc; n as usize]
        } else {
            shaping(below, n)
        };
        ear_rounds.push(round(&kinds, r == 0, |_| 0));
        below = n;
    }
    let rim = 12.0 * 5.0 / TAU; // the ear's widest round, ≈ 9.5 mm
    let rim_x = (radius * radius - rim * rim).sqrt();
    lay(
        &mut ear_rounds,
        |r| {
            let t = (r as f32 + 0.5) / ear_counts.len() as f32;
            let ring = rim * (t * PI / 2.0).sin().max(0.35);
            ([rim_x + 12.0 * (1.0 - t), 0.0, 0.0], ring)
        },
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    );
    let seam_curve: Vec<[f32; 3]> = (0..24)
        .map(|i| {
            let a = TAU * i as f32 / 24.0;
            [rim_x, rim * a.cos(), rim * a.sin()]
        })
        .collect();
    let ear = PatchPattern {
        name: "ear".into(),
        start: Start::MagicRing,
        rounds: ear_rounds,
    };
    project(
        vec![head, ear],
        vec![Seam {
            patches: ["ear".into(), "head".into()],
            curve: seam_curve,
        }],
        vec![
            Yarn {
                name: "cream".into(),
                rgb: [245, 235, 215],
            },
            Yarn {
                name: "brown".into(),
                rgb: [120, 75, 40],
            },
        ],
    )
}

/// An oval started on a foundation chain: ch 6 (base 10 loops, both sides); round 1 is
/// `inc, sc 3, inc, inc, sc 3, inc (14)`, round 2 `sc in each st around (14)`, round 3
/// `[sc 6, inc] x2 (16)`. Laid flat in the z = 0 plane as ellipses around the chain.
pub fn oval() -> Project {
    use StitchKind::{Inc, Sc};
    let r1 = [Inc, Sc, Sc, Sc, Inc, Inc, Sc, Sc, Sc, Inc];
    let mut rounds = vec![
        round(&r1, false, |_| 0),
        round(&[Sc; 14], false, |_| 0),
        round(&shaping(14, 16), false, |_| 0),
    ];
    for (r, round) in rounds.iter_mut().enumerate() {
        let n = round.stitches.len() as f32;
        let (a, b) = (12.5 + 5.0 * r as f32, 2.5 + 5.0 * r as f32);
        for (i, s) in round.stitches.iter_mut().enumerate() {
            let t = TAU * (i as f32 + 0.5) / n;
            s.pos = [a * t.cos(), b * t.sin(), 0.0];
        }
    }
    let path = (0..6).map(|i| [-12.5 + 5.0 * i as f32, 0.0, 0.0]).collect();
    project(
        vec![PatchPattern {
            name: "sole".into(),
            start: Start::Chain { base: 10, path },
            rounds,
        }],
        Vec::new(),
        vec![Yarn {
            name: "grey".into(),
            rgb: [128, 128, 128],
        }],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::check_workable;

    #[test]
    fn the_samples_are_workable() {
        for p in ball().patches.iter().chain(&oval().patches) {
            check_workable(p).unwrap_or_else(|e| panic!("{}: {e}", p.name));
        }
        let counts: Vec<u32> = ball().patches[0].rounds.iter().map(|r| r.count()).collect();
        assert_eq!(counts, [6, 12, 18, 24, 24, 24, 18, 12, 6]);
    }
}
