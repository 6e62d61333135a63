//! A student's text file as shadegrade reads it, and positions inside it.
//!
//! Every file is decoded once, here, with encoding_rs, into UTF-8 text whose lines and
//! characters are the ones the student's editor shows (so a byte offset in the decoded text
//! gives the student's own line and column):
//! - a byte-order mark decides: UTF-8, UTF-16 LE or UTF-16 BE (Visual Studio saves either);
//! - without one, valid UTF-8 is kept as it is;
//! - otherwise the legacy 8-bit text of the course's students, EUC-KR (as CP949, its Windows
//!   superset) when the bytes are valid there, else Windows-1252, which decodes every byte.
//!
//! No input makes the tool panic; [`SourceFile::encoding`] says what was assumed, and intake
//! notes it when it is not UTF-8. GLSL itself is ASCII, so only comments and strings differ.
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
    /// The encoding the file was read in: `UTF-8`, `UTF-16LE`, `UTF-16BE`, `EUC-KR` (read as
    /// CP949) or `windows-1252`.
    pub encoding: &'static str,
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
    /// Decodes `bytes` read from `path`, as the module says.
    pub fn from_bytes(path: impl Into<PathBuf>, bytes: &[u8]) -> SourceFile {
        let (text, encoding) = decode(bytes);
        SourceFile::new(path, text, encoding)
    }

    /// Wraps text that is already decoded.
    pub fn from_text(path: impl Into<PathBuf>, text: impl Into<String>) -> SourceFile {
        SourceFile::new(path, text.into(), encoding_rs::UTF_8.name())
    }

    /// Reads and decodes a file from disk.
    pub fn read(path: &Path) -> std::io::Result<SourceFile> {
        Ok(SourceFile::from_bytes(path, &std::fs::read(path)?))
    }

    fn new(path: impl Into<PathBuf>, text: String, encoding: &'static str) -> SourceFile {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(index, _)| index + 1));
        SourceFile { path: path.into(), text, encoding, line_starts }
    }

    /// Whether the file was read in another encoding than UTF-8.
    pub fn is_legacy_encoding(&self) -> bool {
        self.encoding != encoding_rs::UTF_8.name()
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

    /// The byte range of a 1-based line's text (clamped to the last line), without its line
    /// ending and leading blanks: what a diagnostic about a whole statement underlines.
    pub fn line_range(&self, line: u32) -> std::ops::Range<usize> {
        let index = (line as usize).saturating_sub(1).min(self.line_starts.len() - 1);
        let text = self.line_text(line);
        let start = self.line_starts[index] + (text.len() - text.trim_start().len());
        start..self.line_starts[index] + text.len()
    }

    /// Number of lines (a final line without `\n` counts).
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }
}

/// The text of `bytes` and the name of the encoding it was read in.
fn decode(bytes: &[u8]) -> (String, &'static str) {
    use encoding_rs::{EUC_KR, UTF_8, WINDOWS_1252};
    if let Some((encoding, bom_length)) = encoding_rs::Encoding::for_bom(bytes) {
        // Malformed UTF-16 (an odd length, a lone surrogate) becomes U+FFFD, never a panic.
        let (text, _) = encoding.decode_without_bom_handling(&bytes[bom_length..]);
        return (text.into_owned(), encoding.name());
    }
    if let Ok(text) = std::str::from_utf8(bytes) {
        return (text.to_owned(), UTF_8.name());
    }
    if let Some(text) = EUC_KR.decode_without_bom_handling_and_without_replacement(bytes) {
        return (text.into_owned(), EUC_KR.name());
    }
    let (text, _) = WINDOWS_1252.decode_without_bom_handling(bytes);
    (text.into_owned(), WINDOWS_1252.name())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_characters_in_any_encoding() {
        // EUC-KR: B0 A1 is one Hangul syllable, so `x` is in column 2.
        let file = SourceFile::from_bytes("a.c", b"\xEF\xBB\xBFab\r\n\xB0\xA1x = 1;\n");
        // A UTF-8 byte-order mark decides: the two bytes are not UTF-8, so two U+FFFD.
        assert_eq!(
            (file.text.as_str(), file.encoding),
            ("ab\r\n\u{FFFD}\u{FFFD}x = 1;\n", "UTF-8")
        );
        let file = SourceFile::from_bytes("a.c", b"ab\r\n\xB0\xA1x = 1;\n");
        assert_eq!((file.text.as_str(), file.encoding), ("ab\r\n\u{AC00}x = 1;\n", "EUC-KR"));
        let x = file.text.find('x').unwrap();
        assert_eq!(file.line_column(x), LineColumn { line: 2, column: 2 });
        assert_eq!(file.line_text(1), "ab");
        assert_eq!(file.line_column(0), LineColumn { line: 1, column: 1 });
        assert_eq!((file.line_of(0), file.line_of(x), file.line_of(usize::MAX)), (1, 2, 3));
    }

    #[test]
    fn a_byte_order_mark_decides_and_legacy_text_falls_back_to_windows_1252() {
        let utf16 = |big: bool| {
            let mut bytes = if big { vec![0xFE, 0xFF] } else { vec![0xFF, 0xFE] };
            for unit in "// \u{D55C}\nvoid main() {}\n".encode_utf16() {
                bytes.extend(if big { unit.to_be_bytes() } else { unit.to_le_bytes() });
            }
            bytes
        };
        for (big, name) in [(false, "UTF-16LE"), (true, "UTF-16BE")] {
            let file = SourceFile::from_bytes("a.c", &utf16(big));
            assert_eq!(
                (file.text.as_str(), file.encoding),
                ("// \u{D55C}\nvoid main() {}\n", name)
            );
            assert!(file.is_legacy_encoding());
        }
        // 0x81 0x20 is not EUC-KR (0x81 leads a two-byte character whose second byte is
        // never a space): Windows-1252, where 0xE9 is é.
        let file = SourceFile::from_bytes("a.c", b"// caf\xE9 \x81 \nx;\n");
        assert_eq!(file.encoding, "windows-1252");
        assert_eq!(file.line_column(file.text.find('x').unwrap()).line, 2);
        assert!(file.text.starts_with("// caf\u{E9} "));
        // A truncated UTF-16 file ends in U+FFFD, never a panic.
        let mut odd = utf16(false);
        odd.pop();
        assert!(SourceFile::from_bytes("a.c", &odd).text.ends_with('\u{FFFD}'));
    }
}
