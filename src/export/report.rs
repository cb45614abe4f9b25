//! The report `knit3d generate` prints: a table per patch and the timings on stdout, the
//! generator's notes on stderr.

use std::fmt::Write;

use crate::pipeline::PatchRow;
use crate::project::Project;
use crate::segment::Topology;

pub fn report(project: &Project, rows: &[PatchRow]) -> String {
    let mut out = String::new();
    let name_width = rows
        .iter()
        .map(|r| r.name.chars().count())
        .max()
        .unwrap_or(0)
        .max(16);
    let topology_width = if rows.iter().any(|r| r.applique_on.is_some()) {
        rows.iter()
            .filter_map(|r| r.applique_on.as_ref())
            .map(|on| on.chars().count() + 12)
            .max()
            .unwrap_or(0)
            .max(20)
    } else {
        20
    };
    let _ = writeln!(
        out,
        "{:<name_width$} {:>6} {:>9} {:>5}  {:<topology_width$} {:>6} {:>8} {:>7} {:>5} {:>5}",
        "patch",
        "faces",
        "area cm²",
        "bdry",
        "topology",
        "rounds",
        "stitches",
        "largest",
        "inc",
        "dec"
    );
    for row in rows {
        let topology = match (&row.branch_of, row.topology) {
            _ if row.applique_on.is_some() => {
                format!("appliqué on {}", row.applique_on.as_deref().unwrap_or(""))
            }
            (Some(parent), _) => format!("branch of {parent}"),
            (None, _) if row.limb_of.is_some() => {
                format!("cut off {}", row.limb_of.as_deref().unwrap_or(""))
            }
            (None, Topology::Disk) => "disk".to_string(),
            (None, Topology::DiskWithHoles { holes }) => format!("disk, {holes} holes filled"),
            (None, Topology::Sphere) => "closed, pole to pole".to_string(),
            (None, Topology::Other { boundaries, euler }) => {
                format!("χ={euler}, {boundaries} bdry: add seams")
            }
        };
        let _ = write!(
            out,
            "{:<name_width$} {:>6} {:>9.1} {:>5}  {:<topology_width$}",
            row.name, row.faces, row.area_cm2, row.boundaries, topology
        );
        match &row.knitted {
            Some(k) => {
                let _ = writeln!(
                    out,
                    " {:>6} {:>8} {:>7} {:>5} {:>5}",
                    k.rounds, k.stitches, k.largest_round, k.incs, k.decs
                );
            }
            None => out.push_str("      (not knitted)\n"),
        }
    }
    let limbs: Vec<&PatchRow> = rows.iter().filter(|r| r.limb_of.is_some()).collect();
    if let Some(first) = limbs.first() {
        let body = first.limb_of.as_deref().unwrap_or("");
        let _ = writeln!(
            out,
            "\nno seam file, so cut automatically: the {body}, worked closed pole to pole, and {} {} cut off where {} it and sewn on there ({}; knit3d print's Assembly says over which rounds and stitches). A seam file (--seams) decides the cuts instead.",
            limbs.len(),
            if limbs.len() == 1 { "piece" } else { "pieces" },
            if limbs.len() == 1 {
                "it joins"
            } else {
                "they join"
            },
            limbs
                .iter()
                .map(|r| r.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
    out.push('\n');
    out.push_str(&yarn_summary(&crate::yarn::estimate(project)));
    out.push('\n');
    let _ = writeln!(out, "{:<14} {:>10}", "stage", "seconds");
    for (stage, seconds) in &project.timings {
        let _ = writeln!(out, "{stage:<14} {seconds:>10.4}");
    }
    out
}

/// The generator's notes for the person generating (`generate` prints them on stderr): where
/// a round's count was adjusted, a contour skipped, the mesh repaired. One line each.
pub fn notes(project: &Project) -> String {
    project
        .warnings
        .iter()
        .map(|w| format!("note: {w}\n"))
        .collect()
}

/// What `knit3d simulate` prints: steps, time and the fidelity table.
pub fn fidelity_report(project: &Project, seconds: f64) -> String {
    let mut out = String::new();
    let Some(stuffed) = &project.stuffed else {
        return "not simulated\n".into();
    };
    let _ = writeln!(
        out,
        "stuffed in {} steps, {:.0} ms",
        stuffed.steps,
        seconds * 1000.0
    );
    let Some(f) = &stuffed.fidelity else {
        return out;
    };
    let rows: Vec<(&str, _)> = f
        .patches
        .iter()
        .map(|(n, d)| (n.as_str(), d))
        .chain(std::iter::once(("overall", &f.overall)))
        .collect();
    // As wide as the longest name (`left ear appliqué 1`), so the columns line up.
    let width = rows
        .iter()
        .map(|(n, _)| n.chars().count())
        .chain(std::iter::once("distance to model".len()))
        .max()
        .unwrap_or(16);
    let _ = writeln!(
        out,
        "{:<width$} {:>9} {:>9} {:>8} {:>8}",
        "distance to model", "mean mm", "95% mm", "mean %", "95% %"
    );
    for (name, d) in rows {
        let _ = writeln!(
            out,
            "{name:<width$} {:>9.2} {:>9.2} {:>8.2} {:>8.2}",
            d.mean_mm, d.p95_mm, d.mean_percent, d.p95_percent
        );
    }
    out
}

/// The yarn table: one line per colour, then the totals and the rate used.
pub fn yarn_summary(estimate: &crate::yarn::YarnEstimate) -> String {
    use crate::yarn::RateSource;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<3} {:<14} {:<8} {:>8} {:>9} {:>6}",
        "#", "yarn", "rgb", "stitches", "metres", "skeins"
    );
    for c in &estimate.colours {
        let [r, g, b] = c.rgb;
        let _ = writeln!(
            out,
            "{:<3} {:<14} #{r:02x}{g:02x}{b:02x} {:>8} {:>9.0} {:>6}",
            c.index + 1,
            c.name,
            c.stitches,
            c.length_m,
            c.skeins
        );
    }
    let t = &estimate.totals;
    let _ = writeln!(
        out,
        "{:<3} {:<14} {:<8} {:>8} {:>9.0} {:>6}",
        "", "total", "", t.stitches, t.yarn_m, t.skeins
    );
    let _ = writeln!(
        out,
        "(each colour rounded up to the metre; the total is their sum)"
    );
    let source = match estimate.rate_source {
        RateSource::Given => "as given",
        RateSource::Swatch => "from your swatch",
        RateSource::StitchSize => "from the stitch size",
    };
    // Per piece only where a piece changes colour: "0 colour changes", never "0 colour changes ()".
    let per_piece = estimate
        .patches
        .iter()
        .filter(|p| p.colour_changes > 0)
        .map(|p| format!("{} {}", p.name, p.colour_changes))
        .collect::<Vec<_>>()
        .join(", ");
    let per_piece = if per_piece.is_empty() {
        String::new()
    } else {
        format!(" ({per_piece})")
    };
    let _ = writeln!(
        out,
        "{:.2} cm of yarn per stitch ({source}), {} colour changes{per_piece}",
        estimate.cm_per_stitch, t.colour_changes,
    );
    out.push_str(&time_summary(estimate));
    out
}

/// The time estimate in one line per part, then the whole.
pub fn time_summary(estimate: &crate::yarn::YarnEstimate) -> String {
    use crate::format::duration as format_minutes;
    let t = &estimate.time;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "time: crochet {} ({} stitching, {} colour changes) + finishing {} ({} fastening off, {} stuffing, {} sewing {:.0} cm of seams) = about {} in all",
        format_minutes(t.crochet),
        format_minutes(t.stitches),
        format_minutes(t.colour_changes),
        format_minutes(t.finishing),
        format_minutes(t.fasten_off),
        format_minutes(t.stuffing),
        format_minutes(t.sewing),
        t.seam_cm,
        format_minutes(t.total)
    );
    out
}
