//! Analytic patches for the wrapping's tests and benchmarks: surfaces of rings around a centre
//! point (a hemisphere, a flat disk or ellipse, a cup, a peanut).
#![allow(dead_code)]

use std::f64::consts::{FRAC_PI_2, TAU};

use glam::DVec3;
use knit3d::segment::{Boundary, Patch, Topology};

/// A disk-like surface made of rings around a centre point: `ring(i, φ)` is the point of ring
/// `i` (1..=rings) at angle φ, ring 0 the centre. Ring `i` gets about `perimeter / edge` points.
/// Triangles face away from `inside`.
pub fn rings_patch(
    name: &str,
    rings: usize,
    edge: f64,
    centre: DVec3,
    ring: impl Fn(usize, f64) -> DVec3,
    inside: DVec3,
) -> Patch {
    let mut positions = vec![centre];
    let mut ring_idx: Vec<Vec<u32>> = vec![vec![0]];
    for i in 1..=rings {
        // Estimate the ring's perimeter from a fine sampling.
        let fine: Vec<DVec3> = (0..256).map(|k| ring(i, k as f64 / 256.0 * TAU)).collect();
        let perimeter: f64 = (0..256)
            .map(|k| fine[k].distance(fine[(k + 1) % 256]))
            .sum();
        let m = ((perimeter / edge).round() as usize).max(6);
        let offset = if i % 2 == 0 { 0.5 } else { 0.0 };
        let idx: Vec<u32> = (0..m)
            .map(|k| {
                positions.push(ring(i, (k as f64 + offset) / m as f64 * TAU));
                (positions.len() - 1) as u32
            })
            .collect();
        ring_idx.push(idx);
    }
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    for i in 0..rings {
        let (a, b) = (&ring_idx[i], &ring_idx[i + 1]);
        if a.len() == 1 {
            for k in 0..b.len() {
                triangles.push([a[0], b[k], b[(k + 1) % b.len()]]);
            }
            continue;
        }
        // Zip two rings together by angle.
        let (na, nb) = (a.len(), b.len());
        let (mut ia, mut ib) = (0, 0);
        while ia < na || ib < nb {
            let fa = (ia + 1) as f64 / na as f64;
            let fb = (ib + 1) as f64 / nb as f64;
            if ib == nb || (ia < na && fa < fb) {
                triangles.push([a[ia % na], a[(ia + 1) % na], b[ib % nb]]);
                ia += 1;
            } else {
                triangles.push([a[ia % na], b[(ib + 1) % nb], b[ib % nb]]);
                ib += 1;
            }
        }
    }
    // Face away from `inside`.
    for t in &mut triangles {
        let [p, q, r] = t.map(|v| positions[v as usize]);
        let n = (q - p).cross(r - p);
        if n.dot((p + q + r) / 3.0 - inside) < 0.0 {
            t.swap(1, 2);
        }
    }
    patch(name, positions, triangles)
}

/// A patch from triangles, its outer boundary found from the edges with one triangle.
pub fn patch(name: &str, positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Patch {
    use std::collections::{HashMap, HashSet};
    let directed: HashSet<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    let next: HashMap<u32, u32> = directed
        .iter()
        .filter(|(a, b)| !directed.contains(&(*b, *a)))
        .map(|&(a, b)| (a, b))
        .collect();
    let start = *next.keys().min().expect("a boundary");
    let mut vertices = vec![start];
    let mut v = next[&start];
    while v != start {
        vertices.push(v);
        v = next[&v];
    }
    let length = (0..vertices.len())
        .map(|i| {
            positions[vertices[i] as usize]
                .distance(positions[vertices[(i + 1) % vertices.len()] as usize])
        })
        .sum();
    let area = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    Patch {
        name: name.into(),
        source_face: vec![None; triangles.len()],
        faces: triangles.len(),
        positions,
        triangles,
        boundaries: vec![Boundary {
            vertices,
            length,
            neighbour: None,
        }],
        euler: 1,
        topology: Topology::Disk,
        area,
        start: None,
    }
}

/// A hemisphere of radius `r` open at its equator, pole up, edges about `edge` long.
pub fn hemisphere(r: f64, edge: f64) -> Patch {
    let rings = ((FRAC_PI_2 * r / edge).round() as usize).max(2);
    rings_patch(
        "hemisphere",
        rings,
        edge,
        DVec3::new(0.0, 0.0, r),
        |i, phi| {
            let theta = i as f64 / rings as f64 * FRAC_PI_2;
            DVec3::new(
                r * theta.sin() * phi.cos(),
                r * theta.sin() * phi.sin(),
                r * theta.cos(),
            )
        },
        DVec3::ZERO,
    )
}

/// A flat ellipse with semi-axes `a` (x) and `b` (y), facing +z.
pub fn disk(a: f64, b: f64, edge: f64) -> Patch {
    let rings = ((a.max(b) / edge).round() as usize).max(2);
    rings_patch(
        "disk",
        rings,
        edge,
        DVec3::ZERO,
        |i, phi| {
            let s = i as f64 / rings as f64;
            DVec3::new(a * s * phi.cos(), b * s * phi.sin(), 0.0)
        },
        DVec3::new(0.0, 0.0, -1.0),
    )
}
