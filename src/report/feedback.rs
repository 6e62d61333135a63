//! The plain-text feedback a student reads for one submission (`OUT/<id>/feedback.txt`): the
//! score, the likely mistake with its hint, every check with its points and message, the
//! diagnostics at the student's own lines, and where the images are.
//!
//! Tests: `tests/report.rs`.

use crate::result::{Status, SubmissionResult};

use super::labels;

/// Lines are wrapped at this many columns.
const WIDTH: usize = 88;

/// The feedback page, ending in a newline.
pub fn feedback_text(submission: &SubmissionResult) -> String {
    let mut out = String::new();
    let title = format!("shadegrade feedback for {}", submission.id);
    out.push_str(&format!("{title}\n{}\n\n", "=".repeat(title.chars().count())));
    out.push_str(&format!(
        "Score: {} / {} ({})\n",
        labels::points(submission.score),
        labels::points(submission.max_score),
        labels::status_label(submission.status),
    ));
    if let Some(overridden) = &submission.overridden {
        out.push_str(&labels::wrap(&labels::override_sentence(overridden), WIDTH, ""));
    }
    if submission.status != Status::Graded {
        out.push_str(&labels::wrap(labels::status_explanation(submission.status), WIDTH, ""));
    } else if labels::full_marks(submission) {
        out.push_str("Full marks: every check passed.\n");
    }
    if !submission.path.as_os_str().is_empty() {
        out.push_str(&format!("Submission: {}\n", submission.path.display()));
    }
    if !submission.pair.is_empty() {
        out.push_str(&labels::wrap(&format!("Shaders graded: {}", submission.pair), WIDTH, ""));
    }

    if !submission.bindings.is_empty() {
        out.push_str("\nHow your program's inputs were read\n");
        for binding in &submission.bindings {
            out.push_str(&labels::wrap(&binding.evidence, WIDTH, "  "));
        }
    }
    if !submission.review.is_empty() {
        out.push_str("\nFor your instructor to look at\n");
        for reason in &submission.review {
            out.push_str(&labels::wrap(reason, WIDTH, "  "));
        }
    }

    if !submission.mistakes.is_empty() {
        let heading =
            if submission.mistakes.len() == 1 { "Likely mistake" } else { "Likely mistakes" };
        out.push_str(&format!("\n{heading}\n"));
        for mistake in &submission.mistakes {
            out.push_str(&format!("  {}\n", mistake.id));
            out.push_str(&labels::wrap(&mistake.message, WIDTH, "    "));
        }
    }

    if !submission.checks.is_empty() {
        out.push_str("\nChecks\n");
        let id_width = submission.checks.iter().map(|check| check.id.as_str().len()).max();
        let id_width = id_width.unwrap_or(0);
        for check in &submission.checks {
            let verdict = if check.passed { "PASS" } else { "FAIL" };
            let earned =
                format!("{} / {}", labels::points(check.score), labels::points(check.max_score));
            out.push_str(&format!(
                "  {verdict}  {:id_width$}  {earned:>7}  {}\n",
                check.id,
                labels::check_title(check.id),
            ));
            out.push_str(&labels::wrap(&check.message, WIDTH, "        "));
            for mistake in labels::mistakes_for_check(submission, check) {
                out.push_str(&format!("        -> likely mistake: {}\n", mistake.id));
            }
            if let Some(evidence) = &check.evidence {
                out.push_str(&format!(
                    "        -> line by line: shadegrade debug {} --probe {}\n",
                    submission.path.display(),
                    evidence.probe
                ));
            }
        }
    }

    if !submission.diagnostics.is_empty() {
        out.push_str("\nDiagnostics\n");
        for diagnostic in &submission.diagnostics {
            let text = labels::diagnostic_text(diagnostic);
            if diagnostic.rendered.is_empty() {
                // One sentence (a note): wrapped as the messages above are.
                out.push_str(&labels::wrap(&text, WIDTH, "  "));
            } else {
                // The compiler's picture of the student's lines: kept as drawn.
                for line in text.lines() {
                    out.push_str(format!("  {line}").trim_end());
                    out.push('\n');
                }
            }
            out.push('\n');
        }
        out.pop();
    }

    if !submission.images.is_empty() {
        out.push_str("\nImages (in the folder of this file)\n");
        out.push_str(&labels::wrap(
            "For each scene: the reference, your rendering, and their difference (0 = identical, \
             1 = very different): a FLIP heat map, the perceptual difference, or the plain \
             largest channel difference, as each scene's line says (by default, FLIP for the \
             scenes that do not match).",
            WIDTH,
            "  ",
        ));
        for scene in &submission.images {
            out.push_str(&format!(
                "  {}  ({} mean {:.3})\n    reference:  {}\n    yours:      {}\n    \
                 difference: {}\n",
                scene.scene,
                labels::metric_name(scene.difference_metric),
                scene.difference_mean,
                scene.reference,
                scene.student,
                scene.difference,
            ));
        }
    }
    out
}
