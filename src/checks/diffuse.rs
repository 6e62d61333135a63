//! `diffuse`: the diffuse term k_d L_d max(l.n, 0), with normals transformed by the inverse
//! transpose and normalized, in scenes with a point light and no attenuation.

use super::{Evidence, colour_outcome, from_scenes};
use crate::grade::CheckResult;
use crate::scene::rubric::Check;

pub fn check(check: &Check, evidence: &Evidence) -> CheckResult {
    let outcomes: Vec<_> = evidence
        .scenes_of(check)
        .into_iter()
        .map(|scene| (scene.scene.name.clone(), colour_outcome(scene, "the shading")))
        .collect();
    from_scenes(check, &outcomes, "the diffuse term k_d L_d max(l.n, 0) is right, normals included")
}
