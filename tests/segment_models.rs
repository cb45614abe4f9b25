//! The shared real models, cut with their seam files in `tests/fixtures/`, split into the
//! expected named patches with the expected topology.

mod support;

use knit3d::mesh::{Mesh, load_obj};
use knit3d::seams::{self, SeamFile};
use knit3d::segment::{Patches, Topology, segment};

fn fixture(name: &str) -> SeamFile {
    let path = support::fixture(name);
    let text = std::fs::read_to_string(&path).unwrap();
    seams::parse(&text, &path).unwrap()
}

/// The public model at `rel`, or `None` (the test skips) when it is not here.
fn load(rel: &str) -> Option<Mesh> {
    Some(load_obj(&support::model(rel)?).unwrap().0)
}

/// Cuts `mesh` with `seams`, both scaled to a 150 mm toy as the pipeline does.
fn cut(mut mesh: Mesh, seams: SeamFile) -> Patches {
    let factor =
        knit3d::pipeline::scale_to_mm(&mut mesh, knit3d::settings::Scale::SizeMm(150.0)).unwrap();
    segment(&mesh, Some(&seams.scaled(factor))).unwrap()
}

fn check(p: &Patches, expected: &[(&str, Topology)]) {
    let got: Vec<(&str, Topology)> = p
        .patches
        .iter()
        .map(|x| (x.name.as_str(), x.topology))
        .collect();
    assert_eq!(got, expected);
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    for patch in &p.patches {
        // Holes are filled: one fan triangle per hole edge, around one new vertex per hole.
        let hole_edges: usize = patch.boundaries[1..].iter().map(|b| b.vertices.len()).sum();
        assert_eq!(
            patch.triangles.len(),
            patch.faces + hole_edges,
            "{}",
            patch.name
        );
        assert!(
            patch
                .boundaries
                .windows(2)
                .all(|w| w[0].length >= w[1].length)
        );
        assert!(patch.area > 0.0);
    }
}

const DISK: Topology = Topology::Disk;

fn holes(holes: usize) -> Topology {
    Topology::DiskWithHoles { holes }
}

#[test]
fn spot_splits_into_head_ears_horns_muzzle_body_legs_and_tail() {
    let Some(spot) = load("spot/spot.obj") else {
        return;
    };
    let p = cut(spot, fixture("spot.seams.ron"));
    check(
        &p,
        &[
            ("body", holes(5)),
            ("head", holes(5)),
            ("right ear", DISK),
            ("left ear", DISK),
            ("right horn", DISK),
            ("left horn", DISK),
            ("front right leg", DISK),
            ("front left leg", DISK),
            ("back right leg", DISK),
            ("back left leg", DISK),
            ("tail", DISK),
            ("muzzle", DISK),
        ],
    );
    // Every limb is sewn onto the body or the head, along one closed seam.
    assert_eq!(p.seams.len(), 11);
    for (i, patch) in p.patches.iter().enumerate().skip(2) {
        let on_head = ["ear", "horn", "muzzle"]
            .iter()
            .any(|n| patch.name.contains(*n));
        let onto = usize::from(on_head);
        assert_eq!(patch.boundaries[0].neighbour, Some(onto), "{}", patch.name);
        assert!(p.seams.iter().any(|s| s.patches == [onto, i]));
    }
    // Left and right are mirror images (Spot is symmetric).
    let area = |n: &str| p.patches.iter().find(|x| x.name == n).unwrap().area;
    for (l, r) in [
        ("left ear", "right ear"),
        ("left horn", "right horn"),
        ("front left leg", "front right leg"),
    ] {
        assert!((area(l) - area(r)).abs() < 1e-3 * area(l), "{l} {r}");
    }
}

#[test]
fn bunny_splits_into_head_ears_body_and_tail() {
    let Some(bunny) = load("stanford-bunny/stanford-bunny.obj") else {
        return;
    };
    let p = cut(bunny, fixture("bunny.seams.ron"));
    // The body's outer edge is the neck; its holes are the tail and the five scanner holes.
    check(
        &p,
        &[
            ("body", holes(6)),
            ("head", holes(2)),
            ("left ear", DISK),
            ("right ear", DISK),
            ("tail", DISK),
        ],
    );
    assert_eq!(p.patches[0].boundaries[0].neighbour, Some(1));
    assert_eq!(p.seams.len(), 4);
}

#[test]
fn teapot_splits_into_body_lid_spout_and_handle() {
    let Some(teapot) = load("teapot/teapot.obj") else {
        return;
    };
    let p = cut(teapot, fixture("teapot.seams.ron"));
    check(
        &p,
        &[
            ("body", DISK),
            ("lid", DISK),
            ("spout", holes(1)),
            ("handle", holes(1)),
        ],
    );
    // Separate surfaces, each sewn onto the body where its edge lies on it: the lid's rim, the
    // spout's base and both ends of the handle.
    let mut joins: Vec<[usize; 2]> = p.seams.iter().map(|s| s.patches).collect();
    joins.sort();
    assert_eq!(joins, [[0, 1], [0, 2], [0, 3], [0, 3]], "{:?}", p.seams);
}

#[test]
fn without_seams_spot_is_one_closed_patch_to_work_pole_to_pole() {
    let Some(spot) = load("spot/spot.obj") else {
        return;
    };
    let p = segment(&spot, None).unwrap();
    assert_eq!(p.patches.len(), 1);
    assert_eq!(p.patches[0].topology, Topology::Sphere);
    assert!(p.patches[0].topology.is_workable());
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
}
