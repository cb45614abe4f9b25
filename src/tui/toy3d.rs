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
    /// The toy, then (for a big toy) coarser versions of it, every other round with its
    /// stitches in pairs as the simulation's coarse levels: a terminal view has a few thousand
    /// pixels, and drawing a 58k-stitch toy's every triangle into them took 12 ms a frame.
    levels: Vec<Level>,
    /// The pieces lie apart (an imported pattern: nothing says where they are sewn), so the
    /// view shows the cursor's piece on its own, as big as the view.
    apart: bool,
}

/// The toy at one level of detail.
struct Level {
    skin: Skin,
    positions: Vec<DVec3>,
    colours: Vec<[u8; 3]>,
    /// Per patch, per round: the skin vertex of the round's first stitch.
    round_first: Vec<Vec<usize>>,
    /// Per patch, per round of the project: the round of this level that stands for it.
    round_of: Vec<Vec<usize>>,
}

/// Levels of more stitches than this get a coarser one.
const DETAIL_ABOVE: usize = 4000;

impl Level {
    fn new(
        project: &Project,
        skin: Skin,
        positions: Vec<DVec3>,
        round_of: Vec<Vec<usize>>,
    ) -> Level {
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
        Level {
            skin,
            positions,
            colours,
            round_first,
            round_of,
        }
    }

    /// The next coarser level ([`sim::coarser`]: every other round, the last kept, stitches
    /// in pairs), each stitch where the first of its pair is, or `None` if there is none.
    fn coarser(&self, project: &Project) -> Option<(Project, Level)> {
        let coarse = sim::coarser(project)?;
        let skin = sim::skin(&coarse);
        let helpers = &self.positions[self.skin.stitches..];
        if skin.positions.len() - skin.stitches != helpers.len() {
            return None;
        }
        let mut positions = Vec::with_capacity(skin.positions.len());
        let mut round_of = Vec::new();
        let mut first = 0;
        for (p, patch) in project.patches.iter().enumerate() {
            let last = patch.rounds.len().saturating_sub(1);
            for (k, round) in patch.rounds.iter().enumerate() {
                if (last - k) % 2 == 0 {
                    positions.extend(
                        self.positions[first..first + round.stitches.len()]
                            .iter()
                            .step_by(2),
                    );
                }
                first += round.stitches.len();
            }
            // A round left out is stood for by the kept one after it.
            let kept = |k: usize| (k + (last - k) % 2 - last % 2) / 2;
            round_of.push(self.round_of[p].iter().map(|&k| kept(k)).collect());
        }
        if positions.len() != skin.stitches {
            return None;
        }
        positions.extend_from_slice(helpers);
        let level = Level::new(&coarse, skin, positions, round_of);
        Some((coarse, level))
    }
}

impl Toy3d {
    pub fn new(project: &Project) -> Toy3d {
        let (skin, positions, _) = sim::settle(project, &SimSettings::default());
        let round_of = project
            .patches
            .iter()
            .map(|p| (0..p.rounds.len()).collect())
            .collect();
        let mut levels = vec![Level::new(project, skin, positions, round_of)];
        let mut finer: Option<Project> = None;
        while let Some(level) = levels.last().filter(|l| l.skin.stitches > DETAIL_ABOVE) {
            let Some((coarse, next)) = level.coarser(finer.as_ref().unwrap_or(project)) else {
                break;
            };
            levels.push(next);
            finer = Some(coarse);
        }
        Toy3d {
            levels,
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
        // A terminal cell is about twice as tall as it is wide: two pixels per cell are square.
        let (w, h) = (area.width as usize, area.height as usize * 2);
        // The coarsest level with a stitch for every two pixels (the toy itself if none has).
        let level = self
            .levels
            .iter()
            .rev()
            .find(|l| l.skin.stitches >= w * h / 2)
            .unwrap_or(&self.levels[0]);
        let mut marked = vec![false; level.positions.len()];
        let round = level
            .round_of
            .get(highlight.0)
            .and_then(|r| r.get(highlight.1));
        let firsts = level.round_first.get(highlight.0);
        if let Some(&start) = round.and_then(|&r| firsts.and_then(|f| f.get(r))) {
            let end = round
                .and_then(|&r| firsts.and_then(|f| f.get(r + 1)))
                .or_else(|| {
                    level
                        .round_first
                        .get(highlight.0 + 1)
                        .and_then(|f| f.first())
                })
                .copied()
                .unwrap_or(level.skin.stitches);
            marked[start..end].iter_mut().for_each(|m| *m = true);
        }
        let piece;
        let scene = if self.apart {
            piece = level.piece(highlight.0 as u32, &marked);
            Scene {
                positions: &piece.0,
                triangles: &piece.1,
                colours: &piece.2,
                highlight: &piece.3,
            }
        } else {
            Scene {
                positions: &level.positions,
                triangles: &level.skin.triangles,
                colours: &level.colours,
                highlight: &marked,
            }
        };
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

impl Level {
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

    #[test]
    fn a_big_toy_is_drawn_from_a_coarser_level_that_looks_the_same() {
        let mut project = samples::large_project(12_000);
        project.model.faces = 12;
        let mut toy = Toy3d::new(&project);
        assert!(toy.levels.len() > 1, "a coarser level for 12k stitches");
        assert!(
            toy.levels
                .iter()
                .skip(1)
                .all(|l| l.skin.stitches < project.stitch_count() / 3)
        );
        let area = Rect::new(0, 0, 40, 20);
        let round = (0, project.patches[0].rounds.len() / 2);
        let draw = |toy: &Toy3d| {
            let mut buf = Buffer::empty(area);
            toy.draw(&mut buf, area, View::default(), round, Colours::True);
            buf
        };
        let coarse = draw(&toy);
        let coarse_level = toy.levels.remove(1);
        toy.levels.truncate(1);
        let fine = draw(&toy);
        let cells = |buf: &Buffer| -> Vec<bool> {
            let on = |c: Color| c != Color::Rgb(24, 24, 28);
            buf.content.iter().map(|c| on(c.fg) || on(c.bg)).collect()
        };
        let (coarse_cells, fine_cells) = (cells(&coarse), cells(&fine));
        let same = coarse_cells
            .iter()
            .zip(&fine_cells)
            .filter(|(a, b)| a == b)
            .count();
        assert!(
            same * 100 >= 97 * fine_cells.len(),
            "silhouettes: {same} of {} cells agree",
            fine_cells.len()
        );
        // Every round of the pattern is lit where it is: the coarse round standing for it lies
        // within a row of it on the stuffed toy.
        let (fine, coarse) = (&toy.levels[0], &coarse_level);
        let mean = |l: &Level, r: usize| {
            let (a, b) = (l.round_first[0][r], l.round_first[0].get(r + 1).copied());
            let pts = &l.positions[a..b.unwrap_or(l.skin.stitches)];
            pts.iter().sum::<DVec3>() / pts.len() as f64
        };
        for r in 0..project.patches[0].rounds.len() {
            let d = mean(fine, r).distance(mean(coarse, coarse.round_of[0][r]));
            assert!(
                d <= 1.5 * project.settings.row_height_mm,
                "round {}: {d} mm",
                r + 1
            );
        }
    }
}
