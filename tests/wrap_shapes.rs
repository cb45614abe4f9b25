//! Wrapping analytic shapes with known answers: a hemisphere, a flat disk, a cup (a capped
//! cylinder), a peanut that must branch, an ellipse that ends in a chain.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::DVec3;
use knit3d::segment::{Boundary, Patch, Topology};
use knit3d::settings::Settings;
use knit3d::wrap::{Centre, Contours, wrap, wrap_with_branches};

/// A disk-like surface made of rings around a centre point: `ring(i, φ)` is the point of ring
/// `i` (1..=rings) at angle φ, ring 0 the centre. Ring `i` gets about `perimeter / edge` points.
/// Triangles face away from `inside`.
fn rings_patch(
    name: &str,
    rings: usize,
    edge: f64,
    centre: DVec3,
    ring: impl Fn(usize, f64) -> DVec3,
    inside: DVec3,
) -> Patch {
    let mut positions = vec![centre];
    let mut ring_idx: Vec<Vec<u32>> = vec![vec![0]];
    for i in 1..=rings {
        // Estimate the ring's perimeter from a fine sampling.
        let fine: Vec<DVec3> = (0..256).map(|k| ring(i, k as f64 / 256.0 * TAU)).collect();
        let perimeter: f64 = (0..256)
            .map(|k| fine[k].distance(fine[(k + 1) % 256]))
            .sum();
        let m = ((perimeter / edge).round() as usize).max(6);
        let offset = if i % 2 == 0 { 0.5 } else { 0.0 };
        let idx: Vec<u32> = (0..m)
            .map(|k| {
                positions.push(ring(i, (k as f64 + offset) / m as f64 * TAU));
                (positions.len() - 1) as u32
            })
            .collect();
        ring_idx.push(idx);
    }
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    for i in 0..rings {
        let (a, b) = (&ring_idx[i], &ring_idx[i + 1]);
        if a.len() == 1 {
            for k in 0..b.len() {
                triangles.push([a[0], b[k], b[(k + 1) % b.len()]]);
            }
            continue;
        }
        // Zip two rings together by angle.
        let (na, nb) = (a.len(), b.len());
        let (mut ia, mut ib) = (0, 0);
        while ia < na || ib < nb {
            let fa = (ia + 1) as f64 / na as f64;
            let fb = (ib + 1) as f64 / nb as f64;
            if ib == nb || (ia < na && fa < fb) {
                triangles.push([a[ia % na], a[(ia + 1) % na], b[ib % nb]]);
                ia += 1;
            } else {
                triangles.push([a[ia % na], b[(ib + 1) % nb], b[ib % nb]]);
                ib += 1;
            }
        }
    }
    // Face away from `inside`.
    for t in &mut triangles {
        let [p, q, r] = t.map(|v| positions[v as usize]);
        let n = (q - p).cross(r - p);
        if n.dot((p + q + r) / 3.0 - inside) < 0.0 {
            t.swap(1, 2);
        }
    }
    patch(name, positions, triangles)
}

/// A patch from triangles, its outer boundary found from the edges with one triangle.
fn patch(name: &str, positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Patch {
    use std::collections::{HashMap, HashSet};
    let directed: HashSet<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    let next: HashMap<u32, u32> = directed
        .iter()
        .filter(|(a, b)| !directed.contains(&(*b, *a)))
        .map(|&(a, b)| (a, b))
        .collect();
    let start = *next.keys().min().expect("a boundary");
    let mut vertices = vec![start];
    let mut v = next[&start];
    while v != start {
        vertices.push(v);
        v = next[&v];
    }
    let length = (0..vertices.len())
        .map(|i| {
            positions[vertices[i] as usize]
                .distance(positions[vertices[(i + 1) % vertices.len()] as usize])
        })
        .sum();
    let area = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    Patch {
        name: name.into(),
        source_face: vec![None; triangles.len()],
        faces: triangles.len(),
        positions,
        triangles,
        boundaries: vec![Boundary {
            vertices,
            length,
            neighbour: None,
        }],
        euler: 1,
        topology: Topology::Disk,
        area,
    }
}

fn settings(h: f64) -> Settings {
    Settings {
        row_height_mm: h,
        stitch_width_mm: h,
        ..Settings::default()
    }
}

fn length(l: &[DVec3]) -> f64 {
    (0..l.len())
        .map(|i| l[i].distance(l[(i + 1) % l.len()]))
        .sum()
}

fn distance_to_loop(p: DVec3, l: &[DVec3]) -> f64 {
    (0..l.len())
        .map(|i| {
            let (a, b) = (l[i], l[(i + 1) % l.len()]);
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
            (a + ab * t).distance(p)
        })
        .fold(f64::INFINITY, f64::min)
}

fn hemisphere(r: f64, edge: f64) -> Patch {
    let rings = ((FRAC_PI_2 * r / edge).round() as usize).max(2);
    rings_patch(
        "hemisphere",
        rings,
        edge,
        DVec3::new(0.0, 0.0, r),
        |i, phi| {
            let theta = i as f64 / rings as f64 * FRAC_PI_2;
            DVec3::new(
                r * theta.sin() * phi.cos(),
                r * theta.sin() * phi.sin(),
                r * theta.cos(),
            )
        },
        DVec3::ZERO,
    )
}

fn disk(a: f64, b: f64, edge: f64) -> Patch {
    let rings = ((a.max(b) / edge).round() as usize).max(2);
    rings_patch(
        "disk",
        rings,
        edge,
        DVec3::ZERO,
        |i, phi| {
            let s = i as f64 / rings as f64;
            DVec3::new(a * s * phi.cos(), b * s * phi.sin(), 0.0)
        },
        DVec3::new(0.0, 0.0, -1.0),
    )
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
            let d = distance_to_loop(*p, &c.loops[k]);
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
            .map(|l| distance_to_loop(*p, l))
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
        let c = wrap(&patch, &settings(h));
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
        let c = wrap(&patch, &settings(h));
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
    let c = wrap(&patch, &settings(h));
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
fn a_peanut_branches_and_warns() {
    // Two round lobes joined by a narrow waist: the contours split at the waist.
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
    let (c, branches) = wrap_with_branches(&patch, &settings(h));
    assert_eq!(branches.len(), 1, "{branches:?}");
    let b = &branches[0];
    // The lobes are alike: the capped one holds a good part of the surface.
    assert!(b.area_mm2 > 0.2 * patch.area, "{b:?}");
    let w = c.warnings.first().expect("a branch warning");
    assert_eq!(w.patch.as_deref(), Some("peanut"));
    let round = w.round.expect("the round of the branch") as usize;
    assert_eq!(round, c.loops.len() - b.contour + 1);
    assert!(w.message.contains("seam"), "{}", w.message);
    // The waist is 2 × 0.2 R = 16 mm across: it closes after one or two rows.
    assert!(
        (1..=3).contains(&b.contour),
        "split at contour {}",
        b.contour
    );
    // The kept lobe is wrapped on one side of the waist.
    let side = c.loops[b.contour][0].x.signum();
    for l in &c.loops[b.contour..] {
        assert!(l.iter().all(|p| p.x * side > 0.0));
    }
    assert_spacing(&c, h, 0.05);
}

#[test]
fn an_ellipse_ends_in_a_chain_and_a_circle_in_a_point() {
    let h = 5.0;
    let c = wrap(&disk(40.0, 17.0, 1.5), &settings(h));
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

    let c = wrap(&disk(30.0, 28.0, 1.5), &settings(h));
    assert!(matches!(c.centre, Centre::Point(_)), "{:?}", c.centre);
}

#[test]
fn degenerate_patches_do_not_panic() {
    let h = 5.0;
    // Smaller than a row: only the boundary.
    let tiny = disk(2.0, 2.0, 0.5);
    let c = wrap(&tiny, &settings(h));
    assert_eq!(c.loops.len(), 1);
    assert!(matches!(c.centre, Centre::Point(p) if p.length() < 1.0));
    // No boundary at all.
    let mut closed = disk(10.0, 10.0, 2.0);
    closed.boundaries.clear();
    let c = wrap(&closed, &settings(h));
    assert!(c.loops.is_empty() && !c.warnings.is_empty());
    // Bad indices and NaNs are skipped.
    let mut bad = disk(20.0, 20.0, 2.0);
    bad.triangles.push([0, 1, 99_999]);
    bad.positions[1] = DVec3::NAN;
    bad.boundaries[0].vertices.push(123_456);
    let _ = wrap(&bad, &settings(h));
    // Absurd settings.
    let _ = wrap(&disk(20.0, 20.0, 2.0), &settings(0.0));
    let _ = wrap(&disk(20.0, 20.0, 2.0), &settings(f64::NAN));
    let _ = PI;
}
