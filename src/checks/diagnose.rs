//! Diagnosis: which mistake of the catalogue explains the student's images. Every variant of
//! the reference (the reference with one mistake switched on) is compared with the student's
//! images scene by scene; the variant that is closest, and much closer than the correct
//! reference, is named. If none is, diagnosis says so rather than guess.

use crate::phong::mistakes::Mistake;
use crate::render::Frame;

/// A variant must be this much closer than the reference (ratio of total mean differences)...
const MAX_RATIO_TO_REFERENCE: f64 = 0.5;
/// ...and match the student this well per scene on average, in 8-bit steps.
const MAX_MEAN_STEP: f64 = 6.0;

/// What diagnosis concluded.
#[derive(Debug, Clone, PartialEq)]
pub enum Diagnosis {
    /// A catalogue mistake explains the images.
    Mistake(&'static Mistake),
    /// The images differ from the reference but no single catalogue mistake explains them.
    Unexplained,
}

/// The mean difference between two frames over the pixels either covers: uncovered pixels count
/// with the background, so a misplaced model is far from a well-placed one.
fn distance(a: &Frame, b: &Frame) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for index in 0..a.coverage.len() {
        if !(a.coverage[index] || b.coverage[index]) {
            continue;
        }
        n += 1;
        for channel in 0..3 {
            sum += f64::from(a.rgba8[index * 4 + channel].abs_diff(b.rgba8[index * 4 + channel]));
        }
    }
    sum / (3 * n.max(1)) as f64
}

/// `student[i]`, `reference[i]` and each variant's `[i]` are the images of scene i.
pub fn diagnose(
    student: &[&Frame],
    reference: &[&Frame],
    variants: &[(&'static Mistake, Vec<&Frame>)],
) -> Diagnosis {
    let total = |frames: &[&Frame]| -> f64 {
        student.iter().zip(frames).map(|(s, r)| distance(s, r)).sum()
    };
    let reference_distance = total(reference);
    let best = variants
        .iter()
        .map(|(mistake, frames)| (*mistake, total(frames)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    match best {
        Some((mistake, distance))
            if distance <= MAX_RATIO_TO_REFERENCE * reference_distance
                && distance / student.len().max(1) as f64 <= MAX_MEAN_STEP =>
        {
            Diagnosis::Mistake(mistake)
        }
        _ => Diagnosis::Unexplained,
    }
}
