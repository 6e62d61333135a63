//! One submission graded in this process, into the result model: [`Grader::grade`], then the
//! reports' images (when there is an output folder) and words. `check`, every worker and the
//! viewer grade through this one function, so they cannot drift apart.
//!
//! Tests: `tests/grade.rs` and `tests/cli.rs`.

use std::path::Path;
use std::time::Instant;

use crate::grade::{Graded, Grader};
use crate::report::images::ImageWriter;
use crate::report::words;
use crate::result::SubmissionResult;

/// Grades `path` as submission `id`, writing its images into `out` when given. Returns the
/// result and what grading made (the program, the frames, the time of each stage, images
/// included).
pub fn grade_one(
    grader: &mut Grader,
    images: &mut ImageWriter,
    id: &str,
    path: &Path,
    out: Option<&Path>,
) -> (SubmissionResult, Graded) {
    let started = Instant::now();
    let mut graded = grader.grade(path);
    let image_clock = Instant::now();
    let (written, notes) = match out {
        Some(out) => images.write(out, grader, &graded),
        None => (Vec::new(), Vec::new()),
    };
    graded.times.images = image_clock.elapsed().as_secs_f64();
    let seconds = started.elapsed().as_secs_f64();
    let result = words::submission_result(
        id,
        path,
        &graded.verdict,
        &grader.options().rubric,
        written,
        notes,
        seconds,
    );
    (result, graded)
}
