//! Reports: the only place that turns results into text, JSON or files for people and tools.
//!
//! Tests: `tests/report.rs` (every writer, and the HTML in headless Chromium) and `tests/cli.rs`.

pub mod changes;
pub mod ci;
pub mod csv;
pub mod curves;
pub mod debug;
pub mod extract;
pub mod feedback;
pub mod files;
pub mod gradescope;
pub mod html;
pub mod images;
pub mod insights;
pub mod json;
pub mod labels;
pub mod markdown;
pub mod summary;
pub mod words;
