//! The example teddy through the real stages (segment, wrap, stitch, pattern), then painted and
//! counted: its fur and its lighter muzzle come out in their yarns, and the yarn adds up.

use knit3d::pattern::PatchPattern;
use knit3d::settings::Settings;
use knit3d::{colour, examples, pattern, seams, segment, stitch, wrap, yarn};

/// The teddy in millimetres, its patterns, and the mesh faces each pattern was made on.
fn teddy_patterns(settings: &Settings) -> (knit3d::mesh::Mesh, Vec<PatchPattern>, Vec<Vec<u32>>) {
    let mut mesh = examples::teddy();
    let mm =
        knit3d::pipeline::scale_to_mm(&mut mesh, knit3d::settings::Scale::SizeMm(150.0)).unwrap();
    let seams = seams::parse(
        &examples::teddy_seams(),
        std::path::Path::new("teddy.seams.ron"),
    )
    .unwrap()
    .scaled(mm);
    let patches = segment::segment(&mesh, Some(&seams)).unwrap();
    let workable: Vec<_> = patches
        .patches
        .iter()
        .filter(|p| p.topology.is_workable())
        .collect();
    let patterns = workable
        .iter()
        .map(|p| {
            let contours = wrap::wrap(p, settings.row_height_mm, settings.stitch_width_mm);
            pattern::build(
                &stitch::stitch(
                    &contours,
                    settings.stitch_width_mm,
                    settings.row_height_mm,
                    settings.seed,
                ),
                &p.name,
            )
        })
        .collect();
    let faces = workable
        .iter()
        .map(|p| p.source_face.iter().flatten().copied().collect())
        .collect();
    (mesh, patterns, faces)
}

fn share(p: &PatchPattern, colour: u16) -> f64 {
    let all: Vec<u16> = p
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| s.colour)
        .collect();
    all.iter().filter(|&&c| c == colour).count() as f64 / all.len().max(1) as f64
}

#[test]
fn the_teddy_pattern_is_brown_with_a_beige_muzzle() {
    let settings = Settings::default();
    let (mesh, mut patterns, faces) = teddy_patterns(&settings);
    assert!(patterns.len() >= 9);
    let colour::Painted { palette, warnings } =
        colour::paint_patches(&mesh, &mut patterns, &faces, &[], settings.max_colours);
    assert!(warnings.is_empty(), "{warnings:?}");
    let names: Vec<&str> = palette.iter().map(|y| y.name.as_str()).collect();
    assert_eq!(names, ["light brown", "beige"]);
    let by_name = |n: &str| patterns.iter().find(|p| p.name == n).unwrap();
    assert!(share(by_name("muzzle"), 1) > 0.9);
    for n in ["body", "left arm", "right arm"] {
        assert_eq!(share(by_name(n), 0), 1.0, "{n}");
    }
    // The inner ears are beige, the backs of the ears fur.
    let ear = share(by_name("left ear"), 1);
    assert!(ear > 0.1 && ear < 0.9, "{ear}");

    let e = yarn::estimate_patterns(&patterns, &palette, &settings);
    let changes: usize = patterns.iter().map(|p| colour::changes(p).len()).sum();
    assert_eq!(e.totals.colour_changes, changes);
    let sum: f64 = e.colours.iter().map(|c| c.length_m).sum();
    assert!((e.totals.yarn_m - sum).abs() < 1e-9);
    // Every stitch is at least one sc of yarn, plus the tails.
    let floor = e.totals.stitches as f64 * 0.031 + (changes + 2 * patterns.len()) as f64 * 0.15;
    assert!(e.totals.yarn_m >= floor - 1e-9);
    assert!(e.totals.yarn_m < 2.0 * floor);
}

#[test]
fn a_solid_colour_for_the_muzzle() {
    let settings = Settings::default();
    let (mesh, mut patterns, faces) = teddy_patterns(&settings);
    let black = colour::parse_colour("black").unwrap();
    let solid = [("muzzle".to_string(), black)];
    let colour::Painted { palette, .. } =
        colour::paint_patches(&mesh, &mut patterns, &faces, &solid, settings.max_colours);
    let muzzle = patterns.iter().find(|p| p.name == "muzzle").unwrap();
    let c = muzzle.rounds[0].stitches[0].colour;
    assert_eq!(palette[c as usize].name, "black");
    assert_eq!(share(muzzle, c), 1.0);
    assert_eq!(palette.len(), 3, "{palette:?}");
}

#[test]
fn the_teddy_gets_safety_eyes_placed_by_round_and_an_embroidered_nose() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns");
    let (model, seams) = (dir.join("teddy.obj"), dir.join("teddy.seams.ron"));
    let input = knit3d::pipeline::Input {
        model: &model,
        seams: Some(&seams),
        settings: Settings::default(),
    };
    let (project, _) = knit3d::pipeline::generate(&input, &mut |_| {}).unwrap();
    let face = &project.face;
    // The painted eyes are 6.5 mm across, level, either side of the middle (x = 0).
    assert_eq!(face.eyes.len(), 2, "{face:?}");
    let (l, r) = (&face.eyes[0], &face.eyes[1]);
    for eye in [l, r] {
        assert_eq!((eye.patch.as_str(), eye.size_mm), ("head", 6), "{eye:?}");
    }
    assert_eq!(l.round, r.round);
    assert!((l.pos[0] + r.pos[0]).abs() < 1.0 && l.pos[0].abs() > 5.0);
    let nose = &face.embroidery;
    assert_eq!(nose.len(), 1, "{nose:?}");
    assert_eq!(
        (nose[0].patch.as_str(), nose[0].what.as_str()),
        ("muzzle", "nose")
    );
    // The printed pattern lists them and places the eyes by round, before stuffing the head.
    let text = knit3d::export::written_pattern(
        &project,
        knit3d::pattern::written::Terms::Us,
        knit3d::export::TextFormat::Text,
    );
    assert!(text.contains("- Safety eyes, 6 mm, black, with their washers: 1 pair"));
    assert!(text.contains("for the nose"));
    assert!(text.contains("children under 3"));
    let insert = format!(
        "Insert the 6 mm safety eyes between Rnd {} and {}, ",
        l.round,
        l.round + 1
    );
    let head = text.find("Head (make 1)").unwrap();
    let at = text.find(&insert).expect(&insert);
    let stuffing = head + text[head..].find("Start stuffing").unwrap();
    assert!(
        head < at && at < stuffing,
        "the eyes go in before the head is stuffed"
    );
    assert!(text.contains("Embroider the nose in black yarn (or embroidery floss) on the muzzle"));
    // The beige inner ears are appliqués sewn onto the ears, twins like the ears: one heading.
    assert!(text.contains("Ear appliqués (make 2: left ear appliqué, right ear appliqué)"));
    let kinds = |name: &str| {
        let p = project.patches.iter().find(|p| p.name == name).expect(name);
        p.rounds
            .iter()
            .map(|r| r.stitches.iter().map(|s| s.kind).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    assert_eq!(kinds("left ear appliqué"), kinds("right ear appliqué"));
    for ear in ["left ear", "right ear"] {
        let name = format!("{ear} appliqué");
        let a = project
            .patches
            .iter()
            .find(|p| p.name == name)
            .expect(&name);
        assert!(
            a.rounds
                .iter()
                .flat_map(|r| &r.stitches)
                .all(|s| project.palette[s.colour as usize].name == "beige")
        );
        assert!(
            text.contains(&format!("Sew the {name} flat onto the {ear} over")),
            "{name}"
        );
    }
    // The eyes' and nose's paint costs no colour change: the head and muzzle are one colour.
    for name in ["head", "muzzle"] {
        let p = project.patches.iter().find(|p| p.name == name).unwrap();
        assert!(colour::changes(p).is_empty(), "{name}");
    }
}
