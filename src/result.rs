//! The result model of grading: what `check --json`, `grade --json`, `results.json`, the CSV,
//! the HTML report and the Gradescope file are all made from. Field names are the JSON
//! contract of DESIGN.md; reports only serialize these types, they never compute.
//!
//! The ids are types: [`CheckId`] and [`MistakeId`] are enums whose serde names are the
//! contract's strings, so code decides by matching on them, never by reading a message. This
//! module sits below everything that produces or reads a result (the rubric, the checks,
//! grading, the reports) and depends on none of them.
//!
//! Tests: `tests/grade.rs` and `tests/report.rs`.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::diag::Severity;

/// What happened to one submission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Shaders were found, compiled and rendered; the checks decided the score.
    Graded,
    /// Shaders were found but do not compile or link.
    CompileError,
    /// No vertex and fragment shader pair was found.
    NoShaders,
    /// Grading took longer than the time limit (an endless loop in a shader).
    Timeout,
    /// The grading worker died (a driver crash).
    Crashed,
    /// The submission cannot be read (not a file or folder, unreadable).
    InvalidInput,
}

/// A check of DESIGN.md's table, as rubrics name it and the JSON spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckId {
    Compile,
    Visibility,
    Ambient,
    Diffuse,
    Attenuation,
    Naturalness,
    /// Not a rubric check: the one check of a submission that could not be graded to the end
    /// under a rubric that has no checks at all.
    Grading,
}

impl CheckId {
    /// The checks a rubric may name, in DESIGN.md's order.
    pub const RUBRIC: [CheckId; 6] = [
        CheckId::Compile,
        CheckId::Visibility,
        CheckId::Ambient,
        CheckId::Diffuse,
        CheckId::Attenuation,
        CheckId::Naturalness,
    ];

    /// The id as the contract spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            CheckId::Compile => "compile",
            CheckId::Visibility => "visibility",
            CheckId::Ambient => "ambient",
            CheckId::Diffuse => "diffuse",
            CheckId::Attenuation => "attenuation",
            CheckId::Naturalness => "naturalness",
            CheckId::Grading => "grading",
        }
    }

    /// The rubric check spelled `text`, if there is one.
    pub fn from_name(text: &str) -> Option<CheckId> {
        CheckId::RUBRIC.into_iter().find(|id| id.as_str() == text)
    }
}

impl std::fmt::Display for CheckId {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str(self.as_str())
    }
}

/// A mistake of DESIGN.md's catalogue. The ids are stable; messages are for people and live
/// with the other sentences, in `report::words`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MistakeId {
    NoDiffuseClamp,
    DiffuseTwoSided,
    HalfLambert,
    AttenuationOnAmbient,
    AttenuationMissing,
    AttenuationWrongFormula,
    DistanceInModelSpace,
    LightInModelSpace,
    LightTransformed,
    Headlight,
    LightVectorReversed,
    LightVectorNotNormalized,
    NormalNotNormalized,
    WrongNormalMatrix,
    TransformOrder,
    TransformMissing,
    MissingAmbient,
    MissingDiffuse,
    WrongLightTerm,
    MissingMaterialTerm,
    ChannelMixup,
    GammaApplied,
    ConstantColor,
    NothingDrawn,
    NanOutput,
    FlatShading,
}

impl MistakeId {
    /// Every id of DESIGN.md's catalogue, in its order.
    pub const ALL: [MistakeId; 26] = [
        MistakeId::NoDiffuseClamp,
        MistakeId::DiffuseTwoSided,
        MistakeId::HalfLambert,
        MistakeId::AttenuationOnAmbient,
        MistakeId::AttenuationMissing,
        MistakeId::AttenuationWrongFormula,
        MistakeId::DistanceInModelSpace,
        MistakeId::LightInModelSpace,
        MistakeId::LightTransformed,
        MistakeId::Headlight,
        MistakeId::LightVectorReversed,
        MistakeId::LightVectorNotNormalized,
        MistakeId::NormalNotNormalized,
        MistakeId::WrongNormalMatrix,
        MistakeId::TransformOrder,
        MistakeId::TransformMissing,
        MistakeId::MissingAmbient,
        MistakeId::MissingDiffuse,
        MistakeId::WrongLightTerm,
        MistakeId::MissingMaterialTerm,
        MistakeId::ChannelMixup,
        MistakeId::GammaApplied,
        MistakeId::ConstantColor,
        MistakeId::NothingDrawn,
        MistakeId::NanOutput,
        MistakeId::FlatShading,
    ];

    /// The mistake spelled `text`, if there is one.
    pub fn from_name(text: &str) -> Option<MistakeId> {
        MistakeId::ALL.into_iter().find(|id| id.as_str() == text)
    }

    /// The id as the contract spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            MistakeId::NoDiffuseClamp => "no_diffuse_clamp",
            MistakeId::DiffuseTwoSided => "diffuse_two_sided",
            MistakeId::HalfLambert => "half_lambert",
            MistakeId::AttenuationOnAmbient => "attenuation_on_ambient",
            MistakeId::AttenuationMissing => "attenuation_missing",
            MistakeId::AttenuationWrongFormula => "attenuation_wrong_formula",
            MistakeId::DistanceInModelSpace => "distance_in_model_space",
            MistakeId::LightInModelSpace => "light_in_model_space",
            MistakeId::LightTransformed => "light_transformed",
            MistakeId::Headlight => "headlight",
            MistakeId::LightVectorReversed => "light_vector_reversed",
            MistakeId::LightVectorNotNormalized => "light_vector_not_normalized",
            MistakeId::NormalNotNormalized => "normal_not_normalized",
            MistakeId::WrongNormalMatrix => "wrong_normal_matrix",
            MistakeId::TransformOrder => "transform_order",
            MistakeId::TransformMissing => "transform_missing",
            MistakeId::MissingAmbient => "missing_ambient",
            MistakeId::MissingDiffuse => "missing_diffuse",
            MistakeId::WrongLightTerm => "wrong_light_term",
            MistakeId::MissingMaterialTerm => "missing_material_term",
            MistakeId::ChannelMixup => "channel_mixup",
            MistakeId::GammaApplied => "gamma_applied",
            MistakeId::ConstantColor => "constant_color",
            MistakeId::NothingDrawn => "nothing_drawn",
            MistakeId::NanOutput => "nan_output",
            MistakeId::FlatShading => "flat_shading",
        }
    }

    /// The check this mistake makes fail, for showing it under that check: the one place that
    /// says so (the catalogue and the reports read it here).
    pub fn check(self) -> CheckId {
        match self {
            MistakeId::NoDiffuseClamp
            | MistakeId::DiffuseTwoSided
            | MistakeId::HalfLambert
            | MistakeId::LightVectorReversed
            | MistakeId::LightVectorNotNormalized
            | MistakeId::NormalNotNormalized
            | MistakeId::WrongNormalMatrix
            | MistakeId::Headlight
            | MistakeId::LightInModelSpace
            | MistakeId::LightTransformed
            | MistakeId::MissingDiffuse
            | MistakeId::WrongLightTerm
            | MistakeId::MissingMaterialTerm
            | MistakeId::ChannelMixup
            | MistakeId::GammaApplied
            | MistakeId::ConstantColor => CheckId::Diffuse,
            MistakeId::AttenuationOnAmbient
            | MistakeId::AttenuationMissing
            | MistakeId::AttenuationWrongFormula
            | MistakeId::DistanceInModelSpace => CheckId::Attenuation,
            MistakeId::MissingAmbient => CheckId::Ambient,
            MistakeId::TransformOrder | MistakeId::TransformMissing | MistakeId::NothingDrawn => {
                CheckId::Visibility
            }
            MistakeId::NanOutput | MistakeId::FlatShading => CheckId::Naturalness,
        }
    }
}

impl std::fmt::Display for MistakeId {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str(self.as_str())
    }
}

/// One check's verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    pub id: CheckId,
    pub score: f64,
    pub max_score: f64,
    pub passed: bool,
    /// One or two sentences a student understands.
    pub message: String,
    /// The rubric scenes in which this check failed, in the rubric's order (empty when it
    /// passed, or when what failed is not a scene: the student's own values, a law's probe).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failed_scenes: Vec<String>,
    /// Where the probes of the student's program show its quantity wrong (or its NaN).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<EvidenceResult>,
    /// When a student sees this check on Gradescope (the rubric's `visibility`); written only
    /// when it is not `visible`.
    #[serde(default, skip_serializing_if = "Visibility::is_visible")]
    pub visibility: Visibility,
}

/// When Gradescope shows a student a check (its test case `visibility`): `visible` at once,
/// `after_due_date`, `after_published` (once the instructor publishes grades), or `hidden`
/// (instructors only). A rubric's check sets it; every other output shows every check.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Visibility {
    #[default]
    Visible,
    AfterDueDate,
    AfterPublished,
    Hidden,
}

impl Visibility {
    pub fn is_visible(&self) -> bool {
        *self == Visibility::Visible
    }

    /// Gradescope's word for it.
    pub fn as_str(self) -> &'static str {
        match self {
            Visibility::Visible => "visible",
            Visibility::AfterDueDate => "after_due_date",
            Visibility::AfterPublished => "after_published",
            Visibility::Hidden => "hidden",
        }
    }
}

/// One probe that shows a wrong quantity (DESIGN.md, Checks: evidence): the inputs (the roles'
/// values and a point of the model, model space), the colour the lecture's formula gives and
/// the student's (RGB, as the window shows them), and the student's file and line where the
/// trace singles it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvidenceResult {
    pub probe: String,
    pub inputs: std::collections::BTreeMap<String, Vec<f64>>,
    pub expected: Vec<f64>,
    /// `None`: the fragment was discarded.
    pub got: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
    /// The student's expression on that line where the quantity leaves the lecture's formula
    /// (absent for a NaN's line).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expression: Option<String>,
}

/// A quantity of the student's program measured along one input, beside the lecture's
/// (`diffuse` against `l.n`, `attenuation` against `d`): `[x, lecture, student]` per point,
/// the student's `null` where nothing could be read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveResult {
    pub quantity: String,
    pub input: String,
    /// The lecture's formula along the curve, in words.
    pub formula: String,
    pub points: Vec<(f64, f64, Option<f64>)>,
}

/// A mistake from the catalogue that explains the student's images.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MistakeResult {
    pub id: MistakeId,
    /// What the mistake is and where in the lecture the right formula is.
    pub message: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<EvidenceResult>,
}

/// A diagnostic as JSON shows it (DESIGN.md: severity, file, line, column, message).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticResult {
    pub severity: Severity,
    pub file: String,
    pub line: u32,
    pub column: u32,
    pub message: String,
    /// The diagnostic rendered with the student's source line, as a terminal shows it.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub rendered: String,
}

/// The images of one scene, relative to the submission's output folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneImages {
    pub scene: String,
    pub student: String,
    pub reference: String,
    pub difference: String,
    /// What the difference image and its mean measure.
    pub difference_metric: DifferenceMetric,
    /// Mean of the difference map over the whole image, from 0 (identical) to 1.
    pub difference_mean: f64,
}

/// How a scene's difference image was made (the preset decides, see `Quality`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DifferenceMetric {
    /// NVIDIA's FLIP, a perceptual difference (magma colours: black none, yellow most).
    Flip,
    /// The largest RGB channel difference per pixel, as grey (white is 255 steps).
    Absolute,
}

/// One role bound to a name of the student's program other than the lecture's.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct BindingResult {
    /// The rubric's (or a derived) role, such as `light_position`.
    pub role: String,
    /// The student's uniform, struct member or attribute.
    pub name: String,
    /// What it was read as and why, in a sentence ("your `uLightPos` was read as the light's
    /// position: your program sets it from `light_pos` (main.c line 41)").
    pub evidence: String,
}

/// Everything about one graded submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubmissionResult {
    /// The entry's name in the class folder (a student id), or the file name.
    pub id: String,
    pub path: PathBuf,
    pub status: Status,
    pub score: f64,
    pub max_score: f64,
    pub checks: Vec<CheckResult>,
    pub mistakes: Vec<MistakeResult>,
    pub diagnostics: Vec<DiagnosticResult>,
    /// The roles read from names other than the lecture's (DESIGN.md's Roles), and why.
    #[serde(default)]
    pub bindings: Vec<BindingResult>,
    /// Why the instructor should look at this submission (a role nothing could be read as,
    /// two readings with equal evidence). A flag, not a status: it never changes the score.
    #[serde(default)]
    pub review: Vec<String>,
    /// The rendered scenes, when images were written.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub images: Vec<SceneImages>,
    /// The student's measured curves beside the lecture's, when the probes ran.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<CurveResult>,
    /// Which shaders were graded, and why those.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub pair: String,
    /// Wall time spent on this submission, in seconds (the only field that varies between
    /// two runs of the same submission).
    #[serde(default)]
    pub seconds: f64,
    /// What graded it: the tool's version, the rubric and its hash, the backend and the
    /// renderer (`None` in a document written before shadegrade recorded it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
    /// The student behind the submission, from `grade --roster`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub student: Option<StudentResult>,
    /// The instructor's override of the score (`grade --overrides`): `score` above is then the
    /// override's, and the score the checks add up to is its `computed_score`.
    #[serde(default, rename = "override", skip_serializing_if = "Option::is_none")]
    pub overridden: Option<OverrideResult>,
}

impl SubmissionResult {
    /// The score the checks gave, before any override.
    pub fn computed_score(&self) -> f64 {
        self.overridden.as_ref().map_or(self.score, |overridden| overridden.computed_score)
    }
}

/// Where a result comes from, so that two runs can be told apart and a grade traced to what
/// made it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// shadegrade's version (Cargo's package version).
    pub version: String,
    /// The rubric's name (`hw22`).
    pub rubric: String,
    /// `fnv1a64:` and 16 hex digits: FNV-1a over the rubric's canonical text and the bytes of
    /// the model files it names (`batch::rubric_hash`), so that the same rubric gives the same
    /// hash wherever it is read from and however it is formatted, and any change of a value
    /// gives another.
    pub rubric_hash: String,
    /// The backend asked for: `gpu`, `cpu` or `auto` (`--backend`).
    pub backend: String,
    /// The adapter or backend that rendered, as `renderer` at the top of the document.
    pub renderer: String,
}

impl Provenance {
    /// This version of shadegrade's provenance for a rubric, a backend and a renderer.
    pub fn new(rubric: &str, rubric_hash: &str, backend: &str, renderer: String) -> Provenance {
        Provenance {
            version: env!("CARGO_PKG_VERSION").to_owned(),
            rubric: rubric.to_owned(),
            rubric_hash: rubric_hash.to_owned(),
            backend: backend.to_owned(),
            renderer,
        }
    }
}

/// A student of the roster (`grade --roster`): the row that matched a submission.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StudentResult {
    /// The roster's `submission` column (the submission id or its prefix before `_`).
    pub submission: String,
    pub student_id: String,
    pub name: String,
}

/// An instructor's override of one submission's score (`grade --overrides`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OverrideResult {
    /// The score the checks gave.
    pub computed_score: f64,
    /// The score given: the computed score plus `add`, or the score the override sets,
    /// clamped to [0, max_score].
    pub score: f64,
    /// Why, in the instructor's words.
    pub reason: String,
    /// Who decided it, when the override says.
    #[serde(default)]
    pub by: Option<String>,
    /// What the override file says: `add` points, or `score` set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub add: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub set: Option<f64>,
}

/// The roster's view of a class (`grade --roster`): what did not match.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RosterResult {
    /// The roster file's name.
    pub file: String,
    /// Submissions no roster row matched, by id.
    pub unmatched_submissions: Vec<String>,
    /// Roster rows that matched no submission (students who handed in nothing).
    pub unmatched_rows: Vec<StudentResult>,
}

/// How a class changed against an earlier run (`grade --compare OLD_OUT`, `OUT/changes.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChangesResult {
    pub tool: String,
    pub version: String,
    /// The earlier output folder, as given.
    pub old: String,
    /// What graded differently, said once: the rubric, the version, the backend, the renderer.
    pub provenance: Vec<ProvenanceChange>,
    /// The students whose status, score, named mistakes or checks changed, and those in one
    /// run only, in this run's order (those only in the earlier run last).
    pub students: Vec<StudentChange>,
    /// Students in both runs with nothing changed.
    pub unchanged: usize,
}

/// One part of the provenance that differs between the two runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProvenanceChange {
    pub what: ProvenanceField,
    /// As the earlier run recorded it (empty: not recorded, an older shadegrade wrote it).
    pub old: String,
    pub new: String,
}

/// Which part of the provenance changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProvenanceField {
    /// The rubric's name or hash.
    Rubric,
    Version,
    Backend,
    Renderer,
}

/// One student's change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudentChange {
    pub id: String,
    pub change: ChangeKind,
    /// The student in the earlier run (`None`: new).
    pub old: Option<Standing>,
    /// The student in this run (`None`: missing).
    pub new: Option<Standing>,
    /// The checks whose verdict or points changed (for a student in both runs).
    pub checks: Vec<CheckChange>,
    pub mistakes_added: Vec<MistakeId>,
    pub mistakes_removed: Vec<MistakeId>,
}

/// Whether a student changed, or is in one run only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeKind {
    Changed,
    /// Only in this run.
    New,
    /// Only in the earlier run.
    Missing,
}

/// A student's result in one run, as a comparison needs it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Standing {
    pub status: Status,
    /// The final score (an override's, when there is one).
    pub score: f64,
    /// The score the checks gave.
    pub computed_score: f64,
    pub max_score: f64,
    /// Whether an override set `score`.
    pub overridden: bool,
    pub mistakes: Vec<MistakeId>,
}

/// One check of a student that changed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckChange {
    pub id: CheckId,
    /// `None`: the check was not run in that run (a compile error runs fewer).
    pub old: Option<CheckStanding>,
    pub new: Option<CheckStanding>,
}

/// One check's verdict in one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CheckStanding {
    pub passed: bool,
    pub score: f64,
    pub max_score: f64,
}

/// The document `check --json` and `grade --json` print, and `results.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchResult {
    pub tool: String,
    pub version: String,
    pub rubric: String,
    pub max_score: f64,
    /// The adapter or backend that rendered; in a batch whose workers did not all get the
    /// same, each of them, separated by `; `.
    pub renderer: String,
    /// The rubric's hash, as [`Provenance::rubric_hash`] (empty in a document written before
    /// shadegrade recorded it).
    #[serde(default)]
    pub rubric_hash: String,
    /// The backend asked for, as [`Provenance::backend`].
    #[serde(default)]
    pub backend: String,
    pub submissions: Vec<SubmissionResult>,
    /// What the roster did not match, when `grade --roster` gave one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roster: Option<RosterResult>,
    /// Which part of the class this is, in a run with `grade --shard K/N` (`merge` reads it;
    /// the merged document has none, as a class graded at once).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardResult>,
}

/// One shard of a class: shard `index` of `count` (1-based), which holds the submissions at
/// positions `first..first + its submissions` of the class's `class_size`, in the class's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardResult {
    pub index: usize,
    pub count: usize,
    pub class_size: usize,
    pub first: usize,
}

impl BatchResult {
    /// The document for `submissions` graded as `provenance` says (its renderer: every
    /// renderer of the batch) under a rubric worth `max_score`: the one place that fills in the
    /// tool's name.
    pub fn new(
        provenance: Provenance,
        max_score: f64,
        submissions: Vec<SubmissionResult>,
    ) -> BatchResult {
        BatchResult {
            tool: "shadegrade".to_owned(),
            version: provenance.version,
            rubric: provenance.rubric,
            max_score,
            renderer: provenance.renderer,
            rubric_hash: provenance.rubric_hash,
            backend: provenance.backend,
            submissions,
            roster: None,
            shard: None,
        }
    }

    /// Exit code of DESIGN.md: 0 when every graded submission got full marks, 1 when some lost
    /// points (or could not be graded).
    pub fn exit_code(&self) -> u8 {
        let all_full = self.submissions.iter().all(|submission| {
            submission.status == Status::Graded && submission.score >= submission.max_score - 1e-9
        });
        if all_full { 0 } else { 1 }
    }
}
