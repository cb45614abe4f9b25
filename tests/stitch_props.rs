//! Property: whatever the contours — random radii (growing, shrinking, jumping), vertex
//! counts, noise, starts, directions, centres and seeds — every pattern is workable.

use std::f64::consts::TAU;

use glam::DVec3;
use knit3d::pattern::{self, check_workable};
use knit3d::settings::Settings;
use knit3d::stitch;
use knit3d::wrap::{Centre, Contours};
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct LoopSpec {
    radius: f64,
    aspect: f64,
    height: f64,
    vertices: usize,
    start: f64,
    reversed: bool,
    noise: Vec<f64>,
}

fn loop_spec() -> impl Strategy<Value = LoopSpec> {
    (
        0.01f64..120.0,
        0.2f64..1.0,
        -20.0f64..20.0,
        3usize..90,
        0.0f64..TAU,
        any::<bool>(),
        prop::collection::vec(-0.3f64..0.3, 8),
    )
        .prop_map(
            |(radius, aspect, height, vertices, start, reversed, noise)| LoopSpec {
                radius,
                aspect,
                height,
                vertices,
                start,
                reversed,
                noise,
            },
        )
}

fn make(spec: &LoopSpec) -> Vec<DVec3> {
    let mut pts: Vec<DVec3> = (0..spec.vertices)
        .map(|i| {
            let a = spec.start + TAU * i as f64 / spec.vertices as f64;
            // A wobble of up to 30 % of the radius, from a few harmonics.
            let wobble: f64 = spec
                .noise
                .iter()
                .enumerate()
                .map(|(k, c)| c * ((k + 1) as f64 * a + k as f64).sin() / 2.0)
                .sum();
            let r = spec.radius * (1.0 + wobble);
            DVec3::new(r * a.cos(), spec.height, r * spec.aspect * a.sin())
        })
        .collect();
    if spec.reversed {
        pts.reverse();
    }
    pts
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn every_pattern_is_workable(
        specs in prop::collection::vec(loop_spec(), 0..14),
        chain in prop::option::of((1.0f64..80.0, 0.0f64..TAU)),
        seed in prop::option::of(any::<u64>()),
        width in 0.5f64..12.0,
    ) {
        let loops: Vec<Vec<DVec3>> = specs.iter().map(make).collect();
        let centre = match chain {
            Some((len, angle)) => {
                let d = DVec3::new(angle.cos(), 0.0, angle.sin()) * len / 2.0;
                Centre::Chain(vec![-d, DVec3::ZERO, d])
            }
            None => Centre::Point(DVec3::ZERO),
        };
        let contours = Contours { loops, centre, warnings: Vec::new() };
        let settings = Settings { stitch_width_mm: width, seed, ..Settings::default() };
        let mesh = stitch::stitch(&contours, settings.stitch_width_mm, settings.row_height_mm, settings.seed);
        let p = pattern::build(&mesh, "random");
        prop_assert!(check_workable(&p).is_ok(), "{:?}", check_workable(&p));
        // Every stitch sits at a finite place, and the stitch mesh agrees with the pattern.
        for (round, r) in mesh.rounds.iter().zip(&p.rounds) {
            prop_assert_eq!(round.points.len() as u32, r.count());
            prop_assert!(r.stitches.iter().all(|s| s.pos.iter().all(|c| c.is_finite())));
        }
    }
}
