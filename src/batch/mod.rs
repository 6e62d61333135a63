//! A batch: many submissions graded in worker processes, so that a shader that hangs the GPU
//! call or crashes the driver costs only its own grade; and [`grade_one`], one submission in
//! this process (grading, then the reports' words and images), which `check`, each worker and
//! the viewer all use.
//!
//! The parent ([`run`]) starts up to `jobs` workers, each a child process of the shadegrade
//! executable running the hidden `worker` subcommand ([`serve`]). A worker builds one
//! [`Grader`](crate::grade::Grader) (device, reference images: paid once per worker, not once
//! per student) and then grades one submission per request, over the JSON-lines
//! [`protocol`]. Each submission has a time limit. When a worker does not answer in time it is
//! killed, the submission is a [`Status::Timeout`], and a fresh worker takes the next one;
//! when a worker dies (EOF, a signal) or answers garbage, the submission is
//! [`Status::Crashed`]. A panic inside grading is caught in the worker and is a `Crashed`
//! result too. Workers put [`limits`] on themselves.
//!
//! With an output folder each result is kept, as soon as it is known, in the [`resume`] store;
//! `resume` reuses every stored result whose fingerprint still matches (crashes are graded
//! again: a worker killed by Ctrl-C looks the same). Results come back in input order.
//! [`run`] writes no report: the caller writes them from the batch it returns.
//!
//! Tests: `tests/batch.rs`.

pub mod limits;
mod one;
mod options;
pub mod protocol;
pub mod resume;
pub mod shard;
mod worker;

pub use one::grade_one;
pub use options::{
    BatchOptions, DEFAULT_TIMEOUT, GradeConfig, STARTUP_TIMEOUT, WorkerConfig, backend_name,
    default_jobs,
};
pub use resume::{Fnv1a64, STORED_RESULT, fingerprint, rubric_hash};
pub use worker::{FAULT_VARIABLE, serve, strike_test_fault};

use std::collections::HashSet;
use std::io;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::thread;

use crate::checks::NotGraded;
use crate::grade::GradeError;
use crate::intake::ClassEntry;
use crate::result::{BatchResult, Provenance, Status, SubmissionResult};
use crate::scene::SceneError;
use limits::WorkerLimits;
use resume::Stored;
use worker::{Event, Launch, Shared, Unfinished};

/// One finished submission, as [`run`] reports it to its progress callback.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Submissions finished so far, this one included.
    pub done: usize,
    pub total: usize,
    pub submission: &'a SubmissionResult,
    /// Taken from a previous run's `resume.json` (`resume`), not graded again.
    pub resumed: bool,
}

/// Why a batch could not run. A submission that fails is a result, never one of these.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// The rubric cannot be read or is not valid.
    #[error(transparent)]
    Rubric(#[from] SceneError),
    /// In a worker: the grader cannot be built (no adapter, the reference does not render).
    #[error(transparent)]
    Grader(#[from] GradeError),
    /// Two submissions have the same id (and would share a folder and a row).
    #[error("two submissions have the id `{0}`")]
    DuplicateId(String),
    /// An id that cannot be a folder name inside the output folder (`..`, `a/b`).
    #[error("the submission id `{0}` cannot name a folder in the output folder")]
    InvalidId(String),
    /// The executable that runs the workers cannot be found.
    #[error("cannot find the shadegrade executable to run grading workers: {0}")]
    Program(io::Error),
    /// A worker could not start or did not get ready (no device, a broken installation).
    #[error("a grading worker could not start: {0}")]
    WorkerStart(String),
    /// A file of the output folder cannot be written.
    #[error("cannot write {path}: {source}")]
    Write { path: PathBuf, source: io::Error },
    /// In a worker: a request line that is not a [`protocol::Request`].
    #[error("the worker got a request it cannot read: {0}")]
    Request(serde_json::Error),
    /// In a worker: stdin or stdout failed.
    #[error("the worker cannot talk to its parent: {0}")]
    Pipe(#[from] io::Error),
}

/// Grades `entries` in worker processes and returns their results in input order. An entry the
/// class lister refused (a link out of the class folder) is `invalid_input` without a worker.
///
/// `progress` is called on this thread once per submission as it finishes (resumed ones
/// first). Ids must be unique, and with an output folder each must be a plain folder name.
pub fn run(
    entries: &[ClassEntry],
    options: &BatchOptions,
    mut progress: impl FnMut(Progress<'_>),
) -> Result<BatchResult, BatchError> {
    let rubric = options.grade.load_rubric()?;
    check_ids(entries, options.out.is_some())?;
    let mut grade = options.grade.clone();
    // Workers run in this folder too, but an absolute path survives a later `cd` in a script.
    grade.rubric = grade.rubric.map(|path| std::path::absolute(&path).unwrap_or(path));
    let config_key = resume::config_key(&grade);
    let hash = rubric_hash(&rubric);
    let backend = backend_name(grade.backend);
    // Every result says what graded it; a result not rendered at all says so.
    let stamped = |mut result: SubmissionResult, renderer: &str| {
        result.provenance =
            Some(Provenance::new(&rubric.name, &hash, backend, renderer.to_owned()));
        result
    };

    let total = entries.len();
    let mut results: Vec<Option<SubmissionResult>> = vec![None; total];
    let mut fingerprints: Vec<String> = Vec::new();
    // The renderers of this run's workers, each once, in the order they got ready; else the
    // renderer of the stored results (everything resumed). Workers normally all get the same,
    // but one that finds no Vulkan adapter renders with wgpu's GL backend, and the document
    // must say so rather than name only the first worker's.
    let mut renderers: Vec<String> = Vec::new();
    let mut stored_renderer: Option<String> = None;
    let mut done = 0;
    for (index, entry) in entries.iter().enumerate() {
        if let Some(refusal) = &entry.refused {
            let why = NotGraded::Unreadable { error: refusal.to_string() };
            let result = crate::report::words::unfinished_result(
                &entry.id,
                &entry.path,
                Status::InvalidInput,
                why,
                &rubric,
                0.0,
            );
            let result = stamped(shown_relative(result, entry), "none (not rendered)");
            done += 1;
            progress(Progress { done, total, submission: &result, resumed: false });
            results[index] = Some(result);
        }
    }
    if let Some(out) = &options.out {
        for (index, entry) in entries.iter().enumerate() {
            let fingerprint = resume::submission_fingerprint(&config_key, &entry.path);
            if options.resume
                && results[index].is_none()
                && let Some(stored) = resume::read_stored(&out.join(&entry.id).join(STORED_RESULT))
                && stored.fingerprint == fingerprint
                && stored.result.status != Status::Crashed
                && resume::images_intact(&out.join(&entry.id), &stored.result)
            {
                let mut result = stored.result;
                result.id.clone_from(&entry.id);
                result.path.clone_from(&entry.path);
                // The fingerprint covers the version, the configuration and the rubric, so
                // only the renderer can differ from this run's, and the store keeps it.
                let result = stamped(shown_relative(result, entry), &stored.renderer);
                stored_renderer.get_or_insert(stored.renderer);
                done += 1;
                progress(Progress { done, total, submission: &result, resumed: true });
                results[index] = Some(result);
            }
            fingerprints.push(fingerprint);
        }
    }

    let pending: Vec<usize> = (0..total).filter(|&index| results[index].is_none()).collect();
    let mut failure: Option<BatchError> = None;
    if !pending.is_empty() {
        let program = match &options.program {
            Some(program) => program.clone(),
            None => std::env::current_exe().map_err(BatchError::Program)?,
        };
        let limits = WorkerLimits::for_batch(options.timeout, options.worker_memory_mib);
        // Each worker draws on its share of the CPUs, so the workers together use them all
        // once (the CPU backend; the GPU backend ignores it).
        let workers = options.jobs.clamp(1, pending.len());
        let mut grade = grade;
        grade.threads.get_or_insert((default_jobs() / workers).max(1));
        let worker_config = WorkerConfig { grade, out_dir: options.out.clone(), limits };
        let launch = Launch {
            program,
            config: serde_json::to_string(&worker_config).expect("the worker config serializes"),
            log: options.worker_log.clone(),
            startup_timeout: options.timeout.max(STARTUP_TIMEOUT),
        };
        let unfinished = Unfinished { rubric: rubric.clone(), timeout: options.timeout, limits };
        let shared = Shared {
            entries,
            pending: &pending,
            next: AtomicUsize::new(0),
            stop: AtomicBool::new(false),
            launch,
            unfinished,
        };
        let stop = &shared.stop;
        let (events, received) = mpsc::channel::<Event>();
        thread::scope(|scope| {
            for _ in 0..workers {
                let events = events.clone();
                let shared = &shared;
                scope.spawn(move || shared.drive(&events));
            }
            drop(events);
            for event in received {
                match event {
                    Event::Ready(description) => {
                        if !renderers.contains(&description) {
                            renderers.push(description);
                        }
                    }
                    Event::Failed(error) => {
                        stop.store(true, Ordering::SeqCst);
                        failure.get_or_insert(error);
                    }
                    Event::Done { index, result, renderer: description } => {
                        let result =
                            stamped(shown_relative(*result, &entries[index]), &description);
                        if let Some(out) = &options.out {
                            let stored = Stored {
                                fingerprint: fingerprints[index].clone(),
                                renderer: description,
                                result: result.clone(),
                            };
                            if let Err(error) = resume::write_stored(out, &result.id, &stored) {
                                stop.store(true, Ordering::SeqCst);
                                failure.get_or_insert(error);
                            }
                        }
                        done += 1;
                        progress(Progress { done, total, submission: &result, resumed: false });
                        results[index] = Some(result);
                    }
                }
            }
        });
    }
    if let Some(error) = failure {
        return Err(error);
    }
    let submissions = results
        .into_iter()
        .map(|result| result.expect("every submission was graded or resumed"))
        .collect();
    let renderer = if renderers.is_empty() {
        stored_renderer.unwrap_or_else(|| "none".to_owned())
    } else {
        renderers.join("; ")
    };
    let provenance = Provenance::new(&rubric.name, &hash, backend, renderer);
    Ok(BatchResult::new(provenance, rubric.max_score(), submissions))
}

/// `result` as the outputs show it: its path from the class folder's name on
/// ([`ClassEntry::shown`]), and so every file name and message that names a file of the
/// submission (diagnostics, their rendered source lines, notes), so that no output carries the
/// instructor's own folders. Text from the student's files is not changed: only the path the
/// grader was given appears where it is replaced.
fn shown_relative(mut result: SubmissionResult, entry: &ClassEntry) -> SubmissionResult {
    let given = entry.path.to_string_lossy().into_owned();
    let shown = entry.shown.to_string_lossy().into_owned();
    result.path.clone_from(&entry.shown);
    if given.is_empty() || given == shown {
        return result;
    }
    let replace = |text: &mut String| {
        if text.contains(&given) {
            *text = text.replace(&given, &shown);
        }
    };
    for check in &mut result.checks {
        replace(&mut check.message);
    }
    for mistake in &mut result.mistakes {
        replace(&mut mistake.message);
    }
    for diagnostic in &mut result.diagnostics {
        replace(&mut diagnostic.file);
        replace(&mut diagnostic.message);
        replace(&mut diagnostic.rendered);
    }
    for binding in &mut result.bindings {
        replace(&mut binding.evidence);
    }
    result.review.iter_mut().for_each(replace);
    replace(&mut result.pair);
    result
}

/// Ids are unique, and name one folder each when there is an output folder.
fn check_ids(entries: &[ClassEntry], with_folders: bool) -> Result<(), BatchError> {
    let mut seen = HashSet::new();
    for entry in entries {
        let id = &entry.id;
        if !seen.insert(id.as_str()) {
            return Err(BatchError::DuplicateId(id.clone()));
        }
        let mut components = Path::new(id).components();
        let single =
            matches!(components.next(), Some(Component::Normal(_))) && components.next().is_none();
        if with_folders && !single {
            return Err(BatchError::InvalidId(id.clone()));
        }
    }
    Ok(())
}
