//! The `shadegrade` command line: parses arguments (clap), calls the library, prints, and
//! returns the exit code of DESIGN.md (2 when the tool itself could not run).
//!
//! Tests: `tests/cli.rs`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "shadegrade",
    version,
    about = "Grades GLSL shader homework (Phong lighting on a teapot)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show the shaders found in a submission, what they declare, the program's own uniform
    /// values, and every compile diagnostic at the student's file and line.
    Extract(ExtractArgs),
    /// Render one scene with a submission's shaders (or the reference's) to a PNG, as the
    /// course's OpenGL program would show it.
    Render(RenderArgs),
    /// Grade one submission, as a student checks their work before handing it in: each check
    /// with its points and why, the likely mistake, diagnostics at your own lines, and images.
    Check(CheckArgs),
    /// Grade a class: every entry (file or folder) of each DIR is one student's submission,
    /// graded in worker processes, each with a time limit.
    Grade(GradeArgs),
    /// Merge the --out folders of `grade --shard K/N` into one: results.json, grades.csv,
    /// report.html and the student folders, as grading the class at once writes them.
    Merge(MergeArgs),
    /// Show what your shaders compute at one pixel of a scene: the triangle there, your
    /// vertex shader's values on each of your lines at its three vertices, your fragment
    /// shader's at the pixel, the first NaN or Inf, and the lecture's formula at that pixel
    /// (or the same at one vertex of the model, `--vertex`, or at a probe of a grade's
    /// evidence, `--probe`).
    Debug(DebugArgs),
    /// Open the viewer: reference, student and difference side by side, with a pixel probe,
    /// live light and material sliders, a debugger at the pixel clicked, and live reload when
    /// a submission changes on disk.
    View(ViewArgs),
    /// Measure the speed-accuracy trade: each quality preset's cost and how often its verdicts
    /// differ from `exact`, cost growth with resolution, mesh size and jobs, and the peer
    /// (real OpenGL, one process per image).
    Bench(BenchArgs),
    /// Gradescope: `package` writes the autograder zip (setup.sh, run_autograder, the rubric
    /// and this binary).
    #[command(subcommand)]
    Gradescope(GradescopeCommand),
    /// Serve grading requests from stdin (JSON lines) for `grade`; not for people.
    #[command(hide = true)]
    Worker(WorkerArgs),
}

/// Which vertex and fragment shader to use when a program has several.
#[derive(Args)]
struct PairArgs {
    /// The vertex shader to use, by variable or file name (as `extract` lists them).
    #[arg(long = "vs", value_name = "NAME")]
    vertex: Option<String>,
    /// The fragment shader to use, by variable or file name.
    #[arg(long = "fs", value_name = "NAME")]
    fragment: Option<String>,
    /// Read the student's uniform or attribute NAME as the rubric's ROLE (`uLP=light_position`),
    /// whatever its name or the C program says; may be given several times.
    #[arg(long = "bind", value_name = "NAME=ROLE", value_parser = parse_bind)]
    bind: Vec<(String, String)>,
}

/// `NAME=ROLE` of `--bind`.
fn parse_bind(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((name, role)) if !name.trim().is_empty() && !role.trim().is_empty() => {
            Ok((name.trim().to_owned(), role.trim().to_owned()))
        }
        _ => Err(format!("`{text}` is not NAME=ROLE (for example uLightPos=light_position)")),
    }
}

/// `--bind`'s pairs, each role checked against the rubric's.
fn checked_binds(
    pairs: &[(String, String)],
    rubric: &shadegrade::scene::rubric::Rubric,
) -> anyhow::Result<std::collections::BTreeMap<String, String>> {
    use shadegrade::scene::rubric::{role_exists, role_names};
    for (name, role) in pairs {
        if !role_exists(&rubric.roles, role) {
            anyhow::bail!(
                "--bind {name}={role}: `{role}` is not a role of rubric {}; the roles are: {}",
                rubric.name,
                role_names(&rubric.roles).join(", ")
            );
        }
    }
    Ok(pairs.iter().cloned().collect())
}

#[derive(Args)]
struct BenchArgs {
    /// The class to grade (default: the example class).
    #[arg(default_value = "submissions")]
    submissions: PathBuf,
    /// A short run: fewer sizes and repetitions (what CI runs).
    #[arg(long)]
    small: bool,
    /// Leave out the real-OpenGL peer.
    #[arg(long)]
    no_peer: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// Also write the plot of time against disagreement (SVG) here.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Which renderer grades and draws: gpu, or cpu / auto (the CPU backend wherever it can
    /// draw; `exact`'s 4x MSAA on the GPU backend, as auto grades it)
    #[arg(long, value_enum, default_value_t)]
    backend: shadegrade::render::BackendChoice,
}

/// The viewer draws live on the GPU where that backend is built in (DESIGN.md); grading's
/// default is `auto`.
fn default_view_backend() -> shadegrade::render::BackendChoice {
    if cfg!(feature = "gpu") {
        shadegrade::render::BackendChoice::Gpu
    } else {
        shadegrade::render::BackendChoice::Cpu
    }
}

#[derive(Args)]
struct ViewArgs {
    /// Submissions (files or folders), class folders, or a graded `grade --out` folder.
    #[arg(default_value = "submissions")]
    paths: Vec<PathBuf>,
    /// The rubric (default: the built-in HW#22 rubric).
    #[arg(long, value_name = "FILE")]
    rubric: Option<PathBuf>,
    /// Which renderer draws live and grades: gpu (the default where it is built in), cpu (the
    /// same bits as `check`, a little slower to follow the sliders) or auto
    #[arg(long, value_enum, default_value_t = default_view_backend())]
    backend: shadegrade::render::BackendChoice,
}

#[derive(Args)]
struct CheckArgs {
    /// The submission: a .c/.cpp/.h file, a shader file, or a folder.
    path: PathBuf,
    #[command(flatten)]
    pair: PairArgs,
    /// Print the JSON document of DESIGN.md instead of text.
    #[arg(long)]
    json: bool,
    /// What to print: text for a person, or github: GitHub Actions annotations (`::error`)
    /// for each diagnostic and failed check, and a Markdown job summary appended to the file
    /// that GITHUB_STEP_SUMMARY names.
    #[arg(long, value_enum, default_value_t, conflicts_with = "json")]
    format: CheckFormat,
    /// Also write JUnit XML here, one test case per check (for GitLab and Jenkins).
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Also write Gradescope's results.json here (for a Gradescope autograder).
    #[arg(long, value_name = "FILE")]
    gradescope: Option<PathBuf>,
    /// Write the images (student, reference, difference per scene), feedback.txt,
    /// results.json and the measured curves (curve-diffuse.svg, curve-attenuation.svg) into
    /// this folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// The rubric (default: the built-in HW#22 rubric).
    #[arg(long, value_name = "FILE")]
    rubric: Option<PathBuf>,
    /// Speed against accuracy (README: what each costs).
    #[arg(long, value_enum, default_value_t)]
    quality: shadegrade::grade::Quality,
    /// Stop grading after SECS seconds and write what is known by then: the checks not run
    /// are failed and say why (for Gradescope, whose own timeout shows the student nothing).
    #[arg(long, value_name = "SECS", value_parser = parse_seconds)]
    deadline: Option<std::time::Duration>,
    /// Which renderer draws: gpu (wgpu: a GPU, or lavapipe/llvmpipe), cpu (shadegrade's own
    /// interpreter and rasterizer: the same bits on every machine, no driver needed), or auto
    /// (cpu for every program it can run, gpu for the others).
    #[arg(long, value_enum, default_value_t)]
    backend: shadegrade::render::BackendChoice,
}

/// What `check` prints.
#[derive(Clone, Copy, Default, clap::ValueEnum)]
enum CheckFormat {
    /// The feedback a student reads.
    #[default]
    Text,
    /// GitHub Actions workflow commands and a job summary.
    Github,
}

#[derive(Args)]
struct DebugArgs {
    /// A submission: a .c/.cpp/.h file, a shader file, or a folder.
    path: PathBuf,
    /// A scene of the rubric, by name (as `render` takes it), or a scene file.
    #[arg(long, value_name = "NAME|FILE", required_unless_present = "probe")]
    scene: Option<String>,
    /// The pixel: column and row from the top left, as the images show it (`250,180`).
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel, requires = "scene")]
    pixel: Option<[u32; 2]>,
    /// Instead of a pixel: vertex N of the scene's model (0-based, as a pixel's trace names its
    /// triangle's vertices), traced through both stages, beside the lecture's vertex shader.
    #[arg(long = "vertex", value_name = "N", requires = "scene",
          conflicts_with_all = ["pixel", "reference"])]
    vertex_index: Option<usize>,
    /// Instead of a pixel: one of the probes grading runs, by the id its evidence names
    /// (`attenuation.d8.1,1,1`): the program at that point with the probe's values, beside
    /// the lecture's colour there.
    #[arg(long, value_name = "ID", conflicts_with_all = ["scene", "pixel", "reference"])]
    probe: Option<String>,
    /// Also show the lecture's formula at that pixel (l.n, d, attenuation, ambient, diffuse).
    #[arg(long)]
    reference: bool,
    /// The rubric whose scenes --scene names (default: the built-in HW#22 rubric).
    #[arg(long, value_name = "FILE")]
    rubric: Option<PathBuf>,
    #[command(flatten)]
    pair: PairArgs,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
}

/// `X,Y` of `--pixel`.
fn parse_pixel(text: &str) -> Result<[u32; 2], String> {
    let parse = |part: &str| part.trim().parse::<u32>().ok();
    match text.split_once(',') {
        Some((x, y)) if parse(x).is_some() && parse(y).is_some() => {
            Ok([parse(x).unwrap_or(0), parse(y).unwrap_or(0)])
        }
        _ => Err(format!("`{text}` is not X,Y (for example 250,180)")),
    }
}

#[derive(Args)]
struct ExtractArgs {
    /// A submission: a .c/.cpp/.h file, a shader file, or a folder.
    path: PathBuf,
    #[command(flatten)]
    pair: PairArgs,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
    /// Also print the rewritten GLSL that naga compiles.
    #[arg(long)]
    adapted: bool,
}

#[derive(Args)]
struct RenderArgs {
    /// A submission (file or folder); or use --reference.
    #[arg(required_unless_present = "reference", conflicts_with = "reference")]
    submission: Option<PathBuf>,
    /// Render the lecture's own shaders (reference/hw22.vert, reference/hw22.frag).
    #[arg(long)]
    reference: bool,
    /// A scene of the rubric by name (such as diffuse_ambient_1), or a scene file.
    #[arg(long, value_name = "NAME|FILE")]
    scene: String,
    /// The rubric whose scenes --scene names (default: the built-in HW#22 rubric).
    #[arg(long, value_name = "FILE")]
    rubric: Option<PathBuf>,
    /// Draw this model instead of the scene's (course teapot.obj format or Wavefront OBJ).
    #[arg(long, value_name = "FILE")]
    model: Option<PathBuf>,
    #[command(flatten)]
    pair: PairArgs,
    /// 4x multisampling for the 8-bit image (the GPU backend: `auto` chooses it).
    #[arg(long)]
    msaa: bool,
    /// Which renderer draws: auto, gpu or cpu (as for check).
    #[arg(long, value_enum, default_value_t)]
    backend: shadegrade::render::BackendChoice,
    /// Where to write the 8-bit RGBA image.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Also write the unclamped float image (NaN and Inf kept) as a PFM file.
    #[arg(long, value_name = "OUT.pfm")]
    float_out: Option<PathBuf>,
}

#[derive(Args)]
struct GradeArgs {
    /// Class folders: every entry of each (a file or a folder, not hidden) is one submission,
    /// named by its file name.
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// Write results.json, grades.csv, report.html, and a folder per submission here.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Grade this many submissions in parallel, each in its own worker process (default: the
    /// number of CPUs).
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    jobs: Option<u32>,
    /// The time limit per submission; a submission that takes longer (a shader that loops
    /// forever) is a timeout and scores 0.
    #[arg(long, value_name = "SECS", default_value = "60", value_parser = parse_seconds)]
    timeout: std::time::Duration,
    /// Keep the results already in --out for submissions that have not changed since, and
    /// grade only the others (an interrupted run goes on where it stopped).
    #[arg(long, requires = "out")]
    resume: bool,
    /// Print one JSON document (every result) instead of the summary table.
    #[arg(long)]
    json: bool,
    /// No progress on stderr (a bar with the rate and time left on a terminal, one line per
    /// submission elsewhere)
    #[arg(long, short)]
    quiet: bool,
    /// Each worker's memory limit in MiB (its data size): a submission that needs more is
    /// `crashed`. A worker needs about 450 MiB for HW#22.
    #[arg(long, value_name = "MIB", default_value_t = shadegrade::batch::limits::DEFAULT_DATA_MIB,
          value_parser = clap::value_parser!(u64).range(64..))]
    worker_memory: u64,
    /// The rubric (default: the built-in HW#22 rubric).
    #[arg(long, value_name = "FILE")]
    rubric: Option<PathBuf>,
    /// Speed against accuracy: resolution, samples and image comparison (README).
    #[arg(long, value_enum, default_value_t)]
    quality: shadegrade::grade::Quality,
    /// Which renderer draws: gpu (wgpu: a GPU, or lavapipe/llvmpipe), cpu (shadegrade's own
    /// interpreter and rasterizer: the same bits on every machine, no driver needed), or auto
    /// (cpu for every program it can run, gpu for the others).
    #[arg(long, value_enum, default_value_t)]
    backend: shadegrade::render::BackendChoice,
    #[command(flatten)]
    pair: PairArgs,
    #[command(flatten)]
    gradebook: GradebookArgs,
    /// Grade only the K-th of N parts of the class (contiguous, in the class's order), for a
    /// class spread over machines; `shadegrade merge` puts the parts' --out folders together.
    /// The gradebook options (--roster, --overrides, --compare, --anonymize) go to merge.
    #[arg(long, value_name = "K/N", requires = "out",
          conflicts_with_all = ["compare", "overrides", "roster", "anonymize"])]
    shard: Option<shadegrade::batch::shard::Shard>,
}

/// What an instructor's gradebook adds after grading (`grade` and `merge`).
#[derive(Args)]
struct GradebookArgs {
    /// List each student whose status, score, named mistakes or checks changed
    /// since the run that wrote OLD_OUT (its results.json), and write OUT/changes.json. OLD_OUT
    /// may be --out itself: it is read before anything is written.
    #[arg(long, value_name = "OLD_OUT")]
    compare: Option<PathBuf>,
    /// The instructor's overrides of scores (TOML, or CSV for any other extension; README):
    /// each names a student (submission id), `add` points or a `score`, a `reason` and `by`.
    /// Applied after grading, on every run (pass the file again with --resume and regrades).
    #[arg(long, value_name = "FILE")]
    overrides: Option<PathBuf>,
    /// A CSV of the class (columns submission, student_id, name): each submission's student
    /// id and name in grades.csv and report.html; what does not match is listed.
    #[arg(long, value_name = "FILE.csv")]
    roster: Option<PathBuf>,
    /// Also write OUT/anonymized/: the reports with every id, path and name replaced by a
    /// pseudonym made with the key in KEYFILE (made on first use; keep it, and
    /// OUT/pseudonyms.csv, the table back, out of what you share).
    #[arg(long, value_name = "KEYFILE", requires = "out")]
    anonymize: Option<PathBuf>,
}

#[derive(Args)]
struct MergeArgs {
    /// The --out folders of `grade --shard K/N`, one per shard, in any order.
    #[arg(required = true, value_name = "SHARD_OUT")]
    shards: Vec<PathBuf>,
    /// Write the class's results.json, grades.csv, report.html and student folders here.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Print one JSON document (every result) instead of the summary table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    gradebook: GradebookArgs,
}

#[derive(Subcommand)]
enum GradescopeCommand {
    /// Write the Gradescope autograder zip: setup.sh, run_autograder, the rubric (and the
    /// models it names) and this binary, at the zip's root. Upload it as the assignment's
    /// autograder.
    Package(PackageArgs),
}

#[derive(Args)]
struct PackageArgs {
    /// Where to write the zip.
    #[arg(long, value_name = "FILE.zip")]
    out: PathBuf,
    /// The rubric (default: the built-in HW#22 rubric); its `visibility` settings say which
    /// checks a student sees before the due date.
    #[arg(long, value_name = "FILE")]
    rubric: Option<PathBuf>,
    /// `check --deadline` inside Gradescope: keep it well inside the assignment's time limit.
    #[arg(long, value_name = "SECS", default_value_t = 240,
          value_parser = clap::value_parser!(u32).range(1..))]
    deadline: u32,
    /// `check --backend` inside Gradescope.
    #[arg(long, value_enum, default_value_t)]
    backend: shadegrade::render::BackendChoice,
}

#[derive(Args)]
struct WorkerArgs {
    /// The worker configuration: JSON text, or a file that holds it.
    #[arg(long, value_name = "JSON|FILE")]
    config: String,
}

/// A positive number of seconds (`60`, `0.5`).
fn parse_seconds(text: &str) -> Result<std::time::Duration, String> {
    let seconds: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number"))?;
    if !(seconds.is_finite() && seconds > 0.0 && seconds < 1e9) {
        return Err(format!("the time limit must be a positive number of seconds, not {text}"));
    }
    Ok(std::time::Duration::from_secs_f64(seconds))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("shadegrade: error: {error:#}");
            ExitCode::from(2)
        }
    }
}

/// Colour on a terminal unless `NO_COLOR` is set (no-color.org).
fn use_color() -> bool {
    std::io::stdout().is_terminal()
        && std::env::var_os("NO_COLOR").is_none_or(|value| value.is_empty())
}

/// Prints to stdout; a closed pipe (`shadegrade extract ... | head`) is not an error.
fn write_stdout(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        result => Ok(result?),
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Render(args) => render(args),
        Command::Check(args) => check(args),
        Command::Bench(args) => {
            let options = shadegrade::bench::BenchOptions {
                submissions: args.submissions,
                small: args.small,
                peer: !args.no_peer,
                backend: args.backend,
                ..Default::default()
            };
            let report = shadegrade::bench::run(&options)?;
            if let Some(path) = &args.plot {
                shadegrade::report::files::write_atomic(
                    path,
                    shadegrade::bench::plot_svg(&report).as_bytes(),
                )?;
            }
            let text = if args.json {
                serde_json::to_string_pretty(&report)? + "\n"
            } else {
                shadegrade::bench::to_text(&report)
            };
            write_stdout(&text)?;
            Ok(ExitCode::SUCCESS)
        }
        #[cfg(feature = "viewer")]
        Command::View(args) => {
            shadegrade::viewer::run(shadegrade::viewer::ViewOptions {
                paths: args.paths,
                rubric: args.rubric,
                backend: args.backend,
            })?;
            Ok(ExitCode::SUCCESS)
        }
        #[cfg(not(feature = "viewer"))]
        Command::View(_) => anyhow::bail!(
            "this shadegrade was built without the viewer (cargo's `viewer` feature, in the \
             default features)"
        ),
        Command::Grade(args) => grade(args),
        Command::Merge(args) => merge(args),
        Command::Debug(args) => debug(args),
        Command::Worker(args) => worker(args),
        Command::Gradescope(GradescopeCommand::Package(args)) => {
            let options = shadegrade::package::PackageOptions {
                rubric: args.rubric,
                binary: std::env::current_exe()?,
                deadline: args.deadline,
                backend: args.backend,
            };
            let entries = shadegrade::package::write(&args.out, &options)?;
            let mut text = format!("wrote {}:\n", args.out.display());
            for (name, size) in entries {
                text.push_str(&format!("  {name:<16} {size:>10} bytes\n"));
            }
            text.push_str(
                "Upload it as the assignment's autograder (Ubuntu 22.04 or later; README).\n",
            );
            write_stdout(&text)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Extract(args) => {
            let submission = shadegrade::intake::load(&args.path)?;
            let rubric = shadegrade::scene::rubric::Rubric::builtin();
            let binds = checked_binds(&args.pair.bind, &rubric)?;
            let report = shadegrade::report::extract::build(
                &submission,
                args.pair.vertex.as_deref(),
                args.pair.fragment.as_deref(),
                args.adapted,
                &rubric,
                &binds,
            );
            let text = if args.json {
                serde_json::to_string_pretty(&report)? + "\n"
            } else {
                shadegrade::report::extract::to_text(&report, &submission, use_color())
            };
            write_stdout(&text)?;
            let has_errors = report.diagnostics.iter().any(shadegrade::Diagnostic::is_error);
            Ok(if has_errors || report.shaders.is_empty() {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            })
        }
    }
}

/// The pair `pair` names (or the one grading would pick), compiled; `None`, with the
/// diagnostics printed, when it does not link, so there is nothing to `verb`.
fn linked_program(
    submission: &shadegrade::Submission,
    pair: &PairArgs,
    verb: &str,
) -> anyhow::Result<Option<shadegrade::Program>> {
    let chosen = shadegrade::intake::pick_pair(
        submission,
        pair.vertex.as_deref(),
        pair.fragment.as_deref(),
    )?;
    let program = shadegrade::glsl::compile_program(submission, chosen.vertex, chosen.fragment);
    if program.linked() {
        return Ok(Some(program));
    }
    eprint!("{}", shadegrade::diag::render(&program.diagnostics, &submission.files, use_color()));
    eprintln!("shadegrade: the shaders do not compile and link, so there is nothing to {verb}");
    Ok(None)
}

/// A scene by rubric name, or a scene file.
fn resolve_scene(
    scene: &str,
    rubric: &shadegrade::scene::rubric::Rubric,
) -> anyhow::Result<shadegrade::scene::Scene> {
    use anyhow::Context;
    let path = PathBuf::from(scene);
    if path.extension().is_some_and(|extension| extension == "toml") || path.is_file() {
        return Ok(shadegrade::scene::load(&path)?);
    }
    let names: Vec<&str> = rubric.scenes.iter().map(|scene| scene.name.as_str()).collect();
    rubric.scene(scene).cloned().with_context(|| {
        format!(
            "rubric {} has no scene `{scene}`; its scenes are: {}",
            rubric.name,
            names.join(", ")
        )
    })
}

fn debug(args: DebugArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    let rubric = match &args.rubric {
        Some(path) => shadegrade::scene::rubric::load(path)?,
        None => shadegrade::scene::rubric::Rubric::builtin(),
    };
    let submission = shadegrade::intake::load(&args.path)?;
    let Some(program) = linked_program(&submission, &args.pair, "debug")? else {
        return Ok(ExitCode::from(1));
    };
    let binds = checked_binds(&args.pair.bind, &rubric)?;
    let bindings = shadegrade::bind::bind(&rubric, &binds, &program, &submission);
    let path = args.path.display().to_string();
    // The trace as JSON or as text, printed.
    fn print<T: serde::Serialize>(json: bool, debug: &T, text: String) -> anyhow::Result<ExitCode> {
        write_stdout(&if json { serde_json::to_string_pretty(debug)? + "\n" } else { text })?;
        Ok(ExitCode::SUCCESS)
    }
    if let Some(id) = &args.probe {
        let debug = shadegrade::grade::debug::debug_probe(&submission, &program, &bindings, id)?;
        return print(args.json, &debug, shadegrade::report::debug::probe_text(&debug, &path));
    }
    let Some(scene) = &args.scene else { anyhow::bail!("debug needs --scene, or --probe") };
    let scene = resolve_scene(scene, &rubric)?;
    if let Some(vertex) = args.vertex_index {
        let prepared = shadegrade::grade::scenes::prepare(&scene, None)
            .with_context(|| format!("scene {} cannot be rendered", scene.name))?;
        let debug = shadegrade::grade::debug::debug_vertex(
            &submission,
            &program,
            &bindings,
            &prepared,
            vertex,
        )?;
        return print(args.json, &debug, shadegrade::report::debug::vertex_text(&debug, &path));
    }
    let Some(pixel) = args.pixel else {
        anyhow::bail!("debug needs --pixel X,Y or --vertex N with --scene, or --probe ID");
    };
    let [width, height] = scene.resolution;
    if pixel[0] >= width || pixel[1] >= height {
        anyhow::bail!(
            "pixel ({}, {}) is outside scene {}'s {width} x {height} image",
            pixel[0],
            pixel[1],
            scene.name
        );
    }
    let prepared = shadegrade::grade::scenes::prepare(&scene, None)
        .with_context(|| format!("scene {} cannot be rendered", scene.name))?;
    let mut debug =
        shadegrade::grade::debug::debug_pixel(&submission, &program, &bindings, &prepared, pixel)?;
    if !args.reference {
        debug.reference = None;
        debug.reference_vertices = None;
    }
    print(args.json, &debug, shadegrade::report::debug::to_text(&debug, &path))
}

fn render(args: RenderArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    use shadegrade::scene::rubric;

    let submission = match &args.submission {
        Some(path) => shadegrade::intake::load(path)?,
        None => shadegrade::reference::submission(),
    };
    let Some(program) = linked_program(&submission, &args.pair, "render")? else {
        return Ok(ExitCode::from(1));
    };

    let rubric = match &args.rubric {
        Some(path) => rubric::load(path)?,
        None => rubric::Rubric::builtin(),
    };
    let scene = resolve_scene(&args.scene, &rubric)?;
    let mesh = args.model.as_deref().map(shadegrade::model::load).transpose()?;
    let prepared = shadegrade::grade::scenes::prepare(&scene, mesh)
        .with_context(|| format!("scene {} cannot be rendered", scene.name))?;
    let binds = checked_binds(&args.pair.bind, &rubric)?;
    let bindings = shadegrade::bind::bind(&rubric, &binds, &program, &submission);
    let (uniforms, truncations) = bindings.fitted(&program, &prepared.uniforms);

    let renderer = shadegrade::render::Renderer::with_backend(args.backend)?;
    let options = shadegrade::render::PipelineOptions {
        samples: if args.msaa { 4 } else { 1 },
        attributes: bindings.attributes.clone(),
        ..Default::default()
    };
    let pipeline = renderer.pipeline(&program, &options)?;
    let frame = renderer.render(
        &pipeline,
        &shadegrade::render::RenderInput {
            mesh: (&prepared.mesh).into(),
            uniforms: &uniforms,
            resolution: scene.resolution,
            background: scene.background.map(|value| value as f32),
        },
    )?;
    // A window shows the colour, never the shader's alpha: the PNG is opaque.
    image::save_buffer(
        &args.output,
        &shadegrade::compare::opaque(&frame.rgba8),
        frame.width,
        frame.height,
        image::ExtendedColorType::Rgba8,
    )
    .with_context(|| format!("cannot write {}", args.output.display()))?;
    if let Some(path) = &args.float_out {
        shadegrade::report::files::write_atomic(path, &shadegrade::report::images::pfm(&frame))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    eprintln!(
        "rendered scene {} ({}x{}) with {} on {} to {}",
        scene.name,
        frame.width,
        frame.height,
        if args.submission.is_some() {
            submission.path.display().to_string()
        } else {
            "the reference".to_owned()
        },
        renderer.description(),
        args.output.display()
    );
    for cut in &truncations {
        let note = shadegrade::grade::Note::UniformTruncated {
            name: cut.name.clone(),
            glsl_type: cut.glsl_type.clone(),
            declared: cut.declared,
            given: cut.given,
        };
        eprintln!("note: {}", shadegrade::report::words::note_message(&note));
    }
    for name in &frame.unset_uniforms {
        eprintln!(
            "note: the scene does not set uniform `{name}`, so it is zero (or its initializer)"
        );
    }
    for name in &frame.unused_values {
        eprintln!("note: the shaders do not declare `{name}`, so the scene's value is ignored");
    }
    for name in pipeline.unbound_attributes() {
        eprintln!(
            "note: attribute `{name}` is neither a position nor a normal, so it reads GL's default (0, 0, 0, 1)"
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn check(args: CheckArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    use shadegrade::checks::NotGraded;
    use shadegrade::grade::{GradeOptions, Grader, Status};
    use shadegrade::report::{self, words};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, mpsc};

    let started = std::time::Instant::now();
    let rubric = match &args.rubric {
        Some(path) => shadegrade::scene::rubric::load(path)?,
        None => shadegrade::scene::rubric::Rubric::builtin(),
    };
    let mut options = GradeOptions::new(rubric.clone());
    options.vertex_name = args.pair.vertex.clone();
    options.fragment_name = args.pair.fragment.clone();
    options.quality = args.quality;
    options.bind = checked_binds(&args.pair.bind, &rubric)?;
    options.backend = args.backend;
    // Held until the end: a second run into the same folder is refused, not interleaved.
    let lock = args.out.as_deref().map(report::files::OutputLock::acquire).transpose()?;
    let id = args
        .path
        .file_name()
        .map_or_else(|| "submission".to_owned(), |name| name.to_string_lossy().into_owned());
    if args.gradescope.is_some() {
        // Written before any heavy work: if this process is killed (out of memory), the
        // student sees this rather than Gradescope's bare failure. The real result replaces it.
        let why = NotGraded::Crashed {
            what: "grading stopped before it wrote its result".to_owned(),
            limit: Some("the autograder's memory or time limit may have ended it".to_owned()),
        };
        let stub = words::unfinished_result(&id, &args.path, Status::Crashed, why, &rubric, 0.0);
        write_check_files(&args, &stub, "")?;
    }

    // Grading runs on its own thread so that this one can keep the deadline: a thread cannot
    // be stopped, so past the deadline the process writes what it knows and exits.
    let compiled = Arc::new(AtomicBool::new(false));
    let (sender, received) = mpsc::channel();
    {
        let compiled = compiled.clone();
        let (path, out, id) = (args.path.clone(), args.out.clone(), id.clone());
        std::thread::Builder::new().name("grading".to_owned()).spawn(move || {
            let graded = Grader::new(options).map(|mut grader| {
                let milestone_id = id.clone();
                grader.on_compiled(move || {
                    compiled.store(true, Ordering::SeqCst);
                    shadegrade::batch::strike_test_fault(&milestone_id);
                });
                let mut images = report::images::ImageWriter::new();
                let (result, _) = shadegrade::batch::grade_one(
                    &mut grader,
                    &mut images,
                    &id,
                    &path,
                    out.as_deref(),
                );
                (result, grader.renderer_description())
            });
            let _ = sender.send(graded);
        })?;
    }
    let left = args.deadline.map(|deadline| deadline.saturating_sub(started.elapsed()));
    let graded = match left {
        Some(left) => received.recv_timeout(left).ok(),
        None => received.recv().ok(),
    };
    let (result, renderer) = match graded {
        Some(graded) => graded?,
        None => {
            let Some(deadline) = args.deadline else {
                anyhow::bail!("grading stopped without a result (the grading thread panicked)");
            };
            let seconds = deadline.as_secs_f64().to_string();
            let result = words::past_deadline_result(
                &id,
                &args.path,
                compiled.load(Ordering::SeqCst),
                &seconds,
                &rubric,
                started.elapsed().as_secs_f64(),
            );
            (result, "unknown (grading stopped at its deadline)".to_owned())
        }
    };
    let provenance = shadegrade::grade::Provenance::new(
        &rubric.name,
        &shadegrade::batch::rubric_hash(&rubric),
        shadegrade::batch::backend_name(args.backend),
        renderer,
    );
    let mut result = result;
    result.provenance = Some(provenance.clone());
    let batch =
        shadegrade::grade::BatchResult::new(provenance, rubric.max_score(), vec![result.clone()]);
    write_check_files(&args, &result, &report::json::to_json(&batch))?;
    if let Some(path) = &args.junit {
        report::files::write_atomic(path, report::ci::junit_xml(&rubric.name, &result).as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    let text = if args.json {
        report::json::to_json(&batch)
    } else if let CheckFormat::Github = args.format {
        append_step_summary(&report::ci::github_summary(&result))?;
        report::ci::github_annotations(&result)
    } else {
        let mut text = report::feedback::feedback_text(&result);
        if let Some(out) = &args.out {
            text.push_str(&format!(
                "\nImages, feedback.txt and results.json are in {}\n",
                out.display()
            ));
        }
        if use_color() { colorize(&text) } else { text }
    };
    write_stdout(&text)?;
    let code = ExitCode::from(batch.exit_code());
    if result.status == Status::Timeout {
        // The grading thread may still be running: end it with the process.
        use std::io::Write;
        let _ = std::io::stdout().flush();
        drop(lock);
        std::process::exit(i32::from(batch.exit_code()));
    }
    Ok(code)
}

/// Writes `check`'s files for `result`: Gradescope's results.json, and `--out`'s results.json
/// (the batch document `batch_json`, unless empty) and feedback.txt; each atomically.
fn write_check_files(
    args: &CheckArgs,
    result: &shadegrade::grade::SubmissionResult,
    batch_json: &str,
) -> anyhow::Result<()> {
    use anyhow::Context;
    use shadegrade::report;
    if let Some(path) = &args.gradescope {
        report::files::write_atomic(path, report::gradescope::to_json(result).as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let (Some(out), false) = (&args.out, batch_json.is_empty()) {
        report::files::write_atomic(&out.join("results.json"), batch_json.as_bytes())?;
        report::files::write_atomic(
            &out.join("feedback.txt"),
            report::feedback::feedback_text(result).as_bytes(),
        )?;
        report::files::write_curves(out, result)?;
    }
    Ok(())
}

/// Appends `markdown` to the job summary file GitHub Actions names in GITHUB_STEP_SUMMARY;
/// nothing when it names none (outside Actions). Appended, not replaced: the file is the
/// step's, and earlier commands of the step may have written to it.
fn append_step_summary(markdown: &str) -> anyhow::Result<()> {
    use anyhow::Context;
    use std::io::Write;
    let Some(path) = std::env::var_os("GITHUB_STEP_SUMMARY").filter(|path| !path.is_empty()) else {
        return Ok(());
    };
    let path = PathBuf::from(path);
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .and_then(|mut file| file.write_all(markdown.as_bytes()))
        .with_context(|| format!("cannot append the job summary to {}", path.display()))
}

/// Green passes, red failures, for a terminal.
fn colorize(text: &str) -> String {
    text.replace("PASS", "\x1b[32mPASS\x1b[0m").replace("FAIL", "\x1b[31mFAIL\x1b[0m")
}

fn grade(args: GradeArgs) -> anyhow::Result<ExitCode> {
    use shadegrade::batch::{self, BatchOptions, GradeConfig};

    let grade = GradeConfig {
        rubric: args.rubric.clone(),
        vertex_name: args.pair.vertex.clone(),
        fragment_name: args.pair.fragment.clone(),
        quality: args.quality,
        bind: Default::default(),
        backend: args.backend,
        threads: None,
    };
    // The rubric is checked here, before any worker starts, so that a broken one is one error.
    let rubric = grade.load_rubric()?;
    let grade = GradeConfig { bind: checked_binds(&args.pair.bind, &rubric)?, ..grade };
    let entries = shadegrade::intake::class_entries(&args.dirs, args.out.as_deref())?;
    if entries.is_empty() {
        anyhow::bail!(
            "no submissions in {}",
            args.dirs.iter().map(|dir| dir.display().to_string()).collect::<Vec<_>>().join(", ")
        );
    }
    let gradebook = load_gradebook(&args.gradebook, args.out.as_deref())?;
    let class_size = entries.len();
    let entries = match args.shard {
        Some(shard) => entries[shard.range(class_size)].to_vec(),
        None => entries,
    };
    // Held until the reports are written: a second run into the same folder is refused.
    let _lock =
        args.out.as_deref().map(shadegrade::report::files::OutputLock::acquire).transpose()?;
    let options = BatchOptions {
        jobs: args.jobs.map_or_else(batch::default_jobs, |jobs| jobs as usize),
        timeout: args.timeout,
        resume: args.resume,
        out: args.out.clone(),
        grade,
        program: None,
        worker_log: args.out.as_ref().map(|out| out.join("worker.log")),
        worker_memory_mib: args.worker_memory,
    };
    let mut bar = ProgressBar::new(args.quiet);
    let result = batch::run(&entries, &options, |progress| bar.show(&progress));
    bar.finish();
    let mut batch = result?;
    batch.shard = args.shard.map(|shard| shard.result(class_size));
    publish(batch, &gradebook, &args.gradebook, args.out.as_deref(), args.json)
}

/// `merge`: the shards' output folders as one class, written and printed as `grade` does.
fn merge(args: MergeArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    use shadegrade::batch::shard;

    let mut shards = Vec::new();
    for folder in &args.shards {
        let path = folder.join("results.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let batch: shadegrade::grade::BatchResult = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a results.json of shadegrade", path.display()))?;
        shards.push((folder.clone(), batch));
    }
    let batch = shard::merge(&shards)?;
    let gradebook = load_gradebook(&args.gradebook, Some(&args.out))?;
    let _lock = shadegrade::report::files::OutputLock::acquire(&args.out)?;
    for (folder, shard) in &shards {
        shard::copy_student_folders(folder, shard, &args.out)?;
    }
    publish(batch, &gradebook, &args.gradebook, Some(&args.out), args.json)
}

/// The gradebook's files, read before any grading, so that a broken one costs nothing, and
/// the earlier run before this one can overwrite it (--compare OUT --out OUT).
struct Gradebook {
    roster: Option<shadegrade::gradebook::roster::Roster>,
    overrides: Option<Vec<shadegrade::gradebook::overrides::Override>>,
    old: Option<shadegrade::grade::BatchResult>,
    key: Option<shadegrade::gradebook::anonymize::Key>,
}

fn load_gradebook(
    args: &GradebookArgs,
    out: Option<&std::path::Path>,
) -> anyhow::Result<Gradebook> {
    let roster = args.roster.as_deref().map(shadegrade::gradebook::roster::load).transpose()?;
    let overrides =
        args.overrides.as_deref().map(shadegrade::gradebook::overrides::load).transpose()?;
    let old = args.compare.as_deref().map(shadegrade::gradebook::load_old).transpose()?;
    // A key that cannot be read or made, or one inside what is shared, is refused at once.
    let key = match (&args.anonymize, out) {
        (Some(key), Some(out)) => {
            let shared =
                std::path::absolute(out)?.join(shadegrade::gradebook::anonymize::SHARED_FOLDER);
            if std::path::absolute(key)?.starts_with(&shared) {
                anyhow::bail!(
                    "the key {} is inside {}, which is for sharing; keep it elsewhere",
                    key.display(),
                    shared.display()
                );
            }
            Some(shadegrade::gradebook::anonymize::load_or_create(key)?)
        }
        _ => None,
    };
    Ok(Gradebook { roster, overrides, old, key })
}

/// What `grade` and `merge` do with a graded class: the roster, the overrides, the changes
/// since the earlier run, the reports (and their shared copy), then the summary or the JSON.
fn publish(
    mut batch: shadegrade::grade::BatchResult,
    gradebook: &Gradebook,
    args: &GradebookArgs,
    out: Option<&std::path::Path>,
    json: bool,
) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    if let Some(roster) = &gradebook.roster {
        shadegrade::gradebook::roster::apply(&mut batch, roster);
        let unmatched = batch.roster.as_ref().expect("apply records the roster's view");
        if !unmatched.unmatched_submissions.is_empty() {
            eprintln!(
                "shadegrade: roster {}: no row matches these submissions: {}",
                unmatched.file,
                unmatched.unmatched_submissions.join(", ")
            );
        }
        if !unmatched.unmatched_rows.is_empty() {
            let rows: Vec<String> = unmatched
                .unmatched_rows
                .iter()
                .map(|row| format!("{} ({} {})", row.submission, row.student_id, row.name))
                .collect();
            eprintln!(
                "shadegrade: roster {}: these rows match no submission: {}",
                unmatched.file,
                rows.join(", ")
            );
        }
    }
    if let Some(overrides) = &gradebook.overrides {
        let unknown = shadegrade::gradebook::overrides::apply(&mut batch, overrides);
        if !unknown.is_empty() {
            eprintln!(
                "shadegrade: warning: {} names students not in the class (not applied): {}",
                args.overrides.as_deref().unwrap_or(std::path::Path::new("")).display(),
                unknown.join(", ")
            );
        }
    }
    let changes = match (&gradebook.old, &args.compare) {
        (Some(old), Some(folder)) => {
            Some(shadegrade::gradebook::compare(old, &batch, &folder.display().to_string()))
        }
        _ => None,
    };
    if let Some(out) = out {
        shadegrade::report::files::write_all_with_changes(out, &batch, changes.as_ref())
            .with_context(|| format!("cannot write the reports in {}", out.display()))?;
        if let Some(key) = &gradebook.key {
            let shared = shadegrade::gradebook::anonymize::write_shared(out, &batch, key)?;
            eprintln!("shadegrade: the reports to share, with pseudonyms: {}", shared.display());
        }
    }
    let changes_text = changes.as_ref().map(shadegrade::report::changes::changes_text);
    let text = if json {
        // stdout is one JSON document: the changes go to stderr (and changes.json).
        if let Some(changes_text) = &changes_text {
            eprint!("{changes_text}");
        }
        shadegrade::report::json::to_json(&batch)
    } else {
        let mut text = shadegrade::report::summary::summary_table(&batch);
        text.push_str(changes_text.as_deref().unwrap_or_default());
        text
    };
    write_stdout(&text)?;
    Ok(ExitCode::from(batch.exit_code()))
}

/// The progress of `grade` on stderr: on a terminal, an indicatif bar with the rate and the
/// time left and the last submission graded (`[ 12/30]  40% 1.8/s ETA 10s graded alice
/// (17.5/20)`); elsewhere one plain line per submission; nothing with `--quiet`.
struct ProgressBar {
    quiet: bool,
    terminal: bool,
    /// The terminal's bar, made at the first submission (when the total is known).
    bar: Option<indicatif::ProgressBar>,
}

impl ProgressBar {
    fn new(quiet: bool) -> ProgressBar {
        ProgressBar { quiet, terminal: std::io::stderr().is_terminal(), bar: None }
    }

    fn show(&mut self, progress: &shadegrade::batch::Progress<'_>) {
        use shadegrade::report::labels;

        if self.quiet {
            return;
        }
        let submission = progress.submission;
        let width = progress.total.to_string().len();
        let what = format!(
            "{} {} ({}/{})",
            if progress.resumed { "kept" } else { labels::status_label(submission.status) },
            submission.id,
            labels::points(submission.score),
            labels::points(submission.max_score)
        );
        if !self.terminal {
            eprintln!(
                "[{:>width$}/{}] {:>3}% {what}",
                progress.done,
                progress.total,
                progress.done * 100 / progress.total.max(1),
            );
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let bar = indicatif::ProgressBar::new(progress.total as u64);
            let template =
                format!("[{{pos:>{width}}}/{{len}}] {{percent:>3}}% {{rate}} ETA {{eta}} {{msg}}");
            if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
                let rate = |state: &indicatif::ProgressState, out: &mut dyn std::fmt::Write| {
                    let _ = write!(out, "{:.1}/s", state.per_sec());
                };
                bar.set_style(style.with_key("rate", rate));
            }
            bar
        });
        bar.set_position(progress.done as u64);
        bar.set_message(what);
    }

    fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            // The last state stays on screen; what follows starts on the next line.
            bar.finish();
            eprintln!();
        }
    }
}

/// The hidden `worker` subcommand: grades what `grade` sends on stdin. Only JSON lines go to
/// stdout; everything else a worker has to say goes to stderr.
fn worker(args: WorkerArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context;

    let text = if args.config.trim_start().starts_with('{') {
        args.config.clone()
    } else {
        std::fs::read_to_string(&args.config)
            .with_context(|| format!("cannot read the worker config {}", args.config))?
    };
    let config: shadegrade::batch::WorkerConfig =
        serde_json::from_str(&text).context("the worker config is not valid")?;
    shadegrade::batch::serve(&config, std::io::stdin().lock(), std::io::stdout())?;
    Ok(ExitCode::SUCCESS)
}
