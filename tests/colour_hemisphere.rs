//! Painting a hemisphere built in test code, with stitches laid on its latitude circles.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::DVec3;
use knit3d::colour::{self, ColourChange};
use knit3d::mesh::{Material, Mesh, Texture};
use knit3d::pattern::{PatchPattern, Round, Start, Stitch, StitchKind};
use knit3d::settings::Settings;

const R: f64 = 50.0; // mm
const SPLIT_Y: f64 = 25.0; // red above, blue below
const STITCH: f64 = 5.0;

/// The upper half (y ≥ 0) of a sphere of radius `R`, pole at +y, as a latitude–longitude grid.
/// Also gives each triangle's corner UVs: u = longitude / 2π, v = y / R.
fn hemisphere() -> Mesh {
    hemisphere_of(40, 80)
}

fn hemisphere_of(n_lat: usize, n_lon: usize) -> Mesh {
    let mut positions = vec![DVec3::new(0.0, R, 0.0)];
    let mut uvs = vec![[0.5f32, 1.0]];
    for i in 1..=n_lat {
        let theta = FRAC_PI_2 * i as f64 / n_lat as f64;
        for j in 0..=n_lon {
            let phi = TAU * j as f64 / n_lon as f64;
            positions.push(
                R * DVec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                ),
            );
            uvs.push([(j as f64 / n_lon as f64) as f32, theta.cos() as f32]);
        }
    }
    let ring = |i: usize, j: usize| (1 + (i - 1) * (n_lon + 1) + j) as u32;
    let mut triangles = Vec::new();
    for j in 0..n_lon {
        triangles.push([0, ring(1, j + 1), ring(1, j)]);
    }
    for i in 1..n_lat {
        for j in 0..n_lon {
            let (a, b, c, d) = (
                ring(i, j),
                ring(i, j + 1),
                ring(i + 1, j),
                ring(i + 1, j + 1),
            );
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    let corner_uv = triangles
        .iter()
        .map(|t| t.map(|v| uvs[v as usize]))
        .collect();
    Mesh {
        face_group: vec![0; triangles.len()],
        groups: vec!["dome".into()],
        corner_uv: Some(corner_uv),
        positions,
        triangles,
        ..Mesh::default()
    }
}

fn red_above_blue_below(mut mesh: Mesh) -> Mesh {
    mesh.vertex_colour = Some(
        mesh.positions
            .iter()
            .map(|p| {
                if p.y > SPLIT_Y {
                    [1.0, 0.0, 0.0]
                } else {
                    [0.0, 0.0, 1.0]
                }
            })
            .collect(),
    );
    mesh
}

/// Rounds on latitude circles one row apart (arc length) from the pole, each with as many
/// stitches as fit; round 1 is a magic ring of 6.
fn latitude_pattern() -> PatchPattern {
    let mut rounds = Vec::new();
    let mut k = 1;
    loop {
        let theta = k as f64 * STITCH / R;
        if theta > FRAC_PI_2 {
            break;
        }
        let n = ((TAU * R * theta.sin() / STITCH).round() as usize).max(6);
        let stitches = (0..n)
            .map(|j| {
                let phi = TAU * (j as f64 + 0.5 * k as f64) / n as f64;
                let p = R * DVec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                );
                Stitch {
                    kind: StitchKind::Sc,
                    into: if k == 1 { 0 } else { 1 },
                    makes: 1,
                    colour: 0,
                    pos: p.as_vec3().to_array(),
                }
            })
            .collect();
        rounds.push(Round { stitches });
        k += 1;
    }
    PatchPattern {
        name: "dome".into(),
        start: Start::MagicRing,
        rounds,
    }
}

fn stitches(p: &PatchPattern) -> impl Iterator<Item = &Stitch> {
    p.rounds.iter().flat_map(|r| &r.stitches)
}

#[test]
fn red_above_and_blue_below() {
    let mesh = red_above_blue_below(hemisphere());
    let mut patterns = vec![latitude_pattern()];
    let colour::Painted { palette, warnings } =
        colour::paint(&mesh, &mut patterns, &[], Settings::default().max_colours);
    assert!(warnings.is_empty(), "{warnings:?}");
    let names: Vec<&str> = palette.iter().map(|y| y.name.as_str()).collect();
    assert_eq!(palette.len(), 2, "{palette:?}");
    let red = names.iter().position(|n| *n == "red").expect("a red yarn");
    let blue = names
        .iter()
        .position(|n| *n == "blue")
        .expect("a blue yarn");
    // The palette is ordered by stitches, most first.
    let count = |c: usize| {
        stitches(&patterns[0])
            .filter(|s| s.colour as usize == c)
            .count()
    };
    assert!(count(0) >= count(1));
    let mut checked = 0;
    for s in stitches(&patterns[0]) {
        let y = s.pos[1] as f64;
        if y > SPLIT_Y + STITCH {
            assert_eq!(s.colour as usize, red, "stitch at y = {y}");
            checked += 1;
        } else if y < SPLIT_Y - STITCH {
            assert_eq!(s.colour as usize, blue, "stitch at y = {y}");
            checked += 1;
        }
    }
    assert!(checked > stitches(&patterns[0]).count() * 3 / 4);
    // Latitude rounds cross the border between two rounds: one change, red to blue.
    let changes = colour::changes(&patterns[0]);
    assert_eq!(changes.len(), 1, "{changes:?}");
    let ColourChange {
        round,
        stitch,
        from,
        to,
    } = changes[0];
    assert_eq!((from as usize, to as usize, stitch), (red, blue, 1));
    let first_blue = &patterns[0].rounds[round - 1].stitches[0];
    assert!((first_blue.pos[1] as f64) < SPLIT_Y);
    assert!((patterns[0].rounds[round - 2].stitches[0].pos[1] as f64) > SPLIT_Y);
}

#[test]
fn a_coarse_mesh_blends_red_into_blue_but_no_purple_yarn_comes_of_it() {
    // Triangles 10 mm tall: the interpolated vertex colours make a purple band a round or two
    // wide between red and blue. It is a blend, not a yarn.
    let mesh = red_above_blue_below(hemisphere_of(8, 24));
    let mut patterns = vec![latitude_pattern()];
    let colour::Painted { palette, .. } =
        colour::paint(&mesh, &mut patterns, &[], Settings::default().max_colours);
    let mut names: Vec<&str> = palette.iter().map(|y| y.name.as_str()).collect();
    names.sort();
    assert_eq!(names, ["blue", "red"], "{palette:?}");
    for s in stitches(&patterns[0]) {
        let y = s.pos[1] as f64;
        let name = palette[s.colour as usize].name.as_str();
        if y > SPLIT_Y + 2.0 * STITCH {
            assert_eq!(name, "red", "y = {y}");
        } else if y < SPLIT_Y - 2.0 * STITCH {
            assert_eq!(name, "blue", "y = {y}");
        }
    }
}

#[test]
fn a_texture_is_read_with_v_zero_at_the_bottom() {
    // Top row of the image green, bottom row yellow: v = y / R, so the pole is green.
    let mut mesh = hemisphere();
    let green = [50u8, 150, 60];
    let yellow = [250u8, 215, 50];
    mesh.materials = vec![Material {
        name: "paint".into(),
        diffuse: [1.0, 1.0, 1.0],
        texture: Some(Texture {
            width: 1,
            height: 2,
            rgb: [green, yellow].concat(),
        }),
    }];
    mesh.face_material = Some(vec![0; mesh.triangles.len()]);
    let mut patterns = vec![latitude_pattern()];
    let colour::Painted { palette, .. } =
        colour::paint(&mesh, &mut patterns, &[], Settings::default().max_colours);
    let name_at = |s: &Stitch| palette[s.colour as usize].name.as_str();
    let top = &patterns[0].rounds[0].stitches[0];
    let bottom = patterns[0].rounds.last().unwrap().stitches.last().unwrap();
    assert_eq!(name_at(top), "green");
    assert_eq!(name_at(bottom), "yellow");
}

#[test]
fn a_material_colour_paints_its_faces() {
    let mut mesh = hemisphere();
    mesh.corner_uv = None;
    mesh.materials = vec![
        Material {
            name: "a".into(),
            diffuse: [0.1, 0.3, 0.6],
            texture: None,
        },
        Material {
            name: "b".into(),
            diffuse: [0.9, 0.5, 0.1],
            texture: None,
        },
    ];
    // Faces whose centroid is in x > 0 get material b.
    let faces = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            u32::from((a + b + c).x > 0.0)
        })
        .collect();
    mesh.face_material = Some(faces);
    let mut patterns = vec![latitude_pattern()];
    let colour::Painted { palette, .. } =
        colour::paint(&mesh, &mut patterns, &[], Settings::default().max_colours);
    assert_eq!(palette.len(), 2, "{palette:?}");
    for s in stitches(&patterns[0]) {
        let x = s.pos[0] as f64;
        let want = if x > STITCH {
            [230, 128, 26]
        } else if x < -STITCH {
            [26, 77, 153]
        } else {
            continue;
        };
        let got = palette[s.colour as usize].rgb;
        assert!(
            got.iter()
                .zip(want)
                .all(|(g, w)| (*g as i32 - w).abs() <= 3),
            "{got:?} {want:?}"
        );
    }
}

#[test]
fn a_solid_patch_colour_overrides_the_paint() {
    let mesh = red_above_blue_below(hemisphere());
    let mut patterns = vec![latitude_pattern()];
    let green = colour::parse_colour("green").unwrap();
    let solid = vec![("dome".to_string(), green)];
    let colour::Painted { palette, warnings } = colour::paint(
        &mesh,
        &mut patterns,
        &solid,
        Settings::default().max_colours,
    );
    assert!(warnings.is_empty());
    assert_eq!(palette.len(), 1);
    assert_eq!((palette[0].name.as_str(), palette[0].rgb), ("green", green));
    assert!(stitches(&patterns[0]).all(|s| s.colour == 0));
    assert!(colour::changes(&patterns[0]).is_empty());
}

#[test]
fn a_model_without_paint_gets_one_default_yarn() {
    let mesh = hemisphere();
    let mut patterns = vec![latitude_pattern()];
    for s in patterns[0].rounds.iter_mut().flat_map(|r| &mut r.stitches) {
        s.colour = 7;
    }
    let colour::Painted { palette, .. } =
        colour::paint(&mesh, &mut patterns, &[], Settings::default().max_colours);
    assert_eq!(palette.len(), 1);
    assert_eq!(palette[0].name, "cream");
    assert!(stitches(&patterns[0]).all(|s| s.colour == 0));
}

#[test]
fn a_speck_merges_into_what_surrounds_it() {
    // One vertex near the pole painted black: the dot is smaller than a stitch.
    let mut mesh = hemisphere();
    let dot = mesh
        .positions
        .iter()
        .position(|p| (p.y - R * (0.3f64).cos()).abs() < 0.5 && p.x > 0.0 && p.z.abs() < 1.0)
        .unwrap();
    let mut colours = vec![[1.0, 0.0, 0.0]; mesh.positions.len()];
    colours[dot] = [0.0, 0.0, 0.0];
    mesh.vertex_colour = Some(colours);
    // Put a stitch right on it.
    let mut patterns = vec![latitude_pattern()];
    let p = mesh.positions[dot].as_vec3().to_array();
    patterns[0].rounds[2].stitches[0].pos = p;
    let colour::Painted { palette, .. } =
        colour::paint(&mesh, &mut patterns, &[], Settings::default().max_colours);
    assert_eq!(palette.len(), 1, "{palette:?}");
    assert_eq!(palette[0].name, "red");
}

#[test]
fn fewer_colours_when_asked() {
    // Six bands of six colours, quantised to at most three yarns.
    let mut mesh = hemisphere();
    let bands = [
        [1.0, 0.0, 0.0],
        [1.0, 0.5, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 0.6, 0.0],
        [0.0, 0.0, 1.0],
        [0.5, 0.0, 0.5],
    ];
    mesh.vertex_colour = Some(
        mesh.positions
            .iter()
            .map(|p| {
                let theta = (p.y / R).clamp(-1.0, 1.0).acos();
                bands[((theta / FRAC_PI_2 * 6.0) as usize).min(5)]
            })
            .collect(),
    );
    let mut settings = Settings::default();
    let mut six = vec![latitude_pattern()];
    let colour::Painted { palette, .. } = colour::paint(&mesh, &mut six, &[], settings.max_colours);
    assert_eq!(palette.len(), 6, "{palette:?}");
    settings.max_colours = 3;
    let mut three = vec![latitude_pattern()];
    let colour::Painted { palette, .. } =
        colour::paint(&mesh, &mut three, &[], settings.max_colours);
    assert_eq!(palette.len(), 3, "{palette:?}");
    assert!(stitches(&three[0]).all(|s| (s.colour as usize) < 3));
    // Deterministic.
    let mut again = vec![latitude_pattern()];
    let colour::Painted {
        palette: palette2, ..
    } = colour::paint(&mesh, &mut again, &[], settings.max_colours);
    assert_eq!(palette, palette2);
    assert_eq!(three, again);
    let _ = PI;
}

/// Cream, with two black eyes of `EYE_MM` between round 10 and 11, 7 stitches apart, and a
/// black nose below them: vertex paint on a fine hemisphere.
fn a_face() -> (Mesh, PatchPattern) {
    const EYE_MM: f64 = 9.0;
    let mut mesh = hemisphere_of(80, 240);
    let pattern = latitude_pattern();
    let theta = 10.5 * STITCH / R;
    // Round 10's stitches are 2π/n apart in longitude: the eyes are 7 of them apart.
    let n = pattern.rounds[9].stitches.len() as f64;
    let half = 3.5 * TAU / n;
    let on = |theta: f64, phi: f64| {
        R * DVec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        )
    };
    let eyes = [on(theta, PI - half), on(theta, PI + half)];
    let nose = on(theta + 3.0 * STITCH / R, PI);
    mesh.vertex_colour = Some(
        mesh.positions
            .iter()
            .map(|p| {
                let eye = eyes.iter().any(|e| e.distance(*p) <= EYE_MM / 2.0);
                if eye || nose.distance(*p) <= 3.5 {
                    [0.05, 0.05, 0.05]
                } else {
                    [0.95, 0.9, 0.8]
                }
            })
            .collect(),
    );
    (mesh, pattern)
}

#[test]
fn two_dark_dots_become_safety_eyes_placed_by_round_and_a_third_a_nose() {
    let (mesh, pattern) = a_face();
    let patterns = vec![pattern];
    let found = colour::find_face(&mesh, &patterns, &[], STITCH);
    let face = &found.face;
    assert_eq!(face.eyes.len(), 2, "{face:?}");
    for eye in &face.eyes {
        assert_eq!(eye.patch, "dome");
        assert_eq!(eye.round, 10, "{eye:?}");
        assert!((8.0..=10.0).contains(&eye.painted_mm), "{eye:?}");
        assert_eq!(eye.size_mm, 9, "{eye:?}");
    }
    let n = patterns[0].rounds[9].stitches.len();
    let (a, b) = (face.eyes[0].stitch, face.eyes[1].stitch);
    let apart = a.abs_diff(b).min(n - a.abs_diff(b));
    assert!((6..=8).contains(&apart), "{a} and {b} of {n}");
    assert_eq!(face.embroidery.len(), 1, "{face:?}");
    let nose = &face.embroidery[0];
    assert_eq!(
        (nose.what.as_str(), nose.stitch, nose.yarn.as_str()),
        ("nose", knit3d::project::EmbroideryStitch::Satin, "black")
    );
    assert!((12..=14).contains(&nose.centre[0]), "{nose:?}");
    // The stitches under the eyes and the nose are hidden from the colour plan; no others.
    let hidden = found.hidden[0].iter().filter(|h| **h).count();
    assert!((3..=20).contains(&hidden), "{hidden} hidden");
}

#[test]
fn dark_patches_without_a_pair_are_no_face() {
    // One dark dot is a spot, not an eye; the colour plan keeps it or not.
    let (mut mesh, pattern) = a_face();
    let colours = mesh.vertex_colour.as_mut().unwrap();
    for (c, p) in colours.iter_mut().zip(&mesh.positions) {
        if p.z > 0.0 {
            *c = [0.95, 0.9, 0.8];
        }
    }
    let found = colour::find_face(&mesh, &[pattern], &[], STITCH);
    assert!(found.face.is_empty(), "{:?}", found.face);
    assert!(found.hidden[0].iter().all(|h| !h));
}
