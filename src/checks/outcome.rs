//! What a check found, as data: a [`CheckOutcome`] per rubric check, with one [`Finding`] for
//! each scene or part that failed, holding the numbers that decided it. Nothing here is a
//! sentence: `report::words` writes every message from these types, and grading decides from
//! them (which mistake to name, whether to diagnose) by matching, never by reading text.
//!
//! Tests: `tests/grade.rs` (the verdicts) and `tests/report.rs` (the sentences).

use crate::result::CheckId;
use crate::scene::rubric::Check;

use super::Agreement;

/// One check's verdict: its points, and why it does not pass.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckOutcome {
    pub id: CheckId,
    /// Points earned, already rounded ([`super::round_points`]).
    pub score: f64,
    pub max_score: f64,
    pub passed: bool,
    /// What failed, in the rubric's order of scenes (or the check's order of parts); empty
    /// when the check passes. A message describes the first and counts the rest.
    pub findings: Vec<Finding>,
    /// Naturalness only: whether the student's own light and material values were found and
    /// looked at (the success message says which).
    pub own_values_checked: bool,
    /// What grading adds to the first failing check about the whole submission.
    pub remark: Option<Remark>,
}

/// The quantity a colour comparison is about, as its check names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// `ambient`: the ambient colour k_a L_a.
    Ambient,
    /// `diffuse`: the shading.
    Shading,
    /// `attenuation`: the attenuated shading.
    AttenuatedShading,
}

/// One scene or part of a check that failed, with its numbers. Scene names are the rubric's.
#[derive(Debug, Clone, PartialEq)]
pub enum Finding {
    // visibility
    /// Nothing of the model is drawn.
    NothingDrawn { scene: String },
    /// The model reaches the window border where the reference's does not.
    Clipped { scene: String },
    /// The silhouettes overlap less than [`super::visibility::MIN_OVERLAP`].
    Misplaced { scene: String, overlap: f64 },
    // ambient, diffuse, attenuation
    /// The student's model covers none of the pixels the reference's covers.
    NotCovered { scene: String },
    /// The colours differ by more than a scene's match allows.
    Colours { scene: String, quantity: Quantity, agreement: Agreement },
    /// The probes find the check's quantity computed wrongly: its largest error in colour
    /// units, at the probe of `evidence`.
    Computed { error: f64, evidence: Box<crate::probe::Evidence> },
    /// attenuation's law: adding b = 1 changes nothing.
    LawIgnored,
    /// attenuation's law: adding b = 1 darkens `ratio` times as much as the reference.
    LawOff { ratio: f64 },
    // naturalness
    /// Covered pixels whose colour is NaN or infinite.
    NonFinite { scene: String, pixels: usize },
    /// A probe computed a NaN or an infinity (on the line `evidence` names) that the picture
    /// does not show: a later `max()` hides it on this driver, not on every one.
    ComputedNonFinite { evidence: Box<crate::probe::Evidence> },
    /// The fraction of neighbouring pixel pairs with edges the smooth reference lacks.
    Faceted { scene: String, fraction: f64 },
    /// The brightness correlates this little with the reference's.
    LitSideAway { scene: String, correlation: f64 },
    /// With the student's own values, nothing is drawn.
    OwnNothingDrawn,
    /// With the student's own values, this fraction of the teapot is nearly black.
    OwnDark { fraction: f64 },
    /// ... blown out to white.
    OwnBlownOut { fraction: f64 },
    /// ... the brightness spans only this much (5th to 95th percentile).
    OwnFlat { contrast: f64 },
    // a submission that is not graded to the end
    /// The check that says why nothing was graded (`compile`, or the rubric's first).
    NotGraded(NotGraded),
    /// Every other check of such a submission.
    NotChecked(NotGradedStage),
}

impl Finding {
    /// The rubric scene this finding is about, when it is about one (the student's own values
    /// and the attenuation law's probes are not rubric scenes).
    pub fn scene(&self) -> Option<&str> {
        match self {
            Finding::NothingDrawn { scene }
            | Finding::Clipped { scene }
            | Finding::Misplaced { scene, .. }
            | Finding::NotCovered { scene }
            | Finding::Colours { scene, .. }
            | Finding::NonFinite { scene, .. }
            | Finding::Faceted { scene, .. }
            | Finding::LitSideAway { scene, .. }
            | Finding::NotGraded(NotGraded::SceneCannotBeDrawn { scene, .. }) => Some(scene),
            _ => None,
        }
    }

    /// Whether this finding is about the student's own values rather than the formula.
    pub fn is_about_own_values(&self) -> bool {
        matches!(
            self,
            Finding::OwnNothingDrawn
                | Finding::OwnDark { .. }
                | Finding::OwnBlownOut { .. }
                | Finding::OwnFlat { .. }
        )
    }
}

/// Why a submission was not graded to the end. Error texts are the typed errors' own
/// descriptions, shown as they are; no decision reads them.
#[derive(Debug, Clone, PartialEq)]
pub enum NotGraded {
    /// The path cannot be read.
    Unreadable { error: String },
    /// No vertex and fragment shader pair.
    NoPair { error: String },
    /// The shaders do not compile or link (each error is a diagnostic).
    DoesNotCompile { errors: usize },
    /// The shaders compile but the renderer refuses them.
    CannotDraw { error: String },
    /// A scene cannot be drawn with these shaders.
    SceneCannotBeDrawn { scene: String, error: String },
    /// The batch's time limit passed.
    Timeout { seconds: String },
    /// On the CPU backend, a shader invocation spent its operation budget in scene `scene`:
    /// `place` is the loop's `file:line`, when it is in the student's text.
    LoopDoesNotEnd { scene: String, stage: String, budget: u64, place: Option<String> },
    /// The worker died; `limit` says which resource limit may have ended it.
    Crashed { what: String, limit: Option<String> },
    /// The grader itself failed (a panic).
    InternalError { what: String },
    /// The file name cannot travel to a worker.
    InvalidName,
    /// `check --deadline` passed before the shaders were compiled.
    PastDeadline { seconds: String },
}

/// How far a submission that was not graded to the end got, for its other checks' message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NotGradedStage {
    /// Nothing could be rendered.
    NothingRendered,
    /// The worker did not finish.
    Unfinished,
    /// `check --deadline` passed before the check ran.
    PastDeadline { seconds: String },
}

/// What grading says about the whole submission, on its first failing check.
#[derive(Debug, Clone, PartialEq)]
pub enum Remark {
    /// The shaders do not declare these uniforms, which the course program sets.
    Undeclared(Vec<String>),
    /// No single catalogue mistake explains the images.
    Unexplained,
    /// This check's scenes or probes differ only because of the mistake named, which another
    /// check counts: it passes (one wrong quantity costs one check).
    CountedUnder(crate::result::MistakeId),
    /// This check's quantity is right at every probe and its scenes differ only because the
    /// probes find another check's quantity wrong, which that check counts.
    CountedUnderCheck(crate::result::CheckId),
}

impl CheckOutcome {
    /// Every check of `checks` for a submission whose grading passed `check --deadline`:
    /// `compile` passes when the shaders had compiled, every other check is failed and says
    /// that it was not run.
    pub fn past_deadline(checks: &[Check], compiled: bool, seconds: &str) -> Vec<CheckOutcome> {
        let seconds = seconds.to_owned();
        let stage = NotGradedStage::PastDeadline { seconds: seconds.clone() };
        let mut outcomes =
            CheckOutcome::not_graded(checks, NotGraded::PastDeadline { seconds }, stage.clone());
        if compiled {
            for (outcome, check) in outcomes.iter_mut().zip(checks) {
                if check.id == CheckId::Compile {
                    *outcome = CheckOutcome::passed(check);
                }
            }
        }
        outcomes
    }

    /// A check decided by its parts (scenes, or a check's own parts): points in proportion to
    /// the parts that passed; `failed` lists the findings of the others, in order.
    pub fn from_parts(check: &Check, parts: Vec<Option<Finding>>) -> CheckOutcome {
        let total = parts.len().max(1) as f64;
        let passed_parts = parts.iter().filter(|part| part.is_none()).count() as f64;
        let any = !parts.is_empty();
        let findings: Vec<Finding> = parts.into_iter().flatten().collect();
        CheckOutcome {
            id: check.id,
            score: super::round_points(check.points * passed_parts / total),
            max_score: check.points,
            passed: findings.is_empty() && any,
            findings,
            own_values_checked: false,
            remark: None,
        }
    }

    /// A check that passes with full points.
    pub fn passed(check: &Check) -> CheckOutcome {
        CheckOutcome {
            id: check.id,
            score: check.points,
            max_score: check.points,
            passed: true,
            findings: Vec::new(),
            own_values_checked: false,
            remark: None,
        }
    }

    /// Every check of `checks` at 0 for a submission that was not graded to the end: the
    /// `compile` check (or the first) says why, the others how far grading got. A rubric with
    /// no checks gets the one check [`CheckId::Grading`], worth nothing, that says why.
    pub fn not_graded(
        checks: &[Check],
        why: NotGraded,
        stage: NotGradedStage,
    ) -> Vec<CheckOutcome> {
        let main = checks.iter().position(|check| check.id == CheckId::Compile).unwrap_or(0);
        let zero = |id: CheckId, max_score: f64, finding: Finding| CheckOutcome {
            id,
            score: 0.0,
            max_score,
            passed: false,
            findings: vec![finding],
            own_values_checked: false,
            remark: None,
        };
        if checks.is_empty() {
            return vec![zero(CheckId::Grading, 0.0, Finding::NotGraded(why))];
        }
        checks
            .iter()
            .enumerate()
            .map(|(index, check)| {
                let finding = if index == main {
                    Finding::NotGraded(why.clone())
                } else {
                    Finding::NotChecked(stage.clone())
                };
                zero(check.id, check.points, finding)
            })
            .collect()
    }
}
