//! `grades.csv`: one row per student for a gradebook, columns
//! `id,status,score,max_score,<one per check id, in rubric order>,mistakes,review` (`review`:
//! the reasons the instructor should look, `; `-separated, empty for none).
//!
//! RFC 4180 (CRLF line ends; a field with a comma, quote or line break is quoted, quotes
//! doubled), and safe to open in a spreadsheet: a field that starts with `=`, `+`, `-`, `@`,
//! a tab or a carriage return gets a leading `'`, so a student id such as `=HYPERLINK(..)` is
//! text, not a formula. Written by hand: a CSV crate is more than these lines.
//!
//! Tests: `tests/report.rs`.

use crate::result::{BatchResult, CheckId};

use super::labels;

/// The check ids in rubric order: the order the grader reports them in, over all submissions
/// (a compile error may report fewer checks than a graded submission).
pub fn check_columns(batch: &BatchResult) -> Vec<CheckId> {
    let mut ids: Vec<CheckId> = Vec::new();
    for check in batch.submissions.iter().flat_map(|submission| &submission.checks) {
        if !ids.contains(&check.id) {
            ids.push(check.id);
        }
    }
    ids
}

/// One field, defended against formulas and quoted where RFC 4180 needs it.
pub fn field(text: &str) -> String {
    let defended = if text.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{text}")
    } else {
        text.to_string()
    };
    if defended.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", defended.replace('"', "\"\""))
    } else {
        defended
    }
}

/// The whole file: a header row and one row per submission, in batch order. A check a
/// submission has no result for is an empty cell.
pub fn grades_csv(batch: &BatchResult) -> String {
    let columns = check_columns(batch);
    let mut header = vec!["id".to_string(), "status".into(), "score".into(), "max_score".into()];
    header.extend(columns.iter().map(|id| id.as_str().to_owned()));
    header.push("mistakes".into());
    header.push("review".into());
    let mut out = row(&header);
    for submission in &batch.submissions {
        let mut cells = vec![
            submission.id.clone(),
            labels::status_id(submission.status).to_string(),
            labels::points(submission.score),
            labels::points(submission.max_score),
        ];
        for id in &columns {
            let check = submission.checks.iter().find(|check| check.id == *id);
            cells.push(check.map(|check| labels::points(check.score)).unwrap_or_default());
        }
        let mistakes: Vec<&str> =
            submission.mistakes.iter().map(|mistake| mistake.id.as_str()).collect();
        cells.push(mistakes.join(";"));
        cells.push(submission.review.join("; "));
        out.push_str(&row(&cells));
    }
    out
}

fn row(cells: &[String]) -> String {
    let fields: Vec<String> = cells.iter().map(|cell| field(cell)).collect();
    format!("{}\r\n", fields.join(","))
}
