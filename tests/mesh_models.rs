//! The shared real models load, weld, repair and orient as expected.

mod support;

use knit3d::mesh::{Mesh, MeshStats, load_obj};

fn load(rel: &str) -> Option<(Mesh, Vec<knit3d::Warning>, MeshStats)> {
    let (mesh, warnings) = load_obj(&support::model(rel)?).unwrap_or_else(|e| panic!("{rel}: {e}"));
    let stats = mesh.stats();
    println!("{rel}: {stats:?}");
    for w in &warnings {
        println!("  warning: {w}");
    }
    Some((mesh, warnings, stats))
}

/// Signed volume of the whole mesh.
fn volume(mesh: &Mesh) -> f64 {
    (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

#[test]
fn spot_is_one_closed_outward_surface() {
    let Some((mesh, _, stats)) = load("spot/spot.obj") else {
        return;
    };
    assert_eq!(stats.vertices, 2930);
    assert_eq!(stats.faces, 5856);
    assert_eq!(stats.boundary_edges, 0);
    assert_eq!(stats.non_manifold_edges, 0);
    assert_eq!(stats.components, 1);
    // Closed genus 0: V - E + F = 2.
    assert_eq!(stats.vertices + stats.faces - 3 * stats.faces / 2, 2);
    assert!(volume(&mesh) > 0.0);
    assert_eq!(mesh.groups, vec!["spot".to_string()]);
    assert!(mesh.corner_uv.is_some());
    assert!(mesh.face_material.is_none());
}

/// The teapot's Bezier patches share positions but not vertices: 1036 boundary edges as
/// exported. Welded, the patches of each part become one surface. The Utah teapot's parts
/// are separate surfaces (the handle and spout pierce the body), so four components remain,
/// with six openings: the body's rim, the lid's rim, and both ends of the handle and spout.
#[test]
fn teapot_welds() {
    let Some((mesh, _, stats)) = load("teapot/teapot.obj") else {
        return;
    };
    assert_eq!(stats.faces, 6320);
    assert_eq!(stats.non_manifold_edges, 0);
    assert_eq!(stats.components, 4, "{stats:?}");
    assert_eq!(stats.boundary_loops, 6, "{stats:?}");
    assert_eq!(stats.boundary_edges, 160, "{stats:?}");
    assert!(volume(&mesh) > 0.0);
}

#[test]
fn bunny_has_five_holes() {
    let Some((mesh, _, stats)) = load("stanford-bunny/stanford-bunny.obj") else {
        return;
    };
    assert_eq!(stats.components, 1, "{stats:?}");
    assert_eq!(stats.boundary_loops, 5, "{stats:?}");
    assert_eq!(stats.non_manifold_edges, 0);
    assert!(volume(&mesh) > 0.0);
}

/// Suzanne: two quads folded over each other (lines 1170 and 1171 share a triangle, once each
/// way) make a fin on a non-manifold edge (four faces, midpoint (-2.494, 1.088, 4.873)); the fin goes and the edge is an ordinary one. The
/// eyes touch the head at one vertex each: split. Head and eyes are three open surfaces.
#[test]
fn suzanne_is_repaired() {
    let Some((_, warnings, stats)) = load("suzanne/suzanne.obj") else {
        return;
    };
    assert_eq!(stats.non_manifold_edges, 0, "{stats:?}");
    assert_eq!((stats.vertices, stats.faces), (506, 966));
    assert_eq!(
        (stats.components, stats.boundary_loops),
        (3, 4),
        "{stats:?}"
    );
    let text = format!("{warnings:?}");
    assert!(
        text.contains("non-manifold edge") && text.contains("(-2.4941, 1.0876, 4.8734)"),
        "{text}"
    );
    assert!(text.contains("2 non-manifold vertices"), "{text}");
}

/// The bunny as a triangle soup (every face with its own three vertices) welds back into
/// exactly the loaded surface.
#[test]
fn bunny_soup_welds_back() {
    let Some((bunny, _, stats)) = load("stanford-bunny/stanford-bunny.obj") else {
        return;
    };
    let soup = Mesh {
        positions: bunny
            .triangles
            .iter()
            .flat_map(|t| t.map(|v| bunny.positions[v as usize]))
            .collect(),
        triangles: (0..bunny.triangles.len() as u32)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect(),
        ..bunny.clone()
    };
    assert_eq!(soup.stats().boundary_edges, 3 * stats.faces);
    let (welded, _) = knit3d::mesh::clean(soup).unwrap();
    assert_eq!(welded.stats(), stats);
    assert_eq!(
        welded.triangles, bunny.triangles,
        "same order, same orientation"
    );
}
