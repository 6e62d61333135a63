//! Diagnosis: which mistake of the catalogue explains the student's images. Every variant of
//! the reference (the reference with one mistake switched on) is compared with the student's
//! images scene by scene; the variant that is closest, and much closer than the correct
//! reference, is named. If none is, diagnosis says so rather than guess.

use crate::phong::mistakes::Mistake;
use crate::render::{Bounds, Frame};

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
    let mut sum = 0u64;
    let mut n = 0usize;
    // Either covers a pixel only inside the union of their bounds.
    if let Some(region) = Bounds::union(a.bounds, b.bounds) {
        for row in region.rows(a.width) {
            let pixels = row.start * 4..row.end * 4;
            let covered = a.coverage[row.clone()].iter().zip(&b.coverage[row]);
            for ((pa, pb), (&in_a, &in_b)) in a.rgba8[pixels.clone()]
                .chunks_exact(4)
                .zip(b.rgba8[pixels].chunks_exact(4))
                .zip(covered)
            {
                // Without a branch, so that the loop vectorizes.
                let either = u32::from(in_a | in_b);
                n += either as usize;
                sum += u64::from(
                    either
                        * (u32::from(pa[0].abs_diff(pb[0]))
                            + u32::from(pa[1].abs_diff(pb[1]))
                            + u32::from(pa[2].abs_diff(pb[2]))),
                );
            }
        }
    }
    sum as f64 / (3 * n.max(1)) as f64
}

/// `student[i]`, `reference[i]` and each variant's `[i]` are the images of scene i.
pub fn diagnose(
    student: &[&Frame],
    reference: &[&Frame],
    variants: &[(&'static Mistake, Vec<&Frame>)],
) -> Diagnosis {
    let reference_distance: f64 = student.iter().zip(reference).map(|(s, r)| distance(s, r)).sum();
    // Only a variant under both limits can be named, so a variant's sum over the scenes stops as
    // soon as it passes them or the best so far: the same answer as summing every variant over
    // every scene, at a fraction of the comparisons.
    let limit = (MAX_RATIO_TO_REFERENCE * reference_distance)
        .min(MAX_MEAN_STEP * student.len().max(1) as f64);
    let mut best: Option<(&'static Mistake, f64)> = None;
    for (mistake, frames) in variants {
        let bound = best.map_or(limit, |(_, distance)| distance);
        let mut total = 0.0;
        for (s, v) in student.iter().zip(frames) {
            total += distance(s, v);
            if total > bound {
                break;
            }
        }
        if total <= bound && best.is_none_or(|(_, distance)| total < distance) {
            best = Some((mistake, total));
        }
    }
    match best {
        Some((mistake, _)) => Diagnosis::Mistake(mistake),
        None => Diagnosis::Unexplained,
    }
}
