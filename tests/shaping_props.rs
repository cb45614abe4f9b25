//! Property: on random round pieces (surfaces of revolution, a little oval, worked from a magic
//! ring at the pole), issue #11's hard bars hold in every pattern: workable, 6 in the ring, no
//! round after round 2 changing by more than 1.3 · 2πh/w, no round mixing incs and decs, no
//! shaping that cancels itself, no column of incs (or decs) more than 4 rounds tall (the
//! issue's 3 holds on the models, tests/shaping_models.rs; a small piece shaping every third
//! stitch two rounds running, e.g. 16 → 21 → 28, can stack a fourth).

mod shaping;

use std::f64::consts::{PI, TAU};

use glam::DVec3;
use knit3d::pattern::{self, check_workable};
use knit3d::settings::Settings;
use knit3d::stitch;
use knit3d::wrap::{Centre, Contours};
use proptest::prelude::*;

/// Contours one row apart along the profile whose slope angle (from the axis outward) is a
/// smooth function of the arc length `s` from the pole: `θ(s) = π/2 · (1 - c0·s/len) + Σ ck
/// sin(k s / len)`, radius ρ' = sin θ, height z' = cos θ. Outermost first, as wrapping gives.
fn piece(len: f64, tilt: f64, harmonics: &[f64], aspect: f64, h: f64) -> Contours {
    let steps = 2000;
    let ds = len / steps as f64;
    let (mut rho, mut z) = (0.0f64, 0.0f64);
    let mut profile = vec![(0.0, 0.0)];
    for i in 0..steps {
        let s = (i as f64 + 0.5) * ds;
        let u = s / len;
        let theta = PI / 2.0 * (1.0 - tilt * u)
            + harmonics
                .iter()
                .enumerate()
                .map(|(k, c)| c * ((k + 1) as f64 * PI * u).sin())
                .sum::<f64>();
        rho += theta.sin().max(0.05) * ds;
        z += theta.cos() * ds;
        profile.push((rho, z));
    }
    let rows = (len / h).floor() as usize;
    let loops: Vec<Vec<DVec3>> = (1..=rows)
        .rev()
        .map(|k| {
            let (r, z) = profile[((k as f64 * h / ds).round() as usize).min(steps)];
            let n = ((TAU * r / 1.0).ceil() as usize).clamp(12, 400);
            (0..n)
                .map(|i| {
                    let a = TAU * i as f64 / n as f64;
                    DVec3::new(r * a.cos(), z, r * aspect * a.sin())
                })
                .collect()
        })
        .collect();
    Contours {
        loops,
        centre: Centre::Point(DVec3::ZERO),
        warnings: Vec::new(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_round_pieces_keep_the_bars(
        len in 15.0f64..120.0,
        tilt in 0.0f64..1.6,
        harmonics in prop::collection::vec(-0.4f64..0.4, 3),
        aspect in 0.75f64..1.0,
    ) {
        let s = Settings::default();
        let (w, h) = (s.stitch_width_mm, s.row_height_mm);
        let contours = piece(len, tilt, &harmonics, aspect, h);
        let mesh = stitch::stitch(&contours, w, h, s.seed);
        let p = pattern::build(&mesh, "piece");
        prop_assert!(check_workable(&p).is_ok(), "{:?}", check_workable(&p));
        let m = shaping::measure(std::slice::from_ref(&p), w, h);
        let counts: Vec<u32> = p.rounds.iter().map(|r| r.count()).collect();
        prop_assert!(m.max_change as f64 <= m.limit, "{m} {counts:?}");
        prop_assert_eq!(m.mixed.0, 0, "{} {:?}", m, counts);
        prop_assert!(m.efficiency() >= 0.97, "{m} {counts:?}");
        prop_assert!(m.column <= 3, "{m} {counts:?}");
        prop_assert_eq!(m.ring6.0, 1, "{} {:?}", m, counts);
    }
}
