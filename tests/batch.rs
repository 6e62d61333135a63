//! Batch grading in worker processes (`shadegrade grade`, `grade::batch`): input order with
//! several workers, determinism, garbage and empty submissions, a shader that loops for ever,
//! a worker that hangs or is killed, `--resume`, the worker protocol, and the exit codes.
//!
//! Hangs and crashes are real, with no hook in the product: a submission that is a FIFO makes
//! the worker block in `read`, a fragment shader whose loop never ends keeps llvmpipe busy,
//! and the test kills a worker itself as the out-of-memory killer would.

use std::collections::BTreeMap;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use serde_json::Value;
use shadegrade::batch::{self, BatchOptions, Fnv1a64};
use shadegrade::grade::{Status, SubmissionResult};
use shadegrade::intake::ClassEntry;

use crate::support::{BINARY, path_arg, shadegrade, submission, text};

/// A fresh folder for one test, under the target folder.
fn scratch(name: &str) -> PathBuf {
    crate::support::scratch("batch", name)
}

/// The example class's `example` in `class`, named `id`.
fn copy_example(class: &Path, example: &str, id: &str) {
    crate::support::copy_example(example, &class.join(id));
}

/// Bytes that are no C program: the same every run (a fixed linear congruential generator).
fn garbage(path: &Path) {
    let mut state: u32 = 12345;
    let bytes: Vec<u8> = (0..4096)
        .map(|_| {
            state = state.wrapping_mul(1_103_515_245).wrapping_add(12345);
            (state >> 16) as u8
        })
        .collect();
    fs::write(path, bytes).unwrap();
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().expect("mkfifo runs");
    assert!(status.success(), "mkfifo {}", path.display());
}

/// A class: two good programs, random bytes, an empty folder, and a hidden file to skip.
fn small_class(name: &str) -> PathBuf {
    let class = scratch(name).join("class");
    fs::create_dir_all(class.join("dana_empty")).unwrap();
    copy_example(&class, "kim_reference.c", "alice.c");
    copy_example(&class, "choi_glsl120.c", "bora.c");
    garbage(&class.join("chul_garbage.c"));
    fs::write(class.join(".DS_Store"), "hidden").unwrap();
    class
}

/// `grade ... --json`: the exit code and the document.
fn grade_json(args: &[&str]) -> (i32, Value) {
    let mut all = vec!["grade", "--json"];
    all.extend_from_slice(args);
    let output = shadegrade(&all);
    let stdout = text(&output.stdout);
    let json = serde_json::from_str(&stdout).unwrap_or_else(|error| {
        panic!("not one JSON document ({error}):\n{stdout}\nstderr:\n{}", text(&output.stderr))
    });
    (output.status.code().unwrap_or(-1), json)
}

/// The document with every `seconds` zeroed: the only field that may differ between runs.
fn without_seconds(mut json: Value) -> Value {
    for submission in json["submissions"].as_array_mut().unwrap() {
        submission["seconds"] = Value::from(0.0);
    }
    json
}

fn ids(json: &Value) -> Vec<String> {
    json["submissions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|submission| submission["id"].as_str().unwrap().to_owned())
        .collect()
}

#[test]
fn a_class_is_graded_in_input_order_and_the_same_with_one_or_two_workers() {
    let class = small_class("order");
    let (code, one) = grade_json(&[path_arg(&class), "--jobs", "1"]);
    let (code_two, two) = grade_json(&[path_arg(&class), "--jobs", "2"]);
    assert_eq!((code, code_two), (1, 1), "points were lost: exit code 1");
    assert_eq!(ids(&two), ["alice.c", "bora.c", "chul_garbage.c", "dana_empty"]);
    assert_eq!(without_seconds(one), without_seconds(two.clone()));

    assert_eq!(two["tool"], "shadegrade");
    assert_eq!(two["rubric"], "hw22");
    assert_eq!(two["max_score"], 20.0);
    // The workers' renderer is the one this process gets: by default (`auto`) the CPU
    // backend, the same on every machine.
    let renderer = crate::grade::grader()
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .renderer_description();
    assert_eq!(two["renderer"], renderer.as_str());
    assert!(renderer.starts_with("shadegrade's CPU interpreter"), "{renderer}");
    let alice = submission(&two, "alice.c");
    assert_eq!(alice["status"], "graded");
    assert_eq!(alice["score"], 20.0, "{alice:#}");
    assert_eq!(alice["path"], "class/alice.c", "the class folder's name, not the folders above");
    assert_eq!(submission(&two, "bora.c")["status"], "graded");
    for id in ["chul_garbage.c", "dana_empty"] {
        let broken = submission(&two, id);
        assert_eq!(broken["status"], "no_shaders", "{broken:#}");
        assert_eq!(broken["score"], 0.0);
    }
}

#[test]
fn a_shader_that_loops_for_ever_times_out_and_the_next_submission_is_graded() {
    // `i += 0` never reaches 4, nor `j += 0`. On the GPU backend (which this test is about:
    // the CPU backend's budget stops the loop itself, tests/backends.rs) llvmpipe cuts every
    // loop off after 65535 iterations, so the two nested loops end after 65535^2 iterations a
    // fragment, far longer than any limit a class would set (a real GPU hangs); the test does
    // not depend on how fast the machine is.
    let class = scratch("endless_loop").join("class");
    fs::create_dir_all(&class).unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/batch/endless_loop.c");
    fs::copy(&data, class.join("a_loop.c")).unwrap();
    copy_example(&class, "lee_missing_semicolon.c", "b_lee.c");
    let args = [path_arg(&class), "--jobs", "1", "--timeout", "2", "--backend", "gpu"];
    let (code, json) = grade_json(&args);
    assert_eq!(code, 1);
    let looping = submission(&json, "a_loop.c");
    assert_eq!(looping["status"], "timeout", "{looping:#}");
    assert_eq!(looping["score"], 0.0);
    assert_eq!(looping["max_score"], 20.0);
    let compile = &looping["checks"][0];
    assert_eq!(compile["id"], "compile");
    assert_eq!(compile["passed"], false);
    let message = compile["message"].as_str().unwrap();
    assert!(message.contains("after 2 s") && message.contains("loops forever"), "{message}");
    // The worker that was killed was replaced: the next submission got a real verdict.
    assert_eq!(submission(&json, "b_lee.c")["status"], "compile_error");
}

/// `grade --json ARGS` with the worker test hook `SHADEGRADE_TEST_FAULT` set to `fault`.
fn grade_json_with_fault(fault: &str, args: &[&str]) -> (i32, Value) {
    let output = Command::new(BINARY)
        .arg("grade")
        .arg("--json")
        .args(args)
        .env("NO_COLOR", "1")
        .env(batch::FAULT_VARIABLE, fault)
        .output()
        .expect("the binary runs");
    let stdout = text(&output.stdout);
    let json = serde_json::from_str(&stdout).unwrap_or_else(|error| {
        panic!("not one JSON document ({error}):\n{stdout}\nstderr:\n{}", text(&output.stderr))
    });
    (output.status.code().unwrap_or(-1), json)
}

#[test]
fn a_worker_that_hangs_outside_any_shader_times_out_too() {
    // The test hook makes the worker sleep for ever on a_hang.c: a hang in the grader itself,
    // which no honest input should cause. A FIFO is no longer a way to hang a worker: intake
    // never opens one (containment), it says so and goes on.
    let class = scratch("fault_hang").join("class");
    fs::create_dir_all(&class).unwrap();
    copy_example(&class, "kim_reference.c", "a_hang.c");
    mkfifo(&class.join("a_fifo"));
    copy_example(&class, "lee_missing_semicolon.c", "b_lee.c");
    garbage(&class.join("c_garbage.c"));
    let (code, json) = grade_json_with_fault(
        "hang:a_hang.c",
        &[path_arg(&class), "--jobs", "2", "--timeout", "1.5"],
    );
    assert_eq!(code, 1);
    let hung = submission(&json, "a_hang.c");
    assert_eq!(hung["status"], "timeout", "{hung:#}");
    assert_eq!(hung["seconds"], 1.5);
    assert!(hung["checks"][0]["message"].as_str().unwrap().contains("after 1.5 s"));
    let fifo = submission(&json, "a_fifo");
    assert_eq!(fifo["status"], "no_shaders", "{fifo:#}");
    let notes: Vec<&str> = fifo["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|diagnostic| diagnostic["message"].as_str().unwrap())
        .collect();
    assert!(notes.iter().any(|note| note.contains("not a regular file")), "{notes:?}");
    assert_eq!(submission(&json, "b_lee.c")["status"], "compile_error");
    assert_eq!(submission(&json, "c_garbage.c")["status"], "no_shaders");
}

#[test]
fn a_grader_that_panics_is_a_crash_of_that_submission_only() {
    let class = scratch("fault_panic").join("class");
    fs::create_dir_all(&class).unwrap();
    copy_example(&class, "kim_reference.c", "a_kim.c");
    copy_example(&class, "kim_reference.c", "b_panics.c");
    copy_example(&class, "lee_missing_semicolon.c", "c_lee.c");
    let (code, json) =
        grade_json_with_fault("panic:b_panics.c", &[path_arg(&class), "--jobs", "1"]);
    assert_eq!(code, 1);
    let crashed = submission(&json, "b_panics.c");
    assert_eq!(crashed["status"], "crashed", "{crashed:#}");
    assert_eq!(crashed["score"], 0.0);
    let message = crashed["checks"][0]["message"].as_str().unwrap();
    assert!(
        message.contains("internal error") && message.contains("asked for a panic"),
        "{message}"
    );
    // The same worker rebuilt its grader and went on: the next one has a real verdict.
    assert_eq!(submission(&json, "a_kim.c")["score"], 20.0);
    assert_eq!(submission(&json, "c_lee.c")["status"], "compile_error");
}

/// The pids of the processes whose parent is `parent` (from `/proc/PID/stat`).
fn children(parent: u32) -> Vec<u32> {
    let mut pids = Vec::new();
    for entry in fs::read_dir("/proc").unwrap().flatten() {
        let Some(pid) = entry.file_name().to_str().and_then(|name| name.parse::<u32>().ok()) else {
            continue;
        };
        let Ok(stat) = fs::read_to_string(entry.path().join("stat")) else { continue };
        // `pid (command) state ppid ...`; the command may hold spaces and parentheses.
        let after_command = &stat[stat.rfind(')').map_or(0, |end| end + 1)..];
        if after_command.split_whitespace().nth(1).and_then(|ppid| ppid.parse().ok())
            == Some(parent)
        {
            pids.push(pid);
        }
    }
    pids
}

#[test]
fn a_worker_killed_from_outside_is_a_crash_of_that_submission_only() {
    use std::io::BufRead;

    let out_root = scratch("killed");
    let class = out_root.join("class");
    fs::create_dir_all(&class).unwrap();
    copy_example(&class, "kim_reference.c", "a_hang.c");
    copy_example(&class, "lee_missing_semicolon.c", "b_lee.c");
    let mut grade = Command::new(BINARY)
        .args(["grade", "--json", "--jobs", "1", "--timeout", "120", path_arg(&class)])
        .env(batch::FAULT_VARIABLE, "hang:a_hang.c")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();

    // The worker's stderr is the grade process's: the hook says when the worker is grading
    // a_hang.c (after building its Grader, which takes a while on a loaded machine).
    let stderr = grade.stderr.take().unwrap();
    let mut lines = std::io::BufReader::new(stderr).lines();
    let said =
        lines.by_ref().map_while(Result::ok).find(|line| line.contains("hanging on a_hang.c"));
    assert!(said.is_some(), "the worker never started grading a_hang.c");
    let workers = children(grade.id());
    assert_eq!(workers.len(), 1, "one worker with --jobs 1: {workers:?}");
    let killed = Command::new("kill").args(["-KILL", &workers[0].to_string()]).status().unwrap();
    assert!(killed.success());
    let rest = std::thread::spawn(move || lines.map_while(Result::ok).collect::<Vec<_>>());
    let output = grade.wait_with_output().unwrap();
    let stderr_rest = rest.join().unwrap().join("\n");

    assert_eq!(output.status.code(), Some(1), "{stderr_rest}");
    let json: Value = serde_json::from_slice(&output.stdout).unwrap();
    let crashed = submission(&json, "a_hang.c");
    assert_eq!(crashed["status"], "crashed", "{crashed:#}");
    assert_eq!(crashed["score"], 0.0);
    let message = crashed["checks"][0]["message"].as_str().unwrap();
    assert!(message.contains("crashed") && message.contains("SIGKILL"), "{message}");
    assert_eq!(submission(&json, "b_lee.c")["status"], "compile_error");
}

/// Copies a file or a folder (one level of files) under `tests/data/batch/` into a class.
fn copy_data(class: &Path, name: &str, id: &str) {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/batch").join(name);
    if from.is_dir() {
        fs::create_dir_all(class.join(id)).unwrap();
        for entry in fs::read_dir(&from).unwrap().flatten() {
            fs::copy(entry.path(), class.join(id).join(entry.file_name())).unwrap();
        }
    } else {
        fs::copy(&from, class.join(id)).unwrap_or_else(|error| panic!("{name}: {error}"));
    }
}

/// The entries of a class folder, by name.
fn entries_of(class: &Path) -> Vec<ClassEntry> {
    shadegrade::intake::class_entries(&[class.to_owned()], None).unwrap()
}

/// Each submission's result as JSON without `seconds` and its provenance's renderer (the
/// worker's adapter, which differs by design between the runs these compare), by id.
fn results_by_id(batch: &shadegrade::grade::BatchResult) -> BTreeMap<String, Value> {
    batch
        .submissions
        .iter()
        .map(|result| {
            let mut json = serde_json::to_value(result).unwrap();
            json["seconds"] = Value::from(0.0);
            json["provenance"]["renderer"] = Value::from("");
            (result.id.clone(), json)
        })
        .collect()
}

/// The issue-10 program is graded as drawing nothing: 5.5, not visibility.
fn assert_off_screen_program_draws_nothing(results: &BTreeMap<String, Value>, what: &str) {
    let off_screen = &results["transform_order_off_screen.c"];
    assert_eq!(off_screen["score"], 5.5, "{what}: {off_screen:#}");
    let visibility = &off_screen["checks"][1];
    assert_eq!(visibility["id"], "visibility");
    assert!(visibility["message"].as_str().unwrap().contains("nothing is drawn"), "{what}");
}

/// Issue 10: the same class gives the same JSON (apart from `seconds`) with 1, 2 and 4 workers,
/// twice each, with the submissions in input, reversed and shuffled order, so that each
/// worker grades them in other sequences, after other submissions. The class mixes verdicts:
/// full marks, each kind of mistake, a program that draws nothing (the issue's), one wgpu
/// cannot draw (its renders fail and are retried scene by scene), broken input, and corpus
/// folders when this checkout has the corpus.
#[test]
fn a_class_is_graded_the_same_with_any_workers_in_any_order() {
    let class = scratch("determinism").join("class");
    fs::create_dir_all(&class).unwrap();
    for example in [
        "kim_reference.c",
        "baek_transform_order.c",
        "han_blown_out.c",
        "jang_flat_shading.c",
        "lee_missing_semicolon.c",
    ] {
        copy_example(&class, example, example);
    }
    copy_data(&class, "transform_order_off_screen.c", "transform_order_off_screen.c");
    copy_data(&class, "uniform_too_big", "uniform_too_big");
    garbage(&class.join("garbage.c"));
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus/submissions");
    for folder in [
        "sangho-jeon__Opengl__second_project_perfrag",
        "yookwi__ComputerGraphicsHW8__hw8_bunny_phong",
    ] {
        match fs::read_dir(corpus.join(folder)) {
            Ok(files) => {
                fs::create_dir_all(class.join(folder)).unwrap();
                for file in files.flatten() {
                    fs::copy(file.path(), class.join(folder).join(file.file_name())).unwrap();
                }
            }
            Err(_) => eprintln!("corpus folder {folder} left out: not in this checkout"),
        }
    }
    let entries = entries_of(&class);
    let reversed: Vec<_> = entries.iter().rev().cloned().collect();
    // A Fisher-Yates shuffle with a fixed linear congruential generator: the same every run.
    let shuffled = |seed: u32| {
        let (mut order, mut state) = (entries.clone(), seed);
        for index in (1..order.len()).rev() {
            state = state.wrapping_mul(1_103_515_245).wrapping_add(12345);
            order.swap(index, (state >> 16) as usize % (index + 1));
        }
        order
    };
    let runs = [
        (1, entries.clone()),
        (2, reversed.clone()),
        (4, shuffled(1)),
        (1, shuffled(2)),
        (2, entries.clone()),
        (4, reversed),
    ];
    let mut first: Option<(String, BTreeMap<String, Value>)> = None;
    for (jobs, order) in runs {
        let what = format!(
            "--jobs {jobs}, order {:?}",
            order.iter().map(|entry| &entry.id).collect::<Vec<_>>()
        );
        let options =
            BatchOptions { jobs, program: Some(BINARY.into()), ..BatchOptions::default() };
        let batch = batch::run(&order, &options, |_| {}).unwrap();
        let ids: Vec<&str> = batch.submissions.iter().map(|result| result.id.as_str()).collect();
        let expected: Vec<&str> = order.iter().map(|entry| entry.id.as_str()).collect();
        assert_eq!(ids, expected, "{what}: results in input order");
        let results = results_by_id(&batch);
        assert_off_screen_program_draws_nothing(&results, &what);
        assert_eq!(results["uniform_too_big"]["status"], "compile_error", "{what}");
        match &first {
            None => first = Some((batch.renderer.clone(), results)),
            Some((renderer, expected)) => {
                assert_eq!(&batch.renderer, renderer, "{what}");
                for (id, result) in &results {
                    assert!(
                        result == &expected[id],
                        "{what}: {id} differs:\n{result:#}\nfirst run:\n{:#}",
                        expected[id]
                    );
                }
            }
        }
    }
}

/// An executable for [`BatchOptions::program`] that runs shadegrade with `WGPU_BACKEND` set
/// by `choose` (shell), as a worker that finds no Vulkan adapter renders with wgpu's GL.
fn backend_wrapper(folder: &Path, name: &str, choose: &str) -> PathBuf {
    use std::os::unix::fs::OpenOptionsExt;

    let path = folder.join(name);
    let script = format!("#!/bin/sh\n{choose}\nexec '{BINARY}' \"$@\"\n");
    let mut file =
        fs::OpenOptions::new().write(true).create_new(true).mode(0o755).open(&path).unwrap();
    file.write_all(script.as_bytes()).unwrap();
    drop(file);
    // A process another test thread forked while the file was open for writing holds it
    // until that process execs, and running the script meanwhile fails with "text file
    // busy": wait until it runs once.
    loop {
        match Command::new(&path).arg("--version").output() {
            Ok(output) => {
                assert!(output.status.success(), "{}", text(&output.stderr));
                return path;
            }
            Err(error) if error.kind() == std::io::ErrorKind::ExecutableFileBusy => {
                std::thread::sleep(Duration::from_millis(10));
            }
            Err(error) => panic!("{}: {error}", path.display()),
        }
    }
}

/// Issue 10's cause: a worker whose renderer is wgpu's GL backend (WGPU_BACKEND=gl, or no
/// Vulkan adapter for it) never cleared the coverage image, so the program that draws nothing
/// got 7.0 there and 5.5 on Vulkan, and the batch named only its first worker's renderer. Now
/// a GL worker grades as a Vulkan one, and a batch whose workers got different renderers names
/// each.
#[test]
fn a_worker_on_wgpu_s_gl_backend_grades_as_a_vulkan_worker_and_is_named() {
    let root = scratch("backends");
    let class = root.join("class");
    fs::create_dir_all(&class).unwrap();
    copy_example(&class, "kim_reference.c", "kim_reference.c");
    copy_data(&class, "transform_order_off_screen.c", "transform_order_off_screen.c");
    copy_example(&class, "han_blown_out.c", "han_blown_out.c");
    let entries = entries_of(&class);
    let marker = root.join("first-worker-started");
    let wrappers = [
        ("vulkan", "export WGPU_BACKEND=vulkan".to_owned(), 1),
        ("gl", "export WGPU_BACKEND=gl".to_owned(), 1),
        (
            "mixed",
            format!(
                "if [ \"$1\" = worker ] && mkdir '{}' 2>/dev/null; then export WGPU_BACKEND=vulkan; else export WGPU_BACKEND=gl; fi",
                marker.display()
            ),
            2,
        ),
    ];
    let mut vulkan: Option<BTreeMap<String, Value>> = None;
    for (name, choose, jobs) in wrappers {
        let program = backend_wrapper(&root, name, &choose);
        let mut options = BatchOptions { jobs, program: Some(program), ..BatchOptions::default() };
        options.grade.backend = shadegrade::render::BackendChoice::Gpu;
        let batch = batch::run(&entries, &options, |_| {}).unwrap();
        let results = results_by_id(&batch);
        assert_off_screen_program_draws_nothing(&results, name);
        let renderer = &batch.renderer;
        let (on_vulkan, on_gl) = (renderer.contains(" via Vulkan"), renderer.contains(" via GL"));
        match name {
            "vulkan" => assert!(on_vulkan && !on_gl, "{renderer}"),
            "gl" => assert!(on_gl && !on_vulkan, "{renderer}"),
            _ => assert!(on_vulkan && on_gl && renderer.contains("; "), "both named: {renderer}"),
        }
        // Each result names the renderer of the worker that graded it, one of the batch's.
        for result in &batch.submissions {
            let own = &result.provenance.as_ref().expect("a batch records provenance").renderer;
            assert!(renderer.split("; ").any(|one| one == own), "{own} in {renderer}");
            if name == "gl" {
                assert!(own.contains(" via GL"), "{own}");
            }
        }
        match &vulkan {
            None => vulkan = Some(results),
            Some(expected) => {
                for (id, result) in &results {
                    assert!(
                        result == &expected[id],
                        "{name}: {id} differs:\n{result:#}\non Vulkan:\n{:#}",
                        expected[id]
                    );
                }
            }
        }
    }
}

/// The content of every `resume.json` under `out`, by submission id.
fn stored(out: &Path) -> Vec<(String, String)> {
    let mut stored: Vec<_> = fs::read_dir(out)
        .unwrap()
        .flatten()
        .filter_map(|entry| {
            let content = fs::read_to_string(entry.path().join("resume.json")).ok()?;
            Some((entry.file_name().to_string_lossy().into_owned(), content))
        })
        .collect();
    stored.sort();
    stored
}

/// `grade --json ARGS`: the document, and the ids the progress lines on stderr (one a
/// submission, stderr not being a terminal) say were kept from `resume.json` and not graded.
fn grade_json_kept(args: &[&str]) -> (Value, Vec<String>) {
    let mut all = vec!["grade", "--json"];
    all.extend_from_slice(args);
    let output = shadegrade(&all);
    let stderr = text(&output.stderr);
    let json = serde_json::from_str(&text(&output.stdout))
        .unwrap_or_else(|error| panic!("not one JSON document ({error}):\nstderr:\n{stderr}"));
    let progress: Vec<&str> = stderr.lines().filter(|line| line.starts_with('[')).collect();
    // `[done/total]`: as many lines as the class has submissions.
    let total = progress.first().and_then(|line| line.split(['/', ']']).nth(1)?.parse().ok());
    assert_eq!(Some(progress.len()), total, "one progress line a submission:\n{stderr}");
    let kept = progress
        .iter()
        .filter_map(|line| {
            let words: Vec<&str> = line.split_whitespace().collect();
            let at = words.iter().position(|word| *word == "kept")?;
            Some(words[at + 1].to_owned())
        })
        .collect();
    (json, kept)
}

#[test]
fn resume_grades_again_a_submission_whose_image_is_empty() {
    // Images are written without waiting for the disk: after a power cut one may be empty
    // (renamed into place before its bytes reached the disk). --resume then grades that
    // submission again instead of keeping a report with a blank image.
    let root = scratch("resume_images");
    let (class, out) = (root.join("class"), root.join("out"));
    fs::create_dir_all(&class).unwrap();
    copy_example(&class, "kim_reference.c", "kim.c");
    let (out_arg, class_arg) = (path_arg(&out), path_arg(&class));
    let (_, kept) = grade_json_kept(&[class_arg, "--out", out_arg, "--jobs", "1"]);
    assert!(kept.is_empty(), "{kept:?}");
    let image = out.join("kim.c").join("diffuse_ambient_1-difference.png");
    assert!(fs::metadata(&image).unwrap().len() > 0, "{} is written", image.display());
    let (_, kept) = grade_json_kept(&[class_arg, "--out", out_arg, "--resume"]);
    assert_eq!(kept, ["kim.c"], "intact images: kept");
    fs::write(&image, b"").unwrap();
    let (_, kept) = grade_json_kept(&[class_arg, "--out", out_arg, "--resume"]);
    assert!(kept.is_empty(), "an empty image: graded again, not kept ({kept:?})");
    assert!(fs::metadata(&image).unwrap().len() > 0, "the image is made again");
    // A missing one, the same.
    fs::remove_file(out.join("kim.c").join("ambient_1-student.png")).unwrap();
    let (_, kept) = grade_json_kept(&[class_arg, "--out", out_arg, "--resume"]);
    assert!(kept.is_empty(), "a missing image: graded again ({kept:?})");
    assert!(out.join("kim.c").join("ambient_1-student.png").is_file());
}

#[test]
fn resume_keeps_what_was_graded_and_grades_what_changed() {
    let root = scratch("resume");
    let class = root.join("class");
    let out = root.join("out");
    fs::create_dir_all(class.join("dana_empty")).unwrap();
    copy_example(&class, "lee_missing_semicolon.c", "alice.c");
    garbage(&class.join("bora.c"));
    let (out_arg, class_arg) = (path_arg(&out), path_arg(&class));

    let (first, kept) = grade_json_kept(&[class_arg, "--out", out_arg, "--jobs", "2"]);
    assert!(kept.is_empty(), "{kept:?}");
    assert_eq!(ids(&first), ["alice.c", "bora.c", "dana_empty"]);
    let on_disk: Value =
        serde_json::from_str(&fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(on_disk, first, "results.json is the document --json prints");
    for id in ["alice.c", "bora.c", "dana_empty"] {
        for file in ["resume.json", "feedback.txt", "results.json"] {
            assert!(out.join(id).join(file).is_file(), "{id}/{file}");
        }
    }
    assert!(out.join("grades.csv").is_file() && out.join("report.html").is_file());
    let before = stored(&out);
    assert_eq!(before.len(), 3);

    // Nothing changed: nothing is graded again (not even a worker starts), so every result,
    // `seconds` included, is the stored one and every resume.json is as it was.
    let (second, kept) = grade_json_kept(&[class_arg, "--out", out_arg, "--resume"]);
    assert_eq!(kept, ["alice.c", "bora.c", "dana_empty"]);
    assert_eq!(second, first);
    assert_eq!(stored(&out), before);

    // One submission changed: only it is graded again, and only its resume.json changes.
    copy_example(&class, "lee_missing_semicolon.c", "bora.c");
    let (third, kept) = grade_json_kept(&[class_arg, "--out", out_arg, "--resume"]);
    assert_eq!(kept, ["alice.c", "dana_empty"]);
    assert_eq!(submission(&third, "bora.c")["status"], "compile_error");
    assert_eq!(submission(&third, "alice.c"), submission(&first, "alice.c"));
    assert_eq!(submission(&third, "dana_empty"), submission(&first, "dana_empty"));
    let after = stored(&out);
    assert_eq!(after[0], before[0]);
    assert_ne!(after[1], before[1], "bora.c was graded again");
    assert_eq!(after[2], before[2]);

    // Without --resume everything is graded again.
    let (fourth, kept) = grade_json_kept(&[class_arg, "--out", out_arg]);
    assert!(kept.is_empty(), "{kept:?}");
    assert_eq!(without_seconds(fourth), without_seconds(third));
}

#[test]
fn the_library_reports_progress_once_per_submission_and_returns_input_order() {
    let class = scratch("library");
    let missing = class.join("no_such_file.c");
    copy_example(&class, "lee_missing_semicolon.c", "lee.c");
    garbage(&class.join("garbage.c"));
    let entries = vec![
        ClassEntry::new("z_missing", missing),
        ClassEntry::new("lee", class.join("lee.c")),
        ClassEntry::new("garbage", class.join("garbage.c")),
    ];
    let options = BatchOptions { jobs: 2, program: Some(BINARY.into()), ..BatchOptions::default() };
    let mut seen = Vec::new();
    let batch = batch::run(&entries, &options, |progress| {
        assert_eq!(progress.total, 3);
        assert!(!progress.resumed);
        seen.push((progress.done, progress.submission.id.clone()));
    })
    .unwrap();
    let order: Vec<&str> = batch.submissions.iter().map(|result| result.id.as_str()).collect();
    assert_eq!(order, ["z_missing", "lee", "garbage"]);
    assert_eq!(seen.iter().map(|(done, _)| *done).collect::<Vec<_>>(), [1, 2, 3]);
    let mut seen_ids: Vec<&str> = seen.iter().map(|(_, id)| id.as_str()).collect();
    seen_ids.sort();
    assert_eq!(seen_ids, ["garbage", "lee", "z_missing"]);
    let statuses: Vec<Status> = batch.submissions.iter().map(|result| result.status).collect();
    assert_eq!(statuses, [Status::InvalidInput, Status::CompileError, Status::NoShaders]);
    assert_eq!(batch.exit_code(), 1);

    let duplicate = vec![entries[1].clone(), entries[1].clone()];
    let error = batch::run(&duplicate, &options, |_| {}).unwrap_err();
    assert!(error.to_string().contains("two submissions have the id `lee`"), "{error}");
}

#[test]
fn a_worker_that_cannot_start_stops_the_batch() {
    // `false` exits at once, as a worker does when it finds no adapter.
    let options = BatchOptions { program: Some("false".into()), ..BatchOptions::default() };
    let entries = vec![ClassEntry::new("lee", "submissions/lee_missing_semicolon.c")];
    let error = batch::run(&entries, &options, |_| panic!("nothing was graded")).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("could not start") && message.contains("exit status: 1"), "{message}");
}

#[test]
fn a_worker_speaks_json_lines_only() {
    let lee = Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions/lee_missing_semicolon.c");
    let requests = format!(
        "{}\n\n{}\n",
        serde_json::json!({"id": "lee", "path": lee}),
        serde_json::json!({"id": "nobody", "path": "no/such/file.c"})
    );
    let mut worker = Command::new(BINARY)
        .args(["worker", "--config", r#"{"grade": {"rubric": null}}"#])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    worker.stdin.take().unwrap().write_all(requests.as_bytes()).unwrap();
    let output = worker.wait_with_output().unwrap();
    assert!(output.status.success(), "{}", text(&output.stderr));
    let stdout = text(&output.stdout);
    let lines: Vec<Value> = stdout
        .lines()
        .map(|line| serde_json::from_str(line).unwrap_or_else(|_| panic!("not JSON: {line}")))
        .collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    assert!(lines[0]["ready"]["renderer"].is_string(), "{}", lines[0]);
    let first: SubmissionResult = serde_json::from_value(lines[1]["result"].clone()).unwrap();
    assert_eq!((first.id.as_str(), first.status), ("lee", Status::CompileError));
    let second: SubmissionResult = serde_json::from_value(lines[2]["result"].clone()).unwrap();
    assert_eq!((second.id.as_str(), second.status), ("nobody", Status::InvalidInput));

    let broken = shadegrade(&["worker", "--config", r#"{"grade": {"rubric": "no/such.toml"}}"#]);
    assert_eq!(broken.status.code(), Some(2));
    assert!(broken.stdout.is_empty());
}

#[test]
fn grade_prints_a_table_and_exits_0_only_when_everyone_has_full_marks() {
    let class = scratch("table").join("class");
    fs::create_dir_all(&class).unwrap();
    copy_example(&class, "kim_reference.c", "kim.c");
    let output = shadegrade(&["grade", path_arg(&class)]);
    let stdout = text(&output.stdout);
    assert_eq!(output.status.code(), Some(0), "{stdout}{}", text(&output.stderr));
    assert!(stdout.lines().next().unwrap().starts_with("id "), "{stdout}");
    assert!(stdout.contains("kim.c") && stdout.contains("20/20"), "{stdout}");
    // Not a terminal: one plain progress line per submission.
    let stderr = text(&output.stderr);
    assert!(stderr.contains("[1/1] 100% graded kim.c (20/20)"), "{stderr}");

    copy_example(&class, "lee_missing_semicolon.c", "lee.c");
    let output = shadegrade(&["grade", path_arg(&class)]);
    let stdout = text(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    let lee = stdout.lines().find(|line| line.starts_with("lee.c")).unwrap();
    assert!(lee.contains("compile error") && lee.contains("0/20"), "{stdout}");
}

#[test]
fn folders_are_listed_by_name_without_hidden_entries_or_the_output_folder() {
    let root = scratch("listing");
    let (first, second) = (root.join("monday"), root.join("tuesday"));
    for class in [&first, &second] {
        fs::create_dir_all(class).unwrap();
        garbage(&class.join("same.c"));
    }
    garbage(&first.join("another.c"));
    fs::write(first.join(".hidden.c"), "").unwrap();
    let out = first.join("graded");
    fs::create_dir_all(&out).unwrap();
    let args = [path_arg(&first), path_arg(&second), "--out", path_arg(&out)];
    let (_, json) = grade_json(&args);
    assert_eq!(ids(&json), ["another.c", "same.c", "same.c-2"]);
    assert_eq!(submission(&json, "same.c")["path"], "monday/same.c");
    assert_eq!(submission(&json, "same.c-2")["path"], "tuesday/same.c");
    assert!(out.join("same.c-2").join("resume.json").is_file());
}

/// Every file under `folder` that is text (not an image), with its path.
fn text_files(folder: &Path) -> Vec<(PathBuf, String)> {
    let mut found = Vec::new();
    for entry in fs::read_dir(folder).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            found.extend(text_files(&path));
        } else if let Ok(text) = fs::read_to_string(&path) {
            found.push((path, text));
        }
    }
    found
}

#[test]
fn outputs_show_paths_from_the_class_folder_and_each_student_folder_only_that_student() {
    let root = scratch("relative_paths");
    let class = root.join("class");
    let out = root.join("out");
    fs::create_dir_all(class.join("dana_folder")).unwrap();
    copy_example(&class, "kim_reference.c", "alice_good.c");
    copy_example(&class, "lee_missing_semicolon.c", "bora_semicolon.c");
    copy_example(&class.join("dana_folder"), "lee_missing_semicolon.c", "main.c");
    // An absolute class folder, as an instructor's script gives it.
    assert!(class.is_absolute());
    let (code, json) = grade_json(&[path_arg(&class), "--out", path_arg(&out)]);
    assert_eq!(code, 1, "{json:#}");

    assert_eq!(submission(&json, "alice_good.c")["path"], "class/alice_good.c");
    let bora = submission(&json, "bora_semicolon.c");
    assert_eq!(bora["path"], "class/bora_semicolon.c");
    assert_eq!(bora["status"], "compile_error");
    assert_eq!(bora["diagnostics"][0]["file"], "class/bora_semicolon.c", "{bora:#}");
    let rendered = bora["diagnostics"][0]["rendered"].as_str().unwrap();
    assert!(rendered.contains("┌─ class/bora_semicolon.c:32:6"), "{rendered}");
    let dana = submission(&json, "dana_folder");
    assert_eq!(dana["path"], "class/dana_folder");
    assert_eq!(dana["diagnostics"][0]["file"], "class/dana_folder/main.c", "{dana:#}");

    // No output names the folders above the class, in any file.
    let above = path_arg(&root);
    let files = text_files(&out);
    assert!(
        files.len() >= 3 + 3 * 3,
        "{:?}",
        files.iter().map(|(path, _)| path).collect::<Vec<_>>()
    );
    for (path, text) in &files {
        assert!(!text.contains(above), "{} names {above}:\n{text}", path.display());
    }
    // A student's own folder holds that student's data only.
    let ids = ["alice_good", "bora_semicolon", "dana_folder"];
    for id in ids {
        let folder = out.join(if id == "dana_folder" { id.to_owned() } else { format!("{id}.c") });
        let own = text_files(&folder);
        assert!(own.len() >= 3, "feedback.txt, results.json, resume.json in {}", folder.display());
        for (path, text) in own {
            // Gradescope's results.json and the curves' plots name no one.
            let nameless = path.ends_with("results.json")
                || path.extension().is_some_and(|extension| extension == "svg");
            assert!(text.contains(id) || nameless, "{}", path.display());
            for other in ids.iter().filter(|other| **other != id) {
                assert!(!text.contains(other), "{} names {other}:\n{text}", path.display());
            }
        }
    }
}

#[test]
fn an_output_folder_not_yet_made_inside_the_class_is_not_graded_either() {
    let root = scratch("listing_new_out");
    let class = root.join("class");
    fs::create_dir_all(&class).unwrap();
    garbage(&class.join("a.c"));
    let out = class.join("graded");
    for run in 0..2 {
        let (_, json) = grade_json(&[path_arg(&class), "--out", path_arg(&out)]);
        assert_eq!(ids(&json), ["a.c"], "run {run}");
    }
}

#[test]
fn an_output_folder_inside_a_submission_is_refused() {
    let root = scratch("out_in_submission");
    let class = root.join("class");
    fs::create_dir_all(class.join("alice")).unwrap();
    garbage(&class.join("alice/main.c"));
    let out = class.join("alice/graded");
    let output = shadegrade(&["grade", path_arg(&class), "--out", path_arg(&out)]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = text(&output.stderr);
    assert!(stderr.contains("is inside the submission") && stderr.contains("alice"), "{stderr}");
    assert!(!out.exists(), "nothing was written");
}

#[test]
fn two_runs_into_one_output_folder_are_refused_not_interleaved() {
    let root = scratch("locked");
    let class = root.join("class");
    fs::create_dir_all(&class).unwrap();
    garbage(&class.join("a.c"));
    let out = root.join("out");
    // This test process plays the first run, holding the folder.
    let first = shadegrade::report::files::OutputLock::acquire(&out).unwrap();
    for command in ["grade", "check"] {
        let target = if command == "grade" { class.clone() } else { class.join("a.c") };
        let output = shadegrade(&[command, path_arg(&target), "--out", path_arg(&out)]);
        assert_eq!(output.status.code(), Some(2), "{command}");
        let stderr = text(&output.stderr);
        assert!(stderr.contains("another shadegrade run is writing into"), "{command}: {stderr}");
    }
    assert!(!out.join("results.json").exists());
    // Once the first run ends, however it ends, the folder is free: the lock file stays.
    drop(first);
    let (code, json) = grade_json(&[path_arg(&class), "--out", path_arg(&out)]);
    assert_eq!((code, ids(&json)), (1, vec!["a.c".to_owned()]));
    assert!(out.join(shadegrade::report::files::LOCK_FILE).is_file());
}

#[test]
fn what_stops_the_tool_is_exit_code_2() {
    let root = scratch("errors");
    let class = root.join("class");
    fs::create_dir_all(&class).unwrap();
    let empty = root.join("empty");
    fs::create_dir_all(&empty).unwrap();
    garbage(&class.join("a.c"));
    let rubric = root.join("broken.toml");
    fs::write(&rubric, "name = \"hw\"\n[[scene]\n").unwrap();
    let class_arg = path_arg(&class);
    for (args, says) in [
        (vec!["grade", "no/such/class"], "no/such/class"),
        (vec!["grade", path_arg(&empty)], "no submissions"),
        (vec!["grade", class_arg, "--rubric", path_arg(&rubric)], "broken.toml"),
        (vec!["grade", class_arg, "--resume"], "--out"),
        (vec!["grade", class_arg, "--jobs", "0"], "jobs"),
        (vec!["grade", class_arg, "--timeout", "0"], "positive"),
        (vec!["grade", class_arg, "--timeout", "soon"], "not a number"),
        (vec!["grade"], "DIR"),
    ] {
        let output = shadegrade(&args);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?} should say {says}: {stderr}");
        assert!(output.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn fnv1a_matches_the_published_test_vectors() {
    for (input, expected) in [
        ("", 0xcbf2_9ce4_8422_2325_u64),
        ("a", 0xaf63_dc4c_8601_ec8c),
        ("foobar", 0x8594_4171_f739_67e8),
    ] {
        let mut hasher = Fnv1a64::new();
        hasher.write(input.as_bytes());
        assert_eq!(hasher.finish(), expected, "{input:?}");
    }
}

#[test]
fn a_fingerprint_follows_contents_and_names_not_place_or_time() {
    let root = scratch("fingerprint");
    let (one, two) = (root.join("one"), root.join("two"));
    for folder in [&one, &two] {
        fs::create_dir_all(folder.join("shaders")).unwrap();
        fs::write(folder.join("main.c"), "int main() {}").unwrap();
        fs::write(folder.join("shaders/phong.vert"), "void main() {}").unwrap();
    }
    assert_eq!(batch::fingerprint(&one), batch::fingerprint(&two), "same files, other place");
    let before = batch::fingerprint(&one);
    fs::write(one.join("main.c"), "int main() {}").unwrap();
    assert_eq!(batch::fingerprint(&one), before, "rewritten with the same bytes");
    fs::write(two.join("shaders/phong.vert"), "void main() { }").unwrap();
    assert_ne!(batch::fingerprint(&two), before, "contents changed");
    fs::write(two.join("shaders/phong.vert"), "void main() {}").unwrap();
    fs::rename(two.join("shaders/phong.vert"), two.join("shaders/phong.frag")).unwrap();
    assert_ne!(batch::fingerprint(&two), before, "a file renamed");
    // A FIFO is never opened (that would block).
    mkfifo(&one.join("pipe"));
    assert_ne!(batch::fingerprint(&one), before);
}

#[test]
fn a_submission_that_allocates_without_bound_is_a_crash_with_a_reason() {
    // A local array of 200 million floats: lavapipe's shader compiler allocates past 7 GiB for
    // it. Under the worker's data limit the worker dies, and only that submission is lost.
    let class = scratch("memory").join("class");
    fs::create_dir_all(&class).unwrap();
    let lecture = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions/kim_reference.c"),
    )
    .unwrap();
    let huge = lecture.replacen(
        "void main(void) { \\n",
        "void main(void) { \\n float big[200000000]; big[int(aPosition.x)] = 1.0; \\n",
        1,
    );
    assert_ne!(huge, lecture, "the array went into the vertex shader");
    fs::write(class.join("a_huge_array.c"), huge).unwrap();
    copy_example(&class, "kim_reference.c", "b_kim.c");
    let (code, json) = grade_json(&[
        path_arg(&class),
        "--jobs",
        "1",
        "--worker-memory",
        "512",
        "--timeout",
        "120",
    ]);
    assert_eq!(code, 1);
    let huge = submission(&json, "a_huge_array.c");
    assert_eq!(huge["status"], "crashed", "{huge:#}");
    let message = huge["checks"][0]["message"].as_str().unwrap();
    assert!(message.contains("512 MiB of memory"), "{message}");
    assert_eq!(submission(&json, "b_kim.c")["score"], 20.0, "the next worker grades on");
}

/// `grade --shard K/N` three times and `merge` give the class graded at once: the same
/// results.json (but for `seconds`), grades.csv and report.html, byte for byte once the
/// seconds are equal, and the same student folders. A missing, doubled or foreign shard is
/// refused with the folder named.
#[test]
fn three_shards_merged_are_the_class_graded_at_once() {
    let root = scratch("shards");
    let class = small_class("shards-class");
    copy_example(&class, "oh_attenuation_missing.c", "erin.c");
    copy_example(&class, "lee_missing_semicolon.c", "fern.c");
    garbage(&class.join("gus.c"));
    let at_once = root.join("at_once");
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec!["grade", path_arg(&class), "--out", path_arg(out), "--jobs", "1", "-q"];
        args.extend_from_slice(extra);
        let output = shadegrade(&args);
        assert_eq!(output.status.code(), Some(1), "{}", text(&output.stderr));
    };
    run(&at_once, &[]);
    let shards: Vec<PathBuf> = (1..=3).map(|k| root.join(format!("shard{k}"))).collect();
    let mut sizes = Vec::new();
    for (k, shard) in shards.iter().enumerate() {
        run(shard, &["--shard", &format!("{}/3", k + 1)]);
        let json: Value =
            serde_json::from_str(&fs::read_to_string(shard.join("results.json")).unwrap()).unwrap();
        assert_eq!(json["shard"]["count"], 3);
        sizes.push(json["submissions"].as_array().unwrap().len());
    }
    assert_eq!(sizes, [2, 2, 3], "7 submissions in 3 contiguous parts");

    let merged = root.join("merged");
    let (first, second, third) = (path_arg(&shards[0]), path_arg(&shards[1]), path_arg(&shards[2]));
    let output = shadegrade(&["merge", third, first, second, "--out", path_arg(&merged)]);
    assert_eq!(output.status.code(), Some(1), "lost points, as grade: {}", text(&output.stderr));
    assert!(text(&output.stdout).contains("7 submission(s)"), "{}", text(&output.stdout));

    let read = |out: &Path| -> Value {
        serde_json::from_str(&fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
    };
    let (expected, got) = (read(&at_once), read(&merged));
    assert!(got.get("shard").is_none());
    assert_eq!(without_seconds(got.clone()), without_seconds(expected.clone()));
    assert_eq!(
        fs::read(merged.join("grades.csv")).unwrap(),
        fs::read(at_once.join("grades.csv")).unwrap()
    );
    // report.html shows each submission's time; with the seconds of the run at once it is the
    // same page.
    let mut with_their_seconds: shadegrade::grade::BatchResult =
        serde_json::from_value(got).unwrap();
    let expected_batch: shadegrade::grade::BatchResult = serde_json::from_value(expected).unwrap();
    for (mine, theirs) in with_their_seconds.submissions.iter_mut().zip(&expected_batch.submissions)
    {
        mine.seconds = theirs.seconds;
    }
    assert_eq!(
        shadegrade::report::html::report_html(&with_their_seconds),
        fs::read_to_string(at_once.join("report.html")).unwrap()
    );
    for id in ids(&read(&at_once)) {
        let list = |out: &Path| -> Vec<String> {
            let mut names: Vec<String> = fs::read_dir(out.join(&id))
                .map(|entries| {
                    entries
                        .flatten()
                        .map(|entry| entry.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            names.sort();
            names
        };
        assert_eq!(list(&merged), list(&at_once), "{id}'s folder");
    }

    let refused = |args: &[&str], says: &str| {
        let output = shadegrade(args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(text(&output.stderr).contains(says), "{args:?}: {}", text(&output.stderr));
    };
    let elsewhere = root.join("elsewhere");
    let elsewhere = path_arg(&elsewhere);
    refused(&["merge", first, third, "--out", elsewhere], "shard(s) 2/3 missing");
    refused(&["merge", first, first, second, third, "--out", elsewhere], "are both shard 1/3");
    refused(&["merge", path_arg(&at_once), first, "--out", elsewhere], "not a shard");
    refused(
        &["grade", path_arg(&class), "--out", elsewhere, "--shard", "4/3"],
        "not K/N with 1 <= K <= N",
    );
}
