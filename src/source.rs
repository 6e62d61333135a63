//! A student's text file as shadegrade reads it, and positions inside it.
//!
//! Every file is decoded once, here: a UTF-8 byte-order mark is dropped, valid UTF-8 is kept
//! as it is, and any other byte sequence (EUC-KR, Windows code pages) is decoded lossily, so that
//! no input ever makes the tool panic. GLSL itself is ASCII, so only comments are affected.
//! Line endings are kept as they are (CRLF stays CRLF); positions count `\n` as the line break.
//! Tests: `tests/intake.rs`.

use std::path::{Path, PathBuf};

/// One decoded text file of a submission.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceFile {
    /// The path as the user gave it, or as found inside a submission folder.
    pub path: PathBuf,
    /// The decoded text. Byte offsets elsewhere in shadegrade index into this string.
    pub text: String,
    /// True when the file was not valid UTF-8 and was decoded lossily.
    pub lossy: bool,
    /// Byte offset of the start of each line.
    line_starts: Vec<usize>,
}

/// A 1-based line and column in a [`SourceFile`]. Columns count characters, as editors do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub struct LineColumn {
    pub line: u32,
    pub column: u32,
}

impl SourceFile {
    /// Decodes `bytes` read from `path`.
    pub fn from_bytes(path: impl Into<PathBuf>, bytes: &[u8]) -> SourceFile {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let (text, lossy) = match std::str::from_utf8(bytes) {
            Ok(text) => (text.to_owned(), false),
            Err(_) => (String::from_utf8_lossy(bytes).into_owned(), true),
        };
        SourceFile::new(path, text, lossy)
    }

    /// Wraps text that is already decoded.
    pub fn from_text(path: impl Into<PathBuf>, text: impl Into<String>) -> SourceFile {
        SourceFile::new(path, text.into(), false)
    }

    /// Reads and decodes a file from disk.
    pub fn read(path: &Path) -> std::io::Result<SourceFile> {
        Ok(SourceFile::from_bytes(path, &std::fs::read(path)?))
    }

    fn new(path: impl Into<PathBuf>, text: String, lossy: bool) -> SourceFile {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(index, _)| index + 1));
        SourceFile { path: path.into(), text, lossy, line_starts }
    }

    /// The line and column of a byte offset (clamped to the end of the text).
    pub fn line_column(&self, offset: usize) -> LineColumn {
        let offset = offset.min(self.text.len());
        let line_index = self.line_starts.partition_point(|&start| start <= offset) - 1;
        let line_start = self.line_starts[line_index];
        let mut column_end = offset;
        while !self.text.is_char_boundary(column_end) {
            column_end -= 1;
        }
        let column = self.text[line_start..column_end].chars().count() + 1;
        LineColumn { line: line_index as u32 + 1, column: column as u32 }
    }

    /// The 1-based line of a byte offset (clamped to the end of the text), without counting
    /// the column: a lookup, however long the line.
    pub fn line_of(&self, offset: usize) -> u32 {
        let offset = offset.min(self.text.len());
        self.line_starts.partition_point(|&start| start <= offset) as u32
    }

    /// The text of a 1-based line, without its line ending.
    pub fn line_text(&self, line: u32) -> &str {
        let index = (line as usize).saturating_sub(1).min(self.line_starts.len() - 1);
        let start = self.line_starts[index];
        let end = self.line_starts.get(index + 1).copied().unwrap_or(self.text.len());
        self.text[start..end].trim_end_matches(['\n', '\r'])
    }

    /// Number of lines (a final line without `\n` counts).
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_characters_and_survive_bad_bytes() {
        let file = SourceFile::from_bytes(
            "a.c",
            b"\xEF\xBB\xBFab\r\n\xB0\xA1x = 1;\n", /* two invalid bytes decode to two U+FFFD */
        );
        assert_eq!(file.text.as_bytes()[0], b'a');
        assert!(file.lossy);
        let x = file.text.find('x').unwrap();
        assert_eq!(file.line_column(x), LineColumn { line: 2, column: 3 });
        assert_eq!(file.line_text(1), "ab");
        assert_eq!(file.line_column(0), LineColumn { line: 1, column: 1 });
        assert_eq!((file.line_of(0), file.line_of(x), file.line_of(usize::MAX)), (1, 2, 3));
    }
}
