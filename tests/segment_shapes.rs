//! Segmentation on analytic shapes with known answers.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;

use glam::DVec3;
use knit3d::mesh::Mesh;
use knit3d::seams::{self, NamedPatch, Seam, SeamFile};
use knit3d::segment::{Patch, Patches, Topology, segment};

/// A unit sphere: an octahedron subdivided `levels` times, projected, outward-facing.
fn sphere(levels: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut pos = vec![
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
    ];
    let mut tris: Vec<[u32; 3]> = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::new();
        for t in &tris {
            let m = [0, 1, 2].map(|i| {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    pos.push(((pos[a as usize] + pos[b as usize]) / 2.0).normalize());
                    pos.len() as u32 - 1
                })
            });
            next.push([t[0], m[0], m[2]]);
            next.push([m[0], t[1], m[1]]);
            next.push([m[2], m[1], t[2]]);
            next.push([m[0], m[1], m[2]]);
        }
        tris = next;
    }
    (pos, tris)
}

fn mesh(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Mesh {
    let n = triangles.len();
    Mesh {
        positions,
        triangles,
        face_group: vec![0; n],
        groups: vec!["default".into()],
        ..Default::default()
    }
}

/// A closed cylinder of radius 1 from z = -h/2 to h/2 with flat caps, `n` around, `rings`
/// rings along it (caps are fans around their centres).
fn capped_cylinder(n: usize, rings: usize, h: f64) -> Mesh {
    let mut pos = Vec::new();
    for r in 0..=rings {
        let z = -h / 2.0 + h * r as f64 / rings as f64;
        for i in 0..n {
            let a = 2.0 * PI * i as f64 / n as f64;
            pos.push(DVec3::new(a.cos(), a.sin(), z));
        }
    }
    let idx = |r: usize, i: usize| (r * n + i % n) as u32;
    let mut tris = Vec::new();
    for r in 0..rings {
        for i in 0..n {
            tris.push([idx(r, i), idx(r, i + 1), idx(r + 1, i + 1)]);
            tris.push([idx(r, i), idx(r + 1, i + 1), idx(r + 1, i)]);
        }
    }
    let bottom = pos.len() as u32;
    pos.push(DVec3::new(0.0, 0.0, -h / 2.0));
    let top = pos.len() as u32;
    pos.push(DVec3::new(0.0, 0.0, h / 2.0));
    for i in 0..n {
        tris.push([bottom, idx(0, i + 1), idx(0, i)]);
        tris.push([top, idx(rings, i), idx(rings, i + 1)]);
    }
    mesh(pos, tris)
}

fn seams(text: &str) -> SeamFile {
    seams::parse(text, Path::new("test.seams.ron")).unwrap()
}

fn by_name<'a>(p: &'a Patches, name: &str) -> &'a Patch {
    p.patches
        .iter()
        .find(|x| x.name == name)
        .unwrap_or_else(|| panic!("no patch {name}: {:?}", names(p)))
}

fn names(p: &Patches) -> Vec<&str> {
    p.patches.iter().map(|x| x.name.as_str()).collect()
}

/// Every undirected edge of `triangles` is used exactly twice (a closed surface), and every
/// directed edge once (consistent orientation).
fn assert_closed_oriented(patch: &Patch) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &patch.triangles {
        for i in 0..3 {
            *directed.entry((t[i], t[(i + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(
            n, 1,
            "{}: directed edge {a}->{b} used {n} times",
            patch.name
        );
    }
    let open: Vec<_> = directed
        .keys()
        .filter(|(a, b)| !directed.contains_key(&(*b, *a)))
        .collect();
    // After filling, only the outer boundary is open.
    let outer = patch.boundaries.first().map_or(0, |b| b.vertices.len());
    assert_eq!(open.len(), outer, "{}", patch.name);
}

fn assert_on_sphere_plane(patch: &Patch, z: f64) {
    for b in &patch.boundaries {
        for &v in &b.vertices {
            let p = patch.positions[v as usize];
            assert!(
                (p.z - z).abs() < 1e-9,
                "{}: boundary point {p} not on z = {z}",
                patch.name
            );
        }
    }
}

#[test]
fn sphere_cut_by_one_plane_gives_two_disks_with_the_circle_as_boundary() {
    let (pos, tris) = sphere(4);
    let m = mesh(pos, tris);
    let z = 0.3;
    let s = seams(&format!(
        "(seams: [Plane(name: \"equator\", point: (0, 0, {z}), normal: (0, 0, 1), radius: 5)],
          patches: [(name: \"top\", inside: (0, 0, 1)), (name: \"bottom\", inside: (0, 0, -1))])"
    ));
    let p = segment(&m, Some(&s)).unwrap();
    assert_eq!(names(&p), ["top", "bottom"]);
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    let circle = 2.0 * PI * (1.0f64 - z * z).sqrt();
    for patch in &p.patches {
        assert_eq!(patch.topology, Topology::Disk, "{}", patch.name);
        assert_eq!(patch.euler, 1);
        assert_eq!(patch.boundaries.len(), 1);
        let len = patch.boundaries[0].length;
        // The cut of a polyhedral sphere (level 4: edges ~0.1) lies just inside the circle.
        assert!(
            (len - circle).abs() / circle < 0.01,
            "{}: {len} vs {circle}",
            patch.name
        );
        assert_on_sphere_plane(patch, z);
        assert_eq!(
            patch.boundaries[0].neighbour,
            Some(1 - p.patches.iter().position(|q| q.name == patch.name).unwrap())
        );
        assert_closed_oriented(patch);
    }
    // Areas add up to the mesh's; the cap above z is the smaller.
    let total: f64 = p.patches.iter().map(|x| x.area).sum();
    // (Vertices within a few per cent of an edge of the plane are moved onto it.)
    assert!((total - m.area()).abs() < 1e-3 * total);
    assert!(by_name(&p, "top").area < by_name(&p, "bottom").area);
    let ratio = by_name(&p, "top").area / total;
    assert!((ratio - (1.0 - z) / 2.0).abs() < 0.01, "{ratio}");
    assert_eq!(p.seams.len(), 1);
    assert_eq!(p.seams[0].patches, [0, 1]);
    let c = &p.seams[0].curve;
    assert_eq!(c.first(), c.last(), "a whole shared loop is closed");
    // Every cut triangle remembers its source face.
    for patch in &p.patches {
        assert!(
            patch
                .source_face
                .iter()
                .all(|f| f.is_some_and(|f| (f as usize) < m.triangles.len()))
        );
    }
}

#[test]
fn a_plane_through_mesh_vertices_cuts_along_existing_edges() {
    // The octahedral sphere has a ring of vertices and edges exactly on z = 0.
    let (pos, tris) = sphere(3);
    let m = mesh(pos, tris);
    let p = segment(
        &m,
        Some(&seams(
            "(seams: [Plane(point: (0, 0, 0), normal: (0, 0, 1), radius: 2)])",
        )),
    )
    .unwrap();
    assert_eq!(p.patches.len(), 2);
    for patch in &p.patches {
        assert_eq!(patch.topology, Topology::Disk);
        assert_eq!(patch.faces, m.triangles.len() / 2, "no triangle was split");
        assert_on_sphere_plane(patch, 0.0);
    }
    assert_eq!(names(&p), ["patch 1", "patch 2"]);
}

#[test]
fn crossing_planes_quarter_the_sphere() {
    let (pos, tris) = sphere(4);
    let m = mesh(pos, tris);
    let s = seams(
        "(seams: [Plane(point: (0.01, 0, 0), normal: (1, 0, 0), radius: 3), Plane(point: (0, 0.02, 0), normal: (0, 1, 0), radius: 3)])",
    );
    let p = segment(&m, Some(&s)).unwrap();
    assert_eq!(p.patches.len(), 4, "{:?}", names(&p));
    for patch in &p.patches {
        assert_eq!(patch.topology, Topology::Disk, "{}", patch.name);
        // Two half great circles (almost: the planes are slightly off centre).
        let len = patch.boundaries[0].length;
        assert!((len - 2.0 * PI).abs() < 0.1, "{}: {len}", patch.name);
    }
    // Each quarter meets two others along a curve; opposite quarters meet at the poles only.
    let mut pairs: Vec<[usize; 2]> = p.seams.iter().map(|s| s.patches).collect();
    pairs.sort();
    pairs.dedup();
    assert_eq!(pairs.len(), 4, "{pairs:?}");
}

#[test]
fn capped_cylinder_cut_near_both_ends_gives_two_cups_and_a_tube() {
    let m = capped_cylinder(48, 16, 4.0);
    let s = seams(
        "(seams: [Plane(name: \"low\", point: (0, 0, -1.3), normal: (0, 0, -1), radius: 1.5),
                  Plane(name: \"high\", point: (0, 0, 1.3), normal: (0, 0, 1), radius: 1.5)],
          patches: [(name: \"tube\", inside: (1, 0, 0)), (name: \"top\", inside: (0, 0, 2)), (name: \"bottom\", inside: (0, 0, -2))])",
    );
    let p = segment(&m, Some(&s)).unwrap();
    assert_eq!(names(&p), ["tube", "top", "bottom"]);
    let ring = 48.0 * 2.0 * (PI / 48.0).sin();
    for name in ["top", "bottom"] {
        let cup = by_name(&p, name);
        assert_eq!(cup.topology, Topology::Disk);
        assert!(
            (cup.boundaries[0].length - ring).abs() < 1e-9,
            "{}",
            cup.boundaries[0].length
        );
        // The cup is the cap plus the side up to the cut: π + 2π·0.7.
        assert!(
            (cup.area - (PI * (PI / 48.0).sin() * (PI / 48.0).cos() * 48.0 / PI + ring * 0.7))
                .abs()
                < 1e-6,
            "{}",
            cup.area
        );
    }
    let tube = by_name(&p, "tube");
    assert_eq!(tube.topology, Topology::DiskWithHoles { holes: 1 });
    assert_eq!(tube.euler, 0);
    assert_eq!(tube.boundaries.len(), 2);
    assert!((tube.area - ring * 2.6).abs() < 1e-9);
    // One hole filled with a fan around one new vertex.
    let hole = &tube.boundaries[1];
    assert_eq!(tube.triangles.len(), tube.faces + hole.vertices.len());
    assert_eq!(
        tube.source_face.iter().filter(|f| f.is_none()).count(),
        hole.vertices.len()
    );
    assert_closed_oriented(tube);
    let neighbours: Vec<_> = tube
        .boundaries
        .iter()
        .map(|b| b.neighbour.unwrap())
        .collect();
    assert!(
        neighbours == [1, 2] || neighbours == [2, 1],
        "{neighbours:?}"
    );
    assert_eq!(
        p.seams.iter().map(|s| s.patches).collect::<Vec<_>>(),
        [[0, 1], [0, 2]]
    );
}

#[test]
fn a_closed_patch_is_workable_with_no_warning() {
    let m = capped_cylinder(24, 8, 4.0);
    let p = segment(&m, None).unwrap();
    assert_eq!(p.patches.len(), 1);
    assert_eq!(p.patches[0].topology, Topology::Sphere);
    assert_eq!(p.patches[0].euler, 2);
    assert!(p.patches[0].topology.is_workable());
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    assert_eq!(p.patches[0].name, "patch 1");
}

/// A unit sphere pushed out into two legs pointing down-left and down-right.
fn two_legs() -> Mesh {
    let (pos, tris) = sphere(5);
    let legs = [
        DVec3::new(0.45, -1.0, 0.0).normalize(),
        DVec3::new(-0.45, -1.0, 0.0).normalize(),
    ];
    let pos = pos
        .into_iter()
        .map(|p| {
            let bump: f64 = legs
                .iter()
                .map(|l| 1.2 * (-(p.angle_between(*l) / 0.28).powi(2)).exp())
                .sum();
            p * (1.0 + bump)
        })
        .collect();
    mesh(pos, tris)
}

#[test]
fn a_plane_with_a_small_radius_cuts_only_one_leg() {
    let m = two_legs();
    // y = -1.6 crosses both legs; the radius reaches only the right one.
    let p = segment(
        &m,
        Some(&seams("(seams: [Plane(name: \"right leg\", point: (0.75, -1.6, 0), normal: (0.3, -1, 0), radius: 0.5)], patches: [(name: \"leg\", inside: (0.9, -2, 0))])")),
    )
    .unwrap();
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    assert_eq!(names(&p), ["leg", "patch 1"]);
    assert_eq!(by_name(&p, "leg").topology, Topology::Disk);
    assert_eq!(by_name(&p, "patch 1").topology, Topology::Disk);
    assert!(by_name(&p, "leg").positions.iter().all(|q| q.x > 0.3));

    // The same plane with a big radius also meets the other leg (a piece the radius includes).
    let p = segment(
        &m,
        Some(&seams(
            "(seams: [Plane(point: (0, -1.6, 0), normal: (0, -1, 0), radius: 3)])",
        )),
    )
    .unwrap();
    assert_eq!(p.patches.len(), 3);
    let body = &p.patches[0];
    assert_eq!(body.topology, Topology::DiskWithHoles { holes: 1 });
    assert_closed_oriented(body);

    // Too small a radius: nothing is cut, and the warning says why.
    let p = segment(
        &m,
        Some(&seams("(seams: [Plane(name: \"tiny\", point: (0.75, -1.6, 0), normal: (0.3, -1, 0), radius: 0.05)])")),
    )
    .unwrap();
    assert_eq!(p.patches.len(), 1);
    assert!(
        p.warnings
            .iter()
            .any(|w| w.message.contains("seam 1 \"tiny\" cuts nothing")
                && w.message.contains("radius larger than")),
        "{:?}",
        p.warnings
    );
    // Far from the surface: nothing is cut either.
    let p = segment(
        &m,
        Some(&seams(
            "(seams: [Plane(point: (9, 9, 9), normal: (0, 1, 0), radius: 1)])",
        )),
    )
    .unwrap();
    assert!(
        p.warnings
            .iter()
            .any(|w| w.message.contains("does not meet")),
        "{:?}",
        p.warnings
    );
}

#[test]
fn a_closed_line_on_the_sphere_follows_great_circle_arcs() {
    let (pos, tris) = sphere(4);
    let m = mesh(pos, tris);
    let pts: Vec<DVec3> = (0..6)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / 6.0;
            DVec3::new(0.8 * a.cos(), 0.8 * a.sin(), 0.6)
        })
        .collect();
    let text = format!(
        "(seams: [Line(name: \"cap\", closed: true, points: [{}])], patches: [(name: \"cap\", inside: (0, 0, 1))])",
        pts.iter()
            .map(|p| format!("({}, {}, {})", p.x, p.y, p.z))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let p = segment(&m, Some(&seams(&text))).unwrap();
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    assert_eq!(names(&p), ["cap", "patch 1"]);
    // Six great-circle arcs between the snapped points (on the polyhedron, slightly shorter).
    let arcs: f64 = (0..6).map(|i| pts[i].angle_between(pts[(i + 1) % 6])).sum();
    for patch in &p.patches {
        assert_eq!(patch.topology, Topology::Disk);
        let len = patch.boundaries[0].length;
        assert!((len - arcs).abs() / arcs < 0.01, "{len} vs {arcs}");
    }
}

#[test]
fn an_open_line_from_seam_to_seam_splits_a_hemisphere() {
    let (pos, tris) = sphere(4);
    let m = mesh(pos, tris);
    // Its ends are near (not on) the equator: they are snapped onto the cut.
    let s = seams(
        "(seams: [Plane(name: \"equator\", point: (0, 0, 0.05), normal: (0, 0, 1), radius: 2),
                  Line(name: \"meridian\", points: [(1, 0, 0.08), (0, 0, 1.1), (-1, 0, 0.08)])])",
    );
    let p = segment(&m, Some(&s)).unwrap();
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    assert_eq!(p.patches.len(), 3);
    for patch in &p.patches {
        assert_eq!(patch.topology, Topology::Disk, "{}", patch.name);
    }
    // The two quarters have the same area (the meridian runs through the pole).
    let a = &p.patches;
    assert!(
        (a[1].area - a[2].area).abs() / a[1].area < 0.02,
        "{} {}",
        a[1].area,
        a[2].area
    );

    // A line that ends in the middle of the surface is a slit, and says so.
    let s = seams("(seams: [Line(name: \"slit\", points: [(1, 0, 0.3), (0, 0, 1.1)])])");
    let p = segment(&m, Some(&s)).unwrap();
    assert_eq!(p.patches.len(), 1);
    assert_eq!(
        p.patches[0].topology,
        Topology::Disk,
        "a slit opens the sphere"
    );
    assert_eq!(
        p.warnings
            .iter()
            .filter(|w| w.message.contains("slit"))
            .count(),
        2,
        "{:?}",
        p.warnings
    );
}

#[test]
fn without_a_seam_file_groups_or_components_are_the_patches() {
    let (pos, tris) = sphere(3);
    let mut m = mesh(pos.clone(), tris.clone());
    m.groups = vec!["north".into(), "south".into()];
    m.face_group = tris
        .iter()
        .map(|t| u32::from(t.iter().map(|&v| pos[v as usize].z).sum::<f64>() < 0.0))
        .collect();
    let p = segment(&m, None).unwrap();
    assert_eq!(names(&p), ["north", "south"]);
    assert!(p.patches.iter().all(|x| x.topology == Topology::Disk));

    // Two separate spheres, one group: two closed patches, each worked pole to pole.
    let n = pos.len() as u32;
    let mut pos2 = pos.clone();
    pos2.extend(pos.iter().map(|p| *p * 0.5 + DVec3::new(5.0, 0.0, 0.0)));
    let mut tris2 = tris.clone();
    tris2.extend(tris.iter().map(|t| t.map(|v| v + n)));
    let p = segment(&mesh(pos2, tris2), None).unwrap();
    assert_eq!(names(&p), ["patch 1", "patch 2"]);
    assert!(p.patches[0].area > p.patches[1].area, "ordered by size");
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
}

#[test]
fn two_names_for_one_patch_warn() {
    let (pos, tris) = sphere(2);
    let m = mesh(pos, tris);
    let s =
        seams("(patches: [(name: \"a\", inside: (0, 0, 1)), (name: \"b\", inside: (0, 0, -1))])");
    let p = segment(&m, Some(&s)).unwrap();
    assert_eq!(names(&p), ["a"]);
    assert!(
        p.warnings.iter().any(|w| w.patch.as_deref() == Some("b")),
        "{:?}",
        p.warnings
    );
}

#[test]
fn bad_meshes_are_errors_not_panics() {
    let m = mesh(vec![DVec3::ZERO; 2], vec![[0, 1, 2]]);
    assert!(segment(&m, None).is_err());
    let m = mesh(
        vec![DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 0.0, 0.0)],
        vec![[0, 1, 2]],
    );
    assert!(segment(&m, None).is_err());
    let empty = segment(&Mesh::default(), None).unwrap();
    assert!(empty.patches.is_empty());
    // Degenerate seams on a real surface do not panic either.
    let (pos, tris) = sphere(2);
    let m = mesh(pos, tris);
    let s = seams(
        "(seams: [Line(points: [(0, 0, 1), (0, 0, 1)]), Line(points: [(0, 0, 1), (0, 0, -1)]), Plane(point: (0, 0, 1), normal: (0, 0, 1), radius: 0.5)])",
    );
    let p = segment(&m, Some(&s)).unwrap();
    assert!(!p.patches.is_empty());
    // Seam files made in code skip parse's checks: still no panic.
    let s = SeamFile {
        seams: vec![
            Seam::Line {
                name: None,
                points: vec![],
                closed: true,
            },
            Seam::Line {
                name: None,
                points: vec![[f64::NAN; 3], [0.0, 0.0, 1.0]],
                closed: false,
            },
            Seam::Plane {
                name: None,
                point: [f64::NAN; 3],
                normal: [0.0, 0.0, 1.0],
                radius: 1.0,
            },
            Seam::Plane {
                name: None,
                point: [0.0; 3],
                normal: [0.0; 3],
                radius: f64::NAN,
            },
        ],
        patches: vec![NamedPatch {
            name: "x".into(),
            inside: [f64::NAN; 3],
            colour: None,
            start: None,
            closed: false,
        }],
    };
    let p = segment(&m, Some(&s)).unwrap();
    assert_eq!(p.patches.len(), 1);
    assert!(p.warnings.len() >= 3, "{:?}", p.warnings);
}
