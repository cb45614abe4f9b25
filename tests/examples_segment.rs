//! The example models cut along their committed seam files: the teddy into its nine named
//! parts, the ball into the ball and its closing, each a disk or a disk with holes.

use std::path::{Path, PathBuf};

use knit3d::examples;
use knit3d::mesh::load_obj;
use knit3d::seams;
use knit3d::segment::{Patches, Topology, segment};

fn pattern(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("patterns")
        .join(name)
}

fn cut(mesh: &knit3d::mesh::Mesh, seam_file: &str) -> Patches {
    let path = pattern(seam_file);
    let text = std::fs::read_to_string(&path).expect("seam file");
    let file = seams::parse(&text, &path).unwrap_or_else(|e| panic!("{e}"));
    segment(mesh, Some(&file)).unwrap_or_else(|e| panic!("{e}"))
}

fn topology_of(patches: &Patches, name: &str) -> Topology {
    let matching: Vec<_> = patches.patches.iter().filter(|p| p.name == name).collect();
    assert_eq!(
        matching.len(),
        1,
        "patch {name:?} appears {} times",
        matching.len()
    );
    matching[0].topology
}

#[test]
fn teddy_splits_into_its_nine_parts() {
    let patches = cut(&examples::teddy(), "teddy.seams.ron");
    let names: Vec<&str> = patches.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(patches.patches.len(), 9, "patches {names:?}");
    // The body is a bowl: worked up to the neck, with holes where the arms and legs are sewn on.
    assert_eq!(
        topology_of(&patches, "body"),
        Topology::DiskWithHoles { holes: 4 }
    );
    // The head ends at the neck; the ears and the muzzle are sewn on.
    assert_eq!(
        topology_of(&patches, "head"),
        Topology::DiskWithHoles { holes: 3 }
    );
    for name in [
        "left ear",
        "right ear",
        "muzzle",
        "left arm",
        "right arm",
        "left leg",
        "right leg",
    ] {
        assert_eq!(topology_of(&patches, name), Topology::Disk, "{name}");
    }
    // Every joint is one seam between two patches.
    assert_eq!(patches.seams.len(), 8, "seams {:?}", patches.seams.len());
    assert!(patches.warnings.is_empty(), "{:?}", patches.warnings);
    // Left and right are mirror images: the same area within a few per cent.
    let area = |n: &str| patches.patches.iter().find(|p| p.name == n).unwrap().area;
    for (l, r) in [
        ("left ear", "right ear"),
        ("left arm", "right arm"),
        ("left leg", "right leg"),
    ] {
        let (a, b) = (area(l), area(r));
        assert!((a - b).abs() < 0.03 * a, "{l} {a} vs {r} {b}");
    }
    // The head's outer boundary (where it is finished) is the neck, the body's too.
    for name in ["head", "body"] {
        let p = patches.patches.iter().find(|p| p.name == name).unwrap();
        let outer = p.boundaries[0]
            .neighbour
            .map(|i| patches.patches[i].name.as_str());
        let expected = if name == "head" { "body" } else { "head" };
        assert_eq!(outer, Some(expected), "{name}'s outer boundary");
    }
}

#[test]
fn ball_is_one_piece_closed_by_a_small_cap() {
    let patches = cut(&examples::ball(), "ball.seams.ron");
    assert_eq!(patches.patches.len(), 2);
    assert_eq!(topology_of(&patches, "ball"), Topology::Disk);
    assert_eq!(topology_of(&patches, "closing"), Topology::Disk);
    let ball = patches.patches.iter().find(|p| p.name == "ball").unwrap();
    let closing = patches
        .patches
        .iter()
        .find(|p| p.name == "closing")
        .unwrap();
    assert!(closing.area < 0.01 * ball.area);
    // The opening: about 12 stitches round at the default size (75 mm per unit, 5 mm
    // stitches); a little less than the sphere's 2π · 0.13, as the mesh lies inside it.
    let stitches = ball.boundaries[0].length * 75.0 / 5.0;
    assert!(
        (9.0..13.0).contains(&stitches),
        "opening of {stitches} stitches"
    );
}
#[test]
fn committed_files_load_as_the_generated_models() {
    for (name, mesh) in [
        ("teddy.obj", examples::teddy()),
        ("ball.obj", examples::ball()),
    ] {
        let (loaded, warnings) = load_obj(&pattern(name)).unwrap_or_else(|e| panic!("{e}"));
        assert!(warnings.is_empty(), "{name}: {warnings:?}");
        assert_eq!(loaded.positions.len(), mesh.positions.len(), "{name}");
        assert_eq!(loaded.triangles.len(), mesh.triangles.len(), "{name}");
        assert_eq!(
            loaded.vertex_colour.is_some(),
            mesh.vertex_colour.is_some(),
            "{name}: colours"
        );
    }
}
