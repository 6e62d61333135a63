//! What an instructor's gradebook adds to a graded class, after grading and before the reports
//! are written: the roster that names the student behind each submission ([`roster`]), the
//! instructor's overrides of scores ([`overrides`]), and the changes since an earlier run
//! ([`changes`]). Each reads its own file and changes or compares `BatchResult`s only; none
//! grades, and the reports show what they record (a result's `student` and `override`, the
//! batch's `roster`, `ChangesResult`).
//!
//! Nothing of these is kept in the output folder's resume store: the store holds what grading
//! computed, and `grade` applies the roster and the overrides again on every run, `--resume`
//! included, from the files the instructor passes.
//!
//! Tests: `tests/gradebook.rs`.

pub mod anonymize;
pub mod changes;
pub mod overrides;
pub mod roster;

pub use changes::{CompareError, compare, load_old};

/// The 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&byte| byte == b'\n').count() + 1
}

/// `text` without a UTF-8 byte-order mark (Excel writes one in "CSV UTF-8").
fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// `bytes` as UTF-8 text, or the 1-based line of the first byte that is not.
fn utf8_text(bytes: Vec<u8>) -> Result<String, usize> {
    String::from_utf8(bytes).map_err(|error| {
        let valid = error.utf8_error().valid_up_to();
        error.as_bytes()[..valid].iter().filter(|&&byte| byte == b'\n').count() + 1
    })
}
