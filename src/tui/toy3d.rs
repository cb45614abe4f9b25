//! The 3D view of the stuffed toy: the simulated shape, coloured by yarn, drawn with half-block
//! characters (two square pixels per cell), with the round under the cursor highlighted so the
//! crocheter sees where on the toy they are.

use glam::DVec3;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;

use crate::preview::{self, Scene, View};
use crate::project::Project;
use crate::sim::{self, SimSettings, Skin};
use crate::tui::style::Colours;

/// The stuffed toy, simulated once when the view is first opened.
pub struct Toy3d {
    skin: Skin,
    positions: Vec<DVec3>,
    colours: Vec<[u8; 3]>,
    /// Per patch, per round: the skin vertex of the round's first stitch.
    round_first: Vec<Vec<usize>>,
    /// The pieces lie apart (an imported pattern: nothing says where they are sewn), so the
    /// view shows the cursor's piece on its own, as big as the view.
    apart: bool,
}

impl Toy3d {
    pub fn new(project: &Project) -> Toy3d {
        let (skin, positions, _) = sim::settle(project, &SimSettings::default());
        let fallback = [200, 200, 200];
        let mut colours = Vec::with_capacity(skin.positions.len());
        let mut round_first = Vec::new();
        for patch in &project.patches {
            let mut firsts = Vec::new();
            for round in &patch.rounds {
                firsts.push(colours.len());
                colours.extend(round.stitches.iter().map(|s| {
                    project
                        .palette
                        .get(s.colour as usize)
                        .map_or(fallback, |y| y.rgb)
                }));
            }
            round_first.push(firsts);
        }
        // Helper vertices (magic ring centres, chains) take their patch's first yarn.
        for v in colours.len()..skin.positions.len() {
            let patch = skin.vertex_patch[v] as usize;
            let first = project.patches[patch]
                .rounds
                .first()
                .and_then(|r| r.stitches.first())
                .and_then(|s| project.palette.get(s.colour as usize));
            colours.push(first.map_or(fallback, |y| y.rgb));
        }
        Toy3d {
            skin,
            positions,
            colours,
            round_first,
            apart: project.is_imported() && project.seams.is_empty() && project.patches.len() > 1,
        }
    }

    /// Draws the toy into `area` of `buf`, seen from `view`, with `(patch, round)` highlighted.
    pub fn draw(
        &self,
        buf: &mut Buffer,
        area: Rect,
        view: View,
        highlight: (usize, usize),
        colours: Colours,
    ) {
        let mut marked = vec![false; self.positions.len()];
        let firsts = self.round_first.get(highlight.0);
        if let Some(&start) = firsts.and_then(|f| f.get(highlight.1)) {
            let end = firsts
                .and_then(|f| f.get(highlight.1 + 1))
                .or_else(|| {
                    self.round_first
                        .get(highlight.0 + 1)
                        .and_then(|f| f.first())
                })
                .copied()
                .unwrap_or(self.skin.stitches);
            marked[start..end].iter_mut().for_each(|m| *m = true);
        }
        let piece;
        let scene = if self.apart {
            piece = self.piece(highlight.0 as u32, &marked);
            Scene {
                positions: &piece.0,
                triangles: &piece.1,
                colours: &piece.2,
                highlight: &piece.3,
            }
        } else {
            Scene {
                positions: &self.positions,
                triangles: &self.skin.triangles,
                colours: &self.colours,
                highlight: &marked,
            }
        };
        // A terminal cell is about twice as tall as it is wide: two pixels per cell are square.
        let (w, h) = (area.width as usize, area.height as usize * 2);
        let px = preview::render(&scene, view, w, h);
        for y in 0..area.height {
            for x in 0..area.width {
                let (top, bottom) = (
                    px.get(x as usize, 2 * y as usize),
                    px.get(x as usize, 2 * y as usize + 1),
                );
                let cell = &mut buf[(area.x + x, area.y + y)];
                match (colours.yarn(top), colours.yarn(bottom)) {
                    (Some(fg), Some(bg)) => {
                        cell.set_symbol("▀").set_fg(fg).set_bg(bg);
                    }
                    _ => {
                        // Without colour: a silhouette, shaded by brightness.
                        let lum =
                            |p: [u8; 3]| (u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])) / 3;
                        let on = |p| p != preview::BACKGROUND && lum(p) > 0;
                        let symbol = match (on(top), on(bottom)) {
                            (true, true) => {
                                if marked_pixel(top) || marked_pixel(bottom) {
                                    "█"
                                } else {
                                    "▓"
                                }
                            }
                            (true, false) => "▀",
                            (false, true) => "▄",
                            (false, false) => " ",
                        };
                        cell.set_symbol(symbol)
                            .set_fg(Color::Reset)
                            .set_bg(Color::Reset);
                    }
                }
            }
        }
    }
}

impl Toy3d {
    /// The vertices, triangles, colours and highlight of patch `patch` alone.
    #[allow(clippy::type_complexity)]
    fn piece(
        &self,
        patch: u32,
        marked: &[bool],
    ) -> (Vec<DVec3>, Vec<[u32; 3]>, Vec<[u8; 3]>, Vec<bool>) {
        let mut index = vec![u32::MAX; self.positions.len()];
        let (mut positions, mut colours, mut highlight) = (Vec::new(), Vec::new(), Vec::new());
        for (v, &p) in self.skin.vertex_patch.iter().enumerate() {
            if p == patch && v < self.positions.len() {
                index[v] = positions.len() as u32;
                positions.push(self.positions[v]);
                colours.push(self.colours[v]);
                highlight.push(marked[v]);
            }
        }
        let triangles = self
            .skin
            .triangles
            .iter()
            .filter_map(|t| {
                let t = t.map(|v| index[v as usize]);
                t.iter().all(|&v| v != u32::MAX).then_some(t)
            })
            .collect();
        (positions, triangles, colours, highlight)
    }
}

/// The highlight tint is warm and bright: tell it apart without colour.
fn marked_pixel(p: [u8; 3]) -> bool {
    p[0] > 200 && p[1] > 150 && p[2] < 120
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::samples;

    #[test]
    fn the_stuffed_toy_fills_the_middle_and_the_cursor_round_stands_out() {
        let mut project = samples::ball_project();
        // Made from a model: the whole toy (an imported pattern's pieces are shown one by one).
        project.model.faces = 12;
        let toy = Toy3d::new(&project);
        let area = Rect::new(0, 0, 40, 20);
        let mut plain = Buffer::empty(area);
        toy.draw(
            &mut plain,
            area,
            View::default(),
            (usize::MAX, 0),
            Colours::True,
        );
        let centre = &plain[(20, 10)];
        assert_eq!(centre.symbol(), "▀");
        assert_ne!(
            centre.fg,
            Color::Rgb(24, 24, 28),
            "the toy should cover the centre"
        );
        let mut lit = Buffer::empty(area);
        toy.draw(
            &mut lit,
            area,
            View::default(),
            (0, project.patches[0].rounds.len() / 2),
            Colours::True,
        );
        assert_ne!(plain, lit, "highlighting a round changes the picture");
    }
}
