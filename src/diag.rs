//! Diagnostics: an error or warning at a place in a student's own file.
//!
//! Everything that reaches a user about their code is a [`Diagnostic`]: intake notes, naga's
//! parse and validation errors (already mapped back through the source maps), link errors and
//! portability warnings. [`render`] shows them the way rustc and naga do, with the student's
//! own source line, through codespan-reporting. Tests: `tests/diagnostics.rs` (snapshots).

use std::path::PathBuf;

use crate::source::SourceFile;

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
    Note,
}

/// One message about a place in a student's file.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Diagnostic {
    pub severity: Severity,
    /// The student's file (the `.c` file for an embedded shader, not extracted text).
    /// `None` for a message about the submission as a whole.
    pub file: Option<PathBuf>,
    /// 1-based line; 0 when the message has no position.
    pub line: u32,
    /// 1-based column in characters; 0 when the message has no position.
    pub column: u32,
    pub message: String,
    /// Byte range in the file's decoded text, for underlining; not part of the JSON contract.
    #[serde(skip)]
    pub range: Option<std::ops::Range<usize>>,
}

impl Diagnostic {
    /// A message about a byte range of `file`.
    pub fn at(
        severity: Severity,
        file: &SourceFile,
        range: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Diagnostic {
        // A place past the end (naga's error in code the rewrite appended after the student's
        // last byte) or inside a character is moved to the nearest place in the file, so that
        // every range names whole characters of the file's text.
        let text = &file.text;
        let mut start = range.start.min(text.len());
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = range.end.clamp(start, text.len());
        while !text.is_char_boundary(end) {
            end += 1;
        }
        let range = start..end;
        let position = file.line_column(range.start);
        Diagnostic {
            severity,
            file: Some(file.path.clone()),
            line: position.line,
            column: position.column,
            message: message.into(),
            range: Some(range),
        }
    }

    /// A message with no position in any file.
    pub fn general(severity: Severity, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity,
            file: None,
            line: 0,
            column: 0,
            message: message.into(),
            range: None,
        }
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// The longest source line a rendered diagnostic shows, in bytes: a whole shader written as
/// one C string on one line fits; a longer line is named by its position instead, so that
/// rendering many diagnostics on a line of megabytes does not repeat it each time.
pub const MAX_SHOWN_LINE_BYTES: usize = 8192;

/// Whether every line codespan shows for `range` is at most [`MAX_SHOWN_LINE_BYTES`] long:
/// the first lines and the last line of the range (codespan elides the middle of a long range).
fn shown_lines_are_short(file: &SourceFile, range: &std::ops::Range<usize>) -> bool {
    let (first, last) = (file.line_of(range.start), file.line_of(range.end));
    let short = |line: u32| file.line_text(line).len() <= MAX_SHOWN_LINE_BYTES;
    (first..=last.min(first + 4)).all(short) && short(last)
}

/// Renders diagnostics as rustc does, with the source lines from `files`.
/// `color` chooses ANSI colors (for a terminal that wants them).
pub fn render(diagnostics: &[Diagnostic], files: &[SourceFile], color: bool) -> String {
    use codespan_reporting::diagnostic::{Diagnostic as Report, Label, Severity as Level};
    use codespan_reporting::files::SimpleFiles;
    use codespan_reporting::term::{self, termcolor};

    let mut database = SimpleFiles::new();
    let ids: Vec<usize> = files
        .iter()
        .map(|file| database.add(file.path.display().to_string(), file.text.as_str()))
        .collect();
    let config = term::Config::default();
    let mut out = if color { termcolor::Buffer::ansi() } else { termcolor::Buffer::no_color() };
    for diagnostic in diagnostics {
        let level = match diagnostic.severity {
            Severity::Error => Level::Error,
            Severity::Warning => Level::Warning,
            Severity::Note => Level::Note,
        };
        let mut report = Report::new(level).with_message(&diagnostic.message);
        let file_index = diagnostic
            .file
            .as_ref()
            .and_then(|path| files.iter().position(|file| &file.path == path));
        let range = match (file_index, &diagnostic.range) {
            (Some(index), Some(range)) => {
                let text_len = files[index].text.len();
                let range = range.start.min(text_len)
                    ..range.end.min(text_len).max(range.start.min(text_len));
                Some((index, range))
            }
            _ => None,
        };
        match range {
            Some((index, range)) if shown_lines_are_short(&files[index], &range) => {
                report = report.with_labels(vec![Label::primary(ids[index], range)]);
            }
            _ => {
                if let Some(path) = &diagnostic.file {
                    let place = if diagnostic.line > 0 {
                        format!("{}:{}:{}", path.display(), diagnostic.line, diagnostic.column)
                    } else {
                        path.display().to_string()
                    };
                    let why = if range.is_some() { " (a line too long to show)" } else { "" };
                    report = report.with_notes(vec![format!("in {place}{why}")]);
                }
            }
        }
        // Writing into an in-memory buffer only fails on a bad label range, which is clamped above.
        let _ = term::emit_to_write_style(&mut out, &config, &database, &report);
    }
    String::from_utf8_lossy(out.as_slice()).into_owned()
}
