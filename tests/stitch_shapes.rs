//! Stitches on analytic shapes with known answers: contours made here in the test (the wrapping
//! stage is tested on its own), so these check resampling, linking and working order alone.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::DVec3;
use knit3d::pattern::{self, PatchPattern, Start, StitchKind, check_workable};
use knit3d::settings::Settings;
use knit3d::stitch::{self, StitchMesh};
use knit3d::wrap::{Centre, Contours};

const W: f64 = 5.0;

fn settings() -> Settings {
    Settings {
        stitch_width_mm: W,
        row_height_mm: W,
        ..Settings::default()
    }
}

/// A circle of `radius` at height `y` around the Y axis, `n` vertices, starting at angle
/// `start`, counter-clockwise seen from +Y when `ccw`.
fn circle(radius: f64, y: f64, n: usize, start: f64, ccw: bool) -> Vec<DVec3> {
    (0..n)
        .map(|i| {
            let a = start + TAU * i as f64 / n as f64 * if ccw { -1.0 } else { 1.0 };
            DVec3::new(radius * a.cos(), y, radius * a.sin())
        })
        .collect()
}

fn contours(loops: Vec<Vec<DVec3>>, centre: Centre) -> Contours {
    Contours {
        loops,
        centre,
        warnings: Vec::new(),
    }
}

/// Contours of a flat disk of radius `r`: circles every `h` from the rim in, the last one at
/// least h/2 from the centre.
fn disk(r: f64, h: f64) -> Contours {
    let mut loops = Vec::new();
    let mut k = 0;
    while r - k as f64 * h >= 0.5 * h {
        // Vertex counts and starts vary, as marching triangles would give them.
        loops.push(circle(
            r - k as f64 * h,
            0.0,
            40 + 7 * k,
            0.3 * k as f64,
            true,
        ));
        k += 1;
    }
    contours(loops, Centre::Point(DVec3::ZERO))
}

/// A hemisphere of radius `r` open at its equator (y = 0), pole at +Y: latitude circles every
/// `h` of arc from the equator up.
fn hemisphere(r: f64, h: f64) -> Contours {
    let mut loops = Vec::new();
    let mut k = 0;
    loop {
        let polar = FRAC_PI_2 - k as f64 * h / r;
        if polar * r < 0.5 * h {
            break;
        }
        loops.push(circle(
            r * polar.sin(),
            r * polar.cos(),
            64,
            1.1 * k as f64,
            k % 2 == 0,
        ));
        k += 1;
    }
    contours(loops, Centre::Point(DVec3::new(0.0, r, 0.0)))
}

fn run(c: &Contours) -> (StitchMesh, PatchPattern) {
    let mesh = stitch::stitch(
        c,
        settings().stitch_width_mm,
        settings().row_height_mm,
        settings().seed,
    );
    let pattern = pattern::build(&mesh, "test");
    check_workable(&pattern).unwrap_or_else(|e| panic!("unworkable: {e}"));
    (mesh, pattern)
}

fn counts(p: &PatchPattern) -> Vec<u32> {
    p.rounds.iter().map(|r| r.count()).collect()
}

fn kinds(p: &PatchPattern, r: usize, k: StitchKind) -> usize {
    p.rounds[r].stitches.iter().filter(|s| s.kind == k).count()
}

fn pos(p: [f32; 3]) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

#[test]
fn a_flat_disk_grows_by_six_a_round() {
    let r = 60.0;
    let (mesh, p) = run(&disk(r, W));
    let c = counts(&p);
    assert_eq!(p.start, Start::MagicRing);
    assert_eq!(c[0], 6, "{c:?}");
    let rounds = c.len();
    assert_eq!(rounds, 12);
    let growth = (c[rounds - 1] - c[0]) as f64 / (rounds - 1) as f64;
    let expected = TAU * W / W;
    eprintln!("disk counts {c:?}: {growth:.2} per round (2πh/w = {expected:.2})");
    assert!((growth - expected).abs() < 0.3, "{growth}");
    for round in 1..rounds {
        // Only increases on a flat disk, exactly as many as the round grows.
        assert_eq!(kinds(&p, round, StitchKind::Dec), 0);
        assert_eq!(
            kinds(&p, round, StitchKind::Inc) as u32,
            c[round] - c[round - 1]
        );
    }
    // The outer round lies on the rim: 2πR/w stitches.
    assert_eq!(c[rounds - 1] as f64, (TAU * r / W).round());
    assert_eq!(mesh.rounds.last().unwrap().contour, Some(0));
}

/// Angles (around +Y) of the increases of a round.
fn inc_angles(p: &PatchPattern, r: usize) -> Vec<f64> {
    p.rounds[r]
        .stitches
        .iter()
        .filter(|s| s.kind == StitchKind::Inc)
        .map(|s| {
            let q = pos(s.pos);
            q.z.atan2(q.x)
        })
        .collect()
}

fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

#[test]
fn disk_increases_are_even_and_staggered() {
    let (_, p) = run(&disk(80.0, W));
    let mut stacking = Vec::new();
    for r in 2..p.rounds.len() {
        let here = inc_angles(&p, r);
        let below = inc_angles(&p, r - 1);
        // Even: consecutive increases of a round are about a sixth of a turn apart.
        let mut sorted = here.clone();
        sorted.sort_by(f64::total_cmp);
        let gaps: Vec<f64> = (0..sorted.len())
            .map(|i| angle_gap(sorted[(i + 1) % sorted.len()], sorted[i]))
            .collect();
        let period = TAU / here.len() as f64;
        for g in &gaps {
            assert!(
                (g - period).abs() < 0.5 * period,
                "round {}: gaps {gaps:?}",
                r + 1
            );
        }
        // Staggered: an increase does not sit right above one of the round below.
        for &a in &here {
            let nearest = below
                .iter()
                .map(|&b| angle_gap(a, b))
                .fold(f64::INFINITY, f64::min);
            stacking.push(nearest / period);
        }
    }
    let mean = stacking.iter().sum::<f64>() / stacking.len() as f64;
    eprintln!("mean offset of an inc from the nearest inc below: {mean:.2} of the spacing");
    assert!(mean > 0.3, "{mean}");
}

#[test]
fn a_hemisphere_has_its_equator_round() {
    let r = 40.0;
    let (mesh, p) = run(&hemisphere(r, W));
    let c = counts(&p);
    let equator = *c.last().unwrap() as f64;
    let expected = TAU * r / W;
    eprintln!("hemisphere counts {c:?}: equator {equator} vs 2πR/w = {expected:.2}");
    assert!((equator - expected).abs() / expected < 0.05);
    let rounds_expected = FRAC_PI_2 * r / W;
    assert!((p.rounds.len() as f64 - rounds_expected).abs() <= 1.0);
    // A sphere's cap only increases, and fewer per round towards the equator.
    let first_half: u32 = (1..c.len() / 2).map(|i| c[i] - c[i - 1]).sum();
    let second_half: u32 = (c.len() / 2..c.len()).map(|i| c[i] - c[i - 1]).sum();
    assert!(first_half > second_half, "{c:?}");
    assert!(
        p.rounds
            .iter()
            .flat_map(|r| &r.stitches)
            .all(|s| s.kind != StitchKind::Dec)
    );

    // Stitch tops along a round are w apart, stitches of neighbouring rounds h apart.
    for round in &mesh.rounds[2..] {
        let n = round.points.len();
        for j in 0..n {
            let d = round.points[j].distance(round.points[(j + 1) % n]);
            // Within about one stitch in six (where a round takes a clean repeat's count).
            assert!((d - W).abs() < 0.17 * W, "spacing {d}");
        }
    }
    for k in 2..p.rounds.len() {
        let mean = p.rounds[k]
            .stitches
            .iter()
            .map(|s| {
                p.rounds[k - 1]
                    .stitches
                    .iter()
                    .map(|b| pos(s.pos).distance(pos(b.pos)))
                    .fold(f64::INFINITY, f64::min)
            })
            .sum::<f64>()
            / p.rounds[k].stitches.len() as f64;
        assert!(
            (mean - W).abs() < 0.15 * W,
            "round {} is {mean} from the one below",
            k + 1
        );
    }
    // Every stitch lies on the sphere (within the chord's sag).
    for s in p.rounds.iter().flat_map(|r| &r.stitches).skip(6) {
        let d = pos(s.pos).length();
        assert!((d - r).abs() < 0.3, "{d}");
    }
}

#[test]
fn a_cylinder_wall_keeps_its_count() {
    // A cup: the rim at the top, 8 rounds of wall down to y = 0, then the flat bottom.
    let r = 20.0;
    let mut loops = Vec::new();
    for k in 0..8 {
        loops.push(circle(r, (8 - k) as f64 * W, 50, 0.7 * k as f64, true));
    }
    loops.extend(disk(r, W).loops);
    let (mesh, p) = run(&contours(loops, Centre::Point(DVec3::ZERO)));
    let c = counts(&p);
    eprintln!("cup counts {c:?}");
    let wall = c.len() - 9..c.len();
    let n = (TAU * r / W).round() as u32;
    // The wall keeps one count, within a stitch of the circle's (a clean repeat may take
    // one off the bottom's last round).
    for k in wall {
        assert!(c[k].abs_diff(n) <= 1 && c[k] == c[c.len() - 9], "{c:?}");
        if k > c.len() - 9 {
            assert!(
                p.rounds[k]
                    .stitches
                    .iter()
                    .all(|s| s.kind == StitchKind::Sc)
            );
        }
    }
    // The jog runs in a line: every round starts next to the one below's start.
    for k in 1..mesh.rounds.len() {
        let a = mesh.rounds[k].points[0];
        let b = mesh.rounds[k - 1].points[0];
        assert!(
            a.distance(b) < 1.5 * W,
            "round {} starts {} away",
            k + 1,
            a.distance(b)
        );
    }
}

#[test]
fn loops_of_mixed_directions_run_one_way() {
    // The hemisphere helper alternates directions; the rounds must all turn the same way.
    let (mesh, _) = run(&hemisphere(30.0, W));
    let turn = |pts: &[DVec3]| -> f64 {
        let n = pts.len();
        (0..n).map(|j| pts[j].cross(pts[(j + 1) % n]).y).sum()
    };
    let outer = turn(&mesh.rounds.last().unwrap().points).signum();
    for round in &mesh.rounds {
        assert_eq!(turn(&round.points).signum(), outer);
    }
    // And the outer boundary keeps the wrapping's direction (loops[0] runs clockwise from +Y).
    assert!(outer > 0.0);
}

#[test]
fn a_shrinking_bowl_decreases() {
    // The lower three quarters of a sphere: from a rim smaller than the equator, the
    // contours grow to the equator and shrink to the pole, in working order: increase, then
    // decrease.
    let r = 30.0;
    let mut loops = Vec::new();
    let mut polar: f64 = PI / 4.0;
    while (PI - polar) * r >= 0.5 * W {
        loops.push(circle(r * polar.sin(), r * polar.cos(), 60, polar, true));
        polar += W / r;
    }
    let (_, p) = run(&contours(loops, Centre::Point(DVec3::new(0.0, -r, 0.0))));
    let c = counts(&p);
    eprintln!("bowl counts {c:?}");
    let decs: usize = (0..c.len()).map(|k| kinds(&p, k, StitchKind::Dec)).sum();
    assert!(decs as u32 >= c.iter().max().unwrap() - c.last().unwrap());
    assert!(c.last().unwrap() < c.iter().max().unwrap());
}

#[test]
fn an_oval_starts_on_a_chain() {
    // Stadiums around a 40 mm segment on the X axis, every 5 mm outward.
    let half = 20.0;
    let stadium = |rho: f64| -> Vec<DVec3> {
        let mut pts = Vec::new();
        for i in 0..=20 {
            let a = -FRAC_PI_2 + PI * i as f64 / 20.0;
            pts.push(DVec3::new(half + rho * a.cos(), 0.0, rho * a.sin()));
        }
        for i in 0..=20 {
            let a = FRAC_PI_2 + PI * i as f64 / 20.0;
            pts.push(DVec3::new(-half + rho * a.cos(), 0.0, rho * a.sin()));
        }
        pts
    };
    let loops: Vec<Vec<DVec3>> = (1..=6).rev().map(|k| stadium(k as f64 * W)).collect();
    let chain = vec![DVec3::new(-half, 0.0, 0.0), DVec3::new(half, 0.0, 0.0)];
    let (_, p) = run(&contours(loops, Centre::Chain(chain)));
    let Start::Chain { base, ref path } = p.start else {
        panic!("not a chain start: {:?}", p.start)
    };
    assert_eq!(path.len(), 2);
    assert_eq!(base, 2 * (2.0 * half / W) as u32);
    assert_eq!(p.rounds[0].consumes(), base);
    let c = counts(&p);
    eprintln!("oval counts {c:?}");
    // Round 1 goes round the chain: 2L + 2πh long.
    assert!((c[0] as f64 - ((4.0 * half + TAU * W) / W).round()).abs() <= 1.0);
    // Its increases sit at the ends of the chain. Each end of the chain offers two loops
    // (along and back) and a loop takes at most one inc, so four of the six can be there.
    let at_ends = p.rounds[0]
        .stitches
        .iter()
        .filter(|s| s.kind == StitchKind::Inc && s.pos[0].abs() as f64 > half - W)
        .count();
    let incs = kinds(&p, 0, StitchKind::Inc);
    assert!((5..=7).contains(&incs), "{incs}");
    assert!(at_ends >= 4, "{:?}", p.rounds[0].stitches);
}

#[test]
fn a_seed_moves_the_start_reproducibly() {
    let c = disk(30.0, W);
    let with = |seed| {
        let s = Settings { seed, ..settings() };
        stitch::stitch(&c, s.stitch_width_mm, s.row_height_mm, s.seed).rounds[0].points[0]
    };
    assert_eq!(with(None), with(None));
    assert_eq!(with(Some(7)), with(Some(7)));
    assert_ne!(with(Some(7)), with(Some(8)));
    // By default round 1 starts towards +X.
    assert!(with(None).x > 0.0);
}

#[test]
fn degenerate_contours_still_give_a_pattern() {
    let nothing = contours(Vec::new(), Centre::Point(DVec3::ZERO));
    let (_, p) = run(&nothing);
    assert_eq!(counts(&p), [6]);
    let junk = contours(
        vec![
            vec![DVec3::NAN; 5],
            vec![DVec3::ZERO, DVec3::X],
            circle(10.0, 0.0, 3, 0.0, true),
        ],
        Centre::Chain(vec![DVec3::new(f64::INFINITY, 0.0, 0.0)]),
    );
    let (mesh, _) = run(&junk);
    assert_eq!(mesh.warnings.len(), 2, "{:?}", mesh.warnings);
    let only_chain = contours(
        Vec::new(),
        Centre::Chain(vec![DVec3::ZERO, DVec3::new(30.0, 0.0, 0.0)]),
    );
    run(&only_chain);
    // A ring far from the innermost contour gets rounds inside it.
    let far = contours(
        vec![circle(40.0, 0.0, 90, 0.0, true)],
        Centre::Point(DVec3::ZERO),
    );
    let (_, p) = run(&far);
    let c = counts(&p);
    assert!(c[0] as usize <= stitch::MAX_RING && c.len() > 1, "{c:?}");
    // A big jump between neighbouring contours: the ring of six, double it on a round added
    // between, then as much more as a round may grow, with a warning for the outer round.
    let jump = contours(
        vec![
            circle(60.0, 0.0, 90, 0.0, true),
            circle(5.0, 0.0, 90, 0.0, true),
        ],
        Centre::Point(DVec3::ZERO),
    );
    let (mesh, p) = run(&jump);
    assert_eq!(counts(&p), [6, 12, 20]);
    assert_eq!(mesh.warnings.len(), 1, "{:?}", mesh.warnings);
    // A default stitch mesh is a ring of six.
    let p = pattern::build(&StitchMesh::default(), "empty");
    check_workable(&p).unwrap();
}

/// Gaps (in stitches of the round below, relative to the even spacing) between the
/// increases of every round after the second.
fn inc_gap_ratios(p: &PatchPattern) -> Vec<f64> {
    let mut ratios = Vec::new();
    for round in &p.rounds[2..] {
        let mut at = Vec::new();
        let mut below = 0;
        for s in &round.stitches {
            if s.kind == StitchKind::Inc {
                at.push(below);
            }
            below += s.into as usize;
        }
        if at.len() < 2 {
            continue;
        }
        let even = below as f64 / at.len() as f64;
        for k in 0..at.len() {
            let gap = (at[(k + 1) % at.len()] + below - at[k]) % below;
            ratios.push(gap as f64 / even);
        }
    }
    ratios
}

#[test]
fn noisy_disk_increases_stay_even() {
    // A disk whose contours wobble by ±0.6 mm (a coarse mesh's marching triangles).
    let mut c = disk(60.0, W);
    for (k, l) in c.loops.iter_mut().enumerate() {
        for (i, p) in l.iter_mut().enumerate() {
            let a = p.z.atan2(p.x);
            let wobble = 0.4 * (3.0 * a + k as f64).sin() + 0.2 * ((7 * i) as f64).sin();
            *p *= 1.0 + wobble / p.length().max(1.0);
        }
    }
    let (_, p) = run(&c);
    let ratios = inc_gap_ratios(&p);
    let max = ratios.iter().copied().fold(0.0, f64::max);
    let min = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!(
        "noisy disk counts {:?}: inc gaps {min:.2}–{max:.2} of even",
        counts(&p)
    );
    assert!(max < 1.7 && min > 0.4, "{ratios:?}");
}

#[test]
fn the_surface_is_covered_by_stitches() {
    // Every point of the hemisphere lies within about a stitch of some stitch.
    let r = 40.0;
    let (_, p) = run(&hemisphere(r, W));
    let stitches: Vec<DVec3> = p
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| pos(s.pos))
        .collect();
    let mut worst: f64 = 0.0;
    for i in 0..40 {
        for j in 0..160 {
            let polar = FRAC_PI_2 * i as f64 / 39.0;
            let a = TAU * j as f64 / 160.0;
            let q = DVec3::new(polar.sin() * a.cos(), polar.cos(), polar.sin() * a.sin()) * r;
            let d = stitches
                .iter()
                .map(|s| s.distance(q))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d);
        }
    }
    eprintln!("farthest surface point from a stitch: {worst:.2} mm");
    assert!(worst < 1.0 * W, "{worst}");
}

/// How far, in stitch widths along the round, each stitch's top is from its bottom.
fn slants(mesh: &StitchMesh) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 1..mesh.rounds.len() {
        let (round, below) = (&mesh.rounds[k], &mesh.rounds[k - 1]);
        let n = round.points.len();
        for cell in &round.stitches {
            let top = match cell.kind {
                StitchKind::Inc => round.mids[cell.top],
                _ => round.points[cell.top],
            };
            let bottom = match cell.kind {
                StitchKind::Dec => below.mids[cell.below],
                _ => below.points[cell.below],
            };
            let tangent = (round.points[(cell.top + 1) % n] - round.points[(cell.top + n - 1) % n])
                .normalize_or_zero();
            out.push((top - bottom).dot(tangent).abs() / W);
        }
    }
    out
}

/// The boundary of the union of two disks of `radius` centred at (±`apart`, 0, 0): a peanut
/// whose waist is concave. Its outward offsets are the same union with larger radii.
fn peanut(radius: f64, apart: f64, y: f64) -> Vec<DVec3> {
    let mut pts = Vec::new();
    let per = 120;
    for (centre, from) in [(apart, -std::f64::consts::PI), (-apart, 0.0)] {
        for i in 0..per {
            let a = from + TAU * i as f64 / per as f64;
            let p = DVec3::new(centre + radius * a.cos(), y, radius * a.sin());
            if p.distance(DVec3::new(-centre, y, 0.0)) >= radius {
                pts.push(p);
            }
        }
    }
    // Order by angle round the origin (the union is star-shaped about it).
    pts.sort_by(|a, b| a.z.atan2(a.x).total_cmp(&b.z.atan2(b.x)));
    pts
}

#[test]
fn a_peanut_keeps_its_stitches_upright() {
    // Working outward from a chain along the peanut's axis, the lobes grow and the concave
    // waist does not: the increases go on the lobes, and no stitch leans by more than
    // a couple of stitches (the linking adds dec/inc pairs where it would).
    let (r0, apart) = (10.5, 10.0);
    let loops: Vec<Vec<DVec3>> = (0..8)
        .rev()
        .map(|k| peanut(r0 + k as f64 * W, apart, 0.0))
        .collect();
    let chain = vec![DVec3::new(-apart, 0.0, 0.0), DVec3::new(apart, 0.0, 0.0)];
    let (mesh, p) = run(&contours(loops, Centre::Chain(chain)));
    let c = counts(&p);
    let waist_decs = p
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .filter(|s| s.kind == StitchKind::Dec && (s.pos[0] as f64).abs() < 0.5 * apart)
        .count();
    let s = slants(&mesh);
    let worst = s.iter().copied().fold(0.0, f64::max);
    let mean = s.iter().sum::<f64>() / s.len() as f64;
    eprintln!(
        "peanut counts {c:?}: {waist_decs} decs at the waist, slant mean {mean:.2} worst {worst:.2} stitches"
    );
    assert!(worst < 2.0, "{worst}");
}
