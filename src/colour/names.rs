//! Yarn colour names: what a crocheter would ask for in a shop, both ways (a seam file's
//! `"#rrggbb"` or name to RGB, and an RGB to its nearest name).

use super::palette::{d2, lab_of};

/// The yarn of a model that has no paint at all.
pub const DEFAULT_YARN: [u8; 3] = [250, 240, 228];

/// Common yarn colour names and a typical yarn of that name. Names are what a crocheter would
/// ask for in a shop; the RGB values are typical acrylic/cotton amigurumi yarns, not web colours
/// ("cream" is a warm off-white, "pink" a soft baby pink).
pub const NAMES: &[(&str, [u8; 3])] = &[
    ("white", [255, 255, 255]),
    ("cream", DEFAULT_YARN),
    ("beige", [225, 205, 175]),
    ("tan", [205, 170, 125]),
    ("light brown", [170, 120, 80]),
    ("brown", [130, 80, 45]),
    ("dark brown", [75, 45, 25]),
    ("black", [20, 20, 20]),
    ("dark grey", [65, 65, 65]),
    ("grey", [128, 128, 128]),
    ("light grey", [190, 190, 190]),
    ("pink", [250, 195, 185]),
    ("dark pink", [220, 90, 140]),
    ("red", [200, 30, 35]),
    ("burgundy", [120, 20, 35]),
    ("orange", [240, 130, 30]),
    ("yellow", [250, 215, 50]),
    ("light yellow", [250, 240, 160]),
    ("light green", [150, 210, 120]),
    ("green", [50, 150, 60]),
    ("dark green", [25, 80, 40]),
    ("teal", [0, 128, 128]),
    ("light blue", [150, 200, 235]),
    ("blue", [30, 60, 200]),
    ("navy", [25, 35, 85]),
    ("lilac", [195, 160, 215]),
    ("purple", [110, 50, 140]),
];

/// Reads `"#rrggbb"` (or `"rrggbb"`, `"#rgb"`) or a colour name from [`NAMES`]
/// (case-insensitive; "gray" = "grey"; `_` and `-` may stand for spaces).
pub fn parse_colour(text: &str) -> Option<[u8; 3]> {
    let t = text.trim();
    let hex = t.strip_prefix('#').unwrap_or(t);
    let digits = |s: &str| u8::from_str_radix(s, 16).ok();
    if hex.chars().all(|c| c.is_ascii_hexdigit()) {
        match hex.len() {
            6 => {
                return Some([
                    digits(&hex[0..2])?,
                    digits(&hex[2..4])?,
                    digits(&hex[4..6])?,
                ]);
            }
            3 => {
                let d = |i: usize| digits(&hex[i..i + 1]).map(|v| v * 17);
                return Some([d(0)?, d(1)?, d(2)?]);
            }
            _ => {}
        }
    }
    let name = t
        .to_ascii_lowercase()
        .replace(['_', '-'], " ")
        .replace("gray", "grey");
    let name = name.split_whitespace().collect::<Vec<_>>().join(" ");
    NAMES.iter().find(|(n, _)| *n == name).map(|(_, rgb)| *rgb)
}

/// The nearest common colour name to `rgb` (CIELAB distance).
pub fn name_of(rgb: [u8; 3]) -> &'static str {
    nearest_names(rgb)[0]
}

/// Every name of [`NAMES`], nearest to `rgb` first.
pub(super) fn nearest_names(rgb: [u8; 3]) -> Vec<&'static str> {
    let target = lab_of(rgb);
    let mut names: Vec<(f32, &'static str)> = NAMES
        .iter()
        .map(|(n, c)| (d2(target, lab_of(*c)), *n))
        .collect();
    names.sort_by(|a, b| a.0.total_cmp(&b.0));
    names.into_iter().map(|(_, n)| n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_hex_and_names() {
        assert_eq!(parse_colour("#8b5a2b"), Some([0x8b, 0x5a, 0x2b]));
        assert_eq!(parse_colour("ff0000"), Some([255, 0, 0]));
        assert_eq!(parse_colour("#fff"), Some([255, 255, 255]));
        assert_eq!(parse_colour("Dark_Gray"), parse_colour("dark grey"));
        assert!(parse_colour("dark grey").is_some());
        assert_eq!(parse_colour("#12345"), None);
        assert_eq!(parse_colour("chartreuse-ish"), None);
        assert_eq!(parse_colour(""), None);
    }

    #[test]
    fn names_round_trip_and_are_distinct() {
        for (name, rgb) in NAMES {
            assert_eq!(name_of(*rgb), *name);
        }
        assert_eq!(name_of([255, 0, 0]), "red");
        assert_eq!(name_of([0, 0, 255]), "blue");
        assert_eq!(name_of([0, 0, 0]), "black");
    }
}
