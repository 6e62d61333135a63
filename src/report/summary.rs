//! The table `grade` prints: one row per submission (id, status, score, the mistakes named)
//! and a line about the class.
//!
//! Tests: `tests/batch.rs` and `tests/cli.rs`.

use super::labels;
use crate::result::BatchResult;

/// One table row per submission: id, status, score, the mistakes named.
pub fn summary_table(batch: &BatchResult) -> String {
    let rows: Vec<[String; 4]> = batch
        .submissions
        .iter()
        .map(|submission| {
            let mistakes: Vec<&str> =
                submission.mistakes.iter().map(|mistake| mistake.id.as_str()).collect();
            [
                submission.id.clone(),
                labels::status_label(submission.status).to_owned(),
                format!(
                    "{}/{}{}",
                    labels::points(submission.score),
                    labels::points(submission.max_score),
                    if submission.overridden.is_some() { "*" } else { "" }
                ),
                mistakes.join(", "),
            ]
        })
        .collect();
    let header = ["id", "status", "score", "mistakes"].map(str::to_owned);
    let mut widths = [0; 3];
    for row in std::iter::once(&header).chain(&rows) {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let mut text = String::new();
    for row in std::iter::once(&header).chain(&rows) {
        let line = format!(
            "{:<w0$}  {:<w1$}  {:>w2$}  {}",
            row[0],
            row[1],
            row[2],
            row[3],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2]
        );
        text.push_str(line.trim_end());
        text.push('\n');
    }
    let full = batch.submissions.iter().filter(|submission| labels::full_marks(submission)).count();
    if batch.submissions.iter().any(|submission| submission.overridden.is_some()) {
        text.push_str("* the score an override gives (grades.csv and report.html say why)\n");
    }
    text.push_str(&format!(
        "{} submission(s): {full} with full marks, {} lost points; rubric {}, rendered with {}\n",
        batch.submissions.len(),
        batch.submissions.len() - full,
        batch.rubric,
        batch.renderer
    ));
    text
}
