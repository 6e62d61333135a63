//! What grading one submission decided, as data: the status, each check's
//! [`CheckOutcome`], the mistakes named, and the notes about how the student's program was run.
//! `report::words` turns a verdict into the result model of DESIGN.md's JSON, every sentence
//! included; nothing here is text a decision could read.
//!
//! Tests: `tests/grade.rs`.

use crate::checks::{CheckOutcome, round_points};
use crate::result::{DiagnosticResult, MistakeId, Status};

/// One submission's verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    pub status: Status,
    /// One outcome per rubric check, in the rubric's order.
    pub checks: Vec<CheckOutcome>,
    /// The mistakes named, at most one today.
    pub mistakes: Vec<MistakeId>,
    /// Intake's and the compiler's diagnostics, at the student's own lines.
    pub diagnostics: Vec<DiagnosticResult>,
    /// How the program was run, for the student to know (unset uniforms, unfed attributes).
    pub notes: Vec<Note>,
    /// Which shaders were graded, and why those.
    pub pair: String,
    /// The roles bound to names other than the lecture's, and why.
    pub bindings: Vec<crate::bind::Binding>,
    /// Why the instructor should look (a role nothing could be read as, a tie).
    pub review: Vec<crate::bind::Review>,
    /// What the probes of the student's pipeline established (the named mistake's evidence,
    /// the attenuation law), when they ran.
    pub probes: Option<crate::probe::Judgement>,
}

impl Verdict {
    /// The total of the checks' points, rounded as the JSON shows them.
    pub fn score(&self) -> f64 {
        round_points(self.checks.iter().map(|check| check.score).sum())
    }
}

/// How the student's program was run, where it differs from what the scenes give.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Note {
    /// An attribute neither a position nor a normal: it reads GL's default (0, 0, 0, 1).
    UnfedAttribute { name: String },
    /// A uniform no rubric scene sets: zero, or its GLSL initializer.
    UniformNeverSet { name: String },
    /// A uniform declared smaller than the scenes' values: it gets the first numbers.
    UniformTruncated { name: String, glsl_type: String, declared: usize, given: usize },
    /// Under `--backend auto`, the CPU backend could not run the program, so the GPU drew it.
    DrawnOnGpu { reason: String },
}
