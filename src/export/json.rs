//! `knit3d export --format json`: the `knit3d-pattern` v1 JSON of DESIGN.md §4.
//!
//! Field names and meanings are the contract; fields beyond §4 may be added (the chain start's
//! `path`), never renamed. `pos` is in the **input model's own coordinates** (the project keeps
//! millimetres; this divides by `model_unit_mm`).

use serde::Serialize;

use crate::pattern::{Start, StitchKind};
use crate::project::Project;

/// The `format` field.
pub const FORMAT: &str = "knit3d-pattern";
/// The `version` field.
pub const VERSION: u32 = 1;

#[derive(Serialize)]
struct Pattern<'a> {
    format: &'static str,
    version: u32,
    model_unit_mm: f64,
    stitch_width_mm: f64,
    row_height_mm: f64,
    patches: Vec<Patch<'a>>,
    yarn: Vec<Yarn<'a>>,
    totals: Totals,
}

#[derive(Serialize)]
struct Patch<'a> {
    name: &'a str,
    start: StartJson,
    rows: Vec<Row>,
}

#[derive(Serialize)]
struct StartJson {
    kind: &'static str,
    base: u32,
    /// The chain's centre line (model coordinates); only for a chain start.
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<Vec<[f32; 3]>>,
}

#[derive(Serialize)]
struct Row {
    stitches: Vec<StitchJson>,
}

#[derive(Serialize)]
struct StitchJson {
    kind: &'static str,
    into: u32,
    makes: u32,
    color: u16,
    pos: [f32; 3],
}

#[derive(Serialize)]
struct Yarn<'a> {
    color: usize,
    name: &'a str,
    rgb: [u8; 3],
    length_m: f64,
    /// Skeins to buy (beyond §4).
    skeins: u32,
}

#[derive(Serialize)]
struct Totals {
    stitches: usize,
    yarn_m: f64,
    minutes: f64,
}

/// The JSON name of a stitch kind.
pub fn kind_name(kind: StitchKind) -> &'static str {
    match kind {
        StitchKind::Sc => "sc",
        StitchKind::Inc => "inc",
        StitchKind::Dec => "dec",
    }
}

/// A millimetre position in the model's own coordinates.
fn to_model(p: [f32; 3], unit_mm: f64) -> [f32; 3] {
    // A zero or non-finite scale cannot come from `generate`; keep millimetres rather than
    // writing infinities.
    let unit = if unit_mm.is_finite() && unit_mm > 0.0 {
        unit_mm
    } else {
        1.0
    };
    p.map(|v| (v as f64 / unit) as f32)
}

/// The project as `knit3d-pattern` v1 JSON text (pretty-printed, ending with a newline).
pub fn to_json(project: &Project) -> String {
    let unit = project.model_unit_mm;
    let patches = project
        .patches
        .iter()
        .map(|p| Patch {
            name: &p.name,
            start: match &p.start {
                Start::MagicRing => StartJson {
                    kind: "magic_ring",
                    base: 0,
                    path: None,
                },
                Start::Chain { base, path } => StartJson {
                    kind: "chain",
                    base: *base,
                    path: Some(path.iter().map(|&q| to_model(q, unit)).collect()),
                },
            },
            rows: p
                .rounds
                .iter()
                .map(|r| Row {
                    stitches: r
                        .stitches
                        .iter()
                        .map(|s| StitchJson {
                            kind: kind_name(s.kind),
                            into: s.into,
                            makes: s.makes,
                            color: s.colour,
                            pos: to_model(s.pos, unit),
                        })
                        .collect(),
                })
                .collect(),
        })
        .collect();
    let estimate = crate::yarn::estimate(project);
    // `estimate` lists every palette colour in order (and any colour beyond the palette that
    // stitches use, so every `color` indexes `yarn`).
    let yarn = estimate
        .colours
        .iter()
        .map(|c| Yarn {
            color: c.index,
            name: &c.name,
            rgb: c.rgb,
            length_m: c.length_m,
            skeins: c.skeins,
        })
        .collect();
    let totals = Totals {
        stitches: estimate.totals.stitches,
        yarn_m: estimate.totals.yarn_m,
        minutes: estimate.totals.minutes,
    };
    let doc = Pattern {
        format: FORMAT,
        version: VERSION,
        model_unit_mm: unit,
        stitch_width_mm: project.settings.stitch_width_mm,
        row_height_mm: project.settings.row_height_mm,
        patches,
        yarn,
        totals,
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("plain data always serialises");
    text.push('\n');
    text
}
