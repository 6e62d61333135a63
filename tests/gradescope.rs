//! The Gradescope autograder package (`shadegrade gradescope package`), tested as Gradescope
//! uses it: unpacked into a temporary copy of Gradescope's layout (`source/`, `submission/`,
//! `results/`, the root given by AUTOGRADER_ROOT instead of `/autograder`), `setup.sh` run
//! (it installs nothing when lavapipe is there, as the test setup makes sure), then
//! `run_autograder` run against a student's file, and its `results.json` validated against
//! the fields Gradescope's autograder specification documents.

use std::fs;
use std::io::Read;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::Command;

use serde_json::Value;

use crate::support::{BINARY, copy_example, path_arg, scratch, shadegrade, text};

/// Gradescope's documented results.json fields (gradescope-autograders.readthedocs.io,
/// Autograder Specifications): every key is one of these, every value of the documented kind.
fn assert_valid_gradescope_results(document: &Value) {
    const TOP: [&str; 11] = [
        "score",
        "execution_time",
        "output",
        "output_format",
        "test_output_format",
        "test_name_format",
        "visibility",
        "stdout_visibility",
        "extra_data",
        "tests",
        "leaderboard",
    ];
    const TEST: [&str; 11] = [
        "score",
        "max_score",
        "status",
        "name",
        "name_format",
        "number",
        "output",
        "output_format",
        "tags",
        "visibility",
        "extra_data",
    ];
    const FORMATS: [&str; 5] = ["text", "html", "simple_format", "md", "ansi"];
    const VISIBILITY: [&str; 4] = ["hidden", "after_due_date", "after_published", "visible"];
    let object = document.as_object().expect("results.json is an object");
    for (key, value) in object {
        assert!(TOP.contains(&key.as_str()), "undocumented top-level field {key}");
        match key.as_str() {
            "score" | "execution_time" => assert!(value.is_number(), "{key}: {value}"),
            "output" => assert!(value.is_string()),
            "output_format" | "test_output_format" | "test_name_format" => {
                assert!(FORMATS.contains(&value.as_str().unwrap()), "{key}: {value}")
            }
            "visibility" | "stdout_visibility" => {
                assert!(VISIBILITY.contains(&value.as_str().unwrap()), "{key}: {value}")
            }
            "extra_data" => assert!(value.is_object()),
            "tests" | "leaderboard" => assert!(value.is_array()),
            _ => unreachable!(),
        }
    }
    let tests = document["tests"].as_array().map_or(&[][..], Vec::as_slice);
    // The score is required at the top unless every test has one.
    assert!(
        object.contains_key("score") || tests.iter().all(|test| test.get("score").is_some()),
        "no score: {document:#}"
    );
    for test in tests {
        for (key, value) in test.as_object().expect("a test is an object") {
            assert!(TEST.contains(&key.as_str()), "undocumented test field {key}");
            match key.as_str() {
                "score" | "max_score" => assert!(value.is_number(), "{key}: {value}"),
                "status" => assert!(["passed", "failed"].contains(&value.as_str().unwrap())),
                "name" | "number" | "output" => assert!(value.is_string(), "{key}: {value}"),
                "output_format" | "name_format" => {
                    assert!(FORMATS.contains(&value.as_str().unwrap()), "{key}: {value}")
                }
                "visibility" => assert!(VISIBILITY.contains(&value.as_str().unwrap())),
                "tags" => assert!(value.is_array()),
                "extra_data" => assert!(value.is_object()),
                _ => unreachable!(),
            }
        }
    }
}

/// Writes the package with `args` and unpacks it into `root/source` as Gradescope does;
/// returns the zip's entry names in order.
fn package_and_unpack(root: &Path, args: &[&str]) -> Vec<String> {
    let zip_path = root.join("autograder.zip");
    let mut all = vec!["gradescope", "package", "--out", path_arg(&zip_path)];
    all.extend_from_slice(args);
    let output = shadegrade(&all);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert!(text(&output.stdout).contains("rubric.toml"), "{}", text(&output.stdout));
    let mut archive = zip::ZipArchive::new(fs::File::open(&zip_path).unwrap()).unwrap();
    let names: Vec<String> = (0..archive.len())
        .map(|at| archive.by_index(at).unwrap().name().unwrap().into_owned())
        .collect();
    let source = root.join("source");
    archive.extract(&source).unwrap();
    for executable in ["setup.sh", "run_autograder", "shadegrade"] {
        let mode = archive.by_name(executable).unwrap().unix_mode().unwrap();
        assert_eq!(mode & 0o777, 0o755, "{executable}");
        let extracted = fs::metadata(source.join(executable)).unwrap().permissions().mode();
        assert_eq!(extracted & 0o111, 0o111, "{executable} is executable once unpacked");
    }
    let mut rubric = String::new();
    archive.by_name("rubric.toml").unwrap().read_to_string(&mut rubric).unwrap();
    assert!(rubric.contains("[[check]]"));
    fs::remove_file(&zip_path).unwrap();
    names
}

/// Runs setup.sh and then run_autograder in Gradescope's layout under `root`, with the
/// student's `example` as the submission; returns results.json.
fn run_in_layout(root: &Path, example: &str) -> Value {
    fs::create_dir_all(root.join("submission")).unwrap();
    fs::create_dir_all(root.join("results")).unwrap();
    copy_example(example, &root.join("submission").join(example));
    for script in ["setup.sh", "run_autograder"] {
        // Gradescope's working directory is the root; nothing may depend on the project's.
        let output = Command::new(root.join("source").join(script))
            .current_dir(root)
            .env("AUTOGRADER_ROOT", root)
            .env("NO_COLOR", "1")
            .output()
            .unwrap_or_else(|error| panic!("{script} runs: {error}"));
        assert!(
            output.status.success(),
            "{script}: {}{}",
            text(&output.stdout),
            text(&output.stderr)
        );
        if script == "setup.sh" {
            assert!(text(&output.stdout).contains("shadegrade"), "--version runs");
        }
    }
    let results = fs::read_to_string(root.join("results").join("results.json")).unwrap();
    let document: Value = serde_json::from_str(&results).unwrap();
    assert_valid_gradescope_results(&document);
    // What a student reads names no folder of the autograder and no file they cannot open.
    let root_text = path_arg(root);
    assert!(!results.contains(root_text), "{results}");
    assert!(!results.contains(".png"), "{results}");
    document
}

#[test]
fn gradescope_package_runs_in_gradescopes_layout_and_writes_valid_results() {
    let root = scratch("gradescope", "default");
    let names = package_and_unpack(&root, &[]);
    assert_eq!(names, ["setup.sh", "run_autograder", "rubric.toml", "shadegrade"]);
    assert_eq!(
        fs::read(root.join("source").join("rubric.toml")).unwrap(),
        shadegrade::scene::rubric::HW22.as_bytes(),
        "the built-in rubric"
    );
    assert_eq!(
        fs::metadata(root.join("source").join("shadegrade")).unwrap().len(),
        fs::metadata(BINARY).unwrap().len(),
        "the running binary itself"
    );

    let document = run_in_layout(&root, "oh_attenuation_missing.c");
    assert_eq!(document["score"], 16.0, "{document:#}");
    assert_eq!(document["output_format"], "md");
    assert_eq!(document["stdout_visibility"], "hidden");
    let tests = document["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 6);
    let attenuation = tests
        .iter()
        .find(|test| test["name"].as_str().unwrap().starts_with("attenuation"))
        .unwrap();
    assert_eq!(attenuation["status"], "failed");
    assert!(attenuation["output"].as_str().unwrap().contains("| the lecture's colour |"));
    assert_eq!(document["extra_data"]["mistakes"], serde_json::json!(["attenuation_missing"]));
    assert_eq!(document["extra_data"]["backend"], "auto", "the default backend");
    fs::remove_dir_all(&root).unwrap();
}

/// A course's own rubric with a model beside it and a check hidden until the due date,
/// graded on the CPU backend with a shorter deadline: all of it reaches Gradescope.
#[test]
fn gradescope_package_carries_the_rubric_its_models_the_deadline_and_the_backend() {
    let root = scratch("gradescope", "course");
    let course = root.join("course");
    fs::create_dir_all(course.join("models")).unwrap();
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/model/course_good.obj");
    fs::copy(&model, course.join("models/tetra.obj")).unwrap();
    let rubric = shadegrade::scene::rubric::HW22
        .replacen(
            "id = \"attenuation\"\n",
            "id = \"attenuation\"\nvisibility = \"after_due_date\"\n",
            1,
        )
        .replacen(
            "name = \"ambient_1\"\n",
            "name = \"ambient_1\"\nmodel = \"./models/tetra.obj\"\n",
            1,
        );
    fs::write(course.join("rubric.toml"), &rubric).unwrap();
    let layout = root.join("autograder");
    fs::create_dir_all(&layout).unwrap();
    let rubric_arg = course.join("rubric.toml");
    let names = package_and_unpack(
        &layout,
        &["--rubric", path_arg(&rubric_arg), "--deadline", "100", "--backend", "cpu"],
    );
    assert_eq!(
        names,
        ["setup.sh", "run_autograder", "rubric.toml", "models/tetra.obj", "shadegrade"]
    );
    let script = fs::read_to_string(layout.join("source/run_autograder")).unwrap();
    assert!(script.contains("\nDEADLINE=100\n") && script.contains("\nBACKEND=cpu\n"), "{script}");

    let document = run_in_layout(&layout, "oh_attenuation_missing.c");
    assert_eq!(document["extra_data"]["backend"], "cpu");
    let tests = document["tests"].as_array().unwrap();
    for test in tests {
        let hidden = test["name"].as_str().unwrap().starts_with("attenuation");
        assert_eq!(test["visibility"], if hidden { "after_due_date" } else { "visible" }, "{test}");
    }
    assert!(!document["output"].as_str().unwrap().contains("attenuation_missing"), "{document:#}");

    // A model outside the rubric's folder is refused before anything is written.
    let outside = rubric.replacen("./models/tetra.obj", "../tetra.obj", 1);
    fs::copy(&model, root.join("tetra.obj")).unwrap();
    fs::write(course.join("outside.toml"), outside).unwrap();
    let zip_path = root.join("outside.zip");
    let output = shadegrade(&[
        "gradescope",
        "package",
        "--out",
        path_arg(&zip_path),
        "--rubric",
        path_arg(&course.join("outside.toml")),
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        text(&output.stderr).contains("not inside the rubric's folder"),
        "{}",
        text(&output.stderr)
    );
    assert!(!zip_path.exists());
    fs::remove_dir_all(&root).unwrap();
}
