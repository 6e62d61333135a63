//! A batch: many submissions graded in worker processes, so that a shader that hangs the GPU
//! call or crashes the driver costs only its own grade.
//!
//! The parent ([`run`]) starts up to `jobs` workers, each a child process of the shadegrade
//! executable running the hidden `worker` subcommand ([`serve`]). A worker builds one
//! [`Grader`] (device, reference images: paid once per worker, not once per student) and then
//! grades one submission per request. The protocol is JSON lines:
//!
//! - parent to worker (stdin), one [`Request`] per line: `{"id": "alice", "path": "class/alice"}`;
//! - worker to parent (stdout), one [`Reply`] per line: first `{"ready": {"renderer": ".."}}`
//!   once the grader is built, then `{"result": {..SubmissionResult..}}` for each request, in
//!   request order. A stdout line that does not start with `{` is stray output (a driver that
//!   prints) and goes to the worker log; a `{` line that does not parse is a crash.
//!
//! Each submission has a time limit. When a worker does not answer in time it is killed,
//! the submission is a [`Status::Timeout`], and a fresh worker takes the next one; when a
//! worker dies (EOF, a signal) or answers garbage, the submission is [`Status::Crashed`]. A
//! panic inside [`Grader::grade`] is caught in the worker and is a `Crashed` result too.
//!
//! With an output folder each result is written, as soon as it is known, to
//! `OUT/<id>/resume.json` (atomically) with a [`fingerprint`] of the submission's files and of
//! the grading configuration; `resume` reuses every stored result whose fingerprint still
//! matches (crashes are graded again: a worker killed by Ctrl-C looks the same), so an
//! interrupted run loses nothing it had finished. Results come back in input order.
//!
//! Tests: `tests/batch.rs`.

use std::collections::HashSet;
use std::fs;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::num::NonZeroUsize;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Component, Path, PathBuf};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::limits::{self, WorkerLimits};
use super::one::{GradeError, GradeOptions, Grader, Quality};
use super::result::{BatchResult, CheckResult, Status, SubmissionResult};
use crate::scene::SceneError;
use crate::scene::rubric::{self, Rubric};

/// The time limit per submission when none is given (`grade --timeout`).
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(60);

/// How long a worker may take to build its grader (device, reference images) before it counts
/// as unable to start; a longer per-submission limit raises it.
pub const STARTUP_TIMEOUT: Duration = Duration::from_secs(120);

/// How long a worker may take to exit once its stdin is closed before it is killed.
const EXIT_GRACE: Duration = Duration::from_secs(5);

/// The file in `OUT/<id>/` that keeps one submission's result for `resume`.
pub const STORED_RESULT: &str = "resume.json";

/// The id of the one check of a submission that was not graded to the end, when the rubric
/// has no checks (else each rubric check is there, at 0).
pub const GRADING_CHECK: &str = "grading";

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
    /// The output folder: `OUT/results.json`, and `OUT/<id>/` per submission.
    pub out: Option<PathBuf>,
    /// What each worker's grader is built from.
    pub grade: GradeConfig,
    /// The shadegrade executable that runs the workers; `None` is this executable
    /// (`std::env::current_exe`). A program embedding the library names the binary here.
    pub program: Option<PathBuf>,
    /// A file the workers' stderr (and stray stdout) is appended to; `None` inherits stderr.
    pub worker_log: Option<PathBuf>,
    /// Each worker's data limit in MiB (`grade/limits.rs` says why and how it was measured).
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
            worker_memory_mib: super::limits::DEFAULT_DATA_MIB,
        }
    }
}

/// One worker per CPU, at least one.
pub fn default_jobs() -> usize {
    thread::available_parallelism().map_or(1, NonZeroUsize::get)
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
}

impl GradeConfig {
    /// The rubric this configuration names.
    pub fn load_rubric(&self) -> Result<Rubric, SceneError> {
        match &self.rubric {
            Some(path) => rubric::load(path),
            None => Ok(Rubric::builtin()),
        }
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

impl WorkerConfig {
    /// The grader's options, with the rubric loaded (and no image folder: [`serve`] names
    /// each submission's own).
    pub fn grade_options(&self) -> Result<GradeOptions, SceneError> {
        let mut options = GradeOptions::new(self.grade.load_rubric()?);
        options.vertex_name.clone_from(&self.grade.vertex_name);
        options.fragment_name.clone_from(&self.grade.fragment_name);
        options.quality = self.grade.quality;
        Ok(options)
    }
}

/// One line from the parent to a worker: grade this submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Request {
    pub id: String,
    pub path: PathBuf,
}

/// One line from a worker to the parent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reply {
    /// The grader is built; requests may follow. Sent once, first.
    Ready { renderer: String },
    /// The answer to one request, in request order.
    Result(Box<SubmissionResult>),
}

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
    /// In a worker: a request line that is not a [`Request`].
    #[error("the worker got a request it cannot read: {0}")]
    Request(serde_json::Error),
    /// In a worker: stdin or stdout failed.
    #[error("the worker cannot talk to its parent: {0}")]
    Pipe(#[from] io::Error),
}

/// Grades `entries` (id, path) in worker processes and returns their results in input order.
///
/// `progress` is called on this thread once per submission as it finishes (resumed ones
/// first). Ids must be unique, and with an output folder each must be a plain folder name.
pub fn run(
    entries: &[(String, PathBuf)],
    options: &BatchOptions,
    mut progress: impl FnMut(Progress<'_>),
) -> Result<BatchResult, BatchError> {
    let rubric = options.grade.load_rubric()?;
    check_ids(entries, options.out.is_some())?;
    if let Some(out) = &options.out {
        fs::create_dir_all(out)
            .map_err(|source| BatchError::Write { path: out.clone(), source })?;
    }
    let max_score = rubric.max_score();
    let mut grade = options.grade.clone();
    // Workers run in this folder too, but an absolute path survives a later `cd` in a script.
    grade.rubric = grade.rubric.map(|path| std::path::absolute(&path).unwrap_or(path));
    let config_key = config_key(&grade);

    let total = entries.len();
    let mut results: Vec<Option<SubmissionResult>> = vec![None; total];
    let mut fingerprints: Vec<String> = Vec::new();
    // The renderer of this run's workers; else of the stored results (everything resumed).
    let mut renderer: Option<String> = None;
    let mut stored_renderer: Option<String> = None;
    let mut done = 0;
    if let Some(out) = &options.out {
        for (index, (id, path)) in entries.iter().enumerate() {
            let fingerprint = submission_fingerprint(&config_key, path);
            if options.resume
                && let Some(stored) = read_stored(&out.join(id).join(STORED_RESULT))
                && stored.fingerprint == fingerprint
                && stored.result.status != Status::Crashed
            {
                let mut result = stored.result;
                result.id.clone_from(id);
                result.path.clone_from(path);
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
        let worker_config = WorkerConfig { grade, out_dir: options.out.clone(), limits };
        let launch = Launch {
            program,
            config: serde_json::to_string(&worker_config).expect("the worker config serializes"),
            log: options.worker_log.clone(),
            startup_timeout: options.timeout.max(STARTUP_TIMEOUT),
        };
        let unfinished =
            Unfinished { checks: rubric.checks.clone(), timeout: options.timeout, limits };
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
            for _ in 0..options.jobs.clamp(1, pending.len()) {
                let events = events.clone();
                let shared = &shared;
                scope.spawn(move || shared.drive(&events));
            }
            drop(events);
            for event in received {
                match event {
                    Event::Ready(description) => {
                        renderer.get_or_insert(description);
                    }
                    Event::Failed(error) => {
                        stop.store(true, Ordering::SeqCst);
                        failure.get_or_insert(error);
                    }
                    Event::Done { index, result, renderer: description } => {
                        if let Some(out) = &options.out {
                            let stored = Stored {
                                fingerprint: fingerprints[index].clone(),
                                renderer: description,
                                result: result.clone(),
                            };
                            if let Err(error) = write_stored(out, &result.id, &stored) {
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

    let batch = BatchResult {
        tool: "shadegrade".to_owned(),
        version: env!("CARGO_PKG_VERSION").to_owned(),
        rubric: rubric.name.clone(),
        max_score,
        renderer: renderer.or(stored_renderer).unwrap_or_else(|| "none".to_owned()),
        submissions: results
            .into_iter()
            .map(|result| result.expect("every submission was graded or resumed"))
            .collect(),
    };
    if let Some(out) = &options.out {
        write_atomic(&out.join("results.json"), crate::report::json::to_json(&batch).as_bytes())?;
    }
    Ok(batch)
}

/// Serves requests from `input` until it closes, writing one [`Reply`] line per request to
/// `output` after a first `ready` line: the body of the hidden `worker` subcommand.
///
/// A panic while grading is caught and answered as a `Crashed` result; the grader is then
/// built again, since the panic may have left it half-way through a render.
pub fn serve(
    config: &WorkerConfig,
    input: impl BufRead,
    mut output: impl Write,
) -> Result<(), BatchError> {
    limits::apply_for_life(&config.limits);
    let options = config.grade_options()?;
    let fault = Fault::from_environment();
    let mut grader = Grader::new(options.clone())?;
    // The catalogue variants are rendered before the worker says it is ready, so that the
    // first student's time limit does not pay for them.
    grader.prepare_diagnosis();
    write_reply(&mut output, &Reply::Ready { renderer: grader.renderer_description() })?;
    for line in input.lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let request: Request = serde_json::from_str(&line).map_err(BatchError::Request)?;
        let started = Instant::now();
        // The grader writes a submission's images into the folder its options name.
        grader.options.out_dir = config.out_dir.as_ref().map(|out| out.join(&request.id));
        limits::apply_for_submission(&config.limits);
        let graded = panic::catch_unwind(AssertUnwindSafe(|| {
            fault.strike(&request.id);
            grader.grade(&request.id, &request.path)
        }));
        match graded {
            Ok(result) => write_reply(&mut output, &Reply::Result(Box::new(result)))?,
            Err(payload) => {
                let what = payload
                    .downcast_ref::<&str>()
                    .map(|text| (*text).to_owned())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "a panic".to_owned());
                let message = format!(
                    "The grader failed on this submission (internal error: {what}). This is \
                     not a mistake in your shaders; tell your instructor."
                );
                let checks = &options.rubric.checks;
                let result = unfinished_result(
                    &request,
                    Status::Crashed,
                    checks,
                    started.elapsed(),
                    &message,
                );
                // Answer first: if the grader cannot be built again, the parent still has this
                // submission's result, and sees the next worker fail to start.
                write_reply(&mut output, &Reply::Result(Box::new(result)))?;
                grader = Grader::new(options.clone())?;
                grader.prepare_diagnosis();
            }
        }
    }
    Ok(())
}

/// The environment variable of the test hook [`Fault`].
pub const FAULT_VARIABLE: &str = "SHADEGRADE_TEST_FAULT";

/// A test hook, read only by the hidden `worker` subcommand: `SHADEGRADE_TEST_FAULT=KIND:ID`
/// makes the worker misbehave when asked to grade submission `ID`, so that the tests reach the
/// paths no honest submission should (a bug of the grader itself). `KIND` is `panic` (the
/// grader panics: the submission is `crashed` and the worker goes on) or `hang` (the worker
/// says so on stderr, then sleeps for ever: the parent's time limit kills it). Unset, or any
/// other value, does nothing.
#[derive(Debug, Clone, Default)]
struct Fault {
    kind: String,
    id: String,
}

impl Fault {
    fn from_environment() -> Fault {
        let value = std::env::var(FAULT_VARIABLE).unwrap_or_default();
        let (kind, id) = value.split_once(':').unwrap_or_default();
        Fault { kind: kind.to_owned(), id: id.to_owned() }
    }

    fn strike(&self, id: &str) {
        if self.id != id {
            return;
        }
        match self.kind.as_str() {
            "panic" => panic!("{FAULT_VARIABLE} asked for a panic on {id}"),
            "hang" => {
                eprintln!("{FAULT_VARIABLE}: hanging on {id}");
                loop {
                    thread::sleep(Duration::from_secs(3600));
                }
            }
            _ => {}
        }
    }
}

/// One line, written at once and flushed, so that the parent never waits on a buffer.
fn write_reply(output: &mut impl Write, reply: &Reply) -> io::Result<()> {
    let mut line = serde_json::to_vec(reply).unwrap_or_else(|_| {
        // Only a path that is not UTF-8 fails to serialize, and requests come as UTF-8 JSON:
        // send the path lossily rather than no answer at all.
        let Reply::Result(result) = reply else { unreachable!("a ready line always serializes") };
        let mut lossy = result.clone();
        lossy.path = PathBuf::from(lossy.path.to_string_lossy().into_owned());
        serde_json::to_vec(&Reply::Result(lossy)).expect("a result with UTF-8 paths serializes")
    });
    line.push(b'\n');
    output.write_all(&line)?;
    output.flush()
}

/// The result of a submission that was not graded to the end, shaped as the grader shapes a
/// submission it cannot render: every rubric check at 0 of its points, the `compile` check (or
/// the first) saying why in words for the student, the others "not checked".
fn unfinished_result(
    request: &Request,
    status: Status,
    checks: &[rubric::Check],
    elapsed: Duration,
    message: &str,
) -> SubmissionResult {
    let main = checks.iter().position(|check| check.id == "compile").unwrap_or(0);
    let mut results: Vec<CheckResult> = checks
        .iter()
        .enumerate()
        .map(|(index, check)| CheckResult {
            id: check.id.clone(),
            score: 0.0,
            max_score: check.points,
            passed: false,
            message: if index == main {
                message.to_owned()
            } else {
                "not checked: grading did not finish".to_owned()
            },
        })
        .collect();
    if results.is_empty() {
        results.push(CheckResult {
            id: GRADING_CHECK.to_owned(),
            score: 0.0,
            max_score: 0.0,
            passed: false,
            message: message.to_owned(),
        });
    }
    SubmissionResult {
        id: request.id.clone(),
        path: request.path.clone(),
        status,
        score: 0.0,
        max_score: checks.iter().map(|check| check.points).sum(),
        checks: results,
        mistakes: Vec::new(),
        diagnostics: Vec::new(),
        images: Vec::new(),
        pair: String::new(),
        seconds: elapsed.as_secs_f64(),
    }
}

/// What the parent knows for making results of submissions a worker did not finish.
struct Unfinished {
    checks: Vec<rubric::Check>,
    timeout: Duration,
    limits: WorkerLimits,
}

impl Unfinished {
    fn timeout(&self, request: &Request) -> SubmissionResult {
        let message = format!(
            "Grading stopped after {} s, the time limit: a shader probably loops forever (or \
             for far too long). Check that every loop in your shaders ends.",
            seconds_text(self.timeout)
        );
        unfinished_result(request, Status::Timeout, &self.checks, self.timeout, &message)
    }

    fn crashed(&self, request: &Request, elapsed: Duration, what: &str) -> SubmissionResult {
        let message = match self.limits.explain(what) {
            Some(limit) => format!(
                "The grader crashed while running your shaders: {what}; {limit}. Look for \
                 something in your shaders that needs far more memory or time than the \
                 lecture's program."
            ),
            None => format!(
                "The grader crashed while running your shaders: {what}. This is usually a \
                 graphics driver crash, not a mistake the rubric knows; tell your instructor."
            ),
        };
        unfinished_result(request, Status::Crashed, &self.checks, elapsed, &message)
    }

    fn invalid_name(&self, request: &Request) -> SubmissionResult {
        let message = "The submission's file name is not valid UTF-8, so it could not be \
                       graded; rename it.";
        unfinished_result(request, Status::InvalidInput, &self.checks, Duration::ZERO, message)
    }
}

/// `60`, `1.5`, `0.25`: seconds as a person writes them.
fn seconds_text(duration: Duration) -> String {
    let milliseconds = duration.as_millis();
    if milliseconds.is_multiple_of(1000) {
        format!("{}", milliseconds / 1000)
    } else {
        format!("{}", duration.as_secs_f64())
    }
}

/// What a driver thread tells the thread that called [`run`].
enum Event {
    Ready(String),
    Done { index: usize, result: SubmissionResult, renderer: String },
    Failed(BatchError),
}

/// How to start a worker.
struct Launch {
    program: PathBuf,
    config: String,
    log: Option<PathBuf>,
    startup_timeout: Duration,
}

/// What the driver threads share.
struct Shared<'a> {
    entries: &'a [(String, PathBuf)],
    /// Indices into `entries` still to grade, in input order.
    pending: &'a [usize],
    /// The next position in `pending` to take.
    next: AtomicUsize,
    /// Set when the batch cannot go on (a worker cannot start, a result cannot be written).
    stop: AtomicBool,
    launch: Launch,
    unfinished: Unfinished,
}

impl Shared<'_> {
    /// One driver thread: takes the next pending submission, hands it to its worker (starting one
    /// when it has none), and reports the result, until none is left or the batch stops.
    fn drive(&self, events: &mpsc::Sender<Event>) {
        let mut worker: Option<Worker> = None;
        while !self.stop.load(Ordering::SeqCst) {
            let Some(&index) = self.pending.get(self.next.fetch_add(1, Ordering::SeqCst)) else {
                break;
            };
            let (id, path) = &self.entries[index];
            let request = Request { id: id.clone(), path: path.clone() };
            let current = match worker.take() {
                Some(current) => current,
                None => match Worker::start(&self.launch) {
                    Ok(started) => {
                        let _ = events.send(Event::Ready(started.renderer.clone()));
                        started
                    }
                    Err(error) => {
                        let _ = events.send(Event::Failed(error));
                        self.stop.store(true, Ordering::SeqCst);
                        break;
                    }
                },
            };
            let renderer = current.renderer.clone();
            let (result, kept) = current.grade(&request, &self.unfinished);
            worker = kept;
            if events.send(Event::Done { index, result, renderer }).is_err() {
                break;
            }
        }
        if let Some(worker) = worker {
            worker.finish();
        }
    }
}

/// What a worker's stdout brought.
enum Line {
    Reply(Reply),
    Garbled(String),
    Closed,
}

/// A running worker process, as the parent sees it.
struct Worker {
    child: Child,
    stdin: ChildStdin,
    lines: mpsc::Receiver<Line>,
    renderer: String,
}

impl Worker {
    /// Starts a worker and waits for its `ready` line.
    fn start(launch: &Launch) -> Result<Worker, BatchError> {
        let log = match &launch.log {
            Some(path) => Some(
                fs::OpenOptions::new()
                    .create(true)
                    .append(true)
                    .open(path)
                    .map_err(|source| BatchError::Write { path: path.clone(), source })?,
            ),
            None => None,
        };
        let stderr = match &log {
            Some(file) => Stdio::from(file.try_clone().map_err(|source| BatchError::Write {
                path: launch.log.clone().unwrap_or_default(),
                source,
            })?),
            None => Stdio::inherit(),
        };
        let mut child = Command::new(&launch.program)
            .args(["worker", "--config", &launch.config])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(stderr)
            .spawn()
            .map_err(|error| {
                BatchError::WorkerStart(format!("cannot run {}: {error}", launch.program.display()))
            })?;
        let stdin = child.stdin.take().expect("stdin is piped");
        let stdout = child.stdout.take().expect("stdout is piped");
        let (sender, lines) = mpsc::channel();
        // A thread per worker reads its stdout, so that the driver can wait with a time limit.
        thread::spawn(move || read_lines(stdout, log, &sender));
        let mut worker = Worker { child, stdin, lines, renderer: String::new() };
        let answer = worker.lines.recv_timeout(launch.startup_timeout);
        match answer {
            Ok(Line::Reply(Reply::Ready { renderer })) => {
                worker.renderer = renderer;
                Ok(worker)
            }
            Ok(Line::Reply(Reply::Result(_))) | Ok(Line::Garbled(_)) => {
                worker.kill();
                Err(BatchError::WorkerStart("it answered before it was asked".to_owned()))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                worker.kill();
                Err(BatchError::WorkerStart(format!(
                    "it was not ready after {} s",
                    seconds_text(launch.startup_timeout)
                )))
            }
            Ok(Line::Closed) | Err(mpsc::RecvTimeoutError::Disconnected) => {
                let status = worker.kill();
                Err(BatchError::WorkerStart(format!(
                    "it {} before it was ready; its messages are {}",
                    exit_text(status),
                    launch
                        .log
                        .as_ref()
                        .map_or("above".to_owned(), |path| format!("in {}", path.display()))
                )))
            }
        }
    }

    /// Grades one submission. Gives the worker back when it can take the next one.
    fn grade(
        mut self,
        request: &Request,
        unfinished: &Unfinished,
    ) -> (SubmissionResult, Option<Worker>) {
        let started = Instant::now();
        let mut line = serde_json::to_vec(request).unwrap_or_default();
        if line.is_empty() {
            // Only a path that is not UTF-8 cannot travel as JSON.
            return (unfinished.invalid_name(request), Some(self));
        }
        line.push(b'\n');
        if self.stdin.write_all(&line).and_then(|()| self.stdin.flush()).is_err() {
            let status = self.kill();
            let what = format!("the grading process had already ended: it {}", exit_text(status));
            return (unfinished.crashed(request, started.elapsed(), &what), None);
        }
        match self.lines.recv_timeout(unfinished.timeout) {
            Ok(Line::Reply(Reply::Result(result))) if result.id == request.id => {
                (*result, Some(self))
            }
            Ok(Line::Reply(_)) => {
                self.kill();
                let what = "the grading process answered about another submission";
                (unfinished.crashed(request, started.elapsed(), what), None)
            }
            Ok(Line::Garbled(error)) => {
                self.kill();
                let what = format!("the grading process's answer could not be read ({error})");
                (unfinished.crashed(request, started.elapsed(), &what), None)
            }
            Ok(Line::Closed) | Err(mpsc::RecvTimeoutError::Disconnected) => {
                let status = self.kill();
                let what = format!("the grading process {}", exit_text(status));
                (unfinished.crashed(request, started.elapsed(), &what), None)
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                self.kill();
                (unfinished.timeout(request), None)
            }
        }
    }

    /// Kills the worker (it has no children of its own) and reaps it.
    fn kill(&mut self) -> Option<ExitStatus> {
        // A worker that already exited cannot be killed; its status is what matters.
        if let Ok(Some(status)) = self.child.try_wait() {
            return Some(status);
        }
        let _ = self.child.kill();
        self.child.wait().ok()
    }

    /// Closes the worker's stdin, which ends it; kills it if it does not end soon.
    fn finish(self) {
        let Worker { mut child, stdin, .. } = self;
        drop(stdin);
        let deadline = Instant::now() + EXIT_GRACE;
        while Instant::now() < deadline {
            if !matches!(child.try_wait(), Ok(None)) {
                return;
            }
            thread::sleep(Duration::from_millis(10));
        }
        let _ = child.kill();
        let _ = child.wait();
    }
}

/// `exited with status 3`, `was killed by signal: 9 (SIGKILL)`.
fn exit_text(status: Option<ExitStatus>) -> String {
    match status {
        Some(status) if status.code().is_some() => format!("exited with {status}"),
        Some(status) => format!("was killed ({status})"),
        None => "ended in an unknown way".to_owned(),
    }
}

/// Reads a worker's stdout line by line until it closes; stray lines go to the log.
fn read_lines(stdout: impl Read, mut log: Option<fs::File>, sender: &mpsc::Sender<Line>) {
    let mut reader = BufReader::new(stdout);
    loop {
        let mut bytes = Vec::new();
        match reader.read_until(b'\n', &mut bytes) {
            Ok(0) | Err(_) => break,
            Ok(_) => {}
        }
        let text = bytes.trim_ascii();
        let line = if text.is_empty() {
            continue;
        } else if text.starts_with(b"{") {
            match serde_json::from_slice::<Reply>(text) {
                Ok(reply) => Line::Reply(reply),
                Err(error) => Line::Garbled(error.to_string()),
            }
        } else {
            // Output of a library in the worker that prints to stdout: not the protocol.
            let _ = match &mut log {
                Some(file) => file.write_all(&bytes),
                None => io::stderr().write_all(&bytes),
            };
            continue;
        };
        if sender.send(line).is_err() {
            return;
        }
    }
    let _ = sender.send(Line::Closed);
}

/// Ids are unique, and name one folder each when there is an output folder.
fn check_ids(entries: &[(String, PathBuf)], with_folders: bool) -> Result<(), BatchError> {
    let mut seen = HashSet::new();
    for (id, _) in entries {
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

/// A submission's stored result: `OUT/<id>/resume.json`.
#[derive(Debug, Serialize, Deserialize)]
struct Stored {
    /// [`fingerprint`] of the submission's files, mixed with the grading configuration.
    fingerprint: String,
    /// The renderer that graded it.
    renderer: String,
    result: SubmissionResult,
}

fn read_stored(path: &Path) -> Option<Stored> {
    serde_json::from_slice(&fs::read(path).ok()?).ok()
}

fn write_stored(out: &Path, id: &str, stored: &Stored) -> Result<(), BatchError> {
    let folder = out.join(id);
    let path = folder.join(STORED_RESULT);
    fs::create_dir_all(&folder)
        .map_err(|source| BatchError::Write { path: folder.clone(), source })?;
    let mut text = serde_json::to_string_pretty(stored)
        .map_err(|error| BatchError::Write { path: path.clone(), source: error.into() })?;
    text.push('\n');
    write_atomic(&path, text.as_bytes())
}

/// Writes a file atomically (`path.tmp`, then a rename), so that a reader, or a rerun after
/// Ctrl-C, sees the old file or the new one, never half of one.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BatchError> {
    crate::report::files::write_atomic(path, bytes)
        .map_err(|source| BatchError::Write { path: path.to_owned(), source })
}

/// What a stored result depends on besides the submission's files: the tool's version, the
/// worker configuration and the rubric's text.
fn config_key(grade: &GradeConfig) -> Vec<u8> {
    let mut key = format!("shadegrade {}\n", env!("CARGO_PKG_VERSION")).into_bytes();
    key.extend(serde_json::to_vec(grade).expect("the grade config serializes"));
    key.push(b'\n');
    match &grade.rubric {
        Some(path) => key.extend(fs::read(path).unwrap_or_default()),
        None => key.extend(rubric::HW22.as_bytes()),
    }
    key
}

fn submission_fingerprint(config_key: &[u8], path: &Path) -> String {
    let mut hasher = Fnv1a64::new();
    hasher.write_framed(config_key);
    hash_submission(&mut hasher, path);
    format!("fnv1a64:{:016x}", hasher.finish())
}

/// A fingerprint of a submission (a file or a folder): FNV-1a over the relative paths, sizes
/// and contents of its files, in name order, read under intake's containment rules
/// (`intake::files`: nothing outside the submission is read, special files are never opened).
/// It does not depend on where the submission is, on its own name, or on modification times.
pub fn fingerprint(path: &Path) -> u64 {
    let mut hasher = Fnv1a64::new();
    hash_submission(&mut hasher, path);
    hasher.finish()
}

fn hash_submission(hasher: &mut Fnv1a64, path: &Path) {
    let Ok(mut root) = crate::intake::files::Root::new(path) else {
        hasher.write(b"unreadable");
        return;
    };
    let single_file = !root.is_folder();
    for entry in root.walk(&mut Vec::new()) {
        match entry {
            crate::intake::files::Entry::File { path, relative, size } => {
                // A single-file submission's own name is not part of what it is.
                hasher.write_framed(if single_file { b"" } else { relative.as_bytes() });
                hasher.write(b"file");
                hasher.write(&size.to_le_bytes());
                match root.read_for_fingerprint(&path) {
                    Some(bytes) => hasher.write_framed(&bytes),
                    None => hasher.write(b"unread"),
                }
            }
            crate::intake::files::Entry::Skipped { relative, why } => {
                hasher.write_framed(relative.as_bytes());
                hasher.write(b"skipped");
                hasher.write_framed(why.as_bytes());
            }
        }
    }
}

/// The 64-bit FNV-1a hash (Fowler, Noll, Vo), written out because std's `DefaultHasher` may
/// change between Rust releases and stored fingerprints must not.
#[derive(Debug, Clone, Copy)]
pub struct Fnv1a64(u64);

impl Default for Fnv1a64 {
    fn default() -> Fnv1a64 {
        Fnv1a64::new()
    }
}

impl Fnv1a64 {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    pub fn new() -> Fnv1a64 {
        Fnv1a64(Fnv1a64::OFFSET_BASIS)
    }

    pub fn write(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(Fnv1a64::PRIME);
        }
    }

    /// The length, then the bytes: two fields never run into each other.
    fn write_framed(&mut self, bytes: &[u8]) {
        self.write(&(bytes.len() as u64).to_le_bytes());
        self.write(bytes);
    }

    pub fn finish(&self) -> u64 {
        self.0
    }
}
