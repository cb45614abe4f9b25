//! What an OBJ says beyond triangles: quads and polygons, groups, vertex colours, materials,
//! texture coordinates and textures, and the warnings for missing MTL and texture files.

mod support;

use std::path::{Path, PathBuf};

use knit3d::mesh::load_obj;

/// A fresh, empty directory for one test (removed when dropped).
fn temp_dir(name: &str) -> support::Scratch {
    support::scratch(&format!("mesh-input-{name}"))
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&path, text).unwrap();
    path
}

/// A unit cube of six quads, outward, with groups `top` (the +z face) and `sides`.
const CUBE_QUADS: &str = "\
# a cube of quads
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0
v 0 0 1
v 1 0 1
v 0 1 1
v 1 1 1
g sides
f 1 3 4 2
f 1 2 6 5
f 3 7 8 4
f 1 5 7 3
f 2 4 8 6
g top
f 5 6 8 7
";

fn volume(m: &knit3d::mesh::Mesh) -> f64 {
    (0..m.triangles.len())
        .map(|t| {
            let [a, b, c] = m.corners(t);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

#[test]
fn quads_triangulate_and_groups_are_kept() {
    let dir = temp_dir("quads");
    let (mesh, warnings) = load_obj(&write(&dir, "cube.obj", CUBE_QUADS)).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let stats = mesh.stats();
    assert_eq!(
        (stats.vertices, stats.faces, stats.boundary_edges),
        (8, 12, 0)
    );
    assert!((volume(&mesh) - 1.0).abs() < 1e-6);
    assert_eq!(mesh.groups, vec!["sides".to_string(), "top".to_string()]);
    for (f, &g) in mesh.face_group.iter().enumerate() {
        let on_top = mesh.corners(f).iter().all(|p| p.z == 1.0);
        assert_eq!(mesh.groups[g as usize] == "top", on_top, "face {f}");
    }
    assert_eq!(mesh.face_group.iter().filter(|&&g| g == 1).count(), 2);
}

#[test]
fn polygons_triangulate() {
    // A hexagonal prism: two hexagons and six quads, written with relative indices on top.
    let mut text = String::new();
    for z in [0.0, 1.0] {
        for i in 0..6 {
            let a = i as f64 * std::f64::consts::TAU / 6.0;
            text.push_str(&format!("v {} {} {z}\n", a.cos(), a.sin()));
        }
    }
    text.push_str("o prism\nf 6 5 4 3 2 1\nf -6 -5 -4 -3 -2 -1\n");
    for i in 1..=6 {
        let j = i % 6 + 1;
        text.push_str(&format!("f {i} {j} {} {}\n", j + 6, i + 6));
    }
    let dir = temp_dir("polygons");
    let (mesh, _) = load_obj(&write(&dir, "prism.obj", &text)).unwrap();
    let stats = mesh.stats();
    assert_eq!(
        (stats.vertices, stats.faces, stats.boundary_edges),
        (12, 20, 0)
    );
    let area = 3.0 * 3f64.sqrt() / 2.0;
    assert!((volume(&mesh) - area).abs() < 1e-5, "{}", volume(&mesh));
    assert_eq!(mesh.groups, vec!["prism".to_string()]);
}

#[test]
fn faces_before_any_group_take_the_file_name() {
    let dir = temp_dir("stem");
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\ng lid\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
    let (mesh, _) = load_obj(&write(&dir, "tetra.obj", text)).unwrap();
    assert_eq!(mesh.groups, vec!["tetra".to_string(), "lid".to_string()]);
    assert_eq!(mesh.stats().components, 1, "groups share their vertices");
    assert_eq!(mesh.stats().boundary_edges, 0);
}

#[test]
fn vertex_colours_are_read() {
    let dir = temp_dir("colours");
    let text = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 1 1 1\n\
                f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
    let (mesh, _) = load_obj(&write(&dir, "rgb.obj", text)).unwrap();
    let colours = mesh.vertex_colour.as_ref().unwrap();
    assert_eq!(colours.len(), mesh.positions.len());
    for (p, c) in mesh.positions.iter().zip(colours) {
        let want = match (p.x, p.y, p.z) {
            (1.0, _, _) => [0.0, 1.0, 0.0],
            (_, 1.0, _) => [0.0, 0.0, 1.0],
            (_, _, 1.0) => [1.0, 1.0, 1.0],
            _ => [1.0, 0.0, 0.0],
        };
        assert_eq!(*c, want, "at {p}");
    }
    // 0..255 colours are recognised and scaled.
    let text = "v 0 0 0 255 0 0\nv 1 0 0 0 255 0\nv 0 1 0 0 0 255\nf 1 2 3\n";
    let (mesh, warnings) = load_obj(&write(&dir, "rgb255.obj", text)).unwrap();
    assert!(mesh.vertex_colour.unwrap().iter().all(|c| c.contains(&1.0)));
    assert!(format!("{warnings:?}").contains("0..255"));
}

/// Writes a 2×2 PNG: red, green (top row), blue, white (bottom row).
fn png(path: &Path) {
    let mut img = image::RgbImage::new(2, 2);
    img.put_pixel(0, 0, image::Rgb([255, 0, 0]));
    img.put_pixel(1, 0, image::Rgb([0, 255, 0]));
    img.put_pixel(0, 1, image::Rgb([0, 0, 255]));
    img.put_pixel(1, 1, image::Rgb([255, 255, 255]));
    img.save(path).unwrap();
}

#[test]
fn materials_uvs_and_textures_are_read() {
    let dir = temp_dir("materials");
    // The MTL sits in a subfolder and names its texture relative to itself.
    write(
        &dir,
        "mat/paint.mtl",
        "newmtl red\nKd 0.9 0.1 0.1\nnewmtl picture\nKd 1 1 1\nmap_Kd -s 1 1 1 tex/pic.png\n",
    );
    std::fs::create_dir_all(dir.join("mat/tex")).unwrap();
    png(&dir.join("mat/tex/pic.png"));
    let text = "mtllib mat/paint.mtl\n\
                v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n\
                vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n\
                usemtl red\nf 1/1 3/3 2/2\nf 1/1 2/2 4/4\n\
                usemtl picture\nf 2/2 3/3 4/4\n\
                usemtl red\nf 3/3 1/1 4/4\n";
    let (mesh, warnings) = load_obj(&write(&dir, "painted.obj", text)).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(mesh.materials.len(), 2);
    let red = &mesh.materials[0];
    assert_eq!((red.name.as_str(), red.diffuse), ("red", [0.9, 0.1, 0.1]));
    assert!(red.texture.is_none());
    let picture = &mesh.materials[1];
    let texture = picture.texture.as_ref().expect("the texture loads");
    assert_eq!((texture.width, texture.height), (2, 2));
    assert_eq!(&texture.rgb[..3], &[255, 0, 0], "row 0 is the top row");
    let face_material = mesh.face_material.as_ref().unwrap();
    let uv = mesh.corner_uv.as_ref().unwrap();
    for f in 0..mesh.triangles.len() {
        let corners = mesh.corners(f);
        let is_picture = corners.iter().all(|p| p.x + p.y + p.z == 1.0);
        assert_eq!(face_material[f], u32::from(is_picture), "face {f}");
        // Each corner's uv is the one its vertex was given.
        for k in 0..3 {
            let p = corners[k];
            let want = match (p.x, p.y, p.z) {
                (1.0, _, _) => [1.0, 0.0],
                (_, 1.0, _) => [0.0, 1.0],
                (_, _, 1.0) => [1.0, 1.0],
                _ => [0.0, 0.0],
            };
            assert_eq!(uv[f][k], want);
        }
    }
}

#[test]
fn missing_mtl_and_texture_are_warnings() {
    let dir = temp_dir("missing");
    let body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl skin\nf 1 2 3\n";
    let (mesh, warnings) = load_obj(&write(
        &dir,
        "a.obj",
        &format!("mtllib nowhere.mtl\n{body}"),
    ))
    .unwrap();
    assert_eq!(mesh.triangles.len(), 1);
    let text = format!("{warnings:?}");
    assert!(
        text.contains("nowhere.mtl") && text.contains("no such file"),
        "{text}"
    );
    assert!(
        text.contains("a.obj:5") && text.contains("`skin`"),
        "{text}"
    );

    write(
        &dir,
        "b.mtl",
        "newmtl skin\nKd 0.5 0.5 0.5\nmap_Kd gone.png\n",
    );
    let (mesh, warnings) =
        load_obj(&write(&dir, "b.obj", &format!("mtllib b.mtl\n{body}"))).unwrap();
    assert_eq!(mesh.materials[0].diffuse, [0.5; 3]);
    assert!(mesh.materials[0].texture.is_none());
    assert!(format!("{warnings:?}").contains("gone.png"), "{warnings:?}");

    // A broken MTL line is skipped with its line number, the rest is read.
    write(&dir, "c.mtl", "newmtl skin\nKd 0.5 0.5\nKd 0.2 0.3 0.4\n");
    let (mesh, warnings) =
        load_obj(&write(&dir, "c.obj", &format!("mtllib c.mtl\n{body}"))).unwrap();
    assert_eq!(mesh.materials[0].diffuse, [0.2, 0.3, 0.4]);
    assert!(format!("{warnings:?}").contains("c.mtl:2"), "{warnings:?}");

    // A texture that is not an image.
    write(&dir, "d.mtl", "newmtl skin\nmap_Kd d.mtl\n");
    let (mesh, warnings) =
        load_obj(&write(&dir, "d.obj", &format!("mtllib d.mtl\n{body}"))).unwrap();
    assert!(mesh.materials[0].texture.is_none());
    assert!(format!("{warnings:?}").contains("texture"), "{warnings:?}");
}

#[test]
fn faces_without_a_material_get_a_default_one() {
    let dir = temp_dir("default");
    write(&dir, "m.mtl", "newmtl blue\nKd 0 0 1\n");
    let text = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nusemtl blue\nf 2 4 3\n";
    let (mesh, _) = load_obj(&write(&dir, "m.obj", text)).unwrap();
    let fm = mesh.face_material.as_ref().unwrap();
    let names: Vec<&str> = fm
        .iter()
        .map(|&m| mesh.materials[m as usize].name.as_str())
        .collect();
    assert!(
        names.contains(&"blue") && names.contains(&"default"),
        "{names:?}"
    );
}

#[test]
fn spot_textured_has_its_texture_and_uvs() {
    let Some(path) = support::model("spot/spot_textured.obj") else {
        return;
    };
    let (mesh, warnings) = load_obj(&path).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!((mesh.positions.len(), mesh.triangles.len()), (2930, 5856));
    assert_eq!(mesh.materials.len(), 1);
    let texture = mesh.materials[0]
        .texture
        .as_ref()
        .expect("spot_texture.png");
    assert_eq!(
        texture.rgb.len(),
        (texture.width * texture.height * 3) as usize
    );
    assert!(texture.width >= 256);
    assert!(mesh.face_material.as_ref().unwrap().iter().all(|&m| m == 0));
    let uv = mesh.corner_uv.as_ref().unwrap();
    assert_eq!(uv.len(), mesh.triangles.len());
    // (A few of Spot's UVs stray just outside the unit square.)
    assert!(
        uv.iter()
            .flatten()
            .all(|c| (-0.1..=1.1).contains(&c[0]) && (-0.1..=1.1).contains(&c[1]))
    );
    // UVs are per corner: at the texture's seams one vertex has different UVs in different faces.
    let mut seen: std::collections::HashMap<u32, [f32; 2]> = Default::default();
    let mut seam_corners = 0;
    for (t, corners) in mesh.triangles.iter().zip(uv) {
        for k in 0..3 {
            if *seen.entry(t[k]).or_insert(corners[k]) != corners[k] {
                seam_corners += 1;
            }
        }
    }
    assert!(seam_corners > 0);
    // Spot is mostly cream: the texture under the UVs of most faces is light.
    let sample = |c: [f32; 2]| {
        let x = ((c[0].clamp(0.0, 1.0) * texture.width as f32) as u32).min(texture.width - 1);
        let y =
            (((1.0 - c[1].clamp(0.0, 1.0)) * texture.height as f32) as u32).min(texture.height - 1);
        let i = 3 * (y * texture.width + x) as usize;
        texture.rgb[i..i + 3].iter().map(|&b| b as u32).sum::<u32>()
    };
    let light = uv.iter().filter(|c| sample(c[0]) > 3 * 170).count();
    assert!(light * 2 > uv.len(), "{light} of {}", uv.len());
}

#[test]
fn windows_habits_are_understood() {
    let dir = temp_dir("windows");
    write(&dir, "a.mtl", "newmtl one\nKd 1 0 0\n");
    write(
        &dir,
        "b.mtl",
        "newmtl two\nmap_Kd C:\\Users\\me\\textures\\pic.png\n",
    );
    png(&dir.join("pic.png"));
    // A byte-order mark, CRLF line ends, two MTL files on one line, a Windows texture path.
    let text = "\u{feff}mtllib a.mtl b.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 1 1 0\r\n\
                usemtl one\r\nf 1 2 3\r\nusemtl two\r\nf 2 4 3\r\n";
    let (mesh, warnings) = load_obj(&write(&dir, "win.obj", text)).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(mesh.positions.len(), 4);
    let names: Vec<&str> = mesh.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["one", "two"]);
    assert!(mesh.materials[1].texture.is_some());
}
