//! The Gradescope autograder file `results.json` for one submission (written by
//! `check --gradescope FILE` inside Gradescope, and into each submission's folder by `grade`).
//!
//! Gradescope's autograder specification: a top-level `score` (it overrides the sum of the
//! tests), `output` shown above the tests, `output_format` and `test_output_format`,
//! `stdout_visibility`, `extra_data` (stored, shown to no student), and `tests`, each with
//! `name`, `score`, `max_score`, `status` (`passed` or `failed`), `output`, `output_format`
//! and `visibility`. One test per check.
//!
//! Outputs are Markdown (`md`): the check's message, the likely mistake, and the numbers of
//! the probe that shows it (a table: the inputs, the lecture's colour, the student's, the
//! student's line); the top-level output holds the score, the status, an override, and each
//! diagnostic in a code block. Whatever came from the student is escaped
//! ([`super::markdown`]). Nothing names a file a student cannot open: no image paths (images
//! stay with the instructor's `grade --out`), no folders of the autograder.
//!
//! Visibility: each test takes its check's `visibility` from the rubric (`visible`,
//! `after_due_date`, `after_published`, `hidden`). What a hidden check found stays in its
//! test: the top-level output lists only the mistakes whose own check is visible, and the
//! autograder's stdout (which repeats the feedback of every check) is `hidden`.
//!
//! A submission that was not graded (compile error, timeout, ..) scores 0 (the top-level
//! score, whatever its checks say), its diagnostics are in the top-level `output`, and the
//! checks it has keep their own verdicts; with none, one failed test names the status. An
//! instructor's override (`grade --overrides`) sets the top-level score, graded or not, and
//! the output says so with its reason; the tests keep the checks' own points.
//!
//! Tests: `tests/report.rs`, and `tests/gradescope.rs` (the package in Gradescope's layout).

use serde::{Deserialize, Serialize};

use crate::result::{BindingResult, EvidenceResult, Status, SubmissionResult, Visibility};

use super::labels;
use super::markdown::{cell, code_block, escape};

/// The document Gradescope reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GradescopeResults {
    pub score: f64,
    pub output: String,
    pub output_format: String,
    pub test_output_format: String,
    pub tests: Vec<GradescopeTest>,
    pub stdout_visibility: String,
    pub extra_data: ExtraData,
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
    /// The check's message, the mistake that explains it and the probe's numbers (Markdown).
    pub output: String,
    pub output_format: String,
    /// The rubric's `visibility` of the check.
    pub visibility: String,
}

/// What Gradescope stores with the result for the instructor (its API and exports carry it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExtraData {
    /// `graded`, `compile_error`, `timeout`, ...
    pub status: String,
    /// The ids of the named mistakes.
    pub mistakes: Vec<String>,
    /// The roles read from names other than the lecture's.
    pub bindings: Vec<BindingResult>,
    /// Why an instructor should look at it.
    pub review: Vec<String>,
    /// The tool's version, the rubric's hash, the backend and the renderer (empty in a result
    /// written before shadegrade recorded them).
    pub version: String,
    pub rubric_hash: String,
    pub backend: String,
    pub renderer: String,
}

/// The results of one submission in Gradescope's form.
pub fn results(submission: &SubmissionResult) -> GradescopeResults {
    let graded = submission.status == Status::Graded;
    let mut tests: Vec<GradescopeTest> = submission
        .checks
        .iter()
        .map(|check| {
            let mut output = escape(check.message.trim());
            for mistake in labels::mistakes_for_check(submission, check) {
                output.push_str(&format!(
                    "\n\n**Likely mistake** (`{}`): {}",
                    mistake.id,
                    escape(&mistake.message)
                ));
            }
            if let Some(evidence) = &check.evidence {
                output.push_str("\n\n");
                output.push_str(&evidence_table(evidence));
            }
            GradescopeTest {
                name: format!("{}: {}", check.id, labels::check_title(check.id)),
                score: check.score,
                max_score: check.max_score,
                status: if check.passed { "passed" } else { "failed" }.to_string(),
                output: output.trim_end().to_string(),
                output_format: "md".to_string(),
                visibility: check.visibility.as_str().to_string(),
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
            output: escape(labels::status_explanation(submission.status)),
            output_format: "md".to_string(),
            visibility: Visibility::Visible.as_str().to_string(),
        });
    }
    let provenance = submission.provenance.as_ref();
    let recorded = |field: fn(&crate::result::Provenance) -> &str| {
        provenance.map_or_else(String::new, |provenance| field(provenance).to_owned())
    };
    GradescopeResults {
        score: final_score(submission),
        output: summary(submission),
        output_format: "md".to_string(),
        test_output_format: "md".to_string(),
        tests,
        // The autograder's stdout repeats every check's feedback, hidden checks included.
        stdout_visibility: Visibility::Hidden.as_str().to_string(),
        extra_data: ExtraData {
            status: labels::status_id(submission.status).to_owned(),
            mistakes: submission.mistakes.iter().map(|mistake| mistake.id.to_string()).collect(),
            bindings: submission.bindings.clone(),
            review: submission.review.clone(),
            version: recorded(|provenance| &provenance.version),
            rubric_hash: recorded(|provenance| &provenance.rubric_hash),
            backend: recorded(|provenance| &provenance.backend),
            renderer: recorded(|provenance| &provenance.renderer),
        },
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

/// A probe's numbers as a table: each input, the lecture's colour, the student's, and the
/// student's line when the trace found it.
fn evidence_table(evidence: &EvidenceResult) -> String {
    let numbers = |values: &[f64]| {
        let items: Vec<String> = values.iter().map(|value| format!("{value:.3}")).collect();
        format!("({})", items.join(", "))
    };
    let mut out = format!("| probe `{}` | value |\n| --- | --- |\n", evidence.probe);
    for (name, values) in &evidence.inputs {
        out.push_str(&format!("| `{name}` | {} |\n", numbers(values)));
    }
    out.push_str(&format!("| the lecture's colour | {} |\n", numbers(&evidence.expected)));
    let got = evidence.got.as_deref().map_or_else(|| "discarded".to_owned(), numbers);
    out.push_str(&format!("| your program's colour | {got} |\n"));
    if let (Some(file), Some(line)) = (&evidence.file, evidence.line) {
        out.push_str(&format!("| where | {} line {line} |\n", cell(file)));
    }
    if let Some(expression) = &evidence.expression {
        out.push_str(&format!("| the expression there | {} |\n", cell(&format!("`{expression}`"))));
    }
    out
}

/// The text above the tests: score, status, the override, the named mistakes of visible checks
/// and every diagnostic.
fn summary(submission: &SubmissionResult) -> String {
    let mut out = format!(
        "**shadegrade: {} / {} points** ({})\n\n{}\n",
        labels::points(final_score(submission)),
        labels::points(submission.max_score),
        labels::status_label(submission.status),
        escape(labels::status_explanation(submission.status)),
    );
    if let Some(overridden) = &submission.overridden {
        out.push_str(&format!("\n{}\n", escape(&labels::override_sentence(overridden))));
    }
    let shown = |mistake: &&crate::result::MistakeResult| {
        let own = mistake.id.check();
        submission
            .checks
            .iter()
            .find(|check| check.id == own)
            .is_none_or(|check| check.visibility.is_visible())
    };
    for mistake in submission.mistakes.iter().filter(shown) {
        out.push_str(&format!(
            "\n**Likely mistake** (`{}`): {}\n",
            mistake.id,
            escape(&mistake.message)
        ));
    }
    if !submission.diagnostics.is_empty() {
        out.push_str("\n**Diagnostics**\n\n");
        for diagnostic in &submission.diagnostics {
            out.push_str(&code_block(&labels::diagnostic_text(diagnostic)));
            out.push('\n');
        }
    }
    out.trim_end().to_string()
}
