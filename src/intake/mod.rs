//! Intake: from a student's submission (a file or a folder) to the GLSL shaders it contains,
//! each with its stage and a source map back to the student's own file, and the light and
//! material values the student's program hands to `glUniform*`.
//!
//! The modules follow the data:
//! - `files`: which files are read (a folder sorted and recursive; for a single file, the
//!   files it `#include`s or opens that lie next to it);
//! - `lexer`, `conditionals`, `code`: a small C lexer (line splicing, comments, every string
//!   literal form, raw strings, preprocessor lines), `#if` evaluation, statement helpers;
//! - `embedded`: GLSL in C literals (adjacent, escaped, continued, raw, `STRINGIFY`) and the
//!   file names the program mentions; `shader_file`: GLSL files and `#shader vertex` sections;
//! - `stage`: the stage from a name or from the text; `assemble`: all of it into a
//!   [`Submission`]; `values`: the student's uniform values; `pair`: [`pick_pair`].
//!
//! ```no_run
//! let submission = shadegrade::intake::load("submissions/alice.c".as_ref()).unwrap();
//! for shader in &submission.shaders {
//!     let file = submission.file_of(shader);
//!     let start = file.line_column(shader.map[0] as usize);
//!     println!("{} {} at {}:{} ({})", shader.stage, shader.name, file.path.display(), start.line, shader.stage_reason);
//! }
//! let pair = shadegrade::intake::pick_pair(&submission, None, None).unwrap();
//! println!("{}", pair.reason);
//! ```
//!
//! Tests: `tests/intake.rs` with inputs under `tests/data/intake/`, and unit tests in
//! `lexer`, `conditionals`, `stage` and `shader_file`.

mod assemble;
mod class;
mod code;
mod conditionals;
mod embedded;
mod feeds;
pub mod files;
mod lexer;
mod pair;
mod shader_file;
mod stage;
mod values;

pub use class::{ClassEntry, ClassError, Refusal, class_entries};
pub use pair::{PairChoice, PickError, pick_pair};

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

impl Stage {
    /// `vertex` or `fragment`, as messages and JSON say it.
    pub fn as_str(self) -> &'static str {
        match self {
            Stage::Vertex => "vertex",
            Stage::Fragment => "fragment",
        }
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str(self.as_str())
    }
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
    /// The C array or variable the numbers came from (`light_pos`), when the call names one:
    /// what it says is evidence of the uniform's role.
    #[serde(skip)]
    pub variable: Option<String>,
    /// The C variable holding the uniform's location (`loc_light_pos`), when there is one.
    #[serde(skip)]
    pub location: Option<String>,
}

/// A `glVertexAttribPointer` call of the student's program: which attribute it feeds (by name,
/// through `glGetAttribLocation`, or by number) and from which buffer, as the last
/// `glBindBuffer(GL_ARRAY_BUFFER, ...)` before it named it, with the array its
/// `glBufferData` uploaded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AttributeFeed {
    pub attribute: FedAttribute,
    /// The buffer variable (`vbo_normals`), and the C array uploaded into it (`normals`).
    pub buffer: String,
    pub data: Option<String>,
    /// Index into [`Submission::files`] and the 1-based line of the call.
    pub file: usize,
    pub line: u32,
}

/// Something in the student's C program that makes the picture on the student's own machine
/// differ from what is graded: each is also a warning at its line, and a review reason.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HostProblem {
    /// `glGetUniformLocation`/`glGetAttribLocation` of a name no shader declares (a typo).
    UndeclaredName { name: String, uniform: bool },
    /// The program draws but never calls `glEnable(GL_DEPTH_TEST)`.
    DepthTestNeverEnabled,
    /// The program's own `light_position` has w = 0.
    OwnLightAtInfinity,
    /// The program's own `light_att` is (0, 0, 0).
    OwnAttenuationZero,
}

/// How a `glVertexAttribPointer` call names its attribute.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FedAttribute {
    Name(String),
    Location(u32),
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
    /// Every place the program names one of `shaders`, in file order: what [`pick_pair`] reads
    /// to prefer the pair the program really uses.
    pub references: Vec<ShaderReference>,
    /// The program's `glVertexAttribPointer` calls, in file order.
    pub attribute_feeds: Vec<AttributeFeed>,
    /// What makes the student's own picture differ from the graded one.
    pub host_problems: Vec<HostProblem>,
}

/// A place where the student's program names one of its shaders: a shader file's name in a
/// literal (`fopen("phong.vert", "r")`, `InitShader("vshader53.glsl", ...)`, a `LoadShaders`
/// table), or an embedded shader's variable (`glShaderSource(vs, 1, &vsSource, NULL)`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShaderReference {
    /// Index into [`Submission::shaders`].
    pub shader: usize,
    /// Index into [`Submission::files`] of the file that names it, and the byte range there.
    pub file: usize,
    pub range: std::ops::Range<usize>,
    /// False in code that `#if` / `#ifdef` switches off.
    pub active: bool,
    /// The function it is passed to (`fopen`, `LoadShaders`, `glShaderSource`), or `#define`
    /// / `#include` for a preprocessor line.
    pub function: Option<String>,
    /// The calls and initializer lists around it, outermost first. Two shaders named inside
    /// the same one (and no other shader) are linked into one program.
    pub brackets: Vec<Bracket>,
}

/// One call's parentheses or one initializer list around a [`ShaderReference`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Bracket {
    /// Unique within a submission.
    pub id: u32,
    /// The function called, for parentheses; `None` for an initializer list.
    pub callee: Option<String>,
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

/// Reads a submission: a single file (with the files it `#include`s or opens that lie next to
/// it), or a folder searched recursively. Only a path that cannot be read at all is an error;
/// a submission without shaders has an empty `shaders` and a diagnostic saying why.
pub fn load(path: &Path) -> Result<Submission, IntakeError> {
    assemble::load(path)
}

/// A submission of files already in memory, such as the reference shaders built into the
/// binary: found and staged exactly as if they were a folder on disk.
pub fn from_files(path: &Path, files: Vec<SourceFile>) -> Submission {
    assemble::from_files(path, files)
}
