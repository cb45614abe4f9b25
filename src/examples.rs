//! The project's own example models, made in code: a sitting teddy bear and a ball, with their
//! seam files. `cargo run --example make_patterns` writes them to `patterns/`; a test checks the
//! committed files still match what this code makes.
//!
//! * [`teddy`] — nine smoothly blended ellipsoids (head, two ears, muzzle, body, two arms, two
//!   legs) meshed as one closed surface with `fast-surface-nets`, then projected back onto the
//!   implicit surface and relaxed. Painted per vertex: brown fur, a cream muzzle, inner ears and
//!   foot pads, dark eyes and nose. About 1.75 units tall, facing +z, y up.
//! * [`teddy_seams`] — the seam file that cuts it into its nine parts: one plane cut, limited to
//!   a radius, at every joint, fitted to the crease where the two blended parts meet.
//! * [`ball`] — a geodesic sphere of radius 1 with a vertex at each pole; [`ball_seams`] cuts a
//!   small cap off its bottom: the ball is worked in one piece from a magic ring at the top down
//!   to a small opening, which is closed with the little "closing" patch.
//!
//! Everything here is deterministic and uses only `+ − × ÷ √`, so the output is the same on
//! every machine. Left and right are the bear's own (its left arm is at +x).

use std::collections::HashMap;

use fast_surface_nets::ndshape::{RuntimeShape, Shape};
use fast_surface_nets::{SurfaceNetsBuffer, surface_nets};
use glam::{DMat3, DVec3};

use crate::mesh::Mesh;

/// An ellipsoid with its own orthonormal frame: `radii[i]` along `axes[i]`.
#[derive(Clone, Copy, Debug)]
struct Ellipsoid {
    centre: DVec3,
    axes: [DVec3; 3],
    radii: DVec3,
}

impl Ellipsoid {
    /// An axis-aligned ellipsoid.
    fn aligned(centre: DVec3, radii: DVec3) -> Self {
        Ellipsoid {
            centre,
            axes: [DVec3::X, DVec3::Y, DVec3::Z],
            radii,
        }
    }

    /// An ellipsoid whose first axis points along `dir` (radius `long`), second axis in the
    /// plane of `dir` and `hint` (radius `side`), third across both (radius `thick`).
    fn along(centre: DVec3, dir: DVec3, hint: DVec3, long: f64, side: f64, thick: f64) -> Self {
        let a = dir.normalize();
        let c = a.cross(hint).normalize();
        let b = c.cross(a);
        Ellipsoid {
            centre,
            axes: [a, b, c],
            radii: DVec3::new(long, side, thick),
        }
    }

    fn local(&self, p: DVec3) -> DVec3 {
        let d = p - self.centre;
        DVec3::new(
            d.dot(self.axes[0]),
            d.dot(self.axes[1]),
            d.dot(self.axes[2]),
        )
    }

    /// Approximate signed distance (exact zero set; Quílez's `k0 (k0 − 1) / k1` bound).
    fn distance(&self, p: DVec3) -> f64 {
        let q = self.local(p);
        let k0 = (q / self.radii).length();
        let k1 = (q / (self.radii * self.radii)).length();
        if k1 == 0.0 {
            return -self.radii.min_element();
        }
        k0 * (k0 - 1.0) / k1
    }

    /// The surface point at the end of the local axis direction `dir` (e.g. the tip of a limb).
    fn surface_towards(&self, dir: DVec3) -> DVec3 {
        let d = dir.normalize();
        let q = DVec3::new(
            d.dot(self.axes[0]),
            d.dot(self.axes[1]),
            d.dot(self.axes[2]),
        );
        let t = 1.0 / (q / self.radii).length();
        self.centre + d * t
    }

    fn bounds(&self) -> (DVec3, DVec3) {
        let ext = DVec3::new(
            (self.axes[0].x * self.radii.x).abs()
                + (self.axes[1].x * self.radii.y).abs()
                + (self.axes[2].x * self.radii.z).abs(),
            (self.axes[0].y * self.radii.x).abs()
                + (self.axes[1].y * self.radii.y).abs()
                + (self.axes[2].y * self.radii.z).abs(),
            (self.axes[0].z * self.radii.x).abs()
                + (self.axes[1].z * self.radii.y).abs()
                + (self.axes[2].z * self.radii.z).abs(),
        );
        (self.centre - ext, self.centre + ext)
    }
}

/// Polynomial smooth minimum (Quílez): blends two distances over a band of width `k`.
fn smooth_min(a: f64, b: f64, k: f64) -> f64 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// The parts of the teddy, in the order of the seam file's patches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Part {
    Head,
    LeftEar,
    RightEar,
    Muzzle,
    Body,
    LeftArm,
    RightArm,
    LeftLeg,
    RightLeg,
}

const PARTS: [Part; 9] = [
    Part::Head,
    Part::LeftEar,
    Part::RightEar,
    Part::Muzzle,
    Part::Body,
    Part::LeftArm,
    Part::RightArm,
    Part::LeftLeg,
    Part::RightLeg,
];

impl Part {
    fn name(self) -> &'static str {
        match self {
            Part::Head => "head",
            Part::LeftEar => "left ear",
            Part::RightEar => "right ear",
            Part::Muzzle => "muzzle",
            Part::Body => "body",
            Part::LeftArm => "left arm",
            Part::RightArm => "right arm",
            Part::LeftLeg => "left leg",
            Part::RightLeg => "right leg",
        }
    }

    /// The part this one is sewn onto, and the width of the blend between them.
    fn parent(self) -> Option<(Part, f64)> {
        match self {
            Part::Head => Some((Part::Body, NECK_BLEND)),
            Part::LeftEar | Part::RightEar => Some((Part::Head, EAR_BLEND)),
            Part::Muzzle => Some((Part::Head, MUZZLE_BLEND)),
            Part::Body => None,
            Part::LeftArm | Part::RightArm => Some((Part::Body, ARM_BLEND)),
            Part::LeftLeg | Part::RightLeg => Some((Part::Body, LEG_BLEND)),
        }
    }
}

const NECK_BLEND: f64 = 0.07;
const EAR_BLEND: f64 = 0.05;
const MUZZLE_BLEND: f64 = 0.05;
const ARM_BLEND: f64 = 0.07;
const LEG_BLEND: f64 = 0.08;

/// Voxel size of the meshing grid, in model units.
const TEDDY_CELL: f64 = 0.038;

/// The teddy's implicit surface: its nine ellipsoids and how they blend.
struct TeddyShape {
    parts: HashMap<Part, Ellipsoid>,
}

impl TeddyShape {
    fn new() -> Self {
        let v = DVec3::new;
        let mut parts = HashMap::new();
        parts.insert(
            Part::Body,
            Ellipsoid::aligned(v(0.0, 0.58, 0.0), v(0.43, 0.52, 0.38)),
        );
        parts.insert(
            Part::Head,
            Ellipsoid::aligned(v(0.0, 1.36, 0.03), v(0.37, 0.34, 0.34)),
        );
        parts.insert(
            Part::Muzzle,
            Ellipsoid::aligned(v(0.0, 1.25, 0.33), v(0.17, 0.13, 0.14)),
        );
        for (s, ear, arm, leg) in [
            (1.0, Part::LeftEar, Part::LeftArm, Part::LeftLeg),
            (-1.0, Part::RightEar, Part::RightArm, Part::RightLeg),
        ] {
            // Ears: round, flat discs facing forward, tilted outward.
            parts.insert(
                ear,
                Ellipsoid::along(
                    v(s * 0.2, 1.66, 0.0),
                    v(s * 0.55, 0.83, -0.05),
                    DVec3::X,
                    0.13,
                    0.14,
                    0.065,
                ),
            );
            // Arms: sausages reaching forward and down from the shoulders.
            parts.insert(
                arm,
                Ellipsoid::along(
                    v(s * 0.44, 0.72, 0.12),
                    v(s * 0.55, -0.62, 0.5),
                    DVec3::Y,
                    0.29,
                    0.125,
                    0.125,
                ),
            );
            // Legs: sitting, pointing forward and a little outward.
            parts.insert(
                leg,
                Ellipsoid::along(
                    v(s * 0.23, 0.18, 0.33),
                    v(s * 0.25, 0.08, 1.0),
                    DVec3::Y,
                    0.3,
                    0.16,
                    0.165,
                ),
            );
        }
        TeddyShape { parts }
    }

    fn part(&self, p: Part) -> &Ellipsoid {
        &self.parts[&p]
    }

    /// Signed distance (approximately) to the blended surface; negative inside.
    fn distance(&self, p: DVec3) -> f64 {
        let d = |part| self.part(part).distance(p);
        let mut head = d(Part::Head);
        for part in [Part::LeftEar, Part::RightEar, Part::Muzzle] {
            head = smooth_min(head, d(part), part.parent().map_or(0.05, |(_, k)| k));
        }
        let mut body = d(Part::Body);
        for part in [Part::LeftArm, Part::RightArm, Part::LeftLeg, Part::RightLeg] {
            body = smooth_min(body, d(part), part.parent().map_or(0.05, |(_, k)| k));
        }
        smooth_min(body, head, NECK_BLEND)
    }

    /// The part a surface point belongs to: the ellipsoid it is closest to.
    fn label(&self, p: DVec3) -> Part {
        let mut best = (f64::INFINITY, Part::Body);
        for part in PARTS {
            let d = self.part(part).distance(p);
            if d < best.0 {
                best = (d, part);
            }
        }
        best.1
    }

    fn bounds(&self) -> (DVec3, DVec3) {
        PARTS.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| {
                let (a, b) = self.part(p).bounds();
                (lo.min(a), hi.max(b))
            },
        )
    }

    fn gradient(&self, p: DVec3) -> DVec3 {
        let e = 1e-5;
        let g = |d: DVec3| (self.distance(p + d) - self.distance(p - d)) / (2.0 * e);
        DVec3::new(g(DVec3::X * e), g(DVec3::Y * e), g(DVec3::Z * e))
    }

    /// Newton steps along the gradient onto the zero set.
    fn project(&self, mut p: DVec3) -> DVec3 {
        for _ in 0..4 {
            let g = self.gradient(p);
            let g2 = g.length_squared();
            if g2 < 1e-12 {
                break;
            }
            p -= g * (self.distance(p) / g2);
        }
        p
    }
}

/// The teddy bear: head, two ears, muzzle, body, two arms and two legs as one closed, manifold
/// surface oriented outward, with per-vertex colours. About 1.75 units tall, sitting on y ≈ 0,
/// facing +z. Deterministic.
pub fn teddy() -> Mesh {
    let shape = TeddyShape::new();
    let (positions, triangles) = mesh_implicit(&|p| shape.distance(p), shape.bounds(), TEDDY_CELL);
    let mut mesh = Mesh {
        positions,
        triangles,
        ..Mesh::default()
    };
    relax(&mut mesh, &|p| shape.project(p), 3);
    orient_outward(&mut mesh);
    let colours = mesh
        .positions
        .iter()
        .map(|&p| teddy_colour(&shape, p))
        .collect();
    mesh.vertex_colour = Some(colours);
    mesh.face_group = vec![0; mesh.triangles.len()];
    mesh.groups = vec!["teddy".into()];
    mesh
}

const FUR: [f32; 3] = [0.62, 0.42, 0.24];
const CREAM: [f32; 3] = [0.93, 0.84, 0.66];
const DARK: [f32; 3] = [0.12, 0.08, 0.06];

fn teddy_colour(shape: &TeddyShape, p: DVec3) -> [f32; 3] {
    let part = shape.label(p);
    match part {
        Part::Muzzle => {
            // A dark nose on the top front of the muzzle.
            let nose = DVec3::new(0.0, 1.315, 0.0);
            let q = (p - nose) / DVec3::new(0.07, 0.045, 1.0);
            if p.z > 0.38 && q.x * q.x + q.y * q.y < 1.0 {
                DARK
            } else {
                CREAM
            }
        }
        Part::Head => {
            let eye = |x: f64| (p.x - x).powi(2) + (p.y - 1.43).powi(2) < 0.038 * 0.038;
            if p.z > 0.2 && (eye(0.14) || eye(-0.14)) {
                DARK
            } else {
                FUR
            }
        }
        Part::LeftEar | Part::RightEar => {
            // The inner ear: the front face, inset from the rim.
            let e = shape.part(part);
            let q = e.local(p) / e.radii;
            if p.z > e.centre.z && q.x * q.x + q.y * q.y < 0.55 {
                CREAM
            } else {
                FUR
            }
        }
        Part::LeftLeg | Part::RightLeg => {
            // The foot pad: the end of the leg.
            let e = shape.part(part);
            if e.local(p).x / e.radii.x > 0.72 {
                CREAM
            } else {
                FUR
            }
        }
        Part::Body | Part::LeftArm | Part::RightArm => FUR,
    }
}

/// A plane cut of the seam file: the plane through `point` with `normal` (pointing into the
/// part that is cut off), limited to `radius` around `point`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneCut {
    pub name: &'static str,
    pub point: DVec3,
    pub normal: DVec3,
    pub radius: f64,
}

/// The teddy's seams: one plane cut per joint (neck, ears, muzzle, shoulders, hips), each
/// fitted to the crease where the two parts blend on `mesh` (which must be [`teddy`]), and a
/// point inside each of the nine named patches.
pub fn teddy_cuts(mesh: &Mesh) -> (Vec<PlaneCut>, Vec<(&'static str, DVec3)>) {
    let shape = TeddyShape::new();
    let labels: Vec<Part> = mesh.positions.iter().map(|&p| shape.label(p)).collect();
    // Which side of each joint a part lies on: the head group versus the body group.
    let group = |p: Part| match p {
        Part::Head | Part::LeftEar | Part::RightEar | Part::Muzzle => Part::Head,
        other => other,
    };
    let mut cuts = Vec::new();
    for part in PARTS {
        let Some((parent, _)) = part.parent() else {
            continue;
        };
        // Crease points: midpoints of edges whose ends belong to the two parts.
        let mut crease = Vec::new();
        for t in &mesh.triangles {
            for i in 0..3 {
                let (a, b) = (t[i] as usize, t[(i + 1) % 3] as usize);
                if a > b {
                    continue;
                }
                let (la, lb) = (labels[a], labels[b]);
                let side = |l: Part| {
                    if part == Part::Head { group(l) } else { l }
                };
                let (sa, sb) = (side(la), side(lb));
                if (sa == part && sb == parent) || (sa == parent && sb == part) {
                    crease.push((mesh.positions[a] + mesh.positions[b]) * 0.5);
                }
            }
        }
        if crease.is_empty() {
            continue;
        }
        let centre = crease.iter().copied().sum::<DVec3>() / crease.len() as f64;
        let mut normal = plane_normal(&crease, centre);
        // Point the normal into the part that is cut off.
        if normal.dot(shape.part(part).centre - centre) < 0.0 {
            normal = -normal;
        }
        let (point, normal) = (round3(centre), round3(normal));
        // The radius takes in the joint's curve with room to spare, and stops well short of
        // any other curve where the plane meets the surface.
        let mut curves = plane_curves(mesh, point, normal);
        curves.sort_by(|a, b| a.0.total_cmp(&b.0));
        let joint = curves.first().map_or(0.0, |c| c.1);
        let next = curves.get(1).map_or(f64::INFINITY, |c| c.0);
        let radius = (joint * 1.3).min(0.5 * (joint + next));
        cuts.push(PlaneCut {
            name: part.name(),
            point,
            normal,
            radius: (radius * 1000.0).round() / 1000.0,
        });
    }
    let inside = PARTS
        .iter()
        .map(|&part| {
            let e = shape.part(part);
            let p = match part {
                Part::Body => DVec3::new(0.0, 0.6, 0.4),
                Part::Head => DVec3::new(0.0, 1.4, -0.35),
                Part::Muzzle => DVec3::new(0.0, 1.2, 0.5),
                _ => e.surface_towards(e.axes[0]),
            };
            (part.name(), round3(p))
        })
        .collect();
    (cuts, inside)
}

/// The closed curves where the plane through `point` with `normal` meets `mesh`, each as the
/// (nearest, farthest) distance of its points from `point`.
fn plane_curves(mesh: &Mesh, point: DVec3, normal: DVec3) -> Vec<(f64, f64)> {
    let height = |v: u32| (mesh.positions[v as usize] - point).dot(normal);
    let mut edge_id: HashMap<(u32, u32), usize> = HashMap::new();
    let mut reach: Vec<(f64, f64)> = Vec::new();
    let mut parent: Vec<usize> = Vec::new();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for t in &mesh.triangles {
        let mut crossed = Vec::new();
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            let (ha, hb) = (height(a), height(b));
            if (ha < 0.0) == (hb < 0.0) {
                continue;
            }
            let id = *edge_id.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
                let d = (pa + (pb - pa) * (ha / (ha - hb)) - point).length();
                reach.push((d, d));
                parent.push(parent.len());
                parent.len() - 1
            });
            crossed.push(id);
        }
        if let [a, b] = crossed[..] {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            parent[ra] = rb;
        }
    }
    let mut curves: HashMap<usize, (f64, f64)> = HashMap::new();
    for (i, &(near, far)) in reach.iter().enumerate() {
        let r = root(&mut parent, i);
        let e = curves.entry(r).or_insert((near, far));
        *e = (e.0.min(near), e.1.max(far));
    }
    let mut out: Vec<(f64, f64)> = curves.into_values().collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    out
}

/// The normal of the plane that best fits `points` (the smallest principal axis), by inverse
/// iteration on the covariance: a 3×3 eigenproblem is too small to warrant a crate.
fn plane_normal(points: &[DVec3], centre: DVec3) -> DVec3 {
    let mut cov = DMat3::ZERO;
    for p in points {
        let d = *p - centre;
        cov += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    let scale = cov.x_axis.x + cov.y_axis.y + cov.z_axis.z;
    let shifted = cov + DMat3::IDENTITY * (scale * 1e-6 + 1e-12);
    let inv = shifted.inverse();
    let mut v = DVec3::new(0.577, 0.577, 0.577);
    for _ in 0..50 {
        let w = inv * v;
        let len = w.length();
        if !len.is_finite() || len == 0.0 {
            break;
        }
        v = w / len;
    }
    v
}

fn round3(p: DVec3) -> DVec3 {
    (p * 1000.0).round() / 1000.0
}

fn fmt_point(p: DVec3) -> String {
    let c = |x: f64| {
        let x = if x == 0.0 { 0.0 } else { x }; // no "-0.0"
        format!("{x:.3}")
    };
    format!("({}, {}, {})", c(p.x), c(p.y), c(p.z))
}

/// The teddy's seam file (RON), as committed in `patterns/teddy.seams.ron`.
pub fn teddy_seams() -> String {
    let mesh = teddy();
    let (cuts, inside) = teddy_cuts(&mesh);
    let mut s = String::from(
        "// The teddy bear's seams, made by `cargo run --example make_patterns` (src/examples.rs).\n\
         // One plane cut at every joint, limited to a radius so it only cuts that joint, and a\n\
         // point inside each of the nine patches. Left and right are the bear's own (its left is +x).\n\
         (\n    seams: [\n",
    );
    for c in &cuts {
        s += &format!(
            "        Plane(name: \"{}\", point: {}, normal: {}, radius: {:.3}),\n",
            c.name,
            fmt_point(c.point),
            fmt_point(c.normal),
            c.radius
        );
    }
    s += "    ],\n    patches: [\n";
    for (name, p) in inside {
        s += &format!("        (name: \"{name}\", inside: {}),\n", fmt_point(p));
    }
    s += "    ],\n)\n";
    s
}

/// Subdivision frequency of the ball's icosahedron: 10 f² + 2 vertices.
const BALL_FREQUENCY: u32 = 10;

/// A ball: a geodesic sphere of radius 1 centred at the origin, 1002 vertices, with a vertex at
/// each pole (y = ±1). Deterministic.
pub fn ball() -> Mesh {
    let (corners, faces) = icosahedron();
    let f = BALL_FREQUENCY;
    // Points are keyed by their exact integer barycentric weights on the icosahedron's corners,
    // so the points on a shared edge are shared.
    let mut index: HashMap<Vec<(u32, u32)>, u32> = HashMap::new();
    let mut positions = Vec::new();
    let mut point = |w: [(u32, u32); 3]| -> u32 {
        let mut key: Vec<(u32, u32)> = w.iter().copied().filter(|&(_, k)| k > 0).collect();
        key.sort_unstable();
        *index.entry(key.clone()).or_insert_with(|| {
            // Sum in corner order so the same point is computed the same way from every face.
            let p = key.iter().fold(DVec3::ZERO, |acc, &(c, k)| {
                acc + corners[c as usize] * (k as f64 / f as f64)
            });
            positions.push(p.normalize());
            positions.len() as u32 - 1
        })
    };
    let mut triangles = Vec::new();
    for [a, b, c] in faces {
        // Grid point (i, j) of the face: weights (f − i − j, i, j) on (a, b, c).
        let mut id = |i: u32, j: u32| point([(a, f - i - j), (b, i), (c, j)]);
        for j in 0..f {
            for i in 0..(f - j) {
                let p00 = id(i, j);
                let p10 = id(i + 1, j);
                let p01 = id(i, j + 1);
                triangles.push([p00, p10, p01]);
                if i + j + 1 < f {
                    let p11 = id(i + 1, j + 1);
                    triangles.push([p10, p11, p01]);
                }
            }
        }
    }
    let mut mesh = Mesh {
        positions,
        triangles,
        ..Mesh::default()
    };
    orient_outward(&mut mesh);
    mesh.face_group = vec![0; mesh.triangles.len()];
    mesh.groups = vec!["ball".into()];
    mesh
}

/// An icosahedron inscribed in the unit sphere with two opposite corners on the y axis.
fn icosahedron() -> (Vec<DVec3>, Vec<[u32; 3]>) {
    // Corner 0 at the top, 1..=5 an upper ring, 6..=10 a lower ring, 11 at the bottom.
    let y = 1.0 / 5f64.sqrt();
    let r = 2.0 * y;
    // cos and sin of k·72° and k·72° + 36°, from √5 alone (no trigonometry, so no libm).
    let s5 = 5f64.sqrt();
    let c72 = (s5 - 1.0) / 4.0;
    let c36 = (s5 + 1.0) / 4.0;
    let s72 = (10.0 + 2.0 * s5).sqrt() / 4.0;
    let s36 = (10.0 - 2.0 * s5).sqrt() / 4.0;
    let upper = [
        (1.0, 0.0),
        (c72, s72),
        (-c36, s36),
        (-c36, -s36),
        (c72, -s72),
    ];
    let lower = [
        (c36, s36),
        (-c72, s72),
        (-1.0, 0.0),
        (-c72, -s72),
        (c36, -s36),
    ];
    let mut v = vec![DVec3::Y];
    v.extend(upper.iter().map(|&(c, s)| DVec3::new(r * c, y, r * s)));
    v.extend(lower.iter().map(|&(c, s)| DVec3::new(r * c, -y, r * s)));
    v.push(-DVec3::Y);
    let mut f = Vec::new();
    for k in 0..5u32 {
        let (u0, u1) = (1 + k, 1 + (k + 1) % 5);
        let (l0, l1) = (6 + k, 6 + (k + 1) % 5);
        f.push([0, u1, u0]);
        f.push([u0, u1, l0]);
        f.push([u1, l1, l0]);
        f.push([11, l0, l1]);
    }
    (v, f)
}

/// The ball's seam file (RON), as committed in `patterns/ball.seams.ron`.
pub fn ball_seams() -> String {
    // The last rounds of a ball close to about 12 stitches: at the default 150 mm (75 mm per
    // unit) and 5 mm stitches that is a circle of radius ≈ 0.13, a plane at y ≈ −0.99.
    let r: f64 = 0.13;
    let y = -(1.0 - r * r).sqrt();
    format!(
        "// The ball's seams, made by `cargo run --example make_patterns` (src/examples.rs).\n\
         // A crocheter makes a ball in one piece: a magic ring at the top, increase, work even,\n\
         // decrease to a small opening, stuff, and close it. One small plane cut near the bottom\n\
         // pole makes that opening; the tiny cap below it is the closing.\n\
         (\n    seams: [\n        Plane(name: \"opening\", point: {}, normal: (0.000, -1.000, 0.000), radius: 0.300),\n    ],\n\
         \x20   patches: [\n        (name: \"ball\", inside: (0.000, 1.000, 0.000)),\n        (name: \"closing\", inside: (0.000, -1.000, 0.000)),\n    ],\n)\n",
        fmt_point(round3(DVec3::new(0.0, y, 0.0)))
    )
}

/// A closed surface: the zero set of `sdf` (negative inside) within `bounds`, meshed with
/// surface nets on a grid of `cell`, faces outward, one group. For shapes with known answers in
/// tests (a tube that branches, a torus).
pub fn implicit(sdf: &dyn Fn(DVec3) -> f64, bounds: (DVec3, DVec3), cell: f64) -> Mesh {
    let (positions, triangles) = mesh_implicit(sdf, bounds, cell);
    let mut mesh = Mesh {
        positions,
        triangles,
        ..Mesh::default()
    };
    orient_outward(&mut mesh);
    mesh.face_group = vec![0; mesh.triangles.len()];
    mesh.groups = vec!["shape".into()];
    mesh
}

/// Meshes the zero set of `sdf` inside `bounds` with naive surface nets on a grid of `cell`.
fn mesh_implicit(
    sdf: &dyn Fn(DVec3) -> f64,
    bounds: (DVec3, DVec3),
    cell: f64,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    // Two empty cells of margin on every side so the surface is closed.
    // The grid is centred on the box, so a mirror-symmetric shape gets mirror-symmetric samples
    // (the bear's left and right parts come out the same).
    let size = ((bounds.1 - bounds.0) / cell).ceil() + DVec3::splat(5.0);
    let dims = [size.x as u32, size.y as u32, size.z as u32];
    let origin = (bounds.0 + bounds.1) * 0.5 - (size - DVec3::ONE) * (0.5 * cell);
    let shape = RuntimeShape::<u32, 3>::new(dims);
    let mut field = vec![1.0f32; shape.usize()];
    for (i, value) in field.iter_mut().enumerate() {
        let [x, y, z] = shape.delinearize(i as u32);
        let p = origin + DVec3::new(x as f64, y as f64, z as f64) * cell;
        *value = sdf(p) as f32;
    }
    let mut buffer = SurfaceNetsBuffer::default();
    surface_nets(
        &field,
        &shape,
        [0; 3],
        [dims[0] - 1, dims[1] - 1, dims[2] - 1],
        &mut buffer,
    );
    let positions = buffer
        .positions
        .iter()
        .map(|p| origin + DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) * cell)
        .collect();
    let triangles = buffer
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    (positions, triangles)
}

/// Evens out the vertices: `rounds` of moving each vertex halfway to the mean of its
/// neighbours, then back onto the surface with `project`.
fn relax(mesh: &mut Mesh, project: &dyn Fn(DVec3) -> DVec3, rounds: usize) {
    let n = mesh.positions.len();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in &mesh.triangles {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            neighbours[a as usize].push(b);
            neighbours[b as usize].push(a);
        }
    }
    for list in &mut neighbours {
        list.sort_unstable();
        list.dedup();
    }
    for p in &mut mesh.positions {
        *p = project(*p);
    }
    for _ in 0..rounds {
        let next: Vec<DVec3> = (0..n)
            .map(|v| {
                let list = &neighbours[v];
                if list.is_empty() {
                    return mesh.positions[v];
                }
                let mean = list
                    .iter()
                    .map(|&u| mesh.positions[u as usize])
                    .sum::<DVec3>()
                    / list.len() as f64;
                project(mesh.positions[v].lerp(mean, 0.5))
            })
            .collect();
        mesh.positions = next;
    }
}

/// Signed volume enclosed by a closed triangle mesh (positive when it faces outward).
pub fn signed_volume(positions: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

fn orient_outward(mesh: &mut Mesh) {
    if signed_volume(&mesh.positions, &mesh.triangles) < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
}

/// The comment at the top of `patterns/teddy.obj`.
pub const TEDDY_COMMENT: &str = "A sitting teddy bear, made by knit3d's `cargo run --example make_patterns` (src/examples.rs).\n\
Nine blended ellipsoids meshed with fast-surface-nets; y up, facing +z; cut it with teddy.seams.ron.";

/// The comment at the top of `patterns/ball.obj`.
pub const BALL_COMMENT: &str = "A ball: a geodesic sphere of radius 1, made by knit3d's `cargo run --example make_patterns` (src/examples.rs).\n\
Cut it with ball.seams.ron.";
