//! Grading: one submission in isolation (intake, compile, render every rubric scene, run the
//! checks, name the mistake), a batch of them in worker processes, and the result model.
//!
//! Tests: `tests/grade.rs`, and `tests/batch.rs` for the batch.

pub mod batch;
pub mod limits;
pub mod one;
pub mod result;

pub use batch::{BatchError, BatchOptions, GradeConfig, Progress, WorkerConfig};
pub use one::{FlipImages, GradeError, GradeOptions, Grader, PreparedScene, Quality, StageTimes};
pub use result::{
    BatchResult, CheckResult, DifferenceMetric, MistakeResult, SceneImages, Status,
    SubmissionResult,
};
