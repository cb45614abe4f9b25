//! The whole surface, without a seam file, on shapes whose answers are known: a closed ball is
//! one piece worked pole to pole; a tube that forks becomes a main piece and a branch sewn on
//! where the rounds split; two boxes that touch are sewn together where they touch; a torus is
//! refused with a message saying where to put a seam. Every round workable, every point of
//! the surface within a stitch of a stitch.

mod support;

use support::coverage;

use std::f64::consts::PI;
use std::path::PathBuf;

use glam::DVec3;
use knit3d::export::{TextFormat, written_pattern};
use knit3d::mesh::Mesh;
use knit3d::pattern::{Start, Terms, check_workable};
use knit3d::pipeline::{self, Input};
use knit3d::project::Project;
use knit3d::settings::{Scale, Settings};

/// Generates a project from `mesh` (written to a temporary OBJ) with no seam file.
fn generate(name: &str, mesh: &Mesh, settings: Settings) -> (Project, Vec<pipeline::PatchRow>) {
    generate_with(name, mesh, settings, None)
}

/// Generates a project from `mesh` with the seam file `seams` (its text), if any.
fn generate_with(
    name: &str,
    mesh: &Mesh,
    settings: Settings,
    seams: Option<&str>,
) -> (Project, Vec<pipeline::PatchRow>) {
    let path: PathBuf =
        std::env::temp_dir().join(format!("knit3d-whole-{name}-{}.obj", std::process::id()));
    std::fs::write(&path, knit3d::mesh::obj_string(mesh, name)).unwrap();
    let seams_path = path.with_extension("seams.ron");
    if let Some(text) = seams {
        std::fs::write(&seams_path, text).unwrap();
    }
    let input = Input {
        model: &path,
        seams: seams.map(|_| seams_path.as_path()),
        settings,
    };
    let out = pipeline::generate(&input, &mut |_| {});
    let _ = std::fs::remove_file(&path);
    let _ = std::fs::remove_file(&seams_path);
    let (project, rows) = out.unwrap_or_else(|e| panic!("{name}: {e}"));
    for p in &project.patches {
        check_workable(p).unwrap_or_else(|e| panic!("{name}: {}: {e}", p.name));
    }
    (project, rows)
}

fn covered(project: &Project, mesh: &Mesh) -> coverage::Coverage {
    let mut m = mesh.clone();
    m.scale(project.model_unit_mm);
    coverage::coverage(
        &m.positions,
        &m.triangles,
        &coverage::stitch_positions(project),
        project.settings.stitch_width_mm,
    )
}

fn mm(unit_mm: f64) -> Settings {
    Settings {
        scale: Scale::UnitMm(unit_mm),
        ..Settings::default()
    }
}

#[test]
fn a_closed_ball_is_one_piece_worked_pole_to_pole() {
    // A unit sphere at 40 mm per unit: R = 40 mm, 5 mm stitches and rows.
    let (r, h, w) = (40.0, 5.0, 5.0);
    let mesh = knit3d::examples::ball();
    let (project, rows) = generate("ball", &mesh, mm(r));
    assert_eq!(project.patches.len(), 1, "{rows:?}");
    assert!(project.warnings.is_empty(), "{:?}", project.warnings);
    let p = &project.patches[0];
    assert_eq!(p.start, Start::MagicRing);
    let counts: Vec<u32> = p.rounds.iter().map(|r| r.count()).collect();
    // About πR/h rounds (25), the largest about 2πR/w (50), closing in ≤ 2πh/w (6).
    let rounds = PI * r / h;
    assert!(
        (counts.len() as f64 - rounds).abs() <= 2.0,
        "{} rounds, want ≈ {rounds:.1}: {counts:?}",
        counts.len()
    );
    let largest = *counts.iter().max().unwrap() as f64;
    assert!(
        (largest - 2.0 * PI * r / w).abs() <= 3.0,
        "largest {largest}: {counts:?}"
    );
    // (Six in the ring is the stitch stage's to settle: it asks for round(2πh/w).)
    assert!((6..=8).contains(&counts[0]), "{counts:?}");
    let closing = *counts.last().unwrap() as f64;
    assert!(closing <= (2.0 * PI * h / w).round(), "{counts:?}");
    // Increase, work even, decrease: the counts rise to the equator and fall after it.
    let top = counts.iter().position(|&c| c as f64 == largest).unwrap();
    assert!(
        counts[..=top].windows(2).all(|w| w[0] <= w[1]),
        "{counts:?}"
    );
    assert!(counts[top..].windows(2).all(|w| w[0] >= w[1]), "{counts:?}");
    let c = covered(&project, &mesh);
    assert!(c.fraction >= 0.99, "{c:?}");

    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    assert!(text.contains(" sc in magic ring ("), "{text}");
    assert!(text.contains("sc2tog"), "{text}");
    assert!(text.contains("front loops"), "{text}");
    assert!(!text.contains("Assembly"), "{text}");
}

/// A Y: a stem along −y forking into two arms, as a smooth union of capsules, radius `r`.
fn y_tube(r: f64) -> Mesh {
    let capsule = |p: DVec3, a: DVec3, b: DVec3| {
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        (p - (a + ab * t)).length() - r
    };
    let fork = DVec3::ZERO;
    let stem = DVec3::new(0.0, -2.0, 0.0);
    let left = DVec3::new(-1.3, 1.5, 0.0);
    let right = DVec3::new(1.3, 1.5, 0.0);
    let sdf = move |p: DVec3| {
        let k = 0.15;
        let smin = |a: f64, b: f64| {
            let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
            b + (a - b) * h - k * h * (1.0 - h)
        };
        smin(
            smin(capsule(p, stem, fork), capsule(p, fork, left)),
            capsule(p, fork, right),
        )
    };
    knit3d::examples::implicit(
        &sdf,
        (DVec3::new(-2.0, -2.7, -0.7), DVec3::new(2.0, 2.2, 0.7)),
        0.05,
    )
}

#[test]
fn a_forked_tube_becomes_a_main_piece_and_a_branch_sewn_on_where_it_splits() {
    let mesh = y_tube(0.5);
    // 20 mm per unit: the tubes are 20 mm across (about 12 stitches round), the Y 100 mm tall.
    // An empty seam file: the Y is one closed patch (not cut automatically), and its rounds
    // split at the fork.
    let (project, rows) = generate_with("y", &mesh, mm(20.0), Some("(seams: [])"));
    let names: Vec<&str> = project.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names.len(), 2, "{names:?} {rows:?}");
    // (Surface nets leave a few degenerate faces for the loader to drop.)
    let warnings: Vec<_> = project
        .warnings
        .iter()
        .filter(|w| !w.message.contains("degenerate"))
        .collect();
    assert!(warnings.is_empty(), "{warnings:?}");
    let branch = &project.patches[1];
    assert_eq!(branch.start, Start::MagicRing);
    assert_eq!(rows[1].branch_of.as_deref(), Some(names[0]));
    // The branch is one arm: about (1.5² + 1.3²)^½ = 2 units = 40 mm long, 8 rounds or so.
    assert!(
        (5..=12).contains(&branch.rounds.len()),
        "{} rounds",
        branch.rounds.len()
    );
    // Sewn onto the main piece.
    let seam = project
        .seams
        .iter()
        .find(|s| s.patches[1] == branch.name)
        .expect("the branch is sewn on");
    assert_eq!(seam.patches[0], names[0]);
    let c = covered(&project, &mesh);
    assert!(c.fraction >= 0.99, "{c:?}");
    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    assert!(text.contains("Assembly"), "{text}");
    let sew = text
        .lines()
        .find(|l| l.contains("last round of the") && l.contains("branch"))
        .unwrap_or_else(|| panic!("no assembly for the branch in\n{text}"));
    assert!(
        sew.contains("over rounds") || sew.contains("over round"),
        "{sew}"
    );
}

#[test]
fn a_forked_tube_without_a_seam_file_is_cut_where_its_arms_join() {
    let mesh = y_tube(0.5);
    let (project, rows) = generate("y-auto", &mesh, mm(20.0));
    assert!(project.patches.len() >= 3, "{rows:?}");
    let c = covered(&project, &mesh);
    assert!(c.fraction >= 0.99, "{c:?}");
    assert_every_piece_is_sewn_on(&project);
}

/// Every piece but the first is sewn onto another, and the printed Assembly says where.
fn assert_every_piece_is_sewn_on(project: &Project) {
    let text = written_pattern(project, Terms::Us, TextFormat::Text);
    let assembly = &text[text.find("Assembly").expect("an assembly")..];
    for p in &project.patches[1..] {
        assert!(
            project.seams.iter().any(|s| s.patches.contains(&p.name)),
            "{} is not sewn on",
            p.name
        );
        assert!(
            assembly
                .lines()
                .any(|l| l.contains(&format!("the {} ", p.name)) && l.contains("over round")),
            "{} is not placed:\n{assembly}",
            p.name
        );
    }
}

/// A four-legged animal: an ellipsoid body, 3 × 1.6 × 1.6 units along z, on four legs of
/// radius 0.3 reaching 1.2 below it, blended smoothly.
fn four_legs() -> Mesh {
    let sdf = |p: DVec3| {
        let body = {
            let r = DVec3::new(0.8, 0.8, 1.5);
            let q = p / r;
            (q.length() - 1.0) * r.min_element()
        };
        let leg = |x: f64, z: f64| {
            let a = DVec3::new(x, -0.3, z);
            let b = DVec3::new(x, -1.6, z);
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            (p - (a + ab * t)).length() - 0.3
        };
        let k = 0.1;
        let smin = |a: f64, b: f64| {
            let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
            b + (a - b) * h - k * h * (1.0 - h)
        };
        [
            leg(0.45, 0.9),
            leg(-0.45, 0.9),
            leg(0.45, -0.9),
            leg(-0.45, -0.9),
        ]
        .into_iter()
        .fold(body, smin)
    };
    knit3d::examples::implicit(
        &sdf,
        (DVec3::new(-1.0, -2.0, -1.8), DVec3::new(1.0, 1.0, 1.8)),
        0.05,
    )
}

#[test]
fn a_body_on_four_legs_without_a_seam_file_is_five_pieces() {
    let mesh = four_legs();
    // 25 mm per unit: legs 15 mm across (about 9 stitches round) and 30 mm long, the body
    // 75 mm long.
    let (project, rows) = generate("four-legs", &mesh, mm(25.0));
    let mut names: Vec<&str> = project.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names[0], "body", "{rows:?}");
    names.sort_unstable();
    assert_eq!(
        names,
        [
            "back left leg",
            "back right leg",
            "body",
            "front left leg",
            "front right leg"
        ],
        "{rows:?}"
    );
    // Facing +z (no ears to say otherwise), its own left is +x.
    let leg = |name: &str| {
        let p = project.patches.iter().find(|p| p.name == name).unwrap();
        let n = p.stitch_count() as f64;
        let mean: [f64; 3] = p
            .rounds
            .iter()
            .flat_map(|r| &r.stitches)
            .fold([0.0; 3], |acc, s| {
                [0, 1, 2].map(|k| acc[k] + s.pos[k] as f64 / n)
            });
        DVec3::from_array(mean) / project.model_unit_mm
    };
    let fl = leg("front left leg");
    assert!(fl.x > 0.3 && fl.z > 0.6 && fl.y < -0.5, "{fl}");
    let br = leg("back right leg");
    assert!(br.x < -0.3 && br.z < -0.6, "{br}");
    // The body is closed, the legs worked from the foot to the cut: 30 mm is about 6 rounds
    // (with the foot's cap), 9 or so stitches round.
    let body = &project.patches[0];
    assert_eq!(body.start, Start::MagicRing);
    for p in &project.patches[1..] {
        let counts: Vec<u32> = p.rounds.iter().map(|r| r.count()).collect();
        assert!((4..=10).contains(&counts.len()), "{}: {counts:?}", p.name);
        let last = *counts.last().unwrap();
        assert!((7..=13).contains(&last), "{}: {counts:?}", p.name);
    }
    let c = covered(&project, &mesh);
    assert!(c.fraction >= 0.99, "{c:?}");
    assert_every_piece_is_sewn_on(&project);
}

/// An axis-aligned box from `lo` to `hi`, meshed as a closed surface.
fn cuboid(lo: DVec3, hi: DVec3) -> Mesh {
    let (c, half) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
    let sdf = move |p: DVec3| {
        let q = (p - c).abs() - half;
        q.max(DVec3::ZERO).length() + q.max_element().min(0.0)
    };
    knit3d::examples::implicit(&sdf, (lo - 0.3, hi + 0.3), 0.05)
}

#[test]
fn two_boxes_that_touch_are_sewn_together_where_they_touch() {
    // A box of 2 × 1 × 1 units and a cube of 1 on top of it, a hair apart (so the two
    // surfaces stay separate when the model is welded): two closed pieces and one join.
    let mut mesh = cuboid(DVec3::new(-1.0, -1.0, -0.5), DVec3::new(1.0, 0.0, 0.5));
    let top = cuboid(DVec3::new(-0.5, 0.01, -0.5), DVec3::new(0.5, 1.01, 0.5));
    let n = mesh.positions.len() as u32;
    mesh.positions.extend(&top.positions);
    mesh.triangles
        .extend(top.triangles.iter().map(|t| t.map(|v| v + n)));
    mesh.face_group = vec![0; mesh.triangles.len()];
    let (project, rows) = generate("boxes", &mesh, mm(25.0));
    assert_eq!(project.patches.len(), 2, "{rows:?}");
    assert_eq!(project.seams.len(), 1, "{:?}", project.seams);
    let c = covered(&project, &mesh);
    assert!(c.fraction >= 0.98, "{c:?}");
    let text = written_pattern(&project, Terms::Us, TextFormat::Text);
    let assembly = &text[text.find("Assembly").expect("an assembly")..];
    assert!(assembly.contains("Sew the "), "{assembly}");
    assert!(assembly.contains("over round"), "{assembly}");
}

#[test]
fn a_torus_is_refused_with_a_message_and_no_pattern() {
    let sdf = |p: DVec3| {
        let q = glam::DVec2::new(glam::DVec2::new(p.x, p.z).length() - 1.0, p.y);
        q.length() - 0.4
    };
    let mesh = knit3d::examples::implicit(
        &sdf,
        (DVec3::new(-1.5, -0.5, -1.5), DVec3::new(1.5, 0.5, 1.5)),
        0.05,
    );
    let path = std::env::temp_dir().join(format!("knit3d-whole-torus-{}.obj", std::process::id()));
    std::fs::write(&path, knit3d::mesh::obj_string(&mesh, "torus")).unwrap();
    let input = Input {
        model: &path,
        seams: None,
        settings: mm(20.0),
    };
    let out = pipeline::generate(&input, &mut |_| {});
    let _ = std::fs::remove_file(&path);
    let (project, rows) = out.unwrap();
    assert!(project.patches.is_empty(), "{rows:?}");
    assert!(
        project
            .warnings
            .iter()
            .any(|w| w.message.contains("handle") && w.message.contains("seam")),
        "{:?}",
        project.warnings
    );
    // The message says where: a plane across the tube, which a seam file can take as it is.
    let plane = project
        .warnings
        .iter()
        .find_map(|w| w.message.find("Plane(").map(|i| w.message[i..].to_string()))
        .unwrap_or_else(|| panic!("no plane in {:?}", project.warnings));
    let (opened, rows) = generate_with(
        "torus-opened",
        &mesh,
        mm(20.0),
        Some(&format!("(seams: [{plane}])")),
    );
    assert_eq!(opened.patches.len(), 1, "{plane}: {rows:?}");
    let c = covered(&opened, &mesh);
    assert!(c.fraction >= 0.98, "{c:?}");
}

#[test]
fn progress_survives_regeneration_by_piece_name_and_new_pieces_come_in_working_order() {
    use knit3d::tui::progress::Progress;
    let mesh = four_legs();
    // Worked before automatic cutting: one closed piece (an empty seam file stops the cut).
    let (whole, _) = generate_with("legs-whole", &mesh, mm(25.0), Some("(seams: [])"));
    let mut progress = Progress::new(&whole);
    progress.patches[0].made = vec![(0, 20)];
    // Regenerated, cut automatically: the old piece's progress is kept aside (it may come
    // back), and the new pieces are there in the order they are made, each from round 1.
    let (cut, _) = generate("legs-cut", &mesh, mm(25.0));
    let notes = progress.reconcile(&cut);
    let order: Vec<&str> = cut.patches.iter().map(|p| p.name.as_str()).collect();
    let kept: Vec<&str> = progress.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(&kept[..order.len()], &order[..], "{notes:?}");
    assert_eq!(order[0], "body");
    for name in &order {
        assert!(
            notes
                .iter()
                .any(|n| n.starts_with(&format!("{name}: new patch"))),
            "{name}: {notes:?}"
        );
    }
    assert!(
        notes.iter().any(|n| n.contains("no longer in the project")),
        "{notes:?}"
    );
    assert_eq!(progress.absent(&cut).len(), whole.patches.len());
    // Stitches made on a leg, then the toy regenerated a little larger: same pieces by name,
    // the leg's place carried over.
    let leg = order.iter().position(|n| *n == "front left leg").unwrap();
    progress.patches[leg].made = vec![(0, 10)];
    progress.patches[leg].cursor = (1, 3);
    progress.current = "front left leg".to_string();
    let (larger, _) = generate("legs-larger", &mesh, mm(27.0));
    let names: Vec<&str> = larger.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, order);
    let notes = progress.reconcile(&larger);
    assert_eq!(progress.current, "front left leg", "{notes:?}");
    let p = &progress.patches[leg];
    assert_eq!(p.name, "front left leg");
    assert_eq!(p.made, [(0, 10)], "{notes:?}");
    assert_eq!(p.cursor, (1, 3), "{notes:?}");
}

#[test]
fn the_automatic_cuts_written_as_a_seam_file_give_the_same_pieces() {
    let mesh = four_legs();
    let (cut, _) = generate("legs-auto", &mesh, mm(25.0));
    let path = std::env::temp_dir().join(format!(
        "knit3d-whole-legs-seams-{}.obj",
        std::process::id()
    ));
    std::fs::write(&path, knit3d::mesh::obj_string(&mesh, "legs")).unwrap();
    let input = Input {
        model: &path,
        seams: None,
        settings: mm(25.0),
    };
    let seams = pipeline::automatic_seams(&input).unwrap().expect("a cut");
    let _ = std::fs::remove_file(&path);
    let text = ron::ser::to_string_pretty(&seams, ron::ser::PrettyConfig::default()).unwrap();
    let (again, rows) = generate_with("legs-again", &mesh, mm(25.0), Some(&text));
    let names = |p: &Project| p.patches.iter().map(|p| p.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&again), names(&cut), "{rows:?}");
}
