//! Wrapping analytic shapes with known answers: a hemisphere, a flat disk, a cup (a capped
//! cylinder), a peanut that must branch, an ellipse that ends in a chain.

mod support;

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use shapes::{disk, hemisphere, rings_patch};

#[path = "wrap_support/shapes.rs"]
mod shapes;

use glam::DVec3;
use knit3d::segment::Patch;
use knit3d::wrap::{Centre, Contours, wrap, wrap_pieces};

fn length(l: &[DVec3]) -> f64 {
    (0..l.len())
        .map(|i| l[i].distance(l[(i + 1) % l.len()]))
        .sum()
}

/// Each next loop runs the same way round the z axis as the boundary.
fn assert_same_turning(c: &Contours) {
    let turning = |l: &[DVec3]| {
        (0..l.len())
            .map(|i| {
                let (a, b) = (l[i], l[(i + 1) % l.len()]);
                a.x * b.y - a.y * b.x
            })
            .sum::<f64>()
    };
    let t0 = turning(&c.loops[0]).signum();
    for (k, l) in c.loops.iter().enumerate() {
        assert_eq!(turning(l).signum(), t0, "loop {k} turns the other way");
    }
}

/// Every point of loop k + 1 is about h from loop k.
fn assert_spacing(c: &Contours, h: f64, tol: f64) {
    for k in 0..c.loops.len() - 1 {
        for p in &c.loops[k + 1] {
            let d = support::distance_to_loop(*p, &c.loops[k]);
            assert!(
                (d - h).abs() <= tol * h,
                "a point of loop {} is {d:.3} from loop {k}, not {h}",
                k + 1
            );
        }
    }
}

/// Every vertex lies within about a row of some loop or the centre.
fn assert_covered(patch: &Patch, c: &Contours, h: f64) {
    let centre: Vec<DVec3> = match &c.centre {
        Centre::Point(p) => vec![*p],
        Centre::Chain(ps) => ps.clone(),
    };
    for p in &patch.positions {
        let d = c
            .loops
            .iter()
            .map(|l| support::distance_to_loop(*p, l))
            .chain(centre.iter().map(|q| q.distance(*p)))
            .fold(f64::INFINITY, f64::min);
        assert!(d <= 1.05 * h, "vertex {p} is {d:.2} from every contour");
    }
}

#[test]
fn hemisphere_contours_follow_latitude_circles() {
    let (r, h) = (50.0, 5.0);
    for edge in [1.5, 6.0] {
        let patch = hemisphere(r, edge);
        let c = wrap(&patch, h, h);
        let expected = FRAC_PI_2 * r / h;
        let n = c.loops.len() as f64;
        assert!(
            (n - expected).abs() <= 0.05 * expected,
            "edge {edge}: {n} contours, expected ≈ {expected:.1}"
        );
        // A chord of h between latitude circles is an angle of 2 asin(h / 2R).
        let step = 2.0 * (h / (2.0 * r)).asin();
        for (k, l) in c.loops.iter().enumerate() {
            let want = TAU * r * (k as f64 * step).cos();
            let rough = TAU * r * (k as f64 * h / r).cos();
            let got = length(l);
            assert!(
                (got - want).abs() <= 0.01 * TAU * r,
                "edge {edge}: loop {k} is {got:.1} long, expected {want:.1}"
            );
            assert!((got - rough).abs() <= 0.02 * TAU * r);
        }
        assert_spacing(&c, h, 0.04);
        assert_same_turning(&c);
        assert_covered(&patch, &c, h);
        match c.centre {
            Centre::Point(p) => assert!(p.distance(DVec3::new(0.0, 0.0, r)) < 0.5 * h, "{p}"),
            Centre::Chain(_) => panic!("a hemisphere ends in a magic ring"),
        }
        assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    }
}

#[test]
fn flat_disk_contours_are_offset_circles() {
    let (r, h) = (40.0, 5.0);
    for edge in [1.0, 8.0] {
        let patch = disk(r, r, edge);
        let c = wrap(&patch, h, h);
        assert_eq!(c.loops.len(), 8, "edge {edge}: R/h contours");
        // The boundary is a polygon: the rows are offsets of its mean radius.
        let b = &c.loops[0];
        let samples = 16;
        let mean_r = (0..b.len())
            .flat_map(|i| {
                let (p, q) = (b[i], b[(i + 1) % b.len()]);
                (0..samples).map(move |j| p.lerp(q, (j as f64 + 0.5) / samples as f64).length())
            })
            .sum::<f64>()
            / (b.len() * samples) as f64;
        for (k, l) in c.loops.iter().enumerate().skip(1) {
            let want = TAU * (mean_r - k as f64 * h);
            let got = length(l);
            assert!(
                (got - want).abs() <= 0.015 * want + 0.3,
                "edge {edge}: loop {k} is {got:.2} long, expected {want:.2}"
            );
        }
        assert_spacing(&c, h, 0.03);
        assert_same_turning(&c);
        assert_covered(&patch, &c, h);
        match c.centre {
            Centre::Point(p) => assert!(p.length() < 0.5 * h, "{p}"),
            Centre::Chain(ref ps) => panic!("a round disk ends in a point, not {ps:?}"),
        }
    }
}

#[test]
fn cup_wall_contours_keep_their_length() {
    // A cylinder of radius 15 and height 60 closed by a flat cap at the top, open at z = 0.
    let (r, height, h, edge): (f64, f64, f64, f64) = (15.0, 60.0, 5.0, 2.0);
    let cap_rings = (r / edge).round() as usize;
    let wall_rings = (height / edge).round() as usize;
    let patch = rings_patch(
        "cup",
        cap_rings + wall_rings,
        edge,
        DVec3::new(0.0, 0.0, height),
        |i, phi| {
            let (rad, z) = if i <= cap_rings {
                (r * i as f64 / cap_rings as f64, height)
            } else {
                (
                    r,
                    height * (1.0 - (i - cap_rings) as f64 / wall_rings as f64),
                )
            };
            DVec3::new(rad * phi.cos(), rad * phi.sin(), z)
        },
        DVec3::new(0.0, 0.0, 0.5 * height),
    );
    let c = wrap(&patch, h, h);
    let wall: Vec<&Vec<DVec3>> = c
        .loops
        .iter()
        .filter(|l| l.iter().all(|p| p.z < height - 0.5 * h))
        .collect();
    assert!(wall.len() >= 10, "{} wall contours", wall.len());
    for (k, l) in wall.iter().enumerate() {
        let got = length(l);
        assert!(
            (got - TAU * r).abs() <= 0.01 * TAU * r,
            "wall loop {k} is {got:.2} long, not {:.2}",
            TAU * r
        );
        // Level: a contour of a cylinder's wall is a circle at one height.
        let (lo, hi) = l
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.z), hi.max(p.z))
            });
        assert!(hi - lo < 0.05 * h, "wall loop {k} spans z {lo:.2}..{hi:.2}");
        assert!((lo - k as f64 * h).abs() < 0.05 * h);
    }
    assert_spacing(&c, h, 0.04);
    assert_covered(&patch, &c, h);
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
}

#[test]
fn a_peanut_splits_into_two_pieces() {
    // Two round lobes joined by a narrow waist: the contours split at the waist, and the
    // lobe not followed becomes a piece of its own, wrapped from the split to its centre.
    let (r, h) = (40.0, 5.0);
    let radius = |phi: f64| r * (0.6 + 0.4 * (2.0 * phi).cos());
    let rings = 30;
    let patch = rings_patch(
        "peanut",
        rings,
        1.5,
        DVec3::ZERO,
        |i, phi| {
            let s = i as f64 / rings as f64 * radius(phi);
            DVec3::new(s * phi.cos(), s * phi.sin(), 0.0)
        },
        DVec3::new(0.0, 0.0, -1.0),
    );
    let pieces = wrap_pieces(&patch, h, h);
    assert_eq!(pieces.len(), 2);
    let (main, lobe) = (&pieces[0], &pieces[1]);
    assert_eq!(main.parent, None);
    assert_eq!(lobe.parent, Some(0));
    assert!(
        main.contours.warnings.is_empty(),
        "{:?}",
        main.contours.warnings
    );
    // The lobes are alike: the branch holds a good part of the surface, and the two pieces
    // all of it.
    assert!(lobe.area_mm2 > 0.2 * patch.area, "{}", lobe.area_mm2);
    let sum = main.area_mm2 + lobe.area_mm2;
    assert!(
        (sum - patch.area).abs() < 0.02 * patch.area,
        "{sum} of {}",
        patch.area
    );
    // The waist is 2 × 0.2 R = 16 mm across: it closes after one or two rows. Each piece lies
    // on its own side of it beyond the split.
    let split = main.contours.loops.len() - 1;
    assert!(split >= 3, "{split}");
    let side = main.contours.loops.last().unwrap()[0].x.signum();
    for l in &main.contours.loops[4..] {
        assert!(l.iter().all(|p| p.x * side > 0.0));
    }
    for l in &lobe.contours.loops {
        assert!(l.iter().all(|p| p.x * side < 0.0));
    }
    assert!(
        lobe.contours.loops.len() >= 5,
        "{}",
        lobe.contours.loops.len()
    );
    assert_spacing(&main.contours, h, 0.05);
    assert_spacing(&lobe.contours, h, 0.05);
}

#[test]
fn an_ellipse_ends_in_a_chain_and_a_circle_in_a_point() {
    let h = 5.0;
    let c = wrap(&disk(40.0, 17.0, 1.5), h, h);
    let Centre::Chain(chain) = &c.centre else {
        panic!("an elongated patch ends in a chain, not {:?}", c.centre);
    };
    // The medial axis of the last region: along x, about ±17 mm (where the ellipse's inner
    // distance exceeds 15), on y = 0.
    let (lo, hi) = chain
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.x), hi.max(p.x))
        });
    assert!(hi - lo > 2.0 * h, "a chain {lo:.1}..{hi:.1}");
    assert!(hi - lo < 45.0, "a chain {lo:.1}..{hi:.1}");
    assert!(chain.iter().all(|p| p.y.abs() < 0.5 * h), "{chain:?}");
    assert!((lo + hi).abs() < h, "centred: {lo:.1}..{hi:.1}");
    assert_eq!(
        c.loops.len(),
        4,
        "offsets 0, 5, 10, 15 of a 17 mm half-width"
    );

    let c = wrap(&disk(30.0, 28.0, 1.5), h, h);
    assert!(matches!(c.centre, Centre::Point(_)), "{:?}", c.centre);
}

#[test]
fn degenerate_patches_do_not_panic() {
    let h = 5.0;
    // Smaller than a row: only the boundary.
    let tiny = disk(2.0, 2.0, 0.5);
    let c = wrap(&tiny, h, h);
    assert_eq!(c.loops.len(), 1);
    assert!(matches!(c.centre, Centre::Point(p) if p.length() < 1.0));
    // No boundary listed: wrapped from a pole, as a closed patch is.
    let mut closed = disk(10.0, 10.0, 2.0);
    closed.boundaries.clear();
    let c = wrap(&closed, h, h);
    assert!(!c.loops.is_empty());
    // Nothing at all.
    let mut empty = disk(10.0, 10.0, 2.0);
    empty.boundaries.clear();
    empty.triangles.clear();
    let _ = wrap(&empty, h, h);
    // Bad indices and NaNs are skipped.
    let mut bad = disk(20.0, 20.0, 2.0);
    bad.triangles.push([0, 1, 99_999]);
    bad.positions[1] = DVec3::NAN;
    bad.boundaries[0].vertices.push(123_456);
    let _ = wrap(&bad, h, h);
    // Absurd settings.
    let _ = wrap(&disk(20.0, 20.0, 2.0), 0.0, 0.0);
    let _ = wrap(&disk(20.0, 20.0, 2.0), f64::NAN, f64::NAN);
    let _ = PI;
}
