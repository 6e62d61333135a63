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
