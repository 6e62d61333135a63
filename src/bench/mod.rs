//! `shadegrade bench`: what each quality preset costs and how often its verdict differs from
//! `exact`, where the time of one submission goes, how the cost grows (resolution, mesh size,
//! class size with workers), and how shadegrade compares with the peer it replaces: a grader
//! script that runs one real-OpenGL C process per scene image (`tests/gl/glrender.c`).
//!
//! [`run`] measures and returns a [`BenchReport`] (serde); [`to_text`] formats it as terminal
//! tables and [`plot_svg`] draws it. Times are wall-clock seconds on this machine, medians over
//! the repetitions; nothing here asserts a speed. Verdicts are deterministic, timings are not.
//!
//! Every preset grades the class as a `grade --out` worker would: one [`Grader`] per preset
//! (its start-up timed apart), images and difference images written to a scratch folder.
//!
//! Tests: `tests/bench.rs` (the small setting, for completeness and consistency);
//! micro-benchmarks of the hot functions: `benches/hot.rs`.

mod borderline;
mod growth;
mod peer;
mod plot;
mod text;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::grade::{GradeError, GradeOptions, Grader, Quality, StageTimes, SubmissionResult};
use crate::render::{BackendChoice, RenderError, Renderer};
use crate::scene::rubric::Rubric;

pub use plot::plot_svg;
pub use text::to_text;

/// What to measure.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// The class: each entry of this folder is one submission (default `submissions`).
    pub submissions: PathBuf,
    /// The presets to time; `exact` is always measured too, as the baseline of agreement.
    pub presets: Vec<Quality>,
    /// The CI setting: fewer sizes and one repetition.
    pub small: bool,
    /// Time the peer (one real-OpenGL process per scene image) against shadegrade.
    pub peer: bool,
    /// The shadegrade executable the batch's workers run (class size with jobs); `None` is
    /// this executable, which must then be shadegrade itself (a test names the binary here).
    pub worker_program: Option<PathBuf>,
    /// Which renderer grades and draws (`--backend`). The CPU backend draws no 4x MSAA, so
    /// `cpu` measures what `auto` does: `exact`'s multisampled images on the GPU backend,
    /// everything else on the CPU.
    pub backend: BackendChoice,
}

impl Default for BenchOptions {
    fn default() -> BenchOptions {
        BenchOptions {
            submissions: PathBuf::from("submissions"),
            presets: vec![Quality::Fast, Quality::Standard, Quality::Exact],
            small: false,
            peer: true,
            worker_program: None,
            backend: BackendChoice::default(),
        }
    }
}

/// Why the bench cannot run at all. Parts that cannot be measured on this machine (the peer
/// without gcc, the batch without the shadegrade executable) are not errors: the report says
/// why they were skipped.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The submissions folder cannot be listed.
    #[error("cannot read the submissions folder {path}: {source}")]
    Submissions { path: PathBuf, source: std::io::Error },
    /// The submissions folder has no entry.
    #[error("the submissions folder {0} is empty")]
    NoSubmissions(PathBuf),
    /// A grader cannot be built (no adapter, the reference does not render).
    #[error(transparent)]
    Grade(#[from] GradeError),
    /// The growth measurements cannot render.
    #[error("cannot render for the growth measurements: {0}")]
    Render(#[from] RenderError),
    /// A rubric scene's model cannot be read.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// The scratch folder (images, the peer's files) cannot be written.
    #[error("cannot write the scratch folder {path}: {source}")]
    Scratch { path: PathBuf, source: std::io::Error },
}

/// Everything one run measured.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub tool: String,
    pub version: String,
    /// `release` or `debug`: debug builds check images several times slower (rendering itself
    /// runs in Mesa at the same speed).
    pub build: String,
    pub machine: Machine,
    pub small: bool,
    /// The submissions' ids, in the order graded.
    pub submissions: Vec<String>,
    /// How many times the class was graded per preset (the per-submission times are medians).
    pub repetitions: usize,
    /// One per preset, in the order asked, `exact` last if it was not asked for.
    pub presets: Vec<PresetReport>,
    pub resolution_growth: Vec<ResolutionPoint>,
    pub mesh_growth: Vec<MeshPoint>,
    pub class_growth: ClassGrowth,
    pub peer: PeerReport,
}

/// The machine the numbers come from.
#[derive(Debug, Clone, Serialize)]
pub struct Machine {
    /// The CPU model, from `/proc/cpuinfo`.
    pub cpu: String,
    /// The cores this process may use.
    pub cores: usize,
    /// The wgpu adapter that rendered.
    pub adapter: String,
}

/// One preset over the class.
#[derive(Debug, Clone, Serialize)]
pub struct PresetReport {
    pub preset: Quality,
    /// The resolution and samples of the rubric's first scene under this preset.
    pub resolution: [u32; 2],
    pub samples: u32,
    /// Which difference images are FLIP (the others are plain per-pixel differences).
    pub flip_images: crate::grade::FlipImages,
    /// Building the grader: device, reference images of every scene.
    pub startup_seconds: f64,
    /// The first pass over the class, which also renders the catalogue's variants once (the
    /// first time diagnosis needs them).
    pub first_pass_seconds: f64,
    /// One pass over the class, the median pass.
    pub class_seconds: f64,
    /// Per submission: the median over submissions of their median over passes.
    pub median_seconds: f64,
    /// Per submission: the mean of their medians over passes.
    pub mean_seconds: f64,
    /// Per submission without writing images (the median pass's time less its images stage):
    /// the verdict alone, as `check` without `--out` pays it.
    pub median_verdict_seconds: f64,
    /// Stage times summed over the class (each submission's median pass).
    pub stages: StageTimes,
    /// The rest of the submissions' time, summed: what [`Grader::grade`] spent outside the
    /// stages [`StageTimes`] reports.
    pub outside_stages_seconds: f64,
    pub submissions: Vec<SubmissionTiming>,
    /// Fraction of check verdicts (passed or not, per check per submission) that differ from
    /// `exact` (0 for `exact` itself).
    pub verdicts_differ: f64,
    /// Fraction of submissions whose score differs from `exact`.
    pub scores_differ: f64,
    /// Fraction of submissions whose named mistake differs from `exact`.
    pub mistakes_differ: f64,
    /// Each difference from `exact`, for people.
    pub disagreements: Vec<Disagreement>,
    /// The same three fractions and list over the borderline set (`bench::borderline`: the
    /// reference with small graded errors, some near the thresholds), graded once.
    pub borderline_verdicts_differ: f64,
    pub borderline_scores_differ: f64,
    pub borderline_mistakes_differ: f64,
    pub borderline_disagreements: Vec<Disagreement>,
    /// Each borderline submission's id and score under this preset.
    pub borderline_scores: Vec<(String, f64)>,
    /// Submissions whose verdicts changed between passes of this preset (should be none).
    pub unstable: Vec<String>,
}

/// One submission under one preset.
#[derive(Debug, Clone, Serialize)]
pub struct SubmissionTiming {
    pub id: String,
    pub status: crate::grade::Status,
    pub score: f64,
    /// Median over passes.
    pub seconds: f64,
    /// The stages of the median pass.
    pub stages: StageTimes,
}

/// One way a preset's result differs from `exact`'s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Disagreement {
    pub submission: String,
    /// `check:<id>`, `score` or `mistake`.
    pub what: String,
    pub exact: String,
    pub preset: String,
}

/// Rendering one scene (the reference program, rubric scene 1, the built-in teapot) at one
/// square resolution, and comparing two images of that size.
#[derive(Debug, Clone, Serialize)]
pub struct ResolutionPoint {
    pub side: u32,
    /// Render and read back, one sample per pixel (`fast`, `standard`).
    pub render_seconds: f64,
    /// Render and read back with 4x MSAA (`exact`).
    pub render_msaa_seconds: f64,
    /// One FLIP map of two images (the difference images of `standard` and `exact`).
    pub flip_seconds: f64,
    /// The checks' comparison of two frames (`checks::agreement`).
    pub agreement_seconds: f64,
}

/// Rendering one scene at the scene's resolution with a teapot of this many triangles.
#[derive(Debug, Clone, Serialize)]
pub struct MeshPoint {
    pub segments: u32,
    pub triangles: usize,
    /// Building the mesh from Newell's patches (once per process in real use).
    pub build_seconds: f64,
    /// Render and read back, one sample per pixel (vertex upload included, as every scene
    /// pays it).
    pub render_seconds: f64,
}

/// Grading the class with `grade`'s worker processes.
#[derive(Debug, Clone, Serialize)]
pub struct ClassGrowth {
    /// Why it was not measured, if it was not.
    pub skipped: Option<String>,
    pub points: Vec<ClassPoint>,
}

/// The whole class in worker processes.
#[derive(Debug, Clone, Serialize)]
pub struct ClassPoint {
    pub jobs: usize,
    pub submissions: usize,
    /// Wall time of the batch, workers' start-up (each builds its grader) included.
    pub seconds: f64,
    pub per_submission_seconds: f64,
}

/// shadegrade against the peer: a script that draws each scene image with one real-OpenGL
/// process (`tests/gl/glrender.c`, Mesa llvmpipe over EGL).
#[derive(Debug, Clone, Serialize, Default)]
pub struct PeerReport {
    pub available: bool,
    /// Why the peer was not measured, if it was not.
    pub reason: Option<String>,
    /// The submission both graded.
    pub submission: String,
    pub images: usize,
    /// The peer: all the scene images, one process each, compile and link included (median
    /// over repetitions).
    pub peer_seconds: f64,
    pub peer_per_image_seconds: f64,
    /// shadegrade `standard` grading that submission in a warm grader: render, compare with
    /// the reference, diagnose, write images.
    pub shadegrade_seconds: f64,
    /// The same without writing images (`check` without `--out`): the verdict alone.
    pub shadegrade_verdict_seconds: f64,
    /// The median submission of the class under `standard`, with images and without. The
    /// peer's submission is the lecture's own program, which matches everywhere and so gets
    /// no FLIP image; a submission with mistakes costs more.
    pub class_median_seconds: f64,
    pub class_median_verdict_seconds: f64,
    /// The grader's start-up, paid once per worker (once per `check`).
    pub shadegrade_startup_seconds: f64,
    /// `shadegrade_seconds / peer_seconds` (goal: under 0.1).
    pub ratio: f64,
    /// `shadegrade_verdict_seconds / peer_seconds`.
    pub ratio_verdict: f64,
    /// `class_median_seconds / peer_seconds` and `class_median_verdict_seconds / peer_seconds`.
    pub ratio_class_median: f64,
    pub ratio_class_median_verdict: f64,
    /// `(shadegrade_startup_seconds + shadegrade_seconds) / peer_seconds`: a single `check`.
    pub ratio_with_startup: f64,
    /// The largest mean RGB difference, in 8-bit steps, between the peer's image of a scene
    /// and shadegrade's: both drew the same thing.
    pub max_mean_channel_difference: f64,
    /// The same script under an X server, as a TA runs the students' freeglut programs.
    pub glx: GlxPeerReport,
}

/// The peer over GLX: Xvfb started once, then one process per scene image with a GLX context
/// on it (`glrender --glx`), the same drawing as over EGL.
#[derive(Debug, Clone, Serialize, Default)]
pub struct GlxPeerReport {
    pub available: bool,
    /// Why it was not measured, if it was not.
    pub reason: Option<String>,
    /// All the scene images, one process each (median over repetitions; Xvfb's start not
    /// included).
    pub seconds: f64,
    pub per_image_seconds: f64,
    /// `grade --out` of the whole class with one worker, start-up included
    /// ([`ClassPoint::per_submission_seconds`]), per submission; `None` when the class was
    /// not timed.
    pub class_per_submission_seconds: Option<f64>,
    /// `class_per_submission_seconds / seconds` (the speed milestone's goal: under 0.1).
    pub ratio_class_per_submission: Option<f64>,
    /// As [`PeerReport::max_mean_channel_difference`], for the GLX images.
    pub max_mean_channel_difference: f64,
}

/// The three presets' names, as `--quality` spells them.
/// The renderer a bench with `--backend choice` draws with: `cpu` as `auto` (see
/// [`BenchOptions::backend`]).
fn drawing_backend(choice: BackendChoice) -> BackendChoice {
    match choice {
        BackendChoice::Cpu => BackendChoice::Auto,
        other => other,
    }
}

pub fn preset_name(quality: Quality) -> &'static str {
    match quality {
        Quality::Fast => "fast",
        Quality::Standard => "standard",
        Quality::Exact => "exact",
    }
}

/// Measures everything [`BenchOptions`] asks for. Slow: about a minute per preset over the
/// example class in a release build, several in a debug build.
pub fn run(options: &BenchOptions) -> Result<BenchReport, BenchError> {
    let entries = list_submissions(&options.submissions)?;
    let repetitions = if options.small { 1 } else { 3 };
    let mut presets: Vec<Quality> = Vec::new();
    for &preset in &options.presets {
        if !presets.contains(&preset) {
            presets.push(preset);
        }
    }
    if !presets.contains(&Quality::Exact) {
        presets.push(Quality::Exact);
    }
    let scratch = Scratch::new()?;
    let borderline_folder = scratch.path.join("borderline");
    let borderline = borderline::write(&borderline_folder, options.small)
        .map_err(|source| BenchError::Scratch { path: borderline_folder.clone(), source })?;

    let mut runs = Vec::new();
    for &preset in &presets {
        runs.push(grade_class(
            options.backend,
            preset,
            &entries,
            &borderline,
            repetitions,
            &scratch.path,
        )?);
    }
    let exact_run = runs
        .iter()
        .find(|run| run.report.preset == Quality::Exact)
        .expect("exact is always measured");
    let (exact, exact_borderline) =
        (exact_run.first_results.clone(), exact_run.borderline_results.clone());
    let startup_standard = runs
        .iter()
        .find(|run| run.report.preset == Quality::Standard)
        .map(|run| run.report.startup_seconds);
    let mut preset_reports = Vec::new();
    for run in runs {
        let mut report = run.report;
        let class = agreement(&run.first_results, &exact);
        report.verdicts_differ = class.verdicts;
        report.scores_differ = class.scores;
        report.mistakes_differ = class.mistakes;
        report.disagreements = class.list;
        let near = agreement(&run.borderline_results, &exact_borderline);
        report.borderline_verdicts_differ = near.verdicts;
        report.borderline_scores_differ = near.scores;
        report.borderline_mistakes_differ = near.mistakes;
        report.borderline_disagreements = near.list;
        preset_reports.push(report);
    }

    let renderer = Renderer::with_backend(drawing_backend(options.backend))?;
    let rubric = Rubric::builtin();
    let growth_repetitions = if options.small { 2 } else { 5 };
    let sides: &[u32] = if options.small { &[256, 512] } else { &[256, 512, 1024, 2048] };
    let resolution_growth = growth::resolution(&renderer, &rubric, sides, growth_repetitions)?;
    // Segments for about 1k, 10k, 100k and 1M triangles (32 patches x 2 x segments^2).
    let segments: &[u32] = if options.small { &[4, 13] } else { &[4, 13, 40, 125] };
    let mesh_growth = growth::mesh(&renderer, &rubric, segments, growth_repetitions)?;
    let class_growth = growth::class(
        &entries,
        options.worker_program.as_deref(),
        drawing_backend(options.backend),
        &scratch.path,
    );

    let peer = if options.peer {
        let standard = preset_reports.iter().find(|report| report.preset == Quality::Standard);
        peer::measure(peer::PeerInput {
            renderer: &renderer,
            rubric: &rubric,
            entries: &entries,
            standard,
            startup_standard,
            repetitions: if options.small { 1 } else { 3 },
            scratch: &scratch.path,
            class_per_submission: class_growth
                .points
                .iter()
                .find(|point| point.jobs == 1)
                .map(|point| point.per_submission_seconds),
        })
    } else {
        PeerReport { reason: Some("not asked for".to_owned()), ..PeerReport::default() }
    };

    Ok(BenchReport {
        tool: "shadegrade".to_owned(),
        version: env!("CARGO_PKG_VERSION").to_owned(),
        build: if cfg!(debug_assertions) { "debug" } else { "release" }.to_owned(),
        machine: Machine {
            cpu: cpu_model(),
            cores: crate::parallel::cores(),
            adapter: renderer.description(),
        },
        small: options.small,
        submissions: entries.iter().map(|(id, _)| id.clone()).collect(),
        repetitions,
        presets: preset_reports,
        resolution_growth,
        mesh_growth,
        class_growth,
        peer,
    })
}

/// The class's entries as `grade` lists them (`intake::class_entries`): the id is the file
/// name. An entry the lister refuses (a link out of the folder) is left out of the bench.
fn list_submissions(folder: &Path) -> Result<Vec<(String, PathBuf)>, BenchError> {
    let entries = crate::intake::class_entries(&[folder.to_owned()], None).map_err(|error| {
        let source = match error {
            crate::intake::ClassError::Unreadable { source, .. } => source,
            other => std::io::Error::other(other.to_string()),
        };
        BenchError::Submissions { path: folder.to_owned(), source }
    })?;
    let entries: Vec<(String, PathBuf)> = entries
        .into_iter()
        .filter(|entry| entry.refused.is_none())
        .map(|entry| (entry.id, entry.path))
        .collect();
    if entries.is_empty() {
        return Err(BenchError::NoSubmissions(folder.to_owned()));
    }
    Ok(entries)
}

/// A folder under the system's temporary folder, removed when the bench ends.
struct Scratch {
    path: PathBuf,
}

impl Scratch {
    fn new() -> Result<Scratch, BenchError> {
        let path = std::env::temp_dir().join(format!("shadegrade-bench-{}", std::process::id()));
        std::fs::create_dir_all(&path)
            .map_err(|source| BenchError::Scratch { path: path.clone(), source })?;
        Ok(Scratch { path })
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// One preset's measurements, with the results of its first pass and of the borderline set
/// for agreement.
struct PresetRun {
    report: PresetReport,
    first_results: Vec<SubmissionResult>,
    borderline_results: Vec<SubmissionResult>,
}

/// Grades the class `repetitions` times with one grader of this preset, then the borderline
/// set once (untimed, verdicts only).
fn grade_class(
    backend: BackendChoice,
    preset: Quality,
    entries: &[(String, PathBuf)],
    borderline: &[(String, PathBuf)],
    repetitions: usize,
    scratch: &Path,
) -> Result<PresetRun, BenchError> {
    let mut options = GradeOptions::new(Rubric::builtin());
    options.quality = preset;
    options.backend = drawing_backend(backend);
    let scene_resolution =
        options.rubric.scenes.first().map_or(crate::scene::DEFAULT_RESOLUTION, |s| s.resolution);
    // Start-up as a worker pays it: the grader and the catalogue variants diagnosis may need
    // before the first student.
    let started = Instant::now();
    let mut grader = Grader::new(options)?;
    grader.prepare_diagnosis();
    let startup_seconds = started.elapsed().as_secs_f64();
    let mut images = crate::report::images::ImageWriter::new();
    let out = scratch.join(preset_name(preset));

    let mut passes: Vec<Vec<(SubmissionResult, StageTimes)>> = Vec::new();
    let mut pass_seconds = Vec::new();
    for _ in 0..repetitions.max(1) {
        let started = Instant::now();
        let mut pass = Vec::new();
        for (id, path) in entries {
            let folder = out.join(id);
            let (result, graded) =
                crate::batch::grade_one(&mut grader, &mut images, id, path, Some(&folder));
            pass.push((result, graded.times));
        }
        pass_seconds.push(started.elapsed().as_secs_f64());
        passes.push(pass);
    }
    let _ = std::fs::remove_dir_all(&out);
    let borderline_results: Vec<SubmissionResult> = borderline
        .iter()
        .map(|(id, path)| crate::batch::grade_one(&mut grader, &mut images, id, path, None).0)
        .collect();

    let mut submissions = Vec::new();
    let mut stages = StageTimes::default();
    let mut unstable = Vec::new();
    for (index, (id, _)) in entries.iter().enumerate() {
        let mut runs: Vec<&(SubmissionResult, StageTimes)> =
            passes.iter().map(|pass| &pass[index]).collect();
        let first = &runs[0].0;
        if runs.iter().any(|(result, _)| !same_verdicts(result, first)) {
            unstable.push(id.clone());
        }
        runs.sort_by(|a, b| a.0.seconds.total_cmp(&b.0.seconds));
        let (median, median_stages) = runs[runs.len() / 2];
        add_stages(&mut stages, median_stages);
        submissions.push(SubmissionTiming {
            id: id.clone(),
            status: first.status,
            score: first.score,
            seconds: median.seconds,
            stages: *median_stages,
        });
    }
    let mut seconds: Vec<f64> = submissions.iter().map(|timing| timing.seconds).collect();
    let outside_stages_seconds = (seconds.iter().sum::<f64>() - stage_total(&stages)).max(0.0);
    let mean_seconds = seconds.iter().sum::<f64>() / seconds.len().max(1) as f64;
    let median_seconds = median(&mut seconds);
    let mut verdict: Vec<f64> =
        submissions.iter().map(|timing| verdict_seconds(timing.seconds, &timing.stages)).collect();
    let median_verdict_seconds = median(&mut verdict);
    let first_pass_seconds = pass_seconds[0];
    let class_seconds = median(&mut pass_seconds);
    let first_results = passes.swap_remove(0).into_iter().map(|(result, _)| result).collect();
    Ok(PresetRun {
        report: PresetReport {
            preset,
            resolution: preset.resolution(scene_resolution),
            samples: preset.samples(),
            flip_images: preset.flip_images(),
            startup_seconds,
            first_pass_seconds,
            class_seconds,
            median_seconds,
            mean_seconds,
            median_verdict_seconds,
            stages,
            outside_stages_seconds,
            submissions,
            verdicts_differ: 0.0,
            scores_differ: 0.0,
            mistakes_differ: 0.0,
            disagreements: Vec::new(),
            borderline_verdicts_differ: 0.0,
            borderline_scores_differ: 0.0,
            borderline_mistakes_differ: 0.0,
            borderline_disagreements: Vec::new(),
            borderline_scores: borderline_results
                .iter()
                .map(|result: &SubmissionResult| (result.id.clone(), result.score))
                .collect(),
            unstable,
        },
        first_results,
        borderline_results,
    })
}

fn same_verdicts(a: &SubmissionResult, b: &SubmissionResult) -> bool {
    a.status == b.status
        && a.score == b.score
        && a.checks.iter().map(|c| (&c.id, c.passed)).eq(b.checks.iter().map(|c| (&c.id, c.passed)))
        && a.mistakes.iter().map(|m| &m.id).eq(b.mistakes.iter().map(|m| &m.id))
}

fn add_stages(total: &mut StageTimes, stages: &StageTimes) {
    total.intake += stages.intake;
    total.compile += stages.compile;
    total.pipeline += stages.pipeline;
    total.render += stages.render;
    total.probes += stages.probes;
    total.checks += stages.checks;
    total.images += stages.images;
}

/// The sum of a submission's stages.
pub fn stage_total(stages: &StageTimes) -> f64 {
    stages.intake
        + stages.compile
        + stages.pipeline
        + stages.render
        + stages.probes
        + stages.checks
        + stages.images
}

/// A submission's time without writing images: the verdict alone.
fn verdict_seconds(seconds: f64, stages: &StageTimes) -> f64 {
    seconds - stages.images
}

/// The median (the upper one of an even count); 0 for none.
fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

struct Agreement {
    verdicts: f64,
    scores: f64,
    mistakes: f64,
    list: Vec<Disagreement>,
}

/// How a preset's results differ from `exact`'s, submission by submission (matched by id).
fn agreement(results: &[SubmissionResult], exact: &[SubmissionResult]) -> Agreement {
    let by_id: BTreeMap<&str, &SubmissionResult> =
        results.iter().map(|result| (result.id.as_str(), result)).collect();
    let mut list = Vec::new();
    let (mut n_checks, mut checks_differ) = (0usize, 0usize);
    let (mut scores_differ, mut mistakes_differ) = (0usize, 0usize);
    let verdict = |passed: Option<bool>| match passed {
        Some(true) => "pass".to_owned(),
        Some(false) => "fail".to_owned(),
        None => "absent".to_owned(),
    };
    let mistake_of = |result: &SubmissionResult| {
        let ids: Vec<&str> = result.mistakes.iter().map(|mistake| mistake.id.as_str()).collect();
        if ids.is_empty() { "none".to_owned() } else { ids.join("+") }
    };
    for baseline in exact {
        let Some(result) = by_id.get(baseline.id.as_str()) else { continue };
        for check in &baseline.checks {
            n_checks += 1;
            let passed = result.checks.iter().find(|other| other.id == check.id).map(|c| c.passed);
            if passed != Some(check.passed) {
                checks_differ += 1;
                list.push(Disagreement {
                    submission: baseline.id.clone(),
                    what: format!("check:{}", check.id),
                    exact: verdict(Some(check.passed)),
                    preset: verdict(passed),
                });
            }
        }
        if (result.score - baseline.score).abs() > 1e-9 {
            scores_differ += 1;
            list.push(Disagreement {
                submission: baseline.id.clone(),
                what: "score".to_owned(),
                exact: format!("{}", baseline.score),
                preset: format!("{}", result.score),
            });
        }
        let (exact_mistake, mistake) = (mistake_of(baseline), mistake_of(result));
        if exact_mistake != mistake {
            mistakes_differ += 1;
            list.push(Disagreement {
                submission: baseline.id.clone(),
                what: "mistake".to_owned(),
                exact: exact_mistake,
                preset: mistake,
            });
        }
    }
    let n_submissions = exact.len().max(1) as f64;
    Agreement {
        verdicts: checks_differ as f64 / n_checks.max(1) as f64,
        scores: scores_differ as f64 / n_submissions,
        mistakes: mistakes_differ as f64 / n_submissions,
        list,
    }
}

/// The CPU model from `/proc/cpuinfo` (`model name`), or `unknown CPU`.
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| {
            text.lines()
                .find(|line| line.starts_with("model name"))
                .and_then(|line| line.split_once(':'))
                .map(|(_, model)| model.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".to_owned())
}

/// The rubric's uniforms as the renderer takes them.
fn to_f32(values: BTreeMap<String, Vec<f64>>) -> BTreeMap<String, Vec<f32>> {
    values
        .into_iter()
        .map(|(name, values)| (name, values.into_iter().map(|value| value as f32).collect()))
        .collect()
}
