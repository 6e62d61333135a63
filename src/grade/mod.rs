//! Grading one submission: intake, compile, render every rubric scene, run the checks, name
//! the mistake, into a typed [`Verdict`]. A [`Grader`] is made once per process; its steps
//! ([`Grader::compile`], [`Grader::render_scenes`], [`Grader::render_scene`],
//! [`Grader::judge`]) are what the viewer and the bench use, and [`Grader::grade`] does them
//! in order. Sentences and files are `report`'s; many submissions in worker processes are
//! `batch`'s.
//!
//! Tests: `tests/grade.rs`.

pub mod debug;
mod grader;
mod options;
pub mod scenes;
mod verdict;

pub use grader::{Compiled, GradeError, Graded, Grader, Judged, Rejected, StageTimes};
pub use options::{FlipImages, GradeOptions, Quality};
pub use scenes::{PrepareError, PreparedScene};
pub use verdict::{Note, Verdict};

pub use crate::result::{
    BatchResult, CheckId, CheckResult, DifferenceMetric, MistakeId, MistakeResult, OverrideResult,
    Provenance, RosterResult, SceneImages, Status, StudentResult, SubmissionResult,
};
