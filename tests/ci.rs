//! `check --format github` and `check --junit FILE` through the binary: the workflow commands
//! parsed by hand as GitHub's runner reads them (`::NAME key=value,...::message`), the job
//! summary appended to `$GITHUB_STEP_SUMMARY`, and the JUnit file read with an XML parser.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `shadegrade ARGS` in the repository with `GITHUB_STEP_SUMMARY` set to `summary` (or
/// unset): the exit code and stdout.
fn shadegrade(args: &[&str], summary: Option<&Path>) -> (i32, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadegrade"));
    command.args(args).current_dir(env!("CARGO_MANIFEST_DIR")).env("NO_COLOR", "1");
    match summary {
        Some(path) => command.env("GITHUB_STEP_SUMMARY", path),
        None => command.env_remove("GITHUB_STEP_SUMMARY"),
    };
    let output = command.output().expect("the binary runs");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.code() != Some(2), "the tool ran: {stderr}");
    (output.status.code().unwrap_or(-1), stdout)
}

/// A fresh folder for one test's files.
fn folder(name: &str) -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    folder
}

/// One workflow command as GitHub's runner parses it.
#[derive(Debug)]
struct Annotation {
    name: String,
    properties: Vec<(String, String)>,
    /// Unescaped.
    message: String,
}

impl Annotation {
    fn property(&self, key: &str) -> Option<&str> {
        self.properties.iter().find(|(name, _)| name == key).map(|(_, value)| value.as_str())
    }
}

/// The inverse of `escape_data` (and of `escape_property` with `colon_comma`).
fn unescape(text: &str, colon_comma: bool) -> String {
    let mut text = text.replace("%0D", "\r").replace("%0A", "\n");
    if colon_comma {
        text = text.replace("%3A", ":").replace("%2C", ",");
    }
    text.replace("%25", "%")
}

/// Parses one line `::NAME[ key=value,...]::message`, checking the escapes on the way: no
/// raw CR, no `:` or `,` inside a property value, every `%` an escape.
fn parse(line: &str) -> Annotation {
    assert!(!line.contains('\r'), "a raw CR in {line:?}");
    let rest = line.strip_prefix("::").unwrap_or_else(|| panic!("not a command: {line:?}"));
    let (head, message) =
        rest.split_once("::").unwrap_or_else(|| panic!("no `::` before the message: {line:?}"));
    let (name, properties) = head.split_once(' ').unwrap_or((head, ""));
    assert!(["error", "warning", "notice"].contains(&name), "{line:?}");
    let properties: Vec<(String, String)> = if properties.is_empty() {
        Vec::new()
    } else {
        properties
            .split(',')
            .map(|pair| {
                let (key, value) =
                    pair.split_once('=').unwrap_or_else(|| panic!("{pair:?} in {line:?}"));
                assert!(["file", "line", "col", "endLine", "endColumn", "title"].contains(&key));
                assert!(!value.contains(':'), "an unescaped `:` in {line:?}");
                (key.to_owned(), unescape(value, true))
            })
            .collect()
    };
    for (at, _) in message.match_indices('%') {
        let escape = &message[at..(at + 3).min(message.len())];
        assert!(["%25", "%0D", "%0A"].contains(&escape), "a raw `%` in {line:?}");
    }
    Annotation { name: name.to_owned(), properties, message: unescape(message, false) }
}

/// The `check --json` document's one submission.
fn json_result(path: &str) -> serde_json::Value {
    let (_, stdout) = shadegrade(&["check", path, "--json"], None);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    json["submissions"][0].clone()
}

#[test]
fn github_format_annotates_each_failed_check_and_diagnostic() {
    let summary = folder("ci-github-lim").join("summary.md");
    std::fs::write(&summary, "earlier step\n").unwrap();
    let (code, stdout) = shadegrade(
        &["check", "submissions/lim_no_diffuse_clamp.c", "--format", "github"],
        Some(&summary),
    );
    assert_eq!(code, 1, "points were lost, as in text format: {stdout}");
    let annotations: Vec<Annotation> = stdout.lines().map(parse).collect();
    let result = json_result("submissions/lim_no_diffuse_clamp.c");

    let failed: Vec<&serde_json::Value> = result["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|check| check["passed"] == false)
        .collect();
    assert!(!failed.is_empty());
    for check in &failed {
        let title = format!("shadegrade {}", check["id"].as_str().unwrap());
        let annotation = annotations
            .iter()
            .find(|annotation| annotation.property("title") == Some(title.as_str()))
            .unwrap_or_else(|| panic!("no annotation titled {title}: {stdout}"));
        assert_eq!(annotation.name, "error");
        assert_eq!(annotation.message, check["message"].as_str().unwrap());
        let evidence = &check["evidence"];
        if let (Some(file), Some(line)) = (evidence["file"].as_str(), evidence["line"].as_u64()) {
            assert_eq!(annotation.property("file"), Some(file));
            assert_eq!(annotation.property("line"), Some(line.to_string().as_str()));
        }
    }
    let titled = annotations.iter().filter(|annotation| annotation.property("title").is_some());
    assert_eq!(titled.count(), failed.len(), "one per failed check: {stdout}");
    let diagnostics = result["diagnostics"].as_array().unwrap();
    assert_eq!(annotations.len(), failed.len() + diagnostics.len(), "{stdout}");

    let markdown = std::fs::read_to_string(&summary).unwrap();
    assert!(markdown.starts_with("earlier step\n"), "appended, not replaced: {markdown}");
    assert!(markdown.contains("**Score: 16 / 20**"), "{markdown}");
    assert!(markdown.contains("| check | result | points | message |\n| --- |"), "{markdown}");
    assert!(markdown.contains("| diffuse | FAIL | 0 / 4 |"), "{markdown}");
    assert!(markdown.contains("| compile | PASS | 4 / 4 |"), "{markdown}");
    assert!(markdown.contains("- `no_diffuse_clamp`: "), "{markdown}");
    let rows = markdown.lines().filter(|line| line.starts_with("| ") && line.ends_with(" |"));
    // The header, its `| --- |` line, and one row per check.
    assert_eq!(rows.count(), 2 + result["checks"].as_array().unwrap().len(), "{markdown}");
}

#[test]
fn github_format_on_a_full_marks_program_prints_no_error() {
    let summary = folder("ci-github-kim").join("summary.md");
    let (code, stdout) =
        shadegrade(&["check", "submissions/kim_reference.c", "--format", "github"], Some(&summary));
    assert_eq!(code, 0, "{stdout}");
    let annotations: Vec<Annotation> = stdout.lines().map(parse).collect();
    assert!(annotations.iter().all(|annotation| annotation.name != "error"), "{stdout}");
    let markdown = std::fs::read_to_string(&summary).unwrap();
    assert!(markdown.contains("**Score: 20 / 20**"), "{markdown}");
    assert!(!markdown.contains("FAIL"), "{markdown}");
    // Outside Actions (no GITHUB_STEP_SUMMARY) there is nothing to append to, and no error.
    let (code, _) =
        shadegrade(&["check", "submissions/kim_reference.c", "--format", "github"], None);
    assert_eq!(code, 0);
}

/// The JUnit document's elements and attributes, as a parser reads them.
fn junit_elements(path: &Path) -> Vec<(String, Vec<(String, String)>)> {
    use xml::reader::{EventReader, XmlEvent};
    let file = std::fs::File::open(path).unwrap();
    let mut elements = Vec::new();
    for event in EventReader::new(std::io::BufReader::new(file)) {
        if let XmlEvent::StartElement { name, attributes, .. } = event.expect("well-formed XML") {
            let attributes = attributes
                .into_iter()
                .map(|attribute| (attribute.name.local_name, attribute.value))
                .collect();
            elements.push((name.local_name, attributes));
        }
    }
    elements
}

fn attribute<'a>(element: &'a (String, Vec<(String, String)>), key: &str) -> &'a str {
    element.1.iter().find(|(name, _)| name == key).map_or("", |(_, value)| value.as_str())
}

#[test]
fn junit_has_one_testcase_per_check_and_a_failure_per_failed_check() {
    let out = folder("ci-junit");
    for (submission, expected_failures) in
        [("submissions/lim_no_diffuse_clamp.c", None), ("submissions/kim_reference.c", Some(0))]
    {
        let junit = out.join("junit.xml");
        let (_, stdout) =
            shadegrade(&["check", submission, "--junit", junit.to_str().unwrap()], None);
        assert!(stdout.contains("Score:"), "the text output stays: {stdout}");
        let result = json_result(submission);
        let checks = result["checks"].as_array().unwrap();
        let failed: Vec<&serde_json::Value> =
            checks.iter().filter(|check| check["passed"] == false).collect();
        if let Some(expected) = expected_failures {
            assert_eq!(failed.len(), expected);
        } else {
            assert!(!failed.is_empty());
        }

        let elements = junit_elements(&junit);
        assert_eq!(elements[0].0, "testsuite", "one suite at the root");
        assert_eq!(attribute(&elements[0], "name"), "shadegrade");
        assert_eq!(attribute(&elements[0], "tests"), checks.len().to_string());
        assert_eq!(attribute(&elements[0], "failures"), failed.len().to_string());
        let cases: Vec<_> = elements.iter().filter(|element| element.0 == "testcase").collect();
        assert_eq!(cases.len(), checks.len());
        for (case, check) in cases.iter().zip(checks) {
            assert_eq!(attribute(case, "classname"), "shadegrade.hw22");
            assert_eq!(attribute(case, "name"), check["id"].as_str().unwrap());
        }
        let failures: Vec<_> = elements.iter().filter(|element| element.0 == "failure").collect();
        assert_eq!(failures.len(), failed.len());
        for (failure, check) in failures.iter().zip(&failed) {
            assert_eq!(attribute(failure, "message"), check["message"].as_str().unwrap());
        }
        let text = std::fs::read_to_string(&junit).unwrap();
        let score = format!("{} / 20", result["score"]).replace(".0 ", " ");
        assert!(text.contains("<system-out>") && text.contains(&score), "{score} in {text}");
    }
}
