//! Every kind of bad model file gives one `Error::Input` naming the file (and the line where
//! there is one), never a panic. The bad files are written here, in a temporary directory.

use std::path::{Path, PathBuf};

mod support;

use knit3d::Error;
use knit3d::mesh::load_obj;

use support::{Scratch, scratch};

/// A fresh, empty directory for one test (removed when dropped).
fn temp_dir(name: &str) -> Scratch {
    scratch(&format!("mesh-bad-{name}"))
}

/// A file written into a directory of its own, both removed when it is dropped; it derefs to
/// the file's path.
struct Written {
    _dir: Scratch,
    path: PathBuf,
}

impl std::ops::Deref for Written {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.path
    }
}

fn write(name: &str, bytes: &[u8]) -> Written {
    let dir = temp_dir(name);
    let path = dir.join(format!("{name}.obj"));
    std::fs::write(&path, bytes).unwrap();
    Written { _dir: dir, path }
}

/// Loads `path`, expects a bad-input error there at `line`, and returns its one-line message.
fn refused(path: &Path, line: Option<usize>) -> String {
    let err = load_obj(path).expect_err("bad input must be refused");
    match &err {
        Error::Input {
            path: p, line: l, ..
        } => {
            assert_eq!(p, path, "{err}");
            assert_eq!(*l, line, "{err}");
        }
        other => panic!("expected Error::Input, got {other:?}"),
    }
    assert_eq!(err.exit_code(), 2);
    let text = err.to_string();
    assert!(!text.contains('\n'), "one line: {text}");
    let prefix = match line {
        Some(l) => format!("{}:{l}: ", path.display()),
        None => format!("{}: ", path.display()),
    };
    assert!(text.starts_with(&prefix), "{text}");
    text
}

const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

fn bad_text(name: &str, text: &str, line: Option<usize>, says: &str) {
    let path = write(name, text.as_bytes());
    let message = refused(&path, line);
    assert!(message.contains(says), "{name}: {message}");
}

#[test]
fn non_finite_coordinates() {
    bad_text(
        "nan",
        "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n",
        Some(2),
        "`nan`",
    );
    bad_text(
        "inf",
        "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        Some(1),
        "finite",
    );
    bad_text(
        "neg_inf",
        "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n",
        Some(2),
        "finite",
    );
    // Overflows the 32-bit floats tobj reads.
    bad_text(
        "overflow",
        "v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n",
        Some(3),
        "finite",
    );
    bad_text(
        "nan_uv",
        &format!("{TRI}vt 0 NaN\nf 1/1 2/1 3/1\n"),
        Some(4),
        "finite",
    );
    bad_text(
        "nan_colour",
        "v 0 0 0 1 1 1\nv 1 0 0 1 nan 1\nv 0 1 0 1 1 1\nf 1 2 3\n",
        Some(2),
        "colour",
    );
}

#[test]
fn bad_and_zero_indices() {
    bad_text("zero", &format!("{TRI}f 0 1 2\n"), Some(4), "index 0");
    bad_text(
        "word",
        &format!("{TRI}f 1 x 3\n"),
        Some(4),
        "`x` is not an index",
    );
    bad_text(
        "float",
        &format!("{TRI}f 1 2.5 3\n"),
        Some(4),
        "not an index",
    );
    bad_text(
        "zero_uv",
        &format!("{TRI}vt 0 0\nf 1/0 2/1 3/1\n"),
        Some(5),
        "index 0",
    );
    bad_text(
        "four_parts",
        &format!("{TRI}f 1/1/1/1 2 3\n"),
        Some(4),
        "more than three",
    );
    bad_text(
        "no_vertex",
        &format!("{TRI}f /1 2 3\n"),
        Some(4),
        "no vertex index",
    );
    bad_text(
        "huge_index",
        &format!("{TRI}f 1 2 99999999999999999999999\n"),
        Some(4),
        "not an index",
    );
}

#[test]
fn out_of_range_indices() {
    bad_text(
        "positive",
        &format!("{TRI}f 1 2 3\nf 1 2 9\nf 1 3 2\n"),
        Some(5),
        "out of range",
    );
    bad_text(
        "negative",
        &format!("{TRI}f -1 -2 -4\n"),
        Some(4),
        "out of range",
    );
    bad_text(
        "uv",
        &format!("{TRI}vt 0 0\nf 1/1 2/2 3/1\n"),
        Some(5),
        "texture coordinate index 2",
    );
    bad_text(
        "normal",
        &format!("{TRI}vn 0 0 1\nf 1//1 2//1 3//7\n"),
        Some(5),
        "normal index 7",
    );
}

#[test]
fn malformed_lines() {
    bad_text(
        "short_vertex",
        "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        Some(1),
        "three coordinates",
    );
    bad_text(
        "five_numbers",
        &format!("{TRI}v 1 2 3 4 5\nf 1 2 3\n"),
        Some(4),
        "found 5 numbers",
    );
    bad_text(
        "zero_weight",
        &format!("v 0 0 0 0\n{TRI}f 2 3 4\n"),
        Some(1),
        "weight",
    );
    bad_text(
        "two_corners",
        &format!("{TRI}f 1 2\n"),
        Some(4),
        "at least three corners",
    );
    bad_text(
        "short_uv",
        &format!("{TRI}vt 0.5\nf 1/1 2/1 3/1\n"),
        Some(4),
        "texture coordinate",
    );
    bad_text(
        "short_normal",
        &format!("{TRI}vn 0 1\nf 1 2 3\n"),
        Some(4),
        "normal",
    );
    bad_text(
        "word_vertex",
        "v 0 0 zero\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        Some(1),
        "`zero` is not a number",
    );
    bad_text(
        "usemtl",
        &format!("{TRI}usemtl\nf 1 2 3\n"),
        Some(4),
        "usemtl",
    );
    bad_text(
        "some_colours",
        "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 1 0 0\nf 1 2 3\n",
        Some(2),
        "some vertices but not others",
    );
}

/// A polygon of more corners than any model has is refused at its line, naming the limit,
/// before it is fanned into triangles.
#[test]
fn huge_polygon_is_refused_naming_the_limit() {
    let n = knit3d::mesh::MAX_FACE_CORNERS + 1;
    let mut text = String::new();
    for i in 0..n {
        let a = i as f64 / n as f64 * std::f64::consts::TAU;
        text.push_str(&format!("v {} {} 0\n", a.cos(), a.sin()));
    }
    text.push('f');
    for i in 1..=n {
        text.push_str(&format!(" {i}"));
    }
    text.push('\n');
    bad_text(
        "huge_polygon",
        &text,
        Some(n + 1),
        &format!("more than {} corners", knit3d::mesh::MAX_FACE_CORNERS),
    );
}

/// Many materials, each named by its own `usemtl`, load (each face its own part).
#[test]
fn many_materials_load() {
    let dir = temp_dir("many_materials");
    let n = 2000;
    let mut mtl = String::new();
    let mut obj = String::from("mtllib many.mtl\n");
    for i in 0..n {
        mtl.push_str(&format!("newmtl m{i}\nKd 0.5 0.5 0.5\n"));
        let x = i as f64;
        obj.push_str(&format!("v {x} 0 0\nv {x} 1 0\nv {} 0 0\n", x + 0.5));
        obj.push_str(&format!(
            "usemtl m{i}\nf {} {} {}\n",
            3 * i + 1,
            3 * i + 2,
            3 * i + 3
        ));
    }
    std::fs::write(dir.join("many.mtl"), mtl).unwrap();
    let path = dir.join("many.obj");
    std::fs::write(&path, obj).unwrap();
    let (mesh, warnings) = load_obj(&path).unwrap();
    assert_eq!(mesh.triangles.len(), n);
    assert_eq!(mesh.materials.len(), n);
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn no_faces() {
    bad_text("vertices_only", TRI, None, "no faces");
    bad_text("lines_only", &format!("{TRI}l 1 2 3\n"), None, "no faces");
    bad_text(
        "comments",
        "# just a comment\n# and another\n",
        None,
        "no faces",
    );
    bad_text(
        "prose",
        "This is not a model.\nIt is a letter.\n",
        None,
        "no faces",
    );
    // Faces exist, but all collapse.
    bad_text(
        "degenerate",
        &format!("{TRI}f 1 1 2\nf 2 3 3\n"),
        None,
        "no faces left",
    );
    bad_text(
        "collinear",
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
        None,
        "no faces left",
    );
    bad_text(
        "one_point",
        "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n",
        None,
        "no faces left",
    );
}

#[test]
fn binary_and_empty_files() {
    bad_text("empty", "", None, "empty");
    bad_text("blank", "  \n\n\t\n", None, "empty");
    let path = write(
        "nul",
        b"v 0 0 0\nv 1 0 0\n\x00\x01\x02\xff\xfe binary\nf 1 2 3\n",
    );
    assert!(refused(&path, Some(3)).contains("binary"));
    let path = write("latin1", b"v 0 0 0\nv 1 0 0\nv 0 1 0\ng caf\xe9\nf 1 2 3\n");
    assert!(refused(&path, Some(4)).contains("binary"));
    let junk: Vec<u8> = (0..4096u32)
        .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
        .collect();
    let path = write("junk", &junk);
    assert!(refused(&path, Some(1)).contains("binary"));
    // A PNG is not a model.
    let png_dir = temp_dir("png");
    let png = png_dir.join("texture.png");
    image::RgbImage::from_pixel(16, 16, image::Rgb([200, 120, 40]))
        .save(&png)
        .unwrap();
    let err = load_obj(&png).unwrap_err();
    assert!(matches!(err, Error::Input { line: Some(1), .. }), "{err}");
}

#[test]
fn missing_file_and_directory() {
    let dir = temp_dir("missing");
    let missing = dir.join("nothing-here.obj");
    assert!(refused(&missing, None).contains("no such file"));
    assert!(refused(&dir, None).contains("directory"));
}

#[test]
fn huge_file_is_refused_before_reading() {
    let dir = temp_dir("huge");
    let path = dir.join("huge.obj");
    let file = std::fs::File::create(&path).unwrap();
    // Sparse: no disk space used, but the length says 1 TB beyond the limit.
    file.set_len(knit3d::mesh::MAX_OBJ_BYTES + (1 << 40))
        .unwrap();
    drop(file);
    assert!(refused(&path, None).contains("too large"));
}

/// Random lines built from OBJ-like tokens never panic the loader: each either loads or is
/// refused as bad input.
#[test]
fn token_soup_never_panics() {
    let tokens = [
        "v", "vt", "vn", "f", "g", "o", "usemtl", "mtllib", "l", "s", "1", "2", "3", "-1", "0",
        "0.5", "nan", "1/1", "1//1", "2/1/1", "-1/-1", "/", "//", "x", "1e40", "4", "\t", "#",
    ];
    let dir = temp_dir("soup");
    let mut state = 12345u64;
    let mut next = move |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n as u64) as usize
    };
    for case in 0..300 {
        let mut text = String::from(TRI);
        for _ in 0..next(12) {
            for _ in 0..1 + next(5) {
                text.push_str(tokens[next(tokens.len())]);
                text.push(' ');
            }
            text.push('\n');
        }
        let path = dir.join(format!("soup{case}.obj"));
        std::fs::write(&path, &text).unwrap();
        match load_obj(&path) {
            Ok((mesh, _)) => assert!(!mesh.triangles.is_empty(), "{text}"),
            Err(Error::Input { path: p, .. }) => assert_eq!(p, path),
            Err(other) => panic!("{other:?} for\n{text}"),
        }
    }
}
