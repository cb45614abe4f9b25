//! The example projects committed in `patterns/` are what `generate` makes today, so the
//! README's main command opens an up-to-date pattern.

use std::path::Path;

use knit3d::pipeline::{self, Input};
use knit3d::project::Project;
use knit3d::settings::Settings;

fn check(name: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("patterns");
    let (model, seams) = (
        dir.join(format!("{name}.obj")),
        dir.join(format!("{name}.seams.ron")),
    );
    let input = Input {
        model: &model,
        seams: Some(&seams),
        settings: Settings::default(),
    };
    let (fresh, _) = pipeline::generate(&input, &mut |_| {}).unwrap();
    let committed = Project::load(&dir.join(format!("{name}.knit.ron"))).unwrap();
    let regenerate = format!(
        "patterns/{name}.knit.ron is out of date: run `cargo run --release -- generate patterns/{name}.obj --seams patterns/{name}.seams.ron -o patterns/{name}.knit.ron` from the repository root"
    );
    assert_eq!(committed.model.sha256, fresh.model.sha256, "{regenerate}");
    assert_eq!(committed.settings, fresh.settings, "{regenerate}");
    assert_eq!(committed.palette, fresh.palette, "{regenerate}");
    assert_eq!(committed.seams, fresh.seams, "{regenerate}");
    assert!(committed.patches == fresh.patches, "{regenerate}");
}

#[test]
fn the_teddy_project_is_up_to_date() {
    check("teddy");
}

#[test]
fn the_ball_project_is_up_to_date() {
    check("ball");
}
