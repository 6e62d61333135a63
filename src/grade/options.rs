//! How a [`Grader`](super::Grader) grades: the rubric, the shaders to pick, and the
//! speed-accuracy preset ([`Quality`]) with what each preset renders and writes.
//!
//! Tests: `tests/grade.rs` and `tests/bench.rs` (the presets).

use crate::scene::rubric::Rubric;

/// What grading needs to know besides the submission. Set once, when the [`Grader`] is made;
/// what differs per submission is an argument of [`Grader::grade`].
///
/// [`Grader`]: super::Grader
/// [`Grader::grade`]: super::Grader::grade
#[derive(Debug, Clone)]
pub struct GradeOptions {
    pub rubric: Rubric,
    /// The vertex and fragment shaders to grade, by name, when a program has several.
    pub vertex_name: Option<String>,
    pub fragment_name: Option<String>,
    pub quality: Quality,
    /// Also render the unclamped float image of every scene (the viewer's pixel probe shows
    /// it); grading itself needs only the non-finite flags that come with the coverage.
    pub float_image: bool,
    /// `--bind NAME=ROLE`: the instructor's bindings for one run, before the rubric's [bind].
    pub bind: std::collections::BTreeMap<String, String>,
    /// `--backend`: which renderer draws (DESIGN.md's Backends).
    pub backend: crate::render::BackendChoice,
    /// Probe the student's pipeline (`probe`) and judge by what it computes as well as by the
    /// pictures. On by default; off, grading is by the pictures alone (the calibration of the
    /// image thresholds, `tests/thresholds.rs`, is measured so).
    pub probes: bool,
    /// How many threads the CPU backend draws a submission's scenes on (`None`: the CPUs).
    pub threads: Option<usize>,
}

impl GradeOptions {
    pub fn new(rubric: Rubric) -> GradeOptions {
        GradeOptions {
            rubric,
            vertex_name: None,
            fragment_name: None,
            quality: Quality::Standard,
            float_image: false,
            bind: std::collections::BTreeMap::new(),
            backend: crate::render::BackendChoice::default(),
            probes: true,
            threads: None,
        }
    }
}

/// The speed-accuracy presets (`--quality`). What each costs and how often its verdict differs
/// from `exact` is measured by `shadegrade bench` (README).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "snake_case")]
pub enum Quality {
    /// Half the scene's resolution (250 x 250 for HW#22), one sample per pixel, plain
    /// per-pixel difference images.
    Fast,
    /// The scene's resolution, one sample per pixel; FLIP difference images for the scenes that
    /// do not match the reference, plain ones for those that do.
    #[default]
    Standard,
    /// The scene's resolution with 4x multisampling for the 8-bit images, FLIP difference
    /// images for every scene.
    Exact,
}

/// Which difference images a preset writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlipImages {
    /// Plain per-pixel differences everywhere.
    None,
    /// FLIP for the scenes that do not match the reference (where a student needs to see what
    /// looks different), plain for the rest.
    Mismatched,
    /// FLIP for every scene.
    All,
}

impl Quality {
    /// Samples per pixel for the 8-bit images.
    pub fn samples(self) -> u32 {
        if self == Quality::Exact { 4 } else { 1 }
    }

    /// The resolution a scene is rendered at.
    pub fn resolution(self, scene: [u32; 2]) -> [u32; 2] {
        match self {
            Quality::Fast => scene.map(|side| (side / 2).max(16)),
            Quality::Standard | Quality::Exact => scene,
        }
    }

    /// Difference images by FLIP (perceptual; about 0.1 s for a 500 x 500 image, 0.05 s over
    /// the teapot's bounds) or by plain per-pixel difference (under a millisecond).
    pub fn flip_images(self) -> FlipImages {
        match self {
            Quality::Fast => FlipImages::None,
            Quality::Standard => FlipImages::Mismatched,
            Quality::Exact => FlipImages::All,
        }
    }
}
