//! Every sentence a verdict is told in: a check's message from its [`CheckOutcome`], a
//! mistake's explanation, a note about how the program was run, and the whole
//! [`SubmissionResult`] of DESIGN.md's JSON made from a [`Verdict`]. Grading decides from types;
//! this is the one place that turns them into words, so rewording a message here changes no
//! verdict (a test holds it so).
//!
//! Tests: `tests/report.rs` and `tests/grade.rs`.

use std::path::Path;

use crate::bind::{Binding, Evidence, Review};
use crate::checks::{BAD_STEP, CheckOutcome, Finding, NotGraded, NotGradedStage, Quantity, Remark};
use crate::diag::Severity;
use crate::grade::{Note, Verdict};
use crate::intake::HostProblem;
use crate::result::{
    BindingResult, CheckId, CheckResult, DiagnosticResult, MistakeId, MistakeResult, SceneImages,
    Status, SubmissionResult,
};
use crate::scene::rubric::Rubric;

/// The result model of one submission: `verdict` in words, with its id, path, images and the
/// time it took.
pub fn submission_result(
    id: &str,
    path: &Path,
    verdict: &Verdict,
    rubric: &Rubric,
    images: Vec<SceneImages>,
    image_notes: Vec<String>,
    seconds: f64,
) -> SubmissionResult {
    let mut diagnostics = verdict.diagnostics.clone();
    diagnostics.extend(verdict.notes.iter().map(|note| note_result(note_message(note))));
    diagnostics.extend(image_notes.into_iter().map(note_result));
    if let Some(probes) = &verdict.probes {
        diagnostics.extend(probes.unstable.iter().map(unstable_result));
    }
    SubmissionResult {
        id: id.to_owned(),
        path: path.to_owned(),
        status: verdict.status,
        score: verdict.score(),
        max_score: rubric.max_score(),
        checks: verdict.checks.iter().map(|check| check_result(check, rubric)).collect(),
        mistakes: verdict.mistakes.iter().map(|&id| mistake_result(id, verdict)).collect(),
        diagnostics,
        bindings: verdict
            .bindings
            .iter()
            .map(|binding| BindingResult {
                role: binding.role.clone(),
                name: binding.name.clone(),
                evidence: binding_message(binding),
            })
            .collect(),
        review: verdict.review.iter().map(review_message).collect(),
        images,
        curves: verdict.probes.as_ref().map_or_else(Vec::new, |probes| {
            probes
                .curves
                .iter()
                .map(|curve| crate::result::CurveResult {
                    quantity: curve.quantity.clone(),
                    input: curve.input.clone(),
                    formula: curve.formula.clone(),
                    points: curve
                        .points
                        .iter()
                        .map(|point| (point.x, point.lecture, point.student))
                        .collect(),
                })
                .collect()
        }),
        pair: verdict.pair.clone(),
        seconds,
        provenance: None,
        student: None,
        overridden: None,
    }
}

/// A named mistake with its message and, when the probes established it, the law found and
/// the probe that shows it.
fn mistake_result(id: MistakeId, verdict: &Verdict) -> MistakeResult {
    let probes = verdict.probes.as_ref();
    let mut message = mistake_message(id).to_owned();
    if id == MistakeId::AttenuationWrongFormula
        && let Some(law) = probes.and_then(|probes| probes.student_law())
    {
        message.push_str(&format!("; {}", law_words(law)));
    }
    let evidence = probes.and_then(|probes| match id {
        MistakeId::NanOutput => probes.non_finite.as_ref(),
        _ => probes.mistake.as_ref().filter(|(named, _)| *named == id).map(|(_, e)| e),
    });
    if let Some(evidence) = evidence {
        message.push_str(&format!(". {}", evidence_sentence(evidence)));
    }
    MistakeResult { id, message, evidence: evidence.map(evidence_result) }
}

/// The law a student's attenuation follows, in the lecture's terms.
pub fn law_words(law: crate::probe::StudentLaw) -> String {
    match law {
        crate::probe::StudentLaw::Multiplied => {
            "your program multiplies by a + b d + c d^2 where the lecture divides by it".to_owned()
        }
        crate::probe::StudentLaw::Fitted(law) => format!(
            "your program divides by {} where the lecture divides by a + b d + c d^2",
            law_formula(&law)
        ),
    }
}

fn law_formula(law: &crate::probe::Law) -> String {
    let term = |name: &str, term: crate::probe::Term| {
        let factor = if (term.factor - 1.0).abs() < 0.01 {
            String::new()
        } else {
            format!("{:.2} ", term.factor)
        };
        let power = term.power.round();
        let d = if (term.power - power).abs() > 0.01 {
            format!(" d^{:.2}", term.power)
        } else if power == 0.0 {
            String::new()
        } else if power == 1.0 {
            " d".to_owned()
        } else {
            format!(" d^{power}")
        };
        format!("{factor}{name}{d}")
    };
    format!("a + {} + {}", term("b", law.b), term("c", law.c))
}

/// Three colour components as a student reads them.
fn rgb_words(rgb: &[f64; 3]) -> String {
    format!("({:.2}, {:.2}, {:.2})", rgb[0], rgb[1], rgb[2])
}

/// A probe's numbers in one sentence: where, what the lecture's formula gives, what the
/// student's program gives.
pub fn evidence_sentence(evidence: &crate::probe::Evidence) -> String {
    let att = evidence.inputs.get("light_att").map_or_else(String::new, |abc| {
        format!(", (a, b, c) = ({}, {}, {})", abc[0], abc[1], abc[2])
    });
    let scaled = if evidence.inputs.contains_key("uscale") { ", scaled and moved" } else { "" };
    let at = format!(
        "At a test point with l.n = {:.2} and d = {:.2}{att}{scaled}",
        evidence.n_dot_l, evidence.distance
    );
    if let (Some(file), Some(line), Some(operation)) =
        (&evidence.file, evidence.line, &evidence.operation)
    {
        return format!("{at}, {file} line {line} computes {operation}");
    }
    let got = evidence.got.as_ref().map_or_else(
        || "discards the fragment".to_owned(),
        |got| format!("gives {}", rgb_words(got)),
    );
    let colours = format!(
        "{at}, the lecture's formula gives the colour {} and your program {got}",
        rgb_words(&evidence.expected)
    );
    match (&evidence.file, evidence.line, &evidence.expression, &evidence.value) {
        (Some(file), Some(line), Some(expression), Some(value)) => format!(
            "{colours}; the first computation that leaves the lecture's formula is {file} line \
             {line}: `{expression}` gives {} there, from values that agree with the lecture's",
            value_words(value)
        ),
        _ => colours,
    }
}

/// A traced value as a student reads it: `0.250`, `(0.30, 0.23, 0.15, 1.00)`.
fn value_words(value: &[f64]) -> String {
    match value {
        [only] => format!("{only:.3}"),
        _ => {
            let parts: Vec<String> = value.iter().map(|x| format!("{x:.2}")).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// A probe's evidence as DESIGN.md's JSON has it.
pub fn evidence_result(evidence: &crate::probe::Evidence) -> crate::result::EvidenceResult {
    crate::result::EvidenceResult {
        probe: evidence.probe.clone(),
        inputs: evidence.inputs.clone(),
        expected: evidence.expected.to_vec(),
        got: evidence.got.map(|got| got.to_vec()),
        file: evidence.file.clone(),
        line: evidence.line,
        expression: evidence.expression.clone(),
    }
}

/// Why a role was read from a name, as the rest of a sentence "... : {this}".
pub fn evidence_message(evidence: &Evidence) -> String {
    match evidence {
        Evidence::SameName => "it has the lecture's name".to_owned(),
        Evidence::CommandLine => "--bind says so".to_owned(),
        Evidence::Rubric => "the rubric's [bind] table says so".to_owned(),
        Evidence::Variable { variable, file, line } => {
            format!("your program sets it from `{variable}` ({file} line {line})")
        }
        Evidence::LectureValue { file, line } => {
            format!("your program sets it to the lecture's value for it ({file} line {line})")
        }
        Evidence::Buffer { buffer, file, line } => {
            format!("your program feeds it from `{buffer}` ({file} line {line})")
        }
        Evidence::Words => "its name says so".to_owned(),
        Evidence::OnlyOneLeft => "it is the only attribute left for it".to_owned(),
    }
}

/// A binding as the feedback says it.
pub fn binding_message(binding: &Binding) -> String {
    format!(
        "your `{}` was read as {}: {}",
        binding.name,
        binding.meaning,
        evidence_message(&binding.evidence)
    )
}

/// A review reason in words, for the instructor (and the student's feedback).
pub fn review_message(review: &Review) -> String {
    match review {
        Review::Unbound { role, meaning, attribute: false } => {
            format!("no uniform reads as {meaning} (--bind NAME={role} names one)")
        }
        Review::Unbound { role, meaning, attribute: true } => {
            format!("no attribute reads as {meaning} (--bind NAME={role} names one)")
        }
        Review::Ambiguous { meaning, chosen, other, other_meaning } if meaning == other_meaning => {
            format!(
                "`{chosen}` and `{other}` could both be {meaning}; `{chosen}` was read as it \
                 (--bind NAME=ROLE decides)"
            )
        }
        Review::Ambiguous { meaning, chosen, other, other_meaning } if chosen == other => format!(
            "`{chosen}` could be {meaning} or {other_meaning}; it was read as {meaning} \
             (--bind NAME=ROLE decides)"
        ),
        Review::Ambiguous { meaning, chosen, other, other_meaning } => format!(
            "`{chosen}` was read as {meaning}, and `{other}` could be {other_meaning} as well \
             (--bind NAME=ROLE decides)"
        ),
        Review::Host(problem) => match problem {
            HostProblem::UndeclaredName { name, uniform: true } => format!(
                "the C program asks for uniform `{name}`, which no shader declares: on the \
                 student's machine it is never set (a typo?)"
            ),
            HostProblem::UndeclaredName { name, uniform: false } => format!(
                "the C program asks for attribute `{name}`, which no shader declares: on the \
                 student's machine it is never fed (a typo?)"
            ),
            HostProblem::DepthTestNeverEnabled => {
                "the C program never enables the depth test: the student's own picture shows the \
                 teapot's far side through its near side"
                    .to_owned()
            }
            HostProblem::OwnLightAtInfinity => {
                "the C program's own light_position has w = 0, where the distance d has no value"
                    .to_owned()
            }
            HostProblem::OwnAttenuationZero => {
                "the C program's own light_att is (0, 0, 0): its 1/(a + b d + c d^2) divides by zero"
                    .to_owned()
            }
        },
    }
}

/// The result of a submission a batch could not grade to the end (a timeout, a crash): every
/// rubric check at 0, the first saying why.
pub fn unfinished_result(
    id: &str,
    path: &Path,
    status: Status,
    why: NotGraded,
    rubric: &Rubric,
    seconds: f64,
) -> SubmissionResult {
    let checks = CheckOutcome::not_graded(&rubric.checks, why, NotGradedStage::Unfinished);
    verdict_result(id, path, status, checks, rubric, seconds)
}

/// The result of a submission whose grading passed `check --deadline`: `compile` passes when
/// the shaders had compiled (so the student knows), the other checks say they were not run,
/// and the score is 0, as for every submission not graded to the end (a worker's timeout,
/// Gradescope's top-level score).
pub fn past_deadline_result(
    id: &str,
    path: &Path,
    compiled: bool,
    deadline_seconds: &str,
    rubric: &Rubric,
    seconds: f64,
) -> SubmissionResult {
    let checks = CheckOutcome::past_deadline(&rubric.checks, compiled, deadline_seconds);
    let mut result = verdict_result(id, path, Status::Timeout, checks, rubric, seconds);
    result.score = 0.0;
    result
}

/// The result of a verdict that is only its status and checks.
fn verdict_result(
    id: &str,
    path: &Path,
    status: Status,
    checks: Vec<CheckOutcome>,
    rubric: &Rubric,
    seconds: f64,
) -> SubmissionResult {
    let verdict = Verdict {
        status,
        checks,
        mistakes: Vec::new(),
        diagnostics: Vec::new(),
        notes: Vec::new(),
        pair: String::new(),
        bindings: Vec::new(),
        review: Vec::new(),
        probes: None,
    };
    submission_result(id, path, &verdict, rubric, Vec::new(), Vec::new(), seconds)
}

/// One check's verdict with its message.
pub fn check_result(outcome: &CheckOutcome, rubric: &Rubric) -> CheckResult {
    CheckResult {
        id: outcome.id,
        score: outcome.score,
        max_score: outcome.max_score,
        passed: outcome.passed,
        message: check_message(outcome, rubric),
        failed_scenes: outcome.findings.iter().filter_map(Finding::scene).fold(
            Vec::new(),
            |mut scenes, scene| {
                if !scenes.iter().any(|known| known == scene) {
                    scenes.push(scene.to_owned());
                }
                scenes
            },
        ),
        evidence: outcome.findings.iter().find_map(|finding| match finding {
            Finding::Computed { evidence, .. } | Finding::ComputedNonFinite { evidence } => {
                Some(evidence_result(evidence))
            }
            _ => None,
        }),
        visibility: rubric
            .check(outcome.id)
            .map_or_else(Default::default, |check| check.visibility),
    }
}

/// A check's message: what it confirmed when it passes, else what its first finding shows and
/// how many more parts failed like it, then grading's remark.
pub fn check_message(outcome: &CheckOutcome, rubric: &Rubric) -> String {
    let mut message = match outcome.findings.as_slice() {
        [] => success(outcome).to_owned(),
        [only] => finding_message(only, rubric),
        [first @ Finding::Computed { .. }, rest @ ..] => {
            let verb = if rest.len() == 1 { "shows" } else { "show" };
            format!(
                "{} ({} of its scenes {verb} it too)",
                finding_message(first, rubric),
                rest.len()
            )
        }
        [first, rest @ ..] => {
            format!("{} (and {} more scene(s) like it)", finding_message(first, rubric), rest.len())
        }
    };
    match &outcome.remark {
        Some(Remark::Undeclared(names)) => {
            let names: Vec<String> = names.iter().map(|name| format!("`{name}`")).collect();
            message.push_str(&format!(
                "; your shaders do not declare {}, which the course program sets, so those values never reach them",
                names.join(", ")
            ));
        }
        Some(Remark::Unexplained) => message.push_str(
            "; no single common mistake explains your images: compare them with the reference's",
        ),
        Some(Remark::CountedUnder(mistake)) => message.push_str(&format!(
            " (its scenes differ only because of `{mistake}`, which the {} check counts)",
            mistake.check()
        )),
        Some(Remark::CountedUnderCheck(check)) => message.push_str(&format!(
            " (its quantity is right at every test point; its scenes differ only because of the \
             {check} term, which the {check} check counts)"
        )),
        None => {}
    }
    message
}

/// What a check that passes confirmed.
fn success(outcome: &CheckOutcome) -> &'static str {
    match outcome.id {
        CheckId::Compile => "both shaders were found, compile and link",
        CheckId::Visibility => {
            "the whole model is shown, in the same place and size as the reference's"
        }
        CheckId::Ambient => "the ambient term k_a L_a is right in every channel",
        CheckId::Diffuse => "the diffuse term k_d L_d max(l.n, 0) is right, normals included",
        CheckId::Attenuation => {
            "the attenuation 1/(a + b d + c d^2) is right and applies to the diffuse term only"
        }
        CheckId::Naturalness if outcome.own_values_checked => {
            "the shading looks natural: finite, smooth, lit from the light's side, and your own values show it clearly"
        }
        CheckId::Naturalness => {
            "the shading looks natural: finite, smooth and lit from the light's side (your program's own \
             light and material values were not found, so they were not checked)"
        }
        CheckId::Grading => "graded",
    }
}

/// A scene as a student knows it: its name and what it is.
fn scene_words(name: &str, rubric: &Rubric) -> String {
    match rubric.scene(name) {
        Some(scene) if !scene.description.is_empty() => {
            format!("scene `{name}` ({})", scene.description)
        }
        _ => format!("scene `{name}`"),
    }
}

/// Why colours differ, in words: which channel, too bright or too dark.
fn colour_words(agreement: &crate::checks::Agreement) -> String {
    let names = ["red", "green", "blue"];
    let (channel, bias) = agreement
        .channel_bias
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map_or((0, 0.0), |(channel, bias)| (channel, *bias));
    let direction = if bias > 0.0 { "too bright" } else { "too dark" };
    let spread = agreement.channel_bias.iter().map(|b| b.abs()).fold(0.0, f64::max)
        - agreement.channel_bias.iter().map(|b| b.abs()).fold(f64::MAX, f64::min);
    if spread > 4.0 {
        format!("mostly {direction} in {} (by {:.0}/255 on average)", names[channel], bias.abs())
    } else {
        format!(
            "{:.1}/255 off on average, {:.0}% of the pixels by more than {BAD_STEP}/255",
            agreement.mean_step,
            100.0 * agreement.bad_fraction
        )
    }
}

/// One finding in a sentence.
pub fn finding_message(finding: &Finding, rubric: &Rubric) -> String {
    let own = "with your own light and material values";
    match finding {
        Finding::NothingDrawn { scene } => format!(
            "in {}, nothing is drawn: the model is outside the window or has no area",
            scene_words(scene, rubric)
        ),
        Finding::Clipped { scene } => format!(
            "in {}, the model reaches the window border, so part of it is cut off; the entire \
             model must be shown (check the order uscale * utranslate * aPosition)",
            scene_words(scene, rubric)
        ),
        Finding::Misplaced { scene, overlap } => format!(
            "in {}, the model is not where the reference draws it (the silhouettes overlap \
             {:.0}%): check the transform uscale * utranslate * aPosition",
            scene_words(scene, rubric),
            100.0 * overlap
        ),
        Finding::NotCovered { scene } => format!(
            "in {}, the model does not cover the pixels the reference covers",
            scene_words(scene, rubric)
        ),
        Finding::Colours { scene, quantity, agreement } => {
            let what = match quantity {
                Quantity::Ambient => "the ambient colour k_a L_a",
                Quantity::Shading => "the shading",
                Quantity::AttenuatedShading => "the attenuated shading",
            };
            format!(
                "in {}, {what} differs from the reference: {}",
                scene_words(scene, rubric),
                colour_words(agreement)
            )
        }
        Finding::Computed { evidence, .. } => {
            format!("your program computes this term wrongly. {}", evidence_sentence(evidence))
        }
        Finding::ComputedNonFinite { evidence } => format!(
            "your program computes a NaN or an infinity for inputs the course uses, which a \
             later max() hides on this machine (GLSL leaves max() of a NaN undefined, so another \
             GPU may show it). {}",
            evidence_sentence(evidence)
        ),
        Finding::LawIgnored => "adding b = 1 to the attenuation (lecture examples (1) and (2)) \
                                does not change your image at all: the diffuse term is not \
                                divided by a + b d + c d^2"
            .to_owned(),
        Finding::LawOff { ratio } => format!(
            "adding b = 1 to the attenuation (lecture examples (1) and (2)) darkens your image \
             {ratio:.1} times as much as the reference's: attenuation must divide the diffuse \
             term only, by a + b d + c d^2"
        ),
        Finding::NonFinite { scene, pixels } => format!(
            "in {}, {pixels} pixel(s) are NaN or infinite: some computation divides by zero or \
             normalizes a zero vector",
            scene_words(scene, rubric)
        ),
        Finding::Faceted { scene, fraction } => format!(
            "in {}, the shading steps between neighbouring pixels where the reference is smooth \
             ({:.1}% of them): the teapot looks faceted; let the vertex colours be interpolated \
             smoothly",
            scene_words(scene, rubric),
            100.0 * fraction
        ),
        Finding::LitSideAway { scene, correlation } => format!(
            "in {}, the bright side of the teapot is not the side that faces the light \
             (brightness correlates {correlation:.2} with the reference's): l must point from \
             the surface to the light",
            scene_words(scene, rubric)
        ),
        Finding::OwnNothingDrawn => format!("{own}, nothing is drawn"),
        Finding::OwnDark { fraction } => format!(
            "{own}, {:.0}% of the teapot is nearly black: choose brighter light or material \
             values so the shading shows clearly",
            100.0 * fraction
        ),
        Finding::OwnBlownOut { fraction } => format!(
            "{own}, {:.0}% of the teapot is blown out to white: lower the light or material \
             values so the shading shows clearly",
            100.0 * fraction
        ),
        Finding::OwnFlat { contrast } => format!(
            "{own}, the shading barely varies across the teapot (a brightness span of \
             {contrast:.2}): move the light or raise the diffuse term so it shows"
        ),
        Finding::NotGraded(why) => not_graded_message(why),
        Finding::NotChecked(NotGradedStage::NothingRendered) => {
            "not checked: nothing could be rendered".to_owned()
        }
        Finding::NotChecked(NotGradedStage::Unfinished) => {
            "not checked: grading did not finish".to_owned()
        }
        Finding::NotChecked(NotGradedStage::PastDeadline { seconds }) => format!(
            "not checked: grading stopped at its deadline of {seconds} s, before this check ran"
        ),
    }
}

/// Why a submission was not graded to the end, for the student.
fn not_graded_message(why: &NotGraded) -> String {
    match why {
        NotGraded::Unreadable { error } => error.clone(),
        NotGraded::NoPair { error } => {
            format!("no vertex and fragment shader pair was found: {error}")
        }
        NotGraded::DoesNotCompile { errors } => format!(
            "the shaders do not compile and link: {errors} error(s), each shown below at its line"
        ),
        NotGraded::CannotDraw { error } => {
            format!("the shaders compile but cannot be drawn: {error}")
        }
        NotGraded::SceneCannotBeDrawn { scene, error } => {
            format!("scene {scene} cannot be drawn with these shaders: {error}")
        }
        NotGraded::LoopDoesNotEnd { scene, stage, budget, place: Some(place) } => format!(
            "In scene {scene}, your {stage} shader did not finish within {budget} operations: the \
             loop at {place} does not end (or runs far too long). Check that every loop ends."
        ),
        NotGraded::LoopDoesNotEnd { scene, stage, budget, place: None } => format!(
            "In scene {scene}, your {stage} shader did not finish within {budget} operations: a \
             loop does not end (or runs far too long). Check that every loop ends."
        ),
        NotGraded::Timeout { seconds } => format!(
            "Grading stopped after {seconds} s, the time limit: a shader probably loops forever \
             (or for far too long). Check that every loop in your shaders ends."
        ),
        NotGraded::Crashed { what, limit: Some(limit) } => format!(
            "The grader crashed while running your shaders: {what}; {limit}. Look for something \
             in your shaders that needs far more memory or time than the lecture's program."
        ),
        NotGraded::Crashed { what, limit: None } => format!(
            "The grader crashed while running your shaders: {what}. This is usually a graphics \
             driver crash, not a mistake the rubric knows; tell your instructor."
        ),
        NotGraded::InternalError { what } => format!(
            "The grader failed on this submission (internal error: {what}). This is not a \
             mistake in your shaders; tell your instructor."
        ),
        NotGraded::InvalidName => "The submission's file name is not valid UTF-8, so it could \
                                   not be graded; rename it."
            .to_owned(),
        NotGraded::PastDeadline { seconds } => format!(
            "Grading stopped at its deadline of {seconds} s before your shaders were compiled: \
             the grading machine may be very busy, or something in your submission takes far \
             too long to read; tell your instructor if this happens again."
        ),
    }
}

/// What a mistake is, and where in the lecture the right formula is, for a student.
pub fn mistake_message(id: MistakeId) -> &'static str {
    match id {
        MistakeId::NoDiffuseClamp => {
            "the diffuse term uses l.n without clamping it at zero, so the side facing away \
             from the light gets negative light (darker than ambient alone): use \
             max(dot(L, N), 0.0), as in the lecture's I_d = k_d L_d max(l.n, 0)"
        }
        MistakeId::DiffuseTwoSided => {
            "the diffuse term uses the absolute value of l.n, so the side facing away from the \
             light is lit as if it faced it: use max(dot(L, N), 0.0)"
        }
        MistakeId::HalfLambert => {
            "the diffuse term remaps l.n to (l.n + 1) / 2 (\"half Lambert\"), so the side \
             facing away from the light is still lit: the lecture uses max(l.n, 0)"
        }
        MistakeId::AttenuationOnAmbient => {
            "the attenuation 1/(a + b d + c d^2) is applied to the ambient term too; the \
             lecture divides only the diffuse (and specular) term: I_d = k_d L_d (l.n) / (a + b d + c d^2)"
        }
        MistakeId::AttenuationMissing => {
            "the diffuse term is not divided by the attenuation a + b d + c d^2, so the light \
             does not fade with distance (lecture: Modeling Diffuse Reflection (3))"
        }
        MistakeId::AttenuationWrongFormula => {
            "the attenuation is not 1/(a + b d + c d^2) with a, b, c = light_att.x, .y, .z and d \
             the distance from the light to the vertex: check each term, the square on d included"
        }
        MistakeId::DistanceInModelSpace => {
            "d, the distance to the light, is measured from the untransformed vertex; measure it \
             from the transformed position, where the light is"
        }
        MistakeId::LightInModelSpace => {
            "the light vector l is computed from the untransformed vertex; compute it from the \
             transformed position: l = (q - p) / |q - p|"
        }
        MistakeId::LightTransformed => {
            "the light position is moved by the model's transform; the light is given where it \
             is, so use it as it is"
        }
        MistakeId::Headlight => {
            "the light vector points from the surface to the eye instead of to the light: \
             l = (q - p) / |q - p| with q the light's position"
        }
        MistakeId::LightVectorReversed => {
            "the light vector points from the light to the surface; l must point from the \
             surface to the light: l = (q - p) / |q - p| (lecture: Phong Reflection Model Vectors)"
        }
        MistakeId::LightVectorNotNormalized => {
            "the light vector is not normalized before l.n, so the diffuse term grows with the \
             distance to the light: use L = normalize(light_position.xyz - p)"
        }
        MistakeId::NormalNotNormalized => {
            "the transformed normal is not normalized before l.n, so the diffuse term is scaled \
             by the normal's length: use N = normalize(vNormal.xyz) (the lecture uses unit l and n)"
        }
        MistakeId::WrongNormalMatrix => {
            "normals are transformed by the model matrix itself; under a non-uniform scale they \
             must be transformed by transpose(inverse(M)) (lecture: Modeling Diffuse Reflection (4))"
        }
        MistakeId::TransformOrder => {
            "the transforms are applied in the wrong order: the lecture computes \
             uscale * utranslate * aPosition (translate first, then scale)"
        }
        MistakeId::TransformMissing => {
            "a transform is missing: the lecture draws uscale * utranslate * aPosition"
        }
        MistakeId::MissingAmbient => {
            "the ambient term k_a L_a is missing: the side away from the light is black instead \
             of ambient (lecture: Modeling Ambient Reflection)"
        }
        MistakeId::MissingDiffuse => {
            "the diffuse term k_d L_d max(l.n, 0) is missing: the model has one flat ambient colour"
        }
        MistakeId::WrongLightTerm => {
            "the ambient and diffuse terms use each other's light or material values: ambient is \
             k_a L_a, diffuse k_d L_d max(l.n, 0)"
        }
        MistakeId::MissingMaterialTerm => {
            "a material term is missing: ambient is k_a L_a and diffuse k_d L_d max(l.n, 0), \
             each with its material coefficient"
        }
        MistakeId::ChannelMixup => {
            "the colour channels are mixed up: each product k L is taken per channel, red with \
             red, green with green, blue with blue"
        }
        MistakeId::GammaApplied => {
            "the colour is gamma-corrected; the lecture's program writes the linear colour"
        }
        MistakeId::ConstantColor => {
            "the colour does not depend on the light: the shader outputs a material colour \
             instead of k_a L_a + k_d L_d max(l.n, 0) / (a + b d + c d^2)"
        }
        MistakeId::NothingDrawn => "nothing of the model is drawn in any scene",
        MistakeId::NanOutput => {
            "the shader produces NaN or infinite colours (a division by zero or the normalization of a \
             zero vector): check every division and normalize()"
        }
        MistakeId::FlatShading => {
            "each triangle has one colour (flat shading), so the teapot looks faceted: let the \
             vertex colours be interpolated (no `flat` qualifier), as the lecture's smooth shading does"
        }
    }
}

/// A note about how the program was run.
pub fn note_message(note: &Note) -> String {
    match note {
        Note::UnfedAttribute { name } => format!(
            "attribute `{name}` is neither a position nor a normal, so it reads (0, 0, 0, 1)"
        ),
        Note::UniformNeverSet { name } => format!(
            "uniform `{name}` is not set by any of the rubric's scenes, so it is zero (or its initializer)"
        ),
        Note::UniformTruncated { name, glsl_type, declared, given } => format!(
            "uniform `{name}` is `{glsl_type}` in your shader, so it gets the first {declared} of the scene's {given} numbers"
        ),
        Note::DrawnOnGpu { reason } => {
            format!("drawn on the GPU backend, since {reason}")
        }
    }
}

/// A stability note (`probe::stability`) as a diagnostic: at the student's line when the trace
/// found the first NaN or infinity there.
fn unstable_result(unstable: &crate::probe::stability::Unstable) -> DiagnosticResult {
    let colour = |rgb: &Option<[f64; 3]>| {
        rgb.map_or_else(
            || "nothing (it discards the fragment)".to_owned(),
            |[r, g, b]| {
                let number =
                    |x: f64| if x.abs() >= 1e4 { format!("{x:.2e}") } else { format!("{x:.3}") };
                format!("({})", [r, g, b].map(number).join(", "))
            },
        )
    };
    let cause = unstable.non_finite.as_ref().map_or_else(String::new, |found| {
        format!(" ({} line {} computes {})", found.file, found.line, found.operation)
    });
    let message = format!(
        "stability, not a deduction: at an input far outside the course's ({}), your program \
         gives the colour {}{cause} in f32, as the GPU computes (and {} in f64), where the \
         lecture's program gives {}; the window shows colours clamped to [0, 1]",
        unstable.inputs,
        colour(&unstable.got),
        colour(&unstable.got_f64),
        colour(&Some(unstable.lecture)),
    );
    let mut result = note_result(message);
    if let Some(found) = &unstable.non_finite {
        result.file = found.file.clone();
        result.line = found.line;
        result.column = 1;
    }
    result
}

/// A note as the JSON's diagnostics hold it: no file, no line.
pub fn note_result(message: String) -> DiagnosticResult {
    DiagnosticResult {
        severity: Severity::Note,
        file: String::new(),
        line: 0,
        column: 0,
        message,
        rendered: String::new(),
    }
}
