//! The reference program: the lecture's own HW#22 shaders (`reference/hw22.vert`,
//! `reference/hw22.frag`), built into the binary and run through the same intake, rewrite and
//! renderer as a student's, so that any difference between the two is the student's.
//!
//! Tests: `tests/render.rs` and `tests/fidelity.rs` render it.

use std::path::Path;

use crate::intake::{self, Submission};
use crate::source::SourceFile;

pub const VERTEX_SHADER: &str = include_str!("../reference/hw22.vert");
pub const FRAGMENT_SHADER: &str = include_str!("../reference/hw22.frag");

/// The reference shaders as a submission (`reference/` is its path in messages).
pub fn submission() -> Submission {
    intake::from_files(
        Path::new("reference"),
        vec![
            SourceFile::from_text("reference/hw22.vert", VERTEX_SHADER),
            SourceFile::from_text("reference/hw22.frag", FRAGMENT_SHADER),
        ],
    )
}
