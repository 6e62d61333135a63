//! shadegrade grades computer-graphics shader homework such as HW#22 of KNU's LEC23 (per-vertex
//! Phong ambient and diffuse reflection with distance attenuation, on a teapot, in GLSL
//! embedded in a C program).
//!
//! The data flows through the modules in this order (ARCHITECTURE.md; each uses only those
//! before it):
//! - [`parallel`] spreads independent pieces of work over threads, results in order;
//! - [`source`] and [`diag`]: a student's text decoded once, and diagnostics at its file, line
//!   and column; [`result`]: the result model of DESIGN.md's JSON, with typed check and
//!   mistake ids;
//! - [`intake`] finds the GLSL in a submission (C/C++ string literals, shader files), reading
//!   only what lies inside it, and the student's own light and material values: a
//!   [`Submission`] of [`ShaderSource`]s, each with a source map back to the student's file;
//! - [`glsl`] rewrites legacy GLSL for naga without moving a line, compiles and validates it,
//!   reflects uniforms (std140 offsets), attributes and varyings, and links the two stages
//!   into a [`Program`];
//! - [`exec`] runs a compiled stage's naga IR on the CPU: an interpreter translated once per
//!   entry point, in f32 as the GPU computes or in f64, with an operation budget and a trace of
//!   every evaluated expression; [`reference`](mod@reference) is the lecture's own program;
//! - [`model`] reads the course's `teapot.obj` format and Wavefront OBJ and builds the
//!   project's own teapot; [`phong`] is the HW#22 model in f64 with a rasterizer of its own and
//!   the catalogue of mistakes; [`scene`] reads scene files and rubrics;
//! - [`render`] draws a [`Program`] under the GL contract (8-bit image, coverage, non-finite
//!   flags, an optional float image) with the backend it hides;
//! - [`bind`] reads what a student's uniforms and attributes mean (the rubric's roles, by
//!   name, by the C program, by the words of a name) and sets a scene's values into them;
//! - [`compare`] measures two images (FLIP, per-channel statistics, edge masks);
//! - [`checks`] judge a student's images against the reference's, one file per rubric check,
//!   into typed outcomes, and name the catalogue mistake that explains them;
//! - [`grade`] grades one submission in a process-wide `Grader` into a typed `Verdict`;
//! - [`report`] says verdicts in words and writes text, JSON, CSV, HTML, images and Gradescope
//!   files;
//! - [`batch`] grades one submission into its result ([`batch::grade_one`]) and a class in
//!   worker processes;
//! - [`gradebook`] adds what an instructor's gradebook needs to a graded class: the roster,
//!   overrides of scores, and the changes since an earlier run;
//! - [`viewer`] (`shadegrade view`) and [`bench`](mod@bench) (`shadegrade bench`) sit on top.
//!
//! ```no_run
//! let submission = shadegrade::intake::load("submissions/alice.c".as_ref()).unwrap();
//! let pair = shadegrade::intake::pick_pair(&submission, None, None).unwrap();
//! let program = shadegrade::glsl::compile_program(&submission, pair.vertex, pair.fragment);
//! print!("{}", shadegrade::diag::render(&program.diagnostics, &submission.files, false));
//! ```

pub mod batch;
pub mod bench;
pub mod bind;
pub mod checks;
pub mod compare;
pub mod diag;
pub mod exec;
pub mod glsl;
pub mod grade;
pub mod gradebook;
pub mod intake;
pub mod model;
pub mod package;
pub mod parallel;
pub mod phong;
pub mod pool;
pub mod probe;
pub mod reference;
pub mod render;
pub mod report;
pub mod result;
pub mod scene;
pub mod source;
#[cfg(feature = "viewer")]
pub mod viewer;

pub use diag::Diagnostic;
pub use glsl::Program;
pub use intake::{ShaderSource, Submission};
