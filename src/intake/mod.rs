//! Intake: from a student's submission (a file or a folder) to the GLSL shaders it contains,
//! each with its stage and a source map back to the student's own file, and the light and
//! material values the student's program hands to `glUniform*`.
//!
//! Tests: `tests/intake.rs` with inputs under `tests/data/intake/`.

use std::path::{Path, PathBuf};

use crate::diag::Diagnostic;
use crate::source::SourceFile;

/// The pipeline stage of a shader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    Vertex,
    Fragment,
}

/// One GLSL shader found in a submission, exactly as the student's program would hand it to
/// `glShaderSource`.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaderSource {
    pub stage: Stage,
    /// How the program names it: the C variable (`vsSource`), or the shader file's name
    /// (`phong.vert`), with a `#section` suffix for one stage of a combined file. This is what
    /// `--vs NAME` and `--fs NAME` match.
    pub name: String,
    /// The GLSL text after C escapes, concatenation and continuation are resolved.
    pub text: String,
    /// Index into [`Submission::files`] of the file the text came from.
    pub file: usize,
    /// For every byte of `text`, the byte offset in that file's decoded text it came from
    /// (`map.len() == text.len()`). An escape such as `\n` maps to its backslash.
    pub map: Vec<u32>,
    /// Why this stage was chosen, for `extract` ("variable name vsSource", "contains gl_Position").
    pub stage_reason: String,
}

/// A uniform value the student's own program sets, e.g. `GLfloat light_pos[4] = {2, 2, -2, 1};`
/// handed to `glUniform4fv(glGetUniformLocation(prog, "light_position"), 1, light_pos)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StudentValue {
    /// The GLSL uniform name.
    pub name: String,
    pub values: Vec<f64>,
    /// Index into [`Submission::files`] and the 1-based line of the `glUniform*` call.
    #[serde(skip)]
    pub file: usize,
    pub line: u32,
}

/// Everything intake found in one submission.
#[derive(Debug, Clone, Default)]
pub struct Submission {
    /// The path the user gave.
    pub path: PathBuf,
    /// Every text file that was read, decoded. Shaders and diagnostics refer into this list.
    pub files: Vec<SourceFile>,
    /// Every shader found, in a stable order (file order, then position in the file).
    pub shaders: Vec<ShaderSource>,
    /// The student's own uniform values, in the order the program sets them. A name set twice
    /// keeps the last value.
    pub values: Vec<StudentValue>,
    /// Notes and warnings from intake (a file that could not be read, an `fopen` of a file
    /// that is not in the submission, ...).
    pub diagnostics: Vec<Diagnostic>,
}

impl Submission {
    /// The file a shader came from.
    pub fn file_of(&self, shader: &ShaderSource) -> &SourceFile {
        &self.files[shader.file]
    }
}

/// Why a submission could not be read at all. A submission that can be read but contains no
/// shader is not an error: it is a [`Submission`] with no shaders.
#[derive(Debug, thiserror::Error)]
pub enum IntakeError {
    /// The path does not exist or cannot be read.
    #[error("cannot read {path}: {source}")]
    Unreadable { path: PathBuf, source: std::io::Error },
}

/// Reads a submission: a single file, or a folder searched recursively.
pub fn load(path: &Path) -> Result<Submission, IntakeError> {
    let _ = path;
    todo!("intake::load is being written")
}
