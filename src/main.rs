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
    /// 4x multisampling for the 8-bit image.
    #[arg(long)]
    msaa: bool,
    /// Where to write the 8-bit RGBA image.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Also write the unclamped float image (NaN and Inf kept) as a PFM file.
    #[arg(long, value_name = "OUT.pfm")]
    float_out: Option<PathBuf>,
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
        Command::Extract(args) => {
            let submission = shadegrade::intake::load(&args.path)?;
            let report = shadegrade::report::extract::build(
                &submission,
                args.pair.vertex.as_deref(),
                args.pair.fragment.as_deref(),
                args.adapted,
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

fn render(args: RenderArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    use shadegrade::scene::{self, rubric};

    let submission = match &args.submission {
        Some(path) => shadegrade::intake::load(path)?,
        None => shadegrade::reference::submission(),
    };
    let pair = shadegrade::intake::pick_pair(
        &submission,
        args.pair.vertex.as_deref(),
        args.pair.fragment.as_deref(),
    )?;
    let program = shadegrade::glsl::compile_program(&submission, pair.vertex, pair.fragment);
    if !program.linked() {
        eprint!(
            "{}",
            shadegrade::diag::render(&program.diagnostics, &submission.files, use_color())
        );
        eprintln!("shadegrade: the shaders do not compile and link, so there is nothing to render");
        return Ok(ExitCode::from(1));
    }

    let scene_path = PathBuf::from(&args.scene);
    let scene = if scene_path.extension().is_some_and(|extension| extension == "toml")
        || scene_path.is_file()
    {
        scene::load(&scene_path)?
    } else {
        let rubric = match &args.rubric {
            Some(path) => rubric::load(path)?,
            None => rubric::Rubric::builtin(),
        };
        let names: Vec<&str> = rubric.scenes.iter().map(|scene| scene.name.as_str()).collect();
        rubric.scene(&args.scene).cloned().with_context(|| {
            format!(
                "rubric {} has no scene `{}`; its scenes are: {}",
                rubric.name,
                args.scene,
                names.join(", ")
            )
        })?
    };
    let mesh = match &args.model {
        Some(path) => shadegrade::model::load(path)?,
        None => scene.load_model()?,
    };
    scene
        .check_defined(&mesh)
        .with_context(|| format!("scene {} cannot be rendered", scene.name))?;
    let uniforms: std::collections::BTreeMap<String, Vec<f32>> = scene
        .uniforms_for(&mesh)
        .into_iter()
        .map(|(name, values)| (name, values.into_iter().map(|value| value as f32).collect()))
        .collect();

    let renderer = shadegrade::render::Renderer::new()?;
    let options = shadegrade::render::PipelineOptions {
        samples: if args.msaa { 4 } else { 1 },
        ..Default::default()
    };
    let pipeline = renderer.pipeline(&program, &options)?;
    let frame = renderer.render(
        &pipeline,
        &shadegrade::render::RenderInput {
            mesh: (&mesh).into(),
            uniforms: &uniforms,
            resolution: scene.resolution,
            background: scene.background.map(|value| value as f32),
        },
    )?;
    image::save_buffer(
        &args.output,
        &frame.rgba8,
        frame.width,
        frame.height,
        image::ExtendedColorType::Rgba8,
    )
    .with_context(|| format!("cannot write {}", args.output.display()))?;
    if let Some(path) = &args.float_out {
        write_pfm(path, &frame).with_context(|| format!("cannot write {}", path.display()))?;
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

/// Writes the float image as a Portable Float Map (RGB, little-endian, rows bottom to top as
/// the format says), which keeps NaN and Inf and opens in most HDR tools.
fn write_pfm(path: &std::path::Path, frame: &shadegrade::render::Frame) -> std::io::Result<()> {
    let mut bytes = format!("PF\n{} {}\n-1.0\n", frame.width, frame.height).into_bytes();
    for row in (0..frame.height).rev() {
        for column in 0..frame.width {
            for channel in &frame.color_at(column, row)[..3] {
                bytes.extend_from_slice(&channel.to_le_bytes());
            }
        }
    }
    std::fs::write(path, bytes)
}
