//! The floor `knit3d generate` is measured against: `tobj` parsing the same OBJ (and, when a
//! PNG is named too, `image` decoding it), as a whole process. Used by `examples/speed.rs`.
//!
//! ```sh
//! cargo run --release --example parse_floor -- MODEL.obj [TEXTURE.png]
//! ```

use std::path::PathBuf;

fn main() {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let Some(obj) = args.first() else {
        eprintln!("usage: parse_floor MODEL.obj [TEXTURE.png]");
        std::process::exit(2);
    };
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    // Materials are not read: the floor is the geometry's parse (and the texture's decode).
    let (models, _) = tobj::load_obj(obj, &options).expect("tobj cannot read the OBJ");
    let triangles: usize = models.iter().map(|m| m.mesh.indices.len() / 3).sum();
    let mut pixels = 0u64;
    if let Some(png) = args.get(1) {
        let image = image::open(png)
            .expect("cannot decode the texture")
            .to_rgb8();
        pixels = u64::from(image.width()) * u64::from(image.height());
    }
    println!("{triangles} triangles, {pixels} texture pixels");
}
