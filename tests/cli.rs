//! The `shadegrade` binary as a user runs it: exit codes, text and JSON output.

use std::path::Path;
use std::process::Command;

fn shadegrade(args: &[&str]) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_shadegrade"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("the binary runs");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn extract_lists_the_lectures_shaders_and_the_students_values() {
    let (code, stdout, _) = shadegrade(&["extract", "submissions/kim_reference.c"]);
    assert_eq!(code, 0, "{stdout}");
    assert!(
        stdout.contains("vertex shader `vsSource` at submissions/kim_reference.c:13"),
        "{stdout}"
    );
    assert!(stdout.contains("fragment shader `fsSource`"), "{stdout}");
    assert!(stdout.contains("light_position = [2.0,2.0,-2.0,1.0]"), "{stdout}");
    assert!(stdout.contains("uniform   vec4 light_att"), "{stdout}");
}

#[test]
fn extract_json_has_the_contracts_fields() {
    let (code, stdout, _) = shadegrade(&["extract", "submissions/kim_reference.c", "--json"]);
    assert_eq!(code, 0);
    let json: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON document");
    assert_eq!(json["path"], "submissions/kim_reference.c");
    let shaders = json["shaders"].as_array().unwrap();
    assert_eq!(shaders.len(), 2);
    for field in ["stage", "file", "line", "compiled", "uniforms", "attributes"] {
        assert!(shaders[0].get(field).is_some(), "missing {field}");
    }
    assert_eq!(shaders[0]["stage"], "vertex");
    assert_eq!(shaders[0]["compiled"], true);
    assert_eq!(json["values"]["light_ambient"], serde_json::json!([0.3, 0.3, 0.3, 1.0]));
    assert!(json["diagnostics"].as_array().unwrap().is_empty());
}

#[test]
fn extract_reports_a_compile_error_at_the_c_line_and_exits_1() {
    let (code, stdout, _) =
        shadegrade(&["extract", "submissions/lee_missing_semicolon.c", "--json"]);
    assert_eq!(code, 1);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let error = &json["diagnostics"][0];
    assert_eq!(error["severity"], "error");
    assert_eq!(error["line"], 32);
    assert_eq!(error["column"], 6);
    assert!(error["file"].as_str().unwrap().ends_with("lee_missing_semicolon.c"));
}

#[test]
fn adapted_shows_the_glsl_naga_compiles() {
    let (code, stdout, stderr) =
        shadegrade(&["extract", "submissions/choi_glsl120.c", "--adapted"]);
    assert_eq!(code, 0, "choi's shaders compile: {stderr}");
    assert!(stdout.contains("#version 450"), "{stdout}");
    assert!(stdout.contains("layout(location = 0) in vec4 aPosition;"), "{stdout}");
}

#[test]
fn a_missing_path_is_a_tool_error_with_exit_code_2() {
    let (code, _, stderr) = shadegrade(&["extract", "no/such/file.c"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no/such/file.c"), "{stderr}");
    assert!(Path::new(env!("CARGO_BIN_EXE_shadegrade")).exists());
}

#[test]
fn check_grades_one_file_and_writes_the_gradescope_file() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-check");
    let _ = std::fs::remove_dir_all(&out);
    let gradescope = out.join("gradescope.json");
    std::fs::create_dir_all(&out).unwrap();
    let (code, stdout, stderr) = shadegrade(&[
        "check",
        "submissions/oh_attenuation_missing.c",
        "--gradescope",
        gradescope.to_str().unwrap(),
        "--out",
        out.join("images").to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "points were lost: {stdout}{stderr}");
    assert!(stdout.contains("attenuation_missing"), "{stdout}");
    assert!(stdout.contains("FAIL  attenuation"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gradescope).unwrap()).unwrap();
    assert_eq!(json["score"], 16.0);
    assert_eq!(json["tests"].as_array().unwrap().len(), 6);
    for file in ["results.json", "feedback.txt", "diffuse_ambient_2-difference.png"] {
        assert!(out.join("images").join(file).is_file(), "{file}");
    }
    let (code, stdout, _) = shadegrade(&["check", "submissions/kim_reference.c", "--json"]);
    assert_eq!(code, 0, "full marks");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(json["submissions"][0]["score"], 20.0);
    assert_eq!(json["rubric"], "hw22");
}

/// `check --deadline`: a Gradescope run past its deadline still writes results.json in time,
/// with the checks not run failed and saying why, and `compile` passed when the shaders had
/// compiled. The test hook makes grading hang right after the compile milestone.
#[test]
fn check_past_its_deadline_writes_what_it_knows_in_time() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-deadline");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let gradescope = out.join("gradescope.json");
    let started = std::time::Instant::now();
    let output = Command::new(env!("CARGO_BIN_EXE_shadegrade"))
        .args(["check", "submissions/kim_reference.c", "--deadline", "30", "--gradescope"])
        .arg(&gradescope)
        .arg("--out")
        .arg(out.join("files"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .env(shadegrade::batch::FAULT_VARIABLE, "hang:kim_reference.c")
        .output()
        .expect("the binary runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    // The deadline, not the hang, ended the run (the hang sleeps for ever).
    assert!(started.elapsed() < std::time::Duration::from_secs(300), "{stdout}");
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("PASS  compile"), "{stdout}");
    assert!(stdout.contains("deadline of 30 s"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gradescope).unwrap()).unwrap();
    // Not graded to the end scores 0, as a worker's timeout does; `compile` still says it
    // passed.
    assert_eq!(json["score"], 0.0, "{json}");
    let tests = json["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 6);
    assert_eq!(tests[0]["status"], "passed", "{json}");
    for test in &tests[1..] {
        assert_eq!(test["status"], "failed", "{test}");
        assert!(test["output"].as_str().unwrap().contains("deadline of 30 s"), "{test}");
    }
    let results: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("files").join("results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(results["submissions"][0]["status"], "timeout");
    assert_eq!(results["submissions"][0]["score"], 0.0);
    assert!(out.join("files").join("feedback.txt").is_file());
}

/// Before any grading `check --gradescope` writes a stub, so a run killed for memory shows
/// the student a reason; here a deadline too short for anything replaces it with the real
/// past-deadline result, with nothing compiled.
#[test]
fn check_with_a_deadline_too_short_for_anything_fails_every_check_and_says_why() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-deadline-short");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let gradescope = out.join("gradescope.json");
    let (code, stdout, stderr) = shadegrade(&[
        "check",
        "submissions/kim_reference.c",
        "--deadline",
        "0.001",
        "--gradescope",
        gradescope.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gradescope).unwrap()).unwrap();
    assert_eq!(json["score"], 0.0, "{json}");
    let tests = json["tests"].as_array().unwrap();
    assert!(tests.iter().all(|test| test["status"] == "failed"), "{json}");
    assert!(tests[0]["output"].as_str().unwrap().contains("before your shaders were compiled"));
    let (code, _, stderr) =
        shadegrade(&["check", "submissions/kim_reference.c", "--deadline", "0"]);
    assert_eq!(code, 2, "a deadline of 0 is refused: {stderr}");
}

#[test]
fn grade_shows_one_progress_line_per_submission_off_a_terminal_and_none_with_quiet() {
    let class = crate::support::scratch("cli", "quiet");
    for name in ["kim_reference.c", "lee_missing_semicolon.c"] {
        crate::support::copy_example(name, &class.join(name));
    }
    let class_arg = crate::support::path_arg(&class);
    let (code, _, stderr) = shadegrade(&["grade", class_arg, "--jobs", "1"]);
    assert_eq!(code, 1, "a compile error is a lost point: {stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|line| line.starts_with('[')).collect();
    assert_eq!(
        lines,
        [
            "[1/2]  50% graded kim_reference.c (20/20)",
            "[2/2] 100% compile error lee_missing_semicolon.c (0/20)"
        ],
        "{stderr}"
    );
    let (code, _, stderr) = shadegrade(&["grade", class_arg, "--jobs", "1", "--quiet"]);
    assert_eq!(code, 1);
    assert!(!stderr.lines().any(|line| line.starts_with('[')), "{stderr}");
}
