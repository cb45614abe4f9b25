//! Cutting a closed model that came without a seam file: its limbs (legs, ears, horns, a tail)
//! are found from the distance along the surface from a central pole and each is cut off with
//! a plane at its root, as a seam file would. Entry point: [`auto_seams`].
//!
//! How: from a vertex central to the surface (the one nearest, along the surface, to all of
//! its three most distant tips), the distance along the surface grows from every limb's root
//! to its tip. Sweeping the vertices from the farthest down, every local maximum starts a
//! region and regions merge where they meet (the merge tree of the distance); a region that
//! merges into a larger one having reached a few rows beyond the merge is a limb. Its root is
//! then found from its own tip: the rings at a growing distance from the tip keep about the
//! limb's girth along the limb and widen suddenly where it joins the body; the cut is the
//! plane best fitting the ring just before that widening.

use glam::{DMat3, DVec3};

use crate::mesh::Mesh;
use crate::seams::{NamedPatch, Seam, SeamFile};

/// The name of the main piece of an automatic cut.
pub const AUTO_BODY: &str = "body";
/// A limb is at least this many rows long (from its root to its tip).
const MIN_LIMB_ROWS: f64 = 1.5;
/// A limb covers at least this many stitches.
const MIN_LIMB_STITCHES: f64 = 8.0;
/// How many sources the mean distance along the surface is estimated from.
const AGD_SOURCES: usize = 24;
/// Rings at a distance from a limb's tip are this many rows wide.
const RING_ROWS: f64 = 0.5;
/// Along a limb the rings grow by less than this (girth per unit of distance; a cone of
/// half-angle θ grows by 2π sin θ, a plane by 2π) ...
const TUBE_SLOPE: f64 = 0.25 * std::f64::consts::TAU;
/// ... and at its root, where they spill onto the body, by more than this.
const ROOT_SLOPE: f64 = 0.4 * std::f64::consts::TAU;
/// The cut round a limb's root is a line through points this many stitch widths apart ...
const RING_POINT_WIDTHS: f64 = 1.0;
/// ... and at least this many.
const MIN_RING_POINTS: usize = 8;

/// One limb cut off automatically.
#[derive(Clone, Debug, PartialEq)]
pub struct Limb {
    /// What the crocheter calls it (`leg`, `ear`, `tail`, …, with `left`/`right`, `front`/`back`
    /// when there are several).
    pub name: String,
    /// Its tip, in mesh units.
    pub tip: DVec3,
    /// Its root: the centre of the ring it is cut along and the ring's normal (toward the tip).
    pub point: DVec3,
    pub normal: DVec3,
    /// The cut: points on the surface round the limb's root, in order (a closed line).
    pub ring: Vec<DVec3>,
    /// Its length from root to tip, and its surface area, in mesh units.
    pub length: f64,
    pub area: f64,
}

/// What [`auto_seams`] found: the seam file it makes and the limbs it cut.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoCut {
    /// One plane per limb, and the patches named (the main piece `body`).
    pub seams: SeamFile,
    pub limbs: Vec<Limb>,
}

/// Finds the limbs of the mesh's largest connected part, if it is closed (or nearly: a few
/// small holes) and has no handle, and makes a seam file cutting each off at its root.
///
/// * `mesh`: a cleaned mesh, in millimetres (as in the pipeline); `h`, `w`: the row height and
///   stitch width, which decide what is big enough to be a limb.
///
/// Returns `None` when the part is open, has a handle, or has no limb (a ball).
pub fn auto_seams(mesh: &Mesh, h: f64, w: f64) -> Option<AutoCut> {
    if !(h.is_finite() && h > 0.0 && w.is_finite() && w > 0.0) {
        return None;
    }
    let graph = Graph::new(mesh)?;
    let (d, centre) = graph.mean_distances(AGD_SOURCES);
    let deaths = graph.merge_tree(&d);
    let mut candidates = Vec::new();
    for death in deaths {
        if death.persistence < 0.5 * h {
            continue;
        }
        candidates.extend(graph.root_cut(death.tip, death.persistence, h));
    }
    // The largest limbs first; a tip inside a limb already cut is the same limb (or part of
    // it); a ring that comes within a stitch of another's is moved toward its tip until it
    // clears (two cuts that cross would cut a sliver between them).
    candidates.sort_by(|a, b| b.limb.area.total_cmp(&a.limb.area));
    let mut kept: Vec<Candidate> = Vec::new();
    for mut c in candidates {
        if kept
            .iter()
            .any(|k| k.tip_distance[c.tip as usize] < k.level)
        {
            continue;
        }
        let clear = c
            .rings
            .iter()
            .position(|(_, ring)| kept.iter().all(|k| rings_apart(ring, &k.rings[0].1, w)));
        let Some(i) = clear else { continue };
        c.rings.drain(..i);
        c.level = c.rings[0].0;
        let ring = &c.rings[0].1;
        let Some((point, normal)) = plane_fit(ring) else {
            continue;
        };
        let tip_pos = graph.positions[c.tip as usize];
        c.limb.point = point;
        c.limb.normal = if normal.dot(tip_pos - point) < 0.0 {
            -normal
        } else {
            normal
        };
        let count =
            ((loop_length(ring) / (RING_POINT_WIDTHS * w)).round() as usize).max(MIN_RING_POINTS);
        c.limb.ring = resample(ring, count);
        c.limb.length = c.level;
        c.limb.area = c
            .tip_distance
            .iter()
            .zip(&graph.area)
            .filter(|(x, _)| **x < c.level)
            .map(|(_, a)| a)
            .sum();
        if c.limb.area >= MIN_LIMB_STITCHES * w * h {
            kept.push(c);
        }
    }
    // The body's point: the most central vertex on no limb.
    let body = (0..graph.positions.len())
        .filter(|&v| {
            d[v].is_finite() && kept.iter().all(|c| c.tip_distance[v] >= c.level + 2.0 * h)
        })
        .min_by(|&a, &b| d[a].total_cmp(&d[b]).then(a.cmp(&b)))
        .unwrap_or(centre as usize);
    let mut limbs: Vec<Limb> = kept.into_iter().map(|c| c.limb).collect();
    if limbs.is_empty() {
        return None;
    }
    let names = name_limbs(&limbs, &graph);
    for (limb, name) in limbs.iter_mut().zip(names) {
        limb.name = name;
    }
    // In the order a crocheter makes them: legs, arms, ears, horns, tail, the rest.
    let rank = |name: &str| {
        ["leg", "arm", "ear", "horn", "tail"]
            .iter()
            .position(|w| name.split(' ').any(|x| x == *w))
            .unwrap_or(5)
    };
    limbs.sort_by(|a, b| rank(&a.name).cmp(&rank(&b.name)).then(a.name.cmp(&b.name)));
    let mut seams = SeamFile::default();
    for limb in &limbs {
        seams.seams.push(Seam::Line {
            name: Some(limb.name.clone()),
            points: limb.ring.iter().map(|p| p.to_array()).collect(),
            closed: true,
        });
        seams.patches.push(NamedPatch {
            name: limb.name.clone(),
            inside: limb.tip.to_array(),
            colour: None,
            start: None,
            closed: false,
        });
    }
    seams.patches.insert(
        0,
        NamedPatch {
            name: AUTO_BODY.to_string(),
            inside: graph.positions[body].to_array(),
            colour: None,
            start: None,
            closed: true,
        },
    );
    Some(AutoCut { seams, limbs })
}

/// What a crocheter calls each limb, from where it is and where it points, y being up: a limb
/// pointing down is a leg; one on top of the model (its highest quarter) an ear, the smaller
/// pair a horn when there are more than two; one at the back pointing back a tail; anything
/// else an arm. The model faces away from its middle toward its ears (+z when they are
/// central), and its own left is up × forward; several of a kind are told apart by side (and
/// four legs front and back), else numbered.
fn name_limbs(limbs: &[Limb], graph: &Graph) -> Vec<String> {
    let total: f64 = graph.area.iter().sum::<f64>().max(1e-300);
    let centre = graph
        .positions
        .iter()
        .zip(&graph.area)
        .map(|(p, a)| *p * *a)
        .sum::<DVec3>()
        / total;
    let (lo, hi) = graph.positions.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let size = (hi - lo).max_element().max(1e-300);
    let top = lo.y + 0.75 * (hi.y - lo.y);
    #[derive(Clone, Copy, PartialEq)]
    enum Kind {
        Leg,
        Ear,
        Tail,
        Arm,
    }
    let mut kind: Vec<Kind> = limbs
        .iter()
        .map(|l| {
            if l.normal.y < -0.6 {
                Kind::Leg
            } else if l.point.y > top {
                Kind::Ear
            } else {
                Kind::Arm
            }
        })
        .collect();
    let horizontal = |v: DVec3| DVec3::new(v.x, 0.0, v.z);
    let ears: Vec<usize> = (0..limbs.len()).filter(|&k| kind[k] == Kind::Ear).collect();
    let towards_ears = horizontal(
        ears.iter().map(|&k| limbs[k].point).sum::<DVec3>() / ears.len().max(1) as f64 - centre,
    );
    let forward = if !ears.is_empty() && towards_ears.length() > 0.1 * size {
        towards_ears.normalize()
    } else {
        DVec3::Z
    };
    let left = DVec3::Y.cross(forward);
    for k in 0..limbs.len() {
        let l = &limbs[k];
        if kind[k] == Kind::Arm
            && (l.point - centre).dot(forward) < -0.15 * size
            && l.normal.dot(forward) < -0.5
        {
            kind[k] = Kind::Tail;
        }
    }
    let mut names = vec![String::new(); limbs.len()];
    let side = |k: usize| (limbs[k].point - centre).dot(left);
    let name_group = |members: Vec<usize>, word: &str, names: &mut Vec<String>| match members.len()
    {
        0 => {}
        1 => names[members[0]] = word.to_string(),
        2 if side(members[0]).signum() != side(members[1]).signum() => {
            for &k in &members {
                let s = if side(k) > 0.0 { "left" } else { "right" };
                names[k] = format!("{s} {word}");
            }
        }
        _ => {
            for (i, &k) in members.iter().enumerate() {
                names[k] = format!("{word} {}", i + 1);
            }
        }
    };
    let of = |want: Kind| -> Vec<usize> { (0..limbs.len()).filter(|&k| kind[k] == want).collect() };
    // Legs: four are two front and two back.
    let mut legs = of(Kind::Leg);
    if legs.len() == 4 {
        legs.sort_by(|&a, &b| {
            (limbs[b].point.dot(forward)).total_cmp(&limbs[a].point.dot(forward))
        });
        name_group(legs[..2].to_vec(), "front leg", &mut names);
        name_group(legs[2..].to_vec(), "back leg", &mut names);
        for k in legs {
            if let Some(rest) = names[k]
                .strip_suffix("front leg")
                .or(names[k].strip_suffix("back leg"))
            {
                // "left front leg" reads "front left leg".
                let (s, w) = (
                    rest.trim(),
                    if names[k].ends_with("front leg") {
                        "front"
                    } else {
                        "back"
                    },
                );
                names[k] = if s.is_empty() {
                    format!("{w} leg")
                } else {
                    format!("{w} {s} leg")
                };
            }
        }
    } else {
        name_group(legs, "leg", &mut names);
    }
    // Ears: by size, the largest pair ears, the next pair horns.
    let mut ears = of(Kind::Ear);
    ears.sort_by(|&a, &b| limbs[b].area.total_cmp(&limbs[a].area));
    if ears.len() >= 4 {
        let rest = ears.split_off(2);
        name_group(rest, "horn", &mut names);
    }
    name_group(ears, "ear", &mut names);
    name_group(of(Kind::Tail), "tail", &mut names);
    name_group(of(Kind::Arm), "arm", &mut names);
    names
}

/// Cuts `mesh` (no seam file) automatically: [`auto_seams`], then [`super::segment`] along
/// them. A limb whose cut did not come out clean (a line that could not be followed, a piece
/// that is not a disk, a sliver) is left on the body and the mesh is cut again without it.
/// `None` when there is no limb to cut (or none cut clean).
pub fn cut_automatically(mesh: &Mesh, h: f64, w: f64) -> Option<(super::Patches, AutoCut)> {
    let mut auto = auto_seams(mesh, h, w)?;
    let parts = {
        let mut uf = super::cut::UnionFind::new(mesh.positions.len());
        for t in &mesh.triangles {
            uf.union(t[0], t[1]);
            uf.union(t[1], t[2]);
        }
        let mut roots: Vec<u32> = mesh.triangles.iter().map(|t| uf.find(t[0])).collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len()
    };
    let mut tries: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for _ in 0..6 {
        let patches = super::segment(mesh, Some(&auto.seams)).ok()?;
        let bad: Vec<String> = auto
            .limbs
            .iter()
            .filter(|l| {
                let label = format!("\"{}\"", l.name);
                patches
                    .warnings
                    .iter()
                    .any(|w| w.message.contains(&label) || w.patch.as_deref() == Some(&l.name))
                    || !patches
                        .patches
                        .iter()
                        .any(|p| p.name == l.name && p.topology == super::Topology::Disk)
            })
            .map(|l| l.name.clone())
            .collect();
        let clean = patches.patches.len() == auto.limbs.len() + parts;
        if bad.is_empty() && clean {
            return Some((patches, auto));
        }
        if bad.is_empty() {
            // A sliver between cuts: give up the smallest limb.
            if let Some(l) = auto.limbs.iter().min_by(|a, b| a.area.total_cmp(&b.area)) {
                let name = l.name.clone();
                auto.drop(&name);
            }
        }
        for name in bad {
            // A line that could not be followed: once more with a point between every two,
            // then without it.
            let Some(limb) = auto.limbs.iter_mut().find(|l| l.name == name) else {
                continue;
            };
            if tries.insert(name.clone(), limb.ring.len()).is_none() {
                limb.ring = densify(&limb.ring);
                let points: Vec<[f64; 3]> = limb.ring.iter().map(|p| p.to_array()).collect();
                for seam in &mut auto.seams.seams {
                    if let Seam::Line {
                        name: Some(n),
                        points: p,
                        ..
                    } = seam
                        && *n == name
                    {
                        *p = points.clone();
                    }
                }
            } else {
                auto.drop(&name);
            }
        }
        if auto.limbs.is_empty() {
            return None;
        }
    }
    None
}

/// Where to cut across a handle of a patch that has one (a torus, a mug's handle) so that it
/// can be worked: a plane `(point, normal, radius)` in the patch's units, fitted to a ring of
/// the surface round the handle. From a vertex, the rings at a growing distance along the
/// surface are one loop, then split in two where they run round the handle both ways (each
/// of the two a ring round it), and meet again beyond it; the ring chosen is the shorter of
/// the two halfway through that stretch. `None` when no ring splits (no handle found).
pub fn handle_cut(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    h: f64,
) -> Option<(DVec3, DVec3, f64)> {
    if positions.is_empty() || triangles.is_empty() || !(h.is_finite() && h > 0.0) {
        return None;
    }
    let mut unique: Vec<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| (0..3).map(move |i| (t[i].min(t[(i + 1) % 3]), t[i].max(t[(i + 1) % 3]))))
        .collect();
    unique.sort_unstable();
    unique.dedup();
    let graph = Graph::from_parts(positions.to_vec(), triangles.to_vec(), &unique);
    let d = graph.distances(&[0], f64::INFINITY);
    let far = (0..d.len())
        .filter(|&v| d[v].is_finite())
        .max_by(|&a, &b| d[a].total_cmp(&d[b]))? as u32;
    let d = graph.distances(&[far], f64::INFINITY);
    let top = d
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    let band = RING_ROWS * h;
    let split: Vec<(f64, Vec<Vec<DVec3>>)> = (1..)
        .map(|k| k as f64 * band)
        .take_while(|&r| r < top)
        .map(|r| (r, level_loops(&graph.positions, &graph.triangles, &d, r)))
        .filter(|(_, loops)| loops.len() == 2)
        .collect();
    let (_, loops) = split.get(split.len() / 2)?;
    let ring = loops
        .iter()
        .min_by(|a, b| loop_length(a).total_cmp(&loop_length(b)))?;
    let (point, normal) = plane_fit(ring)?;
    let radius = 1.3 * ring.iter().map(|p| p.distance(point)).fold(0.0, f64::max);
    Some((point, normal, radius))
}

impl AutoCut {
    /// Leaves the limb `name` on the body: no cut, no piece.
    fn drop(&mut self, name: &str) {
        self.limbs.retain(|l| l.name != name);
        self.seams.seams.retain(|s| s.name() != Some(name));
        self.seams.patches.retain(|p| p.name != name);
    }
}

/// A closed polyline with a point added halfway along every side.
fn densify(points: &[DVec3]) -> Vec<DVec3> {
    let n = points.len();
    (0..n)
        .flat_map(|i| [points[i], points[i].lerp(points[(i + 1) % n], 0.5)])
        .collect()
}

/// A region of the merge tree that merged into a larger one.
struct Death {
    tip: u32,
    persistence: f64,
}

/// The vertices of the mesh's largest connected part, with edge adjacency and vertex areas.
struct Graph {
    positions: Vec<DVec3>,
    start: Vec<u32>,
    nbr: Vec<u32>,
    area: Vec<f64>,
    triangles: Vec<[u32; 3]>,
}

impl Graph {
    /// The largest connected part of `mesh` (by area), or `None` when it is not closed (beyond
    /// a few small holes) or has a handle.
    fn new(mesh: &Mesh) -> Option<Graph> {
        let nv = mesh.positions.len();
        if nv == 0 || mesh.triangles.is_empty() {
            return None;
        }
        let mut uf = super::cut::UnionFind::new(nv);
        for t in &mesh.triangles {
            uf.union(t[0], t[1]);
            uf.union(t[1], t[2]);
        }
        let mut part_area = vec![0.0; nv];
        for (t, tri) in mesh.triangles.iter().enumerate() {
            part_area[uf.find(tri[0]) as usize] += tri_area(mesh.corners(t));
        }
        let root = (0..nv).max_by(|&a, &b| part_area[a].total_cmp(&part_area[b]))? as u32;
        let mut index = vec![u32::MAX; nv];
        let mut positions = Vec::new();
        for v in 0..nv as u32 {
            if uf.find(v) == root {
                index[v as usize] = positions.len() as u32;
                positions.push(mesh.positions[v as usize]);
            }
        }
        let triangles: Vec<[u32; 3]> = mesh
            .triangles
            .iter()
            .filter(|t| index[t[0] as usize] != u32::MAX)
            .map(|t| t.map(|v| index[v as usize]))
            .collect();
        // Edges, each with how many triangles it borders.
        let mut edges: Vec<(u32, u32)> = triangles
            .iter()
            .flat_map(|t| (0..3).map(move |i| (t[i].min(t[(i + 1) % 3]), t[i].max(t[(i + 1) % 3]))))
            .collect();
        edges.sort_unstable();
        let mut unique: Vec<(u32, u32)> = Vec::with_capacity(edges.len() / 2);
        let mut border_length = 0.0;
        let mut border_vertices: Vec<u32> = Vec::new();
        let mut i = 0;
        while i < edges.len() {
            let mut j = i;
            while j < edges.len() && edges[j] == edges[i] {
                j += 1;
            }
            let (a, b) = edges[i];
            if j - i == 1 {
                border_length += positions[a as usize].distance(positions[b as usize]);
                border_vertices.extend([a, b]);
            }
            unique.push(edges[i]);
            i = j;
        }
        let area_total: f64 = triangles
            .iter()
            .map(|t| tri_area(t.map(|v| positions[v as usize])))
            .sum();
        // Small holes are allowed (the Bunny's base, 327 mm at 150 mm, is 0.4 of it): all of
        // them together shorter than half the round of a disk of the part's area (an open
        // hemisphere's rim is 0.71 of it).
        if border_length > 0.5 * 2.0 * (std::f64::consts::PI * area_total).sqrt() {
            return None;
        }
        // No handle: V − E + F + holes = 2 (a border vertex on one loop each, counted by the
        // border's own union-find).
        border_vertices.sort_unstable();
        border_vertices.dedup();
        let holes = {
            let mut uf = super::cut::UnionFind::new(positions.len());
            let mut k = 0;
            while k < edges.len() {
                let mut j = k;
                while j < edges.len() && edges[j] == edges[k] {
                    j += 1;
                }
                if j - k == 1 {
                    uf.union(edges[k].0, edges[k].1);
                }
                k = j;
            }
            let mut roots: Vec<u32> = border_vertices.iter().map(|&v| uf.find(v)).collect();
            roots.sort_unstable();
            roots.dedup();
            roots.len() as i64
        };
        let euler = positions.len() as i64 - unique.len() as i64 + triangles.len() as i64;
        if euler + holes != 2 {
            return None;
        }
        Some(Graph::from_parts(positions, triangles, &unique))
    }

    /// The graph of `triangles` over `positions`, `unique` its undirected edges (each once).
    fn from_parts(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>, unique: &[(u32, u32)]) -> Graph {
        let n = positions.len();
        let mut start = vec![0u32; n + 1];
        for &(a, b) in unique {
            start[a as usize + 1] += 1;
            start[b as usize + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut nbr = vec![0u32; 2 * unique.len()];
        for &(a, b) in unique {
            nbr[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
            nbr[fill[b as usize] as usize] = a;
            fill[b as usize] += 1;
        }
        let mut area = vec![0.0; n];
        for t in &triangles {
            let a = tri_area(t.map(|v| positions[v as usize])) / 3.0;
            for &v in t {
                area[v as usize] += a;
            }
        }
        Graph {
            positions,
            start,
            nbr,
            area,
            triangles,
        }
    }

    fn neighbours(&self, v: u32) -> &[u32] {
        &self.nbr[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }

    /// Distances along the edges from the nearest of `from` (Dijkstra), up to `limit` (beyond
    /// it, and where unreachable, infinite).
    fn distances(&self, from: &[u32], limit: f64) -> Vec<f64> {
        crate::geom::edge_distances(&self.positions, from, limit, |v| self.neighbours(v))
    }

    /// The mean distance along the surface from every vertex to the rest of the surface,
    /// estimated from `k` sources spread by farthest-point steps, each weighted by the area
    /// nearest it; and the vertex where it is least (the surface's centre).
    fn mean_distances(&self, k: usize) -> (Vec<f64>, u32) {
        let n = self.positions.len();
        let mut nearest = vec![f64::INFINITY; n];
        let mut owner = vec![0usize; n];
        let mut fields: Vec<Vec<f64>> = Vec::with_capacity(k);
        let mut source = 0u32;
        for i in 0..k {
            let d = self.distances(&[source], f64::INFINITY);
            for v in 0..n {
                if d[v] < nearest[v] {
                    nearest[v] = d[v];
                    owner[v] = i;
                }
            }
            fields.push(d);
            source = (0..n)
                .filter(|&v| nearest[v].is_finite())
                .max_by(|&a, &b| nearest[a].total_cmp(&nearest[b]).then(b.cmp(&a)))
                .unwrap_or(0) as u32;
        }
        let mut weight = vec![0.0; fields.len()];
        for v in 0..n {
            weight[owner[v]] += self.area[v];
        }
        let total: f64 = weight.iter().sum::<f64>().max(1e-300);
        let mut mean = vec![0.0; n];
        for (f, w) in fields.iter().zip(&weight) {
            for v in 0..n {
                mean[v] += f[v] * w / total;
            }
        }
        let centre = (0..n)
            .filter(|&v| mean[v].is_finite())
            .min_by(|&a, &b| mean[a].total_cmp(&mean[b]).then(a.cmp(&b)))
            .unwrap_or(0) as u32;
        (mean, centre)
    }

    /// The merge tree of `d`, swept from the largest value down: every region that merged into
    /// a larger one (by area), with its tip, where it merged and how far its tip rose above
    /// that.
    fn merge_tree(&self, d: &[f64]) -> Vec<Death> {
        let n = self.positions.len();
        let mut order: Vec<u32> = (0..n as u32)
            .filter(|&v| d[v as usize].is_finite())
            .collect();
        order.sort_by(|&a, &b| d[b as usize].total_cmp(&d[a as usize]).then(a.cmp(&b)));
        let mut parent: Vec<u32> = (0..n as u32).collect();
        let find = |parent: &mut Vec<u32>, mut x: u32| {
            while parent[x as usize] != x {
                let g = parent[parent[x as usize] as usize];
                parent[x as usize] = g;
                x = g;
            }
            x
        };
        let mut seen = vec![false; n];
        let mut tip = vec![u32::MAX; n];
        let mut area = vec![0.0; n];
        let mut deaths = Vec::new();
        for &v in &order {
            seen[v as usize] = true;
            tip[v as usize] = v;
            area[v as usize] = self.area[v as usize];
            for &u in self.neighbours(v) {
                if !seen[u as usize] {
                    continue;
                }
                let (ru, rv) = (find(&mut parent, u), find(&mut parent, v));
                if ru == rv {
                    continue;
                }
                // The smaller region (by area) dies here, unless it is only this vertex.
                let (big, small) = if area[ru as usize] >= area[rv as usize] {
                    (ru, rv)
                } else {
                    (rv, ru)
                };
                if small != v || tip[small as usize] != v {
                    deaths.push(Death {
                        tip: tip[small as usize],
                        persistence: d[tip[small as usize] as usize] - d[v as usize],
                    });
                }
                parent[small as usize] = big;
                area[big as usize] += area[small as usize];
            }
        }
        // The region left at the end holds the highest tip of all: it dies into the centre.
        if let Some(&last) = order.last() {
            let root = find(&mut parent, last);
            deaths.push(Death {
                tip: tip[root as usize],
                persistence: d[tip[root as usize] as usize] - d[last as usize],
            });
        }
        deaths
    }

    /// The plane cutting a limb off at its root, from the rings at a growing distance from its
    /// `tip` (`length`: how far the tip rose above the limb's merge). `None` when the rings do
    /// not narrow to a limb's girth and widen again (a bump, a blob).
    fn root_cut(&self, tip: u32, length: f64, h: f64) -> Option<Candidate> {
        let band = RING_ROWS * h;
        let reach = 2.0 * length + 6.0 * h;
        let t = self.distances(&[tip], reach);
        let near: Vec<[u32; 3]> = self
            .triangles
            .iter()
            .copied()
            .filter(|tri| tri.iter().all(|&v| t[v as usize].is_finite()))
            .collect();
        // Levels up to a band short of the reach, so that every ring is complete.
        let levels: Vec<f64> = (1..)
            .map(|k| k as f64 * band)
            .take_while(|&r| r < reach - band)
            .collect();
        let rings: Vec<Vec<Vec<DVec3>>> = levels
            .iter()
            .map(|&r| level_loops(&self.positions, &near, &t, r))
            .collect();
        let girth: Vec<f64> = rings
            .iter()
            .map(|loops| loops.iter().map(|l| loop_length(l)).sum())
            .collect();
        let slope = |k: usize| (girth[k + 1] - girth[k]) / band;
        let tube = (0..girth.len().saturating_sub(1)).find(|&k| slope(k) < TUBE_SLOPE)?;
        let knee = (tube..girth.len() - 1).find(|&k| slope(k) > ROOT_SLOPE)?;
        // The last ring of the limb proper: the ring before the last tube-like step before the
        // knee, where the surface still runs along the limb.
        let root = (tube..knee)
            .rev()
            .find(|&k| slope(k) < TUBE_SLOPE)
            .map_or(knee, |k| k + 1);
        // Rings that may be cut along, from the root toward the tip: one loop round the limb
        // (not the rings of two limbs, or a ring with a hole), at least a limb's length away.
        let rings: Vec<(f64, Vec<DVec3>)> = (tube..=root)
            .rev()
            .take_while(|&k| levels[k] >= MIN_LIMB_ROWS * h)
            .filter(|&k| rings[k].len() == 1)
            .map(|k| (levels[k], rings[k][0].clone()))
            .collect();
        let level = rings.first()?.0;
        Some(Candidate {
            limb: Limb {
                name: String::new(),
                tip: self.positions[tip as usize],
                point: DVec3::ZERO,
                normal: DVec3::ZERO,
                ring: Vec::new(),
                length: level,
                area: 0.0,
            },
            tip,
            tip_distance: t,
            level,
            rings,
        })
    }
}

/// A limb found, before the cuts are settled.
struct Candidate {
    limb: Limb,
    tip: u32,
    /// Distances from its tip (within a few limb lengths).
    tip_distance: Vec<f64>,
    /// The level it is cut at: `rings[0]`'s.
    level: f64,
    /// The rings it may be cut along, from its root toward its tip.
    rings: Vec<(f64, Vec<DVec3>)>,
}

/// Whether no point of `a` comes within `gap` of a point of `b`.
fn rings_apart(a: &[DVec3], b: &[DVec3], gap: f64) -> bool {
    let g2 = gap * gap;
    a.iter()
        .all(|p| b.iter().all(|q| p.distance_squared(*q) >= g2))
}

/// The iso-line `f = level` through `triangles` (linear along edges), as closed loops of
/// points, longest first (pieces that do not close are left out).
fn level_loops(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    f: &[f64],
    level: f64,
) -> Vec<Vec<DVec3>> {
    use super::cut::{FastMap, FastSet};
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    // Every crossed edge's point, and the (at most two) crossed edges it is joined to. The
    // maps are only looked up (their keys are sorted before walking), so a fast hash will do.
    let mut point: FastMap<(u32, u32), DVec3> = FastMap::default();
    let mut links: FastMap<(u32, u32), Vec<(u32, u32)>> = FastMap::default();
    for t in triangles {
        // A triangle's crossed sides, in order (no allocation per triangle).
        let mut ends = [(0u32, 0u32); 3];
        let mut count = 0;
        for i in 0..3 {
            let (lo, hi) = key(t[i], t[(i + 1) % 3]);
            let (flo, fhi) = (f[lo as usize], f[hi as usize]);
            if (flo < level) != (fhi < level) {
                let s = (level - flo) / (fhi - flo);
                point
                    .entry((lo, hi))
                    .or_insert_with(|| positions[lo as usize].lerp(positions[hi as usize], s));
                ends[count] = (lo, hi);
                count += 1;
            }
        }
        if let [a, b] = ends[..count] {
            links.entry(a).or_default().push(b);
            links.entry(b).or_default().push(a);
        }
    }
    let mut keys: Vec<(u32, u32)> = links.keys().copied().collect();
    keys.sort_unstable();
    let mut seen: FastSet<(u32, u32)> = FastSet::default();
    let mut loops = Vec::new();
    for start in keys {
        if seen.contains(&start) {
            continue;
        }
        let mut walk = vec![start];
        seen.insert(start);
        let mut cur = start;
        let closed;
        loop {
            let next = links[&cur].iter().copied().find(|n| !seen.contains(n));
            match next {
                Some(n) => {
                    seen.insert(n);
                    walk.push(n);
                    cur = n;
                }
                None => {
                    closed = walk.len() >= 3 && links[&cur].contains(&start);
                    break;
                }
            }
        }
        if closed {
            loops.push(walk.iter().map(|k| point[k]).collect::<Vec<DVec3>>());
        }
    }
    loops.sort_by(|a, b| loop_length(b).total_cmp(&loop_length(a)));
    loops
}

/// The length of a closed polyline.
fn loop_length(points: &[DVec3]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| points[i].distance(points[(i + 1) % n]))
        .sum()
}

/// `count` points evenly spaced along a closed polyline.
fn resample(points: &[DVec3], count: usize) -> Vec<DVec3> {
    let n = points.len();
    let total = loop_length(points);
    if n == 0 || total.is_nan() || total <= 0.0 {
        return points.to_vec();
    }
    let step = total / count as f64;
    let mut out = Vec::with_capacity(count);
    let (mut i, mut along) = (0usize, 0.0);
    for k in 0..count {
        let want = k as f64 * step;
        loop {
            let seg = points[i].distance(points[(i + 1) % n]);
            if along + seg >= want || i + 1 == n {
                let t = if seg > 0.0 {
                    ((want - along) / seg).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                out.push(points[i].lerp(points[(i + 1) % n], t));
                break;
            }
            along += seg;
            i += 1;
        }
    }
    out
}

/// The plane through `points` (least squares): their mean and the normal (unit).
fn plane_fit(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    if points.len() < 3 {
        return None;
    }
    let mean = points.iter().sum::<DVec3>() / points.len() as f64;
    let mut cov = DMat3::ZERO;
    for p in points {
        let d = *p - mean;
        cov += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    let power = |m: DMat3, start: DVec3| crate::geom::dominant_eigen(m, start, 100);
    let (e1, l1) = power(cov, DVec3::new(0.31, 0.57, 0.73));
    let deflated = cov - DMat3::from_cols(e1 * e1.x, e1 * e1.y, e1 * e1.z) * l1;
    let (e2, _) = power(deflated, e1.any_orthonormal_vector());
    let normal = e1.cross(e2).normalize_or_zero();
    (normal != DVec3::ZERO && mean.is_finite()).then_some((mean, normal))
}

fn tri_area(c: [DVec3; 3]) -> f64 {
    0.5 * (c[1] - c[0]).cross(c[2] - c[0]).length()
}
