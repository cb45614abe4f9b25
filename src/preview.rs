//! A small software rasteriser for looking at a toy: flat-shaded triangles with a depth
//! buffer, seen from a turntable camera. Pure: positions in, pixels out. The front end draws
//! the pixels as half-block characters; tests and exports can write them as PNG.
//!
//! Hand-written because what is needed is tiny (orthographic view, per-vertex colour, a
//! highlight) and a GPU or a full renderer crate would be far heavier than the job.

use glam::{DMat3, DVec3};

/// Where the camera looks from: `yaw` turns the toy about the vertical axis, `pitch` tips it
/// towards the viewer (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub yaw: f64,
    pub pitch: f64,
}

impl Default for View {
    fn default() -> Self {
        View {
            yaw: 0.6,
            pitch: 0.25,
        }
    }
}

/// An RGB image, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Pixels {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<[u8; 3]>,
}

impl Pixels {
    pub fn get(&self, x: usize, y: usize) -> [u8; 3] {
        self.rgb[y * self.width + x]
    }
}

/// What to draw: triangles over `positions`, each vertex with a colour and, optionally, marked
/// as highlighted (drawn brighter, in a warm tint).
pub struct Scene<'a> {
    pub positions: &'a [DVec3],
    pub triangles: &'a [[u32; 3]],
    pub colours: &'a [[u8; 3]],
    pub highlight: &'a [bool],
}

pub const BACKGROUND: [u8; 3] = [24, 24, 28];

/// Renders `scene` into a `width` × `height` image (pixels assumed square), fitted to its
/// bounding sphere so that turning it never changes its size.
pub fn render(scene: &Scene, view: View, width: usize, height: usize) -> Pixels {
    let mut px = Pixels {
        width,
        height,
        rgb: vec![BACKGROUND; width * height],
    };
    let n = scene.positions.len();
    if width == 0 || height == 0 || n == 0 {
        return px;
    }
    let centre = scene.positions.iter().sum::<DVec3>() / n as f64;
    let radius = scene
        .positions
        .iter()
        .map(|p| p.distance(centre))
        .fold(0.0, f64::max)
        .max(1e-9);
    let rot = DMat3::from_rotation_x(view.pitch) * DMat3::from_rotation_y(view.yaw);
    let scale = 0.5 * (width.min(height) as f64) / radius * 0.95;
    let project = |p: DVec3| {
        let q = rot * (p - centre);
        DVec3::new(
            width as f64 * 0.5 + q.x * scale,
            height as f64 * 0.5 - q.y * scale,
            q.z,
        )
    };
    let screen: Vec<DVec3> = scene.positions.iter().map(|p| project(*p)).collect();
    let light = DVec3::new(-0.4, 0.6, 1.0).normalize();
    let mut depth = vec![f64::NEG_INFINITY; width * height];
    for t in scene.triangles {
        if t.iter().any(|&i| i as usize >= n) {
            continue;
        }
        let [a, b, c] = t.map(|i| screen[i as usize]);
        let world = t.map(|i| rot * scene.positions[i as usize]);
        let normal = (world[1] - world[0])
            .cross(world[2] - world[0])
            .normalize_or_zero();
        // Both sides lit: an open patch shows its inside as well.
        let shade = 0.35 + 0.65 * normal.dot(light).abs();
        let colour_of = |i: u32| {
            let base = scene
                .colours
                .get(i as usize)
                .copied()
                .unwrap_or([200, 200, 200]);
            let lit = base.map(|c| (f64::from(c) * shade).min(255.0));
            if scene.highlight.get(i as usize).copied().unwrap_or(false) {
                [
                    lit[0] * 0.4 + 255.0 * 0.6,
                    lit[1] * 0.4 + 200.0 * 0.6,
                    lit[2] * 0.4 + 40.0 * 0.6,
                ]
            } else {
                lit
            }
        };
        let cols = t.map(colour_of);
        fill_triangle(&mut px, &mut depth, [a, b, c], cols);
    }
    px
}

fn fill_triangle(px: &mut Pixels, depth: &mut [f64], v: [DVec3; 3], cols: [[f64; 3]; 3]) {
    let area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
    if area.abs() < 1e-12 {
        return;
    }
    let min_x = v
        .iter()
        .map(|p| p.x)
        .fold(f64::INFINITY, f64::min)
        .floor()
        .max(0.0) as usize;
    let max_x = (v
        .iter()
        .map(|p| p.x)
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil() as usize)
        .min(px.width);
    let min_y = v
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min)
        .floor()
        .max(0.0) as usize;
    let max_y = (v
        .iter()
        .map(|p| p.y)
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil() as usize)
        .min(px.height);
    for y in min_y..max_y {
        for x in min_x..max_x {
            let (sx, sy) = (x as f64 + 0.5, y as f64 + 0.5);
            let w0 = ((v[1].x - sx) * (v[2].y - sy) - (v[2].x - sx) * (v[1].y - sy)) / area;
            let w1 = ((v[2].x - sx) * (v[0].y - sy) - (v[0].x - sx) * (v[2].y - sy)) / area;
            let w2 = 1.0 - w0 - w1;
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let z = w0 * v[0].z + w1 * v[1].z + w2 * v[2].z;
            let i = y * px.width + x;
            if z <= depth[i] {
                continue;
            }
            depth[i] = z;
            // The colour of the nearest corner: stitches stay crisp instead of blurring.
            let k = if w0 >= w1 && w0 >= w2 {
                0
            } else if w1 >= w2 {
                1
            } else {
                2
            };
            px.rgb[i] = cols[k].map(|c| c.clamp(0.0, 255.0) as u8);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_facing_the_viewer_covers_the_middle() {
        let positions = [
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let scene = Scene {
            positions: &positions,
            triangles: &[[0, 1, 2]],
            colours: &[[255, 0, 0]; 3],
            highlight: &[],
        };
        let px = render(
            &scene,
            View {
                yaw: 0.0,
                pitch: 0.0,
            },
            40,
            40,
        );
        assert_ne!(px.get(20, 22), BACKGROUND);
        assert_eq!(px.get(1, 1), BACKGROUND);
        assert!(px.get(20, 22)[0] > px.get(20, 22)[1]);
    }
}
