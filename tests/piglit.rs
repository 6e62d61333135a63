//! An outside oracle: piglit's GLSL execution tests (`../shared/piglit`, glsl-1.10 and 1.20)
//! run by the piglit example's runner (`examples/piglit/runner.rs`, piglit's shader_runner
//! subset) on the CPU backend, with the counts it reaches and each test it fails named with the
//! cause, and on the GPU backend, which must agree with it on every test both run.
//!
//! Without `../shared/piglit` the tests say they skipped, and fail when
//! `SHADEGRADE_REQUIRE_CORPUS=1`. The GPU test needs a wgpu adapter (lavapipe is enough).

#[path = "../examples/piglit/runner.rs"]
mod runner;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use runner::{Counts, Outcome, Verdict};
use shadegrade::render::{BackendChoice, Renderer};

/// What the CPU backend reaches over the folder: it passes every test it runs.
const CPU_COUNTS: Counts = Counts { run: 490, passed: 490, failed: 0, unsupported: 187 };

/// What the GPU backend (lavapipe) reaches: it also runs the derivative tests the interpreter
/// refuses, and passes every test it runs. (Four derivative tests failed while `dFdy` had
/// Vulkan's sign and `gl_FragCoord` its origin; the rewrite and `render::window` give GL's.)
const GPU_COUNTS: Counts = Counts { run: 496, passed: 496, failed: 0, unsupported: 181 };

/// Every test the CPU backend runs and fails, with the cause: none. (The two of piglit's
/// short-circuit tests that naga's `&&` and `||` failed pass since the rewrite makes such an
/// operator a conditional, `Rewriter::short_circuits`.)
const CPU_FAILURES: &[(&str, &str)] = &[];

/// The tests both backends run on which they disagree: none. (Six tests of `out` and `inout`
/// arguments indexed into a variable made naga's SPIR-V writer panic on the GPU backend until
/// it spilled such arguments, `render::spill`.)
const GPU_ONLY_FAILURES: &[&str] = &[];

/// The folder and the CPU backend's outcomes over it, computed once for both tests.
fn cpu_outcomes(test: &str) -> Option<(PathBuf, &'static [Outcome])> {
    static OUTCOMES: OnceLock<Vec<Outcome>> = OnceLock::new();
    let root = crate::support::piglit(test)?;
    let outcomes = OUTCOMES.get_or_init(|| {
        let renderer = Renderer::with_backend(BackendChoice::Cpu).expect("the CPU backend");
        runner::run_folder(&root, &renderer).expect("the piglit folder reads")
    });
    Some((root, outcomes))
}

fn relative(root: &Path, outcome: &Outcome) -> String {
    outcome.path.strip_prefix(root).unwrap_or(&outcome.path).to_string_lossy().into_owned()
}

/// The lines of the probes that failed (`line N`), or a failure without probes as it is.
fn failed_probes(verdict: &Verdict) -> Vec<String> {
    match verdict {
        Verdict::Failed(failures) => failures
            .iter()
            .map(|failure| failure.split(':').next().unwrap_or(failure).to_owned())
            .collect(),
        _ => Vec::new(),
    }
}

#[test]
fn the_cpu_backend_passes_what_it_runs_but_the_named_failures() {
    let Some((root, outcomes)) = cpu_outcomes("piglit::cpu") else { return };
    let failed: Vec<String> = outcomes
        .iter()
        .filter(|outcome| matches!(outcome.verdict, Verdict::Failed(_)))
        .map(|outcome| relative(&root, outcome))
        .collect();
    let mut expected: Vec<String> =
        CPU_FAILURES.iter().map(|(path, _)| (*path).to_owned()).collect();
    expected.sort();
    let details: Vec<String> = outcomes
        .iter()
        .filter_map(|outcome| match &outcome.verdict {
            Verdict::Failed(failures) => {
                Some(format!("{}: {}", relative(&root, outcome), failures.join("; ")))
            }
            _ => None,
        })
        .collect();
    assert_eq!(failed, expected, "the failing tests:\n{}", details.join("\n"));
    let counts = Counts::of(outcomes);
    println!("cpu {counts}");
    assert_eq!(counts, CPU_COUNTS, "{counts}");
}

#[test]
fn the_backends_agree_on_every_test_both_run() {
    let Some((root, cpu)) = cpu_outcomes("piglit::backends") else { return };
    let renderer = Renderer::with_backend(BackendChoice::Gpu).unwrap_or_else(|error| {
        panic!("this test needs a wgpu adapter (lavapipe is enough): {error}")
    });
    let gpu = runner::run_folder(&root, &renderer).expect("the piglit folder reads");
    let gpu_by_path: BTreeMap<&Path, &Verdict> =
        gpu.iter().map(|outcome| (outcome.path.as_path(), &outcome.verdict)).collect();
    let mut disagreements = Vec::new();
    for outcome in cpu {
        let gpu_verdict = gpu_by_path[outcome.path.as_path()];
        let both_run = !matches!(outcome.verdict, Verdict::Unsupported(_))
            && !matches!(gpu_verdict, Verdict::Unsupported(_));
        if both_run && failed_probes(&outcome.verdict) != failed_probes(gpu_verdict) {
            disagreements.push(relative(&root, outcome));
        }
    }
    let expected: Vec<String> = GPU_ONLY_FAILURES.iter().map(|path| (*path).to_owned()).collect();
    assert_eq!(disagreements, expected, "the tests the backends disagree on");
    let counts = Counts::of(&gpu);
    println!("gpu {counts}");
    assert_eq!(counts, GPU_COUNTS, "{counts}");
}
