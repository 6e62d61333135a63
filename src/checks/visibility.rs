//! `visibility`: the whole model is in the window, where the reference puts it. Looks at
//! coverage only, never colour: the silhouette against the reference's, and the window border
//! for clipping.

use super::{CheckOutcome, Evidence, Finding};
use crate::render::{Bounds, Frame};
use crate::scene::rubric::Check;

/// The least overlap (intersection over union of the silhouettes) that counts as "where the
/// reference puts it". Measured: the reference in both forms and every correct variant 1.000;
/// transform_order 0.0 to 0.3 in the rubric's visibility scenes.
pub const MIN_OVERLAP: f64 = 0.97;

fn touches_border(frame: &Frame) -> bool {
    let (width, height) = (frame.width as usize, frame.height as usize);
    (0..width).any(|x| frame.coverage[x] || frame.coverage[(height - 1) * width + x])
        || (0..height).any(|y| frame.coverage[y * width] || frame.coverage[y * width + width - 1])
}

/// Intersection over union of two frames' silhouettes (0 when neither draws anything).
pub fn overlap(a: &Frame, b: &Frame) -> f64 {
    let Some(region) = Bounds::union(a.bounds, b.bounds) else { return 0.0 };
    let (mut both, mut either) = (0usize, 0usize);
    for row in region.rows(a.width) {
        for (&in_a, &in_b) in a.coverage[row.clone()].iter().zip(&b.coverage[row]) {
            both += usize::from(in_a && in_b);
            either += usize::from(in_a || in_b);
        }
    }
    both as f64 / either.max(1) as f64
}

pub fn check(check: &Check, evidence: &Evidence) -> CheckOutcome {
    let parts = evidence
        .scenes_of(check)
        .into_iter()
        .map(|scene| {
            let (student, reference) = (scene.student, scene.reference);
            let overlap = overlap(student, reference);
            let name = scene.scene.name.clone();
            if student.n_covered() == 0 {
                Some(Finding::NothingDrawn { scene: name })
            } else if touches_border(student) && !touches_border(reference) {
                Some(Finding::Clipped { scene: name })
            } else if overlap < MIN_OVERLAP {
                Some(Finding::Misplaced { scene: name, overlap })
            } else {
                None
            }
        })
        .collect();
    CheckOutcome::from_parts(check, parts)
}
