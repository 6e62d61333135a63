//! `attenuation`: 1/(a + b d + c d^2) on the diffuse term only, with the right d. Besides each
//! scene's picture, it tests the law itself: between two scenes that differ only in b (the
//! lecture's Diffuse + Ambient (1) and (2)), the student's change in brightness must be the
//! reference's change. Missing attenuation changes nothing; attenuated ambient changes more.

use super::{Evidence, colour_outcome, from_scenes};
use crate::grade::CheckResult;
use crate::render::Bounds;
use crate::scene::rubric::Check;

/// The scenes whose difference tests the law (they differ only in light_att.y).
const LAW_SCENES: (&str, &str) = ("diffuse_ambient_1", "diffuse_ambient_2");
/// How far the student's change may be from the reference's, as a fraction. Measured: the
/// reference in both forms within 0.02; attenuation_missing 1.0 off, attenuation_on_ambient
/// 0.3 off or more.
const MAX_LAW_ERROR: f64 = 0.1;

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

pub fn check(check: &Check, evidence: &Evidence) -> CheckResult {
    let mut outcomes: Vec<_> = evidence
        .scenes_of(check)
        .into_iter()
        .map(|scene| (scene.scene.name.clone(), colour_outcome(scene, "the attenuated shading")))
        .collect();
    if let Some(ratio) = law_ratio(evidence) {
        let outcome = if (ratio - 1.0).abs() <= MAX_LAW_ERROR {
            Ok(())
        } else if ratio.abs() < MAX_LAW_ERROR {
            Err("adding b = 1 to the attenuation (lecture examples (1) and (2)) does not change your \
                 image at all: the diffuse term is not divided by a + b d + c d^2"
                .to_owned())
        } else {
            Err(format!(
                "adding b = 1 to the attenuation (lecture examples (1) and (2)) darkens your image {:.1} times \
                 as much as the reference's: attenuation must divide the diffuse term only, by a + b d + c d^2",
                ratio
            ))
        };
        outcomes.push(("attenuation law".to_owned(), outcome));
    }
    from_scenes(
        check,
        &outcomes,
        "the attenuation 1/(a + b d + c d^2) is right and applies to the diffuse term only",
    )
}
