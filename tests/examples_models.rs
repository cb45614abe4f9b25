//! The example models in `patterns/`: the committed files are what `knit3d::examples` makes,
//! and each model is one closed, manifold surface facing outward.

use std::collections::HashMap;
use std::path::Path;

use glam::DVec3;
use knit3d::examples;
use knit3d::mesh::{Mesh, obj_string};

fn committed(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("patterns")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Compares OBJ text line by line; vertex coordinates within a rounding tolerance (the surface
/// nets run in f32), everything else exactly.
fn assert_same_obj(made: &str, file: &str, name: &str) {
    let (a, b): (Vec<&str>, Vec<&str>) = (made.lines().collect(), file.lines().collect());
    assert_eq!(
        a.len(),
        b.len(),
        "patterns/{name} has {} lines, the generator makes {}: rerun `cargo run --example make_patterns`",
        b.len(),
        a.len()
    );
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        if x == y {
            continue;
        }
        let (wx, wy): (Vec<&str>, Vec<&str>) = (
            x.split_whitespace().collect(),
            y.split_whitespace().collect(),
        );
        let close = wx.len() == wy.len()
            && wx[0] == "v"
            && wy[0] == "v"
            && wx[1..].iter().zip(&wy[1..]).all(|(p, q)| {
                match (p.parse::<f64>(), q.parse::<f64>()) {
                    (Ok(p), Ok(q)) => (p - q).abs() < 1e-4,
                    _ => false,
                }
            });
        assert!(
            close,
            "patterns/{name} line {}: file has {y:?}, generator makes {x:?}: rerun `cargo run --example make_patterns`",
            i + 1
        );
    }
}

/// Checks `mesh` is closed (every edge in exactly two faces, once each way), manifold at every
/// vertex (its faces form one fan), one connected component of genus 0, facing outward.
fn assert_closed_manifold_outward(mesh: &Mesh, name: &str) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &mesh.triangles {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
            "{name}: degenerate face {t:?}"
        );
        for i in 0..3 {
            *directed.entry((t[i], t[(i + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(
            n, 1,
            "{name}: edge {a}-{b} is used {n} times in the same direction"
        );
        assert!(
            directed.contains_key(&(b, a)),
            "{name}: edge {a}-{b} is on a boundary (the mesh is not closed)"
        );
    }
    // Vertex manifoldness: the faces around each vertex form a single cycle.
    let mut next: Vec<HashMap<u32, u32>> = vec![HashMap::new(); mesh.positions.len()];
    for t in &mesh.triangles {
        for i in 0..3 {
            next[t[i] as usize].insert(t[(i + 1) % 3], t[(i + 2) % 3]);
        }
    }
    for (v, ring) in next.iter().enumerate() {
        assert!(!ring.is_empty(), "{name}: vertex {v} is unused");
        let start = *ring.keys().min().unwrap();
        let (mut u, mut steps) = (start, 0);
        loop {
            u = ring[&u];
            steps += 1;
            if u == start || steps > ring.len() {
                break;
            }
        }
        assert_eq!(
            steps,
            ring.len(),
            "{name}: vertex {v} is not manifold (a pinch)"
        );
    }
    // One component.
    let mut seen = vec![false; mesh.positions.len()];
    let mut stack = vec![0u32];
    seen[0] = true;
    let mut count = 1;
    while let Some(v) = stack.pop() {
        for &u in next[v as usize].keys() {
            if !seen[u as usize] {
                seen[u as usize] = true;
                count += 1;
                stack.push(u);
            }
        }
    }
    assert_eq!(
        count,
        mesh.positions.len(),
        "{name}: more than one component"
    );
    let volume = examples::signed_volume(&mesh.positions, &mesh.triangles);
    assert!(
        volume > 0.0,
        "{name}: signed volume {volume} (faces point inward)"
    );
    let (v, e, f) = (
        mesh.positions.len() as i64,
        directed.len() as i64 / 2,
        mesh.triangles.len() as i64,
    );
    assert_eq!(v - e + f, 2, "{name}: not a sphere (genus > 0)");
}

#[test]
fn teddy_matches_the_committed_file_and_is_a_closed_surface() {
    let mesh = examples::teddy();
    assert_same_obj(
        &obj_string(&mesh, examples::TEDDY_COMMENT),
        &committed("teddy.obj"),
        "teddy.obj",
    );
    assert_eq!(examples::teddy_seams(), committed("teddy.seams.ron"));
    assert_closed_manifold_outward(&mesh, "teddy");
    let n = mesh.positions.len();
    assert!((2000..=6000).contains(&n), "teddy has {n} vertices");
    let (lo, hi) = mesh.bounds();
    let height = hi.y - lo.y;
    assert!((1.5..=2.0).contains(&height), "teddy is {height} tall");
    assert!(lo.y.abs() < 0.05, "teddy sits at y = {}", lo.y);
    let colours = mesh.vertex_colour.as_ref().expect("teddy is painted");
    assert_eq!(colours.len(), n);
}

#[test]
fn ball_matches_the_committed_file_and_is_a_round_closed_surface() {
    let mesh = examples::ball();
    assert_same_obj(
        &obj_string(&mesh, examples::BALL_COMMENT),
        &committed("ball.obj"),
        "ball.obj",
    );
    assert_eq!(examples::ball_seams(), committed("ball.seams.ron"));
    assert_closed_manifold_outward(&mesh, "ball");
    assert_eq!(mesh.positions.len(), 1002);
    for p in &mesh.positions {
        assert!(
            (p.length() - 1.0).abs() < 1e-12,
            "{p} is off the unit sphere"
        );
    }
    // The volume approaches 4π/3 from below as the geodesic sphere is refined.
    let volume = examples::signed_volume(&mesh.positions, &mesh.triangles);
    let sphere = 4.0 / 3.0 * std::f64::consts::PI;
    assert!(
        volume < sphere && volume > 0.98 * sphere,
        "ball volume {volume}"
    );
    assert!(
        mesh.positions.contains(&DVec3::NEG_Y),
        "no vertex at the bottom pole"
    );
}

/// Independently of `segment`: each seam plane meets the surface in closed curves; those lying
/// wholly within the cut's radius (as the seam file defines) sever the mesh edges they cross.
/// Flood-filling what is left must give nine pieces, one per named patch.
#[test]
fn teddy_seam_planes_separate_nine_pieces() {
    let mesh = examples::teddy();
    let (cuts, inside) = examples::teddy_cuts(&mesh);
    assert_eq!(cuts.len(), 8, "one cut per joint");
    let n = mesh.positions.len();
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    let mut severed = std::collections::HashSet::new();
    for c in &cuts {
        let side = |v: u32| (mesh.positions[v as usize] - c.point).dot(c.normal) < 0.0;
        let crossing = |a: u32, b: u32| {
            let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
            let (da, db) = ((pa - c.point).dot(c.normal), (pb - c.point).dot(c.normal));
            pa + (pb - pa) * (da / (da - db))
        };
        // Crossed edges, joined into curves through the triangles they share.
        let mut ids: HashMap<(u32, u32), usize> = HashMap::new();
        let mut parent: Vec<usize> = Vec::new();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for t in &mesh.triangles {
            let crossed: Vec<usize> = (0..3)
                .filter(|&i| side(t[i]) != side(t[(i + 1) % 3]))
                .map(|i| {
                    let k = key(t[i], t[(i + 1) % 3]);
                    *ids.entry(k).or_insert_with(|| {
                        parent.push(parent.len());
                        parent.len() - 1
                    })
                })
                .collect();
            if let [a, b] = crossed[..] {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra] = rb;
            }
        }
        let mut far: HashMap<usize, bool> = HashMap::new();
        let edges: Vec<((u32, u32), usize)> = ids.iter().map(|(k, &i)| (*k, i)).collect();
        for &((a, b), i) in &edges {
            let r = root(&mut parent, i);
            let out = (crossing(a, b) - c.point).length() >= c.radius;
            *far.entry(r).or_default() |= out;
        }
        // Every other curve stays wholly outside the radius, so the cut does not depend on
        // how partial curves are treated.
        let mut near: HashMap<usize, bool> = HashMap::new();
        for &((a, b), i) in &edges {
            let r = root(&mut parent, i);
            let inside = (crossing(a, b) - c.point).length() < c.radius;
            *near.entry(r).or_default() |= inside;
        }
        let touching = near.values().filter(|&&t| t).count();
        assert_eq!(
            touching, 1,
            "{}: {touching} curves come within the radius",
            c.name
        );
        let curves_cut = far.values().filter(|&&f| !f).count();
        assert_eq!(curves_cut, 1, "{}: cuts {curves_cut} curves", c.name);
        for &(k, i) in &edges {
            if !far[&root(&mut parent, i)] {
                severed.insert(k);
            }
        }
    }
    let mut adjacent: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in &mesh.triangles {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            if !severed.contains(&key(a, b)) {
                adjacent[a as usize].push(b);
            }
        }
    }
    let mut piece = vec![usize::MAX; n];
    let mut sizes = Vec::new();
    for s in 0..n {
        if piece[s] != usize::MAX {
            continue;
        }
        let id = sizes.len();
        piece[s] = id;
        let mut stack = vec![s as u32];
        let mut size = 1;
        while let Some(v) = stack.pop() {
            for &u in &adjacent[v as usize] {
                if piece[u as usize] == usize::MAX {
                    piece[u as usize] = id;
                    size += 1;
                    stack.push(u);
                }
            }
        }
        sizes.push(size);
    }
    assert_eq!(sizes.len(), 9, "pieces of sizes {sizes:?}");
    let mut found = Vec::new();
    for (name, p) in &inside {
        let nearest = (0..n)
            .min_by(|&a, &b| {
                let d = |v: usize| (mesh.positions[v] - *p).length_squared();
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        assert!(
            !found.contains(&piece[nearest]),
            "{name} shares its piece with another patch"
        );
        found.push(piece[nearest]);
    }
}

#[test]
fn seam_files_parse_and_name_every_patch() {
    use knit3d::seams::{self, Seam};
    for (name, patches, cuts) in [("teddy.seams.ron", 9, 8), ("ball.seams.ron", 2, 1)] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("patterns")
            .join(name);
        let file = seams::parse(&committed(name), &path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(file.patches.len(), patches, "{name}");
        assert_eq!(file.seams.len(), cuts, "{name}");
        for seam in &file.seams {
            let Seam::Plane {
                name: Some(_),
                radius,
                normal,
                ..
            } = seam
            else {
                panic!("{name}: every seam is a named plane cut, got {seam:?}");
            };
            let n = DVec3::from_array(*normal).length();
            assert!(*radius > 0.0 && (n - 1.0).abs() < 0.01, "{name}: {seam:?}");
        }
    }
}
