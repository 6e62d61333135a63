//! The checks of a rubric, one file per check id, and the diagnosis of the mistake. Checks look
//! only at images (the student's, the reference's in both its per-vertex and per-fragment
//! forms, and the catalogue's variants): they never touch wgpu. Each returns a typed
//! [`CheckOutcome`] whose [`Finding`]s hold the numbers that decided it; `report::words` says
//! them in sentences a student understands.
//!
//! # Calibration
//!
//! A scene "matches" when, over the pixels both images cover (one pixel away from silhouettes),
//! the mean RGB difference is at most [`MAX_MEAN_STEP`] 8-bit steps and at most
//! [`MAX_BAD_FRACTION`] of the pixels differ by more than [`BAD_STEP`] steps. Measured on
//! lavapipe and on llvmpipe over GL (Mesa 22.3.6), see `tests/grade.rs`:
//! - the reference against itself: 0 / 0; GPU against the f64 CPU reference: at most one step;
//! - per-fragment shading against the per-vertex reference: mean up to about 2.4 steps on the
//!   teapot, which is why a student is compared with both forms and the closer one counts;
//! - every catalogue mistake fails the check it targets by a wide margin (the smallest, the
//!   linear-for-quadratic attenuation formula, differs by a mean of 10+ steps in `quadratic`).
//!
//! Tests: `tests/grade.rs`; `tests/thresholds.rs` holds a pass/fail pair beside each threshold.

mod ambient;
mod attenuation;
mod diagnose;
mod diffuse;
pub mod naturalness;
mod outcome;
pub mod visibility;

pub use diagnose::{Diagnosis, diagnose};
pub use outcome::{CheckOutcome, Finding, NotGraded, NotGradedStage, Quantity, Remark};

use std::sync::OnceLock;

use crate::render::{Bounds, Frame};
use crate::result::CheckId;
use crate::scene::Scene;
use crate::scene::rubric::Check;

/// The largest mean RGB difference, in 8-bit steps, for a scene to match.
pub const MAX_MEAN_STEP: f64 = 4.0;
/// A pixel differing by more than this many steps in some channel is a "bad" pixel.
pub const BAD_STEP: u8 = 24;
/// The largest fraction of bad pixels for a scene to match.
pub const MAX_BAD_FRACTION: f64 = 0.02;
/// A quantity the probes find wrong by this much (in colour units, 51 of 255 8-bit steps: a
/// missing clamp on the back side, a missing term) or more costs its whole check; below, the loss falls in a straight line to nothing at
/// [`crate::probe::TOLERANCE`] (two steps, which no one sees side by side).
pub const FULL_LOSS_ERROR: f64 = 0.2;

/// The fraction of a check's points a wrong quantity costs, from its error in colour units.
pub fn loss(error: f64) -> f64 {
    let tolerance = crate::probe::TOLERANCE;
    ((error - tolerance) / (FULL_LOSS_ERROR - tolerance)).clamp(0.0, 1.0)
}

/// A check of a computed quantity (ambient, diffuse, attenuation) from its scenes' parts and
/// the probes. With probes that find the quantity wrong, the check fails and its points fall
/// with the error ([`loss`]), not by the scenes' shares: one error fails scenes whole, so a
/// colour 4 % too dark would lose most of the check by its scenes and a little by its size
/// (the scenes that show it are said after the probe's finding). With probes that find the
/// quantity right while they find another one wrong, scenes that differ differ because of that
/// one, which its own check counts: the check passes and says so (one wrong quantity costs one
/// check), unless some of this check's probes could not be read (no diffuse light to
/// attenuate). Not for a model the probes find drawn out of place (`transform_wrong`): its scenes
/// show no colour right, so they count whole and the probes only lower the check further.
/// Without probes, or with probes that find nothing wrong, the scenes decide as parts.
fn computed_outcome(
    check: &Check,
    parts: Vec<Option<Finding>>,
    evidence: &Evidence,
) -> CheckOutcome {
    let mut outcome = CheckOutcome::from_parts(check, parts);
    let Some(probes) = evidence.probes else { return outcome };
    // A model drawn out of place shows no colour right: its scenes count whole, as the seed's
    // "the entire model must be shown" asks.
    let placed = !probes.transform_wrong;
    let Some(wrong) = probes.wrong_of(check.id) else {
        if let Some(other) = probes.wrong.first()
            && !outcome.passed
            && placed
            && !probes.unmeasured.contains(&check.id)
        {
            outcome.passed = true;
            outcome.score = check.points;
            outcome.findings.clear();
            outcome.remark = Some(Remark::CountedUnderCheck(other.check));
        }
        return outcome;
    };
    outcome.findings.insert(
        0,
        Finding::Computed { error: wrong.error, evidence: Box::new(wrong.evidence.clone()) },
    );
    outcome.passed = false;
    // A failed check loses something, however close to the tolerance its error is.
    let by_size = round_points(check.points * (1.0 - loss(wrong.error))).min(check.points - 0.01);
    outcome.score = if placed { by_size } else { outcome.score.min(by_size) };
    outcome
}

/// One scene's images.
pub struct SceneEvidence<'a> {
    pub scene: &'a Scene,
    pub student: &'a Frame,
    /// The reference program, per vertex (the lecture's code) and per fragment.
    pub reference: &'a Frame,
    pub reference_per_fragment: &'a Frame,
    /// [`best_agreement`], computed the first time a check asks.
    best: OnceLock<Agreement>,
}

impl<'a> SceneEvidence<'a> {
    pub fn new(
        scene: &'a Scene,
        student: &'a Frame,
        reference: &'a Frame,
        reference_per_fragment: &'a Frame,
    ) -> SceneEvidence<'a> {
        SceneEvidence { scene, student, reference, reference_per_fragment, best: OnceLock::new() }
    }
}

/// Everything the checks look at for one submission.
pub struct Evidence<'a> {
    pub scenes: Vec<SceneEvidence<'a>>,
    /// The student's shaders under the student's own light and material values, if the
    /// program sets them.
    pub own_values: Option<&'a Frame>,
    /// What the probes of the student's pipeline established, when they could run.
    pub probes: Option<&'a crate::probe::Judgement>,
}

impl<'a> Evidence<'a> {
    fn scene(&self, name: &str) -> Option<&SceneEvidence<'a>> {
        self.scenes.iter().find(|evidence| evidence.scene.name == name)
    }

    fn scenes_of(&self, check: &Check) -> Vec<&SceneEvidence<'a>> {
        check.scenes.iter().filter_map(|name| self.scene(name)).collect()
    }
}

/// How a student's image of a scene compares with a reference image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agreement {
    /// Mean RGB difference in 8-bit steps over the pixels both cover (away from silhouettes).
    pub mean_step: f64,
    /// Fraction of those pixels that differ by more than [`BAD_STEP`] in some channel.
    pub bad_fraction: f64,
    /// Mean signed difference per channel (student minus reference), in steps.
    pub channel_bias: [f64; 3],
    /// Pixels compared.
    pub n_pixels: usize,
}

impl Agreement {
    pub fn matches(&self) -> bool {
        self.n_pixels > 0
            && self.mean_step <= MAX_MEAN_STEP
            && self.bad_fraction <= MAX_BAD_FRACTION
    }
}

/// Compares colours over the pixels both frames cover, one pixel away from either silhouette.
pub fn agreement(student: &Frame, reference: &Frame) -> Agreement {
    let Some(region) = Bounds::intersection(student.bounds, reference.bounds) else {
        return agreement_in(student, reference, None, &[]);
    };
    let masks = [student.coverage.as_slice(), reference.coverage.as_slice()];
    let edges = crate::compare::edge_mask_within(&masks, student.width, student.height, 1, region);
    agreement_in(student, reference, Some(region), &edges)
}

/// [`agreement`] over `region`, skipping the pixels `edges` marks (one per pixel of `region`).
fn agreement_in(
    student: &Frame,
    reference: &Frame,
    region: Option<Bounds>,
    edges: &[bool],
) -> Agreement {
    let mut sum = 0u64;
    let mut bias = [0i64; 3];
    let mut bad = 0usize;
    let mut n_pixels = 0usize;
    if let Some(region) = region {
        let near_edge = edges.chunks_exact(region.width() as usize);
        for (row, near_edge) in region.rows(student.width).zip(near_edge) {
            let pixels = row.start * 4..row.end * 4;
            let (a, b) = (&student.rgba8[pixels.clone()], &reference.rgba8[pixels]);
            let covered = student.coverage[row.clone()].iter().zip(&reference.coverage[row]);
            for (((a, b), (&in_a, &in_b)), &near_edge) in
                a.chunks_exact(4).zip(b.chunks_exact(4)).zip(covered).zip(near_edge)
            {
                // Without a branch, so that the loop vectorizes: `keep` is 0 or 1.
                let keep = i32::from(in_a & in_b & !near_edge);
                n_pixels += keep as usize;
                let mut worst = 0u8;
                for channel in 0..3 {
                    let difference = keep * (i32::from(a[channel]) - i32::from(b[channel]));
                    sum += u64::from(difference.unsigned_abs());
                    bias[channel] += i64::from(difference);
                    worst = worst.max(a[channel].abs_diff(b[channel]));
                }
                bad += usize::from(keep == 1 && worst > BAD_STEP);
            }
        }
    }
    let n = n_pixels.max(1) as f64;
    Agreement {
        mean_step: sum as f64 / (3.0 * n),
        bad_fraction: bad as f64 / n,
        channel_bias: bias.map(|value| value as f64 / n),
        n_pixels,
    }
}

/// The student's agreement with the closer of the two reference forms (computed once per
/// scene, however many checks look at it).
pub fn best_agreement(evidence: &SceneEvidence) -> Agreement {
    *evidence.best.get_or_init(|| {
        let (student, per_vertex, per_fragment) =
            (evidence.student, evidence.reference, evidence.reference_per_fragment);
        // One edge mask for both forms: they draw the same silhouette (the same transform), so
        // it is the mask each comparison would make on its own.
        let references = Bounds::union(per_vertex.bounds, per_fragment.bounds);
        let region = Bounds::intersection(student.bounds, references);
        let edges = region.map_or_else(Vec::new, |region| {
            let masks = [&student.coverage, &per_vertex.coverage, &per_fragment.coverage]
                .map(|mask| mask.as_slice());
            crate::compare::edge_mask_within(&masks, student.width, student.height, 1, region)
        });
        let per_vertex = agreement_in(student, per_vertex, region, &edges);
        let per_fragment = agreement_in(student, per_fragment, region, &edges);
        if per_fragment.mean_step < per_vertex.mean_step { per_fragment } else { per_vertex }
    })
}

/// Whether the student's image of a scene matches the reference's: the model in the same
/// place ([`visibility::overlap`]) with the same colours ([`best_agreement`]).
pub fn scene_matches(evidence: &SceneEvidence) -> bool {
    visibility::overlap(evidence.student, evidence.reference) >= visibility::MIN_OVERLAP
        && best_agreement(evidence).matches()
}

/// Computes every scene's [`best_agreement`] up front, spread over the machine's cores (the
/// scenes are independent; the checks then only look the results up).
pub fn prepare(evidence: &Evidence) {
    let scenes = &evidence.scenes;
    crate::parallel::map(scenes.len(), crate::parallel::cores(), |index| {
        _ = best_agreement(&scenes[index]);
    });
}

/// Runs every check of the rubric except `compile` (which the grader decides before rendering).
pub fn run(checks: &[Check], evidence: &Evidence) -> Vec<CheckOutcome> {
    checks
        .iter()
        .filter(|check| check.id != CheckId::Compile)
        .map(|check| match check.id {
            CheckId::Visibility => visibility::check(check, evidence),
            CheckId::Ambient => ambient::check(check, evidence),
            CheckId::Diffuse => diffuse::check(check, evidence),
            CheckId::Attenuation => attenuation::check(check, evidence),
            CheckId::Naturalness => naturalness::check(check, evidence),
            CheckId::Compile | CheckId::Grading => {
                unreachable!("the rubric validates check ids, and `{}` is not run here", check.id)
            }
        })
        .collect()
}

/// Points are reported to two decimals, so that JSON and CSV show the same numbers.
pub fn round_points(points: f64) -> f64 {
    (points * 100.0).round() / 100.0
}

/// The outcome of a colour comparison in one scene.
fn colour_outcome(evidence: &SceneEvidence, quantity: Quantity) -> Option<Finding> {
    let agreement = best_agreement(evidence);
    let scene = evidence.scene.name.clone();
    if agreement.n_pixels == 0 {
        Some(Finding::NotCovered { scene })
    } else if agreement.matches() {
        None
    } else {
        Some(Finding::Colours { scene, quantity, agreement })
    }
}
