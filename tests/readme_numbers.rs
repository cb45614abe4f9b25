//! The README's numbers are the ones the code gives today.
//!
//! Every number in README.md that the code produces deterministically (pattern counts, yarn,
//! colour changes, times, pieces, coverage, fidelity, example output) sits in a generated
//! block, between `<!-- generated: NAME -->` and `<!-- end -->` (inline in a sentence, or
//! around whole lines). This test makes each block from the code and fails, naming the stale
//! block with a diff, when the README says something else. To regenerate them all:
//!
//! ```sh
//! KNIT3D_BLESS=1 cargo test --release --test readme_numbers
//! ```
//!
//! and review `git diff README.md`. Blocks that need the public models (Spot, the Bunny, the
//! Teapot, Suzanne) are skipped, saying so, when the models are not there (`tests/support`),
//! and left as they are. Timings are not here: they depend on the machine (the speed tables
//! come from `examples/speed.rs` and say when and where they were measured).

mod support;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use knit3d::export::{TextFormat, written_pattern};
use knit3d::pattern::Terms;
use knit3d::pipeline::{self, Input};
use knit3d::project::{Deviation, Project};
use knit3d::settings::{ColourWork, Scale, Settings};

use support::{coverage::project_coverage, repo};

const OPEN: &str = "<!-- generated: ";
const CLOSE: &str = "<!-- end -->";
const BLESS: &str = "KNIT3D_BLESS=1 cargo test --release --test readme_numbers";

/// A generator: the block's text, or None when a model it needs is missing (skipped).
type Make = fn() -> Option<String>;

/// Every generated block of the README, by name.
fn generators() -> BTreeMap<&'static str, Make> {
    let list: &[(&str, Make)] = &[
        ("teddy-generate", teddy_generate),
        ("teddy-print-head", teddy_print_head),
        ("teddy-simulate", teddy_simulate),
        ("teddy-colour-changes", || {
            Some(estimate(teddy()).totals.colour_changes.to_string())
        }),
        ("teddy-face", teddy_face),
        ("teddy-mesh", || Some(obj_counts("patterns/teddy.obj"))),
        ("ball-mesh", || Some(obj_counts("patterns/ball.obj"))),
        ("ball-opening", || {
            let ball = ball();
            let last = ball.patches[0].rounds.last().map_or(0, |r| r.count());
            Some(last.to_string())
        }),
        ("yarn-rate", || {
            let per_stitch = knit3d::yarn::cm_per_stitch(&Settings::default());
            // Per cm² of fabric: the default stitch is 5 mm × 5 mm, a quarter of a cm².
            let s = Settings::default();
            let area = s.stitch_width_mm * s.row_height_mm / 100.0;
            Some(format!(
                "≈ {:.1} cm of yarn per cm² of fabric ({per_stitch:.1} cm at {} mm × {} mm",
                per_stitch / area,
                s.stitch_width_mm,
                s.row_height_mm
            ))
        }),
        ("bunny-largest-patch", || {
            let p = public("stanford-bunny/stanford-bunny.obj", Some("bunny.seams.ron"))?;
            let most = p.patches.iter().map(|q| q.stitch_count()).max()?;
            Some(format!("{most} stitches"))
        }),
        ("twins", twins),
        ("teddy-arm-assembly", || {
            let text = written_pattern(teddy(), Terms::Us, TextFormat::Text);
            let line = text
                .lines()
                .find(|l| l.starts_with("- Pin the last round of the left arm"))
                .expect("the left arm's assembly step");
            let from = line.find("onto the body").expect("onto the body");
            let to = line.find(" (counting").unwrap_or(line.len());
            Some(format!(
                "pin the last round of the left arm {}",
                &line[from..to]
            ))
        }),
        ("closed-ball", closed_ball),
        ("torus-seam", torus_seam),
        ("coverage-seams", coverage_seams),
        ("fidelity", fidelity_table),
        ("auto-spot", || auto_cut("spot/spot.obj")),
        ("auto-bunny", || {
            auto_cut("stanford-bunny/stanford-bunny.obj")
        }),
        ("auto-suzanne", || {
            let model = support::model("suzanne/suzanne.obj")?;
            let p = generate(&model, None, Settings::default());
            Some(percent(covered(&model, &p)))
        }),
        ("import-ball", || Some(imported_size("ball.txt"))),
        ("import-head", || Some(imported_size("head.txt"))),
        ("import-arm", || Some(imported_size("tube.txt"))),
        ("import-disk", || {
            let mut e = extents("disk.txt");
            e.sort_by(f64::total_cmp);
            Some(format!("{:.1} cm across and {:.1} cm thick", e[2], e[0]))
        }),
        ("colour-plan-spot", colour_plan_spot),
    ];
    list.iter().copied().collect()
}

// ---------------------------------------------------------------------------------------------
// The projects, each generated once per run.

fn generate(model: &Path, seams: Option<&Path>, settings: Settings) -> Project {
    let input = Input {
        model,
        seams,
        settings,
    };
    pipeline::generate(&input, &mut |_| {})
        .unwrap_or_else(|e| panic!("{}: {e}", model.display()))
        .0
}

/// An example model of `patterns/` with its seam file.
fn example(name: &str) -> Project {
    generate(
        &repo(&format!("patterns/{name}.obj")),
        Some(&repo(&format!("patterns/{name}.seams.ron"))),
        Settings::default(),
    )
}

fn teddy() -> &'static Project {
    static P: OnceLock<Project> = OnceLock::new();
    P.get_or_init(|| example("teddy"))
}

fn ball() -> &'static Project {
    static P: OnceLock<Project> = OnceLock::new();
    P.get_or_init(|| example("ball"))
}

/// A public model with its seam file in `tests/fixtures/` (None: skipped, said on stderr).
fn public(model: &str, seams: Option<&str>) -> Option<Project> {
    let path = support::model(model)?;
    let seams = seams.map(support::fixture);
    Some(generate(&path, seams.as_deref(), Settings::default()))
}

fn estimate(p: &Project) -> knit3d::yarn::YarnEstimate {
    knit3d::yarn::estimate(p)
}

/// "5198 vertices, 10392 triangles" of an OBJ of this repository (every face a triangle).
fn obj_counts(relative: &str) -> String {
    let text = std::fs::read_to_string(repo(relative)).unwrap();
    let count = |tag: &str| text.lines().filter(|l| l.starts_with(tag)).count();
    format!("{} vertices, {} triangles", count("v "), count("f "))
}

// ---------------------------------------------------------------------------------------------
// The blocks.

/// `knit3d generate` of the teddy as it prints, the machine's stage timings left out.
fn teddy_generate() -> Option<String> {
    let dir = scratch("generate");
    let out = dir.join("teddy.knit.ron");
    let run = Command::new(env!("CARGO_BIN_EXE_knit3d"))
        .current_dir(repo(""))
        .args([
            "generate",
            "patterns/teddy.obj",
            "--seams",
            "patterns/teddy.seams.ron",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{run:?}");
    let text = String::from_utf8(run.stdout).unwrap();
    let mut lines = vec![
        "$ knit3d generate patterns/teddy.obj --seams patterns/teddy.seams.ron -o teddy.knit.ron"
            .to_string(),
    ];
    let mut in_stages = false;
    for line in text.lines() {
        if line.starts_with("stage ") {
            in_stages = true;
            lines.push("(then the seconds each stage took on this machine)".into());
            continue;
        }
        if in_stages && !line.starts_with("wrote ") {
            continue;
        }
        if line.starts_with("wrote ") {
            lines.push("wrote teddy.knit.ron".into());
            continue;
        }
        lines.push(line.trim_end().to_string());
    }
    let _ = std::fs::remove_dir_all(&dir);
    Some(fenced(&lines.join("\n")))
}

/// `knit3d simulate` of the committed teddy as it prints, its milliseconds left out.
fn teddy_simulate() -> Option<String> {
    let dir = scratch("simulate");
    let project = dir.join("teddy.knit.ron");
    std::fs::copy(repo("patterns/teddy.knit.ron"), &project).unwrap();
    // From the checkout, where the project's model (`patterns/teddy.obj`) is.
    let run = Command::new(env!("CARGO_BIN_EXE_knit3d"))
        .current_dir(repo(""))
        .arg("simulate")
        .arg(&project)
        .output()
        .unwrap();
    assert!(run.status.success(), "{run:?}");
    let text = String::from_utf8(run.stdout).unwrap();
    let mut lines = vec!["$ knit3d simulate patterns/teddy.knit.ron".to_string()];
    for line in text.lines() {
        let line = match line.split_once(" steps, ") {
            Some((steps, _ms)) if line.starts_with("stuffed in ") => format!("{steps} steps"),
            _ => line.replace(&project.display().to_string(), "patterns/teddy.knit.ron"),
        };
        lines.push(line.trim_end().to_string());
    }
    let _ = std::fs::remove_dir_all(&dir);
    Some(fenced(&lines.join("\n")))
}

/// The teddy's head as `knit3d print` writes it.
fn teddy_print_head() -> Option<String> {
    let text = written_pattern(teddy(), Terms::Us, TextFormat::Text);
    let from = text.find("\nHead (make 1)").expect("the head's heading") + 1;
    let to = text[from..]
        .find("\n\n\n")
        .or_else(|| text[from..].find("\n\nEars"))
        .map_or(text.len(), |i| from + i);
    Some(fenced(&format!(
        "$ knit3d print patterns/teddy.knit.ron\n…\n{}\n…",
        text[from..to].trim_end()
    )))
}

/// "6 mm eyes between Rnd 8 and 9 of the head, 5 sts apart, and a 12 × 9 mm satin-stitch nose
/// on Rnd 3 of the muzzle".
fn teddy_face() -> Option<String> {
    let face = &teddy().face;
    let [a, b] = face.eyes.as_slice() else {
        panic!("the teddy has a pair of eyes: {:?}", face.eyes)
    };
    let mut s = format!(
        "{} mm eyes between Rnd {} and {} of the {}, {} sts apart",
        a.size_mm,
        a.round,
        a.round + 1,
        a.patch,
        a.stitch.abs_diff(b.stitch)
    );
    for e in &face.embroidery {
        let stitch = format!("{:?}", e.stitch).to_lowercase();
        let _ = write!(
            s,
            ", and a {:.0} × {:.0} mm {stitch}-stitch {} on Rnd {} of the {}",
            e.size_mm[0], e.size_mm[1], e.what, e.centre[0], e.patch
        );
    }
    Some(s)
}

/// "3 "make 2", Spot's … 4": pieces printed as twins.
fn twins() -> Option<String> {
    let pairs = |p: &Project| {
        let text = written_pattern(p, Terms::Us, TextFormat::Text);
        text.lines().filter(|l| l.contains("(make 2")).count()
    };
    let spot = public("spot/spot.obj", Some("spot.seams.ron"))?;
    Some(format!(
        "the teddy's {} and Spot's {}",
        pairs(teddy()),
        pairs(&spot)
    ))
}

/// A 40 mm ball (80 mm across) without a seam file: one piece, worked pole to pole.
fn closed_ball() -> Option<String> {
    let p = generate(
        &repo("patterns/ball.obj"),
        None,
        Settings {
            scale: Scale::SizeMm(80.0),
            ..Settings::default()
        },
    );
    assert_eq!(p.patches.len(), 1, "one piece");
    let rounds = &p.patches[0].rounds;
    let largest = rounds.iter().map(|r| r.count()).max().unwrap_or(0);
    Some(format!(
        "one piece of {} rounds (πR/h = 25), largest round {largest} (2πR/w = 50.3), closing in {}",
        rounds.len(),
        rounds.last().map_or(0, |r| r.count())
    ))
}

/// The seam line `generate` offers for a torus (a ring of radius 1 round a tube of 0.4, at
/// 20 mm a unit), as `tests/whole_shapes.rs` makes it.
fn torus_seam() -> Option<String> {
    let sdf = |p: glam::DVec3| {
        let q = glam::DVec2::new(glam::DVec2::new(p.x, p.z).length() - 1.0, p.y);
        q.length() - 0.4
    };
    let corner = glam::DVec3::new(1.5, 0.5, 1.5);
    let mesh = knit3d::examples::implicit(&sdf, (-corner, corner), 0.05);
    let dir = scratch("torus");
    let path = dir.join("torus.obj");
    std::fs::write(&path, knit3d::mesh::obj_string(&mesh, "torus")).unwrap();
    let settings = Settings {
        scale: Scale::UnitMm(20.0),
        ..Settings::default()
    };
    let p = generate(&path, None, settings);
    let _ = std::fs::remove_dir_all(&dir);
    let plane = p
        .warnings
        .iter()
        .find_map(|w| w.message.find("Plane(").map(|i| w.message[i..].to_string()))
        .expect("the torus's note names a plane");
    // Up to the parenthesis that closes `Plane(` (its point and normal have their own).
    let mut depth = 0;
    let end = plane
        .char_indices()
        .find(|&(_, c)| {
            depth += i32::from(c == '(') - i32::from(c == ')');
            c == ')' && depth == 0
        })
        .map(|(j, _)| j)
        .expect("the plane's parentheses close");
    Some(format!("`{}`", &plane[..=end]))
}

/// The share of a model's surface within one stitch width of a stitch, in per cent.
fn covered(model: &Path, p: &Project) -> f64 {
    100.0 * project_coverage(p, model).fraction
}

/// Coverage with the seam files: the Bunny, Spot, the teddy and the Teapot.
fn coverage_seams() -> Option<String> {
    let mut out = Vec::new();
    for (model, seams) in [
        ("stanford-bunny/stanford-bunny.obj", "bunny.seams.ron"),
        ("spot/spot.obj", "spot.seams.ron"),
        ("teapot/teapot.obj", "teapot.seams.ron"),
    ] {
        let p = public(model, Some(seams))?;
        out.push(percent(covered(&support::model(model)?, &p)));
    }
    let teddy = percent(covered(&repo("patterns/teddy.obj"), teddy()));
    Some(format!(
        "the Bunny {}; Spot, the teddy and the Teapot {}, {} and {}",
        out[0], out[1], teddy, out[2]
    ))
}

/// A number as a word, as the README writes small counts.
fn word(n: usize) -> String {
    let words = [
        "no", "one", "two", "three", "four", "five", "six", "seven", "eight",
    ];
    words.get(n).map_or(n.to_string(), |w| w.to_string())
}

/// A range of numbers as the README writes it: "7" or "18–19".
fn range(values: &[usize]) -> String {
    let (lo, hi) = (values.iter().min(), values.iter().max());
    match (lo, hi) {
        (Some(lo), Some(hi)) if lo != hi => format!("{lo}–{hi}"),
        (Some(lo), _) => lo.to_string(),
        _ => "0".into(),
    }
}

/// A closed model cut without a seam file: "a body and 8 pieces — four legs (7 rounds, 18–19
/// sts at the cut), two ears (3 rounds, 11 sts at the cut), … — covering 99.98 %".
fn auto_cut(relative: &str) -> Option<String> {
    let model = support::model(relative)?;
    let p = generate(&model, None, Settings::default());
    // The pieces by kind (the last word of their names: leg, ear, horn, tail), in order.
    let mut kinds: Vec<(String, Vec<usize>, Vec<usize>)> = Vec::new();
    for patch in p.patches.iter().filter(|q| q.name != "body") {
        let kind = patch.name.rsplit(' ').next().unwrap_or("piece").to_string();
        let rounds = patch.rounds.len();
        let cut = patch.rounds.last().map_or(0, |r| r.count() as usize);
        match kinds.iter_mut().find(|(k, _, _)| *k == kind) {
            Some((_, r, c)) => {
                r.push(rounds);
                c.push(cut);
            }
            None => kinds.push((kind, vec![rounds], vec![cut])),
        }
    }
    let groups: Vec<String> = kinds
        .iter()
        .map(|(kind, rounds, cuts)| {
            let n = rounds.len();
            let (article, plural) = if n == 1 {
                ("a".to_string(), "")
            } else {
                (word(n), "s")
            };
            format!(
                "{article} {kind}{plural} ({} rounds, {} sts at the cut)",
                range(rounds),
                range(cuts)
            )
        })
        .collect();
    Some(format!(
        "a body and {} pieces — {} — covering {}",
        p.patches.len() - 1,
        groups.join(", "),
        percent(covered(&model, &p))
    ))
}

/// The stuffed size `knit3d import` prints for a pattern of `tests/fixtures/patterns/`, in cm.
fn extents(name: &str) -> Vec<f64> {
    let path = repo("tests/fixtures/patterns").join(name);
    let (_, report) = knit3d::import::import_file(&path, &knit3d::import::Options::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let line = report
        .lines()
        .find_map(|l| l.split_once("stuffed about "))
        .unwrap_or_else(|| panic!("{name}: no size in {report}"))
        .1;
    line.trim_end_matches(" cm")
        .split(" × ")
        .map(|v| v.parse().unwrap())
        .collect()
}

/// "5.9 × 5.5 × 5.9 cm".
fn imported_size(name: &str) -> String {
    let e: Vec<String> = extents(name).iter().map(|v| format!("{v:.1}")).collect();
    format!("{} cm", e.join(" × "))
}

/// The textured Spot's colour plan, `auto` and `applique`: colour changes, runs of one or two
/// stitches of a colour, and the time.
fn colour_plan_spot() -> Option<String> {
    let model = support::model("spot/spot_textured.obj")?;
    let seams = support::fixture("spot.seams.ron");
    // The first two rows are history (the code that made them is gone); the spots kept are
    // what tests/colour_spot.rs checks.
    let mut rows = String::from(
        "| textured Spot, its seam file | colour changes | runs of 1–2 sts | big spots kept | time |\n\
         |---|---|---|---|---|\n\
         | before the plan (sampled as is) | 159 | 39 | — | 1 h 39 min |\n\
         | plan as first made (no appliqué) | 43 | 0 | 1 of 4 | 4 h 07 min |\n",
    );
    for (label, work, kept) in [
        (
            "plan, `auto` (today's default)",
            ColourWork::Auto,
            "4 of 4, head spot, inner ears",
        ),
        (
            "plan, `applique`",
            ColourWork::Applique,
            "4 of 4 as appliqués",
        ),
    ] {
        let settings = Settings {
            colour_work: work,
            ..Settings::default()
        };
        let p = generate(&model, Some(&seams), settings);
        let e = estimate(&p);
        let _ = writeln!(
            rows,
            "| {label} | {} | {} | {kept} | {} |",
            e.totals.colour_changes,
            short_runs(&p),
            knit3d::format::duration(e.time.total)
        );
    }
    Some(format!("\n{rows}"))
}

/// Runs of one or two stitches of a colour, in working order through each piece (as
/// `tests/colour_spot.rs` counts them).
fn short_runs(p: &Project) -> usize {
    p.patches
        .iter()
        .map(|q| {
            let runs = knit3d::colour::plan::runs(&support::colours(q));
            if runs.len() > 1 {
                runs.iter().filter(|r| r.2 < 3).count()
            } else {
                0
            }
        })
        .sum()
}

/// "99.98 %", "100 %": two decimals, trailing zeros dropped.
fn percent(x: f64) -> String {
    let s = format!("{x:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s} %")
}

/// The stuffed shapes' distance to their models.
fn fidelity_table() -> Option<String> {
    let big = Settings {
        scale: Scale::SizeMm(500.0),
        stitch_width_mm: 3.0,
        row_height_mm: 3.0,
        ..Settings::default()
    };
    let ours = |name: &str| {
        (
            repo(&format!("patterns/{name}.obj")),
            repo(&format!("patterns/{name}.seams.ron")),
        )
    };
    let public = |model: &str, seams: &str| Some((support::model(model)?, support::fixture(seams)));
    let spot = public("spot/spot.obj", "spot.seams.ron")?;
    let rows = [
        ("ball", ours("ball"), Settings::default()),
        ("teddy", ours("teddy"), Settings::default()),
        ("Spot", spot.clone(), Settings::default()),
        (
            "Bunny",
            public("stanford-bunny/stanford-bunny.obj", "bunny.seams.ron")?,
            Settings::default(),
        ),
        (
            "Teapot",
            public("teapot/teapot.obj", "teapot.seams.ron")?,
            Settings::default(),
        ),
        ("Spot, 50 cm at 3 mm", spot, big),
    ];
    let mut table =
        String::from("| model | stitches | mean | 95th percentile |\n|---|---|---|---|\n");
    let cell = |mm: f64, pc: f64| format!("{mm:.1} mm ({pc:.1} %)");
    for (name, (model, seams), settings) in rows {
        let mut p = generate(&model, Some(&seams), settings);
        let warning = pipeline::simulate(&mut p, &repo("patterns/x.knit.ron"));
        assert!(warning.is_none(), "{name}: {warning:?}");
        let Deviation {
            mean_mm,
            p95_mm,
            mean_percent,
            p95_percent,
        } = p
            .stuffed
            .as_ref()
            .and_then(|s| s.fidelity.as_ref())
            .expect("measured")
            .overall;
        let _ = writeln!(
            table,
            "| {name} | {} | {} | {} |",
            p.stitch_count(),
            cell(mean_mm, mean_percent),
            cell(p95_mm, p95_percent)
        );
    }
    Some(format!("\n{}", table))
}

// ---------------------------------------------------------------------------------------------
// The README's blocks: finding, comparing, rewriting.

fn fenced(text: &str) -> String {
    format!("\n```text\n{text}\n```\n")
}

fn scratch(what: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("knit3d-readme-{what}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A block of the README: its name and where its text is (between the markers).
struct Found {
    name: String,
    text: std::ops::Range<usize>,
}

/// Every generated block of `readme`, in order; an unclosed one is an error.
fn blocks(readme: &str) -> Result<Vec<Found>, String> {
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(i) = readme[at..].find(OPEN) {
        let start = at + i + OPEN.len();
        let name_end = readme[start..]
            .find(" -->")
            .ok_or("a `<!-- generated:` marker without its ` -->`")?
            + start;
        let name = readme[start..name_end].trim().to_string();
        // The README's own words about the markers (`<!-- generated: NAME -->`) are no block.
        if !name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
        {
            at = name_end;
            continue;
        }
        let text_start = name_end + " -->".len();
        let end = readme[text_start..]
            .find(CLOSE)
            .ok_or(format!("block `{name}` has no `{CLOSE}`"))?
            + text_start;
        if readme[text_start..end].contains(OPEN) {
            return Err(format!("block `{name}` is not closed before the next one"));
        }
        out.push(Found {
            name,
            text: text_start..end,
        });
        at = end + CLOSE.len();
    }
    Ok(out)
}

/// The lines of `old` and `new` as a diff (`-` the README's, `+` the code's), by the longest
/// common subsequence of lines.
fn diff(old: &str, new: &str) -> String {
    let (a, b): (Vec<&str>, Vec<&str>) = (old.lines().collect(), new.lines().collect());
    let mut lcs = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for i in (0..a.len()).rev() {
        for j in (0..b.len()).rev() {
            lcs[i][j] = if a[i] == b[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut i, mut j, mut out) = (0, 0, String::new());
    while i < a.len() || j < b.len() {
        if i < a.len() && j < b.len() && a[i] == b[j] {
            let _ = writeln!(out, "  {}", a[i]);
            (i, j) = (i + 1, j + 1);
        } else if i < a.len() && (j == b.len() || lcs[i + 1][j] >= lcs[i][j + 1]) {
            let _ = writeln!(out, "- {}", a[i]);
            i += 1;
        } else {
            let _ = writeln!(out, "+ {}", b[j]);
            j += 1;
        }
    }
    out
}

#[test]
fn the_readme_numbers_are_the_ones_the_code_gives() {
    let path = repo("README.md");
    let readme = std::fs::read_to_string(&path).unwrap();
    let found = blocks(&readme).unwrap_or_else(|e| panic!("README.md: {e}"));
    let make = generators();
    let names: Vec<&str> = found.iter().map(|b| b.name.as_str()).collect();
    for b in &found {
        assert!(
            make.contains_key(b.name.as_str()),
            "README.md has a block `{}` that no generator in tests/readme_numbers.rs makes",
            b.name
        );
    }
    for name in make.keys() {
        assert!(
            names.contains(name),
            "README.md lost its block `{name}` (tests/readme_numbers.rs makes it)"
        );
    }
    let bless = std::env::var("KNIT3D_BLESS").is_ok_and(|v| v == "1");
    let mut fresh = readme.clone();
    let mut stale = Vec::new();
    // From the last block back, so the ranges before it stay where they are.
    for b in found.iter().rev() {
        let Some(text) = make[b.name.as_str()]() else {
            eprintln!("skipped: README block `{}` (a model is missing)", b.name);
            continue;
        };
        let old = &readme[b.text.clone()];
        if old != text {
            stale.push(format!(
                "README.md block `{}` is stale (- the README, + the code):\n{}",
                b.name,
                diff(old, &text)
            ));
            fresh.replace_range(b.text.clone(), &text);
        }
    }
    if bless {
        if fresh != readme {
            std::fs::write(&path, fresh).unwrap();
            eprintln!("rewrote {} block(s) of README.md", stale.len());
        }
        return;
    }
    assert!(
        stale.is_empty(),
        "{}\nregenerate them with: {BLESS}\n(and review `git diff README.md`)",
        stale.join("\n")
    );
}

#[test]
fn blocks_are_found_and_diffs_name_the_lines() {
    let text =
        "a <!-- generated: x -->1<!-- end --> b\n<!-- generated: y -->\n| 1 |\n<!-- end -->\n";
    let found = blocks(text).unwrap();
    assert_eq!(found.len(), 2);
    assert_eq!(
        (found[0].name.as_str(), &text[found[0].text.clone()]),
        ("x", "1")
    );
    assert_eq!(&text[found[1].text.clone()], "\n| 1 |\n");
    assert!(blocks("<!-- generated: z -->1").is_err());
    assert!(blocks("see `<!-- generated: NAME -->`").unwrap().is_empty());
    assert_eq!(diff("a\nb\nc", "a\nB\nc"), "  a\n- b\n+ B\n  c\n");
}
