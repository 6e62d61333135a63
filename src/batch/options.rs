//! How a batch is graded ([`BatchOptions`]), and what a worker builds its grader from
//! ([`GradeConfig`] inside [`WorkerConfig`], sent as JSON on its command line).
//!
//! Tests: `tests/batch.rs`.

use std::path::PathBuf;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::limits::{self, WorkerLimits};
use crate::grade::{GradeOptions, Quality};
use crate::scene::SceneError;
use crate::scene::rubric::{self, Rubric};

/// The time limit per submission when none is given (`grade --timeout`).
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(60);

/// How long a worker may take to build its grader (device, reference images) before it counts
/// as unable to start; a longer per-submission limit raises it.
pub const STARTUP_TIMEOUT: Duration = Duration::from_secs(120);

/// How a batch is graded.
#[derive(Debug, Clone)]
pub struct BatchOptions {
    /// Workers in parallel (at least 1; see [`default_jobs`]).
    pub jobs: usize,
    /// Time limit per submission, from the request to the answer (a worker's start-up, paid
    /// once, has [`STARTUP_TIMEOUT`] of its own).
    pub timeout: Duration,
    /// Reuse the results stored in `out` whose fingerprint still matches.
    pub resume: bool,
    /// The output folder: each submission's images and `resume.json` go to `OUT/<id>/`.
    pub out: Option<PathBuf>,
    /// What each worker's grader is built from.
    pub grade: GradeConfig,
    /// The shadegrade executable that runs the workers; `None` is this executable
    /// (`std::env::current_exe`). A program embedding the library names the binary here.
    pub program: Option<PathBuf>,
    /// A file the workers' stderr (and stray stdout) is appended to; `None` inherits stderr.
    pub worker_log: Option<PathBuf>,
    /// Each worker's data limit in MiB (`batch/limits.rs` says why and how it was measured).
    pub worker_memory_mib: u64,
}

impl Default for BatchOptions {
    fn default() -> BatchOptions {
        BatchOptions {
            jobs: default_jobs(),
            timeout: DEFAULT_TIMEOUT,
            resume: false,
            out: None,
            grade: GradeConfig::default(),
            program: None,
            worker_log: None,
            worker_memory_mib: limits::DEFAULT_DATA_MIB,
        }
    }
}

/// One worker per CPU, at least one.
pub fn default_jobs() -> usize {
    crate::parallel::cores()
}

/// The serializable part of [`GradeOptions`]: what a worker builds its grader from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradeConfig {
    /// The rubric file; `None` is the built-in HW#22 rubric.
    #[serde(default)]
    pub rubric: Option<PathBuf>,
    /// The vertex and fragment shaders to grade, by name, when a program has several.
    #[serde(default)]
    pub vertex_name: Option<String>,
    #[serde(default)]
    pub fragment_name: Option<String>,
    /// The speed-accuracy preset (`--quality`).
    #[serde(default)]
    pub quality: Quality,
    /// `--bind NAME=ROLE`.
    #[serde(default)]
    pub bind: std::collections::BTreeMap<String, String>,
    /// `--backend`.
    #[serde(default)]
    pub backend: crate::render::BackendChoice,
    /// Threads per worker for the CPU backend (`None`: the CPUs); the batch gives each of its
    /// workers its share of the CPUs.
    #[serde(default)]
    pub threads: Option<usize>,
}

impl GradeConfig {
    /// The rubric this configuration names.
    pub fn load_rubric(&self) -> Result<Rubric, SceneError> {
        match &self.rubric {
            Some(path) => rubric::load(path),
            None => Ok(Rubric::builtin()),
        }
    }

    /// The grader's options, with the rubric loaded.
    pub fn grade_options(&self) -> Result<GradeOptions, SceneError> {
        let mut options = GradeOptions::new(self.load_rubric()?);
        options.vertex_name.clone_from(&self.vertex_name);
        options.fragment_name.clone_from(&self.fragment_name);
        options.quality = self.quality;
        options.bind.clone_from(&self.bind);
        options.backend = self.backend;
        options.threads = self.threads;
        Ok(options)
    }
}

/// The backend as the results name it (`Provenance::backend`): `gpu`, `cpu` or `auto`, as
/// `--backend` spells it.
pub fn backend_name(choice: crate::render::BackendChoice) -> &'static str {
    match choice {
        crate::render::BackendChoice::Gpu => "gpu",
        crate::render::BackendChoice::Cpu => "cpu",
        crate::render::BackendChoice::Auto => "auto",
    }
}

/// What the `worker` subcommand is started with (`--config`, as JSON).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkerConfig {
    #[serde(default)]
    pub grade: GradeConfig,
    /// The batch's output folder: each submission's images go to `OUT/<id>/`.
    #[serde(default)]
    pub out_dir: Option<PathBuf>,
    /// The resource limits the worker puts on itself.
    #[serde(default)]
    pub limits: WorkerLimits,
}
