//! Writes the project's example models and their seam files to `patterns/`:
//!
//! ```text
//! cargo run --example make_patterns              # rewrite patterns/{teddy,ball}.{obj,seams.ron}
//! cargo run --example make_patterns -- --render DIR   # also write PNG previews to DIR
//! ```
//!
//! The models come from `knit3d::examples`; a test checks the committed files match it.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

use knit3d::examples;
use knit3d::mesh::{Mesh, obj_string};
use knit3d::preview;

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

/// A quick preview with `knit3d::preview`: four views side by side (front, the bear's left side,
/// back, three-quarter from above).
fn render(mesh: &Mesh) -> image::RgbImage {
    let size = 400;
    let colours: Vec<[u8; 3]> = match &mesh.vertex_colour {
        Some(c) => c
            .iter()
            .map(|c| c.map(|x| (x * 255.0).round() as u8))
            .collect(),
        None => vec![[200, 200, 215]; mesh.positions.len()],
    };
    let highlight = vec![false; mesh.positions.len()];
    let scene = preview::Scene {
        positions: &mesh.positions,
        triangles: &mesh.triangles,
        colours: &colours,
        highlight: &highlight,
    };
    let views = [(0.0, 0.0), (FRAC_PI_2, 0.0), (PI, 0.0), (0.6, 0.6)];
    let mut img = image::RgbImage::new(size as u32 * views.len() as u32, size as u32);
    for (k, (yaw, pitch)) in views.into_iter().enumerate() {
        let px = preview::render(&scene, preview::View { yaw, pitch }, size, size);
        for y in 0..size {
            for x in 0..size {
                img.put_pixel((k * size + x) as u32, y as u32, image::Rgb(px.get(x, y)));
            }
        }
    }
    img
}
