//! How the chart looks on this terminal: 24-bit colour, 256 colours or none (`NO_COLOR`), and
//! Unicode or ASCII symbols.

use ratatui::style::Color;

use crate::pattern::StitchKind;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Colours {
    /// 24-bit colour (`COLORTERM=truecolor` or `24bit`).
    True,
    /// The xterm 256-colour palette: what every terminal over SSH can show.
    Palette256,
    /// No colour at all (`NO_COLOR` is set): made stitches are dim, the cursor reversed.
    None,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Look {
    pub colours: Colours,
    /// Draw `X V A` instead of `X V Λ`.
    pub ascii: bool,
}

impl Colours {
    /// What the environment asks for (https://no-color.org, COLORTERM).
    pub fn from_env() -> Colours {
        Colours::choose(
            std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty()),
            std::env::var("COLORTERM").ok().as_deref(),
        )
    }

    pub fn choose(no_color: bool, colorterm: Option<&str>) -> Colours {
        if no_color {
            Colours::None
        } else if matches!(colorterm, Some("truecolor" | "24bit")) {
            Colours::True
        } else {
            Colours::Palette256
        }
    }

    /// A yarn's colour as this terminal can show it; `None` without colour.
    pub fn yarn(self, rgb: [u8; 3]) -> Option<Color> {
        match self {
            Colours::True => Some(Color::Rgb(rgb[0], rgb[1], rgb[2])),
            Colours::Palette256 => Some(Color::Indexed(nearest_256(rgb))),
            Colours::None => None,
        }
    }
}

impl Look {
    pub fn symbol(self, kind: StitchKind) -> char {
        if self.ascii {
            kind.ascii_symbol()
        } else {
            kind.symbol()
        }
    }
}

/// Black or white, whichever reads better on `rgb`.
pub fn contrast(rgb: [u8; 3]) -> Color {
    let [r, g, b] = rgb.map(f32::from);
    if 0.299 * r + 0.587 * g + 0.114 * b > 140.0 {
        Color::Black
    } else {
        Color::White
    }
}

/// The nearest colour of the xterm 256-colour palette (the 6×6×6 cube and the grey ramp; the
/// first 16 are skipped because terminals redefine them). Hand-written: a dozen lines, and no
/// crate in the tree does exactly this.
pub fn nearest_256(rgb: [u8; 3]) -> u8 {
    const LEVELS: [u8; 6] = [0, 95, 135, 175, 215, 255];
    let level = |v: u8| {
        (0..6)
            .min_by_key(|&i| (i32::from(LEVELS[i]) - i32::from(v)).abs())
            .unwrap_or(0)
    };
    let [r, g, b] = rgb.map(level);
    let cube = [LEVELS[r], LEVELS[g], LEVELS[b]];
    let mean = (u32::from(rgb[0]) + u32::from(rgb[1]) + u32::from(rgb[2])) / 3;
    let grey_i = ((mean.saturating_sub(3)) / 10).min(23) as u8;
    let grey_v = 8 + 10 * grey_i;
    let dist = |c: [u8; 3]| -> i32 {
        (0..3)
            .map(|i| (i32::from(c[i]) - i32::from(rgb[i])).pow(2))
            .sum()
    };
    if dist([grey_v; 3]) < dist(cube) {
        232 + grey_i
    } else {
        16 + 36 * r as u8 + 6 * g as u8 + b as u8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn environment() {
        assert_eq!(Colours::choose(true, Some("truecolor")), Colours::None);
        assert_eq!(Colours::choose(false, Some("truecolor")), Colours::True);
        assert_eq!(Colours::choose(false, Some("24bit")), Colours::True);
        assert_eq!(Colours::choose(false, None), Colours::Palette256);
    }

    #[test]
    fn palette_256() {
        assert_eq!(nearest_256([255, 0, 0]), 196);
        assert_eq!(nearest_256([0, 0, 0]), 16);
        assert_eq!(nearest_256([255, 255, 255]), 231);
        assert_eq!(nearest_256([128, 128, 128]), 244);
        assert_eq!(Colours::None.yarn([1, 2, 3]), None);
    }

    #[test]
    fn symbols() {
        let unicode = Look {
            colours: Colours::None,
            ascii: false,
        };
        let ascii = Look {
            ascii: true,
            ..unicode
        };
        assert_eq!(unicode.symbol(StitchKind::Dec), 'Λ');
        assert_eq!(ascii.symbol(StitchKind::Dec), 'A');
        assert_eq!(ascii.symbol(StitchKind::Inc), 'V');
    }
}
