//! The stuffed preview on a shape with a known answer: a ball's pattern, stuffed, stays a ball.

use glam::DVec3;
use knit3d::mesh::closest::SurfaceIndex;
use knit3d::pattern::{PatchPattern, Round, Start, Stitch, StitchKind, check_workable};
use knit3d::project::{self, ModelInfo, Project, Yarn};
use knit3d::settings::Settings;
use knit3d::sim;

/// Round `k` of `rounds` of a ball of radius `r`: its polar angle.
fn polar(k: usize, rounds: usize) -> f64 {
    (k as f64 + 0.5) / rounds as f64 * std::f64::consts::PI
}

/// `total` stitches of which `changes` are `kind`, spread evenly, the rest sc.
fn spread(total: u32, changes: u32, kind: StitchKind) -> Vec<StitchKind> {
    let (total, changes) = (total as usize, changes as usize);
    (0..total)
        .map(|i| {
            if i * changes / total != (i + 1) * changes / total {
                kind
            } else {
                StitchKind::Sc
            }
        })
        .collect()
}

/// A workable pattern for a ball of radius `r` (mm), `w` × `h` stitches, with `looseness`
/// times as many stitches per round as the sphere needs.
fn ball_pattern(r: f64, w: f64, h: f64, looseness: f64) -> PatchPattern {
    let rounds = (std::f64::consts::PI * r / h).round() as usize;
    let mut out: Vec<Round> = Vec::new();
    let mut below = 0u32;
    for k in 0..rounds {
        let theta = polar(k, rounds);
        let want =
            ((2.0 * std::f64::consts::PI * r * theta.sin() / w * looseness).round() as u32).max(6);
        let n = if k == 0 {
            6
        } else {
            want.clamp(below.div_ceil(2), below * 2)
        };
        let kinds: Vec<StitchKind> = if k == 0 {
            vec![StitchKind::Sc; 6]
        } else if n >= below {
            spread(below, n - below, StitchKind::Inc)
        } else {
            spread(n, below - n, StitchKind::Dec)
        };
        let count = kinds.len();
        let stitches = kinds
            .into_iter()
            .enumerate()
            .map(|(i, kind)| {
                let phi = (i as f64 + 0.5) / count as f64 * std::f64::consts::TAU;
                let p = DVec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                ) * r;
                Stitch {
                    kind,
                    into: if k == 0 { 0 } else { kind.into() },
                    makes: kind.makes(),
                    colour: 0,
                    pos: p.as_vec3().to_array(),
                }
            })
            .collect();
        let round = Round { stitches };
        below = round.count();
        out.push(round);
    }
    PatchPattern {
        name: "ball".into(),
        start: Start::MagicRing,
        rounds: out,
    }
}

fn project_of(pattern: PatchPattern) -> Project {
    Project {
        format: project::FORMAT.into(),
        version: project::VERSION,
        settings: Settings::default(),
        model: ModelInfo {
            path: "ball.obj".into(),
            sha256: String::new(),
            vertices: 0,
            faces: 0,
            seams: None,
            title: None,
        },
        model_unit_mm: 1.0,
        patches: vec![pattern],
        seams: vec![],
        palette: vec![Yarn {
            name: "cream".into(),
            rgb: [245, 235, 215],
        }],
        warnings: vec![],
        timings: vec![],
        stuffed: None,
        notes: Vec::new(),
        face: Default::default(),
    }
}

/// A sphere of radius `r` as a triangle mesh (a subdivided octahedron).
fn sphere_surface(r: f64) -> SurfaceIndex {
    let (lat, lon) = (64, 128);
    let mut pos = Vec::new();
    let mut tris = Vec::new();
    for i in 0..=lat {
        let t = i as f64 / lat as f64 * std::f64::consts::PI;
        for j in 0..lon {
            let p = j as f64 / lon as f64 * std::f64::consts::TAU;
            pos.push(DVec3::new(t.sin() * p.cos(), t.cos(), t.sin() * p.sin()) * r);
        }
    }
    for i in 0..lat as u32 {
        for j in 0..lon as u32 {
            let (a, b) = (i * lon as u32 + j, i * lon as u32 + (j + 1) % lon as u32);
            tris.push([a, b, a + lon as u32]);
            tris.push([b, b + lon as u32, a + lon as u32]);
        }
    }
    SurfaceIndex::new(&pos, &tris)
}

#[test]
fn a_ball_stuffed_stays_a_ball() {
    let pattern = ball_pattern(40.0, 5.0, 5.0, 1.0);
    check_workable(&pattern).unwrap();
    let project = project_of(pattern);
    let reference = sphere_surface(40.0);
    let stuffed = sim::stuff(&project, Some(&reference));
    assert_eq!(stuffed.positions.len(), project.stitch_count());
    assert!(stuffed.positions.iter().flatten().all(|c| c.is_finite()));
    let f = stuffed.fidelity.unwrap();
    eprintln!("ball: {:?}, steps {}", f.overall, stuffed.steps);
    // The stuffing pushes the skin out until the yarn is taut: a ball stays a ball, a little
    // rounder and fuller where the pattern is loose.
    assert!(
        f.overall.mean_percent < 3.0,
        "mean deviation {:?}",
        f.overall
    );
    assert!(
        f.overall.p95_percent < 6.0,
        "95th percentile {:?}",
        f.overall
    );
    assert!(
        stuffed.steps < sim::SimSettings::default().max_steps,
        "did not settle: {} steps",
        stuffed.steps
    );
}

#[test]
fn a_fine_ball_is_stuffed_coarse_to_fine_and_stays_as_round() {
    // 2 mm stitches: six times the stitches, stuffed from the shape of two coarser levels.
    let mut project = project_of(ball_pattern(40.0, 2.0, 2.0, 1.0));
    project.settings.stitch_width_mm = 2.0;
    project.settings.row_height_mm = 2.0;
    let settings = sim::SimSettings::default();
    assert!(project.stitch_count() > 4 * settings.coarse_above);
    let stuffed = sim::stuff(&project, Some(&sphere_surface(40.0)));
    assert!(stuffed.positions.iter().flatten().all(|c| c.is_finite()));
    let f = stuffed.fidelity.unwrap();
    eprintln!("fine ball: {:?}, steps {}", f.overall, stuffed.steps);
    assert!(f.overall.mean_percent < 3.0, "{:?}", f.overall);
    assert!(f.overall.p95_percent < 6.0, "{:?}", f.overall);
    assert!(stuffed.steps <= settings.settle_steps);
}

#[test]
fn a_loose_pattern_bulges_but_stays_bounded() {
    // 30% too many stitches per round: the ball puffs out, but nothing explodes.
    let project = project_of(ball_pattern(40.0, 5.0, 5.0, 1.3));
    let stuffed = sim::stuff(&project, Some(&sphere_surface(40.0)));
    let radius = stuffed
        .positions
        .iter()
        .map(|p| DVec3::from(p.map(f64::from)).length())
        .fold(0.0, f64::max);
    eprintln!("loose: max radius {radius}, steps {}", stuffed.steps);
    assert!(
        radius > 41.0,
        "a loose skin should bulge, max radius {radius}"
    );
    assert!(radius < 80.0, "the skin blew up: max radius {radius}");
}
