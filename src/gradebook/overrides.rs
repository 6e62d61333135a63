//! `grade --overrides FILE`: the instructor's own word on a score, applied after grading. A file
//! is TOML (`*.toml`) or CSV (any other extension), one override per student:
//!
//! ```toml
//! [[override]]
//! student = "2023123456_hong"   # the submission id, as results.json names it
//! add = 1.5                     # points added (negative: taken off), or:
//! # score = 18                  # the score set
//! reason = "regrade request: the light vector was right"
//! by = "TA Kim"                 # optional
//! ```
//!
//! ```csv
//! student,add,score,reason,by
//! 2023123456_hong,1.5,,regrade request: the light vector was right,TA Kim
//! ```
//!
//! The CSV has a header row naming its columns (any order; `student` and `reason` required,
//! `add`, `score` and `by` optional), UTF-8 with or without a byte-order mark. Each override
//! has exactly one of `add` and `score`, and a reason. The score given is the computed score
//! plus `add`, or `score`, clamped to [0, max_score]; the result keeps the computed score
//! (`override.computed_score`). A file that does not say this is an error naming the file and
//! the line; an override naming a student not in the class is a warning, not an error.
//!
//! Tests: `tests/gradebook.rs`.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::{line_of, without_bom};
use crate::result::{BatchResult, OverrideResult};

/// One override of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The submission id.
    pub student: String,
    pub adjustment: Adjustment,
    pub reason: String,
    pub by: Option<String>,
    /// Where it is in the file (1-based).
    pub line: usize,
}

/// What an override does to the computed score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Adjustment {
    /// Points added (negative: taken off).
    Add(f64),
    /// The score set.
    Set(f64),
}

/// Why an override file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum OverridesError {
    /// The file cannot be read.
    #[error("cannot read the overrides file {path}: {source}")]
    Unreadable { path: PathBuf, source: std::io::Error },
    /// The file is not a valid overrides file; `line` is 1-based.
    #[error("{path}:{line}: {message}")]
    Invalid { path: PathBuf, line: usize, message: String },
}

/// Reads an overrides file: TOML when its name ends in `.toml`, else CSV.
pub fn load(path: &Path) -> Result<Vec<Override>, OverridesError> {
    let bytes = std::fs::read(path)
        .map_err(|source| OverridesError::Unreadable { path: path.to_owned(), source })?;
    let text = super::utf8_text(bytes).map_err(|line| {
        invalid(path, line, "the file is not UTF-8 (save it as UTF-8)".to_owned())
    })?;
    let toml = path.extension().is_some_and(|extension| extension.eq_ignore_ascii_case("toml"));
    if toml { parse_toml(path, &text) } else { parse_csv(path, &text) }
}

fn invalid(path: &Path, line: usize, message: String) -> OverridesError {
    OverridesError::Invalid { path: path.to_owned(), line, message }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileToml {
    #[serde(rename = "override", default)]
    overrides: Vec<toml::Spanned<OverrideToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OverrideToml {
    student: String,
    #[serde(default)]
    add: Option<f64>,
    #[serde(default)]
    score: Option<f64>,
    #[serde(default)]
    reason: Option<String>,
    #[serde(default)]
    by: Option<String>,
}

/// Parses the TOML form (`[[override]]` tables), as if read from `path`.
pub fn parse_toml(path: &Path, text: &str) -> Result<Vec<Override>, OverridesError> {
    let text = without_bom(text);
    let file: FileToml = toml::from_str(text).map_err(|error| {
        let line = error.span().map_or(1, |span| line_of(text, span.start));
        invalid(path, line, error.message().trim().to_owned())
    })?;
    let mut overrides = Vec::new();
    for entry in file.overrides {
        let line = line_of(text, entry.span().start);
        let entry = entry.into_inner();
        overrides.push(checked(
            path,
            line,
            entry.student,
            entry.add,
            entry.score,
            entry.reason,
            entry.by,
        )?);
    }
    unique(path, overrides)
}

/// Parses the CSV form (a header row, then one override a row), as if read from `path`.
pub fn parse_csv(path: &Path, text: &str) -> Result<Vec<Override>, OverridesError> {
    let mut reader = ::csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .trim(::csv::Trim::All)
        .from_reader(without_bom(text).as_bytes());
    let csv_error = |error: ::csv::Error| {
        let line = error.position().map_or(1, |position| position.line() as usize);
        invalid(path, line, error.to_string())
    };
    let header = reader.headers().map_err(csv_error)?.clone();
    let column = |name: &str| header.iter().position(|cell| cell.eq_ignore_ascii_case(name));
    for cell in &header {
        if !["student", "add", "score", "reason", "by"]
            .iter()
            .any(|name| cell.eq_ignore_ascii_case(name))
        {
            return Err(invalid(
                path,
                1,
                format!("unknown column `{cell}`: the columns are student, add, score, reason, by"),
            ));
        }
    }
    let (Some(student), Some(reason)) = (column("student"), column("reason")) else {
        return Err(invalid(
            path,
            1,
            "the header row must name the columns `student` and `reason` (and `add` or `score`)"
                .to_owned(),
        ));
    };
    let (add, score, by) = (column("add"), column("score"), column("by"));
    let mut overrides = Vec::new();
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(1, |position| position.line() as usize);
        let cell = |index: Option<usize>| {
            index.and_then(|index| record.get(index)).filter(|cell| !cell.is_empty())
        };
        let number = |name: &str, index: Option<usize>| -> Result<Option<f64>, OverridesError> {
            cell(index)
                .map(|text| {
                    text.parse::<f64>().map_err(|_| {
                        invalid(
                            path,
                            line,
                            format!("`{name}` must be a number of points, not `{text}`"),
                        )
                    })
                })
                .transpose()
        };
        overrides.push(checked(
            path,
            line,
            cell(Some(student)).unwrap_or_default().to_owned(),
            number("add", add)?,
            number("score", score)?,
            cell(Some(reason)).map(str::to_owned),
            cell(by).map(str::to_owned),
        )?);
    }
    unique(path, overrides)
}

/// One override as the file gives it, checked.
fn checked(
    path: &Path,
    line: usize,
    student: String,
    add: Option<f64>,
    score: Option<f64>,
    reason: Option<String>,
    by: Option<String>,
) -> Result<Override, OverridesError> {
    let student = student.trim().to_owned();
    if student.is_empty() {
        return Err(invalid(path, line, "`student` is empty: name the submission id".to_owned()));
    }
    let adjustment = match (add, score) {
        (Some(add), None) => Adjustment::Add(add),
        (None, Some(score)) => Adjustment::Set(score),
        (Some(_), Some(_)) => {
            return Err(invalid(
                path,
                line,
                format!("the override of `{student}` has both `add` and `score`: give one"),
            ));
        }
        (None, None) => {
            return Err(invalid(
                path,
                line,
                format!("the override of `{student}` has neither `add` nor `score`"),
            ));
        }
    };
    let (Adjustment::Add(value) | Adjustment::Set(value)) = adjustment;
    if !value.is_finite() {
        return Err(invalid(
            path,
            line,
            format!("the override of `{student}` is not a finite number"),
        ));
    }
    let reason = reason.map(|reason| reason.trim().to_owned()).unwrap_or_default();
    if reason.is_empty() {
        return Err(invalid(
            path,
            line,
            format!("the override of `{student}` has no `reason`: say why"),
        ));
    }
    let by = by.map(|by| by.trim().to_owned()).filter(|by| !by.is_empty());
    Ok(Override { student, adjustment, reason, by, line })
}

/// Two overrides of one student are an error at the second.
fn unique(path: &Path, overrides: Vec<Override>) -> Result<Vec<Override>, OverridesError> {
    for (index, later) in overrides.iter().enumerate() {
        if let Some(first) = overrides[..index].iter().find(|first| first.student == later.student)
        {
            return Err(invalid(
                path,
                later.line,
                format!("`{}` already has an override, at line {}", later.student, first.line),
            ));
        }
    }
    Ok(overrides)
}

/// Applies `overrides` to `batch`: each named submission's `score` becomes the override's and
/// its `override` says so, keeping the computed score. Returns the students named that are not
/// in the class, in the file's order.
pub fn apply(batch: &mut BatchResult, overrides: &[Override]) -> Vec<String> {
    let mut unknown = Vec::new();
    for entry in overrides {
        let Some(submission) =
            batch.submissions.iter_mut().find(|submission| submission.id == entry.student)
        else {
            unknown.push(entry.student.clone());
            continue;
        };
        let computed = submission.computed_score();
        let (wanted, add, set) = match entry.adjustment {
            Adjustment::Add(points) => (computed + points, Some(points), None),
            Adjustment::Set(score) => (score, None, Some(score)),
        };
        let score = wanted.clamp(0.0, submission.max_score.max(0.0));
        submission.score = score;
        submission.overridden = Some(OverrideResult {
            computed_score: computed,
            score,
            reason: entry.reason.clone(),
            by: entry.by.clone(),
            add,
            set,
        });
    }
    unknown
}
