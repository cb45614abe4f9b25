//! The `knit3d` command: argument parsing only; the work is in the library.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use knit3d::pipeline::{self, Stage};
use knit3d::settings::{ColourWork, Scale, Settings, Swatch, YarnSettings};
use knit3d::{Error, Result, files};

#[derive(Parser)]
#[command(
    name = "knit3d",
    version,
    about = "Turn a 3D model into a crochet pattern and follow it stitch by stitch"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Make a pattern project from an OBJ model and its seams.
    Generate(GenerateArgs),
    /// Simulate the stuffed toy and store its shape in the project.
    Simulate {
        /// The project (.knit.ron).
        project: PathBuf,
    },
    /// Print the written pattern of a project.
    Print(PrintArgs),
    /// Write a project as JSON, SVG charts, Markdown or an OBJ of its stitches.
    Export(ExportArgs),
    /// Follow a project stitch by stitch (the default: the example teddy).
    Open(OpenArgs),
    /// Read a written pattern (text or Markdown), check its counts, and make a project of it.
    Import(ImportArgs),
}

#[derive(Args)]
struct ImportArgs {
    /// The written pattern (plain text or Markdown).
    pattern: PathBuf,
    /// Where to write the project (default: the pattern's name with .knit.ron).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// The pattern's crochet terms: us (sc), uk (dc), or auto (from its words).
    #[arg(long, value_enum, default_value_t = ImportTermsArg::Auto)]
    terms: ImportTermsArg,
    /// Keep going past a round that cannot be read or does not add up (it becomes a warning
    /// and a stand-in round of its stated count).
    #[arg(long)]
    lenient: bool,
    /// Width of one stitch at your gauge, in millimetres.
    #[arg(long, default_value_t = 5.0)]
    stitch_width_mm: f64,
    /// Height of one round at your gauge, in millimetres.
    #[arg(long, default_value_t = 5.0)]
    row_height_mm: f64,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ImportTermsArg {
    Auto,
    Us,
    Uk,
}

#[derive(Args)]
struct PrintArgs {
    /// The project (.knit.ron) made by `knit3d generate`.
    project: PathBuf,
    /// Crochet terms: us (sc) or uk (dc).
    #[arg(long, value_enum, default_value_t = TermsArg::Us)]
    terms: TermsArg,
    /// Plain text or Markdown.
    #[arg(long, value_enum, default_value_t = TextFormatArg::Text)]
    format: TextFormatArg,
}

#[derive(Args)]
struct ExportArgs {
    /// The project (.knit.ron) made by `knit3d generate`.
    project: PathBuf,
    #[arg(long, value_enum)]
    format: ExportFormatArg,
    /// Where to write (default: standard output; for svg a directory gets one file per
    /// patch and chart).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Crochet terms of the written pattern (md) and the chart legends (svg).
    #[arg(long, value_enum, default_value_t = TermsArg::Us)]
    terms: TermsArg,
    /// With `--format obj`: the stuffed shape from `knit3d simulate` instead of the stitches
    /// laid on the model.
    #[arg(long)]
    stuffed: bool,
}

#[derive(Args, Default)]
struct OpenArgs {
    /// The project (.knit.ron); default: the example teddy, kept with its progress in your
    /// data directory ($XDG_DATA_HOME/knit3d, else ~/.local/share/knit3d).
    project: Option<PathBuf>,
    /// Crochet terms: us (sc) or uk (dc); `t` switches while open.
    #[arg(long, value_enum)]
    terms: Option<TermsArg>,
    /// Draw X V A instead of X V Λ (for terminals without Λ).
    #[arg(long)]
    ascii: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum TermsArg {
    Us,
    Uk,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ColourWorkArg {
    Auto,
    Rounds,
    Tapestry,
    #[value(alias = "appliqué")]
    Applique,
}

impl From<ColourWorkArg> for ColourWork {
    fn from(w: ColourWorkArg) -> Self {
        match w {
            ColourWorkArg::Auto => ColourWork::Auto,
            ColourWorkArg::Rounds => ColourWork::Rounds,
            ColourWorkArg::Tapestry => ColourWork::Tapestry,
            ColourWorkArg::Applique => ColourWork::Applique,
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum TextFormatArg {
    Text,
    Markdown,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ExportFormatArg {
    Json,
    Svg,
    Md,
    Obj,
}

impl From<TermsArg> for knit3d::pattern::Terms {
    fn from(t: TermsArg) -> Self {
        match t {
            TermsArg::Us => knit3d::pattern::Terms::Us,
            TermsArg::Uk => knit3d::pattern::Terms::Uk,
        }
    }
}

#[derive(Args)]
struct GenerateArgs {
    /// The model (Wavefront OBJ).
    model: PathBuf,
    /// The seam file (RON) that cuts the model into patches.
    #[arg(long)]
    seams: Option<PathBuf>,
    /// Where to write the project (default: the model's name with .knit.ron).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also write the cuts made without a seam file, as a seam file to edit and pass to --seams.
    #[arg(long, conflicts_with = "seams")]
    write_seams: Option<PathBuf>,
    /// Millimetres per model unit (instead of --size-mm).
    #[arg(long, conflicts_with = "size_mm")]
    unit_mm: Option<f64>,
    /// Longest side of the finished toy, in millimetres.
    #[arg(long, default_value_t = 150.0)]
    size_mm: f64,
    /// Width of one stitch, in millimetres.
    #[arg(long, default_value_t = 5.0)]
    stitch_width_mm: f64,
    /// Height of one round, in millimetres.
    #[arg(long, default_value_t = 5.0)]
    row_height_mm: f64,
    /// Choose each patch's start point at random with this seed (default: deterministic).
    #[arg(long)]
    seed: Option<u64>,
    /// The most yarn colours the pattern may use.
    #[arg(long = "colors", visible_alias = "colours", default_value_t = 6)]
    colours: usize,
    /// How colour areas are worked: auto (bands at round starts, big wide islands in
    /// tapestry, smaller ones as appliqué), rounds (changes only at round starts), tapestry
    /// (every island) or applique (every island a small piece sewn on; also `appliqué`).
    #[arg(long = "colour-work", visible_alias = "color-work", value_enum, default_value_t = ColourWorkArg::Auto)]
    colour_work: ColourWorkArg,
    /// Yarn one single crochet uses, in cm (default: from the stitch size, ≈ 3.1 cm at 5 mm).
    #[arg(long, conflicts_with = "swatch")]
    yarn_cm_per_stitch: Option<f64>,
    /// Calibrate the yarn from a swatch: STITCHES,ROUNDS,CM (that many sc × rounds used CM).
    #[arg(long, value_name = "STITCHES,ROUNDS,CM", value_parser = parse_swatch)]
    swatch: Option<Swatch>,
    /// Yarn left as a tail at every colour change and at each patch's start and end, in cm.
    #[arg(long, default_value_t = 15.0)]
    tail_cm: f64,
    /// Length of one skein of yarn, in metres.
    #[arg(long, default_value_t = 100.0)]
    skein_m: f64,
    /// Your pace, for the time estimate.
    #[arg(long, default_value_t = 20.0)]
    stitches_per_minute: f64,
    /// Time estimate: minutes per colour change (joining, then securing or carrying the ends).
    #[arg(long, default_value_t = 1.0)]
    minutes_per_colour_change: f64,
    /// Time estimate: minutes to fasten off a piece and weave in its ends.
    #[arg(long, default_value_t = 3.0)]
    minutes_per_piece: f64,
    /// Time estimate: minutes of stuffing per 100 stitches of the toy.
    #[arg(long, default_value_t = 1.5)]
    stuffing_minutes_per_100_stitches: f64,
    /// Time estimate: minutes of sewing per centimetre of seam.
    #[arg(long, default_value_t = 0.5)]
    sewing_minutes_per_cm: f64,
}

fn parse_swatch(text: &str) -> std::result::Result<Swatch, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [stitches, rounds, cm] = parts[..] else {
        return Err("expected STITCHES,ROUNDS,CM, e.g. 20,20,1240".into());
    };
    Ok(Swatch {
        stitches: stitches
            .parse()
            .map_err(|_| format!("stitches {stitches:?} is not a whole number"))?,
        rounds: rounds
            .parse()
            .map_err(|_| format!("rounds {rounds:?} is not a whole number"))?,
        cm: cm
            .parse()
            .map_err(|_| format!("yarn length {cm:?} is not a number of cm"))?,
    })
}

fn main() -> ExitCode {
    keep_freed_memory();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away (`| head`): nothing is wrong, stop quietly.
        Err(Error::Io { source, .. }) if source.kind() == std::io::ErrorKind::BrokenPipe => {
            ExitCode::SUCCESS
        }
        Err(e) => {
            // Not eprintln!: it panics when standard error is closed.
            let _ = writeln!(std::io::stderr(), "knit3d: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// Asks glibc's allocator to keep the memory a run frees for the run's next allocations. By
/// default a block of 128 KiB or more is mapped on its own and unmapped when freed, and free
/// memory at the heap's top is handed back past 128 KiB: `generate` makes and drops buffers of
/// that size patch after patch, and every one came back as fresh pages, each faulted in and
/// cleared by the kernel again (a fifth of Spot's page faults). A run is short, so holding on
/// to what it freed costs nothing after it exits. One arena for every thread: the patches'
/// worker thread would otherwise start an arena of its own, every page of it faulted in fresh,
/// where the main thread's heap already has the room its first patches freed (Spot: 1007 → 858
/// page faults, 0.98 × the CPU time; the Bunny 0.98 ×, the 58k Spot 0.99 ×, the threads
/// allocate too rarely to wait on each other's lock). Elsewhere (musl, macOS) there is no such
/// knob.
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // Blocks up to 32 MiB come from the heap; up to 64 MiB of free top stays mapped; one
        // arena.
        // SAFETY: mallopt only sets the allocator's parameters, before anything is allocated
        // on another thread.
        unsafe {
            libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
            libc::mallopt(libc::M_TRIM_THRESHOLD, 64 << 20);
            libc::mallopt(libc::M_ARENA_MAX, 1);
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Generate(args)) => generate(args),
        Some(Command::Simulate { project }) => simulate(&project),
        Some(Command::Print(args)) => print(args),
        Some(Command::Export(args)) => export(args),
        Some(Command::Open(args)) => open(args),
        Some(Command::Import(args)) => import(args),
        None => open(OpenArgs::default()),
    }
}

fn open(args: OpenArgs) -> Result<()> {
    let project = match args.project {
        Some(p) => p,
        None => default_project()?,
    };
    let options = knit3d::tui::Options {
        terms: args.terms.map(Into::into),
        ascii: args.ascii,
    };
    knit3d::tui::open(&project, options)
}

/// The example teddy, as `knit3d generate` makes it from `patterns/teddy.obj` (a test keeps the
/// committed project equal to what generate makes), built into the binary so `knit3d` works
/// wherever it is installed.
const TEDDY: &str = include_str!("../patterns/teddy.knit.ron");

/// The project `knit3d` opens with no arguments: the example teddy, kept in the user's data
/// directory (`$XDG_DATA_HOME/knit3d`, else `~/.local/share/knit3d`) with its progress beside
/// it, so a first run never writes into the source tree or the build directory. A newer
/// teddy replaces an older one; the progress is carried over as for any regenerated project.
fn default_project() -> Result<PathBuf> {
    let dirs = directories::ProjectDirs::from("", "", "knit3d").ok_or_else(|| {
        Error::Usage(
            "no home directory to keep the example's progress in: give a project, knit3d open PROJECT.knit.ron".into(),
        )
    })?;
    let dir = dirs.data_dir();
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let project = dir.join("teddy.knit.ron");
    if std::fs::read(&project).ok().as_deref() != Some(TEDDY.as_bytes()) {
        files::write(&project, TEDDY.as_bytes())?;
    }
    Ok(project)
}

fn generate(args: GenerateArgs) -> Result<()> {
    let settings = Settings {
        scale: match args.unit_mm {
            Some(mm) => Scale::UnitMm(mm),
            None => Scale::SizeMm(args.size_mm),
        },
        stitch_width_mm: args.stitch_width_mm,
        row_height_mm: args.row_height_mm,
        seed: args.seed,
        max_colours: args.colours,
        colour_work: args.colour_work.into(),
        yarn: YarnSettings {
            cm_per_stitch: args.yarn_cm_per_stitch,
            tail_cm: args.tail_cm,
            skein_m: args.skein_m,
            stitches_per_minute: args.stitches_per_minute,
            minutes_per_colour_change: args.minutes_per_colour_change,
            minutes_per_piece: args.minutes_per_piece,
            stuffing_minutes_per_100_stitches: args.stuffing_minutes_per_100_stitches,
            sewing_minutes_per_cm: args.sewing_minutes_per_cm,
            swatch: args.swatch,
        },
    };
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.model));
    // Never write over what is being read (`-o teddy.obj`, `-o teddy.seams.ron`).
    let inputs: Vec<&Path> = std::iter::once(args.model.as_path())
        .chain(args.seams.as_deref())
        .collect();
    files::refuse_inputs(&output, &inputs)?;
    let input = pipeline::Input {
        model: &args.model,
        seams: args.seams.as_deref(),
        settings,
    };
    let bar = progress_bar();
    let (mut project, rows) = pipeline::generate(&input, &mut |stage| {
        if let Some(bar) = &bar {
            bar.set_message(match stage {
                Stage::Load => "loading the model".to_string(),
                Stage::Segmentation => "cutting along the seams".to_string(),
                Stage::Patches { done, count } => {
                    format!("wrapping and stitching the patches ({done}/{count} done)")
                }
                Stage::Colour => "choosing yarn colours".to_string(),
            });
            bar.tick();
        }
    })?;
    let clock = std::time::Instant::now();
    project.save(&output)?;
    project
        .timings
        .push(("saving".to_string(), clock.elapsed().as_secs_f64()));
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    // Notes for the person generating, not the crocheter: on stderr (never in print or the
    // follower). Not eprint!: it panics when standard error is closed.
    let _ = std::io::stderr().write_all(knit3d::export::notes(&project).as_bytes());
    let mut wrote = format!("wrote {}\n", output.display());
    if let Some(path) = &args.write_seams {
        files::refuse_inputs(path, &inputs)?;
        match pipeline::automatic_seams(&input)? {
            Some(seams) => {
                let text = ron::ser::to_string_pretty(&seams, ron::ser::PrettyConfig::default())
                    .map_err(|e| Error::Usage(format!("cannot write the seams: {e}")))?;
                files::write(path, format!("// The cuts knit3d made without a seam file (model units): edit them and pass --seams.\n{text}\n").as_bytes())?;
                wrote.push_str(&format!("wrote {}\n", path.display()));
            }
            None => {
                wrote.push_str("no automatic cut to write: the model was not cut automatically\n")
            }
        }
    }
    files::stdout(&format!(
        "{}{wrote}",
        knit3d::export::report(&project, &rows),
    ))
}

fn simulate(path: &Path) -> Result<()> {
    let mut project = knit3d::project::Project::load(path)?;
    let clock = std::time::Instant::now();
    let warning = pipeline::simulate(&mut project, path);
    let seconds = clock.elapsed().as_secs_f64();
    project.save(path)?;
    let mut text = knit3d::export::fidelity_report(&project, seconds);
    if let Some(w) = warning {
        text.push_str(&format!("warning: {w}\n"));
    }
    text.push_str(&format!(
        "wrote the stuffed shape into {}\n",
        path.display()
    ));
    files::stdout(&text)
}

fn print(args: PrintArgs) -> Result<()> {
    let project = knit3d::project::Project::load(&args.project)?;
    let format = match args.format {
        TextFormatArg::Text => knit3d::export::TextFormat::Text,
        TextFormatArg::Markdown => knit3d::export::TextFormat::Markdown,
    };
    let mut text = knit3d::export::written_pattern(&project, args.terms.into(), format);
    text.push('\n');
    files::stdout(&text)
}

fn export(args: ExportArgs) -> Result<()> {
    use knit3d::export::Export;
    let mut project = knit3d::project::Project::load(&args.project)?;
    if args.stuffed {
        if !matches!(args.format, ExportFormatArg::Obj) {
            return Err(Error::Usage("--stuffed goes with --format obj".into()));
        }
        project = knit3d::sim::stuffed_project(&project).ok_or_else(|| {
            Error::input(
                &args.project,
                "has no stuffed shape yet: run knit3d simulate on it first",
            )
        })?;
    }
    if let Some(output) = &args.output {
        // Never write over the project, its progress, the model or the seam file.
        let progress = knit3d::tui::progress::path_for(&args.project);
        // The model and seam file as saved, and beside the project (as `simulate` finds them).
        let dir = args.project.parent().unwrap_or(Path::new(""));
        let saved = std::iter::once(&project.model.path).chain(&project.model.seams);
        let sources: Vec<PathBuf> = saved
            .flat_map(|p| {
                let p = PathBuf::from(p);
                let beside = p.file_name().map(|n| dir.join(n));
                std::iter::once(p).chain(beside)
            })
            .collect();
        let mut inputs = vec![args.project.as_path(), progress.as_path()];
        inputs.extend(sources.iter().map(PathBuf::as_path));
        files::refuse_inputs(output, &inputs)?;
        if matches!(args.format, ExportFormatArg::Obj) {
            files::refuse_inputs(&output.with_extension("mtl"), &inputs)?;
        }
    }
    let format = match args.format {
        ExportFormatArg::Json => Export::Json,
        ExportFormatArg::Svg => Export::Svg(args.terms.into()),
        ExportFormatArg::Md => Export::Markdown(args.terms.into()),
        ExportFormatArg::Obj => Export::Obj,
    };
    for line in knit3d::export::export(&project, format, args.output.as_deref())? {
        let _ = writeln!(std::io::stderr(), "wrote {}", line.display());
    }
    Ok(())
}

fn import(args: ImportArgs) -> Result<()> {
    use knit3d::import::{Options, TermsChoice};
    let terms = match args.terms {
        ImportTermsArg::Auto => TermsChoice::Auto,
        ImportTermsArg::Us => TermsChoice::Given(knit3d::pattern::Terms::Us),
        ImportTermsArg::Uk => TermsChoice::Given(knit3d::pattern::Terms::Uk),
    };
    let options = Options {
        terms,
        lenient: args.lenient,
        stitch_width_mm: args.stitch_width_mm,
        row_height_mm: args.row_height_mm,
    };
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.pattern));
    files::refuse_inputs(&output, &[&args.pattern])?;
    let (project, report) = knit3d::import::import_file(&args.pattern, &options)?;
    project.save(&output)?;
    files::stdout(&format!("{report}wrote {}\n", output.display()))
}

fn default_output(model: &Path) -> PathBuf {
    let stem = model
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "pattern".into());
    model.with_file_name(format!("{stem}.knit.ron"))
}

/// A spinner on stderr when it is a terminal; nothing when it is not (a log, a pipe, CI).
fn progress_bar() -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.enable_steady_tick(std::time::Duration::from_millis(100));
    Some(bar)
}
