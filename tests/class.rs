//! The example class in `submissions/`: every submission gets the verdict that
//! `tests/data/class_expected.toml` gives it (correct ones full marks; each mistake loses points
//! in the check it targets and is named).

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use shadegrade::grade::{Status, SubmissionResult};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expected {
    status: String,
    score: f64,
    /// Every check that does not pass, with the points it earns.
    lost: BTreeMap<String, f64>,
    mistake: Option<String>,
}

fn status_name(status: Status) -> String {
    serde_json::to_value(status).unwrap().as_str().unwrap().to_owned()
}

pub fn verdict_problems(result: &SubmissionResult, expected: &Expected) -> Vec<String> {
    let mut problems = Vec::new();
    if status_name(result.status) != expected.status {
        problems.push(format!("status {:?}, expected {}", result.status, expected.status));
    }
    if result.score != expected.score {
        problems.push(format!("score {}, expected {}", result.score, expected.score));
    }
    let lost: BTreeMap<String, f64> = result
        .checks
        .iter()
        .filter(|check| !check.passed || check.score < check.max_score)
        .map(|check| (check.id.as_str().to_owned(), check.score))
        .collect();
    if lost != expected.lost {
        problems.push(format!("checks lost {lost:?}, expected {:?}", expected.lost));
    }
    let named: Vec<&str> = result.mistakes.iter().map(|mistake| mistake.id.as_str()).collect();
    let expected_named: Vec<&str> = expected.mistake.iter().map(String::as_str).collect();
    if named != expected_named {
        problems.push(format!("named {named:?}, expected {expected_named:?}"));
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

/// The corpus graded as one class: the status table (status, score, named mistakes) is a
/// snapshot, so any change of a corpus verdict shows in review.
#[test]
fn the_corpus_graded_as_one_class_gives_every_folder_a_status() {
    let Some(folders) = crate::support::corpus_submissions("corpus_graded") else { return };
    let mut table = String::new();
    for folder in &folders {
        let id = folder.file_name().unwrap().to_string_lossy().into_owned();
        let result = crate::grade::grade(&id, folder);
        let named: Vec<&str> = result.mistakes.iter().map(|m| m.id.as_str()).collect();
        let lost: Vec<String> = result
            .checks
            .iter()
            .filter(|check| !check.passed)
            .map(|check| format!("{}={}", check.id, check.score))
            .collect();
        table.push_str(&format!(
            "{id} | {} | {}/{} | {} | {named:?}\n",
            status_name(result.status),
            result.score,
            result.max_score,
            lost.join(" ")
        ));
        assert_eq!(result.checks.len(), 6, "{id}: every check has a verdict");
    }
    assert_eq!(table.lines().count(), 32);
    insta::assert_snapshot!("corpus_status_table", table);
}
