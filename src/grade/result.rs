//! The result model of grading: what `check --json`, `grade --json`, `results.json`, the CSV,
//! the HTML report and the Gradescope file are all made from. Field names are the JSON
//! contract of DESIGN.md; reports only serialize these types, they never compute.
//!
//! Tests: `tests/grade.rs` and `tests/report.rs`.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::diag::Severity;

/// What happened to one submission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Shaders were found, compiled and rendered; the checks decided the score.
    Graded,
    /// Shaders were found but do not compile or link.
    CompileError,
    /// No vertex and fragment shader pair was found.
    NoShaders,
    /// Grading took longer than the time limit (an endless loop in a shader).
    Timeout,
    /// The grading worker died (a driver crash).
    Crashed,
    /// The submission cannot be read (not a file or folder, unreadable).
    InvalidInput,
}

/// One check's verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// A stable id: `compile`, `visibility`, `ambient`, `diffuse`, `attenuation`, `naturalness`.
    pub id: String,
    pub score: f64,
    pub max_score: f64,
    pub passed: bool,
    /// One or two sentences a student understands.
    pub message: String,
}

/// A mistake from the catalogue that explains the student's images.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MistakeResult {
    /// A stable id such as `attenuation_on_ambient`.
    pub id: String,
    /// What the mistake is and where in the lecture the right formula is.
    pub message: String,
}

/// A diagnostic as JSON shows it (DESIGN.md: severity, file, line, column, message).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticResult {
    pub severity: Severity,
    pub file: String,
    pub line: u32,
    pub column: u32,
    pub message: String,
    /// The diagnostic rendered with the student's source line, as a terminal shows it.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub rendered: String,
}

/// The images of one scene, relative to the submission's output folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneImages {
    pub scene: String,
    pub student: String,
    pub reference: String,
    pub difference: String,
    /// What the difference image and its mean measure.
    pub difference_metric: DifferenceMetric,
    /// Mean of the difference map over the whole image, from 0 (identical) to 1.
    pub difference_mean: f64,
}

/// How a scene's difference image was made (the preset decides, see `Quality`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DifferenceMetric {
    /// NVIDIA's FLIP, a perceptual difference (magma colours: black none, yellow most).
    Flip,
    /// The largest RGB channel difference per pixel, as grey (white is 255 steps).
    Absolute,
}

/// Everything about one graded submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubmissionResult {
    /// The entry's name in the class folder (a student id), or the file name.
    pub id: String,
    pub path: PathBuf,
    pub status: Status,
    pub score: f64,
    pub max_score: f64,
    pub checks: Vec<CheckResult>,
    pub mistakes: Vec<MistakeResult>,
    pub diagnostics: Vec<DiagnosticResult>,
    /// The rendered scenes, when images were written.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub images: Vec<SceneImages>,
    /// Which shaders were graded, and why those.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub pair: String,
    /// Wall time spent on this submission, in seconds (the only field that varies between
    /// two runs of the same submission).
    #[serde(default)]
    pub seconds: f64,
}

/// The document `check --json` and `grade --json` print, and `results.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchResult {
    pub tool: String,
    pub version: String,
    pub rubric: String,
    pub max_score: f64,
    /// The adapter or backend that rendered.
    pub renderer: String,
    pub submissions: Vec<SubmissionResult>,
}

impl BatchResult {
    /// Exit code of DESIGN.md: 0 when every graded submission got full marks, 1 when some lost
    /// points (or could not be graded).
    pub fn exit_code(&self) -> u8 {
        let all_full = self.submissions.iter().all(|submission| {
            submission.status == Status::Graded && submission.score >= submission.max_score - 1e-9
        });
        if all_full { 0 } else { 1 }
    }
}
