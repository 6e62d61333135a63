//! `attenuation`: 1/(a + b d + c d^2) on the diffuse term only, with the right d. Besides each
//! scene's picture, it tests the law itself: between two scenes that differ only in b (the
//! lecture's Diffuse + Ambient (1) and (2)), the student's change in brightness must be the
//! reference's change. Missing attenuation changes nothing; attenuated ambient changes more.

use super::{CheckOutcome, Evidence, Finding, Quantity, colour_outcome, computed_outcome};
use crate::render::Bounds;
use crate::scene::rubric::Check;

/// The scenes whose difference tests the law (they differ only in light_att.y).
const LAW_SCENES: (&str, &str) = ("diffuse_ambient_1", "diffuse_ambient_2");
/// How far the student's change may be from the reference's, as a fraction. Measured: the
/// reference in both forms within 0.02; attenuation_missing 1.0 off, attenuation_on_ambient
/// 0.3 off or more.
pub const MAX_LAW_ERROR: f64 = 0.1;

/// The ratio of the student's brightness change between the two law scenes to the
/// reference's, over pixels covered in all four images and unsaturated in the reference.
fn law_ratio(evidence: &Evidence) -> Option<f64> {
    let (first, second) = (evidence.scene(LAW_SCENES.0)?, evidence.scene(LAW_SCENES.1)?);
    let (mut student, mut reference) = (0.0, 0.0);
    let frames = [first.student, second.student, first.reference, second.reference];
    let region = frames.iter().map(|frame| frame.bounds).reduce(Bounds::intersection)??;
    for index in region.rows(first.student.width).flatten() {
        let covered = frames.iter().all(|frame| frame.coverage[index]);
        if !covered {
            continue;
        }
        let value = |frame: &crate::render::Frame| -> f64 {
            frame.rgba8[index * 4..index * 4 + 3].iter().map(|&c| f64::from(c)).sum::<f64>()
        };
        if value(first.reference) >= 3.0 * 250.0 {
            continue;
        }
        student += value(first.student) - value(second.student);
        reference += value(first.reference) - value(second.reference);
    }
    (reference > 0.0).then(|| student / reference)
}

pub fn check(check: &Check, evidence: &Evidence) -> CheckOutcome {
    let mut parts: Vec<Option<Finding>> = evidence
        .scenes_of(check)
        .into_iter()
        .map(|scene| colour_outcome(scene, Quantity::AttenuatedShading))
        .collect();
    if let Some(ratio) = law_ratio(evidence) {
        parts.push(if (ratio - 1.0).abs() <= MAX_LAW_ERROR {
            None
        } else if ratio.abs() < MAX_LAW_ERROR {
            Some(Finding::LawIgnored)
        } else {
            Some(Finding::LawOff { ratio })
        });
    }
    computed_outcome(check, parts, evidence)
}
