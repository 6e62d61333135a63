//! The JSON document of DESIGN.md that `check --json` and `grade --json` print and
//! `results.json` holds: a [`BatchResult`] serialized as it is, pretty-printed.
//!
//! Tests: `tests/report.rs`.

use std::path::PathBuf;

use crate::grade::BatchResult;

/// The document, pretty-printed, ending in a newline. A submission path that is not UTF-8
/// (a file name in another encoding) is written lossily rather than failing the batch.
pub fn to_json(batch: &BatchResult) -> String {
    let mut text = serde_json::to_string_pretty(batch).unwrap_or_else(|_| {
        let mut lossy = batch.clone();
        for submission in &mut lossy.submissions {
            submission.path = PathBuf::from(submission.path.to_string_lossy().into_owned());
        }
        // Only paths can fail to serialize (NaN becomes `null`), and now they are UTF-8.
        serde_json::to_string_pretty(&lossy).expect("a BatchResult with UTF-8 paths serializes")
    });
    text.push('\n');
    text
}

/// Reads a document written by [`to_json`] (the viewer and tests read `results.json` back).
pub fn from_json(text: &str) -> Result<BatchResult, serde_json::Error> {
    serde_json::from_str(text)
}
