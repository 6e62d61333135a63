//! `grades.csv`: one row per student for a gradebook, columns
//! `id,status,score,max_score,<one per check id, in rubric order>,mistakes,review` (`review`:
//! the reasons the instructor should look, `; `-separated, empty for none).
//!
//! UTF-8 with a byte-order mark, so that Excel on a Korean (or any non-UTF-8) Windows reads
//! Korean names as written instead of as mojibake; RFC 4180 as the `csv` crate writes it (CRLF
//! line ends; a field with a comma, quote or line break is quoted, quotes doubled). Safe to
//! open in a spreadsheet: a field that starts with `=`, `+`, `-`, `@`, a tab or a carriage
//! return gets a leading `'` ([`defend`]), so a student id such as `=HYPERLINK(..)` is text,
//! not a formula.
//!
//! Tests: `tests/report.rs`.

use std::borrow::Cow;

use crate::result::{BatchResult, CheckId};

use super::labels;

/// The byte-order mark `grades.csv` starts with.
pub const BOM: &str = "\u{feff}";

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

/// `text` as a spreadsheet takes it as text: a leading `'` before what would start a formula.
pub fn defend(text: &str) -> Cow<'_, str> {
    if text.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        Cow::Owned(format!("'{text}"))
    } else {
        Cow::Borrowed(text)
    }
}

/// The whole file: the byte-order mark, a header row and one row per submission, in batch
/// order. A check a submission has no result for is an empty cell.
pub fn grades_csv(batch: &BatchResult) -> String {
    let columns = check_columns(batch);
    let mut writer = ::csv::WriterBuilder::new()
        .terminator(::csv::Terminator::CRLF)
        .from_writer(BOM.as_bytes().to_vec());
    // Writing into memory fails only on a row of another length than the header's, and every
    // row has one cell per column.
    let mut write = |cells: Vec<String>| {
        writer.write_record(cells.iter().map(|cell| defend(cell).into_owned())).expect("a row")
    };
    let mut header = vec!["id".to_string(), "status".into(), "score".into(), "max_score".into()];
    header.extend(columns.iter().map(|id| id.as_str().to_owned()));
    header.extend(["mistakes".into(), "review".into()]);
    write(header);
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
        write(cells);
    }
    let bytes = writer.into_inner().expect("writing into memory");
    String::from_utf8(bytes).expect("UTF-8 fields make a UTF-8 file")
}
