//! Wrapping the real patches of the example teddy and ball (cut along their seam files, at
//! 150 mm with 5 mm stitches): rows a row height apart, the surface covered, in one piece.

mod support;

use knit3d::mesh::Mesh;
use knit3d::segment::Patch;
use knit3d::settings::Settings;
use knit3d::wrap::{Centre, wrap_pieces};
use knit3d::{examples, seams, segment};

fn patches(mut mesh: Mesh, seam_text: &str) -> Vec<Patch> {
    let (lo, hi) = mesh.bounds();
    let mm = 150.0 / (hi - lo).max_element();
    mesh.scale(mm);
    let seams = seams::parse(seam_text, std::path::Path::new("example.seams.ron"))
        .unwrap()
        .scaled(mm);
    segment::segment(&mesh, Some(&seams))
        .unwrap()
        .patches
        .into_iter()
        .filter(|p| p.topology.is_workable())
        .collect()
}

fn check(patches: &[Patch]) {
    let settings = Settings::default();
    let h = settings.row_height_mm;
    assert!(!patches.is_empty());
    for patch in patches {
        let mut pieces = wrap_pieces(patch, settings.row_height_mm, settings.stitch_width_mm);
        let name = &patch.name;
        assert_eq!(pieces.len(), 1, "{name}: the rounds split");
        let c = pieces.remove(0).contours;
        assert!(c.warnings.is_empty(), "{name}: {:?}", c.warnings);
        assert!(!c.loops.is_empty(), "{name}");
        // Rows a row height apart (a few percent off only where the mesh is coarser than the
        // refinement, or the interpolation along a fold).
        let mut off = 0;
        let mut total = 0;
        for k in 0..c.loops.len() - 1 {
            assert!(c.loops[k + 1].len() >= 3, "{name}: loop {}", k + 1);
            for p in &c.loops[k + 1] {
                let d = support::distance_to_loop(*p, &c.loops[k]);
                total += 1;
                if (d - h).abs() > 0.05 * h {
                    off += 1;
                }
                assert!(
                    (d - h).abs() < 0.25 * h,
                    "{name}: loop {} is {d:.2} from loop {k}",
                    k + 1
                );
            }
        }
        assert!(
            off * 100 <= total,
            "{name}: {off} of {total} points off by more than 5%"
        );
        // Every vertex within about a row of a contour or the centre.
        let centre = match &c.centre {
            Centre::Point(p) => vec![*p],
            Centre::Chain(ps) => ps.clone(),
        };
        for p in &patch.positions {
            let d = c
                .loops
                .iter()
                .map(|l| support::distance_to_loop(*p, l))
                .chain(centre.iter().map(|q| q.distance(*p)))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= 1.1 * h,
                "{name}: vertex {p} is {d:.2} from every contour"
            );
        }
    }
}

#[test]
fn teddy_patches_wrap_into_even_rows() {
    check(&patches(examples::teddy(), &examples::teddy_seams()));
}

#[test]
fn ball_patches_wrap_into_even_rows() {
    check(&patches(examples::ball(), &examples::ball_seams()));
}
