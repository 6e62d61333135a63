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
/// The same model shaded per fragment (an equally correct answer to HW#22).
pub const PER_FRAGMENT_VERTEX_SHADER: &str = include_str!("../reference/hw22_per_fragment.vert");
pub const PER_FRAGMENT_FRAGMENT_SHADER: &str = include_str!("../reference/hw22_per_fragment.frag");

/// The reference shaders as a submission (`reference/` is its path in messages).
pub fn submission() -> Submission {
    from_shaders("reference/hw22", VERTEX_SHADER, FRAGMENT_SHADER)
}

/// The per-fragment form of the reference as a submission.
pub fn per_fragment_submission() -> Submission {
    from_shaders(
        "reference/hw22_per_fragment",
        PER_FRAGMENT_VERTEX_SHADER,
        PER_FRAGMENT_FRAGMENT_SHADER,
    )
}

/// A submission of one vertex and one fragment shader given as text (`NAME.vert`, `NAME.frag`).
pub fn from_shaders(name: &str, vertex: &str, fragment: &str) -> Submission {
    intake::from_files(
        Path::new(name),
        vec![
            SourceFile::from_text(format!("{name}.vert"), vertex),
            SourceFile::from_text(format!("{name}.frag"), fragment),
        ],
    )
}
