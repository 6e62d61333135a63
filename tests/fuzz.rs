//! Fuzzing intake, the GLSL rewrite and naga with mutated real inputs: no input may make them
//! panic, hang or allocate without bound.
//!
//! The seeds are real submissions: `submissions/`, `tests/data/intake/`, `tests/data/glsl/` and,
//! when this checkout has it beside the project, `../shared/corpus/submissions` (never copied
//! into the project). A folder of files is one seed (a program and its shader files, or a
//! `.vert`/`.frag` pair), a file alone is one too. Each case is drawn from a fixed-seed PRNG, so
//! every run checks the same cases: one to four mutations (byte flips, insertions, deletions,
//! truncations, duplicated, deleted and swapped lines, splices of one seed into another, tokens
//! that stress the lexer and the rewrite, NUL bytes, invalid UTF-8, byte-order marks, line
//! endings, very long lines, deep nesting) of one file of a seed. The case goes through intake
//! (most in memory, every eighth through a folder on disk), `pick_pair`, `compile_program` on
//! the pair, `compile_shader` on every shader found, and `diag::render` of every diagnostic.
//!
//! The one test is its own parent: run normally, it re-executes this test binary for itself
//! alone with [`CHILD_VARIABLE`] set, and that child limits its own data size before it fuzzes,
//! so a case that allocates without bound ends the child (the parent reports the case it was
//! on) instead of taking the machine. In the child, every case runs on a worker thread under
//! `catch_unwind` and a deadline. The parent checks the child's summary line, so a run that
//! checked no case fails.
//!
//! `SHADEGRADE_FUZZ_CASES=N` runs N cases instead of [`DEFAULT_CASES`];
//! `SHADEGRADE_FUZZ_ONLY=I,J` reruns only those cases (numbers are for the same seeds: with or
//! without the corpus) and `SHADEGRADE_FUZZ_DUMP=DIR` writes their files into DIR;
//! `SHADEGRADE_REQUIRE_CORPUS=1` fails when the corpus is missing. Inputs the fuzzer found
//! are regression tests in [`found`] at the end of this file.

use std::any::Any;
use std::cell::RefCell;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use shadegrade::diag::{self, Diagnostic};
use shadegrade::glsl;
use shadegrade::intake::{self, Submission};
use shadegrade::source::SourceFile;

/// Marks the re-executed test binary as the child that fuzzes.
const CHILD_VARIABLE: &str = "SHADEGRADE_FUZZ_CHILD";

/// The full name of the test, as the child is asked to run it alone.
const TEST_NAME: &str = "fuzz::mutated_inputs_never_panic_hang_or_exhaust_memory";

/// Cases in a plain run: a few thousand, about 70 s of a debug build on two cores.
const DEFAULT_CASES: usize = 3000;

/// The child's data limit (`RLIMIT_DATA`: heap and private writable mappings). Intake and
/// naga need tens of MiB for the largest case; a case that goes past this allocates without
/// bound in all likelihood.
const DATA_LIMIT_BYTES: u64 = 1 << 30;

/// How long one case may take before it counts as a hang. Cases take 25 ms on average; the
/// slowest of the default run (a 262 KB shader) about 3 s of a debug build, alone. The margin
/// is for a CI machine running the other tests beside this one.
const CASE_DEADLINE: Duration = Duration::from_secs(if cfg!(debug_assertions) { 20 } else { 5 });

/// The worker thread's stack: Rust's default for a spawned thread, on which the viewer
/// compiles (the smallest stack any caller of intake and naga gives them).
const WORKER_STACK_BYTES: usize = 2 << 20;

/// A seed's case numbers do not change when other constants do; this one picks the cases.
const BASE_SEED: u64 = 0x5EED_F0CC_2024_0010;

/// At most this many failures are described in full; the rest are counted.
const FAILURES_SHOWN: usize = 12;

#[test]
fn mutated_inputs_never_panic_hang_or_exhaust_memory() {
    if std::env::var_os(CHILD_VARIABLE).is_some() { child() } else { parent() }
}

// ---------------------------------------------------------------------------------------------
// The parent: runs the child under a data limit and an overall timeout, and checks its summary.

fn parent() {
    let wanted = wanted_cases().len();
    let started = Instant::now();
    let mut child = Command::new(std::env::current_exe().expect("the test binary's path"))
        .args(["--exact", TEST_NAME, "--nocapture", "--test-threads", "1"])
        .env(CHILD_VARIABLE, "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the test binary runs itself");
    // Both pipes are drained while the child runs, so a chatty child never blocks on them.
    let stdout = child.stdout.take().unwrap();
    let stderr = child.stderr.take().unwrap();
    let stdout = std::thread::spawn(move || tail_of_lines(stdout, usize::MAX));
    let stderr = std::thread::spawn(move || tail_of_lines(stderr, 40));

    // A backstop only: the child fails a hung case itself after CASE_DEADLINE.
    let overall =
        Duration::from_secs(300) + CASE_DEADLINE + Duration::from_millis(200) * wanted as u32;
    let status = loop {
        if let Some(status) = child.try_wait().expect("waiting for the child") {
            break Some(status);
        }
        if started.elapsed() > overall {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stdout = stdout.join().unwrap();
    let stderr = stderr.join().unwrap();
    let last_case = stderr
        .iter()
        .rev()
        .find_map(|line| line.strip_prefix("fuzz: case "))
        .map_or("none".to_owned(), |case| case.to_owned());
    // Cases are deterministic, so the parent can say what the last one was even when the
    // child died without a word.
    let about_last = last_case.parse::<usize>().map_or(String::new(), |number| {
        let seeds = seeds();
        let pool = pool_of(&seeds);
        Case::generate(number, &seeds, &pool).describe()
    });
    let output = format!(
        "child stdout:\n{}\nchild stderr (last lines):\n{}\nlast case started: {last_case}\n\
         {about_last}",
        stdout.join("\n"),
        stderr.join("\n")
    );
    let Some(status) = status else {
        panic!("the fuzzing child ran past {overall:?} and was killed\n{output}");
    };
    if !status.success() {
        let why = signal_of(&status).map_or(String::new(), |signal| {
            format!(
                " by signal {signal} (an abort or a segfault: a case ran out of the {} MiB data \
                 limit, overflowed the worker's stack, or aborted)",
                DATA_LIMIT_BYTES >> 20
            )
        });
        panic!("the fuzzing child failed ({status}){why}\n{output}");
    }
    // libtest prints `test NAME ... ` without a newline before the test's own output, so the
    // child's lines are found where they start, not only at the start of a line.
    let ours: Vec<&str> =
        stdout.iter().filter_map(|line| line.find("fuzz: ").map(|at| &line[at..])).collect();
    let summary = ours
        .iter()
        .find(|line| line.contains(" cases, "))
        .unwrap_or_else(|| panic!("the child printed no summary line\n{output}"));
    let ran: usize = summary["fuzz: ".len()..]
        .split(' ')
        .next()
        .and_then(|count| count.parse().ok())
        .unwrap_or_else(|| panic!("unreadable summary {summary:?}"));
    assert_eq!(ran, wanted, "the child ran {ran} cases, not {wanted}\n{output}");
    assert!(ran > 0, "no case ran");
    for line in ours {
        eprintln!("{line}");
    }
}

/// The last `keep` lines of a stream (all of them for `usize::MAX`).
fn tail_of_lines(stream: impl std::io::Read, keep: usize) -> Vec<String> {
    let mut lines = std::collections::VecDeque::new();
    for line in BufReader::new(stream).split(b'\n') {
        let Ok(line) = line else { break };
        if lines.len() == keep {
            lines.pop_front();
        }
        lines.push_back(String::from_utf8_lossy(&line).into_owned());
    }
    lines.into()
}

#[cfg(unix)]
fn signal_of(status: &std::process::ExitStatus) -> Option<i32> {
    std::os::unix::process::ExitStatusExt::signal(status)
}

#[cfg(not(unix))]
fn signal_of(_: &std::process::ExitStatus) -> Option<i32> {
    None
}

/// The case numbers this run checks.
fn wanted_cases() -> Vec<usize> {
    if let Ok(only) = std::env::var("SHADEGRADE_FUZZ_ONLY") {
        return only
            .split(',')
            .map(|case| case.trim().parse().expect("SHADEGRADE_FUZZ_ONLY is case numbers"))
            .collect();
    }
    let count = std::env::var("SHADEGRADE_FUZZ_CASES")
        .map_or(DEFAULT_CASES, |count| count.parse().expect("SHADEGRADE_FUZZ_CASES is a number"));
    (0..count).collect()
}

// ---------------------------------------------------------------------------------------------
// The child: fuzzes under its limits.

fn child() {
    let limit = limit_data();
    let started = Instant::now();
    let seeds = seeds();
    let about_seeds = seeds_summary(&seeds);
    let cases = wanted_cases();
    let dump = std::env::var_os("SHADEGRADE_FUZZ_DUMP").map(PathBuf::from);
    let scratch = std::env::temp_dir().join(format!("shadegrade-fuzz-{}", std::process::id()));
    install_panic_hook();

    // The worker runs the cases and says when each starts and ends; this thread is the
    // watchdog. A case past its deadline cannot be stopped, so it ends the run.
    let (sender, received) = mpsc::channel::<Message>();
    let worker_cases = cases.clone();
    let worker_scratch = scratch.clone();
    let worker = std::thread::Builder::new()
        .name("fuzz-worker".to_owned())
        .stack_size(WORKER_STACK_BYTES)
        .spawn(move || {
            let pool = pool_of(&seeds);
            for &number in &worker_cases {
                let case = Case::generate(number, &seeds, &pool);
                if let Some(dump) = &dump {
                    case.write_to(&dump.join(number.to_string()));
                }
                eprintln!("fuzz: case {number}");
                let _ = sender.send(Message::Started { number, about: case.describe() });
                let begun = Instant::now();
                let disk = (number % 8 == 7).then(|| worker_scratch.join(number.to_string()));
                let result = panic::catch_unwind(AssertUnwindSafe(|| run(&case, disk.as_deref())))
                    .map_err(|payload| take_panic_report(payload.as_ref()));
                if let Some(disk) = &disk {
                    let _ = std::fs::remove_dir_all(disk);
                }
                let _ = sender.send(Message::Done { number, result, took: begun.elapsed() });
            }
        })
        .expect("the worker thread starts");

    let mut totals = Totals::default();
    let mut failures = Vec::new();
    let mut current: Option<(usize, String)> = None;
    loop {
        let wait = if current.is_some() { CASE_DEADLINE } else { Duration::from_secs(3600) };
        match received.recv_timeout(wait) {
            Ok(Message::Started { number, about }) => current = Some((number, about)),
            Ok(Message::Done { number, result, took }) => {
                let (_, about) = current.take().expect("a case ends after it starts");
                totals.cases += 1;
                if took > totals.slowest.1 {
                    totals.slowest = (number, took);
                }
                match result {
                    Ok(outcome) => totals.add(&outcome),
                    Err(report) => {
                        failures.push(format!("case {number} panicked: {report}\n{about}"))
                    }
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                let (number, about) = current.take().expect("only a started case times out");
                failures.push(format!(
                    "case {number} did not finish within {CASE_DEADLINE:?} (a hang, or work \
                     that grows much faster than the input)\n{about}"
                ));
                break;
            }
        }
    }
    let hung = totals.cases < cases.len() && failures.iter().any(|f| f.contains("did not finish"));
    if !hung {
        worker.join().expect("the worker ends");
    }
    let _ = std::fs::remove_dir_all(&scratch);

    let elapsed = started.elapsed();
    let per_case = elapsed.as_secs_f64() * 1000.0 / totals.cases.max(1) as f64;
    println!(
        "fuzz: {} cases, {} pairs compiled ({} linked), {} shaders compiled alone, {} with \
         errors, {} through disk; {about_seeds}",
        totals.cases, totals.pairs, totals.linked, totals.shaders, totals.with_errors, totals.disk,
    );
    println!(
        "fuzz: {:.1} s, {per_case:.2} ms per case, slowest case {} ({:.0} ms); peak memory {}; \
         data limit {limit}; {} failures",
        elapsed.as_secs_f64(),
        totals.slowest.0,
        totals.slowest.1.as_secs_f64() * 1000.0,
        peak_memory(),
        failures.len(),
    );
    if !failures.is_empty() {
        let mut report = String::new();
        for failure in failures.iter().take(FAILURES_SHOWN) {
            let _ = writeln!(report, "{failure}\n");
        }
        if failures.len() > FAILURES_SHOWN {
            let _ = writeln!(report, "... and {} more", failures.len() - FAILURES_SHOWN);
        }
        println!("{report}");
        // A hung worker thread cannot be joined: leave without unwinding past it.
        if hung {
            std::process::exit(101);
        }
        panic!("{} of {} fuzz cases failed (reports above)", failures.len(), totals.cases);
    }
}

enum Message {
    Started { number: usize, about: String },
    Done { number: usize, result: Result<Outcome, String>, took: Duration },
}

/// What one case did, for the summary.
#[derive(Default)]
struct Outcome {
    pair: bool,
    linked: bool,
    shaders: usize,
    errors: bool,
    disk: bool,
}

#[derive(Default)]
struct Totals {
    cases: usize,
    pairs: usize,
    linked: usize,
    shaders: usize,
    with_errors: usize,
    disk: usize,
    slowest: (usize, Duration),
}

impl Totals {
    fn add(&mut self, outcome: &Outcome) {
        self.pairs += usize::from(outcome.pair);
        self.linked += usize::from(outcome.linked);
        self.shaders += outcome.shaders;
        self.with_errors += usize::from(outcome.errors);
        self.disk += usize::from(outcome.disk);
    }
}

/// Lowers this process's data limit (and forbids core dumps, so an abort leaves no core file);
/// says what was set.
#[cfg(unix)]
fn limit_data() -> String {
    use rustix::process::{Resource, Rlimit, setrlimit};
    let limit = Rlimit { current: Some(DATA_LIMIT_BYTES), maximum: Some(DATA_LIMIT_BYTES) };
    setrlimit(Resource::Data, limit).expect("the child lowers its own data limit");
    let _ = setrlimit(Resource::Core, Rlimit { current: Some(0), maximum: Some(0) });
    format!("{} MiB", DATA_LIMIT_BYTES >> 20)
}

#[cfg(not(unix))]
fn limit_data() -> String {
    "none (no setrlimit on this system)".to_owned()
}

/// The peak resident memory of this process, from Linux's `/proc`.
fn peak_memory() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| {
            let line = status.lines().find(|line| line.starts_with("VmHWM:"))?;
            let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(format!("{} MiB", kib >> 10))
        })
        .unwrap_or_else(|| "unknown".to_owned())
}

thread_local! {
    /// The last panic on this thread, with its place, as the hook saw it.
    static PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Keeps a panic's message, place and (with `RUST_BACKTRACE=1`) backtrace for the case report,
/// instead of printing it among thousands of passing cases.
fn install_panic_hook() {
    panic::set_hook(Box::new(|info| {
        let backtrace = std::backtrace::Backtrace::capture();
        let mut report = info.to_string();
        if backtrace.status() == std::backtrace::BacktraceStatus::Captured {
            let _ = write!(report, "\n{backtrace}");
        }
        PANIC.with(|panic| *panic.borrow_mut() = Some(report));
    }));
}

fn take_panic_report(payload: &(dyn Any + Send)) -> String {
    PANIC.with(|panic| panic.borrow_mut().take()).unwrap_or_else(|| {
        payload
            .downcast_ref::<&str>()
            .map(|text| text.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned())
    })
}

// ---------------------------------------------------------------------------------------------
// One case through intake, the rewrite, naga and the renderer of diagnostics.

/// Runs a case; `disk` is a scratch folder to write it into and read it back from, for the
/// cases that go through `intake::load`.
fn run(case: &Case, disk: Option<&Path>) -> Outcome {
    let submission = match disk {
        Some(folder) => {
            case.write_to(folder);
            // A seed of one file is a one-file submission; of several, a folder.
            let path = match case.files.as_slice() {
                [only] => folder.join(&only.name),
                _ => folder.to_owned(),
            };
            intake::load(&path).expect("a folder just written can be read")
        }
        None => {
            let root = Path::new("fuzz").join(&case.seed);
            let files = case
                .files
                .iter()
                .map(|file| SourceFile::from_bytes(root.join(&file.name), &file.bytes))
                .collect();
            intake::from_files(&root, files)
        }
    };
    check_maps(&submission);
    let mut outcome = Outcome { disk: disk.is_some(), ..Outcome::default() };
    let mut diagnostics: Vec<Diagnostic> = submission.diagnostics.clone();
    if let Ok(pair) = intake::pick_pair(&submission, None, None) {
        let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
        outcome.pair = true;
        outcome.linked = program.linked();
        diagnostics.extend(program.diagnostics);
    }
    // Naming a shader ranks its partner by other evidence; that path must hold too.
    if let Some(shader) = submission.shaders.first() {
        let _ = intake::pick_pair(&submission, Some(&shader.name), None);
        let _ = intake::pick_pair(&submission, None, Some(&shader.name));
    }
    for index in 0..submission.shaders.len() {
        let (_, stage_diagnostics) = glsl::compile_shader(&submission, index);
        diagnostics.extend(stage_diagnostics);
        outcome.shaders += 1;
    }
    outcome.errors = diagnostics.iter().any(Diagnostic::is_error);
    check_diagnostics(&submission, &diagnostics);
    let _ = diag::render(&diagnostics, &submission.files, false);
    outcome
}

/// Every source map is as long as its text and points inside its file.
fn check_maps(submission: &Submission) {
    for shader in &submission.shaders {
        let file = submission.file_of(shader);
        assert_eq!(shader.map.len(), shader.text.len(), "{}: map and text lengths", shader.name);
        if let Some(&past) = shader.map.iter().find(|&&offset| offset as usize >= file.text.len()) {
            panic!("{}: offset {past} maps past the end of its file", shader.name);
        }
    }
}

/// Every diagnostic in a file points into that file: a range inside its text, on character
/// boundaries, and a line and column that exist.
fn check_diagnostics(submission: &Submission, diagnostics: &[Diagnostic]) {
    for diagnostic in diagnostics {
        let Some(path) = &diagnostic.file else { continue };
        let Some(file) = submission.files.iter().find(|file| &file.path == path) else {
            continue;
        };
        if let Some(range) = &diagnostic.range {
            assert!(
                range.start <= range.end
                    && range.end <= file.text.len()
                    && file.text.is_char_boundary(range.start)
                    && file.text.is_char_boundary(range.end),
                "diagnostic {:?} has range {range:?} in a file of {} bytes",
                diagnostic.message,
                file.text.len()
            );
        }
        assert!(
            diagnostic.line as usize <= file.line_count(),
            "diagnostic {:?} is at line {} of a file of {} lines",
            diagnostic.message,
            diagnostic.line,
            file.line_count()
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Seeds.

/// One submission to mutate: a file alone or the files of a folder.
struct Seed {
    name: String,
    files: Vec<SeedFile>,
    from_corpus: bool,
}

#[derive(Clone)]
struct SeedFile {
    /// The path inside the seed's folder.
    name: String,
    bytes: Vec<u8>,
}

/// Every file of every seed, for splices.
fn pool_of(seeds: &[Seed]) -> Vec<&[u8]> {
    seeds.iter().flat_map(|seed| seed.files.iter().map(|file| file.bytes.as_slice())).collect()
}

fn project() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn corpus_root() -> PathBuf {
    project().join("../shared/corpus/submissions")
}

/// Every seed, in a fixed order (so case numbers mean the same case in every run).
fn seeds() -> Vec<Seed> {
    let mut seeds = Vec::new();
    // The example class: one C file each.
    for path in sorted_entries(&project().join("submissions")) {
        seeds.push(file_seed("submissions", &path, false));
    }
    // Intake's data: a file alone, or a folder (a program with its shader files).
    for path in sorted_entries(&project().join("tests/data/intake")) {
        if path.is_dir() {
            seeds.push(folder_seed("intake", &path, false));
        } else {
            seeds.push(file_seed("intake", &path, false));
        }
    }
    // The rewrite's data: `NAME.vert` with `NAME.frag`.
    let glsl = project().join("tests/data/glsl");
    let mut pairs: Vec<(String, Vec<SeedFile>)> = Vec::new();
    for path in sorted_entries(&glsl) {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let file = read_seed_file(&glsl, &path);
        match pairs.last_mut() {
            Some((last, files)) if *last == stem => files.push(file),
            _ => pairs.push((stem, vec![file])),
        }
    }
    for (stem, files) in pairs {
        seeds.push(Seed { name: format!("glsl/{stem}"), files, from_corpus: false });
    }
    // The corpus: one folder per submission.
    let corpus = corpus_root();
    if corpus.is_dir() {
        for path in sorted_entries(&corpus) {
            if path.is_dir() {
                seeds.push(folder_seed("corpus", &path, true));
            } else {
                seeds.push(file_seed("corpus", &path, true));
            }
        }
    } else if std::env::var("SHADEGRADE_REQUIRE_CORPUS").is_ok_and(|value| value == "1") {
        panic!(
            "SHADEGRADE_REQUIRE_CORPUS=1 but the corpus {} is not a folder in this checkout",
            corpus.display()
        );
    }
    seeds.retain(|seed| !seed.files.is_empty());
    seeds
}

/// Says which seeds this run has, and why the corpus is missing when it is.
fn seeds_summary(seeds: &[Seed]) -> String {
    let files: usize = seeds.iter().map(|seed| seed.files.len()).sum();
    let corpus = seeds.iter().filter(|seed| seed.from_corpus).count();
    if corpus_root().is_dir() {
        format!("{} seeds of {files} files, {corpus} of them from the corpus", seeds.len())
    } else {
        format!(
            "{} seeds of {files} files; the corpus was skipped: {} is not a folder in this \
             checkout (SHADEGRADE_REQUIRE_CORPUS=1 makes that fail)",
            seeds.len(),
            corpus_root().display()
        )
    }
}

fn sorted_entries(folder: &Path) -> Vec<PathBuf> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(folder)
        .unwrap_or_else(|error| panic!("{}: {error}", folder.display()))
        .map(|entry| entry.unwrap().path())
        .collect();
    entries.sort();
    entries
}

fn read_seed_file(root: &Path, path: &Path) -> SeedFile {
    let name = path.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
    SeedFile { name, bytes: std::fs::read(path).unwrap() }
}

fn file_seed(kind: &str, path: &Path, from_corpus: bool) -> Seed {
    let file = read_seed_file(path.parent().unwrap(), path);
    Seed { name: format!("{kind}/{}", file.name), files: vec![file], from_corpus }
}

fn folder_seed(kind: &str, folder: &Path, from_corpus: bool) -> Seed {
    let mut files = Vec::new();
    let mut pending = vec![folder.to_owned()];
    while let Some(next) = pending.pop() {
        for path in sorted_entries(&next) {
            if path.is_dir() {
                pending.push(path);
            } else if path.is_file() {
                files.push(read_seed_file(folder, &path));
            }
        }
    }
    files.sort_by(|a, b| a.name.cmp(&b.name));
    let name = folder.file_name().unwrap().to_string_lossy();
    Seed { name: format!("{kind}/{name}"), files, from_corpus }
}

// ---------------------------------------------------------------------------------------------
// Cases and mutations.

/// A small xorshift64* generator: no dependency, and the same numbers on every machine.
struct Rng(u64);

impl Rng {
    /// Seeds through splitmix64, so that neighbouring case numbers give unrelated streams.
    fn new(seed: u64) -> Rng {
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        Rng((z ^ (z >> 31)) | 1)
    }

    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in `0..n` (0 when `n` is 0).
    fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }

    fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// A size from 1 to `max`, as likely in each power of two: mostly small, sometimes huge.
    fn size(&mut self, max: usize) -> usize {
        let bits = self.below(usize::BITS as usize - max.leading_zeros() as usize) + 1;
        (1 + self.below(1 << bits)).min(max)
    }
}

/// Text that stresses the C lexer, `#if` evaluation, the stage guess and the GLSL rewrite.
const TOKENS: &[&str] = &[
    "\"",
    "\"\n\"",
    "'",
    "R\"(",
    ")\"",
    "R\"glsl(",
    ")glsl\"",
    "u8R\"x(",
    "\\",
    "\\\n",
    "\\n",
    "\\\"",
    "\\x",
    "\\0",
    "\\777",
    "/*",
    "*/",
    "//",
    "#if",
    "#if 0\n",
    "#if 1\n",
    "#if (\n",
    "#if X ==\n",
    "#ifdef GL_ES\n",
    "#ifndef",
    "#elif 1\n",
    "#else\n",
    "#endif\n",
    "#endif",
    "#define",
    "#define STRINGIFY(x) #x\n",
    "#define S(x) #x\n",
    "STRINGIFY(",
    "#include \"",
    "#include <",
    "#version 110\n",
    "#version 120\n",
    "#version 330 core\n",
    "#version 300 es\n",
    "#version 450\n",
    "#version",
    "#version 99999999999\n",
    "#extension GL_ARB_x : enable\n",
    "#line 4294967295\n",
    "#line 0\n",
    "#pragma",
    "#shader vertex\n",
    "#shader fragment\n",
    "#type vertex\n",
    "-- vertex\n",
    "uniform ",
    "uniform float",
    "uniform vec4 u[",
    "attribute ",
    "attribute vec4",
    "varying ",
    "varying vec3 v;",
    "in ",
    "out ",
    "flat ",
    "layout(",
    "layout(",
    "layout(location = 4294967295) ",
    "layout(std140) uniform B {",
    "precision highp float;",
    "gl_FragColor",
    "gl_FragColor = ",
    "gl_FragData[",
    "gl_Position",
    "gl_Position = ",
    "gl_ModelViewMatrix",
    "gl_NormalMatrix",
    "gl_LightSource[0].",
    "gl_FrontColor",
    "gl_Color",
    "gl_Vertex",
    "gl_Normal",
    "texture2D(",
    "textureCube(",
    "sampler2D ",
    "struct ",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    ";",
    ",",
    "=",
    ".",
    "main(",
    "void main() {",
    "void main()",
    "main",
    "sg_",
    "sg_FragColor",
    "sg_Uniforms",
    "__LINE__",
    "[4294967295]",
    "[2000000000]",
    "[0]",
    "[-1]",
    "0x",
    "1e99999",
    "99999999999999999999",
    ".5e",
    "mat4(",
    "vec4(",
    "float ",
    "bool ",
    "double ",
    "return",
    "discard;",
    "if (",
    "else",
    "for (;;)",
    "while (",
    "glShaderSource(",
    "glCreateShader(GL_VERTEX_SHADER)",
    "GL_FRAGMENT_SHADER",
    "fopen(\"",
    "\".vert\"",
    "\"phong.frag\"",
    "LoadShaders(",
    "InitShader(\"",
    "glUniform4fv(glGetUniformLocation(p, \"",
    "glUniform1f(",
    "\t",
    "\r",
    "\n",
    "\r\n",
    "\u{FEFF}",
    "\u{2028}",
    "\u{85}",
    "é",
    "한글",
    "e\u{301}",
    "\u{1F600}",
    "\u{FFFD}",
];

/// Invalid UTF-8: lone continuation bytes, truncated sequences, surrogates, past U+10FFFF.
const INVALID_UTF8: &[&[u8]] = &[
    b"\xFF",
    b"\xFE",
    b"\x80",
    b"\xC3",
    b"\xE2\x82",
    b"\xED\xA0\x80",
    b"\xF4\x90\x80\x80",
    b"\xC0\xAF",
    b"\xF0\x9F\x98",
];

/// What very long lines are made of: spaces, a long list, a long expression, a comment
/// opener, strings, line splices.
const LINE_UNITS: &[&[u8]] = &[b" ", b"x,", b"1.0+", b"/", b"\"a\" ", b"\\"];

/// The largest a case may grow to, so that no case is slow for its size alone.
const MAX_CASE_BYTES: usize = 1 << 20;

/// One input: the files of a seed, one or more of them mutated.
struct Case {
    number: usize,
    seed: String,
    files: Vec<SeedFile>,
    /// What was done, in order: the file and the mutation.
    mutations: Vec<String>,
    /// The file and byte position of the last mutation, for the excerpt.
    at: Option<(usize, usize)>,
}

impl Case {
    fn generate(number: usize, seeds: &[Seed], pool: &[&[u8]]) -> Case {
        let mut rng = Rng::new(BASE_SEED ^ (number as u64).wrapping_mul(0x1000_0000_01B3));
        let seed = rng.pick(seeds);
        let mut files = seed.files.clone();
        // A file of a folder alone: a shader file without its program, a program without
        // its shader files.
        if files.len() > 1 && rng.one_in(4) {
            let keep = rng.below(files.len());
            files = vec![files.swap_remove(keep)];
        }
        let mut case =
            Case { number, seed: seed.name.clone(), files, mutations: Vec::new(), at: None };
        let mut target = rng.below(case.files.len());
        let count = 1 + rng.below(4);
        for _ in 0..count {
            if rng.one_in(5) {
                target = rng.below(case.files.len());
            }
            let bytes = &mut case.files[target].bytes;
            let (what, at) = mutate(&mut rng, bytes, pool);
            bytes.truncate(MAX_CASE_BYTES);
            let name = case.files[target].name.clone();
            case.mutations.push(format!("{name}: {what}"));
            case.at = Some((target, at));
        }
        case
    }

    /// The case in a few lines: the seed, the mutations, and an escaped excerpt around the
    /// last mutation.
    fn describe(&self) -> String {
        let mut text = format!("  seed {} (case {})\n", self.seed, self.number);
        for mutation in &self.mutations {
            let _ = writeln!(text, "  {mutation}");
        }
        if let Some((file, at)) = self.at {
            let bytes = &self.files[file].bytes;
            let at = at.min(bytes.len());
            let start = at.saturating_sub(60);
            let end = (at + 60).min(bytes.len());
            let _ = writeln!(
                text,
                "  {} ({} bytes), bytes {start}..{end}: \"{}\"",
                self.files[file].name,
                bytes.len(),
                bytes[start..end].escape_ascii()
            );
        }
        let _ = write!(
            text,
            "  rerun: SHADEGRADE_FUZZ_ONLY={} SHADEGRADE_FUZZ_DUMP=/tmp/fuzz cargo test --test \
             tests fuzz",
            self.number
        );
        text
    }

    /// Writes the case's files under `folder`.
    fn write_to(&self, folder: &Path) {
        for file in &self.files {
            let path = folder.join(&file.name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &file.bytes).unwrap();
        }
    }
}

/// Line starts of `bytes` (each line with its `\n`), and the end.
fn line_starts(bytes: &[u8]) -> Vec<usize> {
    let mut starts = vec![0];
    starts.extend(bytes.iter().enumerate().filter(|&(_, &b)| b == b'\n').map(|(i, _)| i + 1));
    if *starts.last().unwrap() != bytes.len() {
        starts.push(bytes.len());
    }
    starts
}

/// A random whole-line range `start..end` of up to `max` lines.
fn line_range(rng: &mut Rng, bytes: &[u8], max: usize) -> std::ops::Range<usize> {
    let starts = line_starts(bytes);
    let lines = starts.len() - 1;
    if lines == 0 {
        return 0..0;
    }
    let first = rng.below(lines);
    let last = (first + 1 + rng.below(max)).min(lines);
    starts[first]..starts[last]
}

/// Applies one random mutation; says what it did and where.
fn mutate(rng: &mut Rng, bytes: &mut Vec<u8>, pool: &[&[u8]]) -> (String, usize) {
    let len = bytes.len();
    let at = rng.below(len + 1);
    match rng.below(18) {
        0 if len > 0 => {
            let at = at.min(len - 1);
            let bit = rng.below(8);
            bytes[at] ^= 1 << bit;
            (format!("flip bit {bit} of byte {at}"), at)
        }
        1 if len > 0 => {
            let at = at.min(len - 1);
            let value = rng.below(256) as u8;
            bytes[at] = value;
            (format!("set byte {at} to {value:#04x}"), at)
        }
        2 => {
            let inserted: Vec<u8> = (0..rng.size(8)).map(|_| rng.below(256) as u8).collect();
            let shown = inserted.escape_ascii().to_string();
            bytes.splice(at..at, inserted);
            (format!("insert \"{shown}\" at {at}"), at)
        }
        3 => {
            let end = (at + rng.size(64)).min(len);
            bytes.drain(at..end);
            (format!("delete bytes {at}..{end}"), at)
        }
        4 => {
            bytes.truncate(at);
            (format!("truncate at {at}"), at)
        }
        5 => {
            let range = line_range(rng, bytes, 4);
            let lines = bytes[range.clone()].to_vec();
            let times = if rng.one_in(8) { rng.size(200) } else { 1 };
            let start = range.start;
            for _ in 0..times {
                bytes.splice(range.end..range.end, lines.iter().copied());
            }
            (format!("duplicate lines at {range:?} {times} times"), start)
        }
        6 => {
            let range = line_range(rng, bytes, 4);
            bytes.drain(range.clone());
            (format!("delete lines at {range:?}"), range.start)
        }
        7 => {
            let first = line_range(rng, bytes, 1);
            let second = line_range(rng, bytes, 1);
            let (a, b) =
                if first.start <= second.start { (first, second) } else { (second, first) };
            if a.end > b.start {
                return (format!("swap line at {a:?} with itself"), a.start);
            }
            let mut swapped = bytes[..a.start].to_vec();
            swapped.extend_from_slice(&bytes[b.clone()]);
            swapped.extend_from_slice(&bytes[a.end..b.start]);
            swapped.extend_from_slice(&bytes[a.clone()]);
            swapped.extend_from_slice(&bytes[b.end..]);
            *bytes = swapped;
            (format!("swap lines at {a:?} and {b:?}"), a.start)
        }
        8 | 9 => {
            // A chunk of another seed (C into GLSL, GLSL into C, a program into itself),
            // whole lines or any bytes, inserted or replacing a range.
            let other = rng.pick(pool);
            let chunk = if rng.one_in(2) {
                let lines = 1 + rng.size(40);
                line_range(rng, other, lines)
            } else {
                let start = rng.below(other.len() + 1);
                start..(start + rng.size(2048)).min(other.len())
            };
            let replaced = if rng.one_in(2) { (at + rng.size(256)).min(len) } else { at };
            bytes.splice(at..replaced, other[chunk.clone()].iter().copied());
            (format!("splice bytes {chunk:?} of another seed over {at}..{replaced}"), at)
        }
        10 | 11 => {
            let token = rng.pick(TOKENS);
            // Preprocessor lines mean something only at a line start.
            let at = if token.starts_with('#') && rng.one_in(2) {
                let starts = line_starts(bytes);
                *rng.pick(&starts)
            } else {
                at
            };
            bytes.splice(at..at, token.bytes());
            (format!("insert {token:?} at {at}"), at)
        }
        12 => {
            let length = rng.size(1 << 16);
            let name: Vec<u8> = (0..length).map(|i| b"a_Zq9"[i % 5]).collect();
            bytes.splice(at..at, name);
            (format!("insert an identifier of {length} bytes at {at}"), at)
        }
        13 => {
            let length = rng.size(1 << 18);
            let unit = *rng.pick(LINE_UNITS);
            let line: Vec<u8> = unit.iter().copied().cycle().take(length).collect();
            bytes.splice(at..at, line);
            (
                format!(
                    "insert a line of {length} bytes of {:?} at {at}",
                    unit.escape_ascii().to_string()
                ),
                at,
            )
        }
        14 => {
            let count = rng.size(4);
            bytes.splice(at..at, std::iter::repeat_n(0, count));
            (format!("insert {count} NUL bytes at {at}"), at)
        }
        15 => {
            let invalid = rng.pick(INVALID_UTF8);
            bytes.splice(at..at, invalid.iter().copied());
            (format!("insert \"{}\" at {at}", invalid.escape_ascii()), at)
        }
        16 => match rng.below(4) {
            0 => {
                let bom: &[u8] = if rng.one_in(2) { b"\xFF\xFE" } else { b"\xFE\xFF" };
                bytes.splice(0..0, bom.iter().copied());
                (format!("prepend the UTF-16 byte-order mark \"{}\"", bom.escape_ascii()), 0)
            }
            1 => {
                // The whole file as UTF-16, as Windows editors save it.
                let little = rng.one_in(2);
                let text = String::from_utf8_lossy(bytes).into_owned();
                let mut encoded: Vec<u8> = if little { vec![0xFF, 0xFE] } else { vec![0xFE, 0xFF] };
                for unit in text.encode_utf16() {
                    let pair = if little { unit.to_le_bytes() } else { unit.to_be_bytes() };
                    encoded.extend_from_slice(&pair);
                }
                *bytes = encoded;
                (format!("encode as UTF-16{}", if little { "LE" } else { "BE" }), 0)
            }
            2 => {
                bytes.splice(at..at, b"\xEF\xBB\xBF".iter().copied());
                (format!("insert a UTF-8 byte-order mark at {at}"), at)
            }
            _ => {
                let mut changed = Vec::with_capacity(bytes.len() * 2);
                let style = rng.below(3);
                for &byte in bytes.iter() {
                    match (byte, style) {
                        (b'\n', 0) => changed.extend_from_slice(b"\r\n"),
                        (b'\n', 1) => changed.push(b'\r'),
                        (b'\n', _) if rng.one_in(2) => changed.extend_from_slice(b"\r\n"),
                        (b'\r', _) if style == 2 && rng.one_in(2) => {}
                        _ => changed.push(byte),
                    }
                }
                *bytes = changed;
                let style = ["CRLF", "CR", "mixed CR, LF and CRLF"][style];
                (format!("line endings to {style}"), 0)
            }
        },
        _ => {
            // Deep nesting: recursive descent parsers spend stack on each level.
            let depth = rng.size(20_000);
            let (open, close) =
                *rng.pick(&[("(", ")"), ("{", "}"), ("[", "]"), ("-", ""), ("!", "")]);
            let mut nested = open.repeat(depth);
            if rng.one_in(2) {
                nested.push('1');
                nested.push_str(&close.repeat(depth));
            }
            bytes.splice(at..at, nested.bytes());
            (format!("insert {depth} levels of {open:?} at {at}"), at)
        }
    }
}

/// Inputs the fuzzer found, minimized: each once made intake, the rewrite or naga panic,
/// hang or allocate without bound.
mod found {}
