//! The example class in `submissions/`: every submission gets the verdict that
//! `tests/data/class_expected.toml` gives it (correct ones full marks; each mistake loses points
//! in the check it targets and is named).

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use shadegrade::grade::{Status, SubmissionResult};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Expected {
    status: String,
    full_marks: bool,
    failed_checks: Vec<String>,
    mistake: Option<String>,
}

fn status_name(status: Status) -> String {
    serde_json::to_value(status).unwrap().as_str().unwrap().to_owned()
}

fn verdict_problems(result: &SubmissionResult, expected: &Expected) -> Vec<String> {
    let mut problems = Vec::new();
    if status_name(result.status) != expected.status {
        problems.push(format!("status {:?}, expected {}", result.status, expected.status));
    }
    let full = result.score >= result.max_score - 1e-9;
    if full != expected.full_marks {
        problems.push(format!(
            "score {}/{}, expected full marks: {}",
            result.score, result.max_score, expected.full_marks
        ));
    }
    for id in &expected.failed_checks {
        match result.checks.iter().find(|check| &check.id == id) {
            Some(check) if check.passed || check.score >= check.max_score => {
                problems.push(format!("check {id} passed"))
            }
            None => problems.push(format!("check {id} missing")),
            _ => {}
        }
    }
    let named: Vec<&str> = result.mistakes.iter().map(|mistake| mistake.id.as_str()).collect();
    match &expected.mistake {
        Some(mistake) if !named.contains(&mistake.as_str()) => {
            problems.push(format!("named {named:?}, expected {mistake}"))
        }
        None if !named.is_empty() => problems.push(format!("named {named:?}, expected none")),
        _ => {}
    }
    problems
}

#[test]
fn every_example_submission_gets_its_expected_verdict() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let expected: BTreeMap<String, Expected> = toml::from_str(
        &std::fs::read_to_string(root.join("tests/data/class_expected.toml")).unwrap(),
    )
    .unwrap();
    let mut entries: Vec<_> =
        std::fs::read_dir(root.join("submissions")).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    assert_eq!(
        entries.len(),
        expected.len(),
        "every submission has an expected verdict and no more"
    );
    let mut table = String::from("submission | status | score | failed checks | mistakes\n");
    let mut wrong = Vec::new();
    for path in entries {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let expected =
            expected.get(&stem).unwrap_or_else(|| panic!("{stem} has no expected verdict"));
        let result = crate::grade::grade(&stem, &path);
        let failed: Vec<&str> =
            result.checks.iter().filter(|c| !c.passed).map(|c| c.id.as_str()).collect();
        let named: Vec<&str> = result.mistakes.iter().map(|m| m.id.as_str()).collect();
        table.push_str(&format!(
            "{stem} | {:?} | {}/{} | {failed:?} | {named:?}\n",
            result.status, result.score, result.max_score
        ));
        let problems = verdict_problems(&result, expected);
        if !problems.is_empty() {
            let messages: Vec<String> = result
                .checks
                .iter()
                .filter(|c| !c.passed)
                .map(|c| format!("{}: {}", c.id, c.message))
                .collect();
            wrong.push(format!("{stem}: {}\n    {}", problems.join("; "), messages.join("\n    ")));
        }
    }
    eprintln!("{table}");
    assert!(wrong.is_empty(), "verdicts differ:\n{}\n{table}", wrong.join("\n"));
}

#[test]
fn the_corpus_graded_as_one_class_gives_every_folder_a_status() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus/submissions");
    let Ok(entries) = std::fs::read_dir(&root) else {
        eprintln!("skipped: ../shared/corpus/submissions is not in this checkout");
        return;
    };
    let mut folders: Vec<_> = entries.map(|entry| entry.unwrap().path()).collect();
    folders.sort();
    let mut table = String::new();
    for folder in &folders {
        let id = folder.file_name().unwrap().to_string_lossy().into_owned();
        let result = crate::grade::grade(&id, folder);
        let named: Vec<&str> = result.mistakes.iter().map(|m| m.id.as_str()).collect();
        table.push_str(&format!(
            "{id} | {:?} | {}/{} | {named:?}\n",
            result.status, result.score, result.max_score
        ));
        assert!(result.score >= 0.0 && result.score <= result.max_score, "{id}: {}", result.score);
        assert_eq!(result.checks.len(), 6, "{id}: every check has a verdict");
    }
    eprintln!("{table}");
    assert_eq!(table.lines().count(), folders.len());
}
