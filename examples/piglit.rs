//! An outside oracle for shadegrade's compile and render path: piglit's GLSL execution tests
//! (`.shader_test` files, such as `../shared/piglit/`), run through either backend.
//!
//! ```sh
//! cargo run --release --example piglit -- ../shared/piglit [--backend cpu|gpu] [--unsupported]
//! ```
//!
//! Prints one line per failed probe (the file, the line of the probe, what it expected and what
//! was drawn), with `--unsupported` one line per file it could not run and why, and ends with
//! `piglit: R run, P passed, F failed, U unsupported`. Exit code 1 when a test failed. What it
//! models of piglit's shader_runner is in `piglit/runner.rs`; `tests/piglit.rs` runs it too.

#[path = "piglit/runner.rs"]
mod runner;

use std::path::PathBuf;
use std::process::ExitCode;

use shadegrade::render::{BackendChoice, Renderer};

fn main() -> ExitCode {
    let mut dir: Option<PathBuf> = None;
    let mut backend = BackendChoice::Cpu;
    let mut list_unsupported = false;
    let mut arguments = std::env::args().skip(1);
    while let Some(argument) = arguments.next() {
        match argument.as_str() {
            "--backend" => {
                backend = match arguments.next().as_deref() {
                    Some("cpu") => BackendChoice::Cpu,
                    Some("gpu") => BackendChoice::Gpu,
                    other => return usage(&format!("--backend takes cpu or gpu, not {other:?}")),
                }
            }
            "--unsupported" => list_unsupported = true,
            _ if dir.is_none() && !argument.starts_with("--") => dir = Some(argument.into()),
            _ => return usage(&format!("unexpected argument `{argument}`")),
        }
    }
    let Some(dir) = dir else { return usage("give the folder of .shader_test files") };
    let renderer = match Renderer::with_backend(backend) {
        Ok(renderer) => renderer,
        Err(error) => {
            eprintln!("piglit: {error}");
            return ExitCode::from(2);
        }
    };
    let outcomes = match runner::run_folder(&dir, &renderer) {
        Ok(outcomes) => outcomes,
        Err(error) => {
            eprintln!("piglit: cannot read {}: {error}", dir.display());
            return ExitCode::from(2);
        }
    };
    for outcome in &outcomes {
        let path = outcome.path.strip_prefix(&dir).unwrap_or(&outcome.path).display();
        match &outcome.verdict {
            runner::Verdict::Passed => {}
            runner::Verdict::Failed(probes) => {
                for probe in probes {
                    println!("FAIL {path}: {probe}");
                }
            }
            runner::Verdict::Unsupported(reason) if list_unsupported => {
                println!("UNSUPPORTED {path}: {reason}");
            }
            runner::Verdict::Unsupported(_) => {}
        }
    }
    let counts = runner::Counts::of(&outcomes);
    println!("{counts}");
    if counts.failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) }
}

fn usage(problem: &str) -> ExitCode {
    eprintln!(
        "piglit: {problem}\nusage: cargo run --release --example piglit -- DIR [--backend cpu|gpu] \
         [--unsupported]"
    );
    ExitCode::from(2)
}
