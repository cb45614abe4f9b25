//! Writes the project's example models and their seam files to `patterns/`:
//!
//! ```text
//! cargo run --example make_patterns              # rewrite patterns/{teddy,ball}.{obj,seams.ron}
//! cargo run --example make_patterns -- --render DIR   # also write PNG previews to DIR
//! ```
//!
//! The models come from `knit3d::examples`; a test checks the committed files match it.

use std::path::{Path, PathBuf};

use glam::DVec3;
use knit3d::examples;
use knit3d::mesh::{Mesh, obj_string};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut render_dir: Option<PathBuf> = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--render" => render_dir = args.next().map(PathBuf::from),
            other => return Err(format!("unknown argument {other:?} (try --render DIR)").into()),
        }
    }
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns");
    std::fs::create_dir_all(&out)?;
    let teddy = examples::teddy();
    let ball = examples::ball();
    for (name, mesh, seams, about) in [
        (
            "teddy",
            &teddy,
            examples::teddy_seams(),
            examples::TEDDY_COMMENT,
        ),
        (
            "ball",
            &ball,
            examples::ball_seams(),
            examples::BALL_COMMENT,
        ),
    ] {
        std::fs::write(out.join(format!("{name}.obj")), obj_string(mesh, about))?;
        std::fs::write(out.join(format!("{name}.seams.ron")), seams)?;
        println!(
            "{name}: {} vertices, {} triangles",
            mesh.positions.len(),
            mesh.triangles.len()
        );
        if let Some(dir) = &render_dir {
            std::fs::create_dir_all(dir)?;
            let path = dir.join(format!("{name}.png"));
            render(mesh).save(&path)?;
            println!("  preview: {}", path.display());
        }
    }
    Ok(())
}

/// A quick preview: four orthographic views (front, left side, back, top) side by side, flat
/// shaded with the vertex colours. A z-buffer rasteriser is a few lines; no renderer crate needed.
fn render(mesh: &Mesh) -> image::RgbImage {
    let size = 400u32;
    let mut img = image::RgbImage::from_pixel(size * 4, size, image::Rgb([255, 255, 255]));
    let (lo, hi) = mesh.bounds();
    let centre = (lo + hi) * 0.5;
    let extent = (hi - lo).max_element() * 0.55;
    // (right, up, towards the viewer) for each view.
    let views = [
        (DVec3::X, DVec3::Y, DVec3::Z),
        (-DVec3::Z, DVec3::Y, DVec3::X),
        (-DVec3::X, DVec3::Y, -DVec3::Z),
        (DVec3::X, -DVec3::Z, DVec3::Y),
    ];
    let light = DVec3::new(0.4, 0.6, 1.0).normalize();
    for (k, (right, up, toward)) in views.into_iter().enumerate() {
        let mut depth = vec![f64::NEG_INFINITY; (size * size) as usize];
        let to_screen = |p: DVec3| {
            let d = p - centre;
            let s = size as f64 * 0.5;
            DVec3::new(
                s + d.dot(right) / extent * s,
                s - d.dot(up) / extent * s,
                d.dot(toward),
            )
        };
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let w = mesh.corners(t);
            let n = (w[1] - w[0]).cross(w[2] - w[0]).normalize_or_zero();
            let facing = n.dot(toward);
            if facing <= 0.0 {
                continue; // back face (also shows a wrongly oriented face as a hole)
            }
            let lam = 0.35 + 0.65 * n.dot(light_in(light, right, up, toward)).max(0.0);
            let colour = mesh
                .vertex_colour
                .as_ref()
                .map(|c| {
                    let c = tri.map(|v| c[v as usize]);
                    [0, 1, 2].map(|i| (c[0][i] + c[1][i] + c[2][i]) / 3.0)
                })
                .unwrap_or([0.8, 0.8, 0.85]);
            let s = w.map(to_screen);
            let (x0, x1) = (
                s.iter().map(|p| p.x).fold(f64::INFINITY, f64::min),
                s.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max),
            );
            let (y0, y1) = (
                s.iter().map(|p| p.y).fold(f64::INFINITY, f64::min),
                s.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max),
            );
            let area =
                (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
            if area.abs() < 1e-12 {
                continue;
            }
            for py in (y0.floor().max(0.0) as u32)..=(y1.ceil().min(size as f64 - 1.0) as u32) {
                for px in (x0.floor().max(0.0) as u32)..=(x1.ceil().min(size as f64 - 1.0) as u32) {
                    let (fx, fy) = (px as f64 + 0.5, py as f64 + 0.5);
                    let e =
                        |a: DVec3, b: DVec3| (b.x - a.x) * (fy - a.y) - (fx - a.x) * (b.y - a.y);
                    let (b0, b1, b2) = (
                        e(s[1], s[2]) / area,
                        e(s[2], s[0]) / area,
                        e(s[0], s[1]) / area,
                    );
                    if b0 < 0.0 || b1 < 0.0 || b2 < 0.0 {
                        continue;
                    }
                    let z = b0 * s[0].z + b1 * s[1].z + b2 * s[2].z;
                    let i = (py * size + px) as usize;
                    if z > depth[i] {
                        depth[i] = z;
                        let c = colour.map(|c| (c as f64 * lam * 255.0).clamp(0.0, 255.0) as u8);
                        img.put_pixel(k as u32 * size + px, py, image::Rgb(c));
                    }
                }
            }
        }
    }
    img
}

/// The light, fixed relative to the viewer.
fn light_in(l: DVec3, right: DVec3, up: DVec3, toward: DVec3) -> DVec3 {
    right * l.x + up * l.y + toward * l.z
}
