//! Segmentation: cut the cleaned mesh along the user's seams into patches, and find each
//! patch's topology. Entry point: [`segment`].
//!
//! A patch that is a disk, or a disk with holes, goes on to wrapping: its longest boundary is
//! the outer one and every other hole is filled with a fan around a new centre vertex (the
//! crocheter makes a bowl and sews the limbs on afterwards). A closed patch or one of higher
//! genus is reported with a warning and left out.
//!
//! How: the mesh is copied into a [`cut::CutMesh`] and every seam is cut into it in turn, as
//! the zero set of a plane restricted to some of its pieces (`Plane`: the pieces within the
//! radius; `Line`: for each pair of consecutive points, the path between them on the plane
//! through both that contains their averaged normal). Triangles are split on the zero set,
//! so the cut is exact. Then [`build`] takes the pieces left connected across uncut edges,
//! splits each vertex into one copy per fan of triangles between cuts, and walks the
//! boundaries.

mod build;
mod cut;
mod limbs;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::mesh::Mesh;
use crate::mesh::closest::{Hit, SurfaceIndex, closest_on_triangle};
use crate::seams::{Seam, SeamFile};
use crate::{Error, Warning};
use cut::{CutMesh, EdgeMap, Refined, Selection, key};
pub use limbs::{AUTO_BODY, AutoCut, Limb, auto_seams, cut_automatically, handle_cut};

/// What kind of surface a patch is, from its boundaries and Euler characteristic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Topology {
    /// One boundary, χ = 1: ready to wrap.
    Disk,
    /// One outer boundary and `holes` more, χ = 1 − holes: the holes are filled.
    DiskWithHoles { holes: usize },
    /// No boundary, χ = 2: worked pole to pole (a ball, a body).
    Sphere,
    /// Anything else (a torus, a disk with a handle): needs more seams.
    Other { boundaries: usize, euler: i64 },
}

impl Topology {
    /// Whether this patch can be wrapped into rounds.
    pub fn is_workable(self) -> bool {
        matches!(
            self,
            Topology::Disk | Topology::DiskWithHoles { .. } | Topology::Sphere
        )
    }
}

/// A closed boundary loop of a patch.
#[derive(Clone, Debug)]
pub struct Boundary {
    /// Vertex indices into the patch's `positions`, in order around the loop (not repeated at
    /// the end), running so that the patch lies to the left when seen from outside.
    pub vertices: Vec<u32>,
    pub length: f64,
    /// The patch on the other side of this seam, if any (index into [`Patches::patches`]).
    pub neighbour: Option<usize>,
}

/// One piece of the toy, crocheted separately. Positions are in the same units as the mesh it
/// was cut from (millimetres, in the pipeline).
#[derive(Clone, Debug)]
pub struct Patch {
    pub name: String,
    pub positions: Vec<DVec3>,
    /// Triangles of the patch, including the fans that fill its holes.
    pub triangles: Vec<[u32; 3]>,
    /// For every triangle, the mesh triangle it was cut from (`None` for hole-filling fans).
    pub source_face: Vec<Option<u32>>,
    /// All boundary loops of the patch as cut, the outer one (the longest) first. Holes that
    /// were filled are still listed here: they are where other patches are sewn on.
    pub boundaries: Vec<Boundary>,
    /// Euler characteristic V − E + F of the patch as cut (before filling).
    pub euler: i64,
    pub topology: Topology,
    /// Surface area as cut (before filling), in squared mesh units.
    pub area: f64,
    /// Number of mesh faces (triangles after cutting) in the patch, before filling.
    pub faces: usize,
    /// Where a closed patch's magic ring goes (the seam file's `start`), in mesh units.
    pub start: Option<DVec3>,
}

/// Where two patches meet: the crocheter sews them together along this curve. There is one
/// join per stretch of boundary two patches share (usually one whole loop per pair).
#[derive(Clone, Debug, PartialEq)]
pub struct SeamJoin {
    /// The two patches, by index into [`Patches::patches`], the lower first.
    pub patches: [usize; 2],
    /// The shared boundary, as a polyline in mesh units, running along the first patch's
    /// boundary; a whole shared loop is closed (its first point repeated at the end).
    pub curve: Vec<DVec3>,
}

/// The result of segmentation.
#[derive(Clone, Debug, Default)]
pub struct Patches {
    /// Every patch, workable or not (check [`Patch::topology`]).
    pub patches: Vec<Patch>,
    pub seams: Vec<SeamJoin>,
    pub warnings: Vec<Warning>,
}

/// Cuts `mesh` into patches along the seams of `seams` (or, without a seam file, along the
/// OBJ's groups when there are several, else into connected components).
///
/// * `mesh`: a cleaned mesh (consistently oriented, outward normals), in millimetres in the
///   pipeline; `seams`: the seam file in the same units ([`SeamFile::scaled`]).
///
/// Returns every patch (named patches first in the seam file's order, then the others from the
/// largest down), with its boundaries, Euler characteristic and topology, holes filled when it
/// is a disk with holes; the seams between patches; and warnings: a seam that cuts nothing or
/// could not be followed, two names for one patch, a patch that is not a disk (add a seam).
/// An invalid mesh (indices out of range, non-finite positions) is an error.
pub fn segment(mesh: &Mesh, seams: Option<&SeamFile>) -> crate::Result<Patches> {
    let nv = mesh.positions.len();
    if let Some(t) = mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&v| v as usize >= nv))
    {
        return Err(Error::input(
            "<mesh>",
            format!("triangle {t} refers to a vertex that does not exist"),
        ));
    }
    if mesh.positions.iter().any(|p| !p.is_finite()) {
        return Err(Error::input("<mesh>", "a vertex position is not finite"));
    }
    let mut warnings = Vec::new();
    let mut cm = CutMesh::new(mesh.positions.clone(), mesh.triangles.clone());
    let group_of = |t: usize| mesh.face_group.get(t).copied().unwrap_or(0);
    let group_mode =
        seams.is_none() && (1..mesh.triangles.len()).any(|t| group_of(t) != group_of(0));
    if group_mode {
        // Without a seam file, the boundaries between the OBJ's groups are the seams.
        let edges = EdgeMap::new(&mesh.triangles);
        for tri in &mesh.triangles {
            for i in 0..3 {
                let (a, b) = (tri[i], tri[(i + 1) % 3]);
                if let Some([t1, t2]) = edges.faces(a, b).pair()
                    && group_of(t1 as usize) != group_of(t2 as usize)
                {
                    cm.cut.insert(key(a, b));
                }
            }
        }
    }
    if let Some(file) = seams {
        // Lines are snapped to the surface as loaded (not as cut so far): before anything is
        // cut, the cut mesh's grid finds their points' nearest triangles. Where two are
        // exactly as near, an index is asked (as it always was).
        let snapped: Vec<Vec<Option<Hit>>> = file
            .seams
            .iter()
            .map(|seam| match seam {
                Seam::Line { points, .. } => points
                    .iter()
                    .map(|p| nearest_alone(&mut cm, mesh, DVec3::from_array(*p)))
                    .collect(),
                Seam::Plane { .. } => Vec::new(),
            })
            .collect();
        let mut index: Option<SurfaceIndex> = None;
        for (i, seam) in file.seams.iter().enumerate() {
            let label = seam.label(i);
            match seam {
                Seam::Plane {
                    point,
                    normal,
                    radius,
                    ..
                } => {
                    let n = DVec3::from_array(*normal).normalize_or_zero();
                    if n == DVec3::ZERO || !radius.is_finite() || *radius <= 0.0 {
                        warnings.push(Warning::new(format!(
                            "{label}: no direction or radius; skipped"
                        )));
                        continue;
                    }
                    let centre = DVec3::from_array(*point);
                    let outcome = cm.cut_plane(
                        n,
                        centre,
                        &Selection::Within {
                            centre,
                            radius: *radius,
                        },
                    );
                    if outcome.edges == 0 {
                        warnings.push(Warning::new(plane_miss(&label, *radius, &outcome.pieces)));
                    }
                }
                Seam::Line { points, closed, .. } => {
                    // Else a line's few points are looked up in an index of the cells round
                    // them alone, far cheaper to build than the whole mesh's; that is built
                    // (once) only should a point lie too far from the others for it. Both
                    // answer as the whole one would.
                    let mut near: Option<SurfaceIndex> = None;
                    let mut closest = |k: usize, p: DVec3| {
                        if let Some(hit) = snapped[i][k] {
                            return Some(hit);
                        }
                        if index.is_none() {
                            let near = near.get_or_insert_with(|| {
                                let at: Vec<DVec3> =
                                    points.iter().map(|p| DVec3::from_array(*p)).collect();
                                SurfaceIndex::around(
                                    &mesh.positions,
                                    &mesh.triangles,
                                    &at,
                                    LINE_RINGS,
                                )
                            });
                            if let Ok(hit) = near.closest_listed(p) {
                                return hit;
                            }
                        }
                        index
                            .get_or_insert_with(|| {
                                SurfaceIndex::new(&mesh.positions, &mesh.triangles)
                            })
                            .closest(p)
                    };
                    cut_line(
                        &mut cm,
                        mesh,
                        &mut closest,
                        points,
                        *closed,
                        &label,
                        &mut warnings,
                    );
                }
            }
        }
    }

    let mut cut = cm;
    let cm = cut.finish();
    let (pieces, piece_of) = build::pieces(&cm);
    // Names: from the seam file, else from the groups, else "patch k" from the largest down.
    let mut names: Vec<Option<String>> = vec![None; pieces.len()];
    let mut rank: Vec<(u8, usize)> = vec![(2, 0); pieces.len()];
    let mut starts: Vec<Option<DVec3>> = vec![None; pieces.len()];
    let mut closes: Vec<bool> = vec![false; pieces.len()];
    if let Some(file) = seams.filter(|f| !f.patches.is_empty()) {
        let points: Vec<DVec3> = file
            .patches
            .iter()
            .map(|named| DVec3::from_array(named.inside))
            .collect();
        let nearest = nearest_pieces(&mut cut, &cm, &piece_of, &points);
        for (k, named) in file.patches.iter().enumerate() {
            let Some(p) = nearest[k] else {
                continue;
            };
            match &names[p] {
                Some(first) => warnings.push(Warning::patch(
                    named.name.clone(),
                    format!("its point lies in the same patch as \"{first}\" (no seam separates them); the patch keeps the name \"{first}\""),
                )),
                None => {
                    names[p] = Some(named.name.clone());
                    starts[p] = named.start.map(DVec3::from_array);
                    closes[p] = named.closed;
                    rank[p] = (0, k);
                }
            }
        }
    }
    if group_mode {
        for (p, piece) in pieces.iter().enumerate() {
            if names[p].is_some() {
                continue;
            }
            let t = piece.mesh_triangles[0] as usize;
            let g = group_of(cm.origin[t] as usize);
            if let Some(name) = mesh.groups.get(g as usize).filter(|n| !n.trim().is_empty()) {
                names[p] = Some(name.clone());
                rank[p] = (1, g as usize);
            }
        }
    }
    let mut order: Vec<usize> = (0..pieces.len()).collect();
    order.sort_by(|&a, &b| {
        rank[a]
            .cmp(&rank[b])
            .then(pieces[b].patch.area.total_cmp(&pieces[a].patch.area))
            .then(a.cmp(&b))
    });
    let mut taken: std::collections::HashSet<String> = names.iter().flatten().cloned().collect();
    let mut used: std::collections::HashSet<String> = std::collections::HashSet::new();
    let mut counter = 0;
    let mut final_names = vec![String::new(); pieces.len()];
    for &p in &order {
        let name = match &names[p] {
            Some(n) if used.insert(n.clone()) => n.clone(),
            Some(n) => {
                // A group in several pieces: "ear", "ear 2", ...
                let mut k = 2;
                while taken.contains(&format!("{n} {k}")) {
                    k += 1;
                }
                let name = format!("{n} {k}");
                taken.insert(name.clone());
                name
            }
            None => loop {
                counter += 1;
                let name = format!("patch {counter}");
                if !taken.contains(&name) {
                    taken.insert(name.clone());
                    break name;
                }
            },
        };
        used.insert(name.clone());
        final_names[p] = name;
    }
    let mut new_index = vec![0usize; pieces.len()];
    for (i, &p) in order.iter().enumerate() {
        new_index[p] = i;
    }
    let joins_old = build::joins(&pieces);
    let mut slots: Vec<Option<Patch>> = pieces.into_iter().map(|p| Some(p.patch)).collect();
    let mut patches = Vec::with_capacity(order.len());
    for &p in &order {
        let Some(mut patch) = slots[p].take() else {
            continue;
        };
        patch.name = final_names[p].clone();
        patch.start = starts[p];
        if closes[p] {
            build::close(&mut patch);
        }
        for b in &mut patch.boundaries {
            b.neighbour = b.neighbour.map(|q| new_index[q]);
        }
        if let Topology::Other { boundaries, euler } = patch.topology {
            warnings.push(Warning::patch(
                patch.name.clone(),
                format!(
                    "not a disk ({boundaries} boundaries, Euler characteristic {euler}: it has a handle or a tunnel): add a seam across the handle"
                ),
            ));
        }
        patches.push(patch);
    }
    let mut seams_out: Vec<SeamJoin> = joins_old
        .into_iter()
        .map(|j| {
            let [a, b] = j.patches.map(|q| new_index[q]);
            if a < b {
                SeamJoin {
                    patches: [a, b],
                    curve: j.curve,
                }
            } else {
                let mut curve = j.curve;
                curve.reverse();
                SeamJoin {
                    patches: [b, a],
                    curve,
                }
            }
        })
        .collect();
    seams_out.extend(touching_joins(&mut patches));
    seams_out.sort_by_key(|s| s.patches);
    Ok(Patches {
        patches,
        seams: seams_out,
        warnings,
    })
}

/// For each point, the piece of the cut mesh's triangle nearest to it (`None` for a point that
/// is not finite, or an empty mesh): the piece of the triangle [`SurfaceIndex::closest`]
/// finds. The triangles whose boxes come no farther than the nearest corner of any triangle
/// (found through the cut's grid) are measured exactly. When triangles of two pieces are
/// exactly as near (the point is on a seam), the index is built and asked, as it always was.
fn nearest_pieces(
    cut: &mut CutMesh,
    cm: &Refined,
    piece_of: &[usize],
    points: &[DVec3],
) -> Vec<Option<usize>> {
    let corners = |t: usize| cm.triangles[t].map(|v| cm.positions[v as usize]);
    let mut index: Option<SurfaceIndex> = None;
    points
        .iter()
        .map(|&p| {
            let (_, candidates) = cut.nearest_candidates(p)?;
            // The exact nearest distance, and whether every triangle at it is in one piece.
            let mut best: Option<(f64, usize, bool)> = None;
            for t in candidates {
                let (q, _) = closest_on_triangle(p, &corners(t as usize));
                let d = q.distance(p);
                let piece = piece_of[t as usize];
                best = match best {
                    Some((bd, bp, one)) if d == bd => Some((bd, bp, one && piece == bp)),
                    Some(b) if d > b.0 => Some(b),
                    _ => Some((d, piece, true)),
                };
            }
            match best {
                Some((_, piece, true)) => Some(piece),
                _ => {
                    let index = index
                        .get_or_insert_with(|| SurfaceIndex::new(&cm.positions, &cm.triangles));
                    index.closest(p).map(|hit| piece_of[hit.triangle as usize])
                }
            }
        })
        .collect()
}

/// The nearest point to `p` of the surface as loaded, through the grid of `cm` before anything
/// is cut (its triangles and positions are the mesh's then): the hit [`SurfaceIndex::closest`]
/// gives when one triangle alone is nearest (it finds the nearest, the first of its search
/// among equals), else `None`.
fn nearest_alone(cm: &mut CutMesh, mesh: &Mesh, p: DVec3) -> Option<Hit> {
    let (_, candidates) = cm.candidates(p)?;
    // The nearest so far, and whether no other triangle is as near.
    let mut best: Option<(Hit, bool)> = None;
    for t in candidates {
        let (point, bary) = closest_on_triangle(p, &mesh.corners(t as usize));
        let distance = point.distance(p);
        if !distance.is_finite() {
            return None;
        }
        match &mut best {
            Some((b, alone)) if distance == b.distance => *alone = false,
            Some((b, _)) if distance > b.distance => {}
            _ => {
                let hit = Hit {
                    triangle: t,
                    bary,
                    point,
                    distance,
                };
                best = Some((hit, true));
            }
        }
    }
    best.filter(|b| b.1).map(|b| b.0)
}

/// A free edge (a boundary not shared with another patch) lies on another patch when at least
/// this share of its points are within [`TOUCH_REACH`] of that patch's surface.
const TOUCH_SHARE: f64 = 0.8;
/// How near a free edge must lie to another patch's surface to be sewn onto it, as a share of
/// the model's bounding-box diagonal (the Teapot's spout ends about 5 mm, 2.5 %, inside its
/// body at 150 mm).
const TOUCH_REACH: f64 = 0.035;

/// Joins between patches that touch without sharing edges (separate surfaces, as the
/// Teapot's lid, spout and handle are on its body; groups exported apart): every boundary with
/// no patch across it that lies on another patch's surface is sewn onto that patch there. The
/// boundary's `neighbour` is set, and the join's curve is the boundary loop (closed), running
/// along the patch whose edge it is. One join per pair of patches.
fn touching_joins(patches: &mut [Patch]) -> Vec<SeamJoin> {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in patches.iter().flat_map(|p| &p.positions) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let reach = TOUCH_REACH * lo.distance(hi);
    if patches.len() < 2 || !reach.is_finite() {
        return Vec::new();
    }
    // The surfaces as cut (not their hole-filling fans), built when first needed.
    let mut index: Vec<Option<SurfaceIndex>> = (0..patches.len()).map(|_| None).collect();
    // A point farther than the reach from a patch's box is near none of it: a patch too few
    // points come near needs no index at all.
    let boxes: Vec<(DVec3, DVec3)> = patches
        .iter()
        .map(|p| {
            p.positions.iter().fold(
                (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
                |(lo, hi), &x| (lo.min(x), hi.max(x)),
            )
        })
        .collect();
    let near_box = |x: DVec3, q: usize| {
        let (lo, hi) = boxes[q];
        (lo - x).max(x - hi).max(DVec3::ZERO).length() <= reach
    };
    let mut out: Vec<SeamJoin> = Vec::new();
    // (edge's patch, the patch it lies on) of every join made.
    let mut made: Vec<(usize, usize)> = Vec::new();
    for p in 0..patches.len() {
        for b in 0..patches[p].boundaries.len() {
            if patches[p].boundaries[b].neighbour.is_some() {
                continue;
            }
            let points: Vec<DVec3> = patches[p].boundaries[b]
                .vertices
                .iter()
                .map(|&v| patches[p].positions[v as usize])
                .collect();
            let mut best: Option<(f64, usize)> = None;
            for (q, other) in patches.iter().enumerate() {
                if q == p {
                    continue;
                }
                let could = points.iter().filter(|&&x| near_box(x, q)).count();
                if (could as f64 / points.len().max(1) as f64) < TOUCH_SHARE {
                    continue;
                }
                let surface = index[q].get_or_insert_with(|| {
                    SurfaceIndex::new(&other.positions, &other.triangles[..other.faces])
                });
                let near = points
                    .iter()
                    .filter(|&&x| surface.closest_within(x, reach).is_some())
                    .count();
                let share = near as f64 / points.len().max(1) as f64;
                if share >= TOUCH_SHARE && best.is_none_or(|b| share > b.0) {
                    best = Some((share, q));
                }
            }
            let Some((_, q)) = best else { continue };
            // Two rims that meet (a lid in its opening) are one join, not two.
            if made.contains(&(q, p)) {
                continue;
            }
            made.push((p, q));
            let pair = [p.min(q), p.max(q)];
            patches[p].boundaries[b].neighbour = Some(q);
            let mut curve = points;
            curve.extend(curve.first().copied());
            out.push(SeamJoin {
                patches: pair,
                curve,
            });
        }
        if !patches[p].boundaries.is_empty() {
            continue;
        }
        // A closed patch against another (two balls, two boxes): sewn where they touch. The
        // curve is the closed patch's vertices on the other's surface (not in order).
        for q in 0..patches.len() {
            if q == p
                || made.contains(&(q, p))
                || patches[p]
                    .positions
                    .iter()
                    .filter(|&&x| near_box(x, q))
                    .count()
                    < 3
            {
                continue;
            }
            let other = &patches[q];
            let surface = index[q].get_or_insert_with(|| {
                SurfaceIndex::new(&other.positions, &other.triangles[..other.faces])
            });
            let contact: Vec<DVec3> = patches[p]
                .positions
                .iter()
                .copied()
                .filter(|&x| surface.closest_within(x, reach).is_some())
                .collect();
            if contact.len() >= 3 {
                made.push((p, q));
                out.push(SeamJoin {
                    patches: [p.min(q), p.max(q)],
                    curve: contact,
                });
            }
        }
    }
    out
}

/// The warning for a plane that cut nothing, saying why.
fn plane_miss(label: &str, radius: f64, pieces: &[(f64, f64)]) -> String {
    // The piece that the smallest radius would take whole.
    let nearest = pieces.iter().min_by(|a, b| a.1.total_cmp(&b.1));
    match nearest {
        Some(&(near, far)) => format!(
            "{label} cuts nothing: no piece of the plane's cut lies wholly within radius {radius:.4} of its point; the nearest piece lies {near:.4} to {far:.4} from it: make the radius larger than {far:.4} (or move the point)"
        ),
        None => format!("{label} cuts nothing: the plane does not meet the surface"),
    }
}

/// How many cells round a line's points the index its points are snapped by lists (a point
/// a little off the surface still finds it within them).
const LINE_RINGS: usize = 3;

/// Cuts a line drawn on the surface: snaps its points (`closest`: the nearest point of the
/// surface as loaded), then joins consecutive points along the intersection of the surface
/// with the plane through both points that contains their averaged normal.
fn cut_line(
    cm: &mut CutMesh,
    mesh: &Mesh,
    closest: &mut dyn FnMut(usize, DVec3) -> Option<Hit>,
    points: &[[f64; 3]],
    closed: bool,
    label: &str,
    warnings: &mut Vec<Warning>,
) {
    // Area-weighted vertex normals, interpolated: smoother than face normals, so the joining
    // planes do not tilt with the facets.
    let mut vertex_normal = vec![DVec3::ZERO; mesh.positions.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = mesh.corners(t);
        let n = (b - a).cross(c - a);
        for &v in tri {
            vertex_normal[v as usize] += n;
        }
    }
    let surface_normal = |hit: &Hit| {
        let tri = mesh.triangles[hit.triangle as usize];
        let n = (0..3).fold(DVec3::ZERO, |acc, i| {
            acc + vertex_normal[tri[i] as usize].normalize_or_zero() * hit.bary[i]
        });
        let [a, b, c] = mesh.corners(hit.triangle as usize);
        n.try_normalize()
            .unwrap_or_else(|| (b - a).cross(c - a).normalize_or_zero())
    };
    // How far an open line's end may be moved onto a boundary or seam (a closed line has none).
    let reach = if closed {
        0.0
    } else {
        let (lo, hi) = mesh.bounds();
        (3.0 * cm.mean_edge()).max(0.03 * lo.distance(hi))
    };
    let mut verts: Vec<(u32, DVec3)> = Vec::new();
    for (k, p) in points.iter().enumerate() {
        let p = DVec3::from_array(*p);
        let Some(hit) = closest(k, p) else {
            warnings.push(Warning::new(format!(
                "{label}: point {} cannot be placed on the surface; the line is skipped",
                k + 1
            )));
            return;
        };
        let normal = surface_normal(&hit);
        let is_end = !closed && (k == 0 || k + 1 == points.len());
        // An open line's end near a boundary or another seam goes exactly onto it.
        let onto = if is_end {
            let neighbour = if k == 0 {
                points.get(1)
            } else {
                points.get(k.wrapping_sub(1))
            };
            let limit = neighbour.map_or(reach, |q| {
                reach.min(0.5 * hit.point.distance(DVec3::from_array(*q)))
            });
            nearest_cut_or_boundary(cm, hit.point).filter(|(_, _, d)| *d <= limit)
        } else {
            None
        };
        let v = match onto {
            Some((t, bary, _)) => cm.insert_point(t, bary),
            None => match cm.locate(hit.triangle, hit.point) {
                Some((t, bary)) => cm.insert_point(t, bary),
                None => return,
            },
        };
        verts.push((v, normal));
    }
    let count = verts.len();
    if count < 2 || (closed && count < 3) {
        warnings.push(Warning::new(format!("{label}: too few points; skipped")));
        return;
    }
    let pairs = if closed { count } else { count - 1 };
    let mut cut_any = false;
    for i in 0..pairs {
        let (va, na) = verts[i];
        let (vb, nb) = verts[(i + 1) % count];
        if va == vb {
            continue;
        }
        let (a, b) = (cm.positions[va as usize], cm.positions[vb as usize]);
        let mut reached = false;
        for n in [na + nb, na, nb] {
            let m = (b - a).cross(n);
            if m.length() <= 1e-9 * (b - a).length() {
                continue;
            }
            let outcome = cm.cut_plane(m.normalize(), a, &Selection::Path { from: va, to: vb });
            if outcome.reached {
                reached = true;
                cut_any |= outcome.edges > 0;
                break;
            }
        }
        if !reached {
            warnings.push(Warning::new(format!(
                "{label}: could not join point {} to point {} along the surface; add a point between them",
                i + 1,
                (i + 1) % count + 1
            )));
        }
    }
    if !cut_any {
        warnings.push(Warning::new(format!("{label} cuts nothing")));
        return;
    }
    if !closed {
        let triangles: Vec<[u32; 3]> = cm.in_order().into_iter().map(|t| cm.corners(t)).collect();
        let edges = EdgeMap::new(&triangles);
        for (k, &(v, _)) in [verts[0], verts[count - 1]].iter().enumerate() {
            if !ends_on_cut_or_boundary(cm, &triangles, &edges, v) {
                warnings.push(Warning::new(format!(
                    "{label}: its {} point is not on a boundary or another seam, so the line ends inside a patch (a slit)",
                    if k == 0 { "first" } else { "last" }
                )));
            }
        }
    }
}

/// The nearest point to `p` on a cut or boundary edge of `cm`: (a triangle with that edge,
/// barycentrics there, distance).
fn nearest_cut_or_boundary(cm: &CutMesh, p: DVec3) -> Option<(u32, [f64; 3], f64)> {
    let order = cm.in_order();
    let triangles: Vec<[u32; 3]> = order.iter().map(|&t| cm.corners(t)).collect();
    let edges = EdgeMap::new(&triangles);
    let mut best: Option<(u32, [f64; 3], f64)> = None;
    for (&t, tri) in order.iter().zip(&triangles) {
        for i in 0..3 {
            let (u, v) = (tri[i], tri[(i + 1) % 3]);
            if !(cm.cut.contains(&key(u, v)) || edges.faces(u, v).len() == 1) {
                continue;
            }
            let (pu, pv) = (cm.positions[u as usize], cm.positions[v as usize]);
            let s = crate::geom::segment_param(p, pu, pv);
            let d = pu.lerp(pv, s).distance(p);
            if best.is_none_or(|b| d < b.2) {
                let mut bary = [0.0; 3];
                bary[i] = 1.0 - s;
                bary[(i + 1) % 3] = s;
                best = Some((t, bary, d));
            }
        }
    }
    best
}

fn ends_on_cut_or_boundary(cm: &CutMesh, triangles: &[[u32; 3]], edges: &EdgeMap, v: u32) -> bool {
    let mut others: Vec<u32> = Vec::new();
    for tri in triangles {
        if let Some(i) = tri.iter().position(|&x| x == v) {
            others.push(tri[(i + 1) % 3]);
            others.push(tri[(i + 2) % 3]);
        }
    }
    others.sort_unstable();
    others.dedup();
    let cuts = others
        .iter()
        .filter(|&&w| cm.cut.contains(&key(v, w)))
        .count();
    others.iter().any(|&w| edges.faces(v, w).len() != 2) || cuts >= 2
}
