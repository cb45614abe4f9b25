//! `clean` on shapes made here, with known answers: welding, degenerate faces, non-manifold
//! edges and vertices, orientation, and attributes that stay with their faces and vertices.

use glam::DVec3;
use knit3d::mesh::{Material, Mesh, clean};

/// A unit cube, outward: vertex `x + 2y + 4z`.
fn cube() -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let positions = (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
        .collect();
    let triangles = vec![
        [0, 2, 3],
        [0, 3, 1],
        [4, 5, 7],
        [4, 7, 6],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    (positions, triangles)
}

fn mesh(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Mesh {
    Mesh {
        face_group: vec![0; triangles.len()],
        groups: vec!["all".into()],
        positions,
        triangles,
        ..Default::default()
    }
}

/// Every face gets its own three vertices (a triangle soup).
fn soup(m: &Mesh) -> Mesh {
    let mut out = m.clone();
    out.positions = m
        .triangles
        .iter()
        .flat_map(|t| t.map(|v| m.positions[v as usize]))
        .collect();
    out.triangles = (0..m.triangles.len() as u32)
        .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
        .collect();
    out.vertex_colour = m.vertex_colour.as_ref().map(|c| {
        m.triangles
            .iter()
            .flat_map(|t| t.map(|v| c[v as usize]))
            .collect()
    });
    out
}

fn volume(m: &Mesh) -> f64 {
    (0..m.triangles.len())
        .map(|t| {
            let [a, b, c] = m.corners(t);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

/// Every interior edge is used once in each direction.
fn consistently_oriented(m: &Mesh) -> bool {
    let mut directed = std::collections::HashSet::new();
    m.triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .all(|e| directed.insert(e))
}

#[test]
fn a_cube_soup_welds_into_a_closed_cube() {
    let (p, t) = cube();
    let (cleaned, warnings) = clean(soup(&mesh(p, t))).unwrap();
    let stats = cleaned.stats();
    assert_eq!((stats.vertices, stats.faces), (8, 12));
    assert_eq!((stats.boundary_edges, stats.components), (0, 1));
    assert!((volume(&cleaned) - 1.0).abs() < 1e-12);
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn weld_tolerance_is_relative_to_the_size() {
    for scale in [1e-3, 1.0, 1e4] {
        let (p, t) = cube();
        let mut m = soup(&mesh(p.iter().map(|p| *p * scale).collect(), t));
        // Jitter far below the tolerance (1e-6 of the diagonal) welds.
        for (i, p) in m.positions.iter_mut().enumerate() {
            *p += DVec3::splat(scale * 1e-8 * (i % 3) as f64);
        }
        let (cleaned, _) = clean(m).unwrap();
        assert_eq!(cleaned.stats().vertices, 8, "scale {scale}");
    }
    // Two vertices 1e-4 of the diagonal apart stay apart: the cube with a slit stays open.
    let (mut p, t) = cube();
    p.push(p[7] + DVec3::splat(1e-4));
    let mut t2 = t.clone();
    t2[10] = [1, 3, 8];
    let (cleaned, _) = clean(mesh(p, t2)).unwrap();
    assert_eq!(cleaned.stats().vertices, 9);
    assert!(cleaned.stats().boundary_edges > 0);
}

#[test]
fn welding_averages_vertex_colours() {
    let positions = vec![
        DVec3::ZERO,
        DVec3::X,
        DVec3::Y,
        DVec3::ZERO,
        DVec3::Y,
        DVec3::NEG_X,
    ];
    let mut m = mesh(positions, vec![[0, 1, 2], [3, 4, 5]]);
    m.vertex_colour = Some(vec![
        [1.0, 0.0, 0.0],
        [0.0; 3],
        [0.0; 3],
        [0.0, 0.0, 1.0],
        [0.0; 3],
        [0.0; 3],
    ]);
    let (cleaned, _) = clean(m).unwrap();
    assert_eq!(cleaned.positions.len(), 4);
    let colours = cleaned.vertex_colour.unwrap();
    assert_eq!(colours.len(), 4);
    let origin = cleaned
        .positions
        .iter()
        .position(|p| *p == DVec3::ZERO)
        .unwrap();
    assert_eq!(colours[origin], [0.5, 0.0, 0.5]);
}

#[test]
fn inconsistent_and_inside_out_faces_are_flipped_outward() {
    let (p, mut t) = cube();
    // Everything inside out, and then every third face flipped back.
    for (i, f) in t.iter_mut().enumerate() {
        f.swap(1, 2);
        if i % 3 == 0 {
            f.swap(1, 2);
        }
    }
    let (cleaned, _) = clean(mesh(p, t)).unwrap();
    assert!(consistently_oriented(&cleaned));
    assert!((volume(&cleaned) - 1.0).abs() < 1e-12);
}

#[test]
fn an_open_surface_is_oriented_consistently() {
    // A fan disk with alternate faces flipped.
    let n = 12;
    let mut positions = vec![DVec3::ZERO];
    positions.extend((0..n).map(|i| {
        let a = i as f64 * std::f64::consts::TAU / n as f64;
        DVec3::new(a.cos(), a.sin(), 0.0)
    }));
    let triangles = (0..n as u32)
        .map(|i| {
            let (a, b) = (1 + i, 1 + (i + 1) % n as u32);
            if i % 2 == 0 { [0, a, b] } else { [0, b, a] }
        })
        .collect();
    let (cleaned, _) = clean(mesh(positions, triangles)).unwrap();
    assert!(consistently_oriented(&cleaned));
    assert_eq!(cleaned.stats().boundary_loops, 1);
}

#[test]
fn degenerate_and_duplicate_faces_are_dropped_with_their_attributes() {
    let (mut p, mut t) = cube();
    p.push(DVec3::new(0.5, 0.0, 0.0)); // on the edge 0-1: a zero-area face
    t.insert(3, [0, 0, 5]);
    t.insert(7, [0, 8, 1]);
    t.insert(9, t[9]); // a duplicate
    let mut m = mesh(p, t);
    // Each face's group and material say which side of the cube it is on.
    let side = |m: &Mesh, f: usize| {
        let [a, b, c] = m.corners(f);
        let n = (b - a).cross(c - a);
        if n.length() == 0.0 {
            6
        } else {
            n.abs().max_position() as u32 * 2 + (n.max_element() > 0.0) as u32
        }
    };
    m.groups = (0..7).map(|i| format!("side{i}")).collect();
    m.face_group = (0..m.triangles.len()).map(|f| side(&m, f)).collect();
    m.materials = (0..7)
        .map(|i| Material {
            name: format!("m{i}"),
            ..Default::default()
        })
        .collect();
    m.face_material = Some(m.face_group.clone());
    m.corner_uv = Some(
        m.triangles
            .iter()
            .map(|t| {
                t.map(|v| {
                    [
                        m.positions[v as usize].x as f32,
                        m.positions[v as usize].y as f32,
                    ]
                })
            })
            .collect(),
    );
    let (cleaned, warnings) = clean(m).unwrap();
    assert_eq!(cleaned.triangles.len(), 12);
    assert_eq!(cleaned.positions.len(), 8, "the unused vertex goes");
    for f in 0..12 {
        assert_eq!(cleaned.face_group[f], side(&cleaned, f));
        assert_eq!(
            cleaned.face_material.as_ref().unwrap()[f],
            side(&cleaned, f)
        );
        let uv = cleaned.corner_uv.as_ref().unwrap()[f];
        for (corner_uv, v) in uv.iter().zip(cleaned.triangles[f]) {
            let p = cleaned.positions[v as usize];
            assert_eq!(*corner_uv, [p.x as f32, p.y as f32]);
        }
    }
    let text = format!("{warnings:?}");
    assert!(
        text.contains("degenerate") && text.contains("duplicate"),
        "{text}"
    );
}

#[test]
fn uvs_follow_their_corners_when_faces_flip() {
    let (p, mut t) = cube();
    for f in t.iter_mut().step_by(2) {
        f.swap(0, 1);
    }
    let mut m = mesh(p, t);
    let uv = |p: DVec3| [(p.x + 2.0 * p.z) as f32, (p.y + 3.0 * p.z) as f32];
    m.corner_uv = Some(
        m.triangles
            .iter()
            .map(|t| t.map(|v| uv(m.positions[v as usize])))
            .collect(),
    );
    let (cleaned, _) = clean(soup(&m)).unwrap();
    assert!(consistently_oriented(&cleaned));
    for (f, corners) in cleaned.corner_uv.as_ref().unwrap().iter().enumerate() {
        for (corner_uv, v) in corners.iter().zip(cleaned.triangles[f]) {
            assert_eq!(*corner_uv, uv(cleaned.positions[v as usize]));
        }
    }
}

/// Four outward faces of a tetrahedron with these corners.
fn tetrahedron(corners: [u32; 4], positions: &[DVec3]) -> Vec<[u32; 3]> {
    let centre = corners
        .iter()
        .map(|&v| positions[v as usize])
        .sum::<DVec3>()
        / 4.0;
    [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]
        .map(|f| {
            let [a, b, c] = f.map(|i| corners[i]);
            let [pa, pb, pc] = [a, b, c].map(|v| positions[v as usize]);
            if (pb - pa).cross(pc - pa).dot(pa - centre) > 0.0 {
                [a, b, c]
            } else {
                [a, c, b]
            }
        })
        .to_vec()
}

#[test]
fn two_tetrahedra_on_one_edge_come_apart() {
    // Turned about the shared edge so that the angular sort starts at each face in turn.
    for step in 0..8 {
        let turn = glam::DQuat::from_rotation_z(0.3 + step as f64 * std::f64::consts::FRAC_PI_4);
        let positions: Vec<DVec3> = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.2, 0.5),
            DVec3::new(1.0, 1.0, 0.5),
            DVec3::new(-1.0, -0.2, 0.5),
            DVec3::new(-1.0, -1.0, 0.5),
        ]
        .map(|p| turn * p)
        .to_vec();
        let mut triangles = tetrahedron([0, 1, 2, 3], &positions);
        triangles.extend(tetrahedron([0, 1, 4, 5], &positions));
        let m = mesh(positions, triangles);
        assert_eq!(m.stats().non_manifold_edges, 1);
        let (cleaned, warnings) = clean(m).unwrap();
        let stats = cleaned.stats();
        assert_eq!(stats.non_manifold_edges, 0);
        assert_eq!(stats.boundary_edges, 0, "each tetrahedron stays closed");
        assert_eq!((stats.vertices, stats.components), (8, 2), "step {step}");
        assert!(volume(&cleaned) > 0.0);
        let text = format!("{warnings:?}");
        assert!(
            text.contains("non-manifold edge") && text.contains("(0.0000, 0.0000, 0.5000)"),
            "{text}"
        );
    }
}

#[test]
fn three_pages_on_one_spine_become_manifold() {
    let mut positions = vec![DVec3::ZERO, DVec3::Z];
    let mut triangles = Vec::new();
    for i in 0..3 {
        let a = i as f64 * std::f64::consts::TAU / 3.0;
        positions.push(DVec3::new(a.cos(), a.sin(), 0.5));
        triangles.push([0, 1, 2 + i]);
    }
    let (cleaned, warnings) = clean(mesh(positions, triangles)).unwrap();
    assert_eq!(cleaned.stats().non_manifold_edges, 0);
    assert_eq!(cleaned.triangles.len(), 3);
    assert!(format!("{warnings:?}").contains("non-manifold edge"));
}

#[test]
fn a_bowtie_vertex_is_split() {
    let positions = vec![
        DVec3::ZERO,
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(-1.0, 0.0, 0.3),
        DVec3::new(-1.0, -1.0, 0.3),
    ];
    let (cleaned, warnings) = clean(mesh(positions, vec![[0, 1, 2], [0, 3, 4]])).unwrap();
    let stats = cleaned.stats();
    assert_eq!(
        (stats.vertices, stats.components, stats.boundary_loops),
        (6, 2, 2)
    );
    let text = format!("{warnings:?}");
    assert!(
        text.contains("non-manifold vertices") && text.contains("(0.0000, 0.0000, 0.0000)"),
        "{text}"
    );
}

#[test]
fn a_folded_pair_of_faces_is_removed() {
    // A square of two triangles, plus a triangle and its reverse hanging off one edge.
    let positions = vec![
        DVec3::ZERO,
        DVec3::X,
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::Y,
        DVec3::new(0.5, -0.5, 0.7),
    ];
    let triangles = vec![[0, 1, 2], [0, 2, 3], [0, 4, 1], [0, 1, 4]];
    let (cleaned, warnings) = clean(mesh(positions, triangles)).unwrap();
    assert_eq!(cleaned.triangles.len(), 2);
    assert_eq!(cleaned.positions.len(), 4);
    assert!(format!("{warnings:?}").contains("folded"));
}

#[test]
fn bad_meshes_are_errors_not_panics() {
    let (p, t) = cube();
    let mut m = mesh(p.clone(), t.clone());
    m.positions[3].y = f64::NAN;
    assert!(clean(m).is_err());
    let mut m = mesh(p.clone(), t.clone());
    m.triangles[0][1] = 99;
    assert!(clean(m).is_err());
    let mut m = mesh(p.clone(), t.clone());
    m.face_group.pop();
    assert!(clean(m).is_err());
    let mut m = mesh(p, t);
    m.face_group[0] = 5;
    assert!(clean(m).is_err());
    assert!(clean(Mesh::default()).is_err());
}
