//! Both ends of a worker: [`serve`], the hidden `worker` subcommand's loop (build a grader,
//! answer requests), and the parent's side, one driver thread per worker that starts it,
//! sends it requests, waits with the time limit, and kills and replaces it when it hangs or
//! dies.
//!
//! Tests: `tests/batch.rs`.

use std::fs;
use std::io::{BufRead, Write};
use std::panic::{self, AssertUnwindSafe};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use super::limits::{self, WorkerLimits};
use super::protocol::{Line, Reply, Request, read_lines, write_reply};
use super::{BatchError, WorkerConfig};
use crate::checks::NotGraded;
use crate::grade::Grader;
use crate::intake::ClassEntry;
use crate::report::images::ImageWriter;
use crate::report::words;
use crate::result::{Status, SubmissionResult};
use crate::scene::rubric::Rubric;

/// How long a worker may take to exit once its stdin is closed before it is killed.
const EXIT_GRACE: Duration = Duration::from_secs(5);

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
    let options = config.grade.grade_options()?;
    let fault = Fault::from_environment();
    let mut grader = Grader::new(options.clone())?;
    // The catalogue variants are rendered before the worker says it is ready, so that the
    // first student's time limit does not pay for them.
    grader.prepare_diagnosis();
    let mut images = ImageWriter::new();
    write_reply(&mut output, &Reply::Ready { renderer: grader.renderer_description() })?;
    for line in input.lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let request: Request = serde_json::from_str(&line).map_err(BatchError::Request)?;
        let started = Instant::now();
        // Each submission's images go to its own folder of the batch's output.
        let out = config.out_dir.as_ref().map(|out| out.join(&request.id));
        limits::apply_for_submission(&config.limits);
        let graded = panic::catch_unwind(AssertUnwindSafe(|| {
            fault.strike(&request.id);
            super::grade_one(&mut grader, &mut images, &request.id, &request.path, out.as_deref())
        }));
        match graded {
            Ok((result, _)) => write_reply(&mut output, &Reply::Result(Box::new(result)))?,
            Err(payload) => {
                let what = payload
                    .downcast_ref::<&str>()
                    .map(|text| (*text).to_owned())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "a panic".to_owned());
                let result = words::unfinished_result(
                    &request.id,
                    &request.path,
                    Status::Crashed,
                    NotGraded::InternalError { what },
                    &options.rubric,
                    started.elapsed().as_secs_f64(),
                );
                // Answer first: if the grader cannot be built again, the parent still has this
                // submission's result, and sees the next worker fail to start.
                write_reply(&mut output, &Reply::Result(Box::new(result)))?;
                grader = Grader::new(options.clone())?;
                grader.prepare_diagnosis();
                images = ImageWriter::new();
            }
        }
    }
    Ok(())
}

/// The environment variable of the worker's test hook: `SHADEGRADE_TEST_FAULT=KIND:ID`
/// (`panic` or `hang`) makes a worker misbehave on submission `ID`, for the tests.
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

/// Runs the test hook of [`FAULT_VARIABLE`] for submission `id`, as a worker does before it
/// grades it; `check` runs it once the shaders have compiled, so that the tests can make a
/// `check --deadline` run out of time. Does nothing unless the variable names `id`.
#[doc(hidden)]
pub fn strike_test_fault(id: &str) {
    Fault::from_environment().strike(id);
}

/// What the parent knows for making results of submissions a worker did not finish.
pub(super) struct Unfinished {
    pub rubric: Rubric,
    pub timeout: Duration,
    pub limits: WorkerLimits,
}

impl Unfinished {
    fn result(
        &self,
        request: &Request,
        status: Status,
        why: NotGraded,
        elapsed: Duration,
    ) -> SubmissionResult {
        let seconds = elapsed.as_secs_f64();
        words::unfinished_result(&request.id, &request.path, status, why, &self.rubric, seconds)
    }

    fn timeout(&self, request: &Request) -> SubmissionResult {
        let why = NotGraded::Timeout { seconds: seconds_text(self.timeout) };
        self.result(request, Status::Timeout, why, self.timeout)
    }

    fn crashed(&self, request: &Request, elapsed: Duration, what: &str) -> SubmissionResult {
        let why = NotGraded::Crashed { what: what.to_owned(), limit: self.limits.explain(what) };
        self.result(request, Status::Crashed, why, elapsed)
    }

    fn invalid_name(&self, request: &Request) -> SubmissionResult {
        self.result(request, Status::InvalidInput, NotGraded::InvalidName, Duration::ZERO)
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
pub(super) enum Event {
    Ready(String),
    Done { index: usize, result: Box<SubmissionResult>, renderer: String },
    Failed(BatchError),
}

/// How to start a worker.
pub(super) struct Launch {
    pub program: PathBuf,
    pub config: String,
    pub log: Option<PathBuf>,
    pub startup_timeout: Duration,
}

/// What the driver threads share.
pub(super) struct Shared<'a> {
    pub entries: &'a [ClassEntry],
    /// Indices into `entries` still to grade, in input order.
    pub pending: &'a [usize],
    /// The next position in `pending` to take.
    pub next: AtomicUsize,
    /// Set when the batch cannot go on (a worker cannot start, a result cannot be written).
    pub stop: AtomicBool,
    pub launch: Launch,
    pub unfinished: Unfinished,
}

impl Shared<'_> {
    /// One driver thread: takes the next pending submission, hands it to its worker (starting one
    /// when it has none), and reports the result, until none is left or the batch stops.
    pub(super) fn drive(&self, events: &mpsc::Sender<Event>) {
        let mut worker: Option<Worker> = None;
        while !self.stop.load(Ordering::SeqCst) {
            let Some(&index) = self.pending.get(self.next.fetch_add(1, Ordering::SeqCst)) else {
                break;
            };
            let entry = &self.entries[index];
            let request = Request { id: entry.id.clone(), path: entry.path.clone() };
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
            if events.send(Event::Done { index, result: Box::new(result), renderer }).is_err() {
                break;
            }
        }
        if let Some(worker) = worker {
            worker.finish();
        }
    }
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
