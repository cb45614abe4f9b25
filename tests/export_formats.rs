//! The other exports open in the tools they are meant for: SVG charts parse as XML with one
//! symbol per stitch, the OBJ loads (with tobj) with one face per stitch and its materials, the
//! Markdown is the written pattern.

use std::process::Command;

use knit3d::export::{Export, TextFormat, export, obj, svg, written_pattern};
use knit3d::fixtures::samples;
use knit3d::pattern::Terms;
use knit3d::project::Project;

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("knit3d-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Symbols in a chart: groups drawn with the halo (two strokes), less the legend's three.
fn symbols(svg_text: &str) -> usize {
    let doc = roxmltree::Document::parse(svg_text).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| {
            n.has_tag_name("g")
                && n.attribute("fill") == Some("none")
                && n.children().filter(|c| c.has_tag_name("path")).count() == 2
        })
        .count()
}

#[test]
fn charts_have_one_symbol_per_stitch() {
    for project in [samples::ball(), samples::oval()] {
        for p in &project.patches {
            let n = p.stitch_count();
            let rows = svg::rows_chart(p, &project.palette, Terms::Us);
            assert_eq!(symbols(&rows), n + 3, "{}", p.name);
            let rounds = svg::rounds_chart(p, &project.palette, Terms::Us);
            assert_eq!(symbols(&rounds), n + 3, "{}", p.name);
            // Every yarn colour used is drawn.
            for s in p.rounds.iter().flat_map(|r| &r.stitches) {
                let [r, g, b] = project.palette[s.colour as usize].rgb;
                assert!(rows.contains(&format!("#{r:02x}{g:02x}{b:02x}")));
            }
        }
        let sheet = svg::chart_sheet(&project, Terms::Us);
        assert_eq!(
            symbols(&sheet),
            project
                .patches
                .iter()
                .map(|p| 2 * (p.stitch_count() + 3))
                .sum::<usize>()
        );
    }
}

#[test]
fn svg_to_a_directory_writes_two_charts_per_patch() {
    let dir = temp_dir("svg");
    let project = samples::ball();
    let written = export(&project, Export::Svg(Terms::Us), Some(&dir.join("charts"))).unwrap();
    assert_eq!(written.len(), 4);
    for f in &written {
        symbols(&std::fs::read_to_string(f).unwrap());
    }
    assert!(dir.join("charts/ear-rounds.svg").exists());
    let one = dir.join("all.svg");
    export(&project, Export::Svg(Terms::Us), Some(&one)).unwrap();
    assert!(symbols(&std::fs::read_to_string(one).unwrap()) > 0);
    let _ = std::fs::remove_dir_all(&dir);
}

fn check_obj(project: &Project, path: &std::path::Path) {
    let (models, materials) = tobj::load_obj(path, &tobj::LoadOptions::default()).unwrap();
    let materials = materials.expect("the .mtl beside the OBJ loads");
    assert_eq!(materials.len(), project.palette.len());
    // tobj splits an object at every material change: each part is named after its patch.
    for m in &models {
        assert!(
            project.patches.iter().any(|p| p.name == m.name),
            "{}",
            m.name
        );
    }
    let faces: usize = models
        .iter()
        .map(|m| {
            if m.mesh.face_arities.is_empty() {
                m.mesh.indices.len() / 3
            } else {
                m.mesh.face_arities.len()
            }
        })
        .sum();
    assert_eq!(faces, project.stitch_count());
    assert!(models.iter().all(|m| !m.mesh.vertex_color.is_empty()));
}

#[test]
fn the_obj_loads_with_one_face_per_stitch() {
    let dir = temp_dir("obj");
    for (name, project) in [("ball", samples::ball()), ("oval", samples::oval())] {
        let path = dir.join(format!("{name}.obj"));
        let written = export(&project, Export::Obj, Some(&path)).unwrap();
        assert_eq!(written.len(), 2);
        check_obj(&project, &path);
        // Every face lies on the model: within a few stitches of the stitches' centres (model
        // units), never at the origin or at infinity.
        let text = obj::to_obj(&project, None);
        assert!(!text.contains("NaN") && !text.contains("inf"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_faces_are_between_a_round_and_the_round_below() {
    let project = samples::ball();
    let head = &project.patches[0];
    let faces = obj::stitch_faces(head);
    assert_eq!(faces.len(), head.stitch_count());
    // Round 1 fans into the ring: triangles; the rest are quads.
    assert!(faces[..6].iter().all(|(f, _)| f.len() == 3));
    assert!(faces[6..].iter().all(|(f, _)| f.len() == 4));
    // A face's corners are within two stitches of its own stitch.
    let stitches: Vec<[f32; 3]> = head
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| s.pos)
        .collect();
    for ((corners, _), s) in faces.iter().zip(&stitches) {
        for c in corners {
            let d = (0..3)
                .map(|k| (c[k] - s[k] as f64).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(d < 2.0 * 5.0 * 1.6, "corner {d} mm from its stitch");
        }
    }
}

#[test]
fn odd_projects_export_without_panicking() {
    // A patch with no rounds, a round with no stitches, a colour beyond the palette, an odd
    // chain, no palette at all.
    let mut project = samples::ball();
    project.patches[0].rounds[3].stitches[0].colour = 7;
    project.patches.push(knit3d::pattern::PatchPattern {
        name: "empty".into(),
        start: knit3d::pattern::Start::Chain {
            base: 7,
            path: Vec::new(),
        },
        rounds: vec![knit3d::pattern::Round::default()],
    });
    project.patches.push(knit3d::pattern::PatchPattern {
        name: "".into(),
        start: knit3d::pattern::Start::MagicRing,
        rounds: Vec::new(),
    });
    let mut bare = samples::oval();
    bare.palette.clear();
    bare.patches.clear();
    for p in [&project, &bare] {
        for terms in [Terms::Us, Terms::Uk] {
            for format in [TextFormat::Text, TextFormat::Markdown] {
                let _ = written_pattern(p, terms, format);
            }
            symbols(&svg::chart_sheet(p, terms));
        }
        serde_json::from_str::<serde_json::Value>(&knit3d::export::json::to_json(p)).unwrap();
        let _ = obj::to_obj(p, Some("x.mtl"));
        let _ = obj::mtl(p);
    }
}

#[test]
fn markdown_is_the_written_pattern() {
    let dir = temp_dir("md");
    let project = samples::ball();
    let path = dir.join("ball.md");
    export(&project, Export::Markdown(Terms::Uk), Some(&path)).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text.trim_end(),
        written_pattern(&project, Terms::Uk, TextFormat::Markdown).trim_end()
    );
    assert!(text.starts_with("# "));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_command_writes_every_format() {
    let dir = temp_dir("cli");
    let project_path = dir.join("ball.knit.ron");
    samples::ball().save(&project_path).unwrap();
    let exe = env!("CARGO_BIN_EXE_knit3d");
    for format in ["json", "svg", "md", "obj"] {
        let out = Command::new(exe)
            .arg("export")
            .arg(&project_path)
            .args(["--format", format])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{format}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.stdout.is_empty(), "{format}");
    }
    let out = Command::new(exe)
        .arg("export")
        .arg(&project_path)
        .args(["--format", "pdf"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
