//! `knit3d export --format json` follows DESIGN.md §4 field by field.

use std::process::Command;

use knit3d::export::json;
use knit3d::fixtures::samples;
use knit3d::pattern::Start;
use knit3d::project::Project;
use serde_json::Value;

fn obj<'a>(v: &'a Value, what: &str) -> &'a serde_json::Map<String, Value> {
    v.as_object()
        .unwrap_or_else(|| panic!("{what} is not an object: {v}"))
}

fn field<'a>(m: &'a serde_json::Map<String, Value>, name: &str, what: &str) -> &'a Value {
    m.get(name)
        .unwrap_or_else(|| panic!("{what} has no field {name:?}"))
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what} is not a number: {v}"))
}

fn uint(v: &Value, what: &str) -> u64 {
    v.as_u64()
        .unwrap_or_else(|| panic!("{what} is not a non-negative integer: {v}"))
}

fn string<'a>(v: &'a Value, what: &str) -> &'a str {
    v.as_str()
        .unwrap_or_else(|| panic!("{what} is not a string: {v}"))
}

fn array<'a>(v: &'a Value, what: &str) -> &'a Vec<Value> {
    v.as_array()
        .unwrap_or_else(|| panic!("{what} is not an array: {v}"))
}

/// Checks every field of §4 by name and type, and its values against the project.
fn check(project: &Project, text: &str) {
    let v: Value = serde_json::from_str(text).expect("valid JSON");
    let estimate = knit3d::yarn::estimate(project);
    let top = obj(&v, "the document");
    assert_eq!(
        string(field(top, "format", "top"), "format"),
        "knit3d-pattern"
    );
    assert_eq!(uint(field(top, "version", "top"), "version"), 1);
    let unit = num(field(top, "model_unit_mm", "top"), "model_unit_mm");
    assert_eq!(unit, project.model_unit_mm);
    assert_eq!(
        num(field(top, "stitch_width_mm", "top"), "stitch_width_mm"),
        project.settings.stitch_width_mm
    );
    assert_eq!(
        num(field(top, "row_height_mm", "top"), "row_height_mm"),
        project.settings.row_height_mm
    );

    let patches = array(field(top, "patches", "top"), "patches");
    assert_eq!(patches.len(), project.patches.len());
    let mut stitches = 0;
    for (pv, p) in patches.iter().zip(&project.patches) {
        let pm = obj(pv, "a patch");
        assert_eq!(string(field(pm, "name", "patch"), "name"), p.name);
        let start = obj(field(pm, "start", "patch"), "start");
        let kind = string(field(start, "kind", "start"), "start.kind");
        let base = uint(field(start, "base", "start"), "start.base");
        match &p.start {
            Start::MagicRing => assert_eq!((kind, base), ("magic_ring", 0)),
            Start::Chain { base: b, .. } => assert_eq!((kind, base), ("chain", *b as u64)),
        }
        let rows = array(field(pm, "rows", "patch"), "rows");
        assert_eq!(rows.len(), p.rounds.len());
        // rows[0] is round 1.
        for (rv, round) in rows.iter().zip(&p.rounds) {
            let sts = array(field(obj(rv, "a row"), "stitches", "row"), "stitches");
            assert_eq!(sts.len(), round.stitches.len());
            for (sv, s) in sts.iter().zip(&round.stitches) {
                let sm = obj(sv, "a stitch");
                let kind = string(field(sm, "kind", "stitch"), "kind");
                assert!(["sc", "inc", "dec"].contains(&kind), "kind {kind}");
                assert_eq!(kind, json::kind_name(s.kind));
                assert_eq!(uint(field(sm, "into", "stitch"), "into"), s.into as u64);
                assert_eq!(uint(field(sm, "makes", "stitch"), "makes"), s.makes as u64);
                let color = uint(field(sm, "color", "stitch"), "color");
                assert_eq!(color, s.colour as u64);
                assert!((color as usize) < project.palette.len());
                let pos = array(field(sm, "pos", "stitch"), "pos");
                assert_eq!(pos.len(), 3);
                for (k, c) in pos.iter().enumerate() {
                    // The model's own coordinates: millimetres / model_unit_mm.
                    let mm = num(c, "pos[k]") * unit;
                    assert!(
                        (mm - s.pos[k] as f64).abs() < 1e-3,
                        "pos {mm} vs {}",
                        s.pos[k]
                    );
                }
                stitches += 1;
            }
        }
    }

    let yarn = array(field(top, "yarn", "top"), "yarn");
    assert_eq!(yarn.len(), project.palette.len());
    for (i, (yv, y)) in yarn.iter().zip(&project.palette).enumerate() {
        let ym = obj(yv, "a yarn");
        assert_eq!(uint(field(ym, "color", "yarn"), "color"), i as u64);
        assert_eq!(string(field(ym, "name", "yarn"), "name"), y.name);
        let rgb: Vec<u64> = array(field(ym, "rgb", "yarn"), "rgb")
            .iter()
            .map(|c| uint(c, "rgb[k]"))
            .collect();
        assert_eq!(rgb, y.rgb.map(|c| c as u64));
        let length = num(field(ym, "length_m", "yarn"), "length_m");
        assert!(length > 0.0, "every colour of the samples is used");
        assert_eq!(length, estimate.colours[i].length_m);
    }
    let totals = obj(field(top, "totals", "top"), "totals");
    assert_eq!(
        uint(field(totals, "stitches", "totals"), "totals.stitches") as usize,
        stitches
    );
    let yarn_m = num(field(totals, "yarn_m", "totals"), "yarn_m");
    let sum: f64 = estimate.colours.iter().map(|c| c.length_m).sum();
    assert!(
        (yarn_m - sum).abs() < 1e-6,
        "yarn_m {yarn_m} is the sum {sum}"
    );
    assert!(num(field(totals, "minutes", "totals"), "minutes") > 0.0);
}

#[test]
fn the_ball_follows_section_4() {
    let p = samples::ball();
    check(&p, &json::to_json(&p));
}

#[test]
fn a_chain_start_is_a_chain_with_its_base() {
    let p = samples::oval();
    let text = json::to_json(&p);
    check(&p, &text);
    assert!(text.contains("\"kind\": \"chain\""));
}

#[test]
fn the_command_writes_json_to_stdout_and_to_a_file() {
    let dir = std::env::temp_dir().join(format!("knit3d-export-json-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let project_path = dir.join("ball.knit.ron");
    let p = samples::ball();
    p.save(&project_path).unwrap();
    let exe = env!("CARGO_BIN_EXE_knit3d");
    let out = Command::new(exe)
        .args(["export", project_path.to_str().unwrap(), "--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    check(&p, std::str::from_utf8(&out.stdout).unwrap());
    let file = dir.join("ball.json");
    let out = Command::new(exe)
        .args([
            "export",
            project_path.to_str().unwrap(),
            "--format",
            "json",
            "-o",
        ])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success());
    check(&p, &std::fs::read_to_string(&file).unwrap());
    // A missing or damaged project is bad input: status 2, naming the file.
    let out = Command::new(exe)
        .args(["export", "/nonexistent/x.knit.ron", "--format", "json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::write(
        dir.join("bad.knit.ron"),
        "(format: \"knit3d-project\", version: 1, oops",
    )
    .unwrap();
    let out = Command::new(exe)
        .args(["export"])
        .arg(dir.join("bad.knit.ron"))
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.knit.ron"));
    let _ = std::fs::remove_dir_all(&dir);
}
