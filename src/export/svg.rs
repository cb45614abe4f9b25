//! Printable charts, one pair per patch, in yarn colours (the paper's Fig. 3):
//!
//! * [`rows_chart`]: the horizontal diagram — one row per round, round 1 at the bottom, read
//!   left to right from each round's first stitch, round numbers and counts at the sides;
//! * [`rounds_chart`]: the circular diagram — rounds as rings around the centre (the magic
//!   ring or the foundation chain), each symbol on its ring and turned to it;
//! * [`chart_sheet`]: every chart of a project in one SVG, for printing.
//!
//! Symbols are the Japanese convention of DESIGN.md §1 drawn as strokes (X sc, V inc, Λ dec),
//! not font glyphs, so they look the same in every viewer. Each stroke has a thin dark halo so
//! pale yarns still show on white paper.

use std::fmt::Write;

use crate::pattern::{PatchPattern, Start, StitchKind, Terms};
use crate::project::{Project, Yarn};

/// Cell size: one slot (one stitch of a round) is this many px wide and a round this tall.
const CELL: f64 = 18.0;
const FONT: &str = "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\"";

fn rgb(palette: &[Yarn], colour: u16) -> String {
    let c = palette
        .get(colour as usize)
        .map_or([128, 128, 128], |y| y.rgb);
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The strokes of a symbol in a box `w` wide and `h` tall centred on the origin, the round
/// below at +y (SVG's y points down), as an SVG path `d`.
fn symbol_path(kind: StitchKind, w: f64, h: f64) -> String {
    let (x, y) = (w / 2.0, h / 2.0);
    match kind {
        StitchKind::Sc => {
            let s = x.min(y) * 0.75;
            format!(
                "M{:.2} {:.2}L{:.2} {:.2}M{:.2} {:.2}L{:.2} {:.2}",
                -s, -s, s, s, -s, s, s, -s
            )
        }
        // V: one stitch below, two above.
        StitchKind::Inc => format!(
            "M{:.2} {:.2}L0 {:.2}L{:.2} {:.2}",
            -x * 0.6,
            -y * 0.8,
            y * 0.8,
            x * 0.6,
            -y * 0.8
        ),
        // Λ: two stitches below, one above.
        StitchKind::Dec => format!(
            "M{:.2} {:.2}L0 {:.2}L{:.2} {:.2}",
            -x * 0.75,
            y * 0.8,
            -y * 0.8,
            x * 0.75,
            y * 0.8
        ),
    }
}

/// A symbol drawn at a transform, with a halo.
fn symbol(out: &mut String, kind: StitchKind, w: f64, h: f64, colour: &str, transform: &str) {
    let d = symbol_path(kind, w, h);
    let _ = writeln!(
        out,
        "<g transform=\"{transform}\" fill=\"none\"><path d=\"{d}\" stroke=\"#333\" stroke-width=\"3.6\"/><path d=\"{d}\" stroke=\"{colour}\" stroke-width=\"2.2\"/></g>"
    );
}

/// The legend: the three symbols with their names, the yarn colours used.
fn legend(out: &mut String, x: f64, y: f64, palette: &[Yarn], used: &[u16], terms: Terms) -> f64 {
    let mut cx = x;
    for kind in [StitchKind::Sc, StitchKind::Inc, StitchKind::Dec] {
        symbol(
            out,
            kind,
            CELL,
            CELL,
            "#ffffff",
            &format!("translate({:.1} {:.1})", cx + CELL / 2.0, y),
        );
        let label = match kind {
            StitchKind::Sc => terms.name(kind).to_string(),
            StitchKind::Inc => format!("{} (2 in 1)", terms.name(kind)),
            StitchKind::Dec => format!("{} (1 over 2)", terms.name(kind)),
        };
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" {FONT}>{}</text>",
            cx + CELL + 4.0,
            y + 4.0,
            esc(&label)
        );
        cx += CELL + 12.0 + 8.0 * label.len() as f64;
    }
    for &c in used {
        let _ = writeln!(
            out,
            "<rect x=\"{cx:.1}\" y=\"{:.1}\" width=\"14\" height=\"14\" fill=\"{}\" stroke=\"#333\"/>",
            y - 7.0,
            rgb(palette, c)
        );
        let name = palette
            .get(c as usize)
            .map_or(format!("colour {c}"), |y| y.name.clone());
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" {FONT}>{}</text>",
            cx + 18.0,
            y + 4.0,
            esc(&name)
        );
        cx += 30.0 + 7.5 * name.len() as f64;
    }
    cx
}

fn colours_used(p: &PatchPattern) -> Vec<u16> {
    let mut used: Vec<u16> = p
        .rounds
        .iter()
        .flat_map(|r| &r.stitches)
        .map(|s| s.colour)
        .collect();
    used.sort_unstable();
    used.dedup();
    used
}

fn start_words(p: &PatchPattern) -> String {
    match &p.start {
        Start::MagicRing => "magic ring".into(),
        Start::Chain { base, .. } => {
            format!("ch {} (both sides: {base} loops)", base.div_ceil(2) + 1)
        }
    }
}

/// A chart's body: the drawing, its size.
struct Body {
    svg: String,
    width: f64,
    height: f64,
}

fn header(p: &PatchPattern, what: &str, palette: &[Yarn], terms: Terms) -> Body {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        "<text x=\"0\" y=\"18\" font-size=\"18\" font-weight=\"bold\" {FONT}>{} — {what}</text>",
        esc(&super::written::display_name(&p.name))
    );
    let _ = writeln!(
        svg,
        "<text x=\"0\" y=\"38\" font-size=\"12\" fill=\"#444\" {FONT}>{} rounds from a {}; read each round from its first stitch, in the direction of the arrow</text>",
        p.rounds.len(),
        esc(&start_words(p))
    );
    let subtitle_w = 6.6 * (70.0 + start_words(p).len() as f64);
    let width = legend(&mut svg, 0.0, 60.0, palette, &colours_used(p), terms).max(subtitle_w);
    Body {
        svg,
        width,
        height: 78.0,
    }
}

/// The horizontal diagram of one patch, as an SVG group whose top-left is the origin; returns
/// the group and its size.
fn rows_body(p: &PatchPattern, palette: &[Yarn], terms: Terms) -> Body {
    let mut b = header(p, "chart by rows", palette, terms);
    let widest = p.rounds.iter().map(|r| r.count()).max().unwrap_or(0) as f64;
    let label_w = 44.0;
    let chart_w = widest * CELL;
    let top = b.height + 10.0;
    let chain_row = matches!(p.start, Start::Chain { .. }) as usize;
    let rows = p.rounds.len() + chain_row;
    let height = top + rows as f64 * CELL + 24.0;
    let mid = label_w + chart_w / 2.0;
    let mut svg = std::mem::take(&mut b.svg);
    let row_y = |i: usize| top + (rows - 1 - i) as f64 * CELL + CELL / 2.0;
    if let Start::Chain { base, .. } = &p.start {
        let n = base.div_ceil(2) + 1;
        let y = row_y(0);
        let x0 = mid - n as f64 * CELL / 2.0;
        for i in 0..n {
            let _ = writeln!(
                svg,
                "<ellipse cx=\"{:.1}\" cy=\"{y:.1}\" rx=\"{:.1}\" ry=\"{:.1}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.6\"/>",
                x0 + (i as f64 + 0.5) * CELL,
                CELL * 0.42,
                CELL * 0.22
            );
        }
        let _ = writeln!(
            svg,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\" {FONT}>ch</text>",
            label_w - 6.0,
            y + 4.0
        );
    }
    for (r, round) in p.rounds.iter().enumerate() {
        let y = row_y(r + chain_row);
        let count = round.count() as f64;
        let x0 = mid - count * CELL / 2.0;
        if r % 2 == 0 {
            let _ = writeln!(
                svg,
                "<rect x=\"{x0:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{CELL}\" fill=\"#f2f2f2\"/>",
                y - CELL / 2.0,
                count * CELL
            );
        }
        let mut slot = 0.0;
        for st in &round.stitches {
            let w = st.makes.max(1) as f64 * CELL;
            let cx = x0 + slot * CELL + w / 2.0;
            symbol(
                &mut svg,
                st.kind,
                w,
                CELL,
                &rgb(palette, st.colour),
                &format!("translate({cx:.1} {y:.1})"),
            );
            slot += st.makes.max(1) as f64;
        }
        let _ = writeln!(
            svg,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\" {FONT}>{}</text>",
            x0 - 6.0,
            y + 4.0,
            r + 1
        );
        let _ = writeln!(
            svg,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" fill=\"#555\" {FONT}>({})</text>",
            x0 + count * CELL + 6.0,
            y + 4.0,
            round.count()
        );
    }
    // The direction of work.
    let _ = writeln!(
        svg,
        "<path d=\"M{:.1} {:.1}h60m-6 -4l6 4l-6 4\" stroke=\"#c00\" fill=\"none\" stroke-width=\"1.5\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" fill=\"#c00\" {FONT}>first stitch → last</text>",
        label_w,
        height - 8.0,
        label_w + 68.0,
        height - 4.0
    );
    Body {
        svg,
        width: (label_w * 2.0 + chart_w).max(b.width),
        height,
    }
}

/// A closed track around the start: a circle around a magic ring, a stadium (two straights
/// joined by half circles) around a foundation chain of straight half-length `half`.
#[derive(Clone, Copy)]
struct Track {
    half: f64,
    radius: f64,
}

impl Track {
    fn perimeter(self) -> f64 {
        4.0 * self.half + std::f64::consts::TAU * self.radius
    }

    /// The point at arc length `s` from 12 o'clock, counter-clockwise, relative to the centre,
    /// and the rotation (degrees) that turns a symbol's top away from the centre.
    fn at(self, s: f64) -> (f64, f64, f64) {
        use std::f64::consts::PI;
        let (l, r) = (self.half, self.radius);
        let s = s.rem_euclid(self.perimeter());
        let cap =
            |centre: f64, phi: f64| (centre - r * phi.sin(), -r * phi.cos(), -phi.to_degrees());
        if s < l {
            (-s, -r, 0.0)
        } else if s < l + PI * r {
            cap(-l, (s - l) / r)
        } else if s < 3.0 * l + PI * r {
            (-l + (s - l - PI * r), r, -180.0)
        } else if s < 3.0 * l + 2.0 * PI * r {
            cap(l, PI + (s - 3.0 * l - PI * r) / r)
        } else {
            (l - (s - 3.0 * l - 2.0 * PI * r), -r, -360.0)
        }
    }

    /// The track as an SVG path around `(cx, cy)`.
    fn path(self, cx: f64, cy: f64) -> String {
        let (l, r) = (self.half, self.radius);
        if l <= 0.0 {
            return format!(
                "M{:.1} {:.1}a{r:.1} {r:.1} 0 1 0 0 {:.1}a{r:.1} {r:.1} 0 1 0 0 {:.1}z",
                cx,
                cy - r,
                2.0 * r,
                -2.0 * r
            );
        }
        format!(
            "M{:.1} {:.1}H{:.1}A{r:.1} {r:.1} 0 0 0 {:.1} {:.1}H{:.1}A{r:.1} {r:.1} 0 0 0 {:.1} {:.1}z",
            cx + l,
            cy - r,
            cx - l,
            cx - l,
            cy + r,
            cx + l,
            cx + l,
            cy - r
        )
    }
}

/// The circular diagram of one patch: rings around a magic ring, ovals around a chain.
fn rounds_body(p: &PatchPattern, palette: &[Yarn], terms: Terms) -> Body {
    let mut b = header(p, "chart in rounds", palette, terms);
    let mut svg = std::mem::take(&mut b.svg);
    let (half, chain) = match &p.start {
        Start::MagicRing => (0.0, 0),
        Start::Chain { base, .. } => {
            let n = base.div_ceil(2) + 1;
            ((n as f64 - 1.0) * CELL / 2.0, n)
        }
    };
    // A round's track is one cell outside the one below, and never so short that its slots
    // are narrower than 0.8 of a cell.
    let mut tracks: Vec<Track> = Vec::with_capacity(p.rounds.len());
    let mut r_prev = if chain > 0 { 0.0 } else { CELL * 0.1 };
    for round in &p.rounds {
        let min_r = (round.count() as f64 * CELL * 0.8 - 4.0 * half) / std::f64::consts::TAU;
        let r = (r_prev + CELL).max(min_r);
        tracks.push(Track { half, radius: r });
        r_prev = r;
    }
    let outer = tracks.last().map_or(CELL, |t| t.radius) + CELL;
    let (w, h) = (2.0 * (outer + half) + 20.0, 2.0 * outer + 20.0);
    let cx = w / 2.0;
    let cy = b.height + 10.0 + h / 2.0;
    for (i, t) in tracks.iter().enumerate() {
        let _ = writeln!(
            svg,
            "<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{:.1}\"/>",
            t.path(cx, cy),
            if i % 2 == 0 { "#ececec" } else { "#dddddd" },
            if i % 2 == 0 { CELL } else { 0.6 }
        );
    }
    // The centre.
    if chain == 0 {
        let _ = writeln!(
            svg,
            "<circle cx=\"{cx:.1}\" cy=\"{cy:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.6\"/><text x=\"{cx:.1}\" y=\"{:.1}\" font-size=\"7\" text-anchor=\"middle\" {FONT}>MR</text>",
            CELL * 0.4,
            cy + 2.5
        );
    } else {
        for i in 0..chain {
            let _ = writeln!(
                svg,
                "<ellipse cx=\"{:.1}\" cy=\"{cy:.1}\" rx=\"{:.1}\" ry=\"{:.1}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.6\"/>",
                cx - half + i as f64 * CELL,
                CELL * 0.42,
                CELL * 0.22
            );
        }
    }
    // Symbols: slot k of a round of n sits at (k + ½)/n of the way round from 12 o'clock,
    // counter-clockwise, its top pointing away from the centre.
    let crowded = tracks
        .iter()
        .zip(&p.rounds)
        .any(|(t, round)| t.perimeter() / (round.count().max(1) as f64) < CELL);
    for (i, (round, &t)) in p.rounds.iter().zip(&tracks).enumerate() {
        let n = round.count().max(1) as f64;
        let slot_w = (t.perimeter() / n).min(CELL * 1.4);
        let mut slot = 0.0;
        for st in &round.stitches {
            let m = st.makes.max(1) as f64;
            let (x, y, rot) = t.at((slot + m / 2.0) / n * t.perimeter());
            symbol(
                &mut svg,
                st.kind,
                slot_w * m,
                CELL,
                &rgb(palette, st.colour),
                &format!("translate({:.1} {:.1}) rotate({rot:.2})", cx + x, cy + y),
            );
            slot += m;
        }
        if !crowded || (i + 1) % 5 == 0 || i == 0 {
            let _ = writeln!(
                svg,
                "<text x=\"{cx:.1}\" y=\"{:.1}\" font-size=\"9\" text-anchor=\"middle\" fill=\"#c00\" {FONT} paint-order=\"stroke\" stroke=\"#fff\" stroke-width=\"3\">{}</text>",
                cy - t.radius + 3.0,
                i + 1
            );
        }
    }
    // Where every round starts, and the direction of work (counter-clockwise).
    let _ = writeln!(
        svg,
        "<path d=\"M{cx:.1} {:.1}V{:.1}\" stroke=\"#c00\" stroke-dasharray=\"3 3\" stroke-width=\"1\" opacity=\"0.6\"/>",
        cy - tracks.first().map_or(CELL, |t| t.radius) + CELL * 0.5,
        cy - outer
    );
    let ar = outer - CELL * 0.3;
    let arrow = Track { half, radius: ar };
    let (x0, y0, _) = arrow.at(CELL * 0.6);
    let (x1, y1, _) = arrow.at(CELL * 0.6 + (half + ar * 0.4).min(4.0 * CELL));
    let _ = writeln!(
        svg,
        "<path d=\"M{:.1} {:.1}L{:.1} {:.1}\" stroke=\"#c00\" fill=\"none\" stroke-width=\"1.5\" marker-end=\"url(#arrow)\"/>",
        cx + x0,
        cy + y0,
        cx + x1,
        cy + y1
    );
    Body {
        svg,
        width: w.max(b.width),
        height: cy + h / 2.0 + 4.0,
    }
}

fn document(bodies: &[Body]) -> String {
    let margin = 20.0;
    let width = bodies.iter().map(|b| b.width).fold(0.0, f64::max) + 2.0 * margin;
    let height: f64 = bodies.iter().map(|b| b.height + margin).sum::<f64>() + margin;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\">"
    );
    out.push_str("<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"8\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0 0L10 5L0 10z\" fill=\"#c00\"/></marker></defs>\n");
    let _ = writeln!(
        out,
        "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>"
    );
    let mut y = margin;
    for b in bodies {
        let _ = writeln!(
            out,
            "<g transform=\"translate({margin} {y:.1})\" stroke-linecap=\"round\" stroke-linejoin=\"round\">"
        );
        out.push_str(&b.svg);
        out.push_str("</g>\n");
        y += b.height + margin;
    }
    out.push_str("</svg>\n");
    out
}

/// The horizontal diagram of one patch as a standalone SVG document.
pub fn rows_chart(p: &PatchPattern, palette: &[Yarn], terms: Terms) -> String {
    document(&[rows_body(p, palette, terms)])
}

/// The circular diagram of one patch as a standalone SVG document.
pub fn rounds_chart(p: &PatchPattern, palette: &[Yarn], terms: Terms) -> String {
    document(&[rounds_body(p, palette, terms)])
}

/// Every patch's two charts in one SVG document, one after the other.
pub fn chart_sheet(project: &Project, terms: Terms) -> String {
    let bodies: Vec<Body> = project
        .patches
        .iter()
        .flat_map(|p| {
            [
                rows_body(p, &project.palette, terms),
                rounds_body(p, &project.palette, terms),
            ]
        })
        .collect();
    document(&bodies)
}
