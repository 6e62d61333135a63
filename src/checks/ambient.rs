//! `ambient`: the ambient term k_a L_a, per colour channel, in scenes lit by ambient light only.

use super::{Evidence, colour_outcome, from_scenes};
use crate::grade::CheckResult;
use crate::scene::rubric::Check;

pub fn check(check: &Check, evidence: &Evidence) -> CheckResult {
    let outcomes: Vec<_> = evidence
        .scenes_of(check)
        .into_iter()
        .map(|scene| {
            (scene.scene.name.clone(), colour_outcome(scene, "the ambient colour k_a L_a"))
        })
        .collect();
    from_scenes(check, &outcomes, "the ambient term k_a L_a is right in every channel")
}
