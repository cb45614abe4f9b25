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
    /// Colour changes in working order (beyond §4).
    colour_changes: usize,
    start: StartJson,
    rows: Vec<Row>,
}

#[derive(Serialize)]
struct StartJson {
    kind: &'static str,
    base: u32,
    /// The chain's centre line (model coordinates); only for a chain start.
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<Vec<[f64; 3]>>,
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
    pos: [f64; 3],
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
    /// The sum of the yarn's `length_m` (each rounded up to the metre).
    yarn_m: f64,
    /// The whole time: `crochet_minutes` + `finishing_minutes`.
    minutes: f64,
    /// Beyond §4: stitches and colour changes.
    crochet_minutes: f64,
    /// Beyond §4: fastening off, stuffing, sewing.
    finishing_minutes: f64,
    colour_changes: usize,
}

/// The JSON name of a stitch kind.
pub fn kind_name(kind: StitchKind) -> &'static str {
    match kind {
        StitchKind::Sc => "sc",
        StitchKind::Inc => "inc",
        StitchKind::Dec => "dec",
    }
}

/// A millimetre position in the model's own coordinates, to f32 precision (written as the
/// shortest decimal that reads back to the same f32, not the f32's long f64 expansion).
fn to_model(p: [f32; 3], unit_mm: f64) -> [f64; 3] {
    // A zero or non-finite scale cannot come from `generate`; keep millimetres rather than
    // writing infinities.
    let unit = if unit_mm.is_finite() && unit_mm > 0.0 {
        unit_mm
    } else {
        1.0
    };
    p.map(|v| {
        let f = (v as f64 / unit) as f32;
        f.to_string().parse::<f64>().unwrap_or(f as f64)
    })
}

/// The project as `knit3d-pattern` v1 JSON text (pretty-printed, ending with a newline).
pub fn to_json(project: &Project) -> String {
    let unit = project.model_unit_mm;
    let patches = project
        .patches
        .iter()
        .map(|p| Patch {
            name: &p.name,
            colour_changes: crate::colour::changes(p).len(),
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
        crochet_minutes: estimate.time.crochet,
        finishing_minutes: estimate.time.finishing,
        colour_changes: estimate.totals.colour_changes,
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
    let value = serde_json::to_value(&doc).expect("plain data always serialises");
    let mut text = String::new();
    pretty(&value, 0, &mut text);
    text.push('\n');
    text
}

/// Pretty JSON with every "leaf" (a stitch, a position, a colour: anything holding no object
/// or array of objects) on one line, so a project of thousands of stitches stays readable.
/// serde_json's own pretty printer puts every number of every `pos` on a line of its own.
fn pretty(v: &serde_json::Value, depth: usize, out: &mut String) {
    use serde_json::Value;
    let flat = |v: &Value| match v {
        Value::Array(a) => a.iter().all(|x| !x.is_object() && !x.is_array()),
        Value::Object(m) => m.values().all(|x| match x {
            Value::Array(a) => a.iter().all(|y| !y.is_object() && !y.is_array()),
            Value::Object(_) => false,
            _ => true,
        }),
        _ => true,
    };
    if flat(v) {
        // serde_json's compact form, with a space after ':' and ','.
        let compact = serde_json::to_string(v).expect("a JSON value always serialises");
        out.push_str(&spaced(&compact));
        return;
    }
    let pad = "  ".repeat(depth + 1);
    match v {
        Value::Array(a) => {
            out.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                out.push_str(&pad);
                pretty(x, depth + 1, out);
                out.push_str(if i + 1 < a.len() { ",\n" } else { "\n" });
            }
            out.push_str(&"  ".repeat(depth));
            out.push(']');
        }
        Value::Object(m) => {
            out.push_str("{\n");
            for (i, (k, x)) in m.iter().enumerate() {
                out.push_str(&pad);
                out.push_str(&serde_json::to_string(k).expect("a key always serialises"));
                out.push_str(": ");
                pretty(x, depth + 1, out);
                out.push_str(if i + 1 < m.len() { ",\n" } else { "\n" });
            }
            out.push_str(&"  ".repeat(depth));
            out.push('}');
        }
        _ => unreachable!("scalars are flat"),
    }
}

/// Adds a space after every `:` and `,` outside strings of compact JSON.
fn spaced(compact: &str) -> String {
    let mut out = String::with_capacity(compact.len() * 5 / 4);
    let mut in_string = false;
    let mut escaped = false;
    for c in compact.chars() {
        out.push(c);
        if in_string {
            match c {
                _ if escaped => escaped = false,
                '\\' => escaped = true,
                '"' => in_string = false,
                _ => {}
            }
        } else {
            match c {
                '"' => in_string = true,
                ':' | ',' => out.push(' '),
                _ => {}
            }
        }
    }
    out
}
