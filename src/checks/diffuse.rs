//! `diffuse`: the diffuse term k_d L_d max(l.n, 0), with normals transformed by the inverse
//! transpose and normalized, in scenes with a point light and no attenuation.

use super::{CheckOutcome, Evidence, Quantity, colour_outcome, computed_outcome};
use crate::scene::rubric::Check;

pub fn check(check: &Check, evidence: &Evidence) -> CheckOutcome {
    let parts = evidence
        .scenes_of(check)
        .into_iter()
        .map(|scene| colour_outcome(scene, Quantity::Shading))
        .collect();
    computed_outcome(check, parts, evidence)
}
