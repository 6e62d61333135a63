//! `grade --roster FILE.csv`: who is behind each submission. The roster has the columns
//! `submission`, `student_id` and `name`, with a header row naming them (any order, other
//! columns ignored) or without one (then the first three columns, in that order); UTF-8 with
//! or without a byte-order mark.
//!
//! A submission matches the row whose `submission` is its id exactly, else its id without
//! the file's extension (`kim.c` for `kim`), else the part of its id before the first `_`
//! (`2023123456_hong` and `2023123456_hong.c` for `2023123456`, as learning systems name
//! the folders they export). Submissions no row matches and rows that match no submission
//! are listed (on stderr and in report.html); neither is an error.
//!
//! Tests: `tests/gradebook.rs`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::without_bom;
use crate::result::{BatchResult, RosterResult, StudentResult};

/// A roster as read.
#[derive(Debug, Clone, PartialEq)]
pub struct Roster {
    /// The file, as given.
    pub file: PathBuf,
    pub rows: Vec<RosterRow>,
}

/// One student of the roster.
#[derive(Debug, Clone, PartialEq)]
pub struct RosterRow {
    pub submission: String,
    pub student_id: String,
    pub name: String,
    /// Where it is in the file (1-based).
    pub line: usize,
}

/// Why a roster cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum RosterError {
    /// The file cannot be read.
    #[error("cannot read the roster {path}: {source}")]
    Unreadable { path: PathBuf, source: std::io::Error },
    /// The file is not a roster; `line` is 1-based.
    #[error("{path}:{line}: {message}")]
    Invalid { path: PathBuf, line: usize, message: String },
}

/// Reads a roster file.
pub fn load(path: &Path) -> Result<Roster, RosterError> {
    let bytes = std::fs::read(path)
        .map_err(|source| RosterError::Unreadable { path: path.to_owned(), source })?;
    let text = super::utf8_text(bytes).map_err(|line| RosterError::Invalid {
        path: path.to_owned(),
        line,
        message: "the roster is not UTF-8 (save it as \"CSV UTF-8\")".to_owned(),
    })?;
    parse(path, &text)
}

/// Parses a roster, as if read from `path`.
pub fn parse(path: &Path, text: &str) -> Result<Roster, RosterError> {
    let invalid = |line: usize, message: String| RosterError::Invalid {
        path: path.to_owned(),
        line,
        message,
    };
    let mut reader = ::csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(::csv::Trim::All)
        .from_reader(without_bom(text).as_bytes());
    let mut columns = [0, 1, 2];
    let mut rows: Vec<RosterRow> = Vec::new();
    let mut keys: BTreeMap<String, usize> = BTreeMap::new();
    for (index, record) in reader.records().enumerate() {
        let record = record.map_err(|error| {
            invalid(
                error.position().map_or(1, |position| position.line() as usize),
                error.to_string(),
            )
        })?;
        let line = record.position().map_or(index + 1, |position| position.line() as usize);
        if record.iter().all(str::is_empty) {
            continue;
        }
        if index == 0 && record.get(0).is_some_and(|cell| cell.eq_ignore_ascii_case("submission")) {
            for (slot, name) in columns.iter_mut().zip(["submission", "student_id", "name"]) {
                *slot = record.iter().position(|cell| cell.eq_ignore_ascii_case(name)).ok_or_else(
                    || invalid(line, format!("the header row has no column `{name}`")),
                )?;
            }
            continue;
        }
        let cell = |column: usize| record.get(column).unwrap_or_default().to_owned();
        if columns.iter().any(|&column| column >= record.len()) {
            return Err(invalid(
                line,
                format!(
                    "{} column(s) where the roster has submission, student_id and name",
                    record.len()
                ),
            ));
        }
        let row = RosterRow {
            submission: cell(columns[0]),
            student_id: cell(columns[1]),
            name: cell(columns[2]),
            line,
        };
        if row.submission.is_empty() {
            return Err(invalid(line, "the `submission` column is empty".to_owned()));
        }
        if let Some(&first) = keys.get(&row.submission) {
            return Err(invalid(
                line,
                format!(
                    "submission `{}` is already on the roster, at line {first}",
                    row.submission
                ),
            ));
        }
        keys.insert(row.submission.clone(), line);
        rows.push(row);
    }
    Ok(Roster { file: path.to_owned(), rows })
}

/// The keys a submission id may be on the roster as, in the order they are tried: the id, the
/// id without its extension, the id's part before the first `_`.
pub fn keys(id: &str) -> Vec<&str> {
    let mut keys = vec![id];
    if let Some((stem, _)) = id.rsplit_once('.').filter(|(stem, _)| !stem.is_empty()) {
        keys.push(stem);
    }
    if let Some((prefix, _)) = id.split_once('_').filter(|(prefix, _)| !prefix.is_empty()) {
        keys.push(prefix);
    }
    keys
}

impl Roster {
    /// The row submission `id` matches, if any.
    pub fn row_for(&self, id: &str) -> Option<&RosterRow> {
        keys(id).into_iter().find_map(|key| self.rows.iter().find(|row| row.submission == key))
    }
}

/// Names the student of each submission of `batch` that the roster matches and records in
/// `batch.roster` what did not match.
pub fn apply(batch: &mut BatchResult, roster: &Roster) {
    let mut matched = vec![false; roster.rows.len()];
    let mut unmatched_submissions = Vec::new();
    for submission in &mut batch.submissions {
        match roster.row_for(&submission.id) {
            Some(row) => {
                if let Some(index) = roster.rows.iter().position(|other| other == row) {
                    matched[index] = true;
                }
                submission.student = Some(student(row));
            }
            None => {
                submission.student = None;
                unmatched_submissions.push(submission.id.clone());
            }
        }
    }
    let unmatched_rows = roster
        .rows
        .iter()
        .zip(&matched)
        .filter(|(_, matched)| !**matched)
        .map(|(row, _)| student(row))
        .collect();
    batch.roster = Some(RosterResult {
        // The file's name only: the outputs never show the instructor's own folders.
        file: roster.file.file_name().map_or_else(
            || roster.file.display().to_string(),
            |name| name.to_string_lossy().into_owned(),
        ),
        unmatched_submissions,
        unmatched_rows,
    });
}

fn student(row: &RosterRow) -> StudentResult {
    StudentResult {
        submission: row.submission.clone(),
        student_id: row.student_id.clone(),
        name: row.name.clone(),
    }
}
