//! The Gradescope autograder file `results.json` for one submission (written by
//! `check --gradescope FILE` inside Gradescope, and into each submission's folder by `grade`).
//!
//! Gradescope's autograder specification: a top-level `score` (it overrides the sum of the
//! tests), `output` shown above the tests, `output_format`, and `tests`, each with `name`,
//! `score`, `max_score`, `status` (`passed` or `failed`) and `output`. One test per check;
//! outputs are plain text (`text`), so a student's `<` in a message shows as written.
//! A submission that was not graded (compile error, timeout, ..) scores 0 (the top-level
//! score, whatever its checks say), its diagnostics are in the top-level `output`, and the
//! checks it has keep their own verdicts; with none, one failed test names the status. An
//! instructor's override (`grade --overrides`) sets the top-level score, graded or not, and
//! the output says so with its reason; the tests keep the checks' own points.
//!
//! Tests: `tests/report.rs`.

use serde::{Deserialize, Serialize};

use crate::result::{Status, SubmissionResult};

use super::labels;

/// The document Gradescope reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GradescopeResults {
    pub score: f64,
    pub output: String,
    pub output_format: String,
    pub test_output_format: String,
    pub tests: Vec<GradescopeTest>,
    pub stdout_visibility: String,
}

/// One test case: one rubric check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GradescopeTest {
    /// `<check id>: <title>`.
    pub name: String,
    pub score: f64,
    pub max_score: f64,
    /// `passed` or `failed`.
    pub status: String,
    /// The check's message and the hint of the mistake that explains it.
    pub output: String,
    pub output_format: String,
}

/// The results of one submission in Gradescope's form.
pub fn results(submission: &SubmissionResult) -> GradescopeResults {
    let graded = submission.status == Status::Graded;
    let mut tests: Vec<GradescopeTest> = submission
        .checks
        .iter()
        .map(|check| {
            let mut output = check.message.trim().to_string();
            for mistake in labels::mistakes_for_check(submission, check) {
                output
                    .push_str(&format!("\n\nLikely mistake ({}): {}", mistake.id, mistake.message));
            }
            GradescopeTest {
                name: format!("{}: {}", check.id, labels::check_title(check.id)),
                score: check.score,
                max_score: check.max_score,
                status: if check.passed { "passed" } else { "failed" }.to_string(),
                output,
                output_format: "text".to_string(),
            }
        })
        .collect();
    if !graded && tests.is_empty() {
        // Without a test Gradescope would show no breakdown at all; say what happened.
        tests.push(GradescopeTest {
            name: format!(
                "{}: {}",
                labels::status_id(submission.status),
                "the submission could not be graded"
            ),
            score: 0.0,
            max_score: submission.max_score,
            status: "failed".to_string(),
            output: labels::status_explanation(submission.status).to_string(),
            output_format: "text".to_string(),
        });
    }
    GradescopeResults {
        score: final_score(submission),
        output: summary(submission),
        output_format: "text".to_string(),
        test_output_format: "text".to_string(),
        tests,
        stdout_visibility: "visible".to_string(),
    }
}

/// The file's text, pretty-printed, ending in a newline.
pub fn to_json(submission: &SubmissionResult) -> String {
    // Strings and finite or NaN (`null`) numbers only: serializing cannot fail.
    let mut text =
        serde_json::to_string_pretty(&results(submission)).expect("Gradescope results serialize");
    text.push('\n');
    text
}

/// The score Gradescope records: the instructor's override when there is one, else the
/// computed score of a graded submission and 0 for one not graded.
fn final_score(submission: &SubmissionResult) -> f64 {
    match (&submission.overridden, submission.status) {
        (Some(overridden), _) => overridden.score,
        (None, Status::Graded) => submission.score,
        (None, _) => 0.0,
    }
}

/// The text above the tests: score, status, the override, the named mistakes and every
/// diagnostic.
fn summary(submission: &SubmissionResult) -> String {
    let mut out = format!(
        "shadegrade: {} / {} points ({})\n{}\n",
        labels::points(final_score(submission)),
        labels::points(submission.max_score),
        labels::status_label(submission.status),
        labels::status_explanation(submission.status),
    );
    if let Some(overridden) = &submission.overridden {
        out.push_str(&format!("\n{}\n", labels::override_sentence(overridden)));
    }
    for mistake in &submission.mistakes {
        out.push_str(&format!("\nLikely mistake ({}): {}\n", mistake.id, mistake.message));
    }
    if !submission.diagnostics.is_empty() {
        out.push_str("\nDiagnostics:\n");
        for diagnostic in &submission.diagnostics {
            out.push_str(&labels::diagnostic_text(diagnostic));
            out.push_str("\n\n");
        }
    }
    out.trim_end().to_string()
}
