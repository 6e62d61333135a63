//! `grades.csv`: one row per student for a gradebook, columns
//! `id,status,score,max_score,<one per check id, in rubric order>,mistakes,review` (`review`:
//! the reasons the instructor should look, `; `-separated, empty for none). With a roster
//! (`grade --roster`), `student_id,name` follow `id` (empty where no row matched); with an
//! override (`grade --overrides`), `score` is the final score and
//! `computed_score,override_reason,override_by` come last (empty for a student without one).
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
    let mut rows = Vec::with_capacity(batch.submissions.len() + 1);
    let roster = batch.roster.is_some();
    let overrides = batch.submissions.iter().any(|submission| submission.overridden.is_some());
    let mut header = vec!["id".to_string()];
    if roster {
        header.extend(["student_id".into(), "name".into()]);
    }
    header.extend(["status".into(), "score".into(), "max_score".into()]);
    header.extend(columns.iter().map(|id| id.as_str().to_owned()));
    header.extend(["mistakes".into(), "review".into()]);
    if overrides {
        header.extend(["computed_score".into(), "override_reason".into(), "override_by".into()]);
    }
    rows.push(header);
    for submission in &batch.submissions {
        let mut cells = vec![submission.id.clone()];
        if roster {
            let student = submission.student.as_ref();
            cells.push(student.map(|student| student.student_id.clone()).unwrap_or_default());
            cells.push(student.map(|student| student.name.clone()).unwrap_or_default());
        }
        cells.extend([
            labels::status_id(submission.status).to_string(),
            labels::points(submission.score),
            labels::points(submission.max_score),
        ]);
        for id in &columns {
            let check = submission.checks.iter().find(|check| check.id == *id);
            cells.push(check.map(|check| labels::points(check.score)).unwrap_or_default());
        }
        let mistakes: Vec<&str> =
            submission.mistakes.iter().map(|mistake| mistake.id.as_str()).collect();
        cells.push(mistakes.join(";"));
        cells.push(submission.review.join("; "));
        if overrides {
            let overridden = submission.overridden.as_ref();
            cells.push(
                overridden
                    .map(|overridden| labels::points(overridden.computed_score))
                    .unwrap_or_default(),
            );
            cells.push(overridden.map(|overridden| overridden.reason.clone()).unwrap_or_default());
            cells.push(overridden.and_then(|overridden| overridden.by.clone()).unwrap_or_default());
        }
        rows.push(cells);
    }
    spreadsheet(&rows)
}

/// Rows as a spreadsheet opens them (the module doc): the byte-order mark, RFC 4180 with CRLF
/// line ends, every cell [`defend`]ed. Every row must have as many cells as the first.
pub fn spreadsheet(rows: &[Vec<String>]) -> String {
    let mut writer = ::csv::WriterBuilder::new()
        .terminator(::csv::Terminator::CRLF)
        .from_writer(BOM.as_bytes().to_vec());
    for cells in rows {
        // Writing into memory fails only on a row of another length than the first's.
        writer.write_record(cells.iter().map(|cell| defend(cell).into_owned())).expect("a row");
    }
    let bytes = writer.into_inner().expect("writing into memory");
    String::from_utf8(bytes).expect("UTF-8 fields make a UTF-8 file")
}
