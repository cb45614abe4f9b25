//! [`paint_patches`]: every stitch gets a yarn, in steps — the solid yarns the seam file asks
//! for, sampling the surface under each stitch, a palette by k-means, assigning and cleaning
//! (specks, blends), ordering the palette by use, naming the yarns.

use std::collections::BTreeMap;

use glam::DVec3;

use super::names::{DEFAULT_YARN, nearest_names};
use super::palette::{Lab3, d2, drop_blends, kmeans, lab_of, nearest, rgb_of};
use super::sample::Sampler;
use super::specks::{MIN_SPECK, Neighbours, StitchLinks, merge_specks};
use crate::Warning;
use crate::mesh::Mesh;
use crate::pattern::PatchPattern;
use crate::project::Yarn;

/// What the colour stage returns: the palette the stitches' `colour` indexes, and its warnings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Painted {
    pub palette: Vec<Yarn>,
    pub warnings: Vec<Warning>,
}

/// Gives every stitch of `patterns` a yarn and returns the palette its `colour` indexes.
///
/// * `mesh`: the model, in the same units as the stitches' `pos` (millimetres in the pipeline).
/// * `solid`: patch name → yarn colour from the seam file; those patches are worked in that one
///   yarn whatever the paint says.
/// * `max_colours`: the most yarns of the palette (solid colours count; when there are
///   more solid colours than that, all are kept and a warning says so).
///
/// The palette is ordered by stitches, most first, so yarn 0 is the main colour. A model
/// without paint gets one cream yarn. Deterministic: the same input gives the same palette.
/// Each stitch takes the colour of the nearest point of the whole mesh; [`paint_patches`]
/// restricts that to each patch's own faces.
pub fn paint(
    mesh: &Mesh,
    patterns: &mut [PatchPattern],
    solid: &[(String, [u8; 3])],
    max_colours: usize,
) -> Painted {
    paint_patches(mesh, patterns, &[], solid, max_colours)
}

/// [`paint`], with `faces[i]` the mesh faces pattern `i` was made on (a patch's
/// `source_face`s): its stitches take the colour of the nearest point on those faces only.
/// A missing or empty entry means the whole mesh.
pub fn paint_patches(
    mesh: &Mesh,
    patterns: &mut [PatchPattern],
    faces: &[Vec<u32>],
    solid: &[(String, [u8; 3])],
    max_colours: usize,
) -> Painted {
    let neighbours = StitchLinks::new(patterns.len());
    paint_visible(mesh, patterns, faces, solid, max_colours, &[], &neighbours)
}

/// [`paint_patches`], with `hidden[i]` the stitches of pattern `i` that no yarn will show
/// (under a safety eye or embroidery: see [`super::find_face`]; may be shorter than
/// `patterns`): their paint does not compete for the `max_colours` yarns, so the black of
/// painted eyes does not take the place of a colour the crocheter works (Spot's light grey
/// inner ears). They still take the nearest yarn; the colour plan covers them.
/// `neighbours`: [`StitchLinks`] for the patterns (shared with the colour plan).
pub fn paint_visible(
    mesh: &Mesh,
    patterns: &mut [PatchPattern],
    faces: &[Vec<u32>],
    solid: &[(String, [u8; 3])],
    max_colours: usize,
    hidden: &[Vec<bool>],
    neighbours: &StitchLinks,
) -> Painted {
    let (solids, warnings) = Solids::new(patterns, solid, max_colours);
    let samples = sample(mesh, patterns, faces, &solids);
    let (centres, fallback) = quantise(&samples, hidden, patterns, &solids, max_colours);
    let mut assigned = assign(&samples, patterns, &solids, &centres, fallback);
    // With one yarn there is no speck to merge (nothing around it of another yarn) and no
    // blend (that takes two others): the stitches' links are not needed.
    if centres.len() > 1 {
        let graphs: Vec<Option<&Neighbours>> = patterns
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if solids.of(&p.name).is_some() {
                    return None;
                }
                neighbours.of(i, p)
            })
            .collect();
        clean(
            &centres,
            solids.fixed.len(),
            &samples,
            &mut assigned,
            &graphs,
        );
    }
    let order = order_by_use(&assigned, centres.len());
    write_colours(patterns, &assigned, &order, centres.len());
    let palette = name_yarns(&order, &solids.fixed, &centres);
    Painted { palette, warnings }
}

/// The seam file's solid colours: the distinct ones ("fixed" yarns, in seam-file order) and
/// which patch has which.
struct Solids<'a> {
    solid: &'a [(String, [u8; 3])],
    fixed: Vec<[u8; 3]>,
}

impl<'a> Solids<'a> {
    fn new(
        patterns: &[PatchPattern],
        solid: &'a [(String, [u8; 3])],
        max_colours: usize,
    ) -> (Solids<'a>, Vec<Warning>) {
        let mut warnings = Vec::new();
        for (name, _) in solid {
            if !patterns.iter().any(|p| &p.name == name) {
                warnings.push(Warning::patch(
                    name.clone(),
                    "the seam file gives this patch a colour, but it has no pattern",
                ));
            }
        }
        let mut fixed: Vec<[u8; 3]> = Vec::new();
        for (_, rgb) in solid {
            if !fixed.contains(rgb) {
                fixed.push(*rgb);
            }
        }
        if fixed.len() > max_colours {
            warnings.push(Warning::new(format!(
                "the seam file asks for {} solid colours, more than --colors {max_colours}: keeping them all",
                fixed.len(),
            )));
        }
        (Solids { solid, fixed }, warnings)
    }

    /// The fixed yarn of patch `name`, if the seam file makes it solid.
    fn of(&self, name: &str) -> Option<usize> {
        self.solid
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, rgb)| self.fixed.iter().position(|f| f == rgb))
    }
}

/// The paint under every stitch of every painted patch (`None`: no paint there, or a solid
/// patch).
fn sample(
    mesh: &Mesh,
    patterns: &[PatchPattern],
    faces: &[Vec<u32>],
    solids: &Solids,
) -> Vec<Vec<Option<[u8; 3]>>> {
    // The whole mesh's sampler only when some pattern has no faces of its own.
    let whole = std::cell::OnceCell::new();
    patterns
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let painted = solids.of(&p.name).is_none();
            let own = match faces.get(i) {
                Some(f) if painted && !f.is_empty() => Sampler::on_faces(mesh, f),
                _ => None,
            };
            let sampler = match &own {
                Some(own) => Some(own),
                None if painted => whole.get_or_init(|| Sampler::new(mesh)).as_ref(),
                None => None,
            };
            p.rounds
                .iter()
                .flat_map(|r| &r.stitches)
                .map(|s| {
                    let sampler = sampler?;
                    let pos = DVec3::new(s.pos[0] as f64, s.pos[1] as f64, s.pos[2] as f64);
                    sampler.colour_at(pos)
                })
                .collect()
        })
        .collect()
}

/// The yarn centres (fixed yarns first, they never move; then free yarns chosen by k-means),
/// and the yarn that takes stitches without paint. `hidden[i][k]`: stitch `k` of pattern `i`
/// is under the face, and its paint is left out of the choice.
fn quantise(
    samples: &[Vec<Option<[u8; 3]>>],
    hidden: &[Vec<bool>],
    patterns: &[PatchPattern],
    solids: &Solids,
    max_colours: usize,
) -> (Vec<Lab3>, usize) {
    let mut histogram: BTreeMap<[u8; 3], f64> = BTreeMap::new();
    for (i, s) in samples.iter().enumerate() {
        let hidden = hidden.get(i).map_or(&[][..], |h| h.as_slice());
        for (k, rgb) in s.iter().enumerate() {
            // A stitch under the face shows no yarn: its paint chooses none.
            if let Some(rgb) = rgb
                && !hidden.get(k).copied().unwrap_or(false)
            {
                *histogram.entry(*rgb).or_default() += 1.0;
            }
        }
    }
    let bins: Vec<(Lab3, f64)> = histogram.iter().map(|(c, w)| (lab_of(*c), *w)).collect();
    let fixed_lab: Vec<Lab3> = solids.fixed.iter().map(|c| lab_of(*c)).collect();
    let total = max_colours.max(solids.fixed.len()).max(1);
    let mut centres = kmeans(&bins, &fixed_lab, total);
    let any_unpainted = patterns
        .iter()
        .zip(samples)
        .any(|(p, s)| solids.of(&p.name).is_none() && s.iter().any(|c| c.is_none()));
    let fallback = if bins.is_empty() {
        // Unpainted stitches of a model without paint: the default yarn, or a solid yarn
        // that already is that colour.
        if any_unpainted {
            let default = lab_of(DEFAULT_YARN);
            match centres.iter().position(|c| d2(*c, default) < 1.0) {
                Some(i) => i,
                None => {
                    centres.push(default);
                    centres.len() - 1
                }
            }
        } else {
            0
        }
    } else {
        // The heaviest yarn takes the few stitches whose face had no paint.
        let mut weight = vec![0.0; centres.len()];
        for (lab, w) in &bins {
            weight[nearest(*lab, &centres)] += w;
        }
        (0..centres.len())
            .max_by(|&a, &b| weight[a].total_cmp(&weight[b]).then(b.cmp(&a)))
            .unwrap_or(0)
    };
    if centres.is_empty() {
        centres.push(lab_of(DEFAULT_YARN));
    }
    (centres, fallback)
}

/// Every stitch's nearest yarn (a solid patch's stitches: its yarn).
fn assign(
    samples: &[Vec<Option<[u8; 3]>>],
    patterns: &[PatchPattern],
    solids: &Solids,
    centres: &[Lab3],
    fallback: usize,
) -> Vec<Vec<u16>> {
    patterns
        .iter()
        .zip(samples)
        .map(|(p, s)| match solids.of(&p.name) {
            Some(f) => vec![f as u16; s.len()],
            None => s
                .iter()
                .map(|c| match c {
                    Some(rgb) => nearest(lab_of(*rgb), centres) as u16,
                    None => fallback as u16,
                })
                .collect(),
        })
        .collect()
}

/// Merges specks within each painted patch, drops yarns that only fill the borders between
/// two others, and merges the specks that leaves.
fn clean(
    centres: &[Lab3],
    fixed: usize,
    samples: &[Vec<Option<[u8; 3]>>],
    assigned: &mut [Vec<u16>],
    graphs: &[Option<&Neighbours>],
) {
    let merge_all = |assigned: &mut [Vec<u16>]| {
        for (colours, graph) in assigned.iter_mut().zip(graphs) {
            if let Some(graph) = graph {
                merge_specks(colours, graph, MIN_SPECK);
            }
        }
    };
    merge_all(assigned);
    if drop_blends(centres, fixed, samples, assigned, graphs) {
        merge_all(assigned);
    }
}

/// The yarns in use, most stitches first (ties: fixed before free, then by order); at least
/// one.
fn order_by_use(assigned: &[Vec<u16>], yarns: usize) -> Vec<usize> {
    let mut count = vec![0usize; yarns];
    for c in assigned.iter().flatten() {
        count[*c as usize] += 1;
    }
    let mut order: Vec<usize> = (0..yarns).filter(|&i| count[i] > 0).collect();
    order.sort_by(|&a, &b| count[b].cmp(&count[a]).then(a.cmp(&b)));
    if order.is_empty() {
        order.push(0);
    }
    order
}

/// Writes each stitch's yarn, renumbered in palette `order`.
fn write_colours(
    patterns: &mut [PatchPattern],
    assigned: &[Vec<u16>],
    order: &[usize],
    yarns: usize,
) {
    let mut remap = vec![0u16; yarns];
    for (new, &old) in order.iter().enumerate() {
        remap[old] = new as u16;
    }
    for (p, colours) in patterns.iter_mut().zip(assigned) {
        for (st, c) in p
            .rounds
            .iter_mut()
            .flat_map(|r| &mut r.stitches)
            .zip(colours)
        {
            st.colour = remap[*c as usize];
        }
    }
}

/// Names the yarns: fixed ones are exactly their seam-file colour; each takes the nearest
/// name not used yet, so two yarns are never called the same.
fn name_yarns(order: &[usize], fixed: &[[u8; 3]], centres: &[Lab3]) -> Vec<Yarn> {
    let mut used: Vec<&'static str> = Vec::new();
    order
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let rgb = fixed.get(i).copied().unwrap_or_else(|| rgb_of(centres[i]));
            let names = nearest_names(rgb);
            let name = match names.iter().find(|n| !used.contains(n)) {
                Some(n) => {
                    used.push(n);
                    n.to_string()
                }
                None => format!("{} {}", names[0], k + 1),
            };
            Yarn { name, rgb }
        })
        .collect()
}
