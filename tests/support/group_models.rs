//! Models an amigurumi designer might export with their pieces as OBJ groups (`g NAME`), made
//! procedurally for tests/shaping_groups.rs: with no seam file, `generate` cuts a model along
//! the boundaries between its groups. Y is up. Surfaces of revolution (a snowman, a capsule, a
//! sphere in latitude bands, an egg), a squashed ellipsoid head, a bumpy blob, and an animal
//! built from primitives exported apart (a closed body and head, limbs as open tubes whose
//! rims lie on the body); and any mesh (the shared models) re-grouped by plane cuts.
#![allow(dead_code)]

use std::f64::consts::{PI, TAU};

use glam::DVec3;
use knit3d::mesh::Mesh;

/// A closed surface of revolution about the y axis from the profile `(ρ, y)`, bottom pole to
/// top pole (ρ = 0 at both ends), resampled into `rows` rows of equal arc length and `cols`
/// columns; every face in group `group`.
pub fn revolve(profile: &[(f64, f64)], rows: usize, cols: usize, group: &str) -> Mesh {
    let ring = resample(profile, rows);
    let mut positions = vec![DVec3::new(0.0, ring[0].1, 0.0)];
    for &(rho, y) in &ring[1..rows] {
        for k in 0..cols {
            let a = TAU * k as f64 / cols as f64;
            positions.push(DVec3::new(rho * a.cos(), y, rho * a.sin()));
        }
    }
    let top = positions.len() as u32;
    positions.push(DVec3::new(0.0, ring[rows].1, 0.0));
    let at = |i: usize, k: usize| (1 + (i - 1) * cols + k % cols) as u32;
    let mut triangles = Vec::new();
    for k in 0..cols {
        triangles.push([0, at(1, k + 1), at(1, k)]);
        triangles.push([at(rows - 1, k), top, at(rows - 1, k + 1)]);
    }
    for i in 1..rows - 1 {
        for k in 0..cols {
            let (a, b, c, d) = (at(i, k), at(i + 1, k), at(i, k + 1), at(i + 1, k + 1));
            triangles.push([a, b, c]);
            triangles.push([b, d, c]);
        }
    }
    one_group(positions, triangles, group)
}

fn one_group(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>, group: &str) -> Mesh {
    Mesh {
        face_group: vec![0; triangles.len()],
        groups: vec![group.to_string()],
        positions,
        triangles,
        ..Mesh::default()
    }
}

/// `rows + 1` points along a polyline, equally spaced by arc length, its ends kept.
fn resample(profile: &[(f64, f64)], rows: usize) -> Vec<(f64, f64)> {
    let mut acc = vec![0.0];
    for w in profile.windows(2) {
        let d = ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt();
        acc.push(acc[acc.len() - 1] + d);
    }
    let total = acc[acc.len() - 1];
    let mut out = Vec::with_capacity(rows + 1);
    let mut j = 0;
    for i in 0..=rows {
        let s = total * i as f64 / rows as f64;
        while j + 2 < acc.len() && acc[j + 1] < s {
            j += 1;
        }
        let span = (acc[j + 1] - acc[j]).max(1e-300);
        let f = ((s - acc[j]) / span).clamp(0.0, 1.0);
        let (a, b) = (profile[j], profile[j + 1]);
        out.push((a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f));
    }
    out
}

/// The profile of a circle of radius `r` centred at height `c` on the axis, bottom to top,
/// the points with `keep(y)`.
fn arc(r: f64, c: f64, keep: impl Fn(f64) -> bool) -> Vec<(f64, f64)> {
    (0..=400)
        .map(|i| {
            let t = PI * i as f64 / 400.0;
            (r * t.sin(), c - r * t.cos())
        })
        .filter(|&(_, y)| keep(y))
        .collect()
}

/// Every face of `mesh` given the group `name(centroid)` (groups in order of first use).
pub fn group_by(mut mesh: Mesh, name: impl Fn(DVec3) -> String) -> Mesh {
    let mut groups: Vec<String> = Vec::new();
    mesh.face_group = mesh
        .triangles
        .iter()
        .map(|t| {
            let c = t.iter().map(|&v| mesh.positions[v as usize]).sum::<DVec3>() / 3.0;
            let n = name(c);
            match groups.iter().position(|g| *g == n) {
                Some(i) => i as u32,
                None => {
                    groups.push(n);
                    (groups.len() - 1) as u32
                }
            }
        })
        .collect();
    mesh.groups = groups;
    mesh
}

/// Groups by height: `cuts` ascending, `names` one more than the cuts, bottom first.
pub fn bands(mesh: Mesh, cuts: &[f64], names: &[&str]) -> Mesh {
    assert_eq!(names.len(), cuts.len() + 1);
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    group_by(mesh, move |c| {
        names[cuts.iter().filter(|&&y| c.y > y).count()].clone()
    })
}

/// `b` appended to `a` as separate surfaces (their groups kept apart by name).
pub fn append(mut a: Mesh, b: Mesh) -> Mesh {
    let base = a.positions.len() as u32;
    a.positions.extend(b.positions);
    a.triangles
        .extend(b.triangles.iter().map(|t| t.map(|v| v + base)));
    for g in &b.face_group {
        let name = &b.groups[*g as usize];
        let gi = match a.groups.iter().position(|x| x == name) {
            Some(i) => i,
            None => {
                a.groups.push(name.clone());
                a.groups.len() - 1
            }
        };
        a.face_group.push(gi as u32);
    }
    a
}

/// Every position moved by `f`.
pub fn warp(mut mesh: Mesh, f: impl Fn(DVec3) -> DVec3) -> Mesh {
    for p in &mut mesh.positions {
        *p = f(*p);
    }
    mesh
}

/// A sphere of radius `r`, `rows` rows.
pub fn sphere(r: f64, rows: usize, group: &str) -> Mesh {
    revolve(&arc(r, 0.0, |_| true), rows, 2 * rows, group)
}

/// A snowman: a body of radius 1 and a head of radius 0.65 fused at the neck, grouped
/// "body" and "head" at the neck.
pub fn snowman() -> Mesh {
    let (r, c) = (0.65, 1.45);
    // The circles meet where 1 - y² = r² - (y - c)².
    let neck = (1.0 - r * r + c * c) / (2.0 * c);
    let mut profile = arc(1.0, 0.0, |y| y < neck);
    profile.extend(arc(r, c, |y| y > neck));
    bands(
        revolve(&profile, 60, 64, "body"),
        &[neck],
        &["body", "head"],
    )
}

/// A capsule (radius 1, its straight part 2 long), grouped top, middle and bottom at the
/// ends of its straight part.
pub fn capsule() -> Mesh {
    let mut profile = arc(1.0, -1.0, |y| y <= -1.0);
    profile.extend(arc(1.0, 1.0, |y| y >= 1.0));
    bands(
        revolve(&profile, 50, 56, "middle"),
        &[-1.0, 1.0],
        &["bottom", "middle", "top"],
    )
}

/// A sphere cut by latitude into a bottom cap, two bands and a top cap.
pub fn latitude_bands() -> Mesh {
    bands(
        sphere(1.0, 56, "band"),
        &[-0.6, 0.0, 0.6],
        &["bottom cap", "lower band", "upper band", "top cap"],
    )
}

/// A sphere cut in two at the equator.
pub fn hemispheres() -> Mesh {
    bands(sphere(1.0, 48, "ball"), &[0.0], &["bottom", "top"])
}

/// An oval head: an ellipsoid 2 wide, 2.5 tall, 1.7 deep, grouped "head" above a third of
/// the way down and "chin" below.
pub fn oval_head() -> Mesh {
    let m = warp(sphere(1.0, 56, "head"), |p| {
        DVec3::new(p.x, 1.25 * p.y, 0.85 * p.z)
    });
    bands(m, &[-0.4], &["chin", "head"])
}

/// An egg (wider at the bottom), top and bottom halves.
pub fn egg() -> Mesh {
    let m = warp(sphere(1.0, 56, "egg"), |p| {
        let s = 1.0 - 0.18 * p.y;
        DVec3::new(s * p.x, 1.3 * p.y, s * p.z)
    });
    bands(m, &[0.0], &["bottom", "top"])
}

/// A blob: a sphere with smooth bumps and a little noise, top and bottom.
pub fn blob() -> Mesh {
    let m = warp(sphere(1.0, 60, "blob"), |p| {
        let bumps = 0.12 * (3.0 * p.x).sin() * (2.0 * p.y).cos()
            + 0.08 * (2.0 * p.z + 1.0).sin()
            + 0.05 * (5.0 * p.x + 3.0 * p.y).sin() * (4.0 * p.z).cos();
        let noise = 0.015 * ((37.0 * p.x).sin() * (41.0 * p.y).cos() + (29.0 * p.z).sin());
        p * (1.0 + bumps + noise)
    });
    bands(m, &[0.05], &["bottom", "top"])
}

/// An axis-aligned ellipsoid (centre, semi-axes), for the animal's rims.
#[derive(Clone, Copy)]
struct Ellipsoid {
    centre: DVec3,
    axes: DVec3,
}

impl Ellipsoid {
    fn mesh(&self, rows: usize, group: &str) -> Mesh {
        let (c, a) = (self.centre, self.axes);
        warp(sphere(1.0, rows, group), move |p| c + p * a)
    }
    /// The largest `t` at which `o + t·d` is on the surface (where the ray leaves it).
    fn exit(&self, o: DVec3, d: DVec3) -> Option<f64> {
        let (o, d) = ((o - self.centre) / self.axes, d / self.axes);
        let (a, b, c) = (d.dot(d), 2.0 * o.dot(d), o.dot(o) - 1.0);
        let disc = b * b - 4.0 * a * c;
        (disc >= 0.0).then(|| (-b + disc.sqrt()) / (2.0 * a))
    }
}

/// A limb growing from `on` out of point `root` (inside it) along `axis`: a tube of radii
/// `rx`, `rz` (across the axis, `rx` along `side`) whose open rim lies on `on`'s surface,
/// reaching `length` from the root, closed by a half-ellipsoid cap.
fn limb(
    on: &Ellipsoid,
    root: DVec3,
    axis: DVec3,
    side: DVec3,
    (rx, rz): (f64, f64),
    length: f64,
    group: &str,
) -> Mesh {
    let axis = axis.normalize();
    let u = (side - axis * side.dot(axis)).normalize();
    let v = axis.cross(u);
    let cols = 40;
    let (straight, cap) = (12usize, 10usize);
    let mut positions = Vec::new();
    for i in 0..=straight + cap - 1 {
        for k in 0..cols {
            let a = TAU * k as f64 / cols as f64;
            let off = u * (rx * a.cos()) + v * (rz * a.sin());
            let base = on.exit(root + off, axis).unwrap_or(0.0);
            let p = if i <= straight {
                let t = base + (length - base) * i as f64 / straight as f64;
                root + off + axis * t
            } else {
                let th = 0.5 * PI * (i - straight) as f64 / cap as f64;
                root + off * th.cos() + axis * (length + 0.8 * rx.min(rz) * th.sin())
            };
            positions.push(p);
        }
    }
    let tip = positions.len() as u32;
    positions.push(root + axis * (length + 0.8 * rx.min(rz)));
    let rings = straight + cap;
    let at = |i: usize, k: usize| (i * cols + k % cols) as u32;
    let mut triangles = Vec::new();
    for i in 0..rings - 1 {
        for k in 0..cols {
            let (a, b, c, d) = (at(i, k), at(i + 1, k), at(i, k + 1), at(i + 1, k + 1));
            triangles.push([a, c, b]);
            triangles.push([b, c, d]);
        }
    }
    for k in 0..cols {
        triangles.push([at(rings - 1, k), at(rings - 1, k + 1), tip]);
    }
    one_group(positions, triangles, group)
}

/// A bear-like animal from primitives, each its own group, exported apart: a closed ellipsoid
/// body and a closed head resting on it, four legs and two arms as tubes sewn on the body, two
/// ears and a snout on the head, a tail.
pub fn animal() -> Mesh {
    let body = Ellipsoid {
        centre: DVec3::ZERO,
        axes: DVec3::new(1.0, 1.2, 0.9),
    };
    let head = Ellipsoid {
        centre: DVec3::new(0.0, 1.85, 0.0),
        axes: DVec3::new(0.8, 0.75, 0.75),
    };
    let mut m = append(body.mesh(48, "body"), head.mesh(44, "head"));
    let x = DVec3::X;
    let down = DVec3::NEG_Y;
    for (name, sx) in [("left leg", 1.0), ("right leg", -1.0)] {
        let root = DVec3::new(0.45 * sx, -0.5, 0.1);
        m = append(m, limb(&body, root, down, x, (0.32, 0.32), 1.25, name));
    }
    for (name, sx) in [("left arm", 1.0), ("right arm", -1.0)] {
        let root = DVec3::new(0.4 * sx, 0.45, 0.0);
        let axis = DVec3::new(sx, -0.6, 0.25);
        m = append(
            m,
            limb(&body, root, axis, DVec3::Z, (0.24, 0.24), 1.15, name),
        );
    }
    for (name, sx) in [("left ear", 1.0), ("right ear", -1.0)] {
        let root = head.centre + DVec3::new(0.35 * sx, 0.3, 0.0);
        let axis = DVec3::new(0.6 * sx, 1.0, 0.0);
        m = append(m, limb(&head, root, axis, x, (0.22, 0.1), 0.78, name));
    }
    let snout_root = head.centre + DVec3::new(0.0, -0.15, 0.2);
    m = append(
        m,
        limb(&head, snout_root, DVec3::Z, x, (0.3, 0.22), 0.8, "snout"),
    );
    let tail_root = DVec3::new(0.0, -0.6, -0.4);
    append(
        m,
        limb(
            &body,
            tail_root,
            DVec3::new(0.0, 0.2, -1.0),
            x,
            (0.15, 0.15),
            0.95,
            "tail",
        ),
    )
}

/// `mesh` (cleaned: welded, one surface) grouped by planes: each face goes to the first
/// `(point, normal, name)` whose side (`(c − point)·normal > 0`) it is on, else `rest`.
pub fn plane_groups(mesh: Mesh, planes: &[(DVec3, DVec3, &str)], rest: &str) -> Mesh {
    let planes: Vec<(DVec3, DVec3, String)> = planes
        .iter()
        .map(|(p, n, s)| (*p, *n, s.to_string()))
        .collect();
    let rest = rest.to_string();
    group_by(mesh, move |c| {
        planes
            .iter()
            .find(|(p, n, _)| (c - *p).dot(*n) > 0.0)
            .map_or(rest.clone(), |(_, _, s)| s.clone())
    })
}

/// The bounding box of `mesh`.
pub fn bounds(mesh: &Mesh) -> (DVec3, DVec3) {
    mesh.positions.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// A random-looking closed shape for the property test: an ellipsoid with semi-axes `axes`,
/// its radius modulated by `bumps` (amplitude, frequencies in x, y, z, phase), grouped by
/// planes at heights `cuts` (ascending) tilted by `tilt` towards x.
pub fn lumpy(axes: DVec3, bumps: &[(f64, [f64; 3], f64)], cuts: &[f64], tilt: f64) -> Mesh {
    let bumps = bumps.to_vec();
    let m = warp(sphere(1.0, 48, "lumpy"), move |p| {
        let r = 1.0
            + bumps
                .iter()
                .map(|(a, f, ph)| a * (f[0] * p.x + f[1] * p.y + f[2] * p.z + ph).sin())
                .sum::<f64>();
        p * r * axes
    });
    let names: Vec<String> = (0..=cuts.len()).map(|k| format!("part {k}")).collect();
    let cuts = cuts.to_vec();
    group_by(m, move |c| {
        let y = c.y + tilt * c.x;
        names[cuts.iter().filter(|&&h| y > h).count()].clone()
    })
}
