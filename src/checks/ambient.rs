//! `ambient`: the ambient term k_a L_a, per colour channel, in scenes lit by ambient light only.

use super::{CheckOutcome, Evidence, Quantity, colour_outcome, computed_outcome};
use crate::scene::rubric::Check;

pub fn check(check: &Check, evidence: &Evidence) -> CheckOutcome {
    let parts = evidence
        .scenes_of(check)
        .into_iter()
        .map(|scene| colour_outcome(scene, Quantity::Ambient))
        .collect();
    computed_outcome(check, parts, evidence)
}
