//! Reports: the only place that turns results into text, JSON or files for people and tools.
//!
//! Tests: `tests/cli.rs` runs the binary and checks what it prints.

pub mod extract;
